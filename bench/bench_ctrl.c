/* bench_ctrl.c - `make bench`: the host cost of one step of the drive's control program
 * (ddhc_drive_step: encoder, speed loop, safety monitor and, every 4th call, the position
 * layer), as a median over repeated batches. Prints figures; never fails on time. */
#define _POSIX_C_SOURCE 200809L
#include "bench_util.h"
#include "ddhc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

int main(void) {
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  ddhc_drive d;
  if (ddhc_drive_init(&d, &cfg) != DDHC_OK) {
    fprintf(stderr, "bench_ctrl: the default configuration was refused\n");
    return 1;
  }
  enum { BATCH = 200000, REPS = 21 };
  double t[REPS];
  ddhc_drive_in in;
  memset(&in, 0, sizeof in);
  in.wire = (float)NAN;
  in.v_dc = 560.0f;
  in.cmd_mode = DDHC_MODE_POSITION;
  ddhc_drive_out out;
  float sink = 0.0f;
  for (int r = 0; r < REPS; r++) {
    ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
    double a = bench_now_s();
    for (int k = 0; k < BATCH; k++) {
      /* a moving set-point and a shaft that follows it: every branch of a normal step */
      in.cmd_position = 0.02f + 0.28f * (float)((k / 8000) & 1);
      in.enc_count = (uint32_t)(k * 3);
      in.p_cap = 1.2e6f + (float)(k & 7) * 1000.0f;
      in.p_rod = 0.8e6f - (float)(k & 3) * 1000.0f;
      in.p_low = 0.25e6f;
      in.p_drain = 0.25e6f;
      in.current = 1.0f;
      in.voltage = 1.3f * 9.4f + 8.85f;
      ddhc_drive_step(&d, &in, &out);
      sink += out.torque_ref;
    }
    t[r] = (bench_now_s() - a) / BATCH;
  }
  double q[4];
  bench_quartiles(t, REPS, q);
  printf("ddhc_drive_step (host, %s): median %.1f ns per step (quartiles %.1f .. %.1f ns), "
         "%zu bytes per axis; at 4 kHz %.3f %% of one core%s\n",
         sizeof(ddhc_real) == 4 ? "float" : "double", 1e9 * q[1], 1e9 * q[0],
         1e9 * q[2], sizeof d, 100.0 * 4000.0 * q[1],
         sink == 12345.0f ? " " : "");
  return 0;
}
