/* csv.c - the run's time series as CSV: time_s, then one column per output channel, every
 * number the shortest decimal that reads back to the same double (ddh_dtoa: a reader gets
 * the run's values bit for bit), an empty field for NaN. Written through an outfile
 * (include/ddh/outfile.h), so a failed or interrupted run never leaves a half-written file
 * under the user's name.
 *
 * Formatting costs more than the run that produces the rows (44 numbers a row at 1 ms), so
 * it runs beside it: ddh_csv_row copies the row into a chunk of CSV_ROWS rows; a full chunk
 * is handed to a worker thread. A thread formats a chunk into its own scratch text, which
 * stays in its processor's cache, and writes it out from there when it is the next due;
 * a chunk finished before an earlier one is copied into a text of its own, which whoever
 * writes the earlier one writes after it (a ring of chunk texts written cold costs a
 * quarter more than the formatting itself). When four chunks wait, the row call formats
 * one itself, leaving the worker the others, so that the run and the worker keep both
 * processors busy (a third thread would only take turns with them; helping at a smaller
 * backlog leaves the worker idle while the run formats); it waits only when every chunk is
 * in flight. Commit hands over the last partial chunk, helps with what is
 * left and joins the worker; with one processor (or no thread to be had) rows are
 * formatted and written in the calling thread. */
#define _POSIX_C_SOURCE 200809L
#include "sim/data.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CSV_ROWS 128
#define CSV_MAX_THREADS 3
/* a number, its separator; the last one's scratch (DDH_DTOA_MAX) */
#define CSV_FIELD 26

enum { CHUNK_FREE, CHUNK_FILLED, CHUNK_FORMATTING, CHUNK_FORMATTED };

typedef struct csv_chunk {
  int state, rows;
  long seq;
  double *y;  /* rows x (ny + 1): t, then the outputs */
  char *text; /* its text when it was formatted out of turn */
  size_t len;
} csv_chunk;

typedef struct csv_slot { /* a thread's: the caller's (0) or a worker's */
  struct ddh_csv *w;
  char *scratch;
} csv_slot;

struct ddh_csv {
  ddh_outfile *of;
  FILE *f;
  int ny;
  bool failed; /* a write failed (under mu once threads run) */
  int nthreads, nchunks;
  pthread_t th[CSV_MAX_THREADS];
  csv_slot slot[CSV_MAX_THREADS + 1];
  csv_chunk *ch;
  long fill;       /* the chunk being filled: ch[fill % nchunks] */
  long next_write; /* the next chunk to write out */
  bool writing, stop;
  pthread_mutex_t mu;
  pthread_cond_t work, freed;
};

static size_t text_size(int ny) {
  return (size_t)CSV_ROWS * (size_t)(ny + 1) * CSV_FIELD + DDH_DTOA_MAX;
}

static size_t format_rows(const double *y, int rows, int ny, char *text) {
  char *s = text;
  for (int r = 0; r < rows; r++, y += ny + 1) {
    s += ddh_dtoa_fields(y, ny + 1, s);
    *s++ = '\n';
  }
  return (size_t)(s - text);
}

static bool write_text(ddh_csv *w, const char *text, size_t len) {
  return fwrite(text, 1, len, w->f) == len;
}

/* with mu held: write `text` as the due chunk c (unlocked while writing), then free c */
static void write_chunk(ddh_csv *w, csv_chunk *c, const char *text) {
  w->writing = true;
  pthread_mutex_unlock(&w->mu);
  bool ok = w->failed || write_text(w, text, c->len);
  pthread_mutex_lock(&w->mu);
  w->failed = w->failed || !ok;
  w->writing = false;
  c->state = CHUNK_FREE;
  c->rows = 0;
  w->next_write++;
  pthread_cond_broadcast(&w->freed);
}

/* with mu held: write out, in order, every chunk formatted out of turn that is now due,
 * unless another thread is writing (it will take these too) */
static void write_due(ddh_csv *w) {
  while (!w->writing) {
    csv_chunk *due = &w->ch[w->next_write % w->nchunks];
    if (due->state != CHUNK_FORMATTED || due->seq != w->next_write) {
      break;
    }
    write_chunk(w, due, due->text);
  }
}

/* with mu held: format the oldest filled chunk in the slot's scratch, if at least
 * `waiting` chunks wait (false if they do not); write it out if it is due once the
 * writing under way ends, else leave it in its own text; then what is due after it */
static bool format_one(csv_slot *sl, int waiting) {
  ddh_csv *w = sl->w;
  csv_chunk *c = NULL;
  int n = 0;
  for (int i = 0; i < w->nchunks; i++) {
    csv_chunk *k = &w->ch[i];
    if (k->state == CHUNK_FILLED) {
      n++;
      c = !c || k->seq < c->seq ? k : c;
    }
  }
  if (n < waiting) {
    return false;
  }
  c->state = CHUNK_FORMATTING;
  pthread_mutex_unlock(&w->mu);
  c->len = format_rows(c->y, c->rows, w->ny, sl->scratch);
  pthread_mutex_lock(&w->mu);
  while (w->writing && w->next_write < c->seq) { /* it may be next: wait for that write */
    pthread_cond_wait(&w->freed, &w->mu);
  }
  if (!w->writing && w->next_write == c->seq) {
    write_chunk(w, c, sl->scratch);
  } else {
    pthread_mutex_unlock(&w->mu);
    memcpy(c->text, sl->scratch, c->len);
    pthread_mutex_lock(&w->mu);
    c->state = CHUNK_FORMATTED;
  }
  write_due(w);
  return true;
}

static void *csv_worker(void *arg) {
  csv_slot *sl = arg;
  ddh_csv *w = sl->w;
  pthread_mutex_lock(&w->mu);
  for (;;) {
    if (format_one(sl, 1)) {
      continue;
    }
    if (w->stop) {
      break;
    }
    pthread_cond_wait(&w->work, &w->mu);
  }
  pthread_mutex_unlock(&w->mu);
  return NULL;
}

static void csv_free(ddh_csv *w) {
  for (int i = 0; i <= CSV_MAX_THREADS; i++) {
    free(w->slot[i].scratch);
  }
  if (w->ch) {
    for (int i = 0; i < w->nchunks; i++) {
      free(w->ch[i].y);
      free(w->ch[i].text);
    }
    free(w->ch);
  }
  if (w->nthreads > 0) {
    pthread_mutex_destroy(&w->mu);
    pthread_cond_destroy(&w->work);
    pthread_cond_destroy(&w->freed);
  }
  free(w);
}

/* stop the pool after it has written everything handed over */
static void csv_join(ddh_csv *w) {
  if (w->nthreads <= 0) {
    return;
  }
  pthread_mutex_lock(&w->mu);
  w->stop = true;
  pthread_cond_broadcast(&w->work);
  pthread_mutex_unlock(&w->mu);
  for (int i = 0; i < w->nthreads; i++) {
    pthread_join(w->th[i], NULL);
  }
}

ddh_status ddh_csv_open(const ddh_model *m, const char *path, ddh_csv **out, ddh_error *err) {
  *out = NULL;
  ddh_csv *w = calloc(1, sizeof *w);
  if (!w) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  w->ny = ddh_output_count(m);
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  /* the workers, besides the thread that runs the simulation */
  int want = ncpu > 1 ? (ncpu - 1 > CSV_MAX_THREADS ? CSV_MAX_THREADS : (int)ncpu - 1) : 0;
  w->nchunks = want ? 2 * want + 4 : 1;
  w->ch = calloc((size_t)w->nchunks, sizeof *w->ch);
  bool ok = w->ch != NULL;
  for (int i = 0; ok && i < w->nchunks; i++) {
    w->ch[i].y = malloc((size_t)CSV_ROWS * (size_t)(w->ny + 1) * sizeof(double));
    w->ch[i].text = malloc(text_size(w->ny));
    ok = w->ch[i].y && w->ch[i].text;
  }
  for (int i = 0; ok && want && i <= want; i++) {
    w->slot[i].w = w;
    w->slot[i].scratch = malloc(text_size(w->ny));
    ok = w->slot[i].scratch != NULL;
  }
  if (!ok) {
    csv_free(w);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  ddh_status st = ddh_outfile_open(path, &w->of, err);
  if (st) {
    csv_free(w);
    return st;
  }
  w->f = ddh_outfile_stream(w->of);
  fputs("time_s", w->f);
  for (int i = 0; i < w->ny; i++) {
    fprintf(w->f, ",%s", ddh_output_name(m, i));
  }
  fputc('\n', w->f);
  if (want && !pthread_mutex_init(&w->mu, NULL)) {
    pthread_cond_init(&w->work, NULL);
    pthread_cond_init(&w->freed, NULL);
    while (w->nthreads < want &&
           !pthread_create(&w->th[w->nthreads], NULL, csv_worker, &w->slot[w->nthreads + 1])) {
      w->nthreads++;
    }
    if (w->nthreads == 0) { /* no threads: the caller formats */
      pthread_cond_destroy(&w->work);
      pthread_cond_destroy(&w->freed);
      pthread_mutex_destroy(&w->mu);
    }
  }
  *out = w;
  return DDH_OK;
}

ddh_status ddh_csv_row(ddh_csv *w, double t, const double *y) {
  csv_chunk *c = &w->ch[w->nthreads > 0 ? w->fill % w->nchunks : 0];
  double *row = c->y + (size_t)c->rows * (size_t)(w->ny + 1);
  row[0] = t;
  memcpy(row + 1, y, (size_t)w->ny * sizeof *y);
  if (++c->rows < CSV_ROWS) {
    return DDH_OK;
  }
  if (w->nthreads <= 0) {
    c->len = format_rows(c->y, c->rows, w->ny, c->text);
    c->rows = 0;
    w->failed = w->failed || !write_text(w, c->text, c->len);
    return w->failed ? DDH_ERR_IO : DDH_OK;
  }
  pthread_mutex_lock(&w->mu);
  c->seq = w->fill++;
  c->state = CHUNK_FILLED;
  pthread_cond_signal(&w->work);
  /* a backlog of four: help with one; wait only when every chunk is in flight and too few
   * are left to help with */
  csv_chunk *next = &w->ch[w->fill % w->nchunks];
  for (;;) {
    if (format_one(&w->slot[0], 4)) {
      continue;
    }
    if (next->state == CHUNK_FREE) {
      break;
    }
    pthread_cond_wait(&w->freed, &w->mu);
  }
  bool failed = w->failed;
  pthread_mutex_unlock(&w->mu);
  return failed ? DDH_ERR_IO : DDH_OK;
}

ddh_status ddh_csv_commit(ddh_csv *w, ddh_error *err) {
  ddh_status st = DDH_OK;
  csv_chunk *c = &w->ch[w->nthreads > 0 ? w->fill % w->nchunks : 0];
  if (w->nthreads > 0) { /* the last, partial chunk; then help with what is left */
    pthread_mutex_lock(&w->mu);
    if (c->rows > 0) {
      c->seq = w->fill++;
      c->state = CHUNK_FILLED;
      pthread_cond_signal(&w->work);
    }
    while (format_one(&w->slot[0], 1)) {
    }
    pthread_mutex_unlock(&w->mu);
  } else if (c->rows > 0) {
    c->len = format_rows(c->y, c->rows, w->ny, c->text);
    w->failed = w->failed || !write_text(w, c->text, c->len);
  }
  csv_join(w);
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
  csv_join(w);
  ddh_outfile_abort(w->of);
  csv_free(w);
}
