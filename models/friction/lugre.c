/* lugre.c - seed §5.3.4-5.3.5 (F6). */
#include "friction/lugre.h"

#include "model_util.h"

static const hk_var xs[] = {HK_BRISTLE_X}, us[] = {HK_BRISTLE_U}, ys[] = {HK_BRISTLE_Y};
static const hk_var ps[] = {HK_BRISTLE_PARAMS};
static const hk_var xs_rot[] = {HK_BRISTLE_X_ROT}, us_rot[] = {HK_BRISTLE_U_ROT}, ys_rot[] = {HK_BRISTLE_Y_ROT};
static const hk_var ps_rot[] = {HK_BRISTLE_PARAMS_ROT};
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_lugre *m = inst;
  return hk_bristle_init(&m->b, p, msg);
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_lugre_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_lugre_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_lugre *m = inst;
  (void)d;
  hk_bristle_pt q = hk_bristle_at(&m->b, x[0], u[0]);
  hk_real iz, iv;
  hk_bristle_dinner(&m->b, &q, HK_R(1), HK_R(0), HK_R(0), u[0], &iz, &iv);
  hk_bristle_partials(&m->b, iz, iv, fx, fu, yx, yu);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_bristle_energy(&((const hk_lugre *)inst)->b, x[0]);
}

static double xscale(const void *inst, int i) {
  (void)i;
  return hk_bristle_zbase(&((const hk_lugre *)inst)->b);
}

#define HK_LUGRE_CLASS(NAME, X, U, Y, P)                                                      \
  {                                                                                         \
    .name = NAME, .section = "§5.3.4-5.3.5 (F6)", .header = "friction/lugre.h", .cname = "lugre", \
    .nx = 1, .nu = 1, .ny = 1, .np = 6, .nd = 0, .x = X, .u = U, .y = Y, .p = P, .feedthrough = feed, \
    .size = sizeof(hk_lugre), .init = init, .outputs = outputs, .derivs = derivs, .partials = partials, \
    .energy = energy, .xscale = xscale,                                                      \
  }

const hk_model_class hk_lugre_class = HK_LUGRE_CLASS("lugre", xs, us, ys, ps);
const hk_model_class hk_lugre_rot_class = HK_LUGRE_CLASS("lugre_rot", xs_rot, us_rot, ys_rot, ps_rot);
