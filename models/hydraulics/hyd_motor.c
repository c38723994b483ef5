/* hyd_motor.c - seed §4.3.2, catalogue H9 (4.69)-(4.75). */
#include "hydraulics/hyd_motor.h"

#include "model_util.h"

static const hk_var xs[] = {
    HK_HACT_X_P("p1", 0.5), /* base p_s (xscale) */
    HK_HACT_X_P("p2", 0.5),
    {"w", "rad/s", -3e4, 3e4, 0, 1, HK_X_VEL},
    {"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_POS},
    HK_HACT_X_VADD, /* base V1 p_s/beta (xscale) */
};
static const hk_var us[] = {
    HK_HACT_U_Q("q1"),
    HK_HACT_U_Q("q2"),
    {"T_L", "N m", -3e4, 3e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    HK_HACT_Y_P("p1", 50),
    HK_HACT_Y_P("p2", 50),
    {"w", "rad/s", -3e4, 3e4, 0, 1, HK_X_OTHER},
    {"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"T", "N m", -3e4, 3e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {
    {"D_m", "m3/rad", 1e-9, 1e-2, 1e-5, 1, HK_X_OTHER},
    {"V1", "m3", 1e-8, 10, 1e-4, 1, HK_X_OTHER},
    {"V2", "m3", 1e-8, 10, 1e-4, 1, HK_X_OTHER},
    HK_HACT_P_BETA,
    {"C_im", "m3/(s Pa)", 0, 1e-6, 4e-12, 1, HK_X_OTHER},
    {"C_em", "m3/(s Pa)", 0, 1e-6, 0, 1, HK_X_OTHER},
    {"J", "kg m2", 1e-7, 1e4, 0.0125, 1, HK_X_OTHER},
    {"B", "N m s/rad", 0, 1e5, 0, 1, HK_X_OTHER},
    HK_HACT_P_PS,
    HK_HACT_P_FLOOR,
};
static const char *const dn[] = {"rev", "clamps"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_hyd_motor *m = inst;
  double Dm = p[0], V1 = p[1], V2 = p[2], be = p[3], Ci = p[4], Ce = p[5], J = p[6], B = p[7], ps_ = p[8];
  if (hk_hact_check_floor(p[9], ps_, msg) != HK_OK) return HK_EINVAL;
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
  if (st == HK_OK) st = hk_coef_check(&m->floor, p[9] / ps_, "p_floor/p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->w2, V2 / V1, "V2/V1", msg);
  m->kth = HK_R(0.15915494309189535);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_hyd_motor_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_hyd_motor_dx(inst, x, d, u, dx);
}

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
    .name = "hyd_motor",
    .section = "§4.3.2 (H9)",
    .header = "hydraulics/hyd_motor.h",
    .cname = "hyd_motor",
    .nx = 5, .nu = 3, .ny = 5, .np = 10, .nd = 2,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_hyd_motor),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
