/* test_noise.c - measurement noise (models/sensors/noise.h): the integer sequence against an
 * independent implementation (bit-identical in every build and target), seeds, the statistics
 * of both distributions within 5-sigma bounds, the hold, sigma = 0, the cross-build check and
 * the parameter refusals. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sens_common.h"
#include "sensors/noise.h"

#include "ref/noise_sine.h"

/* one trace for the file's runs (51 kB: small targets have little RAM) */
static hk_mt_trace tr;

#define NDRAW 100000

/* FNV-1a over the little-endian bytes of each sample */
static uint32_t fnv(uint32_t h, int32_t v) {
  uint32_t u = (uint32_t)v;
  for (int k = 0; k < 4; k++) h = (h ^ ((u >> (8 * k)) & 0xFFu)) * 16777619u;
  return h;
}

/* a noise instance stepped through its class functions: start, then update per step */
typedef struct {
  hk_noise inst;
  int32_t d[3];
} gen;

static void gen_init(gen *g, double seed, double dist, double hold) {
  const double p[] = {1.0, seed, dist, hold};
  hk_msg msg;
  assert_int_equal(hk_model_check_params(&hk_noise_class, p, &msg), HK_OK);
  assert_int_equal(hk_noise_class.init(&g->inst, p, &msg), HK_OK);
  hk_noise_class.start(&g->inst, NULL, g->d);
}

static int32_t gen_next(gen *g) {
  int32_t n = g->d[1];
  hk_noise_class.update(&g->inst, NULL, g->d, NULL);
  return n;
}

static uint32_t hash_of(double seed, double dist) {
  static gen g;
  gen_init(&g, seed, dist, 1);
  uint32_t h = 2166136261u;
  for (int i = 0; i < NDRAW; i++) h = fnv(h, gen_next(&g));
  return h;
}

/* ---- the same bits everywhere ---- */

static void test_sequence(void **state) {
  (void)state;
  /* PCG32 oneseq RXS-M-XS, seeded as pcg_oneseq_32_srandom_r: the first outputs for seed 1 and
   * the hashes of 10^5 samples come from an independent (Python) implementation of the
   * generator and of both distributions: they are the same in every scalar build and target */
  uint32_t s = hk_noise_seed_state(1);
  const uint32_t raw[] = {0x8a9f57e5u, 0x4acc4becu, 0xc3d4ea97u, 0x1b21119cu};
  for (int i = 0; i < 4; i++) assert_int_equal(hk_noise_next(&s), raw[i]);
  gen g;
  gen_init(&g, 1, 0, 1);
  assert_int_equal(gen_next(&g), -619);
  assert_int_equal(gen_next(&g), 3448);
  assert_int_equal(gen_next(&g), -262);
  static const struct {
    double seed, dist;
    uint32_t hash;
  } ref[] = {
      {1, 0, 0xa8e63a7eu},     {1, 1, 0x6f2ad09bu},     {12345, 0, 0x78393d8fu},
      {12345, 1, 0xfd152fc3u}, {4294967295.0, 0, 0x6344c0aau},
  };
  for (size_t i = 0; i < sizeof ref / sizeof ref[0]; i++) {
    uint32_t h = hash_of(ref[i].seed, ref[i].dist);
    printf("sequence: seed %.0f dist %.0f: hash of %d samples 0x%08x (reference 0x%08x)\n", ref[i].seed,
           ref[i].dist, NDRAW, (unsigned)h, (unsigned)ref[i].hash);
    assert_int_equal(h, ref[i].hash);
  }
}

static void test_seeds_differ(void **state) {
  (void)state;
  static gen a, b;
  gen_init(&a, 1, 0, 1);
  gen_init(&b, 2, 0, 1);
  int same = 0;
  for (int i = 0; i < NDRAW; i++) same += gen_next(&a) == gen_next(&b);
  /* independent IH12 samples coincide with probability about 1/(2 sqrt(pi) 4096) = 7e-5 */
  printf("seeds 1 and 2: %d of %d samples equal\n", same, NDRAW);
  assert_true(same < 30);
  assert_int_not_equal(hash_of(1, 0), hash_of(2, 0));
  assert_int_not_equal(hash_of(0, 0), hash_of(1, 0));
}

/* ---- statistics: 5-sigma bounds for N samples ---- */

static void stats(double dist, double e4, double p1, double pmax) {
  static gen g;
  gen_init(&g, 7, dist, 1);
  double s1 = 0, s2 = 0, amax = 0;
  int in1 = 0;
  for (int i = 0; i < NDRAW; i++) {
    double n = gen_next(&g) / 4096.0;
    s1 += n, s2 += n * n;
    in1 += fabs(n) < 1;
    amax = fmax(amax, fabs(n));
  }
  double mean = s1 / NDRAW, var = s2 / NDRAW - mean * mean, frac = (double)in1 / NDRAW;
  double bm = 5 / sqrt(NDRAW), bv = 5 * sqrt((e4 - 1) / NDRAW), bf = 5 * sqrt(p1 * (1 - p1) / NDRAW);
  printf("dist %.0f: mean %.5f (bound %.4f), variance %.5f (1 +- %.4f), P(|n| < 1) = %.5f (%.5f +- %.4f), "
         "max |n| %.4f (support %.4f)\n", dist, mean, bm, var, bv, frac, p1, bf, amax, pmax);
  assert_true(fabs(mean) < bm);
  assert_true(fabs(var - 1) < bv);
  assert_true(fabs(frac - p1) < bf);
  assert_true(amax <= pmax);
}

static void test_gauss(void **state) {
  (void)state;
  /* Irwin-Hall 12: excess kurtosis -0.1 (E n^4 = 2.9); P(|n| < 1) = 0.678486 exactly for the
   * discrete sum (combinatorial count), 0.42 points below the Gaussian 68.269 %; support 5.998 */
  stats(0, 2.9, 0.678486, 24570.0 / 4096);
  /* the Gaussian value within the same 5-sigma bound plus the documented Irwin-Hall deficit */
  static gen g;
  gen_init(&g, 11, 0, 1);
  int in1 = 0;
  for (int i = 0; i < NDRAW; i++) in1 += abs(gen_next(&g)) < 4096;
  assert_true(fabs((double)in1 / NDRAW - 0.682689) < 0.0042 + 5 * sqrt(0.6827 * 0.3173 / NDRAW));
}

static void test_uniform(void **state) {
  (void)state;
  /* uniform on [-sqrt 3, sqrt 3]: E n^4 = 9/5; P(|n| < 1) = 1/sqrt 3 (0.577393 for the 13-bit grid) */
  stats(1, 1.8, 0.577393, 7094.0 / 4096);
}

/* ---- in a system: hold, sigma = 0, reset, cross-build ---- */

static void sine_in(int k, double t, double *u, void *ctx) {
  (void)k, (void)ctx;
  u[0] = 0.5 + 2 * sin(2 * SENS_PI * 3 * t);
}

static void test_hold_zero_reset(void **state) {
  (void)state;
  /* hold 3: each sample of the hold-1 sequence three times */
  static gen a, b;
  gen_init(&a, 5, 0, 1);
  gen_init(&b, 5, 0, 3);
  for (int i = 0; i < 3000; i++) {
    int32_t x = gen_next(&a);
    for (int r = 0; r < 3; r++) assert_int_equal(gen_next(&b), x);
  }
  /* sigma = 0: the output is the input, bit for bit */
  const double p0[] = {0, 9, 0, 1};
  sens_scn sc = {.cls = &hk_noise_A_class, .p = p0, .input = sine_in, .h = 1e-3};
  sens_setup(&sc);
  for (int k = 0; k < 500; k++) {
    sens_inputs(&sc, k);
    assert_int_equal(hk_sys_step1(&sens_sys), HK_OK);
    assert_true(hk_eq(sens_y(0), hk_sys_signal(&sens_sys, sens_sys.ext_in_sig[0])));
    assert_int_equal(hk_sys_step2(&sens_sys), HK_OK);
  }
  /* the sequence restarts with the system */
  const double p1[] = {0.1, 9, 0, 1};
  sc.p = p1;
  sens_setup(&sc);
  static double first[200];
  for (int pass = 0; pass < 2; pass++) {
    for (int k = 0; k < 200; k++) {
      sens_inputs(&sc, k);
      hk_sys_step1(&sens_sys);
      double y = hk_to_double(sens_y(0));
      if (pass == 0) first[k] = y;
      else assert_true(y == first[k]);
      hk_sys_step2(&sens_sys);
    }
    hk_sys_reset(&sens_sys);
  }
}

static void test_builds(void **state) {
  (void)state;
  const double p[] = {0.05, 42, 0, 1};
  sens_scn sc = {.cls = &hk_noise_A_class, .p = p, .input = sine_in, .h = 1e-4, .nsteps = 4000, .every = 20};
  sens_run(&sc, &tr);
  sens_check_builds(&sc, &tr, "noise_sine", ref_noise_sine);
}

/* beyond the envelope: y = 32000 with sigma = 1000 saturates Q15.16, and does not wrap */
static void big_in(int k, double t, double *u, void *ctx) {
  (void)k, (void)t, (void)ctx;
  u[0] = 32000;
}

static void test_beyond(void **state) {
  (void)state;
  const double p[] = {1000, 3, 0, 1};
  sens_scn sc = {.cls = &hk_noise_V_class, .p = p, .input = big_in, .h = 1e-4, .nsteps = 200};
  sens_run(&sc, &tr);
  double lo = 1e300;
  for (int k = 0; k < tr.n; k++) lo = fmin(lo, tr.v[k][0]);
  printf("beyond: smallest output %.6g, %u saturations\n", lo, (unsigned)tr.saturations);
  assert_true(lo > 32000 - 6 * 1000 - 1);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(tr.saturations > 0);
#endif
}

/* ---- classes, units, parameters ---- */

static const hk_model_class *const classes[] = {
    &hk_noise_class,     &hk_noise_A_class,   &hk_noise_V_class,   &hk_noise_rad_s_class,
    &hk_noise_N_m_class, &hk_noise_N_class,   &hk_noise_m_s_class, &hk_noise_m_class,
};

static hk_status rl_into_noise(hk_system *s, void *ctx) {
  (void)ctx;
  hk_status st = hk_sys_add(s, &sens_rl_class, "rl", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_constant(s, "rl.u", 1.0);
  if (st == HK_OK) st = hk_sys_connect(s, "rl.i", "m.y");
  return st;
}

static void test_units(void **state) {
  (void)state;
  const char *units[] = {"1", "A", "V", "rad/s", "N m", "N", "m/s", "m"};
  for (int i = 0; i < 8; i++) {
    assert_string_equal(classes[i]->u[0].unit, units[i]);
    assert_string_equal(classes[i]->y[0].unit, units[i]);
    assert_string_equal(classes[i]->p[0].unit, units[i]);
  }
  /* a current connects to noise_A and is refused by noise_V */
  sens_scn sc = {.cls = &hk_noise_A_class, .extra = rl_into_noise, .h = 1e-4};
  assert_int_equal(sens_try_setup(&sc), HK_OK);
  sc.cls = &hk_noise_V_class;
  assert_int_equal(sens_try_setup(&sc), HK_ESCALE);
}

static void test_params(void **state) {
  (void)state;
  for (int i = 0; i < 8; i++) hk_mt_check_params(classes[i]);
  const double seed[] = {0.1, 1.5, 0, 1}, dist[] = {0.1, 1, 0.5, 1}, hold[] = {0.1, 1, 0, 2.5};
  hk_mt_expect_refusal(&hk_noise_class, seed, "seed");
  hk_mt_expect_refusal(&hk_noise_class, dist, "dist");
  hk_mt_expect_refusal(&hk_noise_class, hold, "hold");
}

static void test_partials(void **state) {
  (void)state;
  hk_real u[1] = {HK_R(0.7)};
  int32_t d[3] = {12345, -900, 0};
  sens_check_partials(&hk_noise_class, NULL, d, u, 1e-9);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_sequence),        cmocka_unit_test(test_seeds_differ), cmocka_unit_test(test_gauss),
      cmocka_unit_test(test_uniform),         cmocka_unit_test(test_hold_zero_reset),
      cmocka_unit_test(test_builds),          cmocka_unit_test(test_beyond),       cmocka_unit_test(test_units),
      cmocka_unit_test(test_params),          cmocka_unit_test(test_partials),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
