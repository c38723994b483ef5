/* rack_pinion.c - seed §3.2.5 (E3). */
#include "mechanics/rack_pinion.h"

#include "model_util.h"

static const hk_var us[] = {
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {{"r", "m", 1e-5, 1e3, 0.05, 1, HK_X_OTHER}};
static const uint32_t feed[] = {0x1u, 0x2u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rack_pinion *m = inst;
  return hk_scoef_set(&m->r, p[0], "r", msg);
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_rack_pinion_y(inst, x, d, u, y);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_rack_pinion *m = inst;
  (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  yu[0] = m->r.c, yu[1] = HK_R(0);
  yu[2] = HK_R(0), yu[3] = m->r.c;
}

const hk_model_class hk_rack_pinion_class = {
    .name = "rack_pinion",
    .section = "§3.2.5 (E3)",
    .header = "mechanics/rack_pinion.h",
    .cname = "rack_pinion",
    .nx = 0, .nu = 2, .ny = 2, .np = 1, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = feed,
    .size = sizeof(hk_rack_pinion),
    .init = init,
    .outputs = outputs,
    .partials = partials,
};
