/* cylinder.c - the book's §4.3.4, (4.81)-(4.85), with end stops (cylinder.h). */
#include "hydraulics/cylinder.h"

#include "model_util.h"

HK_MODEL_TABLES(cylinder, HK_CYLINDER);
HK_MODEL_TABLES(cylinder_sym, HK_CYLINDER_SYM);

/* one init for both classes: cylinder_sym's list is cylinder's */
HK_STATIC_ASSERT_(sizeof(hk_cylinder_sym_params) == sizeof(hk_cylinder_params) &&
                      HK_IX(cylinder_sym, p, p_floor) == HK_IX(cylinder, p, p_floor),
                  "cylinder_sym shares cylinder's parameter layout");

static hk_status init_areas(hk_cylinder *c, const hk_cylinder_params *pp, double A1, double A2, hk_msg *msg) {
  double L = pp->L, V10 = pp->V10, V20 = pp->V20, be = pp->beta, Ci = pp->C_im, Ce = pp->C_em, m = pp->m, B = pp->B,
         ks = pp->k_s, cs = pp->c_s, ps_ = pp->p_s;
  if (!(pp->A_r < pp->A_p)) {
    hk_msgf(msg, "A_r = %g m^2 must be below A_p = %g m^2", pp->A_r, pp->A_p);
    return HK_EINVAL;
  }
  if (!(V10 > A1 * L / 2) || !(V20 > A2 * L / 2)) {
    hk_msgf(msg, "V10 = %g and V20 = %g m^3 must exceed the swept volumes A1 L/2 = %g and A2 L/2 = %g m^3 "
                 "(a dead volume at each stroke end)",
            V10, V20, A1 * L / 2, A2 * L / 2);
    return HK_EINVAL;
  }
  if (hk_hact_check_floor(pp->p_floor, ps_, msg) != HK_OK) return HK_EINVAL;
  c->V10 = V10, c->V20 = V20, c->A1 = A1, c->A2 = A2, c->L = L, c->beta = be, c->p_s = ps_, c->m = m, c->k_s = ks;
  double kl = ks * L / m, cl = cs * L / m, ka = hk_dpow2_sqrt(kl), ca = cl > 0 ? hk_dpow2_sqrt(cl) : 1;
  hk_status st = hk_coef_check(&c->a1, be * HK_HACT_Q_BASE / (V10 * ps_), "beta q_B/(V10 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->a2, be * HK_HACT_Q_BASE / (V20 * ps_), "beta q_B/(V20 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->li1, be * Ci / V10, "beta C_im/V10", msg);
  if (st == HK_OK) st = hk_coef_check(&c->li2, be * Ci / V20, "beta C_im/V20", msg);
  if (st == HK_OK) st = hk_coef_check(&c->le1, be * Ce / V10, "beta C_em/V10", msg);
  if (st == HK_OK) st = hk_coef_check(&c->le2, be * Ce / V20, "beta C_em/V20", msg);
  if (st == HK_OK) st = hk_coef_check(&c->s1, be * A1 / (V10 * ps_), "beta A1/(V10 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->s2, be * A2 / (V20 * ps_), "beta A2/(V20 p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->e1, A1 * L / V10, "A1 L/V10", msg);
  if (st == HK_OK) st = hk_coef_check(&c->e2, A2 * L / V20, "A2 L/V20", msg);
  if (st == HK_OK) st = hk_coef_check(&c->m1, 0.5 * (1 - A1 * L / (2 * V10)), "V1 end ratio", msg);
  if (st == HK_OK) st = hk_coef_check(&c->m2, 0.5 * (1 - A2 * L / (2 * V20)), "V2 end ratio", msg);
  if (st == HK_OK) st = hk_coef_check(&c->il, 1 / L, "1/L", msg);
  if (st == HK_OK) st = hk_coef_check(&c->f1, A1 * ps_ / m, "A1 p_s/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->f2, A2 * ps_ / m, "A2 p_s/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->bm, B / m, "B/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->im, 1 / m, "1/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->ksa, ka, "sqrt(k_s L/m)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->ksb, kl / ka, "k_s L/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->csa, ca, "sqrt(c_s L/m)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->csb, cl / ca, "c_s L/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yf1, A1 * ps_, "A1 p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yf2, A2 * ps_, "A2 p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yp, ps_ / HK_HACT_P_BASE, "p_s/P_B", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yl, L, "L", msg);
  if (st == HK_OK) st = hk_coef_check(&c->floor, pp->p_floor / ps_, "p_floor/p_s", msg);
  if (st == HK_OK) st = hk_coef_check(&c->r20, V20 / V10, "V20/V10", msg);
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_cylinder_params *pp = HK_PARAMS(cylinder, p);
  return init_areas(inst, pp, pp->A_p, pp->A_p - pp->A_r, msg);
}

static hk_status init_sym(void *inst, const double *p, hk_msg *msg) {
  const hk_cylinder_params *pp = HK_PARAMS(cylinder, p); /* the same layout (asserted above) */
  return init_areas(inst, pp, pp->A_p - pp->A_r, pp->A_p - pp->A_r, msg);
}

HK_MODEL_SHIMS(cylinder)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_cylinder *c = inst;
  (void)d;
  for (int i = 0; i < 25; i++) fx[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 15; i++) fu[i] = HK_R(0), yu[i] = HK_R(0);
  hk_real v1, v2, dp = hk_sub(x[0], x[1]), dx[5];
  hk_cylinder_vol(c, x[2], &v1, &v2);
  hk_cylinder_dx(c, x, d, u, dx);
  hk_real i1 = hk_div(HK_R(1), v1), i2 = hk_div(HK_R(1), v2);
  (void)dp;
  fx[0] = hk_neg(hk_mul(hk_add(c->li1, c->le1), i1)), fx[1] = hk_mul(c->li1, i1);
  /* d(n1/v1)/dx* = -(n1/v1) e1/v1 while the volume is above its minimum */
  fx[2] = hk_gt(v1, c->m1) ? hk_neg(hk_mul(hk_mul(dx[0], c->e1), i1)) : HK_R(0);
  fx[3] = hk_neg(hk_mul(c->s1, i1));
  fx[5] = hk_mul(c->li2, i2), fx[6] = hk_neg(hk_mul(hk_add(c->li2, c->le2), i2));
  fx[7] = hk_gt(v2, c->m2) ? hk_mul(hk_mul(dx[1], c->e2), i2) : HK_R(0);
  fx[8] = hk_mul(c->s2, i2);
  fx[13] = c->il;
  fx[15] = c->f1, fx[16] = hk_neg(c->f2), fx[18] = hk_neg(c->bm);
  hk_real dh = hk_sub(x[2], HK_R(0.5)), dl = hk_sub(HK_R(-0.5), x[2]);
  hk_real ks = hk_mul(c->ksa, c->ksb), cs = hk_mul(c->csa, c->csb);
  if (hk_gt(dh, HK_R(0)) && hk_lt(hk_cylinder_stop(c, x[2], x[3]), HK_R(0))) {
    fx[17] = hk_neg(hk_madd(ks, cs, x[3]));
    fx[18] = hk_sub(fx[18], hk_mul(hk_mul(dh, c->csa), c->csb));
  } else if (hk_gt(dl, HK_R(0)) && hk_gt(hk_cylinder_stop(c, x[2], x[3]), HK_R(0))) {
    fx[17] = hk_neg(hk_msub(ks, cs, x[3]));
    fx[18] = hk_sub(fx[18], hk_mul(hk_mul(dl, c->csa), c->csb));
  }
  fu[0] = hk_mul(c->a1, i1), fu[4] = hk_neg(hk_mul(c->a2, i2)), fu[11] = hk_neg(c->im);
  yx[0] = c->yp, yx[6] = c->yp, yx[12] = c->yl, yx[18] = HK_R(1);
  yx[20] = c->yf1, yx[21] = hk_neg(c->yf2);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_cylinder *c = inst;
  (void)u;
  hk_real v1, v2;
  hk_cylinder_vol(c, x[2], &v1, &v2);
  hk_hact_clamp(&x[0], c->floor, v1, &x[4], &d[0]);
  hk_hact_clamp(&x[1], c->floor, hk_mul(c->r20, v2), &x[4], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_cylinder *c = inst;
  (void)d;
  hk_real v1, v2;
  hk_cylinder_vol(c, x[2], &v1, &v2);
  double p1 = hk_to_double(x[0]) * c->p_s, p2 = hk_to_double(x[1]) * c->p_s, v = hk_to_double(x[3]);
  double xp = hk_to_double(x[2]), del = xp > 0.5 ? (xp - 0.5) * c->L : (xp < -0.5 ? (-0.5 - xp) * c->L : 0);
  return 0.5 * (c->V10 * hk_to_double(v1) * p1 * p1 + c->V20 * hk_to_double(v2) * p2 * p2) / c->beta +
         0.5 * c->m * v * v + 0.5 * c->k_s * del * del;
}

static double xscale(const void *inst, int i) {
  const hk_cylinder *c = inst;
  if (i <= 1) return c->p_s;
  if (i == 2) return c->L;
  if (i == 4) return c->V10 * c->p_s / c->beta;
  return 1;
}

const hk_model_class hk_cylinder_class = {
    HK_MODEL_BASE(cylinder, cylinder),
    HK_MODEL_FUNCS(cylinder),
    .section = "§4.3.4",
    .header = "hydraulics/cylinder.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};

const hk_model_class hk_cylinder_sym_class = {
    HK_MODEL_BASE(cylinder_sym, cylinder),
    HK_MODEL_FUNCS(cylinder),
    .section = "§4.3.4",
    .header = "hydraulics/cylinder.h",
    .init = init_sym,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
