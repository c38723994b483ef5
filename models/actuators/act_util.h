/* act_util.h - helpers the per-unit actuator and gear models share (models/actuators,
 * models/backlash). Init-time setup plus one inline operation on the step path; nothing here
 * allocates.
 */
#ifndef HK_ACT_UTIL_H
#define HK_ACT_UTIL_H

#include <stdbool.h>

#include "hk_model.h"
#include "hk_real.h"
#include "model_util.h"

/** A per-unit -> SI output gain that keeps its precision in the fixed build: a gain below 1
 *  (e.g. a gap base of 0.01 m, 655 LSB in Q15.16) is applied as a division by its inverse,
 *  which Q15.16 holds to a relative 1.5e-7, so the output is exact to one LSB. */
typedef struct hk_pu_gain {
  hk_real c;   /**< the gain, or its inverse when div */
  hk_real lin; /**< the gain itself (partials) */
  bool div;    /**< apply as x / c */
} hk_pu_gain;

/** Set up a gain g != 0, refusing (naming what) one the build cannot hold. */
static inline hk_status hk_pu_gain_init(hk_pu_gain *o, double g, const char *what, hk_msg *msg) {
  o->div = g < 1.0 && g > -1.0;
  o->lin = hk_from_double(g);
  return hk_coef_check(&o->c, o->div ? 1.0 / g : g, what, msg);
}

/** SI value g * x of a per-unit value x. */
static inline hk_real hk_pu_gain_apply(hk_pu_gain o, hk_real x) {
  return o.div ? hk_div(x, o.c) : hk_mul(o.c, x);
}

#endif
