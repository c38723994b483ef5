/* hk_can_test.h - helpers of the SocketCAN tests (tests/p_can): the guest check, a raw socket
 * of the test's own (an independent peer written against linux/can.h alone, not through the
 * port), bounded waits, and steps of a lockstep loop. Header-only; test code, not real time. */
#ifndef HK_CAN_TEST_H
#define HK_CAN_TEST_H

#define _GNU_SOURCE
#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#include "hk_can_port.h"

/** Exit status CTest counts as skipped (SKIP_RETURN_CODE in tests/p_can/CMakeLists.txt). */
#define HK_CAN_SKIP 77
/** Bound of every wait for a frame (ms): generous, an emulated guest is slow. */
#define HK_CAN_WAIT_MS 2000

/** Call first in main: where this kernel has no CAN or no vcan0..vcan3, say so and return
 *  HK_CAN_SKIP (a host run outside the guest), or 1 inside the guest (HK_CANVM=1), where it
 *  must work; 0 when the test can run. */
static inline int hk_can_test_env(void) {
  const char *vm = getenv("HK_CANVM");
  bool in_vm = vm && strcmp(vm, "1") == 0;
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  const char *why = NULL;
  if (s < 0) why = "no AF_CAN in this kernel";
  else {
    static const char *const need[] = {"vcan0", "vcan1", "vcan2", "vcan3"};
    for (unsigned i = 0; i < sizeof need / sizeof need[0]; i++)
      if (!if_nametoindex(need[i])) why = "no vcan0..vcan3 here";
    close(s);
  }
  if (!why) return 0;
  if (in_vm) {
    printf("FAIL: %s inside the CAN guest\n", why);
    return 1;
  }
  printf("SKIP: %s: this test runs in the QEMU guest (ctest -R can_vm_suite, or "
         "tests/support/hk_canvm.sh --ctest BUILD_DIR)\n", why);
  return HK_CAN_SKIP;
}

/** A raw CAN socket of the test's own on ifname (FD frames on, all error classes, optional
 *  exact filter on one id); exits on failure. */
static inline int hk_raw_open(const char *ifname, bool fd, bool err_frames) {
  int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) { perror("socket(PF_CAN)"); exit(2); }
  int on = 1;
  if (fd && setsockopt(s, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
    perror("CAN_RAW_FD_FRAMES"); exit(2);
  }
  if (err_frames) {
    can_err_mask_t m = CAN_ERR_MASK;
    if (setsockopt(s, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &m, sizeof m) < 0) {
      perror("CAN_RAW_ERR_FILTER"); exit(2);
    }
  }
  struct sockaddr_can a;
  memset(&a, 0, sizeof a);
  a.can_family = AF_CAN;
  a.can_ifindex = (int)if_nametoindex(ifname);
  if (bind(s, (struct sockaddr *)&a, sizeof a) < 0) { perror("bind"); exit(2); }
  return s;
}

/** Write a classic frame with the kernel's can_id (flags included) and dlc. */
static inline void hk_raw_send(int s, canid_t id, uint8_t dlc, const uint8_t *data) {
  struct can_frame f;
  memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = dlc;
  if (data) memcpy(f.data, data, dlc > 8 ? 8 : dlc);
  if (write(s, &f, CAN_MTU) != (ssize_t)CAN_MTU) { perror("raw write"); exit(2); }
}

/** Write a CAN FD frame. */
static inline void hk_raw_send_fd(int s, canid_t id, uint8_t len, uint8_t flags, const uint8_t *data) {
  struct canfd_frame f;
  memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = len;
  f.flags = flags;
  if (data) memcpy(f.data, data, len);
  if (write(s, &f, CANFD_MTU) != (ssize_t)CANFD_MTU) { perror("raw write fd"); exit(2); }
}

/** Read one frame from a raw socket within ms; returns bytes read (CAN_MTU / CANFD_MTU) or 0. */
static inline ssize_t hk_raw_recv(int s, struct canfd_frame *f, int ms) {
  struct pollfd pf = {.fd = s, .events = POLLIN};
  if (poll(&pf, 1, ms) <= 0) return 0;
  ssize_t n = read(s, f, sizeof *f);
  return n > 0 ? n : 0;
}

/** Discard whatever a raw socket has queued. */
static inline void hk_raw_drain(int s) {
  struct canfd_frame f;
  while (recv(s, &f, sizeof f, MSG_DONTWAIT) > 0) {}
}

/** Wait (bounded) until the port's socket is readable. */
static inline bool hk_port_wait(const hk_can_port *p, int ms) {
  struct pollfd pf = {.fd = p->fd, .events = POLLIN};
  return poll(&pf, 1, ms) > 0;
}

/** Poll the port at step now until it has read `want` more data and error frames in total (rx
 *  counters), or HK_CAN_WAIT_MS passed; returns the union of the fresh masks. */
static inline uint32_t hk_port_poll_until(hk_can_port *p, uint64_t now, uint64_t want) {
  hk_can_counts c0 = hk_can_port_counts(p);
  uint64_t base = c0.rx_ok + c0.rx_unexpected + c0.rx_bad_len + c0.rx_err_frames;
  uint32_t fresh = 0;
  for (int tries = 0; tries < 100; tries++) {
    fresh |= hk_can_port_poll(p, now, NULL, 0, NULL);
    hk_can_counts c = hk_can_port_counts(p);
    if (c.rx_ok + c.rx_unexpected + c.rx_bad_len + c.rx_err_frames >= base + want) break;
    hk_port_wait(p, HK_CAN_WAIT_MS / 100);
  }
  return fresh;
}

/** CLOCK_REALTIME and CLOCK_MONOTONIC in ns. */
static inline int64_t hk_rt_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}
static inline int64_t hk_mono_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

#endif
