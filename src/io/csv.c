/* csv.c - the run's time series as CSV: time_s, then one column per output channel, in
 * the C locale. Written through an outfile (include/ddh/outfile.h), so a failed or
 * interrupted run never leaves a half-written file under the user's name. */
#define _POSIX_C_SOURCE 200809L
#include "sim/data.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct ddh_csv {
  ddh_outfile *of;
  FILE *f;
  int ny;
  locale_t c;
  bool failed;
};

ddh_status ddh_csv_open(const ddh_model *m, const char *path, ddh_csv **out, ddh_error *err) {
  *out = NULL;
  ddh_csv *w = calloc(1, sizeof *w);
  if (!w) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  ddh_status st = ddh_outfile_open(path, &w->of, err);
  if (st) {
    free(w);
    return st;
  }
  w->f = ddh_outfile_stream(w->of);
  w->ny = ddh_output_count(m);
  w->c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  fputs("time_s", w->f);
  for (int i = 0; i < w->ny; i++) {
    fprintf(w->f, ",%s", ddh_output_name(m, i));
  }
  fputc('\n', w->f);
  *out = w;
  return DDH_OK;
}

ddh_status ddh_csv_row(ddh_csv *w, double t, const double *y) {
  locale_t old = w->c ? uselocale(w->c) : (locale_t)0;
  int r = fprintf(w->f, "%.10g", t);
  for (int i = 0; i < w->ny && r >= 0; i++) {
    r = isnan(y[i]) ? fputs(",", w->f) : fprintf(w->f, ",%.10g", y[i]);
  }
  if (r >= 0) {
    r = fputc('\n', w->f);
  }
  if (w->c) {
    uselocale(old);
  }
  if (r < 0) {
    w->failed = true;
    return DDH_ERR_IO;
  }
  return DDH_OK;
}

static void csv_free(ddh_csv *w) {
  if (w->c) {
    freelocale(w->c);
  }
  free(w);
}

ddh_status ddh_csv_commit(ddh_csv *w, ddh_error *err) {
  ddh_status st = DDH_OK;
  if (w->failed) {
    st = ddh_fail(err, DDH_ERR_IO, "%s: writing the output failed", ddh_outfile_path(w->of));
    ddh_outfile_abort(w->of);
  } else {
    st = ddh_outfile_commit(w->of, err);
  }
  csv_free(w);
  return st;
}

void ddh_csv_abort(ddh_csv *w) {
  if (!w) {
    return;
  }
  ddh_outfile_abort(w->of);
  csv_free(w);
}
