// test_hv_flow_control_eig.cpp - H6: with the main port closed (x_v = 0) the compensator's drop
// is the whole of p_1 - p_c = 0, p_c = p_1 does not move with x_c, and the Jacobian (analytic
// partials, SI states) has the poles of (4.54)/(4.55): m_c s^2 + A_c^2 (C_3 + C_4)/(C_3 C_4) s +
// K_c, i.e. w_c = sqrt(K_c/m_c), zeta_c = A_c^2 (C_3 + C_4)/(2 C_3 C_4 sqrt(K_c m_c)) (Eigen; host
// double build).
#include <cmath>
#include <complex>
#include <cstdio>

#include "hk_eig.hpp"
extern "C" {
#include "hk_test.h"
#include "hydraulics/flow_control.h"
}

static void test_poles(void **state) {
  (void)state;
  const double cases[][4] = {{0.01, 2e4, 5e-10, 5e-10}, {0.01, 2e4, 3e-9, 1e-9}, {0.002, 5e5, 1e-8, 2e-8}};
  for (const auto &c : cases) {
    hk_flow_control v;
    hk_msg msg;
    double p[15];
    for (int i = 0; i < 15; i++) p[i] = hk_flow_control_class.p[i].nominal;
    p[0] = c[0], p[1] = c[1], p[4] = c[2], p[5] = c[3];
    assert_int_equal(hk_flow_control_class.init(&v, p, &msg), HK_OK);
    const double x[2] = {0.5, 0.0}, u[3] = {0.0, 100, 5};
    const int32_t d[1] = {0};
    auto a = hk_model_jacobian(&hk_flow_control_class, &v, x, d, u);
    auto ev = hk_eigvals(a.data(), 2);
    double ac = p[3], wc = std::sqrt(c[1] / c[0]), zc = ac * ac * (c[2] + c[3]) / (2 * c[2] * c[3] * std::sqrt(c[1] * c[0]));
    std::complex<double> s = std::sqrt(std::complex<double>(zc * zc - 1, 0)) * wc;
    std::complex<double> e1 = -zc * wc - s, e2 = -zc * wc + s;
    if (e1.imag() > e2.imag() || (e1.imag() == e2.imag() && e1.real() > e2.real())) std::swap(e1, e2);
    std::printf("w_c %.6g rad/s zeta_c %.6g: poles %.9g%+.9gj, %.9g%+.9gj (closed form %.9g%+.9gj, %.9g%+.9gj)\n", wc,
                zc, ev[0].real(), ev[0].imag(), ev[1].real(), ev[1].imag(), e1.real(), e1.imag(), e2.real(), e2.imag());
    assert_true(std::abs(ev[0] - e1) < 1e-9 * std::abs(e1) + 1e-6);
    assert_true(std::abs(ev[1] - e2) < 1e-9 * std::abs(e2) + 1e-6);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_poles)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
