/* hk_replay_lcmread LOG - the reference reader of the replay benchmark: liblcm's own
 * lcm_eventlog_read_next_event loop over a log (what lcm-logplayer does before publishing),
 * counting events and bytes; prints events, bytes, seconds, MB/s and the peak RSS. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/eventlog.h>
#include <stdio.h>
#include <sys/resource.h>
#include <time.h>

int main(int argc, char **argv) {
  if (argc != 2) {
    fprintf(stderr, "usage: hk_replay_lcmread LOG\n");
    return 2;
  }
  struct timespec a, b;
  clock_gettime(CLOCK_MONOTONIC, &a);
  lcm_eventlog_t *lg = lcm_eventlog_create(argv[1], "r");
  if (!lg) {
    fprintf(stderr, "hk_replay_lcmread: cannot open %s\n", argv[1]);
    return 1;
  }
  unsigned long long events = 0, bytes = 0, sum = 0;
  lcm_eventlog_event_t *ev;
  while ((ev = lcm_eventlog_read_next_event(lg)) != NULL) {
    events++;
    bytes += 28u + (unsigned long long)ev->channellen + (unsigned long long)ev->datalen;
    if (ev->datalen > 0) sum += ((const unsigned char *)ev->data)[ev->datalen - 1];
    lcm_eventlog_free_event(ev);
  }
  lcm_eventlog_destroy(lg);
  clock_gettime(CLOCK_MONOTONIC, &b);
  double s = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  printf("liblcm reader: %llu events, %llu bytes in %.3f s: %.1f MB/s, peak RSS %ld KiB (check %llu)\n", events, bytes,
         s, (double)bytes / s / 1e6, ru.ru_maxrss, sum);
  return 0;
}
