/* furuta.h - Furuta (rotary inverted) pendulum: an arm turning about the vertical axis, driven
 * by a DC motor (voltage input), with a point-mass pendulum on a horizontal pivot at its tip.
 *
 * Book §7.6, eqs (7.193)-(7.194) ((8.46) with its
 * erratum corrected, theta1-dot -> theta1-ddot), the motor armature (the book's §3.3, (3.27))
 * added on the arm shaft (direct drive; a gearbox is referred into K and J1):
 *   (J1 + m L1^2 + m L2^2 s^2) dw1/dt - m L1 L2 c dw2/dt
 *       = K i_a - b1 w1 + T_d - m L1 L2 w2^2 s - 2 m L2^2 w1 w2 s c,
 *   -m L1 L2 c dw1/dt + m L2^2 dw2/dt = m L2^2 w1^2 s c + m g L2 s,     s, c = sin, cos(th2),
 *   L_a di_a/dt = u_a - R_a i_a - K w1.
 * The 2x2 mass matrix has det = m L2^2 (J1 + m (L1^2 + L2^2) s^2) >= m L2^2 J1, so with
 * phi = w1^2 s c + (g/L2) s and f = (K i_a - b1 w1 + T_d - m L1 L2 w2^2 s - 2 m L2^2 w1 w2 s c)/J1,
 * D = 1 + rho s^2, rho = m (L1^2 + L2^2)/J1:
 *   dw1/dt = (f + (m L1 L2/J1) c phi)/D,   dw2/dt = (((J1 + m L1^2 + m L2^2 s^2)/J1) phi + (L1/L2) c f)/D.
 * The numerators are formed at 1/16 of their value (coefficients divided by 16, the result
 * multiplied back, saturating) so that the Coriolis terms fit the fixed-point range.
 * J1 is the arm's inertia about the vertical axis including hub and motor rotor.
 *
 * States (range guarded): th1 [rad] (arm) and th2 [rad] (pendulum, 0 = upright) in turns
 *   (scale HK_TURN), both wrapped to [-0.5, 0.5) with whole turns in d[0], d[1]: the arm may
 *   spin without bound (only the pendulum's sin/cos enter the model); the pendulum's wrap is
 *   at the hanging position, so th2 is continuous through the upright; w1, w2 [rad/s];
 *   i* = i_a/I_b, I_b = U_n/R_a (xscale).
 * Inputs u_a [V], T_d [N m] (an extra torque on the arm, e.g. a friction model fed by w1).
 * Outputs th1, th2 [rad, turns], w1, w2 [rad/s], i_a [A]; no feedthrough.
 * Nominal envelope (fixed point): |u_a| <= U_n/2, |w1|, |w2| <= 40 rad/s; the accelerations
 * must stay within 32767 rad/s^2 (they saturate, counted, beyond). Refused at init: any
 * coefficient the build cannot hold (2 R_a/L_a, the current slew, bounds T_a >= 2/32767 s in
 * fixed point; 1/(16 J1) bounds J1 >= 2e-6 kg m^2).
 * Nominal parameters [illustrative]: a QUBE-Servo-2-like rig with a point-mass pendulum:
 *   J1 6e-5 kg m^2, m 0.024 kg, L1 0.085 m, L2 0.129 m, K 0.042 N m/A, R_a 8.4 ohm,
 *   L_a 1.16 mH, b1 1e-5 N m s/rad, U_n = 20 V (twice the 10 V drive).
 * Energy (7.195) + magnetic: V = (J1 + m L1^2 + m L2^2 s^2) w1^2/2 + m L2^2 w2^2/2 - m L1 L2 c w1 w2
 *   + m g L2 c + L_a i_a^2/2, dV/dt = u_a i_a - R_a i_a^2 - b1 w1^2 + T_d w1 ((7.196)).
 * Linearised [derived]: upright, free arm (K -> 0, b1 = 0): s^2 = (J1 + m L1^2) g/(J1 L2);
 *   hanging: oscillation at w^2 = (J1 + m L1^2) g/(J1 L2). With the motor: 0 (th1) and the roots
 *   of the quartic in tests/m_rigs/test_rig_eig.cpp; nominal unstable pole 15.96 1/s (17.20 free).
 * Hazards: the armature mode -1/T_a (-7.2e3 1/s nominal) is stiff: use rosenbrock2 at h <= 1 ms,
 * or RK4 at h <= T_a; one wrap per step covers |w| < pi/h. Float near the hanging position: see
 * cart_pendulum.h.
 */
#ifndef HK_FURUTA_H
#define HK_FURUTA_H

#include "rigs/rig_util.h"

/** The numerators are formed at 1/HK_FURUTA_NS of their value. */
#define HK_FURUTA_NS 16

/** Coefficients derived at init (the ones marked /16 at 1/HK_FURUTA_NS). */
typedef struct hk_furuta {
  hk_real c_th; /**< 1/(2 pi) */
  hk_real a_j;  /**< (J1 + m L1^2)/J1 /16 */
  hk_real b_j;  /**< m L1 L2/J1 /16 */
  hk_real c_j;  /**< m L2^2/J1 /16 */
  hk_real rho;  /**< m (L1^2 + L2^2)/J1 */
  hk_real g_l;  /**< g/L2 */
  hk_real l12;  /**< L1/L2 */
  hk_real c_i;  /**< K I_b/J1 /16 */
  hk_real c_b;  /**< b1/J1 /16 */
  hk_real c_t;  /**< 1/J1 /16 */
  hk_rig_arm a; /**< the armature (K_e = K) */
  double j1, m, l1, l2, g; /**< SI, for the energy */
} hk_furuta;

/* The variables, once (hk_model.h). Nominal parameters [illustrative]: see above. */
#define HK_FURUTA_X(X)                       \
  X(th1, "rad", -1, 1, 0, HK_TURN, HK_X_POS) \
  X(th2, "rad", -1, 1, 0, HK_TURN, HK_X_POS) \
  X(w1, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)  \
  X(w2, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)  \
  X(i_a, "A", -1e3, 1e3, 0, 1, HK_X_OTHER) /* per-unit of I_b (xscale) */
#define HK_FURUTA_U(X)         \
  X(u_a, "V", -1e4, 1e4, 0, 1) \
  X(T_d, "N m", -1e4, 1e4, 0, 1)
#define HK_FURUTA_Y(X)                 \
  X(th1, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(th2, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(w1, "rad/s", -1e4, 1e4, 0, 1)      \
  X(w2, "rad/s", -1e4, 1e4, 0, 1)      \
  X(i_a, "A", -1e4, 1e4, 0, 1)
#define HK_FURUTA_P(X)             \
  X(J1, "kg m^2", 1e-9, 1e3, 6e-5) \
  X(m, "kg", 1e-5, 1e3, 0.024)     \
  X(L1, "m", 0, 10, 0.085)         \
  X(L2, "m", 1e-3, 10, 0.129)      \
  X(g, "m/s^2", 0, 100, 9.81)      \
  X(K, "N m/A", 1e-9, 1e3, 0.042)  \
  X(R_a, "ohm", 1e-4, 1e6, 8.4)    \
  X(L_a, "H", 1e-9, 1e3, 1.16e-3)  \
  X(b1, "N m s/rad", 0, 1e3, 1e-5) \
  X(U_n, "V", 1e-3, 1e6, 20.0)
#define HK_FURUTA_D(X) X(th1_rev) X(th2_rev)
HK_MODEL_DECLARE(furuta, HK_FURUTA);

/** Intermediate terms (internal): s, c of th2, phi, f/16, D. */
static inline void hk_furuta_terms(const hk_furuta *p, const hk_real *x, const hk_real *u, hk_real *s, hk_real *c,
                                   hk_real *phi, hk_real *f, hk_real *den) {
  hk_real w1 = x[2], w2 = x[3];
  hk_rig_sincos(x[1], s, c);
  hk_real sc = hk_mul(*s, *c);
  *phi = hk_madd(hk_mul(p->g_l, *s), hk_mul(w1, w1), sc);
  hk_real t = hk_add(hk_sub(hk_mul(p->c_i, x[4]), hk_mul(p->c_b, w1)), hk_mul(p->c_t, u[1]));
  t = hk_msub(t, hk_mul(p->b_j, *s), hk_mul(w2, w2));
  *f = hk_msub(t, hk_mul(HK_R(2), hk_mul(p->c_j, sc)), hk_mul(w1, w2));
  *den = hk_madd(HK_R(1), p->rho, hk_mul(*s, *s));
}

/** Outputs (th1, th2, w1, w2, i_a), uniform signature (hilkit compose). */
static inline void hk_furuta_y(const hk_furuta *p, const hk_real *x, const int32_t *d, const hk_real *u,
                               hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0], y[1] = x[1], y[2] = x[2], y[3] = x[3];
  y[4] = hk_mul(p->a.i_b, x[4]);
}

/** Derivatives, uniform signature (hilkit compose); u = (u_a, T_d). */
static inline void hk_furuta_dx(const hk_furuta *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                hk_real *dx) {
  hk_real s, c, phi, f, den;
  (void)d;
  hk_furuta_terms(p, x, u, &s, &c, &phi, &f, &den);
  hk_real n1 = hk_madd(f, hk_mul(p->b_j, c), phi);
  hk_real n2 = hk_madd(hk_mul(hk_madd(p->a_j, p->c_j, hk_mul(s, s)), phi), hk_mul(p->l12, c), f);
  dx[0] = hk_mul(p->c_th, x[2]);
  dx[1] = hk_mul(p->c_th, x[3]);
  dx[2] = hk_muli(hk_div(n1, den), HK_FURUTA_NS);
  dx[3] = hk_muli(hk_div(n2, den), HK_FURUTA_NS);
  dx[4] = hk_rig_arm_di(&p->a, x[4], u[0], x[2]);
}

#endif
