/* replay.c - `hilkit replay`: the subcommands' dispatcher and usage. */
#include "replay.h"

#include <string.h>

static void usage(FILE *f) {
  fprintf(f,
          "usage: hilkit replay COMMAND LOG ... (LOG: an LCM event log of hilkit run --log, or a\n"
          "       candump log of --can-record; both streamed, damaged records skipped and counted)\n"
          "  info LOG              channels, message types, counts, rates, gaps, timestamp jitter,\n"
          "                        the plant's status over the run and its starting parameters\n"
          "  csv LOG               one CSV per channel, fields flattened to dotted names\n"
          "  mcap LOG              an MCAP file (Foxglove)\n"
          "  plot LOG SIGNAL...    PNG and SVG plots of signals\n"
          "  report LOG            one self-contained HTML page with interactive plots\n"
          "  play LOG              re-publish onto LCM (and CAN) at a speed, with pause, step,\n"
          "                        seek, loop, channel filter and remapping\n"
          "  resim LOG             re-simulate the run and compare with the logged outputs\n"
          "  diff A B              compare two runs with per-signal tolerances\n"
          "hilkit replay COMMAND --help: the command's options\n");
}

int hk_replay_main(int argc, char **argv);
int hk_replay_main(int argc, char **argv) {
  if (argc < 1 || !strcmp(argv[0], "--help") || !strcmp(argv[0], "-h")) {
    usage(argc < 1 ? stderr : stdout);
    return argc < 1 ? 2 : 0;
  }
  const char *c = argv[0];
  if (!strcmp(c, "info")) return hk_replay_info(argc - 1, argv + 1);
  if (!strcmp(c, "csv")) return hk_replay_csv(argc - 1, argv + 1);
  if (!strcmp(c, "play")) return hk_replay_play(argc - 1, argv + 1);
  if (!strcmp(c, "resim")) return hk_replay_resim(argc - 1, argv + 1);
  if (!strcmp(c, "diff")) return hk_replay_diff(argc - 1, argv + 1);
  if (!strcmp(c, "plot") || !strcmp(c, "report") || !strcmp(c, "mcap")) return hk_replay_py(c, argc - 1, argv + 1);
  fprintf(stderr, "hilkit replay: unknown command %s\n", c);
  usage(stderr);
  return 2;
}
