/* balance_valve.h - balance (counterbalance, load-holding) valve, quasi-static spool.
 *
 * Book §4.2.9, eqs (4.58)-(4.60): A_r = A - A_p, R = A_p/A_r, p_0 = F_0/A_r;
 * the static spool law below (4.59) (the spool's own mode, sqrt(K/m_v), far above the circuit's)
 *   x_v = (A_r/K) [p_1 - p_0 + R p_p - (R + 1) p_2],  clamped to 0 <= x_v <= x_vmax,
 * and the flow (4.60) with the regularised orifice (4.13) as the book asks ("again the
 * regularized orifice flow model (4.13) should be used"):
 *   q_1 = Q(b x_v, p_1 - p_2) for p_1 >= p_2 (metered through the spool),
 *   q_1 = Q(A_c, p_1 - p_2) < 0 for p_1 < p_2 (free flow back through the check/relief path A_c),
 * Q odd in the drop, so q_1 is continuous (zero) where the path switches at p_1 = p_2.
 * Inputs p_1 (inlet), p_2 (outlet), p_p (pilot) [Pa] (bar ports). Outputs q_1 [m^3/s] from 1 to 2
 * (L/min port), x_v [1] (the spool opening x_v/x_vmax) and q_21 = -q_1 [m^3/s], the same flow
 * from 2 to 1 (the flow into the volume behind port 1, e.g. a cylinder's q1 in the circuit of
 * the book's §4.7.3, since connections carry no gain); all feed through from every input.
 * No state. Per-unit inside (hyd_util.h): pressures of p_b, flows of q_b = C_d b x_vmax
 * sqrt(p_b/rho), openings of A_m = b x_vmax (the check path is the fixed opening A_c/A_m).
 * The load holds (x_v = 0, q_1 = 0 apart from leakage elsewhere) while
 * p_1 <= p_0 + (R + 1) p_2 - R p_p.
 * Hazards: the static law closes a fast loop through the pressures it meters: the
 * volume between the valves (V_A of (4.335)) is a stiff node; the slope of q_1 in the drop
 * changes at p_1 = p_2 (spool vs check path) and of x_v at the clamps. Use rosenbrock2.
 */
#ifndef HK_BALANCE_VALVE_H
#define HK_BALANCE_VALVE_H

#include "hydraulics/hyd_util.h"

/** Coefficients derived at init. */
typedef struct hk_balance_valve {
  hk_hyd_orif o; /**< per-unit constants of (4.13) for A_m = b x_vmax */
  hk_real ks;    /**< A_r p_b/(K x_vmax): opening per per-unit pressure */
  hk_real p0;    /**< p_0/p_b = F_0/(A_r p_b) */
  hk_real rp;    /**< R = A_p/A_r */
  hk_real ack;   /**< A_c/A_m: the check path's opening */
  hk_real pb;    /**< p_b in bar (port units) */
  hk_real ky;    /**< q_b in L/min */
} hk_balance_valve;

/* The variables, once (hk_model.h): inputs, outputs, parameters (SI).
 * Nominal parameters [illustrative]: spring end A = 2 cm^2, pilot A_p = 0.5 cm^2 (R = 1/3), opening at
 * p_0 = 200 bar (F_0 = 3000 N), fully open 10 bar above (K = 3e5 N/m, x_vmax = 0.5 mm), b = 20 mm,
 * check path 1e-5 m^2, the book's oil, 200 bar base. */
#define HK_BALANCE_VALVE_X(X)
#define HK_BALANCE_VALVE_U(X)                  \
  X(p_1, "Pa", -1e4, 1e4, 150, HK_HYD_P_SCALE) \
  X(p_2, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)   \
  X(p_p, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)
#define HK_BALANCE_VALVE_Y(X)                        \
  X(q_1, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE)  \
  X(x_v, "1", 0, 1, 0, 1)                            \
  X(q_21, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE)
#define HK_BALANCE_VALVE_P(X)            \
  X(A, "m^2", 1e-8, 1, 2e-4)             \
  X(A_p, "m^2", 0, 1, 5e-5)              \
  X(F_0, "N", 0, 1e7, 3000)              \
  X(K, "N/m", 1, 1e10, 3e5)              \
  X(b, "m", 1e-5, 1, 0.02)               \
  X(x_vmax, "m", 1e-6, 0.1, 5e-4)        \
  X(A_c, "m^2", 1e-9, 1, 1e-5)           \
  X(C_d, "1", 0.01, 1, HK_HYD_CD)        \
  X(rho, "kg/m^3", 100, 2e4, HK_HYD_RHO) \
  X(nu, "m^2/s", 1e-8, 1e-2, HK_HYD_NU)  \
  X(Re_tr, "1", 1, 1e5, HK_HYD_RE_TR)    \
  X(p_b, "Pa", 1e4, 1e9, 2e7)
#define HK_BALANCE_VALVE_D(X)
HK_MODEL_DECLARE(balance_valve, HK_BALANCE_VALVE);

/** Spool opening (the static law, clamped to [0, 1]) and its unclamped argument, at u =
 *  (p_1, p_2, p_p) in bar. */
static inline hk_real hk_balance_valve_open(const hk_balance_valve *p, const hk_real *u, hk_real *arg) {
  hk_real s = hk_sub(hk_madd(u[0], p->rp, u[2]), hk_madd(u[1], p->rp, u[1])); /* p_1 + R p_p - (R+1) p_2 */
  *arg = hk_mul(p->ks, hk_sub(hk_div(s, p->pb), p->p0));
  return hk_clamp(*arg, HK_R(0), HK_R(1));
}

/** Outputs (q_1, x_v, q_21), uniform signature (hilkit compose). */
static inline void hk_balance_valve_y(const hk_balance_valve *p, const hk_real *x, const int32_t *d,
                                      const hk_real *u, hk_real *y) {
  hk_real arg, a = hk_balance_valve_open(p, u, &arg), dp = hk_div(hk_sub(u[0], u[1]), p->pb);
  (void)x, (void)d;
  y[0] = hk_mul(p->ky, hk_hyd_orif_q(&p->o, hk_lt(dp, HK_R(0)) ? p->ack : a, dp, NULL, NULL));
  y[1] = a;
  y[2] = hk_neg(y[0]);
}

#endif
