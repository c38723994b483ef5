/* replay_info.c - hilkit replay info (placeholder until its implementation lands). */
#include "replay.h"
int hk_replay_info(int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay info: not built yet\n"); return 2; }
