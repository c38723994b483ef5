/* shaft_chain.c - the book's §3.5.6. */
#include "transmissions/shaft_chain.h"

#include <string.h>

#include "model_util.h"

#define N HK_SHAFT_CHAIN_N
#define NX HK_NV(shaft_chain, x)
#define NU HK_NV(shaft_chain, u)

HK_MODEL_TABLES(shaft_chain, HK_SHAFT_CHAIN);

/* element i's parameters by name, and the names a refusal gives */
#define SC_ELEM_(pp, i) \
  jv[i] = (pp)->J_##i, kv[i] = (pp)->K_##i, dv[i] = (pp)->D_##i, jn[i] = "1/J_" #i, kn[i] = "K_" #i, dn[i] = "D_" #i;

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_shaft_chain_params *pp = HK_PARAMS(shaft_chain, p);
  double jv[N + 1] = {pp->J_0}, kv[N + 1] = {0}, dv[N + 1] = {0};
  const char *jn[N + 1] = {"1/J_0"}, *kn[N + 1] = {0}, *dn[N + 1] = {0};
  HK_SC_ELEMS_(SC_ELEM_, pp)
  hk_shaft_chain *m = inst;
  memset(m, 0, sizeof *m);
  hk_status st = hk_scoef_set(&m->inv_j[0], 1 / jv[0], jn[0], msg);
  m->j[0] = jv[0];
  for (int i = 1; i <= N && st == HK_OK; i++) {
    st = hk_scoef_set(&m->inv_j[i], 1 / jv[i], jn[i], msg);
    if (st == HK_OK) st = hk_scoef_set(&m->k[i], kv[i], kn[i], msg);
    if (st == HK_OK) st = hk_scoef_set(&m->d[i], dv[i], dn[i], msg);
    m->j[i] = jv[i], m->k_si[i] = kv[i];
  }
  return st;
}

HK_MODEL_SHIMS(shaft_chain)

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
    HK_MODEL_BASE(shaft_chain, shaft_chain),
    HK_MODEL_FUNCS(shaft_chain),
    .section = "§3.5.6",
    .header = "transmissions/shaft_chain.h",
    .init = init,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
