/* servo4.h - the servo4 reference plant: DC motor driving an elastic two-mass load.
 *
 * Book §3.5: x = [i_a*, w_m*, theta_m, dtheta, w_L], parameters of
 * the reference plant (R_a = 1, L_a = 1e-3, K = 0.05, J_m = 1e-4, K_s = 50, D_s = 0.01, J_L = 1e-3,
 * B_L = 1e-3, u = 12 V). The motor's states are per-unit (dc_motor.h: I_b = U_n/R_a = 12 A,
 * w_b = U_n/K = 240 rad/s with U_n = 12 V), theta_m is in turns, wrapped after every step with
 * the whole turns in d[0]; dtheta [rad] and w_L [rad/s] are SI. Steady state i_a = 3.428571 A,
 * w = 171.428571 rad/s.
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

/** States of servo4. */
#define HK_SERVO4_NX 5

/** The compile-time composed servo4: the three models' coefficients, the input and the
 *  motor's turn count (its discrete state). */
typedef struct hk_servo4 {
  hk_dc_motor motor;
  hk_elastic_shaft shaft;
  hk_inertia load;
  hk_real u_a;
  int32_t d[1];
} hk_servo4;

/** Set up the composed plant from SI parameters (motor R_a, L_a, K, J_m, B_m, U_n; shaft K_s,
 *  D_s; load J, B), NULL for the nominal servo4 values; the turn count starts at 0. */
hk_status hk_servo4_init(hk_servo4 *p, const double *motor, const double *shaft, const double *load,
                         hk_msg *msg);

/** The composed right-hand side: the models wired directly (outputs, then derivatives). */
static inline void hk_servo4_f(void *ctx, const hk_real *x, hk_real *dx) {
  const hk_servo4 *p = ctx;
  hk_real ym[4];
  hk_dc_motor_y(&p->motor, x, p->d, NULL, ym);
  hk_real w[2] = {ym[1], x[4]};
  hk_real t = hk_elastic_shaft_torque(&p->shaft, x + 3, w);
  hk_real um[2] = {p->u_a, t};
  hk_dc_motor_dx(&p->motor, x, p->d, um, dx);
  hk_elastic_shaft_derivs(w, dx + 3);
  hk_inertia_derivs(&p->load, x + 4, &t, dx + 4);
}

/** The analytic Jacobian of hk_servo4_f (ctx: hk_servo4), row-major 5 x 5, per-unit states:
 *  with T = K_s dtheta + D_s (w_b w* - w_L),
 *    d(i*)/dt = c_u u - a_e (i* + w*),        d(w*)/dt = a_m i* - b_j w* - c_l T,
 *    dtheta_m/dt = c_th w*,  ddtheta/dt = w_b w* - w_L,  dw_L/dt = T/J_L - (B_L/J_L) w_L. */
static inline void hk_servo4_jac(void *ctx, const hk_real *x, hk_real *j) {
  const hk_servo4 *p = ctx;
  const hk_dc_armature *a = &p->motor.a;
  const hk_elastic_shaft *s = &p->shaft;
  const hk_inertia *l = &p->load;
  (void)x;
  for (int i = 0; i < 25; i++) j[i] = HK_R(0);
  hk_real dw = hk_mul(s->d, a->w_b); /* dT/dw* */
  j[0] = hk_neg(a->a_e), j[1] = hk_neg(a->a_e);
  j[5] = a->a_m, j[6] = hk_neg(hk_add(p->motor.b_j, hk_mul(a->c_l, dw)));
  j[8] = hk_neg(hk_mul(a->c_l, s->k)), j[9] = hk_mul(a->c_l, s->d);
  j[11] = a->c_th;
  j[16] = a->w_b, j[19] = HK_R(-1);
  j[21] = hk_mul(l->inv_j, dw), j[23] = hk_mul(l->inv_j, s->k);
  j[24] = hk_neg(hk_add(hk_mul(l->inv_j, s->d), l->b_j));
}

/** The discrete update after each step, as the run-time system's step2 does it: wrap the
 *  motor angle, refresh the accumulator where the view changed, tell the integrator. */
static inline void hk_servo4_update(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x) {
  hk_dc_motor_wrap(x, p->d);
  for (int q = 0; q < HK_SERVO4_NX; q++)
    if (!hk_eq(x[q], hk_acc_real(X[q]))) X[q] = hk_acc_of(x[q]);
  hk_int_inputs_changed(it);
}

/** One composed RK4 step and the update (integrator set up for HK_RK4 with n = 5). */
static inline void hk_servo4_rk4(hk_servo4 *p, hk_integrator *it, hk_acc *X, hk_real *x) {
  hk_real k[4][HK_MAX_STATES], y[HK_MAX_STATES];
  hk_rk4_inline(it, hk_servo4_f, p, HK_SERVO4_NX, X, x, k, y);
  hk_servo4_update(p, it, X, x);
}

#endif
