/* hyd_act_util.h - what the volume and actuator models (chamber H8, hyd_motor H9, cylinder H10)
 * share: the port bases of pressure and flow signals and the pressure-floor clamp.
 *
 * Ports: a pressure signal is "Pa" with base HK_HACT_P_BASE (1 per-unit = 100 bar) and a flow
 * signal is "m3/s" with base HK_HACT_Q_BASE (1 per-unit = 1e-4 m^3/s = 6 L/min), so that the
 * Q15.16 build resolves 0.15 mbar and 1.5e-9 m^3/s and holds 3.3e4 bar and 3.3 m^3/s. These
 * are local definitions (models/hydraulics/hyd_util.h belongs to the orifice/valve models):
 * connected signals must share unit and scale, so the two must agree when valves are wired to
 * these models (the kernel refuses a mismatch at connect time).
 *
 * Internal pressure states are per-unit of the supply pressure p_s (catalogue §0.3), declared
 * through xscale. Cavitation and air release are not modelled (the book has neither, catalogue
 * H8 hazards): after each accepted step a pressure below the declared floor p_floor is clamped to
 * it, the clamp is counted in a discrete state, and the fluid volume the clamp adds,
 * V_i (p_floor - p_i) / beta, is accumulated in a state V_add (SI m^3 at the reference density;
 * times rho it is the mass the clamp added) so mass-conservation checks can include it.
 */
#ifndef HK_HYD_ACT_UTIL_H
#define HK_HYD_ACT_UTIL_H

#include "hk_real.h"

/** SI value of 1.0 per-unit of a pressure port [Pa]. */
#define HK_HACT_P_BASE 1e7
/** SI value of 1.0 per-unit of a flow port [m^3/s]. */
#define HK_HACT_Q_BASE 1e-4

/** Clamp one per-unit pressure at the floor (update only): the added volume w*(floor - p), w the
 *  chamber's volume in units of the V_add base, goes into *vadd, and the clamp is counted. */
static inline void hk_hact_clamp(hk_real *p, hk_real floor, hk_real w, hk_real *vadd, int32_t *count) {
  if (hk_lt(*p, floor)) {
    *vadd = hk_madd(*vadd, w, hk_sub(floor, *p));
    *p = floor;
    if (*count < INT32_MAX) (*count)++;
  }
}

#endif
