/* plants.h - the built-in plants, found by name. */
#ifndef HK_PLANTS_H
#define HK_PLANTS_H

#include "hk_plant.h"

/** The mass-spring-damper plant. */
extern const hk_plant hk_plant_msd;

/** Every built-in plant, NULL-terminated. */
extern const hk_plant *const hk_plants[];

/** Plant by name, or NULL. */
const hk_plant *hk_plant_find(const char *name);

#endif
