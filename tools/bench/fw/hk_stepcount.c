/* hk_stepcount.c - QEMU TCG plugin (plugin API v1, QEMU 7.2) counting guest instructions per
 * simulation step, for tools/bench/fw/target_report.sh.
 *
 * Debian ships neither qemu-plugin.h nor the contrib plugins, so the dozen API entry points
 * used here are declared below as QEMU 7.2 exports them. Every executed instruction adds 1 to
 * a counter (inline, exact, deterministic). Two addresses are watched:
 *   mark=ADDR   a step boundary: the count since the previous mark is one step's cost
 *   phase=ADDR  a variant boundary: print the statistics of the steps since the last phase
 * Output lines (through qemu's -d plugin log):
 *   hk_stepcount phase N steps S min A max B mean C
 * Build: gcc -O2 -shared -fPIC -o libhk_stepcount.so hk_stepcount.c
 * Use:   qemu-system-arm ... -plugin ./libhk_stepcount.so,mark=0x...,phase=0x... -d plugin */
#include <inttypes.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- the QEMU 7.2 plugin ABI (v1) ---- */
typedef uint64_t qemu_plugin_id_t;
struct qemu_plugin_tb;
struct qemu_plugin_insn;
typedef struct qemu_info_t qemu_info_t;
enum qemu_plugin_cb_flags { QEMU_PLUGIN_CB_NO_REGS, QEMU_PLUGIN_CB_R_REGS, QEMU_PLUGIN_CB_RW_REGS };
enum qemu_plugin_op { QEMU_PLUGIN_INLINE_ADD_U64 };
typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t, struct qemu_plugin_tb *);
typedef void (*qemu_plugin_vcpu_udata_cb_t)(unsigned int, void *);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t, void *);
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t, qemu_plugin_vcpu_tb_trans_cb_t);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *, size_t);
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *, enum qemu_plugin_op, void *,
                                                uint64_t);
void qemu_plugin_register_vcpu_insn_exec_cb(struct qemu_plugin_insn *, qemu_plugin_vcpu_udata_cb_t,
                                            enum qemu_plugin_cb_flags, void *);
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t, qemu_plugin_udata_cb_t, void *);
void qemu_plugin_outs(const char *);
__attribute__((visibility("default"))) int qemu_plugin_version = 1;

/* ---- counting ---- */
static uint64_t count, last, mark_addr = UINT64_MAX, phase_addr = UINT64_MAX;
static uint64_t steps, smin, smax, ssum;
static int phase, marked;

static void report(void) {
  char b[160];
  if (steps) {
    snprintf(b, sizeof b, "hk_stepcount phase %d steps %" PRIu64 " min %" PRIu64 " max %" PRIu64 " mean %.1f\n",
             phase, steps, smin, smax, (double)ssum / (double)steps);
    qemu_plugin_outs(b);
  }
  steps = ssum = smax = 0;
  smin = UINT64_MAX;
  marked = 0;
}

static void on_mark(unsigned int vcpu, void *u) {
  (void)vcpu, (void)u;
  if (marked) {
    uint64_t d = count - last;
    steps++;
    ssum += d;
    if (d < smin) smin = d;
    if (d > smax) smax = d;
  }
  marked = 1;
  last = count;
}

static void on_phase(unsigned int vcpu, void *u) {
  (void)vcpu, (void)u;
  report();
  phase++;
}

static void on_tb(qemu_plugin_id_t id, struct qemu_plugin_tb *tb) {
  (void)id;
  for (size_t i = 0, n = qemu_plugin_tb_n_insns(tb); i < n; i++) {
    struct qemu_plugin_insn *in = qemu_plugin_tb_get_insn(tb, i);
    uint64_t a = qemu_plugin_insn_vaddr(in);
    /* the callbacks run before the instruction's own count is added */
    if (a == mark_addr) qemu_plugin_register_vcpu_insn_exec_cb(in, on_mark, QEMU_PLUGIN_CB_NO_REGS, NULL);
    if (a == phase_addr) qemu_plugin_register_vcpu_insn_exec_cb(in, on_phase, QEMU_PLUGIN_CB_NO_REGS, NULL);
    qemu_plugin_register_vcpu_insn_exec_inline(in, QEMU_PLUGIN_INLINE_ADD_U64, &count, 1);
  }
}

static void on_exit_cb(qemu_plugin_id_t id, void *u) {
  (void)id, (void)u;
  report();
  char b[80];
  snprintf(b, sizeof b, "hk_stepcount total %" PRIu64 "\n", count);
  qemu_plugin_outs(b);
}

__attribute__((visibility("default"))) int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info,
                                                               int argc, char **argv) {
  (void)info;
  smin = UINT64_MAX;
  for (int i = 0; i < argc; i++) {
    if (!strncmp(argv[i], "mark=", 5)) mark_addr = strtoull(argv[i] + 5, NULL, 0);
    if (!strncmp(argv[i], "phase=", 6)) phase_addr = strtoull(argv[i] + 6, NULL, 0);
  }
  qemu_plugin_register_vcpu_tb_trans_cb(id, on_tb);
  qemu_plugin_register_atexit_cb(id, on_exit_cb, NULL);
  return 0;
}
