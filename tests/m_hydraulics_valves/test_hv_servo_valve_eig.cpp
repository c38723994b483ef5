// test_hv_servo_valve_eig.cpp - the spool stage's Jacobian (analytic partials, SI states) has the
// closed-form poles -zeta w_n +- j w_n sqrt(1 - zeta^2) (Eigen; host double build).
#include <cmath>
#include <complex>
#include <cstdio>

#include "hk_eig.hpp"
extern "C" {
#include "hk_test.h"
#include "hydraulics/servo_valve.h"
}

static void test_poles(void **state) {
  (void)state;
  const double cases[][2] = {{628.3185307179586, 0.7}, {2000, 0.2}, {300, 1.5}};
  for (const auto &c : cases) {
    hk_servo_valve v;
    hk_msg msg;
    const double p[] = {c[0], c[1], 1e6, 1};
    assert_int_equal(hk_servo_valve_class.init(&v, p, &msg), HK_OK);
    const double x[2] = {0.1, 0.01}, u[1] = {0.2};
    const int32_t d[1] = {0};
    auto a = hk_model_jacobian(&hk_servo_valve_class, &v, x, d, u);
    auto ev = hk_eigvals(a.data(), 2);
    std::complex<double> s = std::sqrt(std::complex<double>(c[1] * c[1] - 1, 0)) * c[0];
    std::complex<double> e1 = -c[1] * c[0] - s, e2 = -c[1] * c[0] + s;
    if (e1.imag() > e2.imag() || (e1.imag() == e2.imag() && e1.real() > e2.real())) std::swap(e1, e2);
    std::printf("w_n %g zeta %g: poles %.9g%+.9gj, %.9g%+.9gj (closed form %.9g%+.9gj, %.9g%+.9gj)\n", c[0], c[1],
                ev[0].real(), ev[0].imag(), ev[1].real(), ev[1].imag(), e1.real(), e1.imag(), e2.real(), e2.imag());
    assert_true(std::abs(ev[0] - e1) < 1e-9 * c[0]);
    assert_true(std::abs(ev[1] - e2) < 1e-9 * c[0]);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_poles)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
