/* karnopp.c - seed §5.2.3, §5.2.5-5.2.7 (F3). */
#include "friction/karnopp.h"

#include "model_util.h"

static const hk_var xs[] = {
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"x", "m", -3e4, 3e4, 0, 1, HK_X_POS},
};
static const hk_var us[] = {{"F_a", "N", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys[] = {
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F_f", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"x", "m", -3e4, 3e4, 0, 1, HK_X_OTHER},
};
static const hk_var ps[] = {
    {"m", "kg", 1e-9, 1e9, 1.0, 1, HK_X_OTHER},
    {"F_c", "N", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"F_s", "N", 0, 1e6, 1.5, 1, HK_X_OTHER},
    {"v_s", "m/s", 1e-9, 1e6, 0.01, 1, HK_X_OTHER},
    {"F_v", "N s/m", 0, 1e6, 0.4, 1, HK_X_OTHER},
    {"delta", "m/s", 1e-9, 1e3, 1e-3, 1, HK_X_OTHER},
    {"form", "-", 0, 2, 1, 1, HK_X_OTHER},
};
static const char *const dn[] = {"mode", "dir"};

static const hk_var xs_rot[] = {
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_POS},
};
static const hk_var us_rot[] = {{"T_a", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ys_rot[] = {
    {"w", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_f", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var ps_rot[] = {
    {"J", "kg m^2", 1e-9, 1e9, 0.01, 1, HK_X_OTHER},
    {"F_c", "N m", 0, 1e6, 0.5, 1, HK_X_OTHER},
    {"F_s", "N m", 0, 1e6, 0.6, 1, HK_X_OTHER},
    {"v_s", "rad/s", 1e-9, 1e6, 0.1, 1, HK_X_OTHER},
    {"F_v", "N m s/rad", 0, 1e6, 0.01, 1, HK_X_OTHER},
    {"delta", "rad/s", 1e-9, 1e3, 0.01, 1, HK_X_OTHER},
    {"form", "-", 0, 2, 1, 1, HK_X_OTHER},
};
static const char *const dn_rot[] = {"mode", "dir", "rev"};
static const uint32_t feed[] = {0x0u, 0x1u, 0x0u};

static hk_status init_common(hk_karnopp *m, const double *p, int rot, hk_msg *msg) {
  if (p[2] < p[1]) {
    hk_msgf(msg, "F_s = %g < F_c = %g: the stiction level F_s must be at least the Coulomb level F_c", p[2], p[1]);
    return HK_EINVAL;
  }
  hk_status st = hk_stribeck_init(&m->g, p[1], p[2], p[3], p[6], 1.0, msg);
  if (st == HK_OK) st = hk_coef_check(&m->inv_m, 1 / p[0], rot ? "1/J" : "1/m", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fs, p[2], "F_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->fv, p[4], "F_v", msg);
  if (st == HK_OK) st = hk_coef_check(&m->delta, p[5], "delta", msg);
  if (st == HK_OK && !hk_gt(m->delta, HK_R(0))) {
    hk_msgf(msg, "delta = %g rounds to 0 in the %s build", p[5], HK_SCALAR_NAME);
    st = HK_EINVAL;
  }
  m->pos_div = rot ? HK_R(6.283185307179586) : HK_R(1);
  m->rot = rot;
  m->m_si = p[0];
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) { return init_common(inst, p, 0, msg); }
static hk_status init_rot(void *inst, const double *p, hk_msg *msg) { return init_common(inst, p, 1, msg); }

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_karnopp_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_karnopp_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_karnopp *m = inst;
  hk_real dv, da;
  hk_karnopp_ff(m, x, d, u, &dv, &da);
  fx[0] = hk_neg(hk_mul(m->inv_m, dv)), fx[1] = HK_R(0);
  fx[2] = hk_div(HK_R(1), m->pos_div), fx[3] = HK_R(0);
  fu[0] = hk_mul(m->inv_m, hk_sub(HK_R(1), da)), fu[1] = HK_R(0);
  yx[0] = HK_R(1), yx[1] = HK_R(0);
  yx[2] = dv, yx[3] = HK_R(0);
  yx[4] = HK_R(0), yx[5] = HK_R(1);
  yu[0] = HK_R(0), yu[1] = da, yu[2] = HK_R(0);
}

/* the mode decision of the catalogue's fixed-step algorithm (see karnopp.h) */
static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_karnopp *m = inst;
  if (hk_lt(hk_abs(x[0]), m->delta)) {
    if (hk_le(hk_abs(u[0]), m->fs)) {
      d[0] = HK_KARNOPP_STUCK, d[1] = 0;
      x[0] = HK_R(0);
    } else {
      d[0] = HK_KARNOPP_BREAKAWAY, d[1] = hk_gt(u[0], HK_R(0)) ? 1 : -1;
    }
  } else {
    d[0] = HK_KARNOPP_SLIP, d[1] = hk_gt(x[0], HK_R(0)) ? 1 : -1;
  }
  if (m->rot) hk_wrap_turns(&x[1], &d[2]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_karnopp *m = inst;
  (void)d;
  double v = hk_to_double(x[0]);
  return 0.5 * m->m_si * v * v;
}

#define HK_KARNOPP_CLASS(NAME, X, U, Y, P, ND, DN, INIT)                                       \
  {                                                                                          \
    .name = NAME, .section = "§5.2.3, §5.2.5-5.2.7 (F3)", .header = "friction/karnopp.h",     \
    .cname = "karnopp", .nx = 2, .nu = 1, .ny = 3, .np = 7, .nd = ND, .x = X, .u = U, .y = Y,   \
    .p = P, .d_names = DN, .feedthrough = feed, .size = sizeof(hk_karnopp), .init = INIT,       \
    .outputs = outputs, .derivs = derivs, .partials = partials, .update = update, .energy = energy, \
  }

const hk_model_class hk_karnopp_class = HK_KARNOPP_CLASS("karnopp", xs, us, ys, ps, 2, dn, init);
const hk_model_class hk_karnopp_rot_class = HK_KARNOPP_CLASS("karnopp_rot", xs_rot, us_rot, ys_rot, ps_rot, 3, dn_rot,
                                                             init_rot);
