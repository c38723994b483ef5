/* lugre_step.h - LuGre friction whose bristle state is advanced exactly over each step.
 *
 * Seed §5.3.4-5.3.5 (catalogue F6), eqs (5.42)-(5.46), g in newtons (erratum 37). The same
 * model as lugre.h, integrated differently, following the catalogue's F6 hazard note: with the
 * velocity frozen over a step the bristle equation dz/dt = v - sigma_0 |v| z / g(v) is linear
 * in z and has the exact solution
 *   z_{k+1} = z_ss + (z_k - z_ss) exp(-sigma_0 |v| h / g(v)),   z_ss = g(v) sgn(v) / sigma_0,
 * which is applied in the discrete update after each step (v at the step's end), so z is
 * constant across the integrator's stages (its derivative is 0) and the integrator never sees
 * the bristle rate sigma_0 |v|/g. Why: at speed that rate is far beyond any step (1.7e7 1/s on
 * the servo's load at 17 rad/s, h*lambda = 1700 at h = 1e-4); explicit methods diverge on
 * lugre.h and, in Q15.16, neither its derivative (two terms of 1e6 that cancel) nor its
 * Jacobian can be held, so Rosenbrock is out too. The exact update is unconditionally stable,
 * keeps |sigma_0 z| <= F_s (5.46) by construction (a convex combination of z_k and z_ss), and
 * needs only hk_exp of a number in [-11, 0]. Cost: the coupling of z with the mechanics is
 * split (first order in h); the steady state g(v) sgn v + sigma_2 v and the pre-sliding
 * stiffness sigma_0 are kept exactly. The force is F = sigma_0 z + sigma_1 dz/dt + sigma_2 v,
 * with dz/dt from the ODE at the current z and v (direct feedthrough from v).
 * State z* = sigma_0 z / F_s [-], base F_s/sigma_0 (xscale); input v; output F. Parameters as
 * lugre.h (sigma_0, sigma_1, sigma_2, F_c, F_s, v_s); the step comes from the system
 * (set_step): sigma_0 v_s h / F_s must fit the build and be at least 2^-12 (resolution).
 * Rotational class hk_lugre_step_rot_class in rad/s and N m. Pre-sliding: the bristle spring
 * sigma_0 with the load inertia J rings at sqrt(sigma_0/J); keep sqrt(sigma_0/J) h < 0.5.
 */
#ifndef HK_LUGRE_STEP_H
#define HK_LUGRE_STEP_H

#include "friction/friction_util.h"
#include "hk_model.h"

/** Coefficients derived at init and at set_step. */
typedef struct hk_lugre_step {
  hk_bristle b;
  hk_real ah; /**< sigma_0 v_s h / F_s: the exponent per unit |v*| / g* */
} hk_lugre_step;

/** Translational class: v [m/s] in, F [N] out. */
extern const hk_model_class hk_lugre_step_class;
/** Rotational class: w [rad/s] in, T [N m] out. */
extern const hk_model_class hk_lugre_step_rot_class;

/** Outputs, uniform signature (hilkit compose). u = (v). */
static inline void hk_lugre_step_y(const hk_lugre_step *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *y) {
  (void)d;
  hk_bristle_pt q = hk_bristle_at(&p->b, x[0], u[0]);
  y[0] = hk_bristle_force(&p->b, x[0], u[0], hk_sub(q.vs, q.w));
}
/** Derivatives, uniform signature: z moves only in the update. */
static inline void hk_lugre_step_dx(const hk_lugre_step *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *dx) {
  (void)p, (void)x, (void)d, (void)u;
  dx[0] = HK_R(0);
}

#endif
