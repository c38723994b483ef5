/* flow_control.c - seed §4.2.8 (H6), reduced compensator dynamics (4.54). */
#include "hydraulics/flow_control.h"

static const hk_var xs[] = {
    {"x_c", "1", -0.5, 1.5, 1, 1, HK_X_OTHER},
    {"v_c", "1/s", -100, 100, 0, 1, HK_X_OTHER}, /* per-unit of w_b (xscale) */
};
static const hk_var us[] = {
    {"x_v", "1", -1.5, 1.5, 0.5, 1, HK_X_OTHER},
    {"p_1", "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_2", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"q", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
    {"p_c", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
};
/* nominal [illustrative]: compensator A_c = 1 cm^2 set to 10 bar (F_c0 = 100 N), K_c = 2e4 N/m,
 * m_c = 10 g (w_c = 1414 rad/s), C_3 = C_4 = 5e-10 m^3/(s Pa) (zeta_c = 1.41); main and
 * compensator ports b = 20 mm over 0.5 mm; the seed's oil; 200 bar base */
static const hk_var ps[] = {
    {"m_c", "kg", 1e-5, 10, 0.01, 1, HK_X_OTHER},
    {"K_c", "N/m", 0, 1e8, 2e4, 1, HK_X_OTHER},
    {"F_c0", "N", 1e-3, 1e6, 100, 1, HK_X_OTHER},
    {"A_c", "m^2", 1e-8, 0.1, 1e-4, 1, HK_X_OTHER},
    {"C_3", "m^3/(s Pa)", 1e-16, 1e-6, 5e-10, 1, HK_X_OTHER},
    {"C_4", "m^3/(s Pa)", 1e-16, 1e-6, 5e-10, 1, HK_X_OTHER},
    {"b", "m", 1e-5, 1, 0.02, 1, HK_X_OTHER},
    {"x_vmax", "m", 1e-6, 0.1, 5e-4, 1, HK_X_OTHER},
    {"b_c", "m", 1e-5, 1, 0.02, 1, HK_X_OTHER},
    {"x_cmax", "m", 1e-6, 0.1, 5e-4, 1, HK_X_OTHER},
    {"C_d", "1", 0.01, 1, HK_HYD_CD, 1, HK_X_OTHER},
    {"rho", "kg/m^3", 100, 2e4, HK_HYD_RHO, 1, HK_X_OTHER},
    {"nu", "m^2/s", 1e-8, 1e-2, HK_HYD_NU, 1, HK_X_OTHER},
    {"Re_tr", "1", 1, 1e5, HK_HYD_RE_TR, 1, HK_X_OTHER},
    {"p_b", "Pa", 1e4, 1e9, 2e7, 1, HK_X_OTHER},
};
static const char *const dn[] = {"stop"};
static const uint32_t ft[] = {7, 7};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_flow_control *m = inst;
  double am = p[6] * p[7], fb = p[3] * p[14], wb = hk_dsqrt(fb / (p[0] * p[9]));
  hk_status st = hk_hyd_orif_init(&m->o, am, p[14], p[13], p[11], p[12], p[10], msg);
  if (st == HK_OK) st = hk_coef_check(&m->wb, wb, "w_b = sqrt(A_c p_b/(m_c x_cmax))", msg);
  if (st == HK_OK) st = hk_coef_check(&m->f0, p[2] / fb, "F_c0/(A_c p_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->kk, p[1] * p[9] / fb, "K_c x_cmax/(A_c p_b)", msg);
  if (st == HK_OK)
    st = hk_coef_check(&m->cv, p[3] * p[3] * (p[4] + p[5]) / (p[4] * p[5] * p[0]), "A_c^2 (C_3 + C_4)/(C_3 C_4 m_c)",
                       msg);
  if (st == HK_OK) st = hk_coef_check(&m->g, p[8] * p[9] / am, "b_c x_cmax/(b x_vmax)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, p[14] / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ky, hk_hyd_qb(p[10], am, p[14], p[11]) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  m->wbd = wb;
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_flow_control_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_flow_control_dx(inst, x, d, u, dx);
}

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
    .name = "flow_control",
    .section = "§4.2.8 (H6)",
    .header = "hydraulics/flow_control.h",
    .cname = "flow_control",
    .nx = 2, .nu = 3, .ny = 2, .np = 15, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .feedthrough = ft,
    .size = sizeof(hk_flow_control),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .xscale = xscale,
};
