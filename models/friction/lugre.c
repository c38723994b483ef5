/* lugre.c - the book's §5.3.4-5.3.5. */
#include "friction/lugre.h"

#include "model_util.h"

HK_MODEL_TABLES(lugre, HK_LUGRE);
HK_MODEL_TABLES(lugre_rot, HK_LUGRE_ROT);
static const uint32_t feed[] = {0x1u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_lugre *m = inst;
  return hk_bristle_init(&m->b, HK_BRISTLE_ARGS(HK_PARAMS(lugre, p)), msg);
}

static hk_status init_rot(void *inst, const double *p, hk_msg *msg) {
  hk_lugre *m = inst;
  return hk_bristle_init(&m->b, HK_BRISTLE_ARGS(HK_PARAMS(lugre_rot, p)), msg);
}

HK_MODEL_SHIMS(lugre)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_lugre *m = inst;
  (void)d;
  hk_bristle_pt q = hk_bristle_at(&m->b, x[0], u[0]);
  hk_real iz, iv;
  hk_bristle_dinner(&m->b, &q, HK_R(1), HK_R(0), HK_R(0), u[0], &iz, &iv);
  hk_bristle_partials(&m->b, iz, iv, fx, fu, yx, yu);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_bristle_energy(&((const hk_lugre *)inst)->b, x[0]);
}

static double xscale(const void *inst, int i) {
  (void)i;
  return hk_bristle_zbase(&((const hk_lugre *)inst)->b);
}

#define HK_LUGRE_CLASS(NAME, INIT)                                                                    \
  {                                                                                                 \
    HK_MODEL_BASE(NAME, lugre), HK_MODEL_FUNCS(lugre), .section = "§5.3.4-5.3.5",              \
    .header = "friction/lugre.h", .feedthrough = feed, .init = INIT, .partials = partials, .energy = energy, \
    .xscale = xscale,                                                                               \
  }

const hk_model_class hk_lugre_class = HK_LUGRE_CLASS(lugre, init);
const hk_model_class hk_lugre_rot_class = HK_LUGRE_CLASS(lugre_rot, init_rot);
