/* spec.c - the model file as parsed text: sections, nodes and components, each a list of
 * key -> scalar or 2-column table, with the file:line of every entry. libfyaml reads the
 * YAML; nothing here knows about units or physics (compile.c does). */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <libfyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* YAML anchors and aliases are resolved (with merge keys, <<: *base); an alias may not
 * expand the document past this many nodes (a "billion laughs" file is refused). */
#define DDH_YAML_MAX_NODES 1000000L

static int node_line(struct fy_node *n) {
  struct fy_token *t = fy_node_get_scalar_token(n);
  if (!t) {
    return 0;
  }
  const struct fy_mark *mk = fy_token_start_mark(t);
  return mk ? mk->line + 1 : 0;
}

static char *scalar_dup(struct fy_node *n) {
  size_t len = 0;
  const char *s = fy_node_get_scalar(n, &len);
  return s ? ddh_spec_dupn(s, len) : NULL;
}

/* A key's value: a scalar, or a sequence of [time, value] pairs. */
static ddh_status read_value(struct fy_node *v, spec_entry *e, const char *origin,
                             ddh_error *err) {
  if (!v || fy_node_get_type(v) == FYNT_SCALAR) {
    e->text = v ? scalar_dup(v) : ddh_spec_dupn("", 0);
    return e->text ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  if (fy_node_get_type(v) != FYNT_SEQUENCE) {
    return ddh_fail(err, DDH_ERR_SYNTAX,
                    "%s:%d: %s: expected a value or a table [[time, value], ...], got a mapping",
                    origin, e->line, e->key);
  }
  int n = fy_node_sequence_item_count(v);
  e->cells = calloc((size_t)(2 * (n > 0 ? n : 1)), sizeof(char *));
  if (!e->cells) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  void *it = NULL;
  struct fy_node *row;
  while ((row = fy_node_sequence_iterate(v, &it)) != NULL) {
    if (fy_node_get_type(row) != FYNT_SEQUENCE || fy_node_sequence_item_count(row) != 2) {
      return ddh_fail(err, DDH_ERR_SYNTAX,
                      "%s:%d: %s: row %d of the table must be a pair [time, value]", origin,
                      e->line, e->key, e->nrows + 1);
    }
    void *it2 = NULL;
    for (int k = 0; k < 2; k++) {
      struct fy_node *cell = fy_node_sequence_iterate(row, &it2);
      if (fy_node_get_type(cell) != FYNT_SCALAR) {
        free(e->cells[2 * e->nrows]); /* the row's first cell, if read: not counted yet */
        e->cells[2 * e->nrows] = NULL;
        return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: %s: row %d: cells must be values",
                        origin, e->line, e->key, e->nrows + 1);
      }
      e->cells[2 * e->nrows + k] = scalar_dup(cell);
      if (!e->cells[2 * e->nrows + k]) {
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
    }
    e->nrows++;
  }
  return DDH_OK;
}


/* Fill block b from a YAML mapping. */
static ddh_status read_block(struct fy_node *map, spec_block *b, const char *what,
                             const char *origin, ddh_error *err) {
  if (fy_node_get_type(map) != FYNT_MAPPING) {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: %s must be a mapping of key: value", origin,
                    b->line, what);
  }
  void *it = NULL;
  struct fy_node_pair *pair;
  while ((pair = fy_node_mapping_iterate(map, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(pair);
    char *key = k ? scalar_dup(k) : NULL;
    if (!key) {
      return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: %s: keys must be plain names", origin,
                      b->line, what);
    }
    int line = node_line(k);
    if (ddh_spec_find(b, key)) {
      ddh_status s = ddh_fail(err, DDH_ERR_KEY, "%s:%d: %s.%s is given twice", origin, line,
                              what, key);
      free(key);
      return s;
    }
    spec_entry *e = ddh_spec_block_add(b, key, line, origin);
    free(key);
    if (!e) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    ddh_status s = read_value(fy_node_pair_value(pair), e, origin, err);
    if (s) {
      return s;
    }
  }
  return DDH_OK;
}

static ddh_status read_list(struct fy_node *map, spec_block **list, int *n, int *cap,
                            const char *what, const char *origin, int line, ddh_error *err) {
  if (fy_node_get_type(map) != FYNT_MAPPING) {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: %s must be a mapping of name: {...}", origin,
                    line, what);
  }
  void *it = NULL;
  struct fy_node_pair *pair;
  const int n0 = *n; /* names of this mapping are unique (check_duplicates); only earlier
                        ones are compared here */
  while ((pair = fy_node_mapping_iterate(map, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(pair);
    char *name = k ? scalar_dup(k) : NULL;
    if (!name) {
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    int kl = node_line(k);
    size_t len = strlen(name);
    bool ok = len > 0 && len < DDH_NAME_MAX;
    for (size_t i = 0; ok && i < len; i++) {
      char ch = name[i];
      ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_' || ch == '-' ||
           (i > 0 && ch >= '0' && ch <= '9');
    }
    for (int i = 0; ok && i < n0; i++) {
      ok = strcmp((*list)[i].name, name) != 0;
    }
    /* a section's name would take the overrides meant for the section (--set
     * scenario.duration=...): not a node's or component's (the drive of the controller
     * section is the one component called "controller") */
    for (int i = 0; ok && i < SEC_COUNT; i++) {
      if (strcmp(name, ddh_spec_sec_names[i]) == 0 &&
          !(i == SEC_CONTROLLER && strcmp(what, "component") == 0)) {
        ddh_status s = ddh_fail(err, DDH_ERR_KEY,
                                "%s:%d: \"%s\" is the name of a section; a %s needs another name",
                                origin, kl, name, what);
        free(name);
        return s;
      }
    }
    if (!ok) {
      ddh_status s = ddh_fail(err, DDH_ERR_KEY,
                              "%s:%d: %s name \"%s\" is a duplicate or not a name (letters, digits, "
                              "'_' or '-', at most %d characters, not starting with a digit)",
                              origin, kl, what, name, DDH_NAME_MAX - 1);
      free(name);
      return s;
    }
    if (*n == *cap) {
      int nc = *cap ? 2 * *cap : 8;
      spec_block *nb = realloc(*list, (size_t)nc * sizeof *nb);
      if (!nb) {
        free(name);
        return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
      *list = nb;
      *cap = nc;
    }
    spec_block *b = &(*list)[*n];
    memset(b, 0, sizeof *b);
    b->name = name;
    b->line = kl;
    b->origin = origin;
    (*n)++;
    char where[DDH_NAME_MAX + 16];
    snprintf(where, sizeof where, "%s", name);
    ddh_status s = read_block(fy_node_pair_value(pair), b, where, origin, err);
    if (s) {
      return s;
    }
  }
  return DDH_OK;
}

/* libfyaml's diagnostics go here instead of stderr; the first one is kept (as text: the
 * collected-error list of libfyaml 0.7 keeps parser tokens alive and leaks them). */
typedef struct diag_text {
  char msg[512];
} diag_text;

static void quiet_output(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  diag_text *dt = user;
  if (dt && !dt->msg[0]) {
    size_t n = len < sizeof dt->msg - 1 ? len : sizeof dt->msg - 1;
    memcpy(dt->msg, buf, n);
    dt->msg[n] = 0;
    while (n && (dt->msg[n - 1] == '\n' || dt->msg[n - 1] == ' ')) {
      dt->msg[--n] = 0;
    }
  }
}

/* A model file is UTF-8 text of at most DDH_MODEL_MAX_BYTES, whose only YAML directive may
 * be "%YAML 1.x": checked before libfyaml reads it (libfyaml 0.7's directive scanner loops
 * forever on "%" followed by a byte that is not UTF-8, and for seconds on "%%%%..."). */
#define DDH_MODEL_MAX_BYTES (16L << 20)
static ddh_status check_text(const unsigned char *b, size_t n, const char *path, ddh_error *err) {
  if (n > (size_t)DDH_MODEL_MAX_BYTES) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: %zu bytes; a YAML file ddh reads has at most %ld MiB",
                    path, n, DDH_MODEL_MAX_BYTES >> 20);
  }
  int line = 1;
  size_t col0 = 0;
  for (size_t i = 0; i < n;) {
    unsigned c = b[i];
    size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    bool ok = len > 0 && i + len <= n && c != 0 && !(len == 2 && c < 0xc2);
    for (size_t k = 1; ok && k < len; k++) {
      ok = (b[i + k] & 0xc0) == 0x80;
    }
    if (!ok) {
      return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d:%zu: %s (byte 0x%02x); ddh reads UTF-8 text",
                      path, line, i - col0 + 1, c == 0 ? "a NUL byte" : "not valid UTF-8", c);
    }
    if (c == '%' && i == col0) {
      size_t k = i + 1;
      bool yaml =
          n - k >= 8 && memcmp(b + k, "YAML 1.", 7) == 0 && b[k + 7] >= '0' && b[k + 7] <= '9';
      for (k += 8; yaml && k < n && b[k] != '\n' && b[k] != '#'; k++) {
        yaml = b[k] == ' ' || b[k] == '\t' || b[k] == '\r';
      }
      if (!yaml) {
        return ddh_fail(err, DDH_ERR_SYNTAX,
                        "%s:%d:1: a YAML directive other than %%YAML 1.x; ddh's YAML files have "
                        "none (quote a value that starts with %%)",
                        path, line);
      }
    }
    if (c == '\n' || (c == '\r' && (i + 1 >= n || b[i + 1] != '\n'))) {
      line++; /* YAML's line breaks: LF, CR LF, and a lone CR */
      col0 = i + 1;
    }
    i += len;
  }
  /* one document, not none: lines that start a document ("---") or end one ("...") at
   * column 0 (block content is indented, so nothing else starts so), and lines of content
   * (not blank, not a comment, not a directive) */
  int docs = 0, content_line = 0;
  bool doc_has_content = false;
  line = 1;
  for (size_t i = 0; i < n; line++) {
    size_t e = i;
    while (e < n && b[e] != '\n' && b[e] != '\r') {
      e++;
    }
    size_t k = i;
    while (k < e && (b[k] == ' ' || b[k] == '\t')) {
      k++;
    }
    bool marker = e - i >= 3 && (memcmp(b + i, "---", 3) == 0 || memcmp(b + i, "...", 3) == 0) &&
                  (e - i == 3 || b[i + 3] == ' ' || b[i + 3] == '\t');
    bool start = marker && b[i] == '-';
    size_t r = i + 3; /* after a marker: "--- value" is content too */
    while (marker && r < e && (b[r] == ' ' || b[r] == '\t')) {
      r++;
    }
    bool content = marker ? (start && r < e && b[r] != '#')
                          : (k < e && b[k] != '#' && b[i] != '%');
    if (start) {
      doc_has_content = false; /* "---" opens the next document */
    }
    if (content) {
      if (!doc_has_content) {
        if (++docs == 2) {
          return ddh_fail(err, DDH_ERR_SYNTAX,
                          "%s:%d: a second YAML document (after the first, ending at or before "
                          "line %d); a ddh file holds one",
                          path, line, content_line);
        }
        doc_has_content = true;
      }
      content_line = line;
    }
    i = e < n && b[e] == '\r' && e + 1 < n && b[e + 1] == '\n' ? e + 2 : e + 1;
  }
  if (docs == 0) {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s: empty: no YAML content (a model needs its nodes, "
                    "components and scenario)", path);
  }
  return DDH_OK;
}

ddh_status ddh_yaml_read(const char *path, const char *what, char **out, ddh_error *err) {
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) {
    return ddh_fail(err, DDH_ERR_IO, "%s: cannot open the %s", path, what);
  }
  /* in chunks, so that a pipe or a device is read as a file is, up to the limit */
  size_t n = 0, cap = 0;
  char *buf = NULL;
  ddh_status st = DDH_OK;
  for (;;) {
    if (n + 4096 + 1 > cap) {
      size_t nc = cap ? 2 * cap : 8192;
      char *nb = nc > (size_t)DDH_MODEL_MAX_BYTES + 8192 ? NULL : realloc(buf, nc);
      if (!nb) {
        st = nc > (size_t)DDH_MODEL_MAX_BYTES + 8192
                 ? ddh_fail(err, DDH_ERR_RANGE, "%s: a YAML file ddh reads has at most %ld MiB",
                            path, DDH_MODEL_MAX_BYTES >> 20)
                 : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
        break;
      }
      buf = nb;
      cap = nc;
    }
    size_t got = fread(buf + n, 1, 4096, f);
    n += got;
    if (got < 4096) {
      break;
    }
  }
  if (!st && ferror(f)) {
    st = ddh_fail(err, DDH_ERR_IO, "%s: cannot read the %s", path, what);
  }
  fclose(f);
  if (!st) {
    buf[n] = '\0';
    st = check_text((const unsigned char *)buf, n, path, err);
  }
  if (st) {
    free(buf);
    return st;
  }
  *out = buf;
  return DDH_OK;
}

/* the number of nodes under n with aliases expanded, counting stops past limit */
static long expanded_size(struct fy_node *n, long limit, int depth, long *aliases,
                          struct fy_node **unresolved) {
  if (!n || depth > 64) {
    return limit + 1;
  }
  if (fy_node_is_alias(n)) {
    ++*aliases;
    struct fy_node *to = fy_node_resolve_alias(n);
    if (!to) { /* no anchor of that name before it: reported as such, not as a bomb */
      *unresolved = *unresolved ? *unresolved : n;
      return 1;
    }
    return expanded_size(to, limit, depth + 1, aliases, unresolved);
  }
  long count = 1;
  void *it = NULL;
  if (fy_node_get_type(n) == FYNT_SEQUENCE) {
    struct fy_node *c;
    while (count <= limit && (c = fy_node_sequence_iterate(n, &it)) != NULL) {
      count += expanded_size(c, limit - count, depth + 1, aliases, unresolved);
    }
  } else if (fy_node_get_type(n) == FYNT_MAPPING) {
    struct fy_node_pair *pr;
    while (count <= limit && (pr = fy_node_mapping_iterate(n, &it)) != NULL) {
      struct fy_node *key = fy_node_pair_key(pr);
      size_t kl = 0;
      const char *kt = key && fy_node_is_scalar(key) ? fy_node_get_scalar(key, &kl) : NULL;
      if (kt && kl == 2 && memcmp(kt, "<<", 2) == 0) {
        ++*aliases; /* a merge key, even of a plain mapping, needs resolving */
      }
      count += expanded_size(key, limit - count, depth + 1, aliases, unresolved);
      count += expanded_size(fy_node_pair_value(pr), limit - count, depth + 1, aliases, unresolved);
    }
  }
  return count;
}

/* Duplicate keys, in every mapping of the document as written (aliases not followed, merge
 * keys skipped: a key given beside a merge overrides it). libfyaml's own check compares
 * each key with all before it, quadratic in a mapping's size; here a mapping of more than
 * a few keys gets a hash table, so that loading stays linear. */
static uint64_t key_hash(const char *s, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; i++) {
    h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
  }
  return h;
}

static ddh_status check_duplicates(struct fy_node *n, const char *path, int depth,
                                   ddh_error *err) {
  if (!n || fy_node_is_alias(n) || depth > 200) {
    return DDH_OK;
  }
  void *it = NULL;
  if (fy_node_get_type(n) == FYNT_SEQUENCE) {
    struct fy_node *c;
    while ((c = fy_node_sequence_iterate(n, &it)) != NULL) {
      ddh_status st = check_duplicates(c, path, depth + 1, err);
      if (st) {
        return st;
      }
    }
    return DDH_OK;
  }
  if (fy_node_get_type(n) != FYNT_MAPPING) {
    return DDH_OK;
  }
  int count = fy_node_mapping_item_count(n);
  size_t cap = 16;
  while (cap < 2 * (size_t)(count > 0 ? count : 1)) {
    cap *= 2;
  }
  struct fy_node **slot = calloc(cap, sizeof *slot);
  if (!slot) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  ddh_status st = DDH_OK;
  struct fy_node_pair *pr;
  while (!st && (pr = fy_node_mapping_iterate(n, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(pr);
    size_t kl = 0;
    const char *kt = k && fy_node_is_scalar(k) && !fy_node_is_alias(k) ? fy_node_get_scalar(k, &kl)
                                                                       : NULL;
    if (kt && !(kl == 2 && memcmp(kt, "<<", 2) == 0)) {
      size_t i = (size_t)key_hash(kt, kl) & (cap - 1);
      for (; slot[i]; i = (i + 1) & (cap - 1)) {
        size_t ol = 0;
        const char *ot = fy_node_get_scalar(slot[i], &ol);
        if (ol == kl && memcmp(ot, kt, kl) == 0) {
          st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: duplicate key \"%.*s\" (first at line %d)",
                        path, node_line(k), (int)(kl > 64 ? 64 : kl), kt, node_line(slot[i]));
          break;
        }
      }
      if (!st) {
        slot[i] = k;
      }
    }
    if (!st) {
      st = check_duplicates(fy_node_pair_value(pr), path, depth + 1, err);
    }
  }
  free(slot);
  return st;
}

/* instances.NAME: {model: FILE, prefix: P, set: {owner.key: value, ...}}: load FILE
 * (relative to the model's folder), apply the overrides, put it into s */
static ddh_status build(const char *text, const char *path, int depth, ddh_spec **out,
                        ddh_error *err);
static ddh_status read_instance(ddh_spec *s, struct fy_node *k, struct fy_node *v, int depth,
                                ddh_error *err) {
  char *inst = scalar_dup(k);
  int line = node_line(k);
  ddh_status st = DDH_OK;
  char *model = NULL, *prefix = NULL;
  struct fy_node *set = NULL, *conn = NULL;
  char **connect = NULL;
  int nconnect = 0;
  ddh_spec *sub = NULL;
  char path[4096];
  if (!inst) {
    return ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: instance names are plain names", s->path, line);
  }
  if (!v || fy_node_get_type(v) != FYNT_MAPPING) {
    st = ddh_fail(err, DDH_ERR_SYNTAX,
                  "%s:%d: instances.%s must be a mapping {model: FILE, prefix: P, set: {...}}",
                  s->path, line, inst);
    goto out;
  }
  void *it = NULL;
  struct fy_node_pair *pr;
  while (!st && (pr = fy_node_mapping_iterate(v, &it)) != NULL) {
    char *key = scalar_dup(fy_node_pair_key(pr));
    struct fy_node *val = fy_node_pair_value(pr);
    int kl = node_line(fy_node_pair_key(pr));
    bool scalar = val && fy_node_get_type(val) == FYNT_SCALAR;
    if (key && strcmp(key, "model") == 0 && scalar) {
      model = scalar_dup(val);
    } else if (key && strcmp(key, "prefix") == 0 && scalar) {
      prefix = scalar_dup(val);
    } else if (key && strcmp(key, "set") == 0 && val && fy_node_get_type(val) == FYNT_MAPPING) {
      set = val;
    } else if (key && strcmp(key, "connect") == 0 && val && fy_node_get_type(val) == FYNT_MAPPING) {
      conn = val;
    } else {
      st = ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: instances.%s.%s: expected model: FILE, prefix: NAME_, set: "
                    "{owner.key: value, ...} or connect: {component.port: node, ...}",
                    s->path, kl, inst, key ? key : "?");
    }
    free(key);
  }
  if (!st && (!model || !model[0])) {
    st = ddh_fail(err, DDH_ERR_KEY, "%s:%d: instances.%s: model: FILE is required", s->path, line,
                  inst);
  }
  if (st) {
    goto out;
  }
  if (depth >= DDH_INSTANCE_DEPTH) {
    st = ddh_fail(err, DDH_ERR_NETLIST,
                  "%s:%d: instances.%s: sub-models nested more than %d deep (does %s include "
                  "itself?)",
                  s->path, line, inst, DDH_INSTANCE_DEPTH, model);
    goto out;
  }
  const char *slash = strrchr(s->path, '/');
  if (model[0] == '/' || !slash) {
    snprintf(path, sizeof path, "%s", model);
  } else {
    snprintf(path, sizeof path, "%.*s/%s", (int)(slash - s->path), s->path, model);
  }
  st = build(NULL, path, depth + 1, &sub, err);
  if (st) {
    /* say which instance, unless the message is about this model already (a cycle) */
    size_t pl = strlen(s->path);
    if (err && !(strncmp(err->msg, s->path, pl) == 0 && err->msg[pl] == ':')) {
      char why[sizeof err->msg];
      snprintf(why, sizeof why, "%s", err->msg);
      st = ddh_fail(err, st, "%s:%d: instances.%s: %s", s->path, line, inst, why);
    }
    goto out;
  }
  /* the instance's overrides, as --set assignments on the sub-model */
  it = NULL;
  while (!st && set && (pr = fy_node_mapping_iterate(set, &it)) != NULL) {
    spec_entry tmp = {0};
    char *key = scalar_dup(fy_node_pair_key(pr));
    tmp.key = key;
    tmp.line = node_line(fy_node_pair_key(pr));
    st = key ? read_value(fy_node_pair_value(pr), &tmp, s->path, err)
             : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    size_t n = (key ? strlen(key) : 0) + 8 + (tmp.text ? strlen(tmp.text) : 0);
    for (int i = 0; i < 2 * tmp.nrows; i++) {
      n += strlen(tmp.cells[i]) + 6;
    }
    char *assign = st ? NULL : malloc(n);
    if (!st && !assign) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    if (assign) {
      size_t at = (size_t)snprintf(assign, n, "%s=%s", key, tmp.text ? tmp.text : "[");
      for (int i = 0; !tmp.text && i < tmp.nrows; i++) {
        at += (size_t)snprintf(assign + at, n - at, "%s[%s, %s]", i ? ", " : "", tmp.cells[2 * i],
                               tmp.cells[2 * i + 1]);
      }
      if (!tmp.text) {
        snprintf(assign + at, n - at, "]");
      }
      /* the entry keeps this file's line (its origin is a copy of the path: the model's own
       * settings are those whose origin is s->path itself) */
      st = ddh_spec_set_at(sub, assign, s->path, tmp.line, err);
    }
    free(assign);
    free(tmp.text);
    for (int i = 0; i < 2 * tmp.nrows; i++) {
      free(tmp.cells[i]);
    }
    free(tmp.cells);
    free(key);
  }
  /* connect: component.port -> a node (or component) of this model, by its own name */
  int nc = conn ? fy_node_mapping_item_count(conn) : 0;
  connect = nc > 0 ? calloc((size_t)(2 * nc), sizeof *connect) : NULL;
  if (!st && nc > 0 && !connect) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  it = NULL;
  while (!st && connect && (pr = fy_node_mapping_iterate(conn, &it)) != NULL) {
    struct fy_node *cv = fy_node_pair_value(pr);
    if (!cv || fy_node_get_type(cv) != FYNT_SCALAR) {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: instances.%s.connect: values are node names",
                    s->path, node_line(fy_node_pair_key(pr)), inst);
      break;
    }
    connect[2 * nconnect] = scalar_dup(fy_node_pair_key(pr));
    connect[2 * nconnect + 1] = scalar_dup(cv);
    nconnect++;
    if (!connect[2 * nconnect - 2] || !connect[2 * nconnect - 1]) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  if (!st) {
    char pfx[DDH_NAME_MAX];
    snprintf(pfx, sizeof pfx, "%s", prefix ? prefix : inst);
    if (!prefix && strlen(pfx) + 1 < sizeof pfx) {
      strcat(pfx, "_");
    }
    st = ddh_spec_instantiate(s, inst, sub, pfx, connect, nconnect, err);
  }
out:
  for (int i = 0; i < 2 * nconnect; i++) {
    free(connect[i]);
  }
  free(connect);
  ddh_spec_free(sub);
  free(model);
  free(prefix);
  free(inst);
  return st;
}

/* libfyaml writes "line:col: error: message" after the file's name or "<memory-@...>":
 * the message, its line and column (0 if none) */
static const char *diag_where(const char *path, const char *msg, int *line, int *col) {
  const char *m = msg;
  const char *base = strrchr(path, '/');
  base = base ? base + 1 : path;
  if (strncmp(m, path, strlen(path)) == 0) {
    m += strlen(path);
  } else if (strncmp(m, base, strlen(base)) == 0) {
    m += strlen(base);
  } else if (*m == '<' && strchr(m, '>')) {
    m = strchr(m, '>') + 1; /* the buffer libfyaml read */
  }
  while (*m == ':' || *m == ' ') {
    m++;
  }
  int used = 0;
  *line = *col = 0;
  if (sscanf(m, "%d:%d:%n", line, col, &used) == 2 && used > 0) {
    m += used;
  }
  while (*m == ' ') {
    m++;
  }
  if (strncmp(m, "error:", 6) == 0) {
    m += 6;
  }
  while (*m == ' ') {
    m++;
  }
  return m;
}

static ddh_status build(const char *text, const char *path, int depth, ddh_spec **out,
                        ddh_error *err) {
  *out = NULL;
  ddh_spec *s = calloc(1, sizeof *s);
  if (!s) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  s->path = ddh_spec_dupn(path, strlen(path));
  if (!s->path) {
    ddh_spec_free(s);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  ddh_status st = ddh_units_create(&s->units, err);
  if (st) {
    ddh_spec_free(s);
    return st;
  }
  struct fy_diag_cfg dcfg;
  diag_text dt = {{0}};
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = quiet_output;
  dcfg.user = &dt;
  dcfg.colorize = false;
  dcfg.show_source = false;
  dcfg.show_type = false;
  dcfg.show_module = false;
  dcfg.show_position = true;
  struct fy_diag *diag = fy_diag_create(&dcfg);
  if (!diag) {
    ddh_spec_free(s);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  /* the text, read once and checked before libfyaml sees it (its documents point into it) */
  char *owned = NULL;
  st = text ? check_text((const unsigned char *)text, strlen(text), path, err)
            : ddh_yaml_read(path, "model file", &owned, err);
  if (st) {
    fy_diag_unref(diag);
    ddh_spec_free(s);
    return st;
  }
  /* duplicate keys are found by check_duplicates (in linear time) */
  struct fy_parse_cfg cfg = {
      .search_path = "", .flags = FYPCF_QUIET | FYPCF_ALLOW_DUPLICATE_KEYS, .diag = diag};
  struct fy_document *doc = fy_document_build_from_string(&cfg, text ? text : owned, FY_NT);
  if (!doc) {
    if (dt.msg[0]) {
      int line, col;
      const char *m = diag_where(path, dt.msg, &line, &col);
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d:%d: YAML syntax: %s", path, line, col, m);
    } else {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: not a valid YAML document", path);
    }
    fy_diag_unref(diag);
    free(owned);
    ddh_spec_free(s);
    return st;
  }
  struct fy_node *root = fy_document_root(doc);
  long aliases = 0;
  if (root && (st = check_duplicates(root, path, 0, err)) != DDH_OK) {
    goto done;
  }
  struct fy_node *unresolved = NULL;
  long expanded = root ? expanded_size(root, DDH_YAML_MAX_NODES, 0, &aliases, &unresolved) : 0;
  if (unresolved) {
    size_t al = 0;
    const char *an = fy_node_get_scalar(unresolved, &al);
    st = ddh_fail(err, DDH_ERR_SYNTAX,
                  "%s:%d: YAML alias *%.*s: no anchor &%.*s before it (an anchor must come "
                  "first, in the same file)",
                  path, node_line(unresolved), an ? (int)(al < 60 ? al : 60) : 1, an ? an : "?",
                  an ? (int)(al < 60 ? al : 60) : 1, an ? an : "?");
    goto done;
  }
  if (expanded > DDH_YAML_MAX_NODES) {
    st = ddh_fail(err, DDH_ERR_SYNTAX,
                  "%s: its YAML aliases expand to more than %ld nodes (nested aliases of "
                  "aliases?)",
                  path, DDH_YAML_MAX_NODES);
    goto done;
  }
  /* resolving costs libfyaml time quadratic in the mapping sizes: only when there is
   * something to resolve. Its merge keys need its own duplicate-key mode, so such a
   * document (small: templates) is parsed again in that mode first. */
  if (root && aliases > 0) {
    fy_document_destroy(doc);
    cfg.flags = FYPCF_QUIET;
    doc = fy_document_build_from_string(&cfg, text ? text : owned, FY_NT);
    if (!doc) {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: YAML syntax%s%s", path, dt.msg[0] ? ": " : "",
                    dt.msg);
      fy_diag_unref(diag);
      free(owned);
      ddh_spec_free(s);
      return st;
    }
  }
  if (root && aliases > 0 && fy_document_resolve(doc) != 0) {
    int line, col;
    const char *m = diag_where(path, dt.msg, &line, &col);
    st = dt.msg[0] ? ddh_fail(err, DDH_ERR_SYNTAX,
                              "%s:%d:%d: YAML anchors and aliases could not be resolved: %s", path,
                              line, col, m)
                   : ddh_fail(err, DDH_ERR_SYNTAX,
                              "%s: YAML anchors and aliases could not be resolved", path);
    goto done;
  }
  root = fy_document_root(doc);
  struct fy_node *instances = NULL;
  if (!root || fy_node_get_type(root) != FYNT_MAPPING) {
    st = ddh_fail(err, DDH_ERR_SYNTAX,
                  "%s:1: a model file is a mapping with nodes:, components: and scenario:", path);
    goto done;
  }
  void *it = NULL;
  struct fy_node_pair *pair;
  while ((pair = fy_node_mapping_iterate(root, &it)) != NULL) {
    struct fy_node *k = fy_node_pair_key(pair);
    struct fy_node *v = fy_node_pair_value(pair);
    char *key = k ? scalar_dup(k) : NULL;
    int line = k ? node_line(k) : 0;
    if (!key) {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: top-level keys must be names", path);
      goto done;
    }
    if (!v) {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: %s is empty", path, line, key);
      free(key);
      goto done;
    }
    int sec = -1;
    for (int i = 0; i < SEC_COUNT; i++) {
      if (strcmp(key, ddh_spec_sec_names[i]) == 0) {
        sec = i;
      }
    }
    if (sec >= 0) {
      s->sec[sec].name = key;
      s->sec[sec].line = line;
      s->sec[sec].origin = s->path;
      st = read_block(v, &s->sec[sec], ddh_spec_sec_names[sec], s->path, err);
    } else if (strcmp(key, "nodes") == 0) {
      st = read_list(v, &s->nodes, &s->nnodes, &s->capnodes, "node", s->path, line, err);
      free(key);
    } else if (strcmp(key, "components") == 0) {
      st = read_list(v, &s->comps, &s->ncomps, &s->capcomps, "component", s->path, line, err);
      free(key);
    } else if (strcmp(key, "templates") == 0 || strncmp(key, "x-", 2) == 0) {
      free(key); /* holders of YAML anchors, for aliases elsewhere: not read themselves */
    } else if (strcmp(key, "instances") == 0) {
      free(key);
      if (fy_node_get_type(v) != FYNT_MAPPING) {
        st = ddh_fail(err, DDH_ERR_SYNTAX,
                      "%s:%d: instances must be a mapping of name: {model: FILE, ...}", path, line);
      }
      instances = v;
    } else if (strcmp(key, "name") == 0 || strcmp(key, "description") == 0) {
      char **slot = key[0] == 'n' ? &s->name : &s->description;
      free(key);
      if (fy_node_get_type(v) != FYNT_SCALAR) {
        st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: name and description are text", path, line);
      } else {
        free(*slot);
        *slot = scalar_dup(v);
      }
    } else {
      st = ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: unknown top-level key \"%s\" (allowed: name, description, fluid, "
                    "environment, solver, nodes, components, instances, scenario; templates or "
                    "x-NAME for YAML anchors)",
                    path, line, key);
      free(key);
    }
    if (st) {
      goto done;
    }
  }
  /* the sub-models, after the model's own settings (which win over theirs) */
  it = NULL;
  while (instances && (pair = fy_node_mapping_iterate(instances, &it)) != NULL) {
    st = read_instance(s, fy_node_pair_key(pair), fy_node_pair_value(pair), depth, err);
    if (st) {
      goto done;
    }
  }
  if (s->nnodes + s->ncomps > DDH_MAX_ELEMENTS) {
    st = ddh_fail(err, DDH_ERR_RANGE,
                  "%s: %d nodes and %d components; a model has at most %d of them together",
                  path, s->nnodes, s->ncomps, DDH_MAX_ELEMENTS);
    goto done;
  }
  /* node names and component names share one namespace, for --set (a hash of the node
   * names, so that the check is linear) */
  {
    size_t cap = 16;
    while (cap < 2 * (size_t)s->nnodes + 2) {
      cap *= 2;
    }
    int *slot = malloc(cap * sizeof *slot);
    if (!slot) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      goto done;
    }
    for (size_t i = 0; i < cap; i++) {
      slot[i] = -1;
    }
    for (int i = 0; i < s->nnodes; i++) {
      const char *nm = s->nodes[i].name;
      size_t h = (size_t)key_hash(nm, strlen(nm)) & (cap - 1);
      while (slot[h] >= 0) {
        h = (h + 1) & (cap - 1);
      }
      slot[h] = i;
    }
    for (int j = 0; j < s->ncomps && !st; j++) {
      const char *nm = s->comps[j].name;
      for (size_t h = (size_t)key_hash(nm, strlen(nm)) & (cap - 1); slot[h] >= 0;
           h = (h + 1) & (cap - 1)) {
        if (strcmp(s->nodes[slot[h]].name, nm) == 0) {
          st = ddh_fail(err, DDH_ERR_KEY,
                        "%s:%d: \"%s\" names both a node and a component; names must be unique",
                        path, s->comps[j].line, nm);
          break;
        }
      }
    }
    free(slot);
    if (st) {
      goto done;
    }
  }
done:
  fy_document_destroy(doc);
  fy_diag_unref(diag);
  free(owned);
  if (st) {
    ddh_spec_free(s);
    return st;
  }
  *out = s;
  return DDH_OK;
}

ddh_status ddh_spec_load(const char *path, ddh_spec **out, ddh_error *err) {
  if (!path || !out) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_spec_load: path and out are required");
  }
  return build(NULL, path, 0, out, err);
}

ddh_status ddh_spec_load_string(const char *text, const char *name, ddh_spec **out,
                                ddh_error *err) {
  if (!text || !out) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_spec_load_string: text and out are required");
  }
  return build(text, name ? name : "<string>", 0, out, err);
}

/* "a.b=value": set key b of section/node/component a. The value may be a YAML table. */

/* load + overrides + compile (here, with the YAML reader, not in compile.c, so that the
 * FMU binary's core has no YAML) */
ddh_status ddh_model_load(const char *path, const char *const *sets, int nsets, ddh_model **out,
                          ddh_error *err) {
  ddh_spec *s = NULL;
  ddh_status st = ddh_spec_load(path, &s, err);
  for (int i = 0; !st && i < nsets; i++) {
    st = ddh_spec_set(s, sets[i], err);
  }
  if (!st) {
    st = ddh_model_compile(s, out, err);
  }
  ddh_spec_free(s);
  return st;
}
