/* dahl.c - the book's §5.3.2-5.3.3. */
#include "friction/dahl.h"

#include <math.h>

#include "model_util.h"

HK_MODEL_TABLES(dahl, HK_DAHL);
HK_MODEL_TABLES(dahl_rot, HK_DAHL_ROT);

static hk_status init_common(hk_dahl *m, double sigma, double F_c, hk_msg *msg) {
  double k = sigma / F_c;
  double hi = hk_dpow2_sqrt(k); /* a power of two: exact scaling */
  hk_status st = hk_coef_check(&m->k_hi, hi, "sigma/F_c (factor 1)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->k_lo, k / hi, "sigma/F_c (factor 2)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fc, F_c, "F_c", msg);
  m->sigma = sigma;
  m->fc_si = F_c;
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_dahl_params *pp = HK_PARAMS(dahl, p);
  return init_common(inst, pp->sigma, pp->F_c, msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  const hk_dahl_rot_params *pp = HK_PARAMS(dahl_rot, p);
  return init_common(inst, pp->sigma, pp->F_c, msg);
}

HK_MODEL_SHIMS(dahl)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dahl *m = inst;
  (void)d;
  hk_real vk = hk_mul(m->k_hi, u[0]);
  fx[0] = hk_neg(hk_mul(m->k_lo, hk_abs(vk)));
  fu[0] = hk_mul(m->k_lo, hk_mul(m->k_hi, hk_msub(HK_R(1), hk_sign(u[0]), x[0])));
  yx[0] = m->fc;
  yu[0] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_dahl *m = inst;
  (void)d;
  double f = m->fc_si * hk_to_double(x[0]);
  return f * f / (2 * m->sigma);
}

static double xscale(const void *inst, int i) {
  (void)i;
  return ((const hk_dahl *)inst)->fc_si;
}

#define HK_DAHL_CLASS(NAME, INIT)                                                                \
  {                                                                                            \
    HK_MODEL_BASE(NAME, dahl), HK_MODEL_FUNCS(dahl), .section = "§5.3.2-5.3.3",           \
    .header = "friction/dahl.h", .init = INIT, .partials = partials, .energy = energy, .xscale = xscale, \
  }

const hk_model_class hk_dahl_class = HK_DAHL_CLASS(dahl, init);
const hk_model_class hk_dahl_rot_class = HK_DAHL_CLASS(dahl_rot, init_rot);
