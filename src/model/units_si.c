/* units_si.c - the unit layer of the FMU binary: SI numbers only. An exported FMU carries
 * its model with every value converted to a bare SI number (ddh_spec_write_si), so its
 * binary needs no unit database and stays free of UDUNITS-2 and its XML files. A value
 * with a unit is refused with a message that says so. Same interface as units.c. */
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct ddh_units {
  int unused;
};

ddh_status ddh_units_create(ddh_units **out, ddh_error *err) {
  *out = calloc(1, sizeof **out);
  return *out ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
}

void ddh_units_free(ddh_units *u) { free(u); }

bool ddh_units_to_si(ddh_units *u, const char *text, const char *si_unit, bool angle,
                     double *out, char *why, size_t nwhy) {
  (void)u;
  (void)si_unit;
  (void)angle;
  const char *end = NULL;
  double v;
  if (!text || !ddh_parse_number(text, &v, &end)) {
    snprintf(why, nwhy, "not a number");
    return false;
  }
  while (*end == ' ' || *end == '\t') {
    end++;
  }
  if (*end) {
    snprintf(why, nwhy, "units are not read here: give the bare SI number");
    return false;
  }
  if (!isfinite(v)) {
    snprintf(why, nwhy, "not finite");
    return false;
  }
  *out = v;
  return true;
}

bool ddh_units_from_si(ddh_units *u, double v, const char *si_unit, const char *to,
                       double *out) {
  (void)u;
  if (!to || !to[0] || strcmp(si_unit, to) == 0) {
    *out = v;
    return true;
  }
  return false;
}

ddh_status ddh_parse_quantity(const char *text, const char *si_unit, double *out,
                              ddh_error *err) {
  char why[128];
  if (!ddh_units_to_si(NULL, text, si_unit, false, out, why, sizeof why)) {
    return ddh_fail(err, DDH_ERR_UNIT, "\"%s\": %s", text ? text : "", why);
  }
  return DDH_OK;
}

ddh_status ddh_convert(double v, const char *from, const char *to, double *out) {
  return ddh_units_from_si(NULL, v, from, to, out) ? DDH_OK : DDH_ERR_UNIT;
}
