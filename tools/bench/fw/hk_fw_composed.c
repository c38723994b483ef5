/* hk_fw_composed.c - servo4 in its compile-time composed form with RK4 for 1000 steps, no
 * printf: the footprint of a plant whose structure is fixed (no system, no name lookups).
 * Exit status: the motor speed in rad/s after 0.1 s, truncated. */
#include "plants/servo4.h"

static hk_servo4 plant;
static hk_integrator integ;

int main(void) {
  hk_msg msg;
  hk_acc X[HK_SERVO4_NX];
  hk_real x[HK_SERVO4_NX];
  if (hk_servo4_init(&plant, 0, 0, 0, &msg) != HK_OK || hk_int_init(&integ, HK_RK4, 1e-4, HK_SERVO4_NX, 0, &msg) != HK_OK)
    return 255;
  for (int q = 0; q < HK_SERVO4_NX; q++) X[q] = hk_acc_of(HK_R(0)), x[q] = HK_R(0);
  for (int i = 0; i < 1000; i++) hk_servo4_rk4(&plant, &integ, HK_ACC_IS_REAL ? (hk_acc *)x : X, x);
  return hk_to_int(hk_mul(plant.motor.a.w_b, x[1])); /* w_m = w_b w* */
}
