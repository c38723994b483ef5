// test_dcm_eig.cpp - linearisations of the DC motors with Eigen (host double):
// E5 poles (-1 +- sqrt(1 - 4 T_a/T_m))/(2 T_a) and 0, and the frequency response of (3.48)
// from the Jacobian by complex solves; E6 closed loops: the velocity loop's single pole -K_a
// (3.64)-(3.65), the position loop's poles of s^2 + K_a s + K_a K_v (3.68), the velocity loop
// with the current-loop lag T_i: T_i s^2 + s + K_a = 0.
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "hk_eig.hpp"
extern "C" {
#include "hk_test.h"
#include "model_util.h"
#include "motors/dc_motor.h"
#include "motors/dc_motor_current.h"
}

typedef std::complex<double> cd;

// SI state-space (A, B) of an initialised model at (x, u): A = S A* S^-1, B = S B*
static void si_ab(const hk_model_class *c, const void *inst, const double *x, const double *u, Eigen::MatrixXd &a,
                  Eigen::MatrixXd &b) {
  int nx = c->nx, nu = c->nu, ny = c->ny;
  std::vector<double> fx(nx * nx), fu(nx * nu), yx(ny * nx), yu(ny * nu);
  int32_t d[1] = {0};
  c->partials(inst, x, d, u, fx.data(), fu.data(), yx.data(), yu.data());
  a.resize(nx, nx), b.resize(nx, nu);
  for (int r = 0; r < nx; r++) {
    double sr = hk_model_xscale(c, inst, r);
    for (int k = 0; k < nx; k++) a(r, k) = fx[r * nx + k] * sr / hk_model_xscale(c, inst, k);
    for (int k = 0; k < nu; k++) b(r, k) = fu[r * nu + k] * sr;
  }
}

static void test_e5_poles(void **) {
  // servo4's motor and a faster one with complex poles (T_m < 4 T_a)
  const double ps[2][6] = {{1.0, 1e-3, 0.05, 1e-4, 0.0, 12}, {0.5, 2e-3, 0.1, 2e-5, 0.0, 24}};
  for (auto &p : ps) {
    hk_dc_motor m;
    hk_msg msg;
    assert_int_equal(hk_dc_motor_class.init(&m, p, &msg), HK_OK);
    double x[3] = {0, 0, 0}, u[2] = {0, 0};
    int32_t d[1] = {0};
    auto a = hk_model_jacobian(&hk_dc_motor_class, &m, x, d, u);
    auto ev = hk_eigvals(a.data(), 3);
    double ta = p[1] / p[0], tm = p[3] * p[0] / (p[2] * p[2]);
    cd disc = std::sqrt(cd(1 - 4 * ta / tm, 0));
    cd s1 = (-1.0 + disc) / (2 * ta), s2 = (-1.0 - disc) / (2 * ta);
    std::printf("E5 T_a = %g, T_m = %g: poles (%g%+gj) (%g%+gj) (%g%+gj); closed form (%g%+gj) (%g%+gj) 0\n", ta, tm,
                ev[0].real(), ev[0].imag(), ev[1].real(), ev[1].imag(), ev[2].real(), ev[2].imag(), s1.real(),
                s1.imag(), s2.real(), s2.imag());
    int found[3] = {0, 0, 0};
    const cd want[3] = {s1, s2, cd(0, 0)};
    for (auto &e : ev)
      for (int k = 0; k < 3; k++)
        if (std::abs(e - want[k]) <= 1e-9 * std::abs(s2)) found[k]++;
    assert_true(found[0] >= 1 && found[1] >= 1 && found[2] == 1);
  }
}

// (3.48): theta(s) = [u_a/K_E - R_a/(K_E K_T) (1 + T_a s) T_L] / (s (T_a T_m s^2 + T_m s + 1))
static void test_e5_frequency_response(void **) {
  const double p[6] = {1.0, 1e-3, 0.05, 1e-4, 0.0, 12};
  hk_dc_motor m;
  hk_msg msg;
  assert_int_equal(hk_dc_motor_class.init(&m, p, &msg), HK_OK);
  double x[3] = {0, 0, 0}, u[2] = {0, 0};
  Eigen::MatrixXd a, b;
  si_ab(&hk_dc_motor_class, &m, x, u, a, b);
  const double R = 1, K = 0.05, ta = 1e-3, tm = 1e-4 * R / (K * K);
  const double ws[5] = {0.5, 5, 26, 300, 3000};
  for (double w : ws) {
    cd s(0, w);
    Eigen::MatrixXcd mat = s * Eigen::MatrixXcd::Identity(3, 3) - a.cast<cd>();
    Eigen::MatrixXcd g = mat.partialPivLu().solve(b.cast<cd>()); // state responses to u_a, T_L
    cd den = s * (ta * tm * s * s + tm * s + 1.0);
    cd gu = (1 / K) / den, gt = -(R / (K * K)) * (1.0 + ta * s) / den;
    std::printf("E5 w = %6g rad/s: theta/u_a = %.6e%+.6ej (3.48: %.6e%+.6ej), theta/T_L rel err %.2g\n", w,
                g(2, 0).real(), g(2, 0).imag(), gu.real(), gu.imag(), std::abs(g(2, 1) - gt) / std::abs(gt));
    assert_true(std::abs(g(2, 0) - gu) <= 1e-9 * std::abs(gu));
    assert_true(std::abs(g(2, 1) - gt) <= 1e-9 * std::abs(gt));
    // the speed is s theta
    assert_true(std::abs(g(1, 0) - s * gu) <= 1e-9 * std::abs(s * gu));
  }
}

// closed loop i_d = K_w (K_v (theta_d - theta) - w_m) on the SI linearisation: u_0 = -K_w (w + K_v theta)
static Eigen::MatrixXd closed(const hk_model_class *c, const void *inst, double k_w, double k_v) {
  int nx = c->nx;
  double x[3] = {0, 0, 0}, u[2] = {0, 0};
  Eigen::MatrixXd a, b;
  si_ab(c, inst, x, u, a, b);
  int iw = nx - 2, ith = nx - 1; // states (..., w_m, theta_m)
  for (int r = 0; r < nx; r++) a(r, iw) -= b(r, 0) * k_w, a(r, ith) -= b(r, 0) * k_w * k_v;
  return a;
}

static std::vector<cd> eig(const Eigen::MatrixXd &a) {
  std::vector<double> v(a.size());
  for (int r = 0; r < a.rows(); r++)
    for (int c = 0; c < a.cols(); c++) v[r * a.cols() + c] = a(r, c);
  return hk_eigvals(v.data(), (int)a.rows());
}

static void test_e6_loops(void **) {
  const double p[6] = {0.05, 1e-4, 0.0, 300, 1e-3, 10};
  const double k_w = 0.8, k_a = 0.05 * k_w / 1e-4, k_v = 50;
  hk_dc_motor_current m;
  hk_msg msg;
  assert_int_equal(hk_dc_motor_current_class.init(&m, p, &msg), HK_OK);
  // velocity loop: -K_a (and the angle's 0)
  auto ev = eig(closed(&hk_dc_motor_current_class, &m, k_w, 0));
  std::printf("E6 velocity loop: %g%+gj, %g%+gj (K_a = %g)\n", ev[0].real(), ev[0].imag(), ev[1].real(),
              ev[1].imag(), k_a);
  double lo = std::min(ev[0].real(), ev[1].real()), hi = std::max(ev[0].real(), ev[1].real());
  hk_assert_close(lo, -k_a, 1e-9 * k_a);
  hk_assert_close(hi, 0, 1e-9);
  // position loop (3.68): s^2 + K_a s + K_a K_v = 0
  ev = eig(closed(&hk_dc_motor_current_class, &m, k_w, k_v));
  double dsc = std::sqrt(k_a * k_a - 4 * k_a * k_v);
  double p1 = (-k_a + dsc) / 2, p2 = (-k_a - dsc) / 2;
  std::printf("E6 position loop: %g, %g (closed form %g, %g)\n", ev[0].real(), ev[1].real(), p1, p2);
  lo = std::min(ev[0].real(), ev[1].real()), hi = std::max(ev[0].real(), ev[1].real());
  hk_assert_close(lo, p2, 1e-9 * k_a);
  hk_assert_close(hi, p1, 1e-9 * k_a);
  // with the lag: T_i s^2 + s + K_a = 0 (complex here: 1 < 4 K_a T_i), and 0
  assert_int_equal(hk_dc_motor_current_lag_class.init(&m, p, &msg), HK_OK);
  ev = eig(closed(&hk_dc_motor_current_lag_class, &m, k_w, 0));
  const double ti = 1e-3;
  cd q1 = (-1.0 + std::sqrt(cd(1 - 4 * k_a * ti, 0))) / (2 * ti);
  std::printf("E6 lag velocity loop: %g%+gj %g%+gj %g%+gj (closed form %g%+-gj, 0)\n", ev[0].real(), ev[0].imag(),
              ev[1].real(), ev[1].imag(), ev[2].real(), ev[2].imag(), q1.real(), q1.imag());
  hk_assert_close(ev[0].real(), q1.real(), 1e-9 * k_a);
  hk_assert_close(ev[0].imag(), -std::abs(q1.imag()), 1e-9 * k_a);
  hk_assert_close(ev[2].imag(), std::abs(q1.imag()), 1e-9 * k_a);
  hk_assert_close(ev[1].real(), 0, 1e-9);
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_e5_poles),
      cmocka_unit_test(test_e5_frequency_response),
      cmocka_unit_test(test_e6_loops),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
