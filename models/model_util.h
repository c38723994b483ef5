/* model_util.h - small helpers the model files share (init time only). */
#ifndef HK_MODEL_UTIL_H
#define HK_MODEL_UTIL_H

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

#endif
