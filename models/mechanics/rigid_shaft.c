/* rigid_shaft.c - seed §3.2.2 (E1). */
#include "mechanics/rigid_shaft.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    /* one turn of headroom: the wrap runs after the step, the guard after the wrap */
    {"theta", "rad", -1, 1, 0, HK_TURN, HK_X_POS},
};
static const hk_var us[] = {
    {"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_L", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var ps[] = {
    {"J", "kg m^2", 1e-12, 1e6, 1e-3, 1, HK_X_OTHER},
    {"B", "N m s/rad", 0, 1e6, 1e-3, 1, HK_X_OTHER},
};
static const char *const ds[] = {"theta_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_rigid_shaft *m = inst;
  hk_status st = hk_scoef_set(&m->inv_j, 1 / p[0], "1/J", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->b_j, p[1] / p[0], "B/J", msg);
  if (st == HK_OK) st = hk_turn_coef(&m->turn, msg);
  m->j = p[0];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_rigid_shaft_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_rigid_shaft_dx(inst, x, d, u, dx);
}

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
    .name = "rigid_shaft",
    .section = "§3.2.2 (E1)",
    .header = "mechanics/rigid_shaft.h",
    .cname = "rigid_shaft",
    .nx = 2, .nu = 2, .ny = 2, .np = 2, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = ds,
    .size = sizeof(hk_rigid_shaft),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
};
