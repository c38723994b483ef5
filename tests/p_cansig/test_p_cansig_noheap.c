/* test_p_cansig_noheap - packing, unpacking and the mapping's real-time calls never allocate
 * (tests/support/hk_heapwatch.c counts every allocator call while armed). */
#include <string.h>

#include "hk_test.h"

#include "hk_can_map.h"
#include "hk_heapwatch.h"
#include "layouts_gen.h"
#include "plants/plants.h"

static hk_system sys;
static hk_can_map map;

static void test_noheap(void **st) {
  (void)st;
  const hk_plant *p = hk_plant_find("servo");
  hk_msg msg;
  assert_int_equal(hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP), HK_OK);
  assert_int_equal(hk_can_map_default(&map, &sys, "servo", NULL, &msg), HK_OK);
  static uint8_t data[HK_CAN_MAP_MAX_FRAMES][HK_CAN_MAX_LEN];
  double out[HK_MAX_EXT] = {0}, in[HK_MAX_EXT] = {0}, v[HK_CAN_MAX_MSG_SIGS];
  uint8_t got[HK_CAN_MAX_MSG_SIGS];
  hk_can_counts c;
  memset(&c, 0, sizeof c);
  hk_heap_armed = 1;
  for (int t = 0; t < 1000; t++) {
    for (int e = 0; e < sys.n_ext_out; e++) out[e] = (double)t * 0.5 - 250.0;
    for (int f = 0; f < map.nframe; f++) {
      if (map.frame[f].dir == HK_CAN_TX) hk_can_map_tx(&map, f, out, data[f], &c);
      else {
        hk_can_map_rx(&map, f, data[f], map.frame[f].msg->len, in, NULL, &c);
        hk_can_map_safe(&map, f, in, NULL);
      }
    }
    for (int j = 0; j < HK_LAYOUTS_NMSG; j++) {
      const hk_can_msg *m = hk_layouts_msgs[j];
      for (int i = 0; i < m->nsig; i++) v[i] = (double)(t % 7);
      hk_can_pack(m, v, data[0], &c);
      hk_can_unpack(m, data[0], m->len, v, got, &c);
    }
  }
  hk_heap_armed = 0;
  assert_int_equal(hk_heap_armed_calls, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_noheap)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
