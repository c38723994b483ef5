/* hyd_util.h - what the hydraulic models (the book's ch. 4) share: the port scales,
 * the book's oil data and the regularised orifice (4.13) in per-unit variables.
 *
 * Ports (every hydraulic model uses these, so valves, chambers, actuators and lines connect):
 *   pressure   unit "Pa",    scale HK_HYD_P_SCALE = 1e5 (1.0 = 1 bar; Q15.16: +-32767 bar,
 *              resolution 1.5 Pa);
 *   flow       unit "m^3/s", scale HK_HYD_Q_SCALE = 1e-3/60 (1.0 = 1 L/min; Q15.16: +-32767
 *              L/min, resolution 2.5e-10 m^3/s);
 *   spool      unit "1",     scale 1: the opening x_v* = x_v/x_vmax of (4.33), in [-1, 1].
 * Inside a model pressures are per-unit of a parameter p_b (the nominal supply pressure p_s of
 * (4.33)) and flows per-unit of q_b = C_d A_m sqrt(p_b/rho) (the per-unit convention of hk_model.h), A_m the orifice's
 * full area (b x_vmax for a spool port).
 *
 * Regularised orifice (the book's §4.2.3, (4.13)-(4.14)) in these variables, with the opening
 * a = A/A_m >= 0 and the per-unit drop d = (p_up - p_down)/p_b, applied as an odd function of
 * d (a hazard: (4.13) is written for d >= 0 only):
 *   q* = sgn(d) a sqrt(2|d|)                       a|d| >= e   (turbulent, (4.1))
 *   q* = sgn(d) sqrt(e/2) sqrt(a) x (3 - x)         a|d| <  e,  x = a|d|/e   (laminar blend)
 * with the one constant e = F_tr/(A_m p_b), F_tr = 9 Re_tr^2 rho nu^2 pi/(32 C_d^2) (4.14)
 * (1.98804 N with the book's oil data). Both branches meet with equal value and slope at x = 1
 * and the slope at d = 0 is the laminar coefficient C_l of (4.5) (in per-unit: 3 sqrt(a) a/
 * sqrt(2e)). Never allocates; no libm.
 */
#ifndef HK_HYD_UTIL_H
#define HK_HYD_UTIL_H

#include "hk_math.h"
#include "model_util.h"

/* ---- port scales ---------------------------------------------------------------------- */

/** SI value of 1.0 on a pressure port: 1 bar [Pa]. */
#define HK_HYD_P_SCALE 1e5
/** SI value of 1.0 on a flow port: 1 L/min [m^3/s]. */
#define HK_HYD_Q_SCALE (1e-3 / 60.0)

/* ---- the book's oil (Ellman and Piche 1999) --------------------------------------------- */

/** Transition Reynolds number Re_tr. */
#define HK_HYD_RE_TR 1000.0
/** Density rho [kg/m^3]. */
#define HK_HYD_RHO 900.0
/** Kinematic viscosity nu [m^2/s] (30 cSt). */
#define HK_HYD_NU 30e-6
/** Discharge coefficient C_d. */
#define HK_HYD_CD 0.6

/** F_tr = 9 Re_tr^2 rho nu^2 pi/(32 C_d^2) [N] of (4.14) (init time, double). */
static inline double hk_hyd_ftr(double re_tr, double rho, double nu, double cd) {
  return 9.0 * re_tr * re_tr * rho * nu * nu * 3.14159265358979323846 / (32.0 * cd * cd);
}

/** Nominal flow q_b = C_d A_m sqrt(p_b/rho) [m^3/s] of (4.33) (init time, double). */
static inline double hk_hyd_qb(double cd, double a_m, double p_b, double rho) {
  return cd * a_m * hk_dsqrt(p_b / rho);
}

/* ---- regularised orifice in per-unit ----------------------------------------------------- */

/** Per-unit constants of one orifice family (one A_m, p_b and oil). */
typedef struct hk_hyd_orif {
  hk_real e;     /**< e = F_tr/(A_m p_b): a|d| at the laminar-turbulent transition */
  hk_real inv_e; /**< 1/e */
  hk_real c;     /**< sqrt(e/2): the laminar branch's gain */
} hk_hyd_orif;

/** Derive the constants from A_m [m^2], p_b [Pa] and the oil (SI); refuses (naming the
 *  coefficient) what the build cannot hold. */
static inline hk_status hk_hyd_orif_init(hk_hyd_orif *o, double a_m, double p_b, double re_tr, double rho,
                                         double nu, double cd, hk_msg *msg) {
  double e = hk_hyd_ftr(re_tr, rho, nu, cd) / (a_m * p_b);
  hk_status st = hk_coef_check(&o->e, e, "e = F_tr/(A_m p_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&o->inv_e, 1.0 / e, "1/e = A_m p_b/F_tr", msg);
  if (st == HK_OK) st = hk_coef_check(&o->c, hk_dsqrt(0.5 * e), "sqrt(e/2)", msg);
  return st;
}

/** Signed regularised flow q* (4.13) for opening a >= 0 and drop d; its partials in a and in d
 *  through dq_da and dq_dd when those are not NULL. */
static inline hk_real hk_hyd_orif_q(const hk_hyd_orif *o, hk_real a, hk_real d, hk_real *dq_da, hk_real *dq_dd) {
  bool neg = hk_lt(d, HK_R(0));
  hk_real ad = hk_abs(d), q, qa, qd;
  a = hk_max(a, HK_R(0));
  hk_real s = hk_mul(a, ad);
  if (hk_ge(s, o->e) && hk_gt(s, HK_R(0))) {
    hk_real r = hk_sqrt(hk_add(ad, ad)); /* sqrt(2|d|) > 0 here */
    q = hk_mul(a, r);
    qa = r;
    qd = hk_div(a, r);
  } else {
    hk_real x = hk_mul(s, o->inv_e), g = hk_mul(o->c, hk_sqrt(a));
    q = hk_mul(hk_mul(g, x), hk_sub(HK_R(3), x));
    /* dq/dd = g (a/e)(3 - 2x), dq/da = g (|d|/e)(4.5 - 2.5x) */
    qd = hk_mul(hk_mul(g, hk_mul(a, o->inv_e)), hk_msub(HK_R(3), HK_R(2), x));
    qa = hk_mul(hk_mul(g, hk_mul(ad, o->inv_e)), hk_msub(HK_R(4.5), HK_R(2.5), x));
  }
  if (dq_da) *dq_da = neg ? hk_neg(qa) : qa;
  if (dq_dd) *dq_dd = qd;
  return neg ? hk_neg(q) : q;
}

/** Signed turbulent flow q* = sgn(d) a sqrt(2|d|) of (4.1) (orifice_turb; infinite slope at d = 0: for
 *  analysis and the test of orifice, not for simulation of a node). */
static inline hk_real hk_hyd_turb_q(hk_real a, hk_real d) {
  hk_real q = hk_mul(hk_max(a, HK_R(0)), hk_sqrt(hk_add(hk_abs(d), hk_abs(d))));
  return hk_lt(d, HK_R(0)) ? hk_neg(q) : q;
}

/* ---- spool stops (servo_valve, flow_control) ------------------------------------------- */

/** Called from update: a spool at or beyond a stop of [lo, hi] is put on it and loses its
 *  outward velocity v (a hard, fully inelastic stop). Returns +1 at the upper stop, -1 at the
 *  lower, 0 between them. */
static inline int32_t hk_hyd_stop_hit(hk_real *x, hk_real *v, hk_real lo, hk_real hi) {
  if (hk_ge(*x, hi)) {
    *x = hi;
    if (hk_gt(*v, HK_R(0))) *v = HK_R(0);
    return 1;
  }
  if (hk_le(*x, lo)) {
    *x = lo;
    if (hk_lt(*v, HK_R(0))) *v = HK_R(0);
    return -1;
  }
  return 0;
}

/** The stop mode for d[]: +-1 (held: the model's derivatives are zero) while the spool rests
 *  on stop `side` (v == 0) and its net force `push` points outward; else 0. */
static inline int32_t hk_hyd_stop_hold(int32_t side, hk_real v, hk_real push) {
  if (!hk_eq(v, HK_R(0))) return 0;
  if (side > 0 && !hk_lt(push, HK_R(0))) return 1;
  if (side < 0 && !hk_gt(push, HK_R(0))) return -1;
  return 0;
}

#endif
