/* rigid_shaft.c - the book's §3.2.2. */
#include "mechanics/rigid_shaft.h"

#include "model_util.h"

HK_MODEL_TABLES(rigid_shaft, HK_RIGID_SHAFT);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_shaft *m = inst;
  const hk_rigid_shaft_params *pp = HK_PARAMS(rigid_shaft, p);
  hk_status st = hk_scoef_set(&m->inv_j, 1 / pp->J, "1/J", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->b_j, pp->B / pp->J, "B/J", msg);
  if (st == HK_OK) st = hk_turn_coef(&m->turn, msg);
  m->j = pp->J;
  return st;
}

HK_MODEL_SHIMS(rigid_shaft)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_rigid_shaft *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = hk_neg(m->b_j.c), fx[1] = HK_R(0);
  fx[2] = m->turn.c, fx[3] = HK_R(0);
  fu[0] = m->inv_j.c, fu[1] = hk_neg(m->inv_j.c);
  fu[2] = HK_R(0), fu[3] = HK_R(0);
  yx[0] = HK_R(1), yx[1] = HK_R(0), yx[2] = HK_R(0), yx[3] = HK_R(1);
  for (int i = 0; i < 4; i++) yu[i] = HK_R(0);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[1], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_rigid_shaft *m = inst;
  (void)d;
  double w = hk_to_double(x[0]);
  return 0.5 * m->j * w * w;
}

const hk_model_class hk_rigid_shaft_class = {
    HK_MODEL_BASE(rigid_shaft, rigid_shaft),
    HK_MODEL_FUNCS(rigid_shaft),
    .section = "§3.2.2",
    .header = "mechanics/rigid_shaft.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
};
