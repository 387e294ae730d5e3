/* figure.c - drawing with cairo: stacked time-series panels over a shared time axis (nice
 * ticks, grid, units in the labels, legends) and the Sankey diagram of an energy ledger.
 * The surface follows the file's extension (.png, .svg, .pdf); the figure is streamed into
 * an outfile (include/ddh/outfile.h), which replaces the target only when complete. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct canvas {
  cairo_surface_t *surface;
  cairo_t *cr;
  ddh_outfile *of;
  int png;
} canvas;

static cairo_status_t canvas_write(void *closure, const unsigned char *data, unsigned int n) {
  FILE *f = ddh_outfile_stream(closure);
  return fwrite(data, 1, n, f) == n ? CAIRO_STATUS_SUCCESS : CAIRO_STATUS_WRITE_ERROR;
}

int ddh_plot_format(const char *path) {
  const char *ext = path ? strrchr(path, '.') : NULL;
  static const char *const exts[] = {".svg", ".pdf", ".png"};
  for (int k = 0; ext && k < 3; k++) {
    if (strcmp(ext, exts[k]) == 0) {
      return k + 1;
    }
  }
  return 0;
}

static ddh_status canvas_open(canvas *c, const char *path, int w, int h, ddh_error *err) {
  memset(c, 0, sizeof *c);
  int kind = ddh_plot_format(path);
  if (!kind) {
    return ddh_fail(err, DDH_ERR_ARG, "%s: a figure is .png, .svg or .pdf", path);
  }
  ddh_status st = ddh_outfile_open(path, &c->of, err);
  if (st) {
    return st;
  }
  if (kind == 1) {
    c->surface = cairo_svg_surface_create_for_stream(canvas_write, c->of, w, h);
  } else if (kind == 2) {
    c->surface = cairo_pdf_surface_create_for_stream(canvas_write, c->of, w, h);
  } else {
    c->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
    c->png = 1;
  }
  if (cairo_surface_status(c->surface) != CAIRO_STATUS_SUCCESS) {
    st = ddh_fail(err, DDH_ERR_IO, "%s: cairo: %s", path,
                  cairo_status_to_string(cairo_surface_status(c->surface)));
    cairo_surface_destroy(c->surface);
    ddh_outfile_abort(c->of);
    return st;
  }
  c->cr = cairo_create(c->surface);
  cairo_set_source_rgb(c->cr, 1, 1, 1);
  cairo_paint(c->cr);
  cairo_select_font_face(c->cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  return DDH_OK;
}

static ddh_status canvas_close(canvas *c, const char *path, ddh_error *err) {
  cairo_status_t st = cairo_status(c->cr);
  cairo_destroy(c->cr);
  if (c->png && st == CAIRO_STATUS_SUCCESS) {
    st = cairo_surface_write_to_png_stream(c->surface, canvas_write, c->of);
  }
  cairo_surface_finish(c->surface);
  if (st == CAIRO_STATUS_SUCCESS) {
    st = cairo_surface_status(c->surface);
  }
  cairo_surface_destroy(c->surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    ddh_outfile_abort(c->of);
    return ddh_fail(err, DDH_ERR_IO, "%s: writing the figure failed: %s", path,
                    cairo_status_to_string(st));
  }
  return ddh_outfile_commit(c->of, err);
}

static void text(cairo_t *cr, double x, double y, const char *s, double size, double ax,
                 double ay) {
  cairo_text_extents_t e;
  cairo_set_font_size(cr, size);
  cairo_text_extents(cr, s, &e);
  cairo_move_to(cr, x - ax * e.width - e.x_bearing, y + ay * e.height);
  cairo_show_text(cr, s);
}

static const double palette[][3] = {{0.00, 0.35, 0.70}, {0.85, 0.33, 0.10}, {0.20, 0.60, 0.20},
                                    {0.55, 0.25, 0.65}, {0.90, 0.60, 0.00}, {0.30, 0.30, 0.30},
                                    {0.00, 0.60, 0.60}, {0.80, 0.10, 0.45}};

ddh_status ddh_plot_panels(const char *path, const char *title, const char *xlabel,
                           const ddh_plot_panel *panels, int np, int w, int h, ddh_error *err) {
  if (!path || !panels || np < 1 || np > 12 || w < 200 || h < 100 * np) {
    return ddh_fail(err, DDH_ERR_ARG, "plot: 1..12 panels, at least 200 x 100 per panel");
  }
  /* the shared x range */
  double x0 = INFINITY, x1 = -INFINITY;
  for (int p = 0; p < np; p++) {
    for (int l = 0; l < panels[p].nlines; l++) {
      const ddh_plot_line *ln = &panels[p].line[l];
      for (int i = 0; i < ln->n; i++) {
        if (isfinite(ln->x[i])) {
          x0 = ln->x[i] < x0 ? ln->x[i] : x0;
          x1 = ln->x[i] > x1 ? ln->x[i] : x1;
        }
      }
    }
  }
  if (!(x1 >= x0)) {
    return ddh_fail(err, DDH_ERR_ARG, "plot: no finite data to draw");
  }
  canvas cv;
  ddh_status st = canvas_open(&cv, path, w, h, err);
  if (st) {
    return st;
  }
  cairo_t *cr = cv.cr;
  const double left = 78, right = 18, top = title ? 36 : 14, bottom = 46, gap = 14;
  double ph = (h - top - bottom - gap * (np - 1)) / np, pw = w - left - right;
  double xt[64], xs;
  int nxt = ddh_nice_ticks(x0, x1, (int)(pw / 70) < 2 ? 2 : (int)(pw / 70), xt, 64, &xs);
  double xa = xt[0], xb = xt[nxt - 1];
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (title) {
    text(cr, w / 2.0, 22, title, 15, 0.5, 0.0);
  }
  for (int p = 0; p < np; p++) {
    const ddh_plot_panel *pn = &panels[p];
    double py = top + p * (ph + gap);
    double y0 = INFINITY, y1 = -INFINITY;
    for (int l = 0; l < pn->nlines; l++) {
      for (int i = 0; i < pn->line[l].n; i++) {
        double v = pn->line[l].y[i];
        if (isfinite(v)) {
          y0 = v < y0 ? v : y0;
          y1 = v > y1 ? v : y1;
        }
      }
    }
    if (!(y1 >= y0)) {
      y0 = 0, y1 = 1;
    }
    double yt[64], ys;
    int nyt = ddh_nice_ticks(y0, y1, (int)(ph / 28) < 2 ? 2 : (int)(ph / 28), yt, 64, &ys);
    double ya = yt[0], yb = yt[nyt - 1];
#define MX(v) (left + ((v) - xa) / (xb - xa) * pw)
#define MY(v) (py + ph - ((v) - ya) / (yb - ya) * ph)
    /* grid and ticks */
    cairo_set_line_width(cr, 0.6);
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    for (int i = 0; i < nxt; i++) {
      cairo_move_to(cr, MX(xt[i]), py);
      cairo_line_to(cr, MX(xt[i]), py + ph);
    }
    for (int i = 0; i < nyt; i++) {
      cairo_move_to(cr, left, MY(yt[i]));
      cairo_line_to(cr, left + pw, MY(yt[i]));
    }
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, left, py, pw, ph);
    cairo_stroke(cr);
    char lab[64];
    for (int i = 0; i < nyt; i++) {
      ddh_tick_label(yt[i], ys, lab, sizeof lab);
      text(cr, left - 6, MY(yt[i]), lab, 10, 1.0, 0.5);
    }
    if (p == np - 1) {
      for (int i = 0; i < nxt; i++) {
        ddh_tick_label(xt[i], xs, lab, sizeof lab);
        text(cr, MX(xt[i]), py + ph + 6, lab, 10, 0.5, 1.0);
      }
      if (xlabel) {
        text(cr, left + pw / 2, py + ph + 34, xlabel, 12, 0.5, 0.0);
      }
    }
    if (pn->ylabel) {
      cairo_save(cr);
      cairo_translate(cr, 16, py + ph / 2);
      cairo_rotate(cr, -DDH_PI / 2);
      text(cr, 0, 0, pn->ylabel, 12, 0.5, 0.5);
      cairo_restore(cr);
    }
    /* the lines, clipped to the panel */
    cairo_save(cr);
    cairo_rectangle(cr, left, py, pw, ph);
    cairo_clip(cr);
    cairo_set_line_width(cr, 1.6);
    for (int l = 0; l < pn->nlines; l++) {
      const ddh_plot_line *ln = &pn->line[l];
      const double *c = palette[l % 8];
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      double dash[] = {6.0, 4.0};
      cairo_set_dash(cr, dash, ln->dashed ? 2 : 0, 0);
      int pen = 0;
      for (int i = 0; i < ln->n; i++) {
        if (!isfinite(ln->x[i]) || !isfinite(ln->y[i])) {
          pen = 0;
          continue;
        }
        if (pen) {
          cairo_line_to(cr, MX(ln->x[i]), MY(ln->y[i]));
        } else {
          cairo_move_to(cr, MX(ln->x[i]), MY(ln->y[i]));
          pen = 1;
        }
      }
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, NULL, 0, 0);
    cairo_restore(cr);
    /* legend, top right */
    double lx = left + pw - 8, ly = py + 8;
    double lw = 0;
    cairo_set_font_size(cr, 10);
    for (int l = 0; l < pn->nlines; l++) {
      cairo_text_extents_t e;
      cairo_text_extents(cr, pn->line[l].label ? pn->line[l].label : "", &e);
      lw = e.width > lw ? e.width : lw;
    }
    if (pn->nlines > 0) {
      cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
      cairo_rectangle(cr, lx - lw - 34, ly, lw + 34, 14.0 * pn->nlines + 6);
      cairo_fill(cr);
      for (int l = 0; l < pn->nlines; l++) {
        const double *c = palette[l % 8];
        double yy = ly + 10 + 14.0 * l;
        cairo_set_source_rgb(cr, c[0], c[1], c[2]);
        cairo_set_line_width(cr, 2);
        cairo_move_to(cr, lx - lw - 28, yy);
        cairo_line_to(cr, lx - lw - 8, yy);
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0, 0, 0);
        text(cr, lx - lw - 4, yy, pn->line[l].label ? pn->line[l].label : "", 10, 0.0, 0.4);
      }
    }
#undef MX
#undef MY
  }
  return canvas_close(&cv, path, err);
}

ddh_status ddh_plot_sankey(const char *path, const char *title, const char *input_label,
                           double input, const ddh_sankey_band *loss, int nl,
                           const char *output_label, double output, int w, int h,
                           ddh_error *err) {
  if (!path || !(input > 0) || nl < 0 || nl > 16 || w < 300 || h < 200) {
    return ddh_fail(err, DDH_ERR_ARG, "sankey: a positive input, at most 16 losses, 300 x 200");
  }
  canvas cv;
  ddh_status st = canvas_open(&cv, path, w, h, err);
  if (st) {
    return st;
  }
  cairo_t *cr = cv.cr;
  /* One band, its width the energy at every point (top edge straight): it starts as wide
   * as the input, narrows where each loss leaves it (downwards), widens where energy comes
   * back into it (a negative loss: taken from storage, from below), and ends as wide as
   * what is left, the output. The labels stand outside the band. */
  const double top = title ? 50 : 20, left = 170, right = 190;
  double total_in = input;
  for (int i = 0; i < nl; i++) {
    total_in += loss[i].value < 0 ? -loss[i].value : 0.0;
  }
  double scale = 0.38 * h / total_in; /* pixels per joule */
  double y = top + 10, x = left, xend = w - right;
  int shown = 0;
  for (int i = 0; i < nl; i++) {
    shown += loss[i].value != 0;
  }
  double stepx = (xend - left) / (shown + 1);
  char lab[160], num[40], j[40];
  cairo_set_source_rgb(cr, 0, 0, 0);
  if (title) {
    text(cr, w / 2.0, 26, title, 15, 0.5, 0.0);
  }
  static const double blue[3] = {0.20, 0.45, 0.75};
  double flow = input * scale;
  /* the input: a short stub of the band, its label to the left */
  cairo_set_source_rgb(cr, blue[0], blue[1], blue[2]);
  cairo_rectangle(cr, left - 30, y, 30, flow);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  ddh_format_fixed(num, sizeof num, input, 0);
  text(cr, left - 36, y + flow / 2 - 8, input_label ? input_label : "input", 11, 1.0, 0.5);
  snprintf(lab, sizeof lab, "%s J (100 %%)", num);
  text(cr, left - 36, y + flow / 2 + 8, lab, 11, 1.0, 0.5);
  const double below = h - 90; /* where the branches end; labels in two staggered rows */
  int k = 0;
  for (int i = 0; i < nl; i++) {
    if (loss[i].value == 0) {
      continue;
    }
    double t = fabs(loss[i].value) * scale;
    double xa = x, xb = left + stepx * (k + 1);
    bool gain = loss[i].value < 0;
    /* the band up to the next event: narrowed from where a loss peels off (xa), widened
     * where a gain has joined (xb) */
    double after = gain ? flow + t : flow - t;
    double seg = gain ? flow : after;
    cairo_set_source_rgb(cr, blue[0], blue[1], blue[2]);
    cairo_rectangle(cr, xa, y, xb - xa + (gain ? 0.5 : 0), seg > 0 ? seg : 0);
    cairo_fill(cr);
    const double *c = palette[(k + 1) % 8];
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    double bend = xb - xa;
    if (!gain) {
      /* a loss leaves the bottom of the band, bending down to the right */
      double y0 = y + flow - t, y1 = y + flow, drop = below - y1;
      cairo_move_to(cr, xa, y0);
      cairo_curve_to(cr, xa + 0.55 * bend, y0, xb, y0 + 0.45 * (y1 + drop - y0), xb, y1 + drop);
      cairo_line_to(cr, xb - t, y1 + drop);
      cairo_curve_to(cr, xb - t, y1 + 0.45 * drop, xa + 0.55 * (bend - t), y1, xa, y1);
      cairo_close_path(cr);
    } else {
      /* energy coming back rises from below (at mid-segment) and joins the bottom of the
       * band at xb, bending right */
      double y0 = y + flow, y1 = y + flow + t, rise = below - y1;
      double xm = xa + 0.5 * bend - 0.5 * t, run = xb - xm;
      cairo_move_to(cr, xm, y1 + rise);
      cairo_line_to(cr, xm + t, y1 + rise);
      cairo_curve_to(cr, xm + t, y1 + 0.45 * rise, xb - 0.55 * (run - t), y0, xb, y0);
      cairo_line_to(cr, xb, y1);
      cairo_curve_to(cr, xb - 0.55 * run, y1, xm, y1 + 0.45 * rise, xm, y1 + rise);
      cairo_close_path(cr);
    }
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    double lx = gain ? xa + 0.5 * bend : xb - t / 2, ly = below + (k % 2 ? 44 : 14);
    ddh_format_fixed(num, sizeof num, 100.0 * loss[i].value / input, 1);
    text(cr, lx, ly, loss[i].label, 10, 0.5, 0.5);
    ddh_format_fixed(j, sizeof j, loss[i].value, 0);
    snprintf(lab, sizeof lab, "%s J (%s %%)", j, num);
    text(cr, lx, ly + 14, lab, 10, 0.5, 0.5);
    flow = after > 0 ? after : 0;
    x = xb;
    k++;
  }
  /* what is left runs out to the right: the output, its label beside it */
  cairo_set_source_rgb(cr, blue[0], blue[1], blue[2]);
  cairo_rectangle(cr, x, y, xend - x, flow);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0.15, 0.55, 0.25);
  cairo_move_to(cr, xend, y);
  cairo_line_to(cr, xend + 24, y + flow / 2);
  cairo_line_to(cr, xend, y + flow);
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  ddh_format_fixed(num, sizeof num, 100.0 * output / input, 1);
  ddh_format_fixed(j, sizeof j, output, 0);
  text(cr, xend + 30, y + flow / 2 - 8, output_label ? output_label : "output", 11, 0.0, 0.5);
  snprintf(lab, sizeof lab, "%s J (%s %%)", j, num);
  text(cr, xend + 30, y + flow / 2 + 8, lab, 11, 0.0, 0.5);
  return canvas_close(&cv, path, err);
}
