/* test_outputs.c - outputs never destroy what they do not own (issue 13, items 1-4): every
 * writer goes through an outfile, which replaces only regular files, writes devices and
 * FIFOs in place, writes through symbolic links, keeps permissions, refuses to replace its
 * own input, takes paths of any length, and leaves no temporary behind on a signal.
 * Everything happens in a private temporary folder; the host's /dev is never touched (the
 * devices are made with mknod there when the test runs as root). */
#define _XOPEN_SOURCE 700
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

static char out[1 << 16];
static char dir[256];

static int setup(void **state) {
  (void)state;
  const char *t = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/ddh-test-outputs-XXXXXX", t && t[0] ? t : "/tmp");
  return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state) {
  (void)state;
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  return system(cmd) == 0 ? 0 : -1;
}

static const char *at(const char *name) {
  static char buf[8][1400];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

/* number of entries in the folder whose name contains `part` */
static int count_named(const char *folder, const char *part) {
  DIR *d = opendir(folder);
  assert_non_null(d);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d))) {
    n += strstr(e->d_name, part) != NULL;
  }
  closedir(d);
  return n;
}

static mode_t mode_of(const char *path) {
  struct stat st;
  assert_int_equal(lstat(path, &st), 0);
  return st.st_mode;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* 13.1: a character device is written in place, and its write errors fail the run */
static void test_devices_in_place(void **state) {
  (void)state;
  if (geteuid() != 0) {
    skip(); /* mknod needs root; the FIFO test below covers the in-place path for others */
  }
  assert_int_equal(mknod(at("null"), S_IFCHR | 0666, makedev(1, 3)), 0);
  assert_int_equal(mknod(at("full"), S_IFCHR | 0666, makedev(1, 7)), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), at("null")),
                   0);
  assert_true(S_ISCHR(mode_of(at("null"))));
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), at("full")),
                   1);
  assert_non_null(strstr(out, "failed"));
  assert_true(S_ISCHR(mode_of(at("full"))));
  /* the other writers too: a figure (through a link onto the device), a report */
  assert_int_equal(tu_sh(out, sizeof out, "ln -s full %s/full.png && %s energy %s --sankey %s",
                         dir, DDH_EXE, tu_model("prototype2"), at("full.png")),
                   1);
  assert_non_null(strstr(out, "writing the figure failed"));
  assert_true(S_ISCHR(mode_of(at("full"))));
  assert_int_equal(tu_sh(out, sizeof out, "%s report %s -o %s", DDH_EXE, tu_model("prototype2"),
                         at("full")),
                   1);
  assert_true(S_ISCHR(mode_of(at("full"))));
  assert_int_equal(count_named(dir, ".tmp."), 0);
}

/* 13.1: a FIFO is written in place (the reader gets the CSV), "-" is standard output */
static void test_fifo_and_stdout(void **state) {
  (void)state;
  assert_int_equal(mkfifo(at("fifo"), 0644), 0);
  assert_int_equal(tu_sh(out, sizeof out,
                         "(timeout 20 cat %s > %s 2>/dev/null </dev/null &) ; %s simulate %s --out %s --quiet --every 0.1s; "
                         "sleep 0.2; head -c 7 %s",
                         at("fifo"), at("from-fifo.csv"), DDH_EXE, tu_model("prototype2"),
                         at("fifo"), at("from-fifo.csv")),
                   0);
  assert_string_equal(out, "time_s,");
  assert_true(S_ISFIFO(mode_of(at("fifo"))));
  /* --out -: the CSV on standard output, the summary on standard error */
  assert_int_equal(tu_sh(out, sizeof out, "(%s simulate %s --out - --every 1s 2>/dev/null)",
                         DDH_EXE, tu_model("prototype2")),
                   0);
  assert_int_equal(strncmp(out, "time_s,", 7), 0);
  assert_null(strstr(out, "simulated in"));
  int lines = 0;
  for (const char *p = out; *p; p++) {
    lines += *p == '\n';
  }
  assert_int_equal(lines, 1 + 15); /* header, t = 0 .. 14 s */
}

/* 13.1: a link is written through and stays a link; a replaced file keeps its permissions;
 * a new one honours the umask; a link to nothing and a folder are refused */
static void test_links_and_permissions(void **state) {
  (void)state;
  write_text(at("target.csv"), "old\n");
  assert_int_equal(chmod(at("target.csv"), 0640), 0);
  assert_int_equal(symlink("target.csv", at("link.csv")), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet --every 1s", DDH_EXE,
                         tu_model("prototype2"), at("link.csv")),
                   0);
  assert_true(S_ISLNK(mode_of(at("link.csv"))));
  assert_int_equal(mode_of(at("target.csv")) & 0777, 0640);
  char *text = tu_slurp(at("target.csv"));
  assert_int_equal(strncmp(text, "time_s,", 7), 0);
  free(text);
  assert_int_equal(tu_sh(out, sizeof out,
                         "umask 027; %s simulate %s --out %s --quiet --every 1s", DDH_EXE,
                         tu_model("prototype2"), at("new.csv")),
                   0);
  assert_int_equal(mode_of(at("new.csv")) & 0777, 0640);
  assert_int_equal(tu_sh(out, sizeof out,
                         "umask 022; %s simulate %s --out %s --quiet --every 1s", DDH_EXE,
                         tu_model("prototype2"), at("new2.csv")),
                   0);
  assert_int_equal(mode_of(at("new2.csv")) & 0777, 0644);
  assert_int_equal(symlink("nowhere.csv", at("dangling.csv")), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), at("dangling.csv")),
                   1);
  assert_non_null(strstr(out, "symbolic link to a missing file"));
  assert_true(S_ISLNK(mode_of(at("dangling.csv"))));
  assert_int_equal(access(at("nowhere.csv"), F_OK), -1);
  assert_int_equal(mkdir(at("folder.csv"), 0755), 0);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), at("folder.csv")),
                   1);
  assert_non_null(strstr(out, "is a folder"));
  assert_true(S_ISDIR(mode_of(at("folder.csv"))));
  assert_int_equal(count_named(dir, ".tmp."), 0);
}

/* 13.3: an output that is an input (by name or through a link) is refused, untouched */
static void test_output_is_input(void **state) {
  (void)state;
  char *model = tu_slurp(tu_model("prototype2"));
  write_text(at("m.yaml"), model);
  assert_int_equal(symlink("m.yaml", at("m-link.yaml")), 0);
  const char *cmds[] = {"simulate %s --out %s", "report %s -o %s", "simulate %s --out %s",
                        "sweep %s --vary payload.mass=100kg:200kg:2 --out %s"};
  const char *targets[] = {"m.yaml", "m.yaml", "m-link.yaml", "m.yaml"};
  for (int k = 0; k < 4; k++) {
    char cmd[3000];
    snprintf(cmd, sizeof cmd, cmds[k], at("m.yaml"), at(targets[k]));
    assert_int_equal(tu_sh(out, sizeof out, "%s %s", DDH_EXE, cmd), 2);
    assert_non_null(strstr(out, "it would be replaced"));
    char *now = tu_slurp(at("m.yaml"));
    assert_string_equal(now, model);
    free(now);
  }
  /* a run CSV plotted onto itself */
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet --every 1s", DDH_EXE,
                         at("m.yaml"), at("run.csv")),
                   0);
  assert_int_equal(tu_sh(out, sizeof out, "%s plot %s --panel line_b.p_Pa -o %s", DDH_EXE,
                         at("run.csv"), at("run.csv")),
                   2);
  free(model);
}

/* 13.2: a path of more than 1100 characters: the FMU lands exactly there, and a file whose
 * name is a prefix of the path's temporary (what a fixed buffer cut it to) is not touched */
static void test_long_paths(void **state) {
  (void)state;
  char path[1400];
  int n = snprintf(path, sizeof path, "%s", dir);
  while (n < 1040) {
    int len = 1040 - n - 1 < 100 ? 1040 - n - 1 : 100;
    n += snprintf(path + n, sizeof path - (size_t)n, "/%.*s", len,
                  "dddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddddd"
                  "dddddddddddddddddddddddddddddddd");
    assert_true(mkdir(path, 0755) == 0);
  }
  /* the final name makes the whole path 1095 characters: PATH.tmp.PID cut at 1099 is
   * PATH.tmp, a file of the user's */
  int pad = 1095 - n - 1 - 4;
  assert_true(pad >= 1);
  n += snprintf(path + n, sizeof path - (size_t)n, "/%.*s.fmu", pad,
                "ffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff"
                "ffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffffff");
  assert_int_equal(n, 1095);
  char other[1410];
  snprintf(other, sizeof other, "%s.tmp", path);
  write_text(other, "someone else's file\n");
  assert_int_equal(tu_sh(out, sizeof out, "%s fmu %s -o %s", DDH_EXE, tu_model("prototype2"),
                         path),
                   0);
  assert_true(S_ISREG(mode_of(path)));
  char *text = tu_slurp(other);
  assert_string_equal(text, "someone else's file\n");
  free(text);
  /* and the CSV and figure writers at that length */
  char csv[1410], png[1410];
  snprintf(csv, sizeof csv, "%.*s.csv", n - 4, path);
  snprintf(png, sizeof png, "%.*s.png", n - 4, path);
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet --every 1s", DDH_EXE,
                         tu_model("prototype2"), csv),
                   0);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --sankey %s", DDH_EXE,
                         tu_model("prototype2"), png),
                   0);
  assert_true(S_ISREG(mode_of(csv)));
  assert_true(S_ISREG(mode_of(png)));
}

/* 13.4: SIGTERM and SIGINT remove the temporaries in flight (the CSV's and a report's
 * figure folder); the target is not created */
static void test_signals_leave_nothing(void **state) {
  (void)state;
  const char *sigs[] = {"TERM", "INT"};
  for (int k = 0; k < 2; k++) {
    /* a run that writes for many seconds: every 10 us of the closed-loop cycle */
    int rc = tu_sh(out, sizeof out,
                   "timeout -s %s 0.5 %s simulate %s --out %s --every 1e-5s --quiet", sigs[k],
                   DDH_EXE, tu_model("prototype2-position"), at("big.csv"));
    assert_int_equal(rc, 124); /* timeout's status: the command was killed */
    assert_int_equal(count_named(dir, "big.csv"), 0);
  }
  assert_int_equal(mkdir(at("tmp"), 0700), 0);
  int rc = tu_sh(out, sizeof out, "TMPDIR=%s timeout -s TERM 0.8 %s report %s -o %s", at("tmp"),
                 DDH_EXE, tu_model("prototype2"), at("r.html"));
  assert_true(rc == 124 || rc == 0);
  assert_int_equal(count_named(at("tmp"), "ddh-report"), 0);
  assert_int_equal(count_named(dir, "r.html.tmp"), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(test_devices_in_place, setup, teardown),
      cmocka_unit_test_setup_teardown(test_fifo_and_stdout, setup, teardown),
      cmocka_unit_test_setup_teardown(test_links_and_permissions, setup, teardown),
      cmocka_unit_test_setup_teardown(test_output_is_input, setup, teardown),
      cmocka_unit_test_setup_teardown(test_long_paths, setup, teardown),
      cmocka_unit_test_setup_teardown(test_signals_leave_nothing, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
