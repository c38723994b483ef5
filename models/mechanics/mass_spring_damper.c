/* mass_spring_damper.c - the book's §2.3.4. */
#include "mechanics/mass_spring_damper.h"

#include "model_util.h"

HK_MODEL_TABLES(msd, HK_MSD);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_msd *m = inst;
  const hk_msd_params *pp = HK_PARAMS(msd, p);
  hk_status st = HK_OK;
  st = hk_coef_check(&m->k_m, pp->k / pp->m, "k/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_m, pp->c / pp->m, "c/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_m, 1 / pp->m, "1/m", msg);
  m->m = pp->m;
  m->k = pp->k;
  return st;
}

HK_MODEL_SHIMS(msd)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_msd *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = HK_R(0), fx[1] = HK_R(1);
  fx[2] = hk_neg(m->k_m), fx[3] = hk_neg(m->c_m);
  fu[0] = HK_R(0), fu[1] = m->inv_m;
  yx[0] = HK_R(1), yx[1] = HK_R(0), yx[2] = HK_R(0), yx[3] = HK_R(1);
  yu[0] = HK_R(0), yu[1] = HK_R(0);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_msd *m = inst;
  (void)d;
  double q = hk_to_double(x[0]), v = hk_to_double(x[1]);
  return 0.5 * m->k * q * q + 0.5 * m->m * v * v;
}

/* HK_MODEL_BASE(msd, msd) written out: it would name the class "msd", and its .name has been
 * "mass_spring_damper" (hk_model_class_find, README) */
const hk_model_class hk_msd_class = {
    .name = "mass_spring_damper", .cname = "msd", .size = sizeof(hk_msd),
    HK_MODEL_COUNTS(msd), /* the class is called by its file's name, its C stem is msd */
    HK_MODEL_FUNCS(msd),
    .section = "§2.3.4",
    .header = "mechanics/mass_spring_damper.h",
    .init = init,
    .partials = partials,
    .energy = energy,
};
