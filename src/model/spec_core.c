/* spec_core.c - the spec's data (sections, nodes, components; entries of scalars or
 * 2-column tables) without any YAML: freeing, finding, overrides (ddh_spec_set, with its
 * own reader of table literals [[a, b], ...]), and the flat text form an FMU carries
 * (ddh_spec_write_flat / ddh_spec_load_flat). spec.c reads YAML into the same data. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const ddh_spec_sec_names[SEC_COUNT] = {"fluid",    "environment", "solver",
                                                   "scenario", "controller",  "faults"};

char *ddh_spec_dupn(const char *s, size_t n) {
  char *d = malloc(n + 1);
  if (d) {
    memcpy(d, s, n);
    d[n] = 0;
  }
  return d;
}

static void entry_free(spec_entry *e) {
  free(e->key);
  free(e->text);
  for (int i = 0; i < 2 * e->nrows; i++) {
    free(e->cells[i]);
  }
  free(e->cells);
  memset(e, 0, sizeof *e);
}

static void block_free(spec_block *b) {
  for (int i = 0; i < b->n; i++) {
    entry_free(&b->e[i]);
  }
  free(b->e);
  free(b->name);
  memset(b, 0, sizeof *b);
}

void ddh_spec_free(ddh_spec *s) {
  if (!s) {
    return;
  }
  for (int i = 0; i < SEC_COUNT; i++) {
    block_free(&s->sec[i]);
  }
  for (int i = 0; i < s->nnodes; i++) {
    block_free(&s->nodes[i]);
  }
  for (int i = 0; i < s->ncomps; i++) {
    block_free(&s->comps[i]);
  }
  free(s->nodes);
  free(s->comps);
  for (int i = 0; i < s->norigins; i++) {
    free(s->origins[i]);
  }
  free(s->origins);
  ddh_units_free(s->units);
  free(s->name);
  free(s->description);
  free(s->path);
  free(s);
}

const spec_entry *ddh_spec_find(const spec_block *b, const char *key) {
  for (int i = 0; i < b->n; i++) {
    if (strcmp(b->e[i].key, key) == 0) {
      return &b->e[i];
    }
  }
  return NULL;
}

spec_entry *ddh_spec_block_add(spec_block *b, const char *key, int line, const char *origin) {
  if (b->n == b->cap) {
    int cap = b->cap ? 2 * b->cap : 8;
    spec_entry *e = realloc(b->e, (size_t)cap * sizeof *e);
    if (!e) {
      return NULL;
    }
    b->e = e;
    b->cap = cap;
  }
  spec_entry *e = &b->e[b->n];
  memset(e, 0, sizeof *e);
  e->key = ddh_spec_dupn(key, strlen(key));
  if (!e->key) {
    return NULL;
  }
  e->line = line;
  e->origin = origin;
  b->n++;
  return e;
}

/* a table literal "[[a, b], [c, d]]" into e's cells */
static ddh_status read_table(const char *v, spec_entry *e, const char *origin, ddh_error *err) {
  const char *p = v;
#define WS() while (*p == ' ' || *p == '\t') p++
  WS();
  if (*p++ != '[') {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s: a table starts with [[", origin);
  }
  int cap = 0;
  for (;;) {
    WS();
    if (*p == ']' && e->nrows > 0) {
      p++;
      break;
    }
    if (*p++ != '[') {
      return ddh_fail(err, DDH_ERR_SYNTAX, "%s: row %d of the table must be a pair [time, value]",
                      origin, e->nrows + 1);
    }
    if (e->nrows == cap) {
      cap = cap ? 2 * cap : 16;
      char **nc = realloc(e->cells, (size_t)(2 * cap) * sizeof *nc);
      if (!nc) {
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
      e->cells = nc;
    }
    for (int k = 0; k < 2; k++) {
      WS();
      const char *c0 = p;
      while (*p && *p != ',' && *p != ']' && *p != '[') {
        p++;
      }
      const char *c1 = p;
      while (c1 > c0 && (c1[-1] == ' ' || c1[-1] == '\t')) {
        c1--;
      }
      if (c1 == c0 || *p != (k == 0 ? ',' : ']')) {
        if (k == 1) { /* the row's first cell is not counted yet */
          free(e->cells[2 * e->nrows]);
          e->cells[2 * e->nrows] = NULL;
        }
        return ddh_fail(err, DDH_ERR_SYNTAX,
                        "%s: row %d of the table must be a pair [time, value]", origin,
                        e->nrows + 1);
      }
      e->cells[2 * e->nrows + k] = ddh_spec_dupn(c0, (size_t)(c1 - c0));
      if (!e->cells[2 * e->nrows + k]) {
        if (k == 1) {
          free(e->cells[2 * e->nrows]);
          e->cells[2 * e->nrows] = NULL;
        }
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
      if (k == 1) {
        e->nrows++; /* both cells exist now: entry_free frees them */
      }
      p++;
    }
    WS();
    if (*p == ',') {
      p++;
    } else if (*p == ']') {
      p++;
      break;
    } else {
      return ddh_fail(err, DDH_ERR_SYNTAX, "%s: expected , or ] after row %d of the table",
                      origin, e->nrows);
    }
  }
  WS();
  if (*p) {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s: text after the table: \"%s\"", origin, p);
  }
#undef WS
  return DDH_OK;
}

ddh_status ddh_spec_set(ddh_spec *s, const char *assign, ddh_error *err) {
  return ddh_spec_set_at(s, assign, NULL, 0, err);
}

ddh_status ddh_spec_set_at(ddh_spec *s, const char *assign, const char *where, int line,
                           ddh_error *err) {
  if (!s || !assign) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_spec_set: spec and assignment are required");
  }
  const char *eq = strchr(assign, '=');
  const char *dot = strchr(assign, '.');
  if (!eq || !dot || dot > eq || dot == assign || eq == dot + 1) {
    return ddh_fail(err, DDH_ERR_ARG,
                    "--set %s: expected NAME.KEY=VALUE, e.g. payload.mass=200kg", assign);
  }
  char **no = realloc(s->origins, (size_t)(s->norigins + 1) * sizeof *no);
  if (!no) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  s->origins = no;
  size_t ol = strlen(where ? where : assign) + 8;
  char *origin = malloc(ol);
  if (!origin) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  snprintf(origin, ol, where ? "%s" : "--set %s", where ? where : assign);
  s->origins[s->norigins++] = origin;

  char owner[DDH_NAME_MAX];
  size_t on = (size_t)(dot - assign);
  if (on >= sizeof owner) {
    return ddh_fail(err, DDH_ERR_KEY, "%s: name too long", origin);
  }
  memcpy(owner, assign, on);
  owner[on] = 0;
  char key[128];
  size_t kn = (size_t)(eq - dot - 1);
  if (kn >= sizeof key) {
    return ddh_fail(err, DDH_ERR_KEY, "%s: key too long", origin);
  }
  memcpy(key, dot + 1, kn);
  key[kn] = 0;
  const char *value = eq + 1;

  spec_block *b = NULL;
  /* controller.KEY and faults.KEY of a model whose controller: section became the drive
   * component "controller" (a sub-model's, by composition) go to that component */
  bool drive_sec = !strcmp(owner, "controller") || !strcmp(owner, "faults");
  for (int i = 0; i < s->ncomps && drive_sec && !b; i++) {
    if (strcmp(s->comps[i].name, "controller") == 0) {
      b = &s->comps[i];
    }
  }
  for (int i = 0; i < SEC_COUNT && !b; i++) {
    if (strcmp(owner, ddh_spec_sec_names[i]) == 0) {
      b = &s->sec[i];
      if (!b->name) {
        b->name = ddh_spec_dupn(owner, strlen(owner));
        b->origin = origin;
      }
    }
  }
  for (int i = 0; i < s->nnodes && !b; i++) {
    if (strcmp(owner, s->nodes[i].name) == 0) {
      b = &s->nodes[i];
    }
  }
  for (int i = 0; i < s->ncomps && !b; i++) {
    if (strcmp(owner, s->comps[i].name) == 0) {
      b = &s->comps[i];
    }
  }
  if (!b) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: no node, component or section named \"%s\" in %s", origin, owner,
                    s->path);
  }
  /* an empty value removes the key: the default applies again, or another form of the
   * same parameter (--set p1.volumetric_efficiency= --set p1.internal_leakage=...) */
  const char *v = value;
  while (*v == ' ' || *v == '\t') {
    v++;
  }
  if (!*v) {
    for (int i = 0; i < b->n; i++) {
      if (strcmp(b->e[i].key, key) == 0) {
        entry_free(&b->e[i]);
        b->e[i] = b->e[b->n - 1];
        b->n--;
        break;
      }
    }
    return DDH_OK;
  }
  /* replace an existing entry, or add one */
  spec_entry *e = NULL;
  for (int i = 0; i < b->n; i++) {
    if (strcmp(b->e[i].key, key) == 0) {
      e = &b->e[i];
      entry_free(e);
      e->key = ddh_spec_dupn(key, kn);
      if (!e->key) {
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
    }
  }
  if (!e) {
    e = ddh_spec_block_add(b, key, 0, origin);
    if (!e) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  e->line = line;
  e->origin = origin;
  while (*value == ' ') {
    value++;
  }
  if (*value != '[') {
    e->text = ddh_spec_dupn(value, strlen(value));
    return e->text ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  return read_table(value, e, origin, err);
}

spec_block *ddh_spec_list_append(spec_block **list, int *n, int *cap, const char *name) {
  if (*n == *cap) {
    int nc = *cap ? 2 * *cap : 8;
    spec_block *nb = realloc(*list, (size_t)nc * sizeof *nb);
    if (!nb) {
      return NULL;
    }
    *list = nb;
    *cap = nc;
  }
  spec_block *b = &(*list)[*n];
  memset(b, 0, sizeof *b);
  b->name = ddh_spec_dupn(name, strlen(name));
  if (!b->name) {
    return NULL;
  }
  (*n)++;
  return b;
}

/* a node or component block named name, appended to the list */
static ddh_status add_named(spec_block **list, int *n, int *cap, const char *name,
                            const char *origin, int line, ddh_error *err) {
  for (int i = 0; i < *n; i++) {
    if (strcmp((*list)[i].name, name) == 0) {
      return ddh_fail(err, DDH_ERR_KEY, "%s:%d: \"%s\" is declared twice", origin, line, name);
    }
  }
  if (!name[0] || strlen(name) >= DDH_NAME_MAX) {
    return ddh_fail(err, DDH_ERR_KEY, "%s:%d: \"%s\" is not a name", origin, line, name);
  }
  spec_block *b = ddh_spec_list_append(list, n, cap, name);
  if (!b) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  b->line = line;
  b->origin = origin;
  return DDH_OK;
}

ddh_status ddh_spec_load_flat(const char *text, const char *name, ddh_spec **out,
                              ddh_error *err) {
  if (!text || !out) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_spec_load_flat: text and out are required");
  }
  *out = NULL;
  ddh_spec *s = calloc(1, sizeof *s);
  if (!s) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  const char *nm = name ? name : "model";
  s->path = ddh_spec_dupn(nm, strlen(nm));
  s->flat = true;
  ddh_status st = s->path ? ddh_units_create(&s->units, err)
                          : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  int line = 0;
  for (const char *p = text; !st && *p;) {
    const char *eol = strchr(p, '\n');
    size_t len = eol ? (size_t)(eol - p) : strlen(p);
    const char *next = eol ? eol + 1 : p + len; /* before a CR is trimmed off len */
    line++;
    char *ln = ddh_spec_dupn(p, len);
    if (!ln) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      break;
    }
    if (len > 0 && ln[len - 1] == '\r') {
      ln[--len] = 0;
    }
    if (strncmp(ln, "=name ", 6) == 0) {
      free(s->name);
      s->name = ddh_spec_dupn(ln + 6, len - 6);
    } else if (strncmp(ln, "=description ", 13) == 0) {
      free(s->description);
      s->description = ddh_spec_dupn(ln + 13, len - 13);
    } else if (strncmp(ln, "@node ", 6) == 0) {
      st = add_named(&s->nodes, &s->nnodes, &s->capnodes, ln + 6, s->path, line, err);
    } else if (strncmp(ln, "@component ", 11) == 0) {
      st = add_named(&s->comps, &s->ncomps, &s->capcomps, ln + 11, s->path, line, err);
    } else if (len > 0 && ln[0] != '#') {
      st = ddh_spec_set(s, ln, err);
    }
    free(ln);
    p = next;
  }
  if (st) {
    ddh_spec_free(s);
    return st;
  }
  *out = s;
  return DDH_OK;
}
