/* composed.c - the kernel's compile-time composed servo4 step, and an analytic Jacobian for it. */
#include "bench.h"

void bench_rk4_composed(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x) {
  hk_servo4_rk4(p, it, X, x);
}

/* x = [i_a, w_m, dtheta, w_L]; T = k_s dtheta + d_s (w_m - w_L)
 *   di/dt     = inv_l u - r_l i - k_l w_m
 *   dw_m/dt   = k_j i - b_j w_m - inv_j T
 *   ddtheta/dt = w_m - w_L
 *   dw_L/dt   = inv_jl T - b_jl w_L                                                         */
void bench_servo4_jac(void *ctx, const hk_real *x, hk_real *jac) {
  const hk_servo4 *p = ctx;
  const hk_dc_motor *m = &p->motor;
  const hk_elastic_shaft *s = &p->shaft;
  const hk_inertia *l = &p->load;
  (void)x;
  hk_real md = hk_mul(m->inv_j, s->d), mk = hk_mul(m->inv_j, s->k);
  hk_real ld = hk_mul(l->inv_j, s->d), lk = hk_mul(l->inv_j, s->k);
  jac[0] = hk_neg(m->r_l), jac[1] = hk_neg(m->k_l), jac[2] = HK_R(0), jac[3] = HK_R(0);
  jac[4] = m->k_j, jac[5] = hk_neg(hk_add(m->b_j, md)), jac[6] = hk_neg(mk), jac[7] = md;
  jac[8] = HK_R(0), jac[9] = HK_R(1), jac[10] = HK_R(0), jac[11] = HK_R(-1);
  jac[12] = HK_R(0), jac[13] = ld, jac[14] = lk, jac[15] = hk_neg(hk_add(ld, l->b_j));
}
