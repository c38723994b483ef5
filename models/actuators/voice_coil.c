/* voice_coil.c - the book's §3.7.10. */
#include "actuators/voice_coil.h"

#include <math.h>

#include "model_util.h"

HK_MODEL_TABLES(voice_coil, HK_VOICE_COIL);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_voice_coil *c = inst;
  const hk_voice_coil_params *pp = HK_PARAMS(voice_coil, p);
  double m = pp->m, b = pp->b, k = pp->k, r = pp->R, l = pp->L, ke = pp->K_e, ur = pp->U_r;
  double wn = hk_dsqrt(k / m);
  c->m = m, c->k = k, c->l = l;
  c->ib = ur / r;
  c->xb = ke * c->ib / k;
  c->vb = wn * c->xb;
  hk_status st = hk_coef_check(&c->wn, wn, "sqrt(k/m)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->b_m, b / m, "b/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->inv_mv, 1 / (m * c->vb), "1/(m v_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->r_l, r / l, "R/L", msg);
  if (st == HK_OK) st = hk_coef_check(&c->inv_li, 1 / (l * c->ib), "1/(L i_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->ke_l, ke * c->vb / (l * c->ib), "K_e v_b/(L i_b)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->x_out, c->xb, "x_b = K_e U_r/(R k)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->i_out, c->ib, "i_b = U_r/R", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->f_out, ke * c->ib, "K_e i_b", msg);
  return st;
}

HK_MODEL_SHIMS(voice_coil)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_voice_coil *c = inst;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 9; i++) fx[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 6; i++) fu[i] = HK_R(0), yu[i] = HK_R(0);
  fx[1] = c->wn;
  fx[3] = hk_neg(c->wn), fx[4] = hk_neg(c->b_m), fx[5] = c->wn;
  fx[7] = hk_neg(c->ke_l), fx[8] = hk_neg(c->r_l);
  fu[3] = c->inv_mv, fu[4] = c->inv_li;
  yx[0] = c->x_out.lin, yx[5] = c->i_out.lin, yx[8] = c->f_out.lin;
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_voice_coil *c = inst;
  (void)d;
  double xx = hk_to_double(x[0]) * c->xb, v = hk_to_double(x[1]) * c->vb, i = hk_to_double(x[2]) * c->ib;
  return 0.5 * c->l * i * i + 0.5 * c->m * v * v + 0.5 * c->k * xx * xx;
}

static double xscale(const void *inst, int i) {
  const hk_voice_coil *c = inst;
  return i == 0 ? c->xb : i == 1 ? c->vb : c->ib;
}

const hk_model_class hk_voice_coil_class = {
    HK_MODEL_BASE(voice_coil, voice_coil),
    HK_MODEL_FUNCS(voice_coil),
    .section = "§3.7.10",
    .header = "actuators/voice_coil.h",
    .init = init,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
