/* dc_motor_field.h - DC motor with an externally controlled field (separately excited).
 *
 * Book §3.8.1-3.8.2, eqs (3.249)-(3.264) with the errata applied (linear field
 * lambda_e = L_e i_e as in (3.262); the lambda_e i_a product is in the torque equation; J = J_m):
 *   dlambda_e/dt = u_e - R_e i_e,  i_e = lambda_e/L_e                                  (3.256)
 *   L_a di_a/dt = u_a - R_a i_a - k_e lambda_e w_m                                      (3.257)
 *   J_m dw_m/dt = k_T lambda_e i_a - T_L,   k_T = k_e                                   (3.258)
 *   dtheta_m/dt = w_m                                                                    (3.259)
 * Inputs u_e, u_a [V], T_L [N m]. Outputs i_e, i_a [A], w_m [rad/s], theta_m [rad, in turns,
 * scale HK_TURN, wrapped to [-0.5, 0.5), whole turns in d[0]], T = k_T lambda_e i_a [N m].
 * Per-unit states (xscale): lambda* = lambda_e/lambda_bar (rated flux, (3.270)); the armature
 * as dc_motor.h with the full-field constant K = k_e lambda_bar: i* = i_a/I_b, I_b = U_n/R_a,
 * w* = w_m/w_b, w_b = U_n/(k_e lambda_bar); theta in turns. Then
 *   d(lambda*)/dt = u_e/lambda_bar - lambda* / T_e (T_e = L_e/R_e),
 *   T_a d(i*)/dt = u_a/U_n - i* - lambda* w*,  T_m d(w*)/dt = lambda* i* - T_L/T_b,
 * so the bilinear terms are products of per-unit numbers (lambda* in [0, 1] at rated field).
 * Guard range |lambda*|, |i*|, |w*| <= 100.
 * Energies (3.260)-(3.264): V = L_a i_a^2/2 + J_m w_m^2/2 with dV/dt = i_a u_a - w_m T_L - R_a i_a^2
 * whatever the field does, and V_e = L_e i_e^2/2 with dV_e/dt = i_e u_e - R_e i_e^2: no energy
 * flows between the field and the armature. The class energy is V + V_e.
 * Steady state (3.265)-(3.268): w_m = u_a/(k_e lambda_e) - R_a T_L/(k_T k_e lambda_e^2).
 * Hazards: T_e is usually much slower than T_a (stiff ratio); explicit RK4 needs h < 2.78 T_a.
 */
#ifndef HK_DC_MOTOR_FIELD_H
#define HK_DC_MOTOR_FIELD_H

#include "motors/dc_motor.h"

/** Coefficients derived at init. */
typedef struct hk_dc_motor_field {
  hk_dc_armature a; /**< armature at full field, K = k_e lambda_bar */
  hk_real c_e;      /**< 1/lambda_bar: u_e [V] to d(lambda*)/dt */
  hk_real a_f;      /**< 1/T_e = R_e/L_e */
  hk_real i_eb;     /**< lambda_bar/L_e: the rated field current [A] */
  double l_e, lam;  /**< SI L_e, lambda_bar */
} hk_dc_motor_field;

/* The variables, once (hk_model.h). Nominal parameters: the servo4 armature (K = k_e lambda_bar = 0.05) with a
 * 5 V, 0.1 A, 0.1 s field. */
#define HK_DC_MOTOR_FIELD_X(X)                                                                           \
  X(lambda_e, "V s", -100, 100, 1, 1, HK_X_OTHER) /* per-unit of lambda_bar (xscale); starts at rated */ \
  X(i_a, "A", -100, 100, 0, 1, HK_X_OTHER)        /* per-unit of I_b (xscale) */                         \
  X(w_m, "rad/s", -100, 100, 0, 1, HK_X_OTHER)    /* per-unit of w_b (xscale) */                         \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_OTHER)
#define HK_DC_MOTOR_FIELD_U(X)   \
  X(u_e, "V", -1e4, 1e4, 0, 1)   \
  X(u_a, "V", -1e4, 1e4, 0, 1)   \
  X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_FIELD_Y(X)             \
  X(i_e, "A", -1e4, 1e4, 0, 1)             \
  X(i_a, "A", -1e4, 1e4, 0, 1)             \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_FIELD_P(X)         \
  X(R_e, "ohm", 1e-6, 1e6, 50)         \
  X(L_e, "H", 1e-9, 1e4, 5)            \
  X(R_a, "ohm", 1e-6, 1e6, 1.0)        \
  X(L_a, "H", 1e-9, 1e3, 1e-3)         \
  X(k_e, "1/rad", 1e-9, 1e6, 0.1)      \
  X(J_m, "kg m^2", 1e-12, 1e6, 1e-4)   \
  X(lambda_bar, "V s", 1e-9, 1e6, 0.5) \
  X(U_n, "V", 1e-3, 1e6, 12)
#define HK_DC_MOTOR_FIELD_D(X) X(theta_m_rev)
HK_MODEL_DECLARE(dc_motor_field, HK_DC_MOTOR_FIELD);

/** Outputs (i_e, i_a, w_m, theta_m, T); x = (lambda*, i*, w*, theta). */
static inline void hk_dc_motor_field_y(const hk_dc_motor_field *p, const hk_real *x, const int32_t *d,
                                       const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->i_eb, x[0]);
  y[1] = hk_mul(p->a.i_b, x[1]);
  y[2] = hk_mul(p->a.w_b, x[2]);
  y[3] = x[3];
  y[4] = hk_mul(p->a.t_b, hk_mul(x[0], x[1]));
}

/** Derivatives (3.256)-(3.259); u = (u_e, u_a, T_L). */
static inline void hk_dc_motor_field_dx(const hk_dc_motor_field *p, const hk_real *x, const int32_t *d,
                                        const hk_real *u, hk_real *dx) {
  (void)d;
  dx[0] = hk_msub(hk_mul(p->c_e, u[0]), p->a_f, x[0]);
  dx[1] = hk_msub(hk_mul(p->a.c_u, u[1]), p->a.a_e, hk_add(x[1], hk_mul(x[0], x[2])));
  dx[2] = hk_sub(hk_mul(p->a.a_m, hk_mul(x[0], x[1])), hk_mul(p->a.c_l, u[2]));
  dx[3] = hk_mul(p->a.c_th, x[2]);
}

#endif
