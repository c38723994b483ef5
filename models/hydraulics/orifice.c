/* orifice.c - seed §4.2.2-4.2.3 (H1, H2). */
#include "hydraulics/orifice.h"

static const hk_var us[] = {
    {"p_1", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
    {"p_2", "Pa", -1e4, 1e4, 0, HK_HYD_P_SCALE, HK_X_OTHER},
};
static const hk_var ys[] = {
    {"q", "m^3/s", -32767, 32767, 0, HK_HYD_Q_SCALE, HK_X_OTHER},
};
/* nominal: the catalogue's A = 1e-5 m^2 with the seed's oil (line 5425), 200 bar supply */
static const hk_var ps[] = {
    {"A", "m^2", 1e-12, 1, 1e-5, 1, HK_X_OTHER},
    {"C_d", "1", 0.01, 1, HK_HYD_CD, 1, HK_X_OTHER},
    {"rho", "kg/m^3", 100, 2e4, HK_HYD_RHO, 1, HK_X_OTHER},
    {"nu", "m^2/s", 1e-8, 1e-2, HK_HYD_NU, 1, HK_X_OTHER},
    {"Re_tr", "1", 1, 1e5, HK_HYD_RE_TR, 1, HK_X_OTHER},
    {"p_b", "Pa", 1e4, 1e9, 2e7, 1, HK_X_OTHER},
};
static const uint32_t ft[] = {3};

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_orifice *m = inst;
  hk_status st = hk_hyd_orif_init(&m->o, p[0], p[5], p[4], p[2], p[3], p[1], msg);
  if (st == HK_OK) st = hk_coef_check(&m->pb, p[5] / HK_HYD_P_SCALE, "p_b [bar]", msg);
  if (st == HK_OK) st = hk_coef_check(&m->ky, hk_hyd_qb(p[1], p[0], p[5], p[2]) / HK_HYD_Q_SCALE, "q_b [L/min]", msg);
  return st;
}

static void outputs(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_orifice_y(inst, x, d, u, y);
}

static void outputs_turb(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  hk_orifice_turb_y(inst, x, d, u, y);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_orifice *m = inst;
  hk_real qd;
  (void)x, (void)d, (void)fx, (void)fu, (void)yx;
  hk_hyd_orif_q(&m->o, HK_R(1), hk_div(hk_sub(u[0], u[1]), m->pb), NULL, &qd);
  yu[0] = hk_div(hk_mul(m->ky, qd), m->pb);
  yu[1] = hk_neg(yu[0]);
}

const hk_model_class hk_orifice_class = {
    .name = "orifice",
    .section = "§4.2.3 (H2)",
    .header = "hydraulics/orifice.h",
    .cname = "orifice",
    .nx = 0, .nu = 2, .ny = 1, .np = 6, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = ft,
    .size = sizeof(hk_orifice),
    .init = init,
    .outputs = outputs,
    .partials = partials,
};

const hk_model_class hk_orifice_turb_class = {
    .name = "orifice_turb",
    .section = "§4.2.2 (H1)",
    .header = "hydraulics/orifice.h",
    .cname = "orifice_turb",
    .nx = 0, .nu = 2, .ny = 1, .np = 6, .nd = 0,
    .u = us, .y = ys, .p = ps,
    .feedthrough = ft,
    .size = sizeof(hk_orifice),
    .init = init,
    .outputs = outputs_turb,
};
