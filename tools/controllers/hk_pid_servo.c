/* hk_pid_servo.c - an external position controller for the servo plant, in its own process
 * over liblcm: PID on the load angle theta_enc following a reference profile, answering every
 * outputs_t of `hilkit run servo --lcm` with one command_t (motor voltage u_a).
 *
 *   hk_pid_servo [--url URL] [--prefix P] [--kp KP] [--ki KI] [--kd KD] [--tf S] [--umax V]
 *                [--iband RAD] [--idead RAD] [--ref PROFILE] [--settle S] [--t S] [--idle S]
 *                [--drop-step N] [--quiet]
 *
 * PROFILE: step[:AMP[:T0]] (default step:1:0.1, a step to AMP rad at plant time T0) or
 * square[:AMP[:PERIOD[:T0]]] (0 before T0, then +AMP for half a period, -AMP for the other).
 *
 * The law, per outputs_t at plant time t (dt = t - t of the previous one answered):
 *   e = r(t) - y,  d = (tf d + (y - y_prev)) / (tf + dt)  (derivative on measurement through
 *   1/(tf s + 1), backward Euler), v = kp e + i - kd d,  u = clamp(v, -umax, umax),
 *   i += ki e dt only while idead < |e| < iband and unless u is clamped with e driving it
 *   further (conditional integration: anti-windup), i itself held within +-umax. The band
 *   keeps the integrator out of the large-signal move (no windup-driven overshoot that
 *   stiction would then hold); the dead zone of one encoder count stops it hunting around the
 *   set point against LuGre stiction once the measured error is within one count.
 * Defaults (tuned against the servo plant in lockstep at 1 kHz, README): kp 30 V/rad,
 * ki 100 V/(rad s), kd 0.8 V s/rad, tf 5 ms, umax 12 V, iband 0.05 rad, idead 2 pi/4096 rad.
 * kd above ~1 V s/rad excites the elastic shaft's mode (about 100 rad/s, damping ratio 0.05,
 * sensor on the load, actuator on the motor) into a limit cycle.
 * Only the plant's time t is used (never this process's clock), so a lockstep run is
 * deterministic, and pid_servo.py computes the same bits with the same expressions.
 *
 * Protocol (ports/lcm/msg): answer each outputs_t once with step = its step; an outputs_t whose
 * step is <= the last one answered is a duplicate (the plant re-sends step 0 until its first
 * command arrives) and is ignored. Signals are bound by name from <P>DESC (theta_enc, u_a)
 * when one arrives, else theta_enc is index 0 and u_a the only input. --drop-step N withholds
 * the answer to step N (the lockstep miss test); the controller state advances as usual.
 *
 * Exit: SIGINT/SIGTERM, plant time >= --t, or the plant silent for --idle s (default 3) after
 * its first message. Then one summary line on stdout, key=value pairs:
 *   hk_pid_servo: periods=N dups=N dropped=N rms_e=RAD max_e_settled=RAD final_e=RAD
 *   final_y=RAD rise_s=S overshoot_pct=P settle_s=S kp= ki= kd= tf=
 * rms_e over every period answered; max_e_settled: max |e| from --settle s (default 0.5) after
 * the last reference change; rise (10 % to 90 %), overshoot and settling (2 % band) of the
 * last reference change, measured from the angle at that change; -1 when not reached.
 * No allocation per outputs_t: decoded into a local, encoded into a static buffer (what
 * lcm_publish does inside is liblcm's). DESC's strings are malloc'd by the generated decode,
 * at ~1 Hz and off the control path.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hilkit_channel_desc_t.h"
#include "hk_lcm_msg.h"

/* ---- options ---- */

typedef struct hk_pid_opts {
  const char *url, *prefix;
  double kp, ki, kd, tf, umax;
  double iband, idead;           /* integrate only while idead < |e| < iband */
  int square;                   /* 0: step, 1: square wave */
  double amp, period, t0;
  double settle, t_stop, idle;
  int64_t drop_step;
  int quiet;
} hk_pid_opts;

/* ---- controller state (everything the law and the figures need) ---- */

typedef struct hk_pid {
  int started;
  double t_prev, y_prev, d, i;
  double r_prev;
  /* figures */
  int64_t periods, dups, dropped;
  double sum_e2, final_e, final_y;
  double t_change, y_change, r_change, max_settled, peak;
  double t_rise10, t_rise90, t_out; /* -1: not yet */
} hk_pid;

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

static hk_pid_opts O;
static hk_pid S;
static lcm_t *g_lcm;
static char g_ch_cmd[96];
static int g_in_theta; /* index of theta_enc in outputs_t.value */
static int g_n_in = 1, g_in_u;
static double g_safe[HILKIT_COMMAND_T_MAX_VALUES];
static uint8_t g_buf[HK_LCM_COMMAND_SIZE];
static int g_done;
static int64_t g_last_step = -1;
static struct timespec g_last_rx;

static double ref_at(double t) {
  if (t < O.t0)
    return 0.0;
  if (!O.square)
    return O.amp;
  double ph = fmod(t - O.t0, O.period);
  return ph < 0.5 * O.period ? O.amp : -O.amp;
}

/* one period of the law; returns u (same expressions, same order as pid_servo.py) */
static double pid_update(double t, double y) {
  double r = ref_at(t);
  double e = r - y;
  if (!S.started) {
    S.started = 1;
    S.y_prev = y;
    S.t_prev = t;
    S.d = 0.0;
    S.i = 0.0;
    S.r_prev = r;
    S.t_change = t;
    S.y_change = y;
    S.r_change = r;
    S.max_settled = 0.0;
    S.peak = 0.0;
    S.t_rise10 = S.t_rise90 = S.t_out = -1.0;
  }
  double dt = t - S.t_prev;
  if (dt > 0.0)
    S.d = (O.tf * S.d + (y - S.y_prev)) / (O.tf + dt);
  double v = O.kp * e + S.i - O.kd * S.d;
  double u = v > O.umax ? O.umax : (v < -O.umax ? -O.umax : v);
  double ae = fabs(e);
  if (dt > 0.0 && ae > O.idead && ae < O.iband &&
      !((v > O.umax && e > 0.0) || (v < -O.umax && e < 0.0))) {
    S.i = S.i + O.ki * e * dt;
    S.i = S.i > O.umax ? O.umax : (S.i < -O.umax ? -O.umax : S.i);
  }
  S.t_prev = t;
  S.y_prev = y;

  /* figures of the last reference change */
  if (r != S.r_prev) {
    S.t_change = t;
    S.y_change = y;
    S.r_change = r;
    S.max_settled = 0.0;
    S.peak = 0.0;
    S.t_rise10 = S.t_rise90 = S.t_out = -1.0;
    S.r_prev = r;
  }
  double delta = S.r_change - S.y_change;
  if (delta != 0.0) {
    double frac = (y - S.y_change) / delta;
    if (S.t_rise10 < 0.0 && frac >= 0.1)
      S.t_rise10 = t;
    if (S.t_rise90 < 0.0 && frac >= 0.9)
      S.t_rise90 = t;
    if (frac - 1.0 > S.peak)
      S.peak = frac - 1.0;
    if (fabs(e) > 0.02 * fabs(delta))
      S.t_out = t;
  }
  if (t - S.t_change >= O.settle && fabs(e) > S.max_settled)
    S.max_settled = fabs(e);
  S.periods++;
  S.sum_e2 += e * e;
  S.final_e = e;
  S.final_y = y;
  return u;
}

/* ---- LCM handlers ---- */

static void on_outputs(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  (void)user;
  clock_gettime(CLOCK_MONOTONIC, &g_last_rx);
  hilkit_outputs_t o;
  if (hk_lcm_decode_outputs(rb->data, (int)rb->data_size, &o) < 0 || o.n <= g_in_theta)
    return;
  if (o.step <= g_last_step) {
    S.dups++;
    return;
  }
  g_last_step = o.step;
  double u = pid_update(o.t, o.value[g_in_theta]);
  if (o.step == O.drop_step) {
    S.dropped++;
  } else {
    hilkit_command_t c;
    memset(&c, 0, sizeof c);
    c.step = o.step;
    c.n = (int8_t)g_n_in;
    for (int k = 0; k < g_n_in; k++)
      c.value[k] = g_safe[k];
    c.value[g_in_u] = u;
    int len = hilkit_command_t_encode(g_buf, 0, (int)sizeof g_buf, &c);
    if (len > 0)
      lcm_publish(g_lcm, g_ch_cmd, g_buf, (unsigned)len);
  }
  if (!O.quiet && S.periods % 100 == 1)
    fprintf(stderr, "hk_pid_servo: t=%.3f r=%.4f y=%.4f u=%.3f\n", o.t, ref_at(o.t),
            o.value[g_in_theta], u);
  if (O.t_stop > 0.0 && o.t >= O.t_stop)
    g_done = 1;
}

static void on_desc(const lcm_recv_buf_t *rb, const char *ch, void *user) {
  (void)ch;
  (void)user;
  hilkit_channel_desc_t d;
  memset(&d, 0, sizeof d);
  if (hilkit_channel_desc_t_decode(rb->data, 0, (int)rb->data_size, &d) < 0) {
    hilkit_channel_desc_t_decode_cleanup(&d);
    return;
  }
  int th = -1, ui = -1;
  for (int k = 0; k < d.n_out && k < HILKIT_CHANNEL_DESC_T_MAX_SIGNALS; k++)
    if (d.out_name[k] && !strcmp(d.out_name[k], "theta_enc"))
      th = k;
  for (int k = 0; k < d.n_in && k < HILKIT_CHANNEL_DESC_T_MAX_SIGNALS; k++)
    if (d.in_name[k] && !strcmp(d.in_name[k], "u_a"))
      ui = k;
  if (th >= 0 && ui >= 0 && d.n_in >= 1) {
    g_in_theta = th;
    g_in_u = ui;
    g_n_in = d.n_in;
    for (int k = 0; k < d.n_in; k++)
      g_safe[k] = d.in_safe[k];
  } else if (!O.quiet) {
    fprintf(stderr, "hk_pid_servo: DESC of '%s' has no theta_enc/u_a: keeping index 0\n",
            d.plant ? d.plant : "?");
  }
  hilkit_channel_desc_t_decode_cleanup(&d);
}

/* ---- command line ---- */

static void usage(FILE *f) {
  fprintf(f,
          "usage: hk_pid_servo [--url URL] [--prefix P] [--kp KP] [--ki KI] [--kd KD] [--tf S]\n"
          "                    [--umax V] [--iband RAD] [--idead RAD]\n"
          "                    [--ref step[:AMP[:T0]] | square[:AMP[:PERIOD[:T0]]]]\n"
          "                    [--settle S] [--t S] [--idle S] [--drop-step N] [--quiet]\n");
}

static int num(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && isfinite(*v);
}

static int parse_ref(const char *s) {
  char kind[16];
  double a[3];
  int n = 0;
  const char *p = strchr(s, ':');
  size_t kl = p ? (size_t)(p - s) : strlen(s);
  if (kl >= sizeof kind)
    return 0;
  memcpy(kind, s, kl);
  kind[kl] = '\0';
  while (p && n < 3) {
    char tok[64];
    const char *q = strchr(p + 1, ':');
    size_t tl = q ? (size_t)(q - p - 1) : strlen(p + 1);
    if (tl >= sizeof tok)
      return 0;
    memcpy(tok, p + 1, tl);
    tok[tl] = '\0';
    if (!num(tok, &a[n++]))
      return 0;
    p = q;
  }
  if (p)
    return 0;
  if (!strcmp(kind, "step") && n <= 2) {
    O.square = 0;
    if (n > 0) O.amp = a[0];
    if (n > 1) O.t0 = a[1];
  } else if (!strcmp(kind, "square")) {
    O.square = 1;
    if (n > 0) O.amp = a[0];
    if (n > 1) O.period = a[1];
    if (n > 2) O.t0 = a[2];
    if (!(O.period > 0.0))
      return 0;
  } else {
    return 0;
  }
  return 1;
}

int main(int argc, char **argv) {
  O.url = "udpm://239.255.76.67:7667?ttl=0";
  O.prefix = "HK_SERVO_";
  O.kp = 30.0;
  O.ki = 100.0;
  O.kd = 0.8;
  O.tf = 0.005;
  O.iband = 0.05;
  O.idead = 2.0 * 3.14159265358979323846 / 4096.0;
  O.umax = 12.0;
  O.amp = 1.0;
  O.period = 2.0;
  O.t0 = 0.1;
  O.settle = 0.5;
  O.idle = 3.0;
  O.drop_step = -1;
  for (int k = 1; k < argc; k++) {
    const char *a = argv[k];
    if (!strcmp(a, "--quiet")) {
      O.quiet = 1;
      continue;
    }
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      usage(stdout);
      return 0;
    }
    if (k + 1 >= argc) {
      fprintf(stderr, "hk_pid_servo: %s needs a value\n", a);
      usage(stderr);
      return 2;
    }
    const char *v = argv[++k];
    double x = 0.0;
    int ok = 1;
    if (!strcmp(a, "--url")) O.url = v;
    else if (!strcmp(a, "--prefix")) O.prefix = v;
    else if (!strcmp(a, "--ref")) ok = parse_ref(v);
    else if (!(ok = num(v, &x))) {}
    else if (!strcmp(a, "--kp")) O.kp = x;
    else if (!strcmp(a, "--ki")) O.ki = x;
    else if (!strcmp(a, "--kd")) O.kd = x;
    else if (!strcmp(a, "--tf")) ok = (O.tf = x) >= 0.0;
    else if (!strcmp(a, "--umax")) ok = (O.umax = x) > 0.0;
    else if (!strcmp(a, "--iband")) ok = (O.iband = x) > 0.0;
    else if (!strcmp(a, "--idead")) ok = (O.idead = x) >= 0.0;
    else if (!strcmp(a, "--settle")) ok = (O.settle = x) >= 0.0;
    else if (!strcmp(a, "--t")) ok = (O.t_stop = x) >= 0.0;
    else if (!strcmp(a, "--idle")) ok = (O.idle = x) > 0.0;
    else if (!strcmp(a, "--drop-step")) ok = x >= 0.0 && x == floor(x) && (O.drop_step = (int64_t)x) >= 0;
    else {
      fprintf(stderr, "hk_pid_servo: unknown option %s\n", a);
      usage(stderr);
      return 2;
    }
    if (!ok) {
      fprintf(stderr, "hk_pid_servo: %s %s: bad value\n", a, v);
      return 2;
    }
  }
  if (strlen(O.prefix) > 64) {
    fprintf(stderr, "hk_pid_servo: --prefix too long\n");
    return 2;
  }
  snprintf(g_ch_cmd, sizeof g_ch_cmd, "%sCOMMAND", O.prefix);
  char ch_out[96], ch_desc[96];
  snprintf(ch_out, sizeof ch_out, "%sOUTPUTS", O.prefix);
  snprintf(ch_desc, sizeof ch_desc, "%sDESC", O.prefix);

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);

  g_lcm = lcm_create(O.url);
  if (!g_lcm) {
    fprintf(stderr, "hk_pid_servo: lcm_create(%s) failed%s\n", O.url,
            strncmp(O.url, "udpm", 4) ? "" : " (no multicast route? sudo ip route add 224.0.0.0/4 dev lo)");
    return 1;
  }
  lcm_subscribe(g_lcm, ch_out, on_outputs, NULL);
  lcm_subscribe(g_lcm, ch_desc, on_desc, NULL);
  while (!g_stop && !g_done) {
    if (lcm_handle_timeout(g_lcm, 100) < 0)
      break;
    if (S.started) {
      struct timespec now;
      clock_gettime(CLOCK_MONOTONIC, &now);
      double quiet = (double)(now.tv_sec - g_last_rx.tv_sec) +
                     1e-9 * (double)(now.tv_nsec - g_last_rx.tv_nsec);
      if (quiet > O.idle)
        break;
    }
  }
  lcm_destroy(g_lcm);
  double rms = S.periods > 0 ? sqrt(S.sum_e2 / (double)S.periods) : 0.0;
  double rise = S.t_rise10 >= 0.0 && S.t_rise90 >= 0.0 ? S.t_rise90 - S.t_rise10 : -1.0;
  /* the last period outside the 2 % band; still outside at the end: not settled (-1) */
  double settle = S.t_out < 0.0 ? 0.0 : (S.t_out == S.t_prev ? -1.0 : S.t_out - S.t_change);
  printf("hk_pid_servo: periods=%lld dups=%lld dropped=%lld rms_e=%.6g max_e_settled=%.6g "
         "final_e=%.6g final_y=%.6g rise_s=%.6g overshoot_pct=%.4g settle_s=%.6g kp=%g ki=%g "
         "kd=%g tf=%g\n",
         (long long)S.periods, (long long)S.dups, (long long)S.dropped, rms, S.max_settled,
         S.final_e, S.final_y, rise, 100.0 * S.peak, settle, O.kp, O.ki, O.kd, O.tf);
  fflush(stdout);
  return 0;
}
