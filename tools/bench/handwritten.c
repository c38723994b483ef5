/* handwritten.c - the reference: servo4's classic RK4 step written by hand as one C function.
 *
 * The same equations and the same derivative arithmetic as the models (so the derivatives
 * are bit-identical): the motor in its per-unit form (dc_motor.h: i* = i_a/I_b, w* = w_m/w_b,
 * theta_m in turns), the shaft torque from w_m = w_b w*, and theta_m wrapped into [-0.5, 0.5)
 * after the step as the motor's update does it. The final sum is the textbook
 * x + h/6 (k1 + 2 (k2 + k3) + k4), which rounds differently from the kernel's
 * x + b1 k1 + b2 k2 + b2 k3 + b1 k4. servo4 has no motor friction (B_m = 0), so the
 * hand-written step leaves that term out. */
#include "bench.h"

#if HK_BENCH_HANDWRITTEN

void hw_params_init(hw_params *p, double l_a, double h) {
  const double r_a = 1.0, k = 0.05, j_m = 1e-4, u_n = 12, k_s = 50, d_s = 0.01, j_l = 1e-3, b_l = 1e-3, u = 12;
  const double wb = u_n / k, ta = l_a / r_a, tm = j_m * r_a / (k * k);
  /* the coefficients rounded exactly as the models' init rounds them */
  p->cu_u = hk_from_double(1 / (u_n * ta)) * hk_from_double(u);
  p->a_e = hk_from_double(1 / ta);
  p->a_m = hk_from_double(1 / tm);
  p->c_l = hk_from_double(1 / (j_m * wb));
  p->c_th = hk_from_double(wb / HK_TURN);
  p->w_b = hk_from_double(wb);
  p->k_s = hk_from_double(k_s);
  p->d_s = hk_from_double(d_s);
  p->inv_jl = hk_from_double(1 / j_l);
  p->b_jl = hk_from_double(b_l / j_l);
  p->h2 = hk_from_double(h * 0.5);
  p->h = hk_from_double(h);
  p->h6 = hk_from_double(h * (1.0 / 6));
}

/* the motor's update: one wrap per step */
static inline void wrap(hk_real *x, int32_t *rev) {
  if (x[2] >= HK_R(0.5)) x[2] -= HK_R(1), (*rev)++;
  else if (x[2] < HK_R(-0.5)) x[2] += HK_R(1), (*rev)--;
}

static inline void f_struct(const hw_params *p, const hk_real *x, hk_real *d) {
  hk_real dw = p->w_b * x[1] - x[4];
  hk_real t = p->k_s * x[3] + p->d_s * dw;
  d[0] = p->cu_u - p->a_e * (x[0] + x[1]);
  d[1] = p->a_m * x[0] - p->c_l * t;
  d[2] = p->c_th * x[1];
  d[3] = dw;
  d[4] = p->inv_jl * t - p->b_jl * x[4];
}

void hw_rk4_struct(const hw_params *p, hk_real *x, int32_t *rev) {
  hk_real k1[5], k2[5], k3[5], k4[5], y[5];
  const hk_real h2 = p->h2, h = p->h, h6 = p->h6;
  f_struct(p, x, k1);
  for (int q = 0; q < 5; q++) y[q] = x[q] + h2 * k1[q];
  f_struct(p, y, k2);
  for (int q = 0; q < 5; q++) y[q] = x[q] + h2 * k2[q];
  f_struct(p, y, k3);
  for (int q = 0; q < 5; q++) y[q] = x[q] + h * k3[q];
  f_struct(p, y, k4);
  for (int q = 0; q < 5; q++) x[q] = x[q] + h6 * (k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
  wrap(x, rev);
}

/* nominal servo4: u/(U_n T_a) = 1/T_a = 1000, 1/T_m = 25, w_b = 240 rad/s */
static inline void f_folded(const hk_real *x, hk_real *d) {
  hk_real dw = HK_R(240) * x[1] - x[4];
  hk_real t = HK_R(50) * x[3] + HK_R(0.01) * dw;
  d[0] = HK_R(1000) - HK_R(1000) * (x[0] + x[1]);
  d[1] = HK_R(25) * x[0] - HK_R(1.0 / (1e-4 * 240)) * t;
  d[2] = HK_R(240 / HK_TURN) * x[1];
  d[3] = dw;
  d[4] = HK_R(1000) * t - x[4];
}

void hw_rk4_folded(hk_real *x, int32_t *rev) {
  hk_real k1[5], k2[5], k3[5], k4[5], y[5];
  f_folded(x, k1);
  for (int q = 0; q < 5; q++) y[q] = x[q] + HK_R(0.5e-4) * k1[q];
  f_folded(y, k2);
  for (int q = 0; q < 5; q++) y[q] = x[q] + HK_R(0.5e-4) * k2[q];
  f_folded(y, k3);
  for (int q = 0; q < 5; q++) y[q] = x[q] + HK_R(1e-4) * k3[q];
  f_folded(y, k4);
  for (int q = 0; q < 5; q++)
    x[q] = x[q] + HK_R(1e-4 * (1.0 / 6)) * (k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
  wrap(x, rev);
}

#else
/* fixed-point build: no hand-written reference (ISO C wants a declaration in every unit) */
typedef int hk_bench_no_handwritten;
#endif
