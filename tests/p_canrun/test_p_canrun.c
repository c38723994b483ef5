/* test_p_canrun.c - the CAN side of a live run (ports/socketcan/hk_can_glue.h): the servo run by
 * the runner (hk_lcm_run, LCM off or memq://) with the glue as its second port, in this
 * process; the controller hk_pid_servo_can in a process of its own (posix_spawn, by pid).
 *
 *   test_p_canrun CASE    CASE: loop | faults | canplayer | bad | lcm  (in the CAN guest, label can)
 *                               play | refuse                         (on the host: no socket)
 *
 * The plant's side is observed by a wrapper around the glue's hk_px_port: per period the
 * outputs handed to tx and the input u_a in force in the system (read back from the system,
 * not from the glue). Independent oracles: the recorded candump log read back with hk_candump's
 * reader and decoded by cantools (`cantools decode` with the DBC of `hilkit dbc servo`, through
 * tests/p_candump/cd_cantools.py); canplayer (can-utils) playing a log onto vcan1; the
 * controller's own counts of what it received. Times are printed, never asserted; every wait is
 * bounded; a child still running at the end is SIGKILLed by its pid.
 * Environment (tests/p_canrun/CMakeLists.txt): HK_CTL_CAN, HK_HILKIT, HK_WORK, HK_SPEED (real-time
 * speed of the closed loops, simulated s per wall s), and for the cantools check HK_PYTHON and
 * HK_CD_CANTOOLS (the case skips that check, saying so, when they are not set).
 */
#define _GNU_SOURCE
#include "hk_can_glue.h" /* first (see there) */

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define hk_can_counts hk_can_frame_counts /* its helpers use the frame layer's counters */
#include "hk_can_test.h"
#undef hk_can_counts
#include "hk_lcm_run.h"
#include "hk_plant.h"
#include "hk_test.h"
#include "plants/plants.h"
#ifdef HK_HEAPWATCH
#include "hk_heapwatch.h"
#endif

extern char **environ;

#define COUNT (2.0 * 3.14159265358979323846 / 4096.0)
/* final |e| bound of tests/p_ctl (two encoder counts) */
#define E_FINAL (2.0 * COUNT)
#define MAXP 6000
#define PERIOD 1e-3

static const char *g_case, *g_work;
static hk_system sys;
static hk_lcm_runner R;
static hk_can_glue G;
static hk_can_map M;

/* ---- the wrapper port: what the plant sent and what it ran with ---- */

typedef struct trace {
  uint64_t n;              /* periods seen by tx */
  double u[MAXP];          /* u_a in force in the system during period k */
  double out[MAXP][HK_PX_MAX_SIG];
  uint32_t nout;
} trace;
static trace T;
static hk_px_port W;
static const hk_px_port *inner;

static uint32_t w_rx(void *ctx, uint64_t step, double *in) {
  (void)ctx;
  return inner->rx(inner->ctx, step, in);
}

static void w_tx(void *ctx, uint64_t step, const double *out, uint32_t n) {
  (void)ctx;
  uint64_t k = step / 10; /* h = 1e-4, period 1e-3, from step 0 */
  if (k < MAXP) {
    int sig = sys.ext_in_sig[0];
    T.u[k] = hk_to_double(sys.sig[sig]) * sys.sig_scale[sig];
    memcpy(T.out[k], out, sizeof(double) * n);
    T.nout = n;
    if (k + 1 > T.n) T.n = k + 1;
  }
  inner->tx(inner->ctx, step, out, n);
}

static uint32_t w_stale(void *ctx) {
  (void)ctx;
  return inner->stale ? inner->stale(inner->ctx) : 0u;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void nap(double s) {
  struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
  nanosleep(&ts, NULL);
}

static void path(char *buf, size_t n, const char *name) { snprintf(buf, n, "%s/canrun_%s_%s", g_work, g_case, name); }

static double speed(void) {
  const char *s = getenv("HK_SPEED");
  double v = s ? atof(s) : 0.25;
  return v > 0 ? v : 0.25;
}

/* v as signal 0 of m carries it (the 32-bit code's quantization, closed form) */
static double q(const hk_can_msg *m, double v) {
  double sc = m->sig[0].scale;
  return round((v - m->sig[0].offset) / sc) * sc + m->sig[0].offset;
}

/* a frame of message m carrying u in its first signal, from the test's own raw socket s */
static void send_u(int s, const hk_can_msg *m, double u) {
  uint8_t d[8];
  hk_can_frame_zero(m, d);
  hk_can_pack(m, &u, d, NULL);
  hk_raw_send(s, m->id, m->len, d);
}

static void setup_servo(void) {
  memset(&T, 0, sizeof T);
  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
}

static void glue_config(hk_can_glue_config *gc, const char *iface) {
  hk_can_glue_config_default(gc);
  gc->iface = iface;
  gc->h = 1e-4;
  gc->period = PERIOD;
}

/* start the glue on the finalized servo; the wrapper around its port */
static void glue_start(const hk_can_glue_config *gc) {
  hk_status st = hk_can_glue_start(&G, &sys, "servo", gc);
  if (st != HK_OK) fail_msg("hk_can_glue_start: %s: %s", hk_status_name(st), G.msg.text);
  inner = hk_can_glue_port(&G);
  assert_non_null(inner);
  W = *inner;
  W.rx = w_rx;
  W.tx = w_tx;
  W.stale = w_stale;
}

#ifdef HK_HEAPWATCH
/* the real-time thread must not allocate between its first and last period */
static void arm(void *ctx) {
  (void)ctx;
  hk_heap_thread_armed = 1;
}
static void disarm(void *ctx) {
  (void)ctx;
  hk_heap_thread_armed = 0;
}
#endif

/* run the runner with the glue's (wrapped) port: pace, periods, LCM (memq://) or not */
static hk_status run(hk_px_pace pace, uint64_t periods, int lcm) {
  static hk_lcm_run_config c;
  hk_lcm_run_config_default(&c);
  c.plant = "servo";
  c.method = "rk4";
  c.px.pace = pace;
  c.px.period = PERIOD;
  c.px.periods = periods;
  c.px.speed = speed();
  c.px.lock_memory = 0;
  c.px.rt_priority = 0;
  c.lcm = lcm;
  if (lcm) snprintf(c.port.url, sizeof c.port.url, "memq://");
  c.start_timeout = 0;
  c.extra = &W;
#ifdef HK_HEAPWATCH
  c.on_start = arm;
  c.on_end = disarm;
  unsigned long before = hk_heap_armed_calls;
#endif
  double t0 = now_s();
  hk_status st = hk_lcm_run(&R, &sys, &c);
#ifdef HK_HEAPWATCH
  unsigned long rt_calls = hk_heap_armed_calls - before;
  print_message("%s: allocator calls on the real-time thread during the run: %lu (all threads: %lu)\n", g_case,
                rt_calls, hk_heap_total_calls);
  assert_int_equal(rt_calls, 0);
#endif
  double wall = now_s() - t0;
  const hk_px_status *xs = &R.ex.st;
  print_message("%s: run %s, %llu periods in %.2f s wall (speed %g), overruns %llu, skipped %llu, TET p99 %.3f ms\n",
                g_case, hk_status_name(st), (unsigned long long)xs->periods, wall, c.px.speed,
                (unsigned long long)xs->overruns, (unsigned long long)xs->skipped,
                1e-6 * (double)hk_px_hist_quantile(&R.ex.tet, 0.99));
  if (st != HK_OK) print_message("%s: %s\n", g_case, R.msg.text);
  return st;
}

static void glue_end(void) {
  hk_can_glue_stop(&G);
  hk_can_glue_summary(stdout, &G);
  for (int i = 0; i < sys.nx; i++) assert_true(isfinite(hk_to_double(sys.x[i])));
}

/* ---- processes, by pid ---- */

#define MAXKIDS 4
static pid_t g_kids[MAXKIDS];

static pid_t spawn(char *const argv[], const char *out, const char *err) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t p;
  fflush(stdout);
  int rc = posix_spawn(&p, argv[0], &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) fail_msg("posix_spawn %s: %s", argv[0], strerror(rc));
  for (int k = 0; k < MAXKIDS; k++)
    if (!g_kids[k]) {
      g_kids[k] = p;
      break;
    }
  return p;
}

static void forget(pid_t p) {
  for (int k = 0; k < MAXKIDS; k++)
    if (g_kids[k] == p) g_kids[k] = 0;
}

/* wait for p at most limit s; its exit status (128 + signal), or -1 after SIGKILLing it */
static int reap(pid_t p, double limit) {
  double t0 = now_s();
  int ws;
  for (;;) {
    pid_t r = waitpid(p, &ws, WNOHANG);
    if (r == p) break;
    if (r < 0 && errno != EINTR) return -1;
    if (now_s() - t0 > limit) {
      kill(p, SIGKILL);
      waitpid(p, &ws, 0);
      forget(p);
      return -1;
    }
    nap(0.01);
  }
  forget(p);
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

static int teardown(void **state) {
  (void)state;
  for (int k = 0; k < MAXKIDS; k++)
    if (g_kids[k]) {
      kill(g_kids[k], SIGKILL);
      waitpid(g_kids[k], NULL, 0);
      g_kids[k] = 0;
    }
  hk_can_glue_stop(&G);
  return 0;
}

static const char *slurp(const char *file) {
  static char buf[16384];
  buf[0] = 0;
  FILE *f = fopen(file, "r");
  if (f) {
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
  }
  return buf;
}

static double kv(const char *s, const char *key) {
  char pat[64];
  snprintf(pat, sizeof pat, " %s=", key);
  const char *p = strstr(s, pat);
  if (!p) fail_msg("no %s in '%s'", key, s);
  return strtod(p + strlen(pat), NULL);
}

static const char *env(const char *name) {
  const char *v = getenv(name);
  if (!v || !*v) fail_msg("environment variable %s not set (tests/p_canrun/CMakeLists.txt sets it)", name);
  return v;
}

/* the controller on vcan0, started and waited for until it listens; returns its pid */
static char g_ctl_out[512], g_ctl_err[512];
static pid_t start_ctl(const char *tag) {
  char sp[32];
  snprintf(sp, sizeof sp, "%g", speed());
  path(g_ctl_out, sizeof g_ctl_out, tag);
  strncat(g_ctl_out, ".ctl.out", sizeof g_ctl_out - strlen(g_ctl_out) - 1);
  path(g_ctl_err, sizeof g_ctl_err, tag);
  strncat(g_ctl_err, ".ctl.err", sizeof g_ctl_err - strlen(g_ctl_err) - 1);
  char *argv[] = {(char *)env("HK_CTL_CAN"), "--iface", "vcan0", "--quiet", "--idle", "1.5", "--speed", sp, NULL};
  pid_t p = spawn(argv, g_ctl_out, g_ctl_err);
  double t0 = now_s();
  while (!strstr(slurp(g_ctl_err), "listening on")) {
    if (now_s() - t0 > 20) fail_msg("the controller did not start: %s", slurp(g_ctl_err));
    nap(0.02);
  }
  return p;
}

/* the controller's summary after it left by itself (silence), printed */
static const char *ctl_summary(pid_t p) {
  int rc = reap(p, 30);
  const char *s = slurp(g_ctl_out);
  print_message("%s: controller rc %d: %s", g_case, rc, s);
  assert_int_equal(rc, 0);
  if (!strstr(s, "periods=")) fail_msg("no summary from the controller (stderr: %s)", slurp(g_ctl_err));
  return s;
}

/* ---- the record read back ---- */

typedef struct rec_frame {
  uint64_t k; /* period (the record's simulated time) */
  hk_cd_frame f;
} rec_frame;
static rec_frame g_rec[200000];
static hk_cd_reader g_rd;

/* read a candump log: every frame with its period; returns the count; bad lines must be 0 */
static int read_record(const char *file) {
  assert_int_equal(hk_cd_reader_open(&g_rd, file), HK_OK);
  int n = 0;
  hk_cd_frame f;
  while (n < (int)(sizeof g_rec / sizeof g_rec[0]) && hk_cd_reader_next(&g_rd, &f, NULL)) {
    g_rec[n].f = f;
    g_rec[n].k = (uint64_t)((f.t_ns + 500000) / 1000000); /* 1 ms periods, microsecond stamps */
    n++;
  }
  print_message("%s: record %s: %d frames, %llu lines, %llu bad\n", g_case, file, n,
                (unsigned long long)g_rd.c.lines, (unsigned long long)g_rd.c.bad);
  assert_int_equal(g_rd.c.bad, 0);
  hk_cd_reader_close(&g_rd);
  return n;
}

/* the map frame of a log frame, -1 */
static int map_frame(const hk_can_map *m, const hk_cd_frame *f) {
  if (f->flags & HK_CD_ERR) return -1;
  return hk_can_map_find(m, f->id & HK_CD_EFF_MASK, (f->id & HK_CD_EFF) != 0, HK_CAN_TX) >= 0
             ? hk_can_map_find(m, f->id & HK_CD_EFF_MASK, (f->id & HK_CD_EFF) != 0, HK_CAN_TX)
             : hk_can_map_find(m, f->id & HK_CD_EFF_MASK, (f->id & HK_CD_EFF) != 0, HK_CAN_RX);
}

/* whether record frame j is the last one of its id in its period (the one in force after it) */
static int last_in_period(int n, int j) {
  for (int i = j + 1; i < n && g_rec[i].k == g_rec[j].k; i++)
    if (g_rec[i].f.id == g_rec[j].f.id && !(g_rec[i].f.flags & HK_CD_ERR)) return 0;
  return 1;
}

/* every TX frame of the record decodes to the outputs the plant had at its period (within
 * half a raw step; strict, i.e. no delay fault), every RX frame that is the last of its period
 * to the u_a in force from that period; the expectations for cantools written to expect (NULL:
 * none) */
static void check_record(int n, const char *expect, int strict, int *n_tx, int *n_rx, int *n_err) {
  const hk_can_map *m = &G.map;
  FILE *ex = expect ? fopen(expect, "w") : NULL;
  *n_tx = *n_rx = *n_err = 0;
  double worst = 0;
  for (int j = 0; j < n; j++) {
    const hk_cd_frame *f = &g_rec[j].f;
    uint64_t k = g_rec[j].k;
    if (f->flags & HK_CD_ERR) {
      (*n_err)++;
      continue;
    }
    int fi = map_frame(m, f);
    if (fi < 0) fail_msg("record frame %d: id 0x%X is not in the map", j, f->id);
    const hk_can_msg *msg = m->frame[fi].msg;
    double v[HK_CAN_MAX_MSG_SIGS];
    assert_true(hk_can_unpack(msg, f->data, f->len, v, NULL, NULL) == msg->nsig);
    const int16_t *ext = &m->ext[m->ext0[fi]];
    if (ex) fprintf(ex, "%s", msg->name);
    for (int s = 0; s < msg->nsig; s++) {
      if (ex) fprintf(ex, " %s=%.17g", msg->sig[s].name, v[s]);
      assert_true(k < T.n);
      if (m->frame[fi].dir == HK_CAN_TX) {
        if (!strict) continue;
        double want = T.out[k][ext[s]], d = fabs(v[s] - want);
        double tol = 0.5 * msg->sig[s].scale * (1 + 1e-9) + 1e-12 * fabs(want);
        if (d / msg->sig[s].scale > worst) worst = d / msg->sig[s].scale;
        if (d > tol)
          fail_msg("record frame %d (%s, period %llu): %s = %.17g, the plant sent %.17g", j, msg->name,
                   (unsigned long long)k, msg->sig[s].name, v[s], want);
      } else if (last_in_period(n, j) && v[s] != T.u[k]) {
        fail_msg("record frame %d (%s, period %llu): u_a = %.17g received, %.17g in force", j, msg->name,
                 (unsigned long long)k, v[s], T.u[k]);
      }
    }
    if (ex) fprintf(ex, "\n");
    if (m->frame[fi].dir == HK_CAN_TX) (*n_tx)++;
    else (*n_rx)++;
  }
  if (ex) fclose(ex);
  print_message("%s: record: %d TX frames (worst %.3f raw steps from the plant's outputs), %d RX frames "
                "(u_a in force at their period, bit for bit), %d error frames\n",
                g_case, *n_tx, worst, *n_rx, *n_err);
}

/* cantools decode of the record with the DBC of `hilkit dbc servo`: every value identical */
static void cantools_check(const char *log, const char *expect) {
  const char *py = getenv("HK_PYTHON"), *cd = getenv("HK_CD_CANTOOLS"), *hk = getenv("HK_HILKIT");
  if (!py || !*py || !cd || !*cd || !hk || !*hk) {
    print_message("%s: cantools check not configured (no venv at configure time): skipped\n", g_case);
    return;
  }
  char dbc[512], cmd[2048];
  path(dbc, sizeof dbc, "servo.dbc");
  snprintf(cmd, sizeof cmd, "'%s' dbc servo --out '%s'", hk, dbc);
  assert_int_equal(system(cmd), 0);
  snprintf(cmd, sizeof cmd, "PYTHONDONTWRITEBYTECODE=1 '%s' '%s' values '%s' '%s' '%s'", py, cd, dbc, log, expect);
  fflush(stdout);
  int rc = system(cmd);
  print_message("%s: %s -> %d\n", g_case, cmd, rc);
  assert_int_equal(rc, 0);
}

/* ---- cases in the guest ---- */

/* the loop closed over vcan0 with hk_pid_servo_can: set point, the record, cantools */
static void test_loop(void **state) {
  (void)state;
  char rec[512], expect[512];
  path(rec, sizeof rec, "loop.log");
  path(expect, sizeof expect, "loop.expect");
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, "vcan0");
  gc.record = rec;
  pid_t ct = start_ctl("loop");
  glue_start(&gc);
  hk_status st = run(HK_PX_REALTIME, 2000, 0);
  glue_end();
  assert_int_equal(st, HK_OK);
  const char *s = ctl_summary(ct);
  const hk_can_glue_counts *c = hk_can_glue_counts_rt(&G);
  double y = T.out[T.n - 1][0], e = 1.0 - y;
  print_message("loop: theta_enc at t = %.3f s: %.6f rad, e %.3g rad (%.2f counts; bound %.2f); controller rms_e "
                "%g, final_e %g\n",
                (double)(T.n - 1) * PERIOD, y, e, e / COUNT, E_FINAL / COUNT, kv(s, "rms_e"), kv(s, "final_e"));
  assert_true(fabs(e) < E_FINAL);
  /* the plant sent 5 frames a period, the controller answered each servo_out0 it got */
  assert_int_equal(c->tx_frames, 5 * 2000);
  assert_int_equal(c->tx_ok, 5 * 2000);
  assert_int_equal((uint64_t)kv(s, "rx_out0"), 2000);
  assert_int_equal((uint64_t)kv(s, "rx_frames"), 5 * 2000);
  assert_int_equal(kv(s, "kernel_drops"), 0);
  print_message("loop: plant received %llu answers of %g sent (the last ones after its end), timeouts %llu\n",
                (unsigned long long)c->rx_ok, kv(s, "sent"), (unsigned long long)c->timeouts);
  assert_true(c->rx_ok >= 1900 && c->rx_ok <= 2000);
  int n = read_record(rec), ntx, nrx, nerr;
  check_record(n, expect, 1, &ntx, &nrx, &nerr);
  assert_int_equal(ntx, (int)c->tx_ok);
  assert_int_equal(nrx, (int)c->rx_ok);
  assert_int_equal(nerr, 0);
  assert_int_equal(n, (int)c->rec_put);
  cantools_check(rec, expect);
}

/* the fault plan: each fault seen by the controller or counted by the plant, exactly */
static void test_faults(void **state) {
  (void)state;
  char rec[512];
  path(rec, sizeof rec, "faults.log");
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, "vcan0");
  gc.record = rec;
  const hk_can_fault_plan plan[] = {
      {HK_CAN_FAULT_ERROR, 0.3, 0},
      {HK_CAN_FAULT_ERROR, 0.35, (1u << HK_CAN_ERRC_ACK) | (1u << HK_CAN_ERRC_TRX)},
      {HK_CAN_FAULT_DROP, 0.5, 25},   /* five periods of the five TX frames */
      {HK_CAN_FAULT_DELAY, 0.7, 3},   /* held 3 periods, for 100 periods */
      {HK_CAN_FAULT_DELAY, 0.8, 0},
      {HK_CAN_FAULT_BUSOFF, 1.0, 150}, /* longer than the 100 ms RX timeout: u_a to 0 once */
  };
  gc.nfault = (int)(sizeof plan / sizeof plan[0]);
  memcpy(gc.fault, plan, sizeof plan);
  pid_t ct = start_ctl("faults");
  glue_start(&gc);
  hk_status st = run(HK_PX_REALTIME, 2000, 0);
  glue_end();
  assert_int_equal(st, HK_OK);
  const char *s = ctl_summary(ct);
  const hk_can_glue_counts *c = hk_can_glue_counts_rt(&G);
  /* plant side, exactly */
  assert_int_equal(c->faults_fired, 6);
  assert_int_equal(c->inj_err, 2);
  assert_int_equal(c->inj_busoff, 1);
  assert_int_equal(c->inj_restarted, 1);
  assert_int_equal(c->tx_drop[HK_CAN_DROP_INJECTED], 25);
  assert_int_equal(c->tx_drop[HK_CAN_DROP_BUSOFF], 150 * 5);
  assert_int_equal(c->tx_delayed, 100 * 5);
  assert_int_equal(c->tx_held, 0);
  assert_int_equal(c->tx_frames, 2000 * 5);
  /* written: every packed frame but the dropped ones, plus 4 error frames */
  assert_int_equal(c->tx_ok, 2000 * 5 - 25 - 150 * 5 + 4);
  /* no answers during bus-off: the RX frame timed out once, u_a went to its safe value */
  print_message("faults: plant timeouts %llu, %llu periods on safe values\n", (unsigned long long)c->timeouts,
                (unsigned long long)c->stale_periods);
  assert_true(c->timeouts >= 1);
  int stale_zero = 0;
  for (uint64_t k = 1110; k < 1150; k++) stale_zero += T.u[k] == 0.0;
  assert_int_equal(stale_zero, 1150 - 1110);
  /* controller side: the error frames by class, and exactly the data frames that were written */
  assert_int_equal(kv(s, "err_frames"), 4);
  assert_int_equal(kv(s, "err_prot"), 1);
  assert_int_equal(kv(s, "err_ack"), 1);
  assert_int_equal(kv(s, "err_trx"), 1);
  assert_int_equal(kv(s, "err_busoff"), 1);
  assert_int_equal(kv(s, "err_restarted"), 1);
  assert_int_equal(kv(s, "kernel_drops"), 0);
  assert_int_equal(kv(s, "rx_frames"), 2000 * 5 - 25 - 150 * 5);
  assert_int_equal(kv(s, "rx_out0"), 2000 - 5 - 150);
  print_message("faults: controller saw %g gaps longer than 3 wall periods, the longest %g ms (drop of 5 "
                "periods, delay of 3, bus-off of 150)\n", kv(s, "gaps"), kv(s, "max_gap_ms"));
  int n = read_record(rec), ntx, nrx, nerr;
  check_record(n, NULL, 0, &ntx, &nrx, &nerr);
  assert_int_equal(ntx + nerr, (int)c->tx_ok);
  assert_int_equal(nerr, 4);
  double e = 1.0 - T.out[T.n - 1][0];
  print_message("faults: final e %.3g rad (%.2f counts)\n", e, e / COUNT);
  assert_true(fabs(e) < 0.05);
}

/* canplayer plays a log onto vcan1; the plant on vcan1 takes its frames in order */
static void test_canplayer(void **state) {
  (void)state;
  char log[512], rec[512];
  path(log, sizeof log, "play.log");
  path(rec, sizeof rec, "player_rec.log");
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, "vcan1");
  gc.record = rec;
  glue_start(&gc);
  /* 20 frames u_a = 0.5 (j + 1) V, 20 ms apart (wall time, canplayer's) */
  const hk_can_msg *m = G.map.frame[0].msg;
  assert_string_equal(m->name, "servo_in0");
  FILE *f = fopen(log, "w");
  assert_non_null(f);
  double want[20];
  for (int j = 0; j < 20; j++) {
    want[j] = 0.5 * (j + 1);
    uint8_t d[8];
    hk_can_frame_zero(m, d);
    hk_can_pack(m, &want[j], d, NULL);
    hk_cd_frame cf;
    memset(&cf, 0, sizeof cf);
    cf.id = m->id;
    cf.len = m->len;
    memcpy(cf.data, d, m->len);
    cf.t_ns = 1000000000LL + j * 20000000LL;
    char line[HK_CD_FMT_MAX + 1];
    assert_true(hk_cd_format(line, sizeof line, &cf, "vcan1") > 0);
    fputs(line, f);
  }
  fclose(f);
  /* canplayer starts once the plant runs: started now, it waits 0.3 s (a shell sleep) */
  char out[512], err[512];
  path(out, sizeof out, "canplayer.out");
  path(err, sizeof err, "canplayer.err");
  char cmd[1024];
  snprintf(cmd, sizeof cmd, "sleep 0.3; exec canplayer -I '%s'", log);
  char *argv[] = {"/bin/sh", "-c", cmd, NULL};
  pid_t cp = spawn(argv, out, err);
  /* 0.4 s of frames at wall speed, the run long enough for them and the timeout after them */
  uint64_t periods = (uint64_t)(speed() * 1.2 / PERIOD) + 150;
  if (periods > MAXP) periods = MAXP;
  hk_status st = run(HK_PX_REALTIME, periods, 0);
  int rc = reap(cp, 20);
  glue_end();
  print_message("canplayer: rc %d, stderr '%s'\n", rc, slurp(err));
  assert_int_equal(rc, 0);
  assert_int_equal(st, HK_OK);
  const hk_can_glue_counts *c = hk_can_glue_counts_rt(&G);
  assert_int_equal(c->rx_ok, 20);
  assert_int_equal(c->rx_fed, 20);
  /* the record: the 20 frames in order, each the input from its period on */
  int n = read_record(rec), j = 0;
  uint64_t k_first = 0, k_prev = 0;
  for (int i = 0; i < n; i++) {
    const hk_cd_frame *cf = &g_rec[i].f;
    if (cf->id != m->id) continue;
    double v;
    assert_int_equal(hk_can_unpack(m, cf->data, cf->len, &v, NULL, NULL), 1);
    assert_true(j < 20);
    assert_true(v == q(m, want[j]));
    uint64_t k = g_rec[i].k;
    if (j == 0) k_first = k;
    if (j > 0) assert_true(k >= k_prev);
    /* in force from that period to the next frame's */
    if (last_in_period(n, i)) assert_true(T.u[k] == v);
    print_message("canplayer: frame %2d u_a = %4.1f V taken at period %4llu (log %+5.0f ms from the first, "
                  "plant %+7.1f ms x speed)\n", j, v, (unsigned long long)k, 20.0 * j,
                  (double)(k - k_first) / speed());
    k_prev = k;
    j++;
  }
  assert_int_equal(j, 20);
  for (uint64_t k = k_prev; k < k_prev + 50 && k < T.n; k++) assert_true(T.u[k] == q(m, want[19]) || T.u[k] == 0.0);
  /* after the last frame, the 100 ms timeout: u_a to 0, counted once (and once before the first
   * frame when it came later than 100 periods after the start) */
  print_message("canplayer: timeouts %llu, u_a at the end %g\n", (unsigned long long)c->timeouts, T.u[T.n - 1]);
  assert_int_equal(c->timeouts, 1u + (k_first > 100));
  assert_true(T.u[T.n - 1] == 0.0);
}

/* bad frames on the bus: counted and ignored, the good one taken, states finite */
static void test_bad(void **state) {
  (void)state;
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, "vcan0");
  gc.accept_all = 1;
  glue_start(&gc);
  int s = hk_raw_open("vcan0", false, true);
  const hk_can_msg *m = G.map.frame[0].msg;
  double big = 3.75;
  send_u(s, m, 2.5);                                           /* good: u_a = 2.5 */
  uint8_t d2[8] = {0};
  hk_can_pack(m, &big, d2, NULL);
  hk_raw_send(s, m->id, 2, d2);                                /* wrong DLC */
  hk_raw_send(s, m->id, 8, d2);                                /* wrong DLC */
  hk_raw_send(s, 0x555, 4, d2);                                /* unknown id */
  hk_raw_send(s, m->id | CAN_RTR_FLAG, 4, NULL);               /* a remote frame of the id */
  hk_raw_send(s, CAN_ERR_FLAG | CAN_ERR_PROT | CAN_ERR_BUSERROR, 8, NULL); /* error frames */
  hk_raw_send(s, CAN_ERR_FLAG | CAN_ERR_CRTL, 8, NULL);
  hk_raw_send(s, 0x1ABCDEF | CAN_EFF_FLAG, 4, d2);             /* a 29-bit id */
  hk_status st = run(HK_PX_AFAP, 50, 0);
  close(s);
  glue_end();
  assert_int_equal(st, HK_OK);
  const hk_can_glue_counts *c = hk_can_glue_counts_rt(&G);
  assert_int_equal(c->rx_ok, 1);
  assert_int_equal(c->rx_fed, 1);
  assert_int_equal(c->rx_bad_len, 2);
  assert_int_equal(c->rx_unexpected, 3);
  assert_int_equal(c->rx_err_frames, 2);
  assert_int_equal(c->rx_err[HK_CAN_ERRC_PROT], 1);
  assert_int_equal(c->rx_err[HK_CAN_ERRC_BUSERROR], 1);
  assert_int_equal(c->rx_err[HK_CAN_ERRC_CRTL], 1);
  for (uint64_t k = 0; k < T.n; k++) assert_true(T.u[k] == q(m, 2.5));
}

/* LCM (memq://) and CAN at once: CAN feeds u_a, LCM nothing; a map without u_a: LCM feeds it,
 * and with LCM off the run is refused naming the input */
static void test_lcm(void **state) {
  (void)state;
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, "vcan0");
  glue_start(&gc);
  int s = hk_raw_open("vcan0", false, false);
  const hk_can_msg *m = G.map.frame[0].msg;
  send_u(s, m, 1.5);
  hk_status st = run(HK_PX_AFAP, 50, 1);
  glue_end();
  assert_int_equal(st, HK_OK);
  print_message("lcm: LCM feeds inputs 0x%x, CAN 0x%x; u_a in force %g\n", R.lcm_inputs, W.inputs, T.u[T.n - 1]);
  assert_int_equal(R.lcm_inputs, 0);
  assert_int_equal(W.inputs, 1);
  assert_true(R.port_on);
  for (uint64_t k = 0; k < T.n; k++) assert_true(T.u[k] == q(m, 1.5));

  /* a map of the default's TX frames only (bound by hk_can_map_bind): u_a not on CAN */
  static hk_can_map def;
  hk_msg msg;
  assert_int_equal(hk_can_map_default(&def, &sys, "servo", NULL, &msg), HK_OK);
  hk_can_frame_def tx[HK_CAN_MAP_MAX_FRAMES];
  int ntx = 0;
  for (int f = 0; f < def.nframe; f++)
    if (def.frame[f].dir == HK_CAN_TX) tx[ntx++] = def.frame[f];
  assert_int_equal(hk_can_map_bind(&M, &sys, "servo", tx, ntx, &msg), HK_OK);
  assert_int_equal(hk_can_map_inputs(&M), 0);
  setup_servo();
  gc.map = &M;
  glue_start(&gc);
  st = run(HK_PX_AFAP, 50, 0);
  hk_can_glue_stop(&G);
  print_message("lcm: LCM off, map without u_a: %s: %s\n", hk_status_name(st), R.msg.text);
  assert_int_equal(st, HK_EINVAL);
  assert_non_null(strstr(R.msg.text, "input u_a has no source"));
  assert_non_null(strstr(R.msg.text, "CAN vcan0"));
  setup_servo();
  glue_start(&gc);
  send_u(s, m, 1.5); /* not in this map: filtered by the kernel */
  st = run(HK_PX_AFAP, 50, 1);
  close(s);
  glue_end();
  assert_int_equal(st, HK_OK);
  print_message("lcm: map without u_a, LCM on: LCM feeds 0x%x, CAN 0x%x; CAN sent %llu frames\n", R.lcm_inputs,
                W.inputs, (unsigned long long)hk_can_glue_counts_rt(&G)->tx_ok);
  assert_int_equal(R.lcm_inputs, 1);
  assert_int_equal(W.inputs, 0);
  assert_int_equal(hk_can_glue_counts_rt(&G)->rx_ok, 0);
  assert_int_equal(hk_can_glue_counts_rt(&G)->tx_ok, 50 * 5);
}

/* ---- cases on the host (no socket) ---- */

static void line(FILE *f, const hk_can_msg *m, int64_t t_us, double u, const char *iface) {
  uint8_t d[8];
  hk_can_frame_zero(m, d);
  hk_can_pack(m, &u, d, NULL);
  hk_cd_frame cf;
  memset(&cf, 0, sizeof cf);
  cf.id = m->id;
  cf.len = m->len;
  memcpy(cf.data, d, m->len);
  cf.t_ns = 1700000000000000000LL + t_us * 1000;
  char buf[HK_CD_FMT_MAX + 1];
  assert_true(hk_cd_format(buf, sizeof buf, &cf, iface) > 0);
  fputs(buf, f);
}

/* a candump log played into the inputs by simulated time, no bus: the inputs at exactly the
 * periods due, bad lines and foreign frames counted; the run's record played again gives the
 * same inputs period for period */
static double g_u1[MAXP];
static void test_play(void **state) {
  (void)state;
  char log[512], rec[512], rec2[512];
  path(log, sizeof log, "in.log");
  path(rec, sizeof rec, "rec.log");
  path(rec2, sizeof rec2, "rec2.log");
  setup_servo();
  static hk_can_map def;
  hk_msg msg;
  assert_int_equal(hk_can_map_default(&def, &sys, "servo", NULL, &msg), HK_OK);
  const hk_can_msg *m = def.frame[0].msg;
  FILE *f = fopen(log, "w");
  assert_non_null(f);
  /* times relative to the first frame (us): due at the first period k with k ms >= t */
  line(f, m, 0, 1.0, "can0");                /* period 0 */
  line(f, m, 10500, 2.0, "can0");            /* period 11 */
  fputs("(1700000000.011000) can0 100#0102\n", f);        /* wrong DLC, period 11: ignored */
  fputs("(1700000000.011000) can0 555#00\n", f);          /* unknown id */
  fputs("(1700000000.011000) can0 20000004#0000000000000000\n", f); /* an error frame */
  fputs("(1700000000.011000) can0 100##0112233445566778899AABBCCDDEEFF\n", f); /* FD of the id */
  fputs("(1700000000.0110) can0 100#00000000\n", f);      /* 4-digit fraction: refused */
  fputs("(1700000000.011000) can0 100#0000000\n", f);     /* odd digits: refused */
  fputs("garbage that canplayer ignores\n", f);           /* ignored, not counted as bad */
  line(f, m, 20000, 3.0, "can0");            /* period 20 */
  line(f, m, 20000, -4.0, "can0");           /* the same period: the later wins */
  line(f, m, 30000, 5.0, "can0");            /* period 30, then silence: timeout at 131 */
  line(f, m, 200000, 6.0, "can0");           /* period 200 */
  fclose(f);
  hk_can_glue_config gc;
  glue_config(&gc, NULL);
  gc.play = log;
  gc.record = rec;
  glue_start(&gc);
  assert_int_equal(W.inputs, 1);
  hk_status st = run(HK_PX_AFAP, 300, 0);
  glue_end();
  assert_int_equal(st, HK_OK);
  const hk_can_glue_counts *c = hk_can_glue_counts_rt(&G);
  assert_int_equal(c->play_frames, 10);
  assert_int_equal(c->rx_fed, 6);
  assert_int_equal(c->play_bad_len, 2);
  assert_int_equal(c->play_other, 1);
  assert_int_equal(c->play_err, 1);
  assert_int_equal(c->play_bad_lines, 2);
  assert_int_equal(c->timeouts, 1);
  assert_true(c->play_done);
  for (uint64_t k = 0; k < 300; k++) {
    double want = q(m, k < 11 ? 1.0 : k < 20 ? 2.0 : k < 30 ? -4.0 : k <= 130 ? 5.0 : k < 200 ? 0.0 : 6.0);
    if (T.u[k] != want) fail_msg("play: period %llu: u_a %g, expected %g", (unsigned long long)k, T.u[k], want);
  }
  print_message("play: inputs at the due periods (0, 11, 20, 30, timeout at 131, 200), counters exact\n");
  memcpy(g_u1, T.u, sizeof g_u1);
  double x1 = hk_to_double(sys.x[0]);
  /* the record played again: the same inputs at the same periods, the same state */
  setup_servo();
  glue_config(&gc, NULL);
  gc.play = rec;
  gc.record = rec2;
  glue_start(&gc);
  st = run(HK_PX_AFAP, 300, 0);
  glue_end();
  assert_int_equal(st, HK_OK);
  int diff = 0;
  for (uint64_t k = 0; k < 300; k++) diff += T.u[k] != g_u1[k];
  print_message("play: the record replayed: %d of 300 periods differ in u_a; state x0 %.17g vs %.17g\n", diff,
                hk_to_double(sys.x[0]), x1);
  assert_int_equal(diff, 0);
  assert_true(hk_to_double(sys.x[0]) == x1);
}

/* refusals named */
static void test_refuse(void **state) {
  (void)state;
  setup_servo();
  hk_can_glue_config gc;
  glue_config(&gc, NULL);
  assert_int_equal(hk_can_glue_start(&G, &sys, "servo", &gc), HK_EINVAL);
  print_message("refuse: %s\n", G.msg.text);
  assert_non_null(strstr(G.msg.text, "neither an interface nor"));
  gc.play = "/nonexistent/x.log";
  gc.map_opts.period_us = 1500;
  assert_int_equal(hk_can_glue_start(&G, &sys, "servo", &gc), HK_EINVAL);
  print_message("refuse: %s\n", G.msg.text);
  assert_non_null(strstr(G.msg.text, "frame servo_out0 (id 0x101) has a period of 1500 us"));
  gc.map_opts.period_us = 1000;
  assert_int_equal(hk_can_glue_start(&G, &sys, "servo", &gc), HK_EINVAL);
  print_message("refuse: %s\n", G.msg.text);
  assert_non_null(strstr(G.msg.text, "/nonexistent/x.log"));
  gc.period = 1.5e-4;
  assert_int_equal(hk_can_glue_start(&G, &sys, "servo", &gc), HK_EINVAL);
  print_message("refuse: %s\n", G.msg.text);
  assert_non_null(strstr(G.msg.text, "not a whole number of steps"));
  gc.period = PERIOD;
  gc.nfault = 1;
  gc.fault[0].kind = HK_CAN_FAULT_BUSOFF;
  gc.fault[0].t = 0.1;
  gc.fault[0].n = 0;
  assert_int_equal(hk_can_glue_start(&G, &sys, "servo", &gc), HK_EINVAL);
  print_message("refuse: %s\n", G.msg.text);
  assert_non_null(strstr(G.msg.text, "fault 0 (bus-off at t = 0.1 s) needs n >= 1"));
  gc.nfault = 0;
  gc.iface = "vcan9";
  gc.play = NULL;
  hk_status st = hk_can_glue_start(&G, &sys, "servo", &gc);
  print_message("refuse: %s: %s\n", hk_status_name(st), G.msg.text);
  assert_true(st == HK_ESTATE || st == HK_ENOTFOUND);
  assert_non_null(strstr(G.msg.text, "vcan9"));
}

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: test_p_canrun loop|faults|canplayer|bad|lcm|play|refuse\n");
    return 2;
  }
  g_case = argv[1];
  g_work = getenv("HK_WORK") ? getenv("HK_WORK") : ".";
  signal(SIGPIPE, SIG_IGN);
  const struct CMUnitTest all[] = {
      cmocka_unit_test_teardown(test_loop, teardown),  cmocka_unit_test_teardown(test_faults, teardown),
      cmocka_unit_test_teardown(test_canplayer, teardown), cmocka_unit_test_teardown(test_bad, teardown),
      cmocka_unit_test_teardown(test_lcm, teardown),   cmocka_unit_test_teardown(test_play, teardown),
      cmocka_unit_test_teardown(test_refuse, teardown),
  };
  const char *names[] = {"loop", "faults", "canplayer", "bad", "lcm", "play", "refuse"};
  for (int k = 0; k < 7; k++)
    if (!strcmp(g_case, names[k])) {
      if (k < 5) {
        int e = hk_can_test_env();
        if (e) return e;
      }
      const struct CMUnitTest one[] = {all[k]};
      return cmocka_run_group_tests_name(names[k], one, NULL, NULL);
    }
  fprintf(stderr, "test_p_canrun: unknown case %s\n", g_case);
  return 2;
}
