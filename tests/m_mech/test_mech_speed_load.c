/* test_mech_speed_load.c - speed_load (book §3.2.6): the torque law against its closed form,
 * odd symmetry, and a DC motor driving a fan-like load to the steady speed of the quadratic
 *   K (u - K w)/R = k_1 w + k_2 w |w|   (i = (u - K w)/R at rest of di/dt, K i = T_L at rest of dw/dt),
 * whose positive root is w = (-(k_1 + K^2/R) + sqrt((k_1 + K^2/R)^2 + 4 k_2 K u/R)) / (2 k_2). */
#include <math.h>

#include "hk_mtest.h"
#include "mechanics/speed_load.h"
#include "motors/dc_motor.h"

static void torque_law(void **state) {
  (void)state;
  hk_speed_load m;
  hk_msg msg;
  hk_speed_load_params p = hk_speed_load_nominal;
  p.k_1 = 0.01, p.k_2 = 2e-3;
  assert_int_equal(hk_speed_load_class.init(&m, hk_speed_load_pv(&p), &msg), HK_OK);
  const double ws[] = {-40, -3.5, -0.25, 0, 0.25, 3.5, 40};
  for (size_t i = 0; i < sizeof ws / sizeof ws[0]; i++) {
    hk_real u = hk_from_double(ws[i]), y, y_neg, un = hk_from_double(-ws[i]);
    hk_speed_load_y(&m, NULL, NULL, &u, &y);
    hk_speed_load_y(&m, NULL, NULL, &un, &y_neg);
    double want = p.k_1 * ws[i] + p.k_2 * ws[i] * fabs(ws[i]);
    hk_assert_close(hk_to_double(y), want, fabs(want) * HK_TOL(1e-15, 1e-6, 2e-3) + HK_TOL(0, 0, 5e-5));
    /* odd: the load brakes in both directions */
    assert_true(hk_eq(y, hk_neg(y_neg)));
  }
  hk_mt_check_params(&hk_speed_load_class);
}

static double fan_run(double u_a, double k1, double k2) {
  static hk_system s;
  hk_dc_motor_params pm = hk_dc_motor_nominal;
  hk_speed_load_params pl = hk_speed_load_nominal;
  pl.k_1 = k1, pl.k_2 = k2;
  hk_sys_clear(&s);
  assert_int_equal(hk_sys_add(&s, &hk_dc_motor_class, "motor", NULL, 0, hk_dc_motor_pv(&pm)), HK_OK);
  assert_int_equal(hk_sys_add(&s, &hk_speed_load_class, "fan", NULL, 0, hk_speed_load_pv(&pl)), HK_OK);
  assert_int_equal(hk_sys_input(&s, "u_a", "motor.u_a"), HK_OK);
  assert_int_equal(hk_sys_connect(&s, "motor.w_m", "fan.w"), HK_OK);
  assert_int_equal(hk_sys_connect(&s, "fan.T_L", "motor.T_L"), HK_OK);
  assert_int_equal(hk_sys_output(&s, "w_m", "motor.w_m"), HK_OK);
  assert_int_equal(hk_sys_finalize(&s, HK_RK4, 1e-4, 0, NULL, HK_GUARD_STOP), HK_OK);
  hk_sys_set_input(&s, 0, hk_from_double(u_a));
  for (int k = 0; k < 10000; k++) assert_int_equal(hk_sys_step(&s), HK_OK); /* 1 s: 25 T_m */
  hk_sys_update_outputs(&s);
  assert_int_equal(s.st.saturations, 0);
  return hk_sys_get_output_si(&s, 0);
}

static void motor_on_a_fan(void **state) {
  (void)state;
  const hk_dc_motor_params pm = hk_dc_motor_nominal;
  const double k1 = 1e-3, k2 = 2e-5, u = 12;
  double b = k1 + pm.K * pm.K / pm.R_a, c = pm.K * u / pm.R_a;
  double w = (-b + sqrt(b * b + 4 * k2 * c)) / (2 * k2);
  double up = fan_run(u, k1, k2), down = fan_run(-u, k1, k2);
  print_message("motor on a fan: w = %.9f rad/s (closed form %.9f), reversed %.9f\n", up, w, down);
  hk_assert_close(up, w, w * HK_TOL(1e-9, 1e-5, 2e-3));
  hk_assert_close(down, -w, w * HK_TOL(1e-9, 1e-5, 2e-3));
  /* the linear load alone: K (u - K w)/R = k_1 w */
  double w_lin = fan_run(u, k1, 0), w_lin_want = c / b;
  hk_assert_close(w_lin, w_lin_want, w_lin_want * HK_TOL(1e-9, 1e-5, 2e-3));
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(torque_law), cmocka_unit_test(motor_on_a_fan)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
