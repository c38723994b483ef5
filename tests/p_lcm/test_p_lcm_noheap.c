/* test_p_lcm_noheap.c - encoding and decoding the fixed-size hilkit LCM types (outputs,
 * command, status) into static buffers makes no allocator call (tests/support/hk_heapwatch.c),
 * so the port may do it anywhere. Not built under the sanitizers. Builds: double float fixed. */
#include <string.h>

#include "hk_test.h"
#include "hk_heapwatch.h"
#include "hk_lcm_msg.h"
#include "lcm_fill.h"

static uint8_t obuf[HK_LCM_OUTPUTS_SIZE], cbuf[HK_LCM_COMMAND_SIZE], sbuf[HK_LCM_STATUS_SIZE];
static hilkit_outputs_t o, od;
static hilkit_command_t c, cd;
static hilkit_status_t s, sd;

static void test_no_heap(void **state) {
  (void)state;
  lcm_fill_outputs(&o);
  lcm_fill_command(&c);
  lcm_fill_status(&s);
  (void)__hilkit_outputs_t_get_hash(); /* computed once; no allocation either way */
  int ok = 1;
  unsigned long before = hk_heap_armed_calls;
  hk_heap_armed = 1;
  for (int i = 0; i < 1000; i++) {
    o.step = c.step = s.step = i;
    ok &= hilkit_outputs_t_encode(obuf, 0, (int)sizeof obuf, &o) == HK_LCM_OUTPUTS_SIZE;
    ok &= hk_lcm_decode_outputs(obuf, (int)sizeof obuf, &od) == HK_LCM_OUTPUTS_SIZE;
    ok &= hilkit_command_t_encode(cbuf, 0, (int)sizeof cbuf, &c) == HK_LCM_COMMAND_SIZE;
    ok &= hk_lcm_decode_command(cbuf, (int)sizeof cbuf, &cd) == HK_LCM_COMMAND_SIZE;
    ok &= hk_lcm_decode_command(cbuf, HK_LCM_COMMAND_SIZE - 1, &cd) < 0;
    ok &= hilkit_status_t_encode(sbuf, 0, (int)sizeof sbuf, &s) == HK_LCM_STATUS_SIZE;
    ok &= hilkit_status_t_decode(sbuf, 0, (int)sizeof sbuf, &sd) == HK_LCM_STATUS_SIZE;
  }
  hk_heap_armed = 0;
  assert_true(ok);
  assert_int_equal(hk_heap_armed_calls - before, 0);
  assert_true(od.step == 999 && cd.step == 999 && sd.step == 999);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_no_heap)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
