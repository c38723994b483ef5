/* dbc.c - hilkit dbc PLANT: the plant's default CAN mapping (ports/socketcan/hk_can_map.h) as a
 * DBC file, or (--json) the plant's external inputs and outputs with units and SI ranges, the
 * input of the DBC importer tools/dbc/hk_dbc2c.py:
 *   {"plant": "servo", "doc": "...",
 *    "inputs":  [{"name": "u_a", "unit": "V", "min": -10000, "max": 10000}, ...],
 *    "outputs": [{"name": "theta_enc", "unit": "rad", "min": -3.14..., "max": 3.14...}, ...]}
 * Numbers are printed with %.17g (the exact doubles); strings are JSON-escaped.
 */
#include "dbc.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "hk_can_map.h"
#include "hk_plant.h"
#include "plants/plants.h"

static hk_system sys;
static hk_can_map map;

void hk_dbc_usage(FILE *f) {
  fprintf(f,
          "  hilkit dbc PLANT             write the plant's default CAN mapping as a DBC file\n"
          "                               [--out FILE] [--base-id N] [--ext] [--fd] [--period-ms P]\n"
          "                               [--timeout-ms T]; --json: its inputs and outputs for\n"
          "                               tools/dbc/hk_dbc2c.py instead\n");
}

static void json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') fprintf(f, "\\%c", c);
    else if (c < 0x20) fprintf(f, "\\u%04x", c);
    else fputc(c, f);
  }
  fputc('"', f);
}

static void json_sig(FILE *f, const char *name, const char *unit, double lo, double hi, int last) {
  fprintf(f, "    {\"name\": ");
  json_str(f, name);
  fprintf(f, ", \"unit\": ");
  json_str(f, unit ? unit : "");
  fprintf(f, ", \"min\": %.17g, \"max\": %.17g}%s\n", lo, hi, last ? "" : ",");
}

static int write_json(FILE *f, const hk_plant *p, const hk_system *s) {
  fprintf(f, "{\"plant\": ");
  json_str(f, p->name);
  fprintf(f, ", \"doc\": ");
  json_str(f, p->doc);
  fprintf(f, ",\n  \"inputs\": [\n");
  for (int e = 0; e < s->n_ext_in; e++) {
    double lo, hi;
    hk_sys_ext_input_range(s, e, &lo, &hi);
    json_sig(f, s->ext_in_name[e], s->sig_unit[s->ext_in_sig[e]], lo, hi, e + 1 == s->n_ext_in);
  }
  fprintf(f, "  ],\n  \"outputs\": [\n");
  for (int e = 0; e < s->n_ext_out; e++) {
    int sig = s->ext_out_sig[e], m = s->sig_model[sig];
    double lo = -1e300, hi = 1e300;
    if (m >= 0) {
      const hk_var *v = &s->m[m].cls->y[sig - s->m[m].y0];
      lo = v->min * v->scale;
      hi = v->max * v->scale;
    }
    json_sig(f, s->ext_out_name[e], s->sig_unit[sig], lo, hi, e + 1 == s->n_ext_out);
  }
  fprintf(f, "  ]\n}\n");
  return ferror(f) ? 1 : 0;
}

static int parse_u32(const char *s, unsigned long max, uint32_t *out) {
  char *end;
  errno = 0;
  unsigned long v = strtoul(s, &end, 0);
  if (errno || end == s || *end || *s == '-' || v > max) return -1;
  *out = (uint32_t)v;
  return 0;
}

int hk_cmd_dbc(int argc, char **argv) {
  if (argc < 1 || argv[0][0] == '-') {
    fprintf(stderr, "hilkit dbc: name a plant (hilkit list shows them)\n");
    return 2;
  }
  const hk_plant *p = hk_plant_find(argv[0]);
  if (!p) {
    fprintf(stderr, "hilkit dbc: no plant called '%s' (hilkit list shows them)\n", argv[0]);
    return 2;
  }
  hk_can_map_opts o;
  hk_can_map_opts_default(&o);
  const char *out = NULL;
  int json = 0;
  uint32_t ms;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "--fd")) {
      o.fd = 1;
      continue;
    }
    if (!strcmp(a, "--ext")) {
      o.ext = 1;
      continue;
    }
    if (!strcmp(a, "--json")) {
      json = 1;
      continue;
    }
    if (strcmp(a, "--out") && strcmp(a, "--base-id") && strcmp(a, "--period-ms") && strcmp(a, "--timeout-ms")) {
      fprintf(stderr, "hilkit dbc: unknown option %s (see hilkit --help)\n", a);
      return 2;
    }
    if (!v) {
      fprintf(stderr, "hilkit dbc: option %s needs a value\n", a);
      return 2;
    }
    i++;
    if (!strcmp(a, "--out")) {
      out = v;
    } else if (!strcmp(a, "--base-id")) {
      if (parse_u32(v, HK_CAN_EFF_MAX, &o.base_id)) {
        fprintf(stderr, "hilkit dbc: --base-id %s: an identifier 0..0x1FFFFFFF (decimal or 0x hex)\n", v);
        return 2;
      }
    } else if (!strcmp(a, "--period-ms")) {
      if (parse_u32(v, 65535, &ms) || ms == 0) {
        fprintf(stderr, "hilkit dbc: --period-ms %s: a whole number of milliseconds 1..65535\n", v);
        return 2;
      }
      o.period_us = ms * 1000u;
    } else {
      if (parse_u32(v, 65535, &ms)) {
        fprintf(stderr, "hilkit dbc: --timeout-ms %s: a whole number of milliseconds 0..65535 (0: none)\n", v);
        return 2;
      }
      o.timeout_us = ms * 1000u;
    }
  }
  hk_status st = hk_plant_setup(p, &sys, p->method, p->h, NULL, HK_GUARD_STOP);
  if (st != HK_OK) {
    fprintf(stderr, "hilkit dbc: %s: %s\n", hk_status_name(st), sys.msg.text);
    return 1;
  }
  hk_msg msg = {{0}};
  if (!json && (st = hk_can_map_default(&map, &sys, p->name, &o, &msg)) != HK_OK) {
    fprintf(stderr, "hilkit dbc: %s: %s\n", hk_status_name(st), msg.text);
    return 2;
  }
  FILE *f = out ? fopen(out, "w") : stdout;
  if (!f) {
    fprintf(stderr, "hilkit dbc: cannot write %s: %s\n", out, strerror(errno));
    return 1;
  }
  int rc = 0;
  if (json) {
    rc = write_json(f, p, &sys);
  } else {
    char doc[256];
    snprintf(doc, sizeof doc, "hilkit plant %s: %s. Default CAN mapping (hilkit dbc %s)", p->name, p->doc, p->name);
    if ((st = hk_can_dbc_write(f, &map, doc, &msg)) != HK_OK) {
      fprintf(stderr, "hilkit dbc: %s\n", msg.text);
      rc = 1;
    }
  }
  if (out && fclose(f)) rc = 1;
  if (rc && json) fprintf(stderr, "hilkit dbc: write error\n");
  return rc;
}
