/* rack_pinion.c - the book's §3.2.5. */
#include "mechanics/rack_pinion.h"

#include "model_util.h"

HK_MODEL_TABLES(rack_pinion, HK_RACK_PINION);
static const uint32_t feed[] = {0x1u, 0x2u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rack_pinion *m = inst;
  return hk_scoef_set(&m->r, HK_PARAMS(rack_pinion, p)->r, "r", msg);
}

HK_MODEL_Y_SHIM(rack_pinion)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_rack_pinion *m = inst;
  (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  yu[0] = m->r.c, yu[1] = HK_R(0);
  yu[2] = HK_R(0), yu[3] = m->r.c;
}

const hk_model_class hk_rack_pinion_class = {
    HK_MODEL_BASE(rack_pinion, rack_pinion),
    .outputs = hk_rack_pinion_outputs_,
    .section = "§3.2.5",
    .header = "mechanics/rack_pinion.h",
    .feedthrough = feed,
    .init = init,
    .partials = partials,
};
