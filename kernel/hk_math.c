/* hk_math.c - elementary functions for every scalar build (see hk_math.h).
 *
 * The double build forwards to the C library; the float build has its own sin, cos, atan2 and
 * exp (float and integer arithmetic, see its section) and calls only sqrtf. The fixed build
 * uses only integer arithmetic on int64_t/uint64_t (no __int128, so it also builds for 32-bit
 * ARM), with a fixed amount of work per call, no recursion, no VLAs and no allocation:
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

/* The float build's own sin, cos, atan2 and exp: the C libraries' differ (newlib's sinf is off
 * by up to 1.3 ulp, glibc's by 0.56), so these are computed here, and give the same bits with
 * every C library and compiler that evaluates float operations in float (FLT_EVAL_METHOD 0)
 * and does not contract them into fused multiply-adds (-ffp-contract=off):
 *
 * - only float operations (+ - * /, each correctly rounded by IEEE 754), exact conversions
 *   between float and 32-bit integers (and float to int32_t truncating), and integer
 *   arithmetic; no double, no libm but sqrtf (correctly rounded, one instruction on the
 *   Cortex-M4F), no fmaf;
 * - exact steps are made exact by construction: a*b split into two floats (Dekker, with the
 *   12-bit halves of Veltkamp's split), a+b as a sum and its rounding error (Knuth's two-sum),
 *   products by powers of two, and differences of nearby values (Sterbenz);
 * - sin and cos carry the reduced argument r = |x| - k pi/2 as two floats, good to 2^-62
 *   absolute (|r| >= 1.6e-9 for every float, so 2^-32 relative): Cody and Waite in float for
 *   |x| < 400, integer arithmetic with 224 bits of 2/pi (as Payne and Hanek) above, so the
 *   accuracy is the same for every finite x;
 * - no loops, no recursion, no tables beyond 8 words of 2/pi and 4 arctangents.
 *
 * Polynomial coefficients: minimax fits (weighted for the error they cause in the result),
 * rounded to float one at a time with the rest refitted. */
#include <string.h>

#if !defined(FLT_EVAL_METHOD) || FLT_EVAL_METHOD != 0
#error "the float build needs FLT_EVAL_METHOD == 0: float operations rounded to float"
#endif

static uint32_t hk__fbits(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}
static float hk__bitsf(uint32_t u) {
  float f;
  memcpy(&f, &u, sizeof f);
  return f;
}
/* 2^n, -126 <= n <= 127 */
static float hk__pow2f(int n) { return hk__bitsf((uint32_t)(n + 127) << 23); }

/* s + *e = a + b exactly (two-sum: any a, b without overflow) */
static float hk__two_sum(float a, float b, float *e) {
  float s = a + b, bb = s - a;
  *e = (a - (s - bb)) + (b - bb);
  return s;
}
/* p + *e = a * b exactly (Dekker; |a|, |b| < 2^115 and no partial product below 2^-126) */
static float hk__two_prod(float a, float b, float *e) {
  float p = a * b;
  float ga = 4097.0f * a, gb = 4097.0f * b; /* Veltkamp: 12-bit high halves */
  float ah = ga - (ga - a), bh = gb - (gb - b);
  float al = a - ah, bl = b - bh;
  *e = ((ah * bh - p) + ah * bl + al * bh) + al * bl;
  return p;
}

hk_real hk_sqrt(hk_real x) {
  if (x < 0.0f) {
    hk_num_counters.domain++;
    return 0.0f;
  }
  return sqrtf(x);
}

/* ---- sine and cosine -------------------------------------------------------------------- */

/* 2/pi: a zero word (for the arguments below 2^25), then its first 224 bits */
static const uint32_t hk__2opi_bits[8] = {0x00000000u, 0xA2F9836Eu, 0x4E441529u, 0xFC2757D1u,
                                          0xF534DDC0u, 0xDB629599u, 0x3C439041u, 0xFE5163ABu};
/* pi/2 * 2^63, rounded */
#define HK__PIO2_Q63 UINT64_C(0xC90FDAA22168C235)

/* high 64 bits of a * b, truncated */
static uint64_t hk__mulhi64(uint64_t a, uint64_t b) {
  const uint64_t m32 = 0xFFFFFFFFu;
  uint64_t a0 = a & m32, a1 = a >> 32, b0 = b & m32, b1 = b >> 32;
  uint64_t p01 = a0 * b1, p10 = a1 * b0;
  uint64_t mid = ((a0 * b0) >> 32) + (p01 & m32) + (p10 & m32);
  return a1 * b1 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

/* For |x| = ax > pi/4 (finite): ax = k pi/2 + r, |r| <= pi/4, r = *hi + *lo (|lo| < ulp(hi),
 * the pair good to 2^-62 absolute); returns k mod 4.
 * ax = m 2^s (m the 24-bit significand). Bits of 2/pi worth 2^-j with j < s - 1 give
 * multiples of 4 and drop out; the next 96 bits W give ax 2/pi = m W 2^-94 (mod 4) to within
 * m 2^-94 < 2^-70. So the low 96 bits of m W are k and the fraction, with 70 bits or more
 * beyond the binary point whatever the size of ax. */
static unsigned hk__rem_pio2(uint32_t ubits, float *hi, float *lo) {
  uint32_t m = (ubits & 0x7FFFFFu) | 0x800000u;
  unsigned o = (unsigned)(ubits >> 23) - 120u; /* bit offset of the window: 6..134 */
  const uint32_t *t = hk__2opi_bits + (o >> 5);
  unsigned sh = 32u - (o & 31u);
  uint32_t w0 = (uint32_t)((((uint64_t)t[0] << 32) | t[1]) >> sh);
  uint32_t w1 = (uint32_t)((((uint64_t)t[1] << 32) | t[2]) >> sh);
  uint32_t w2 = (uint32_t)((((uint64_t)t[2] << 32) | t[3]) >> sh);
  /* y = m * (w0:w1:w2) mod 2^96 = (yh:yl), ax 2/pi mod 4 in units of 2^-94 */
  uint64_t p2 = (uint64_t)m * w2, p1 = (uint64_t)m * w1;
  uint64_t yl = p2 + (p1 << 32);
  uint32_t yh = (uint32_t)(p1 >> 32) + m * w0 + (uint32_t)(yl < p2);
  yh += 0x20000000u; /* + 1/2: k = round(y) in the top two bits */
  unsigned q = (unsigned)(yh >> 30);
  /* f + 1/2 in [0, 1), f = y - k, as 64 fraction bits */
  uint64_t g = ((uint64_t)(yh & 0x3FFFFFFFu) << 34) | (yl >> 30);
  bool neg = g < (UINT64_C(1) << 63);
  uint64_t a = neg ? (UINT64_C(1) << 63) - g : g - (UINT64_C(1) << 63); /* |f| 2^64 <= 2^63 */
  uint64_t u = hk__mulhi64(a, HK__PIO2_Q63); /* |r| 2^63 */
  /* normalise (bounded: six steps) and cut into 24 + 24 bits */
  int n = 0;
  if ((u >> 32) == 0) u <<= 32, n += 32;
  if ((u >> 48) == 0) u <<= 16, n += 16;
  if ((u >> 56) == 0) u <<= 8, n += 8;
  if ((u >> 60) == 0) u <<= 4, n += 4;
  if ((u >> 62) == 0) u <<= 2, n += 2;
  if ((u >> 63) == 0) u <<= 1, n += 1;
  float h = (float)(uint32_t)(u >> 40) * hk__pow2f(-23 - n);
  float l = (float)(uint32_t)((u >> 16) & 0xFFFFFFu) * hk__pow2f(-47 - n);
  *hi = neg ? -h : h;
  *lo = neg ? -l : l;
  return q;
}

/* pi/2 = PIO2_1 + ... + PIO2_4 to within 2^-78; the first three have 15 significant bits or
 * fewer, so k PIO2_i is exact for |k| < 256 */
#define HK__PIO2_1 0x1.922p0f
#define HK__PIO2_2 -0x1.2aeep-18f
#define HK__PIO2_3 -0x1.e974p-35f
#define HK__PIO2_4 0x1.1a6264p-54f

/* The same for pi/4 < ax < 400, quicker (Cody and Waite): k = round(ax 2/pi) (or one off near a
 * tie: |r| < pi/4 + 2^-15), ax - k PIO2_1 exact (Sterbenz), the next two terms subtracted by
 * two-sums, the last one rounded (error below 2^-65) */
static unsigned hk__rem_pio2_cw(float ax, float *hi, float *lo) {
  int32_t k = (int32_t)(ax * 0x1.45f306p-1f + 0.5f); /* 2/pi; 1 <= k <= 255 */
  float fk = (float)k, e1, e2;
  float s = hk__two_sum(ax - fk * HK__PIO2_1, -(fk * HK__PIO2_2), &e1);
  s = hk__two_sum(s, -(fk * HK__PIO2_3), &e2);
  *hi = hk__two_sum(s, (e1 + e2) - fk * HK__PIO2_4, lo);
  return (unsigned)k & 3u;
}

/* sin(hi + lo), |hi + lo| <= pi/4 (+ 2^-15), |lo| < ulp(hi): hi + (lo cos(hi) + hi^3 S(hi^2)) */
static float hk__sin_kern(float hi, float lo) {
  float z = hi * hi;
  float s = -1.666666716e-01f +
            z * (8.333380334e-03f + z * (-1.985351264e-04f + z * 2.837541842e-06f));
  return hi + (lo * (1.0f - 0.5f * z) + hi * z * s);
}

/* cos(hi + lo), |hi + lo| <= pi/4 (+ 2^-15): 1 - z/2 + z^2 C(z) with z = hi^2 exact (zh + zl),
 * the rounding error of 1 - zh/2 kept, and - hi lo for sin(hi) lo */
static float hk__cos_kern(float hi, float lo) {
  float zl, z = hk__two_prod(hi, hi, &zl);
  float hz = 0.5f * z, w = 1.0f - hz;
  float c = z * z * (4.166664556e-02f + z * (-1.388731063e-03f + z * 2.443256381e-05f));
  return w + ((((1.0f - w) - hz) - 0.5f * zl) + (c - hi * lo));
}

/* sin(|x| + shift pi/2), x finite */
static float hk__sin_shifted(uint32_t ubits, unsigned shift) {
  float hi = hk__bitsf(ubits), lo = 0.0f;
  unsigned q = 0;
  if (ubits > 0x3F490FDBu) /* above pi/4 */
    q = ubits < 0x43C80000u ? hk__rem_pio2_cw(hi, &hi, &lo) : hk__rem_pio2(ubits, &hi, &lo);
  switch ((q + shift) & 3u) {
  case 0: return hk__sin_kern(hi, lo);
  case 1: return hk__cos_kern(hi, lo);
  case 2: return -hk__sin_kern(hi, lo);
  default: return -hk__cos_kern(hi, lo);
  }
}

hk_real hk_sin(hk_real x) {
  uint32_t b = hk__fbits(x), ub = b & 0x7FFFFFFFu;
  if (ub >= 0x7F800000u) return x - x; /* inf, NaN: NaN */
  float s = hk__sin_shifted(ub, 0);
  return (b >> 31) ? -s : s;
}

hk_real hk_cos(hk_real x) {
  uint32_t ub = hk__fbits(x) & 0x7FFFFFFFu;
  if (ub >= 0x7F800000u) return x - x;
  return hk__sin_shifted(ub, 1);
}

/* ---- atan2 ------------------------------------------------------------------------------ */

/* atan(c), c = 0, 1/4, 1/2, 1, as hi + lo */
static const float hk__atan_hi[4] = {0.0f, 0x1.f5b76p-3f, 0x1.dac67p-2f, 0x1.921fb6p-1f};
static const float hk__atan_lo[4] = {0.0f, -0x1.b4dfc8p-29f, 0x1.586ed4p-28f, -0x1.777a5cp-26f};
#define HK__PI_HI 0x1.921fb6p+1f
#define HK__PI_LO -0x1.777a5cp-24f
#define HK__PIO2_HI 0x1.921fb6p+0f
#define HK__PIO2_LO -0x1.777a5cp-25f

hk_real hk_atan2(hk_real y, hk_real x) {
  if (x != x || y != y) return x + y; /* NaN */
  /* y = +-0: +0 or +pi, whatever the signs of the zeros */
  if (y == 0.0f) return x < 0.0f ? HK__PI_HI : 0.0f;
  bool xneg = (hk__fbits(x) >> 31) != 0, yneg = y < 0.0f;
  float ax = xneg ? -x : x, ay = yneg ? -y : y;
  if (ax > FLT_MAX || ay > FLT_MAX) { /* infinite: the direction of the infinite part(s) */
    ax = ax > FLT_MAX ? 1.0f : 0.0f;
    ay = ay > FLT_MAX ? 1.0f : 0.0f;
  }
  bool swap = ay > ax;
  if (swap) {
    float t = ax;
    ax = ay;
    ay = t;
  }
  /* 0 <= ay <= ax, ax > 0: a = atan(ay/ax) in [0, pi/4] as atan(c) + atan(vh + vl) */
  unsigned i = 0;
  float vh, vl = 0.0f;
  if (ay < ax * 0x1p-25f) {
    vh = ay / ax; /* atan(t) = t (1 - t^2/3 ...), t^2/3 < 2^-51: t rounded once */
  } else {
    /* exact scaling to 2^-60 < ax < 2^60 (ay >= ax 2^-25 stays normal) */
    if (ax > 0x1p40f) ax *= 0x1p-100f, ay *= 0x1p-100f;
    else if (ax < 0x1p-40f) ax *= 0x1p100f, ay *= 0x1p100f;
    /* c by t = ay/ax: [0, 0.126) 0, [0.126, 0.3695) 1/4, [0.3695, 0.7206) 1/2, [0.7206, 1] 1,
     * so |v| <= 0.163 */
    i = (unsigned)(ay >= 0.126f * ax) + (unsigned)(ay >= 0.3695f * ax) +
        (unsigned)(ay >= 0.7206f * ax);
    float c = i == 0 ? 0.0f : i == 1 ? 0.25f : i == 2 ? 0.5f : 1.0f;
    /* v = (t - c) / (1 + t c) = (ay - c ax) / (ax + c ay): the numerator is exact (c ax exact,
     * t in [c/2, 2c]: Sterbenz), the denominator a two-sum dh + dl */
    float num = ay - c * ax;
    float cy = c * ay, dh = ax + cy, dl = (ax - dh) + cy;
    float inv = 1.0f / dh;
    vh = num * inv;
    /* the remainder num - vh (dh + dl), exact but for the last two small terms */
    float pe, ph = hk__two_prod(vh, dh, &pe);
    vl = (((num - ph) - pe) - vh * dl) * inv;
  }
  /* atan(v) = vh + vl + vh^3 P(vh^2), |v| <= 0.165 */
  float z = vh * vh;
  float w = vl + vh * z * (-3.333329558e-01f + z * (1.999135464e-01f + z * -1.372587532e-01f));
  /* the angle: q + sg a, q = 0, pi/2 or pi, summed exactly but for the small terms */
  float qh = 0.0f, ql = 0.0f, sg = 1.0f;
  if (swap) {
    qh = HK__PIO2_HI, ql = HK__PIO2_LO, sg = xneg ? 1.0f : -1.0f;
  } else if (xneg) {
    qh = HK__PI_HI, ql = HK__PI_LO, sg = -1.0f;
  }
  float e1, e2;
  float s1 = hk__two_sum(qh, sg * hk__atan_hi[i], &e1);
  float s2 = hk__two_sum(s1, sg * vh, &e2);
  float r = s2 + (((e1 + e2) + ql) + sg * (hk__atan_lo[i] + w));
  return yneg ? -r : r;
}

/* ---- exponential ------------------------------------------------------------------------ */

/* ln2 = L1 + L2, L1 with 15 significant bits (k L1 exact for |k| < 512) */
#define HK__LN2_1 0x1.62e4p-1f
#define HK__LN2_2 0x1.7f7d1cp-20f

hk_real hk_exp(hk_real x) {
  /* 88.72283172607421875 = 0x1.62e42ep6 is the largest float whose exp is below FLT_MAX */
  if (!(x <= 0x1.62e42ep6f)) {
    if (x != x) return x;                            /* NaN */
    if (x <= FLT_MAX) hk_num_counters.saturations++; /* overflow, not exp(inf) */
    return HUGE_VALF;
  }
  if (x < -104.0f) return 0.0f; /* exp(x) < 2^-150: rounds to 0 (-inf too) */
  /* x = k ln2 + r, |r| <= ln2/2 (+ 2^-16 where k is rounded off near a tie), -150 <= k <= 128 */
  float kf = x * 0x1.715476p0f;
  int32_t k = (int32_t)(kf + (kf < 0.0f ? -0.5f : 0.5f));
  float fk = (float)k;
  float t = x - fk * HK__LN2_1; /* exact: k L1 exact, and t is small (Sterbenz) */
  float rl, rh = hk__two_sum(t, -(fk * HK__LN2_2), &rl);
  /* exp(r) = 1 + rh + rh^2 E(rh) + rl (1 + rh); 1 + rh as the exact sum a + al */
  float e = 1.393546234e-03f + rh * 1.974561164e-04f;
  e = 0.5f + rh * (1.666666567e-01f + rh * (4.166645929e-02f + rh * (8.333564736e-03f + rh * e)));
  float qv = rh * rh * e + rl * (1.0f + rh);
  float a = 1.0f + rh, al = (1.0f - a) + rh;
  float p = a + (al + qv); /* in [0.70, 1.42] */
  /* p 2^k: straight into the exponent field while the result is normal */
  if (k >= -125) return hk__bitsf(hk__fbits(p) + ((uint32_t)k << 23));
  return hk__bitsf(hk__fbits(p) + ((uint32_t)(k + 64) << 23)) * 0x1p-64f; /* one rounding */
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
