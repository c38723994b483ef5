/* hk_real.c - the process-wide numeric counters. */
#include "hk_real.h"

hk_num_diag hk_num_counters;

void hk_num_reset(void) {
  hk_num_counters.saturations = 0;
  hk_num_counters.div_by_zero = 0;
  hk_num_counters.domain = 0;
}
