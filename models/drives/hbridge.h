/* hbridge.h - PWM H-bridge (full bridge) in averaged form: duty command in, armature voltage out.
 *
 * Not a model of the book: the drive of the motor test bench, feeding u_a of the DC motor
 * (dc_motor, the book's §3.3, (3.27)-(3.31)). It is the *averaged* model: every quantity is the
 * mean over one PWM period, there is no ripple and no switching. That is what averaged-voltage
 * HIL needs (a step resolving the electrical time constant T_a = L_a/R_a (3.49)); PWM-level HIL
 * needs h far below the PWM period and a switched model instead.
 *
 *   d_sat = clamp(d, -1, 1)                           the command saturates at +-1,
 *   d_eff = d_sat - 2 D_t s,  D_t = t_dead/T_pwm      dead time (both legs switch each period),
 *   u_a   = d_eff U_dc - 2 R_on i_a                   two conducting switches in the path,
 *   i_dc  = d_eff i_a                                 the mean DC-link current.
 * During a leg's dead time the current commutates to a diode that ties the leg to the rail
 * against the current, so each leg loses t_dead/T_pwm of its duty in the direction of the
 * current: s = sgn(i_a). That is a displacement of the operating point, not a loss: with ideal
 * switches U_dc i_dc = u_a i_a + 2 R_on i_a^2 exactly (the power balance the tests check).
 * Near |d| = 1 a real bridge stops switching and its dead-time error vanishes; the model keeps
 * it (conservative).
 *
 * The sign is a discontinuity: with i_0 = 0 it is decided in update
 * from i_a at the end of each step, kept in d[1] (-1, 0, +1; 0 until the first update) and
 * frozen across the integrator's stages; a current crossing zero then chatters by one step at
 * most, with an amplitude of 2 D_t U_dc (real dead-time distortion, made deterministic). With
 * i_0 > 0, s = clamp(i_a/i_0, -1, 1): continuous (near zero the current reverses within the
 * period), evaluated at every stage, no chatter. Steps whose command was beyond +-1 are counted
 * in d[0] (saturates at INT32_MAX).
 *
 * Inputs d [1] (duty command, meaningful in [-1, 1]), i_a [A] (the armature current, for the
 * drop and the sign). Outputs u_a [V], i_dc [A]; both feed through from both inputs (connect
 * i_a from a model whose current is a state, e.g. the DC motor: no algebraic loop).
 * Parameters U_dc [V] (1e-3..1e4, nominal 24), R_on [ohm] per switch (0..100, nominal 0.01),
 * D_t = t_dead/T_pwm (0..0.25, nominal 0.01: 500 ns at 20 kHz), i_0 [A] (0..1e4, nominal 0).
 * Fixed point: |u_a| and the coefficients U_dc, 2 R_on, 1/i_0 must stay within +-32767 (init
 * refuses a coefficient that does not fit, naming it). No state, no energy; any method.
 */
#ifndef HK_HBRIDGE_H
#define HK_HBRIDGE_H

#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_hbridge {
  hk_real udc, r2, dt2, inv_i0; /* U_dc, 2 R_on, 2 D_t, 1/i_0 (0 when i_0 = 0) */
  int zone;                     /* i_0 > 0: continuous sign */
} hk_hbridge;

/* The variables, once (hk_model.h): no state; inputs, outputs, parameters, discrete states. */
#define HK_HBRIDGE_X(X)
#define HK_HBRIDGE_U(X)             \
  X(d, "1", -1, 1, 0, 1)            \
  X(i_a, "A", -1e4, 1e4, 0, 1)
#define HK_HBRIDGE_Y(X)             \
  X(u_a, "V", -1e4, 1e4, 0, 1)      \
  X(i_dc, "A", -1e4, 1e4, 0, 1)
#define HK_HBRIDGE_P(X)             \
  X(U_dc, "V", 1e-3, 1e4, 24)       \
  X(R_on, "ohm", 0, 100, 0.01)      \
  X(D_t, "1", 0, 0.25, 0.01)        \
  X(i_0, "A", 0, 1e4, 0)
#define HK_HBRIDGE_D(X) X(n_sat) X(sgn_i)
HK_MODEL_DECLARE(hbridge, HK_HBRIDGE);

/** The dead-time sign s: clamp(i_a/i_0, -1, 1), or the sign frozen in d[1]. */
static inline hk_real hk_hbridge_sign(const hk_hbridge *p, const int32_t *d, hk_real i_a) {
  return p->zone ? hk_clamp(hk_mul(i_a, p->inv_i0), HK_R(-1), HK_R(1)) : hk_from_int(d[1]);
}

/** Outputs, uniform signature (hilkit compose): u = (d, i_a), y = (u_a, i_dc). */
static inline void hk_hbridge_y(const hk_hbridge *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)x;
  hk_real de = hk_msub(hk_clamp(u[0], HK_R(-1), HK_R(1)), p->dt2, hk_hbridge_sign(p, d, u[1]));
  y[0] = hk_msub(hk_mul(p->udc, de), p->r2, u[1]);
  y[1] = hk_mul(de, u[1]);
}

#endif
