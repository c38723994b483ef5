/* test_math.c - hk_sqrt, hk_sin, hk_cos, hk_atan2, hk_exp against the C library, every build.
 *
 * Each test sweeps one function, prints the largest error it measured (print_message) and
 * asserts a bound a little above that measurement:
 * - fixed build: absolute error in LSB (2^-HK_FIX_FRAC) against libm in double on the exact
 *   input value; hk_sqrt is also checked for exact rounding in integer arithmetic;
 * - float build: against libm in double, as ulps of float plus absolute/relative error, and a
 *   printed checksum of the results (hilkit's own functions: the same on every target);
 * - double build: against the long double functions (sinl, ...), as ulps of double plus
 *   absolute/relative error (where long double is no wider than double the reference is libm
 *   in double itself and the errors measure 0).
 * Sweeps scale with the range of the fixed format (HK_FIX_FRAC 8..28).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hk_math.h"
#include "hk_test.h"

/* ---- reference functions and error metric ---------------------------------------------- */

#if HK_SCALAR == HK_SCALAR_DOUBLE
typedef long double ref_t;
#define REF_SIN(x) sinl(x)
#define REF_COS(x) cosl(x)
#define REF_ATAN2(y, x) atan2l((y), (x))
#define REF_EXP(x) expl(x)
#define REF_SQRT(x) sqrtl(x)
#define REF_FABS(x) fabsl(x)
#define MANT_DIG DBL_MANT_DIG
#define MIN_EXP DBL_MIN_EXP
#else
typedef double ref_t;
#define REF_SIN(x) sin(x)
#define REF_COS(x) cos(x)
#define REF_ATAN2(y, x) atan2((y), (x))
#define REF_EXP(x) exp(x)
#define REF_SQRT(x) sqrt(x)
#define REF_FABS(x) fabs(x)
#if HK_SCALAR == HK_SCALAR_FLOAT
#define MANT_DIG FLT_MANT_DIG
#define MIN_EXP FLT_MIN_EXP
#endif
#endif

/* the exact value of an hk_real, in the reference type */
static ref_t val(hk_real x) {
#if HK_SCALAR == HK_SCALAR_DOUBLE
  return (ref_t)x;
#else
  return (ref_t)hk_to_double(x);
#endif
}

#if HK_SCALAR == HK_SCALAR_FIXED
static const double lsb = 1.0 / (double)HK_FIX_ONE;
/* largest representable magnitude */
static const double rmax = (double)INT32_MAX / (double)HK_FIX_ONE;
/* tolerance of the spot checks: half an LSB, plus the error of the double reference */
#define TOL_FIX (0.5 * lsb + 1e-12)
#else
static const double rmax = 1e30;
#define TOL_FIX 0.0
#endif

/* an input value: fixed rounds d to the grid (by libm, so that no counter moves; all sweep
 * points lie inside the range) */
static hk_real in(double d) {
#if HK_SCALAR == HK_SCALAR_FIXED
  double s = round(ldexp(d, HK_FIX_FRAC));
  assert_true(s >= -(double)INT32_MAX && s <= (double)INT32_MAX);
  return (hk_real){(int32_t)s};
#else
  return hk_from_double(d);
#endif
}

/** Largest error seen by a sweep: in LSB (fixed) or in ulps of hk_real (float, double). */
typedef struct stat {
  double max;     /* the metric */
  double max_abs; /* absolute error */
  double max_rel; /* relative error (where the reference is not 0) */
  double at_a, at_b;
  long n;
  long n_over; /* fixed: results off by more than half an LSB (not correctly rounded) */
} stat;

#if HK_SCALAR != HK_SCALAR_FIXED
/* the spacing of hk_real values at the magnitude of r */
static ref_t ulp_of(ref_t r) {
  int e;
  ref_t a = REF_FABS(r);
#if HK_SCALAR == HK_SCALAR_DOUBLE
  (void)frexpl(a, &e);
  if (e < MIN_EXP) e = MIN_EXP;
  return ldexpl(1.0L, e - MANT_DIG);
#else
  (void)frexp(a, &e);
  if (e < MIN_EXP) e = MIN_EXP;
  return ldexp(1.0, e - MANT_DIG);
#endif
}
#endif

static void stat_add(stat *s, hk_real y, ref_t ref, double a, double b) {
  ref_t d = REF_FABS(val(y) - ref);
  double m;
#if HK_SCALAR == HK_SCALAR_FIXED
  m = (double)d / lsb;
#else
  m = (double)(d / ulp_of(ref));
#endif
  s->n++;
#if HK_SCALAR == HK_SCALAR_FIXED
  if (m > 0.5 + 1e-6) s->n_over++;
#endif
  if ((double)d > s->max_abs) s->max_abs = (double)d;
  if (ref != 0 && (double)(d / REF_FABS(ref)) > s->max_rel) s->max_rel = (double)(d / REF_FABS(ref));
  if (m > s->max) {
    s->max = m;
    s->at_a = a;
    s->at_b = b;
  }
}

static void stat_report(const char *what, const stat *s, double bound) {
#if HK_SCALAR == HK_SCALAR_FIXED
  print_message("[%s Q%d.%d] %-34s n=%-9ld max err %.6f LSB (abs %.3g) at %.10g %.10g; "
                "%ld not correctly rounded\n",
                HK_SCALAR_NAME, 31 - HK_FIX_FRAC, HK_FIX_FRAC, what, s->n, s->max, s->max_abs,
                s->at_a, s->at_b, s->n_over);
#else
  print_message("[%s] %-34s n=%-9ld max err %.4f ulp, abs %.3g, rel %.3g at %.10g %.10g\n",
                HK_SCALAR_NAME, what, s->n, s->max, s->max_abs, s->max_rel, s->at_a, s->at_b);
#endif
  if (!(s->max <= bound)) {
    print_error("%s: max error %.6f exceeds the bound %.6f\n", what, s->max, bound);
    fail();
  }
}

/* Bounds asserted, a little above the measurement (see the table in hk_math.h). */
#if HK_SCALAR == HK_SCALAR_FIXED
#define B_SIN 0.501
#define B_ATAN2 0.501
#define B_SQRT 0.501
#define B_EXP 0.501
#elif HK_SCALAR == HK_SCALAR_FLOAT
/* hilkit's own functions (hk_math.c), the same bits on every C library */
#define B_SIN 0.8   /* sin 0.751, cos 0.737 ulp measured; 0.778 over every float */
#define B_ATAN2 0.6 /* 0.529 ulp */
#define B_SQRT 0.501
#define B_EXP 0.65 /* 0.611 ulp; 0.624 over every float with a normal result */
#else
#define B_SIN 0.6   /* sin/cos: 0.561 ulp (cos near pi/2) */
#define B_ATAN2 0.6 /* atan2: 0.520 ulp */
#define B_SQRT 0.501
#define B_EXP 0.55 /* exp: 0.506 ulp */
#endif

/* a small deterministic generator (xorshift64*) */
static uint64_t rng_state = UINT64_C(0x9E3779B97F4A7C15);
static uint64_t rng(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return rng_state * UINT64_C(2685821657736338717);
}
/* uniform in [lo, hi] */
static double rng_uniform(double lo, double hi) {
  return lo + (hi - lo) * ((double)(rng() >> 11) / 9007199254740992.0);
}

static double dmin(double a, double b) { return a < b ? a : b; }

/* the input grid step of a dense sweep: every raw value in fixed up to max_points */
static double step_for(double lo, double hi, double max_points) {
#if HK_SCALAR == HK_SCALAR_FIXED
  double st = lsb;
  while ((hi - lo) / st > max_points) st *= 2.0;
  /* an odd multiple of the LSB so that the grid does not stay aligned to round values */
  return st > lsb ? st + lsb : st;
#else
  return (hi - lo) / max_points;
#endif
}

static int setup(void **state) {
  (void)state;
  hk_num_reset();
  return 0;
}

static void assert_no_counts(void) {
  assert_int_equal(hk_num_counters.saturations, 0);
  assert_int_equal(hk_num_counters.div_by_zero, 0);
  assert_int_equal(hk_num_counters.domain, 0);
}

/* ---- sin and cos ------------------------------------------------------------------------ */

static void sweep_sincos(stat *ss, stat *sc, double x0) {
  hk_real x = in(x0);
  ref_t xv = val(x);
  hk_real s = hk_sin(x), c = hk_cos(x);
  stat_add(ss, s, REF_SIN(xv), (double)xv, 0);
  stat_add(sc, c, REF_COS(xv), (double)xv, 0);
  /* odd and even symmetry hold exactly */
  assert_true(hk_eq(hk_sin(hk_neg(x)), hk_neg(s)));
  assert_true(hk_eq(hk_cos(hk_neg(x)), c));
}

static void test_sincos_sweep(void **state) {
  (void)state;
  double r = dmin(100.0, rmax * 0.999);
  stat ss = {0}, sc = {0};
  double st = step_for(-r, r, HK_N(4e6));
  for (double x = -r; x <= r; x += st) sweep_sincos(&ss, &sc, x);
  char what[64];
  snprintf(what, sizeof what, "sin [-%g, %g]", r, r);
  stat_report(what, &ss, B_SIN);
  snprintf(what, sizeof what, "cos [-%g, %g]", r, r);
  stat_report(what, &sc, B_SIN);
  assert_no_counts();
}

/* dense windows around multiples of pi/2 (where the reduction cancels most) */
static void test_sincos_near_pi(void **state) {
  (void)state;
  double r = dmin(100.0, rmax * 0.999);
  stat ss = {0}, sc = {0};
  int mmax = (int)(r / 1.5707963267948966);
  for (int m = -mmax; m <= mmax; m++) {
    double c = (double)m * 1.5707963267948966;
#if HK_SCALAR == HK_SCALAR_FIXED
    for (int j = -1500; j <= 1500; j++) sweep_sincos(&ss, &sc, c + j * lsb);
#elif HK_SCALAR == HK_SCALAR_FLOAT
    float f = (float)c;
    for (int j = 0; j < 1500; j++) {
      sweep_sincos(&ss, &sc, (double)f);
      sweep_sincos(&ss, &sc, (double)-f);
      f = nextafterf(f, 1e30f);
    }
    f = (float)c;
    for (int j = 0; j < 1500; j++) f = nextafterf(f, -1e30f), sweep_sincos(&ss, &sc, (double)f);
#else
    double f = c;
    for (int j = 0; j < 1500; j++) {
      sweep_sincos(&ss, &sc, f);
      f = nextafter(f, 1e300);
    }
    f = c;
    for (int j = 0; j < 1500; j++) f = nextafter(f, -1e300), sweep_sincos(&ss, &sc, f);
#endif
  }
  char what[64];
  snprintf(what, sizeof what, "sin near k*pi/2, |x| <= %g", r);
  stat_report(what, &ss, B_SIN);
  snprintf(what, sizeof what, "cos near k*pi/2, |x| <= %g", r);
  stat_report(what, &sc, B_SIN);
  assert_no_counts();
}

/* large arguments: the whole fixed range (+-32767 in Q15.16), +-32000 in floating point;
 * random, at the ends and near multiples of pi/2 */
static void test_sincos_large(void **state) {
  (void)state;
  double r = dmin(32000.0, rmax);
#if HK_SCALAR == HK_SCALAR_FIXED
  r = rmax;
#endif
  stat ss = {0}, sc = {0};
  for (int i = 0; i < (int)HK_N(1000000); i++) sweep_sincos(&ss, &sc, rng_uniform(-r, r));
  /* the extremes of the format and multiples of pi/2 near the top */
  sweep_sincos(&ss, &sc, r);
  sweep_sincos(&ss, &sc, -r);
  for (int m = 0; m < 40; m++) {
    double c = (double)(long)(r / 1.5707963267948966 - m * 997) * 1.5707963267948966;
    if (c < 0) break;
#if HK_SCALAR == HK_SCALAR_FIXED
    for (int j = -300; j <= 300; j++)
      if (c + j * lsb <= rmax) sweep_sincos(&ss, &sc, c + j * lsb);
#else
    for (int j = -300; j <= 300; j++) sweep_sincos(&ss, &sc, c * (1.0 + j * 1e-9));
#endif
  }
  char what[64];
  snprintf(what, sizeof what, "sin large |x| <= %g", r);
  stat_report(what, &ss, B_SIN);
  snprintf(what, sizeof what, "cos large |x| <= %g", r);
  stat_report(what, &sc, B_SIN);
  assert_no_counts();
}

#if HK_SCALAR == HK_SCALAR_FLOAT
/* float: every finite argument, up to FLT_MAX (the reduction is exact for all of them): random
 * bit patterns above 32000, the results in [-1, 1] */
static void test_sincos_huge(void **state) {
  (void)state;
  stat ss = {0}, sc = {0};
  const uint32_t lo = 0x46FA0000u, span = 0x7F800000u - lo; /* 32000 .. FLT_MAX */
  for (int i = 0; i < (int)HK_N(1000000); i++) {
    uint32_t u = lo + (uint32_t)(rng() % span);
    float x;
    memcpy(&x, &u, sizeof x);
    sweep_sincos(&ss, &sc, (double)x);
    assert_true(hk_le(hk_abs(hk_sin(x)), HK_R(1)) && hk_le(hk_abs(hk_cos(x)), HK_R(1)));
  }
  sweep_sincos(&ss, &sc, (double)FLT_MAX);
  stat_report("sin huge 32000 <= |x| <= FLT_MAX", &ss, B_SIN);
  stat_report("cos huge 32000 <= |x| <= FLT_MAX", &sc, B_SIN);
  assert_no_counts();
}
#endif

static void test_sincos_special(void **state) {
  (void)state;
  assert_true(hk_eq(hk_sin(HK_R(0)), HK_R(0)));
  assert_true(hk_eq(hk_cos(HK_R(0)), HK_R(1)));
  hk_assert_close(hk_to_double(hk_sin(HK_R(0.5))), sin(0.5), HK_TOL(1e-15, 1e-7, TOL_FIX));
  hk_assert_close(hk_to_double(hk_cos(HK_PI)), -1.0, HK_TOL(1e-15, 1e-7, TOL_FIX));
  assert_no_counts();
}

/* ---- atan2 ------------------------------------------------------------------------------ */

static void check_atan2(stat *s, double y0, double x0) {
  hk_real y = in(y0), x = in(x0);
  ref_t yv = val(y), xv = val(x);
  hk_real a = hk_atan2(y, x);
  if (yv == 0 && xv == 0) {
    assert_true(hk_eq(a, HK_R(0)));
    return;
  }
  ref_t ref = REF_ATAN2(yv, xv);
  if (yv == 0 && xv < 0) ref = REF_FABS(ref); /* +pi: the range is (-pi, pi] */
  stat_add(s, a, ref, (double)yv, (double)xv);
  /* in (-pi, pi] after rounding, sign follows y */
  assert_true(hk_le(a, HK_PI) && hk_ge(a, hk_neg(HK_PI)));
  if (yv > 0) assert_true(hk_ge(a, HK_R(0)));
  if (yv < 0) assert_true(hk_le(a, HK_R(0)));
}

static void test_atan2_grid(void **state) {
  (void)state;
  stat s = {0};
  /* magnitudes: log-spaced over the whole range and the smallest values */
  double mags[160];
  int nm = 0;
#if HK_SCALAR == HK_SCALAR_FIXED
  for (int k = 0; k < 8; k++) mags[nm++] = (k + 1) * lsb;
  for (double m = 10 * lsb; m < rmax && nm < 150; m *= 1.37) mags[nm++] = m;
  mags[nm++] = rmax;
#else
  for (double m = 1e-6; m < 1e6 && nm < 150; m *= 1.37) mags[nm++] = m;
#endif
  double vals[321];
  int nv = 0;
  vals[nv++] = 0;
  for (int k = 0; k < nm; k++) vals[nv++] = mags[k], vals[nv++] = -mags[k];
  for (int i = 0; i < nv; i++)
    for (int j = 0; j < nv; j++) check_atan2(&s, vals[i], vals[j]);
  /* a linear grid over [-10, 10]^2 (or what the format holds) including the axes */
  double gs = dmin(10.0, rmax * 0.99) / 200;
  for (int i = -200; i <= 200; i++)
    for (int j = -200; j <= 200; j++) check_atan2(&s, i * gs, j * gs);
  /* rays at many angles and radii */
  double rr = dmin(1000.0, rmax * 0.7);
  for (int i = 0; i < (int)HK_N(200000); i++) {
    double t = rng_uniform(-3.2, 3.2), rad = rng_uniform(0.0, rr);
    check_atan2(&s, rad * sin(t), rad * cos(t));
  }
  /* random points over the whole range */
  double rfull = dmin(rmax, 32000.0);
  for (int i = 0; i < (int)HK_N(500000); i++) check_atan2(&s, rng_uniform(-rfull, rfull), rng_uniform(-rfull, rfull));
  /* points close to the diagonals and to the octant table boundaries (t = (2i-1)/16) */
  for (int i = 0; i < 17; i++) {
    double t = i / 16.0;
    for (int j = 0; j < 2000; j++) {
      double xx = rng_uniform(0.01, dmin(100.0, rmax * 0.9)), yy = xx * t + rng_uniform(-1e-3, 1e-3);
      check_atan2(&s, yy, xx);
      check_atan2(&s, -xx, -yy);
    }
  }
  stat_report("atan2 grid, all quadrants and axes", &s, B_ATAN2);
  assert_no_counts();
}

static void test_atan2_special(void **state) {
  (void)state;
  assert_true(hk_eq(hk_atan2(HK_R(0), HK_R(0)), HK_R(0)));
  assert_true(hk_eq(hk_atan2(HK_R(0), HK_R(1)), HK_R(0)));
  assert_true(hk_eq(hk_atan2(HK_R(0), HK_R(-1)), HK_PI));
  hk_assert_close(hk_to_double(hk_atan2(HK_R(1), HK_R(0))), 1.5707963267948966, HK_TOL(1e-15, 2e-7, TOL_FIX));
  hk_assert_close(hk_to_double(hk_atan2(HK_R(-1), HK_R(0))), -1.5707963267948966, HK_TOL(1e-15, 2e-7, TOL_FIX));
  hk_assert_close(hk_to_double(hk_atan2(HK_R(-1), HK_R(-1))), -2.356194490192345, HK_TOL(1e-15, 3e-7, TOL_FIX));
#if HK_SCALAR != HK_SCALAR_FIXED
  /* signed zeros: still 0 for (0, 0) and +pi on the negative x axis */
  assert_true(hk_atan2(HK_R(-0.0), HK_R(-0.0)) == 0);
  assert_true(hk_atan2(HK_R(-0.0), HK_R(-1)) == HK_PI);
#else
  /* the extremes of the format */
  hk_assert_close(hk_to_double(hk_atan2(HK_REAL_MAX, HK_REAL_MAX)), 0.7853981633974483, TOL_FIX);
  hk_assert_close(hk_to_double(hk_atan2(hk_neg(HK_REAL_MAX), HK_EPS)), atan2(-rmax, lsb), TOL_FIX);
  hk_assert_close(hk_to_double(hk_atan2(hk_neg(HK_EPS), hk_neg(HK_REAL_MAX))), atan2(-lsb, -rmax), TOL_FIX);
  hk_assert_close(hk_to_double(hk_atan2(HK_EPS, hk_neg(HK_REAL_MAX))), atan2(lsb, -rmax), TOL_FIX);
  assert_true(hk_eq(hk_atan2(hk_neg(HK_EPS), HK_REAL_MAX), HK_R(0))); /* rounds to 0 */
#endif
  assert_no_counts();
}

/* ---- sqrt ------------------------------------------------------------------------------- */

static void check_sqrt(stat *s, double x0) {
  hk_real x = in(x0);
  hk_real r = hk_sqrt(x);
  stat_add(s, r, REF_SQRT(val(x)), (double)val(x), 0);
#if HK_SCALAR == HK_SCALAR_FIXED
  /* exact rounding: (2r - 1)^2 < 4 N < (2r + 1)^2 with N = x.v * 2^F (no ties exist) */
  uint64_t n4 = (uint64_t)x.v * (uint64_t)HK_FIX_ONE * 4u, q = (uint64_t)r.v;
  assert_true(r.v >= 0);
  if (q > 0) assert_true((2 * q - 1) * (2 * q - 1) < n4);
  assert_true(n4 < (2 * q + 1) * (2 * q + 1));
#endif
}

static void test_sqrt_sweep(void **state) {
  (void)state;
  stat s = {0};
  double top = dmin(rmax, 32767.0);
#if HK_SCALAR == HK_SCALAR_FIXED
  for (int32_t v = 0; v <= (int32_t)HK_N(1 << 20); v++) check_sqrt(&s, v * lsb); /* every small value */
  check_sqrt(&s, rmax);
#else
  for (int v = 0; v <= (int)HK_N(1 << 20); v++) check_sqrt(&s, v * 1e-6);
#endif
  double st = step_for(0, top, HK_N(2e6));
  for (double x = 0; x <= top; x += st) check_sqrt(&s, x);
  for (int i = 0; i < (int)HK_N(500000); i++) check_sqrt(&s, rng_uniform(0, top));
  /* near perfect squares and squares of halves */
  for (int k = 1; k * k <= top; k++)
    for (int j = -50; j <= 50; j++) {
#if HK_SCALAR == HK_SCALAR_FIXED
      if (k * k + j * lsb <= top) check_sqrt(&s, k * k + j * lsb);
      if ((k + 0.5) * (k + 0.5) + j * lsb <= top) check_sqrt(&s, (k + 0.5) * (k + 0.5) + j * lsb);
#else
      check_sqrt(&s, k * k * (1 + j * 1e-7));
#endif
    }
  char what[64];
  snprintf(what, sizeof what, "sqrt [0, %g]", top);
  stat_report(what, &s, B_SQRT);
  assert_no_counts();
}

static void test_sqrt_domain(void **state) {
  (void)state;
  assert_true(hk_eq(hk_sqrt(HK_R(0)), HK_R(0)));
  assert_true(hk_eq(hk_sqrt(HK_R(4)), HK_R(2)));
  assert_int_equal(hk_num_counters.domain, 0);
  assert_true(hk_eq(hk_sqrt(HK_R(-1)), HK_R(0)));
  assert_int_equal(hk_num_counters.domain, 1);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(hk_eq(hk_sqrt(hk_neg(HK_EPS)), HK_R(0)));
  assert_true(hk_eq(hk_sqrt(hk_neg(HK_REAL_MAX)), HK_R(0)));
  assert_int_equal(hk_num_counters.domain, 3);
#endif
  assert_int_equal(hk_num_counters.saturations, 0);
}

/* ---- exp -------------------------------------------------------------------------------- */

/* the fixed build: expected saturation where the rounded result leaves the range */
static void check_exp(stat *s, double x0, long *sats) {
  hk_real x = in(x0);
  ref_t ref = REF_EXP(val(x));
  uint32_t before = hk_num_counters.saturations;
  hk_real e = hk_exp(x);
#if HK_SCALAR == HK_SCALAR_FIXED
  if ((double)ref * (double)HK_FIX_ONE >= 2147483646.5) {
    assert_int_equal(e.v, INT32_MAX);
    assert_int_equal(hk_num_counters.saturations, before + 1);
    (*sats)++;
    return;
  }
#else
  (void)sats;
#endif
  assert_int_equal(hk_num_counters.saturations, before);
  assert_true(hk_ge(e, HK_R(0)));
  stat_add(s, e, ref, (double)val(x), 0);
}

static void test_exp_sweep(void **state) {
  (void)state;
  stat s = {0};
  long sats = 0;
#if HK_SCALAR == HK_SCALAR_FIXED
  /* from where the result rounds to 0 to the top of the range */
  double lo = -(HK_FIX_FRAC + 1) * 0.6931471805599453, hi = (31 - HK_FIX_FRAC) * 0.6931471805599453;
  if (lo < -rmax) lo = -rmax;
#else
  double lo = -11.0, hi = 10.3;
#endif
  double st = step_for(lo, hi, HK_N(4e6));
  for (double x = lo; x <= hi; x += st) check_exp(&s, x, &sats);
  for (int i = 0; i < (int)HK_N(500000); i++) check_exp(&s, rng_uniform(lo, hi), &sats);
  char what[64];
  snprintf(what, sizeof what, "exp [%.4g, %.4g]", lo, hi);
  stat_report(what, &s, B_EXP);
  assert_int_equal(hk_num_counters.saturations, sats);
  assert_int_equal(hk_num_counters.domain, 0);
}

/* the ends of the range: the saturation threshold, underflow to 0, and arguments far out */
static void test_exp_edges(void **state) {
  (void)state;
  stat s = {0};
  long sats = 0;
#if HK_SCALAR == HK_SCALAR_FIXED
  double top = log(2147483646.5 / (double)HK_FIX_ONE), bot = log(0.5 * lsb);
  for (int j = -3000; j <= 3000; j++) check_exp(&s, top + j * lsb, &sats);
  if (bot > -rmax)
    for (int j = -3000; j <= 3000; j++) check_exp(&s, bot + j * lsb, &sats);
  /* far out: saturation (counted) or 0 (not counted), over the whole format */
  for (int i = 0; i < (int)HK_N(200000); i++) check_exp(&s, rng_uniform(-rmax, rmax), &sats);
  check_exp(&s, rmax, &sats);
  check_exp(&s, -rmax, &sats);
  assert_true(sats > 0);
  assert_int_equal(hk_num_counters.saturations, sats);
  char what[64];
  snprintf(what, sizeof what, "exp edges and full range");
  stat_report(what, &s, B_EXP);
  assert_true(hk_eq(hk_exp(HK_R(0)), HK_R(1)));
#else
  (void)s;
  (void)sats;
  assert_true(hk_exp(HK_R(0)) == 1);
  assert_int_equal(hk_num_counters.saturations, 0);
  /* overflow to +inf counts a saturation; underflow to 0 and exp(+inf) do not */
  hk_real big = hk_exp(HK_R(1000));
  assert_false(hk_isfinite(big));
  assert_int_equal(hk_num_counters.saturations, 1);
  assert_true(hk_exp(HK_R(-1000)) == 0);
  assert_true(hk_exp(hk_neg(big)) == 0);
  assert_false(hk_isfinite(hk_exp(big)));
  assert_int_equal(hk_num_counters.saturations, 1);
#endif
  assert_int_equal(hk_num_counters.domain, 0);
}

/* ---- float: the same bits everywhere ---------------------------------------------------- */

#if HK_SCALAR == HK_SCALAR_FLOAT
/* The float build's sin, cos, atan2 and exp are hilkit's own (hk_math.c), so their results are
 * the same bits with every C library and on every target (host, Cortex-M4F). A checksum of the
 * results at fixed inputs (FNV-1a over the bit patterns), printed so that builds can be
 * compared. The inputs come from integer arithmetic and exact float operations only, and the
 * same number of them in every build (not HK_N). */
static uint32_t fnv_add(uint32_t h, float v) {
  uint32_t u;
  memcpy(&u, &v, sizeof u);
  for (int i = 0; i < 4; i++) h = (h ^ ((u >> (8 * i)) & 0xFFu)) * 16777619u;
  return h;
}
static uint32_t bits_state = 0x12345678u;
/* a finite float from random bits (xorshift32): every exponent */
static float rand_float(void) {
  for (;;) {
    bits_state ^= bits_state << 13;
    bits_state ^= bits_state >> 17;
    bits_state ^= bits_state << 5;
    if ((bits_state & 0x7F800000u) != 0x7F800000u) {
      float f;
      memcpy(&f, &bits_state, sizeof f);
      return f;
    }
  }
}

static void test_float_checksum(void **state) {
  (void)state;
  const int n = 4096;
  uint32_t h = 2166136261u;
  for (int i = 0; i < n; i++) {
    float a = (float)(i - n / 2) * 0.0625f, r = rand_float(); /* [-128, 128) and anywhere */
    h = fnv_add(fnv_add(h, hk_sin(a)), hk_cos(a));
    h = fnv_add(fnv_add(h, hk_sin(r)), hk_cos(r));
  }
  for (int i = 0; i < n; i++) {
    float a = -104.0f + (float)i * 0.046875f; /* [-104, 88) */
    float r = rand_float();
    h = fnv_add(fnv_add(h, hk_exp(a)), hk_exp(r < 88.0f ? r : -r));
  }
  for (int i = 0; i < n; i++) {
    float ya = (float)(i % 64 - 32) * 0.25f, xa = (float)(i / 64 - 32) * 0.25f;
    float yr = rand_float(), xr = rand_float(); /* in this order (not as two arguments) */
    h = fnv_add(fnv_add(h, hk_atan2(ya, xa)), hk_atan2(yr, xr));
  }
  static const float sp[] = {0.0f,      -0.0f,   1.0f,     -1.0f,    HUGE_VALF,
                             -HUGE_VALF, FLT_MAX, -FLT_MIN, 0x1p-149f};
  for (size_t i = 0; i < sizeof sp / sizeof sp[0]; i++)
    for (size_t j = 0; j < sizeof sp / sizeof sp[0]; j++) h = fnv_add(h, hk_atan2(sp[i], sp[j]));
  print_message("[float] checksum of hk_sin, hk_cos, hk_exp, hk_atan2 results: 0x%08x\n",
                (unsigned)h);
  /* committed: host and Cortex-M4F (and any C library) must give exactly these bits */
  assert_true((unsigned)h == 0x67f5db6eu);
  assert_no_counts();
}
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup(test_sincos_sweep, setup),  cmocka_unit_test_setup(test_sincos_near_pi, setup),
      cmocka_unit_test_setup(test_sincos_large, setup),  cmocka_unit_test_setup(test_sincos_special, setup),
      cmocka_unit_test_setup(test_atan2_grid, setup),    cmocka_unit_test_setup(test_atan2_special, setup),
      cmocka_unit_test_setup(test_sqrt_sweep, setup),    cmocka_unit_test_setup(test_sqrt_domain, setup),
      cmocka_unit_test_setup(test_exp_sweep, setup),     cmocka_unit_test_setup(test_exp_edges, setup),
#if HK_SCALAR == HK_SCALAR_FLOAT
      cmocka_unit_test_setup(test_sincos_huge, setup),   cmocka_unit_test_setup(test_float_checksum, setup),
#endif
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
