/* hk_linalg.c - dense LU with partial pivoting. */
#include "hk_linalg.h"

int hk_lu_factor(hk_real *a, int n, int *piv) {
  for (int k = 0; k < n; k++) {
    int p = k;
    hk_real best = hk_abs(a[k * n + k]);
    for (int i = k + 1; i < n; i++) {
      hk_real v = hk_abs(a[i * n + k]);
      if (hk_gt(v, best)) best = v, p = i;
    }
    piv[k] = p;
    if (hk_eq(best, HK_R(0)) || !hk_isfinite(best)) return k + 1;
    if (p != k)
      for (int j = 0; j < n; j++) {
        hk_real t = a[k * n + j];
        a[k * n + j] = a[p * n + j];
        a[p * n + j] = t;
      }
    hk_real pivot = a[k * n + k];
    for (int i = k + 1; i < n; i++) {
      hk_real l = hk_div(a[i * n + k], pivot);
      a[i * n + k] = l;
      if (hk_eq(l, HK_R(0))) continue;
      for (int j = k + 1; j < n; j++) a[i * n + j] = hk_msub(a[i * n + j], l, a[k * n + j]);
    }
  }
  return 0;
}

void hk_lu_solve(const hk_real *a, int n, const int *piv, hk_real *b) {
  for (int k = 0; k < n; k++) {
    int p = piv[k];
    if (p != k) {
      hk_real t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
  }
  for (int i = 1; i < n; i++)
    for (int j = 0; j < i; j++) b[i] = hk_msub(b[i], a[i * n + j], b[j]);
  for (int i = n - 1; i >= 0; i--) {
    for (int j = i + 1; j < n; j++) b[i] = hk_msub(b[i], a[i * n + j], b[j]);
    b[i] = hk_div(b[i], a[i * n + i]);
  }
}

void hk_matvec(const hk_real *a, int n, const hk_real *x, hk_real *y) {
  for (int i = 0; i < n; i++) {
    hk_real s = HK_R(0);
    for (int j = 0; j < n; j++) s = hk_madd(s, a[i * n + j], x[j]);
    y[i] = s;
  }
}

void hk_coef_matvec_madd(hk_real *y, hk_coef c, const hk_real *a, int n, const hk_real *x) {
#if HK_SCALAR != HK_SCALAR_FIXED
  for (int i = 0; i < n; i++) {
    hk_real s = HK_R(0);
    for (int j = 0; j < n; j++) s = hk_madd(s, a[i * n + j], x[j]);
    y[i] = hk_coef_madd(y[i], c, s);
  }
#else
  /* s in Q(2F), t = s / 2^F in Q.F clamped to |t| <= 2^46 (beyond any hk_real result for a
   * step-scaled c), then c t / 2^32 in two 16-bit halves of t so that no product overflows */
  const int64_t lim = (int64_t)1 << 46;
  for (int i = 0; i < n; i++) {
    int64_t s = 0;
    for (int j = 0; j < n; j++) {
      int64_t p = (int64_t)a[i * n + j].v * x[j].v;
      s += p;
      if (s > lim << HK_FIX_FRAC || s < -(lim << HK_FIX_FRAC)) s = s > 0 ? lim << HK_FIX_FRAC : -(lim << HK_FIX_FRAC);
    }
    int64_t t = hk__rsh(s, HK_FIX_FRAC);
    int64_t th = t >> 16, tl = t - th * 65536; /* t = th 2^16 + tl, 0 <= tl < 2^16 */
    int64_t inner = c.v * th + hk__rsh(c.v * tl, 16);
    y[i] = (hk_real){hk__sat((int64_t)y[i].v + hk__rsh(inner, 16))};
  }
#endif
}
