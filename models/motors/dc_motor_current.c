/* dc_motor_current.c - the book's §3.4: the ideal current loop and the one with a lag. */
#include "motors/dc_motor_current.h"

HK_MODEL_TABLES(dc_motor_current, HK_DC_MOTOR_CURRENT);
HK_MODEL_TABLES(dc_motor_current_lag, HK_DC_MOTOR_CURRENT_LAG);

/* shared by both classes: SI K_T, J_m, B_m, w_n */
static hk_status init_common(hk_dc_motor_current *m, double kt, double j, double bm, double wn, hk_msg *msg) {
  hk_status st = hk_coef_check(&m->c_i, kt / (j * wn), "K_T/(J_m w_n)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->b_j, bm / j, "B_m/J_m", msg);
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
  const hk_dc_motor_current_params *pp = HK_PARAMS(dc_motor_current, p);
  hk_status st = init_common(m, pp->K_T, pp->J_m, pp->B_m, pp->w_n, msg);
  m->c_il = m->c_d = m->a_i = m->i_b = m->t_b = HK_R(0);
  return st;
}

static hk_status init_lag(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor_current *m = inst;
  const hk_dc_motor_current_lag_params *pp = HK_PARAMS(dc_motor_current_lag, p);
  double kt = pp->K_T, j = pp->J_m, wn = pp->w_n, ti = pp->T_i, in = pp->I_n;
  hk_status st = init_common(m, kt, j, pp->B_m, wn, msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_il, kt * in / (j * wn), "K_T I_n/(J_m w_n)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_d, 1 / (in * ti), "1/(I_n T_i)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->a_i, 1 / ti, "1/T_i", msg);
  if (st == HK_OK) st = hk_coef_check(&m->i_b, in, "I_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->t_b, kt * in, "K_T I_n", msg);
  m->ib = in;
  return st;
}

HK_MODEL_SHIMS(dc_motor_current)
HK_MODEL_SHIMS(dc_motor_current_lag)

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
    HK_MODEL_BASE(dc_motor_current, dc_motor_current),
    HK_MODEL_FUNCS(dc_motor_current),
    .section = "§3.4",
    .header = "motors/dc_motor_current.h",
    .init = init_ideal,
    .partials = partials_i,
    .update = update_i,
    .energy = energy_i,
    .xscale = xscale_i,
};

const hk_model_class hk_dc_motor_current_lag_class = {
    HK_MODEL_BASE(dc_motor_current_lag, dc_motor_current_lag),
    HK_MODEL_FUNCS(dc_motor_current_lag),
    .section = "§3.4, current loop with lag T_i",
    .header = "motors/dc_motor_current.h",
    .init = init_lag,
    .partials = partials_l,
    .update = update_l,
    .energy = energy_l,
    .xscale = xscale_l,
};
