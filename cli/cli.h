/* cli.h - the ddh command: one file per subcommand, sharing option parsing. */
#ifndef DDH_CLI_H
#define DDH_CLI_H

#include "ddh/ddh.h"

#include <stdio.h>

#include <stdbool.h>

#define CLI_MAX_SETS 256

/* options shared by the commands that take a model */
typedef struct cli_model_opts {
  const char *model;
  const char *sets[CLI_MAX_SETS];
  int nsets;
} cli_model_opts;

/* If argv[*i] is "--set" (with value) or "--set=K=V", consume it. Returns 1 if consumed,
 * 0 if not a --set, -1 on a usage error (message printed). */
int cli_take_set(int argc, char **argv, int *i, cli_model_opts *o, const char *cmd);
/* value of option argv[*i] ("--opt VALUE" or "--opt=VALUE"), or NULL */
const char *cli_value(int argc, char **argv, int *i, const char *name);
/* The arguments all model commands share: --set, --help and the MODEL file. Returns 1 if
 * argv[*i] was one of them (then, if the command must exit now, *exit_code is set: 0 after
 * --help, 2 on a usage error), 0 if it is the command's own. */
int cli_take_common(int argc, char **argv, int *i, cli_model_opts *o, const char *cmd,
                    const char *help, int *exit_code);
int cli_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int cli_fail(const ddh_error *err);
/* 0 if `out` may be written; a usage error (2) if it is the same file as in1 or in2 */
int cli_check_output(const char *cmd, const char *out, const char *in1, const char *in2);
/* v with `decimals` decimals, and never "-0.0" (a table's zero that rounding made negative) */
const char *cli_fixed(char buf[48], double v, int decimals);
/* SIGINT, SIGTERM and SIGHUP remove the temporaries in flight, then end the process */
void cli_signals(void);
/* load, override and compile; prints the error and returns NULL on failure */
ddh_model *cli_load(const cli_model_opts *o);

int cmd_simulate(int argc, char **argv);
int cmd_check(int argc, char **argv);
int cmd_params(int argc, char **argv);
int cmd_leakage(int argc, char **argv);
int cmd_thermal(int argc, char **argv);
int cmd_energy(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_size(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_figures(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_fmu(int argc, char **argv);
int cmd_compare(int argc, char **argv);
/* the paper's figure set of a model into dir (figures.c) */
/* common.c: s as HTML text into f (<, >, & and " escaped) */
void cli_html(FILE *f, const char *s);
/* compare.c: the report's section on model a (with its overrides) against model b on
 * their work cycles, as HTML into f, and its figure (the energy from the sources of both)
 * into the SVG file svg (NULL: none); 0, or 1 with the message in err */
int cli_compare_html(FILE *f, const cli_model_opts *a, const char *b, const char *svg,
                     ddh_error *err);
int cli_figure_set(const cli_model_opts *mo, const char *dir, const char *fmt, FILE *note,
                   int *made);

#endif
