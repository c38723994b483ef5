/* rigid_body6.h - 6-DOF rigid body (Newton-Euler) with body-frame force and torque inputs and
 * IMU-like outputs.
 *
 * Book §7.3, eqs (7.41)-(7.42), (7.93), (7.103), kinematics (6.326):
 *   p' = v,   m v' = R(q) F + m g_ref,   J w' = -w x J w + tau,   q' = 1/2 q (x) (0, w),
 * about the centre of mass; p position and v velocity of the centre of mass in the (inertial)
 * reference frame, z up: g_ref = (0, 0, -g); q body -> reference (v_ref = R(q) v_body, scalar first);
 * w = omega_ib^b body rate in body axes; F, tau the applied (non-gravitational) force and torque in
 * body axes. (With v in the reference frame the translational part is linear, the free-fall
 * closed form p0 + v0 t + g_ref t^2/2 holds exactly, and no m w x v term appears.)
 * States: p1..p3 [m] (reference), v1..v3 [m/s] (reference), q0..q3 [1], w1..w3 [rad/s] (body).
 * Inputs: F1..F3 [N] (body), tau1..3 [N m] (body).
 * Outputs (IMU-like first): w1..w3 [rad/s] (body, gyro), f1..f3 [m/s^2] specific force in body axes
 * f = R(q)^T (v' - g_ref) = F/m (accelerometer: a body at rest on a support reads -R^T g_ref), then
 * q0..q3, p1..p3 [m], v1..v3 [m/s]. f feeds through from F.
 * Parameters: m [kg], J (Jx, Jy, Jz, J12, J13, J23 as in rigid_body.h), g [m/s^2], norm, lambda.
 * Scaling (fixed point): SI states; envelope |p| <= 1e4 m, |v| <= 1e3 m/s, |w| <= 50 rad/s,
 * |F|/m <= 1e3 m/s^2, |tau|/J_max <= 1e3 rad/s^2; guard ranges |p| <= 3e4 m, |v| <= 1e4 m/s,
 * |q_i| <= 1.5, |w| <= 1000 rad/s; the fixed-point resolution remarks of rigid_body.h apply
 * (slow rotation), and positions resolve 1.5e-5 m. Refused: as rigid_body.h, plus 1/m beyond the build.
 * Energy: E = m v.v/2 + w.J w/2 + m g p3 [J]; dE/dt = v.(R(q) F) + w.tau.
 * Analytic partials. Method: RK4, h <= 0.1/|w|max.
 */
#ifndef HK_RIGID_BODY6_H
#define HK_RIGID_BODY6_H

#include "attitude/rb_util.h"
#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_rigid_body6 {
  hk_rb_inertia in;
  hk_rb_norm norm;
  hk_rb_gain kf;   /**< 1/m */
  hk_real g;       /**< g [m/s^2] */
  double m, gd;    /**< m [kg], g (energy) */
} hk_rigid_body6;

/* The variables, once (hk_model.h): position, velocity (reference), quaternion, body rates; the
 * body force and torque; the IMU-like outputs first; mass, inertia, g, norm strategy. */
#define HK_RIGID_BODY6_X(X)                 \
  X(p1, "m", -3e4, 3e4, 0, 1, HK_X_OTHER)   \
  X(p2, "m", -3e4, 3e4, 0, 1, HK_X_OTHER)   \
  X(p3, "m", -3e4, 3e4, 0, 1, HK_X_OTHER)   \
  X(v1, "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER) \
  X(v2, "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER) \
  X(v3, "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER) \
  HK_RB_Q_X(X)                              \
  HK_RB_W_X(X)
#define HK_RIGID_BODY6_U(X)   \
  X(F1, "N", -1e4, 1e4, 0, 1) \
  X(F2, "N", -1e4, 1e4, 0, 1) \
  X(F3, "N", -1e4, 1e4, 0, 1) \
  HK_RB_TAU_U(X)
#define HK_RIGID_BODY6_Y(X)       \
  HK_RB_W_Y(X)                    \
  X(f1, "m/s^2", -1e4, 1e4, 0, 1) \
  X(f2, "m/s^2", -1e4, 1e4, 0, 1) \
  X(f3, "m/s^2", -1e4, 1e4, 0, 1) \
  HK_RB_Q_Y(X)                    \
  X(p1, "m", -3e4, 3e4, 0, 1)     \
  X(p2, "m", -3e4, 3e4, 0, 1)     \
  X(p3, "m", -3e4, 3e4, 0, 1)     \
  X(v1, "m/s", -1e4, 1e4, 0, 1)   \
  X(v2, "m/s", -1e4, 1e4, 0, 1)   \
  X(v3, "m/s", -1e4, 1e4, 0, 1)
#define HK_RIGID_BODY6_P(X)   \
  X(m, "kg", 1e-6, 1e6, 1)    \
  HK_RB_J_P(X, 1, 2, 3)       \
  X(g, "m/s^2", 0, 100, 9.81) \
  HK_RB_NORM_P(X)
#define HK_RIGID_BODY6_D(X)
HK_MODEL_DECLARE(rigid_body6, HK_RIGID_BODY6);

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_rigid_body6_y(const hk_rigid_body6 *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *y) {
  (void)d;
  for (int i = 0; i < 3; i++) y[i] = x[10 + i];
  for (int i = 0; i < 3; i++) y[3 + i] = hk_rb_gain_mul(p->kf, u[i]);
  for (int i = 0; i < 4; i++) y[6 + i] = x[6 + i];
  for (int i = 0; i < 6; i++) y[10 + i] = x[i];
}

/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_rigid_body6_dx(const hk_rigid_body6 *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *dx) {
  (void)d;
  hk_real a[3], ra[3], g[3], ut[3], at[3];
  for (int i = 0; i < 3; i++) dx[i] = x[3 + i];
  for (int i = 0; i < 3; i++) a[i] = hk_rb_gain_mul(p->kf, u[i]);
  hk_rb_qrot(x + 6, 1, a, ra);
  dx[3] = ra[0], dx[4] = ra[1], dx[5] = hk_sub(ra[2], p->g);
  hk_quat_kin(x + 6, x + 10, dx + 6);
  hk_rb_norm_fb(&p->norm, x + 6, dx + 6);
  hk_rb_gyro(&p->in, x + 10, g, NULL, 0);
  for (int i = 0; i < 3; i++) ut[i] = hk_rb_gain_mul(p->in.kt, u[3 + i]);
  hk_mat3_vec(p->in.a, ut, at);
  for (int i = 0; i < 3; i++) dx[10 + i] = hk_add(g[i], at[i]);
}

#endif
