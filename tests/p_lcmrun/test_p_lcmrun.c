/* test_p_lcmrun.c - the main job's runner (ports/lcm/hk_lcm_run.h) on real liblcm over UDP
 * multicast (a network namespace of its own: hk_add_test NETNS): the servo in lockstep on the
 * test's main thread, a controller on a thread of its own with its own lcm_t, as a controller
 * process would be. Besides answering every period, the controller sends what a bad peer sends:
 * truncated commands, another type on the command channel, NaN, out-of-range values, a wrong
 * count, floods of them, and parameter requests (one good, one unknown name, one out of range).
 * Checks against what the controller itself sent and received (independent of the runner):
 * every period answered (no lockstep miss), each refusal counted under its cause exactly, the
 * parameter change acknowledged with the step it took effect and in force afterwards, the state
 * finite; the log read back with liblcm's own reader (lcm/eventlog.h): run info first, every
 * period's outputs in step order equal to what the controller received, inputs logged with the
 * step at which they took effect; and no allocation on the real-time thread after start-up
 * (heap watch, per thread: liblcm allocates on its own threads). Builds: double, float, fixed. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hilkit_param_ack_t.h"
#include "hilkit_param_request_t.h"
#include "hilkit_run_info_t.h"
#include "hk_lcm_run.h"
#include "hk_plant.h"
#include "hk_test.h"
#include "plants/plants.h"
#ifdef HK_HEAPWATCH
#include "hk_heapwatch.h"
#endif

#define URL "udpm://239.255.76.67:7711?ttl=0"
#define NPER 300
#define BAD_AT 50   /* period at which the bad messages go out */
#define NFLOOD 200  /* truncated commands in the flood */
#define PARAM_AT 100
#define LOG_PATH "test_p_lcmrun.lcmlog"

static hk_lcm_runner R;
static hk_system sys;

/* ---- the controller (its own thread and lcm_t) ---- */

typedef struct ctl {
  lcm_t *lcm;
  atomic_int quit;
  int answered;
  int64_t last;
  int n_short, n_foreign, n_nan, n_range, n_count; /* bad commands sent, per cause */
  int acks, ack_ok, ack_unknown, ack_range;
  int64_t ack_applied;
  double theta[NPER]; /* the first output as received, per period */
  uint8_t buf[4096];
} ctl;
static ctl C;

static void send_cmd(ctl *c, int64_t step, int8_t n, double v) {
  hilkit_command_t m;
  memset(&m, 0, sizeof m);
  m.step = step;
  m.n = n;
  m.value[0] = v;
  int len = hilkit_command_t_encode(c->buf, 0, (int)sizeof c->buf, &m);
  assert_true(len > 0);
  lcm_publish(c->lcm, "HK_T_COMMAND", c->buf, (unsigned)len);
}

static void send_param(ctl *c, int64_t id, const char *name, double v) {
  hilkit_param_request_t q = {.request_id = id, .name = (char *)name, .value = v};
  int len = hilkit_param_request_t_encode(c->buf, 0, (int)sizeof c->buf, &q);
  lcm_publish(c->lcm, "HK_T_PARAM", c->buf, (unsigned)len);
}

static void bad_messages(ctl *c, int64_t step) {
  hilkit_command_t m;
  memset(&m, 0, sizeof m);
  m.step = step;
  m.n = 1;
  int len = hilkit_command_t_encode(c->buf, 0, (int)sizeof c->buf, &m);
  for (int k = 0; k < NFLOOD; k++, c->n_short++) /* truncated at every length */
    lcm_publish(c->lcm, "HK_T_COMMAND", c->buf, (unsigned)(k % (len - 1)));
  hilkit_outputs_t o;
  memset(&o, 0, sizeof o);
  len = hilkit_outputs_t_encode(c->buf, 0, (int)sizeof c->buf, &o);
  lcm_publish(c->lcm, "HK_T_COMMAND", c->buf, (unsigned)len); /* another type */
  c->n_foreign++;
  send_cmd(c, step, 1, NAN);
  c->n_nan++;
  send_cmd(c, step, 1, INFINITY);
  c->n_nan++;
  send_cmd(c, step, 1, 1e6); /* motor.u_a accepts [-1e4, 1e4] V */
  c->n_range++;
  send_cmd(c, step, 2, 1.0); /* servo has one input */
  c->n_count++;
}

static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  ctl *c = (ctl *)u;
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) < 0 || o.step <= c->last) return;
  c->last = o.step;
  int per = (int)(o.step / 10);
  if (per < NPER) c->theta[per] = o.value[0];
  if (per == BAD_AT) bad_messages(c, o.step);
  if (per == PARAM_AT) {
    send_param(c, 7, "motor.R_a", 1.2);   /* applied at the next period's first step + 1 */
    send_param(c, 8, "motor.nope", 1.0);  /* refused by the port: unknown */
  }
  if (per == PARAM_AT + 5) send_param(c, 9, "motor.R_a", -1.0); /* refused: out of range */
  /* a PD position loop on the encoder angle: set point 1 rad */
  double u_v = 20.0 * (1.0 - o.value[0]) - 0.5 * o.value[1];
  u_v = u_v > 12 ? 12 : (u_v < -12 ? -12 : u_v);
  send_cmd(c, o.step, 1, u_v);
  c->answered++;
}

static void on_ack(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  ctl *c = (ctl *)u;
  hilkit_param_ack_t a;
  if (hilkit_param_ack_t_decode(rb->data, 0, (int)rb->data_size, &a) < 0) return;
  c->acks++;
  if (a.request_id == 7 && a.status == HILKIT_PARAM_ACK_T_OK) {
    c->ack_ok++;
    c->ack_applied = a.applied_step;
  }
  if (a.request_id == 8 && a.status == HILKIT_PARAM_ACK_T_UNKNOWN_NAME) c->ack_unknown++;
  if (a.request_id == 9 && a.status == HILKIT_PARAM_ACK_T_OUT_OF_RANGE) c->ack_range++;
  printf("ack id %lld status %d applied %lld: %s\n", (long long)a.request_id, a.status,
         (long long)a.applied_step, a.message);
  hilkit_param_ack_t_decode_cleanup(&a);
}

static void *ctl_main(void *arg) {
  ctl *c = (ctl *)arg;
  lcm_subscribe(c->lcm, "HK_T_OUTPUTS", on_out, c);
  lcm_subscribe(c->lcm, "HK_T_PARAM_ACK", on_ack, c);
  while (!atomic_load(&c->quit)) lcm_handle_timeout(c->lcm, 10);
  return NULL;
}

/* ---- the heap watch on the real-time thread ---- */

static void arm(void *ctx) {
  (void)ctx;
#ifdef HK_HEAPWATCH
  hk_heap_thread_armed = 1;
#endif
}
static void disarm(void *ctx) {
  (void)ctx;
#ifdef HK_HEAPWATCH
  hk_heap_thread_armed = 0;
#endif
}

/* ---- the log, read with liblcm's reader ---- */

/* what a re-simulation needs, collected from the log */
typedef struct rec {
  char method[32];
  double h, period;
  int np;
  char pname[HK_MAX_PARAMS][2 * HK_MAX_NAME + 2];
  double pval[HK_MAX_PARAMS];
  int n_in;
  uint64_t in_step[2 * NPER + 2];
  double in_val[2 * NPER + 2];
  char par_name[2 * HK_MAX_NAME + 2];
  double par_val;
  int64_t par_applied;
  double out[NPER][HILKIT_OUTPUTS_T_MAX_VALUES];
  int n_out;
} rec;
static rec REC;
static hk_system sys2;

/* rebuild the plant from the log's run info alone and replay its inputs and parameter change at
 * the logged steps, period by period as the executive does (step1, inputs, step2, N-1 steps):
 * every logged output must come back bit for bit */
static void resimulate(const rec *r) {
  int m = hk_method_find(r->method);
  assert_true(m >= 0);
  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys2, (hk_method)m, r->h, NULL, HK_GUARD_STOP),
                   HK_OK);
  assert_int_equal(sys2.np, r->np);
  for (int p = 0; p < r->np; p++) {
    int q = hk_sys_find_param(&sys2, r->pname[p]);
    assert_int_equal(q, p);
    if (sys2.p[q] != r->pval[p]) assert_int_equal(hk_sys_set_param(&sys2, q, r->pval[p]), HK_OK);
  }
  static hk_px_exec ex2; /* only for hk_px_apply / hk_px_outputs: the SI conversions */
  ex2.sys = &sys2;
  hk_px_msg in, out;
  memset(&in, 0, sizeof in);
  in.n = (uint32_t)r->n_in;
  int k = 0, spp = (int)(r->period / r->h + 0.5);
  for (int per = 0; per < NPER; per++) {
    uint64_t n = sys2.n;
    assert_int_equal(hk_sys_step1(&sys2), HK_OK);
    hk_px_outputs(&ex2, &out);
    for (int j = 0; j < r->n_out; j++)
      if (memcmp(&out.v[j], &r->out[per][j], sizeof(double)) != 0)
        fail_msg("re-simulation diverges at step %llu, output %d: %.17g logged, %.17g again",
                 (unsigned long long)n, j, r->out[per][j], out.v[j]);
    while (k < 2 * NPER + 2 && r->in_step[k] == n) {
      in.v[0] = r->in_val[k++];
      hk_px_apply(&ex2, &in);
    }
    if (r->par_applied == (int64_t)n + 1)
      assert_int_equal(hk_sys_param_request(&sys2, hk_sys_find_param(&sys2, r->par_name),
                                            r->par_val), HK_OK);
    assert_int_equal(hk_sys_step2(&sys2), HK_OK);
    for (int j = 1; j < spp; j++) assert_int_equal(hk_sys_step(&sys2), HK_OK);
  }
  assert_int_equal(sys2.st.param_swaps, 1);
  printf("re-simulated %d periods from the log alone: every output bit for bit\n", NPER);
}

static void check_log(void) {
  rec *rr = &REC;
  memset(rr, 0, sizeof *rr);
  for (int k = 0; k < 2 * NPER + 2; k++) rr->in_step[k] = UINT64_MAX;
  lcm_eventlog_t *lg = lcm_eventlog_create(LOG_PATH, "r");
  assert_non_null(lg);
  lcm_eventlog_event_t *ev;
  int n = 0, outs = 0, ins = 0, cmds = 0, params = 0, acks = 0, status = 0;
  int64_t last_out = -1, last_num = -1;
  hilkit_status_t st_last;
  memset(&st_last, 0, sizeof st_last);
  while ((ev = lcm_eventlog_read_next_event(lg)) != NULL) {
    assert_int_equal(ev->eventnum, last_num + 1);
    last_num = ev->eventnum;
    if (n == 0) {
      assert_string_equal(ev->channel, "HK_T_RUN");
      hilkit_run_info_t ri;
      assert_true(hilkit_run_info_t_decode(ev->data, 0, (int)ev->datalen, &ri) > 0);
      assert_string_equal(ri.plant, "servo");
      assert_string_equal(ri.build, HK_SCALAR_NAME);
      assert_string_equal(ri.pace, "lockstep");
      assert_int_equal(ri.n_param, sys.np);
      int ra = hk_sys_find_param(&sys, "motor.R_a");
      assert_string_equal(ri.param_name[ra], "motor.R_a");
      assert_true(ri.param_value[ra] == hk_servo_set_nominal().motor.R_a); /* the value at start */
      assert_int_equal(ri.n_in, 1);
      assert_string_equal(ri.in_name[0], "u_a");
      assert_true(ri.in_value[0] == 0.0); /* the safe value, before any command */
      snprintf(rr->method, sizeof rr->method, "%s", ri.method);
      rr->h = ri.h;
      rr->period = ri.period;
      rr->np = ri.n_param;
      for (int p = 0; p < ri.n_param && p < HK_MAX_PARAMS; p++) {
        snprintf(rr->pname[p], sizeof rr->pname[p], "%s", ri.param_name[p]);
        rr->pval[p] = ri.param_value[p];
      }
      rr->n_in = ri.n_in;
      hilkit_run_info_t_decode_cleanup(&ri);
    } else if (!strcmp(ev->channel, "HK_T_OUTPUTS")) {
      hilkit_outputs_t o;
      assert_true(hk_lcm_decode_outputs(ev->data, (int)ev->datalen, &o) > 0);
      assert_int_equal(o.step, last_out + (last_out < 0 ? 1 : 10));
      last_out = o.step;
      /* what the controller received, bit for bit */
      assert_memory_equal(&o.value[0], &C.theta[outs], sizeof(double));
      if (outs < NPER) memcpy(rr->out[outs], o.value, sizeof(double) * (size_t)o.n);
      rr->n_out = o.n;
      outs++;
    } else if (!strcmp(ev->channel, "HK_T_INPUTS")) {
      hilkit_command_t m;
      assert_true(hk_lcm_decode_command(ev->data, (int)ev->datalen, &m) > 0);
      /* after the initial record, each input takes effect at the step of its outputs */
      if (ins > 0) assert_int_equal(m.step, last_out);
      if (ins < 2 * NPER + 2) {
        rr->in_step[ins] = (uint64_t)m.step;
        rr->in_val[ins] = m.value[0];
      }
      ins++;
    } else if (!strcmp(ev->channel, "HK_T_COMMAND")) {
      cmds++;
    } else if (!strcmp(ev->channel, "HK_T_PARAM")) {
      hilkit_param_request_t q;
      assert_true(hilkit_param_request_t_decode(ev->data, 0, (int)ev->datalen, &q) > 0);
      assert_string_equal(q.name, "motor.R_a");
      assert_true(q.value == 1.2);
      snprintf(rr->par_name, sizeof rr->par_name, "%s", q.name);
      rr->par_val = q.value;
      hilkit_param_request_t_decode_cleanup(&q);
      params++;
    } else if (!strcmp(ev->channel, "HK_T_PARAM_ACK")) {
      hilkit_param_ack_t a;
      assert_true(hilkit_param_ack_t_decode(ev->data, 0, (int)ev->datalen, &a) > 0);
      if (a.status == HILKIT_PARAM_ACK_T_OK) rr->par_applied = a.applied_step;
      hilkit_param_ack_t_decode_cleanup(&a);
      acks++;
    } else if (!strcmp(ev->channel, "HK_T_STATUS")) {
      assert_true(hilkit_status_t_decode(ev->data, 0, (int)ev->datalen, &st_last) > 0);
      status++;
    }
    n++;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(lg);
  printf("log: %d events: %d outputs, %d inputs, %d commands, %d param, %d acks, %d status\n",
         n, outs, ins, cmds, params, acks, status);
  assert_int_equal(outs, NPER);
  assert_int_equal(ins, NPER + 1);
  assert_int_equal(cmds, NPER);
  assert_int_equal(params, 1);
  assert_int_equal(acks, 2); /* OK and out of range: the unknown name never reached the plant */
  assert_true(status >= NPER / 100);
  assert_int_equal(st_last.periods, NPER);
  assert_int_equal(st_last.wd_misses, 0);
  assert_int_equal(st_last.rx_malformed, C.n_short + C.n_foreign + C.n_count);
  assert_int_equal(st_last.rx_out_of_range, C.n_nan + C.n_range);
  resimulate(rr);
}

static void test_lockstep_with_bad_peer(void **state) {
  (void)state;
  memset(&C, 0, sizeof C);
  C.last = -1;
  C.lcm = lcm_create(URL);
  assert_non_null(C.lcm);
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, ctl_main, &C), 0);

  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_STOP),
                   HK_OK);
  static hk_lcm_run_config c;
  hk_lcm_run_config_default(&c);
  c.plant = "servo";
  c.method = "rk4";
  c.px.pace = HK_PX_LOCKSTEP;
  c.px.period = 1e-3;
  c.px.periods = NPER;
  c.px.timeout = 2.0; /* a bound, never reached on a sane machine */
  c.px.lock_memory = 0;
  snprintf(c.port.url, sizeof c.port.url, "%s", URL);
  snprintf(c.port.prefix, sizeof c.port.prefix, "HK_T_");
  c.start_timeout = 10;
  c.log_path = LOG_PATH;
  c.on_start = arm;
  c.on_end = disarm;
#ifdef HK_HEAPWATCH
  unsigned long before = hk_heap_armed_calls;
#endif
  assert_int_equal(hk_lcm_run(&R, &sys, &c), HK_OK);
#ifdef HK_HEAPWATCH
  unsigned long rt_calls = hk_heap_armed_calls - before;
  printf("allocator calls on the real-time thread during the run: %lu (all threads: %lu)\n",
         rt_calls, hk_heap_total_calls);
  assert_int_equal(rt_calls, 0);
#endif
  atomic_store(&C.quit, 1);
  pthread_join(th, NULL);
  lcm_destroy(C.lcm);

  hk_px_status xs = R.ex.st;
  hk_lcm_port_counts pc = hk_lcm_port_get_counts(&R.port);
  printf("periods %llu, cmd_ok %llu, misses %llu, stale %llu; refused: short %llu foreign %llu "
         "count %llu nan %llu range %llu; TET p99 %lld ns\n",
         (unsigned long long)xs.periods, (unsigned long long)xs.cmd_ok,
         (unsigned long long)xs.wd_misses, (unsigned long long)xs.cmd_stale,
         (unsigned long long)pc.short_, (unsigned long long)pc.fingerprint,
         (unsigned long long)pc.count, (unsigned long long)pc.nan, (unsigned long long)pc.range,
         (long long)hk_px_hist_quantile(&R.ex.tet, 0.99));
  assert_int_equal(R.handshake, 1);
  assert_int_equal(xs.periods, NPER);
  assert_int_equal(xs.cmd_ok, NPER);
  assert_int_equal(xs.wd_misses, 0);
  assert_int_equal(C.answered, NPER);
  assert_int_equal(pc.short_, (uint64_t)C.n_short);
  assert_int_equal(pc.fingerprint, (uint64_t)C.n_foreign);
  assert_int_equal(pc.count, (uint64_t)C.n_count);
  assert_int_equal(pc.nan, (uint64_t)C.n_nan);
  assert_int_equal(pc.range, (uint64_t)C.n_range);
  /* the parameter change: acknowledged with the step it took effect, and in force */
  assert_int_equal(C.ack_ok, 1);
  assert_int_equal(C.ack_unknown, 1);
  assert_int_equal(C.ack_range, 1);
  /* requested while step 10*PARAM_AT was waiting; staged at the next period (its first step
   * n = 10*(PARAM_AT+1)), swapped in by step n + 1 */
  assert_int_equal(C.ack_applied, 10 * (PARAM_AT + 1) + 1);
  assert_true(sys.p[hk_sys_find_param(&sys, "motor.R_a")] == 1.2);
  assert_int_equal(sys.st.param_swaps, 1);
  for (int i = 0; i < sys.nx; i++) assert_true(isfinite(hk_to_double(sys.x[i])));
  /* the loop moved the load towards its set point (a PD loop: not a tuning test) */
  printf("theta at the end %.4f rad (set point 1)\n", C.theta[NPER - 1]);
  assert_true(C.theta[NPER - 1] > 0.3);
  check_log();
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_lockstep_with_bad_peer)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
