/* hk_mtest.c - the model test harness (see hk_mtest.h). */
#include "hk_mtest.h"

#include "hk_classcheck.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

hk_system hk_mt_sys;

void hk_mt_nominal(const hk_model_class *cls, double *p) {
  for (int i = 0; i < cls->np; i++) p[i] = cls->p[i].nominal;
}

int hk_mt_col(const hk_model_class *cls, const char *name) {
  int i = hk_var_find(cls->y, cls->ny, name);
  if (i >= 0) return i;
  i = hk_var_find(cls->x, cls->nx, name);
  return i >= 0 ? cls->ny + i : -1;
}

void hk_mt_setup(const hk_mt_scenario *sc) {
  hk_system *s = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  char a[HK_MAX_NAME + 8];
  hk_sys_clear(s);
  hk_status st = hk_sys_add(s, c, "m", NULL, 0, sc->p);
  if (st != HK_OK) fail_msg("%s: add refused: %s", c->name, s->msg.text);
  for (int i = 0; i < c->nu && st == HK_OK; i++) {
    snprintf(a, sizeof a, "m.%s", c->u[i].name);
    st = hk_sys_input(s, c->u[i].name, a);
  }
  for (int i = 0; i < c->ny && st == HK_OK; i++) {
    snprintf(a, sizeof a, "m.%s", c->y[i].name);
    st = hk_sys_output(s, c->y[i].name, a);
  }
  for (int i = 0; sc->x0 && i < c->nx && st == HK_OK; i++) {
    snprintf(a, sizeof a, "m.%s", c->x[i].name);
    st = hk_sys_set_initial(s, a, sc->x0[i]);
  }
  if (st == HK_OK) st = hk_sys_finalize(s, sc->method, sc->h, 0.0, NULL, HK_GUARD_STOP);
  if (st != HK_OK) fail_msg("%s: setup refused: %s", c->name, s->msg.text);
}

static void set_inputs(const hk_mt_scenario *sc, double t) {
  hk_system *s = &hk_mt_sys;
  double u[HK_MODEL_MAX_INPUTS];
  if (sc->input == NULL) return;
  for (int i = 0; i < sc->cls->nu; i++) u[i] = sc->cls->u[i].nominal * sc->cls->u[i].scale;
  sc->input(t, u, sc->ctx);
  for (int i = 0; i < sc->cls->nu; i++)
    hk_sys_set_input(s, i, hk_from_double(u[i] / s->sig_scale[s->ext_in_sig[i]]));
}

static void record(const hk_mt_scenario *sc, hk_mt_trace *tr) {
  const hk_system *s = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  if (tr->n >= HK_MT_MAX_SAMPLES) fail_msg("%s: more than HK_MT_MAX_SAMPLES samples", c->name);
  int k = tr->n++;
  tr->t[k] = hk_sys_time(s);
  for (int i = 0; i < c->ny; i++)
    tr->v[k][i] = hk_sys_get_output_si(s, i);
  for (int i = 0; i < c->nx; i++)
    tr->v[k][c->ny + i] = hk_to_double(hk_sys_state(s, i)) * hk_model_xscale(c, s->m[0].data, i);
}

void hk_mt_run(const hk_mt_scenario *sc, hk_mt_trace *tr) {
  hk_system *s = &hk_mt_sys;
  hk_mt_setup(sc);
  memset(tr, 0, sizeof *tr);
  tr->ncol = sc->cls->ny + sc->cls->nx;
  int every = sc->every > 0 ? sc->every : 1;
  hk_num_reset();
  for (int k = 0; k <= sc->nsteps; k++) {
    set_inputs(sc, hk_sys_time(s));
    hk_status st = hk_sys_step1(s);
    if (st != HK_OK) fail_msg("%s: step1 at step %d: %s", sc->cls->name, k, s->msg.text);
    if (k % every == 0 || k == sc->nsteps) record(sc, tr);
    if (k == sc->nsteps) break;
    st = hk_sys_step2(s);
    if (st != HK_OK) {
      char nm[64];
      hk_sys_state_name(s, s->st.fault_state < 0 ? 0 : s->st.fault_state, nm, sizeof nm);
      fail_msg("%s: step %d refused (%d), state %s: %s", sc->cls->name, k, (int)st, nm, s->msg.text);
    }
  }
  tr->saturations = hk_num_counters.saturations;
  tr->div_by_zero = hk_num_counters.div_by_zero;
  tr->domain = hk_num_counters.domain;
  tr->guard_trips = s->st.guard_trips;
}

/* ---- references ----------------------------------------------------------------------- */

#if HK_SCALAR == HK_SCALAR_DOUBLE && !defined(HK_TEST_EMULATED)
static void regen(const hk_mt_trace *tr, const char *id, const char *dir) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s.h", dir, id);
  FILE *f = fopen(path, "w");
  if (!f) fail_msg("cannot write %s", path);
  fprintf(f, "/* %s.h - double-build reference trace (generated: HK_MT_REGEN=<dir> <test>). */\n", id);
  fprintf(f, "static const double ref_%s[] = {\n  %d, %d,\n", id, tr->n, tr->ncol);
  for (int k = 0; k < tr->n; k++) {
    fprintf(f, "  %.17g,", tr->t[k]);
    for (int c = 0; c < tr->ncol; c++) fprintf(f, " %.17g,", tr->v[k][c]);
    fprintf(f, "\n");
  }
  fprintf(f, "};\n");
  fclose(f);
  printf("hk_mt: wrote %s\n", path);
}
#endif

void hk_mt_check_builds(const hk_mt_scenario *sc, const hk_mt_trace *tr, const char *id, const double *ref) {
#if HK_SCALAR == HK_SCALAR_DOUBLE && !defined(HK_TEST_EMULATED)
  const char *dir = getenv("HK_MT_REGEN");
  if (dir && *dir) {
    regen(tr, id, dir);
    return;
  }
#endif
  int n = (int)ref[0], ncol = (int)ref[1];
  if (n != tr->n || ncol != tr->ncol)
    fail_msg("%s: reference has %d samples x %d columns, run has %d x %d (regenerate with HK_MT_REGEN)", id, n,
             ncol, tr->n, tr->ncol);
#if HK_SCALAR == HK_SCALAR_DOUBLE
  double tol = 1e-9;
#elif HK_SCALAR == HK_SCALAR_FLOAT
  double tol = sc->tol_float > 0 ? sc->tol_float : 1e-4;
#else
  double tol = sc->tol_fixed > 0 ? sc->tol_fixed : 2e-3;
#endif
  int bad = 0;
  for (int c = 0; c < ncol; c++) {
    double fs = 0, worst = 0;
    int wk = 0;
    if (sc->fs) fs = sc->fs[c];
    else
      for (int k = 0; k < n; k++) fs = fmax(fs, fabs(ref[2 + k * (ncol + 1) + 1 + c]));
    if (!(fs > 0)) fs = 1;
    for (int k = 0; k < n; k++) {
      double e = fabs(tr->v[k][c] - ref[2 + k * (ncol + 1) + 1 + c]) / fs;
      if (!(e <= worst)) worst = e, wk = k;
    }
    const char *name = c < sc->cls->ny ? sc->cls->y[c].name : sc->cls->x[c - sc->cls->ny].name;
    printf("hk_mt: %s %s %-10s max err %.3g of full scale %.4g (t = %g)\n", id, HK_SCALAR_NAME, name, worst, fs,
           tr->t[wk]);
    if (!(worst <= tol)) {
      print_error("%s: column %s off by %.3g of full scale (> %.3g) at t = %g: %.17g vs reference %.17g\n", id,
                  name, worst, tol, tr->t[wk], tr->v[wk][c], ref[2 + wk * (ncol + 1) + 1 + c]);
      bad = 1;
    }
  }
  if (tr->saturations) print_error("%s: %u saturations in the nominal envelope\n", id, (unsigned)tr->saturations), bad = 1;
  if (bad) fail_msg("%s: the %s run differs from the double reference", id, HK_SCALAR_NAME);
}

/* ---- parameters ----------------------------------------------------------------------- */

static hk_system probe;

void hk_mt_expect_refusal(const hk_model_class *cls, const double *p, const char *name) {
  hk_sys_clear(&probe);
  hk_status st = hk_sys_add(&probe, cls, "m", NULL, 0, p);
  if (st == HK_OK) fail_msg("%s: parameters accepted; expected a refusal naming %s", cls->name, name);
  if (strstr(probe.msg.text, name) == NULL)
    fail_msg("%s: refusal \"%s\" does not name %s", cls->name, probe.msg.text, name);
}

void hk_mt_check_params(const hk_model_class *cls) {
  double p[HK_MAX_PARAMS];
  for (int i = 0; i < cls->np; i++) {
    const hk_var *v = &cls->p[i];
    double bad[4];
    int nb = 0;
    bad[nb++] = NAN;
    bad[nb++] = INFINITY;
    if (isfinite(v->min)) bad[nb++] = v->min - fmax(fabs(v->min), 1e-300) * 0.5 - (v->min == 0 ? 1.0 : 0.0);
    if (isfinite(v->max)) bad[nb++] = v->max + fmax(fabs(v->max), 1.0);
    for (int b = 0; b < nb; b++) {
      hk_mt_nominal(cls, p);
      p[i] = bad[b];
      hk_mt_expect_refusal(cls, p, v->name);
    }
  }
  hk_mt_nominal(cls, p);
  hk_sys_clear(&probe);
  if (hk_sys_add(&probe, cls, "m", NULL, 0, p) != HK_OK)
    fail_msg("%s: nominal parameters refused: %s", cls->name, probe.msg.text);
}

/* ---- partials ------------------------------------------------------------------------- */

void hk_mt_check_partials(const hk_model_class *cls, const void *inst, const hk_real *x, const int32_t *d,
                          const hk_real *u, double tol) {
  /* the registry's check (hk_classcheck.h), asserting here */
  hk_cc_point pt;
  hk_msg m = {{0}};
  if (!cls->partials) fail_msg("%s: no analytic partials", cls->name);
  memset(&pt, 0, sizeof pt);
  pt.cls = cls, pt.inst = inst;
  if (cls->nx) memcpy(pt.x, x, sizeof(hk_real) * cls->nx);
  if (cls->nd && d) memcpy(pt.d, d, sizeof(int32_t) * cls->nd); /* NULL: the discrete states at 0 */
  if (cls->nu) memcpy(pt.u, u, sizeof(hk_real) * cls->nu);
  if (hk_cc_partials(&pt, tol, &m)) fail_msg("%s", m.text);
}
