/* hyd_act_util.h - what the volume and actuator models (chamber, hyd_motor, cylinder)
 * share: the port bases of pressure and flow signals and the pressure-floor clamp.
 *
 * Ports: the library's hydraulic port scales of hyd_util.h (pressure "Pa" in bar, flow "m^3/s"
 * in L/min), so these models connect to the orifices, valves and lines.
 *
 * Internal pressure states are per-unit of the supply pressure p_s (the per-unit convention of hk_model.h), declared
 * through xscale. Cavitation and air release are not modelled (the book has
 * neither): after each accepted step a pressure below the declared floor p_floor is clamped to
 * it, the clamp is counted in a discrete state, and the fluid volume the clamp adds,
 * V_i (p_floor - p_i) / beta, is accumulated in a state V_add (SI m^3 at the reference density;
 * times rho it is the mass the clamp added) so mass-conservation checks can include it.
 */
#ifndef HK_HYD_ACT_UTIL_H
#define HK_HYD_ACT_UTIL_H

#include "hk_model.h"
#include "hk_real.h"
#include "hydraulics/hyd_util.h"

/** SI value of 1.0 per-unit of a pressure port [Pa] (1 bar). */
#define HK_HACT_P_BASE HK_HYD_P_SCALE
/** SI value of 1.0 per-unit of a flow port [m^3/s] (1 L/min). */
#define HK_HACT_Q_BASE HK_HYD_Q_SCALE

/* List entries (hk_model.h X-macro lists; X is the list's column macro), shared by the models here. */
/** A pressure state (per-unit p_s through xscale) with its nominal value. */
#define HK_HACT_X_P(X, name, nom) X(name, "Pa", -2, 20, nom, 1, HK_X_OTHER)
/** The clamp-added fluid state (base from xscale). */
#define HK_HACT_X_VADD(X) X(V_add, "m3", 0, 3e4, 0, 1, HK_X_OTHER)
/** A flow input port. */
#define HK_HACT_U_Q(X, name) X(name, "m^3/s", -32767, 32767, 0, HK_HACT_Q_BASE)
/** A pressure output port (nominal in bar). */
#define HK_HACT_Y_P(X, name, nom) X(name, "Pa", -1e4, 1e4, nom, HK_HACT_P_BASE)
/** The parameters every model here shares (bulk modulus, supply pressure, floor). */
#define HK_HACT_P_BETA(X) X(beta, "Pa", 1e6, 1e11, 1e9)
#define HK_HACT_P_PS(X) X(p_s, "Pa", 1e5, 1e9, 1e7)
#define HK_HACT_P_FLOOR(X) X(p_floor, "Pa", -1e8, 1e9, 0)

/** Refuse a floor at or above the supply pressure (init). */
static inline hk_status hk_hact_check_floor(double p_floor, double p_s, hk_msg *msg) {
  if (p_floor < p_s) return HK_OK;
  hk_msgf(msg, "p_floor = %g Pa must be below p_s = %g Pa", p_floor, p_s);
  return HK_EINVAL;
}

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
