/* elastoplastic.c - the book's §5.3.6-5.3.7. */
#include "friction/elastoplastic.h"

#include "model_util.h"

HK_MODEL_TABLES(elastoplastic, HK_ELASTOPLASTIC);
HK_MODEL_TABLES(elastoplastic_rot, HK_ELASTOPLASTIC_ROT);
static const uint32_t feed[] = {0x1u};

static hk_status init_common(hk_elastoplastic *m, double sigma_0, double sigma_1, double sigma_2, double F_c,
                             double F_s, double v_s, double z_b, hk_msg *msg) {
  if (z_b >= F_c / sigma_0) {
    hk_msgf(msg, "z_b = %g >= F_c/sigma_0 = %g/%g = %g: the breakaway deflection z_b must stay below z_max (5.58)",
            z_b, F_c, sigma_0, F_c / sigma_0);
    return HK_EINVAL;
  }
  hk_status st = hk_bristle_init(&m->b, sigma_0, sigma_1, sigma_2, F_c, F_s, v_s, msg);
  if (st == HK_OK) st = hk_coef_check(&m->zb, sigma_0 * z_b / F_s, "sigma_0 z_b/F_s", msg);
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_elastoplastic_params *pp = HK_PARAMS(elastoplastic, p);
  return init_common(inst, HK_BRISTLE_ARGS(pp), pp->z_b, msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  const hk_elastoplastic_rot_params *pp = HK_PARAMS(elastoplastic_rot, p);
  return init_common(inst, HK_BRISTLE_ARGS(pp), pp->z_b, msg);
}

HK_MODEL_SHIMS(elastoplastic)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_elastoplastic *m = inst;
  (void)d;
  hk_bristle_pt q = hk_bristle_at(&m->b, x[0], u[0]);
  hk_real az, ag, al = hk_elastoplastic_alpha(x[0], u[0], q.g, m->zb, &az, &ag);
  hk_real iz, iv;
  hk_bristle_dinner(&m->b, &q, al, az, ag, u[0], &iz, &iv);
  hk_bristle_partials(&m->b, iz, iv, fx, fu, yx, yu);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_bristle_energy(&((const hk_elastoplastic *)inst)->b, x[0]);
}

static double xscale(const void *inst, int i) {
  (void)i;
  return hk_bristle_zbase(&((const hk_elastoplastic *)inst)->b);
}

#define HK_EP_CLASS(NAME, INIT)                                                                       \
  {                                                                                                 \
    HK_MODEL_BASE(NAME, elastoplastic), HK_MODEL_FUNCS(elastoplastic), .section = "§5.3.6-5.3.7", \
    .header = "friction/elastoplastic.h", .feedthrough = feed, .init = INIT, .partials = partials,  \
    .energy = energy, .xscale = xscale,                                                             \
  }

const hk_model_class hk_elastoplastic_class = HK_EP_CLASS(elastoplastic, init);
const hk_model_class hk_elastoplastic_rot_class = HK_EP_CLASS(elastoplastic_rot, init_rot);
