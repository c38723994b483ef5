/* rigid_body.c - seed §7.3.9 / §8.5.2 (catalogue models-ch6-13.md §3.2). */
#include "attitude/rigid_body.h"

#include "model_util.h"

static const hk_var xs[] = {HK_RB_VARS_Q, HK_RB_VARS_W};
static const hk_var us[] = {HK_RB_VARS_TAU};
static const hk_var ys[] = {HK_RB_VARS_Q, HK_RB_VARS_W, HK_RB_VARS_RPY};
static const hk_var ps[] = {HK_RB_PARS_J(1, 2, 3), HK_RB_PARS_NORM};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_body *m = inst;
  hk_status st = hk_rb_inertia_init(&m->in, p, 1.0, msg);
  if (st == HK_OK) st = hk_rb_norm_init(&m->norm, p[6], p[7], msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_rigid_body_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_rigid_body_dx(inst, x, d, u, dx);
}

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
    .name = "rigid_body",
    .section = "§7.3.9, §8.5.2 (ch6-13 §3.2)",
    .header = "attitude/rigid_body.h",
    .cname = "rigid_body",
    .nx = 7, .nu = 3, .ny = 10, .np = 8, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_rigid_body),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .project = project,
    .energy = energy,
};
