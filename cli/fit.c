/* fit.c - `ddh fit MODEL`: calibrate chosen parameters against measured data (nonlinear
 * least squares, GSL) and print them with 95 % confidence intervals. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char help[] =
    "usage: ddh fit MODEL --measured FILE.csv --map time=COLUMN[:UNIT]\n"
    "               --match OUTPUT=COLUMN[:UNIT]... --fit NAME.KEY... [options]\n\n"
    "Fit model parameters (pump leakage and friction, cylinder friction, motor losses, ...)\n"
    "so that the model's outputs over its scenario match measured columns, by nonlinear\n"
    "least squares (GSL trust region, Levenberg-Marquardt), with 95 % confidence intervals.\n\n"
    "options:\n"
    "  --measured FILE.csv        measurements with a header row\n"
    "  --map time=COLUMN[:UNIT]   the time column\n"
    "  --match OUTPUT=COLUMN[:UNIT]  a model output (as in the CSV of ddh simulate, e.g.\n"
    "                             line_c.p_Pa) against a measured column (repeatable)\n"
    "  --fit NAME.KEY             a parameter to fit (repeatable), starting from its value\n"
    "  --set NAME.KEY=VALUE       override before fitting (repeatable)\n"
    "  --json                     machine-readable result\n";

#define MAXT 16

static const char *const quality[] = {"determined", "at_bound", "no_effect"};
static const char *const quality_text[] = {
    "", "(at the end of its range: not determined)",
    "(the matched outputs do not depend on it: not determined)"};

/* a progress line on a terminal, nothing otherwise */
static void on_progress(void *user, int iteration, double rms, long sims) {
  (void)user;
  fprintf(stderr, "\rfit: iteration %d, scaled residual RMS %.4g, %ld simulations   ", iteration,
          rms, sims);
  fflush(stderr);
}

int cmd_fit(int argc, char **argv) {
  cli_model_opts mo = {0};
  const char *measured = NULL, *tcol = NULL, *fitp[DDH_FIT_MAX];
  char tbuf[256], mbuf[MAXT][512];
  const char *mout[MAXT], *mcol[MAXT], *munit[MAXT];
  const char *tunit = "";
  int nf = 0, nm = 0;
  bool json = false;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "fit", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--json") == 0) {
      json = true;
    } else if ((v = cli_value(argc, argv, &i, "--measured"))) {
      measured = v;
    } else if ((v = cli_value(argc, argv, &i, "--fit"))) {
      if (nf == DDH_FIT_MAX) {
        return cli_usage_error("fit", "at most %d --fit", DDH_FIT_MAX);
      }
      fitp[nf++] = v;
    } else if ((v = cli_value(argc, argv, &i, "--map"))) {
      if (strncmp(v, "time=", 5) != 0) {
        return cli_usage_error("fit", "--map: only time=COLUMN[:UNIT] (outputs go with --match)");
      }
      snprintf(tbuf, sizeof tbuf, "%s", v + 5);
      char *colon = strrchr(tbuf, ':');
      if (colon) {
        *colon = 0;
        tunit = colon + 1;
      }
      tcol = tbuf;
    } else if ((v = cli_value(argc, argv, &i, "--match"))) {
      if (nm == MAXT) {
        return cli_usage_error("fit", "at most %d --match", MAXT);
      }
      snprintf(mbuf[nm], sizeof mbuf[nm], "%s", v);
      char *eq = strchr(mbuf[nm], '=');
      if (!eq || eq == mbuf[nm] || !eq[1]) {
        return cli_usage_error("fit", "--match %s: expected OUTPUT=COLUMN[:UNIT]", v);
      }
      *eq = 0;
      char *colon = strrchr(eq + 1, ':');
      munit[nm] = "";
      if (colon) {
        *colon = 0;
        munit[nm] = colon + 1;
      }
      mout[nm] = mbuf[nm];
      mcol[nm] = eq + 1;
      nm++;
    } else {
      return cli_usage_error("fit", "unknown or incomplete option \"%s\"", argv[i]);
    }
  }
  if (!mo.model || !measured || !tcol || nm == 0 || nf == 0) {
    return cli_usage_error("fit", "needs MODEL, --measured, --map time=..., a --match and a --fit");
  }
  /* the outputs' SI units, from the model */
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  const char *names[MAXT + 1], *units[MAXT + 1], *sis[MAXT + 1];
  names[0] = tcol;
  units[0] = tunit;
  sis[0] = "s";
  for (int k = 0; k < nm; k++) {
    int yi = ddh_output_index(m, mout[k]);
    if (yi < 0) {
      ddh_model_free(m);
      return cli_usage_error("fit", "--match: the model has no output \"%s\" (see the header of "
                             "ddh simulate --out)", mout[k]);
    }
    names[k + 1] = mcol[k];
    units[k + 1] = munit[k];
    sis[k + 1] = ddh_output_unit(m, yi);
  }
  double *cols[MAXT + 1] = {0};
  int n = 0;
  ddh_error err = {0};
  if (ddh_csv_read(measured, nm + 1, names, units, sis, cols, &n, &err)) {
    ddh_model_free(m);
    return cli_fail(&err);
  }
  ddh_fit_target tg[MAXT];
  for (int k = 0; k < nm; k++) {
    tg[k] = (ddh_fit_target){.output = mout[k], .t = cols[0], .y = cols[k + 1], .n = n, .sigma = 0};
  }
  ddh_fit_result r;
  int rc = 0;
  int tty = isatty(STDERR_FILENO);
  ddh_status fst = ddh_fit(mo.model, mo.sets, mo.nsets, fitp, nf, tg, nm, tty ? on_progress : NULL,
                           NULL, &r, &err);
  if (tty) {
    fprintf(stderr, "\n");
  }
  if (fst) {
    rc = cli_fail(&err);
  } else if (json) {
    printf("{\"model\": \"%s\", \"converged\": %s, \"message\": \"%s\", \"iterations\": %d, "
           "\"simulations\": %ld, \"rms_before\": %.10g, \"rms_after\": %.10g, "
           "\"samples_used\": %d, \"samples_outside\": %d, \"scenario_end_s\": %.10g, "
           "\"parameters\": {",
           mo.model, r.converged ? "true" : "false", r.message, r.iterations, r.simulations,
           r.rms_before, r.rms_after, r.samples_used, r.samples_outside, r.t_end);
    for (int i = 0; i < nf; i++) {
      char ci[32] = "null";
      if (isfinite(r.ci95[i])) {
        snprintf(ci, sizeof ci, "%.10g", r.ci95[i]);
      }
      printf("%s\"%s\": {\"initial\": %.10g, \"value\": %.10g, \"ci95\": %s, \"quality\": "
             "\"%s\", \"unit\": \"%s\"}",
             i ? ", " : "", fitp[i], r.initial[i], r.value[i], ci, quality[r.quality[i]],
             ddh_model_param_unit(m, fitp[i]));
    }
    printf("}}\n");
  } else {
    printf("%s: fitted to %s (%d samples x %d channels): %s after %d iterations, %ld simulations\n",
           mo.model, measured, n, nm, r.message, r.iterations, r.simulations);
    if (r.samples_outside > 0) {
      printf("  %d measured samples lie outside the scenario (0 .. %g s) and were left out; "
             "--set scenario.duration=... to compare them\n",
             r.samples_outside, r.t_end);
    }
    printf("  scaled residual RMS %.4g -> %.4g\n", r.rms_before, r.rms_after);
    printf("  %-32s %14s %14s %14s  %s\n", "parameter", "initial", "fitted", "+-95 %", "unit [SI]");
    for (int i = 0; i < nf; i++) {
      const char *u = ddh_model_param_unit(m, fitp[i]);
      char ci[32] = "-";
      if (isfinite(r.ci95[i])) {
        snprintf(ci, sizeof ci, "%.3g", r.ci95[i]);
      }
      printf("  %-32s %14.6g %14.6g %14s  %s%s%s\n", fitp[i], r.initial[i], r.value[i], ci,
             u && u[0] ? u : "-", r.quality[i] ? "  " : "",
             r.quality[i] ? quality_text[r.quality[i]] : "");
    }
  }
  for (int k = 0; k <= nm; k++) {
    free(cols[k]);
  }
  ddh_model_free(m);
  return rc;
}
