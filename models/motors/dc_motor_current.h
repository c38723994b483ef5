/* dc_motor_current.h - current-controlled DC motor: the drive as a torque source.
 *
 * Book §3.4, eqs (3.58)-(3.59), (3.62): a fast current loop makes i_a = i_d, so
 *   T = K_T i_d,   J_m dw_m/dt = K_T i_d - B_m w_m - T_L,   dtheta_m/dt = w_m,
 * the double integrator theta_m = (K_T i_d - T_L)/(J_m s^2) (B_m = 0). Note:
 * the high-gain loop u_a = K_i (i_d - i_a) (3.56) is not simulated (it puts a pole near
 * -(R_a + K_i)/L_a, very stiff).
 * Two classes, one implementation:
 *   hk_dc_motor_current_class      ideal loop (T_i = 0): states w_m, theta_m; outputs w_m and
 *                                  theta_m only: i_a = i_d and T = K_T i_d would feed through
 *                                  from i_d, and the kernel orders models as a whole, so a speed
 *                                  or position controller around the motor would then be an
 *                                  algebraic loop.
 *   hk_dc_motor_current_lag_class  first-order loop lag T_i > 0 (refused at 0: use the ideal
 *                                  class), T_i di_a/dt = i_d - i_a: states i_a, w_m, theta_m; no
 *                                  feedthrough. A state is either there or not, so the lag is
 *                                  its own class rather than a parameter that could be 0.
 * Inputs i_d [A] (current demand), T_L [N m]. Outputs (ideal) w_m [rad/s], theta_m [rad, in
 * turns, scale HK_TURN, wrapped to [-0.5, 0.5) with the whole turns in d[0]]; (lag) i_a [A],
 * w_m, theta_m, T = K_T i_a [N m].
 * Per-unit states (xscale): w* = w_m/w_n (w_n the rated speed: a base only), i* = i_a/I_n (I_n
 * the rated current: a base only). Derivatives: d(w*)/dt = (K_T i_d - B_m w_m - T_L)/(J_m w_n), in
 * units of the rated acceleration; in the fixed build it must stay below 3e4 (init refuses the
 * coefficients that do not fit). Guard range |w*|, |i*| <= 100.
 * Closed loops (tests): i_d = K_w (w_d - w_m) gives one pole at -K_a, K_a = K_T K_w/J_m
 * (3.64)-(3.65); with w_d = K_v (theta_d - theta_m), theta_m/theta_d = 1/(1 + s/K_v +
 * s^2/(K_v K_a)) (3.68). With the lag: T_i s^2 + s + K_a = 0 for the velocity loop.
 * Stored energy J_m w_m^2/2 (the current source supplies T w_m).
 */
#ifndef HK_DC_MOTOR_CURRENT_H
#define HK_DC_MOTOR_CURRENT_H

#include "hk_model.h"
#include "model_util.h"

/** Coefficients derived at init (both classes). */
typedef struct hk_dc_motor_current {
  hk_real c_i;  /**< K_T/(J_m w_n): i_d [A] to d(w*)/dt (ideal) */
  hk_real c_il; /**< K_T I_n/(J_m w_n): i* to d(w*)/dt (lag) */
  hk_real b_j;  /**< B_m/J_m */
  hk_real c_l;  /**< 1/(J_m w_n): T_L [N m] to d(w*)/dt */
  hk_real c_th; /**< w_n/(2 pi): w* to dtheta/dt [turns/s] */
  hk_real w_b;      /**< w_n [rad/s] (output base) */
  hk_real c_d, a_i; /**< 1/(I_n T_i): i_d [A] to d(i*)/dt, 1/T_i (lag) */
  hk_real i_b, t_b; /**< I_n [A], K_T I_n [N m] (lag outputs) */
  double j, wb, ib; /**< SI J_m, w_n, I_n */
} hk_dc_motor_current;

/** The lag class shares the coefficients. */
typedef hk_dc_motor_current hk_dc_motor_current_lag;

/* The variables, once (hk_model.h). Nominal parameters: the servo4 motor's K_T and J_m; w_n = 300 rad/s, I_n = 10 A,
 * a 1 ms current loop. The ideal loop: */
#define HK_DC_MOTOR_CURRENT_X(X)                                            \
  X(w_m, "rad/s", -100, 100, 0, 1, HK_X_VEL) /* per-unit of w_n (xscale) */ \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_POS)
#define HK_DC_MOTOR_CURRENT_U(X) \
  X(i_d, "A", -1e4, 1e4, 0, 1)   \
  X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_CURRENT_Y(X)           \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_DC_MOTOR_CURRENT_P(X)     \
  X(K_T, "N m/A", 1e-9, 1e3, 0.05)   \
  X(J_m, "kg m^2", 1e-12, 1e6, 1e-4) \
  X(B_m, "N m s/rad", 0, 1e6, 0)     \
  X(w_n, "rad/s", 1e-3, 1e6, 300)
#define HK_DC_MOTOR_CURRENT_D(X) X(theta_m_rev)
HK_MODEL_DECLARE(dc_motor_current, HK_DC_MOTOR_CURRENT);

/* The loop with a lag: the current as a state, the ideal loop's inputs, parameters T_i and I_n added. */
#define HK_DC_MOTOR_CURRENT_LAG_X(X)                                          \
  X(i_a, "A", -100, 100, 0, 1, HK_X_OTHER)     /* per-unit of I_n (xscale) */ \
  X(w_m, "rad/s", -100, 100, 0, 1, HK_X_OTHER) /* per-unit of w_n (xscale) */ \
  X(theta_m, "rad", -1, 1, 0, HK_TURN, HK_X_OTHER)
#define HK_DC_MOTOR_CURRENT_LAG_U(X) HK_DC_MOTOR_CURRENT_U(X)
#define HK_DC_MOTOR_CURRENT_LAG_Y(X)       \
  X(i_a, "A", -1e4, 1e4, 0, 1)             \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_DC_MOTOR_CURRENT_LAG_P(X) \
  HK_DC_MOTOR_CURRENT_P(X)           \
  X(T_i, "s", 1e-7, 1e3, 1e-3)       \
  X(I_n, "A", 1e-6, 1e6, 10)
#define HK_DC_MOTOR_CURRENT_LAG_D(X) HK_DC_MOTOR_CURRENT_D(X)
HK_MODEL_DECLARE(dc_motor_current_lag, HK_DC_MOTOR_CURRENT_LAG);

/** Ideal loop: outputs (w_m, theta_m); x = (w*, theta), u = (i_d, T_L). */
static inline void hk_dc_motor_current_y(const hk_dc_motor_current *p, const hk_real *x, const int32_t *d,
                                         const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->w_b, x[0]);
  y[1] = x[1];
}

/** Ideal loop: derivatives (3.58)-(3.59). */
static inline void hk_dc_motor_current_dx(const hk_dc_motor_current *p, const hk_real *x, const int32_t *d,
                                          const hk_real *u, hk_real *dx) {
  (void)d;
  dx[0] = hk_sub(hk_sub(hk_mul(p->c_i, u[0]), hk_mul(p->b_j, x[0])), hk_mul(p->c_l, u[1]));
  dx[1] = hk_mul(p->c_th, x[0]);
}

/** Lag: outputs (i_a, w_m, theta_m, T); x = (i*, w*, theta), u = (i_d, T_L). */
static inline void hk_dc_motor_current_lag_y(const hk_dc_motor_current *p, const hk_real *x, const int32_t *d,
                                             const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->i_b, x[0]);
  y[1] = hk_mul(p->w_b, x[1]);
  y[2] = x[2];
  y[3] = hk_mul(p->t_b, x[0]);
}

/** Lag: derivatives, T_i di_a/dt = i_d - i_a and (3.58). */
static inline void hk_dc_motor_current_lag_dx(const hk_dc_motor_current *p, const hk_real *x, const int32_t *d,
                                              const hk_real *u, hk_real *dx) {
  (void)d;
  dx[0] = hk_msub(hk_mul(p->c_d, u[0]), p->a_i, x[0]);
  dx[1] = hk_sub(hk_sub(hk_mul(p->c_il, x[0]), hk_mul(p->b_j, x[1])), hk_mul(p->c_l, u[1]));
  dx[2] = hk_mul(p->c_th, x[1]);
}

#endif
