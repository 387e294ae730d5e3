/* compose.c - model composition: `instances:` put a sub-model (a DDH unit's own model file)
 * into a model several times, each under a name prefix and with its own overrides, so that
 * a machine reuses one unit definition. Works on parsed specs only (no YAML, no physics):
 * the sub-model's nodes and components are copied with prefixed names and prefixed port
 * references (the component's parameter table says which keys are ports), its scenario
 * tables are renamed to the prefixed motors, and its fluid, environment, solver and
 * scenario settings are adopted where the model gives none (instances must agree). A
 * sub-model's controller: and faults: sections become its drive component "controller"
 * (prefixed like the rest), naming its only motor, cylinder and holding valve, so that
 * each instance's drive controls its own axis. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* a copy of origin o owned by s (origins outlive the sub-spec they came from) */
static const char *own_origin(ddh_spec *s, const char *o) {
  for (int i = 0; i < s->norigins; i++) {
    if (strcmp(s->origins[i], o) == 0) {
      return s->origins[i];
    }
  }
  char **no = realloc(s->origins, (size_t)(s->norigins + 1) * sizeof *no);
  if (!no) {
    return NULL;
  }
  s->origins = no;
  char *c = ddh_spec_dupn(o, strlen(o));
  if (!c) {
    return NULL;
  }
  s->origins[s->norigins++] = c;
  return c;
}

/* copy entry src into block b under key (NULL: src's key), with the value prefixed */
static ddh_status copy_entry(ddh_spec *s, spec_block *b, const spec_entry *src, const char *key,
                             const char *prefix, ddh_error *err) {
  const char *origin = own_origin(s, src->origin ? src->origin : "");
  spec_entry *e = origin ? ddh_spec_block_add(b, key ? key : src->key, src->line, origin) : NULL;
  if (!e) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (src->text) {
    size_t n = strlen(prefix) + strlen(src->text) + 1;
    e->text = malloc(n);
    if (!e->text) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    snprintf(e->text, n, "%s%s", prefix, src->text);
    return DDH_OK;
  }
  e->cells = calloc((size_t)(2 * (src->nrows > 0 ? src->nrows : 1)), sizeof(char *));
  if (!e->cells) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  e->nrows = src->nrows; /* the cells are NULL until copied: safe to free half-done */
  for (int i = 0; i < 2 * src->nrows; i++) {
    e->cells[i] = ddh_spec_dupn(src->cells[i], strlen(src->cells[i]));
    if (!e->cells[i]) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  return DDH_OK;
}

static bool same_value(const spec_entry *a, const spec_entry *b) {
  if (!a->text != !b->text) {
    return false;
  }
  if (a->text) {
    return strcmp(a->text, b->text) == 0;
  }
  if (a->nrows != b->nrows) {
    return false;
  }
  for (int i = 0; i < 2 * a->nrows; i++) {
    if (strcmp(a->cells[i], b->cells[i]) != 0) {
      return false;
    }
  }
  return true;
}

static bool name_taken(const ddh_spec *s, const char *name) {
  for (int i = 0; i < s->nnodes; i++) {
    if (strcmp(s->nodes[i].name, name) == 0) {
      return true;
    }
  }
  for (int i = 0; i < s->ncomps; i++) {
    if (strcmp(s->comps[i].name, name) == 0) {
      return true;
    }
  }
  return false;
}

/* a new named block prefix+src->name in list */
static ddh_status add_block(ddh_spec *s, spec_block **list, int *n, int *cap, const spec_block *src,
                            const char *prefix, const char *inst, spec_block **out,
                            ddh_error *err) {
  char name[2 * DDH_NAME_MAX];
  snprintf(name, sizeof name, "%s%s", prefix, src->name);
  if (strlen(name) >= DDH_NAME_MAX) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: instances.%s: the prefixed name \"%s\" is longer than %d characters",
                    s->path, inst, name, DDH_NAME_MAX - 1);
  }
  if (name_taken(s, name)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: instances.%s: \"%s\" is already a node or component of the model", s->path,
                    inst, name);
  }
  const char *origin = own_origin(s, src->origin ? src->origin : "");
  spec_block *b = origin ? ddh_spec_list_append(list, n, cap, name) : NULL;
  if (!b) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  b->origin = origin;
  b->line = src->line;
  *out = b;
  return DDH_OK;
}

/* Is key of a component of this type a reference to a node or component (a port)? */
static bool is_port(const spec_block *comp, const char *key) {
  const spec_entry *t = ddh_spec_find(comp, "type");
  const ddh_ctype *ct = t && t->text ? ddh_ctype_find(t->text) : NULL;
  if (!ct) {
    return false;
  }
  for (int i = 0; i < ct->npar; i++) {
    const ddh_param *p = &ct->par[i];
    if (strcmp(p->name, key) == 0) {
      return p->kind == P_NODE || p->kind == P_SHAFT || p->kind == P_LOAD || p->kind == P_COMP;
    }
  }
  return false;
}

/* the sub-model's scenario entry e into the model: motor tables renamed to the prefixed
 * motor, settings adopted or checked */
static ddh_status merge_scenario(ddh_spec *s, const ddh_spec *sub, const spec_entry *e,
                                 const char *prefix, const char *inst, bool *done, ddh_error *err) {
  *done = true;
  spec_block *b = &s->sec[SEC_SCENARIO];
  const char *stem = NULL;
  if (strncmp(e->key, "motor_speed", 11) == 0) {
    stem = "motor_speed";
  } else if (strncmp(e->key, "motor_torque", 12) == 0) {
    stem = "motor_torque";
  }
  if (stem) {
    const char *rest = e->key + strlen(stem);
    const char *motor = NULL;
    if (rest[0] == '.') {
      motor = rest + 1;
    } else if (rest[0] == '\0') {
      int nm = 0;
      for (int i = 0; i < sub->ncomps; i++) {
        const spec_entry *t = ddh_spec_find(&sub->comps[i], "type");
        if (t && t->text && strcmp(t->text, "pmsm") == 0) {
          motor = sub->comps[i].name;
          nm++;
        }
      }
      if (nm != 1) {
        return ddh_fail(err, DDH_ERR_KEY,
                        "%s:%d: scenario.%s: %s has %d pmsm motors; name one as %s.NAME", e->origin,
                        e->line, e->key, sub->path, nm, stem);
      }
    }
    if (motor) {
      char key[3 * DDH_NAME_MAX];
      snprintf(key, sizeof key, "%s.%s%s", stem, prefix, motor);
      if (ddh_spec_find(b, key)) {
        return DDH_OK; /* the model's own table for this motor wins */
      }
      return copy_entry(s, b, e, key, "", err);
    }
  }
  static const char *const ckeys[] = {"position", "velocity", "homing"};
  for (int j = 0; j < 3; j++) {
    size_t kl = strlen(ckeys[j]);
    if (strncmp(e->key, ckeys[j], kl) || (e->key[kl] && e->key[kl] != '.')) {
      continue;
    }
    /* a drive's commands: to the prefixed drive (the only one: the sub-model's own) */
    const char *drive = e->key[kl] == '.' ? e->key + kl + 1 : NULL;
    int nd = 0;
    for (int i = 0; !drive && i < sub->ncomps; i++) {
      const spec_entry *t = ddh_spec_find(&sub->comps[i], "type");
      if (t && t->text && strcmp(t->text, "drive") == 0) {
        drive = sub->comps[i].name;
        nd++;
      }
    }
    if (!drive) {
      drive = "controller"; /* the sections' drive */
    } else if (nd > 1) {
      return ddh_fail(err, DDH_ERR_KEY, "%s:%d: scenario.%s: %s has %d drives; name one as %s.NAME",
                      e->origin, e->line, e->key, sub->path, nd, ckeys[j]);
    }
    char key[3 * DDH_NAME_MAX];
    snprintf(key, sizeof key, "%s.%s%s", ckeys[j], prefix, drive);
    if (ddh_spec_find(b, key)) {
      return DDH_OK; /* the model's own table for this drive wins */
    }
    (void)inst;
    return copy_entry(s, b, e, key, "", err);
  }
  *done = false; /* a plain setting: the caller merges it */
  return DDH_OK;
}

/* adopt a setting of the sub-model's section, or check that it agrees */
static ddh_status merge_setting(ddh_spec *s, spec_block *b, const spec_entry *e, const char *sec,
                                const char *inst, ddh_error *err) {
  const spec_entry *have = ddh_spec_find(b, e->key);
  if (!have) {
    return copy_entry(s, b, e, NULL, "", err);
  }
  if (have->origin == s->path) {
    return DDH_OK; /* the model's own setting (read from its file) wins */
  }
  if (!same_value(have, e)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: instances.%s: %s.%s = %s differs from %s:%d (%s); give it in %s "
                    "itself to choose",
                    e->origin, e->line, inst, sec, e->key, e->text ? e->text : "(a table)",
                    have->origin, have->line, have->text ? have->text : "(a table)", s->path);
  }
  return DDH_OK;
}

/* the only component of a type in the sub-model, or NULL (none, several, or `except`) */
static const char *only(const ddh_spec *sub, const char *type, const char *except) {
  const char *name = NULL;
  int n = 0;
  for (int i = 0; i < sub->ncomps; i++) {
    const spec_entry *t = ddh_spec_find(&sub->comps[i], "type");
    if (t && t->text && strcmp(t->text, type) == 0 &&
        !(except && strcmp(sub->comps[i].name, except) == 0)) {
      name = sub->comps[i].name;
      n++;
    }
  }
  return n == 1 ? name : NULL;
}

/* the sub-model's controller: and faults: sections (or bare drive commands) as its drive
 * component, prefixed; what the sections leave to "the only one" is named, so that the
 * drive finds its own axis among the model's */
static ddh_status legacy_drive(ddh_spec *s, const ddh_spec *sub, const char *prefix,
                               const char *inst, ddh_error *err) {
  bool legacy = sub->sec[SEC_CONTROLLER].name || sub->sec[SEC_FAULTS].name;
  bool drives = only(sub, "drive", NULL) != NULL;
  for (int i = 0; !drives && i < sub->sec[SEC_SCENARIO].n; i++) {
    const char *k = sub->sec[SEC_SCENARIO].e[i].key;
    legacy = legacy || !strcmp(k, "position") || !strcmp(k, "velocity") || !strcmp(k, "homing");
  }
  if (!legacy) {
    return DDH_OK;
  }
  const spec_block *sc = &sub->sec[SEC_CONTROLLER];
  spec_block src = {.name = "controller", .line = sc->name ? sc->line : 0, .origin = sub->path};
  spec_block *b;
  ddh_status st = add_block(s, &s->comps, &s->ncomps, &s->capcomps, &src, prefix, inst, &b, err);
  spec_entry type = {.key = "type", .text = "drive", .origin = sub->path};
  st = st ? st : copy_entry(s, b, &type, NULL, "", err);
  for (int sec = SEC_CONTROLLER; !st && sec <= SEC_FAULTS; sec++) {
    for (int k = 0; !st && k < sub->sec[sec].n; k++) {
      const spec_entry *e = &sub->sec[sec].e[k];
      st = copy_entry(s, b, e, NULL, e->text && is_port(b, e->key) ? prefix : "", err);
    }
  }
  const spec_entry *bv = ddh_spec_find(sc, "balance_valve");
  const char *defaults[3][3] = {{"motor", "pmsm", NULL},
                                {"cylinder", "cylinder", NULL},
                                {"holding_valve", "holding_valve", bv ? bv->text : NULL}};
  for (int k = 0; !st && k < 3; k++) {
    const char *name =
        ddh_spec_find(sc, defaults[k][0]) ? NULL : only(sub, defaults[k][1], defaults[k][2]);
    if (name) {
      spec_entry e = {.key = (char *)defaults[k][0], .text = (char *)name, .origin = sub->path};
      st = copy_entry(s, b, &e, NULL, prefix, err);
    }
  }
  return st;
}

ddh_status ddh_spec_instantiate(ddh_spec *s, const char *inst, const ddh_spec *sub,
                                const char *prefix, char *const *connect, int nconnect,
                                ddh_error *err) {
  ddh_status st = legacy_drive(s, sub, prefix, inst, err);
  for (int i = 0; !st && i < sub->nnodes; i++) {
    spec_block *b;
    st = add_block(s, &s->nodes, &s->nnodes, &s->capnodes, &sub->nodes[i], prefix, inst, &b, err);
    for (int k = 0; !st && k < sub->nodes[i].n; k++) {
      st = copy_entry(s, b, &sub->nodes[i].e[k], NULL, "", err);
    }
  }
  for (int i = 0; !st && i < sub->ncomps; i++) {
    const spec_block *src = &sub->comps[i];
    spec_block *b;
    st = add_block(s, &s->comps, &s->ncomps, &s->capcomps, src, prefix, inst, &b, err);
    for (int k = 0; !st && k < src->n; k++) {
      const spec_entry *e = &src->e[k];
      st = copy_entry(s, b, e, NULL, e->text && is_port(src, e->key) ? prefix : "", err);
    }
    /* ports wired to the model's own nodes or components, by their own names */
    for (int k = 0; !st && k < nconnect; k++) {
      const char *dot = strchr(connect[2 * k], '.');
      size_t nl = dot ? (size_t)(dot - connect[2 * k]) : 0;
      if (!dot || strlen(src->name) != nl || strncmp(src->name, connect[2 * k], nl) != 0) {
        continue;
      }
      if (!is_port(src, dot + 1)) {
        return ddh_fail(err, DDH_ERR_KEY,
                        "%s: instances.%s.connect: %s: \"%s\" is not a port of %s", s->path, inst,
                        connect[2 * k], dot + 1, src->name);
      }
      spec_entry *e = NULL;
      for (int j = 0; j < b->n; j++) {
        if (strcmp(b->e[j].key, dot + 1) == 0) {
          e = &b->e[j];
          free(e->text);
          e->text = NULL;
        }
      }
      const char *origin = own_origin(s, s->path);
      e = e ? e : (origin ? ddh_spec_block_add(b, dot + 1, b->line, origin) : NULL);
      e->text = e ? ddh_spec_dupn(connect[2 * k + 1], strlen(connect[2 * k + 1])) : NULL;
      if (!e || !e->text) {
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
    }
  }
  for (int k = 0; !st && k < nconnect; k++) {
    const char *dot = strchr(connect[2 * k], '.');
    bool found = false;
    for (int i = 0; dot && i < sub->ncomps; i++) {
      found = found ||
              (strlen(sub->comps[i].name) == (size_t)(dot - connect[2 * k]) &&
               strncmp(sub->comps[i].name, connect[2 * k], (size_t)(dot - connect[2 * k])) == 0);
    }
    if (!found) {
      return ddh_fail(err, DDH_ERR_KEY,
                      "%s: instances.%s.connect: \"%s\" names no component of %s (write "
                      "COMPONENT.PORT: NODE)",
                      s->path, inst, connect[2 * k], sub->path);
    }
  }
  for (int sec = 0; !st && sec < SEC_COUNT; sec++) {
    const spec_block *sb = &sub->sec[sec];
    if (!sb->name || sec == SEC_CONTROLLER || sec == SEC_FAULTS) {
      continue; /* those are the instance's drive (legacy_drive) */
    }
    spec_block *b = &s->sec[sec];
    if (!b->name) {
      b->name = ddh_spec_dupn(ddh_spec_sec_names[sec], strlen(ddh_spec_sec_names[sec]));
      b->origin = own_origin(s, sb->origin ? sb->origin : "");
      b->line = sb->line;
      if (!b->name || !b->origin) {
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
    }
    for (int k = 0; !st && k < sb->n; k++) {
      bool done = false;
      if (sec == SEC_SCENARIO) {
        st = merge_scenario(s, sub, &sb->e[k], prefix, inst, &done, err);
      }
      if (!st && !done) {
        st = merge_setting(s, b, &sb->e[k], ddh_spec_sec_names[sec], inst, err);
      }
    }
  }
  return st;
}
