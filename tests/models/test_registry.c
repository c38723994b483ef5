/* test_registry.c - every class of models.def passes the class self-checks (hk_classcheck.h):
 * counts against tables, parameter refusal at both range ends, feedthrough masks against the
 * outputs' response, analytic partials against central differences; and a class built to be
 * inconsistent is rejected by each check. A new model is checked here without any wiring. */
#include <stdio.h>
#include <string.h>

#include "hk_classcheck.h"
#include "hk_test.h"
#include "models.h"

static _Alignas(max_align_t) unsigned char inst[HK_MAX_INST_BYTES];

/* Operating points off the start state, for classes whose start state sits on a kink that a
 * central difference straddles (one-sided derivatives differ there, so no analytic partial can
 * match both): the variable (state or input, per-unit) moved to a value on one side. */
static const struct {
  const char *cls, *var;
  double v;
  const char *why;
} moved[] = {
    {"valve4", "x_v", 0.1, "critical centre: the metering edges switch at x_v = 0 (4.32)"},
};

static void move_point(hk_cc_point *pt) {
  const hk_model_class *c = pt->cls;
  for (size_t i = 0; i < sizeof moved / sizeof moved[0]; i++) {
    if (strcmp(moved[i].cls, c->name) != 0) continue;
    int k = hk_var_find(c->x, c->nx, moved[i].var);
    if (k >= 0) pt->x[k] = hk_from_double(moved[i].v);
    k = hk_var_find(c->u, c->nu, moved[i].var);
    if (k >= 0) pt->u[k] = hk_from_double(moved[i].v);
    print_message("  %s: checked at %s = %g (%s)\n", c->name, moved[i].var, moved[i].v, moved[i].why);
  }
}

static void registry_is_complete_and_unique(void **state) {
  (void)state;
  assert_true(hk_model_class_count > 0);
  for (int i = 0; hk_model_classes[i]; i++) {
    const hk_model_class *c = hk_model_classes[i];
    assert_non_null(c->name);
    assert_ptr_equal(hk_model_class_find(c->name), c);
    for (int j = 0; j < i; j++)
      if (strcmp(hk_model_classes[j]->name, c->name) == 0) fail_msg("class name %s registered twice", c->name);
  }
  assert_null(hk_model_class_find("no_such_class"));
  print_message("%d classes registered\n", hk_model_class_count);
}

static void every_class_passes_the_self_checks(void **state) {
  (void)state;
  int failures = 0, refused = 0, with_partials = 0;
  for (int i = 0; hk_model_classes[i]; i++) {
    const hk_model_class *c = hk_model_classes[i];
    hk_msg m = {{0}};
    if (hk_cc_tables(c, &m) || hk_cc_params(c, &m)) {
      print_message("FAIL %s\n", m.text);
      failures++;
      continue;
    }
    hk_cc_point pt;
    if (hk_cc_point_init(&pt, c, inst, 1e-4, &m) != HK_OK) {
      /* the fixed build refuses some nominal sets by name (a coefficient beyond Q15.16) */
      print_message("  %s: nominal parameters refused in the %s build: %s\n", c->name, HK_SCALAR_NAME, m.text);
      if (HK_SCALAR != HK_SCALAR_FIXED) failures++;
      refused++;
      continue;
    }
    move_point(&pt);
    if (hk_cc_feedthrough(&pt, &m) || hk_cc_partials(&pt, 1e-5, &m)) {
      print_message("FAIL %s\n", m.text);
      failures++;
    }
    with_partials += c->partials != NULL;
  }
  print_message("%d classes: %d failures, %d refused at init in the %s build, %d with analytic partials\n",
                hk_model_class_count, failures, refused, HK_SCALAR_NAME, with_partials);
  assert_int_equal(failures, 0);
}

/* ---- a class built to be inconsistent --------------------------------------------------- */

typedef struct bad_inst {
  double k;
} bad_inst;
static const hk_var bad_x[] = {{"a", "1", -10, 10, 0, 1, HK_X_OTHER}, {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const hk_var bad_x2[] = {{"a", "1", -10, 10, 0, 1, HK_X_OTHER},
                                {"b", "1", -10, 10, 0, 1, HK_X_OTHER},
                                {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const hk_var bad_u[] = {{"v", "1", -10, 10, 1, 1, HK_X_OTHER}, {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const hk_var bad_y[] = {{"z", "1", -100, 100, 0, 1, HK_X_OTHER}, {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const hk_var bad_p[] = {{"k", "1", 0, 10, 2, 1, HK_X_OTHER}, {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const hk_var bad_p_nom[] = {{"k", "1", 0, 10, 20, 1, HK_X_OTHER}, {NULL, NULL, 0, 0, 0, 0, HK_X_OTHER}};
static const uint32_t bad_feed_none[] = {0u}, bad_feed_ok[] = {1u};

static hk_status bad_init(void *p, const double *pv, hk_msg *msg) {
  (void)msg;
  ((bad_inst *)p)->k = pv[0];
  return HK_OK;
}
/* z = k a + v feeds through from v; dx = -k a + v */
static void bad_out(const void *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *y) {
  (void)d;
  y[0] = hk_add(hk_mul(hk_from_double(((const bad_inst *)p)->k), x[0]), u[0]);
}
static void bad_dx(const void *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *dx) {
  (void)d;
  dx[0] = hk_sub(u[0], hk_mul(hk_from_double(((const bad_inst *)p)->k), x[0]));
}
/* dfdx wrong by a factor of 2 */
static void bad_partials(const void *p, const hk_real *x, const int32_t *d, const hk_real *u, hk_real *fx,
                         hk_real *fu, hk_real *yx, hk_real *yu) {
  double k = ((const bad_inst *)p)->k;
  (void)x, (void)d, (void)u;
  fx[0] = hk_from_double(-2 * k), fu[0] = HK_R(1), yx[0] = hk_from_double(k), yu[0] = HK_R(1);
}
static hk_model_class bad_class(void) {
  hk_model_class c = {.name = "bad", .section = "-", .header = "-", .cname = "bad", .nx = 1, .nu = 1, .ny = 1,
                      .np = 1, .x = bad_x, .u = bad_u, .y = bad_y, .p = bad_p, .feedthrough = bad_feed_ok,
                      .size = sizeof(bad_inst), .init = bad_init, .outputs = bad_out, .derivs = bad_dx};
  return c;
}

static void an_inconsistent_class_is_rejected(void **state) {
  (void)state;
  hk_msg m = {{0}};
  hk_cc_point pt;
  hk_model_class c = bad_class();
  /* the consistent base passes everything */
  assert_int_equal(hk_cc_tables(&c, &m), 0);
  assert_int_equal(hk_cc_params(&c, &m), 0);
  assert_int_equal(hk_cc_point_init(&pt, &c, inst, 1e-4, &m), HK_OK);
  assert_int_equal(hk_cc_feedthrough(&pt, &m), 0);
  /* a count longer than its table */
  c.nx = 2;
  assert_int_equal(hk_cc_tables(&c, &m), 1);
  assert_non_null(strstr(m.text, "states count 2"));
  /* a count shorter than its table */
  c.nx = 1, c.x = bad_x2;
  assert_int_equal(hk_cc_tables(&c, &m), 1);
  assert_non_null(strstr(m.text, "the count is short"));
  c = bad_class();
  /* a section citing a catalogue item instead of the book */
  c.section = "§3.3 (E5)";
  assert_int_equal(hk_cc_tables(&c, &m), 1);
  assert_non_null(strstr(m.text, "catalogue item number"));
  c = bad_class();
  /* a nominal parameter outside its own range */
  c.p = bad_p_nom;
  assert_int_equal(hk_cc_tables(&c, &m), 1);
  assert_non_null(strstr(m.text, "nominal 20"));
  c = bad_class();
  /* a feedthrough mask that hides z's dependence on v */
  c.feedthrough = bad_feed_none;
  assert_int_equal(hk_cc_point_init(&pt, &c, inst, 1e-4, &m), HK_OK);
  assert_int_equal(hk_cc_feedthrough(&pt, &m), 1);
  assert_non_null(strstr(m.text, "output z moves with input v"));
  c.feedthrough = NULL;
  pt.cls = &c;
  assert_int_equal(hk_cc_feedthrough(&pt, &m), 1);
  /* partials that disagree with the derivatives */
  c = bad_class();
  c.partials = bad_partials;
  assert_int_equal(hk_cc_point_init(&pt, &c, inst, 1e-4, &m), HK_OK);
  pt.x[0] = HK_R(0.5);
  if (HK_SCALAR == HK_SCALAR_DOUBLE) {
    assert_int_equal(hk_cc_partials(&pt, 1e-5, &m), 1);
    assert_non_null(strstr(m.text, "df[a]/dx[a] analytic -4"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(registry_is_complete_and_unique),
      cmocka_unit_test(every_class_passes_the_self_checks),
      cmocka_unit_test(an_inconsistent_class_is_rejected),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
