/* hyd_motor.h - rotary hydraulic motor / pump with two chambers, leakage and a shaft.
 *
 * Book §4.3.2, (4.69)-(4.75):
 *   (V1/beta) p1' = -C_im (p1 - p2) - C_em p1 - D_m w + q1
 *   (V2/beta) p2' = -C_im (p2 - p1) - C_em p2 + D_m w - q2
 *   J w' = -B w + D_m (p1 - p2) - T_L,     T = D_m (p1 - p2) (4.70-4.71)
 * with constant chamber volumes (continuous rotation: never V0 +- D_m theta).
 * A pump is the same element driven the other way round (w from the load side).
 * States: p1, p2 [Pa] (per-unit p_s, range [-2, 20]), w [rad/s] (scale 1, |w| < 3e4),
 *   theta [rad] (turns, HK_TURN, wrapped in [-0.5, 0.5) with the revolutions in d[0]),
 *   V_add [m^3] (fluid the floor clamp added, per-unit V1 p_s/beta; hyd_act_util.h).
 * Inputs: q1 (into chamber 1), q2 (out of chamber 2) [m^3/s] (base HK_HACT_Q_BASE), T_L [N m].
 * Outputs: p1, p2 [Pa] (base HK_HACT_P_BASE), w [rad/s], theta [rad] (turns), T [N m].
 * Discrete: d[0] revolutions, d[1] floor clamps (cavitation is not modelled: clamp and count).
 * Storage E = sum V_i p_i^2/(2 beta) + J w^2/2 with
 *   E' = p1 q1 - p2 q2 - w T_L - B w^2 - C_im (p1-p2)^2 - C_em (p1^2 + p2^2)
 * Hydraulic resonance w_h^2 = beta D_m^2/J (1/V1 + 1/V2); with V1 = V2 = V_t/2 it is (4.101)
 * 4 beta D_m^2/(V_t J) and the load-pressure damping is C_tm = C_im + C_em/2 (4.89).
 * The valve-controlled motor (§4.4) is not a separate model: it is this model with a valve
 * (valve4) on its ports; its reduced linear model, w_h, zeta_h and the P-loop limit are checked
 * on this model in tests/m_hydraulics_act/test_hydact_eig.cpp.
 * The model is linear (the floor clamp aside) and its partials are exact: stiff in plants (the
 * pressure poles are beta G/V), run them with HK_ROSENBROCK2; alone, RK4 with h w_h < 2.
 * Per-unit coefficients (refused by name when the build cannot hold them): beta q_B/(V_i p_s),
 * beta D_m/(V_i p_s), beta C/V_i, D_m p_s/J, B/J, 1/J.
 */
#ifndef HK_HYD_MOTOR_H
#define HK_HYD_MOTOR_H

#include "hk_model.h"
#include "hydraulics/hyd_act_util.h"

/** Coefficients derived at init. */
typedef struct hk_hyd_motor {
  hk_real a1, a2;   /* beta q_B/(V_i p_s) */
  hk_real li1, li2; /* beta C_im / V_i */
  hk_real le1, le2; /* beta C_em / V_i */
  hk_real dm1, dm2; /* beta D_m / (V_i p_s) */
  hk_real tq, bj, ij; /* D_m p_s / J, B/J, 1/J */
  hk_real yt, yp;   /* D_m p_s [N m], p_s / P_B */
  hk_real kth;      /* 1/(2 pi): rad/s -> turns/s */
  hk_real floor, w2; /* p_floor/p_s, V2/V1 */
  double V1, V2, beta, p_s, J; /* SI, for energy and xscale */
} hk_hyd_motor;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states. */
#define HK_HYD_MOTOR_X(X)                           \
  HK_HACT_X_P(X, p1, 0.5) /* base p_s (xscale) */   \
  HK_HACT_X_P(X, p2, 0.5)                           \
  X(w, "rad/s", -3e4, 3e4, 0, 1, HK_X_VEL)          \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN, HK_X_POS)  \
  HK_HACT_X_VADD(X) /* base V1 p_s/beta (xscale) */
#define HK_HYD_MOTOR_U(X)        \
  HK_HACT_U_Q(X, q1)             \
  HK_HACT_U_Q(X, q2)             \
  X(T_L, "N m", -3e4, 3e4, 0, 1)
#define HK_HYD_MOTOR_Y(X)                \
  HK_HACT_Y_P(X, p1, 50)                 \
  HK_HACT_Y_P(X, p2, 50)                 \
  X(w, "rad/s", -3e4, 3e4, 0, 1)         \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(T, "N m", -3e4, 3e4, 0, 1)
#define HK_HYD_MOTOR_P(X)              \
  X(D_m, "m3/rad", 1e-9, 1e-2, 1e-5)   \
  X(V1, "m3", 1e-8, 10, 1e-4)          \
  X(V2, "m3", 1e-8, 10, 1e-4)          \
  HK_HACT_P_BETA(X)                    \
  X(C_im, "m3/(s Pa)", 0, 1e-6, 4e-12) \
  X(C_em, "m3/(s Pa)", 0, 1e-6, 0)     \
  X(J, "kg m2", 1e-7, 1e4, 0.0125)     \
  X(B, "N m s/rad", 0, 1e5, 0)         \
  HK_HACT_P_PS(X)                      \
  HK_HACT_P_FLOOR(X)
#define HK_HYD_MOTOR_D(X) X(rev) X(clamps)
HK_MODEL_DECLARE(hyd_motor, HK_HYD_MOTOR);

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_hyd_motor_y(const hk_hyd_motor *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->yp, x[0]);
  y[1] = hk_mul(p->yp, x[1]);
  y[2] = x[2];
  y[3] = x[3];
  y[4] = hk_mul(p->yt, hk_sub(x[0], x[1]));
}

/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_hyd_motor_dx(const hk_hyd_motor *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *dx) {
  (void)d;
  hk_real dp = hk_sub(x[0], x[1]);
  dx[0] = hk_sub(hk_sub(hk_sub(hk_mul(p->a1, u[0]), hk_mul(p->li1, dp)), hk_mul(p->le1, x[0])),
                 hk_mul(p->dm1, x[2]));
  dx[1] = hk_sub(hk_add(hk_sub(hk_mul(p->li2, dp), hk_mul(p->a2, u[1])), hk_mul(p->dm2, x[2])),
                 hk_mul(p->le2, x[1]));
  dx[2] = hk_sub(hk_sub(hk_mul(p->tq, dp), hk_mul(p->bj, x[2])), hk_mul(p->ij, u[2]));
  dx[3] = hk_mul(p->kth, x[2]);
  dx[4] = HK_R(0);
}

#endif
