/* cylinder_balance.c - a vertical single-rod cylinder holding a hanging load through a balance
 * (counterbalance) valve, controlled by a four-way valve: the crane circuit of the book's §4.7.3
 * (balance_valve + cylinder with valve4, chamber), (4.333)-(4.339) with the consistent signs of
 * the erratum to (4.336).
 *
 *   u -> sv (servo valve) -x_v-> valve (valve4, U = 0) on 200 bar supply, return at 0
 *   valve port A -> pipe_a (chamber V_A, (4.335)) -> bv (balance_valve: inlet p_1 = cylinder chamber 1,
 *   outlet p_2 = pipe A, pilot p_p = chamber 2) -> cyl chamber 1;  valve port B -> chamber 2
 *   (pipe B lumped into V20, (4.338));  F_L = m g on the rod (x positive upward).
 *   pipe_a.q_in = valve.q_1, pipe_a.q_out = bv.q_21 = cyl.q1 (the flow into chamber 1),
 *   cyl.q2 = valve.q_2 (out of chamber 2).
 *
 * Parameters (SI) [illustrative, a small crane joint]: cylinder bore A_p = 2e-3 m^2 (50 mm),
 * rod A_r = 1e-3 m^2, stroke L = 0.5 m (x = 0 mid-stroke), V10 = 5.1e-4 and V20 = 2.7e-4 m^3 at
 * mid-stroke (1e-5 m^3 dead volume each, pipe B's 1e-5 m^3 in V20), beta = 1e9 Pa, no leakage,
 * m = 500 kg, B = 5000 N s/m, stops k_s = 1e7 N/m, c_s = 5e6 N s/m^2; F_L = m g = 4905 N, so the
 * load holds at p_1 = F_L/A_1 = 24.5 bar with p_2 = 0. Pipe A: V_A = 1e-5 m^3. Control valve:
 * b = 10 mm, x_vmax = 0.5 mm (q_b = 26.8 L/min at 200 bar), null leakage C_lk = 1e-13 per land.
 * Balance valve: spring area A = 2e-4 m^2, pilot A_p = 5e-5 m^2 (R = 1/3), cracking p_0 = 50 bar
 * (F_0 = 750 N), fully open 10 bar above (K = 3e5 N/m, x_vmax = 0.5 mm), b = 5 mm, check path
 * A_c = 1e-5 m^2. It holds while p_1 <= p_0 + (R + 1) p_A - R p_2: with the control valve closed
 * the load stays (no creep: no leakage path), lowering needs R p_2 >= p_1 - p_0 - (R + 1) p_A,
 * about 46 bar on chamber 2, and the spool meters the descent (no runaway of an overrunning
 * load). Pressure floor -0.9 bar everywhere (cavitation is not modelled: clamp, count, account).
 * Starts holding at mid-stroke; default input u = 0.3 (lifting at about 0.09 m/s).
 *
 * Default method rosenbrock2 (L-stable) at h = 1e-4 s, and why: pipe A is a small volume between
 * two restrictions (the balance_valve hazard: V_A is a stiff node). While the load is lifted slowly, the
 * flow through the check path A_c is small, its drop lies inside the laminar band of (4.13)
 * (about 2 bar wide here) and the node's pole beta K/V_A is near 1e5 1/s (h lambda = 10 at
 * 1e-4). RK4 at 1e-4 is unstable there: the pipe pressure flips up and down by 3 bar from step
 * to step for thousands of steps, held in bounds only because the conductance falls outside the
 * band; rosenbrock2 is smooth and within 0.02 % of full scale of RK4 at 1e-5 over the scenario
 * of tests/plants/test_hyd_plants.c (table of steps: tools/bench/hyd_steps). The static
 * balance-valve law also closes a fast loop through the pressures it meters, and its clamps
 * and path switch are kinks that no fixed-step method crosses exactly: above 1e-4 both methods
 * lose the valve's closing transient (x_bv, p_A) by tens of per cent.
 * Fixed point: those Jacobian entries and the cylinder's force scale A_1 p_s = 4e4 N exceed
 * Q15.16: no fixed-point method is declared and set-up is refused, naming why.
 */
#include "hydraulics/balance_valve.h"
#include "hydraulics/chamber.h"
#include "hydraulics/cylinder.h"
#include "hydraulics/servo_valve.h"
#include "hydraulics/valve4.h"
#include "plants/plants.h"

/** Gravity [m/s^2] and the load [kg]. */
#define CB_G 9.81
#define CB_M 500.0

hk_cylinder_balance_set hk_cylinder_balance_set_nominal(void) {
  hk_cylinder_balance_set p;
  p.sv = hk_servo_valve_nominal;
  p.valve = hk_valve4_nominal;
  p.valve.b = 0.01, p.valve.C_lk = 1e-13;
  p.pipe_a = hk_chamber_nominal; /* V_A = 1e-5 m^3 */
  p.pipe_a.beta = 1e9, p.pipe_a.p_s = 2e7, p.pipe_a.p_floor = -0.9e5, p.pipe_a.rho = HK_HYD_RHO;
  p.bv = hk_balance_valve_nominal;
  p.bv.F_0 = 750, p.bv.b = 0.005;
  p.cyl = hk_cylinder_nominal;
  p.cyl.L = 0.5, p.cyl.V10 = 5.1e-4, p.cyl.V20 = 2.7e-4, p.cyl.m = CB_M, p.cyl.B = 5000;
  p.cyl.p_s = 2e7, p.cyl.p_floor = -0.9e5;
  return p;
}

static hk_status build(hk_system *s) {
  const hk_cylinder_balance_set p = hk_cylinder_balance_set_nominal();
  hk_status st = hk_sys_add(s, &hk_servo_valve_class, "sv", NULL, 0, hk_servo_valve_pv(&p.sv));
  if (st == HK_OK) st = hk_sys_add(s, &hk_valve4_class, "valve", NULL, 0, hk_valve4_pv(&p.valve));
  if (st == HK_OK) st = hk_sys_add(s, &hk_chamber_class, "pipe_a", NULL, 0, hk_chamber_pv(&p.pipe_a));
  if (st == HK_OK) st = hk_sys_add(s, &hk_balance_valve_class, "bv", NULL, 0, hk_balance_valve_pv(&p.bv));
  if (st == HK_OK) st = hk_sys_add(s, &hk_cylinder_class, "cyl", NULL, 0, hk_cylinder_pv(&p.cyl));
  if (st == HK_OK) st = hk_sys_input(s, "u", "sv.u");
  if (st == HK_OK) st = hk_sys_connect(s, "sv.x_v", "valve.x_v");
  if (st == HK_OK) st = hk_sys_constant(s, "valve.p_s", 2e7);
  if (st == HK_OK) st = hk_sys_constant(s, "valve.p_r", 0);
  if (st == HK_OK) st = hk_sys_connect(s, "pipe_a.p", "valve.p_1");
  if (st == HK_OK) st = hk_sys_connect(s, "cyl.p2", "valve.p_2");
  if (st == HK_OK) st = hk_sys_connect(s, "valve.q_1", "pipe_a.q_in");
  if (st == HK_OK) st = hk_sys_connect(s, "bv.q_21", "pipe_a.q_out");
  if (st == HK_OK) st = hk_sys_connect(s, "cyl.p1", "bv.p_1");
  if (st == HK_OK) st = hk_sys_connect(s, "pipe_a.p", "bv.p_2");
  if (st == HK_OK) st = hk_sys_connect(s, "cyl.p2", "bv.p_p");
  if (st == HK_OK) st = hk_sys_connect(s, "bv.q_21", "cyl.q1");
  if (st == HK_OK) st = hk_sys_connect(s, "valve.q_2", "cyl.q2");
  if (st == HK_OK) st = hk_sys_constant(s, "cyl.F_L", CB_M * CB_G);
  if (st == HK_OK) st = hk_sys_output(s, "x", "cyl.x");
  if (st == HK_OK) st = hk_sys_output(s, "v", "cyl.v");
  if (st == HK_OK) st = hk_sys_output(s, "p1", "cyl.p1");
  if (st == HK_OK) st = hk_sys_output(s, "p2", "cyl.p2");
  if (st == HK_OK) st = hk_sys_output(s, "p_a", "pipe_a.p");
  if (st == HK_OK) st = hk_sys_output(s, "x_bv", "bv.x_v");
  if (st == HK_OK) st = hk_sys_output(s, "x_v", "sv.x_v");
  if (st == HK_OK) st = hk_sys_output(s, "q_1", "bv.q_21");
  if (st == HK_OK) st = hk_sys_output(s, "F", "cyl.F");
  return st;
}

/* holding at mid-stroke: A_1 p_1 = F_L with p_2 = p_A = 0 */
static void defaults(hk_system *s) {
  (void)hk_sys_set_initial(s, "cyl.p1", CB_M * CB_G / 2e-3);
  (void)hk_sys_set_initial(s, "cyl.p2", 0);
  (void)hk_sys_set_initial(s, "pipe_a.p", 0);
  hk_sys_set_input(s, hk_sys_find_input(s, "u"), HK_R(0.3));
}

#define CB_FLOAT (HK_ALL_METHODS & ~HK_M(HK_VERLET))

const hk_plant hk_plant_cylinder_balance = {
    "cylinder_balance",
    "vertical single-rod cylinder holding 500 kg through a balance valve, four-way valve at 200 bar; "
    "spool command in, position and pressures out (book §4.7.3)",
    {CB_FLOAT, CB_FLOAT, 0},
    HK_ROSENBROCK2,
    1e-4,
    2.0,
    build,
    defaults,
    "rosenbrock2's Jacobian (pipe A, laminar check path: 1e5 1/s) and A_1 p_s = 4e4 N exceed Q15.16"};
