/* test_p_posix.c - the POSIX executive (ports/posix/hk_posix.h).
 *
 * - as fast as possible, servo at h = 1e-4 under 1 kHz I/O (10 steps a period): the same bits as
 *   the system stepped directly with the same inputs;
 * - reset, save and restore through the executive repeat a run bit for bit;
 * - lockstep against a controller thread over two SPSC mailboxes: two runs give identical
 *   output sequences; a dropped command costs one timeout, is counted, and the watchdog's safe
 *   (or held) inputs apply; with no controller at all the run still ends;
 * - overrun policies on a synthetic clock (exact counts) and on the real clock with a slow I/O
 *   callback (counts with margins, never speed); the speed factor on the synthetic clock;
 * - the mailbox between two threads: 10^5 messages, none lost or duplicated;
 * - the TET histogram's quantiles against a known sample.
 * Builds: double, float, fixed. */
#define _POSIX_C_SOURCE 200809L /* nanosleep under -std=c11 */
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hk_test.h"
#include "hk_plant.h"
#include "hk_posix.h"
#include "plants/plants.h"

#define NPER 200 /* periods of a run */
#define NOUT 9   /* servo's external outputs */

static hk_system sys, ref;
static hk_px_exec ex;
static hk_real rec[NPER][NOUT], rec_ref[NPER][NOUT];

static void setup_servo(hk_system *s, double h) {
  assert_int_equal(hk_plant_setup(&hk_plant_servo, s, HK_RK4, h, NULL, HK_GUARD_RESET), HK_OK);
  hk_plant_servo.defaults(s);
  assert_int_equal(s->n_ext_out, NOUT);
  assert_int_equal(s->n_ext_in, 1);
}

/* a varying voltage by period: steps and a ramp through the servo's range */
static hk_real u_of(uint64_t k) { return hk_from_double(12.0 * (double)((k * 7u) % 11u) / 10.0 - 3.0); }

static void record(hk_real (*r)[NOUT], const hk_system *s, uint64_t k) {
  for (int i = 0; i < NOUT; i++) r[k][i] = hk_sys_get_output(s, i);
}

/* I/O callback: inputs from the period index, outputs recorded */
static int io_afap(void *ctx, hk_px_exec *e) {
  (void)ctx;
  uint64_t k = e->st.periods;
  hk_sys_set_input(e->sys, 0, u_of(k));
  if (k < NPER) record(rec, e->sys, k);
  return 0;
}

static void base_config(hk_px_config *c, hk_px_pace pace) {
  hk_px_config_default(c);
  c->pace = pace;
  c->period = 1e-3;
  c->periods = NPER;
}

static void run_direct(hk_system *s, hk_real (*r)[NOUT], int nper) {
  for (int k = 0; k < nper; k++) {
    assert_int_equal(hk_sys_step1(s), HK_OK);
    hk_sys_set_input(s, 0, u_of((uint64_t)k));
    record(r, s, (uint64_t)k);
    assert_int_equal(hk_sys_step2(s), HK_OK);
    for (int j = 1; j < 10; j++) assert_int_equal(hk_sys_step(s), HK_OK);
  }
}

static void test_afap_same_bits(void **state) {
  (void)state;
  setup_servo(&sys, 1e-4);
  setup_servo(&ref, 1e-4);
  hk_px_config c;
  base_config(&c, HK_PX_AFAP);
  c.io = io_afap;
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  assert_int_equal(ex.steps_per_period, 10);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  run_direct(&ref, rec_ref, NPER);
  hk_px_status st = hk_px_get_status(&ex);
  assert_int_equal(st.periods, NPER);
  assert_int_equal(sys.n, 10 * NPER);
  assert_int_equal(st.last_step, 10 * (NPER - 1));
  assert_int_equal(st.overruns + st.skipped + st.caught_up, 0);
  assert_memory_equal(rec, rec_ref, sizeof rec);
  assert_memory_equal(sys.X, ref.X, sizeof sys.X);
  assert_memory_equal(sys.d, ref.d, sizeof sys.d);
  /* the servo moved: the comparison is not of two idle runs */
  assert_true(hk_to_double(hk_sys_get_output(&sys, hk_sys_find_output(&sys, "w_m"))) != 0.0);
  /* TET: one sample per period, ordered statistics */
  assert_int_equal(ex.tet.n, NPER);
  const double tet_mean = hk_px_hist_mean(&ex.tet), tet_min = (double)ex.tet.min_ns, tet_max = (double)ex.tet.max_ns,
               tet_p99 = (double)hk_px_hist_quantile(&ex.tet, 0.99);
  assert_true(ex.tet.min_ns <= hk_px_hist_quantile(&ex.tet, 0.99) && hk_px_hist_quantile(&ex.tet, 0.99) <= ex.tet.max_ns);
  assert_true((double)ex.tet.min_ns <= hk_px_hist_mean(&ex.tet) && hk_px_hist_mean(&ex.tet) <= (double)ex.tet.max_ns);
  /* free-running with a command mailbox: the newest command waiting applies */
  static hk_px_mbox mbf;
  hk_px_mbox_init(&mbf);
  hk_px_msg m;
  memset(&m, 0, sizeof m);
  m.n = 1;
  for (int i = 1; i <= 3; i++) {
    m.v[0] = (double)i;
    assert_int_equal(hk_px_mbox_push(&mbf, &m), 1);
  }
  ex.cfg.io = NULL;
  ex.cfg.cmd = &mbf;
  ex.cfg.periods = NPER + 1;
  assert_int_equal(hk_px_run(&ex), HK_OK);
  assert_int_equal(hk_px_mbox_count(&mbf), 0);
  hk_assert_close(hk_to_double(hk_sys_signal(&sys, sys.ext_in_sig[0])) * sys.sig_scale[sys.ext_in_sig[0]], 3.0, 0);
  printf("afap servo: %d periods of 10 RK4 steps, TET min %.1f mean %.1f p99 %.1f max %.1f us (printed, not asserted)\n",
         NPER, tet_min / 1e3, tet_mean / 1e3, tet_p99 / 1e3, tet_max / 1e3);
}

static hk_real rec2[NPER][NOUT];

static void test_reset_save_restore(void **state) {
  (void)state;
  setup_servo(&sys, 1e-4);
  hk_px_config c;
  base_config(&c, HK_PX_AFAP);
  c.io = io_afap;
  c.periods = NPER / 2;
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  hk_sys_snap snap0, snap;
  hk_px_save(&ex, &snap0);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  hk_px_save(&ex, &snap);
  /* continue: periods NPER/2 .. NPER-1 are recorded at their indices */
  ex.cfg.periods = NPER;
  assert_int_equal(hk_px_run(&ex), HK_OK);
  memcpy(rec2, rec, sizeof rec);
  hk_sys_snap end1;
  hk_px_save(&ex, &end1);
  /* restore the middle: the second half again, the same bits */
  hk_px_restore(&ex, &snap);
  hk_sys_set_input(&sys, 0, u_of(NPER / 2 - 1)); /* the input in force when snap was taken */
  ex.st.periods = NPER / 2;
  assert_int_equal(hk_px_run(&ex), HK_OK);
  assert_memory_equal(rec2[NPER / 2], rec[NPER / 2], sizeof rec[0] * (NPER / 2));
  hk_sys_snap end2;
  hk_px_save(&ex, &end2);
  assert_memory_equal(end1.X, end2.X, sizeof end1.X);
  assert_int_equal(end1.n, end2.n);
  /* reset: initial state, counters cleared, and the whole run repeats */
  hk_px_reset(&ex);
  assert_int_equal(ex.st.periods, 0);
  assert_int_equal(ex.tet.n, 0);
  assert_int_equal(sys.n, 0);
  assert_memory_equal(sys.X, snap0.X, sizeof sys.X);
  hk_plant_servo.defaults(&sys); /* the input the first run started from */
  assert_int_equal(hk_px_run(&ex), HK_OK);
  assert_memory_equal(rec2, rec, sizeof rec);
}

static void test_init_refusals(void **state) {
  (void)state;
  setup_servo(&sys, 1e-4);
  hk_px_config c;
  base_config(&c, HK_PX_REALTIME);
  c.period = 1.05e-3; /* 10.5 steps */
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_EINVAL);
  assert_non_null(strstr(ex.msg.text, "whole number of steps"));
  base_config(&c, HK_PX_LOCKSTEP);
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_EINVAL);
  assert_non_null(strstr(ex.msg.text, "mailbox"));
  base_config(&c, HK_PX_REALTIME);
  c.speed = 0;
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_EINVAL);
  base_config(&c, HK_PX_REALTIME);
  c.safe[0] = NAN;
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_EINVAL);
  assert_non_null(strstr(ex.msg.text, "u_a"));
}

/* ---- lockstep ---- */

static hk_px_mbox mb_out, mb_cmd;
static hk_px_msg seq[NPER];
static hk_real u_seen[NPER];
static atomic_int ctl_done;
static int ctl_drop = -1; /* the index of the output the controller does not answer */

static void publish_out(void *ctx, const hk_px_msg *out) {
  (void)ctx;
  uint64_t k = out->step / 10;
  if (k < NPER) seq[k] = *out;
  hk_px_mbox_push(&mb_out, out);
}

/* records the input in force during the previous period */
static int io_seen(void *ctx, hk_px_exec *e) {
  (void)ctx;
  uint64_t k = e->st.periods;
  if (k < NPER) u_seen[k] = hk_sys_signal(e->sys, e->sys->ext_in_sig[0]);
  return 0;
}

static void nap(long ns) {
  struct timespec ts = {0, ns};
  nanosleep(&ts, NULL);
}

/* the controller law: a voltage from the encoder angle and speed (deterministic) */
static double law(const hk_px_msg *o) { return 10.0 - 2.0 * o->v[0] - 0.01 * o->v[1]; }

static void *controller(void *arg) {
  (void)arg;
  hk_px_msg o, cmd;
  memset(&cmd, 0, sizeof cmd);
  int seen = 0;
  while (!atomic_load(&ctl_done)) {
    if (!hk_px_mbox_pop(&mb_out, &o)) {
      nap(10000);
      continue;
    }
    if (seen++ == ctl_drop) continue; /* the lost command */
    cmd.step = o.step;
    cmd.n = 1;
    cmd.v[0] = law(&o);
    while (!hk_px_mbox_push(&mb_cmd, &cmd)) nap(10000);
  }
  return NULL;
}

static void lockstep_run(hk_px_watchdog wd, int drop, hk_px_msg *out_seq) {
  hk_px_mbox_init(&mb_out);
  hk_px_mbox_init(&mb_cmd);
  hk_px_config c;
  base_config(&c, HK_PX_LOCKSTEP);
  c.periods = 60;
  c.timeout = 0.25;
  c.watchdog = wd;
  c.safe[0] = -1.5;
  c.publish = publish_out;
  c.io = io_seen;
  c.cmd = &mb_cmd;
  setup_servo(&sys, 1e-4);
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  atomic_store(&ctl_done, 0);
  ctl_drop = drop;
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, controller, NULL), 0);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  atomic_store(&ctl_done, 1);
  pthread_join(th, NULL);
  memcpy(out_seq, seq, sizeof seq);
}

static hk_px_msg seq_a[NPER], seq_b[NPER], seq_c[NPER];

static void test_lockstep_deterministic_and_watchdog(void **state) {
  (void)state;
  lockstep_run(HK_PX_SAFE, -1, seq_a);
  hk_px_status a = hk_px_get_status(&ex);
  assert_int_equal(a.periods, 60);
  assert_int_equal(a.cmd_ok, 60);
  assert_int_equal(a.wd_misses, 0);
  assert_int_equal(a.cmd_stale, 0);
  /* each period's outputs carry the index of its first step */
  for (int k = 0; k < 60; k++) assert_int_equal(seq_a[k].step, 10 * k);
  /* the command of period k is the input of period k (seen by period k+1's callback) */
  const double scale = sys.sig_scale[sys.ext_in_sig[0]];
  for (int k = 0; k + 1 < 60; k++) {
    hk_real want = hk_from_double(law(&seq_a[k]) / scale);
    assert_memory_equal(&u_seen[k + 1], &want, sizeof want);
  }
  lockstep_run(HK_PX_SAFE, -1, seq_b);
  assert_memory_equal(seq_a, seq_b, sizeof(hk_px_msg) * 60);

  /* the controller drops its answer to period 20: one timeout, counted, safe input applies */
  lockstep_run(HK_PX_SAFE, 20, seq_c);
  hk_px_status s = hk_px_get_status(&ex);
  assert_int_equal(s.periods, 60);
  assert_int_equal(s.wd_misses, 1);
  assert_int_equal(s.cmd_ok, 59);
  assert_int_equal(s.cmd_stale, 0);
  assert_memory_equal(seq_a, seq_c, sizeof(hk_px_msg) * 21); /* same up to the drop */
  hk_real safe = hk_from_double(-1.5 / scale);
  assert_memory_equal(&u_seen[21], &safe, sizeof safe);
  hk_real after = hk_from_double(law(&seq_c[21]) / scale);
  assert_memory_equal(&u_seen[22], &after, sizeof after); /* control resumes */
  assert_true(ex.tet.max_ns < (int64_t)200000000); /* the timeout's wait is not execution time */

  /* hold: the input of period 19 stays through period 20 */
  lockstep_run(HK_PX_HOLD, 20, seq_c);
  assert_int_equal(hk_px_get_status(&ex).wd_misses, 1);
  assert_memory_equal(&u_seen[21], &u_seen[20], sizeof(hk_real));
}

static void test_lockstep_no_controller(void **state) {
  (void)state;
  hk_px_mbox_init(&mb_cmd);
  hk_px_config c;
  base_config(&c, HK_PX_LOCKSTEP);
  c.periods = 5;
  c.timeout = 2e-3;
  c.cmd = &mb_cmd;
  c.watchdog = HK_PX_SAFE;
  setup_servo(&sys, 1e-4);
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  /* a command naming any other step than the one awaited is dropped as stale */
  hk_px_msg m;
  memset(&m, 0, sizeof m);
  m.step = 20;
  m.n = 1;
  m.v[0] = 3.0;
  hk_px_mbox_push(&mb_cmd, &m);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  hk_px_status s = hk_px_get_status(&ex);
  assert_int_equal(s.periods, 5);
  /* period 0 pops the command for step 20 while waiting for step 0: stale, then timeouts */
  assert_int_equal(s.wd_misses, 5);
  assert_int_equal(s.cmd_stale, 1);
  assert_int_equal(s.cmd_ok, 0);
  assert_true(hk_to_double(hk_sys_signal(&sys, sys.ext_in_sig[0])) == 0.0);
}

/* ---- overruns on a synthetic clock ---- */

typedef struct fake_clock {
  int64_t t;
  int64_t cost[64]; /* time the I/O callback of period k takes */
} fake_clock;

static fake_clock fk;
static int64_t fk_now(void *ctx) { return ((fake_clock *)ctx)->t; }
static void fk_sleep(void *ctx, int64_t t) {
  fake_clock *f = ctx;
  if (t > f->t) f->t = t;
}
static int64_t fk_start[64];
static int io_fake(void *ctx, hk_px_exec *e) {
  (void)ctx;
  uint64_t k = e->st.periods;
  if (k < 64) {
    fk_start[k] = fk.t;
    fk.t += fk.cost[k];
  }
  return 0;
}

static hk_px_status fake_run(hk_px_overrun pol, uint32_t catchup_max, int64_t slow_ns, double speed) {
  memset(&fk, 0, sizeof fk);
  fk.t = 1000000000; /* the run starts at t = 1 s */
  for (int k = 0; k < 64; k++) fk.cost[k] = 100000; /* 0.1 ms */
  fk.cost[3] = slow_ns;
  hk_px_config c;
  base_config(&c, HK_PX_REALTIME);
  c.periods = 20;
  c.overrun = pol;
  c.catchup_max = catchup_max;
  c.speed = speed;
  c.io = io_fake;
  c.clock.now = fk_now;
  c.clock.sleep_until = fk_sleep;
  c.clock.ctx = &fk;
  setup_servo(&sys, 1e-4);
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  return hk_px_get_status(&ex);
}

static void test_overrun_synthetic(void **state) {
  (void)state;
  const int64_t ms = 1000000, t0 = 1000000000;
  /* skip: period 3 (deadline 3 ms) ends at 6.5 ms; deadlines 4, 5, 6 are dropped */
  hk_px_status s = fake_run(HK_PX_SKIP, 0, 3500000, 1.0);
  assert_int_equal(s.periods, 20);
  assert_int_equal(s.overruns, 1);
  assert_int_equal(s.skipped, 3);
  assert_int_equal(s.caught_up, 0);
  assert_int_equal(fk_start[4] - t0, 7 * ms);
  assert_int_equal(fk_start[19] - t0, 22 * ms);
  /* catch up at most 2: deadline 4 dropped, 5 and 6 run back to back at 6.5 ms */
  s = fake_run(HK_PX_CATCHUP, 2, 3500000, 1.0);
  assert_int_equal(s.periods, 20);
  assert_int_equal(s.overruns, 1);
  assert_int_equal(s.skipped, 1);
  assert_int_equal(s.caught_up, 2);
  assert_int_equal(fk_start[4] - t0, 6 * ms + 500000);
  assert_int_equal(fk_start[5] - t0, 6 * ms + 600000);
  assert_int_equal(fk_start[6] - t0, 7 * ms);
  /* a 10.5 ms period under catch-up 2: eight deadlines dropped, two caught up */
  s = fake_run(HK_PX_CATCHUP, 2, 10500000, 1.0);
  assert_int_equal(s.overruns, 1);
  assert_int_equal(s.skipped, 8);
  assert_int_equal(s.caught_up, 2);
  /* catch up everything (bound above the debt): nothing dropped, the schedule is kept */
  s = fake_run(HK_PX_CATCHUP, 100, 3500000, 1.0);
  assert_int_equal(s.skipped, 0);
  assert_int_equal(s.caught_up, 3);
  assert_int_equal(fk_start[19] - t0, 19 * ms);
  /* no overrun: deadlines every millisecond exactly */
  s = fake_run(HK_PX_SKIP, 0, 100000, 1.0);
  assert_int_equal(s.overruns + s.skipped + s.caught_up, 0);
  assert_int_equal(ex.wake.max_ns, 0);
  assert_int_equal(fk_start[19] - t0, 19 * ms);
  /* speed 2: a 1 ms period every 0.5 ms of wall time */
  s = fake_run(HK_PX_SKIP, 0, 100000, 2.0);
  assert_int_equal(s.overruns, 0);
  assert_int_equal(fk_start[19] - t0, 19 * ms / 2);
  assert_int_equal(sys.n, 200);
}

/* ---- overruns on the real clock: a slow I/O callback ---- */

static int io_slow(void *ctx, hk_px_exec *e) {
  (void)ctx;
  if (e->st.periods == 10) nap(9000000); /* 9 ms in a 2 ms period */
  return 0;
}

static void test_overrun_realtime(void **state) {
  (void)state;
  for (int pol = 0; pol < 2; pol++) {
    hk_px_config c;
    base_config(&c, HK_PX_REALTIME);
    c.period = 2e-3;
    c.periods = 30;
    c.overrun = (hk_px_overrun)pol;
    c.catchup_max = 2;
    c.io = io_slow;
    c.rt_priority = 10;
    c.cpu = 0;
#if !defined(__SANITIZE_ADDRESS__)
    c.lock_memory = 1; /* ASan's shadow memory cannot be locked */
#endif
    setup_servo(&sys, 2e-4);
    assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
    int got = hk_px_rt_setup(&ex); /* refusals are warnings, never failures */
    int64_t t0 = hk_px_now();
    hk_status st = hk_px_run(&ex);
    int64_t t1 = hk_px_now();
    hk_px_rt_release(&ex);
    assert_int_equal(st, HK_OK);
    hk_px_status s = hk_px_get_status(&ex);
    printf("real time, %s: got 0x%x, %llu periods in %.1f ms, overruns %llu, skipped %llu, caught up %llu, wake max %.0f us\n",
           pol ? "catch-up 2" : "skip", (unsigned)got, (unsigned long long)s.periods, (double)(t1 - t0) / 1e6,
           (unsigned long long)s.overruns, (unsigned long long)s.skipped, (unsigned long long)s.caught_up,
           (double)ex.wake.max_ns / 1e3);
    assert_int_equal(s.periods, 30);
    assert_int_equal(sys.n, 300);
    /* the 9 ms period leaves deadlines 2, 4, 6, 8 ms behind it (host stalls can only add) */
    assert_true(s.overruns >= 1);
    if (pol == HK_PX_SKIP) {
      assert_true(s.skipped >= 4);
      assert_int_equal(s.caught_up, 0);
    } else {
      assert_true(s.caught_up >= 2);
      assert_true(s.skipped >= 2);
    }
    /* the last period's deadline came (29 + skipped) periods after the first: paced */
    assert_true(t1 - t0 >= (int64_t)(29 + s.skipped) * 2000000);
  }
}

/* ---- the mailbox under two threads ---- */

#define NMSG 100000
static hk_px_mbox mb;
static void *producer(void *arg) {
  (void)arg;
  hk_px_msg m;
  memset(&m, 0, sizeof m);
  for (uint32_t i = 0; i < NMSG; i++) {
    m.step = i;
    m.n = i & 31u;
    m.v[0] = (double)i * 3.0;
    m.v[HK_PX_MAX_SIG - 1] = -(double)i;
    while (!hk_px_mbox_push(&mb, &m)) sched_yield();
  }
  return NULL;
}

static void test_mbox_two_threads(void **state) {
  (void)state;
  hk_px_mbox_init(&mb);
  hk_px_msg m;
  assert_int_equal(hk_px_mbox_pop(&mb, &m), 0);
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, producer, NULL), 0);
  uint64_t want = 0, bad = 0;
  while (want < NMSG) {
    if (!hk_px_mbox_pop(&mb, &m)) {
      sched_yield();
      continue;
    }
    if (m.step != want || m.n != (want & 31u) || m.v[0] != (double)want * 3.0 || m.v[HK_PX_MAX_SIG - 1] != -(double)want)
      bad++;
    want = m.step + 1; /* a lost message shows as a jump, a duplicate as a step back */
  }
  pthread_join(th, NULL);
  assert_int_equal(bad, 0);
  assert_int_equal(want, NMSG);
  assert_int_equal(hk_px_mbox_pop(&mb, &m), 0);
  printf("mailbox: %d messages, the producer found it full %u times\n", NMSG, mb.full);
  /* capacity: a full mailbox refuses and counts */
  hk_px_mbox_init(&mb);
  for (int i = 0; i < HK_PX_MBOX_CAP; i++) assert_int_equal(hk_px_mbox_push(&mb, &m), 1);
  assert_int_equal(hk_px_mbox_push(&mb, &m), 0);
  assert_int_equal(mb.full, 1);
  assert_int_equal(hk_px_mbox_count(&mb), HK_PX_MBOX_CAP);
}

/* ---- TET histogram ---- */

static hk_px_hist hist;

static void test_hist_quantiles(void **state) {
  (void)state;
  hk_px_hist_init(&hist, 1000);
  assert_int_equal(hk_px_hist_quantile(&hist, 0.5), 0);
  /* 1000 samples 1.5, 2.5, ..., 1000.5 us, shuffled */
  for (int k = 0; k < 1000; k++) {
    int j = (k * 337) % 1000; /* 337 is prime to 1000: a permutation */
    hk_px_hist_add(&hist, (int64_t)(j + 1) * 1000 + 500);
  }
  assert_int_equal(hist.n, 1000);
  assert_int_equal(hist.min_ns, 1500);
  assert_int_equal(hist.max_ns, 1000500);
  hk_assert_close(hk_px_hist_mean(&hist), 501000.0, 1e-9);
  /* the q-quantile is the ceil(1000 q)-th sample, (r + 0.5) us, reported as its bin's upper
   * edge (r + 1) us: within one bin width */
  const double qs[] = {0.01, 0.1, 0.5, 0.9, 0.99, 0.999};
  for (int i = 0; i < 6; i++) {
    double r = ceil(qs[i] * 1000.0 - 1e-9);
    double exact = r * 1000 + 500;
    double got = (double)hk_px_hist_quantile(&hist, qs[i]);
    assert_true(got >= exact && got - exact <= 1000);
  }
  assert_int_equal(hk_px_hist_quantile(&hist, 0.99), 991000);
  assert_int_equal(hk_px_hist_quantile(&hist, 1.0), 1000500);
  assert_int_equal(hk_px_hist_quantile(&hist, 0.0), 1500);
  /* beyond the span: the last bin, the max exact, counted as over */
  hk_px_hist_add(&hist, 50000000);
  hk_px_hist_add(&hist, -5); /* a clock going back lands in bin 0 */
  assert_int_equal(hist.over, 1);
  assert_int_equal(hist.max_ns, 50000000);
  assert_int_equal(hist.min_ns, -5);
  assert_int_equal(hk_px_hist_quantile(&hist, 1.0), 50000000);
  assert_int_equal(hk_px_hist_quantile(&hist, 0.9999), 50000000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_afap_same_bits),
      cmocka_unit_test(test_reset_save_restore),
      cmocka_unit_test(test_init_refusals),
      cmocka_unit_test(test_lockstep_deterministic_and_watchdog),
      cmocka_unit_test(test_lockstep_no_controller),
      cmocka_unit_test(test_overrun_synthetic),
      cmocka_unit_test(test_overrun_realtime),
      cmocka_unit_test(test_mbox_two_threads),
      cmocka_unit_test(test_hist_quantiles),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
