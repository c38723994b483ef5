/* hk_lcm_pingpong.c - the baseline of the plant's LCM round trip: the minimal liblcm ping-pong
 * between two processes, written the way a first-time liblcm user would (one thread each,
 * lcm_publish then lcm_handle on the main thread until the answer is there).
 *
 *   hk_lcm_pingpong pong [--url U] [--prefix P] [--idle S] [--rt-priority N] [--cpu N]
 *   hk_lcm_pingpong ping [--url U] [--prefix P] [--n N] [--warmup W] [--size B | --size B:R]
 *                        [--timeout-ms MS] [--rt-priority N] [--cpu N] [--dma on|off]
 *
 * pong echoes every message on <P>PING as a message of the size the ping names on <P>PONG.
 * ping publishes N + W messages of B bytes (default 281, an encoded outputs_t) and asks for
 * answers of R bytes (default 273, an encoded command_t; --size B alone: R = B), each after the
 * previous answer came (or --timeout-ms passed: counted lost). The first W are not counted.
 * Round trip = CLOCK_MONOTONIC from just before lcm_publish to the return of the handler that
 * took the answer. Printed: p50, p99, p99.9, max and mean in us, quantiles taken as the
 * executive's 1 us histogram takes them (the upper edge of the 1 us bin holding the
 * ceil(q n)-th sample, clamped to the max), so they stand beside `hilkit run --pace lockstep`'s
 * round trip digit for digit; and one key=value line for scripts:
 *   hk_lcm_pingpong: n=N lost=N size=B:R p50_us= p99_us= p999_us= max_us= mean_us= min_us=
 * pong exits on SIGINT/SIGTERM or after --idle s (default 3) without a ping once one came.
 * --rt-priority, --cpu and --dma (hold /dev/cpu_dma_latency at 0) are off by default: the
 * naive baseline; they exist to weigh what the plant's real-time set-up changes.
 * Payload: int64 sequence number (big-endian) at byte 0, uint32 answer size at byte 8.
 */
#define _GNU_SOURCE /* sched_setaffinity, CPU_SET */
#include <errno.h>
#include <fcntl.h>
#include <lcm/lcm.h>
#include <math.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

/* encoded outputs_t and command_t (ports/lcm/hk_lcm_msg.h: HK_LCM_OUTPUTS_SIZE, _COMMAND_SIZE) */
#define HK_PP_PING_SIZE 281
#define HK_PP_PONG_SIZE 273
/* a message at most this big (one UDP datagram without fragmentation on lo, and then some) */
#define HK_PP_MAX_SIZE 65000
/* round trips kept (sorted at the end for the quantiles) */
#define HK_PP_MAX_N 2000000
#define HK_PP_HEAD 12

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static void put64(uint8_t *b, uint64_t v) {
  for (int i = 7; i >= 0; i--, v >>= 8) b[i] = (uint8_t)(v & 0xffu);
}
static uint64_t get64(const uint8_t *b) {
  uint64_t v = 0;
  for (int i = 0; i < 8; i++) v = (v << 8) | b[i];
  return v;
}
static void put32(uint8_t *b, uint32_t v) {
  for (int i = 3; i >= 0; i--, v >>= 8) b[i] = (uint8_t)(v & 0xffu);
}
static uint32_t get32(const uint8_t *b) {
  uint32_t v = 0;
  for (int i = 0; i < 4; i++) v = (v << 8) | b[i];
  return v;
}

/* ---- options ---- */

typedef struct hk_pp_opts {
  const char *url, *prefix;
  long n, warmup;
  unsigned size, reply;
  int timeout_ms, prio, cpu, dma;
  double idle;
} hk_pp_opts;

static hk_pp_opts O;
static lcm_t *g_lcm;
static char g_ch_ping[96], g_ch_pong[96];
static uint8_t g_buf[HK_PP_MAX_SIZE];

static void usage(FILE *f) {
  fprintf(f,
          "usage: hk_lcm_pingpong pong [--url U] [--prefix P] [--idle S] [--rt-priority N] [--cpu N]\n"
          "       hk_lcm_pingpong ping [--url U] [--prefix P] [--n N] [--warmup W]\n"
          "                            [--size B | --size B:R] [--timeout-ms MS]\n"
          "                            [--rt-priority N] [--cpu N] [--dma on|off]\n"
          "defaults: url udpm://239.255.76.67:7667?ttl=0, prefix HK_PP_, n 10000, warmup 200,\n"
          "size 281:273 (outputs_t out, command_t back), timeout 1000 ms, idle 3 s\n");
}

static int num(const char *s, double lo, double hi, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && *v >= lo && *v <= hi;
}

static int parse(int argc, char **argv) {
  O.url = "udpm://239.255.76.67:7667?ttl=0";
  O.prefix = "HK_PP_";
  O.n = 10000;
  O.warmup = 200;
  O.size = HK_PP_PING_SIZE;
  O.reply = HK_PP_PONG_SIZE;
  O.timeout_ms = 1000;
  O.cpu = -1;
  O.idle = 3.0;
  for (int k = 2; k < argc; k += 2) {
    const char *a = argv[k];
    if (k + 1 >= argc) {
      fprintf(stderr, "hk_lcm_pingpong: %s needs a value\n", a);
      return 0;
    }
    const char *v = argv[k + 1];
    double x = 0;
    int ok = 1;
    if (!strcmp(a, "--url")) O.url = v;
    else if (!strcmp(a, "--prefix")) ok = strlen(v) <= 64 && (O.prefix = v) != NULL;
    else if (!strcmp(a, "--size")) {
      const char *c = strchr(v, ':');
      char head[32];
      size_t hl = c ? (size_t)(c - v) : strlen(v);
      ok = hl < sizeof head;
      if (ok) {
        memcpy(head, v, hl);
        head[hl] = 0;
        ok = num(head, HK_PP_HEAD, HK_PP_MAX_SIZE, &x);
        O.size = O.reply = (unsigned)x;
        if (ok && c) {
          ok = num(c + 1, HK_PP_HEAD, HK_PP_MAX_SIZE, &x);
          O.reply = (unsigned)x;
        }
      }
    } else if (!strcmp(a, "--dma")) {
      ok = !strcmp(v, "on") || !strcmp(v, "off");
      O.dma = !strcmp(v, "on");
    } else if (!(ok = num(v, 0, 1e9, &x))) {
    } else if (!strcmp(a, "--n")) ok = x >= 1 && x <= HK_PP_MAX_N && (O.n = (long)x) > 0;
    else if (!strcmp(a, "--warmup")) O.warmup = (long)x;
    else if (!strcmp(a, "--timeout-ms")) ok = x >= 1 && x <= 60000 && (O.timeout_ms = (int)x) > 0;
    else if (!strcmp(a, "--rt-priority")) ok = x <= 99 && ((O.prio = (int)x) >= 0);
    else if (!strcmp(a, "--cpu")) ok = x <= 1023 && ((O.cpu = (int)x) >= 0);
    else if (!strcmp(a, "--idle")) ok = (O.idle = x) > 0;
    else {
      fprintf(stderr, "hk_lcm_pingpong: unknown option %s\n", a);
      return 0;
    }
    if (!ok) {
      fprintf(stderr, "hk_lcm_pingpong: %s %s: bad value\n", a, v);
      return 0;
    }
  }
  snprintf(g_ch_ping, sizeof g_ch_ping, "%sPING", O.prefix);
  snprintf(g_ch_pong, sizeof g_ch_pong, "%sPONG", O.prefix);
  return 1;
}

/* the optional real-time set-up; each refusal is one warning, the run goes on */
static int g_dma_fd = -1;
static void rt_setup(void) {
  if (O.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET((size_t)O.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0)
      fprintf(stderr, "hk_lcm_pingpong: warning: cpu %d refused (%s)\n", O.cpu, strerror(errno));
  }
  if (O.prio > 0) {
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = O.prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0)
      fprintf(stderr, "hk_lcm_pingpong: warning: SCHED_FIFO %d refused (%s)\n", O.prio,
              strerror(errno));
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
      fprintf(stderr, "hk_lcm_pingpong: warning: mlockall refused (%s)\n", strerror(errno));
  }
  if (O.dma) {
    int32_t zero = 0;
    g_dma_fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
    if (g_dma_fd < 0 || write(g_dma_fd, &zero, sizeof zero) != (ssize_t)sizeof zero)
      fprintf(stderr, "hk_lcm_pingpong: warning: /dev/cpu_dma_latency not held (%s)\n",
              strerror(errno));
  }
}

/* ---- pong ---- */

static int64_t g_last_rx;
static long g_echoed;

static void on_ping(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch, (void)u;
  g_last_rx = now_ns();
  if (rb->data_size < HK_PP_HEAD) return;
  const uint8_t *b = (const uint8_t *)rb->data;
  uint32_t r = get32(b + 8);
  if (r < HK_PP_HEAD || r > HK_PP_MAX_SIZE) return;
  memcpy(g_buf, b, HK_PP_HEAD);
  lcm_publish(g_lcm, g_ch_pong, g_buf, r);
  g_echoed++;
}

static int pong(void) {
  lcm_subscribe(g_lcm, g_ch_ping, on_ping, NULL);
  while (!g_stop) {
    if (lcm_handle_timeout(g_lcm, 100) < 0) break;
    if (g_echoed > 0 && (double)(now_ns() - g_last_rx) * 1e-9 > O.idle) break;
  }
  printf("hk_lcm_pingpong: pong echoed=%ld\n", g_echoed);
  return 0;
}

/* ---- ping ---- */

static int64_t g_rtt[HK_PP_MAX_N];
static uint64_t g_want;
static int g_got;

static void on_pong(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch, (void)u;
  if (rb->data_size >= HK_PP_HEAD && get64((const uint8_t *)rb->data) == g_want) g_got = 1;
}

static int cmp64(const void *a, const void *b) {
  int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
  return (x > y) - (x < y);
}

/* the executive's quantile (ports/posix hk_px_hist_quantile with 1 us bins) on sorted s */
static double q_us(const int64_t *s, long n, double q) {
  long k = (long)ceil(q * (double)n);
  if (k < 1) k = 1;
  if (k > n) k = n;
  int64_t v = (s[k - 1] / 1000 + 1) * 1000;
  if (v > s[n - 1]) v = s[n - 1];
  if (v < s[0]) v = s[0];
  return (double)v / 1e3;
}

static int ping(void) {
  lcm_subscribe(g_lcm, g_ch_pong, on_pong, NULL);
  memset(g_buf, 0xa5, sizeof g_buf);
  long n = 0, lost = 0, total = O.n + O.warmup;
  double sum = 0;
  for (long i = 0; i < total && !g_stop; i++) {
    g_want = (uint64_t)i;
    g_got = 0;
    put64(g_buf, (uint64_t)i);
    put32(g_buf + 8, O.reply);
    int64_t t0 = now_ns(), lim = t0 + (int64_t)O.timeout_ms * 1000000LL;
    if (lcm_publish(g_lcm, g_ch_ping, g_buf, O.size) != 0) {
      fprintf(stderr, "hk_lcm_pingpong: lcm_publish failed\n");
      return 1;
    }
    /* naive: block in lcm_handle; a timeout only so that a lost datagram cannot hang us */
    while (!g_got && !g_stop) {
      int64_t left = lim - now_ns();
      if (left <= 0) break;
      int ms = (int)((left + 999999) / 1000000);
      if (lcm_handle_timeout(g_lcm, ms) < 0) return 1;
    }
    int64_t t1 = now_ns();
    if (!g_got) {
      if (i >= O.warmup) lost++;
      continue;
    }
    if (i >= O.warmup) {
      g_rtt[n++] = t1 - t0;
      sum += (double)(t1 - t0);
    }
  }
  if (n == 0) {
    fprintf(stderr, "hk_lcm_pingpong: no answer (is a pong running on %s with prefix %s?)\n",
            O.url, O.prefix);
    return 1;
  }
  qsort(g_rtt, (size_t)n, sizeof g_rtt[0], cmp64);
  double mean = sum / (double)n / 1e3;
  printf("liblcm ping-pong on %s, %u bytes out, %u back: %ld round trips (%ld lost, %ld warm-up)\n",
         O.url, O.size, O.reply, n, lost, O.warmup);
  printf("round trip: min %.1f  p50 %.1f  p99 %.1f  p99.9 %.1f  max %.1f  mean %.1f us\n",
         (double)g_rtt[0] / 1e3, q_us(g_rtt, n, 0.5), q_us(g_rtt, n, 0.99), q_us(g_rtt, n, 0.999),
         (double)g_rtt[n - 1] / 1e3, mean);
  printf("hk_lcm_pingpong: n=%ld lost=%ld size=%u:%u p50_us=%.1f p99_us=%.1f p999_us=%.1f "
         "max_us=%.1f mean_us=%.1f min_us=%.1f\n",
         n, lost, O.size, O.reply, q_us(g_rtt, n, 0.5), q_us(g_rtt, n, 0.99),
         q_us(g_rtt, n, 0.999), (double)g_rtt[n - 1] / 1e3, mean, (double)g_rtt[0] / 1e3);
  return 0;
}

int main(int argc, char **argv) {
  if (argc < 2 || (strcmp(argv[1], "ping") && strcmp(argv[1], "pong"))) {
    usage(argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) ? stdout : stderr);
    return argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) ? 0 : 2;
  }
  if (!parse(argc, argv)) {
    usage(stderr);
    return 2;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  g_lcm = lcm_create(O.url);
  if (!g_lcm) {
    fprintf(stderr, "hk_lcm_pingpong: lcm_create(%s) failed%s\n", O.url,
            strncmp(O.url, "udpm", 4) ? "" : " (no multicast route? tests/support/hk_netns.sh)");
    return 1;
  }
  rt_setup();
  int rc = !strcmp(argv[1], "ping") ? ping() : pong();
  lcm_destroy(g_lcm);
  if (g_dma_fd >= 0) close(g_dma_fd);
  return rc;
}
