/* elastic_shaft.h - torsional spring and damper between two rotating bodies.
 *
 * Book §3.5.2, eqs (3.100)-(3.101) and (1.132)-(1.134): the deflection
 * dtheta = theta_a - theta_b is the state, so nothing grows without bound:
 *   d(dtheta)/dt = w_a - w_b,    T = K_s dtheta + D_s (w_a - w_b).
 * State dtheta [rad]; inputs w_a, w_b [rad/s]; output T [N m], the torque the shaft applies
 * to body b (and the reaction on body a). T feeds through from both inputs (the damper).
 * Stored energy K_s dtheta^2/2.
 */
#ifndef HK_ELASTIC_SHAFT_H
#define HK_ELASTIC_SHAFT_H

#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_elastic_shaft {
  hk_real k, d;
  double k_si;
} hk_elastic_shaft;

/* The variables, once (hk_model.h). */
#define HK_ELASTIC_SHAFT_X(X) X(dtheta, "rad", -1e4, 1e4, 0, 1, HK_X_OTHER)
#define HK_ELASTIC_SHAFT_U(X)      \
  X(w_a, "rad/s", -1e4, 1e4, 0, 1) \
  X(w_b, "rad/s", -1e4, 1e4, 0, 1)
#define HK_ELASTIC_SHAFT_Y(X) X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_ELASTIC_SHAFT_P(X)       \
  X(K_s, "N m/rad", 0, 1e9, 50)     \
  X(D_s, "N m s/rad", 0, 1e9, 0.01)
#define HK_ELASTIC_SHAFT_D(X)
HK_MODEL_DECLARE(elastic_shaft, HK_ELASTIC_SHAFT);

/** Output torque; u = (w_a, w_b). */
static inline hk_real hk_elastic_shaft_torque(const hk_elastic_shaft *p, const hk_real *x, const hk_real *u) {
  return hk_add(hk_mul(p->k, x[0]), hk_mul(p->d, hk_sub(u[0], u[1])));
}
/** Derivative of the deflection. */
static inline void hk_elastic_shaft_derivs(const hk_real *u, hk_real *dx) { dx[0] = hk_sub(u[0], u[1]); }


/** Outputs, uniform signature (hilkit compose). */
static inline void hk_elastic_shaft_y(const hk_elastic_shaft *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)p, (void)x, (void)d, (void)u;
  y[0] = hk_elastic_shaft_torque(p, x, u);
}
/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_elastic_shaft_dx(const hk_elastic_shaft *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)p, (void)x, (void)d, (void)u;
  hk_elastic_shaft_derivs(u, dx);
}

#endif
