/* elastoplastic.c - seed §5.3.6-5.3.7 (F7). */
#include "friction/elastoplastic.h"

#include "model_util.h"

static const hk_var xs[] = {HK_BRISTLE_X}, us[] = {HK_BRISTLE_U}, ys[] = {HK_BRISTLE_Y};
/* nominal: the LuGre literature contact (F6) with z_b at 0.5 F_c/sigma_0 */
static const hk_var ps[] = {HK_BRISTLE_PARAMS, {"z_b", "m", 1e-15, 1e3, 5e-6, 1, HK_X_OTHER}};
static const hk_var xs_rot[] = {HK_BRISTLE_X_ROT}, us_rot[] = {HK_BRISTLE_U_ROT}, ys_rot[] = {HK_BRISTLE_Y_ROT};
static const hk_var ps_rot[] = {HK_BRISTLE_PARAMS_ROT, {"z_b", "rad", 1e-15, 1e3, 5e-6, 1, HK_X_OTHER}};
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_elastoplastic *m = inst;
  if (p[6] >= p[3] / p[0]) {
    hk_msgf(msg, "z_b = %g >= F_c/sigma_0 = %g/%g = %g: the breakaway deflection z_b must stay below z_max (5.58)",
            p[6], p[3], p[0], p[3] / p[0]);
    return HK_EINVAL;
  }
  hk_status st = hk_bristle_init(&m->b, p, msg);
  if (st == HK_OK) st = hk_coef_check(&m->zb, p[0] * p[6] / p[4], "sigma_0 z_b/F_s", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_elastoplastic_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_elastoplastic_dx(inst, x, d, u, dx);
}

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

#define HK_EP_CLASS(NAME, X, U, Y, P)                                                           \
  {                                                                                           \
    .name = NAME, .section = "§5.3.6-5.3.7 (F7)", .header = "friction/elastoplastic.h",        \
    .cname = "elastoplastic", .nx = 1, .nu = 1, .ny = 1, .np = 7, .nd = 0, .x = X, .u = U, .y = Y, \
    .p = P, .feedthrough = feed, .size = sizeof(hk_elastoplastic), .init = init, .outputs = outputs, \
    .derivs = derivs, .partials = partials, .energy = energy, .xscale = xscale,                 \
  }

const hk_model_class hk_elastoplastic_class = HK_EP_CLASS("elastoplastic", xs, us, ys, ps);
const hk_model_class hk_elastoplastic_rot_class = HK_EP_CLASS("elastoplastic_rot", xs_rot, us_rot, ys_rot, ps_rot);
