/* hk_plant.c - plant setup with the method check. */
#include "hk_plant.h"

uint32_t hk_plant_methods(const hk_plant *p) {
  return p->methods[HK_SCALAR == HK_SCALAR_DOUBLE ? 0 : HK_SCALAR == HK_SCALAR_FLOAT ? 1 : 2];
}

hk_status hk_plant_setup(const hk_plant *p, hk_system *s, hk_method m, double h, const hk_int_opts *opts,
                         hk_guard_policy policy) {
  hk_sys_clear(s);
  if ((unsigned)m >= HK_METHOD_COUNT || !(hk_plant_methods(p) & HK_M(m))) {
    char list[160];
    int len = 0;
    for (int i = 0; i < HK_METHOD_COUNT; i++)
      if (hk_plant_methods(p) & HK_M(i) && len < (int)sizeof list - 24) {
        const char *nm = hk_method_name((hk_method)i);
        for (int c = 0; nm[c]; c++) list[len++] = nm[c];
        list[len++] = ' ';
      }
    list[len > 0 ? len - 1 : 0] = 0;
    if (len == 0 && p->fixed_why) {
      hk_msgf(&s->msg, "plant %s cannot run in the %s build: %s", p->name, HK_SCALAR_NAME, p->fixed_why);
      return HK_EMETHOD;
    }
    hk_msgf(&s->msg, "plant %s does not support method %s in the %s build (supported: %s)", p->name,
            hk_method_name(m), HK_SCALAR_NAME, list);
    return HK_EMETHOD;
  }
  hk_status st = p->build(s);
  if (st != HK_OK) return st;
  st = hk_sys_finalize(s, m, h, 0.0, opts, policy);
  if (st != HK_OK) return st;
  if (p->defaults) {
    p->defaults(s);
    hk_sys_reset(s);
  }
  return HK_OK;
}
