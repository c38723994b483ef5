/* plants.h - the built-in plants, found by name. */
#ifndef HK_PLANTS_H
#define HK_PLANTS_H

#include "hk_plant.h"

/* Every built-in plant, hk_plant_<name> (plants.def: the one list; each plant's file says what
 * it is). */
#define HK_PLANT(n) extern const hk_plant hk_plant_##n;
#include "plants/plants.def"
#undef HK_PLANT
/** The valve_motor's nominal parameters (SI), in each model's table order. */
extern const double hk_valve_motor_p_sv[4], hk_valve_motor_p_valve[9], hk_valve_motor_p_motor[10],
    hk_valve_motor_p_fric[6];
/** The cylinder_balance's nominal parameters (SI), in each model's table order. */
extern const double hk_cylinder_balance_p_valve[9], hk_cylinder_balance_p_pipe[5], hk_cylinder_balance_p_bv[12],
    hk_cylinder_balance_p_cyl[14];

/** The servo's nominal parameters (SI), in each model's table order. */
extern const double hk_servo_p_motor[6], hk_servo_p_gear[1], hk_servo_p_shaft[2], hk_servo_p_load[2],
    hk_servo_p_fric[6];
/** Build the servo with the given rotational friction class (its parameters hk_servo_p_fric):
 *  the plant uses friction/lugre_step.h; tests compare it with friction/lugre.h. */
hk_status hk_servo_build(hk_system *s, const hk_model_class *friction);

/** Every built-in plant, NULL-terminated. */
extern const hk_plant *const hk_plants[];

/** Plant by name, or NULL. */
const hk_plant *hk_plant_find(const char *name);

#endif
