/* voice_coil.c - seed §3.7.10 (E15). */
#include "actuators/voice_coil.h"

#include <math.h>

#include "model_util.h"

static const hk_var xs[] = {
    {"x", "m", -1e3, 1e3, 0, 1, HK_X_POS},      /* per-unit, base x_b = K_e U_r/(R k) (xscale) */
    {"xdot", "m/s", -1e3, 1e3, 0, 1, HK_X_VEL}, /* per-unit, base v_b = sqrt(k/m) x_b */
    {"i", "A", -1e3, 1e3, 0, 1, HK_X_OTHER},    /* per-unit, base i_b = U_r/R */
};
static const hk_var us[] = {
    {"u", "V", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F_e", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"x", "m", -1e3, 1e3, 0, 1, HK_X_OTHER},
    {"i", "A", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
/* nominal: a woofer, 20 g cone, f_s = 50 Hz (k = 2000 N/m), Bl = 7 N/A, 6 ohm, 1 mH, rated
 * 10 V: x_b = 5.83 mm, i_b = 1.67 A, R/L = 6000 1/s */
static const hk_var ps[] = {
    {"m", "kg", 1e-6, 1e3, 0.02, 1, HK_X_OTHER},
    {"b", "N s/m", 0, 1e6, 1.0, 1, HK_X_OTHER},
    {"k", "N/m", 1e-3, 1e9, 2000, 1, HK_X_OTHER},
    {"R", "ohm", 1e-6, 1e6, 6, 1, HK_X_OTHER},
    {"L", "H", 1e-9, 1e3, 1e-3, 1, HK_X_OTHER},
    {"K_e", "N/A", 1e-6, 1e6, 7, 1, HK_X_OTHER},
    {"U_r", "V", 1e-6, 1e6, 10, 1, HK_X_OTHER},
};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_voice_coil *c = inst;
  double m = p[0], b = p[1], k = p[2], r = p[3], l = p[4], ke = p[5], ur = p[6];
  double wn = hk_dsqrt(k / m);
  c->m = m, c->k = k, c->l = l;
  c->ib = ur / r;
  c->xb = ke * c->ib / k;
  c->vb = wn * c->xb;
  hk_status st = hk_coef_check(&c->wn, wn, "sqrt(k/m)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->b_m, b / m, "b/m", msg);
  if (st == HK_OK) st = hk_coef_check(&c->inv_mv, 1 / (m * c->vb), "1/(m v_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->r_l, r / l, "R/L", msg);
  if (st == HK_OK) st = hk_coef_check(&c->inv_li, 1 / (l * c->ib), "1/(L i_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->ke_l, ke * c->vb / (l * c->ib), "K_e v_b/(L i_b)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->x_out, c->xb, "x_b = K_e U_r/(R k)", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->i_out, c->ib, "i_b = U_r/R", msg);
  if (st == HK_OK) st = hk_pu_gain_init(&c->f_out, ke * c->ib, "K_e i_b", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_voice_coil_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_voice_coil_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_voice_coil *c = inst;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 9; i++) fx[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 6; i++) fu[i] = HK_R(0), yu[i] = HK_R(0);
  fx[1] = c->wn;
  fx[3] = hk_neg(c->wn), fx[4] = hk_neg(c->b_m), fx[5] = c->wn;
  fx[7] = hk_neg(c->ke_l), fx[8] = hk_neg(c->r_l);
  fu[3] = c->inv_mv, fu[4] = c->inv_li;
  yx[0] = c->x_out.lin, yx[5] = c->i_out.lin, yx[8] = c->f_out.lin;
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_voice_coil *c = inst;
  (void)d;
  double xx = hk_to_double(x[0]) * c->xb, v = hk_to_double(x[1]) * c->vb, i = hk_to_double(x[2]) * c->ib;
  return 0.5 * c->l * i * i + 0.5 * c->m * v * v + 0.5 * c->k * xx * xx;
}

static double xscale(const void *inst, int i) {
  const hk_voice_coil *c = inst;
  return i == 0 ? c->xb : i == 1 ? c->vb : c->ib;
}

const hk_model_class hk_voice_coil_class = {
    .name = "voice_coil",
    .section = "§3.7.10 (E15)",
    .header = "actuators/voice_coil.h",
    .cname = "voice_coil",
    .nx = 3, .nu = 2, .ny = 3, .np = 7, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .size = sizeof(hk_voice_coil),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
    .xscale = xscale,
};
