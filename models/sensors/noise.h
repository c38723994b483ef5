/* noise.h - additive measurement noise from a seeded integer generator: y_m = y + sigma n.
 *
 * Not a model of the book: a sensor of the motor test bench (a current, speed, voltage or
 * torque reading of the dc_motor and two_mass models with its noise), so that a controller under
 * test sees repeatable, realistic measurements. The book only notes that noise limits the
 * gain of a loop (the book's §12).
 *
 * Generator. PCG32 "oneseq RXS-M-XS 32/32" (M. O'Neill, pcg-random.org): the 32-bit LCG
 *   s <- 747796405 s + 2891336453  (mod 2^32), full period 2^32 for every seed,
 * with the output permutation r = ((s >> ((s >> 28) + 4)) ^ s) 277803737, r ^= r >> 22 of the
 * state before the step (a bijection: every 32-bit word once per period). Seeding as PCG's
 * srandom: s = 0, step, s += seed, step. Only uint32_t arithmetic, the state kept in d[0]:
 * the integer sequence is the same in every scalar build, compiler and target.
 *
 * Distribution (parameter dist), as an integer n_i in units of 2^-12, n = n_i/4096:
 *   dist = 0: Gaussian by Irwin-Hall: the sum S of 12 uniforms on 0..4095 (12-bit fields of
 *     six draws), n_i = S - 24570. Mean 0, variance 1 - 2^-24, excess kurtosis -0.1, support
 *     +-5.998 (no value beyond 6 sigma), P(|n| < 1) = 0.67849 (Gaussian 0.68269), P(|n| > 3)
 *     = 0.0020 (Gaussian 0.0027), P(|n| > 4) = 1.7e-5 (Gaussian 6.3e-5): the tails are short.
 *   dist = 1: uniform on [-sqrt 3, sqrt 3] (unit variance): 13 bits of one draw, U in
 *     0..8191, n_i = round((2U - 8191) sqrt(3)/2) (|n_i| <= 7094).
 * No libm, no floating point on the step path.
 *
 * Timing. The sample is drawn in update once every `hold` steps (1: a new sample each step,
 * white noise of bandwidth 1/(2h); hold = k: a zero-order-held sequence, bandwidth about
 * 1/(2 k h)), and is frozen across the integrator's stages. start()
 * seeds and draws the first sample, so the output at t0 is already noisy and hk_sys_reset
 * repeats the sequence. A parameter change keeps the generator's state (a new seed takes
 * effect at the next reset of a new system).
 *
 * Ports: input y, output y_m = y + sigma n (feeds through from y), in the class's unit with
 * scale 1; sigma = 0 gives y_m = y exactly. One class per unit, sharing this implementation:
 * hk_noise_class ("noise", unit 1) and hk_noise_<unit>_class for A, V, rad/s, N m, N, m/s, m
 * (class names noise_A, noise_V, noise_rad_s, noise_N_m, noise_N, noise_m_s, noise_m).
 * Parameters sigma [unit] (0..1e4), seed (whole, 0..2^32-1), dist (0 or 1), hold (whole steps,
 * 1..1e6). Fixed point: y + 6 sigma must stay within +-32767 (saturates and counts beyond),
 * and n is resolved to 2^-12; sigma n is rounded to the build's 1.5e-5.
 */
#ifndef HK_NOISE_H
#define HK_NOISE_H

#include "hk_model.h"
#include "sensors/sensor_util.h"

/** Fraction bits of the integer noise sample n_i. */
#define HK_NOISE_FRAC 12

/** Coefficients derived at init. */
typedef struct hk_noise {
  hk_real sigma; /* per-unit = SI (scale 1) */
  uint32_t seed;
  int32_t dist, hold;
} hk_noise;

/* The variables, once (hk_model.h), of every noise class: the same lists but for the unit of y, y_m and sigma.
 * Nominal: sigma 0.01, seed 1, Gaussian, a new sample each step. */
#define HK_NOISE_LIST_U_(X, unit) X(y, unit, -1e4, 1e4, 0, 1)
#define HK_NOISE_LIST_Y_(X, unit) X(y_m, unit, -1e4, 1e4, 0, 1)
#define HK_NOISE_LIST_P_(X, unit)  \
  X(sigma, unit, 0, 1e4, 0.01)     \
  X(seed, "1", 0, 4294967295.0, 1) \
  X(dist, "1", 0, 1, 0)            \
  X(hold, "step", 1, 1e6, 1)
#define HK_NOISE_LIST_D_(X) X(state) X(n) X(tick)

/* One class per unit, the same implementation (init reads hk_noise_params). noise: the generic class [1] */
#define HK_NOISE_X(X)
#define HK_NOISE_U(X) HK_NOISE_LIST_U_(X, "1")
#define HK_NOISE_Y(X) HK_NOISE_LIST_Y_(X, "1")
#define HK_NOISE_P(X) HK_NOISE_LIST_P_(X, "1")
#define HK_NOISE_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise, HK_NOISE);
/* noise_A: current [A] */
#define HK_NOISE_A_X(X)
#define HK_NOISE_A_U(X) HK_NOISE_LIST_U_(X, "A")
#define HK_NOISE_A_Y(X) HK_NOISE_LIST_Y_(X, "A")
#define HK_NOISE_A_P(X) HK_NOISE_LIST_P_(X, "A")
#define HK_NOISE_A_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_A, HK_NOISE_A);
/* noise_V: voltage [V] */
#define HK_NOISE_V_X(X)
#define HK_NOISE_V_U(X) HK_NOISE_LIST_U_(X, "V")
#define HK_NOISE_V_Y(X) HK_NOISE_LIST_Y_(X, "V")
#define HK_NOISE_V_P(X) HK_NOISE_LIST_P_(X, "V")
#define HK_NOISE_V_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_V, HK_NOISE_V);
/* noise_rad_s: angular speed [rad/s] */
#define HK_NOISE_RAD_S_X(X)
#define HK_NOISE_RAD_S_U(X) HK_NOISE_LIST_U_(X, "rad/s")
#define HK_NOISE_RAD_S_Y(X) HK_NOISE_LIST_Y_(X, "rad/s")
#define HK_NOISE_RAD_S_P(X) HK_NOISE_LIST_P_(X, "rad/s")
#define HK_NOISE_RAD_S_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_rad_s, HK_NOISE_RAD_S);
/* noise_N_m: torque [N m] */
#define HK_NOISE_N_M_X(X)
#define HK_NOISE_N_M_U(X) HK_NOISE_LIST_U_(X, "N m")
#define HK_NOISE_N_M_Y(X) HK_NOISE_LIST_Y_(X, "N m")
#define HK_NOISE_N_M_P(X) HK_NOISE_LIST_P_(X, "N m")
#define HK_NOISE_N_M_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_N_m, HK_NOISE_N_M);
/* noise_N: force [N] */
#define HK_NOISE_N_X(X)
#define HK_NOISE_N_U(X) HK_NOISE_LIST_U_(X, "N")
#define HK_NOISE_N_Y(X) HK_NOISE_LIST_Y_(X, "N")
#define HK_NOISE_N_P(X) HK_NOISE_LIST_P_(X, "N")
#define HK_NOISE_N_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_N, HK_NOISE_N);
/* noise_m_s: velocity [m/s] */
#define HK_NOISE_M_S_X(X)
#define HK_NOISE_M_S_U(X) HK_NOISE_LIST_U_(X, "m/s")
#define HK_NOISE_M_S_Y(X) HK_NOISE_LIST_Y_(X, "m/s")
#define HK_NOISE_M_S_P(X) HK_NOISE_LIST_P_(X, "m/s")
#define HK_NOISE_M_S_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_m_s, HK_NOISE_M_S);
/* noise_m: position [m] */
#define HK_NOISE_M_X(X)
#define HK_NOISE_M_U(X) HK_NOISE_LIST_U_(X, "m")
#define HK_NOISE_M_Y(X) HK_NOISE_LIST_Y_(X, "m")
#define HK_NOISE_M_P(X) HK_NOISE_LIST_P_(X, "m")
#define HK_NOISE_M_D(X) HK_NOISE_LIST_D_(X)
HK_MODEL_DECLARE(noise_m, HK_NOISE_M);

/** Seed the generator as PCG's srandom does: the state for `seed`. */
static inline uint32_t hk_noise_seed_state(uint32_t seed) {
  uint32_t s = 2891336453u + seed; /* s = 0, one step, s += seed */
  return s * 747796405u + 2891336453u;
}

/** One 32-bit draw: the output permutation of the state, then the LCG step. */
static inline uint32_t hk_noise_next(uint32_t *s) {
  uint32_t old = *s;
  *s = old * 747796405u + 2891336453u;
  uint32_t w = ((old >> ((old >> 28u) + 4u)) ^ old) * 277803737u;
  return (w >> 22u) ^ w;
}

/** One noise sample n_i (units of 2^-12) of distribution dist (0 Irwin-Hall 12, 1 uniform). */
static inline int32_t hk_noise_draw(uint32_t *s, int32_t dist) {
  if (dist == 1) {
    int32_t dd = 2 * (int32_t)(hk_noise_next(s) >> 19) - 8191;
    /* |2U - 8191| sqrt(3)/2, rounded: sqrt(3) 2^16 = 113512 (8191 * 113512 < 2^32) */
    uint32_t a = (uint32_t)(dd < 0 ? -dd : dd) * 113512u, n = (a + 65536u) >> 17;
    return dd < 0 ? -(int32_t)n : (int32_t)n;
  }
  int32_t sum = 0;
  for (int i = 0; i < 6; i++) {
    uint32_t r = hk_noise_next(s);
    sum += (int32_t)(r >> 20) + (int32_t)((r >> 8) & 0xFFFu);
  }
  return sum - 24570;
}

/** Outputs, uniform signature (hilkit compose): y_m = y + sigma n_i/4096. */
static inline void hk_noise_y(const hk_noise *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)x;
  hk_real n = hk_mul(hk_from_int(d[1]), HK_R(1.0 / 4096));
  y[0] = hk_madd(u[0], p->sigma, n);
}

#endif
