/* dc_motor_fw.c - seed §3.8.3 (E19). */
#include "motors/dc_motor_fw.h"

static const hk_var xs[] = {
    {"i_a", "A", -100, 100, 0, 1, HK_X_OTHER},     /* per-unit of U/R_a (xscale) */
    {"w_m", "rad/s", -100, 100, 0, 1, HK_X_OTHER}, /* per-unit of U/(k_f lambda_bar) (xscale) */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var us[] = {
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_L", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"lambda_e", "V s", 0, 1e4, 0, 1, HK_X_OTHER},
    {"e_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal: the servo4 armature with a 0.5 V s field (K = 0.05 at full field), 12 V supply,
 * weakening above 10 V emf (base speed 200 rad/s), a light rotor */
static const hk_var ps[] = {
    {"R_a", "ohm", 1e-6, 1e6, 1.0, 1, HK_X_OTHER},
    {"L_a", "H", 1e-9, 1e3, 1e-3, 1, HK_X_OTHER},
    {"k_f", "1/rad", 1e-9, 1e6, 0.1, 1, HK_X_OTHER},
    {"J_m", "kg m^2", 1e-12, 1e6, 1e-5, 1, HK_X_OTHER},
    {"lambda_bar", "V s", 1e-9, 1e6, 0.5, 1, HK_X_OTHER},
    {"U", "V", 1e-3, 1e4, 12, 1, HK_X_OTHER},
    {"e_max", "V", 1e-6, 1e4, 10, 1, HK_X_OTHER},
};
static const char *const dn[] = {"theta_m_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor_fw *m = inst;
  double lam = p[4], u = p[5], e = p[6];
  if (e > u) {
    hk_msgf(msg, "e_max = %g V above U = %g V: the emf limit must not exceed the supply", e, u);
    return HK_EINVAL;
  }
  hk_status st = hk_dc_armature_init(&m->a, p[0], p[1], p[2] * lam, p[3], u, msg);
  if (st == HK_OK) st = hk_coef_check(&m->u_max, u, "U", msg);
  if (st == HK_OK) st = hk_coef_check(&m->e_s, e / u, "e_max/U", msg);
  if (st == HK_OK) st = hk_coef_check(&m->lam_b, lam, "lambda_bar", msg);
  /* the base speed e_max/U must be resolvable, or the weakening rule divides by ~0 */
  if (st == HK_OK && !hk_gt(m->e_s, HK_R(0))) {
    hk_msgf(msg, "e_max/U = %g is below the %s resolution", e / u, HK_SCALAR_NAME);
    st = HK_EINVAL;
  }
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dc_motor_fw_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dc_motor_fw_dx(inst, x, d, u, dx);
}

/* lambda* and its slope in w*: 0 at full field, -lambda* / w* when weakened */
static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dc_motor_fw *m = inst;
  const hk_dc_armature *a = &m->a;
  const hk_real z = HK_R(0);
  (void)d;
  hk_real lam = hk_dc_motor_fw_lambda(m, x[1]);
  hk_real dl = hk_le(hk_abs(x[1]), m->e_s) ? z : hk_neg(hk_div(lam, x[1]));
  hk_real de = hk_add(lam, hk_mul(x[1], dl)); /* d(lambda* w*)/dw*: 1 or 0 */
  for (int i = 0; i < 9; i++) fx[i] = z;
  fx[0] = hk_neg(a->a_e), fx[1] = hk_neg(hk_mul(a->a_e, de));
  fx[3] = hk_mul(a->a_m, lam), fx[4] = hk_mul(a->a_m, hk_mul(x[0], dl));
  fx[7] = a->c_th;
  for (int i = 0; i < 6; i++) fu[i] = z;
  fu[0] = hk_lt(hk_abs(u[0]), m->u_max) ? a->c_u : z, fu[3] = hk_neg(a->c_l);
  for (int i = 0; i < 18; i++) yx[i] = z;
  yx[0] = a->i_b, yx[4] = a->w_b, yx[8] = HK_R(1);
  yx[9] = hk_mul(a->t_b, lam), yx[10] = hk_mul(a->t_b, hk_mul(x[0], dl));
  yx[13] = hk_mul(m->lam_b, dl);
  yx[16] = hk_mul(m->u_max, de);
  for (int i = 0; i < 12; i++) yu[i] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[2], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  (void)d;
  return hk_dc_armature_energy(&((const hk_dc_motor_fw *)inst)->a, x);
}

static double xscale(const void *inst, int i) { return hk_dc_armature_xscale(&((const hk_dc_motor_fw *)inst)->a, i); }

const hk_model_class hk_dc_motor_fw_class = {
    .name = "dc_motor_fw",
    .section = "§3.8.3 (E19)",
    .header = "motors/dc_motor_fw.h",
    .cname = "dc_motor_fw",
    .nx = 3, .nu = 2, .ny = 6, .np = 7, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_dc_motor_fw),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
