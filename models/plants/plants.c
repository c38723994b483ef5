/* plants.c - the list of built-in plants. */
#include "plants/plants.h"

#include <string.h>


const hk_plant *const hk_plants[] = {
#define HK_PLANT(n) &hk_plant_##n,
#include "plants/plants.def"
#undef HK_PLANT
    NULL};

const hk_plant *hk_plant_find(const char *name) {
  for (int i = 0; hk_plants[i]; i++)
    if (strcmp(hk_plants[i]->name, name) == 0) return hk_plants[i];
  return NULL;
}
