/* hk_fw_servo4.c - the smallest program that runs a plant: servo4 (run-time system, RK4) for
 * 1000 steps, no printf; its map file gives the kernel's and the plant's own flash and RAM.
 * Exit status: the motor speed in rad/s after 0.1 s, truncated (a run that went wrong shows). */
#include "hk_plant.h"
#include "plants/servo4.h"

static hk_system sys;

int main(void) {
  if (hk_plant_setup(&hk_plant_servo4, &sys, HK_RK4, 1e-4, 0, HK_GUARD_STOP) != HK_OK) return 255;
  for (int i = 0; i < 1000; i++)
    if (hk_sys_step(&sys) != HK_OK) return 254;
  return hk_to_int(hk_sys_get_output(&sys, hk_sys_find_output(&sys, "w_m")));
}
