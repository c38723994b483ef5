/* ball_beam.h - ball rolling without slipping in the track of a beam driven by a torque.
 *
 * Book §7.4 (Newton-Euler, (7.107)-(7.143)), §7.9.4 (Kane, (7.271)-(7.272)), §8.2.6 (Lagrange,
 * (8.25)-(8.35)). n_2 points down (g = g n_2), x runs along the
 * track from the beam axis, the ball centre is at x b_1 - R b_2 (above the track at theta = 0);
 * theta > 0 tilts the track so that the ball rolls towards +x. The model integrated is the
 * Newton-Euler pair (7.133)-(7.134) solved for the accelerations, with a viscous beam bearing
 * B_1 added (not in the book; B_1 = 0 is the book's model):
 *   (J_1 + m x^2) theta'' = T - B_1 theta' + m x (g cos theta - 2 x' theta' - R theta'^2),
 *   x'' = rho (x theta'^2 + g sin theta) - R theta'',  rho = m/(m + J_2/R^2)  (5/7 for J_2 = 2mR^2/5).
 * This is the Lagrange form M q'' = b of (8.34)-(8.35) exactly: with m_e = m + J_2/R^2,
 * M = [[J_1 + m x^2 + m_e R^2, m_e R], [m_e R, m_e]] and det M = (J_1 + m x^2) m_e, so the closed-form
 * inverse [[1, -R], [-R, R^2 + J_x/m_e]]/J_x is what the pair above applies (no 1/R, no 1/R^2: the
 * conditioning hazard of (8.35) does not arise); the tests check both derivations.
 *
 * Input: the beam torque T [N m] (the book's input; a servo-driven rig is this model under the
 * user's angle loop: T from a controller or a motor model). No stops: the model holds while the
 * ball is on the beam, |x| <= L/2 (the user's envelope; the guard trips at |x| > 4 L/2).
 * Outputs (none feeds through): theta [rad, in turns, scale HK_TURN], x [m], theta' [rad/s],
 * x' [m/s].
 * States (per-unit, bases from the parameters, xscale): theta in turns, wrapped to [-0.5, 0.5)
 * with the whole turns in d[0] (only sin and cos of theta enter); x* = x/x_b with x_b = L/2;
 * w* = theta'/w_b and v* = x'/v_b with the time base t_b = sqrt(x_b/g), w_b = 1/t_b,
 * v_b = x_b/t_b = sqrt(g x_b). Then, with alpha* = theta'' t_b^2,
 *   alpha* = (c_T T - c_B w* + k_J x* (cos theta - w* (2 v* + r* w*))) / (1 + k_J x*^2),
 *   t_b d(theta)/dt = w* / (2 pi), t_b d(x*)/dt = v*, t_b d(w*)/dt = alpha*,
 *   t_b d(v*)/dt = rho (x* w*^2 + sin theta) - r* alpha*,
 * with c_T = t_b^2/J_1, c_B = B_1 t_b/J_1, k_J = m x_b^2/J_1, r* = R/x_b. On the beam |x*| <= 1, and
 * for |theta| <= 0.5 rad, |T| <= 1 N m (nominal) |w*|, |v*| <~ 1, so every value is O(1): the
 * fixed build resolves x to 3e-6 m. Guard ranges: |x*| <= 4, |w*|, |v*| <= 1000.
 * Stored energy (7.135): V = J_1 theta'^2/2 + J_2 (theta' + x'/R)^2/2 + m((x' + R theta')^2 +
 * (x theta')^2)/2 + m g (R cos theta - x sin theta), dV/dt = T theta' - B_1 theta'^2 (7.136).
 * Linearisation at rest at 0 (exact in R; (7.141)-(7.142) drop the R theta'' term, and (7.143)
 * has an erratum): s^4 + (m g R/J_1) s^2 - rho m g^2/J_1 = 0, which tends to
 * s^4 = (5/7) m g^2/J_1 as R -> 0: two real poles, two imaginary. The ball's transfer from theta
 * is the double integrator x'' = rho g theta.
 * Nominal parameters [illustrative]: a 0.43 m lab beam (Quanser BB01-like track), steel ball
 * m = 0.064 kg, R = 0.0127 m, J_2 = 2 m R^2/5, beam J_1 = 0.02 kg m^2, g = 9.81, B_1 = 0.
 * Refused: J_2 > m R^2 (no body within radius R has more), 2R > L; in every build, coefficients
 * the build cannot hold (hk_coef_check names them).
 * Recommended: RK4 at h = 1 ms (the poles are (rho m g^2/J_1)^(1/4) ~ 3.8 rad/s at nominal; up to
 * h = 10 ms stays accurate), Heun for energy checks.
 */
#ifndef HK_BALL_BEAM_H
#define HK_BALL_BEAM_H

#include "hk_math.h"
#include "hk_model.h"
#include "model_util.h"

/** Coefficients derived at init (per-unit, see the header comment). */
typedef struct hk_ball_beam {
  hk_real c_t;  /**< t_b^2/J_1: T [N m] to alpha* */
  hk_real c_b;  /**< B_1 t_b/J_1 */
  hk_real k_j;  /**< m x_b^2/J_1 */
  hk_real r;    /**< R/x_b */
  hk_real rho;  /**< m/(m + J_2/R^2) */
  hk_real w_t;  /**< 1/t_b [1/s] */
  hk_real c_th; /**< 1/(2 pi t_b): w* to dtheta/dt [turns/s] */
  hk_real x_b, v_b, w_b;                 /**< output bases [m], [m/s], [rad/s] */
  double xb, vb, wb, j1, m, rr, j2, g;   /**< SI bases and parameters (xscale, energy) */
} hk_ball_beam;

/* The variables, once (hk_model.h). Nominal parameters [illustrative]: a 0.43 m lab beam with a
 * 1" steel ball (the book gives no numbers); J_2 = 2 m R^2/5 (7.118). */
#define HK_BALL_BEAM_X(X)                                                                   \
  X(theta, "rad", -1, 1, 0, HK_TURN, HK_X_POS)       /* turns, wrapped */                   \
  X(x, "m", -4, 4, 0, 1, HK_X_POS)                   /* per-unit of x_b = L/2 (xscale) */   \
  X(theta_dot, "rad/s", -1000, 1000, 0, 1, HK_X_VEL) /* per-unit of w_b = 1/t_b (xscale) */ \
  X(x_dot, "m/s", -1000, 1000, 0, 1, HK_X_VEL)       /* per-unit of v_b = x_b/t_b (xscale) */
#define HK_BALL_BEAM_U(X) X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_BALL_BEAM_Y(X)                \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(x, "m", -1e3, 1e3, 0, 1)             \
  X(theta_dot, "rad/s", -1e4, 1e4, 0, 1) \
  X(x_dot, "m/s", -1e4, 1e4, 0, 1)
#define HK_BALL_BEAM_P(X)                                 \
  X(J_1, "kg m^2", 1e-6, 1e3, 0.02)                       \
  X(m_2, "kg", 1e-4, 1e2, 0.064)                          \
  X(R, "m", 1e-4, 1, 0.0127)                              \
  X(J_2, "kg m^2", 0, 1e2, 0.4 * 0.064 * 0.0127 * 0.0127) \
  X(g, "m/s^2", 0.01, 100, 9.81)                          \
  X(L, "m", 0.01, 10, 0.43)                               \
  X(B_1, "N m s/rad", 0, 1e3, 0)
#define HK_BALL_BEAM_D(X) X(theta_rev)
HK_MODEL_DECLARE(ball_beam, HK_BALL_BEAM);

/** Outputs (theta, x, theta', x'), uniform signature (hilkit compose). */
static inline void hk_ball_beam_y(const hk_ball_beam *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0];
  y[1] = hk_mul(p->x_b, x[1]);
  y[2] = hk_mul(p->w_b, x[2]);
  y[3] = hk_mul(p->v_b, x[3]);
}

/** alpha* = theta'' t_b^2 at state x with torque T [N m] (the beam row of (7.133)). */
static inline hk_real hk_ball_beam_alpha(const hk_ball_beam *p, const hk_real *x, hk_real c, hk_real t) {
  hk_real inner = hk_msub(c, x[2], hk_madd(hk_add(x[3], x[3]), p->r, x[2]));
  hk_real num = hk_madd(hk_msub(hk_mul(p->c_t, t), p->c_b, x[2]), hk_mul(p->k_j, x[1]), inner);
  return hk_div(num, hk_madd(HK_R(1), p->k_j, hk_mul(x[1], x[1])));
}

/** Derivatives, uniform signature (hilkit compose); u = (T). */
static inline void hk_ball_beam_dx(const hk_ball_beam *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *dx) {
  (void)d;
  hk_real th = hk_mul(HK_R(HK_TURN), x[0]);
  hk_real s = hk_sin(th), c = hk_cos(th);
  hk_real al = hk_ball_beam_alpha(p, x, c, u[0]);
  dx[0] = hk_mul(p->c_th, x[2]);
  dx[1] = hk_mul(p->w_t, x[3]);
  dx[2] = hk_mul(p->w_t, al);
  /* the ball row (7.134): rho (x w^2 + sin theta) - r alpha */
  hk_real acc = hk_msub(hk_mul(p->rho, hk_madd(s, x[1], hk_mul(x[2], x[2]))), p->r, al);
  dx[3] = hk_mul(p->w_t, acc);
}

#endif
