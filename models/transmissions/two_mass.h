/* two_mass.h - motor inertia driving a load inertia through an elastic transmission.
 *
 * Book §3.5.1-3.5.5, eqs (3.70)-(3.73), energy (3.93)-(3.94); (1.118)-(1.120):
 *   J_m dw_m/dt = T_m - T_s,   J_L dw_L/dt = T_s - T_e,   dtheta_e/dt = w_L - w_m,
 *   T_s = -K theta_e - D dtheta_e/dt = K (theta_m - theta_L) + D (w_m - w_L)   (3.72)
 * with theta_e = theta_L - theta_m the book's deflection (3.73), integrated as a state of its
 * own (never the difference of two growing angles). T_s is the torque
 * of the transmission on the load (and its reaction on the motor): the book's T_L, and the
 * "T_up" of the chain convention (transmissions/shaft_chain.h).
 * T_e is an external load torque (the book sets it to zero; with it V' gains -T_e w_L).
 * States (SI value = per-unit x base):
 *   w_m, w_L  [rad/s], base 1, range +-1e4;
 *   theta_e   [rad], base 1/K (the per-unit state is the spring torque K theta_e in N m, so a
 *             stiff shaft's milliradian deflection keeps full resolution), range +-1e4 p.u.;
 *   theta_m   [turns, scale HK_TURN, unit "rad"], wrapped to [-0.5, 0.5) in update, the whole
 *             turns in d[0] "theta_m_rev" (total: hk_turns_to_rad).
 * Inputs: T_m [N m] (motor torque), T_e [N m] (load torque). Outputs: w_m, w_L [rad/s],
 *   T_s [N m], theta_m [rad, scale HK_TURN]. No feedthrough.
 * Parameters: J_m, J_L [kg m^2] > 0; K [N m/rad] > 0; D [N m s/rad] >= 0. Nominal: the book's
 *   Figure 3.11 data K = 0.5, J_m = J_L = 1, D = 0.01 (w_1 = 1 rad/s, zeta_1 = 0.01).
 * Storage (3.93): V = J_m w_m^2/2 + J_L w_L^2/2 + K theta_e^2/2, V' = w_m T_m - w_L T_e - D
 *   (w_L - w_m)^2 (3.94): T_m -> w_m is passive, Re H_wm(jw) >= 0 (3.95).
 * Poles: 0, 0 (rigid motion, the angle) and -zeta_1 w_1 +- j w_1 sqrt(1 - zeta_1^2), w_1^2 =
 *   K/J_e, J_e = J_m J_L/(J_m + J_L) (3.77), (3.87); zeros of H_wm at the locked-motor load
 *   resonance J_L s^2 + D s + K = 0, w_a = sqrt(J_m/J) w_1 (3.88).
 * Hazards: with D ~ 0 the pair +-j w_1 is on the imaginary axis: forward Euler grows; use rk4
 *   with w_1 h <= 0.5, trapezoid/implicit midpoint (energy kept), or rosenbrock2 for stiff K.
 * Fixed point: 1/J_m, 1/J_L, K, D are hk_scoef; refused when above 3e4 (1/J_m names itself).
 */
#ifndef HK_TWO_MASS_H
#define HK_TWO_MASS_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficients derived at init. */
typedef struct hk_two_mass {
  hk_scoef inv_jm, inv_jl, k, d, turn;
  double jm, jl, k_si; /* SI, for the energy and the state base */
} hk_two_mass;

/* The variables, once (hk_model.h). Nominal parameters: Figure 3.11. */
#define HK_TWO_MASS_X(X)                                              \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                          \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                          \
  X(theta_e, "rad", -1e4, 1e4, 0, 1, HK_X_POS) /* base 1/K: xscale */ \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_POS)
#define HK_TWO_MASS_U(X)         \
  X(T_m, "N m", -1e4, 1e4, 0, 1) \
  X(T_e, "N m", -1e4, 1e4, 0, 1)
#define HK_TWO_MASS_Y(X)                   \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1)         \
  X(T_s, "N m", -1e4, 1e4, 0, 1)           \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_TWO_MASS_P(X)            \
  X(J_m, "kg m^2", 1e-12, 1e6, 1.0) \
  X(J_L, "kg m^2", 1e-12, 1e6, 1.0) \
  X(K, "N m/rad", 1e-9, 1e9, 0.5)   \
  X(D, "N m s/rad", 0, 1e9, 0.01)
#define HK_TWO_MASS_D(X) X(theta_m_rev)
HK_MODEL_DECLARE(two_mass, HK_TWO_MASS);

/** Transmission torque T_s [N m] from the state (w_m, w_L, K theta_e). */
static inline hk_real hk_two_mass_ts(const hk_two_mass *p, const hk_real *x) {
  return hk_sub(hk_scoef_mul(p->d, hk_sub(x[0], x[1])), x[2]);
}

/** Outputs, uniform signature (hilkit compose): w_m, w_L, T_s, theta_m. */
static inline void hk_two_mass_y(const hk_two_mass *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                 hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
  y[2] = hk_two_mass_ts(p, x);
  y[3] = x[3];
}
/** Derivatives, uniform signature (hilkit compose); u = (T_m, T_e). */
static inline void hk_two_mass_dx(const hk_two_mass *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *dx) {
  (void)d;
  hk_real ts = hk_two_mass_ts(p, x);
  dx[0] = hk_scoef_mul(p->inv_jm, hk_sub(u[0], ts));
  dx[1] = hk_scoef_mul(p->inv_jl, hk_sub(ts, u[1]));
  dx[2] = hk_scoef_mul(p->k, hk_sub(x[1], x[0]));
  dx[3] = hk_scoef_mul(p->turn, x[0]);
}

#endif
