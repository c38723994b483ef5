/* backlash_gear.h - motor and load coupled by an elastic gear with a deadzone (backlash).
 *
 * Book §3.6.2, eqs (3.116)-(3.119):
 *   J_m dw_m/dt = T_m - T_g,          J_L dw_L/dt = T_g/n - T_e,
 *   dphi/dt = w_m - w_L/n,            phi = theta_m - theta_L/n (3.118), held as its own state,
 *   T_g = deadzone spring (3.119) of half-width delta (motor side), with an
 *         optional non-sticky damper D (D = 0: the book's gear; see backlash/backlash_util.h).
 * The gear convention is mechanics/gear.h's: w_L = n w_m when rigid, so n < 1 is a reduction gear, and T_g is
 * the gear torque on the motor (T_g/n on the load). T_e is an external torque on the load.
 *
 * States: w_m, w_L [rad/s] (SI, |w| <= 1e4); phi per-unit with base phi_b = delta + T_r/K (the
 * deflection at the rated torque T_r, a scaling parameter only), range +-1e3; theta_m, the motor
 * angle in turns in [-0.5, 0.5) with its whole turns in d[0] (wrapped in update).
 * Inputs: T_m, T_e [N m]. Outputs: w_m, w_L [rad/s], T_g [N m], phi [rad], theta_m [turns].
 * Energy E = J_m w_m^2/2 + J_L w_L^2/2 + K(|phi| - delta)^2/2 (outside the zone);
 *   dE/dt = T_m w_m - T_e w_L - dissipation (zero when D = 0: impacts are perfectly elastic).
 * Contact frequency w_g = sqrt(K (1/J_m + 1/(n^2 J_L))).
 * Hazards: undamped contact puts +-j w_g on the imaginary axis (no forward Euler); the kink at
 * |phi| = delta makes fixed-step error O(h) near impacts: RK4 with w_g h <~ 0.1. With D > 0 the
 * torque jumps by D phidot at contact; the fixed step still integrates across it.
 * Fixed point: 1/J_m, 1/(n J_L), 1/J_L, 1/n, 1/phi_b, K phi_b must fit (init refuses naming them).
 */
#ifndef HK_BACKLASH_GEAR_H
#define HK_BACKLASH_GEAR_H

#include "actuators/act_util.h"
#include "backlash/backlash_util.h"
#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_backlash_gear {
  hk_bl_spring sp;
  hk_real inv_jm, inv_njl, inv_jl, inv_n, inv_phib, w_turn;
  hk_pu_gain phi_out;
  double jm, jl, k, delta, phib; /* SI, for the energy and xscale */
} hk_backlash_gear;

/* The variables, once (hk_model.h). Nominal parameters: a 1e-3 kg m^2 servo motor through a 10:1
 * reduction (n = 0.1) to a 0.5 kg m^2 load, 0.005 rad (motor side) backlash, K = 1000 N m/rad:
 * w_g = sqrt(1.2e6) = 1095 rad/s. */
#define HK_BACKLASH_GEAR_X(X)                                                  \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                   \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                   \
  X(phi, "rad", -1e3, 1e3, 0, 1, HK_X_POS) /* per-unit, base phi_b (xscale) */ \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_POS)
#define HK_BACKLASH_GEAR_U(X)    \
  X(T_m, "N m", -1e4, 1e4, 0, 1) \
  X(T_e, "N m", -1e4, 1e4, 0, 1)
#define HK_BACKLASH_GEAR_Y(X)              \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1)         \
  X(T_g, "N m", -1e4, 1e4, 0, 1)           \
  X(phi, "rad", -1e3, 1e3, 0, 1)           \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_BACKLASH_GEAR_P(X)       \
  X(J_m, "kg m^2", 1e-9, 1e6, 1e-3) \
  X(J_L, "kg m^2", 1e-9, 1e6, 0.5)  \
  X(n, "-", 1e-4, 1e4, 0.1)         \
  X(K, "N m/rad", 1e-3, 1e12, 1000) \
  X(delta, "rad", 0, 1, 0.005)      \
  X(D, "N m s/rad", 0, 1e9, 0)      \
  X(T_r, "N m", 1e-9, 1e9, 5)
#define HK_BACKLASH_GEAR_D(X) X(rev_m)
HK_MODEL_DECLARE(backlash_gear, HK_BACKLASH_GEAR);

/** Relative speed phidot = w_m - w_L/n [rad/s]. */
static inline hk_real hk_backlash_gear_wrel(const hk_backlash_gear *p, const hk_real *x) {
  return hk_sub(x[0], hk_mul(p->inv_n, x[1]));
}

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_backlash_gear_y(const hk_backlash_gear *p, const hk_real *x, const int32_t *d,
                                      const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
  y[2] = hk_bl_torque(&p->sp, x[2], hk_backlash_gear_wrel(p, x));
  y[3] = hk_pu_gain_apply(p->phi_out, x[2]);
  y[4] = x[3];
}
/** Derivatives, uniform signature (hilkit compose). u = (T_m, T_e). */
static inline void hk_backlash_gear_dx(const hk_backlash_gear *p, const hk_real *x, const int32_t *d,
                                       const hk_real *u, hk_real *dx) {
  (void)d;
  hk_real wrel = hk_backlash_gear_wrel(p, x);
  hk_real t = hk_bl_torque(&p->sp, x[2], wrel);
  dx[0] = hk_mul(p->inv_jm, hk_sub(u[0], t));
  dx[1] = hk_sub(hk_mul(p->inv_njl, t), hk_mul(p->inv_jl, u[1]));
  dx[2] = hk_mul(p->inv_phib, wrel);
  dx[3] = hk_mul(p->w_turn, x[0]);
}

#endif
