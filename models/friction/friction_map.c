/* friction_map.c - the book's §5.2.1-5.2.2. */
#include "friction/friction_map.h"

#include "model_util.h"

HK_MODEL_TABLES(friction_map, HK_FRICTION_MAP);
HK_MODEL_TABLES(friction_map_rot, HK_FRICTION_MAP_ROT);
static const uint32_t feed[] = {0x1u};

static hk_status init_common(hk_friction_map *m, double F_c, double F_s, double v_s, double F_v, double form,
                             double F_c_neg, double F_s_neg, hk_msg *msg) {
  if (F_s < F_c || F_s_neg < F_c_neg) {
    int n = F_s_neg < F_c_neg;
    hk_msgf(msg, "%s = %g < %s = %g: the stiction level must be at least the Coulomb level", n ? "F_s_neg" : "F_s",
            n ? F_s_neg : F_s, n ? "F_c_neg" : "F_c", n ? F_c_neg : F_c);
    return HK_EINVAL;
  }
  hk_status st = hk_stribeck_init(&m->pos, F_c, F_s, v_s, form, 1.0, msg);
  if (st == HK_OK) st = hk_stribeck_init(&m->neg, F_c_neg, F_s_neg, v_s, form, 1.0, msg);
  if (st == HK_OK) st = hk_coef_check(&m->fv, F_v, "F_v", msg);
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_friction_map_params *pp = HK_PARAMS(friction_map, p);
  return init_common(inst, pp->F_c, pp->F_s, pp->v_s, pp->F_v, pp->form, pp->F_c_neg, pp->F_s_neg, msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  const hk_friction_map_rot_params *pp = HK_PARAMS(friction_map_rot, p);
  return init_common(inst, pp->F_c, pp->F_s, pp->v_s, pp->F_v, pp->form, pp->F_c_neg, pp->F_s_neg, msg);
}

HK_MODEL_Y_SHIM(friction_map)

#define HK_FMAP_CLASS(NAME, INIT)                                                                  \
  {                                                                                              \
    HK_MODEL_BASE(NAME, friction_map), .section = "§5.2.1-5.2.2", .header = "friction/friction_map.h", \
    .feedthrough = feed, .init = INIT, .outputs = hk_friction_map_outputs_,                      \
  }

const hk_model_class hk_friction_map_class = HK_FMAP_CLASS(friction_map, init);
const hk_model_class hk_friction_map_rot_class = HK_FMAP_CLASS(friction_map_rot, init_rot);
