/* two_link.c - the book's §7.9.7, §7.10, §8.2.10: planar two-link manipulator,
 * closed form and recursive Newton-Euler. */
#include "rigs/two_link.h"

HK_MODEL_TABLES(two_link, HK_TWO_LINK);
HK_MODEL_TABLES(two_link_rne, HK_TWO_LINK_RNE);
/* one init reads both classes' parameters as two_link's */
HK_STATIC_ASSERT_(sizeof(hk_two_link_params) == sizeof(hk_two_link_rne_params) &&
                      HK_IX(two_link, p, b_2) == HK_IX(two_link_rne, p, b_2),
                  "two_link_rne: parameters laid out as two_link's");

/* one DH link of the planar chain (alpha = 0, d = 0), per-unit */
static hk_status link_init(hk_rne_link *l, double len, double lc, double m, double iz, double lb, double mb,
                           double jb, const char *name, hk_msg *msg) {
  const hk_real z = HK_R(0);
  l->d = z, l->ca = HK_R(1), l->sa = z;
  l->p[1] = l->p[2] = l->r[1] = l->r[2] = l->pc[1] = l->pc[2] = z;
  l->in[0] = l->in[1] = z; /* the planar chain turns about z only: I_x, I_y never enter */
  hk_status st = hk_coef_check(&l->a, len / lb, name, msg);
  if (st == HK_OK) st = hk_coef_check(&l->m, m / mb, "m_k/m_b (RNE mass)", msg);
  if (st == HK_OK) st = hk_coef_check(&l->r[0], (lc - len) / lb, "(L_ck - L_k)/L_1", msg);
  if (st == HK_OK) st = hk_coef_check(&l->pc[0], lc / lb, "L_ck/L_1", msg);
  if (st == HK_OK) st = hk_coef_check(&l->in[2], iz / jb, "I_kz/J_b", msg);
  l->p[0] = l->a;
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_link *t = inst;
  const hk_two_link_params *pp = HK_PARAMS(two_link, p);
  double m1 = pp->m_1, m2 = pp->m_2, l1 = pp->L_1, l2 = pp->L_2, lc1 = pp->L_c1, lc2 = pp->L_c2, i1 = pp->I_1z,
         i2 = pp->I_2z, g = pp->g;
  double a1 = i1 + i2 + m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2), a2 = m2 * l1 * lc2, a3 = i2 + m2 * lc2 * lc2;
  if (!(a3 > 0)) {
    hk_msgf(msg, "m_2 = %g, L_c2 = %g, I_2z = %g: link 2 has no inertia about its joint (M singular)", m2, lc2,
            i2);
    return HK_EINVAL;
  }
  double dmin = a3 * (a1 - a3) - a2 * a2, kap = dmin / (a1 * a3);
#if HK_SCALAR == HK_SCALAR_FIXED
  const double kmin = 5e-3; /* det M/J_b^2 must be resolved by Q15.16 in the 2x2 inverse */
#else
  const double kmin = 1e-8;
#endif
  if (!(kap >= kmin)) {
    hk_msgf(msg,
            "m_1 = %g, m_2 = %g, L_c1 = %g, L_c2 = %g, I_1z = %g, I_2z = %g: min det M/(m11 m22) = %g < %g (M near "
            "singular at q_2 = 0)",
            m1, m2, lc1, lc2, i1, i2, kap, kmin);
    return HK_EINVAL;
  }
  double jb = hk_dsqrt(a1 * a3), lb = l1, mb = jb / (lb * lb);
  double g1 = (m1 * lc1 + m2 * l1) * g, g2 = m2 * lc2 * g;
  t->jb = jb, t->lb = lb, t->sa1 = a1, t->sa2 = a2, t->sa3 = a3, t->sg1 = g1, t->sg2 = g2;
  hk_status st = hk_coef_check(&t->a1, a1 / jb, "a_1/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->a2, a2 / jb, "a_2/J_b = m_2 L_1 L_c2/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->a3, a3 / jb, "a_3/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->d0, a3 * (a1 - a3) / (jb * jb), "a_3 (a_1 - a_3)/J_b^2", msg);
  if (st == HK_OK) st = hk_coef_check(&t->a2sq, a2 * a2 / (jb * jb), "(a_2/J_b)^2", msg);
  if (st == HK_OK) st = hk_coef_check(&t->g1, g1 / jb, "G_1/J_b = (m_1 L_c1 + m_2 L_1) g/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->g2, g2 / jb, "G_2/J_b = m_2 L_c2 g/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->c_tau, 1 / jb, "1/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->b1, pp->b_1 / jb, "b_1/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->b2, pp->b_2 / jb, "b_2/J_b", msg);
  if (st == HK_OK) st = hk_coef_check(&t->g0, g / lb, "g/L_1", msg);
  if (st == HK_OK) st = hk_coef_check(&t->l1, l1, "L_1", msg);
  if (st == HK_OK) st = hk_coef_check(&t->l2, l2, "L_2", msg);
  if (st == HK_OK) st = link_init(&t->link[0], l1, lc1, m1, i1, lb, mb, jb, "L_1/L_1", msg);
  if (st == HK_OK) st = link_init(&t->link[1], l2, lc2, m2, i2, lb, mb, jb, "L_2/L_1", msg);
  return st;
}

HK_MODEL_SHIMS(two_link)
HK_MODEL_SHIMS(two_link_rne)

/* d q''/dz = M^-1 (dr/dz - dM/dz q'') from the closed form (both classes: the same dynamics) */
static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_two_link *p = inst;
  const hk_real z = HK_R(0), T = HK_TWO_LINK_TURN;
  (void)d;
  hk_real m[4], r[2], c2, qdd[2];
  hk_two_link_cf_terms(p, x, u, m, r, &c2);
  hk_real det = hk_msub(p->d0, p->a2sq, hk_mul(c2, c2));
  hk_two_link_solve(m[0], m[1], m[3], det, r, qdd);
  hk_real t1 = hk_mul(T, x[0]), t2 = hk_mul(T, x[1]), t12 = hk_mul(T, hk_add(x[0], x[1]));
  hk_real s1 = hk_sin(t1), c1 = hk_cos(t1), s2 = hk_sin(t2), s12 = hk_sin(t12), c12 = hk_cos(t12);
  hk_real h = hk_mul(p->a2, s2), a2c = hk_mul(p->a2, c2), gs = hk_mul(p->g2, s12);
  hk_real w1 = x[2], w2 = x[3];
  hk_real v[4][2]; /* dr/dz - dM/dz q'' for z = q_1, q_2 (per turn), q_1', q_2' */
  v[0][0] = hk_mul(T, hk_madd(gs, p->g1, s1));
  v[0][1] = hk_mul(T, gs);
  hk_real dm0 = hk_neg(hk_mul(h, hk_add(hk_add(qdd[0], qdd[0]), qdd[1]))), dm1 = hk_neg(hk_mul(h, qdd[0]));
  v[1][0] = hk_mul(T, hk_sub(hk_madd(gs, a2c, hk_mul(w2, hk_add(hk_add(w1, w1), w2))), dm0));
  v[1][1] = hk_mul(T, hk_sub(hk_msub(gs, a2c, hk_mul(w1, w1)), dm1));
  hk_real hw2 = hk_mul(h, w2), hw1 = hk_mul(h, w1);
  v[2][0] = hk_sub(hk_add(hw2, hw2), p->b1);
  v[2][1] = hk_neg(hk_add(hw1, hw1));
  hk_real hs = hk_mul(h, hk_add(w1, w2));
  v[3][0] = hk_add(hs, hs);
  v[3][1] = hk_neg(p->b2);
  for (int i = 0; i < 16; i++) fx[i] = z;
  fx[2] = HK_R(0.15915494309189535), fx[7] = HK_R(0.15915494309189535);
  for (int j = 0; j < 4; j++) {
    hk_real o[2];
    hk_two_link_solve(m[0], m[1], m[3], det, v[j], o);
    fx[8 + j] = o[0], fx[12 + j] = o[1];
  }
  hk_real ct[2] = {p->c_tau, z}, o[2];
  for (int i = 0; i < 8; i++) fu[i] = z;
  hk_two_link_solve(m[0], m[1], m[3], det, ct, o);
  fu[4] = o[0], fu[6] = o[1];
  ct[0] = z, ct[1] = p->c_tau;
  hk_two_link_solve(m[0], m[1], m[3], det, ct, o);
  fu[5] = o[0], fu[7] = o[1];
  for (int i = 0; i < 24; i++) yx[i] = z;
  yx[0] = HK_R(1), yx[5] = HK_R(1), yx[10] = HK_R(1), yx[15] = HK_R(1);
  hk_real ls12 = hk_mul(p->l2, s12), lc12 = hk_mul(p->l2, c12);
  yx[16] = hk_neg(hk_mul(T, hk_madd(ls12, p->l1, s1))), yx[17] = hk_neg(hk_mul(T, ls12));
  yx[20] = hk_mul(T, hk_madd(lc12, p->l1, c1)), yx[21] = hk_mul(T, lc12);
  for (int i = 0; i < 12; i++) yu[i] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[0], &d[0]);
  hk_wrap_turns(&x[1], &d[1]);
}

/* q'^T M q'/2 + U (8.76), (8.80) in SI; only sin and cos of the angles enter */
static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_two_link *p = inst;
  (void)d;
  double q1 = HK_TURN * hk_to_double(x[0]), q2 = HK_TURN * hk_to_double(x[1]);
  double w1 = hk_to_double(x[2]), w2 = hk_to_double(x[3]);
  double c2 = hk_to_double(hk_cos(hk_from_double(q2))), s1 = hk_to_double(hk_sin(hk_from_double(q1)));
  double s12 = hk_to_double(hk_sin(hk_from_double(q1 + q2)));
  double m11 = p->sa1 + 2 * p->sa2 * c2, m12 = p->sa3 + p->sa2 * c2;
  return 0.5 * (m11 * w1 * w1 + 2 * m12 * w1 * w2 + p->sa3 * w2 * w2) + p->sg1 * s1 + p->sg2 * s12;
}

const hk_model_class hk_two_link_class = {
    HK_MODEL_BASE(two_link, two_link),
    HK_MODEL_FUNCS(two_link),
    .section = "§7.9.7, §8.2.10",
    .header = "rigs/two_link.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
};

const hk_model_class hk_two_link_rne_class = {
    HK_MODEL_BASE(two_link_rne, two_link_rne),
    HK_MODEL_FUNCS(two_link_rne),
    .section = "§7.10",
    .header = "rigs/two_link.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
};
