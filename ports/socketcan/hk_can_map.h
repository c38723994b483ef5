/* hk_can_map.h - a plant's CAN mapping: which frames carry which external inputs and outputs.
 *
 * A mapping is a list of frames (hk_can_frame_def): a message layout (hk_can_sig.h), its
 * direction (TX: the plant sends it, carrying external outputs; RX: the plant receives it,
 * carrying external inputs), a period, a receive timeout and, per signal, the name of the plant
 * signal it carries. It comes either from static tables (a header written by the DBC importer
 * tools/dbc/hk_dbc2c.py, bound here by name) or from hk_can_map_default, and can be written as a
 * DBC file (hk_can_dbc_write; `hilkit dbc PLANT`). Binding checks every name, every layout and
 * that each plant input has at most one source in the mapping.
 *
 * The default mapping (hk_can_map_default), documented because a controller's DBC depends on it:
 *   - RX frames first (the plant's inputs, the controller's commands, lower ids: higher bus
 *     priority), then TX frames (outputs), each in the system's order of external inputs and
 *     outputs, ids base_id, base_id+1, ... (29-bit when ext is set or base_id > 0x7FF), named
 *     <plant>_in<k> and <plant>_out<k>; signals are named as the plant's inputs and outputs;
 *   - each signal with a finite SI range [lo, hi] (|lo|, |hi| < 1e30) is a 32-bit Intel
 *     integer: signed with offset 0 and scale = hi / (2^31 - 1) when lo = -hi (0 exact, +-hi the
 *     end codes), else unsigned with offset lo and scale = (hi - lo) / (2^32 - 1); one raw step
 *     is (hi - lo) / 2^32 (4.7e-6 for +-10000, exactly 1 for an int32 count). DBC [min|max] =
 *     [lo|hi], so out-of-range values are clamped and counted, never wrapped. A signal without
 *     a finite range (an input that feeds no model) is an IEEE float64 with scale 1, no range;
 *   - signals are packed byte-aligned in order, as many as fit in 8 bytes (classic) or 64 (fd,
 *     the length then rounded up to a CAN FD length); a frame's length is the bytes it uses;
 *   - every frame's period is period_us (default 1000 us, the live run's 1 kHz I/O period);
 *     RX frames time out after timeout_us (default 100 ms, the LCM watchdog's), when their
 *     inputs take their safe values: 0 clamped into the input's range.
 * Configuration functions run off the real-time path; hk_can_map_tx / _rx / _safe are bounded
 * and allocate nothing.
 */
#ifndef HK_CAN_MAP_H
#define HK_CAN_MAP_H

#include <stdint.h>
#include <stdio.h>

#include "hk_can_sig.h"
#include "hk_system.h"

/* ---- limits ---------------------------------------------------------------------------- */

/** Most frames in one mapping. */
#define HK_CAN_MAP_MAX_FRAMES 64
/** Most signals over all frames of one mapping (mapped or not). */
#define HK_CAN_MAP_MAX_SIGS 1024
/** Most signals a default mapping makes (one per external input and output). */
#define HK_CAN_MAP_MAX_OWN (2 * HK_MAX_EXT)

/* ---- types ------------------------------------------------------------------------------ */

/** Direction of a frame, seen from the plant. */
typedef enum hk_can_dir {
  HK_CAN_TX = 0, /**< the plant sends it: its signals are external outputs */
  HK_CAN_RX = 1  /**< the plant receives it: its signals are external inputs */
} hk_can_dir;

/** One frame of a mapping (static data, e.g. from hk_dbc2c.py). */
typedef struct hk_can_frame_def {
  const hk_can_msg *msg;     /**< the layout */
  uint8_t dir;               /**< hk_can_dir */
  uint32_t period_us;        /**< TX: transmission period; RX: the sender's (0: not periodic) */
  uint32_t timeout_us;       /**< RX: stale after this long without the frame; 0: never */
  const char *const *plant;  /**< per signal: the plant output (TX) / input (RX) it carries, NULL: none */
  const double *safe;        /**< per signal: RX value when stale, TX value of an unmapped
                                  signal (SI); NULL: 0 clamped into the signal's range */
} hk_can_frame_def;

/** Options of the default mapping. */
typedef struct hk_can_map_opts {
  uint32_t base_id;    /**< first identifier (default 0x100) */
  int ext;             /**< 1: 29-bit identifiers (also when base_id > 0x7FF) */
  int fd;              /**< 1: CAN FD frames of up to 64 bytes */
  uint32_t period_us;  /**< period of every frame (default 1000) */
  uint32_t timeout_us; /**< RX timeout (default 100000) */
} hk_can_map_opts;

/** A bound mapping. All storage inside; the frame tables it points to must outlive it. */
typedef struct hk_can_map {
  char plant[HK_MAX_NAME];                      /**< plant name (for messages and the DBC) */
  int nframe;                                   /**< frames in use */
  hk_can_frame_def frame[HK_CAN_MAP_MAX_FRAMES]; /**< the frames */
  uint16_t ext0[HK_CAN_MAP_MAX_FRAMES];          /**< first entry of frame f in ext[] */
  int16_t ext[HK_CAN_MAP_MAX_SIGS];              /**< per signal: external output (TX) or input (RX), -1 */
  uint32_t mux_rr[HK_CAN_MAP_MAX_FRAMES];        /**< TX multiplexed frames: send the smallest switch value >= this */
  uint32_t inputs;                               /**< bit e: external input e has a source here */
  /* storage of a default mapping */
  hk_can_msg own_msg[HK_CAN_MAP_MAX_FRAMES];
  hk_can_sig own_sig[HK_CAN_MAP_MAX_OWN];
  const char *own_plant[HK_CAN_MAP_MAX_OWN];
  double own_safe[HK_CAN_MAP_MAX_OWN];
  char own_msg_name[HK_CAN_MAP_MAX_FRAMES][HK_MAX_NAME + 8];
  char own_sig_name[HK_CAN_MAP_MAX_OWN][HK_MAX_NAME];
} hk_can_map;

/* ---- building (configuration time) ------------------------------------------------------ */

/** Default options: base 0x100, 11-bit, classic, 1 ms periods, 100 ms RX timeout. */
void hk_can_map_opts_default(hk_can_map_opts *o);

/** Build the default mapping of finalized system s (plant name for frame names); o may be
 *  NULL for the defaults. Refuses too many signals or ids that do not fit. */
hk_status hk_can_map_default(hk_can_map *map, const hk_system *s, const char *plant, const hk_can_map_opts *o,
                             hk_msg *msg);

/** Bind static frames defs[n] to system s by name: every layout checked, every named plant
 *  signal found (TX: an external output, RX: an external input), each input fed at most once,
 *  (id, ext) unique. Refusals name the frame and signal. */
hk_status hk_can_map_bind(hk_can_map *map, const hk_system *s, const char *plant, const hk_can_frame_def *defs,
                          int n, hk_msg *msg);

/** Frame index of identifier id (ext: 29-bit) and direction dir, or -1. */
int hk_can_map_find(const hk_can_map *map, uint32_t id, int ext, int dir);

/** Bit e set: external input e is fed by an RX frame of the map (for the one-source check
 *  when several ports are active). */
static inline uint32_t hk_can_map_inputs(const hk_can_map *map) { return map->inputs; }

/* ---- real-time path ---------------------------------------------------------------------- */

/** Pack TX frame f from out_si[n_ext_out] (SI; unmapped signals take their safe value) into
 *  data (which holds the previous frame of f, or zeros); a multiplexed frame sends the next
 *  switch value in turn when the switch carries no plant output. Returns hk_can_pack's count. */
int hk_can_map_tx(hk_can_map *map, int f, const double *out_si, uint8_t *data, hk_can_counts *c);

/** Unpack RX frame f into in_si[n_ext_in] (SI): only the mapped, present signals are written
 *  and their bits set in *mask (may be NULL). Returns the number written, -1 for a short frame. */
int hk_can_map_rx(const hk_can_map *map, int f, const uint8_t *data, size_t len, double *in_si, uint32_t *mask,
                  hk_can_counts *c);

/** Put the safe values of RX frame f's mapped signals into in_si (its timeout expired); their
 *  bits are set in *mask (may be NULL). */
void hk_can_map_safe(const hk_can_map *map, int f, double *in_si, uint32_t *mask);

/** Safe value of signal k of frame f (SI). */
double hk_can_map_safe_value(const hk_can_map *map, int f, int k);

/* ---- DBC export -------------------------------------------------------------------------- */

/** Write map as a DBC file: VERSION, nodes PLANT and CONTROLLER, BO_/SG_ with units, ranges,
 *  senders and receivers, multiplexing, SIG_VALTYPE_ for floats, comments, the cycle times
 *  (GenMsgCycleTime, ms), RX timeouts (HkRxTimeout, ms), CAN FD (VFrameFormat, BusType).
 *  plant_doc (may be NULL) goes into the file's comment. Returns HK_EINVAL on a write error or
 *  a name that is not a DBC identifier (named in msg). */
hk_status hk_can_dbc_write(FILE *f, const hk_can_map *map, const char *plant_doc, hk_msg *msg);

#endif
