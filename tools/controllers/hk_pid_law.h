/* hk_pid_law.h - the servo position controller's law, reference profiles and figures, shared by
 * the controllers of tools/controllers (hk_pid_servo over LCM, hk_pid_servo_can over
 * SocketCAN) so that both compute the same bits; pid_servo.py writes the same expressions in
 * the same order (tests/p_ctl compares it with hk_pid_servo bit for bit).
 *
 * The law, per period at plant time t (dt = t - t of the previous period):
 *   e = r(t) - y,  d = (tf d + (y - y_prev)) / (tf + dt)  (derivative on measurement through
 *   1/(tf s + 1), backward Euler), v = kp e + i - kd d,  u = clamp(v, -umax, umax),
 *   i += ki e dt only while idead < |e| < iband and unless u is clamped with e driving it
 *   further (conditional integration: anti-windup), i itself held within +-umax.
 * Defaults (hk_pid_law_default): kp 30 V/rad, ki 100 V/(rad s), kd 0.8 V s/rad, tf 5 ms,
 * umax 12 V, iband 0.05 rad, idead 2 pi/4096 rad (one encoder count), reference step:1:0.1,
 * settle window 0.5 s. Header-only, no allocation, no I/O but hk_pid_print.
 */
#ifndef HK_PID_LAW_H
#define HK_PID_LAW_H

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/** Gains, limits, reference profile and figure window. */
typedef struct hk_pid_law {
  double kp, ki, kd, tf, umax;
  double iband, idead; /* integrate only while idead < |e| < iband */
  int square;          /* 0: step, 1: square wave */
  double amp, period, t0;
  double settle;
} hk_pid_law;

/** Controller state: everything the law and the figures need. */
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

/** The defaults (see the header comment). */
static inline void hk_pid_law_default(hk_pid_law *L) {
  memset(L, 0, sizeof *L);
  L->kp = 30.0;
  L->ki = 100.0;
  L->kd = 0.8;
  L->tf = 0.005;
  L->iband = 0.05;
  L->idead = 2.0 * 3.14159265358979323846 / 4096.0;
  L->umax = 12.0;
  L->amp = 1.0;
  L->period = 2.0;
  L->t0 = 0.1;
  L->settle = 0.5;
}

/** The reference at plant time t. */
static inline double hk_pid_ref(const hk_pid_law *L, double t) {
  if (t < L->t0)
    return 0.0;
  if (!L->square)
    return L->amp;
  double ph = fmod(t - L->t0, L->period);
  return ph < 0.5 * L->period ? L->amp : -L->amp;
}

/** One period of the law at plant time t with measurement y; returns u (same expressions,
 *  same order as pid_servo.py). */
static inline double hk_pid_update(const hk_pid_law *L, hk_pid *S, double t, double y) {
  double r = hk_pid_ref(L, t);
  double e = r - y;
  if (!S->started) {
    S->started = 1;
    S->y_prev = y;
    S->t_prev = t;
    S->d = 0.0;
    S->i = 0.0;
    S->r_prev = r;
    S->t_change = t;
    S->y_change = y;
    S->r_change = r;
    S->max_settled = 0.0;
    S->peak = 0.0;
    S->t_rise10 = S->t_rise90 = S->t_out = -1.0;
  }
  double dt = t - S->t_prev;
  if (dt > 0.0)
    S->d = (L->tf * S->d + (y - S->y_prev)) / (L->tf + dt);
  double v = L->kp * e + S->i - L->kd * S->d;
  double u = v > L->umax ? L->umax : (v < -L->umax ? -L->umax : v);
  double ae = fabs(e);
  if (dt > 0.0 && ae > L->idead && ae < L->iband &&
      !((v > L->umax && e > 0.0) || (v < -L->umax && e < 0.0))) {
    S->i = S->i + L->ki * e * dt;
    S->i = S->i > L->umax ? L->umax : (S->i < -L->umax ? -L->umax : S->i);
  }
  S->t_prev = t;
  S->y_prev = y;

  /* figures of the last reference change */
  if (r != S->r_prev) {
    S->t_change = t;
    S->y_change = y;
    S->r_change = r;
    S->max_settled = 0.0;
    S->peak = 0.0;
    S->t_rise10 = S->t_rise90 = S->t_out = -1.0;
    S->r_prev = r;
  }
  double delta = S->r_change - S->y_change;
  if (delta != 0.0) {
    double frac = (y - S->y_change) / delta;
    if (S->t_rise10 < 0.0 && frac >= 0.1)
      S->t_rise10 = t;
    if (S->t_rise90 < 0.0 && frac >= 0.9)
      S->t_rise90 = t;
    if (frac - 1.0 > S->peak)
      S->peak = frac - 1.0;
    if (fabs(e) > 0.02 * fabs(delta))
      S->t_out = t;
  }
  if (t - S->t_change >= L->settle && fabs(e) > S->max_settled)
    S->max_settled = fabs(e);
  S->periods++;
  S->sum_e2 += e * e;
  S->final_e = e;
  S->final_y = y;
  return u;
}

/** A number: the whole string, finite. */
static inline int hk_pid_num(const char *s, double *v) {
  char *end;
  errno = 0;
  *v = strtod(s, &end);
  return s[0] != '\0' && *end == '\0' && errno == 0 && isfinite(*v);
}

/** A law option a (--kp --ki --kd --tf --umax --iband --idead --settle) with its value x: 1 when
 *  a is one of them (*ok = 0 for a value out of its range), 0 when it is not. */
static inline int hk_pid_law_option(hk_pid_law *L, const char *a, double x, int *ok) {
  if (!strcmp(a, "--kp")) L->kp = x;
  else if (!strcmp(a, "--ki")) L->ki = x;
  else if (!strcmp(a, "--kd")) L->kd = x;
  else if (!strcmp(a, "--tf")) *ok = (L->tf = x) >= 0.0;
  else if (!strcmp(a, "--umax")) *ok = (L->umax = x) > 0.0;
  else if (!strcmp(a, "--iband")) *ok = (L->iband = x) > 0.0;
  else if (!strcmp(a, "--idead")) *ok = (L->idead = x) >= 0.0;
  else if (!strcmp(a, "--settle")) *ok = (L->settle = x) >= 0.0;
  else return 0;
  return 1;
}

/** Parse --ref step[:AMP[:T0]] | square[:AMP[:PERIOD[:T0]]] into L; 0 when malformed. */
static inline int hk_pid_parse_ref(hk_pid_law *L, const char *s) {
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
    if (!hk_pid_num(tok, &a[n++]))
      return 0;
    p = q;
  }
  if (p)
    return 0;
  if (!strcmp(kind, "step") && n <= 2) {
    L->square = 0;
    if (n > 0) L->amp = a[0];
    if (n > 1) L->t0 = a[1];
  } else if (!strcmp(kind, "square")) {
    L->square = 1;
    if (n > 0) L->amp = a[0];
    if (n > 1) L->period = a[1];
    if (n > 2) L->t0 = a[2];
    if (!(L->period > 0.0))
      return 0;
  } else {
    return 0;
  }
  return 1;
}

/** The summary's figures: "name: periods=N dups=N dropped=N rms_e= max_e_settled= final_e=
 *  final_y= rise_s= overshoot_pct= settle_s= kp= ki= kd= tf=" without the newline. */
static inline void hk_pid_print(FILE *f, const char *name, const hk_pid_law *L, const hk_pid *S) {
  double rms = S->periods > 0 ? sqrt(S->sum_e2 / (double)S->periods) : 0.0;
  double rise = S->t_rise10 >= 0.0 && S->t_rise90 >= 0.0 ? S->t_rise90 - S->t_rise10 : -1.0;
  /* the last period outside the 2 % band; still outside at the end: not settled (-1) */
  double settle = S->t_out < 0.0 ? 0.0 : (S->t_out == S->t_prev ? -1.0 : S->t_out - S->t_change);
  fprintf(f, "%s: periods=%lld dups=%lld dropped=%lld rms_e=%.6g max_e_settled=%.6g "
             "final_e=%.6g final_y=%.6g rise_s=%.6g overshoot_pct=%.4g settle_s=%.6g kp=%g ki=%g "
             "kd=%g tf=%g",
          name, (long long)S->periods, (long long)S->dups, (long long)S->dropped, rms, S->max_settled,
          S->final_e, S->final_y, rise, 100.0 * S->peak, settle, L->kp, L->ki, L->kd, L->tf);
}

#endif
