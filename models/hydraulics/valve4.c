/* valve4.c - the book's §4.2.4-4.2.7. */
#include "hydraulics/valve4.h"

HK_MODEL_TABLES(valve4, HK_VALVE4);

static const uint32_t ft[] = {31, 31, 31, 31};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_valve4 *m = inst;
  const hk_valve4_params *pp = HK_PARAMS(valve4, p);
  double am = pp->b * pp->x_vmax, qb = hk_hyd_qb(pp->C_d, am, pp->p_b, pp->rho);
  if (pp->U > pp->x_vmax) {
    hk_msgf(msg, "U = %g m exceeds x_vmax = %g m: the valve could not close a port", pp->U, pp->x_vmax);
    return HK_EINVAL;
  }
  hk_status st = hk_hyd_orif_init(&m->o, am, pp->p_b, pp->Re_tr, pp->rho, pp->nu, pp->C_d, msg);
  if (st == HK_OK) st = hk_coef_check(&m->u, pp->U / pp->x_vmax, "U/x_vmax", msg);
  if (st == HK_OK) st = hk_coef_check(&m->kl, pp->C_lk * pp->p_b / qb, "C_lk p_b/q_b", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, pp->p_b / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ky, qb / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

HK_MODEL_Y_SHIM(valve4)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_valve4 *m = inst;
  hk_real q[4], qx[4], qd[4], g[4]; /* g: port-scaled dq/d(drop in bar) */
  (void)x, (void)d, (void)fx, (void)fu, (void)yx;
  hk_valve4_orifices(m, u, q, qx, qd);
  for (int i = 0; i < 4; i++) g[i] = hk_div(hk_mul(m->ky, qd[i]), m->pb);
  /* orifice i: drop = u[hi[i]] - u[lo[i]]; output k = sum s[k][i] q_i */
  static const int hi[4] = {1, 1, 3, 4}, lo[4] = {3, 4, 2, 2};
  static const int s[4][4] = {{1, 0, -1, 0}, {0, -1, 0, 1}, {1, 1, 0, 0}, {0, 0, 1, 1}};
  for (int k = 0; k < 4; k++) {
    hk_real r[5] = {HK_R(0), HK_R(0), HK_R(0), HK_R(0), HK_R(0)};
    for (int i = 0; i < 4; i++) {
      if (s[k][i] == 0) continue;
      hk_real gx = hk_mul(m->ky, qx[i]), gi = g[i];
      if (s[k][i] < 0) gx = hk_neg(gx), gi = hk_neg(gi);
      r[0] = hk_add(r[0], gx);
      r[hi[i]] = hk_add(r[hi[i]], gi);
      r[lo[i]] = hk_sub(r[lo[i]], gi);
    }
    for (int j = 0; j < 5; j++) yu[k * 5 + j] = r[j];
  }
}

const hk_model_class hk_valve4_class = {
    HK_MODEL_BASE(valve4, valve4),
    .section = "§4.2.4-4.2.7",
    .header = "hydraulics/valve4.h",
    .feedthrough = ft,
    .init = init,
    .outputs = hk_valve4_outputs_,
    .partials = partials,
};
