/* test_plot.c - figures: nice ticks over ranges from 1e-3 to 1e7, PNGs of the expected size
 * that are not blank, SVGs that parse, PDFs, the Sankey, and `ddh plot` from a run. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include <cairo.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static void test_ticks(void **state) {
  (void)state;
  const double scales[] = {1e-3, 1e-2, 0.1, 1, 10, 100, 1e3, 1e4, 1e5, 1e6, 1e7};
  const double spans[] = {0.37, 1.0, 2.9, 7.3, 10.0};
  const double offsets[] = {0.0, -0.5, 3.21, -12.0};
  int cases = 0;
  for (size_t a = 0; a < sizeof scales / sizeof scales[0]; a++) {
    for (size_t b = 0; b < sizeof spans / sizeof spans[0]; b++) {
      for (size_t c = 0; c < sizeof offsets / sizeof offsets[0]; c++) {
        for (int maxt = 3; maxt <= 9; maxt += 3) {
          double lo = offsets[c] * scales[a], hi = lo + spans[b] * scales[a];
          double t[64], step;
          int n = ddh_nice_ticks(lo, hi, maxt, t, 64, &step);
          cases++;
          assert_true(n >= 2 && n <= maxt + 1);
          assert_true(t[0] <= lo + 1e-9 * step && t[n - 1] >= hi - 1e-9 * step);
          /* the step is 1, 2 or 5 times a power of ten */
          double mant = step / pow(10.0, floor(log10(step) + 1e-12));
          assert_true(fabs(mant - 1) < 1e-9 || fabs(mant - 2) < 1e-9 || fabs(mant - 5) < 1e-9);
          /* labels tell the ticks apart (no two alike) and none is "-0" */
          char lab[64][32];
          for (int i = 0; i < n; i++) {
            ddh_tick_label(t[i], step, lab[i], 32);
            assert_true(strcmp(lab[i], "-0") != 0 && strncmp(lab[i], "-0.0", 4) != 0 ? 1
                        : atof(lab[i]) != 0);
            for (int j = 0; j < i; j++) {
              if (strcmp(lab[i], lab[j]) == 0) {
                fail_msg("range [%g, %g]: ticks %d and %d both read \"%s\"", lo, hi, i, j, lab[i]);
              }
            }
          }
        }
      }
    }
  }
  print_message("%d ranges from 1e-3 to 1e7\n", cases);
  /* labels do not overlap on an axis of 800 px at the figures' density (ddh_plot_panels
   * asks for at most one tick per 70 px), measured in the figures' font */
  cairo_surface_t *sf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 10, 10);
  cairo_t *cr = cairo_create(sf);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 10);
  int checked = 0;
  for (size_t a = 0; a < sizeof scales / sizeof scales[0]; a++) {
    for (size_t b = 0; b < sizeof spans / sizeof spans[0]; b++) {
      for (size_t c = 0; c < sizeof offsets / sizeof offsets[0]; c++) {
        double lo = offsets[c] * scales[a], hi = lo + spans[b] * scales[a];
        double t[64], step;
        int n = ddh_nice_ticks(lo, hi, 800 / 70, t, 64, &step);
        double px = 800.0 / (t[n - 1] - t[0]);
        for (int i = 1; i < n; i++) {
          char l0[32], l1[32];
          cairo_text_extents_t e0, e1;
          ddh_tick_label(t[i - 1], step, l0, 32);
          ddh_tick_label(t[i], step, l1, 32);
          cairo_text_extents(cr, l0, &e0);
          cairo_text_extents(cr, l1, &e1);
          double gap = (t[i] - t[i - 1]) * px - 0.5 * (e0.width + e1.width);
          if (gap < 2) {
            fail_msg("range [%g, %g]: labels \"%s\" and \"%s\" overlap (gap %.1f px)", lo, hi,
                     l0, l1, gap);
          }
          checked++;
        }
      }
    }
  }
  cairo_destroy(cr);
  cairo_surface_destroy(sf);
  print_message("%d neighbouring labels, none overlapping\n", checked);
  double t[8], step;
  assert_int_equal(ddh_nice_ticks(0, 10, 6, t, 8, &step), 6);
  assert_near(step, 2, 0);
  assert_int_equal(ddh_nice_ticks(NAN, 1, 5, t, 8, &step), 0);
  assert_true(ddh_nice_ticks(5, 5, 5, t, 8, &step) >= 2); /* a constant signal */
}

/* share of pixels that are not white */
static double ink(const char *png, int *w, int *h) {
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  *w = cairo_image_surface_get_width(s);
  *h = cairo_image_surface_get_height(s);
  cairo_surface_flush(s);
  const unsigned char *d = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  long dark = 0;
  for (int y = 0; y < *h; y++) {
    const uint32_t *row = (const uint32_t *)(d + (size_t)y * (size_t)stride);
    for (int x = 0; x < *w; x++) {
      dark += (row[x] & 0xffffff) != 0xffffff;
    }
  }
  cairo_surface_destroy(s);
  return (double)dark / ((double)*w * *h);
}

/* the height of the band's blue (0.20, 0.45, 0.75) in column x of a PNG [pixels] */
static int blue_height(const char *png, int x) {
  cairo_surface_t *s = cairo_image_surface_create_from_png(png);
  assert_int_equal(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  cairo_surface_flush(s);
  const unsigned char *d = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s), h = cairo_image_surface_get_height(s), n = 0;
  for (int y = 0; y < h; y++) {
    uint32_t px = ((const uint32_t *)(d + (size_t)y * (size_t)stride))[x];
    int r = (int)(px >> 16 & 0xff), g = (int)(px >> 8 & 0xff), b = (int)(px & 0xff);
    n += abs(r - 51) < 8 && abs(g - 115) < 8 && abs(b - 191) < 8;
  }
  cairo_surface_destroy(s);
  return n;
}

/* the Sankey is one band (12.19): as wide as the input where it starts, narrowed by each
 * loss, widened by energy coming back from storage, and as wide as the output where it
 * ends; the input block, the band and the output block had three different heights */
static void test_sankey_band(void **state) {
  (void)state;
  const char *png = "/tmp/ddh-test-sankey-band.png";
  ddh_error err = {0};
  ddh_sankey_band b[] = {{"machine", 10}, {"hydro-mechanical", 25}, {"stored", -5}};
  assert_int_equal(ddh_plot_sankey(png, "Sankey", "in", 100, b, 3, "out", 70, 900, 520, &err),
                   DDH_OK);
  /* layout: the input stub ends at x = 170, the band at x = 900 - 190 */
  int hin = blue_height(png, 160), hout = blue_height(png, 700);
  print_message("Sankey band: %d px at the input, %d px at the output (70 %% expected)\n", hin,
                hout);
  assert_true(hin > 100);
  assert_true(abs(hout - (int)(0.70 * hin + 0.5)) <= 2);
  unlink(png);
}

static void test_render(void **state) {
  (void)state;
  enum { N = 500 };
  static double x[N], y1[N], y2[N];
  for (int i = 0; i < N; i++) {
    x[i] = 0.02 * i;
    y1[i] = sin(x[i]);
    y2[i] = 1e6 * cos(0.5 * x[i]);
  }
  ddh_plot_panel p[2] = {{"[-]", {{x, y1, N, "sin", 0}}, 1},
                         {"[Pa]", {{x, y2, N, "cos", 0}, {x, y1, N, "dashed", 1}}, 2}};
  ddh_error err = {0};
  const char *png = "/tmp/ddh-test-plot.png", *svg = "/tmp/ddh-test-plot.svg",
             *pdf = "/tmp/ddh-test-plot.pdf";
  assert_int_equal(ddh_plot_panels(png, "title", "time [s]", p, 2, 800, 500, &err), DDH_OK);
  int w, h;
  double f = ink(png, &w, &h);
  assert_int_equal(w, 800);
  assert_int_equal(h, 500);
  print_message("panel PNG: %.1f %% of the pixels drawn\n", 100 * f);
  assert_true(f > 0.01 && f < 0.6);
  struct stat sb;
  assert_int_equal(stat(png, &sb), 0);
  assert_int_equal(sb.st_mode & 0777, 0644);
  assert_int_equal(ddh_plot_panels(svg, "title", "time [s]", p, 2, 800, 500, &err), DDH_OK);
  char out[4096];
  if (access("/usr/bin/python3", X_OK) == 0) {
    assert_int_equal(tu_sh(out, sizeof out,
                           "python3 -c 'import xml.dom.minidom,sys; "
                           "d=xml.dom.minidom.parse(sys.argv[1]); "
                           "assert d.documentElement.tagName==\"svg\"' %s", svg),
                     0);
  } else {
    FILE *fs = fopen(svg, "r");
    char head[256] = {0};
    assert_true(fread(head, 1, sizeof head - 1, fs) > 0);
    fclose(fs);
    assert_non_null(strstr(head, "<svg"));
  }
  assert_int_equal(ddh_plot_panels(pdf, NULL, "t", p, 2, 800, 500, &err), DDH_OK);
  FILE *fp = fopen(pdf, "rb");
  char magic[5] = {0};
  assert_int_equal(fread(magic, 1, 4, fp), 4);
  fclose(fp);
  assert_string_equal(magic, "%PDF");
  ddh_sankey_band b[] = {{"machine", 20.7}, {"hydro-mechanical", 33.4}};
  assert_int_equal(ddh_plot_sankey(png, "Sankey", "in", 100, b, 2, "out", 45.9, 900, 520, &err),
                   DDH_OK);
  f = ink(png, &w, &h);
  print_message("Sankey PNG: %.1f %% of the pixels drawn\n", 100 * f);
  assert_true(w == 900 && h == 520 && f > 0.05 && f < 0.8);
  /* refused: unknown extension, nothing written */
  assert_int_equal(ddh_plot_panels("/tmp/ddh-test-plot.gif", NULL, NULL, p, 2, 800, 500, &err),
                   DDH_ERR_ARG);
  assert_int_equal(access("/tmp/ddh-test-plot.gif", F_OK), -1);
  unlink(png);
  unlink(svg);
  unlink(pdf);
}

static void test_cli(void **state) {
  (void)state;
  char out[4096];
  const char *csv = "/tmp/ddh-test-plot-run.csv", *png = "/tmp/ddh-test-plot-run.png";
  assert_int_equal(tu_sh(out, sizeof out, "%s simulate %s --out %s --quiet --every 20ms", DDH_EXE,
                         tu_model("prototype2"), csv),
                   0);
  /* units converted on the fly: bar and rpm from the run's Pa and rad/s */
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s plot %s --panel motor.speed_rpm --panel line_b.p_bar,line_a.p_bar "
                         "--measured %s -o %s",
                         DDH_EXE, csv, csv, png),
                   0);
  int w, h;
  assert_true(ink(png, &w, &h) > 0.01);
  assert_int_equal(tu_sh(out, sizeof out, "%s plot %s --panel nosuch.p_bar -o %s", DDH_EXE, csv,
                         "/tmp/ddh-test-plot-none.png"),
                   1);
  assert_non_null(strstr(out, "nosuch.p_bar"));
  assert_int_equal(access("/tmp/ddh-test-plot-none.png", F_OK), -1);
  assert_int_equal(tu_sh(out, sizeof out, "%s energy %s --sankey %s", DDH_EXE,
                         tu_model("prototype1-fig14"), png),
                   0);
  assert_true(ink(png, &w, &h) > 0.05);
  /* measurements of other names and units (13.17): the columns the energy audit and the fit
   * read, mapped with --map as they do; a time in ms and a pressure in bar */
  const char *mes = "/tmp/ddh-test-plot-measured.csv", *svg = "/tmp/ddh-test-plot-measured.png";
  FILE *f = fopen(mes, "w");
  assert_non_null(f);
  fprintf(f, "t_ms,pB_bar,T\n");
  for (int k = 0; k <= 140; k++) {
    fprintf(f, "%d,%.4f,%.3f\n", 100 * k, 9.3 + 0.01 * k, 0.5);
  }
  fclose(f);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s plot %s --panel line_b.p_MPa --panel motor.torque_Nm -o %s", DDH_EXE,
                         csv, svg),
                   0);
  double alone = ink(svg, &w, &h);
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s plot %s --panel line_b.p_MPa --panel motor.torque_Nm --measured %s "
                         "--map time=t_ms:ms --map line_b.p_MPa=pB_bar:bar --map "
                         "motor.torque_Nm=T -o %s",
                         DDH_EXE, csv, mes, svg),
                   0);
  double with = ink(svg, &w, &h);
  print_message("plot ink: %.4f alone, %.4f with the measured overlay\n", alone, with);
  assert_true(with > alone * 1.05); /* two dashed lines and their legend entries */
  /* without the map the measured file's time is not found; a map of no panel's column */
  assert_int_equal(tu_sh(out, sizeof out, "%s plot %s --panel line_b.p_MPa --measured %s -o %s",
                         DDH_EXE, csv, mes, svg),
                   1);
  assert_non_null(strstr(out, "--map time=COLUMN"));
  assert_int_equal(tu_sh(out, sizeof out,
                         "%s plot %s --panel line_b.p_MPa --measured %s --map line_a.p_MPa=x -o %s",
                         DDH_EXE, csv, mes, svg),
                   2);
  unlink(mes);
  unlink(svg);
  unlink(csv);
  unlink(png);
}

/* every figure dir/NAME.png is at least 900 px wide and has something drawn on it */
static void drawn(const char *dir, const char *const *names, int n) {
  for (int i = 0; i < n; i++) {
    char path[256];
    snprintf(path, sizeof path, "%s/%s.png", dir, names[i]);
    int w, h;
    double f = ink(path, &w, &h);
    print_message("%s: %dx%d, %.1f %% drawn\n", names[i], w, h, 100 * f);
    assert_true(w >= 900 && f > 0.01);
  }
}

static void test_figures(void **state) {
  (void)state;
  char out[4096];
  char dir[] = "/tmp/ddh-test-figures-XXXXXX"; /* its own: suites may run side by side */
  assert_non_null(mkdtemp(dir));
  assert_int_equal(tu_sh(out, sizeof out, "rm -rf %s && %s figures %s -o %s", dir, DDH_EXE,
                         tu_model("prototype2"), dir),
                   0);
  assert_non_null(strstr(out, "6 figures"));
  const char *names[] = {"fig05-speed-torque-pressure", "fig08-leakage-cases", "fig11-flows",
                         "fig12-accumulator-b",         "fig13-pressures",     "fig14-sankey"};
  drawn(dir, names, 6);
  /* without an accumulator on the rod side, Fig 12 is skipped with a reason */
  assert_int_equal(tu_sh(out, sizeof out, "rm -rf %s && %s figures %s -o %s --format svg", dir,
                         DDH_EXE, tu_model("prototype1"), dir),
                   0);
  assert_non_null(strstr(out, "fig12: skipped"));
  assert_non_null(strstr(out, "5 figures"));
  tu_sh(out, sizeof out, "rm -rf %s", dir);
}

/* a machine gets its own figure set (power per zone and on the bus, storage and genset, the
 * Sankey), and its report the machine's energy table with them */
static void test_machine_figures(void **state) {
  (void)state;
  char out[4096];
  char dir[] = "/tmp/ddh-test-machine-figures-XXXXXX";
  assert_non_null(mkdtemp(dir));
  assert_int_equal(tu_sh(out, sizeof out, "rm -rf %s && %s figures %s -o %s", dir, DDH_EXE,
                         tu_model("zonal-two-axes-genset"), dir),
                   0);
  assert_non_null(strstr(out, "3 figures"));
  const char *names[] = {"machine-power", "machine-storage", "machine-sankey"};
  drawn(dir, names, 3);
  char html[64];
  snprintf(html, sizeof html, "%s/report.html", dir);
  assert_int_equal(tu_sh(out, sizeof out, "%s report %s -o %s", DDH_EXE,
                         tu_model("zonal-two-axes"), html),
                   0);
  assert_non_null(strstr(out, "report with 3 figures"));
  char *text = tu_slurp(html);
  assert_non_null(strstr(text, "<h2>Machine energy</h2>"));
  assert_non_null(strstr(text, "zone of arm_cylinder"));
  free(text);
  unlink(html);
  /* a conventional machine (no DDH unit, no electric drive): its storage (the engine's fuel
   * rate and speed) and its Sankey, no power-per-drive figure */
  assert_int_equal(tu_sh(out, sizeof out, "rm -rf %s && %s figures %s -o %s", dir, DDH_EXE,
                         tu_model("excavator-ls"), dir),
                   0);
  assert_non_null(strstr(out, "2 figures"));
  const char *ls_names[] = {"machine-storage", "machine-sankey"};
  drawn(dir, ls_names, 2);
  /* with --compare, a section on the machine against another, and its figure: the saving
   * it shows is ddh compare's */
  assert_int_equal(tu_sh(out, sizeof out, "%s report %s --compare %s -o %s", DDH_EXE,
                         tu_model("two-zones-bus"), tu_model("zonal-two-axes"), html),
                   0);
  assert_non_null(strstr(out, "report with 3 figures")); /* its 2 machine figures, 1 compared */
  text = tu_slurp(html);
  const char *sec = strstr(text, "<h2>Against ");
  assert_non_null(sec);
  assert_non_null(strstr(sec, "<td class=\"l\">saving of B against A [%]</td><td>-</td><td>"));
  const char *cellp = "saving of B against A [%]</td><td>-</td><td>";
  double shown = atof(strstr(sec, cellp) + strlen(cellp));
  assert_non_null(strstr(sec, "id=\"cmp-")); /* the figure, its ids its own */
  assert_non_null(strstr(sec, "z1_cylinder took [kJ]"));
  free(text);
  unlink(html);
  char js[8192];
  assert_int_equal(tu_sh(js, sizeof js, "%s compare %s %s --json", DDH_EXE,
                         tu_model("two-zones-bus"), tu_model("zonal-two-axes")),
                   0);
  double sav = atof(strstr(js, "\"saving_percent\": ") + 18);
  print_message("report --compare: saving %.1f %% (compare: %.3f %%)\n", shown, sav);
  assert_near(shown, sav, 0.05 + 1e-9);
  /* an other model that does not load: an error, and no report */
  assert_int_equal(tu_sh(out, sizeof out, "%s report %s --compare %s/nosuch.yaml -o %s", DDH_EXE,
                         tu_model("two-zones-bus"), dir, html),
                   1);
  assert_true(access(html, F_OK) != 0);
  tu_sh(out, sizeof out, "rm -rf %s", dir);
}

/* the report: self-contained, and a browser renders it */
static void test_report(void **state) {
  (void)state;
  char out[4096];
  char dir[] = "/tmp/ddh-test-report-XXXXXX", html[64], shot[64];
  assert_non_null(mkdtemp(dir));
  snprintf(html, sizeof html, "%s/report.html", dir);
  snprintf(shot, sizeof shot, "%s/report.png", dir);
  assert_int_equal(tu_sh(out, sizeof out, "%s report %s -o %s", DDH_EXE, tu_model("prototype2"),
                         html),
                   0);
  char *doc = tu_slurp(html);
  int svgs = 0;
  for (const char *p = doc; (p = strstr(p, "<svg")); p++) {
    svgs++;
  }
  assert_int_equal(svgs, 6);
  assert_null(strstr(doc, "<script"));
  assert_null(strstr(doc, "<link"));
  assert_null(strstr(doc, "src=\"http"));
  assert_non_null(strstr(doc, "Leakage lines"));
  assert_non_null(strstr(doc, "within limits") ? strstr(doc, "within limits") : strstr(doc, ">ok<"));
  /* ids are unique across the inlined figures (cairo names glyphs alike in each SVG) */
  assert_non_null(strstr(doc, "id=\"f5-"));
  free(doc);
  if (access("/usr/bin/chromium", X_OK) != 0) {
    print_message("skipped: Chromium is not installed (Debian package chromium)\n");
    unlink(html);
    rmdir(dir);
    skip();
  }
  int rc = tu_sh(out, sizeof out,
                 "timeout 120 /usr/bin/chromium --headless "
                 "--no-sandbox --disable-gpu --no-first-run --disable-background-networking "
                 "--disable-component-update --disable-sync --user-data-dir=%s/chromium "
                 "--window-size=1100,3000 --screenshot=%s file://%s",
                 dir, shot, html);
  if (rc != 0) {
    fail_msg("chromium: %s", out);
  }
  int w, h;
  double fr = ink(shot, &w, &h);
  print_message("report rendered by Chromium: %dx%d, %.1f %% drawn\n", w, h, 100 * fr);
  assert_true(w == 1100 && h == 3000 && fr > 0.03);
  tu_sh(out, sizeof out, "rm -rf %s", dir);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_report),
      cmocka_unit_test(test_figures),
      cmocka_unit_test(test_ticks),
      cmocka_unit_test(test_render),
      cmocka_unit_test(test_sankey_band),
      cmocka_unit_test(test_machine_figures),
      cmocka_unit_test(test_cli),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
