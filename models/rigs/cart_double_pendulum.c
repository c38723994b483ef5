/* cart_double_pendulum.c - the book's §7.5.2: cart, two pendula, DC motor. */
#include "rigs/cart_double_pendulum.h"

HK_MODEL_TABLES(cart_double_pendulum, HK_CART_DOUBLE_PENDULUM);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_cart_double_pendulum *m = inst;
  const hk_cart_double_pendulum_params *pp = HK_PARAMS(cart_double_pendulum, p);
  const double mk[2] = {pp->m_b, pp->m_c}, lk[2] = {pp->L_b, pp->L_c};
  return hk_rig_cart_init(&m->c, 2, pp->m_v, mk, lk, HK_RIG_CART_DRIVE_ARGS(pp), msg);
}

const hk_model_class hk_cart_double_pendulum_class = {
    HK_MODEL_BASE(cart_double_pendulum, cart_double_pendulum),
    .section = "§7.5.2",
    .header = "rigs/cart_double_pendulum.h",
    .init = init,
    .outputs = hk_rig_cart_cls_outputs,
    .derivs = hk_rig_cart_cls_derivs,
    .partials = hk_rig_cart_cls_partials,
    .update = hk_rig_cart_cls_update,
    .energy = hk_rig_cart_cls_energy,
    .xscale = hk_rig_cart_cls_xscale,
};
