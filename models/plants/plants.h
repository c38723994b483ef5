/* plants.h - the built-in plants, found by name. */
#ifndef HK_PLANTS_H
#define HK_PLANTS_H

#include "hk_plant.h"

/** The mass-spring-damper plant. */
extern const hk_plant hk_plant_msd;

/** The servo plant: DC motor, gear, elastic shaft, load with LuGre friction, encoder. */
extern const hk_plant hk_plant_servo;
/** The induction drive: induction motor on a 50 Hz supply, load with Karnopp friction. */
extern const hk_plant hk_plant_induction_drive;

/** The valve-controlled hydraulic motor: servo valve, four-way valve, motor, inertia with LuGre. */
extern const hk_plant hk_plant_valve_motor;
/** The crane circuit: single-rod cylinder holding a load through a balance valve. */
extern const hk_plant hk_plant_cylinder_balance;
/** The inverted pendulum on a cart driven by a DC motor. */
extern const hk_plant hk_plant_cart_pendulum;
/** The Furuta pendulum. */
extern const hk_plant hk_plant_furuta;
/** The satellite in a circular orbit with the gravity-gradient torque. */
extern const hk_plant hk_plant_satellite;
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
