/* hk_bm_step_roots.c - prints the entry points of the step path for no_softfloat_step.cmake:
 * the kernel's stepping calls (the real-time section of hk_system.h, less the parameter
 * request, which derives coefficients in double by design, and the energy diagnostic), the
 * SysTick handler, the composed servo4 step, and every function the kernel calls through a
 * pointer while stepping, as each built-in plant configures them (the system's right-hand side
 * and Jacobian; each model's outputs, derivs, partials, update and project). One line per
 * root: "hk_step_root 0x<address> <what> <whose>". */
#include <stdint.h>
#include <stdio.h>

#include "hk_baremetal.h"
#include "hk_plant.h"
#include "plants/plants.h"
#include "plants/servo4.h"

void SysTick_Handler(void);

static hk_system sys;

/* the compile-time composed step (static inline in servo4.h) as a function of its own */
__attribute__((noinline)) void hk_bm_composed_servo4_rk4(hk_servo4 *p, hk_integrator *it, hk_acc *X,
                                                         hk_real *x);
__attribute__((noinline)) void hk_bm_composed_servo4_rk4(hk_servo4 *p, hk_integrator *it, hk_acc *X,
                                                         hk_real *x) {
  hk_servo4_rk4(p, it, X, x);
}

static void root(uintptr_t fn, const char *what, const char *who) {
  if (fn) printf("hk_step_root 0x%lx %s %s\n", (unsigned long)fn, what, who);
}
#define ROOT(fn, what, who) root((uintptr_t)(fn), (what), (who))

int main(void) {
  ROOT(hk_sys_step, "hk_sys_step", "kernel");
  ROOT(hk_sys_step1, "hk_sys_step1", "kernel");
  ROOT(hk_sys_step2, "hk_sys_step2", "kernel");
  ROOT(hk_sys_update_outputs, "hk_sys_update_outputs", "kernel");
  ROOT(hk_sys_reset, "hk_sys_reset", "kernel");
  ROOT(hk_sys_save, "hk_sys_save", "kernel");
  ROOT(hk_sys_restore, "hk_sys_restore", "kernel");
  ROOT(hk_int_step, "hk_int_step", "kernel");
  ROOT(hk_int_invalidate, "hk_int_invalidate", "kernel");
  ROOT(hk_bm_tick_start, "hk_bm_tick_start", "port"); /* links the real SysTick_Handler */
  ROOT(SysTick_Handler, "SysTick_Handler", "port");
  ROOT(hk_bm_composed_servo4_rk4, "hk_servo4_rk4", "composed");
  int plants = 0;
  for (int i = 0; hk_plants[i]; i++) {
    const hk_plant *p = hk_plants[i];
    uint32_t ms = hk_plant_methods(p);
    if (ms == 0) {
      printf("hk_step_note plant %s has no method in the %s build\n", p->name, HK_SCALAR_NAME);
      continue;
    }
    hk_method m = p->method;
    while (!(ms & HK_M(m))) m = (hk_method)((m + 1) % HK_METHOD_COUNT);
    if (hk_plant_setup(p, &sys, m, p->h, NULL, HK_GUARD_STOP) != HK_OK) {
      printf("hk_step_error plant %s: %s\n", p->name, sys.msg.text);
      return 1;
    }
    ROOT(sys.ode.f, "ode.f", p->name);
    ROOT(sys.ode.jac, "ode.jac", p->name);
    for (int k = 0; k < sys.nm; k++) {
      const hk_model_class *c = sys.m[k].cls;
      ROOT(c->outputs, "outputs", c->name);
      ROOT(c->derivs, "derivs", c->name);
      ROOT(c->partials, "partials", c->name);
      ROOT(c->update, "update", c->name);
      ROOT(c->project, "project", c->name);
    }
    plants++;
  }
  printf("hk_step_plants %d\n", plants);
  return plants > 0 ? 0 : 1;
}
