/* test_p_lcmlog.c - the LCM event-log writer (ports/lcm/hk_lcm_log.h), every file read back
 * with liblcm 1.3.1's own reader (lcm_eventlog_read_next_event), the independent oracle.
 * - round trip: a producer thread puts 5000 events of five channels (1..63 bytes) and 0..4 KiB
 *   derived from their index; every event comes back with its number, timestamp, channel and
 *   bytes, and nothing else; put == written, no drops; the writer's throughput is printed;
 * - drops: 60 KiB events in a tight loop, once to a file and once to a FIFO nobody reads yet
 *   (so the writer is stalled and the ring must overflow): put + dropped == attempts,
 *   written == put, and the file holds exactly the queued events, in order, numbered 0, 1, ...;
 * - SIGKILL: a forked child puts paced events until it is killed after 200 ms; the file holds
 *   events 0..n-1 intact (n > 0) and the reader ends cleanly;
 * - a torn tail: a log cut at every byte offset gives exactly its whole events and then the
 *   end, so an event torn by a kill inside write(2) is never reported as an event;
 * - close while the producer is still putting: every event put is written, later ones dropped;
 * - write errors (/dev/full): counted, their events counted lost, put == written + lost; a
 *   batch written in part (a file size limit) is cut back, so the file ends on a whole event;
 * - refusals: unopenable path (named with strerror), double open, bad channel or data, put on
 *   a log never opened, close idempotent, reopen truncating.
 * Builds: double (the writer has no scalar code). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "hk_test.h"

#include "lcmlog_common.h"


static hk_lcm_log LG;
static unsigned char BUF[16]; /* never read: the put is refused first */

/* read path with liblcm: event j must be index ids[j] (j when ids is NULL) of the generator
 * with sizes up to maxlen; returns the count read; *clean: the reader consumed the whole file */
static uint64_t read_check(const char *path, const uint64_t *ids, uint64_t n_max, uint32_t maxlen,
                           int *clean) {
  lcm_eventlog_t *l = lcm_eventlog_create(path, "r");
  assert_non_null(l);
  uint64_t j = 0;
  lcm_eventlog_event_t *e;
  while ((e = lcm_eventlog_read_next_event(l)) != NULL) {
    if (j >= n_max) {
      print_error("%s: event %llu beyond the %llu expected\n", path, (unsigned long long)j,
                  (unsigned long long)n_max);
      fail();
    }
    uint64_t i = ids ? ids[j] : j;
    if (e->eventnum != (int64_t)j || e->timestamp != ev_ts(i)) {
      print_error("%s: event %llu: number %lld timestamp %lld\n", path, (unsigned long long)j,
                  (long long)e->eventnum, (long long)e->timestamp);
      fail();
    }
    int bad = ev_check(e, i, ev_len(i, maxlen));
    if (bad) {
      print_error("%s: event %llu (index %llu): bad %s\n", path, (unsigned long long)j,
                  (unsigned long long)i, bad == 1 ? "channel" : bad == 2 ? "length" : "bytes");
      fail();
    }
    lcm_eventlog_free_event(e);
    j++;
  }
  if (clean) *clean = feof(l->f) && ftello(l->f) == file_size(path);
  lcm_eventlog_destroy(l);
  return j;
}

/* ---- round trip ---- */

#define RT_N 5000u
#define RT_MAX 4096u

static void *rt_producer(void *arg) {
  (void)arg;
  for (uint64_t i = 0; i < RT_N; i++) {
    /* never more than 400 events (< 2 MiB) queued: no drop is allowed here */
    while (hk_lcm_log_get_counts(&LG).put - hk_lcm_log_get_counts(&LG).written >= 400)
      sleep_us(200);
    if (!EV_PUT(&LG, i, RT_MAX)) return (void *)1;
  }
  return NULL;
}

static void test_round_trip(void **state) {
  (void)state;
  char path[256];
  tmp_path(path, sizeof path, "rt.lcmlog");
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  double t0 = now_s();
  pthread_t th;
  assert_int_equal(pthread_create(&th, NULL, rt_producer, NULL), 0);
  void *r;
  pthread_join(th, &r);
  assert_null(r);
  hk_lcm_log_close(&LG);
  double t1 = now_s();
  hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
  assert_int_equal(c.put, RT_N);
  assert_int_equal(c.dropped, 0);
  assert_int_equal(c.written, RT_N);
  assert_int_equal(c.write_errors, 0);
  assert_int_equal(c.lost, 0);
  uint64_t want = 0;
  for (uint64_t i = 0; i < RT_N; i++)
    want += HK_LCM_LOG_EVENT_HDR + strlen(ev_chan(i)) + ev_len(i, RT_MAX);
  assert_int_equal(c.bytes, want);
  assert_int_equal(file_size(path), (long)want);
  int clean = 0;
  assert_int_equal(read_check(path, NULL, RT_N, RT_MAX, &clean), RT_N);
  assert_true(clean);
  printf("round trip: %u events, %.2f MB in %.3f s with a paced producer\n", RT_N,
         (double)c.bytes / 1e6, t1 - t0);

  /* the writer flat out: 100 MB of 4000-byte events, the producer waiting 100 us whenever
   * the ring is full (those refusals are counted as drops, so put + dropped == attempts) */
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  uint64_t attempts = 0, n = 0;
  double q0 = now_s();
  while (n < 25000u) {
    attempts++;
    if (hk_lcm_log_put(&LG, "THROUGHPUT", ev_ts(n), ev_data(n), 4000u))
      n++;
    else
      sleep_us(100);
  }
  hk_lcm_log_close(&LG);
  double q1 = now_s();
  c = hk_lcm_log_get_counts(&LG);
  assert_int_equal(c.put, n);
  assert_int_equal(c.written, n);
  assert_int_equal(c.put + c.dropped, attempts);
  assert_int_equal(file_size(path), (long)c.bytes);
  printf("writer throughput: %llu events, %.1f MB in %.3f s: %.0f MB/s (ring full %llu times)\n",
         (unsigned long long)n, (double)c.bytes / 1e6, q1 - q0, (double)c.bytes / 1e6 / (q1 - q0),
         (unsigned long long)c.dropped);
  unlink(path);
}

/* ---- drops ---- */

#define DR_LEN (60u * 1024u)
#define DR_N 2000u
static uint64_t DR_IDS[DR_N];

struct copier {
  int rfd;
  FILE *out;
};

static void *copy_fifo(void *arg) {
  struct copier *cp = arg;
  static unsigned char b[65536];
  for (;;) {
    ssize_t r = read(cp->rfd, b, sizeof b);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    fwrite(b, 1, (size_t)r, cp->out);
  }
  return NULL;
}

static void drops(int fifo) {
  char path[256], out[256];
  tmp_path(path, sizeof path, fifo ? "drops.fifo" : "drops.lcmlog");
  tmp_path(out, sizeof out, "drops_fifo.lcmlog");
  int rfd = -1;
  if (fifo) {
    unlink(path);
    assert_int_equal(mkfifo(path, 0600), 0);
    /* a reader end that reads nothing yet: the writer blocks once the pipe is full */
    rfd = open(path, O_RDONLY | O_NONBLOCK);
    assert_true(rfd >= 0);
  }
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  uint64_t q = 0;
  for (uint64_t i = 0; i < DR_N; i++) {
    if (EV_PUT(&LG, i, DR_LEN)) DR_IDS[q++] = i;
  }
  hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
  assert_int_equal(c.put, q);
  assert_int_equal(c.put + c.dropped, DR_N);
  pthread_t th;
  struct copier cp = {rfd, NULL};
  if (fifo) {
    cp.out = fopen(out, "wb");
    assert_non_null(cp.out);
    int fl = fcntl(rfd, F_GETFL);
    assert_int_equal(fcntl(rfd, F_SETFL, fl & ~O_NONBLOCK), 0);
    assert_int_equal(pthread_create(&th, NULL, copy_fifo, &cp), 0);
  }
  hk_lcm_log_close(&LG);
  if (fifo) {
    pthread_join(th, NULL);
    fclose(cp.out);
    close(rfd);
    unlink(path);
  }
  c = hk_lcm_log_get_counts(&LG);
  printf("drops (%s): %u attempts of up to %u B: %llu queued, %llu dropped, %llu written\n",
         fifo ? "stalled writer" : "file", DR_N, DR_LEN, (unsigned long long)c.put,
         (unsigned long long)c.dropped, (unsigned long long)c.written);
  assert_int_equal(c.put + c.dropped, DR_N);
  assert_int_equal(c.written, c.put);
  assert_int_equal(c.lost, 0);
  /* a stalled writer takes at most a ring's worth plus what it staged before it blocked */
  if (fifo) assert_true(c.dropped > 0);
  const char *log = fifo ? out : path;
  assert_int_equal(file_size(log), (long)c.bytes);
  int clean = 0;
  assert_int_equal(read_check(log, DR_IDS, q, DR_LEN, &clean), q);
  assert_true(clean);
  unlink(log);
}

static void test_drops_file(void **state) {
  (void)state;
  drops(0);
}

static void test_drops_stalled_writer(void **state) {
  (void)state;
  drops(1);
}

/* ---- SIGKILL ---- */

/* a fresh file name, and a forked child (0 in the child, which must _exit) */
static pid_t fork_with(char *path, size_t cap, const char *name) {
  tmp_path(path, cap, name);
  unlink(path);
  fflush(NULL);
  pid_t pid = fork();
  assert_true(pid >= 0);
  return pid;
}

#define KILL_MAX 2048u

static void test_sigkill(void **state) {
  (void)state;
  char path[256];
  pid_t pid = fork_with(path, sizeof path, "kill.lcmlog");
  if (pid == 0) {
    /* the child: puts for 30 s unless killed; never returns into CMocka */
    if (hk_lcm_log_open(&LG, path) != HK_OK) _exit(2);
    double t0 = now_s();
    for (uint64_t i = 0; now_s() - t0 < 30.0; i++) {
      if (!EV_PUT(&LG, i, KILL_MAX)) _exit(3);
      sleep_us(300);
    }
    _exit(4);
  }
  sleep_us(200000);
  assert_int_equal(kill(pid, SIGKILL), 0);
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  if (!WIFSIGNALED(status) || WTERMSIG(status) != SIGKILL) {
    print_error("child did not die of SIGKILL (status 0x%x)\n", status);
    fail();
  }
  int clean = 0;
  uint64_t n = read_check(path, NULL, UINT64_MAX, KILL_MAX, &clean);
  assert_true(n > 0);
  assert_true(clean);
  long whole = 0;
  for (uint64_t i = 0; i < n; i++)
    whole += (long)(HK_LCM_LOG_EVENT_HDR + strlen(ev_chan(i)) + ev_len(i, KILL_MAX));
  printf("SIGKILL after 200 ms: %llu events intact (%ld B), %ld B of a torn tail\n",
         (unsigned long long)n, whole, file_size(path) - whole);
  unlink(path);
}

/* ---- a torn tail ---- */

#define TORN_N 4u
#define TORN_MAX 300u

static void test_torn_tail(void **state) {
  (void)state;
  char path[256], cut[256];
  tmp_path(path, sizeof path, "torn.lcmlog");
  tmp_path(cut, sizeof cut, "torn_cut.lcmlog");
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  long ends[TORN_N];
  long end = 0;
  for (uint64_t i = 0; i < TORN_N; i++) {
    uint32_t len = i == 0 ? 0u : (uint32_t)(100u * i);
    assert_true(len <= TORN_MAX);
    assert_int_equal(hk_lcm_log_put(&LG, ev_chan(i), ev_ts(i), ev_data(i), len), 1);
    end += (long)(HK_LCM_LOG_EVENT_HDR + strlen(ev_chan(i)) + len);
    ends[i] = end;
  }
  hk_lcm_log_close(&LG);
  assert_int_equal(file_size(path), end);
  static unsigned char whole[4096];
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  assert_int_equal(fread(whole, 1, (size_t)end, f), (size_t)end);
  fclose(f);
  for (long c = 0; c <= end; c++) {
    f = fopen(cut, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(whole, 1, (size_t)c, f), (size_t)c);
    fclose(f);
    uint64_t expect = 0;
    while (expect < TORN_N && ends[expect] <= c) expect++;
    lcm_eventlog_t *l = lcm_eventlog_create(cut, "r");
    assert_non_null(l);
    uint64_t j = 0;
    lcm_eventlog_event_t *e;
    while ((e = lcm_eventlog_read_next_event(l)) != NULL) {
      uint32_t len = j == 0 ? 0u : (uint32_t)(100u * j);
      if (j >= expect || e->eventnum != (int64_t)j || ev_check(e, j, len)) {
        print_error("cut at %ld of %ld: event %llu read (%lld, %d B), %llu whole events\n", c,
                    end, (unsigned long long)j, (long long)e->eventnum, e->datalen,
                    (unsigned long long)expect);
        fail();
      }
      lcm_eventlog_free_event(e);
      j++;
    }
    lcm_eventlog_destroy(l);
    assert_int_equal(j, expect);
  }
  printf("torn tail: %ld cuts of a %u-event log, each read as its whole events only\n", end + 1,
         TORN_N);
  unlink(cut);
  unlink(path);
}

/* ---- close while putting ---- */

static _Atomic int CP_RUN;
static _Atomic uint64_t CP_OK;
static _Atomic int CP_BAD;

static void *cp_producer(void *arg) {
  (void)arg;
  for (uint64_t i = 0; atomic_load(&CP_RUN); i++) {
    if (EV_PUT(&LG, i, 512u)) {
      /* queued ones are a prefix: once close stops accepting, nothing more is queued */
      if (atomic_load(&CP_OK) != i) atomic_store(&CP_BAD, 1);
      atomic_store(&CP_OK, i + 1);
    }
    if (i % 64u == 0) sleep_us(50);
  }
  return NULL;
}

static void test_close_while_putting(void **state) {
  (void)state;
  char path[256];
  tmp_path(path, sizeof path, "cp.lcmlog");
  for (int round = 0; round < 5; round++) {
    assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
    atomic_store(&CP_RUN, 1);
    atomic_store(&CP_OK, 0);
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, cp_producer, NULL), 0);
    /* close once the producer is under way (at least 100 * (round + 1) queued) */
    double t0 = now_s();
    while (atomic_load(&CP_OK) < 100u * (uint64_t)(round + 1) && now_s() - t0 < 30.0)
      sleep_us(1000);
    hk_lcm_log_close(&LG);
    sleep_us(2000);
    atomic_store(&CP_RUN, 0);
    pthread_join(th, NULL);
    hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
    uint64_t ok = atomic_load(&CP_OK);
    assert_int_equal(atomic_load(&CP_BAD), 0);
    assert_true(ok >= 100u * (uint64_t)(round + 1));
    assert_int_equal(c.put, ok);
    assert_int_equal(c.written, ok);
    int clean = 0;
    assert_int_equal(read_check(path, NULL, ok, 512u, &clean), ok);
    assert_true(clean);
    if (round == 0)
      printf("close while putting: %llu events written, %llu dropped after close\n",
             (unsigned long long)ok, (unsigned long long)c.dropped);
  }
  unlink(path);
}

/* ---- refusals ---- */

static hk_lcm_log NEVER; /* never opened */

static void test_refusals(void **state) {
  (void)state;
  assert_int_equal(hk_lcm_log_put(&NEVER, "A", 0, "x", 1), 0);
  assert_int_equal(hk_lcm_log_get_counts(&NEVER).dropped, 1);
  hk_lcm_log_close(&NEVER);
  hk_lcm_log_close(&NEVER);
  assert_int_equal(hk_lcm_log_put(NULL, "A", 0, "x", 1), 0);

  assert_int_equal(hk_lcm_log_open(&LG, "/nonexistent-dir/x.lcmlog"), HK_EINVAL);
  assert_non_null(strstr(LG.msg.text, "/nonexistent-dir/x.lcmlog"));
  assert_non_null(strstr(LG.msg.text, strerror(ENOENT)));
  printf("refusal: %s\n", LG.msg.text);
  assert_int_equal(hk_lcm_log_open(&LG, ""), HK_EINVAL);
  assert_int_equal(hk_lcm_log_open(&LG, NULL), HK_EINVAL);
  hk_lcm_log_close(&LG); /* refused opens leave it closed */

  char path[256];
  tmp_path(path, sizeof path, "ref.lcmlog");
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_ESTATE);
  printf("refusal: %s\n", LG.msg.text);
  static char c64[HK_LCM_LOG_CHAN_MAX + 2];
  memset(c64, 'c', HK_LCM_LOG_CHAN_MAX + 1);
  assert_int_equal(hk_lcm_log_put(&LG, c64, 0, "x", 1), 0);             /* 64 bytes */
  assert_int_equal(hk_lcm_log_put(&LG, "", 0, "x", 1), 0);              /* empty */
  assert_int_equal(hk_lcm_log_put(&LG, NULL, 0, "x", 1), 0);            /* none */
  assert_int_equal(hk_lcm_log_put(&LG, "A", 0, NULL, 5), 0);            /* no data */
  assert_int_equal(hk_lcm_log_put(&LG, "A", 0, BUF, HK_LCM_LOG_DATA_MAX + 1u), 0);
  c64[HK_LCM_LOG_CHAN_MAX] = 0;
  assert_int_equal(hk_lcm_log_put(&LG, c64, -5, NULL, 0), 1);           /* 63 bytes, no data */
  assert_int_equal(hk_lcm_log_put(&LG, "A", INT64_MAX, "xyz", 3), 1);
  hk_lcm_log_close(&LG);
  hk_lcm_log_close(&LG);
  hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
  assert_int_equal(c.put, 2);
  assert_int_equal(c.dropped, 5);
  assert_int_equal(c.written, 2);
  assert_int_equal(hk_lcm_log_put(&LG, "A", 0, "x", 1), 0); /* closed */

  lcm_eventlog_t *l = lcm_eventlog_create(path, "r");
  assert_non_null(l);
  lcm_eventlog_event_t *e = lcm_eventlog_read_next_event(l);
  assert_non_null(e);
  assert_int_equal(e->eventnum, 0);
  assert_int_equal(e->timestamp, -5);
  assert_int_equal(e->channellen, HK_LCM_LOG_CHAN_MAX);
  assert_int_equal(e->datalen, 0);
  lcm_eventlog_free_event(e);
  e = lcm_eventlog_read_next_event(l);
  assert_non_null(e);
  assert_int_equal(e->eventnum, 1);
  assert_true(e->timestamp == INT64_MAX);
  assert_int_equal(e->datalen, 3);
  assert_memory_equal(e->data, "xyz", 3);
  lcm_eventlog_free_event(e);
  assert_null(lcm_eventlog_read_next_event(l));
  lcm_eventlog_destroy(l);

  /* reopening truncates and restarts the counters and the numbers */
  assert_int_equal(hk_lcm_log_open(&LG, path), HK_OK);
  assert_int_equal(hk_lcm_log_get_counts(&LG).put, 0);
  assert_int_equal(EV_PUT(&LG, 0, 10), 1);
  hk_lcm_log_close(&LG);
  int clean = 0;
  assert_int_equal(read_check(path, NULL, 1, 10, &clean), 1);
  assert_true(clean);
  unlink(path);
}

/* ---- write errors ---- */

static void test_write_errors(void **state) {
  (void)state;
  /* /dev/full: every write(2) fails with ENOSPC */
  if (access("/dev/full", W_OK) != 0) skip();
  assert_int_equal(hk_lcm_log_open(&LG, "/dev/full"), HK_OK);
  for (uint64_t i = 0; i < 50; i++) {
    assert_int_equal(EV_PUT(&LG, i, 1000u), 1);
    if (i % 10u == 9u) sleep_us(5000);
  }
  hk_lcm_log_close(&LG);
  hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
  printf("write errors: %llu put, %llu written, %llu lost in %llu failed writes\n",
         (unsigned long long)c.put, (unsigned long long)c.written, (unsigned long long)c.lost,
         (unsigned long long)c.write_errors);
  assert_int_equal(c.put, 50);
  assert_int_equal(c.written, 0);
  assert_int_equal(c.bytes, 0);
  assert_int_equal(c.lost, 50);
  assert_true(c.write_errors >= 1 && c.write_errors <= 50);
}

/* a file size limit: the batch that crosses it is written in part (then EFBIG); the writer cuts
 * the file back to its last whole batch, so the file ends on a whole event */
#define FS_LIMIT 20000

static void test_partial_write_cut_back(void **state) {
  (void)state;
  char path[256];
  pid_t pid = fork_with(path, sizeof path, "fsize.lcmlog");
  if (pid == 0) {
    /* the child: the limit is per process; the writer blocks SIGXFSZ, so write(2) returns */
    struct rlimit rl = {FS_LIMIT, FS_LIMIT};
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0) _exit(2);
    if (hk_lcm_log_open(&LG, path) != HK_OK) _exit(3);
    for (uint64_t i = 0; i < 200; i++) {
      if (!EV_PUT(&LG, i, 1500u)) _exit(4);
      if (i % 4u == 3u) sleep_us(3000); /* batches of a few events */
    }
    hk_lcm_log_close(&LG);
    hk_lcm_log_counts c = hk_lcm_log_get_counts(&LG);
    printf("partial write: %llu put, %llu written (%llu B), %llu lost in %llu failed writes\n",
           (unsigned long long)c.put, (unsigned long long)c.written,
           (unsigned long long)c.bytes, (unsigned long long)c.lost,
           (unsigned long long)c.write_errors);
    fflush(stdout);
    _exit(c.put == 200 && c.written + c.lost == c.put && c.written > 0 && c.write_errors > 0
              ? 0 : 5);
  }
  int status = 0;
  assert_int_equal(waitpid(pid, &status, 0), pid);
  assert_true(WIFEXITED(status));
  assert_int_equal(WEXITSTATUS(status), 0);
  long size = file_size(path);
  assert_true(size > 0 && size <= FS_LIMIT);
  /* lost events take no number: the file's events are numbered 0, 1, ... and are a
   * subsequence of those put, each identified by its timestamp */
  lcm_eventlog_t *l = lcm_eventlog_create(path, "r");
  assert_non_null(l);
  uint64_t n = 0, next = 0;
  long whole = 0;
  lcm_eventlog_event_t *e;
  while ((e = lcm_eventlog_read_next_event(l)) != NULL) {
    uint64_t i = (uint64_t)((e->timestamp - EV_TS0) / 1000);
    int ok = e->eventnum == (int64_t)n && i >= next && i < 200 && e->timestamp == ev_ts(i) &&
             ev_check(e, i, ev_len(i, 1500u)) == 0;
    whole += (long)HK_LCM_LOG_EVENT_HDR + e->channellen + e->datalen;
    lcm_eventlog_free_event(e);
    if (!ok) {
      print_error("event %llu (number %lld, index %llu) is not what was put\n",
                  (unsigned long long)n, (long long)e->eventnum, (unsigned long long)i);
      lcm_eventlog_destroy(l);
      fail();
    }
    next = i + 1;
    n++;
  }
  int clean = feof(l->f) && ftello(l->f) == size;
  lcm_eventlog_destroy(l);
  assert_true(clean);
  printf("partial write: the file holds %llu whole events, %ld B of %ld B (limit %d B)\n",
         (unsigned long long)n, whole, size, FS_LIMIT);
  assert_int_equal(size, whole);
  unlink(path);
}

int main(void) {
  ev_init();
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_round_trip),
      cmocka_unit_test(test_drops_file),
      cmocka_unit_test(test_drops_stalled_writer),
      cmocka_unit_test(test_sigkill),
      cmocka_unit_test(test_torn_tail),
      cmocka_unit_test(test_close_while_putting),
      cmocka_unit_test(test_refusals),
      cmocka_unit_test(test_write_errors),
      cmocka_unit_test(test_partial_write_cut_back),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
