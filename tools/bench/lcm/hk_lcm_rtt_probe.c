/* hk_lcm_rtt_probe.c - where the plant's lockstep round trip goes: the servo in lockstep through
 * the real runner (ports/lcm/hk_lcm_run: executive + LCM port + its I/O thread), exactly as
 * `hilkit run servo --lcm on --pace lockstep` runs it, with the knobs `hilkit run` does not
 * have. Run hk_pid_servo (or any controller answering outputs_t) beside it.
 *
 *   hk_lcm_rtt_probe [--t S] [--io-rate HZ] [--h S] [--url U] [--prefix P] [--poll S]
 *                    [--rt-priority N] [--cpu N] [--io-priority N] [--io-cpu N] [--dma on|off]
 *                    [--pace lockstep|realtime] [--lcm on|off] [--wait-fd on|off]
 *
 * --wait-fd      on (default, as hk_lcm_run does): the lockstep wait sleeps on the port's
 *                command eventfd (hk_px_config.wait_fd); off: it polls the mailbox every --poll
 * --poll S       with --wait-fd off, the lockstep poll period hk_px_config.poll (default 20e-6,
 *                the executive's default; 0: sched_yield between looks)
 * --rt-priority  SCHED_FIFO of the real-time thread (default 80, as hilkit run; 0: none)
 * --cpu N        pin the real-time thread (default: none, as hilkit run)
 * --io-priority  SCHED_FIFO of the port's I/O thread, set from outside once the run starts
 *                (default 0: SCHED_OTHER, as the port creates it)
 * --io-cpu N     pin the port's I/O thread (default: none)
 * Prints the executive's round-trip histogram (outputs handed to the port until their command
 * is taken) as p50/p99/p99.9/max/mean in us, and one key=value line:
 *   hk_lcm_rtt_probe: n= misses= p50_us= p99_us= p999_us= max_us= mean_us= poll_us= rt_prio=
 *   io_prio= loops= (loops: the I/O thread's poll() returns, per period)
 * --pace realtime (with --lcm off: `hilkit run servo --lcm off --pace realtime`, the same
 * runner and set-up) prints instead the wake-up latency, the TET, the overruns and skipped
 * deadlines of hilkit's summary and the count that stands beside cyclictest's late wake-ups:
 * periods woken a whole period or more behind their deadline (which the executive's overrun
 * counter leaves out: such a period is late before it starts, and its deadlines are skipped):
 *   hk_lcm_rtt_probe: pace=realtime rate_hz= periods= late= overruns= skipped= wake_p50_us=
 *   wake_p99_us= wake_max_us= tet_p99_us=
 * Printed, never asserted.
 */
#define _GNU_SOURCE /* pthread_setaffinity_np */
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hk_lcm_run.h"
#include "hk_plant.h"
#include "plants/plants.h"

static hk_system sys;
static hk_lcm_runner R;
static int g_io_prio, g_io_cpu = -1, g_wait_fd = 1;

static int num(const char *s, double lo, double hi, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && *v >= lo && *v <= hi;
}

/* on the real-time thread just before the first period: the port's I/O thread exists now */
static void on_start(void *ctx) {
  (void)ctx;
  if (!g_wait_fd) R.ex.cfg.wait_fd = -1; /* back to polling every cfg.poll */
  if (g_io_cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)g_io_cpu, &set);
    int e = pthread_setaffinity_np(R.port.thread, sizeof set, &set);
    if (e) fprintf(stderr, "hk_lcm_rtt_probe: warning: I/O thread cpu %d: %s\n", g_io_cpu, strerror(e));
  }
  if (g_io_prio > 0) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = g_io_prio;
    int e = pthread_setschedparam(R.port.thread, SCHED_FIFO, &sp);
    if (e) fprintf(stderr, "hk_lcm_rtt_probe: warning: I/O thread SCHED_FIFO %d: %s\n", g_io_prio, strerror(e));
  }
}

static double q_us(const hk_px_hist *h, double q) { return (double)hk_px_hist_quantile(h, q) / 1e3; }

/* samples at or above t ns (to a bin width; the last bin holds everything beyond it) */
static uint64_t count_above(const hk_px_hist *h, int64_t t) {
  uint64_t c = 0;
  for (int64_t i = t / h->bin_ns; i < HK_PX_HIST_BINS; i++) c += h->bin[i];
  return c;
}

int main(int argc, char **argv) {
  static hk_lcm_run_config c;
  hk_lcm_run_config_default(&c);
  const hk_plant *p = &hk_plant_servo;
  c.plant = p->name;
  c.method = hk_method_name(p->method);
  c.lcm = 1;
  c.px.pace = HK_PX_LOCKSTEP;
  c.px.rt_priority = 80;
  c.px.lock_memory = 1;
  c.px.dma_latency = 1;
  c.px.timeout = 1.0;
  snprintf(c.port.prefix, sizeof c.port.prefix, "HK_SERVO_");
  double t = 10, rate = 1000, hstep = p->h, v;
  for (int i = 1; i < argc; i += 2) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      printf("usage: hk_lcm_rtt_probe [--t S] [--io-rate HZ] [--url U] [--prefix P] [--poll S]\n"
             "       [--rt-priority N] [--cpu N] [--io-priority N] [--io-cpu N] [--dma on|off]\n"
             "       [--pace lockstep|realtime] [--lcm on|off] [--h S] [--wait-fd on|off]\n");
      return 0;
    }
    if (i + 1 >= argc) {
      fprintf(stderr, "hk_lcm_rtt_probe: %s needs a value\n", a);
      return 2;
    }
    const char *val = argv[i + 1];
    int ok = 1;
    if (!strcmp(a, "--url")) ok = strlen(val) < sizeof c.port.url && snprintf(c.port.url, sizeof c.port.url, "%s", val) > 0;
    else if (!strcmp(a, "--prefix")) ok = strlen(val) < sizeof c.port.prefix && snprintf(c.port.prefix, sizeof c.port.prefix, "%s", val) > 0;
    else if (!strcmp(a, "--pace")) {
      ok = !strcmp(val, "lockstep") || !strcmp(val, "realtime");
      c.px.pace = !strcmp(val, "realtime") ? HK_PX_REALTIME : HK_PX_LOCKSTEP;
    } else if (!strcmp(a, "--lcm")) {
      ok = !strcmp(val, "on") || !strcmp(val, "off");
      c.lcm = !strcmp(val, "on");
    } else if (!strcmp(a, "--wait-fd")) {
      ok = !strcmp(val, "on") || !strcmp(val, "off");
      g_wait_fd = !strcmp(val, "on");
    } else if (!strcmp(a, "--dma")) {
      ok = !strcmp(val, "on") || !strcmp(val, "off");
      c.px.dma_latency = !strcmp(val, "on");
    } else if (!(ok = num(val, 0, 1e9, &v))) {
    } else if (!strcmp(a, "--t")) ok = (t = v) > 0;
    else if (!strcmp(a, "--io-rate")) ok = (rate = v) > 0;
    else if (!strcmp(a, "--h")) ok = (hstep = v) > 0;
    else if (!strcmp(a, "--poll")) ok = (c.px.poll = v) <= 0.1;
    else if (!strcmp(a, "--rt-priority")) ok = v <= 99 && (c.px.rt_priority = (int)v) >= 0;
    else if (!strcmp(a, "--cpu")) ok = v <= 1023 && (c.px.cpu = (int)v) >= 0;
    else if (!strcmp(a, "--io-priority")) ok = v <= 99 && (g_io_prio = (int)v) >= 0;
    else if (!strcmp(a, "--io-cpu")) ok = v <= 1023 && (g_io_cpu = (int)v) >= 0;
    else {
      fprintf(stderr, "hk_lcm_rtt_probe: unknown option %s\n", a);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "hk_lcm_rtt_probe: %s %s: bad value\n", a, val);
      return 2;
    }
  }
  hk_status st = hk_plant_setup(p, &sys, p->method, hstep, NULL, HK_GUARD_STOP);
  if (st != HK_OK) {
    fprintf(stderr, "servo: %s\n", sys.msg.text);
    return 1;
  }
  if (p->defaults) p->defaults(&sys);
  /* as hilkit run: the period a whole number of steps, the catch-up bound 2 (skip policy) */
  c.px.period = floor(1.0 / rate / sys.h + 0.5) * sys.h;
  c.px.catchup_max = 2;
  if (c.px.pace == HK_PX_REALTIME) c.start_timeout = 0;
  c.px.periods = (uint64_t)(t * rate + 0.5);
  c.status_period = 0.1;
  c.on_start = on_start;
  st = hk_lcm_run(&R, &sys, &c);
  const hk_px_exec *ex = &R.ex;
  if (c.px.pace == HK_PX_REALTIME) {
    const hk_px_hist *w = &ex->wake;
    if (w->n == 0) {
      fprintf(stderr, "hk_lcm_rtt_probe: %s: no period ran (%s)\n", hk_status_name(st), R.msg.text);
      return 1;
    }
    int64_t per_ns = (int64_t)floor(c.px.period * 1e9 + 0.5);
    uint64_t late = count_above(w, per_ns);
    printf("servo realtime via hk_lcm_run, LCM %s, %g Hz, h = %g s, %llu periods: wake-up p50 %.1f  p99 %.1f  "
           "max %.1f us; woken >= a period late %llu; overruns %llu, skipped %llu; TET p99 %.1f us\n",
           c.lcm ? "on" : "off", 1.0 / c.px.period, sys.h, (unsigned long long)ex->st.periods,
           q_us(w, 0.5), q_us(w, 0.99), (double)w->max_ns / 1e3, (unsigned long long)late,
           (unsigned long long)ex->st.overruns, (unsigned long long)ex->st.skipped, q_us(&ex->tet, 0.99));
    printf("hk_lcm_rtt_probe: pace=realtime rate_hz=%g periods=%llu late=%llu overruns=%llu skipped=%llu "
           "wake_p50_us=%.1f wake_p99_us=%.1f wake_max_us=%.1f tet_p99_us=%.1f\n",
           1.0 / c.px.period, (unsigned long long)ex->st.periods, (unsigned long long)late,
           (unsigned long long)ex->st.overruns, (unsigned long long)ex->st.skipped, q_us(w, 0.5),
           q_us(w, 0.99), (double)w->max_ns / 1e3, q_us(&ex->tet, 0.99));
    return st == HK_OK ? 0 : 1;
  }
  if (ex->rtt.n == 0) {
    fprintf(stderr, "hk_lcm_rtt_probe: %s: no round trip (%s)\n", hk_status_name(st), R.msg.text);
    return 1;
  }
  const hk_px_hist *h = &ex->rtt;
  hk_lcm_port_counts pc = hk_lcm_port_get_counts(&R.port);
  double loops = (double)pc.loops / (double)ex->st.periods;
  printf("servo lockstep via hk_lcm_run on %s, %llu periods; wait %s, poll %.1f us, RT SCHED_FIFO %d cpu %d, "
         "I/O thread SCHED_FIFO %d cpu %d\n",
         c.port.url[0] ? c.port.url : HK_LCM_DEFAULT_URL, (unsigned long long)ex->st.periods,
         g_wait_fd ? "on the command eventfd" : "polling", c.px.poll * 1e6, c.px.rt_priority, c.px.cpu, g_io_prio, g_io_cpu);
  printf("round trip: min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  mean %.1f us; misses %llu; "
         "I/O loops per period %.2f\n",
         (double)h->min_ns / 1e3, q_us(h, 0.5), q_us(h, 0.99), q_us(h, 0.999),
         (double)h->max_ns / 1e3, hk_px_hist_mean(h) / 1e3, (unsigned long long)ex->st.wd_misses, loops);
  printf("hk_lcm_rtt_probe: n=%llu misses=%llu p50_us=%.1f p99_us=%.1f p999_us=%.1f max_us=%.1f "
         "mean_us=%.1f wait_fd=%d poll_us=%.1f rt_prio=%d io_prio=%d loops=%.2f\n",
         (unsigned long long)h->n, (unsigned long long)ex->st.wd_misses, q_us(h, 0.5), q_us(h, 0.99),
         q_us(h, 0.999), (double)h->max_ns / 1e3, hk_px_hist_mean(h) / 1e3, g_wait_fd, c.px.poll * 1e6,
         c.px.rt_priority, g_io_prio, loops);
  return st == HK_OK ? 0 : 1;
}
