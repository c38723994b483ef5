/* hk_can_map.c - a plant's CAN mapping and its DBC file; see hk_can_map.h. */
#include "hk_can_map.h"

#include <float.h>
#include <string.h>

_Static_assert(HK_MAX_EXT <= 32, "hk_can_map: input masks are 32 bits");

/* ---- building ---------------------------------------------------------------------------- */

void hk_can_map_opts_default(hk_can_map_opts *o) {
  o->base_id = 0x100;
  o->ext = 0;
  o->fd = 0;
  o->period_us = 1000;
  o->timeout_us = 100000;
}

static double clamp_to(double v, const hk_can_sig *s) {
  if (s->min < s->max) {
    if (v < s->min) return s->min;
    if (v > s->max) return s->max;
  }
  return v;
}

double hk_can_map_safe_value(const hk_can_map *map, int f, int k) {
  const hk_can_frame_def *d = &map->frame[f];
  const hk_can_sig *s = &d->msg->sig[k];
  return clamp_to(d->safe ? d->safe[k] : 0.0, s);
}

static int dbc_ident(const char *s) {
  if (!s || !((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) return 0;
  for (; *s; s++)
    if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') || *s == '_'))
      return 0;
  return 1;
}

hk_status hk_can_map_bind(hk_can_map *map, const hk_system *s, const char *plant, const hk_can_frame_def *defs,
                          int n, hk_msg *msg) {
  if (n < 0 || n > HK_CAN_MAP_MAX_FRAMES) {
    hk_msgf(msg, "CAN mapping: %d frames (at most %d)", n, HK_CAN_MAP_MAX_FRAMES);
    return HK_ENOSPACE;
  }
  if (!s->ready) {
    hk_msgf(msg, "CAN mapping: the system is not finalized");
    return HK_ESTATE;
  }
  snprintf(map->plant, sizeof map->plant, "%s", plant ? plant : "plant");
  map->nframe = 0;
  map->inputs = 0;
  int used = 0;
  for (int f = 0; f < n; f++) {
    const hk_can_frame_def *d = &defs[f];
    if (!d->msg) {
      hk_msgf(msg, "CAN mapping: frame %d has no message", f);
      return HK_EINVAL;
    }
    const hk_can_msg *m = d->msg;
    hk_status st = hk_can_msg_check(m, msg);
    if (st != HK_OK) return st;
    if (d->dir > HK_CAN_RX) {
      hk_msgf(msg, "message %s: direction %u (0 TX, 1 RX)", m->name, (unsigned)d->dir);
      return HK_EINVAL;
    }
    for (int g = 0; g < f; g++)
      if (defs[g].msg->id == m->id && !defs[g].msg->ext == !m->ext) {
        hk_msgf(msg, "messages %s and %s: both have id 0x%lX", defs[g].msg->name, m->name, (unsigned long)m->id);
        return HK_EINVAL;
      }
    if (used + m->nsig > HK_CAN_MAP_MAX_SIGS) {
      hk_msgf(msg, "CAN mapping: more than %d signals at message %s", HK_CAN_MAP_MAX_SIGS, m->name);
      return HK_ENOSPACE;
    }
    map->frame[f] = *d;
    map->ext0[f] = (uint16_t)used;
    map->mux_rr[f] = 0;
    for (int k = 0; k < m->nsig; k++) {
      const char *pn = d->plant ? d->plant[k] : NULL;
      int e = -1;
      if (pn) {
        e = d->dir == HK_CAN_TX ? hk_sys_find_output(s, pn) : hk_sys_find_input(s, pn);
        if (e < 0) {
          hk_msgf(msg, "message %s signal %s: plant %s has no external %s %s", m->name, m->sig[k].name,
                  map->plant, d->dir == HK_CAN_TX ? "output" : "input", pn);
          return HK_ENOTFOUND;
        }
        if (d->dir == HK_CAN_RX) {
          if (map->inputs & (UINT32_C(1) << e)) {
            hk_msgf(msg, "message %s signal %s: plant input %s already has a source in this mapping", m->name,
                    m->sig[k].name, pn);
            return HK_EINVAL;
          }
          map->inputs |= UINT32_C(1) << e;
        }
      }
      map->ext[used + k] = (int16_t)e;
    }
    if (d->safe)
      for (int k = 0; k < m->nsig; k++)
        if (!(d->safe[k] == d->safe[k]) || d->safe[k] > DBL_MAX || d->safe[k] < -DBL_MAX) {
          hk_msgf(msg, "message %s signal %s: the safe value must be finite", m->name, m->sig[k].name);
          return HK_EINVAL;
        }
    used += m->nsig;
    map->nframe = f + 1;
  }
  return HK_OK;
}

/* the SI range of external output e: its model output's metadata range times the scale */
static void out_range(const hk_system *s, int e, double *lo, double *hi, const char **unit) {
  int sig = s->ext_out_sig[e], m = s->sig_model[sig];
  *unit = s->sig_unit[sig];
  if (m < 0) {
    *lo = -1e300;
    *hi = 1e300;
    return;
  }
  const hk_var *v = &s->m[m].cls->y[sig - s->m[m].y0];
  *lo = v->min * v->scale;
  *hi = v->max * v->scale;
}

/* the default encoding of a signal with SI range [lo, hi] (see the header) */
static void default_sig(hk_can_sig *g, double lo, double hi) {
  memset(g, 0, sizeof *g);
  g->order = HK_CAN_INTEL;
  if (lo < hi && lo > -1e30 && hi < 1e30) {
    g->len = 32;
    g->min = lo;
    g->max = hi;
    if (lo == -hi) {
      g->type = HK_CAN_SIGNED;
      g->scale = hi / 2147483647.0;
      g->offset = 0;
    } else {
      g->type = HK_CAN_UNSIGNED;
      g->scale = (hi - lo) / 4294967295.0;
      g->offset = lo;
    }
  } else {
    g->len = 64;
    g->type = HK_CAN_FLOAT64;
    g->scale = 1;
  }
}

static uint8_t fd_len(unsigned n) {
  static const uint8_t lens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (unsigned i = 0; i < sizeof lens; i++)
    if (lens[i] >= n) return lens[i];
  return 64;
}

hk_status hk_can_map_default(hk_can_map *map, const hk_system *s, const char *plant, const hk_can_map_opts *o,
                             hk_msg *msg) {
  hk_can_map_opts def;
  if (!o) {
    hk_can_map_opts_default(&def);
    o = &def;
  }
  if (!s->ready) {
    hk_msgf(msg, "CAN mapping: the system is not finalized");
    return HK_ESTATE;
  }
  if (!dbc_ident(plant)) {
    hk_msgf(msg, "CAN mapping: plant name '%s' is not a DBC identifier", plant ? plant : "");
    return HK_EINVAL;
  }
  int ext = o->ext || o->base_id > HK_CAN_SFF_MAX;
  unsigned cap = o->fd ? HK_CAN_MAX_LEN : 8u;
  hk_can_frame_def defs[HK_CAN_MAP_MAX_FRAMES];
  int nf = 0, ns = 0;
  for (int dir = HK_CAN_RX; dir >= HK_CAN_TX; dir--) {
    int n = dir == HK_CAN_RX ? s->n_ext_in : s->n_ext_out, k = 0;
    for (int part = 0; k < n; part++) {
      if (nf == HK_CAN_MAP_MAX_FRAMES) {
        hk_msgf(msg, "CAN mapping of %s: more than %d frames", plant, HK_CAN_MAP_MAX_FRAMES);
        return HK_ENOSPACE;
      }
      hk_can_msg *m = &map->own_msg[nf];
      char *mname = map->own_msg_name[nf];
      snprintf(mname, sizeof map->own_msg_name[nf], "%s_%s%d", plant, dir == HK_CAN_RX ? "in" : "out", part);
      uint32_t id = o->base_id + (uint32_t)nf;
      if (id < o->base_id || id > (ext ? HK_CAN_EFF_MAX : HK_CAN_SFF_MAX)) {
        hk_msgf(msg, "CAN mapping of %s: id 0x%lX of %s does not fit %s bits (--base-id)", plant,
                (unsigned long)id, mname, ext ? "29" : "11");
        return HK_EINVAL;
      }
      unsigned bytes = 0;
      int first = ns;
      while (k < n) {
        double lo, hi;
        const char *unit, *name;
        if (dir == HK_CAN_RX) {
          hk_sys_ext_input_range(s, k, &lo, &hi);
          unit = s->sig_unit[s->ext_in_sig[k]];
          name = s->ext_in_name[k];
        } else {
          out_range(s, k, &lo, &hi, &unit);
          name = s->ext_out_name[k];
        }
        hk_can_sig g;
        default_sig(&g, lo, hi);
        if (bytes + g.len / 8u > cap) break;
        if (!dbc_ident(name)) {
          hk_msgf(msg, "CAN mapping of %s: signal name '%s' is not a DBC identifier", plant, name);
          return HK_EINVAL;
        }
        g.start = (uint16_t)(bytes * 8u);
        snprintf(map->own_sig_name[ns], sizeof map->own_sig_name[ns], "%s", name);
        g.name = map->own_sig_name[ns];
        g.unit = unit;
        map->own_sig[ns] = g;
        map->own_plant[ns] = map->own_sig_name[ns];
        map->own_safe[ns] = clamp_to(0.0, &g);
        bytes += g.len / 8u;
        ns++;
        k++;
      }
      memset(m, 0, sizeof *m);
      m->name = mname;
      m->id = id;
      m->ext = (uint8_t)ext;
      m->fd = (uint8_t)(o->fd != 0);
      m->len = o->fd ? fd_len(bytes) : (uint8_t)bytes;
      m->nsig = (uint8_t)(ns - first);
      m->sig = &map->own_sig[first];
      hk_can_frame_def *d = &defs[nf];
      memset(d, 0, sizeof *d);
      d->msg = m;
      d->dir = (uint8_t)dir;
      d->period_us = o->period_us;
      d->timeout_us = dir == HK_CAN_RX ? o->timeout_us : 0;
      d->plant = &map->own_plant[first];
      d->safe = &map->own_safe[first];
      nf++;
    }
  }
  return hk_can_map_bind(map, s, plant, defs, nf, msg);
}

int hk_can_map_find(const hk_can_map *map, uint32_t id, int ext, int dir) {
  for (int f = 0; f < map->nframe; f++) {
    const hk_can_msg *m = map->frame[f].msg;
    if (m->id == id && !m->ext == !ext && map->frame[f].dir == dir) return f;
  }
  return -1;
}

/* ---- real-time path ---------------------------------------------------------------------- */

/* the switch value to send: the smallest mux value >= from, else (wrapping) the smallest */
static uint32_t next_mux(const hk_can_msg *m, uint32_t from) {
  uint32_t best = 0, low = 0;
  int have = 0, any = 0;
  for (int i = 0; i < m->nsig; i++) {
    if (m->sig[i].mux != HK_CAN_MUXED) continue;
    uint32_t v = m->sig[i].mux_val;
    if (!any || v < low) low = v;
    any = 1;
    if (v >= from && (!have || v < best)) {
      best = v;
      have = 1;
    }
  }
  return have ? best : low;
}

int hk_can_map_tx(hk_can_map *map, int f, const double *out_si, uint8_t *data, hk_can_counts *c) {
  const hk_can_frame_def *d = &map->frame[f];
  const hk_can_msg *m = d->msg;
  const int16_t *ext = &map->ext[map->ext0[f]];
  double phys[HK_CAN_MAX_MSG_SIGS];
  for (int k = 0; k < m->nsig; k++) phys[k] = ext[k] >= 0 ? out_si[ext[k]] : hk_can_map_safe_value(map, f, k);
  int mx = hk_can_msg_muxer(m);
  if (mx >= 0 && ext[mx] < 0) {
    uint32_t v = next_mux(m, map->mux_rr[f]);
    phys[mx] = (double)v;
    map->mux_rr[f] = v + 1u; /* wraps to 0 after UINT32_MAX: the smallest again */
  }
  return hk_can_pack(m, phys, data, c);
}

int hk_can_map_rx(const hk_can_map *map, int f, const uint8_t *data, size_t len, double *in_si, uint32_t *mask,
                  hk_can_counts *c) {
  const hk_can_msg *m = map->frame[f].msg;
  const int16_t *ext = &map->ext[map->ext0[f]];
  double phys[HK_CAN_MAX_MSG_SIGS];
  uint8_t got[HK_CAN_MAX_MSG_SIGS];
  if (hk_can_unpack(m, data, len, phys, got, c) < 0) return -1;
  int n = 0;
  for (int k = 0; k < m->nsig; k++)
    if (got[k] && ext[k] >= 0) {
      in_si[ext[k]] = phys[k];
      if (mask) *mask |= UINT32_C(1) << ext[k];
      n++;
    }
  return n;
}

void hk_can_map_safe(const hk_can_map *map, int f, double *in_si, uint32_t *mask) {
  const hk_can_msg *m = map->frame[f].msg;
  const int16_t *ext = &map->ext[map->ext0[f]];
  for (int k = 0; k < m->nsig; k++)
    if (ext[k] >= 0) {
      in_si[ext[k]] = hk_can_map_safe_value(map, f, k);
      if (mask) *mask |= UINT32_C(1) << ext[k];
    }
}

/* ---- DBC export -------------------------------------------------------------------------- */

/* a DBC string: quotes and backslashes would end it, so they become ' and / */
static void put_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) fputc(*s == '"' ? '\'' : *s == '\\' ? '/' : *s, f);
  fputc('"', f);
}

static unsigned long dbc_id(const hk_can_msg *m) { return (unsigned long)m->id | (m->ext ? 0x80000000ul : 0ul); }

static unsigned long ms_of(uint32_t us) { return (unsigned long)((us + 500u) / 1000u); }

hk_status hk_can_dbc_write(FILE *f, const hk_can_map *map, const char *plant_doc, hk_msg *msg) {
  int any_fd = 0, any_timeout = 0;
  for (int i = 0; i < map->nframe; i++) {
    const hk_can_msg *m = map->frame[i].msg;
    if (!dbc_ident(m->name)) {
      hk_msgf(msg, "DBC: message name '%s' is not a DBC identifier", m->name);
      return HK_EINVAL;
    }
    for (int k = 0; k < m->nsig; k++)
      if (!dbc_ident(m->sig[k].name)) {
        hk_msgf(msg, "DBC: message %s: signal name '%s' is not a DBC identifier", m->name, m->sig[k].name);
        return HK_EINVAL;
      }
    any_fd |= m->fd;
    any_timeout |= map->frame[i].dir == HK_CAN_RX && map->frame[i].timeout_us > 0;
  }
  fprintf(f, "VERSION \"hilkit %s\"\n\n\n", map->plant);
  static const char *const ns[] = {"NS_DESC_", "CM_", "BA_DEF_", "BA_", "VAL_", "CAT_DEF_", "CAT_", "FILTER",
                                   "BA_DEF_DEF_", "EV_DATA_", "ENVVAR_DATA_", "SGTYPE_", "SGTYPE_VAL_",
                                   "BA_DEF_SGTYPE_", "BA_SGTYPE_", "SIG_TYPE_REF_", "VAL_TABLE_", "SIG_GROUP_",
                                   "SIG_VALTYPE_", "SIGTYPE_VALTYPE_", "BO_TX_BU_", "BA_DEF_REL_", "BA_REL_",
                                   "BA_DEF_DEF_REL_", "BU_SG_REL_", "BU_EV_REL_", "BU_BO_REL_", "SG_MUL_VAL_"};
  fprintf(f, "NS_ :\n");
  for (size_t i = 0; i < sizeof ns / sizeof ns[0]; i++) fprintf(f, "\t%s\n", ns[i]);
  fprintf(f, "\nBS_:\n\nBU_: PLANT CONTROLLER\n\n");
  for (int i = 0; i < map->nframe; i++) {
    const hk_can_frame_def *d = &map->frame[i];
    const hk_can_msg *m = d->msg;
    const char *tx = d->dir == HK_CAN_TX ? "PLANT" : "CONTROLLER", *rx = d->dir == HK_CAN_TX ? "CONTROLLER" : "PLANT";
    fprintf(f, "\nBO_ %lu %s: %u %s\n", dbc_id(m), m->name, (unsigned)m->len, tx);
    for (int k = 0; k < m->nsig; k++) {
      const hk_can_sig *s = &m->sig[k];
      char mux[16] = "";
      if (s->mux == HK_CAN_MUXER) snprintf(mux, sizeof mux, " M");
      else if (s->mux == HK_CAN_MUXED) snprintf(mux, sizeof mux, " m%lu", (unsigned long)s->mux_val);
      fprintf(f, " SG_ %s%s : %u|%u@%u%c (%.17g,%.17g) [%.17g|%.17g] ", s->name, mux, (unsigned)s->start,
              (unsigned)s->len, (unsigned)s->order, s->type == HK_CAN_SIGNED ? '-' : '+', s->scale, s->offset,
              s->min, s->max);
      put_str(f, s->unit ? s->unit : "");
      fprintf(f, " %s\n", rx);
    }
  }
  fprintf(f, "\n\n");
  fprintf(f, "CM_ ");
  put_str(f, plant_doc ? plant_doc : map->plant);
  fprintf(f, ";\n");
  fprintf(f, "CM_ BU_ PLANT \"the plant simulated by hilkit (%s): sends its outputs, receives its inputs\";\n",
          map->plant);
  fprintf(f, "CM_ BU_ CONTROLLER \"the controller under test\";\n");
  for (int i = 0; i < map->nframe; i++) {
    const hk_can_frame_def *d = &map->frame[i];
    const hk_can_msg *m = d->msg;
    if (d->dir == HK_CAN_TX)
      fprintf(f, "CM_ BO_ %lu \"%s outputs, sent by the plant every %lu us\";\n", dbc_id(m), map->plant,
              (unsigned long)d->period_us);
    else if (d->timeout_us > 0)
      fprintf(f, "CM_ BO_ %lu \"%s inputs, from the controller every %lu us; after %lu us without this frame"
              " its inputs take their safe values\";\n", dbc_id(m), map->plant, (unsigned long)d->period_us,
              (unsigned long)d->timeout_us);
    else
      fprintf(f, "CM_ BO_ %lu \"%s inputs, from the controller every %lu us\";\n", dbc_id(m), map->plant,
              (unsigned long)d->period_us);
    const int16_t *ext = &map->ext[map->ext0[i]];
    for (int k = 0; k < m->nsig; k++) {
      const hk_can_sig *s = &m->sig[k];
      if (ext[k] < 0) continue;
      if (d->dir == HK_CAN_TX)
        fprintf(f, "CM_ SG_ %lu %s \"plant output %s", dbc_id(m), s->name, d->plant[k]);
      else
        fprintf(f, "CM_ SG_ %lu %s \"plant input %s, safe value %.17g", dbc_id(m), s->name, d->plant[k],
                hk_can_map_safe_value(map, i, k));
      if (s->min < s->max) fprintf(f, "; values outside [%.17g, %.17g] are clamped and counted", s->min, s->max);
      fprintf(f, "\";\n");
    }
  }
  fprintf(f, "BA_DEF_ BO_  \"GenMsgCycleTime\" INT 0 65535;\n");
  if (any_timeout) fprintf(f, "BA_DEF_ BO_  \"HkRxTimeout\" INT 0 65535;\n");
  if (any_fd) {
    fprintf(f, "BA_DEF_  \"BusType\" STRING ;\n");
    fprintf(f, "BA_DEF_ BO_  \"VFrameFormat\" ENUM  \"StandardCAN\",\"ExtendedCAN\",\"reserved\",\"J1939PG\","
               "\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\",\"reserved\","
               "\"reserved\",\"reserved\",\"reserved\",\"StandardCAN_FD\",\"ExtendedCAN_FD\";\n");
  }
  fprintf(f, "BA_DEF_DEF_  \"GenMsgCycleTime\" 0;\n");
  if (any_timeout) fprintf(f, "BA_DEF_DEF_  \"HkRxTimeout\" 0;\n");
  if (any_fd) {
    fprintf(f, "BA_DEF_DEF_  \"BusType\" \"CAN FD\";\n");
    fprintf(f, "BA_DEF_DEF_  \"VFrameFormat\" \"StandardCAN\";\n");
    fprintf(f, "BA_ \"BusType\" \"CAN FD\";\n");
  }
  for (int i = 0; i < map->nframe; i++) {
    const hk_can_frame_def *d = &map->frame[i];
    const hk_can_msg *m = d->msg;
    if (d->period_us) fprintf(f, "BA_ \"GenMsgCycleTime\" BO_ %lu %lu;\n", dbc_id(m), ms_of(d->period_us));
    if (d->dir == HK_CAN_RX && d->timeout_us)
      fprintf(f, "BA_ \"HkRxTimeout\" BO_ %lu %lu;\n", dbc_id(m), ms_of(d->timeout_us));
    if (any_fd) fprintf(f, "BA_ \"VFrameFormat\" BO_ %lu %d;\n", dbc_id(m), m->fd ? (m->ext ? 15 : 14) : (m->ext ? 1 : 0));
  }
  for (int i = 0; i < map->nframe; i++) {
    const hk_can_msg *m = map->frame[i].msg;
    for (int k = 0; k < m->nsig; k++)
      if (m->sig[k].type == HK_CAN_FLOAT32 || m->sig[k].type == HK_CAN_FLOAT64)
        fprintf(f, "SIG_VALTYPE_ %lu %s : %d;\n", dbc_id(m), m->sig[k].name, m->sig[k].type == HK_CAN_FLOAT32 ? 1 : 2);
  }
  fflush(f);
  if (ferror(f)) {
    hk_msgf(msg, "DBC: write error");
    return HK_EINVAL;
  }
  return HK_OK;
}
