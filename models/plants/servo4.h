/* servo4.h - the servo4 reference plant: DC motor driving an elastic two-mass load.
 *
 * Seed §3.5 (catalogue E5 + E7 + E1): x = [i_a, w_m, dtheta, w_L], parameters of ANCHORS.md
 * (R_a = 1, L_a = 1e-3, K = 0.05, J_m = 1e-4, K_s = 50, D_s = 0.01, J_L = 1e-3, B_L = 1e-3,
 * u = 12 V). Steady state i_a = 3.428571 A, w = 171.428571 rad/s.
 *
 * Two forms with the same bits: the run-time system (hk_plant_servo4: three model instances
 * and their connections) and the compile-time composed step below, which calls the models'
 * inline functions directly so that modularity costs nothing measurable.
 */
#ifndef HK_SERVO4_H
#define HK_SERVO4_H

#include "hk_plant.h"
#include "mechanics/elastic_shaft.h"
#include "mechanics/inertia.h"
#include "motors/dc_motor.h"

/** The run-time plant "servo4" (and "servo4_stiff" with L_a = 1e-5). */
extern const hk_plant hk_plant_servo4, hk_plant_servo4_stiff;

/** The compile-time composed servo4: the three models' coefficients and the input. */
typedef struct hk_servo4 {
  hk_dc_motor motor;
  hk_elastic_shaft shaft;
  hk_inertia load;
  hk_real u_a;
} hk_servo4;

/** Set up the composed plant from SI parameters (motor R_a, L_a, K, J_m, B_m; shaft K_s, D_s;
 *  load J, B), NULL for the nominal servo4 values. */
hk_status hk_servo4_init(hk_servo4 *p, const double *motor, const double *shaft, const double *load,
                         hk_msg *msg);

/** The composed right-hand side: the models wired directly. */
static inline void hk_servo4_f(void *ctx, const hk_real *x, hk_real *dx) {
  const hk_servo4 *p = ctx;
  hk_real w[2] = {x[1], x[3]};
  hk_real t = hk_elastic_shaft_torque(&p->shaft, x + 2, w);
  hk_real um[2] = {p->u_a, t};
  hk_dc_motor_derivs(&p->motor, x, um, dx);
  hk_elastic_shaft_derivs(w, dx + 2);
  hk_inertia_derivs(&p->load, x + 3, &t, dx + 3);
}

/** One composed RK4 step (integrator set up for HK_RK4 with n = 4). */
static inline void hk_servo4_rk4(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x) {
  hk_real k[4][HK_MAX_STATES], y[HK_MAX_STATES];
  hk_rk4_inline(it, hk_servo4_f, p, 4, X, x, k, y);
}

#endif
