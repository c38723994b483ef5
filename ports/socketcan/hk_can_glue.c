/* hk_can_glue.c - the CAN side of a live run; see hk_can_glue.h. */
#define _POSIX_C_SOURCE 200809L
#include "hk_can_glue.h"

#include <math.h>
#include <string.h>
#include <time.h>

/* the hk_px_port functions (real-time path, below) */
static uint32_t glue_rx(void *ctx, uint64_t step, double *in);
static void glue_tx(void *ctx, uint64_t step, const double *out, uint32_t n);
static uint32_t glue_stale(void *ctx);

/* ---- configuration (not real time) -------------------------------------------------------- */

void hk_can_glue_config_default(hk_can_glue_config *c) {
  memset(c, 0, sizeof *c);
  c->iface = "vcan0";
  hk_can_map_opts_default(&c->map_opts);
}

static int64_t wall_ns(void) {
  struct timespec t;
  clock_gettime(CLOCK_REALTIME, &t);
  return (int64_t)t.tv_sec * 1000000000 + t.tv_nsec;
}

/* x / unit as a whole number >= 1, else 0 (a relative tolerance for the decimal periods) */
static uint64_t whole(double x, double unit) {
  double q = x / unit, r = floor(q + 0.5);
  if (!(r >= 1) || fabs(q - r) > 1e-9 * r) return 0;
  return (uint64_t)r;
}

static const char *kind_name(int k) {
  static const char *const n[] = {"error", "bus-off", "drop", "delay"};
  return k >= 0 && k < 4 ? n[k] : "?";
}

hk_status hk_can_glue_start(hk_can_glue *g, const hk_system *s, const char *plant, const hk_can_glue_config *c) {
  memset(g, 0, sizeof *g);
  g->can.fd = -1;
  g->player.rd.fd = -1;
  if (!s->ready) {
    hk_msgf(&g->msg, "CAN: the system is not finalized");
    return HK_ESTATE;
  }
  if (!c->iface && !c->play) {
    hk_msgf(&g->msg, "CAN: neither an interface nor a candump log to play");
    return HK_EINVAL;
  }
  double h = s->h, per = c->period > 0 ? c->period : h;
  if (c->h > 0 && fabs(c->h - s->h) > 1e-12 * s->h) {
    hk_msgf(&g->msg, "CAN: step h = %g s given, the system's is %g s", c->h, s->h);
    return HK_EINVAL;
  }
  uint64_t spp = whole(per, h);
  if (!(h > 0) || !isfinite(per) || spp == 0) {
    hk_msgf(&g->msg, "CAN: the I/O period %g s is not a whole number of steps h = %g s", per, h);
    return HK_EINVAL;
  }
  g->sys = s;
  g->spp = spp;
  g->period = per;
  g->period_ns = (int64_t)llround(per * 1e9);
  g->step0 = s->n;

  /* the mapping */
  hk_status st;
  if (c->map) {
    g->map = *c->map;
  } else {
    st = hk_can_map_default(&g->map, s, plant, &c->map_opts, &g->msg);
    if (st != HK_OK) return st;
  }
  hk_can_rx_def rx[HK_CAN_MAX_RX];
  hk_can_tx_def tx[HK_CAN_MAX_TX];
  uint32_t tper[HK_CAN_MAX_TX], tph[HK_CAN_MAX_TX];
  memset(rx, 0, sizeof rx);
  memset(tx, 0, sizeof tx);
  for (int f = 0; f < g->map.nframe; f++) {
    const hk_can_frame_def *d = &g->map.frame[f];
    const hk_can_msg *m = d->msg;
    uint32_t id = m->id | (m->ext ? HK_CAN_EFF : 0u);
    uint8_t fl = m->fd ? HK_CAN_FD : 0u;
    if (d->dir == HK_CAN_RX) {
      if (g->n_rx == HK_CAN_MAX_RX) {
        hk_msgf(&g->msg, "CAN: more than %d RX frames in the mapping (at %s)", HK_CAN_MAX_RX, m->name);
        return HK_EINVAL;
      }
      int i = g->n_rx++;
      g->rxf[i] = f;
      rx[i].id = id;
      rx[i].len = m->len;
      rx[i].flags = fl;
      /* timeouts are the glue's (the same for the bus and a played log): none in the port */
      g->rx_timeout[i] = d->timeout_us ? (uint64_t)ceil(d->timeout_us * 1e-6 / per - 1e-9) : 0;
      if (d->timeout_us && g->rx_timeout[i] == 0) g->rx_timeout[i] = 1;
      const int16_t *ext = &g->map.ext[g->map.ext0[f]];
      for (int k = 0; k < m->nsig; k++)
        if (ext[k] >= 0) g->rx_inputs[i] |= UINT32_C(1) << ext[k];
    } else {
      if (g->n_tx == HK_CAN_MAX_TX) {
        hk_msgf(&g->msg, "CAN: more than %d TX frames in the mapping (at %s)", HK_CAN_MAX_TX, m->name);
        return HK_EINVAL;
      }
      int j = g->n_tx++;
      g->txf[j] = f;
      uint64_t p = 1;
      if (d->period_us) {
        p = whole(d->period_us * 1e-6, per);
        if (p == 0 || p > UINT32_MAX) {
          hk_msgf(&g->msg, "CAN: frame %s (id 0x%lX) has a period of %lu us, not a whole number of I/O periods "
                  "(%g us)", m->name, (unsigned long)m->id, (unsigned long)d->period_us, per * 1e6);
          return HK_EINVAL;
        }
      }
      tx[j].id = id;
      tx[j].len = m->len;
      tx[j].flags = (uint8_t)(fl | (m->fd ? HK_CAN_BRS : 0u));
      tx[j].period = (uint32_t)p;
      tper[j] = (uint32_t)p;
      tph[j] = 0;
      hk_can_frame_zero(m, g->tx_data[j]);
    }
  }
  st = hk_can_sched_init(&g->sched, (uint32_t)g->n_tx, tper, tph);
  if (st != HK_OK) {
    hk_msgf(&g->msg, "CAN: schedule of %d TX frames refused", g->n_tx);
    return st;
  }
  /* start on the safe values of what the map feeds */
  for (int i = 0; i < g->n_rx; i++) hk_can_map_safe(&g->map, g->rxf[i], g->in, NULL);

  /* the fault plan */
  if (c->nfault < 0 || c->nfault > HK_CAN_GLUE_MAX_FAULTS) {
    hk_msgf(&g->msg, "CAN: %d fault plan entries (at most %d)", c->nfault, HK_CAN_GLUE_MAX_FAULTS);
    return HK_EINVAL;
  }
  for (int i = 0; i < c->nfault; i++) {
    const hk_can_fault_plan *f = &c->fault[i];
    if ((int)f->kind < HK_CAN_FAULT_ERROR || (int)f->kind > HK_CAN_FAULT_DELAY || !isfinite(f->t) || f->t < 0 ||
        f->t > 1e9) {
      hk_msgf(&g->msg, "CAN: fault %d (%s at t = %g s): bad kind or time", i, kind_name((int)f->kind), f->t);
      return HK_EINVAL;
    }
    if ((f->kind == HK_CAN_FAULT_BUSOFF || f->kind == HK_CAN_FAULT_DROP) && f->n == 0) {
      hk_msgf(&g->msg, "CAN: fault %d (%s at t = %g s) needs n >= 1", i, kind_name((int)f->kind), f->t);
      return HK_EINVAL;
    }
    g->fault[i] = *f;
    /* the first period at or after t (a relative tolerance for decimal times) */
    g->fault_k[i] = (uint64_t)ceil(f->t / per - 1e-9);
  }
  g->nfault = c->nfault;

  /* the socket */
  snprintf(g->iface, sizeof g->iface, "%s", c->iface ? c->iface : "");
  if (c->iface) {
    hk_can_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.ifname = c->iface;
    pc.fd = c->map_opts.fd != 0;
    for (int f = 0; f < g->map.nframe; f++) pc.fd = pc.fd || g->map.frame[f].msg->fd;
    pc.n_rx = (uint32_t)g->n_rx;
    pc.rx = rx;
    pc.n_tx = (uint32_t)g->n_tx;
    pc.tx = tx;
    pc.filter = c->accept_all ? HK_CAN_FILTER_NONE : HK_CAN_FILTER_KERNEL;
    pc.sndbuf = c->sndbuf;
    pc.record_all = true;
    pc.start = 0;
    st = hk_can_port_open(&g->can, &pc);
    if (st != HK_OK) {
      hk_msgf(&g->msg, "CAN: %s", hk_can_port_error(&g->can));
      return st;
    }
    g->have_port = 1;
    snprintf(g->name, sizeof g->name, "CAN %s", c->iface);
  } else {
    snprintf(g->name, sizeof g->name, "CAN play %.80s", c->play);
  }
  if (c->play) {
    st = hk_cd_player_open(&g->player, c->play, NULL, 0);
    if (st != HK_OK) {
      hk_msgf(&g->msg, "CAN: play %s: %s", c->play, g->player.rd.msg.text);
      hk_can_glue_stop(g);
      return HK_EINVAL;
    }
    g->playing = 1;
  }
  if (c->record) {
    const char *names[1] = {c->iface ? c->iface : "play"};
    st = hk_cd_rec_open(&g->rec, c->record, names, 1);
    if (st != HK_OK) {
      hk_msgf(&g->msg, "CAN: record %s: %s", c->record, g->rec.msg.text);
      hk_can_glue_stop(g);
      return HK_EINVAL;
    }
    g->recording = 1;
  }
  g->wall0_ns = wall_ns();

  g->port.name = g->name;
  g->port.ctx = g;
  g->port.inputs = g->map.inputs;
  g->port.rx = glue_rx;
  g->port.tx = glue_tx;
  g->port.stale = glue_stale;
  g->started = 1;
  return HK_OK;
}

const hk_px_port *hk_can_glue_port(hk_can_glue *g) { return g->started ? &g->port : NULL; }

void hk_can_glue_stop(hk_can_glue *g) {
  if (g->have_port) hk_can_port_close(&g->can);
  g->have_port = 0;
  if (g->recording) {
    hk_cd_rec_close(&g->rec);
    hk_cd_rec_counts rc = hk_cd_rec_get_counts(&g->rec);
    g->c.rec_put = rc.put;
    g->c.rec_dropped = rc.dropped_full + rc.dropped_bad;
    g->snap = g->c;
  }
  g->recording = 0;
  if (g->playing) hk_cd_player_close(&g->player);
  g->playing = 0;
}

/* ---- real-time path ---------------------------------------------------------------------- */

static uint64_t period_of(const hk_can_glue *g, uint64_t step) {
  return step > g->step0 ? (step - g->step0) / g->spp : 0u;
}

static void record(hk_can_glue *g, const hk_can_frame *f, uint64_t k) {
  if (!g->recording) return;
  hk_cd_frame r;
  hk_cd_from_can(&r, f, 0);
  r.t_ns = g->wall0_ns + (int64_t)k * g->period_ns;
  (void)hk_cd_rec_put(&g->rec, &r);
}

static void record_cd(hk_can_glue *g, const hk_cd_frame *f, uint64_t k) {
  if (!g->recording) return;
  hk_cd_frame r = *f;
  r.iface = 0;
  r.t_ns = g->wall0_ns + (int64_t)k * g->period_ns;
  (void)hk_cd_rec_put(&g->rec, &r);
}

/* an error frame of class bits cls written by the port just now (tx_ok went up): record it */
static void record_err(hk_can_glue *g, uint32_t cls, uint64_t k) {
  hk_can_frame f;
  memset(&f, 0, sizeof f);
  f.id = cls;
  f.len = 8;
  f.flags = HK_CAN_ERR;
  record(g, &f, k);
}

/* unpack data of RX frame i (port index) into the held inputs */
static void feed(hk_can_glue *g, int i, const uint8_t *data, size_t len, uint64_t k, uint32_t *changed) {
  if (hk_can_map_rx(&g->map, g->rxf[i], data, len, g->in, changed, &g->sig) >= 0) g->c.rx_fed++;
  g->rx_last[i] = k;
  g->rx_stale &= ~(UINT32_C(1) << i);
}

/* the RX frame (port index) a played frame is, -1 none, -2 a map id of another length/kind */
static int rx_index(const hk_can_glue *g, const hk_cd_frame *f) {
  for (int i = 0; i < g->n_rx; i++) {
    const hk_can_msg *m = g->map.frame[g->rxf[i]].msg;
    uint32_t id = m->id | (m->ext ? HK_CAN_EFF : 0u);
    if (id != f->id || (f->flags & HK_CD_RTR)) continue;
    if (!m->fd != !(f->flags & HK_CD_FD) || m->len != f->len) return -2;
    return i;
  }
  return -1;
}

static void fire_faults(hk_can_glue *g, uint64_t k) {
  for (int i = 0; i < g->nfault; i++) {
    if (g->fault_done[i] || g->fault_k[i] > k) continue;
    g->fault_done[i] = 1;
    g->c.faults_fired++;
    const hk_can_fault_plan *f = &g->fault[i];
    uint64_t ok0 = g->can.c.tx_ok;
    switch (f->kind) {
    case HK_CAN_FAULT_ERROR: {
      g->c.inj_err++;
      uint32_t cls = f->n ? f->n : (UINT32_C(1) << HK_CAN_ERRC_PROT);
      if (g->have_port && hk_can_fault_error(&g->can, cls, NULL) == HK_CAN_SENT) record_err(g, cls, k);
      break;
    }
    case HK_CAN_FAULT_BUSOFF:
      g->c.inj_busoff++;
      if (g->have_port) {
        hk_can_fault_busoff(&g->can, f->n);
        if (g->can.c.tx_ok > ok0) record_err(g, UINT32_C(1) << HK_CAN_ERRC_BUSOFF, k);
      }
      break;
    case HK_CAN_FAULT_DROP:
      g->c.inj_drop++;
      if (g->have_port) hk_can_fault_drop(&g->can, f->n);
      break;
    case HK_CAN_FAULT_DELAY:
      g->c.inj_delay++;
      g->delay = f->n;
      break;
    }
  }
}

static void copy_counts(hk_can_glue *g) {
  hk_can_glue_counts *c = &g->c;
  if (g->have_port) {
    const hk_can_frame_counts *p = &g->can.c;
    c->rx_ok = p->rx_ok;
    c->rx_unexpected = p->rx_unexpected;
    c->rx_bad_len = p->rx_bad_len;
    c->rx_truncated = p->rx_truncated;
    c->rx_read_errors = p->rx_read_errors;
    c->rx_bounded = p->rx_bounded;
    c->rx_kernel_drops = p->rx_kernel_drops;
    c->rx_err_frames = p->rx_err_frames;
    memcpy(c->rx_err, p->rx_err, sizeof c->rx_err);
    c->tx_ok = p->tx_ok;
    for (int d = 0; d < HK_CAN_DROP_N; d++)
      if (d != HK_CAN_DROP_DELAY_FULL) c->tx_drop[d] = p->tx_drop[d];
    c->inj_dropped = p->inj_dropped;
    c->inj_restarted = (uint32_t)p->inj_restarted;
  }
  c->tx_held = g->q_count;
  c->sig_tx_clamp = (uint64_t)g->sig.tx_clamp_phys + g->sig.tx_clamp_raw;
  c->sig_tx_nan = g->sig.tx_nan;
  c->sig_rx_clamp = g->sig.rx_clamp;
  c->sig_rx_nan = g->sig.rx_nan;
  c->sig_rx_short = g->sig.rx_short;
  if (g->playing) {
    c->play_bad_lines = g->player.rd.c.bad;
    c->play_done = hk_cd_player_done(&g->player);
  }
  if (g->recording) {
    hk_cd_rec_counts rc = hk_cd_rec_get_counts(&g->rec);
    c->rec_put = rc.put;
    c->rec_dropped = rc.dropped_full + rc.dropped_bad;
  }
  /* the snapshot, under a sequence lock */
  uint32_t s = atomic_load_explicit(&g->seq, memory_order_relaxed);
  atomic_store_explicit(&g->seq, s + 1u, memory_order_relaxed);
  atomic_thread_fence(memory_order_release);
  g->snap = *c;
  atomic_store_explicit(&g->seq, s + 2u, memory_order_release);
}

static uint32_t glue_rx(void *ctx, uint64_t step, double *in) {
  hk_can_glue *g = (hk_can_glue *)ctx;
  uint64_t k = period_of(g, step);
  uint32_t changed = 0;
  g->c.periods++;
  g->c.k = k;
  if (g->have_port) {
    uint64_t ok0 = g->can.c.tx_ok, rs0 = g->can.c.inj_restarted;
    uint32_t ns = 0;
    (void)hk_can_port_poll(&g->can, k, g->seen, HK_CAN_POLL_MAX, &ns);
    /* a bus-off episode that ended in this poll wrote its RESTARTED frame */
    if (g->can.c.inj_restarted > rs0 && g->can.c.tx_ok > ok0)
      record_err(g, UINT32_C(1) << HK_CAN_ERRC_RESTARTED, k);
    for (uint32_t j = 0; j < ns; j++) {
      const hk_can_frame *f = &g->seen[j];
      record(g, f, k);
      if (f->rx != HK_CAN_RX_NONE && !g->playing) feed(g, f->rx, f->data, f->len, k, &changed);
    }
  }
  if (g->playing) {
    int64_t t = (int64_t)k * g->period_ns + 500; /* the log's microseconds: half a one late */
    unsigned n = hk_cd_player_due(&g->player, t, g->played, HK_CAN_GLUE_PLAY_MAX);
    if (n == HK_CAN_GLUE_PLAY_MAX) g->c.play_bounded++;
    for (unsigned j = 0; j < n; j++) {
      const hk_cd_frame *f = &g->played[j];
      g->c.play_frames++;
      record_cd(g, f, k);
      if (f->flags & HK_CD_ERR) {
        g->c.play_err++;
        continue;
      }
      int i = rx_index(g, f);
      if (i == -1) g->c.play_other++;
      else if (i == -2) g->c.play_bad_len++;
      else feed(g, i, f->data, f->len, k, &changed);
    }
  }
  fire_faults(g, k);
  /* receive timeouts: a frame's signals on their safe values until it comes again */
  for (int i = 0; i < g->n_rx; i++) {
    uint32_t b = UINT32_C(1) << i;
    if (!g->rx_timeout[i] || (g->rx_stale & b) || k <= g->rx_last[i] || k - g->rx_last[i] <= g->rx_timeout[i])
      continue;
    g->rx_stale |= b;
    g->c.timeouts++;
    hk_can_map_safe(&g->map, g->rxf[i], g->in, &changed);
  }
  uint32_t sm = 0;
  for (int i = 0; i < g->n_rx; i++)
    if (g->rx_stale & (UINT32_C(1) << i)) sm |= g->rx_inputs[i];
  g->c.stale_mask = sm;
  if (sm) g->c.stale_periods++;
  /* every input it feeds, as in force (the runner merges all of them when any changed) */
  for (int e = 0; e < HK_PX_MAX_SIG; e++)
    if (g->map.inputs & (UINT32_C(1) << e)) in[e] = g->in[e];
  copy_counts(g);
  return changed & g->map.inputs;
}

/* send f now: through the port (its drop and bus-off injections), recorded when written */
static void put_frame(hk_can_glue *g, const hk_can_frame *f, uint64_t k) {
  if (!g->have_port) {
    record(g, f, k); /* no bus: recorded as it would have been sent */
    return;
  }
  if (hk_can_port_send(&g->can, f) == HK_CAN_SENT) record(g, f, k);
}

static void glue_tx(void *ctx, uint64_t step, const double *out, uint32_t n) {
  hk_can_glue *g = (hk_can_glue *)ctx;
  uint64_t k = period_of(g, step);
  (void)n;
  /* the delayed frames due now go first, in the order they were held */
  while (g->q_count && g->q_due[g->q_head] <= k) {
    hk_can_frame *f = &g->q[g->q_head];
    g->q_head = (g->q_head + 1u) % HK_CAN_GLUE_DELAY_MAX;
    g->q_count--;
    put_frame(g, f, k);
  }
  uint32_t due = hk_can_sched_due(&g->sched, k);
  for (int j = 0; j < g->n_tx; j++) {
    if (!(due & (UINT32_C(1) << j))) continue;
    int fi = g->txf[j];
    const hk_can_msg *m = g->map.frame[fi].msg;
    (void)hk_can_map_tx(&g->map, fi, out, g->tx_data[j], &g->sig);
    g->c.tx_frames++;
    hk_can_frame f;
    memset(&f, 0, sizeof f);
    f.id = m->id | (m->ext ? HK_CAN_EFF : 0u);
    f.len = m->len;
    f.flags = (uint8_t)(m->fd ? (HK_CAN_FD | HK_CAN_BRS) : 0u);
    memcpy(f.data, g->tx_data[j], m->len);
    f.rx = HK_CAN_RX_NONE;
    if (g->delay) {
      if (g->q_count == HK_CAN_GLUE_DELAY_MAX) {
        g->c.tx_drop[HK_CAN_DROP_DELAY_FULL]++;
        continue;
      }
      uint32_t q = (g->q_head + g->q_count) % HK_CAN_GLUE_DELAY_MAX;
      g->q[q] = f;
      g->q_due[q] = k + g->delay;
      g->q_count++;
      g->c.tx_delayed++;
      continue;
    }
    put_frame(g, &f, k);
  }
  copy_counts(g);
}

static uint32_t glue_stale(void *ctx) { return ((const hk_can_glue *)ctx)->c.stale_mask; }

const hk_can_glue_counts *hk_can_glue_counts_rt(const hk_can_glue *g) { return &g->c; }

void hk_can_glue_snapshot(const hk_can_glue *g, hk_can_glue_counts *out) {
  for (;;) {
    uint32_t a = atomic_load_explicit(&g->seq, memory_order_acquire);
    if (a & 1u) continue;
    *out = g->snap;
    atomic_thread_fence(memory_order_acquire);
    if (atomic_load_explicit(&g->seq, memory_order_relaxed) == a) return;
  }
}

/* ---- summary ---------------------------------------------------------------------------- */

const char *hk_can_glue_drop_name(int cause) {
  static const char *const n[] = {"ENOBUFS", "EAGAIN", "other", "invalid", "injected", "bus-off", "delay full"};
  return cause >= 0 && cause < HK_CAN_DROP_N ? n[cause] : "?";
}

const char *hk_can_glue_errc_name(int cls) {
  static const char *const n[] = {"tx-timeout", "lost-arbitration", "controller", "protocol", "transceiver",
                                  "no-ack", "bus-off", "bus-error", "restarted", "counters"};
  return cls >= 0 && cls < HK_CAN_ERRC_N ? n[cls] : "?";
}

void hk_can_glue_summary(FILE *f, const hk_can_glue *g) {
  const hk_can_glue_counts *c = &g->c;
  unsigned long long drops = 0;
  for (int d = 0; d < HK_CAN_DROP_N; d++) drops += c->tx_drop[d];
  fprintf(f, "%s: %llu periods; received %llu (fed %llu), unknown id %llu, bad length %llu, error frames %llu",
          g->name, (unsigned long long)c->periods, (unsigned long long)c->rx_ok, (unsigned long long)c->rx_fed,
          (unsigned long long)c->rx_unexpected, (unsigned long long)c->rx_bad_len,
          (unsigned long long)c->rx_err_frames);
  if (c->rx_err_frames) {
    const char *sep = " (";
    for (int k = 0; k < HK_CAN_ERRC_N; k++)
      if (c->rx_err[k]) {
        fprintf(f, "%s%s %llu", sep, hk_can_glue_errc_name(k), (unsigned long long)c->rx_err[k]);
        sep = ", ";
      }
    fprintf(f, ")");
  }
  if (c->rx_truncated || c->rx_read_errors || c->rx_kernel_drops || c->rx_bounded)
    fprintf(f, ", truncated %llu, read errors %llu, kernel drops %llu, full polls %llu",
            (unsigned long long)c->rx_truncated, (unsigned long long)c->rx_read_errors,
            (unsigned long long)c->rx_kernel_drops, (unsigned long long)c->rx_bounded);
  fprintf(f, "; sent %llu of %llu frames packed, dropped %llu", (unsigned long long)c->tx_ok,
          (unsigned long long)c->tx_frames, drops);
  if (drops) {
    const char *sep = " (";
    for (int d = 0; d < HK_CAN_DROP_N; d++)
      if (c->tx_drop[d]) {
        fprintf(f, "%s%s %llu", sep, hk_can_glue_drop_name(d), (unsigned long long)c->tx_drop[d]);
        sep = ", ";
      }
    fprintf(f, ")");
  }
  if (c->tx_delayed) fprintf(f, ", delayed %llu (%u held at the end)", (unsigned long long)c->tx_delayed, c->tx_held);
  fprintf(f, "; timeouts %llu (%llu periods on safe values, mask 0x%x now)", (unsigned long long)c->timeouts,
          (unsigned long long)c->stale_periods, c->stale_mask);
  if (c->sig_tx_clamp || c->sig_tx_nan || c->sig_rx_clamp || c->sig_rx_nan || c->sig_rx_short)
    fprintf(f, "; signals: tx clamped %llu, tx NaN %llu, rx clamped %llu, rx NaN %llu, rx short %llu",
            (unsigned long long)c->sig_tx_clamp, (unsigned long long)c->sig_tx_nan,
            (unsigned long long)c->sig_rx_clamp, (unsigned long long)c->sig_rx_nan,
            (unsigned long long)c->sig_rx_short);
  if (g->player.rd.c.lines || c->play_frames)
    fprintf(f, "; played %llu frames (not in the map %llu, bad length %llu, error frames %llu, bad lines %llu%s)",
            (unsigned long long)c->play_frames, (unsigned long long)c->play_other,
            (unsigned long long)c->play_bad_len, (unsigned long long)c->play_err,
            (unsigned long long)c->play_bad_lines, c->play_done ? ", log exhausted" : "");
  if (c->rec_put || c->rec_dropped)
    fprintf(f, "; recorded %llu frames (%llu refused)", (unsigned long long)c->rec_put,
            (unsigned long long)c->rec_dropped);
  if (g->nfault)
    fprintf(f, "; faults fired %u of %d: error frames %u, bus-off %u (restarted %u), drop %u (%llu frames), delay %u",
            c->faults_fired, g->nfault, c->inj_err, c->inj_busoff, c->inj_restarted, c->inj_drop,
            (unsigned long long)c->inj_dropped, c->inj_delay);
  fprintf(f, "\n");
}
