/* test_p_cantable_noheap - loading a table, refusing a malformed one and binding allocate nothing
 * (tests/support/hk_heapwatch.c counts every allocator call while armed). The stream is opened
 * and given a static buffer before arming: fopen's own FILE is the C library's, not the loader's. */
#include <stdio.h>
#include <string.h>

#include "hk_test.h"

#include "hk_can_table.h"
#include "hk_heapwatch.h"
#include "plants/plants.h"

static hk_can_table tbl;
static hk_can_map map;
static hk_system sys;
static char iobuf[4096];

static FILE *open_table(const char *file) {
  char path[512];
  snprintf(path, sizeof path, "%s/%s", HK_CANTABLE_SRC, file);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  assert_int_equal(setvbuf(f, iobuf, _IOFBF, sizeof iobuf), 0);
  return f;
}

static void test_noheap(void **st) {
  (void)st;
  const hk_plant *p = hk_plant_find("servo");
  assert_int_equal(hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP), HK_OK);
  static const char *const files[] = {"layouts.table", "servo_ctl.table", "servo_bench.table", "servo_fb.table"};
  hk_msg msg = {{0}};
  for (int i = 0; i < 4; i++) {
    FILE *f = open_table(files[i]);
    hk_heap_armed = 1;
    hk_status s = hk_can_table_read(&tbl, f, files[i], &msg);
    if (s == HK_OK && i > 0) s = hk_can_table_bind(&tbl, &map, &sys, "servo", &msg);
    hk_heap_armed = 0;
    fclose(f);
    if (s != HK_OK) fail_msg("%s", msg.text);
  }
  /* a refusal formats its message without the heap too: servo_ctl.table read as cut short */
  FILE *f = open_table("servo_ctl.table");
  static char head[700];
  size_t n = fread(head, 1, sizeof head, f);
  fclose(f);
  FILE *g = tmpfile();
  assert_non_null(g);
  fwrite(head, 1, n, g);
  rewind(g);
  assert_int_equal(setvbuf(g, iobuf, _IOFBF, sizeof iobuf), 0);
  hk_heap_armed = 1;
  hk_status s = hk_can_table_read(&tbl, g, "cut.table", &msg);
  hk_heap_armed = 0;
  fclose(g);
  assert_int_not_equal(s, HK_OK);
  printf("refused: %s\n", msg.text);
  printf("allocator calls while armed: %lu\n", hk_heap_armed_calls);
  assert_int_equal(hk_heap_armed_calls, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_noheap)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
