/* hk_lcm_msg.h - decoding the hilkit LCM types with the checks the generated code lacks.
 *
 * The generated hilkit_<type>_decode refuses (returns < 0) a buffer shorter than the type and
 * one whose 64-bit fingerprint is not the type's. The payloads are fixed-size (value[32]), so
 * decoding outputs_t and command_t never allocates, and their count n is an ordinary field the
 * generated code does not judge: these wrappers refuse a count outside 0..MAX and a buffer
 * with trailing bytes, so the port counts every such message as malformed and drops it.
 * Return: bytes decoded (> 0), or HK_LCM_E_* (< 0). Ranges and NaN are the port's business
 * (it knows each signal's limits).
 */
#ifndef HK_LCM_MSG_H
#define HK_LCM_MSG_H

#include <stdint.h>

#include "hilkit_channel_desc_t.h"
#include "hilkit_command_t.h"
#include "hilkit_outputs_t.h"
#include "hilkit_port_status_t.h"
#include "hilkit_param_request_t.h"
#include "hilkit_status_t.h"

/** Encoded sizes (fingerprint included) of the fixed-size types: buffers of these sizes take
 *  any message of the type (tests/p_lcm checks them against the generated _encoded_size). */
#define HK_LCM_OUTPUTS_SIZE 281
#define HK_LCM_COMMAND_SIZE 273
#define HK_LCM_STATUS_SIZE 144
/** Buffer for an encoded channel_desc_t (64 names and units of up to 63 bytes, and more). */
#define HK_LCM_DESC_MAX 16384
/** Buffer for an encoded port_status_t (port name and counter names up to 4 KiB). */
#define HK_LCM_PORT_STATUS_MAX 8192
/** Largest param_request_t a receiver accepts (name of MAX_NAME bytes, NUL included). */
#define HK_LCM_PARAM_REQUEST_MAX (8 + 8 + 4 + HILKIT_PARAM_REQUEST_T_MAX_NAME + 8)

/** The generated decode refused the buffer (short or wrong fingerprint). */
#define HK_LCM_E_DECODE (-1)
/** The count n is outside 0..MAX_VALUES. */
#define HK_LCM_E_COUNT (-2)
/** The buffer is longer than the message (bytes after it). */
#define HK_LCM_E_LENGTH (-3)
/** A string is empty, longer than its maximum, beyond the buffer or not NUL-terminated. */
#define HK_LCM_E_STRING (-4)

/** Decode a command from buf[0 .. len-1] into m (no allocation); < 0 when refused. */
static inline int hk_lcm_decode_command(const void *buf, int len, hilkit_command_t *m) {
  int r = hilkit_command_t_decode(buf, 0, len, m);
  if (r < 0)
    return HK_LCM_E_DECODE;
  if (m->n < 0 || m->n > HILKIT_COMMAND_T_MAX_VALUES)
    return HK_LCM_E_COUNT;
  return r == len ? r : HK_LCM_E_LENGTH;
}

/** Decode plant outputs from buf[0 .. len-1] into m (no allocation); < 0 when refused. */
static inline int hk_lcm_decode_outputs(const void *buf, int len, hilkit_outputs_t *m) {
  int r = hilkit_outputs_t_decode(buf, 0, len, m);
  if (r < 0)
    return HK_LCM_E_DECODE;
  if (m->n < 0 || m->n > HILKIT_OUTPUTS_T_MAX_VALUES)
    return HK_LCM_E_COUNT;
  return r == len ? r : HK_LCM_E_LENGTH;
}

/** Decode a parameter request; the string length is checked before the generated decode,
 *  which would otherwise malloc whatever length the wire claims (and leak it when the buffer
 *  then proves short) and accept a name without its NUL. On success release m with
 *  hilkit_param_request_t_decode_cleanup; on refusal nothing is held. Allocates the name. */
static inline int hk_lcm_decode_param_request(const void *buf, int len,
                                              hilkit_param_request_t *m) {
  const uint8_t *b = (const uint8_t *)buf;
  if (len < 8 + 8 + 4 + 1 + 8)
    return HK_LCM_E_DECODE;
  uint32_t u = ((uint32_t)b[16] << 24) | ((uint32_t)b[17] << 16) | ((uint32_t)b[18] << 8) | b[19];
  if (u < 1u || u > (uint32_t)HILKIT_PARAM_REQUEST_T_MAX_NAME)
    return HK_LCM_E_STRING;
  int n = (int)u;
  if (20 + n + 8 != len)
    return 20 + n + 8 > len ? HK_LCM_E_DECODE : HK_LCM_E_LENGTH;
  if (b[20 + n - 1] != 0)
    return HK_LCM_E_STRING;
  return hilkit_param_request_t_decode(buf, 0, len, m) < 0 ? HK_LCM_E_DECODE : len;
}

#endif
