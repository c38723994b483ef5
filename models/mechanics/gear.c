/* gear.c - the book's §3.2.3. */
#include "mechanics/gear.h"

#include "model_util.h"

HK_MODEL_TABLES(gear, HK_GEAR);
static const uint32_t feed[] = {0x1u, 0x2u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_gear *m = inst;
  return hk_scoef_set(&m->n, HK_PARAMS(gear, p)->n, "n", msg);
}

HK_MODEL_Y_SHIM(gear)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_gear *m = inst;
  (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  yu[0] = m->n.c, yu[1] = HK_R(0);
  yu[2] = HK_R(0), yu[3] = m->n.c;
}

const hk_model_class hk_gear_class = {
    HK_MODEL_BASE(gear, gear),
    .outputs = hk_gear_outputs_,
    .section = "§3.2.3",
    .header = "mechanics/gear.h",
    .feedthrough = feed,
    .init = init,
    .partials = partials,
};
