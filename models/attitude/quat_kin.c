/* quat_kin.c - the book's §6.9.5-6.9.6, §14.9. */
#include "attitude/quat_kin.h"

#include "model_util.h"

HK_MODEL_TABLES(quat_kin, HK_QUAT_KIN);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_quat_kin_m *m = inst;
  const hk_quat_kin_params *pp = HK_PARAMS(quat_kin, p);
  if (pp->norm != 0 && pp->norm != 1 && pp->norm != 2) {
    hk_msgf(msg, "norm = %g: must be 0 (Cayley), 1 (projection) or 2 (feedback)", pp->norm);
    return HK_EINVAL;
  }
  m->norm = (int)pp->norm;
  hk_cayley_coef_init(&m->cay, 0);
  return hk_coef_check(&m->lam_2, 0.5 * pp->lambda, "lambda/2", msg);
}

static hk_status set_step(void *inst, double h, hk_msg *msg) {
  hk_quat_kin_m *m = inst;
  /* the Cayley coefficients h and 16 h^2 are step-scaled (|value| < 1 in fixed point) */
  if (m->norm == HK_QUAT_KIN_CAYLEY && !(16 * h * h < HK_COEF_LIMIT)) {
    hk_msgf(msg, "norm = 0 (Cayley): step h = %g s does not fit the %s build (h < %g s)", h, HK_SCALAR_NAME,
            0.25 * hk_dsqrt(HK_COEF_LIMIT));
    return HK_EINVAL;
  }
  hk_cayley_coef_init(&m->cay, h);
  return HK_OK;
}

/* the quaternion with its low bits: Q31.32 from the Q15.16 state and the remainder in d (fixed
 * point; the floating builds keep everything in x and d stays 0) */
static hk_acc join(hk_real x, int32_t lo) {
#if HK_SCALAR == HK_SCALAR_FIXED
  return hk_acc_add(hk_acc_of(x), (hk_acc){lo});
#else
  (void)lo;
  return hk_acc_of(x);
#endif
}

static hk_real split(hk_acc a, int32_t *lo) {
  hk_real x = hk_acc_real(a);
#if HK_SCALAR == HK_SCALAR_FIXED
  *lo = (int32_t)(a.v - hk_acc_of(x).v);
#else
  *lo = 0;
#endif
  return x;
}

HK_MODEL_SHIMS(quat_kin_m)

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_quat_kin_m *m = inst;
  if (m->norm != HK_QUAT_KIN_CAYLEY) return;
  hk_acc a[4];
  for (int i = 0; i < 4; i++) a[i] = join(x[i], d[i]);
  hk_quat_cayley_step_acc(a, u, &m->cay);
  for (int i = 0; i < 4; i++) x[i] = split(a[i], &d[i]);
}

static void project(const void *inst, hk_real *x) {
  const hk_quat_kin_m *m = inst;
  if (m->norm == HK_QUAT_KIN_PROJECT) hk_quat_normalize(x);
}

/* gradient row g (4) of atan2(num, den) with gradients gn, gd: (den gn - num gd)/(num^2 + den^2) */
static void atan2_grad(hk_real num, hk_real den, const hk_real gn[4], const hk_real gd[4], hk_real g[4]) {
  hk_real r2 = hk_madd(hk_mul(num, num), den, den);
  for (int k = 0; k < 4; k++)
    g[k] = hk_gt(r2, HK_R(0)) ? hk_div(hk_msub(hk_mul(den, gn[k]), num, gd[k]), r2) : HK_R(0);
}

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_quat_kin_m *m = inst;
  (void)d;
  for (int i = 0; i < 16; i++) fx[i] = HK_R(0);
  for (int i = 0; i < 12; i++) fu[i] = HK_R(0);
  if (m->norm != HK_QUAT_KIN_CAYLEY) {
    /* q (x) (0, w) = S4(w) q: rows (0, -w^T), (w, -S(w)) (6.333); halved */
    hk_real w1 = hk_mul(u[0], HK_R(0.5)), w2 = hk_mul(u[1], HK_R(0.5)), w3 = hk_mul(u[2], HK_R(0.5));
    const hk_real a[16] = {HK_RINIT(0), hk_neg(w1), hk_neg(w2), hk_neg(w3), w1, HK_RINIT(0), w3, hk_neg(w2),
                           w2, hk_neg(w3), HK_RINIT(0), w1, w3, w2, hk_neg(w1), HK_RINIT(0)};
    for (int i = 0; i < 16; i++) fx[i] = a[i];
    /* d/dq of 1/2 q (x) (0, w) in w: (-eps^T; eta I + S(eps))/2 */
    hk_real n = hk_mul(x[0], HK_R(0.5)), e1 = hk_mul(x[1], HK_R(0.5)), e2 = hk_mul(x[2], HK_R(0.5)),
            e3 = hk_mul(x[3], HK_R(0.5));
    const hk_real b[12] = {hk_neg(e1), hk_neg(e2), hk_neg(e3), n, hk_neg(e3), e2, e3, n, hk_neg(e1),
                           hk_neg(e2), e1, n};
    for (int i = 0; i < 12; i++) fu[i] = b[i];
    if (m->norm == HK_QUAT_KIN_FEEDBACK) {
      /* (lambda/2)((1 - q^T q) I - 2 q q^T) */
      hk_real e = hk_msub(hk_msub(hk_msub(hk_msub(HK_R(1), x[0], x[0]), x[1], x[1]), x[2], x[2]), x[3], x[3]);
      hk_real g = hk_mul(m->lam_2, e), l2 = hk_add(m->lam_2, m->lam_2);
      for (int i = 0; i < 4; i++) {
        fx[5 * i] = hk_add(fx[5 * i], g);
        for (int j = 0; j < 4; j++) fx[4 * i + j] = hk_msub(fx[4 * i + j], hk_mul(l2, x[i]), x[j]);
      }
    }
  }
  /* outputs: q itself; roll, pitch, yaw of R(q/|q|): the gradients of the atan2 forms of (6.125)
   * through the element form (6.215), projected on the tangent space of |q| = 1 and divided by
   * |q| (the radial direction does not change q/|q|), in turns */
  for (int i = 0; i < 7 * 4; i++) yx[i] = HK_R(0);
  for (int i = 0; i < 7 * 3; i++) yu[i] = HK_R(0);
  for (int i = 0; i < 4; i++) yx[5 * i] = HK_R(1);
  hk_real qn[4] = {x[0], x[1], x[2], x[3]}, R[9];
  hk_real nq = hk_quat_norm(x);
  hk_quat_normalize(qn);
  hk_quat_to_rot(qn, R);
  hk_real n2 = hk_add(qn[0], qn[0]), a2 = hk_add(qn[1], qn[1]), b2 = hk_add(qn[2], qn[2]), c2 = hk_add(qn[3], qn[3]);
  const hk_real g11[4] = {HK_RINIT(0), HK_RINIT(0), hk_neg(hk_add(b2, b2)), hk_neg(hk_add(c2, c2))};
  const hk_real g21[4] = {c2, b2, a2, n2};
  const hk_real g31[4] = {hk_neg(b2), c2, hk_neg(n2), a2};
  const hk_real g32[4] = {a2, n2, c2, b2};
  const hk_real g33[4] = {HK_RINIT(0), hk_neg(hk_add(a2, a2)), hk_neg(hk_add(b2, b2)), HK_RINIT(0)};
  hk_real g[3][4];
  atan2_grad(R[7], R[8], g32, g33, g[0]);
  atan2_grad(R[3], R[0], g21, g11, g[2]);
  /* pitch = -asin(r31): -grad r31/cos(pitch), cos(pitch) = |(r11, r21)| */
  hk_real col[3] = {R[0], R[3], HK_R(0)};
  hk_real cp = hk_vec3_norm(col);
  for (int k = 0; k < 4; k++) g[1][k] = hk_gt(cp, HK_R(0)) ? hk_div(hk_neg(g31[k]), cp) : HK_R(0);
  for (int r = 0; r < 3; r++) {
    hk_real gq = hk_madd(hk_madd(hk_madd(hk_mul(g[r][0], qn[0]), g[r][1], qn[1]), g[r][2], qn[2]), g[r][3], qn[3]);
    for (int k = 0; k < 4; k++)
      yx[4 * (4 + r) + k] = hk_div(hk_div(hk_msub(g[r][k], gq, qn[k]), nq), HK_R(6.283185307179586));
  }
}

const hk_model_class hk_quat_kin_class = {
    /* no cname: the header says why */
    .name = "quat_kin", .cname = NULL, .size = sizeof(hk_quat_kin_m),
    HK_MODEL_COUNTS(quat_kin),
    HK_MODEL_FUNCS(quat_kin_m),
    .section = "§6.9.5-6.9.6, §14.9",
    .header = "attitude/quat_kin.h",
    .init = init,
    .partials = partials,
    .update = update,
    .project = project,
    .set_step = set_step,
};
