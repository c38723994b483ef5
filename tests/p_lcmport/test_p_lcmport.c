/* test_p_lcmport.c - the LCM port (ports/lcm/hk_lcm_port.h) on memq://, with no network.
 *
 * A memq:// lcm_t is heard only by itself, so the test talks to the port through the port's own
 * lcm_t, on its I/O thread (hk_lcm_port_call): it publishes commands and bad datagrams there and
 * subscribes there to what the port publishes. The test's main thread plays the real-time side
 * (pops cmd, pushes out). Every wait polls with a bounded deadline (WAIT_MS); nothing asserts
 * speed.
 * - good commands arrive in the cmd mailbox in order, with their step and values;
 * - truncated, wrong-fingerprint, bad-count, trailing-byte, negative-step, NaN, Inf and
 *   out-of-range commands land in their own counters and never reach the mailbox; a good
 *   parameter request is resolved and pushed, a truncated one, an unknown name and a NaN value
 *   are counted and answered on PARAM_ACK with their request id and status;
 * - a flood of 10^4 mixed datagrams: every one counted exactly once, good ones either pushed or
 *   counted as dropped, the popped ones in order, the port still answering afterwards;
 * - outputs and a status pushed by the real-time side are published (decoded by a subscriber
 *   on the same lcm_t, in order, with the port's rx counters in the status);
 * - the staleness watchdog takes the safe values after each input's timeout, comes back when
 *   commands resume, counting one event per silence;
 * - start / call / stop 20 times (leaks: ASan build); refusals of a bad prefix, a bad URL, and
 *   the multicast-route hint in the udpm failure message.
 * Builds: double, float, fixed (the port's values are SI doubles in every build). */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "hilkit_param_ack_t.h"
#include "hk_lcm_port.h"
#include "hk_test.h"

#define WAIT_MS 5000
#define NIN 2

static hk_lcm_port P;
static hk_px_mbox CMD, OUT, PARAM;
static hk_px_exec EX; /* only for hk_lcm_status_pack */

static void sleep_ms(int ms) {
  struct timespec ts = {0, (long)ms * 1000000L};
  nanosleep(&ts, NULL);
}

static int resolve(void *ctx, const char *name) {
  (void)ctx;
  return strcmp(name, "motor.R_a") == 0 ? 7 : -1;
}

static void config(hk_lcm_port_config *c) {
  hk_lcm_port_config_default(c);
  snprintf(c->url, sizeof c->url, "memq://");
  snprintf(c->prefix, sizeof c->prefix, "T_");
  c->n_in = NIN;
  c->in_min[0] = -10;
  c->in_max[0] = 10;
  c->in_min[1] = 0;
  c->in_max[1] = 5;
  c->h = 1e-4;
  c->cmd = &CMD;
  c->out = &OUT;
  c->param = &PARAM;
  c->resolve = resolve;
}

static int setup(void **state) {
  (void)state;
  hk_px_mbox_init(&CMD);
  hk_px_mbox_init(&OUT);
  hk_px_mbox_init(&PARAM);
  hk_lcm_port_config c;
  config(&c);
  hk_status st = hk_lcm_port_start(&P, &c);
  if (st != HK_OK) fprintf(stderr, "start: %s\n", P.msg.text);
  return st == HK_OK ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  hk_lcm_port_stop(&P);
  return 0;
}

/* ---- what the test publishes on the I/O thread ---- */

enum kind { K_GOOD, K_SHORT, K_TINY, K_FP, K_OTHER, K_COUNT, K_NMISMATCH, K_TRAIL, K_NEGSTEP,
            K_NAN, K_INF, K_RANGE0, K_RANGE1, K_NKIND };

/* encode one command datagram of the given kind into b; returns its length */
static int make(enum kind k, int64_t step, uint8_t *b) {
  hilkit_command_t m;
  memset(&m, 0, sizeof m);
  m.step = k == K_NEGSTEP ? -5 : step;
  m.n = NIN;
  m.value[0] = 0.5 * (double)(step % 7);
  m.value[1] = 1.0 + 0.25 * (double)(step % 3);
  if (k == K_COUNT) m.n = 33;
  if (k == K_NMISMATCH) m.n = 1;
  if (k == K_NAN) m.value[1] = NAN;
  if (k == K_INF) m.value[0] = -INFINITY;
  if (k == K_RANGE0) m.value[0] = 10.5;
  if (k == K_RANGE1) m.value[1] = -0.01;
  if (k == K_OTHER) { /* an outputs_t on the command channel */
    hilkit_outputs_t o;
    memset(&o, 0, sizeof o);
    o.n = 1;
    return hilkit_outputs_t_encode(b, 0, HK_LCM_OUTPUTS_SIZE, &o);
  }
  int len = hilkit_command_t_encode(b, 0, HK_LCM_COMMAND_SIZE, &m);
  if (k == K_SHORT) len -= 9;
  if (k == K_TINY) len = 5;
  if (k == K_FP) b[3] ^= 0x10;
  if (k == K_TRAIL) b[len++] = 0;
  return len;
}

typedef struct pubjob {
  int64_t first;  /* step of the first datagram */
  int count;
  int mixed;      /* 0: all kind k; 1: kind = i % K_NKIND */
  enum kind k;
  int failed;     /* lcm_publish errors (no cmocka asserts off the test's thread) */
} pubjob;

static void pub_fn(void *ctx, lcm_t *lcm) {
  pubjob *j = (pubjob *)ctx;
  uint8_t b[HK_LCM_OUTPUTS_SIZE + 8];
  for (int i = 0; i < j->count; i++) {
    enum kind k = j->mixed ? (enum kind)((j->first + i) % K_NKIND) : j->k;
    int len = make(k, j->first + i, b);
    if (lcm_publish(lcm, "T_COMMAND", b, (unsigned)len) != 0) j->failed++;
  }
}

static void publish(int64_t first, int count, int mixed, enum kind k) {
  pubjob j = {first, count, mixed, k, 0};
  assert_int_equal(hk_lcm_port_call(&P, pub_fn, &j, WAIT_MS), HK_OK);
  assert_int_equal(j.failed, 0);
}

/* command datagrams whose fate is decided (counted after the push, unlike rx_cmd) */
static uint64_t settled(const hk_lcm_port_counts *c) {
  return c->cmd_ok + c->dropped + c->short_ + c->fingerprint + c->count + c->length + c->nan +
         c->range;
}

/* wait until the port has settled `n` command datagrams, draining cmd into got[] meanwhile */
static int drain(uint64_t n, hk_px_msg *got, int cap) {
  int k = 0;
  hk_px_msg m;
  for (int waited = 0; waited < WAIT_MS; waited++) {
    while (hk_px_mbox_pop(&CMD, &m)) {
      if (k < cap && got) got[k] = m;
      k++;
    }
    hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
    if (settled(&c) >= n) {
      while (hk_px_mbox_pop(&CMD, &m)) {
        if (k < cap && got) got[k] = m;
        k++;
      }
      return k;
    }
    sleep_ms(1);
  }
  fail_msg("port received %llu of %llu datagrams in %d ms",
           (unsigned long long)hk_lcm_port_get_counts(&P).rx_cmd, (unsigned long long)n, WAIT_MS);
  return k;
}

static void test_good_in_order(void **state) {
  (void)state;
  hk_px_msg got[16];
  publish(100, 12, 0, K_GOOD);
  int k = drain(12, got, 16);
  assert_int_equal(k, 12);
  uint8_t b[HK_LCM_COMMAND_SIZE];
  for (int i = 0; i < 12; i++) {
    hilkit_command_t m;
    make(K_GOOD, 100 + i, b);
    assert_true(hk_lcm_decode_command(b, HK_LCM_COMMAND_SIZE, &m) > 0);
    assert_int_equal(got[i].step, 100 + i);
    assert_int_equal(got[i].n, NIN);
    assert_true(got[i].v[0] == m.value[0] && got[i].v[1] == m.value[1]);
  }
  hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
  assert_int_equal(c.cmd_ok, 12);
  assert_int_equal(c.dropped + c.short_ + c.fingerprint + c.count + c.length + c.nan + c.range, 0);
}

static void test_bad_counted_never_delivered(void **state) {
  (void)state;
  /* one of each bad kind, twice */
  for (int r = 0; r < 2; r++)
    for (int k = K_SHORT; k < K_NKIND; k++) publish(10 * r + k, 1, 0, (enum kind)k);
  uint64_t nbad = 2 * (K_NKIND - 1);
  assert_int_equal(drain(nbad, NULL, 0), 0);
  hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
  assert_int_equal(c.rx_cmd, nbad);
  assert_int_equal(c.cmd_ok, 0);
  assert_int_equal(c.short_, 4);      /* K_SHORT, K_TINY */
  assert_int_equal(c.fingerprint, 4); /* K_FP, K_OTHER */
  assert_int_equal(c.count, 4);       /* K_COUNT, K_NMISMATCH */
  assert_int_equal(c.length, 4);      /* K_TRAIL, K_NEGSTEP */
  assert_int_equal(c.nan, 4);         /* K_NAN, K_INF */
  assert_int_equal(c.range, 4);       /* K_RANGE0, K_RANGE1 */
  /* the port goes on: a good one still passes */
  hk_px_msg got[1];
  publish(7, 1, 0, K_GOOD);
  assert_int_equal(drain(nbad + 1, got, 1), 1);
  assert_int_equal(got[0].step, 7);
}

/* parameter requests: a good one, the same truncated, an unknown name, a NaN value */
typedef struct acks {
  lcm_subscription_t *sub;
  int failed;
  _Atomic int n;
  int64_t id[8];
  int32_t status[8];
  char text[8][80];
} acks;
static acks A;

static void on_ack(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  acks *a = (acks *)u;
  hilkit_param_ack_t m;
  memset(&m, 0, sizeof m);
  int k = a->n;
  if (k < 8 && hilkit_param_ack_t_decode(rb->data, 0, (int)rb->data_size, &m) > 0) {
    a->id[k] = m.request_id;
    a->status[k] = m.status;
    snprintf(a->text[k], sizeof a->text[k], "%s", m.message);
    hilkit_param_ack_t_decode_cleanup(&m);
  }
  a->n++;
}

static void param_fn(void *ctx, lcm_t *lcm) {
  acks *a = (acks *)ctx;
  a->sub = lcm_subscribe(lcm, "T_PARAM_ACK", on_ack, a);
  uint8_t b[HK_LCM_PARAM_REQUEST_MAX];
  const char *names[3] = {"motor.R_a", "motor.nope", "motor.R_a"};
  for (int i = 0; i < 3; i++) {
    hilkit_param_request_t m = {.request_id = 40 + i, .name = (char *)names[i],
                                .value = i == 2 ? (double)NAN : 1.25};
    int len = hilkit_param_request_t_encode(b, 0, (int)sizeof b, &m);
    if (len <= 0) a->failed++;
    if (lcm_publish(lcm, "T_PARAM", b, (unsigned)len) != 0) a->failed++;
    if (i == 0 && lcm_publish(lcm, "T_PARAM", b, (unsigned)len - 3) != 0) a->failed++;
  }
}

static void unsub_ack_fn(void *ctx, lcm_t *lcm) { lcm_unsubscribe(lcm, ((acks *)ctx)->sub); }

static void test_param_requests(void **state) {
  (void)state;
  memset(&A, 0, sizeof A);
  assert_int_equal(hk_lcm_port_call(&P, param_fn, &A, WAIT_MS), HK_OK);
  assert_int_equal(A.failed, 0);
  for (int w = 0; w < WAIT_MS && A.n < 3; w++) sleep_ms(1);
  assert_int_equal(hk_lcm_port_call(&P, unsub_ack_fn, &A, WAIT_MS), HK_OK);
  hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
  assert_int_equal(c.rx_param, 4);
  assert_int_equal(c.param_ok, 1);
  assert_int_equal(c.param_bad, 3);
  assert_int_equal(c.tx_ack, 3);
  assert_int_equal(A.n, 3); /* the good one is the real-time side's to acknowledge */
  assert_int_equal(A.id[0], 40);
  assert_int_equal(A.status[0], HILKIT_PARAM_ACK_T_MALFORMED);
  assert_int_equal(A.id[1], 41);
  assert_int_equal(A.status[1], HILKIT_PARAM_ACK_T_UNKNOWN_NAME);
  assert_non_null(strstr(A.text[1], "motor.nope"));
  assert_int_equal(A.id[2], 42);
  assert_int_equal(A.status[2], HILKIT_PARAM_ACK_T_OUT_OF_RANGE);
  hk_px_msg m;
  assert_int_equal(hk_px_mbox_pop(&PARAM, &m), 1);
  assert_int_equal(m.step, 40);
  assert_int_equal(m.flags, 7);
  assert_true(m.v[0] == 1.25);
  assert_int_equal(hk_px_mbox_pop(&PARAM, &m), 0);
}

static void test_flood(void **state) {
  (void)state;
  enum { N = 10000, BATCH = 1000 };
  static hk_px_msg got[N];
  int k = 0;
  for (int b = 0; b < N / BATCH; b++) {
    publish((int64_t)b * BATCH, BATCH, 1, K_GOOD);
    /* drain as the real-time side would, between batches (some are dropped: cap 16) */
    hk_px_msg m;
    while (hk_px_mbox_pop(&CMD, &m) && k < N) got[k++] = m;
  }
  k += drain(N, got + k, N - k);
  hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
  uint64_t per = N / K_NKIND, extra = N % K_NKIND; /* kinds 0 .. extra-1 get one more */
  uint64_t want[K_NKIND];
  for (int i = 0; i < K_NKIND; i++) want[i] = per + ((uint64_t)i < extra ? 1u : 0u);
  assert_int_equal(c.rx_cmd, N);
  assert_int_equal(c.cmd_ok + c.dropped, want[K_GOOD]);
  assert_int_equal((uint64_t)k, c.cmd_ok);
  assert_int_equal(c.short_, want[K_SHORT] + want[K_TINY]);
  assert_int_equal(c.fingerprint, want[K_FP] + want[K_OTHER]);
  assert_int_equal(c.count, want[K_COUNT] + want[K_NMISMATCH]);
  assert_int_equal(c.length, want[K_TRAIL] + want[K_NEGSTEP]);
  assert_int_equal(c.nan, want[K_NAN] + want[K_INF]);
  assert_int_equal(c.range, want[K_RANGE0] + want[K_RANGE1]);
  assert_int_equal(c.dropped, CMD.full);
  for (int i = 0; i < k; i++) {
    assert_int_equal(got[i].step % K_NKIND, 0); /* only good ones */
    if (i) assert_true(got[i].step > got[i - 1].step);
    assert_true(isfinite(got[i].v[0]) && isfinite(got[i].v[1]));
  }
  /* still alive */
  publish(N + 1000, 1, 0, K_GOOD);
  hk_px_msg m[1];
  assert_int_equal(drain(N + 1, m, 1), 1);
  assert_int_equal(m[0].step, N + 1000);
}

/* ---- what the port publishes ---- */

typedef struct sink {
  lcm_subscription_t *so, *ss;
  _Atomic int nout, nst, bad;
  _Atomic int64_t last_step;
  hilkit_status_t st;
} sink;
static sink S;

static void on_out(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  sink *s = (sink *)u;
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) < 0 || o.n != 3 ||
      o.step != 1000 + 10 * (int64_t)s->nout || o.value[2] != (double)o.step ||
      fabs(o.t - (double)o.step * 1e-4) > 1e-12)
    s->bad++;
  s->last_step = o.step;
  s->nout++;
}

static void on_status(const lcm_recv_buf_t *rb, const char *ch, void *u) {
  (void)ch;
  sink *s = (sink *)u;
  if (hilkit_status_t_decode(rb->data, 0, (int)rb->data_size, &s->st) != HK_LCM_STATUS_SIZE)
    s->bad++;
  s->nst++;
}

static void sub_fn(void *ctx, lcm_t *lcm) {
  sink *s = (sink *)ctx;
  s->so = lcm_subscribe(lcm, "T_OUTPUTS", on_out, s);
  s->ss = lcm_subscribe(lcm, "T_STATUS", on_status, s);
}

static void unsub_fn(void *ctx, lcm_t *lcm) {
  sink *s = (sink *)ctx;
  lcm_unsubscribe(lcm, s->so);
  lcm_unsubscribe(lcm, s->ss);
}

static void test_outputs_published(void **state) {
  (void)state;
  memset(&S, 0, sizeof S);
  assert_int_equal(hk_lcm_port_call(&P, sub_fn, &S, WAIT_MS), HK_OK);
  assert_non_null(S.so);
  /* one bad command first, so the status carries a nonzero rx counter */
  publish(1, 1, 0, K_NAN);
  drain(1, NULL, 0);
  enum { NOUT = 40 };
  hk_px_msg m;
  memset(&m, 0, sizeof m);
  for (int i = 0; i < NOUT; i++) {
    m.step = 1000 + 10 * (uint64_t)i;
    m.n = 3;
    m.flags = HK_LCM_OUT_OUTPUTS;
    m.v[0] = 1.5;
    m.v[1] = -2;
    m.v[2] = (double)m.step;
    int w = 0;
    while (!hk_px_mbox_push(&OUT, &m) && w++ < WAIT_MS) sleep_ms(1); /* RT would drop */
  }
  EX.st.periods = 123;
  EX.st.wd_misses = 4;
  hk_px_hist_init(&EX.tet, 1000);
  hk_px_hist_add(&EX.tet, 5000);
  hk_lcm_status_pack(&m, &EX, 9, 0x2u);
  while (!hk_px_mbox_push(&OUT, &m)) sleep_ms(1);
  for (int w = 0; w < WAIT_MS && (S.nout < NOUT || S.nst < 1); w++) sleep_ms(1);
  assert_int_equal(hk_lcm_port_call(&P, unsub_fn, &S, WAIT_MS), HK_OK);
  assert_int_equal(S.nout, NOUT);
  assert_int_equal(S.nst, 1);
  assert_int_equal(S.bad, 0);
  assert_int_equal(S.st.periods, 123);
  assert_int_equal(S.st.wd_misses, 4);
  assert_int_equal(S.st.tet_max_ns, 5000);
  assert_int_equal(S.st.saturations, 9);
  assert_int_equal(S.st.stale_mask, 2);
  assert_int_equal(S.st.rx_out_of_range, 1);
  assert_int_equal(S.st.rx_malformed, 0);
  hk_lcm_port_counts c = hk_lcm_port_get_counts(&P);
  assert_int_equal(c.tx_outputs, NOUT);
  assert_int_equal(c.tx_status, 1);
  assert_int_equal(c.tx_fail, 0);
}

/* ---- watchdog ---- */

static void test_watchdog(void **state) {
  (void)state;
  hk_lcm_wd w;
  const double timeout[NIN] = {0.010, 0.020}, safe[NIN] = {0.0, 2.5};
  hk_lcm_wd_init(&w, NIN, timeout, 1e-3, safe, 0);
  assert_int_equal(w.timeout[0], 10);
  assert_int_equal(w.timeout[1], 20);
  double v[NIN];
  uint64_t s = 0;
  for (; s <= 50; s++) { /* a command every step */
    hk_lcm_wd_arrival(&w, s);
    v[0] = 3;
    v[1] = 4;
    assert_int_equal(hk_lcm_wd_apply(&w, s, v), 0);
    assert_true(v[0] == 3 && v[1] == 4);
  }
  /* silent after step 50: input 0 safe from step 61, input 1 from 71 */
  for (; s < 100; s++) {
    v[0] = 3;
    v[1] = 4;
    uint32_t mask = hk_lcm_wd_apply(&w, s, v);
    uint32_t want = (s > 60 ? 1u : 0u) | (s > 70 ? 2u : 0u);
    assert_int_equal(mask, want);
    assert_true(v[0] == (s > 60 ? 0.0 : 3.0));
    assert_true(v[1] == (s > 70 ? 2.5 : 4.0));
  }
  assert_int_equal(w.events, 1);
  assert_int_equal(w.stale_periods, 100 - 61);
  /* commands resume */
  for (; s < 120; s++) {
    hk_lcm_wd_arrival(&w, s);
    v[0] = 3;
    v[1] = 4;
    assert_int_equal(hk_lcm_wd_apply(&w, s, v), 0);
    assert_true(v[0] == 3 && v[1] == 4);
  }
  assert_int_equal(w.events, 1);
  /* a second silence is a second event */
  for (; s < 140; s++) hk_lcm_wd_apply(&w, s, v);
  assert_int_equal(w.events, 2);
}

/* the watchdog fed by the port: arrivals are the steps of commands popped from cmd */
static void test_watchdog_through_port(void **state) {
  (void)state;
  hk_lcm_wd w;
  const double timeout[NIN] = {0.005, 0.005}, safe[NIN] = {-1, 0};
  hk_lcm_wd_init(&w, NIN, timeout, 1e-3, safe, 0);
  double v[NIN] = {0, 0};
  hk_px_msg m;
  for (uint64_t s = 0; s < 60; s++) {
    if (s < 20 || s >= 40) { /* the controller answers steps 0..19 and 40..59 */
      publish((int64_t)s, 1, 0, K_GOOD);
      int got = 0;
      for (int t = 0; t < WAIT_MS && !got; t++)
        if (!(got = hk_px_mbox_pop(&CMD, &m))) sleep_ms(1);
      assert_int_equal(got, 1);
      assert_int_equal(m.step, s);
      hk_lcm_wd_arrival(&w, m.step);
      memcpy(v, m.v, sizeof v);
    }
    uint32_t mask = hk_lcm_wd_apply(&w, s, v);
    assert_int_equal(mask, s >= 25 && s < 40 ? 3u : 0u);
    if (mask) assert_true(v[0] == -1 && v[1] == 0);
  }
  assert_int_equal(w.events, 1);
}

/* ---- life cycle ---- */

static void nop_fn(void *ctx, lcm_t *lcm) {
  (void)lcm;
  (*(int *)ctx)++;
}

static void test_start_stop_20(void **state) {
  (void)state;
  hk_lcm_port_config c;
  config(&c);
  for (int i = 0; i < 20; i++) {
    hk_px_mbox_init(&CMD);
    assert_int_equal(hk_lcm_port_start(&P, &c), HK_OK);
    assert_int_equal(hk_lcm_port_start(&P, &c), HK_ESTATE); /* already running: refused */
    int n = 0;
    assert_int_equal(hk_lcm_port_call(&P, nop_fn, &n, WAIT_MS), HK_OK);
    assert_int_equal(n, 1);
    if (i % 2) {
      publish(i, 3, 0, K_GOOD);
      assert_int_equal(drain(3, NULL, 0), 3);
    }
    hk_lcm_port_stop(&P);
    hk_lcm_port_stop(&P); /* twice is harmless */
  }
  assert_int_equal(hk_lcm_port_call(&P, nop_fn, NULL, 10), HK_ESTATE);
}

static void test_refusals(void **state) {
  (void)state;
  hk_lcm_port_config c;
  config(&c);
  snprintf(c.prefix, sizeof c.prefix, "A.B");
  assert_int_equal(hk_lcm_port_start(&P, &c), HK_EINVAL);
  assert_non_null(strstr(P.msg.text, "A.B"));
  config(&c);
  c.n_in = 0;
  assert_int_equal(hk_lcm_port_start(&P, &c), HK_EINVAL);
  config(&c);
  c.in_min[1] = NAN;
  assert_int_equal(hk_lcm_port_start(&P, &c), HK_EINVAL);
  config(&c);
  snprintf(c.url, sizeof c.url, "nosuchprovider://");
  assert_int_equal(hk_lcm_port_start(&P, &c), HK_ESTATE);
  assert_non_null(strstr(P.msg.text, "nosuchprovider"));
  /* a udpm URL lcm_create cannot use (bad address): the message says how to add the route */
  config(&c);
  snprintf(c.url, sizeof c.url, "udpm://999.1.2.3:7667?ttl=0");
  assert_int_equal(hk_lcm_port_start(&P, &c), HK_ESTATE);
  assert_non_null(strstr(P.msg.text, "sudo ip route add 224.0.0.0/4 dev lo"));
  hk_lcm_port_stop(&P);
  /* defaults */
  hk_lcm_port_config_default(&c);
  assert_string_equal(c.url, HK_LCM_DEFAULT_URL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_good_in_order, setup, teardown),
      cmocka_unit_test_setup_teardown(test_bad_counted_never_delivered, setup, teardown),
      cmocka_unit_test_setup_teardown(test_param_requests, setup, teardown),
      cmocka_unit_test_setup_teardown(test_flood, setup, teardown),
      cmocka_unit_test_setup_teardown(test_outputs_published, setup, teardown),
      cmocka_unit_test(test_watchdog),
      cmocka_unit_test_setup_teardown(test_watchdog_through_port, setup, teardown),
      cmocka_unit_test(test_start_stop_20),
      cmocka_unit_test(test_refusals),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
