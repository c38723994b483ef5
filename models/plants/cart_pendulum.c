/* cart_pendulum.c - the inverted pendulum on a cart driven by a DC motor (book §7.5.1):
 * the rigs/cart_pendulum model with a 4096-count encoder on the pendulum,
 * started hanging and swinging 0.2 rad with the motor off, as the rig is found (--init
 * cart.th=0.05 starts it near the upright, for a balancing controller).
 *
 *   u_a -> cart (Quanser-IP02-like cart, 0.23 kg at 0.33 m, motor armature inside) -th-> enc
 *
 * Default method rosenbrock2 at h = 1e-3 s, and why: the armature's pole -R_a/L_a = -1.44e4 1/s
 * is beyond RK4 at any step a 1 kHz loop affords (h lambda = 14); rosenbrock2 is L-stable and
 * resolves the mechanics (the upright's unstable pole 5.6 1/s, the cart's 10 Hz band).
 * Open loop the pendulum falls (unstable pole 5.63 1/s with the motor): a controller over LCM or
 * CAN balances it (inputs u_a; outputs x, th, v, w, i_a and the encoder's th_enc, count).
 */
#include "plants/plants.h"
#include "rigs/cart_pendulum.h"
#include "sensors/encoder.h"


static hk_status build(hk_system *s) {
  hk_status st = hk_sys_add(s, &hk_cart_pendulum_class, "cart", NULL, 0, NULL);
  if (st == HK_OK) st = hk_sys_add(s, &hk_encoder_class, "enc", NULL, 0, hk_encoder_pv(&hk_encoder_nominal));
  if (st == HK_OK) st = hk_sys_input(s, "u_a", "cart.u_a");
  if (st == HK_OK) st = hk_sys_constant(s, "cart.F_d", 0);
  if (st == HK_OK) st = hk_sys_connect(s, "cart.th", "enc.theta");
  if (st == HK_OK) st = hk_sys_output(s, "x", "cart.x");
  if (st == HK_OK) st = hk_sys_output(s, "th", "cart.th");
  if (st == HK_OK) st = hk_sys_output(s, "v", "cart.v");
  if (st == HK_OK) st = hk_sys_output(s, "w", "cart.w");
  if (st == HK_OK) st = hk_sys_output(s, "i_a", "cart.i_a");
  if (st == HK_OK) st = hk_sys_output(s, "th_enc", "enc.theta_q");
  if (st == HK_OK) st = hk_sys_output(s, "count", "enc.count");
  return st;
}

/* hanging, swinging 0.2 rad: as the rig is found (hilkit run cart_pendulum --init cart.th=0.05 starts
 * it 0.05 rad from upright, for a balancing controller) */
static void defaults(hk_system *s) { (void)hk_sys_set_initial(s, "cart.th", 3.14159265358979323846 - 0.2); }

#define CP_METHODS (HK_ALL_METHODS & ~HK_M(HK_VERLET))

const hk_plant hk_plant_cart_pendulum = {
    "cart_pendulum",
    "inverted pendulum on a cart driven by a DC motor, hanging, swinging 0.2 rad; voltage in, cart, angle "
    "and encoder out (book §7.5.1)",
    {CP_METHODS, CP_METHODS, CP_METHODS},
    HK_ROSENBROCK2,
    1e-3,
    5.0,
    build,
    defaults,
    NULL};
