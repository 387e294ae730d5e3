/* fmu.h - export a model as an FMI 3.0 or FMI 2.0 co-simulation FMU (docs/fmu.md).
 * The FMU is a zip: modelDescription.xml, the prebuilt FMU binary (libddh-fmu.so, which
 * needs only libc and libm) under binaries/x86_64-linux/ (FMI 3) or binaries/linux64/
 * (FMI 2) named after the model identifier, and the model in resources/ in its flat SI
 * form. No compiler is needed at export time. */
#ifndef DDH_FMU_H_PUBLIC
#define DDH_FMU_H_PUBLIC

#include <stdbool.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

typedef struct ddh_fmu_opts {
  int fmi;              /* 3 (default) or 2 */
  bool with_controller; /* embed the drive's controller: the model must run it */
  const char *binary;   /* the FMU binary to package (NULL: the one built with ddh) */
} ddh_fmu_opts;

/* Load MODEL with overrides and write the FMU to out_path (".fmu"; written to a temporary
 * file, then renamed). The model identifier is out_path's base name made a C name. */
ddh_status ddh_fmu_export(const char *model_path, const char *const *sets, int nsets,
                          const char *out_path, const ddh_fmu_opts *opts, ddh_error *err);
/* The variables the FMU of a compiled model offers, as a Markdown table (with the
 * controller's inputs if with_controller or if the model runs the controller). */
ddh_status ddh_fmu_variables_markdown(const ddh_model *m, bool with_controller, FILE *f);
/* modelDescription.xml of a compiled model (what ddh_fmu_export writes). */
ddh_status ddh_fmu_model_description(const ddh_model *m, const char *identifier,
                                     const char *token, const ddh_fmu_opts *opts, FILE *f,
                                     ddh_error *err);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
