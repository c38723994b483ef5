/* test_fixed.c - the fixed-point scalar of hk_real.h (fixed build only).
 *
 * Every result is compared with a reference computed here independently: exact 64-bit integer
 * arithmetic with C's truncating division (never the shifts of hk_real.h) for the operations,
 * and libm's round() (half away from zero) for conversions from double. Saturations, divisions
 * by zero and domain errors are checked to be counted exactly once per event.
 */
#include <math.h>

#include "hk_math.h"
#include "hk_test.h"

#if HK_SCALAR != HK_SCALAR_FIXED
#error "test_fixed is for the fixed build only"
#endif

#define F HK_FIX_FRAC
#define ONE ((int64_t)1 << F)
#define MAXV ((int64_t)INT32_MAX)

static hk_real R(int64_t v) { return (hk_real){(int32_t)v}; }

/* ---- independent references ------------------------------------------------------------- */

/* n / d rounded to nearest, ties away from zero (d != 0), by truncating division */
static int64_t ref_div(int64_t n, int64_t d) {
  int64_t q = n / d, r = n % d;
  if (r < 0) r = -r;
  int64_t ad = d < 0 ? -d : d;
  if (2 * r >= ad) q += ((n < 0) != (d < 0)) ? -1 : 1;
  return q;
}

static uint32_t ref_sats;
/* clamp to [-INT32_MAX, INT32_MAX], counting */
static int64_t ref_sat(int64_t v) {
  if (v > MAXV) return ref_sats++, MAXV;
  if (v < -MAXV) return ref_sats++, -MAXV;
  return v;
}

/* d * 2^F rounded half away from zero by libm, saturated (no NaN) */
static int64_t ref_from_double(double d) {
  double s = round(ldexp(d, F));
  if (s > (double)MAXV) return ref_sats++, MAXV;
  if (s < -(double)MAXV) return ref_sats++, -MAXV;
  return (int64_t)s;
}

static void expect_counts(uint32_t sat, uint32_t dz, uint32_t dom) {
  assert_int_equal(hk_num_counters.saturations, sat);
  assert_int_equal(hk_num_counters.div_by_zero, dz);
  assert_int_equal(hk_num_counters.domain, dom);
}

/* ---- random operands -------------------------------------------------------------------- */

static uint64_t rng_state = UINT64_C(0x243F6A8885A308D3);
static uint64_t rng(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return rng_state * UINT64_C(2685821657736338717);
}
/* a raw value in [-INT32_MAX, INT32_MAX] from a mix of distributions that hit the extremes,
 * small values, exact halves and values near 1 */
static int64_t rnd_raw(void) {
  uint64_t u = rng();
  int64_t sign = (u & 1u) ? -1 : 1;
  u >>= 1;
  switch (u % 6u) {
  case 0: return sign * (int64_t)((u >> 3) % (uint64_t)MAXV + 1u);  /* anywhere */
  case 1: return sign * (int64_t)((u >> 3) % 16u);                  /* a few LSB */
  case 2: return sign * (MAXV - (int64_t)((u >> 3) % 64u));         /* near the ends */
  case 3: return sign * (int64_t)((u >> 3) % (uint64_t)(8 * ONE));  /* |x| < 8 */
  case 4: return sign * (ONE + (int64_t)((u >> 3) % 9u) - 4);       /* near +-1 */
  default: return sign * (int64_t)((u >> 3) % (uint64_t)(MAXV / (ONE >> 1) + 1)) * (ONE >> 1); /* k/2 */
  }
}

static int setup(void **state) {
  (void)state;
  hk_num_reset();
  ref_sats = 0;
  return 0;
}

/* ---- tests ------------------------------------------------------------------------------ */

static void test_extremes(void **state) {
  (void)state;
  assert_int_equal(HK_FIX_ONE, ONE);
  assert_int_equal(HK_REAL_MAX.v, INT32_MAX);
  assert_int_equal(HK_FIX_MIN, -INT32_MAX);
  assert_int_equal(HK_EPS.v, 1);
  assert_int_equal(hk_neg(HK_REAL_MAX).v, -INT32_MAX);
  assert_int_equal(hk_abs(hk_neg(HK_REAL_MAX)).v, INT32_MAX);
  assert_int_equal(hk_to_int(HK_R(2.75)), 2);
  assert_int_equal(hk_to_int(HK_R(-2.75)), -2); /* toward zero */
  assert_int_equal(hk_from_int(3).v, 3 * ONE);
  assert_int_equal(hk_from_int(-3).v, -3 * ONE);
  hk_assert_close(hk_to_double(HK_REAL_MAX), (double)INT32_MAX / (double)ONE, 0);
  assert_true(hk_isfinite(HK_REAL_MAX));
  assert_true(hk_lt(hk_neg(HK_REAL_MAX), HK_REAL_MAX) && hk_le(HK_EPS, HK_EPS) && hk_gt(HK_EPS, hk_zero()));
  assert_int_equal(hk_sign(hk_neg(HK_EPS)).v, -ONE);
  assert_int_equal(hk_clamp(HK_R(5), HK_R(-1), HK_R(1)).v, ONE);
  expect_counts(0, 0, 0);
}

/* no operation yields INT32_MIN, however far out its exact result is */
static void test_never_int32_min(void **state) {
  (void)state;
  const hk_real lo = hk_neg(HK_REAL_MAX), hi = HK_REAL_MAX;
  hk_real r[] = {
      hk_sub(lo, HK_EPS),
      hk_add(lo, hk_neg(HK_EPS)),
      hk_add(lo, lo),
      hk_sub(lo, hi),
      hk_mul(lo, hi),
      hk_mul(lo, R(2 * ONE)),
      hk_madd(lo, hi, hi),
      hk_madd(lo, lo, hi),
      hk_msub(lo, hi, hi),
      hk_div(lo, R(ONE / 2)),
      hk_div(hi, hk_neg(HK_EPS)),
      hk_div(lo, R(0)),
      hk_muli(lo, 2),
      hk_muli(hi, -2),
      hk_muli(lo, INT32_MAX),
      hk_from_int(INT32_MIN),
      hk_from_double(-1e300),
      hk_from_double(-HUGE_VAL),
      hk_from_double(-2147483648.0 / (double)ONE),
      HK_R(-1e30),
      hk_acc_real(hk_acc_from_double(-1e12)),
      hk_coef_madd(lo, hk_coef_of(0.5), lo),
      hk_coef_mul(hk_coef_of(-0.9999), lo),
  };
  for (size_t i = 0; i < sizeof r / sizeof r[0]; i++) {
    assert_true(r[i].v != INT32_MIN);
    assert_true(r[i].v >= -INT32_MAX);
  }
  /* random operands, every binary operation */
  for (int i = 0; i < 200000; i++) {
    hk_real a = R(rnd_raw()), b = R(rnd_raw()), c = R(rnd_raw());
    hk_real t[] = {hk_add(a, b), hk_sub(a, b), hk_mul(a, b), hk_madd(a, b, c), hk_msub(a, b, c),
                   hk_div(a, b), hk_muli(a, (int32_t)(rng() % 2001u) - 1000)};
    for (size_t k = 0; k < sizeof t / sizeof t[0]; k++) assert_true(t[k].v != INT32_MIN);
  }
}

/* exact cases of round-to-nearest with ties away from zero, negative ones included */
static void test_rounding_cases(void **state) {
  (void)state;
  const hk_real half = R(ONE / 2), three = R(3), m3 = R(-3);
  /* hk_mul: 3 LSB * 0.5 = 1.5 LSB */
  assert_int_equal(hk_mul(three, half).v, 2);
  assert_int_equal(hk_mul(m3, half).v, -2);
  assert_int_equal(hk_mul(three, hk_neg(half)).v, -2);
  assert_int_equal(hk_mul(m3, hk_neg(half)).v, 2);
  assert_int_equal(hk_mul(HK_EPS, half).v, 1);          /* 0.5 LSB */
  assert_int_equal(hk_mul(hk_neg(HK_EPS), half).v, -1); /* -0.5 LSB */
  assert_int_equal(hk_mul(R(5), hk_neg(half)).v, -3);   /* -2.5 LSB */
  /* just below and above a tie: 3 LSB * (0.5 -+ 1 LSB) */
  assert_int_equal(hk_mul(m3, R(ONE / 2 - 1)).v, -1);
  assert_int_equal(hk_mul(m3, R(ONE / 2 + 1)).v, -2);
  /* a quarter: -0.75 LSB -> -1, -0.25 LSB -> 0 */
  assert_int_equal(hk_mul(m3, R(ONE / 4)).v, -1);
  assert_int_equal(hk_mul(hk_neg(HK_EPS), R(ONE / 4)).v, 0);
  /* hk_madd / hk_msub round once: 0 + (-1.5 LSB) and 1 LSB - 2.5 LSB */
  assert_int_equal(hk_madd(R(0), m3, half).v, -2);
  assert_int_equal(hk_madd(HK_EPS, R(-5), half).v, -2); /* 1 - 2.5 = -1.5 */
  assert_int_equal(hk_msub(HK_EPS, R(5), half).v, -2);
  assert_int_equal(hk_msub(R(0), three, half).v, -2);
  assert_int_equal(hk_msub(R(0), m3, half).v, 2);
  /* hk_div: 3 LSB / 2 = 1.5 LSB, -1 LSB / 2 = -0.5, -1 / 3, -2 / 3 */
  assert_int_equal(hk_div(three, R(2 * ONE)).v, 2);
  assert_int_equal(hk_div(m3, R(2 * ONE)).v, -2);
  assert_int_equal(hk_div(three, R(-2 * ONE)).v, -2);
  assert_int_equal(hk_div(hk_neg(HK_EPS), R(2 * ONE)).v, -1);
  assert_int_equal(hk_div(hk_neg(HK_EPS), R(3 * ONE)).v, 0);
  assert_int_equal(hk_div(R(-2), R(3 * ONE)).v, -1);
  assert_int_equal(hk_div(R(ONE), R(3 * ONE)).v, (int32_t)((ONE + 1) / 3)); /* 1/3 rounded */
  /* hk_acc_real: a half LSB of the accumulator rounds away from zero */
  assert_int_equal(hk_acc_real((hk_acc){3 * ((int64_t)1 << (32 - F)) / 2}).v, 2);
  assert_int_equal(hk_acc_real((hk_acc){-3 * ((int64_t)1 << (32 - F)) / 2}).v, -2);
  assert_int_equal(hk_acc_real((hk_acc){-((int64_t)1 << (31 - F)) + 1}).v, 0);
  expect_counts(0, 0, 0);
}

/* random operands against exact integer references, saturation counts included */
static void test_ops_random(void **state) {
  (void)state;
  for (int i = 0; i < 500000; i++) {
    int64_t a = rnd_raw(), b = rnd_raw(), c = rnd_raw();
    int32_t n = (int32_t)(rng() % 4001u) - 2000;
    assert_int_equal(hk_add(R(a), R(b)).v, ref_sat(a + b));
    assert_int_equal(hk_sub(R(a), R(b)).v, ref_sat(a - b));
    assert_int_equal(hk_mul(R(a), R(b)).v, ref_sat(ref_div(a * b, ONE)));
    assert_int_equal(hk_madd(R(a), R(b), R(c)).v, ref_sat(ref_div(a * ONE + b * c, ONE)));
    assert_int_equal(hk_msub(R(a), R(b), R(c)).v, ref_sat(ref_div(a * ONE - b * c, ONE)));
    assert_int_equal(hk_muli(R(a), n).v, ref_sat(a * n));
    if (b != 0) assert_int_equal(hk_div(R(a), R(b)).v, ref_sat(ref_div(a * ONE, b)));
    assert_int_equal(hk_num_counters.saturations, ref_sats);
  }
  assert_true(ref_sats > 1000); /* the mix does reach saturation */
  assert_int_equal(hk_num_counters.div_by_zero, 0);
  assert_int_equal(hk_num_counters.domain, 0);
}

static void test_div_by_zero(void **state) {
  (void)state;
  assert_int_equal(hk_div(HK_R(1.5), R(0)).v, INT32_MAX);
  expect_counts(0, 1, 0);
  assert_int_equal(hk_div(HK_EPS, R(0)).v, INT32_MAX);
  assert_int_equal(hk_div(hk_neg(HK_EPS), R(0)).v, -INT32_MAX);
  assert_int_equal(hk_div(hk_neg(HK_REAL_MAX), R(0)).v, -INT32_MAX);
  expect_counts(0, 4, 0);
  assert_int_equal(hk_div(R(0), R(0)).v, 0);
  expect_counts(0, 5, 0);
  /* a non-zero divisor does not count */
  assert_int_equal(hk_div(R(0), HK_EPS).v, 0);
  expect_counts(0, 5, 0);
}

/* each saturating operation counts exactly one saturation, in-range ones none */
static void test_saturation_counts(void **state) {
  (void)state;
  const hk_real hi = HK_REAL_MAX, lo = hk_neg(HK_REAL_MAX);
  struct {
    hk_real got;
    int32_t want;
  } c[] = {
      {hk_add(hi, HK_EPS), INT32_MAX},
      {hk_add(lo, hk_neg(HK_EPS)), -INT32_MAX},
      {hk_sub(hi, hk_neg(HK_EPS)), INT32_MAX},
      {hk_sub(lo, HK_EPS), -INT32_MAX},
      {hk_mul(hi, R(ONE + 1)), INT32_MAX},
      {hk_mul(lo, R(ONE + 1)), -INT32_MAX},
      {hk_mul(hi, lo), -INT32_MAX},
      {hk_madd(hi, HK_EPS, R(ONE)), INT32_MAX},
      {hk_madd(lo, R(-ONE), HK_EPS), -INT32_MAX},
      {hk_msub(lo, R(ONE), HK_EPS), -INT32_MAX},
      {hk_div(hi, R(ONE / 2)), INT32_MAX},
      {hk_div(hi, R(-ONE / 2)), -INT32_MAX},
      {hk_div(HK_R(1), HK_EPS), (ONE * ONE > MAXV) ? INT32_MAX : (int32_t)(ONE * ONE)},
      {hk_muli(hi, 2), INT32_MAX},
      {hk_from_int(INT32_MAX), INT32_MAX},
      {hk_from_double(1e300), INT32_MAX},
      {hk_from_double(-1e300), -INT32_MAX},
      {hk_from_double(HUGE_VAL), INT32_MAX},
      {hk_from_double(-HUGE_VAL), -INT32_MAX},
  };
  uint32_t want_sats = 0;
  for (size_t i = 0; i < sizeof c / sizeof c[0]; i++) {
    assert_int_equal(c[i].got.v, c[i].want);
    if (i != 12 || ONE * ONE > MAXV) want_sats++;
  }
  expect_counts(want_sats, 0, 0);
  /* exactly at the ends: no saturation */
  assert_int_equal(hk_add(R(MAXV - 1), HK_EPS).v, INT32_MAX);
  assert_int_equal(hk_sub(R(-MAXV + 1), HK_EPS).v, -INT32_MAX);
  assert_int_equal(hk_mul(hi, R(ONE)).v, INT32_MAX);
  assert_int_equal(hk_mul(lo, R(ONE)).v, -INT32_MAX);
  assert_int_equal(hk_madd(R(MAXV - 1), HK_EPS, R(ONE)).v, INT32_MAX);
  assert_int_equal(hk_div(lo, R(ONE)).v, -INT32_MAX);
  assert_int_equal(hk_muli(lo, 1).v, -INT32_MAX);
  expect_counts(want_sats, 0, 0);
}

static void test_from_double(void **state) {
  (void)state;
  /* NaN: 0, a domain error, nothing else */
  assert_int_equal(hk_from_double(NAN).v, 0);
  expect_counts(0, 0, 1);
  const double lsb = ldexp(1.0, -F);
  /* exact halves of the LSB round away from zero */
  assert_int_equal(hk_from_double(0.5 * lsb).v, 1);
  assert_int_equal(hk_from_double(-0.5 * lsb).v, -1);
  assert_int_equal(hk_from_double(1.5 * lsb).v, 2);
  assert_int_equal(hk_from_double(-1.5 * lsb).v, -2);
  assert_int_equal(hk_from_double(-2.5 * lsb).v, -3);
  assert_int_equal(hk_from_double(0.25 * lsb).v, 0);
  assert_int_equal(hk_from_double(-0.75 * lsb).v, -1);
  assert_int_equal(hk_from_double(-0.0).v, 0);
  expect_counts(0, 0, 1);
  /* against libm's round() over the whole range, except within 1 LSB of each end: there
   * hk_from_double counts a saturation also for values that round to +-INT32_MAX exactly
   * (|d| * 2^F in [2^31 - 1.5, 2^31 - 0.5)), which this test does not pin down */
  for (int i = 0; i < 500000; i++) {
    double d = ldexp((double)rnd_raw() + (double)(rng() % 1001u) / 1000.0 - 0.5, -F);
    double s = ldexp(d, F);
    if (fabs(s) > 2147483646.0 && fabs(s) < 2147483648.0) continue;
    int64_t want = ref_from_double(d);
    assert_int_equal(hk_from_double(d).v, want);
    assert_int_equal(hk_num_counters.saturations, ref_sats);
  }
  /* round trips (the two ends are left out, see above) */
  for (int i = 0; i < 200000; i++) {
    hk_real x = R(rnd_raw());
    if (x.v == INT32_MAX || x.v == -INT32_MAX) continue;
    assert_int_equal(hk_from_double(hk_to_double(x)).v, x.v);
  }
  assert_int_equal(hk_num_counters.saturations, ref_sats);
  assert_int_equal(hk_num_counters.domain, 1);
}

/* HK_R / HK_RINIT: compile-time rounding to nearest, ties away from zero, saturation */
static const hk_real lit[] = {
    HK_RINIT(0.5 / (double)HK_FIX_ONE),  HK_RINIT(-0.5 / (double)HK_FIX_ONE), HK_RINIT(1.5 / (double)HK_FIX_ONE),
    HK_RINIT(-1.5 / (double)HK_FIX_ONE), HK_RINIT(2.5 / (double)HK_FIX_ONE),  HK_RINIT(-2.5 / (double)HK_FIX_ONE),
    HK_RINIT(0.49 / (double)HK_FIX_ONE), HK_RINIT(-0.49 / (double)HK_FIX_ONE), HK_RINIT(1e30),
    HK_RINIT(-1e30),                     HK_RINIT(1.0),                        HK_RINIT(-1.0 / 3.0),
};

static void test_literals(void **state) {
  (void)state;
  const int64_t want[] = {1, -1, 2, -2, 3, -3, 0, 0, MAXV, -MAXV, ONE, 0};
  for (size_t i = 0; i < 11; i++) assert_int_equal(lit[i].v, want[i]);
  assert_int_equal(lit[11].v, (int64_t)round(-ldexp(1.0, F) / 3.0));
  /* the expression form agrees with run-time conversion by libm round() */
  assert_int_equal(HK_R(3.14159265358979323846).v, (int64_t)round(ldexp(3.14159265358979323846, F)));
  assert_int_equal(HK_R(-2.718281828459045).v, (int64_t)round(ldexp(-2.718281828459045, F)));
  assert_int_equal(HK_R(0.1).v, (int64_t)round(ldexp(0.1, F)));
  assert_int_equal(HK_R(-0.1).v, (int64_t)round(ldexp(-0.1, F)));
  assert_int_equal(HK_PI.v, (int64_t)round(ldexp(3.14159265358979323846, F)));
  expect_counts(0, 0, 0); /* literals never count */
}

static void test_acc_coef(void **state) {
  (void)state;
  const int64_t acc_one = (int64_t)1 << 32;
  /* hk_acc_of / hk_acc_real / hk_acc_to_double round trip exactly */
  for (int i = 0; i < 200000; i++) {
    hk_real x = R(rnd_raw());
    hk_acc a = hk_acc_of(x);
    assert_true(a.v == (int64_t)x.v * (acc_one / ONE));
    assert_int_equal(hk_acc_real(a).v, x.v);
    assert_true(hk_acc_to_double(a) == hk_to_double(x));
    assert_true(hk_acc_from_double(hk_acc_to_double(a)).v == a.v);
  }
  /* hk_acc_real rounds and saturates, hk_acc_add / sub are exact */
  for (int i = 0; i < 200000; i++) {
    int64_t v = (int64_t)(rng() >> 20) - ((int64_t)1 << 43); /* |value| up to 2^11 */
    if (i % 4 == 0) v *= 1 << 10;                            /* past the hk_real range for F>=11 */
    assert_int_equal(hk_acc_real((hk_acc){v}).v, ref_sat(ref_div(v, acc_one / ONE)));
    assert_int_equal(hk_num_counters.saturations, ref_sats);
    int64_t w = (int64_t)(rng() >> 20) - ((int64_t)1 << 43);
    assert_true(hk_acc_add((hk_acc){v}, (hk_acc){w}).v == v + w);
    assert_true(hk_acc_sub((hk_acc){v}, (hk_acc){w}).v == v - w);
  }
  /* hk_coef_of rounds to Q.32 and saturates below 1 in magnitude */
  for (int i = 0; i < 200000; i++) {
    double d = ((double)(rng() >> 11) / 9007199254740992.0) * 2.0 - 1.0;
    assert_true(hk_coef_of(d).v == (int64_t)round(ldexp(d, 32)));
  }
  assert_true(hk_coef_of(0.5).v == acc_one / 2);
  assert_true(hk_coef_of(-1e-4 / 6).v == (int64_t)round(ldexp(-1e-4 / 6, 32)));
  uint32_t sats = hk_num_counters.saturations;
  assert_true(hk_coef_of(1.0).v == acc_one - 1);
  assert_true(hk_coef_of(-1.0).v == -(acc_one - 1));
  assert_true(hk_coef_of(5.0).v == acc_one - 1);
  assert_int_equal(hk_num_counters.saturations, sats + 3);
  /* hk_acc_madd, hk_coef_mul, hk_coef_madd against exact references */
  ref_sats = hk_num_counters.saturations;
  for (int i = 0; i < 300000; i++) {
    hk_coef c = {(int64_t)(rng() % (uint64_t)(2 * acc_one - 1)) - (acc_one - 1)};
    if (i % 3 == 0) c.v /= 4096; /* small coefficients such as h*a/6 */
    hk_real k = R(rnd_raw()), y = R(rnd_raw());
    hk_acc a = {(int64_t)(rng() >> 14) - ((int64_t)1 << 49)};
    assert_true(hk_acc_madd(a, c, k).v == a.v + ref_div(c.v * k.v, ONE));
    assert_int_equal(hk_coef_mul(c, k).v, ref_sat(ref_div(c.v * k.v, acc_one)));
    assert_int_equal(hk_coef_madd(y, c, k).v, ref_sat(y.v + ref_div(c.v * k.v, acc_one)));
    assert_int_equal(hk_num_counters.saturations, ref_sats);
  }
  /* hk_acc_from_double rounds to Q.32; far out it saturates and counts */
  assert_true(hk_acc_from_double(1.5 / 4294967296.0).v == 2);
  assert_true(hk_acc_from_double(-1.5 / 4294967296.0).v == -2);
  assert_true(hk_acc_from_double(-1234.5678).v == (int64_t)round(ldexp(-1234.5678, 32)));
  sats = hk_num_counters.saturations;
  assert_true(hk_acc_from_double(1e300).v > 0);
  assert_true(hk_acc_from_double(-1e300).v < 0);
  assert_int_equal(hk_num_counters.saturations, sats + 2);
  assert_int_equal(hk_num_counters.div_by_zero, 0);
  assert_int_equal(hk_num_counters.domain, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup(test_extremes, setup),
      cmocka_unit_test_setup(test_never_int32_min, setup),
      cmocka_unit_test_setup(test_rounding_cases, setup),
      cmocka_unit_test_setup(test_ops_random, setup),
      cmocka_unit_test_setup(test_div_by_zero, setup),
      cmocka_unit_test_setup(test_saturation_counts, setup),
      cmocka_unit_test_setup(test_from_double, setup),
      cmocka_unit_test_setup(test_literals, setup),
      cmocka_unit_test_setup(test_acc_coef, setup),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
