/* act_ctl.h - the maglev test's state-feedback loop (shared by the C and the Eigen test):
 * PD on the voltage around (z_d, i_d), u = R i_d + K_p (z - z_ref) + K_d z', with the gains
 * placing the linearised closed loop (3.195) with the coil at the poles -p1, -p2, -p3
 * (p1 + p2 + p3 = R/L(z_d), the coil's own pole sum, which feedback of z and z' cannot move). */
#ifndef ACT_CTL_H
#define ACT_CTL_H

#include <math.h>

/** Maglev SI parameters and the derived design quantities. */
typedef struct act_maglev {
  double m, g, r, n, a, z0, zd, zf;
  double zb, id, ld, ki, kp, kd; /* z_d + z_0, (3.194), L(z_d), k_i of (3.195), gains */
} act_maglev;

/** Fill the derived fields from the parameters with the closed-loop poles -p1, -p2 and
 *  -(R/L - p1 - p2). Book numbers only: (3.188), (3.194), (3.195). */
static inline void act_maglev_design(act_maglev *c, double p1, double p2) {
  const double mu0 = 4e-7 * 3.14159265358979323846;
  c->zb = c->zd + c->z0;
  c->id = sqrt(2 * c->m * c->g / (c->a * c->n * c->n * mu0)) * c->zb;    /* (3.194) */
  c->ld = c->n * c->n * c->a * mu0 / c->zb;                              /* (3.188) */
  c->ki = sqrt(2 * c->a * c->n * c->n * mu0 * c->m * c->g) / c->zb;      /* (3.195) */
  double aa = 2 * c->g / c->zb, p3 = c->r / c->ld - p1 - p2;
  double c1 = p1 * p2 + p1 * p3 + p2 * p3, c0 = p1 * p2 * p3;
  /* L s^3 + R s^2 + (k_i (k_i + K_d)/m - a L) s + (k_i K_p/m - a R) */
  c->kd = (c1 + aa) * c->m * c->ld / c->ki - c->ki;
  c->kp = (c0 + aa * c->r / c->ld) * c->m * c->ld / c->ki;
}

#endif
