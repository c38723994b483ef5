/* pump_drive.h - pump-controlled hydraulic drive (hydrostatic transmission), merged volume.
 *
 * Book §4.4.5 and §4.7.2, (4.316)-(4.318):
 *   (V1/beta) p1' = -D_m w_m + D_p w_p - C_1 p1
 *   J_p w_p' = T_em - B_p w_p - D_p p1          ((4.311) corrected: J_p w_p', pump friction B_p)
 *   J_m w_m' = -B_m w_m + D_m p1 - T_L
 * The pump and motor chambers are merged into one volume V1 = V_1p + V_1m because two
 * capacitive elements cannot be connected directly (causality): that is why this is
 * one model and not a composition of two hyd_motor instances. Only the high-pressure side is
 * modelled, the return line is at p2 = 0; C_1 = C_ip + C_im + C_ep + C_em.
 * The pump displacement is D_p = D_pmax e_p with the stroke e_p in [-1, 1] an input
 * (D_pmax = k_p phi_p,max of (4.314)); D_m = k_m phi_m is a parameter (fixed motor stroke).
 * States: p1 [Pa] (per-unit p_s, [-2, 20]), w_p, w_m [rad/s] (scale 1), theta_m [rad] (turns,
 *   wrapped, revolutions in d[0]), V_add [m^3] (fluid the floor clamp added, base V1 p_s/beta).
 * Inputs: T_em [N m] (prime mover), e_p [1] (pump stroke), T_L [N m].
 * Outputs: p1 [Pa] (base HK_HACT_P_BASE), w_p, w_m [rad/s], theta_m [rad] (turns).
 * Discrete: d[0] motor revolutions, d[1] floor clamps (cavitation and check-valve make-up are not
 *   modelled: an overrunning load drives p1 to the floor, where it is clamped and counted).
 * Storage E = V1 p1^2/(2 beta) + J_p w_p^2/2 + J_m w_m^2/2,
 *   E' = T_em w_p - T_L w_m - B_p w_p^2 - B_m w_m^2 - C_1 p1^2   (also for time-varying e_p).
 * Linearised at e_p = 0 (4.121)-(4.122): w_h^2 = beta D_m^2/(V1 J_m), zeta_h = (C_1/(2 D_m))
 * sqrt(beta J_m/V1), w_0 = beta C_1/V1 = 2 zeta_h w_h; small C_1 means a lightly damped mode:
 * RK4 with h w_h < 2, or HK_ROSENBROCK2 (analytic partials) in stiff plants.
 */
#ifndef HK_PUMP_DRIVE_H
#define HK_PUMP_DRIVE_H

#include "hk_model.h"
#include "hydraulics/hyd_act_util.h"

/** Coefficients derived at init. */
typedef struct hk_pump_drive {
  hk_real dpx, dm, c1;  /* beta D_pmax/(V1 p_s), beta D_m/(V1 p_s), beta C_1/V1 */
  hk_real tp, bp, ijp;  /* D_pmax p_s/J_p, B_p/J_p, 1/J_p */
  hk_real tm, bm, ijm;  /* D_m p_s/J_m, B_m/J_m, 1/J_m */
  hk_real yp, kth, floor; /* p_s/P_B, 1/(2 pi), p_floor/p_s */
  double V1, beta, p_s, Jp, Jm; /* SI, for energy and xscale */
} hk_pump_drive;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states. */
#define HK_PUMP_DRIVE_X(X)                           \
  HK_HACT_X_P(X, p1, 0) /* base p_s (xscale) */      \
  X(w_p, "rad/s", -3e4, 3e4, 0, 1, HK_X_OTHER)       \
  X(w_m, "rad/s", -3e4, 3e4, 0, 1, HK_X_VEL)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN, HK_X_POS) \
  HK_HACT_X_VADD(X) /* base V1 p_s/beta (xscale) */
#define HK_PUMP_DRIVE_U(X)        \
  X(T_em, "N m", -3e4, 3e4, 0, 1) \
  X(e_p, "1", -1, 1, 0, 1)        \
  X(T_L, "N m", -3e4, 3e4, 0, 1)
#define HK_PUMP_DRIVE_Y(X)                 \
  HK_HACT_Y_P(X, p1, 0)                    \
  X(w_p, "rad/s", -3e4, 3e4, 0, 1)         \
  X(w_m, "rad/s", -3e4, 3e4, 0, 1)         \
  X(theta_m, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_PUMP_DRIVE_P(X)                     \
  X(D_pmax, "m3/rad", 1e-9, 1e-2, 1e-5)        \
  X(D_m, "m3/rad", 1e-9, 1e-2, 1e-5)           \
  X(V1, "m3", 1e-8, 10, 1e-4)                  \
  HK_HACT_P_BETA(X)                            \
  X(C_1, "m3/(s Pa)", 0, 1e-6, 6.32455532e-12) \
  X(J_p, "kg m2", 1e-7, 1e4, 0.05)             \
  X(J_m, "kg m2", 1e-7, 1e4, 0.01)             \
  X(B_p, "N m s/rad", 0, 1e5, 0.01)            \
  X(B_m, "N m s/rad", 0, 1e5, 0.002)           \
  HK_HACT_P_PS(X)                              \
  HK_HACT_P_FLOOR(X)
#define HK_PUMP_DRIVE_D(X) X(rev) X(clamps)
HK_MODEL_DECLARE(pump_drive, HK_PUMP_DRIVE);

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_pump_drive_y(const hk_pump_drive *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->yp, x[0]);
  y[1] = x[1];
  y[2] = x[2];
  y[3] = x[3];
}

/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_pump_drive_dx(const hk_pump_drive *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *dx) {
  (void)d;
  dx[0] = hk_sub(hk_sub(hk_mul(p->dpx, hk_mul(u[1], x[1])), hk_mul(p->dm, x[2])), hk_mul(p->c1, x[0]));
  dx[1] = hk_sub(hk_sub(hk_mul(p->ijp, u[0]), hk_mul(p->bp, x[1])), hk_mul(p->tp, hk_mul(u[1], x[0])));
  dx[2] = hk_sub(hk_sub(hk_mul(p->tm, x[0]), hk_mul(p->bm, x[2])), hk_mul(p->ijm, u[2]));
  dx[3] = hk_mul(p->kth, x[2]);
  dx[4] = HK_R(0);
}

#endif
