/* test_p_replay_resim.c - hilkit replay resim and diff (tools/hilkit/replay_resim.c) on real
 * recorded runs of the servo, every verdict checked against the logs read with liblcm's own
 * reader (lcm/eventlog.h) and decoded with the generated types, not against the tool's opinion.
 *
 *   test_p_replay_resim CASE [PORT]     CASE: record PORT | exact | set | diff | bad
 *
 * record (the CTest fixture of the others): two lockstep runs of `hilkit run servo --lcm on`
 * closed by the C controller tools/controllers/hk_pid_servo as a P loop on the encoder count
 * (kp 0.1 V/count, set point 100 counts from t = 0.05 s), in a network namespace of its own
 * (tests/support/hk_netns.sh) on a udpm port of its own:
 *   A  nominal parameters; this driver sends a parameter request motor.R_a = 1.2 ohm once it
 *      hears the outputs of t >= 0.3 s (the plant logs PARAM and PARAM_ACK with the step; 700
 *      periods before the end, so that the request still beats the run on a loaded machine);
 *   B  the same with `--set load.J=0.02` (nominal 0.01), no parameter request;
 *   C  nominal, real-time pacing for 0.5 s: the controller's commands taken at whatever period
 *      they arrive (free-running: the newest applied after step1), a run no one can repeat.
 * Before t = 0.05 s the measured count is 0 and so is the set point: the controller sends
 * exactly 0 V, the plant sits at rest and nothing it outputs depends on J. The first non-zero
 * input takes effect at step k0 (the step its INPUTS record names: applied after step1 of
 * k0, so the outputs of k0 are computed before it); the first step integrated with it is
 * k0 -> k0 + 1, the shaft then twists and the load accelerates by T/J. The outputs are logged
 * at period starts, so the first record whose values depend on J is the first OUTPUTS step
 * after k0 (k0 + 10 at 10 steps a period): that is where a change of J must be reported.
 * Paths from the environment (CMakeLists.txt): HK_HILKIT, HK_CTL_C, HK_WORK. Times printed,
 * never asserted; every wait bounded; children SIGKILLed by pid if they overrun. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hilkit_param_ack_t.h"
#include "hilkit_param_request_t.h"
#include "hilkit_run_info_t.h"
#include "hk_lcm_msg.h"
#include "hk_test.h"

#define PREFIX "HK_SERVO_"
#define MAXREC 4096
#define NSIG 9
#define PARAM_AT_STEP 3000

static const char *g_work, *g_case;
static char g_url[128];
static pid_t g_kid[4];

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void nap(double s) {
  struct timespec ts = {(time_t)s, (long)((s - floor(s)) * 1e9)};
  nanosleep(&ts, NULL);
}

static const char *env(const char *name) {
  const char *v = getenv(name);
  if (!v || !*v) fail_msg("environment variable %s not set (tests/p_replay_resim/CMakeLists.txt sets it)", name);
  return v;
}

static const char *wpath(const char *name) {
  static char buf[8][1024];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/p_replay_resim_%s", g_work, name);
  return buf[k];
}

/* ---- processes, by pid ---- */

static pid_t spawn(char *const argv[], const char *out, const char *err) {
  fflush(stdout);
  pid_t p = fork();
  assert_true(p >= 0);
  if (p == 0) {
    int fo = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int fe = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fo < 0 || fe < 0) _exit(126);
    dup2(fo, 1);
    dup2(fe, 2);
    execv(argv[0], argv);
    _exit(127);
  }
  for (int k = 0; k < 4; k++)
    if (!g_kid[k]) {
      g_kid[k] = p;
      break;
    }
  return p;
}

/* exit status (128 + signal), or -1 after SIGKILLing an overrun; nonblocking when limit < 0 */
static int reap(pid_t p, double limit) {
  double t0 = now_s();
  int ws;
  for (;;) {
    pid_t r = waitpid(p, &ws, WNOHANG);
    if (r == p) break;
    if (r < 0 && errno != EINTR) return -1;
    if (limit < 0) return -2;
    if (now_s() - t0 > limit) {
      kill(p, SIGKILL);
      waitpid(p, &ws, 0);
      for (int k = 0; k < 4; k++)
        if (g_kid[k] == p) g_kid[k] = 0;
      return -1;
    }
    nap(0.01);
  }
  for (int k = 0; k < 4; k++)
    if (g_kid[k] == p) g_kid[k] = 0;
  return WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + WTERMSIG(ws);
}

static int teardown(void **state) {
  (void)state;
  for (int k = 0; k < 4; k++)
    if (g_kid[k]) {
      kill(g_kid[k], SIGKILL);
      waitpid(g_kid[k], NULL, 0);
      g_kid[k] = 0;
    }
  return 0;
}

static const char *slurp(const char *file) {
  static char buf[2][65536];
  static int k;
  k ^= 1;
  buf[k][0] = 0;
  FILE *f = fopen(file, "r");
  if (f) {
    size_t n = fread(buf[k], 1, sizeof buf[k] - 1, f);
    buf[k][n] = 0;
    fclose(f);
  }
  return buf[k];
}

/* `hilkit replay ARGS...` (NULL-terminated); its exit code, stdout in *out, stderr in *err */
static const char *g_out, *g_err;
static int replay(const char *a0, ...) {
  char *argv[32];
  int n = 0;
  argv[n++] = (char *)env("HK_HILKIT");
  argv[n++] = "replay";
  va_list ap;
  va_start(ap, a0);
  for (const char *a = a0; a && n < 31; a = va_arg(ap, const char *)) argv[n++] = (char *)a;
  va_end(ap);
  argv[n] = NULL;
  char o[1024], e[1024]; /* per case: CTest runs the cases in parallel */
  snprintf(o, sizeof o, "%s_%s.out", wpath("cmd"), g_case);
  snprintf(e, sizeof e, "%s_%s.err", wpath("cmd"), g_case);
  pid_t p = spawn(argv, o, e);
  int rc = reap(p, 120);
  g_out = slurp(o);
  g_err = slurp(e);
  printf("$ hilkit replay");
  for (int k = 2; k < n; k++) printf(" %s", argv[k]);
  printf("   -> exit %d\n%s%s", rc, g_out, g_err);
  assert_true(rc >= 0 && rc < 128); /* no crash, no sanitizer abort, no hang */
  return rc;
}

/* the number after "key" in s, or fail */
static long long num_after(const char *s, const char *key) {
  const char *p = strstr(s, key);
  if (!p) fail_msg("'%s' not in the output", key);
  return strtoll(p + strlen(key), NULL, 10);
}

/* ---- the logs read with liblcm ---- */

typedef struct facts {
  int n;                        /* OUTPUTS records (step-deduplicated) */
  int64_t step[MAXREC];
  double v[MAXREC][NSIG];
  int64_t k0;                   /* the step of the first non-zero INPUTS record */
  int64_t applied;              /* PARAM_ACK OK's applied step, -1 none */
  int acks_ok, params, inputs;
} facts;
static facts FA, FB, FC;

static void read_facts(const char *file, facts *f) {
  memset(f, 0, sizeof *f);
  f->k0 = f->applied = -1;
  lcm_eventlog_t *l = lcm_eventlog_create(file, "r");
  if (!l) fail_msg("liblcm cannot open %s", file);
  lcm_eventlog_event_t *e;
  int64_t last = -1;
  while ((e = lcm_eventlog_read_next_event(l)) != NULL) {
    if (!strcmp(e->channel, PREFIX "OUTPUTS")) {
      hilkit_outputs_t o;
      assert_true(hk_lcm_decode_outputs(e->data, (int)e->datalen, &o) > 0);
      assert_int_equal(o.n, NSIG);
      if (o.step > last && f->n < MAXREC) {
        last = o.step;
        f->step[f->n] = o.step;
        memcpy(f->v[f->n], o.value, sizeof(double) * NSIG);
        f->n++;
      }
    } else if (!strcmp(e->channel, PREFIX "INPUTS")) {
      hilkit_command_t c;
      assert_true(hk_lcm_decode_command(e->data, (int)e->datalen, &c) > 0);
      if (f->k0 < 0 && c.value[0] != 0.0) f->k0 = c.step;
      f->inputs++;
    } else if (!strcmp(e->channel, PREFIX "PARAM")) {
      f->params++;
    } else if (!strcmp(e->channel, PREFIX "PARAM_ACK")) {
      hilkit_param_ack_t a;
      assert_true(hilkit_param_ack_t_decode(e->data, 0, (int)e->datalen, &a) > 0);
      if (a.status == HILKIT_PARAM_ACK_T_OK) {
        f->acks_ok++;
        f->applied = a.applied_step;
      }
      hilkit_param_ack_t_decode_cleanup(&a);
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(l);
}

/* the first OUTPUTS step after step k */
static int64_t first_out_after(const facts *f, int64_t k) {
  for (int i = 0; i < f->n; i++)
    if (f->step[i] > k) return f->step[i];
  return -1;
}

/* copy src to dst through liblcm, event by event: drop the events on channel `drop` (NULL:
 * none), the RUN record rewritten by edit (NULL: as it is) */
static void copy_log(const char *src, const char *dst, const char *drop, void (*edit)(hilkit_run_info_t *)) {
  lcm_eventlog_t *in = lcm_eventlog_create(src, "r"), *out = lcm_eventlog_create(dst, "w");
  assert_non_null(in);
  assert_non_null(out);
  static uint8_t buf[1 << 16];
  lcm_eventlog_event_t *e;
  int64_t num = 0;
  while ((e = lcm_eventlog_read_next_event(in)) != NULL) {
    if (!drop || strcmp(e->channel, drop)) {
      lcm_eventlog_event_t w = *e;
      w.eventnum = num++;
      if (edit && !strcmp(e->channel, PREFIX "RUN")) {
        hilkit_run_info_t ri;
        assert_true(hilkit_run_info_t_decode(e->data, 0, (int)e->datalen, &ri) > 0);
        hilkit_run_info_t copy = ri;
        edit(&copy);
        int len = hilkit_run_info_t_encode(buf, 0, (int)sizeof buf, &copy);
        assert_true(len > 0);
        w.data = buf;
        w.datalen = (int32_t)len;
        assert_int_equal(lcm_eventlog_write_event(out, &w), 0);
        hilkit_run_info_t_decode_cleanup(&ri);
      } else {
        assert_int_equal(lcm_eventlog_write_event(out, &w), 0);
      }
    }
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(in);
  lcm_eventlog_destroy(out);
}

/* the first n bytes of src into dst */
static void cut_log(const char *src, const char *dst, long n) {
  FILE *a = fopen(src, "rb"), *b = fopen(dst, "wb");
  assert_non_null(a);
  assert_non_null(b);
  static char buf[1 << 16];
  long left = n;
  size_t k;
  while (left > 0 && (k = fread(buf, 1, left < (long)sizeof buf ? (size_t)left : sizeof buf, a)) > 0) {
    fwrite(buf, 1, k, b);
    left -= (long)k;
  }
  fclose(a);
  fclose(b);
}

static long file_size(const char *p) {
  FILE *f = fopen(p, "rb");
  assert_non_null(f);
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fclose(f);
  return n;
}

/* ---- record (the fixture) ---- */

typedef struct listener {
  lcm_t *lcm;
  int want, sent;
  int64_t last;
} listener;

static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  listener *l = (listener *)u;
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) < 0) return;
  l->last = o.step;
  if (l->want && !l->sent && o.step >= PARAM_AT_STEP) {
    static uint8_t buf[256];
    hilkit_param_request_t q = {.request_id = 1, .name = "motor.R_a", .value = 1.2};
    int len = hilkit_param_request_t_encode(buf, 0, (int)sizeof buf, &q);
    assert_true(len > 0);
    lcm_publish(l->lcm, PREFIX "PARAM", buf, (unsigned)len);
    l->sent = 1;
  }
}

static void one_run(const char *tag, const char *pace, const char *t_end, const char *set, int param) {
  char out[1024], err[1024], cout[1024], cerr[1024];
  snprintf(out, sizeof out, "%s", wpath(tag));
  strncat(out, ".plant.out", sizeof out - strlen(out) - 1);
  snprintf(err, sizeof err, "%s", wpath(tag));
  strncat(err, ".plant.err", sizeof err - strlen(err) - 1);
  snprintf(cout, sizeof cout, "%s", wpath(tag));
  strncat(cout, ".ctl.out", sizeof cout - strlen(cout) - 1);
  snprintf(cerr, sizeof cerr, "%s", wpath(tag));
  strncat(cerr, ".ctl.err", sizeof cerr - strlen(cerr) - 1);
  char log[1024];
  snprintf(log, sizeof log, "%s", wpath(tag));
  strncat(log, ".lcmlog", sizeof log - strlen(log) - 1);
  remove(log);
  listener L = {lcm_create(g_url), param, 0, -1};
  if (!L.lcm) fail_msg("lcm_create(%s) failed (no multicast route outside a network namespace?)", g_url);
  lcm_subscribe(L.lcm, PREFIX "OUTPUTS", on_out, &L);
  char *pargv[40];
  int n = 0;
  const char *pa[] = {env("HK_HILKIT"), "run", "servo", "--lcm", "on", "--url", g_url, "--prefix", PREFIX,
                      "--pace", pace, "--t", t_end, "--log", log, "--timeout", "2", "--rt-priority", "0",
                      "--mlock", "off", NULL};
  for (int k = 0; pa[k]; k++) pargv[n++] = (char *)pa[k];
  if (set) {
    pargv[n++] = "--set";
    pargv[n++] = (char *)set;
  }
  pargv[n] = NULL;
  double t0 = now_s();
  pid_t pl = spawn(pargv, out, err);
  char *cargv[] = {(char *)env("HK_CTL_C"), "--url", g_url, "--prefix", PREFIX, "--quiet", "--y", "count", "--kp",
                   "0.1", "--ki", "0", "--kd", "0", "--ref", "step:100:0.05", NULL};
  pid_t ct = spawn(cargv, cout, cerr);
  int rp;
  while ((rp = reap(pl, -1)) == -2) {
    lcm_handle_timeout(L.lcm, 5);
    if (now_s() - t0 > 60) {
      rp = reap(pl, 0);
      break;
    }
  }
  kill(ct, SIGTERM);
  int rc = reap(ct, 10);
  lcm_destroy(L.lcm);
  printf("run %s: plant rc %d, controller rc %d, %.2f s wall; parameter request sent: %d (heard step %lld)\n%s%s",
         tag, rp, rc, now_s() - t0, L.sent, (long long)L.last, slurp(out), slurp(cout));
  if (rp != 0) printf("plant stderr: %s\n", slurp(err));
  assert_int_equal(rp, 0);
  assert_int_equal(rc, 0);
  assert_int_equal(L.sent, param);
}

static void test_record(void **state) {
  (void)state;
  printf("network namespace: HK_NETNS=%s, %s\n", getenv("HK_NETNS") ? getenv("HK_NETNS") : "(unset)", g_url);
  one_run("a", "lockstep", "1", NULL, 1);
  one_run("b", "lockstep", "1", "load.J=0.02", 0);
  one_run("c", "realtime", "0.5", NULL, 0);
  read_facts(wpath("a.lcmlog"), &FA);
  read_facts(wpath("b.lcmlog"), &FB);
  read_facts(wpath("c.lcmlog"), &FC);
  printf("A: %d outputs, %d inputs, first non-zero input at step %lld, %d PARAM, %d PARAM_ACK OK (applied at "
         "step %lld); B: %d outputs, first non-zero input at step %lld\n",
         FA.n, FA.inputs, (long long)FA.k0, FA.params, FA.acks_ok, (long long)FA.applied, FB.n, (long long)FB.k0);
  assert_int_equal(FA.n, 1000);
  assert_int_equal(FB.n, 1000);
  assert_true(FA.k0 > 0);
  assert_int_equal(FA.k0, FB.k0); /* the same run up to the set point step */
  assert_int_equal(FB.acks_ok, 0);
  assert_int_equal(FA.acks_ok, 1);
  assert_int_equal(FA.params, 1);
  assert_true(FA.applied > PARAM_AT_STEP);
  printf("C (real time): %d outputs, %d inputs, first non-zero input at step %lld\n", FC.n, FC.inputs,
         (long long)FC.k0);
  assert_int_equal(FC.n, 500);
  assert_true(FC.k0 > 0);
}

/* ---- the checks ---- */

static void need_logs(void) {
  read_facts(wpath("a.lcmlog"), &FA);
  read_facts(wpath("b.lcmlog"), &FB);
  read_facts(wpath("c.lcmlog"), &FC);
  if (FA.n != 1000 || FB.n != 1000 || FC.n != 500) fail_msg("the recorded logs are missing: the record fixture failed");
}

/* a: the recording re-simulated bit for bit, the logged parameter change included; without
 * its acknowledgement the divergence appears right after the step it was applied at */
static void test_exact(void **state) {
  (void)state;
  need_logs();
  assert_int_equal(replay("resim", wpath("a.lcmlog"), NULL), 0);
  assert_non_null(strstr(g_out, "bit for bit: 0 differences"));
  assert_int_equal(num_after(g_out, "compared "), FA.n);
  assert_non_null(strstr(g_out, "applied 1001 input records and 1 parameter changes"));
  assert_int_equal(FA.inputs, 1001);
  assert_int_equal(replay("resim", wpath("b.lcmlog"), "--quiet", NULL), 0);
  assert_non_null(strstr(g_out, "bit for bit: 0 differences"));

  /* the real-time run: commands taken at whatever period they came in (free-running: applied
   * after step1, logged before the outputs of that step); its own log is all resim has */
  assert_int_equal(replay("resim", wpath("c.lcmlog"), "--quiet", NULL), 0);
  assert_non_null(strstr(g_out, "bit for bit: 0 differences"));
  assert_int_equal(num_after(g_out, "compared "), FC.n);
  assert_int_equal(num_after(g_out, "applied "), FC.inputs);

  /* the change removed from the log: the outputs before it still agree, the first record
   * after the applied step (the swap is at step1 of `applied`; the outputs of the period
   * start applied - 1 were computed before it) is the first to differ */
  copy_log(wpath("a.lcmlog"), wpath("a_noack.lcmlog"), PREFIX "PARAM_ACK", NULL);
  assert_int_equal(replay("resim", wpath("a_noack.lcmlog"), "--quiet", NULL), 1);
  int64_t want = first_out_after(&FA, FA.applied - 1);
  long long got = num_after(g_out, "first divergence: step ");
  printf("without its PARAM_ACK: first divergence reported at step %lld, expected %lld (change applied at %lld)\n",
         got, (long long)want, (long long)FA.applied);
  assert_int_equal(got, want);
}

/* b: a parameter changed on purpose is reported at the first step that depends on it */
static void test_set(void **state) {
  (void)state;
  need_logs();
  int64_t want = first_out_after(&FA, FA.k0);
  assert_int_equal(replay("resim", wpath("a.lcmlog"), "--set", "load.J=0.02", NULL), 1);
  long long got = num_after(g_out, "first divergence: step ");
  printf("--set load.J=0.02: first divergence reported at step %lld; expected %lld, the first OUTPUTS record after "
         "the first non-zero input (step %lld)\n", got, (long long)want, (long long)FA.k0);
  assert_int_equal(got, want);
  assert_non_null(strstr(g_out, "load.J 0.01 -> 0.02"));
  /* every record after it differs from the log (the load is twice as heavy) */
  assert_int_equal(num_after(g_out, "bit for bit: "), FA.n - (int)((want - FA.step[0]) / 10));
  /* the same in the real-time run */
  want = first_out_after(&FC, FC.k0);
  assert_int_equal(replay("resim", wpath("c.lcmlog"), "--set", "load.J=0.02", "--quiet", NULL), 1);
  got = num_after(g_out, "first divergence: step ");
  printf("real-time run, --set load.J=0.02: first divergence reported at step %lld; expected %lld (first non-zero "
         "input at step %lld)\n", got, (long long)want, (long long)FC.k0);
  assert_int_equal(got, want);
  want = first_out_after(&FA, FA.k0);
  /* --set to the logged value: a no-op, still bit for bit */
  assert_int_equal(replay("resim", wpath("a.lcmlog"), "--set", "load.J=0.01", "--quiet", NULL), 0);
  /* a change of 1 part in 1e9: bit for bit it diverges at the same step, within rtol 1e-6 it
   * does not */
  assert_int_equal(replay("resim", wpath("a.lcmlog"), "--set", "load.J=0.01000000001", "--quiet", NULL), 1);
  assert_int_equal(num_after(g_out, "first divergence: step "), want);
  assert_int_equal(replay("resim", wpath("a.lcmlog"), "--set", "load.J=0.01000000001", "--rtol", "1e-6", NULL), 0);
  assert_non_null(strstr(g_out, "within tolerance (rtol 1e-06"));
  /* a signal's own tolerance: theta_enc within 10 rad, the rest bit for bit -> i_meas first */
  assert_int_equal(replay("resim", wpath("a.lcmlog"), "--set", "load.J=0.02", "--tol", "theta_enc=10", "--rtol",
                          "0", "--quiet", NULL), 1);
  assert_int_equal(num_after(g_out, "first divergence: step "), want);
}

/* c: diff of a log with itself, and of the two runs (J 0.01 / 0.02) against liblcm's reading */
static void test_diff(void **state) {
  (void)state;
  need_logs();
  assert_int_equal(replay("diff", wpath("a.lcmlog"), wpath("a.lcmlog"), NULL), 0);
  assert_non_null(strstr(g_out, "bit for bit: 0 differences"));
  assert_int_equal(num_after(g_out, "compared "), FA.n);

  /* bit for bit: the first step whose outputs differ at all, as liblcm reads the two logs */
  int64_t first_bits = -1;
  for (int i = 0; i < FA.n && first_bits < 0; i++) {
    assert_int_equal(FA.step[i], FB.step[i]);
    if (memcmp(FA.v[i], FB.v[i], sizeof FA.v[i])) first_bits = FA.step[i];
  }
  assert_int_equal(replay("diff", wpath("a.lcmlog"), wpath("b.lcmlog"), NULL), 1);
  assert_non_null(strstr(g_out, "parameter load.J: 0.01 in A, 0.02 in B"));
  long long got = num_after(g_out, "first divergence: step ");
  printf("diff A B bit for bit: first divergence reported at step %lld; liblcm: %lld; first OUTPUTS after the first "
         "non-zero input: %lld\n", got, (long long)first_bits, (long long)first_out_after(&FA, FA.k0));
  assert_int_equal(got, first_bits);
  assert_int_equal(got, first_out_after(&FA, FA.k0));

  /* within rtol 1e-2 of each signal's full scale (its largest |value| in A) */
  double fs[NSIG] = {0}, emax[NSIG] = {0};
  for (int i = 0; i < FA.n; i++)
    for (int s = 0; s < NSIG; s++)
      if (fabs(FA.v[i][s]) > fs[s]) fs[s] = fabs(FA.v[i][s]);
  int64_t first_tol = -1;
  for (int i = 0; i < FA.n; i++)
    for (int s = 0; s < NSIG; s++) {
      double e = fabs(FA.v[i][s] - FB.v[i][s]);
      if (e > emax[s]) emax[s] = e;
      if (first_tol < 0 && e > 1e-2 * (fs[s] > 0 ? fs[s] : 1.0)) first_tol = FA.step[i];
    }
  int rc = replay("diff", wpath("a.lcmlog"), wpath("b.lcmlog"), "--rtol", "1e-2", NULL);
  printf("diff A B --rtol 1e-2: liblcm: first step beyond tolerance %lld; max |error| theta_enc %.6g rad, w_L %.6g "
         "rad/s\n", (long long)first_tol, emax[0], emax[6]);
  assert_true(first_tol > first_bits);
  assert_int_equal(rc, 1);
  assert_int_equal(num_after(g_out, "first divergence: step "), first_tol);
  /* the table's max |error| of theta_enc, as printed (%.6g) */
  char want[64];
  snprintf(want, sizeof want, "%12.6g", emax[0]);
  const char *row = strstr(g_out, "\n  theta_enc");
  assert_non_null(row);
  char cells[5][64];
  assert_int_equal(sscanf(row, " theta_enc %63s %63s %63s %63s", cells[0], cells[1], cells[2], cells[3]), 4);
  printf("theta_enc row: full scale %s, tolerance %s, max |error| %s (liblcm: %.6g of %.6g)\n", cells[1], cells[2],
         cells[3], emax[0], fs[0]);
  assert_true(fabs(strtod(cells[3], NULL) - emax[0]) <= 1e-5 * emax[0]);
  assert_true(fabs(strtod(cells[1], NULL) - fs[0]) <= 1e-5 * fs[0]);

  /* the inputs: the controller's u = 0.1 V/count x (100 - count) changes only where the
   * encoder count does, so the first differing INPUTS is the first step whose count differs */
  int64_t first_count = -1;
  for (int i = 0; i < FA.n && first_count < 0; i++)
    if (FA.v[i][2] != FB.v[i][2]) first_count = FA.step[i];
  assert_int_equal(replay("diff", wpath("a.lcmlog"), wpath("b.lcmlog"), "--channel", "INPUTS", NULL), 1);
  got = num_after(g_out, "first divergence: step ");
  printf("diff A B --channel INPUTS: first divergence reported at step %lld; the first step whose count differs "
         "(liblcm): %lld\n", got, (long long)first_count);
  assert_int_equal(got, first_count);
  assert_non_null(strstr(g_out, "signal u_a"));

  /* a run cut short: the steps only in A are counted and fail the comparison */
  cut_log(wpath("a.lcmlog"), wpath("a_half.lcmlog"), file_size(wpath("a.lcmlog")) / 2);
  static facts FH;
  read_facts(wpath("a_half.lcmlog"), &FH);
  assert_int_equal(replay("diff", wpath("a.lcmlog"), wpath("a_half.lcmlog"), "--quiet", NULL), 1);
  assert_int_equal(num_after(g_out, "bit for bit: "), 0);
  assert_int_equal(num_after(g_out, "steps only in A: "), FA.n - FH.n);
  assert_int_equal(num_after(g_out, "compared "), FH.n);
  /* and an unknown --tol signal is refused */
  assert_int_equal(replay("diff", wpath("a.lcmlog"), wpath("b.lcmlog"), "--tol", "nosuch=1", NULL), 2);
  assert_non_null(strstr(g_err, "no signal nosuch"));
}

/* d: bad input: clear messages, exit 2 (1 when a divergence is found), never a crash */
static void edit_plant(hilkit_run_info_t *r) { r->plant = "nosuch"; }
static void edit_method(hilkit_run_info_t *r) { r->method = "nosuch"; }
static void edit_params(hilkit_run_info_t *r) { r->n_param--; }

static void test_bad(void **state) {
  (void)state;
  need_logs();
  char a[1024]; /* wpath's buffers rotate */
  snprintf(a, sizeof a, "%s", wpath("a.lcmlog"));
  copy_log(a, wpath("norun.lcmlog"), PREFIX "RUN", NULL);
  assert_int_equal(replay("resim", wpath("norun.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "no run_info_t record"));
  copy_log(a, wpath("plant.lcmlog"), NULL, edit_plant);
  assert_int_equal(replay("resim", wpath("plant.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "plant 'nosuch' is not in this build"));
  copy_log(a, wpath("method.lcmlog"), NULL, edit_method);
  assert_int_equal(replay("resim", wpath("method.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "method 'nosuch' is not in this build"));
  copy_log(a, wpath("params.lcmlog"), NULL, edit_params);
  assert_int_equal(replay("resim", wpath("params.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "parameter tables differ"));
  assert_int_equal(replay("diff", a, wpath("plant.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "not runs of the same plant"));

  /* truncated inside a record: what is there agrees, but it is no full verification */
  long size = file_size(a);
  cut_log(a, wpath("cut.lcmlog"), size / 2 + 13);
  static facts FT;
  read_facts(wpath("cut.lcmlog"), &FT);
  assert_int_equal(replay("resim", wpath("cut.lcmlog"), "--quiet", NULL), 2);
  assert_non_null(strstr(g_err, "truncated"));
  assert_non_null(strstr(g_out, "0 differences"));
  assert_int_equal(num_after(g_out, "compared "), FT.n);
  /* a divergence outranks the damage */
  assert_int_equal(replay("resim", wpath("cut.lcmlog"), "--set", "load.J=0.02", "--quiet", NULL), 1);
  /* cut inside the RUN record itself, empty, garbage, candump, missing */
  cut_log(a, wpath("head.lcmlog"), 100);
  assert_int_equal(replay("resim", wpath("head.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "no run_info_t record"));
  cut_log(a, wpath("empty.lcmlog"), 0);
  assert_int_equal(replay("resim", wpath("empty.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "no run_info_t record"));
  FILE *f = fopen(wpath("garbage.lcmlog"), "wb");
  assert_non_null(f);
  for (int k = 0; k < 100000; k++) fputc((k * 7919 + 13) & 0xff, f);
  fclose(f);
  assert_int_equal(replay("resim", wpath("garbage.lcmlog"), NULL), 2);
  f = fopen(wpath("can.log"), "w");
  assert_non_null(f);
  fprintf(f, "(0.000000) vcan0 123#0011\n(0.001000) vcan0 123#0022\n");
  fclose(f);
  assert_int_equal(replay("resim", wpath("can.log"), NULL), 2);
  assert_non_null(strstr(g_err, "candump"));
  assert_int_equal(replay("resim", wpath("nonexistent.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "cannot open"));
  assert_int_equal(replay("diff", a, wpath("nonexistent.lcmlog"), NULL), 2);
  /* damaged in the middle (40 bytes overwritten): the reader resynchronises on the next sync
   * word; what is lost (an OUTPUTS, an INPUTS record) makes it a partial result (2) or, if an
   * input went missing, a divergence (1): either way said, never a crash */
  cut_log(a, wpath("damaged.lcmlog"), size);
  f = fopen(wpath("damaged.lcmlog"), "r+b");
  assert_non_null(f);
  fseek(f, size / 3, SEEK_SET);
  uint32_t w = 0; /* the next record header (LCM logs carry no checksum: hit a header) */
  int ch;
  while ((ch = fgetc(f)) != EOF && w != 0xEDA1DA01u) w = w << 8 | (uint32_t)ch;
  assert_true(w == 0xEDA1DA01u);
  long at = ftell(f) - 5;
  fseek(f, at, SEEK_SET);
  for (int k = 0; k < 40; k++) fputc(0x5a, f);
  fclose(f);
  printf("40 bytes overwritten at byte %ld (a record header)\n", at + 1);
  int rc = replay("resim", wpath("damaged.lcmlog"), "--quiet", NULL);
  assert_true(rc == 1 || rc == 2);
  assert_non_null(strstr(g_err, "the log is damaged"));
  /* a RUN record whose first string claims 2 GB: refused before lcm-gen's decode mallocs it */
  {
    lcm_eventlog_t *in = lcm_eventlog_create(a, "r"), *out = lcm_eventlog_create(wpath("bigstr.lcmlog"), "w");
    assert_non_null(in);
    assert_non_null(out);
    lcm_eventlog_event_t *e;
    while ((e = lcm_eventlog_read_next_event(in)) != NULL) {
      if (!strcmp(e->channel, PREFIX "RUN")) {
        uint8_t *d = (uint8_t *)e->data;
        d[8] = 0x7f, d[9] = 0xff, d[10] = 0xff, d[11] = 0xff;
      }
      assert_int_equal(lcm_eventlog_write_event(out, e), 0);
      lcm_eventlog_free_event(e);
    }
    lcm_eventlog_destroy(in);
    lcm_eventlog_destroy(out);
  }
  assert_int_equal(replay("resim", wpath("bigstr.lcmlog"), NULL), 2);
  assert_non_null(strstr(g_err, "does not decode as run_info_t"));
  assert_non_null(strstr(g_err, "no run_info_t record"));
  /* another prefix than the log's */
  assert_int_equal(replay("resim", a, "--prefix", "XX_", NULL), 2);
  assert_non_null(strstr(g_err, "no run_info_t record (XX_RUN with --prefix"));
  /* options */
  assert_int_equal(replay("resim", a, "--set", "nope.x=1", NULL), 2);
  assert_non_null(strstr(g_err, "servo has no parameter nope.x"));
  assert_int_equal(replay("resim", a, "--set", "load.J=-1", NULL), 2);
  assert_int_equal(replay("resim", a, "--rtol", "x", NULL), 2);
  assert_int_equal(replay("resim", NULL), 2);
  assert_int_equal(replay("resim", "--help", NULL), 0);
  assert_non_null(strstr(g_out, "rtol 0.0001"));
  assert_int_equal(replay("diff", "--help", NULL), 0);
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_p_replay_resim record PORT | exact | set | diff | bad\n");
    return 2;
  }
  const char *c = g_case = argv[1];
  g_work = getenv("HK_WORK") ? getenv("HK_WORK") : ".";
  snprintf(g_url, sizeof g_url, "udpm://239.255.76.67:%d?ttl=0", argc > 2 ? atoi(argv[2]) : 7751);
  signal(SIGPIPE, SIG_IGN);
  const struct CMUnitTest all[] = {
      cmocka_unit_test_teardown(test_record, teardown), cmocka_unit_test_teardown(test_exact, teardown),
      cmocka_unit_test_teardown(test_set, teardown), cmocka_unit_test_teardown(test_diff, teardown),
      cmocka_unit_test_teardown(test_bad, teardown)};
  const char *names[] = {"record", "exact", "set", "diff", "bad"};
  for (int k = 0; k < 5; k++)
    if (!strcmp(c, names[k])) {
      const struct CMUnitTest one[] = {all[k]};
      return cmocka_run_group_tests_name(names[k], one, NULL, NULL);
    }
  fprintf(stderr, "test_p_replay_resim: unknown case %s\n", c);
  return 2;
}
