/* hk_can_port.c - the SocketCAN port's frame layer (hk_can_port.h). */
#define _GNU_SOURCE
#include "hk_can_port.h"

#include <errno.h>
#include <fcntl.h>
#include <net/if.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#ifndef CANFD_FDF
#define CANFD_FDF 0x04 /* linux >= 5.14 headers; older kernels ignore the bit */
#endif

_Static_assert(HK_CAN_MAX_RX <= 32 && HK_CAN_MAX_TX <= 32, "masks are uint32_t");
_Static_assert(HK_CAN_MAX_LEN == CANFD_MAX_DLEN, "payload capacity is CAN FD's");
_Static_assert(HK_CAN_IFNAME_LEN == IFNAMSIZ, "interface name capacity is IFNAMSIZ");
_Static_assert(CAN_ERR_TX_TIMEOUT == 1u << HK_CAN_ERRC_TX_TIMEOUT &&
               CAN_ERR_RESTARTED == 1u << HK_CAN_ERRC_RESTARTED &&
               CAN_ERR_CNT == 1u << HK_CAN_ERRC_CNT, "error classes are linux's bits");

/* ---- helpers ------------------------------------------------------------------------------ */

static void refuse(hk_can_port *p, int e, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(p->err, sizeof p->err, fmt, ap);
  va_end(ap);
  p->sys_errno = e;
  if (p->fd >= 0) close(p->fd);
  p->fd = -1;
}

static int64_t realtime_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

bool hk_can_len_valid(uint32_t len, bool fd) {
  if (len <= 8) return true;
  if (!fd) return false;
  return len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}

static bool id_valid(uint32_t id) {
  return (id & HK_CAN_EFF) ? (id & ~HK_CAN_EFF) <= HK_CAN_EFF_MASK : id <= HK_CAN_SFF_MASK;
}

/* the kernel's can_id of an hk id (+ RTR) and the exact-match mask for it */
static canid_t to_canid(uint32_t id, uint8_t flags) {
  canid_t c = (id & HK_CAN_EFF) ? ((id & HK_CAN_EFF_MASK) | CAN_EFF_FLAG) : (id & CAN_SFF_MASK);
  if (flags & HK_CAN_RTR) c |= CAN_RTR_FLAG;
  return c;
}

/* ---- schedule ----------------------------------------------------------------------------- */

hk_status hk_can_sched_init(hk_can_sched *s, uint32_t n, const uint32_t *period,
                            const uint32_t *phase) {
  memset(s, 0, sizeof *s);
  if (n > HK_CAN_MAX_TX) return HK_EINVAL;
  s->n = n;
  for (uint32_t i = 0; i < n; i++) {
    s->period[i] = period[i];
    s->phase[i] = phase ? phase[i] : 0u;
  }
  return HK_OK;
}

uint32_t hk_can_sched_due(const hk_can_sched *s, uint64_t step) {
  uint32_t mask = 0;
  for (uint32_t i = 0; i < s->n; i++)
    if (s->period[i] && step >= s->phase[i] && (step - s->phase[i]) % s->period[i] == 0)
      mask |= 1u << i;
  return mask;
}

/* ---- open / close ------------------------------------------------------------------------- */

hk_status hk_can_port_open(hk_can_port *p, const hk_can_cfg *cfg) {
  memset(p, 0, sizeof *p);
  p->fd = -1;
  const char *ifn = cfg && cfg->ifname ? cfg->ifname : "";
  if (!cfg || !ifn[0] || strlen(ifn) >= IFNAMSIZ) {
    refuse(p, EINVAL, "%s: bad CAN interface name (1..%d characters)", ifn, IFNAMSIZ - 1);
    return HK_EINVAL;
  }
  snprintf(p->ifname, sizeof p->ifname, "%s", ifn);
  if (cfg->n_rx > HK_CAN_MAX_RX || cfg->n_tx > HK_CAN_MAX_TX || (cfg->n_rx && !cfg->rx) ||
      (cfg->n_tx && !cfg->tx)) {
    refuse(p, EINVAL, "%s: %u rx and %u tx frames configured (at most %d and %d)", ifn,
           cfg->n_rx, cfg->n_tx, HK_CAN_MAX_RX, HK_CAN_MAX_TX);
    return HK_EINVAL;
  }
  for (uint32_t i = 0; i < cfg->n_rx; i++) {
    const hk_can_rx_def *d = &cfg->rx[i];
    bool fd = (d->flags & HK_CAN_FD) != 0;
    if (!id_valid(d->id) || !hk_can_len_valid(d->len, fd) || (fd && !cfg->fd) ||
        (fd && (d->flags & HK_CAN_RTR))) {
      refuse(p, EINVAL, "%s: rx frame %u (id 0x%X, len %u, flags 0x%X) is invalid%s", ifn, i,
             d->id & ~HK_CAN_EFF, d->len, d->flags, fd && !cfg->fd ? " (FD on a classic port)" : "");
      return HK_EINVAL;
    }
    for (uint32_t j = 0; j < i; j++)
      if (to_canid(cfg->rx[j].id, cfg->rx[j].flags) == to_canid(d->id, d->flags)) {
        refuse(p, EINVAL, "%s: rx frames %u and %u have the same id 0x%X", ifn, j, i,
               d->id & ~HK_CAN_EFF);
        return HK_EINVAL;
      }
    p->rx[i] = *d;
  }
  for (uint32_t i = 0; i < cfg->n_tx; i++) {
    const hk_can_tx_def *d = &cfg->tx[i];
    bool fd = (d->flags & HK_CAN_FD) != 0;
    if (!id_valid(d->id) || !hk_can_len_valid(d->len, fd) || (fd && !cfg->fd) ||
        (fd && (d->flags & HK_CAN_RTR)) || (!fd && (d->flags & (HK_CAN_BRS | HK_CAN_ESI)))) {
      refuse(p, EINVAL, "%s: tx frame %u (id 0x%X, len %u, flags 0x%X) is invalid%s", ifn, i,
             d->id & ~HK_CAN_EFF, d->len, d->flags, fd && !cfg->fd ? " (FD on a classic port)" : "");
      return HK_EINVAL;
    }
    p->tx[i] = *d;
    p->sched.period[i] = d->period;
    p->sched.phase[i] = d->phase;
  }
  p->n_rx = cfg->n_rx;
  p->n_tx = p->sched.n = cfg->n_tx;
  p->record_all = cfg->record_all;
  for (uint32_t i = 0; i < HK_CAN_MAX_RX; i++) {
    p->last_step[i] = cfg->start;
    p->last[i].rx = (uint16_t)i;
  }
  p->now = cfg->start;

  p->fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (p->fd < 0) {
    int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
      refuse(p, e, "%s: no CAN in this kernel (socket(PF_CAN): %s): run the tests in the guest "
             "(tests/support/hk_canvm.sh)", ifn, strerror(e));
    else
      refuse(p, e, "%s: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s", ifn, strerror(e));
    return e == EAFNOSUPPORT || e == EPROTONOSUPPORT ? HK_ESTATE : HK_EINVAL;
  }
  struct ifreq ifr;
  memset(&ifr, 0, sizeof ifr);
  memcpy(ifr.ifr_name, p->ifname, sizeof ifr.ifr_name);
  if (ioctl(p->fd, SIOCGIFINDEX, &ifr) < 0) {
    int e = errno;
    refuse(p, e, "%s: no such CAN interface (%s)", ifn, strerror(e));
    return HK_ENOTFOUND;
  }
  p->ifindex = ifr.ifr_ifindex;
  if (cfg->fd) {
    if (ioctl(p->fd, SIOCGIFMTU, &ifr) < 0) {
      int e = errno;
      refuse(p, e, "%s: SIOCGIFMTU: %s", ifn, strerror(e));
      return HK_EINVAL;
    }
    if (ifr.ifr_mtu != (int)CANFD_MTU) {
      refuse(p, EINVAL, "%s: CAN FD asked for but the interface MTU is %d, not %d (CANFD_MTU): "
             "ip link set %s mtu %d", ifn, ifr.ifr_mtu, (int)CANFD_MTU, ifn, (int)CANFD_MTU);
      return HK_EINVAL;
    }
    int on = 1;
    if (setsockopt(p->fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
      int e = errno;
      refuse(p, e, "%s: CAN_RAW_FD_FRAMES refused: %s", ifn, strerror(e));
      return HK_EINVAL;
    }
    p->canfd = true;
  }

  /* receive filters: one exact id per receive frame (EFF and RTR bits in the mask, so an
   * 11-bit 0x123 and a 29-bit 0x00000123 differ); none at all means no data frames */
  if (cfg->filter == HK_CAN_FILTER_KERNEL) {
    struct can_filter flt[HK_CAN_MAX_RX];
    for (uint32_t i = 0; i < p->n_rx; i++) {
      flt[i].can_id = to_canid(p->rx[i].id, p->rx[i].flags);
      flt[i].can_mask = ((p->rx[i].id & HK_CAN_EFF) ? CAN_EFF_MASK : CAN_SFF_MASK) |
                        CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    if (setsockopt(p->fd, SOL_CAN_RAW, CAN_RAW_FILTER, p->n_rx ? flt : NULL,
                   (socklen_t)(p->n_rx * sizeof flt[0])) < 0) {
      int e = errno;
      refuse(p, e, "%s: CAN_RAW_FILTER refused: %s", ifn, strerror(e));
      return HK_EINVAL;
    }
  }
  can_err_mask_t em = CAN_ERR_MASK;
  if (setsockopt(p->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) < 0) {
    int e = errno;
    refuse(p, e, "%s: CAN_RAW_ERR_FILTER refused: %s", ifn, strerror(e));
    return HK_EINVAL;
  }
  if (cfg->recv_own) {
    int on = 1;
    if (setsockopt(p->fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on) < 0) {
      int e = errno;
      refuse(p, e, "%s: CAN_RAW_RECV_OWN_MSGS refused: %s", ifn, strerror(e));
      return HK_EINVAL;
    }
  }
  if (cfg->sndbuf > 0 && setsockopt(p->fd, SOL_SOCKET, SO_SNDBUF, &cfg->sndbuf, sizeof(int)) < 0) {
    int e = errno;
    refuse(p, e, "%s: SO_SNDBUF %d refused: %s", ifn, cfg->sndbuf, strerror(e));
    return HK_EINVAL;
  }
  if (cfg->rcvbuf > 0 && setsockopt(p->fd, SOL_SOCKET, SO_RCVBUF, &cfg->rcvbuf, sizeof(int)) < 0) {
    int e = errno;
    refuse(p, e, "%s: SO_RCVBUF %d refused: %s", ifn, cfg->rcvbuf, strerror(e));
    return HK_EINVAL;
  }
  /* timestamps and the socket's own drop count are best effort: the port falls back to a
   * software stamp and simply reports no kernel drops */
  int on = 1;
  if (setsockopt(p->fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0)
    (void)setsockopt(p->fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
  (void)setsockopt(p->fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on);
  int fl = fcntl(p->fd, F_GETFL);
  if (fl >= 0) (void)fcntl(p->fd, F_SETFL, fl | O_NONBLOCK);

  struct sockaddr_can addr;
  memset(&addr, 0, sizeof addr);
  addr.can_family = AF_CAN;
  addr.can_ifindex = p->ifindex;
  if (bind(p->fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
    int e = errno;
    refuse(p, e, "%s: bind: %s", ifn, strerror(e));
    return HK_EINVAL;
  }
  p->err[0] = '\0';
  p->sys_errno = 0;
  return HK_OK;
}

void hk_can_port_close(hk_can_port *p) {
  if (p->fd >= 0) close(p->fd);
  p->fd = -1;
}

const char *hk_can_port_error(const hk_can_port *p) { return p->err; }

/* ---- transmit ----------------------------------------------------------------------------- */

/* write f to the socket as it is (no injection); returns HK_CAN_SENT or the drop cause */
static int raw_write(hk_can_port *p, const hk_can_frame *f) {
  union {
    struct can_frame cf;
    struct canfd_frame fd;
  } u;
  memset(&u, 0, sizeof u);
  size_t n;
  bool fd = (f->flags & HK_CAN_FD) != 0;
  if (f->flags & HK_CAN_ERR) {
    u.cf.can_id = (f->id & CAN_ERR_MASK) | CAN_ERR_FLAG;
    u.cf.len = CAN_ERR_DLC;
    memcpy(u.cf.data, f->data, CAN_ERR_DLC);
    n = CAN_MTU;
  } else if (!id_valid(f->id) || !hk_can_len_valid(f->len, fd) || (fd && !p->canfd) ||
             (fd && (f->flags & HK_CAN_RTR))) {
    p->c.tx_drop[HK_CAN_DROP_INVALID]++;
    return HK_CAN_DROP_INVALID;
  } else if (fd) {
    u.fd.can_id = to_canid(f->id, 0);
    u.fd.len = f->len;
    u.fd.flags = (uint8_t)(CANFD_FDF | ((f->flags & HK_CAN_BRS) ? CANFD_BRS : 0) |
                           ((f->flags & HK_CAN_ESI) ? CANFD_ESI : 0));
    memcpy(u.fd.data, f->data, f->len);
    n = CANFD_MTU;
  } else {
    u.cf.can_id = to_canid(f->id, f->flags);
    u.cf.len = f->len;
    if (!(f->flags & HK_CAN_RTR)) memcpy(u.cf.data, f->data, f->len);
    n = CAN_MTU;
  }
  ssize_t w = send(p->fd, &u, n, MSG_DONTWAIT);
  if (w == (ssize_t)n) {
    p->c.tx_ok++;
    return HK_CAN_SENT;
  }
  int cause = HK_CAN_DROP_OTHER;
  if (w < 0 && errno == ENOBUFS) cause = HK_CAN_DROP_ENOBUFS;
  else if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) cause = HK_CAN_DROP_EAGAIN;
  p->c.tx_drop[cause]++;
  return cause;
}

int hk_can_port_send(hk_can_port *p, const hk_can_frame *f) {
  if (p->busoff) {
    p->c.tx_drop[HK_CAN_DROP_BUSOFF]++;
    return HK_CAN_DROP_BUSOFF;
  }
  if (p->drop_next) {
    p->drop_next--;
    p->c.inj_dropped++;
    p->c.tx_drop[HK_CAN_DROP_INJECTED]++;
    return HK_CAN_DROP_INJECTED;
  }
  if (p->delay) {
    if (p->q_count == HK_CAN_DELAY_MAX) {
      p->c.tx_drop[HK_CAN_DROP_DELAY_FULL]++;
      return HK_CAN_DROP_DELAY_FULL;
    }
    uint32_t k = (p->q_head + p->q_count) % HK_CAN_DELAY_MAX;
    p->q[k] = *f;
    p->q_due[k] = p->now + p->delay;
    p->q_count++;
    p->c.inj_delayed++;
    return HK_CAN_DELAYED;
  }
  return raw_write(p, f);
}

int hk_can_port_send_tx(hk_can_port *p, uint32_t i, const uint8_t *data) {
  if (i >= p->n_tx) {
    p->c.tx_drop[HK_CAN_DROP_INVALID]++;
    return HK_CAN_DROP_INVALID;
  }
  hk_can_frame f;
  memset(&f, 0, sizeof f);
  f.id = p->tx[i].id;
  f.len = p->tx[i].len;
  f.flags = p->tx[i].flags;
  if (data && !(f.flags & HK_CAN_RTR)) memcpy(f.data, data, f.len);
  return hk_can_port_send(p, &f);
}

uint32_t hk_can_port_due(const hk_can_port *p, uint64_t now) {
  return hk_can_sched_due(&p->sched, now);
}

/* ---- fault injection ---------------------------------------------------------------------- */

int hk_can_fault_error(hk_can_port *p, uint32_t classes, const uint8_t *data) {
  hk_can_frame f;
  memset(&f, 0, sizeof f);
  f.id = classes & CAN_ERR_MASK;
  f.len = CAN_ERR_DLC;
  f.flags = HK_CAN_ERR;
  if (data) memcpy(f.data, data, CAN_ERR_DLC);
  p->c.inj_err_frames++;
  return raw_write(p, &f);
}

void hk_can_fault_drop(hk_can_port *p, uint32_t n) { p->drop_next = n; }

void hk_can_fault_delay(hk_can_port *p, uint32_t k) { p->delay = k; }

void hk_can_fault_busoff(hk_can_port *p, uint32_t periods) {
  if (p->busoff) return;
  p->busoff = true;
  p->busoff_until = p->now + periods;
  p->c.inj_busoff++;
  (void)hk_can_fault_error(p, CAN_ERR_BUSOFF, NULL);
}

bool hk_can_port_is_busoff(const hk_can_port *p) { return p->busoff; }

/* the injections' clock: end a bus-off episode that is over, write the delayed frames due */
static void fault_tick(hk_can_port *p) {
  if (p->busoff && p->now >= p->busoff_until) {
    p->busoff = false;
    p->c.inj_restarted++;
    (void)hk_can_fault_error(p, CAN_ERR_RESTARTED, NULL);
  }
  while (p->q_count && p->q_due[p->q_head] <= p->now) {
    const hk_can_frame *f = &p->q[p->q_head];
    p->q_head = (p->q_head + 1) % HK_CAN_DELAY_MAX;
    p->q_count--;
    if (p->busoff) p->c.tx_drop[HK_CAN_DROP_BUSOFF]++;
    else (void)raw_write(p, f);
  }
}

/* ---- receive ------------------------------------------------------------------------------ */

static void count_error_frame(hk_can_port *p, canid_t id) {
  p->c.rx_err_frames++;
  for (uint32_t b = 0; b < HK_CAN_ERRC_N; b++)
    if (id & (1u << b)) p->c.rx_err[b]++;
}

uint32_t hk_can_port_poll(hk_can_port *p, uint64_t now, hk_can_frame *seen, uint32_t cap,
                          uint32_t *n_seen) {
  uint32_t fresh = 0, ns = 0;
  if (now > p->now) p->now = now;
  fault_tick(p);
  if (p->fd < 0) {
    if (n_seen) *n_seen = 0;
    return 0;
  }
  union {
    struct can_frame cf;
    struct canfd_frame fd;
  } u;
  union {
    char buf[CMSG_SPACE(sizeof(struct timespec)) + CMSG_SPACE(sizeof(struct timeval)) +
             CMSG_SPACE(sizeof(uint32_t)) + 64];
    struct cmsghdr align;
  } ctl;
  struct sockaddr_can from;
  uint32_t k;
  for (k = 0; k < HK_CAN_POLL_MAX; k++) {
    struct iovec iov = {.iov_base = &u, .iov_len = sizeof u};
    struct msghdr mh;
    memset(&mh, 0, sizeof mh);
    mh.msg_name = &from;
    mh.msg_namelen = sizeof from;
    mh.msg_iov = &iov;
    mh.msg_iovlen = 1;
    mh.msg_control = ctl.buf;
    mh.msg_controllen = sizeof ctl.buf;
    ssize_t n = recvmsg(p->fd, &mh, MSG_DONTWAIT);
    if (n < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) p->c.rx_read_errors++;
      break;
    }
    if (n != (ssize_t)CAN_MTU && n != (ssize_t)CANFD_MTU) {
      p->c.rx_truncated++;
      continue;
    }
    hk_can_frame f;
    f.t_ns = 0;
    f.flags = 0;
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&mh); c; c = CMSG_NXTHDR(&mh, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SO_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(struct timespec))) {
        struct timespec ts;
        memcpy(&ts, CMSG_DATA(c), sizeof ts);
        f.t_ns = (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
        f.flags |= HK_CAN_TS_KERNEL;
      } else if (c->cmsg_type == SO_TIMESTAMP &&
                 c->cmsg_len >= CMSG_LEN(sizeof(struct timeval))) {
        struct timeval tv;
        memcpy(&tv, CMSG_DATA(c), sizeof tv);
        f.t_ns = (int64_t)tv.tv_sec * 1000000000 + (int64_t)tv.tv_usec * 1000;
        f.flags |= HK_CAN_TS_KERNEL;
      } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
        uint32_t d;
        memcpy(&d, CMSG_DATA(c), sizeof d);
        p->c.rx_kernel_drops = d;
      }
    }
    if (!(f.flags & HK_CAN_TS_KERNEL)) f.t_ns = realtime_ns();
    f.ifindex = mh.msg_namelen >= sizeof from ? from.can_ifindex : p->ifindex;
    f.rx = HK_CAN_RX_NONE;
    canid_t cid = u.cf.can_id;
    if (cid & CAN_ERR_FLAG) {
      count_error_frame(p, cid);
      if (p->record_all && seen && ns < cap) {
        f.id = cid & CAN_ERR_MASK;
        f.len = CAN_ERR_DLC;
        f.flags |= HK_CAN_ERR;
        memcpy(f.data, u.cf.data, CAN_ERR_DLC);
        seen[ns++] = f;
      }
      continue;
    }
    bool fd = n == (ssize_t)CANFD_MTU;
    f.id = (cid & CAN_EFF_FLAG) ? ((cid & CAN_EFF_MASK) | HK_CAN_EFF) : (cid & CAN_SFF_MASK);
    if (fd) {
      f.len = u.fd.len > CANFD_MAX_DLEN ? CANFD_MAX_DLEN : u.fd.len;
      f.flags |= HK_CAN_FD;
      if (u.fd.flags & CANFD_BRS) f.flags |= HK_CAN_BRS;
      if (u.fd.flags & CANFD_ESI) f.flags |= HK_CAN_ESI;
      memcpy(f.data, u.fd.data, f.len);
    } else {
      f.len = u.cf.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : u.cf.len;
      if (cid & CAN_RTR_FLAG) f.flags |= HK_CAN_RTR;
      memcpy(f.data, u.cf.data, f.len);
    }
    /* match: the same id, 11/29-bit kind and RTR bit; then the same FD kind and length */
    canid_t want = to_canid(f.id, f.flags);
    uint32_t i;
    for (i = 0; i < p->n_rx; i++)
      if (to_canid(p->rx[i].id, p->rx[i].flags) == want) break;
    if (i == p->n_rx) {
      p->c.rx_unexpected++;
    } else if (fd != ((p->rx[i].flags & HK_CAN_FD) != 0) || f.len != p->rx[i].len) {
      p->c.rx_bad_len++;
    } else {
      f.rx = (uint16_t)i;
      p->last[i] = f;
      p->last_step[i] = p->now;
      p->c.rx_ok++;
      fresh |= 1u << i;
    }
    if (seen && ns < cap && (f.rx != HK_CAN_RX_NONE || p->record_all)) seen[ns++] = f;
  }
  if (k == HK_CAN_POLL_MAX) p->c.rx_bounded++;
  if (n_seen) *n_seen = ns;
  return fresh;
}

const hk_can_frame *hk_can_port_last(const hk_can_port *p, uint32_t i) {
  return i < p->n_rx ? &p->last[i] : NULL;
}

uint32_t hk_can_port_stale(hk_can_port *p, uint64_t now) {
  uint32_t mask = 0;
  for (uint32_t i = 0; i < p->n_rx; i++) {
    uint64_t t = p->rx[i].timeout;
    if (t && now > p->last_step[i] && now - p->last_step[i] > t) {
      mask |= 1u << i;
      if (!(p->stale_mask & (1u << i))) {
        p->timeout_events[i]++;
        p->c.timeouts++;
      }
    }
  }
  if (mask) p->c.stale_periods++;
  p->stale_mask = mask;
  return mask;
}

hk_can_counts hk_can_port_counts(const hk_can_port *p) { return p->c; }
