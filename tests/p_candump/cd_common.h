/* cd_common.h - helpers of the candump tests: a seeded generator of every kind of frame
 * (classic 11/29-bit, remote requests, CAN FD with BRS/ESI, error frames; lengths 0..64),
 * frame comparison, temporary paths. Include after hk_test.h. */
#ifndef CD_COMMON_H
#define CD_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "hk_candump.h"

static inline uint64_t cd_rng(uint64_t *s) { /* xorshift64* */
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  return *s * 2685821657736338717ull;
}

/* a random frame of any kind; t_ns whole microseconds (the log's resolution) */
static inline void cd_random_frame(uint64_t *s, hk_cd_frame *f, unsigned n_iface) {
  memset(f, 0, sizeof *f);
  uint64_t r = cd_rng(s);
  unsigned kind = (unsigned)(r % 16u);
  int eff = (r >> 8) & 1u;
  f->id = eff ? ((uint32_t)(cd_rng(s) & HK_CD_EFF_MASK) | HK_CD_EFF)
              : (uint32_t)(cd_rng(s) & HK_CD_SFF_MASK);
  /* the edges of the id ranges now and then */
  if ((r >> 9) % 13u == 0) f->id = eff ? (HK_CD_EFF | HK_CD_EFF_MASK) : HK_CD_SFF_MASK;
  if ((r >> 9) % 13u == 1) f->id = eff ? HK_CD_EFF : 0u;
  if (kind < 6) { /* classic data */
    f->len = (uint8_t)(cd_rng(s) % 9u);
  } else if (kind < 8) { /* remote request, DLC 0..8 */
    f->flags = HK_CD_RTR;
    f->len = (uint8_t)(cd_rng(s) % 9u);
  } else if (kind < 15) { /* FD, any length 0..64, BRS and ESI */
    f->flags = (uint8_t)(HK_CD_FD | ((r >> 12) & 1u ? HK_CD_BRS : 0u) |
                         ((r >> 13) & 1u ? HK_CD_ESI : 0u));
    f->len = (uint8_t)(cd_rng(s) % 65u);
  } else { /* error frame: class bits */
    f->flags = HK_CD_ERR;
    f->id = (uint32_t)(cd_rng(s) & 0x1FFu);
    f->len = 8;
  }
  if (!(f->flags & HK_CD_RTR))
    for (unsigned i = 0; i < f->len; i++) f->data[i] = (uint8_t)cd_rng(s);
  f->t_ns = (int64_t)(cd_rng(s) % 4000000000000000ull) * 1000; /* up to year 2096 */
  if ((r >> 20) % 31u == 0) f->t_ns = 0;
  f->iface = (uint16_t)(n_iface ? cd_rng(s) % n_iface : 0u);
}

/* 0 when equal in every field that a log carries (iface not compared) */
static inline int cd_frame_cmp(const hk_cd_frame *a, const hk_cd_frame *b) {
  if (a->id != b->id || a->len != b->len || a->flags != b->flags || a->t_ns != b->t_ns) return 1;
  if (!(a->flags & HK_CD_RTR) && memcmp(a->data, b->data, a->len) != 0) return 1;
  return 0;
}

static inline void cd_frame_print(const char *what, const hk_cd_frame *f) {
  print_error("%s: id %08x len %u flags %02x t %lld iface %u\n", what, (unsigned)f->id,
              (unsigned)f->len, (unsigned)f->flags, (long long)f->t_ns, (unsigned)f->iface);
}

static inline void cd_tmp_path(char *buf, size_t cap, const char *name) {
  const char *d = getenv("HK_WORK");
  snprintf(buf, cap, "%s/p_candump_%ld_%s", d && d[0] ? d : "/tmp", (long)getpid(), name);
}

static inline long long cd_file_size(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}

static inline void cd_sleep_us(long us) {
  struct timespec ts = {us / 1000000L, (us % 1000000L) * 1000L};
  nanosleep(&ts, NULL);
}

/* the frame the recorder tests put as number i: its number in the first 4 data bytes */
static inline void cd_seq_frame(uint64_t i, hk_cd_frame *f) {
  memset(f, 0, sizeof *f);
  f->id = (uint32_t)(i % 3u == 0 ? (HK_CD_EFF | (0x18FF0000u + (uint32_t)(i & 0xffu)))
                                 : (0x100u + (i & 0xffu)));
  f->flags = i % 5u == 0 ? (uint8_t)(HK_CD_FD | HK_CD_BRS) : 0u;
  f->len = f->flags ? 64u : 8u;
  for (unsigned k = 0; k < 4; k++) f->data[k] = (uint8_t)(i >> (8 * k));
  for (unsigned k = 4; k < f->len; k++) f->data[k] = (uint8_t)(i * 31u + k);
  f->t_ns = 1700000000000000000LL + (int64_t)i * 100000;
  f->iface = (uint16_t)(i % 2u);
}

/* number i of a frame made by cd_seq_frame, or -1 when it is not one */
static inline long long cd_seq_of(const hk_cd_frame *f) {
  if (f->len < 4) return -1;
  uint64_t i = 0;
  for (unsigned k = 0; k < 4; k++) i |= (uint64_t)f->data[k] << (8 * k);
  hk_cd_frame g;
  cd_seq_frame(i, &g);
  g.t_ns = f->t_ns; /* times are checked by the caller (relative when read back) */
  return cd_frame_cmp(f, &g) == 0 ? (long long)i : -1;
}

#endif
