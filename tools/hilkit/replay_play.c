/* replay_play.c - hilkit replay play (placeholder until its implementation lands). */
#include "replay.h"
int hk_replay_play(int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay play: not built yet\n"); return 2; }
