/* axis.c - what a drive firmware holds for one axis: one ddhc_drive instance (its whole
 * state: the control program has no globals of its own). `make ctrl-arm` links it with the
 * control program for the Cortex-M4F so that `size` reports code (text) and RAM per axis
 * (bss), and checks that nothing outside <math.h>'s inlined instructions is needed. */
#include "ddhc.h"

ddhc_drive ddhc_axis0;

/* the firmware's 4 kHz interrupt: one call */
void ddhc_axis0_isr(const ddhc_drive_in *in, ddhc_drive_out *out) {
  ddhc_drive_step(&ddhc_axis0, in, out);
}

void ddhc_axis0_start(void) {
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  (void)ddhc_drive_init(&ddhc_axis0, &cfg);
}
