/* mass_spring_damper.c - seed §2.3.4. */
#include "mechanics/mass_spring_damper.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_POS},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
};
static const hk_var us[] = {{"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {
    {"m", "kg", 1e-6, 1e6, 1.0, 1, HK_X_OTHER},
    {"k", "N/m", 0, 1e9, 4.0, 1, HK_X_OTHER},
    {"c", "N s/m", 0, 1e9, 0.4, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_msd *m = inst;
  hk_status st = HK_OK;
  st = hk_coef_check(&m->k_m, p[1] / p[0], "k/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_m, p[2] / p[0], "c/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_m, 1 / p[0], "1/m", msg);
  m->m = p[0];
  m->k = p[1];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_msd_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_msd_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_msd *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = HK_R(0), fx[1] = HK_R(1);
  fx[2] = hk_neg(m->k_m), fx[3] = hk_neg(m->c_m);
  fu[0] = HK_R(0), fu[1] = m->inv_m;
  yx[0] = HK_R(1), yx[1] = HK_R(0), yx[2] = HK_R(0), yx[3] = HK_R(1);
  yu[0] = HK_R(0), yu[1] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_msd *m = inst;
  (void)d;
  double q = hk_to_double(x[0]), v = hk_to_double(x[1]);
  return 0.5 * m->k * q * q + 0.5 * m->m * v * v;
}

const hk_model_class hk_msd_class = {
    .name = "mass_spring_damper",
    .section = "§2.3.4",
    .header = "mechanics/mass_spring_damper.h",
    .cname = "msd",
    .nx = 2, .nu = 1, .ny = 2, .np = 3, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_msd),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
};
