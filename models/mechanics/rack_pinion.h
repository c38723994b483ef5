/* rack_pinion.h - ideal rotation-to-translation transmission (wheel, rack and pinion, pulley):
 * a two-port without state.
 *
 * Book §3.2.5, eqs (3.14)-(3.15): v = r w (3.14), F = T_L/r (3.15), so
 * w T_L = v F: the transmission stores and dissipates nothing.
 * Causality as for the gear (mechanics/gear.h): it takes the shaft speed and the force the
 * translating side applies, and returns the velocity and the torque back on the shaft:
 *   inputs  w [rad/s] (shaft speed), F [N] (force of the translating part on the rack, e.g.
 *           a translational spring's force);
 *   outputs v = r w [m/s], T = r F [N m] (the load torque on the shaft: feed it to T_L).
 * A rigid wheel between a shaft and a mass merges them into J_m + m r^2 (3.18); the test drives
 * the transmission through a stiff, damped translational coupling and recovers the
 * acceleration T/(J_m + m r^2).
 * Parameter: r [m], 1e-5 <= r <= 1e3. Fixed point: r is an hk_scoef; |r w| and |r F| within
 *   the +-1e4 of the ports.
 */
#ifndef HK_RACK_PINION_H
#define HK_RACK_PINION_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficient derived at init. */
typedef struct hk_rack_pinion {
  hk_scoef r;
} hk_rack_pinion;

/* The variables, once (hk_model.h). */
#define HK_RACK_PINION_X(X)
#define HK_RACK_PINION_U(X)      \
  X(w, "rad/s", -1e4, 1e4, 0, 1) \
  X(F, "N", -1e4, 1e4, 0, 1)
#define HK_RACK_PINION_Y(X)    \
  X(v, "m/s", -1e4, 1e4, 0, 1) \
  X(T, "N m", -1e4, 1e4, 0, 1)
#define HK_RACK_PINION_P(X) X(r, "m", 1e-5, 1e3, 0.05)
#define HK_RACK_PINION_D(X)
HK_MODEL_DECLARE(rack_pinion, HK_RACK_PINION);

/** Outputs, uniform signature (hilkit compose): u = (w, F), y = (v, T). */
static inline void hk_rack_pinion_y(const hk_rack_pinion *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *y) {
  (void)x, (void)d;
  y[0] = hk_scoef_mul(p->r, u[0]);
  y[1] = hk_scoef_mul(p->r, u[1]);
}

#endif
