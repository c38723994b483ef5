/* backlash_gear.c - the book's §3.6.2. */
#include "backlash/backlash_gear.h"

#include "model_util.h"

HK_MODEL_TABLES(backlash_gear, HK_BACKLASH_GEAR);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_backlash_gear *m = inst;
  const hk_backlash_gear_params *pp = HK_PARAMS(backlash_gear, p);
  m->jm = pp->J_m, m->jl = pp->J_L, m->k = pp->K, m->delta = pp->delta;
  hk_status st = hk_bl_spring_init(&m->sp, pp->K, pp->delta, pp->D, pp->T_r, &m->phib, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jm, 1 / pp->J_m, "1/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_njl, 1 / (pp->n * pp->J_L), "1/(n J_L)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jl, 1 / pp->J_L, "1/J_L", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_n, 1 / pp->n, "1/n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_phib, 1 / m->phib, "1/phi_b (phi_b = delta + T_r/K)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->w_turn, 1 / HK_TURN, "1/(2 pi)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->phi_out, m->phib, "phi_b", msg);
  return st;
}

HK_MODEL_SHIMS(backlash_gear)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_backlash_gear *m = inst;
  (void)d, (void)u;
  hk_real tp, tw;
  hk_bl_torque_partials(&m->sp, x[2], hk_backlash_gear_wrel(m, x), &tp, &tw);
  hk_real twl = hk_neg(hk_mul(tw, m->inv_n)); /* dT/dw_L */
  for (int i = 0; i < 16; i++) fx[i] = HK_R(0);
  for (int i = 0; i < 8; i++) fu[i] = HK_R(0);
  for (int i = 0; i < 20; i++) yx[i] = HK_R(0);
  for (int i = 0; i < 10; i++) yu[i] = HK_R(0);
  fx[0] = hk_neg(hk_mul(m->inv_jm, tw)), fx[1] = hk_neg(hk_mul(m->inv_jm, twl));
  fx[2] = hk_neg(hk_mul(m->inv_jm, tp));
  fx[4] = hk_mul(m->inv_njl, tw), fx[5] = hk_mul(m->inv_njl, twl), fx[6] = hk_mul(m->inv_njl, tp);
  fx[8] = m->inv_phib, fx[9] = hk_neg(hk_mul(m->inv_phib, m->inv_n));
  fx[12] = m->w_turn;
  fu[0] = m->inv_jm, fu[3] = hk_neg(m->inv_jl);
  yx[0] = HK_R(1), yx[5] = HK_R(1);
  yx[8] = tw, yx[9] = twl, yx[10] = tp;
  yx[14] = m->phi_out.lin;
  yx[19] = HK_R(1);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[3], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_backlash_gear *m = inst;
  (void)d;
  double wm = hk_to_double(x[0]), wl = hk_to_double(x[1]);
  return 0.5 * m->jm * wm * wm + 0.5 * m->jl * wl * wl + hk_bl_energy(m->k, m->delta, hk_to_double(x[2]) * m->phib);
}

static double xscale(const void *inst, int i) {
  const hk_backlash_gear *m = inst;
  return i == 2 ? m->phib : hk_backlash_gear_xt_[i].scale;
}

const hk_model_class hk_backlash_gear_class = {
    HK_MODEL_BASE(backlash_gear, backlash_gear),
    HK_MODEL_FUNCS(backlash_gear),
    .section = "§3.6.2",
    .header = "backlash/backlash_gear.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
