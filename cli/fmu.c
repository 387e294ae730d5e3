/* fmu.c - `ddh fmu MODEL -o NAME.fmu`: export a co-simulation FMU (docs/fmu.md). */
#include "cli.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char help[] =
    "usage: ddh fmu MODEL -o NAME.fmu [--fmi 3|2] [--with-controller] [--set NAME.KEY=VALUE ...]\n"
    "       ddh fmu MODEL --variables [--with-controller]\n\n"
    "Export MODEL as a self-contained FMI 3.0 (default) or FMI 2.0 co-simulation FMU for\n"
    "x86_64 Linux: the binary needs only libc and libm, the model travels in resources/ with\n"
    "every value in SI units, and its parameters (with units, ranges and descriptions from\n"
    "the parameter tables) can be set before initialization. --with-controller embeds the\n"
    "drive's control program (the model's scenario must give position commands); its input\n"
    "is then the position set-point instead of the motor speed. --variables prints the\n"
    "variables the FMU would offer, as a Markdown table.\n";

int cmd_fmu(int argc, char **argv) {
  cli_model_opts mo = {0};
  const char *out = NULL;
  ddh_fmu_opts o = {.fmi = 3};
  bool list = false;
  for (int i = 1; i < argc; i++) {
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "fmu", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    const char *v;
    if ((v = cli_value(argc, argv, &i, "-o")) || (v = cli_value(argc, argv, &i, "--out"))) {
      out = v;
    } else if ((v = cli_value(argc, argv, &i, "--fmi"))) {
      if (strcmp(v, "3") == 0) {
        o.fmi = 3;
      } else if (strcmp(v, "2") == 0) {
        o.fmi = 2;
      } else {
        return cli_usage_error("fmu", "--fmi %s: give 3 or 2", v);
      }
    } else if (strcmp(argv[i], "--with-controller") == 0) {
      o.with_controller = true;
    } else if (strcmp(argv[i], "--variables") == 0) {
      list = true;
    } else {
      return cli_usage_error("fmu", "unknown option \"%s\"", argv[i]);
    }
  }
  if (!mo.model) {
    return cli_usage_error("fmu", "missing MODEL file");
  }
  if (cli_check_output("fmu", out, mo.model, NULL)) {
    return 2;
  }
  ddh_error err = {0};
  if (list) {
    ddh_model *m = cli_load(&mo);
    if (!m) {
      return 1;
    }
    ddh_status st = ddh_fmu_variables_markdown(m, o.with_controller, stdout);
    ddh_model_free(m);
    return st ? 1 : 0;
  }
  if (!out) {
    return cli_usage_error("fmu", "missing -o NAME.fmu");
  }
  o.binary = getenv("DDH_FMU_BINARY");
  if (ddh_fmu_export(mo.model, mo.sets, mo.nsets, out, &o, &err)) {
    return cli_fail(&err);
  }
  printf("wrote %s (FMI %d.0 co-simulation%s)\n", out, o.fmi,
         o.with_controller ? ", with the drive's controller" : "");
  return 0;
}
