#define _POSIX_C_SOURCE 200809L
#include "cli.h"

#include <signal.h>

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *cli_value(int argc, char **argv, int *i, const char *name) {
  size_t n = strlen(name);
  const char *a = argv[*i];
  if (strncmp(a, name, n) != 0) {
    return NULL;
  }
  if (a[n] == '=') {
    return a + n + 1;
  }
  if (a[n] == 0 && *i + 1 < argc) {
    (*i)++;
    return argv[*i];
  }
  return NULL;
}

int cli_take_set(int argc, char **argv, int *i, cli_model_opts *o, const char *cmd) {
  const char *a = argv[*i];
  if (strcmp(a, "--set") != 0 && strncmp(a, "--set=", 6) != 0) {
    return 0;
  }
  const char *v = cli_value(argc, argv, i, "--set");
  if (!v) {
    cli_usage_error(cmd, "--set needs NAME.KEY=VALUE");
    return -1;
  }
  if (o->nsets >= CLI_MAX_SETS) {
    cli_usage_error(cmd, "at most %d --set options", CLI_MAX_SETS);
    return -1;
  }
  o->sets[o->nsets++] = v;
  return 1;
}

int cli_take_common(int argc, char **argv, int *i, cli_model_opts *o, const char *cmd,
                    const char *help, int *exit_code) {
  int k = cli_take_set(argc, argv, i, o, cmd);
  if (k != 0) {
    if (k < 0) {
      *exit_code = 2;
    }
    return 1;
  }
  const char *a = argv[*i];
  if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
    fputs(help, stdout);
    *exit_code = 0;
    return 1;
  }
  if (a[0] == '-') {
    return 0;
  }
  if (o->model) {
    *exit_code = cli_usage_error(cmd, "one model file only (got \"%s\" too)", a);
  } else {
    o->model = a;
  }
  return 1;
}

int cli_usage_error(const char *cmd, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "ddh %s: ", cmd);
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(see 'ddh %s --help')\n", cmd);
  va_end(ap);
  return 2;
}

int cli_fail(const ddh_error *err) {
  fprintf(stderr, "ddh: error: %s\n", err->msg);
  return 1;
}

ddh_model *cli_load(const cli_model_opts *o) {
  ddh_error err = {0};
  ddh_model *m = NULL;
  if (ddh_model_load(o->model, o->sets, o->nsets, &m, &err)) {
    cli_fail(&err);
    return NULL;
  }
  return m;
}

const char *cli_fixed(char buf[48], double v, int decimals) {
  snprintf(buf, 48, "%.*f", decimals, v);
  if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1)) {
    memmove(buf, buf + 1, strlen(buf)); /* -0.00 is 0.00 */
  }
  return buf;
}

void cli_html(FILE *f, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '<':
      fputs("&lt;", f);
      break;
    case '>':
      fputs("&gt;", f);
      break;
    case '&':
      fputs("&amp;", f);
      break;
    case '"':
      fputs("&quot;", f);
      break;
    default:
      fputc(*s, f);
    }
  }
}

int cli_check_output(const char *cmd, const char *out, const char *in1, const char *in2) {
  const char *in[2] = {in1, in2};
  for (int k = 0; out && k < 2; k++) {
    if (in[k] && strcmp(out, "-") != 0 && ddh_same_file(out, in[k])) {
      return cli_usage_error(cmd, "the output %s is the input %s; it would be replaced", out,
                             in[k]);
    }
  }
  return 0;
}

static void on_signal(int sig) {
  ddh_outfile_cleanup();
  signal(sig, SIG_DFL);
  raise(sig);
}

void cli_signals(void) {
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigaction(SIGHUP, &sa, NULL);
}
