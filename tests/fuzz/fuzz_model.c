/* fuzz_model.c - libFuzzer targets: any bytes as a model file (YAML; with FUZZ_FLAT, the
 * flat SI form an FMU carries), parsed, overridden, compiled and reset. Nothing may crash,
 * hang, leak or read out of bounds; errors are statuses.
 *   make fuzz            (clang -fsanitize=fuzzer,address,undefined; seeds: models/ and
 *                         tests/fuzz/seeds/flat/) */
#include "ddh/ddh.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) {
    return 0;
  }
  memcpy(text, data, size);
  text[size] = 0;
  ddh_spec *spec = NULL;
  ddh_error err;
#ifdef FUZZ_FLAT
  ddh_status loaded = ddh_spec_load_flat(text, "fuzz", &spec, &err);
#else
  ddh_status loaded = ddh_spec_load_string(text, "fuzz", &spec, &err);
#endif
  if (loaded == DDH_OK) {
    ddh_model *m = NULL;
    /* an override too, so that the --set path is fuzzed with the file */
    ddh_spec_set(spec, "scenario.duration=0.01s", &err);
    if (ddh_model_compile(spec, &m, &err) == DDH_OK) {
      ddh_data *d = NULL;
      if (ddh_data_create(m, &d, &err) == DDH_OK) {
        ddh_reset(m, d, NULL, &err);
      }
      ddh_data_free(d);
      ddh_model_free(m);
    }
    ddh_spec_free(spec);
  }
  free(text);
  return 0;
}
