/* elastic_shaft.c - the book's §3.5.2. */
#include "mechanics/elastic_shaft.h"

#include "model_util.h"

HK_MODEL_TABLES(elastic_shaft, HK_ELASTIC_SHAFT);
static const uint32_t feed[] = {0x3u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_elastic_shaft *m = inst;
  const hk_elastic_shaft_params *pp = HK_PARAMS(elastic_shaft, p);
  hk_status st = hk_coef_check(&m->k, pp->K_s, "K_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->d, pp->D_s, "D_s", msg);
  m->k_si = pp->K_s;
  return st;
}

HK_MODEL_SHIMS(elastic_shaft)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_elastic_shaft *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = HK_R(0);
  fu[0] = HK_R(1), fu[1] = HK_R(-1);
  yx[0] = m->k;
  yu[0] = m->d, yu[1] = hk_neg(m->d);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_elastic_shaft *m = inst;
  (void)d;
  double q = hk_to_double(x[0]);
  return 0.5 * m->k_si * q * q;
}

const hk_model_class hk_elastic_shaft_class = {
    HK_MODEL_BASE(elastic_shaft, elastic_shaft),
    HK_MODEL_FUNCS(elastic_shaft),
    .section = "§3.5.2",
    .header = "mechanics/elastic_shaft.h",
    .feedthrough = feed,
    .init = init,
    .partials = partials,
    .energy = energy,
};
