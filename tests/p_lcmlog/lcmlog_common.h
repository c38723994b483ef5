/* lcmlog_common.h - helpers of the event-log tests: events whose channel, size and bytes follow
 * from their index, and a check of a log file through liblcm's own reader (lcm/eventlog.h),
 * the independent oracle. Include after hk_test.h. */
#ifndef LCMLOG_COMMON_H
#define LCMLOG_COMMON_H

#include <lcm/eventlog.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hk_lcm_log.h"

#define EV_TS0 1700000000000000LL
/* the timestamp of event i [us] */
static inline int64_t ev_ts(uint64_t i) { return EV_TS0 + (int64_t)i * 1000 + (int64_t)(i % 3u); }

/* a channel of every length class, the longest one accepted included */
static const char *const ev_chans[] = {
    "A", "HK_SERVO_OUTPUTS", "HK_SERVO_STATUS", "x/y.z-1",
    "C23456789012345678901234567890123456789012345678901234567890123", /* 63 */
};
#define EV_NCHAN (sizeof ev_chans / sizeof ev_chans[0])
/* put event i of the generator (sizes up to max) */
#define EV_PUT(lg, i, max) \
  hk_lcm_log_put((lg), ev_chan(i), ev_ts(i), ev_data(i), ev_len((i), (max)))

static inline const char *ev_chan(uint64_t i) { return ev_chans[(i * 7u + i / 3u) % EV_NCHAN]; }

/* 0 .. max bytes, spread by a multiplicative hash; every 97th event is empty */
static inline uint32_t ev_len(uint64_t i, uint32_t max) {
  return i % 97u == 0 ? 0u : (uint32_t)((i * 2654435761u) % (max + 1u));
}

/* the bytes of event i: a window of a fixed pattern starting at i * 131 mod EV_P, so the
 * producer puts straight from the pattern (no per-byte work, memcpy speed) */
#define EV_P 65521u                   /* prime: windows of neighbouring events differ */
#define EV_MAXLEN (64u * 1024u)
static unsigned char ev_pat[EV_P + EV_MAXLEN];

static inline unsigned char ev_pat_byte(uint32_t j) {
  return (unsigned char)((j * 7u + (j >> 8) + 1u) & 0xffu);
}

static inline void ev_init(void) {
  for (uint32_t j = 0; j < sizeof ev_pat; j++) ev_pat[j] = ev_pat_byte(j % EV_P);
}

static inline const unsigned char *ev_data(uint64_t i) { return ev_pat + (i * 131u) % EV_P; }

static inline unsigned char ev_byte(uint64_t i, uint32_t k) {
  return ev_pat_byte((uint32_t)((i * 131u + k) % EV_P));
}

/* 0 when the event read is event i as put: channel, length and every byte */
static inline int ev_check(const lcm_eventlog_event_t *e, uint64_t i, uint32_t len) {
  const char *c = ev_chan(i);
  if (e->channellen != (int32_t)strlen(c) || memcmp(e->channel, c, strlen(c)) != 0) return 1;
  if (e->datalen != (int32_t)len) return 2;
  const unsigned char *d = e->data;
  for (uint32_t k = 0; k < len; k++)
    if (d[k] != ev_byte(i, k)) return 3;
  return 0;
}

static inline double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline void sleep_us(long us) {
  struct timespec ts = {us / 1000000L, (us % 1000000L) * 1000L};
  nanosleep(&ts, NULL);
}

/* a file name of this process under $TMPDIR (or /tmp) */
static inline void tmp_path(char *out, size_t cap, const char *name) {
  const char *d = getenv("TMPDIR");
  snprintf(out, cap, "%s/hk_lcmlog_%ld_%s", d && d[0] ? d : "/tmp", (long)getpid(), name);
}

static inline long file_size(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fclose(f);
  return n;
}

#endif
