/* dc_motor_field.c - seed §3.8.1-3.8.2 (E18). */
#include "motors/dc_motor_field.h"

static const hk_var xs[] = {
    {"lambda_e", "V s", -100, 100, 1, 1, HK_X_OTHER}, /* per-unit of lambda_bar (xscale); starts at rated */
    {"i_a", "A", -100, 100, 0, 1, HK_X_OTHER},        /* per-unit of I_b (xscale) */
    {"w_m", "rad/s", -100, 100, 0, 1, HK_X_OTHER},    /* per-unit of w_b (xscale) */
    {"theta_m", "rad", -1, 1, 0, HK_TURN, HK_X_OTHER},
};
static const hk_var us[] = {
    {"u_e", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"u_a", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"T_L", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"i_e", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"i_a", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_m", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"theta_m", "rad", -0.5, 0.5, 0, HK_TURN, HK_X_OTHER},
    {"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal: the servo4 armature (K = k_e lambda_bar = 0.05) with a 5 V, 0.1 A, 0.1 s field */
static const hk_var ps[] = {
    {"R_e", "ohm", 1e-6, 1e6, 50, 1, HK_X_OTHER},
    {"L_e", "H", 1e-9, 1e4, 5, 1, HK_X_OTHER},
    {"R_a", "ohm", 1e-6, 1e6, 1.0, 1, HK_X_OTHER},
    {"L_a", "H", 1e-9, 1e3, 1e-3, 1, HK_X_OTHER},
    {"k_e", "1/rad", 1e-9, 1e6, 0.1, 1, HK_X_OTHER},
    {"J_m", "kg m^2", 1e-12, 1e6, 1e-4, 1, HK_X_OTHER},
    {"lambda_bar", "V s", 1e-9, 1e6, 0.5, 1, HK_X_OTHER},
    {"U_n", "V", 1e-3, 1e6, 12, 1, HK_X_OTHER},
};
static const char *const dn[] = {"theta_m_rev"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_dc_motor_field *m = inst;
  double re = p[0], le = p[1], lam = p[6];
  hk_status st = hk_coef_check(&m->c_e, 1 / lam, "1/lambda_bar", msg);
  if (st == HK_OK) st = hk_coef_check(&m->a_f, re / le, "1/T_e = R_e/L_e", msg);
  if (st == HK_OK) st = hk_coef_check(&m->i_eb, lam / le, "lambda_bar/L_e", msg);
  if (st == HK_OK) st = hk_dc_armature_init(&m->a, p[2], p[3], p[4] * lam, p[5], p[7], msg);
  m->l_e = le, m->lam = lam;
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_dc_motor_field_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_dc_motor_field_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_dc_motor_field *m = inst;
  const hk_dc_armature *a = &m->a;
  const hk_real z = HK_R(0);
  (void)d, (void)u;
  for (int i = 0; i < 16; i++) fx[i] = z;
  fx[0] = hk_neg(m->a_f);
  fx[4] = hk_neg(hk_mul(a->a_e, x[2])), fx[5] = hk_neg(a->a_e), fx[6] = hk_neg(hk_mul(a->a_e, x[0]));
  fx[8] = hk_mul(a->a_m, x[1]), fx[9] = hk_mul(a->a_m, x[0]);
  fx[14] = a->c_th;
  for (int i = 0; i < 12; i++) fu[i] = z;
  fu[0] = m->c_e, fu[4] = a->c_u, fu[8] = hk_neg(a->c_l);
  for (int i = 0; i < 20; i++) yx[i] = z;
  yx[0] = m->i_eb, yx[5] = a->i_b, yx[10] = a->w_b, yx[15] = HK_R(1);
  yx[16] = hk_mul(a->t_b, x[1]), yx[17] = hk_mul(a->t_b, x[0]);
  for (int i = 0; i < 15; i++) yu[i] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[3], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_dc_motor_field *m = inst;
  (void)d;
  double le = m->lam * hk_to_double(x[0]);
  return hk_dc_armature_energy(&m->a, x + 1) + 0.5 * le * le / m->l_e;
}

static double xscale(const void *inst, int i) {
  const hk_dc_motor_field *m = inst;
  return i == 0 ? m->lam : hk_dc_armature_xscale(&m->a, i - 1);
}

const hk_model_class hk_dc_motor_field_class = {
    .name = "dc_motor_field",
    .section = "§3.8.1-3.8.2 (E18)",
    .header = "motors/dc_motor_field.h",
    .cname = "dc_motor_field",
    .nx = 4, .nu = 3, .ny = 5, .np = 8, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_dc_motor_field),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
