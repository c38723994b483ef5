/* quat_kin.h - attitude kinematics in unit quaternions, driven by the body rate.
 *
 * Book §6.9.5-6.9.6 and §14.9:
 *   q' = 1/2 q (x) (0, w)                                        (6.326) corrected, (6.329)-(6.330)
 * with q = (eta, eps1, eps2, eps3) the reference-from-body quaternion (v_ref = R(q) v_body) and w
 * the body rate omega_ab^b. The exact invariant is |q| = 1 (6.335); the parameter `norm` picks
 * how a fixed-step simulation keeps it:
 *   norm = 0, Cayley (nominal): the implicit-midpoint (Gauss 2) step with w held over the step,
 *     q := q (x) ((1 - |c|^2), 2c)/(1 + |c|^2), c = h w/4 (hk_quat_cayley_step_acc): orthogonal, so
 *     |q| is kept to round-off without projection or iteration, whatever method the system runs.
 *     The step is the model's update (after each accepted step, with the input of that step and
 *     the system step given by set_step); derivs are zero, so the integrator leaves q alone.
 *     Double: nothing else; float renormalises radially after the step (its round-off per step
 *     would otherwise walk |q| away from 1). Fixed point: the update cannot reach the kernel's Q31.32
 *     accumulator, so it keeps the quaternion's low 16 bits itself in the discrete states
 *     d = (eta_lo, eps1_lo, eps2_lo, eps3_lo) (0 in the floating builds) and steps in Q31.32
 *     (hk_quat_cayley_step_acc), renormalising radially; without them the Q15.16 rounding of
 *     every step would random-walk the attitude by ~1.5e-5 sqrt(steps). Fixed: h < 0.25 s.
 *     The attitude is second order in h for a w that varies
 *     within the step (first order if w comes from a model whose output is a state updated in
 *     the same step: the update then sees w at the step's end - still exactly orthogonal).
 *   norm = 1, projection: q' by the system's method (RK4, ...) and q := q/|q| after every step
 *     (6.338), (14.251) through the kernel's projection hook.
 *   norm = 2, feedback: q' = 1/2 q (x) (0, w) + (lambda/2)(1 - q^T q) q (6.336), with w^b paired
 *     with +S(eps) as (6.334)/(6.336) must be (erratum), and d(q^T q)/dt = lambda (1 - q^T q) q^T q
 *     ((6.337) corrected: the book prints lambda/2), so e = 1 - q^T q decays as e' = -lambda e, time
 *     constant 1/lambda (0.01 s at the book's lambda = 100). The term is a stiff real pole
 *     -lambda: explicit Euler needs lambda h < 2, RK4 lambda h < 2.785.
 *     lambda = 0 gives the bare kinematics, which drifts: explicit Euler grows |q| by
 *     sqrt(1 + (h|w|/2)^2) per step, RK4 shrinks it by about (h|w|/2)^6/144 per step.
 * States  eta, eps1, eps2, eps3 [1]: the quaternion, |q| = 1 (guard range [-2, 2]).
 * Inputs  w_x, w_y, w_z [rad/s]: body rate, |w| <= 1e3 (fixed: keep h|w| <= 0.1 for the
 *         Cayley step's stated accuracy).
 * Outputs eta, eps1, eps2, eps3 [1] (the state itself, drift visible), and roll, pitch, yaw of
 *         R(q/|q|) = Rz(yaw) Ry(pitch) Rx(roll) (6.125) in turns (scale HK_TURN, unit rad; port
 *         convention): roll, yaw in (-0.5, 0.5], pitch in [-0.25, 0.25]; at pitch = +-0.25 (gimbal
 *         lock) only roll -+ yaw is defined and their partials are set to 0.
 * Parameters norm [-] in {0, 1, 2}; lambda [1/s] in [0, 1e4] (used by norm = 2, nominal 100).
 * Analytic partials: df/dq = S4(w)/2 + (lambda/2)((1 - q^T q) I - 2 q q^T), df/dw = (eta I + S(eps)
 * below -eps^T)/2, zero for the Cayley form (its derivs are zero). No stored energy.
 * Recommended: norm = 0 at any step with h|w| <= 0.1; norm = 1 with RK4; norm = 2 with RK4 and
 * lambda h <= 0.5.
 * The class has an update and a projection, which compile-time composition does not cover, and
 * its stem would collide with the library function hk_quat_kin: cname is NULL and the instance
 * type is hk_quat_kin_m.
 */
#ifndef HK_QUAT_KIN_MODEL_H
#define HK_QUAT_KIN_MODEL_H

#include "hk_model.h"
#include "hk_rot.h"

/** Strategy and coefficients derived at init and set_step. */
typedef struct hk_quat_kin_m {
  int norm;      /* 0 Cayley, 1 projection, 2 feedback */
  hk_real lam_2; /* lambda/2 */
  hk_cayley_coef cay; /* the system step, for the Cayley update */
} hk_quat_kin_m;

/** The norm strategies. */
enum { HK_QUAT_KIN_CAYLEY = 0, HK_QUAT_KIN_PROJECT = 1, HK_QUAT_KIN_FEEDBACK = 2 };

/* The variables, once (hk_model.h); the discrete states are the quaternion's low bits (fixed point). */
#define HK_QUAT_KIN_X(X)                \
  X(eta, "1", -2, 2, 1, 1, HK_X_OTHER)  \
  X(eps1, "1", -2, 2, 0, 1, HK_X_OTHER) \
  X(eps2, "1", -2, 2, 0, 1, HK_X_OTHER) \
  X(eps3, "1", -2, 2, 0, 1, HK_X_OTHER)
#define HK_QUAT_KIN_U(X)           \
  X(w_x, "rad/s", -1e3, 1e3, 0, 1) \
  X(w_y, "rad/s", -1e3, 1e3, 0, 1) \
  X(w_z, "rad/s", -1e3, 1e3, 0, 1)
#define HK_QUAT_KIN_Y(X)                   \
  X(eta, "1", -2, 2, 1, 1)                 \
  X(eps1, "1", -2, 2, 0, 1)                \
  X(eps2, "1", -2, 2, 0, 1)                \
  X(eps3, "1", -2, 2, 0, 1)                \
  X(roll, "rad", -0.5, 0.5, 0, HK_TURN)    \
  X(pitch, "rad", -0.25, 0.25, 0, HK_TURN) \
  X(yaw, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_QUAT_KIN_P(X) \
  X(norm, "-", 0, 2, 0)  \
  X(lambda, "1/s", 0, 1e4, 100)
#define HK_QUAT_KIN_D(X) X(eta_lo) X(eps1_lo) X(eps2_lo) X(eps3_lo)
HK_MODEL_DECLARE(quat_kin, HK_QUAT_KIN);

/** Outputs, uniform signature: y = (q, roll, pitch, yaw [turns]). */
static inline void hk_quat_kin_m_y(const hk_quat_kin_m *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *y) {
  (void)p, (void)d, (void)u;
  hk_real qn[4] = {x[0], x[1], x[2], x[3]}, R[9], rpy[3];
  hk_quat_normalize(qn);
  hk_quat_to_rot(qn, R);
  hk_rot_to_rpy(R, rpy);
  for (int i = 0; i < 4; i++) y[i] = x[i];
  for (int i = 0; i < 3; i++) y[4 + i] = hk_div(rpy[i], HK_R(6.283185307179586));
}

/** Derivatives, uniform signature: zero for the Cayley form (its update steps q). */
static inline void hk_quat_kin_m_dx(const hk_quat_kin_m *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *dx) {
  (void)d;
  if (p->norm == HK_QUAT_KIN_CAYLEY) {
    for (int i = 0; i < 4; i++) dx[i] = HK_R(0);
    return;
  }
  hk_quat_kin(x, u, dx);
  if (p->norm == HK_QUAT_KIN_FEEDBACK) {
    /* (lambda/2)(1 - q^T q) q, the defect formed as 1 - sum q_i^2 in one chain of roundings */
    hk_real e = hk_msub(hk_msub(hk_msub(hk_msub(HK_R(1), x[0], x[0]), x[1], x[1]), x[2], x[2]), x[3], x[3]);
    hk_real g = hk_mul(p->lam_2, e);
    for (int i = 0; i < 4; i++) dx[i] = hk_madd(dx[i], g, x[i]);
  }
}

#endif
