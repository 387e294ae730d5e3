/* compile.c - spec -> ddh_model: every value parsed with its unit into SI and range-checked
 * against the parameter tables, ports resolved to nodes and components, the netlist
 * checked (dangling nodes, wrong component kinds, shared loads), initial pressures of
 * cylinder chambers found from static equilibrium, and the state, quadrature, output and
 * root vectors laid out. The result is immutable. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* "file:line" or "--set a.b=c" of an entry */
static const char *where(const spec_entry *e, const spec_block *b, char *buf, size_t n) {
  if (e && e->line > 0) {
    snprintf(buf, n, "%s:%d", e->origin, e->line);
  } else if (e) {
    snprintf(buf, n, "%s", e->origin);
  } else {
    snprintf(buf, n, "%s:%d", b->origin ? b->origin : "?", b->line);
  }
  return buf;
}

/* key is one of the words of list ("type, heat") */
static bool in_list(const char *list, const char *key) {
  size_t n = strlen(key);
  for (const char *p = list; *p;) {
    size_t w = strcspn(p, ", ");
    if (w == n && strncmp(p, key, n) == 0) {
      return true;
    }
    p += w;
    p += strspn(p, ", ");
  }
  return false;
}

static void list_keys(const ddh_param *tab, int n, const char *extra, char *buf, size_t len) {
  size_t o = 0;
  buf[0] = 0;
  if (extra) {
    o += (size_t)snprintf(buf + o, len - o, "%s", extra);
  }
  for (int i = 0; i < n && o < len; i++) {
    o += (size_t)snprintf(buf + o, len - o, "%s%s", o ? ", " : "", tab[i].name);
  }
}

static void show(ddh_units *u, const ddh_param *p, double v, char *buf, size_t n) {
  double d = v;
  const char *unit = p->si;
  if (p->shown && p->shown[0] && ddh_units_from_si(u, v, p->si, p->shown, &d)) {
    unit = p->shown;
  } else {
    d = v;
  }
  /* as few digits as give the bound back (to within the rounding parse_real forgives),
   * so that the printed range can be written into a model as it is */
  char num[40];
  for (int digits = 6; digits <= 17; digits++) {
    ddh_format_number(num, sizeof num, d, digits);
    snprintf(buf, n, "%s%s%s", num, unit[0] ? " " : "", unit);
    double back = NAN;
    char why[128];
    if (!isfinite(v) || !ddh_units_to_si(u, buf, p->si, false, &back, why, sizeof why) ||
        fabs(back - v) <= 1e-12 * fabs(v)) {
      break;
    }
  }
}

static ddh_status range_error(ddh_units *u, const ddh_param *p, const char *at,
                              const char *owner, const char *text, ddh_error *err) {
  char lo[64], hi[64];
  show(u, p, p->lo, lo, sizeof lo);
  show(u, p, p->hi, hi, sizeof hi);
  return ddh_fail(err, DDH_ERR_RANGE, "%s: %s.%s: \"%s\" is out of range %s%s, %s%s (%s)", at,
                  owner, p->name, text, (p->flags & PF_LOX) ? "(" : "[", lo, hi,
                  (p->flags & PF_HIX) ? ")" : "]", p->doc);
}

/* One value with unit into SI, range-checked. */
static ddh_status parse_real(ddh_units *u, const ddh_param *p, const spec_entry *e,
                             const char *text, const char *at, const char *owner, double *out,
                             ddh_error *err) {
  char why[256];
  if (!ddh_units_to_si(u, text, p->si, (p->flags & PF_ANGLE) != 0, out, why, sizeof why)) {
    (void)e;
    return ddh_fail(err, DDH_ERR_UNIT, "%s: %s.%s: \"%s\": %s (expected a value in %s)", at,
                    owner, p->name, text, why, p->shown[0] ? p->shown : "SI units");
  }
  /* a bound written in another unit comes back within rounding: it is the bound */
  double v = *out;
  if (isfinite(p->lo) && fabs(v - p->lo) <= 1e-12 * fabs(p->lo)) {
    v = p->lo;
  }
  if (isfinite(p->hi) && fabs(v - p->hi) <= 1e-12 * fabs(p->hi)) {
    v = p->hi;
  }
  *out = v;
  bool bad = v < p->lo || v > p->hi || ((p->flags & PF_LOX) && v == p->lo) ||
             ((p->flags & PF_HIX) && v == p->hi);
  if (bad) {
    return range_error(u, p, at, owner, text, err);
  }
  return DDH_OK;
}

/* the spec's node and component names, sorted, for lookups in O(log n) (a netlist of
 * thousands of ports compiles in linear-logarithmic time, not quadratic) */
typedef struct name_ix {
  const spec_block *list;
  int *order; /* indices into list, by name */
  int n;
} name_ix;
typedef struct netlist_ix {
  name_ix nodes, comps;
} netlist_ix;

/* ix->order sorted by name: a merge sort (qsort has no context argument in C11) */
static bool name_ix_build(name_ix *ix, const spec_block *list, int n) {
  ix->list = list;
  ix->n = n;
  ix->order = malloc(((size_t)n + 1) * sizeof *ix->order);
  int *tmp = malloc(((size_t)n + 1) * sizeof *tmp);
  if (!ix->order || !tmp) {
    free(tmp);
    return false;
  }
  for (int i = 0; i < n; i++) {
    ix->order[i] = i;
  }
  for (int w = 1; w < n; w *= 2) {
    for (int a = 0; a < n; a += 2 * w) {
      int mid = a + w < n ? a + w : n, end = a + 2 * w < n ? a + 2 * w : n;
      int i = a, j = mid, k = a;
      while (i < mid && j < end) {
        tmp[k++] = strcmp(list[ix->order[i]].name, list[ix->order[j]].name) <= 0 ? ix->order[i++]
                                                                                : ix->order[j++];
      }
      while (i < mid) {
        tmp[k++] = ix->order[i++];
      }
      while (j < end) {
        tmp[k++] = ix->order[j++];
      }
    }
    memcpy(ix->order, tmp, (size_t)n * sizeof *tmp);
  }
  free(tmp);
  return true;
}

static int find_in(const name_ix *ix, const char *name) {
  int lo = 0, hi = ix->n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2, c = strcmp(ix->list[ix->order[mid]].name, name);
    if (c == 0) {
      return ix->order[mid];
    }
    if (c < 0) {
      lo = mid + 1;
    } else {
      hi = mid - 1;
    }
  }
  return -1;
}

static int find_node(const netlist_ix *ix, const char *name) { return find_in(&ix->nodes, name); }
/* a shaft reference to node k while the file is read (a component's index otherwise) */
#define SHAFT_AT_NODE(k) (-2 - (k))
static int find_comp(const netlist_ix *ix, const char *name) { return find_in(&ix->comps, name); }

static void names_of(const spec_block *list, int n, char *buf, size_t len) {
  size_t o = 0;
  buf[0] = 0;
  for (int i = 0; i < n && o < len; i++) {
    o += (size_t)snprintf(buf + o, len - o, "%s%s", i ? ", " : "", list[i].name);
  }
}

/* index of word in the '|'-separated list, -1 if absent */
static int choice_index(const char *list, const char *word) {
  size_t n = strlen(word);
  int i = 0;
  for (const char *p = list; *p; i++) {
    const char *bar = strchr(p, '|');
    size_t len = bar ? (size_t)(bar - p) : strlen(p);
    if (len == n && strncmp(p, word, n) == 0) {
      return i;
    }
    if (!bar) {
      break;
    }
    p = bar + 1;
  }
  return -1;
}

/* Apply a block's entries to the record at base using the table; unset values get
 * their defaults; required ones must be present. skip: key handled by the caller. */
static ddh_status apply(const ddh_spec *s, const netlist_ix *ix, const spec_block *b,
                        const ddh_param *tab, int n,
                        void *base, const char *owner, const char *kind, const char *skip,
                        unsigned char *given, ddh_error *err) {
  char at[600];
  bool *seen = calloc((size_t)n + 1, sizeof *seen);
  if (!seen) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  ddh_status st = DDH_OK;
  for (int k = 0; k < b->n && !st; k++) {
    const spec_entry *e = &b->e[k];
    where(e, b, at, sizeof at);
    if (skip && in_list(skip, e->key)) {
      continue;
    }
    int pi = -1;
    for (int i = 0; i < n; i++) {
      if (strcmp(tab[i].name, e->key) == 0) {
        pi = i;
      }
    }
    if (pi < 0) {
      char keys[1500];
      list_keys(tab, n, skip, keys, sizeof keys);
      st = ddh_fail(err, DDH_ERR_KEY, "%s: %s: unknown key \"%s\" for %s %s (allowed: %s)", at,
                    owner, e->key, strchr("aeiou", kind[0]) && kind[0] ? "an" : "a", kind, keys);
      break;
    }
    const ddh_param *p = &tab[pi];
    seen[pi] = true;
    if (given) {
      given[pi] = 1;
    }
    if (p->kind == P_TABLE || p->kind == P_CURVE || (!e->text && (p->flags & PF_POINTS))) {
      continue; /* tables are the scenario's, curves the component's, points the section's:
                   read by the caller */
    }
    if (!e->text) {
      st = ddh_fail(err, DDH_ERR_UNIT, "%s: %s.%s: expected a single value, got a table", at,
                    owner, p->name);
      break;
    }
    if (p->kind == P_REAL) {
      st = parse_real(s->units, p, e, e->text, at, owner, (double *)((char *)base + p->off), err);
    } else if (p->kind == P_CHOICE) {
      int idx = choice_index(p->shown, e->text);
      if (idx < 0) {
        st = ddh_fail(err, DDH_ERR_RANGE, "%s: %s.%s: \"%s\" is not one of %s (%s)", at, owner,
                      p->name, e->text, p->shown, p->doc);
      }
      *(int *)((char *)base + p->off) = idx;
    } else if (p->kind == P_NODE) {
      int idx = find_node(ix, e->text);
      if (idx < 0) {
        char nodes[1500];
        names_of(s->nodes, s->nnodes, nodes, sizeof nodes);
        st = ddh_fail(err, DDH_ERR_NETLIST, "%s: %s.%s: \"%s\" is not a node (nodes: %s)", at,
                      owner, p->name, e->text, nodes);
      }
      *(int *)((char *)base + p->off) = idx;
    } else {
      int idx = find_comp(ix, e->text);
      if (idx < 0 && p->kind == P_SHAFT && find_node(ix, e->text) >= 0) {
        idx = SHAFT_AT_NODE(find_node(ix, e->text)); /* resolve_shafts makes it the node */
      }
      if (idx == -1) {
        char comps[1500];
        names_of(s->comps, s->ncomps, comps, sizeof comps);
        st = ddh_fail(err, DDH_ERR_NETLIST,
                      p->kind == P_SHAFT
                          ? "%s: %s.%s: \"%s\" is neither a rotational node nor a component "
                            "(components: %s)"
                          : "%s: %s.%s: \"%s\" is not a component (components: %s)",
                      at, owner, p->name, e->text, comps);
      }
      *(int *)((char *)base + p->off) = idx;
    }
  }
  for (int i = 0; i < n && !st; i++) {
    const ddh_param *p = &tab[i];
    if (seen[i] || p->kind == P_TABLE || p->kind == P_CURVE) {
      continue;
    }
    where(NULL, b, at, sizeof at);
    if (p->flags & PF_REQ) {
      const char *what = p->kind == P_REAL ? "key" : "port";
      st = ddh_fail(err, DDH_ERR_KEY, "%s: %s: missing %s \"%s\" (%s%s%s)", at, owner, what,
                    p->name, p->doc, p->shown[0] ? ", in " : "", p->shown);
    } else if (p->kind == P_REAL) {
      *(double *)((char *)base + p->off) = p->def;
    } else if (p->kind == P_CHOICE) {
      *(int *)((char *)base + p->off) = (int)p->def;
    } else {
      *(int *)((char *)base + p->off) = -1;
    }
  }
  free(seen);
  return st;
}

/* the model's copy of the file name `origin` (a block's; NULL or not a file: the model's
 * own), kept once in m->files; NULL when out of memory */
static const char *file_of(ddh_model *m, const char *origin) {
  if (!origin || !origin[0] || strncmp(origin, "--set", 5) == 0) {
    origin = m->nfiles > 0 ? m->files[0] : m->path;
  }
  for (int i = 0; i < m->nfiles; i++) {
    if (strcmp(m->files[i], origin) == 0) {
      return m->files[i];
    }
  }
  char **nf = realloc(m->files, ((size_t)m->nfiles + 1) * sizeof *nf);
  if (!nf) {
    return NULL;
  }
  m->files = nf;
  size_t len = strlen(origin) + 1;
  m->files[m->nfiles] = malloc(len);
  if (!m->files[m->nfiles]) {
    return NULL;
  }
  memcpy(m->files[m->nfiles], origin, len);
  return m->files[m->nfiles++];
}

void ddh_model_free(ddh_model *m) {
  if (!m) {
    return;
  }
  for (int i = 0; i < m->nfiles; i++) {
    free(m->files[i]);
  }
  free(m->files);
  for (int i = 0; i < m->ntables; i++) {
    free(m->tables[i].t);
    free(m->tables[i].v);
  }
  free(m->tables);
  for (int i = 0; i < m->ncurves; i++) {
    free(m->curves[i].t);
    free(m->curves[i].v);
  }
  free(m->curves);
  free(m->breaks);
  free(m->node);
  free(m->comp);
  free(m->drives);
  free(m->zone);
  free(m->order);
  free(m->driven);
  free(m->samplers);
  for (int k = 0; k < 3; k++) {
    free((void *)m->pass[k]);
  }
  free(m->x0);
  free(m->xnom);
  free(m->yname);
  free(m->yunit);
  free(m->qname);
  free(m->qkind);
  free(m->heat_q);
  free(m->oil_list);
  free(m->node_th);
  ddh_jstruct_free(&m->jac);
  free(m);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* one scenario table -> SI, times strictly increasing */
static ddh_status read_table(const ddh_spec *s, const spec_entry *e, const ddh_param *p,
                             ddh_table *tb, ddh_error *err) {
  char at[600];
  where(e, &s->sec[SEC_SCENARIO], at, sizeof at);
  if (e->text || e->nrows < 1) {
    return ddh_fail(err, DDH_ERR_UNIT, "%s: scenario.%s: expected a table [[time, value], ...]",
                    at, e->key);
  }
  tb->n = e->nrows;
  tb->period = 0.0;
  tb->t = malloc((size_t)e->nrows * sizeof(double));
  tb->v = malloc((size_t)e->nrows * sizeof(double));
  if (!tb->t || !tb->v) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  static const ddh_param tcol = {"time", P_REAL, 0, "s", "s", 0, 0, 1e7, 0, "table time"};
  for (int r = 0; r < e->nrows; r++) {
    char owner[80];
    snprintf(owner, sizeof owner, "scenario.%s[%d]", e->key, r + 1);
    ddh_status st = parse_real(s->units, &tcol, e, e->cells[2 * r], at, owner, &tb->t[r], err);
    /* a speed is written with its unit: a bare 1000 would be 1000 rad/s (9549 rpm) */
    double bare;
    const char *end;
    if (!st && !s->flat && (p->flags & PF_ANGLE) &&
        ddh_parse_number(e->cells[2 * r + 1], &bare, &end) &&
        *end == 0 && bare != 0) {
      st = ddh_fail(err, DDH_ERR_UNIT,
                    "%s: scenario.%s: row %d: \"%s\" has no unit; write %s rpm or %s rad/s", at,
                    e->key, r + 1, e->cells[2 * r + 1], e->cells[2 * r + 1], e->cells[2 * r + 1]);
    }
    if (!st) {
      st = parse_real(s->units, p, e, e->cells[2 * r + 1], at, owner, &tb->v[r], err);
    }
    if (st) {
      return st;
    }
    if (r > 0 && !(tb->t[r] > tb->t[r - 1])) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: scenario.%s: row %d: time %s must be later than the row before", at,
                      e->key, r + 1, e->cells[2 * r]);
    }
  }
  return DDH_OK;
}

/* the units of column col (0: x, 1: y) of a curve's "x|y" unit strings */
void ddh_curve_column(const ddh_param *p, int col, ddh_param *out, char *si, char *shown,
                      size_t n) {
  const char *src[2] = {p->si, p->shown};
  char *dst[2] = {si, shown};
  for (int k = 0; k < 2; k++) {
    const char *bar = strchr(src[k], '|');
    size_t len = bar ? (size_t)(bar - src[k]) : strlen(src[k]);
    const char *from = col == 0 || !bar ? src[k] : bar + 1;
    snprintf(dst[k], n, "%.*s", col == 0 ? (int)len : (int)strlen(from), from);
  }
  *out = *p;
  out->name = col == 0 ? "x" : "y"; /* messages name the row and the column */
  out->kind = P_REAL;
  out->si = si;
  out->shown = shown;
  if (col == 0) { /* x: any finite value; the component checks its range */
    out->lo = -1e300;
    out->hi = 1e300;
    out->flags &= ~(PF_LOX | PF_HIX);
  }
}

/* the fluid's viscosity at two temperatures, [[T1, nu1], [T2, nu2]]: Walther's relation
 * through them, and the viscosity at the fluid's temperature */
static ddh_status fluid_viscosity_points(const ddh_spec *s, ddh_fluid *f, ddh_error *err) {
  const spec_block *b = &s->sec[SEC_FLUID];
  const spec_entry *e = b->name ? ddh_spec_find(b, "viscosity") : NULL;
  f->walther = false;
  char at[600];
  if (f->grade > 0 || !isnan(f->vi)) {
    /* an ISO VG grade with its viscosity index: 40 and 100 degC, then as two points */
    const spec_entry *g = ddh_spec_find(b, f->grade > 0 ? "grade" : "viscosity_index");
    where(g, b, at, sizeof at);
    if (f->grade == 0) {
      return ddh_fail(err, DDH_ERR_KEY,
                      "%s: fluid.viscosity_index: give it with an ISO grade (grade: VG46)", at);
    }
    if (e) {
      return ddh_fail(err, DDH_ERR_KEY,
                      "%s: fluid: grade and viscosity both given; give one of them", at);
    }
    double vi = isnan(f->vi) ? 100.0 : f->vi, nu40 = ddh_grade_viscosity(f->grade);
    double nu100 = ddh_viscosity_at_100(nu40, vi);
    if (isnan(nu100)) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: fluid: grade VG%.4g with viscosity_index %g puts the viscosity at "
                      "100 degC outside 2..30 cSt, the part of ASTM D2270's table ddh holds; give "
                      "two points instead (viscosity: [[T, nu], [T, nu]])",
                      at, nu40 * 1e6, vi);
    }
    f->walther = true;
    ddh_walther_fit(313.15, nu40, 373.15, nu100, &f->walther_a, &f->walther_b);
    f->viscosity = ddh_fluid_viscosity(f, f->temperature);
    return DDH_OK;
  }
  if (!e || e->text) {
    return DDH_OK;
  }
  where(e, b, at, sizeof at);
  if (e->nrows != 2) {
    return ddh_fail(err, DDH_ERR_UNIT,
                    "%s: fluid.viscosity: a value, or two points [[T, nu], [T, nu]] (got %d "
                    "rows): Walther's relation has two coefficients",
                    at, e->nrows);
  }
  const ddh_param *pv = NULL, *pt = NULL;
  for (int i = 0; i < ddh_fluid_nparams; i++) {
    pv = strcmp(ddh_fluid_params[i].name, "viscosity") == 0 ? &ddh_fluid_params[i] : pv;
    pt = strcmp(ddh_fluid_params[i].name, "temperature") == 0 ? &ddh_fluid_params[i] : pt;
  }
  double t[2], nu[2];
  for (int r = 0; r < 2; r++) {
    char owner[64];
    snprintf(owner, sizeof owner, "fluid.viscosity[%d]", r + 1);
    ddh_status st = parse_real(s->units, pt, e, e->cells[2 * r], at, owner, &t[r], err);
    st = st ? st : parse_real(s->units, pv, e, e->cells[2 * r + 1], at, owner, &nu[r], err);
    if (st) {
      return st;
    }
  }
  if (!(fabs(t[1] - t[0]) >= 1.0) || (t[1] - t[0]) * (nu[1] - nu[0]) >= 0) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: fluid.viscosity: [[%s, %s], [%s, %s]]: two temperatures at least 1 K "
                    "apart, the viscosity lower at the higher one",
                    at, e->cells[0], e->cells[1], e->cells[2], e->cells[3]);
  }
  f->walther = true;
  ddh_walther_fit(t[0], nu[0], t[1], nu[1], &f->walther_a, &f->walther_b);
  f->viscosity = ddh_fluid_viscosity(f, f->temperature);
  return DDH_OK;
}

/* a component's curves (P_CURVE) from its block into m->curves */
static ddh_status component_curves(const ddh_spec *s, ddh_model *m, const spec_block *b,
                                   ddh_comp *c, ddh_error *err) {
  char at[600];
  for (int k = 0; k < c->type->npar; k++) {
    const ddh_param *p = &c->type->par[k];
    if (p->kind != P_CURVE) {
      continue;
    }
    int *slot = (int *)((char *)&c->u + p->off);
    *slot = -1;
    const spec_entry *e = ddh_spec_find(b, p->name);
    where(e, b, at, sizeof at);
    if (!e) {
      if (p->flags & PF_REQ) {
        return ddh_fail(err, DDH_ERR_KEY, "%s: %s: missing key \"%s\" (%s, rows [[x, y], ...] in %s)",
                        at, c->name, p->name, p->doc, p->shown);
      }
      continue;
    }
    if (e->text || e->nrows < 2) {
      return ddh_fail(err, DDH_ERR_UNIT,
                      "%s: %s.%s: expected a curve of two rows or more, [[x, y], ...] in %s", at,
                      c->name, p->name, p->shown);
    }
    ddh_table *nc = realloc(m->curves, (size_t)(m->ncurves + 1) * sizeof *nc);
    if (!nc) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    m->curves = nc;
    ddh_table *tb = &m->curves[m->ncurves++];
    tb->n = e->nrows;
    tb->period = 0.0;
    tb->t = malloc((size_t)e->nrows * sizeof(double));
    tb->v = malloc((size_t)e->nrows * sizeof(double));
    if (!tb->t || !tb->v) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    ddh_param col[2];
    char si[2][64], shown[2][64];
    for (int j = 0; j < 2; j++) {
      ddh_curve_column(p, j, &col[j], si[j], shown[j], sizeof si[j]);
    }
    for (int r = 0; r < e->nrows; r++) {
      char owner[160];
      snprintf(owner, sizeof owner, "%s.%s[%d]", c->name, p->name, r + 1);
      ddh_status st = parse_real(s->units, &col[0], e, e->cells[2 * r], at, owner, &tb->t[r], err);
      st = st ? st : parse_real(s->units, &col[1], e, e->cells[2 * r + 1], at, owner, &tb->v[r], err);
      if (st) {
        return st;
      }
      if (r > 0 && !(tb->t[r] > tb->t[r - 1])) {
        return ddh_fail(err, DDH_ERR_RANGE, "%s: %s.%s: row %d: %s must be above the row before",
                        at, c->name, p->name, r + 1, e->cells[2 * r]);
      }
    }
    *slot = m->ncurves - 1;
  }
  return DDH_OK;
}

static ddh_status scenario_tables(const ddh_spec *s, ddh_model *m, ddh_error *err) {
  const spec_block *b = &s->sec[SEC_SCENARIO];
  int nmotors = 0, only = -1;
  for (int i = 0; i < m->ncomps; i++) {
    if (m->comp[i].type->roles & DDH_ROLE_MOTOR) {
      nmotors++;
      only = i;
      m->comp[i].u.pmsm.table_speed = -1;
      m->comp[i].u.pmsm.table_torque = -1;
    }
  }
  m->tables = calloc((size_t)b->n + 1, sizeof *m->tables);
  if (!m->tables) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  char at[600];
  for (int k = 0; k < b->n; k++) {
    const spec_entry *e = &b->e[k];
    int kind = -1;
    const char *rest = NULL;
    if (strncmp(e->key, "motor_speed", 11) == 0) {
      kind = 0;
      rest = e->key + 11;
    } else if (strncmp(e->key, "motor_torque", 12) == 0) {
      kind = 1;
      rest = e->key + 12;
    } else {
      /* a drive's commands: position, velocity, homing (the only drive) or KEY.DRIVE */
      static const char *const ckeys[] = {"position", "velocity", "homing"};
      for (int j = 0; j < 3; j++) {
        size_t kl = strlen(ckeys[j]);
        if (strncmp(e->key, ckeys[j], kl) || (e->key[kl] && e->key[kl] != '.')) {
          continue;
        }
        where(e, b, at, sizeof at);
        int di = -1;
        if (e->key[kl] == '.') {
          di = ddh_model_component_index(m, e->key + kl + 1);
          if (di < 0 || !(m->comp[di].type->roles & DDH_ROLE_DRIVE)) {
            return ddh_fail(err, DDH_ERR_KEY, "%s: scenario.%s: \"%s\" is not a drive", at, e->key,
                            e->key + kl + 1);
          }
        } else if (m->ndrives == 1) {
          di = m->drives[0];
        } else {
          return ddh_fail(err, DDH_ERR_KEY,
                          "%s: scenario.%s: the model has %d drives; name one as %s.NAME", at,
                          e->key, m->ndrives, e->key);
        }
        ddh_status st = read_table(s, e, &ddh_scenario_params[4 + j], &m->tables[m->ntables], err);
        m->ntables++;
        if (st) {
          return st;
        }
        ddh_drive *dr = &m->comp[di].u.drive;
        int *slot = j == 0 ? &dr->table_pos : (j == 1 ? &dr->table_vel : &dr->table_home);
        if (*slot >= 0) {
          return ddh_fail(err, DDH_ERR_KEY, "%s: scenario.%s: drive \"%s\" has that table already",
                          at, e->key, m->comp[di].name);
        }
        *slot = m->ntables - 1;
        if (dr->table_pos >= 0 && dr->table_vel >= 0) {
          return ddh_fail(err, DDH_ERR_KEY,
                          "%s: scenario: give drive \"%s\" position or velocity commands, not "
                          "both",
                          s->path, m->comp[di].name);
        }
      }
      continue;
    }
    where(e, b, at, sizeof at);
    int mi = -1;
    if (rest[0] == 0) {
      if (nmotors != 1) {
        return ddh_fail(err, DDH_ERR_KEY,
                        "%s: scenario.%s: the model has %d pmsm motors; name one as %s.NAME", at,
                        e->key, nmotors, e->key);
      }
      mi = only;
    } else if (rest[0] == '.') {
      mi = ddh_model_component_index(m, rest + 1);
      if (mi < 0 || !(m->comp[mi].type->roles & DDH_ROLE_MOTOR)) {
        return ddh_fail(err, DDH_ERR_KEY, "%s: scenario.%s: \"%s\" is not a pmsm component", at,
                        e->key, rest + 1);
      }
    } else {
      continue; /* apply() reports the unknown key */
    }
    const ddh_param *p = &ddh_scenario_params[2 + kind];
    ddh_status st = read_table(s, e, p, &m->tables[m->ntables], err);
    m->ntables++;
    if (st) {
      return st;
    }
    ddh_pmsm *pm = &m->comp[mi].u.pmsm;
    const ddh_table *tb = &m->tables[m->ntables - 1];
    for (int r = 0; kind == 0 && r < tb->n; r++) {
      if (fabs(tb->v[r]) > pm->speed_max * (1 + 1e-12)) {
        return ddh_fail(err, DDH_ERR_RANGE,
                        "%s: scenario.%s: row %d: %s is beyond %s.max_speed (%.6g rpm); the "
                        "motor would run at its limit instead",
                        at, e->key, r + 1, e->cells[2 * r + 1], m->comp[mi].name,
                        pm->speed_max * 30 / DDH_PI);
      }
    }
    int *slot = kind == 0 ? &pm->table_speed : &pm->table_torque;
    if (pm->table_speed >= 0 || pm->table_torque >= 0) {
      return ddh_fail(err, DDH_ERR_KEY,
                      "%s: scenario.%s: motor \"%s\" already has a speed or torque table", at,
                      e->key, m->comp[mi].name);
    }
    *slot = m->ntables - 1;
  }
  /* a repeated scenario: its tables start over every cycle, and the run is their repeats */
  const double cyc = m->scen.duration;
  const int reps = (int)m->scen.repeat;
  if (m->scen.repeat != (double)reps) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: scenario.repeat: %.10g is not a whole number",
                    m->path, m->scen.repeat);
  }
  m->scen.cycle = cyc;
  m->scen.duration = cyc * reps;
  for (int i = 0; i < m->ntables && reps > 1; i++) {
    m->tables[i].period = cyc;
  }
  /* breakpoints: every table time inside the run (in every cycle, and the cycles' starts),
   * and the onsets of physical faults */
  long nb = DDH_BREAKS_MAX * (long)m->ncomps + reps;
  for (int i = 0; i < m->ntables; i++) {
    nb += (long)m->tables[i].n * reps;
  }
  m->breaks = malloc((size_t)(nb + 1) * sizeof(double));
  if (!m->breaks) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int k = 0; k < reps; k++) {
    if (k > 0) {
      m->breaks[m->nbreaks++] = k * cyc;
    }
    for (int i = 0; i < m->ntables; i++) {
      for (int j = 0; j < m->tables[i].n; j++) {
        double t = m->tables[i].t[j];
        if (t > 0 && t < cyc) {
          m->breaks[m->nbreaks++] = k * cyc + t;
        }
      }
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    double tb[DDH_BREAKS_MAX];
    int n = c->type->breaks ? c->type->breaks(m, c, tb) : 0;
    for (int k = 0; k < n && k < DDH_BREAKS_MAX; k++) {
      if (tb[k] > 0 && tb[k] < m->scen.duration) { /* NaN: no fault */
        m->breaks[m->nbreaks++] = tb[k];
      }
    }
  }
  qsort(m->breaks, (size_t)m->nbreaks, sizeof(double), cmp_double);
  int u = 0;
  for (int i = 0; i < m->nbreaks; i++) {
    if (u == 0 || m->breaks[i] > m->breaks[u - 1]) {
      m->breaks[u++] = m->breaks[i];
    }
  }
  m->nbreaks = u;
  return DDH_OK;
}

/* The effective force of cylinder cyl's load at extension x, the other cylinders at their
 * initial extensions, at rest (the initial equilibrium; sizing). */
double ddh_load_force(const ddh_model *m, int cyl, double xext) {
  const ddh_comp *cy = &m->comp[cyl];
  const int load = cy->u.cylinder.load;
  const ddh_comp *lc = &m->comp[load];
  double *x = calloc((size_t)m->nx + 1, sizeof(double));
  double *lm = calloc((size_t)m->ncomps, sizeof(double));
  double *ldm = calloc((size_t)m->ncomps, sizeof(double));
  double *lf = calloc((size_t)m->ncomps, sizeof(double));
  double f = NAN;
  if (x && lm && ldm && lf) {
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *o = &m->comp[i];
      if (o->type->roles & DDH_ROLE_CYLINDER) {
        x[o->x + DDH_CYL_POSITION] = o->u.cylinder.x0;
      }
    }
    x[cy->x + DDH_CYL_POSITION] = xext;
    ddh_work w;
    memset(&w, 0, sizeof w);
    w.lm = lm;
    w.ldm = ldm;
    w.lf = lf;
    lc->type->eval(m, lc, 0.0, x, NULL, &w);
    f = lf[(lc->type->roles & DDH_ROLE_MECHANISM) ? cyl : load];
  }
  free(x);
  free(lm);
  free(ldm);
  free(lf);
  return f;
}

static ddh_status initial_pressures(ddh_model *m, ddh_error *err) {
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].fixed) {
      m->node[i].p0 = m->node[i].p_fixed;
    }
  }
  /* static equilibrium first (cylinders carrying their loads), then what follows from it */
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *c = &m->comp[i];
      ddh_status st = c->type->equilibrium ? c->type->equilibrium(m, c, pass, err) : DDH_OK;
      if (st) {
        return st;
      }
    }
  }
  for (int i = 0; i < m->nnodes; i++) {
    if (isnan(m->node[i].p0) && m->node[i].domain == DDH_DOMAIN_HYDRAULIC) {
      return ddh_fail(err, DDH_ERR_KEY,
                      "%s:%d: node %s: missing key \"initial_pressure\" (only cylinder chambers "
                      "can be found from equilibrium)",
                      m->node[i].file, m->node[i].line, m->node[i].name);
    }
  }
  return DDH_OK;
}

/* The evaluation order, from the netlist: what a component provides is evaluated before
 * what uses it. A component on a driven shaft applies its torque there, and the shaft's
 * driver (a gearbox) passes their sum on to its input, so it comes after them; a load
 * (P_LOAD) provides its mass and force, so it is evaluated before its cylinder or boom.
 * (The kinematic pass, `pre`, runs in the reverse order.) Ties go by position in the file.
 * A cycle is refused. */
/* the ordering constraint reference k of component b makes: from before to; false if none */
static bool order_edge(const ddh_model *m, int b, int k, int *from, int *to) {
  const ddh_comp *c = &m->comp[b];
  const ddh_param *p = &c->type->par[k];
  int idx = ddh_comp_ref(c, p);
  if (idx < 0) {
    return false;
  }
  if (p->kind == P_NODE || p->kind == P_SHAFT) {
    int drv = m->node[idx].driver;
    *from = b;
    *to = drv;
    return drv >= 0 && drv != b;
  }
  *from = idx;
  *to = b;
  return p->kind == P_LOAD && idx != b;
}

/* a binary min-heap of component indices */
static void heap_push(int *h, int *n, int v) {
  int i = (*n)++;
  h[i] = v;
  while (i > 0 && h[(i - 1) / 2] > h[i]) {
    int p = (i - 1) / 2, t = h[p];
    h[p] = h[i];
    h[i] = t;
    i = p;
  }
}

static int heap_pop(int *h, int *n) {
  int top = h[0];
  h[0] = h[--*n];
  for (int i = 0;;) {
    int l = 2 * i + 1, r = l + 1, s = i;
    s = l < *n && h[l] < h[s] ? l : s;
    s = r < *n && h[r] < h[s] ? r : s;
    if (s == i) {
      break;
    }
    int t = h[s];
    h[s] = h[i];
    h[i] = t;
    i = s;
  }
  return top;
}

static ddh_status eval_order(ddh_model *m, ddh_error *err) {
  const int n = m->ncomps;
  m->order = malloc((size_t)(n + 1) * sizeof(int));
  int *indeg = calloc((size_t)n + 1, sizeof *indeg);
  int *outptr = calloc((size_t)n + 2, sizeof *outptr); /* edges from each component */
  int *heap = malloc((size_t)(n + 1) * sizeof *heap);
  int nedges = 0;
  for (int b = 0; b < n; b++) {
    for (int k = 0, from, to; k < m->comp[b].type->npar; k++) {
      if (order_edge(m, b, k, &from, &to)) {
        outptr[from + 1]++;
        nedges++;
      }
    }
  }
  int *outto = malloc(((size_t)nedges + 1) * sizeof *outto), *fill = NULL;
  ddh_status st = m->order && indeg && outptr && heap && outto
                      ? DDH_OK
                      : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  if (!st) {
    for (int i = 0; i < n; i++) {
      outptr[i + 1] += outptr[i];
    }
    fill = malloc(((size_t)n + 1) * sizeof *fill);
    st = fill ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (!st) {
    memcpy(fill, outptr, (size_t)n * sizeof *fill);
    for (int b = 0; b < n; b++) {
      for (int k = 0, from, to; k < m->comp[b].type->npar; k++) {
        if (order_edge(m, b, k, &from, &to)) {
          outto[fill[from]++] = to;
          indeg[to]++;
        }
      }
    }
  }
  /* Kahn's algorithm, the lowest index first among the ready (a heap: n log n) */
  int nheap = 0, placed = 0;
  for (int i = 0; !st && i < n; i++) {
    if (indeg[i] == 0) {
      heap_push(heap, &nheap, i);
    }
  }
  while (!st && nheap > 0) {
    int next = heap_pop(heap, &nheap);
    m->order[placed++] = next;
    for (int z = outptr[next]; z < outptr[next + 1]; z++) { /* release what waits for it */
      if (--indeg[outto[z]] == 0) {
        heap_push(heap, &nheap, outto[z]);
      }
    }
  }
  for (int i = 0; !st && placed < n && i < n; i++) {
    if (indeg[i] > 0) {
      st = ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s: its shafts or load references go round in a circle", m->comp[i].file,
                    m->comp[i].line, m->comp[i].name);
    }
  }
  free(indeg);
  free(outptr);
  free(heap);
  free(outto);
  free(fill);
  return st;
}

/* A channel's SI unit (UDUNITS syntax) from its column suffix: '_' stands for '/', Nm is
 * N.m and kgm2 kg.m2: m3_s -> m3/s, Nm -> N.m, 1 -> 1. The one conversion; vars.c uses it
 * too. */
void ddh_chan_unit(const char *suffix, char *out, size_t n) {
  snprintf(out, n, "%s",
           strcmp(suffix, "Nm") == 0 ? "N.m" : (strcmp(suffix, "kgm2") == 0 ? "kg.m2" : suffix));
  for (char *q = out; *q; q++) {
    *q = *q == '_' ? '/' : *q;
  }
}

static ddh_status layout(ddh_model *m, ddh_error *err) {
  ddh_status st = eval_order(m, err);
  if (st) {
    return st;
  }
  m->samplers = malloc(((size_t)m->ncomps + 1) * sizeof *m->samplers);
  if (!m->samplers) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  m->nsamplers = 0;
  for (int j = 0; j < m->ncomps; j++) {
    const ddh_ctype *t = m->comp[j].type;
    if (t->sample && t->period(&m->comp[j]) > 0.0) { /* (a pmsm's current loop: if sampled) */
      m->samplers[m->nsamplers++] = j;
    }
  }
  for (int k = 0; k < 3; k++) { /* the passes' lists: pre, eval, post */
    m->pass[k] = malloc(((size_t)m->ncomps + 1) * sizeof *m->pass[k]);
    if (!m->pass[k]) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    m->npass[k] = 0;
    for (int j = 0; j < m->ncomps; j++) {
      const ddh_comp *c = &m->comp[m->order[k == 0 ? m->ncomps - 1 - j : j]];
      bool has = k == 0 ? c->type->pre != NULL : k == 1 ? c->type->eval != NULL
                                                          : c->type->post != NULL;
      if (has) {
        m->pass[k][m->npass[k]++] = c;
      }
    }
  }
  int nx = 0, nq = 0, ny = 0, ns = 0, nr = 0, nrat = 0;
  m->nthermal = 0;
  for (int i = 0; i < m->nnodes; i++) { /* a tank's node and a driven shaft have no state */
    bool state = !m->node[i].fixed && m->node[i].kin_from < 0;
    bool thermal = m->node[i].domain == DDH_DOMAIN_THERMAL; /* an ambient's heat is booked */
    m->node[i].x = state ? nx++ : -1;
    m->node[i].q = state || thermal ? nq++ : -1;
    m->nthermal += thermal;
  }
  int ynode = 2 * m->nnodes; /* per node: pressure, oil mass */
  ny = ynode;
  /* states, ledger items and outputs in the order of the model file */
  for (int k = 0; k < m->ncomps; k++) {
    ddh_comp *c = &m->comp[k];
    c->x = nx;
    c->nx = c->type->nx_of ? c->type->nx_of(m, c) : c->type->nx;
    nx += c->nx;
    c->q = nq;
    nq += c->type->nq;
    c->y = ny;
    ny += c->type->ny;
    c->s = ns;
    ns += c->type->nscratch;
    c->r = nr;
    nr += c->type->nroots;
    c->rt = nrat;
    nrat += c->type->nrat;
    c->ds = m->nds;
    m->nds += c->type->nds;
  }
  m->nrat = nrat;
  m->nx = nx;
  m->nq = nq;
  m->nyall = ny;
  m->ny = ny - ynode;
  m->ns = ns;
  m->nr = nr;
  m->x0 = calloc((size_t)nx + 1, sizeof(double));
  m->xnom = calloc((size_t)nx + 1, sizeof(double));
  m->yname = calloc((size_t)ny + 1, sizeof *m->yname);
  m->yunit = calloc((size_t)ny + 1, sizeof *m->yunit);
  m->qname = calloc((size_t)nq + 1, sizeof *m->qname);
  m->qkind = calloc((size_t)nq + 1, sizeof *m->qkind);
  if (!m->x0 || !m->xnom || !m->yname || !m->yunit || !m->qname || !m->qkind) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; i < m->nnodes; i++) {
    const ddh_node *n = &m->node[i];
    const ddh_domain *dm = &ddh_domains[n->domain];
    /* per node two channels: pressure and oil mass, voltage and net current, or speed and
     * net torque */
    for (int k = 0; k < 2; k++) {
      snprintf(m->yname[k * m->nnodes + i], sizeof m->yname[0], "%s.%s_%s", n->name, dm->chan[k],
               dm->unit[k]);
      ddh_chan_unit(dm->unit[k], m->yunit[k * m->nnodes + i], sizeof m->yunit[0]);
    }
    if (n->x >= 0) {
      m->x0[n->x] = n->domain == DDH_DOMAIN_DC           ? n->v0
                    : n->domain == DDH_DOMAIN_ROTATIONAL ? (isnan(n->w0) ? 0.0 : n->w0)
                    : n->domain == DDH_DOMAIN_THERMAL    ? (isnan(n->t0) ? 293.15 : n->t0)
                                                         : n->p0;
      m->xnom[n->x] = n->domain == DDH_DOMAIN_HYDRAULIC ? m->solver.atol_pressure
                      : n->domain == DDH_DOMAIN_THERMAL ? 1.0
                                                        : 10.0;
    }
    if (n->q >= 0) { /* heat is not part of the energy balance: the losses are its source */
      snprintf(m->qname[n->q], sizeof m->qname[0], "%s.%s", n->name, dm->store);
      m->qkind[n->q] = n->domain == DDH_DOMAIN_THERMAL ? EQ_INFO : EQ_STORE;
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    for (int j = 0; j < c->type->ny; j++) {
      snprintf(m->yname[c->y + j], sizeof m->yname[0], "%s.%s_%s", c->name, c->type->y[j].name,
               c->type->y[j].unit);
      ddh_chan_unit(c->type->y[j].unit, m->yunit[c->y + j], sizeof m->yunit[0]);
    }
    for (int j = 0; j < c->type->nq; j++) {
      snprintf(m->qname[c->q + j], sizeof m->qname[0], "%s.%s", c->name, c->type->q[j].name);
      m->qkind[c->q + j] = c->type->q[j].kind;
    }
    if (c->type->kinds) {
      c->type->kinds(m, c, m->qkind + c->q);
    }
    for (int j = 0; j < c->nx; j++) {
      m->xnom[c->x + j] = c->type->xnom[j];
    }
    if (c->type->init) {
      c->type->init(m, c, m->x0);
    }
  }
  /* the right-hand side's lists: every loss item with the thermal node it heats, the
   * thermal nodes whose temperature some oil has, the hydraulic nodes linked to one */
  int nh = 0;
  for (int i = 0; i < m->ncomps; i++) {
    nh += m->comp[i].heat >= 0 ? m->comp[i].type->nq : 0;
  }
  m->heat_q = malloc(((size_t)nh + 1) * 3 * sizeof *m->heat_q);
  m->oil_list = malloc(((size_t)m->nnodes + 1) * 2 * sizeof *m->oil_list);
  if (!m->heat_q || !m->oil_list) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  /* the components without a post pass first: their losses are known before the nodes'
   * equations (the oil's thermal expansion needs the temperatures' rates there) */
  m->nheat_q = 0;
  for (int pass = 0; pass < 2; pass++) {
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *c = &m->comp[i];
      for (int j = 0; c->heat >= 0 && (c->type->post != NULL) == (pass == 1) && j < c->type->nq;
           j++) {
        if (m->qkind[c->q + j] != EQ_LOSS) {
          continue;
        }
        int *r = m->heat_q + 3 * m->nheat_q; /* a new run, or the last extended */
        if (m->nheat_q > (pass == 1 ? m->nheat_pre : 0) && r[-3] + r[-2] == c->q + j &&
            r[-1] == c->heat) {
          r[-2]++;
        } else {
          r[0] = c->q + j;
          r[1] = 1;
          r[2] = c->heat;
          m->nheat_q++;
        }
      }
    }
    m->nheat_pre = pass == 0 ? m->nheat_q : m->nheat_pre;
  }
  m->fluid.thermal_props = (m->fluid.expansion != 0.0 || m->fluid.bulk_tc != 0.0) && m->noil > 0;
  m->noil_th = 0;
  for (int i = 0; i < m->nnodes; i++) {
    ddh_node *n = &m->node[i];
    if (n->domain == DDH_DOMAIN_THERMAL && n->oil) {
      m->oil_list[m->noil_th++] = i;
      n->nu_held = n->fixed ? ddh_fluid_viscosity(&m->fluid, n->p_fixed) : NAN;
    }
  }
  int k = m->noil_th;
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_HYDRAULIC && m->node[i].thermal >= 0) {
      m->oil_list[k++] = i;
    }
  }
  /* the heat the oil carries between two thermal nodes: only where two hydraulic nodes
   * name different ones (else every flow's check would be for nothing) */
  int th0 = -1;
  bool carries = false;
  for (int i = 0; i < m->nnodes; i++) {
    int th = m->node[i].domain == DDH_DOMAIN_HYDRAULIC ? m->node[i].thermal : -1;
    carries = carries || (th >= 0 && th0 >= 0 && th != th0);
    th0 = th >= 0 ? th : th0;
  }
  if (carries) {
    m->node_th = malloc((size_t)m->nnodes * sizeof *m->node_th);
    if (!m->node_th) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < m->nnodes; i++) {
      m->node_th[i] = m->node[i].domain == DDH_DOMAIN_HYDRAULIC ? m->node[i].thermal : -1;
    }
  }
  return DDH_OK;
}

/* the first key given to node n that belongs to another domain, or -1 */
static int foreign_key(const ddh_node *n) {
  for (int k = 0; k < ddh_node_nparams && k < (int)sizeof n->given; k++) {
    int kd = ddh_node_param_domain[k];
    if (n->given[k] && kd >= 0 && kd != n->domain) {
      return k;
    }
  }
  return -1;
}

/* the index of c's own shaft port (PF_SHAFTNODE), -1 if it has none */
static int shaft_port(const ddh_comp *c) {
  for (int k = 0; k < c->type->npar; k++) {
    if (c->type->par[k].flags & PF_SHAFTNODE) {
      return k;
    }
  }
  return -1;
}

/* Each component's own shaft (a PF_SHAFTNODE port) that the file leaves out gets a
 * rotational node, COMPONENT_shaft, so that a model of one motor and its pumps needs no
 * shaft node written out. Then every node's shaft fields start free. */
static ddh_status shaft_nodes(ddh_model *m, ddh_error *err) {
  int extra = 0;
  for (int i = 0; i < m->ncomps; i++) {
    int k = shaft_port(&m->comp[i]);
    extra += k >= 0 && ddh_comp_ref(&m->comp[i], &m->comp[i].type->par[k]) < 0;
  }
  if (extra > 0) {
    ddh_node *nn = realloc(m->node, (size_t)(m->nnodes + extra) * sizeof *nn);
    if (!nn) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    m->node = nn;
  }
  for (int i = 0; i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    int k = shaft_port(c);
    if (k < 0 || ddh_comp_ref(c, &c->type->par[k]) >= 0) {
      continue;
    }
    ddh_node *n = &m->node[m->nnodes];
    memset(n, 0, sizeof *n);
    int len = snprintf(n->name, sizeof n->name, "%s_shaft", c->name);
    for (int j = 0; j < m->nnodes + m->ncomps; j++) {
      if (!strcmp(j < m->nnodes ? m->node[j].name : m->comp[j - m->nnodes].name, n->name)) {
        return ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s: its shaft would be node \"%s\", which the model has already; "
                        "name the shaft with %s: or rename the other",
                        c->file, c->line, c->name, n->name, c->type->par[k].name);
      }
    }
    if (len >= (int)sizeof n->name) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: the name is too long for its shaft's",
                      c->file, c->line, c->name);
    }
    n->line = c->line;
    n->file = c->file;
    n->domain = DDH_DOMAIN_ROTATIONAL;
    n->volume = n->p0 = n->wall_modulus = n->capacitance = n->v0 = n->inertia = n->w0 = NAN;
    *(int *)((char *)&c->u + c->type->par[k].off) = m->nnodes++;
  }
  for (int i = 0; i < m->nnodes; i++) {
    ddh_node *n = &m->node[i];
    n->driver = n->kin_from = -1;
    n->kin_ratio = 1.0;
    n->j_total = isnan(n->inertia) ? 0.0 : n->inertia;
  }
  return DDH_OK;
}

/* Shaft references (P_SHAFT) become node indices: a rotational node named as such, or the
 * shaft node of the component named (a pmsm's, a gearbox's output). */
static ddh_status resolve_shafts(ddh_model *m, ddh_error *err) {
  for (int i = 0; i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    for (int k = 0; k < c->type->npar; k++) {
      const ddh_param *p = &c->type->par[k];
      int *v = p->kind == P_SHAFT ? (int *)((char *)&c->u + p->off) : NULL;
      if (!v || *v == -1) {
        continue;
      }
      if (*v <= -2) {
        *v = -2 - *v;
        continue;
      }
      const ddh_comp *t = &m->comp[*v];
      int tk = (t->type->roles & DDH_ROLE_SHAFT) ? shaft_port(t) : -1;
      if (tk < 0) {
        return ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s.%s: \"%s\" is a %s; a shaft is a pmsm or a gearbox, or a "
                        "rotational node",
                        c->file, c->line, c->name, p->name, t->name, t->type->name);
      }
      *v = ddh_comp_ref(t, &t->type->par[tk]);
    }
  }
  return DDH_OK;
}

/* What turns with each shaft: the components' attach hooks add their inertias to their
 * shafts, then each driven shaft's total is reflected onto its source (through the ratio
 * squared), the farthest from a free shaft first. A chain of drives that closes on itself
 * is refused, and so is a free shaft with nothing to turn. */
static ddh_status shaft_inertias(ddh_model *m, ddh_error *err) {
  const int nn = m->nnodes;
  int *depth = malloc(((size_t)nn + 1) * sizeof *depth);
  if (!depth) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  int deepest = 0;
  ddh_status st = DDH_OK;
  for (int i = 0; i < nn && !st; i++) {
    int d = 0;
    for (int j = i; m->node[j].kin_from >= 0 && d <= nn; j = m->node[j].kin_from) {
      d++;
    }
    if (d > nn) {
      st = ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: shaft %s: the gearboxes driving it go round in a circle", m->node[i].file,
                    m->node[i].line, m->node[i].name);
    }
    depth[i] = d;
    deepest = d > deepest ? d : deepest;
  }
  for (int i = 0; !st && i < m->ncomps; i++) {
    if (m->comp[i].type->attach) {
      m->comp[i].type->attach(m, &m->comp[i]);
    }
  }
  m->driven = st ? NULL : malloc(((size_t)nn + 1) * sizeof *m->driven);
  if (!st && !m->driven) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  m->ndriven = 0;
  for (int d = deepest; !st && d > 0; d--) {
    for (int i = 0; i < nn; i++) {
      ddh_node *n = &m->node[i];
      if (depth[i] == d) {
        m->node[n->kin_from].j_total += n->j_total / (n->kin_ratio * n->kin_ratio);
        m->driven[m->ndriven++] = i; /* (rhs.c reflects a varying inertia in this order) */
      }
    }
  }
  for (int i = 0; !st && i < nn; i++) {
    const ddh_node *n = &m->node[i];
    if (n->domain == DDH_DOMAIN_ROTATIONAL && n->kin_from < 0 && !(n->j_total > 0.0)) {
      st = ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: shaft %s has no inertia: give it inertia, or turn a motor, pump or "
                    "gearbox with inertia on it",
                    n->file, n->line, n->name);
    }
  }
  free(depth);
  return st;
}

ddh_status ddh_model_compile(const ddh_spec *s, ddh_model **out, ddh_error *err) {
  if (!s || !out) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_model_compile: spec and out are required");
  }
  *out = NULL;
  ddh_model *m = calloc(1, sizeof *m);
  if (!m) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  snprintf(m->path, sizeof m->path, "%s", s->path);
  if (!file_of(m, m->path)) {
    ddh_model_free(m);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  snprintf(m->name, sizeof m->name, "%s", s->name ? s->name : "");
  snprintf(m->description, sizeof m->description, "%s", s->description ? s->description : "");
  ddh_status st = DDH_OK;
  char at[600];
  netlist_ix ix = {{0}, {0}};
  if (!name_ix_build(&ix.nodes, s->nodes, s->nnodes) ||
      !name_ix_build(&ix.comps, s->comps, s->ncomps)) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  /* sections */
  st = st ? st : apply(s, &ix, &s->sec[SEC_FLUID], ddh_fluid_params, ddh_fluid_nparams, &m->fluid, "fluid",
             "fluid", NULL, NULL, err);
  if (!st) {
    st = apply(s, &ix, &s->sec[SEC_ENV], ddh_env_params, ddh_env_nparams, &m->env, "environment",
               "environment section", NULL, NULL, err);
  }
  if (!st) {
    st = apply(s, &ix, &s->sec[SEC_SOLVER], ddh_solver_params, ddh_solver_nparams, &m->solver,
               "solver", "solver section", NULL, NULL, err);
  }
  if (!st && !s->sec[SEC_SCENARIO].name) {
    st = ddh_fail(err, DDH_ERR_KEY, "%s: missing section \"scenario\" (duration and references)",
                  s->path);
  }
  if (!st) {
    /* scenario: per-motor table keys "motor_speed.NAME" are accepted by scenario_tables */
    spec_block sc = s->sec[SEC_SCENARIO];
    spec_entry *keep = malloc((size_t)(sc.n + 1) * sizeof *keep);
    if (!keep) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    } else {
      int n = 0;
      for (int i = 0; i < sc.n; i++) {
        const char *k = sc.e[i].key;
        if (strncmp(k, "motor_speed.", 12) && strncmp(k, "motor_torque.", 13) &&
            strncmp(k, "position.", 9) && strncmp(k, "velocity.", 9) && strncmp(k, "homing.", 7)) {
          keep[n++] = sc.e[i];
        }
      }
      sc.e = keep;
      sc.n = n;
      st = apply(s, &ix, &sc, ddh_scenario_params, ddh_scenario_nparams, &m->scen, "scenario",
                 "scenario section", NULL, NULL, err);
      free(keep);
    }
  }
  m->fluid.air_ratio = m->fluid.air_fraction / (1.0 - m->fluid.air_fraction);
  st = st ? st : fluid_viscosity_points(s, &m->fluid, err);
  /* nodes */
  if (!st && s->nnodes == 0) {
    st = ddh_fail(err, DDH_ERR_NETLIST, "%s: the model has no nodes", s->path);
  }
  if (!st) {
    m->nnodes = s->nnodes;
    m->node = calloc((size_t)s->nnodes, sizeof *m->node);
    if (!m->node) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  for (int i = 0; !st && i < s->nnodes; i++) {
    ddh_node *n = &m->node[i];
    snprintf(n->name, sizeof n->name, "%s", s->nodes[i].name);
    n->line = s->nodes[i].line;
    n->file = file_of(m, s->nodes[i].origin);
    if (!n->file) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      break;
    }
    st = apply(s, &ix, &s->nodes[i], ddh_node_params, ddh_node_nparams, n, n->name, "node", NULL, n->given,
               err);
  }
  /* components */
  if (!st && s->ncomps == 0) {
    st = ddh_fail(err, DDH_ERR_NETLIST, "%s: the model has no components", s->path);
  }
  /* the controller: and faults: sections, and bare position, velocity or homing commands,
   * are the settings of one drive named "controller" */
  bool legacy = s->sec[SEC_CONTROLLER].name || s->sec[SEC_FAULTS].name;
  for (int i = 0; i < s->sec[SEC_SCENARIO].n; i++) {
    const char *k = s->sec[SEC_SCENARIO].e[i].key;
    bool cmd = !strcmp(k, "position") || !strcmp(k, "velocity") || !strcmp(k, "homing");
    bool drives = false;
    for (int j = 0; cmd && j < s->ncomps; j++) {
      const spec_entry *t = ddh_spec_find(&s->comps[j], "type");
      drives = drives || (t && t->text && !strcmp(t->text, "drive"));
    }
    legacy = legacy || (cmd && !drives);
  }
  for (int j = 0; !st && legacy && j < s->ncomps; j++) {
    if (!strcmp(s->comps[j].name, "controller")) {
      st = ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: a component named \"controller\" and a controller: section (or "
                    "faults:, or scenario commands without a drive); the sections are the drive "
                    "named controller",
                    s->comps[j].origin, s->comps[j].line);
    }
  }
  if (!st) {
    m->ncomps = s->ncomps + (legacy ? 1 : 0);
    m->comp = calloc((size_t)m->ncomps, sizeof *m->comp);
    if (!m->comp) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; !st && i < m->ncomps; i++) {
      m->comp[i].heat = -1;
    }
  }
  if (!st && legacy) {
    ddh_comp *c = &m->comp[s->ncomps];
    snprintf(c->name, sizeof c->name, "controller");
    c->type = ddh_ctype_find("drive");
    c->line = s->sec[SEC_CONTROLLER].name ? s->sec[SEC_CONTROLLER].line : 0;
    c->file = m->files[0];
    st = apply(s, &ix, &s->sec[SEC_CONTROLLER], ddh_controller_params, ddh_controller_nparams,
               &c->u.drive.ctrl, "controller", "controller section", NULL, NULL, err);
    if (!st) {
      st = apply(s, &ix, &s->sec[SEC_FAULTS], ddh_faults_params, ddh_faults_nparams, &c->u.drive.faults,
                 "faults", "faults section", NULL, NULL, err);
    }
    /* which of the drive's parameters the two sections gave, by name */
    for (int k = 0; !st && k < c->type->npar && k < DDH_PAR_MAX; k++) {
      const char *pn = c->type->par[k].name;
      c->given[k] = ddh_spec_find(&s->sec[SEC_CONTROLLER], pn) || ddh_spec_find(&s->sec[SEC_FAULTS], pn);
    }
  }
  for (int i = 0; !st && i < s->ncomps; i++) {
    const spec_block *b = &s->comps[i];
    ddh_comp *c = &m->comp[i];
    snprintf(c->name, sizeof c->name, "%s", b->name);
    c->line = b->line;
    c->file = file_of(m, b->origin);
    if (!c->file) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      break;
    }
    const spec_entry *te = ddh_spec_find(b, "type");
    if (!te || !te->text) {
      st = ddh_fail(err, DDH_ERR_KEY, "%s:%d: %s: missing key \"type\"", b->origin, b->line,
                    b->name);
      break;
    }
    c->type = ddh_ctype_find(te->text);
    if (!c->type) {
      char types[600];
      size_t o = 0;
      for (int k = 0; k < ddh_nctypes; k++) {
        o += (size_t)snprintf(types + o, sizeof types - o, "%s%s", k ? ", " : "",
                              ddh_ctypes[k]->name);
      }
      st = ddh_fail(err, DDH_ERR_KEY, "%s: %s.type: unknown component type \"%s\" (types: %s)",
                    where(te, b, at, sizeof at), b->name, te->text, types);
      break;
    }
    st = c->type->npar > DDH_PAR_MAX
             ? ddh_fail(err, DDH_ERR_ARG, "internal: %s has more than %d parameters", c->type->name,
                        DDH_PAR_MAX)
             : apply(s, &ix, b, c->type->par, c->type->npar, &c->u, c->name, c->type->name,
                     "type, heat", c->given, err);
    st = st ? st : component_curves(s, m, b, c, err);
    /* every component may name the thermal node its losses heat */
    const spec_entry *he = st ? NULL : ddh_spec_find(b, "heat");
    c->heat = he && he->text ? find_node(&ix, he->text) : -1;
    if (he && c->heat < 0) {
      char nodes[1500];
      names_of(s->nodes, s->nnodes, nodes, sizeof nodes);
      st = ddh_fail(err, DDH_ERR_NETLIST, "%s: %s.heat: \"%s\" is not a node (nodes: %s)",
                    where(he, b, at, sizeof at), c->name, he->text ? he->text : "", nodes);
    }
  }
  /* the drives, each with its slot of discrete state */
  if (!st) {
    m->drives = calloc((size_t)m->ncomps + 1, sizeof *m->drives);
    st = m->drives ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; !st && i < m->ncomps; i++) {
    if (m->comp[i].type->roles & DDH_ROLE_DRIVE) {
      m->comp[i].u.drive.slot = m->ndrives;
      m->comp[i].u.drive.table_pos = m->comp[i].u.drive.table_vel = -1;
      m->comp[i].u.drive.table_home = -1;
      m->drives[m->ndrives++] = i;
    }
  }
  m->has_ctrl = m->ndrives > 0;
  /* shafts: every motor's and gearbox's own, and what names them */
  st = st ? st : shaft_nodes(m, err);
  st = st ? st : resolve_shafts(m, err);
  /* netlist: count ports on nodes, check their domains and the kinds of load references */
  for (int i = 0; !st && i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    if (c->heat >= 0 && m->node[c->heat].domain != DDH_DOMAIN_THERMAL) {
      st = ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s.heat: \"%s\" is a %s node; the heat of a component's losses goes "
                    "to a thermal node",
                    c->file, c->line, c->name, m->node[c->heat].name,
                    ddh_domains[m->node[c->heat].domain].name);
      break;
    }
    if (c->heat >= 0) {
      m->node[c->heat].nports++;
    }
    for (int k = 0; k < c->type->npar && !st; k++) {
      const ddh_param *p = &c->type->par[k];
      if (p->kind == P_REAL || p->kind == P_TABLE) {
        continue;
      }
      int idx = *(int *)((char *)&c->u + p->off);
      if (idx < 0) {
        continue;
      }
      if (p->kind == P_NODE || p->kind == P_SHAFT) {
        ddh_node *n = &m->node[idx];
        n->nports++;
        int want = (p->flags & PF_DC)                           ? DDH_DOMAIN_DC
                   : (p->flags & PF_THERM)                      ? DDH_DOMAIN_THERMAL
                   : (p->flags & PF_ROT) || p->kind == P_SHAFT ? DDH_DOMAIN_ROTATIONAL
                                                                : DDH_DOMAIN_HYDRAULIC;
        if (n->domain != want) {
          st = ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s.%s: \"%s\" is a %s node; the %s port of a %s takes a %s node",
                        c->file, c->line, c->name, p->name, n->name, ddh_domains[n->domain].name,
                        p->name, c->type->name, ddh_domains[want].name);
        } else if ((p->flags & PF_DRIVES) && n->driver >= 0) {
          st = ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s.%s: shaft \"%s\" is already driven by \"%s\"; a shaft has "
                        "one driver",
                        c->file, c->line, c->name, p->name, n->name, m->comp[n->driver].name);
        } else if (p->flags & PF_DRIVES) {
          n->driver = i;
        }
      } else if (p->kind == P_LOAD) {
        ddh_comp *l = &m->comp[idx];
        if (!(l->type->roles & DDH_ROLE_LOAD)) {
          st = ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s.%s: \"%s\" is a %s; a load is a mass, a boom or an "
                        "excavator",
                        c->file, c->line, c->name, p->name, l->name, l->type->name);
        }
      }
    }
  }
  /* loads know what carries them (a cylinder; a tip mass its boom) */
  for (int i = 0; !st && i < m->ncomps; i++) {
    if (m->comp[i].type->carrier) {
      m->comp[i].type->carrier(&m->comp[i], NULL);
    }
  }
  for (int i = 0; !st && i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    for (int k = 0; k < c->type->npar && !st; k++) {
      const ddh_param *p = &c->type->par[k];
      int idx = p->kind == P_LOAD ? ddh_comp_ref(c, p) : -1;
      ddh_comp *l = idx >= 0 ? &m->comp[idx] : NULL;
      int *slot = l && l->type->carrier ? l->type->carrier(l, c) : NULL;
      if (slot && *slot >= 0) {
        st = ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: load \"%s\" is already carried by \"%s\"",
                      c->file, c->line, c->name, l->name, m->comp[*slot].name);
      } else if (slot) {
        *slot = i;
      }
    }
  }
  /* component setup (derived constants, cross-checks; tanks fix their nodes) */
  for (int i = 0; !st && i < m->ncomps; i++) {
    ddh_comp *c = &m->comp[i];
    if (c->type->setup) {
      st = c->type->setup(m, c, err);
    }
  }
  /* what turns with each shaft, driven shafts reflected onto their sources */
  st = st ? st : shaft_inertias(m, err);
  /* a hydraulic node's thermal link connects its thermal node */
  for (int i = 0; !st && i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_HYDRAULIC && m->node[i].thermal >= 0) {
      m->node[m->node[i].thermal].nports++;
      m->node[m->node[i].thermal].oil = true;
      m->noil++;
    }
  }
  /* nodes: connected, sized */
  for (int i = 0; !st && i < m->nnodes; i++) {
    const ddh_node *n = &m->node[i];
    if (n->nports == 0) {
      st = ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: node %s is dangling: no component port names it",
                    n->file, n->line, n->name);
    } else if (foreign_key(n) >= 0) {
      int k = foreign_key(n), kd = ddh_node_param_domain[k];
      st = ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: node %s: \"%s\" is a key of %s nodes; a %s node has %s (give "
                    "domain: %s for a %s node)",
                    n->file, n->line, n->name, ddh_node_params[k].name, ddh_domains[kd].name,
                    ddh_domains[n->domain].name, ddh_domains[n->domain].keys,
                    ddh_domains[kd].name, ddh_domains[kd].name);
    } else if (n->domain == DDH_DOMAIN_DC) {
      if (isnan(n->capacitance) || isnan(n->v0)) {
        st = ddh_fail(err, DDH_ERR_KEY, "%s:%d: node %s: missing key \"%s\" (a dc node, in %s)",
                      n->file, n->line, n->name,
                      isnan(n->capacitance) ? "capacitance" : "initial_voltage",
                      isnan(n->capacitance) ? "mF" : "V");
      }
    } else if (n->domain == DDH_DOMAIN_THERMAL && !n->fixed && isnan(n->heat_capacity)) {
      st = ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: node %s: missing key \"heat_capacity\" (a thermal node, in kJ/K; "
                    "or hold it with an ambient)",
                    n->file, n->line, n->name);
    } else if (n->domain == DDH_DOMAIN_HYDRAULIC && n->thermal >= 0 &&
               m->node[n->thermal].domain != DDH_DOMAIN_THERMAL) {
      st = ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s.thermal: \"%s\" is a %s node; the oil's temperature comes from "
                    "a thermal node",
                    n->file, n->line, n->name, m->node[n->thermal].name,
                    ddh_domains[m->node[n->thermal].domain].name);
    } else if (n->domain == DDH_DOMAIN_HYDRAULIC && !n->fixed && isnan(n->volume)) {
      st = ddh_fail(err, DDH_ERR_KEY, "%s:%d: node %s: missing key \"volume\" (in L)", n->file,
                    n->line, n->name);
    }
  }
  if (!st) {
    st = scenario_tables(s, m, err);
  }
  if (!st) {
    st = layout(m, err);
  }
  if (!st) {
    st = ddh_model_sparsity(m, err);
  }
  if (!st) {
    st = ddh_model_zones(m, err);
  }
  if (!st) {
    st = initial_pressures(m, err);
  }
  if (!st) {
    for (int i = 0; i < m->nnodes; i++) {
      if (m->node[i].x >= 0 && m->node[i].domain == DDH_DOMAIN_HYDRAULIC) {
        m->x0[m->node[i].x] = m->node[i].p0;
      }
    }
  }
  /* what refers to the whole model (the drives) */
  for (int i = 0; !st && i < m->ncomps; i++) {
    if (m->comp[i].type->check) {
      st = m->comp[i].type->check(m, &m->comp[i], err);
    }
  }
  free(ix.nodes.order);
  free(ix.comps.order);
  if (st) {
    ddh_model_free(m);
    return st;
  }
  *out = m;
  return DDH_OK;
}


/* ---------- introspection ---------- */
int ddh_model_node_count(const ddh_model *m) { return m->nnodes; }
const char *ddh_model_node_name(const ddh_model *m, int i) {
  return i >= 0 && i < m->nnodes ? m->node[i].name : NULL;
}
const char *ddh_model_node_domain(const ddh_model *m, int i) {
  return i >= 0 && i < m->nnodes ? ddh_domains[m->node[i].domain].name : NULL;
}
void ddh_model_node_quantity(const ddh_model *m, int i, const char **symbol, const char **unit) {
  bool ok = m && i >= 0 && i < m->nnodes;
  *symbol = ok ? ddh_domains[m->node[i].domain].stat : NULL;
  *unit = ok ? ddh_domains[m->node[i].domain].stat_unit : NULL;
}
int ddh_model_component_count(const ddh_model *m) { return m->ncomps; }
const char *ddh_model_component_name(const ddh_model *m, int i) {
  return i >= 0 && i < m->ncomps ? m->comp[i].name : NULL;
}
const char *ddh_model_component_type(const ddh_model *m, int i) {
  return i >= 0 && i < m->ncomps ? m->comp[i].type->name : NULL;
}
int ddh_model_component_index(const ddh_model *m, const char *name) {
  for (int i = 0; i < m->ncomps; i++) {
    if (strcmp(m->comp[i].name, name) == 0) {
      return i;
    }
  }
  return -1;
}
const char *ddh_model_component_port(const ddh_model *m, int i, const char *port) {
  if (!m || i < 0 || i >= m->ncomps || !port) {
    return NULL;
  }
  const ddh_comp *c = &m->comp[i];
  for (int k = 0; k < c->type->npar; k++) {
    const ddh_param *p = &c->type->par[k];
    if ((p->kind == P_NODE || p->kind == P_SHAFT || p->kind == P_LOAD) &&
        strcmp(p->name, port) == 0) {
      int idx = *(const int *)((const char *)&c->u + p->off);
      if (idx < 0) {
        return NULL;
      }
      return p->kind == P_LOAD ? m->comp[idx].name : m->node[idx].name;
    }
  }
  return NULL;
}

double ddh_model_duration(const ddh_model *m) { return m->scen.duration; }
const char *ddh_model_name(const ddh_model *m) { return m->name; }
const char *ddh_model_description(const ddh_model *m) { return m->description; }
int ddh_model_state_count(const ddh_model *m) { return m->nx; }
ddh_structure ddh_model_structure(const ddh_model *m) {
  return (ddh_structure){m->nx, m->jac.nnz, m->jac.ngroups, m->jac.nblocks, m->jac.maxblock};
}

/* the parameter table and record that "owner.key" refers to */
const ddh_param *ddh_param_find(const ddh_model *m, const char *key, const void **base) {
  char owner[DDH_NAME_MAX];
  const char *k;
  if (!m || !ddh_split_key(key, owner, &k)) {
    return NULL;
  }
  const ddh_param *tab = NULL;
  int n = 0;
  *base = NULL;
  if (strcmp(owner, "fluid") == 0) {
    tab = ddh_fluid_params, n = ddh_fluid_nparams, *base = &m->fluid;
  } else if (strcmp(owner, "environment") == 0) {
    tab = ddh_env_params, n = ddh_env_nparams, *base = &m->env;
  } else if (strcmp(owner, "solver") == 0) {
    tab = ddh_solver_params, n = ddh_solver_nparams, *base = &m->solver;
  } else if (strcmp(owner, "scenario") == 0) {
    tab = ddh_scenario_params, n = ddh_scenario_nparams, *base = &m->scen;
  } else {
    /* the faults: section's keys are those of the drive named controller */
    const char *on = strcmp(owner, "faults") == 0 ? "controller" : owner;
    for (int i = 0; i < m->nnodes && !tab; i++) {
      if (strcmp(m->node[i].name, on) == 0) {
        tab = ddh_node_params, n = ddh_node_nparams, *base = &m->node[i];
      }
    }
    int ci = tab ? -1 : ddh_model_component_index(m, on);
    if (ci >= 0) {
      tab = m->comp[ci].type->par, n = m->comp[ci].type->npar, *base = &m->comp[ci].u;
    }
  }
  for (int i = 0; tab && i < n; i++) {
    if (tab[i].kind == P_REAL && strcmp(tab[i].name, k) == 0) {
      return &tab[i];
    }
  }
  return NULL;
}

const char *ddh_model_param_unit(const ddh_model *m, const char *key) {
  const void *base;
  const ddh_param *p = ddh_param_find(m, key, &base);
  return p ? p->si : NULL;
}

ddh_status ddh_model_param(const ddh_model *m, const char *key, double *value) {
  if (!m || !value) {
    return DDH_ERR_ARG;
  }
  const void *base;
  const ddh_param *p = ddh_param_find(m, key, &base);
  if (!p) {
    return DDH_ERR_KEY;
  }
  *value = *(const double *)((const char *)base + p->off);
  return DDH_OK;
}

/* ---------- the parameter tables, for ddh params and the docs ---------- */
typedef struct section {
  const char *name, *summary;
  const ddh_param *par;
  const int *n;
} section;
static const section sections[] = {
    {"fluid", "hydraulic fluid with entrained air (section fluid:)", ddh_fluid_params,
     &ddh_fluid_nparams},
    {"environment", "gravity and ambient pressure (section environment:)", ddh_env_params,
     &ddh_env_nparams},
    {"solver", "integrator settings (section solver:)", ddh_solver_params, &ddh_solver_nparams},
    {"scenario", "duration, output interval and reference tables (section scenario:)",
     ddh_scenario_params, &ddh_scenario_nparams},
    {"node",
     "node (under nodes:): hydraulic, a lumped volume with a pressure state; or dc, a "
     "bus with a voltage state",
     ddh_node_params, &ddh_node_nparams},
    {"controller", "the drive's control program in the loop (section controller:)",
     ddh_controller_params, &ddh_controller_nparams},
    {"faults", "sensor and supply faults injected into the loop (section faults:)",
     ddh_faults_params, &ddh_faults_nparams},
};
#define NSECTIONS ((int)(sizeof sections / sizeof sections[0]))

static bool type_table(int t, const ddh_param **par, int *n, const char **name,
                       const char **summary) {
  if (t < 0) {
    return false;
  }
  if (t < NSECTIONS) {
    *par = sections[t].par;
    *n = *sections[t].n;
    *name = sections[t].name;
    *summary = sections[t].summary;
    return true;
  }
  t -= NSECTIONS;
  if (t >= ddh_nctypes) {
    return false;
  }
  *par = ddh_ctypes[t]->par;
  *n = ddh_ctypes[t]->npar;
  *name = ddh_ctypes[t]->name;
  *summary = ddh_ctypes[t]->summary;
  return true;
}

const char *ddh_type_name(int i) {
  const ddh_param *p;
  int n;
  const char *name, *sum;
  return type_table(i, &p, &n, &name, &sum) ? name : NULL;
}
const char *ddh_type_summary(int i) {
  const ddh_param *p;
  int n;
  const char *name, *sum;
  return type_table(i, &p, &n, &name, &sum) ? sum : NULL;
}
int ddh_type_index(const char *name) {
  for (int i = 0; ddh_type_name(i); i++) {
    if (strcmp(ddh_type_name(i), name) == 0) {
      return i;
    }
  }
  return -1;
}
int ddh_type_param_count(int t) {
  const ddh_param *p;
  int n;
  const char *name, *sum;
  return type_table(t, &p, &n, &name, &sum) ? n : 0;
}
/* the component type behind type index t (NULL for a section) */
static const ddh_ctype *ctype_of(int t) {
  return t >= NSECTIONS && t - NSECTIONS < ddh_nctypes ? ddh_ctypes[t - NSECTIONS] : NULL;
}

int ddh_type_input_count(int t) {
  const ddh_ctype *ct = ctype_of(t);
  return ct && ct->input ? ct->nin : 0;
}

ddh_status ddh_type_input(int t, int i, ddh_input_info *info) {
  if (!info || i < 0 || i >= ddh_type_input_count(t)) {
    return DDH_ERR_ARG;
  }
  const ddh_input *in = &ctype_of(t)->in[i];
  info->key = in->key;
  info->variable = in->var;
  info->si_unit = in->unit;
  info->doc = in->doc;
  info->when = (in->flags & DDH_IN_OPEN_LOOP) ? "open loop"
               : (in->flags & DDH_IN_DRIVE)    ? "with drives"
                                               : "always";
  return DDH_OK;
}

ddh_status ddh_type_param(int t, int i, ddh_param_info *info) {
  const ddh_param *p;
  int n;
  const char *name, *sum;
  if (!info || !type_table(t, &p, &n, &name, &sum) || i < 0 || i >= n) {
    return DDH_ERR_ARG;
  }
  static const char *const kinds[] = {"value", "node", "shaft", "load", "table", "choice",
                                      "component", "curve"};
  const ddh_param *q = &p[i];
  info->name = q->name;
  info->kind = kinds[q->kind];
  info->si_unit = q->si;
  info->unit = q->shown;
  info->def = q->def;
  info->min = q->lo;
  info->max = q->hi;
  info->min_open = (q->flags & PF_LOX) != 0;
  info->max_open = (q->flags & PF_HIX) != 0;
  info->required = (q->flags & PF_REQ) != 0;
  info->doc = q->doc;
  return DDH_OK;
}

ddh_status ddh_type_params_shown(int t, double *def, double *lo, double *hi, int n) {
  const ddh_param *p;
  int np;
  const char *name, *sum;
  if (!type_table(t, &p, &np, &name, &sum) || n != np) {
    return DDH_ERR_ARG;
  }
  ddh_units *u = NULL;
  ddh_status st = ddh_units_create(&u, NULL);
  if (st) {
    return st;
  }
  for (int i = 0; i < n; i++) {
    double *dst[3] = {&def[i], &lo[i], &hi[i]};
    double src[3] = {p[i].def, p[i].lo, p[i].hi};
    for (int k = 0; k < 3; k++) {
      if (!ddh_units_from_si(u, src[k], p[i].si, p[i].shown, dst[k])) {
        *dst[k] = src[k];
      }
    }
  }
  ddh_units_free(u);
  return DDH_OK;
}
