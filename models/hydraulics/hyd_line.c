/* hyd_line.c - the book's §4.6: the lumped line in impedance, admittance and hybrid form. */
#include "hydraulics/hyd_line.h"

#include <string.h>

#include "model_util.h"

#define N HK_HYD_LINE_N
#define PB HK_HYD_LINE_PB
#define QB HK_HYD_LINE_QB

HK_MODEL_TABLES(hyd_line_imp, HK_HYD_LINE_IMP);
HK_MODEL_TABLES(hyd_line_adm, HK_HYD_LINE_ADM);
HK_MODEL_TABLES(hyd_line_hyb, HK_HYD_LINE_HYB);

/* the lists hold the state counts init_form gives each form */
HK_STATIC_ASSERT_(HK_NV(hyd_line_imp, x) == 2 * N - 1 && HK_NV(hyd_line_adm, x) == 2 * N + 1 &&
                      HK_NV(hyd_line_hyb, x) == 2 * N,
                  "hyd_line state lists");
/* one init for the three forms: their parameter lists are one list */
HK_STATIC_ASSERT_(sizeof(hk_hyd_line_adm_params) == sizeof(hk_hyd_line_imp_params) &&
                      sizeof(hk_hyd_line_hyb_params) == sizeof(hk_hyd_line_imp_params) &&
                      HK_IX(hyd_line_adm, p, nu) == HK_IX(hyd_line_imp, p, nu) &&
                      HK_IX(hyd_line_hyb, p, nu) == HK_IX(hyd_line_imp, p, nu),
                  "hyd_line forms share one parameter layout");

static hk_status init_form(hk_hyd_line *m, const hk_hyd_line_imp_params *pp, int form, hk_msg *msg) {
  static const double sections[] = {0, 1, 0.5}; /* L = (N + this) h */
  const double pi = 3.14159265358979323846;
  memset(m, 0, sizeof *m);
  m->form = form;
  m->s0 = form == HK_HYD_LINE_IMP ? 2 : 1;
  m->nx = form == HK_HYD_LINE_IMP ? 2 * N - 1 : form == HK_HYD_LINE_ADM ? 2 * N + 1 : 2 * N;
  double len = pp->L, r0 = pp->r_0, rho = pp->rho, beta = pp->beta, nu = pp->nu;
  double a = pi * r0 * r0, h = len / (N + sections[form]);
  m->h_si = h, m->vh_beta = a * h / beta, m->lq = rho * h / a;
  hk_status st = hk_scoef_set(&m->a_p, beta * QB / (a * h * PB), "a_p = beta q_b/(A h p_b) (beta, L, r_0)", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->a_q, a * PB / (rho * h * QB), "a_q = A p_b/(rho h q_b) (rho, L, r_0)", msg);
  if (st == HK_OK) st = hk_scoef_set(&m->b, 8 * nu / (r0 * r0), "B = 8 nu/r_0^2 (nu, r_0)", msg);
  return st;
}

/* each form's init: p in the one layout of the three lists (asserted above) */
#define HL_INIT(f, form)                                                \
  static hk_status init_##f(void *inst, const double *p, hk_msg *msg) { \
    return init_form(inst, HK_PARAMS(hyd_line_imp, p), form, msg);      \
  }                                                                     \
  HK_MODEL_SHIMS(hyd_line_##f)
HL_INIT(imp, HK_HYD_LINE_IMP)
HL_INIT(adm, HK_HYD_LINE_ADM)
HL_INIT(hyb, HK_HYD_LINE_HYB)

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

#define HL_CLASS(f)                                \
  const hk_model_class hk_hyd_line_##f##_class = { \
      HK_MODEL_BASE(hyd_line_##f, hyd_line_##f),   \
      HK_MODEL_FUNCS(hyd_line_##f),                \
      .section = "§4.6",                     \
      .header = "hydraulics/hyd_line.h",           \
      .init = init_##f,                            \
      .partials = partials,                        \
      .energy = energy,                            \
  }

HL_CLASS(imp);
HL_CLASS(adm);
HL_CLASS(hyb);
