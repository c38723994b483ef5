/* induction_drive.c - the induction_drive plant: a squirrel-cage induction motor (induction_motor, stator
 * frame) started direct on line from a rotating 100 V, 50 Hz supply, turning a load inertia with
 * Coulomb, Stribeck and viscous friction (karnopp, exact sticking).
 *
 *   U, f -> supply -> u_a, u_b -> motor (induction_motor_el) -T-> load (karnopp_rot)
 *   load.w -> motor.w_m
 *
 * The motor's electrical part takes the shaft speed as an input, and the shaft with its
 * friction is one model (Karnopp needs the applied torque, not the speed, while stuck);
 * T depends on the motor's states only, so there is no algebraic loop.
 * Parameters: the induction_motor test machine (R_S = 1, R_R = 0.8, L_S = L_R = 0.1, M = 0.095 H,
 * p = 1; bases 100 V, 10 A, 2 pi 50 rad/s); load J = 0.02 kg m^2 (the test machine's J) with
 * T_c = 0.1, T_s = 0.15 N m, w_s = 0.1 rad/s, viscous 1e-3 N m s/rad, Karnopp band 0.1 rad/s
 * (the band rule delta >= h max|T_a +- T_s|/J holds up to 20 N m at h = 1e-4).
 * Default method RK4 at h = 1e-4 s (200 steps per supply period: phase error ~1e-7 rad per
 * cycle), in every build: the fastest mode is the transient stator time constant
 * (about 5.5 ms), far inside RK4's region; the stator-frame states are AC, so an L-stable
 * method buys nothing, and in Q15.16 Rosenbrock's J k1 products do not fit this machine.
 */
#include "friction/karnopp.h"
#include "motors/ac_supply.h"
#include "motors/induction_motor.h"
#include "plants/plants.h"

static hk_status build(hk_system *s) {
  hk_karnopp_rot_params load = hk_karnopp_rot_nominal;
  load.J = 0.02, load.F_c = 0.1, load.F_s = 0.15, load.F_v = 1e-3, load.delta = 0.1;
  hk_status st = hk_sys_add(s, &hk_ac_supply_class, "supply", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_add(s, &hk_induction_motor_el_class, "motor", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_add(s, &hk_karnopp_rot_class, "load", NULL, 0, hk_karnopp_rot_pv(&load));
  if (st == HK_OK) st = hk_sys_input(s, "U", "supply.U");
  if (st == HK_OK) st = hk_sys_input(s, "f", "supply.f");
  if (st == HK_OK) st = hk_sys_connect(s, "supply.u_a", "motor.u_a");
  if (st == HK_OK) st = hk_sys_connect(s, "supply.u_b", "motor.u_b");
  if (st == HK_OK) st = hk_sys_connect(s, "load.w", "motor.w_m");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.T", "load.T_a");
  if (st == HK_OK) st = hk_sys_output(s, "i_a", "motor.i_a");
  if (st == HK_OK) st = hk_sys_output(s, "i_b", "motor.i_b");
  if (st == HK_OK) st = hk_sys_output(s, "T", "motor.T");
  if (st == HK_OK) st = hk_sys_output(s, "lambda_R", "motor.lambda_R");
  if (st == HK_OK) st = hk_sys_output(s, "i_Sd", "motor.i_Sd");
  if (st == HK_OK) st = hk_sys_output(s, "i_Sq", "motor.i_Sq");
  if (st == HK_OK) st = hk_sys_output(s, "w", "load.w");
  if (st == HK_OK) st = hk_sys_output(s, "T_f", "load.T_f");
  return st;
}

static void defaults(hk_system *s) {
  hk_sys_set_input(s, hk_sys_find_input(s, "U"), HK_R(100));
  hk_sys_set_input(s, hk_sys_find_input(s, "f"), HK_R(50));
}

#define DRIVE_FLOAT (HK_ALL_METHODS & ~HK_M(HK_VERLET))
#define DRIVE_FIXED (HK_M(HK_EULER) | HK_M(HK_HEUN) | HK_M(HK_MIDPOINT) | HK_M(HK_RK4) | HK_M(HK_DOPRI5))

const hk_plant hk_plant_induction_drive = {
    "induction_drive",
    "induction motor (book §3.10) started on 100 V 50 Hz, load inertia with Coulomb + viscous friction (§5.2)",
    {DRIVE_FLOAT, DRIVE_FLOAT, DRIVE_FIXED},
    HK_RK4,
    1e-4,
    5.0,
    build,
    defaults,
    NULL};
