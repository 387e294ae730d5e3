/* csv.c - the run's time series as CSV: time_s, then one column per output channel, in
 * the C locale. Written to PATH.tmp.XXXXXX and renamed into place on commit, so a failed
 * or interrupted run never leaves a half-written file under the user's name. */
#define _POSIX_C_SOURCE 200809L
#include "sim/data.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct ddh_csv {
  FILE *f;
  char *path, *tmp;
  int ny;
  locale_t c;
  bool failed;
};

ddh_status ddh_csv_open(const ddh_model *m, const char *path, ddh_csv **out, ddh_error *err) {
  *out = NULL;
  ddh_csv *w = calloc(1, sizeof *w);
  size_t n = strlen(path);
  if (!w || !(w->path = malloc(n + 1)) || !(w->tmp = malloc(n + 16))) {
    if (w) {
      free(w->path);
    }
    free(w);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  memcpy(w->path, path, n + 1);
  snprintf(w->tmp, n + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(w->tmp);
  if (fd >= 0) {
    fchmod(fd, 0644); /* mkstemp makes it private; the result is an ordinary file */
  }
  if (fd < 0 || !(w->f = fdopen(fd, "w"))) {
    if (fd >= 0) {
      close(fd);
      unlink(w->tmp);
    }
    free(w->path);
    free(w->tmp);
    free(w);
    return ddh_fail(err, DDH_ERR_IO, "%s: cannot create the output file", path);
  }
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
  free(w->path);
  free(w->tmp);
  free(w);
}

ddh_status ddh_csv_commit(ddh_csv *w, ddh_error *err) {
  /* every step runs, whatever the earlier ones said */
  bool bad = w->failed;
  bad = (fflush(w->f) != 0) || bad;
  bad = (ferror(w->f) != 0) || bad;
  bad = (fclose(w->f) != 0) || bad;
  ddh_status st = DDH_OK;
  if (bad || rename(w->tmp, w->path) != 0) {
    unlink(w->tmp);
    st = ddh_fail(err, DDH_ERR_IO, "%s: writing the output failed", w->path);
  }
  csv_free(w);
  return st;
}

void ddh_csv_abort(ddh_csv *w) {
  if (!w) {
    return;
  }
  fclose(w->f);
  unlink(w->tmp);
  csv_free(w);
}
