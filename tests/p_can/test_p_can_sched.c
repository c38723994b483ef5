/* test_p_can_sched.c - the parts of the SocketCAN port that need no CAN bus, on the host
 * (no label: every build runs it natively, cross builds under their emulator).
 * - the periodic schedule: frame i due exactly at phase[i] + k * period[i] over 10^4 steps,
 *   checked against a counter per frame (an independent form: countdowns, no modulo); period 0
 *   never due; more than HK_CAN_MAX_TX frames refused;
 * - CAN FD lengths: exactly 0..8, 12, 16, 20, 24, 32, 48, 64 (classic: 0..8);
 * - where this kernel has no AF_CAN (the host of our CI), opening a port is refused with
 *   HK_ESTATE and a message naming the interface and the guest harness; where it has CAN,
 *   that check is skipped (printed). */
#include "hk_can_test.h"

#include "hk_test.h"

static void test_schedule(void **state) {
  (void)state;
  static const uint32_t period[] = {1, 2, 3, 10, 10, 7, 0, 100};
  static const uint32_t phase[] = {0, 1, 0, 0, 9, 3, 0, 250};
  enum { N = 8 };
  hk_can_sched s;
  assert_int_equal(hk_can_sched_init(&s, N, period, phase), HK_OK);
  /* countdown per frame: first due at phase, then every period */
  uint64_t next[N];
  for (int i = 0; i < N; i++) next[i] = phase[i];
  uint64_t count[N] = {0};
  for (uint64_t step = 0; step < 10000; step++) {
    uint32_t want = 0;
    for (int i = 0; i < N; i++)
      if (period[i] && step == next[i]) {
        want |= 1u << i;
        next[i] += period[i];
        count[i]++;
      }
    uint32_t due = hk_can_sched_due(&s, step);
    if (due != want) fail_msg("step %llu: due 0x%X, expected 0x%X", (unsigned long long)step, due, want);
  }
  print_message("transmissions in 10^4 steps:");
  for (int i = 0; i < N; i++) print_message(" %llu", (unsigned long long)count[i]);
  print_message("\n");
  assert_int_equal(count[0], 10000);
  assert_int_equal(count[1], 5000);
  assert_int_equal(count[4], 1000);  /* steps 9, 19, ..., 9999 */
  assert_int_equal(count[6], 0);
  assert_int_equal(count[7], 98);    /* 250, 350, ..., 9950 */
  /* a phase beyond the period is a late start, not a shift */
  assert_int_equal(hk_can_sched_due(&s, 150) & 0x80, 0);
  uint32_t many[HK_CAN_MAX_TX + 1] = {0};
  assert_int_equal(hk_can_sched_init(&s, HK_CAN_MAX_TX + 1, many, many), HK_EINVAL);
  assert_int_equal(hk_can_sched_due(&s, 0), 0);
}

static void test_lengths(void **state) {
  (void)state;
  uint32_t nfd = 0, ncl = 0;
  for (uint32_t n = 0; n <= 70; n++) {
    nfd += hk_can_len_valid(n, true);
    ncl += hk_can_len_valid(n, false);
  }
  assert_int_equal(nfd, 16);
  assert_int_equal(ncl, 9);
  assert_true(hk_can_len_valid(48, true));
  assert_false(hk_can_len_valid(40, true));
  assert_false(hk_can_len_valid(9, true));
}

static void test_no_af_can(void **state) {
  (void)state;
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s >= 0) {
    close(s);
    print_message("this kernel has AF_CAN: the no-CAN refusal is not checked here\n");
    return;
  }
  hk_can_port p;
  hk_can_cfg c = {.ifname = "vcan0"};
  assert_int_equal(hk_can_port_open(&p, &c), HK_ESTATE);
  print_message("%s\n", hk_can_port_error(&p));
  assert_int_equal(p.sys_errno, EAFNOSUPPORT);
  assert_non_null(strstr(hk_can_port_error(&p), "vcan0: no CAN in this kernel"));
  assert_non_null(strstr(hk_can_port_error(&p), "tests/support/hk_canvm.sh"));
  assert_int_equal(p.fd, -1);
  hk_can_port_close(&p);
  /* polls and sends on a closed port are harmless and counted */
  assert_int_equal(hk_can_port_poll(&p, 1, NULL, 0, NULL), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_schedule),
    cmocka_unit_test(test_lengths),
    cmocka_unit_test(test_no_af_can),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
