/* hk_mtest.h - the model test harness: one model alone, driven through a system.
 *
 * Every model test in every scalar build uses the same few steps:
 *   1. hk_mt_run: build a one-model system (every input an external input of the same name,
 *      every output an external output), drive the inputs with a function of time (sampled at
 *      each step start, zero-order hold), step, and record outputs then states in SI units.
 *   2. hk_mt_check_builds: compare the trace with the double build's committed reference
 *      (tests/<dir>/ref/<id>.h). In the double build the reference must still match to 1e-9 of
 *      full scale (so it cannot go stale); float must stay within 1e-4 and fixed within 2e-3 of
 *      full scale (per column: the scenario's fs, else the column's largest |value| in the
 *      reference), with zero saturations. Regenerate the references with
 *        HK_MT_REGEN=tests/<dir>/ref ./test_x          (double build)
 *   3. hk_mt_check_params: every parameter refused when NaN, Inf, below its min and above its
 *      max, with a message that names it; hk_mt_expect_refusal for model-specific rules.
 *   4. hk_mt_check_partials: analytic partials against central differences (double build).
 * The harness allocates nothing; traces are caller storage.
 */
#ifndef HK_MTEST_H
#define HK_MTEST_H

#include <stdint.h>

#include "hk_model.h"
#include "hk_system.h"
#include "hk_test.h"

/** Samples a trace can hold. */
#define HK_MT_MAX_SAMPLES 201
/** Columns a trace can hold: outputs then states. */
#define HK_MT_MAX_COLS (HK_MODEL_MAX_OUTPUTS + HK_MODEL_MAX_STATES)

/** A scenario: one model, its parameters, initial state, inputs and method. */
typedef struct hk_mt_scenario {
  const hk_model_class *cls;
  const double *p;                                   /**< SI parameters; NULL: nominal */
  const double *x0;                                  /**< SI initial states (nx); NULL: start/nominal */
  void (*input)(double t, double *u, void *ctx);     /**< SI inputs at t (nu); NULL: nominal */
  void *ctx;                                         /**< passed to input */
  hk_method method;                                  /**< integration method */
  double h;                                          /**< step [s] */
  int nsteps;                                        /**< steps to take */
  int every;                                         /**< record every this many steps (and t0) */
  const double *fs;                                  /**< full scale per column (SI); NULL: from ref */
  double tol_float, tol_fixed;                       /**< relative to full scale; 0: 1e-4, 2e-3 */
} hk_mt_scenario;

/** A recorded run. */
typedef struct hk_mt_trace {
  int n, ncol;                               /**< samples, columns (ny + nx) */
  double t[HK_MT_MAX_SAMPLES];               /**< sample times */
  double v[HK_MT_MAX_SAMPLES][HK_MT_MAX_COLS]; /**< outputs then states, SI */
  uint32_t saturations, div_by_zero, domain; /**< numeric counters over the run */
  uint32_t guard_trips;                      /**< guard events over the run */
} hk_mt_trace;

/** The system the harness ran last (inspect states, status, energy after hk_mt_run). */
extern hk_system hk_mt_sys;

/** Set up hk_mt_sys for the scenario (finalized, not stepped); asserts success. */
void hk_mt_setup(const hk_mt_scenario *sc);

/** Run the scenario into tr (asserts setup succeeds and the guard never trips). */
void hk_mt_run(const hk_mt_scenario *sc, hk_mt_trace *tr);

/** Compare tr with the committed double reference ref (a flat array: n, ncol, then per
 *  sample t and the columns) as described above; id names the scenario in messages and in
 *  the regenerated file. Prints the largest error per column in units of full scale. */
void hk_mt_check_builds(const hk_mt_scenario *sc, const hk_mt_trace *tr, const char *id, const double *ref);

/** Every parameter of cls refused at NaN, +Inf, below min and above max, naming it. */
void hk_mt_check_params(const hk_model_class *cls);

/** p (SI, np values) must be refused by hk_sys_add with a message containing `name`. */
void hk_mt_expect_refusal(const hk_model_class *cls, const double *p, const char *name);

/** Analytic partials at (x, d, u) (per-unit) against central differences, relative tol. */
void hk_mt_check_partials(const hk_model_class *cls, const void *inst, const hk_real *x, const int32_t *d,
                          const hk_real *u, double tol);

/** Fill p[np] with the nominal parameters of cls. */
void hk_mt_nominal(const hk_model_class *cls, double *p);

/** Column of trace for output called name, or state called name (outputs first); -1 if none. */
int hk_mt_col(const hk_model_class *cls, const char *name);

#endif
