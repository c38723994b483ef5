/* hyd_line.h - lumped hydraulic transmission line: a chain of N Helmholtz resonators.
 *
 * Book §4.6, eqs (4.279)-(4.295); Examples 67-69 (4.296)-(4.309); the single
 * resonator §4.6.2 (4.275)-(4.278) and §12.3.5. A line of length L, inner radius r_0 (A = pi
 * r_0^2), density rho, bulk modulus beta (c^2 = beta/rho) is cut into N volumes V_h = A h and
 * pipes of length h (inertance rho h/A, laminar friction F = rho B q, B = 8 nu/r_0^2 (4.160)):
 *   dp_i/dt     = beta/(A h) (q_{i-1} - q_i)                  (4.281)
 *   dq_{i-1}/dt = A/(rho h) (p_{i-1} - p_i) - B q_{i-1}        (4.282)
 * Three classes, one per causality (match the neighbours), sharing one
 * implementation; N = HK_HYD_LINE_N volumes, fixed at compile time (default 3, 1..7):
 *   hyd_line_imp  impedance (4.288)-(4.290): inputs q_in = q_0, q_out = q_N; states p_1, q_1,
 *                 p_2, ..., q_{N-1}, p_N (2N-1); outputs p_in = p_1, p_out = p_N; L = N h.
 *   hyd_line_adm  admittance (4.285)-(4.287): inputs p_in = p_0, p_out = p_{N+1}; states q_0,
 *                 p_1, q_1, ..., p_N, q_N (2N+1); outputs q_in = q_0, q_out = q_N; L = (N+1) h.
 *   hyd_line_hyb  hybrid (4.291)-(4.293): inputs p_in = p_0, q_out = q_N; states q_0, p_1, ...,
 *                 q_{N-1}, p_N (2N); outputs q_in = q_0, p_out = p_N; L = (N+1/2) h.
 * No feedthrough. Flows are positive from the inlet (x = 0) towards the outlet (x = L).
 * Per-unit (the per-unit convention of hk_model.h): ports and states alike in the hydraulic port scales of hyd_util.h:
 * pressures in units of 1 bar (unit "Pa", scale 1e5), range [-1000, 5000] p.u.; flows in units
 * of 1 L/min (unit "m^3/s", scale 1e-3/60), range +-1e4 p.u. These fixed bases keep the two
 * coefficients a_p = beta q_b/(A h p_b) and a_q = A p_b/(rho h q_b) balanced: a_p a_q = (c/h)^2
 * and a_p/a_q = (Z_0 q_b/p_b)^2 with Z_0 = rho c/A, about 3 for the book's line (Z_0 = 1.08e10).
 * Params: L [m], r_0 [m], rho [kg/m^3], beta [Pa], nu [m^2/s] (0: lossless). Nominal: the
 *   book's line: L = 20 m, r_0 = 6 mm, rho = 870, c = 1400 m/s (beta = rho c^2 =
 *   1.7052e9 Pa), nu = 8e-5 (B = 17.78 1/s).
 * Eigenvalues with the inputs held, omega_H = c/h (4.295), B = 0 [derived; tests/m_hydraulics_line]:
 *   impedance (closed ends):  0 and +-j 2 omega_H sin(k pi/(2N)),       k = 1..N-1;
 *   admittance (open ends):   0 and +-j 2 omega_H sin(k pi/(2(N+1))),   k = 1..N;
 *   hybrid:                   +-j 2 omega_H sin((2k-1) pi/(2(2N+1))),   k = 1..N;
 *   with B > 0 each pair becomes -B/2 +- j sqrt(w_k^2 - B^2/4) (the admittance zero: -B).
 * Storage: E = sum A h p_i^2/(2 beta) + sum rho h q_j^2/(2 A),
 *   E' = P_in - P_out - sum rho B h q_j^2/A, port powers p q at each end (the end volume's p in
 *   the impedance form, the imposed p in the admittance form). Fluid stored (mass/rho):
 *   sum A h p_i/beta, with d/dt = q_in - q_out in the impedance form (closed line: constant).
 * Hazards: the lossless chain has imaginary eigenvalues up to 2 c/h: no forward Euler; rk4 with
 *   2 (c/h) h_t <= 2.8 (CFL-like), trapezoid or implicit midpoint (energy kept), rosenbrock2.
 *   Fixed point: the coefficients are hk_scoef (16 significant bits; trans_util.h). The
 *   derivatives are a_p (q_{i-1} - q_i) and a_q (p_{i-1} - p_i): keep omega times the wave
 *   amplitude (p.u.) below 3e4 and state differences below 16383 p.u.; a_p, a_q or B above
 *   32767 (a short line with many sections) are refused at init, naming them. No cavitation floor: the line is linear about any
 *   pressure level; a pressure floor belongs to the adjacent volume (chamber).
 * Recommended: rk4 or rosenbrock2 with h_t <= h/c (e.g. 1e-4 s for the book's line, N = 3).
 */
#ifndef HK_HYD_LINE_H
#define HK_HYD_LINE_H

#include "hk_model.h"
#include "hydraulics/hyd_util.h"
#include "transmissions/trans_util.h"

#ifndef HK_HYD_LINE_N
/** Volumes in the chain (compile time). */
#define HK_HYD_LINE_N 3
#endif
#if HK_HYD_LINE_N < 1 || HK_HYD_LINE_N > 7 || 2 * HK_HYD_LINE_N + 1 > HK_MODEL_MAX_STATES
#error "HK_HYD_LINE_N must be 1..7 and 2N+1 must fit HK_MODEL_MAX_STATES"
#endif

/** Pressure base [Pa] of ports and states: the hydraulic port scale (1 bar, hyd_util.h). */
#define HK_HYD_LINE_PB HK_HYD_P_SCALE
/** Flow base [m^3/s] of ports and states: the hydraulic port scale (1 L/min, hyd_util.h). */
#define HK_HYD_LINE_QB HK_HYD_Q_SCALE

/** Causality of a line class. */
typedef enum hk_hyd_line_form { HK_HYD_LINE_IMP = 0, HK_HYD_LINE_ADM = 1, HK_HYD_LINE_HYB = 2 } hk_hyd_line_form;

/** Coefficients derived at init. The chain is z[0..2N+2] = p_0, q_0, p_1, q_1, ..., p_N, q_N,
 *  p_{N+1} (even: pressures, odd: flows); the states are z[s0 .. s0+nx-1], the inputs the two
 *  entries around them. */
typedef struct hk_hyd_line {
  hk_scoef a_p, a_q, b;     /* beta q_b/(A h p_b), A p_b/(rho h q_b), B = 8 nu/r_0^2 (full precision) */
  int form, s0, nx;         /* hk_hyd_line_form, first state's z index, state count */
  double vh_beta, lq, h_si; /* A h/beta, rho h/A (SI, energy), h */
} hk_hyd_line;

/** Instance types of the three classes (one layout). */
typedef hk_hyd_line hk_hyd_line_imp;
/** Admittance-form instance. */
typedef hk_hyd_line hk_hyd_line_adm;
/** Hybrid-form instance. */
typedef hk_hyd_line hk_hyd_line_hyb;

/* The variables, once (hk_model.h). States: list entries of the chain's flows q_i and pressures
 * p_i; HK_HYD_LINE_IN<k>_ is p_1, q_1, ..., q_{k-1}, p_k, the chain inside a line of k volumes. */
#define HK_HYD_LINE_XQ_(X, i) X(q_##i, "m^3/s", -1e4, 1e4, 0, HK_HYD_LINE_QB, HK_X_OTHER)
#define HK_HYD_LINE_XP_(X, i) X(p_##i, "Pa", -1000, 5000, 0, HK_HYD_LINE_PB, HK_X_OTHER)
#define HK_HYD_LINE_IN1_(X) HK_HYD_LINE_XP_(X, 1)
#define HK_HYD_LINE_IN2_(X) HK_HYD_LINE_IN1_(X) HK_HYD_LINE_XQ_(X, 1) HK_HYD_LINE_XP_(X, 2)
#define HK_HYD_LINE_IN3_(X) HK_HYD_LINE_IN2_(X) HK_HYD_LINE_XQ_(X, 2) HK_HYD_LINE_XP_(X, 3)
#define HK_HYD_LINE_IN4_(X) HK_HYD_LINE_IN3_(X) HK_HYD_LINE_XQ_(X, 3) HK_HYD_LINE_XP_(X, 4)
#define HK_HYD_LINE_IN5_(X) HK_HYD_LINE_IN4_(X) HK_HYD_LINE_XQ_(X, 4) HK_HYD_LINE_XP_(X, 5)
#define HK_HYD_LINE_IN6_(X) HK_HYD_LINE_IN5_(X) HK_HYD_LINE_XQ_(X, 5) HK_HYD_LINE_XP_(X, 6)
#define HK_HYD_LINE_IN7_(X) HK_HYD_LINE_IN6_(X) HK_HYD_LINE_XQ_(X, 6) HK_HYD_LINE_XP_(X, 7)
/* the inside for N = HK_HYD_LINE_N, and q_N (the admittance form's last state) */
#if HK_HYD_LINE_N == 1
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN1_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 1)
#elif HK_HYD_LINE_N == 2
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN2_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 2)
#elif HK_HYD_LINE_N == 3
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN3_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 3)
#elif HK_HYD_LINE_N == 4
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN4_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 4)
#elif HK_HYD_LINE_N == 5
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN5_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 5)
#elif HK_HYD_LINE_N == 6
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN6_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 6)
#else
#define HK_HYD_LINE_IN_(X) HK_HYD_LINE_IN7_(X)
#define HK_HYD_LINE_QN_(X) HK_HYD_LINE_XQ_(X, 7)
#endif
/* port signals: a flow or a pressure */
#define HK_HYD_LINE_UQ_(X, n) X(n, "m^3/s", -1e4, 1e4, 0, HK_HYD_LINE_QB)
#define HK_HYD_LINE_UP_(X, n) X(n, "Pa", -1000, 5000, 0, HK_HYD_LINE_PB)
/* parameters (SI), the same for the three forms; nominal: the book's line */
#define HK_HYD_LINE_P_(X)                           \
  X(L, "m", 1e-2, 1e5, 20.0)                        \
  X(r_0, "m", 1e-4, 0.5, 6e-3)                      \
  X(rho, "kg/m^3", 100, 2e4, 870.0)                 \
  X(beta, "Pa", 1e6, 1e11, 870.0 * 1400.0 * 1400.0) \
  X(nu, "m^2/s", 0, 1e-2, 8e-5)

/* Impedance form: flows in, end pressures out. */
#define HK_HYD_LINE_IMP_X(X) HK_HYD_LINE_IN_(X)
#define HK_HYD_LINE_IMP_U(X) HK_HYD_LINE_UQ_(X, q_in) HK_HYD_LINE_UQ_(X, q_out)
#define HK_HYD_LINE_IMP_Y(X) HK_HYD_LINE_UP_(X, p_in) HK_HYD_LINE_UP_(X, p_out)
#define HK_HYD_LINE_IMP_P(X) HK_HYD_LINE_P_(X)
#define HK_HYD_LINE_IMP_D(X)
/** Impedance form: flows in, end pressures out. */
HK_MODEL_DECLARE(hyd_line_imp, HK_HYD_LINE_IMP);

/* Admittance form: end pressures in, end flows out. */
#define HK_HYD_LINE_ADM_X(X) HK_HYD_LINE_XQ_(X, 0) HK_HYD_LINE_IN_(X) HK_HYD_LINE_QN_(X)
#define HK_HYD_LINE_ADM_U(X) HK_HYD_LINE_UP_(X, p_in) HK_HYD_LINE_UP_(X, p_out)
#define HK_HYD_LINE_ADM_Y(X) HK_HYD_LINE_UQ_(X, q_in) HK_HYD_LINE_UQ_(X, q_out)
#define HK_HYD_LINE_ADM_P(X) HK_HYD_LINE_P_(X)
#define HK_HYD_LINE_ADM_D(X)
/** Admittance form: end pressures in, end flows out. */
HK_MODEL_DECLARE(hyd_line_adm, HK_HYD_LINE_ADM);

/* Hybrid form: inlet pressure and outlet flow in; inlet flow and outlet pressure out. */
#define HK_HYD_LINE_HYB_X(X) HK_HYD_LINE_XQ_(X, 0) HK_HYD_LINE_IN_(X)
#define HK_HYD_LINE_HYB_U(X) HK_HYD_LINE_UP_(X, p_in) HK_HYD_LINE_UQ_(X, q_out)
#define HK_HYD_LINE_HYB_Y(X) HK_HYD_LINE_UQ_(X, q_in) HK_HYD_LINE_UP_(X, p_out)
#define HK_HYD_LINE_HYB_P(X) HK_HYD_LINE_P_(X)
#define HK_HYD_LINE_HYB_D(X)
/** Hybrid form: inlet pressure and outlet flow in; inlet flow and outlet pressure out. */
HK_MODEL_DECLARE(hyd_line_hyb, HK_HYD_LINE_HYB);

/** Outputs of any form: the first and last state (the line's free port variables). */
static inline void hk_hyd_line_y(const hk_hyd_line *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                 hk_real *y) {
  (void)d, (void)u;
  y[0] = x[0];
  y[1] = x[p->nx - 1];
}

/** Derivatives of any form: dz_k = c_k (z_{k-1} - z_{k+1}) - b_k z_k along the chain. */
static inline void hk_hyd_line_dx(const hk_hyd_line *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                  hk_real *dx) {
  (void)d;
  for (int i = 0; i < 2 * HK_HYD_LINE_N + 1 && i < p->nx; i++) {
    hk_real up = i == 0 ? u[0] : x[i - 1], dn = i == p->nx - 1 ? u[1] : x[i + 1];
    if ((p->s0 + i) % 2 == 0) /* a pressure: mass balance (4.281) */
      dx[i] = hk_scoef_mul(p->a_p, hk_sub(up, dn));
    else /* a flow: momentum balance with laminar friction (4.282) */
      dx[i] = hk_sub(hk_scoef_mul(p->a_q, hk_sub(up, dn)), hk_scoef_mul(p->b, x[i]));
  }
}

/** The uniform-signature wrappers of one form (hilkit compose): hk_hyd_line_<f>_y, _dx. */
#define HK_HYD_LINE_WRAP(f)                                                                            \
  static inline void hk_hyd_line_##f##_y(const hk_hyd_line_##f *p, const hk_real *x, const int32_t *d, \
                                         const hk_real *u, hk_real *y) {                                \
    hk_hyd_line_y(p, x, d, u, y);                                                                      \
  }                                                                                                    \
  static inline void hk_hyd_line_##f##_dx(const hk_hyd_line_##f *p, const hk_real *x, const int32_t *d, \
                                          const hk_real *u, hk_real *dx) {                              \
    hk_hyd_line_dx(p, x, d, u, dx);                                                                    \
  }
/** Impedance form: u = (q_in, q_out), y = (p_in, p_out). */
HK_HYD_LINE_WRAP(imp)
/** Admittance form: u = (p_in, p_out), y = (q_in, q_out). */
HK_HYD_LINE_WRAP(adm)
/** Hybrid form: u = (p_in, q_out), y = (q_in, p_out). */
HK_HYD_LINE_WRAP(hyb)

#endif
