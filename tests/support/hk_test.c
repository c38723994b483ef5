/* hk_test.c - shared helpers for hilkit's CMocka tests. */
#include "hk_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int hk_test_ci(void) {
  const char *ci = getenv("CI");
  return ci != NULL && strcmp(ci, "true") == 0;
}

void hk_assert_close_(double a, double b, double tol, const char *what, const char *file, int line) {
  if (!(fabs(a - b) <= tol)) {
    print_error("%s = %.17g, expected %.17g (|diff| %.3g > tol %.3g)\n", what, a, b, fabs(a - b), tol);
    _fail(file, line);
  }
}
