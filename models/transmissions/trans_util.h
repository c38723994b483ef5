/* trans_util.h - helpers the mechanical and transmission models share.
 *
 * - hk_scoef: a multiplicative coefficient that keeps its significant bits in every build. A
 *   small coefficient such as a reduction ratio n = 0.01, 1/(2 pi) or a damping D = 0.01 held
 *   as one Q15.16 number keeps only log2(655) ~ 9 significant bits (a 5e-4 relative error in
 *   a gear ratio, 0.05 turn after 100 load turns). It is held instead as a mantissa m in
 *   [1, 2) and an exact power of two s = 2^-k, applied as (x*m)*s: about 16 significant bits
 *   in Q15.16, and in float and double the very same bits as x*c (m and s are c scaled by a
 *   power of two, so the second product is exact). The intermediate x*m is below 2|x|: keep
 *   |x| < 16383 per-unit (every SI port here is within +-1e4).
 * - hk_turn_coef: 1/(2 pi) as such a coefficient, for the derivative of an angle held in turns
 *   (the wrapped angles of model_util.h).
 * Nothing here allocates; the setters run at init only.
 */
#ifndef HK_TRANS_UTIL_H
#define HK_TRANS_UTIL_H

#include "hk_model.h"
#include "hk_real.h"
#include "model_util.h"

/** A coefficient c = m * s, m in [1, 2) (or c itself when |c| >= 1), s = 2^-k exact. */
typedef struct hk_scoef {
  hk_real m, s;
  hk_real c; /**< the plain value, for partials and diagnostics */
} hk_scoef;

/** Store c (what names it in a refusal): refuses what the build cannot hold, including a
 *  nonzero |c| below 2^-HK_FIX_FRAC in the fixed build (it would vanish). c = 0 is exact. */
static inline hk_status hk_scoef_set(hk_scoef *out, double c, const char *what, hk_msg *msg) {
  double m = c, s = 1;
#if HK_SCALAR == HK_SCALAR_FIXED
  int k = 0;
  while (c != 0 && (m < 0 ? -m : m) < 1 && k <= HK_FIX_FRAC) m *= 2, s *= 0.5, k++; /* bounded: k */
  if (k > HK_FIX_FRAC) {
    hk_msgf(msg, "coefficient %s = %g is below the resolution of the %s build (2^-%d); rescale the model",
            what, c, HK_SCALAR_NAME, HK_FIX_FRAC);
    return HK_EINVAL;
  }
#endif
  hk_status st = hk_coef_check(&out->m, m, what, msg);
  if (st == HK_OK) st = hk_coef_check(&out->c, c, what, msg);
  out->s = hk_from_double(s);
  return st;
}

/** x * c with the coefficient's full precision. */
static inline hk_real hk_scoef_mul(hk_scoef c, hk_real x) { return hk_mul(hk_mul(x, c.m), c.s); }

/** 1/(2 pi): the derivative of an angle in turns is hk_scoef_mul(turn, w). */
static inline hk_status hk_turn_coef(hk_scoef *out, hk_msg *msg) {
  return hk_scoef_set(out, 1.0 / HK_TURN, "1/(2 pi)", msg);
}

#endif
