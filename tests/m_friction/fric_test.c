/* fric_test.c - helpers the friction tests share (see fric_test.h). */
#include "fric_test.h"

#include <math.h>

#include "model_util.h"

/* ---- the test mass ---- */

static const hk_var mxs[] = {
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_VEL},
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_POS},
};
static const hk_var mus[] = {
    {"F_a", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"F_f", "N", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var mys[] = {
    {"v", "m/s", -1e4, 1e4, 0, 1, HK_X_OTHER},
    {"x", "m", -1e4, 1e4, 0, 1, HK_X_OTHER},
};
static const hk_var mps[] = {{"m", "kg", 1e-9, 1e9, 1.0, 1, HK_X_OTHER}};

static hk_status mass_init(void *inst, const double *p, hk_msg *msg) {
  fric_mass *m = inst;
  m->m = p[0];
  return hk_coef_check(&m->inv_m, 1 / p[0], "1/m", msg);
}
static void mass_y(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)inst, (void)d, (void)u;
  y[0] = x[0], y[1] = x[1];
}
static void mass_dx(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  const fric_mass *m = inst;
  (void)d;
  dx[0] = hk_mul(m->inv_m, hk_sub(u[0], u[1]));
  dx[1] = x[0];
}
static void mass_partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                          hk_real *fu, hk_real *yx, hk_real *yu) {
  const fric_mass *m = inst;
  (void)x, (void)d, (void)u;
  fx[0] = HK_R(0), fx[1] = HK_R(0), fx[2] = HK_R(1), fx[3] = HK_R(0);
  fu[0] = m->inv_m, fu[1] = hk_neg(m->inv_m), fu[2] = HK_R(0), fu[3] = HK_R(0);
  yx[0] = HK_R(1), yx[1] = HK_R(0), yx[2] = HK_R(0), yx[3] = HK_R(1);
  for (int i = 0; i < 4; i++) yu[i] = HK_R(0);
}
static double mass_energy(const void *inst, const hk_real *x, const int32_t *d) {
  const fric_mass *m = inst;
  (void)d;
  double v = hk_to_double(x[0]);
  return 0.5 * m->m * v * v;
}

const hk_model_class fric_mass_class = {
    .name = "fric_mass", .section = "test mass", .nx = 2, .nu = 2, .ny = 2, .np = 1,
    .x = mxs, .u = mus, .y = mys, .p = mps, .size = sizeof(fric_mass), .init = mass_init,
    .outputs = mass_y, .derivs = mass_dx, .partials = mass_partials, .energy = mass_energy,
};

/* ---- signals ---- */

double fric_rand(uint64_t seed, int64_t k) {
  uint64_t z = seed + (uint64_t)k * 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return (double)(z >> 11) / 4503599627370496.0 - 1.0;
}

double fric_rand_signal(uint64_t seed, double t, double tseg, double amp) {
  return amp * fric_rand(seed, (int64_t)floor(t / tseg + 1e-9));
}

void fric_osc_v(double t, double *u, void *ctx) {
  (void)ctx;
  u[0] = 0.05 * sin(2 * 3.141592653589793 * 2 * t) * (0.2 + t) + 0.003 * sin(90 * t);
}

/* ---- energy balance ---- */

double fric_energy_residual(const hk_mt_scenario *sc, fric_pd_fn pd, void *ctx, double *work) {
  hk_system *s = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  hk_mt_setup(sc);
  double xsc = hk_model_xscale(c, s->m[0].data, 0);
  double e0 = hk_sys_energy(s), acc = 0, w = 0;
  for (int k = 0; k < sc->nsteps; k++) {
    double u = 0;
    sc->input(hk_sys_time(s), &u, sc->ctx);
    hk_real ur = hk_from_double(u);
    hk_sys_set_input(s, 0, ur);
    if (hk_sys_step1(s) != HK_OK) fail_msg("%s", "step1 refused");
    double p[2];
    for (int e = 0; e < 2; e++) {
      if (e == 1 && hk_sys_step2(s) != HK_OK) fail_msg("%s: step %d refused: %s", c->name, k, s->msg.text);
      hk_real y;
      c->outputs(s->m[0].data, s->x, s->d, &ur, &y);
      double xs = hk_to_double(s->x[0]) * xsc, f = hk_to_double(y), v = hk_to_double(ur);
      p[e] = f * v - pd(&xs, v, ctx);
      w += 0.5 * sc->h * f * v;
    }
    acc += 0.5 * sc->h * (p[0] + p[1]);
  }
  if (work) *work = w;
  return hk_sys_energy(s) - e0 - acc;
}
