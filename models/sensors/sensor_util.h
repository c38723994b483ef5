/* sensor_util.h - integer helpers the sensor models share (encoder, noise).
 *
 * Discrete states are int32_t; the sensors keep unsigned register and generator words in them.
 * Converting a uint32_t above INT32_MAX to int32_t is implementation-defined in C11, so the
 * round trip is spelled out: the same bits on every compiler and target. Never allocates.
 */
#ifndef HK_SENSOR_UTIL_H
#define HK_SENSOR_UTIL_H

#include <stdint.h>

#include "hk_real.h"

/** The int32_t with the bits of u (two's complement), without implementation-defined casts. */
static inline int32_t hk_u32_to_i32(uint32_t u) {
  return u <= (uint32_t)INT32_MAX ? (int32_t)u : -(int32_t)(~u) - 1;
}

/** The uint32_t with the bits of v (well-defined: reduction modulo 2^32). */
static inline uint32_t hk_i32_to_u32(int32_t v) { return (uint32_t)v; }

/** The low `bits` (1..32) of u as a signed value (sign-extended), in [-2^(bits-1), 2^(bits-1)). */
static inline int32_t hk_sext_bits(uint32_t u, int bits) {
  if (bits >= 32) return hk_u32_to_i32(u);
  uint32_t m = u & ((UINT32_C(1) << bits) - 1u);
  int64_t v = (int64_t)m;
  if (m >= (UINT32_C(1) << (bits - 1))) v -= (int64_t)1 << bits;
  return (int32_t)v;
}

/** floor(v) as an integer, in every scalar build (hk_to_int truncates toward zero). */
static inline int32_t hk_floor_int(hk_real v) {
  int32_t t = hk_to_int(v);
  return hk_lt(v, hk_from_int(t)) ? t - 1 : t;
}

/** v + inc, held at +-INT32_MAX (counted as a saturation) instead of overflowing. */
static inline int32_t hk_add_sat_i32(int32_t v, int32_t inc) {
  int64_t s = (int64_t)v + inc;
  if (s > INT32_MAX || s < -INT32_MAX) {
    hk_num_counters.saturations++;
    return s > 0 ? INT32_MAX : -INT32_MAX;
  }
  return (int32_t)s;
}

/** True when the double parameter v holds a whole number (|v| < 2^53). */
static inline int hk_is_whole(double v) { return v == (double)(int64_t)v; }

#endif
