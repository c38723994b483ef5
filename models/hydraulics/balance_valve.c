/* balance_valve.c - seed §4.2.9 (H7). */
#include "hydraulics/balance_valve.h"

static const hk_var us[] = {
    {"p_1", "Pa", -1e4, 1e4, 150, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_2", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_p", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"q_1", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
    {"x_v", "1", 0, 1, 0, 1, HK_X_OTHER},
    {"q_21", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
};
/* nominal [illustrative]: spring end A = 2 cm^2, pilot A_p = 0.5 cm^2 (R = 1/3), opening at
 * p_0 = 200 bar (F_0 = 3000 N), fully open 10 bar above (K = 3e5 N/m, x_vmax = 0.5 mm), b = 20 mm,
 * check path 1e-5 m^2, the seed's oil, 200 bar base */
static const hk_var ps[] = {
    {"A", "m^2", 1e-8, 1, 2e-4, 1, HK_X_OTHER},
    {"A_p", "m^2", 0, 1, 5e-5, 1, HK_X_OTHER},
    {"F_0", "N", 0, 1e7, 3000, 1, HK_X_OTHER},
    {"K", "N/m", 1, 1e10, 3e5, 1, HK_X_OTHER},
    {"b", "m", 1e-5, 1, 0.02, 1, HK_X_OTHER},
    {"x_vmax", "m", 1e-6, 0.1, 5e-4, 1, HK_X_OTHER},
    {"A_c", "m^2", 1e-9, 1, 1e-5, 1, HK_X_OTHER},
    {"C_d", "1", 0.01, 1, HK_HYD_CD, 1, HK_X_OTHER},
    {"rho", "kg/m^3", 100, 2e4, HK_HYD_RHO, 1, HK_X_OTHER},
    {"nu", "m^2/s", 1e-8, 1e-2, HK_HYD_NU, 1, HK_X_OTHER},
    {"Re_tr", "1", 1, 1e5, HK_HYD_RE_TR, 1, HK_X_OTHER},
    {"p_b", "Pa", 1e4, 1e9, 2e7, 1, HK_X_OTHER},
};
static const uint32_t ft[] = {7, 7, 7};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_balance_valve *m = inst;
  double ar = p[0] - p[1], am = p[4] * p[5];
  if (!(ar > 0)) {
    hk_msgf(msg, "A_p = %g m^2 must be smaller than A = %g m^2 (A_r = A - A_p > 0, (4.58))", p[1], p[0]);
    return HK_EINVAL;
  }
  hk_status st = hk_hyd_orif_init(&m->o, am, p[11], p[10], p[8], p[9], p[7], msg);
  if (st == HK_OK) st = hk_coef_check(&m->ks, ar * p[11] / (p[3] * p[5]), "A_r p_b/(K x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->p0, p[2] / (ar * p[11]), "F_0/(A_r p_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->rp, p[1] / ar, "R = A_p/A_r", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ack, p[6] / am, "A_c/(b x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, p[11] / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ky, hk_hyd_qb(p[7], am, p[11], p[8]) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_balance_valve_y(inst, x, d, u, y);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_balance_valve *m = inst;
  hk_real arg, a = hk_balance_valve_open(m, u, &arg), dp = hk_div(hk_sub(u[0], u[1]), m->pb), qa, qd;
  (void)x, (void)d, (void)fx, (void)fu, (void)yx;
  bool back = hk_lt(dp, HK_R(0));
  hk_hyd_orif_q(&m->o, back ? m->ack : a, dp, &qa, &qd);
  /* opening per bar of (p_1, p_2, p_p) while the spool is between its clamps */
  bool free = hk_gt(arg, HK_R(0)) && hk_lt(arg, HK_R(1));
  hk_real k = free ? hk_div(m->ks, m->pb) : HK_R(0);
  const hk_real da[3] = {k, hk_neg(hk_add(k, hk_mul(k, m->rp))), hk_mul(k, m->rp)};
  hk_real g = hk_div(qd, m->pb);
  for (int j = 0; j < 3; j++) {
    hk_real v = back ? HK_R(0) : hk_mul(qa, da[j]);
    if (j == 0) v = hk_add(v, g);
    if (j == 1) v = hk_sub(v, g);
    yu[j] = hk_mul(m->ky, v);
    yu[3 + j] = da[j];
    yu[6 + j] = hk_neg(yu[j]);
  }
}

const hk_model_class hk_balance_valve_class = {
    .name = "balance_valve",
    .section = "§4.2.9 (H7)",
    .header = "hydraulics/balance_valve.h",
    .cname = "balance_valve",
    .nx = 0, .nu = 3, .ny = 3, .np = 12, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = ft,
    .size = sizeof(hk_balance_valve),
    .init = init,
    .outputs = outputs,
    .partials = partials,
};
