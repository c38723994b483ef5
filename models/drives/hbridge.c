/* hbridge.c - averaged PWM H-bridge (a test-bench drive; see hbridge.h). */
#include "drives/hbridge.h"

#include "model_util.h"

HK_MODEL_TABLES(hbridge, HK_HBRIDGE);
static const uint32_t ft[] = {3u, 3u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_hbridge *m = inst;
  const hk_hbridge_params *pp = HK_PARAMS(hbridge, p);
  hk_status st = hk_coef_check(&m->udc, pp->U_dc, "U_dc", msg);
  if (st == HK_OK) st = hk_coef_check(&m->r2, 2 * pp->R_on, "2 R_on", msg);
  if (st == HK_OK) st = hk_coef_check(&m->dt2, 2 * pp->D_t, "2 D_t", msg);
  m->zone = pp->i_0 > 0;
  if (st == HK_OK) st = hk_coef_check(&m->inv_i0, m->zone ? 1 / pp->i_0 : 0.0, "1/i_0", msg);
  return st;
}

HK_MODEL_Y_SHIM(hbridge)

/* once per step: count a saturated command, freeze the dead-time sign */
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
    HK_MODEL_BASE(hbridge, hbridge),
    .outputs = hk_hbridge_outputs_,
    .section = "test-bench drive feeding the DC motor of §3.3: averaged PWM",
    .header = "drives/hbridge.h",
    .feedthrough = ft,
    .init = init,
    .partials = partials,
    .update = update,
};
