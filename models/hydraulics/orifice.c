/* orifice.c - the book's §4.2.2-4.2.3. */
#include "hydraulics/orifice.h"

HK_MODEL_TABLES(orifice, HK_ORIFICE);
HK_MODEL_TABLES(orifice_turb, HK_ORIFICE_TURB);

static const uint32_t ft[] = {3};

/* one init for both classes: orifice_turb's list is orifice's */
HK_STATIC_ASSERT_(sizeof(hk_orifice_turb_params) == sizeof(hk_orifice_params) &&
                      HK_IX(orifice_turb, p, p_b) == HK_IX(orifice, p, p_b),
                  "orifice_turb shares orifice's parameter layout");

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_orifice *m = inst;
  const hk_orifice_params *pp = HK_PARAMS(orifice, p);
  hk_status st = hk_hyd_orif_init(&m->o, pp->A, pp->p_b, pp->Re_tr, pp->rho, pp->nu, pp->C_d, msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, pp->p_b / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK)
    st = hk_coef_check(&m->ky, hk_hyd_qb(pp->C_d, pp->A, pp->p_b, pp->rho) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

HK_MODEL_Y_SHIM(orifice)
HK_MODEL_Y_SHIM(orifice_turb)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_orifice *m = inst;
  hk_real qd;
  (void)x, (void)d, (void)fx, (void)fu, (void)yx;
  hk_hyd_orif_q(&m->o, HK_R(1), hk_div(hk_sub(u[0], u[1]), m->pb), NULL, &qd);
  yu[0] = hk_div(hk_mul(m->ky, qd), m->pb);
  yu[1] = hk_neg(yu[0]);
}

const hk_model_class hk_orifice_class = {
    HK_MODEL_BASE(orifice, orifice),
    .section = "§4.2.3",
    .header = "hydraulics/orifice.h",
    .feedthrough = ft,
    .init = init,
    .outputs = hk_orifice_outputs_,
    .partials = partials,
};

const hk_model_class hk_orifice_turb_class = {
    HK_MODEL_BASE(orifice_turb, orifice_turb),
    .section = "§4.2.2",
    .header = "hydraulics/orifice.h",
    .feedthrough = ft,
    .init = init,
    .outputs = hk_orifice_turb_outputs_,
};
