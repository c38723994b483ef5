/* gear.c - seed §3.2.3 (E2). */
#include "mechanics/gear.h"

#include "model_util.h"

static const hk_var us[] = {
    {"w_in", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_out", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"w_out", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_in", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {{"n", "1", 1e-4, 1e4, 0.1, 1, HK_X_OTHER}};
static const uint32_t feed[] = {0x1u, 0x2u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_gear *m = inst;
  return hk_scoef_set(&m->n, p[0], "n", msg);
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_gear_y(inst, x, d, u, y);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_gear *m = inst;
  (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  yu[0] = m->n.c, yu[1] = HK_R(0);
  yu[2] = HK_R(0), yu[3] = m->n.c;
}

const hk_model_class hk_gear_class = {
    .name = "gear",
    .section = "§3.2.3 (E2)",
    .header = "mechanics/gear.h",
    .cname = "gear",
    .nx = 0, .nu = 2, .ny = 2, .np = 1, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = feed,
    .size = sizeof(hk_gear),
    .init = init,
    .outputs = outputs,
    .partials = partials,
};
