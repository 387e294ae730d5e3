/* test_fmu.c - the FMUs `ddh fmu` writes, loaded the way an importer loads them: unzipped,
 * the binary dlopen'ed, the FMI call sequence walked (FMI 3.0 and 2.0). They must
 * reproduce `ddh simulate`, refuse misuse with an error and a log message, keep two
 * instances apart, restore states, and agree with modelDescription.xml. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "../fmu/fmi_abi.h"

#include <dlfcn.h>
#include <expat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <zip.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------- unpack ---------- */
static void mkdirs(const char *path) {
  char b[1024];
  snprintf(b, sizeof b, "%s", path);
  for (char *p = b + 1; *p; p++) {
    if (*p == '/') {
      *p = 0;
      mkdir(b, 0755);
      *p = '/';
    }
  }
}

static void unpack(const char *fmu, const char *dir) {
  int e = 0;
  zip_t *z = zip_open(fmu, ZIP_RDONLY, &e);
  assert_non_null(z);
  zip_int64_t n = zip_get_num_entries(z, 0);
  for (zip_int64_t i = 0; i < n; i++) {
    const char *name = zip_get_name(z, (zip_uint64_t)i, 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    mkdirs(path);
    zip_file_t *zf = zip_fopen_index(z, (zip_uint64_t)i, 0);
    assert_non_null(zf);
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    char buf[65536];
    zip_int64_t k;
    while ((k = zip_fread(zf, buf, sizeof buf)) > 0) {
      fwrite(buf, 1, (size_t)k, f);
    }
    fclose(f);
    zip_fclose(zf);
  }
  zip_close(z);
}

typedef struct pkg {
  char dir[512], so[1024], res[1024], md[1024];
  char token[128];
  void *lib;
} pkg;

static void xml_token(pkg *p) {
  char *x = tu_slurp(p->md);
  const char *k = strstr(x, "instantiationToken=\"");
  if (!k) {
    k = strstr(x, "guid=\"");
  }
  assert_non_null(k);
  k = strchr(k, '"') + 1;
  size_t n = (size_t)(strchr(k, '"') - k);
  snprintf(p->token, sizeof p->token, "%.*s", (int)n, k);
  free(x);
}

static void export_and_open(pkg *p, const char *model, int fmi, const char *extra) {
  char out[4096];
  snprintf(p->dir, sizeof p->dir, "/tmp/ddh-test-fmu-%d-%d-%s", (int)getpid(), fmi, model);
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", p->dir, p->dir);
  assert_int_equal(system(cmd), 0);
  int rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/m.fmu --fmi %d %s", DDH_EXE, tu_model(model),
                 p->dir, fmi, extra ? extra : "");
  if (rc != 0) {
    fail_msg("ddh fmu: %s", out);
  }
  char fmu[1024];
  snprintf(fmu, sizeof fmu, "%s/m.fmu", p->dir);
  unpack(fmu, p->dir);
  snprintf(p->so, sizeof p->so, "%s/binaries/%s/m.so", p->dir, fmi == 3 ? "x86_64-linux" : "linux64");
  snprintf(p->res, sizeof p->res, "%s/resources/", p->dir);
  snprintf(p->md, sizeof p->md, "%s/modelDescription.xml", p->dir);
  xml_token(p);
  p->lib = dlopen(p->so, RTLD_NOW | RTLD_LOCAL);
  if (!p->lib) {
    fail_msg("dlopen %s: %s", p->so, dlerror());
  }
}

static void close_pkg(pkg *p) {
  dlclose(p->lib);
  char cmd[600];
  snprintf(cmd, sizeof cmd, "rm -rf %s", p->dir);
  assert_int_equal(system(cmd), 0);
}

#define SYM(p, name) (__extension__(__typeof__(&name))dlsym((p)->lib, #name))

/* ---------- logging ---------- */
static int nlog;
static char lastlog[1024];
static void log_cb3(fmi3InstanceEnvironment env, fmi3Status st, fmi3String cat, fmi3String msg) {
  (void)env;
  (void)cat;
  if (st >= fmi3Error) {
    nlog++;
    snprintf(lastlog, sizeof lastlog, "%s", msg);
  }
}
static void log_cb2(fmi2ComponentEnvironment env, fmi2String inst, fmi2Status st, fmi2String cat,
                 fmi2String fmt, ...) {
  (void)env;
  (void)inst;
  (void)cat;
  if (st >= fmi2Error) {
    nlog++;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(lastlog, sizeof lastlog, fmt, ap);
    va_end(ap);
  }
}

/* ---------- the FMI 3 and 2 functions the tests call ---------- */
fmi3Instance fmi3InstantiateCoSimulation(fmi3String, fmi3String, fmi3String, fmi3Boolean,
                                         fmi3Boolean, fmi3Boolean, fmi3Boolean,
                                         const fmi3ValueReference[], size_t,
                                         fmi3InstanceEnvironment, fmi3LogMessageCallback,
                                         fmi3IntermediateUpdateCallback);
fmi3Status fmi3EnterInitializationMode(fmi3Instance, fmi3Boolean, fmi3Float64, fmi3Float64,
                                       fmi3Boolean, fmi3Float64);
fmi3Status fmi3ExitInitializationMode(fmi3Instance);
fmi3Status fmi3DoStep(fmi3Instance, fmi3Float64, fmi3Float64, fmi3Boolean, fmi3Boolean *,
                      fmi3Boolean *, fmi3Boolean *, fmi3Float64 *);
fmi3Status fmi3GetFloat64(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Float64[], size_t);
fmi3Status fmi3SetFloat64(fmi3Instance, const fmi3ValueReference[], size_t, const fmi3Float64[],
                          size_t);
fmi3Status fmi3Terminate(fmi3Instance);
fmi3Status fmi3Reset(fmi3Instance);
void fmi3FreeInstance(fmi3Instance);
fmi3Status fmi3GetFMUState(fmi3Instance, fmi3FMUState *);
fmi3Status fmi3SetFMUState(fmi3Instance, fmi3FMUState);
fmi3Status fmi3FreeFMUState(fmi3Instance, fmi3FMUState *);
fmi3Status fmi3SerializedFMUStateSize(fmi3Instance, fmi3FMUState, size_t *);
fmi3Status fmi3SerializeFMUState(fmi3Instance, fmi3FMUState, fmi3Byte[], size_t);
fmi3Status fmi3DeserializeFMUState(fmi3Instance, const fmi3Byte[], size_t, fmi3FMUState *);
fmi3Status fmi3GetInt32(fmi3Instance, const fmi3ValueReference[], size_t, fmi3Int32[], size_t);
fmi2Component fmi2Instantiate(fmi2String, fmi2Type, fmi2String, fmi2String,
                              const fmi2CallbackFunctions *, fmi2Boolean, fmi2Boolean);
fmi2Status fmi2SetupExperiment(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean,
                               fmi2Real);
fmi2Status fmi2EnterInitializationMode(fmi2Component);
fmi2Status fmi2ExitInitializationMode(fmi2Component);
fmi2Status fmi2DoStep(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
fmi2Status fmi2GetReal(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
fmi2Status fmi2SetReal(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
fmi2Status fmi2Terminate(fmi2Component);
void fmi2FreeInstance(fmi2Component);
fmi2Status fmi2GetFMUstate(fmi2Component, fmi2FMUstate *);
fmi2Status fmi2SetFMUstate(fmi2Component, fmi2FMUstate);
fmi2Status fmi2FreeFMUstate(fmi2Component, fmi2FMUstate *);

/* ---------- modelDescription.xml ---------- */
#define MAXV 400
typedef struct mdvar {
  char name[128], causality[16], unit[32];
  unsigned vr;
  double start, min, max;
  bool has_start;
} mdvar;
typedef struct md {
  mdvar v[MAXV];
  int n;
  char units[64][32];
  int nunits;
  int fmi;
  bool in_scalar;
} md;

static const char *attr(const char **a, const char *k) {
  for (int i = 0; a[i]; i += 2) {
    if (strcmp(a[i], k) == 0) {
      return a[i + 1];
    }
  }
  return NULL;
}

static void md_start(void *ud, const char *el, const char **a) {
  md *m = ud;
  const char *s;
  if (strcmp(el, "Unit") == 0 && m->nunits < 64) {
    snprintf(m->units[m->nunits++], 32, "%s", attr(a, "name"));
  }
  bool var3 = strcmp(el, "Float64") == 0, var2 = strcmp(el, "ScalarVariable") == 0;
  if ((var3 || var2) && m->n < MAXV) {
    mdvar *v = &m->v[m->n++];
    memset(v, 0, sizeof *v);
    snprintf(v->name, sizeof v->name, "%s", attr(a, "name"));
    snprintf(v->causality, sizeof v->causality, "%s", (s = attr(a, "causality")) ? s : "local");
    v->vr = (unsigned)atol(attr(a, "valueReference"));
    v->min = -INFINITY;
    v->max = INFINITY;
    m->in_scalar = var2;
    if (var2) {
      return;
    }
  }
  if (var3 || (m->in_scalar && strcmp(el, "Real") == 0)) {
    mdvar *v = &m->v[m->n - 1];
    if ((s = attr(a, "unit"))) {
      snprintf(v->unit, sizeof v->unit, "%s", s);
    }
    if ((s = attr(a, "start"))) {
      v->start = strtod(s, NULL);
      v->has_start = true;
    }
    if ((s = attr(a, "min"))) {
      v->min = strtod(s, NULL);
    }
    if ((s = attr(a, "max"))) {
      v->max = strtod(s, NULL);
    }
  }
}
static void md_end(void *ud, const char *el) {
  md *m = ud;
  if (strcmp(el, "ScalarVariable") == 0) {
    m->in_scalar = false;
  }
}

static md *parse_md(const char *path) {
  md *m = calloc(1, sizeof *m);
  char *x = tu_slurp(path);
  XML_Parser p = XML_ParserCreate("UTF-8");
  XML_SetUserData(p, m);
  XML_SetElementHandler(p, md_start, md_end);
  if (XML_Parse(p, x, (int)strlen(x), 1) != XML_STATUS_OK) {
    fail_msg("%s is not well-formed XML: %s at line %lu", path,
             XML_ErrorString(XML_GetErrorCode(p)), (unsigned long)XML_GetCurrentLineNumber(p));
  }
  XML_ParserFree(p);
  free(x);
  return m;
}

static int find_var(const md *m, const char *name) {
  for (int i = 0; i < m->n; i++) {
    if (strcmp(m->v[i].name, name) == 0) {
      return (int)m->v[i].vr;
    }
  }
  fail_msg("no variable %s in modelDescription.xml", name);
  return -1;
}

/* a co-simulation instance of the package's FMU with the test's logger */
static fmi3Instance cosim(pkg *p, const char *name) {
  return SYM(p, fmi3InstantiateCoSimulation)(name, p->token, p->res, 0, 0, 0, 0, NULL, 0, NULL,
                                             log_cb3, NULL);
}

/* ---------- a run through the FMI 3 call sequence ---------- */
typedef struct result {
  double x_final, p_max[3];
  double t_inst, t_step; /* instantiate [s], median doStep [s] */
} result;

static const char *const pnames[3] = {"line_a.p", "line_b.p", "line_c.p"};

static result run3(pkg *p, md *m, double h, double t_end, const char *set_name, double set_v) {
  result r = {0};
  double t0 = now_s();
  fmi3Instance in = SYM(p, fmi3InstantiateCoSimulation)("a", p->token, p->res, false, false,
                                                        false, false, NULL, 0, NULL, log_cb3, NULL);
  r.t_inst = now_s() - t0;
  assert_non_null(in);
  if (set_name) {
    fmi3ValueReference vr = (fmi3ValueReference)find_var(m, set_name);
    assert_int_equal(SYM(p, fmi3SetFloat64)(in, &vr, 1, &set_v, 1), fmi3OK);
  }
  assert_int_equal(SYM(p, fmi3EnterInitializationMode)(in, false, 0, 0, true, t_end), fmi3OK);
  assert_int_equal(SYM(p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3ValueReference vr[4] = {(fmi3ValueReference)find_var(m, "cylinder.position")};
  for (int k = 0; k < 3; k++) {
    vr[k + 1] = (fmi3ValueReference)find_var(m, pnames[k]);
    r.p_max[k] = -INFINITY;
  }
  int nsteps = (int)(t_end / h + 0.5);
  double *ts = malloc((size_t)nsteps * sizeof *ts);
  double t = 0;
  for (int k = 0; k < nsteps; k++) {
    fmi3Boolean ev, term, early;
    double last;
    double a = now_s();
    assert_int_equal(SYM(p, fmi3DoStep)(in, t, h, true, &ev, &term, &early, &last), fmi3OK);
    ts[k] = now_s() - a;
    t = (k + 1) * h;
    double y[4];
    assert_int_equal(SYM(p, fmi3GetFloat64)(in, vr, 4, y, 4), fmi3OK);
    r.x_final = y[0];
    for (int j = 0; j < 3; j++) {
      r.p_max[j] = fmax(r.p_max[j], y[j + 1]);
    }
  }
  /* the median step */
  for (int i = 1; i < nsteps; i++) {
    for (int j = i; j > 0 && ts[j] < ts[j - 1]; j--) {
      double tmp = ts[j];
      ts[j] = ts[j - 1];
      ts[j - 1] = tmp;
    }
  }
  r.t_step = ts[nsteps / 2];
  free(ts);
  assert_int_equal(SYM(p, fmi3Terminate)(in), fmi3OK);
  SYM(p, fmi3FreeInstance)(in);
  return r;
}

static result run2(pkg *p, md *m, double h, double t_end) {
  result r = {0};
  fmi2CallbackFunctions cb = {log_cb2, NULL, NULL, NULL, NULL};
  char uri[1100];
  snprintf(uri, sizeof uri, "file://%s", p->res);
  fmi2Component c = SYM(p, fmi2Instantiate)("b", fmi2CoSimulation, p->token, uri, &cb, 0, 0);
  assert_non_null(c);
  assert_int_equal(SYM(p, fmi2SetupExperiment)(c, 0, 0, 0, 1, t_end), fmi2OK);
  assert_int_equal(SYM(p, fmi2EnterInitializationMode)(c), fmi2OK);
  assert_int_equal(SYM(p, fmi2ExitInitializationMode)(c), fmi2OK);
  fmi2ValueReference vr[4] = {(fmi2ValueReference)find_var(m, "cylinder.position")};
  for (int k = 0; k < 3; k++) {
    vr[k + 1] = (fmi2ValueReference)find_var(m, pnames[k]);
    r.p_max[k] = -INFINITY;
  }
  int nsteps = (int)(t_end / h + 0.5);
  for (int k = 0; k < nsteps; k++) {
    assert_int_equal(SYM(p, fmi2DoStep)(c, k * h, h, 1), fmi2OK);
    double y[4];
    assert_int_equal(SYM(p, fmi2GetReal)(c, vr, 4, y), fmi2OK);
    r.x_final = y[0];
    for (int j = 0; j < 3; j++) {
      r.p_max[j] = fmax(r.p_max[j], y[j + 1]);
    }
  }
  assert_int_equal(SYM(p, fmi2Terminate)(c), fmi2OK);
  SYM(p, fmi2FreeInstance)(c);
  return r;
}

/* ddh simulate's answer, sampled at the same communication points */
static result reference(double h, const char *set) {
  const char *sets[] = {set, NULL};
  const char *cols[] = {"cylinder.position_m", "line_a.p_Pa", "line_b.p_Pa", "line_c.p_Pa", NULL};
  tu_run r;
  ddh_run_opts o = {.every = h};
  tu_simulate(&r, "prototype2", set ? sets : NULL, &o, cols);
  result out;
  out.x_final = r.y[0][r.n - 1];
  for (int k = 0; k < 3; k++) {
    out.p_max[k] = tu_max(&r, k + 1, h / 2, 14.0); /* from the first communication point */
  }
  tu_free(&r);
  return out;
}

static void compare(const char *what, result a, result b) {
  double ex = fabs(a.x_final - b.x_final) / fabs(b.x_final);
  double ep = 0;
  for (int k = 0; k < 3; k++) {
    ep = fmax(ep, fabs(a.p_max[k] - b.p_max[k]) / b.p_max[k]);
  }
  printf("# %s: final position %.6f m (simulate %.6f, %.2e rel), peak pressures within %.2e\n",
         what, a.x_final, b.x_final, ex, ep);
  assert_true(ex <= 5e-3);
  assert_true(ep <= 5e-3);
}

static void reproduce_simulate(void **state) {
  (void)state;
  pkg p3, p2;
  export_and_open(&p3, "prototype2", 3, NULL);
  export_and_open(&p2, "prototype2", 2, NULL);
  md *m3 = parse_md(p3.md), *m2 = parse_md(p2.md);
  for (int k = 0; k < 2; k++) {
    double h = k ? 0.01 : 0.001;
    result ref = reference(h, NULL);
    result a = run3(&p3, m3, h, 14.0, NULL, 0);
    char what[64];
    snprintf(what, sizeof what, "FMI 3, step %g s", h);
    compare(what, a, ref);
    if (h == 0.001) {
      struct stat sb;
      char fmu[600];
      snprintf(fmu, sizeof fmu, "%s/m.fmu", p3.dir);
      stat(fmu, &sb);
      printf("# FMU size %.0f kB, instantiation %.2f ms, one 1-ms doStep %.1f us (median)\n",
             sb.st_size / 1024.0, 1e3 * a.t_inst, 1e6 * a.t_step);
    }
    result b = run2(&p2, m2, h, 14.0);
    snprintf(what, sizeof what, "FMI 2, step %g s", h);
    compare(what, b, ref);
  }
  free(m3);
  free(m2);
  close_pkg(&p3);
  close_pkg(&p2);
}

static void misuse(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  /* wrong token, no resources */
  nlog = 0;
  assert_null(SYM(&p, fmi3InstantiateCoSimulation)("x", "{bad}", p.res, 0, 0, 0, 0, NULL, 0, NULL,
                                                   log_cb3, NULL));
  assert_true(nlog > 0 && strstr(lastlog, "token"));
  nlog = 0;
  assert_null(SYM(&p, fmi3InstantiateCoSimulation)("x", p.token, "/nonexistent/", 0, 0, 0, 0,
                                                   NULL, 0, NULL, log_cb3, NULL));
  assert_true(nlog > 0);
  fmi3Instance in = cosim(&p, "x");
  assert_non_null(in);
  fmi3Boolean ev, term, early;
  double last, y;
  /* out of order: a step before initialization */
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 0.001, 1, &ev, &term, &early, &last), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "not allowed"));
  /* outputs before initialization */
  fmi3ValueReference pos = (fmi3ValueReference)find_var(m, "cylinder.position");
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &pos, 1, &y, 1), fmi3Error);
  assert_int_equal(nlog, 1);
  /* a bad value reference, null arrays */
  fmi3ValueReference bad = 100000;
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &bad, 1, &y, 1), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "value reference"));
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, NULL, 1, &y, 1), fmi3Error);
  assert_int_equal(nlog, 1);
  /* a parameter out of range, an output set */
  fmi3ValueReference mass = (fmi3ValueReference)find_var(m, "payload.mass");
  double neg = -5.0;
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &mass, 1, &neg, 1), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "out of range"));
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &pos, 1, &neg, 1), fmi3Error);
  assert_int_equal(nlog, 1);
  /* unsupported types and interfaces */
  int32_t iv;
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3GetInt32)(in, &pos, 1, &iv, 1), fmi3Error);
  assert_int_equal(nlog, 1);
  /* null instance: an error, no crash */
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(NULL), fmi3Error);
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 1, 1.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  /* a parameter is fixed once initialized; a wrong communication point; null outputs */
  double m200 = 200.0;
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &mass, 1, &m200, 1), fmi3Error);
  assert_int_equal(nlog, 1);
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0.5, 0.001, 1, &ev, &term, &early, &last), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "FMU's time"));
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 0.001, 1, NULL, &term, &early, &last), fmi3Error);
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 2.0, 1, &ev, &term, &early, &last), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "stop time"));
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
  /* a state of another model is refused */
  assert_int_equal(SYM(&p, fmi3SetFMUState)(in, &bad), fmi3Error);
  assert_int_equal(SYM(&p, fmi3Terminate)(in), fmi3OK);
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3Terminate)(in), fmi3Error);
  assert_int_equal(nlog, 1);
  assert_int_equal(SYM(&p, fmi3Reset)(in), fmi3OK);
  /* times that would run for ever or be lost in rounding (13.7): a start of 1e300 s, a NaN
   * communication point, a step of 1e300 s; then the instance still steps */
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 1e300, 0, 0), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "start"));
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 0, 0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, NAN, 0.01, 1, &ev, &term, &early, &last), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "FMU's time"));
  nlog = 0;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 1e300, 1, &ev, &term, &early, &last), fmi3Error);
  assert_true(nlog == 1 && strstr(lastlog, "at most"));
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
  SYM(&p, fmi3FreeInstance)(in);
  SYM(&p, fmi3FreeInstance)(NULL);
  /* FMI 2: the same guard */
  pkg q;
  export_and_open(&q, "prototype2", 2, NULL);
  fmi2CallbackFunctions cb = {log_cb2, NULL, NULL, NULL, NULL};
  char uri[1100];
  snprintf(uri, sizeof uri, "file://%s", q.res);
  nlog = 0;
  assert_null(SYM(&q, fmi2Instantiate)("b", fmi2ModelExchange, q.token, uri, &cb, 0, 0));
  assert_int_equal(nlog, 1);
  fmi2Component c = SYM(&q, fmi2Instantiate)("b", fmi2CoSimulation, q.token, uri, &cb, 0, 0);
  assert_non_null(c);
  nlog = 0;
  assert_int_equal(SYM(&q, fmi2DoStep)(c, 0, 0.001, 1), fmi2Error);
  assert_int_equal(nlog, 1);
  /* an FMI 2 importer reads the names of FMI 2's functions (12.14) */
  assert_int_equal(strncmp(lastlog, "fmi2DoStep: ", 12), 0);
  nlog = 0;
  double r = 0;
  fmi2ValueReference bad_vr = 100000;
  assert_int_equal(SYM(&q, fmi2GetReal)(c, &bad_vr, 1, &r), fmi2Error);
  assert_true(nlog == 1 && strncmp(lastlog, "fmi2GetReal", 11) == 0);
  SYM(&q, fmi2FreeInstance)(c);
  free(m);
  close_pkg(&p);
  close_pkg(&q);
}

/* two instances with different payloads, stepped in turn, give what each gives alone */
static void two_instances(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  result alone150 = run3(&p, m, 0.01, 8.0, NULL, 0);
  result alone200 = run3(&p, m, 0.01, 8.0, "payload.mass", 200.0);
  fmi3Instance in[2];
  fmi3ValueReference mass = (fmi3ValueReference)find_var(m, "payload.mass");
  fmi3ValueReference pos = (fmi3ValueReference)find_var(m, "cylinder.position");
  for (int k = 0; k < 2; k++) {
    in[k] = SYM(&p, fmi3InstantiateCoSimulation)(k ? "b" : "a", p.token, p.res, 0, 0, 0, 0, NULL,
                                                 0, NULL, log_cb3, NULL);
    assert_non_null(in[k]);
  }
  double v200 = 200.0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in[1], &mass, 1, &v200, 1), fmi3OK);
  for (int k = 0; k < 2; k++) {
    assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in[k], 0, 0, 0, 1, 8.0), fmi3OK);
    assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in[k]), fmi3OK);
  }
  double x[2] = {0, 0};
  for (int s = 0; s < 800; s++) {
    for (int k = 0; k < 2; k++) {
      fmi3Boolean ev, term, early;
      double last;
      assert_int_equal(SYM(&p, fmi3DoStep)(in[k], s * 0.01, 0.01, 1, &ev, &term, &early, &last),
                       fmi3OK);
      assert_int_equal(SYM(&p, fmi3GetFloat64)(in[k], &pos, 1, &x[k], 1), fmi3OK);
    }
  }
  printf("# two instances: final positions %.9f / %.9f m, alone %.9f / %.9f m\n", x[0], x[1],
         alone150.x_final, alone200.x_final);
  assert_true(x[0] == alone150.x_final);
  assert_true(x[1] == alone200.x_final);
  assert_true(x[0] != x[1]);
  for (int k = 0; k < 2; k++) {
    SYM(&p, fmi3FreeInstance)(in[k]);
  }
  free(m);
  close_pkg(&p);
}

/* get a state, run on, restore it, run on again: the same; and through serialization */
static void states(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  fmi3ValueReference pos = (fmi3ValueReference)find_var(m, "cylinder.position");
  fmi3Instance in = cosim(&p, "s");
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 0, 0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3Boolean ev, term, early;
  double last, x1, x2, x3;
  for (int s = 0; s < 300; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  fmi3FMUState st = NULL;
  assert_int_equal(SYM(&p, fmi3GetFMUState)(in, &st), fmi3OK);
  size_t n = 0;
  assert_int_equal(SYM(&p, fmi3SerializedFMUStateSize)(in, st, &n), fmi3OK);
  unsigned char *buf = malloc(n);
  assert_int_equal(SYM(&p, fmi3SerializeFMUState)(in, st, buf, n), fmi3OK);
  for (int s = 300; s < 400; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &pos, 1, &x1, 1), fmi3OK);
  assert_int_equal(SYM(&p, fmi3SetFMUState)(in, st), fmi3OK);
  for (int s = 300; s < 400; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &pos, 1, &x2, 1), fmi3OK);
  fmi3FMUState st2 = NULL;
  assert_int_equal(SYM(&p, fmi3DeserializeFMUState)(in, buf, n, &st2), fmi3OK);
  assert_int_equal(SYM(&p, fmi3SetFMUState)(in, st2), fmi3OK);
  for (int s = 300; s < 400; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &pos, 1, &x3, 1), fmi3OK);
  printf("# FMU state at 3 s, 1 s on: %.9f m; restored: %.9f m; deserialized: %.9f m "
         "(%zu bytes)\n", x1, x2, x3, n);
  /* the Jacobian is renewed at a restored state: equal within the tolerance */
  assert_near(x2, x1, 1e-6);
  assert_true(x3 == x2);
  assert_int_equal(SYM(&p, fmi3FreeFMUState)(in, &st), fmi3OK);
  assert_int_equal(SYM(&p, fmi3FreeFMUState)(in, &st2), fmi3OK);
  assert_null(st);
  free(buf);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

/* states right after instantiation, and a state restored into an instance whose
 * parameters were set otherwise (12.12: both were refused): the state is the whole state */
static void states_anywhere(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  fmi3ValueReference pos = (fmi3ValueReference)find_var(m, "cylinder.position");
  fmi3ValueReference mass = (fmi3ValueReference)find_var(m, "payload.mass");
  fmi3Instance a = cosim(&p, "a");
  fmi3Instance b = cosim(&p, "b");
  assert_non_null(a);
  assert_non_null(b);
  /* in the instantiated state: get, and set into the other fresh instance */
  double m200 = 200.0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(a, &mass, 1, &m200, 1), fmi3OK);
  fmi3FMUState s0 = NULL;
  assert_int_equal(SYM(&p, fmi3GetFMUState)(a, &s0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3SetFMUState)(b, s0), fmi3OK);
  double got = 0;
  assert_int_equal(SYM(&p, fmi3GetFloat64)(b, &mass, 1, &got, 1), fmi3OK);
  assert_true(got == 200.0); /* the parameter came with the state */
  /* A runs with 200 kg to 2 s; its state goes into a fresh instance C (150 kg, never
   * initialized) through serialization; both run on to 3 s */
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(a, 0, 0, 0, 1, 8.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(a), fmi3OK);
  /* the mass input, not set, follows the mass parameter that was (12.14: it read 150 kg) */
  fmi3ValueReference mass_in = (fmi3ValueReference)find_var(m, "payload.mass_in");
  assert_int_equal(SYM(&p, fmi3GetFloat64)(a, &mass_in, 1, &got, 1), fmi3OK);
  assert_true(got == 200.0);
  fmi3Boolean ev, term, early;
  double last, xa, xc;
  for (int s = 0; s < 200; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(a, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  fmi3FMUState s2 = NULL;
  assert_int_equal(SYM(&p, fmi3GetFMUState)(a, &s2), fmi3OK);
  size_t n = 0;
  assert_int_equal(SYM(&p, fmi3SerializedFMUStateSize)(a, s2, &n), fmi3OK);
  unsigned char *buf = malloc(n);
  assert_int_equal(SYM(&p, fmi3SerializeFMUState)(a, s2, buf, n), fmi3OK);
  fmi3Instance c = cosim(&p, "c");
  fmi3FMUState sc = NULL;
  assert_int_equal(SYM(&p, fmi3DeserializeFMUState)(c, buf, n, &sc), fmi3OK);
  assert_int_equal(SYM(&p, fmi3SetFMUState)(c, sc), fmi3OK);
  for (int s = 200; s < 300; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(a, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
    assert_int_equal(SYM(&p, fmi3DoStep)(c, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(a, &pos, 1, &xa, 1), fmi3OK);
  assert_int_equal(SYM(&p, fmi3GetFloat64)(c, &pos, 1, &xc, 1), fmi3OK);
  printf("# a state into a fresh instance of other parameters: %.9f m and %.9f m at 3 s\n", xa,
         xc);
  assert_near(xc, xa, 1e-6);
  assert_int_equal(SYM(&p, fmi3GetFloat64)(c, &mass, 1, &got, 1), fmi3OK);
  assert_true(got == 200.0);
  SYM(&p, fmi3FreeFMUState)(a, &s0);
  SYM(&p, fmi3FreeFMUState)(a, &s2);
  SYM(&p, fmi3FreeFMUState)(c, &sc);
  free(buf);
  SYM(&p, fmi3FreeInstance)(a);
  SYM(&p, fmi3FreeInstance)(b);
  SYM(&p, fmi3FreeInstance)(c);
  free(m);
  close_pkg(&p);
}

/* a corrupted serialized state (the controller FMU's, with a drive in SAFE or running) is
 * refused by fmi3DeserializeFMUState, whichever byte is changed, and the instance runs on;
 * before the checks, such a state segfaulted the next doStep (13.5) */
static void corrupt_states(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2-position", 3, "--with-controller");
  fmi3Instance in = cosim(&p, "c");
  assert_non_null(in);
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 0, 0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3Boolean ev, term, early;
  double last;
  for (int s = 0; s < 150; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  fmi3FMUState st = NULL;
  assert_int_equal(SYM(&p, fmi3GetFMUState)(in, &st), fmi3OK);
  size_t n = 0;
  assert_int_equal(SYM(&p, fmi3SerializedFMUStateSize)(in, st, &n), fmi3OK);
  unsigned char *buf = malloc(n);
  assert_int_equal(SYM(&p, fmi3SerializeFMUState)(in, st, buf, n), fmi3OK);
  uint64_t rng = 0x1234567u;
  int refused = 0;
  for (int k = 0; k < 400; k++) {
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    size_t at = (size_t)(rng >> 33) % n;
    unsigned char keep = buf[at];
    buf[at] ^= (unsigned char)(1u + (rng >> 20) % 255u);
    fmi3FMUState bad = NULL;
    int before = nlog;
    if (SYM(&p, fmi3DeserializeFMUState)(in, buf, n, &bad) == fmi3Error) {
      refused++;
      assert_true(nlog > before);
    } else {
      fail_msg("byte %zu of %zu changed, the state was taken", at, n);
    }
    buf[at] = keep;
  }
  fmi3FMUState good = NULL;
  assert_int_equal(SYM(&p, fmi3DeserializeFMUState)(in, buf, n, &good), fmi3OK);
  assert_int_equal(SYM(&p, fmi3SetFMUState)(in, good), fmi3OK);
  for (int s = 150; s < 200; s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  printf("# corrupted FMU states refused: %d of 400 (%zu bytes)\n", refused, n);
  SYM(&p, fmi3FreeFMUState)(in, &st);
  SYM(&p, fmi3FreeFMUState)(in, &good);
  free(buf);
  SYM(&p, fmi3FreeInstance)(in);
  close_pkg(&p);
}

/* an importer that writes back every start value (Simulink, SSP tools) initializes the FMU
 * (12.10): parameters derived from others (a datasheet efficiency's leakage coefficients,
 * the equilibrium pressure, the controller's defaults) are calculatedParameters without a
 * start, which setFloat64 refuses; writing the rest back pins and breaks nothing */
static void write_back_starts(const char *model, const char *extra) {
  pkg p;
  export_and_open(&p, model, 3, extra);
  md *m = parse_md(p.md);
  char *xml = tu_slurp(p.md);
  fmi3Instance in = cosim(&p, "w");
  assert_non_null(in);
  int written = 0;
  for (int i = 0; i < m->n; i++) {
    const mdvar *x = &m->v[i];
    if ((strcmp(x->causality, "parameter") == 0 || strcmp(x->causality, "input") == 0) &&
        x->has_start) {
      fmi3ValueReference vr = x->vr;
      if (SYM(&p, fmi3SetFloat64)(in, &vr, 1, &x->start, 1) != fmi3OK) {
        fail_msg("%s: its start value %.17g is refused: %s", x->name, x->start, lastlog);
      }
      written++;
    }
  }
  int calculated = 0;
  for (const char *q = xml; (q = strstr(q, "causality=\"calculatedParameter\"")); q++) {
    calculated++;
  }
  if (SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 0, 0) != fmi3OK) {
    fail_msg("%s: with every start value written back, initialization fails: %s", model, lastlog);
  }
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3Boolean ev, term, early;
  double last;
  assert_int_equal(SYM(&p, fmi3DoStep)(in, 0, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  printf("# %s: %d start values written back, %d calculated parameters\n", model, written,
         calculated);
  assert_true(calculated > 0);
  SYM(&p, fmi3FreeInstance)(in);
  free(xml);
  free(m);
  close_pkg(&p);
}

static void start_values(void **state) {
  (void)state;
  write_back_starts("prototype2", NULL);
  write_back_starts("prototype2-position", "--with-controller");
  /* a calculated parameter is refused with a message */
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  fmi3Instance in = cosim(&p, "c");
  /* a displacement per radian says so (12.14: it was declared m3, 2 pi off a datasheet's) */
  for (int i = 0; i < m->n; i++) {
    if (strcmp(m->v[i].name, "p1.displacement") == 0) {
      assert_string_equal(m->v[i].unit, "m3/rad");
    }
  }
  fmi3ValueReference vr = (fmi3ValueReference)find_var(m, "p1.internal_leakage");
  double v = 9.62500000000001e-13;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &vr, 1, &v, 1), fmi3Error);
  assert_non_null(strstr(lastlog, "calculated from other parameters"));
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

/* every declared min and max of a parameter or input is a value setFloat64 accepts (12.11:
 * FMI bounds are inclusive; 62 of prototype2's were open and refused) */
static void declared_bounds(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  fmi3Instance in = cosim(&p, "b");
  assert_non_null(in);
  int tried = 0, refused = 0;
  for (int i = 0; i < m->n; i++) {
    const mdvar *x = &m->v[i];
    if (strcmp(x->causality, "parameter") != 0 && strcmp(x->causality, "input") != 0) {
      continue;
    }
    const double b[2] = {x->min, x->max};
    for (int k = 0; k < 2; k++) {
      if (!isfinite(b[k])) {
        continue;
      }
      tried++;
      fmi3ValueReference vr = x->vr;
      if (SYM(&p, fmi3SetFloat64)(in, &vr, 1, &b[k], 1) != fmi3OK) {
        refused++;
        print_message("refused: %s = %.17g (%s)\n", x->name, b[k], lastlog);
      }
    }
  }
  printf("# declared bounds: %d set, %d refused\n", tried, refused);
  assert_true(tried > 100);
  assert_int_equal(refused, 0);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

/* does the modelDescription declare that output o depends on input i? */
static bool declares(const char *xml, unsigned o, unsigned i) {
  char key[64];
  snprintf(key, sizeof key, "<Output valueReference=\"%u\" dependencies=\"", o);
  const char *at = strstr(xml, key);
  if (!at) {
    fail_msg("output %u has no dependencies attribute", o);
  }
  at += strlen(key);
  while (*at && *at != '"') {
    char *end;
    unsigned long v = strtoul(at, &end, 10);
    if (end == at) {
      break;
    }
    if (v == i) {
      return true;
    }
    at = end;
    while (*at == ' ') {
      at++;
    }
  }
  return false;
}

/* outputs declare their direct dependencies on inputs (12.13): a probe changes each input
 * at a moving state and reads every output back without a step; whatever changes must be
 * declared, and most outputs depend on no input */
static void probe_dependencies(const char *model, const char *extra, double t) {
  pkg p;
  export_and_open(&p, model, 3, extra);
  md *m = parse_md(p.md);
  char *xml = tu_slurp(p.md);
  fmi3Instance in = cosim(&p, "d");
  assert_non_null(in);
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 0, 0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3Boolean ev, term, early;
  double last;
  for (int s = 0; s < (int)(t / 0.01 + 0.5); s++) {
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 0, &ev, &term, &early, &last), fmi3OK);
  }
  int nout = 0, free_of_inputs = 0, changed = 0, ninputs = 0;
  static fmi3ValueReference outs[MAXV];
  static double y0[MAXV], y1[MAXV];
  for (int k = 0; k < m->n; k++) {
    if (strcmp(m->v[k].causality, "output") == 0) {
      outs[nout++] = m->v[k].vr;
    }
  }
  for (int o = 0; o < nout; o++) {
    char key[64];
    snprintf(key, sizeof key, "<Output valueReference=\"%u\" dependencies=\"\"", outs[o]);
    free_of_inputs += strstr(xml, key) != NULL;
  }
  for (int k = 0; k < m->n; k++) {
    if (strcmp(m->v[k].causality, "input") != 0) {
      continue;
    }
    ninputs++;
    fmi3ValueReference vr = m->v[k].vr;
    double was, now;
    assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &vr, 1, &was, 1), fmi3OK);
    now = was * 0.9 + 0.1 * (isfinite(m->v[k].max) && m->v[k].max > was ? m->v[k].max : was + 1);
    now = now == was ? was + 1 : now;
    /* the baseline with the input set to its present value (setting it pins it) */
    assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &vr, 1, &was, 1), fmi3OK);
    assert_int_equal(SYM(&p, fmi3GetFloat64)(in, outs, (size_t)nout, y0, (size_t)nout), fmi3OK);
    assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &vr, 1, &now, 1), fmi3OK);
    assert_int_equal(SYM(&p, fmi3GetFloat64)(in, outs, (size_t)nout, y1, (size_t)nout), fmi3OK);
    for (int o = 0; o < nout; o++) {
      if (fabs(y1[o] - y0[o]) > 1e-12 * (fabs(y0[o]) + 1e-9)) {
        changed++;
        if (!declares(xml, outs[o], vr)) {
          fail_msg("%s: output %u changed with input %s but does not declare it", model,
                   outs[o], m->v[k].name);
        }
      }
    }
    assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &vr, 1, &was, 1), fmi3OK);
  }
  printf("# output dependencies of %s%s%s: %d of %d outputs depend on no input; %d inputs, %d "
         "direct changes seen, all declared\n",
         model, extra ? " " : "", extra ? extra : "", free_of_inputs, nout, ninputs, changed);
  assert_true(2 * free_of_inputs > nout); /* most */
  free(xml);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

static void output_dependencies(void **state) {
  (void)state;
  probe_dependencies("prototype2", NULL, 3.0);
  probe_dependencies("prototype1", NULL, 3.0);
  probe_dependencies("prototype2-position", "--with-controller", 2.0);
}

/* modelDescription.xml against the binary and the parameter tables */
static const char *const fmi3_functions[] = {
    "fmi3GetVersion", "fmi3SetDebugLogging", "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation", "fmi3InstantiateScheduledExecution", "fmi3FreeInstance",
    "fmi3EnterInitializationMode", "fmi3ExitInitializationMode", "fmi3EnterEventMode",
    "fmi3Terminate", "fmi3Reset", "fmi3GetFloat32", "fmi3GetFloat64", "fmi3GetInt8",
    "fmi3GetUInt8", "fmi3GetInt16", "fmi3GetUInt16", "fmi3GetInt32", "fmi3GetUInt32",
    "fmi3GetInt64", "fmi3GetUInt64", "fmi3GetBoolean", "fmi3GetString", "fmi3GetBinary",
    "fmi3GetClock", "fmi3SetFloat32", "fmi3SetFloat64", "fmi3SetInt8", "fmi3SetUInt8",
    "fmi3SetInt16", "fmi3SetUInt16", "fmi3SetInt32", "fmi3SetUInt32", "fmi3SetInt64",
    "fmi3SetUInt64", "fmi3SetBoolean", "fmi3SetString", "fmi3SetBinary", "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies", "fmi3GetVariableDependencies", "fmi3GetFMUState",
    "fmi3SetFMUState", "fmi3FreeFMUState", "fmi3SerializedFMUStateSize", "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState", "fmi3GetDirectionalDerivative", "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode", "fmi3ExitConfigurationMode", "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction", "fmi3GetShiftDecimal", "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal", "fmi3SetIntervalFraction", "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction", "fmi3EvaluateDiscreteStates", "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode", "fmi3CompletedIntegratorStep", "fmi3SetTime",
    "fmi3SetContinuousStates", "fmi3GetContinuousStateDerivatives", "fmi3GetEventIndicators",
    "fmi3GetContinuousStates", "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators", "fmi3GetNumberOfContinuousStates", "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives", "fmi3DoStep", "fmi3ActivateModelPartition", NULL};
static const char *const fmi2_functions[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
    "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus", "fmi2GetStringStatus", NULL};

static void consistency(void **state) {
  (void)state;
  for (int fmi = 3; fmi >= 2; fmi--) {
    pkg p;
    export_and_open(&p, fmi == 3 ? "prototype2" : "prototype2-position", fmi,
                    fmi == 3 ? NULL : "--with-controller");
    md *m = parse_md(p.md);
    ddh_model *dm = tu_load(fmi == 3 ? "prototype2" : "prototype2-position", NULL);
    int nparam = 0, nout = 0, nin = 0;
    for (int i = 0; i < m->n; i++) {
      const mdvar *v = &m->v[i];
      assert_int_equal(v->vr, (unsigned)i); /* value references are positions */
      for (int j = 0; j < i; j++) {
        assert_string_not_equal(m->v[j].name, v->name);
      }
      if (v->unit[0]) { /* every unit is declared */
        bool found = false;
        for (int u = 0; u < m->nunits; u++) {
          found |= strcmp(m->units[u], v->unit) == 0;
        }
        assert_true(found);
      }
      if (strcmp(v->causality, "parameter") == 0) {
        /* the parameter tables: same SI unit and value as the compiled model */
        double val;
        assert_int_equal(ddh_model_param(dm, v->name, &val), DDH_OK);
        assert_true(v->has_start);
        assert_near(v->start, val, 1e-12 * fabs(val));
        const char *u = ddh_model_param_unit(dm, v->name);
        assert_string_equal(v->unit, u);
        assert_true(v->start >= v->min && v->start <= v->max);
        nparam++;
      } else if (strcmp(v->causality, "output") == 0) {
        nout++;
      } else if (strcmp(v->causality, "input") == 0) {
        nin++;
      }
    }
    printf("# FMI %d modelDescription: %d variables (%d parameters, %d inputs, %d outputs), "
           "%d units\n", fmi, m->n, nparam, nin, nout, m->nunits);
    assert_true(nparam > 50 && nout > 20 && nin >= 2);
    /* the binary: every FMI function exported, and nothing but libc and libm needed */
    const char *const *fns = fmi == 3 ? fmi3_functions : fmi2_functions;
    for (int k = 0; fns[k]; k++) {
      if (!dlsym(p.lib, fns[k])) {
        fail_msg("%s does not export %s", p.so, fns[k]);
      }
    }
    char out[4096];
    assert_int_equal(tu_sh(out, sizeof out, "readelf -d %s | grep NEEDED", p.so), 0);
    for (char *line = strtok(out, "\n"); line; line = strtok(NULL, "\n")) {
      bool ok = strstr(line, "[libc.so.6]") || strstr(line, "[libm.so.6]");
#ifdef DDH_SANITIZED
      ok = ok || strstr(line, "libasan") || strstr(line, "libubsan");
#endif
      if (!ok) {
        fail_msg("the FMU binary needs more than libc and libm: %s", line);
      }
    }
    /* the binary serves what the XML says: every parameter's start value */
    if (fmi == 3) {
      fmi3Instance in = SYM(&p, fmi3InstantiateCoSimulation)("c", p.token, p.res, 0, 0, 0, 0,
                                                             NULL, 0, NULL, log_cb3, NULL);
      assert_non_null(in);
      for (int i = 0; i < m->n; i++) {
        if (strcmp(m->v[i].causality, "parameter") == 0) {
          fmi3ValueReference vr = m->v[i].vr;
          double y;
          assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &vr, 1, &y, 1), fmi3OK);
          assert_near(y, m->v[i].start, 1e-12 * fabs(y));
        }
      }
      SYM(&p, fmi3FreeInstance)(in);
    }
    ddh_model_free(dm);
    free(m);
    close_pkg(&p);
  }
}

/* the controller inside: the FMU follows a position input */
static void with_controller(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2-position", 3, "--with-controller");
  md *m = parse_md(p.md);
  fmi3Instance in = cosim(&p, "w");
  assert_non_null(in);
  fmi3ValueReference ref = (fmi3ValueReference)find_var(m, "controller.position");
  fmi3ValueReference pos = (fmi3ValueReference)find_var(m, "cylinder.position");
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 1, 6.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  double target = 0.15, x = 0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &ref, 1, &target, 1), fmi3OK);
  fmi3ValueReference wref = (fmi3ValueReference)find_var(m, "motor.speed_ref");
  int finite_refs = 0;
  for (int s = 0; s < 600; s++) {
    fmi3Boolean ev, term, early;
    double last, w;
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
    assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &wref, 1, &w, 1), fmi3OK);
    finite_refs += isfinite(w); /* the drive's speed reference (12.14: NaN at every step) */
  }
  assert_int_equal(finite_refs, 600);
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &pos, 1, &x, 1), fmi3OK);
  printf("# FMU with the controller: position input 150 mm, reached %.2f mm after 6 s\n", 1e3 * x);
  assert_near(x, 0.15, 0.5e-3);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

/* The zonal machines as FMUs: two drives on one DC bus, fed by a battery whose open-circuit
 * voltage is a curve (exported in SI with the model), or by a genset whose engine's
 * full-load torque is one; 14 s in 10-ms steps against ddh simulate's run. */
static void zonal_one(const char *model, const char *store, const char *store_col) {
  pkg p;
  export_and_open(&p, model, 3, "--with-controller");
  md *m = parse_md(p.md);
  fmi3Instance in = cosim(&p, "z");
  assert_non_null(in);
  const char *names[] = {store, "boom_cylinder.position", "arm_cylinder.position",
                         "bus.voltage"};
  fmi3ValueReference vr[4];
  for (int k = 0; k < 4; k++) {
    assert_true(find_var(m, names[k]) >= 0);
    vr[k] = (fmi3ValueReference)find_var(m, names[k]);
  }
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 1, 14.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  double y[4];
  for (int s = 0; s < 1400; s++) {
    fmi3Boolean ev, term, early;
    double last;
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, vr, 4, y, 4), fmi3OK);
  const char *cols[] = {store_col, "boom_cylinder.position_m", "arm_cylinder.position_m",
                        "bus.voltage_V", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 0.01};
  tu_simulate(&r, model, NULL, &o, cols);
  printf("# %s FMU: %s %.9g (simulate %.9g), positions %.6f / %.6f m (simulate %.6f / %.6f), "
         "bus %.4f V (%.4f)\n",
         model, store, y[0], r.y[0][r.n - 1], y[1], y[2], r.y[1][r.n - 1], r.y[2][r.n - 1], y[3],
         r.y[3][r.n - 1]);
  assert_near(y[0], r.y[0][r.n - 1], 1e-9 * fmax(1.0, fabs(r.y[0][r.n - 1])));
  assert_near(y[1], r.y[1][r.n - 1], 1e-6);
  assert_near(y[2], r.y[2][r.n - 1], 1e-6);
  assert_near(y[3], r.y[3][r.n - 1], 1e-3);
  tu_free(&r);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

static void zonal_machine(void **state) {
  (void)state;
  zonal_one("zonal-two-axes", "pack.soc", "pack.soc_1");
  zonal_one("zonal-two-axes-genset", "diesel.fuel_mass", "diesel.fuel_mass_kg");
}

/* the command's own errors: exit status, message, nothing left behind */
static void cli_errors(void **state) {
  (void)state;
  char out[4096], dir[256];
  snprintf(dir, sizeof dir, "/tmp/ddh-test-fmucli-%d", (int)getpid());
  mkdir(dir, 0755);
  int rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/a.fmu", DDH_EXE,
                 tu_model("prototype2-position"), dir);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, "--with-controller"));
  rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/a.fmu --with-controller", DDH_EXE,
             tu_model("prototype2"), dir);
  assert_int_equal(rc, 1);
  rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/a.zip", DDH_EXE, tu_model("prototype2"), dir);
  assert_int_equal(rc, 1);
  rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/a.fmu --fmi 4", DDH_EXE, tu_model("prototype2"),
             dir);
  assert_int_equal(rc, 2);
  rc = tu_sh(out, sizeof out, "%s fmu %s -o %s/a.fmu --set payload.mass=-1kg", DDH_EXE,
             tu_model("prototype2"), dir);
  assert_int_equal(rc, 1);
  assert_non_null(strstr(out, "payload.mass"));
  rc = tu_sh(out, sizeof out, "ls -A %s", dir);
  assert_int_equal(rc, 0);
  assert_string_equal(out, ""); /* no FMU, no temporary file */
  /* control characters in the model's name and description (13.7): modelDescription.xml
   * stays well-formed (no raw C0 control; tab and newline as character references) */
  char *text = tu_slurp(tu_model("prototype2"));
  char *body = strstr(text, "\ndescription:");
  assert_non_null(body);
  body = strchr(body + 1, '\n'); /* the model after its name and description */
  assert_non_null(body);
  char yaml[300];
  snprintf(yaml, sizeof yaml, "%s/c.yaml", dir);
  FILE *f = fopen(yaml, "w");
  assert_non_null(f);
  fprintf(f, "name: \"a\\x01b\\tc<\\x1f\\\"\"\ndescription: \"line\\nnext \\x02\"\n%s",
          body);
  fclose(f);
  free(text);
  rc = tu_sh(out, sizeof out,
             "%s fmu %s -o %s/c.fmu && unzip -p %s/c.fmu modelDescription.xml | "
             "LC_ALL=C tr -d '\\n' | LC_ALL=C grep -c '[[:cntrl:]]'; "
             "unzip -p %s/c.fmu modelDescription.xml | grep -o 'modelName=\"[^\"]*\"'",
             DDH_EXE, yaml, dir, dir, dir);
  printf("# a model name with control characters: %s", out);
  assert_non_null(strstr(out, "\n0\n")); /* no control character but line ends */
  assert_non_null(strstr(out, "modelName=\"a\xEF\xBF\xBD" "b&#9;c&lt;\xEF\xBF\xBD&quot;\""));
  rc = tu_sh(out, sizeof out, "rm -f %s/c.yaml %s/c.fmu", dir, dir);
  rmdir(dir);
}

/* the inputs: an external force on the payload changes the run and its ledger closes */
static void inputs(void **state) {
  (void)state;
  pkg p;
  export_and_open(&p, "prototype2", 3, NULL);
  md *m = parse_md(p.md);
  fmi3Instance in = cosim(&p, "i");
  assert_non_null(in);
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 1, 8.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3ValueReference f = (fmi3ValueReference)find_var(m, "payload.force_in");
  fmi3ValueReference vr[4] = {(fmi3ValueReference)find_var(m, "cylinder.position"),
                              (fmi3ValueReference)find_var(m, "energy.residual"),
                              (fmi3ValueReference)find_var(m, "energy.electrical_in"),
                              (fmi3ValueReference)find_var(m, "energy.boundary")};
  double force = 300.0;
  assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &f, 1, &force, 1), fmi3OK);
  for (int s = 0; s < 800; s++) {
    fmi3Boolean ev, term, early;
    double last;
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
  }
  double y[4];
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, vr, 4, y, 4), fmi3OK);
  result ref = run3(&p, m, 0.01, 8.0, NULL, 0);
  printf("# input payload.force_in = 300 N: position at 8 s %.6f m (without: %.6f m), external "
         "work %.1f J, residual %.2e of the input\n", y[0], ref.x_final, y[3], y[1] / y[2]);
  assert_true(y[0] < ref.x_final - 1e-4); /* more load, the same motor speed: more leakage */
  assert_true(fabs(y[1]) < 1e-3 * y[2]);
  /* a mass step while lifting (3 s: the rod moves): the kinetic energy the added mass
   * brings is booked across the boundary, the balance still closes (12.14: -0.103 J) */
  assert_int_equal(SYM(&p, fmi3Reset)(in), fmi3OK);
  assert_int_equal(SYM(&p, fmi3EnterInitializationMode)(in, 0, 0, 0, 1, 8.0), fmi3OK);
  assert_int_equal(SYM(&p, fmi3ExitInitializationMode)(in), fmi3OK);
  fmi3ValueReference mi = (fmi3ValueReference)find_var(m, "payload.mass_in");
  double r_before = 0, r_after = 0;
  for (int s = 0; s < 400; s++) {
    fmi3Boolean ev, term, early;
    double last;
    if (s == 300) {
      assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &vr[1], 1, &r_before, 1), fmi3OK);
      double heavier = 1500.0;
      assert_int_equal(SYM(&p, fmi3SetFloat64)(in, &mi, 1, &heavier, 1), fmi3OK);
      assert_int_equal(SYM(&p, fmi3GetFloat64)(in, &vr[1], 1, &r_after, 1), fmi3OK);
    }
    assert_int_equal(SYM(&p, fmi3DoStep)(in, s * 0.01, 0.01, 1, &ev, &term, &early, &last), fmi3OK);
  }
  assert_int_equal(SYM(&p, fmi3GetFloat64)(in, vr, 4, y, 4), fmi3OK);
  printf("# a mass step 150 -> 1500 kg at 3 s: residual %.3g J before, %.3g J just after, %.3g J "
         "at 4 s\n",
         r_before, r_after, y[1]);
  assert_true(fabs(r_after - r_before) < 1e-9);
  assert_true(fabs(y[1]) < 1e-3 * y[2]);
  SYM(&p, fmi3FreeInstance)(in);
  free(m);
  close_pkg(&p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cli_errors), cmocka_unit_test(inputs),
      cmocka_unit_test(reproduce_simulate), cmocka_unit_test(misuse),
      cmocka_unit_test(two_instances),      cmocka_unit_test(states),
      cmocka_unit_test(corrupt_states),
      cmocka_unit_test(states_anywhere),
      cmocka_unit_test(declared_bounds),
      cmocka_unit_test(start_values),
      cmocka_unit_test(output_dependencies),
      cmocka_unit_test(consistency),        cmocka_unit_test(with_controller),
      cmocka_unit_test(zonal_machine),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
