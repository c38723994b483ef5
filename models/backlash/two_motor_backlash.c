/* two_motor_backlash.c - the book's §3.6.4. */
#include "backlash/two_motor_backlash.h"

#include "model_util.h"

HK_MODEL_TABLES(two_motor_backlash, HK_TWO_MOTOR_BACKLASH);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_motor_backlash *m = inst;
  const hk_two_motor_backlash_params *pp = HK_PARAMS(two_motor_backlash, p);
  m->j1 = pp->J_1, m->j2 = pp->J_2, m->jl = pp->J_L, m->k = pp->K, m->delta = pp->delta;
  hk_status st = hk_bl_spring_init(&m->sp, pp->K, pp->delta, pp->D, pp->T_r, &m->phib, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_j1, 1 / pp->J_1, "1/J_1", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_j2, 1 / pp->J_2, "1/J_2", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_njl, 1 / (pp->n * pp->J_L), "1/(n J_L)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jl, 1 / pp->J_L, "1/J_L", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_n, 1 / pp->n, "1/n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_phib, 1 / m->phib, "1/phi_b (phi_b = delta + T_r/K)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->phi_out, m->phib, "phi_b", msg);
  return st;
}

HK_MODEL_SHIMS(two_motor_backlash)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_two_motor_backlash *m = inst;
  const hk_real inv_j[2] = {m->inv_j1, m->inv_j2};
  (void)d, (void)u;
  for (int i = 0; i < 25; i++) fx[i] = HK_R(0);
  for (int i = 0; i < 15; i++) fu[i] = HK_R(0);
  for (int i = 0; i < 35; i++) yx[i] = HK_R(0);
  for (int i = 0; i < 21; i++) yu[i] = HK_R(0);
  for (int g = 0; g < 2; g++) {
    hk_real tp, tw;
    hk_bl_torque_partials(&m->sp, x[3 + g], hk_two_motor_backlash_wrel(m, x, g), &tp, &tw);
    hk_real twl = hk_neg(hk_mul(tw, m->inv_n)); /* dT_g/dw_L */
    /* motor g: -T_g/J_g */
    fx[g * 5 + g] = hk_neg(hk_mul(inv_j[g], tw));
    fx[g * 5 + 2] = hk_neg(hk_mul(inv_j[g], twl));
    fx[g * 5 + 3 + g] = hk_neg(hk_mul(inv_j[g], tp));
    /* load: +T_g/(n J_L) */
    fx[10 + g] = hk_add(fx[10 + g], hk_mul(m->inv_njl, tw));
    fx[12] = hk_add(fx[12], hk_mul(m->inv_njl, twl));
    fx[13 + g] = hk_mul(m->inv_njl, tp);
    /* deflection g */
    fx[(3 + g) * 5 + g] = m->inv_phib;
    fx[(3 + g) * 5 + 2] = hk_neg(hk_mul(m->inv_phib, m->inv_n));
    /* gear torque output 3 + g and deflection output 5 + g */
    yx[(3 + g) * 5 + g] = tw, yx[(3 + g) * 5 + 2] = twl, yx[(3 + g) * 5 + 3 + g] = tp;
    yx[(5 + g) * 5 + 3 + g] = m->phi_out.lin;
    fu[g * 3 + g] = inv_j[g];
    yx[g * 5 + g] = HK_R(1);
  }
  fu[2 * 3 + 2] = hk_neg(m->inv_jl);
  yx[2 * 5 + 2] = HK_R(1);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_two_motor_backlash *m = inst;
  (void)d;
  double w1 = hk_to_double(x[0]), w2 = hk_to_double(x[1]), wl = hk_to_double(x[2]);
  return 0.5 * (m->j1 * w1 * w1 + m->j2 * w2 * w2 + m->jl * wl * wl) +
         hk_bl_energy(m->k, m->delta, hk_to_double(x[3]) * m->phib) +
         hk_bl_energy(m->k, m->delta, hk_to_double(x[4]) * m->phib);
}

static double xscale(const void *inst, int i) {
  const hk_two_motor_backlash *m = inst;
  return i >= 3 ? m->phib : hk_two_motor_backlash_xt_[i].scale;
}

const hk_model_class hk_two_motor_backlash_class = {
    HK_MODEL_BASE(two_motor_backlash, two_motor_backlash),
    HK_MODEL_FUNCS(two_motor_backlash),
    .section = "§3.6.4",
    .header = "backlash/two_motor_backlash.h",
    .init = init,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
