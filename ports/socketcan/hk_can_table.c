/* hk_can_table.c - the CAN mapping's text table read at start-up; see hk_can_table.h. */
#include "hk_can_table.h"

#include <errno.h>
#include <float.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* ---- the reader's state ------------------------------------------------------------------ */

typedef struct rd {
  hk_can_table *t;
  hk_msg *msg;
  unsigned line;      /* number of the line being read */
  char *p;            /* cursor in t->line (tokens are decoded in place) */
  int cur;            /* frame whose sig lines are being read, -1 none */
  int left;           /* sig lines that frame still expects */
  int ended;          /* the end line was read */
} rd;

/* "FILE:LINE: what" */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static hk_status bad(rd *r, hk_status st, const char *fmt, ...) {
  char what[HK_MSG_LEN];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(what, sizeof what, fmt, ap);
  va_end(ap);
  hk_msgf(r->msg, "%s:%u: %s", r->t->source, r->line, what);
  return st;
}

static int blank(char c) { return c == ' ' || c == '\t'; }

static void skip(rd *r) {
  while (blank(*r->p)) r->p++;
}

static int hexdig(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

/* the next token (bare or quoted), decoded in place in t->line (a decoded string is never longer
 * than its text) and NUL-terminated; *quoted says which. The caller has skipped blanks. */
static hk_status token(rd *r, char **out, int *quoted) {
  char *p = r->p, *o = p;
  *out = o;
  *quoted = *p == '"';
  if (*quoted) {
    p++;
    for (;;) {
      char c = *p;
      if (c == '\0') return bad(r, HK_EINVAL, "a quoted string without its closing quote");
      if (c == '"') {
        p++;
        break;
      }
      if (c == '\\') {
        char e = p[1];
        if (e == '\\' || e == '"') {
          *o++ = e;
          p += 2;
        } else if (e == 'x') {
          int a = hexdig(p[2]), b = a >= 0 ? hexdig(p[3]) : -1;
          if (a < 0 || b < 0) return bad(r, HK_EINVAL, "\\x in a quoted string needs two hex digits");
          if (a == 0 && b == 0) return bad(r, HK_EINVAL, "\\x00 in a quoted string (strings end at NUL)");
          *o++ = (char)(a * 16 + b);
          p += 4;
        } else {
          return bad(r, HK_EINVAL, "unknown escape \\%c in a quoted string (\\\\, \\\" or \\xHH)", e ? e : '0');
        }
        continue;
      }
      *o++ = c;
      p++;
    }
    if (*p && !blank(*p)) return bad(r, HK_EINVAL, "'%c' right after a closing quote (a blank must follow)", *p);
  } else {
    while (*p && !blank(*p)) {
      char c = *p;
      if (c == '"' || c == '\\')
        return bad(r, HK_EINVAL, "'%c' in an unquoted value (quote it: \"...\" with \\\\ and \\\")", c);
      *o++ = c;
      p++;
    }
  }
  char after = *p; /* a blank or NUL: the bare token's own terminator may overwrite it */
  *o = '\0';
  r->p = after ? p + 1 : p;
  return HK_OK;
}

/* a copy of s in the table's text storage */
static hk_status store(rd *r, const char *s, const char **out) {
  hk_can_table *t = r->t;
  size_t n = strlen(s) + 1u;
  if (n > sizeof t->text - t->ntext)
    return bad(r, HK_ENOSPACE, "string storage full (%u bytes for every name and unit)", (unsigned)sizeof t->text);
  memcpy(t->text + t->ntext, s, n);
  *out = t->text + t->ntext;
  t->ntext += n;
  return HK_OK;
}

/* the NAME after a frame or sig keyword */
static hk_status name_of(rd *r, const char *what, const char **out) {
  skip(r);
  if (!*r->p) return bad(r, HK_EINVAL, "a %s line needs a name", what);
  int q;
  char *tok;
  hk_status st = token(r, &tok, &q);
  if (st != HK_OK) return st;
  if (!tok[0]) return bad(r, HK_EINVAL, "the %s has an empty name", what);
  if (!q && strchr(tok, '=')) return bad(r, HK_EINVAL, "a %s line needs a name before %s", what, tok);
  if (!q && !strcmp(tok, "-")) return bad(r, HK_EINVAL, "the %s has no name (-)", what);
  return store(r, tok, out);
}

/* ---- values --------------------------------------------------------------------------- */

/* decimal, or hex after 0x; no sign, no blanks; at most max */
static int parse_uint(const char *s, uint64_t max, uint64_t *out) {
  unsigned base = 10;
  if (s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
    base = 16;
    s += 2;
  }
  if (!*s) return -1;
  uint64_t v = 0;
  for (; *s; s++) {
    int d = hexdig(*s);
    if (d < 0 || (unsigned)d >= base) return -1;
    if ((uint64_t)d > max || v > (max - (uint64_t)d) / base) return -1; /* v * base + d > max */
    v = v * base + (uint64_t)d;
  }
  *out = v;
  return 0;
}

static int parse_num(const char *s, double *out) {
  if (!*s || blank(*s)) return -1;
  char *end;
  double v = strtod(s, &end);
  if (*end || !(v == v) || v > DBL_MAX || v < -DBL_MAX) return -1;
  *out = v;
  return 0;
}

static int pick(const char *s, const char *const *names, int n) {
  for (int i = 0; i < n; i++)
    if (!strcmp(s, names[i])) return i;
  return -1;
}

/* ---- key=value fields ---------------------------------------------------------------- */

enum { MAX_KEYS = 16 };

/* every key=value of the rest of a line: val[] points into t->line (decoded in place), each
 * key given once, all of them */
typedef struct fields {
  const char *const *key;
  int nkey;
  const char *what; /* "frame X", "frame X signal Y", "end": for messages */
  char *val[MAX_KEYS];
  int quoted[MAX_KEYS];
} fields;

static hk_status read_fields(rd *r, fields *fs) {
  unsigned seen = 0;
  for (;;) {
    skip(r);
    if (!*r->p) break;
    const char *k = r->p;
    while (*r->p && *r->p != '=' && !blank(*r->p)) r->p++;
    size_t kl = (size_t)(r->p - k);
    if (*r->p != '=') return bad(r, HK_EINVAL, "%s: '%.*s' is not KEY=VALUE", fs->what, (int)kl, k);
    int i = -1;
    for (int j = 0; j < fs->nkey; j++)
      if (strlen(fs->key[j]) == kl && !strncmp(fs->key[j], k, kl)) i = j;
    if (i < 0) return bad(r, HK_EINVAL, "%s: unknown key '%.*s'", fs->what, (int)kl, k);
    if (seen & (1u << i)) return bad(r, HK_EINVAL, "%s: key %s given twice", fs->what, fs->key[i]);
    seen |= 1u << i;
    r->p++;
    if (!*r->p || blank(*r->p)) return bad(r, HK_EINVAL, "%s: key %s has no value", fs->what, fs->key[i]);
    hk_status st = token(r, &fs->val[i], &fs->quoted[i]);
    if (st != HK_OK) return st;
  }
  for (int j = 0; j < fs->nkey; j++)
    if (!(seen & (1u << j))) return bad(r, HK_EINVAL, "%s: key %s missing", fs->what, fs->key[j]);
  return HK_OK;
}

static hk_status get_uint(rd *r, const fields *fs, int i, uint64_t max, uint64_t *out) {
  if (fs->quoted[i] || parse_uint(fs->val[i], max, out))
    return bad(r, HK_EINVAL, "%s: %s=%s is not a whole number 0..%llu (decimal or 0x hex)", fs->what, fs->key[i],
               fs->val[i], (unsigned long long)max);
  return HK_OK;
}

static hk_status get_num(rd *r, const fields *fs, int i, double *out) {
  if (fs->quoted[i] || parse_num(fs->val[i], out))
    return bad(r, HK_EINVAL, "%s: %s=%s is not a finite number", fs->what, fs->key[i], fs->val[i]);
  return HK_OK;
}

static hk_status get_enum(rd *r, const fields *fs, int i, const char *const *names, int n, const char *list,
                          int *out) {
  *out = fs->quoted[i] ? -1 : pick(fs->val[i], names, n);
  if (*out < 0) return bad(r, HK_EINVAL, "%s: %s=%s is not one of %s", fs->what, fs->key[i], fs->val[i], list);
  return HK_OK;
}

/* a string value: - is none (NULL) unless quoted */
static hk_status get_str(rd *r, const fields *fs, int i, const char **out) {
  if (!fs->quoted[i] && !strcmp(fs->val[i], "-")) {
    *out = NULL;
    return HK_OK;
  }
  return store(r, fs->val[i], out);
}

/* ---- lines --------------------------------------------------------------------------- */

/* a frame still waiting for sig lines when something else comes */
static hk_status short_frame(rd *r, const char *now) {
  const hk_can_table *t = r->t;
  const hk_can_msg *m = &t->msg[r->cur];
  /* m->nsig counts the sig lines read so far */
  return bad(r, HK_EINVAL, "%s, but frame %s (line %lu) has nsig=%d and %u sig line%s so far", now, m->name,
             (unsigned long)t->frame_line[r->cur], (int)m->nsig + r->left, (unsigned)m->nsig,
             m->nsig == 1 ? "" : "s");
}

/* a frame whose signals are all read: the whole layout */
static hk_status frame_done(rd *r) {
  hk_can_table *t = r->t;
  hk_msg why;
  unsigned line = r->line;
  hk_status st = hk_can_msg_check(&t->msg[r->cur], &why);
  r->cur = -1;
  if (st != HK_OK) {
    r->line = t->frame_line[t->nframe - 1];
    bad(r, st, "%s", why.text);
    r->line = line;
  }
  return st;
}

static hk_status line_frame(rd *r) {
  hk_can_table *t = r->t;
  if (r->left > 0) return short_frame(r, "a new frame");
  if (t->nframe == HK_CAN_TABLE_MAX_FRAMES)
    return bad(r, HK_ENOSPACE, "more than %d frames", HK_CAN_TABLE_MAX_FRAMES);
  const char *name;
  hk_status st = name_of(r, "frame", &name);
  if (st != HK_OK) return st;
  static const char *const keys[] = {"id", "ext", "fd", "len", "dir", "period_us", "timeout_us", "nsig"};
  fields fb = {keys, (int)(sizeof keys / sizeof keys[0]), NULL, {NULL}, {0}}, *fs = &fb;
  char what[HK_MSG_LEN];
  snprintf(what, sizeof what, "frame %s", name);
  fs->what = what;
  if ((st = read_fields(r, fs)) != HK_OK) return st;
  uint64_t id, ext, fd, len, period, timeout, nsig;
  int dir;
  static const char *const dirs[] = {"tx", "rx"};
  if ((st = get_uint(r, fs, 0, HK_CAN_EFF_MAX, &id)) != HK_OK || (st = get_uint(r, fs, 1, 1, &ext)) != HK_OK ||
      (st = get_uint(r, fs, 2, 1, &fd)) != HK_OK || (st = get_uint(r, fs, 3, HK_CAN_MAX_LEN, &len)) != HK_OK ||
      (st = get_enum(r, fs, 4, dirs, 2, "rx, tx", &dir)) != HK_OK ||
      (st = get_uint(r, fs, 5, UINT32_MAX, &period)) != HK_OK ||
      (st = get_uint(r, fs, 6, UINT32_MAX, &timeout)) != HK_OK)
    return st;
  if (get_uint(r, fs, 7, UINT32_MAX, &nsig) != HK_OK) return HK_EINVAL;
  if (nsig > HK_CAN_MAX_MSG_SIGS)
    return bad(r, HK_ENOSPACE, "%s: nsig=%s (at most %d signals in a frame)", what, fs->val[7], HK_CAN_MAX_MSG_SIGS);
  if ((uint64_t)t->nsig + nsig > HK_CAN_TABLE_MAX_SIGS)
    return bad(r, HK_ENOSPACE, "%s: more than %d signals in the table", what, HK_CAN_TABLE_MAX_SIGS);
  hk_can_msg *m = &t->msg[t->nframe];
  memset(m, 0, sizeof *m);
  m->name = name;
  m->id = (uint32_t)id;
  m->ext = (uint8_t)ext;
  m->fd = (uint8_t)fd;
  m->len = (uint8_t)len;
  m->nsig = 0; /* counted up as sig lines come; the header alone is checked now */
  m->sig = &t->sig[t->nsig];
  hk_msg why;
  if ((st = hk_can_msg_check(m, &why)) != HK_OK) return bad(r, st, "%s", why.text);
  for (int g = 0; g < t->nframe; g++)
    if (t->msg[g].id == m->id && t->msg[g].ext == m->ext)
      return bad(r, HK_EINVAL, "%s: id 0x%lX%s is frame %s's too (line %lu)", what, (unsigned long)m->id,
                 m->ext ? " (29-bit)" : "", t->msg[g].name, (unsigned long)t->frame_line[g]);
  hk_can_frame_def *d = &t->frame[t->nframe];
  memset(d, 0, sizeof *d);
  d->msg = m;
  d->dir = (uint8_t)dir;
  d->period_us = (uint32_t)period;
  d->timeout_us = (uint32_t)timeout;
  d->plant = &t->sig_plant[t->nsig];
  d->safe = &t->safe[t->nsig];
  t->frame_line[t->nframe] = r->line;
  t->nframe++;
  r->cur = t->nframe - 1;
  r->left = (int)nsig;
  if (r->left == 0) return frame_done(r);
  return HK_OK;
}

static hk_status line_sig(rd *r) {
  hk_can_table *t = r->t;
  if (r->cur < 0) {
    if (t->nframe == 0) return bad(r, HK_EINVAL, "a sig line before any frame line");
    const hk_can_msg *pm = &t->msg[t->nframe - 1];
    return bad(r, HK_EINVAL, "a sig line too many: frame %s (line %lu) has nsig=%u", pm->name,
               (unsigned long)t->frame_line[t->nframe - 1], (unsigned)pm->nsig);
  }
  hk_can_msg *m = &t->msg[r->cur];
  const char *name;
  hk_status st = name_of(r, "signal", &name);
  if (st != HK_OK) return st;
  static const char *const keys[] = {"plant", "start", "len",  "order", "type", "mux", "mux_val",
                                     "scale", "offset", "min", "max",   "safe", "unit"};
  fields fb = {keys, (int)(sizeof keys / sizeof keys[0]), NULL, {NULL}, {0}}, *fs = &fb;
  char what[HK_MSG_LEN];
  snprintf(what, sizeof what, "frame %s signal %s", m->name, name);
  fs->what = what;
  if ((st = read_fields(r, fs)) != HK_OK) return st;
  static const char *const orders[] = {"motorola", "intel"};
  static const char *const types[] = {"unsigned", "signed", "float32", "float64"};
  static const char *const muxes[] = {"plain", "muxer", "muxed"};
  uint64_t start, len, mux_val;
  int order, type, mux;
  hk_can_sig s;
  memset(&s, 0, sizeof s);
  const char *plant = NULL;
  double safe;
  if ((st = get_uint(r, fs, 1, 8u * HK_CAN_MAX_LEN - 1u, &start)) != HK_OK ||
      (st = get_uint(r, fs, 2, 64, &len)) != HK_OK ||
      (st = get_enum(r, fs, 3, orders, 2, "intel, motorola", &order)) != HK_OK ||
      (st = get_enum(r, fs, 4, types, 4, "unsigned, signed, float32, float64", &type)) != HK_OK ||
      (st = get_enum(r, fs, 5, muxes, 3, "plain, muxer, muxed", &mux)) != HK_OK ||
      (st = get_uint(r, fs, 6, UINT32_MAX, &mux_val)) != HK_OK || (st = get_num(r, fs, 7, &s.scale)) != HK_OK ||
      (st = get_num(r, fs, 8, &s.offset)) != HK_OK || (st = get_num(r, fs, 9, &s.min)) != HK_OK ||
      (st = get_num(r, fs, 10, &s.max)) != HK_OK || (st = get_num(r, fs, 11, &safe)) != HK_OK)
    return st;
  if (len < 1) return bad(r, HK_EINVAL, "%s: len=0 (1..64 bits)", what);
  if (mux != HK_CAN_MUXED && mux_val != 0)
    return bad(r, HK_EINVAL, "%s: mux_val=%s on a %s signal (0 unless mux=muxed)", what, fs->val[6], muxes[mux]);
  if ((st = get_str(r, fs, 0, &plant)) != HK_OK || (st = get_str(r, fs, 12, &s.unit)) != HK_OK) return st;
  if (plant && !plant[0]) return bad(r, HK_EINVAL, "%s: an empty plant signal name (- for none)", what);
  s.name = name;
  s.start = (uint16_t)start;
  s.len = (uint8_t)len;
  s.order = (uint8_t)order;
  s.type = (uint8_t)type;
  s.mux = (uint8_t)mux;
  s.mux_val = (uint32_t)mux_val;
  /* the signal alone in its frame (a muxed one as plain: its switch may come later) */
  hk_can_sig alone = s;
  if (alone.mux == HK_CAN_MUXED) alone.mux = HK_CAN_PLAIN;
  hk_can_msg one = *m;
  one.nsig = 1;
  one.sig = &alone;
  hk_msg why;
  if ((st = hk_can_msg_check(&one, &why)) != HK_OK) return bad(r, st, "%s", why.text);
  for (int k = 0; k < m->nsig; k++) {
    if (!strcmp(m->sig[k].name, name)) return bad(r, HK_EINVAL, "%s: a second signal of that name", what);
    if (mux == HK_CAN_MUXER && m->sig[k].mux == HK_CAN_MUXER)
      return bad(r, HK_EINVAL, "%s: a second multiplexer switch (%s is one)", what, m->sig[k].name);
  }
  int i = t->nsig;
  t->sig[i] = s;
  t->sig_plant[i] = plant;
  t->safe[i] = safe;
  t->nsig++;
  m->nsig++;
  if (--r->left == 0) return frame_done(r);
  return HK_OK;
}

static hk_status line_end(rd *r) {
  hk_can_table *t = r->t;
  if (r->left > 0) return short_frame(r, "the end line");
  static const char *const keys[] = {"frames", "signals"};
  fields fb = {keys, 2, NULL, {NULL}, {0}}, *fs = &fb;
  fs->what = "end";
  hk_status st = read_fields(r, fs);
  uint64_t nf, ns;
  if (st != HK_OK || (st = get_uint(r, fs, 0, UINT32_MAX, &nf)) != HK_OK ||
      (st = get_uint(r, fs, 1, UINT32_MAX, &ns)) != HK_OK)
    return st;
  if (nf != (uint64_t)t->nframe || ns != (uint64_t)t->nsig)
    return bad(r, HK_EINVAL, "end says frames=%s signals=%s, the table has %d frames and %d signals", fs->val[0],
               fs->val[1], t->nframe, t->nsig);
  r->ended = 1;
  return HK_OK;
}

static hk_status line_plant(rd *r) {
  hk_can_table *t = r->t;
  if (t->nframe > 0) return bad(r, HK_EINVAL, "the plant line comes before the first frame");
  if (t->plant[0]) return bad(r, HK_EINVAL, "a second plant line");
  skip(r);
  if (!*r->p) return bad(r, HK_EINVAL, "a plant line needs the plant's name");
  int q;
  char *tok;
  hk_status st = token(r, &tok, &q);
  if (st != HK_OK) return st;
  skip(r);
  if (*r->p) return bad(r, HK_EINVAL, "a plant line holds one name, then '%s'", r->p);
  if (!tok[0] || strlen(tok) >= sizeof t->plant)
    return bad(r, HK_EINVAL, "plant name of %u bytes (1..%u)", (unsigned)strlen(tok), (unsigned)sizeof t->plant - 1u);
  strcpy(t->plant, tok);
  return HK_OK;
}

/* one line into t->line: 1 read, 0 end of file, -1 refused (msg written) */
static int get_line(rd *r, FILE *f) {
  char *b = r->t->line;
  size_t n = 0;
  int c, any = 0;
  while ((c = getc(f)) != EOF) {
    any = 1;
    if (c == '\n') break;
    if (n == HK_CAN_TABLE_MAX_LINE + 1u) {
      bad(r, HK_EINVAL, "line longer than %d bytes", HK_CAN_TABLE_MAX_LINE);
      return -1;
    }
    b[n++] = (char)c;
  }
  if (ferror(f)) {
    bad(r, HK_EINVAL, "read error");
    return -1;
  }
  if (!any) return 0;
  if (n > 0 && b[n - 1] == '\r') n--;
  if (n > HK_CAN_TABLE_MAX_LINE) {
    bad(r, HK_EINVAL, "line longer than %d bytes", HK_CAN_TABLE_MAX_LINE);
    return -1;
  }
  for (size_t i = 0; i < n; i++) {
    unsigned char u = (unsigned char)b[i];
    if (u == 0) {
      bad(r, HK_EINVAL, "a NUL byte at column %u", (unsigned)i + 1u);
      return -1;
    }
    if ((u < 0x20 && u != '\t') || u == 0x7F) {
      bad(r, HK_EINVAL, "control byte 0x%02X at column %u (escape it as \\x%02X in a quoted string)", u,
          (unsigned)i + 1u, u);
      return -1;
    }
  }
  b[n] = '\0';
  return 1;
}

static void set_source(hk_can_table *t, const char *name) {
  if (!name) name = "(table)";
  size_t n = strlen(name);
  if (n >= sizeof t->source) name += n - (sizeof t->source - 1u); /* keep the end: the file's own name */
  snprintf(t->source, sizeof t->source, "%s", name);
}

static void clear(hk_can_table *t) {
  t->ok = 0;
  t->nframe = 0;
  t->nsig = 0;
  t->ntext = 0;
  t->plant[0] = '\0';
}

/* ---- the interface ------------------------------------------------------------------- */

hk_status hk_can_table_read(hk_can_table *t, FILE *f, const char *name, hk_msg *msg) {
  clear(t);
  set_source(t, name);
  rd r = {t, msg, 0, t->line, -1, 0, 0};
  hk_status st = HK_OK;
  for (;;) {
    r.line++;
    int got = get_line(&r, f);
    if (got < 0) {
      st = HK_EINVAL;
      break;
    }
    if (got == 0) {
      if (r.line == 1) {
        st = bad(&r, HK_EINVAL, "an empty file (the first line must be 'hilkit-can-table %d')", HK_CAN_TABLE_VERSION);
      } else if (!r.ended) {
        r.line--;
        st = bad(&r, HK_EINVAL, "the file ends without its end line (cut short?)");
      }
      break;
    }
    r.p = t->line;
    if (r.line == 1) {
      static const char magic[] = "hilkit-can-table";
      if (strncmp(t->line, magic, sizeof magic - 1u) || !blank(t->line[sizeof magic - 1u])) {
        st = bad(&r, HK_EINVAL, "not a hilkit CAN table: the first line must be 'hilkit-can-table %d'",
                 HK_CAN_TABLE_VERSION);
        break;
      }
      r.p = t->line + sizeof magic - 1u;
      skip(&r);
      uint64_t v;
      const char *vs = r.p;
      while (*r.p && !blank(*r.p)) r.p++;
      char num[24];
      size_t vl = (size_t)(r.p - vs);
      snprintf(num, sizeof num, "%.*s", (int)(vl < sizeof num ? vl : sizeof num - 1u), vs);
      skip(&r);
      if (vl == 0 || vl >= sizeof num || parse_uint(num, UINT32_MAX, &v) || *r.p) {
        st = bad(&r, HK_EINVAL, "the first line must be 'hilkit-can-table %d'", HK_CAN_TABLE_VERSION);
        break;
      }
      if (v != HK_CAN_TABLE_VERSION) {
        st = bad(&r, HK_EINVAL, "table version %s: this build reads version %d (regenerate the table)", num,
                 HK_CAN_TABLE_VERSION);
        break;
      }
      continue;
    }
    skip(&r);
    if (!*r.p || *r.p == '#') continue;
    if (r.ended) {
      st = bad(&r, HK_EINVAL, "a line after the end line");
      break;
    }
    const char *kw = r.p;
    while (*r.p && !blank(*r.p)) r.p++;
    size_t kl = (size_t)(r.p - kw);
    if (kl == 5 && !strncmp(kw, "frame", 5)) st = line_frame(&r);
    else if (kl == 3 && !strncmp(kw, "sig", 3)) st = line_sig(&r);
    else if (kl == 3 && !strncmp(kw, "end", 3)) st = line_end(&r);
    else if (kl == 5 && !strncmp(kw, "plant", 5)) st = line_plant(&r);
    else st = bad(&r, HK_EINVAL, "unknown line '%.*s' (frame, sig, plant, end or a # comment)", kl > 32 ? 32 : (int)kl, kw);
    if (st != HK_OK) break;
  }
  if (st != HK_OK) {
    clear(t);
    return st;
  }
  t->ok = 1;
  return HK_OK;
}

hk_status hk_can_table_load(hk_can_table *t, const char *path, hk_msg *msg) {
  FILE *f = fopen(path, "r");
  if (!f) {
    int e = errno;
    clear(t);
    set_source(t, path);
    hk_msgf(msg, "%s: cannot open the CAN table: %s", t->source, strerror(e));
    return HK_ENOTFOUND;
  }
  hk_status st = hk_can_table_read(t, f, path, msg);
  fclose(f);
  return st;
}

uint32_t hk_can_table_uncarried(const hk_can_map *map, const hk_system *sys) {
  uint32_t all = sys->n_ext_in >= 32 ? 0xFFFFFFFFu : (UINT32_C(1) << sys->n_ext_in) - 1u;
  return all & ~hk_can_map_inputs(map);
}

hk_status hk_can_table_bind(const hk_can_table *t, hk_can_map *map, const hk_system *sys, const char *plant,
                            hk_msg *msg) {
  if (!t->ok) {
    hk_msgf(msg, "%s: the CAN table is not loaded", t->source[0] ? t->source : "(table)");
    return HK_ESTATE;
  }
  hk_msg why;
  hk_status st = hk_can_map_bind(map, sys, plant, t->frame, t->nframe, &why);
  if (st != HK_OK) {
    hk_msgf(msg, "%s: %s", t->source, why.text);
    return st;
  }
  int rx = 0;
  for (int f = 0; f < t->nframe; f++) rx += t->frame[f].dir == HK_CAN_RX;
  char list[HK_MSG_LEN];
  size_t n = 0;
  list[0] = '\0';
  uint32_t miss = hk_can_table_uncarried(map, sys);
  for (int e = 0; e < sys->n_ext_in && n < sizeof list; e++)
    if (miss & (UINT32_C(1) << e)) {
      int w = snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", sys->ext_in_name[e]);
      if (w < 0) break;
      n += (size_t)w;
    }
  hk_msgf(msg, "%s: %d frames (%d rx, %d tx) bound to %s%s%s%s; %s%s", t->source, t->nframe, rx, t->nframe - rx,
          map->plant, t->plant[0] && strcmp(t->plant, map->plant) ? " (written for " : "",
          t->plant[0] && strcmp(t->plant, map->plant) ? t->plant : "",
          t->plant[0] && strcmp(t->plant, map->plant) ? ")" : "",
          miss ? "inputs not carried: " : "every input carried", list);
  return HK_OK;
}
