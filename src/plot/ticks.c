/* ticks.c - nice axis ticks: the step is 1, 2 or 5 times a power of ten, the smallest such
 * step that covers the range with at most max_ticks ticks (after Heckbert, "Nice numbers for
 * graph labels", Graphics Gems, 1990). */
#include "internal.h"

#include <stdio.h>
#include <string.h>

int ddh_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int cap, double *step) {
  if (!isfinite(lo) || !isfinite(hi) || max_ticks < 2 || cap < 2) {
    return 0;
  }
  if (hi < lo) {
    double t = lo;
    lo = hi;
    hi = t;
  }
  if (hi - lo < 1e-12 * (fabs(lo) + fabs(hi)) || hi == lo) {
    double pad = lo != 0 ? 0.05 * fabs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  double span = hi - lo;
  double raw = span / (max_ticks - 1);
  double mag = pow(10.0, floor(log10(raw)));
  static const double mult[] = {1, 2, 5, 10, 20};
  double s = mag * 10;
  for (int i = 0; i < 5; i++) {
    double cand = mult[i] * mag;
    double first = floor(lo / cand) * cand, last = ceil(hi / cand) * cand;
    if ((last - first) / cand + 1 <= max_ticks + 1e-9) {
      s = cand;
      break;
    }
  }
  double first = floor(lo / s + 1e-9) * s;
  int n = 0;
  for (double v = first; v <= hi + 1e-9 * s && n < cap; v = first + n * s) {
    ticks[n++] = fabs(v) < 1e-12 * s ? 0.0 : v;
  }
  /* the last tick at or above hi, so the ticks cover the range */
  if (n < cap && ticks[n - 1] < hi - 1e-9 * s) {
    ticks[n] = first + n * s;
    n++;
  }
  if (step) {
    *step = s;
  }
  return n;
}

void ddh_tick_label(double v, double step, char *buf, int n) {
  int dec = step >= 1 ? 0 : (int)ceil(-log10(step) - 1e-9);
  dec = dec > 12 ? 12 : dec;
  double av = fabs(v);
  if ((av >= 1e6 || (av > 0 && av < 1e-4)) && step > 0) {
    /* enough significant digits to show the step's decade */
    int digits = (int)floor(log10(av)) - (int)floor(log10(step) + 1e-9) + 1;
    ddh_format_number(buf, (size_t)n, v, digits < 2 ? 2 : (digits > 15 ? 15 : digits));
  } else {
    double r = pow(10.0, dec);
    ddh_format_fixed(buf, (size_t)n, round(v * r) / r == 0.0 ? 0.0 : v, dec);
  }
}
