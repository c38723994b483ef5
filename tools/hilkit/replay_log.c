/* replay_log.c - the streaming log reader (placeholder until its implementation lands). */
#include "replay.h"
#include <string.h>
int hk_rlog_open(hk_rlog *r, const char *path, char *err, size_t errlen) { (void)r; snprintf(err, errlen, "%s: reader not built yet", path); return -1; }
int hk_rlog_next(hk_rlog *r, hk_rlog_ev *ev) { (void)r, (void)ev; return 0; }
int hk_rlog_seek(hk_rlog *r, uint64_t offset) { (void)r, (void)offset; return -1; }
void hk_rlog_close(hk_rlog *r) { (void)r; }
