/* test_p_candump.c - candump log lines (ports/socketcan/hk_candump.h): format, parse, record,
 * read, play. The independent oracles (can-utils' log2long and log2asc, cantools) are in
 * test_p_candump_oracle.c; here the checks are closed forms and the file contents.
 * - format: the exact lines of candump -l for every frame kind (the same lines log2long reads
 *   back in the oracle test); refusals (bad flags, lengths, ids, names, small buffers);
 * - round trip: 20000 random frames of every kind (classic 11/29-bit, remote requests with DLC,
 *   FD with BRS/ESI and lengths 0..64, error frames) format -> parse bit exact, and the line
 *   formatted again is the same line; other writers' spellings (lowercase, '.', CRLF, ns,
 *   trailing fields) parse to the same frame;
 * - malformed lines: one per cause, each refused with its cause; lines without '(' ignored;
 * - garbage: 200000 random and mutated lines, and every prefix of valid lines: no crash, every
 *   result a known cause, every accepted line formats back to a line that parses the same;
 * - reader: comments, blank, bad, overlong (10 kB) and torn last lines counted exactly and
 *   skipped, timestamps relative to the first frame; 30000 frames between garbage lines;
 * - player: frames due by simulated time in file order, routes (filter and remap), learnt
 *   interfaces, the max per call;
 * - recorder: 50000 frames from a producer thread come back in order with names and times;
 *   drops exactly when the ring is full (the writer stalled on a full FIFO): HK_CD_REC_SLOTS
 *   queued, every further put refused and counted, the file the queued frames only; SIGKILL
 *   mid-run leaves whole lines only (consecutive frames, no torn line); write errors
 *   (/dev/full) counted and lost; a partial write under a file size limit cut back to whole
 *   lines; refusals;
 * - the frame layer's hk_can_frame converted both ways without loss.
 * Builds: double (nothing scalar-dependent). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include "hk_test.h"

#include "cd_common.h"

static hk_cd_rec REC;
static hk_cd_reader RD;
static hk_cd_player PL;
static const char *const NAMES[] = {"can0", "vcan1"};

static void write_file(const char *path, const char *text, size_t n) {
  FILE *f = fopen(path, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(text, 1, n, f), n);
  fclose(f);
}

/* ---- format ---- */

static hk_cd_frame mk(uint32_t id, uint8_t flags, uint8_t len, int64_t t_ns, const char *hex) {
  hk_cd_frame f;
  memset(&f, 0, sizeof f);
  f.id = id;
  f.flags = flags;
  f.len = len;
  f.t_ns = t_ns;
  for (unsigned i = 0; hex && hex[2 * i]; i++) {
    unsigned v;
    sscanf(hex + 2 * i, "%2x", &v);
    f.data[i] = (uint8_t)v;
  }
  return f;
}

static void test_format_examples(void **state) {
  (void)state;
  struct {
    hk_cd_frame f;
    const char *iface, *line;
  } ex[] = {
      {mk(0x123, 0, 4, 1000002000LL, "DEADBEEF"), "can0",
       "(0000000001.000002) can0 123#DEADBEEF\n"},
      {mk(HK_CD_EFF | 0x1234567u, 0, 2, 1500000000LL, "0011"), "can0",
       "(0000000001.500000) can0 01234567#0011\n"},
      {mk(0x7FF, HK_CD_RTR, 0, 2000000000LL, NULL), "vcan1", "(0000000002.000000) vcan1 7FF#R\n"},
      {mk(0x100, HK_CD_RTR, 5, 2000001000LL, NULL), "can0", "(0000000002.000001) can0 100#R5\n"},
      {mk(HK_CD_EFF | 0x1FFFFFFFu, HK_CD_FD | HK_CD_BRS | HK_CD_ESI, 16, 2000002999LL,
          "000102030405060708090A0B0C0D0E0F"),
       "can0", "(0000000002.000002) can0 1FFFFFFF##3000102030405060708090A0B0C0D0E0F\n"},
      {mk(0x001, HK_CD_FD, 0, 2000003000LL, NULL), "can0", "(0000000002.000003) can0 001##0\n"},
      {mk(0x001, HK_CD_FD | HK_CD_BRS, 1, 0, "ab"), "c", "(0000000000.000000) c 001##1AB\n"},
      {mk(0x004, HK_CD_ERR, 8, 2000004000LL, "0004000000000000"), "can0",
       "(0000000002.000004) can0 20000004#0004000000000000\n"},
      {mk(0x123, 0, 0, 1700000000123456000LL, NULL), "abcdefghijklmno",
       "(1700000000.123456) abcdefghijklmno 123#\n"},
      {mk(HK_CD_EFF, 0, 8, 9223372036854775807LL, "FFFFFFFFFFFFFFFF"), "x",
       "(9223372036.854775) x 00000000#FFFFFFFFFFFFFFFF\n"},
  };
  char buf[HK_CD_FMT_MAX + 1];
  for (size_t k = 0; k < sizeof ex / sizeof ex[0]; k++) {
    size_t n = hk_cd_format(buf, sizeof buf, &ex[k].f, ex[k].iface);
    if (n != strlen(ex[k].line) || strcmp(buf, ex[k].line) != 0) {
      print_error("example %zu: got '%s', expected '%s'\n", k, buf, ex[k].line);
      fail();
    }
    /* exactly length + 1 bytes suffice, one less does not */
    char small[HK_CD_FMT_MAX + 1];
    assert_int_equal(hk_cd_format(small, n + 1, &ex[k].f, ex[k].iface), n);
    assert_int_equal(hk_cd_format(small, n, &ex[k].f, ex[k].iface), 0);
  }
  /* the longest line fits HK_CD_FMT_MAX */
  hk_cd_frame lf = mk(HK_CD_EFF | 0x1FFFFFFFu, HK_CD_FD | HK_CD_BRS, 64, 9223372036854775807LL,
                      NULL);
  size_t ln = hk_cd_format(buf, sizeof buf, &lf, "abcdefghijklmno");
  printf("longest line: %zu bytes (HK_CD_FMT_MAX %u)\n", ln, HK_CD_FMT_MAX);
  assert_int_equal(ln, HK_CD_FMT_MAX);
  /* refusals */
  struct {
    hk_cd_frame f;
    const char *iface;
  } bad[] = {
      {mk(0x123, 0, 9, 0, NULL), "can0"},                       /* classic len 9 */
      {mk(0x123, HK_CD_FD, 65, 0, NULL), "can0"},               /* FD len 65 */
      {mk(0x123, HK_CD_FD | HK_CD_RTR, 0, 0, NULL), "can0"},    /* FD remote */
      {mk(0x123, HK_CD_BRS, 0, 0, NULL), "can0"},               /* BRS without FD */
      {mk(0x123, HK_CD_ESI, 0, 0, NULL), "can0"},               /* ESI without FD */
      {mk(0x123, HK_CD_ERR | HK_CD_RTR, 0, 0, NULL), "can0"},   /* error remote */
      {mk(0x123, HK_CD_ERR | HK_CD_FD, 0, 0, NULL), "can0"},    /* error FD */
      {mk(0x123, 0x20, 0, 0, NULL), "can0"},                    /* unknown flag */
      {mk(0x800, 0, 0, 0, NULL), "can0"},                       /* 11-bit id out of range */
      {mk(HK_CD_EFF | 0x20000000u, 0, 0, 0, NULL), "can0"},     /* 29-bit out of range */
      {mk(HK_CD_EFF | 0x4, HK_CD_ERR, 8, 0, NULL), "can0"},     /* error with EFF */
      {mk(0x123, 0, 0, -1000, NULL), "can0"},                   /* negative time */
      {mk(0x123, 0, 0, 0, NULL), ""},                           /* names */
      {mk(0x123, 0, 0, 0, NULL), "abcdefghijklmnop"},
      {mk(0x123, 0, 0, 0, NULL), "a b"},
      {mk(0x123, 0, 0, 0, NULL), "a\tb"},
      {mk(0x123, 0, 0, 0, NULL), NULL},
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    if (hk_cd_format(buf, sizeof buf, &bad[k].f, bad[k].iface) != 0) {
      print_error("refusal %zu formatted as '%s'\n", k, buf);
      fail();
    }
  }
  assert_int_equal(hk_cd_format(buf, sizeof buf, NULL, "can0"), 0);
  assert_int_equal(hk_cd_format(NULL, 100, &ex[0].f, "can0"), 0);
}

/* ---- round trip ---- */

#define RT_N 20000u

static void test_round_trip(void **state) {
  (void)state;
  static const char *const names[] = {"can0", "vcan1", "x", "abcdefghijklmno", "slcan_9.a-b"};
  uint64_t s = 0x1234567887654321ull;
  char line[HK_CD_FMT_MAX + 1], again[HK_CD_FMT_MAX + 1], ifn[HK_CD_IFNAME_MAX + 1];
  unsigned kinds[5] = {0};
  size_t maxlen = 0;
  for (unsigned k = 0; k < RT_N; k++) {
    hk_cd_frame f, g;
    cd_random_frame(&s, &f, 5);
    size_t n = hk_cd_format(line, sizeof line, &f, names[f.iface]);
    if (n == 0) {
      cd_frame_print("not formatted", &f);
      fail();
    }
    if (n > maxlen) maxlen = n;
    hk_cd_cause c = hk_cd_parse(line, n, &g, ifn);
    if (c != HK_CD_OK || cd_frame_cmp(&f, &g) || strcmp(ifn, names[f.iface]) != 0) {
      print_error("frame %u: '%s' parsed with cause %d (%s)\n", k, line, (int)c,
                  hk_cd_cause_name(c));
      cd_frame_print("put", &f);
      cd_frame_print("got", &g);
      fail();
    }
    assert_int_equal(hk_cd_format(again, sizeof again, &g, ifn), n);
    assert_string_equal(again, line);
    kinds[(f.flags & HK_CD_ERR) ? 4 : (f.flags & HK_CD_FD) ? 3 : (f.flags & HK_CD_RTR) ? 2
          : (f.id & HK_CD_EFF) ? 1 : 0]++;
  }
  printf("round trip: %u frames bit exact (%u 11-bit, %u 29-bit, %u remote, %u FD, %u error); "
         "longest line %zu B\n", RT_N, kinds[0], kinds[1], kinds[2], kinds[3], kinds[4], maxlen);
  for (int k = 0; k < 5; k++) assert_true(kinds[k] > 100);
  /* other writers' spellings of the same frames */
  struct {
    const char *a, *b;
  } same[] = {
      {"(0000000001.000002) can0 123#DEADBEEF", "(1.000002) can0 123#deadbeef\r\n"},
      {"(0000000001.000002) can0 123#DEADBEEF", "(0000000001.000002000)\tcan0  123#DE.AD.BE.EF"},
      {"(0000000001.000002) can0 123#DEADBEEF\n", "(0000000001.000002) can0 123#DEADBEEF R\n"},
      {"(0000000001.000002) can0 1FFFFFFF##3AA", "(0000000001.000002) can0 1fffffff##3.AA T"},
      {"(0000000001.000002) can0 100#R", "(0000000001.000002) can0 100#r0"},
      {"(0000000001.000002) can0 100#R8", "(0000000001.000002) can0 100#r8"},
      /* a later kernel's CANFD_FDF (4) in the flags nibble says nothing new */
      {"(0000000001.000002) can0 001##1AB", "(0000000001.000002) can0 001##5AB"},
  };
  for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
    hk_cd_frame a, b;
    char ia[HK_CD_IFNAME_MAX + 1], ib[HK_CD_IFNAME_MAX + 1];
    assert_int_equal(hk_cd_parse(same[k].a, strlen(same[k].a), &a, ia), HK_CD_OK);
    hk_cd_cause cb = hk_cd_parse(same[k].b, strlen(same[k].b), &b, ib);
    if (cb != HK_CD_OK || cd_frame_cmp(&a, &b) || strcmp(ia, ib) != 0) {
      print_error("'%s' vs '%s': cause %d\n", same[k].a, same[k].b, (int)cb);
      fail();
    }
  }
  /* nanoseconds of a 9-digit fraction are kept */
  hk_cd_frame f;
  const char *ns = "(0000000001.123456789) can0 123#";
  assert_int_equal(hk_cd_parse(ns, strlen(ns), &f, NULL), HK_CD_OK);
  assert_int_equal(f.t_ns, 1123456789LL);
}

/* ---- malformed ---- */

static void test_malformed(void **state) {
  (void)state;
  struct {
    const char *line;
    hk_cd_cause cause;
  } t[] = {
      {"", HK_CD_IGNORED},
      {"\n", HK_CD_IGNORED},
      {"# a comment\n", HK_CD_IGNORED},
      {" (0000000001.000000) can0 123#00\n", HK_CD_IGNORED}, /* canplayer: buf[0] != '(' */
      {"can0 123#00\n", HK_CD_IGNORED},
      {"(", HK_CD_E_TIME},
      {"(0000000001", HK_CD_E_TIME},
      {"(0000000001.", HK_CD_E_TIME},
      {"(0000000001.00000", HK_CD_E_TIME},
      {"(0000000001.000000", HK_CD_E_TIME},
      {"(0000000001.00000) can0 123#00", HK_CD_E_TIME},      /* 5 digits */
      {"(0000000001.0000000) can0 123#00", HK_CD_E_TIME},    /* 7 digits */
      {"(0000000001.0000000000) can0 123#00", HK_CD_E_TIME}, /* 10 digits */
      {"(.000000) can0 123#00", HK_CD_E_TIME},
      {"(1x.000000) can0 123#00", HK_CD_E_TIME},
      {"(-1.000000) can0 123#00", HK_CD_E_TIME},
      {"(99999999999999999999.000000) can0 123#00", HK_CD_E_TIME},
      {"(9223372037.000000) can0 123#00", HK_CD_E_TIME},    /* past int64 ns */
      {"(9223372036.854776) can0 123#00", HK_CD_E_TIME},
      {"(0000000001.000000)", HK_CD_E_IFACE},
      {"(0000000001.000000)\n", HK_CD_E_IFACE},
      {"(0000000001.000000) ", HK_CD_E_IFACE},
      {"(0000000001.000000)can0 123#00", HK_CD_E_IFACE},
      {"(0000000001.000000) abcdefghijklmnop 123#00", HK_CD_E_IFACE}, /* 16 chars */
      {"(0000000001.000000) ca\001n 123#00", HK_CD_E_IFACE},
      {"(0000000001.000000) can0", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 \n", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 12", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 123", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 1234567", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 12345678\n", HK_CD_E_TRUNC},
      {"(0000000001.000000) can0 12#00", HK_CD_E_ID},
      {"(0000000001.000000) can0 1234#00", HK_CD_E_ID},
      {"(0000000001.000000) can0 123456789#00", HK_CD_E_ID},
      {"(0000000001.000000) can0 12G#00", HK_CD_E_ID},
      {"(0000000001.000000) can0 #00", HK_CD_E_ID},
      {"(0000000001.000000) can0 123 #00", HK_CD_E_ID},
      {"(0000000001.000000) can0 123456789", HK_CD_E_ID},
      {"(0000000001.000000) can0 800#00", HK_CD_E_RANGE},
      {"(0000000001.000000) can0 FFF#00", HK_CD_E_RANGE},
      {"(0000000001.000000) can0 40000000#00", HK_CD_E_RANGE},
      {"(0000000001.000000) can0 80000123#00", HK_CD_E_RANGE},
      {"(0000000001.000000) can0 FFFFFFFF#00", HK_CD_E_RANGE},
      {"(0000000001.000000) can0 123#0G", HK_CD_E_HEX},
      {"(0000000001.000000) can0 123#G0", HK_CD_E_HEX},
      {"(0000000001.000000) can0 123#00x", HK_CD_E_HEX},
      {"(0000000001.000000) can0 123#0", HK_CD_E_ODD},
      {"(0000000001.000000) can0 123#001", HK_CD_E_ODD},
      {"(0000000001.000000) can0 123#0.0", HK_CD_E_ODD},
      {"(0000000001.000000) can0 123##1ABC", HK_CD_E_ODD},
      {"(0000000001.000000) can0 123#001122334455667788", HK_CD_E_LEN},
      {"(0000000001.000000) can0 20000004#001122334455667788", HK_CD_E_LEN},
      {"(0000000001.000000) can0 123##0"
       "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF"
       "00112233445566778899AABBCCDDEEFF00112233445566778899AABBCCDDEEFF00",
       HK_CD_E_LEN},
      {"(0000000001.000000) can0 123#R9", HK_CD_E_RTR},
      {"(0000000001.000000) can0 123#R12", HK_CD_E_RTR},
      {"(0000000001.000000) can0 123#RX", HK_CD_E_RTR},
      {"(0000000001.000000) can0 123#R00", HK_CD_E_RTR},
      {"(0000000001.000000) can0 20000004#R", HK_CD_E_RTR},
      {"(0000000001.000000) can0 123##", HK_CD_E_FDFLAGS},
      {"(0000000001.000000) can0 123##\n", HK_CD_E_FDFLAGS},
      {"(0000000001.000000) can0 123##X00", HK_CD_E_FDFLAGS},
      {"(0000000001.000000) can0 20000004##000", HK_CD_E_FDFLAGS},
  };
  for (size_t k = 0; k < sizeof t / sizeof t[0]; k++) {
    hk_cd_frame f;
    char ifn[HK_CD_IFNAME_MAX + 1];
    memset(&f, 0x55, sizeof f);
    hk_cd_cause c = hk_cd_parse(t[k].line, strlen(t[k].line), &f, ifn);
    if (c != t[k].cause) {
      print_error("'%s': cause %d (%s), expected %d (%s)\n", t[k].line, (int)c,
                  hk_cd_cause_name(c), (int)t[k].cause, hk_cd_cause_name(t[k].cause));
      fail();
    }
    /* a refused line leaves a zero frame and an empty name */
    hk_cd_frame z;
    memset(&z, 0, sizeof z);
    assert_memory_equal(&f, &z, sizeof f);
    assert_int_equal(ifn[0], 0);
  }
  for (int c = 0; c < HK_CD_NCAUSE; c++) assert_string_not_equal(hk_cd_cause_name(c), "unknown cause");
  assert_string_equal(hk_cd_cause_name(HK_CD_NCAUSE), "unknown cause");
  assert_int_equal(hk_cd_parse(NULL, 5, NULL, NULL), HK_CD_IGNORED);
  printf("malformed: %zu lines, each with its cause\n", sizeof t / sizeof t[0]);
}

/* ---- garbage ---- */

#define GB_N 200000u

static void check_any(const char *line, size_t n, unsigned *counts) {
  hk_cd_frame f, g;
  char ifn[HK_CD_IFNAME_MAX + 1], out[HK_CD_FMT_MAX + 1];
  hk_cd_cause c = hk_cd_parse(line, n, &f, ifn);
  assert_true((int)c >= 0 && c < HK_CD_NCAUSE);
  counts[c]++;
  if (c != HK_CD_OK) return;
  /* whatever parses is a frame we can write, and its line parses to the same frame */
  assert_true(hk_cd_frame_ok(&f));
  size_t m = hk_cd_format(out, sizeof out, &f, ifn);
  assert_true(m > 0);
  assert_int_equal(hk_cd_parse(out, m, &g, NULL), HK_CD_OK);
  assert_int_equal(cd_frame_cmp(&f, &g), 0);
}

static void test_garbage(void **state) {
  (void)state;
  uint64_t s = 0xfeedface12345ull;
  static const char alphabet[] = "()0123456789.#RrABCDEFabcdefxX \t\n\r\001\377-_";
  unsigned counts[HK_CD_NCAUSE] = {0};
  char line[600];
  for (unsigned k = 0; k < GB_N; k++) {
    size_t n;
    uint64_t r = cd_rng(&s);
    if (r % 3u == 0) { /* random bytes from a line-ish alphabet */
      n = (size_t)(cd_rng(&s) % 200u);
      for (size_t i = 0; i < n; i++)
        line[i] = alphabet[cd_rng(&s) % (sizeof alphabet - 1u)];
      if (n && (r >> 4) & 1u) line[0] = '(';
    } else if (r % 3u == 1) { /* random bytes of any value */
      n = (size_t)(cd_rng(&s) % 600u);
      for (size_t i = 0; i < n; i++) line[i] = (char)cd_rng(&s);
    } else { /* a valid line with a few bytes replaced, dropped or cut */
      hk_cd_frame f;
      cd_random_frame(&s, &f, 1);
      n = hk_cd_format(line, sizeof line, &f, "can0");
      unsigned m = (unsigned)(cd_rng(&s) % 4u);
      for (unsigned j = 0; j < m && n; j++) {
        size_t at = (size_t)(cd_rng(&s) % n);
        uint64_t op = cd_rng(&s) % 3u;
        if (op == 0)
          line[at] = alphabet[cd_rng(&s) % (sizeof alphabet - 1u)];
        else if (op == 1)
          n = at;
        else {
          memmove(line + at, line + at + 1, n - at - 1);
          n--;
        }
      }
    }
    check_any(line, n, counts);
  }
  /* every prefix of valid lines: what parses is a shorter frame, never the whole one unless
   * the cut falls on the line's end */
  unsigned prefixes = 0, prefix_ok = 0;
  for (unsigned k = 0; k < 2000; k++) {
    hk_cd_frame f, g;
    cd_random_frame(&s, &f, 1);
    size_t n = hk_cd_format(line, sizeof line, &f, "can0");
    for (size_t cut = 0; cut + 1 < n; cut++) {
      check_any(line, cut, counts);
      prefixes++;
      if (hk_cd_parse(line, cut, &g, NULL) == HK_CD_OK) {
        prefix_ok++;
        if (cd_frame_cmp(&f, &g) == 0) {
          print_error("prefix %zu of '%s' parses as the whole frame\n", cut, line);
          fail();
        }
      }
    }
  }
  printf("garbage: %u lines and %u prefixes of valid lines (%u of them shorter frames);",
         GB_N, prefixes, prefix_ok);
  for (int c = 0; c < HK_CD_NCAUSE; c++) printf(" %s %u%s", hk_cd_cause_name(c), counts[c],
                                                c + 1 < HK_CD_NCAUSE ? "," : "\n");
  assert_true(counts[HK_CD_OK] > 1000 && counts[HK_CD_IGNORED] > 1000);
}

/* ---- reader ---- */

static void test_reader(void **state) {
  (void)state;
  char path[256];
  cd_tmp_path(path, sizeof path, "reader.log");
  /* 4 frames; 2 ignored; 3 bad; a 10 kB line; a torn last line */
  static char text[20000];
  size_t n = 0;
  n += (size_t)sprintf(text + n, "# candump log\n\n");
  n += (size_t)sprintf(text + n, "(0000000010.000000) can0 123#11\n");
  n += (size_t)sprintf(text + n, "(0000000010.000500) can0 123#0\n");        /* odd */
  n += (size_t)sprintf(text + n, "(0000000009.500000) vcan1 12345678#R3\r\n"); /* earlier */
  n += (size_t)sprintf(text + n, "(0000000011.00) can0 123#11\n");           /* time */
  text[n++] = '(';
  for (int k = 0; k < 10000; k++) text[n++] = '7';
  text[n++] = '\n';
  n += (size_t)sprintf(text + n, "(0000000012.000001) can0 7FF##1AABB\n");
  n += (size_t)sprintf(text + n, "(0000000012.000002) can0 800#00\n");       /* range */
  n += (size_t)sprintf(text + n, "(0000000013.000000) can0 001#\n");
  n += (size_t)sprintf(text + n, "(0000000014.000000) can0 123#DEAD");       /* torn */
  write_file(path, text, n);
  assert_int_equal(hk_cd_reader_open(&RD, path), HK_OK);
  hk_cd_frame f;
  char ifn[HK_CD_IFNAME_MAX + 1];
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 1);
  assert_int_equal(f.id, 0x123);
  assert_int_equal(f.t_ns, 0);
  assert_int_equal(RD.t0_ns, 10000000000LL);
  assert_string_equal(ifn, "can0");
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 1);
  assert_int_equal(f.id, HK_CD_EFF | 0x12345678u);
  assert_int_equal(f.flags, HK_CD_RTR);
  assert_int_equal(f.len, 3);
  assert_int_equal(f.t_ns, -500000000LL);
  assert_string_equal(ifn, "vcan1");
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 1);
  assert_int_equal(f.id, 0x7FF);
  assert_int_equal(f.flags, HK_CD_FD | HK_CD_BRS);
  assert_int_equal(f.len, 2);
  assert_int_equal(f.t_ns, 2000001000LL);
  assert_int_equal(hk_cd_reader_next(&RD, &f, NULL), 1);
  assert_int_equal(f.id, 0x001);
  assert_int_equal(f.t_ns, 3000000000LL);
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 0);
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 0);
  hk_cd_read_counts c = RD.c;
  assert_int_equal(c.frames, 4);
  assert_int_equal(c.ignored, 2);
  assert_int_equal(c.bad, 5);
  assert_int_equal(c.cause[HK_CD_E_ODD], 1);
  assert_int_equal(c.cause[HK_CD_E_TIME], 1);
  assert_int_equal(c.cause[HK_CD_E_LONG], 1);
  assert_int_equal(c.cause[HK_CD_E_RANGE], 1);
  assert_int_equal(c.cause[HK_CD_E_NOEOL], 1);
  assert_int_equal(c.lines, 11);
  assert_int_equal(c.read_errors, 0);
  hk_cd_reader_close(&RD);
  hk_cd_reader_close(&RD);
  /* refusals */
  assert_int_equal(hk_cd_reader_open(&RD, "/nonexistent/x.log"), HK_EINVAL);
  printf("reader refusal: %s\n", RD.msg.text);
  assert_non_null(strstr(RD.msg.text, "No such file"));
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 0);
  assert_int_equal(hk_cd_reader_open(&RD, ""), HK_EINVAL);
  unlink(path);
}

#define BIG_N 30000u

static void test_reader_big(void **state) {
  (void)state;
  char path[256];
  cd_tmp_path(path, sizeof path, "big.log");
  FILE *fp = fopen(path, "wb");
  assert_non_null(fp);
  uint64_t s = 77;
  static hk_cd_frame put[BIG_N];
  unsigned bad = 0, ign = 0, lng = 0;
  char line[HK_CD_FMT_MAX + 1];
  for (unsigned k = 0; k < BIG_N; k++) {
    cd_random_frame(&s, &put[k], 2);
    put[k].t_ns = 1600000000000000000LL + (int64_t)k * 1000;
    size_t n = hk_cd_format(line, sizeof line, &put[k], NAMES[put[k].iface]);
    assert_true(n > 0);
    fwrite(line, 1, n, fp);
    uint64_t r = cd_rng(&s) % 50u;
    if (r == 0) {
      fputs("(0000000001.000000) can0 12#00\n", fp);
      bad++;
    } else if (r == 1) {
      fputs("garbage\n", fp);
      ign++;
    } else if (r == 2) { /* long lines across buffer boundaries */
      for (int j = 0; j < 700; j++) fputc('(', fp);
      fputc('\n', fp);
      lng++;
    }
  }
  fclose(fp);
  assert_int_equal(hk_cd_reader_open(&RD, path), HK_OK);
  hk_cd_frame f;
  char ifn[HK_CD_IFNAME_MAX + 1];
  for (unsigned k = 0; k < BIG_N; k++) {
    assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 1);
    hk_cd_frame e = put[k];
    e.t_ns = (int64_t)k * 1000;
    if (cd_frame_cmp(&f, &e) || strcmp(ifn, NAMES[put[k].iface]) != 0) {
      print_error("frame %u differs\n", k);
      fail();
    }
  }
  assert_int_equal(hk_cd_reader_next(&RD, &f, ifn), 0);
  assert_int_equal(RD.c.frames, BIG_N);
  assert_int_equal(RD.c.ignored, ign);
  assert_int_equal(RD.c.cause[HK_CD_E_ID], bad);
  assert_int_equal(RD.c.cause[HK_CD_E_LONG], lng);
  assert_int_equal(RD.c.bad, bad + lng);
  assert_int_equal(RD.c.lines, BIG_N + bad + ign + lng);
  printf("reader: %u frames, %u bad, %u ignored, %u overlong lines of %lld bytes\n", BIG_N, bad,
         ign, lng, cd_file_size(path));
  hk_cd_reader_close(&RD);
  unlink(path);
}

/* ---- player ---- */

static void test_player(void **state) {
  (void)state;
  char path[256];
  cd_tmp_path(path, sizeof path, "player.log");
  const char *text =
      "(0000000100.000000) can0 100#00\n"
      "(0000000100.000000) can1 101#01\n"
      "(0000000100.001000) vcan2 102#02\n"
      "(0000000100.001000) can0 100#03\n"
      "bad line\n"
      "(0000000100.002500) can1 101#04\n"
      "(0000000100.002500) can1 101#0\n"
      "(0000000100.010000) vcan2 102#05\n"
      "(0000000100.010000) can0 100#06\n";
  write_file(path, text, strlen(text));
  hk_cd_frame out[8];
  /* routes: can1 -> 0, vcan2 -> 1; can0 filtered */
  hk_cd_route r[] = {{"can1", 0}, {"vcan2", 1}};
  assert_int_equal(hk_cd_player_open(&PL, path, r, 2), HK_OK);
  assert_int_equal(hk_cd_player_due(&PL, -1, out, 8), 0);
  assert_int_equal(hk_cd_player_due(&PL, 0, out, 8), 1);
  assert_int_equal(out[0].data[0], 1);
  assert_int_equal(out[0].iface, 0);
  assert_int_equal(hk_cd_player_due(&PL, 999999, out, 8), 0);
  assert_int_equal(hk_cd_player_due(&PL, 1000000, out, 8), 1);
  assert_int_equal(out[0].data[0], 2);
  assert_int_equal(out[0].iface, 1);
  assert_int_equal(out[0].t_ns, 1000000);
  assert_int_equal(hk_cd_player_due(&PL, 2000000, out, 8), 0);
  assert_int_equal(hk_cd_player_due(&PL, 9999999, out, 8), 1);
  assert_int_equal(out[0].data[0], 4);
  assert_false(hk_cd_player_done(&PL));
  assert_int_equal(hk_cd_player_due(&PL, INT64_MAX, out, 8), 1);
  assert_int_equal(out[0].data[0], 5);
  assert_true(hk_cd_player_done(&PL));
  assert_int_equal(hk_cd_player_due(&PL, INT64_MAX, out, 8), 0);
  assert_int_equal(PL.played, 4);
  assert_int_equal(PL.filtered, 3);
  assert_int_equal(PL.rd.c.bad, 1);
  assert_int_equal(PL.rd.c.ignored, 1);
  assert_string_equal(hk_cd_player_iface(&PL, 1), "vcan2");
  assert_null(hk_cd_player_iface(&PL, 7));
  hk_cd_player_close(&PL);
  /* learnt interfaces, max per call */
  assert_int_equal(hk_cd_player_open(&PL, path, NULL, 0), HK_OK);
  assert_int_equal(hk_cd_player_due(&PL, 1000000, out, 3), 3);
  assert_int_equal(out[0].iface, 0);
  assert_int_equal(out[1].iface, 1);
  assert_int_equal(out[2].iface, 2);
  assert_int_equal(hk_cd_player_due(&PL, 1000000, out, 3), 1);
  assert_int_equal(out[0].iface, 0);
  assert_int_equal(out[0].data[0], 3);
  assert_int_equal(hk_cd_player_due(&PL, 10000000, out, 8), 3);
  assert_true(hk_cd_player_done(&PL));
  assert_string_equal(hk_cd_player_iface(&PL, 0), "can0");
  assert_string_equal(hk_cd_player_iface(&PL, 2), "vcan2");
  assert_int_equal(PL.played, 7);
  assert_int_equal(PL.filtered, 0);
  hk_cd_player_close(&PL);
  /* refusals */
  hk_cd_route dup[] = {{"can1", 0}, {"can1", 1}};
  assert_int_equal(hk_cd_player_open(&PL, path, dup, 2), HK_EINVAL);
  hk_cd_route badname[] = {{"a b", 0}};
  assert_int_equal(hk_cd_player_open(&PL, path, badname, 1), HK_EINVAL);
  assert_int_equal(hk_cd_player_open(&PL, path, r, HK_CD_IFACE_MAX + 1), HK_EINVAL);
  assert_int_equal(hk_cd_player_open(&PL, "/nonexistent", r, 2), HK_EINVAL);
  assert_true(hk_cd_player_done(&PL));
  assert_int_equal(hk_cd_player_due(&PL, INT64_MAX, out, 8), 0);
  unlink(path);
}

/* ---- recorder ---- */

/* read a recorded file back: frames numbered first, first+1, ... (cd_seq_frame) with their
 * names and absolute times; returns the count; the file must hold nothing else */
static uint64_t read_seq(const char *path, uint64_t first) {
  assert_int_equal(hk_cd_reader_open(&RD, path), HK_OK);
  hk_cd_frame f;
  char ifn[HK_CD_IFNAME_MAX + 1];
  uint64_t j = 0;
  while (hk_cd_reader_next(&RD, &f, ifn)) {
    long long i = cd_seq_of(&f);
    hk_cd_frame e;
    cd_seq_frame(first + j, &e);
    if (i != (long long)(first + j) || f.t_ns + RD.t0_ns != e.t_ns ||
        strcmp(ifn, NAMES[e.iface]) != 0) {
      print_error("%s: line %llu: frame %lld, expected %llu\n", path,
                  (unsigned long long)RD.c.lines, i, (unsigned long long)(first + j));
      fail();
    }
    j++;
  }
  assert_int_equal(RD.c.bad, 0);
  assert_int_equal(RD.c.read_errors, 0);
  hk_cd_reader_close(&RD);
  return j;
}

/* read a recorded file back: frames of strictly increasing numbers, each with its name and
 * absolute time; returns the count (a file cut back after a failed write can take a later,
 * smaller batch that fits again, so numbers may jump where frames were lost) */
static uint64_t read_increasing(const char *path) {
  assert_int_equal(hk_cd_reader_open(&RD, path), HK_OK);
  hk_cd_frame f;
  char ifn[HK_CD_IFNAME_MAX + 1];
  uint64_t j = 0;
  long long last = -1;
  while (hk_cd_reader_next(&RD, &f, ifn)) {
    long long i = cd_seq_of(&f);
    hk_cd_frame e;
    cd_seq_frame((uint64_t)(i < 0 ? 0 : i), &e);
    if (i <= last || f.t_ns + RD.t0_ns != e.t_ns || strcmp(ifn, NAMES[e.iface]) != 0) {
      print_error("%s: line %llu: frame %lld after %lld\n", path, (unsigned long long)RD.c.lines, i, last);
      fail();
    }
    last = i;
    j++;
  }
  assert_int_equal(RD.c.bad, 0);
  assert_int_equal(RD.c.read_errors, 0);
  hk_cd_reader_close(&RD);
  return j;
}

#define RR_N 50000u

static void *rr_producer(void *arg) {
  (void)arg;
  for (uint64_t i = 0; i < RR_N; i++) {
    hk_cd_frame f;
    cd_seq_frame(i, &f);
    /* stay below half the ring: no drop is allowed here */
    while (hk_cd_rec_queued(&REC) >= HK_CD_REC_SLOTS / 2u) cd_sleep_us(100);
    if (!hk_cd_rec_put(&REC, &f)) return (void *)1;
  }
  return NULL;
}

static void test_rec_round_trip(void **state) {
  (void)state;
  char path[256];
  cd_tmp_path(path, sizeof path, "rec.log");
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, rr_producer, NULL), 0);
  void *ret;
  pthread_join(th, &ret);
  assert_null(ret);
  hk_cd_rec_close(&REC);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
  double dt = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
  printf("recorder: %llu frames, %llu lines, %.2f MB in %.3f s (%.0f frames/s)\n",
         (unsigned long long)c.put, (unsigned long long)c.written, (double)c.bytes / 1e6, dt,
         (double)c.put / dt);
  assert_int_equal(c.put, RR_N);
  assert_int_equal(c.written, RR_N);
  assert_int_equal(c.dropped_full + c.dropped_bad + c.lost + c.write_errors, 0);
  assert_int_equal(c.bytes, (uint64_t)cd_file_size(path));
  assert_int_equal(read_seq(path, 0), RR_N);
  unlink(path);
}

struct copier {
  int fd;
  FILE *out;
};

static void *copy_fifo(void *arg) {
  struct copier *cp = arg;
  char buf[8192];
  ssize_t n;
  while ((n = read(cp->fd, buf, sizeof buf)) > 0) fwrite(buf, 1, (size_t)n, cp->out);
  return NULL;
}

static void test_rec_drops_exact(void **state) {
  (void)state;
  char path[256], out[256];
  cd_tmp_path(path, sizeof path, "fifo");
  cd_tmp_path(out, sizeof out, "fifo.log");
  unlink(path);
  assert_int_equal(mkfifo(path, 0600), 0);
  /* a reader end that reads nothing yet, and the pipe filled with comment lines: the writer's
   * first write(2) blocks */
  int rfd = open(path, O_RDONLY | O_NONBLOCK);
  assert_true(rfd >= 0);
  int wfd = open(path, O_WRONLY | O_NONBLOCK);
  assert_true(wfd >= 0);
  char fill[64];
  memset(fill, 'x', sizeof fill);
  fill[0] = '#';
  fill[63] = '\n';
  unsigned fills = 0;
  while (write(wfd, fill, sizeof fill) == (ssize_t)sizeof fill) fills++;
  assert_true(errno == EAGAIN);
  close(wfd);
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  hk_cd_frame f;
  cd_seq_frame(0, &f);
  assert_int_equal(hk_cd_rec_put(&REC, &f), 1);
  /* the writer takes frame 0 and blocks writing it (it loads head once per drain) */
  for (int k = 0; k < 5000 && hk_cd_rec_queued(&REC) != 0; k++) cd_sleep_us(1000);
  assert_int_equal(hk_cd_rec_queued(&REC), 0);
  /* now exactly HK_CD_REC_SLOTS frames fit, and every further one is refused */
  uint64_t attempts = 3u * HK_CD_REC_SLOTS, queued = 0, first_drop = 0;
  for (uint64_t i = 1; i <= attempts; i++) {
    cd_seq_frame(queued + 1, &f);
    if (hk_cd_rec_put(&REC, &f))
      queued++;
    else if (!first_drop)
      first_drop = i;
  }
  hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
  printf("drops: ring %u frames, %llu queued, %llu dropped (first refusal at attempt %llu); pipe "
         "held %u comment lines\n", HK_CD_REC_SLOTS, (unsigned long long)queued,
         (unsigned long long)c.dropped_full, (unsigned long long)first_drop, fills);
  assert_int_equal(queued, HK_CD_REC_SLOTS);
  assert_int_equal(first_drop, HK_CD_REC_SLOTS + 1u);
  assert_int_equal(c.put, HK_CD_REC_SLOTS + 1u);
  assert_int_equal(c.dropped_full, attempts - HK_CD_REC_SLOTS);
  assert_int_equal(c.dropped_bad, 0);
  assert_int_equal(hk_cd_rec_queued(&REC), HK_CD_REC_SLOTS);
  /* unblock: copy the FIFO to a file while close drains */
  FILE *fo = fopen(out, "wb");
  assert_non_null(fo);
  assert_int_equal(fcntl(rfd, F_SETFL, fcntl(rfd, F_GETFL) & ~O_NONBLOCK), 0);
  struct copier cp = {rfd, fo};
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, copy_fifo, &cp), 0);
  hk_cd_rec_close(&REC);
  pthread_join(th, NULL);
  fclose(fo);
  close(rfd);
  c = hk_cd_rec_get_counts(&REC);
  assert_int_equal(c.written, HK_CD_REC_SLOTS + 1u);
  assert_int_equal(c.lost, 0);
  /* the file: the comment lines (ignored), then frames 0 .. SLOTS in order, nothing else */
  assert_int_equal(read_seq(out, 0), HK_CD_REC_SLOTS + 1u);
  assert_int_equal(RD.c.ignored, fills);
  unlink(path);
  unlink(out);
}

static pid_t fork_rec(char *path, size_t cap, const char *name) {
  cd_tmp_path(path, cap, name);
  unlink(path);
  fflush(stdout);
  fflush(stderr);
  pid_t pid = fork();
  assert_true(pid >= 0);
  return pid;
}

static void test_rec_sigkill(void **state) {
  (void)state;
  char path[256];
  pid_t pid = fork_rec(path, sizeof path, "kill.log");
  if (pid == 0) {
    if (hk_cd_rec_open(&REC, path, NAMES, 2) != HK_OK) _exit(2);
    for (uint64_t i = 0;; i++) {
      hk_cd_frame f;
      cd_seq_frame(i, &f);
      /* never a drop (a loaded machine may stall the writer): the sequence has no gap */
      while (hk_cd_rec_queued(&REC) >= HK_CD_REC_SLOTS / 2u) cd_sleep_us(100);
      if (!hk_cd_rec_put(&REC, &f)) _exit(3);
      if (i % 8u == 7u) cd_sleep_us(100);
    }
  }
  cd_sleep_us(300000);
  assert_int_equal(kill(pid, SIGKILL), 0);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  long long size = cd_file_size(path);
  assert_true(size > 0);
  /* whole lines only: the last byte ends a line, and every line is a frame in sequence */
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  fseek(fp, -1, SEEK_END);
  assert_int_equal(fgetc(fp), '\n');
  fclose(fp);
  uint64_t n = read_seq(path, 0);
  printf("SIGKILL after 300 ms: %llu whole lines (%lld bytes), no torn line\n",
         (unsigned long long)n, size);
  assert_true(n > 100);
  assert_int_equal(RD.c.lines, n);
  unlink(path);
}

static void test_rec_write_errors(void **state) {
  (void)state;
  /* /dev/full: every write fails; counted, every frame lost */
  assert_int_equal(hk_cd_rec_open(&REC, "/dev/full", NAMES, 2), HK_OK);
  for (uint64_t i = 0; i < 100; i++) {
    hk_cd_frame f;
    cd_seq_frame(i, &f);
    assert_int_equal(hk_cd_rec_put(&REC, &f), 1);
    if (i % 10u == 9u) cd_sleep_us(5000);
  }
  hk_cd_rec_close(&REC);
  hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
  printf("/dev/full: %llu put, %llu lost in %llu failed writes\n", (unsigned long long)c.put,
         (unsigned long long)c.lost, (unsigned long long)c.write_errors);
  assert_int_equal(c.put, 100);
  assert_int_equal(c.written, 0);
  assert_int_equal(c.lost, 100);
  assert_true(c.write_errors >= 1);
  /* a file size limit: a batch written in part is cut back to the last whole batch (and a
   * later, smaller batch may fit again: the frames stay whole and in order, the rest lost) */
  char path[256];
  pid_t pid = fork_rec(path, sizeof path, "fsize.log");
  if (pid == 0) {
    struct rlimit rl = {3000, 3000};
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(2);
    if (hk_cd_rec_open(&REC, path, NAMES, 2) != HK_OK) _exit(3);
    for (uint64_t i = 0; i < 200; i++) {
      hk_cd_frame f;
      cd_seq_frame(i, &f);
      if (!hk_cd_rec_put(&REC, &f)) _exit(4);
      if (i % 4u == 3u) cd_sleep_us(5000); /* batches of a few frames */
    }
    hk_cd_rec_close(&REC);
    hk_cd_rec_counts k = hk_cd_rec_get_counts(&REC);
    printf("file size limit: %llu put, %llu written (%llu B), %llu lost in %llu failed writes\n",
           (unsigned long long)k.put, (unsigned long long)k.written, (unsigned long long)k.bytes,
           (unsigned long long)k.lost, (unsigned long long)k.write_errors);
    fflush(stdout);
    _exit(k.put == 200 && k.written + k.lost == 200 && k.written > 0 && k.write_errors > 0 ? 0
                                                                                         : 5);
  }
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  long long size = cd_file_size(path);
  assert_true(size > 0 && size <= 3000);
  FILE *fp = fopen(path, "rb");
  assert_non_null(fp);
  fseek(fp, -1, SEEK_END);
  assert_int_equal(fgetc(fp), '\n');
  fclose(fp);
  /* whole lines only, frames in order; a later batch may have fitted after a cut-back */
  uint64_t n = read_increasing(path);
  assert_true(n > 0);
  assert_int_equal(RD.c.lines, n);
  printf("file size limit: %llu whole lines in %lld bytes\n", (unsigned long long)n, size);
  unlink(path);
}

static void test_rec_refusals(void **state) {
  (void)state;
  hk_cd_frame f;
  cd_seq_frame(1, &f);
  /* never opened */
  assert_int_equal(hk_cd_rec_put(&REC, &f), 0);
  assert_int_equal(hk_cd_rec_put(NULL, &f), 0);
  hk_cd_rec_close(&REC);
  char path[256];
  cd_tmp_path(path, sizeof path, "refuse.log");
  assert_int_equal(hk_cd_rec_open(&REC, "/nonexistent/dir/x.log", NAMES, 2), HK_EINVAL);
  printf("refusal: %s\n", REC.msg.text);
  assert_non_null(strstr(REC.msg.text, "No such file"));
  assert_int_equal(hk_cd_rec_open(&REC, "", NAMES, 2), HK_EINVAL);
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 0), HK_EINVAL);
  assert_int_equal(hk_cd_rec_open(&REC, path, NULL, 2), HK_EINVAL);
  const char *const nine[] = {"a", "b", "c", "d", "e", "f", "g", "h", "i"};
  assert_int_equal(hk_cd_rec_open(&REC, path, nine, 9), HK_EINVAL);
  const char *const badn[] = {"can0", "with space"};
  assert_int_equal(hk_cd_rec_open(&REC, path, badn, 2), HK_EINVAL);
  printf("refusal: %s\n", REC.msg.text);
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_ESTATE);
  hk_cd_frame g = f;
  g.iface = 2; /* no such name */
  assert_int_equal(hk_cd_rec_put(&REC, &g), 0);
  g = f;
  g.len = 9; /* classic len 9 */
  assert_int_equal(hk_cd_rec_put(&REC, &g), 0);
  assert_int_equal(hk_cd_rec_put(&REC, NULL), 0);
  assert_int_equal(hk_cd_rec_put(&REC, &f), 1);
  hk_cd_rec_close(&REC);
  hk_cd_rec_close(&REC);
  assert_int_equal(hk_cd_rec_put(&REC, &f), 0); /* after close */
  hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
  assert_int_equal(c.put, 1);
  assert_int_equal(c.dropped_bad, 4);
  assert_int_equal(c.written, 1);
  assert_int_equal(read_seq(path, 1), 1);
  /* reopen truncates, counters restart */
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  hk_cd_rec_close(&REC);
  c = hk_cd_rec_get_counts(&REC);
  assert_int_equal(c.put + c.dropped_bad + c.written, 0);
  assert_int_equal(cd_file_size(path), 0);
  unlink(path);
}

static void test_can_frame_conversion(void **state) {
  (void)state;
  uint64_t s = 3;
  for (unsigned k = 0; k < 2000; k++) {
    hk_cd_frame f, g;
    hk_can_frame c;
    cd_random_frame(&s, &f, 2);
    hk_cd_to_can(&c, &f);
    c.flags |= HK_CAN_TS_KERNEL; /* not logged */
    hk_cd_from_can(&g, &c, f.iface);
    assert_int_equal(cd_frame_cmp(&f, &g), 0);
    assert_int_equal(g.iface, f.iface);
    assert_true(hk_cd_frame_ok(&g));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_format_examples), cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_malformed),       cmocka_unit_test(test_garbage),
      cmocka_unit_test(test_reader),          cmocka_unit_test(test_reader_big),
      cmocka_unit_test(test_player),          cmocka_unit_test(test_rec_round_trip),
      cmocka_unit_test(test_rec_drops_exact), cmocka_unit_test(test_rec_sigkill),
      cmocka_unit_test(test_rec_write_errors), cmocka_unit_test(test_rec_refusals),
      cmocka_unit_test(test_can_frame_conversion),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
