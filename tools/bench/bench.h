/* bench.h - the step functions hk_bench measures, each in its own translation unit so that the
 * timing loop calls it as an opaque function (nothing hoisted out of the loop). */
#ifndef HK_BENCH_H
#define HK_BENCH_H

#include "hk_integrator.h"
#include "plants/servo4.h"

#if HK_ACC_IS_REAL
/** The hand-written reference exists in the floating builds (it is plain C arithmetic). */
#define HK_BENCH_HANDWRITTEN 1

/** servo4 coefficients and step for the hand-written RK4 step, derived once from SI values;
 *  the motor in its per-unit form (dc_motor.h). */
typedef struct hw_params {
  hk_real cu_u, a_e, a_m;  /* u_a/(U_n T_a), 1/T_a, 1/T_m */
  hk_real c_l, c_th, w_b;  /* 1/(J_m w_b), w_b/(2 pi), w_b */
  hk_real k_s, d_s;        /* shaft */
  hk_real inv_jl, b_jl;    /* 1/J_L, B_L/J_L */
  hk_real h2, h, h6;       /* h/2, h, h/6 */
} hw_params;

/** Fill p for servo4 with armature inductance l_a (1e-3 nominal, 1e-5 stiff) and step h. */
void hw_params_init(hw_params *p, double l_a, double h);
/** One classic RK4 step of servo4 (5 states) and the angle wrap (turn count in *rev), one
 *  function, parameters read from p. */
void hw_rk4_struct(const hw_params *p, hk_real *x, int32_t *rev);
/** The same with every parameter a literal constant (nominal servo4, h = 1e-4). */
void hw_rk4_folded(hk_real *x, int32_t *rev);
#else
#define HK_BENCH_HANDWRITTEN 0
#endif

/** (b) the kernel's compile-time composed RK4 step: hk_servo4_rk4 and nothing else. */
void bench_rk4_composed(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x);

/** Analytic Jacobian of the composed servo4 (ctx: hk_servo4), row-major 5 x 5. */
void bench_servo4_jac(void *ctx, const hk_real *x, hk_real *jac);

#endif
