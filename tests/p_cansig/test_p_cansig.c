/* test_p_cansig - DBC signal packing (ports/socketcan/hk_can_sig.h) and the CAN mapping
 * (hk_can_map.h) on every build and target: frames worked out by hand from the DBC bit
 * numbering, every layout of layouts.dbc (tables from tools/dbc/hk_dbc2c.py) round-tripped with
 * random codes, saturation and refusals counted exactly, table checks naming message and signal,
 * the servo's default mapping and a DBC-imported one bound to the plant. The comparison against
 * cantools itself is cansig_xcheck.py (host double build).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hk_test.h"

#include "hk_can_map.h"
#include "layouts_gen.h"
#include "plants/plants.h"
#include "servo_ctl_gen.h"

static uint64_t rng = 0x243F6A8885A308D3u;
static uint64_t next(void) {
  uint64_t z = (rng += 0x9E3779B97F4A7C15u);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
  return z ^ (z >> 31);
}

static const hk_can_sig *sig_of(const hk_can_msg *m, const char *name) {
  int i = hk_can_msg_find(m, name);
  assert_true(i >= 0);
  return &m->sig[i];
}

static void zero_counts(hk_can_counts *c) { memset(c, 0, sizeof *c); }

/* ---- frames worked out by hand ---- */

static void test_known_frames(void **st) {
  (void)st;
  uint8_t d[8];
  /* Intel 1-bit signals at bit 0 and bit 63: byte 0 bit 0, byte 7 bit 7 */
  memset(d, 0, 8);
  hk_can_raw_put(sig_of(&hk_layouts_INTEL_EDGES, "first_bit"), d, 1);
  hk_can_raw_put(sig_of(&hk_layouts_INTEL_EDGES, "last_bit"), d, 1);
  const uint8_t intel_edges[8] = {0x01, 0, 0, 0, 0, 0, 0, 0x80};
  assert_memory_equal(d, intel_edges, 8);
  /* Motorola start 7 is the first bit on the wire (byte 0 MSB), start 56 the last (byte 7 LSB) */
  memset(d, 0, 8);
  hk_can_raw_put(sig_of(&hk_layouts_MOTO_EDGES, "first_bit"), d, 1);
  hk_can_raw_put(sig_of(&hk_layouts_MOTO_EDGES, "last_bit"), d, 1);
  const uint8_t moto_edges[8] = {0x80, 0, 0, 0, 0, 0, 0, 0x01};
  assert_memory_equal(d, moto_edges, 8);
  /* 0xABC as 12 bits: Intel from bit 1 (low 7 bits << 1 in byte 0, high 5 in byte 1);
   * Motorola from start 6 (high 7 bits in byte 0 bits 6..0, low 5 in byte 1 bits 7..3) */
  memset(d, 0, 8);
  hk_can_raw_put(sig_of(&hk_layouts_INTEL_EDGES, "cross12_s"), d, 0xABC);
  assert_int_equal(d[0], 0x78);
  assert_int_equal(d[1], 0x15);
  assert_int_equal(hk_can_raw_get(sig_of(&hk_layouts_INTEL_EDGES, "cross12_s"), d), 0xABC);
  memset(d, 0, 8);
  hk_can_raw_put(sig_of(&hk_layouts_MOTO_EDGES, "cross12_s"), d, 0xABC);
  assert_int_equal(d[0], 0x55);
  assert_int_equal(d[1], 0xE0);
  assert_int_equal(hk_can_raw_get(sig_of(&hk_layouts_MOTO_EDGES, "cross12_s"), d), 0xABC);
  /* 64 bits: Intel little-endian, Motorola from start 7 big-endian */
  const uint64_t v = 0x0123456789ABCDEFu;
  const uint8_t le[8] = {0xEF, 0xCD, 0xAB, 0x89, 0x67, 0x45, 0x23, 0x01};
  const uint8_t be[8] = {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  memset(d, 0, 8);
  hk_can_raw_put(&hk_layouts_INTEL_U64.sig[0], d, v);
  assert_memory_equal(d, le, 8);
  memset(d, 0, 8);
  hk_can_raw_put(&hk_layouts_MOTO_U64.sig[0], d, v);
  assert_memory_equal(d, be, 8);
  /* float32 1.5 = 0x3FC00000, Intel at bit 0 */
  double phys[2] = {1.5, 2.0};
  memset(d, 0, 8);
  assert_int_equal(hk_can_pack(&hk_layouts_FLOATS32, phys, d, NULL), 0);
  assert_int_equal(d[0], 0x00);
  assert_int_equal(d[2], 0xC0);
  assert_int_equal(d[3], 0x3F);
  /* f32_moto (0.5, 2): raw (2 - 2) / 0.5 = 0.0f, all zero bits in bytes 4..7 */
  assert_int_equal(d[4] | d[5] | d[6] | d[7], 0);
  /* signed 12 bits (0.5, -3): -1027 is the code -2048 = 0x800 */
  double e[7] = {0, -1027, 10, -100, 10, 0, 0};
  memset(d, 0, 8);
  assert_int_equal(hk_can_pack(&hk_layouts_INTEL_EDGES, e, d, NULL), 0);
  assert_int_equal(hk_can_raw_get(sig_of(&hk_layouts_INTEL_EDGES, "cross12_s"), d), 0x800);
}

/* ---- every layout: random codes round-trip ---- */

static void test_layouts_roundtrip(void **st) {
  (void)st;
  hk_msg msg;
  long codes = 0, frames = 0;
  for (int j = 0; j < HK_LAYOUTS_NMSG; j++) {
    const hk_can_msg *m = hk_layouts_msgs[j];
    assert_int_equal(hk_can_msg_check(m, &msg), HK_OK);
    int mx = hk_can_msg_muxer(m);
    for (long t = 0; t < HK_N(4000); t++) {
      uint8_t d[HK_CAN_MAX_LEN], bg[HK_CAN_MAX_LEN];
      double phys[HK_CAN_MAX_MSG_SIGS], back[HK_CAN_MAX_MSG_SIGS];
      uint8_t got[HK_CAN_MAX_MSG_SIGS];
      uint64_t raw[HK_CAN_MAX_MSG_SIGS];
      /* raw put/get on a random background: only the signal's own bits change */
      for (int k = 0; k < m->len; k++) bg[k] = (uint8_t)next();
      for (int i = 0; i < m->nsig; i++) {
        const hk_can_sig *s = &m->sig[i];
        uint64_t r = next() & (s->len >= 64 ? ~UINT64_C(0) : (UINT64_C(1) << s->len) - 1u);
        memcpy(d, bg, m->len);
        hk_can_raw_put(s, d, r);
        assert_true(hk_can_raw_get(s, d) == r);
        uint8_t ones[HK_CAN_MAX_LEN] = {0};
        hk_can_raw_put(s, ones, ~UINT64_C(0));
        for (int k = 0; k < m->len; k++) assert_int_equal(d[k] & ~ones[k], bg[k] & ~ones[k]);
      }
      /* pack codes within the range: unpack gives raw * scale + offset exactly */
      uint64_t muxval = 0;
      if (mx >= 0) {
        int pick = (int)(next() % m->nsig);
        muxval = m->sig[pick].mux == HK_CAN_MUXED ? m->sig[pick].mux_val : next() % 4u;
      }
      for (int i = 0; i < m->nsig; i++) {
        const hk_can_sig *s = &m->sig[i];
        uint64_t r = next() & (s->len >= 64 ? ~UINT64_C(0) : (UINT64_C(1) << s->len) - 1u);
        if (i == mx) r = muxval;
        if (s->type == HK_CAN_FLOAT32 && ((r >> 23) & 0xFFu) == 0xFFu) r &= ~(UINT64_C(1) << 30);
        if (s->type == HK_CAN_FLOAT64 && ((r >> 52) & 0x7FFu) == 0x7FFu) r &= ~(UINT64_C(1) << 62);
        phys[i] = hk_can_raw_to_phys(s, r);
        if (s->min < s->max && (phys[i] < s->min || phys[i] > s->max) && s->type <= HK_CAN_SIGNED) {
          /* inside the range: the code of the lower bound */
          unsigned f;
          r = hk_can_phys_to_raw(s, s->min, &f);
          phys[i] = hk_can_raw_to_phys(s, r);
        }
        raw[i] = r;
      }
      memset(d, 0, m->len);
      hk_can_counts c;
      zero_counts(&c);
      int bad = hk_can_pack(m, phys, d, &c);
      int n = hk_can_unpack(m, d, m->len, back, got, &c);
      for (int i = 0; i < m->nsig; i++) {
        int on = hk_can_sig_active(m, i, muxval);
        assert_int_equal(got[i], on);
        if (!on) continue;
        const hk_can_sig *s = &m->sig[i];
        double want = phys[i];
        if (s->min < s->max && (want < s->min || want > s->max)) continue; /* float outside: clamped */
        if (!(back[i] == want)) fail_msg("%s.%s: raw %llx packed %a unpacked %a", m->name, s->name,
                                         (unsigned long long)raw[i], want, back[i]);
        codes++;
      }
      (void)bad;
      (void)n;
      frames++;
    }
  }
  printf("layouts: %d messages, %ld frames, %ld codes round-tripped exactly\n", HK_LAYOUTS_NMSG, frames, codes);
}

/* ---- saturation, rounding and refusals, counted ---- */

static void test_saturation(void **st) {
  (void)st;
  const hk_can_msg *m = &hk_layouts_INTEL_EDGES;
  const hk_can_sig *u7 = sig_of(m, "u7"), *u18 = sig_of(m, "u18"), *c12 = sig_of(m, "cross12_s");
  unsigned f;
  /* physical range [10, 100]: clamped, flagged as a physical clamp */
  assert_int_equal(hk_can_phys_to_raw(u7, 200, &f), 100);
  assert_int_equal(f, 1);
  assert_int_equal(hk_can_phys_to_raw(u7, 5, &f), 10);
  assert_int_equal(f, 1);
  assert_int_equal(hk_can_phys_to_raw(u7, (double)INFINITY, &f), 100);
  assert_int_equal(f, 1);
  assert_int_equal(hk_can_phys_to_raw(u7, 99.4, &f), 99);
  assert_int_equal(f, 0);
  /* no range: the raw range [0, 2^18 - 1] */
  assert_int_equal(hk_can_phys_to_raw(u18, 262144, &f), 262143);
  assert_int_equal(f, 2);
  assert_int_equal(hk_can_phys_to_raw(u18, 262143.49, &f), 262143);
  assert_int_equal(f, 0);
  assert_int_equal(hk_can_phys_to_raw(u18, 262143.5, &f), 262143); /* rounds to 2^18: clamped */
  assert_int_equal(f, 2);
  assert_int_equal(hk_can_phys_to_raw(u18, -0.5, &f), 0); /* rounds to -1: clamped */
  assert_int_equal(f, 2);
  assert_int_equal(hk_can_phys_to_raw(u18, -0.49, &f), 0);
  assert_int_equal(f, 0);
  /* ties away from zero: (v + 3) / 0.5 = +-2.5 -> +-3 */
  assert_int_equal(hk_can_phys_to_raw(c12, -1.75, &f), 3);
  assert_int_equal(hk_can_phys_to_raw(c12, -4.25, &f), 0xFFD);
  assert_int_equal(hk_can_phys_to_raw(c12, 2000, &f), 0x7FF);
  assert_int_equal(f, 2);
  assert_int_equal(hk_can_phys_to_raw(c12, -2000, &f), 0x800);
  assert_int_equal(f, 2);
  /* 64-bit edges */
  const hk_can_sig *u64 = &hk_layouts_INTEL_U64.sig[0], *s64 = &hk_layouts_INTEL_S64.sig[0];
  assert_true(hk_can_phys_to_raw(u64, 18446744073709551616.0, &f) == ~UINT64_C(0) && f == 2);
  assert_true(hk_can_phys_to_raw(u64, 18446744073709549568.0, &f) == 0xFFFFFFFFFFFFF800u && f == 0);
  assert_true(hk_can_phys_to_raw(s64, 1e30, &f) == 0x7FFFFFFFFFFFFFFFu && f == 2);
  assert_true(hk_can_phys_to_raw(s64, -1e30, &f) == 0x8000000000000000u && f == 2);
  assert_true(hk_can_phys_to_raw(s64, -9223372036854775808.0, &f) == 0x8000000000000000u && f == 0);
  assert_true(hk_can_raw_to_phys(s64, 0x8000000000000000u) == -9223372036854775808.0);
  /* floats: beyond the finite range (no DBC range): the largest finite, counted as raw */
  const hk_can_sig *f64 = &hk_layouts_FLOAT64_INTEL.sig[0], *f32 = sig_of(&hk_layouts_FLOATS32, "f32_intel");
  uint64_t r = hk_can_phys_to_raw(f64, (double)INFINITY, &f);
  double x;
  memcpy(&x, &r, sizeof x);
  assert_true(x == DBL_MAX && f == 2);
  r = hk_can_phys_to_raw(f32, 1e39, &f);
  assert_true(r == 0x7F7FFFFFu && f == 2);
  r = hk_can_phys_to_raw(f32, -(double)INFINITY, &f);
  assert_true(r == 0xFF7FFFFFu && f == 2);
  /* NaN: flag 4 */
  hk_can_phys_to_raw(f32, (double)NAN, &f);
  assert_int_equal(f, 4);

  /* counted by hk_can_pack; NaN keeps the previous bits, 0 on a zeroed buffer */
  uint8_t d[8];
  hk_can_frame_zero(m, d);
  hk_can_counts c;
  zero_counts(&c);
  double v[7] = {1, 10, 50, 0, 10, 1234, 0};
  assert_int_equal(hk_can_pack(m, v, d, &c), 0);
  v[5] = (double)NAN;
  v[2] = 1e9;
  v[1] = -1e9;
  assert_int_equal(hk_can_pack(m, v, d, &c), 3);
  assert_int_equal(c.tx_nan, 1);
  assert_int_equal(c.tx_clamp_phys, 1);
  assert_int_equal(c.tx_clamp_raw, 1);
  assert_int_equal(hk_can_raw_get(u18, d), 1234);
  assert_int_equal(hk_can_raw_get(u7, d), 100);
  hk_can_frame_zero(m, d);
  hk_can_pack(m, v, d, &c);
  assert_int_equal(hk_can_raw_get(u18, d), 0);
  assert_int_equal(c.tx_nan, 2);

  /* unpack: short frames refused and counted, nothing written */
  double out[7] = {-1, -1, -1, -1, -1, -1, -1};
  zero_counts(&c);
  assert_int_equal(hk_can_unpack(m, d, 7, out, NULL, &c), -1);
  assert_int_equal(c.rx_short, 1);
  for (int i = 0; i < 7; i++) assert_true(out[i] == -1);
  assert_int_equal(hk_can_unpack(&hk_layouts_FD64, d, 8, out, NULL, &c), -1);
  assert_int_equal(c.rx_short, 2);
  /* longer frames (CAN FD padding) are accepted */
  uint8_t d12[12] = {0};
  memcpy(d12, d, 8);
  assert_int_equal(hk_can_unpack(m, d12, 12, out, NULL, &c), 7);
  /* a code outside [min, max] is clamped and counted */
  hk_can_raw_put(u7, d, 127);
  assert_int_equal(hk_can_unpack(m, d, 8, out, NULL, &c), 7);
  assert_true(out[2] == 100);
  assert_int_equal(c.rx_clamp, 1);
  /* a float holding NaN is refused, its value left alone */
  uint8_t fd[8] = {0x00, 0x00, 0xC0, 0x7F, 0, 0, 0, 0}; /* f32_intel = quiet NaN */
  double fv[2] = {7, 7};
  uint8_t got[2];
  zero_counts(&c);
  assert_int_equal(hk_can_unpack(&hk_layouts_FLOATS32, fd, 8, fv, got, &c), 1);
  assert_int_equal(c.rx_nan, 1);
  assert_true(fv[0] == 7 && got[0] == 0 && got[1] == 1);
  /* the code nearest a bound off the grid: clamped without counting (within half a step) */
  static const hk_can_sig tol_sig[] = {
      {"t", "", 0, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_PLAIN, 0, 0.1, 0, 0, 10.07},
      {"u", "", 8, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_PLAIN, 0, 0.1, 0, 0, 10.04}};
  static const hk_can_msg tol = {"TOL", 1, 0, 0, 2, 2, tol_sig};
  uint8_t td[2] = {101, 101};
  double tv[2];
  zero_counts(&c);
  hk_can_unpack(&tol, td, 2, tv, NULL, &c);
  assert_true(tv[0] == 10.07 && tv[1] == 10.04);
  assert_int_equal(c.rx_clamp, 1);
  hk_can_counts sum;
  zero_counts(&sum);
  hk_can_counts_add(&sum, &c);
  hk_can_counts_add(&sum, &c);
  assert_int_equal(sum.rx_clamp, 2);
}

/* ---- multiplexing ---- */

static void test_mux(void **st) {
  (void)st;
  const hk_can_msg *m = &hk_layouts_MUXED;
  /* sel, plain8, m0_a, m0_b, m1_moto, m2_f32, m15_bit */
  double v[7] = {1, 200, -5, 77, 123.45, 2.5, 1};
  uint8_t d[8], got[7];
  hk_can_frame_zero(m, d);
  assert_int_equal(hk_can_pack(m, v, d, NULL), 0);
  /* only the switch, the plain signal and m1's signal are in the frame */
  uint8_t only[8] = {0};
  hk_can_raw_put(sig_of(m, "sel"), only, 1);
  hk_can_raw_put(sig_of(m, "plain8"), only, 200);
  unsigned f;
  hk_can_raw_put(sig_of(m, "m1_moto"), only, hk_can_phys_to_raw(sig_of(m, "m1_moto"), 123.45, &f));
  assert_memory_equal(d, only, 8);
  double out[7] = {0};
  assert_int_equal(hk_can_unpack(m, d, 8, out, got, NULL), 3);
  const uint8_t want1[7] = {1, 1, 0, 0, 1, 0, 0};
  assert_memory_equal(got, want1, 7);
  /* a switch value no signal has: the plain ones only */
  v[0] = 7;
  hk_can_pack(m, v, d, NULL);
  assert_int_equal(hk_can_unpack(m, d, 8, out, got, NULL), 2);
  v[0] = 15;
  hk_can_pack(m, v, d, NULL);
  assert_int_equal(hk_can_unpack(m, d, 8, out, got, NULL), 3);
  assert_true(got[6] && out[6] == 1 && d[7] == (0x80 | 0x00 /* m15_bit at bit 63 */));
  /* FD multiplexed, 12 bytes, switch 200: the 64-bit Motorola signal */
  const hk_can_msg *fm = &hk_layouts_FD_MUX;
  double fv[4] = {200, 1, 2, -123456789};
  uint8_t fdd[12] = {0}, fg[4];
  hk_can_pack(fm, fv, fdd, NULL);
  double fo[4] = {0};
  assert_int_equal(hk_can_unpack(fm, fdd, 12, fo, fg, NULL), 2);
  assert_true(fg[0] && !fg[1] && !fg[2] && fg[3] && fo[3] == -123456789);
}

/* ---- table checks name message and signal ---- */

static void check_refused(const hk_can_msg *m, const char *w1, const char *w2) {
  hk_msg msg = {{0}};
  assert_int_not_equal(hk_can_msg_check(m, &msg), HK_OK);
  if (!strstr(msg.text, w1) || (w2 && !strstr(msg.text, w2))) fail_msg("message '%s' lacks %s / %s", msg.text, w1, w2);
  printf("refused: %s\n", msg.text);
}

#define SIG(n, st, ln, o, t, mx, mv, sc) {n, "", st, ln, o, t, mx, mv, sc, 0, 0, 0}

static void test_check(void **st) {
  (void)st;
  static const hk_can_sig ov[] = {SIG("a", 0, 12, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1),
                                  SIG("b", 11, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_ov = {"OVER", 1, 0, 0, 8, 2, ov};
  check_refused(&m_ov, "OVER", "share bits");
  static const hk_can_sig out_i[] = {SIG("far", 60, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_out_i = {"OUTI", 1, 0, 0, 8, 1, out_i};
  check_refused(&m_out_i, "OUTI", "far");
  /* Motorola start 0 runs on into byte 1: a 1-byte message cannot hold 2 bits from there */
  static const hk_can_sig out_m[] = {SIG("m2", 0, 2, HK_CAN_MOTOROLA, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_out_m = {"OUTM", 1, 0, 0, 1, 1, out_m};
  check_refused(&m_out_m, "OUTM", "m2");
  static const hk_can_sig f16[] = {SIG("half", 0, 16, HK_CAN_INTEL, HK_CAN_FLOAT32, 0, 0, 1)};
  static const hk_can_msg m_f16 = {"F16", 1, 0, 0, 8, 1, f16};
  check_refused(&m_f16, "F16", "half");
  static const hk_can_sig z[] = {SIG("zs", 0, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 0)};
  static const hk_can_msg m_z = {"ZERO", 1, 0, 0, 8, 1, z};
  check_refused(&m_z, "ZERO", "zs");
  static const hk_can_sig two[] = {SIG("s1", 0, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXER, 0, 1),
                                   SIG("s2", 4, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXER, 0, 1)};
  static const hk_can_msg m_two = {"TWOMUX", 1, 0, 0, 8, 2, two};
  check_refused(&m_two, "TWOMUX", "s2");
  static const hk_can_sig orphan[] = {SIG("o", 0, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 1, 1)};
  static const hk_can_msg m_orphan = {"ORPHAN", 1, 0, 0, 8, 1, orphan};
  check_refused(&m_orphan, "ORPHAN", "o");
  static const hk_can_sig big[] = {SIG("sw", 0, 2, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXER, 0, 1),
                                   SIG("m9", 8, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 9, 1)};
  static const hk_can_msg m_big = {"BIGMUX", 1, 0, 0, 8, 2, big};
  check_refused(&m_big, "BIGMUX", "m9");
  static const hk_can_sig smux[] = {SIG("ss", 0, 4, HK_CAN_INTEL, HK_CAN_SIGNED, HK_CAN_MUXER, 0, 1)};
  static const hk_can_msg m_smux = {"SMUX", 1, 0, 0, 8, 1, smux};
  check_refused(&m_smux, "SMUX", "ss");
  static const hk_can_sig ok1[] = {SIG("k", 0, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_long = {"LONG12", 1, 0, 0, 12, 1, ok1};
  check_refused(&m_long, "LONG12", "CAN FD");
  static const hk_can_msg m_id = {"WIDEID", 0x800, 0, 0, 8, 1, ok1};
  check_refused(&m_id, "WIDEID", "11");
  static const hk_can_msg m_eid = {"WIDEEID", 0x20000000, 1, 0, 8, 1, ok1};
  check_refused(&m_eid, "WIDEEID", "29");
  static const hk_can_sig dup[] = {SIG("d", 0, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1),
                                   SIG("d", 4, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_dup = {"DUP", 1, 0, 0, 8, 2, dup};
  check_refused(&m_dup, "DUP", "twice");
  static const hk_can_sig l0[] = {SIG("nil", 0, 0, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_l0 = {"LEN0", 1, 0, 0, 8, 1, l0};
  check_refused(&m_l0, "LEN0", "nil");
  static const hk_can_sig l65[] = {SIG("w65", 0, 65, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1)};
  static const hk_can_msg m_l65 = {"LEN65", 1, 0, 1, 16, 1, l65};
  check_refused(&m_l65, "LEN65", "w65");
  static const hk_can_sig rng_bad[] = {{"r", "", 0, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, 0, 0, 1, 0, 5, 1}};
  static const hk_can_msg m_rng = {"RANGE", 1, 0, 0, 8, 1, rng_bad};
  check_refused(&m_rng, "RANGE", "r");
  /* muxed signals of different values may share bits; of one value they may not */
  static const hk_can_sig mx_ok[] = {SIG("sw", 0, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXER, 0, 1),
                                     SIG("a1", 8, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 1, 1),
                                     SIG("a2", 8, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 2, 1)};
  static const hk_can_msg m_mx_ok = {"MUXOK", 1, 0, 0, 8, 3, mx_ok};
  hk_msg msg;
  assert_int_equal(hk_can_msg_check(&m_mx_ok, &msg), HK_OK);
  static const hk_can_sig mx_bad[] = {SIG("sw", 0, 4, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXER, 0, 1),
                                      SIG("b1", 8, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 1, 1),
                                      SIG("b2", 12, 8, HK_CAN_INTEL, HK_CAN_UNSIGNED, HK_CAN_MUXED, 1, 1)};
  static const hk_can_msg m_mx_bad = {"MUXBAD", 1, 0, 0, 8, 3, mx_bad};
  check_refused(&m_mx_bad, "MUXBAD", "b2");
}

/* ---- mappings on the servo plant ---- */

static hk_system sys;
static hk_can_map map;

static void setup_servo(void) {
  const hk_plant *p = hk_plant_find("servo");
  assert_non_null(p);
  assert_int_equal(hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP), HK_OK);
}

static void test_default_map(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  assert_int_equal(hk_can_map_default(&map, &sys, "servo", NULL, &msg), HK_OK);
  /* 1 input in one RX frame, 9 outputs two per classic frame: 5 TX frames */
  assert_int_equal(map.nframe, 6);
  assert_int_equal(map.frame[0].dir, HK_CAN_RX);
  assert_int_equal(map.frame[0].msg->id, 0x100);
  assert_int_equal(map.frame[0].timeout_us, 100000);
  assert_int_equal(map.frame[5].msg->id, 0x105);
  assert_int_equal(map.frame[5].msg->len, 4);
  assert_int_equal(hk_can_map_inputs(&map), 1);
  assert_int_equal(hk_can_map_find(&map, 0x100, 0, HK_CAN_RX), 0);
  assert_int_equal(hk_can_map_find(&map, 0x100, 1, HK_CAN_RX), -1);
  assert_int_equal(hk_can_map_find(&map, 0x101, 0, HK_CAN_TX), 1);
  /* the int32 count is carried exactly: scale 1, offset -2^31 */
  const hk_can_msg *m2 = map.frame[2].msg;
  const hk_can_sig *cnt = sig_of(m2, "count");
  assert_true(cnt->scale == 1.0 && cnt->offset == -2147483648.0);
  /* every output round-trips within one raw step; extremes and out-of-range values clamp */
  double out[HK_MAX_EXT], in[HK_MAX_EXT];
  uint8_t data[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN] = {{0}};
  double worst = 0;
  hk_can_counts c;
  zero_counts(&c);
  for (long t = 0; t < HK_N(2000); t++) {
    for (int e = 0; e < sys.n_ext_out; e++) out[e] = ((double)(next() >> 11) / 9007199254740992.0 - 0.5) * 2e4;
    out[2] = (double)(next() % 4294967296u) - 2147483648.0; /* the count: whole numbers */
    for (int f = 1; f < map.nframe; f++) {
      hk_can_map_tx(&map, f, out, data[f], &c);
      const hk_can_msg *m = map.frame[f].msg;
      double back[HK_CAN_MAX_MSG_SIGS];
      assert_int_equal(hk_can_unpack(m, data[f], m->len, back, NULL, &c), m->nsig);
      for (int k = 0; k < m->nsig; k++) {
        const hk_can_sig *s = &m->sig[k];
        int e = map.ext[map.ext0[f] + k];
        double want = out[e] < s->min ? s->min : out[e] > s->max ? s->max : out[e];
        double err = fabs(back[k] - want) / s->scale;
        if (err > worst) worst = err;
        assert_true(err <= 0.5 + 1e-6);
      }
    }
  }
  printf("servo default mapping: worst round trip %.4f raw steps; clamps counted %lu\n", worst,
         (unsigned long)c.tx_clamp_phys);
  assert_true(c.tx_clamp_phys > 0); /* theta_enc is +-pi, the random values +-1e4 */
  assert_int_equal(c.tx_clamp_raw + c.tx_nan + c.rx_short + c.rx_nan, 0);
  /* RX: the command, then its safe value */
  uint8_t rx[4];
  double u = 3.25;
  const hk_can_msg *rm = map.frame[0].msg;
  hk_can_pack(rm, &u, rx, NULL);
  uint32_t mask = 0;
  in[0] = 99;
  assert_int_equal(hk_can_map_rx(&map, 0, rx, 4, in, &mask, &c), 1);
  assert_true(fabs(in[0] - 3.25) <= rm->sig[0].scale && mask == 1);
  assert_int_equal(hk_can_map_rx(&map, 0, rx, 3, in, &mask, &c), -1);
  hk_can_map_safe(&map, 0, in, &mask);
  assert_true(in[0] == 0);
  /* options: FD packs 16 signals a frame; a base id near the top of 11 bits does not fit */
  hk_can_map_opts o;
  hk_can_map_opts_default(&o);
  o.fd = 1;
  assert_int_equal(hk_can_map_default(&map, &sys, "servo", &o, &msg), HK_OK);
  assert_int_equal(map.nframe, 2);
  assert_int_equal(map.frame[1].msg->len, 48); /* 36 bytes rounded up to a CAN FD length */
  hk_can_map_opts_default(&o);
  o.base_id = 0x7FE;
  assert_int_not_equal(hk_can_map_default(&map, &sys, "servo", &o, &msg), HK_OK);
  assert_non_null(strstr(msg.text, "servo_out1"));
  printf("refused: %s\n", msg.text);
  o.base_id = 0x18FF0000;
  assert_int_equal(hk_can_map_default(&map, &sys, "servo", &o, &msg), HK_OK);
  assert_true(map.frame[0].msg->ext && map.frame[5].msg->id == 0x18FF0005);
}

static void test_imported_map(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  assert_int_equal(hk_can_map_bind(&map, &sys, "servo", hk_servo_ctl_frames, HK_SERVO_CTL_NFRAME, &msg), HK_OK);
  assert_int_equal(hk_can_map_inputs(&map), 1);
  /* CMD: voltage_cmd (renamed to u_a, Motorola 16 bits, 1 mV), mode unmapped; 50 ms timeout,
   * GenSigStartValue 1500 mV as the safe value */
  int f = hk_can_map_find(&map, 512, 0, HK_CAN_RX);
  assert_int_equal(f, 0);
  assert_int_equal(map.frame[f].timeout_us, 50000);
  assert_int_equal(map.frame[f].period_us, 10000);
  double in[HK_MAX_EXT] = {0};
  hk_can_map_safe(&map, f, in, NULL);
  assert_true(in[0] == 1.5);
  uint8_t d[8] = {0x2E, 0xE0, 3, 0, 0, 0, 0, 0}; /* 0x2EE0 = 12000 mV: clamped to the DBC's 12 V */
  hk_can_counts c;
  zero_counts(&c);
  assert_int_equal(hk_can_map_rx(&map, f, d, 8, in, NULL, &c), 1);
  assert_true(in[0] == 12.0);
  d[0] = 0x80; /* -32768 mV: clamped to -12 V and counted */
  d[1] = 0x00;
  hk_can_map_rx(&map, f, d, 8, in, NULL, &c);
  assert_true(in[0] == -12.0 && c.rx_clamp == 1);
  /* CURRENT_MUX: the switch carries no plant signal, so pages 0 and 1 go out in turn */
  int g = hk_can_map_find(&map, 529, 0, HK_CAN_TX);
  assert_true(g >= 0);
  double out[HK_MAX_EXT] = {0};
  out[hk_sys_find_output(&sys, "i_meas")] = 1.25;
  out[hk_sys_find_output(&sys, "i_a")] = -2.5;
  out[hk_sys_find_output(&sys, "w_m")] = 314.0;
  uint8_t tx[8] = {0};
  for (int k = 0; k < 4; k++) {
    hk_can_map_tx(&map, g, out, tx, &c);
    assert_int_equal(tx[0], k % 2);
    double v[4];
    uint8_t got[4];
    hk_can_unpack(map.frame[g].msg, tx, 8, v, got, NULL);
    if (k % 2 == 0) assert_true(got[1] && v[1] == 1.25 && !got[2]);
    else assert_true(got[2] && v[2] == -2.5 && got[3] && v[3] == 314.0);
  }
  /* refusals: an unknown plant signal, an input fed twice */
  static const char *const bad_names[] = {"u_b", NULL};
  hk_can_frame_def bad = hk_servo_ctl_frames[0];
  bad.plant = bad_names;
  assert_int_equal(hk_can_map_bind(&map, &sys, "servo", &bad, 1, &msg), HK_ENOTFOUND);
  assert_non_null(strstr(msg.text, "voltage_cmd"));
  assert_non_null(strstr(msg.text, "u_b"));
  printf("refused: %s\n", msg.text);
  static const hk_can_sig twice_sig[] = {SIG("a", 0, 16, HK_CAN_INTEL, HK_CAN_SIGNED, 0, 0, 0.001),
                                         SIG("b", 16, 16, HK_CAN_INTEL, HK_CAN_SIGNED, 0, 0, 0.001)};
  static const hk_can_msg twice = {"TWICE", 0x300, 0, 0, 4, 2, twice_sig};
  static const char *const twice_names[] = {"u_a", "u_a"};
  hk_can_frame_def tw = {&twice, HK_CAN_RX, 1000, 0, twice_names, NULL};
  assert_int_equal(hk_can_map_bind(&map, &sys, "servo", &tw, 1, &msg), HK_EINVAL);
  assert_non_null(strstr(msg.text, "TWICE"));
  assert_non_null(strstr(msg.text, "b"));
  printf("refused: %s\n", msg.text);
  hk_can_frame_def dupid[2] = {hk_servo_ctl_frames[1], hk_servo_ctl_frames[1]};
  assert_int_equal(hk_can_map_bind(&map, &sys, "servo", dupid, 2, &msg), HK_EINVAL);
  printf("refused: %s\n", msg.text);
}

#ifndef __NEWLIB__
/* the DBC text (the cantools side checks what cantools makes of it: cansig_xcheck.py) */
static void test_dbc_write(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg;
  assert_int_equal(hk_can_map_default(&map, &sys, "servo", NULL, &msg), HK_OK);
  FILE *f = tmpfile();
  assert_non_null(f);
  assert_int_equal(hk_can_dbc_write(f, &map, "servo \"test\"", &msg), HK_OK);
  long n = ftell(f);
  rewind(f);
  static char text[32768];
  assert_true(n > 0 && n < (long)sizeof text);
  assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
  text[n] = 0;
  fclose(f);
  assert_non_null(strstr(text, "BU_: PLANT CONTROLLER"));
  assert_non_null(strstr(text, "BO_ 256 servo_in0: 4 CONTROLLER"));
  assert_non_null(strstr(text, " SG_ u_a : 0|32@1- (4.6566128752457969e-06,0) [-10000|10000] \"V\" PLANT"));
  assert_non_null(strstr(text, "BA_ \"GenMsgCycleTime\" BO_ 257 1;"));
  assert_non_null(strstr(text, "BA_ \"HkRxTimeout\" BO_ 256 100;"));
  assert_non_null(strstr(text, "CM_ \"servo 'test'\";")); /* quotes cannot end the string */
  assert_null(strstr(text, "VFrameFormat"));            /* classic: no FD attributes */
}
#endif

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_known_frames), cmocka_unit_test(test_layouts_roundtrip),
      cmocka_unit_test(test_saturation),   cmocka_unit_test(test_mux),
      cmocka_unit_test(test_check),        cmocka_unit_test(test_default_map),
      cmocka_unit_test(test_imported_map),
#ifndef __NEWLIB__
      cmocka_unit_test(test_dbc_write),
#endif
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
