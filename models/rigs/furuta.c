/* furuta.c - the book's §7.6: Furuta pendulum with its DC motor. */
#include "rigs/furuta.h"

HK_MODEL_TABLES(furuta, HK_FURUTA);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_furuta *f = inst;
  const hk_furuta_params *pp = HK_PARAMS(furuta, p);
  double j1 = pp->J1, m = pp->m, l1 = pp->L1, l2 = pp->L2, g = pp->g, ns = HK_FURUTA_NS;
  hk_status st = hk_coef_check(&f->c_th, 1 / HK_TURN, "1/(2 pi)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->a_j, (j1 + m * l1 * l1) / j1 / ns, "(J1 + m L1^2)/(16 J1)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->b_j, m * l1 * l2 / j1 / ns, "m L1 L2/(16 J1)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->c_j, m * l2 * l2 / j1 / ns, "m L2^2/(16 J1)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->rho, m * (l1 * l1 + l2 * l2) / j1, "m (L1^2 + L2^2)/J1", msg);
  if (st == HK_OK) st = hk_coef_check(&f->g_l, g / l2, "g/L2", msg);
  if (st == HK_OK) st = hk_coef_check(&f->l12, l1 / l2, "L1/L2", msg);
  if (st == HK_OK) st = hk_coef_check(&f->c_i, pp->K * (pp->U_n / pp->R_a) / j1 / ns, "K U_n/(R_a 16 J1)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->c_b, pp->b1 / j1 / ns, "b1/(16 J1)", msg);
  if (st == HK_OK) st = hk_coef_check(&f->c_t, 1 / j1 / ns, "1/(16 J1)", msg);
  if (st == HK_OK) st = hk_rig_arm_init(&f->a, pp->R_a, pp->L_a, pp->K, pp->U_n, msg);
  f->j1 = j1, f->m = m, f->l1 = l1, f->l2 = l2, f->g = g;
  return st;
}

HK_MODEL_SHIMS(furuta)

/* d/dz of n/D times 16 given dn/dz and dD/dz */
static hk_real dq(hk_real dnum, hk_real q, hk_real dd, hk_real den) {
  return hk_muli(hk_div(hk_msub(dnum, q, dd), den), HK_FURUTA_NS);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_furuta *p = inst;
  const hk_real z = HK_R(0), tp = HK_RIG_2PI;
  hk_real s, c, phi, f, den;
  (void)d;
  hk_furuta_terms(p, x, u, &s, &c, &phi, &f, &den);
  hk_real w1 = x[2], w2 = x[3], sc = hk_mul(s, c), c2 = hk_msub(hk_mul(c, c), s, s);
  hk_real q1 = hk_div(hk_madd(f, hk_mul(p->b_j, c), phi), den);
  hk_real m2 = hk_madd(p->a_j, p->c_j, hk_mul(s, s));
  hk_real q2 = hk_div(hk_madd(hk_mul(m2, phi), hk_mul(p->l12, c), f), den);
  /* partials of phi, f, D by th2 (turns), w1, w2, i*, and of f by T_d */
  hk_real ph_t = hk_mul(tp, hk_madd(hk_mul(p->g_l, c), hk_mul(w1, w1), c2));
  hk_real ph_1 = hk_mul(hk_mul(HK_R(2), w1), sc);
  hk_real cj2 = hk_mul(HK_R(2), p->c_j);
  hk_real f_t =
      hk_neg(hk_mul(tp, hk_madd(hk_mul(hk_mul(p->b_j, c), hk_mul(w2, w2)), hk_mul(cj2, c2), hk_mul(w1, w2))));
  hk_real f_1 = hk_neg(hk_madd(p->c_b, hk_mul(cj2, sc), w2));
  hk_real f_2 = hk_neg(hk_madd(hk_mul(hk_mul(HK_R(2), p->b_j), hk_mul(s, w2)), hk_mul(cj2, sc), w1));
  hk_real d_t = hk_mul(hk_mul(tp, HK_R(2)), hk_mul(p->rho, sc));
  hk_real bjc = hk_mul(p->b_j, c), l12c = hk_mul(p->l12, c);
  /* n1 = f + bj c phi;  n2 = (aj + cj s^2) phi + l12 c f */
  hk_real n1_t = hk_sub(hk_madd(f_t, bjc, ph_t), hk_mul(hk_mul(tp, hk_mul(p->b_j, s)), phi));
  hk_real n1_1 = hk_madd(f_1, bjc, ph_1);
  hk_real n2_t = hk_add(hk_madd(hk_mul(m2, ph_t), l12c, f_t),
                        hk_msub(hk_mul(hk_mul(hk_mul(tp, cj2), sc), phi), hk_mul(tp, hk_mul(p->l12, s)), f));
  hk_real n2_1 = hk_madd(hk_mul(m2, ph_1), l12c, f_1);
  for (int i = 0; i < 25; i++) fx[i] = z;
  for (int i = 0; i < 10; i++) fu[i] = z;
  fx[0 * 5 + 2] = p->c_th;
  fx[1 * 5 + 3] = p->c_th;
  fx[2 * 5 + 1] = dq(n1_t, q1, d_t, den);
  fx[2 * 5 + 2] = dq(n1_1, q1, z, den);
  fx[2 * 5 + 3] = dq(f_2, q1, z, den);
  fx[2 * 5 + 4] = dq(p->c_i, q1, z, den);
  fx[3 * 5 + 1] = dq(n2_t, q2, d_t, den);
  fx[3 * 5 + 2] = dq(n2_1, q2, z, den);
  fx[3 * 5 + 3] = dq(hk_mul(l12c, f_2), q2, z, den);
  fx[3 * 5 + 4] = dq(hk_mul(l12c, p->c_i), q2, z, den);
  fx[4 * 5 + 2] = hk_neg(p->a.c_e);
  fx[4 * 5 + 4] = hk_neg(p->a.a_e);
  fu[2 * 2 + 1] = dq(p->c_t, q1, z, den);
  fu[3 * 2 + 1] = dq(hk_mul(l12c, p->c_t), q2, z, den);
  fu[4 * 2 + 0] = p->a.c_u;
  for (int i = 0; i < 25; i++) yx[i] = z;
  for (int i = 0; i < 10; i++) yu[i] = z;
  yx[0] = HK_R(1), yx[6] = HK_R(1), yx[12] = HK_R(1), yx[18] = HK_R(1), yx[24] = p->a.i_b;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[0], &d[0]);
  hk_wrap_turns(&x[1], &d[1]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_furuta *p = inst;
  hk_real hs, hc;
  (void)d;
  hk_rig_sincos(x[1], &hs, &hc);
  double s = hk_to_double(hs), c = hk_to_double(hc), w1 = hk_to_double(x[2]), w2 = hk_to_double(x[3]);
  double m = p->m, l1 = p->l1, l2 = p->l2;
  return 0.5 * (p->j1 + m * l1 * l1 + m * l2 * l2 * s * s) * w1 * w1 + 0.5 * m * l2 * l2 * w2 * w2 -
         m * l1 * l2 * c * w1 * w2 + m * p->g * l2 * c + hk_rig_arm_energy(&p->a, x[4]);
}

static double xscale(const void *inst, int i) {
  return i <= 1 ? HK_TURN : i == 4 ? ((const hk_furuta *)inst)->a.ib : 1.0;
}

const hk_model_class hk_furuta_class = {
    HK_MODEL_BASE(furuta, furuta),
    HK_MODEL_FUNCS(furuta),
    .section = "§7.6",
    .header = "rigs/furuta.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
