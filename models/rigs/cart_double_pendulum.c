/* cart_double_pendulum.c - seed §7.5.2 (catalogue §3.5): cart, two pendula, DC motor. */
#include "rigs/cart_double_pendulum.h"

static const hk_var xs[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_POS},
    {"th_b", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
    {"th_c", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_b", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w_c", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"i_a", "A", -1e3, 1e3, 0, 1, HK_X_OTHER}, /* per-unit of I_b (xscale) */
};
static const hk_var us[] = {HK_RIG_CART_INPUTS};
static const hk_var ys[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"th_b", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"th_c", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_b", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_c", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal values [illustrative]: see the header */
static const hk_var ps[] = {
    HK_RIG_CART_MASS_PARAM,
    {"m_b", "kg", 1e-4, 1e4, 0.23, 1, HK_X_OTHER},
    {"L_b", "m", 1e-3, 1e2, 0.33, 1, HK_X_OTHER},
    {"m_c", "kg", 1e-4, 1e4, 0.1, 1, HK_X_OTHER},
    {"L_c", "m", 1e-3, 1e2, 0.15, 1, HK_X_OTHER},
    {"g", "m/s^2", 0, 100, 9.81, 1, HK_X_OTHER},
    HK_RIG_CART_DRIVE_PARAMS,
};
static const char *const dn[] = {"th_b_rev", "th_c_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_cart_double_pendulum *m = inst;
  const double mk[2] = {p[1], p[3]}, lk[2] = {p[2], p[4]};
  return hk_rig_cart_init(&m->c, 2, p[0], mk, lk, p[5], p[6], p[7], p[8], p[9], p[10], p[11], p[12], msg);
}

const hk_model_class hk_cart_double_pendulum_class = {
    .name = "cart_double_pendulum",
    .section = "§7.5.2 (ch6-13 §3.5)",
    .header = "rigs/cart_double_pendulum.h",
    .cname = "cart_double_pendulum",
    .nx = 7, .nu = 2, .ny = 7, .np = 13, .nd = 2,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_cart_double_pendulum),
    .init = init,
    .outputs = hk_rig_cart_cls_outputs,
    .derivs = hk_rig_cart_cls_derivs,
    .partials = hk_rig_cart_cls_partials,
    .update = hk_rig_cart_cls_update,
    .energy = hk_rig_cart_cls_energy,
    .xscale = hk_rig_cart_cls_xscale,
};
