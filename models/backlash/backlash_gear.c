/* backlash_gear.c - seed §3.6.2 (E10). */
#include "backlash/backlash_gear.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"phi", "rad", -1e3, 1e3, 0, 1, HK_X_POS}, /* per-unit, base phi_b (xscale) */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
};
static const hk_var us[] = {
    {"T_m", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_e", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_L", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_g", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"phi", "rad", -1e3, 1e3, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
/* nominal: a 1e-3 kg m^2 servo motor through a 10:1 reduction (n = 0.1) to a 0.5 kg m^2 load,
 * 0.005 rad (motor side) backlash, K = 1000 N m/rad: w_g = sqrt(1.2e6) = 1095 rad/s */
static const hk_var ps[] = {
    {"J_m", "kg m^2", 1e-9, 1e6, 1e-3, 1, HK_X_OTHER},
    {"J_L", "kg m^2", 1e-9, 1e6, 0.5, 1, HK_X_OTHER},
    {"n", "-", 1e-4, 1e4, 0.1, 1, HK_X_OTHER},
    {"K", "N m/rad", 1e-3, 1e12, 1000, 1, HK_X_OTHER},
    {"delta", "rad", 0, 1, 0.005, 1, HK_X_OTHER},
    {"D", "N m s/rad", 0, 1e9, 0, 1, HK_X_OTHER},
    {"T_r", "N m", 1e-9, 1e9, 5, 1, HK_X_OTHER},
};
static const char *const ds[] = {"rev_m"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_backlash_gear *m = inst;
  m->jm = p[0], m->jl = p[1], m->k = p[3], m->delta = p[4];
  hk_status st = hk_bl_spring_init(&m->sp, p[3], p[4], p[5], p[6], &m->phib, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jm, 1 / p[0], "1/J_m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_njl, 1 / (p[2] * p[1]), "1/(n J_L)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_jl, 1 / p[1], "1/J_L", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_n, 1 / p[2], "1/n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_phib, 1 / m->phib, "1/phi_b (phi_b = delta + T_r/K)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->w_turn, 1 / HK_TURN, "1/(2 pi)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&m->phi_out, m->phib, "phi_b", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_backlash_gear_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_backlash_gear_dx(inst, x, d, u, dx);
}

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
  return i == 2 ? m->phib : xs[i].scale;
}

const hk_model_class hk_backlash_gear_class = {
    .name = "backlash_gear",
    .section = "§3.6.2 (E10)",
    .header = "backlash/backlash_gear.h",
    .cname = "backlash_gear",
    .nx = 4, .nu = 2, .ny = 5, .np = 7, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = ds,
    .size = sizeof(hk_backlash_gear),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
