/* gear.h - ideal (lossless, rigid, massless) gear: a two-port without state.
 *
 * Book §3.2.3, eqs (3.5)-(3.9): w_out = n w_in (3.8), T_out = T_in/n (3.9), so
 * T_in w_in = T_out w_out (3.6): the gear stores and dissipates nothing. A reduction gear has
 * n < 1 ("gear ratio 10" is n = 1/10); n > 1 steps up.
 * Causality (the book's §1.4.7): the gear takes the input shaft's speed and the
 * output side's torque, and returns the output speed and the torque it puts back on its input
 * shaft:
 *   inputs  w_in [rad/s] (speed of the input shaft), T_out [N m] (torque the output side
 *           applies to the gear, e.g. an elastic_shaft's T);
 *   outputs w_out = n w_in [rad/s], T_in = n T_out [N m] (the reaction torque on the input
 *           shaft: feed it to the motor's load torque T_L).
 * Both outputs feed through (w_out from w_in, T_in from T_out, masks per output); no port-level
 * loop arises as long as one side ends in a state that is a speed (an inertia) and the other
 * in a state that gives a torque (a compliant coupling).
 * One gear instance connected both ways (motor -> gear -> elastic_shaft -> gear -> motor) is
 * fine: hk_sys_finalize orders outputs, not models, and calls the gear twice per evaluation
 * (tests/system/test_system.c, test_gear_port_order).
 * Why no rigid gear between two inertias: the load speed would then be n times a state, not a
 * state of its own, and the two inertias merge into J_m + n^2 J_L (3.12) - a model of its own,
 * not a connection. The gear is therefore meant to sit between an inertia and a compliance
 * (motor -> gear -> elastic_shaft -> load), and a rigid motor-gear-load is J_m + n^2 J_L on
 * one rigid_shaft (with the load torque T_e entering as n T_e). The test drives the gear
 * through a stiff, damped coupling and recovers the acceleration T/(J_m + n^2 J_L) of (3.12).
 * Parameter: n [-], 1e-4 <= n <= 1e4. Fixed point: n is an hk_scoef (16 significant bits even
 *   for n = 0.01); |n w_in| and |n T_out| must stay within the +-1e4 of the ports.
 */
#ifndef HK_GEAR_H
#define HK_GEAR_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

/** Coefficient derived at init. */
typedef struct hk_gear {
  hk_scoef n;
} hk_gear;

/* The variables, once (hk_model.h). */
#define HK_GEAR_X(X)
#define HK_GEAR_U(X)                \
  X(w_in, "rad/s", -1e4, 1e4, 0, 1) \
  X(T_out, "N m", -1e4, 1e4, 0, 1)
#define HK_GEAR_Y(X)                 \
  X(w_out, "rad/s", -1e4, 1e4, 0, 1) \
  X(T_in, "N m", -1e4, 1e4, 0, 1)
#define HK_GEAR_P(X) X(n, "1", 1e-4, 1e4, 0.1)
#define HK_GEAR_D(X)
HK_MODEL_DECLARE(gear, HK_GEAR);

/** Outputs, uniform signature (hilkit compose): u = (w_in, T_out), y = (w_out, T_in). */
static inline void hk_gear_y(const hk_gear *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)x, (void)d;
  y[0] = hk_scoef_mul(p->n, u[0]);
  y[1] = hk_scoef_mul(p->n, u[1]);
}

#endif
