/* chamber.c - the book's §4.3.1, (4.61), (4.64), (4.66). */
#include "hydraulics/chamber.h"

#include "model_util.h"

HK_MODEL_TABLES(chamber, HK_CHAMBER);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_chamber *c = inst;
  const hk_chamber_params *pp = HK_PARAMS(chamber, p);
  if (hk_hact_check_floor(pp->p_floor, pp->p_s, msg) != HK_OK) return HK_EINVAL;
  c->V = pp->V, c->beta = pp->beta, c->p_s = pp->p_s, c->rho = pp->rho;
  hk_status st = hk_coef_check(&c->kq, pp->beta * HK_HACT_Q_BASE / (pp->V * pp->p_s), "beta q_B/(V p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yp, pp->p_s / HK_HACT_P_BASE, "p_s/P_B", msg);
  if (st == HK_OK) st = hk_coef_check(&c->floor, pp->p_floor / pp->p_s, "p_floor/p_s", msg);
  return st;
}

HK_MODEL_SHIMS(chamber)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_chamber *c = inst;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 4; i++) fx[i] = HK_R(0), fu[i] = HK_R(0);
  fu[0] = c->kq, fu[1] = hk_neg(c->kq);
  yx[0] = c->yp, yx[1] = HK_R(0);
  yu[0] = HK_R(0), yu[1] = HK_R(0);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_chamber *c = inst;
  (void)u;
  hk_hact_clamp(&x[0], c->floor, HK_R(1), &x[1], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_chamber *c = inst;
  (void)d;
  double pr = hk_to_double(x[0]) * c->p_s;
  return 0.5 * c->V * pr * pr / c->beta;
}

static double xscale(const void *inst, int i) {
  const hk_chamber *c = inst;
  return i == 0 ? c->p_s : c->V * c->p_s / c->beta;
}

double hk_chamber_mass_added(const hk_chamber *p, const hk_real *x) {
  return p->rho * hk_to_double(x[1]) * p->V * p->p_s / p->beta;
}

const hk_model_class hk_chamber_class = {
    HK_MODEL_BASE(chamber, chamber),
    HK_MODEL_FUNCS(chamber),
    .section = "§4.3.1",
    .header = "hydraulics/chamber.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
