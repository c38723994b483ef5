/* hk_status.h - status codes and the message buffer that names what was refused.
 *
 * Every call that can refuse its input returns an hk_status and, where a message buffer is
 * given, writes one line naming the parameter, signal or model concerned and the allowed range.
 * Messages are written at init or configuration time only, never while stepping.
 */
#ifndef HK_STATUS_H
#define HK_STATUS_H

#include <stddef.h>

/** Result of a kernel call. */
typedef enum hk_status {
  HK_OK = 0,        /**< success */
  HK_EINVAL = 1,    /**< an argument or parameter is invalid (out of range, NaN, zero step) */
  HK_ENOSPACE = 2,  /**< a compile-time capacity is exhausted */
  HK_ENOTFOUND = 3, /**< no model, signal, state or parameter has that name */
  HK_ELOOP = 4,     /**< algebraic loop between models */
  HK_ESCALE = 5,    /**< connected signals declare different scales or units */
  HK_EUNCONN = 6,   /**< a model input has no source */
  HK_EMETHOD = 7,   /**< the integration method is not supported here */
  HK_ESTATE = 8,    /**< the call is not allowed in the current state (e.g. before init) */
  HK_EFAULT = 9,    /**< the system stopped on a fault (NaN, Inf, range) */
  HK_EBUSY = 10     /**< a parameter change is still pending */
} hk_status;

/** Capacity of one message. */
#define HK_MSG_LEN 200

/** One line of explanation that goes with a status. */
typedef struct hk_msg {
  char text[HK_MSG_LEN];
} hk_msg;

/** Write a message (printf format); msg may be NULL. */
void hk_msgf(hk_msg *msg, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** Name of a status code, e.g. "HK_EINVAL". */
const char *hk_status_name(hk_status st);

#endif
