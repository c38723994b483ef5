/* backlash_util.h - the deadzone gear spring shared by backlash_gear and
 * two_motor_backlash.
 *
 * Book (3.119)/(3.128), with an optional non-sticky damper:
 *   T = max(0, K(phi - delta) + D phidot)   for phi > delta,
 *   T = 0                                   for |phi| <= delta,
 *   T = min(0, K(phi + delta) + D phidot)   for phi < -delta.
 * D = 0 is the book's gear. The max/min keeps a separating gear from pulling (a plain +D phidot
 * would). The deflection is per-unit, phi = phi_b phi*, with phi_b = delta + T_r/K: the
 * deflection at the rated torque T_r, so phi* is 1 at rated torque and delta* = delta/phi_b < 1
 * whatever K and delta are (a stiff gear does not lose resolution in Q15.16).
 * No mode is needed: with D = 0 the torque is continuous in phi (a kink at +-delta, so a
 * fixed-step method is O(h) accurate only near impacts; resolve w_g h <~ 0.1).
 */
#ifndef HK_BACKLASH_UTIL_H
#define HK_BACKLASH_UTIL_H

#include "hk_model.h"
#include "hk_real.h"

/** Coefficients of one deadzone spring (per-unit deflection, SI torque). */
typedef struct hk_bl_spring {
  hk_real kb; /**< K phi_b [N m per unit deflection] */
  hk_real dl; /**< delta/phi_b, in [0, 1) */
  hk_real dm; /**< D [N m s/rad] */
} hk_bl_spring;

/** Gear torque on the motor side [N m]; phi per-unit, wrel = phidot [rad/s]. */
static inline hk_real hk_bl_torque(const hk_bl_spring *g, hk_real phi, hk_real wrel) {
  if (hk_gt(phi, g->dl)) return hk_max(HK_R(0), hk_madd(hk_mul(g->dm, wrel), g->kb, hk_sub(phi, g->dl)));
  if (hk_lt(phi, hk_neg(g->dl))) return hk_min(HK_R(0), hk_madd(hk_mul(g->dm, wrel), g->kb, hk_add(phi, g->dl)));
  return HK_R(0);
}

/** Partials of hk_bl_torque on the same branch: dT/dphi* (t_phi) and dT/dwrel (t_w). */
static inline void hk_bl_torque_partials(const hk_bl_spring *g, hk_real phi, hk_real wrel, hk_real *t_phi,
                                         hk_real *t_w) {
  hk_real t = hk_bl_torque(g, phi, wrel);
  int active = !hk_eq(t, HK_R(0));
  *t_phi = active ? g->kb : HK_R(0);
  *t_w = active ? g->dm : HK_R(0);
}

/** Set up a spring from SI K, delta, D and the rated torque T_r; phi_b gets the base [rad]. */
hk_status hk_bl_spring_init(hk_bl_spring *g, double k, double delta, double d, double t_r, double *phi_b,
                            hk_msg *msg);

/** Stored spring energy V_g = K(|phi| - delta)^2/2 outside the zone [J]; phi in rad. */
static inline double hk_bl_energy(double k, double delta, double phi) {
  double e = (phi < 0 ? -phi : phi) - delta;
  return e > 0 ? 0.5 * k * e * e : 0.0;
}

#endif
