/* servo_valve.c - second-order spool stage with rate and position limits (feeds valve4). */
#include "hydraulics/servo_valve.h"

HK_MODEL_TABLES(servo_valve, HK_SERVO_VALVE);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_servo_valve *m = inst;
  const hk_servo_valve_params *pp = HK_PARAMS(servo_valve, p);
#if HK_SCALAR == HK_SCALAR_FIXED
  if (pp->w_n > 5000) {
    hk_msgf(msg, "w_n = %g rad/s: the fixed build holds the spool stage's derivatives up to w_n = 5000 rad/s",
            pp->w_n);
    return HK_EINVAL;
  }
#endif
  hk_status st = hk_coef_check(&m->wn, pp->w_n, "w_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->z2, 2 * pp->zeta, "2 zeta", msg);
  /* |w| <= |u - x|/(2 zeta) <= 2/zeta_min = 40 anyway: a larger r is no limit */
  if (st == HK_OK) st = hk_coef_check(&m->r, hk_dmin(pp->v_max / pp->w_n, 100), "v_max/w_n", msg);
  if (st == HK_OK) st = hk_coef_check(&m->xlim, pp->x_lim, "x_lim", msg);
  m->wnd = pp->w_n;
  return st;
}

HK_MODEL_SHIMS(servo_valve)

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
    HK_MODEL_BASE(servo_valve, servo_valve),
    HK_MODEL_FUNCS(servo_valve),
    .section = "spool stage for the valves of §4.2",
    .header = "hydraulics/servo_valve.h",
    .init = init,
    .partials = partials,
    .update = update,
    .xscale = xscale,
};
