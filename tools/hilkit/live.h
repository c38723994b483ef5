/* live.h - `hilkit run PLANT` paced by the real-time executive, with the LCM port and a log. */
#ifndef HK_LIVE_H
#define HK_LIVE_H

#include <stdio.h>

#include "hk_plant.h"
#include "hk_system.h"

/** True when this build has the LCM port and the runner (host and aarch64-linux builds). */
int hk_live_available(void);

/** Whether argument a names an option of the live run (it then takes one value). */
int hk_live_is_option(const char *a);

/** The default channel prefix of a plant: "HK_" + its name in capitals + "_". */
void hk_live_prefix(const char *plant, char *out, size_t cap);

/** Print the live run's options. */
void hk_live_usage(FILE *f);

/** Run plant p (set up on s with its parameter overrides applied) for t_end seconds with the
 *  live options argv[0..argc-1] (pairs "--opt value"); method names the integration method.
 *  Returns the process exit code (0 ok, 1 run failed, 2 bad option), printing the summary. */
int hk_live_run(const hk_plant *p, hk_system *s, const char *method, double t_end, int argc,
                char **argv);

#endif
