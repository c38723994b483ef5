/* test_hbridge.c - the averaged PWM H-bridge (models/drives/hbridge.h) driving an R-L armature:
 * the averaged output against the closed-form steady state for duty steps, the drop and
 * dead-time terms, the power balance U_dc i_dc = u_a i_a + 2 R_on i_a^2, saturations counted,
 * the frozen dead-time sign, the cross-build check and the parameter refusals. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drives/hbridge.h"
#include "sens_common.h"

#include "ref/hbridge_rl.h"

/* one trace for the file's runs (51 kB: small targets have little RAM) */
static hk_mt_trace tr;

/* ---- the output map itself ---- */

static void eval(const double *p, double dd, double ia, int32_t sgn, double *ua, double *idc) {
  hk_hbridge m;
  hk_msg msg;
  assert_int_equal(hk_model_check_params(&hk_hbridge_class, p, &msg), HK_OK);
  assert_int_equal(hk_hbridge_class.init(&m, p, &msg), HK_OK);
  int32_t d[2] = {0, sgn};
  hk_real u[2] = {hk_from_double(dd), hk_from_double(ia)}, y[2];
  hk_hbridge_class.outputs(&m, NULL, d, u, y);
  *ua = hk_to_double(y[0]), *idc = hk_to_double(y[1]);
}

static void test_terms(void **state) {
  (void)state;
  /* U_dc = 24 V, R_on = 0.05 ohm, D_t = 0.01; the formulas of the header, by hand */
  static const double p[] = {24, 0.05, 0.01, 0}, pz[] = {24, 0.05, 0.01, 2.0};
  static const struct {
    const double *p;
    double d, i;
    int32_t s;
    double ua, idc;
  } c[] = {
      {p, 0.5, 3, 1, (0.5 - 0.02) * 24 - 0.1 * 3, (0.5 - 0.02) * 3},     /* drop and dead time */
      {p, -0.25, -2, -1, (-0.25 + 0.02) * 24 + 0.1 * 2, (-0.25 + 0.02) * -2},
      {p, 1.5, -2, -1, (1 + 0.02) * 24 + 0.1 * 2, (1 + 0.02) * -2},        /* saturated at +1 */
      {p, -2, 0, 0, -24, 0},                                               /* at rest: no dead time */
      {pz, 0.5, 1, 1, (0.5 - 0.02 * 0.5) * 24 - 0.1, (0.5 - 0.01)},        /* in the zone: s = i/i_0 */
      {pz, 0.5, -7, 1, (0.5 + 0.02) * 24 + 0.7, (0.5 + 0.02) * -7},        /* beyond it: s = -1 */
  };
  for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
    double ua, idc;
    eval(c[k].p, c[k].d, c[k].i, c[k].s, &ua, &idc);
    printf("terms: d %5.2f i_a %5.1f s %2d: u_a %.9g V (expected %.9g), i_dc %.9g A (expected %.9g)\n", c[k].d,
           c[k].i, (int)c[k].s, ua, c[k].ua, idc, c[k].idc);
    hk_assert_close(ua, c[k].ua, HK_TOL(1e-12, 1e-5, 2e-4));
    hk_assert_close(idc, c[k].idc, HK_TOL(1e-12, 1e-5, 2e-4));
  }
}

/* ---- duty steps into an R-L armature ---- */

typedef struct {
  double d[4]; /* plateaus of 20 ms */
  double sat_lo, sat_hi; /* steps with |d| > 1: from sat_lo to sat_hi [s] (value 1.3) */
} duty;

static void duty_in(int k, double t, double *u, void *ctx) {
  const duty *w = ctx;
  (void)k;
  int i = (int)(t / 0.02 + 1e-9);
  u[0] = w->d[i > 3 ? 3 : i];
  if (t >= w->sat_lo - 1e-12 && t < w->sat_hi - 1e-12) u[0] = 1.3;
}

static hk_status with_rl(hk_system *s, void *ctx) {
  (void)ctx;
  hk_status st = hk_sys_add(s, &sens_rl_class, "rl", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_connect(s, "m.u_a", "rl.u");
  if (st == HK_OK) st = hk_sys_connect(s, "rl.i", "m.i_a");
  return st;
}

static double rl_current(void) { return hk_to_double(hk_sys_state(&sens_sys, sens_sys.m[1].x0)); }

static void test_duty_steps(void **state) {
  (void)state;
  const double p[] = {24, 0.05, 0.01, 0}, R = 1.0, U = 24, Ron = 0.05, Dt = 0.01;
  duty w = {{0.5, -0.3, 0.8, 0.1}, 0.065, 0.0655}; /* 1.3 over 5 steps at h = 1e-4 */
  sens_scn sc = {.cls = &hk_hbridge_class, .p = p, .extra = with_rl, .input = duty_in, .ctx = &w,
                 .method = HK_RK4, .h = 1e-4};
  sens_setup(&sc);
  double worst_pb = 0;
  int32_t sign_bad = 0;
  for (int k = 0; k < 800; k++) {
    sens_inputs(&sc, k);
    assert_int_equal(hk_sys_step1(&sens_sys), HK_OK);
    double ua = hk_to_double(sens_y(0)), idc = hk_to_double(sens_y(1)), i = rl_current();
    /* the power balance: what the DC link gives is what the armature takes plus the switch loss */
    worst_pb = fmax(worst_pb, fabs(U * idc - (ua * i + 2 * Ron * i * i)));
    assert_int_equal(hk_sys_step2(&sens_sys), HK_OK);
    /* the dead-time sign is frozen from the current at the end of the step */
    double ie = rl_current();
    sign_bad += sens_d()[1] != (ie > 0 ? 1 : ie < 0 ? -1 : 0);
    if ((k + 1) % 200 == 0 && k < 799) {
      /* end of a plateau, 22 time constants L/(R + 2 R_on) in: the closed-form steady state */
      double d = w.d[k / 200], s = d > 0 ? 1 : -1, iss = (d - 2 * Dt * s) * U / (R + 2 * Ron);
      printf("duty %.2f: i_a %.9g A, steady state (d - 2 D_t sgn i) U_dc/(R + 2 R_on) = %.9g A\n", d, ie, iss);
      hk_assert_close(ie, iss, HK_TOL(1e-8, 2e-5, 2e-3));
    }
  }
  printf("power balance: worst |U_dc i_dc - u_a i_a - 2 R_on i_a^2| = %.3g W; saturated steps %d\n", worst_pb,
         (int)sens_d()[0]);
  assert_true(worst_pb <= HK_TOL(1e-9, 1e-3, 0.05));
  assert_int_equal(sign_bad, 0);
  /* exactly the five steps commanded at 1.3 are counted; nothing numeric saturated */
  assert_int_equal(sens_d()[0], 5);
}

/* ---- cross-build ---- */

static void wave_in(int k, double t, double *u, void *ctx) {
  (void)k, (void)ctx;
  u[0] = 0.7 * sin(2 * SENS_PI * 20 * t) + 0.45 * (sin(2 * SENS_PI * 7 * t) > 0 ? 1 : -1);
}

static void test_builds(void **state) {
  (void)state;
  /* i_0 = 0.5 A: the continuous dead-time sign, so that a zero crossing of the current cannot
   * pick a different frozen sign in different builds (a 2 D_t U_dc = 0.48 V jump) */
  const double p[] = {24, 0.05, 0.01, 0.5};
  sens_scn sc = {.cls = &hk_hbridge_class, .p = p, .extra = with_rl, .input = wave_in, .method = HK_RK4,
                 .h = 1e-4, .nsteps = 4000, .every = 20};
  sens_run(&sc, &tr);
  sens_check_builds(&sc, &tr, "hbridge_rl", ref_hbridge_rl);
  assert_true(sens_d()[0] > 0); /* the command went beyond +-1 (counted, not a numeric saturation) */
}

/* beyond the envelope: 2 R_on i_a = 60000 V does not fit Q15.16: saturates, does not wrap */
static void big_in(int k, double t, double *u, void *ctx) {
  (void)k, (void)t, (void)ctx;
  u[0] = -1, u[1] = 300;
}

static void test_beyond(void **state) {
  (void)state;
  const double p[] = {1e4, 100, 0, 0};
  sens_scn sc = {.cls = &hk_hbridge_class, .p = p, .input = big_in, .h = 1e-4, .nsteps = 10};
  sens_run(&sc, &tr);
  double ua = tr.v[tr.n - 1][0];
  printf("beyond: u_a = %.6g V (true -70000), %u saturations\n", ua, (unsigned)tr.saturations);
  assert_true(ua < -30000);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(tr.saturations > 0);
#else
  hk_assert_close(ua, -70000, 1e-3);
#endif
}

/* ---- parameters and partials ---- */

static void test_params(void **state) {
  (void)state;
  hk_mt_check_params(&hk_hbridge_class);
#if HK_SCALAR == HK_SCALAR_FIXED
  const double p[] = {24, 0.05, 0.01, 1e-5}; /* 1/i_0 = 1e5 */
  hk_mt_expect_refusal(&hk_hbridge_class, p, "1/i_0");
#endif
}

static void test_partials(void **state) {
  (void)state;
  static const double ps[][4] = {{24, 0.05, 0.01, 0}, {24, 0.05, 0.01, 2.0}};
  static const double pts[][2] = {{0.4, 3}, {-0.7, -1.2}, {1.4, 2.5}, {0.2, 0.8}};
  for (int a = 0; a < 2; a++)
    for (int b = 0; b < 4; b++) {
      hk_real u[2] = {hk_from_double(pts[b][0]), hk_from_double(pts[b][1])};
      int32_t d[2] = {0, pts[b][1] > 0 ? 1 : -1};
      sens_check_partials(&hk_hbridge_class, ps[a], d, u, 1e-8);
    }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_terms),  cmocka_unit_test(test_duty_steps), cmocka_unit_test(test_builds),
      cmocka_unit_test(test_beyond), cmocka_unit_test(test_params),     cmocka_unit_test(test_partials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
