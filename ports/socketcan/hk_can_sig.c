/* hk_can_sig.c - DBC signal packing; see hk_can_sig.h. */
#include "hk_can_sig.h"

#include <float.h>
#include <string.h>

/* ---- bit placement ---------------------------------------------------------------------- */

/* first bit of a signal in its order's own linear numbering: Intel counts from the LSB of byte
 * 0 upwards, Motorola from the MSB of byte 0 downwards (the sawtooth unrolled) */
static unsigned lin_first(const hk_can_sig *s) {
  if (s->order == HK_CAN_INTEL) return s->start;
  return (unsigned)(s->start / 8u) * 8u + (7u - (unsigned)(s->start % 8u));
}

/* number of bytes a signal needs: its last bit's byte + 1 */
static unsigned sig_bytes(const hk_can_sig *s) { return (lin_first(s) + s->len - 1u) / 8u + 1u; }

uint64_t hk_can_raw_get(const hk_can_sig *s, const uint8_t *data) {
  uint64_t raw = 0;
  unsigned pos = lin_first(s), left = s->len;
  if (s->order == HK_CAN_INTEL) {
    unsigned sh = 0;
    while (left) {
      unsigned off = pos & 7u, n = 8u - off;
      if (n > left) n = left;
      uint64_t chunk = (uint64_t)(((unsigned)data[pos >> 3] >> off) & ((1u << n) - 1u));
      raw |= chunk << sh;
      sh += n;
      pos += n;
      left -= n;
    }
  } else {
    while (left) {
      unsigned avail = 8u - (pos & 7u), n = avail < left ? avail : left;
      unsigned chunk = ((unsigned)data[pos >> 3] >> (avail - n)) & ((1u << n) - 1u);
      raw = (raw << n) | chunk;
      pos += n;
      left -= n;
    }
  }
  return raw;
}

void hk_can_raw_put(const hk_can_sig *s, uint8_t *data, uint64_t raw) {
  unsigned pos = lin_first(s), left = s->len;
  if (s->order == HK_CAN_INTEL) {
    unsigned sh = 0;
    while (left) {
      unsigned off = pos & 7u, n = 8u - off;
      if (n > left) n = left;
      unsigned mask = ((1u << n) - 1u) << off;
      unsigned v = (unsigned)((raw >> sh) & ((1u << n) - 1u)) << off;
      data[pos >> 3] = (uint8_t)((data[pos >> 3] & ~mask) | v);
      sh += n;
      pos += n;
      left -= n;
    }
  } else {
    while (left) {
      unsigned avail = 8u - (pos & 7u), n = avail < left ? avail : left;
      unsigned mask = ((1u << n) - 1u) << (avail - n);
      unsigned v = (unsigned)((raw >> (left - n)) & ((1u << n) - 1u)) << (avail - n);
      data[pos >> 3] = (uint8_t)((data[pos >> 3] & ~mask) | v);
      pos += n;
      left -= n;
    }
  }
}

/* ---- values ------------------------------------------------------------------------------ */

/* round to nearest, ties away from zero, without libm (the fixed and bare-metal builds link
 * none): below 2^52 the fraction is exact after truncation; above, every double is whole */
static double round_away(double x) {
  if (!(x > -4503599627370496.0 && x < 4503599627370496.0)) return x;
  double t = (double)(int64_t)x, d = x - t;
  if (d >= 0.5) t += 1.0;
  else if (d <= -0.5) t -= 1.0;
  return t;
}

/* 2^n for n in 0..64, exact */
static double pow2(unsigned n) { return n ? (double)(UINT64_C(1) << (n - 1u)) * 2.0 : 1.0; }

static uint64_t low_mask(unsigned n) { return n >= 64u ? ~UINT64_C(0) : (UINT64_C(1) << n) - 1u; }

uint64_t hk_can_phys_to_raw(const hk_can_sig *s, double v, unsigned *flags) {
  unsigned f = 0;
  uint64_t raw = 0;
  if (v != v) {
    *flags = 4u;
    return 0;
  }
  if (s->min < s->max) {
    if (v < s->min) {
      v = s->min;
      f |= 1u;
    } else if (v > s->max) {
      v = s->max;
      f |= 1u;
    }
  }
  double r = (v - s->offset) / s->scale;
  switch (s->type) {
  case HK_CAN_FLOAT64: {
    if (r > DBL_MAX) {
      r = DBL_MAX;
      f |= 2u;
    } else if (r < -DBL_MAX) {
      r = -DBL_MAX;
      f |= 2u;
    }
    memcpy(&raw, &r, sizeof raw);
    break;
  }
  case HK_CAN_FLOAT32: {
    if (r > (double)FLT_MAX) {
      r = (double)FLT_MAX;
      f |= 2u;
    } else if (r < -(double)FLT_MAX) {
      r = -(double)FLT_MAX;
      f |= 2u;
    }
    float x = (float)r;
    uint32_t b;
    memcpy(&b, &x, sizeof b);
    raw = b;
    break;
  }
  case HK_CAN_SIGNED: {
    double rr = round_away(r), hi = pow2(s->len - 1u);
    int64_t i;
    if (rr < -hi) {
      i = s->len >= 64u ? INT64_MIN : -(int64_t)(UINT64_C(1) << (s->len - 1u));
      f |= 2u;
    } else if (rr >= hi) {
      i = (int64_t)low_mask(s->len - 1u);
      f |= 2u;
    } else {
      i = (int64_t)rr;
    }
    raw = (uint64_t)i & low_mask(s->len);
    break;
  }
  default: {
    double rr = round_away(r);
    if (rr < 0) {
      raw = 0;
      f |= 2u;
    } else if (rr >= pow2(s->len)) {
      raw = low_mask(s->len);
      f |= 2u;
    } else {
      raw = (uint64_t)rr;
    }
    break;
  }
  }
  *flags = f;
  return raw;
}

double hk_can_raw_to_phys(const hk_can_sig *s, uint64_t raw) {
  double r;
  switch (s->type) {
  case HK_CAN_FLOAT64:
    memcpy(&r, &raw, sizeof r);
    break;
  case HK_CAN_FLOAT32: {
    uint32_t b = (uint32_t)raw;
    float x;
    memcpy(&x, &b, sizeof x);
    r = (double)x;
    break;
  }
  case HK_CAN_SIGNED: {
    raw &= low_mask(s->len);
    if (s->len < 64u && ((raw >> (s->len - 1u)) & 1u)) raw |= ~low_mask(s->len);
    /* two's complement without an implementation-defined conversion */
    int64_t i = (raw >> 63) ? -(int64_t)(~raw) - 1 : (int64_t)raw;
    r = (double)i;
    break;
  }
  default:
    r = (double)(raw & low_mask(s->len));
    break;
  }
  return r * s->scale + s->offset;
}

/* ---- messages ---------------------------------------------------------------------------- */

int hk_can_msg_muxer(const hk_can_msg *m) {
  for (int i = 0; i < m->nsig; i++)
    if (m->sig[i].mux == HK_CAN_MUXER) return i;
  return -1;
}

int hk_can_msg_find(const hk_can_msg *m, const char *name) {
  for (int i = 0; i < m->nsig; i++)
    if (m->sig[i].name && !strcmp(m->sig[i].name, name)) return i;
  return -1;
}

int hk_can_sig_active(const hk_can_msg *m, int i, uint64_t muxval) {
  const hk_can_sig *s = &m->sig[i];
  if (s->mux != HK_CAN_MUXED) return 1;
  return hk_can_msg_muxer(m) >= 0 && (uint64_t)s->mux_val == muxval;
}

/* the frame bits of a signal as a mask over 64 bytes (Intel numbering: bit b%8 of byte b/8) */
static void sig_mask(const hk_can_sig *s, uint8_t *mask) {
  memset(mask, 0, HK_CAN_MAX_LEN);
  hk_can_raw_put(s, mask, ~UINT64_C(0));
}

int hk_can_sig_overlap(const hk_can_sig *a, const hk_can_sig *b) {
  uint8_t ma[HK_CAN_MAX_LEN], mb[HK_CAN_MAX_LEN];
  sig_mask(a, ma);
  sig_mask(b, mb);
  for (int k = 0; k < HK_CAN_MAX_LEN; k++)
    if (ma[k] & mb[k]) return 1;
  return 0;
}

static int is_finite(double x) { return x == x && x <= DBL_MAX && x >= -DBL_MAX; }

static const char *nm(const char *s) { return s ? s : "(unnamed)"; }

hk_status hk_can_msg_check(const hk_can_msg *m, hk_msg *msg) {
  if (!m || !m->name || !m->name[0]) {
    hk_msgf(msg, "CAN message without a name");
    return HK_EINVAL;
  }
  if (m->id > (m->ext ? HK_CAN_EFF_MAX : HK_CAN_SFF_MAX)) {
    hk_msgf(msg, "message %s: id 0x%lX does not fit %s bits", m->name, (unsigned long)m->id,
            m->ext ? "29" : "11");
    return HK_EINVAL;
  }
  if (m->len > HK_CAN_MAX_LEN || (m->len > 8 && !m->fd)) {
    hk_msgf(msg, "message %s: length %u bytes (at most 8 for classic CAN, 64 for CAN FD)", m->name,
            (unsigned)m->len);
    return HK_EINVAL;
  }
  if (m->nsig > HK_CAN_MAX_MSG_SIGS || (m->nsig && !m->sig)) {
    hk_msgf(msg, "message %s: %u signals (at most %d)", m->name, (unsigned)m->nsig, HK_CAN_MAX_MSG_SIGS);
    return HK_ENOSPACE;
  }
  int muxer = -1;
  for (int i = 0; i < m->nsig; i++) {
    const hk_can_sig *s = &m->sig[i];
    if (!s->name || !s->name[0]) {
      hk_msgf(msg, "message %s: signal %d has no name", m->name, i);
      return HK_EINVAL;
    }
    for (int k = 0; k < i; k++)
      if (!strcmp(m->sig[k].name, s->name)) {
        hk_msgf(msg, "message %s: signal %s appears twice", m->name, s->name);
        return HK_EINVAL;
      }
    if (s->len < 1 || s->len > 64 || s->order > HK_CAN_INTEL || s->type > HK_CAN_FLOAT64 ||
        s->mux > HK_CAN_MUXED) {
      hk_msgf(msg, "message %s signal %s: length %u (1..64), order %u, type %u or mux role %u invalid",
              m->name, s->name, (unsigned)s->len, (unsigned)s->order, (unsigned)s->type, (unsigned)s->mux);
      return HK_EINVAL;
    }
    if ((s->type == HK_CAN_FLOAT32 && s->len != 32) || (s->type == HK_CAN_FLOAT64 && s->len != 64)) {
      hk_msgf(msg, "message %s signal %s: a float%s signal must be %s bits, not %u", m->name, s->name,
              s->type == HK_CAN_FLOAT32 ? "32" : "64", s->type == HK_CAN_FLOAT32 ? "32" : "64", (unsigned)s->len);
      return HK_EINVAL;
    }
    if (s->start >= 8u * HK_CAN_MAX_LEN || sig_bytes(s) > m->len) {
      hk_msgf(msg, "message %s signal %s: bits %u|%u@%u do not fit in %u bytes", m->name, s->name,
              (unsigned)s->start, (unsigned)s->len, (unsigned)s->order, (unsigned)m->len);
      return HK_EINVAL;
    }
    if (!is_finite(s->scale) || !(s->scale > 0) || !is_finite(s->offset) || !is_finite(s->min) ||
        !is_finite(s->max) || s->min > s->max) {
      hk_msgf(msg, "message %s signal %s: scale %g must be finite and > 0, offset and [%g, %g] finite"
              " with min <= max", m->name, s->name, s->scale, s->min, s->max);
      return HK_EINVAL;
    }
    if (s->mux == HK_CAN_MUXER) {
      if (muxer >= 0) {
        hk_msgf(msg, "message %s: two multiplexer switches %s and %s", m->name, m->sig[muxer].name, s->name);
        return HK_EINVAL;
      }
      if (s->type != HK_CAN_UNSIGNED || s->scale != 1.0 || s->offset != 0.0 || s->len > 32) {
        hk_msgf(msg, "message %s signal %s: a multiplexer switch must be unsigned, at most 32 bits, scale 1,"
                " offset 0", m->name, s->name);
        return HK_EINVAL;
      }
      muxer = i;
    }
  }
  for (int i = 0; i < m->nsig; i++) {
    const hk_can_sig *s = &m->sig[i];
    if (s->mux != HK_CAN_MUXED) continue;
    if (muxer < 0) {
      hk_msgf(msg, "message %s signal %s: multiplexed by value %lu but the message has no switch", m->name,
              s->name, (unsigned long)s->mux_val);
      return HK_EINVAL;
    }
    if ((uint64_t)s->mux_val > low_mask(m->sig[muxer].len)) {
      hk_msgf(msg, "message %s signal %s: multiplexer value %lu does not fit the %u-bit switch %s", m->name,
              s->name, (unsigned long)s->mux_val, (unsigned)m->sig[muxer].len, m->sig[muxer].name);
      return HK_EINVAL;
    }
  }
  /* signals present in the same frame must not share a bit */
  for (int i = 0; i < m->nsig; i++)
    for (int k = 0; k < i; k++) {
      const hk_can_sig *a = &m->sig[i], *b = &m->sig[k];
      if (a->mux == HK_CAN_MUXED && b->mux == HK_CAN_MUXED && a->mux_val != b->mux_val) continue;
      if (hk_can_sig_overlap(a, b)) {
        hk_msgf(msg, "message %s: signals %s and %s share bits", m->name, nm(b->name), nm(a->name));
        return HK_EINVAL;
      }
    }
  return HK_OK;
}

/* ---- pack and unpack --------------------------------------------------------------------- */

void hk_can_frame_zero(const hk_can_msg *m, uint8_t *data) { memset(data, 0, m->len); }

static void count_tx(hk_can_counts *c, unsigned f) {
  if (!c) return;
  if (f & 1u) c->tx_clamp_phys++;
  if (f & 2u) c->tx_clamp_raw++;
  if (f & 4u) c->tx_nan++;
}

/* raw bits for signal i: from phys, or on NaN its previous bits in data */
static uint64_t tx_raw(const hk_can_msg *m, int i, const double *phys, const uint8_t *data, hk_can_counts *c,
                       int *bad) {
  unsigned f;
  uint64_t raw = hk_can_phys_to_raw(&m->sig[i], phys[i], &f);
  if (f & 4u) raw = hk_can_raw_get(&m->sig[i], data);
  count_tx(c, f);
  if (f) (*bad)++;
  return raw;
}

int hk_can_pack(const hk_can_msg *m, const double *phys, uint8_t *data, hk_can_counts *c) {
  uint8_t out[HK_CAN_MAX_LEN];
  int bad = 0, muxer = hk_can_msg_muxer(m);
  uint64_t muxval = 0;
  memset(out, 0, m->len);
  if (muxer >= 0) {
    muxval = tx_raw(m, muxer, phys, data, c, &bad);
    hk_can_raw_put(&m->sig[muxer], out, muxval);
  }
  for (int i = 0; i < m->nsig; i++) {
    const hk_can_sig *s = &m->sig[i];
    if (i == muxer || (s->mux == HK_CAN_MUXED && (uint64_t)s->mux_val != muxval)) continue;
    hk_can_raw_put(s, out, tx_raw(m, i, phys, data, c, &bad));
  }
  memcpy(data, out, m->len);
  return bad;
}

int hk_can_unpack(const hk_can_msg *m, const uint8_t *data, size_t len, double *phys, uint8_t *got,
                  hk_can_counts *c) {
  if (len < m->len) {
    if (c) c->rx_short++;
    return -1;
  }
  int muxer = hk_can_msg_muxer(m), n = 0;
  uint64_t muxval = muxer >= 0 ? hk_can_raw_get(&m->sig[muxer], data) : 0;
  for (int i = 0; i < m->nsig; i++) {
    const hk_can_sig *s = &m->sig[i];
    if (got) got[i] = 0;
    if (s->mux == HK_CAN_MUXED && (uint64_t)s->mux_val != muxval) continue;
    double v = hk_can_raw_to_phys(s, hk_can_raw_get(s, data));
    if (v != v) {
      if (c) c->rx_nan++;
      continue;
    }
    if (s->min < s->max && (v < s->min || v > s->max)) {
      /* the code nearest a bound may decode a rounding error past it: that is the bound, not
       * a saturation; only values more than half a raw step outside count */
      double over = v < s->min ? s->min - v : v - s->max;
      v = v < s->min ? s->min : s->max;
      if (c && (s->type >= HK_CAN_FLOAT32 || over > 0.5 * s->scale)) c->rx_clamp++;
    }
    phys[i] = v;
    if (got) got[i] = 1;
    n++;
  }
  return n;
}

void hk_can_counts_add(hk_can_counts *a, const hk_can_counts *b) {
  a->tx_clamp_phys += b->tx_clamp_phys;
  a->tx_clamp_raw += b->tx_clamp_raw;
  a->tx_nan += b->tx_nan;
  a->rx_clamp += b->rx_clamp;
  a->rx_nan += b->rx_nan;
  a->rx_short += b->rx_short;
}
