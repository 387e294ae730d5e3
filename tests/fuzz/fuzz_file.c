/* fuzz_file.c - libFuzzer targets for the readers that take a file: FUZZ_CSV, a measured
 * CSV (the columns of `ddh energy --measured`, with units); FUZZ_CATALOG, the pump
 * catalog of `ddh size`. The input is written to a private temporary file, then read.
 * Nothing may crash, hang, leak or read out of bounds; errors are statuses.
 *   make fuzz */
#define _POSIX_C_SOURCE 200809L
#include "ddh/ddh.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[64];

static int write_input(const uint8_t *data, size_t size) {
  if (!path[0]) {
    snprintf(path, sizeof path, "/tmp/ddh-fuzz-%ld.in", (long)getpid());
  }
  FILE *f = fopen(path, "wb");
  if (!f) {
    return 1;
  }
  size_t w = fwrite(data, 1, size, f);
  return fclose(f) != 0 || w != size;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (write_input(data, size)) {
    return 0;
  }
  ddh_error err;
#ifdef FUZZ_CSV
  const char *names[] = {"t", "torque", "speed", "x", "p"};
  const char *units[] = {"s", "Nm", "rpm", "mm", "bar"};
  const char *si[] = {"s", "N.m", "rad/s", "m", "Pa"};
  double *cols[5];
  int rows = 0;
  if (ddh_csv_read(path, 5, names, units, si, cols, &rows, &err) == DDH_OK) {
    for (int k = 0; k < 5; k++) {
      free(cols[k]);
    }
  }
#else
  ddh_catalog_pump *cat = NULL;
  int n = 0;
  if (ddh_catalog_load(path, &cat, &n, &err) == DDH_OK) {
    free(cat);
  }
#endif
  return 0;
}
