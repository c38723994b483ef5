/* chamber.h - hydraulic volume: mass balance with a bulk modulus (constant volume).
 *
 * Book §4.3.1: (V/beta) dp/dt = q_in - q_out (4.64), from
 * d rho/rho = dp/beta (4.61); stored energy W_p = V p^2 / (2 beta) (4.66). The volume is
 * constant here (a moving boundary belongs to the actuator: hyd_motor, cylinder).
 *
 * Per-unit (the per-unit convention of hk_model.h): the pressure state is p* = p/p_s (xscale p_s, range [-2, 20]);
 * then d(p*)/dt = k_q (q_in* - q_out*) with k_q = beta q_B/(V p_s), q_B = HK_HACT_Q_BASE, the
 * chamber's hydraulic rate per unit flow (q_B = 1 L/min). beta = 7e8 Pa against V = 1e-5 m^3
 * gives k_q = 117 s^-1 at p_s = 100 bar; init refuses (naming "beta q_B/(V p_s)") a k_q the
 * build cannot hold (fixed: 3.3e4, i.e. V below ~5e-8 m^3 at beta = 1e9, p_s = 100 bar).
 *
 * Cavitation / air release are NOT modelled: a pressure below p_floor after an accepted step is
 * clamped to p_floor and counted (d[0] "clamps"); the fluid volume it adds, V dp/beta, is the
 * state V_add [m^3] (base V p_s/beta), so rho*V_add is the mass the clamp added and
 *   int (q_in - q_out) dt + V_add(t) = V (p(t) - p(0)) / beta
 * holds to round-off (tests/m_hydraulics_act).
 * States: p [Pa] (per-unit p_s), V_add [m^3] (per-unit V p_s/beta).
 * Inputs: q_in, q_out [m^3/s] (base q_B, 1 L/min). Output: p [Pa] (base HK_HACT_P_BASE, 1 bar).
 * Parameters: V [m^3], beta [Pa], p_s [Pa], p_floor [Pa] (< p_s), rho [kg/m^3].
 * Alone the chamber is a pure integrator; with orifices its pole is beta G/V (stiff: use
 * HK_ROSENBROCK2 or an implicit method in plants; partials are analytic and exact).
 */
#ifndef HK_CHAMBER_H
#define HK_CHAMBER_H

#include "hk_model.h"
#include "hydraulics/hyd_act_util.h"

/** Coefficients derived at init. */
typedef struct hk_chamber {
  hk_real kq;     /* beta q_B / (V p_s) [1/s] */
  hk_real yp;     /* p_s / P_B: state -> port pressure */
  hk_real floor;  /* p_floor / p_s */
  double V, beta, p_s, rho; /* SI, for energy and diagnostics */
} hk_chamber;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states. */
#define HK_CHAMBER_X(X)                                 \
  HK_HACT_X_P(X, p, 0.5) /* base p_s (xscale) */        \
  HK_HACT_X_VADD(X)      /* base V p_s/beta (xscale) */
#define HK_CHAMBER_U(X) HK_HACT_U_Q(X, q_in) HK_HACT_U_Q(X, q_out)
#define HK_CHAMBER_Y(X) HK_HACT_Y_P(X, p, 50)
#define HK_CHAMBER_P(X)                                          \
  X(V, "m3", 1e-9, 10, 1e-5)                                     \
  X(beta, "Pa", 1e6, 1e11, 7e8) /* the book's 7e8 */ \
  HK_HACT_P_PS(X)                                                \
  HK_HACT_P_FLOOR(X)                                             \
  X(rho, "kg/m3", 100, 3e4, 870)
#define HK_CHAMBER_D(X) X(clamps)
HK_MODEL_DECLARE(chamber, HK_CHAMBER);

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_chamber_y(const hk_chamber *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->yp, x[0]);
}

/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_chamber_dx(const hk_chamber *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                 hk_real *dx) {
  (void)x, (void)d;
  dx[0] = hk_mul(p->kq, hk_sub(u[0], u[1]));
  dx[1] = HK_R(0);
}

/** Mass [kg] the floor clamp has added so far (diagnostics; x per-unit). */
double hk_chamber_mass_added(const hk_chamber *p, const hk_real *x);

#endif
