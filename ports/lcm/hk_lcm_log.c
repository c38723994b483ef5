/* hk_lcm_log.c - the LCM event-log writer (see hk_lcm_log.h). */
#define _POSIX_C_SOURCE 200809L
#include "hk_lcm_log.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define RING_MASK ((uint64_t)HK_LCM_LOG_RING - 1u)
#define LCM_SYNC 0xEDA1DA01u

_Static_assert((HK_LCM_LOG_RING & (HK_LCM_LOG_RING - 1u)) == 0, "HK_LCM_LOG_RING: a power of two");
_Static_assert(HK_LCM_LOG_CHAN_MAX > 0 && HK_LCM_LOG_CHAN_MAX < 1000,
               "LCM readers accept channel lengths 1..999");

#define LD(a) atomic_load_explicit(&(a), memory_order_relaxed)
#define ST(a, v) atomic_store_explicit(&(a), (v), memory_order_relaxed)
/* one writer per counter: a relaxed load and store, no locked read-modify-write */
#define ADD(a, v) ST(a, LD(a) + (v))

/* ---- ring copies (positions are byte counts since open; the ring index is pos & mask) ---- */

static void ring_in(hk_lcm_log *lg, uint64_t pos, const void *src, uint32_t n) {
  uint32_t i = (uint32_t)(pos & RING_MASK);
  uint32_t first = HK_LCM_LOG_RING - i < n ? HK_LCM_LOG_RING - i : n;
  if (first) memcpy(lg->ring + i, src, first);
  if (n > first) memcpy(lg->ring, (const unsigned char *)src + first, n - first);
}

static void ring_out(const hk_lcm_log *lg, uint64_t pos, void *dst, uint32_t n) {
  uint32_t i = (uint32_t)(pos & RING_MASK);
  uint32_t first = HK_LCM_LOG_RING - i < n ? HK_LCM_LOG_RING - i : n;
  if (first) memcpy(dst, lg->ring + i, first);
  if (n > first) memcpy((unsigned char *)dst + first, lg->ring, n - first);
}

static void be32(unsigned char *p, uint32_t v) {
  for (int k = 3; k >= 0; k--, v >>= 8) p[k] = (unsigned char)(v & 0xffu);
}

static void be64(unsigned char *p, uint64_t v) {
  for (int k = 7; k >= 0; k--, v >>= 8) p[k] = (unsigned char)(v & 0xffu);
}

/* ---- producer ---- */

int hk_lcm_log_put(hk_lcm_log *lg, const char *channel, int64_t utime, const void *data,
                   uint32_t len) {
  if (!lg) return 0;
  /* Dekker handshake with close (both sequentially consistent): either we see accepting == 0,
   * or close sees in_put == 1 and waits for us before it stops the writer */
  atomic_store(&lg->in_put, 1);
  int ok = 0;
  if (atomic_load(&lg->accepting) && channel && (data || len == 0) &&
      len <= HK_LCM_LOG_DATA_MAX) {
    uint32_t cl = 0;
    while (cl <= HK_LCM_LOG_CHAN_MAX && channel[cl]) cl++;
    if (cl >= 1 && cl <= HK_LCM_LOG_CHAN_MAX) {
      uint32_t rec = HK_LCM_LOG_REC_HDR + cl + len;
      uint64_t head = LD(lg->head);
      uint64_t tail = atomic_load_explicit(&lg->tail, memory_order_acquire);
      if ((uint64_t)HK_LCM_LOG_RING - (head - tail) >= rec) {
        unsigned char h[HK_LCM_LOG_REC_HDR];
        uint64_t ut = (uint64_t)utime;
        memcpy(h, &ut, 8);
        memcpy(h + 8, &cl, 4);
        memcpy(h + 12, &len, 4);
        ring_in(lg, head, h, HK_LCM_LOG_REC_HDR);
        ring_in(lg, head + HK_LCM_LOG_REC_HDR, channel, cl);
        if (len) ring_in(lg, head + HK_LCM_LOG_REC_HDR + cl, data, len);
        atomic_store_explicit(&lg->head, head + rec, memory_order_release);
        ok = 1;
      }
    }
  }
  if (ok)
    ADD(lg->n_put, 1u);
  else
    ADD(lg->n_dropped, 1u);
  atomic_store(&lg->in_put, 0);
  return ok;
}

/* ---- writer ---- */

static void sleep_us(long us) {
  struct timespec ts = {us / 1000000L, (us % 1000000L) * 1000L};
  nanosleep(&ts, NULL);
}

/* write the staged batch of n events (size bytes); on an error give the batch up, cut the file
 * back to its last whole batch so that what follows starts on an event, and reuse the numbers */
static void flush_stage(hk_lcm_log *lg, size_t size, uint64_t n, int64_t first_num) {
  size_t done = 0;
  while (done < size) {
    ssize_t w = write(lg->fd, lg->stage + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  if (done == size) {
    lg->file_off += (int64_t)size;
    ADD(lg->n_written, n);
    ADD(lg->n_bytes, (uint64_t)size);
    return;
  }
  ADD(lg->n_write_errors, 1u);
  ADD(lg->n_lost, n);
  lg->eventnum = first_num;
  if (done) {
    if (ftruncate(lg->fd, (off_t)lg->file_off) != 0) { /* nothing better to do */
    }
    lseek(lg->fd, (off_t)lg->file_off, SEEK_SET);
  }
}

/* move every complete record into the staging buffer (flushing when it is full), then write;
 * returns the number of events taken */
static uint64_t drain(hk_lcm_log *lg) {
  uint64_t tail = LD(lg->tail);
  uint64_t head = atomic_load_explicit(&lg->head, memory_order_acquire);
  size_t size = 0;
  uint64_t n = 0, total = 0;
  int64_t first_num = lg->eventnum;
  while (tail != head) {
    unsigned char h[HK_LCM_LOG_REC_HDR];
    uint64_t ut;
    uint32_t cl, dl;
    ring_out(lg, tail, h, HK_LCM_LOG_REC_HDR);
    memcpy(&ut, h, 8);
    memcpy(&cl, h + 8, 4);
    memcpy(&dl, h + 12, 4);
    size_t ev = HK_LCM_LOG_EVENT_HDR + (size_t)cl + dl;
    if (size + ev > sizeof lg->stage) {
      flush_stage(lg, size, n, first_num);
      size = 0;
      n = 0;
      first_num = lg->eventnum;
    }
    unsigned char *p = lg->stage + size;
    be32(p, LCM_SYNC);
    be64(p + 4, (uint64_t)lg->eventnum);
    be64(p + 12, ut);
    be32(p + 20, cl);
    be32(p + 24, dl);
    ring_out(lg, tail + HK_LCM_LOG_REC_HDR, p + HK_LCM_LOG_EVENT_HDR, cl + dl);
    tail += HK_LCM_LOG_REC_HDR + cl + dl;
    /* the record is staged: give its ring space back at once */
    atomic_store_explicit(&lg->tail, tail, memory_order_release);
    lg->eventnum++;
    size += ev;
    n++;
    total++;
  }
  if (n) flush_stage(lg, size, n, first_num);
  return total;
}

static void *writer(void *arg) {
  hk_lcm_log *lg = arg;
  for (;;) {
    /* stop is read before the drain: after close set it, this drain sees every queued record */
    int stopping = atomic_load_explicit(&lg->stop, memory_order_acquire);
    uint64_t n = drain(lg);
    if (stopping) break;
    if (!n) sleep_us(HK_LCM_LOG_POLL_US);
  }
  return NULL;
}

/* ---- open, close, counters ---- */

hk_status hk_lcm_log_open(hk_lcm_log *lg, const char *path) {
  if (!lg) return HK_EINVAL;
  if (lg->started) {
    hk_msgf(&lg->msg, "LCM log: already open (hk_lcm_log_close first)");
    return HK_ESTATE;
  }
  if (!path || !path[0]) {
    hk_msgf(&lg->msg, "LCM log: no path");
    return HK_EINVAL;
  }
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    hk_msgf(&lg->msg, "LCM log: cannot open '%.120s': %s", path, strerror(errno));
    return HK_EINVAL;
  }
  ST(lg->head, 0u);
  ST(lg->tail, 0u);
  ST(lg->n_put, 0u);
  ST(lg->n_dropped, 0u);
  ST(lg->n_written, 0u);
  ST(lg->n_bytes, 0u);
  ST(lg->n_write_errors, 0u);
  ST(lg->n_lost, 0u);
  ST(lg->stop, 0);
  lg->eventnum = 0;
  lg->file_off = 0;
  lg->fd = fd;
  /* the writer blocks every signal (it inherits the mask): the process's signals go to the
   * threads that handle them, and a FIFO or socket without reader gives EPIPE, not SIGPIPE */
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  int e = pthread_create(&lg->thread, NULL, writer, lg);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (e != 0) {
    close(fd);
    hk_msgf(&lg->msg, "LCM log: pthread_create failed: %s", strerror(e));
    return HK_ENOSPACE;
  }
  lg->started = 1;
  atomic_store(&lg->accepting, 1);
  hk_msgf(&lg->msg, "LCM log: writing '%.150s'", path);
  return HK_OK;
}

void hk_lcm_log_close(hk_lcm_log *lg) {
  if (!lg || !lg->started) return;
  atomic_store(&lg->accepting, 0);
  while (atomic_load(&lg->in_put)) sleep_us(100);
  atomic_store_explicit(&lg->stop, 1, memory_order_release);
  pthread_join(lg->thread, NULL);
  close(lg->fd);
  lg->fd = -1;
  lg->started = 0;
}

hk_lcm_log_counts hk_lcm_log_get_counts(const hk_lcm_log *lg) {
  hk_lcm_log_counts c;
  memset(&c, 0, sizeof c);
  if (!lg) return c;
  c.put = LD(lg->n_put);
  c.dropped = LD(lg->n_dropped);
  c.written = LD(lg->n_written);
  c.bytes = LD(lg->n_bytes);
  c.write_errors = LD(lg->n_write_errors);
  c.lost = LD(lg->n_lost);
  return c;
}
