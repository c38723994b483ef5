/* hk_model.h - the model interface: a constant class descriptor plus caller-owned instances.
 *
 * A model states physics only. Its class is a constant descriptor: name, seed section, counts,
 * a metadata table for every state, input, output and parameter, which outputs feed through
 * directly from which inputs, and functions. The kernel does everything else: storage,
 * ordering, stepping, parameter validation against the metadata, faults.
 *
 * Numbers: parameters arrive in SI units as double and init turns them, once and off the
 * real-time path, into the per-unit coefficients (hk_real) that the step functions use.
 * Signals and states are per-unit: each declares its `scale`, the SI value of 1.0 (its base);
 * connected signals must share scale and unit (checked at init). A state whose natural base
 * depends on the parameters (a bristle deflection in units of F_s/sigma_0, a current in units
 * of the stall current) declares it through the optional xscale function instead; its metadata
 * range is then in those per-unit units.
 *
 * Models are time-invariant: a time-varying excitation enters as an input.
 * For compile-time composition (hilkit compose) a model's header also defines
 *   static inline void hk_<cname>_y(const hk_<cname> *p, const hk_real *x, const int32_t *d,
 *                                   const hk_real *u, hk_real *y);      (when ny > 0)
 *   static inline void hk_<cname>_dx(const hk_<cname> *p, const hk_real *x, const int32_t *d,
 *                                    const hk_real *u, hk_real *dx);    (when nx > 0)
 * with the class's outputs and derivs being thin wrappers around them.
 * Instance storage comes from the caller; its size is the compile-time constant `size`.
 * Nothing here allocates.
 */
#ifndef HK_MODEL_H
#define HK_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "hk_config.h"
#include "hk_real.h"
#include "hk_status.h"

/* ---- metadata ------------------------------------------------------------------------- */

/** What a state is, for methods that need to know (Stormer-Verlet). */
typedef enum hk_xkind {
  HK_X_OTHER = 0, /**< a first-order state */
  HK_X_POS = 1,   /**< a position whose derivative depends on velocity states only */
  HK_X_VEL = 2    /**< a velocity */
} hk_xkind;

/** Metadata of one state, input, output or parameter. */
typedef struct hk_var {
  const char *name;  /**< short name, unique within the model, e.g. "i_a" */
  const char *unit;  /**< SI unit of the base, e.g. "A" */
  double min;        /**< smallest allowed value (per-unit for signals, SI for parameters) */
  double max;        /**< largest allowed value */
  double nominal;    /**< nominal value; a state's default initial value */
  double scale;      /**< SI value of 1.0 per-unit (1 for parameters and unscaled signals) */
  hk_xkind kind;     /**< for states: position, velocity or other */
} hk_var;

/* ---- model class ---------------------------------------------------------------------- */

/** Initialise coefficients from SI parameters p[np]; refuse with a message naming the parameter. */
typedef hk_status (*hk_init_fn)(void *inst, const double *p, hk_msg *msg);
/** Initial continuous and discrete state (optional; default: state nominal values, d = 0). */
typedef void (*hk_start_fn)(const void *inst, hk_real *x, int32_t *d);
/** Outputs y[ny] from state and inputs. */
typedef void (*hk_outputs_fn)(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u,
                              hk_real *y);
/** Derivatives dx[nx] from state and inputs. */
typedef void (*hk_derivs_fn)(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u,
                             hk_real *dx);
/** Partial derivatives, dense row-major: dfdx[nx*nx], dfdu[nx*nu], dydx[ny*nx], dydu[ny*nu]. */
typedef void (*hk_partials_fn)(const void *inst, const hk_real *x, const int32_t *d, const hk_real *u,
                               hk_real *dfdx, hk_real *dfdu, hk_real *dydx, hk_real *dydu);
/** Discrete update after each accepted step: mode logic, integer states, resets of x. */
typedef void (*hk_update_fn)(const void *inst, hk_real *x, int32_t *d, const hk_real *u);
/** Projection after each step (e.g. renormalise a quaternion). */
typedef void (*hk_project_fn)(const void *inst, hk_real *x);
/** Stored energy in joules (double: diagnostics only, never on the step path). */
typedef double (*hk_energy_fn)(const void *inst, const hk_real *x, const int32_t *d);
/** SI value of 1.0 per-unit of state i when it derives from the parameters (e.g. F_s/sigma_0). */
typedef double (*hk_xscale_fn)(const void *inst, int i);
/** The system's step h [s], given once after init (and after each parameter change), for
 *  models whose update advances part of their state exactly over one step (an exponential
 *  update of a mode far too fast to integrate, a sampler counting steps). Refuse with a
 *  message when the model cannot work at this step. */
typedef hk_status (*hk_setstep_fn)(void *inst, double h, hk_msg *msg);

/** A model class: constant, shared by all instances. */
typedef struct hk_model_class {
  const char *name;           /**< e.g. "dc_motor" */
  const char *section;        /**< seed section and catalogue id, e.g. "§3.3 (E5)" */
  const char *header;         /**< its header under models/, e.g. "motors/dc_motor.h" */
  const char *cname;          /**< C stem: type hk_<cname>, inline hk_<cname>_y and hk_<cname>_dx */
  uint8_t nx, nu, ny, np, nd; /**< counts: states, inputs, outputs, parameters, discrete states */
  const hk_var *x, *u, *y, *p; /**< metadata tables (may be NULL when the count is 0) */
  const char *const *d_names;  /**< names of the discrete states (NULL when nd = 0) */
  const uint32_t *feedthrough; /**< per output, bit k set if input k feeds through; NULL: none */
  size_t size;                 /**< instance size in bytes */
  hk_init_fn init;             /**< required */
  hk_start_fn start;           /**< optional */
  hk_outputs_fn outputs;       /**< required when ny > 0 */
  hk_derivs_fn derivs;         /**< required when nx > 0 */
  hk_partials_fn partials;     /**< optional: analytic partials (else finite differences) */
  hk_update_fn update;         /**< optional */
  hk_project_fn project;       /**< optional */
  hk_energy_fn energy;         /**< optional */
  hk_xscale_fn xscale;         /**< optional: parameter-derived state bases (else x[i].scale) */
  hk_setstep_fn set_step;      /**< optional: told the step h at finalize */
} hk_model_class;

#if HK_MODEL_MAX_INPUTS > 32
#error "HK_MODEL_MAX_INPUTS: feedthrough masks are 32 bits"
#endif

/** Check p[np] against the class's parameter table: NaN, Inf, [min, max]. Names the parameter. */
hk_status hk_model_check_params(const hk_model_class *cls, const double *p, hk_msg *msg);

/** Check that a class descriptor is consistent (counts, tables, required functions). */
hk_status hk_model_check_class(const hk_model_class *cls, hk_msg *msg);

/** SI value of 1.0 per-unit of state i of an initialised instance (xscale, else x[i].scale). */
double hk_model_xscale(const hk_model_class *cls, const void *inst, int i);

/** Index of the variable called name in table t[n], or -1. */
int hk_var_find(const hk_var *t, int n, const char *name);

#endif
