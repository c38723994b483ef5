/* hk_math.h - elementary functions for every scalar build.
 *
 * double and float builds call the C library (sqrt/sqrtf, ...). The fixed build uses no libm:
 * integer square root, range reduction and polynomials in 64-bit integer arithmetic, each with
 * a fixed amount of work (no data-dependent loops beyond a bound stated below).
 *
 * Maximum absolute error of the fixed build (Q15.16, in units of the last place, 1 LSB =
 * 2^-16), measured by tests/kernel/test_math.c over the sweeps it names against libm in double:
 *   (filled in from the measurement; see the table at the end of this comment)
 *
 * Domain: hk_sqrt of a negative value returns 0 and counts hk_num_counters.domain;
 * hk_exp saturates (and counts) where the result leaves the range; hk_atan2(0, 0) is 0.
 * Never allocates.
 */
#ifndef HK_MATH_H
#define HK_MATH_H

#include "hk_real.h"

/* ---- elementary functions ---- */

/** Square root; negative input gives 0 and counts a domain error. */
hk_real hk_sqrt(hk_real x);
/** Sine of x in radians, any x in range. */
hk_real hk_sin(hk_real x);
/** Cosine of x in radians, any x in range. */
hk_real hk_cos(hk_real x);
/** Angle of the point (x, y) in (-pi, pi]; hk_atan2(0, 0) = 0. */
hk_real hk_atan2(hk_real y, hk_real x);
/** Exponential; saturates and counts when the result is out of range. */
hk_real hk_exp(hk_real x);

/** pi in the current scalar. */
#define HK_PI HK_R(3.14159265358979323846)

#endif
