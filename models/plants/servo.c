/* servo.c - the servo plant: a DC motor through a gear and an elastic shaft onto a load with
 * LuGre friction, driven by its armature voltage and read back through an encoder and a noisy
 * current sensor, the way a servo test bench has it.
 *
 *   u_a -> motor (dc_motor) -w_m-> gear (n = 0.1) -w_out-> shaft (two_mass coupling) <-w- load (rigid_shaft)
 *          motor.T_L <-T_in- gear <-T_out- shaft.T -> load.T;  load.w -> friction (lugre) -> load.T_L
 *   load.theta -> encoder (4096 counts/rev, speed over 1 ms);  motor.i_a -> noise (0.01 A, seed 1)
 *
 * Parameters (SI): motor R_a = 1, L_a = 1e-3, K = 0.05, J_m = 1e-4 (the servo4 motor, plants/servo4.h);
 * gear n = 0.1; shaft K_s = 50 N m/rad, D_s = 0.05 (zeta 0.05 on the 100 rad/s shaft mode); load J_L = 1e-2 (n^2 J_L = J_m), B_L = 1e-3;
 * LuGre on the load (a typical servo contact, scaled to the geared load):
 * sigma_0 = 1e3 N m/rad, sigma_1 = 0.01, sigma_2 = 0.01 N m s/rad (passive: sigma_1 <=
 * sigma_2 F_c/(F_s - F_c) = 0.0167, (5.54)), F_c = 0.05, F_s = 0.08 N m, w_s = 0.05 rad/s.
 * At 12 V the load turns at about 23 rad/s.
 *
 * Default method RK4 at h = 1e-4 s, in every build, and why: the LuGre bristle rate
 * sigma_0 |w|/g(w) is about 4.6e5 1/s at 23 rad/s (h lambda = 46), beyond every explicit
 * method's region (RK4: 2.79), and in Q15.16 the continuous bristle derivative is a difference
 * of terms of up to 2.8e5 per-unit/s that fits only while z tracks its steady value. The
 * friction therefore is friction/lugre_step.h: the bristle rate fitted to the step, which is
 * stable for any speed and parameters (one Euler step is the exact solution with the speed
 * frozen; |sigma_0 z| <= F_s kept), and leaves the plant with modes RK4 resolves at 1e-4: the
 * electrical pole R_a/L_a = 1e3 1/s (h lambda = 0.1), the shaft at about 100 rad/s, the
 * pre-sliding ring sqrt(sigma_0/J_L) = 316 rad/s. Measured (tests/plants/test_plants.c): over
 * start, reversal and rest the load speed stays within 6.7e-4 of full scale of the continuous
 * LuGre run with Rosenbrock at h = 1e-5. For the record, the continuous model with RK4 at 1e-4
 * also survives on this plant (double and fixed), but only because Armstrong's g is constant
 * beyond 6 w_s, so the relaxation lands exactly on its fixed point and stays there; any
 * perturbation at speed would grow by |R(-46)| ~ 1.7e5 a step. Rosenbrock2 works on the plant
 * too (double and float).
 */
#include "friction/lugre.h"
#include "friction/lugre_step.h"
#include "mechanics/elastic_shaft.h"
#include "mechanics/gear.h"
#include "mechanics/rigid_shaft.h"
#include "motors/dc_motor.h"
#include "plants/plants.h"
#include "sensors/encoder.h"
#include "sensors/noise.h"

/* the continuous LuGre the tests compare with takes the same parameters as the plant's */
HK_STATIC_ASSERT_(sizeof(hk_lugre_rot_params) == sizeof(hk_lugre_step_rot_params) &&
                      HK_IX(lugre_rot, p, v_s) == HK_IX(lugre_step_rot, p, v_s),
                  "lugre_rot and lugre_step_rot parameter layouts");

hk_servo_set hk_servo_set_nominal(void) {
  hk_servo_set p;
  p.motor = hk_dc_motor_nominal; /* the model's nominal is the servo4 motor (plants/servo4.h) */
  p.gear = hk_gear_nominal;      /* n = 0.1 */
  p.shaft = hk_elastic_shaft_nominal;
  p.shaft.D_s = 0.05;
  p.load = hk_rigid_shaft_nominal;
  p.load.J = 1e-2;
  p.friction = hk_lugre_step_rot_nominal;
  p.friction.sigma_0 = 1e3, p.friction.sigma_1 = 0.01, p.friction.sigma_2 = 0.01;
  p.friction.F_c = 0.05, p.friction.F_s = 0.08, p.friction.v_s = 0.05;
  p.encoder = hk_encoder_nominal; /* 4096 counts, 16 bits, speed over 1 ms */
  p.i_sensor = hk_noise_A_nominal; /* 0.01 A, seed 1 */
  return p;
}

hk_status hk_servo_build(hk_system *s, const hk_model_class *friction) {
  const hk_servo_set p = hk_servo_set_nominal();
  hk_status st = hk_sys_add(s, &hk_dc_motor_class, "motor", NULL, 0, hk_dc_motor_pv(&p.motor));
  if (st == HK_OK) st = hk_sys_add(s, &hk_gear_class, "gear", NULL, 0, hk_gear_pv(&p.gear));
  if (st == HK_OK) st = hk_sys_add(s, &hk_elastic_shaft_class, "shaft", NULL, 0, hk_elastic_shaft_pv(&p.shaft));
  if (st == HK_OK) st = hk_sys_add(s, &hk_rigid_shaft_class, "load", NULL, 0, hk_rigid_shaft_pv(&p.load));
  if (st == HK_OK) st = hk_sys_add(s, friction, "friction", NULL, 0, hk_lugre_step_rot_pv(&p.friction));
  if (st == HK_OK) st = hk_sys_add(s, &hk_encoder_class, "encoder", NULL, 0, hk_encoder_pv(&p.encoder));
  if (st == HK_OK) st = hk_sys_add(s, &hk_noise_A_class, "i_sensor", NULL, 0, hk_noise_A_pv(&p.i_sensor));
  if (st == HK_OK) st = hk_sys_input(s, "u_a", "motor.u_a");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.w_m", "gear.w_in");
  if (st == HK_OK) st = hk_sys_connect(s, "gear.w_out", "shaft.w_a");
  if (st == HK_OK) st = hk_sys_connect(s, "load.w", "shaft.w_b");
  if (st == HK_OK) st = hk_sys_connect(s, "shaft.T", "gear.T_out");
  if (st == HK_OK) st = hk_sys_connect(s, "gear.T_in", "motor.T_L");
  if (st == HK_OK) st = hk_sys_connect(s, "shaft.T", "load.T");
  if (st == HK_OK) st = hk_sys_connect(s, "load.w", "friction.w");
  if (st == HK_OK) st = hk_sys_connect(s, "friction.T", "load.T_L");
  if (st == HK_OK) st = hk_sys_connect(s, "load.theta", "encoder.theta");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.i_a", "i_sensor.y");
  if (st == HK_OK) st = hk_sys_output(s, "theta_enc", "encoder.theta_q");
  if (st == HK_OK) st = hk_sys_output(s, "w_enc", "encoder.w_q");
  if (st == HK_OK) st = hk_sys_output(s, "count", "encoder.count");
  if (st == HK_OK) st = hk_sys_output(s, "i_meas", "i_sensor.y_m");
  if (st == HK_OK) st = hk_sys_output(s, "i_a", "motor.i_a");
  if (st == HK_OK) st = hk_sys_output(s, "w_m", "motor.w_m");
  if (st == HK_OK) st = hk_sys_output(s, "w_L", "load.w");
  if (st == HK_OK) st = hk_sys_output(s, "T_shaft", "shaft.T");
  if (st == HK_OK) st = hk_sys_output(s, "T_f", "friction.T");
  return st;
}

static hk_status build(hk_system *s) { return hk_servo_build(s, &hk_lugre_step_rot_class); }

static void defaults(hk_system *s) { hk_sys_set_input(s, hk_sys_find_input(s, "u_a"), HK_R(12)); }

#define SERVO_FLOAT (HK_ALL_METHODS & ~HK_M(HK_VERLET))
#define SERVO_FIXED (HK_M(HK_EULER) | HK_M(HK_HEUN) | HK_M(HK_MIDPOINT) | HK_M(HK_RK4) | HK_M(HK_DOPRI5))

const hk_plant hk_plant_servo = {
    "servo",
    "DC motor, 10:1 gear, elastic shaft, load with LuGre friction; 12 V in, encoder and current out",
    {SERVO_FLOAT, SERVO_FLOAT, SERVO_FIXED},
    HK_RK4,
    1e-4,
    2.0,
    build,
    defaults,
    NULL};
