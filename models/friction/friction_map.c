/* friction_map.c - seed §5.2.1-5.2.2 (F1). */
#include "friction/friction_map.h"

#include "model_util.h"

static const hk_var us[] = {{"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys[] = {{"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ps[] = {
    {"F_c", "N", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"F_s", "N", 0, 1e6, 1.5, 1, HK_X_OTHER},
    {"v_s", "m/s", 1e-9, 1e6, 0.01, 1, HK_X_OTHER},
    {"F_v", "N s/m", 0, 1e6, 0.4, 1, HK_X_OTHER},
    {"form", "-", 0, 2, 2, 1, HK_X_OTHER},
    {"F_c_neg", "N", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"F_s_neg", "N", 0, 1e6, 1.5, 1, HK_X_OTHER},
};
static const hk_var us_rot[] = {{"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys_rot[] = {{"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ps_rot[] = {
    {"F_c", "N m", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"F_s", "N m", 0, 1e6, 1.5, 1, HK_X_OTHER},
    {"v_s", "rad/s", 1e-9, 1e6, 0.01, 1, HK_X_OTHER},
    {"F_v", "N m s/rad", 0, 1e6, 0.4, 1, HK_X_OTHER},
    {"form", "-", 0, 2, 2, 1, HK_X_OTHER},
    {"F_c_neg", "N m", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"F_s_neg", "N m", 0, 1e6, 1.5, 1, HK_X_OTHER},
};
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_friction_map *m = inst;
  if (p[1] < p[0] || p[6] < p[5]) {
    int n = p[6] < p[5];
    hk_msgf(msg, "%s = %g < %s = %g: the stiction level must be at least the Coulomb level", n ? "F_s_neg" : "F_s",
            p[n ? 6 : 1], n ? "F_c_neg" : "F_c", p[n ? 5 : 0]);
    return HK_EINVAL;
  }
  hk_status st = hk_stribeck_init(&m->pos, p[0], p[1], p[2], p[4], 1.0, msg);
  if (st == HK_OK) st = hk_stribeck_init(&m->neg, p[5], p[6], p[2], p[4], 1.0, msg);
  if (st == HK_OK) st = hk_coef_check(&m->fv, p[3], "F_v", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_friction_map_y(inst, x, d, u, y);
}

#define HK_FMAP_CLASS(NAME, U, Y, P)                                                            \
  {                                                                                           \
    .name = NAME, .section = "§5.2.1-5.2.2 (F1)", .header = "friction/friction_map.h",          \
    .cname = "friction_map", .nx = 0, .nu = 1, .ny = 1, .np = 7, .nd = 0, .u = U, .y = Y, .p = P, \
    .feedthrough = feed, .size = sizeof(hk_friction_map), .init = init, .outputs = outputs,     \
  }

const hk_model_class hk_friction_map_class = HK_FMAP_CLASS("friction_map", us, ys, ps);
const hk_model_class hk_friction_map_rot_class = HK_FMAP_CLASS("friction_map_rot", us_rot, ys_rot, ps_rot);
