/* sens_common.h - what the sensor and drive tests share: small test-local plant models (the
 * sensors have no continuous state and a system needs one) and a runner that records a
 * stateless model's outputs into an hk_mt_trace for hk_mt_check_builds.
 *
 * Test-local classes (not in the model library):
 *   sens_clock_class  one state t [s], dt/dt = 1: only so that a system can be finalized;
 *   sens_shaft_class  the angle of a shaft driven by a speed: state theta [rad, turns, scale
 *                     HK_TURN] with d(theta)/dt = w/(2 pi), wrapped in update (hk_wrap_turns,
 *                     whole turns in d[0]); input w [rad/s]; output theta (turns);
 *   sens_rl_class     an armature-like R-L load: L di/dt = u - R i, state i [A], input u [V],
 *                     output i [A]; parameters R = 1 ohm, L = 1e-3 H.
 */
#ifndef SENS_COMMON_H
#define SENS_COMMON_H

#include "hk_mtest.h"

/** pi (C11 has no M_PI). */
#define SENS_PI 3.14159265358979323846

extern const hk_model_class sens_clock_class;
extern const hk_model_class sens_shaft_class;
extern const hk_model_class sens_rl_class;

/** A run of the model under test, instance "m", in a system with other models. */
typedef struct sens_scn {
  const hk_model_class *cls; /**< the model under test */
  const double *p;           /**< its SI parameters; NULL: nominal */
  /** add further models and connections (m is added already); NULL: a clock only */
  hk_status (*extra)(hk_system *s, void *ctx);
  /** per-unit values of the external inputs (index = creation order: the extra's first, then
   *  every input of m left unconnected, named as the input) at step k, time t; NULL: hold */
  void (*input)(int k, double t, double *u, void *ctx);
  void *ctx;
  hk_method method; /**< default (0): euler */
  double h;
  int nsteps, every;
  const double *fs;            /**< full scale per output (SI); NULL: from the reference */
  double tol_float, tol_fixed; /**< 0: the harness defaults */
} sens_scn;

/** The system of the last sens_setup / sens_run. */
extern hk_system sens_sys;

/** Build and finalize sens_sys for sc; returns the status (the message in sens_sys.msg). */
hk_status sens_try_setup(const sens_scn *sc);
/** As sens_try_setup, failing the test on a refusal. */
void sens_setup(const sens_scn *sc);
/** Set the external inputs for step k (from sc->input). */
void sens_inputs(const sens_scn *sc, int k);
/** Run sc, recording m's outputs (SI) into tr as the harness does (ncol = ny). */
void sens_run(const sens_scn *sc, hk_mt_trace *tr);
/** hk_mt_check_builds on a sens_run trace. */
void sens_check_builds(const sens_scn *sc, const hk_mt_trace *tr, const char *id, const double *ref);

/** Analytic partials of a stateless model, initialised with p (NULL: nominal), at (d, u)
 *  against central differences (hk_mt_check_partials; double build). */
void sens_check_partials(const hk_model_class *cls, const double *p, const int32_t *d, const hk_real *u, double tol);

/** Discrete states of m in sens_sys. */
int32_t *sens_d(void);
/** Output i of m in sens_sys, per-unit. */
hk_real sens_y(int i);

#endif
