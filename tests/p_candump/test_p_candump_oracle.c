/* test_p_candump_oracle.c - hilkit's candump logs read by independent readers:
 * - can-utils 2020.11 (Debian can-utils) log2long: 4000 random frames of every kind (classic
 *   11/29-bit, remote requests with DLC, FD with BRS/ESI and lengths 0..64, error frames)
 *   written by the recorder on two interfaces; log2long's long form of every line gives back
 *   the time, interface, id and its width, length, FD or classic, remote request, error frame
 *   and every byte;
 * - log2asc -f (Vector ASC, CAN FD records): times relative to the first frame, channel, id and
 *   its 'x', BRS, ESI, DLC (the FD length code) and every byte, FD and RTR flags;
 * - the fixed lines of candump -l for each kind (test_p_candump's examples) through log2long;
 * - cantools 45.1.0: `cantools decode` reads a recorded log through a small DBC (Intel unsigned
 *   with scale and offset, Motorola signed, 29-bit id, a 64-byte CAN FD frame) and gives the
 *   values packed here by closed forms, identical; its log reader finds the id and bytes of
 *   every data frame of the random log.
 * (canplayer needs a CAN interface, which this host's kernel lacks: a canplayer-over-vcan case
 * belongs in the guest suite, tests/p_can.) Environment: HK_PYTHON (the venv with cantools),
 * HK_CD_CANTOOLS (cd_cantools.py), HK_WORK; log2long and log2asc on PATH (with_tools.sh).
 * Builds: host double. */
#define _POSIX_C_SOURCE 200809L
#include "hk_test.h"

#include "cd_common.h"

static hk_cd_rec REC;
static hk_cd_reader RD;
static const char *const NAMES[] = {"can0", "vcan1"};

#define N 4000u
static hk_cd_frame FR[N];

static const unsigned char LEN2DLC[65] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  9,  9,  9,  10, 10, 10, 10, 11, 11, 11, 11, 12,
    12, 12, 12, 13, 13, 13, 13, 13, 13, 13, 13, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14, 14,
    14, 14, 14, 14, 14, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15, 15};

static int have_tools(void) {
  if (system("command -v log2long >/dev/null && command -v log2asc >/dev/null") == 0) return 1;
  if (hk_test_ci()) fail_msg("log2long/log2asc missing (Debian can-utils) and CI=true");
  printf("SKIP: no log2long/log2asc (Debian can-utils; with_tools.sh installs it)\n");
  return 0;
}

/* record the random frames (times increasing) and return the log's path */
static void record_random(char *path, size_t cap) {
  cd_tmp_path(path, cap, "oracle.log");
  uint64_t s = 0xC0FFEE;
  for (unsigned k = 0; k < N; k++) {
    cd_random_frame(&s, &FR[k], 2);
    FR[k].t_ns = 1712345678000000000LL + (int64_t)k * 1234567000LL; /* whole us */
  }
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  for (unsigned k = 0; k < N; k++) {
    while (hk_cd_rec_queued(&REC) >= HK_CD_REC_SLOTS / 2u) cd_sleep_us(200);
    assert_int_equal(hk_cd_rec_put(&REC, &FR[k]), 1);
  }
  hk_cd_rec_close(&REC);
  assert_int_equal(hk_cd_rec_get_counts(&REC).written, N);
}

/* read len hex bytes separated by blanks from *p */
static int hex_bytes(const char **p, unsigned char *out, unsigned len) {
  for (unsigned i = 0; i < len; i++) {
    char *end;
    unsigned long v = strtoul(*p, &end, 16);
    if (end == *p || v > 255) return 0;
    out[i] = (unsigned char)v;
    *p = end;
  }
  return 1;
}

/* one line of log2long: "(SEC.USEC)  IFACE  ID  [LEN]  DATA...  'ASCII'" (lib.c
 * sprint_long_canframe: [%d] classic, [%02d] FD, "remote request", "ERRORFRAME") against f */
static int check_long(const char *line, const hk_cd_frame *f, const char *iface) {
  unsigned long long sec, usec;
  char ifn[32], id[16], len[8];
  int pos = 0;
  if (sscanf(line, "(%llu.%llu) %31s %15s [%7[0-9]]%n", &sec, &usec, ifn, id, len, &pos) != 5)
    return 1;
  if ((long long)(sec * 1000000000ull + usec * 1000ull) != f->t_ns) return 2;
  if (strcmp(ifn, iface) != 0) return 3;
  int wide = strlen(id) == 8;
  unsigned long v = strtoul(id, NULL, 16);
  int fd = strlen(len) == 2; /* [%02d] is the FD form */
  if (fd != !!(f->flags & HK_CD_FD)) return 4;
  if ((unsigned long)atoi(len) != f->len) return 5;
  const char *p = line + pos;
  if (f->flags & HK_CD_ERR) {
    if (!wide || v != (0x20000000u | f->id) || !strstr(p, "ERRORFRAME")) return 6;
  } else if (f->id & HK_CD_EFF) {
    if (!wide || v != (f->id & HK_CD_EFF_MASK)) return 6;
  } else if (wide || v != f->id) {
    return 6;
  }
  if (f->flags & HK_CD_RTR) return strstr(p, "remote request") ? 0 : 7;
  if (strstr(p, "remote request")) return 7;
  unsigned char data[64];
  if (!hex_bytes(&p, data, f->len) || memcmp(data, f->data, f->len) != 0) return 8;
  return 0;
}

static void test_log2long(void **state) {
  (void)state;
  if (!have_tools()) return;
  char path[256], cmd[600];
  record_random(path, sizeof path);
  snprintf(cmd, sizeof cmd, "log2long < '%s'", path);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  char line[1024];
  unsigned k = 0;
  while (fgets(line, sizeof line, p)) {
    /* an error frame's decoded classes may follow on indented lines (not with log2long) */
    if (line[0] != '(') continue;
    assert_true(k < N);
    int bad = check_long(line, &FR[k], NAMES[FR[k].iface]);
    if (bad) {
      print_error("log2long line %u (check %d): %s", k, bad, line);
      cd_frame_print("recorded", &FR[k]);
      fail();
    }
    k++;
  }
  assert_int_equal(pclose(p), 0);
  printf("log2long (can-utils 2020.11): %u lines of %u recorded frames identical\n", k, N);
  assert_int_equal(k, N);
  unlink(path);
}

static void test_log2asc(void **state) {
  (void)state;
  if (!have_tools()) return;
  char path[256], cmd[600];
  record_random(path, sizeof path);
  snprintf(cmd, sizeof cmd, "log2asc -f -I '%s' can0 vcan1", path);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  char line[1024];
  unsigned k = 0, checked = 0;
  while (fgets(line, sizeof line, p)) {
    unsigned long long sec, usec;
    unsigned chan, brs, esi, dlc, len;
    char id[16];
    int pos = 0;
    if (sscanf(line, " %llu.%llu CANFD %u Rx %15s %u %u %x %u%n", &sec, &usec, &chan, id, &brs,
               &esi, &dlc, &len, &pos) != 8)
      continue; /* the header */
    assert_true(k < N);
    const hk_cd_frame *f = &FR[k];
    int bad = 0;
    unsigned char data[64];
    const char *q = line + pos;
    unsigned long flags = 0, v = strtoul(id, NULL, 16);
    int x = id[strlen(id) - 1] == 'x';
    if ((long long)(sec * 1000000000ull + usec * 1000ull) != f->t_ns - FR[0].t_ns)
      bad = 1;
    else if (chan != f->iface + 1u)
      bad = 2;
    else if (f->flags & HK_CD_ERR) {
      /* log2asc -f writes an error frame as a classic frame of its class bits */
      bad = v != f->id || len != 8 ? 3 : 0;
      k++;
      checked += !bad;
      if (bad) break;
      continue;
    } else if (x != !!(f->id & HK_CD_EFF) || v != (f->id & HK_CD_EFF_MASK))
      bad = 3;
    else if (brs != !!(f->flags & HK_CD_BRS) || esi != !!(f->flags & HK_CD_ESI))
      bad = 4;
    else if ((f->flags & HK_CD_RTR) ? (dlc != f->len || len != 0)
                                    : (len != f->len || dlc != LEN2DLC[f->len]))
      bad = 5;
    else if (!hex_bytes(&q, data, len) || memcmp(data, f->data, len) != 0)
      bad = 6;
    else {
      /* "130000 130 FLAGS": 0x1000 EDL (FD), 0x10 remote request */
      unsigned long a, b;
      if (sscanf(q, " %lu %lu %lx", &a, &b, &flags) != 3)
        bad = 7;
      else if (!!(flags & 0x1000u) != !!(f->flags & HK_CD_FD) ||
               !!(flags & 0x10u) != !!(f->flags & HK_CD_RTR))
        bad = 8;
    }
    if (bad) {
      print_error("log2asc line %u (check %d): %s", k, bad, line);
      cd_frame_print("recorded", f);
      fail();
    }
    k++;
    checked++;
  }
  assert_int_equal(pclose(p), 0);
  printf("log2asc -f (can-utils 2020.11): %u records, %u identical (relative time, channel, "
         "id, BRS, ESI, DLC, bytes, FD and RTR flags)\n", k, checked);
  assert_int_equal(k, N);
  assert_int_equal(checked, N);
  unlink(path);
}

static void test_fixed_lines_log2long(void **state) {
  (void)state;
  if (!have_tools()) return;
  /* candump -l lines of each kind, read by log2long and by us: the same frames */
  static const char *const lines[] = {
      "(0000000001.000002) can0 123#DEADBEEF\n",
      "(0000000001.500000) can0 01234567#0011\n",
      "(0000000002.000000) vcan1 7FF#R\n",
      "(0000000002.000001) can0 100#R5\n",
      "(0000000002.000002) can0 1FFFFFFF##3000102030405060708090A0B0C0D0E0F\n",
      "(0000000002.000003) can0 001##0\n",
      "(0000000002.000004) can0 20000004#0004000000000000\n",
      "(0000000002.000005) can0 123#\n",
  };
  enum { NL = sizeof lines / sizeof lines[0] };
  char path[256], cmd[600];
  cd_tmp_path(path, sizeof path, "fixed.log");
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  for (unsigned k = 0; k < NL; k++) fputs(lines[k], fp);
  fclose(fp);
  snprintf(cmd, sizeof cmd, "log2long < '%s'", path);
  FILE *p = popen(cmd, "r");
  assert_non_null(p);
  char out[1024];
  unsigned k = 0;
  while (fgets(out, sizeof out, p) && k < NL) {
    hk_cd_frame f;
    char ifn[HK_CD_IFNAME_MAX + 1];
    assert_int_equal(hk_cd_parse(lines[k], strlen(lines[k]), &f, ifn), HK_CD_OK);
    int bad = check_long(out, &f, ifn);
    if (bad) {
      print_error("'%s' -> log2long '%s' (check %d)\n", lines[k], out, bad);
      fail();
    }
    k++;
  }
  assert_int_equal(pclose(p), 0);
  assert_int_equal(k, NL);
  unlink(path);
}

/* ---- cantools ---- */

static const char DBC[] =
    "VERSION \"\"\n\nNS_ :\n\nBS_:\n\nBU_: HK\n\n"
    "BO_ 291 Speed: 8 HK\n"
    " SG_ speed : 0|16@1+ (0.5,-10) [-10|32757.5] \"\" HK\n"
    " SG_ temp : 23|12@0- (1,0) [-2048|2047] \"\" HK\n\n"
    "BO_ 2566853172 Ext: 8 HK\n" /* 0x18FF1234 | 0x80000000: a 29-bit id */
    " SG_ count : 0|32@1+ (1,0) [0|4294967295] \"\" HK\n\n"
    "BO_ 1024 Fd: 64 HK\n"
    " SG_ tail : 480|32@1- (0.25,0) [-536870912|536870911.75] \"\" HK\n";

static int run_py(const char *args) {
  const char *py = getenv("HK_PYTHON"), *script = getenv("HK_CD_CANTOOLS");
  if (!py || !py[0] || !script || !script[0]) {
    if (hk_test_ci()) fail_msg("HK_PYTHON or HK_CD_CANTOOLS unset and CI=true");
    printf("SKIP: HK_PYTHON/HK_CD_CANTOOLS unset (run through with_tools.sh)\n");
    return -1;
  }
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "'%s' '%s' %s", py, script, args);
  fflush(stdout);
  return system(cmd);
}

static void test_cantools_decode(void **state) {
  (void)state;
  char dbc[256], log[256], exp[256], args[900];
  cd_tmp_path(dbc, sizeof dbc, "small.dbc");
  cd_tmp_path(log, sizeof log, "signals.log");
  cd_tmp_path(exp, sizeof exp, "signals.expect");
  FILE *fp = fopen(dbc, "wb");
  assert_non_null(fp);
  fputs(DBC, fp);
  fclose(fp);
  FILE *fe = fopen(exp, "wb");
  assert_non_null(fe);
  assert_int_equal(hk_cd_rec_open(&REC, log, NAMES, 2), HK_OK);
  uint64_t s = 99;
  enum { M = 3000 };
  for (unsigned k = 0; k < M; k++) {
    hk_cd_frame f;
    memset(&f, 0, sizeof f);
    f.t_ns = 1712345678000000000LL + (int64_t)k * 10000000LL;
    f.iface = (uint16_t)(k % 2u);
    uint64_t r = cd_rng(&s);
    if (k % 3u == 0) { /* Intel unsigned 16 at bit 0; Motorola signed 12, MSB at bit 23 */
      uint32_t speed = (uint32_t)(r & 0xffffu), temp = (uint32_t)((r >> 16) & 0xfffu);
      if (k < 6) speed = k == 0 ? 0u : 0xffffu, temp = k == 0 ? 0x800u : 0x7ffu; /* edges */
      f.id = 291;
      f.len = 8;
      f.data[0] = (uint8_t)speed;
      f.data[1] = (uint8_t)(speed >> 8);
      f.data[2] = (uint8_t)(temp >> 4);
      f.data[3] = (uint8_t)((temp & 0xfu) << 4);
      int t = temp & 0x800u ? (int)temp - 4096 : (int)temp;
      fprintf(fe, "Speed speed=%.17g temp=%d\n", (double)speed * 0.5 + -10.0, t);
    } else if (k % 3u == 1) { /* 29-bit id, Intel unsigned 32 */
      uint32_t count = (uint32_t)r;
      f.id = HK_CD_EFF | 0x18FF1234u;
      f.len = 8;
      for (unsigned i = 0; i < 4; i++) f.data[i] = (uint8_t)(count >> (8 * i));
      for (unsigned i = 4; i < 8; i++) f.data[i] = (uint8_t)(r >> (8 * i));
      fprintf(fe, "Ext count=%u\n", (unsigned)count);
    } else { /* CAN FD, 64 bytes, Intel signed 32 at byte 60, scale 0.25 */
      uint32_t raw = (uint32_t)(r >> 32);
      f.id = 1024;
      f.flags = (uint8_t)(HK_CD_FD | (r & 1u ? HK_CD_BRS : 0u));
      f.len = 64;
      for (unsigned i = 0; i < 60; i++) f.data[i] = (uint8_t)cd_rng(&s);
      for (unsigned i = 0; i < 4; i++) f.data[60 + i] = (uint8_t)(raw >> (8 * i));
      int32_t sv = (int32_t)(raw & 0x80000000u ? (int64_t)raw - 4294967296LL : (int64_t)raw);
      fprintf(fe, "Fd tail=%.17g\n", (double)sv * 0.25);
    }
    while (hk_cd_rec_queued(&REC) >= HK_CD_REC_SLOTS / 2u) cd_sleep_us(200);
    assert_int_equal(hk_cd_rec_put(&REC, &f), 1);
  }
  hk_cd_rec_close(&REC);
  fclose(fe);
  assert_int_equal(hk_cd_rec_get_counts(&REC).written, M);
  snprintf(args, sizeof args, "values '%s' '%s' '%s'", dbc, log, exp);
  int rc = run_py(args);
  if (rc == -1) return;
  assert_int_equal(rc, 0);
  unlink(dbc);
  unlink(log);
  unlink(exp);
}

static void test_cantools_frames(void **state) {
  (void)state;
  char log[256], exp[256], args[900];
  record_random(log, sizeof log);
  cd_tmp_path(exp, sizeof exp, "frames.expect");
  FILE *fe = fopen(exp, "wb");
  assert_non_null(fe);
  for (unsigned k = 0; k < N; k++) {
    const hk_cd_frame *f = &FR[k];
    if (f->flags & HK_CD_ERR) {
      fputs("-\n", fe);
      continue;
    }
    if (f->flags & HK_CD_RTR) {
      fprintf(fe, "R %X\n", (unsigned)(f->id & HK_CD_EFF_MASK));
      continue;
    }
    fprintf(fe, "%X ", (unsigned)(f->id & HK_CD_EFF_MASK));
    for (unsigned i = 0; i < f->len; i++) fprintf(fe, "%02x", f->data[i]);
    fputc('\n', fe);
  }
  fclose(fe);
  /* our reader agrees with the recorded frames too (relative times) */
  assert_int_equal(hk_cd_reader_open(&RD, log), HK_OK);
  hk_cd_frame g;
  for (unsigned k = 0; k < N; k++) {
    assert_int_equal(hk_cd_reader_next(&RD, &g, NULL), 1);
    g.t_ns += RD.t0_ns;
    assert_int_equal(cd_frame_cmp(&g, &FR[k]), 0);
  }
  hk_cd_reader_close(&RD);
  snprintf(args, sizeof args, "frames '%s' '%s'", log, exp);
  int rc = run_py(args);
  if (rc == -1) return;
  assert_int_equal(rc, 0);
  unlink(log);
  unlink(exp);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_log2long),        cmocka_unit_test(test_log2asc),
      cmocka_unit_test(test_fixed_lines_log2long), cmocka_unit_test(test_cantools_decode),
      cmocka_unit_test(test_cantools_frames),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
