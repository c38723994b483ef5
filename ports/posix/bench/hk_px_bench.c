/* hk_px_bench.c - wake-up latency of the executive: servo at 1 kHz I/O (h = 1e-4, 10 steps a
 * period) for 10 s in real time under SCHED_FIFO 80, mlockall and /dev/cpu_dma_latency 0 when
 * permitted. Prints wake-up latency and TET p50/p99/max and the overrun counters, to be set
 * beside `cyclictest -m -p 80 -i 1000 -l 10000 -q` run on the same machine. Printed, never
 * asserted. Usage: hk_px_bench [seconds [rate_hz [cpu]]] */
#include <stdio.h>
#include <stdlib.h>

#include "hk_plant.h"
#include "hk_posix.h"
#include "plants/plants.h"

static hk_system sys;
static hk_px_exec ex;

static void print_hist(const char *what, const hk_px_hist *h) {
  printf("%-18s n %llu  min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  mean %.1f us\n", what,
         (unsigned long long)h->n, (double)h->min_ns / 1e3, (double)hk_px_hist_quantile(h, 0.5) / 1e3,
         (double)hk_px_hist_quantile(h, 0.99) / 1e3, (double)hk_px_hist_quantile(h, 0.999) / 1e3,
         (double)h->max_ns / 1e3, hk_px_hist_mean(h) / 1e3);
}

/* samples at or above t (to a bin width) */
static uint64_t count_above(const hk_px_hist *h, int64_t t) {
  uint64_t c = 0;
  for (int64_t i = t / h->bin_ns; i < HK_PX_HIST_BINS; i++) c += h->bin[i];
  return c;
}

int main(int argc, char **argv) {
  double seconds = argc > 1 ? atof(argv[1]) : 10.0;
  double rate = argc > 2 ? atof(argv[2]) : 1000.0;
  int cpu = argc > 3 ? atoi(argv[3]) : -1;
  if (!(seconds > 0) || !(rate > 0)) {
    fprintf(stderr, "usage: hk_px_bench [seconds [rate_hz [cpu]]]\n");
    return 2;
  }
  const hk_plant *p = &hk_plant_servo;
  if (hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_RESET) != HK_OK) {
    fprintf(stderr, "servo: %s\n", sys.msg.text);
    return 1;
  }
  if (p->defaults) p->defaults(&sys);
  hk_px_config c;
  hk_px_config_default(&c);
  c.pace = HK_PX_REALTIME;
  c.period = 1.0 / rate;
  c.periods = (uint64_t)(seconds * rate + 0.5);
  c.overrun = HK_PX_SKIP;
  c.rt_priority = 80;
  c.lock_memory = 1;
  c.dma_latency = 1;
  c.cpu = cpu;
  if (hk_px_init(&ex, &sys, &c) != HK_OK) {
    fprintf(stderr, "executive: %s\n", ex.msg.text);
    return 1;
  }
  int got = hk_px_rt_setup(&ex);
  printf("hk_px_bench: servo, %s, h = %g s, %u steps per %.0f Hz period, %.1f s; SCHED_FIFO %s, mlockall %s, "
         "cpu_dma_latency %s, affinity %s\n",
         hk_method_name(p->method), sys.h, ex.steps_per_period, rate, seconds, got & HK_PX_GOT_FIFO ? "yes" : "no",
         got & HK_PX_GOT_MLOCK ? "yes" : "no", got & HK_PX_GOT_DMA ? "yes" : "no",
         got & HK_PX_GOT_CPU ? "yes" : (cpu < 0 ? "not asked" : "no"));
  hk_status st = hk_px_run(&ex);
  hk_px_rt_release(&ex);
  hk_px_status s = hk_px_get_status(&ex);
  print_hist("wake-up latency", &ex.wake);
  print_hist("TET", &ex.tet);
  printf("periods %llu  overruns %llu  skipped %llu  wake-ups later than 100 us: %llu, than 1 ms: %llu  status %s\n",
         (unsigned long long)s.periods, (unsigned long long)s.overruns, (unsigned long long)s.skipped,
         (unsigned long long)count_above(&ex.wake, 100000), (unsigned long long)count_above(&ex.wake, 1000000),
         hk_status_name(st));
  return st == HK_OK ? 0 : 1;
}
