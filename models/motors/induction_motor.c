/* induction_motor.c - the book's §3.10: the stator-frame ab model and its electrical part. */
#include "motors/induction_motor.h"

#include "model_util.h"

/* ---- metadata (the lists in induction_motor.h) ------------------------------------------ */

HK_MODEL_TABLES(induction_motor, HK_INDUCTION_MOTOR);
HK_MODEL_TABLES(induction_motor_el, HK_INDUCTION_MOTOR_EL);

/* ---- init ----------------------------------------------------------------------------- */

/* shared by both classes; j <= 0: no mechanical part */
static hk_status init_common(hk_induction_motor *m, double rs, double rr, double ls, double lr, double mm,
                             double pp, double ub, double ib, double wb, double j, double bm, hk_msg *msg) {
  if (!(mm * mm < ls * lr)) {
    hk_msgf(msg, "M = %g H, L_S = %g H, L_R = %g H: M^2 >= L_S L_R, so sigma = 1 - M^2/(L_S L_R) <= 0", mm, ls,
            lr);
    return HK_EINVAL;
  }
  if ((double)(int32_t)pp != pp) {
    hk_msgf(msg, "p = %g: the number of pole pairs must be a whole number", pp);
    return HK_EINVAL;
  }
  double sigma = 1 - mm * mm / (ls * lr), kappa = mm / (sigma * ls * lr), mu = 2.0 / 3.0 * mm / lr;
  double lamb = ub / wb;
  double lim = hk_to_double(HK_REAL_MAX) * 0.25, slope = ub / (sigma * ls * ib);
  if (!(slope <= lim)) {
    hk_msgf(msg,
            "I_b = %g A: the rated inrush slope U_b/(sigma L_S I_b) = %g p.u./s leaves no headroom in the %s "
            "build (limit %g): raise I_b or lower U_b",
            ib, slope, HK_SCALAR_NAME, lim);
    return HK_EINVAL;
  }
  hk_status st = hk_coef_check(&m->c_ii, (lr * lr * rs + mm * mm * rr) / (lr * lr * ls * sigma),
                               "(L_R^2 R_S + M^2 R_R)/(L_R^2 L_S sigma)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_il, rr * kappa / lr * lamb / ib, "R_R kappa lambda_b/(L_R I_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_iw, kappa * lamb / ib, "kappa lambda_b/I_b", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_iu, 1 / (sigma * ls * ib), "1/(sigma L_S I_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_ll, rr / lr, "R_R/L_R", msg);
  if (st == HK_OK) st = hk_coef_check(&m->c_li, rr * mm / lr * ib / lamb, "R_R M I_b/(L_R lambda_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&m->k_t, pp * mu * lamb * ib, "p mu lambda_b I_b", msg);
  if (st == HK_OK) st = hk_coef_check(&m->i_b, ib, "I_b", msg);
  if (st == HK_OK) st = hk_coef_check(&m->lam_b, lamb, "lambda_b = U_b/w_b", msg);
  if (st == HK_OK && j > 0) st = hk_coef_check(&m->inv_j, 1 / j, "1/J_m", msg);
  if (st == HK_OK && j > 0) st = hk_coef_check(&m->b_j, bm / j, "B_m/J_m", msg);
  if (st == HK_OK && j > 0) st = hk_coef_check(&m->k_tj, pp * mu * lamb * ib / j, "p mu lambda_b I_b/J_m", msg);
  if (st != HK_OK) return st;
  if (j <= 0) m->inv_j = m->b_j = m->k_tj = HK_R(0);
  m->c_th = hk_coef_of(1 / HK_TURN);
  m->c_th_r = HK_R(1 / HK_TURN);
  m->p = (int32_t)pp;
  m->sls = sigma * ls, m->lr = lr, m->m = mm, m->rs = rs, m->rr = rr, m->j = j > 0 ? j : 0, m->bm = bm;
  m->ib_si = ib, m->lamb_si = lamb;
  return HK_OK;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  const hk_induction_motor_params *pp = HK_PARAMS(induction_motor, p);
  return init_common(inst, pp->R_S, pp->R_R, pp->L_S, pp->L_R, pp->M, pp->p, pp->U_b, pp->I_b, pp->w_b, pp->J_m,
                     pp->B_m, msg);
}

static hk_status init_el(void *inst, const double *p, hk_msg *msg) {
  const hk_induction_motor_el_params *pp = HK_PARAMS(induction_motor_el, p);
  return init_common(inst, pp->R_S, pp->R_R, pp->L_S, pp->L_R, pp->M, pp->p, pp->U_b, pp->I_b, pp->w_b, 0, 0, msg);
}

static double xscale(const void *inst, int i) {
  const hk_induction_motor *m = inst;
  return i < 2 ? m->ib_si : i < 4 ? m->lamb_si : i == 4 ? 1.0 : HK_TURN;
}

/* ---- step functions ------------------------------------------------------------------- */

HK_MODEL_SHIMS(induction_motor)
HK_MODEL_SHIMS(induction_motor_el)

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[5], &d[0]);
}

/* ---- partials ------------------------------------------------------------------------- */

/* d(3.348-3.351)/d(i, lambda) into fx (row stride ldx), and d/dw_m into fw (stride ldw) */
static void el_partials(const hk_induction_motor *m, const hk_real *x, hk_real w, hk_real *fx, int ldx, hk_real *fw,
                        int ldw) {
  hk_real we = hk_muli(w, m->p), pla = hk_muli(x[2], m->p), plb = hk_muli(x[3], m->p);
  hk_real *r0 = fx, *r1 = fx + ldx, *r2 = fx + 2 * ldx, *r3 = fx + 3 * ldx;
  r0[0] = hk_neg(m->c_ii), r0[1] = HK_R(0), r0[2] = m->c_il, r0[3] = hk_mul(m->c_iw, we);
  r1[0] = HK_R(0), r1[1] = hk_neg(m->c_ii), r1[2] = hk_neg(r0[3]), r1[3] = m->c_il;
  r2[0] = m->c_li, r2[1] = HK_R(0), r2[2] = hk_neg(m->c_ll), r2[3] = hk_neg(we);
  r3[0] = HK_R(0), r3[1] = m->c_li, r3[2] = we, r3[3] = hk_neg(m->c_ll);
  fw[0] = hk_mul(m->c_iw, plb);
  fw[ldw] = hk_neg(hk_mul(m->c_iw, pla));
  fw[2 * ldw] = hk_neg(plb);
  fw[3 * ldw] = pla;
}

/* d(the seven electrical outputs)/d(i, lambda) into yx (row stride ld) */
static void el_out_partials(const hk_induction_motor *m, const hk_real *x, hk_real *yx, int ld) {
  hk_real fm = HK_R(HK_INDUCTION_MOTOR_FLUX_MIN);
  hk_real *r0 = yx, *r1 = yx + ld, *r2 = yx + 2 * ld, *r3 = yx + 3 * ld, *r4 = yx + 4 * ld, *r5 = yx + 5 * ld,
          *r6 = yx + 6 * ld;
  r0[0] = m->i_b;
  r1[1] = m->i_b;
  r2[0] = hk_neg(hk_mul(m->k_t, x[3])), r2[1] = hk_mul(m->k_t, x[2]);
  r2[2] = hk_mul(m->k_t, x[1]), r2[3] = hk_neg(hk_mul(m->k_t, x[0]));
  if (hk_lt(hk_abs(x[2]), fm) && hk_lt(hk_abs(x[3]), fm)) {
    hk_real r = hk_sqrt(hk_madd(hk_mul(x[2], x[2]), x[3], x[3]));
    if (hk_gt(r, HK_R(0))) {
      r3[2] = hk_mul(m->lam_b, hk_div(x[2], r));
      r3[3] = hk_mul(m->lam_b, hk_div(x[3], r));
    }
    r5[0] = m->i_b;
    r6[1] = m->i_b;
    return;
  }
  hk_real rho = hk_atan2(x[3], x[2]), c = hk_cos(rho), s = hk_sin(rho);
  hk_real r = hk_madd(hk_mul(x[2], c), x[3], s);
  hk_real da = hk_neg(hk_div(s, r)), db = hk_div(c, r); /* d rho/d lambda_a, d rho/d lambda_b */
  hk_real isd = hk_madd(hk_mul(x[0], c), x[1], s), isq = hk_msub(hk_mul(x[1], c), x[0], s);
  hk_real bq = hk_mul(m->i_b, isq), bd = hk_mul(m->i_b, isd);
  r3[2] = hk_mul(m->lam_b, c), r3[3] = hk_mul(m->lam_b, s);
  r4[2] = hk_mul(m->c_th_r, da), r4[3] = hk_mul(m->c_th_r, db);
  r5[0] = hk_mul(m->i_b, c), r5[1] = hk_mul(m->i_b, s), r5[2] = hk_mul(bq, da), r5[3] = hk_mul(bq, db);
  r6[0] = hk_neg(hk_mul(m->i_b, s)), r6[1] = hk_mul(m->i_b, c);
  r6[2] = hk_neg(hk_mul(bd, da)), r6[3] = hk_neg(hk_mul(bd, db));
}

static void zero(hk_real *a, int n) {
  for (int i = 0; i < n; i++) a[i] = HK_R(0);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_induction_motor *m = inst;
  (void)d, (void)u;
  enum { NX = 6, NU = 3, NY = 9 };
  zero(fx, NX * NX), zero(fu, NX * NU), zero(yx, NY * NX), zero(yu, NY * NU);
  el_partials(m, x, x[4], fx, NX, fx + 4, NX);
  /* J dw/dt = k_t (lambda_a i_b - lambda_b i_a) - T_L - B w */
  hk_real *r4 = fx + 4 * NX;
  r4[0] = hk_neg(hk_mul(m->k_tj, x[3])), r4[1] = hk_mul(m->k_tj, x[2]);
  r4[2] = hk_mul(m->k_tj, x[1]), r4[3] = hk_neg(hk_mul(m->k_tj, x[0])), r4[4] = hk_neg(m->b_j);
  fx[5 * NX + 4] = m->c_th_r;
  fu[0 * NU + 0] = m->c_iu, fu[1 * NU + 1] = m->c_iu, fu[4 * NU + 2] = hk_neg(m->inv_j);
  el_out_partials(m, x, yx, NX);
  yx[7 * NX + 4] = HK_R(1), yx[8 * NX + 5] = HK_R(1);
}

static void partials_el(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                        hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_induction_motor *m = inst;
  (void)d;
  enum { NX = 4, NU = 3, NY = 7 };
  zero(fx, NX * NX), zero(fu, NX * NU), zero(yx, NY * NX), zero(yu, NY * NU);
  el_partials(m, x, u[2], fx, NX, fu + 2, NU);
  fu[0 * NU + 0] = m->c_iu, fu[1 * NU + 1] = m->c_iu;
  el_out_partials(m, x, yx, NX);
}

/* ---- energy --------------------------------------------------------------------------- */

/* (sigma L_S |i_S|^2 + |lambda_R|^2/L_R)/3 (2/3 complex-vector scaling) */
static double energy_el(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_induction_motor *m = inst;
  (void)d;
  double ia = hk_to_double(x[0]) * m->ib_si, ib = hk_to_double(x[1]) * m->ib_si;
  double la = hk_to_double(x[2]) * m->lamb_si, lb = hk_to_double(x[3]) * m->lamb_si;
  return (m->sls * (ia * ia + ib * ib) + (la * la + lb * lb) / m->lr) / 3;
}

static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_induction_motor *m = inst;
  double w = hk_to_double(x[4]);
  return energy_el(inst, x, d) + 0.5 * m->j * w * w;
}

/* ---- classes -------------------------------------------------------------------------- */

const hk_model_class hk_induction_motor_class = {
    HK_MODEL_BASE(induction_motor, induction_motor),
    HK_MODEL_FUNCS(induction_motor),
    .section = "§3.10",
    .header = "motors/induction_motor.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};

const hk_model_class hk_induction_motor_el_class = {
    HK_MODEL_BASE(induction_motor_el, induction_motor_el),
    HK_MODEL_FUNCS(induction_motor_el),
    .section = "§3.10, electrical part",
    .header = "motors/induction_motor.h",
    .init = init_el,
    .partials = partials_el,
    .energy = energy_el,
    .xscale = xscale,
};
