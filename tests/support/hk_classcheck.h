/* hk_classcheck.h - the self-checks every registered model class passes (models.def), each
 * returning a verdict and a message instead of asserting, so that a test can also show them
 * rejecting a class built to be inconsistent.
 *   hk_cc_tables       the counts against the tables: n named entries then the end marker
 *                      (HK_MODEL_TABLES), names unique per kind, min <= nominal <= max, scale > 0,
 *                      a section that cites the book by section, no catalogue item numbers
 *   hk_cc_params       every parameter refused just below its min and just above its max, with
 *                      a message naming it; the nominal set accepted
 *   hk_cc_feedthrough  an output whose mask bit for input k is clear does not move when input k
 *                      moves (the masks may claim more than there is, never less)
 *   hk_cc_partials     analytic partials against central differences (double build)
 * Instances live in caller storage; nothing allocates.
 */
#ifndef HK_CLASSCHECK_H
#define HK_CLASSCHECK_H

#include "hk_model.h"

/** A class at an operating point: its instance (initialised), states, discrete states, inputs. */
typedef struct hk_cc_point {
  const hk_model_class *cls;
  const void *inst;
  hk_real x[HK_MODEL_MAX_STATES];
  int32_t d[HK_MODEL_MAX_STATES];
  hk_real u[HK_MODEL_MAX_INPUTS];
} hk_cc_point;

/** Counts against tables; 0 when consistent, else 1 with the reason in msg. */
int hk_cc_tables(const hk_model_class *cls, hk_msg *msg);

/** Range refusal at both ends of every parameter; 0 when it holds. */
int hk_cc_params(const hk_model_class *cls, hk_msg *msg);

/** Initialise pt for cls in storage inst (HK_MAX_INST_BYTES) at nominal parameters, the start
 *  state (start(), else the states' nominal values) and nominal inputs; set_step(h) when the class
 *  has one. Returns the init status (HK_OK, or the build's refusal with msg). */
hk_status hk_cc_point_init(hk_cc_point *pt, const hk_model_class *cls, void *inst, double h, hk_msg *msg);

/** Feedthrough masks against the outputs' response to each input; 0 when they hold. */
int hk_cc_feedthrough(const hk_cc_point *pt, hk_msg *msg);

/** Analytic partials against central differences at pt (relative tol); 0 when they agree or the
 *  class has none; always 0 outside the double build. */
int hk_cc_partials(const hk_cc_point *pt, double tol, hk_msg *msg);

#endif
