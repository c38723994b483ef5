/* hk_candump.c - candump log lines: format, parse, record, read, play (see hk_candump.h). */
#define _POSIX_C_SOURCE 200809L
#include "hk_candump.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

_Static_assert((HK_CD_REC_SLOTS & (HK_CD_REC_SLOTS - 1u)) == 0, "HK_CD_REC_SLOTS: a power of two");
_Static_assert(HK_CD_REC_STAGE >= 2u * HK_CD_FMT_MAX, "the stage holds at least two lines");
_Static_assert(HK_CD_READ_BUF >= 2u * HK_CD_LINE_MAX, "the reader holds a line and a read");

#define LD(a) atomic_load_explicit(&(a), memory_order_relaxed)
#define ST(a, v) atomic_store_explicit(&(a), (v), memory_order_relaxed)
/* one writer per counter: a relaxed load and store, no locked read-modify-write */
#define ADD(a, v) ST(a, LD(a) + (v))

#define NS_PER_S 1000000000LL
#define CAN_ERR_FLAG 0x20000000u /* linux/can.h: an error frame's id */

static const char HEX[] = "0123456789ABCDEF";

static const char *const CAUSE[HK_CD_NCAUSE] = {
    "frame",
    "ignored (no '(')",
    "bad timestamp",
    "bad interface",
    "truncated",
    "bad id",
    "id out of range",
    "bad hex data",
    "odd data digits",
    "too many bytes",
    "bad remote request",
    "bad FD flags",
    "line too long",
    "no end of line",
};

const char *hk_cd_cause_name(int cause) {
  return cause >= 0 && cause < HK_CD_NCAUSE ? CAUSE[cause] : "unknown cause";
}

static int blank(char c) { return c == ' ' || c == '\t'; }
static int eol(char c) { return c == '\n' || c == '\r'; }
/* interface names: no blank or control character (Linux refuses fewer; candump writes any) */
static int name_char(char c) { return (unsigned char)c > ' ' && (unsigned char)c != 0x7f; }

/* 1..15 non-blank printable characters */
static size_t ifname_len(const char *s) {
  if (!s) return 0;
  size_t n = 0;
  while (n <= HK_CD_IFNAME_MAX && s[n]) {
    if (!name_char(s[n])) return 0;
    n++;
  }
  return n <= HK_CD_IFNAME_MAX ? n : 0;
}

int hk_cd_frame_ok(const hk_cd_frame *f) {
  if (!f || f->t_ns < 0) return 0;
  unsigned fl = f->flags;
  if (fl & ~(unsigned)(HK_CD_FD | HK_CD_BRS | HK_CD_ESI | HK_CD_RTR | HK_CD_ERR)) return 0;
  if (fl & HK_CD_FD) {
    if (fl & (HK_CD_RTR | HK_CD_ERR) || f->len > HK_CD_DATA_MAX) return 0;
  } else {
    if (fl & (HK_CD_BRS | HK_CD_ESI) || f->len > 8u) return 0;
    if ((fl & HK_CD_RTR) && (fl & HK_CD_ERR)) return 0;
  }
  if (fl & HK_CD_ERR) return (f->id & ~HK_CD_EFF_MASK) == 0;
  if (f->id & HK_CD_EFF) return (f->id & ~(HK_CD_EFF | HK_CD_EFF_MASK)) == 0;
  return f->id <= HK_CD_SFF_MASK;
}

/* ---- format ---- */

static char *put_dec(char *p, uint64_t v, int width) {
  char d[20];
  int n = 0;
  do {
    d[n++] = (char)('0' + (int)(v % 10u));
    v /= 10u;
  } while (v && n < 20);
  for (int k = n; k < width; k++) *p++ = '0';
  while (n) *p++ = d[--n];
  return p;
}

static char *put_hex(char *p, uint32_t v, int digits) {
  for (int k = digits - 1; k >= 0; k--) *p++ = HEX[(v >> (4 * k)) & 0xfu];
  return p;
}

size_t hk_cd_format(char *buf, size_t cap, const hk_cd_frame *f, const char *iface) {
  size_t il = ifname_len(iface);
  if (!buf || !hk_cd_frame_ok(f) || !il) return 0;
  char line[HK_CD_FMT_MAX + 1];
  char *p = line;
  uint64_t t = (uint64_t)f->t_ns;
  *p++ = '(';
  p = put_dec(p, t / (uint64_t)NS_PER_S, 10);
  *p++ = '.';
  p = put_dec(p, (t % (uint64_t)NS_PER_S) / 1000u, 6);
  *p++ = ')';
  *p++ = ' ';
  memcpy(p, iface, il);
  p += il;
  *p++ = ' ';
  if (f->flags & HK_CD_ERR)
    p = put_hex(p, (f->id & HK_CD_EFF_MASK) | CAN_ERR_FLAG, 8);
  else if (f->id & HK_CD_EFF)
    p = put_hex(p, f->id & HK_CD_EFF_MASK, 8);
  else
    p = put_hex(p, f->id, 3);
  *p++ = '#';
  if (f->flags & HK_CD_RTR) {
    *p++ = 'R';
    if (f->len) *p++ = (char)('0' + f->len); /* lib.c: "R%d" for a DLC 1..8 */
  } else {
    if (f->flags & HK_CD_FD) {
      unsigned nib = ((f->flags & HK_CD_BRS) ? 1u : 0u) | ((f->flags & HK_CD_ESI) ? 2u : 0u);
      *p++ = '#';
      *p++ = HEX[nib];
    }
    for (unsigned i = 0; i < f->len; i++) {
      *p++ = HEX[f->data[i] >> 4];
      *p++ = HEX[f->data[i] & 0xfu];
    }
  }
  *p++ = '\n';
  size_t n = (size_t)(p - line);
  if (cap < n + 1) return 0;
  memcpy(buf, line, n);
  buf[n] = '\0';
  return n;
}

/* ---- parse ---- */

static int nib(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

static hk_cd_cause parse(const char *s, size_t n, hk_cd_frame *f, char *iface) {
  /* the end of the line's content: a final "\n" or "\r\n" is not part of it */
  while (n && eol(s[n - 1])) n--;
  if (n == 0 || s[0] != '(') return HK_CD_IGNORED;
  size_t i = 1;
  /* "(" SECS "." FRAC ")" */
  uint64_t sec = 0;
  size_t d0 = i;
  while (i < n && s[i] >= '0' && s[i] <= '9') {
    if (i - d0 >= 19) return HK_CD_E_TIME;
    sec = sec * 10u + (uint64_t)(s[i] - '0');
    i++;
  }
  if (i == d0 || i >= n || s[i] != '.') return HK_CD_E_TIME;
  i++;
  uint64_t frac = 0;
  d0 = i;
  while (i < n && s[i] >= '0' && s[i] <= '9' && i - d0 < 9) {
    frac = frac * 10u + (uint64_t)(s[i] - '0');
    i++;
  }
  size_t fd = i - d0;
  if ((fd != 6 && fd != 9) || i >= n || s[i] != ')') return HK_CD_E_TIME;
  i++;
  uint64_t frac_ns = fd == 6 ? frac * 1000u : frac;
  if (sec > (uint64_t)(INT64_MAX / NS_PER_S)) return HK_CD_E_TIME;
  uint64_t t = sec * (uint64_t)NS_PER_S + frac_ns;
  if (t > (uint64_t)INT64_MAX) return HK_CD_E_TIME;
  f->t_ns = (int64_t)t;
  /* WS IFACE */
  if (i >= n || !blank(s[i])) return HK_CD_E_IFACE;
  while (i < n && blank(s[i])) i++;
  size_t b = i;
  while (i < n && !blank(s[i])) {
    if (!name_char(s[i])) return HK_CD_E_IFACE;
    i++;
  }
  if (i == b || i - b > HK_CD_IFNAME_MAX) return HK_CD_E_IFACE;
  if (iface) {
    memcpy(iface, s + b, i - b);
    iface[i - b] = '\0';
  }
  /* WS FRAME, which ends at a blank or the end of the line */
  while (i < n && blank(s[i])) i++;
  if (i >= n) return HK_CD_E_TRUNC;
  size_t e = i;
  while (e < n && !blank(s[e])) e++;
  size_t hash = i;
  while (hash < e && s[hash] != '#' && hash - i <= 8) hash++;
  size_t nd = hash - i;
  uint32_t id = 0;
  for (size_t k = i; k < hash; k++) {
    int v = nib(s[k]);
    if (v < 0) return HK_CD_E_ID;
    id = (id << 4) | (uint32_t)v;
  }
  /* hex digits up to the end of the line: cut before its "#" */
  if (hash == e && e == n && nd <= 8) return HK_CD_E_TRUNC;
  if (hash >= e || s[hash] != '#' || (nd != 3 && nd != 8)) return HK_CD_E_ID;
  unsigned maxlen = 8u;
  if (nd == 3) {
    if (id > HK_CD_SFF_MASK) return HK_CD_E_RANGE;
  } else if (id & CAN_ERR_FLAG) {
    if (id & ~(CAN_ERR_FLAG | HK_CD_EFF_MASK)) return HK_CD_E_RANGE;
    id &= HK_CD_EFF_MASK;
    f->flags = HK_CD_ERR;
  } else {
    if (id > HK_CD_EFF_MASK) return HK_CD_E_RANGE;
    id |= HK_CD_EFF;
  }
  f->id = id;
  i = hash + 1;
  if (i < e && (s[i] == 'R' || s[i] == 'r')) {
    if (f->flags & HK_CD_ERR) return HK_CD_E_RTR;
    f->flags |= HK_CD_RTR;
    i++;
    if (i < e) {
      if (s[i] < '0' || s[i] > '8' || i + 1 != e) return HK_CD_E_RTR;
      f->len = (uint8_t)(s[i] - '0');
    }
    return HK_CD_OK;
  }
  if (i < e && s[i] == '#') {
    if (f->flags & HK_CD_ERR) return HK_CD_E_FDFLAGS;
    int v = i + 1 < e ? nib(s[i + 1]) : -1;
    if (v < 0) return HK_CD_E_FDFLAGS;
    /* lib.h: CANFD_BRS 0x01, CANFD_ESI 0x02; later kernels' CANFD_FDF 0x04 says nothing new */
    f->flags |= (uint8_t)(HK_CD_FD | ((v & 1) ? HK_CD_BRS : 0u) | ((v & 2) ? HK_CD_ESI : 0u));
    maxlen = HK_CD_DATA_MAX;
    i += 2;
  }
  unsigned len = 0;
  while (i < e) {
    if (s[i] == '.') {
      i++;
      continue;
    }
    int hi = nib(s[i]);
    if (hi < 0) return HK_CD_E_HEX;
    if (i + 1 >= e || s[i + 1] == '.') return HK_CD_E_ODD;
    int lo = nib(s[i + 1]);
    if (lo < 0) return HK_CD_E_HEX;
    if (len >= maxlen) return HK_CD_E_LEN;
    f->data[len++] = (uint8_t)((hi << 4) | lo);
    i += 2;
  }
  f->len = (uint8_t)len;
  return HK_CD_OK;
}

hk_cd_cause hk_cd_parse(const char *line, size_t n, hk_cd_frame *f,
                        char iface[HK_CD_IFNAME_MAX + 1]) {
  hk_cd_frame tmp;
  hk_cd_frame *out = f ? f : &tmp;
  memset(out, 0, sizeof *out);
  if (iface) iface[0] = '\0';
  if (!line) return HK_CD_IGNORED;
  hk_cd_cause c = parse(line, n, out, iface);
  if (c != HK_CD_OK) {
    memset(out, 0, sizeof *out);
    if (iface) iface[0] = '\0';
  }
  return c;
}

/* ---- recorder: producer ---- */

#define SLOT_MASK ((uint64_t)HK_CD_REC_SLOTS - 1u)

int hk_cd_rec_put(hk_cd_rec *rec, const hk_cd_frame *f) {
  if (!rec) return 0;
  /* Dekker handshake with close, as in hk_lcm_log_put: either we see accepting == 0, or close
   * sees in_put == 1 and waits for us before it stops the writer */
  atomic_store(&rec->in_put, 1);
  int ok = 0, full = 0;
  if (atomic_load(&rec->accepting) && hk_cd_frame_ok(f) && f->iface < rec->n_iface) {
    uint64_t head = LD(rec->head);
    uint64_t tail = atomic_load_explicit(&rec->tail, memory_order_acquire);
    if (head - tail < HK_CD_REC_SLOTS) {
      rec->ring[head & SLOT_MASK] = *f;
      atomic_store_explicit(&rec->head, head + 1u, memory_order_release);
      ok = 1;
    } else {
      full = 1;
    }
  }
  if (ok)
    ADD(rec->n_put, 1u);
  else if (full)
    ADD(rec->n_full, 1u);
  else
    ADD(rec->n_bad, 1u);
  atomic_store(&rec->in_put, 0);
  return ok;
}

uint32_t hk_cd_rec_queued(const hk_cd_rec *rec) {
  if (!rec) return 0;
  uint64_t tail = atomic_load_explicit(&rec->tail, memory_order_acquire);
  uint64_t head = atomic_load_explicit(&rec->head, memory_order_acquire);
  return (uint32_t)(head - tail);
}

/* ---- recorder: writer ---- */

static void sleep_us(long us) {
  struct timespec ts = {us / 1000000L, (us % 1000000L) * 1000L};
  nanosleep(&ts, NULL);
}

/* write the staged n lines (size bytes); on an error give them up and cut the file back to its
 * last whole batch, so what follows starts on a line (hk_lcm_log's flush_stage) */
static void flush_stage(hk_cd_rec *rec, size_t size, uint64_t n) {
  size_t done = 0;
  while (done < size) {
    ssize_t w = write(rec->fd, rec->stage + done, size - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) break;
    done += (size_t)w;
  }
  if (done == size) {
    rec->file_off += (int64_t)size;
    ADD(rec->n_written, n);
    ADD(rec->n_bytes, (uint64_t)size);
    return;
  }
  ADD(rec->n_write_errors, 1u);
  ADD(rec->n_lost, n);
  if (done) {
    if (ftruncate(rec->fd, (off_t)rec->file_off) != 0) { /* nothing better to do */
    }
    lseek(rec->fd, (off_t)rec->file_off, SEEK_SET);
  }
}

/* format every queued frame into the stage (writing when it is full), then write; returns the
 * number of frames taken */
static uint64_t drain(hk_cd_rec *rec) {
  uint64_t tail = LD(rec->tail);
  uint64_t head = atomic_load_explicit(&rec->head, memory_order_acquire);
  size_t size = 0;
  uint64_t n = 0, total = 0;
  while (tail != head) {
    if (sizeof rec->stage - size < HK_CD_FMT_MAX + 1u) {
      flush_stage(rec, size, n);
      size = 0;
      n = 0;
    }
    const hk_cd_frame *f = &rec->ring[tail & SLOT_MASK];
    /* put checked the frame and its index: this cannot refuse */
    size += hk_cd_format(rec->stage + size, sizeof rec->stage - size, f, rec->iface[f->iface]);
    tail++;
    atomic_store_explicit(&rec->tail, tail, memory_order_release);
    n++;
    total++;
  }
  if (n) flush_stage(rec, size, n);
  return total;
}

static void *writer(void *arg) {
  hk_cd_rec *rec = arg;
  for (;;) {
    /* stop is read before the drain: after close set it, this drain sees every queued frame */
    int stopping = atomic_load_explicit(&rec->stop, memory_order_acquire);
    uint64_t n = drain(rec);
    if (stopping) break;
    if (!n) sleep_us(HK_CD_REC_POLL_US);
  }
  return NULL;
}

hk_status hk_cd_rec_open(hk_cd_rec *rec, const char *path, const char *const *ifnames,
                         unsigned n) {
  if (!rec) return HK_EINVAL;
  if (rec->started) {
    hk_msgf(&rec->msg, "candump log: already open (hk_cd_rec_close first)");
    return HK_ESTATE;
  }
  if (!path || !path[0]) {
    hk_msgf(&rec->msg, "candump log: no path");
    return HK_EINVAL;
  }
  if (!ifnames || n == 0 || n > HK_CD_IFACE_MAX) {
    hk_msgf(&rec->msg, "candump log: %u interface names (1..%u)", n, HK_CD_IFACE_MAX);
    return HK_EINVAL;
  }
  for (unsigned k = 0; k < n; k++) {
    size_t l = ifname_len(ifnames[k]);
    if (!l) {
      hk_msgf(&rec->msg, "candump log: interface %u: not 1..%u non-blank characters", k,
              HK_CD_IFNAME_MAX);
      return HK_EINVAL;
    }
    memcpy(rec->iface[k], ifnames[k], l);
    rec->iface[k][l] = '\0';
  }
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    hk_msgf(&rec->msg, "candump log: cannot open '%.120s': %s", path, strerror(errno));
    return HK_EINVAL;
  }
  rec->n_iface = n;
  ST(rec->head, 0u);
  ST(rec->tail, 0u);
  ST(rec->n_put, 0u);
  ST(rec->n_full, 0u);
  ST(rec->n_bad, 0u);
  ST(rec->n_written, 0u);
  ST(rec->n_bytes, 0u);
  ST(rec->n_write_errors, 0u);
  ST(rec->n_lost, 0u);
  ST(rec->stop, 0);
  rec->file_off = 0;
  rec->fd = fd;
  /* the writer blocks every signal: process signals go to their handlers, and a FIFO without
   * reader gives EPIPE, not SIGPIPE */
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  int e = pthread_create(&rec->thread, NULL, writer, rec);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (e != 0) {
    close(fd);
    hk_msgf(&rec->msg, "candump log: pthread_create failed: %s", strerror(e));
    return HK_ENOSPACE;
  }
  rec->started = 1;
  atomic_store(&rec->accepting, 1);
  hk_msgf(&rec->msg, "candump log: writing '%.150s'", path);
  return HK_OK;
}

void hk_cd_rec_close(hk_cd_rec *rec) {
  if (!rec || !rec->started) return;
  atomic_store(&rec->accepting, 0);
  while (atomic_load(&rec->in_put)) sleep_us(100);
  atomic_store_explicit(&rec->stop, 1, memory_order_release);
  pthread_join(rec->thread, NULL);
  close(rec->fd);
  rec->fd = -1;
  rec->started = 0;
}

hk_cd_rec_counts hk_cd_rec_get_counts(const hk_cd_rec *rec) {
  hk_cd_rec_counts c;
  memset(&c, 0, sizeof c);
  if (!rec) return c;
  c.put = LD(rec->n_put);
  c.dropped_full = LD(rec->n_full);
  c.dropped_bad = LD(rec->n_bad);
  c.written = LD(rec->n_written);
  c.bytes = LD(rec->n_bytes);
  c.write_errors = LD(rec->n_write_errors);
  c.lost = LD(rec->n_lost);
  return c;
}

/* ---- reader ---- */

hk_status hk_cd_reader_open(hk_cd_reader *r, const char *path) {
  if (!r) return HK_EINVAL;
  memset(&r->c, 0, sizeof r->c);
  r->fd = -1;
  r->eof = 1;
  r->skipping = 0;
  r->have_t0 = 0;
  r->t0_ns = 0;
  r->beg = r->end = 0;
  if (!path || !path[0]) {
    hk_msgf(&r->msg, "candump log: no path");
    return HK_EINVAL;
  }
  int fd = open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    hk_msgf(&r->msg, "candump log: cannot open '%.120s': %s", path, strerror(errno));
    return HK_EINVAL;
  }
  r->fd = fd;
  r->eof = 0;
  hk_msgf(&r->msg, "candump log: reading '%.150s'", path);
  return HK_OK;
}

void hk_cd_reader_close(hk_cd_reader *r) {
  if (!r || r->fd < 0) return;
  close(r->fd);
  r->fd = -1;
  r->eof = 1;
}

static void count(hk_cd_reader *r, hk_cd_cause c) {
  r->c.lines++;
  r->c.cause[c]++;
  if (c == HK_CD_OK)
    r->c.frames++;
  else if (c == HK_CD_IGNORED)
    r->c.ignored++;
  else
    r->c.bad++;
}

/* more bytes after the kept ones (moved to the front); 0 at end of file or error */
static int fill(hk_cd_reader *r) {
  if (r->eof) return 0;
  if (r->beg) {
    memmove(r->buf, r->buf + r->beg, r->end - r->beg);
    r->end -= r->beg;
    r->beg = 0;
  }
  for (;;) {
    ssize_t got = read(r->fd, r->buf + r->end, sizeof r->buf - r->end);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      if (got < 0) r->c.read_errors++;
      r->eof = 1;
      return 0;
    }
    r->end += (size_t)got;
    return 1;
  }
}

int hk_cd_reader_next(hk_cd_reader *r, hk_cd_frame *f, char iface[HK_CD_IFNAME_MAX + 1]) {
  if (!r) return 0;
  hk_cd_frame tmp;
  if (!f) f = &tmp;
  for (;;) {
    char *s = r->buf + r->beg;
    size_t avail = r->end - r->beg;
    char *nl = avail ? memchr(s, '\n', avail) : NULL;
    if (r->skipping) {
      /* the rest of a line already counted as too long */
      if (nl) {
        r->beg += (size_t)(nl - s) + 1u;
        r->skipping = 0;
      } else {
        r->beg = r->end = 0;
        if (!fill(r)) return 0;
      }
      continue;
    }
    if (!nl) {
      if (avail >= HK_CD_LINE_MAX) {
        count(r, HK_CD_E_LONG);
        r->skipping = 1;
        continue;
      }
      if (fill(r)) continue;
      if (r->end > r->beg) { /* a last line without '\n': torn by a kill */
        count(r, HK_CD_E_NOEOL);
        r->beg = r->end = 0;
      }
      return 0;
    }
    size_t len = (size_t)(nl - s) + 1u;
    r->beg += len;
    if (len > HK_CD_LINE_MAX) {
      count(r, HK_CD_E_LONG);
      continue;
    }
    hk_cd_cause c = hk_cd_parse(s, len, f, iface);
    count(r, c);
    if (c != HK_CD_OK) continue;
    if (!r->have_t0) {
      r->have_t0 = 1;
      r->t0_ns = f->t_ns;
    }
    f->t_ns -= r->t0_ns;
    return 1;
  }
}

/* ---- player ---- */

static int name_eq(const char *a, const char *b) { return strcmp(a, b) == 0; }

hk_status hk_cd_player_open(hk_cd_player *p, const char *path, const hk_cd_route *routes,
                            unsigned n) {
  if (!p) return HK_EINVAL;
  p->n_routes = 0;
  p->have_next = 0;
  p->done = 1;
  p->played = p->filtered = 0;
  if (n > HK_CD_IFACE_MAX || (n && !routes)) {
    hk_msgf(&p->rd.msg, "candump player: %u routes (at most %u)", n, HK_CD_IFACE_MAX);
    return HK_EINVAL;
  }
  for (unsigned k = 0; k < n; k++) {
    size_t l = ifname_len(routes[k].log_iface);
    if (!l) {
      hk_msgf(&p->rd.msg, "candump player: route %u: not an interface name", k);
      return HK_EINVAL;
    }
    memcpy(p->name[k], routes[k].log_iface, l);
    p->name[k][l] = '\0';
    for (unsigned j = 0; j < k; j++)
      if (name_eq(p->name[j], p->name[k])) {
        hk_msgf(&p->rd.msg, "candump player: interface '%s' routed twice", p->name[k]);
        return HK_EINVAL;
      }
    p->to[k] = routes[k].iface;
  }
  p->n_routes = n;
  p->learn = n == 0;
  hk_status st = hk_cd_reader_open(&p->rd, path);
  if (st != HK_OK) return st;
  p->done = 0;
  return HK_OK;
}

/* the next frame that has a route into p->next; 0 at the end */
static int advance(hk_cd_player *p) {
  char ifn[HK_CD_IFNAME_MAX + 1];
  while (hk_cd_reader_next(&p->rd, &p->next, ifn)) {
    unsigned k = 0;
    while (k < p->n_routes && !name_eq(p->name[k], ifn)) k++;
    if (k == p->n_routes) {
      if (!p->learn || k == HK_CD_IFACE_MAX) {
        p->filtered++;
        continue;
      }
      memcpy(p->name[k], ifn, sizeof ifn);
      p->to[k] = (uint16_t)k;
      p->n_routes++;
    }
    p->next.iface = p->to[k];
    return 1;
  }
  return 0;
}

unsigned hk_cd_player_due(hk_cd_player *p, int64_t t_ns, hk_cd_frame *out, unsigned max) {
  if (!p || !out) return 0;
  unsigned n = 0;
  while (n < max && !p->done) {
    if (!p->have_next) {
      if (!advance(p)) {
        p->done = 1;
        break;
      }
      p->have_next = 1;
    }
    if (p->next.t_ns > t_ns) break;
    out[n++] = p->next;
    p->have_next = 0;
    p->played++;
  }
  return n;
}

int hk_cd_player_done(const hk_cd_player *p) { return !p || p->done; }

const char *hk_cd_player_iface(const hk_cd_player *p, uint16_t idx) {
  if (!p) return NULL;
  for (unsigned k = 0; k < p->n_routes; k++)
    if (p->to[k] == idx) return p->name[k];
  return NULL;
}

void hk_cd_player_close(hk_cd_player *p) {
  if (!p) return;
  hk_cd_reader_close(&p->rd);
  p->done = 1;
  p->have_next = 0;
}
