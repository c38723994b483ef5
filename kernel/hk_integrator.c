/* hk_integrator.c - fixed-step integrators. Tableaux from the book's ch. 14 (errata corrected). */
#include "hk_integrator.h"

#include <string.h>

#include "hk_linalg.h"

/* methods compiled into this build (HK_METHODS in hk_config.h): the others fold away */
#define HAS(m) ((HK_METHODS >> (m)) & 1u)

static const char *const method_names[HK_METHOD_COUNT] = {
    "euler",          "heun",      "midpoint",          "rk4",    "dopri5",      "implicit_euler",
    "trapezoid",      "implicit_midpoint", "radau3", "rosenbrock2", "verlet"};
static const int method_orders[HK_METHOD_COUNT] = {1, 2, 2, 4, 5, 1, 2, 2, 3, 2, 2};

const char *hk_method_name(hk_method m) {
  return (unsigned)m < HK_METHOD_COUNT ? method_names[m] : "?";
}

int hk_method_find(const char *name) {
  for (int i = 0; i < HK_METHOD_COUNT; i++)
    if (strcmp(method_names[i], name) == 0) return i;
  return -1;
}

int hk_method_order(hk_method m) { return (unsigned)m < HK_METHOD_COUNT ? method_orders[m] : 0; }

/* ---- tableaux ---- */

/* Dormand-Prince 5(4), §14.7.1 with a76 = 11/84 and b^7 = 1/40 restored (errata 2, 3) */
static const double dp_a[7][6] = {
    {0},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
static const double dp_b[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
static const double dp_bh[7] = {5179.0 / 57600,    0,     7571.0 / 16695, 393.0 / 640,
                                -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};

/* Radau IIA order 3, §14.5.8 */
static const double radau_a[2][2] = {{5.0 / 12, -1.0 / 12}, {3.0 / 4, 1.0 / 4}};

/* Wolfbrandt, §14.10: gamma = 1/(2 + sqrt 2) = 1 - 1/sqrt 2 */
#define ROS_GAMMA 0.29289321881345247560

/* the explicit tableaux of at most 4 stages (Dormand-Prince has its own arrays) */
typedef struct erk_tab {
  int s;
  double a[4][3], b[4];
} erk_tab;

static const erk_tab tab_euler = {1, {{0}}, {1}};
static const erk_tab tab_heun = {2, {{0}, {1}}, {0.5, 0.5}};
static const erk_tab tab_midpoint = {2, {{0}, {0.5}}, {0, 1}};
/* hk_rk4_inline uses hb[0] = h/6 with the weights 1, 2, 2, 1 */
static const erk_tab tab_rk4 = {4, {{0}, {0.5}, {0, 0.5}, {0, 0, 1}}, {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6}};

static hk_real newton_tol(void) {
#if HK_SCALAR == HK_SCALAR_DOUBLE
  return HK_R(1e-13);
#elif HK_SCALAR == HK_SCALAR_FLOAT
  return HK_R(1e-6);
#else
  return (hk_real){2}; /* 2 LSB */
#endif
}

/* a coefficient that must fit the build's step-scaled range */
static hk_status coef(hk_coef *out, double v, hk_msg *msg) {
  if (!(v < HK_COEF_LIMIT && v > -HK_COEF_LIMIT)) {
    hk_msgf(msg, "step h: h times a method coefficient is %g, outside the %s build's limit %g", v,
            HK_SCALAR_NAME, HK_COEF_LIMIT);
    return HK_EINVAL;
  }
  *out = hk_coef_of(v);
  return HK_OK;
}

hk_status hk_int_init(hk_integrator *it, hk_method m, double h, int n, const hk_int_opts *opts,
                      hk_msg *msg) {
  memset(it, 0, sizeof *it);
  if ((unsigned)m >= HK_METHOD_COUNT) {
    hk_msgf(msg, "method %d: unknown (0..%d)", (int)m, HK_METHOD_COUNT - 1);
    return HK_EMETHOD;
  }
  if (!HAS(m)) {
    hk_msgf(msg, "method %s is not compiled into this build (HK_METHODS = 0x%x)", method_names[m],
            (unsigned)HK_METHODS);
    return HK_EMETHOD;
  }
  if (!(h > 0) || h - h != 0) {
    hk_msgf(msg, "step h = %g: must be positive and finite", h);
    return HK_EINVAL;
  }
  if (n < 1 || n > HK_MAX_STATES) {
    hk_msgf(msg, "states n = %d: must be in [1, %d] (HK_MAX_STATES)", n, HK_MAX_STATES);
    return HK_ENOSPACE;
  }
  it->method = m;
  it->n = n;
  it->h = h;
  it->newton_max = opts && opts->newton_max > 0 ? opts->newton_max : 6;
  it->jac_reuse = opts && opts->jac_reuse > 0 ? opts->jac_reuse : 1;
  it->newton_tol = newton_tol();
  const erk_tab *t = NULL;
  hk_status st = HK_OK;
  switch (m) {
  case HK_EULER: t = HAS(HK_EULER) ? &tab_euler : NULL; break;
  case HK_HEUN: t = HAS(HK_HEUN) ? &tab_heun : NULL; break;
  case HK_MIDPOINT: t = HAS(HK_MIDPOINT) ? &tab_midpoint : NULL; break;
  case HK_RK4: t = HAS(HK_RK4) ? &tab_rk4 : NULL; break;
  case HK_DOPRI5:
    for (int i = 0; i < 7 && st == HK_OK && HAS(HK_DOPRI5); i++) {
      for (int j = 0; j < i && st == HK_OK; j++) st = coef(&it->ha[i][j], h * dp_a[i][j], msg);
      if (st == HK_OK) st = coef(&it->hb[i], h * dp_b[i], msg);
      if (st == HK_OK) st = coef(&it->he[i], h * (dp_b[i] - dp_bh[i]), msg);
    }
    break;
  case HK_IMPLICIT_EULER: st = coef(&it->hg, h, msg); break;
  case HK_TRAPEZOID:
  case HK_IMPLICIT_MIDPOINT: st = coef(&it->hg, h / 2, msg); break;
  case HK_RADAU3:
    for (int i = 0; i < 2 && st == HK_OK; i++)
      for (int j = 0; j < 2 && st == HK_OK; j++) st = coef(&it->ha[i][j], h * radau_a[i][j], msg);
    break;
  case HK_ROSENBROCK2:
    st = coef(&it->hg, h * ROS_GAMMA, msg);
    if (st == HK_OK) st = coef(&it->ha[1][0], h * 2.0 / 3.0, msg);
    if (st == HK_OK) st = coef(&it->ha[2][0], -h * 4.0 * ROS_GAMMA / 3.0, msg);
    if (st == HK_OK) st = coef(&it->hb[0], h / 4, msg);
    if (st == HK_OK) st = coef(&it->hb[1], h * 3.0 / 4, msg);
    break;
  case HK_VERLET:
    st = coef(&it->hg, h / 2, msg);
    if (st == HK_OK) st = coef(&it->hb[0], h, msg);
    break;
  default: break;
  }
  if (t != NULL)
    for (int i = 0; i < t->s && st == HK_OK; i++) {
      for (int j = 0; j < i && st == HK_OK; j++) st = coef(&it->ha[i][j], h * t->a[i][j], msg);
      if (st == HK_OK) st = coef(&it->hb[i], h * t->b[i], msg);
    }
  return st;
}

hk_status hk_int_check(const hk_integrator *it, const hk_ode *ode, hk_msg *msg) {
  if (ode->n != it->n || ode->f == NULL) {
    hk_msgf(msg, "integrator set up for %d states, problem has %d (or no f)", it->n, ode->n);
    return HK_EINVAL;
  }
  if (it->method == HK_VERLET) {
    int npos = 0, nvel = 0;
    for (int q = 0; q < ode->n && ode->kind; q++) {
      npos += ode->kind[q] == HK_ODE_POS;
      nvel += ode->kind[q] == HK_ODE_VEL;
    }
    if (ode->kind == NULL || npos + nvel != ode->n || npos == 0 || nvel == 0) {
      hk_msgf(msg, "method verlet: every state must be a position or a velocity (%d of %d are)",
              npos + nvel, ode->n);
      return HK_EMETHOD;
    }
  }
  return HK_OK;
}

void hk_int_invalidate(hk_integrator *it) {
  it->jac_valid = false;
  it->fsal_valid = false;
}

/* ---- helpers ---- */

static bool coef_nz(hk_coef c) {
#if HK_SCALAR != HK_SCALAR_FIXED
  return c != 0;
#else
  return c.v != 0;
#endif
}

/* X += sum_j c[j] k[j] over s stages (zero coefficients skipped), then x = view of X: the one
 * place a step's result enters the accumulator, exact in fixed point */
static void accumulate(int n, hk_acc *X, hk_real *x, int s, const hk_coef *c, const hk_real *const *k) {
  (void)X;
  for (int q = 0; q < n; q++) {
#if HK_ACC_IS_REAL
    hk_acc a = x[q];
#else
    hk_acc a = X[q];
#endif
    for (int j = 0; j < s; j++)
      if (coef_nz(c[j])) a = hk_acc_madd(a, c[j], k[j][q]);
#if HK_ACC_IS_REAL
    x[q] = a;
#else
    X[q] = a;
    x[q] = hk_acc_real(a);
#endif
  }
}

/* X += sum_j hb[j] k[j] */
static void finish(const hk_integrator *it, int s, int n, hk_acc *X, hk_real *x) {
  const hk_real *k[7];
  for (int j = 0; j < s; j++) k[j] = it->k[j];
  accumulate(n, X, x, s, it->hb, k);
}

/* generic explicit RK on the step-scaled tableau */
static void erk(hk_integrator *it, const hk_ode *ode, int s, bool reuse_k1, const hk_real *x) {
  int n = it->n;
  if (!reuse_k1) ode->f(ode->ctx, x, it->k[0]);
  for (int i = 1; i < s; i++) {
    for (int q = 0; q < n; q++) {
      hk_real y = x[q];
      for (int j = 0; j < i; j++)
        if (coef_nz(it->ha[i][j])) y = hk_coef_madd(y, it->ha[i][j], it->k[j][q]);
      it->tmp[q] = y;
    }
    ode->f(ode->ctx, it->tmp, it->k[i]);
  }
}

static hk_real fd_delta(hk_real xj) {
#if HK_SCALAR == HK_SCALAR_DOUBLE
  return HK_R(1.4901161193847656e-08) * (HK_R(1) + hk_abs(xj));
#elif HK_SCALAR == HK_SCALAR_FLOAT
  return HK_R(3.4526698e-4) * (HK_R(1) + hk_abs(xj));
#else
  return hk_mul(HK_R(1.0 / 256.0), hk_add(HK_R(1), hk_abs(xj)));
#endif
}

/* J = df/dx at x; f0 = f(x) already computed */
static void jacobian(hk_integrator *it, const hk_ode *ode, const hk_real *x, const hk_real *f0) {
  int n = it->n;
  it->jac_evals++;
  if (ode->jac != NULL) {
    ode->jac(ode->ctx, x, it->jac);
    return;
  }
  hk_real *xp = it->tmp2, *fp = it->k[6];
  for (int q = 0; q < n; q++) xp[q] = x[q];
  for (int j = 0; j < n; j++) {
    hk_real d = fd_delta(x[j]);
    xp[j] = hk_add(x[j], d);
    d = hk_sub(xp[j], x[j]); /* the step actually taken */
    ode->f(ode->ctx, xp, fp);
    for (int i = 0; i < n; i++) it->jac[i * n + j] = hk_div(hk_sub(fp[i], f0[i]), d);
    xp[j] = x[j];
  }
}

/* lu = I - c*J (n x n); returns 0 or a singular flag */
static unsigned factor_simple(hk_integrator *it, hk_coef c) {
  int n = it->n;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      hk_real v = hk_neg(hk_coef_mul(c, it->jac[i * n + j]));
      it->lu[i * n + j] = i == j ? hk_add(HK_R(1), v) : v;
    }
  it->lu_count++;
  return hk_lu_factor(it->lu, n, it->piv) ? HK_STEP_SINGULAR : 0u;
}

/* lu = I - (hA (x) J) (2n x 2n), block (i, j) = delta_ij I - h a_ij J */
static unsigned factor_radau(hk_integrator *it) {
  int n = it->n, m = 2 * n;
  for (int bi = 0; bi < 2; bi++)
    for (int bj = 0; bj < 2; bj++)
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
          hk_real v = hk_neg(hk_coef_mul(it->ha[bi][bj], it->jac[i * n + j]));
          if (bi == bj && i == j) v = hk_add(HK_R(1), v);
          it->lu[(bi * n + i) * m + bj * n + j] = v;
        }
  it->lu_count++;
  return hk_lu_factor(it->lu, m, it->piv) ? HK_STEP_SINGULAR : 0u;
}

/* make sure a usable Jacobian and LU exist for this step; f0 = f(x) */
static unsigned prepare(hk_integrator *it, const hk_ode *ode, const hk_real *x, const hk_real *f0) {
  if (it->jac_valid && it->jac_age < it->jac_reuse) {
    it->jac_age++;
    return 0;
  }
  jacobian(it, ode, x, f0);
  hk_real rs = HK_R(0);
  for (int i = 0; i < it->n; i++) {
    hk_real r = HK_R(0);
    for (int j = 0; j < it->n; j++) r = hk_add(r, hk_abs(it->jac[i * it->n + j]));
    rs = hk_max(rs, r);
  }
  it->jac_rowsum = rs;
  unsigned fl = it->method == HK_RADAU3 ? factor_radau(it) : factor_simple(it, it->hg);
  it->jac_valid = fl == 0;
  it->jac_age = 1;
  return fl;
}

static hk_real maxabs(const hk_real *v, int n) {
  hk_real m = HK_R(0);
  for (int q = 0; q < n; q++) {
    if (!hk_isfinite(v[q])) return HK_REAL_MAX; /* hk_max drops NaN: diverged, not converged */
    m = hk_max(m, hk_abs(v[q]));
  }
  return m;
}

/* Newton converged: |delta| small. In the floating builds the test is on the state increment
 * c*delta; in fixed point on delta itself (2 LSB), since c*delta underflows there. */
static bool converged(const hk_integrator *it, hk_coef c, const hk_real *d, int n) {
  hk_real m = maxabs(d, n);
#if HK_SCALAR != HK_SCALAR_FIXED
  if (!hk_isfinite(m)) return false;
  return hk_le(hk_abs(hk_coef_mul(c, m)), it->newton_tol);
#else
  /* the stage point x + cK is rounded to 1 LSB and f multiplies that by up to the largest
   * row sum of |J|: corrections below that floor are noise, not divergence */
  (void)c;
  return hk_le(m, hk_add(it->newton_tol, hk_mul(it->jac_rowsum, HK_EPS)));
#endif
}

/* Simplified Newton on the stage derivative K (not the increment z = cK: in fixed point z is
 * a few LSB, K is O(1)):  K = f(x + cK) + [f0],  M = I - cJ factored.
 * implicit Euler: c = h; implicit midpoint: c = h/2, x1 = x + 2cK; trapezoid: c = h/2, with
 * f0 = f(x), x1 = x + cK (K = f0 + f1). */
static unsigned newton1(hk_integrator *it, const hk_ode *ode, const hk_real *x, const hk_real *f0,
                        bool with_f0, hk_real *K) {
  int n = it->n;
  hk_real *y = it->tmp, *fy = it->k[1], *r = it->r;
  for (int q = 0; q < n; q++) K[q] = with_f0 ? hk_add(f0[q], f0[q]) : f0[q]; /* explicit guess */
  for (int iter = 1; iter <= it->newton_max; iter++) {
    for (int q = 0; q < n; q++) y[q] = hk_coef_madd(x[q], it->hg, K[q]);
    ode->f(ode->ctx, y, fy);
    for (int q = 0; q < n; q++) {
      hk_real g = with_f0 ? hk_add(fy[q], f0[q]) : fy[q];
      r[q] = hk_sub(g, K[q]);
    }
    hk_lu_solve(it->lu, n, it->piv, r);
    for (int q = 0; q < n; q++) K[q] = hk_add(K[q], r[q]);
    it->last_iters = iter;
    if (converged(it, it->hg, r, n)) return 0;
  }
  return HK_STEP_NEWTON_FAIL;
}

/* Radau IIA(3) on the stage derivatives K_i = f(x + h sum_j a_ij K_j); the 2n x 2n matrix has
 * blocks delta_ij I - h a_ij J */
static unsigned newton_radau(hk_integrator *it, const hk_ode *ode, const hk_real *x, const hk_real *f0) {
  int n = it->n, m = 2 * n;
  hk_real *K = it->z, *r = it->r, *y = it->tmp, *fy = it->k[1];
  for (int q = 0; q < n; q++) K[q] = f0[q], K[n + q] = f0[q];
  for (int iter = 1; iter <= it->newton_max; iter++) {
    for (int i = 0; i < 2; i++) {
      for (int q = 0; q < n; q++)
        y[q] = hk_coef_madd(hk_coef_madd(x[q], it->ha[i][0], K[q]), it->ha[i][1], K[n + q]);
      ode->f(ode->ctx, y, fy);
      for (int q = 0; q < n; q++) r[i * n + q] = hk_sub(fy[q], K[i * n + q]);
    }
    hk_lu_solve(it->lu, m, it->piv, r);
    for (int q = 0; q < m; q++) K[q] = hk_add(K[q], r[q]);
    it->last_iters = iter;
    if (converged(it, it->ha[1][0], r, m)) return 0;
  }
  return HK_STEP_NEWTON_FAIL;
}

/* X += c1*K1 (+ c2*K2) */
static void add_stage(int n, hk_acc *X, hk_real *x, hk_coef c1, const hk_real *k1, hk_coef c2,
                      const hk_real *k2) {
  const hk_coef c[2] = {c1, c2};
  const hk_real *k[2] = {k1, k2};
  accumulate(n, X, x, k2 ? 2 : 1, c, k);
}

static unsigned step_rosenbrock(hk_integrator *it, const hk_ode *ode, hk_acc *X, hk_real *x) {
  int n = it->n;
  hk_real *k1 = it->k[0], *k2 = it->k[1], *y = it->tmp;
  ode->f(ode->ctx, x, k1);
  unsigned fl = prepare(it, ode, x, k1);
  if (fl) return fl;
  hk_lu_solve(it->lu, n, it->piv, k1);
  for (int q = 0; q < n; q++) y[q] = hk_coef_madd(x[q], it->ha[1][0], k1[q]);
  ode->f(ode->ctx, y, k2);
  hk_coef_matvec_madd(k2, it->ha[2][0], it->jac, n, k1);
  hk_lu_solve(it->lu, n, it->piv, k2);
  finish(it, 2, n, X, x);
  return 0;
}

/* X += d (an increment in hk_real) */
#if HK_ACC_IS_REAL
static void add_inc(int n, hk_acc *X, hk_real *x, const hk_real *d) {
  for (int q = 0; q < n; q++) {
#if HK_ACC_IS_REAL
    (void)X;
    x[q] = x[q] + d[q];
#else
    X[q] = hk_acc_add(X[q], hk_acc_of(d[q]));
    x[q] = hk_acc_real(X[q]);
#endif
  }
}
#endif

static unsigned step_verlet(hk_integrator *it, const hk_ode *ode, hk_acc *X, hk_real *x) {
  int n = it->n;
  hk_real *k = it->k[0], *d = it->tmp2;
  /* half kick, drift, half kick; positions move with the half-step velocities */
  for (int pass = 0; pass < 3; pass++) {
    ode->f(ode->ctx, x, k);
    int want = pass == 1 ? HK_ODE_POS : HK_ODE_VEL;
    hk_coef c = pass == 1 ? it->hb[0] : it->hg;
    for (int q = 0; q < n; q++) d[q] = ode->kind[q] == want ? hk_coef_mul(c, k[q]) : HK_R(0);
#if HK_ACC_IS_REAL
    add_inc(n, X, x, d);
#else
    for (int q = 0; q < n; q++)
      if (ode->kind[q] == want) {
        X[q] = hk_acc_madd(X[q], c, k[q]);
        x[q] = hk_acc_real(X[q]);
      }
#endif
  }
  return 0;
}

unsigned hk_int_step(hk_integrator *it, const hk_ode *ode, hk_acc *X, hk_real *x) {
  int n = it->n;
  unsigned fl = 0;
  switch (it->method) {
  case HK_EULER:
    if (HAS(HK_EULER)) erk(it, ode, 1, false, x), finish(it, 1, n, X, x);
    break;
  case HK_HEUN:
  case HK_MIDPOINT:
    if (HAS(HK_HEUN) || HAS(HK_MIDPOINT)) erk(it, ode, 2, false, x), finish(it, 2, n, X, x);
    break;
  case HK_RK4:
    if (HAS(HK_RK4)) hk_rk4_inline(it, ode->f, ode->ctx, n, X, x, it->k, it->tmp);
    break;
  case HK_DOPRI5: {
    if (!HAS(HK_DOPRI5)) break;
    bool reuse = it->fsal_valid;
    if (reuse)
      for (int q = 0; q < n; q++) it->k[0][q] = it->k[6][q];
    erk(it, ode, 7, reuse, x);
    hk_real e = HK_R(0);
    for (int q = 0; q < n; q++) {
      hk_real s = HK_R(0);
      for (int j = 0; j < 7; j++)
        if (coef_nz(it->he[j])) s = hk_coef_madd(s, it->he[j], it->k[j][q]);
      e = hk_isfinite(s) ? hk_max(e, hk_abs(s)) : HK_REAL_MAX; /* NaN is no small error */
    }
    it->err_est = e;
    finish(it, 7, n, X, x);
    it->fsal_valid = true;
    break;
  }
  case HK_IMPLICIT_EULER:
  case HK_IMPLICIT_MIDPOINT:
  case HK_TRAPEZOID: {
    if (!HAS(HK_IMPLICIT_EULER) && !HAS(HK_IMPLICIT_MIDPOINT) && !HAS(HK_TRAPEZOID)) break;
    hk_real *f0 = it->k[0], *z = it->z;
    ode->f(ode->ctx, x, f0);
    fl = prepare(it, ode, x, f0);
    if (fl) break;
    /* trapezoid: x1 = x + (h/2) K with K = f0 + f1; Euler: x + hK; midpoint: x + 2 (h/2) K */
    fl = newton1(it, ode, x, f0, it->method == HK_TRAPEZOID, z);
    add_stage(n, X, x, it->hg, z, it->hg, it->method == HK_IMPLICIT_MIDPOINT ? z : NULL);
    break;
  }
  case HK_RADAU3: {
    if (!HAS(HK_RADAU3)) break;
    hk_real *f0 = it->k[0];
    ode->f(ode->ctx, x, f0);
    fl = prepare(it, ode, x, f0);
    if (fl) break;
    fl = newton_radau(it, ode, x, f0);
    /* stiffly accurate: x1 = x + h (a21 K1 + a22 K2) = the second stage point (14.206) */
    add_stage(n, X, x, it->ha[1][0], it->z, it->ha[1][1], it->z + n);
    break;
  }
  case HK_ROSENBROCK2:
    if (HAS(HK_ROSENBROCK2)) fl = step_rosenbrock(it, ode, X, x);
    break;
  case HK_VERLET:
    if (HAS(HK_VERLET)) fl = step_verlet(it, ode, X, x);
    break;
  default: break;
  }
  if (fl & HK_STEP_NEWTON_FAIL) it->newton_nonconv++;
  if (fl & HK_STEP_SINGULAR) it->singular++;
  return fl;
}
