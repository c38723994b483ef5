/* cansig_xcheck - the C side of the cantools cross check (cansig_xcheck.py drives it).
 *
 *   cansig_xcheck encode SEED N      for every message of the layout tables, N random frames
 *                                    packed by hk_can_pack: "E name hex v0 v1 ..." (values %a
 *                                    as given to the packer, "-" for a signal not in the frame)
 *   cansig_xcheck decode             reads "D name hex" lines, unpacks each with hk_can_unpack:
 *                                    "V name n v0 v1 ..." (n = signals written, -1 refused)
 *   cansig_xcheck servo-tx SEED N    the servo's default mapping: N random sets of outputs,
 *                                    every TX frame packed: "E name hex v0 ..."
 *   cansig_xcheck servo-rx           reads "D name hex", unpacks with the servo's mapping:
 *                                    "V name n v0 ..."
 *   cansig_xcheck dbc ARGS...        hilkit dbc ARGS (tools/hilkit/dbc.c, hk_cmd_dbc)
 * Random values: each signal's raw code drawn over its whole bit range (half the time inside
 * [min, max] when it has one), plus a fraction of a raw step so that packing must round; NaN
 * and +-Inf now and then; the multiplexer switch over its table values and a few others.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dbc.h"
#include "hk_can_map.h"
/* the tables hk_dbc2c.py wrote at build time (CMakeLists.txt), else the checked-in copy */
#ifdef HK_LAYOUTS_BUILD
#include "layouts_build.h"
#else
#include "layouts_gen.h"
#endif
#include "plants/plants.h"

static uint64_t rng = 0x9E3779B97F4A7C15u;
static uint64_t next(void) {
  uint64_t z = (rng += 0x9E3779B97F4A7C15u);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
  return z ^ (z >> 31);
}
static double unit(void) { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); }

static double rand_phys(const hk_can_sig *s) {
  uint64_t r = next();
  if (s->type == HK_CAN_FLOAT32 || s->type == HK_CAN_FLOAT64) {
    unsigned k = (unsigned)(next() % 64u);
    if (k == 0) return (double)NAN;
    if (k == 1) return (double)INFINITY;
    if (k == 2) return -(double)INFINITY;
    double raw;
    if (s->type == HK_CAN_FLOAT32) {
      uint32_t b = (uint32_t)r;
      float f;
      memcpy(&f, &b, sizeof f);
      if (f != f || f - f != 0.0f) f = 1.5f;
      raw = (double)f;
      if (k < 16) raw *= 1.0 + unit() * 1e-7; /* between floats: packing rounds */
    } else {
      memcpy(&raw, &r, sizeof raw);
      if (raw != raw || raw - raw != 0.0) raw = -2.25;
    }
    return raw * s->scale + s->offset;
  }
  uint64_t raw = s->len >= 64 ? r : r & ((UINT64_C(1) << s->len) - 1u);
  double v = hk_can_raw_to_phys(s, raw);
  if (s->min < s->max && (next() & 1u)) v = s->min + (s->max - s->min) * unit();
  unsigned k = (unsigned)(next() % 16u);
  if (k == 0) v += (unit() - 0.5) * s->scale; /* off the grid: packing rounds */
  else if (k == 1) v += 0.5 * s->scale;        /* half-way (ties away from zero) */
  else if (k == 2) v = (double)NAN;
  else if (k == 3) v = (next() & 1u) ? (double)INFINITY : -(double)INFINITY;
  else if (k == 4 && s->min < s->max) v = (next() & 1u) ? s->max + s->scale * 3 * unit() : s->min - s->scale * 3 * unit();
  return v;
}

static void print_hex(const uint8_t *d, unsigned n) {
  for (unsigned i = 0; i < n; i++) printf("%02x", d[i]);
  if (!n) printf("-");
}

static void print_vals(const hk_can_msg *m, const double *v, const uint8_t *on) {
  for (int i = 0; i < m->nsig; i++) {
    if (on[i]) printf(" %a", v[i]);
    else printf(" -");
  }
  printf("\n");
}

static int encode(unsigned long long seed, long n) {
  rng ^= seed * 0xD1B54A32D192ED03u;
  for (int j = 0; j < HK_LAYOUTS_NMSG; j++) {
    const hk_can_msg *m = hk_layouts_msgs[j];
    uint8_t data[HK_CAN_MAX_LEN];
    hk_can_frame_zero(m, data);
    for (long t = 0; t < n; t++) {
      double v[HK_CAN_MAX_MSG_SIGS];
      uint8_t on[HK_CAN_MAX_MSG_SIGS];
      int mx = hk_can_msg_muxer(m);
      uint64_t muxval = 0;
      if (mx >= 0) {
        /* a switch value some signal has (mostly) or any other */
        int pick = (int)(next() % (uint64_t)m->nsig);
        if (m->sig[pick].mux == HK_CAN_MUXED && (next() % 8u)) muxval = m->sig[pick].mux_val;
        else muxval = next() & ((UINT64_C(1) << m->sig[mx].len) - 1u);
      }
      for (int i = 0; i < m->nsig; i++) {
        v[i] = i == mx ? (double)muxval : rand_phys(&m->sig[i]);
        on[i] = (uint8_t)hk_can_sig_active(m, i, muxval);
      }
      /* NaN keeps the previous bits: print the frame that went in, then the one out */
      printf("P %s ", m->name);
      print_hex(data, m->len);
      printf("\n");
      hk_can_pack(m, v, data, NULL);
      printf("E %s ", m->name);
      print_hex(data, m->len);
      print_vals(m, v, on);
    }
  }
  return 0;
}

static int hexval(int c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/* "D name hex": fills name, data; returns the byte count or -1 */
static int read_frame(const char *line, char *name, size_t nlen, uint8_t *data) {
  char hex[160];
  if (sscanf(line, "D %63s %159s", name, hex) != 2 || nlen < 64) return -1;
  if (!strcmp(hex, "-")) return 0;
  size_t h = strlen(hex);
  if (h % 2 || h / 2 > HK_CAN_MAX_LEN) return -1;
  for (size_t i = 0; i < h / 2; i++) {
    int a = hexval(hex[2 * i]), b = hexval(hex[2 * i + 1]);
    if (a < 0 || b < 0) return -1;
    data[i] = (uint8_t)(a * 16 + b);
  }
  return (int)(h / 2);
}

static int decode(void) {
  char line[512], name[64];
  while (fgets(line, sizeof line, stdin)) {
    uint8_t data[HK_CAN_MAX_LEN];
    int len = read_frame(line, name, sizeof name, data);
    if (len < 0) continue;
    const hk_can_msg *m = NULL;
    for (int j = 0; j < HK_LAYOUTS_NMSG; j++)
      if (!strcmp(hk_layouts_msgs[j]->name, name)) m = hk_layouts_msgs[j];
    if (!m) {
      printf("V %s unknown\n", name);
      continue;
    }
    double v[HK_CAN_MAX_MSG_SIGS];
    uint8_t got[HK_CAN_MAX_MSG_SIGS] = {0};
    int n = hk_can_unpack(m, data, (size_t)len, v, got, NULL);
    printf("V %s %d", name, n);
    print_vals(m, v, got);
  }
  return 0;
}

/* ---- the servo's default mapping ---- */

static hk_system sys;
static hk_can_map map;

static int servo_setup(void) {
  const hk_plant *p = hk_plant_find("servo");
  hk_msg msg;
  if (!p || hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP) != HK_OK ||
      hk_can_map_default(&map, &sys, "servo", NULL, &msg) != HK_OK) {
    fprintf(stderr, "cansig_xcheck: servo mapping: %s\n", msg.text);
    return -1;
  }
  return 0;
}

static int servo_tx(unsigned long long seed, long n) {
  if (servo_setup()) return 1;
  rng ^= seed * 0xD1B54A32D192ED03u;
  uint8_t data[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN] = {{0}};
  for (long t = 0; t < n; t++) {
    double out[HK_MAX_EXT];
    for (int f = 0; f < map.nframe; f++) {
      if (map.frame[f].dir != HK_CAN_TX) continue;
      const hk_can_msg *m = map.frame[f].msg;
      for (int k = 0; k < m->nsig; k++) {
        const hk_can_sig *s = &m->sig[k];
        out[map.ext[map.ext0[f] + k]] = s->min + (s->max - s->min) * unit();
      }
    }
    for (int f = 0; f < map.nframe; f++) {
      if (map.frame[f].dir != HK_CAN_TX) continue;
      const hk_can_msg *m = map.frame[f].msg;
      double v[HK_CAN_MAX_MSG_SIGS];
      uint8_t on[HK_CAN_MAX_MSG_SIGS];
      for (int k = 0; k < m->nsig; k++) {
        v[k] = out[map.ext[map.ext0[f] + k]];
        on[k] = 1;
      }
      hk_can_map_tx(&map, f, out, data[f], NULL);
      printf("E %s ", m->name);
      print_hex(data[f], m->len);
      print_vals(m, v, on);
    }
  }
  return 0;
}

static int servo_rx(void) {
  if (servo_setup()) return 1;
  char line[512], name[64];
  while (fgets(line, sizeof line, stdin)) {
    uint8_t data[HK_CAN_MAX_LEN];
    int len = read_frame(line, name, sizeof name, data), f = -1;
    if (len < 0) continue;
    for (int g = 0; g < map.nframe; g++)
      if (!strcmp(map.frame[g].msg->name, name)) f = g;
    if (f < 0) {
      printf("V %s unknown\n", name);
      continue;
    }
    const hk_can_msg *m = map.frame[f].msg;
    double v[HK_CAN_MAX_MSG_SIGS];
    uint8_t got[HK_CAN_MAX_MSG_SIGS] = {0};
    int n = hk_can_unpack(m, data, (size_t)len, v, got, NULL);
    printf("V %s %d", name, n);
    print_vals(m, v, got);
  }
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 4 && !strcmp(argv[1], "encode")) return encode(strtoull(argv[2], NULL, 0), atol(argv[3]));
  if (argc >= 2 && !strcmp(argv[1], "decode")) return decode();
  if (argc >= 4 && !strcmp(argv[1], "servo-tx")) return servo_tx(strtoull(argv[2], NULL, 0), atol(argv[3]));
  if (argc >= 2 && !strcmp(argv[1], "servo-rx")) return servo_rx();
  if (argc >= 2 && !strcmp(argv[1], "dbc")) return hk_cmd_dbc(argc - 2, argv + 2);
  fprintf(stderr, "usage: cansig_xcheck encode SEED N | decode | servo-tx SEED N | servo-rx | dbc ARGS\n");
  return 2;
}
