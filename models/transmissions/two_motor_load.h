/* two_motor_load.h - two motors driving one load inertia through two elastic gears.
 *
 * Book §3.5.7-3.5.8, eqs (3.107)-(3.112), Example 45 (3.113)-(3.115):
 *   J_1 dw_1/dt = T_m1 - T_g1,  J_2 dw_2/dt = T_m2 - T_g2                (3.107), (3.108)
 *   J_L dw_L/dt = (T_g1 + T_g2)/n - T_e                                   (3.109)
 *   phi_i = theta_i - theta_L/n (gear deflection referred to the motor side),
 *   dphi_i/dt = w_i - w_L/n,  T_g_i = K_i phi_i + D_i dphi_i/dt           (3.110)
 * (rigid limit theta_L = n theta_i, the gear convention (3.5): n < 1 reduces). T_g_i is the
 * torque of gear i on motor i (the "T_up" of the chain convention, shaft_chain.h); the load
 * receives T_g_i/n from each. Deflections are integrated states.
 * States (SI value = per-unit x base):
 *   w_1, w_2, w_L [rad/s], base 1, range +-1e4;
 *   phi_1, phi_2 [rad], base 1/K_i (per-unit state = the gear's spring torque K_i phi_i in
 *   N m), range +-1e4 p.u.
 * Inputs: T_m1, T_m2 [N m] (motor torques), T_e [N m] (external load torque).
 * Outputs: w_1, w_2, w_L [rad/s], T_g1, T_g2 [N m]. No feedthrough.
 * Parameters: J_1, J_2, J_L [kg m^2] > 0; n [-] (1e-4..1e4); K_1, K_2 [N m/rad] > 0;
 *   D_1, D_2 [N m s/rad] >= 0.
 * Storage (3.111): V = (J_1 w_1^2 + J_2 w_2^2 + J_L w_L^2)/2 + (K_1 phi_1^2 + K_2 phi_2^2)/2,
 *   V' = T_m1 w_1 + T_m2 w_2 - T_e w_L - D_1 phi_1'^2 - D_2 phi_2'^2 (3.112, with T_e). A PD
 *   T_m2 = -K_p2 theta_2 - K_d2 w_2 on motor 2 (3.113) adds K_p2 theta_2^2/2 (3.114) and
 *   leaves T_m1 -> w_1 passive (3.115); the angle theta_2 belongs to the controller, not here.
 * Rigid limit: (J_1 + J_2 + n^2 J_L) dw_1/dt = T_m1 + T_m2 - n T_e (as (3.12)).
 * Hazards: two lightly damped gear modes; rk4 with w_max h <= 0.5, trapezoid or implicit
 *   midpoint (energy kept), rosenbrock2 when stiff.
 * Fixed point: 1/J_i, 1/(n J_L), 1/J_L, 1/n, K_i, D_i are hk_scoef, refused above 3e4.
 */
#ifndef HK_TWO_MOTOR_LOAD_H
#define HK_TWO_MOTOR_LOAD_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficients derived at init. */
typedef struct hk_two_motor_load {
  hk_scoef inv_j1, inv_j2, inv_njl, inv_jl, inv_n, k1, k2, d1, d2;
  double j1, j2, jl, k1_si, k2_si; /* SI, energy and bases */
} hk_two_motor_load;

/* The variables, once (hk_model.h). */
#define HK_TWO_MOTOR_LOAD_X(X)                                        \
  X(w_1, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                          \
  X(w_2, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                          \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                          \
  X(phi_1, "rad", -1e4, 1e4, 0, 1, HK_X_POS) /* base 1/K_1: xscale */ \
  X(phi_2, "rad", -1e4, 1e4, 0, 1, HK_X_POS) /* base 1/K_2 */
#define HK_TWO_MOTOR_LOAD_U(X)    \
  X(T_m1, "N m", -1e4, 1e4, 0, 1) \
  X(T_m2, "N m", -1e4, 1e4, 0, 1) \
  X(T_e, "N m", -1e4, 1e4, 0, 1)
#define HK_TWO_MOTOR_LOAD_Y(X)     \
  X(w_1, "rad/s", -1e4, 1e4, 0, 1) \
  X(w_2, "rad/s", -1e4, 1e4, 0, 1) \
  X(w_L, "rad/s", -1e4, 1e4, 0, 1) \
  X(T_g1, "N m", -1e4, 1e4, 0, 1)  \
  X(T_g2, "N m", -1e4, 1e4, 0, 1)
#define HK_TWO_MOTOR_LOAD_P(X)      \
  X(J_1, "kg m^2", 1e-12, 1e6, 1.0) \
  X(J_2, "kg m^2", 1e-12, 1e6, 1.0) \
  X(J_L, "kg m^2", 1e-12, 1e6, 1.0) \
  X(n, "1", 1e-4, 1e4, 0.5)         \
  X(K_1, "N m/rad", 1e-9, 1e9, 0.5) \
  X(K_2, "N m/rad", 1e-9, 1e9, 0.5) \
  X(D_1, "N m s/rad", 0, 1e9, 0.01) \
  X(D_2, "N m s/rad", 0, 1e9, 0.01)
#define HK_TWO_MOTOR_LOAD_D(X)
HK_MODEL_DECLARE(two_motor_load, HK_TWO_MOTOR_LOAD);

/** Gear torques t[0..1] and the gear deflection rates r[0..1] = w_i - w_L/n from the state. */
static inline void hk_two_motor_load_gears(const hk_two_motor_load *p, const hk_real *x, hk_real *t, hk_real *r) {
  hk_real wl_n = hk_scoef_mul(p->inv_n, x[2]); /* load speed referred to the motor side */
  r[0] = hk_sub(x[0], wl_n);
  r[1] = hk_sub(x[1], wl_n);
  t[0] = hk_add(x[3], hk_scoef_mul(p->d1, r[0]));
  t[1] = hk_add(x[4], hk_scoef_mul(p->d2, r[1]));
}

/** Outputs, uniform signature (hilkit compose): w_1, w_2, w_L, T_g1, T_g2. */
static inline void hk_two_motor_load_y(const hk_two_motor_load *p, const hk_real *x, const int32_t *d,
                                       const hk_real *u, hk_real *y) {
  hk_real t[2], r[2];
  (void)d, (void)u;
  hk_two_motor_load_gears(p, x, t, r);
  y[0] = x[0], y[1] = x[1], y[2] = x[2], y[3] = t[0], y[4] = t[1];
}
/** Derivatives, uniform signature (hilkit compose); u = (T_m1, T_m2, T_e). */
static inline void hk_two_motor_load_dx(const hk_two_motor_load *p, const hk_real *x, const int32_t *d,
                                        const hk_real *u, hk_real *dx) {
  hk_real t[2], r[2];
  (void)d;
  hk_two_motor_load_gears(p, x, t, r);
  dx[0] = hk_scoef_mul(p->inv_j1, hk_sub(u[0], t[0]));
  dx[1] = hk_scoef_mul(p->inv_j2, hk_sub(u[1], t[1]));
  /* two products, not one 1/(n J_L) T_e: the two coefficients differ by 1/n */
  dx[2] = hk_sub(hk_scoef_mul(p->inv_njl, hk_add(t[0], t[1])), hk_scoef_mul(p->inv_jl, u[2]));
  dx[3] = hk_scoef_mul(p->k1, r[0]);
  dx[4] = hk_scoef_mul(p->k2, r[1]);
}

#endif
