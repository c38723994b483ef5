/* flow_control.h - pressure-compensated flow-control valve, compensator spool dynamics in the
 * reduced form of the book.
 *
 * Book §4.2.8, eqs (4.44)-(4.57), with the errata applied ((4.45) reads
 * b_c x_c; (4.57) is C_d b x_v sqrt(2 F_c0/(rho A_c))). The compensation chambers (4.48)-(4.49)
 * are stiff by the book's own assumption and enter as their reduced form (4.52)-(4.54): the
 * compensator spool x_c obeys
 *   m_c x_c'' + A_c^2 (C_3 + C_4)/(C_3 C_4) x_c' + K_c x_c = A_c (p_2 - p_c) + F_c0   (4.54),
 * so below w_c = sqrt(K_c/m_c) the main-spool drop is p_c - p_2 = (F_c0 - K_c x_c)/A_c (4.56),
 * zeta_c = A_c^2 (C_3 + C_4)/(2 C_3 C_4 sqrt(K_c m_c)). Flows q_1 = C_d b_c x_c sqrt(2(p_1 - p_c)/rho)
 * (4.45) and q_2 = C_d b x_v sqrt(2(p_c - p_2)/rho) (4.46) are equal (no volume at p_c): p_c is
 * algebraic, from the turbulent split p_c = p_2 + r (p_1 - p_2), r = A_1^2/(A_1^2 + A_2^2) with
 * A_1 = b_c x_c, A_2 = b x_v (r = 0, p_c = p_2, when both are closed);
 * the flow is then the regularised orifice (4.13) of the main port at the drop p_c - p_2, so it
 * stays C^1 with a finite slope through dp = 0 (in the laminar band the split is the turbulent
 * one: an approximation there, exact wherever both ports are turbulent).
 * Inputs x_v [1] (main opening x_v/x_vmax, [0, 1]), p_1 (inlet), p_2 (outlet) [Pa] (bar ports).
 * Outputs q [m^3/s] from 1 to 2 (L/min port), p_c [Pa] (bar port); both feed through from every
 * input. States x_c [1] (x_c/x_cmax, [0, 1], stops at both ends as in servo_valve: inelastic,
 * held in d[0] while pushed outward) and v_c [1/s] (per-unit of w_b, xscale), with the base
 * w_b = sqrt(A_c p_b/(m_c x_cmax)) and forces per-unit of A_c p_b:
 *   dx/dt = w_b v,  dv/dt = w_b (F_c0/(A_c p_b) - (K_c x_cmax/(A_c p_b)) x - r dp*) - c_v v,
 *   c_v = A_c^2 (C_3 + C_4)/(C_3 C_4 m_c), dp* = (p_1 - p_2)/p_b.
 * Compensating (x_c inside its stroke) needs p_1 - p_2 above about F_c0/A_c; below it the
 * compensator rests open and the valve is a plain orifice pair.
 * Hazards: the pressure feedback through r is a stiff, lightly damped loop (its frequency grows
 * with sqrt(p_1 - p_2)): rosenbrock2 or RK4 with w_b h <~ 0.2.
 */
#ifndef HK_FLOW_CONTROL_H
#define HK_FLOW_CONTROL_H

#include "hydraulics/hyd_util.h"

/** Coefficients derived at init. */
typedef struct hk_flow_control {
  hk_hyd_orif o; /**< per-unit constants of (4.13) for A_m = b x_vmax */
  hk_real wb;    /**< w_b = sqrt(A_c p_b/(m_c x_cmax)) [rad/s] */
  hk_real f0;    /**< F_c0/(A_c p_b) */
  hk_real kk;    /**< K_c x_cmax/(A_c p_b) */
  hk_real cv;    /**< A_c^2 (C_3 + C_4)/(C_3 C_4 m_c) [1/s] */
  hk_real g;     /**< b_c x_cmax/(b x_vmax): compensator opening in main-port openings */
  hk_real pb;    /**< p_b in bar (port units) */
  hk_real ky;    /**< q_b in L/min */
  double wbd;    /**< w_b in double (xscale) */
} hk_flow_control;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states.
 * Nominal parameters [illustrative]: compensator A_c = 1 cm^2 set to 10 bar (F_c0 = 100 N),
 * K_c = 2e4 N/m, m_c = 10 g (w_c = 1414 rad/s), C_3 = C_4 = 5e-10 m^3/(s Pa) (zeta_c = 1.41); main
 * and compensator ports b = 20 mm over 0.5 mm; the book's oil; 200 bar base. */
#define HK_FLOW_CONTROL_X(X)                                                \
  X(x_c, "1", -0.5, 1.5, 1, 1, HK_X_OTHER)                                  \
  X(v_c, "1/s", -100, 100, 0, 1, HK_X_OTHER) /* per-unit of w_b (xscale) */
#define HK_FLOW_CONTROL_U(X)                   \
  X(x_v, "1", -1.5, 1.5, 0.5, 1)               \
  X(p_1, "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE) \
  X(p_2, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)
#define HK_FLOW_CONTROL_Y(X)                      \
  X(q, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE) \
  X(p_c, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)
#define HK_FLOW_CONTROL_P(X)               \
  X(m_c, "kg", 1e-5, 10, 0.01)             \
  X(K_c, "N/m", 0, 1e8, 2e4)               \
  X(F_c0, "N", 1e-3, 1e6, 100)             \
  X(A_c, "m^2", 1e-8, 0.1, 1e-4)           \
  X(C_3, "m^3/(s Pa)", 1e-16, 1e-6, 5e-10) \
  X(C_4, "m^3/(s Pa)", 1e-16, 1e-6, 5e-10) \
  X(b, "m", 1e-5, 1, 0.02)                 \
  X(x_vmax, "m", 1e-6, 0.1, 5e-4)          \
  X(b_c, "m", 1e-5, 1, 0.02)               \
  X(x_cmax, "m", 1e-6, 0.1, 5e-4)          \
  X(C_d, "1", 0.01, 1, HK_HYD_CD)          \
  X(rho, "kg/m^3", 100, 2e4, HK_HYD_RHO)   \
  X(nu, "m^2/s", 1e-8, 1e-2, HK_HYD_NU)    \
  X(Re_tr, "1", 1, 1e5, HK_HYD_RE_TR)      \
  X(p_b, "Pa", 1e4, 1e9, 2e7)
#define HK_FLOW_CONTROL_D(X) X(stop)
HK_MODEL_DECLARE(flow_control, HK_FLOW_CONTROL);

/** The split r = A_1^2/(A_1^2 + A_2^2) of the drop p_1 - p_2 onto the compensator port, for
 *  openings a_1 = g x_c and a_2 = x_v (both >= 0; r = 0 when both are closed), through the
 *  ratio of the smaller to the larger opening (well scaled in fixed point). */
static inline hk_real hk_flow_control_split(hk_real a1, hk_real a2) {
  if (!hk_gt(a1, HK_R(0)) && !hk_gt(a2, HK_R(0))) return HK_R(0);
  if (hk_ge(a2, a1)) {
    hk_real t = hk_div(a1, a2), t2 = hk_mul(t, t);
    return hk_div(t2, hk_add(HK_R(1), t2));
  }
  hk_real t = hk_div(a2, a1);
  return hk_div(HK_R(1), hk_madd(HK_R(1), t, t));
}

/** Outputs (q, p_c), uniform signature (hilkit compose); u = (x_v, p_1, p_2). */
static inline void hk_flow_control_y(const hk_flow_control *p, const hk_real *x, const int32_t *d,
                                     const hk_real *u, hk_real *y) {
  (void)d;
  hk_real av = hk_max(u[0], HK_R(0)), ac = hk_mul(p->g, hk_max(x[0], HK_R(0)));
  hk_real r = hk_flow_control_split(ac, av), dpc = hk_mul(r, hk_sub(u[1], u[2]));
  y[0] = hk_mul(p->ky, hk_hyd_orif_q(&p->o, av, hk_div(dpc, p->pb), NULL, NULL));
  y[1] = hk_add(u[2], dpc);
}

/** Derivatives, uniform signature (hilkit compose); d[0] = +-1 while held at a stop. */
static inline void hk_flow_control_dx(const hk_flow_control *p, const hk_real *x, const int32_t *d,
                                      const hk_real *u, hk_real *dx) {
  if (d[0] != 0) {
    dx[0] = HK_R(0), dx[1] = HK_R(0);
    return;
  }
  hk_real av = hk_max(u[0], HK_R(0)), ac = hk_mul(p->g, hk_max(x[0], HK_R(0)));
  hk_real r = hk_flow_control_split(ac, av), dp = hk_div(hk_sub(u[1], u[2]), p->pb);
  hk_real f = hk_sub(hk_msub(p->f0, p->kk, x[0]), hk_mul(r, dp));
  dx[0] = hk_mul(p->wb, x[1]);
  dx[1] = hk_msub(hk_mul(p->wb, f), p->cv, x[1]);
}

#endif
