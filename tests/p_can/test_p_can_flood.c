/* test_p_can_flood.c - floods that fill the transmit queue and the receive queue of the
 * SocketCAN port (ports/socketcan/hk_can_port.h) inside the QEMU guest (label can).
 *
 * Plain vcan never pushes back (no queue: a write is delivered at once), so the transmit floods
 * run on the guest's vcan2, whose tbf qdisc behaves like a 500 kbit/s controller behind a
 * 10-frame queue (tests/support/hk_canvm.sh).
 * - ENOBUFS: 200 periods of 50 frames each on vcan2; every attempt is either written or counted
 *   as a drop (ok + drops == attempts), ENOBUFS drops happen, the port sends again once the
 *   queue drained; the socket is non-blocking;
 * - EAGAIN: the same with SO_SNDBUF at the kernel's minimum: the send buffer fills first;
 * - receive queue: 5000 frames at a controller whose SO_RCVBUF is small and who does not read;
 *   then its polls (bounded at HK_CAN_POLL_MAX frames each) read what was queued and the
 *   socket's own drop count (SO_RXQ_OVFL) accounts for the rest: received + dropped == sent,
 *   several polls stopping at the bound.
 * Send times per call and per period are printed, never asserted (an emulated guest). */
#include "hk_can_test.h"

#include <fcntl.h>

#include "hk_test.h"

enum { PERIODS = 200, BURST = 50 };

typedef struct stats {
  double max_us, sum_us, period_max_us;
  uint64_t n;
} stats;

static void flood(const char *ifname, int sndbuf, hk_can_counts *out, stats *st) {
  static const hk_can_tx_def tx[] = {{.id = 0x55, .len = 8, .period = 1}};
  hk_can_cfg c = {.ifname = ifname, .n_tx = 1, .tx = tx, .sndbuf = sndbuf};
  hk_can_port p;
  if (hk_can_port_open(&p, &c) != HK_OK) fail_msg("%s", hk_can_port_error(&p));
  assert_true(fcntl(p.fd, F_GETFL) & O_NONBLOCK);
  memset(st, 0, sizeof *st);
  for (uint64_t step = 0; step < PERIODS; step++) {
    hk_can_port_poll(&p, step, NULL, 0, NULL);
    int64_t p0 = hk_mono_ns();
    for (int k = 0; k < BURST; k++) {
      uint8_t d[8] = {(uint8_t)step, (uint8_t)k};
      int64_t t0 = hk_mono_ns();
      int r = hk_can_port_send_tx(&p, 0, d);
      double us = (double)(hk_mono_ns() - t0) / 1e3;
      assert_true(r == HK_CAN_SENT || r == HK_CAN_DROP_ENOBUFS || r == HK_CAN_DROP_EAGAIN);
      st->sum_us += us;
      if (us > st->max_us) st->max_us = us;
      st->n++;
    }
    double pus = (double)(hk_mono_ns() - p0) / 1e3;
    if (pus > st->period_max_us) st->period_max_us = pus;
  }
  /* the queue drains at the bus rate (about 4000 frames/s): the port sends again */
  struct timespec ts = {0, 50 * 1000000L};
  nanosleep(&ts, NULL);
  assert_int_equal(hk_can_port_send_tx(&p, 0, NULL), HK_CAN_SENT);
  *out = hk_can_port_counts(&p);
  hk_can_port_close(&p);
}

static void report(const char *what, const hk_can_counts *c, const stats *st) {
  print_message("%s: %d periods x %d frames: ok %llu, ENOBUFS %llu, EAGAIN %llu, other %llu; "
                "send %.1f us mean, %.1f us max; period %.1f us max\n", what, PERIODS, BURST,
                (unsigned long long)c->tx_ok, (unsigned long long)c->tx_drop[HK_CAN_DROP_ENOBUFS],
                (unsigned long long)c->tx_drop[HK_CAN_DROP_EAGAIN],
                (unsigned long long)c->tx_drop[HK_CAN_DROP_OTHER], st->sum_us / (double)st->n,
                st->max_us, st->period_max_us);
}

static void test_enobufs(void **state) {
  (void)state;
  hk_can_counts c;
  stats st;
  flood("vcan2", 0, &c, &st);
  report("vcan2 (500 kbit/s, 10-frame queue), default SO_SNDBUF", &c, &st);
  uint64_t drops = c.tx_drop[HK_CAN_DROP_ENOBUFS] + c.tx_drop[HK_CAN_DROP_EAGAIN] + c.tx_drop[HK_CAN_DROP_OTHER];
  assert_int_equal(c.tx_ok + drops, PERIODS * BURST + 1);
  assert_true(c.tx_drop[HK_CAN_DROP_ENOBUFS] > 0);
  assert_true(c.tx_ok > 10);
}

static void test_eagain(void **state) {
  (void)state;
  hk_can_counts c;
  stats st;
  flood("vcan2", 1, &c, &st); /* the kernel raises it to its minimum (4608 bytes here) */
  report("vcan2, SO_SNDBUF at its minimum", &c, &st);
  uint64_t drops = c.tx_drop[HK_CAN_DROP_ENOBUFS] + c.tx_drop[HK_CAN_DROP_EAGAIN] + c.tx_drop[HK_CAN_DROP_OTHER];
  assert_int_equal(c.tx_ok + drops, PERIODS * BURST + 1);
  assert_true(c.tx_drop[HK_CAN_DROP_EAGAIN] > 0);
}

static void test_plain_vcan(void **state) {
  (void)state;
  /* the same flood on plain vcan0: nothing pushes back, every frame is written */
  hk_can_counts c;
  stats st;
  flood("vcan0", 0, &c, &st);
  report("vcan0 (no queue)", &c, &st);
  assert_int_equal(c.tx_ok, PERIODS * BURST + 1);
}

static void test_receive_flood(void **state) {
  (void)state;
  enum { SENT = 5000 };
  static const hk_can_tx_def tx[] = {{.id = 0x66, .len = 8, .period = 1}};
  static const hk_can_rx_def rx[] = {{.id = 0x66, .len = 8, .timeout = 0}};
  hk_can_cfg pc = {.ifname = "vcan0", .n_tx = 1, .tx = tx};
  /* room for a few hundred frames: several bounded polls, and most of the flood dropped */
  hk_can_cfg cc = {.ifname = "vcan0", .n_rx = 1, .rx = rx, .rcvbuf = 100000};
  hk_can_port plant, ctrl;
  assert_int_equal(hk_can_port_open(&plant, &pc), HK_OK);
  assert_int_equal(hk_can_port_open(&ctrl, &cc), HK_OK);
  for (int k = 0; k < SENT; k++) {
    uint8_t d[8] = {(uint8_t)k, (uint8_t)(k >> 8)};
    assert_int_equal(hk_can_port_send_tx(&plant, 0, d), HK_CAN_SENT);
  }
  uint32_t polls = 0;
  uint64_t before;
  do {
    before = hk_can_port_counts(&ctrl).rx_ok;
    hk_can_port_poll(&ctrl, polls++, NULL, 0, NULL);
  } while (hk_can_port_counts(&ctrl).rx_ok > before);
  /* the socket reports its drop count with the next frame it queues */
  assert_int_equal(hk_can_port_send_tx(&plant, 0, NULL), HK_CAN_SENT);
  hk_port_poll_until(&ctrl, polls, 1);
  hk_can_counts c = hk_can_port_counts(&ctrl);
  print_message("receive flood: %d frames sent, %llu read in %u polls (%llu stopped at %d), "
                "%llu dropped by the socket\n", SENT + 1, (unsigned long long)c.rx_ok, polls,
                (unsigned long long)c.rx_bounded, HK_CAN_POLL_MAX,
                (unsigned long long)c.rx_kernel_drops);
  assert_true(c.rx_kernel_drops > 0);
  assert_int_equal(c.rx_ok + c.rx_kernel_drops, SENT + 1);
  assert_true(c.rx_bounded > 0);
  assert_true(polls >= c.rx_bounded);
  hk_can_port_close(&plant);
  hk_can_port_close(&ctrl);
}

int main(void) {
  int env = hk_can_test_env();
  if (env) return env;
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_enobufs),
    cmocka_unit_test(test_eagain),
    cmocka_unit_test(test_plain_vcan),
    cmocka_unit_test(test_receive_flood),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
