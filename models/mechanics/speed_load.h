/* speed_load.h - a load torque that depends on the shaft speed: viscous (linear) and fan or
 * pump (quadratic) loads.
 *
 * Book §3.2.6, torque characteristics: T_L = T_L(w_m), here
 *   T_L = k_1 w + k_2 w |w|,
 * with k_1 >= 0 a linear (viscous) load and k_2 >= 0 a quadratic one (a fan, a centrifugal
 * pump, air drag: power grows as w^3). Sign convention: T_L is the torque the load takes from
 * the shaft, positive when it opposes a positive speed; connect it to a motor's or inertia's
 * load-torque input (dc_motor T_L, rigid_shaft T_L). It is odd in w, so the load brakes in both
 * directions. Stability of a motor on it, (3.20)-(3.21): the linearisation constant
 *   k = dT/dw - dT_L/dw = dT/dw - (k_1 + 2 k_2 |w|)
 * must be <= 0; a rising load characteristic makes it more negative.
 * Input w [rad/s]; output T_L [N m], which feeds through from w; no state. Partials:
 * dT_L/dw = k_1 + 2 k_2 |w|. Fixed point: k_1 and k_2 are hk_scoef (16 significant bits), and
 * T_L is formed as (k_2 |w|) w so that no intermediate exceeds |T_L| for |w| >= 1.
 */
#ifndef HK_SPEED_LOAD_H
#define HK_SPEED_LOAD_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficients derived at init. */
typedef struct hk_speed_load {
  hk_scoef k1, k2;
} hk_speed_load;

/* The variables, once (hk_model.h). */
#define HK_SPEED_LOAD_X(X)
#define HK_SPEED_LOAD_U(X) X(w, "rad/s", -1e4, 1e4, 0, 1)
#define HK_SPEED_LOAD_Y(X) X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_SPEED_LOAD_P(X)                   \
  X(k_1, "N m s/rad", 0, 1e4, 1e-3)          \
  X(k_2, "N m s^2/rad^2", 0, 1e4, 1e-4)
#define HK_SPEED_LOAD_D(X)
HK_MODEL_DECLARE(speed_load, HK_SPEED_LOAD);

/** Output T_L = k_1 w + k_2 w |w|, uniform signature (hilkit compose); u = (w). */
static inline void hk_speed_load_y(const hk_speed_load *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *y) {
  (void)x, (void)d;
  y[0] = hk_add(hk_scoef_mul(p->k1, u[0]), hk_mul(hk_scoef_mul(p->k2, hk_abs(u[0])), u[0]));
}

#endif
