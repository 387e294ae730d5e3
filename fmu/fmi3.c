/* fmi3.c - the FMI 3.0 entry points of a ddh FMU (co-simulation). Every function of the
 * standard is exported; those of model exchange, scheduled execution, clocks and types
 * other than Float64 answer fmi3Error and log why. */
#include "fmi_abi.h"
#include "fmu.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct bridge3 {
  fmi3LogMessageCallback log;
  fmi3InstanceEnvironment env;
} bridge3;

/* the instance keeps its bridge right after itself */
typedef struct inst3 {
  fmu *f;
  bridge3 b;
} inst3;

static void log_fmi3(void *ctx, int status, const char *cat, const char *msg) {
  bridge3 *b = ctx;
  if (b->log) {
    b->log(b->env, (fmi3Status)status, cat, msg);
  }
}

static fmu *F(fmi3Instance i) {
  inst3 *p = i;
  return p && fmu_valid(p->f) ? p->f : NULL;
}

static fmi3Status S(int s) { return (fmi3Status)s; }

DDH_FMI_EXPORT const char *fmi3GetVersion(void) { return "3.0"; }

DDH_FMI_EXPORT fmi3Status fmi3SetDebugLogging(fmi3Instance i, fmi3Boolean on, size_t n,
                                              const fmi3String cats[]) {
  return F(i) ? S(fmu_set_debug_logging(F(i), on, n, cats)) : fmi3Error;
}

DDH_FMI_EXPORT fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3Boolean eventModeUsed, fmi3Boolean earlyReturnAllowed,
    const fmi3ValueReference required[], size_t nRequired, fmi3InstanceEnvironment env,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediate) {
  (void)visible;
  (void)earlyReturnAllowed;
  (void)required;
  (void)intermediate;
  inst3 *p = calloc(1, sizeof *p);
  if (!p) {
    return NULL;
  }
  p->b.log = logMessage;
  p->b.env = env;
  if (eventModeUsed || nRequired > 0) {
    if (logMessage) {
      logMessage(env, fmi3Error, "logStatusError",
                 eventModeUsed ? "instantiate: event mode is not supported by this FMU"
                               : "instantiate: intermediate variables are not supported");
    }
    free(p);
    return NULL;
  }
  p->f = fmu_new(3, name, token, resources, loggingOn, log_fmi3, &p->b);
  if (!p->f) {
    free(p);
    return NULL;
  }
  return p;
}

DDH_FMI_EXPORT fmi3Instance fmi3InstantiateModelExchange(fmi3String name, fmi3String token,
                                                         fmi3String resources, fmi3Boolean visible,
                                                         fmi3Boolean loggingOn,
                                                         fmi3InstanceEnvironment env,
                                                         fmi3LogMessageCallback logMessage) {
  (void)name, (void)token, (void)resources, (void)visible, (void)loggingOn;
  if (logMessage) {
    logMessage(env, fmi3Error, "logStatusError",
               "instantiate: this FMU supports co-simulation only, not model exchange");
  }
  return NULL;
}

DDH_FMI_EXPORT fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String name, fmi3String token, fmi3String resources, fmi3Boolean visible,
    fmi3Boolean loggingOn, fmi3InstanceEnvironment env, fmi3LogMessageCallback logMessage,
    fmi3ClockUpdateCallback clockUpdate, fmi3LockPreemptionCallback lock,
    fmi3UnlockPreemptionCallback unlock) {
  (void)name, (void)token, (void)resources, (void)visible, (void)loggingOn, (void)clockUpdate;
  (void)lock, (void)unlock;
  if (logMessage) {
    logMessage(env, fmi3Error, "logStatusError",
               "instantiate: this FMU supports co-simulation only, not scheduled execution");
  }
  return NULL;
}

DDH_FMI_EXPORT void fmi3FreeInstance(fmi3Instance i) {
  inst3 *p = i;
  if (!p || !fmu_valid(p->f)) {
    return;
  }
  fmu_free(p->f);
  p->f = NULL;
  free(p);
}

DDH_FMI_EXPORT fmi3Status fmi3EnterInitializationMode(fmi3Instance i, fmi3Boolean tolDefined,
                                                      fmi3Float64 tol, fmi3Float64 start,
                                                      fmi3Boolean stopDefined, fmi3Float64 stop) {
  return F(i) ? S(fmu_enter_init(F(i), tolDefined, tol, start, stopDefined, stop)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3ExitInitializationMode(fmi3Instance i) {
  return F(i) ? S(fmu_exit_init(F(i))) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3Terminate(fmi3Instance i) {
  return F(i) ? S(fmu_terminate(F(i))) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3Reset(fmi3Instance i) { return F(i) ? S(fmu_reset(F(i))) : fmi3Error; }

DDH_FMI_EXPORT fmi3Status fmi3DoStep(fmi3Instance i, fmi3Float64 t, fmi3Float64 h,
                                     fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                                     fmi3Boolean *eventHandlingNeeded,
                                     fmi3Boolean *terminateSimulation, fmi3Boolean *earlyReturn,
                                     fmi3Float64 *lastSuccessfulTime) {
  (void)noSetFMUStatePriorToCurrentPoint;
  fmu *f = F(i);
  if (!f) {
    return fmi3Error;
  }
  if (!eventHandlingNeeded || !terminateSimulation || !earlyReturn || !lastSuccessfulTime) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "doStep: null output argument");
    return fmi3Error;
  }
  *eventHandlingNeeded = false;
  *earlyReturn = false;
  int st = fmu_do_step(f, t, h, lastSuccessfulTime);
  *terminateSimulation = f->state == ST_ERROR;
  return S(st);
}

DDH_FMI_EXPORT fmi3Status fmi3GetFloat64(fmi3Instance i, const fmi3ValueReference vr[],
                                         size_t nvr, fmi3Float64 values[], size_t nValues) {
  fmu *f = F(i);
  if (!f) {
    return fmi3Error;
  }
  if (nValues != nvr) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "getFloat64: %zu values for %zu scalar references", nValues,
            nvr);
    return fmi3Error;
  }
  return S(fmu_get_real(f, vr, nvr, values));
}

DDH_FMI_EXPORT fmi3Status fmi3SetFloat64(fmi3Instance i, const fmi3ValueReference vr[],
                                         size_t nvr, const fmi3Float64 values[], size_t nValues) {
  fmu *f = F(i);
  if (!f) {
    return fmi3Error;
  }
  if (nValues != nvr) {
    fmu_log(f, FMU_ERROR, CAT_ERROR, "setFloat64: %zu values for %zu scalar references", nValues,
            nvr);
    return fmi3Error;
  }
  return S(fmu_set_real(f, vr, nvr, values));
}

DDH_FMI_EXPORT fmi3Status fmi3GetFMUState(fmi3Instance i, fmi3FMUState *s) {
  return F(i) ? S(fmu_get_state(F(i), (fmu_state **)s)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3SetFMUState(fmi3Instance i, fmi3FMUState s) {
  return F(i) ? S(fmu_set_state(F(i), s)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3FreeFMUState(fmi3Instance i, fmi3FMUState *s) {
  return F(i) ? S(fmu_free_state(F(i), (fmu_state **)s)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3SerializedFMUStateSize(fmi3Instance i, fmi3FMUState s, size_t *n) {
  return F(i) ? S(fmu_state_bytes(F(i), s, n)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3SerializeFMUState(fmi3Instance i, fmi3FMUState s, fmi3Byte buf[],
                                                size_t n) {
  return F(i) ? S(fmu_serialize(F(i), s, buf, n)) : fmi3Error;
}
DDH_FMI_EXPORT fmi3Status fmi3DeserializeFMUState(fmi3Instance i, const fmi3Byte buf[], size_t n,
                                                  fmi3FMUState *s) {
  return F(i) ? S(fmu_deserialize(F(i), buf, n, (fmu_state **)s)) : fmi3Error;
}

/* ---------- what a co-simulation FMU with Float64 variables does not offer ---------- */
#define NOT(name, ...)                                            \
  DDH_FMI_EXPORT fmi3Status name(fmi3Instance i, __VA_ARGS__) {   \
    return F(i) ? S(fmu_unsupported(F(i), #name)) : fmi3Error;    \
  }
#define NOT0(name)                                                \
  DDH_FMI_EXPORT fmi3Status name(fmi3Instance i) {                \
    return F(i) ? S(fmu_unsupported(F(i), #name)) : fmi3Error;    \
  }
#define GETSET(T, t)                                                                      \
  NOT(fmi3Get##T, const fmi3ValueReference vr[], size_t nvr, t values[], size_t nValues)  \
  NOT(fmi3Set##T, const fmi3ValueReference vr[], size_t nvr, const t values[], size_t nValues)

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
GETSET(Float32, fmi3Float32)
GETSET(Int8, fmi3Int8)
GETSET(UInt8, fmi3UInt8)
GETSET(Int16, fmi3Int16)
GETSET(UInt16, fmi3UInt16)
GETSET(Int32, fmi3Int32)
GETSET(UInt32, fmi3UInt32)
GETSET(Int64, fmi3Int64)
GETSET(UInt64, fmi3UInt64)
GETSET(Boolean, fmi3Boolean)
GETSET(String, fmi3String)
NOT(fmi3GetBinary, const fmi3ValueReference vr[], size_t nvr, size_t sizes[], fmi3Binary values[],
    size_t nValues)
NOT(fmi3SetBinary, const fmi3ValueReference vr[], size_t nvr, const size_t sizes[],
    const fmi3Binary values[], size_t nValues)
NOT(fmi3GetClock, const fmi3ValueReference vr[], size_t nvr, fmi3Clock values[])
NOT(fmi3SetClock, const fmi3ValueReference vr[], size_t nvr, const fmi3Clock values[])
NOT(fmi3GetNumberOfVariableDependencies, fmi3ValueReference vr, size_t *n)
NOT(fmi3GetVariableDependencies, fmi3ValueReference dependent, size_t elementIndicesOfDependent[],
    fmi3ValueReference independents[], size_t elementIndicesOfIndependents[],
    fmi3DependencyKind kinds[], size_t n)
NOT(fmi3GetDirectionalDerivative, const fmi3ValueReference unknowns[], size_t nUnknowns,
    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
    fmi3Float64 sensitivity[], size_t nSensitivity)
NOT(fmi3GetAdjointDerivative, const fmi3ValueReference unknowns[], size_t nUnknowns,
    const fmi3ValueReference knowns[], size_t nKnowns, const fmi3Float64 seed[], size_t nSeed,
    fmi3Float64 sensitivity[], size_t nSensitivity)
NOT0(fmi3EnterConfigurationMode)
NOT0(fmi3ExitConfigurationMode)
NOT(fmi3GetIntervalDecimal, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 intervals[],
    fmi3IntervalQualifier qualifiers[])
NOT(fmi3GetIntervalFraction, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
    fmi3UInt64 resolutions[], fmi3IntervalQualifier qualifiers[])
NOT(fmi3GetShiftDecimal, const fmi3ValueReference vr[], size_t nvr, fmi3Float64 shifts[])
NOT(fmi3GetShiftFraction, const fmi3ValueReference vr[], size_t nvr, fmi3UInt64 counters[],
    fmi3UInt64 resolutions[])
NOT(fmi3SetIntervalDecimal, const fmi3ValueReference vr[], size_t nvr,
    const fmi3Float64 intervals[])
NOT(fmi3SetIntervalFraction, const fmi3ValueReference vr[], size_t nvr,
    const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT(fmi3SetShiftDecimal, const fmi3ValueReference vr[], size_t nvr, const fmi3Float64 shifts[])
NOT(fmi3SetShiftFraction, const fmi3ValueReference vr[], size_t nvr,
    const fmi3UInt64 counters[], const fmi3UInt64 resolutions[])
NOT0(fmi3EvaluateDiscreteStates)
NOT(fmi3UpdateDiscreteStates, fmi3Boolean *discreteStatesNeedUpdate,
    fmi3Boolean *terminateSimulation, fmi3Boolean *nominalsChanged, fmi3Boolean *valuesChanged,
    fmi3Boolean *nextEventTimeDefined, fmi3Float64 *nextEventTime)
NOT0(fmi3EnterEventMode)
NOT0(fmi3EnterContinuousTimeMode)
NOT(fmi3CompletedIntegratorStep, fmi3Boolean noSetFMUStatePriorToCurrentPoint,
    fmi3Boolean *enterEventMode, fmi3Boolean *terminateSimulation)
NOT(fmi3SetTime, fmi3Float64 time)
NOT(fmi3SetContinuousStates, const fmi3Float64 x[], size_t n)
NOT(fmi3GetContinuousStateDerivatives, fmi3Float64 derivatives[], size_t n)
NOT(fmi3GetEventIndicators, fmi3Float64 indicators[], size_t n)
NOT(fmi3GetContinuousStates, fmi3Float64 x[], size_t n)
NOT(fmi3GetNominalsOfContinuousStates, fmi3Float64 nominals[], size_t n)
NOT(fmi3GetNumberOfEventIndicators, size_t *n)
NOT(fmi3GetNumberOfContinuousStates, size_t *n)
NOT0(fmi3EnterStepMode)
NOT(fmi3GetOutputDerivatives, const fmi3ValueReference vr[], size_t nvr, const fmi3Int32 orders[],
    fmi3Float64 values[], size_t nValues)
NOT(fmi3ActivateModelPartition, fmi3ValueReference clockReference, fmi3Float64 activationTime)
#pragma GCC diagnostic pop
