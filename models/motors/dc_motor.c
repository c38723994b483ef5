/* dc_motor.c - seed §3.3 (E5). */
#include "motors/dc_motor.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var us[] = {
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_L", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal values: the servo4 reference plant of ANCHORS.md */
static const hk_var ps[] = {
    {"R_a", "ohm", 1e-6, 1e6, 1.0, 1, HK_X_OTHER},
    {"L_a", "H", 1e-9, 1e3, 1e-3, 1, HK_X_OTHER},
    {"K", "N m/A", 1e-9, 1e3, 0.05, 1, HK_X_OTHER},
    {"J_m", "kg m^2", 1e-12, 1e6, 1e-4, 1, HK_X_OTHER},
    {"B_m", "N m s/rad", 0, 1e6, 0, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor *m = inst;
  hk_status st = hk_coef_check(&m->r_l, p[0] / p[1], "R_a/L_a", msg);
  if (st == HK_OK) st = hk_coef_check(&m->k_l, p[2] / p[1], "K/L_a", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_l, 1 / p[1], "1/L_a", msg);
  if (st == HK_OK) st = hk_coef_check(&m->k_j, p[2] / p[3], "K/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->b_j, p[4] / p[3], "B_m/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_j, 1 / p[3], "1/J_m", msg);
  m->l = p[1];
  m->j = p[3];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dc_motor_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dc_motor_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dc_motor *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->r_l), fx[1] = hk_neg(m->k_l);
  fx[2] = m->k_j, fx[3] = hk_neg(m->b_j);
  fu[0] = m->inv_l, fu[1] = HK_R(0);
  fu[2] = HK_R(0), fu[3] = hk_neg(m->inv_j);
  yx[0] = HK_R(1), yx[1] = HK_R(0), yx[2] = HK_R(0), yx[3] = HK_R(1);
  for (int i = 0; i < 4; i++) yu[i] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_dc_motor *m = inst;
  (void)d;
  double i = hk_to_double(x[0]), w = hk_to_double(x[1]);
  return 0.5 * m->l * i * i + 0.5 * m->j * w * w;
}

const hk_model_class hk_dc_motor_class = {
    .name = "dc_motor",
    .section = "§3.3 (E5)",
    .header = "motors/dc_motor.h",
    .cname = "dc_motor",
    .nx = 2, .nu = 2, .ny = 2, .np = 5, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_dc_motor),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
};
