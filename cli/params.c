/* params.c - `ddh params [TYPE]`: the parameter tables the parser uses, printed. */
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh params [TYPE] [--markdown]\n\n"
    "Without TYPE: list the section and component types. With TYPE: its keys, with unit,\n"
    "default, allowed range and meaning (the tables the model parser checks against).\n"
    "--markdown prints the table in Markdown (used for docs/).\n";

static void fmt(char *buf, size_t n, double v) {
  if (isnan(v)) {
    snprintf(buf, n, "-");
  } else {
    snprintf(buf, n, "%.6g", v);
  }
}

static int print_type(int t, bool md) {
  printf(md ? "### %s\n\n%s\n\n" : "%s: %s\n\n", ddh_type_name(t), ddh_type_summary(t));
  if (md) {
    printf("| key | kind | unit | default | range | meaning |\n|---|---|---|---|---|---|\n");
  } else {
    printf("  %-26s %-6s %-10s %-10s %-24s %s\n", "key", "kind", "unit", "default", "range",
           "meaning");
  }
  int n = ddh_type_param_count(t);
  double *sdef = malloc(3 * (size_t)(n > 0 ? n : 1) * sizeof *sdef);
  double *slo = sdef ? sdef + n : NULL, *shi = sdef ? sdef + 2 * n : NULL;
  if (!sdef || ddh_type_params_shown(t, sdef, slo, shi, n)) {
    fprintf(stderr, "ddh params: %s\n", sdef ? "cannot load the unit database" : "out of memory");
    free(sdef);
    return 1;
  }
  for (int i = 0; i < n; i++) {
    ddh_param_info p;
    ddh_type_param(t, i, &p);
    char def[32], lo[32], hi[32], range[80];
    fmt(def, sizeof def, sdef[i]);
    fmt(lo, sizeof lo, slo[i]);
    fmt(hi, sizeof hi, shi[i]);
    if (strcmp(p.kind, "value") == 0 || strcmp(p.kind, "table") == 0) {
      snprintf(range, sizeof range, "%s%s, %s%s", p.min_open ? "(" : "[", lo, hi,
               p.max_open ? ")" : "]");
    } else {
      snprintf(range, sizeof range, "name");
    }
    const char *unit = p.unit[0] ? p.unit : (p.si_unit[0] ? p.si_unit : "-");
    if (strcmp(p.kind, "value") && strcmp(p.kind, "table")) {
      unit = "-";
    }
    const char *d = p.required ? "required" : def;
    char word[32];
    if (strcmp(p.kind, "choice") == 0) {
      /* the words are the list in p.unit; the default is the one at index def */
      const char *w = p.unit;
      for (int k = 0; k < (int)p.def && strchr(w, '|'); k++) {
        w = strchr(w, '|') + 1;
      }
      size_t len = strchr(w, '|') ? (size_t)(strchr(w, '|') - w) : strlen(w);
      snprintf(word, sizeof word, "%.*s", (int)len, w);
      d = word;
      snprintf(range, sizeof range, "%s", p.unit);
    }
    if (md) {
      printf("| `%s` | %s | %s | %s | %s | %s |\n", p.name, p.kind, unit, d, range, p.doc);
    } else {
      printf("  %-26s %-6s %-10s %-10s %-24s %s\n", p.name, p.kind, unit, d, range, p.doc);
    }
  }
  printf("\n");
  free(sdef);
  /* what it takes while it runs */
  int nin = ddh_type_input_count(t);
  if (nin > 0) {
    if (md) {
      printf("Inputs while it runs (`ddh_set_input(m, d, \"NAME.key\", value)`; the FMU's input "
             "`NAME.variable`):\n\n| key | FMU input | unit | meaning |\n|---|---|---|---|\n");
    } else {
      printf("  inputs while it runs (ddh_set_input NAME.key; FMU input NAME.variable):\n");
    }
  }
  for (int i = 0; i < nin; i++) {
    ddh_input_info in;
    ddh_type_input(t, i, &in);
    char var[96];
    if (in.variable) {
      snprintf(var, sizeof var, md ? "`%s` (%s)" : "%s (%s)", in.variable, in.when);
    } else {
      snprintf(var, sizeof var, "-");
    }
    const char *unit = in.si_unit[0] && strcmp(in.si_unit, "1") ? in.si_unit : "-";
    if (md) {
      printf("| `%s` | %s | %s | %s |\n", in.key, var, unit, in.doc);
    } else {
      printf("  %-26s %-26s %-10s %s\n", in.key, var, unit, in.doc);
    }
  }
  if (nin > 0) {
    printf("\n");
  }
  return 0;
}

int cmd_params(int argc, char **argv) {
  const char *type = NULL;
  bool md = false;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(help, stdout);
      return 0;
    } else if (strcmp(argv[i], "--markdown") == 0) {
      md = true;
    } else if (argv[i][0] == '-') {
      return cli_usage_error("params", "unknown option \"%s\"", argv[i]);
    } else {
      type = argv[i];
    }
  }
  if (type && strcmp(type, "all") != 0) {
    int t = ddh_type_index(type);
    if (t < 0) {
      fprintf(stderr, "ddh params: unknown type \"%s\"; 'ddh params' lists them\n", type);
      return 1;
    }
    return print_type(t, md);
  }
  if (type) {
    int rc = 0;
    for (int t = 0; ddh_type_name(t); t++) {
      rc |= print_type(t, md);
    }
    return rc;
  }
  printf("types (ddh params TYPE for the keys of one):\n");
  for (int t = 0; ddh_type_name(t); t++) {
    printf("  %-14s %s\n", ddh_type_name(t), ddh_type_summary(t));
  }
  printf("every component also takes heat: NODE, a thermal node its losses heat\n");
  return 0;
}
