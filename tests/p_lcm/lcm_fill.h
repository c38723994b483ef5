/* lcm_fill.h - distinctive contents for every hilkit LCM type (tests/p_lcm). */
#ifndef LCM_FILL_H
#define LCM_FILL_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "hilkit_channel_desc_t.h"
#include "hilkit_command_t.h"
#include "hilkit_outputs_t.h"
#include "hilkit_param_ack_t.h"
#include "hilkit_param_request_t.h"
#include "hilkit_status_t.h"

/** A double whose bits are awkward: signed zero, subnormal, extremes, a NaN payload. */
static inline double lcm_fill_value(int i) {
  static const uint64_t special[] = {0x8000000000000000u, 0x0000000000000001u,
                                     0x7fefffffffffffffu, 0x7ff8000000000123u,
                                     0xfff0000000000000u, 0x3ff0000000000001u};
  double v;
  if (i < (int)(sizeof special / sizeof special[0])) {
    memcpy(&v, &special[i], sizeof v);
    return v;
  }
  return (double)(i * 7919 % 1000) / 3.0 - 150.0;
}

/** Outputs with all MAX_VALUES used (the largest message). */
static inline void lcm_fill_outputs(hilkit_outputs_t *m) {
  m->step = INT64_C(0x0123456789abcdef);
  m->t = 12.345678901234567;
  m->n = HILKIT_OUTPUTS_T_MAX_VALUES;
  for (int i = 0; i < HILKIT_OUTPUTS_T_MAX_VALUES; i++)
    m->value[i] = lcm_fill_value(i);
}

static inline void lcm_fill_command(hilkit_command_t *m) {
  m->step = -INT64_C(0x7edcba9876543210);
  m->n = HILKIT_COMMAND_T_MAX_VALUES;
  for (int i = 0; i < HILKIT_COMMAND_T_MAX_VALUES; i++)
    m->value[i] = lcm_fill_value(HILKIT_COMMAND_T_MAX_VALUES - 1 - i);
}

static inline void lcm_fill_status(hilkit_status_t *m) {
  m->step = 1;
  m->t = 1e-4;
  m->periods = 2;
  m->tet_min_ns = 3;
  m->tet_mean_ns = 4;
  m->tet_max_ns = INT64_MAX;
  m->tet_p99_ns = 6;
  m->overruns = 7;
  m->skipped = 8;
  m->wd_misses = 9;
  m->cmd_ok = 10;
  m->cmd_stale = 11;
  m->rx_dropped = 12;
  m->rx_malformed = 13;
  m->rx_out_of_range = 14;
  m->saturations = INT64_MIN;
  m->stale_mask = INT32_MIN; /* bit 31: input 31 stale */
  m->fault = -3;
}

/** name must outlive m (the generated types hold char pointers). */
static inline void lcm_fill_param_request(hilkit_param_request_t *m, char *name) {
  m->request_id = 42;
  m->name = name;
  m->value = lcm_fill_value(3);
}

static inline void lcm_fill_param_ack(hilkit_param_ack_t *m, char *message) {
  m->request_id = 42;
  m->status = HILKIT_PARAM_ACK_T_OUT_OF_RANGE;
  m->applied_step = -1;
  m->message = message;
}

/** names[i] / units[i]: HILKIT_CHANNEL_DESC_T_MAX_SIGNALS strings each, all signals used. */
static inline void lcm_fill_channel_desc(hilkit_channel_desc_t *m, char *plant, char **names,
                                         char **units) {
  m->plant = plant;
  m->h = 1e-4;
  m->period = 1e-3;
  m->n_out = HILKIT_CHANNEL_DESC_T_MAX_SIGNALS;
  m->n_in = HILKIT_CHANNEL_DESC_T_MAX_SIGNALS;
  for (int i = 0; i < HILKIT_CHANNEL_DESC_T_MAX_SIGNALS; i++) {
    m->out_name[i] = names[i];
    m->out_unit[i] = units[i];
    m->in_name[i] = names[HILKIT_CHANNEL_DESC_T_MAX_SIGNALS - 1 - i];
    m->in_unit[i] = units[HILKIT_CHANNEL_DESC_T_MAX_SIGNALS - 1 - i];
    m->in_safe[i] = lcm_fill_value(i);
  }
  m->in_timeout = 0.25;
}

#endif
