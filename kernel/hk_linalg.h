/* hk_linalg.h - dense LU with partial pivoting on caller-provided storage.
 *
 * Used by the implicit and Rosenbrock integrators on the whole system's iteration matrix.
 * Work: factor n^3/3 multiply-adds, solve n^2. In the fixed build every update a - l*u is one
 * rounding with a 64-bit intermediate (hk_msub). A zero (or non-finite) pivot is reported,
 * never divided by. Never allocates.
 */
#ifndef HK_LINALG_H
#define HK_LINALG_H

#include "hk_real.h"

/** Factor the row-major n x n matrix a in place (L unit-lower, U upper); piv[n] rows. Returns
 *  0, or 1 + the column of the first zero pivot (the factorisation is then unusable). */
int hk_lu_factor(hk_real *a, int n, int *piv);

/** Solve a x = b in place in b, with a and piv from hk_lu_factor. */
void hk_lu_solve(const hk_real *a, int n, const int *piv, hk_real *b);

/** y = a x for a row-major n x n matrix (dot products accumulated with one rounding each in
 *  fixed point where the build allows). */
void hk_matvec(const hk_real *a, int n, const hk_real *x, hk_real *y);

/** y += c (a x), c a step-scaled coefficient: in fixed point a x stays in 64 bits until c has
 *  scaled it, so a Jacobian times a stage derivative (1e3 1/s x 1e3 1/s) may exceed the hk_real
 *  range while the product with c = h*gamma does not. Same bits as hk_matvec then
 *  hk_coef_madd in the floating builds. */
void hk_coef_matvec_madd(hk_real *y, hk_coef c, const hk_real *a, int n, const hk_real *x);

#endif
