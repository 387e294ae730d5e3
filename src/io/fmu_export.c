/* fmu_export.c - `ddh fmu`: modelDescription.xml from the compiled model and the variable
 * list of src/model/vars.c (the list the FMU binary serves), units declared with their SI
 * base exponents, and the zip (libzip) with the prebuilt binary and the model in its flat
 * SI form (resources/model.ddh) plus the export settings (resources/ddh-fmu.txt). */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <zip.h>

#ifndef DDH_FMU_BINARY
#define DDH_FMU_BINARY ""
#endif

/* ---------- units as SI base exponents ---------- */
enum { B_KG, B_M, B_S, B_A, B_K, B_MOL, B_CD, B_RAD, B_N };
static const char *const base_names[B_N] = {"kg", "m", "s", "A", "K", "mol", "cd", "rad"};
typedef struct derived {
  const char *name;
  int e[B_N];
} derived;
static const derived units_tab[] = {
    {"kg", {1, 0, 0, 0, 0, 0, 0, 0}},  {"m", {0, 1, 0, 0, 0, 0, 0, 0}},
    {"s", {0, 0, 1, 0, 0, 0, 0, 0}},   {"A", {0, 0, 0, 1, 0, 0, 0, 0}},
    {"K", {0, 0, 0, 0, 1, 0, 0, 0}},   {"mol", {0, 0, 0, 0, 0, 1, 0, 0}},
    {"cd", {0, 0, 0, 0, 0, 0, 1, 0}},  {"rad", {0, 0, 0, 0, 0, 0, 0, 1}},
    {"N", {1, 1, -2, 0, 0, 0, 0, 0}},  {"Pa", {1, -1, -2, 0, 0, 0, 0, 0}},
    {"J", {1, 2, -2, 0, 0, 0, 0, 0}},  {"W", {1, 2, -3, 0, 0, 0, 0, 0}},
    {"V", {1, 2, -3, -1, 0, 0, 0, 0}}, {"ohm", {1, 2, -3, -2, 0, 0, 0, 0}},
    {"H", {1, 2, -2, -2, 0, 0, 0, 0}}, {"Hz", {0, 0, -1, 0, 0, 0, 0, 0}},
    {"F", {-1, -2, 4, 2, 0, 0, 0, 0}}, {"C", {0, 0, 1, 1, 0, 0, 0, 0}},
    {"1", {0, 0, 0, 0, 0, 0, 0, 0}},
};

/* "m3/s/Pa", "m3/(s.Pa)" -> exponents; false if a token is unknown */
static bool exponents(const char *u, int e[B_N]) {
  memset(e, 0, B_N * sizeof *e);
  const char *p = u;
  int sign = 1;
  bool group = false; /* inside "/( ... )": every factor divides */
  while (*p) {
    if (*p == '(') {
      group = sign < 0;
      p++;
    }
    char tok[16];
    size_t n = 0;
    while (*p && *p != '.' && *p != '/' && *p != ')' && n + 1 < sizeof tok) {
      tok[n++] = *p++;
    }
    if (*p == ')') {
      p++;
    }
    tok[n] = 0;
    size_t k = n;
    while (k > 0 && tok[k - 1] >= '0' && tok[k - 1] <= '9') {
      k--;
    }
    int power = k < n ? atoi(tok + k) : 1;
    if (k == 0 && strcmp(tok, "1") == 0) {
      power = 0; /* "1/s": a dimensionless numerator */
      k = 1;
    }
    tok[k] = 0;
    const derived *d = NULL;
    for (size_t i = 0; i < sizeof units_tab / sizeof units_tab[0]; i++) {
      if (strcmp(units_tab[i].name, tok) == 0) {
        d = &units_tab[i];
      }
    }
    if (!d) {
      return false;
    }
    for (int b = 0; b < B_N; b++) {
      e[b] += sign * power * d->e[b];
    }
    bool closed = p > u && p[-1] == ')';
    if (closed) {
      group = false;
    }
    if (*p == '/') {
      sign = -1;
      p++;
    } else if (*p == '.') {
      sign = group ? -1 : 1;
      p++;
    } else if (*p) {
      return false;
    }
  }
  return true;
}

static bool declared(const char *u) { return u[0] && strcmp(u, "1") != 0; }

/* attribute text: markup escaped, tab and line breaks as character references (an
 * attribute would fold them into spaces), and the C0 controls XML 1.0 cannot carry at all
 * as U+FFFD, so that the file stays well-formed whatever a model's name holds */
static void xml_text(FILE *f, const char *s) {
  for (; s && *s; s++) {
    unsigned char c = (unsigned char)*s;
    switch (c) {
    case '&': fputs("&amp;", f); break;
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '"': fputs("&quot;", f); break;
    case '\t': fputs("&#9;", f); break;
    case '\n': fputs("&#10;", f); break;
    case '\r': fputs("&#13;", f); break;
    default:
      if (c < 0x20) {
        fputs("\xEF\xBF\xBD", f);
      } else {
        fputc(c, f);
      }
    }
  }
}

/* the component a variable belongs to (its name's prefix), or -1 (a node, the time) */
static int owner_of(const ddh_model *m, const char *name) {
  const char *dot = strchr(name, '.');
  for (int i = 0; dot && i < m->ncomps; i++) {
    if (strlen(m->comp[i].name) == (size_t)(dot - name) &&
        strncmp(m->comp[i].name, name, (size_t)(dot - name)) == 0) {
      return i;
    }
  }
  return -1;
}

/* Does output variable o depend directly on input variable i (within one evaluation, not
 * through a state)? A component's outputs come from the states and its own work values,
 * which only its own inputs set (a motor's speed reference; test_fmu probes every input of
 * the shipped models at a moving state and finds no other path). The energies are
 * integrals, but the stored energy counts the moving mass as it is now, and a mass step's
 * kinetic energy is booked across the boundary at once: they (and the residual) depend on
 * a mass input. Node pressures and the drives' values (sampled) depend on no input
 * directly; a drive's set-points act at its next sample. */
static bool feeds_through(const ddh_model *m, const ddh_var *o, const ddh_var *i) {
  if (i->kind != DDH_VAR_INPUT) {
    return false;
  }
  if (o->kind == DDH_VAR_ENERGY) {
    size_t kl = strlen(i->key);
    return kl > 5 && strcmp(i->key + kl - 5, ".mass") == 0 &&
           (strcmp(o->name, "energy.stored_change") == 0 || strcmp(o->name, "energy.residual") == 0 ||
            strcmp(o->name, "energy.boundary") == 0);
  }
  if (o->kind != DDH_VAR_OUTPUT) {
    return false;
  }
  int co = owner_of(m, o->name), ci = owner_of(m, i->name);
  return co >= 0 && ci >= 0 && !i->sampled && co == ci;
}

static void dependencies(FILE *f, const ddh_model *m, const ddh_var *v, int n, int o, int base) {
  fputs(" dependencies=\"", f);
  bool first = true;
  for (int i = 0; i < n; i++) {
    if (feeds_through(m, &v[o], &v[i])) {
      fprintf(f, "%s%d", first ? "" : " ", i + base);
      first = false;
    }
  }
  fputc('"', f);
}

static void num(FILE *f, double v) {
  char b[48];
  ddh_format_number(b, sizeof b, v, 17);
  fputs(b, f);
}

static void attr_num(FILE *f, const char *name, double v) {
  if (isfinite(v)) {
    fprintf(f, " %s=\"", name);
    num(f, v);
    fputc('"', f);
  }
}

static const char *causality(int kind) {
  switch (kind) {
  case DDH_VAR_TIME: return "independent";
  case DDH_VAR_INPUT: return "input";
  case DDH_VAR_PARAM: return "parameter";
  default: return "output";
  }
}

ddh_status ddh_fmu_model_description(const ddh_model *m, const char *identifier,
                                     const char *token, const ddh_fmu_opts *o, FILE *f,
                                     ddh_error *err) {
  int fmi = o && o->fmi == 2 ? 2 : 3;
  bool ctrl = o && o->with_controller;
  ddh_var *v = NULL;
  int n = ddh_vars_build(m, ctrl, &v);
  if (n < 0) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  /* the units, each once */
  const char **units = calloc((size_t)n + 1, sizeof *units);
  int nu = 0;
  if (!units) {
    free(v);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; i < n; i++) {
    int e[B_N];
    if (!declared(v[i].unit)) {
      continue;
    }
    if (!exponents(v[i].unit, e)) {
      ddh_status st = ddh_fail(err, DDH_ERR_UNIT, "%s: unit \"%s\" has no SI base form here",
                               v[i].name, v[i].unit);
      free(units);
      free(v);
      return st;
    }
    bool seen = false;
    for (int k = 0; k < nu && !seen; k++) {
      seen = strcmp(units[k], v[i].unit) == 0;
    }
    if (!seen) {
      units[nu++] = v[i].unit;
    }
  }
  char when[32];
  time_t now = time(NULL);
  struct tm tmv;
  gmtime_r(&now, &tmv);
  strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tmv);
  fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription", f);
  fprintf(f, " fmiVersion=\"%s\" modelName=\"", fmi == 3 ? "3.0" : "2.0");
  xml_text(f, m->name[0] ? m->name : identifier);
  fprintf(f, "\" %s=\"%s\" description=\"", fmi == 3 ? "instantiationToken" : "guid", token);
  xml_text(f, m->description);
  fprintf(f, "\" generationTool=\"ddh %s\" generationDateAndTime=\"%s\" "
             "variableNamingConvention=\"flat\"%s>\n",
          DDH_VERSION_STRING, when, fmi == 2 ? " numberOfEventIndicators=\"0\"" : "");
  fprintf(f, "  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"true\""
             " canBeInstantiatedOnlyOncePerProcess=\"false\"",
          identifier);
  if (fmi == 3) {
    fputs(" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" hasEventMode=\"false\""
          " providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\""
          " needsExecutionTool=\"false\"/>\n", f);
  } else {
    fputs(" canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\""
          " canInterpolateInputs=\"false\" canRunAsynchronuously=\"false\""
          " needsExecutionTool=\"false\" canNotUseMemoryManagementFunctions=\"true\"/>\n", f);
  }
  fputs("  <UnitDefinitions>\n", f);
  for (int k = 0; k < nu; k++) {
    int e[B_N];
    exponents(units[k], e);
    fputs("    <Unit name=\"", f);
    xml_text(f, units[k]);
    fputs("\"><BaseUnit", f);
    for (int b = 0; b < B_N; b++) {
      if (e[b]) {
        fprintf(f, " %s=\"%d\"", base_names[b], e[b]);
      }
    }
    fputs("/></Unit>\n", f);
  }
  fputs("  </UnitDefinitions>\n  <LogCategories>\n", f);
  static const char *const cats[][2] = {
      {"logStatusError", "errors: calls out of order, bad values, failed steps"},
      {"logStatusWarning", "warnings"},
      {"logCalls", "every FMI call (when logging is on)"},
      {"logEvents", "model events: a fault latched by the drive's controller"}};
  for (int k = 0; k < 4; k++) {
    fprintf(f, "    <Category name=\"%s\" description=\"%s\"/>\n", cats[k][0], cats[k][1]);
  }
  fputs("  </LogCategories>\n  <DefaultExperiment startTime=\"0\"", f);
  attr_num(f, "stopTime", m->scen.duration);
  fputs(" stepSize=\"0.001\"/>\n  <ModelVariables>\n", f);
  for (int i = 0; i < n; i++) {
    const ddh_var *x = &v[i];
    bool out = x->kind == DDH_VAR_OUTPUT || x->kind == DDH_VAR_ENERGY;
    bool calc = x->kind == DDH_VAR_PARAM && x->calculated;
    bool valued = (x->kind == DDH_VAR_PARAM && !calc) || x->kind == DDH_VAR_INPUT;
    /* FMI 3: <Float64 name .../>; FMI 2: <ScalarVariable name ...><Real .../></ScalarVariable> */
    fputs(fmi == 3 ? "    <Float64 name=\"" : "    <ScalarVariable name=\"", f);
    xml_text(f, x->name);
    fprintf(f, "\" valueReference=\"%d\" causality=\"%s\" variability=\"%s\"", i,
            calc ? "calculatedParameter" : causality(x->kind),
            x->kind == DDH_VAR_PARAM ? "fixed" : "continuous");
    if (out || calc) {
      fputs(" initial=\"calculated\"", f);
    } else if (fmi == 2 && x->kind == DDH_VAR_PARAM) {
      fputs(" initial=\"exact\"", f);
    }
    fputs(" description=\"", f);
    xml_text(f, x->doc);
    fputs(fmi == 3 ? "\"" : "\"><Real", f);
    if (declared(x->unit)) {
      fputs(" unit=\"", f);
      xml_text(f, x->unit);
      fputc('"', f);
    }
    if (valued) {
      /* FMI bounds are inclusive: an open one is declared as the nearest value inside it,
       * which the FMU accepts (payload.mass > 0: min 4.9e-324; air_fraction < 0.5: max
       * 0.49999999999999994) */
      attr_num(f, "start", x->start);
      attr_num(f, "min", x->lo_open ? nextafter(x->lo, INFINITY) : x->lo);
      attr_num(f, "max", x->hi_open ? nextafter(x->hi, -INFINITY) : x->hi);
    }
    fputs(fmi == 3 ? "/>\n" : "/></ScalarVariable>\n", f);
  }
  fputs("  </ModelVariables>\n  <ModelStructure>\n", f);
  if (fmi == 3) {
    for (int i = 0; i < n; i++) {
      if (v[i].kind == DDH_VAR_OUTPUT || v[i].kind == DDH_VAR_ENERGY) {
        fprintf(f, "    <Output valueReference=\"%d\"", i);
        dependencies(f, m, v, n, i, 0);
        fputs("/>\n", f);
      }
    }
    for (int i = 0; i < n; i++) {
      if (v[i].kind == DDH_VAR_OUTPUT || v[i].kind == DDH_VAR_ENERGY) {
        fprintf(f, "    <InitialUnknown valueReference=\"%d\"/>\n", i);
      }
    }
  } else {
    fputs("    <Outputs>\n", f);
    for (int i = 0; i < n; i++) {
      if (v[i].kind == DDH_VAR_OUTPUT || v[i].kind == DDH_VAR_ENERGY) {
        fprintf(f, "      <Unknown index=\"%d\"", i + 1);
        dependencies(f, m, v, n, i, 1);
        fputs("/>\n", f);
      }
    }
    fputs("    </Outputs>\n    <InitialUnknowns>\n", f);
    for (int i = 0; i < n; i++) {
      if (v[i].kind == DDH_VAR_OUTPUT || v[i].kind == DDH_VAR_ENERGY) {
        fprintf(f, "      <Unknown index=\"%d\"/>\n", i + 1);
      }
    }
    fputs("    </InitialUnknowns>\n", f);
  }
  fputs("  </ModelStructure>\n</fmiModelDescription>\n", f);
  free(units);
  free(v);
  return ferror(f) ? ddh_fail(err, DDH_ERR_IO, "write error") : DDH_OK;
}

ddh_status ddh_fmu_variables_markdown(const ddh_model *m, bool with_ctrl, FILE *f) {
  with_ctrl = with_ctrl || m->has_ctrl; /* such a model is exported with its controller */
  ddh_var *v = NULL;
  int n = ddh_vars_build(m, with_ctrl, &v);
  if (n < 0) {
    return DDH_ERR_NOMEM;
  }
  fputs("| vr | name | causality | unit | start | meaning |\n|---|---|---|---|---|---|\n", f);
  for (int i = 0; i < n; i++) {
    char st[48] = "";
    if (v[i].kind == DDH_VAR_PARAM || v[i].kind == DDH_VAR_INPUT) {
      ddh_format_number(st, sizeof st, v[i].start, 6);
    }
    fprintf(f, "| %d | `%s` | %s | %s | %s | %s |\n", i, v[i].name, v[i].kind == DDH_VAR_PARAM && v[i].calculated ? "calculatedParameter" : causality(v[i].kind),
            declared(v[i].unit) ? v[i].unit : "-", st, v[i].doc);
  }
  free(v);
  return DDH_OK;
}

/* ---------- the package ---------- */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* the finished in-memory archive into `out` */
static ddh_status write_archive(zip_source_t *zs, const char *out, ddh_error *err) {
  ddh_outfile *of = NULL;
  ddh_status st = ddh_outfile_open(out, &of, err);
  if (st) {
    return st;
  }
  if (zip_source_open(zs) < 0) {
    ddh_outfile_abort(of);
    return ddh_fail(err, DDH_ERR_IO, "%s: cannot read the archive back", out);
  }
  FILE *f = ddh_outfile_stream(of);
  char buf[65536];
  zip_int64_t n;
  bool bad = false;
  while ((n = zip_source_read(zs, buf, sizeof buf)) > 0) {
    bad = fwrite(buf, 1, (size_t)n, f) != (size_t)n || bad;
  }
  bad = n < 0 || bad;
  zip_source_close(zs);
  if (bad) {
    st = ddh_fail(err, DDH_ERR_IO, "%s: writing the FMU failed", out);
    ddh_outfile_abort(of);
    return st;
  }
  return ddh_outfile_commit(of, err);
}

static ddh_status add_buffer(zip_t *z, const char *name, const char *data, size_t n,
                             ddh_error *err) {
  zip_source_t *src = zip_source_buffer(z, data, n, 0);
  if (!src || zip_file_add(z, name, src, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
    if (src) {
      zip_source_free(src);
    }
    return ddh_fail(err, DDH_ERR_IO, "cannot add %s to the FMU: %s", name, zip_strerror(z));
  }
  return DDH_OK;
}

ddh_status ddh_fmu_export(const char *path, const char *const *sets, int nsets,
                          const char *out, const ddh_fmu_opts *opts, ddh_error *err) {
  ddh_fmu_opts o = opts ? *opts : (ddh_fmu_opts){0};
  o.fmi = o.fmi == 0 ? 3 : o.fmi;
  if (o.fmi != 2 && o.fmi != 3) {
    return ddh_fail(err, DDH_ERR_ARG, "--fmi %d: FMI version 3 or 2", o.fmi);
  }
  const char *bin = o.binary && o.binary[0] ? o.binary : DDH_FMU_BINARY;
  if (!bin[0] || access(bin, R_OK) != 0) {
    return ddh_fail(err, DDH_ERR_IO, "the FMU binary \"%s\" is not readable (build ddh first): %s",
                    bin, strerror(errno));
  }
  if (!out || strlen(out) < 5 || strcmp(out + strlen(out) - 4, ".fmu") != 0) {
    return ddh_fail(err, DDH_ERR_ARG, "-o %s: the output must be NAME.fmu", out ? out : "");
  }
  /* the model identifier: the base name as a C name */
  const char *base = strrchr(out, '/');
  base = base ? base + 1 : out;
  char ident[128];
  size_t k = 0;
  if (base[0] >= '0' && base[0] <= '9') {
    ident[k++] = '_';
  }
  for (const char *p = base; *p && p < out + strlen(out) - 4 && k + 1 < sizeof ident; p++) {
    char c = *p;
    bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    ident[k++] = ok ? c : '_';
  }
  ident[k] = 0;
  if (!ident[0]) {
    return ddh_fail(err, DDH_ERR_ARG, "-o %s: no name before .fmu", out);
  }
  /* the model: spec with overrides, compiled to check it, written flat in SI */
  ddh_spec *s = NULL;
  ddh_model *m = NULL;
  ddh_status st = ddh_spec_load(path, &s, err);
  for (int i = 0; !st && i < nsets; i++) {
    st = ddh_spec_set(s, sets[i], err);
  }
  if (!st) {
    st = ddh_model_compile(s, &m, err);
  }
  if (!st && o.with_controller && !m->has_ctrl) {
    st = ddh_fail(err, DDH_ERR_ARG,
                  "--with-controller: %s does not run the drive's controller (its scenario gives "
                  "no position, velocity or homing commands; see docs/controller.md)",
                  path);
  }
  if (!st && !o.with_controller && m->has_ctrl) {
    st = ddh_fail(err, DDH_ERR_ARG,
                  "%s runs the drive's controller: export it with --with-controller", path);
  }
  FILE *mf = NULL, *xf = NULL;
  size_t mlen = 0, xlen = 0;
  char *mtext = NULL, *xtext = NULL;
  if (!st) {
    mf = open_memstream(&mtext, &mlen); /* mtext is valid after fclose */
    if (!mf) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    } else {
      st = ddh_spec_write_flat(s, mf, err);
      fclose(mf);
      mf = NULL;
    }
  }
  char token[64] = "";
  char conf[256] = "";
  if (!st) {
    uint64_t h1 = fnv1a(1469598103934665603ull, mtext, mlen);
    uint64_t h2 = fnv1a(h1 ^ 0x9E3779B97F4A7C15ull, &o.fmi, sizeof o.fmi);
    h2 = fnv1a(h2, ident, strlen(ident));
    h2 = fnv1a(h2, &o.with_controller, sizeof o.with_controller);
    snprintf(token, sizeof token, "{%08x-%04x-%04x-%04x-%012llx}", (unsigned)(h1 >> 32),
             (unsigned)(h1 >> 16) & 0xffffu, (unsigned)h1 & 0xffffu,
             (unsigned)(h2 >> 48) & 0xffffu, (unsigned long long)(h2 & 0xffffffffffffull));
    snprintf(conf, sizeof conf, "# ddh FMU settings\ntoken %s\ncontroller %d\nfmi %d\n", token,
             o.with_controller ? 1 : 0, o.fmi);
    xf = open_memstream(&xtext, &xlen);
    if (!xf) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    } else {
      st = ddh_fmu_model_description(m, ident, token, &o, xf, err);
      fclose(xf);
    }
  }
  /* the archive is built in memory and then written through an outfile, so that nothing
   * under `out` changes before the whole FMU is there */
  zip_t *z = NULL;
  zip_source_t *zs = NULL;
  if (!st) {
    zip_error_t ze;
    zip_error_init(&ze);
    zs = zip_source_buffer_create(NULL, 0, 0, &ze);
    z = zs ? zip_open_from_source(zs, ZIP_TRUNCATE, &ze) : NULL;
    if (!z) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "%s: cannot start the archive: %s", out,
                    zip_error_strerror(&ze));
      if (zs) {
        zip_source_free(zs);
        zs = NULL;
      }
    } else {
      zip_source_keep(zs);
    }
    zip_error_fini(&ze);
  }
  char soname[300];
  snprintf(soname, sizeof soname, "binaries/%s/%s.so", o.fmi == 3 ? "x86_64-linux" : "linux64",
           ident);
  if (!st) {
    st = add_buffer(z, "modelDescription.xml", xtext, xlen, err);
  }
  if (!st) {
    st = add_buffer(z, "resources/model.ddh", mtext, mlen, err);
  }
  if (!st) {
    st = add_buffer(z, "resources/ddh-fmu.txt", conf, strlen(conf), err);
  }
  if (!st) {
    zip_source_t *src = zip_source_file(z, bin, 0, -1);
    if (!src || zip_file_add(z, soname, src, ZIP_FL_OVERWRITE) < 0) {
      if (src) {
        zip_source_free(src);
      }
      st = ddh_fail(err, DDH_ERR_IO, "cannot add %s: %s", bin, zip_strerror(z));
    }
  }
  if (z) {
    if (st) {
      zip_discard(z);
    } else if (zip_close(z) < 0) {
      st = ddh_fail(err, DDH_ERR_IO, "cannot write %s: %s", out, zip_strerror(z));
      zip_discard(z);
    }
  }
  if (!st) {
    st = write_archive(zs, out, err);
  }
  if (zs) {
    zip_source_free(zs);
  }
  free(mtext);
  free(xtext);
  ddh_model_free(m);
  ddh_spec_free(s);
  return st;
}
