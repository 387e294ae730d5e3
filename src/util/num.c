/* num.c - locale-independent number parsing and printing. The C library's strtod and
 * printf follow LC_NUMERIC, which a host program may have set to a comma locale; these
 * switch the calling thread to the C locale for the duration of the call. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool ddh_parse_number(const char *s, double *v, const char **end) {
  locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c ? uselocale(c) : (locale_t)0;
  char *e = NULL;
  double x = strtod(s, &e);
  if (c) {
    uselocale(old);
    freelocale(c);
  }
  if (e == s) {
    return false;
  }
  /* strtod accepts "inf", "nan" and hex floats; model files may not */
  for (const char *p = s; p < e; p++) {
    char ch = *p;
    if (!((ch >= '0' && ch <= '9') || ch == '.' || ch == 'e' || ch == 'E' || ch == '+' ||
          ch == '-' || ch == ' ' || ch == '\t')) {
      return false;
    }
  }
  *v = x;
  if (end) {
    *end = e;
  }
  return true;
}

/* printf of one number with a precision, in the C locale */
static void format_c(char *buf, size_t n, const char *fmt, int precision, double v) {
  locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c ? uselocale(c) : (locale_t)0;
  snprintf(buf, n, fmt, precision, v);
  if (c) {
    uselocale(old);
    freelocale(c);
  }
}

void ddh_format_number(char *buf, size_t n, double v, int digits) {
  format_c(buf, n, "%.*g", digits, v);
}

void ddh_format_fixed(char *buf, size_t n, double v, int decimals) {
  format_c(buf, n, "%.*f", decimals, v);
  /* a value that rounds to zero is "0.0", not "-0.0" */
  if (buf[0] == '-' && strspn(buf + 1, "0.") == strlen(buf + 1)) {
    memmove(buf, buf + 1, strlen(buf));
  }
}
