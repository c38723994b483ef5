/* induction_motor.h - squirrel-cage induction motor, stator-frame "ab" model, voltage-fed.
 *
 * Book §3.10 (general AC machine §3.9), eqs (3.343)-(3.353) with the
 * errata applied ((3.349) reads R_R, not R_r; (3.346) ends in Im[i_S (lambda_R)^*]):
 *   di_a/dt = -a_i i_a + (R_R kappa/L_R) lambda_a + kappa w_e lambda_b + u_a/(sigma L_S)  (3.348)
 *   di_b/dt = -a_i i_b + (R_R kappa/L_R) lambda_b - kappa w_e lambda_a + u_b/(sigma L_S)  (3.349)
 *   dlambda_a/dt = -(R_R/L_R) lambda_a - w_e lambda_b + (R_R M/L_R) i_a                   (3.350)
 *   dlambda_b/dt = -(R_R/L_R) lambda_b + w_e lambda_a + (R_R M/L_R) i_b                   (3.351)
 *   J_m dw_m/dt = T - T_L - B_m w_m,   T = p mu (lambda_a i_b - lambda_b i_a)             (3.352)
 * with sigma = 1 - M^2/(L_S L_R), kappa = M/(sigma L_S L_R), mu = (2/3) M/L_R (3.353),
 * a_i = (L_R^2 R_S + M^2 R_R)/(L_R^2 L_S sigma) and the electrical speed w_e = p w_m: p pole
 * pairs multiply the torque by p and the speed in (3.348)-(3.351) (p = 1
 * is the book). Complex-vector scaling u^s = u_1 + u_2 e^{j gamma} + u_3 e^{j 2 gamma},
 * gamma = 120 deg (3.292): balanced phases of amplitude X give |x^s| = 1.5 X, and the
 * three-phase power is (2/3) Re(u^s i^s*).
 *
 * Why the stator frame: the flux-frame "dq" model (3.371)-(3.375) divides by |lambda_R| (3.364),
 * singular at zero flux, e.g. starting a de-energised machine. It is not the
 * plant: the dq quantities are outputs computed from the ab states, rho = atan2(lambda_b,
 * lambda_a), i_Sd + j i_Sq = i^s e^{-j rho}, |lambda_R| = Re(lambda^s e^{-j rho}); while
 * max(|lambda_a|, |lambda_b|) < HK_INDUCTION_MOTOR_FLUX_MIN lambda_b the angle is declared 0
 * (i_Sd = i_a, i_Sq = i_b, |lambda_R| = sqrt(lambda_a^2 + lambda_b^2)).
 *
 * Per-unit bases (the per-unit convention of hk_model.h): U_b [V] (rated stator voltage-vector
 * amplitude), I_b [A] (rated current), w_b [rad/s] (rated electrical frequency) are parameters
 * (nominal: a test machine, 100 V, 10 A, 2 pi 50 rad/s); lambda_b = U_b/w_b.
 * Time stays in seconds (the kernel's step), so per-unit derivatives are in p.u./s.
 *   state      base          range (p.u.)   nominal envelope
 *   i_a, i_b   I_b           +-1000         |i| <= ~10 (start-up inrush 3-8 p.u.)
 *   lam_a,b    lambda_b      +-100          |lambda| <= ~1.5
 *   w_m        1 rad/s (SI)  +-1e4          |p w_m| <= ~3 w_b
 *   theta      2 pi rad      [-0.5, 0.5]    rotor angle in turns, whole turns in d[0]
 * Why these bases fit Q15.16: the AC states oscillate at w_b, so their derivatives are about
 * w_b |x| ~ 314 |x| p.u./s at 50 Hz; the largest is the inrush slope of a de-energised machine,
 * di/dt = u/(sigma L_S I_b) = (U_b/(sigma L_S I_b)) u_pu = w_b u_pu/(sigma l_S) with the
 * per-unit transient inductance sigma l_S = sigma L_S w_b I_b/U_b (typically 0.05-0.3 p.u.):
 * below 6300 p.u./s at rated voltage for sigma l_S >= 0.05, where an SI current state of a small
 * machine would need 1e5-1e6 A/s. 1/(sigma L_S), the large coefficient (sigma ~
 * 0.05-0.1), enters only as 1/(sigma L_S I_b) on the SI voltage (10.3 for the test machine).
 * init refuses, naming the coefficient, any coefficient the build cannot hold, and refuses
 * (naming I_b) bases whose rated inrush slope U_b/(sigma L_S I_b) exceeds a quarter of the
 * range (headroom for a 4 x overvoltage). The speed stays in SI rad/s (the shaft's port unit):
 * the mechanical coefficient 1/J_m keeps its resolution there, whereas a per-unit speed would
 * multiply it by p/w_b. Products w_e lambda (rad/s x p.u.) need headroom at over-speed:
 * |p w_m| |lambda| < 32767.
 *
 * Ports (SI, scale 1): inputs u_a, u_b [V] (stator voltage vector, stator frame), T_L [N m];
 * outputs i_a, i_b [A], T [N m], lambda_R [Wb], rho [rad, turns], i_Sd, i_Sq [A], w_m [rad/s],
 * theta [rad, turns]. No output feeds through from an input (T depends on the states only).
 * hk_induction_motor_el_class is the electrical part alone (the same code): states i, lambda,
 * inputs u_a, u_b, w_m [rad/s], the seven electrical outputs, so a shaft model (inertia,
 * friction) outside the motor closes the loop without an algebraic loop.
 *
 * Energy ([derived, checked]; the book's (3.434)-(3.435) rescaled by 2/3):
 *   W = (sigma L_S |i_S|^2 + |lambda_R|^2/L_R)/3 + J_m w_m^2/2,
 *   dW/dt = (2/3)(u_a i_a + u_b i_b) - (2/3)(R_S |i_S|^2 + R_R |i_R|^2) - T_L w_m - B_m w_m^2,
 *   i_R = (lambda_R - M i_S)/L_R.
 * Hazards: stiff (transient stator time constant sigma L_S/(R_S + R_R M^2/L_R^2), ~5.7 ms for
 * the nominal machine, against tau_R = L_R/R_R ~ 0.1 s); the states are AC at the supply
 * frequency, so a fixed step accumulates phase error: use >= 50 steps per electrical period
 * (RK4 phase error ~ (w h)^5/120 per step). Recommended: rk4 with h <= 1e-4 s at 50 Hz (the
 * fast pole, -180 1/s for the nominal machine, is far inside rk4's |lambda h| < 2.8), or an
 * implicit method on the analytic partials (trapezoid; rosenbrock2 in double and float only: in
 * Q15.16 its product J k1 of the Jacobian (~1e3 1/s) and the stage slope (~1e3 p.u./s) saturates).
 * Fixed-point accuracy: the rotation terms w_e lambda multiply each state's rounding (half an
 * LSB, 7.6e-6 p.u.) by w_e, so steady-state torque and flux carry ~1e-3 relative error at 50 Hz
 * (measured: the current-fed torque within 6.3e-4 N m of 0.354 N m).
 */
#ifndef HK_INDUCTION_MOTOR_H
#define HK_INDUCTION_MOTOR_H

#include "hk_math.h"
#include "hk_model.h"

/** Below this flux (p.u. of lambda_b, max norm) the flux angle rho is declared 0. */
#define HK_INDUCTION_MOTOR_FLUX_MIN 0.01

/** Coefficients derived at init (per-unit states, SI ports, time in seconds). */
typedef struct hk_induction_motor {
  hk_real c_ii;   /* a_i [1/s] */
  hk_real c_il;   /* R_R kappa lambda_b/(L_R I_b) [1/s] */
  hk_real c_iw;   /* kappa lambda_b/I_b [1/rad], times w_e lambda */
  hk_real c_iu;   /* 1/(sigma L_S I_b) [1/(V s)] */
  hk_real c_ll;   /* R_R/L_R [1/s] */
  hk_real c_li;   /* R_R M I_b/(L_R lambda_b) [1/s] */
  hk_real k_t;    /* p mu lambda_b I_b [N m]: torque per p.u. flux-current product */
  hk_real inv_j;  /* 1/J_m [1/(kg m^2)] */
  hk_real b_j;    /* B_m/J_m [1/s] */
  hk_real k_tj;   /* k_t/J_m (partials) */
  hk_real i_b;    /* I_b [A]: current outputs */
  hk_real lam_b;  /* lambda_b [Wb]: flux output */
  hk_real c_th_r; /* 1/(2 pi) (partials) */
  hk_coef c_th;   /* 1/(2 pi) turns per rad, Q.32 in the fixed build: the angle integrates
                     it for minutes, so its rounding matters (Q15.16: 3.6e-5 relative) */
  int32_t p;      /* pole pairs */
  double sls, lr, m, rs, rr, j, bm, ib_si, lamb_si; /* SI, for energy, power and xscale */
} hk_induction_motor;

/** The electrical part alone shares the instance layout. */
typedef hk_induction_motor hk_induction_motor_el;

/* The variables, once (hk_model.h). The electrical part's lists open the motor's, so both classes share the
 * indices 0..3 of the states, 0..6 of the outputs (and the code behind them). The states are per-unit: their bases
 * come from xscale (I_b, lambda_b); the scales here are the nominal ones. Nominal parameters: the
 * test machine (energy check, 100 V at 50 Hz). */
#define HK_INDUCTION_MOTOR_EL_X(X)                    \
  X(i_a, "A", -1000, 1000, 0, 10, HK_X_OTHER)         \
  X(i_b, "A", -1000, 1000, 0, 10, HK_X_OTHER)         \
  X(lambda_a, "Wb", -100, 100, 0, 0.3183, HK_X_OTHER) \
  X(lambda_b, "Wb", -100, 100, 0, 0.3183, HK_X_OTHER)
#define HK_INDUCTION_MOTOR_EL_Y(X)     \
  X(i_a, "A", -1e4, 1e4, 0, 1)         \
  X(i_b, "A", -1e4, 1e4, 0, 1)         \
  X(T, "N m", -1e4, 1e4, 0, 1)         \
  X(lambda_R, "Wb", 0, 1e3, 0, 1)      \
  X(rho, "rad", -0.5, 0.5, 0, HK_TURN) \
  X(i_Sd, "A", -1e4, 1e4, 0, 1)        \
  X(i_Sq, "A", -1e4, 1e4, 0, 1)
#define HK_INDUCTION_MOTOR_P_ELEC_(X) \
  X(R_S, "ohm", 1e-6, 1e4, 1.0)       \
  X(R_R, "ohm", 1e-6, 1e4, 0.8)       \
  X(L_S, "H", 1e-9, 1e3, 0.1)         \
  X(L_R, "H", 1e-9, 1e3, 0.1)         \
  X(M, "H", 1e-9, 1e3, 0.095)
#define HK_INDUCTION_MOTOR_P_BASES_(X)           \
  X(U_b, "V", 1e-3, 1e6, 100.0)                  \
  X(I_b, "A", 1e-6, 1e6, 10.0)                   \
  X(w_b, "rad/s", 1e-3, 1e6, 314.15926535897932)

/* The motor: states i_a, i_b, lambda_a, lambda_b, w_m, theta; d[0] turns. */
#define HK_INDUCTION_MOTOR_X(X)                                                     \
  HK_INDUCTION_MOTOR_EL_X(X)                                                        \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL)                                        \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN, HK_X_POS) /* turns, whole turns in d[0] */
#define HK_INDUCTION_MOTOR_U(X)  \
  X(u_a, "V", -1e4, 1e4, 0, 1)   \
  X(u_b, "V", -1e4, 1e4, 0, 1)   \
  X(T_L, "N m", -1e4, 1e4, 0, 1)
#define HK_INDUCTION_MOTOR_Y(X)          \
  HK_INDUCTION_MOTOR_EL_Y(X)             \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)       \
  X(theta, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_INDUCTION_MOTOR_P(X)     \
  HK_INDUCTION_MOTOR_P_ELEC_(X)     \
  X(J_m, "kg m^2", 1e-9, 1e6, 0.02) \
  X(p, "1", 1, 64, 1)               \
  X(B_m, "N m s/rad", 0, 1e6, 0)    \
  HK_INDUCTION_MOTOR_P_BASES_(X)
#define HK_INDUCTION_MOTOR_D(X) X(rev)
HK_MODEL_DECLARE(induction_motor, HK_INDUCTION_MOTOR);

/* The electrical part alone: states i_a, i_b, lambda_a, lambda_b; inputs u_a, u_b, w_m. */
#define HK_INDUCTION_MOTOR_EL_U(X) \
  X(u_a, "V", -1e4, 1e4, 0, 1)     \
  X(u_b, "V", -1e4, 1e4, 0, 1)     \
  X(w_m, "rad/s", -1e4, 1e4, 0, 1)
#define HK_INDUCTION_MOTOR_EL_P(X) \
  HK_INDUCTION_MOTOR_P_ELEC_(X)    \
  X(p, "1", 1, 64, 1)              \
  HK_INDUCTION_MOTOR_P_BASES_(X)
#define HK_INDUCTION_MOTOR_EL_D(X)
HK_MODEL_DECLARE(induction_motor_el, HK_INDUCTION_MOTOR_EL);

/** Electrical derivatives (3.348)-(3.351); x = (i_a, i_b, lambda_a, lambda_b) per-unit. */
static inline void hk_induction_motor_el_core(const hk_induction_motor *p, const hk_real *x, hk_real u_a,
                                              hk_real u_b, hk_real w_m, hk_real *dx) {
  hk_real we = hk_muli(w_m, p->p);
  hk_real ra = hk_mul(we, x[3]), rb = hk_mul(we, x[2]); /* w_e lambda_b, w_e lambda_a */
  dx[0] = hk_add(hk_sub(hk_mul(p->c_iu, u_a), hk_mul(p->c_ii, x[0])),
                 hk_add(hk_mul(p->c_il, x[2]), hk_mul(p->c_iw, ra)));
  dx[1] = hk_add(hk_sub(hk_mul(p->c_iu, u_b), hk_mul(p->c_ii, x[1])),
                 hk_sub(hk_mul(p->c_il, x[3]), hk_mul(p->c_iw, rb)));
  dx[2] = hk_sub(hk_sub(hk_mul(p->c_li, x[0]), hk_mul(p->c_ll, x[2])), ra);
  dx[3] = hk_add(hk_sub(hk_mul(p->c_li, x[1]), hk_mul(p->c_ll, x[3])), rb);
}

/** Torque T = p mu (lambda_a i_b - lambda_b i_a) [N m] (3.352). */
static inline hk_real hk_induction_motor_torque(const hk_induction_motor *p, const hk_real *x) {
  return hk_mul(p->k_t, hk_sub(hk_mul(x[2], x[1]), hk_mul(x[3], x[0])));
}

/** The seven electrical outputs y = (i_a, i_b, T, lambda_R, rho, i_Sd, i_Sq), SI. */
static inline void hk_induction_motor_el_outputs(const hk_induction_motor *p, const hk_real *x, hk_real *y) {
  hk_real fm = HK_R(HK_INDUCTION_MOTOR_FLUX_MIN);
  y[0] = hk_mul(p->i_b, x[0]);
  y[1] = hk_mul(p->i_b, x[1]);
  y[2] = hk_induction_motor_torque(p, x);
  if (hk_lt(hk_abs(x[2]), fm) && hk_lt(hk_abs(x[3]), fm)) {
    /* no flux to orient to: the declared angle 0, the stator frame as the flux frame */
    y[3] = hk_mul(p->lam_b, hk_sqrt(hk_madd(hk_mul(x[2], x[2]), x[3], x[3])));
    y[4] = HK_R(0);
    y[5] = y[0];
    y[6] = y[1];
    return;
  }
  /* rotate by the flux angle instead of dividing by |lambda|: no 1/|lambda| anywhere, and in
   * fixed point the projection keeps the resolution the squares would lose at low flux */
  hk_real rho = hk_atan2(x[3], x[2]), c = hk_cos(rho), s = hk_sin(rho);
  y[3] = hk_mul(p->lam_b, hk_madd(hk_mul(x[2], c), x[3], s));
  y[4] = hk_coef_mul(p->c_th, rho);
  y[5] = hk_mul(p->i_b, hk_madd(hk_mul(x[0], c), x[1], s));
  y[6] = hk_mul(p->i_b, hk_msub(hk_mul(x[1], c), x[0], s));
}

/** Outputs of the motor, uniform signature: the electrical seven, then w_m, theta. */
static inline void hk_induction_motor_y(const hk_induction_motor *p, const hk_real *x, const int32_t *d,
                                        const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  hk_induction_motor_el_outputs(p, x, y);
  y[7] = x[4];
  y[8] = x[5];
}

/** Derivatives of the motor, uniform signature; u = (u_a, u_b, T_L). */
static inline void hk_induction_motor_dx(const hk_induction_motor *p, const hk_real *x, const int32_t *d,
                                         const hk_real *u, hk_real *dx) {
  (void)d;
  hk_induction_motor_el_core(p, x, u[0], u[1], x[4], dx);
  dx[4] = hk_msub(hk_mul(p->inv_j, hk_sub(hk_induction_motor_torque(p, x), u[2])), p->b_j, x[4]);
  dx[5] = hk_coef_mul(p->c_th, x[4]);
}

/** Outputs of the electrical part, uniform signature. */
static inline void hk_induction_motor_el_y(const hk_induction_motor_el *p, const hk_real *x, const int32_t *d,
                                           const hk_real *u, hk_real *y) {
  (void)d, (void)u;
  hk_induction_motor_el_outputs(p, x, y);
}

/** Derivatives of the electrical part, uniform signature; u = (u_a, u_b, w_m). */
static inline void hk_induction_motor_el_dx(const hk_induction_motor_el *p, const hk_real *x, const int32_t *d,
                                            const hk_real *u, hk_real *dx) {
  (void)d;
  hk_induction_motor_el_core(p, x, u[0], u[1], u[2], dx);
}

#endif
