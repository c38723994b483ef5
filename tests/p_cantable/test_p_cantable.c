/* test_p_cantable - the CAN mapping's text table (ports/socketcan/hk_can_table.h).
 *
 *   - the tables tools/dbc/hk_dbc2c.py --table wrote from tests/p_cansig's DBCs (layouts.table:
 *     every layout; servo_ctl.table: mapped to the servo) load into exactly the fields of the
 *     headers the same tool wrote from the same DBCs (tests/p_cansig/layouts_gen.h and servo_ctl_gen.h, compiled here),
 *     and pack and unpack byte for byte and bit for bit like them over thousands of random
 *     values (codes over the whole bit range, off the grid, half-way, outside [min, max], NaN,
 *     +-Inf), counters included; bound to the servo, hk_can_map_tx / _rx / _safe agree too;
 *   - a bench DBC with its own names renamed onto the servo's (servo_bench.table) binds, carries
 *     every input, and its command frame decodes to the closed-form value; a feedback-only DBC
 *     (servo_fb.table) binds with u_a reported as not carried;
 *   - every kind of malformed line is refused with "FILE:LINE:" and what is wrong, the table then
 *     empty; every capacity (frames, signals, string bytes, line length, signals per frame) is
 *     refused cleanly at its line, and the largest table that fits loads.
 * The cantools comparison of the loaded tables is test_p_cantable_cantools (tables_check.py).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hk_test.h"

#include "hk_can_table.h"
#include "layouts_gen.h"
#include "plants/plants.h"
#include "servo_ctl_gen.h"

#ifndef HK_CANTABLE_SRC
#error "HK_CANTABLE_SRC: the directory of the checked-in tables"
#endif

static hk_can_table tbl;
static hk_can_map map, map2;
static hk_system sys;

static const char *path_of(const char *file) {
  static char p[512];
  snprintf(p, sizeof p, "%s/%s", HK_CANTABLE_SRC, file);
  return p;
}

/* ---- random values (the rules' corners), as cansig_xcheck draws them ---- */

static uint64_t rng = 0x243F6A8885A308D3u;
static uint64_t next(void) {
  uint64_t z = (rng += 0x9E3779B97F4A7C15u);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
  return z ^ (z >> 31);
}
static double unit(void) { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); }

static double rand_phys(const hk_can_sig *s) {
  uint64_t r = next();
  unsigned k = (unsigned)(next() % 32u);
  if (k == 0) return (double)NAN;
  if (k == 1) return (next() & 1u) ? (double)INFINITY : -(double)INFINITY;
  if (s->type == HK_CAN_FLOAT32 || s->type == HK_CAN_FLOAT64) {
    double raw;
    if (s->type == HK_CAN_FLOAT32) {
      uint32_t b = (uint32_t)r;
      float f;
      memcpy(&f, &b, sizeof f);
      if (f != f || f - f != 0.0f) f = 0.75f;
      raw = (double)f * (k < 8 ? 1.0 + unit() * 1e-7 : 1.0);
    } else {
      memcpy(&raw, &r, sizeof raw);
      if (raw != raw || raw - raw != 0.0) raw = -2.25;
    }
    return raw * s->scale + s->offset;
  }
  uint64_t raw = s->len >= 64 ? r : r & ((UINT64_C(1) << s->len) - 1u);
  double v = hk_can_raw_to_phys(s, raw);
  if (s->min < s->max && (next() & 1u)) v = s->min + (s->max - s->min) * unit();
  if (k == 2) v += (unit() - 0.5) * s->scale;
  else if (k == 3) v += 0.5 * s->scale;
  else if (k == 4 && s->min < s->max) v = (next() & 1u) ? s->max + 3 * s->scale * unit() : s->min - 3 * s->scale * unit();
  return v;
}

/* ---- field by field ---- */

static int same_num(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static void same_str(const char *a, const char *b, const char *what) {
  if (!a || !b) {
    if (a != b) fail_msg("%s: %s vs %s", what, a ? a : "NULL", b ? b : "NULL");
    return;
  }
  if (strcmp(a, b)) fail_msg("%s: '%s' vs '%s'", what, a, b);
}

static void same_msg(const hk_can_msg *a, const hk_can_msg *b) {
  same_str(a->name, b->name, "message name");
  assert_int_equal(a->id, b->id);
  assert_int_equal(a->ext, b->ext);
  assert_int_equal(a->fd, b->fd);
  assert_int_equal(a->len, b->len);
  assert_int_equal(a->nsig, b->nsig);
  for (int k = 0; k < a->nsig; k++) {
    const hk_can_sig *x = &a->sig[k], *y = &b->sig[k];
    same_str(x->name, y->name, "signal name");
    same_str(x->unit, y->unit, x->name);
    assert_int_equal(x->start, y->start);
    assert_int_equal(x->len, y->len);
    assert_int_equal(x->order, y->order);
    assert_int_equal(x->type, y->type);
    assert_int_equal(x->mux, y->mux);
    assert_int_equal(x->mux_val, y->mux_val);
    if (!same_num(x->scale, y->scale) || !same_num(x->offset, y->offset) || !same_num(x->min, y->min) ||
        !same_num(x->max, y->max))
      fail_msg("%s.%s: numbers differ: %a %a %a %a vs %a %a %a %a", a->name, x->name, x->scale, x->offset, x->min,
               x->max, y->scale, y->offset, y->min, y->max);
  }
}

static void same_frame(const hk_can_frame_def *a, const hk_can_frame_def *b) {
  same_msg(a->msg, b->msg);
  assert_int_equal(a->dir, b->dir);
  assert_int_equal(a->period_us, b->period_us);
  assert_int_equal(a->timeout_us, b->timeout_us);
  for (int k = 0; k < a->msg->nsig; k++) {
    same_str(a->plant[k], b->plant[k], a->msg->sig[k].name);
    if (!same_num(a->safe[k], b->safe[k])) fail_msg("%s: safe %a vs %a", a->msg->sig[k].name, a->safe[k], b->safe[k]);
  }
}

static int same_counts(const hk_can_counts *a, const hk_can_counts *b) { return !memcmp(a, b, sizeof *a); }

/* N random frames packed by both layouts, N random byte strings unpacked by both */
static unsigned long pack_both(const hk_can_msg *a, const hk_can_msg *b, long n, unsigned long *values) {
  uint8_t da[HK_CAN_MAX_LEN], db[HK_CAN_MAX_LEN];
  hk_can_counts ca, cb;
  memset(&ca, 0, sizeof ca);
  memset(&cb, 0, sizeof cb);
  hk_can_frame_zero(a, da);
  hk_can_frame_zero(b, db);
  unsigned long frames = 0;
  int mx = hk_can_msg_muxer(a);
  for (long t = 0; t < n; t++) {
    double v[HK_CAN_MAX_MSG_SIGS];
    for (int i = 0; i < a->nsig; i++) v[i] = rand_phys(&a->sig[i]);
    if (mx >= 0) {
      int pick = (int)(next() % (uint64_t)a->nsig);
      v[mx] = (double)(a->sig[pick].mux == HK_CAN_MUXED && (next() % 8u) ? a->sig[pick].mux_val
                                                                       : (next() & ((UINT64_C(1) << a->sig[mx].len) - 1u)));
    }
    int ra = hk_can_pack(a, v, da, &ca), rb = hk_can_pack(b, v, db, &cb);
    assert_int_equal(ra, rb);
    if (memcmp(da, db, a->len)) fail_msg("%s: packed frames differ at %ld", a->name, t);
    /* unpack: the packed frame, random bytes, now and then one byte short */
    uint8_t raw[HK_CAN_MAX_LEN];
    for (int i = 0; i < HK_CAN_MAX_LEN; i++) raw[i] = (uint8_t)next();
    const uint8_t *src = (t & 1) ? raw : da;
    size_t len = a->len > 0 && next() % 50u == 0 ? a->len - 1u : a->len;
    double pa[HK_CAN_MAX_MSG_SIGS], pb[HK_CAN_MAX_MSG_SIGS];
    uint8_t ga[HK_CAN_MAX_MSG_SIGS] = {0}, gb[HK_CAN_MAX_MSG_SIGS] = {0};
    int ua = hk_can_unpack(a, src, len, pa, ga, &ca), ub = hk_can_unpack(b, src, len, pb, gb, &cb);
    assert_int_equal(ua, ub);
    for (int i = 0; i < a->nsig && ua >= 0; i++) {
      assert_int_equal(ga[i], gb[i]);
      if (ga[i]) {
        if (!same_num(pa[i], pb[i])) fail_msg("%s.%s: unpacked %a vs %a", a->name, a->sig[i].name, pa[i], pb[i]);
        (*values)++;
      }
    }
    frames++;
  }
  assert_true(same_counts(&ca, &cb));
  return frames;
}

/* ---- the layouts ---- */

static void test_layouts(void **st) {
  (void)st;
  hk_msg msg = {{0}};
  hk_status s = hk_can_table_load(&tbl, path_of("layouts.table"), &msg);
  if (s != HK_OK) fail_msg("%s", msg.text);
  assert_int_equal(tbl.nframe, HK_LAYOUTS_NMSG);
  assert_int_equal(tbl.nframe, HK_LAYOUTS_NFRAME);
  assert_string_equal(tbl.plant, "");
  unsigned long frames = 0, values = 0;
  long n = HK_N(3000);
  for (int j = 0; j < tbl.nframe; j++) {
    same_frame(&tbl.frame[j], &hk_layouts_frames[j]);
    same_msg(tbl.frame[j].msg, hk_layouts_msgs[j]);
    frames += pack_both(tbl.frame[j].msg, hk_layouts_msgs[j], n, &values);
  }
  printf("layouts.table: %d frames, %d signals, %lu text bytes; %lu frames packed and unpacked by the loaded and"
         " the compiled tables: bytes identical, %lu values bit for bit, counters equal\n",
         tbl.nframe, tbl.nsig, (unsigned long)tbl.ntext, frames, values);
}

/* ---- the servo mappings ---- */

static void setup_servo(void) {
  const hk_plant *p = hk_plant_find("servo");
  assert_non_null(p);
  assert_int_equal(hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP), HK_OK);
}

static void test_servo_ctl(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  if (hk_can_table_load(&tbl, path_of("servo_ctl.table"), &msg) != HK_OK) fail_msg("%s", msg.text);
  assert_string_equal(tbl.plant, "servo");
  assert_int_equal(tbl.nframe, HK_SERVO_CTL_NFRAME);
  unsigned long frames = 0, values = 0;
  for (int j = 0; j < tbl.nframe; j++) {
    same_frame(&tbl.frame[j], &hk_servo_ctl_frames[j]);
    frames += pack_both(tbl.frame[j].msg, hk_servo_ctl_msgs[j], HK_N(3000), &values);
  }
  if (hk_can_table_bind(&tbl, &map, &sys, "servo", &msg) != HK_OK) fail_msg("%s", msg.text);
  printf("bind: %s\n", msg.text);
  assert_non_null(strstr(msg.text, "every input carried"));
  assert_int_equal(hk_can_table_uncarried(&map, &sys), 0);
  assert_int_equal(hk_can_map_bind(&map2, &sys, "servo", hk_servo_ctl_frames, HK_SERVO_CTL_NFRAME, &msg), HK_OK);
  assert_int_equal(map.inputs, map2.inputs);
  assert_memory_equal(map.ext, map2.ext, sizeof map.ext);
  /* the mapping's real-time calls, both ways, the multiplexed frame's round robin included */
  static uint8_t da[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN], db[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN];
  hk_can_counts ca, cb;
  memset(&ca, 0, sizeof ca);
  memset(&cb, 0, sizeof cb);
  long n = HK_N(5000);
  for (long t = 0; t < n; t++) {
    double out[HK_MAX_EXT], ia[HK_MAX_EXT] = {0}, ib[HK_MAX_EXT] = {0};
    for (int e = 0; e < sys.n_ext_out; e++) out[e] = (unit() - 0.5) * 80.0;
    if (t % 17 == 0) out[t % sys.n_ext_out] = (double)NAN;
    for (int f = 0; f < map.nframe; f++) {
      uint32_t ma = 0, mb = 0;
      if (map.frame[f].dir == HK_CAN_TX) {
        assert_int_equal(hk_can_map_tx(&map, f, out, da[f], &ca), hk_can_map_tx(&map2, f, out, db[f], &cb));
        assert_memory_equal(da[f], db[f], map.frame[f].msg->len);
        frames++;
        continue;
      }
      for (int i = 0; i < HK_CAN_MAX_LEN; i++) da[f][i] = (uint8_t)next();
      assert_int_equal(hk_can_map_rx(&map, f, da[f], map.frame[f].msg->len, ia, &ma, &ca),
                       hk_can_map_rx(&map2, f, da[f], map.frame[f].msg->len, ib, &mb, &cb));
      assert_int_equal(ma, mb);
      assert_memory_equal(ia, ib, sizeof ia);
      hk_can_map_safe(&map, f, ia, &ma);
      hk_can_map_safe(&map2, f, ib, &mb);
      assert_memory_equal(ia, ib, sizeof ia);
      frames++;
    }
  }
  assert_true(same_counts(&ca, &cb));
  /* the CMD frame's safe value came from GenSigStartValue 1500 * 0.001 */
  assert_true(hk_can_map_safe_value(&map, 0, 0) == 1.5);
  printf("servo_ctl.table: %lu frames through the layouts and the bound mapping (tx, rx, safe), identical to the"
         " compiled servo_ctl_gen.h; %lu unpacked values bit for bit\n", frames, values);
}

static void test_servo_bench(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  if (hk_can_table_load(&tbl, path_of("servo_bench.table"), &msg) != HK_OK) fail_msg("%s", msg.text);
  if (hk_can_table_bind(&tbl, &map, &sys, "servo", &msg) != HK_OK) fail_msg("%s", msg.text);
  printf("bind: %s\n", msg.text);
  assert_non_null(strstr(msg.text, "3 frames (1 rx, 2 tx) bound to servo; every input carried"));
  assert_int_equal(hk_can_table_uncarried(&map, &sys), 0);
  int f = hk_can_map_find(&map, 0x400, 0, HK_CAN_RX), fb = hk_can_map_find(&map, 0x18EF0000u, 1, HK_CAN_TX);
  assert_true(f >= 0 && fb >= 0);
  assert_int_equal(map.frame[f].timeout_us, 20000);
  assert_int_equal(map.frame[fb].period_us, 1000);
  assert_int_equal(hk_can_map_find(&map, 0x410, 0, HK_CAN_TX) >= 0, 1);
  /* MotorVoltage: Intel 16-bit signed, 0.0005 V: 3.3 V is raw 6600 = 0x19C8, bytes c8 19;
   * -4.2 V raw -8400 = 0xDF30; Heartbeat bits 16..19 ignored */
  int e = hk_sys_find_input(&sys, "u_a");
  assert_true(e >= 0);
  const uint8_t cmd[8] = {0xC8, 0x19, 0x0F, 0, 0, 0, 0, 0}, neg[8] = {0x30, 0xDF, 0, 0, 0, 0, 0, 0};
  double in[HK_MAX_EXT] = {0};
  uint32_t mask = 0;
  assert_int_equal(hk_can_map_rx(&map, f, cmd, 8, in, &mask, NULL), 1);
  assert_int_equal(mask, UINT32_C(1) << e);
  assert_true(fabs(in[e] - 3.3) < 1e-12);
  assert_int_equal(hk_can_map_rx(&map, f, neg, 8, in, &mask, NULL), 1);
  assert_true(fabs(in[e] + 4.2) < 1e-12);
  hk_can_map_safe(&map, f, in, NULL);
  assert_true(in[e] == -1.0); /* GenSigStartValue -2000 * 0.0005 */
  /* feedback: theta_enc 1.25 rad is raw 1250000 = 0x1312D0, Motorola from bit 7: bytes 13 12 d0 */
  double out[HK_MAX_EXT] = {0};
  out[hk_sys_find_output(&sys, "theta_enc")] = 1.25;
  out[hk_sys_find_output(&sys, "w_enc")] = -2.5; /* raw -250 = 0xFF06 */
  out[hk_sys_find_output(&sys, "i_meas")] = 0.5; /* raw 500 = 0x01F4 */
  uint8_t d[HK_CAN_MAX_LEN] = {0};
  hk_can_map_tx(&map, fb, out, d, NULL);
  const uint8_t want[8] = {0x13, 0x12, 0xD0, 0xFF, 0x06, 0x01, 0xF4, 0x00};
  assert_memory_equal(d, want, 8);
}

static void test_servo_fb_uncarried(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  if (hk_can_table_load(&tbl, path_of("servo_fb.table"), &msg) != HK_OK) fail_msg("%s", msg.text);
  if (hk_can_table_bind(&tbl, &map, &sys, "servo", &msg) != HK_OK) fail_msg("%s", msg.text);
  printf("bind: %s\n", msg.text);
  assert_non_null(strstr(msg.text, "2 frames (0 rx, 2 tx) bound to servo; inputs not carried: u_a"));
  assert_int_equal(hk_can_map_inputs(&map), 0);
  assert_int_equal(hk_can_table_uncarried(&map, &sys), UINT32_C(1) << hk_sys_find_input(&sys, "u_a"));
  /* bound to another name than it was written for: said so */
  if (hk_can_table_bind(&tbl, &map, &sys, "bench_servo", &msg) != HK_OK) fail_msg("%s", msg.text);
  assert_non_null(strstr(msg.text, "(written for servo)"));
}

static void test_bind_refusals(void **st) {
  (void)st;
  setup_servo();
  hk_msg msg = {{0}};
  /* a table naming an input the plant lacks: bind refuses, naming file, frame and signal */
  static const char text[] = "hilkit-can-table 1\n"
                             "frame CMD id=0x200 ext=0 fd=0 len=2 dir=rx period_us=0 timeout_us=0 nsig=1\n"
                             "sig volts plant=u_b start=0 len=16 order=intel type=signed mux=plain mux_val=0 "
                             "scale=0.001 offset=0 min=0 max=0 safe=0 unit=\"V\"\n"
                             "end frames=1 signals=1\n";
  FILE *f = tmpfile();
  assert_non_null(f);
  fputs(text, f);
  rewind(f);
  assert_int_equal(hk_can_table_read(&tbl, f, "wrong.table", &msg), HK_OK);
  fclose(f);
  assert_int_equal(hk_can_table_bind(&tbl, &map, &sys, "servo", &msg), HK_ENOTFOUND);
  printf("refused: %s\n", msg.text);
  assert_non_null(strstr(msg.text, "wrong.table: message CMD signal volts"));
  assert_non_null(strstr(msg.text, "u_b"));
  /* a missing file; an unloaded table */
  assert_int_equal(hk_can_table_load(&tbl, "/nonexistent/dir/x.table", &msg), HK_ENOTFOUND);
  assert_non_null(strstr(msg.text, "/nonexistent/dir/x.table: cannot open"));
  assert_int_equal(tbl.ok, 0);
  assert_int_equal(hk_can_table_bind(&tbl, &map, &sys, "servo", &msg), HK_ESTATE);
}

/* ---- malformed lines ---- */

#define HDR "hilkit-can-table 1\n"
#define FR(name, rest) "frame " name " id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 " rest "\n"
#define SIGL(name, rest) "sig " name " plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=- " rest "\n"
#define S8(name, start) SIGL(name, "start=" #start " len=8 scale=1")
#define END(f, s) "end frames=" #f " signals=" #s "\n"

typedef struct bad_case {
  const char *text;
  size_t len; /* 0: strlen */
  unsigned line;
  const char *words;
} bad_case;

static const char nul_text[] = HDR FR("A", "nsig=0") "# a comment with a NUL\0 inside\n" END(1, 0);

static const bad_case bad_cases[] = {
    {"", 0, 1, "an empty file"},
    {"hilkit-can-table 2\n" END(0, 0), 0, 1, "table version 2: this build reads version 1"},
    {"hilkit-can-tabl 1\n", 0, 1, "not a hilkit CAN table"},
    {"hilkit-can-table 1 extra\n", 0, 1, "the first line must be"},
    {"hilkit-can-table one\n", 0, 1, "the first line must be"},
    {"\n" HDR, 0, 1, "not a hilkit CAN table"},
    {HDR "frames A\n", 0, 2, "unknown line 'frames'"},
    {HDR "# ok\n\n" S8("s", 0), 0, 4, "a sig line before any frame line"},
    {HDR FR("A", "nsig=1") S8("s", 0) S8("t", 8) END(1, 2), 0, 4, "a sig line too many: frame A (line 2) has nsig=1"},
    {HDR FR("A", "nsig=2") S8("s", 0) "frame B id=0x11 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 4,
     "a new frame, but frame A (line 2) has nsig=2 and 1 sig line so far"},
    {HDR FR("A", "nsig=2") S8("s", 0) END(1, 1), 0, 4, "the end line, but frame A (line 2) has nsig=2"},
    {HDR FR("A", "nsig=1") S8("s", 0), 0, 3, "ends without its end line"},
    {HDR FR("A", "nsig=1") S8("s", 0) END(1, 2), 0, 4, "end says frames=1 signals=2, the table has 1 frames and 1 signals"},
    {HDR FR("A", "nsig=0") END(1, 0) "\n# fine\nframe B\n", 0, 6, "a line after the end line"},
    {HDR FR("A", "nsig=0 foo=1"), 0, 2, "frame A: unknown key 'foo'"},
    {HDR FR("A", "nsig=0 len=8"), 0, 2, "frame A: key len given twice"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 nsig=0\n", 0, 2, "frame A: key timeout_us missing"},
    {HDR FR("A", "nsig=0 bare"), 0, 2, "frame A: 'bare' is not KEY=VALUE"},
    {HDR FR("A", "nsig="), 0, 2, "frame A: key nsig has no value"},
    {HDR "frame A id=12x ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2,
     "frame A: id=12x is not a whole number 0..536870911"},
    {HDR "frame A id=0x20000000 ext=1 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "id=0x20000000 is not"},
    {HDR "frame A id=-1 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "id=-1 is not"},
    {HDR "frame A id=0x800 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2,
     "message A: id 0x800 does not fit 11 bits"},
    {HDR "frame A id=0x10 ext=2 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "ext=2 is not a whole number 0..1"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=12 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "at most 8 for classic CAN"},
    {HDR "frame A id=0x10 ext=0 fd=1 len=65 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "len=65 is not a whole number 0..64"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=8 dir=up period_us=0 timeout_us=0 nsig=0\n", 0, 2, "dir=up is not one of rx, tx"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=8 dir=rx period_us=4294967296 timeout_us=0 nsig=0\n", 0, 2,
     "period_us=4294967296 is not a whole number 0..4294967295"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=\"5\" nsig=0\n", 0, 2, "timeout_us=5 is not"},
    {HDR FR("A", "nsig=0") "frame B id=16 ext=0 fd=0 len=8 dir=tx period_us=0 timeout_us=0 nsig=0\n", 0, 3,
     "frame B: id 0x10 is frame A's too (line 2)"},
    {HDR "frame\n", 0, 2, "a frame line needs a name"},
    {HDR "frame id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2,
     "a frame line needs a name before id=0x10"},
    {HDR "frame \"\" id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "the frame has an empty name"},
    {HDR "frame - id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=0\n", 0, 2, "the frame has no name (-)"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=abc"), 0, 3, "frame A signal s: scale=abc is not a finite number"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=inf"), 0, 3, "scale=inf is not a finite number"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=1e999"), 0, 3, "scale=1e999 is not a finite number"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=\"1\""), 0, 3, "scale=1 is not a finite number"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=0"), 0, 3, "message A signal s: scale 0 must be finite and > 0"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=-2"), 0, 3, "scale -2 must be finite and > 0"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=5 max=1 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "with min <= max"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=nan unit=- start=0 len=8 scale=1\n",
     0, 3, "safe=nan is not a finite number"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=512 len=8 scale=1"), 0, 3, "start=512 is not a whole number 0..511"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=0 scale=1"), 0, 3, "len=0 (1..64 bits)"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=65 scale=1"), 0, 3, "len=65 is not a whole number 0..64"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=60 len=8 scale=1"), 0, 3, "message A signal s: bits 60|8@1 do not fit in 8 bytes"},
    {HDR FR("A", "nsig=1") "sig f plant=- order=intel type=float32 mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=16 scale=1\n",
     0, 3, "a float32 signal must be 32 bits, not 16"},
    {HDR FR("A", "nsig=1") "sig f plant=- order=big type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "order=big is not one of intel, motorola"},
    {HDR FR("A", "nsig=1") "sig f plant=- order=intel type=float16 mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "type=float16 is not one of unsigned, signed, float32, float64"},
    {HDR FR("A", "nsig=1") "sig f plant=- order=intel type=unsigned mux=maybe mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "mux=maybe is not one of plain, muxer, muxed"},
    {HDR FR("A", "nsig=1") "sig m plant=- order=intel type=signed mux=muxer mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "a multiplexer switch must be unsigned"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=3 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "mux_val=3 on a plain signal"},
    {HDR FR("A", "nsig=2") "sig m plant=- order=intel type=unsigned mux=muxer mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=4 scale=1\n"
                           "sig n plant=- order=intel type=unsigned mux=muxer mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=4 len=4 scale=1\n",
     0, 4, "frame A signal n: a second multiplexer switch (m is one)"},
    {HDR FR("A", "nsig=2") S8("s", 0) S8("s", 8) END(1, 2), 0, 4, "frame A signal s: a second signal of that name"},
    {HDR FR("A", "nsig=2") S8("s", 0) S8("t", 4) END(1, 2), 0, 2, "message A: signals s and t share bits"},
    {HDR FR("A", "nsig=1") "sig x plant=- order=intel type=unsigned mux=muxed mux_val=1 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 2, "message A signal x: multiplexed by value 1 but the message has no switch"},
    {HDR FR("A", "nsig=2") "sig m plant=- order=intel type=unsigned mux=muxer mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=2 scale=1\n"
                           "sig x plant=- order=intel type=unsigned mux=muxed mux_val=4 offset=0 min=0 max=0 safe=0 unit=- start=8 len=8 scale=1\n",
     0, 2, "multiplexer value 4 does not fit the 2-bit switch m"},
    {HDR FR("A", "nsig=1") SIGL("s", "start=0 len=8 scale=1 plant=\"\""), 0, 3, "key plant given twice"},
    {HDR FR("A", "nsig=1") "sig s plant=\"\" order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=- start=0 len=8 scale=1\n",
     0, 3, "frame A signal s: an empty plant signal name (- for none)"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=\"V start=0 len=8 scale=1\n",
     0, 3, "a quoted string without its closing quote"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=\"V\\q\" start=0 len=8 scale=1\n",
     0, 3, "unknown escape \\q"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=\"\\x4\" start=0 len=8 scale=1\n",
     0, 3, "\\x in a quoted string needs two hex digits"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=\"\\x00\" start=0 len=8 scale=1\n",
     0, 3, "\\x00 in a quoted string"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=\"V\"x start=0 len=8 scale=1\n",
     0, 3, "'x' right after a closing quote"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=a\"b start=0 len=8 scale=1\n",
     0, 3, "'\"' in an unquoted value"},
    {HDR FR("A", "nsig=1") "sig s plant=- order=intel type=unsigned mux=plain mux_val=0 offset=0 min=0 max=0 safe=0 unit=V\x01 start=0 len=8 scale=1\n",
     0, 3, "control byte 0x01 at column"},
    {nul_text, sizeof nul_text - 1u, 3, "a NUL byte at column 23"},
    {HDR "plant servo\nplant servo\n", 0, 3, "a second plant line"},
    {HDR FR("A", "nsig=0") "plant servo\n", 0, 3, "the plant line comes before the first frame"},
    {HDR "plant servo motor\n", 0, 2, "a plant line holds one name, then 'motor'"},
    {HDR "plant\n", 0, 2, "a plant line needs the plant's name"},
    {HDR "frame A id=0x10 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=65\n", 0, 2,
     "frame A: nsig=65 (at most 64 signals in a frame)"},
};

static void test_malformed(void **st) {
  (void)st;
  int n = 0;
  for (size_t i = 0; i < sizeof bad_cases / sizeof bad_cases[0]; i++) {
    const bad_case *c = &bad_cases[i];
    if (!c->words) continue;
    FILE *f = tmpfile();
    assert_non_null(f);
    size_t len = c->len ? c->len : strlen(c->text);
    assert_int_equal(fwrite(c->text, 1, len, f), len);
    rewind(f);
    hk_msg msg = {{0}};
    hk_status s = hk_can_table_read(&tbl, f, "bad.table", &msg);
    fclose(f);
    char want[64];
    snprintf(want, sizeof want, "bad.table:%u: ", c->line);
    if (s == HK_OK || strncmp(msg.text, want, strlen(want)) || !strstr(msg.text, c->words))
      fail_msg("case %u: status %s, message '%s'; expected '%s%s'", (unsigned)i, hk_status_name(s), msg.text, want,
               c->words);
    assert_int_equal(tbl.ok, 0);
    assert_int_equal(tbl.nframe, 0);
    if (n < 200) printf("  %s\n", msg.text);
    n++;
  }
  printf("%d malformed tables refused at their line\n", n);
  /* what is accepted around them: CRLF, tabs, comments, quoted names and escapes, hex floats,
   * a missing final newline */
  static const char good[] = "hilkit-can-table 1\r\n"
                             "  # comment\r\n"
                             "plant \"my plant\"\n"
                             "frame\t\"A B\"  nsig=1 id=0x7FF ext=0 fd=0 len=8 dir=tx period_us=0 timeout_us=4294967295\n"
                             "sig \"s\\\"q\" plant=- start=0 len=8 order=intel type=unsigned mux=plain mux_val=0 "
                             "scale=0x1p-3 offset=-0.0 min=0 max=0 safe=0 unit=\"N\\x20m\\xc2\\xb0\\\\\"\n"
                             "end frames=1 signals=1";
  FILE *f = tmpfile();
  fputs(good, f);
  rewind(f);
  hk_msg msg = {{0}};
  if (hk_can_table_read(&tbl, f, "good.table", &msg) != HK_OK) fail_msg("%s", msg.text);
  fclose(f);
  assert_string_equal(tbl.plant, "my plant");
  assert_string_equal(tbl.msg[0].name, "A B");
  assert_string_equal(tbl.sig[0].name, "s\"q");
  assert_string_equal(tbl.sig[0].unit, "N m\xc2\xb0\\");
  assert_true(tbl.sig[0].scale == 0.125);
  assert_true(tbl.sig[0].offset == 0.0 && signbit(tbl.sig[0].offset));
  assert_int_equal(tbl.frame[0].timeout_us, 4294967295u);
}

/* ---- capacities ---- */

static char big[256 * 1024];

static hk_status read_text(const char *text, size_t len, hk_msg *msg) {
  FILE *f = tmpfile();
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, len, f), len);
  rewind(f);
  hk_status s = hk_can_table_read(&tbl, f, "cap.table", msg);
  fclose(f);
  return s;
}

/* nf frames of ns one-bit signals each, units of ulen bytes; line of the first frame over cap */
static size_t gen(int nf, int ns, int ulen, int end) {
  size_t n = (size_t)snprintf(big, sizeof big, "hilkit-can-table 1\n");
  char u[128];
  memset(u, 'u', sizeof u);
  u[ulen] = '\0';
  for (int f = 0; f < nf; f++) {
    n += (size_t)snprintf(big + n, sizeof big - n,
                          "frame F%d id=%d ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=%d\n", f, f, ns);
    for (int k = 0; k < ns; k++)
      n += (size_t)snprintf(big + n, sizeof big - n,
                            "sig s%d plant=- start=%d len=1 order=intel type=unsigned mux=plain mux_val=0 scale=1 "
                            "offset=0 min=0 max=0 safe=0 unit=\"%s\"\n", k, k, u);
    assert_true(n < sizeof big - 200);
  }
  if (end) n += (size_t)snprintf(big + n, sizeof big - n, "end frames=%d signals=%d\n", nf, nf * ns);
  return n;
}

static void expect(hk_status s, const hk_msg *msg, hk_status want, unsigned line, const char *words) {
  char w[64];
  snprintf(w, sizeof w, "cap.table:%u: ", line);
  if (s != want || strncmp(msg->text, w, strlen(w)) || !strstr(msg->text, words))
    fail_msg("status %s, '%s'; expected %s '%s%s'", hk_status_name(s), msg->text, hk_status_name(want), w, words);
  printf("  %s\n", msg->text);
}

static void test_capacities(void **st) {
  (void)st;
  hk_msg msg = {{0}};
  /* frames: 64 fit, the 65th is refused at its line */
  size_t n = gen(HK_CAN_TABLE_MAX_FRAMES, 0, 0, 1);
  if (read_text(big, n, &msg) != HK_OK) fail_msg("%s", msg.text);
  assert_int_equal(tbl.nframe, HK_CAN_TABLE_MAX_FRAMES);
  n = gen(HK_CAN_TABLE_MAX_FRAMES + 1, 0, 0, 1);
  expect(read_text(big, n, &msg), &msg, HK_ENOSPACE, 2 + HK_CAN_TABLE_MAX_FRAMES, "more than 64 frames");
  /* signals: 16 frames of 64 fit (1024), a 17th frame of one more is refused at its line */
  int per = HK_CAN_MAX_MSG_SIGS, nf = HK_CAN_TABLE_MAX_SIGS / per;
  n = gen(nf, per, 1, 1);
  if (read_text(big, n, &msg) != HK_OK) fail_msg("%s", msg.text);
  assert_int_equal(tbl.nsig, HK_CAN_TABLE_MAX_SIGS);
  n = gen(nf, per, 1, 0);
  n += (size_t)snprintf(big + n, sizeof big - n, "frame X id=2000 ext=0 fd=0 len=8 dir=rx period_us=0 timeout_us=0 nsig=1\n");
  expect(read_text(big, n, &msg), &msg, HK_ENOSPACE, (unsigned)(2 + nf * (per + 1)), "more than 1024 signals");
  /* string bytes: units of 40 bytes run out; the refused line is the first whose strings do not fit */
  n = gen(nf, per, 40, 1);
  size_t used = 0;
  unsigned line = 1, want = 0;
  for (int f = 0; f < nf && !want; f++) {
    char name[16];
    line++;
    used += (size_t)snprintf(name, sizeof name, "F%d", f) + 1u;
    if (used > HK_CAN_TABLE_MAX_TEXT) want = line;
    for (int k = 0; k < per && !want; k++) {
      line++;
      used += (size_t)snprintf(name, sizeof name, "s%d", k) + 1u;
      if (used > HK_CAN_TABLE_MAX_TEXT) want = line;
      used += 41u;
      if (used > HK_CAN_TABLE_MAX_TEXT) want = line;
    }
  }
  assert_true(want > 0);
  expect(read_text(big, n, &msg), &msg, HK_ENOSPACE, want, "string storage full (32768 bytes");
  /* line length: 1024 bytes (and a CR) fit, 1025 do not */
  n = (size_t)snprintf(big, sizeof big, "hilkit-can-table 1\n#");
  memset(big + n, 'x', HK_CAN_TABLE_MAX_LINE - 1);
  n += HK_CAN_TABLE_MAX_LINE - 1;
  n += (size_t)snprintf(big + n, sizeof big - n, "\r\nend frames=0 signals=0\n");
  if (read_text(big, n, &msg) != HK_OK) fail_msg("%s", msg.text);
  n = (size_t)snprintf(big, sizeof big, "hilkit-can-table 1\n#");
  memset(big + n, 'x', HK_CAN_TABLE_MAX_LINE);
  n += HK_CAN_TABLE_MAX_LINE;
  n += (size_t)snprintf(big + n, sizeof big - n, "\nend frames=0 signals=0\n");
  expect(read_text(big, n, &msg), &msg, HK_EINVAL, 2, "line longer than 1024 bytes");
  /* a very long line (no newline at all) stops at the limit too */
  n = (size_t)snprintf(big, sizeof big, "hilkit-can-table 1\n");
  memset(big + n, 'y', 100000);
  n += 100000;
  expect(read_text(big, n, &msg), &msg, HK_EINVAL, 2, "line longer than 1024 bytes");
  printf("hk_can_table: %lu bytes\n", (unsigned long)sizeof(hk_can_table));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_layouts),       cmocka_unit_test(test_servo_ctl),   cmocka_unit_test(test_servo_bench),
      cmocka_unit_test(test_servo_fb_uncarried), cmocka_unit_test(test_bind_refusals), cmocka_unit_test(test_malformed),
      cmocka_unit_test(test_capacities),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
