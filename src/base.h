/* base.h - what every part of libddh shares (internal): name lengths, errors, "owner.key"
 * names, locale-independent numbers, units. Includes nothing of ddh's own but the public
 * headers. */
#ifndef DDH_INTERNAL_BASE_H
#define DDH_INTERNAL_BASE_H

#include "ddh/ddh.h"
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define DDH_NAME_MAX 48
#define DDH_PAR_MAX 96 /* the most parameters a type has (the drive: 68) */
#define DDH_PI 3.14159265358979323846

/* ---------- errors (src/util/error.c) ---------- */
ddh_status ddh_fail(ddh_error *err, ddh_status s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Split "owner.key" into owner (copied, at most DDH_NAME_MAX - 1 chars) and *key (points
 * into text). Returns false if there is no dot or the owner is too long. */
bool ddh_split_key(const char *text, char owner[DDH_NAME_MAX], const char **key);

/* ---------- snapshots (src/sim/solver.c) ---------- */
/* Recompute a snapshot's checksum after a deliberate change of its bytes (the state
 * fuzzer uses it to reach the field checks behind the checksum). */
void ddh_state_seal(void *buf, size_t size);

/* ---------- locale-independent numbers (src/util/num.c) ---------- */
/* Parse a decimal number at s; *end past it. Returns false if none. */
bool ddh_parse_number(const char *s, double *v, const char **end);
/* Format v with %.*g (or %.*f) in the C locale into buf. */
void ddh_format_number(char *buf, size_t n, double v, int digits);
void ddh_format_fixed(char *buf, size_t n, double v, int decimals);
/* v as the shortest decimal that reads back to the same bits ("0.003", "1.2345e-07",
 * "-inf", "nan"), locale-free; returns the length written before the terminating NUL
 * (src/util/dtoa.c). out needs DDH_DTOA_MAX bytes: the string is at most 25 long, and the
 * bytes after its NUL are scratch, so that consecutive numbers can be written into one
 * buffer with that much room after the last. */
#define DDH_DTOA_MAX 48
int ddh_dtoa(double v, char *out);
/* v[0 .. n-1] as ddh_dtoa writes them, separated by commas, a NaN as an empty field (a CSV
 * row's fields); returns the length written. out needs 26 bytes a number and
 * DDH_DTOA_MAX more. */
int ddh_dtoa_fields(const double *v, int n, char *out);

/* ---------- units (src/model/units.c) ---------- */
typedef struct ddh_units ddh_units;
ddh_status ddh_units_create(ddh_units **out, ddh_error *err);
void ddh_units_free(ddh_units *u);
/* Convert "11 cm3/rev" (or a bare SI number) to SI `si_unit`. On failure writes a short
 * reason into why. angle: the quantity involves an angle, so the unit must name one. */
bool ddh_units_to_si(ddh_units *u, const char *text, const char *si_unit, bool angle,
                     double *out, char *why, size_t nwhy);
/* Convert an SI value into unit `to` (for display); returns false if impossible. */
bool ddh_units_from_si(ddh_units *u, double v, const char *si_unit, const char *to,
                       double *out);

#endif
