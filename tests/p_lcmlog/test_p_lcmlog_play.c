/* test_p_lcmlog_play.c - a log written by hk_lcm_log replayed by LCM's own lcm-logplayer
 * (Debian liblcm-bin 1.3.1) onto a UDP multicast bus, where a liblcm subscriber in this process
 * receives every event with its channel and bytes, in order.
 *
 * Run through tests/support/hk_netns.sh: a network namespace of its own with multicast on lo,
 * so no other test hears this bus (and the multicast port is this test's own anyway).
 * lcm-logplayer publishes each event at its logged time offset (times -s) and exits 0 at the
 * end of the file; the subscriber waits at most WAIT_S for the events after it has exited.
 * Builds: double. */
#define _POSIX_C_SOURCE 200809L
#include <lcm/lcm.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include "hk_test.h"

#include "lcmlog_common.h"

#define URL "udpm://239.255.76.67:7701?ttl=0"
/* the subscriber's: a kernel receive buffer for the whole replay (capped at net.core.rmem_max),
 * so a subscriber descheduled on a loaded machine loses nothing */
#define SUB_URL URL "&recv_buf_size=4194304"
#define N 400u
#define MAXLEN 4096u
#define WAIT_S 5.0

extern char **environ;

static hk_lcm_log LG;

static uint64_t got, bad, self_tests;

static void on_event(const lcm_recv_buf_t *rbuf, const char *channel, void *user) {
  (void)user;
  /* liblcm's udpm start-up self test, ours and lcm-logplayer's */
  if (strcmp(channel, "LCM_SELF_TEST") == 0) {
    self_tests++;
    return;
  }
  lcm_eventlog_event_t e;
  memset(&e, 0, sizeof e);
  e.channel = (char *)channel;
  e.channellen = (int32_t)strlen(channel);
  e.data = rbuf->data;
  e.datalen = (int32_t)rbuf->data_size;
  if (got >= N || ev_check(&e, got, ev_len(got, MAXLEN))) {
    if (bad < 5)
      print_message("event %llu received: channel %s, %d B: not event %llu as logged\n",
                    (unsigned long long)got, channel, e.datalen, (unsigned long long)got);
    bad++;
  }
  got++;
}

static void test_logplayer_replays_every_event(void **state) {
  (void)state;
  const char *ns = getenv("HK_NETNS");
  printf("network namespace: %s\n", ns ? ns : "(not run through hk_netns.sh)");
  char path[256];
  tmp_path(path, sizeof path, "play.lcmlog");
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  for (uint64_t i = 0; i < N; i++) assert_int_equal(EV_PUT(&LG, i, MAXLEN), 1);
  hk_lcm_log_close(&LG);
  assert_int_equal(hk_lcm_log_get_counts(&LG).written, N);

  lcm_t *lcm = lcm_create(SUB_URL);
  if (!lcm) {
    print_error("lcm_create(%s) failed: no multicast route (run through hk_netns.sh)\n", SUB_URL);
    fail();
  }
  assert_non_null(lcm_subscribe(lcm, ".*", on_event, NULL));

  /* events are 1 ms apart in the log: 0.4 s of replay at -s 1 */
  char *argv[] = {(char *)HK_LCM_LOGPLAYER, "-s", "1", "-l", URL, path, NULL};
  pid_t pid;
  assert_int_equal(posix_spawn(&pid, HK_LCM_LOGPLAYER, NULL, NULL, argv, environ), 0);
  double t0 = now_s(), t_exit = -1.0;
  int status = 0;
  while (got < N) {
    lcm_handle_timeout(lcm, 50);
    if (t_exit < 0.0 && waitpid(pid, &status, WNOHANG) == pid) t_exit = now_s();
    if (t_exit >= 0.0 && now_s() - t_exit > WAIT_S) break;
    if (now_s() - t0 > 60.0) break; /* the player hangs: give up */
  }
  if (t_exit < 0.0) {
    /* every event arrived before the player was seen to exit */
    double w0 = now_s();
    while (waitpid(pid, &status, WNOHANG) != pid && now_s() - w0 < WAIT_S) sleep_us(10000);
    if (now_s() - w0 >= WAIT_S) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      print_error("lcm-logplayer did not exit at the end of the log\n");
      fail();
    }
  }
  double t1 = now_s();
  lcm_destroy(lcm);
  printf("lcm-logplayer: exit status %d; %llu of %u events received intact in %.2f s "
         "(%llu bad, %llu LCM_SELF_TEST ignored)\n",
         WIFEXITED(status) ? WEXITSTATUS(status) : -1, (unsigned long long)(got - bad), N,
         t1 - t0, (unsigned long long)bad, (unsigned long long)self_tests);
  assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  assert_int_equal(bad, 0);
  assert_int_equal(got, N);
  unlink(path);
}

int main(void) {
  ev_init();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_logplayer_replays_every_event),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
