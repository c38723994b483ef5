/* test_sys_noheap.c - no heap while a system steps, for every plant and every method it
 * supports in this build, including a parameter swap at a step boundary and the guard's reset.
 *
 * The executable defines malloc, calloc, realloc and free itself (tests/support/hk_heapwatch.c)
 * and counts the calls made while hk_heap_armed is set; only the stepping is armed. Not built
 * under the sanitizers, which replace the allocator. Builds: double, float, fixed. */
#include <stddef.h>
#include <stdlib.h>

#include "hk_test.h"
#include "hk_plant.h"
#include "plants/plants.h"

#include "hk_heapwatch.h"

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
      unsigned long before = hk_heap_armed_calls;
      hk_heap_armed = 1;
      for (int k = 0; k < 200; k++) {
        hk_sys_step1(&sys);
        hk_sys_set_input(&sys, 0, hk_sys_get_output(&sys, 0));
        hk_sys_step2(&sys);
      }
      hk_sys_reset(&sys);
      hk_sys_step(&sys);
      hk_heap_armed = 0;
      unsigned long heap_calls = hk_heap_armed_calls - before;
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
  unsigned long before = hk_heap_armed_calls;
  hk_heap_armed = 1;
  void *volatile q = malloc(16);
  hk_heap_armed = 0;
  free(q);
  assert_true(hk_heap_armed_calls - before == 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_heap_while_stepping)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
