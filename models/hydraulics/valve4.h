/* valve4.h - four-way spool valve: the general orifice bridge with regularised orifices,
 * critical or open (underlapped) centre.
 *
 * Book §4.2.4-4.2.7, eqs (4.15)-(4.22), (4.13):
 *   q_a = Q(A_a, p_s - p_1), q_b = Q(A_b, p_s - p_2), q_c = Q(A_c, p_1 - p_r), q_d = Q(A_d, p_2 - p_r)
 *   (4.15) with Q the regularised orifice (4.13) applied as an odd function (the book: "the more
 *   elaborate flow model (4.13) should be used in simulations"), plus an optional
 *   laminar leakage C_lk dp across each land (the measured null leakage the book asks for);
 *   q_s = q_a + q_b, q_r = q_c + q_d (4.16); q_1 = q_a - q_c, q_2 = q_d - q_b (4.17).
 * Areas, matched and symmetric (4.18), rectangular ports: A_a = A_d = b max(U + x_v, 0),
 * A_b = A_c = b max(U - x_v, 0): U = 0 is the critical centre (4.19)-(4.20), U > 0 the open centre
 * (4.21)-(4.22), the closing pair clamped at 0 beyond |x_v| = U.
 * One class for the general bridge and both centres, which are its area maps with U = 0 and U > 0;
 * their symmetric-load characteristics (4.31)-(4.32), (4.43) are consequences of this model (tested
 * as oracles), not separate models (the book calls the symmetric load inconsistent with
 * compressibility, and says to use (4.15) for any other load).
 * Inputs x_v (the spool opening x_v/x_vmax, unit "1", [-1, 1]), p_s, p_r, p_1, p_2 [Pa] (bar
 * ports). Outputs q_1 (into load port 1), q_2 (out of load port 2), q_s (from supply), q_r (to
 * return) [m^3/s] (L/min ports); all feed through from every input. No state.
 * Per-unit inside (hyd_util.h): pressures of p_b, flows of q_b = C_d b x_vmax sqrt(p_b/rho) (4.33),
 * so with p_b = p_s the critical-centre load flow is q_L* = x_v* sqrt(1 - sgn(x_v*) p_L*) (4.32).
 * Range: |x_v*| <= 1.5, pressures within [-0.5, 2] p_b keep every q* within 3.
 * Hazards: the areas are non-smooth at x_v = 0 (critical) and at +-U; a critical spool at null
 * has K_c0 = 0 (4.38): the load chambers are then locked and undamped unless C_lk > 0; the load
 * volumes fed through the laminar band are stiff nodes (rosenbrock2).
 */
#ifndef HK_VALVE4_H
#define HK_VALVE4_H

#include "hydraulics/hyd_util.h"

/** Coefficients derived at init. */
typedef struct hk_valve4 {
  hk_hyd_orif o; /**< per-unit constants of (4.13) for A_m = b x_vmax */
  hk_real u;     /**< U/x_vmax: the underlap in openings */
  hk_real kl;    /**< C_lk p_b/q_b: the land leakage in per-unit */
  hk_real pb;    /**< p_b in bar (port units) */
  hk_real ky;    /**< q_b in L/min */
} hk_valve4;

/* The variables, once (hk_model.h): inputs, outputs, parameters (SI).
 * Nominal parameters [illustrative]: a proportional valve, b = 20 mm, x_vmax = 0.5 mm (A_m = 1e-5 m^2,
 * the example), critical centre, the book's oil, 200 bar: q_b = 53.7 L/min. */
#define HK_VALVE4_X(X)
#define HK_VALVE4_U(X)                         \
  X(x_v, "1", -1.5, 1.5, 0, 1)                 \
  X(p_s, "Pa", -1e4, 1e4, 200, HK_HYD_P_SCALE) \
  X(p_r, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)   \
  X(p_1, "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE) \
  X(p_2, "Pa", -1e4, 1e4, 100, HK_HYD_P_SCALE)
#define HK_VALVE4_Y(X)                              \
  X(q_1, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE) \
  X(q_2, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE) \
  X(q_s, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE) \
  X(q_r, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE)
#define HK_VALVE4_P(X)                   \
  X(b, "m", 1e-5, 1, 0.02)               \
  X(x_vmax, "m", 1e-6, 0.1, 5e-4)        \
  X(U, "m", 0, 0.1, 0)                   \
  X(C_d, "1", 0.01, 1, HK_HYD_CD)        \
  X(rho, "kg/m^3", 100, 2e4, HK_HYD_RHO) \
  X(nu, "m^2/s", 1e-8, 1e-2, HK_HYD_NU)  \
  X(Re_tr, "1", 1, 1e5, HK_HYD_RE_TR)    \
  X(p_b, "Pa", 1e4, 1e9, 2e7)            \
  X(C_lk, "m^3/(s Pa)", 0, 1e-6, 0)
#define HK_VALVE4_D(X)
HK_MODEL_DECLARE(valve4, HK_VALVE4);

/** Orifice flows q*[4] (a, b, c, d) of (4.15) at u = (x_v, p_s, p_r, p_1, p_2); the partials in
 *  x_v (qx) and in each orifice's own per-unit drop (qd) when not NULL. */
static inline void hk_valve4_orifices(const hk_valve4 *p, const hk_real *u, hk_real *q, hk_real *qx, hk_real *qd) {
  hk_real op = hk_add(p->u, u[0]), cl = hk_sub(p->u, u[0]);
  const hk_real a[4] = {op, cl, cl, op};
  const hk_real dp[4] = {hk_sub(u[1], u[3]), hk_sub(u[1], u[4]), hk_sub(u[3], u[2]), hk_sub(u[4], u[2])};
  for (int i = 0; i < 4; i++) {
    hk_real da, dd, d = hk_div(dp[i], p->pb);
    q[i] = hk_madd(hk_hyd_orif_q(&p->o, a[i], d, &da, &dd), p->kl, d);
    if (qx) qx[i] = hk_gt(a[i], HK_R(0)) ? (i == 1 || i == 2 ? hk_neg(da) : da) : HK_R(0);
    if (qd) qd[i] = hk_add(dd, p->kl);
  }
}

/** Outputs (q_1, q_2, q_s, q_r), uniform signature (hilkit compose). */
static inline void hk_valve4_y(const hk_valve4 *p, const hk_real *x, const int32_t *d, const hk_real *u,
                               hk_real *y) {
  hk_real q[4];
  (void)x, (void)d;
  hk_valve4_orifices(p, u, q, NULL, NULL);
  y[0] = hk_mul(p->ky, hk_sub(q[0], q[2]));
  y[1] = hk_mul(p->ky, hk_sub(q[3], q[1]));
  y[2] = hk_mul(p->ky, hk_add(q[0], q[1]));
  y[3] = hk_mul(p->ky, hk_add(q[2], q[3]));
}

#endif
