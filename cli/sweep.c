/* sweep.c - `ddh sweep MODEL --vary KEY=A:B:N ... --out FILE`: a grid (or --random N) of
 * design points run on --jobs threads; one CSV row per run, appended as runs finish, so an
 * interrupted sweep resumes (--resume) where it stopped. Each worker reads the model file
 * once and recompiles it with each point's overrides. Built with MPI and started by mpirun,
 * the runs are dealt out round-robin to the ranks (each with its own threads); rank 0 owns
 * the file and appends the rows the others send as they finish. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef DDH_MPI
#include <mpi.h>
#define TAG_ROW 1
#define TAG_DONE 2
#endif

static const char help[] =
    "usage: ddh sweep MODEL --vary KEY=A:B:N [--vary ...] --out FILE [options]\n\n"
    "Run the model's scenario over a grid of parameter values (N points from A to B for each\n"
    "--vary, all combinations) or over --random N points drawn uniformly in [A, B]; one CSV\n"
    "row per run with its inputs (SI) and summary figures, appended as runs finish.\n\n"
    "options:\n"
    "  --vary KEY=A:B:N     e.g. acc_b.precharge=0.2MPa:0.8MPa:13, payload.mass=50kg:250kg:5\n"
    "  --random N           N random points instead of the grid (then --vary KEY=A:B)\n"
    "  --seed S             seed of the random points (default 1)\n"
    "  --out FILE           the results (required)\n"
    "  --resume             continue an interrupted sweep in FILE, skipping finished runs\n"
    "                       (refused if FILE holds another sweep: its sweep_id column\n"
    "                       hashes the model file, --set, --vary, --random, --seed and\n"
    "                       --cylinder)\n"
    "  --jobs N             worker threads (default: the number of processors)\n"
    "  --set NAME.KEY=VALUE base override for every run (repeatable)\n"
    "  --cylinder NAME      the cylinder whose final and largest position are tabulated\n"
    "                       (default: the model's first)\n"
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
  const char *cylinder; /* whose positions the rows hold (NULL: the first) */
  size_t rowcap; /* a row's (and the header's) largest length, from the model's nodes */
  char id[17]; /* the sweep's definition, hashed: the last column of every row */
  char *done; /* per run: finished already */
  long next, finished, failed, total_todo;
  pthread_mutex_t lock;
  pthread_cond_t more;  /* a row was queued (ranks other than 0) */
  char **queue;         /* rows waiting to be sent to rank 0 */
  int nqueue, capqueue, workers_left;
  int rank, nranks;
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
  char *row = malloc(s->rowcap);
  ddh_sweep_result *r = row ? calloc(1, sizeof *r) : NULL;
  if (!r) {
    pthread_mutex_lock(&s->lock);
    s->io_error = 1; /* out of memory: this worker stops, the sweep reports a failure */
    pthread_mutex_unlock(&s->lock);
  }
  for (; r;) {
    pthread_mutex_lock(&s->lock);
    while (s->next < s->nruns && (s->done[s->next] || s->next % s->nranks != s->rank)) {
      s->next++;
    }
    long run = s->next < s->nruns && !s->io_error ? s->next++ : -1;
    pthread_mutex_unlock(&s->lock);
    if (run < 0) {
      break;
    }
    int n = snprintf(row, s->rowcap, "%ld", run);
    for (int k = 0; k < s->nv; k++) {
      double v = value_of(s, run, k);
      snprintf(setbuf[k], sizeof setbuf[k], "%s=%.17g", s->v[k].key, v);
      sets[k] = setbuf[k];
      n += snprintf(row + n, s->rowcap - (size_t)n, ",%.10g", v);
    }
    if (!ok) {
      snprintf(r->error, sizeof r->error, "%s", err.msg);
      r->ok = 0;
    } else {
      ddh_sweep_point_cylinder(spec, sets, s->nv, s->cylinder, r);
    }
    if (r->ok) {
      const ddh_energy *e = &r->energy;
      n += snprintf(row + n, s->rowcap - (size_t)n, ",ok,%.10g,%.10g", r->final_position,
                    r->max_position);
      for (int i = 0; i < r->nnodes; i++) {
        n += snprintf(row + n, s->rowcap - (size_t)n, ",%.10g,%.10g", r->p_min[i], r->p_max[i]);
      }
      n += snprintf(row + n, s->rowcap - (size_t)n, ",%.10g,%.10g,%.10g,%.10g,%.10g,%ld,%.6g,,%s\n",
                    e->electrical_in, e->regenerated, e->losses, e->potential_change, e->residual,
                    r->steps, r->wall_s, s->id);
    } else {
      char msg[1024];
      snprintf(msg, sizeof msg, "%s", r->error);
      clean_text(msg);
      n += snprintf(row + n, s->rowcap - (size_t)n, ",failed");
      for (int i = 0; i < s->ncols - 3 - s->nv; i++) {
        n += snprintf(row + n, s->rowcap - (size_t)n, ",");
      }
      n += snprintf(row + n, s->rowcap - (size_t)n, "%s,%s\n", msg, s->id);
    }
    pthread_mutex_lock(&s->lock);
    if (s->out) {
      if (fputs(row, s->out) < 0 || fflush(s->out) != 0) {
        s->io_error = 1;
      }
    } else {
      /* another rank's row: queued for the main thread to send to rank 0 */
      if (s->nqueue == s->capqueue) {
        int cap = s->capqueue ? 2 * s->capqueue : 64;
        char **q = realloc(s->queue, (size_t)cap * sizeof *q);
        if (q) {
          s->queue = q;
          s->capqueue = cap;
        }
      }
      char *copy = s->nqueue < s->capqueue ? strdup(row) : NULL;
      if (copy) {
        s->queue[s->nqueue++] = copy;
      } else {
        s->io_error = 1;
      }
      pthread_cond_signal(&s->more);
    }
    s->finished++;
    s->failed += !r->ok;
    progress(s);
    pthread_mutex_unlock(&s->lock);
  }
  if (r) {
    ddh_sweep_result_free(r);
  }
  free(r);
  free(row);
  ddh_spec_free(spec);
  pthread_mutex_lock(&s->lock);
  s->workers_left--;
  pthread_cond_signal(&s->more);
  pthread_mutex_unlock(&s->lock);
  return NULL;
}

#ifdef DDH_MPI
/* started by mpirun (OpenMPI, or a PMI/PMIx launcher)? */
static int launched_by_mpirun(void) {
  return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_SIZE");
}

/* rank 0: write the rows the other ranks send until all are done */
static void receive_rows(sweep *s) {
  int done = 0;
  char *buf = malloc(s->rowcap);
  while (buf && done < s->nranks - 1) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    len = (size_t)len < s->rowcap - 1 ? len : (int)(s->rowcap - 1);
    MPI_Recv(buf, len, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (st.MPI_TAG == TAG_DONE) {
      done++;
      continue;
    }
    buf[len] = 0;
    pthread_mutex_lock(&s->lock);
    if (fputs(buf, s->out) < 0 || fflush(s->out) != 0) {
      s->io_error = 1;
    }
    s->finished++;
    s->failed += strstr(buf, ",failed,") != NULL;
    progress(s);
    pthread_mutex_unlock(&s->lock);
  }
  free(buf);
}

/* other ranks: send queued rows to rank 0 until the workers are done, then say so */
static void send_rows(sweep *s) {
  pthread_mutex_lock(&s->lock);
  for (;;) {
    while (s->nqueue == 0 && s->workers_left > 0) {
      pthread_cond_wait(&s->more, &s->lock);
    }
    if (s->nqueue == 0) {
      break;
    }
    char *row = s->queue[--s->nqueue];
    pthread_mutex_unlock(&s->lock);
    MPI_Send(row, (int)strlen(row), MPI_CHAR, 0, TAG_ROW, MPI_COMM_WORLD);
    free(row);
    pthread_mutex_lock(&s->lock);
  }
  pthread_mutex_unlock(&s->lock);
  MPI_Send("", 0, MPI_CHAR, 0, TAG_DONE, MPI_COMM_WORLD);
}
#endif

/* a whole count written as digits (or as 1e3): 1 if it is one in [1, max] */
static int parse_count(const char *t, double max, long *out) {
  char *end = NULL;
  errno = 0;
  double v = t ? strtod(t, &end) : NAN;
  if (!t || end == t || *end || errno || !(v >= 1 && v <= max) || v != floor(v)) {
    return 0;
  }
  *out = (long)v;
  return 1;
}

/* FNV-1a over bytes, continued from h */
static uint64_t fnv(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) {
    h = (h ^ b[i]) * 1099511628211ull;
  }
  return h;
}

/* the sweep's definition as 16 hex digits: the model file's bytes, the --set overrides,
 * each --vary (key and SI range), the number of runs, random or grid, and the seed; what a
 * resumed sweep must share with the rows already in the file */
static int sweep_id(const sweep *s, const cli_model_opts *mo, char id[17]) {
  FILE *f = fopen(mo->model, "rb");
  if (!f) {
    return 0;
  }
  uint64_t h = 1469598103934665603ull;
  char buf[65536];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
    h = fnv(h, buf, n);
  }
  int bad = ferror(f);
  fclose(f);
  for (int i = 0; i < mo->nsets; i++) {
    h = fnv(h, mo->sets[i], strlen(mo->sets[i]) + 1);
  }
  for (int k = 0; k < s->nv; k++) {
    char t[400];
    int len = snprintf(t, sizeof t, "%s=%.17g:%.17g:%d", s->v[k].key, s->v[k].lo, s->v[k].hi,
                       s->v[k].n);
    h = fnv(h, t, (size_t)len + 1);
  }
  char t[128];
  int len = snprintf(t, sizeof t, "runs %ld random %d seed %llu", s->nruns, s->random,
                     (unsigned long long)s->seed);
  h = fnv(h, t, (size_t)len);
  if (s->cylinder) {
    h = fnv(h, s->cylinder, strlen(s->cylinder) + 1);
  }
  snprintf(id, 17, "%016llx", (unsigned long long)h);
  return !bad;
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
      if (!parse_count(v, 1e8, &nrandom)) {
        return cli_usage_error("sweep", "--random %s: expected a whole count in [1, 1e8]", v);
      }
    } else if ((v = cli_value(argc, argv, &i, "--cylinder"))) {
      s.cylinder = v;
    } else if ((v = cli_value(argc, argv, &i, "--seed"))) {
      char *end = NULL;
      errno = 0;
      s.seed = strtoull(v, &end, 10);
      if (end == v || *end || errno || v[0] == '-') {
        return cli_usage_error("sweep", "--seed %s: expected a whole number >= 0", v);
      }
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
  if (cli_check_output("sweep", out, mo.model, NULL)) {
    return 2;
  }
  /* the base model: names, units of the varied keys, node names for the header */
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  int ci = -1;
  ddh_error cerr = {0};
  if (s.cylinder && ddh_model_cylinder(m, s.cylinder, &ci, &cerr)) {
    ddh_model_free(m);
    return cli_usage_error("sweep", "--cylinder %s: %s", s.cylinder, cerr.msg);
  }
  s.nruns = 1;
  for (int k = 0; k < s.nv; k++) {
    vary *x = &s.v[k];
    const char *eq = strchr(vary_text[k], '=');
    char a[128] = "", b[128] = "", c[128] = "";
    long n = 1;
    int got = 0;
    if (eq && (size_t)(eq - vary_text[k]) < sizeof x->key) {
      memcpy(x->key, vary_text[k], (size_t)(eq - vary_text[k]));
      x->key[eq - vary_text[k]] = 0;
      /* exactly A:B (random) or A:B:N (grid), nothing after */
      const char *p1 = strchr(eq + 1, ':'), *p2 = p1 ? strchr(p1 + 1, ':') : NULL;
      const char *p3 = p2 ? strchr(p2 + 1, ':') : NULL;
      size_t la = p1 ? (size_t)(p1 - eq - 1) : 0, lb = p1 ? (p2 ? (size_t)(p2 - p1 - 1) : strlen(p1 + 1)) : 0;
      if (p1 && !p3 && la && la < sizeof a && lb && lb < sizeof b &&
          (!p2 || strlen(p2 + 1) < sizeof c)) {
        memcpy(a, eq + 1, la);
        memcpy(b, p1 + 1, lb);
        got = 2;
        if (p2) {
          snprintf(c, sizeof c, "%s", p2 + 1);
          got = parse_count(c, 1e8, &n) ? 3 : -1;
        }
      }
    }
    const char *unit = eq ? ddh_model_param_unit(m, x->key) : NULL;
    ddh_error err = {0};
    if (!eq || got < 2 || (got == 2 && !nrandom)) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "--vary %s: expected KEY=A:B:N (N a whole count in [1, 1e8])",
                             vary_text[k]);
    }
    if (got == 3 && nrandom) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "--vary %s: with --random the range is KEY=A:B (no N)",
                             vary_text[k]);
    }
    for (int j = 0; j < k; j++) {
      if (strcmp(s.v[j].key, x->key) == 0) {
        ddh_model_free(m);
        return cli_usage_error("sweep", "--vary %s: %s is varied twice", vary_text[k], x->key);
      }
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
    x->n = nrandom ? 1 : (int)n;
    if (s.nruns * x->n > 100000000L) {
      ddh_model_free(m);
      return cli_usage_error("sweep", "the grid has more than 1e8 runs");
    }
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
  /* every field of a row (a key, a node's column name, a number) fits in 128 characters, an
   * error message in 2048 */
  s.rowcap = 128 * ((size_t)s.nv + 2 * (size_t)ddh_model_node_count(m) + 16) + 2048;
  char *header = malloc(s.rowcap);
  if (!header) {
    ddh_model_free(m);
    fprintf(stderr, "ddh sweep: out of memory\n");
    return 1;
  }
  int n = snprintf(header, s.rowcap, "run");
  for (int k = 0; k < s.nv; k++) {
    n += snprintf(header + n, s.rowcap - (size_t)n, ",%s", s.v[k].key);
  }
  n += snprintf(header + n, s.rowcap - (size_t)n, ",status,final_position_m,max_position_m");
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    const char *sym, *unit, *name = ddh_model_node_name(m, i);
    ddh_model_node_quantity(m, i, &sym, &unit);
    n += snprintf(header + n, s.rowcap - (size_t)n, ",%s.%s_min_%s,%s.%s_max_%s", name, sym, unit,
                  name, sym, unit);
  }
  n += snprintf(header + n, s.rowcap - (size_t)n,
                ",electrical_in_J,regenerated_J,losses_J,potential_change_J,residual_J,steps,"
                "wall_s,error,sweep_id\n");
  ddh_model_free(m);
  s.ncols = count_fields(header);
  s.rank = 0;
  s.nranks = 1;
#ifdef DDH_MPI
  int mpi = launched_by_mpirun();
  if (mpi) {
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &s.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &s.nranks);
  }
#endif
  s.done = calloc((size_t)s.nruns, 1);
  if (!s.done) {
    free(header);
    fprintf(stderr, "ddh sweep: out of memory\n");
#ifdef DDH_MPI
    if (mpi) {
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
#endif
    return 1;
  }
  /* rank 0: a new file, or the rows of an interrupted one; locked while the sweep writes it,
   * so that a second sweep (or resume) on the same file is refused instead of mixed in */
  long already = 0;
  int file_error = 0;
  if (s.rank == 0 && !sweep_id(&s, &mo, s.id)) {
    fprintf(stderr, "ddh sweep: %s: cannot read: %s\n", mo.model, strerror(errno));
    file_error = 1;
  }
  int fd = -1;
  if (s.rank == 0 && !file_error) {
    fd = open(out, O_RDWR | O_CREAT | O_CLOEXEC | (resume ? 0 : O_EXCL), 0666);
    if (fd < 0 && errno == EEXIST) {
      fprintf(stderr, "ddh sweep: %s exists; add --resume to continue it, or remove it\n", out);
      file_error = 1;
    } else if (fd < 0) {
      fprintf(stderr, "ddh sweep: %s: cannot write: %s\n", out, strerror(errno));
      file_error = 1;
    } else if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      fprintf(stderr, "ddh sweep: %s: another ddh sweep is writing it (%s)\n", out,
              strerror(errno));
      file_error = 1;
    }
  }
  struct stat st;
  int have_rows = fd >= 0 && !file_error && fstat(fd, &st) == 0 && S_ISREG(st.st_mode) &&
                  st.st_size > 0;
  if (have_rows) {
    int rfd = dup(fd);
    FILE *f = rfd >= 0 ? fdopen(rfd, "r") : NULL;
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long keep = 0, pos = 0;
    int first = 1, bad = 0, other = 0;
    while (f && (len = getline(&line, &cap, f)) > 0) {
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
      const char *last = strrchr(line, ',');
      if (!last || strncmp(last + 1, s.id, 16) != 0 || last[17] != '\n') {
        other = 1; /* a row of another sweep definition */
        break;
      }
      long run = atol(line);
      if (run >= 0 && run < s.nruns && !s.done[run]) {
        s.done[run] = 1;
        already++;
      }
      keep = pos;
    }
    free(line);
    if (f) {
      fclose(f);
    } else if (rfd >= 0) {
      close(rfd);
    }
    if (!f || bad || first) {
      fprintf(stderr, "ddh sweep: %s is not this sweep's results (header differs)\n", out);
      file_error = 1;
    } else if (other) {
      fprintf(stderr,
              "ddh sweep: %s holds runs of another sweep (its sweep_id is not %s: the model "
              "file, --set, --vary, --random or --seed differ); not resumed\n",
              out, s.id);
      file_error = 1;
    } else if (ftruncate(fd, keep) != 0 || lseek(fd, 0, SEEK_END) < 0) {
      fprintf(stderr, "ddh sweep: %s: %s\n", out, strerror(errno));
      file_error = 1;
    } else {
      s.out = fdopen(fd, "a");
      fd = s.out ? -1 : fd;
    }
  } else if (fd >= 0 && !file_error) {
    s.out = fdopen(fd, "w");
    fd = s.out ? -1 : fd;
    if (s.out && (fputs(header, s.out) < 0 || fflush(s.out) != 0)) {
      s.io_error = 1;
    }
  }
  if (s.rank == 0 && !file_error && !s.out) {
    fprintf(stderr, "ddh sweep: %s: cannot write: %s\n", out, strerror(errno));
    file_error = 1;
  }
  if (fd >= 0) {
    close(fd);
  }
  free(header);
#ifdef DDH_MPI
  /* every rank learns whether to go on, and which runs the file has already */
  if (mpi) {
    MPI_Bcast(&file_error, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Bcast(&already, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    MPI_Bcast(s.done, (int)s.nruns, MPI_CHAR, 0, MPI_COMM_WORLD);
  }
#endif
  if (file_error) {
    if (s.out) {
      fclose(s.out);
    }
    free(s.done);
#ifdef DDH_MPI
    if (mpi) {
      MPI_Finalize();
    }
#endif
    return 1;
  }
  s.mo = &mo;
  s.total_todo = s.nruns - already;
  s.progress = !quiet && s.rank == 0 && isatty(STDERR_FILENO);
  s.t0 = now_s();
  pthread_mutex_init(&s.lock, NULL);
  pthread_cond_init(&s.more, NULL);
  if (jobs > s.total_todo) {
    jobs = s.total_todo > 0 ? (int)s.total_todo : 1;
  }
  pthread_t th[256];
  int started = 0;
  s.workers_left = jobs;
  for (int j = 0; j < jobs; j++) {
    started += pthread_create(&th[j], NULL, worker, &s) == 0;
  }
  pthread_mutex_lock(&s.lock);
  s.workers_left -= jobs - started;
  pthread_mutex_unlock(&s.lock);
#ifdef DDH_MPI
  if (mpi && s.rank == 0) {
    receive_rows(&s);
  } else if (mpi) {
    send_rows(&s);
  }
#endif
  for (int j = 0; j < started; j++) {
    pthread_join(th[j], NULL);
  }
  free(s.queue);
  if (!started) {
    s.io_error = 1;
  }
  pthread_mutex_destroy(&s.lock);
  pthread_cond_destroy(&s.more);
  int rc = (s.out && fclose(s.out) != 0) || s.io_error;
#ifdef DDH_MPI
  if (mpi) {
    int mine = rc, any = 0;
    MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    MPI_Finalize();
    rc = any;
    if (s.rank != 0) {
      free(s.done);
      return rc;
    }
  }
#endif
  double el = now_s() - s.t0;
  if (s.progress) {
    fprintf(stderr, "\n");
  }
  if (!quiet) {
    printf("%s: %ld runs (%ld resumed from the file), %ld failed, %.2f s on %d threads x %d "
           "ranks: %.0f runs/min\n",
           out, s.nruns, already, s.failed, el, started, s.nranks,
           el > 0 ? 60.0 * s.finished / el : 0.0);
  }
  free(s.done);
  if (rc) {
    fprintf(stderr, "ddh sweep: writing %s failed\n", out);
    return 1;
  }
  return 0;
}
