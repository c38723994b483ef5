/* shaft_chain.h - motor inertia followed by a chain of N elastically coupled inertias: a motor
 * with several resonances in its load.
 *
 * Book §3.5.6, eqs (3.98)-(3.106); (1.121)-(1.128). Element i = 1..N is the
 * two-port (3.102)-(3.104): an elastic coupling K_i, D_i from body i-1 to body i, and the
 * inertia J_i; body 0 is the motor (J_0 = J_m):
 *   T_i = K_i (theta_{i-1} - theta_i) + D_i (w_{i-1} - w_i)      (3.104), i = 1..N
 *   J_0 dw_0/dt = T_m - T_1,   J_i dw_i/dt = T_i - T_{i+1},   T_{N+1} = T_e
 *   d/dt (theta_{i-1} - theta_i) = w_{i-1} - w_i                  (3.103)
 * Sign convention: T_up = K (theta_up - theta_down) + D (w_up - w_down),
 * the torque of a coupling on its downstream body (and the reaction on its upstream body), and
 * the deflection dth_i = theta_{i-1} - theta_i. The two-mass model (two_mass.h) keeps the
 * book's theta_e = theta_L - theta_m = -dth_1 of (3.73); its T_s is this T_1.
 * N = HK_SHAFT_CHAIN_N inertias after the motor, fixed at compile time (default 3, 1..7);
 * every loop runs N times. Layout, element by element:
 *   states  w_0; then w_i [rad/s] (base 1), dth_i [rad] (base 1/K_i: the per-unit state is the
 *           spring torque K_i dth_i in N m), range +-1e4 p.u.;
 *   inputs  T_m [N m] (on the motor), T_e [N m] (external load torque on body N);
 *   outputs w_0; then w_i [rad/s], T_i [N m]. No feedthrough;
 *   params  J_0; then J_i [kg m^2] > 0, K_i [N m/rad] > 0, D_i [N m s/rad] >= 0.
 *   Nominal J = 1, K = 0.5, D = 0.01: with N = 1 the book's Figure 3.11 two-mass case.
 * Storage (3.105): V = sum J_i w_i^2/2 + sum K_i dth_i^2/2, V' = w_0 T_m - w_N T_e -
 *   sum D_i (w_{i-1} - w_i)^2 (3.106): T_m -> w_0 is passive for every N, and for small damping
 *   the zeros and poles of w_0/T_m interlace along the imaginary axis.
 * Hazards: N lightly damped pairs up to the highest chain frequency w_max: rk4 with
 *   w_max h <= 0.5, trapezoid or implicit midpoint (energy kept), rosenbrock2 when stiff.
 * Fixed point: 1/J_i, K_i, D_i are hk_scoef, refused above 3e4 (the refusal names them).
 * No absolute angle: attach a rigid_shaft-style wrapped angle outside if one is needed.
 */
#ifndef HK_SHAFT_CHAIN_H
#define HK_SHAFT_CHAIN_H

#include "hk_model.h"
#include "transmissions/trans_util.h"

#ifndef HK_SHAFT_CHAIN_N
/** Inertias after the motor (compile time). */
#define HK_SHAFT_CHAIN_N 3
#endif
#if HK_SHAFT_CHAIN_N < 1 || HK_SHAFT_CHAIN_N > 7 || 2 * HK_SHAFT_CHAIN_N + 1 > HK_MODEL_MAX_STATES || \
    2 * HK_SHAFT_CHAIN_N + 1 > HK_MODEL_MAX_OUTPUTS
#error "HK_SHAFT_CHAIN_N must be 1..7 and fit HK_MODEL_MAX_STATES/OUTPUTS"
#endif

/** Coefficients derived at init (index i = body or coupling; coupling 0 unused). */
typedef struct hk_shaft_chain {
  hk_scoef inv_j[HK_SHAFT_CHAIN_N + 1], k[HK_SHAFT_CHAIN_N + 1], d[HK_SHAFT_CHAIN_N + 1];
  double j[HK_SHAFT_CHAIN_N + 1], k_si[HK_SHAFT_CHAIN_N + 1]; /* SI, energy and bases */
} hk_shaft_chain;

/** E(a, i) for i = 1..HK_SHAFT_CHAIN_N: the elements of the chain, for the lists below. */
#define HK_SC_E1_(E, a) E(a, 1)
#define HK_SC_E2_(E, a) HK_SC_E1_(E, a) E(a, 2)
#define HK_SC_E3_(E, a) HK_SC_E2_(E, a) E(a, 3)
#define HK_SC_E4_(E, a) HK_SC_E3_(E, a) E(a, 4)
#define HK_SC_E5_(E, a) HK_SC_E4_(E, a) E(a, 5)
#define HK_SC_E6_(E, a) HK_SC_E5_(E, a) E(a, 6)
#define HK_SC_E7_(E, a) HK_SC_E6_(E, a) E(a, 7)
#if HK_SHAFT_CHAIN_N == 1
#define HK_SC_ELEMS_(E, a) HK_SC_E1_(E, a)
#elif HK_SHAFT_CHAIN_N == 2
#define HK_SC_ELEMS_(E, a) HK_SC_E2_(E, a)
#elif HK_SHAFT_CHAIN_N == 3
#define HK_SC_ELEMS_(E, a) HK_SC_E3_(E, a)
#elif HK_SHAFT_CHAIN_N == 4
#define HK_SC_ELEMS_(E, a) HK_SC_E4_(E, a)
#elif HK_SHAFT_CHAIN_N == 5
#define HK_SC_ELEMS_(E, a) HK_SC_E5_(E, a)
#elif HK_SHAFT_CHAIN_N == 6
#define HK_SC_ELEMS_(E, a) HK_SC_E6_(E, a)
#else
#define HK_SC_ELEMS_(E, a) HK_SC_E7_(E, a)
#endif

/* The variables, once (hk_model.h): body 0, then element i's entries; the counts follow
 * HK_SHAFT_CHAIN_N. */
#define HK_SC_XE_(X, i) X(w_##i, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL) X(dth_##i, "rad", -1e4, 1e4, 0, 1, HK_X_POS)
#define HK_SC_YE_(X, i) X(w_##i, "rad/s", -1e4, 1e4, 0, 1) X(T_##i, "N m", -1e4, 1e4, 0, 1)
#define HK_SC_PE_(X, i)                                                                                       \
  X(J_##i, "kg m^2", 1e-12, 1e6, 1.0) X(K_##i, "N m/rad", 1e-9, 1e9, 0.5) X(D_##i, "N m s/rad", 0, 1e9, 0.01)
#define HK_SHAFT_CHAIN_X(X) X(w_0, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL) HK_SC_ELEMS_(HK_SC_XE_, X)
#define HK_SHAFT_CHAIN_U(X)      \
  X(T_m, "N m", -1e4, 1e4, 0, 1) \
  X(T_e, "N m", -1e4, 1e4, 0, 1)
#define HK_SHAFT_CHAIN_Y(X) X(w_0, "rad/s", -1e4, 1e4, 0, 1) HK_SC_ELEMS_(HK_SC_YE_, X)
#define HK_SHAFT_CHAIN_P(X) X(J_0, "kg m^2", 1e-12, 1e6, 1.0) HK_SC_ELEMS_(HK_SC_PE_, X)
#define HK_SHAFT_CHAIN_D(X)
HK_MODEL_DECLARE(shaft_chain, HK_SHAFT_CHAIN);

/** Speed of body i (0 = motor) in the state vector. */
#define HK_SC_W(x, i) ((i) == 0 ? (x)[0] : (x)[2 * (i) - 1])

/** Coupling torques t[1..N] from the state; t[0] = T_m and t[N+1] = T_e from u. */
static inline void hk_shaft_chain_torques(const hk_shaft_chain *p, const hk_real *x, const hk_real *u, hk_real *t) {
  t[0] = u[0];
  for (int i = 1; i <= HK_SHAFT_CHAIN_N; i++)
    t[i] = hk_add(x[2 * i], hk_scoef_mul(p->d[i], hk_sub(HK_SC_W(x, i - 1), x[2 * i - 1])));
  t[HK_SHAFT_CHAIN_N + 1] = u[1];
}

/** Outputs, uniform signature (hilkit compose): w_0, then w_i, T_i. */
static inline void hk_shaft_chain_y(const hk_shaft_chain *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *y) {
  hk_real t[HK_SHAFT_CHAIN_N + 2];
  (void)d;
  hk_shaft_chain_torques(p, x, u, t);
  y[0] = x[0];
  for (int i = 1; i <= HK_SHAFT_CHAIN_N; i++) y[2 * i - 1] = x[2 * i - 1], y[2 * i] = t[i];
}
/** Derivatives, uniform signature (hilkit compose); u = (T_m, T_e). */
static inline void hk_shaft_chain_dx(const hk_shaft_chain *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *dx) {
  hk_real t[HK_SHAFT_CHAIN_N + 2];
  (void)d;
  hk_shaft_chain_torques(p, x, u, t);
  dx[0] = hk_scoef_mul(p->inv_j[0], hk_sub(t[0], t[1]));
  for (int i = 1; i <= HK_SHAFT_CHAIN_N; i++) {
    dx[2 * i - 1] = hk_scoef_mul(p->inv_j[i], hk_sub(t[i], t[i + 1]));
    dx[2 * i] = hk_scoef_mul(p->k[i], hk_sub(HK_SC_W(x, i - 1), x[2 * i - 1]));
  }
}

#endif
