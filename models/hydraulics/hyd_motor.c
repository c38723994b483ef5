/* hyd_motor.c - the book's §4.3.2, (4.69)-(4.75). */
#include "hydraulics/hyd_motor.h"

#include "model_util.h"

HK_MODEL_TABLES(hyd_motor, HK_HYD_MOTOR);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_hyd_motor *m = inst;
  const hk_hyd_motor_params *pp = HK_PARAMS(hyd_motor, p);
  double Dm = pp->D_m, V1 = pp->V1, V2 = pp->V2, be = pp->beta, Ci = pp->C_im, Ce = pp->C_em, J = pp->J, B = pp->B,
         ps_ = pp->p_s;
  if (hk_hact_check_floor(pp->p_floor, ps_, msg) != HK_OK) return HK_EINVAL;
  m->V1 = V1, m->V2 = V2, m->beta = be, m->p_s = ps_, m->J = J;
  hk_status st = hk_coef_check(&m->a1, be * HK_HACT_Q_BASE / (V1 * ps_), "beta q_B/(V1 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->a2, be * HK_HACT_Q_BASE / (V2 * ps_), "beta q_B/(V2 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->li1, be * Ci / V1, "beta C_im/V1", msg);
  if (st == HK_OK) st = hk_coef_check(&m->li2, be * Ci / V2, "beta C_im/V2", msg);
  if (st == HK_OK) st = hk_coef_check(&m->le1, be * Ce / V1, "beta C_em/V1", msg);
  if (st == HK_OK) st = hk_coef_check(&m->le2, be * Ce / V2, "beta C_em/V2", msg);
  if (st == HK_OK) st = hk_coef_check(&m->dm1, be * Dm / (V1 * ps_), "beta D_m/(V1 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->dm2, be * Dm / (V2 * ps_), "beta D_m/(V2 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->tq, Dm * ps_ / J, "D_m p_s/J", msg);
  if (st == HK_OK) st = hk_coef_check(&m->bj, B / J, "B/J", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ij, 1 / J, "1/J", msg);
  if (st == HK_OK) st = hk_coef_check(&m->yt, Dm * ps_, "D_m p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->yp, ps_ / HK_HACT_P_BASE, "p_s/P_B", msg);
  if (st == HK_OK) st = hk_coef_check(&m->floor, pp->p_floor / ps_, "p_floor/p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->w2, V2 / V1, "V2/V1", msg);
  m->kth = HK_R(0.15915494309189535);
  return st;
}

HK_MODEL_SHIMS(hyd_motor)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_hyd_motor *m = inst;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 25; i++) fx[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 15; i++) fu[i] = HK_R(0), yu[i] = HK_R(0);
  fx[0] = hk_neg(hk_add(m->li1, m->le1)), fx[1] = m->li1, fx[2] = hk_neg(m->dm1);
  fx[5] = m->li2, fx[6] = hk_neg(hk_add(m->li2, m->le2)), fx[7] = m->dm2;
  fx[10] = m->tq, fx[11] = hk_neg(m->tq), fx[12] = hk_neg(m->bj);
  fx[17] = m->kth;
  fu[0] = m->a1, fu[4] = hk_neg(m->a2), fu[8] = hk_neg(m->ij);
  yx[0] = m->yp, yx[6] = m->yp, yx[12] = HK_R(1), yx[18] = HK_R(1);
  yx[20] = m->yt, yx[21] = hk_neg(m->yt);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_hyd_motor *m = inst;
  (void)u;
  hk_wrap_turns(&x[3], &d[0]);
  hk_hact_clamp(&x[0], m->floor, HK_R(1), &x[4], &d[1]);
  hk_hact_clamp(&x[1], m->floor, m->w2, &x[4], &d[1]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_hyd_motor *m = inst;
  (void)d;
  double p1 = hk_to_double(x[0]) * m->p_s, p2 = hk_to_double(x[1]) * m->p_s, w = hk_to_double(x[2]);
  return 0.5 * (m->V1 * p1 * p1 + m->V2 * p2 * p2) / m->beta + 0.5 * m->J * w * w;
}

static double xscale(const void *inst, int i) {
  const hk_hyd_motor *m = inst;
  if (i <= 1) return m->p_s;
  if (i == 3) return HK_TURN;
  if (i == 4) return m->V1 * m->p_s / m->beta;
  return 1;
}

const hk_model_class hk_hyd_motor_class = {
    HK_MODEL_BASE(hyd_motor, hyd_motor),
    HK_MODEL_FUNCS(hyd_motor),
    .section = "§4.3.2",
    .header = "hydraulics/hyd_motor.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
