/* test_canary.c - asserts something false on purpose. CTest marks it WILL_FAIL, so it passes
 * only if the non-zero exit status reaches CTest: an emulator (or a bare-metal exit path) that
 * swallows exit codes would turn every failing test into a pass, and this catches it. */
#include "hk_test.h"

static void test_canary_must_fail(void **state) {
  (void)state;
  assert_int_equal(hk_to_int(hk_add(HK_R(1), HK_R(1))), 3); /* 1 + 1 is not 3 */
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_canary_must_fail)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
