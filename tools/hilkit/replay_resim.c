/* replay_resim.c - hilkit replay resim and diff (placeholder until its implementation lands). */
#include "replay.h"
int hk_replay_resim(int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay resim: not built yet\n"); return 2; }
int hk_replay_diff(int argc, char **argv) { (void)argc, (void)argv; fprintf(stderr, "hilkit replay diff: not built yet\n"); return 2; }
