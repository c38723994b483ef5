/* two_mass.c - seed §3.5.1-3.5.5 (E7). */
#include "transmissions/two_mass.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"theta_e", "rad", -1e4, 1e4, 0, 1, HK_X_POS}, /* base 1/K: xscale */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
};
static const hk_var us[] = {
    {"T_m", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_e", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_s", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
/* nominal: Figure 3.11 (line 3700) */
static const hk_var ps[] = {
    {"J_m", "kg m^2", 1e-12, 1e6, 1.0, 1, HK_X_OTHER},
    {"J_L", "kg m^2", 1e-12, 1e6, 1.0, 1, HK_X_OTHER},
    {"K", "N m/rad", 1e-9, 1e9, 0.5, 1, HK_X_OTHER},
    {"D", "N m s/rad", 0, 1e9, 0.01, 1, HK_X_OTHER},
};
static const char *const ds[] = {"theta_m_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_mass *m = inst;
  hk_status st = hk_scoef_set(&m->inv_jm, 1 / p[0], "1/J_m", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->inv_jl, 1 / p[1], "1/J_L", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->k, p[2], "K", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->d, p[3], "D", msg);
  if (st == HK_OK) st = hk_turn_coef(&m->turn, msg);
  m->jm = p[0], m->jl = p[1], m->k_si = p[2];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_two_mass_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_two_mass_dx(inst, x, d, u, dx);
}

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
  return i == 2 ? 1 / m->k_si : xs[i].scale;
}

const hk_model_class hk_two_mass_class = {
    .name = "two_mass",
    .section = "§3.5.1-3.5.5 (E7)",
    .header = "transmissions/two_mass.h",
    .cname = "two_mass",
    .nx = 4, .nu = 2, .ny = 4, .np = 4, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = ds,
    .size = sizeof(hk_two_mass),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
