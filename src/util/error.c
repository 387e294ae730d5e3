/* error.c - status strings (from the X-macro list in ddh.h), the error record, and the
 * "owner.key" splitting that overrides, parameters and inputs share. */
#include "internal.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ddh_status_string(ddh_status s) {
  switch (s) {
#define DDH_X_CASE(name, value, msg) \
  case name:                         \
    return msg;
    DDH_STATUS_LIST(DDH_X_CASE)
#undef DDH_X_CASE
  }
  return "unknown status";
}

const char *ddh_version(void) { return DDH_VERSION_STRING; }

ddh_status ddh_fail(ddh_error *err, ddh_status s, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
    err->status = s;
  }
  return s;
}

bool ddh_split_key(const char *text, char owner[DDH_NAME_MAX], const char **key) {
  const char *dot = text ? strchr(text, '.') : NULL;
  if (!dot || dot == text || (size_t)(dot - text) >= DDH_NAME_MAX) {
    return false;
  }
  memcpy(owner, text, (size_t)(dot - text));
  owner[dot - text] = 0;
  *key = dot + 1;
  return true;
}
