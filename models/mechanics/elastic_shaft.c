/* elastic_shaft.c - seed §3.5.2 (E7). */
#include "mechanics/elastic_shaft.h"

#include "model_util.h"

static const hk_var xs[] = {{"dtheta", "rad", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var us[] = {
    {"w_a", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"w_b", "rad/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var ys[] = {{"T", "N m", -1e4, 1e4, 0, 1, HK_X_OTHER}};
static const hk_var ps[] = {
    {"K_s", "N m/rad", 0, 1e9, 50, 1, HK_X_OTHER},
    {"D_s", "N m s/rad", 0, 1e9, 0.01, 1, HK_X_OTHER},
};
static const uint32_t feed[] = {0x3u};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_elastic_shaft *m = inst;
  hk_status st = hk_coef_check(&m->k, p[0], "K_s", msg);
  if (st == HK_OK) st = hk_coef_check(&m->d, p[1], "D_s", msg);
  m->k_si = p[0];
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_elastic_shaft_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_elastic_shaft_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_elastic_shaft *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = HK_R(0);
  fu[0] = HK_R(1), fu[1] = HK_R(-1);
  yx[0] = m->k;
  yu[0] = m->d, yu[1] = hk_neg(m->d);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_elastic_shaft *m = inst;
  (void)d;
  double q = hk_to_double(x[0]);
  return 0.5 * m->k_si * q * q;
}

const hk_model_class hk_elastic_shaft_class = {
    .name = "elastic_shaft",
    .section = "§3.5.2 (E7)",
    .header = "mechanics/elastic_shaft.h",
    .cname = "elastic_shaft",
    .nx = 1, .nu = 2, .ny = 1, .np = 2, .nd = 0,
    .x = xs, .u = us, .y = ys, .p = ps,
    .feedthrough = feed,
    .size = sizeof(hk_elastic_shaft),
    .init = init,
    .outputs = outputs,
    .derivs = derivs,
    .partials = partials,
    .energy = energy,
};
