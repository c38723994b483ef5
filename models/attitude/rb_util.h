/* rb_util.h - what the rigid-body attitude models share (rigid_body, satellite_gg, rigid_body6).
 *
 * Conventions (as kernel/hk_rot.h): q = (eta, eps1, eps2, eps3), scalar first, Hamilton
 * product; R(q) maps body to reference coordinates, v_ref = R(q) v_body; angular rates are body
 * rates omega^b, q' = 1/2 q (x) (0, omega^b) ((6.326) with the erratum corrected).
 *
 * Every helper here is written in the homogeneous quadratic form of R(q),
 *   R(q) v = (eta^2 - eps.eps) v + 2 (eps.v) eps + 2 eta eps x v,
 * which equals q (x) (0, v) (x) conj(q) for any q (unit or not), so the analytic partials below are
 * the partials of exactly the function the models evaluate, on and off the unit sphere.
 *
 * Inertia scaling (fixed point): the body's inertia matrix J [kg m^2] is kept as Jn = J / J_r with
 * J_r = max(Jx, Jy, Jz), so Jn's entries are at most 1, and its inverse A = Jn^-1 (entries bounded by
 * the inertia ratio). Euler's equations (7.103) become w' = A (Jn w x w + tau / J_r); the torque
 * gain 1/J_r is held as a mantissa times an exact power of two so a large body keeps its relative
 * precision (rb_gain). Products of inertia are the off-diagonal entries of J itself
 * (J = [[Jx, J12, J13], [J12, Jy, J23], [J13, J23, Jz]]).
 *
 * Vectors, matrix-vector products, the kinematics and the normalisation are kernel/hk_rot.h's; R(q) v
 * is written here in the homogeneous form the partials need (hk_quat_rotate uses (6.166), which
 * agrees on the unit sphere only).
 * Allocation-free, bounded loops; helpers used at init take doubles, the rest hk_real.
 */
#ifndef HK_RB_UTIL_H
#define HK_RB_UTIL_H

#include "hk_math.h"
#include "hk_model.h"
#include "hk_real.h"
#include "hk_rot.h"
#include "model_util.h"

/** Norm strategies for the quaternion (parameter `norm`). */
enum {
  HK_RB_NORM_PROJECT = 1,  /**< q := q/|q| after each step, the kernel's project hook ((6.338), (14.251)) */
  HK_RB_NORM_FEEDBACK = 2  /**< + (lambda/2)(1 - q.q) q in q' ((6.336) with the (6.337) erratum) */
};

/** A gain held as m * s with s an exact power of two (relative precision for small gains). */
typedef struct hk_rb_gain {
  hk_real m, s;
} hk_rb_gain;

/** Inertia coefficients (see the file comment). */
typedef struct hk_rb_inertia {
  hk_real jn[9];    /**< J / J_r, row-major */
  hk_real a[9];     /**< (J / J_r)^-1 */
  hk_rb_gain kt;    /**< torque gain (1/J_r) / extra divisor given at init */
  double j[9];      /**< J [kg m^2] (diagnostics, energy) */
  double jr;        /**< J_r [kg m^2] */
} hk_rb_inertia;

/** The norm strategy and its feedback gain lambda/2. */
typedef struct hk_rb_norm {
  int32_t mode;
  hk_real half_lambda;
} hk_rb_norm;

/* ---- list fragments the attitude models share (hk_model.h's X-macro columns) --------------- */

/** The quaternion q0..q3 [1] as states (guard |q_i| <= 1.5). */
#define HK_RB_Q_X(X)                      \
  X(q0, "1", -1.5, 1.5, 1, 1, HK_X_OTHER) \
  X(q1, "1", -1.5, 1.5, 0, 1, HK_X_OTHER) \
  X(q2, "1", -1.5, 1.5, 0, 1, HK_X_OTHER) \
  X(q3, "1", -1.5, 1.5, 0, 1, HK_X_OTHER)
/** The quaternion q0..q3 [1] as outputs (the same ranges). */
#define HK_RB_Q_Y(X)          \
  X(q0, "1", -1.5, 1.5, 1, 1) \
  X(q1, "1", -1.5, 1.5, 0, 1) \
  X(q2, "1", -1.5, 1.5, 0, 1) \
  X(q3, "1", -1.5, 1.5, 0, 1)
/** Body rates w1..w3 [rad/s] as states (nominal 0, guard +-1000). */
#define HK_RB_W_X(X)                            \
  X(w1, "rad/s", -1000, 1000, 0, 1, HK_X_OTHER) \
  X(w2, "rad/s", -1000, 1000, 0, 1, HK_X_OTHER) \
  X(w3, "rad/s", -1000, 1000, 0, 1, HK_X_OTHER)
/** Body rates w1..w3 [rad/s] as outputs (the same ranges). */
#define HK_RB_W_Y(X)                \
  X(w1, "rad/s", -1000, 1000, 0, 1) \
  X(w2, "rad/s", -1000, 1000, 0, 1) \
  X(w3, "rad/s", -1000, 1000, 0, 1)
/** Body torques tau1..3 [N m] (inputs). */
#define HK_RB_TAU_U(X)            \
  X(tau1, "N m", -1e4, 1e4, 0, 1) \
  X(tau2, "N m", -1e4, 1e4, 0, 1) \
  X(tau3, "N m", -1e4, 1e4, 0, 1)
/** Roll, pitch, yaw outputs [rad, held in turns]. */
#define HK_RB_RPY_Y(X)                     \
  X(roll, "rad", -0.5, 0.5, 0, HK_TURN)    \
  X(pitch, "rad", -0.25, 0.25, 0, HK_TURN) \
  X(yaw, "rad", -0.5, 0.5, 0, HK_TURN)
/** Inertia parameters Jx, Jy, Jz (nominals jx, jy, jz) and the products J12, J13, J23 [kg m^2]. */
#define HK_RB_J_P(X, jx, jy, jz) \
  X(Jx, "kg m^2", 1e-6, 1e6, jx) \
  X(Jy, "kg m^2", 1e-6, 1e6, jy) \
  X(Jz, "kg m^2", 1e-6, 1e6, jz) \
  X(J12, "kg m^2", -1e6, 1e6, 0) \
  X(J13, "kg m^2", -1e6, 1e6, 0) \
  X(J23, "kg m^2", -1e6, 1e6, 0)
/** The norm strategy and the feedback gain lambda [1/s]. */
#define HK_RB_NORM_P(X) \
  X(norm, "-", 1, 2, 1) \
  X(lambda, "1/s", 0, 1e4, 100)
/** hk_rb_inertia_init's inertia arguments from a parameter struct whose list has HK_RB_J_P. */
#define HK_RB_J_ARGS(pp) (pp)->Jx, (pp)->Jy, (pp)->Jz, (pp)->J12, (pp)->J13, (pp)->J23

/** Zero the four partial-derivative blocks before a model fills its nonzero entries. */
static inline void hk_rb_zero_partials(hk_real *fx, hk_real *fu, hk_real *yx, hk_real *yu, int nx, int nu, int ny) {
  for (int i = 0; i < nx * nx; i++) fx[i] = HK_R(0);
  for (int i = 0; i < nx * nu; i++) fu[i] = HK_R(0);
  for (int i = 0; i < ny * nx; i++) yx[i] = HK_R(0);
  for (int i = 0; i < ny * nu; i++) yu[i] = HK_R(0);
}

/* ---- init ------------------------------------------------------------------------------- */

/** Store v as m * 2^-k, m in [0.5, 1) when v < 0.5 (k <= 16); refuses what the build cannot hold. */
static inline hk_status hk_rb_gain_init(hk_rb_gain *g, double v, const char *what, hk_msg *msg) {
  double s = 1.0;
  for (int i = 0; i < 16 && v * (1.0 / s) < 0.5; i++) s *= 0.5;
#if HK_SCALAR == HK_SCALAR_FIXED
  if (v / s < 0.5) {
    hk_msgf(msg, "coefficient %s = %g is below the fixed build's resolution (>= 2^-17 needed); rescale the model",
            what, v);
    return HK_EINVAL;
  }
#endif
  g->s = hk_from_double(s);
  return hk_coef_check(&g->m, v / s, what, msg);
}

/** x * g. */
static inline hk_real hk_rb_gain_mul(hk_rb_gain g, hk_real x) { return hk_mul(hk_mul(x, g.m), g.s); }

/** The inertia from Jx, Jy, Jz, J12, J13, J23 [kg m^2] (HK_RB_J_ARGS); the torque gain is 1/(J_r div).
 *  Refuses a matrix that is not positive definite or violates the triangle inequalities
 *  Jx + Jy >= Jz (and cyclic; they hold for every real body, in any axes). */
static inline hk_status hk_rb_inertia_init(hk_rb_inertia *ri, double jx, double jy, double jz, double j12,
                                           double j13, double j23, double div, hk_msg *msg) {
  const double j[6] = {jx, jy, jz, j12, j13, j23};
  double m[9] = {j[0], j[3], j[4], j[3], j[1], j[5], j[4], j[5], j[2]};
  static const char *const nm[3] = {"Jx", "Jy", "Jz"};
  for (int i = 0; i < 3; i++) {
    double o1 = j[(i + 1) % 3], o2 = j[(i + 2) % 3];
    if (o1 + o2 < j[i] * (1 - 1e-12)) {
      hk_msgf(msg, "%s = %g exceeds %s + %s = %g: no real body has this inertia (triangle inequality)", nm[i], j[i],
              nm[(i + 1) % 3], nm[(i + 2) % 3], o1 + o2);
      return HK_EINVAL;
    }
  }
  double d2 = m[0] * m[4] - m[1] * m[3];
  double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
               m[2] * (m[3] * m[7] - m[4] * m[6]);
  double jr = j[0] > j[1] ? j[0] : j[1];
  jr = jr > j[2] ? jr : j[2];
  if (!(d2 > 0) || !(det > 1e-12 * jr * jr * jr)) {
    hk_msgf(msg, "J12 = %g, J13 = %g, J23 = %g: the inertia matrix is not positive definite (det %g)", j[3], j[4],
            j[5], det);
    return HK_EINVAL;
  }
  double inv[9] = {m[4] * m[8] - m[5] * m[7], m[2] * m[7] - m[1] * m[8], m[1] * m[5] - m[2] * m[4],
                   m[5] * m[6] - m[3] * m[8], m[0] * m[8] - m[2] * m[6], m[2] * m[3] - m[0] * m[5],
                   m[3] * m[7] - m[4] * m[6], m[1] * m[6] - m[0] * m[7], m[0] * m[4] - m[1] * m[3]};
  hk_status st = HK_OK;
  for (int i = 0; i < 9 && st == HK_OK; i++) {
    ri->j[i] = m[i];
    st = hk_coef_check(&ri->jn[i], m[i] / jr, "J/J_max", msg);
    if (st == HK_OK) st = hk_coef_check(&ri->a[i], inv[i] / det * jr, "J_max J^-1", msg);
  }
  ri->jr = jr;
  if (st == HK_OK) st = hk_rb_gain_init(&ri->kt, 1.0 / (jr * div), "1/J_max", msg);
  return st;
}

/** The norm strategy from parameters (norm, lambda [1/s]); refuses a norm that is not 1 or 2
 *  (quat_kin's norm = 0, the Cayley update, needs w held over the step, which Euler's equations
 *  do not give). */
static inline hk_status hk_rb_norm_init(hk_rb_norm *n, double norm, double lambda, hk_msg *msg) {
  if (norm != 1 && norm != 2) {
    hk_msgf(msg, "norm = %g: must be 1 (projection) or 2 (feedback)", norm);
    return HK_EINVAL;
  }
  n->mode = (int32_t)norm;
  return hk_coef_check(&n->half_lambda, n->mode == HK_RB_NORM_FEEDBACK ? 0.5 * lambda : 0.0, "lambda/2", msg);
}

/* ---- vectors and quaternions -------------------------------------------------------------- */

/** o = R(q) v (sgn = +1) or R(q)^T v (sgn = -1), homogeneous form (file comment). */
static inline void hk_rb_qrot(const hk_real *q, int sgn, const hk_real *v, hk_real *o) {
  const hk_real *e = q + 1;
  hk_real ee = hk_madd(hk_madd(hk_mul(e[0], e[0]), e[1], e[1]), e[2], e[2]);
  hk_real c = hk_msub(hk_mul(q[0], q[0]), HK_R(1), ee);
  hk_real ev2 = hk_muli(hk_madd(hk_madd(hk_mul(e[0], v[0]), e[1], v[1]), e[2], v[2]), 2);
  hk_real ex[3];
  hk_vec3_cross(e, v, ex);
  hk_real eta2 = hk_muli(q[0], sgn > 0 ? 2 : -2);
  for (int i = 0; i < 3; i++) o[i] = hk_madd(hk_madd(hk_mul(c, v[i]), ev2, e[i]), eta2, ex[i]);
}

/** P = d(R(q)^T v)/dq, 3x4 row-major (v constant). */
static inline void hk_rb_qrot_t_dq(const hk_real *q, const hk_real *v, hk_real *P) {
  const hk_real *e = q + 1;
  hk_real ex[3], ev = hk_madd(hk_madd(hk_mul(e[0], v[0]), e[1], v[1]), e[2], v[2]);
  hk_vec3_cross(e, v, ex);
  hk_real eta2 = hk_muli(q[0], 2);
  for (int i = 0; i < 3; i++) {
    P[4 * i] = hk_muli(hk_msub(hk_mul(q[0], v[i]), HK_R(1), ex[i]), 2);
    for (int j = 0; j < 3; j++) {
      /* -2 e_j v_i + 2 (v_j e_i + delta_ij e.v) + 2 eta (v^x)_ij */
      hk_real t = hk_msub(hk_mul(v[j], e[i]), e[j], v[i]);
      if (i == j) t = hk_add(t, ev);
      hk_real vx = i == j ? HK_R(0) : ((j == (i + 1) % 3) ? hk_neg(v[(i + 2) % 3]) : v[(i + 1) % 3]);
      P[4 * i + 1 + j] = hk_madd(hk_muli(t, 2), eta2, vx);
    }
  }
}

/** Adds the normalising feedback (lambda/2)(1 - q.q) q to dq when the strategy is feedback. */
static inline void hk_rb_norm_fb(const hk_rb_norm *n, const hk_real *q, hk_real *dq) {
  if (n->mode != HK_RB_NORM_FEEDBACK) return;
  hk_real qq = hk_madd(hk_madd(hk_madd(hk_mul(q[0], q[0]), q[1], q[1]), q[2], q[2]), q[3], q[3]);
  hk_real g = hk_mul(n->half_lambda, hk_sub(HK_R(1), qq));
  for (int i = 0; i < 4; i++) dq[i] = hk_madd(dq[i], g, q[i]);
}

/** K = d(dq)/dq (4x4, stride ld) of the kinematics at rate w, plus the feedback term's. */
static inline void hk_rb_qkin_dq(const hk_rb_norm *n, const hk_real *q, const hk_real *w, hk_real *K, int ld) {
  hk_real h = HK_R(0.5);
  K[0] = HK_R(0);
  for (int j = 0; j < 3; j++) {
    K[1 + j] = hk_neg(hk_mul(h, w[j]));
    K[ld * (1 + j)] = hk_mul(h, w[j]);
    for (int i = 0; i < 3; i++) {
      /* eps x w = -w^x eps */
      hk_real wx = i == j ? HK_R(0) : ((j == (i + 1) % 3) ? hk_neg(w[(i + 2) % 3]) : w[(i + 1) % 3]);
      K[ld * (1 + i) + 1 + j] = hk_neg(hk_mul(h, wx));
    }
  }
  if (n->mode == HK_RB_NORM_FEEDBACK) {
    hk_real qq = hk_madd(hk_madd(hk_madd(hk_mul(q[0], q[0]), q[1], q[1]), q[2], q[2]), q[3], q[3]);
    hk_real g = hk_mul(n->half_lambda, hk_sub(HK_R(1), qq)), g2 = hk_muli(n->half_lambda, 2);
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++) {
        hk_real t = hk_neg(hk_mul(g2, hk_mul(q[i], q[j])));
        K[ld * i + j] = hk_add(K[ld * i + j], i == j ? hk_add(t, g) : t);
      }
  }
}

/** Q = d(dq)/dw (4x3, stride ld): 1/2 [[-eps^T], [eta I + eps^x]]. */
static inline void hk_rb_qkin_dw(const hk_real *q, hk_real *Q, int ld) {
  hk_real h = HK_R(0.5);
  for (int j = 0; j < 3; j++) {
    Q[j] = hk_neg(hk_mul(h, q[1 + j]));
    for (int i = 0; i < 3; i++) {
      hk_real ex = i == j ? q[0] : ((j == (i + 1) % 3) ? hk_neg(q[1 + (i + 2) % 3]) : q[1 + (i + 1) % 3]);
      Q[ld * (1 + i) + j] = hk_mul(h, ex);
    }
  }
}

/** Projection q := q/|q| ((6.338)) when the strategy is projection. */
static inline void hk_rb_project(const hk_rb_norm *n, hk_real *q) {
  if (n->mode != HK_RB_NORM_PROJECT) return;
  hk_quat_normalize(q);
}

/** Gyroscopic term g = A (Jn w x w) (the -w x J w of (7.103), scaled), and its partial
 *  G = dg/dw = A (h^x - w^x Jn), h = Jn w, when G is not NULL (3x3, stride ld). */
static inline void hk_rb_gyro(const hk_rb_inertia *ri, const hk_real *w, hk_real *g, hk_real *G, int ld) {
  hk_real h[3], c[3];
  hk_mat3_vec(ri->jn, w, h);
  hk_vec3_cross(h, w, c);
  hk_mat3_vec(ri->a, c, g);
  if (!G) return;
  hk_real B[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      /* h^x_ij - (w^x Jn)_ij, (u^x)_ij = -eps_ijk u_k */
      hk_real hx = i == j ? HK_R(0) : ((j == (i + 1) % 3) ? hk_neg(h[(i + 2) % 3]) : h[(i + 1) % 3]);
      int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
      /* (w^x Jn)_ij = w_i1' ... : row i of w^x is (-eps_i k l w_l) -> w_{i+1} Jn_{i+2,j}... */
      hk_real wxj = hk_msub(hk_mul(w[i1], ri->jn[3 * i2 + j]), w[i2], ri->jn[3 * i1 + j]);
      B[3 * i + j] = hk_sub(hx, wxj);
    }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      G[ld * i + j] =
          hk_madd(hk_madd(hk_mul(ri->a[3 * i], B[j]), ri->a[3 * i + 1], B[3 + j]), ri->a[3 * i + 2], B[6 + j]);
}

/** Kinetic energy 1/2 w.J w [J] from SI rates (double, diagnostics). */
static inline double hk_rb_kinetic(const hk_rb_inertia *ri, const double *w) {
  double e = 0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) e += 0.5 * w[i] * ri->j[3 * i + j] * w[j];
  return e;
}

/* ---- roll, pitch, yaw --------------------------------------------------------------------- */

#define HK_RB_INV_2PI HK_R(0.15915494309189535)

/** The rotation-matrix entries the ZYX angles need, homogeneous in q:
 *  r = (R11, R21, R31, R32, R33), and their gradients D (5x4) when D is not NULL. */
static inline void hk_rb_rpy_r(const hk_real *q, hk_real *r, hk_real *D) {
  hk_real a = q[0], b = q[1], c = q[2], d = q[3];
  hk_real aa = hk_mul(a, a), bb = hk_mul(b, b), cc = hk_mul(c, c), dd = hk_mul(d, d);
  r[0] = hk_sub(hk_add(aa, bb), hk_add(cc, dd));
  r[1] = hk_muli(hk_madd(hk_mul(b, c), a, d), 2);
  r[2] = hk_muli(hk_msub(hk_mul(b, d), a, c), 2);
  r[3] = hk_muli(hk_madd(hk_mul(c, d), a, b), 2);
  r[4] = hk_add(hk_sub(aa, bb), hk_sub(dd, cc));
  if (!D) return;
  const hk_real g[20] = {a, b, hk_neg(c), hk_neg(d), d, c, b, a, hk_neg(c), d, hk_neg(a), b,
                         b, a, d, c, a, hk_neg(b), hk_neg(c), d};
  for (int i = 0; i < 20; i++) D[i] = hk_muli(g[i], 2);
}

/** Roll, pitch, yaw in turns (R(q) = Rz(yaw) Ry(pitch) Rx(roll), (6.125)); pitch by atan2
 *  against the cos, so nothing is clamped; when Dy is not NULL its partials wrt q (3x4, stride ld). */
static inline void hk_rb_rpy(const hk_real *q, hk_real *y, hk_real *Dy, int ld) {
  hk_real r[5], D[20];
  hk_rb_rpy_r(q, r, Dy ? D : NULL);
  hk_real s2 = hk_madd(hk_mul(r[3], r[3]), r[4], r[4]), s = hk_sqrt(s2);
  y[0] = hk_mul(hk_atan2(r[3], r[4]), HK_RB_INV_2PI);
  y[1] = hk_mul(hk_atan2(hk_neg(r[2]), s), HK_RB_INV_2PI);
  y[2] = hk_mul(hk_atan2(r[1], r[0]), HK_RB_INV_2PI);
  if (!Dy) return;
  /* d atan2(a, b) = (b da - a db) / (a^2 + b^2) */
  hk_real n0 = s2, n1 = hk_madd(s2, r[2], r[2]), n2 = hk_madd(hk_mul(r[0], r[0]), r[1], r[1]);
  for (int j = 0; j < 4; j++) {
    hk_real d0 = hk_div(hk_msub(hk_mul(r[4], D[12 + j]), r[3], D[16 + j]), n0);
    hk_real ds = hk_div(hk_madd(hk_mul(r[3], D[12 + j]), r[4], D[16 + j]), s);
    hk_real d1 = hk_div(hk_madd(hk_mul(hk_neg(s), D[8 + j]), r[2], ds), n1);
    hk_real d2 = hk_div(hk_msub(hk_mul(r[0], D[4 + j]), r[1], D[j]), n2);
    Dy[j] = hk_mul(d0, HK_RB_INV_2PI);
    Dy[ld + j] = hk_mul(d1, HK_RB_INV_2PI);
    Dy[2 * ld + j] = hk_mul(d2, HK_RB_INV_2PI);
  }
}

#endif
