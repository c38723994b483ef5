/* flow_control.c - the book's §4.2.8, reduced compensator dynamics (4.54). */
#include "hydraulics/flow_control.h"

HK_MODEL_TABLES(flow_control, HK_FLOW_CONTROL);

static const uint32_t ft[] = {7, 7};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_flow_control *m = inst;
  const hk_flow_control_params *pp = HK_PARAMS(flow_control, p);
  double am = pp->b * pp->x_vmax, fb = pp->A_c * pp->p_b, wb = hk_dsqrt(fb / (pp->m_c * pp->x_cmax));
  hk_status st = hk_hyd_orif_init(&m->o, am, pp->p_b, pp->Re_tr, pp->rho, pp->nu, pp->C_d, msg);
  if (st == HK_OK) st = hk_coef_check(&m->wb, wb, "w_b = sqrt(A_c p_b/(m_c x_cmax))", msg);
  if (st == HK_OK) st = hk_coef_check(&m->f0, pp->F_c0 / fb, "F_c0/(A_c p_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->kk, pp->K_c * pp->x_cmax / fb, "K_c x_cmax/(A_c p_b)", msg);
  if (st == HK_OK)
    st = hk_coef_check(&m->cv, pp->A_c * pp->A_c * (pp->C_3 + pp->C_4) / (pp->C_3 * pp->C_4 * pp->m_c),
                       "A_c^2 (C_3 + C_4)/(C_3 C_4 m_c)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->g, pp->b_c * pp->x_cmax / am, "b_c x_cmax/(b x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, pp->p_b / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK)
    st = hk_coef_check(&m->ky, hk_hyd_qb(pp->C_d, am, pp->p_b, pp->rho) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  m->wbd = wb;
  return st;
}

HK_MODEL_SHIMS(flow_control)

/* dr/da_1 = 2 a_1 a_2^2/S^2, dr/da_2 = -2 a_2 a_1^2/S^2, S = a_1^2 + a_2^2 (0 when both closed) */
static void split_partials(hk_real a1, hk_real a2, hk_real *r1, hk_real *r2) {
  hk_real s = hk_madd(hk_mul(a1, a1), a2, a2);
  if (!hk_gt(s, HK_R(0))) {
    *r1 = HK_R(0), *r2 = HK_R(0);
    return;
  }
  hk_real k = hk_div(HK_R(2), hk_mul(s, s));
  *r1 = hk_mul(hk_mul(k, a1), hk_mul(a2, a2));
  *r2 = hk_neg(hk_mul(hk_mul(k, a2), hk_mul(a1, a1)));
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_flow_control *m = inst;
  const hk_real z = HK_R(0);
  bool vo = hk_gt(u[0], z), co = hk_gt(x[0], z);
  hk_real av = hk_max(u[0], z), ac = hk_mul(m->g, hk_max(x[0], z)), r1, r2, qa, qd;
  hk_real r = hk_flow_control_split(ac, av), d12 = hk_sub(u[1], u[2]), dp = hk_div(d12, m->pb);
  split_partials(ac, av, &r1, &r2);
  hk_real rx = co ? hk_mul(r1, m->g) : z, rv = vo ? r2 : z; /* dr/dx_c, dr/dx_v */
  for (int i = 0; i < 4; i++) fx[i] = z;
  for (int i = 0; i < 6; i++) fu[i] = z;
  if (d[0] == 0) {
    fx[1] = m->wb;
    fx[2] = hk_neg(hk_mul(m->wb, hk_madd(m->kk, dp, rx)));
    fx[3] = hk_neg(m->cv);
    fu[3] = hk_neg(hk_mul(m->wb, hk_mul(dp, rv)));
    fu[4] = hk_neg(hk_div(hk_mul(m->wb, r), m->pb));
    fu[5] = hk_neg(fu[4]);
  }
  hk_hyd_orif_q(&m->o, av, hk_mul(r, dp), &qa, &qd);
  /* q = ky Q(a_v, r dp), p_c = p_2 + r (p_1 - p_2) */
  yx[0] = hk_mul(m->ky, hk_mul(qd, hk_mul(dp, rx))), yx[1] = z;
  yx[2] = hk_mul(d12, rx), yx[3] = z;
  yu[0] = hk_mul(m->ky, hk_madd(vo ? qa : z, qd, hk_mul(dp, rv)));
  yu[1] = hk_div(hk_mul(m->ky, hk_mul(qd, r)), m->pb);
  yu[2] = hk_neg(yu[1]);
  yu[3] = hk_mul(d12, rv);
  yu[4] = r;
  yu[5] = hk_sub(HK_R(1), r);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_flow_control *m = inst;
  int32_t side = hk_hyd_stop_hit(&x[0], &x[1], HK_R(0), HK_R(1));
  d[0] = 0;
  if (side == 0) return;
  /* at a stop: held while the spring and pressure force push outward */
  hk_real r = hk_flow_control_split(hk_mul(m->g, x[0]), hk_max(u[0], HK_R(0)));
  hk_real f = hk_sub(hk_msub(m->f0, m->kk, x[0]), hk_mul(r, hk_div(hk_sub(u[1], u[2]), m->pb)));
  d[0] = hk_hyd_stop_hold(side, x[1], f);
}

static double xscale(const void *inst, int i) { return i == 1 ? ((const hk_flow_control *)inst)->wbd : 1.0; }

const hk_model_class hk_flow_control_class = {
    HK_MODEL_BASE(flow_control, flow_control),
    HK_MODEL_FUNCS(flow_control),
    .section = "§4.2.8",
    .header = "hydraulics/flow_control.h",
    .feedthrough = ft,
    .init = init,
    .partials = partials,
    .update = update,
    .xscale = xscale,
};
