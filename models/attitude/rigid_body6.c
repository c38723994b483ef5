/* rigid_body6.c - seed §7.3 (catalogue models-ch6-13.md §3.1). */
#include "attitude/rigid_body6.h"

#include "model_util.h"

#define P_VARS                                                                                       \
  {"p1", "m", -3e4, 3e4, 0, 1, HK_X_OTHER}, {"p2", "m", -3e4, 3e4, 0, 1, HK_X_OTHER},                \
      {"p3", "m", -3e4, 3e4, 0, 1, HK_X_OTHER}
#define V_VARS                                                                                       \
  {"v1", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}, {"v2", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},            \
      {"v3", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}

static const hk_var xs[] = {P_VARS, V_VARS, HK_RB_VARS_Q, HK_RB_VARS_W};
static const hk_var us[] = {
    {"F1", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F2", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F3", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
    HK_RB_VARS_TAU,
};
static const hk_var ys[] = {
    HK_RB_VARS_W,
    {"f1", "m/s^2", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"f2", "m/s^2", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"f3", "m/s^2", -1e4, 1e4, 0, 1, HK_X_OTHER},
    HK_RB_VARS_Q,
    P_VARS,
    V_VARS,
};
static const hk_var ps[] = {
    {"m", "kg", 1e-6, 1e6, 1, 1, HK_X_OTHER},
    HK_RB_PARS_J(1, 2, 3),
    {"g", "m/s^2", 0, 100, 9.81, 1, HK_X_OTHER},
    HK_RB_PARS_NORM,
};
/* f1..f3 feed through from F1..F3 */
static const uint32_t feed[] = {0, 0, 0, 1u << 0, 1u << 1, 1u << 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_body6 *m = inst;
  hk_status st = hk_rb_inertia_init(&m->in, p + 1, 1.0, msg);
  if (st == HK_OK) st = hk_rb_norm_init(&m->norm, p[8], p[9], msg);
  if (st == HK_OK) st = hk_rb_gain_init(&m->kf, 1.0 / p[0], "1/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->g, p[7], "g", msg);
  m->m = p[0], m->gd = p[7];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_rigid_body6_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_rigid_body6_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_rigid_body6 *m = inst;
  enum { NX = 13, NU = 6, NY = 16 };
  (void)d;
  hk_rb_zero_partials(fx, fu, yx, yu, NX, NU, NY);
  for (int i = 0; i < 3; i++) fx[NX * i + 3 + i] = HK_R(1);
  /* d(R(q) a)/dq = dR(qbar)^T a/dqbar diag(1, -1, -1, -1); d(R(q) a)/dF = R(q)/m */
  const hk_real *q = x + 6;
  hk_real qb[4] = {q[0], hk_neg(q[1]), hk_neg(q[2]), hk_neg(q[3])}, a[3], P[12];
  for (int i = 0; i < 3; i++) a[i] = hk_rb_gain_mul(m->kf, u[i]);
  hk_rb_qrot_t_dq(qb, a, P);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 4; j++) fx[NX * (3 + i) + 6 + j] = j ? hk_neg(P[4 * i + j]) : P[4 * i];
  for (int j = 0; j < 3; j++) {
    hk_real e[3] = {HK_R(0), HK_R(0), HK_R(0)}, c[3];
    e[j] = hk_rb_gain_mul(m->kf, HK_R(1));
    hk_rb_qrot(q, 1, e, c);
    for (int i = 0; i < 3; i++) fu[NU * (3 + i) + j] = c[i];
  }
  hk_rb_qkin_dq(&m->norm, q, x + 10, fx + 6 * NX + 6, NX);
  hk_rb_qkin_dw(q, fx + 6 * NX + 10, NX);
  hk_real g[3];
  hk_rb_gyro(&m->in, x + 10, g, fx + 10 * NX + 10, NX);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) fu[NU * (10 + i) + 3 + j] = hk_rb_gain_mul(m->in.kt, m->in.a[3 * i + j]);
  for (int i = 0; i < 3; i++) yx[NX * i + 10 + i] = HK_R(1);
  for (int i = 0; i < 3; i++) yu[NU * (3 + i) + i] = hk_rb_gain_mul(m->kf, HK_R(1));
  for (int i = 0; i < 4; i++) yx[NX * (6 + i) + 6 + i] = HK_R(1);
  for (int i = 0; i < 6; i++) yx[NX * (10 + i) + i] = HK_R(1);
}

static void project(const void *inst, hk_real *x) {
  const hk_rigid_body6 *m = inst;
  hk_rb_project(&m->norm, x + 6);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_rigid_body6 *m = inst;
  (void)d;
  double w[3], e = 0;
  for (int i = 0; i < 3; i++) {
    double v = hk_to_double(x[3 + i]);
    e += 0.5 * m->m * v * v;
    w[i] = hk_to_double(x[10 + i]);
  }
  return e + hk_rb_kinetic(&m->in, w) + m->m * m->gd * hk_to_double(x[2]);
}

const hk_model_class hk_rigid_body6_class = {
    .name = "rigid_body6",
    .section = "§7.3 (ch6-13 §3.1)",
    .header = "attitude/rigid_body6.h",
    .cname = "rigid_body6",
    .nx = 13, .nu = 6, .ny = 16, .np = 10, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .feedthrough = feed,
    .size = sizeof(hk_rigid_body6),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .project = project,
    .energy = energy,
};
