/* hk_pid_servo_can.c - the servo's position controller (the law of hk_pid_law.h, the defaults
 * and figures of hk_pid_servo) over SocketCAN: it closes the loop of a plant run with the CAN
 * glue (ports/socketcan/hk_can_glue.h, `hilkit run servo --can IFACE`) in a process of its own.
 *
 *   hk_pid_servo_can [--iface IF] [--base-id N] [--ext] [--fd] [--period-us US] [--speed S]
 *                    [--kp KP] [--ki KI] [--kd KD] [--tf S] [--umax V] [--iband RAD]
 *                    [--idead RAD] [--ref PROFILE] [--settle S] [--t S] [--idle S] [--quiet]
 *
 * Frames: the mirror of the servo's default mapping (hk_can_map_default with the same
 * --base-id, --ext, --fd, --period-us as the plant's; the controller builds the servo system
 * only to make it): it receives the plant's TX frames (servo_out0.. : theta_enc, w_enc, ...)
 * and sends the plant's RX frame servo_in0 (u_a). It answers every servo_out0 frame (the one
 * carrying theta_enc) at once with one servo_in0 frame; its other signals (none for the servo)
 * take their safe values.
 *
 * Plant time: CAN frames carry no step, and the default mapping stays what the DBC of
 * `hilkit dbc servo` says, so the controller counts: the n-th servo_out0 frame received (n = 0,
 * 1, ...) is taken as plant time t = n * period (period = --period-us, the frames' period, the
 * plant's I/O period by default). Exact while the bus loses nothing; a frame dropped, held or
 * suppressed by a fault makes the controller's clock lag, as a real controller's would (it
 * sees the bus, not the plant). Receive timestamps (the kernel's) only feed the gap figures.
 *
 * Exit: SIGINT/SIGTERM, plant time >= --t, or no frame for --idle s (default 3) after the first
 * one. Then one summary line on stdout: hk_pid_servo's key=value pairs, then the CAN figures:
 *   rx_out0= frames answered (= periods), rx_frames= all data frames received, rx_id_<hex>=
 *   per plant TX frame, sent= answers written, tx_drops= answers not written, err_frames=
 *   error frames received, err_<class>= per class (protocol, bus-off, restarted, ...),
 *   kernel_drops= frames the socket lost, unexpected= / bad_len= (foreign frames), gaps=
 *   intervals between servo_out0 frames longer than 3 nominal wall periods (period / --speed,
 *   default speed 1), max_gap_ms= the longest interval.
 * Before its loop it writes "hk_pid_servo_can: listening on IF" to stderr (a test waits for it).
 */
#define _POSIX_C_SOURCE 200809L
#include "hk_can_glue.h" /* first: the frame layer's and the signal layer's counters (see there) */

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hk_pid_law.h"
#include "hk_plant.h"
#include "plants/plants.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) {
  (void)sig;
  g_stop = 1;
}

static hk_pid_law L;
static hk_pid S;
static hk_system sys;
static hk_can_map map;
static hk_can_port port;
static hk_can_frame seen[HK_CAN_POLL_MAX];

static void usage(FILE *f) {
  fprintf(f, "usage: hk_pid_servo_can [--iface IF] [--base-id N] [--ext] [--fd] [--period-us US] [--speed S]\n"
             "                        [--kp KP] [--ki KI] [--kd KD] [--tf S] [--umax V] [--iband RAD]\n"
             "                        [--idead RAD] [--ref step[:AMP[:T0]] | square[:AMP[:PERIOD[:T0]]]]\n"
             "                        [--settle S] [--t S] [--idle S] [--quiet]\n");
}

static double mono_s(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
  const char *iface = "vcan0";
  hk_can_map_opts mo;
  hk_can_map_opts_default(&mo);
  double t_stop = 0, idle = 3, speed = 1;
  int quiet = 0;
  hk_pid_law_default(&L);
  for (int k = 1; k < argc; k++) {
    const char *a = argv[k];
    if (!strcmp(a, "--quiet")) {
      quiet = 1;
      continue;
    }
    if (!strcmp(a, "--ext")) {
      mo.ext = 1;
      continue;
    }
    if (!strcmp(a, "--fd")) {
      mo.fd = 1;
      continue;
    }
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    }
    if (k + 1 >= argc) {
      fprintf(stderr, "hk_pid_servo_can: %s needs a value\n", a);
      usage(stderr);
      return 2;
    }
    const char *v = argv[++k];
    double x = 0.0;
    int ok = 1;
    if (!strcmp(a, "--iface")) iface = v;
    else if (!strcmp(a, "--ref")) ok = hk_pid_parse_ref(&L, v);
    else if (!strcmp(a, "--base-id")) {
      char *end;
      errno = 0;
      unsigned long id = strtoul(v, &end, 0);
      ok = *v && !*end && errno == 0 && id <= HK_CAN_EFF_MAX;
      mo.base_id = (uint32_t)id;
    } else if (!(ok = hk_pid_num(v, &x))) {
    } else if (!strcmp(a, "--period-us")) ok = x >= 1 && x <= 1e7 && x == floor(x) && (mo.period_us = (uint32_t)x) > 0;
    else if (!strcmp(a, "--speed")) ok = (speed = x) > 0;
    else if (hk_pid_law_option(&L, a, x, &ok)) {}
    else if (!strcmp(a, "--t")) ok = (t_stop = x) >= 0.0;
    else if (!strcmp(a, "--idle")) ok = (idle = x) > 0.0;
    else {
      fprintf(stderr, "hk_pid_servo_can: unknown option %s\n", a);
      usage(stderr);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "hk_pid_servo_can: %s %s: bad value\n", a, v);
      return 2;
    }
  }

  /* the plant's side of the mapping, then its mirror */
  const hk_plant *pl = &hk_plant_servo;
  if (hk_plant_setup(pl, &sys, pl->method, pl->h, NULL, HK_GUARD_STOP) != HK_OK) {
    fprintf(stderr, "hk_pid_servo_can: servo: %s\n", sys.msg.text);
    return 1;
  }
  hk_msg msg;
  if (hk_can_map_default(&map, &sys, "servo", &mo, &msg) != HK_OK) {
    fprintf(stderr, "hk_pid_servo_can: %s\n", msg.text);
    return 2;
  }
  int e_theta = hk_sys_find_output(&sys, "theta_enc"), e_u = hk_sys_find_input(&sys, "u_a");
  hk_can_rx_def rx[HK_CAN_MAX_RX];
  hk_can_tx_def tx[HK_CAN_MAX_TX];
  int rxf[HK_CAN_MAX_RX], txf[HK_CAN_MAX_TX], nrx = 0, ntx = 0;
  int i_theta = -1, k_theta = -1, j_u = -1, k_u = -1;
  memset(rx, 0, sizeof rx);
  memset(tx, 0, sizeof tx);
  for (int f = 0; f < map.nframe && nrx < HK_CAN_MAX_RX && ntx < HK_CAN_MAX_TX; f++) {
    const hk_can_msg *m = map.frame[f].msg;
    const int16_t *ext = &map.ext[map.ext0[f]];
    uint32_t id = m->id | (m->ext ? HK_CAN_EFF : 0u);
    uint8_t fl = m->fd ? HK_CAN_FD : 0u;
    if (map.frame[f].dir == HK_CAN_TX) { /* the plant sends it: we receive it */
      for (int k = 0; k < m->nsig; k++)
        if (ext[k] == e_theta) i_theta = nrx, k_theta = k;
      rx[nrx].id = id;
      rx[nrx].len = m->len;
      rx[nrx].flags = fl;
      rxf[nrx++] = f;
    } else {
      for (int k = 0; k < m->nsig; k++)
        if (ext[k] == e_u) j_u = ntx, k_u = k;
      tx[ntx].id = id;
      tx[ntx].len = m->len;
      tx[ntx].flags = (uint8_t)(m->fd ? (HK_CAN_FD | HK_CAN_BRS) : 0u);
      txf[ntx++] = f;
    }
  }
  if (i_theta < 0 || j_u < 0) {
    fprintf(stderr, "hk_pid_servo_can: the servo's default mapping has no theta_enc or u_a frame\n");
    return 1;
  }
  hk_can_cfg pc;
  memset(&pc, 0, sizeof pc);
  pc.ifname = iface;
  pc.fd = mo.fd != 0;
  pc.n_rx = (uint32_t)nrx;
  pc.rx = rx;
  pc.n_tx = (uint32_t)ntx;
  pc.tx = tx;
  pc.record_all = true; /* error frames into seen[] too */
  if (hk_can_port_open(&port, &pc) != HK_OK) {
    fprintf(stderr, "hk_pid_servo_can: %s\n", hk_can_port_error(&port));
    return 1;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  fprintf(stderr, "hk_pid_servo_can: listening on %s\n", iface);
  fflush(stderr);

  const hk_can_msg *mu = map.frame[txf[j_u]].msg, *mt = map.frame[rxf[i_theta]].msg;
  double period = mo.period_us * 1e-6, wall_per = period / speed;
  double phys[HK_CAN_MAX_MSG_SIGS], vals[HK_CAN_MAX_MSG_SIGS];
  uint8_t data[HK_CAN_MAX_LEN];
  hk_can_counts sc;
  memset(&sc, 0, sizeof sc);
  hk_can_frame_zero(mu, data);
  for (int k = 0; k < mu->nsig; k++) phys[k] = hk_can_map_safe_value(&map, txf[j_u], k);
  int64_t n_out0 = 0, n_frames = 0, per_id[HK_CAN_MAX_RX] = {0}, sent = 0, tx_drops = 0, gaps = 0;
  int64_t last_ts = -1;
  double max_gap = 0, last_rx = 0;
  int done = 0, any = 0;
  while (!g_stop && !done) {
    struct pollfd pf = {.fd = port.fd, .events = POLLIN};
    int r = poll(&pf, 1, 100);
    if (r < 0 && errno != EINTR) break;
    uint32_t ns = 0;
    (void)hk_can_port_poll(&port, (uint64_t)n_out0, seen, HK_CAN_POLL_MAX, &ns);
    if (ns) {
      any = 1;
      last_rx = mono_s();
    }
    for (uint32_t j = 0; j < ns && !done; j++) {
      const hk_can_frame *f = &seen[j];
      if (f->flags & HK_CAN_ERR || f->rx == HK_CAN_RX_NONE) continue; /* counted by the port */
      n_frames++;
      per_id[f->rx]++;
      if (f->rx != i_theta) continue;
      if (hk_can_unpack(mt, f->data, f->len, vals, NULL, &sc) < 0) continue;
      if (last_ts >= 0) {
        double gap = 1e-9 * (double)(f->t_ns - last_ts);
        if (gap > max_gap) max_gap = gap;
        if (gap > 3.0 * wall_per) gaps++;
      }
      last_ts = f->t_ns;
      double t = (double)n_out0 * period;
      n_out0++;
      double u = hk_pid_update(&L, &S, t, vals[k_theta]);
      phys[k_u] = u;
      hk_can_pack(mu, phys, data, &sc);
      if (hk_can_port_send_tx(&port, (uint32_t)j_u, data) == HK_CAN_SENT) sent++;
      else tx_drops++;
      if (!quiet && S.periods % 100 == 1)
        fprintf(stderr, "hk_pid_servo_can: t=%.3f r=%.4f y=%.4f u=%.3f\n", t, hk_pid_ref(&L, t), vals[k_theta], u);
      if (t_stop > 0.0 && t >= t_stop) done = 1;
    }
    if (any && mono_s() - last_rx > idle) break;
  }
  hk_can_frame_counts c = hk_can_port_counts(&port);
  hk_can_port_close(&port);
  hk_pid_print(stdout, "hk_pid_servo_can", &L, &S);
  printf(" rx_out0=%lld rx_frames=%lld", (long long)n_out0, (long long)n_frames);
  for (int i = 0; i < nrx; i++)
    printf(" rx_id_%lx=%lld", (unsigned long)map.frame[rxf[i]].msg->id, (long long)per_id[i]);
  printf(" sent=%lld tx_drops=%lld err_frames=%llu", (long long)sent, (long long)tx_drops,
         (unsigned long long)c.rx_err_frames);
  static const char *const cls[] = {"tx_timeout", "lostarb", "crtl", "prot", "trx",
                                    "ack", "busoff", "buserror", "restarted", "cnt"};
  for (int k = 0; k < HK_CAN_ERRC_N; k++) printf(" err_%s=%llu", cls[k], (unsigned long long)c.rx_err[k]);
  printf(" kernel_drops=%llu unexpected=%llu bad_len=%llu gaps=%lld max_gap_ms=%.3f\n",
         (unsigned long long)c.rx_kernel_drops, (unsigned long long)c.rx_unexpected,
         (unsigned long long)c.rx_bad_len, (long long)gaps, 1e3 * max_gap);
  fflush(stdout);
  return 0;
}
