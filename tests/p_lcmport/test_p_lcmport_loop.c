/* test_p_lcmport_loop.c - the servo plant in lockstep (ports/posix) closing its loop through
 * the LCM port on memq://, with an in-process controller: a subscriber on the port's own lcm_t
 * (hk_lcm_port_call) that answers every outputs_t with a command_t naming its step.
 * The executive's publish callback pushes the step-tagged outputs into the port's out mailbox,
 * the port's cmd mailbox is the executive's command mailbox. Checks: every period answered
 * (cmd_ok = periods, no watchdog miss), the outputs published in step order; with one answer
 * withheld, exactly one lockstep miss and the run goes on. The lockstep timeout (1 s) is a
 * bound, never a speed assertion. Builds: double, float, fixed. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <math.h>
#include <string.h>

#include "hk_lcm_port.h"
#include "hk_plant.h"
#include "hk_test.h"
#include "plants/plants.h"

#define NPER 40

static hk_lcm_port P;
static hk_px_mbox CMD, OUT;
static hk_system sys;
static hk_px_exec ex;

typedef struct ctl {
  lcm_t *lcm;          /* the port's, for publishing from the handler (I/O thread) */
  lcm_subscription_t *sub;
  int64_t drop;        /* the step not answered, -1: none */
  _Atomic int seen, bad;
  int64_t last;
  uint8_t buf[HK_LCM_COMMAND_SIZE];
} ctl;
static ctl C;

/* the controller: a voltage from the first output (deterministic, within +-6 V) */
static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  ctl *c = (ctl *)u;
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) < 0 || o.step <= c->last) {
    c->bad++;
    return;
  }
  c->last = o.step;
  c->seen++;
  if (o.step == c->drop) return;
  hilkit_command_t m;
  memset(&m, 0, sizeof m);
  m.step = o.step;
  m.n = 1;
  double u_v = 6.0 - 2.0 * o.value[0];
  m.value[0] = u_v > 6.0 ? 6.0 : (u_v < -6.0 ? -6.0 : u_v);
  int len = hilkit_command_t_encode(c->buf, 0, (int)sizeof c->buf, &m);
  if (len < 0 || lcm_publish(c->lcm, "L_COMMAND", c->buf, (unsigned)len))
    c->bad++;
}

static void sub_fn(void *ctx, lcm_t *lcm) {
  ctl *c = (ctl *)ctx;
  c->lcm = lcm;
  c->sub = lcm_subscribe(lcm, "L_OUTPUTS", on_out, c);
}

static void unsub_fn(void *ctx, lcm_t *lcm) { lcm_unsubscribe(lcm, ((ctl *)ctx)->sub); }

/* the executive's publish: step-tagged outputs to the port (never blocks; full: dropped) */
static void to_port(void *ctx, const hk_px_msg *out) {
  (void)ctx;
  hk_px_msg m = *out;
  m.flags = HK_LCM_OUT_OUTPUTS;
  hk_px_mbox_push(&OUT, &m);
}

static void run(int64_t drop, hk_px_status *st) {
  hk_px_mbox_init(&CMD);
  hk_px_mbox_init(&OUT);
  hk_lcm_port_config pc;
  hk_lcm_port_config_default(&pc);
  snprintf(pc.url, sizeof pc.url, "memq://");
  snprintf(pc.prefix, sizeof pc.prefix, "L_");
  pc.n_in = 1;
  pc.in_min[0] = -24;
  pc.in_max[0] = 24;
  pc.h = 1e-4;
  pc.cmd = &CMD;
  pc.out = &OUT;
  assert_int_equal(hk_lcm_port_start(&P, &pc), HK_OK);
  memset(&C, 0, sizeof C);
  C.drop = drop;
  C.last = -1;
  assert_int_equal(hk_lcm_port_call(&P, sub_fn, &C, 5000), HK_OK);

  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_RESET),
                   HK_OK);
  hk_plant_servo.defaults(&sys);
  assert_int_equal(sys.n_ext_in, 1);
  hk_px_config c;
  hk_px_config_default(&c);
  c.pace = HK_PX_LOCKSTEP;
  c.period = 1e-3;
  c.periods = NPER;
  c.timeout = 1.0;
  c.watchdog = HK_PX_SAFE;
  c.safe[0] = 0;
  c.publish = to_port;
  c.cmd = &CMD;
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  assert_int_equal(hk_px_run(&ex), HK_OK);
  *st = hk_px_get_status(&ex);
  /* the last outputs may still be on their way to the controller: bounded wait */
  for (int w = 0; w < 5000 && C.seen < NPER; w++) {
    struct timespec ts = {0, 1000000L};
    nanosleep(&ts, NULL);
  }
  assert_int_equal(hk_lcm_port_call(&P, unsub_fn, &C, 5000), HK_OK);
  hk_lcm_port_counts pcnt = hk_lcm_port_get_counts(&P);
  hk_lcm_port_stop(&P);
  assert_int_equal(C.seen, NPER);
  assert_int_equal(C.bad, 0);
  assert_int_equal(C.last, 10 * (NPER - 1));
  assert_int_equal(pcnt.tx_outputs, NPER);
  assert_int_equal(pcnt.cmd_ok, NPER - (drop >= 0 ? 1 : 0));
  assert_int_equal(pcnt.short_ + pcnt.fingerprint + pcnt.count + pcnt.length + pcnt.nan +
                       pcnt.range + pcnt.dropped,
                   0);
  for (int i = 0; i < HK_MAX_STATES && i < (int)sys.nx; i++)
    assert_true(isfinite(hk_to_double(sys.x[i])));
}

static void test_loop_closed(void **state) {
  (void)state;
  hk_px_status st;
  run(-1, &st);
  assert_int_equal(st.periods, NPER);
  assert_int_equal(st.cmd_ok, NPER);
  assert_int_equal(st.wd_misses, 0);
  assert_int_equal(st.cmd_stale, 0);
}

static void test_loop_one_dropped(void **state) {
  (void)state;
  hk_px_status st;
  run(10 * 15, &st); /* the answer to period 15 is withheld */
  assert_int_equal(st.periods, NPER);
  assert_int_equal(st.cmd_ok, NPER - 1);
  assert_int_equal(st.wd_misses, 1);
  assert_int_equal(st.cmd_stale, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_loop_closed),
      cmocka_unit_test(test_loop_one_dropped),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
