/* karnopp.c - the book's §5.2.3, §5.2.5-5.2.7. */
#include "friction/karnopp.h"

#include "model_util.h"

HK_MODEL_TABLES(karnopp, HK_KARNOPP);
HK_MODEL_TABLES(karnopp_rot, HK_KARNOPP_ROT);
static const uint32_t feed[] = {0x0u, 0x1u, 0x0u};

/* mass is m (translational) or J (rotational) */
static hk_status init_common(hk_karnopp *m, double mass, double F_c, double F_s, double v_s, double F_v, double delta,
                             double form, int rot, hk_msg *msg) {
  if (F_s < F_c) {
    hk_msgf(msg, "F_s = %g < F_c = %g: the stiction level F_s must be at least the Coulomb level F_c", F_s, F_c);
    return HK_EINVAL;
  }
  hk_status st = hk_stribeck_init(&m->g, F_c, F_s, v_s, form, 1.0, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_m, 1 / mass, rot ? "1/J" : "1/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fs, F_s, "F_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fv, F_v, "F_v", msg);
  if (st == HK_OK) st = hk_coef_check(&m->delta, delta, "delta", msg);
  if (st == HK_OK && !hk_gt(m->delta, HK_R(0))) {
    hk_msgf(msg, "delta = %g rounds to 0 in the %s build", delta, HK_SCALAR_NAME);
    st = HK_EINVAL;
  }
  m->pos_div = rot ? HK_R(6.283185307179586) : HK_R(1);
  m->rot = rot;
  m->m_si = mass;
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_karnopp_params *pp = HK_PARAMS(karnopp, p);
  return init_common(inst, pp->m, pp->F_c, pp->F_s, pp->v_s, pp->F_v, pp->delta, pp->form, 0, msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  const hk_karnopp_rot_params *pp = HK_PARAMS(karnopp_rot, p);
  return init_common(inst, pp->J, pp->F_c, pp->F_s, pp->v_s, pp->F_v, pp->delta, pp->form, 1, msg);
}

HK_MODEL_SHIMS(karnopp)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_karnopp *m = inst;
  hk_real dv, da;
  hk_karnopp_ff(m, x, d, u, &dv, &da);
  fx[0] = hk_neg(hk_mul(m->inv_m, dv)), fx[1] = HK_R(0);
  fx[2] = hk_div(HK_R(1), m->pos_div), fx[3] = HK_R(0);
  fu[0] = hk_mul(m->inv_m, hk_sub(HK_R(1), da)), fu[1] = HK_R(0);
  yx[0] = HK_R(1), yx[1] = HK_R(0);
  yx[2] = dv, yx[3] = HK_R(0);
  yx[4] = HK_R(0), yx[5] = HK_R(1);
  yu[0] = HK_R(0), yu[1] = da, yu[2] = HK_R(0);
}

/* the mode decision of the fixed-step algorithm (see karnopp.h) */
static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_karnopp *m = inst;
  if (hk_lt(hk_abs(x[0]), m->delta)) {
    if (hk_le(hk_abs(u[0]), m->fs)) {
      d[0] = HK_KARNOPP_STUCK, d[1] = 0;
      x[0] = HK_R(0);
    } else {
      d[0] = HK_KARNOPP_BREAKAWAY, d[1] = hk_gt(u[0], HK_R(0)) ? 1 : -1;
    }
  } else {
    d[0] = HK_KARNOPP_SLIP, d[1] = hk_gt(x[0], HK_R(0)) ? 1 : -1;
  }
  if (m->rot) hk_wrap_turns(&x[1], &d[2]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_karnopp *m = inst;
  (void)d;
  double v = hk_to_double(x[0]);
  return 0.5 * m->m_si * v * v;
}

#define HK_KARNOPP_CLASS(NAME, INIT)                                                                 \
  {                                                                                                \
    HK_MODEL_BASE(NAME, karnopp), HK_MODEL_FUNCS(karnopp), .section = "§5.2.3, §5.2.5-5.2.7", \
    .header = "friction/karnopp.h", .feedthrough = feed, .init = INIT, .partials = partials,       \
    .update = update, .energy = energy,                                                            \
  }

const hk_model_class hk_karnopp_class = HK_KARNOPP_CLASS(karnopp, init);
const hk_model_class hk_karnopp_rot_class = HK_KARNOPP_CLASS(karnopp_rot, init_rot);
