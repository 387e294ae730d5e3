/* fuzz_flat.c - libFuzzer target: any bytes as the flat SI model form an FMU carries
 * (resources/model.ddh), loaded, compiled and reset. Nothing may crash, hang, leak or read
 * out of bounds; errors are statuses.
 *   make fuzz            (seeds: the flat form of every shipped model) */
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
  if (ddh_spec_load_flat(text, "fuzz", &spec, &err) == DDH_OK) {
    ddh_model *m = NULL;
    ddh_spec_set(spec, "scenario.duration=0.01", &err);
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
