/* fault.c - names of the safety monitor's faults (used in CSV headers and messages). */
#include "ddhc.h"

const char *ddhc_fault_name(int fault) {
  static const char *const names[DDHC_FAULT_COUNT] = {
      "none",         "drain_pressure", "drain_pressure_peak", "overpressure",
      "cavitation",   "over_torque",    "over_speed",          "over_current",
      "encoder",      "pressure_sensor", "stroke_limit",       "power_loss",
      "following_error", "warmup_timeout",
  };
  return fault >= 0 && fault < DDHC_FAULT_COUNT ? names[fault] : "unknown";
}
