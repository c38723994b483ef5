/* orifice.h - fixed orifice: the book's regularised laminar-turbulent characteristic (orifice)
 * and the turbulent law (orifice_turb).
 *
 * Book §4.2.2-4.2.3, eqs (4.1)-(4.14):
 *   orifice_turb (4.1):  q = C_d A sqrt(2 dp/rho), applied as sgn(dp) C_d A sqrt(2|dp|/rho);
 *   orifice (4.13): q = (3 nu Re_tr/4)(sqrt(pi)/2) sqrt(A) (A dp/F_tr)(3 - A dp/F_tr) for A dp <= F_tr,
 *              (4.1) above, F_tr = 9 Re_tr^2 rho nu^2 pi/(32 C_d^2) (4.14), applied as an odd
 *              function of dp (an erratum-level hazard: the polynomial is wrong for
 *              dp < 0).
 * Inputs p_1, p_2 [Pa] (ports in bar: scale HK_HYD_P_SCALE). Output q [m^3/s] from 1 to 2 (port in
 * L/min: scale HK_HYD_Q_SCALE); q feeds through from both. No state.
 * Per-unit inside (hyd_util.h): d = (p_1 - p_2)/p_b, q* = q/q_b, q_b = C_d A sqrt(p_b/rho); the
 * parameter p_b (the circuit's nominal supply pressure) only sets the bases. With the book's oil
 * F_tr = 1.98804 N: A = 1e-5 m^2 gives p_tr = 1.99 bar and a laminar slope at dp = 0 of
 * C_l = 2 C_d^2 A D/(Re_tr mu) = 9.515e-10 m^3/(s Pa) (4.5), three times the slope at p_tr.
 * Range: |p_1 - p_2| <= 1000 p_b keeps q* below 45 (Q15.16 holds it); q in L/min must stay below
 * 32767 in the fixed build (A <~ 5e-3 m^2 at 200 bar).
 * Hazards: a volume V fed by orifice has a pole near -beta C_l/V at dp = 0 (6.7e5 1/s for V = 1e-6 m^3,
 * A = 1e-5 m^2): the node is stiff (rosenbrock2 or a merged volume). orifice_turb has an infinite slope at
 * dp = 0 and no partials: use it for analysis and tests only.
 */
#ifndef HK_ORIFICE_H
#define HK_ORIFICE_H

#include "hydraulics/hyd_util.h"

/** Coefficients derived at init. */
typedef struct hk_orifice {
  hk_hyd_orif o; /**< per-unit constants of (4.13) */
  hk_real pb;    /**< p_b in bar (port units): d = (p_1 - p_2)/pb */
  hk_real ky;    /**< q_b in L/min: q [port] = ky q* */
} hk_orifice;

/** Instance type of the turbulent orifice (the same layout). */
typedef hk_orifice hk_orifice_turb;

/* The variables, once (hk_model.h): inputs, outputs, parameters (SI).
 * Nominal parameters: A = 1e-5 m^2 with the book's oil, 200 bar supply. */
#define HK_ORIFICE_X(X)
#define HK_ORIFICE_U(X)                      \
  X(p_1, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE) \
  X(p_2, "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE)
#define HK_ORIFICE_Y(X) X(q, "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE)
#define HK_ORIFICE_P(X)                  \
  X(A, "m^2", 1e-12, 1, 1e-5)            \
  X(C_d, "1", 0.01, 1, HK_HYD_CD)        \
  X(rho, "kg/m^3", 100, 2e4, HK_HYD_RHO) \
  X(nu, "m^2/s", 1e-8, 1e-2, HK_HYD_NU)  \
  X(Re_tr, "1", 1, 1e5, HK_HYD_RE_TR)    \
  X(p_b, "Pa", 1e4, 1e9, 2e7)
#define HK_ORIFICE_D(X)
/** The regularised orifice (4.13). */
HK_MODEL_DECLARE(orifice, HK_ORIFICE);

/* orifice_turb has orifice's variables (nu, Re_tr unused). */
#define HK_ORIFICE_TURB_X(X) HK_ORIFICE_X(X)
#define HK_ORIFICE_TURB_U(X) HK_ORIFICE_U(X)
#define HK_ORIFICE_TURB_Y(X) HK_ORIFICE_Y(X)
#define HK_ORIFICE_TURB_P(X) HK_ORIFICE_P(X)
#define HK_ORIFICE_TURB_D(X) HK_ORIFICE_D(X)
/** The turbulent orifice (4.1), odd in dp; same parameters (nu, Re_tr unused). */
HK_MODEL_DECLARE(orifice_turb, HK_ORIFICE_TURB);

/** Outputs (q) of orifice, uniform signature (hilkit compose); u = (p_1, p_2). */
static inline void hk_orifice_y(const hk_orifice *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                hk_real *y) {
  (void)x, (void)d;
  hk_real dp = hk_div(hk_sub(u[0], u[1]), p->pb);
  y[0] = hk_mul(p->ky, hk_hyd_orif_q(&p->o, HK_R(1), dp, NULL, NULL));
}

/** Outputs (q) of orifice_turb, uniform signature (hilkit compose); u = (p_1, p_2). */
static inline void hk_orifice_turb_y(const hk_orifice *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *y) {
  (void)x, (void)d;
  y[0] = hk_mul(p->ky, hk_hyd_turb_q(HK_R(1), hk_div(hk_sub(u[0], u[1]), p->pb)));
}

#endif
