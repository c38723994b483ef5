/* cylinder.h - hydraulic cylinder, single-rod or symmetric (double-rod), with end stops.
 *
 * Book §4.3.4, (4.81)-(4.85):
 *   (V1(x)/beta) p1' = -C_im (p1 - p2) - C_em p1 - A1 v + q1,   V1 = V10 + A1 x
 *   (V2(x)/beta) p2' = -C_im (p2 - p1) - C_em p2 + A2 v - q2,   V2 = V20 - A2 x
 *   m x'' = -B v + A1 p1 - A2 p2 - F_L + F_stop
 * single-rod: A1 = A_p, A2 = A_p - A_r (4.82); symmetric: A1 = A2 = A_p - A_r (4.81)
 * (hk_cylinder_sym_class, same implementation, its own parameter table). x = 0 is mid-stroke;
 * V10, V20 (including dead and line volume) are the volumes there.
 *
 * End stops (not in the book): beyond the stroke |x| > L/2 a
 * penetration-proportional (Hunt-Crossley type) spring-damper acts,
 *   F_stop = -max(0, delta (k_s + c_s v))   at the upper stop, delta = x - L/2 > 0,
 *   F_stop = +max(0, delta (k_s - c_s v))   at the lower stop, delta = -L/2 - x > 0,
 * so the force is zero at first contact (continuous in x: no mode logic, no chatter), it only
 * pushes out of the stop (the max: no sticking pull while the piston leaves it fast), and it
 * dissipates c_s delta v^2 >= 0. Its stored energy k_s delta^2/2 is part of energy(). The chamber
 * volumes are kept at or above half their end-of-stroke volume (V_i >= V_dead/2) while the
 * piston penetrates a stop, so beta/V stays bounded.
 *
 * States: p1, p2 [Pa] (per-unit p_s, [-2, 20]; single-rod intensification p2 ~ (A1/A2) p1 may
 *   exceed p_s), x [m] (per-unit of the stroke L, [-0.6, 0.6]), v [m/s] (scale 1),
 *   V_add [m^3] (fluid the floor clamp added, per-unit V10 p_s/beta; hyd_act_util.h).
 * Inputs: q1 (into chamber 1), q2 (out of chamber 2) [m^3/s] (base HK_HACT_Q_BASE), F_L [N].
 * Outputs: p1, p2 [Pa] (base HK_HACT_P_BASE), x [m], v [m/s], F [N] = A1 p1 - A2 p2.
 * Discrete: d[0] floor clamps (cavitation is not modelled: clamp, count, account).
 * Storage E = sum V_i(x) p_i^2/(2 beta) + m v^2/2 + k_s delta^2/2 with
 *   E' = p1 q1 - p2 q2 - F_L v - B v^2 - C_im dp^2 - C_em (p1^2 + p2^2) - c_s delta v^2
 *        + (p1^2 A1 - p2^2 A2) v/(2 beta)   (the moving-boundary term; no-pull clamp inactive)
 * w_h(x)^2 = (beta/m)(A1^2/V1(x) + A2^2/V2(x)); stiff toward the stroke ends and in the stops
 * (w = sqrt(k_s/m)): HK_ROSENBROCK2 in plants (analytic partials). Fixed point: the stop
 * stiffness k_s L/m and damping c_s L/m are applied as two factors each; their partials
 * (dv'/dx* = k_s L/m) exceed Q15.16 for stiff stops and saturate (counted) in the fixed build.
 */
#ifndef HK_CYLINDER_H
#define HK_CYLINDER_H

#include "hk_model.h"
#include "hydraulics/hyd_act_util.h"

/** Coefficients derived at init. */
typedef struct hk_cylinder {
  hk_real a1, a2;     /* beta q_B/(V_i0 p_s) */
  hk_real li1, li2;   /* beta C_im / V_i0 */
  hk_real le1, le2;   /* beta C_em / V_i0 */
  hk_real s1, s2;     /* beta A_i / (V_i0 p_s) [per m/s] */
  hk_real e1, e2;     /* A_i L / V_i0: volume ratio change per unit x* */
  hk_real m1, m2;     /* smallest volume ratio V_i/V_i0 (half the end-of-stroke volume) */
  hk_real il;         /* 1/L */
  hk_real f1, f2, bm, im; /* A_i p_s/m, B/m, 1/m */
  hk_real ksa, ksb, csa, csb; /* k_s L/m = ksa ksb, c_s L/m = csa csb (split to fit) */
  hk_real yf1, yf2, yp, yl;   /* A_i p_s [N], p_s/P_B, L */
  hk_real floor, r20; /* p_floor/p_s, V20/V10 */
  double V10, V20, A1, A2, L, beta, p_s, m, k_s; /* SI, for energy and xscale */
} hk_cylinder;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states. */
#define HK_CYLINDER_X(X)                                     \
  HK_HACT_X_P(X, p1, 0.3) /* base p_s (xscale) */            \
  HK_HACT_X_P(X, p2, 0.3)                                    \
  X(x, "m", -0.6, 0.6, 0, 1, HK_X_POS) /* base L (xscale) */ \
  X(v, "m/s", -100, 100, 0, 1, HK_X_VEL)                     \
  HK_HACT_X_VADD(X) /* base V10 p_s/beta (xscale) */
#define HK_CYLINDER_U(X)       \
  HK_HACT_U_Q(X, q1)           \
  HK_HACT_U_Q(X, q2)           \
  X(F_L, "N", -3e4, 3e4, 0, 1)
#define HK_CYLINDER_Y(X)       \
  HK_HACT_Y_P(X, p1, 30)       \
  HK_HACT_Y_P(X, p2, 30)       \
  X(x, "m", -100, 100, 0, 1)   \
  X(v, "m/s", -100, 100, 0, 1) \
  X(F, "N", -3e4, 3e4, 0, 1)
#define HK_CYLINDER_P(X)           \
  X(A_p, "m2", 1e-6, 1, 2e-3)      \
  X(A_r, "m2", 0, 1, 1e-3)         \
  X(L, "m", 1e-3, 20, 0.2)         \
  X(V10, "m3", 1e-8, 10, 3e-4)     \
  X(V20, "m3", 1e-8, 10, 2e-4)     \
  HK_HACT_P_BETA(X)                \
  X(C_im, "m3/(s Pa)", 0, 1e-6, 0) \
  X(C_em, "m3/(s Pa)", 0, 1e-6, 0) \
  X(m, "kg", 1e-3, 1e6, 10)        \
  X(B, "N s/m", 0, 1e7, 200)       \
  X(k_s, "N/m", 1, 1e12, 1e7)      \
  X(c_s, "N s/m2", 0, 1e12, 5e6)   \
  HK_HACT_P_PS(X)                  \
  HK_HACT_P_FLOOR(X)
#define HK_CYLINDER_D(X) X(clamps)
/** The single-rod class (A1 = A_p, A2 = A_p - A_r). */
HK_MODEL_DECLARE(cylinder, HK_CYLINDER);

/* the two classes differ only in what A_r means for the areas */
#define HK_CYLINDER_SYM_X(X) HK_CYLINDER_X(X)
#define HK_CYLINDER_SYM_U(X) HK_CYLINDER_U(X)
#define HK_CYLINDER_SYM_Y(X) HK_CYLINDER_Y(X)
#define HK_CYLINDER_SYM_P(X) HK_CYLINDER_P(X)
#define HK_CYLINDER_SYM_D(X) HK_CYLINDER_D(X)
/** The symmetric (double-rod) class (A1 = A2 = A_p - A_r). */
HK_MODEL_DECLARE(cylinder_sym, HK_CYLINDER_SYM);

/** Volume ratios V_i(x)/V_i0, kept at or above the minimum (inline helper). */
static inline void hk_cylinder_vol(const hk_cylinder *p, hk_real xs, hk_real *v1, hk_real *v2) {
  *v1 = hk_max(hk_madd(HK_R(1), p->e1, xs), p->m1);
  *v2 = hk_max(hk_msub(HK_R(1), p->e2, xs), p->m2);
}

/** End-stop acceleration F_stop/m [m/s^2] at (x*, v). */
static inline hk_real hk_cylinder_stop(const hk_cylinder *p, hk_real xs, hk_real v) {
  hk_real dh = hk_sub(xs, HK_R(0.5)), dl = hk_sub(HK_R(-0.5), xs);
  if (hk_gt(dh, HK_R(0))) {
    hk_real g = hk_add(hk_mul(hk_mul(dh, p->ksa), p->ksb), hk_mul(hk_mul(dh, p->csa), hk_mul(p->csb, v)));
    return hk_gt(g, HK_R(0)) ? hk_neg(g) : HK_R(0);
  }
  if (hk_gt(dl, HK_R(0))) {
    hk_real g = hk_sub(hk_mul(hk_mul(dl, p->ksa), p->ksb), hk_mul(hk_mul(dl, p->csa), hk_mul(p->csb, v)));
    return hk_gt(g, HK_R(0)) ? g : HK_R(0);
  }
  return HK_R(0);
}

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_cylinder_y(const hk_cylinder *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                 hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_mul(p->yp, x[0]);
  y[1] = hk_mul(p->yp, x[1]);
  y[2] = hk_mul(p->yl, x[2]);
  y[3] = x[3];
  y[4] = hk_sub(hk_mul(p->yf1, x[0]), hk_mul(p->yf2, x[1]));
}

/** Derivatives, uniform signature (hilkit compose). */
static inline void hk_cylinder_dx(const hk_cylinder *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *dx) {
  (void)d;
  hk_real v1, v2, dp = hk_sub(x[0], x[1]);
  hk_cylinder_vol(p, x[2], &v1, &v2);
  hk_real n1 = hk_sub(hk_sub(hk_sub(hk_mul(p->a1, u[0]), hk_mul(p->li1, dp)), hk_mul(p->le1, x[0])),
                      hk_mul(p->s1, x[3]));
  hk_real n2 = hk_sub(hk_add(hk_sub(hk_mul(p->li2, dp), hk_mul(p->a2, u[1])), hk_mul(p->s2, x[3])),
                      hk_mul(p->le2, x[1]));
  dx[0] = hk_div(n1, v1);
  dx[1] = hk_div(n2, v2);
  dx[2] = hk_mul(p->il, x[3]);
  dx[3] = hk_add(hk_sub(hk_sub(hk_sub(hk_mul(p->f1, x[0]), hk_mul(p->f2, x[1])), hk_mul(p->bm, x[3])),
                        hk_mul(p->im, u[2])),
                 hk_cylinder_stop(p, x[2], x[3]));
  dx[4] = HK_R(0);
}

#endif
