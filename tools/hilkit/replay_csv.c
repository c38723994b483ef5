/* replay_csv.c - hilkit replay csv (placeholder until its implementation lands). */
#include "replay.h"
int hk_replay_csv(int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay csv: not built yet\n"); return 2; }
