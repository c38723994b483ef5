/* cart_pendulum.c - seed §7.5.1 (catalogue §3.5): cart, one pendulum, DC motor. */
#include "rigs/cart_pendulum.h"

static const hk_var xs[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_POS},
    {"th", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"i_a", "A", -1e3, 1e3, 0, 1, HK_X_OTHER}, /* per-unit of I_b (xscale) */
};
static const hk_var us[] = {
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F_d", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"th", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal values [illustrative]: see the header */
static const hk_var ps[] = {
    {"m_v", "kg", 1e-3, 1e4, 0.94, 1, HK_X_OTHER},
    {"m_b", "kg", 1e-4, 1e4, 0.23, 1, HK_X_OTHER},
    {"L_b", "m", 1e-3, 1e2, 0.33, 1, HK_X_OTHER},
    {"g", "m/s^2", 0, 100, 9.81, 1, HK_X_OTHER},
    {"r", "m", 1e-4, 10, 6.35e-3, 1, HK_X_OTHER},
    {"J_m", "kg m^2", 0, 1e3, 5.4e-6, 1, HK_X_OTHER},
    {"K", "N m/A", 1e-9, 1e3, 0.0285, 1, HK_X_OTHER},
    {"R_a", "ohm", 1e-4, 1e6, 2.6, 1, HK_X_OTHER},
    {"L_a", "H", 1e-9, 1e3, 1.8e-4, 1, HK_X_OTHER},
    {"b", "N s/m", 0, 1e6, 5.4, 1, HK_X_OTHER},
    {"U_n", "V", 1e-3, 1e6, 24.0, 1, HK_X_OTHER},
};
static const char *const dn[] = {"th_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_cart_pendulum *m = inst;
  return hk_rig_cart_init(&m->c, 1, p[0], &p[1], &p[2], p[3], p[4], p[5], p[6], p[7], p[8], p[9], p[10], msg);
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_cart_pendulum_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_cart_pendulum_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)d;
  hk_rig_cart_partials(&((const hk_cart_pendulum *)inst)->c, x, u, fx, fu, yx, yu);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)u;
  hk_rig_cart_wrap(&((const hk_cart_pendulum *)inst)->c, x, d);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_rig_cart_energy(&((const hk_cart_pendulum *)inst)->c, x);
}

static double xscale(const void *inst, int i) { return hk_rig_cart_xscale(&((const hk_cart_pendulum *)inst)->c, i); }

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
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
