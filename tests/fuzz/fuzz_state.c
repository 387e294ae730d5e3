/* fuzz_state.c - libFuzzer target for a simulation state from outside (an FMU importer's
 * serialized bytes): a state of prototype2-position (the drive in the loop) saved at 1.5 s
 * is changed by the input (pairs of a 16-bit offset and a byte to XOR there); if the
 * input's first byte is odd the checksum is made to match again, so that the field checks
 * behind it are reached. A refused state is fine; a taken one must step on without a
 * crash, an out-of-bounds read or undefined behaviour.
 *   make fuzz */
#include "internal.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static ddh_model *m;
static ddh_data *d;
static unsigned char *good, *work;
static size_t n;

static int setup(void) {
  ddh_error err = {0};
  ddh_run_opts o = {0};
  if (ddh_model_load(DDH_FUZZ_STATE_MODEL, NULL, 0, &m, &err) || ddh_data_create(m, &d, &err) ||
      ddh_reset(m, d, &o, &err) || ddh_advance(m, d, 1.5, &err)) {
    return 1;
  }
  n = ddh_state_size(m);
  good = malloc(n);
  work = malloc(n);
  return !good || !work || ddh_state_save(m, d, good, n) != DDH_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!m && setup()) {
    abort(); /* the harness itself is broken */
  }
  if (size < 1) {
    return 0;
  }
  memcpy(work, good, n);
  for (size_t i = 1; i + 2 < size; i += 3) {
    size_t at = ((size_t)data[i] | (size_t)data[i + 1] << 8) % n;
    work[at] ^= data[i + 2];
  }
  if (data[0] & 1) {
    ddh_state_seal(work, n);
  }
  ddh_error err = {0};
  if (ddh_state_restore(m, d, work, n, &err) == DDH_OK) {
    ddh_advance(m, d, ddh_time(d) + 0.01, &err);
  }
  ddh_state_restore(m, d, good, n, &err);
  return 0;
}
