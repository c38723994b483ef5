/* handwritten.c - the reference: servo4's classic RK4 step written by hand as one C function.
 *
 * The same equations and the same derivative arithmetic as the models (so the derivatives
 * are bit-identical), but the textbook final sum x + h/6 (k1 + 2 (k2 + k3) + k4), which
 * rounds differently from the kernel's x + b1 k1 + b2 k2 + b2 k3 + b1 k4. servo4 has no motor
 * friction (B_m = 0), so the hand-written step leaves that term out. */
#include "bench.h"

#if HK_BENCH_HANDWRITTEN

void hw_params_init(hw_params *p, double l_a, double h) {
  const double r_a = 1.0, k = 0.05, j_m = 1e-4, k_s = 50, d_s = 0.01, j_l = 1e-3, b_l = 1e-3, u = 12;
  /* the coefficients rounded exactly as the models' init rounds them */
  p->inv_l_u = hk_from_double(1 / l_a) * hk_from_double(u);
  p->r_l = hk_from_double(r_a / l_a);
  p->k_l = hk_from_double(k / l_a);
  p->k_j = hk_from_double(k / j_m);
  p->inv_j = hk_from_double(1 / j_m);
  p->k_s = hk_from_double(k_s);
  p->d_s = hk_from_double(d_s);
  p->inv_jl = hk_from_double(1 / j_l);
  p->b_jl = hk_from_double(b_l / j_l);
  p->h2 = hk_from_double(h * 0.5);
  p->h = hk_from_double(h);
  p->h6 = hk_from_double(h * (1.0 / 6));
}

static inline void f_struct(const hw_params *p, const hk_real *x, hk_real *d) {
  hk_real dw = x[1] - x[3];
  hk_real t = p->k_s * x[2] + p->d_s * dw;
  d[0] = p->inv_l_u - p->r_l * x[0] - p->k_l * x[1];
  d[1] = p->k_j * x[0] - p->inv_j * t;
  d[2] = dw;
  d[3] = p->inv_jl * t - p->b_jl * x[3];
}

void hw_rk4_struct(const hw_params *p, hk_real *x) {
  hk_real k1[4], k2[4], k3[4], k4[4], y[4];
  const hk_real h2 = p->h2, h = p->h, h6 = p->h6;
  f_struct(p, x, k1);
  for (int q = 0; q < 4; q++) y[q] = x[q] + h2 * k1[q];
  f_struct(p, y, k2);
  for (int q = 0; q < 4; q++) y[q] = x[q] + h2 * k2[q];
  f_struct(p, y, k3);
  for (int q = 0; q < 4; q++) y[q] = x[q] + h * k3[q];
  f_struct(p, y, k4);
  for (int q = 0; q < 4; q++) x[q] = x[q] + h6 * (k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
}

static inline void f_folded(const hk_real *x, hk_real *d) {
  hk_real dw = x[1] - x[3];
  hk_real t = HK_R(50) * x[2] + HK_R(0.01) * dw;
  d[0] = HK_R(12000) - HK_R(1000) * x[0] - HK_R(50) * x[1];
  d[1] = HK_R(500) * x[0] - HK_R(10000) * t;
  d[2] = dw;
  d[3] = HK_R(1000) * t - x[3];
}

void hw_rk4_folded(hk_real *x) {
  hk_real k1[4], k2[4], k3[4], k4[4], y[4];
  f_folded(x, k1);
  for (int q = 0; q < 4; q++) y[q] = x[q] + HK_R(0.5e-4) * k1[q];
  f_folded(y, k2);
  for (int q = 0; q < 4; q++) y[q] = x[q] + HK_R(0.5e-4) * k2[q];
  f_folded(y, k3);
  for (int q = 0; q < 4; q++) y[q] = x[q] + HK_R(1e-4) * k3[q];
  f_folded(y, k4);
  for (int q = 0; q < 4; q++)
    x[q] = x[q] + HK_R(1e-4 * (1.0 / 6)) * (k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
}

#else
/* fixed-point build: no hand-written reference (ISO C wants a declaration in every unit) */
typedef int hk_bench_no_handwritten;
#endif
