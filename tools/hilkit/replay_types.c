/* replay_types.c - the type registry (placeholder until its implementation lands). */
#include "replay_types.h"
hk_rtype_id hk_rtype_find(const uint8_t *data, uint32_t len) { (void)data, (void)len; return HK_RT_UNKNOWN; }
