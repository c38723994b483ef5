/* test_p_can_frames.c - the SocketCAN port's frame layer (ports/socketcan/hk_can_port.h) on
 * real vcan sockets inside the QEMU guest (label can; tests/support/hk_canvm.sh).
 *
 * Two ports on vcan0 play the plant and the controller; a raw socket of the test's own (written
 * against linux/can.h alone) is the independent peer that sends foreign, wrong-length and error
 * frames and reads what a port wrote.
 * - classic 11-bit, 29-bit (an 11-bit 0x123 and a 29-bit 0x123 kept apart), remote frames and
 *   CAN FD 64-byte BRS frames cross plant -> controller -> plant intact (id, len, flags, bytes),
 *   with a kernel timestamp inside [before the send, after the read] of CLOCK_REALTIME and the
 *   interface index; the raw peer reads the same bytes the port wrote;
 * - kernel filters: foreign ids from the raw peer never arrive (nothing counted, nothing seen);
 *   with HK_CAN_FILTER_NONE the same frames are counted as unexpected, one each;
 * - a configured id with a wrong DLC, a classic frame where FD is configured and the reverse:
 *   counted as bad length, not accepted, the last good frame kept;
 * - error frames written with CAN_ERR_FLAG by the raw peer (vcan carries them): counted per
 *   class, one class and several at once, never accepted as data; record_all passes them on;
 * - refusals naming the interface: no such interface, CAN FD on vcan3 (MTU 16), bad
 *   definitions (duplicate ids, an 11-bit id above 0x7FF, FD length 9, FD on a classic port);
 *   invalid frames at send time counted as HK_CAN_DROP_INVALID. */
#include "hk_can_test.h"

#include "hk_test.h"

static hk_can_port PLANT, CTRL;

/* the plant sends 0x123 (8), 0x123 29-bit (3), 0x7E0 FD 64 BRS, 0x321 remote (dlc 2);
 * the controller sends 0x18DAF110 29-bit (8), 0x200 (1), 0x7E8 FD 12 */
static const hk_can_tx_def PLANT_TX[] = {
  {.id = 0x123, .len = 8, .period = 1},
  {.id = 0x123 | HK_CAN_EFF, .len = 3, .period = 1},
  {.id = 0x7E0, .len = 64, .flags = HK_CAN_FD | HK_CAN_BRS, .period = 1},
  {.id = 0x321, .len = 2, .flags = HK_CAN_RTR, .period = 1},
};
static const hk_can_rx_def CTRL_RX[] = {
  {.id = 0x123, .len = 8},
  {.id = 0x123 | HK_CAN_EFF, .len = 3},
  {.id = 0x7E0, .len = 64, .flags = HK_CAN_FD},
  {.id = 0x321, .len = 2, .flags = HK_CAN_RTR},
};
static const hk_can_tx_def CTRL_TX[] = {
  {.id = 0x18DAF110 | HK_CAN_EFF, .len = 8, .period = 1},
  {.id = 0x200, .len = 1, .period = 1},
  {.id = 0x7E8, .len = 12, .flags = HK_CAN_FD, .period = 1},
};
static const hk_can_rx_def PLANT_RX[] = {
  {.id = 0x18DAF110 | HK_CAN_EFF, .len = 8},
  {.id = 0x200, .len = 1},
  {.id = 0x7E8, .len = 12, .flags = HK_CAN_FD},
};

static void open_pair(uint32_t ctrl_filter, bool record_all) {
  hk_can_cfg pc = {.ifname = "vcan0", .fd = true, .n_rx = 3, .rx = PLANT_RX, .n_tx = 4,
                   .tx = PLANT_TX};
  hk_can_cfg cc = {.ifname = "vcan0", .fd = true, .n_rx = 4, .rx = CTRL_RX, .n_tx = 3,
                   .tx = CTRL_TX, .filter = ctrl_filter, .record_all = record_all};
  hk_status s = hk_can_port_open(&PLANT, &pc);
  if (s != HK_OK) print_message("plant open: %s\n", hk_can_port_error(&PLANT));
  assert_int_equal(s, HK_OK);
  s = hk_can_port_open(&CTRL, &cc);
  if (s != HK_OK) print_message("controller open: %s\n", hk_can_port_error(&CTRL));
  assert_int_equal(s, HK_OK);
}

static void close_pair(void) {
  hk_can_port_close(&PLANT);
  hk_can_port_close(&CTRL);
}

static void fill(uint8_t *d, uint32_t n, uint32_t seed) {
  for (uint32_t i = 0; i < n; i++) d[i] = (uint8_t)(seed * 31u + i * 7u + 1u);
}

static void test_roundtrip(void **state) {
  (void)state;
  open_pair(HK_CAN_FILTER_KERNEL, false);
  int peer = hk_raw_open("vcan0", true, false);
  const int ifindex = (int)if_nametoindex("vcan0");
  for (uint32_t round = 0; round < 20; round++) {
    uint8_t d[4][64];
    int64_t t0 = hk_rt_ns();
    for (uint32_t i = 0; i < 4; i++) {
      fill(d[i], 64, round * 4 + i);
      assert_int_equal(hk_can_port_send_tx(&PLANT, i, d[i]), HK_CAN_SENT);
    }
    uint32_t fresh = hk_port_poll_until(&CTRL, round, 4);
    int64_t t1 = hk_rt_ns();
    assert_int_equal(fresh, 0xF);
    for (uint32_t i = 0; i < 4; i++) {
      const hk_can_frame *f = hk_can_port_last(&CTRL, i);
      assert_int_equal(f->id, PLANT_TX[i].id);
      assert_int_equal(f->len, PLANT_TX[i].len);
      assert_int_equal(f->flags & ~HK_CAN_TS_KERNEL, PLANT_TX[i].flags);
      assert_int_equal(f->rx, i);
      assert_int_equal(f->ifindex, ifindex);
      if (!(PLANT_TX[i].flags & HK_CAN_RTR)) assert_memory_equal(f->data, d[i], f->len);
      assert_true(f->t_ns >= t0 && f->t_ns <= t1);
      if (round == 0)
        print_message("rx %u: id 0x%X len %u flags 0x%X, %s timestamp %.1f us after the send\n",
                      i, f->id & ~HK_CAN_EFF, f->len, f->flags,
                      (f->flags & HK_CAN_TS_KERNEL) ? "kernel" : "software",
                      (double)(f->t_ns - t0) / 1e3);
    }
    /* the independent reader saw the same frames as the kernel carried them */
    for (uint32_t i = 0; i < 4; i++) {
      struct canfd_frame r;
      ssize_t n = hk_raw_recv(peer, &r, HK_CAN_WAIT_MS);
      assert_int_equal(n, i == 2 ? (ssize_t)CANFD_MTU : (ssize_t)CAN_MTU);
      static const canid_t want[] = {0x123, 0x123 | CAN_EFF_FLAG, 0x7E0, 0x321 | CAN_RTR_FLAG};
      assert_int_equal(r.can_id, want[i]);
      assert_int_equal(r.len, PLANT_TX[i].len);
      if (i == 2) assert_true(r.flags & CANFD_BRS);
      if (i != 3) assert_memory_equal(r.data, d[i], r.len);
    }
    /* and back */
    uint8_t e[3][64];
    for (uint32_t i = 0; i < 3; i++) {
      fill(e[i], 64, 1000 + round * 3 + i);
      assert_int_equal(hk_can_port_send_tx(&CTRL, i, e[i]), HK_CAN_SENT);
    }
    fresh = hk_port_poll_until(&PLANT, round, 3);
    assert_int_equal(fresh, 0x7);
    for (uint32_t i = 0; i < 3; i++) {
      const hk_can_frame *f = hk_can_port_last(&PLANT, i);
      assert_int_equal(f->id, CTRL_TX[i].id);
      assert_int_equal(f->len, CTRL_TX[i].len);
      assert_memory_equal(f->data, e[i], f->len);
    }
    hk_raw_drain(peer);
  }
  hk_can_counts pc = hk_can_port_counts(&PLANT), cc = hk_can_port_counts(&CTRL);
  print_message("plant tx_ok %llu rx_ok %llu; controller tx_ok %llu rx_ok %llu\n",
                (unsigned long long)pc.tx_ok, (unsigned long long)pc.rx_ok,
                (unsigned long long)cc.tx_ok, (unsigned long long)cc.rx_ok);
  assert_int_equal(pc.tx_ok, 80);
  assert_int_equal(cc.rx_ok, 80);
  assert_int_equal(cc.tx_ok, 60);
  assert_int_equal(pc.rx_ok, 60);
  assert_int_equal(cc.rx_unexpected + cc.rx_bad_len + pc.rx_unexpected + pc.rx_bad_len, 0);
  close(peer);
  close_pair();
}

/* foreign ids from the raw peer: 0x124, 0x122, 29-bit 0x18DAF111, 29-bit 0x7E0 (the 11-bit id's
 * number), 0x123 as a remote frame, 11-bit 0x200 as a 29-bit id */
static void send_foreign(int peer) {
  static const uint8_t d[8] = {9, 9, 9, 9, 9, 9, 9, 9};
  hk_raw_send(peer, 0x124, 8, d);
  hk_raw_send(peer, 0x122, 8, d);
  hk_raw_send(peer, 0x18DAF111 | CAN_EFF_FLAG, 8, d);
  hk_raw_send(peer, 0x7E0 | CAN_EFF_FLAG, 8, d);
  hk_raw_send(peer, 0x123 | CAN_RTR_FLAG, 8, NULL);
  hk_raw_send(peer, 0x200 | CAN_EFF_FLAG, 1, d);
}

static void test_filters(void **state) {
  (void)state;
  /* kernel filter: the controller hears nothing of them; a sentinel frame after them proves
   * the socket was read past them */
  open_pair(HK_CAN_FILTER_KERNEL, true);
  int peer = hk_raw_open("vcan0", true, false);
  send_foreign(peer);
  uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  hk_raw_send(peer, 0x123, 8, d);
  hk_can_frame seen[16];
  uint32_t ns = 0, total = 0;
  for (int i = 0; i < 100 && total < 1; i++) {
    hk_can_port_poll(&CTRL, 0, seen + total, 16 - total, &ns);
    total += ns;
    if (!total) hk_port_wait(&CTRL, HK_CAN_WAIT_MS / 100);
  }
  hk_can_counts c = hk_can_port_counts(&CTRL);
  print_message("kernel filter: 6 foreign frames sent, seen %u frame(s), unexpected %llu\n",
                total, (unsigned long long)c.rx_unexpected);
  assert_int_equal(total, 1);
  assert_int_equal(seen[0].id, 0x123);
  assert_int_equal(c.rx_ok, 1);
  assert_int_equal(c.rx_unexpected, 0);
  close_pair();

  /* no kernel filter: the port's own matching counts each of them */
  open_pair(HK_CAN_FILTER_NONE, true);
  send_foreign(peer);
  hk_raw_send(peer, 0x123, 8, d);
  hk_port_poll_until(&CTRL, 0, 7);
  c = hk_can_port_counts(&CTRL);
  print_message("no kernel filter: unexpected %llu, ok %llu\n",
                (unsigned long long)c.rx_unexpected, (unsigned long long)c.rx_ok);
  assert_int_equal(c.rx_unexpected, 6);
  assert_int_equal(c.rx_ok, 1);
  assert_int_equal(c.rx_bad_len, 0);
  close(peer);
  close_pair();
}

static void test_bad_length(void **state) {
  (void)state;
  open_pair(HK_CAN_FILTER_KERNEL, false);
  int peer = hk_raw_open("vcan0", true, false);
  uint8_t good[64], bad[64];
  fill(good, 64, 5);
  memset(bad, 0xEE, sizeof bad);
  hk_raw_send(peer, 0x123, 8, good);             /* accepted */
  hk_raw_send_fd(peer, 0x7E0, 64, CANFD_BRS, good); /* accepted */
  hk_port_poll_until(&CTRL, 0, 2);
  hk_raw_send(peer, 0x123, 4, bad);              /* dlc 4 where 8 is configured */
  hk_raw_send(peer, 0x123, 0, bad);              /* dlc 0 */
  hk_raw_send(peer, 0x123 | CAN_EFF_FLAG, 8, bad); /* 29-bit 0x123 has length 3 */
  hk_raw_send_fd(peer, 0x123, 8, 0, bad);        /* FD where classic is configured */
  hk_raw_send(peer, 0x7E0, 8, bad);              /* classic where FD is configured */
  hk_raw_send_fd(peer, 0x7E0, 48, CANFD_BRS, bad); /* FD, 48 bytes where 64 are */
  hk_port_poll_until(&CTRL, 1, 6);
  hk_can_counts c = hk_can_port_counts(&CTRL);
  print_message("bad length: %llu counted, %llu accepted\n", (unsigned long long)c.rx_bad_len,
                (unsigned long long)c.rx_ok);
  assert_int_equal(c.rx_bad_len, 6);
  assert_int_equal(c.rx_ok, 2);
  assert_memory_equal(hk_can_port_last(&CTRL, 0)->data, good, 8);
  assert_memory_equal(hk_can_port_last(&CTRL, 2)->data, good, 64);
  close(peer);
  close_pair();
}

static void test_error_frames(void **state) {
  (void)state;
  open_pair(HK_CAN_FILTER_KERNEL, true);
  int peer = hk_raw_open("vcan0", false, false);
  /* one frame per class, then one carrying CRTL | BUSOFF | RESTARTED */
  for (uint32_t b = 0; b < HK_CAN_ERRC_N; b++) {
    uint8_t d[8] = {0};
    if (b == HK_CAN_ERRC_CRTL) d[1] = CAN_ERR_CRTL_TX_PASSIVE;
    hk_raw_send(peer, CAN_ERR_FLAG | (1u << b), CAN_ERR_DLC, d);
  }
  hk_raw_send(peer, CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED, 8, NULL);
  hk_can_frame seen[16];
  uint32_t total = 0, ns = 0, fresh = 0;
  for (int i = 0; i < 100 && total < HK_CAN_ERRC_N + 1; i++) {
    fresh |= hk_can_port_poll(&CTRL, 0, seen + total, 16 - total, &ns);
    total += ns;
    if (total < HK_CAN_ERRC_N + 1) hk_port_wait(&CTRL, HK_CAN_WAIT_MS / 100);
  }
  hk_can_counts c = hk_can_port_counts(&CTRL);
  print_message("error frames: %llu read; per class:", (unsigned long long)c.rx_err_frames);
  for (uint32_t b = 0; b < HK_CAN_ERRC_N; b++) print_message(" %llu", (unsigned long long)c.rx_err[b]);
  print_message("\n");
  assert_int_equal(c.rx_err_frames, HK_CAN_ERRC_N + 1);
  for (uint32_t b = 0; b < HK_CAN_ERRC_N; b++) {
    uint64_t want = (b == HK_CAN_ERRC_CRTL || b == HK_CAN_ERRC_BUSOFF || b == HK_CAN_ERRC_RESTARTED) ? 2 : 1;
    assert_int_equal(c.rx_err[b], want);
  }
  assert_int_equal(fresh, 0);
  assert_int_equal(c.rx_ok + c.rx_unexpected + c.rx_bad_len, 0);
  /* record_all passes them on, flagged, with their data */
  assert_int_equal(total, HK_CAN_ERRC_N + 1);
  assert_true(seen[HK_CAN_ERRC_CRTL].flags & HK_CAN_ERR);
  assert_int_equal(seen[HK_CAN_ERRC_CRTL].id, CAN_ERR_CRTL);
  assert_int_equal(seen[HK_CAN_ERRC_CRTL].data[1], CAN_ERR_CRTL_TX_PASSIVE);
  assert_int_equal(seen[HK_CAN_ERRC_N].rx, HK_CAN_RX_NONE);
  /* the plant's port did not ask for record_all: it counted them too */
  hk_port_poll_until(&PLANT, 0, HK_CAN_ERRC_N + 1);
  assert_int_equal(hk_can_port_counts(&PLANT).rx_err_frames, HK_CAN_ERRC_N + 1);
  close(peer);
  close_pair();
}

static void test_refusals(void **state) {
  (void)state;
  hk_can_port p;
  hk_can_cfg c = {.ifname = "vcan9"};
  assert_int_equal(hk_can_port_open(&p, &c), HK_ENOTFOUND);
  print_message("%s\n", hk_can_port_error(&p));
  assert_non_null(strstr(hk_can_port_error(&p), "vcan9"));
  assert_non_null(strstr(hk_can_port_error(&p), "no such CAN interface"));
  assert_int_equal(p.fd, -1);

  c = (hk_can_cfg){.ifname = "vcan3", .fd = true};
  assert_int_equal(hk_can_port_open(&p, &c), HK_EINVAL);
  print_message("%s\n", hk_can_port_error(&p));
  assert_non_null(strstr(hk_can_port_error(&p), "vcan3"));
  assert_non_null(strstr(hk_can_port_error(&p), "MTU is 16"));
  c.fd = false; /* the classic interface works for classic frames */
  assert_int_equal(hk_can_port_open(&p, &c), HK_OK);
  assert_string_equal(hk_can_port_error(&p), "");
  hk_can_port_close(&p);
  hk_can_port_close(&p); /* idempotent */

  static const hk_can_rx_def dup[] = {{.id = 0x10, .len = 1}, {.id = 0x10, .len = 2}};
  static const hk_can_rx_def big[] = {{.id = 0x800, .len = 1}};
  static const hk_can_rx_def len9[] = {{.id = 0x10, .len = 9, .flags = HK_CAN_FD}};
  static const hk_can_tx_def fdtx[] = {{.id = 0x10, .len = 12, .flags = HK_CAN_FD}};
  static const hk_can_rx_def both[] = {{.id = 0x10, .len = 1}, {.id = 0x10 | HK_CAN_EFF, .len = 1}};
  c = (hk_can_cfg){.ifname = "vcan0", .fd = true, .n_rx = 2, .rx = dup};
  assert_int_equal(hk_can_port_open(&p, &c), HK_EINVAL);
  print_message("%s\n", hk_can_port_error(&p));
  assert_non_null(strstr(hk_can_port_error(&p), "same id"));
  c = (hk_can_cfg){.ifname = "vcan0", .n_rx = 1, .rx = big};
  assert_int_equal(hk_can_port_open(&p, &c), HK_EINVAL);
  c = (hk_can_cfg){.ifname = "vcan0", .fd = true, .n_rx = 1, .rx = len9};
  assert_int_equal(hk_can_port_open(&p, &c), HK_EINVAL);
  c = (hk_can_cfg){.ifname = "vcan0", .n_tx = 1, .tx = fdtx};
  assert_int_equal(hk_can_port_open(&p, &c), HK_EINVAL);
  print_message("%s\n", hk_can_port_error(&p));
  assert_non_null(strstr(hk_can_port_error(&p), "FD on a classic port"));
  c = (hk_can_cfg){.ifname = "vcan0", .n_rx = 2, .rx = both}; /* 11- and 29-bit 0x10 differ */
  assert_int_equal(hk_can_port_open(&p, &c), HK_OK);

  /* invalid frames at send time: counted, nothing written */
  hk_can_frame f = {.id = 0x10, .len = 9};
  assert_int_equal(hk_can_port_send(&p, &f), HK_CAN_DROP_INVALID);
  f = (hk_can_frame){.id = 0x10, .len = 12, .flags = HK_CAN_FD}; /* FD on a classic port */
  assert_int_equal(hk_can_port_send(&p, &f), HK_CAN_DROP_INVALID);
  f = (hk_can_frame){.id = 0x800, .len = 1};
  assert_int_equal(hk_can_port_send(&p, &f), HK_CAN_DROP_INVALID);
  assert_int_equal(hk_can_port_send_tx(&p, 5, NULL), HK_CAN_DROP_INVALID);
  assert_int_equal(hk_can_port_counts(&p).tx_drop[HK_CAN_DROP_INVALID], 4);
  assert_int_equal(hk_can_port_counts(&p).tx_ok, 0);
  assert_null(hk_can_port_last(&p, 2));
  hk_can_port_close(&p);
}

int main(void) {
  int env = hk_can_test_env();
  if (env) return env;
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_roundtrip),
    cmocka_unit_test(test_filters),
    cmocka_unit_test(test_bad_length),
    cmocka_unit_test(test_error_frames),
    cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
