/* p_replay_log_count.c LOG - count a log's events per channel with liblcm's own reader
 * (lcm/eventlog.h, lcm_eventlog_read_next_event), the independent reference of
 * p_replay_log.py: prints "events N" and "channel NAME N" per channel in order of first sight. */
#include <lcm/eventlog.h>
#include <stdio.h>
#include <string.h>

#define MAXCH 64

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: p_replay_log_count LOG\n");
    return 2;
  }
  lcm_eventlog_t *lg = lcm_eventlog_create(argv[1], "r");
  if (!lg) {
    fprintf(stderr, "p_replay_log_count: cannot open %s\n", argv[1]);
    return 1;
  }
  static char name[MAXCH][1000];
  static long count[MAXCH];
  int n = 0;
  long events = 0;
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(lg)) != NULL) {
    events++;
    int i = 0;
    while (i < n && strcmp(name[i], ev->channel)) i++;
    if (i == n && n < MAXCH) snprintf(name[n++], sizeof name[0], "%s", ev->channel);
    if (i < n) count[i]++;
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(lg);
  printf("events %ld\n", events);
  for (int i = 0; i < n; i++) printf("channel %s %ld\n", name[i], count[i]);
  return 0;
}
