/* test_p_posix_noheap.c - no heap while the executive runs: as fast as possible, in real time
 * (with the real-time set-up done before), and in lockstep with commands waiting in the
 * mailbox and a timeout at the end. The executable defines malloc and friends itself
 * (tests/support/hk_heapwatch.c); only the runs are armed. Not built under the sanitizers.
 * Builds: double, float, fixed. */
#include <string.h>

#include "hk_test.h"
#include "hk_plant.h"
#include "hk_posix.h"
#include "plants/plants.h"

#include "hk_heapwatch.h"

static hk_system sys;
static hk_px_exec ex;
static hk_px_mbox cmd, out;

static void publish(void *ctx, const hk_px_msg *m) {
  (void)ctx;
  hk_px_mbox_push(&out, m);
}

static int io(void *ctx, hk_px_exec *e) {
  (void)ctx;
  hk_sys_set_input(e->sys, 0, hk_from_double(e->st.periods % 2 ? 6.0 : 12.0));
  return 0;
}

static void run_armed(hk_px_pace pace, uint64_t periods) {
  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_RESET), HK_OK);
  hk_px_config c;
  hk_px_config_default(&c);
  c.pace = pace;
  c.period = 1e-3;
  c.periods = periods;
  c.io = pace == HK_PX_LOCKSTEP ? NULL : io;
  c.publish = publish;
  c.cmd = &cmd;
  c.timeout = 2e-3;
  c.watchdog = HK_PX_SAFE;
  c.rt_priority = pace == HK_PX_REALTIME ? 10 : 0;
  c.lock_memory = pace == HK_PX_REALTIME;
  hk_px_mbox_init(&cmd);
  hk_px_mbox_init(&out);
  assert_int_equal(hk_px_init(&ex, &sys, &c), HK_OK);
  hk_px_rt_setup(&ex);
  if (pace == HK_PX_LOCKSTEP) {
    /* answers for all but the last period, waiting already */
    hk_px_msg m;
    memset(&m, 0, sizeof m);
    m.n = 1;
    for (uint64_t k = 0; k + 1 < periods; k++) {
      m.step = 10 * k;
      m.v[0] = (double)k;
      assert_int_equal(hk_px_mbox_push(&cmd, &m), 1);
    }
  }
  unsigned long before = hk_heap_armed_calls;
  hk_heap_armed = 1;
  hk_status st = hk_px_run(&ex);
  hk_heap_armed = 0;
  hk_px_rt_release(&ex);
  assert_int_equal(st, HK_OK);
  unsigned long calls = hk_heap_armed_calls - before;
  if (calls) {
    print_error("pace %d: %lu heap calls during the run\n", (int)pace, calls);
    fail();
  }
  assert_int_equal(ex.st.periods, periods);
  if (pace == HK_PX_LOCKSTEP) {
    assert_int_equal(ex.st.cmd_ok, periods - 1);
    assert_int_equal(ex.st.wd_misses, 1);
  }
}

static void test_no_heap_in_the_run(void **state) {
  (void)state;
  run_armed(HK_PX_AFAP, 100);
  run_armed(HK_PX_REALTIME, 20);
  run_armed(HK_PX_LOCKSTEP, HK_PX_MBOX_CAP);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_heap_in_the_run)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
