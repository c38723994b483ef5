/* replay_py.c - hilkit replay plot/report/mcap (placeholder until its implementation lands). */
#include "replay.h"
int hk_replay_py(const char *cmd, int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay %s: not built yet\n", cmd); return 2; }
