/* ac_supply.c - rotating stator voltage vector (excitation for E20/E21, seed §3.9 (3.292)). */
#include "motors/ac_supply.h"

#include "model_util.h"

static const hk_var xs[] = {{"phi", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER}};
static const hk_var us[] = {
    {"U", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"f", "Hz", -1e4, 1e4, 50, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"u_b", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"phi", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
static const uint32_t feedthrough[] = {1u << 0, 1u << 0, 0};
static const char *const d_names[] = {"rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  (void)inst, (void)p, (void)msg;
  return HK_OK;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_ac_supply_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_ac_supply_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)inst, (void)d;
  hk_real tp = HK_R(6.283185307179586), a = hk_mul(tp, x[0]), c = hk_cos(a), s = hk_sin(a);
  fx[0] = HK_R(0);
  fu[0] = HK_R(0), fu[1] = HK_R(1);
  yx[0] = hk_neg(hk_mul(hk_mul(u[0], tp), s));
  yx[1] = hk_mul(hk_mul(u[0], tp), c);
  yx[2] = HK_R(1);
  yu[0] = c, yu[1] = HK_R(0);
  yu[2] = s, yu[3] = HK_R(0);
  yu[4] = HK_R(0), yu[5] = HK_R(0);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[0], &d[0]);
}

const hk_model_class hk_ac_supply_class = {
    .name = "ac_supply",
    .section = "§3.9 (3.292) (E20/E21 excitation)",
    .header = "motors/ac_supply.h",
    .cname = "ac_supply",
    .nx = 1, .nu = 2, .ny = 3, .np = 0, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = NULL,
    .d_names = d_names,
    .feedthrough = feedthrough,
    .size = sizeof(hk_ac_supply),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
};
