/* layouts_build.h - for cantable_xcheck: tests/p_cansig/cansig_xcheck.c compiled against a table
 * loaded at run time (hk_can_table_load of $HK_CAN_TABLE) instead of the header hk_dbc2c.py
 * writes, so cansig_xcheck.py compares the loaded layouts with cantools as it does the compiled
 * ones. The two names cansig_xcheck.c uses become calls. */
#ifndef HK_CANTABLE_LAYOUTS_BUILD_H
#define HK_CANTABLE_LAYOUTS_BUILD_H

#include "hk_can_table.h"

/** Messages of the table named by $HK_CAN_TABLE (loaded on the first call; exits on a refusal). */
int hk_cantable_nmsg(void);

/** Their layouts, in the table's order. */
const hk_can_msg *const *hk_cantable_msgs(void);

#define HK_LAYOUTS_NMSG hk_cantable_nmsg()
#define hk_layouts_msgs (hk_cantable_msgs())

#endif
