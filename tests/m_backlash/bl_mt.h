/* bl_mt.h - test helpers shared by tests/m_backlash and tests/m_actuators: stepping one model
 * by hand (SI state, outputs and inputs at every step) and the discrete energy balance. */
#ifndef BL_MT_H
#define BL_MT_H

#include <stdio.h>

#include "hk_mtest.h"

/** pi (c11 has no M_PI). */
#define BL_PI 3.14159265358979323846

/** SI values at one step of a hand-stepped scenario (inputs held over the coming step). */
typedef struct bl_sample {
  double t;
  double u[HK_MODEL_MAX_INPUTS];
  double y[HK_MODEL_MAX_OUTPUTS];
  double x[HK_MODEL_MAX_STATES];
} bl_sample;

/** Set up sc in hk_mt_sys (hk_mt_setup) and fill s at step 0 (inputs from sc->input at t0). */
void bl_begin(const hk_mt_scenario *sc, bl_sample *s);
/** Take one step with the held inputs and fill s at the new state (outputs recomputed with the
 *  held inputs, then inputs read for the next step). Fails the test on a refused step. */
void bl_step(const hk_mt_scenario *sc, bl_sample *s);

/** Net power into the storage [W] at one sample: input work rate minus dissipation. */
typedef double (*bl_power_fn)(const bl_sample *s, void *ctx);

/** Run sc and return the largest |E(t) - E(0) - int_0^t P dt| over the run [J], with P from pw
 *  integrated by the trapezoidal rule on the held (zero-order-hold) inputs. */
double bl_energy_residual(const hk_mt_scenario *sc, bl_power_fn pw, void *ctx);

#endif
