/* plants.c - the list of built-in plants. */
#include "plants/plants.h"

#include <string.h>

#include "plants/servo4.h"

const hk_plant *const hk_plants[] = {&hk_plant_servo,  &hk_plant_induction_drive, &hk_plant_msd,
                                     &hk_plant_servo4, &hk_plant_servo4_stiff,     &hk_plant_valve_motor,
                                     &hk_plant_cylinder_balance, &hk_plant_satellite, &hk_plant_furuta,
                                     &hk_plant_cart_pendulum, NULL};

const hk_plant *hk_plant_find(const char *name) {
  for (int i = 0; hk_plants[i]; i++)
    if (strcmp(hk_plants[i]->name, name) == 0) return hk_plants[i];
  return NULL;
}
