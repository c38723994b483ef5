/* cart_double_pendulum.h - two independent inverted pendula on one cart driven by a DC motor
 * through a pulley, voltage input (the "double inverted pendulum" of the book: two pendula side
 * by side, not one on top of the other).
 *
 * Book §7.5.2, eqs (7.169)-(7.171) with the motor inserted by
 * (7.172), F = (K_T/r) i_a - (J_m/r^2) dv/dt, and its armature (the book's §3.3, (3.27)):
 *   Mt dv/dt + sum_k m_k L_k cos(th_k) dw_k/dt = sum_k m_k L_k w_k^2 sin(th_k) + (K/r) i_a - b v + F_d,
 *   m_k L_k^2 dw_k/dt + m_k L_k cos(th_k) dv/dt = m_k g L_k sin(th_k),   k = b, c,
 *   L_a di_a/dt = u_a - R_a i_a - (K/r) v,        Mt = m_v + J_m/r^2 + m_b + m_c,
 * solved with the closed-form inverse of the 3x3 arrow-shaped mass matrix (rigs/rig_util.h).
 * Conventions, armature, parameter referral, envelope and hazards as cart_pendulum.h.
 *
 * States: x [m], th_b, th_c [rad] in turns (scale HK_TURN, wrapped to [-0.5, 0.5) at the
 * hanging position, whole turns in d[0], d[1]), v [m/s], w_b, w_c [rad/s], i* = i_a/I_b
 * (I_b = U_n/R_a, xscale). Inputs u_a [V], F_d [N]. Outputs x, th_b, th_c, v, w_b, w_c, i_a [A];
 * no feedthrough.
 * Nominal parameters [illustrative]: the cart_pendulum rig with a second, shorter point mass
 * m_c 0.1 kg at L_c 0.15 m.
 * Energy: V = Mt v^2/2 + sum_k [m_k L_k cos(th_k) v w_k + m_k L_k^2 w_k^2/2 + m_k g L_k cos(th_k)]
 *   + L_a i_a^2/2, dV/dt = u_a i_a - R_a i_a^2 - b v^2 + F_d v.
 * Linearised upright, free cart (K -> 0, b = 0), m = Mt - m_b - m_c: s^2 = sigma with
 *   m L_b L_c sigma^2 - g[(m + m_c) L_b + (m + m_b) L_c] sigma + Mt g^2 = 0 (two unstable
 *   poles; the pendula of unequal length are controllable from the one cart force).
 * Recommended: rosenbrock2 at h <= 1 ms (the armature is stiff, see cart_pendulum.h).
 */
#ifndef HK_CART_DOUBLE_PENDULUM_H
#define HK_CART_DOUBLE_PENDULUM_H

#include "rigs/rig_util.h"

/** Coefficients derived at init. */
typedef struct hk_cart_double_pendulum {
  hk_rig_cart c; /**< first member: the class functions of rig_util.h take the instance as it */
} hk_cart_double_pendulum;

/* The variables, once (hk_model.h). Nominal parameters [illustrative]: see above. */
#define HK_CART_DOUBLE_PENDULUM_X(X)          \
  X(x, "m", -1e4, 1e4, 0, 1, HK_X_POS)        \
  X(th_b, "rad", -1, 1, 0, HK_TURN, HK_X_POS) \
  X(th_c, "rad", -1, 1, 0, HK_TURN, HK_X_POS) \
  X(v, "m/s", -1e4, 1e4, 0, 1, HK_X_VEL)      \
  X(w_b, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)  \
  X(w_c, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)  \
  X(i_a, "A", -1e3, 1e3, 0, 1, HK_X_OTHER) /* per-unit of I_b (xscale) */
#define HK_CART_DOUBLE_PENDULUM_U(X) HK_RIG_CART_U(X)
#define HK_CART_DOUBLE_PENDULUM_Y(X)    \
  X(x, "m", -1e4, 1e4, 0, 1)            \
  X(th_b, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(th_c, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(v, "m/s", -1e4, 1e4, 0, 1)          \
  X(w_b, "rad/s", -1e4, 1e4, 0, 1)      \
  X(w_c, "rad/s", -1e4, 1e4, 0, 1)      \
  X(i_a, "A", -1e4, 1e4, 0, 1)
#define HK_CART_DOUBLE_PENDULUM_P(X) \
  HK_RIG_CART_MASS_P(X)              \
  X(m_b, "kg", 1e-4, 1e4, 0.23)      \
  X(L_b, "m", 1e-3, 1e2, 0.33)       \
  X(m_c, "kg", 1e-4, 1e4, 0.1)       \
  X(L_c, "m", 1e-3, 1e2, 0.15)       \
  X(g, "m/s^2", 0, 100, 9.81)        \
  HK_RIG_CART_DRIVE_P(X)
#define HK_CART_DOUBLE_PENDULUM_D(X) X(th_b_rev) X(th_c_rev)
HK_MODEL_DECLARE(cart_double_pendulum, HK_CART_DOUBLE_PENDULUM);

/** Outputs (x, th_b, th_c, v, w_b, w_c, i_a), uniform signature (hilkit compose). */
static inline void hk_cart_double_pendulum_y(const hk_cart_double_pendulum *p, const hk_real *x, const int32_t *d,
                                             const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  hk_rig_cart_y(&p->c, x, y);
}

/** Derivatives, uniform signature (hilkit compose); u = (u_a, F_d). */
static inline void hk_cart_double_pendulum_dx(const hk_cart_double_pendulum *p, const hk_real *x,
                                              const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)d;
  hk_rig_cart_dx(&p->c, x, u, dx);
}

#endif
