// test_harness_eig.cpp - the Eigen linearisation helper on the mass-spring-damper: the
// eigenvalues of its Jacobian are the closed-form poles -c/2m +- j sqrt(k/m - (c/2m)^2).
#include <cmath>
#include <cstdio>

#include "hk_eig.hpp"
extern "C" {
#include "hk_test.h"
#include "mechanics/mass_spring_damper.h"
}

static void test_msd_poles(void **) {
  hk_msd inst;
  double p[3] = {2.0, 50.0, 0.8};
  hk_msg msg;
  assert_int_equal(hk_msd_class.init(&inst, p, &msg), HK_OK);
  double x[2] = {0, 0}, u[1] = {0};
  auto a = hk_model_jacobian(&hk_msd_class, &inst, x, nullptr, u);
  auto ev = hk_eigvals(a.data(), 2);
  double re = -0.8 / 4, im = std::sqrt(25.0 - re * re);
  hk_assert_close(ev[0].real(), re, 1e-12);
  hk_assert_close(ev[0].imag(), -im, 1e-12);
  hk_assert_close(ev[1].imag(), im, 1e-12);
}

int main() {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_msd_poles)};
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
