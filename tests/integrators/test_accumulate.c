/* test_accumulate.c - slow states keep their increments: the float build's compensated
 * accumulator (hk_real.h) against the closed form of x' = c.
 *
 * x' = c, x(0) = 1 has x(T) = 1 + c T at every step size. Adding h c to a float state rounds
 * each step to half an ulp of x, so plain float accumulation is off by up to (T/h) ulp/2, an
 * error that grows as h shrinks (0.04 at h = 1e-6 here). The compensated sum keeps the error
 * near one ulp of x(T) for every h (the rounding of h c itself is relative 6e-8 of c T). Float
 * build only: the double build accumulates plainly (its ulp is 2^-52), fixed exactly in Q31.32. */
#include "int_common.h"

static void const_f(void *ctx, const hk_real *x, hk_real *dx) {
  (void)x;
  dx[0] = *(const hk_real *)ctx;
}

static void flat_as_h_shrinks(void **state) {
  (void)state;
  const double c = 0.37, t_end = 1.0, want = 1.0 + c * t_end;
  const hk_real cr = hk_from_double(c);
  /* one ulp of x(T) in the build, and the rounding of c to hk_real carried through T */
  const double ulp = (double)HK_EPS * want, c_err = fabs(hk_to_double(cr) - c) * t_end;
  const hk_method ms[] = {HK_EULER, HK_RK4, HK_HEUN};
  const double hs[] = {1e-3, 1e-4, 1e-5, 1e-6};
  for (size_t mi = 0; mi < sizeof ms / sizeof ms[0]; mi++) {
    double worst = 0;
    for (size_t hi = 0; hi < sizeof hs / sizeof hs[0]; hi++) {
      hk_integrator it;
      hk_ode ode = {.f = const_f, .ctx = (void *)&cr, .n = 1};
      tst s;
      tint_init(&it, ms[mi], hs[hi], 1, NULL);
      tst_set(&s, 1, (const double[]){1.0});
      long n = lround(t_end / hs[hi]);
      for (long k = 0; k < n; k++) tst_step(&it, &ode, &s);
      double err = fabs(tst_get(&s, 0) - want);
      print_message("%-8s h = %g: |x(T) - (1 + c T)| = %.3g (%.2f ulp)\n", hk_method_name(ms[mi]), hs[hi], err,
                    err / ulp);
      /* within 4 ulp of x(T) plus c's own rounding, at every h: no growth as h shrinks */
      assert_true(err <= 4 * ulp + c_err);
      if (err > worst) worst = err;
    }
    print_message("%-8s worst %.2f ulp over h = 1e-3 .. 1e-6\n", hk_method_name(ms[mi]), worst / ulp);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(flat_as_h_shrinks)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
