/* two_mass.c - the book's §3.5.1-3.5.5. */
#include "transmissions/two_mass.h"

#include "model_util.h"

HK_MODEL_TABLES(two_mass, HK_TWO_MASS);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_mass *m = inst;
  const hk_two_mass_params *pp = HK_PARAMS(two_mass, p);
  hk_status st = hk_scoef_set(&m->inv_jm, 1 / pp->J_m, "1/J_m", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_jl, 1 / pp->J_L, "1/J_L", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->k, pp->K, "K", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->d, pp->D, "D", msg);
  if (st == HK_OK) st = hk_turn_coef(&m->turn, msg);
  m->jm = pp->J_m, m->jl = pp->J_L, m->k_si = pp->K;
  return st;
}

HK_MODEL_SHIMS(two_mass)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_two_mass *m = inst;
  (void)x, (void)d, (void)u;
  hk_real dm = hk_mul(m->inv_jm.c, m->d.c), dl = hk_mul(m->inv_jl.c, m->d.c), z = HK_R(0);
  /* rows: w_m, w_L, K theta_e, theta_m; T_s = D (w_m - w_L) - x2 */
  const hk_real a[16] = {hk_neg(dm), dm,         m->inv_jm.c,        z,
                         dl,         hk_neg(dl), hk_neg(m->inv_jl.c), z,
                         hk_neg(m->k.c), m->k.c, z,                  z,
                         m->turn.c,  z,          z,                  z};
  const hk_real b[8] = {m->inv_jm.c, z, z, hk_neg(m->inv_jl.c), z, z, z, z};
  const hk_real c[16] = {HK_R(1), z, z, z, z, HK_R(1), z, z, m->d.c, hk_neg(m->d.c), HK_R(-1), z, z, z, z, HK_R(1)};
  for (int i = 0; i < 16; i++) fx[i] = a[i], yx[i] = c[i];
  for (int i = 0; i < 8; i++) fu[i] = b[i], yu[i] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[3], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_two_mass *m = inst;
  (void)d;
  double wm = hk_to_double(x[0]), wl = hk_to_double(x[1]), ts = hk_to_double(x[2]);
  return 0.5 * m->jm * wm * wm + 0.5 * m->jl * wl * wl + 0.5 * ts * ts / m->k_si;
}

static double xscale(const void *inst, int i) {
  const hk_two_mass *m = inst;
  return i == 2 ? 1 / m->k_si : hk_two_mass_xt_[i].scale;
}

const hk_model_class hk_two_mass_class = {
    HK_MODEL_BASE(two_mass, two_mass),
    HK_MODEL_FUNCS(two_mass),
    .section = "§3.5.1-3.5.5",
    .header = "transmissions/two_mass.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
