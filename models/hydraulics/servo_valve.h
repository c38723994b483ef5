/* servo_valve.h - spool-position stage of a servo or proportional valve: second order with
 * rate and position limits.
 *
 * Not a model of the book: it drives x_v directly (§4.2) and treats the valve dynamics as fast
 * (§4.4.1). This is the stage users of proportional and servo valves expect from the data sheet:
 * the spool follows the command u with the -90 deg natural frequency w_n and damping zeta,
 *   x'' = w_n^2 (u - x) - 2 zeta w_n x',
 * its velocity limited to |x'| <= v_max (the slew rate of the spool drive, strokes/s) and its
 * position to |x| <= x_lim (the mechanical stops). Everything in openings x = x_v/x_vmax (the
 * per-unit spool of (4.33) that valve4 takes).
 * States: x_v [1] (opening, range +-x_lim) and v_v [1/s, per-unit of w_n: v_w = x'/w_n, xscale
 * w_n]; first order in per-unit:
 *   dx/dt = w_n sat(w, r),  dw/dt = w_n (u - x - 2 zeta w),  r = v_max/w_n.
 * Input u [1] (spool command, +-1 full opening). Output x_v [1]; no feedthrough.
 * Limits (decided once per step in update, frozen across stages): update
 * clamps w to [-r, r] (no wind-up of the rate limit); a spool reaching a stop is put on it and
 * loses its outward velocity (a hard, fully inelastic stop), and while it is pushed outward
 * (u - x - 2 zeta w >= 0 at the upper stop) d[0] = +-1 holds it there (x' = w' = 0); it is
 * released at the first step whose push points inward (hyd_util.h hk_hyd_stop_hit, _hold).
 * Linear poles (no limit active): -zeta w_n +- j w_n sqrt(1 - zeta^2). Ranges: |u| <= 2, so
 * |w| <= 2/zeta and every derivative below w_n (2 + 4) in per-unit: Q15.16 holds w_n <= 5000
 * rad/s (init refuses larger, naming w_n). Recommended: RK4 or rosenbrock2 with w_n h <= 0.5.
 */
#ifndef HK_SERVO_VALVE_H
#define HK_SERVO_VALVE_H

#include "hydraulics/hyd_util.h"

/** Coefficients derived at init. */
typedef struct hk_servo_valve {
  hk_real wn;   /**< w_n [rad/s] */
  hk_real z2;   /**< 2 zeta */
  hk_real r;    /**< v_max/w_n: the rate limit of w */
  hk_real xlim; /**< x_lim */
  double wnd;   /**< w_n in double (xscale) */
} hk_servo_valve;

/* The variables, once (hk_model.h): states, inputs, outputs, parameters (SI), discrete states.
 * Nominal parameters [illustrative]: a proportional valve with a 100 Hz -90 deg frequency, zeta = 0.7,
 * a full stroke in 10 ms at the slew limit, stops at full opening. */
#define HK_SERVO_VALVE_X(X)                                                 \
  X(x_v, "1", -2, 2, 0, 1, HK_X_OTHER)                                      \
  X(v_v, "1/s", -100, 100, 0, 1, HK_X_OTHER) /* per-unit of w_n (xscale) */
#define HK_SERVO_VALVE_U(X) X(u, "1", -2, 2, 0, 1)
#define HK_SERVO_VALVE_Y(X) X(x_v, "1", -2, 2, 0, 1)
#define HK_SERVO_VALVE_P(X)                  \
  X(w_n, "rad/s", 1, 1e5, 628.3185307179586) \
  X(zeta, "1", 0.05, 5, 0.7)                 \
  X(v_max, "1/s", 1e-3, 1e7, 100)            \
  X(x_lim, "1", 0.01, 2, 1)
#define HK_SERVO_VALVE_D(X) X(stop)
HK_MODEL_DECLARE(servo_valve, HK_SERVO_VALVE);

/** Outputs (x_v), uniform signature (hilkit compose). */
static inline void hk_servo_valve_y(const hk_servo_valve *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                    hk_real *y) {
  (void)p, (void)d, (void)u;
  y[0] = x[0];
}

/** Derivatives, uniform signature (hilkit compose); u = (u); d[0] = +-1 at a stop. */
static inline void hk_servo_valve_dx(const hk_servo_valve *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                     hk_real *dx) {
  if (d[0] != 0) {
    dx[0] = HK_R(0), dx[1] = HK_R(0);
    return;
  }
  dx[0] = hk_mul(p->wn, hk_clamp(x[1], hk_neg(p->r), p->r));
  dx[1] = hk_mul(p->wn, hk_msub(hk_sub(u[0], x[0]), p->z2, x[1]));
}

#endif
