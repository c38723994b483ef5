/* valve4.c - seed §4.2.4-4.2.7 (H3, H4, H5). */
#include "hydraulics/valve4.h"

static const hk_var us[] = {
    {"x_v", "1", -1.5, 1.5, 0, 1, HK_X_OTHER},
    {"p_s", "Pa", -1e4, 1e4, 200, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_r", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_1", "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_2", "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"q_1", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
    {"q_2", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
    {"q_s", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
    {"q_r", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
};
/* nominal [illustrative]: a proportional valve, b = 20 mm, x_vmax = 0.5 mm (A_m = 1e-5 m^2, the
 * catalogue's example), critical centre, the seed's oil, 200 bar: q_b = 53.7 L/min */
static const hk_var ps[] = {
    {"b", "m", 1e-5, 1, 0.02, 1, HK_X_OTHER},
    {"x_vmax", "m", 1e-6, 0.1, 5e-4, 1, HK_X_OTHER},
    {"U", "m", 0, 0.1, 0, 1, HK_X_OTHER},
    {"C_d", "1", 0.01, 1, HK_HYD_CD, 1, HK_X_OTHER},
    {"rho", "kg/m^3", 100, 2e4, HK_HYD_RHO, 1, HK_X_OTHER},
    {"nu", "m^2/s", 1e-8, 1e-2, HK_HYD_NU, 1, HK_X_OTHER},
    {"Re_tr", "1", 1, 1e5, HK_HYD_RE_TR, 1, HK_X_OTHER},
    {"p_b", "Pa", 1e4, 1e9, 2e7, 1, HK_X_OTHER},
    {"C_lk", "m^3/(s Pa)", 0, 1e-6, 0, 1, HK_X_OTHER},
};
static const uint32_t ft[] = {31, 31, 31, 31};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_valve4 *m = inst;
  double am = p[0] * p[1], qb = hk_hyd_qb(p[3], am, p[7], p[4]);
  if (p[2] > p[1]) {
    hk_msgf(msg, "U = %g m exceeds x_vmax = %g m: the valve could not close a port", p[2], p[1]);
    return HK_EINVAL;
  }
  hk_status st = hk_hyd_orif_init(&m->o, am, p[7], p[6], p[4], p[5], p[3], msg);
  if (st == HK_OK) st = hk_coef_check(&m->u, p[2] / p[1], "U/x_vmax", msg);
  if (st == HK_OK) st = hk_coef_check(&m->kl, p[8] * p[7] / qb, "C_lk p_b/q_b", msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, p[7] / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ky, qb / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_valve4_y(inst, x, d, u, y);
}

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
    .name = "valve4",
    .section = "§4.2.4-4.2.7 (H3, H4, H5)",
    .header = "hydraulics/valve4.h",
    .cname = "valve4",
    .nx = 0, .nu = 5, .ny = 4, .np = 9, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = ft,
    .size = sizeof(hk_valve4),
    .init = init,
    .outputs = outputs,
    .partials = partials,
};
