/* mass_spring_damper.h - mass on a linear spring and damper, driven by a force.
 *
 * Book §2.3.4 (Example: Mass-spring-damper), m x'' + c x' + k x = F.
 * States x [m] (position), v [m/s] (velocity); input F [N]; outputs x, v.
 * Stored energy k x^2/2 + m v^2/2. Per-unit bases are 1 m, 1 m/s, 1 N: keep |x|, |v| and the
 * coefficients k/m, c/m, 1/m below about 3e4 for the Q15.16 build (init refuses otherwise).
 */
#ifndef HK_MASS_SPRING_DAMPER_H
#define HK_MASS_SPRING_DAMPER_H

#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_msd {
  hk_real k_m, c_m, inv_m; /* k/m, c/m, 1/m */
  double m, k;             /* SI, for the energy */
} hk_msd;

/* The variables, once (hk_model.h). The class is hk_msd_class, its .name "mass_spring_damper". */
#define HK_MSD_X(X)                      \
  X(x, "m", -1e4, 1e4, 0, 1, HK_X_POS)   \
  X(v, "m/s", -1e4, 1e4, 0, 1, HK_X_VEL)
#define HK_MSD_U(X) X(F, "N", -1e4, 1e4, 0, 1)
#define HK_MSD_Y(X)            \
  X(x, "m", -1e4, 1e4, 0, 1)   \
  X(v, "m/s", -1e4, 1e4, 0, 1)
#define HK_MSD_P(X)          \
  X(m, "kg", 1e-6, 1e6, 1.0) \
  X(k, "N/m", 0, 1e9, 4.0)   \
  X(c, "N s/m", 0, 1e9, 0.4)
#define HK_MSD_D(X)
HK_MODEL_DECLARE(msd, HK_MSD);

/** Derivatives (inline so composed plants pay no call). */
static inline void hk_msd_derivs(const hk_msd *p, const hk_real *x, const hk_real *u, hk_real *dx) {
  dx[0] = x[1];
  dx[1] = hk_sub(hk_sub(hk_mul(p->inv_m, u[0]), hk_mul(p->k_m, x[0])), hk_mul(p->c_m, x[1]));
}


/** Outputs, uniform signature (hilkit compose). */
static inline void hk_msd_y(const hk_msd *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)p, (void)x, (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[1];
}
/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_msd_dx(const hk_msd *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)p, (void)x, (void)d, (void)u;
  hk_msd_derivs(p, x, u, dx);
}

#endif
