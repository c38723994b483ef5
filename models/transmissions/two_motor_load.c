/* two_motor_load.c - the book's §3.5.7-3.5.8. */
#include "transmissions/two_motor_load.h"

#include "model_util.h"

HK_MODEL_TABLES(two_motor_load, HK_TWO_MOTOR_LOAD);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_motor_load *m = inst;
  const hk_two_motor_load_params *pp = HK_PARAMS(two_motor_load, p);
  hk_status st = hk_scoef_set(&m->inv_j1, 1 / pp->J_1, "1/J_1", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_j2, 1 / pp->J_2, "1/J_2", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_jl, 1 / pp->J_L, "1/J_L", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_njl, 1 / (pp->n * pp->J_L), "1/(n J_L)", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_n, 1 / pp->n, "1/n", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->k1, pp->K_1, "K_1", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->k2, pp->K_2, "K_2", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->d1, pp->D_1, "D_1", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->d2, pp->D_2, "D_2", msg);
  m->j1 = pp->J_1, m->j2 = pp->J_2, m->jl = pp->J_L, m->k1_si = pp->K_1, m->k2_si = pp->K_2;
  return st;
}

HK_MODEL_SHIMS(two_motor_load)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_two_motor_load *m = inst;
  (void)x, (void)d, (void)u;
  const hk_real z = HK_R(0), one = HK_R(1), in = m->inv_n.c;
  /* gear torques over the state (w_1, w_2, w_L, x_1, x_2): rows of y for T_g1, T_g2 */
  const hk_real g1[5] = {m->d1.c, z, hk_neg(hk_mul(m->d1.c, in)), one, z};
  const hk_real g2[5] = {z, m->d2.c, hk_neg(hk_mul(m->d2.c, in)), z, one};
  for (int c = 0; c < 5; c++) {
    fx[0 * 5 + c] = hk_neg(hk_mul(m->inv_j1.c, g1[c]));
    fx[1 * 5 + c] = hk_neg(hk_mul(m->inv_j2.c, g2[c]));
    fx[2 * 5 + c] = hk_mul(m->inv_njl.c, hk_add(g1[c], g2[c]));
    fx[3 * 5 + c] = z, fx[4 * 5 + c] = z;
    for (int r = 0; r < 3; r++) yx[r * 5 + c] = r == c ? one : z;
    yx[3 * 5 + c] = g1[c], yx[4 * 5 + c] = g2[c];
  }
  fx[3 * 5 + 0] = m->k1.c, fx[3 * 5 + 2] = hk_neg(hk_mul(m->k1.c, in));
  fx[4 * 5 + 1] = m->k2.c, fx[4 * 5 + 2] = hk_neg(hk_mul(m->k2.c, in));
  for (int i = 0; i < 15; i++) fu[i] = z, yu[i] = z;
  fu[0 * 3 + 0] = m->inv_j1.c, fu[1 * 3 + 1] = m->inv_j2.c, fu[2 * 3 + 2] = hk_neg(m->inv_jl.c);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_two_motor_load *m = inst;
  (void)d;
  double w1 = hk_to_double(x[0]), w2 = hk_to_double(x[1]), wl = hk_to_double(x[2]);
  double t1 = hk_to_double(x[3]), t2 = hk_to_double(x[4]);
  return 0.5 * (m->j1 * w1 * w1 + m->j2 * w2 * w2 + m->jl * wl * wl) + 0.5 * (t1 * t1 / m->k1_si + t2 * t2 / m->k2_si);
}

static double xscale(const void *inst, int i) {
  const hk_two_motor_load *m = inst;
  return i == 3 ? 1 / m->k1_si : i == 4 ? 1 / m->k2_si : 1.0;
}

const hk_model_class hk_two_motor_load_class = {
    HK_MODEL_BASE(two_motor_load, two_motor_load),
    HK_MODEL_FUNCS(two_motor_load),
    .section = "§3.5.7-3.5.8",
    .header = "transmissions/two_motor_load.h",
    .init = init,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
