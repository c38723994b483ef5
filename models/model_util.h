/* model_util.h - small helpers the model files share (init time only). */
#ifndef HK_MODEL_UTIL_H
#define HK_MODEL_UTIL_H

#include <math.h>

#include "hk_model.h"
#include "hk_real.h"

/** Store a derived coefficient, refusing one the scalar build cannot hold (names it). */
static inline hk_status hk_coef_check(hk_real *out, double v, const char *what, hk_msg *msg) {
  double lim = hk_to_double(HK_REAL_MAX) * 0.999;
  if (!(v == v) || v > lim || v < -lim) {
    hk_msgf(msg, "coefficient %s = %g does not fit the %s build (|value| <= %g); rescale the model", what, v,
            HK_SCALAR_NAME, lim);
    return HK_EINVAL;
  }
  *out = hk_from_double(v);
  return HK_OK;
}

/* ---- init-time double helpers (the fixed build links no libm: tests/kernel/no_libm.cmake) --- */

/** Smaller of two doubles (init time). */
static inline double hk_dmin(double a, double b) { return a < b ? a : b; }

/** Square root of a double at init time: libm's in the floating builds; in the fixed build
 *  Newton's iteration from a power-of-4 scaling (within 1 ulp; bounded loops), since no libm
 *  is linked there. */
static inline double hk_dsqrt(double v) {
#if HK_SCALAR == HK_SCALAR_FIXED
  if (!(v > 0) || v > 1.7e308) return v == 0 ? 0.0 : (v > 0 ? v : (v - v) / (v - v));
  double x = v, sc = 1.0;
  for (int i = 0; i < 600 && x >= 4.0; i++) x *= 0.25, sc *= 2.0;
  for (int i = 0; i < 600 && x < 1.0; i++) x *= 4.0, sc *= 0.5;
  double r = 1.5; /* sqrt of [1, 4) is in [1, 2) */
  for (int i = 0; i < 6; i++) r = 0.5 * (r + x / r);
  return r * sc;
#else
  return sqrt(v);
#endif
}

/** The power of two nearest sqrt(k) in the log sense, k > 0 (init time, no libm): an exact
 *  scaling factor that splits a coefficient k into two halves that both fit. */
static inline double hk_dpow2_sqrt(double k) {
  double p = 1.0;
  for (int i = 0; i < 600 && p * p * 2.0 < k; i++) p *= 2.0;
  for (int i = 0; i < 600 && p * p > k * 2.0; i++) p *= 0.5;
  return p;
}

/* ---- wrapped angles ---------------------------------------------------------------------- */

/** Angle states are kept in turns (scale 2*pi rad) within [-0.5, 0.5), with the whole turns in
 *  an integer discrete state: subtracting one turn is exact in every build, so nothing grows
 *  without bound and no resolution is lost as a shaft keeps turning. Call from the model's
 *  update (once per accepted step); one wrap per step covers |speed| < 0.5/h turns/s. The turn
 *  count saturates at +-INT32_MAX (and counts the saturation). */
static inline void hk_wrap_turns(hk_real *theta, int32_t *rev) {
  if (hk_ge(*theta, HK_R(0.5))) {
    *theta = hk_sub(*theta, HK_R(1));
    if (*rev < INT32_MAX) (*rev)++;
    else hk_num_counters.saturations++;
  } else if (hk_lt(*theta, HK_R(-0.5))) {
    *theta = hk_add(*theta, HK_R(1));
    if (*rev > -INT32_MAX) (*rev)--;
    else hk_num_counters.saturations++;
  }
}

/** Total angle in radians of a wrapped angle state (diagnostics and tests; double). */
static inline double hk_turns_to_rad(hk_real theta, int32_t rev) {
  return 6.283185307179586 * ((double)rev + hk_to_double(theta));
}

/** The 2*pi rad scale of an angle state held in turns. */
#define HK_TURN 6.283185307179586

#endif
