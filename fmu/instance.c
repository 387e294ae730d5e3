/* instance.c - a ddh FMU instance, independent of the FMI version: it loads the model the
 * FMU carries (resources/model.ddh: the flat form, SI numbers) and the export's settings
 * (resources/ddh-fmu.txt), checks the instantiation token, serves the variables of
 * src/model/vars.c, and runs the simulation between communication points with the
 * integrator the model chose (CVODE, or the fixed-step SDIRK with the drive's controller),
 * sub-stepping internally: any communication step works, and events (end stops,
 * breakpoints, controller samples) fall inside steps. Parameters are set before
 * initialization ends; the model is then recompiled with them, so derived constants stay
 * consistent. Calls out of order return an error and log it; nothing here aborts. */
#define _POSIX_C_SOURCE 200809L
#include "fmu.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FMU_MAGIC 0x64646866u   /* "ddhf" */
#define STATE_MAGIC 0x64646874u /* "ddht" */

const char *const fmu_categories[CAT_COUNT] = {"logStatusError", "logStatusWarning", "logCalls",
                                                "logEvents"};
static const char *const state_names[] = {"instantiated", "initialization mode", "step mode",
                                          "terminated", "error"};

bool fmu_valid(const fmu *f) { return f && f->magic == FMU_MAGIC; }

/* the functions as an FMI 2 importer knows them: messages name the function it called */
static const char *const fmi2_names[][2] = {
    {"instantiate", "fmi2Instantiate"},
    {"setupExperiment", "fmi2SetupExperiment"},
    {"enterInitializationMode", "fmi2EnterInitializationMode"},
    {"exitInitializationMode", "fmi2ExitInitializationMode"},
    {"doStep", "fmi2DoStep"},
    {"terminate", "fmi2Terminate"},
    {"reset", "fmi2Reset"},
    {"getFloat64", "fmi2GetReal"},
    {"setFloat64", "fmi2SetReal"},
    {"getFMUState", "fmi2GetFMUstate"},
    {"setFMUState", "fmi2SetFMUstate"},
    {"freeFMUState", "fmi2FreeFMUstate"},
    {"serializedFMUStateSize", "fmi2SerializedFMUstateSize"},
    {"serializeFMUState", "fmi2SerializeFMUstate"},
    {"deserializeFMUState", "fmi2DeSerializeFMUstate"},
    {"setDebugLogging", "fmi2SetDebugLogging"},
};

void fmu_log(fmu *f, int status, int cat, const char *fmt, ...) {
  if (!f || !f->log) {
    return;
  }
  /* errors and warnings always go out; calls and events when logging is on */
  if (cat >= CAT_CALLS && (!f->logging || !f->cat_on[cat])) {
    return;
  }
  char msg[1024], named[1100];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  const char *out = msg;
  for (size_t k = 0; f->fmi == 2 && k < sizeof fmi2_names / sizeof fmi2_names[0]; k++) {
    size_t n = strlen(fmi2_names[k][0]);
    if (strncmp(msg, fmi2_names[k][0], n) == 0 && (msg[n] == ':' || msg[n] == 0)) {
      snprintf(named, sizeof named, "%s%s", fmi2_names[k][1], msg + n);
      out = named;
      break;
    }
  }
  f->log(f->log_ctx, status, fmu_categories[cat], out);
}

bool fmu_in(fmu *f, unsigned allowed, const char *function) {
  if (!fmu_valid(f)) {
    return false;
  }
  if (!(allowed & (1u << f->state))) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "%s: not allowed in %s", function, state_names[f->state]);
    return false;
  }
  fmu_log(f, FMU_OK, CAT_CALLS, "%s", function);
  return true;
}

int fmu_unsupported(fmu *f, const char *function) {
  if (fmu_valid(f)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR,
            "%s: not supported (this FMU is for co-simulation, with Float64 variables only)",
            function);
  }
  return FMU_ERROR;
}

static char *slurp(const char *path) {
  FILE *fp = fopen(path, "rb");
  if (!fp) {
    return NULL;
  }
  char *buf = NULL;
  size_t n = 0, cap = 0;
  for (;;) {
    if (n + 4096 + 1 > cap) {
      cap = cap ? 2 * cap : 65536;
      char *nb = realloc(buf, cap);
      if (!nb) {
        free(buf);
        fclose(fp);
        return NULL;
      }
      buf = nb;
    }
    size_t k = fread(buf + n, 1, 4096, fp);
    n += k;
    if (k < 4096) {
      break;
    }
  }
  bool bad = ferror(fp);
  fclose(fp);
  if (bad) {
    free(buf);
    return NULL;
  }
  buf[n] = 0;
  return buf;
}

/* compile the carried model with the parameters the importer set */
static int build(fmu *f) {
  ddh_error err = {0};
  ddh_spec *s = NULL;
  ddh_status st = ddh_spec_load_flat(f->yaml, "model.ddh", &s, &err);
  for (int i = 0; !st && f->pset && i < f->nvars; i++) {
    if (f->pset[i] && f->vars[i].kind == DDH_VAR_PARAM) {
      char num[48], set[256];
      ddh_format_number(num, sizeof num, f->pval[i], 17);
      snprintf(set, sizeof set, "%s=%s", f->vars[i].name, num);
      st = ddh_spec_set(s, set, &err);
    }
  }
  ddh_model *m = NULL;
  if (!st) {
    st = ddh_model_compile(s, &m, &err);
  }
  ddh_spec_free(s);
  ddh_data *d = NULL;
  if (!st) {
    st = ddh_data_create(m, &d, &err);
  }
  if (st) {
    ddh_model_free(m);
    fmu_log(f, FMU_ERROR, CAT_ERROR, "the model does not compile: %s", err.msg);
    return FMU_ERROR;
  }
  ddh_data_free(f->d);
  ddh_model_free(f->m);
  f->m = m;
  f->d = d;
  /* an input not set follows the model as compiled now (payload.mass_in is the mass
   * parameter that was set, not the file's) */
  ddh_var *nv = NULL;
  if (f->vars && ddh_vars_build(m, f->with_ctrl, &nv) == f->nvars) {
    for (int i = 0; i < f->nvars; i++) {
      if (f->vars[i].kind == DDH_VAR_INPUT) {
        f->vars[i].start = nv[i].start;
      }
    }
  }
  free(nv);
  return FMU_OK;
}

static int reset_sim(fmu *f) {
  ddh_run_opts o = {0};
  o.t_end = f->stop_defined ? f->t_stop - f->t0 : 1e12;
  if (!(o.t_end > 0)) {
    o.t_end = 1e12;
  }
  ddh_error err = {0};
  if (ddh_reset(f->m, f->d, &o, &err)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "cannot start the simulation: %s", err.msg);
    return FMU_ERROR;
  }
  for (int i = 0; i < f->nvars; i++) {
    if (f->pset[i] && f->vars[i].kind == DDH_VAR_INPUT) {
      ddh_set_input(f->m, f->d, f->vars[i].key, f->pval[i]);
    }
  }
  f->t = f->t0;
  f->fault_logged = 0;
  return FMU_OK;
}

fmu *fmu_new(int fmi, const char *name, const char *token, const char *resources, bool logging,
             fmu_log_fn log, void *log_ctx) {
  fmu *f = calloc(1, sizeof *f);
  if (!f) {
    return NULL;
  }
  f->magic = FMU_MAGIC;
  f->fmi = fmi;
  f->log = log;
  f->log_ctx = log_ctx;
  f->logging = logging;
  for (int c = 0; c < CAT_COUNT; c++) {
    f->cat_on[c] = true;
  }
  snprintf(f->name, sizeof f->name, "%s", name ? name : "");
  if (!name || !name[0]) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "instantiate: the instance name must not be empty");
    goto fail;
  }
  if (!resources || !resources[0]) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "instantiate: no resource location given");
    goto fail;
  }
  size_t len = strlen(resources);
  snprintf(f->resources, sizeof f->resources, "%s%s", resources,
           resources[len - 1] == '/' ? "" : "/");
  char path[1200];
  snprintf(path, sizeof path, "%sddh-fmu.txt", f->resources);
  char *conf = slurp(path);
  if (!conf) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "instantiate: cannot read %s: %s", path, strerror(errno));
    goto fail;
  }
  char tok[128] = "";
  int ctrl = 0;
  const char *tp = strstr(conf, "token ");
  const char *cp = strstr(conf, "controller ");
  if (tp) {
    sscanf(tp + 6, "%127s", tok);
  }
  if (cp) {
    ctrl = atoi(cp + 11);
  }
  free(conf);
  if (!token || strcmp(token, tok) != 0) {
    fmu_log(f, FMU_ERROR, CAT_ERROR,
            "instantiate: instantiation token \"%s\" does not match this FMU's \"%s\"",
            token ? token : "(null)", tok);
    goto fail;
  }
  f->with_ctrl = ctrl != 0;
  snprintf(path, sizeof path, "%smodel.ddh", f->resources);
  f->yaml = slurp(path);
  if (!f->yaml) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "instantiate: cannot read %s: %s", path, strerror(errno));
    goto fail;
  }
  if (build(f)) {
    goto fail;
  }
  f->nvars = ddh_vars_build(f->m, f->with_ctrl, &f->vars);
  f->pval = f->nvars > 0 ? calloc((size_t)f->nvars, sizeof *f->pval) : NULL;
  f->pset = f->nvars > 0 ? calloc((size_t)f->nvars, 1) : NULL;
  f->y = calloc((size_t)ddh_output_count(f->m) + 1, sizeof *f->y);
  if (f->nvars < 0 || !f->pval || !f->pset || !f->y) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "instantiate: out of memory");
    goto fail;
  }
  f->state = ST_INSTANTIATED;
  fmu_log(f, FMU_OK, CAT_CALLS, "instantiated %s: %d variables", f->name, f->nvars);
  return f;
fail:
  fmu_free(f);
  return NULL;
}

void fmu_free(fmu *f) {
  if (!fmu_valid(f)) {
    return;
  }
  ddh_data_free(f->d);
  ddh_model_free(f->m);
  free(f->vars);
  free(f->pval);
  free(f->pset);
  free(f->y);
  free(f->yaml);
  f->magic = 0;
  free(f);
}

int fmu_set_debug_logging(fmu *f, bool on, size_t n, const char *const cats[]) {
  if (!fmu_valid(f)) {
    return FMU_ERROR;
  }
  if (n > 0 && !cats) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "setDebugLogging: %zu categories but no array", n);
    return FMU_ERROR;
  }
  f->logging = on;
  for (int c = 0; c < CAT_COUNT; c++) {
    f->cat_on[c] = n == 0;
  }
  for (size_t i = 0; i < n; i++) {
    int found = -1;
    for (int c = 0; c < CAT_COUNT; c++) {
      if (cats[i] && strcmp(cats[i], fmu_categories[c]) == 0) {
        found = c;
      }
    }
    if (found < 0) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "setDebugLogging: unknown category \"%s\"",
              cats[i] ? cats[i] : "(null)");
      return FMU_ERROR;
    }
    f->cat_on[found] = true;
  }
  return FMU_OK;
}

int fmu_enter_init(fmu *f, bool tol_defined, double tol, double start, bool stop_defined,
                   double stop) {
  if (!fmu_in(f, 1u << ST_INSTANTIATED, "enterInitializationMode")) {
    return FMU_ERROR;
  }
  (void)tol;
  if (tol_defined) {
    fmu_log(f, FMU_OK, CAT_EVENTS, "tolerance %g noted; the model's solver settings are used",
            tol);
  }
  if (!(fabs(start) <= FMU_TIME_MAX) ||
      (stop_defined && !(stop > start && stop - start <= FMU_TIME_MAX))) {
    fmu_log(f, FMU_ERROR, CAT_ERROR,
            "enterInitializationMode: start %g s, stop %g s: the start within +-%g s, the stop "
            "after it and at most %g s later",
            start, stop, FMU_TIME_MAX, FMU_TIME_MAX);
    return FMU_ERROR;
  }
  f->t0 = start;
  f->stop_defined = stop_defined;
  f->t_stop = stop;
  bool params = false;
  for (int i = 0; i < f->nvars; i++) {
    params |= f->pset[i] && f->vars[i].kind == DDH_VAR_PARAM;
  }
  if ((params && build(f)) || reset_sim(f)) {
    f->state = ST_ERROR;
    return FMU_ERROR;
  }
  f->state = ST_INIT;
  return FMU_OK;
}

int fmu_exit_init(fmu *f) {
  if (!fmu_in(f, 1u << ST_INIT, "exitInitializationMode")) {
    return FMU_ERROR;
  }
  /* parameters set during initialization mode: compile again with them */
  bool params = false;
  for (int i = 0; i < f->nvars; i++) {
    params |= f->pset[i] == 2;
  }
  if (params) {
    for (int i = 0; i < f->nvars; i++) {
      f->pset[i] = f->pset[i] ? 1 : 0;
    }
    if (build(f) || reset_sim(f)) {
      f->state = ST_ERROR;
      return FMU_ERROR;
    }
  }
  f->state = ST_STEP;
  return FMU_OK;
}

int fmu_do_step(fmu *f, double t, double h, double *last) {
  if (last) {
    *last = fmu_valid(f) ? f->t : t;
  }
  if (!fmu_in(f, 1u << ST_STEP, "doStep")) {
    return FMU_ERROR;
  }
  double tol = 1e-9 * (fabs(f->t) > 1.0 ? fabs(f->t) : 1.0);
  if (!(fabs(t - f->t) <= tol)) { /* NaN too */
    fmu_log(f, FMU_ERROR, CAT_ERROR,
            "doStep: currentCommunicationPoint %.17g is not the FMU's time %.17g", t, f->t);
    return FMU_ERROR;
  }
  if (!(h > 0) || !(t + h - f->t0 <= FMU_TIME_MAX)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR,
            "doStep: communicationStepSize %g s: positive, and the time at most %g s after the "
            "start",
            h, FMU_TIME_MAX);
    return FMU_ERROR;
  }
  if (f->stop_defined && t + h > f->t_stop + tol) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "doStep: %g + %g is past the stop time %g", t, h, f->t_stop);
    return FMU_ERROR;
  }
  ddh_error err = {0};
  if (ddh_advance(f->m, f->d, t + h - f->t0, &err)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "doStep from %g s: %s", t, err.msg);
    f->state = ST_ERROR;
    return FMU_ERROR;
  }
  f->t = t + h;
  if (last) {
    *last = f->t;
  }
  ddh_ctrl_status cs;
  if (!f->fault_logged && ddh_ctrl_status_get(f->m, f->d, &cs) == DDH_OK && cs.fault) {
    f->fault_logged = 1;
    fmu_log(f, FMU_OK, CAT_EVENTS, "the drive latched fault %s at %g s and holds the load",
            cs.fault_name, cs.t_detect + f->t0);
  }
  return FMU_OK;
}

int fmu_terminate(fmu *f) {
  if (!fmu_in(f, (1u << ST_INIT) | (1u << ST_STEP), "terminate")) {
    return FMU_ERROR;
  }
  f->state = ST_TERMINATED;
  return FMU_OK;
}

int fmu_reset(fmu *f) {
  if (!fmu_in(f, 0x1Fu, "reset")) {
    return FMU_ERROR;
  }
  memset(f->pset, 0, (size_t)f->nvars);
  f->stop_defined = false;
  f->t0 = f->t = 0.0;
  if (build(f)) {
    f->state = ST_ERROR;
    return FMU_ERROR;
  }
  f->state = ST_INSTANTIATED;
  return FMU_OK;
}

static bool vr_ok(fmu *f, const unsigned *vr, size_t n, const void *v, const char *fn) {
  if (n > 0 && (!vr || !v)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "%s: null array for %zu values", fn, n);
    return false;
  }
  for (size_t i = 0; i < n; i++) {
    if (vr[i] >= (unsigned)f->nvars) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "%s: value reference %u does not exist (0..%d)", fn,
              vr[i], f->nvars - 1);
      return false;
    }
  }
  return true;
}

int fmu_get_real(fmu *f, const unsigned *vr, size_t n, double *v) {
  if (!fmu_in(f, 0x1Fu, "getFloat64") || !vr_ok(f, vr, n, v, "getFloat64")) {
    return FMU_ERROR;
  }
  bool outputs = false;
  for (size_t i = 0; i < n; i++) {
    int k = f->vars[vr[i]].kind;
    outputs |= k == DDH_VAR_OUTPUT || k == DDH_VAR_ENERGY;
  }
  ddh_energy e = {0};
  if (outputs) {
    if (f->state == ST_INSTANTIATED) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "getFloat64: outputs exist from initialization mode on");
      return FMU_ERROR;
    }
    if (ddh_outputs(f->m, f->d, f->y) || ddh_energy_get(f->m, f->d, &e)) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "getFloat64: the outputs cannot be evaluated at %g s",
              f->t);
      return FMU_ERROR;
    }
  }
  for (size_t i = 0; i < n; i++) {
    const ddh_var *x = &f->vars[vr[i]];
    switch (x->kind) {
    case DDH_VAR_TIME:
      v[i] = f->t;
      break;
    case DDH_VAR_INPUT:
      v[i] = f->pset[vr[i]] ? f->pval[vr[i]] : x->start;
      break;
    case DDH_VAR_OUTPUT:
      v[i] = f->y[x->index];
      break;
    case DDH_VAR_ENERGY:
      v[i] = ddh_var_energy(&e, x->index);
      break;
    default:
      v[i] = f->pset[vr[i]] ? f->pval[vr[i]] : x->start;
      break;
    }
  }
  return FMU_OK;
}

int fmu_set_real(fmu *f, const unsigned *vr, size_t n, const double *v) {
  if (!fmu_in(f, (1u << ST_INSTANTIATED) | (1u << ST_INIT) | (1u << ST_STEP), "setFloat64") ||
      !vr_ok(f, vr, n, v, "setFloat64")) {
    return FMU_ERROR;
  }
  /* check all first: a rejected call changes nothing */
  for (size_t i = 0; i < n; i++) {
    const ddh_var *x = &f->vars[vr[i]];
    if (x->kind != DDH_VAR_PARAM && x->kind != DDH_VAR_INPUT) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "setFloat64: %s is not settable (an output or time)",
              x->name);
      return FMU_ERROR;
    }
    if (x->kind == DDH_VAR_PARAM && x->calculated) {
      fmu_log(f, FMU_ERROR, CAT_ERROR,
              "setFloat64: %s is calculated from other parameters (a calculatedParameter); set "
              "those",
              x->name);
      return FMU_ERROR;
    }
    if (x->kind == DDH_VAR_PARAM && f->state == ST_STEP) {
      fmu_log(f, FMU_ERROR, CAT_ERROR,
              "setFloat64: parameter %s is fixed: set it before initialization ends", x->name);
      return FMU_ERROR;
    }
    bool bad = !isfinite(v[i]) || v[i] < x->lo || v[i] > x->hi ||
               (x->lo_open && v[i] == x->lo) || (x->hi_open && v[i] == x->hi);
    if (bad) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "setFloat64: %s = %g %s is out of range %s%g, %g%s (%s)",
              x->name, v[i], x->unit, x->lo_open ? "(" : "[", x->lo, x->hi,
              x->hi_open ? ")" : "]", x->doc);
      return FMU_ERROR;
    }
  }
  for (size_t i = 0; i < n; i++) {
    const ddh_var *x = &f->vars[vr[i]];
    f->pval[vr[i]] = v[i];
    f->pset[vr[i]] = x->kind == DDH_VAR_PARAM && f->state == ST_INIT ? 2 : 1;
    if (x->kind == DDH_VAR_INPUT && f->state != ST_INSTANTIATED &&
        ddh_set_input(f->m, f->d, x->key, v[i])) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "setFloat64: input %s refused %g", x->name, v[i]);
      return FMU_ERROR;
    }
  }
  return FMU_OK;
}

/* ---------- FMU states ---------- */
static void state_delete(fmu_state *s) {
  if (s) {
    s->magic = 0;
    free(s->snap);
    free(s->pval);
    free(s->pset);
    free(s);
  }
}

/* a state of `size` snapshot bytes for f's variables; NULL (logged) if out of memory */
static fmu_state *state_new(fmu *f, size_t size, const char *function) {
  fmu_state *s = calloc(1, sizeof *s);
  if (s) {
    s->snap = malloc(size);
    s->pval = calloc((size_t)f->nvars + 1, sizeof *s->pval);
    s->pset = calloc((size_t)f->nvars + 1, 1);
  }
  if (!s || !s->snap || !s->pval || !s->pset) {
    state_delete(s);
    fmu_log(f, FMU_ERROR, CAT_ERROR, "%s: out of memory", function);
    return NULL;
  }
  s->magic = STATE_MAGIC;
  s->size = size;
  return s;
}
int fmu_get_state(fmu *f, fmu_state **out) {
  /* every mode but error: right after instantiation the state is the values set so far */
  if (!fmu_in(f, (1u << ST_INSTANTIATED) | (1u << ST_INIT) | (1u << ST_STEP) | (1u << ST_TERMINATED),
              "getFMUState")) {
    return FMU_ERROR;
  }
  if (!out) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "getFMUState: null state pointer");
    return FMU_ERROR;
  }
  fmu_state *s = *out;
  size_t size = ddh_state_size(f->m);
  if (s && (s->magic != STATE_MAGIC || s->size != size)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "getFMUState: the state to overwrite is not one of this FMU");
    return FMU_ERROR;
  }
  if (!s && !(s = state_new(f, size, "getFMUState"))) {
    return FMU_ERROR;
  }
  ddh_state_save(f->m, f->d, s->snap, size);
  memcpy(s->pval, f->pval, (size_t)f->nvars * sizeof *f->pval);
  memcpy(s->pset, f->pset, (size_t)f->nvars);
  s->t = f->t;
  s->state = f->state;
  s->t0 = f->t0;
  s->t_stop = f->t_stop;
  s->stop_defined = f->stop_defined;
  *out = s;
  return FMU_OK;
}

int fmu_set_state(fmu *f, const fmu_state *s) {
  if (!fmu_in(f, (1u << ST_INSTANTIATED) | (1u << ST_INIT) | (1u << ST_STEP) | (1u << ST_TERMINATED),
              "setFMUState")) {
    return FMU_ERROR;
  }
  if (!s || s->magic != STATE_MAGIC || s->size != ddh_state_size(f->m)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "setFMUState: not a state of this FMU");
    return FMU_ERROR;
  }
  ddh_error err = {0};
  if (s->state != ST_INSTANTIATED && ddh_state_check(f->m, s->snap, s->size, &err)) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "setFMUState: %s", err.msg);
    return FMU_ERROR;
  }
  /* the state is the whole state: the parameters it was taken with too. An instance whose
   * parameters were set otherwise is compiled again with the state's. */
  bool rebuild = false;
  for (int i = 0; i < f->nvars; i++) {
    if (f->vars[i].kind == DDH_VAR_PARAM && ((s->pset[i] != 0) != (f->pset[i] != 0) ||
                                             (s->pset[i] && s->pval[i] != f->pval[i]))) {
      rebuild = true;
    }
  }
  double *pval = malloc(((size_t)f->nvars + 1) * sizeof *pval);
  unsigned char *pset = malloc((size_t)f->nvars + 1);
  if (!pval || !pset) {
    free(pval);
    free(pset);
    fmu_log(f, FMU_ERROR, CAT_ERROR, "setFMUState: out of memory");
    return FMU_ERROR;
  }
  memcpy(pval, f->pval, (size_t)f->nvars * sizeof *pval); /* to go back to on failure */
  memcpy(pset, f->pset, (size_t)f->nvars);
  memcpy(f->pval, s->pval, (size_t)f->nvars * sizeof *f->pval);
  memcpy(f->pset, s->pset, (size_t)f->nvars);
  int rc = FMU_OK;
  if (rebuild && build(f) != FMU_OK) {
    rc = FMU_ERROR;
  }
  if (!rc && s->state != ST_INSTANTIATED) {
    /* the run's settings (its end) come from the experiment; a fresh or rebuilt instance
     * starts one, then takes the saved state */
    bool restart = rebuild || f->state == ST_INSTANTIATED || f->t0 != s->t0 ||
                   (f->stop_defined != 0) != (s->stop_defined != 0) || f->t_stop != s->t_stop;
    f->t0 = s->t0;
    f->t_stop = s->t_stop;
    f->stop_defined = s->stop_defined != 0;
    if (restart && reset_sim(f) != FMU_OK) {
      rc = FMU_ERROR;
    }
    if (!rc && ddh_state_restore(f->m, f->d, s->snap, s->size, &err)) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "setFMUState: %s", err.msg);
      rc = FMU_ERROR;
    }
  }
  if (rc) {
    memcpy(f->pval, pval, (size_t)f->nvars * sizeof *pval);
    memcpy(f->pset, pset, (size_t)f->nvars);
    if (rebuild && build(f) != FMU_OK) {
      f->state = ST_ERROR;
    }
  } else {
    f->t = s->t;
    f->state = s->state;
  }
  free(pval);
  free(pset);
  return rc;
}

int fmu_free_state(fmu *f, fmu_state **s) {
  if (!fmu_valid(f)) {
    return FMU_ERROR;
  }
  if (!s) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "freeFMUState: null pointer");
    return FMU_ERROR;
  }
  if (*s) {
    if ((*s)->magic != STATE_MAGIC) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "freeFMUState: not a state of this FMU");
      return FMU_ERROR;
    }
    state_delete(*s);
    *s = NULL;
  }
  return FMU_OK;
}

typedef struct ser_head {
  unsigned magic;
  unsigned nvars;
  size_t size;
  double t;
  int state;
  int stop_defined;
  double t0, t_stop;
  uint64_t check; /* FNV-1a of all the serialized bytes, this field read as zero */
} ser_head;

static uint64_t ser_check(const unsigned char *buf, size_t n) {
  ser_head hd;
  memcpy(&hd, buf, sizeof hd);
  hd.check = 0;
  uint64_t h = 1469598103934665603ull;
  const unsigned char *p = (const unsigned char *)&hd;
  for (size_t i = 0; i < n; i++) {
    h = (h ^ (i < sizeof hd ? p[i] : buf[i])) * 1099511628211ull;
  }
  return h;
}

int fmu_state_bytes(fmu *f, const fmu_state *s, size_t *n) {
  if (!fmu_valid(f) || !s || s->magic != STATE_MAGIC || !n) {
    if (fmu_valid(f)) {
      fmu_log(f, FMU_ERROR, CAT_ERROR, "serializedFMUStateSize: not a state of this FMU");
    }
    return FMU_ERROR;
  }
  *n = sizeof(ser_head) + s->size + (size_t)f->nvars * (sizeof(double) + 1);
  return FMU_OK;
}

int fmu_serialize(fmu *f, const fmu_state *s, unsigned char *buf, size_t n) {
  size_t need = 0;
  if (fmu_state_bytes(f, s, &need)) {
    return FMU_ERROR;
  }
  if (!buf || n < need) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "serializeFMUState: %zu bytes given, it needs %zu", n, need);
    return FMU_ERROR;
  }
  ser_head h;
  memset(&h, 0, sizeof h);
  h.magic = STATE_MAGIC;
  h.nvars = (unsigned)f->nvars;
  h.size = s->size;
  h.t = s->t;
  h.state = s->state;
  h.t0 = s->t0;
  h.t_stop = s->t_stop;
  h.stop_defined = s->stop_defined;
  unsigned char *p = buf + sizeof h;
  memcpy(p, s->snap, s->size);
  p += s->size;
  memcpy(p, s->pval, (size_t)f->nvars * sizeof(double));
  p += (size_t)f->nvars * sizeof(double);
  memcpy(p, s->pset, (size_t)f->nvars);
  memcpy(buf, &h, sizeof h);
  h.check = ser_check(buf, need);
  memcpy(buf, &h, sizeof h);
  return FMU_OK;
}

int fmu_deserialize(fmu *f, const unsigned char *buf, size_t n, fmu_state **out) {
  if (!fmu_valid(f)) {
    return FMU_ERROR;
  }
  ser_head h;
  size_t size = ddh_state_size(f->m);
  size_t need = sizeof h + size + (size_t)f->nvars * (sizeof(double) + 1);
  if (!buf || !out || n != need) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "deserializeFMUState: %zu bytes, a state has %zu", n, need);
    return FMU_ERROR;
  }
  memcpy(&h, buf, sizeof h);
  if (h.magic != STATE_MAGIC || h.nvars != (unsigned)f->nvars || h.size != size ||
      h.state < ST_INSTANTIATED || h.state > ST_TERMINATED) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "deserializeFMUState: not a state of this FMU");
    return FMU_ERROR;
  }
  /* every field, before anything is taken: the simulation's state (checksum, counts,
   * indices, flags, numbers), the time, and the values the importer had set */
  ddh_error err = {0};
  const unsigned char *pv = buf + sizeof h + size, *ps = pv + (size_t)f->nvars * sizeof(double);
  bool ok = h.check == ser_check(buf, need) && isfinite(h.t) &&
            fabs(h.t0) <= FMU_TIME_MAX && (h.stop_defined == 0 || h.stop_defined == 1) &&
            (!h.stop_defined || (h.t_stop > h.t0 && h.t_stop - h.t0 <= FMU_TIME_MAX)) &&
            (h.state == ST_INSTANTIATED ||
             ddh_state_check(f->m, buf + sizeof h, size, &err) == DDH_OK);
  for (int i = 0; ok && i < f->nvars; i++) {
    double v;
    memcpy(&v, pv + (size_t)i * sizeof v, sizeof v);
    ok = ps[i] <= 2 && !isinf(v); /* 2: set during initialization mode */
  }
  if (!ok) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "deserializeFMUState: the state is corrupted or out of range%s%s",
            err.msg[0] ? ": " : "", err.msg);
    return FMU_ERROR;
  }
  fmu_state *s = state_new(f, size, "deserializeFMUState");
  if (!s) {
    return FMU_ERROR;
  }
  const unsigned char *p = buf + sizeof h;
  memcpy(s->snap, p, size);
  p += size;
  memcpy(s->pval, p, (size_t)f->nvars * sizeof(double));
  p += (size_t)f->nvars * sizeof(double);
  memcpy(s->pset, p, (size_t)f->nvars);
  s->t = h.t;
  s->state = h.state;
  s->t0 = h.t0;
  s->t_stop = h.t_stop;
  s->stop_defined = h.stop_defined;
  if (*out) {
    fmu_free_state(f, out);
  }
  *out = s;
  return FMU_OK;
}
