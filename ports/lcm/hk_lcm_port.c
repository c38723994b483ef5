/* hk_lcm_port.c - the LCM port's I/O thread and the staleness watchdog (see hk_lcm_port.h). */
#define _POSIX_C_SOURCE 200809L
#include "hk_lcm_port.h"

#include <lcm/lcm.h>
#include <math.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hilkit_param_ack_t.h"
#include "hilkit_param_request_t.h"

/* index of a counter of hk_lcm_port_counts in p->c */
#define CI(f) (offsetof(hk_lcm_port_counts, f) / sizeof(uint64_t))

static void cinc(hk_lcm_port *p, size_t i) {
  /* one writer (the I/O thread): a relaxed load and store is enough */
  atomic_store_explicit(&p->c[i], atomic_load_explicit(&p->c[i], memory_order_relaxed) + 1u,
                        memory_order_relaxed);
}

static void sleep_ms(int ms) {
  struct timespec ts = {ms / 1000, (long)(ms % 1000) * 1000000L};
  nanosleep(&ts, NULL);
}

void hk_lcm_port_config_default(hk_lcm_port_config *c) {
  memset(c, 0, sizeof *c);
  snprintf(c->url, sizeof c->url, "%s", HK_LCM_DEFAULT_URL);
  snprintf(c->prefix, sizeof c->prefix, "HK_");
  c->n_in = 1;
  for (int i = 0; i < HK_PX_MAX_SIG; i++) {
    c->in_min[i] = -1e300;
    c->in_max[i] = 1e300;
  }
  c->h = 1e-3;
  c->poll_ms = 1;
}

/* ---- receive ---- */

static uint64_t be64(const uint8_t *b) {
  uint64_t v = 0;
  for (int i = 0; i < 8; i++) v = (v << 8) | b[i];
  return v;
}

static void on_command(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  hk_lcm_port *p = (hk_lcm_port *)u;
  cinc(p, CI(rx_cmd));
  const uint8_t *b = (const uint8_t *)rb->data;
  int len = rb->data_size > (uint32_t)HK_LCM_COMMAND_SIZE * 2u ? HK_LCM_COMMAND_SIZE * 2
                                                                : (int)rb->data_size;
  /* the generated decode says -1 for both short and foreign: tell them apart first */
  if (len < 8) {
    cinc(p, CI(short_));
    return;
  }
  if (be64(b) != (uint64_t)__hilkit_command_t_get_hash()) {
    cinc(p, CI(fingerprint));
    return;
  }
  hilkit_command_t *m = &p->rx_cmd;
  int r = hk_lcm_decode_command(b, len, m);
  if (r == HK_LCM_E_DECODE) {
    cinc(p, CI(short_));
    return;
  }
  if (r == HK_LCM_E_COUNT || (r > 0 && (uint32_t)m->n != p->cfg.n_in)) {
    cinc(p, CI(count));
    return;
  }
  if (r < 0 || m->step < 0) {
    cinc(p, CI(length));
    return;
  }
  uint32_t n = p->cfg.n_in;
  for (uint32_t i = 0; i < n; i++) {
    double v = m->value[i];
    if (!isfinite(v)) {
      cinc(p, CI(nan));
      return;
    }
    if (v < p->cfg.in_min[i] || v > p->cfg.in_max[i]) {
      cinc(p, CI(range));
      return;
    }
  }
  hk_px_msg *q = &p->tx; /* reused: handlers and the loop both run on the I/O thread */
  q->step = (uint64_t)m->step;
  q->n = n;
  q->flags = 0;
  memcpy(q->v, m->value, sizeof(double) * n);
  if (hk_px_mbox_push(p->cfg.cmd, q)) {
    cinc(p, CI(cmd_ok));
    uint64_t one = 1;
    if (write(p->cmd_fd, &one, sizeof one) < 0) { /* EAGAIN: saturated, the reader is awake */ }
  } else
    cinc(p, CI(dropped));
}

/* answer a parameter request the I/O thread refuses (the real-time side acks the others) */
static void ack(hk_lcm_port *p, int64_t id, int32_t status, const char *name) {
  static const char *what[] = {"", "unknown parameter", "value is NaN or Inf",
                               "no parameter resolver in this plant",
                               "parameter mailbox full, retry", "malformed request"};
  snprintf(p->ack_text, sizeof p->ack_text, "%s%s%.64s%s", what[status], name ? " '" : "",
           name ? name : "", name ? "'" : "");
  hilkit_param_ack_t a = {.request_id = id, .status = status, .applied_step = -1,
                          .message = p->ack_text};
  int n = hilkit_param_ack_t_encode(p->buf_ack, 0, (int)sizeof p->buf_ack, &a);
  int rc = n < 0 ? -1 : lcm_publish(p->lcm, p->ch_ack, p->buf_ack, (unsigned)n);
  cinc(p, rc == 0 ? CI(tx_ack) : CI(tx_fail));
}

static void on_param(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  hk_lcm_port *p = (hk_lcm_port *)u;
  cinc(p, CI(rx_param));
  const uint8_t *b = (const uint8_t *)rb->data;
  /* the request id of a malformed request, when it is there and the type is right */
  int64_t id = rb->data_size >= 16 && be64(b) == (uint64_t)__hilkit_param_request_t_get_hash()
                   ? (int64_t)be64(b + 8)
                   : -1;
  hilkit_param_request_t m;
  memset(&m, 0, sizeof m);
  if (rb->data_size > (uint32_t)HK_LCM_PARAM_REQUEST_MAX ||
      hk_lcm_decode_param_request(rb->data, (int)rb->data_size, &m) < 0) {
    cinc(p, CI(param_bad));
    ack(p, id, HILKIT_PARAM_ACK_T_MALFORMED, NULL);
    return;
  }
  int32_t refuse = HILKIT_PARAM_ACK_T_OK;
  int idx = -1;
  if (!p->cfg.resolve || !p->cfg.param)
    refuse = HILKIT_PARAM_ACK_T_REFUSED;
  else if ((idx = p->cfg.resolve(p->cfg.ctx, m.name)) < 0)
    refuse = HILKIT_PARAM_ACK_T_UNKNOWN_NAME;
  else if (!isfinite(m.value))
    refuse = HILKIT_PARAM_ACK_T_OUT_OF_RANGE;
  else if (m.request_id < 0)
    refuse = HILKIT_PARAM_ACK_T_MALFORMED;
  else {
    hk_px_msg *q = &p->tx;
    q->step = (uint64_t)m.request_id;
    q->n = 1;
    q->flags = (uint32_t)idx;
    q->v[0] = m.value;
    if (!hk_px_mbox_push(p->cfg.param, q)) refuse = HILKIT_PARAM_ACK_T_BUSY;
  }
  if (refuse == HILKIT_PARAM_ACK_T_OK) {
    cinc(p, CI(param_ok));
  } else {
    cinc(p, CI(param_bad));
    ack(p, m.request_id, refuse, m.name);
  }
  hilkit_param_request_t_decode_cleanup(&m);
}

/* ---- publish ---- */

static int64_t mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000 + ts.tv_nsec;
}

static void publish_desc(hk_lcm_port *p) {
  int n = hilkit_channel_desc_t_encode(p->buf_desc, 0, (int)sizeof p->buf_desc, p->cfg.desc);
  int rc = n < 0 ? -1 : lcm_publish(p->lcm, p->ch_desc, p->buf_desc, (unsigned)n);
  cinc(p, rc == 0 ? CI(tx_desc) : CI(tx_fail));
}

void hk_lcm_ack_pack(hk_px_msg *msg, int64_t id, int32_t status, int64_t applied_step,
                     const char *text) {
  msg->flags = HK_LCM_OUT_ACK;
  msg->step = (uint64_t)id;
  msg->n = 2;
  msg->v[0] = (double)status;
  msg->v[1] = (double)applied_step;
  char *t = (char *)(void *)&msg->v[2];
  size_t i = 0;
  for (; text && text[i] && i + 1 < HK_LCM_ACK_TEXT; i++) t[i] = text[i];
  t[i] = 0;
}

static void publish(hk_lcm_port *p, const hk_px_msg *q) {
  int rc;
  if (q->flags == HK_LCM_OUT_ACK) {
    const char *t = (const char *)(const void *)&q->v[2];
    size_t k = 0;
    for (; k + 1 < sizeof p->ack_text && k + 1 < HK_LCM_ACK_TEXT && t[k]; k++) p->ack_text[k] = t[k];
    p->ack_text[k] = 0;
    hilkit_param_ack_t a = {.request_id = (int64_t)q->step, .status = (int32_t)q->v[0],
                            .applied_step = (int64_t)q->v[1], .message = p->ack_text};
    int n = hilkit_param_ack_t_encode(p->buf_ack, 0, (int)sizeof p->buf_ack, &a);
    rc = n < 0 ? -1 : lcm_publish(p->lcm, p->ch_ack, p->buf_ack, (unsigned)n);
    cinc(p, rc == 0 ? CI(tx_ack) : CI(tx_fail));
    return;
  }
  if (q->flags == HK_LCM_OUT_PORT) {
    static char empty[1] = "";
    hilkit_port_status_t ps;
    memset(&ps, 0, sizeof ps);
    ps.step = (int64_t)q->step;
    ps.port = p->cfg.port_name ? (char *)p->cfg.port_name : empty;
    ps.names = p->cfg.port_names ? (char *)p->cfg.port_names : empty;
    ps.n = (int8_t)(q->n <= HK_PX_MAX_SIG ? q->n : HK_PX_MAX_SIG);
    memcpy(ps.value, q->v, sizeof(double) * (size_t)ps.n);
    int n = hilkit_port_status_t_encode(p->buf_port, 0, (int)sizeof p->buf_port, &ps);
    rc = n < 0 ? -1 : lcm_publish(p->lcm, p->ch_port, p->buf_port, (unsigned)n);
    cinc(p, rc == 0 ? CI(tx_port) : CI(tx_fail));
    return;
  }
  if (q->flags == HK_LCM_OUT_STATUS) {
    hilkit_status_t *s = &p->tx_st;
    hk_lcm_port_counts c = hk_lcm_port_get_counts(p);
    hk_lcm_status_fill(s, q, &c);
    int n = hilkit_status_t_encode(p->buf_st, 0, (int)sizeof p->buf_st, s);
    rc = n < 0 ? -1 : lcm_publish(p->lcm, p->ch_status, p->buf_st, (unsigned)n);
    cinc(p, rc == 0 ? CI(tx_status) : CI(tx_fail));
    return;
  }
  hilkit_outputs_t *o = &p->tx_out;
  uint32_t n = q->n <= HK_PX_MAX_SIG ? q->n : HK_PX_MAX_SIG;
  memset(o, 0, sizeof *o);
  o->step = (int64_t)q->step;
  o->t = (double)q->step * p->cfg.h;
  o->n = (int8_t)n;
  memcpy(o->value, q->v, sizeof(double) * n);
  int len = hilkit_outputs_t_encode(p->buf_out, 0, (int)sizeof p->buf_out, o);
  rc = len < 0 ? -1 : lcm_publish(p->lcm, p->ch_out, p->buf_out, (unsigned)len);
  cinc(p, rc == 0 ? CI(tx_outputs) : CI(tx_fail));
}

/* ---- the I/O thread ---- */

static void *io_main(void *arg) {
  hk_lcm_port *p = (hk_lcm_port *)arg;
  hk_px_msg q;
  struct pollfd fds[2] = {{lcm_get_fileno(p->lcm), POLLIN, 0}, {p->wake_fd, POLLIN, 0}};
  while (!atomic_load_explicit(&p->stop, memory_order_acquire)) {
    /* at most one mailbox's worth per loop, so receiving is never starved */
    for (int i = 0; i < HK_PX_MBOX_CAP && hk_px_mbox_pop(p->cfg.out, &q); i++) publish(p, &q);
    if (p->cfg.desc && p->cfg.desc_ms > 0 && mono_ns() >= p->desc_next) {
      publish_desc(p);
      /* until the first command, every 20 ms: a controller that binds signals by name and
       * started after the first DESC learns them during the start-up handshake */
      int ms = atomic_load_explicit(&p->c[CI(rx_cmd)], memory_order_relaxed) == 0 && p->cfg.desc_ms > 20
                   ? 20
                   : p->cfg.desc_ms;
      p->desc_next = mono_ns() + (int64_t)ms * 1000000;
    }
    /* sleep until a datagram, a kick from the real-time side (hk_lcm_port_kick) or poll_ms */
    fds[0].revents = fds[1].revents = 0;
    int n = hk_px_mbox_count(p->cfg.out) > 0 ? 0 : poll(fds, 2, p->cfg.poll_ms);
    if (n > 0 && (fds[1].revents & POLLIN)) {
      uint64_t v;
      if (read(p->wake_fd, &v, sizeof v) < 0) { /* EAGAIN: another loop took it */ }
    }
    if (n > 0 && (fds[0].revents & POLLIN)) lcm_handle(p->lcm); /* one message, ready */
    int want = 1;
    if (atomic_compare_exchange_strong(&p->call_state, &want, 2)) {
      p->call_fn(p->call_ctx, p->lcm);
      atomic_store_explicit(&p->call_state, 3, memory_order_release);
    }
    cinc(p, CI(loops));
  }
  return NULL;
}

void hk_lcm_port_kick(hk_lcm_port *p) {
  uint64_t one = 1;
  if (p->running && write(p->wake_fd, &one, sizeof one) < 0) {
    /* EAGAIN: the counter is saturated, the I/O thread is awake anyway */
  }
}

static int prefix_ok(const char *s) {
  for (; *s; s++)
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') ||
          *s == '_'))
      return 0;
  return 1;
}

hk_status hk_lcm_port_start(hk_lcm_port *p, const hk_lcm_port_config *cfg) {
  if (p->running) {
    hk_msgf(&p->msg, "LCM port: already running (hk_lcm_port_stop first)");
    return HK_ESTATE;
  }
  memset(p, 0, sizeof *p);
  p->wake_fd = -1;
  p->cmd_fd = -1;
  p->cfg = *cfg;
  hk_lcm_port_config *c = &p->cfg;
  c->url[HK_LCM_URL_LEN - 1] = 0;
  c->prefix[HK_LCM_PREFIX_LEN - 1] = 0;
  if (!c->url[0]) snprintf(c->url, sizeof c->url, "%s", HK_LCM_DEFAULT_URL);
  if (!prefix_ok(c->prefix)) {
    hk_msgf(&p->msg, "LCM channel prefix '%s': only letters, digits and '_'", c->prefix);
    return HK_EINVAL;
  }
  if (c->n_in < 1 || c->n_in > HK_PX_MAX_SIG) {
    hk_msgf(&p->msg, "LCM port: n_in = %u, must be 1..%d", (unsigned)c->n_in, HK_PX_MAX_SIG);
    return HK_EINVAL;
  }
  for (uint32_t i = 0; i < c->n_in; i++)
    if (!(c->in_min[i] <= c->in_max[i])) {
      hk_msgf(&p->msg, "LCM port: input %u limits [%g, %g] are not an interval", (unsigned)i,
              c->in_min[i], c->in_max[i]);
      return HK_EINVAL;
    }
  if (!(c->h > 0) || !isfinite(c->h) || c->poll_ms < 1 || c->poll_ms > 1000 || !c->cmd ||
      !c->out) {
    hk_msgf(&p->msg, "LCM port: needs h > 0, poll_ms in 1..1000 and the cmd and out mailboxes");
    return HK_EINVAL;
  }
  snprintf(p->ch_cmd, sizeof p->ch_cmd, "%sCOMMAND", c->prefix);
  snprintf(p->ch_param, sizeof p->ch_param, "%sPARAM", c->prefix);
  snprintf(p->ch_out, sizeof p->ch_out, "%sOUTPUTS", c->prefix);
  snprintf(p->ch_status, sizeof p->ch_status, "%sSTATUS", c->prefix);
  snprintf(p->ch_ack, sizeof p->ch_ack, "%sPARAM_ACK", c->prefix);
  snprintf(p->ch_desc, sizeof p->ch_desc, "%sDESC", c->prefix);
  snprintf(p->ch_port, sizeof p->ch_port, "%sPORT_STATUS", c->prefix);
  p->lcm = lcm_create(c->url);
  if (!p->lcm) {
    if (strncmp(c->url, "udpm://", 7) == 0)
      hk_msgf(&p->msg,
              "lcm_create(\"%.80s\") failed: no multicast route? "
              "fix: sudo ip route add 224.0.0.0/4 dev lo (and ip link set lo multicast on)",
              c->url);
    else
      hk_msgf(&p->msg, "lcm_create(\"%.150s\") failed", c->url);
    return HK_ESTATE;
  }
  /* liblcm drops (silently) what exceeds a subscription's queue, 30 messages by default: a
   * burst of bad datagrams would push good commands out before our handler counts them */
  lcm_subscription_t *sc = lcm_subscribe(p->lcm, p->ch_cmd, on_command, p);
  lcm_subscription_t *sp = lcm_subscribe(p->lcm, p->ch_param, on_param, p);
  if (sc) lcm_subscription_set_queue_capacity(sc, HK_LCM_RX_QUEUE);
  if (sp) lcm_subscription_set_queue_capacity(sp, HK_LCM_RX_QUEUE);
  if (!sc || !sp) {
    hk_msgf(&p->msg, "LCM port: lcm_subscribe failed");
    lcm_destroy(p->lcm);
    p->lcm = NULL;
    return HK_ESTATE;
  }
  atomic_init(&p->stop, 0);
  atomic_init(&p->call_state, 0);
  p->wake_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  p->cmd_fd = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (p->wake_fd < 0 || p->cmd_fd < 0 || lcm_get_fileno(p->lcm) < 0) {
    hk_msgf(&p->msg, "LCM port: eventfd or lcm_get_fileno failed");
    if (p->wake_fd >= 0) close(p->wake_fd);
    if (p->cmd_fd >= 0) close(p->cmd_fd);
    p->wake_fd = p->cmd_fd = -1;
    lcm_destroy(p->lcm);
    p->lcm = NULL;
    return HK_ESTATE;
  }
  if (c->desc) publish_desc(p); /* at once, before the first outputs */
  p->desc_next = mono_ns() + (int64_t)c->desc_ms * 1000000;
  if (pthread_create(&p->thread, NULL, io_main, p) != 0) {
    hk_msgf(&p->msg, "LCM port: pthread_create failed");
    close(p->wake_fd);
    close(p->cmd_fd);
    p->wake_fd = p->cmd_fd = -1;
    lcm_destroy(p->lcm);
    p->lcm = NULL;
    return HK_ESTATE;
  }
  p->running = 1;
  return HK_OK;
}

void hk_lcm_port_stop(hk_lcm_port *p) {
  if (!p->running) return;
  atomic_store_explicit(&p->stop, 1, memory_order_release);
  hk_lcm_port_kick(p);
  pthread_join(p->thread, NULL);
  close(p->wake_fd);
  close(p->cmd_fd);
  p->wake_fd = p->cmd_fd = -1;
  lcm_destroy(p->lcm); /* also frees the subscriptions */
  p->lcm = NULL;
  p->running = 0;
}

hk_lcm_port_counts hk_lcm_port_get_counts(const hk_lcm_port *p) {
  hk_lcm_port_counts c;
  uint64_t *d = (uint64_t *)(void *)&c;
  for (size_t i = 0; i < sizeof c / sizeof(uint64_t); i++)
    d[i] = atomic_load_explicit(&((hk_lcm_port *)p)->c[i], memory_order_relaxed);
  return c;
}

hk_status hk_lcm_port_call(hk_lcm_port *p, hk_lcm_port_fn fn, void *ctx, int timeout_ms) {
  if (!p->running) return HK_ESTATE;
  int idle = 0;
  if (atomic_load(&p->call_state) != 0) return HK_EBUSY;
  p->call_fn = fn;
  p->call_ctx = ctx;
  if (!atomic_compare_exchange_strong(&p->call_state, &idle, 1)) return HK_EBUSY;
  for (int waited = 0;; waited++) {
    int s = atomic_load_explicit(&p->call_state, memory_order_acquire);
    if (s == 3) break;
    if (s == 1 && waited >= timeout_ms) {
      int want = 1;
      if (atomic_compare_exchange_strong(&p->call_state, &want, 0)) {
        hk_msgf(&p->msg, "LCM port: the I/O thread did not take the call in %d ms", timeout_ms);
        return HK_EBUSY;
      }
      continue; /* it started just now: wait for it to finish */
    }
    sleep_ms(1);
  }
  atomic_store(&p->call_state, 0);
  return HK_OK;
}

void hk_lcm_status_fill(hilkit_status_t *s, const hk_px_msg *q, const hk_lcm_port_counts *c) {
  const double *v = q->v;
  s->step = (int64_t)q->step;
  s->t = v[HK_LCM_ST_T];
  s->periods = (int64_t)v[HK_LCM_ST_PERIODS];
  s->tet_min_ns = (int64_t)v[HK_LCM_ST_TET_MIN];
  s->tet_mean_ns = (int64_t)v[HK_LCM_ST_TET_MEAN];
  s->tet_max_ns = (int64_t)v[HK_LCM_ST_TET_MAX];
  s->tet_p99_ns = (int64_t)v[HK_LCM_ST_TET_P99];
  s->overruns = (int64_t)v[HK_LCM_ST_OVERRUNS];
  s->skipped = (int64_t)v[HK_LCM_ST_SKIPPED];
  s->wd_misses = (int64_t)v[HK_LCM_ST_WD_MISSES];
  s->cmd_ok = (int64_t)v[HK_LCM_ST_CMD_OK];
  s->cmd_stale = (int64_t)v[HK_LCM_ST_CMD_STALE];
  s->saturations = (int64_t)v[HK_LCM_ST_SATURATIONS];
  s->stale_mask = (int32_t)v[HK_LCM_ST_STALE_MASK];
  s->fault = (int32_t)v[HK_LCM_ST_FAULT];
  s->rx_dropped = (int64_t)c->dropped;
  s->rx_malformed = (int64_t)(c->short_ + c->fingerprint + c->count + c->length);
  s->rx_out_of_range = (int64_t)(c->nan + c->range);
}

void hk_lcm_status_pack(hk_px_msg *msg, const hk_px_exec *ex, uint64_t saturations,
                        uint32_t stale_mask) {
  memset(msg, 0, sizeof *msg);
  const hk_px_status *s = &ex->st;
  double *v = msg->v;
  msg->flags = HK_LCM_OUT_STATUS;
  msg->n = HK_LCM_ST_N;
  msg->step = ex->sys ? (uint64_t)ex->sys->n : s->last_step;
  v[HK_LCM_ST_T] = ex->sys ? ex->sys->t0 + (double)ex->sys->n * ex->sys->h : 0.0;
  v[HK_LCM_ST_PERIODS] = (double)s->periods;
  v[HK_LCM_ST_TET_MIN] = ex->tet.n ? (double)ex->tet.min_ns : 0.0;
  v[HK_LCM_ST_TET_MEAN] = hk_px_hist_mean(&ex->tet);
  v[HK_LCM_ST_TET_MAX] = ex->tet.n ? (double)ex->tet.max_ns : 0.0;
  v[HK_LCM_ST_TET_P99] = (double)hk_px_hist_quantile(&ex->tet, 0.99);
  v[HK_LCM_ST_OVERRUNS] = (double)s->overruns;
  v[HK_LCM_ST_SKIPPED] = (double)s->skipped;
  v[HK_LCM_ST_WD_MISSES] = (double)s->wd_misses;
  v[HK_LCM_ST_CMD_OK] = (double)s->cmd_ok;
  v[HK_LCM_ST_CMD_STALE] = (double)s->cmd_stale;
  v[HK_LCM_ST_SATURATIONS] = (double)saturations;
  v[HK_LCM_ST_STALE_MASK] = (double)stale_mask;
  v[HK_LCM_ST_FAULT] = (double)s->fault;
}

/* ---- staleness watchdog ---- */

void hk_lcm_wd_init(hk_lcm_wd *w, uint32_t n, const double *timeout_s, double h,
                    const double *safe, uint64_t start) {
  memset(w, 0, sizeof *w);
  w->n = n <= HK_PX_MAX_SIG ? n : HK_PX_MAX_SIG;
  for (uint32_t i = 0; i < w->n; i++) {
    double k = h > 0 ? ceil(timeout_s[i] / h - 1e-9) : 1.0;
    w->timeout[i] = k >= 1.0 ? (k < 1e18 ? (uint64_t)k : (uint64_t)1e18) : 1u;
    w->safe[i] = safe[i];
  }
  w->last = start;
}

void hk_lcm_wd_arrival(hk_lcm_wd *w, uint64_t step) {
  if (step > w->last) w->last = step;
}

uint32_t hk_lcm_wd_apply(hk_lcm_wd *w, uint64_t now, double *v) {
  uint64_t age = now > w->last ? now - w->last : 0u;
  uint32_t mask = 0;
  for (uint32_t i = 0; i < w->n; i++)
    if (age > w->timeout[i]) {
      mask |= 1u << i;
      v[i] = w->safe[i];
    }
  if (mask && !w->mask) w->events++;
  if (mask) w->stale_periods++;
  w->mask = mask;
  return mask;
}
