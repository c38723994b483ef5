// hk_eig.hpp - eigenvalues with Eigen 3 for the linearisation tests (host double builds only).
#ifndef HK_EIG_HPP
#define HK_EIG_HPP

#include <Eigen/Dense>
#include <algorithm>
#include <complex>
#include <vector>

extern "C" {
#include "hk_model.h"
}

/** Eigenvalues of the row-major n x n matrix a, sorted by imaginary then real part. */
inline std::vector<std::complex<double>> hk_eigvals(const double *a, int n) {
  Eigen::MatrixXd m(n, n);
  for (int r = 0; r < n; r++)
    for (int c = 0; c < n; c++) m(r, c) = a[r * n + c];
  Eigen::EigenSolver<Eigen::MatrixXd> es(m, false);
  std::vector<std::complex<double>> v(es.eigenvalues().data(), es.eigenvalues().data() + n);
  std::sort(v.begin(), v.end(), [](const std::complex<double> &x, const std::complex<double> &y) {
    return x.imag() != y.imag() ? x.imag() < y.imag() : x.real() < y.real();
  });
  return v;
}

/** The Jacobian df/dx of an initialised model instance at (x, d, u), per-unit, from its
 *  analytic partials, converted to SI states: A_si = S A_pu S^-1 with S = diag(state bases)
 *  (eigenvalues are the same either way; the SI form is what a reader checks by hand). */
inline std::vector<double> hk_model_jacobian(const hk_model_class *cls, const void *inst, const double *x,
                                             const int32_t *d, const double *u) {
  int nx = cls->nx;
  std::vector<double> fx((size_t)nx * nx), fu((size_t)nx * (cls->nu ? cls->nu : 1)),
      yx((size_t)(cls->ny ? cls->ny : 1) * nx), yu((size_t)(cls->ny ? cls->ny : 1) * (cls->nu ? cls->nu : 1));
  cls->partials(inst, x, d, u, fx.data(), fu.data(), yx.data(), yu.data());
  for (int r = 0; r < nx; r++)
    for (int c = 0; c < nx; c++)
      fx[(size_t)(r * nx + c)] *= hk_model_xscale(cls, inst, r) / hk_model_xscale(cls, inst, c);
  return fx;
}

#endif
