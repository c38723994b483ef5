/* cart_pendulum.h - inverted pendulum on a cart driven by a DC motor through a pulley (or rack
 * and pinion), voltage input: the classic laboratory rig.
 *
 * Book §7.5.1, eqs (7.153)-(7.154) with the motor
 * of (7.157)-(7.162) (m = m_v + J_m/r^2) and its armature (the book's §3.3, (3.27)) added:
 *   (Mt) dv/dt + m_b L_b cos(th) dw/dt = m_b L_b w^2 sin(th) + (K/r) i_a - b v + F_d,
 *   m_b L_b^2 dw/dt + m_b L_b cos(th) dv/dt = m_b g L_b sin(th),
 *   L_a di_a/dt = u_a - R_a i_a - (K/r) v,          Mt = m_v + J_m/r^2 + m_b,
 * solved with the closed-form inverse of the 2x2 mass matrix (rigs/rig_util.h). Point mass
 * m_b at the end of a massless rod L_b; th = 0 is upright (n2 points down, so gravity
 * destabilises). Why the armature is inside: see rig_util.h (the pulley joins two inertias).
 * K and J_m are referred to the pulley shaft (a gearbox K_g: K = K_g K_m, J_m = K_g^2 J_rotor);
 * b is the viscous friction of cart and motor referred to the cart (B_m/r^2 included).
 *
 * States (per-unit / base; range guarded):
 *   x  [m] (scale 1), th [rad] in turns (scale HK_TURN) wrapped to [-0.5, 0.5) with the whole
 *   turns in d[0] (the wrap is at the hanging position, so th is continuous through the
 *   upright), v [m/s], w [rad/s], i* = i_a/I_b with I_b = U_n/R_a (xscale).
 * Inputs u_a [V], F_d [N] (an extra force on the cart along x, e.g. a friction model fed by
 * the output v). Outputs x [m], th [rad, turns], v [m/s], w [rad/s], i_a [A]; no feedthrough.
 * Nominal envelope (fixed point): |u_a| <= U_n/2, |v| <= U_n r/(2K) (half the no-load speed),
 * |x| <= 100 m, |w| <= 100 rad/s (w^2 <= 1e4; saturates, counted, beyond 181 rad/s); then |i*|
 * <= 1 and every derivative fits. Refused at init: a cart lighter than 1e-3 of the total
 * (m_v + J_m/r^2 against m_b), and any coefficient the build cannot hold (2 R_a/L_a, the
 * current slew, bounds T_a >= 2/32767 s = 61 us in fixed point; the nominal T_a is 69 us).
 * Nominal parameters [illustrative]: a Quanser-IP02-like cart (m_v 0.94 kg, r 6.35 mm, geared
 * motor K 0.0285 N m/A, J_m 5.4e-6 kg m^2, R_a 2.6 ohm, L_a 0.18 mH, b 5.4 N s/m) with a point
 * mass m_b 0.23 kg at L_b 0.33 m; U_n = 24 V (twice the 12 V drive, for headroom).
 * Energy (7.155) + rotor + magnetic: V = Mt v^2/2 + m_b L_b cos(th) v w + m_b L_b^2 w^2/2 +
 *   m_b g L_b cos(th) + L_a i_a^2/2,  dV/dt = u_a i_a - R_a i_a^2 - b v^2 + F_d v ((7.156)).
 * Linearised upright, free cart (K -> 0, b = 0): s = +-sqrt(g Mt/((Mt - m_b) L_b)); with the
 * motor the poles are 0 and the roots of the quartic in tests/m_rigs/test_rig_eig.cpp.
 * Hazards: the armature mode -1/T_a (-14.4e3 1/s nominal) is stiff: explicit RK4 needs h <
 * 2.78 T_a; use rosenbrock2 (L-stable, analytic partials) at h <= 1 ms, or RK4 at h <= T_a.
 * In float the angle's ulp is 6e-8 turns (3.7e-7 rad) near the hanging position (+-0.5 turns):
 * small swings there are integrated with a 1e-5 relative frequency error (tests/m_rigs).
 * The upright is unstable (nominal pole 5.63 1/s with the motor, 6.01 free): open-loop runs from
 * near the upright diverge between builds.
 */
#ifndef HK_CART_PENDULUM_H
#define HK_CART_PENDULUM_H

#include "rigs/rig_util.h"

/** Coefficients derived at init. */
typedef struct hk_cart_pendulum {
  hk_rig_cart c; /**< first member: the class functions of rig_util.h take the instance as it */
} hk_cart_pendulum;

/* The variables, once (hk_model.h). Nominal parameters [illustrative]: see above. */
#define HK_CART_PENDULUM_X(X)               \
  X(x, "m", -1e4, 1e4, 0, 1, HK_X_POS)      \
  X(th, "rad", -1, 1, 0, HK_TURN, HK_X_POS) \
  X(v, "m/s", -1e4, 1e4, 0, 1, HK_X_VEL)    \
  X(w, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)  \
  X(i_a, "A", -1e3, 1e3, 0, 1, HK_X_OTHER) /* per-unit of I_b (xscale) */
#define HK_CART_PENDULUM_U(X) HK_RIG_CART_U(X)
#define HK_CART_PENDULUM_Y(X)         \
  X(x, "m", -1e4, 1e4, 0, 1)          \
  X(th, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(v, "m/s", -1e4, 1e4, 0, 1)        \
  X(w, "rad/s", -1e4, 1e4, 0, 1)      \
  X(i_a, "A", -1e4, 1e4, 0, 1)
#define HK_CART_PENDULUM_P(X)   \
  HK_RIG_CART_MASS_P(X)         \
  X(m_b, "kg", 1e-4, 1e4, 0.23) \
  X(L_b, "m", 1e-3, 1e2, 0.33)  \
  X(g, "m/s^2", 0, 100, 9.81)   \
  HK_RIG_CART_DRIVE_P(X)
#define HK_CART_PENDULUM_D(X) X(th_rev)
HK_MODEL_DECLARE(cart_pendulum, HK_CART_PENDULUM);

/** Outputs (x, th, v, w, i_a), uniform signature (hilkit compose). */
static inline void hk_cart_pendulum_y(const hk_cart_pendulum *p, const hk_real *x, const int32_t *d,
                                      const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  hk_rig_cart_y(&p->c, x, y);
}

/** Derivatives, uniform signature (hilkit compose); u = (u_a, F_d). */
static inline void hk_cart_pendulum_dx(const hk_cart_pendulum *p, const hk_real *x, const int32_t *d,
                                       const hk_real *u, hk_real *dx) {
  (void)d;
  hk_rig_cart_dx(&p->c, x, u, dx);
}

#endif
