/* hk_can_table.h - a plant's CAN mapping read at start-up from a text table, without recompiling.
 *
 * The DBC importer tools/dbc/hk_dbc2c.py writes, with --table FILE, the same frames it writes as
 * a C header (hk_can_sig / hk_can_frame_def tables) as a text file; `hilkit run PLANT --can IFACE
 * --can-table FILE` loads it here and binds it to the plant by name (hk_can_map_bind). So any DBC
 * that cantools loads becomes a plant's mapping with Python at hand once, and no compiler later.
 * Loading is start-up code: it reads the file with stdio into storage inside hk_can_table (fixed
 * capacities below), never allocates, and refuses every malformed line with "FILE:LINE: what is
 * wrong". The bound map points into the table: the table must outlive the map.
 *
 * Grammar (version 1). One item per line; fields are separated by spaces or tabs; a line ends at
 * LF (a CR before it is dropped; the last line may lack its LF); at most HK_CAN_TABLE_MAX_LINE
 * bytes; no NUL and no control byte but tab anywhere.
 *
 *   table   = "hilkit-can-table 1" LF              the first line, exactly (the version)
 *             { blank | comment | plant | frame | sig } end { blank | comment }
 *   comment = "#" ...                              the first non-blank byte is '#'
 *   plant   = "plant" NAME                         at most once, before the first frame: the plant
 *                                                  the importer matched names against (information)
 *   frame   = "frame" NAME { KEY "=" VALUE }       keys id ext fd len dir period_us timeout_us nsig
 *   sig     = "sig" NAME { KEY "=" VALUE }         keys plant start len order type mux mux_val scale
 *                                                  offset min max safe unit
 *   end     = "end" "frames=" N "signals=" N       the totals: a table cut short is refused
 * Every key of a frame or sig line is given exactly once, in any order; a frame is followed by
 * exactly nsig sig lines, its signals in order. Values:
 *   id          decimal or 0x hex; 11 bits, or 29 with ext=1           frame
 *   ext, fd     0 or 1 (29-bit id; CAN FD)                              frame
 *   len         data bytes 0..64 (more than 8 only with fd=1)          frame
 *   dir         rx (the plant receives it: inputs) or tx (outputs)      frame
 *   period_us   0..4294967295 (0: not periodic)                         frame
 *   timeout_us  0..4294967295 (rx: stale after this long; 0: never)     frame
 *   nsig        0..64 signals                                           frame
 *   plant       the plant input (rx) / output (tx) it carries, - none   sig
 *   start       DBC start bit 0..511; len 1..64 bits                    sig
 *   order       intel (@1) or motorola (@0)                             sig
 *   type        unsigned, signed, float32 or float64                    sig
 *   mux         plain, muxer (the switch) or muxed (with mux_val)       sig
 *   mux_val     0..4294967295, the switch value of a muxed signal       sig
 *   scale, offset, min, max, safe   finite decimal (or C hex) numbers   sig
 *   unit        a string, - none                                        sig
 * A NAME or string VALUE is bare (bytes 0x21..0x7E but '"', '=' and '\') or quoted: "..." with
 * \\, \" and \xHH (HH two hex digits, not 00) for the backslash, the quote and any other byte;
 * a bare '-' means none. Numbers are bare; they are read with strtod (the C locale, which a
 * program has unless it calls setlocale), so the importer's Python repr, the shortest decimal
 * that names a double, reads back to the same bits. Example (servo_ctl.dbc, for plant servo):
 *
 *   hilkit-can-table 1
 *   # written by tools/dbc/hk_dbc2c.py from servo_ctl.dbc (cantools 45.1.0) for plant servo
 *   plant servo
 *   frame CMD id=0x200 ext=0 fd=0 len=8 dir=rx period_us=10000 timeout_us=50000 nsig=2
 *   sig voltage_cmd plant=u_a start=7 len=16 order=motorola type=signed mux=plain mux_val=0 scale=0.001 offset=0.0 min=-12.0 max=12.0 safe=1.5 unit="V"
 *   sig mode plant=- start=16 len=8 order=intel type=unsigned mux=plain mux_val=0 scale=1.0 offset=0.0 min=0.0 max=3.0 safe=0.0 unit=-
 *   end frames=1 signals=2
 *
 * Checked while reading, each refusal naming the line: the first line, every key and value (kind,
 * range, finiteness, quoting), a frame's id width and length (hk_can_msg_check), each signal in
 * the frame's bytes with a valid length and type (hk_can_msg_check of the signal alone), no
 * signal name twice in a frame, one switch at most, (id, ext) unique, the nsig and end counts,
 * nothing after end; once a frame's signals are all read, the frame as a whole (overlaps,
 * switch values; hk_can_msg_check), named by the frame's line. Binding then checks the names
 * against the plant (hk_can_map_bind).
 */
#ifndef HK_CAN_TABLE_H
#define HK_CAN_TABLE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "hk_can_map.h"
#include "hk_can_sig.h"
#include "hk_status.h"
#include "hk_system.h"

/* ---- limits ---------------------------------------------------------------------------- */

/** The table format this build reads (the first line's number). */
#define HK_CAN_TABLE_VERSION 1
/** Most frames in one table (those of a mapping). */
#define HK_CAN_TABLE_MAX_FRAMES HK_CAN_MAP_MAX_FRAMES
/** Most signals over all frames of one table. */
#define HK_CAN_TABLE_MAX_SIGS HK_CAN_MAP_MAX_SIGS
/** Bytes of string storage: every name, plant signal and unit with its terminating NUL. */
#define HK_CAN_TABLE_MAX_TEXT 32768
/** Longest line in bytes, its LF (and CR) not counted. */
#define HK_CAN_TABLE_MAX_LINE 1024
/** Longest file name kept for messages (a longer one keeps its last bytes). */
#define HK_CAN_TABLE_MAX_SOURCE 64

/* ---- the table -------------------------------------------------------------------------- */

/** A loaded table: all storage inside (about 110 KB: make it static). */
typedef struct hk_can_table {
  int ok;                                         /**< 1: loaded without refusal */
  int nframe;                                     /**< frames read */
  int nsig;                                       /**< signals read, over all frames */
  size_t ntext;                                   /**< bytes of text[] in use */
  char source[HK_CAN_TABLE_MAX_SOURCE];           /**< the file's name (messages) */
  char plant[HK_MAX_NAME];                        /**< the `plant` line, "" when absent */
  hk_can_frame_def frame[HK_CAN_TABLE_MAX_FRAMES]; /**< the frames, as hk_can_map_bind takes them */
  hk_can_msg msg[HK_CAN_TABLE_MAX_FRAMES];         /**< their layouts */
  uint32_t frame_line[HK_CAN_TABLE_MAX_FRAMES];    /**< line of each frame in the file */
  hk_can_sig sig[HK_CAN_TABLE_MAX_SIGS];           /**< every signal, frame after frame */
  const char *sig_plant[HK_CAN_TABLE_MAX_SIGS];    /**< per signal: plant signal, NULL none */
  double safe[HK_CAN_TABLE_MAX_SIGS];              /**< per signal: safe value (SI) */
  char text[HK_CAN_TABLE_MAX_TEXT];                /**< string storage */
  char line[HK_CAN_TABLE_MAX_LINE + 2];            /**< the line being read */
} hk_can_table;

/* ---- loading and binding (start-up) ------------------------------------------------------ */

/** Read the table file at path into t (replacing what it held). HK_OK; HK_ENOTFOUND when the
 *  file cannot be opened; HK_EINVAL for a malformed line, HK_ENOSPACE for a capacity, both with
 *  "FILE:LINE: what" in msg. On a refusal t holds nothing (t->ok = 0). */
hk_status hk_can_table_load(hk_can_table *t, const char *path, hk_msg *msg);

/** The same from an open stream; name is the file's name for messages (may be NULL). */
hk_status hk_can_table_read(hk_can_table *t, FILE *f, const char *name, hk_msg *msg);

/** Bind loaded table t to finalized system sys as plant `plant` (hk_can_map_bind: every name
 *  found, each input fed at most once). A refusal is prefixed with the file's name; on success
 *  msg says what was bound and which inputs the table does not carry (hk_can_table_uncarried:
 *  with LCM off the runner refuses them, named). map points into t afterwards. */
hk_status hk_can_table_bind(const hk_can_table *t, hk_can_map *map, const hk_system *sys, const char *plant,
                            hk_msg *msg);

/** Bit e set: external input e of sys has no RX frame of map feeding it. */
uint32_t hk_can_table_uncarried(const hk_can_map *map, const hk_system *sys);

#endif
