/* replay_play.c - hilkit replay play: re-publish a recorded run.
 *
 * An LCM event log goes back onto LCM (lcm_publish, on each event's channel or its remapped
 * name), a candump log onto SocketCAN raw sockets (classic and FD frames, like canplayer), at
 * the log's timing divided by the speed. Each event has an absolute deadline on CLOCK_MONOTONIC
 * (clock_nanosleep TIMER_ABSTIME, as the executive of ports/posix paces its periods), computed
 * from one mapping log time -> wall time, so lateness never accumulates; events with equal
 * timestamps go back to back. The mapping is re-based on resume, speed change and seek only.
 *
 * Long gaps (lcm-logplayer-gui shows none, lcm-proj/lcm#438) are announced and, by default,
 * kept; --shorten-gaps cuts them to --max-gap. Pause holds the next event unpublished and step
 * publishes exactly that event (lcm-proj/lcm#327: nothing is skipped on pause or step).
 * Seeking backwards uses an index of record offsets (one per second of log time, thinned when
 * full) built while reading, so the streaming reader re-reads only up to a second of log. */
#define _GNU_SOURCE
#include "replay.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <regex.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#define PLAY_MAX_CH 256   /* distinct channels (interfaces) counted one by one */
#define PLAY_MAX_RE 32    /* --channel */
#define PLAY_MAX_MAP 64   /* --remap, --can-map */
#define PLAY_MAX_SOCK 16  /* CAN interfaces */
#define PLAY_IDX 4096     /* seek index entries */
#define PLAY_LATE_NS 1000000 /* a deadline missed by more than this counts as late */
#define PLAY_STATUS_NS 200000000 /* status line refresh */
#define PLAY_SEEK_US 5000000     /* arrow keys */

typedef struct play_ch {
  char *name;       /* as logged */
  const char *out;  /* published as (LCM) */
  int sel;          /* passes --channel */
  int sock;         /* CAN: index into sk, -1 until opened */
  uint64_t n;       /* published */
} play_ch;

static struct {
  const char *log, *url, *can_all;
  double speed, max_gap, start_s, end_s;
  int has_end, loop, inter, quiet, shorten;
  regex_t re[PLAY_MAX_RE];
  int nre;
  const char *rm_from[PLAY_MAX_MAP], *rm_to[PLAY_MAX_MAP];
  int nrm;
  const char *cm_from[PLAY_MAX_MAP], *cm_to[PLAY_MAX_MAP];
  int ncm;
} O;

static hk_rlog R; /* 1 MiB of buffers: static */
static lcm_t *lc;
static play_ch ch_tab[PLAY_MAX_CH];
static int nch;
static play_ch ch_other; /* beyond PLAY_MAX_CH: decided per event, counted together */
static struct {
  char name[IFNAMSIZ];
  int fd, fd_ok;
} sk[PLAY_MAX_SOCK];
static int nsk;

static volatile sig_atomic_t stop_sig;
static struct termios tio_saved;
static volatile sig_atomic_t tio_on;

/* the seek index: (log time, record offset), increasing, one per idx_stride of log time */
static int64_t idx_t[PLAY_IDX];
static uint64_t idx_off[PLAY_IDX];
static int nidx;
static int64_t idx_stride = 1000000;

/* playback: wall(L) = base_ns + (L - lref) / speed */
static int64_t t_first, start_abs, end_abs, lref, base_ns, skip_until;
static double speed;
static int paused, quit;
static char last_ch[48];
static struct {
  uint64_t published, filtered, seek_skipped, gaps, late, timed, errors, passes, steps;
  int64_t late_max, late_sum;
} S;

static void usage(FILE *f) {
  fprintf(f,
          "usage: hilkit replay play LOG [options]\n"
          "Re-publish an LCM event log onto LCM, or a candump log onto SocketCAN, at the log's\n"
          "timing divided by the speed (absolute deadlines: no drift; equal timestamps back to\n"
          "back).\n"
          "  --url URL           LCM provider (default udpm://239.255.76.67:7667?ttl=0)\n"
          "  --speed X           speed factor (default 1; 2 = twice as fast)\n"
          "  --loop              start again at --start after the end (or --end)\n"
          "  --start S           begin S seconds of log time after the first event (skipped\n"
          "                      events are not published)\n"
          "  --end S             stop at S seconds of log time after the first event\n"
          "  --channel RE        publish only the channels RE matches (POSIX extended regex,\n"
          "                      whole name); repeatable (any); candump: the interface\n"
          "  --remap FROM=TO     publish channel FROM as TO; repeatable\n"
          "  --max-gap S         a gap in log time longer than S is announced (default 1)\n"
          "  --shorten-gaps      shorten those gaps to --max-gap (default: kept, waited out)\n"
          "  --can IFACE         candump log: send every frame on IFACE (default: on the\n"
          "                      interface named in the log)\n"
          "  --can-map LOG=IFACE candump log: frames of interface LOG go to IFACE; repeatable\n"
          "  --interactive       terminal view: a status line and keys\n"
          "                        space pause/resume   s or .  step one event while paused\n"
          "                        + / -  speed x2 / /2 left/right (or , /)  seek -/+ 5 s\n"
          "                        l      toggle loop   q      quit\n"
          "                      (seeking back re-reads from an index of offsets kept every\n"
          "                      second of log time)\n"
          "  --quiet             no gap notes, no summary\n"
          "At the end: events published per channel, late events (deadline missed by more than\n"
          "1 ms) and the largest lateness.\n");
}

/* ---- time ---- */

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + (int64_t)ts.tv_nsec;
}

static void sleep_until(int64_t ns) {
  struct timespec ts = {.tv_sec = (time_t)(ns / 1000000000), .tv_nsec = (long)(ns % 1000000000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !stop_sig) {
  }
}

static int64_t wall_of(int64_t utime) { return base_ns + (int64_t)((double)(utime - lref) * 1e3 / speed); }
static int64_t log_at(int64_t ns) { return lref + (int64_t)((double)(ns - base_ns) * speed / 1e3); }
static double rel_s(int64_t utime) { return (double)(utime - t_first) * 1e-6; }

/* ---- terminal ---- */

static void tio_restore(void) {
  if (tio_on) {
    tcsetattr(STDIN_FILENO, TCSANOW, &tio_saved);
    tio_on = 0;
  }
}

static void on_signal(int sig) {
  (void)sig;
  stop_sig = 1;
  if (tio_on) { /* tcsetattr is async-signal-safe */
    tcsetattr(STDIN_FILENO, TCSANOW, &tio_saved);
    tio_on = 0;
  }
}

static int tio_raw(void) {
  if (!isatty(STDIN_FILENO)) {
    fprintf(stderr, "hilkit replay play: --interactive needs a terminal on standard input\n");
    return -1;
  }
  if (tcgetattr(STDIN_FILENO, &tio_saved)) return -1;
  struct termios t = tio_saved;
  t.c_lflag &= ~(tcflag_t)(ICANON | ECHO); /* keys one by one, unechoed; ISIG kept: ^C is SIGINT */
  t.c_cc[VMIN] = 1;
  t.c_cc[VTIME] = 0;
  if (tcsetattr(STDIN_FILENO, TCSANOW, &t)) return -1;
  tio_on = 1;
  atexit(tio_restore);
  return 0;
}

/* ---- channels ---- */

static int selected(const char *name) {
  if (!O.nre) return 1;
  for (int i = 0; i < O.nre; i++)
    if (!regexec(&O.re[i], name, 0, NULL, 0)) return 1;
  return 0;
}

static const char *remapped(const char *name, const char *const *from, const char *const *to, int n) {
  for (int i = 0; i < n; i++)
    if (!strcmp(from[i], name)) return to[i];
  return NULL;
}

static play_ch *chan(const char *name) {
  for (int i = 0; i < nch; i++)
    if (!strcmp(ch_tab[i].name, name)) return &ch_tab[i];
  play_ch *c = &ch_other;
  if (nch < PLAY_MAX_CH && (ch_tab[nch].name = strdup(name))) c = &ch_tab[nch++];
  c->sel = selected(name);
  const char *o = remapped(name, O.rm_from, O.rm_to, O.nrm);
  c->out = o ? o : (c == &ch_other ? NULL : c->name);
  c->sock = -1;
  return c;
}

/* ---- CAN ---- */

static int can_open(const char *ifname) {
  for (int i = 0; i < nsk; i++)
    if (!strcmp(sk[i].name, ifname)) return i;
  if (nsk >= PLAY_MAX_SOCK || strlen(ifname) >= IFNAMSIZ) {
    fprintf(stderr, "hilkit replay play: too many CAN interfaces or name too long: %s\n", ifname);
    return -1;
  }
  unsigned idx = if_nametoindex(ifname);
  int fd = idx ? socket(PF_CAN, SOCK_RAW, CAN_RAW) : -1;
  if (fd < 0) {
    fprintf(stderr, "hilkit replay play: CAN interface %s: %s\n", ifname, strerror(errno));
    return -1;
  }
  /* send only: no receive filter; FD frames where the interface takes them */
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0);
  int on = 1;
  int fd_ok = !setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on);
  struct sockaddr_can a;
  memset(&a, 0, sizeof a);
  a.can_family = AF_CAN;
  a.can_ifindex = (int)idx;
  if (bind(fd, (struct sockaddr *)&a, sizeof a)) {
    fprintf(stderr, "hilkit replay play: bind %s: %s\n", ifname, strerror(errno));
    close(fd);
    return -1;
  }
  snprintf(sk[nsk].name, sizeof sk[nsk].name, "%s", ifname);
  sk[nsk].fd = fd;
  sk[nsk].fd_ok = fd_ok;
  return nsk++;
}

/* write one frame; ENOBUFS (txqueuelen 10) waits for room a while before it counts as an error */
static int can_send(play_ch *c, const hk_rlog_ev *ev) {
  if (c->sock < 0) {
    const char *o = remapped(ev->channel, O.cm_from, O.cm_to, O.ncm);
    c->sock = can_open(o ? o : O.can_all ? O.can_all : ev->channel);
    if (c->sock < 0) return -2;
  }
  int fd = sk[c->sock].fd;
  struct canfd_frame f;
  memset(&f, 0, sizeof f);
  f.can_id = ev->can_id;
  size_t n = ev->len, mtu = CAN_MTU;
  if (ev->fd) {
    if (!sk[c->sock].fd_ok) return -1;
    if (n > CANFD_MAX_DLEN) n = CANFD_MAX_DLEN;
    f.flags = ev->fd_flags;
    mtu = CANFD_MTU;
  } else if (n > CAN_MAX_DLEN)
    n = CAN_MAX_DLEN;
  f.len = (uint8_t)n;
  memcpy(f.data, ev->data, n);
  if (!ev->fd && (ev->can_id & CAN_RTR_FLAG)) f.len = ev->dlc <= CAN_MAX_DLEN ? ev->dlc : CAN_MAX_DLEN; /* a remote request's DLC */
  for (int tries = 0; tries < 100; tries++) {
    ssize_t w = write(fd, &f, mtu);
    if (w == (ssize_t)mtu) return 0;
    if (w >= 0 || (errno != ENOBUFS && errno != EAGAIN && errno != EINTR)) return -1;
    struct pollfd p = {.fd = fd, .events = POLLOUT};
    poll(&p, 1, 1);
  }
  return -1;
}

/* ---- reading ---- */

static void index_add(int64_t utime, uint64_t off) {
  if (nidx && utime < idx_t[nidx - 1] + idx_stride) return;
  if (nidx == PLAY_IDX) { /* full: keep every other entry, twice the stride */
    for (int i = 0; i < PLAY_IDX / 2; i++) idx_t[i] = idx_t[2 * i], idx_off[i] = idx_off[2 * i];
    nidx = PLAY_IDX / 2;
    idx_stride *= 2;
    if (utime < idx_t[nidx - 1] + idx_stride) return;
  }
  idx_t[nidx] = utime;
  idx_off[nidx++] = off;
}

/* continue at the last indexed record at or before log time T, skipping to T */
static int seek_to(int64_t T) {
  uint64_t off = 0;
  for (int i = 0; i < nidx && idx_t[i] <= T; i++) off = idx_off[i];
  skip_until = T;
  return hk_rlog_seek(&R, off);
}

/* the next event to publish: 1, 0 at the end of the log or past --end, -1 on a read error */
static int next_selected(hk_rlog_ev *ev, play_ch **cp) {
  for (;;) {
    int r = hk_rlog_next(&R, ev);
    if (r <= 0) return r;
    index_add(ev->utime, ev->offset);
    if (O.has_end && ev->utime > end_abs) return 0;
    if (ev->utime < skip_until) {
      S.seek_skipped++;
      continue;
    }
    play_ch *c = chan(ev->channel);
    if (c == &ch_other) { /* not in the table: decide for this event */
      c->sel = selected(ev->channel);
      const char *o = remapped(ev->channel, O.rm_from, O.rm_to, O.nrm);
      c->out = o ? o : ev->channel;
    }
    if (!c->sel) {
      S.filtered++;
      continue;
    }
    skip_until = INT64_MIN; /* the stream is at T: later events are never skipped (unordered logs) */
    *cp = c;
    return 1;
  }
}

/* ---- publishing ---- */

static void publish(play_ch *c, const hk_rlog_ev *ev) {
  int rc;
  if (R.kind == HK_RLOG_CANDUMP)
    rc = can_send(c, ev);
  else
    rc = lcm_publish(lc, c->out, ev->data, ev->len);
  if (rc == -2) {
    quit = 2;
    return;
  }
  if (rc)
    S.errors++;
  else
    c->n++, S.published++;
  snprintf(last_ch, sizeof last_ch, "%s", c->out ? c->out : ev->channel);
}

/* ---- the interactive view ---- */

static int64_t pause_lt; /* log time held while paused */
static int step_req;
static int key_state; /* escape sequence: 0 none, 1 ESC, 2 ESC [ */

static void status(int have, const hk_rlog_ev *ev) {
  int64_t t = paused ? pause_lt : log_at(now_ns());
  if (have && t > ev->utime) t = ev->utime;
  char gap[64] = "";
  if (have && !paused) {
    double w = (double)(wall_of(ev->utime) - now_ns()) * 1e-9;
    if (w > 1.0) snprintf(gap, sizeof gap, "  gap: next event in %.1f s", w);
  }
  printf("\r\033[Kt %.3f s  events %llu  x%g  %s%s  %s%s", rel_s(t), (unsigned long long)S.published, speed,
         paused ? "PAUSED" : "playing", O.loop ? "  loop" : "", last_ch, gap);
  fflush(stdout);
}

static void note(const char *msg) {
  if (O.inter)
    printf("\r\033[K%s\n", msg), fflush(stdout);
  else
    fprintf(stderr, "%s\n", msg);
}

/* re-base the mapping at log time T now */
static void rebase(int64_t T) {
  lref = T;
  base_ns = now_ns();
}

static void seek_key(int64_t d, int *have, const hk_rlog_ev *ev) {
  int64_t cur = paused ? pause_lt : log_at(now_ns());
  if (*have && cur > ev->utime) cur = ev->utime;
  int64_t T = cur + d;
  if (T < start_abs) T = start_abs;
  if (d > 0 && *have && ev->utime >= T) {
    /* the pending event is beyond T: only the clock moves */
  } else if (d > 0) {
    *have = 0;
    skip_until = T;
  } else {
    *have = 0;
    if (seek_to(T)) quit = 1;
  }
  rebase(T);
  pause_lt = T;
}

/* one key; returns 1 when the playback state changed */
static int key(int k, int *have, const hk_rlog_ev *ev) {
  if (key_state == 1) {
    key_state = k == '[' ? 2 : 0;
    return 0;
  }
  if (key_state == 2) {
    key_state = 0;
    if (k == 'C') k = '/';
    else if (k == 'D') k = ',';
    else return 0;
  }
  int64_t now = now_ns();
  switch (k) {
  case 27: key_state = 1; return 0;
  case ' ':
    if (paused) {
      paused = 0;
      rebase(pause_lt);
    } else {
      pause_lt = log_at(now);
      if (*have && pause_lt > ev->utime) pause_lt = ev->utime;
      paused = 1;
    }
    return 1;
  case 's':
  case '.':
    if (paused && *have) step_req = 1;
    return paused;
  case '+':
  case '-':
    if (!paused) {
      int64_t T = log_at(now);
      if (*have && T > ev->utime) T = ev->utime;
      rebase(T);
    }
    speed = k == '+' ? speed * 2 : speed / 2;
    if (speed > 1024) speed = 1024;
    if (speed < 1.0 / 1024) speed = 1.0 / 1024;
    return 1;
  case ',':
  case '/': seek_key(k == '/' ? PLAY_SEEK_US : -PLAY_SEEK_US, have, ev); return 1;
  case 'l': O.loop = !O.loop; return 0;
  case 'q':
  case 3: quit = 1; return 1;
  default: return 0;
  }
}

static int64_t next_status;

/* wait until `until` (or forever while paused) with the keys read and the status refreshed;
 * 1 when a key changed the state (the caller re-evaluates), 0 at the deadline */
static int wait_keys(int64_t until, int *have, const hk_rlog_ev *ev) {
  for (;;) {
    if (stop_sig || quit) return 1;
    int64_t now = now_ns();
    if (now >= next_status) {
      status(*have, ev);
      next_status = now + PLAY_STATUS_NS;
    }
    if (!paused && now >= until) return 0;
    int64_t wake = next_status;
    if (!paused && until < wake) wake = until;
    /* the keys by ppoll (at once when the wait is short), the last millisecond by clock_nanosleep */
    int64_t d = wake - now - 1000000;
    if (d < 0) d = 0;
    struct timespec ts = {.tv_sec = (time_t)(d / 1000000000), .tv_nsec = (long)(d % 1000000000)};
    struct pollfd p = {.fd = STDIN_FILENO, .events = POLLIN};
    if (ppoll(&p, 1, &ts, NULL) > 0) {
      unsigned char buf[32];
      ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
      if (n <= 0) { /* the terminal went away */
        quit = 1;
        return 1;
      }
      int changed = 0;
      for (ssize_t i = 0; i < n; i++) changed |= key(buf[i], have, ev);
      if (changed) {
        status(*have, ev);
        return 1;
      }
      continue;
    }
    if (d == 0) sleep_until(wake);
  }
}

/* ---- the command ---- */

static int parse_num(const char *opt, const char *s, double *out) {
  char *e;
  errno = 0;
  double v = s ? strtod(s, &e) : 0;
  if (!s || errno || e == s || *e) {
    fprintf(stderr, "hilkit replay play: %s needs a number\n", opt);
    return -1;
  }
  *out = v;
  return 0;
}

static int split(const char *opt, char *s, const char **from, const char **to, int *n) {
  char *eq = s ? strchr(s, '=') : NULL;
  if (!eq || eq == s || !eq[1] || *n >= PLAY_MAX_MAP) {
    fprintf(stderr, "hilkit replay play: %s needs FROM=TO (at most %d)\n", opt, PLAY_MAX_MAP);
    return -1;
  }
  *eq = 0;
  from[*n] = s;
  to[(*n)++] = eq + 1;
  return 0;
}

static int parse(int argc, char **argv) {
  O.url = "udpm://239.255.76.67:7667?ttl=0";
  O.speed = 1;
  O.max_gap = 1;
  for (int i = 0; i < argc; i++) {
    const char *a = argv[i];
    char *v = i + 1 < argc ? argv[i + 1] : NULL;
    int used = 1;
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      exit(0);
    } else if (!strcmp(a, "--loop"))
      O.loop = 1, used = 0;
    else if (!strcmp(a, "--interactive"))
      O.inter = 1, used = 0;
    else if (!strcmp(a, "--quiet"))
      O.quiet = 1, used = 0;
    else if (!strcmp(a, "--shorten-gaps"))
      O.shorten = 1, used = 0;
    else if (!strcmp(a, "--url") && v)
      O.url = v;
    else if (!strcmp(a, "--can") && v)
      O.can_all = v;
    else if (!strcmp(a, "--speed")) {
      if (parse_num(a, v, &O.speed)) return -1;
      if (!(O.speed >= 1.0 / 1024 && O.speed <= 1024)) {
        fprintf(stderr, "hilkit replay play: --speed from 1/1024 to 1024\n");
        return -1;
      }
    } else if (!strcmp(a, "--max-gap")) {
      if (parse_num(a, v, &O.max_gap)) return -1;
      if (!(O.max_gap > 0)) {
        fprintf(stderr, "hilkit replay play: --max-gap must be positive\n");
        return -1;
      }
    } else if (!strcmp(a, "--start")) {
      if (parse_num(a, v, &O.start_s) || O.start_s < 0) return -1;
    } else if (!strcmp(a, "--end")) {
      if (parse_num(a, v, &O.end_s)) return -1;
      O.has_end = 1;
    } else if (!strcmp(a, "--channel") && v) {
      char re[1100];
      if (O.nre >= PLAY_MAX_RE || strlen(v) > 1000) {
        fprintf(stderr, "hilkit replay play: too many or too long --channel\n");
        return -1;
      }
      snprintf(re, sizeof re, "^(%s)$", v);
      if (regcomp(&O.re[O.nre], re, REG_EXTENDED | REG_NOSUB)) {
        fprintf(stderr, "hilkit replay play: --channel %s: not a regular expression\n", v);
        return -1;
      }
      O.nre++;
    } else if (!strcmp(a, "--remap")) {
      if (split(a, v, O.rm_from, O.rm_to, &O.nrm)) return -1;
    } else if (!strcmp(a, "--can-map")) {
      if (split(a, v, O.cm_from, O.cm_to, &O.ncm)) return -1;
    } else if (a[0] == '-' && a[1]) {
      fprintf(stderr, "hilkit replay play: unknown option or missing value: %s\n", a);
      return -1;
    } else if (!O.log)
      O.log = a, used = 0;
    else {
      fprintf(stderr, "hilkit replay play: one LOG only (%s)\n", a);
      return -1;
    }
    i += used;
  }
  if (!O.log) {
    usage(stderr);
    return -1;
  }
  if (O.has_end && O.end_s <= O.start_s) {
    fprintf(stderr, "hilkit replay play: --end must be after --start\n");
    return -1;
  }
  return 0;
}

static void summary(int64_t wall0) {
  if (O.quiet) return;
  printf("replay play: %s (%s), %llu pass(es), %.3f s wall\n", O.log, R.kind == HK_RLOG_CANDUMP ? "candump" : "LCM",
         (unsigned long long)S.passes, (double)(now_ns() - wall0) * 1e-9);
  printf("  published %llu events (%llu stepped), filtered out %llu, skipped by --start/seek %llu, "
         "errors %llu\n",
         (unsigned long long)S.published, (unsigned long long)S.steps, (unsigned long long)S.filtered,
         (unsigned long long)S.seek_skipped, (unsigned long long)S.errors);
  printf("  gaps longer than %g s: %llu (%s)\n", O.max_gap, (unsigned long long)S.gaps,
         O.shorten ? "shortened" : "kept");
  printf("  late (deadline missed by > 1 ms): %llu of %llu, lateness mean %.3f ms, max %.3f ms\n",
         (unsigned long long)S.late, (unsigned long long)S.timed,
         S.timed ? (double)S.late_sum / (double)S.timed * 1e-6 : 0.0, (double)S.late_max * 1e-6);
  printf("  per channel:\n");
  for (int i = 0; i < nch; i++) {
    const play_ch *c = &ch_tab[i];
    if (!c->sel) continue;
    if (R.kind == HK_RLOG_CANDUMP)
      printf("    %-32s -> %-12s %llu\n", c->name, c->sock >= 0 ? sk[c->sock].name : "-", (unsigned long long)c->n);
    else if (strcmp(c->out, c->name))
      printf("    %-32s -> %-24s %llu\n", c->name, c->out, (unsigned long long)c->n);
    else
      printf("    %-32s %llu\n", c->name, (unsigned long long)c->n);
  }
  if (ch_other.n) printf("    (other channels)                 %llu\n", (unsigned long long)ch_other.n);
  if (hk_rlog_damaged(&R) || R.oversize) {
    printf("  ");
    hk_rlog_print_stats(&R, stdout);
  }
}

int hk_replay_play(int argc, char **argv) {
  if (parse(argc, argv)) return 2;
  char err[256];
  if (hk_rlog_open(&R, O.log, err, sizeof err)) {
    fprintf(stderr, "hilkit replay play: %s\n", err);
    return 1;
  }
  hk_rlog_ev ev;
  play_ch *c = NULL;
  int r = hk_rlog_next(&R, &ev);
  if (r <= 0) {
    fprintf(stderr, "hilkit replay play: %s: %s\n", O.log, r ? strerror(errno) : "no events");
    hk_rlog_close(&R);
    return r ? 1 : 0;
  }
  t_first = ev.utime;
  start_abs = t_first + (int64_t)(O.start_s * 1e6);
  end_abs = t_first + (int64_t)(O.end_s * 1e6);
  int64_t max_gap_us = (int64_t)(O.max_gap * 1e6);
  if (R.kind == HK_RLOG_LCM && !(lc = lcm_create(O.url))) {
    fprintf(stderr, "hilkit replay play: lcm_create(%s) failed\n", O.url);
    hk_rlog_close(&R);
    return 1;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal; /* no SA_RESTART: the sleeps return */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  if (O.inter) {
    if (tio_raw()) {
      if (lc) lcm_destroy(lc);
      hk_rlog_close(&R);
      return 2;
    }
    printf("keys: space pause/resume, s step (paused), + - speed, left right seek 5 s, l loop, q quit\n");
  }
  speed = O.speed;
  if (seek_to(start_abs)) quit = 1;
  int64_t wall0 = now_ns();
  rebase(start_abs);
  int have = 0, have_prev = 0;
  int64_t prev_ut = 0;
  uint64_t pass_pub = 0;
  S.passes = 1;
  while (!stop_sig && !quit) {
    if (!have) {
      r = next_selected(&ev, &c);
      if (r < 0) {
        fprintf(stderr, "hilkit replay play: %s: read error: %s\n", O.log, strerror(errno));
        break;
      }
      if (r == 0) {
        if (!O.loop || S.published == pass_pub) break; /* an empty pass would spin */
        pass_pub = S.published;
        S.passes++;
        if (seek_to(start_abs)) break;
        rebase(start_abs);
        have_prev = 0;
        continue;
      }
      have = 1;
      if (have_prev && ev.utime - prev_ut > max_gap_us) {
        S.gaps++;
        if (!O.quiet) {
          char m[160];
          snprintf(m, sizeof m, "gap of %.1f s at t = %.1f s in the log (%s)", (double)(ev.utime - prev_ut) * 1e-6,
                   rel_s(prev_ut), O.shorten ? "shortened to --max-gap" : "kept: waiting it out; --shorten-gaps cuts it");
          note(m);
        }
        if (O.shorten) { /* the mapping, or the log time held by a pause, jumps over the excess */
          if (paused)
            pause_lt += ev.utime - prev_ut - max_gap_us;
          else
            lref += ev.utime - prev_ut - max_gap_us;
        }
      }
    }
    if (paused) {
      wait_keys(0, &have, &ev);
      if (step_req && have && paused) {
        step_req = 0;
        publish(c, &ev);
        S.steps++;
        pause_lt = ev.utime;
        prev_ut = ev.utime, have_prev = 1;
        have = 0;
        status(0, &ev);
      }
      continue;
    }
    int64_t dl = wall_of(ev.utime);
    if (O.inter) {
      if (wait_keys(dl, &have, &ev)) continue; /* paused, seeked, sped up: re-evaluate */
    } else
      sleep_until(dl);
    if (stop_sig) break;
    int64_t late = now_ns() - dl;
    publish(c, &ev);
    S.timed++;
    if (late > 0) S.late_sum += late;
    if (late > S.late_max) S.late_max = late;
    if (late > PLAY_LATE_NS) S.late++;
    prev_ut = ev.utime, have_prev = 1;
    have = 0;
  }
  if (O.inter) {
    status(have, &ev);
    printf("\n");
  }
  tio_restore();
  summary(wall0);
  fflush(stdout);
  for (int i = 0; i < nsk; i++) close(sk[i].fd);
  if (lc) lcm_destroy(lc);
  hk_rlog_close(&R);
  for (int i = 0; i < O.nre; i++) regfree(&O.re[i]);
  return quit == 2 || S.errors ? 1 : 0;
}
