/* shaft_chain.c - seed §3.5.6 (E8). */
#include "transmissions/shaft_chain.h"

#include <string.h>

#include "model_util.h"

#define N HK_SHAFT_CHAIN_N
#define NX (2 * N + 1)
#define NU 2

/* tables for the largest chain; the class counts take the first 2N+1 (3N+1) entries */
#define SC_X(i)                                                                \
  {"w_" #i, "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL}, {"dth_" #i, "rad", -1e4, 1e4, 0, 1, HK_X_POS}
#define SC_Y(i) {"w_" #i, "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}, {"T_" #i, "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}
#define SC_P(i)                                                                                               \
  {"J_" #i, "kg m^2", 1e-12, 1e6, 1.0, 1, HK_X_OTHER}, {"K_" #i, "N m/rad", 1e-9, 1e9, 0.5, 1, HK_X_OTHER},   \
      {"D_" #i, "N m s/rad", 0, 1e9, 0.01, 1, HK_X_OTHER}

static const hk_var xs[] = {{"w_0", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
                            SC_X(1), SC_X(2), SC_X(3), SC_X(4), SC_X(5), SC_X(6), SC_X(7)};
static const hk_var us[] = {
    {"T_m", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_e", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {{"w_0", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
                            SC_Y(1), SC_Y(2), SC_Y(3), SC_Y(4), SC_Y(5), SC_Y(6), SC_Y(7)};
static const hk_var ps[] = {{"J_0", "kg m^2", 1e-12, 1e6, 1.0, 1, HK_X_OTHER},
                            SC_P(1), SC_P(2), SC_P(3), SC_P(4), SC_P(5), SC_P(6), SC_P(7)};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  static const char *const jn[] = {"1/J_0", "1/J_1", "1/J_2", "1/J_3", "1/J_4", "1/J_5", "1/J_6", "1/J_7"};
  hk_shaft_chain *m = inst;
  memset(m, 0, sizeof *m);
  hk_status st = hk_scoef_set(&m->inv_j[0], 1 / p[0], jn[0], msg);
  m->j[0] = p[0];
  for (int i = 1; i <= N && st == HK_OK; i++) {
    const double *e = p + 3 * i - 2; /* J_i, K_i, D_i */
    st = hk_scoef_set(&m->inv_j[i], 1 / e[0], jn[i], msg);
    if (st == HK_OK) st = hk_scoef_set(&m->k[i], e[1], ps[3 * i - 1].name, msg);
    if (st == HK_OK) st = hk_scoef_set(&m->d[i], e[2], ps[3 * i].name, msg);
    m->j[i] = e[0], m->k_si[i] = e[1];
  }
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_shaft_chain_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_shaft_chain_dx(inst, x, d, u, dx);
}

/* column of body i's speed in the state vector */
static int wcol(int i) { return i == 0 ? 0 : 2 * i - 1; }

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_shaft_chain *m = inst;
  const int ny = NX;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < NX * NX; i++) fx[i] = HK_R(0);
  for (int i = 0; i < ny * NX; i++) yx[i] = HK_R(0);
  for (int i = 0; i < NX * NU; i++) fu[i] = HK_R(0);
  for (int i = 0; i < ny * NU; i++) yu[i] = HK_R(0);
  for (int i = 0; i <= N; i++) yx[wcol(i) * NX + wcol(i)] = HK_R(1);
  for (int i = 1; i <= N; i++) {
    /* T_i = x_{2i} + D_i (w_{i-1} - w_i): row 2i of y; it leaves body i-1 and enters body i */
    int up = wcol(i - 1), dn = wcol(i), q = 2 * i;
    hk_real *ty = yx + q * NX;
    ty[up] = m->d[i].c, ty[dn] = hk_neg(m->d[i].c), ty[q] = HK_R(1);
    for (int c = 0; c < NX; c++) {
      fx[up * NX + c] = hk_sub(fx[up * NX + c], hk_mul(m->inv_j[i - 1].c, ty[c]));
      fx[dn * NX + c] = hk_add(fx[dn * NX + c], hk_mul(m->inv_j[i].c, ty[c]));
    }
    fx[q * NX + up] = m->k[i].c, fx[q * NX + dn] = hk_neg(m->k[i].c);
  }
  fu[0] = m->inv_j[0].c;
  fu[wcol(N) * NU + 1] = hk_neg(m->inv_j[N].c);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_shaft_chain *m = inst;
  (void)d;
  double w0 = hk_to_double(x[0]), e = 0.5 * m->j[0] * w0 * w0;
  for (int i = 1; i <= N; i++) {
    double w = hk_to_double(x[2 * i - 1]), t = hk_to_double(x[2 * i]);
    e += 0.5 * m->j[i] * w * w + 0.5 * t * t / m->k_si[i];
  }
  return e;
}

static double xscale(const void *inst, int i) {
  const hk_shaft_chain *m = inst;
  return i > 0 && i % 2 == 0 ? 1 / m->k_si[i / 2] : 1.0;
}

const hk_model_class hk_shaft_chain_class = {
    .name = "shaft_chain",
    .section = "§3.5.6 (E8)",
    .header = "transmissions/shaft_chain.h",
    .cname = "shaft_chain",
    .nx = NX, .nu = NU, .ny = NX, .np = 3 * N + 1, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_shaft_chain),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
