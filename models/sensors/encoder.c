/* encoder.c - incremental encoder (a test-bench sensor; see encoder.h). */
#include "sensors/encoder.h"

#include "model_util.h"

HK_MODEL_TABLES(encoder, HK_ENCODER);

/* the speed quantum, held to 0.1 % (a coarser one would bias every speed reading) */
static hk_status set_kw(hk_encoder *m, double t_s, hk_msg *msg) {
  double kw = HK_TURN / ((double)m->n_cpr * t_s);
  hk_status st = hk_coef_check(&m->k_w, kw, "2 pi/(CPR T_s)", msg);
  if (st == HK_OK && !(kw > 0 && (hk_to_double(m->k_w) - kw) / kw < 1e-3 && (kw - hk_to_double(m->k_w)) / kw < 1e-3)) {
    hk_msgf(msg, "coefficient 2 pi/(CPR T_s) = %g rad/s is held as %g in the %s build (more than 0.1 %% off); "
            "use a shorter T_s or a coarser CPR", kw, hk_to_double(m->k_w), HK_SCALAR_NAME);
    st = HK_EINVAL;
  }
  return st;
}

static hk_status init(void *inst, const double *p, hk_msg *msg) {
  hk_encoder *m = inst;
  const hk_encoder_params *pp = HK_PARAMS(encoder, p);
  if (!hk_is_whole(pp->CPR)) {
    hk_msgf(msg, "parameter CPR = %.17g: the counts per revolution must be a whole number", pp->CPR);
    return HK_EINVAL;
  }
  if (!hk_is_whole(pp->bits)) {
    hk_msgf(msg, "parameter bits = %.17g: the counter width must be a whole number of bits", pp->bits);
    return HK_EINVAL;
  }
  m->n_cpr = (int32_t)pp->CPR;
  m->bits = (int32_t)pp->bits;
  m->ybits = m->bits < HK_ENC_YBITS ? m->bits : HK_ENC_YBITS;
  m->n_s = 1;
  m->t_s = pp->T_s;
  hk_status st = hk_coef_check(&m->cpr, pp->CPR, "CPR", msg);
  if (st == HK_OK) st = set_kw(m, pp->T_s, msg);
  return st;
}

/* T_s must be a whole number of steps: the sampler counts steps */
static hk_status set_step(void *inst, double h, hk_msg *msg) {
  hk_encoder *m = inst;
  double r = m->t_s / h, n = (double)(int64_t)(r + 0.5);
  if (!(n >= 1 && n <= 1e6) || !(r - n <= 1e-6 * n && n - r <= 1e-6 * n)) {
    hk_msgf(msg, "parameter T_s = %g s is not a whole number (1..1e6) of steps h = %g s (T_s/h = %.9g)", m->t_s, h,
            r);
    return HK_EINVAL;
  }
  m->n_s = (int32_t)n;
  return set_kw(m, n * h, msg);
}

HK_MODEL_Y_SHIM(encoder)

/* the register wraps like hardware: add in uint32 (modulo 2^32), keep the low `bits` */
static int32_t reg_add(const hk_encoder *m, int32_t reg, int32_t dq) {
  return hk_sext_bits(hk_i32_to_u32(reg) + hk_i32_to_u32(dq), m->bits);
}

static void update(const void *inst, hk_real *x, int32_t *d, const hk_real *u) {
  const hk_encoder *m = inst;
  (void)x;
  int32_t q = hk_floor_int(hk_mul(u[0], m->cpr));
  if (!d[HK_ENC_VALID]) {
    /* first sample: the absolute angle (homed), no speed contribution */
    int32_t rev = q / m->n_cpr;
    if (q % m->n_cpr < 0) rev--;
    d[HK_ENC_VALID] = 1;
    d[HK_ENC_REV] = rev;
    d[HK_ENC_CELL] = q - rev * m->n_cpr;
    d[HK_ENC_QIN] = q;
    d[HK_ENC_REG] = reg_add(m, 0, q);
    d[HK_ENC_TICK] = d[HK_ENC_ACC] = d[HK_ENC_DN] = 0;
    d[HK_ENC_IDX] = d[HK_ENC_CELL] == 0;
    return;
  }
  /* a change of more than half a turn of cells is the input's wrap: correct it by one turn */
  int32_t dq = q - d[HK_ENC_QIN], half = m->n_cpr / 2;
  if (dq > half) dq -= m->n_cpr;
  else if (dq < -half) dq += m->n_cpr;
  d[HK_ENC_QIN] = q;
  int32_t c = d[HK_ENC_CELL] + dq, crossed = 1;
  if (c >= m->n_cpr) {
    c -= m->n_cpr;
    d[HK_ENC_REV] = hk_add_sat_i32(d[HK_ENC_REV], 1);
  } else if (c < 0) {
    c += m->n_cpr;
    d[HK_ENC_REV] = hk_add_sat_i32(d[HK_ENC_REV], -1);
  } else {
    crossed = 0;
  }
  d[HK_ENC_CELL] = c;
  /* a change of turn passes the index cell (forwards: into it; backwards: out of it) */
  d[HK_ENC_IDX] = crossed || c == 0;
  d[HK_ENC_REG] = reg_add(m, d[HK_ENC_REG], dq);
  d[HK_ENC_ACC] = hk_add_sat_i32(d[HK_ENC_ACC], dq);
  if (++d[HK_ENC_TICK] >= m->n_s) {
    d[HK_ENC_DN] = d[HK_ENC_ACC];
    d[HK_ENC_ACC] = 0;
    d[HK_ENC_TICK] = 0;
  }
}

/* every output is a function of d[] alone */
static void partials(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                     hk_real *fu, hk_real *yx, hk_real *yu) {
  (void)inst, (void)x, (void)d, (void)u, (void)fx, (void)fu, (void)yx;
  for (int i = 0; i < 4; i++) yu[i] = HK_R(0);
}

const hk_model_class hk_encoder_class = {
    HK_MODEL_BASE(encoder, encoder),
    .outputs = hk_encoder_outputs_,
    .section = "test-bench sensor (angle held in turns)",
    .header = "sensors/encoder.h",
    .init = init,
    .partials = partials,
    .update = update,
    .set_step = set_step,
};
