/* bench.h - the step functions hk_bench measures, each in its own translation unit so that the
 * timing loop calls it as an opaque function (nothing hoisted out of the loop). */
#ifndef HK_BENCH_H
#define HK_BENCH_H

#include "hk_integrator.h"
#include "plants/servo4.h"

#if HK_ACC_IS_REAL
/** The hand-written reference exists in the floating builds (it is plain C arithmetic). */
#define HK_BENCH_HANDWRITTEN 1

/** servo4 coefficients and step for the hand-written RK4 step, derived once from SI values. */
typedef struct hw_params {
  hk_real inv_l_u, r_l, k_l; /* u_a/L_a, R_a/L_a, K/L_a */
  hk_real k_j, inv_j;        /* K/J_m, 1/J_m */
  hk_real k_s, d_s;          /* shaft */
  hk_real inv_jl, b_jl;      /* 1/J_L, B_L/J_L */
  hk_real h2, h, h6;         /* h/2, h, h/6 */
} hw_params;

/** Fill p for servo4 with armature inductance l_a (1e-3 nominal, 1e-5 stiff) and step h. */
void hw_params_init(hw_params *p, double l_a, double h);
/** One classic RK4 step of servo4, one function, parameters read from p. */
void hw_rk4_struct(const hw_params *p, hk_real *x);
/** The same with every parameter a literal constant (nominal servo4, h = 1e-4). */
void hw_rk4_folded(hk_real *x);
#else
#define HK_BENCH_HANDWRITTEN 0
#endif

/** (b) the kernel's compile-time composed RK4 step: hk_servo4_rk4 and nothing else. */
void bench_rk4_composed(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x);

#if HK_ACC_IS_REAL
#endif

/** Analytic Jacobian of the composed servo4 (ctx: hk_servo4), row-major 4 x 4. */
void bench_servo4_jac(void *ctx, const hk_real *x, hk_real *jac);

#endif
