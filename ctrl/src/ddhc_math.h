/* ddhc_math.h - the few math helpers of the control program, in ddhc_real precision. */
#ifndef DDHC_MATH_H
#define DDHC_MATH_H

#include "ddhc.h"

/* -ffreestanding turns off the compiler's knowledge of <math.h>; the builtins give the
 * FPU instructions (vsqrt, vabs on the Cortex-M4F) instead of library calls. With GCC and
 * clang no libc header is needed at all: a freestanding toolchain (gcc-arm-none-eabi
 * without newlib) has none. */
#if defined(__GNUC__)
#define DDHC_SQRTF __builtin_sqrtf
#define DDHC_FABSF __builtin_fabsf
#define DDHC_SQRT __builtin_sqrt
#define DDHC_FABS __builtin_fabs
#define DDHC_NAN __builtin_nanf("")
#else
#include <math.h>
#define DDHC_SQRTF sqrtf
#define DDHC_FABSF fabsf
#define DDHC_SQRT sqrt
#define DDHC_FABS fabs
#define DDHC_NAN NAN
#endif
#ifdef DDHC_DOUBLE
#define R(x) (x)
#define RSQRT DDHC_SQRT
#define RFABS DDHC_FABS
#else
#define R(x) (x##f)
#define RSQRT DDHC_SQRTF
#define RFABS DDHC_FABSF
#endif

#define DDHC_TWO_PI R(6.28318530717958647692)

static inline ddhc_real ddhc_clamp(ddhc_real v, ddhc_real lo, ddhc_real hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}
static inline ddhc_real ddhc_min(ddhc_real a, ddhc_real b) { return a < b ? a : b; }
static inline ddhc_real ddhc_max(ddhc_real a, ddhc_real b) { return a > b ? a : b; }
static inline ddhc_real ddhc_sign(ddhc_real v) {
  return v > R(0.0) ? R(1.0) : (v < R(0.0) ? R(-1.0) : R(0.0));
}
/* NaN test that survives -ffast-math-free freestanding builds */
static inline int ddhc_isnan(ddhc_real v) { return v != v; }
/* finite and > 0 */
static inline int ddhc_pos(ddhc_real v) { return v > R(0.0) && v < R(1e30); }
/* finite and >= 0 */
static inline int ddhc_nonneg(ddhc_real v) { return v >= R(0.0) && v < R(1e30); }

#endif
