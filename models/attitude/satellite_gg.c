/* satellite_gg.c - the book's §8.9.4-8.9.5. */
#include "attitude/satellite_gg.h"

#include "model_util.h"

HK_MODEL_TABLES(satellite_gg, HK_SATELLITE_GG);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_satellite_gg *m = inst;
  const hk_satellite_gg_params *pp = HK_PARAMS(satellite_gg, p);
  hk_status st = hk_rb_inertia_init(&m->in, HK_RB_J_ARGS(pp), pp->w0, msg);
  if (st == HK_OK) st = hk_rb_norm_init(&m->norm, pp->norm, pp->lambda, msg);
  if (st == HK_OK) st = hk_rb_gain_init(&m->w0, pp->w0, "w0", msg);
  if (st == HK_OK) st = hk_rb_gain_init(&m->w0_3, 3 * pp->w0, "3 w0", msg);
  m->w0d = pp->w0;
  return st;
}

HK_MODEL_SHIMS(satellite_gg)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  static const hk_real e2[3] = {HK_RINIT(0), HK_RINIT(1), HK_RINIT(0)};
  static const hk_real e3[3] = {HK_RINIT(0), HK_RINIT(0), HK_RINIT(1)};
  const hk_satellite_gg *m = inst;
  enum { NX = 7, NU = 3, NY = 10 };
  (void)d, (void)u;
  hk_rb_zero_partials(fx, fu, yx, yu, NX, NU, NY);
  hk_real wcb[3], Q[12], P2[12], P3[12], G[9], g[3];
  hk_satellite_gg_wcb(m, x, wcb);
  /* q rows: K(w_cb) + Q(q) w0 dc2/dq; d/dW = w0 Q(q) */
  hk_rb_qkin_dq(&m->norm, x, wcb, fx, NX);
  hk_rb_qkin_dw(x, Q, 3);
  hk_rb_qrot_t_dq(x, e2, P2);
  for (int i = 0; i < 4; i++) {
    for (int j = 0; j < 4; j++) {
      hk_real s = hk_madd(hk_madd(hk_mul(Q[3 * i], P2[j]), Q[3 * i + 1], P2[4 + j]), Q[3 * i + 2], P2[8 + j]);
      fx[NX * i + j] = hk_add(fx[NX * i + j], hk_rb_gain_mul(m->w0, s));
    }
    for (int j = 0; j < 3; j++) fx[NX * i + 4 + j] = hk_rb_gain_mul(m->w0, Q[3 * i + j]);
  }
  /* W rows: w0 G; 3 w0 A (c3^x Jn - (Jn c3)^x) dc3/dq; A/(J_max w0) */
  hk_rb_gyro(&m->in, x + 4, g, G, 3);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) fx[NX * (4 + i) + 4 + j] = hk_rb_gain_mul(m->w0, G[3 * i + j]);
  hk_real c3[3], jc3[3], B[9], AB[9];
  hk_rb_qrot(x, -1, e3, c3);
  hk_mat3_vec(m->in.jn, c3, jc3);
  for (int i = 0; i < 3; i++) {
    int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; j++) {
      /* (c^x Jn)_ij = c_i1 Jn_i2,j - c_i2 Jn_i1,j; (Jn c)^x_ij as in rb_util */
      hk_real cj = hk_msub(hk_mul(c3[i1], m->in.jn[3 * i2 + j]), c3[i2], m->in.jn[3 * i1 + j]);
      hk_real jx = i == j ? HK_R(0) : ((j == i1) ? hk_neg(jc3[i2]) : jc3[i1]);
      B[3 * i + j] = hk_sub(cj, jx);
    }
  }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      AB[3 * i + j] =
          hk_madd(hk_madd(hk_mul(m->in.a[3 * i], B[j]), m->in.a[3 * i + 1], B[3 + j]), m->in.a[3 * i + 2], B[6 + j]);
  hk_rb_qrot_t_dq(x, e3, P3);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 4; j++) {
      hk_real s = hk_madd(hk_madd(hk_mul(AB[3 * i], P3[j]), AB[3 * i + 1], P3[4 + j]), AB[3 * i + 2], P3[8 + j]);
      fx[NX * (4 + i) + j] = hk_rb_gain_mul(m->w0_3, s);
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) fu[NU * (4 + i) + j] = hk_rb_gain_mul(m->in.kt, m->in.a[3 * i + j]);
  for (int i = 0; i < 4; i++) yx[NX * i + i] = HK_R(1);
  for (int i = 0; i < 3; i++) yx[NX * (4 + i) + 4 + i] = hk_rb_gain_mul(m->w0, HK_R(1));
  hk_real y3[3];
  hk_rb_rpy(x, y3, yx + 7 * NX, NX);
}

static void project(const void *inst, hk_real *x) {
  const hk_satellite_gg *m = inst;
  hk_rb_project(&m->norm, x);
}

/* c_k = R(q)^T e_k in double: row k of R(q) (diagnostics) */
static void rows_d(const hk_real *x, double *c2, double *c3) {
  double a = hk_to_double(x[0]), b = hk_to_double(x[1]), c = hk_to_double(x[2]), d = hk_to_double(x[3]);
  c2[0] = 2 * (b * c + a * d), c2[1] = a * a - b * b + c * c - d * d, c2[2] = 2 * (c * d - a * b);
  c3[0] = 2 * (b * d - a * c), c3[1] = 2 * (c * d + a * b), c3[2] = a * a - b * b - c * c + d * d;
}

static double quad(const double *j, const double *v) {
  double e = 0;
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) e += v[i] * j[3 * i + k] * v[k];
  return e;
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_satellite_gg *m = inst;
  (void)d;
  double c2[3], c3[3], wcb[3], w0 = m->w0d;
  rows_d(x, c2, c3);
  for (int i = 0; i < 3; i++) wcb[i] = w0 * (hk_to_double(x[4 + i]) + c2[i]);
  return 0.5 * quad(m->in.j, wcb) + 1.5 * w0 * w0 * quad(m->in.j, c3) - 0.5 * w0 * w0 * quad(m->in.j, c2);
}

static double xscale(const void *inst, int i) {
  const hk_satellite_gg *m = inst;
  return i >= 4 ? m->w0d : 1.0;
}

const hk_model_class hk_satellite_gg_class = {
    HK_MODEL_BASE(satellite_gg, satellite_gg),
    HK_MODEL_FUNCS(satellite_gg),
    .section = "§8.9.4-8.9.5",
    .header = "attitude/satellite_gg.h",
    .init = init,
    .partials = partials,
    .project = project,
    .energy = energy,
    .xscale = xscale,
};
