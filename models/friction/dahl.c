/* dahl.c - seed §5.3.2-5.3.3 (F4). */
#include "friction/dahl.h"

#include <math.h>

#include "model_util.h"

static const hk_var xs[] = {{"Fd", "N", -2, 2, 0, 1, HK_X_OTHER}}; /* F* = F/F_c, base F_c: xscale */
static const hk_var us[] = {{"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys[] = {{"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER}};
/* nominal: Figure 5.6 */
static const hk_var ps[] = {
    {"sigma", "N/m", 1e-9, 1e12, 0.5, 1, HK_X_OTHER},
    {"F_c", "N", 1e-9, 1e6, 2.0, 1, HK_X_OTHER},
};
static const hk_var xs_rot[] = {{"Td", "N m", -2, 2, 0, 1, HK_X_OTHER}};
static const hk_var us_rot[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys_rot[] = {{"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ps_rot[] = {
    {"sigma", "N m/rad", 1e-9, 1e12, 0.5, 1, HK_X_OTHER},
    {"F_c", "N m", 1e-9, 1e6, 2.0, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_dahl *m = inst;
  double k = p[0] / p[1];
  double hi = hk_dpow2_sqrt(k); /* a power of two: exact scaling */
  hk_status st = hk_coef_check(&m->k_hi, hi, "sigma/F_c (factor 1)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->k_lo, k / hi, "sigma/F_c (factor 2)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fc, p[1], "F_c", msg);
  m->sigma = p[0];
  m->fc_si = p[1];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dahl_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dahl_dx(inst, x, d, u, dx);
}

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

#define HK_DAHL_CLASS(NAME, X, U, Y, P)                                                        \
  {                                                                                          \
    .name = NAME, .section = "§5.3.2-5.3.3 (F4)", .header = "friction/dahl.h", .cname = "dahl", \
    .nx = 1, .nu = 1, .ny = 1, .np = 2, .nd = 0, .x = X, .u = U, .y = Y, .p = P,              \
    .size = sizeof(hk_dahl), .init = init, .outputs = outputs, .derivs = derivs, .partials = partials, \
    .energy = energy, .xscale = xscale,                                                       \
  }

const hk_model_class hk_dahl_class = HK_DAHL_CLASS("dahl", xs, us, ys, ps);
const hk_model_class hk_dahl_rot_class = HK_DAHL_CLASS("dahl_rot", xs_rot, us_rot, ys_rot, ps_rot);
