/* cart_pendulum.c - the book's §7.5.1: cart, one pendulum, DC motor. */
#include "rigs/cart_pendulum.h"

HK_MODEL_TABLES(cart_pendulum, HK_CART_PENDULUM);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_cart_pendulum *m = inst;
  const hk_cart_pendulum_params *pp = HK_PARAMS(cart_pendulum, p);
  return hk_rig_cart_init(&m->c, 1, pp->m_v, &pp->m_b, &pp->L_b, HK_RIG_CART_DRIVE_ARGS(pp), msg);
}

const hk_model_class hk_cart_pendulum_class = {
    HK_MODEL_BASE(cart_pendulum, cart_pendulum),
    .section = "§7.5.1",
    .header = "rigs/cart_pendulum.h",
    .init = init,
    .outputs = hk_rig_cart_cls_outputs,
    .derivs = hk_rig_cart_cls_derivs,
    .partials = hk_rig_cart_cls_partials,
    .update = hk_rig_cart_cls_update,
    .energy = hk_rig_cart_cls_energy,
    .xscale = hk_rig_cart_cls_xscale,
};
