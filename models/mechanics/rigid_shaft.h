/* rigid_shaft.h - rigid rotating shaft with viscous friction, drive and load torque, and its
 * angle held wrapped.
 *
 * Book §3.2.2, eqs (3.1)-(3.3): J dw/dt = T - T_L - B w, dtheta/dt = w.
 *   P_m = T w is the power the drive delivers (3.2), P_L = T_L w the power into the load (3.3).
 * States: w [rad/s] (range +-1e4, base 1); theta [turns, scale HK_TURN = 2 pi rad, unit "rad"]
 *   in [-0.5, 0.5) after each step, the whole turns in the discrete state d[0] "theta_rev"
 *   (an absolute angle that grows without bound would overflow Q15.16
 *   and lose float resolution; the wrap in update subtracts exactly one turn).
 *   Total angle: hk_turns_to_rad(theta, rev).
 * Inputs: T, T_L [N m] (drive torque, load torque on the shaft; SI, scale 1).
 * Outputs: w [rad/s]; theta [rad, scale HK_TURN] (the wrapped angle). No feedthrough.
 * Parameters: J [kg m^2] > 0, B [N m s/rad] >= 0. Stored energy J w^2/2.
 * Fixed point: 1/J and B/J are stored as hk_scoef (16 significant bits); 1/J <= 3e4 (J >= 3.3e-5
 *   kg m^2), else init refuses naming 1/J. dw/dt = (T - T_L)/J must stay below 3e4 rad/s^2 in
 *   the envelope. One wrap per step: |w| < pi/h rad/s.
 * Composition: the load of a servo chain (dc_motor -> gear -> elastic_shaft -> rigid_shaft), a
 *   friction torque (LuGre) into T_L. Not stiff: any explicit method (rk4), h << J/B.
 */
#ifndef HK_RIGID_SHAFT_H
#define HK_RIGID_SHAFT_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficients derived at init. */
typedef struct hk_rigid_shaft {
  hk_scoef inv_j, b_j, turn; /* 1/J, B/J, 1/(2 pi) */
  double j;                  /* SI, for the energy */
} hk_rigid_shaft;

/* The variables, once (hk_model.h). */
#define HK_RIGID_SHAFT_X(X)                                                          \
  X(w, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                           \
  /* one turn of headroom: the wrap runs after the step, the guard after the wrap */ \
  X(theta, "rad", -1, 1, 0, HK_TURN, HK_X_POS)
#define HK_RIGID_SHAFT_U(X)      \
  X(T, "N m", -1e4, 1e4, 0, 1)   \
  X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_RIGID_SHAFT_Y(X)              \
  X(w, "rad/s", -1e4, 1e4, 0, 1)         \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_RIGID_SHAFT_P(X)        \
  X(J, "kg m^2", 1e-12, 1e6, 1e-3) \
  X(B, "N m s/rad", 0, 1e6, 1e-3)
#define HK_RIGID_SHAFT_D(X) X(theta_rev)
HK_MODEL_DECLARE(rigid_shaft, HK_RIGID_SHAFT);

/** Outputs, uniform signature (hilkit compose): w, theta. */
static inline void hk_rigid_shaft_y(const hk_rigid_shaft *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *y) {
  (void)p, (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
}
/** Derivatives, uniform signature (hilkit compose); u = (T, T_L). */
static inline void hk_rigid_shaft_dx(const hk_rigid_shaft *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *dx) {
  (void)d;
  dx[0] = hk_sub(hk_scoef_mul(p->inv_j, hk_sub(u[0], u[1])), hk_scoef_mul(p->b_j, x[0]));
  dx[1] = hk_scoef_mul(p->turn, x[0]);
}

#endif
