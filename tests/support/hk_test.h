/* hk_test.h - shared helpers for hilkit's CMocka tests. */
#ifndef HK_TEST_H
#define HK_TEST_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
/* cmocka.h needs the four headers above */
#include <cmocka.h>

#include "hk_real.h"

/** True when the CI environment variable is "true": skips for missing tools then fail. */
int hk_test_ci(void);

/** Points of a sweep: all of them on the host, a twentieth under an emulator (cross builds
 *  define HK_TEST_EMULATED), so the emulated suites stay within minutes. The verdicts and
 *  tolerances are the same; only the sample count differs. */
#ifdef HK_TEST_EMULATED
#define HK_N(n) ((n) / 20 + 1)
#else
#define HK_N(n) (n)
#endif

/** Absolute tolerance a test uses in the current scalar build: pick one of three. */
#if HK_SCALAR == HK_SCALAR_DOUBLE
#define HK_TOL(d, f, x) (d)
#elif HK_SCALAR == HK_SCALAR_FLOAT
#define HK_TOL(d, f, x) (f)
#else
#define HK_TOL(d, f, x) (x)
#endif

/** Fail with a message when |a - b| > tol (doubles). */
#define hk_assert_close(a, b, tol) hk_assert_close_((a), (b), (tol), #a, __FILE__, __LINE__)
void hk_assert_close_(double a, double b, double tol, const char *what, const char *file, int line);

#endif
