/* lugre_step.c - the book's §5.3.4-5.3.5, the bristle rate fitted to the step. */
#include "friction/lugre_step.h"

#include "model_util.h"

HK_MODEL_TABLES(lugre_step, HK_LUGRE_STEP);
HK_MODEL_TABLES(lugre_step_rot, HK_LUGRE_STEP_ROT);
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_lugre_step *m = inst;
  m->ah = HK_R(0);
  return hk_bristle_init(&m->b, HK_BRISTLE_ARGS(HK_PARAMS(lugre_step, p)), msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  hk_lugre_step *m = inst;
  m->ah = HK_R(0);
  return hk_bristle_init(&m->b, HK_BRISTLE_ARGS(HK_PARAMS(lugre_step_rot, p)), msg);
}

static hk_status set_step(void *inst, double h, hk_msg *msg) {
  hk_lugre_step *m = inst;
  /* sigma_0 v_s / F_s times h, from the SI values (b.a holds the same product per second) */
  double ah = hk_to_double(m->b.a) * h;
  if (!(ah >= 1.0 / 4096)) {
    hk_msgf(msg, "sigma_0 v_s h/F_s = %g: below 2^-12, the exponent would lose its resolution (larger h or v_s)", ah);
    return HK_EINVAL;
  }
#if HK_SCALAR == HK_SCALAR_FIXED
  if (h < 6.7e-5) {
    hk_msgf(msg, "step h = %g s: the fitted bristle rate reaches 2/h, beyond Q15.16 below h = 6.7e-5 s", h);
    return HK_EINVAL;
  }
#endif
  return hk_coef_check(&m->ah, ah, "sigma_0 v_s h/F_s", msg);
}

HK_MODEL_SHIMS(lugre_step)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_lugre_step *m = inst;
  (void)d;
  hk_bristle_pt q = hk_bristle_at(&m->b, x[0], u[0]);
  hk_real iz, iv, dphi;
  hk_real phi = hk_lugre_step_phi(hk_div(hk_mul(m->ah, hk_abs(q.vs)), q.g), &dphi);
  hk_bristle_dinner(&m->b, &q, HK_R(1), HK_R(0), HK_R(0), u[0], &iz, &iv);
  /* inner_f = phi(x) inner0 with x = ah |v*|/g* (independent of z*):
   * d/dz* = phi iz;  d/dv = phi iv + inner0 phi' dx/dv,  dx/dv = ah sgn v (inv_vs/g* - |v*| g*'/g*^2) */
  hk_real inner0 = hk_sub(q.vs, q.w);
  hk_real dxdv = hk_mul(hk_mul(m->ah, hk_sign(u[0])),
                        hk_sub(hk_div(m->b.g.inv_vs, q.g), hk_mul(hk_div(hk_abs(q.vs), q.g), hk_div(q.dg, q.g))));
  hk_real fz = hk_mul(phi, iz), fv = hk_madd(hk_mul(phi, iv), hk_mul(inner0, dphi), dxdv);
  fx[0] = hk_mul(m->b.a, fz), fu[0] = hk_mul(m->b.a, fv);
  yx[0] = hk_madd(m->b.fs, m->b.c1, fz);
  yu[0] = hk_madd(m->b.s2, m->b.c1, fv);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_bristle_energy(&((const hk_lugre_step *)inst)->b, x[0]);
}

static double xscale(const void *inst, int i) {
  (void)i;
  return hk_bristle_zbase(&((const hk_lugre_step *)inst)->b);
}

#define HK_LUGRE_STEP_CLASS(NAME, INIT)                                                                \
  {                                                                                                  \
    HK_MODEL_BASE(NAME, lugre_step), HK_MODEL_FUNCS(lugre_step),                                     \
    .section = "§5.3.4-5.3.5, step-fitted bristle rate", .header = "friction/lugre_step.h",     \
    .feedthrough = feed, .init = INIT, .partials = partials, .energy = energy, .xscale = xscale,     \
    .set_step = set_step,                                                                            \
  }

const hk_model_class hk_lugre_step_class = HK_LUGRE_STEP_CLASS(lugre_step, init);
const hk_model_class hk_lugre_step_rot_class = HK_LUGRE_STEP_CLASS(lugre_step_rot, init_rot);
