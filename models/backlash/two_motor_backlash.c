/* two_motor_backlash.c - seed §3.6.4 (E12). */
#include "backlash/two_motor_backlash.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"w_1", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_2", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"phi_1", "rad", -1e3, 1e3, 0, 1, HK_X_POS}, /* per-unit, base phi_b (xscale) */
    {"phi_2", "rad", -1e3, 1e3, 0, 1, HK_X_POS},
};
static const hk_var us[] = {
    {"T_m1", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_m2", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_e", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"w_1", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_2", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_g1", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_g2", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"phi_1", "rad", -1e3, 1e3, 0, 1, HK_X_OTHER},
    {"phi_2", "rad", -1e3, 1e3, 0, 1, HK_X_OTHER},
};
/* nominal: two 1e-3 kg m^2 motors through 10:1 reductions (n = 0.1) to a 0.5 kg m^2 load,
 * 0.005 rad backlash, K = 1000 N m/rad, rated gear torque 5 N m (phi_b = 0.01 rad) */
static const hk_var ps[] = {
    {"J_1", "kg m^2", 1e-9, 1e6, 1e-3, 1, HK_X_OTHER},
    {"J_2", "kg m^2", 1e-9, 1e6, 1e-3, 1, HK_X_OTHER},
    {"J_L", "kg m^2", 1e-9, 1e6, 0.5, 1, HK_X_OTHER},
    {"n", "-", 1e-4, 1e4, 0.1, 1, HK_X_OTHER},
    {"K", "N m/rad", 1e-3, 1e12, 1000, 1, HK_X_OTHER},
    {"delta", "rad", 0, 1, 0.005, 1, HK_X_OTHER},
    {"D", "N m s/rad", 0, 1e9, 0, 1, HK_X_OTHER},
    {"T_r", "N m", 1e-9, 1e9, 5, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_two_motor_backlash *m = inst;
  m->j1 = p[0], m->j2 = p[1], m->jl = p[2], m->k = p[4], m->delta = p[5];
  hk_status st = hk_bl_spring_init(&m->sp, p[4], p[5], p[6], p[7], &m->phib, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_j1, 1 / p[0], "1/J_1", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_j2, 1 / p[1], "1/J_2", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_njl, 1 / (p[3] * p[2]), "1/(n J_L)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jl, 1 / p[2], "1/J_L", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_n, 1 / p[3], "1/n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_phib, 1 / m->phib, "1/phi_b (phi_b = delta + T_r/K)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->phi_out, m->phib, "phi_b", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_two_motor_backlash_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_two_motor_backlash_dx(inst, x, d, u, dx);
}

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
  return i >= 3 ? m->phib : xs[i].scale;
}

const hk_model_class hk_two_motor_backlash_class = {
    .name = "two_motor_backlash",
    .section = "§3.6.4 (E12)",
    .header = "backlash/two_motor_backlash.h",
    .cname = "two_motor_backlash",
    .nx = 5, .nu = 3, .ny = 7, .np = 8, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_two_motor_backlash),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
