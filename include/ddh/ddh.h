/* ddh.h - umbrella header of libddh, the direct-driven hydraulics toolkit.
 * Status codes, the error record every fallible call fills, and the version.
 * The API is split in model.h (model files -> immutable compiled model) and sim.h
 * (mutable simulation data, runs, outputs, energy ledger). */
#ifndef DDH_DDH_H
#define DDH_DDH_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

#define DDH_VERSION_MAJOR 0
#define DDH_VERSION_MINOR 1
#define DDH_VERSION_PATCH 0
#define DDH_VERSION_STRING "0.1.0"

/* Every status, listed once: name, value, message. */
#define DDH_STATUS_LIST(X)                                                   \
  X(DDH_OK, 0, "ok")                                                         \
  X(DDH_ERR_IO, 1, "file could not be read or written")                     \
  X(DDH_ERR_SYNTAX, 2, "model file syntax error")                           \
  X(DDH_ERR_KEY, 3, "unknown or missing key")                               \
  X(DDH_ERR_UNIT, 4, "bad value or unit")                                   \
  X(DDH_ERR_RANGE, 5, "value out of range")                                 \
  X(DDH_ERR_NETLIST, 6, "inconsistent circuit")                             \
  X(DDH_ERR_NOMEM, 7, "out of memory")                                      \
  X(DDH_ERR_SOLVER, 8, "integrator failure")                                \
  X(DDH_ERR_ARG, 9, "invalid argument")                                     \
  X(DDH_ERR_ABORTED, 10, "stopped by the caller")

typedef enum ddh_status {
#define DDH_X_ENUM(name, value, msg) name = value,
  DDH_STATUS_LIST(DDH_X_ENUM)
#undef DDH_X_ENUM
} ddh_status;

/* Short description of a status code (static string, never NULL). */
const char *ddh_status_string(ddh_status s);

/* Filled by a failing call: the status and a message naming file:line, key, value and
 * the allowed range where they apply. Caller-owned; may be NULL where a call allows. */
typedef struct ddh_error {
  ddh_status status;
  char msg[1024];
} ddh_error;

/* Library version string, e.g. "0.1.0". */
const char *ddh_version(void);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif

#include "ddh/model.h"
#include "ddh/sim.h"
#include "ddh/analysis.h"
#include "ddh/plot.h"
#include "ddh/fmu.h"
#include "ddh/outfile.h"

#endif
