/* hk_lcm_run.c - the main job: executive + LCM port + event log (see hk_lcm_run.h). */
#define _POSIX_C_SOURCE 200809L
#include "hk_lcm_run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hilkit_param_ack_t.h"
#include "hilkit_param_request_t.h"
#include "hilkit_run_info_t.h"
#include "hk_model.h"

static const char *pace_name(hk_px_pace p) {
  return p == HK_PX_LOCKSTEP ? "lockstep" : p == HK_PX_AFAP ? "afap" : "realtime";
}

void hk_lcm_run_config_default(hk_lcm_run_config *c) {
  memset(c, 0, sizeof *c);
  c->plant = "plant";
  c->method = "";
  hk_px_config_default(&c->px);
  c->px.periods = 1000;
  hk_lcm_port_config_default(&c->port);
  c->lcm = 1;
  c->in_timeout = 0.1;
  c->status_period = 0.1;
  c->start_timeout = 10.0;
}

int hk_lcm_run_resolve(void *sys, const char *dotted) {
  return hk_sys_find_param((const hk_system *)sys, dotted);
}

void hk_lcm_run_stop(hk_lcm_runner *r) {
  r->stop_flag = 1;
  hk_px_stop(&r->ex);
  /* a lockstep wait asleep on the command eventfd: wake it (write is async-signal-safe) */
  int fd = r->ex.cfg.wait_fd;
  uint64_t one = 1;
  if (fd > 0 && write(fd, &one, sizeof one) < 0) { /* saturated: it is awake */ }
}

/* ---- the log (real-time thread: bounded, no allocation) ---- */

static int64_t wall_us(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void log_put(hk_lcm_runner *r, const char *ch, int len) {
  if (r->logging && len > 0) hk_lcm_log_put(&r->log, ch, wall_us(), r->buf, (uint32_t)len);
}

/* command_t from an hk_px_msg's values, into r->buf; returns the encoded length */
static int enc_command(hk_lcm_runner *r, uint64_t step, const double *v, uint32_t n) {
  hilkit_command_t *c = &r->ec;
  memset(c, 0, sizeof *c);
  c->step = (int64_t)step;
  c->n = (int8_t)n;
  memcpy(c->value, v, sizeof(double) * n);
  return hilkit_command_t_encode(r->buf, 0, (int)sizeof r->buf, c);
}

static void log_inputs(hk_lcm_runner *r, uint64_t step) {
  if (r->logging) log_put(r, r->ch_in, enc_command(r, step, r->in, (uint32_t)r->sys->n_ext_in));
}

static void log_received(hk_lcm_runner *r, const hk_px_msg *m) {
  if (r->logging) log_put(r, r->ch_cmd, enc_command(r, m->step, m->v, m->n));
}

/* ---- one period, real-time thread ---- */

/* copy the inputs of mask from v into r->in */
static void merge(hk_lcm_runner *r, const double *v, uint32_t mask) {
  for (int i = 0; i < r->sys->n_ext_in; i++)
    if (mask & (1u << i)) r->in[i] = v[i];
}

static void apply_inputs(hk_lcm_runner *r) {
  r->m.step = r->sys->n;
  r->m.n = (uint32_t)r->sys->n_ext_in;
  memcpy(r->m.v, r->in, sizeof(double) * r->m.n);
  hk_px_apply(&r->ex, &r->m);
}

/* the dotted name of parameter p, copied without snprintf (bounded) */
static void param_name(const hk_system *s, int p, char *out, size_t cap) {
  int mi = 0;
  while (mi + 1 < s->nm && s->m[mi + 1].p0 <= p) mi++;
  const char *a = s->m[mi].name, *b = s->m[mi].cls->p[p - s->m[mi].p0].name;
  size_t k = 0;
  for (; *a && k + 1 < cap; a++) out[k++] = *a;
  if (k + 1 < cap) out[k++] = '.';
  for (; *b && k + 1 < cap; b++) out[k++] = *b;
  out[k] = 0;
}

static void handle_param(hk_lcm_runner *r) {
  hk_px_msg *q = &r->m;
  if (!hk_px_mbox_pop(&r->param, q)) return;
  hk_system *s = r->sys;
  int idx = (int)q->flags;
  double value = q->v[0];
  int64_t id = (int64_t)q->step;
  int32_t code = HILKIT_PARAM_ACK_T_OK;
  int64_t applied = -1;
  const char *text = "";
  /* the table's range first, to tell OUT_OF_RANGE from a model's own refusal */
  int mi = 0;
  while (mi + 1 < s->nm && s->m[mi + 1].p0 <= idx) mi++;
  double pp[HK_MAX_PARAMS];
  const hk_inst *in = &s->m[mi];
  memcpy(pp, s->p + in->p0, sizeof(double) * in->cls->np);
  pp[idx - in->p0] = value;
  if (hk_model_check_params(in->cls, pp, &r->msg) != HK_OK) {
    code = HILKIT_PARAM_ACK_T_OUT_OF_RANGE;
    text = r->msg.text;
  } else {
    hk_status st = hk_sys_param_request(s, idx, value);
    if (st == HK_OK) {
      applied = (int64_t)s->n + 1; /* swapped in by the next step's first half */
    } else {
      code = st == HK_EBUSY ? HILKIT_PARAM_ACK_T_BUSY : HILKIT_PARAM_ACK_T_REFUSED;
      text = s->msg.text;
    }
  }
  if (code == HILKIT_PARAM_ACK_T_OK)
    r->param_applied++;
  else
    r->param_refused++;
  if (r->logging && code == HILKIT_PARAM_ACK_T_OK) {
    /* the change as applied, for a replay: request id, dotted name, value */
    param_name(s, idx, r->ack_text, sizeof r->ack_text);
    hilkit_param_request_t pr = {.request_id = id, .name = r->ack_text, .value = value};
    log_put(r, r->ch_param, hilkit_param_request_t_encode(r->buf, 0, (int)sizeof r->buf, &pr));
  }
  hk_px_msg a;
  hk_lcm_ack_pack(&a, id, code, applied, text);
  if (r->port_on && hk_px_mbox_push(&r->out, &a)) hk_lcm_port_kick(&r->port);
  if (r->logging) {
    size_t k = 0;
    for (; text[k] && k + 1 < sizeof r->ack_text; k++) r->ack_text[k] = text[k];
    r->ack_text[k] = 0;
    hilkit_param_ack_t pa = {.request_id = id, .status = code, .applied_step = applied,
                             .message = r->ack_text};
    log_put(r, r->ch_ack, hilkit_param_ack_t_encode(r->buf, 0, (int)sizeof r->buf, &pa));
  }
}

/* the second port's counters: published on PORT_STATUS and logged */
static void port_status(hk_lcm_runner *r) {
  const hk_px_port *x = r->cfg.extra;
  hk_px_msg *q = &r->m;
  memset(q, 0, sizeof *q);
  q->flags = HK_LCM_OUT_PORT;
  q->step = r->sys->n;
  q->n = x->status(x->ctx, q->v, HK_PX_MAX_SIG);
  if (q->n > HK_PX_MAX_SIG) q->n = HK_PX_MAX_SIG;
  if (r->port_on && hk_px_mbox_push(&r->out, q)) hk_lcm_port_kick(&r->port);
  if (r->logging) {
    static char empty[1] = "";
    hilkit_port_status_t ps;
    memset(&ps, 0, sizeof ps);
    ps.step = (int64_t)q->step;
    ps.port = x->name ? (char *)x->name : empty;
    ps.names = x->status_names ? (char *)x->status_names : empty;
    ps.n = (int8_t)q->n;
    memcpy(ps.value, q->v, sizeof(double) * q->n);
    log_put(r, r->ch_portst, hilkit_port_status_t_encode(r->buf, 0, (int)sizeof r->buf, &ps));
  }
}

static void status(hk_lcm_runner *r) {
  if (r->cfg.extra && r->cfg.extra->status) port_status(r);
  uint32_t mask = r->cfg.px.pace == HK_PX_LOCKSTEP ? r->stale_mask : r->wd.mask & r->lcm_inputs;
  if (r->cfg.extra && r->cfg.extra->stale) mask |= r->cfg.extra->stale(r->cfg.extra->ctx);
  hk_lcm_status_pack(&r->m, &r->ex, r->sys->st.saturations, mask);
  if (r->cfg.px.pace != HK_PX_LOCKSTEP) {
    /* free-running, the runner takes the commands and its watchdog declares the silences */
    r->m.v[HK_LCM_ST_CMD_OK] = (double)r->cmd_taken;
    r->m.v[HK_LCM_ST_WD_MISSES] = (double)r->wd.events;
  }
  if (r->port_on && hk_px_mbox_push(&r->out, &r->m)) hk_lcm_port_kick(&r->port);
  if (r->logging) {
    hk_lcm_port_counts c;
    if (r->port_on)
      c = hk_lcm_port_get_counts(&r->port);
    else
      memset(&c, 0, sizeof c);
    hk_lcm_status_fill(&r->es, &r->m, &c);
    log_put(r, r->ch_status, hilkit_status_t_encode(r->buf, 0, (int)sizeof r->buf, &r->es));
  }
}

/* after step1 of the period's first step, before its outputs are published */
static int io(void *ctx, hk_px_exec *ex) {
  hk_lcm_runner *r = (hk_lcm_runner *)ctx;
  hk_system *s = r->sys;
  int changed = 0;
  if (r->port_on && r->cfg.px.pace != HK_PX_LOCKSTEP) {
    /* free-running: the newest command wins; every one taken is logged as received */
    int got = 0;
    hk_px_msg *q = &r->m;
    for (int k = 0; k < HK_PX_MBOX_CAP && hk_px_mbox_pop(&r->cmd, q); k++) {
      if (got) r->cmd_superseded++;
      got = 1;
      log_received(r, q);
      merge(r, q->v, r->lcm_inputs);
    }
    if (got) {
      r->cmd_taken++;
      hk_lcm_wd_arrival(&r->wd, s->n);
    }
    uint32_t before = r->wd.mask;
    memcpy(r->tmp, r->in, sizeof r->tmp);
    hk_lcm_wd_apply(&r->wd, s->n, r->tmp);
    merge(r, r->tmp, r->lcm_inputs);
    changed = got || r->wd.mask != before;
  }
  if (r->cfg.extra && r->cfg.extra->rx(r->cfg.extra->ctx, s->n, r->tmp)) {
    merge(r, r->tmp, r->cfg.extra->inputs);
    changed = 1;
  }
  if (changed) {
    apply_inputs(r);
    log_inputs(r, s->n);
  }
  handle_param(r);
  if (r->periods_done % r->status_every == 0) status(r);
  r->periods_done++;
  (void)ex;
  return 0;
}

/* the executive's step-tagged outputs: to the port and the log */
static void publish(void *ctx, const hk_px_msg *out) {
  hk_lcm_runner *r = (hk_lcm_runner *)ctx;
  if (r->port_on) {
    r->m = *out;
    r->m.flags = HK_LCM_OUT_OUTPUTS;
    if (hk_px_mbox_push(&r->out, &r->m)) hk_lcm_port_kick(&r->port);
  }
  if (r->cfg.extra) r->cfg.extra->tx(r->cfg.extra->ctx, out->step, out->v, out->n);
  if (r->logging) {
    hilkit_outputs_t *o = &r->eo;
    memset(o, 0, sizeof *o);
    o->step = (int64_t)out->step;
    o->t = hk_sys_time(r->sys);
    o->n = (int8_t)out->n;
    memcpy(o->value, out->v, sizeof(double) * out->n);
    log_put(r, r->ch_out, hilkit_outputs_t_encode(r->buf, 0, (int)sizeof r->buf, o));
  }
}

/* lockstep: the exchange is done; log what was taken */
static int post(void *ctx, hk_px_exec *ex) {
  hk_lcm_runner *r = (hk_lcm_runner *)ctx;
  if (r->cfg.px.pace != HK_PX_LOCKSTEP) return 0;
  uint64_t n = r->sys->n;
  if (ex->st.cmd_ok != r->last_cmd_ok) {
    r->last_cmd_ok = ex->st.cmd_ok;
    r->cmd_taken++;
    log_received(r, &ex->cmd);
    merge(r, ex->cmd.v, r->lcm_inputs);
    r->stale_mask = 0;
  } else if (ex->st.wd_misses != r->last_miss) {
    r->last_miss = ex->st.wd_misses;
    merge(r, r->cfg.safe, r->lcm_inputs);
    r->stale_mask = r->lcm_inputs;
  } else {
    return 0;
  }
  /* the executive applied every input of the command: the second port's ones come back */
  if (r->cfg.extra) apply_inputs(r);
  log_inputs(r, n);
  return 0;
}

/* ---- start-up (not real time) ---- */

static void chan(char *dst, const char *prefix, const char *name) {
  snprintf(dst, HK_LCM_CHAN_LEN, "%s%s", prefix, name);
}

static void make_desc(hk_lcm_runner *r) {
  hk_system *s = r->sys;
  hilkit_channel_desc_t *d = &r->desc;
  static char empty[1] = "";
  memset(d, 0, sizeof *d);
  snprintf(r->plant_name, sizeof r->plant_name, "%s", r->cfg.plant);
  d->plant = r->plant_name;
  d->h = s->h;
  d->period = r->cfg.px.period;
  d->n_out = (int8_t)s->n_ext_out;
  d->n_in = (int8_t)s->n_ext_in;
  for (int i = 0; i < HILKIT_CHANNEL_DESC_T_MAX_SIGNALS; i++) {
    d->out_name[i] = d->out_unit[i] = d->in_name[i] = d->in_unit[i] = empty;
    if (i < s->n_ext_out) {
      d->out_name[i] = s->ext_out_name[i];
      d->out_unit[i] = (char *)s->sig_unit[s->ext_out_sig[i]];
    }
    if (i < s->n_ext_in) {
      d->in_name[i] = s->ext_in_name[i];
      d->in_unit[i] = (char *)s->sig_unit[s->ext_in_sig[i]];
      d->in_safe[i] = r->cfg.safe[i];
    }
  }
  d->in_timeout = r->cfg.px.pace == HK_PX_LOCKSTEP ? r->cfg.px.timeout : r->cfg.in_timeout;
}

static void log_start(hk_lcm_runner *r) {
  hk_system *s = r->sys;
  static char *pn[HK_MAX_PARAMS];
  static char *in_names[HK_MAX_EXT];
  static double in_vals[HK_MAX_EXT];
  for (int p = 0; p < s->np; p++) {
    param_name(s, p, r->pname[p], sizeof r->pname[p]);
    pn[p] = r->pname[p];
  }
  for (int e = 0; e < s->n_ext_in; e++) {
    in_names[e] = s->ext_in_name[e];
    in_vals[e] = r->in[e];
  }
  hilkit_run_info_t ri = {.plant = r->plant_name,
                          .build = (char *)HK_SCALAR_NAME,
                          .method = (char *)r->cfg.method,
                          .h = s->h,
                          .t0 = s->t0,
                          .period = r->cfg.px.period,
                          .pace = (char *)pace_name(r->cfg.px.pace),
                          .speed = r->cfg.px.speed,
                          .n_param = s->np,
                          .param_name = pn,
                          .param_value = s->p,
                          .n_in = s->n_ext_in,
                          .in_name = in_names,
                          .in_value = in_vals};
  log_put(r, r->ch_run, hilkit_run_info_t_encode(r->buf, 0, (int)sizeof r->buf, &ri));
  log_put(r, r->ch_desc, hilkit_channel_desc_t_encode(r->buf, 0, (int)sizeof r->buf, &r->desc));
}

/* re-publish the step-0 outputs until a first command is waiting, or the timeout */
static void handshake(hk_lcm_runner *r) {
  int64_t end = hk_px_now() + (int64_t)(r->cfg.start_timeout * 1e9);
  hk_sys_update_outputs(r->sys);
  while (!r->stop_flag && hk_px_mbox_count(&r->cmd) == 0 && hk_px_now() < end) {
    hk_px_outputs(&r->ex, &r->m);
    r->m.flags = HK_LCM_OUT_OUTPUTS;
    hk_px_mbox_push(&r->out, &r->m);
    struct timespec ts = {0, 20000000L};
    nanosleep(&ts, NULL);
  }
  r->handshake = hk_px_mbox_count(&r->cmd) > 0;
  if (!r->handshake && !r->stop_flag)
    fprintf(stderr,
            "hk_lcm_run: warning: no command on %s within %g s; starting without a controller "
            "(inputs on their safe values)\n",
            r->ch_cmd, r->cfg.start_timeout);
}

hk_status hk_lcm_run(hk_lcm_runner *r, hk_system *s, const hk_lcm_run_config *cfg) {
  memset(r, 0, sizeof *r);
  r->sys = s;
  r->cfg = *cfg;
  hk_lcm_run_config *c = &r->cfg;
  if (!s->ready) {
    hk_msgf(&r->msg, "run: the system is not finalized");
    return HK_ESTATE;
  }
  if (s->n_ext_in < 1 && c->lcm) {
    hk_msgf(&r->msg, "run: plant %s has no external input for a controller", c->plant);
    return HK_EINVAL;
  }
  if (!(c->status_period > 0) || !(c->in_timeout > 0) || !(c->start_timeout >= 0)) {
    hk_msgf(&r->msg, "run: status period and input timeout must be > 0, start timeout >= 0");
    return HK_EINVAL;
  }
  for (int e = 0; e < s->n_ext_in; e++) {
    double lo, hi;
    hk_sys_ext_input_range(s, e, &lo, &hi);
    if (!isfinite(c->safe[e]) || c->safe[e] < lo || c->safe[e] > hi) {
      hk_msgf(&r->msg, "run: safe value %g of input %s is outside its range [%g, %g]",
              c->safe[e], s->ext_in_name[e], lo, hi);
      return HK_EINVAL;
    }
  }
  /* every input exactly one source */
  uint32_t all = s->n_ext_in >= 32 ? 0xffffffffu : (1u << s->n_ext_in) - 1u;
  uint32_t ext = c->extra ? c->extra->inputs & all : 0u;
  r->lcm_inputs = c->lcm ? all & ~ext : 0u;
  if (c->extra && !c->lcm)
    for (int e = 0; e < s->n_ext_in; e++)
      if (!(ext & (1u << e))) {
        hk_msgf(&r->msg, "run: input %s has no source: %s does not carry it and LCM is off",
                s->ext_in_name[e], c->extra->name);
        return HK_EINVAL;
      }
  chan(r->ch_run, c->port.prefix, "RUN");
  chan(r->ch_desc, c->port.prefix, "DESC");
  chan(r->ch_out, c->port.prefix, "OUTPUTS");
  chan(r->ch_cmd, c->port.prefix, "COMMAND");
  chan(r->ch_in, c->port.prefix, "INPUTS");
  chan(r->ch_status, c->port.prefix, "STATUS");
  chan(r->ch_param, c->port.prefix, "PARAM");
  chan(r->ch_ack, c->port.prefix, "PARAM_ACK");
  chan(r->ch_portst, c->port.prefix, "PORT_STATUS");
  hk_px_mbox_init(&r->cmd);
  hk_px_mbox_init(&r->out);
  hk_px_mbox_init(&r->param);

  /* the executive */
  hk_px_config px = c->px;
  px.io = io;
  px.publish = publish;
  px.post = post;
  px.ctx = r;
  px.cmd = c->px.pace == HK_PX_LOCKSTEP && c->lcm ? &r->cmd : NULL;
  px.watchdog = HK_PX_SAFE;
  memcpy(px.safe, c->safe, sizeof px.safe);
  hk_status st = hk_px_init(&r->ex, s, &px);
  if (st != HK_OK) {
    hk_msgf(&r->msg, "%s", r->ex.msg.text);
    return st;
  }
  double per = (double)r->ex.steps_per_period * s->h;
  double k = floor(c->status_period / per + 0.5);
  r->status_every = k >= 1 ? (uint64_t)k : 1u;

  /* with a controller the inputs start on their safe values */
  for (int e = 0; e < s->n_ext_in; e++)
    r->in[e] = c->lcm || c->extra
                   ? c->safe[e]
                   : hk_to_double(s->sig[s->ext_in_sig[e]]) * s->sig_scale[s->ext_in_sig[e]];
  if (c->lcm || c->extra) apply_inputs(r);
  make_desc(r);
  uint64_t n0 = s->n;
  double to[HK_PX_MAX_SIG];
  for (int e = 0; e < HK_PX_MAX_SIG; e++) to[e] = c->in_timeout;
  hk_lcm_wd_init(&r->wd, (uint32_t)s->n_ext_in, to, s->h, c->safe, n0);

  if (c->log_path) {
    st = hk_lcm_log_open(&r->log, c->log_path);
    if (st != HK_OK) {
      hk_msgf(&r->msg, "%s", r->log.msg.text);
      return st;
    }
    r->logging = 1;
    log_start(r);
    log_inputs(r, n0);
  }
  if (c->lcm) {
    hk_lcm_port_config pc = c->port;
    pc.n_in = (uint32_t)s->n_ext_in;
    for (int e = 0; e < s->n_ext_in; e++) hk_sys_ext_input_range(s, e, &pc.in_min[e], &pc.in_max[e]);
    pc.h = s->h;
    pc.cmd = &r->cmd;
    pc.out = &r->out;
    pc.param = &r->param;
    pc.resolve = hk_lcm_run_resolve;
    pc.ctx = s;
    pc.desc = &r->desc;
    if (c->extra) {
      pc.port_name = c->extra->name;
      pc.port_names = c->extra->status_names;
    }
    if (pc.desc_ms == 0) pc.desc_ms = 1000;
    st = hk_lcm_port_start(&r->port, &pc);
    if (st != HK_OK) {
      hk_msgf(&r->msg, "%s", r->port.msg.text);
      if (r->logging) hk_lcm_log_close(&r->log);
      r->logging = 0;
      return st;
    }
    r->port_on = 1;
    /* lockstep: the wait sleeps on the port's command eventfd instead of polling */
    if (c->px.pace == HK_PX_LOCKSTEP) r->ex.cfg.wait_fd = r->port.cmd_fd;
    if (c->start_timeout > 0) handshake(r);
  }

  hk_px_rt_setup(&r->ex);
  if (c->on_start) c->on_start(c->hook_ctx);
  if (!r->stop_flag) st = hk_px_run(&r->ex);
  if (c->on_end) c->on_end(c->hook_ctx);
  hk_px_rt_release(&r->ex);
  status(r); /* the final counters, published and logged */
  r->ex.cfg.wait_fd = -1; /* the port's eventfd closes below: no late signal may write it */
  if (r->port_on) {
    /* let the I/O thread publish what is queued (bounded wait) */
    for (int w = 0; w < 200 && hk_px_mbox_count(&r->out) > 0; w++) {
      struct timespec ts = {0, 1000000L};
      nanosleep(&ts, NULL);
    }
    hk_lcm_port_stop(&r->port);
  }
  if (r->logging) hk_lcm_log_close(&r->log);
  if (st != HK_OK) hk_msgf(&r->msg, "run stopped at step %llu: %s", (unsigned long long)s->n,
                           hk_status_name(st));
  return st;
}
