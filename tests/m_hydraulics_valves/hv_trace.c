/* hv_trace.c - the trace-based checks of hv_common.h, apart so that a test that keeps its own
 * trace does not link a second one (static data on the small targets). */
#include "hv_common.h"

static hk_mt_trace tr_common;

void hv_check_builds(const hk_model_class *cls, const hv_inst *inst, void (*input)(double t, double *u, void *ctx),
                     const char *id, const double *ref) {
  hv_sweep(cls, inst, input, 201, 0.01, &tr_common);
  hk_mt_scenario sc = {.cls = cls};
  hk_mt_check_builds(&sc, &tr_common, id, ref);
}

void hv_expect_clamped(const hk_model_class *cls, const hv_inst *inst, void (*input)(double t, double *u, void *ctx)) {
  hv_sweep(cls, inst, input, 10, 0.1, &tr_common);
  for (int k = 0; k < tr_common.n; k++) assert_true(tr_common.v[k][0] > 0.5 * 32767 * cls->y[0].scale);
#if HK_SCALAR == HK_SCALAR_FIXED
  assert_true(tr_common.saturations > 0);
#endif
}
