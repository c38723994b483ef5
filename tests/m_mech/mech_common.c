/* mech_common.c - see mech_common.h. */
#include "mech_common.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model_util.h"

double mm_x(const hk_system *s, int i) {
  for (int m = 0; m < s->nm; m++) {
    const hk_inst *in = &s->m[m];
    if (i >= in->x0 && i < in->x0 + in->cls->nx)
      return hk_to_double(hk_sys_state(s, i)) * hk_model_xscale(in->cls, in->data, i - in->x0);
  }
  return NAN;
}

void mm_set_inputs(hk_system *s, const double *u) {
  for (int i = 0; i < s->n_ext_in; i++) hk_sys_set_input(s, i, hk_from_double(u[i] / s->sig_scale[s->ext_in_sig[i]]));
}

double mm_balance(hk_system *s, int nsteps, mm_input_fn input, mm_power_fn power, void *ctx, double *work,
                  double *de) {
  double u[HK_MAX_EXT] = {0}, w = 0, e0 = hk_sys_energy(s);
  for (int k = 0; k < nsteps; k++) {
    if (input) input(hk_sys_time(s), u, ctx);
    mm_set_inputs(s, u);
    assert_int_equal(hk_sys_step1(s), HK_OK);
    double p0 = power(s, u, ctx);
    assert_int_equal(hk_sys_step2(s), HK_OK);
    w += 0.5 * s->h * (p0 + power(s, u, ctx));
  }
  *work = w;
  *de = hk_sys_energy(s) - e0;
  return *de - w;
}

/* the harness scenario's input function, called with SI inputs preset to the nominal */
typedef struct mm_sc_ctx {
  const hk_mt_scenario *sc;
} mm_sc_ctx;

static void sc_input(double t, double *u, void *ctx) {
  const hk_mt_scenario *sc = ((mm_sc_ctx *)ctx)->sc;
  for (int i = 0; i < sc->cls->nu; i++) u[i] = sc->cls->u[i].nominal * sc->cls->u[i].scale;
  if (sc->input) sc->input(t, u, sc->ctx);
}

typedef struct mm_pw_ctx {
  mm_sc_ctx sc;
  mm_power_fn power;
  void *ctx;
} mm_pw_ctx;

static void pw_input(double t, double *u, void *ctx) { sc_input(t, u, &((mm_pw_ctx *)ctx)->sc); }
static double pw_power(const hk_system *s, const double *u, void *ctx) {
  mm_pw_ctx *c = ctx;
  return c->power(s, u, c->ctx);
}

double mm_balance_ratio(const hk_mt_scenario *sc, mm_power_fn power, void *ctx, double *r1, double *scale) {
  double r[2], w, de;
  *scale = 0;
  for (int pass = 0; pass < 2; pass++) {
    hk_mt_scenario s2 = *sc;
    s2.method = HK_HEUN;
    s2.h = sc->h / (1 << pass);
    s2.nsteps = sc->nsteps << pass;
    hk_mt_setup(&s2);
    mm_pw_ctx c = {{&s2}, power, ctx};
    r[pass] = fabs(mm_balance(&hk_mt_sys, s2.nsteps, pw_input, pw_power, &c, &w, &de));
    *scale = fmax(*scale, fmax(fabs(w), fabs(de)));
  }
  *r1 = r[0];
  return r[0] / r[1];
}

double mm_slope(hk_system *s, const double *u, int i, int n1, int n2) {
  double x1 = 0;
  for (int k = 0; k < n2; k++) {
    if (k == n1) x1 = mm_x(s, i);
    mm_set_inputs(s, u);
    assert_int_equal(hk_sys_step(s), HK_OK);
  }
  return (mm_x(s, i) - x1) / ((n2 - n1) * s->h);
}

double mm_balance_sys_ratio(hk_system *s, mm_build_fn build, double h, int nsteps, mm_input_fn input,
                            mm_power_fn power, double *r1, double *de) {
  double r[2], w = 0;
  for (int pass = 0; pass < 2; pass++) {
    build(s, HK_HEUN, h / (1 << pass));
    r[pass] = fabs(mm_balance(s, nsteps << pass, input, power, NULL, &w, de));
  }
  *r1 = r[0];
  return r[0] / r[1];
}

void mm_record(hk_system *s, mm_build_fn build, const hk_mt_scenario *sc, const char *const *sig, int nsig,
               mm_input_fn input, hk_mt_trace *tr) {
  int idx[HK_MT_MAX_COLS];
  double u[HK_MAX_EXT] = {0};
  build(s, sc->method, sc->h);
  for (int c = 0; c < nsig; c++) {
    idx[c] = hk_sys_find_signal(s, sig[c]);
    assert_true(idx[c] >= 0);
  }
  memset(tr, 0, sizeof *tr);
  tr->ncol = nsig;
  hk_num_reset();
  for (int k = 0; k <= sc->nsteps; k++) {
    input(hk_sys_time(s), u, NULL);
    mm_set_inputs(s, u);
    assert_int_equal(hk_sys_step1(s), HK_OK);
    if (k % sc->every == 0) {
      tr->t[tr->n] = hk_sys_time(s);
      for (int c = 0; c < nsig; c++) tr->v[tr->n][c] = hk_to_double(hk_sys_signal(s, idx[c])) * s->sig_scale[idx[c]];
      tr->n++;
    }
    if (k < sc->nsteps) assert_int_equal(hk_sys_step2(s), HK_OK);
  }
  tr->saturations = hk_num_counters.saturations;
}

/* machine epsilon as a double (unused in fixed point) */
#if HK_SCALAR == HK_SCALAR_FIXED
#define EPS 0.0
#else
#define EPS ((double)HK_EPS)
#endif

void mm_twoport_check(const hk_model_class *cls, const double *c, int nc) {
  _Alignas(max_align_t) unsigned char inst[64];
  double worst_p = 0, worst_r = 0;
  uint32_t seed = 12345;
  hk_msg msg;
  assert_true(cls->size <= sizeof inst);
  for (int a = 0; a < nc; a++) {
    assert_int_equal(cls->init(inst, &c[a], &msg), HK_OK);
    double xmax = fmin(1e3, 0.9e4 / c[a]); /* |c x| within the ports' +-1e4 */
    for (int k = 0; k < HK_N(500); k++) {
      double r[2];
      for (int i = 0; i < 2; i++) {
        seed = seed * 1664525u + 1013904223u;
        r[i] = (double)(seed >> 8) / 16777216.0 * 2 - 1;
      }
      hk_real u[2] = {hk_from_double(r[0] * xmax), hk_from_double(r[1] * xmax)}, y[2];
      cls->outputs(inst, NULL, NULL, u, y);
      double u0 = hk_to_double(u[0]), u1 = hk_to_double(u[1]), y0 = hk_to_double(y[0]), y1 = hk_to_double(y[1]);
      /* power: each product rounded once in floating point; in fixed point each output within
       * |c x| 2^-17 + 2^-16 (the mantissa's rounding and two products', hk_scoef) */
      double p = fabs(y1 * u0), e = fabs(y1 * u0 - u1 * y0);
      double tol = HK_TOL(4 * EPS * p, 4 * EPS * p, (fabs(u0) + fabs(u1)) * (c[a] * xmax * 0x1p-17 + 0x1p-16));
      assert_true(e <= tol);
      (void)p;
      worst_p = fmax(worst_p, e / fmax(tol, 1e-300));
      /* the ratio keeps 16 significant bits in fixed point, not 2^-17/c */
      double er = fabs(y0 - c[a] * u0), rtol = HK_TOL(2 * EPS, 2 * EPS, 0x1p-17) * fabs(c[a] * u0) + HK_TOL(0, 0, 0x1p-16);
      assert_true(er <= rtol);
      worst_r = fmax(worst_r, er / fmax(rtol, 1e-300));
    }
  }
  printf("%s: |power in - power out| at most %.3g of its bound; ratio error at most %.3g of its bound\n", cls->name,
         worst_p, worst_r);
  (void)EPS;
}

/* ---- test-only models ---- */

/* per-unit state: the spring force k dx [N] (base 1/k m), so a stiff coupling keeps resolution */
static const hk_var ts_x[] = {{"dx", "m", -1e4, 1e4, 0, 1, HK_X_POS}};
static const hk_var ts_u[] = {{"v_a", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}, {"v_b", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ts_y[] = {{"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ts_p[] = {{"k", "N/m", 1e-9, 1e9, 1e3, 1, HK_X_OTHER}, {"c", "N s/m", 0, 1e9, 10, 1, HK_X_OTHER}};
static const uint32_t ts_feed[] = {0x3u};

static hk_status ts_init(void *inst, const double *p, hk_msg *msg) {
  mm_tspring *m = inst;
  hk_status st = hk_coef_check(&m->k, p[0], "k", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c, p[1], "c", msg);
  m->k_si = p[0];
  return st;
}
static void ts_out(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  const mm_tspring *m = inst;
  (void)d;
  y[0] = hk_add(x[0], hk_mul(m->c, hk_sub(u[0], u[1])));
}
static void ts_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  const mm_tspring *m = inst;
  (void)x, (void)d;
  dx[0] = hk_mul(m->k, hk_sub(u[0], u[1]));
}
static double ts_energy(const void *inst, const hk_real *x, const int32_t *d) {
  const mm_tspring *m = inst;
  (void)d;
  double f = hk_to_double(x[0]);
  return 0.5 * f * f / m->k_si;
}
static double ts_xscale(const void *inst, int i) {
  (void)i;
  return 1 / ((const mm_tspring *)inst)->k_si;
}

const hk_model_class mm_tspring_class = {
    .name = "mm_tspring", .section = "test", .header = "", .cname = "mm_tspring",
    .nx = 1, .nu = 2, .ny = 1, .np = 2, .nd = 0,
    .x = ts_x, .u = ts_u, .y = ts_y, .p = ts_p, .feedthrough = ts_feed,
    .size = sizeof(mm_tspring), .init = ts_init, .outputs = ts_out, .derivs = ts_dx, .energy = ts_energy,
    .xscale = ts_xscale,
};

static const hk_var pd_x[] = {{"theta", "rad", -1e4, 1e4, 0, 1, HK_X_POS}};
static const hk_var pd_u[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var pd_y[] = {{"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var pd_p[] = {{"K_p", "N m/rad", 0, 1e6, 1, 1, HK_X_OTHER}, {"K_d", "N m s/rad", 0, 1e6, 0.5, 1, HK_X_OTHER}};
static const uint32_t pd_feed[] = {0x1u};

static hk_status pd_init(void *inst, const double *p, hk_msg *msg) {
  mm_pd *m = inst;
  hk_status st = hk_coef_check(&m->kp, p[0], "K_p", msg);
  if (st == HK_OK) st = hk_coef_check(&m->kd, p[1], "K_d", msg);
  m->kp_si = p[0];
  return st;
}
static void pd_out(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  const mm_pd *m = inst;
  (void)d;
  y[0] = hk_neg(hk_add(hk_mul(m->kp, x[0]), hk_mul(m->kd, u[0])));
}
static void pd_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)inst, (void)x, (void)d;
  dx[0] = u[0];
}
static double pd_energy(const void *inst, const hk_real *x, const int32_t *d) {
  const mm_pd *m = inst;
  (void)d;
  double q = hk_to_double(x[0]);
  return 0.5 * m->kp_si * q * q;
}

const hk_model_class mm_pd_class = {
    .name = "mm_pd", .section = "test (3.113)", .header = "", .cname = "mm_pd",
    .nx = 1, .nu = 1, .ny = 1, .np = 2, .nd = 0,
    .x = pd_x, .u = pd_u, .y = pd_y, .p = pd_p, .feedthrough = pd_feed,
    .size = sizeof(mm_pd), .init = pd_init, .outputs = pd_out, .derivs = pd_dx, .energy = pd_energy,
};
