/* two_motor_backlash.h - two motors driving one load through deadzone gears (anti-backlash).
 *
 * Book §3.6.4, eqs (3.125)-(3.128):
 *   J_1 dw_1/dt = T_m1 - T_g1,   J_2 dw_2/dt = T_m2 - T_g2,
 *   J_L dw_L/dt = (T_g1 + T_g2)/n - T_e,
 *   dphi_i/dt = w_i - w_L/n      (phi_i = theta_i - theta_L/n, held as states),
 *   T_gi = deadzone spring (3.128), common K and delta, optional non-sticky damper D
 *          (backlash/backlash_util.h; D = 0 is the book's gear).
 * Pretension T_m1 = +T_0, T_m2 = -T_0 holds both gears in contact at phi_1 = delta + T_0/K,
 * phi_2 = -delta - T_0/K (load at rest), so control torques below T_0 never cross the deadzone
 * and the drive behaves as the linear two_motor_load model.
 *
 * States: w_1, w_2, w_L [rad/s] (SI, |w| <= 1e4); phi_1, phi_2 per-unit with base
 * phi_b = delta + T_r/K (T_r: rated gear torque, a scaling parameter only), range +-1e3.
 * Inputs: T_m1, T_m2, T_e [N m]. Outputs: w_1, w_2, w_L [rad/s], T_g1, T_g2 [N m], phi_1, phi_2 [rad].
 * Energy E = (J_1 w_1^2 + J_2 w_2^2 + J_L w_L^2)/2 + V_g(phi_1) + V_g(phi_2), V_g = K(|phi|-delta)^2/2
 * outside the zone; dE/dt = T_m1 w_1 + T_m2 w_2 - T_e w_L - dissipation.
 * Hazards as backlash_gear: imaginary-axis contact modes, O(h) error at the kinks; RK4.
 */
#ifndef HK_TWO_MOTOR_BACKLASH_H
#define HK_TWO_MOTOR_BACKLASH_H

#include "actuators/act_util.h"
#include "backlash/backlash_util.h"
#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_two_motor_backlash {
  hk_bl_spring sp;
  hk_real inv_j1, inv_j2, inv_njl, inv_jl, inv_n, inv_phib;
  hk_pu_gain phi_out;
  double j1, j2, jl, k, delta, phib; /* SI, for the energy and xscale */
} hk_two_motor_backlash;

/* The variables, once (hk_model.h). Nominal parameters: two 1e-3 kg m^2 motors through 10:1
 * reductions (n = 0.1) to a 0.5 kg m^2 load, 0.005 rad backlash, K = 1000 N m/rad, rated gear
 * torque 5 N m (phi_b = 0.01 rad). */
#define HK_TWO_MOTOR_BACKLASH_X(X)                                               \
  X(w_1, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                     \
  X(w_2, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                     \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                     \
  X(phi_1, "rad", -1e3, 1e3, 0, 1, HK_X_POS) /* per-unit, base phi_b (xscale) */ \
  X(phi_2, "rad", -1e3, 1e3, 0, 1, HK_X_POS)
#define HK_TWO_MOTOR_BACKLASH_U(X) \
  X(T_m1, "N m", -1e4, 1e4, 0, 1)  \
  X(T_m2, "N m", -1e4, 1e4, 0, 1)  \
  X(T_e, "N m", -1e4, 1e4, 0, 1)
#define HK_TWO_MOTOR_BACKLASH_Y(X) \
  X(w_1, "rad/s", -1e4, 1e4, 0, 1) \
  X(w_2, "rad/s", -1e4, 1e4, 0, 1) \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1) \
  X(T_g1, "N m", -1e4, 1e4, 0, 1)  \
  X(T_g2, "N m", -1e4, 1e4, 0, 1)  \
  X(phi_1, "rad", -1e3, 1e3, 0, 1) \
  X(phi_2, "rad", -1e3, 1e3, 0, 1)
#define HK_TWO_MOTOR_BACKLASH_P(X)  \
  X(J_1, "kg m^2", 1e-9, 1e6, 1e-3) \
  X(J_2, "kg m^2", 1e-9, 1e6, 1e-3) \
  X(J_L, "kg m^2", 1e-9, 1e6, 0.5)  \
  X(n, "-", 1e-4, 1e4, 0.1)         \
  X(K, "N m/rad", 1e-3, 1e12, 1000) \
  X(delta, "rad", 0, 1, 0.005)      \
  X(D, "N m s/rad", 0, 1e9, 0)      \
  X(T_r, "N m", 1e-9, 1e9, 5)
#define HK_TWO_MOTOR_BACKLASH_D(X)
HK_MODEL_DECLARE(two_motor_backlash, HK_TWO_MOTOR_BACKLASH);

/** Relative speed of gear i (0 or 1): w_i - w_L/n [rad/s]. */
static inline hk_real hk_two_motor_backlash_wrel(const hk_two_motor_backlash *p, const hk_real *x, int i) {
  return hk_sub(x[i], hk_mul(p->inv_n, x[2]));
}

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_two_motor_backlash_y(const hk_two_motor_backlash *p, const hk_real *x, const int32_t *d,
                                           const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
  y[2] = x[2];
  y[3] = hk_bl_torque(&p->sp, x[3], hk_two_motor_backlash_wrel(p, x, 0));
  y[4] = hk_bl_torque(&p->sp, x[4], hk_two_motor_backlash_wrel(p, x, 1));
  y[5] = hk_pu_gain_apply(p->phi_out, x[3]);
  y[6] = hk_pu_gain_apply(p->phi_out, x[4]);
}
/** Derivatives, uniform signature (hilkit compose). u = (T_m1, T_m2, T_e). */
static inline void hk_two_motor_backlash_dx(const hk_two_motor_backlash *p, const hk_real *x, const int32_t *d,
                                            const hk_real *u, hk_real *dx) {
  (void)d;
  hk_real w1 = hk_two_motor_backlash_wrel(p, x, 0), w2 = hk_two_motor_backlash_wrel(p, x, 1);
  hk_real t1 = hk_bl_torque(&p->sp, x[3], w1), t2 = hk_bl_torque(&p->sp, x[4], w2);
  dx[0] = hk_mul(p->inv_j1, hk_sub(u[0], t1));
  dx[1] = hk_mul(p->inv_j2, hk_sub(u[1], t2));
  dx[2] = hk_sub(hk_mul(p->inv_njl, hk_add(t1, t2)), hk_mul(p->inv_jl, u[2]));
  dx[3] = hk_mul(p->inv_phib, w1);
  dx[4] = hk_mul(p->inv_phib, w2);
}

#endif
