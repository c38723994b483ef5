/* describe_names.c - the oracle for the `hilkit describe` test: every dotted name of a plant,
 * found through the kernel's own lookups (hk_sys_state_name, hk_sys_find_*), one per line as
 * "<section> <name>", and the default method and step as describe prints them. The check
 * (describe_check.cmake) asks that describe names each in its section. */
#include <stdio.h>
#include <string.h>

#include "hk_plant.h"
#include "plants/plants.h"

static hk_system sys;

int main(int argc, char **argv) {
  const hk_plant *p = argc > 1 ? hk_plant_find(argv[1]) : NULL;
  if (!p) {
    fprintf(stderr, "describe_names PLANT\n");
    return 2;
  }
  if (hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP) != HK_OK) {
    fprintf(stderr, "describe_names: %s\n", sys.msg.text);
    return 1;
  }
  char nm[2 * HK_MAX_NAME + 2];
  printf("header default method %s, h = %g s\n", hk_method_name(p->method), p->h);
  for (int q = 0; q < sys.nx; q++) {
    hk_sys_state_name(&sys, q, nm, sizeof nm);
    if (hk_sys_find_state(&sys, nm) != q) return fprintf(stderr, "state %s: lookup differs\n", nm), 1;
    printf("states %s\n", nm);
  }
  for (int i = 0; i < sys.nm; i++) {
    const hk_inst *in = &sys.m[i];
    for (int k = 0; k < in->cls->nd; k++) printf("discrete %s.%s\n", in->name, in->cls->d_names[k]);
    for (int k = 0; k < in->cls->nu; k++) printf("inputs %s.%s\n", in->name, in->cls->u[k].name);
    for (int k = 0; k < in->cls->ny; k++) {
      snprintf(nm, sizeof nm, "%s.%s", in->name, in->cls->y[k].name);
      if (hk_sys_find_signal(&sys, nm) < 0) return fprintf(stderr, "output %s: not found\n", nm), 1;
      printf("outputs %s\n", nm);
    }
    for (int k = 0; k < in->cls->np; k++) {
      snprintf(nm, sizeof nm, "%s.%s", in->name, in->cls->p[k].name);
      if (hk_sys_find_param(&sys, nm) != in->p0 + k) return fprintf(stderr, "parameter %s: lookup differs\n", nm), 1;
      printf("parameters %s\n", nm);
    }
  }
  return 0;
}
