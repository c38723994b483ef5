/* rigid_body6.c - the book's §7.3. */
#include "attitude/rigid_body6.h"

#include "model_util.h"

HK_MODEL_TABLES(rigid_body6, HK_RIGID_BODY6);
/* f1..f3 feed through from F1..F3 */
static const uint32_t feed[] = {0, 0, 0, 1u << 0, 1u << 1, 1u << 2, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_body6 *m = inst;
  const hk_rigid_body6_params *pp = HK_PARAMS(rigid_body6, p);
  hk_status st = hk_rb_inertia_init(&m->in, HK_RB_J_ARGS(pp), 1.0, msg);
  if (st == HK_OK) st = hk_rb_norm_init(&m->norm, pp->norm, pp->lambda, msg);
  if (st == HK_OK) st = hk_rb_gain_init(&m->kf, 1.0 / pp->m, "1/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->g, pp->g, "g", msg);
  m->m = pp->m, m->gd = pp->g;
  return st;
}

HK_MODEL_SHIMS(rigid_body6)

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
    HK_MODEL_BASE(rigid_body6, rigid_body6),
    HK_MODEL_FUNCS(rigid_body6),
    .section = "§7.3",
    .header = "attitude/rigid_body6.h",
    .feedthrough = feed,
    .init = init,
    .partials = partials,
    .project = project,
    .energy = energy,
};
