/* valve_motor.c - the valve-controlled hydraulic motor (book §4.4): a servo valve
 * stage positions the spool of a critical-centre four-way valve on a 200 bar supply, the valve
 * feeds a rotary motor that turns an inertia load with LuGre friction, read back through an
 * encoder and the two chamber pressures.
 *
 *   u -> sv (servo valve, w_n 628 rad/s, zeta 0.7) -x_v-> valve (valve4, U = 0)
 *   valve.q_1 -> motor.q1, valve.q_2 -> motor.q2, motor.p1 -> valve.p_1, motor.p2 -> valve.p_2
 *   motor.w -> friction (lugre, continuous) -T-> motor.T_L;  motor.theta -> encoder (4096 counts/rev)
 *
 * Parameters (SI): valve b = 20 mm, x_vmax = 0.5 mm, p_s = 200 bar, p_r = 0, the book's oil
 * (q_b = C_d b x_vmax sqrt(p_s/rho) = 53.7 L/min), null leakage C_lk = 1e-13 m^3/(s Pa) per land
 * (the measured null leakage the book asks for). Motor: the book's Figure 4.12 case,
 * D_m = 1e-5 m^3/rad, V1 = V2 = 1e-4 m^3, beta = 1e9 Pa, C_im = 4e-12 m^3/(s Pa), J_t = 0.0125
 * kg m^2 (motor and load lumped: a rigid coupling of two inertias is one inertia),
 * so w_h = 400 rad/s and zeta_h = 0.1 at null (4.101); p_floor = -0.9 bar (about vacuum
 * in gauge pressure: cavitation is not modelled, the clamp is counted and its fluid accounted,
 * hyd_act_util.h). Friction on the load: sigma_0 = 1e4 N m/rad, sigma_1 = 0.02, sigma_2 = 0.02
 * N m s/rad (passive: sigma_1 <= sigma_2 F_c/(F_s - F_c) = 0.04), F_c = 2, F_s = 3 N m,
 * w_s = 0.1 rad/s. At u = 0.2 the motor turns at about 17 rad/s (no-load speed q_L/D_m of
 * (4.32) less the friction's pressure drop).
 *
 * Default method rosenbrock2 (L-stable) at h = 1e-4 s, and why: the load's friction is the
 * continuous LuGre model (friction/lugre.h, not the step-fitted lugre_step.h of the servo plant),
 * whose bristle relaxation rate sigma_0 |w|/g(w) is 1e5 1/s at 20 rad/s (h lambda = 10 at
 * 1e-4): beyond RK4's region (2.79) at any step a 10 kHz real-time loop can afford; rosenbrock2
 * damps it (L-stable) and resolves the rest: the hydraulic resonance w_h = 400 rad/s, the
 * servo valve's 628 rad/s and the pre-sliding ring sqrt(sigma_0/J) = 894 rad/s. The four-way
 * valve's orifices add stiff moments of their own whenever a drop across an open land falls
 * into the laminar band of (4.13) (3 a^(3/2)/sqrt(2e) per unit, e = F_tr/(A_m p_s) = 1e-5).
 * Measured (tests/plants/test_hyd_plants.c, tools/bench/hyd_steps): through start, reversal,
 * stop and full opening, rosenbrock2 at 1e-4 stays within 0.4 % of full scale of RK4 at 1e-5;
 * RK4 at 1e-4 diverges in 0.024 s (the bristle state leaves its range; the guard stops it).
 * Fixed point: those rates are Jacobian entries beyond Q15.16 (32767): the plant cannot run its
 * stiff step in fixed point and declares no fixed-point method (set-up is refused, naming why).
 */
#include "friction/lugre.h"
#include "hydraulics/hyd_motor.h"
#include "hydraulics/servo_valve.h"
#include "hydraulics/valve4.h"
#include "plants/plants.h"
#include "sensors/encoder.h"

hk_valve_motor_set hk_valve_motor_set_nominal(void) {
  hk_valve_motor_set p;
  p.sv = hk_servo_valve_nominal; /* 100 Hz, zeta 0.7 */
  p.valve = hk_valve4_nominal;   /* critical centre, b = 20 mm, x_vmax = 0.5 mm, 200 bar */
  p.valve.C_lk = 1e-13;          /* null leakage per land */
  p.motor = hk_hyd_motor_nominal; /* the Figure 4.12 case: D_m, V1 = V2, beta, C_im, J_t */
  p.motor.p_s = 2e7, p.motor.p_floor = -0.9e5;
  p.friction = hk_lugre_rot_nominal;
  p.friction.sigma_0 = 1e4, p.friction.sigma_1 = 0.02, p.friction.sigma_2 = 0.02;
  p.friction.F_c = 2, p.friction.F_s = 3, p.friction.v_s = 0.1;
  p.encoder = hk_encoder_nominal;
  p.encoder.T_s = 4e-3;
  return p;
}

static hk_status build(hk_system *s) {
  const hk_valve_motor_set p = hk_valve_motor_set_nominal();
  hk_status st = hk_sys_add(s, &hk_servo_valve_class, "sv", NULL, 0, hk_servo_valve_pv(&p.sv));
  if (st == HK_OK) st = hk_sys_add(s, &hk_valve4_class, "valve", NULL, 0, hk_valve4_pv(&p.valve));
  if (st == HK_OK) st = hk_sys_add(s, &hk_hyd_motor_class, "motor", NULL, 0, hk_hyd_motor_pv(&p.motor));
  if (st == HK_OK) st = hk_sys_add(s, &hk_lugre_rot_class, "friction", NULL, 0, hk_lugre_rot_pv(&p.friction));
  if (st == HK_OK) st = hk_sys_add(s, &hk_encoder_class, "encoder", NULL, 0, hk_encoder_pv(&p.encoder));
  if (st == HK_OK) st = hk_sys_input(s, "u", "sv.u");
  if (st == HK_OK) st = hk_sys_connect(s, "sv.x_v", "valve.x_v");
  if (st == HK_OK) st = hk_sys_constant(s, "valve.p_s", 2e7);
  if (st == HK_OK) st = hk_sys_constant(s, "valve.p_r", 0);
  if (st == HK_OK) st = hk_sys_connect(s, "valve.q_1", "motor.q1");
  if (st == HK_OK) st = hk_sys_connect(s, "valve.q_2", "motor.q2");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.p1", "valve.p_1");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.p2", "valve.p_2");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.w", "friction.w");
  if (st == HK_OK) st = hk_sys_connect(s, "friction.T", "motor.T_L");
  if (st == HK_OK) st = hk_sys_connect(s, "motor.theta", "encoder.theta");
  if (st == HK_OK) st = hk_sys_output(s, "theta_enc", "encoder.theta_q");
  if (st == HK_OK) st = hk_sys_output(s, "w_enc", "encoder.w_q");
  if (st == HK_OK) st = hk_sys_output(s, "count", "encoder.count");
  if (st == HK_OK) st = hk_sys_output(s, "p1", "motor.p1");
  if (st == HK_OK) st = hk_sys_output(s, "p2", "motor.p2");
  if (st == HK_OK) st = hk_sys_output(s, "x_v", "sv.x_v");
  if (st == HK_OK) st = hk_sys_output(s, "w", "motor.w");
  if (st == HK_OK) st = hk_sys_output(s, "T", "motor.T");
  if (st == HK_OK) st = hk_sys_output(s, "T_f", "friction.T");
  if (st == HK_OK) st = hk_sys_output(s, "q_1", "valve.q_1");
  return st;
}

/* both chambers start at half supply (the critical-centre null of (4.28) with p_L = 0) */
static void defaults(hk_system *s) {
  (void)hk_sys_set_initial(s, "motor.p1", 1e7);
  (void)hk_sys_set_initial(s, "motor.p2", 1e7);
  hk_sys_set_input(s, hk_sys_find_input(s, "u"), HK_R(0.2));
}

#define VM_FLOAT (HK_ALL_METHODS & ~HK_M(HK_VERLET))

const hk_plant hk_plant_valve_motor = {
    "valve_motor",
    "servo valve, critical-centre four-way valve at 200 bar, hydraulic motor, inertia with LuGre friction; "
    "spool command in, encoder and pressures out (book §4.4)",
    {VM_FLOAT, VM_FLOAT, 0},
    HK_ROSENBROCK2,
    1e-4,
    2.0,
    build,
    defaults,
    "rosenbrock2's Jacobian (LuGre bristle rate, laminar orifices: 1e5 1/s) exceeds Q15.16"};
