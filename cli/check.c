/* check.c - `ddh check MODEL`: parse, override and compile; list the netlist. */
#include "cli.h"

#include <stdio.h>
#include <string.h>

static const char help[] =
    "usage: ddh check MODEL [--set NAME.KEY=VALUE ...] [--quiet]\n\n"
    "Validate a model file (keys, units, ranges, netlist) without running it, and list its\n"
    "nodes, components and outputs. Exit status 0 if valid, 1 if not, 2 on usage errors.\n";

int cmd_check(int argc, char **argv) {
  cli_model_opts mo = {0};
  bool quiet = false;
  for (int i = 1; i < argc; i++) {
    int k = cli_take_set(argc, argv, &i, &mo);
    if (k < 0) {
      return 2;
    } else if (k > 0) {
      continue;
    }
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(help, stdout);
      return 0;
    } else if (strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else if (argv[i][0] == '-') {
      return cli_usage_error("check", "unknown option \"%s\"", argv[i]);
    } else if (!mo.model) {
      mo.model = argv[i];
    } else {
      return cli_usage_error("check", "one model file only");
    }
  }
  if (!mo.model) {
    return cli_usage_error("check", "missing MODEL file");
  }
  ddh_model *m = cli_load(&mo);
  if (!m) {
    return 1;
  }
  if (!quiet) {
    printf("%s: ok: %d nodes, %d components, %d states, %d outputs, %.4g s scenario\n", mo.model,
           ddh_model_node_count(m), ddh_model_component_count(m), ddh_model_state_count(m),
           ddh_output_count(m), ddh_model_duration(m));
    printf("nodes:");
    for (int i = 0; i < ddh_model_node_count(m); i++) {
      printf(" %s", ddh_model_node_name(m, i));
    }
    printf("\ncomponents:");
    for (int i = 0; i < ddh_model_component_count(m); i++) {
      printf(" %s (%s)", ddh_model_component_name(m, i), ddh_model_component_type(m, i));
    }
    printf("\n");
  }
  ddh_model_free(m);
  return 0;
}
