/* cantable_shim.c - the table behind layouts_build.h (cantable_xcheck). */
#include <stdio.h>
#include <stdlib.h>

#include "layouts_build.h"

static hk_can_table tbl;
static const hk_can_msg *msgs[HK_CAN_TABLE_MAX_FRAMES];
static int loaded;

static void load(void) {
  if (loaded) return;
  const char *path = getenv("HK_CAN_TABLE");
  hk_msg msg = {{0}};
  if (!path || hk_can_table_load(&tbl, path, &msg) != HK_OK) {
    fprintf(stderr, "cantable_xcheck: %s\n", path ? msg.text : "set HK_CAN_TABLE to a table file");
    exit(2);
  }
  for (int f = 0; f < tbl.nframe; f++) msgs[f] = tbl.frame[f].msg;
  loaded = 1;
  fprintf(stderr, "cantable_xcheck: %s: %d frames, %d signals loaded\n", path, tbl.nframe, tbl.nsig);
}

int hk_cantable_nmsg(void) {
  load();
  return tbl.nframe;
}

const hk_can_msg *const *hk_cantable_msgs(void) {
  load();
  return msgs;
}
