/* test_sweep.c - ddh sweep: the grid, failed points, random points, resuming an
 * interrupted sweep without losing or repeating a run. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char out[1 << 16];

static int read_lines(const char *path, char lines[][2048], int max) {
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  int n = 0;
  while (n < max && fgets(lines[n], 2048, f)) {
    n++;
  }
  fclose(f);
  return n;
}

/* the row's fields up to (not including) the field `upto`, for comparisons */
static void prefix_fields(const char *line, int upto, char *dst, size_t n) {
  int f = 0;
  size_t i = 0;
  for (; line[i] && line[i] != '\n' && i + 1 < n; i++) {
    if (line[i] == ',' && ++f == upto) {
      break;
    }
    dst[i] = line[i];
  }
  dst[i] = 0;
}

/* every data row of `a` matches exactly one row of `b` in all fields but the last three
 * (wall time, error, sweep id) */
static void assert_same_rows(char a[][2048], int na, char b[][2048], int nb, const char *what) {
  int ncols = 1;
  for (const char *p = a[0]; *p; p++) {
    ncols += *p == ',';
  }
  for (int i = 1; i < na; i++) {
    char pa[2048], pb[2048];
    prefix_fields(a[i], ncols - 3, pa, sizeof pa);
    int found = 0;
    for (int j = 1; j < nb; j++) {
      prefix_fields(b[j], ncols - 3, pb, sizeof pb);
      found += strcmp(pa, pb) == 0;
    }
    if (found != 1) {
      fail_msg("%s: row %s matches %d rows of the other sweep", what, pa, found);
    }
  }
}

static void tmpname(char *buf, size_t n, const char *tag) {
  snprintf(buf, n, "/tmp/ddh-sweep-%s-%d.csv", tag, (int)getpid());
  unlink(buf);
}

static void test_grid_and_failures(void **state) {
  (void)state;
  char path[256];
  tmpname(path, sizeof path, "grid");
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary acc_b.precharge=0.2MPa:0.8MPa:3 --vary "
                         "payload.mass=-50kg:250kg:3 --out %s --jobs 2 --set scenario.duration=3s",
                         DDH_EXE, tu_model("prototype2"), path),
                   0);
  static char lines[64][2048];
  int n = read_lines(path, lines, 64);
  assert_int_equal(n, 10); /* header + 3 x 3 */
  assert_int_equal(strncmp(lines[0], "run,acc_b.precharge,payload.mass,status,", 40), 0);
  int ok = 0, failed = 0, seen[9] = {0};
  for (int i = 1; i < n; i++) {
    int run = atoi(lines[i]);
    assert_true(run >= 0 && run < 9);
    seen[run]++;
    double pre, mass;
    char status[16];
    assert_int_equal(sscanf(lines[i], "%*d,%lf,%lf,%15[a-z]", &pre, &mass, status), 3);
    /* the grid: precharge slowest, mass fastest */
    assert_near(pre, 0.2e6 + 0.3e6 * (run / 3), 1e-6);
    assert_near(mass, -50 + 150 * (run % 3), 1e-9);
    if (strcmp(status, "ok") == 0) {
      ok++;
    } else {
      failed++;
      assert_true(mass <= 0);
      assert_non_null(strstr(lines[i], "out of range")); /* the reason is kept */
    }
  }
  for (int r = 0; r < 9; r++) {
    assert_int_equal(seen[r], 1);
  }
  assert_int_equal(ok, 6);
  assert_int_equal(failed, 3);
  /* failed runs are rows like the others: a resume keeps them (they had a field too few
   * and were run again) */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary acc_b.precharge=0.2MPa:0.8MPa:3 --vary "
                         "payload.mass=-50kg:250kg:3 --out %s --resume --set scenario.duration=3s",
                         DDH_EXE, tu_model("prototype2"), path),
                   0);
  assert_non_null(strstr(out, "9 resumed"));
  /* the file exists: only --resume may touch it */
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s --vary payload.mass=1kg:2kg:2 --out %s",
                         DDH_EXE, tu_model("prototype2"), path),
                   1);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary payload.mass=1kg:2kg:2 --out %s --resume", DDH_EXE,
                         tu_model("prototype2"), path),
                   1);
  assert_non_null(strstr(out, "header differs"));
  unlink(path);
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s --vary payload.weight=1kg:2kg:2 --out %s",
                         DDH_EXE, tu_model("prototype2"), path),
                   2);
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s --vary payload.mass=1kg:2Pa:2 --out %s",
                         DDH_EXE, tu_model("prototype2"), path),
                   2);
}

static void test_resume(void **state) {
  (void)state;
  char full[256], part[256];
  tmpname(full, sizeof full, "full");
  tmpname(part, sizeof part, "part");
  const char *args = "--vary payload.mass=100kg:200kg:8 --set scenario.duration=3s";
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --jobs 2", DDH_EXE,
                         tu_model("prototype2"), args, full),
                   0);
  static char a[16][2048], b[16][2048];
  int na = read_lines(full, a, 16);
  assert_int_equal(na, 9);
  /* an interrupted sweep: header, three rows, half of a fourth */
  FILE *f = fopen(part, "w");
  fputs(a[0], f);
  for (int i = 1; i <= 3; i++) {
    fputs(a[i], f);
  }
  fwrite(a[4], 1, strlen(a[4]) / 2, f);
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --resume", DDH_EXE,
                         tu_model("prototype2"), args, part),
                   0);
  assert_non_null(strstr(out, "3 resumed"));
  int nb = read_lines(part, b, 16);
  assert_int_equal(nb, 9);
  /* every run once, with the same results as the uninterrupted sweep (wall time aside) */
  assert_same_rows(b, nb, a, na, "resumed");
  unlink(full);
  unlink(part);
}

/* a resume must be of the same sweep (13.8): another range, --set, --seed or a changed
 * model file is refused, not mixed in under the same run numbers; two resumes at once on
 * one file: one is refused, every run is in the file once */
static void test_resume_guards(void **state) {
  (void)state;
  char part[256], model[256];
  tmpname(part, sizeof part, "guard");
  snprintf(model, sizeof model, "/tmp/ddh-sweep-model-%d.yaml", (int)getpid());
  char *text = tu_slurp(tu_model("prototype2"));
  FILE *f = fopen(model, "w");
  fputs(text, f);
  fclose(f);
  const char *args = "--vary payload.mass=100kg:200kg:6 --set scenario.duration=2s";
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --jobs 2 --quiet", DDH_EXE,
                         model, args, part),
                   0);
  static char a[16][2048];
  int na = read_lines(part, a, 16);
  assert_int_equal(na, 7);
  /* keep the header and two rows: an interrupted sweep */
  f = fopen(part, "w");
  fputs(a[0], f);
  fputs(a[1], f);
  fputs(a[2], f);
  fclose(f);
  const char *other[] = {"--vary payload.mass=100kg:300kg:6 --set scenario.duration=2s",
                         "--vary payload.mass=100kg:200kg:6 --set scenario.duration=2.5s",
                         "--vary payload.mass=100kg:200kg:6 --set scenario.duration=2s --set payload.mass=120kg"};
  for (int k = 0; k < 3; k++) {
    assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --resume --quiet", DDH_EXE,
                           model, other[k], part),
                     1);
    assert_non_null(strstr(out, "another sweep"));
  }
  /* the same file name, another content */
  f = fopen(model, "a");
  fputs("# changed\n", f);
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --resume --quiet", DDH_EXE,
                         model, args, part),
                   1);
  assert_non_null(strstr(out, "another sweep"));
  f = fopen(model, "w");
  fputs(text, f);
  fclose(f);
  free(text);
  /* the file is as it was: header and two rows */
  static char b[64][2048];
  assert_int_equal(read_lines(part, b, 64), 3);
  /* a file locked by another writer (util-linux flock holds it for 2 s) */
  assert_int_equal(tu_sh(out, sizeof out,
                         "(flock %s sleep 2 >/dev/null 2>&1 &); sleep 0.3; "
                         "%s sweep %s %s --out %s --resume --quiet",
                         part, DDH_EXE, model, args, part),
                   1);
  assert_non_null(strstr(out, "another ddh sweep is writing"));
  assert_int_equal(tu_sh(out, sizeof out, "flock %s true", part), 0); /* wait for the lock */
  /* two resumes at once */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s %s --out %s --resume --quiet & "
                         "%s sweep %s %s --out %s --resume --quiet; wait",
                         DDH_EXE, model, args, part, DDH_EXE, model, args, part),
                   0);
  int nb = read_lines(part, b, 64);
  int seen[6] = {0};
  for (int i = 1; i < nb; i++) {
    int run = atoi(b[i]);
    assert_true(run >= 0 && run < 6);
    seen[run]++;
  }
  for (int r = 0; r < 6; r++) {
    if (seen[r] != 1) {
      fail_msg("run %d is in the file %d times (%s)", r, seen[r], out);
    }
  }
  printf("# two resumes at once: %d rows, each run once%s\n", nb - 1,
         strstr(out, "another ddh sweep is writing") ? "; one resume was refused (locked)" : "");
  unlink(part);
  unlink(model);
}

/* strict options (13.13): counts are whole numbers in range, nothing trails a range, a key
 * is varied once, the seed is a number */
static void test_strict_options(void **state) {
  (void)state;
  char path[256];
  tmpname(path, sizeof path, "strict");
  const char *bad[] = {
      "--vary payload.mass=100kg:200kg:1e9", "--vary payload.mass=100kg:200kg:2.5",
      "--vary payload.mass=100kg:200kg:4:7", "--vary payload.mass=100kg:200kg:0",
      "--vary payload.mass=100kg:200kg --random 1e12",
      "--vary payload.mass=100kg:200kg --random 3x",
      "--vary payload.mass=100kg:200kg:4 --random 5",
      "--vary payload.mass=100kg:200kg --random 5 --seed abc",
      "--vary payload.mass=100kg:200kg:2 --vary payload.mass=1kg:2kg:2",
      "--vary payload.mass=100kg:200kg:20000 --vary acc_b.precharge=1bar:2bar:20000",
  };
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    int rc = tu_sh(out, sizeof out, "%s sweep %s %s --out %s", DDH_EXE, tu_model("prototype2"),
                   bad[k], path);
    if (rc != 2) {
      fail_msg("%s: exit %d, expected a usage error: %s", bad[k], rc, out);
    }
    assert_int_equal(access(path, F_OK), -1); /* nothing written */
  }
  /* written as 1e1, a whole count is fine */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary payload.mass=100kg:200kg --random 2e0 --seed 7 "
                         "--set scenario.duration=1s --out %s --quiet",
                         DDH_EXE, tu_model("prototype2"), path),
                   0);
  unlink(path);
}

static void test_random(void **state) {
  (void)state;
  char p1[256], p2[256];
  tmpname(p1, sizeof p1, "r1");
  tmpname(p2, sizeof p2, "r2");
  const char *args = "--random 6 --seed 7 --vary payload.mass=100kg:200kg --vary "
                     "acc_b.precharge=0.3MPa:0.5MPa --set scenario.duration=2s";
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --jobs 2", DDH_EXE,
                         tu_model("prototype2"), args, p1),
                   0);
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --jobs 1", DDH_EXE,
                         tu_model("prototype2"), args, p2),
                   0);
  static char a[16][2048], b[16][2048];
  int na = read_lines(p1, a, 16), nb = read_lines(p2, b, 16);
  assert_int_equal(na, 7);
  assert_int_equal(nb, 7);
  double va[6][2] = {{0}}, vb[6][2] = {{0}};
  for (int i = 1; i < 7; i++) {
    int r;
    double m, p;
    sscanf(a[i], "%d,%lf,%lf", &r, &m, &p);
    va[r][0] = m, va[r][1] = p;
    sscanf(b[i], "%d,%lf,%lf", &r, &m, &p);
    vb[r][0] = m, vb[r][1] = p;
  }
  for (int r = 0; r < 6; r++) {
    assert_near(va[r][0], vb[r][0], 0); /* reproducible from the seed */
    assert_between(va[r][0], 100, 200);
    assert_between(va[r][1], 0.3e6, 0.5e6);
  }
  assert_true(va[0][0] != va[1][0]);
  unlink(p1);
  unlink(p2);
}

/* mpirun -n 2: the same rows as one process (wall time aside). OpenMPI keeps allocations
 * to process exit in libraries without frame pointers, which LeakSanitizer cannot attribute
 * (nor suppress): leak checking is off in the two ranks of this test only; every other test
 * runs under LeakSanitizer and the command under valgrind. */
static void test_mpi(void **state) {
  (void)state;
#ifndef DDH_MPIEXEC
  print_message("skipped: ddh was built without MPI (Debian libopenmpi-dev not installed)\n");
  skip();
#else
  char p1[256], p2[256];
  tmpname(p1, sizeof p1, "mpi");
  tmpname(p2, sizeof p2, "one");
  const char *args = "--vary payload.mass=100kg:200kg:6 --set scenario.duration=3s --jobs 1";
  int rc = tu_sh(out, sizeof out,
                 "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                 "ASAN_OPTIONS=detect_leaks=0 %s -n 2 --oversubscribe --mca btl self,vader "
                 "-x ASAN_OPTIONS %s sweep %s %s --out %s",
                 DDH_MPIEXEC, DDH_EXE, tu_model("prototype2"), args, p1);
  if (rc) {
    fail_msg("mpirun: %s", out);
  }
  assert_non_null(strstr(out, "x 2 ranks"));
  assert_int_equal(tu_sh(out, sizeof out, "%s sweep %s %s --out %s --quiet", DDH_EXE,
                         tu_model("prototype2"), args, p2),
                   0);
  static char a[16][2048], b[16][2048];
  int na = read_lines(p1, a, 16), nb = read_lines(p2, b, 16);
  assert_int_equal(na, 7);
  assert_int_equal(nb, 7);
  assert_same_rows(a, na, b, nb, "mpirun -n 2");
  unlink(p1);
  unlink(p2);
#endif
}

/* a machine's sweep: every node of bench/zones-16 (48 of them, beyond the 32 a sweep once
 * took) gets its two columns, in the header and in every row */
static void test_many_nodes(void **state) {
  (void)state;
  char path[256];
  tmpname(path, sizeof path, "nodes");
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s sweep %s --vary z16_payload.mass=100kg:200kg:2 --out %s --quiet",
                         DDH_EXE, tu_model("bench/zones-16"), path),
                   0);
  FILE *f = fopen(path, "r");
  assert_non_null(f);
  char *line = NULL;
  size_t cap = 0;
  int rows = 0, fields0 = -1;
  while (getline(&line, &cap, f) > 0) {
    int fields = 1;
    for (const char *c = line; *c; c++) {
      fields += *c == ',';
    }
    if (fields0 < 0) {
      fields0 = fields;
      assert_non_null(strstr(line, ",z16_line_c.p_min_Pa,z16_line_c.p_max_Pa,"));
    } else {
      assert_int_equal(fields, fields0);
      assert_non_null(strstr(line, ",ok,"));
      rows++;
    }
  }
  free(line);
  fclose(f);
  /* run, the varied key, status, 2 positions, 2 per node (16 x 3 lines and a motor's shaft),
   * 5 energies, steps, wall, error, id */
  assert_int_equal(fields0, 1 + 1 + 3 + 2 * 64 + 5 + 4);
  assert_int_equal(rows, 2);
  unlink(path);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_mpi),
      cmocka_unit_test(test_grid_and_failures),
      cmocka_unit_test(test_many_nodes),
      cmocka_unit_test(test_resume),
      cmocka_unit_test(test_resume_guards),
      cmocka_unit_test(test_strict_options),
      cmocka_unit_test(test_random),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
