/* test_sys_noheap.c - no heap while a system steps, for every plant and every method it
 * supports in this build, including a parameter swap at a step boundary and the guard's reset.
 *
 * The executable defines malloc, calloc, realloc and free itself, so calls from shared
 * libraries are caught too (a linker --wrap misses those). They forward to glibc's
 * __libc_* entry points and count calls while `armed` is set; only the stepping is armed.
 * Not built under the sanitizers, which replace the allocator. Builds: double, float, fixed.
 * On newlib (bare metal) they forward to its _malloc_r family instead. */
#include <stddef.h>
#include <stdlib.h>

#include "hk_test.h"
#include "hk_plant.h"
#include "plants/plants.h"

#ifdef __NEWLIB__
/* newlib (bare metal): malloc, calloc, realloc and free are wrappers around the reentrant
 * _malloc_r family (stdlib.h), so defining them here replaces newlib's */
#define libc_malloc(n) _malloc_r(_REENT, (n))
#define libc_calloc(n, m) _calloc_r(_REENT, (n), (m))
#define libc_realloc(p, n) _realloc_r(_REENT, (p), (n))
#define libc_free(p) _free_r(_REENT, (p))
#else
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
#define libc_malloc __libc_malloc
#define libc_calloc __libc_calloc
#define libc_realloc __libc_realloc
#define libc_free __libc_free
#endif

static volatile int armed;
static volatile unsigned long heap_calls;

void *malloc(size_t n) {
  if (armed) heap_calls++;
  return libc_malloc(n);
}
void *calloc(size_t n, size_t m) {
  if (armed) heap_calls++;
  return libc_calloc(n, m);
}
void *realloc(void *p, size_t n) {
  if (armed) heap_calls++;
  return libc_realloc(p, n);
}
void free(void *p) {
  if (armed) heap_calls++;
  libc_free(p);
}

static hk_system sys;

static void test_no_heap_while_stepping(void **state) {
  (void)state;
  int runs = 0;
  for (int i = 0; hk_plants[i]; i++) {
    const hk_plant *p = hk_plants[i];
    for (int m = 0; m < HK_METHOD_COUNT; m++) {
      if (!(hk_plant_methods(p) & HK_M(m))) continue;
      assert_int_equal(hk_plant_setup(p, &sys, (hk_method)m, p->h, NULL, HK_GUARD_RESET), HK_OK);
      int pidx = 0; /* the first model's first parameter, at its present value */
      assert_int_equal(hk_sys_param_request(&sys, pidx, sys.p[pidx]), HK_OK);
      heap_calls = 0;
      armed = 1;
      for (int k = 0; k < 200; k++) {
        hk_sys_step1(&sys);
        hk_sys_set_input(&sys, 0, hk_sys_get_output(&sys, 0));
        hk_sys_step2(&sys);
      }
      hk_sys_reset(&sys);
      hk_sys_step(&sys);
      armed = 0;
      if (heap_calls != 0) {
        print_error("plant %s, method %s: %lu heap calls while stepping\n", p->name,
                    hk_method_name((hk_method)m), heap_calls);
        fail();
      }
      assert_int_equal(sys.st.param_swaps, 1);
      runs++;
    }
  }
  assert_true(runs >= 11);
  /* the detector itself works: an armed malloc is seen */
  armed = 1;
  void *volatile q = malloc(16);
  armed = 0;
  free(q);
  assert_true(heap_calls == 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_heap_while_stepping)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
