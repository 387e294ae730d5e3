/* fmi2.c - the FMI 2.0 entry points of a ddh FMU (co-simulation): the common functions and
 * those of co-simulation. Real variables only; Integer, Boolean and String accesses,
 * input/output derivatives, directional derivatives and asynchronous steps answer
 * fmi2Error and log why. */
#include "fmi_abi.h"
#include "fmu.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct inst2 {
  fmu *f;
  fmi2CallbackFunctions cb;
  char name[128];
} inst2;

static void log_fmi2(void *ctx, int status, const char *cat, const char *msg) {
  inst2 *p = ctx;
  if (p->cb.logger) {
    /* the logger formats its message like printf: pass it as an argument, never as the
     * format */
    p->cb.logger(p->cb.componentEnvironment, p->name, (fmi2Status)status, cat, "%s", msg);
  }
}

static fmu *F(fmi2Component c) {
  inst2 *p = c;
  return p && fmu_valid(p->f) ? p->f : NULL;
}
static fmi2Status S(int s) { return (fmi2Status)s; }

/* "file:///a/b%20c/resources" -> "/a/b c/resources" */
static int uri_to_path(const char *uri, char *out, size_t n) {
  const char *p = uri;
  if (strncmp(p, "file://", 7) == 0) {
    p += 7;
    if (*p != '/') { /* file://host/path: only the local host */
      p = strchr(p, '/');
      if (!p) {
        return -1;
      }
    }
  } else if (strncmp(p, "file:", 5) == 0) {
    p += 5;
  } else if (*p != '/') {
    return -1;
  }
  size_t o = 0;
  for (; *p && o + 1 < n; p++) {
    if (*p == '%' && p[1] && p[2]) {
      char hex[3] = {p[1], p[2], 0};
      out[o++] = (char)strtol(hex, NULL, 16);
      p += 2;
    } else {
      out[o++] = *p;
    }
  }
  out[o] = 0;
  return *p ? -1 : 0;
}

DDH_FMI_EXPORT const char *fmi2GetTypesPlatform(void) { return "default"; }
DDH_FMI_EXPORT const char *fmi2GetVersion(void) { return "2.0"; }

DDH_FMI_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n,
                                              const fmi2String cats[]) {
  return F(c) ? S(fmu_set_debug_logging(F(c), on != 0, n, cats)) : fmi2Error;
}

DDH_FMI_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid,
                                             fmi2String location,
                                             const fmi2CallbackFunctions *functions,
                                             fmi2Boolean visible, fmi2Boolean loggingOn) {
  (void)visible;
  if (!functions || !functions->logger) {
    return NULL; /* no way to tell why: the standard requires a logger */
  }
  inst2 *p = calloc(1, sizeof *p);
  if (!p) {
    return NULL;
  }
  p->cb = *functions;
  snprintf(p->name, sizeof p->name, "%s", name ? name : "");
  if (type != fmi2CoSimulation) {
    log_fmi2(p, FMU_ERROR, "logStatusError", "instantiate: this FMU supports co-simulation only");
    free(p);
    return NULL;
  }
  char path[1024];
  if (!location || uri_to_path(location, path, sizeof path)) {
    log_fmi2(p, FMU_ERROR, "logStatusError", "instantiate: the resource location is not a file URI");
    free(p);
    return NULL;
  }
  p->f = fmu_new(2, name, guid, path, loggingOn != 0, log_fmi2, p);
  if (!p->f) {
    free(p);
    return NULL;
  }
  return p;
}

DDH_FMI_EXPORT void fmi2FreeInstance(fmi2Component c) {
  inst2 *p = c;
  if (!p || !fmu_valid(p->f)) {
    return;
  }
  fmu_free(p->f);
  p->f = NULL;
  free(p);
}

DDH_FMI_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tolDefined,
                                              fmi2Real tol, fmi2Real start, fmi2Boolean stopDefined,
                                              fmi2Real stop) {
  fmu *f = F(c);
  if (!f || !fmu_in(f, 1u << ST_INSTANTIATED, "setupExperiment")) {
    return fmi2Error;
  }
  /* FMI 2 splits FMI 3's enterInitializationMode in two: keep the experiment until then */
  f->t0 = start;
  f->stop_defined = stopDefined != 0;
  f->t_stop = stop;
  (void)tolDefined;
  (void)tol;
  return fmi2OK;
}

DDH_FMI_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  fmu *f = F(c);
  return f ? S(fmu_enter_init(f, false, 0.0, f->t0, f->stop_defined, f->t_stop)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return F(c) ? S(fmu_exit_init(F(c))) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2Terminate(fmi2Component c) {
  return F(c) ? S(fmu_terminate(F(c))) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2Reset(fmi2Component c) { return F(c) ? S(fmu_reset(F(c))) : fmi2Error; }

DDH_FMI_EXPORT fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      fmi2Real v[]) {
  return F(c) ? S(fmu_get_real(F(c), vr, n, v)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                      const fmi2Real v[]) {
  return F(c) ? S(fmu_set_real(F(c), vr, n, v)) : fmi2Error;
}

DDH_FMI_EXPORT fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h,
                                     fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
  (void)noSetFMUStatePriorToCurrentPoint;
  return F(c) ? S(fmu_do_step(F(c), t, h, NULL)) : fmi2Error;
}

DDH_FMI_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) {
  return F(c) ? S(fmu_get_state(F(c), (fmu_state **)s)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) {
  return F(c) ? S(fmu_set_state(F(c), s)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) {
  return F(c) ? S(fmu_free_state(F(c), (fmu_state **)s)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) {
  return F(c) ? S(fmu_state_bytes(F(c), s, n)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte buf[],
                                                size_t n) {
  return F(c) ? S(fmu_serialize(F(c), s, (unsigned char *)buf, n)) : fmi2Error;
}
DDH_FMI_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte buf[], size_t n,
                                                  fmi2FMUstate *s) {
  return F(c) ? S(fmu_deserialize(F(c), (const unsigned char *)buf, n, (fmu_state **)s))
              : fmi2Error;
}

DDH_FMI_EXPORT fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind k, fmi2Status *v) {
  fmu *f = F(c);
  if (!f || !v) {
    return fmi2Error;
  }
  if (k != fmi2DoStepStatus) {
    return S(fmu_unsupported(f, "fmi2GetStatus (other than fmi2DoStepStatus)"));
  }
  *v = f->state == ST_ERROR ? fmi2Error : fmi2OK; /* steps are synchronous */
  return fmi2OK;
}
DDH_FMI_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind k, fmi2Real *v) {
  fmu *f = F(c);
  if (!f || !v) {
    return fmi2Error;
  }
  if (k != fmi2LastSuccessfulTime) {
    return S(fmu_unsupported(f, "fmi2GetRealStatus (other than fmi2LastSuccessfulTime)"));
  }
  *v = f->t;
  return fmi2OK;
}
DDH_FMI_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind k,
                                               fmi2Boolean *v) {
  fmu *f = F(c);
  if (!f || !v) {
    return fmi2Error;
  }
  if (k != fmi2Terminated) {
    return S(fmu_unsupported(f, "fmi2GetBooleanStatus (other than fmi2Terminated)"));
  }
  *v = f->state == ST_ERROR;
  return fmi2OK;
}

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-parameter"
#define NOT(name, ...)                                             \
  DDH_FMI_EXPORT fmi2Status name(fmi2Component c, __VA_ARGS__) {   \
    return F(c) ? S(fmu_unsupported(F(c), #name)) : fmi2Error;     \
  }
NOT(fmi2GetInteger, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
NOT(fmi2GetBoolean, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
NOT(fmi2GetString, const fmi2ValueReference vr[], size_t n, fmi2String v[])
NOT(fmi2SetInteger, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
NOT(fmi2SetBoolean, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
NOT(fmi2SetString, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
NOT(fmi2GetDirectionalDerivative, const fmi2ValueReference unknown[], size_t nUnknown,
    const fmi2ValueReference known[], size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[])
NOT(fmi2SetRealInputDerivatives, const fmi2ValueReference vr[], size_t n,
    const fmi2Integer order[], const fmi2Real value[])
NOT(fmi2GetRealOutputDerivatives, const fmi2ValueReference vr[], size_t n,
    const fmi2Integer order[], fmi2Real value[])
NOT(fmi2GetIntegerStatus, const fmi2StatusKind k, fmi2Integer *v)
NOT(fmi2GetStringStatus, const fmi2StatusKind k, fmi2String *v)
#pragma GCC diagnostic pop

DDH_FMI_EXPORT fmi2Status fmi2CancelStep(fmi2Component c) {
  return F(c) ? S(fmu_unsupported(F(c), "fmi2CancelStep (steps are synchronous)")) : fmi2Error;
}
