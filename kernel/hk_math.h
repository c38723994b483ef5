/* hk_math.h - elementary functions for every scalar build.
 *
 * The double build calls the C library (sqrt, sin, cos, atan2, exp). The float build calls only
 * sqrtf (correctly rounded by IEEE 754 in every C library); its sin, cos, atan2 and exp are
 * hilkit's own, in float and integer arithmetic, so they give the same bits with every C
 * library and on every target, e.g. glibc on the host and newlib on the Cortex-M4F, whose own
 * sinf and expf differ (newlib 3.3: 1.30 and 0.86 ulp, glibc: 0.56 and 0.50). The fixed build
 * uses no libm: integer square root, range reduction and polynomials in 64-bit integer
 * arithmetic, each with a fixed amount of work (no data-dependent loops beyond a bound stated
 * below).
 *
 * Maximum error measured by tests/kernel/test_math.c over the sweeps it names: the fixed build
 * as absolute error in units of the last place (1 LSB = 2^-HK_FIX_FRAC, 2^-16 in Q15.16)
 * against libm in double on the exact input value; float and double in ulps of the result:
 *
 *   function  sweep (fixed: Q15.16 values)                  Q15.16   Q7.24    float      double
 *   hk_sqrt   [0, 32767]: all below 16, 2.1M more, squares   0.500    0.500    0.500 ulp  0.500 ulp
 *   hk_sin    [-100, 100]; k*pi/2 +-1500 LSB; |x| <= 32767   0.500    0.500    0.751 ulp  0.516 ulp
 *   hk_cos    (the same points)                             0.500    0.500    0.737 ulp  0.561 ulp
 *   hk_atan2  ~950k points: log and linear grids in all     0.500    0.500    0.529 ulp  0.520 ulp
 *             quadrants and on the axes, rays, random
 *   hk_exp    every value in [-11.78, 10.40] (float and     0.500    0.500    0.611 ulp  0.506 ulp
 *             double: [-11, 10.3]); saturation/0 edges
 *
 *   0.500 LSB means correctly rounded at every point tested (no result off by more than half an
 *   LSB); the same holds in every HK_FIX_FRAC from 8 to 28 (sweeps scaled to the format's
 *   range), and sin, cos and sqrt were also checked exhaustively over all 2^32 - 1 Q15.16
 *   inputs. float: hilkit's own functions (sqrt: sqrtf) against libm in double, sin and cos
 *   also at 1M random arguments from 32000 to FLT_MAX, the same bits on every C library
 *   (test_math prints a checksum of the results); checked further outside the test: sin and
 *   cos over every finite float (at most 0.778 and 0.777 ulp, |result| <= 1, odd and even
 *   symmetry exact), exp over every float with a finite nonzero result (0.624 ulp where the
 *   result is normal; where it is subnormal it is rounded twice, up to 0.77 of the subnormal
 *   spacing), atan2 at 4.4e7 pairs (random over all exponents, near the diagonals and the
 *   reduction's boundaries; 0.537 ulp). double: against long double, in ulps of the result.
 *   test_math asserts 0.501 LSB (fixed), and for float/double a bound a little above the
 *   measured value.
 *
 * Work per call in the fixed build is constant: sqrt 30 digit rounds; sin/cos a degree 13/14
 * polynomial in Q.62; atan2 8 comparisons, a 58-round division and a degree 9 polynomial; exp a
 * degree 12 polynomial. Products are 64x64 bits built from 32x32->64 multiplies (no __int128).
 *
 * The float build has no loops: sin/cos reduce pi/4 < |x| < 400 by Cody and Waite (pi/2 in four
 * parts, two-sums) and larger |x| exactly in integer arithmetic (x * 2/pi with 224 bits of
 * 2/pi), then a degree 9 (sin) or 10 (cos) polynomial on |r| <= pi/4, the reduced argument
 * carried as two floats; atan2 one division and a degree 7 polynomial around atan(0, 1/4, 1/2,
 * 1); exp a degree 7 polynomial on |r| <= ln2/2, the power of two set in the exponent field.
 * Instructions per call on the Cortex-M4F (QEMU, mean over random arguments): sin 50 for
 * |x| <= pi/4, 97 for |x| <= 10, 166 for |x| <= 1e5; cos 90 for |x| <= 10; atan2 162; exp 71
 * (newlib's sinf 102, expf 80, atan2f 117). Its results are the same bits where float
 * operations are rounded to float (FLT_EVAL_METHOD 0, checked at compile time), never fused
 * (-ffp-contract=off), rounded to nearest and subnormals kept (the Cortex-M4F's FPSCR reset
 * state); NaN results may differ in their bit pattern (the target's default NaN).
 *
 * Domain: hk_sqrt of a negative value returns 0 and counts hk_num_counters.domain;
 * hk_exp saturates (and counts) where the result leaves the range (float and double: the
 * overflow to +inf is counted as a saturation, the +inf is returned); in fixed point a result
 * below half an LSB is 0, not counted; hk_atan2(0, 0) is 0, and in float and double
 * hk_atan2(-0, x) is +0 or +pi like (+0, x), keeping the result in (-pi, pi]; in float and
 * double, hk_sin and hk_cos of an infinity or NaN are NaN (not counted), and of every finite
 * value in [-1, 1].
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
