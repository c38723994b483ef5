/* bl_mt.c - see bl_mt.h. */
#include "bl_mt.h"

#include <math.h>

static void read_state(const hk_mt_scenario *sc, bl_sample *s) {
  const hk_system *sys = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  s->t = hk_sys_time(sys);
  for (int i = 0; i < c->ny; i++)
    s->y[i] = hk_sys_get_output_si(sys, i);
  for (int i = 0; i < c->nx; i++)
    s->x[i] = hk_to_double(hk_sys_state(sys, i)) * hk_model_xscale(c, sys->m[0].data, i);
}

static void set_inputs(const hk_mt_scenario *sc, bl_sample *s) {
  hk_system *sys = &hk_mt_sys;
  const hk_model_class *c = sc->cls;
  for (int i = 0; i < c->nu; i++) s->u[i] = c->u[i].nominal * c->u[i].scale;
  if (sc->input) sc->input(s->t, s->u, sc->ctx);
  for (int i = 0; i < c->nu; i++)
    hk_sys_set_input(sys, i, hk_from_double(s->u[i] / sys->sig_scale[sys->ext_in_sig[i]]));
}

void bl_begin(const hk_mt_scenario *sc, bl_sample *s) {
  hk_mt_setup(sc);
  hk_num_reset();
  s->t = hk_sys_time(&hk_mt_sys);
  set_inputs(sc, s);
  if (hk_sys_step1(&hk_mt_sys) != HK_OK) fail_msg("%s: step1 refused", sc->cls->name);
  read_state(sc, s);
}

void bl_step(const hk_mt_scenario *sc, bl_sample *s) {
  hk_system *sys = &hk_mt_sys;
  hk_status st = hk_sys_step2(sys);
  if (st != HK_OK) fail_msg("%s: step refused at t = %g (%d): %s", sc->cls->name, s->t, (int)st, sys->msg.text);
  hk_sys_update_outputs(sys); /* outputs at the new state with the inputs just held */
  read_state(sc, s);
  set_inputs(sc, s);
  if (hk_sys_step1(sys) != HK_OK) fail_msg("%s: step1 refused", sc->cls->name);
}

double bl_energy_residual(const hk_mt_scenario *sc, bl_power_fn pw, void *ctx) {
  bl_sample s;
  bl_begin(sc, &s);
  double e0 = hk_sys_energy(&hk_mt_sys), work = 0, worst = 0;
  for (int k = 0; k < sc->nsteps; k++) {
    double p0 = pw(&s, ctx);
    double held[HK_MODEL_MAX_INPUTS];
    for (int i = 0; i < sc->cls->nu; i++) held[i] = s.u[i];
    bl_step(sc, &s);
    /* the end-of-step power uses the inputs held over this step */
    bl_sample end = s;
    for (int i = 0; i < sc->cls->nu; i++) end.u[i] = held[i];
    work += 0.5 * sc->h * (p0 + pw(&end, ctx));
    double r = fabs(hk_sys_energy(&hk_mt_sys) - e0 - work);
    if (r > worst) worst = r;
  }
  return worst;
}
