/* hk_classcheck.c - the class self-checks (see hk_classcheck.h). */
#include "hk_classcheck.h"

#include <math.h>
#include <string.h>

/* ---- tables ------------------------------------------------------------------------------ */

static int check_kind(const hk_model_class *c, const char *k, const hk_var *t, int n, int range_nominal,
                      hk_msg *msg) {
  if (n > 0 && t == NULL) return hk_msgf(msg, "%s: %d %s but no table", c->name, n, k), 1;
  if (t == NULL) return 0;
  for (int i = 0; i < n; i++) {
    const hk_var *v = &t[i];
    if (v->name == NULL || v->unit == NULL)
      return hk_msgf(msg, "%s: %s count %d but entry %d has no name or unit (the table is shorter)", c->name, k,
                     n, i), 1;
    for (int j = 0; j < i; j++)
      if (strcmp(t[j].name, v->name) == 0)
        return hk_msgf(msg, "%s: %s %s named twice", c->name, k, v->name), 1;
    if (!(v->min <= v->max) || !(v->scale != 0) || isnan(v->nominal))
      return hk_msgf(msg, "%s: %s %s: min %g, max %g, scale %g", c->name, k, v->name, v->min, v->max, v->scale), 1;
    if (range_nominal && !(v->nominal >= v->min && v->nominal <= v->max))
      return hk_msgf(msg, "%s: %s %s: nominal %g outside [%g, %g]", c->name, k, v->name, v->nominal, v->min,
                     v->max), 1;
  }
  /* the end marker of HK_MODEL_TABLES right after the n entries: the count is the table's length */
  if (t[n].name != NULL)
    return hk_msgf(msg, "%s: %s count %d but the table goes on with %s (the count is short)", c->name, k, n,
                   t[n].name), 1;
  return 0;
}

int hk_cc_tables(const hk_model_class *c, hk_msg *msg) {
  if (hk_model_check_class(c, msg) != HK_OK) return 1;
  if (check_kind(c, "states", c->x, c->nx, 1, msg) || check_kind(c, "inputs", c->u, c->nu, 0, msg) ||
      check_kind(c, "outputs", c->y, c->ny, 0, msg) || check_kind(c, "parameters", c->p, c->np, 1, msg))
    return 1;
  if (c->nd > 0 && c->d_names == NULL) return hk_msgf(msg, "%s: %d discrete states, no names", c->name, c->nd), 1;
  if (c->d_names) {
    for (int i = 0; i < c->nd; i++)
      if (c->d_names[i] == NULL) return hk_msgf(msg, "%s: discrete state %d has no name", c->name, i), 1;
    if (c->d_names[c->nd] != NULL)
      return hk_msgf(msg, "%s: nd %d but the names go on with %s", c->name, c->nd, c->d_names[c->nd]), 1;
  }
  if (c->feedthrough)
    for (int i = 0; i < c->ny; i++)
      if (c->nu < 32 && (c->feedthrough[i] >> c->nu) != 0)
        return hk_msgf(msg, "%s: output %s feeds through from an input beyond its %d", c->name, c->y[i].name, c->nu),
               1;
  /* cname may be NULL: the class then has no inline functions for hilkit compose */
  if (!(c->name && c->header && c->section && c->size > 0))
    return hk_msgf(msg, "%s: name, header, section and size are all required", c->name ? c->name : "?"), 1;
  /* the section cites the book, never an internal catalogue's item numbers ("(E5)", "(H3)") */
  const char *s = c->section;
  if (strstr(s, "catalogue") || strstr(s, "ch6-13"))
    return hk_msgf(msg, "%s: section \"%s\" cites a catalogue, not the book", c->name, s), 1;
  for (; *s; s++)
    if (s[0] == '(' && (s[1] == 'E' || s[1] == 'H' || s[1] == 'F') && s[2] >= '0' && s[2] <= '9')
      return hk_msgf(msg, "%s: section \"%s\" cites a catalogue item number", c->name, c->section), 1;
  return 0;
}

/* ---- parameters ------------------------------------------------------------------------ */

int hk_cc_params(const hk_model_class *c, hk_msg *msg) {
  double p[HK_MAX_PARAMS];
  hk_msg m;
  for (int i = 0; i < c->np; i++) p[i] = c->p[i].nominal;
  if (hk_model_check_params(c, p, &m) != HK_OK)
    return hk_msgf(msg, "%s: nominal parameters refused: %s", c->name, m.text), 1;
  for (int i = 0; i < c->np; i++) {
    const hk_var *v = &c->p[i];
    double ends[2] = {nextafter(v->min, -INFINITY), nextafter(v->max, INFINITY)};
    for (int e = 0; e < 2; e++) {
      if (isinf(ends[e])) continue;
      p[i] = ends[e];
      m.text[0] = 0;
      hk_status st = hk_model_check_params(c, p, &m);
      p[i] = v->nominal;
      if (st == HK_OK)
        return hk_msgf(msg, "%s: %s = %.17g (just %s its range) accepted", c->name, v->name, ends[e],
                       e ? "above" : "below"),
               1;
      if (strstr(m.text, v->name) == NULL)
        return hk_msgf(msg, "%s: %s refused without naming it: %s", c->name, v->name, m.text), 1;
    }
  }
  return 0;
}

/* ---- an operating point -------------------------------------------------------------- */

hk_status hk_cc_point_init(hk_cc_point *pt, const hk_model_class *c, void *inst, double h, hk_msg *msg) {
  double p[HK_MAX_PARAMS];
  memset(pt, 0, sizeof *pt);
  pt->cls = c, pt->inst = inst;
  memset(inst, 0, HK_MAX_INST_BYTES);
  for (int i = 0; i < c->np; i++) p[i] = c->p[i].nominal;
  hk_status st = c->init(inst, p, msg);
  if (st == HK_OK && c->set_step) st = c->set_step(inst, h, msg);
  if (st != HK_OK) return st;
  for (int i = 0; i < c->nx; i++) pt->x[i] = hk_from_double(c->x[i].nominal);
  for (int i = 0; i < c->nu; i++) pt->u[i] = hk_from_double(c->u[i].nominal);
  if (c->start) c->start(inst, pt->x, pt->d);
  return HK_OK;
}

/* ---- feedthrough ------------------------------------------------------------------------ */

int hk_cc_feedthrough(const hk_cc_point *pt, hk_msg *msg) {
  const hk_model_class *c = pt->cls;
  hk_real u[HK_MODEL_MAX_INPUTS], y0[HK_MODEL_MAX_OUTPUTS], y1[HK_MODEL_MAX_OUTPUTS];
  int32_t d[HK_MODEL_MAX_STATES];
  if (c->ny == 0 || c->nu == 0) return 0;
  memcpy(d, pt->d, sizeof d);
  c->outputs(pt->inst, pt->x, d, pt->u, y0);
  for (int k = 0; k < c->nu; k++) {
    const hk_var *v = &c->u[k];
    /* a step of a thousandth of the input's range (at most 1 per-unit) that stays inside it */
    double u0 = hk_to_double(pt->u[k]), du = fmin(1.0, 1e-3 * (v->max - v->min));
    for (int s = 0; s < 2; s++) {
      memcpy(u, pt->u, sizeof u);
      double uk = s ? u0 - du : u0 + du;
      if (uk > v->max || uk < v->min) continue;
      u[k] = hk_from_double(uk);
      memcpy(d, pt->d, sizeof d);
      c->outputs(pt->inst, pt->x, d, u, y1);
      for (int j = 0; j < c->ny; j++) {
        uint32_t mask = c->feedthrough ? c->feedthrough[j] : 0u;
        if (!(mask >> k & 1u) && !hk_eq(y0[j], y1[j]))
          return hk_msgf(msg, "%s: output %s moves with input %s (%g -> %g) but its feedthrough mask 0x%x says not",
                         c->name, c->y[j].name, v->name, hk_to_double(y0[j]), hk_to_double(y1[j]), (unsigned)mask),
                 1;
      }
    }
  }
  return 0;
}

/* ---- partials ------------------------------------------------------------------------------ */

int hk_cc_partials(const hk_cc_point *pt, double tol, hk_msg *msg) {
#if HK_SCALAR == HK_SCALAR_DOUBLE
  enum { NX = HK_MODEL_MAX_STATES, NU = HK_MODEL_MAX_INPUTS, NY = HK_MODEL_MAX_OUTPUTS };
  static double fx[NX * NX], fu[NX * NU], yx[NY * NX], yu[NY * NU];
  double xp[NX], up[NU], a[NX > NY ? NX : NY], b[NX > NY ? NX : NY];
  int32_t d[NX];
  const hk_model_class *c = pt->cls;
  int nx = c->nx, nu = c->nu, ny = c->ny;
  if (!c->partials) return 0;
  memcpy(d, pt->d, sizeof d);
  c->partials(pt->inst, pt->x, d, pt->u, fx, fu, yx, yu);
  for (int pass = 0; pass < 2; pass++) {
    int nv = pass ? nu : nx;
    for (int j = 0; j < nv; j++) {
      for (int fy = 0; fy < 2; fy++) {
        int nf = fy ? ny : nx;
        if (nf == 0) continue;
        memcpy(xp, pt->x, sizeof xp);
        memcpy(up, pt->u, sizeof up);
        double *v = pass ? &up[j] : &xp[j];
        double v0 = *v, e = 1e-6 * fmax(1.0, fabs(v0));
        *v = v0 + e;
        if (fy) c->outputs(pt->inst, xp, d, up, a);
        else c->derivs(pt->inst, xp, d, up, a);
        *v = v0 - e;
        if (fy) c->outputs(pt->inst, xp, d, up, b);
        else c->derivs(pt->inst, xp, d, up, b);
        const double *an = fy ? (pass ? yu : yx) : (pass ? fu : fx);
        for (int r = 0; r < nf; r++) {
          double num = (a[r] - b[r]) / (2 * e), ana = an[r * nv + j];
          if (!(fabs(num - ana) <= tol * fmax(1.0, fabs(num))))
            return hk_msgf(msg, "%s: d%s[%s]/d%s[%s] analytic %.10g vs central difference %.10g", c->name,
                           fy ? "y" : "f", fy ? c->y[r].name : c->x[r].name, pass ? "u" : "x",
                           pass ? c->u[j].name : c->x[j].name, ana, num),
                   1;
        }
      }
    }
  }
#else
  (void)pt, (void)tol, (void)msg;
#endif
  return 0;
}
