/* hk_integrator.h - fixed-step integrators (Egeland & Gravdahl ch. 14, tableaux with the
 * book's errata corrected).
 *
 * An integrator advances x' = f(x) by one step h with a bounded, known amount of work; there is
 * no step-size control and no rejected step. Implicit methods run at most `newton_max`
 * simplified-Newton iterations with the Jacobian frozen at the step's start and flag a step
 * that did not converge; a zero pivot raises a flag, never a crash. The Jacobian (and its
 * factorisation) can be reused across `jac_reuse` steps.
 *
 * States live in a 64-bit accumulator X (hk_acc) with an hk_real view x: in the fixed build
 * the small increments h*k are added to X exactly. In the floating builds X and x are one
 * array (pass the same pointer twice).
 *
 * Worst-case work per step (n states; J = one Jacobian: analytic, or n extra f by differences;
 * LU(m) = one dense LU of an m x m matrix; K = newton_max):
 *   method             f evals   Jacobians  LU        solves   book section
 *   euler              1         0          0         0        §14.3.1 (14.44)
 *   heun               2         0          0         0        §14.3.2 improved Euler (14.65-14.67)
 *   midpoint           2         0          0         0        §14.3.3 modified Euler (14.80-14.82)
 *   rk4                4         0          0         0        §14.4.4
 *   dopri5             7 (6 FSAL) 0         0         0        §14.7.1 Dormand-Prince 5(4), a76, b^7 corrected
 *   implicit_euler     1+K       1          LU(n)     K        §14.5.3 (14.125)
 *   trapezoid          1+K       1          LU(n)     K        §14.5.4 (14.130)
 *   implicit_midpoint  1+K       1          LU(n)     K        §14.5.5 (14.134), Gauss order 2
 *   radau3             1+2K      1          LU(2n)    K        §14.5.8 Radau IIA order 3
 *   rosenbrock2        2         1          LU(n)     2        §14.10 Wolfbrandt, L-stable, order 2
 *   verlet             3         0          0         0        Stormer-Verlet (velocity form), not in the book
 * The Jacobian and LU columns drop to 1/jac_reuse per step with reuse. f evals include the one
 * at the step's start (the Newton predictor and the base of finite differences). Implicit
 * methods iterate on the stage derivatives K (x1 = x + h sum b_i K_i), not on the increments,
 * so the fixed build keeps full resolution; a converged step may stop before K iterations.
 * Never allocates.
 */
#ifndef HK_INTEGRATOR_H
#define HK_INTEGRATOR_H

#include <stdbool.h>
#include <stdint.h>

#include "hk_config.h"
#include "hk_real.h"
#include "hk_status.h"

/* ---- methods -------------------------------------------------------------------------- */

/** The fixed-step methods. */
typedef enum hk_method {
  HK_EULER = 0,
  HK_HEUN,
  HK_MIDPOINT,
  HK_RK4,
  HK_DOPRI5,
  HK_IMPLICIT_EULER,
  HK_TRAPEZOID,
  HK_IMPLICIT_MIDPOINT,
  HK_RADAU3,
  HK_ROSENBROCK2,
  HK_VERLET,
  HK_METHOD_COUNT
} hk_method;

/** Bit of a method in a method mask. */
#define HK_M(m) (1u << (m))
/** Every method. */
#define HK_ALL_METHODS ((1u << HK_METHOD_COUNT) - 1u)
/** Methods that need a Jacobian. */
#define HK_IMPLICIT_METHODS                                                                   \
  (HK_M(HK_IMPLICIT_EULER) | HK_M(HK_TRAPEZOID) | HK_M(HK_IMPLICIT_MIDPOINT) | HK_M(HK_RADAU3) | \
   HK_M(HK_ROSENBROCK2))

/** Name of a method, e.g. "rk4". */
const char *hk_method_name(hk_method m);
/** Method by name, or -1. */
int hk_method_find(const char *name);
/** Classical order of a method. */
int hk_method_order(hk_method m);

/* ---- the problem ---------------------------------------------------------------------- */

/** Right-hand side: dx = f(x). */
typedef void (*hk_rhs_fn)(void *ctx, const hk_real *x, hk_real *dx);
/** Jacobian J = df/dx at x, row-major n x n. */
typedef void (*hk_jac_fn)(void *ctx, const hk_real *x, hk_real *jac);

/** State kinds for hk_ode.kind (the same values as hk_xkind in hk_model.h). */
#define HK_ODE_OTHER 0
#define HK_ODE_POS 1
#define HK_ODE_VEL 2

/** An autonomous ODE of n states. */
typedef struct hk_ode {
  void *ctx;            /**< passed to f and jac */
  int n;                /**< number of states, at most HK_MAX_STATES */
  hk_rhs_fn f;          /**< required */
  hk_jac_fn jac;        /**< optional: analytic Jacobian; NULL gives forward differences */
  const uint8_t *kind;  /**< per state an hk_xkind (Stormer-Verlet needs it); may be NULL */
} hk_ode;

/* ---- the integrator ------------------------------------------------------------------- */

/** Options; zero fields take the defaults. */
typedef struct hk_int_opts {
  int newton_max; /**< simplified-Newton iterations at most (default 6) */
  int jac_reuse;  /**< steps a Jacobian and its LU are kept (default 1: every step) */
} hk_int_opts;

/** Flags returned by a step. */
enum {
  HK_STEP_NEWTON_FAIL = 1u, /**< Newton did not converge within newton_max */
  HK_STEP_SINGULAR = 2u     /**< a zero pivot: the step kept the start state */
};

/** Integrator state and workspace (all static, sized by HK_MAX_STATES). */
typedef struct hk_integrator {
  hk_method method;
  int n;
  double h;
  int newton_max, jac_reuse;
  hk_coef ha[7][7], hb[7], he[7]; /* step-scaled tableau h*a, h*b, h*(b - b^) */
  hk_coef hg;                     /* h*gamma (Rosenbrock) or the Newton scale */
  hk_real newton_tol;
  hk_real jac_rowsum; /* largest row sum of |J| (the fixed build's Newton noise floor) */
  int jac_age;
  bool jac_valid, fsal_valid;
  /* status */
  uint32_t newton_nonconv; /**< steps whose Newton iteration did not converge */
  uint32_t singular;       /**< steps refused for a zero pivot */
  uint32_t jac_evals;      /**< Jacobian evaluations */
  uint32_t lu_count;       /**< factorisations */
  int last_iters;          /**< Newton iterations of the last step */
  hk_real err_est;         /**< Dormand-Prince embedded estimate of the last step, max norm */
  /* workspace */
  hk_real k[7][HK_MAX_STATES];
  hk_real tmp[HK_MAX_STATES], tmp2[HK_MAX_STATES];
  hk_real jac[HK_MAX_STATES * HK_MAX_STATES];
  hk_real lu[4 * HK_MAX_STATES * HK_MAX_STATES];
  hk_real z[2 * HK_MAX_STATES], r[2 * HK_MAX_STATES];
  int piv[2 * HK_MAX_STATES];
} hk_integrator;

/** Set up method m with step h for n states; refuses a bad h, n or method with a message. */
hk_status hk_int_init(hk_integrator *it, hk_method m, double h, int n, const hk_int_opts *opts,
                      hk_msg *msg);

/** Check that a problem suits the integrator (size, state kinds for Stormer-Verlet). */
hk_status hk_int_check(const hk_integrator *it, const hk_ode *ode, hk_msg *msg);

/** Advance X (and its view x) by one step; returns HK_STEP_* flags (0 on a clean step). */
unsigned hk_int_step(hk_integrator *it, const hk_ode *ode, hk_acc *X, hk_real *x);

/** Forget the cached Jacobian, LU and FSAL stage (after a parameter change or a reset). */
void hk_int_invalidate(hk_integrator *it);

/** Forget only the FSAL stage (after the inputs changed). */
static inline void hk_int_inputs_changed(hk_integrator *it) { it->fsal_valid = false; }

/* ---- inline RK4, shared by the run-time system and compile-time composed plants ---------- */

/** One classic RK4 step of n states with the step-scaled coefficients of an integrator set up
 *  for HK_RK4 (ha[1][0] = h/2, ha[3][2] = h, hb[0] = h/6), stages in the rows k[0..3],
 *  stage point in y. Final sum x + (h/6)(k1 + 2(k2 + k3) + k4). Inlined into a composed
 *  plant's step with its derivative function and with k and y on the caller's stack (so the
 *  compiler knows they alias nothing), this is the whole cost of modularity. (Rows of
 *  HK_MAX_STATES rather than a packed 4n array: gcc's SLP vectoriser then makes no 16-byte
 *  loads across scalar stores, whose store-forwarding stalls cost 1.7x in time.) */
static inline void hk_rk4_inline(const hk_integrator *it, hk_rhs_fn f, void *ctx, int n, hk_acc *X,
                                 hk_real *x, hk_real (*k)[HK_MAX_STATES], hk_real *y) {
  const hk_coef h2 = it->ha[1][0], h1 = it->ha[3][2], b = it->hb[0];
  hk_real *k1 = k[0], *k2 = k[1], *k3 = k[2], *k4 = k[3];
  f(ctx, x, k1);
  for (int q = 0; q < n; q++) y[q] = hk_coef_madd(x[q], h2, k1[q]);
  f(ctx, y, k2);
  for (int q = 0; q < n; q++) y[q] = hk_coef_madd(x[q], h2, k2[q]);
  f(ctx, y, k3);
  for (int q = 0; q < n; q++) y[q] = hk_coef_madd(x[q], h1, k3[q]);
  f(ctx, y, k4);
  for (int q = 0; q < n; q++) {
#if HK_ACC_IS_REAL
    (void)X;
    x[q] = x[q] + b * (k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
#elif HK_SCALAR == HK_SCALAR_FLOAT
    /* the same weighted sum, added to the compensated accumulator */
    X[q] = hk_acc_madd(X[q], b, k1[q] + HK_R(2) * (k2[q] + k3[q]) + k4[q]);
    x[q] = hk_acc_real(X[q]);
#else
    /* the weighted sum is exact in 64 bits; |b| < 1/6 keeps b*s below 2^63 */
    int64_t s = (int64_t)k1[q].v + 2 * ((int64_t)k2[q].v + k3[q].v) + k4[q].v;
    X[q].v = hk__acc_sat(X[q].v + hk__rsh(b.v * s, HK_FIX_FRAC));
    x[q] = hk_acc_real(X[q]);
#endif
  }
}

#endif
