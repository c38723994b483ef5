/* speed_load.c - the book's §3.2.6. */
#include "mechanics/speed_load.h"

HK_MODEL_TABLES(speed_load, HK_SPEED_LOAD);
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_speed_load *m = inst;
  const hk_speed_load_params *pp = HK_PARAMS(speed_load, p);
  hk_status st = hk_scoef_set(&m->k1, pp->k_1, "k_1", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->k2, pp->k_2, "k_2", msg);
  return st;
}

HK_MODEL_Y_SHIM(speed_load)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_speed_load *m = inst;
  (void)x, (void)d, (void)fx, (void)fu, (void)yx;
  yu[0] = hk_add(m->k1.c, hk_muli(hk_mul(m->k2.c, hk_abs(u[0])), 2));
}

const hk_model_class hk_speed_load_class = {
    HK_MODEL_BASE(speed_load, speed_load),
    .outputs = hk_speed_load_outputs_,
    .section = "§3.2.6, eqs (3.20)-(3.21)",
    .header = "mechanics/speed_load.h",
    .feedthrough = feed,
    .init = init,
    .partials = partials,
};
