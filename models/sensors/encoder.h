/* encoder.h - incremental (quadrature) shaft encoder: counter register, quantised angle and
 * M-method speed estimate.
 *
 * Not a model of the book: a sensor of the motor test bench that reads the shaft angle of the
 * motor and mechanics models (rigid_shaft, dc_motor, two_mass), held in turns and wrapped to
 * [-0.5, 0.5) (models/model_util.h hk_wrap_turns). The book's only
 * remark on sensors is that quantisation limits a loop gain (§12).
 *
 * Counting. A quadrature encoder with L lines gives CPR = 4L edges per revolution at the angles
 * k/CPR turns (the zero of the count is the shaft zero: the model is homed). The count is
 *   N = floor(theta_total * CPR),
 * the number of edges between the zero and the true total angle. The model sees only the
 * wrapped angle theta in [-0.5, 0.5): each update takes the cell index q = floor(theta CPR) of
 * the input and the change dq from the previous one; a change of more than half a turn of
 * cells is the input's wrap and is corrected by exactly CPR (an integer), so no count is lost
 * through the wrap. N is kept exactly as (rev, cell) = (floor(N/CPR), N mod CPR) in d[], any
 * number of revolutions (rev saturates at +-INT32_MAX, counted). Unambiguous while the shaft
 * turns less than half a turn per step: |w| < pi/h rad/s (31416 rad/s at h = 1e-4 s).
 *
 * Counter register. Hardware counts in a register of `bits` bits (2..32) that wraps modulo
 * 2^bits: d[4] holds it sign-extended, in [-2^(bits-1), 2^(bits-1)). The output `count` is that
 * register when it fits the build's exact integers (32 bits in double, 24 in float, 15 in
 * fixed: |count| < 16384); a wider register is output as its low 32/24/15 bits, sign-extended,
 * as firmware reading a wider counter through a narrower port would see. The full count stays
 * in d[] (hk_encoder_total).
 *
 * Speed (M-method). T_s is the speed sample period and must be a whole number n_s of steps h
 * (the system tells the model h at finalize, set_step; another T_s is refused there, naming
 * it). The counts accumulated over each period give
 *   w_q = (N(t_k) - N(t_k - T_s)) * 2 pi/(CPR T_s),
 * held until the next sample (zero-order hold, as firmware would). Its quantum is
 * 2 pi/(CPR T_s) rad/s and |w_q - mean true speed over the period| < 2 pi/(CPR T_s): both
 * counts are floors of the true angle, so their difference is within one count of CPR times
 * the angle travelled.
 *
 * Ports. Input theta [rad, in turns: scale HK_TURN, in [-0.5, 0.5) (a little beyond is fine:
 * the wrap of a shaft model's own update)]. Outputs theta_q [rad, turns, scale HK_TURN]: the
 * centre of the current cell, (N + 1/2)/CPR wrapped to [-0.5, 0.5), within half a count of the
 * true angle; w_q [rad/s]; count [count]: the register (above); index [1]: the index pulse,
 * latched per step: 1 when the last update found the shaft in the index cell (N mod CPR = 0,
 * the cell [0, 1/CPR) turn) or crossing it (the count passed a multiple of CPR), else 0 -- so a
 * fast shaft that skips the one-count-wide cell between two samples still gives one pulse per
 * revolution. No output feeds
 * through: all are functions of d[], decided once per step in update and frozen across the
 * integrator's stages. Until the first update (the first step) the
 * encoder reads count 0; the first update takes the absolute angle (homed encoder), with no
 * speed contribution. When theta comes from a model output, update sees the angle at the end
 * of the step; from an external input, the value held over the step.
 *
 * Parameters: CPR [count] (whole, 4..2^24), bits (whole, 2..32), T_s [s]. Fixed point: theta
 * CPR must fit (CPR <= 32734, refused naming CPR) -- the fixed build resolves 1/65536 turn,
 * so a finer encoder would only count input rounding -- and 2 pi/(CPR T_s) must be held to
 * 0.1 % (refused naming it). Float: floor(theta CPR) is exact for power-of-two CPR; for other
 * CPR an angle within one float rounding of an edge may count the edge early.
 * No continuous state; no energy. Any method and step (a sensor adds no stiffness).
 */
#ifndef HK_ENCODER_H
#define HK_ENCODER_H

#include "hk_model.h"
#include "sensors/sensor_util.h"

/* The variables, once (hk_model.h): no continuous state; input theta; outputs theta_q, w_q, count, index;
 * parameters CPR, bits, T_s (nominal: a 1024-line encoder in x4 decoding, a 16-bit timer, 1 ms speed loop); the
 * discrete states, in d[] order. */
#define HK_ENCODER_X(X)
#define HK_ENCODER_U(X) X(theta, "rad", -0.5, 0.5, 0, HK_TURN)
#define HK_ENCODER_Y(X)                                \
  X(theta_q, "rad", -0.5, 0.5, 0, HK_TURN)             \
  X(w_q, "rad/s", -1e4, 1e4, 0, 1)                     \
  X(count, "count", -2147483648.0, 2147483647.0, 0, 1) \
  X(index, "1", 0, 1, 0, 1)
#define HK_ENCODER_P(X)                \
  X(CPR, "count", 4, 16777216.0, 4096) \
  X(bits, "bit", 2, 32, 16)            \
  X(T_s, "s", 1e-7, 10, 1e-3)
#define HK_ENCODER_D(X)                                                           \
  X(valid) /* 0 until the first update, then 1 */                                 \
  X(rev)   /* floor(N/CPR): whole turns of the count */                           \
  X(cell)  /* N mod CPR, in [0, CPR) */                                           \
  X(q_in)  /* floor(theta CPR) of the last input (wrap detection) */              \
  X(reg)   /* the counter register, `bits` wide, sign-extended */                 \
  X(tick)  /* steps since the last speed sample */                                \
  X(acc)   /* counts since the last speed sample */                               \
  X(dN)    /* counts over the last complete sample period */                      \
  X(index) /* 1: the last update found the shaft in or crossing the index cell */
HK_MODEL_DECLARE(encoder, HK_ENCODER);

/** Indices of the encoder's discrete states (HK_ENCODER_D). */
enum {
  HK_ENC_VALID = HK_IX(encoder, d, valid),
  HK_ENC_REV = HK_IX(encoder, d, rev),
  HK_ENC_CELL = HK_IX(encoder, d, cell),
  HK_ENC_QIN = HK_IX(encoder, d, q_in),
  HK_ENC_REG = HK_IX(encoder, d, reg),
  HK_ENC_TICK = HK_IX(encoder, d, tick),
  HK_ENC_ACC = HK_IX(encoder, d, acc),
  HK_ENC_DN = HK_IX(encoder, d, dN),
  HK_ENC_IDX = HK_IX(encoder, d, index),
  HK_ENC_ND = HK_NV(encoder, d)
};

/** Exact integer range of the count output in this build (bits, sign included). */
#if HK_SCALAR == HK_SCALAR_FIXED
#define HK_ENC_YBITS 15
#elif HK_SCALAR == HK_SCALAR_FLOAT
#define HK_ENC_YBITS 24
#else
#define HK_ENC_YBITS 32
#endif

/** Coefficients derived at init (and set_step). */
typedef struct hk_encoder {
  hk_real cpr, k_w;   /* CPR; speed quantum 2 pi/(CPR T_s) [rad/s per count] */
  int32_t n_cpr;      /* CPR as an integer */
  int32_t n_s;        /* speed sample period in steps (1 until set_step) */
  int32_t bits, ybits; /* register width; width of the count output in this build */
  double t_s;         /* SI, for set_step */
} hk_encoder;

/** The full count N = rev CPR + cell (diagnostics and tests). */
static inline int64_t hk_encoder_total(const hk_encoder *p, const int32_t *d) {
  return (int64_t)d[HK_ENC_REV] * p->n_cpr + d[HK_ENC_CELL];
}

/** Outputs, uniform signature (hilkit compose): theta_q, w_q, count, index from d[]. */
static inline void hk_encoder_y(const hk_encoder *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)x, (void)u;
  int32_t c = d[HK_ENC_CELL];
  /* centre of the cell, wrapped by an integer decision: (c + 1/2)/CPR >= 1/2 <=> 2c + 1 >= CPR */
  int32_t cw = 2 * (int64_t)c + 1 >= p->n_cpr ? c - p->n_cpr : c;
  y[0] = hk_div(hk_add(hk_from_int(cw), HK_R(0.5)), p->cpr);
  y[1] = hk_muli(p->k_w, d[HK_ENC_DN]);
  y[2] = hk_from_int(hk_sext_bits(hk_i32_to_u32(d[HK_ENC_REG]), p->ybits));
  y[3] = d[HK_ENC_IDX] ? HK_R(1) : HK_R(0);
}

#endif
