/* rig_test.h - helpers the rig tests share: SI states of the harness system, the discrete
 * energy balance with the test's own storage function and power, zero crossings, the
 * beyond-envelope run. */
#ifndef RIG_TEST_H
#define RIG_TEST_H

#include <math.h>
#include <string.h>

#include "hk_mtest.h"
#include "model_util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/** A storage function or a power from SI states x (angles in rad), SI inputs u, SI params p. */
typedef double (*rig_fn)(const double *x, const double *u, const double *p);

/** All states of the harness system in SI (angles wrapped, in rad). */
static inline void rig_xs(double *x) {
  const hk_system *s = &hk_mt_sys;
  for (int i = 0; i < s->m[0].cls->nx; i++)
    x[i] = hk_to_double(hk_sys_state(s, i)) * hk_model_xscale(s->m[0].cls, s->m[0].data, i);
}

/** Total angle [rad] of wrapped angle state i with turn count d[k]. */
static inline double rig_angle(int i, int k) {
  return hk_turns_to_rad(hk_sys_state(&hk_mt_sys, i), hk_mt_sys.d[hk_mt_sys.m[0].d0 + k]);
}

/** |V(end) - V(0) - integral of P| / max |V - V(0)| over the run (and the model's energy
 *  function against V at the end): the inputs enter as the
 *  model saw them (ZOH), the power by the trapezoidal rule per step (simpson = 0, second-order
 *  methods) or Simpson's rule over step pairs with the inputs held over the pair (simpson = 1,
 *  RK4), so the residual falls as h^p. */
static inline double rig_energy_residual(const hk_mt_scenario *sc, rig_fn v, rig_fn pw, int simpson) {
  hk_system *s = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  double p[HK_MAX_PARAMS], u[HK_MODEL_MAX_INPUTS], x[HK_MODEL_MAX_STATES];
  hk_mt_setup(sc);
  memcpy(p, s->p + s->m[0].p0, sizeof(double) * c->np);
  rig_xs(x);
  for (int i = 0; i < c->nu; i++) u[i] = 0;
  double v0 = v(x, u, p), vmax = 0, integral = 0, h = sc->h;
  int hold = simpson ? 2 : 1;
  for (int k = 0; k + hold <= sc->nsteps; k += hold) {
    sc->input(hk_sys_time(s), u, sc->ctx);
    for (int i = 0; i < c->nu; i++) {
      hk_sys_set_input(s, i, hk_from_double(u[i]));
      u[i] = hk_to_double(hk_from_double(u[i]));
    }
    rig_xs(x);
    double p0 = pw(x, u, p), p1, p2 = 0;
    assert_int_equal(hk_sys_step(s), HK_OK);
    rig_xs(x);
    p1 = pw(x, u, p);
    if (simpson) {
      assert_int_equal(hk_sys_step(s), HK_OK);
      rig_xs(x);
      p2 = pw(x, u, p);
      integral += 2 * h / 6 * (p0 + 4 * p1 + p2);
    } else {
      integral += h / 2 * (p0 + p1);
    }
    vmax = fmax(vmax, fabs(v(x, u, p) - v0));
  }
  /* the model's own energy function agrees with the test's storage function (the fixed build
   * evaluates cos in Q15.16) */
  double vt = v(x, u, p);
  hk_assert_close(hk_sys_energy(s), vt, HK_TOL(1e-12, 1e-6, 1e-4) * (1 + fabs(vt)));
  return fabs(vt - v0 - integral) / vmax;
}

/** Residuals at h and h/2; returns their ratio (and the residual at h in *r1). */
static inline double rig_energy_order(hk_mt_scenario sc, rig_fn v, rig_fn pw, int simpson, double *r1) {
  double a = rig_energy_residual(&sc, v, pw, simpson);
  sc.h /= 2, sc.nsteps *= 2;
  double b = rig_energy_residual(&sc, v, pw, simpson);
  print_message("%s energy residual %s: %.3g at h, %.3g at h/2, ratio %.2f\n", sc.cls->name,
                hk_method_name(sc.method), a, b, a / b);
  if (r1) *r1 = a;
  return a / b;
}

/** Angular frequency [rad/s] of an oscillation from the zero crossings of sin(state i) (for
 *  an oscillation about the hanging position, sin th = -(th - pi), whatever the wrap), by
 *  linear interpolation, over the scenario's steps. */
static inline double rig_crossing_freq(const hk_mt_scenario *sc, int i) {
  hk_system *s = &hk_mt_sys;
  hk_mt_setup(sc);
  double prev = sin(hk_to_double(hk_sys_state(s, i)) * HK_TURN), t0 = -1, t1 = -1;
  int nc = 0;
  for (int k = 0; k < sc->nsteps; k++) {
    assert_int_equal(hk_sys_step(s), HK_OK);
    double now = sin(hk_to_double(hk_sys_state(s, i)) * HK_TURN);
    if ((prev < 0) != (now < 0)) {
      double t = hk_sys_time(s) - sc->h * now / (now - prev);
      if (nc == 0) t0 = t;
      t1 = t, nc++;
    }
    prev = now;
  }
  assert_true(nc >= 3);
  return M_PI * (nc - 1) / (t1 - t0);
}

/** The frequency at zero amplitude: rig_crossing_freq of the scenario sc0 (amplitude a) and
 *  sc1 (amplitude 2a), extrapolated in a^2 (the leading amplitude dependence of a symmetric
 *  oscillation): (4 f(a) - f(2a))/3. Prints both. */
static inline double rig_freq0(const hk_mt_scenario *sc0, const hk_mt_scenario *sc1, int i) {
  double f1 = rig_crossing_freq(sc0, i), f2 = rig_crossing_freq(sc1, i);
  print_message("%s: %.7f rad/s at a, %.7f at 2a\n", sc0->cls->name, f1, f2);
  return (4 * f1 - f2) / 3;
}

/** The carts' energy-test inputs: u_a [V], F_d [N] over the nominal envelope. */
static inline void rig_cart_drive(double t, double *u, void *ctx) {
  (void)ctx;
  u[0] = 6 * sin(5 * t) + 3 * cos(11 * t);
  u[1] = 0.5 * sin(7 * t);
}

/** The carts' cross-build inputs. */
static inline void rig_cart_xb_drive(double t, double *u, void *ctx) {
  (void)ctx;
  u[0] = 4 * sin(3 * t) + 2 * sin(7.3 * t);
  u[1] = 0.3 * sin(5 * t);
}

/** The energy identity every rig test checks (scenario with Heun at h): double, Heun's order
 *  (ratio near 4) and RK4's with Simpson (near 16, residual at h below rk4_tol); float, Heun's
 *  order (its rounding is far below Heun's residual); fixed, the residual at h below fixed_tol
 *  (Heun's plus the Q15.16 rounding) and still falling with h. */
static inline void rig_check_energy(hk_mt_scenario sc, rig_fn v, rig_fn pw, double rk4_tol, double fixed_tol) {
  double r1, q = rig_energy_order(sc, v, pw, 0, &r1);
#if HK_SCALAR == HK_SCALAR_DOUBLE
  assert_true(q > 3.5 && q < 4.5);
  sc.method = HK_RK4;
  q = rig_energy_order(sc, v, pw, 1, &r1);
  assert_true(q > 13 && q < 19);
  assert_true(r1 < rk4_tol);
  (void)fixed_tol;
#elif HK_SCALAR == HK_SCALAR_FLOAT
  assert_true(q > 3.5 && q < 4.5);
  (void)rk4_tol, (void)fixed_tol;
#else
  assert_true(r1 < fixed_tol && q > 3);
  (void)rk4_tol;
#endif
}

/** Analytic partials against central differences at npts per-unit points x (nx values each,
 *  row-major) with the inputs u (SI = per-unit for the rigs' inputs), for an initialised inst. */
static inline void rig_check_partials(const hk_model_class *cls, const void *inst, const double *pts, int npts,
                                      const double *u) {
  hk_real x[HK_MODEL_MAX_STATES], hu[HK_MODEL_MAX_INPUTS];
  for (int i = 0; i < cls->nu; i++) hu[i] = hk_from_double(u[i]);
  for (int k = 0; k < npts; k++) {
    for (int i = 0; i < cls->nx; i++) x[i] = hk_from_double(pts[k * cls->nx + i]);
    hk_mt_check_partials(cls, inst, x, NULL, hu, 1e-6);
  }
}

/** Beyond the envelope: the scenario run with the counters reset; in the fixed build the
 *  saturations must be counted; in every build output `out` must end with the sign `sign`
 *  and never take the other one (nothing wraps). */
static inline void rig_beyond(const hk_mt_scenario *sc, int out, int sign) {
  hk_mt_setup(sc);
  hk_num_reset();
  double u[HK_MODEL_MAX_INPUTS] = {0};
  for (int k = 0; k < sc->nsteps; k++) {
    if (sc->input) {
      sc->input(hk_sys_time(&hk_mt_sys), u, sc->ctx);
      for (int i = 0; i < sc->cls->nu; i++) hk_sys_set_input(&hk_mt_sys, i, hk_from_double(u[i]));
    }
    assert_int_equal(hk_sys_step(&hk_mt_sys), HK_OK);
    double y = hk_to_double(hk_sys_get_output(&hk_mt_sys, out));
    assert_true(sign > 0 ? y >= 0 : y <= 0);
  }
  hk_sys_update_outputs(&hk_mt_sys);
  double y = hk_to_double(hk_sys_get_output(&hk_mt_sys, out));
  assert_true(sign > 0 ? y > 0 : y < 0);
  uint32_t sat = hk_num_counters.saturations;
  print_message("%s beyond the envelope: %u saturations, output %d = %g\n", sc->cls->name, (unsigned)sat, out, y);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(sat > 0);
#endif
}

#endif
