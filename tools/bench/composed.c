/* composed.c - the kernel's compile-time composed servo4 step, and its analytic Jacobian. */
#include "bench.h"

void bench_rk4_composed(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x) {
  hk_servo4_rk4(p, it, X, x);
}

/* the Jacobian written out in servo4.h (x = [i_a*, w_m*, theta_m, dtheta, w_L]) */
void bench_servo4_jac(void *ctx, const hk_real *x, hk_real *jac) { hk_servo4_jac(ctx, x, jac); }
