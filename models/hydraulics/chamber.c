/* chamber.c - seed §4.3.1, catalogue H8 (4.61), (4.64), (4.66). */
#include "hydraulics/chamber.h"

#include "model_util.h"

static const hk_var xs[] = {
    HK_HACT_X_P("p", 0.5), /* base p_s (xscale) */
    HK_HACT_X_VADD, /* base V p_s/beta (xscale) */
};
static const hk_var us[] = {
    HK_HACT_U_Q("q_in"),
    HK_HACT_U_Q("q_out"),
};
static const hk_var ys[] = {HK_HACT_Y_P("p", 50)};
static const hk_var ps[] = {
    {"V", "m3", 1e-9, 10, 1e-5, 1, HK_X_OTHER},
    {"beta", "Pa", 1e6, 1e11, 7e8, 1, HK_X_OTHER}, /* the book's 7e8 (line 5660) */
    HK_HACT_P_PS,
    HK_HACT_P_FLOOR,
    {"rho", "kg/m3", 100, 3e4, 870, 1, HK_X_OTHER},
};
static const char *const dn[] = {"clamps"};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_chamber *c = inst;
  if (hk_hact_check_floor(p[3], p[2], msg) != HK_OK) return HK_EINVAL;
  c->V = p[0], c->beta = p[1], c->p_s = p[2], c->rho = p[4];
  hk_status st = hk_coef_check(&c->kq, p[1] * HK_HACT_Q_BASE / (p[0] * p[2]), "beta q_B/(V p_s)", msg);
  if (st == HK_OK) st = hk_coef_check(&c->yp, p[2] / HK_HACT_P_BASE, "p_s/P_B", msg);
  if (st == HK_OK) st = hk_coef_check(&c->floor, p[3] / p[2], "p_floor/p_s", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_chamber_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_chamber_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_chamber *c = inst;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < 4; i++) fx[i] = HK_R(0), fu[i] = HK_R(0);
  fu[0] = c->kq, fu[1] = hk_neg(c->kq);
  yx[0] = c->yp, yx[1] = HK_R(0);
  yu[0] = HK_R(0), yu[1] = HK_R(0);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_chamber *c = inst;
  (void)u;
  hk_hact_clamp(&x[0], c->floor, HK_R(1), &x[1], &d[0]);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_chamber *c = inst;
  (void)d;
  double pr = hk_to_double(x[0]) * c->p_s;
  return 0.5 * c->V * pr * pr / c->beta;
}

static double xscale(const void *inst, int i) {
  const hk_chamber *c = inst;
  return i == 0 ? c->p_s : c->V * c->p_s / c->beta;
}

double hk_chamber_mass_added(const hk_chamber *p, const hk_real *x) {
  return p->rho * hk_to_double(x[1]) * p->V * p->p_s / p->beta;
}

const hk_model_class hk_chamber_class = {
    .name = "chamber",
    .section = "§4.3.1 (H8)",
    .header = "hydraulics/chamber.h",
    .cname = "chamber",
    .nx = 2, .nu = 2, .ny = 1, .np = 5, .nd = 1,
    .x = xs, .u = us, .y = ys, .p = ps,
    .d_names = dn,
    .size = sizeof(hk_chamber),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
