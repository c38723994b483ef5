/* hk_lcm_hops.c - the LCM port's two in-process hops timed alone, with the real executive and
 * no network: servo in lockstep (hk_px_run), whose publish callback does what hk_lcm_run's does
 * (push the outputs into an SPSC mailbox, kick an eventfd), and a responder thread standing in
 * for the port's I/O thread that answers each outputs at once with the command naming its step.
 *
 *   hk_lcm_hops [--mode kick|spin|fdwait] [--t S] [--poll S] [--rt-priority N] [--cpu N]
 *               [--resp-priority N] [--resp-cpu N]
 *
 * kick    the responder sleeps in poll() on the eventfd (1 ms timeout), as the port's
 *         io_main does; measures hop 1, the kick to the I/O thread's wake-up
 * spin    the responder spins on the mailbox (no wake-up): hop 1 is ~0, the round trip is the
 *         lockstep wait's own discovery delay
 * fdwait  as kick, and the responder also writes a second eventfd after pushing the command,
 *         on which the lockstep wait sleeps (hk_px_config.wait_fd, as hk_lcm_run sets it to the
 *         port's cmd_fd) instead of looking every --poll
 * Per period: hop 1 = responder awake - outputs handed over; discovery = command taken (the
 * executive's post callback) - command pushed; rtt = the executive's own histogram.
 * Prints min/p50/p99/p99.9/max/mean in us of each and one key=value line:
 *   hk_lcm_hops: mode= poll_us= rtt_p50_us= rtt_p99_us= hop1_p50_us= hop1_p99_us=
 *   disc_p50_us= disc_p99_us= misses=
 * Printed, never asserted.
 */
#define _GNU_SOURCE /* pthread_setaffinity_np */
#include <errno.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include "hk_plant.h"
#include "hk_posix.h"
#include "plants/plants.h"

enum { MODE_KICK, MODE_SPIN, MODE_FDWAIT };

static hk_system sys;
static hk_px_exec ex;
static hk_px_mbox mb_out, mb_cmd;
static hk_px_hist h_hop1, h_disc;
static int g_mode = MODE_KICK, g_kick_fd = -1, g_cmd_fd = -1;
static atomic_int g_stop;
static _Atomic int64_t g_t_pub, g_t_push;

static int num(const char *s, double lo, double hi, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && *v >= lo && *v <= hi;
}

static void set_thread(pthread_t th, int prio, int cpu, const char *who) {
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)cpu, &set);
    int e = pthread_setaffinity_np(th, sizeof set, &set);
    if (e) fprintf(stderr, "hk_lcm_hops: warning: %s cpu %d: %s\n", who, cpu, strerror(e));
  }
  if (prio > 0) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = prio;
    int e = pthread_setschedparam(th, SCHED_FIFO, &sp);
    if (e) fprintf(stderr, "hk_lcm_hops: warning: %s SCHED_FIFO %d: %s\n", who, prio, strerror(e));
  }
}

/* the runner's publish: outputs into the mailbox, then the kick */
static void publish(void *ctx, const hk_px_msg *out) {
  (void)ctx;
  atomic_store_explicit(&g_t_pub, hk_px_now(), memory_order_relaxed);
  if (hk_px_mbox_push(&mb_out, out) && g_mode != MODE_SPIN) {
    uint64_t one = 1;
    if (write(g_kick_fd, &one, sizeof one) < 0) { /* saturated: the responder is awake */ }
  }
}

/* the inputs are final: the command was taken */
static int post(void *ctx, hk_px_exec *e) {
  (void)ctx, (void)e;
  hk_px_hist_add(&h_disc, hk_px_now() - atomic_load_explicit(&g_t_push, memory_order_relaxed));
  return 0;
}

static void *responder(void *arg) {
  (void)arg;
  hk_px_msg m;
  struct pollfd f = {g_kick_fd, POLLIN, 0};
  while (!atomic_load_explicit(&g_stop, memory_order_acquire)) {
    int got = 0;
    while (hk_px_mbox_pop(&mb_out, &m)) {
      got = 1;
      int64_t now = hk_px_now();
      hk_px_hist_add(&h_hop1, now - atomic_load_explicit(&g_t_pub, memory_order_relaxed));
      /* the command naming the outputs' step (the servo's one input, 0 V) */
      m.n = 1;
      m.v[0] = 0.0;
      atomic_store_explicit(&g_t_push, hk_px_now(), memory_order_relaxed);
      if (hk_px_mbox_push(&mb_cmd, &m) && g_mode == MODE_FDWAIT) {
        uint64_t one = 1;
        if (write(g_cmd_fd, &one, sizeof one) < 0) { /* saturated */ }
      }
    }
    if (g_mode == MODE_SPIN || got) continue;
    f.revents = 0;
    if (poll(&f, 1, 1) > 0 && (f.revents & POLLIN)) {
      uint64_t v;
      if (read(g_kick_fd, &v, sizeof v) < 0) { /* EAGAIN */ }
    }
  }
  return NULL;
}

static void line(const char *what, const hk_px_hist *h) {
  printf("  %-34s min %6.1f  p50 %6.1f  p99 %6.1f  p99.9 %6.1f  max %7.1f  mean %6.1f us\n", what,
         (double)h->min_ns / 1e3, (double)hk_px_hist_quantile(h, 0.5) / 1e3,
         (double)hk_px_hist_quantile(h, 0.99) / 1e3, (double)hk_px_hist_quantile(h, 0.999) / 1e3,
         (double)h->max_ns / 1e3, hk_px_hist_mean(h) / 1e3);
}

int main(int argc, char **argv) {
  double t = 10, poll_s = -1, v;
  int prio = 80, cpu = -1, rprio = 0, rcpu = -1;
  for (int i = 1; i < argc; i += 2) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      printf("usage: hk_lcm_hops [--mode kick|spin|fdwait] [--t S] [--poll S] [--rt-priority N]\n"
             "                   [--cpu N] [--resp-priority N] [--resp-cpu N]\n");
      return 0;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "hk_lcm_hops: %s needs a value\n", a);
      return 2;
    }
    const char *val = argv[i + 1];
    int ok = 1;
    if (!strcmp(a, "--mode")) {
      if (!strcmp(val, "kick")) g_mode = MODE_KICK;
      else if (!strcmp(val, "spin")) g_mode = MODE_SPIN;
      else if (!strcmp(val, "fdwait")) g_mode = MODE_FDWAIT;
      else ok = 0;
    } else if (!(ok = num(val, 0, 1e9, &v))) {
    } else if (!strcmp(a, "--t")) ok = (t = v) > 0;
    else if (!strcmp(a, "--poll")) ok = (poll_s = v) <= 0.1;
    else if (!strcmp(a, "--rt-priority")) ok = v <= 99 && (prio = (int)v) >= 0;
    else if (!strcmp(a, "--cpu")) ok = v <= 1023 && (cpu = (int)v) >= 0;
    else if (!strcmp(a, "--resp-priority")) ok = v <= 99 && (rprio = (int)v) >= 0;
    else if (!strcmp(a, "--resp-cpu")) ok = v <= 1023 && (rcpu = (int)v) >= 0;
    else ok = 0;
    if (!ok) {
      fprintf(stderr, "hk_lcm_hops: %s %s: bad option or value\n", a, val);
      return 2;
    }
  }
  const hk_plant *p = &hk_plant_servo;
  if (hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP) != HK_OK) {
    fprintf(stderr, "servo: %s\n", sys.msg.text);
    return 1;
  }
  if (p->defaults) p->defaults(&sys);
  g_kick_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  g_cmd_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (g_kick_fd < 0 || g_cmd_fd < 0) {
    fprintf(stderr, "hk_lcm_hops: eventfd: %s\n", strerror(errno));
    return 1;
  }
  hk_px_mbox_init(&mb_out);
  hk_px_mbox_init(&mb_cmd);
  hk_px_hist_init(&h_hop1, 1000);
  hk_px_hist_init(&h_disc, 1000);
  hk_px_config c;
  hk_px_config_default(&c);
  c.pace = HK_PX_LOCKSTEP;
  c.period = 1e-3;
  c.periods = (uint64_t)(t * 1e4); /* lockstep runs as fast as the loop closes: a cap */
  c.timeout = 1.0;
  c.cmd = &mb_cmd;
  c.publish = publish;
  c.post = post;
  c.rt_priority = prio;
  c.cpu = cpu;
  c.lock_memory = 1;
  c.dma_latency = 1;
  if (g_mode == MODE_FDWAIT) c.wait_fd = g_cmd_fd;
  if (poll_s >= 0) c.poll = poll_s;
  if (hk_px_init(&ex, &sys, &c) != HK_OK) {
    fprintf(stderr, "executive: %s\n", ex.msg.text);
    return 1;
  }
  atomic_init(&g_stop, 0);
  pthread_t th;
  if (pthread_create(&th, NULL, responder, NULL) != 0) {
    fprintf(stderr, "hk_lcm_hops: pthread_create failed\n");
    return 1;
  }
  set_thread(th, rprio, rcpu, "responder");
  hk_px_rt_setup(&ex);
  /* run for t wall seconds at most: a timer thread is overkill, cap the periods instead */
  int64_t t_end = hk_px_now() + (int64_t)(t * 1e9);
  ex.cfg.periods = 0;
  hk_status st = HK_OK;
  while (hk_px_now() < t_end && st == HK_OK) {
    ex.cfg.periods = ex.st.periods + 1000;
    st = hk_px_run(&ex);
  }
  hk_px_rt_release(&ex);
  atomic_store_explicit(&g_stop, 1, memory_order_release);
  pthread_join(th, NULL);
  static const char *names[] = {"kick", "spin", "fdwait"};
  printf("hk_lcm_hops: servo lockstep, %llu periods in %.1f s, mode %s, poll %.1f us, RT SCHED_FIFO %d "
         "cpu %d, responder SCHED_FIFO %d cpu %d; misses %llu\n",
         (unsigned long long)ex.st.periods, t, names[g_mode], ex.cfg.poll * 1e6, prio, cpu, rprio,
         rcpu, (unsigned long long)ex.st.wd_misses);
  line("round trip (executive's rtt)", &ex.rtt);
  line("hop 1: kick -> responder awake", &h_hop1);
  line("discovery: pushed -> taken", &h_disc);
  printf("hk_lcm_hops: mode=%s poll_us=%.1f rtt_p50_us=%.1f rtt_p99_us=%.1f hop1_p50_us=%.1f "
         "hop1_p99_us=%.1f disc_p50_us=%.1f disc_p99_us=%.1f rtt_mean_us=%.1f misses=%llu\n",
         names[g_mode], ex.cfg.poll * 1e6, (double)hk_px_hist_quantile(&ex.rtt, 0.5) / 1e3,
         (double)hk_px_hist_quantile(&ex.rtt, 0.99) / 1e3,
         (double)hk_px_hist_quantile(&h_hop1, 0.5) / 1e3,
         (double)hk_px_hist_quantile(&h_hop1, 0.99) / 1e3,
         (double)hk_px_hist_quantile(&h_disc, 0.5) / 1e3,
         (double)hk_px_hist_quantile(&h_disc, 0.99) / 1e3, hk_px_hist_mean(&ex.rtt) / 1e3,
         (unsigned long long)ex.st.wd_misses);
  return st == HK_OK ? 0 : 1;
}
