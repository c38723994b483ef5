/* pump_drive.c - the book's §4.4.5, §4.7.2, (4.316)-(4.318). */
#include "hydraulics/pump_drive.h"

#include "model_util.h"

HK_MODEL_TABLES(pump_drive, HK_PUMP_DRIVE);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_pump_drive *m = inst;
  const hk_pump_drive_params *pp = HK_PARAMS(pump_drive, p);
  double Dp = pp->D_pmax, Dm = pp->D_m, V1 = pp->V1, be = pp->beta, C1 = pp->C_1, Jp = pp->J_p, Jm = pp->J_m,
         ps_ = pp->p_s;
  if (hk_hact_check_floor(pp->p_floor, ps_, msg) != HK_OK) return HK_EINVAL;
  m->V1 = V1, m->beta = be, m->p_s = ps_, m->Jp = Jp, m->Jm = Jm;
  hk_status st = hk_coef_check(&m->dpx, be * Dp / (V1 * ps_), "beta D_pmax/(V1 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->dm, be * Dm / (V1 * ps_), "beta D_m/(V1 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c1, be * C1 / V1, "beta C_1/V1", msg);
  if (st == HK_OK) st = hk_coef_check(&m->tp, Dp * ps_ / Jp, "D_pmax p_s/J_p", msg);
  if (st == HK_OK) st = hk_coef_check(&m->bp, pp->B_p / Jp, "B_p/J_p", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ijp, 1 / Jp, "1/J_p", msg);
  if (st == HK_OK) st = hk_coef_check(&m->tm, Dm * ps_ / Jm, "D_m p_s/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->bm, pp->B_m / Jm, "B_m/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ijm, 1 / Jm, "1/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->yp, ps_ / HK_HACT_P_BASE, "p_s/P_B", msg);
  if (st == HK_OK) st = hk_coef_check(&m->floor, pp->p_floor / ps_, "p_floor/p_s", msg);
  m->kth = HK_R(0.15915494309189535);
  return st;
}

HK_MODEL_SHIMS(pump_drive)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_pump_drive *m = inst;
  (void)d;
  for (int i = 0; i < 25; i++) fx[i] = HK_R(0);
  for (int i = 0; i < 15; i++) fu[i] = HK_R(0);
  for (int i = 0; i < 20; i++) yx[i] = HK_R(0);
  for (int i = 0; i < 12; i++) yu[i] = HK_R(0);
  fx[0] = hk_neg(m->c1), fx[1] = hk_mul(m->dpx, u[1]), fx[2] = hk_neg(m->dm);
  fx[5] = hk_neg(hk_mul(m->tp, u[1])), fx[6] = hk_neg(m->bp);
  fx[10] = m->tm, fx[12] = hk_neg(m->bm);
  fx[17] = m->kth;
  fu[1] = hk_mul(m->dpx, x[1]);
  fu[3] = m->ijp, fu[4] = hk_neg(hk_mul(m->tp, x[0]));
  fu[8] = hk_neg(m->ijm);
  yx[0] = m->yp, yx[6] = HK_R(1), yx[12] = HK_R(1), yx[18] = HK_R(1);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_pump_drive *m = inst;
  (void)u;
  hk_wrap_turns(&x[3], &d[0]);
  hk_hact_clamp(&x[0], m->floor, HK_R(1), &x[4], &d[1]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_pump_drive *m = inst;
  (void)d;
  double p1 = hk_to_double(x[0]) * m->p_s, wp = hk_to_double(x[1]), wm = hk_to_double(x[2]);
  return 0.5 * m->V1 * p1 * p1 / m->beta + 0.5 * m->Jp * wp * wp + 0.5 * m->Jm * wm * wm;
}

static double xscale(const void *inst, int i) {
  const hk_pump_drive *m = inst;
  if (i == 0) return m->p_s;
  if (i == 3) return HK_TURN;
  if (i == 4) return m->V1 * m->p_s / m->beta;
  return 1;
}

const hk_model_class hk_pump_drive_class = {
    HK_MODEL_BASE(pump_drive, pump_drive),
    HK_MODEL_FUNCS(pump_drive),
    .section = "§4.4.5, §4.7.2",
    .header = "hydraulics/pump_drive.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
