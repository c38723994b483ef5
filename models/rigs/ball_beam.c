/* ball_beam.c - the book's §7.4 / §7.9.4 / §8.2.6: ball and beam, torque input. */
#include "rigs/ball_beam.h"

HK_MODEL_TABLES(ball_beam, HK_BALL_BEAM);

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_ball_beam *b = inst;
  const hk_ball_beam_params *pp = HK_PARAMS(ball_beam, p);
  double j1 = pp->J_1, m = pp->m_2, r = pp->R, j2 = pp->J_2, g = pp->g, l = pp->L, b1 = pp->B_1;
  if (j2 > m * r * r) {
    hk_msgf(msg, "J_2 = %g kg m^2 exceeds m_2 R^2 = %g: no ball of radius R has more", j2, m * r * r);
    return HK_EINVAL;
  }
  if (2 * r > l) {
    hk_msgf(msg, "R = %g m: the ball is wider than the beam L = %g m", r, l);
    return HK_EINVAL;
  }
  double xb = 0.5 * l, tb = hk_dsqrt(xb / g);
  b->xb = xb, b->vb = xb / tb, b->wb = 1 / tb;
  b->j1 = j1, b->m = m, b->rr = r, b->j2 = j2, b->g = g;
  hk_status st = hk_coef_check(&b->c_t, tb * tb / j1, "c_T = t_b^2/J_1", msg);
  if (st == HK_OK) st = hk_coef_check(&b->c_b, b1 * tb / j1, "c_B = B_1 t_b/J_1", msg);
  if (st == HK_OK) st = hk_coef_check(&b->k_j, m * xb * xb / j1, "k_J = m_2 (L/2)^2/J_1", msg);
  if (st == HK_OK) st = hk_coef_check(&b->r, r / xb, "R/(L/2)", msg);
  if (st == HK_OK) st = hk_coef_check(&b->rho, m / (m + j2 / (r * r)), "rho = m_2/(m_2 + J_2/R^2)", msg);
  if (st == HK_OK) st = hk_coef_check(&b->w_t, 1 / tb, "1/t_b = sqrt(2 g/L)", msg);
  if (st == HK_OK) st = hk_coef_check(&b->c_th, 1 / (HK_TURN * tb), "1/(2 pi t_b)", msg);
  if (st == HK_OK) st = hk_coef_check(&b->x_b, xb, "x_b = L/2", msg);
  if (st == HK_OK) st = hk_coef_check(&b->v_b, b->vb, "v_b = sqrt(g L/2)", msg);
  if (st == HK_OK) st = hk_coef_check(&b->w_b, b->wb, "w_b = sqrt(2 g/L)", msg);
  return st;
}

HK_MODEL_SHIMS(ball_beam)

static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  const hk_ball_beam *p = inst;
  const hk_real z = HK_R(0), tau = HK_R(HK_TURN);
  (void)d;
  hk_real th = hk_mul(tau, x[0]);
  hk_real s = hk_sin(th), c = hk_cos(th);
  hk_real al = hk_ball_beam_alpha(p, x, c, u[0]);
  hk_real j = hk_madd(HK_R(1), p->k_j, hk_mul(x[1], x[1]));
  hk_real kx = hk_mul(p->k_j, x[1]);
  hk_real inner = hk_msub(c, x[2], hk_madd(hk_add(x[3], x[3]), p->r, x[2]));
  /* partials of alpha* (the beam row) */
  hk_real a_th = hk_div(hk_neg(hk_mul(kx, hk_mul(tau, s))), j);
  hk_real a_x = hk_div(hk_msub(hk_mul(p->k_j, inner), hk_add(kx, kx), al), j);
  hk_real a_w = hk_div(hk_neg(hk_madd(p->c_b, kx, hk_add(hk_add(x[3], x[3]), hk_add(hk_mul(p->r, x[2]),
                                                                                     hk_mul(p->r, x[2]))))),
                       j);
  hk_real a_v = hk_div(hk_neg(hk_mul(kx, hk_add(x[2], x[2]))), j);
  hk_real a_t = hk_div(p->c_t, j);
  for (int i = 0; i < 16; i++) fx[i] = z;
  fx[2] = p->c_th;
  fx[7] = p->w_t;
  fx[8] = hk_mul(p->w_t, a_th), fx[9] = hk_mul(p->w_t, a_x);
  fx[10] = hk_mul(p->w_t, a_w), fx[11] = hk_mul(p->w_t, a_v);
  hk_real rw2 = hk_mul(p->rho, x[2]);
  fx[12] = hk_mul(p->w_t, hk_msub(hk_mul(p->rho, hk_mul(tau, c)), p->r, a_th));
  fx[13] = hk_mul(p->w_t, hk_msub(hk_mul(rw2, x[2]), p->r, a_x));
  fx[14] = hk_mul(p->w_t, hk_msub(hk_mul(hk_add(rw2, rw2), x[1]), p->r, a_w));
  fx[15] = hk_mul(p->w_t, hk_neg(hk_mul(p->r, a_v)));
  fu[0] = z, fu[1] = z;
  fu[2] = hk_mul(p->w_t, a_t);
  fu[3] = hk_neg(hk_mul(p->w_t, hk_mul(p->r, a_t)));
  for (int i = 0; i < 16; i++) yx[i] = z;
  yx[0] = HK_R(1), yx[5] = p->x_b, yx[10] = p->w_b, yx[15] = p->v_b;
  for (int i = 0; i < 4; i++) yu[i] = z;
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  (void)inst, (void)u;
  hk_wrap_turns(&x[0], &d[0]);
}

/* (7.135) in SI */
static double energy(const void *inst, const hk_real *x, const int32_t *d) {
  const hk_ball_beam *b = inst;
  double xx = b->xb * hk_to_double(x[1]);
  double w = b->wb * hk_to_double(x[2]), v = b->vb * hk_to_double(x[3]);
  double w2 = w + v / b->rr, vt = v + w * b->rr, vn = w * xx;
  (void)d; /* only sin and cos of theta: the wrapped angle is enough (no libm in the fixed build) */
  hk_real thr = hk_from_double(HK_TURN * hk_to_double(x[0]));
  double s = hk_to_double(hk_sin(thr)), c = hk_to_double(hk_cos(thr));
  return 0.5 * b->j1 * w * w + 0.5 * b->j2 * w2 * w2 + 0.5 * b->m * (vt * vt + vn * vn) +
         b->m * b->g * (b->rr * c - xx * s);
}

static double xscale(const void *inst, int i) {
  const hk_ball_beam *b = inst;
  return i == 0 ? HK_TURN : i == 1 ? b->xb : i == 2 ? b->wb : b->vb;
}

const hk_model_class hk_ball_beam_class = {
    HK_MODEL_BASE(ball_beam, ball_beam),
    HK_MODEL_FUNCS(ball_beam),
    .section = "§7.4, §7.9.4, §8.2.6",
    .header = "rigs/ball_beam.h",
    .init = init,
    .partials = partials,
    .update = update,
    .energy = energy,
    .xscale = xscale,
};
