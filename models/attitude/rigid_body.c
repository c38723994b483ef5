/* rigid_body.c - the book's §7.3.9 / §8.5.2. */
#include "attitude/rigid_body.h"

#include "model_util.h"

HK_MODEL_TABLES(rigid_body, HK_RIGID_BODY);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_body *m = inst;
  const hk_rigid_body_params *pp = HK_PARAMS(rigid_body, p);
  hk_status st = hk_rb_inertia_init(&m->in, HK_RB_J_ARGS(pp), 1.0, msg);
  if (st == HK_OK) st = hk_rb_norm_init(&m->norm, pp->norm, pp->lambda, msg);
  return st;
}

HK_MODEL_SHIMS(rigid_body)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_rigid_body *m = inst;
  enum { NX = 7, NU = 3, NY = 10 };
  (void)d, (void)u;
  hk_rb_zero_partials(fx, fu, yx, yu, NX, NU, NY);
  hk_rb_qkin_dq(&m->norm, x, x + 4, fx, NX);
  hk_rb_qkin_dw(x, fx + 4, NX);
  hk_real g[3];
  hk_rb_gyro(&m->in, x + 4, g, fx + 4 * NX + 4, NX);
  /* d(A tau/J_max)/dtau = A/J_max */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) fu[NU * (4 + i) + j] = hk_rb_gain_mul(m->in.kt, m->in.a[3 * i + j]);
  for (int i = 0; i < 7; i++) yx[NX * i + i] = HK_R(1);
  hk_real y3[3];
  hk_rb_rpy(x, y3, yx + 7 * NX, NX);
}

static void project(const void *inst, hk_real *x) {
  const hk_rigid_body *m = inst;
  hk_rb_project(&m->norm, x);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_rigid_body *m = inst;
  (void)d;
  double w[3] = {hk_to_double(x[4]), hk_to_double(x[5]), hk_to_double(x[6])};
  return hk_rb_kinetic(&m->in, w);
}

const hk_model_class hk_rigid_body_class = {
    HK_MODEL_BASE(rigid_body, rigid_body),
    HK_MODEL_FUNCS(rigid_body),
    .section = "§7.3.9, §8.5.2",
    .header = "attitude/rigid_body.h",
    .init = init,
    .partials = partials,
    .project = project,
    .energy = energy,
};
