/* test_dstate.c - discrete states by name (hk_sys_find_dstate, hk_sys_dstate): the servo's
 * motor revolution counter against the turns integrated here from the motor speed output. */
#include <math.h>
#include <string.h>

#include "hk_test.h"
#include "plants/plants.h"

static hk_system sys;

static void lookup(void **state) {
  (void)state;
  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
  int r = hk_sys_find_dstate(&sys, "motor.theta_m_rev");
  assert_true(r >= 0);
  assert_int_equal(hk_sys_find_dstate(&sys, "motor.nope"), -1);
  assert_int_equal(hk_sys_find_dstate(&sys, "nomodel.theta_m_rev"), -1);
  assert_int_equal(hk_sys_find_dstate(&sys, "theta_m_rev"), -1);
  assert_int_equal(hk_sys_dstate(&sys, r), 0);
  /* another model's counter is another index */
  int l = hk_sys_find_dstate(&sys, "load.theta_rev");
  assert_true(l >= 0 && l != r);
}

/* x' = w: the whole turns the counter holds are the integral of w_m over 2 pi, less the wrapped
 * angle left in the state (in turns, [-0.5, 0.5)) */
static void counter_follows_the_integrated_speed(void **state) {
  (void)state;
  assert_int_equal(hk_plant_setup(&hk_plant_servo, &sys, HK_RK4, 1e-4, NULL, HK_GUARD_STOP), HK_OK);
  hk_plant_servo.defaults(&sys);
  int r = hk_sys_find_dstate(&sys, "motor.theta_m_rev"), th = hk_sys_find_state(&sys, "motor.theta_m");
  int w = hk_sys_find_output(&sys, "w_m");
  assert_true(r >= 0 && th >= 0 && w >= 0);
  hk_sys_update_outputs(&sys);
  double turns = 0, w0 = hk_sys_get_output_si(&sys, w);
  for (int k = 0; k < 10000; k++) {
    assert_int_equal(hk_sys_step(&sys), HK_OK);
    double w1 = hk_sys_get_output_si(&sys, w);
    turns += 0.5 * (w0 + w1) * 1e-4 / 6.283185307179586;
    w0 = w1;
  }
  double frac = hk_to_double(hk_sys_state(&sys, th)); /* turns, wrapped */
  int32_t rev = hk_sys_dstate(&sys, r);
  print_message("after 1 s at 12 V: %d whole turns counted, %.4f turns integrated from w_m, %.4f in the state\n",
                (int)rev, turns, frac);
  assert_true(rev > 10); /* about 230 rad/s: some 35 turns */
  assert_int_equal(rev, (int32_t)lround(turns - frac));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(lookup), cmocka_unit_test(counter_follows_the_integrated_speed)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
