/* hv_common.c - see hv_common.h. */
#include "hv_common.h"

#include <string.h>

void hv_init(const hk_model_class *cls, hv_inst *inst, const double *p) {
  double pn[HK_MAX_PARAMS];
  hk_msg msg;
  assert_true(cls->size <= sizeof inst->b);
  if (p == NULL) hk_mt_nominal(cls, pn), p = pn;
  assert_int_equal(hk_model_check_params(cls, p, &msg), HK_OK);
  if (cls->init(inst->b, p, &msg) != HK_OK) fail_msg("%s: init refused: %s", cls->name, msg.text);
}

void hv_y(const hk_model_class *cls, const hv_inst *inst, const double *u, double *y) {
  hk_real ur[HK_MODEL_MAX_INPUTS], yr[HK_MODEL_MAX_OUTPUTS];
  for (int i = 0; i < cls->nu; i++) ur[i] = hk_from_double(u[i] / cls->u[i].scale);
  cls->outputs(inst->b, NULL, NULL, ur, yr);
  for (int i = 0; i < cls->ny; i++) y[i] = hk_to_double(yr[i]) * cls->y[i].scale;
}

void hv_sweep(const hk_model_class *cls, const hv_inst *inst, void (*input)(double t, double *u, void *ctx), int n,
              double dt, hk_mt_trace *tr) {
  double u[HK_MODEL_MAX_INPUTS];
  memset(tr, 0, sizeof *tr);
  assert_true(n <= HK_MT_MAX_SAMPLES && cls->nx == 0);
  tr->ncol = cls->ny;
  hk_num_reset();
  for (int k = 0; k < n; k++) {
    tr->t[k] = k * dt;
    input(tr->t[k], u, NULL);
    hv_y(cls, inst, u, tr->v[k]);
  }
  tr->n = n;
  tr->saturations = hk_num_counters.saturations;
  tr->div_by_zero = hk_num_counters.div_by_zero;
  tr->domain = hk_num_counters.domain;
}

void hv_partials_at(const hk_model_class *cls, const hv_inst *inst, const double *pts, int npts) {
  hk_real none[1] = {HK_R(0)}, u[HK_MODEL_MAX_INPUTS];
  for (int k = 0; k < npts; k++) {
    for (int i = 0; i < cls->nu; i++) u[i] = hk_from_double(pts[k * cls->nu + i]);
    hk_mt_check_partials(cls, inst->b, none, NULL, u, 1e-6);
  }
}
