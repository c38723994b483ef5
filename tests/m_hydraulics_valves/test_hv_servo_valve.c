/* test_hv_servo_valve.c - the spool stage: step response and frequency response against the
 * closed form of x'' + 2 zeta w_n x' + w_n^2 x = w_n^2 u (|G| = 1/(2 zeta) and -90 deg at w_n),
 * the slew limit (slope v_max), the stops (held at x_lim, released into the closed-form free
 * response), cross-build, beyond the
 * envelope, parameters, partials; the stage driving valve4 in a system. */
#include <math.h>
#include <stdio.h>

#include "hv_common.h"
#include "hydraulics/servo_valve.h"
#include "hydraulics/valve4.h"

#include "ref/servo_env.h"

static hk_mt_trace tr;
static const double WN = 628.3185307179586, ZETA = 0.7;

static double amp;
static void step_in(double t, double *u, void *ctx) {
  (void)t, (void)ctx;
  u[0] = amp;
}

static void test_step(void **state) {
  (void)state;
  const double p[] = {WN, ZETA, 1e6, 1}; /* no slew limit */
  amp = 0.2;
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .p = p, .input = step_in, .method = HK_RK4, .h = 1e-5,
                       .nsteps = 2000, .every = 10};
  hk_mt_run(&sc, &tr);
  double wd = WN * sqrt(1 - ZETA * ZETA), worst = 0;
  for (int k = 0; k < tr.n; k++) {
    double t = tr.t[k], x = amp * (1 - exp(-ZETA * WN * t) * (cos(wd * t) + ZETA / sqrt(1 - ZETA * ZETA) * sin(wd * t)));
    worst = fmax(worst, fabs(tr.v[k][0] - x));
    hk_assert_close(tr.v[k][0], x, HK_TOL(1e-9, 2e-6, 2e-4) * amp / 0.2);
  }
  printf("step 0.2: worst error %.3g against the closed form (overshoot %.4f %%)\n", worst,
         100 * exp(-ZETA * HV_PI / sqrt(1 - ZETA * ZETA)));
}

/* amplitude and phase of x over whole periods of a sine command, after the transient */
static void freq(double ratio, double *gain, double *phase) {
  const double p[] = {WN, ZETA, 1e6, 1}, a = 0.1, w = ratio * WN, h = 1e-5;
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .p = p, .method = HK_RK4, .h = h};
  hk_mt_setup(&sc);
  hk_system *s = &hk_mt_sys;
  int per = (int)lround(2 * HV_PI / w / h), n0 = 3000, n = n0 + 2 * per;
  double ss = 0, sc2 = 0;
  for (int k = 0; k < n; k++) {
    double t = hk_sys_time(s);
    hk_sys_set_input(s, 0, hk_from_double(a * sin(w * t)));
    assert_int_equal(hk_sys_step1(s), HK_OK);
    if (k >= n0) {
      double x = hk_to_double(hk_sys_state(s, 0));
      ss += x * sin(w * t), sc2 += x * cos(w * t);
    }
    assert_int_equal(hk_sys_step2(s), HK_OK);
  }
  ss *= 2.0 / (2 * per), sc2 *= 2.0 / (2 * per);
  /* the ZOH command lags half a step: w h/2 rad */
  *gain = sqrt(ss * ss + sc2 * sc2) / a, *phase = atan2(sc2, ss) + 0.5 * w * h;
}

static void test_frequency_response(void **state) {
  (void)state;
  const double rs[] = {0.5, 1.0, 2.0};
  for (int i = 0; i < 3; i++) {
    double g, ph, r = rs[i], ge = 1 / sqrt((1 - r * r) * (1 - r * r) + 4 * ZETA * ZETA * r * r);
    double pe = -atan2(2 * ZETA * r, 1 - r * r);
    freq(r, &g, &ph);
    printf("w/w_n = %.1f: |G| %.6f (closed form %.6f), phase %.4f deg (%.4f)\n", r, g, ge, ph * 180 / HV_PI,
           pe * 180 / HV_PI);
    hk_assert_close(g, ge, HK_TOL(1e-4, 1e-4, 2e-3));
    hk_assert_close(ph, pe, HK_TOL(1e-3, 1e-3, 5e-3));
  }
}

static void test_slew_limit(void **state) {
  (void)state;
  const double p[] = {WN, ZETA, 20, 1}; /* 20 strokes/s */
  amp = 0.8;
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .p = p, .input = step_in, .method = HK_RK4, .h = 1e-5,
                       .nsteps = 6000, .every = 30};
  hk_mt_run(&sc, &tr);
  /* from 10 to 30 ms the spool is at the slew limit: x' = v_max */
  int a = 33, b = 100; /* samples every 0.3 ms */
  double slope = (tr.v[b][0] - tr.v[a][0]) / (tr.t[b] - tr.t[a]);
  printf("slew: slope %.6g 1/s (v_max 20), final %.6f\n", slope, tr.v[tr.n - 1][0]);
  hk_assert_close(slope, 20, HK_TOL(1e-9, 1e-4, 2e-3) * 20);
  hk_assert_close(tr.v[tr.n - 1][0], amp, HK_TOL(1e-5, 1e-5, 5e-4)); /* settled (e^{-zeta w_n 20 ms}), no wind-up */
}

static double hold_u(double t) { return t < 0.02 ? 1.5 : 0.2; }
static void hold_in(double t, double *u, void *ctx) {
  (void)ctx;
  u[0] = hold_u(t);
}

static void test_stops(void **state) {
  (void)state;
  const double p[] = {WN, ZETA, 1e6, 1};
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .p = p, .input = hold_in, .method = HK_RK4, .h = 1e-5,
                       .nsteps = 4000, .every = 20};
  hk_mt_run(&sc, &tr);
  for (int k = 0; k < tr.n; k++) assert_true(tr.v[k][0] <= 1.0 + 1e-12);
  int k1 = 95; /* t = 19 ms */
  hk_assert_close(tr.v[k1][0], 1.0, 0); /* held exactly at the stop */
  hk_assert_close(tr.v[k1][2], 0, 0);
  /* held through the step that starts at 20 ms, released by its update: from x = 1, x' = 0 at
   * t_r = 20 ms + h the free response towards 0.2 */
  double wd = WN * sqrt(1 - ZETA * ZETA), tr0 = 0.02 + 1e-5;
  for (int k = k1 + 6; k < tr.n; k++) {
    double tau = tr.t[k] - tr0;
    double x = 0.2 + 0.8 * exp(-ZETA * WN * tau) * (cos(wd * tau) + ZETA / sqrt(1 - ZETA * ZETA) * sin(wd * tau));
    hk_assert_close(tr.v[k][0], x, HK_TOL(1e-8, 1e-5, 5e-4));
  }
}

/* the stage drives valve4 (the spool ports share unit "1" and scale 1): after a command step the
 * load flow into a symmetric load follows (4.32) of the closed-form spool position */
static hk_system sys2;

static void test_drives_valve4(void **state) {
  (void)state;
  hk_system *s = &sys2;
  const double ps_sv[] = {WN, ZETA, 1e6, 1};
  hk_sys_clear(s);
  assert_int_equal(hk_sys_add(s, &hk_servo_valve_class, "sv", NULL, 0, ps_sv), HK_OK);
  assert_int_equal(hk_sys_add(s, &hk_valve4_class, "v4", NULL, 0, NULL), HK_OK);
  assert_int_equal(hk_sys_input(s, "u", "sv.u"), HK_OK);
  assert_int_equal(hk_sys_connect(s, "sv.x_v", "v4.x_v"), HK_OK);
  assert_int_equal(hk_sys_constant(s, "v4.p_s", 200e5), HK_OK);
  assert_int_equal(hk_sys_constant(s, "v4.p_r", 0), HK_OK);
  assert_int_equal(hk_sys_constant(s, "v4.p_1", 130e5), HK_OK); /* p_L = 60 bar = 0.3 p_s */
  assert_int_equal(hk_sys_constant(s, "v4.p_2", 70e5), HK_OK);
  assert_int_equal(hk_sys_output(s, "q_1", "v4.q_1"), HK_OK);
  assert_int_equal(hk_sys_finalize(s, HK_RK4, 1e-5, 0, NULL, HK_GUARD_STOP), HK_OK);
  double wd = WN * sqrt(1 - ZETA * ZETA), qb = 0.6 * 0.02 * 5e-4 * sqrt(2e7 / 900.0);
  for (int k = 0; k <= 1500; k++) {
    hk_sys_set_input(s, 0, HK_R(0.6));
    assert_int_equal(hk_sys_step1(s), HK_OK);
    double t = hk_sys_time(s);
    double x = 0.6 * (1 - exp(-ZETA * WN * t) * (cos(wd * t) + ZETA / sqrt(1 - ZETA * ZETA) * sin(wd * t)));
    /* past the laminar band (x >= 0.03): (4.32) with p_L* = 0.3 */
    if (x > 0.03 && k % 50 == 0)
      hk_assert_close(hk_to_double(hk_sys_get_output(s, 0)) * HK_HYD_Q_SCALE, qb * x * sqrt(0.7), HK_TOL(1e-8, 2e-5, 2e-3) * qb);
    if (k < 1500) assert_int_equal(hk_sys_step2(s), HK_OK);
  }
}

/* cross-build: a multi-sine over the stroke, the slew limit touched at its peaks */
static void env(double t, double *u, void *ctx) {
  (void)ctx;
  u[0] = 0.7 * sin(2 * HV_PI * 15 * t) + 0.2 * sin(2 * HV_PI * 90 * t) + 0.05 * cos(2 * HV_PI * 230 * t);
}

static void test_builds(void **state) {
  (void)state;
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .input = env, .method = HK_RK4, .h = 1e-4, .nsteps = 1000,
                       .every = 5};
  hk_mt_run(&sc, &tr);
  hk_mt_check_builds(&sc, &tr, "servo_env", ref_servo_env);
}

/* a command of 1.9 with w_n = 5000 and zeta = 0.05: the per-unit velocity w_n (u - x) h-scale
 * derivatives stay in range, but a command beyond the port range (the input converts with
 * saturation) is clamped and counted, never wrapped */
static void big(double t, double *u, void *ctx) {
  (void)t, (void)ctx;
  u[0] = 1e5;
}

static void test_beyond_envelope(void **state) {
  (void)state;
  const double p[] = {5000, 0.05, 1e6, 1};
  hk_mt_scenario sc = {.cls = &hk_servo_valve_class, .p = p, .input = big, .method = HK_RK4, .h = 1e-5, .nsteps = 200,
                       .every = 10};
  hk_mt_run(&sc, &tr);
  for (int k = 1; k < tr.n; k++) assert_true(tr.v[k][0] > 0 && tr.v[k][0] <= 1.0 + 1e-12);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(tr.saturations > 0);
#endif
}

static void test_params(void **state) {
  (void)state;
  hk_mt_check_params(&hk_servo_valve_class);
#if HK_SCALAR == HK_SCALAR_FIXED
  const double p[] = {2e4, ZETA, 100, 1};
  hk_mt_expect_refusal(&hk_servo_valve_class, p, "w_n");
#endif
}

static void test_partials(void **state) {
  (void)state;
  hv_inst v;
  hv_init(&hk_servo_valve_class, &v, NULL);
  int32_t d[1] = {0};
  const double pts[][3] = {{0.1, 0.02, 0.3}, {-0.5, -0.01, -0.2}, {0.9, 0.1, 1.0}};
  for (int k = 0; k < 3; k++) {
    hk_real x[2] = {hk_from_double(pts[k][0]), hk_from_double(pts[k][1])}, u[1] = {hk_from_double(pts[k][2])};
    hk_mt_check_partials(&hk_servo_valve_class, v.b, x, d, u, 1e-6);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_step),   cmocka_unit_test(test_frequency_response), cmocka_unit_test(test_slew_limit),
      cmocka_unit_test(test_stops),  cmocka_unit_test(test_drives_valve4),
      cmocka_unit_test(test_builds),             cmocka_unit_test(test_beyond_envelope),
      cmocka_unit_test(test_params), cmocka_unit_test(test_partials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
