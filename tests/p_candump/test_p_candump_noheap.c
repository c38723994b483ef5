/* test_p_candump_noheap.c - no heap on the record path: the producer's puts (queued, and
 * refused at a full ring), the writer thread formatting and writing them concurrently, and
 * formatting and parsing lines on the producer's thread. The executable defines malloc and
 * friends itself (tests/support/hk_heapwatch.c), which counts the calls of every thread; open
 * and close (pthread_create/join) are not armed. A deliberate malloc while armed shows the
 * hooks are live. Not built under the sanitizers. Builds: double. */
#define _POSIX_C_SOURCE 200809L
#include "hk_test.h"

#include "cd_common.h"
#include "hk_heapwatch.h"

#define N 20000u

static hk_cd_rec REC;
static const char *const NAMES[] = {"can0", "vcan1"};

static void test_hooks_live(void **state) {
  (void)state;
  unsigned long before = hk_heap_armed_calls;
  /* volatile stores: the compiler knows malloc reads no user variable and would drop them */
  *(volatile int *)&hk_heap_thread_armed = 1;
  void *volatile p = malloc(16);
  free(p);
  *(volatile int *)&hk_heap_thread_armed = 0;
  assert_int_equal(hk_heap_armed_calls - before, 2);
}

static void test_no_heap_format_parse(void **state) {
  (void)state;
  uint64_t s = 5;
  char line[HK_CD_FMT_MAX + 1], ifn[HK_CD_IFNAME_MAX + 1];
  unsigned long before = hk_heap_armed_calls;
  *(volatile int *)&hk_heap_thread_armed = 1;
  unsigned ok = 0;
  for (unsigned k = 0; k < N; k++) {
    hk_cd_frame f, g;
    cd_random_frame(&s, &f, 2);
    size_t n = hk_cd_format(line, sizeof line, &f, NAMES[f.iface]);
    ok += hk_cd_parse(line, n, &g, ifn) == HK_CD_OK && cd_frame_cmp(&f, &g) == 0;
    (void)hk_cd_parse(line, n / 2u, &g, ifn);
  }
  *(volatile int *)&hk_heap_thread_armed = 0;
  unsigned long calls = hk_heap_armed_calls - before;
  printf("no heap: %u lines formatted and parsed; %lu allocator calls while armed\n", N, calls);
  assert_int_equal(ok, N);
  assert_int_equal(calls, 0);
}

static void test_no_heap_while_recording(void **state) {
  (void)state;
  char path[256];
  cd_tmp_path(path, sizeof path, "noheap.log");
  assert_int_equal(hk_cd_rec_open(&REC, path, NAMES, 2), HK_OK);
  unsigned long before = hk_heap_armed_calls;
  /* every thread: the writer's formatting and write(2) are on the record path too */
  hk_heap_armed = 1;
  /* paced frames the writer drains as they come (it polls, sleeps, writes) ... */
  for (uint64_t i = 0; i < N; i++) {
    hk_cd_frame f;
    cd_seq_frame(i, &f);
    if (!hk_cd_rec_put(&REC, &f)) break;
    if (i % 64u == 0) cd_sleep_us(200);
  }
  /* ... then a tight loop until the ring refuses some */
  uint64_t extra = 0;
  while (hk_cd_rec_get_counts(&REC).dropped_full < 10 && extra < 10000000u) {
    hk_cd_frame f;
    cd_seq_frame(N + extra, &f);
    (void)hk_cd_rec_put(&REC, &f);
    extra++;
  }
  /* let the writer drain and write while still armed */
  for (int k = 0; k < 1000; k++) {
    hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
    if (c.written == c.put) break;
    cd_sleep_us(2000);
  }
  hk_heap_armed = 0;
  unsigned long calls = hk_heap_armed_calls - before;
  hk_cd_rec_close(&REC);
  hk_cd_rec_counts c = hk_cd_rec_get_counts(&REC);
  printf("no heap: %llu put, %llu dropped (ring full), %llu written, %.2f MB; %lu allocator "
         "calls while armed\n", (unsigned long long)c.put, (unsigned long long)c.dropped_full,
         (unsigned long long)c.written, (double)c.bytes / 1e6, calls);
  assert_int_equal(calls, 0);
  assert_true(c.put >= N);
  assert_true(c.dropped_full >= 10 || extra >= 10000000u);
  assert_int_equal(c.written, c.put);
  unlink(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_hooks_live),
      cmocka_unit_test(test_no_heap_format_parse),
      cmocka_unit_test(test_no_heap_while_recording),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
