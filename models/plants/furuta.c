/* furuta.c - the Furuta (rotary inverted) pendulum (book §7.6):
 * the rigs/furuta model (QUBE-Servo-2-like arm and pendulum, motor armature inside) with
 * 2048-count encoders on the arm and the pendulum, started hanging and swinging 0.2 rad with the
 * motor off (--init furuta.th2=0.05 starts it near the upright).
 *
 *   u_a -> furuta -th1-> enc_arm, -th2-> enc_pend
 *
 * Default method rosenbrock2 at h = 1e-3 s, and why: the armature's pole -R_a/L_a = -7.2e3 1/s
 * (h lambda = 7.2 at 1 ms) is beyond RK4's region; rosenbrock2 is L-stable and resolves the
 * pendulum (unstable pole 17.2 1/s upright). Open loop from the upright the pendulum falls: a
 * controller over LCM or CAN balances it (input u_a; outputs the angles, rates, current and
 * encoder angles). Fixed point: the Jacobian entry d(w2')/d(th2) grows as 2 pi w1^2 (J1 + m L1^2)/J1
 * and passes Q15.16 above |w1| = 30 rad/s, which an open-loop fall from the upright reaches (35
 * rad/s): rosenbrock2 then counts saturations (its W matrix is off; the states are not).
 */
#include "plants/plants.h"
#include "rigs/furuta.h"
#include "sensors/encoder.h"


static hk_status build(hk_system *s) {
  hk_encoder_params enc = hk_encoder_nominal;
  enc.CPR = 2048;
  hk_status st = hk_sys_add(s, &hk_furuta_class, "furuta", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_add(s, &hk_encoder_class, "enc_arm", NULL, 0, hk_encoder_pv(&enc));
  if (st == HK_OK) st = hk_sys_add(s, &hk_encoder_class, "enc_pend", NULL, 0, hk_encoder_pv(&enc));
  if (st == HK_OK) st = hk_sys_input(s, "u_a", "furuta.u_a");
  if (st == HK_OK) st = hk_sys_constant(s, "furuta.T_d", 0);
  if (st == HK_OK) st = hk_sys_connect(s, "furuta.th1", "enc_arm.theta");
  if (st == HK_OK) st = hk_sys_connect(s, "furuta.th2", "enc_pend.theta");
  if (st == HK_OK) st = hk_sys_output(s, "th1", "furuta.th1");
  if (st == HK_OK) st = hk_sys_output(s, "th2", "furuta.th2");
  if (st == HK_OK) st = hk_sys_output(s, "w1", "furuta.w1");
  if (st == HK_OK) st = hk_sys_output(s, "w2", "furuta.w2");
  if (st == HK_OK) st = hk_sys_output(s, "i_a", "furuta.i_a");
  if (st == HK_OK) st = hk_sys_output(s, "th1_enc", "enc_arm.theta_q");
  if (st == HK_OK) st = hk_sys_output(s, "th2_enc", "enc_pend.theta_q");
  return st;
}

/* hanging, swinging 0.2 rad: as the rig is found (hilkit run furuta --init furuta.th2=0.05 starts it
 * 0.05 rad from upright, for a balancing controller) */
static void defaults(hk_system *s) { (void)hk_sys_set_initial(s, "furuta.th2", 3.14159265358979323846 - 0.2); }

#define FU_METHODS (HK_ALL_METHODS & ~HK_M(HK_VERLET))

const hk_plant hk_plant_furuta = {
    "furuta",
    "Furuta pendulum (rotary arm, motor armature inside), hanging, swinging 0.2 rad; voltage in, angles "
    "and encoders out (book §7.6)",
    {FU_METHODS, FU_METHODS, FU_METHODS},
    HK_ROSENBROCK2,
    1e-3,
    5.0,
    build,
    defaults,
    NULL};
