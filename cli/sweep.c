/* sweep.c - `ddh sweep MODEL --vary KEY=A:B:N ... --out FILE`: a grid (or --random N) of
 * design points run on --jobs threads; one CSV row per run, appended as runs finish, so an
 * interrupted sweep resumes (--resume) where it stopped. Each worker reads the model file
 * once and recompiles it with each point's overrides. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char help[] =
    "usage: ddh sweep MODEL --vary KEY=A:B:N [--vary ...] --out FILE [options]\n\n"
    "Run the model's scenario over a grid of parameter values (N points from A to B for each\n"
    "--vary, all combinations) or over --random N points drawn uniformly in [A, B]; one CSV\n"
    "row per run with its inputs (SI) and summary figures, appended as runs finish.\n\n"
    "options:\n"
    "  --vary KEY=A:B:N     e.g. acc_b.precharge=0.2MPa:0.8MPa:13, payload.mass=50kg:250kg:5\n"
    "  --random N           N random points instead of the grid (A:B ranges; N ignored)\n"
    "  --seed S             seed of the random points (default 1)\n"
    "  --out FILE           the results (required)\n"
    "  --resume             continue an interrupted sweep in FILE, skipping finished runs\n"
    "  --jobs N             worker threads (default: the number of processors)\n"
    "  --set NAME.KEY=VALUE base override for every run (repeatable)\n"
    "  --quiet              no progress bar\n";

#define MAX_VARY 16

typedef struct vary {
  char key[160];
  double lo, hi;
  int n;
} vary;

typedef struct sweep {
  const cli_model_opts *mo;
  vary v[MAX_VARY];
  int nv;
  long nruns;
  int random;
  uint64_t seed;
  FILE *out;
  int ncols;
  char *done; /* per run: finished already */
  long next, finished, failed, total_todo;
  pthread_mutex_t lock;
  int progress;
  double t0;
  int io_error;
} sweep;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/* the value of variable k at run `run` [SI] */
static double value_of(const sweep *s, long run, int k) {
  const vary *v = &s->v[k];
  if (s->random) {
    uint64_t r = splitmix(s->seed ^ splitmix((uint64_t)run * (MAX_VARY + 1) + (uint64_t)k));
    double u = (double)(r >> 11) / 9007199254740992.0;
    return v->lo + u * (v->hi - v->lo);
  }
  long stride = 1;
  for (int j = s->nv - 1; j > k; j--) {
    stride *= s->v[j].n;
  }
  long i = (run / stride) % v->n;
  return v->n == 1 ? v->lo : v->lo + (v->hi - v->lo) * (double)i / (double)(v->n - 1);
}

static void clean_text(char *t) {
  for (; *t; t++) {
    if (*t == ',' || *t == '\n' || *t == '\r' || *t == '"') {
      *t = ';';
    }
  }
}

static void progress(sweep *s) {
  if (!s->progress) {
    return;
  }
  long done = s->finished;
  double el = now_s() - s->t0, rate = el > 0 ? done / el : 0;
  double eta = rate > 0 ? (s->total_todo - done) / rate : 0;
  int width = 30, fill = s->total_todo ? (int)(width * done / s->total_todo) : width;
  fprintf(stderr, "\r[%.*s%*s] %ld/%ld runs, %.1f runs/s, ETA %.0f s%s   ", fill,
          "##############################", width - fill, "", done, s->total_todo, rate, eta,
          s->failed ? " (some failed)" : "");
  fflush(stderr);
}

static void *worker(void *arg) {
  sweep *s = arg;
  ddh_error err = {0};
  ddh_spec *spec = NULL;
  int ok = ddh_spec_load(s->mo->model, &spec, &err) == DDH_OK;
  for (int i = 0; ok && i < s->mo->nsets; i++) {
    ok = ddh_spec_set(spec, s->mo->sets[i], &err) == DDH_OK;
  }
  char setbuf[MAX_VARY][256];
  const char *sets[MAX_VARY];
  char row[16384];
  ddh_sweep_result *r = malloc(sizeof *r);
  for (;;) {
    pthread_mutex_lock(&s->lock);
    while (s->next < s->nruns && s->done[s->next]) {
      s->next++;
    }
    long run = s->next < s->nruns && !s->io_error ? s->next++ : -1;
    pthread_mutex_unlock(&s->lock);
    if (run < 0) {
      break;
    }
    int n = snprintf(row, sizeof row, "%ld", run);
    for (int k = 0; k < s->nv; k++) {
      double v = value_of(s, run, k);
      snprintf(setbuf[k], sizeof setbuf[k], "%s=%.17g", s->v[k].key, v);
      sets[k] = setbuf[k];
      n += snprintf(row + n, sizeof row - (size_t)n, ",%.10g", v);
    }
    if (!ok || !r) {
      snprintf(r ? r->error : row, r ? sizeof r->error : 1, "%s", r ? err.msg : "");
      if (r) {
        r->ok = 0;
      }
    } else {
      ddh_sweep_point(spec, sets, s->nv, r);
    }
    if (r && r->ok) {
      const ddh_energy *e = &r->energy;
      n += snprintf(row + n, sizeof row - (size_t)n, ",ok,%.10g,%.10g", r->final_position,
                    r->max_position);
      for (int i = 0; i < r->nnodes; i++) {
        n += snprintf(row + n, sizeof row - (size_t)n, ",%.10g,%.10g", r->p_min[i], r->p_max[i]);
      }
      n += snprintf(row + n, sizeof row - (size_t)n, ",%.10g,%.10g,%.10g,%.10g,%.10g,%ld,%.6g,\n",
                    e->electrical_in, e->regenerated, e->losses, e->potential_change, e->residual,
                    r->steps, r->wall_s);
    } else {
      char msg[1024];
      snprintf(msg, sizeof msg, "%s", r ? r->error : "out of memory");
      clean_text(msg);
      n += snprintf(row + n, sizeof row - (size_t)n, ",failed");
      for (int i = 0; i < s->ncols - 3 - s->nv; i++) {
        n += snprintf(row + n, sizeof row - (size_t)n, ",");
      }
      n += snprintf(row + n, sizeof row - (size_t)n, "%s\n", msg);
    }
    pthread_mutex_lock(&s->lock);
    if (fputs(row, s->out) < 0 || fflush(s->out) != 0) {
      s->io_error = 1;
    }
    s->finished++;
    s->failed += !(r && r->ok);
    progress(s);
    pthread_mutex_unlock(&s->lock);
  }
  free(r);
  ddh_spec_free(spec);
  return NULL;
}

static int count_fields(const char *line) {
  int n = 1;
  for (; *line && *line != '\n'; line++) {
    n += *line == ',';
  }
  return n;
}

int cmd_sweep(int argc, char **argv) {
  cli_model_opts mo = {0};
  sweep s;
  memset(&s, 0, sizeof s);
  s.seed = 1;
  const char *out = NULL;
  int jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
  bool resume = false, quiet = false;
  long nrandom = 0;
  const char *vary_text[MAX_VARY];
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "sweep", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if ((v = cli_value(argc, argv, &i, "--vary"))) {
      if (s.nv == MAX_VARY) {
        return cli_usage_error("sweep", "at most %d --vary", MAX_VARY);
      }
      vary_text[s.nv++] = v;
    } else if ((v = cli_value(argc, argv, &i, "--out"))) {
      out = v;
    } else if ((v = cli_value(argc, argv, &i, "--jobs"))) {
      jobs = atoi(v);
      if (jobs < 1 || jobs > 256) {
        return cli_usage_error("sweep", "--jobs %s: expected 1..256", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--random"))) {
      nrandom = atol(v);
      if (nrandom < 1) {
        return cli_usage_error("sweep", "--random %s: expected a positive count", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--seed"))) {
      s.seed = strtoull(v, NULL, 10);
    } else if (strcmp(argv[i], "--resume") == 0) {
      resume = true;
    } else if (strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else {
      return cli_usage_error("sweep", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model || !out || s.nv == 0) {
    return cli_usage_error("sweep", "needs MODEL, at least one --vary and --out");
  }
  /* the base model: names, units of the varied keys, node names for the header */
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  s.nruns = 1;
  for (int k = 0; k < s.nv; k++) {
    vary *x = &s.v[k];
    const char *eq = strchr(vary_text[k], '=');
    char a[128], b[128];
    int n = 1;
    int got = 0;
    if (eq && (size_t)(eq - vary_text[k]) < sizeof x->key) {
      memcpy(x->key, vary_text[k], (size_t)(eq - vary_text[k]));
      x->key[eq - vary_text[k]] = 0;
      got = sscanf(eq + 1, "%127[^:]:%127[^:]:%d", a, b, &n);
    }
    const char *unit = eq ? ddh_model_param_unit(m, x->key) : NULL;
    ddh_error err = {0};
    if (!eq || got < 2 || (got == 2 && !nrandom) || n < 1) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "--vary %s: expected KEY=A:B:N", vary_text[k]);
    }
    if (!unit) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "--vary %s: the model has no parameter \"%s\"", vary_text[k],
                             x->key);
    }
    if (ddh_parse_quantity(a, unit, &x->lo, &err) || ddh_parse_quantity(b, unit, &x->hi, &err)) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "--vary %s: %s", vary_text[k], err.msg);
    }
    x->n = nrandom ? 1 : n;
    s.nruns *= x->n;
  }
  s.random = nrandom > 0;
  if (s.random) {
    s.nruns = nrandom;
  }
  if (s.nruns > 100000000L) {
    ddh_model_free(m);
    return cli_usage_error("sweep", "%ld runs: at most 1e8", s.nruns);
  }
  /* the header */
  char header[16384];
  int n = snprintf(header, sizeof header, "run");
  for (int k = 0; k < s.nv; k++) {
    n += snprintf(header + n, sizeof header - (size_t)n, ",%s", s.v[k].key);
  }
  n += snprintf(header + n, sizeof header - (size_t)n, ",status,final_position_m,max_position_m");
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    n += snprintf(header + n, sizeof header - (size_t)n, ",%s.p_min_Pa,%s.p_max_Pa",
                  ddh_model_node_name(m, i), ddh_model_node_name(m, i));
  }
  n += snprintf(header + n, sizeof header - (size_t)n,
                ",electrical_in_J,regenerated_J,losses_J,potential_change_J,residual_J,steps,"
                "wall_s,error\n");
  ddh_model_free(m);
  s.ncols = count_fields(header);
  s.done = calloc((size_t)s.nruns, 1);
  if (!s.done) {
    fprintf(stderr, "ddh sweep: out of memory\n");
    return 1;
  }
  /* a new file, or the rows of an interrupted one */
  FILE *f = fopen(out, "r");
  long already = 0;
  if (f && !resume) {
    fclose(f);
    free(s.done);
    fprintf(stderr, "ddh sweep: %s exists; add --resume to continue it, or remove it\n", out);
    return 1;
  }
  if (f) {
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long keep = 0, pos = 0;
    int first = 1, bad = 0;
    while ((len = getline(&line, &cap, f)) > 0) {
      pos += len;
      if (first) {
        bad = strcmp(line, header) != 0;
        first = 0;
        keep = pos;
        if (bad) {
          break;
        }
        continue;
      }
      if (line[len - 1] != '\n' || count_fields(line) != s.ncols) {
        break; /* an interrupted last row: drop it */
      }
      long run = atol(line);
      if (run >= 0 && run < s.nruns && !s.done[run]) {
        s.done[run] = 1;
        already++;
      }
      keep = pos;
    }
    free(line);
    fclose(f);
    if (bad || first) {
      free(s.done);
      fprintf(stderr, "ddh sweep: %s is not this sweep's results (header differs)\n", out);
      return 1;
    }
    if (truncate(out, keep) != 0) {
      free(s.done);
      fprintf(stderr, "ddh sweep: %s: %s\n", out, strerror(errno));
      return 1;
    }
    s.out = fopen(out, "a");
  } else {
    s.out = fopen(out, "w");
    if (s.out && (fputs(header, s.out) < 0 || fflush(s.out) != 0)) {
      s.io_error = 1;
    }
  }
  if (!s.out) {
    free(s.done);
    fprintf(stderr, "ddh sweep: %s: cannot write: %s\n", out, strerror(errno));
    return 1;
  }
  s.mo = &mo;
  s.total_todo = s.nruns - already;
  s.progress = !quiet && isatty(STDERR_FILENO);
  s.t0 = now_s();
  pthread_mutex_init(&s.lock, NULL);
  if (jobs > s.total_todo) {
    jobs = s.total_todo > 0 ? (int)s.total_todo : 1;
  }
  pthread_t th[256];
  int started = 0;
  for (int j = 0; j < jobs; j++) {
    started += pthread_create(&th[j], NULL, worker, &s) == 0;
  }
  for (int j = 0; j < started; j++) {
    pthread_join(th[j], NULL);
  }
  if (!started) {
    s.io_error = 1;
  }
  pthread_mutex_destroy(&s.lock);
  int rc = fclose(s.out) != 0 || s.io_error;
  double el = now_s() - s.t0;
  if (s.progress) {
    fprintf(stderr, "\n");
  }
  if (!quiet) {
    printf("%s: %ld runs (%ld resumed from the file), %ld failed, %.2f s on %d threads: %.0f "
           "runs/min\n",
           out, s.nruns, already, s.failed, el, started, el > 0 ? 60.0 * s.finished / el : 0.0);
  }
  free(s.done);
  if (rc) {
    fprintf(stderr, "ddh sweep: writing %s failed\n", out);
    return 1;
  }
  return 0;
}
