/* noise.c - additive measurement noise (a test-bench sensor; see noise.h). */
#include "sensors/noise.h"

#include "model_util.h"

/* parameters: the same for every unit except sigma's unit */
#define NOISE_PARAMS(unit)                                        \
  {                                                               \
    {"sigma", unit, 0, 1e4, 0.01, 1, HK_X_OTHER},                 \
    {"seed", "1", 0, 4294967295.0, 1, 1, HK_X_OTHER},             \
    {"dist", "1", 0, 1, 0, 1, HK_X_OTHER},                        \
    {"hold", "step", 1, 1e6, 1, 1, HK_X_OTHER},                   \
  }

static const char *const ds[] = {"state", "n", "tick"};
static const uint32_t ft[] = {1u}; /* y_m feeds through from y */

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_noise *m = inst;
  if (!hk_is_whole(p[1])) {
    hk_msgf(msg, "parameter seed = %.17g: the seed must be a whole number in [0, 2^32 - 1]", p[1]);
    return HK_EINVAL;
  }
  if (!hk_is_whole(p[2])) {
    hk_msgf(msg, "parameter dist = %.17g: 0 (Gaussian, Irwin-Hall 12) or 1 (uniform)", p[2]);
    return HK_EINVAL;
  }
  if (!hk_is_whole(p[3])) {
    hk_msgf(msg, "parameter hold = %.17g: a whole number of steps", p[3]);
    return HK_EINVAL;
  }
  m->seed = (uint32_t)p[1];
  m->dist = (int32_t)p[2];
  m->hold = (int32_t)p[3];
  return hk_coef_check(&m->sigma, p[0], "sigma", msg);
}

/* seed, and the first sample: the output at t0 is already noisy */
static void start(const void *inst, hk_real *x, int32_t *d) {
  const hk_noise *m = inst;
  (void)x;
  uint32_t s = hk_noise_seed_state(m->seed);
  d[1] = hk_noise_draw(&s, m->dist);
  d[0] = hk_u32_to_i32(s);
  d[2] = 0;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_noise_y(inst, x, d, u, y);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_noise *m = inst;
  (void)x, (void)u;
  if (++d[2] < m->hold) return;
  uint32_t s = hk_i32_to_u32(d[0]);
  d[1] = hk_noise_draw(&s, m->dist);
  d[0] = hk_u32_to_i32(s);
  d[2] = 0;
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)inst, (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  yu[0] = HK_R(1);
}

/* one class per unit: the tables differ, the functions are shared */
#define NOISE_CLASS(sym, nm, unit)                                                    \
  static const hk_var us_##sym[] = {{"y", unit, -1e4, 1e4, 0, 1, HK_X_OTHER}};         \
  static const hk_var ys_##sym[] = {{"y_m", unit, -1e4, 1e4, 0, 1, HK_X_OTHER}};       \
  static const hk_var ps_##sym[] = NOISE_PARAMS(unit);                                 \
  const hk_model_class sym = {                                                         \
      .name = nm,                                                                      \
      .section = "test-bench sensor (measurement noise)",                              \
      .header = "sensors/noise.h",                                                     \
      .cname = "noise",                                                                \
      .nx = 0, .nu = 1, .ny = 1, .np = 4, .nd = 3,                                     \
      .u = us_##sym, .y = ys_##sym, .p = ps_##sym,                                     \
      .d_names = ds,                                                                   \
      .feedthrough = ft,                                                               \
      .size = sizeof(hk_noise),                                                        \
      .init = init,                                                                    \
      .start = start,                                                                  \
      .outputs = outputs,                                                              \
      .partials = partials,                                                            \
      .update = update,                                                                \
  };

NOISE_CLASS(hk_noise_class, "noise", "1")
NOISE_CLASS(hk_noise_A_class, "noise_A", "A")
NOISE_CLASS(hk_noise_V_class, "noise_V", "V")
NOISE_CLASS(hk_noise_rad_s_class, "noise_rad_s", "rad/s")
NOISE_CLASS(hk_noise_N_m_class, "noise_N_m", "N m")
NOISE_CLASS(hk_noise_N_class, "noise_N", "N")
NOISE_CLASS(hk_noise_m_s_class, "noise_m_s", "m/s")
NOISE_CLASS(hk_noise_m_class, "noise_m", "m")
