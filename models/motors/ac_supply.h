/* ac_supply.h - rotating stator voltage vector: the excitation of an AC machine plant.
 *
 * Models are time-invariant (hk_model.h), so a sinusoidal supply enters as a model with a
 * state: the phase phi of the voltage vector, in turns, d phi/dt = f, and
 *   u_a = U cos(2 pi phi),  u_b = U sin(2 pi phi),
 * the stator-frame complex vector u^s = U e^{j 2 pi phi} of the book's §3.9 (3.292):
 * balanced phase voltages of amplitude U_ph give U = 1.5 U_ph with the book's
 * u^s = u_1 + u_2 e^{j gamma} + u_3 e^{j 2 gamma}. Feeds hk_induction_motor.
 * State phi [rad, scale 2 pi: turns] in [-0.5, 0.5), whole turns in d[0] (hk_wrap_turns:
 * |f| < 0.5/h). Inputs U [V] (amplitude of the voltage vector), f [Hz] (negative: reversed
 * rotation); a V/f ramp, if wanted, is the plant's choice of U(t), f(t). Outputs u_a, u_b [V]
 * (U feeds through), phi [rad, turns]. No parameters; the initial phase is the state's initial
 * value. Fixed point: d phi/dt = f needs no coefficient, the phase keeps 1.5e-5 turn (1e-4 rad)
 * in Q15.16, so the outputs are within 1e-4 U of exact; the frequency is exact up to the
 * integrator's Q.32 step coefficients (h/6 at h = 1e-4: 3e-6 of itself). Float: the phase
 * accumulates in float, each increment rounded to the ulp of a phase up to 0.5 turn (6e-8):
 * measured 3e-4 rad of phase in 1 s at h = 1e-4, 60 Hz.
 */
#ifndef HK_AC_SUPPLY_H
#define HK_AC_SUPPLY_H

#include "hk_math.h"
#include "hk_model.h"

/** No coefficients: the instance holds nothing. */
typedef struct hk_ac_supply {
  char unused;
} hk_ac_supply;

/* The variables, once (hk_model.h): state phi (turns), d[0] turns; inputs U, f; outputs u_a, u_b, phi;
 * no parameters. */
#define HK_AC_SUPPLY_X(X) X(phi, "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER)
#define HK_AC_SUPPLY_U(X)      \
  X(U, "V", -1e4, 1e4, 0, 1)   \
  X(f, "Hz", -1e4, 1e4, 50, 1)
#define HK_AC_SUPPLY_Y(X)              \
  X(u_a, "V", -1e4, 1e4, 0, 1)         \
  X(u_b, "V", -1e4, 1e4, 0, 1)         \
  X(phi, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_AC_SUPPLY_P(X)
#define HK_AC_SUPPLY_D(X) X(rev)
HK_MODEL_DECLARE_SIGNALS(ac_supply, HK_AC_SUPPLY);

/** Outputs, uniform signature; u = (U, f). */
static inline void hk_ac_supply_y(const hk_ac_supply *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *y) {
  (void)p, (void)d;
  hk_real a = hk_mul(HK_R(6.283185307179586), x[0]);
  y[0] = hk_mul(u[0], hk_cos(a));
  y[1] = hk_mul(u[0], hk_sin(a));
  y[2] = x[0];
}

/** Derivative, uniform signature: d phi/dt = f [turns/s]. */
static inline void hk_ac_supply_dx(const hk_ac_supply *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *dx) {
  (void)p, (void)x, (void)d;
  dx[0] = u[1];
}

#endif
