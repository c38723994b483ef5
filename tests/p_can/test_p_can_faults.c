/* test_p_can_faults.c - receive timeouts, the periodic schedule on the bus, and the fault
 * injections of the SocketCAN port (ports/socketcan/hk_can_port.h), each observed by the other
 * side, on vcan1 inside the QEMU guest (label can).
 *
 * A lockstep loop: at each step the plant port polls, sends what its schedule says is due
 * (each frame carries the step it was sent at), then the controller port reads until what the
 * plant wrote has arrived (bounded waits; nothing about speed is asserted).
 * - schedule: the controller receives frame i exactly at the steps phase + k * period;
 * - timeouts: a frame last received at step s with timeout T turns stale at step s + T + 1,
 *   not before; one event per silence; fresh again at the next reception; the grace period
 *   from the start step;
 * - drop N: the controller misses exactly the N frames after the injection, by their step tags;
 * - delay K: each frame sent at step s arrives at step s + K, in order, none lost; after the
 *   delay ends the held ones still arrive on time;
 * - bus-off for N periods: the controller reads an error frame of class BUSOFF, no data frame
 *   for N steps, then RESTARTED and the frames again; the plant counts the suppressed frames;
 * - an injected error frame of class PROT reaches the controller with its data bytes. */
#include "hk_can_test.h"

#include "hk_test.h"

static hk_can_port PLANT, CTRL;

/* the plant: A every step, B every 4 steps from step 1, C every 10 steps from step 5 */
static const hk_can_tx_def TX[] = {
  {.id = 0x100, .len = 8, .period = 1, .phase = 0},
  {.id = 0x1ABCDE00 | HK_CAN_EFF, .len = 8, .period = 4, .phase = 1},
  {.id = 0x101, .len = 64, .flags = HK_CAN_FD | HK_CAN_BRS, .period = 10, .phase = 5},
};
static const hk_can_rx_def RX[] = {
  {.id = 0x100, .len = 8, .timeout = 5},
  {.id = 0x1ABCDE00 | HK_CAN_EFF, .len = 8, .timeout = 8},
  {.id = 0x101, .len = 64, .flags = HK_CAN_FD, .timeout = 0},
};

static void open_pair(void) {
  hk_can_cfg pc = {.ifname = "vcan1", .fd = true, .n_tx = 3, .tx = TX};
  hk_can_cfg cc = {.ifname = "vcan1", .fd = true, .n_rx = 3, .rx = RX, .record_all = true};
  assert_int_equal(hk_can_port_open(&PLANT, &pc), HK_OK);
  if (hk_can_port_open(&CTRL, &cc) != HK_OK) fail_msg("%s", hk_can_port_error(&CTRL));
}

static void close_pair(void) {
  hk_can_port_close(&PLANT);
  hk_can_port_close(&CTRL);
}

static void tag(uint8_t *d, uint64_t step) {
  for (int b = 0; b < 8; b++) d[b] = (uint8_t)(step >> (8 * b));
}
static uint64_t untag(const uint8_t *d) {
  uint64_t s = 0;
  for (int b = 0; b < 8; b++) s |= (uint64_t)d[b] << (8 * b);
  return s;
}

/* what the controller got at one step: frames of each rx definition with their tags */
typedef struct got {
  uint32_t n[3];
  uint64_t tag[3][8];
  uint32_t errs;
  uint32_t err_id[4];
} got;

/* one lockstep period: the plant polls, sends what is due (skip_mask: not sent), the controller
 * reads the `expect` frames the bus should carry now (data plus error frames) */
static got period(uint64_t step, uint32_t skip_mask, uint32_t expect) {
  hk_can_port_poll(&PLANT, step, NULL, 0, NULL);
  uint32_t due = hk_can_port_due(&PLANT, step) & ~skip_mask;
  for (uint32_t i = 0; i < 3; i++)
    if (due & (1u << i)) {
      uint8_t d[64] = {0};
      tag(d, step);
      hk_can_port_send_tx(&PLANT, i, d);
    }
  got g;
  memset(&g, 0, sizeof g);
  hk_can_frame seen[16];
  uint32_t total = 0;
  for (int tries = 0; tries < 100; tries++) {
    uint32_t ns = 0;
    hk_can_port_poll(&CTRL, step, seen + total, 16 - total, &ns);
    total += ns;
    if (total >= expect) break;
    hk_port_wait(&CTRL, expect ? HK_CAN_WAIT_MS / 100 : 1);
  }
  for (uint32_t k = 0; k < total; k++) {
    if (seen[k].flags & HK_CAN_ERR) {
      if (g.errs < 4) g.err_id[g.errs] = seen[k].id;
      g.errs++;
    } else if (seen[k].rx < 3 && g.n[seen[k].rx] < 8) {
      g.tag[seen[k].rx][g.n[seen[k].rx]++] = untag(seen[k].data);
    }
  }
  return g;
}

static uint32_t expected_due(uint64_t step) {
  uint32_t m = 0;
  for (uint32_t i = 0; i < 3; i++)
    if (step >= TX[i].phase && (step - TX[i].phase) % TX[i].period == 0) m |= 1u << i;
  return m;
}

static uint32_t popcount(uint32_t m) {
  uint32_t n = 0;
  for (; m; m &= m - 1) n++;
  return n;
}

static void test_schedule_on_bus(void **state) {
  (void)state;
  open_pair();
  uint32_t counts[3] = {0};
  for (uint64_t step = 0; step < 60; step++) {
    uint32_t want = expected_due(step);
    got g = period(step, 0, popcount(want));
    for (uint32_t i = 0; i < 3; i++) {
      assert_int_equal(g.n[i], (want >> i) & 1u);
      if (g.n[i]) assert_int_equal(g.tag[i][0], step);
      counts[i] += g.n[i];
    }
  }
  print_message("60 steps: frames A %u (period 1), B %u (period 4, phase 1), C %u (period 10, "
                "phase 5)\n", counts[0], counts[1], counts[2]);
  assert_int_equal(counts[0], 60);
  assert_int_equal(counts[1], 15);
  assert_int_equal(counts[2], 6);
  close_pair();
}

static void test_timeouts(void **state) {
  (void)state;
  open_pair();
  /* the grace period from the start step 0: A (timeout 5) stale at step 6, B (8) at step 9 */
  for (uint64_t step = 0; step <= 9; step++) {
    uint32_t m = hk_can_port_stale(&CTRL, step);
    assert_int_equal(m, (step >= 6 ? 1u : 0u) | (step >= 9 ? 2u : 0u));
  }
  assert_int_equal(hk_can_port_counts(&CTRL).timeouts, 2);
  /* steps 10..29 the plant sends; from step 30 it falls silent */
  uint64_t first_stale[2] = {0, 0};
  for (uint64_t step = 10; step < 60; step++) {
    bool talk = step < 30 || step >= 50;
    uint32_t want = talk ? expected_due(step) : 0;
    period(step, talk ? 0 : 7, popcount(want));
    uint32_t m = hk_can_port_stale(&CTRL, step);
    for (int i = 0; i < 2; i++)
      if ((m & (1u << i)) && !first_stale[i] && step >= 30) first_stale[i] = step;
    if (step < 30) assert_int_equal(m & 1u, 0);  /* A fresh from step 10 */
    if (step >= 13 && step < 30) assert_int_equal(m, 0); /* B from its first frame, step 13 */
    if (step >= 50) assert_int_equal(m & 1u, 0); /* A back at once */
  }
  /* A last at step 29, timeout 5: stale at 35; B last at step 29 (29 = 1 + 4 * 7), timeout 8:
   * stale at 38 */
  print_message("A (timeout 5) last at 29, stale from step %llu; B (timeout 8) last at 29, "
                "stale from %llu\n", (unsigned long long)first_stale[0],
                (unsigned long long)first_stale[1]);
  assert_int_equal(first_stale[0], 35);
  assert_int_equal(first_stale[1], 38);
  assert_true(CTRL.timeout_events[0] == 2 && CTRL.timeout_events[1] == 2);
  assert_int_equal(hk_can_port_counts(&CTRL).timeouts, 4);
  /* B resumes at step 53 (1 + 4 * 13): fresh from then */
  assert_int_equal(hk_can_port_stale(&CTRL, 59) & 2u, 0);
  close_pair();
}

static void test_drop(void **state) {
  (void)state;
  open_pair();
  /* only frame A (skip B, C): drop 3 from step 10 */
  uint64_t got_tags[40];
  uint32_t n = 0;
  for (uint64_t step = 0; step < 20; step++) {
    if (step == 10) hk_can_fault_drop(&PLANT, 3);
    bool lost = step >= 10 && step < 13;
    got g = period(step, 6, lost ? 0 : 1);
    for (uint32_t k = 0; k < g.n[0]; k++) got_tags[n++] = g.tag[0][k];
  }
  print_message("drop 3 at step 10: %u of 20 frames received, counted %llu\n", n,
                (unsigned long long)hk_can_port_counts(&PLANT).inj_dropped);
  assert_int_equal(n, 17);
  for (uint32_t k = 0; k < n; k++) assert_int_equal(got_tags[k], k < 10 ? k : k + 3);
  hk_can_counts c = hk_can_port_counts(&PLANT);
  assert_int_equal(c.inj_dropped, 3);
  assert_int_equal(c.tx_drop[HK_CAN_DROP_INJECTED], 3);
  assert_int_equal(c.tx_ok, 17);
  close_pair();
}

static void test_delay(void **state) {
  (void)state;
  open_pair();
  enum { K = 3 };
  /* frame A only; delay from step 10, ended at step 20 */
  for (uint64_t step = 0; step < 30; step++) {
    if (step == 10) hk_can_fault_delay(&PLANT, K);
    if (step == 20) hk_can_fault_delay(&PLANT, 0);
    /* expected arrivals at this step: held frames sent at step - K (sent 10..19), plus the
     * frame of this step when not held */
    uint64_t want[2];
    uint32_t nw = 0;
    if (step >= 10 + K && step - K < 20) want[nw++] = step - K;
    if (step < 10 || step >= 20) want[nw++] = step;
    got g = period(step, 6, nw);
    if (g.n[0] != nw) fail_msg("step %llu: %u frames, expected %u", (unsigned long long)step, g.n[0], nw);
    for (uint32_t k = 0; k < nw; k++) assert_int_equal(g.tag[0][k], want[k]);
  }
  hk_can_counts c = hk_can_port_counts(&PLANT);
  print_message("delay %d periods for steps 10..19: %llu held, %llu written, none lost\n", K,
                (unsigned long long)c.inj_delayed, (unsigned long long)c.tx_ok);
  assert_int_equal(c.inj_delayed, 10);
  assert_int_equal(c.tx_ok, 30);
  assert_int_equal(PLANT.q_count, 0);
  close_pair();
}

static void test_busoff(void **state) {
  (void)state;
  open_pair();
  enum { N = 6 };
  /* frame A only; bus-off at step 10 (after the plant's poll) for N periods */
  uint32_t data_frames = 0, busoff_seen = 0, restarted_seen = 0;
  uint64_t restart_step = 0;
  for (uint64_t step = 0; step < 25; step++) {
    bool off = step >= 10 && step < 10 + N;
    uint32_t expect = off ? 0 : 1;
    if (step == 10 || step == 10 + N) expect++; /* the BUSOFF / RESTARTED error frame */
    if (step == 10) {
      hk_can_port_poll(&PLANT, step, NULL, 0, NULL);
      hk_can_fault_busoff(&PLANT, N);
      assert_true(hk_can_port_is_busoff(&PLANT));
    }
    got g = period(step, 6, expect);
    data_frames += g.n[0];
    if (off) assert_int_equal(g.n[0], 0);
    else assert_int_equal(g.n[0], 1);
    for (uint32_t k = 0; k < g.errs && k < 4; k++) {
      if (g.err_id[k] & CAN_ERR_BUSOFF) {
        busoff_seen++;
        assert_int_equal(step, 10);
      }
      if (g.err_id[k] & CAN_ERR_RESTARTED) {
        restarted_seen++;
        restart_step = step;
      }
    }
  }
  hk_can_counts p = hk_can_port_counts(&PLANT), c = hk_can_port_counts(&CTRL);
  print_message("bus-off %d periods from step 10: controller saw BUSOFF %u, RESTARTED %u at step "
                "%llu, %u data frames of 25; plant suppressed %llu\n", N, busoff_seen,
                restarted_seen, (unsigned long long)restart_step, data_frames,
                (unsigned long long)p.tx_drop[HK_CAN_DROP_BUSOFF]);
  assert_int_equal(busoff_seen, 1);
  assert_int_equal(restarted_seen, 1);
  assert_int_equal(restart_step, 10 + N);
  assert_int_equal(data_frames, 25 - N);
  assert_int_equal(p.tx_drop[HK_CAN_DROP_BUSOFF], N);
  assert_int_equal(p.inj_busoff, 1);
  assert_int_equal(p.inj_restarted, 1);
  assert_int_equal(c.rx_err[HK_CAN_ERRC_BUSOFF], 1);
  assert_int_equal(c.rx_err[HK_CAN_ERRC_RESTARTED], 1);
  assert_false(hk_can_port_is_busoff(&PLANT));
  close_pair();
}

static void test_error_injection(void **state) {
  (void)state;
  open_pair();
  uint8_t d[8] = {0, 0, CAN_ERR_PROT_STUFF, CAN_ERR_PROT_LOC_IDE, 0, 0, 7, 9};
  assert_int_equal(hk_can_fault_error(&PLANT, CAN_ERR_PROT, d), HK_CAN_SENT);
  hk_can_cfg rc = {.ifname = "vcan1", .record_all = true};
  hk_can_port rec;
  assert_int_equal(hk_can_port_open(&rec, &rc), HK_OK);
  assert_int_equal(hk_can_fault_error(&PLANT, CAN_ERR_PROT | CAN_ERR_CNT, d), HK_CAN_SENT);
  hk_port_poll_until(&CTRL, 0, 2);
  hk_can_frame seen[4];
  uint32_t ns = 0;
  for (int i = 0; i < 100 && !ns; i++) {
    hk_can_port_poll(&rec, 0, seen, 4, &ns);
    if (!ns) hk_port_wait(&rec, HK_CAN_WAIT_MS / 100);
  }
  hk_can_counts c = hk_can_port_counts(&CTRL);
  print_message("injected PROT, PROT|CNT: controller counted PROT %llu, CNT %llu\n",
                (unsigned long long)c.rx_err[HK_CAN_ERRC_PROT],
                (unsigned long long)c.rx_err[HK_CAN_ERRC_CNT]);
  assert_int_equal(c.rx_err[HK_CAN_ERRC_PROT], 2);
  assert_int_equal(c.rx_err[HK_CAN_ERRC_CNT], 1);
  assert_int_equal(hk_can_port_counts(&PLANT).inj_err_frames, 2);
  assert_int_equal(ns, 1);
  assert_int_equal(seen[0].id, CAN_ERR_PROT | CAN_ERR_CNT);
  assert_memory_equal(seen[0].data, d, 8);
  hk_can_port_close(&rec);
  close_pair();
}

int main(void) {
  int env = hk_can_test_env();
  if (env) return env;
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_schedule_on_bus),
    cmocka_unit_test(test_timeouts),
    cmocka_unit_test(test_drop),
    cmocka_unit_test(test_delay),
    cmocka_unit_test(test_busoff),
    cmocka_unit_test(test_error_injection),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
