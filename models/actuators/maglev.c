/* maglev.c - the book's §3.7.9. */
#include "actuators/maglev.h"

#include <math.h>

#include "model_util.h"

#define MU_0 (4e-7 * 3.14159265358979323846) /* the book's mu_0 */

HK_MODEL_TABLES(maglev, HK_MAGLEV);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_maglev *m = inst;
  const hk_maglev_params *pp = HK_PARAMS(maglev, p);
  double mass = pp->m, g = pp->g, r = pp->R, n = pp->N, a = pp->A, z0 = pp->z_0, zd = pp->z_d, zf = pp->z_f;
  if (!(zf > zd)) {
    hk_msgf(msg, "z_f = %g m must exceed z_d = %g m (the floor lies below the operating point)", zf, zd);
    return HK_EINVAL;
  }
  m->m = mass, m->g = g, m->zd = zd, m->z0 = z0;
  m->mu_an2 = MU_0 * a * n * n;
  m->zb = zd + z0;
  m->vb = hk_dsqrt(g * m->zb);
  m->id = hk_dsqrt(2 * mass * g / m->mu_an2) * m->zb; /* (3.194) */
  double ld = m->mu_an2 / m->zb;
  hk_status st = hk_coef_check(&m->wb, hk_dsqrt(g / m->zb), "sqrt(g/(z_d+z_0))", msg);
  if (st == HK_OK) st = hk_coef_check(&m->z0s, z0 / m->zb, "z_0/(z_d+z_0)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->zfs, zf / m->zb, "z_f/(z_d+z_0)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_li, 1 / (ld * m->id), "1/(L(z_d) i_d)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->r_l, r / ld, "R/L(z_d)", msg);
  /* at the magnet face the per-unit force is q^2 with s = z_0/z_b: with ip up to ~5 it must
   * still fit, so (z_b/z_0)^2 gets a margin of 25 */
  hk_real tmp;
  if (st == HK_OK) st = hk_coef_check(&tmp, 25 * (m->zb / z0) * (m->zb / z0), "(z_d+z_0)/z_0 (force at the magnet)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->z_out, m->zb, "z_d+z_0", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->i_out, m->id, "i_d", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->f_out, mass * g, "m g", msg);
  return st;
}

static void start(const void *inst, hk_real *x, int32_t *d) {
  const hk_maglev *m = inst;
  x[0] = hk_from_double(m->zd / m->zb);
  x[1] = HK_R(0);
  x[2] = HK_R(1);
  d[0] = 0;
}

HK_MODEL_SHIMS(maglev)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_maglev *m = inst;
  hk_real s = hk_add(x[0], m->z0s), q = hk_div(x[2], s);
  hk_real q_s = hk_div(q, s);                            /* q/s = -dq/dzp */
  hk_real two_wb = hk_add(m->wb, m->wb);
  for (int i = 0; i < 9; i++) fx[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 3; i++) fu[i] = HK_R(0), yu[i] = HK_R(0);
  if (d[0] == 0) {
    fx[1] = m->wb;
    fx[3] = hk_mul(two_wb, hk_mul(q, q_s));     /* d/dzp of w_b(1 - q^2) */
    fx[5] = hk_neg(hk_div(hk_mul(two_wb, q), s)); /* d/dip */
  }
  hk_real wv = hk_mul(m->wb, x[1]);
  fx[6] = hk_msub(hk_msub(hk_mul(m->inv_li, u[0]), m->r_l, x[2]), wv, q_s);
  fx[7] = hk_mul(m->wb, q);
  fx[8] = hk_add(hk_neg(hk_mul(s, m->r_l)), hk_div(wv, s));
  fu[2] = hk_mul(s, m->inv_li);
  yx[0] = m->z_out.lin;
  yx[5] = m->i_out.lin;
  hk_real mg2 = hk_add(m->f_out.lin, m->f_out.lin);
  yx[6] = hk_mul(mg2, hk_mul(q, q_s));           /* dF/dzp = 2 m g q^2/s */
  yx[8] = hk_neg(hk_div(hk_mul(mg2, q), s));     /* dF/dip */
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_maglev *m = inst;
  (void)u;
  hk_real a = hk_maglev_acc(m, x);
  /* release when the net force points away from the stop */
  if ((d[0] < 0 && hk_gt(a, HK_R(0))) || (d[0] > 0 && hk_lt(a, HK_R(0)))) d[0] = 0;
  /* a free ball past a stop, or on it and moving into it, lands (a just released ball sits on
   * the stop with zero velocity and is left free) */
  if (d[0] == 0 && (hk_lt(x[0], HK_R(0)) || (hk_eq(x[0], HK_R(0)) && hk_lt(x[1], HK_R(0))))) {
    x[0] = HK_R(0), x[1] = HK_R(0), d[0] = -1; /* plastic impact on the magnet */
  } else if (d[0] == 0 && (hk_gt(x[0], m->zfs) || (hk_eq(x[0], m->zfs) && hk_gt(x[1], HK_R(0))))) {
    x[0] = m->zfs, x[1] = HK_R(0), d[0] = 1; /* on the floor */
  }
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_maglev *m = inst;
  (void)d;
  double z = hk_to_double(x[0]) * m->zb, v = hk_to_double(x[1]) * m->vb, i = hk_to_double(x[2]) * m->id;
  double l = m->mu_an2 / (z + m->z0); /* (3.188) */
  return 0.5 * l * i * i + 0.5 * m->m * v * v - m->m * m->g * z;
}

static double xscale(const void *inst, int i) {
  const hk_maglev *m = inst;
  return i == 0 ? m->zb : i == 1 ? m->vb : m->id;
}

const hk_model_class hk_maglev_class = {
    HK_MODEL_BASE(maglev, maglev),
    HK_MODEL_FUNCS(maglev),
    .section = "§3.7.9",
    .header = "actuators/maglev.h",
    .init = init,
    .start = start,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
