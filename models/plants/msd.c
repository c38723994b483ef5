/* msd.c - the mass-spring-damper plant (the book's §2.3.4): a first runnable plant. */
#include "plants/plants.h"

#include "mechanics/mass_spring_damper.h"

static hk_status build(hk_system *s) {
  hk_status st = hk_sys_add(s, &hk_msd_class, "msd", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_input(s, "F", "msd.F");
  if (st == HK_OK) st = hk_sys_output(s, "x", "msd.x");
  if (st == HK_OK) st = hk_sys_output(s, "v", "msd.v");
  if (st == HK_OK) st = hk_sys_set_initial(s, "msd.x", 1.0);
  return st;
}

const hk_plant hk_plant_msd = {
    "msd", "mass-spring-damper m = 1 kg, k = 4 N/m, c = 0.4 N s/m from x = 1 m (book §2.3.4)",
    {HK_ALL_METHODS, HK_ALL_METHODS, HK_ALL_METHODS}, HK_RK4, 1e-3, 10.0, build, NULL, NULL};
