/* dc_motor.h - DC motor with constant field (permanent magnet), voltage input.
 *
 * Seed §3.3 (catalogue E5), eqs (3.40)-(3.42) and (1.129)-(1.131):
 *   L_a di_a/dt = u_a - R_a i_a - K w_m,    J_m dw_m/dt = K i_a - B_m w_m - T_L.
 * States i_a [A], w_m [rad/s]; inputs u_a [V], T_L [N m] (load torque on the shaft);
 * outputs i_a, w_m. Stored energy L_a i_a^2/2 + J_m w_m^2/2 (§3.3.3).
 * Stiff when L_a/R_a is far below the mechanical time constant: use rosenbrock2.
 * Fixed point: coefficients R_a/L_a, K/L_a, 1/L_a, K/J_m, 1/J_m must stay below 3e4 (init
 * refuses otherwise, naming the coefficient).
 */
#ifndef HK_DC_MOTOR_H
#define HK_DC_MOTOR_H

#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_dc_motor {
  hk_real r_l, k_l, inv_l, k_j, b_j, inv_j;
  double l, j; /* SI, for the energy */
} hk_dc_motor;

/** The class descriptor. */
extern const hk_model_class hk_dc_motor_class;

/** Derivatives (inline so composed plants pay no call). u = (u_a, T_L). */
static inline void hk_dc_motor_derivs(const hk_dc_motor *p, const hk_real *x, const hk_real *u, hk_real *dx) {
  dx[0] = hk_sub(hk_sub(hk_mul(p->inv_l, u[0]), hk_mul(p->r_l, x[0])), hk_mul(p->k_l, x[1]));
  dx[1] = hk_sub(hk_sub(hk_mul(p->k_j, x[0]), hk_mul(p->b_j, x[1])), hk_mul(p->inv_j, u[1]));
}


/** Outputs, uniform signature (hilkit compose). */
static inline void hk_dc_motor_y(const hk_dc_motor *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)p, (void)x, (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
}
/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_dc_motor_dx(const hk_dc_motor *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)p, (void)x, (void)d, (void)u;
  hk_dc_motor_derivs(p, x, u, dx);
}

#endif
