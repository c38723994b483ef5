/* att_common.c - shared attitude-test helpers (att_common.h). */
#include "att_common.h"

#include <math.h>
#include <stdio.h>

#include "hk_test.h"

void att_x(double *x) {
  const hk_system *s = &hk_mt_sys;
  const hk_model_class *c = s->m[0].cls;
  for (int i = 0; i < c->nx; i++) x[i] = hk_to_double(hk_sys_state(s, i)) * hk_model_xscale(c, s->m[0].data, i);
}

static void set_u(const hk_mt_scenario *sc, double t, double *u) {
  hk_system *s = &hk_mt_sys;
  for (int i = 0; i < sc->cls->nu; i++) u[i] = sc->cls->u[i].nominal * sc->cls->u[i].scale;
  if (sc->input) sc->input(t, u, sc->ctx);
  for (int i = 0; i < sc->cls->nu; i++) hk_sys_set_input(s, i, hk_from_double(u[i] / s->sig_scale[s->ext_in_sig[i]]));
}

static void step(void) {
  hk_system *s = &hk_mt_sys;
  if (hk_sys_step1(s) != HK_OK || hk_sys_step2(s) != HK_OK) fail_msg("step refused: %s", s->msg.text);
}

double att_balance(const hk_mt_scenario *sc, att_power_fn power, void *ctx) {
  hk_system *s = &hk_mt_sys;
  double x[HK_MODEL_MAX_STATES], u[HK_MODEL_MAX_INPUTS], w = 0, worst = 0;
  hk_mt_setup(sc);
  double e0 = hk_sys_energy(s);
  for (int k = 0; k < sc->nsteps; k++) {
    set_u(sc, hk_sys_time(s), u);
    att_x(x);
    double p0 = power(x, u, ctx);
    step();
    att_x(x);
    w += 0.5 * sc->h * (p0 + power(x, u, ctx));
    double r = fabs(hk_sys_energy(s) - e0 - w);
    if (r > worst) worst = r;
  }
  return worst;
}

double att_drift(const hk_mt_scenario *sc, att_inv_fn inv, void *ctx) {
  hk_system *s = &hk_mt_sys;
  double x[HK_MODEL_MAX_STATES], u[HK_MODEL_MAX_INPUTS], worst = 0;
  hk_mt_setup(sc);
  att_x(x);
  double v0 = inv(x, ctx);
  for (int k = 0; k < sc->nsteps; k++) {
    set_u(sc, hk_sys_time(s), u);
    step();
    att_x(x);
    double r = fabs(inv(x, ctx) - v0);
    if (r > worst) worst = r;
  }
  return worst;
}

void att_expect_order(const char *what, double r, double r2, double lo, double hi) {
  printf("%s: residual %.3g at h, %.3g at h/2, ratio %.2f (%s)\n", what, r, r2, r / r2, HK_SCALAR_NAME);
#if HK_SCALAR == HK_SCALAR_DOUBLE
  if (!(r / r2 >= lo && r / r2 <= hi)) fail_msg("%s: ratio %.3g outside [%g, %g]", what, r / r2, lo, hi);
#else
  (void)lo, (void)hi;
#endif
}

void att_beyond_envelope(const hk_mt_scenario *sc, int qcol, int wcol, double wmax) {
  static hk_mt_trace tr;
  hk_mt_run(sc, &tr);
  for (int k = 0; k < tr.n; k++) {
    const double *q = &tr.v[k][qcol];
    hk_assert_close(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1, HK_TOL(1e-9, 1e-5, 1e-3));
    for (int i = 0; i < 3; i++) assert_true(fabs(tr.v[k][wcol + i]) < wmax);
  }
#if HK_SCALAR == HK_SCALAR_FIXED
  printf("%s beyond the envelope: %u saturations\n", sc->cls->name, (unsigned)tr.saturations);
  assert_true(tr.saturations > 0);
#endif
}

void att_check_partials(const hk_model_class *cls, const void *inst, hk_real *x, const hk_real *u, int qi) {
  hk_mt_check_partials(cls, inst, x, NULL, u, 1e-6);
  x[qi] = HK_R(0.9);
  hk_mt_check_partials(cls, inst, x, NULL, u, 1e-6);
}

void att_q_axis(double a, const double *k, double *q) {
  q[0] = cos(a / 2);
  for (int i = 0; i < 3; i++) q[1 + i] = k[i] * sin(a / 2);
}

void att_q_mul(const double *p, const double *q, double *r) {
  r[0] = p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3];
  r[1] = p[0] * q[1] + q[0] * p[1] + p[2] * q[3] - p[3] * q[2];
  r[2] = p[0] * q[2] + q[0] * p[2] + p[3] * q[1] - p[1] * q[3];
  r[3] = p[0] * q[3] + q[0] * p[3] + p[1] * q[2] - p[2] * q[1];
}

void att_rodrigues(double a, const double *k, double *R) {
  double K[9] = {0, -k[2], k[1], k[2], 0, -k[0], -k[1], k[0], 0}, s = sin(a), c = 1 - cos(a);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double kk = 0;
      for (int l = 0; l < 3; l++) kk += K[3 * i + l] * K[3 * l + j];
      R[3 * i + j] = (i == j) + s * K[3 * i + j] + c * kk;
    }
}

void att_q_to_R(const double *q, double *R) {
  double a = q[0], b = q[1], c = q[2], d = q[3], n = a * a + b * b + c * c + d * d;
  double r[9] = {a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c),
                 2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b),
                 2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d};
  for (int i = 0; i < 9; i++) R[i] = r[i] / n;
}

void att_q_rpy(double roll, double pitch, double yaw, double *q) {
  static const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
  double qx[4], qy[4], qz[4], t[4];
  att_q_axis(roll, ex, qx);
  att_q_axis(pitch, ey, qy);
  att_q_axis(yaw, ez, qz);
  att_q_mul(qz, qy, t);
  att_q_mul(t, qx, q);
}
