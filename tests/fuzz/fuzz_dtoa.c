/* fuzz_dtoa.c - libFuzzer target for the CSV's numbers (src/util/dtoa.c): the input is read
 * as doubles, 8 bytes each (any bit pattern: subnormals, powers of two, NaNs, infinities).
 * Each must be written as at most 25 characters that strtod reads back to the same bits
 * (a NaN as "nan"), with no more significant digits than the fewest of printf's %.*g that
 * read back; and the row writer (ddh_dtoa_fields) must write the same fields, a NaN as an
 * empty one. A failure aborts.
 *   make fuzz */
#include "base.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { MAXN = 64 };

/* significant digits of a decimal string: from the first non-zero digit to the last */
static int significant(const char *s) {
  int n = 0, zeros = 0;
  bool started = false;
  for (; *s && *s != 'e'; s++) {
    if (*s < '0' || *s > '9') {
      continue;
    }
    if (*s != '0') {
      started = true;
      n += zeros + 1;
      zeros = 0;
    } else if (started) {
      zeros++;
    }
  }
  return n > 0 ? n : 1;
}

static int shortest_printf(double v) {
  char b[64];
  for (int p = 1; p <= 17; p++) {
    snprintf(b, sizeof b, "%.*g", p, v);
    double back = strtod(b, NULL);
    if (memcmp(&back, &v, sizeof v) == 0) {
      return p;
    }
  }
  return 17;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  double v[MAXN];
  int n = (int)(size / sizeof(double));
  n = n > MAXN ? MAXN : n;
  memcpy(v, data, (size_t)n * sizeof(double));
  char one[DDH_DTOA_MAX], row[MAXN * 26 + DDH_DTOA_MAX], want[MAXN * 26 + DDH_DTOA_MAX];
  char *w = want;
  for (int i = 0; i < n; i++) {
    int len = ddh_dtoa(v[i], one);
    if (len != (int)strlen(one) || len > 25) {
      abort();
    }
    if (isnan(v[i])) {
      if (strcmp(one, "nan") != 0) {
        abort();
      }
    } else {
      double back = strtod(one, NULL);
      if (memcmp(&back, &v[i], sizeof back) != 0) {
        abort();
      }
      if (isfinite(v[i]) && v[i] != 0.0 && significant(one) > shortest_printf(v[i])) {
        abort();
      }
    }
    if (i > 0) {
      *w++ = ',';
    }
    if (!isnan(v[i])) {
      memcpy(w, one, (size_t)len);
      w += len;
    }
  }
  *w = '\0';
  int len = ddh_dtoa_fields(v, n, row);
  if (len != (int)(w - want) || strcmp(row, want) != 0) {
    abort();
  }
  return 0;
}
