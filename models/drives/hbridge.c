/* hbridge.c - averaged PWM H-bridge (a test-bench drive; see hbridge.h). */
#include "drives/hbridge.h"

#include "model_util.h"

static const hk_var us[] = {
    {"d", "1", -1, 1, 0, 1, HK_X_OTHER},
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"i_dc", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {
    {"U_dc", "V", 1e-3, 1e4, 24, 1, HK_X_OTHER},
    {"R_on", "ohm", 0, 100, 0.01, 1, HK_X_OTHER},
    {"D_t", "1", 0, 0.25, 0.01, 1, HK_X_OTHER},
    {"i_0", "A", 0, 1e4, 0, 1, HK_X_OTHER},
};
static const char *const ds[] = {"n_sat", "sgn_i"};
static const uint32_t ft[] = {3u, 3u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_hbridge *m = inst;
  hk_status st = hk_coef_check(&m->udc, p[0], "U_dc", msg);
  if (st == HK_OK) st = hk_coef_check(&m->r2, 2 * p[1], "2 R_on", msg);
  if (st == HK_OK) st = hk_coef_check(&m->dt2, 2 * p[2], "2 D_t", msg);
  m->zone = p[3] > 0;
  if (st == HK_OK) st = hk_coef_check(&m->inv_i0, m->zone ? 1 / p[3] : 0.0, "1/i_0", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_hbridge_y(inst, x, d, u, y);
}

/* once per step: count a saturated command, freeze the dead-time sign (catalogue §0.2 item 3) */
static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)x;
  if ((hk_gt(u[0], HK_R(1)) || hk_lt(u[0], HK_R(-1))) && d[0] < INT32_MAX) d[0]++;
  d[1] = hk_gt(u[1], HK_R(0)) ? 1 : hk_lt(u[1], HK_R(0)) ? -1 : 0;
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_hbridge *m = inst;
  (void)x, (void)fx, (void)fu, (void)yx;
  int lin = hk_le(u[0], HK_R(1)) && hk_ge(u[0], HK_R(-1));
  hk_real z = hk_mul(u[1], m->inv_i0);
  int inzone = m->zone && hk_lt(z, HK_R(1)) && hk_gt(z, HK_R(-1));
  hk_real de = hk_msub(hk_clamp(u[0], HK_R(-1), HK_R(1)), m->dt2, hk_hbridge_sign(m, d, u[1]));
  hk_real dde_di = inzone ? hk_neg(hk_mul(m->dt2, m->inv_i0)) : HK_R(0); /* d d_eff / d i_a */
  yu[0] = lin ? m->udc : HK_R(0);
  yu[1] = hk_sub(hk_mul(m->udc, dde_di), m->r2);
  yu[2] = lin ? u[1] : HK_R(0);
  yu[3] = hk_madd(de, u[1], dde_di);
}

const hk_model_class hk_hbridge_class = {
    .name = "hbridge",
    .section = "test-bench drive feeding E5 (§3.3): averaged PWM",
    .header = "drives/hbridge.h",
    .cname = "hbridge",
    .nx = 0, .nu = 2, .ny = 2, .np = 4, .nd = 2,
    .u = us, .y = ys, .p = ps,
    .d_names = ds,
    .feedthrough = ft,
    .size = sizeof(hk_hbridge),
    .init = init,
    .outputs = outputs,
    .partials = partials,
    .update = update,
};
