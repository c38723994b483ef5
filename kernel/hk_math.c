/* hk_math.c - elementary functions for every scalar build (see hk_math.h).
 *
 * double and float builds forward to the C library. The fixed build uses only integer
 * arithmetic on int64_t/uint64_t (no __int128, so it also builds for 32-bit ARM), with a fixed
 * amount of work per call, no recursion, no VLAs and no allocation:
 *
 * - internal formats: Q.62 (value * 2^62 in int64) for reduced arguments and polynomial values
 *   whose magnitude stays below 2, Q.61 for angles up to pi; products of two Q.62 numbers are
 *   formed exactly from four 32x32->64 partial products (hk__mulq62) and rounded once;
 * - range reduction subtracts k * (pi/2) or k * ln2 modulo 2^64: the true remainder is small,
 *   so the wrapped unsigned difference, read back as signed, is exact up to the constant's own
 *   rounding (|k| * 2^-63), which is below 2^-39 for every representable argument;
 * - every result is rounded once, to nearest (ties away from zero, like hk_real.h), from a
 *   value accurate to about 2^-45 or better, so the results are the correctly rounded ones
 *   except within a tiny distance of a rounding tie.
 */
#include "hk_math.h"

#if HK_SCALAR == HK_SCALAR_FIXED

/* ---- 64-bit helpers --------------------------------------------------------------------- */

#define HK__Q62_ONE ((int64_t)1 << 62)
/* 2^62 / d rounded to nearest, d > 0 an integer constant: exact rational coefficients */
#define HK__Q62_INV(d) ((HK__Q62_ONE + (int64_t)(d) / 2) / (int64_t)(d))

/* reinterpret a 64-bit two's complement pattern as signed (without implementation-defined
 * out-of-range conversion) */
static int64_t hk__s64(uint64_t u) {
  if (u <= (uint64_t)INT64_MAX) return (int64_t)u;
  return -(int64_t)(~u) - 1;
}

/* |v| as uint64_t, for any v including INT64_MIN */
static uint64_t hk__u64abs(int64_t v) { return v < 0 ? 0u - (uint64_t)v : (uint64_t)v; }

/* round(a * b / 2^62), ties away from zero; |a|, |b| < 2^63 and the result must be < 2^63 in
 * magnitude (callers keep it below 2^63 by their argument ranges) */
static int64_t hk__mulq62(int64_t a, int64_t b) {
  const uint64_t m32 = 0xFFFFFFFFu;
  bool neg = (a < 0) != (b < 0);
  uint64_t ua = hk__u64abs(a), ub = hk__u64abs(b);
  uint64_t a0 = ua & m32, a1 = ua >> 32, b0 = ub & m32, b1 = ub >> 32;
  uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
  uint64_t mid = (p00 >> 32) + (p01 & m32) + (p10 & m32); /* < 3 * 2^32 */
  uint64_t lo = (mid << 32) | (p00 & m32);
  uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
  uint64_t q = (hi << 2) | (lo >> 62);
  q += (lo >> 61) & 1u;
  return neg ? -(int64_t)q : (int64_t)q;
}

/* v / 2^s rounded to nearest, ties away from zero, as int32; 1 <= s <= 62, |v| < 2^63, and the
 * caller guarantees the result fits */
static int32_t hk__round_to_fix(int64_t v, int s) {
  uint64_t u = hk__u64abs(v);
  uint64_t q = (u + ((uint64_t)1 << (s - 1))) >> s;
  return v < 0 ? -(int32_t)q : (int32_t)q;
}

/* ---- square root ------------------------------------------------------------------------ */

hk_real hk_sqrt(hk_real x) {
  if (x.v < 0) {
    hk_num_counters.domain++;
    return (hk_real){0};
  }
  /* sqrt(x.v / 2^F) * 2^F = sqrt(x.v * 2^F); n < 2^31 * 2^28 = 2^59 */
  uint64_t n = (uint64_t)x.v << HK_FIX_FRAC;
  uint64_t res = 0;
  uint64_t bit = (uint64_t)1 << 58; /* largest power of 4 not above 2^59 */
  for (int i = 0; i < 30; i++) {    /* digit-by-digit, a fixed 30 rounds, branch-free */
    uint64_t t = res + bit;
    uint64_t take = 0u - (uint64_t)(n >= t); /* all ones or zero */
    n -= t & take;
    res = (res >> 1) + (bit & take);
    bit >>= 2;
  }
  /* res = floor(sqrt(N)), n = N - res^2; round up iff N > (res + 1/2)^2 (never a tie) */
  if (n > res) res++;
  return (hk_real){(int32_t)res}; /* <= 2^29.5 + 1 */
}

/* ---- sine and cosine -------------------------------------------------------------------- */

/* pi/2 in Q.62 and 2/pi in Q.31 */
#define HK__PIO2_Q62 UINT64_C(0x6487ED5110B4611A)
#define HK__2OPI_Q31 INT64_C(1367130551)

/* sin(r) / r for |r| <= 0.79 in Q.62, z = r^2 in Q.62: Taylor to r^13 (remainder < 2^-45) */
static int64_t hk__sin_poly(int64_t z) {
  static const int64_t c[7] = {
      HK__Q62_ONE,
      -HK__Q62_INV(6),
      HK__Q62_INV(120),
      -HK__Q62_INV(5040),
      HK__Q62_INV(362880),
      -HK__Q62_INV(39916800),
      HK__Q62_INV(INT64_C(6227020800)),
  };
  int64_t p = c[6];
  for (int i = 5; i >= 0; i--) p = c[i] + hk__mulq62(p, z);
  return p;
}

/* cos(r) for |r| <= 0.79 in Q.62, z = r^2 in Q.62: Taylor to r^14 (remainder < 2^-49) */
static int64_t hk__cos_poly(int64_t z) {
  static const int64_t c[8] = {
      HK__Q62_ONE,
      -HK__Q62_INV(2),
      HK__Q62_INV(24),
      -HK__Q62_INV(720),
      HK__Q62_INV(40320),
      -HK__Q62_INV(3628800),
      HK__Q62_INV(479001600),
      -HK__Q62_INV(INT64_C(87178291200)),
  };
  int64_t p = c[7];
  for (int i = 6; i >= 0; i--) p = c[i] + hk__mulq62(p, z);
  return p;
}

/* sin(x + shift * pi/2) */
static hk_real hk__sin_shifted(hk_real x, unsigned shift) {
  /* k = round(x * 2/pi): |x.v * 2/pi_Q31| < 2^62; an estimate off by one near a tie only
   * makes |r| exceed pi/4 by at most 2^-9 * pi/2, still inside the polynomials' range */
  int64_t k = hk__rsh((int64_t)x.v * HK__2OPI_Q31, 31 + HK_FIX_FRAC);
  /* r = x - k*pi/2 in Q.62, computed modulo 2^64 (|r| < 0.79 so it is recovered exactly) */
  uint64_t ux = (uint64_t)(int64_t)x.v << (62 - HK_FIX_FRAC);
  int64_t r = hk__s64(ux - (uint64_t)k * HK__PIO2_Q62);
  int64_t z = hk__mulq62(r, r);
  unsigned q = ((unsigned)((uint64_t)k & 3u) + shift) & 3u;
  int64_t v; /* Q.62, |v| <= 1 */
  switch (q) {
  case 0: v = hk__mulq62(r, hk__sin_poly(z)); break;
  case 1: v = hk__cos_poly(z); break;
  case 2: v = -hk__mulq62(r, hk__sin_poly(z)); break;
  default: v = -hk__cos_poly(z); break;
  }
  return (hk_real){hk__round_to_fix(v, 62 - HK_FIX_FRAC)};
}

hk_real hk_sin(hk_real x) { return hk__sin_shifted(x, 0); }
hk_real hk_cos(hk_real x) { return hk__sin_shifted(x, 1); }

/* ---- atan2 ------------------------------------------------------------------------------ */

/* atan(i/8), i = 0..8, in Q.61 */
static const int64_t hk__atan_tab[9] = {
    INT64_C(0x0000000000000000), INT64_C(0x03FAB7535585EDB9), INT64_C(0x07D6DD7E4B203759),
    INT64_C(0x0B7B0CA0F26F7847), INT64_C(0x0ED63382B0DDA7B4), INT64_C(0x11E00BABDEFEB3F3),
    INT64_C(0x14978FA3269EE125), INT64_C(0x1700A7C5784633CE), INT64_C(0x1921FB54442D1847),
};
#define HK__PI_Q61 INT64_C(0x6487ED5110B4611A)
#define HK__PIO2_Q61 INT64_C(0x3243F6A8885A308D)

/* atan(t) / t for |t| <= 1/16 in Q.62, z = t^2 in Q.62: Taylor to t^9 (remainder < 2^-47) */
static int64_t hk__atan_poly(int64_t z) {
  static const int64_t c[5] = {
      HK__Q62_ONE, -HK__Q62_INV(3), HK__Q62_INV(5), -HK__Q62_INV(7), HK__Q62_INV(9),
  };
  int64_t p = c[4];
  for (int i = 3; i >= 0; i--) p = c[i] + hk__mulq62(p, z);
  return p;
}

hk_real hk_atan2(hk_real y, hk_real x) {
  int64_t ax = x.v < 0 ? -(int64_t)x.v : x.v; /* <= 2^31 */
  int64_t ay = y.v < 0 ? -(int64_t)y.v : y.v;
  if (ax == 0 && ay == 0) return (hk_real){0};
  bool swap = ay > ax;
  if (swap) {
    int64_t t = ax;
    ax = ay;
    ay = t;
  }
  /* now 0 <= ay <= ax, ax > 0, t = ay/ax in [0, 1]; i = round(8t) without a division */
  int64_t i = 0;
  for (int64_t j = 1; j <= 8; j++) i += (16 * ay >= (2 * j - 1) * ax);
  /* atan(t) = atan(i/8) + atan(u), u = (t - i/8) / (1 + t*i/8) = (8ay - i ax) / (8ax + i ay),
   * |u| < 1/16; numerator and denominator are exact (den <= 2^35) */
  int64_t num = 8 * ay - i * ax;
  uint64_t den = (uint64_t)(8 * ax + i * ay);
  /* |u| * 2^62 = (16 |num|) * 2^58 / den by restoring division: 16 |num| < den, so 58 fixed,
   * branch-free rounds give the 58 quotient bits (no 64-bit divide, constant time) */
  uint64_t rem = hk__u64abs(num) << 4, quo = 0;
  for (int b = 0; b < 58; b++) {
    rem <<= 1; /* rem < 2 den <= 2^36 */
    uint64_t take = 0u - (uint64_t)(rem >= den);
    rem -= den & take;
    quo = (quo << 1) | (take & 1u);
  }
  if (2 * rem >= den) quo++;
  int64_t u = num < 0 ? -(int64_t)quo : (int64_t)quo; /* Q.62, |u| <= 2^58 */
  int64_t au = hk__mulq62(u, hk__atan_poly(hk__mulq62(u, u)));
  int64_t a = hk__atan_tab[i] + hk__rsh(au, 1); /* Q.61, in [0, pi/4] */
  if (swap) a = HK__PIO2_Q61 - a;
  if (x.v < 0) a = HK__PI_Q61 - a;
  if (y.v < 0) a = -a;
  return (hk_real){hk__round_to_fix(a, 61 - HK_FIX_FRAC)};
}

/* ---- exponential ------------------------------------------------------------------------ */

#define HK__LN2_Q62 UINT64_C(0x2C5C85FDF473DE6B)
#define HK__1OLN2_Q30 INT64_C(1549082005)

/* exp(r) for |r| <= 0.35 in Q.62: Taylor to r^12 (remainder < 2^-52) */
static int64_t hk__exp_poly(int64_t r) {
  static const int64_t c[13] = {
      HK__Q62_ONE,           HK__Q62_ONE,          HK__Q62_INV(2),        HK__Q62_INV(6),
      HK__Q62_INV(24),       HK__Q62_INV(120),     HK__Q62_INV(720),      HK__Q62_INV(5040),
      HK__Q62_INV(40320),    HK__Q62_INV(362880),  HK__Q62_INV(3628800),  HK__Q62_INV(39916800),
      HK__Q62_INV(479001600),
  };
  int64_t p = c[12];
  for (int i = 11; i >= 0; i--) p = c[i] + hk__mulq62(p, r);
  return p;
}

hk_real hk_exp(hk_real x) {
  /* exp(x) >= e^(32-F) > 2^(31-F) (the top of the range) for x >= 32 - F */
  if ((int64_t)x.v >= (int64_t)(32 - HK_FIX_FRAC) * HK_FIX_ONE) {
    hk_num_counters.saturations++;
    return (hk_real){INT32_MAX};
  }
  /* exp(x) <= e^-(F+2) < 2^-(F+1) (half an LSB) for x <= -(F+2): rounds to 0 (for F >= 27
   * every representable x is above -(F+2)) */
#if (HK_FIX_FRAC + 2) * (INT64_C(1) << HK_FIX_FRAC) <= INT32_MAX
  if (x.v <= -(HK_FIX_FRAC + 2) * HK_FIX_ONE) return (hk_real){0};
#endif
  /* x = k ln2 + r, k = round(x / ln2) (estimate; |r| <= ln2/2 + 2^-9), |k| <= 46 */
  int64_t k = hk__rsh((int64_t)x.v * HK__1OLN2_Q30, 30 + HK_FIX_FRAC);
  uint64_t ux = (uint64_t)(int64_t)x.v << (62 - HK_FIX_FRAC);
  int64_t r = hk__s64(ux - (uint64_t)k * HK__LN2_Q62); /* Q.62, exact modulo 2^64 */
  uint64_t e = (uint64_t)hk__exp_poly(r);                /* Q.62, < 1.42 * 2^62 */
  /* result raw = e * 2^(k + F - 62) = e / 2^s; 15 <= s <= 79 by the two bounds above */
  int s = 62 - HK_FIX_FRAC - (int)k;
  if (s > 63) return (hk_real){0}; /* e / 2^64 < 0.36: rounds to 0 */
  uint64_t raw = (e + ((uint64_t)1 << (s - 1))) >> s; /* no wrap: e < 2^62.5 */
  return (hk_real){hk__sat((int64_t)raw)};           /* raw < 2^49 */
}

#elif HK_SCALAR == HK_SCALAR_FLOAT

hk_real hk_sqrt(hk_real x) {
  if (x < 0.0f) {
    hk_num_counters.domain++;
    return 0.0f;
  }
  return sqrtf(x);
}
hk_real hk_sin(hk_real x) { return sinf(x); }
hk_real hk_cos(hk_real x) { return cosf(x); }
hk_real hk_atan2(hk_real y, hk_real x) {
  /* y = +-0 (not x NaN): +0 or +pi, whatever the signs of the zeros */
  if (y == 0.0f && x == x) return x < 0.0f ? (float)3.14159265358979323846 : 0.0f;
  return atan2f(y, x);
}
hk_real hk_exp(hk_real x) {
  hk_real e = expf(x);
  if (e > FLT_MAX && x < FLT_MAX) hk_num_counters.saturations++; /* overflow, not exp(inf) */
  return e;
}

#else /* double */

hk_real hk_sqrt(hk_real x) {
  if (x < 0.0) {
    hk_num_counters.domain++;
    return 0.0;
  }
  return sqrt(x);
}
hk_real hk_sin(hk_real x) { return sin(x); }
hk_real hk_cos(hk_real x) { return cos(x); }
hk_real hk_atan2(hk_real y, hk_real x) {
  /* y = +-0 (not x NaN): +0 or +pi, whatever the signs of the zeros */
  if (y == 0.0 && x == x) return x < 0.0 ? 3.14159265358979323846 : 0.0;
  return atan2(y, x);
}
hk_real hk_exp(hk_real x) {
  hk_real e = exp(x);
  if (e > DBL_MAX && x < DBL_MAX) hk_num_counters.saturations++; /* overflow, not exp(inf) */
  return e;
}

#endif
