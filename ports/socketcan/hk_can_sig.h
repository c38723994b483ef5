/* hk_can_sig.h - CAN signals packed into and unpacked from frame bytes as DBC defines them.
 *
 * A message descriptor (name, id, length, signals) and its signal descriptors are static
 * tables: written by hand, by hk_can_map.h for a plant's default mapping, or by the DBC
 * importer tools/dbc/hk_dbc2c.py. Packing turns physical values (double, SI) into the bytes of
 * one frame, unpacking turns the bytes back; both are bounded (at most HK_CAN_MAX_MSG_SIGS
 * signals of at most 64 bits, each moved a byte at a time), allocate nothing, need no libm and
 * no operating system, and build on every target and scalar build (values are double always).
 *
 * Bit layouts (DBC `SG_ name : start|length@order sign`):
 *   - Intel, `@1`: little-endian. `start` is the least significant bit; bit b of the frame is
 *     bit b%8 of byte b/8, and the signal occupies bits start .. start+length-1.
 *   - Motorola, `@0`: big-endian with DBC's sawtooth numbering. `start` is the most significant
 *     bit, numbered as for Intel (byte*8 + bit, bit 7 the byte's MSB); from there the signal runs
 *     towards bit 0 of that byte, then on from bit 7 of the next byte.
 *   - `+` unsigned, `-` two's complement signed; IEEE float32 / float64 (SIG_VALTYPE_ 1 / 2)
 *     are 32 / 64 bits placed in either order like an unsigned integer of their bits.
 *
 * Values: phys = raw * scale + offset. Packing computes raw = round((phys - offset) / scale)
 * to nearest, ties away from zero (C's round(); Python's round() and thus cantools round ties to
 * even, which only matters for values exactly half-way between two raw steps). Float signals
 * take raw = (phys - offset) / scale rounded to the float's precision (to nearest, ties even).
 *
 * Saturation is counted, never a silent wrap:
 *   - a physical value outside [min, max] (only when min < max; min = max = 0 is DBC's "no
 *     range") is clamped to it and counted (tx_clamp_phys; on unpack rx_clamp, where an integer
 *     code that decodes within half a raw step past a bound, a rounding error of the bound's own
 *     code, is clamped without counting);
 *   - a raw value outside the signal's bit range ([0, 2^n-1], [-2^(n-1), 2^(n-1)-1], or the
 *     finite floats) is clamped to it and counted (tx_clamp_raw); +-Inf is clamped like any other
 *     value outside a range;
 *   - NaN is refused and counted (tx_nan): the signal keeps the raw bits it has in the buffer on
 *     entry, i.e. the previous frame packed into that buffer, 0 after hk_can_frame_zero. On
 *     unpack a float signal carrying NaN is refused (rx_nan) and its value left as it was;
 *   - unpacking fewer bytes than the message's length is refused and counted (rx_short); more
 *     bytes are accepted (a CAN FD frame is padded up to the next valid DLC) and the rest ignored.
 *
 * Multiplexed messages (DBC `M` / `mN`): one signal is the multiplexer switch (an integer with
 * scale 1 and offset 0, the same convention as cantools, which selects by its value); a signal
 * multiplexed by value N is packed and unpacked only when the switch is N. Plain signals always.
 * Extended multiplexing (SG_MUL_VAL_) is not carried (the importer refuses it).
 */
#ifndef HK_CAN_SIG_H
#define HK_CAN_SIG_H

#include <stddef.h>
#include <stdint.h>

#include "hk_status.h"

/* ---- limits ---------------------------------------------------------------------------- */

/** Most data bytes of a frame (CAN FD). */
#define HK_CAN_MAX_LEN 64
/** Most signals in one message (bounds the work per frame and the caller's value arrays). */
#define HK_CAN_MAX_MSG_SIGS 64
/** Largest 11-bit and 29-bit identifiers. */
#define HK_CAN_SFF_MAX 0x7FFu
#define HK_CAN_EFF_MAX 0x1FFFFFFFu

/* ---- descriptors ------------------------------------------------------------------------ */

/** Byte order, numbered as DBC's `@` digit. */
typedef enum hk_can_order {
  HK_CAN_MOTOROLA = 0, /**< `@0`: big-endian, start = MSB in sawtooth numbering */
  HK_CAN_INTEL = 1     /**< `@1`: little-endian, start = LSB */
} hk_can_order;

/** What the raw bits hold. */
typedef enum hk_can_vtype {
  HK_CAN_UNSIGNED = 0, /**< `+` */
  HK_CAN_SIGNED = 1,   /**< `-`, two's complement */
  HK_CAN_FLOAT32 = 2,  /**< SIG_VALTYPE_ 1: IEEE binary32, length 32 */
  HK_CAN_FLOAT64 = 3   /**< SIG_VALTYPE_ 2: IEEE binary64, length 64 */
} hk_can_vtype;

/** A signal's role in multiplexing. */
typedef enum hk_can_muxrole {
  HK_CAN_PLAIN = 0, /**< always present */
  HK_CAN_MUXER = 1, /**< the multiplexer switch (`M`) */
  HK_CAN_MUXED = 2  /**< present when the switch equals mux_val (`mN`) */
} hk_can_muxrole;

/** One signal of a message (static data). */
typedef struct hk_can_sig {
  const char *name;  /**< DBC name */
  const char *unit;  /**< unit text (may be NULL) */
  uint16_t start;    /**< DBC start bit, 0..511 */
  uint8_t len;       /**< length in bits, 1..64 */
  uint8_t order;     /**< hk_can_order */
  uint8_t type;      /**< hk_can_vtype */
  uint8_t mux;       /**< hk_can_muxrole */
  uint32_t mux_val;  /**< the switch value that selects an HK_CAN_MUXED signal */
  double scale;      /**< phys = raw * scale + offset; > 0 */
  double offset;     /**< see scale */
  double min;        /**< physical range, applied when min < max */
  double max;        /**< see min */
} hk_can_sig;

/** One message: a frame layout (static data). */
typedef struct hk_can_msg {
  const char *name;       /**< DBC name */
  uint32_t id;            /**< identifier without flags: 11 or 29 bits */
  uint8_t ext;            /**< 1: 29-bit (extended) identifier */
  uint8_t fd;             /**< 1: sent as a CAN FD frame */
  uint8_t len;            /**< data bytes, 0..64 (more than 8: CAN FD) */
  uint8_t nsig;           /**< number of signals, <= HK_CAN_MAX_MSG_SIGS */
  const hk_can_sig *sig;  /**< the signals */
} hk_can_msg;

/** Counters of refused and clamped values (add up across calls; zero them to start). */
typedef struct hk_can_counts {
  uint32_t tx_clamp_phys; /**< pack: physical value outside [min, max], clamped */
  uint32_t tx_clamp_raw;  /**< pack: raw value outside the bit range, clamped */
  uint32_t tx_nan;        /**< pack: NaN refused, the previous raw bits kept */
  uint32_t rx_clamp;      /**< unpack: value outside [min, max], clamped */
  uint32_t rx_nan;        /**< unpack: float signal holding NaN, refused */
  uint32_t rx_short;      /**< unpack: frame shorter than the message, refused */
} hk_can_counts;

/* ---- checking (configuration time) ------------------------------------------------------ */

/** Check a message table: id width, length, every signal inside the frame, lengths and types,
 *  scale > 0, finite numbers, at most one multiplexer switch (integer, scale 1, offset 0, at most
 *  32 bits) and muxed signals only with one. Refusals name message and signal. */
hk_status hk_can_msg_check(const hk_can_msg *m, hk_msg *msg);

/** Index of the multiplexer switch of m, or -1. */
int hk_can_msg_muxer(const hk_can_msg *m);

/** Index of the signal called name in m, or -1. */
int hk_can_msg_find(const hk_can_msg *m, const char *name);

/** Whether two signals share any bit of a frame (whatever their byte orders). */
int hk_can_sig_overlap(const hk_can_sig *a, const hk_can_sig *b);

/* ---- packing and unpacking (real-time path: bounded, no allocation) ---------------------- */

/** Zero the data bytes of m (the state "no previous frame" for NaN refusals). */
void hk_can_frame_zero(const hk_can_msg *m, uint8_t *data);

/** Whether signal i of m is present in a frame whose multiplexer switch is muxval (plain
 *  signals and the switch always; muxval is ignored when m has no switch). */
int hk_can_sig_active(const hk_can_msg *m, int i, uint64_t muxval);

/** Pack phys[m->nsig] (SI) into data[m->len], which holds the previous frame (or zeros): the
 *  bytes are rebuilt from zero, every active signal written, NaN ones keeping their previous
 *  raw bits. For a multiplexed message phys[switch] selects the signals (the inactive ones are
 *  not read). Counts into c (may be NULL). Returns the number of signals clamped or refused. */
int hk_can_pack(const hk_can_msg *m, const double *phys, uint8_t *data, hk_can_counts *c);

/** Unpack data[len] into phys[m->nsig]: only the signals active for the frame's switch value
 *  are written; got[i] (may be NULL) says which. Returns the number of signals written, or -1
 *  when len < m->len (nothing written, counted). */
int hk_can_unpack(const hk_can_msg *m, const uint8_t *data, size_t len, double *phys, uint8_t *got,
                  hk_can_counts *c);

/** Raw bits of signal s in data (zero-extended; the caller knows the frame is long enough). */
uint64_t hk_can_raw_get(const hk_can_sig *s, const uint8_t *data);

/** Write the low s->len bits of raw as signal s into data (other bits untouched). */
void hk_can_raw_put(const hk_can_sig *s, uint8_t *data, uint64_t raw);

/** Physical value of a raw bit pattern of s (sign-extended or reinterpreted as IEEE); NaN only
 *  for a float signal holding NaN. No clamping. */
double hk_can_raw_to_phys(const hk_can_sig *s, uint64_t raw);

/** Raw bits for physical value v of s with clamping as hk_can_pack does; *flags gets bit 0 for a
 *  physical clamp, bit 1 for a raw clamp, bit 2 for NaN (then the return value is 0). */
uint64_t hk_can_phys_to_raw(const hk_can_sig *s, double v, unsigned *flags);

/** Add the counters of b to a. */
void hk_can_counts_add(hk_can_counts *a, const hk_can_counts *b);

#endif
