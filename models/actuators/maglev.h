/* maglev.h - magnetic levitation of an iron ball under an electromagnet, voltage input.
 *
 * Book §3.7.9, eqs (3.188)-(3.195):
 *   L(z) = mu_0 A N^2/(z + z_0) (3.188),  F = -(mu_0 A N^2/2) i^2/(z + z_0)^2 (3.189),
 *   m z'' = F + m g (3.191),  L(z) di/dt = -R i + mu_0 A N^2 z' i/(z + z_0)^2 + u (3.192),
 * z the airgap, positive downward; F < 0 pulls the ball up. mu_0 = 4 pi 1e-7 H/m.
 * Per-unit (for the fixed-point build), with the design gap z_d; zp, vp, ip are the
 * per-unit states:
 *   z = z_b zp, z_b = z_d + z_0;  i = i_d ip, i_d = sqrt(2 m g/(A N^2 mu_0)) (z_d + z_0) (3.194);
 *   z' = v_b vp, v_b = sqrt(g z_b);  w_b = sqrt(g/z_b);  s = zp + z_0/z_b;  L_d = L(z_d):
 *   d(zp)/dt = w_b vp,   d(vp)/dt = w_b (1 - q^2),   q = ip/s,
 *   d(ip)/dt = s (u/(L_d i_d) - (R/L_d) ip) + w_b vp q,
 * so the force is -m g q^2 with O(1) factors and the equilibrium is zp = z_d/z_b, ip = 1.
 * Ranges: zp in [0, z_f/z_b], |vp| <= 1e3, |ip| <= 1e3 (|ip| <~ 5 in the nominal envelope).
 * States zp [base z_b m], vp [base v_b m/s], ip [base i_d A]; input u [V];
 * outputs z [m], i [A], F [N] (the magnetic force on the ball, negative upward).
 * Stops (not in the book): the magnet face z = 0 and a floor z = z_f (a
 * parameter). A ball reaching a stop stays there with zero velocity (a perfectly plastic impact,
 * reset in update, d[0] = -1 on the magnet, +1 on the floor) until the net force pulls it away
 * (decided in update once per step, so the mode is frozen across stages).
 * Energy W = L(z) i^2/2 + m (z')^2/2 - m g z, dW/dt = u i - R i^2 exactly away from the stops.
 * Hazards: open-loop unstable (+sqrt(2 g/(z_d + z_0))): test short or close a loop; the electrical
 * pole R/L(z) varies with z; the force grows as (z_b/z_0)^2 at the magnet, so init refuses a
 * z_0 too small for the build ("(z_d+z_0)/z_0"). RK4 or rosenbrock2, h <~ 0.2 L(z)/R.
 */
#ifndef HK_MAGLEV_H
#define HK_MAGLEV_H

#include "actuators/act_util.h"
#include "hk_model.h"

/** Coefficients derived at init. */
typedef struct hk_maglev {
  hk_real wb;     /* sqrt(g/z_b) [1/s] */
  hk_real z0s;    /* z_0/z_b */
  hk_real zfs;    /* z_f/z_b */
  hk_real inv_li; /* 1/(L_d i_d) [1/(V s)] */
  hk_real r_l;    /* R/L_d [1/s] */
  hk_pu_gain z_out, i_out, f_out;
  double zb, vb, id, zd, z0, mu_an2, m, g; /* SI */
} hk_maglev;

/* The variables, once (hk_model.h). Nominal parameters: a 50 g ball, 12.5 mm pole radius (A = 4.909e-4 m^2),
 * N = 1273 turns, R = 10 ohm, z_0 = z_d = 5 mm: L(z_d) = 0.1 H, i_d = 0.313 A, unstable pole sqrt(2 g/0.01) = 44.3 1/s.
 * d[0]: the stop the ball rests on (-1 magnet, 0 free, +1 floor). */
#define HK_MAGLEV_X(X)                                                                     \
  X(z, "m", -0.5, 1e3, 0.5, 1, HK_X_POS)     /* per-unit, base z_b = z_d + z_0 (xscale) */ \
  X(zdot, "m/s", -1e3, 1e3, 0, 1, HK_X_VEL)  /* per-unit, base v_b = sqrt(g z_b) */        \
  X(i, "A", -1e3, 1e3, 1, 1, HK_X_OTHER)     /* per-unit, base i_d (3.194) */
#define HK_MAGLEV_U(X) X(u, "V", -1e4, 1e4, 0, 1)
#define HK_MAGLEV_Y(X)       \
  X(z, "m", -1e3, 1e3, 0, 1) \
  X(i, "A", -1e4, 1e4, 0, 1) \
  X(F, "N", -1e4, 1e4, 0, 1)
#define HK_MAGLEV_P(X)             \
  X(m, "kg", 1e-6, 1e3, 0.05)      \
  X(g, "m/s^2", 1e-3, 1e3, 9.81)   \
  X(R, "ohm", 1e-6, 1e6, 10)       \
  X(N, "-", 1, 1e7, 1273)          \
  X(A, "m^2", 1e-9, 10, 4.9087e-4) \
  X(z_0, "m", 1e-7, 10, 5e-3)      \
  X(z_d, "m", 1e-7, 10, 5e-3)      \
  X(z_f, "m", 1e-7, 100, 0.02)
#define HK_MAGLEV_D(X) X(stop)
HK_MODEL_DECLARE(maglev, HK_MAGLEV);

/** q = ip/s: the per-unit current over the per-unit gap length. */
static inline hk_real hk_maglev_q(const hk_maglev *p, const hk_real *x) {
  return hk_div(x[2], hk_add(x[0], p->z0s));
}
/** Per-unit acceleration w_b (1 - q^2) of the free ball. */
static inline hk_real hk_maglev_acc(const hk_maglev *p, const hk_real *x) {
  hk_real q = hk_maglev_q(p, x);
  return hk_mul(p->wb, hk_msub(HK_R(1), q, q));
}

/** Outputs, uniform signature (hilkit compose). */
static inline void hk_maglev_y(const hk_maglev *p, const hk_real *x, const int32_t *d, const hk_real *u,
                               hk_real *y) {
  (void)d, (void)u;
  hk_real q = hk_maglev_q(p, x);
  y[0] = hk_pu_gain_apply(p->z_out, x[0]);
  y[1] = hk_pu_gain_apply(p->i_out, x[2]);
  y[2] = hk_neg(hk_pu_gain_apply(p->f_out, hk_mul(q, q)));
}
/** Derivatives, uniform signature (hilkit compose). u = (u). */
static inline void hk_maglev_dx(const hk_maglev *p, const hk_real *x, const int32_t *d, const hk_real *u,
                                hk_real *dx) {
  hk_real s = hk_add(x[0], p->z0s), q = hk_div(x[2], s);
  if (d[0] == 0) {
    dx[0] = hk_mul(p->wb, x[1]);
    dx[1] = hk_mul(p->wb, hk_msub(HK_R(1), q, q));
  } else {
    dx[0] = HK_R(0); /* resting on a stop */
    dx[1] = HK_R(0);
  }
  hk_real drive = hk_msub(hk_mul(p->inv_li, u[0]), p->r_l, x[2]);
  dx[2] = hk_madd(hk_mul(s, drive), hk_mul(p->wb, x[1]), q);
}

#endif
