/* sens_common.c - test-local models and the runner (see sens_common.h). */
#include "sens_common.h"

#include <stdalign.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "model_util.h"

hk_system sens_sys;

/* ---- clock ---- */

static const hk_var clk_x[] = {{"t", "s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static hk_status clk_init(void *inst, const double *p, hk_msg *msg) { return (void)inst, (void)p, (void)msg, HK_OK; }
static void clk_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)inst, (void)x, (void)d, (void)u;
  dx[0] = HK_R(1);
}
static void clk_partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                         hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)inst, (void)x, (void)d, (void)u, (void)fu, (void)yx, (void)yu;
  fx[0] = HK_R(0);
}
const hk_model_class sens_clock_class = {
    .name = "sens_clock", .section = "test", .nx = 1, .x = clk_x, .size = 1,
    .init = clk_init, .derivs = clk_dx, .partials = clk_partials,
};

/* ---- shaft angle in turns ---- */

static const hk_var sh_x[] = {{"theta", "rad", -1, 1, 0, HK_TURN, HK_X_OTHER}};
static const hk_var sh_u[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var sh_y[] = {{"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER}};
static const char *const sh_d[] = {"rev"};
static void sh_y_fn(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)inst, (void)d, (void)u;
  y[0] = x[0];
}
static void sh_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)inst, (void)x, (void)d;
  dx[0] = hk_mul(u[0], HK_R(1.0 / HK_TURN));
}
static void sh_update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[0], &d[0]);
}
static void sh_partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                        hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)inst, (void)x, (void)d, (void)u;
  fx[0] = HK_R(0), fu[0] = HK_R(1.0 / HK_TURN), yx[0] = HK_R(1), yu[0] = HK_R(0);
}
const hk_model_class sens_shaft_class = {
    .name = "sens_shaft", .section = "test", .nx = 1, .nu = 1, .ny = 1, .nd = 1,
    .x = sh_x, .u = sh_u, .y = sh_y, .d_names = sh_d, .size = 1,
    .init = clk_init, .outputs = sh_y_fn, .derivs = sh_dx, .partials = sh_partials, .update = sh_update,
};

/* ---- R-L load ---- */

static const hk_var rl_x[] = {{"i", "A", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var rl_u[] = {{"u", "V", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var rl_y[] = {{"i", "A", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var rl_p[] = {
    {"R", "ohm", 1e-3, 1e3, 1.0, 1, HK_X_OTHER},
    {"L", "H", 1e-6, 1e3, 1e-3, 1, HK_X_OTHER},
};
typedef struct rl {
  hk_real r_l, inv_l;
} rl;
static hk_status rl_init(void *inst, const double *p, hk_msg *msg) {
  rl *m = inst;
  hk_status st = hk_coef_check(&m->r_l, p[0] / p[1], "R/L", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_l, 1 / p[1], "1/L", msg);
  return st;
}
static void rl_y_fn(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)inst, (void)d, (void)u;
  y[0] = x[0];
}
static void rl_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  const rl *m = inst;
  (void)d;
  dx[0] = hk_sub(hk_mul(m->inv_l, u[0]), hk_mul(m->r_l, x[0]));
}
static void rl_partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                        hk_real *fu, hk_real *yx, hk_real *yu) {
  const rl *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->r_l), fu[0] = m->inv_l, yx[0] = HK_R(1), yu[0] = HK_R(0);
}
const hk_model_class sens_rl_class = {
    .name = "sens_rl", .section = "test", .nx = 1, .nu = 1, .ny = 1, .np = 2,
    .x = rl_x, .u = rl_u, .y = rl_y, .p = rl_p, .size = sizeof(rl),
    .init = rl_init, .outputs = rl_y_fn, .derivs = rl_dx, .partials = rl_partials,
};

/* ---- runner ---- */

hk_status sens_try_setup(const sens_scn *sc) {
  hk_system *s = &sens_sys;
  const hk_model_class *c = sc->cls;
  char a[HK_MAX_NAME + 8];
  hk_sys_clear(s);
  hk_status st = hk_sys_add(s, c, "m", NULL, 0, sc->p);
  if (st == HK_OK) st = sc->extra ? sc->extra(s, sc->ctx) : hk_sys_add(s, &sens_clock_class, "clk", NULL, 0, NULL);
  for (int i = 0; i < c->nu && st == HK_OK; i++)
    if (s->u_src[s->m[0].u0 + i] < 0) {
      snprintf(a, sizeof a, "m.%s", c->u[i].name);
      st = hk_sys_input(s, c->u[i].name, a);
    }
  if (st == HK_OK) st = hk_sys_finalize(s, sc->method, sc->h, 0.0, NULL, HK_GUARD_STOP);
  return st;
}

void sens_setup(const sens_scn *sc) {
  if (sens_try_setup(sc) != HK_OK) fail_msg("%s: setup refused: %s", sc->cls->name, sens_sys.msg.text);
}

void sens_inputs(const sens_scn *sc, int k) {
  hk_system *s = &sens_sys;
  double u[HK_MAX_EXT];
  if (!sc->input) return;
  for (int i = 0; i < s->n_ext_in; i++) u[i] = hk_to_double(s->sig[s->ext_in_sig[i]]);
  sc->input(k, hk_sys_time(s), u, sc->ctx);
  for (int i = 0; i < s->n_ext_in; i++) hk_sys_set_input(s, i, hk_from_double(u[i]));
}

int32_t *sens_d(void) { return sens_sys.d + sens_sys.m[0].d0; }

hk_real sens_y(int i) { return sens_sys.sig[sens_sys.m[0].y0 + i]; }

static void record(const sens_scn *sc, hk_mt_trace *tr) {
  const hk_system *s = &sens_sys;
  if (tr->n >= HK_MT_MAX_SAMPLES) fail_msg("%s: more than HK_MT_MAX_SAMPLES samples", sc->cls->name);
  int k = tr->n++;
  tr->t[k] = hk_sys_time(s);
  for (int i = 0; i < sc->cls->ny; i++) tr->v[k][i] = hk_to_double(sens_y(i)) * sc->cls->y[i].scale;
}

void sens_run(const sens_scn *sc, hk_mt_trace *tr) {
  hk_system *s = &sens_sys;
  sens_setup(sc);
  memset(tr, 0, sizeof *tr);
  tr->ncol = sc->cls->ny + sc->cls->nx;
  int every = sc->every > 0 ? sc->every : 1;
  hk_num_reset();
  for (int k = 0; k <= sc->nsteps; k++) {
    sens_inputs(sc, k);
    if (hk_sys_step1(s) != HK_OK) fail_msg("%s: step1 at step %d: %s", sc->cls->name, k, s->msg.text);
    if (k % every == 0 || k == sc->nsteps) record(sc, tr);
    if (k == sc->nsteps) break;
    if (hk_sys_step2(s) != HK_OK) fail_msg("%s: step %d refused: %s", sc->cls->name, k, s->msg.text);
  }
  tr->saturations = hk_num_counters.saturations;
  tr->div_by_zero = hk_num_counters.div_by_zero;
  tr->domain = hk_num_counters.domain;
  tr->guard_trips = s->st.guard_trips;
}

void sens_check_builds(const sens_scn *sc, const hk_mt_trace *tr, const char *id, const double *ref) {
  hk_mt_scenario m = {.cls = sc->cls, .p = sc->p, .method = sc->method, .h = sc->h, .nsteps = sc->nsteps,
                      .every = sc->every, .fs = sc->fs, .tol_float = sc->tol_float, .tol_fixed = sc->tol_fixed};
  hk_mt_check_builds(&m, tr, id, ref);
}

void sens_check_partials(const hk_model_class *cls, const double *p, const int32_t *d, const hk_real *u, double tol) {
  static alignas(max_align_t) unsigned char inst[HK_MAX_INST_BYTES];
  double pn[HK_MAX_PARAMS];
  hk_msg msg;
  hk_mt_nominal(cls, pn);
  if (cls->init(inst, p ? p : pn, &msg) != HK_OK) fail_msg("%s: init refused: %s", cls->name, msg.text);
  hk_real x[1] = {HK_R(0)}; /* no states: a valid pointer all the same */
  hk_mt_check_partials(cls, inst, x, d, u, tol);
}
