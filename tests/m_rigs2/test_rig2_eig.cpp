// test_rig2_eig.cpp - linearisations of the rigs of tests/m_rigs2 (Eigen, host double):
// ball_beam at rest at 0 against the closed-form quartic s^4 + (m g R/J_1) s^2 - rho m g^2/J_1 = 0
// (the exact linearisation of (7.133)-(7.134); with R -> 0 it is s^4 = (5/7) m g^2/J_1, the
// corrected (7.143)); two_link and two_link_rne hanging down, against the frequencies of the
// generalized eigenproblem K v = w^2 M_0 v built from the book's M (8.77)-(8.79) and the gravity
// stiffness of (8.87)-(8.88) (Eigen's GeneralizedSelfAdjointEigenSolver).
#include <cmath>
#include <cstdio>

#include "hk_eig.hpp"

extern "C" {
#include "hk_test.h"
#include "rigs/ball_beam.h"
#include "rigs/two_link.h"
}

static void check_poles(const std::vector<std::complex<double>> &got, const std::vector<std::complex<double>> &want,
                        double tol, const char *what) {
  for (const auto &w : want) {
    double best = 1e300;
    for (const auto &g : got) best = std::fmin(best, std::abs(g - w));
    std::printf("%s: pole %.9g%+.9gj, nearest model eigenvalue off by %.3g\n", what, w.real(), w.imag(), best);
    assert_true(best <= tol * std::fmax(1.0, std::abs(w)));
  }
}

static void test_ball_beam(void **state) {
  (void)state;
  const double rs[2] = {0.0127, 1e-4};
  for (double r : rs) {
    double p[7] = {0.02, 0.064, r, 0.4 * 0.064 * r * r, 9.81, 0.43, 0};
    hk_ball_beam b;
    hk_msg msg;
    assert_int_equal(hk_ball_beam_class.init(&b, p, &msg), HK_OK);
    double x[4] = {0, 0, 0, 0}, u[1] = {0};
    int32_t d[1] = {0};
    auto a = hk_model_jacobian(&hk_ball_beam_class, &b, x, d, u);
    auto ev = hk_eigvals(a.data(), 4);
    double j1 = p[0], m = p[1], g = p[4], rho = m / (m + p[3] / (r * r));
    double bq = m * g * r / j1, cq = -rho * m * g * g / j1; // s^4 + bq s^2 + cq = 0
    double sp = (-bq + std::sqrt(bq * bq - 4 * cq)) / 2, sm = (-bq - std::sqrt(bq * bq - 4 * cq)) / 2;
    std::vector<std::complex<double>> want = {std::sqrt(sp), -std::sqrt(sp), {0, std::sqrt(-sm)}, {0, -std::sqrt(-sm)}};
    std::printf("ball_beam R = %g m: quartic roots +-%.9g, +-%.9gj; R -> 0 limit ((5/7) m g^2/J_1)^(1/4) = %.9g\n", r,
                std::sqrt(sp), std::sqrt(-sm), std::pow(5.0 / 7.0 * m * g * g / j1, 0.25));
    check_poles(ev, want, 1e-9, "ball_beam");
    if (r < 1e-3) {
      double lim = std::pow(5.0 / 7.0 * m * g * g / j1, 0.25);
      check_poles(ev, {lim, -lim, {0, lim}, {0, -lim}}, 1e-3, "ball_beam R -> 0 (7.143 corrected)");
    }
  }
}

static void test_two_link(void **state) {
  (void)state;
  const double p[11] = {1.0, 0.6, 0.3, 0.25, 0.15, 0.125, 0.0075, 0.003125, 9.81, 0, 0};
  double m1 = p[0], m2 = p[1], l1 = p[2], lc1 = p[4], lc2 = p[5], i1 = p[6], i2 = p[7], g = p[8];
  Eigen::Matrix2d m0, k;
  m0(0, 0) = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2);
  m0(0, 1) = m0(1, 0) = i2 + m2 * lc2 * lc2 + m2 * l1 * lc2;
  m0(1, 1) = i2 + m2 * lc2 * lc2;
  double g1 = (m1 * lc1 + m2 * l1) * g, g2 = m2 * lc2 * g;
  k << g1 + g2, g2, g2, g2; // d g/d q at q = (-pi/2, 0)
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> ges(k, m0);
  double w1 = std::sqrt(ges.eigenvalues()(0)), w2 = std::sqrt(ges.eigenvalues()(1));
  std::printf("two_link hanging: w = %.9g, %.9g rad/s (generalized eigenproblem of K and M_0)\n", w1, w2);
  const hk_model_class *cls[2] = {&hk_two_link_class, &hk_two_link_rne_class};
  for (auto c : cls) {
    hk_two_link t;
    hk_msg msg;
    assert_int_equal(c->init(&t, p, &msg), HK_OK);
    double x[4] = {-0.25, 0, 0, 0}, u[2] = {0, 0};
    int32_t d[2] = {0, 0};
    auto a = hk_model_jacobian(c, &t, x, d, u);
    auto ev = hk_eigvals(a.data(), 4);
    check_poles(ev, {{0, w1}, {0, -w1}, {0, w2}, {0, -w2}}, 1e-9, c->name);
  }
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_ball_beam),
      cmocka_unit_test(test_two_link),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
