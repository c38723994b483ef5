/* hk_px_mbox.c - the single-producer single-consumer mailbox and the time histogram.
 * The mailbox is a ring of HK_PX_MBOX_CAP slots indexed by two free-running counters: the
 * producer owns tail, the consumer head. A slot is written before tail is released and read
 * before head is released, so neither side ever sees a half-written message. */
#include <string.h>

#include "hk_posix.h"

_Static_assert((HK_PX_MBOX_CAP & (HK_PX_MBOX_CAP - 1)) == 0, "HK_PX_MBOX_CAP must be a power of two");

void hk_px_mbox_init(hk_px_mbox *m) {
  atomic_init(&m->head, 0u);
  atomic_init(&m->tail, 0u);
  m->full = 0;
}

int hk_px_mbox_push(hk_px_mbox *m, const hk_px_msg *msg) {
  unsigned t = atomic_load_explicit(&m->tail, memory_order_relaxed);
  unsigned h = atomic_load_explicit(&m->head, memory_order_acquire);
  if (t - h >= HK_PX_MBOX_CAP) {
    m->full++;
    return 0;
  }
  m->slot[t & (HK_PX_MBOX_CAP - 1)] = *msg;
  atomic_store_explicit(&m->tail, t + 1u, memory_order_release);
  return 1;
}

int hk_px_mbox_pop(hk_px_mbox *m, hk_px_msg *out) {
  unsigned h = atomic_load_explicit(&m->head, memory_order_relaxed);
  unsigned t = atomic_load_explicit(&m->tail, memory_order_acquire);
  if (t == h) return 0;
  *out = m->slot[h & (HK_PX_MBOX_CAP - 1)];
  atomic_store_explicit(&m->head, h + 1u, memory_order_release);
  return 1;
}

unsigned hk_px_mbox_count(hk_px_mbox *m) {
  unsigned t = atomic_load_explicit(&m->tail, memory_order_acquire);
  unsigned h = atomic_load_explicit(&m->head, memory_order_acquire);
  return t - h;
}

/* ---- histogram ---- */

void hk_px_hist_init(hk_px_hist *h, int64_t bin_ns) {
  memset(h, 0, sizeof *h);
  h->bin_ns = bin_ns >= 1 ? bin_ns : 1;
  h->min_ns = INT64_MAX;
  h->max_ns = INT64_MIN;
}

void hk_px_hist_add(hk_px_hist *h, int64_t ns) {
  h->n++;
  if (ns < h->min_ns) h->min_ns = ns;
  if (ns > h->max_ns) h->max_ns = ns;
  if ((ns > 0 && h->sum_ns > INT64_MAX - ns) || (ns < 0 && h->sum_ns < INT64_MIN - ns))
    h->sum_ns = ns > 0 ? INT64_MAX : INT64_MIN;
  else
    h->sum_ns += ns;
  int64_t i = ns > 0 ? ns / h->bin_ns : 0;
  if (i >= HK_PX_HIST_BINS - 1) {
    i = HK_PX_HIST_BINS - 1;
    h->over++;
  }
  h->bin[i]++;
}

double hk_px_hist_mean(const hk_px_hist *h) { return h->n ? (double)h->sum_ns / (double)h->n : 0.0; }

int64_t hk_px_hist_quantile(const hk_px_hist *h, double q) {
  if (h->n == 0) return 0;
  if (!(q > 0)) return h->min_ns;
  if (q >= 1) return h->max_ns;
  /* rank of the sample wanted, 1-based: ceil(q n) */
  double r = q * (double)h->n;
  uint64_t rank = (uint64_t)r;
  if ((double)rank < r) rank++;
  if (rank < 1) rank = 1;
  uint64_t c = 0;
  int64_t v = h->max_ns;
  for (int i = 0; i < HK_PX_HIST_BINS; i++) {
    c += h->bin[i];
    if (c >= rank) {
      v = i == HK_PX_HIST_BINS - 1 ? h->max_ns : (int64_t)(i + 1) * h->bin_ns;
      break;
    }
  }
  if (v > h->max_ns) v = h->max_ns;
  if (v < h->min_ns) v = h->min_ns;
  return v;
}
