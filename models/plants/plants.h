/* plants.h - the built-in plants, found by name. */
#ifndef HK_PLANTS_H
#define HK_PLANTS_H

#include "friction/lugre.h"
#include "friction/lugre_step.h"
#include "hk_plant.h"
#include "hydraulics/balance_valve.h"
#include "hydraulics/chamber.h"
#include "hydraulics/cylinder.h"
#include "hydraulics/hyd_motor.h"
#include "hydraulics/servo_valve.h"
#include "hydraulics/valve4.h"
#include "mechanics/elastic_shaft.h"
#include "mechanics/gear.h"
#include "mechanics/rigid_shaft.h"
#include "motors/dc_motor.h"
#include "sensors/encoder.h"
#include "sensors/noise.h"

/* Every built-in plant, hk_plant_<name> (plants.def: the one list; each plant's file says what
 * it is). */
#define HK_PLANT(n) extern const hk_plant hk_plant_##n;
#include "plants/plants.def"
#undef HK_PLANT
/* ---- plants' parameter sets (SI), for tests that check them against closed forms ------- */
/* Each is its models' nominal parameters with the plant's changes named (hk_model.h). */

/** The valve_motor's parameters, per model instance. */
typedef struct hk_valve_motor_set {
  hk_servo_valve_params sv;
  hk_valve4_params valve;
  hk_hyd_motor_params motor;
  hk_lugre_rot_params friction;
  hk_encoder_params encoder;
} hk_valve_motor_set;
/** The valve_motor's parameters as its build uses them. */
hk_valve_motor_set hk_valve_motor_set_nominal(void);

/** The cylinder_balance's parameters, per model instance. */
typedef struct hk_cylinder_balance_set {
  hk_servo_valve_params sv;
  hk_valve4_params valve;
  hk_chamber_params pipe_a;
  hk_balance_valve_params bv;
  hk_cylinder_params cyl;
} hk_cylinder_balance_set;
/** The cylinder_balance's parameters as its build uses them. */
hk_cylinder_balance_set hk_cylinder_balance_set_nominal(void);

/** The servo's parameters, per model instance. */
typedef struct hk_servo_set {
  hk_dc_motor_params motor;
  hk_gear_params gear;
  hk_elastic_shaft_params shaft;
  hk_rigid_shaft_params load;
  hk_lugre_step_rot_params friction;
  hk_encoder_params encoder;
  hk_noise_A_params i_sensor;
} hk_servo_set;
/** The servo's parameters as its build uses them. */
hk_servo_set hk_servo_set_nominal(void);
/** Build the servo with the given rotational friction class (lugre_step_rot's parameters, whose
 *  layout lugre_rot shares): the plant uses friction/lugre_step.h; tests compare it with
 *  friction/lugre.h. */
hk_status hk_servo_build(hk_system *s, const hk_model_class *friction);

/** Every built-in plant, NULL-terminated. */
extern const hk_plant *const hk_plants[];

/** Plant by name, or NULL. */
const hk_plant *hk_plant_find(const char *name);

#endif
