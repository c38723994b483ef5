/* inertia.h - rigid rotating body with viscous friction, driven by a torque.
 *
 * Book §3.2.2, eq (3.1): J dw/dt = T - B w.
 * State w [rad/s]; input T [N m]; output w. Stored energy J w^2/2.
 */
#ifndef HK_INERTIA_H
#define HK_INERTIA_H

#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_inertia {
  hk_real inv_j, b_j;
  double j;
} hk_inertia;

/* The variables, once (hk_model.h). */
#define HK_INERTIA_X(X) X(w, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)
#define HK_INERTIA_U(X) X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_INERTIA_Y(X) X(w, "rad/s", -1e4, 1e4, 0, 1)
#define HK_INERTIA_P(X)            \
  X(J, "kg m^2", 1e-12, 1e6, 1e-3) \
  X(B, "N m s/rad", 0, 1e6, 1e-3)
#define HK_INERTIA_D(X)
HK_MODEL_DECLARE(inertia, HK_INERTIA);

/** Derivative; u = (T). */
static inline void hk_inertia_derivs(const hk_inertia *p, const hk_real *x, const hk_real *u, hk_real *dx) {
  dx[0] = hk_sub(hk_mul(p->inv_j, u[0]), hk_mul(p->b_j, x[0]));
}


/** Outputs, uniform signature (hilkit compose). */
static inline void hk_inertia_y(const hk_inertia *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)p, (void)x, (void)d, (void)u;
  y[0] = x[0];
}
/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_inertia_dx(const hk_inertia *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)p, (void)x, (void)d, (void)u;
  hk_inertia_derivs(p, x, u, dx);
}

#endif
