/* voice_coil.h - voice coil actuator (loudspeaker), voltage and external force inputs.
 *
 * Book §3.7.10, eqs (3.197)-(3.201):
 *   lambda = L i + K_e x (3.197), F = K_e i, e = K_e x' (3.199),
 *   m x'' + b x' + k x = K_e i + F_e (3.200, with the external force F_e added),
 *   L di/dt = -R i - K_e x' + u (3.201).
 * Transfer function x/u = K_e/((L s + R)(m s^2 + b s + k) + K_e^2 s), static gain K_e/(R k).
 * Per-unit, with the rated voltage U_r (a scaling parameter only); xp, vp, ip are the states:
 *   i = i_b ip, i_b = U_r/R;  x = x_b xp, x_b = K_e i_b/k (the static deflection at U_r);
 *   x' = v_b vp, v_b = w_n x_b, w_n = sqrt(k/m):
 *   d(xp)/dt = w_n vp,  d(vp)/dt = w_n (ip - xp) - (b/m) vp + F_e/(m v_b),
 *   d(ip)/dt = u/(L i_b) - (R/L) ip - (K_e v_b/(L i_b)) vp,
 * so |xp|, |ip| <= 1 statically at |u| <= U_r (ranges +-1e3 for the guard).
 * States xp [base x_b m], vp [base v_b m/s], ip [base i_b A]; inputs u [V], F_e [N];
 * outputs x [m], i [A], F [N] (the coil force K_e i).
 * Energy W = L i^2/2 + m (x')^2/2 + k x^2/2, dW/dt = u i - R i^2 - b (x')^2 + F_e x'.
 * Hazards: the electrical pole R/L is far faster than sqrt(k/m) (stiff, like dc_motor): RK4 with
 * h <~ L/R, or rosenbrock2. Fixed point: R/L, 1/(L i_b), K_e v_b/(L i_b) must stay below 3e4
 * (init refuses naming the coefficient): a coil with L/R below ~0.1 ms needs the float build.
 */
#ifndef HK_VOICE_COIL_H
#define HK_VOICE_COIL_H

#include "actuators/act_util.h"
#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_voice_coil {
  hk_real wn;     /* sqrt(k/m) */
  hk_real b_m;    /* b/m */
  hk_real inv_mv; /* 1/(m v_b) */
  hk_real r_l;    /* R/L */
  hk_real inv_li; /* 1/(L i_b) */
  hk_real ke_l;   /* K_e v_b/(L i_b) */
  hk_pu_gain x_out, i_out, f_out;
  double m, k, l, xb, vb, ib; /* SI */
} hk_voice_coil;

/* The variables, once (hk_model.h). Nominal parameters: a woofer, 20 g cone, f_s = 50 Hz (k = 2000 N/m), Bl = 7 N/A,
 * 6 ohm, 1 mH, rated 10 V: x_b = 5.83 mm, i_b = 1.67 A, R/L = 6000 1/s. */
#define HK_VOICE_COIL_X(X)                                                                    \
  X(x, "m", -1e3, 1e3, 0, 1, HK_X_POS)      /* per-unit, base x_b = K_e U_r/(R k) (xscale) */ \
  X(xdot, "m/s", -1e3, 1e3, 0, 1, HK_X_VEL) /* per-unit, base v_b = sqrt(k/m) x_b */          \
  X(i, "A", -1e3, 1e3, 0, 1, HK_X_OTHER)    /* per-unit, base i_b = U_r/R */
#define HK_VOICE_COIL_U(X)     \
  X(u, "V", -1e4, 1e4, 0, 1)   \
  X(F_e, "N", -1e4, 1e4, 0, 1)
#define HK_VOICE_COIL_Y(X)   \
  X(x, "m", -1e3, 1e3, 0, 1) \
  X(i, "A", -1e4, 1e4, 0, 1) \
  X(F, "N", -1e4, 1e4, 0, 1)
#define HK_VOICE_COIL_P(X)     \
  X(m, "kg", 1e-6, 1e3, 0.02)  \
  X(b, "N s/m", 0, 1e6, 1.0)   \
  X(k, "N/m", 1e-3, 1e9, 2000) \
  X(R, "ohm", 1e-6, 1e6, 6)    \
  X(L, "H", 1e-9, 1e3, 1e-3)   \
  X(K_e, "N/A", 1e-6, 1e6, 7)  \
  X(U_r, "V", 1e-6, 1e6, 10)
#define HK_VOICE_COIL_D(X)
HK_MODEL_DECLARE(voice_coil, HK_VOICE_COIL);

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_voice_coil_y(const hk_voice_coil *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                   hk_real *y) {
  (void)d, (void)u;
  y[0] = hk_pu_gain_apply(p->x_out, x[0]);
  y[1] = hk_pu_gain_apply(p->i_out, x[2]);
  y[2] = hk_pu_gain_apply(p->f_out, x[2]);
}
/** Derivatives, uniform signature (hilkit compose). u = (u, F_e). */
static inline void hk_voice_coil_dx(const hk_voice_coil *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *dx) {
  (void)d;
  dx[0] = hk_mul(p->wn, x[1]);
  dx[1] = hk_madd(hk_msub(hk_mul(p->wn, hk_sub(x[2], x[0])), p->b_m, x[1]), p->inv_mv, u[1]);
  dx[2] = hk_msub(hk_msub(hk_mul(p->inv_li, u[0]), p->r_l, x[2]), p->ke_l, x[1]);
}

#endif
