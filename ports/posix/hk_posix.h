/* hk_posix.h - the POSIX real-time executive: a system stepped on absolute deadlines.
 *
 * One I/O period is a whole number N of integration steps (h = 1e-4 under 1 kHz I/O: N = 10).
 * Each period: hk_sys_step1 (outputs at the period's start, a pending parameter swapped in),
 * the user's I/O callback (read inputs, write outputs: the future transport), in lockstep the
 * exchange of a step-tagged output for the command naming that step, the post callback (the
 * inputs are final), then hk_sys_step2 and N - 1 whole steps. The step index of the period's first step is hk_sys.n at the callback.
 *
 * Pacing: real time on CLOCK_MONOTONIC deadlines (clock_nanosleep TIMER_ABSTIME; a speed
 * factor divides the wall period), as fast as possible, or lockstep (PX4-like: every output
 * carries its step index, a step advances when the command naming it arrives or a declared
 * timeout passes; then the watchdog policy applies and the miss is counted, so a lost command
 * never deadlocks a run). Overruns (a period ending after the next deadline) follow a declared
 * policy: skip the deadlines already missed, or catch up at most a bounded number of them back
 * to back; both are counted. Execution time (TET) and wake-up latency go into fixed histograms.
 *
 * SCHED_FIFO, mlockall and CPU affinity are asked for when configured; a refusal (EPERM in a
 * container) prints one warning line and the run goes on at normal priority.
 *
 * The run never allocates, takes no lock and does bounded work per period: commands come
 * through a single-producer single-consumer mailbox of C11 atomics that an I/O thread fills.
 * Messages are written at configuration time only. One executive per thread.
 */
#ifndef HK_POSIX_H
#define HK_POSIX_H

#include <stdatomic.h>
#include <stdint.h>

#include "hk_status.h"
#include "hk_system.h"

/* ---- TET histogram ------------------------------------------------------------------- */

/** Bins of a time histogram; the last one also holds everything beyond it. */
#define HK_PX_HIST_BINS 4096

/** A time histogram: min, max, mean and quantiles of durations in nanoseconds. */
typedef struct hk_px_hist {
  uint64_t n;      /**< samples */
  int64_t min_ns;  /**< smallest sample (INT64_MAX when empty) */
  int64_t max_ns;  /**< largest sample (INT64_MIN when empty) */
  int64_t sum_ns;  /**< sum of the samples (saturating) */
  int64_t bin_ns;  /**< bin width */
  uint64_t over;   /**< samples beyond the last bin's lower edge */
  uint32_t bin[HK_PX_HIST_BINS]; /**< bin i holds [i, i+1) * bin_ns; negatives go to bin 0 */
} hk_px_hist;

/** Empty histogram with bins bin_ns wide (>= 1). */
void hk_px_hist_init(hk_px_hist *h, int64_t bin_ns);
/** Add one sample (bounded: one bin update). */
void hk_px_hist_add(hk_px_hist *h, int64_t ns);
/** Mean in ns (0 when empty). */
double hk_px_hist_mean(const hk_px_hist *h);
/** Quantile q in [0, 1]: the upper edge of the bin holding the ceil(q n)-th sample, clamped to
 *  [min, max] (exact to one bin width). 0 when empty. */
int64_t hk_px_hist_quantile(const hk_px_hist *h, double q);

/* ---- SPSC mailbox -------------------------------------------------------------------- */

/** Values one message carries at most. */
#define HK_PX_MAX_SIG HK_MAX_EXT
/** Slots of a mailbox (a power of two). */
#define HK_PX_MBOX_CAP 16

/** A message: outputs or a command, tagged with the step it belongs to; values in SI. */
typedef struct hk_px_msg {
  uint64_t step;            /**< step index: of the outputs, or the one a command answers */
  uint32_t n;               /**< values used */
  uint32_t flags;           /**< free for the transport */
  double v[HK_PX_MAX_SIG];  /**< external outputs or inputs in their index order, SI */
} hk_px_msg;

/** A single-producer single-consumer queue of messages; zero-initialise or hk_px_mbox_init. */
typedef struct hk_px_mbox {
  _Alignas(64) atomic_uint head; /* next slot to read: written by the consumer only */
  _Alignas(64) atomic_uint tail; /* next slot to write: written by the producer only */
  _Alignas(64) hk_px_msg slot[HK_PX_MBOX_CAP];
  uint32_t full; /**< pushes refused because the queue was full (producer side) */
} hk_px_mbox;

/** Empty the mailbox (no thread may be using it). */
void hk_px_mbox_init(hk_px_mbox *m);
/** Producer: append a copy of msg; 0 if full (counted in m->full), 1 on success. */
int hk_px_mbox_push(hk_px_mbox *m, const hk_px_msg *msg);
/** Consumer: take the oldest message into out; 0 if empty, 1 on success. */
int hk_px_mbox_pop(hk_px_mbox *m, hk_px_msg *out);
/** Messages waiting (a snapshot). */
unsigned hk_px_mbox_count(hk_px_mbox *m);

/* ---- a port the runner drives beside its own (e.g. SocketCAN) ------------------------ */

/** A port driven once per period on the real-time thread (bounded, never blocking): it feeds
 *  a fixed set of the external inputs and sends the outputs it carries. */
typedef struct hk_px_port {
  const char *name;  /**< for messages, e.g. "CAN vcan0" */
  void *ctx;         /**< for the functions */
  uint32_t inputs;   /**< bit i: this port feeds external input i (fixed after start) */
  /** Period start: read what arrived and write the inputs it feeds into in[] (SI; a stale one
   *  takes its safe value); returns the bits of in[] it wrote. */
  uint32_t (*rx)(void *ctx, uint64_t step, double *in);
  /** The period's outputs (SI, index order) at step: send what is due. */
  void (*tx)(void *ctx, uint64_t step, const double *out, uint32_t n);
  /** Its inputs now on their safe values (bits as in inputs); may be NULL. */
  uint32_t (*stale)(void *ctx);
  /** Comma-separated names of the counters status() gives (static text); NULL: none. */
  const char *status_names;
  /** Its counters now into v[0 .. cap-1] (real-time thread, bounded); returns how many. */
  uint32_t (*status)(void *ctx, double *v, uint32_t cap);
} hk_px_port;

/* ---- the executive ------------------------------------------------------------------- */

/** How periods are paced. */
typedef enum hk_px_pace {
  HK_PX_REALTIME = 0, /**< absolute deadlines every period / speed of wall time */
  HK_PX_AFAP = 1,     /**< as fast as possible: no sleeping */
  HK_PX_LOCKSTEP = 2  /**< each period waits for the command naming its step, or a timeout */
} hk_px_pace;

/** What a period that ends after later deadlines does with the deadlines it missed. */
typedef enum hk_px_overrun {
  HK_PX_SKIP = 0,   /**< drop them: the next period starts at the next deadline to come */
  HK_PX_CATCHUP = 1 /**< run up to catchup_max of them back to back, drop the rest */
} hk_px_overrun;

/** What the inputs do when a lockstep command does not come in time. */
typedef enum hk_px_watchdog {
  HK_PX_HOLD = 0, /**< keep the last inputs */
  HK_PX_SAFE = 1  /**< take the declared safe values */
} hk_px_watchdog;

struct hk_px_exec;

/** The period's I/O: inputs set with hk_sys_set_input, outputs read; the step index of the
 *  period's first step is ex->sys->n. A nonzero return stops the run after this period. */
typedef int (*hk_px_io_fn)(void *ctx, struct hk_px_exec *ex);
/** Lockstep: hand the step-tagged outputs to the transport (must not block). */
typedef void (*hk_px_publish_fn)(void *ctx, const hk_px_msg *out);

/** A clock for tests (synthetic time); NULL members take CLOCK_MONOTONIC. */
typedef struct hk_px_clock {
  int64_t (*now)(void *ctx);                  /**< monotonic time in ns */
  void (*sleep_until)(void *ctx, int64_t t);  /**< return at or after t */
  void *ctx;
} hk_px_clock;

/** Configuration of a run (plain data; hk_px_config_default gives sensible values). */
typedef struct hk_px_config {
  hk_px_pace pace;
  double period;          /**< I/O period [s]: a whole number of steps h */
  double speed;           /**< real time: simulated seconds per wall second (> 0) */
  uint64_t periods;       /**< periods to run, 0: until hk_px_stop or the I/O callback says */
  hk_px_overrun overrun;  /**< overrun policy */
  uint32_t catchup_max;   /**< catch-up: missed periods run back to back at most */
  double timeout;         /**< lockstep: wait for a command at most [s] (> 0) */
  hk_px_watchdog watchdog;/**< lockstep: inputs after a timeout */
  double safe[HK_PX_MAX_SIG]; /**< safe values of the external inputs, SI */
  double poll;            /**< lockstep: sleep between mailbox polls [s] (0: yield) */
  int wait_fd;            /**< lockstep: an eventfd the command producer writes after each
                               push; > 0: sleep on it (ppoll) instead of polling; -1: none */
  int rt_priority;        /**< SCHED_FIFO priority 1..99 asked for, 0: none */
  int cpu;                /**< CPU to pin the calling thread to, -1: none */
  int lock_memory;        /**< mlockall(MCL_CURRENT | MCL_FUTURE) and pre-fault the stack */
  int dma_latency;        /**< hold /dev/cpu_dma_latency at 0 while the executive lives */
  hk_px_io_fn io;         /**< per-period I/O, may be NULL */
  hk_px_publish_fn publish; /**< step-tagged outputs each period, may be NULL */
  hk_px_io_fn post;       /**< after the period's inputs are final (lockstep exchange done),
                               before its steps: e.g. to log the inputs taken; may be NULL */
  void *ctx;              /**< for io and publish */
  hk_px_mbox *cmd;        /**< commands (SI inputs); lockstep needs it, else the newest applies */
  hk_px_clock clock;      /**< time source (tests); zero: CLOCK_MONOTONIC */
} hk_px_config;

/** Counters of a run (since hk_px_init or the last hk_px_reset / hk_px_clear_stats). */
typedef struct hk_px_status {
  uint64_t periods;     /**< periods run */
  uint64_t overruns;    /**< periods that ended after the next deadline */
  uint64_t skipped;     /**< deadlines dropped (skip policy, or beyond catchup_max) */
  uint64_t caught_up;   /**< periods started late, back to back, under the catch-up policy */
  uint64_t cmd_ok;      /**< lockstep commands that named their step in time */
  uint64_t wd_misses;   /**< lockstep timeouts (the watchdog applied) */
  uint64_t cmd_stale;   /**< commands naming a step already past, dropped */
  uint64_t last_step;   /**< step index of the last period's first step */
  hk_status fault;      /**< HK_OK, or the status of the step that stopped the run */
} hk_px_status;

/** What the real-time set-up obtained (bits). */
enum {
  HK_PX_GOT_FIFO = 1,   /**< SCHED_FIFO */
  HK_PX_GOT_MLOCK = 2,  /**< mlockall */
  HK_PX_GOT_CPU = 4,    /**< affinity */
  HK_PX_GOT_DMA = 8     /**< /dev/cpu_dma_latency held at 0 */
};

/** An executive: all storage inside, nothing allocated. */
typedef struct hk_px_exec {
  hk_system *sys;
  hk_px_config cfg;
  uint32_t steps_per_period; /**< N */
  int64_t period_ns;         /**< wall period: period / speed */
  hk_px_status st;
  hk_px_hist tet;   /**< execution time per period (the lockstep wait excluded) */
  hk_px_hist wake;  /**< real time: wake-up latency behind the deadline */
  hk_px_hist rtt;   /**< lockstep: outputs published to their command taken (round trip) */
  hk_px_msg out;    /**< outputs being published */
  hk_px_msg cmd;    /**< the command last taken */
  int got;          /**< HK_PX_GOT_* */
  int dma_fd;
  atomic_int stop;
  hk_msg msg;       /**< the last refusal or warning, one line */
} hk_px_exec;

/** Defaults: real time at speed 1, 1 ms period, skip policy, 1 s lockstep timeout, hold. */
void hk_px_config_default(hk_px_config *c);

/** Check cfg against the finalized system s (period a whole number of steps, ...). Refusals
 *  explained in ex->msg. No real-time set-up yet. */
hk_status hk_px_init(hk_px_exec *ex, hk_system *s, const hk_px_config *cfg);

/** Ask for what cfg names (priority, affinity, mlockall, dma latency) for the calling thread;
 *  on any refusal print one warning line to stderr and go on. Returns HK_PX_GOT_* bits. */
int hk_px_rt_setup(hk_px_exec *ex);
/** Give back the real-time set-up (normal priority, munlockall, the dma latency fd). */
void hk_px_rt_release(hk_px_exec *ex);

/** Run on the calling thread until cfg.periods, hk_px_stop, the I/O callback or a failed step.
 *  Bounded and allocation-free per period. Returns HK_OK or the failed step's status. */
hk_status hk_px_run(hk_px_exec *ex);
/** Ask a running executive to stop after its period (any thread, async-signal-safe). */
void hk_px_stop(hk_px_exec *ex);

/** Counters so far. */
static inline hk_px_status hk_px_get_status(const hk_px_exec *ex) { return ex->st; }
/** Clear counters and histograms (not the plant). */
void hk_px_clear_stats(hk_px_exec *ex);

/** Between test cases: plant back to its initial state, counters cleared. */
void hk_px_reset(hk_px_exec *ex);
/** Save the plant's whole state. */
void hk_px_save(const hk_px_exec *ex, hk_sys_snap *snap);
/** Restore a saved plant state (counters kept). */
void hk_px_restore(hk_px_exec *ex, const hk_sys_snap *snap);

/** Fill msg with the external outputs (SI) tagged with the current step index. */
void hk_px_outputs(const hk_px_exec *ex, hk_px_msg *msg);
/** Set the external inputs from msg's values (SI). */
void hk_px_apply(hk_px_exec *ex, const hk_px_msg *msg);

/** CLOCK_MONOTONIC in ns. */
int64_t hk_px_now(void);

#endif
