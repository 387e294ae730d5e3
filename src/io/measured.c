/* measured.c - measured data from CSV (libcsv): a header row of column names, then rows of
 * numbers (C locale). The requested columns are converted from their units into SI. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <csv.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DDH_CSV_FIELD_MAX 65536 /* the longest field (a name or a number) [bytes] */

typedef struct reader {
  const char *path;
  int ncols;
  const char *const *names;
  int *index;   /* file column of each requested column */
  double *conv_a, *conv_b; /* SI = a * value + b for each requested column */
  double **cols;
  int rows, cap, field, line;
  bool header_done;
  ddh_status st;
  ddh_error *err;
  char **header;
  int nheader;
} reader;

static void on_field(void *s, size_t len, void *user) {
  reader *r = user;
  if (r->st) {
    return;
  }
  const char *text = s ? (const char *)s : "";
  int f = r->field++;
  if (!r->header_done && f == 0 && len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0) {
    text += 3; /* a UTF-8 byte-order mark before the first name */
    len -= 3;
  }
  if (!r->header_done) {
    char **h = realloc(r->header, (size_t)(r->nheader + 1) * sizeof *h);
    if (!h) {
      r->st = ddh_fail(r->err, DDH_ERR_NOMEM, "out of memory");
      return;
    }
    r->header = h;
    h[r->nheader] = malloc(len + 1);
    if (!h[r->nheader]) {
      r->st = ddh_fail(r->err, DDH_ERR_NOMEM, "out of memory");
      return;
    }
    memcpy(h[r->nheader], text, len);
    h[r->nheader][len] = 0;
    r->nheader++;
    return;
  }
  for (int k = 0; k < r->ncols; k++) {
    if (r->index[k] != f) {
      continue;
    }
    double v;
    const char *end;
    if (!ddh_parse_number(text, &v, &end) || *end) {
      r->st = ddh_fail(r->err, DDH_ERR_UNIT, "%s:%d: column \"%s\": \"%.*s\" is not a number",
                       r->path, r->line, r->names[k], (int)(len > 40 ? 40 : len), text);
      return;
    }
    double si = r->conv_a[k] * v + r->conv_b[k];
    if (!isfinite(si)) {
      r->st = ddh_fail(r->err, DDH_ERR_RANGE,
                       "%s:%d: column \"%s\": \"%.*s\" is not a finite number", r->path,
                       r->line, r->names[k], (int)(len > 40 ? 40 : len), text);
      return;
    }
    r->cols[k][r->rows] = si;
  }
}

static void on_row(int c, void *user) {
  (void)c;
  reader *r = user;
  if (r->st) {
    return;
  }
  if (!r->header_done) {
    r->header_done = true;
    for (int k = 0; k < r->ncols; k++) {
      r->index[k] = -1;
      for (int j = 0; j < r->nheader; j++) {
        if (strcmp(r->header[j], r->names[k]) == 0) {
          r->index[k] = j;
        }
      }
      if (r->index[k] < 0) {
        r->st = ddh_fail(r->err, DDH_ERR_KEY, "%s:1: no column \"%s\" in the header", r->path,
                         r->names[k]);
        return;
      }
    }
  } else {
    if (r->field < r->nheader) {
      r->st = ddh_fail(r->err, DDH_ERR_SYNTAX, "%s:%d: %d fields, the header has %d", r->path,
                       r->line, r->field, r->nheader);
      return;
    }
    r->rows++;
  }
  r->line++;
  r->field = 0;
  /* room for the next row */
  if (r->rows == r->cap) {
    r->cap = r->cap ? 2 * r->cap : 1024;
    for (int k = 0; k < r->ncols; k++) {
      double *c2 = realloc(r->cols[k], (size_t)r->cap * sizeof(double));
      if (!c2) {
        r->st = ddh_fail(r->err, DDH_ERR_NOMEM, "out of memory");
        return;
      }
      r->cols[k] = c2;
    }
  }
}

ddh_status ddh_csv_read(const char *path, int ncols, const char *const *names,
                        const char *const *units, const char *const *si_units, double **cols,
                        int *nrows, ddh_error *err) {
  *nrows = 0;
  for (int k = 0; k < ncols; k++) {
    cols[k] = NULL;
  }
  FILE *f = fopen(path, "rb");
  if (!f) {
    return ddh_fail(err, DDH_ERR_IO, "%s: cannot open the measured data", path);
  }
  reader r = {0};
  r.path = path;
  r.ncols = ncols;
  r.names = names;
  r.cols = cols;
  r.err = err;
  r.line = 1;
  r.index = calloc((size_t)ncols + 1, sizeof(int));
  r.conv_a = calloc((size_t)ncols + 1, sizeof(double));
  r.conv_b = calloc((size_t)ncols + 1, sizeof(double));
  ddh_units *u = NULL;
  ddh_status st = (!r.index || !r.conv_a || !r.conv_b) ? ddh_fail(err, DDH_ERR_NOMEM, "out of memory")
                                                       : ddh_units_create(&u, err);
  /* each unit as a linear map into SI, from two points (offsets like degC allowed) */
  for (int k = 0; !st && k < ncols; k++) {
    const char *unit = units && units[k] ? units[k] : "";
    r.conv_a[k] = 1.0;
    r.conv_b[k] = 0.0;
    if (!unit[0]) {
      continue;
    }
    char t0[160], t1[160], why[200];
    snprintf(t0, sizeof t0, "0 %s", unit);
    snprintf(t1, sizeof t1, "1 %s", unit);
    double v0, v1;
    /* a quantity with an angle (a speed in rad/s) takes a unit that names one (rpm, rad/s,
     * deg/s), as in model files: Hz or 1/s would be read 2 pi off */
    bool angle = strstr(si_units[k], "rad") != NULL;
    if (!ddh_units_to_si(u, t0, si_units[k], angle, &v0, why, sizeof why) ||
        !ddh_units_to_si(u, t1, si_units[k], angle, &v1, why, sizeof why)) {
      st = ddh_fail(err, DDH_ERR_UNIT, "column \"%s\": %s", names[k], why);
    } else {
      r.conv_a[k] = v1 - v0;
      r.conv_b[k] = v0;
    }
  }
  ddh_units_free(u);
  struct csv_parser p;
  if (!st && csv_init(&p, CSV_APPEND_NULL) != 0) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "cannot start the CSV parser");
  }
  if (!st) {
    /* first row's storage */
    r.cap = 1024;
    for (int k = 0; k < ncols && !r.st; k++) {
      cols[k] = malloc((size_t)r.cap * sizeof(double));
      if (!cols[k]) {
        r.st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      }
    }
    char buf[65536];
    size_t n;
    while (!r.st && (n = fread(buf, 1, sizeof buf, f)) > 0) {
      if (csv_parse(&p, buf, n, on_field, on_row, &r) != n) {
        r.st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: CSV: %s", path, r.line,
                        csv_strerror(csv_error(&p)));
      } else if (p.entry_pos > DDH_CSV_FIELD_MAX) {
        /* a field that never ends (e.g. /dev/zero) would take all memory */
        r.st = ddh_fail(err, DDH_ERR_SYNTAX, "%s:%d: a field longer than %d bytes", path, r.line,
                        DDH_CSV_FIELD_MAX);
      }
    }
    if (!r.st) {
      csv_fini(&p, on_field, on_row, &r);
    }
    csv_free(&p);
    st = r.st;
    if (!st && r.rows == 0) {
      st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: no data rows", path);
    }
  }
  fclose(f);
  for (int j = 0; j < r.nheader; j++) {
    free(r.header[j]);
  }
  free(r.header);
  free(r.index);
  free(r.conv_a);
  free(r.conv_b);
  if (st) {
    for (int k = 0; k < ncols; k++) {
      free(cols[k]);
      cols[k] = NULL;
    }
    return st;
  }
  *nrows = r.rows;
  return DDH_OK;
}
