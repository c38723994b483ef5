/* dcm_util.h - helpers the DC motor tests share: discrete energy balances, SI states, the
 * beyond-envelope run. */
#ifndef DCM_UTIL_H
#define DCM_UTIL_H

#include <math.h>
#include <string.h>

#include "hk_mtest.h"
#include "model_util.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/** A storage function or a power, from SI states x, SI inputs u and SI parameters p. */
typedef double (*dcm_fn)(const double *x, const double *u, const double *p);

/** State i of the harness system in SI. */
static inline double dcm_x(int i) {
  const hk_system *s = &hk_mt_sys;
  return hk_to_double(hk_sys_state(s, i)) * hk_model_xscale(s->m[0].cls, s->m[0].data, i);
}

static inline void dcm_xs(double *x) {
  for (int i = 0; i < hk_mt_sys.m[0].cls->nx; i++) x[i] = dcm_x(i);
}

/** Total angle [rad] of the wrapped angle state i (turn count d[0]). */
static inline double dcm_angle(int i) {
  return hk_turns_to_rad(hk_sys_state(&hk_mt_sys, i), hk_mt_sys.d[hk_mt_sys.m[0].d0]);
}

/** Run the scenario (its method, h, nsteps) and return |V(end) - V(0) - integral of P| over
 *  max V: the inputs (ZOH, as held by the system) enter P exactly as the model saw them; the
 *  power is integrated by the trapezoidal rule per step (simpson = 0; for second-order
 *  methods) or by Simpson's rule over step pairs with the inputs held over the pair
 *  (simpson = 1; for RK4), so the residual falls as h^p. */
static inline double dcm_energy_residual(const hk_mt_scenario *sc, dcm_fn v, dcm_fn pw, int simpson) {
  hk_system *s = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  double p[HK_MAX_PARAMS], u[HK_MODEL_MAX_INPUTS], x[HK_MODEL_MAX_STATES];
  hk_mt_setup(sc);
  memcpy(p, s->p + s->m[0].p0, sizeof(double) * c->np);
  dcm_xs(x);
  for (int i = 0; i < c->nu; i++) u[i] = 0;
  double v0 = v(x, u, p), vmax = fabs(v0), integral = 0, h = sc->h;
  int hold = simpson ? 2 : 1;
  for (int k = 0; k + hold <= sc->nsteps; k += hold) {
    sc->input(hk_sys_time(s), u, sc->ctx);
    for (int i = 0; i < c->nu; i++) {
      hk_sys_set_input(s, i, hk_from_double(u[i]));
      u[i] = hk_to_double(hk_from_double(u[i])); /* the input as the model sees it */
    }
    dcm_xs(x);
    double p0 = pw(x, u, p), p1, p2 = 0;
    assert_int_equal(hk_sys_step(s), HK_OK);
    dcm_xs(x);
    p1 = pw(x, u, p);
    if (simpson) {
      assert_int_equal(hk_sys_step(s), HK_OK);
      dcm_xs(x);
      p2 = pw(x, u, p);
      integral += 2 * h / 6 * (p0 + 4 * p1 + p2);
    } else {
      integral += h / 2 * (p0 + p1);
    }
    vmax = fmax(vmax, fabs(v(x, u, p)));
  }
  return fabs(v(x, u, p) - v0 - integral) / vmax;
}

/** Residuals at h and h/2 (method and quadrature as above); returns their ratio. */
static inline double dcm_energy_order(hk_mt_scenario sc, dcm_fn v, dcm_fn pw, int simpson, double *r1) {
  double a = dcm_energy_residual(&sc, v, pw, simpson);
  sc.h /= 2, sc.nsteps *= 2;
  double b = dcm_energy_residual(&sc, v, pw, simpson);
  print_message("%s energy residual %s: %.3g at h, %.3g at h/2, ratio %.2f\n", sc.cls->name,
                hk_method_name(sc.method), a, b, a / b);
  if (r1) *r1 = a;
  return a / b;
}

/** Beyond the envelope: input k held at value for n steps. In the fixed build the saturations
 *  must be counted; in every build the output `out` must keep the sign `sign` (nothing wraps). */
static inline void dcm_beyond(const hk_model_class *cls, const double *p, int k, double value, int n, int out,
                              int sign) {
  hk_mt_scenario sc = {.cls = cls, .p = p, .method = HK_RK4, .h = 1e-4, .nsteps = n, .every = 1};
  hk_mt_setup(&sc);
  hk_num_reset();
  hk_sys_set_input(&hk_mt_sys, k, hk_from_double(value));
  for (int i = 0; i < n; i++) {
    assert_int_equal(hk_sys_step(&hk_mt_sys), HK_OK);
    double y = hk_to_double(hk_sys_get_output(&hk_mt_sys, out));
    if (i > 0) assert_true(sign > 0 ? y > 0 : y < 0);
  }
  uint32_t sat = hk_num_counters.saturations;
  print_message("%s beyond the envelope (input %d = %g): %u saturations\n", cls->name, k, value, (unsigned)sat);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(sat > 0);
#endif
}

#endif
