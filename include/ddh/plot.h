/* plot.h - figures on cairo: time-series plots with stacked panels sharing the time axis,
 * and the Sankey diagram of an energy ledger. PNG, SVG or PDF by the file's extension,
 * written to a temporary file and renamed. */
#ifndef DDH_PLOT_H
#define DDH_PLOT_H

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

/* "Nice" axis ticks (1, 2 or 5 times a power of ten) covering [lo, hi] with at most
 * max_ticks ticks; writes them to ticks[cap] and returns how many (0 on bad input). */
int ddh_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int cap, double *step);
/* A tick label: the fewest decimals that tell ticks `step` apart, no "-0". */
void ddh_tick_label(double v, double step, char *buf, int n);

#define DDH_PLOT_LINES 8
typedef struct ddh_plot_line {
  const double *x, *y;
  int n;
  const char *label;
  int dashed; /* 1: drawn dashed (e.g. measurements) */
} ddh_plot_line;
typedef struct ddh_plot_panel {
  const char *ylabel; /* with its unit, e.g. "pressure [MPa]" */
  ddh_plot_line line[DDH_PLOT_LINES];
  int nlines;
} ddh_plot_panel;
/* The figure format of a path by its extension: 1 .svg, 2 .pdf, 3 .png, 0 none of them. */
int ddh_plot_format(const char *path);
/* Panels stacked over one shared x axis. width, height in pixels (points for SVG/PDF). */
ddh_status ddh_plot_panels(const char *path, const char *title, const char *xlabel,
                           const ddh_plot_panel *panels, int npanels, int width, int height,
                           ddh_error *err);

typedef struct ddh_sankey_band {
  const char *label;
  double value; /* [J] */
} ddh_sankey_band;
/* Input on the left, each loss branching off downwards in proportion, the useful output on
 * the right; every band labelled with its value and share of the input. */
ddh_status ddh_plot_sankey(const char *path, const char *title, const char *input_label,
                           double input, const ddh_sankey_band *losses, int nlosses,
                           const char *output_label, double output, int width, int height,
                           ddh_error *err);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
