/* noise.c - additive measurement noise (a test-bench sensor; see noise.h). */
#include "sensors/noise.h"

#include "model_util.h"

static const uint32_t ft[] = {1u}; /* y_m feeds through from y */

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_noise *m = inst;
  const hk_noise_params *pp = HK_PARAMS(noise, p); /* every noise class's layout (checked below) */
  if (!hk_is_whole(pp->seed)) {
    hk_msgf(msg, "parameter seed = %.17g: the seed must be a whole number in [0, 2^32 - 1]", pp->seed);
    return HK_EINVAL;
  }
  if (!hk_is_whole(pp->dist)) {
    hk_msgf(msg, "parameter dist = %.17g: 0 (Gaussian, Irwin-Hall 12) or 1 (uniform)", pp->dist);
    return HK_EINVAL;
  }
  if (!hk_is_whole(pp->hold)) {
    hk_msgf(msg, "parameter hold = %.17g: a whole number of steps", pp->hold);
    return HK_EINVAL;
  }
  m->seed = (uint32_t)pp->seed;
  m->dist = (int32_t)pp->dist;
  m->hold = (int32_t)pp->hold;
  return hk_coef_check(&m->sigma, pp->sigma, "sigma", msg);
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

HK_MODEL_Y_SHIM(noise)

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

/* one class per unit: the tables differ, the functions are shared (init reads every class's p[] as
 * hk_noise_params: the lists come from one generator, and the layout is checked) */
#define NOISE_SAME_IX_(nm, f) (HK_IX(nm, p, f) == HK_IX(noise, p, f))
#define NOISE_CLASS(nm, L)                                                                                \
  HK_MODEL_TABLES(nm, L);                                                                                 \
  HK_STATIC_ASSERT_(sizeof(hk_##nm##_params) == sizeof(hk_noise_params) && NOISE_SAME_IX_(nm, sigma) &&   \
                        NOISE_SAME_IX_(nm, seed) && NOISE_SAME_IX_(nm, dist) && NOISE_SAME_IX_(nm, hold), \
                    #nm " parameters: the layout of hk_noise_params");                                    \
  const hk_model_class hk_##nm##_class = {                                                                \
      HK_MODEL_BASE(nm, noise),                                                                           \
      .outputs = hk_noise_outputs_,                                                                       \
      .section = "test-bench sensor (measurement noise)",                                                 \
      .header = "sensors/noise.h",                                                                        \
      .feedthrough = ft,                                                                                  \
      .init = init,                                                                                       \
      .start = start,                                                                                     \
      .partials = partials,                                                                               \
      .update = update,                                                                                   \
  };

NOISE_CLASS(noise, HK_NOISE)
NOISE_CLASS(noise_A, HK_NOISE_A)
NOISE_CLASS(noise_V, HK_NOISE_V)
NOISE_CLASS(noise_rad_s, HK_NOISE_RAD_S)
NOISE_CLASS(noise_N_m, HK_NOISE_N_M)
NOISE_CLASS(noise_N, HK_NOISE_N)
NOISE_CLASS(noise_m_s, HK_NOISE_M_S)
NOISE_CLASS(noise_m, HK_NOISE_M)
