/* test_p_lcmlog_noheap.c - no heap while the log runs: the producer's puts (queued, and
 * refused because the ring is full) and the writer thread draining them concurrently. The
 * executable defines malloc and friends itself (tests/support/hk_heapwatch.c), which counts
 * the calls of every thread; open and close (pthread_create/join) and the liblcm reader are not
 * armed. A deliberate malloc while armed shows the hooks are live. Not built under the
 * sanitizers. Builds: double. */
#define _POSIX_C_SOURCE 200809L
#include "hk_test.h"

#include "hk_heapwatch.h"
#include "lcmlog_common.h"

#define N 3000u
#define MAXLEN 4096u

static hk_lcm_log LG;

static void test_hooks_live(void **state) {
  (void)state;
  unsigned long before = hk_heap_armed_calls;
  hk_heap_armed = 1;
  void *volatile p = malloc(16);
  free(p);
  hk_heap_armed = 0;
  assert_int_equal(hk_heap_armed_calls - before, 2);
}

static void test_no_heap_while_logging(void **state) {
  (void)state;
  char path[256];
  tmp_path(path, sizeof path, "noheap.lcmlog");
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  unsigned long before = hk_heap_armed_calls;
  hk_heap_armed = 1;
  /* paced events the writer drains as they come (it polls, sleeps, writes) ... */
  for (uint64_t i = 0; i < N; i++) {
    if (!EV_PUT(&LG, i, MAXLEN)) break;
    if (i % 16u == 0) sleep_us(200);
  }
  /* ... then 60 KiB ones in a tight loop until the ring refuses some */
  uint64_t big = 0;
  while (hk_lcm_log_get_counts(&LG).dropped < 10 && big < 100000u) {
    (void)hk_lcm_log_put(&LG, "BIG", 0, ev_data(big), 60u * 1024u);
    big++;
  }
  /* let the writer drain and write while still armed */
  for (int k = 0; k < 500; k++) {
    hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
    if (c.written == c.put) break;
    sleep_us(2000);
  }
  hk_heap_armed = 0;
  unsigned long calls = hk_heap_armed_calls - before;
  hk_lcm_log_close(&LG);
  hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
  printf("no heap: %llu put, %llu dropped, %llu written, %.1f MB; %lu allocator calls while "
         "armed\n", (unsigned long long)c.put, (unsigned long long)c.dropped,
         (unsigned long long)c.written, (double)c.bytes / 1e6, calls);
  assert_int_equal(calls, 0);
  assert_true(c.put >= N);
  assert_true(c.dropped >= 10);
  assert_int_equal(c.written, c.put);
  /* the paced part, as liblcm reads it */
  lcm_eventlog_t *l = lcm_eventlog_create(path, "r");
  assert_non_null(l);
  for (uint64_t i = 0; i < N; i++) {
    lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(l);
    assert_non_null(e);
    assert_int_equal(e->eventnum, i);
    assert_int_equal(ev_check(e, i, ev_len(i, MAXLEN)), 0);
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(l);
  unlink(path);
}

int main(void) {
  ev_init();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hooks_live),
      cmocka_unit_test(test_no_heap_while_logging),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
