/* test_p_lcmrun_logs.c - the logs of real `hilkit run servo` processes, read by LCM's own tools:
 *   replay:   a run's log played by lcm-logplayer (liblcm-bin) onto udpm, where the plant's
 *             own decoder (hk_lcm_decode_outputs) reads every OUTPUTS back, equal to the log's;
 *   sigkill:  a real-time run killed with SIGKILL leaves a log liblcm's reader reads to its
 *             last complete event: run info first, event numbers consecutive, every OUTPUTS
 *             whole and in step order;
 *   sigterm:  SIGTERM ends a run cleanly: exit code 0, the log flushed, its last event the
 *             final STATUS, whose period count equals the OUTPUTS logged;
 *   python:   LCM's Python EventLog and lcm-gen's Python types read every event of a run, the
 *             same count per channel and the same OUTPUTS (sum of value[0], bit for bit) as
 *             liblcm's C reader (needs HK_PYTHON: tools/pyenv.sh).
 * Runs under tests/support/hk_netns.sh (a network namespace of its own). Usage:
 * test_p_lcmrun_logs CASE; HK_HILKIT, HK_LOGPLAYER, HK_PYTHON, HK_PYTHONPATH, HK_READ_LOG and
 * HK_WORK from CTest. Host double builds. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "hk_lcm_msg.h"
#include "hk_test.h"

extern char **environ;

static const char *env(const char *name) {
  const char *v = getenv(name);
  if (!v || !*v) fail_msg("%s is not set (CTest sets it)", name);
  return v;
}

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

static pid_t spawn(char *const argv[]) {
  pid_t pid;
  int e = posix_spawn(&pid, argv[0], NULL, NULL, argv, environ);
  if (e) fail_msg("spawn %s: %s", argv[0], strerror(e));
  return pid;
}

static int wait_exit(pid_t pid) {
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

static void path(char *buf, size_t n, const char *name) {
  snprintf(buf, n, "%s/%s", env("HK_WORK"), name);
}

/* a log read with liblcm's reader: counts, the OUTPUTS, the last event's channel */
typedef struct logsum {
  int events, outputs, status;
  int64_t first_step, last_step;
  double sum0;             /* sum of value[0] over OUTPUTS, in log order */
  char first[64], last[64];
  hilkit_status_t last_status;
  int64_t step[20000];
  uint8_t out[20000][HK_LCM_OUTPUTS_SIZE];
} logsum;
static logsum L;

static void read_log(const char *file, logsum *s) {
  memset(s, 0, sizeof *s);
  s->first_step = s->last_step = -1;
  lcm_eventlog_t *lg = lcm_eventlog_create(file, "r");
  assert_non_null(lg);
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(lg)) != NULL) {
    assert_int_equal(ev->eventnum, s->events);
    if (s->events == 0) snprintf(s->first, sizeof s->first, "%s", ev->channel);
    snprintf(s->last, sizeof s->last, "%s", ev->channel);
    if (!strcmp(ev->channel, "HK_SERVO_OUTPUTS")) {
      hilkit_outputs_t o;
      assert_int_equal(hk_lcm_decode_outputs(ev->data, (int)ev->datalen, &o), HK_LCM_OUTPUTS_SIZE);
      if (s->last_step >= 0) assert_int_equal(o.step, s->last_step + 10);
      if (s->first_step < 0) s->first_step = o.step;
      s->last_step = o.step;
      s->sum0 += o.value[0];
      if (s->outputs < 20000) {
        s->step[s->outputs] = o.step;
        memcpy(s->out[s->outputs], ev->data, HK_LCM_OUTPUTS_SIZE);
      }
      s->outputs++;
    } else if (!strcmp(ev->channel, "HK_SERVO_STATUS")) {
      assert_true(hilkit_status_t_decode(ev->data, 0, (int)ev->datalen, &s->last_status) > 0);
      s->status++;
    }
    s->events++;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(lg);
  printf("%s: %d events, %d outputs (steps %lld..%lld), %d status, first %s, last %s\n", file,
         s->events, s->outputs, (long long)s->first_step, (long long)s->last_step, s->status,
         s->first, s->last);
}

/* a run without a controller (inputs on their safe values) on memq://, paced as given */
static void make_log(const char *file, const char *t, const char *pace) {
  char *argv[] = {(char *)env("HK_HILKIT"), "run", "servo", "--url", "memq://", "--pace",
                  (char *)pace, "--t", (char *)t, "--start-timeout", "0", "--log", (char *)file,
                  NULL};
  assert_int_equal(wait_exit(spawn(argv)), 0);
}

/* ---- replay through lcm-logplayer ---- */

typedef struct rx {
  int n, bad;
  uint8_t out[2000][HK_LCM_OUTPUTS_SIZE];
} rx;
static rx X;

static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  rx *x = (rx *)u;
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) != HK_LCM_OUTPUTS_SIZE) {
    x->bad++;
    return;
  }
  if (x->n < 2000) memcpy(x->out[x->n], rb->data, HK_LCM_OUTPUTS_SIZE);
  x->n++;
}

static void test_replay(void **state) {
  (void)state;
  char file[512];
  path(file, sizeof file, "replay.lcmlog");
  /* in real time: the player keeps the log's timing (an as-fast-as-possible log would come
   * back as a 25 kHz burst, more than a loaded machine's UDP receive path holds) */
  make_log(file, "1", "realtime");
  read_log(file, &L);
  assert_int_equal(L.outputs, 1000);
  const char *url = "udpm://239.255.76.67:7713?ttl=0&recv_buf_size=4194304";
  lcm_t *lcm = lcm_create(url);
  assert_non_null(lcm);
  lcm_subscription_t *sub = lcm_subscribe(lcm, "HK_SERVO_OUTPUTS", on_out, &X);
  lcm_subscription_set_queue_capacity(sub, 4096);
  memset(&X, 0, sizeof X);
  char urlopt[128];
  snprintf(urlopt, sizeof urlopt, "--lcm-url=%s", "udpm://239.255.76.67:7713?ttl=0");
  char *argv[] = {(char *)env("HK_LOGPLAYER"), urlopt, "--speed=1", file, NULL};
  pid_t pid = spawn(argv);
  /* 1 s of log at speed 1; the player exits at its end: then drain for a bounded time */
  int done = 0, st = 0;
  for (int idle = 0; idle < 50;) {
    if (!done && waitpid(pid, &st, WNOHANG) == pid) done = 1;
    if (lcm_handle_timeout(lcm, 20) <= 0 && done) idle++;
  }
  if (!done) {
    kill(pid, SIGKILL);
    wait_exit(pid);
  }
  lcm_destroy(lcm);
  printf("lcm-logplayer replayed %d OUTPUTS, %d refused by the plant's decoder\n", X.n, X.bad);
  assert_int_equal(X.bad, 0);
  assert_int_equal(X.n, L.outputs);
  for (int i = 0; i < X.n; i++) assert_memory_equal(X.out[i], L.out[i], HK_LCM_OUTPUTS_SIZE);
}

/* ---- killed runs ---- */

static pid_t start_realtime(const char *file) {
  char *argv[] = {(char *)env("HK_HILKIT"), "run",  "servo", "--url", "memq://", "--t", "0",
                  "--start-timeout", "0", "--log", (char *)file, NULL};
  return spawn(argv);
}

static void test_sigkill(void **state) {
  (void)state;
  char file[512];
  path(file, sizeof file, "sigkill.lcmlog");
  pid_t pid = start_realtime(file);
  sleep_ms(600);
  assert_int_equal(kill(pid, SIGKILL), 0);
  assert_int_equal(wait_exit(pid), 128 + SIGKILL);
  read_log(file, &L); /* every event read is whole: read_log checks each OUTPUTS */
  assert_string_equal(L.first, "HK_SERVO_RUN");
  assert_true(L.outputs >= 100); /* ~0.5 s of 1 kHz I/O after start-up */
  assert_int_equal(L.first_step, 0);
}

static void test_sigterm(void **state) {
  (void)state;
  char file[512];
  path(file, sizeof file, "sigterm.lcmlog");
  pid_t pid = start_realtime(file);
  sleep_ms(600);
  assert_int_equal(kill(pid, SIGTERM), 0);
  assert_int_equal(wait_exit(pid), 0);
  read_log(file, &L);
  assert_string_equal(L.first, "HK_SERVO_RUN");
  assert_string_equal(L.last, "HK_SERVO_STATUS"); /* the final status, after the last period */
  assert_int_equal(L.last_status.periods, L.outputs);
  assert_true(L.outputs >= 100);
}

/* ---- LCM's Python EventLog ---- */

static void test_python(void **state) {
  (void)state;
  char file[512], cmd[2048], line[512];
  path(file, sizeof file, "python.lcmlog");
  make_log(file, "0.5", "afap");
  read_log(file, &L);
  snprintf(cmd, sizeof cmd, "PYTHONPATH='%s' '%s' '%s' '%s'", env("HK_PYTHONPATH"),
           env("HK_PYTHON"), env("HK_READ_LOG"), file);
  FILE *f = popen(cmd, "r");
  assert_non_null(f);
  int events = -1, outputs = -1, status = -1, plant_ok = 0;
  double sum = -1;
  while (fgets(line, sizeof line, f)) {
    fputs(line, stdout);
    char hex[128], ch[128];
    int n;
    if (sscanf(line, "events=%d first=%127s sum=%127s", &events, ch, hex) == 3) {
      sum = strtod(hex, NULL);
      assert_string_equal(ch, "HK_SERVO_RUN");
    }
    if (sscanf(line, "channel %127s %d", ch, &n) == 2) {
      if (!strcmp(ch, "HK_SERVO_OUTPUTS")) outputs = n;
      if (!strcmp(ch, "HK_SERVO_STATUS")) status = n;
    }
    if (!strncmp(line, "plant=servo build=double", 24)) plant_ok = 1;
  }
  assert_int_equal(pclose(f), 0);
  assert_true(plant_ok);
  assert_int_equal(events, L.events);
  assert_int_equal(outputs, L.outputs);
  assert_int_equal(status, L.status);
  assert_memory_equal(&sum, &L.sum0, sizeof sum);
}

int main(int argc, char **argv) {
  const struct CMUnitTest all[] = {
      cmocka_unit_test(test_replay), cmocka_unit_test(test_sigkill),
      cmocka_unit_test(test_sigterm), cmocka_unit_test(test_python)};
  const char *names[] = {"replay", "sigkill", "sigterm", "python"};
  for (int i = 0; i < 4; i++)
    if (argc > 1 && !strcmp(argv[1], names[i])) {
      const struct CMUnitTest one[] = {all[i]};
      return cmocka_run_group_tests(one, NULL, NULL);
    }
  fprintf(stderr, "usage: test_p_lcmrun_logs replay|sigkill|sigterm|python\n");
  return 2;
}
