/* dc_motor_fw.h - DC motor with field weakening: the reduced model with a fast field loop.
 *
 * Book §3.8.3, eqs (3.269)-(3.277), erratum (3.272) applied (lambda_e, not
 * lambda_bar, in the derivative): the field follows its demand lambda_ed at once, so
 *   L_a di_a/dt = u - R_a i_a - k_f lambda_ed w_m,  J_m dw_m/dt = k_T lambda_ed i_a - T_L,
 *   dtheta_m/dt = w_m  (3.275)-(3.277), k_T = k_f,  u = sat(u_a, -U, U)  (3.269),
 * with the desired field (3.273) held at the emf limit e_max:
 *   lambda_ed = lambda_bar          if k_f lambda_bar |w_m| <= e_max,
 *             = e_max/(k_f |w_m|)    otherwise,
 * i.e. (3.273) with the emf evaluated at full field. With a fast field loop this is the only
 * self-consistent solution of (3.273) (with the running lambda_e the rule would chatter between
 * its branches), it satisfies 0 < lambda_ed <= lambda_bar (3.270), is continuous in w_m (no mode
 * logic), and it divides by |w_m| only above the base speed w_0 = e_max/(k_f lambda_bar) > 0,
 * so w_m -> 0 is safe. Below lambda_min = 2 R_a T_L/(k_T U) (3.272) weakening no longer raises
 * the speed: at u_a = U the top speed is w_max = k_T U^2/(4 k_f R_a T_L), reached with
 * e_max = U/2 at lambda_e = lambda_min [derived].
 * Inputs u_a [V] (the demand; clamped to +-U), T_L [N m]. Outputs i_a [A], w_m [rad/s],
 * theta_m [rad, in turns, scale HK_TURN, wrapped, whole turns in d[0]], T = k_T lambda_e i_a
 * [N m], lambda_e [V s], e_a = k_f lambda_e w_m [V].
 * Per-unit states as dc_motor.h with U_n = U and K = k_f lambda_bar: i* = i_a/(U/R_a),
 * w* = w_m/(U/(k_f lambda_bar)), theta in turns; lambda* = lambda_e/lambda_bar = min(1, e* / |w*|)
 * with e* = e_max/U. Guard range |i*|, |w*| <= 100.
 * Stored energy (3.260): L_a i_a^2/2 + J_m w_m^2/2, dV/dt = i_a u - w_m T_L - R_a i_a^2 (3.261).
 * Parameters: e_max must not exceed U (refused): the emf cannot exceed the supply at steady state.
 */
#ifndef HK_DC_MOTOR_FW_H
#define HK_DC_MOTOR_FW_H

#include "motors/dc_motor.h"

/** Coefficients derived at init. */
typedef struct hk_dc_motor_fw {
  hk_dc_armature a; /**< armature at full field, base voltage U */
  hk_real u_max;    /**< U [V] */
  hk_real e_s;      /**< e_max/U: the base speed in units of w_b */
  hk_real lam_b;    /**< lambda_bar [V s] */
} hk_dc_motor_fw;

/* The variables, once (hk_model.h). Nominal parameters: the servo4 armature with a 0.5 V s field (K = 0.05 at full
 * field), 12 V supply, weakening above 10 V emf (base speed 200 rad/s), a light rotor. */
#define HK_DC_MOTOR_FW_X(X)                                                                  \
  X(i_a, "A", -100, 100, 0, 1, HK_X_OTHER)     /* per-unit of U/R_a (xscale) */              \
  X(w_m, "rad/s", -100, 100, 0, 1, HK_X_OTHER) /* per-unit of U/(k_f lambda_bar) (xscale) */ \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_OTHER)
#define HK_DC_MOTOR_FW_U(X)      \
  X(u_a, "V", -1e4, 1e4, 0, 1)   \
  X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_FW_Y(X)                \
  X(i_a, "A", -1e4, 1e4, 0, 1)             \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(T, "N m", -1e4, 1e4, 0, 1)             \
  X(lambda_e, "V s", 0, 1e4, 0, 1)         \
  X(e_a, "V", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_FW_P(X)            \
  X(R_a, "ohm", 1e-6, 1e6, 1.0)        \
  X(L_a, "H", 1e-9, 1e3, 1e-3)         \
  X(k_f, "1/rad", 1e-9, 1e6, 0.1)      \
  X(J_m, "kg m^2", 1e-12, 1e6, 1e-5)   \
  X(lambda_bar, "V s", 1e-9, 1e6, 0.5) \
  X(U, "V", 1e-3, 1e4, 12)             \
  X(e_max, "V", 1e-6, 1e4, 10)
#define HK_DC_MOTOR_FW_D(X) X(theta_m_rev)
HK_MODEL_DECLARE(dc_motor_fw, HK_DC_MOTOR_FW);

/** The field demand lambda_ed/lambda_bar (3.273) at w*; no division at or below base speed. */
static inline hk_real hk_dc_motor_fw_lambda(const hk_dc_motor_fw *p, hk_real w) {
  hk_real aw = hk_abs(w);
  return hk_le(aw, p->e_s) ? HK_R(1) : hk_div(p->e_s, aw);
}

/** Outputs (i_a, w_m, theta_m, T, lambda_e, e_a); x = (i*, w*, theta). */
static inline void hk_dc_motor_fw_y(const hk_dc_motor_fw *p, const hk_real *x, const int32_t *d,
                                    const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  hk_real lam = hk_dc_motor_fw_lambda(p, x[1]);
  y[0] = hk_mul(p->a.i_b, x[0]);
  y[1] = hk_mul(p->a.w_b, x[1]);
  y[2] = x[2];
  y[3] = hk_mul(p->a.t_b, hk_mul(lam, x[0]));
  y[4] = hk_mul(p->lam_b, lam);
  y[5] = hk_mul(p->u_max, hk_mul(lam, x[1]));
}

/** Derivatives (3.275)-(3.277) with (3.269) and (3.273); u = (u_a, T_L). */
static inline void hk_dc_motor_fw_dx(const hk_dc_motor_fw *p, const hk_real *x, const int32_t *d,
                                     const hk_real *u, hk_real *dx) {
  (void)d;
  hk_real lam = hk_dc_motor_fw_lambda(p, x[1]);
  hk_real ua = hk_clamp(u[0], hk_neg(p->u_max), p->u_max);
  dx[0] = hk_msub(hk_mul(p->a.c_u, ua), p->a.a_e, hk_add(x[0], hk_mul(lam, x[1])));
  dx[1] = hk_sub(hk_mul(p->a.a_m, hk_mul(lam, x[0])), hk_mul(p->a.c_l, u[1]));
  dx[2] = hk_mul(p->a.c_th, x[1]);
}

#endif
