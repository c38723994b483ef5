/* ac_supply.c - rotating stator voltage vector (excitation for induction_motor, the book's §3.9 (3.292)). */
#include "motors/ac_supply.h"

#include "model_util.h"

HK_MODEL_TABLES_SIGNALS(ac_supply, HK_AC_SUPPLY);

static const uint32_t feedthrough[] = {1u << 0, 1u << 0, 0};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  (void)inst, (void)p, (void)msg;
  return HK_OK;
}

HK_MODEL_SHIMS(ac_supply)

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
    HK_MODEL_BASE(ac_supply, ac_supply),
    HK_MODEL_FUNCS(ac_supply),
    .section = "§3.9, eq (3.292)",
    .header = "motors/ac_supply.h",
    .feedthrough = feedthrough,
    .init = init,
    .partials = partials,
    .update = update,
};
