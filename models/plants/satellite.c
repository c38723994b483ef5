/* satellite.c - a satellite in a circular low Earth orbit with the gravity-gradient torque (book
 * §8.9.4-8.9.5): the attitude/satellite_gg model with
 * J = diag(10, 12, 8) kg m^2 (Jy > Jx > Jz: the Lagrange region, gravity-gradient stable), orbit
 * rate w0 = 1.1e-3 rad/s (R_c = 7578 km, a 95-minute orbit), started 0.1, 0.2, 0.1 rad in roll,
 * pitch and yaw from the orbit frame with the orbit's rate: it librates (pitch period 2 pi/(w0
 * sqrt(3 (Jx - Jz)/Jy)) = 4.4e3 s). Inputs tau1..3 [N m] (a control torque, body axes);
 * outputs the attitude quaternion, the body rates a gyro reads and roll-pitch-yaw.
 *
 * Default method RK4 at h = 0.5 s (non-stiff: every rate is a few w0; the model's guide is
 * h <= 0.05/(w0 |W|max) = 4.5 s); a live run does I/O every step (2 Hz, an attitude loop's rate).
 * Not shorter, for the float build: the floating builds add each step's increment h q' to q
 * itself, and near |q| = 1 a float ulp is 6e-8; at h = 0.1 s the increments (~3e-6) lose 2e-4
 * of full scale over 3000 s against double, at 0.5 s 1e-5 (tests/plants). Fixed point: the derivatives
 * scale with w0 and Q15.16 resolves 1.5e-5 absolute, so satellite_gg refuses w0 below 0.2 rad/s
 * there; the plant declares no fixed-point method.
 */
#include "attitude/satellite_gg.h"
#include "plants/plants.h"

static hk_status build(hk_system *s) {
  hk_status st = hk_sys_add(s, &hk_satellite_gg_class, "sat", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_input(s, "tau1", "sat.tau1");
  if (st == HK_OK) st = hk_sys_input(s, "tau2", "sat.tau2");
  if (st == HK_OK) st = hk_sys_input(s, "tau3", "sat.tau3");
  static const char *const ys[] = {"q0", "q1", "q2", "q3", "w1", "w2", "w3", "roll", "pitch", "yaw"};
  static const char *const from[] = {"sat.q0", "sat.q1", "sat.q2", "sat.q3",   "sat.w1",
                                      "sat.w2", "sat.w3", "sat.roll", "sat.pitch", "sat.yaw"};
  for (int i = 0; i < 10 && st == HK_OK; i++) st = hk_sys_output(s, ys[i], from[i]);
  return st;
}

/* q = qz(0.1) qy(0.2) qx(0.1) (roll, pitch, yaw of R = Rz Ry Rx) */
static void defaults(hk_system *s) {
  static const char *const qn[4] = {"sat.q0", "sat.q1", "sat.q2", "sat.q3"};
  static const double q[4] = {0.9927681027239722, 0.044683977159075718, 0.10206947920088187, 0.044683977159075718};
  for (int i = 0; i < 4; i++) (void)hk_sys_set_initial(s, qn[i], q[i]);
}

#define SAT_METHODS (HK_ALL_METHODS & ~HK_M(HK_VERLET))

const hk_plant hk_plant_satellite = {
    "satellite",
    "satellite in a circular LEO orbit with the gravity-gradient torque, librating from 0.1/0.2/0.1 rad; "
    "control torque in, quaternion, gyro rates and roll-pitch-yaw out (book §8.9)",
    {SAT_METHODS, SAT_METHODS, 0},
    HK_RK4,
    0.5,
    6000.0,
    build,
    defaults,
    "the LEO orbit rate w0 = 1.1e-3 rad/s is below what Q15.16 resolves (satellite_gg refuses w0 < 0.2 rad/s)"};
