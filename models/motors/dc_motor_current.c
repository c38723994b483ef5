/* dc_motor_current.c - seed §3.4 (E6): the ideal current loop and the one with a lag. */
#include "motors/dc_motor_current.h"

static const hk_var xs_i[] = {
    {"w_m", "rad/s", -100, 100, 0, 1, HK_X_VEL}, /* per-unit of w_n (xscale) */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
};
static const hk_var xs_l[] = {
    {"i_a", "A", -100, 100, 0, 1, HK_X_OTHER},   /* per-unit of I_n (xscale) */
    {"w_m", "rad/s", -100, 100, 0, 1, HK_X_OTHER}, /* per-unit of w_n (xscale) */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var us[] = {
    {"i_d", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_L", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys_i[] = {
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* the servo4 motor's K_T and J_m; w_n = 300 rad/s, I_n = 10 A, a 1 ms current loop */
static const hk_var ps[] = {
    {"K_T", "N m/A", 1e-9, 1e3, 0.05, 1, HK_X_OTHER},
    {"J_m", "kg m^2", 1e-12, 1e6, 1e-4, 1, HK_X_OTHER},
    {"B_m", "N m s/rad", 0, 1e6, 0, 1, HK_X_OTHER},
    {"w_n", "rad/s", 1e-3, 1e6, 300, 1, HK_X_OTHER},
    {"T_i", "s", 1e-7, 1e3, 1e-3, 1, HK_X_OTHER},
    {"I_n", "A", 1e-6, 1e6, 10, 1, HK_X_OTHER},
};
static const char *const dn[] = {"theta_m_rev"};

static hk_status init_common(hk_dc_motor_current *m, const double *p, hk_msg *msg) {
  double kt = p[0], j = p[1], wn = p[3];
  hk_status st = hk_coef_check(&m->c_i, kt / (j * wn), "K_T/(J_m w_n)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->b_j, p[2] / j, "B_m/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_l, 1 / (j * wn), "1/(J_m w_n)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_th, wn / HK_TURN, "w_n/(2 pi)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->w_b, wn, "w_n", msg);
  m->j = j;
  m->wb = wn;
  m->ib = 1;
  return st;
}

static hk_status init_ideal(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor_current *m = inst;
  hk_status st = init_common(m, p, msg);
  m->c_il = m->c_d = m->a_i = m->i_b = m->t_b = HK_R(0);
  return st;
}

static hk_status init_lag(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor_current *m = inst;
  double kt = p[0], j = p[1], wn = p[3], ti = p[4], in = p[5];
  hk_status st = init_common(m, p, msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_il, kt * in / (j * wn), "K_T I_n/(J_m w_n)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_d, 1 / (in * ti), "1/(I_n T_i)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->a_i, 1 / ti, "1/T_i", msg);
  if (st == HK_OK) st = hk_coef_check(&m->i_b, in, "I_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->t_b, kt * in, "K_T I_n", msg);
  m->ib = in;
  return st;
}

static void outputs_i(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dc_motor_current_y(inst, x, d, u, y);
}
static void derivs_i(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dc_motor_current_dx(inst, x, d, u, dx);
}
static void outputs_l(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dc_motor_current_lag_y(inst, x, d, u, y);
}
static void derivs_l(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dc_motor_current_lag_dx(inst, x, d, u, dx);
}

static void partials_i(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                       hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dc_motor_current *m = inst;
  const hk_real z = HK_R(0);
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->b_j), fx[1] = z, fx[2] = m->c_th, fx[3] = z;
  fu[0] = m->c_i, fu[1] = hk_neg(m->c_l), fu[2] = z, fu[3] = z;
  yx[0] = m->w_b, yx[1] = z, yx[2] = z, yx[3] = HK_R(1);
  for (int i = 0; i < 4; i++) yu[i] = z;
}

static void partials_l(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                       hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dc_motor_current *m = inst;
  const hk_real z = HK_R(0);
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 9; i++) fx[i] = z;
  fx[0] = hk_neg(m->a_i), fx[3] = m->c_il, fx[4] = hk_neg(m->b_j), fx[7] = m->c_th;
  for (int i = 0; i < 6; i++) fu[i] = z;
  fu[0] = m->c_d, fu[3] = hk_neg(m->c_l);
  for (int i = 0; i < 12; i++) yx[i] = z;
  yx[0] = m->i_b, yx[4] = m->w_b, yx[8] = HK_R(1), yx[9] = m->t_b;
  for (int i = 0; i < 8; i++) yu[i] = z;
}

static void update_i(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[1], &d[0]);
}
static void update_l(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[2], &d[0]);
}

static double energy_i(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_dc_motor_current *m = inst;
  (void)d;
  double w = m->wb * hk_to_double(x[0]);
  return 0.5 * m->j * w * w;
}
static double energy_l(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return energy_i(inst, x + 1, d);
}

static double xscale_i(const void *inst, int i) { return i == 0 ? ((const hk_dc_motor_current *)inst)->wb : HK_TURN; }
static double xscale_l(const void *inst, int i) {
  const hk_dc_motor_current *m = inst;
  return i == 0 ? m->ib : i == 1 ? m->wb : HK_TURN;
}

const hk_model_class hk_dc_motor_current_class = {
    .name = "dc_motor_current",
    .section = "§3.4 (E6)",
    .header = "motors/dc_motor_current.h",
    .cname = "dc_motor_current",
    .nx = 2, .nu = 2, .ny = 2, .np = 4, .nd = 1,
    .x = xs_i, .u = us, .y = ys_i, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_dc_motor_current),
    .init = init_ideal,
    .outputs = outputs_i,
    .derivs = derivs_i,
    .partials = partials_i,
    .update = update_i,
    .energy = energy_i,
    .xscale = xscale_i,
};

const hk_model_class hk_dc_motor_current_lag_class = {
    .name = "dc_motor_current_lag",
    .section = "§3.4 (E6), current loop with lag T_i",
    .header = "motors/dc_motor_current.h",
    .cname = "dc_motor_current_lag",
    .nx = 3, .nu = 2, .ny = 4, .np = 6, .nd = 1,
    .x = xs_l, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_dc_motor_current),
    .init = init_lag,
    .outputs = outputs_l,
    .derivs = derivs_l,
    .partials = partials_l,
    .update = update_l,
    .energy = energy_l,
    .xscale = xscale_l,
};
