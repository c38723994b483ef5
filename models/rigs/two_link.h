/* two_link.h - planar two-link manipulator (revolute joints, joint torques), in two forms.
 *
 * Book §7.9.7 (Kane, (7.325)-(7.326)), §8.2.10 (Lagrange, (8.75)-(8.88), erratum of (8.84) applied),
 * §8.2.8 (passivity (8.67)), §7.10 (recursive Newton-Euler (7.395)-(7.402) and Walker-Orin forward
 * dynamics (7.409)-(7.411), inward loop k = n..1 per the erratum).
 * q_1 is link 1's angle from the horizontal x_0 axis, q_2 the relative
 * angle of link 2; gravity is -g j_0 (the arm hangs down at q = (-pi/2, 0)); g = 0 is the
 * horizontal plane of (7.325)-(7.326). Joint viscous friction b_1, b_2 is added (not in the book;
 * b = 0 is the book's model):
 *   M(q) q'' + C(q, q') q' + g(q) + B q' = tau,
 *   m11 = a_1 + 2 a_2 cos q_2, m12 = a_3 + a_2 cos q_2, m22 = a_3 (8.77)-(8.79) with
 *   a_1 = I_1z + I_2z + m_1 L_c1^2 + m_2 (L_1^2 + L_c2^2), a_2 = m_2 L_1 L_c2, a_3 = I_2z + m_2 L_c2^2;
 *   C = [[-h q_2', -h (q_1' + q_2')], [h q_1', 0]], h = a_2 sin q_2 (Christoffel, (8.57)-(8.58));
 *   g = (G_1 cos q_1 + G_2 cos(q_1 + q_2), G_2 cos(q_1 + q_2)), G_1 = (m_1 L_c1 + m_2 L_1) g,
 *   G_2 = m_2 L_c2 g (8.87)-(8.88).
 * Two classes, the same parameters, states, ports and instance type:
 *   hk_two_link_class      the closed form above, det M = a_3 (a_1 - a_3) - a_2^2 cos^2 q_2 (> 0);
 *   hk_two_link_rne_class  the recursive Newton-Euler inverse dynamics over HK_TWO_LINK_N links
 *                          (Denavit-Hartenberg frames, 3-vectors, general a, alpha, d per link;
 *                          loops bounded by HK_TWO_LINK_N, no recursion) and the forward dynamics
 *                          of Walker-Orin: M's columns RNE(q, 0, e_j) without gravity, the bias
 *                          C q' + g = RNE(q, q', 0), then the closed-form 2x2 inverse: N + 1 = 3
 *                          RNE passes per derivative, the general reference for the closed form.
 * The tests check that the two agree (tau and q'' to round-off), M' - 2C is skew, dE/dt = tau.q'.
 *
 * Inputs tau_1, tau_2 [N m]. Outputs (none feeds through): q_1, q_2 [rad, in turns, scale HK_TURN],
 * q_1', q_2' [rad/s], the tip x_t = L_1 cos q_1 + L_2 cos(q_1 + q_2), y_t [m] (L_2: tip of link 2).
 * States: q_1, q_2 in turns, each wrapped to [-0.5, 0.5) with the whole turns in d[0], d[1] (both
 * joints may spin; only sin and cos enter); q_1', q_2' in rad/s (scale 1, guard +-1000).
 * Per-unit inside (every build the same): inertias in J_b = sqrt(a_1 a_3) (the closed form's
 * M/J_b is O(1) and so is its determinant), torques as tau/J_b [1/s^2]; the RNE in lengths of
 * l_b = L_1, masses m_b = J_b/l_b^2 (so its torques are tau/J_b too) and accelerations in l_b/s^2.
 * At nominal, |q'| <= 20 rad/s and |tau| <= 10 N m keep every intermediate below ~3000 (the RNE's
 * forces m w^2 r, link 2 turning at |q_1' + q_2'| <= 40 rad/s) in the fixed build's +-32767.
 * Stored energy E = q'^T M q'/2 + U, U = (m_1 L_c1 + m_2 L_1) g sin q_1 + m_2 L_c2 g sin(q_1 + q_2)
 * (8.80): dE/dt = tau.q' - b_1 q_1'^2 - b_2 q_2'^2 ((8.73) with friction).
 * Linearisation hanging down (q = (-pi/2, 0)): M_0 dq'' + K dq = 0, K = [[G_1 + G_2, G_2], [G_2, G_2]],
 * frequencies from det(K - w^2 M_0) = 0 (the Eigen test).
 * Nominal parameters [illustrative; the book gives none]: uniform links m_1 = 1 kg, L_1 = 0.3 m,
 * L_c1 = 0.15 m, I_1z = m_1 L_1^2/12; m_2 = 0.6 kg, L_2 = 0.25 m, L_c2 = 0.125 m, I_2z = m_2 L_2^2/12;
 * g = 9.81 (vertical plane); b = 0.
 * Refused: a_3 = 0 (link 2 without inertia about joint 2: M singular) and a conditioning
 * det_min/(a_1 a_3) below 1e-8 (1/200 in the fixed build, whose 2x2 inverse must resolve det M),
 * det_min = a_3 (a_1 - a_3) - a_2^2, naming m_2, L_c2, I_2z, I_1z; coefficients that do not fit.
 * Recommended: RK4 at h = 1 ms (hanging frequencies 5.22 and 12.7 rad/s at nominal; the light distal
 * link is the fast one), Heun for energy checks; one wrap per step covers |q'| < pi/h rad/s.
 */
#ifndef HK_TWO_LINK_H
#define HK_TWO_LINK_H

#include "hk_math.h"
#include "hk_model.h"
#include "model_util.h"

/** Links of the recursive Newton-Euler chain (a compile-time bound on every loop). */
#ifndef HK_TWO_LINK_N
#define HK_TWO_LINK_N 2
#endif

/** One revolute link in DH form, per-unit (lengths of l_b, mass of m_b, inertia of J_b). */
typedef struct hk_rne_link {
  hk_real a, d, ca, sa; /**< DH a_k, d_k, cos and sin of alpha_k */
  hk_real m;            /**< mass */
  hk_real p[3];         /**< d_{k-1,k} in frame k: (a, d sin alpha, d cos alpha) */
  hk_real r[3];         /**< d_{k,kc}: frame k origin to the mass centre, frame k */
  hk_real pc[3];        /**< d_{k-1,kc} = p + r */
  hk_real in[3];        /**< principal inertias about the mass centre (axes of frame k) */
} hk_rne_link;

/** Coefficients derived at init (per-unit, see the header comment). */
typedef struct hk_two_link {
  hk_real a1, a2, a3; /**< closed-form inertia constants / J_b */
  hk_real d0, a2sq;   /**< det M / J_b^2 = d0 - a2sq cos^2 q_2 */
  hk_real g1, g2;     /**< G_1/J_b, G_2/J_b [1/s^2] */
  hk_real c_tau;      /**< 1/J_b: tau [N m] to per-unit */
  hk_real b1, b2;     /**< b_i/J_b [1/s] */
  hk_real g0;         /**< g/l_b: the RNE's base acceleration */
  hk_real l1, l2;     /**< L_1, L_2 [m] (tip outputs) */
  hk_rne_link link[HK_TWO_LINK_N];
  double jb, lb;                      /**< J_b [kg m^2], l_b [m] */
  double sa1, sa2, sa3, sg1, sg2;     /**< a_i, G_i in SI (energy) */
} hk_two_link;

/** The RNE form shares the instance type. */
typedef hk_two_link hk_two_link_rne;

/* The variables, once (hk_model.h). Nominal parameters [illustrative]: uniform links,
 * I = m L^2/12 about the mass centre. */
#define HK_TWO_LINK_X(X)                                                                     \
  X(q_1, "rad", -1, 1, -0.25, HK_TURN, HK_X_POS) /* turns, wrapped; nominal: hanging down */ \
  X(q_2, "rad", -1, 1, 0, HK_TURN, HK_X_POS)                                                 \
  X(q_1_dot, "rad/s", -1000, 1000, 0, 1, HK_X_VEL)                                           \
  X(q_2_dot, "rad/s", -1000, 1000, 0, 1, HK_X_VEL)
#define HK_TWO_LINK_U(X)           \
  X(tau_1, "N m", -1e4, 1e4, 0, 1) \
  X(tau_2, "N m", -1e4, 1e4, 0, 1)
#define HK_TWO_LINK_Y(X)               \
  X(q_1, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(q_2, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(q_1_dot, "rad/s", -1e4, 1e4, 0, 1) \
  X(q_2_dot, "rad/s", -1e4, 1e4, 0, 1) \
  X(x_t, "m", -1e3, 1e3, 0, 1)         \
  X(y_t, "m", -1e3, 1e3, 0, 1)
#define HK_TWO_LINK_P(X)                            \
  X(m_1, "kg", 0, 1e3, 1.0)                         \
  X(m_2, "kg", 0, 1e3, 0.6)                         \
  X(L_1, "m", 1e-3, 100, 0.3)                       \
  X(L_2, "m", 1e-3, 100, 0.25)                      \
  X(L_c1, "m", 0, 100, 0.15)                        \
  X(L_c2, "m", 0, 100, 0.125)                       \
  X(I_1z, "kg m^2", 0, 1e3, 1.0 * 0.3 * 0.3 / 12)   \
  X(I_2z, "kg m^2", 0, 1e3, 0.6 * 0.25 * 0.25 / 12) \
  X(g, "m/s^2", 0, 100, 9.81)                       \
  X(b_1, "N m s/rad", 0, 1e3, 0)                    \
  X(b_2, "N m s/rad", 0, 1e3, 0)
#define HK_TWO_LINK_D(X) X(q_1_rev) X(q_2_rev)
/** The closed-form class. */
HK_MODEL_DECLARE(two_link, HK_TWO_LINK);

/* The RNE class: the same variables. */
#define HK_TWO_LINK_RNE_X(X) HK_TWO_LINK_X(X)
#define HK_TWO_LINK_RNE_U(X) HK_TWO_LINK_U(X)
#define HK_TWO_LINK_RNE_Y(X) HK_TWO_LINK_Y(X)
#define HK_TWO_LINK_RNE_P(X) HK_TWO_LINK_P(X)
#define HK_TWO_LINK_RNE_D(X) HK_TWO_LINK_D(X)
/** The recursive Newton-Euler / Walker-Orin class. */
HK_MODEL_DECLARE(two_link_rne, HK_TWO_LINK_RNE);

/** 2 pi: q [turns] to radians. */
#define HK_TWO_LINK_TURN HK_R(6.283185307179586)

/** Mass matrix M(q)/J_b, row-major 2x2, from cos q_2 (8.77)-(8.79). */
static inline void hk_two_link_mass(const hk_two_link *p, hk_real c2, hk_real *m) {
  hk_real a2c = hk_mul(p->a2, c2);
  m[0] = hk_add(p->a1, hk_add(a2c, a2c));
  m[1] = hk_add(p->a3, a2c), m[2] = m[1];
  m[3] = p->a3;
}

/** Christoffel C(q, q')/J_b, row-major 2x2, from sin q_2 and q' [rad/s]. */
static inline void hk_two_link_coriolis(const hk_two_link *p, hk_real s2, const hk_real *qd, hk_real *c) {
  hk_real h = hk_mul(p->a2, s2);
  c[0] = hk_neg(hk_mul(h, qd[1]));
  c[1] = hk_neg(hk_mul(h, hk_add(qd[0], qd[1])));
  c[2] = hk_mul(h, qd[0]);
  c[3] = HK_R(0);
}

/** q'' = M^-1 r by the closed-form 2x2 inverse, M = (m11, m12, m22) and its determinant. */
static inline void hk_two_link_solve(hk_real m11, hk_real m12, hk_real m22, hk_real det, const hk_real *r,
                                     hk_real *qdd) {
  qdd[0] = hk_div(hk_msub(hk_mul(m22, r[0]), m12, r[1]), det);
  qdd[1] = hk_div(hk_msub(hk_mul(m11, r[1]), m12, r[0]), det);
}

/** Closed-form mass matrix M/J_b (row-major) and bias (C q' + g)/J_b at x = (q [turns], q'). */
static inline void hk_two_link_cf_bias(const hk_two_link *p, const hk_real *x, hk_real *m, hk_real *nb,
                                       hk_real *c2out) {
  hk_real q2 = hk_mul(HK_TWO_LINK_TURN, x[1]), q12 = hk_mul(HK_TWO_LINK_TURN, hk_add(x[0], x[1]));
  hk_real c1 = hk_cos(hk_mul(HK_TWO_LINK_TURN, x[0])), c2 = hk_cos(q2), s2 = hk_sin(q2), c12 = hk_cos(q12);
  hk_real cm[4];
  hk_two_link_mass(p, c2, m);
  hk_two_link_coriolis(p, s2, x + 2, cm);
  hk_real gg2 = hk_mul(p->g2, c12), gg1 = hk_madd(gg2, p->g1, c1);
  nb[0] = hk_add(hk_madd(hk_mul(cm[0], x[2]), cm[1], x[3]), gg1);
  nb[1] = hk_madd(gg2, cm[2], x[2]);
  *c2out = c2;
}

/** Closed-form right side r = tau/J_b - B q' - C q' - g and mass matrix at (q, q'), q in turns. */
static inline void hk_two_link_cf_terms(const hk_two_link *p, const hk_real *x, const hk_real *u, hk_real *m,
                                        hk_real *r, hk_real *c2out) {
  hk_real nb[2];
  hk_two_link_cf_bias(p, x, m, nb, c2out);
  r[0] = hk_sub(hk_msub(hk_mul(p->c_tau, u[0]), p->b1, x[2]), nb[0]);
  r[1] = hk_sub(hk_msub(hk_mul(p->c_tau, u[1]), p->b2, x[3]), nb[1]);
}

/** Closed-form inverse dynamics: tau/J_b = M q'' + C q' + g (no friction), q in turns. */
static inline void hk_two_link_tau_cf(const hk_two_link *p, const hk_real *q, const hk_real *qd,
                                      const hk_real *qdd, hk_real *tau) {
  hk_real x[4] = {q[0], q[1], qd[0], qd[1]}, m[4], nb[2], c2;
  hk_two_link_cf_bias(p, x, m, nb, &c2);
  tau[0] = hk_add(hk_madd(hk_mul(m[0], qdd[0]), m[1], qdd[1]), nb[0]);
  tau[1] = hk_add(hk_madd(hk_mul(m[2], qdd[0]), m[3], qdd[1]), nb[1]);
}

/* ---- recursive Newton-Euler (7.395)-(7.402) ---- */

/** v x w (3-vectors). */
static inline void hk_rne_cross(const hk_real *v, const hk_real *w, hk_real *o) {
  o[0] = hk_msub(hk_mul(v[1], w[2]), v[2], w[1]);
  o[1] = hk_msub(hk_mul(v[2], w[0]), v[0], w[2]);
  o[2] = hk_msub(hk_mul(v[0], w[1]), v[1], w[0]);
}

/** o = R_k^{k-1} v (tr = 0) or R_{k-1}^k v = (R_k^{k-1})^T v (tr = 1), R_k^{k-1} = Rz(theta) Rx(alpha). */
static inline void hk_rne_rot(const hk_rne_link *l, hk_real c, hk_real s, const hk_real *v, int tr, hk_real *o) {
  if (tr) {
    hk_real t = hk_msub(hk_mul(c, v[1]), s, v[0]);
    o[0] = hk_madd(hk_mul(c, v[0]), s, v[1]);
    o[1] = hk_madd(hk_mul(l->ca, t), l->sa, v[2]);
    o[2] = hk_msub(hk_mul(l->ca, v[2]), l->sa, t);
  } else {
    hk_real t = hk_msub(hk_mul(l->ca, v[1]), l->sa, v[2]);
    hk_real zz = hk_madd(hk_mul(l->sa, v[1]), l->ca, v[2]);
    o[0] = hk_msub(hk_mul(c, v[0]), s, t);
    o[1] = hk_madd(hk_mul(s, v[0]), c, t);
    o[2] = zz;
  }
}

/** a + w x (w x r) + al x r: the acceleration of a point r of a body (w, al), frame k. */
static inline void hk_rne_point(const hk_real *a, const hk_real *w, const hk_real *al, const hk_real *r,
                                hk_real *o) {
  hk_real t[3], u[3], v[3];
  hk_rne_cross(w, r, t);
  hk_rne_cross(w, t, u);
  hk_rne_cross(al, r, v);
  for (int i = 0; i < 3; i++) o[i] = hk_add(a[i], hk_add(u[i], v[i]));
}

/** Inverse dynamics tau/J_b = RNE(q, q', q'') over the chain, base acceleration g0 (0: gravity
 *  off), cos/sin of the joint angles given; no recursion, loops bounded by HK_TWO_LINK_N. */
static inline void hk_two_link_rne_tau(const hk_two_link *p, const hk_real *cq, const hk_real *sq,
                                       const hk_real *qd, const hk_real *qdd, hk_real g0, hk_real *tau) {
  hk_real w[3] = {HK_R(0), HK_R(0), HK_R(0)}, al[3] = {HK_R(0), HK_R(0), HK_R(0)};
  hk_real a[3] = {HK_R(0), g0, HK_R(0)}; /* a_0 = -g^0 with g = -g j_0 */
  hk_real fc[HK_TWO_LINK_N][3], tc[HK_TWO_LINK_N][3];
  for (int k = 0; k < HK_TWO_LINK_N; k++) { /* outwards (7.395)-(7.399) */
    const hk_rne_link *l = &p->link[k];
    hk_real v[3] = {w[0], w[1], hk_add(w[2], qd[k])};
    hk_real e[3] = {hk_madd(al[0], w[1], qd[k]), hk_msub(al[1], w[0], qd[k]), hk_add(al[2], qdd[k])};
    hk_real ar[3], ac[3], iw[3], wiw[3];
    hk_rne_rot(l, cq[k], sq[k], v, 1, w);
    hk_rne_rot(l, cq[k], sq[k], e, 1, al);
    hk_rne_rot(l, cq[k], sq[k], a, 1, ar);
    hk_rne_point(ar, w, al, l->p, a);
    hk_rne_point(a, w, al, l->r, ac);
    for (int i = 0; i < 3; i++) fc[k][i] = hk_mul(l->m, ac[i]), iw[i] = hk_mul(l->in[i], w[i]);
    hk_rne_cross(w, iw, wiw);
    for (int i = 0; i < 3; i++) tc[k][i] = hk_madd(wiw[i], l->in[i], al[i]);
  }
  hk_real f[3] = {HK_R(0), HK_R(0), HK_R(0)}, t[3] = {HK_R(0), HK_R(0), HK_R(0)};
  for (int k = HK_TWO_LINK_N - 1; k >= 0; k--) { /* inwards (7.400)-(7.402), no tip wrench */
    const hk_rne_link *l = &p->link[k];
    hk_real rf[3], rt[3], x1[3], x2[3];
    if (k + 1 < HK_TWO_LINK_N) {
      hk_rne_rot(&p->link[k + 1], cq[k + 1], sq[k + 1], f, 0, rf);
      hk_rne_rot(&p->link[k + 1], cq[k + 1], sq[k + 1], t, 0, rt);
    } else {
      for (int i = 0; i < 3; i++) rf[i] = HK_R(0), rt[i] = HK_R(0);
    }
    hk_rne_cross(l->p, rf, x1);
    hk_rne_cross(l->pc, fc[k], x2);
    for (int i = 0; i < 3; i++) {
      f[i] = hk_add(rf[i], fc[k][i]);
      t[i] = hk_add(hk_add(rt[i], x1[i]), hk_add(x2[i], tc[k][i]));
    }
    tau[k] = hk_madd(hk_mul(l->sa, t[1]), l->ca, t[2]); /* z^T R_k^{k-1} t */
  }
}

/** cos and sin of the joint angles q [turns]. */
static inline void hk_two_link_trig(const hk_real *q, hk_real *c, hk_real *s) {
  for (int k = 0; k < HK_TWO_LINK_N; k++) {
    hk_real th = hk_mul(HK_TWO_LINK_TURN, q[k]);
    c[k] = hk_cos(th), s[k] = hk_sin(th);
  }
}

/** Outputs (q_1, q_2, q_1', q_2', x_t, y_t), uniform signature (both classes). */
static inline void hk_two_link_y(const hk_two_link *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                 hk_real *y) {
  (void)d, (void)u;
  hk_real t1 = hk_mul(HK_TWO_LINK_TURN, x[0]), t12 = hk_mul(HK_TWO_LINK_TURN, hk_add(x[0], x[1]));
  y[0] = x[0], y[1] = x[1], y[2] = x[2], y[3] = x[3];
  y[4] = hk_madd(hk_mul(p->l1, hk_cos(t1)), p->l2, hk_cos(t12));
  y[5] = hk_madd(hk_mul(p->l1, hk_sin(t1)), p->l2, hk_sin(t12));
}

/** Closed-form derivatives, uniform signature (hilkit compose); u = (tau_1, tau_2). */
static inline void hk_two_link_dx(const hk_two_link *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *dx) {
  (void)d;
  hk_real m[4], r[2], c2;
  hk_two_link_cf_terms(p, x, u, m, r, &c2);
  hk_real det = hk_msub(p->d0, p->a2sq, hk_mul(c2, c2));
  dx[0] = hk_mul(HK_R(0.15915494309189535), x[2]);
  dx[1] = hk_mul(HK_R(0.15915494309189535), x[3]);
  hk_two_link_solve(m[0], m[1], m[3], det, r, dx + 2);
}

/** Outputs of the RNE class (the same as the closed form's). */
static inline void hk_two_link_rne_y(const hk_two_link *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *y) {
  hk_two_link_y(p, x, d, u, y);
}

/** Walker-Orin derivatives (7.409)-(7.411), uniform signature (hilkit compose). */
static inline void hk_two_link_rne_dx(const hk_two_link *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                      hk_real *dx) {
  (void)d;
  hk_real c[HK_TWO_LINK_N], s[HK_TWO_LINK_N], zero[HK_TWO_LINK_N], e[HK_TWO_LINK_N];
  hk_real col[HK_TWO_LINK_N][HK_TWO_LINK_N], bias[HK_TWO_LINK_N], r[HK_TWO_LINK_N];
  hk_two_link_trig(x, c, s);
  for (int k = 0; k < HK_TWO_LINK_N; k++) zero[k] = HK_R(0);
  hk_two_link_rne_tau(p, c, s, x + 2, zero, p->g0, bias); /* C q' + g (7.410) */
  for (int j = 0; j < HK_TWO_LINK_N; j++) {                /* columns of M (7.409) */
    for (int k = 0; k < HK_TWO_LINK_N; k++) e[k] = hk_from_int(k == j);
    hk_two_link_rne_tau(p, c, s, zero, e, HK_R(0), col[j]);
  }
  const hk_real b[2] = {p->b1, p->b2};
  for (int k = 0; k < HK_TWO_LINK_N; k++)
    r[k] = hk_sub(hk_msub(hk_mul(p->c_tau, u[k]), b[k], x[2 + k]), bias[k]);
  hk_real m12 = hk_mul(HK_R(0.5), hk_add(col[1][0], col[0][1])); /* symmetric to round-off */
  hk_real det = hk_msub(hk_mul(col[0][0], col[1][1]), m12, m12);
  dx[0] = hk_mul(HK_R(0.15915494309189535), x[2]);
  dx[1] = hk_mul(HK_R(0.15915494309189535), x[3]);
  hk_two_link_solve(col[0][0], m12, col[1][1], det, r, dx + 2); /* (7.411) */
}

#if HK_TWO_LINK_N != 2
#error "two_link: the mass-matrix inverse is the closed-form 2x2 one (HK_TWO_LINK_N = 2)"
#endif

#endif
