/* plot.c - `ddh plot RUN.csv --panel COL[,COL...]... -o FIG.png`: columns of a run as stacked
 * panels over time, in any unit (line_b.p_MPa from line_b.p_Pa, motor.speed_rpm from
 * motor.speed_rad_s), optionally with measurements overlaid. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh plot RUN.csv --panel COL[,COL...] [--panel ...] -o FIG.png|svg|pdf [options]\n\n"
    "Draw columns of a run's CSV (ddh simulate --out) as panels stacked over time. A column\n"
    "may be asked for in another unit than the file's: line_b.p_MPa or line_b.p_bar from\n"
    "line_b.p_Pa, motor.speed_rpm from motor.speed_rad_s.\n\n"
    "options:\n"
    "  --panel COLS       one panel, comma-separated columns (repeatable)\n"
    "  -o, --out FIG      .png, .svg or .pdf\n"
    "  --measured FILE    overlay the same columns from a measured CSV (dashed)\n"
    "  --map KEY=COLUMN[:UNIT]  which measured column is KEY: time=t:ms, or a panel's column,\n"
    "                     line_b.p_MPa=pB:bar (repeatable; unmapped ones go by name)\n"
    "  --title TEXT       a title\n"
    "  --size WxH         pixels (default 900x220 per panel)\n";

#define MAXP 12
#define MAXC 64

/* the header's column names */
static int header(const char *path, char names[][128], int max) {
  FILE *f = fopen(path, "r");
  if (!f) {
    return -1;
  }
  enum { LINE = 1 << 16 };
  char *line = malloc(LINE);
  int n = 0;
  if (line && fgets(line, LINE, f)) {
    char *save = NULL;
    for (char *t = strtok_r(line, ",\r\n", &save); t && n < max; t = strtok_r(NULL, ",\r\n", &save)) {
      snprintf(names[n++], 128, "%s", t);
    }
  }
  free(line);
  fclose(f);
  return n;
}

/* "line_b.p_MPa" against the file's columns: the column to read, its unit and the unit
 * wanted (UDUNITS syntax). Returns 0 if found. */
static int resolve(const char *want, char names[][128], int n, char *col, char *from,
                   char *to) {
  for (int i = 0; i < n; i++) {
    if (strcmp(names[i], want) == 0) {
      snprintf(col, 128, "%.127s", want);
      from[0] = to[0] = 0;
      return 0;
    }
  }
  const char *us = strrchr(want, '_');
  if (!us) {
    return 1;
  }
  size_t base = (size_t)(us - want);
  for (int i = 0; i < n; i++) {
    /* a column with the same base and some unit suffix */
    if (strncmp(names[i], want, base) == 0 && names[i][base] == '_' &&
        !strchr(names[i] + base + 1, '.')) {
      snprintf(col, 128, "%.127s", names[i]);
      const char *su = names[i] + base + 1;
      snprintf(from, 64, "%.63s", strcmp(su, "Nm") == 0 ? "N.m" : su);
      snprintf(to, 64, "%.63s", strcmp(us + 1, "Nm") == 0 ? "N.m" : us + 1);
      for (char *p = from; *p; p++) {
        *p = *p == '_' ? '/' : *p;
      }
      for (char *p = to; *p; p++) {
        *p = *p == '_' ? '/' : *p;
      }
      double probe;
      if (ddh_convert(1.0, from, to, &probe) == DDH_OK) {
        return 0;
      }
    }
  }
  return 1;
}

/* --map KEY=COLUMN[:UNIT] of the measured file */
typedef struct colmap {
  char key[128], col[128], unit[64];
} colmap;

static const colmap *mapped(const colmap *map, int nmap, const char *key) {
  for (int i = 0; i < nmap; i++) {
    if (strcmp(map[i].key, key) == 0) {
      return &map[i];
    }
  }
  return NULL;
}

/* the unit a column name asks for, from its suffix: "line_b.p_MPa" -> MPa, "x_m_s" -> m/s */
static void suffix_unit(const char *want, char *to, size_t n) {
  const char *dot = strrchr(want, '.');
  const char *us = strchr(dot ? dot : want, '_');
  snprintf(to, n, "%s", !us ? "" : strcmp(us + 1, "Nm") == 0 ? "N.m" : us + 1);
  for (char *p = to; *p; p++) {
    *p = *p == '_' ? '/' : *p;
  }
}

/* read the time and the wanted columns of one file, in the wanted units; map (the
 * measured file's --map) names columns and their units */
static int load(const char *path, const char *const *want, int nw, double **cols, int *nrows,
                int optional, int *present, const colmap *map, int nmap) {
  char (*names)[128] = malloc(MAXC * 4 * sizeof *names);
  int n = names ? header(path, names, MAXC * 4) : -1;
  if (n <= 0) {
    fprintf(stderr, "ddh plot: %s: cannot read its header\n", path);
    free(names);
    return 1;
  }
  char colname[MAXC][128], from[MAXC][64], to[MAXC][64];
  const char *cn[MAXC + 1], *fu[MAXC + 1], *tu[MAXC + 1];
  int idx[MAXC], k = 1;
  cn[0] = "time_s";
  fu[0] = "";
  tu[0] = "";
  const colmap *mt = mapped(map, nmap, "time");
  if (mt) {
    cn[0] = mt->col;
    fu[0] = mt->unit;
    tu[0] = mt->unit[0] ? "s" : "";
  } else if (resolve("time_s", names, n, colname[0], from[0], to[0])) {
    fprintf(stderr, "ddh plot: %s has no time_s column (name another with --map time=COLUMN)\n",
            path);
    free(names);
    return 1;
  }
  for (int i = 0; i < nw; i++) {
    idx[i] = -1;
    const colmap *mc = mapped(map, nmap, want[i]);
    if (mc) {
      /* the column as mapped, converted from its unit into the one the panel asks for */
      cn[k] = mc->col;
      fu[k] = mc->unit;
      suffix_unit(want[i], to[k], sizeof to[k]);
      tu[k] = mc->unit[0] ? to[k] : "";
      idx[i] = k++;
      continue;
    }
    if (resolve(want[i], names, n, colname[k], from[k], to[k])) {
      if (optional) {
        continue;
      }
      fprintf(stderr, "ddh plot: %s: no column \"%s\" (nor one it can be converted from)\n", path,
              want[i]);
      free(names);
      return 1;
    }
    cn[k] = colname[k];
    fu[k] = from[k];
    tu[k] = to[k];
    idx[i] = k++;
  }
  free(names);
  double *raw[MAXC + 1] = {0};
  ddh_error err = {0};
  if (ddh_csv_read(path, k, cn, fu, tu, raw, nrows, &err)) {
    fprintf(stderr, "ddh plot: %s\n", err.msg);
    return 1;
  }
  cols[0] = raw[0];
  for (int i = 0; i < nw; i++) {
    cols[i + 1] = idx[i] >= 0 ? raw[idx[i]] : NULL;
    if (present) {
      present[i] = idx[i] >= 0;
    }
  }
  return 0;
}

int cmd_plot(int argc, char **argv) {
  const char *run = NULL, *out = NULL, *measured = NULL, *title = NULL;
  char panelbuf[MAXP][1024];
  static colmap map[MAXC];
  int nmap = 0;
  int np = 0, width = 900, height = 0;
  for (int i = 1; i < argc; i++) {
    const char *v;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(help, stdout);
      return 0;
    } else if ((v = cli_value(argc, argv, &i, "--panel"))) {
      if (np == MAXP) {
        return cli_usage_error("plot", "at most %d panels", MAXP);
      }
      snprintf(panelbuf[np++], sizeof panelbuf[0], "%s", v);
    } else if ((v = cli_value(argc, argv, &i, "--out")) || (v = cli_value(argc, argv, &i, "-o"))) {
      out = v;
    } else if ((v = cli_value(argc, argv, &i, "--measured"))) {
      measured = v;
    } else if ((v = cli_value(argc, argv, &i, "--map"))) {
      const char *eq = strchr(v, '=');
      if (nmap == MAXC || !eq || eq == v || !eq[1] || (size_t)(eq - v) >= sizeof map[0].key) {
        return cli_usage_error("plot", "--map %s: expected KEY=COLUMN[:UNIT]", v);
      }
      colmap *c = &map[nmap++];
      snprintf(c->key, sizeof c->key, "%.*s", (int)(eq - v), v);
      snprintf(c->col, sizeof c->col, "%s", eq + 1);
      char *colon = strrchr(c->col, ':');
      c->unit[0] = 0;
      if (colon) {
        *colon = 0;
        snprintf(c->unit, sizeof c->unit, "%s", colon + 1);
      }
    } else if ((v = cli_value(argc, argv, &i, "--title"))) {
      title = v;
    } else if ((v = cli_value(argc, argv, &i, "--size"))) {
      if (sscanf(v, "%dx%d", &width, &height) != 2 || width < 200 || height < 100) {
        return cli_usage_error("plot", "--size %s: expected WxH, at least 200x100", v);
      }
    } else if (argv[i][0] == '-') {
      return cli_usage_error("plot", "unknown or incomplete option \"%s\"", argv[i]);
    } else if (!run) {
      run = argv[i];
    } else {
      return cli_usage_error("plot", "one run CSV only");
    }
  }
  if (!run || !out || np == 0) {
    return cli_usage_error("plot", "needs RUN.csv, at least one --panel and -o FIG");
  }
  if (!ddh_plot_format(out)) {
    return cli_usage_error("plot", "-o %s: a figure is .png, .svg or .pdf", out);
  }
  if (cli_check_output("plot", out, run, measured)) {
    return 2;
  }
  /* the columns, panel by panel */
  const char *want[MAXC];
  int owner[MAXC], nw = 0;
  for (int p = 0; p < np; p++) {
    char *save = NULL;
    for (char *t = strtok_r(panelbuf[p], ",", &save); t && nw < MAXC; t = strtok_r(NULL, ",", &save)) {
      want[nw] = t;
      owner[nw] = p;
      nw++;
    }
  }
  double *sim[MAXC + 1] = {0}, *mes[MAXC + 1] = {0};
  int ns = 0, nm = 0, present[MAXC] = {0};
  for (int i = 0; i < nmap; i++) {
    if (strcmp(map[i].key, "time") == 0) {
      continue;
    }
    int used = 0;
    for (int j = 0; j < nw; j++) {
      used |= strcmp(want[j], map[i].key) == 0;
    }
    if (!used) {
      return cli_usage_error("plot", "--map %s: not a column of any --panel (nor time)",
                             map[i].key);
    }
  }
  if (nmap && !measured) {
    return cli_usage_error("plot", "--map names columns of the --measured file");
  }
  if (load(run, want, nw, sim, &ns, 0, NULL, NULL, 0)) {
    return 1;
  }
  if (measured && load(measured, want, nw, mes, &nm, 1, present, map, nmap)) {
    for (int i = 0; i <= nw; i++) {
      free(sim[i]);
    }
    return 1;
  }
  ddh_plot_panel panels[MAXP];
  memset(panels, 0, sizeof panels);
  char ylab[MAXP][128], mlab[MAXC][160];
  for (int i = 0; i < nw; i++) {
    ddh_plot_panel *pn = &panels[owner[i]];
    const char *u = strrchr(want[i], '_');
    if (pn->nlines == 0) {
      snprintf(ylab[owner[i]], sizeof ylab[0], "[%s]", u ? u + 1 : "-");
      pn->ylabel = ylab[owner[i]];
    }
    if (pn->nlines < DDH_PLOT_LINES) {
      pn->line[pn->nlines++] = (ddh_plot_line){sim[0], sim[i + 1], ns, want[i], 0};
    }
    if (measured && present[i] && pn->nlines < DDH_PLOT_LINES) {
      snprintf(mlab[i], sizeof mlab[0], "%s (measured)", want[i]);
      pn->line[pn->nlines++] = (ddh_plot_line){mes[0], mes[i + 1], nm, mlab[i], 1};
    }
  }
  ddh_error err = {0};
  int rc = 0;
  if (ddh_plot_panels(out, title, "time [s]", panels, np, width, height ? height : 60 + 200 * np,
                      &err)) {
    rc = cli_fail(&err);
  }
  for (int i = 0; i <= nw; i++) {
    free(sim[i]);
    free(mes[i]);
  }
  return rc;
}
