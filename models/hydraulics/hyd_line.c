/* hyd_line.c - seed §4.6 (H14): the lumped line in impedance, admittance and hybrid form. */
#include "hydraulics/hyd_line.h"

#include <string.h>

#include "model_util.h"

#define N HK_HYD_LINE_N
#define PB HK_HYD_LINE_PB
#define QB HK_HYD_LINE_QB

/* the chain z[1..2N+1] = q_0, p_1, q_1, ..., p_N, q_N for the largest N; a class's state table
 * starts at its first state (z[s0]) */
#define HL_Q(i) {"q_" #i, "m^3/s", -1e4, 1e4, 0, QB, HK_X_OTHER}
#define HL_P(i) {"p_" #i, "Pa", -1000, 5000, 0, PB, HK_X_OTHER}
static const hk_var zs[] = {HL_Q(0), HL_P(1), HL_Q(1), HL_P(2), HL_Q(2), HL_P(3), HL_Q(3), HL_P(4),
                            HL_Q(4), HL_P(5), HL_Q(5), HL_P(6), HL_Q(6), HL_P(7), HL_Q(7)};

#define HL_SIG(n, pq) {n, pq ? "Pa" : "m^3/s", pq ? -1000 : -1e4, pq ? 5000 : 1e4, 0, pq ? PB : QB, HK_X_OTHER}
static const hk_var u_imp[] = {HL_SIG("q_in", 0), HL_SIG("q_out", 0)};
static const hk_var y_imp[] = {HL_SIG("p_in", 1), HL_SIG("p_out", 1)};
static const hk_var u_adm[] = {HL_SIG("p_in", 1), HL_SIG("p_out", 1)};
static const hk_var y_adm[] = {HL_SIG("q_in", 0), HL_SIG("q_out", 0)};
static const hk_var u_hyb[] = {HL_SIG("p_in", 1), HL_SIG("q_out", 0)};
static const hk_var y_hyb[] = {HL_SIG("q_in", 0), HL_SIG("p_out", 1)};

static const hk_var ps[] = {
    {"L", "m", 1e-2, 1e5, 20.0, 1, HK_X_OTHER},
    {"r_0", "m", 1e-4, 0.5, 6e-3, 1, HK_X_OTHER},
    {"rho", "kg/m^3", 100, 2e4, 870.0, 1, HK_X_OTHER},
    {"beta", "Pa", 1e6, 1e11, 870.0 * 1400.0 * 1400.0, 1, HK_X_OTHER},
    {"nu", "m^2/s", 0, 1e-2, 8e-5, 1, HK_X_OTHER},
};

static hk_status init_form(hk_hyd_line *m, const double *p, int form, hk_msg *msg) {
  static const double sections[] = {0, 1, 0.5}; /* L = (N + this) h */
  const double pi = 3.14159265358979323846;
  memset(m, 0, sizeof *m);
  m->form = form;
  m->s0 = form == HK_HYD_LINE_IMP ? 2 : 1;
  m->nx = form == HK_HYD_LINE_IMP ? 2 * N - 1 : form == HK_HYD_LINE_ADM ? 2 * N + 1 : 2 * N;
  double len = p[0], r0 = p[1], rho = p[2], beta = p[3], nu = p[4];
  double a = pi * r0 * r0, h = len / (N + sections[form]);
  m->h_si = h, m->vh_beta = a * h / beta, m->lq = rho * h / a;
  hk_status st = hk_scoef_set(&m->a_p, beta * QB / (a * h * PB), "a_p = beta q_b/(A h p_b) (beta, L, r_0)", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->a_q, a * PB / (rho * h * QB), "a_q = A p_b/(rho h q_b) (rho, L, r_0)", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->b, 8 * nu / (r0 * r0), "B = 8 nu/r_0^2 (nu, r_0)", msg);
  return st;
}

static hk_status init_imp(void *inst, const double *p, hk_msg *msg) { return init_form(inst, p, HK_HYD_LINE_IMP, msg); }
static hk_status init_adm(void *inst, const double *p, hk_msg *msg) { return init_form(inst, p, HK_HYD_LINE_ADM, msg); }
static hk_status init_hyb(void *inst, const double *p, hk_msg *msg) { return init_form(inst, p, HK_HYD_LINE_HYB, msg); }

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_hyd_line_y(inst, x, d, u, y);
}

static void derivs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  hk_hyd_line_dx(inst, x, d, u, dx);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_hyd_line *m = inst;
  const int nx = m->nx;
  (void)x, (void)d, (void)u;
  for (int i = 0; i < nx * nx; i++) fx[i] = HK_R(0);
  for (int i = 0; i < 2 * nx; i++) fu[i] = HK_R(0), yx[i] = HK_R(0);
  for (int i = 0; i < 4; i++) yu[i] = HK_R(0);
  for (int i = 0; i < nx; i++) {
    int pr = (m->s0 + i) % 2 == 0;
    hk_real c = pr ? m->a_p.c : m->a_q.c;
    if (i > 0) fx[i * nx + i - 1] = c;
    else fu[0] = c;
    if (i < nx - 1) fx[i * nx + i + 1] = hk_neg(c);
    else fu[i * 2 + 1] = hk_neg(c);
    if (!pr) fx[i * nx + i] = hk_neg(m->b.c);
  }
  yx[0] = HK_R(1);
  yx[nx + nx - 1] = HK_R(1);
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_hyd_line *m = inst;
  double e = 0;
  (void)d;
  for (int i = 0; i < 2 * N + 1 && i < m->nx; i++) {
    double v = hk_to_double(x[i]);
    if ((m->s0 + i) % 2 == 0) v *= PB, e += 0.5 * m->vh_beta * v * v; /* A h p^2/(2 beta) */
    else v *= QB, e += 0.5 * m->lq * v * v;                           /* rho h q^2/(2 A) */
  }
  return e;
}

#define HL_CLASS(f, form, nstates)                                                                    \
  const hk_model_class hk_hyd_line_##f##_class = {                                                 \
      .name = "hyd_line_" #f,                                                                       \
      .section = "§4.6 (H14)",                                                                      \
      .header = "hydraulics/hyd_line.h",                                                            \
      .cname = "hyd_line_" #f,                                                                      \
      .nx = (nstates), .nu = 2, .ny = 2, .np = 5, .nd = 0,                                          \
      .x = zs + ((form) == HK_HYD_LINE_IMP ? 1 : 0), .u = u_##f, .y = y_##f, .p = ps,               \
      .size = sizeof(hk_hyd_line),                                                                  \
      .init = init_##f,                                                                             \
      .outputs = outputs,                                                                           \
      .derivs = derivs,                                                                             \
      .partials = partials,                                                                         \
      .energy = energy,                                                                             \
  }

HL_CLASS(imp, HK_HYD_LINE_IMP, 2 * N - 1);
HL_CLASS(adm, HK_HYD_LINE_ADM, 2 * N + 1);
HL_CLASS(hyb, HK_HYD_LINE_HYB, 2 * N);
