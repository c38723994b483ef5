/* balance_valve.c - the book's §4.2.9. */
#include "hydraulics/balance_valve.h"

HK_MODEL_TABLES(balance_valve, HK_BALANCE_VALVE);

static const uint32_t ft[] = {7, 7, 7};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_balance_valve *m = inst;
  const hk_balance_valve_params *pp = HK_PARAMS(balance_valve, p);
  double ar = pp->A - pp->A_p, am = pp->b * pp->x_vmax;
  if (!(ar > 0)) {
    hk_msgf(msg, "A_p = %g m^2 must be smaller than A = %g m^2 (A_r = A - A_p > 0, (4.58))", pp->A_p, pp->A);
    return HK_EINVAL;
  }
  hk_status st = hk_hyd_orif_init(&m->o, am, pp->p_b, pp->Re_tr, pp->rho, pp->nu, pp->C_d, msg);
  if (st == HK_OK) st = hk_coef_check(&m->ks, ar * pp->p_b / (pp->K * pp->x_vmax), "A_r p_b/(K x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->p0, pp->F_0 / (ar * pp->p_b), "F_0/(A_r p_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->rp, pp->A_p / ar, "R = A_p/A_r", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ack, pp->A_c / am, "A_c/(b x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, pp->p_b / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK)
    st = hk_coef_check(&m->ky, hk_hyd_qb(pp->C_d, am, pp->p_b, pp->rho) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

HK_MODEL_Y_SHIM(balance_valve)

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
    HK_MODEL_BASE(balance_valve, balance_valve),
    .section = "§4.2.9",
    .header = "hydraulics/balance_valve.h",
    .feedthrough = ft,
    .init = init,
    .outputs = hk_balance_valve_outputs_,
    .partials = partials,
};
