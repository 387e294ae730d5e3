/* report.c - `ddh report MODEL -o report.html`: one self-contained HTML file (inline SVG, no
 * scripts, no network) with the run summary, the energy audit and its Sankey, the
 * leakage-line verdicts, the paper's figure set and the model's parameters. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char help[] =
    "usage: ddh report MODEL -o report.html [--compare OTHER.yaml] [--set NAME.KEY=VALUE]...\n\n"
    "Write one self-contained HTML file (inline SVG figures, no scripts, no network) with the\n"
    "run summary, the energy audit and its Sankey diagram, the leakage-line cases, the\n"
    "paper's figure set and the model's parameters. It opens in any browser.\n\n"
    "  --compare OTHER.yaml  a section on the model against another machine on their work\n"
    "                        cycles, as ddh compare MODEL OTHER.yaml gives it, with its figure\n";

/* write s, giving every id and every reference to one (id="x", href="#x", url(#x)) the
 * prefix: cairo names glyphs and clip paths alike in every SVG, and inlined in one page the
 * later figures would otherwise use the first one's */
static void prefixed(FILE *out, const char *s, const char *prefix) {
  static const char *const marks[] = {"id=\"", "href=\"#", "url(#"};
  while (*s) {
    int hit = -1;
    for (int k = 0; k < 3 && hit < 0; k++) {
      if (strncmp(s, marks[k], strlen(marks[k])) == 0) {
        hit = k;
      }
    }
    if (hit >= 0) {
      fputs(marks[hit], out);
      fputs(prefix, out);
      s += strlen(marks[hit]);
    } else {
      fputc(*s++, out);
    }
  }
}

/* an SVG file's <svg ...>...</svg>, without the XML declaration, ids prefixed */
static int inline_svg(FILE *out, const char *path, const char *prefix) {
  FILE *f = fopen(path, "r");
  if (!f) {
    return 1;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  size_t got = buf ? fread(buf, 1, (size_t)n, f) : 0;
  fclose(f);
  if (!buf) {
    return 1;
  }
  buf[got] = 0;
  const char *start = strstr(buf, "<svg");
  if (start) {
    fputs("<figure>", out);
    prefixed(out, start, prefix);
    fputs("</figure>\n", out);
  }
  free(buf);
  return start ? 0 : 1;
}

static void cell(FILE *f, double v, int dec) {
  if (isnan(v)) {
    fputs("<td>-</td>", f);
  } else {
    fprintf(f, "<td>%.*f</td>", dec, v);
  }
}

/* the figures' files and their folder, gone */
static void cleanup_figs(char **fig, int n, char *dir, int have_dir) {
  for (int i = 0; i < n; i++) {
    if (fig[i]) {
      unlink(fig[i]);
      ddh_outfile_forget(fig[i]);
      free(fig[i]);
    }
  }
  if (have_dir) {
    rmdir(dir);
    ddh_outfile_forget(dir);
  }
  free(dir);
}

int cmd_report(int argc, char **argv) {
  cli_model_opts mo = {0};
  const char *out = NULL, *other = NULL;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "report", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if ((v = cli_value(argc, argv, &i, "--out")) || (v = cli_value(argc, argv, &i, "-o"))) {
      out = v;
    } else if ((v = cli_value(argc, argv, &i, "--compare"))) {
      other = v;
    } else {
      return cli_usage_error("report", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model || !out) {
    return cli_usage_error("report", "needs MODEL and -o report.html");
  }
  if (cli_check_output("report", out, mo.model, other)) {
    return 2;
  }
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  if (other) { /* the other machine loads, before anything runs */
    cli_model_opts oo = {.model = other};
    ddh_model *om = cli_load(&oo);
    if (!om) {
      ddh_model_free(m);
      return 1;
    }
    ddh_model_free(om);
  }
  ddh_error err = {0};
  /* the run */
  ddh_data *d = NULL;
  if (ddh_data_create(m, &d, &err) || ddh_simulate(m, d, NULL, NULL, NULL, &err)) {
    ddh_data_free(d);
    ddh_model_free(m);
    return cli_fail(&err);
  }
  ddh_audit a;
  int have_audit = ddh_audit_simulate(m, NULL, 1e-3, &a, &err) == DDH_OK;
  ddh_ddh_topology t;
  int have_topo = ddh_ddh_find(m, &t, &err) == DDH_OK;
  ddh_leakage_run lk[DDH_LEAKAGE_CASES];
  for (int k = 0; have_topo && k < DDH_LEAKAGE_CASES; k++) {
    if (ddh_leakage_simulate(mo.model, mo.sets, mo.nsets, k, &lk[k], &err)) {
      have_topo = 0;
    }
  }
  /* the HTML, through an outfile: nothing under `out` changes before it is complete */
  ddh_outfile *of = NULL;
  if (ddh_outfile_open(out, &of, &err)) {
    ddh_data_free(d);
    ddh_model_free(m);
    return cli_fail(&err);
  }
  FILE *f = ddh_outfile_stream(of);
  /* the figures, as SVG in a private folder that a signal or a failure does not leave behind */
  static const char *const names[] = {"fig05-speed-torque-pressure", "fig08-leakage-cases",
                                      "fig11-flows",                 "fig12-accumulator-b",
                                      "fig13-pressures",             "fig14-sankey",
                                      "machine-power",               "machine-storage",
                                      "machine-sankey",              "compare-energy"};
  enum { NFIG = sizeof names / sizeof names[0] };
  const char *tmpdir = getenv("TMPDIR");
  size_t nd = strlen(tmpdir && tmpdir[0] ? tmpdir : "/tmp") + 32;
  char *dir = malloc(nd), *fig[NFIG] = {0};
  int made = 0, have_dir = 0;
  if (dir) {
    snprintf(dir, nd, "%s/ddh-report-XXXXXX", tmpdir && tmpdir[0] ? tmpdir : "/tmp");
    have_dir = mkdtemp(dir) != NULL;
  }
  if (have_dir) {
    ddh_outfile_track(dir, 1);
    for (int i = 0; i < NFIG; i++) {
      size_t n = strlen(dir) + strlen(names[i]) + 8;
      if ((fig[i] = malloc(n))) {
        snprintf(fig[i], n, "%s/%s.svg", dir, names[i]);
        ddh_outfile_track(fig[i], 0);
      }
    }
  }
  FILE *notes = tmpfile();
  int figs = have_dir && (have_topo || ddh_zone_count(m) > 1) && notes &&
             cli_figure_set(&mo, dir, "svg", notes, &made) == 0;
  const char *name = ddh_model_name(m)[0] ? ddh_model_name(m) : mo.model;
  fprintf(f, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ddh report: ");
  cli_html(f, name);
  fputs("</title>\n<style>body{font-family:sans-serif;max-width:1000px;margin:auto;padding:1em;"
        "color:#222}table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;"
        "padding:2px 8px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
        ".ok{color:#070}.fail{color:#b00}figure{margin:1em 0}svg{max-width:100%;height:auto}"
        "</style></head><body>\n",
        f);
  fputs("<h1>ddh report: ", f);
  cli_html(f, name);
  fputs("</h1>\n<p>", f);
  cli_html(f, ddh_model_description(m));
  fputs("</p>\n<p>Model file <code>", f);
  cli_html(f, mo.model);
  fprintf(f, "</code>, ddh %s", ddh_version());
  for (int i = 0; i < mo.nsets; i++) {
    fputs(i ? ", " : "; overrides: ", f);
    fputs("<code>", f);
    cli_html(f, mo.sets[i]);
    fputs("</code>", f);
  }
  fputs(".</p>\n", f);
  /* summary */
  ddh_solver_stats ss;
  ddh_solver_stats_get(d, &ss);
  ddh_energy e;
  ddh_energy_get(m, d, &e);
  fprintf(f, "<h2>Run</h2>\n<p>%.4g s simulated, %ld steps, %.1f ms; energy balance residual "
             "%.2g J (%.2g %% of the input).</p>\n",
          ddh_time(d), ss.steps, 1e3 * ss.wall_s, e.residual,
          e.electrical_in > 0 ? 100 * e.residual / e.electrical_in : 0.0);
  fputs("<table><tr><th class=\"l\">node</th><th>min [MPa]</th><th>max [MPa]</th>"
        "<th>final [MPa]</th></tr>\n",
        f);
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    double lo, hi, fin;
    ddh_node_stats(m, d, i, &lo, &hi, &fin, NULL);
    fputs("<tr><td class=\"l\">", f);
    cli_html(f, ddh_model_node_name(m, i));
    fputs("</td>", f);
    cell(f, 1e-6 * lo, 4);
    cell(f, 1e-6 * hi, 4);
    cell(f, 1e-6 * fin, 4);
    fputs("</tr>\n", f);
  }
  fputs("</table>\n", f);
  /* energy */
  ddh_machine_audit ma;
  if (ddh_zone_count(m) > 1 && ddh_machine_audit_simulate(m, NULL, &ma, &err) == DDH_OK) {
    fputs("<h2>Machine energy</h2>\n<table><tr><th class=\"l\">[J]</th><th>drawn</th>"
          "<th>returned</th><th>stored</th><th>losses</th></tr>\n",
          f);
    for (int z = 0; z <= ma.nzones; z++) {
      const double *loss = z < ma.nzones ? ma.zone[z].loss : ma.bus_loss;
      double sum = 0.0;
      for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
        sum += loss[g];
      }
      fputs("<tr><td class=\"l\">", f);
      if (z < ma.nzones && ma.zone[z].cylinder >= 0) {
        fputs("zone of ", f);
        cli_html(f, ddh_model_component_name(m, ma.zone[z].cylinder));
      } else {
        fputs("bus, storage, sources", f);
      }
      if (z < ma.nzones) {
        fprintf(f, "</td><td>%.1f</td><td>%.1f</td><td>%.1f</td><td>%.1f</td></tr>\n",
                ma.zone[z].dc_in, ma.zone[z].dc_out, ma.zone[z].stored, sum);
      } else {
        fprintf(f, "</td><td>-</td><td>-</td><td>%.1f</td><td>%.1f</td></tr>\n", ma.bus_stored,
                sum);
      }
    }
    if (ma.mech_stored != 0.0 || ma.mech_boundary != 0.0) {
      fprintf(f, "<tr><td class=\"l\">mechanisms (work against outside forces %.1f J)</td>"
                 "<td>-</td><td>-</td><td>%.1f</td><td>-</td></tr>\n",
              ma.mech_boundary, ma.mech_stored);
    }
    fprintf(f,
            "</table>\n<p>Supplied: %.1f J electrical (%.1f J taken back), %.1f J of fuel. The "
            "zones regenerated %.1f J; other zones used %.1f J of it at once (%.1f %%). "
            "Residual %.3g J.</p>\n",
            ma.electrical, ma.taken_back, ma.fuel, ma.regenerated, ma.reused,
            ma.regenerated > 0 ? 100 * ma.reused / ma.regenerated : 0.0, ma.residual);
    ddh_machine_audit_free(&ma);
  }
  if (have_audit) {
    fputs("<h2>Energy</h2>\n<table><tr><th class=\"l\">[J]</th><th>lift</th><th>lower</th>"
          "<th>hold</th><th>total</th></tr>\n",
          f);
    const char *rows[] = {"electrical, motor terminals", "DC bus in", "DC bus regenerated",
                          "E_mech = &int; T &Omega; dt", "E_hydr = &int; p v A dt",
                          "E_pot = m g &Delta;H"};
    for (int r = 0; r < 6; r++) {
      fprintf(f, "<tr><td class=\"l\">%s</td>", rows[r]);
      for (int q = 0; q < DDH_PHASES; q++) {
        const ddh_audit_phase *p = &a.ph[q];
        double v[] = {p->e_electrical, p->e_dc_in, p->e_regen, p->e_mech, p->e_hydr, p->e_pot};
        cell(f, v[r], 1);
      }
      fputs("</tr>\n", f);
    }
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      fprintf(f, "<tr><td class=\"l\">loss: %s</td>", ddh_loss_group_name[g]);
      for (int q = 0; q < DDH_PHASES; q++) {
        cell(f, a.ph[q].loss[g], 1);
      }
      fputs("</tr>\n", f);
    }
    fputs("<tr><td class=\"l\">efficiency [%]</td>", f);
    for (int q = 0; q < DDH_PHASES; q++) {
      cell(f, 100 * a.ph[q].eff_total, 1);
    }
    fputs("</tr></table>\n", f);
  }
  /* leakage lines */
  if (have_topo) {
    fputs("<h2>Leakage lines (Cases I&ndash;IV)</h2>\n<table><tr><th class=\"l\">case</th>"
          "<th class=\"l\">drains</th><th>P1 drain peak [MPa]</th><th>P1 mean</th>"
          "<th>P2 drain peak</th><th>P2 mean</th><th class=\"l\">verdict</th></tr>\n",
          f);
    for (int k = 0; k < DDH_LEAKAGE_CASES; k++) {
      fprintf(f, "<tr><td class=\"l\">%s</td><td class=\"l\">%s, %s</td>",
              ddh_leakage_case_name[k], ddh_leakage_case_drain[k][0] ? "B" : "A",
              ddh_leakage_case_drain[k][1] ? "B" : "A");
      cell(f, 1e-6 * lk[k].pump[0].p_peak, 3);
      cell(f, 1e-6 * lk[k].pump[0].p_mean, 3);
      cell(f, 1e-6 * lk[k].pump[1].p_peak, 3);
      cell(f, 1e-6 * lk[k].pump[1].p_mean, 3);
      fprintf(f, "<td class=\"l %s\">", lk[k].ok ? "ok" : "fail");
      cli_html(f, lk[k].ok ? "ok" : lk[k].reason);
      fputs("</td></tr>\n", f);
    }
    fputs("</table>\n<p>Drain pressures above ambient; limits: the continuous one on the time "
          "average, the short-term one on the peak.</p>\n",
          f);
  }
  /* figures */
  if (figs) {
    fputs("<h2>Figures</h2>\n", f);
    for (int i = 0; i < NFIG; i++) {
      char prefix[16];
      snprintf(prefix, sizeof prefix, "f%d-", i);
      if (fig[i]) {
        inline_svg(f, fig[i], prefix);
      }
    }
    rewind(notes);
    char line[512];
    while (fgets(line, sizeof line, notes)) {
      fputs("<p><em>", f);
      cli_html(f, line);
      fputs("</em></p>\n", f);
    }
  }
  /* against another machine */
  if (other && cli_compare_html(f, &mo, other, fig[NFIG - 1], &err) == 0) {
    if (fig[NFIG - 1] && inline_svg(f, fig[NFIG - 1], "cmp-") == 0) {
      made++;
    }
  } else if (other) {
    ddh_outfile_abort(of);
    cleanup_figs(fig, NFIG, dir, have_dir);
    if (notes) {
      fclose(notes);
    }
    ddh_data_free(d);
    ddh_model_free(m);
    return cli_fail(&err);
  }
  cleanup_figs(fig, NFIG, dir, have_dir);
  if (notes) {
    fclose(notes);
  }
  /* parameters */
  fputs("<h2>Model parameters (SI)</h2>\n", f);
  for (int i = 0; i < ddh_model_component_count(m); i++) {
    const char *cn = ddh_model_component_name(m, i), *ct = ddh_model_component_type(m, i);
    int ti = ddh_type_index(ct);
    fputs("<h3>", f);
    cli_html(f, cn);
    fputs(" (", f);
    cli_html(f, ct);
    fputs(")</h3>\n<table>", f);
    for (int k = 0; k < ddh_type_param_count(ti); k++) {
      ddh_param_info pi;
      ddh_type_param(ti, k, &pi);
      char key[200];
      snprintf(key, sizeof key, "%s.%s", cn, pi.name);
      double v;
      const char *port = ddh_model_component_port(m, i, pi.name);
      fputs("<tr><td class=\"l\">", f);
      cli_html(f, pi.name);
      fputs("</td><td class=\"l\">", f);
      if (port) {
        cli_html(f, port);
      } else if (ddh_model_param(m, key, &v) == DDH_OK && !isnan(v)) {
        fprintf(f, "%.6g %s", v, pi.si_unit);
      } else {
        fputs("-", f);
      }
      fputs("</td><td class=\"l\">", f);
      cli_html(f, pi.doc);
      fputs("</td></tr>", f);
    }
    fputs("</table>\n", f);
  }
  fputs("</body></html>\n", f);
  ddh_data_free(d);
  ddh_model_free(m);
  if (ddh_outfile_commit(of, &err)) {
    return cli_fail(&err);
  }
  fprintf(strcmp(out, "-") ? stdout : stderr, "%s: report with %d figures\n", out, made);
  return 0;
}
