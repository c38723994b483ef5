/* inertia.c - the book's §3.2.2. */
#include "mechanics/inertia.h"

#include "model_util.h"

HK_MODEL_TABLES(inertia, HK_INERTIA);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_inertia *m = inst;
  const hk_inertia_params *pp = HK_PARAMS(inertia, p);
  hk_status st = hk_coef_check(&m->inv_j, 1 / pp->J, "1/J", msg);
  if (st == HK_OK) st = hk_coef_check(&m->b_j, pp->B / pp->J, "B/J", msg);
  m->j = pp->J;
  return st;
}

HK_MODEL_SHIMS(inertia)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_inertia *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->b_j);
  fu[0] = m->inv_j;
  yx[0] = HK_R(1);
  yu[0] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_inertia *m = inst;
  (void)d;
  double w = hk_to_double(x[0]);
  return 0.5 * m->j * w * w;
}

const hk_model_class hk_inertia_class = {
    HK_MODEL_BASE(inertia, inertia),
    HK_MODEL_FUNCS(inertia),
    .section = "§3.2.2",
    .header = "mechanics/inertia.h",
    .init = init,
    .partials = partials,
    .energy = energy,
};
