/* hk_px_exec.c - the periodic executive: deadlines, overrun policy, lockstep, TET. */
#define _GNU_SOURCE /* pthread_setaffinity_np, CPU_SET; clock_nanosleep under -std=c11 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "hk_posix.h"

#define NS_PER_S 1000000000LL
/* TET and wake-up bins: 1 us wide, 4.096 ms span (a longer sample lands in the last bin) */
#define HIST_BIN_NS 1000
/* stack pre-faulted after mlockall, so the run takes no page fault on it */
#define PREFAULT_BYTES (64 * 1024)

int64_t hk_px_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * NS_PER_S + ts.tv_nsec;
}

static void mono_sleep_until(int64_t t) {
  struct timespec ts = {(time_t)(t / NS_PER_S), (long)(t % NS_PER_S)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR) {
  }
}

static int64_t now_ns(const hk_px_exec *ex) {
  return ex->cfg.clock.now ? ex->cfg.clock.now(ex->cfg.clock.ctx) : hk_px_now();
}

static void sleep_until(const hk_px_exec *ex, int64_t t) {
  if (ex->cfg.clock.sleep_until)
    ex->cfg.clock.sleep_until(ex->cfg.clock.ctx, t);
  else
    mono_sleep_until(t);
}

void hk_px_config_default(hk_px_config *c) {
  memset(c, 0, sizeof *c);
  c->pace = HK_PX_REALTIME;
  c->period = 1e-3;
  c->speed = 1.0;
  c->overrun = HK_PX_SKIP;
  c->catchup_max = 4;
  c->timeout = 1.0;
  c->watchdog = HK_PX_HOLD;
  c->poll = 20e-6;
  c->cpu = -1;
  c->wait_fd = -1;
}

void hk_px_clear_stats(hk_px_exec *ex) {
  memset(&ex->st, 0, sizeof ex->st);
  hk_px_hist_init(&ex->tet, HIST_BIN_NS);
  hk_px_hist_init(&ex->wake, HIST_BIN_NS);
  hk_px_hist_init(&ex->rtt, HIST_BIN_NS);
}

#define FAIL(st, ...)                    \
  do {                                   \
    hk_msgf(&ex->msg, __VA_ARGS__);      \
    return (st);                         \
  } while (0)

hk_status hk_px_init(hk_px_exec *ex, hk_system *s, const hk_px_config *cfg) {
  memset(ex, 0, sizeof *ex);
  ex->dma_fd = -1;
  atomic_init(&ex->stop, 0);
  if (s == NULL || cfg == NULL) FAIL(HK_EINVAL, "executive: no system or no configuration");
  if (!s->ready) FAIL(HK_ESTATE, "executive: the system is not finalized");
  ex->sys = s;
  ex->cfg = *cfg;
  const hk_px_config *c = &ex->cfg;
  if ((unsigned)c->pace > HK_PX_LOCKSTEP) FAIL(HK_EINVAL, "executive: pace %d unknown", (int)c->pace);
  if (!(c->period > 0) || !(c->period <= 10.0))
    FAIL(HK_EINVAL, "executive: period %g s outside (0, 10]", c->period);
  double r = c->period / s->h;
  double nr = floor(r + 0.5);
  if (nr < 1 || fabs(r - nr) > 1e-9 * nr || nr > 1e6)
    FAIL(HK_EINVAL, "executive: period %g s is not a whole number of steps h = %g s (ratio %.9g)", c->period,
         s->h, r);
  ex->steps_per_period = (uint32_t)nr;
  if (!(c->speed > 0) || !(c->speed <= 1e6)) FAIL(HK_EINVAL, "executive: speed %g outside (0, 1e6]", c->speed);
  ex->period_ns = (int64_t)floor(c->period / c->speed * 1e9 + 0.5);
  if (ex->period_ns < 1) FAIL(HK_EINVAL, "executive: wall period below 1 ns (period %g s, speed %g)", c->period, c->speed);
  if ((unsigned)c->overrun > HK_PX_CATCHUP) FAIL(HK_EINVAL, "executive: overrun policy %d unknown", (int)c->overrun);
  if ((unsigned)c->watchdog > HK_PX_SAFE) FAIL(HK_EINVAL, "executive: watchdog policy %d unknown", (int)c->watchdog);
  if (c->pace == HK_PX_LOCKSTEP) {
    if (c->cmd == NULL) FAIL(HK_EINVAL, "executive: lockstep needs a command mailbox (cfg.cmd)");
    if (!(c->timeout > 0) || !(c->timeout <= 3600))
      FAIL(HK_EINVAL, "executive: lockstep timeout %g s outside (0, 3600]", c->timeout);
  }
  if (!(c->poll >= 0) || !(c->poll <= 0.1)) FAIL(HK_EINVAL, "executive: poll %g s outside [0, 0.1]", c->poll);
  if (c->rt_priority < 0 || c->rt_priority > 99)
    FAIL(HK_EINVAL, "executive: rt_priority %d outside 0..99", c->rt_priority);
  if (s->n_ext_in > HK_PX_MAX_SIG || s->n_ext_out > HK_PX_MAX_SIG)
    FAIL(HK_ENOSPACE, "executive: more than HK_PX_MAX_SIG = %d external signals", HK_PX_MAX_SIG);
  for (int i = 0; i < s->n_ext_in; i++)
    if (!isfinite(c->safe[i])) FAIL(HK_EINVAL, "executive: safe value of input %s not finite", s->ext_in_name[i]);
  hk_px_clear_stats(ex);
  return HK_OK;
}

/* ---- real-time set-up (before the run) ---- */

int hk_px_rt_setup(hk_px_exec *ex) {
  const hk_px_config *c = &ex->cfg;
  char warn[256] = "";
  size_t wl = 0;
#define WARN(...)                                                                          \
  do {                                                                                     \
    if (wl < sizeof warn) {                                                                \
      int k_ = snprintf(warn + wl, sizeof warn - wl, "%s", wl ? "; " : "");                 \
      if (k_ > 0) wl += (size_t)k_;                                                        \
    }                                                                                      \
    if (wl < sizeof warn) {                                                                \
      int k_ = snprintf(warn + wl, sizeof warn - wl, __VA_ARGS__);                          \
      if (k_ > 0) wl += (size_t)k_;                                                        \
    }                                                                                      \
  } while (0)
  if (c->lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      ex->got |= HK_PX_GOT_MLOCK;
      volatile unsigned char stack[PREFAULT_BYTES];
      for (size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
    } else {
      WARN("mlockall refused (%s)", strerror(errno));
    }
  }
  if (c->cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)c->cpu, &set);
    int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    if (e == 0)
      ex->got |= HK_PX_GOT_CPU;
    else
      WARN("CPU %d affinity refused (%s)", c->cpu, strerror(e));
  }
  if (c->rt_priority > 0) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = c->rt_priority;
    int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (e == 0)
      ex->got |= HK_PX_GOT_FIFO;
    else
      WARN("SCHED_FIFO %d refused (%s), normal priority", c->rt_priority, strerror(e));
  }
  if (c->dma_latency && ex->dma_fd < 0) {
    int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    int32_t zero = 0;
    if (fd >= 0 && write(fd, &zero, sizeof zero) == (ssize_t)sizeof zero) {
      ex->dma_fd = fd;
      ex->got |= HK_PX_GOT_DMA;
    } else {
      WARN("/dev/cpu_dma_latency not held (%s)", strerror(errno));
      if (fd >= 0) close(fd);
    }
  }
#undef WARN
  if (wl) {
    hk_msgf(&ex->msg, "%s", warn);
    fprintf(stderr, "hk_posix: warning: %s; timing will be less regular\n", warn);
  }
  return ex->got;
}

void hk_px_rt_release(hk_px_exec *ex) {
  if (ex->got & HK_PX_GOT_FIFO) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
  }
  if (ex->got & HK_PX_GOT_MLOCK) munlockall();
  if (ex->dma_fd >= 0) close(ex->dma_fd);
  ex->dma_fd = -1;
  ex->got = 0;
}

/* ---- signals in SI ---- */

void hk_px_outputs(const hk_px_exec *ex, hk_px_msg *msg) {
  const hk_system *s = ex->sys;
  msg->step = s->n;
  msg->n = (uint32_t)s->n_ext_out;
  msg->flags = 0;
  for (int i = 0; i < s->n_ext_out && i < HK_PX_MAX_SIG; i++)
    msg->v[i] = hk_sys_get_output_si(s, i);
}

static void set_inputs_si(hk_system *s, const double *v, int n) {
  for (int i = 0; i < n && i < s->n_ext_in; i++)
    hk_sys_set_input(s, i, hk_from_double(v[i] / s->sig_scale[s->ext_in_sig[i]]));
}

void hk_px_apply(hk_px_exec *ex, const hk_px_msg *msg) {
  set_inputs_si(ex->sys, msg->v, msg->n > HK_PX_MAX_SIG ? HK_PX_MAX_SIG : (int)msg->n);
}

/* ---- the run ---- */

void hk_px_stop(hk_px_exec *ex) { atomic_store_explicit(&ex->stop, 1, memory_order_relaxed); }

/* lockstep: wait for the command naming step n until the timeout; returns the ns waited */
static int64_t lockstep_wait(hk_px_exec *ex, uint64_t n) {
  const hk_px_config *c = &ex->cfg;
  int64_t t0 = now_ns(ex), t = t0;
  int64_t limit = t0 + (int64_t)(c->timeout * 1e9);
  int64_t poll = (int64_t)(c->poll * 1e9);
  for (;;) {
    /* bounded: at most a full mailbox per look */
    for (int k = 0; k < HK_PX_MBOX_CAP && hk_px_mbox_pop(c->cmd, &ex->cmd); k++) {
      if (ex->cmd.step == n) {
        hk_px_apply(ex, &ex->cmd);
        ex->st.cmd_ok++;
        return now_ns(ex) - t0;
      }
      ex->st.cmd_stale++;
    }
    if (t >= limit || atomic_load_explicit(&ex->stop, memory_order_relaxed)) break;
    if (c->wait_fd > 0) {
      /* asleep until the producer signals a push (or the deadline): a push after the look
       * above leaves the eventfd readable, so none is missed */
      int64_t left = limit - t;
      struct timespec ts = {(time_t)(left / 1000000000), (long)(left % 1000000000)};
      struct pollfd pf = {c->wait_fd, POLLIN, 0};
      if (ppoll(&pf, 1, &ts, NULL) > 0) {
        uint64_t v;
        if (read(c->wait_fd, &v, sizeof v) < 0) { /* EAGAIN: already taken */ }
      }
    } else if (poll > 0) {
      int64_t w = t + poll < limit ? t + poll : limit;
      sleep_until(ex, w);
    } else {
      sched_yield();
    }
    t = now_ns(ex);
  }
  ex->st.wd_misses++;
  if (c->watchdog == HK_PX_SAFE) set_inputs_si(ex->sys, c->safe, ex->sys->n_ext_in);
  return now_ns(ex) - t0;
}

/* one period: outputs, I/O, lockstep exchange, N steps. Returns the lockstep wait in ns,
 * sets *quit when the I/O callback asks to stop, *st on a failed step */
static int64_t period(hk_px_exec *ex, int *quit, hk_status *st) {
  hk_system *s = ex->sys;
  const hk_px_config *c = &ex->cfg;
  int64_t waited = 0;
  ex->st.last_step = s->n;
  *st = hk_sys_step1(s);
  if (*st != HK_OK) return 0;
  if (c->pace != HK_PX_LOCKSTEP && c->cmd) {
    /* free-running: the newest command wins (bounded drain) */
    int got = 0;
    for (int k = 0; k < HK_PX_MBOX_CAP && hk_px_mbox_pop(c->cmd, &ex->cmd); k++) got = 1;
    if (got) hk_px_apply(ex, &ex->cmd);
  }
  if (c->io && c->io(c->ctx, ex) != 0) *quit = 1;
  if (c->publish || c->pace == HK_PX_LOCKSTEP) {
    hk_px_outputs(ex, &ex->out);
    if (c->publish) c->publish(c->ctx, &ex->out);
  }
  if (c->pace == HK_PX_LOCKSTEP) {
    waited = lockstep_wait(ex, ex->out.step);
    hk_px_hist_add(&ex->rtt, waited);
  }
  if (c->post && c->post(c->ctx, ex) != 0) *quit = 1;
  *st = hk_sys_step2(s);
  for (uint32_t k = 1; k < ex->steps_per_period && *st == HK_OK; k++) *st = hk_sys_step(s);
  return waited;
}

hk_status hk_px_run(hk_px_exec *ex) {
  const hk_px_config *c = &ex->cfg;
  const int64_t P = ex->period_ns;
  const int rt = c->pace == HK_PX_REALTIME;
  hk_status st = HK_OK;
  int quit = 0;
  int64_t owed = 0;          /* catch-up: deadlines already passed, still to be run */
  int64_t next = now_ns(ex); /* the first period starts now */
  while (!quit && !atomic_load_explicit(&ex->stop, memory_order_relaxed) &&
         (c->periods == 0 || ex->st.periods < c->periods)) {
    int64_t wake = now_ns(ex);
    if (rt) {
      if (owed > 0) {
        owed--; /* its deadline has passed: run it at once */
        ex->st.caught_up++;
      } else if (wake < next) {
        sleep_until(ex, next);
        wake = now_ns(ex);
      }
      hk_px_hist_add(&ex->wake, wake - next);
    }
    int64_t waited = period(ex, &quit, &st);
    int64_t end = now_ns(ex);
    hk_px_hist_add(&ex->tet, end - wake - waited);
    ex->st.periods++;
    if (st != HK_OK) {
      ex->st.fault = st;
      break;
    }
    if (!rt) continue;
    next += P;
    owed = 0;
    if (end > next) {
      /* a fresh overrun only if the next deadline was still ahead when this period began;
       * a period run late (catching up, or woken late by a host stall) is counted through
       * the deadlines it leaves behind */
      if (wake < next) ex->st.overruns++;
      int64_t behind = (end - next) / P + 1; /* deadlines at or before end */
      int64_t keep = c->overrun == HK_PX_CATCHUP ? (int64_t)c->catchup_max : 0;
      if (behind > keep) {
        ex->st.skipped += (uint64_t)(behind - keep);
        next += (behind - keep) * P;
        behind = keep;
      }
      owed = behind;
    }
  }
  return st;
}

/* ---- test cases ---- */

void hk_px_reset(hk_px_exec *ex) {
  hk_sys_reset(ex->sys);
  hk_px_clear_stats(ex);
}

void hk_px_save(const hk_px_exec *ex, hk_sys_snap *snap) { hk_sys_save(ex->sys, snap); }

void hk_px_restore(hk_px_exec *ex, const hk_sys_snap *snap) { hk_sys_restore(ex->sys, snap); }
