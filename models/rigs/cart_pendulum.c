/* cart_pendulum.c - seed §7.5.1 (catalogue §3.5): cart, one pendulum, DC motor. */
#include "rigs/cart_pendulum.h"

static const hk_var xs[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_POS},
    {"th", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"i_a", "A", -1e3, 1e3, 0, 1, HK_X_OTHER}, /* per-unit of I_b (xscale) */
};
static const hk_var us[] = {HK_RIG_CART_INPUTS};
static const hk_var ys[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"th", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal values [illustrative]: see the header */
static const hk_var ps[] = {
    HK_RIG_CART_MASS_PARAM,
    {"m_b", "kg", 1e-4, 1e4, 0.23, 1, HK_X_OTHER},
    {"L_b", "m", 1e-3, 1e2, 0.33, 1, HK_X_OTHER},
    {"g", "m/s^2", 0, 100, 9.81, 1, HK_X_OTHER},
    HK_RIG_CART_DRIVE_PARAMS,
};
static const char *const dn[] = {"th_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_cart_pendulum *m = inst;
  return hk_rig_cart_init(&m->c, 1, p[0], &p[1], &p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], msg);
}

const hk_model_class hk_cart_pendulum_class = {
    .name = "cart_pendulum",
    .section = "§7.5.1 (ch6-13 §3.5)",
    .header = "rigs/cart_pendulum.h",
    .cname = "cart_pendulum",
    .nx = 5, .nu = 2, .ny = 5, .np = 11, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_cart_pendulum),
    .init = init,
    .outputs = hk_rig_cart_cls_outputs,
    .derivs = hk_rig_cart_cls_derivs,
    .partials = hk_rig_cart_cls_partials,
    .update = hk_rig_cart_cls_update,
    .energy = hk_rig_cart_cls_energy,
    .xscale = hk_rig_cart_cls_xscale,
};
