/* inertia.c - seed §3.2.2 (E1). */
#include "mechanics/inertia.h"

#include "model_util.h"

static const hk_var xs[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL}};
static const hk_var us[] = {{"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ps[] = {
    {"J", "kg m^2", 1e-12, 1e6, 1e-3, 1, HK_X_OTHER},
    {"B", "N m s/rad", 0, 1e6, 1e-3, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_inertia *m = inst;
  hk_status st = hk_coef_check(&m->inv_j, 1 / p[0], "1/J", msg);
  if (st == HK_OK) st = hk_coef_check(&m->b_j, p[1] / p[0], "B/J", msg);
  m->j = p[0];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_inertia_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_inertia_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_inertia *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->b_j);
  fu[0] = m->inv_j;
  yx[0] = HK_R(1);
  yu[0] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_inertia *m = inst;
  (void)d;
  double w = hk_to_double(x[0]);
  return 0.5 * m->j * w * w;
}

const hk_model_class hk_inertia_class = {
    .name = "inertia",
    .section = "§3.2.2 (E1)",
    .header = "mechanics/inertia.h",
    .cname = "inertia",
    .nx = 1, .nu = 1, .ny = 1, .np = 2, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_inertia),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
};
