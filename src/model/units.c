/* units.c - values with units at the edges, SI inside. UDUNITS-2 parses and converts;
 * ddh adds the aliases fluid-power people write (rev, Nm, cc, deg). A bare number is SI.
 * Because UDUNITS treats the radian as dimensionless, "11 cm3" would silently convert to
 * m^3/rad; quantities per angle therefore must name their angle unit (rev, rad, rpm).
 * UDUNITS-2 is not thread-safe (its prefix maps and error handler are process-global), so
 * every call into it holds units_lock; the unit database is read once per process and
 * shared (the only static state in ddh, guarding and caching the library's). Only loading
 * and compiling touch units; simulations run in parallel freely. */
#include "internal.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <udunits2.h>

static pthread_mutex_t units_lock = PTHREAD_MUTEX_INITIALIZER;

struct ddh_units {
  ut_system *sys;
};

static bool alias(ut_system *sys, const char *name, const char *def) {
  ut_unit *u = ut_parse(sys, def, UT_ASCII);
  if (!u) {
    return false;
  }
  ut_status st = ut_map_symbol_to_unit(name, UT_ASCII, u);
  ut_free(u);
  return st == UT_SUCCESS;
}

/* The unit database, read once per process (reading its XML files costs ~25 ms, which
 * every model load paid before) and shared by every ddh_units handle; it stays until the
 * process ends (reachable, never leaked). Guarded, like every UDUNITS call, by units_lock. */
static ut_system *shared_sys;
static int shared_state; /* 0 not read yet, 1 ready, 2 failed (database), 3 failed (aliases) */

ddh_status ddh_units_create(ddh_units **out, ddh_error *err) {
  *out = NULL;
  pthread_mutex_lock(&units_lock);
  if (shared_state == 0) {
    ut_set_error_message_handler(ut_ignore);
    ut_system *sys = ut_read_xml(NULL);
    bool aliased = sys && alias(sys, "rev", "revolution") && alias(sys, "Nm", "N.m") &&
                   alias(sys, "cc", "cm3") && alias(sys, "deg", "arc_degree");
    if (sys && !aliased) {
      ut_free_system(sys);
    }
    shared_sys = aliased ? sys : NULL;
    shared_state = aliased ? 1 : (sys ? 3 : 2);
  }
  int state = shared_state;
  pthread_mutex_unlock(&units_lock);
  if (state == 2) {
    return ddh_fail(err, DDH_ERR_IO,
                    "cannot load the UDUNITS-2 unit database (package libudunits2-data; or set "
                    "UDUNITS2_XML_PATH)");
  }
  if (state == 3) {
    return ddh_fail(err, DDH_ERR_IO, "cannot define the unit aliases rev, Nm, cc, deg");
  }
  ddh_units *u = calloc(1, sizeof *u);
  if (!u) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  u->sys = shared_sys;
  *out = u;
  return DDH_OK;
}

void ddh_units_free(ddh_units *u) {
  free(u);
} /* the shared database stays */

static bool names_angle(const char *unit) {
  static const char *const words[] = {"rev", "rad", "rpm", "deg", "turn", "cycle", "rotation",
                                      "degree", "arc_"};
  for (size_t i = 0; i < sizeof words / sizeof words[0]; i++) {
    if (strstr(unit, words[i])) {
      return true;
    }
  }
  return false;
}

static void trim(char *s) {
  size_t n = strlen(s);
  while (n && (s[n - 1] == ' ' || s[n - 1] == '\t')) {
    s[--n] = 0;
  }
  size_t i = 0;
  while (s[i] == ' ' || s[i] == '\t') {
    i++;
  }
  memmove(s, s + i, n - i + 1);
}

static bool convert(ddh_units *u, double v, const char *from, const char *to, double *out) {
  pthread_mutex_lock(&units_lock);
  ut_unit *f = ut_parse(u->sys, from[0] ? from : "1", UT_ASCII);
  ut_unit *t = ut_parse(u->sys, to[0] ? to : "1", UT_ASCII);
  bool ok = false;
  if (f && t) {
    cv_converter *c = ut_get_converter(f, t);
    if (c) {
      *out = cv_convert_double(c, v);
      cv_free(c);
      ok = true;
    }
  }
  ut_free(f);
  ut_free(t);
  pthread_mutex_unlock(&units_lock);
  return ok;
}

bool ddh_units_to_si(ddh_units *u, const char *text, const char *si_unit, bool angle,
                     double *out, char *why, size_t nwhy) {
  const char *end = NULL;
  double v;
  if (!text || !ddh_parse_number(text, &v, &end)) {
    snprintf(why, nwhy, "not a number");
    return false;
  }
  char unit[128];
  size_t n = strlen(end);
  if (n >= sizeof unit) {
    snprintf(why, nwhy, "unit too long");
    return false;
  }
  memcpy(unit, end, n + 1);
  trim(unit);
  if (!unit[0]) {
    *out = v; /* a bare number is SI */
    return isfinite(v) ? true : (snprintf(why, nwhy, "not finite"), false);
  }
  pthread_mutex_lock(&units_lock);
  ut_unit *given = ut_parse(u->sys, unit, UT_ASCII);
  ut_free(given);
  pthread_mutex_unlock(&units_lock);
  if (!given) {
    snprintf(why, nwhy, "unknown unit \"%s\"", unit);
    return false;
  }
  if (!convert(u, v, unit, si_unit, out)) {
    snprintf(why, nwhy, "unit \"%s\" cannot be converted to %s", unit,
             si_unit[0] ? si_unit : "a plain number");
    return false;
  }
  if (angle && !names_angle(unit)) {
    snprintf(why, nwhy,
             "the unit \"%s\" names no angle; write it per revolution or radian (rev, rad, rpm)",
             unit);
    return false;
  }
  if (!isfinite(*out)) {
    snprintf(why, nwhy, "not finite");
    return false;
  }
  return true;
}

bool ddh_units_from_si(ddh_units *u, double v, const char *si_unit, const char *to,
                       double *out) {
  if (!to || !to[0] || strcmp(si_unit, to) == 0) {
    *out = v;
    return true;
  }
  return convert(u, v, si_unit, to, out);
}

ddh_status ddh_parse_quantity(const char *text, const char *si_unit, double *out,
                              ddh_error *err) {
  ddh_units *u = NULL;
  ddh_status st = ddh_units_create(&u, err);
  if (st) {
    return st;
  }
  char why[256];
  if (!ddh_units_to_si(u, text, si_unit, false, out, why, sizeof why)) {
    st = ddh_fail(err, DDH_ERR_UNIT, "\"%s\": %s (expected a value in %s)", text ? text : "",
                  why, si_unit);
  }
  ddh_units_free(u);
  return st;
}

ddh_status ddh_convert(double v, const char *from, const char *to, double *out) {
  ddh_units *u = NULL;
  if (ddh_units_create(&u, NULL)) {
    return DDH_ERR_IO;
  }
  bool ok = ddh_units_from_si(u, v, from, to, out);
  ddh_units_free(u);
  return ok ? DDH_OK : DDH_ERR_UNIT;
}
