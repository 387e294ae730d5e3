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
    int rc = -1;
    if (cli_take_common(argc, argv, &i, &mo, "check", help, &rc)) {
      if (rc >= 0) {
        return rc;
      }
      continue;
    }
    if (strcmp(argv[i], "--quiet") == 0) {
      quiet = true;
    } else {
      return cli_usage_error("check", "unknown option \"%s\"", argv[i]);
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
    /* a machine: its zones (what the analyses' --cylinder picks) and what feeds them all */
    const int nz = ddh_zone_count(m);
    for (int z = -1; nz > 1 && z < nz; z++) {
      int first = 1;
      for (int i = 0; i < ddh_model_component_count(m); i++) {
        if (ddh_component_zone(m, i) != z) {
          continue;
        }
        if (first) {
          if (z < 0) {
            printf("on the bus:");
          } else {
            printf("zone %d:", z);
          }
          first = 0;
        }
        printf(" %s", ddh_model_component_name(m, i));
      }
      if (!first) {
        printf("\n");
      }
    }
  }
  ddh_model_free(m);
  return 0;
}
