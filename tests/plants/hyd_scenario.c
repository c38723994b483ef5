/* hyd_scenario.c - the hydraulic plants' scenarios (see hyd_scenario.h). */
#include "hyd_scenario.h"

#include <math.h>

#include "plants/plants.h"

/* valve_motor: start from rest through stiction, run, reverse through zero speed, close the
 * valve (the motor stops on its friction and the locked chambers ring at w_h = 400 rad/s),
 * open fully */
static double u_motor(double t) {
  if (t < 0.02) return 0;
  if (t < 0.3) return 0.5;
  if (t < 0.6) return -0.3;
  if (t < 0.9) return 0;
  return 1.0;
}
static const char *const cols_motor[] = {"p1", "p2", "w", "T_f", "x_v"};
const hs_case hs_valve_motor = {&hk_plant_valve_motor, cols_motor, 5, 1.2, u_motor, 0, 1e4};

/* cylinder_balance: hold, lift slowly (a small flow through the check path: its drop inside the
 * laminar band of (4.13), the stiff node), lift fast, hold (the check path closes), lower through
 * the balance valve (it cracks once the pilot pressure is up), hold again */
static double u_cyl(double t) {
  if (t < 0.02) return 0;
  if (t < 0.3) return 0.05;
  if (t < 0.5) return 0.5;
  if (t < 0.7) return 0;
  if (t < 1.0) return -0.5;
  return 0;
}
static const char *const cols_cyl[] = {"x", "v", "p1", "p2", "p_a", "x_bv"};
const hs_case hs_cylinder_balance = {&hk_plant_cylinder_balance, cols_cyl, 6, 1.2, u_cyl, 4, 1e4};

int hs_run(const hs_case *c, hk_system *s, hk_method m, double h, hs_trace *tr) {
  tr->ok = 0, tr->t_fail = 0, tr->nc = c->nc, tr->ns = 0, tr->guard_trips = 0, tr->saturations = 0;
  tr->alt_max = 0;
  double w_prev = 0, dw_prev = 0; /* the watched column and its increment at the last step */
  long alt = 0;
  hk_sys_clear(s);
  if (hk_plant_setup(c->plant, s, m, h, NULL, HK_GUARD_STOP) != HK_OK) return 0; /* defaults applied */
  int in = hk_sys_find_input(s, "u"), oi[HS_NC_MAX];
  for (int k = 0; k < c->nc; k++) oi[k] = hk_sys_find_output(s, c->cols[k]);
  long every = lround(HS_DT / h), n = lround(c->t_end / h);
  hk_num_reset();
  for (long k = 0; k <= n; k++) {
    double t = (double)k * h;
    if (k % every == 0) {
      /* the grid time j HS_DT, the same double for every step size */
      hk_sys_set_input(s, in, hk_from_double(c->u((double)(k / every) * HS_DT)));
      hk_sys_update_outputs(s);
      int j = (int)(k / every);
      if (j >= HS_NS_MAX) break;
      for (int q = 0; q < c->nc; q++) {
        double y = hk_sys_get_output_si(s, oi[q]);
        if (!isfinite(y)) {
          tr->t_fail = t;
          return 0;
        }
        tr->y[j][q] = y;
      }
      tr->ns = j + 1;
    }
    if (k < n && hk_sys_step(s) != HK_OK) {
      tr->t_fail = t;
      tr->guard_trips = s->st.guard_trips;
      return 0;
    }
    hk_sys_update_outputs(s);
    double w = hk_sys_get_output_si(s, oi[c->chat]);
    double dw = w - w_prev;
    alt = (k > 0 && fabs(dw) > c->chat_thr && dw * dw_prev < 0) ? alt + 1 : 0;
    if (alt > tr->alt_max) tr->alt_max = alt;
    w_prev = w, dw_prev = dw;
  }
  tr->guard_trips = s->st.guard_trips;
  tr->saturations = hk_num_counters.saturations;
  tr->ok = 1;
  return 1;
}

double hs_err(const hs_trace *a, const hs_trace *ref, int *col) {
  if (!a->ok || a->ns != ref->ns) return 1e300;
  double worst = 0;
  for (int q = 0; q < ref->nc; q++) {
    double fs = 0, e = 0;
    for (int j = 0; j < ref->ns; j++) fs = fmax(fs, fabs(ref->y[j][q]));
    for (int j = 0; j < ref->ns; j++) e = fmax(e, fabs(a->y[j][q] - ref->y[j][q]));
    if (fs > 0 && e / fs > worst) {
      worst = e / fs;
      if (col) *col = q;
    }
  }
  return worst;
}
