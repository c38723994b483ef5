/* servo_valve.c - second-order spool stage with rate and position limits (feeds H3-H5). */
#include "hydraulics/servo_valve.h"

static const hk_var xs[] = {
    {"x_v", "1", -2, 2, 0, 1, HK_X_OTHER},
    {"v_v", "1/s", -100, 100, 0, 1, HK_X_OTHER}, /* per-unit of w_n (xscale) */
};
static const hk_var us[] = {
    {"u", "1", -2, 2, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"x_v", "1", -2, 2, 0, 1, HK_X_OTHER},
};
/* nominal [illustrative]: a proportional valve with a 100 Hz -90 deg frequency, zeta = 0.7, a full
 * stroke in 10 ms at the slew limit, stops at full opening */
static const hk_var ps[] = {
    {"w_n", "rad/s", 1, 1e5, 628.3185307179586, 1, HK_X_OTHER},
    {"zeta", "1", 0.05, 5, 0.7, 1, HK_X_OTHER},
    {"v_max", "1/s", 1e-3, 1e7, 100, 1, HK_X_OTHER},
    {"x_lim", "1", 0.01, 2, 1, 1, HK_X_OTHER},
};
static const char *const dn[] = {"stop"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_servo_valve *m = inst;
#if HK_SCALAR == HK_SCALAR_FIXED
  if (p[0] > 5000) {
    hk_msgf(msg, "w_n = %g rad/s: the fixed build holds the spool stage's derivatives up to w_n = 5000 rad/s", p[0]);
    return HK_EINVAL;
  }
#endif
  hk_status st = hk_coef_check(&m->wn, p[0], "w_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->z2, 2 * p[1], "2 zeta", msg);
  /* |w| <= |u - x|/(2 zeta) <= 2/zeta_min = 40 anyway: a larger r is no limit */
  if (st == HK_OK) st = hk_coef_check(&m->r, hk_dmin(p[2] / p[0], 100), "v_max/w_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->xlim, p[3], "x_lim", msg);
  m->wnd = p[0];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_servo_valve_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_servo_valve_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_servo_valve *m = inst;
  const hk_real z = HK_R(0);
  (void)u;
  for (int i = 0; i < 4; i++) fx[i] = z;
  fu[0] = z, fu[1] = z;
  if (d[0] == 0) {
    bool free = hk_lt(hk_abs(x[1]), m->r);
    fx[1] = free ? m->wn : z;
    fx[2] = hk_neg(m->wn), fx[3] = hk_neg(hk_mul(m->wn, m->z2));
    fu[1] = m->wn;
  }
  yx[0] = HK_R(1), yx[1] = z;
  yu[0] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_servo_valve *m = inst;
  x[1] = hk_clamp(x[1], hk_neg(m->r), m->r);
  int32_t side = hk_hyd_stop_hit(&x[0], &x[1], hk_neg(m->xlim), m->xlim);
  d[0] = side ? hk_hyd_stop_hold(side, x[1], hk_msub(hk_sub(u[0], x[0]), m->z2, x[1])) : 0;
}

static double xscale(const void *inst, int i) { return i == 1 ? ((const hk_servo_valve *)inst)->wnd : 1.0; }

const hk_model_class hk_servo_valve_class = {
    .name = "servo_valve",
    .section = "spool stage for §4.2 (H3-H5)",
    .header = "hydraulics/servo_valve.h",
    .cname = "servo_valve",
    .nx = 2, .nu = 1, .ny = 1, .np = 4, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_servo_valve),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .xscale = xscale,
};
