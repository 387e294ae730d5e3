/* encoder.c - incremental encoder: the 32-bit counter is unwrapped by signed differences
 * (any speed below cpr/2 counts per sample is tracked), and a type-2 tracking observer
 * (a phase-locked loop on the count) gives a speed free of the quantization steps:
 *   e = n - th,  th += ts (w + 2 zeta wn e),  w += ts wn^2 e      (zeta = 1)
 * It follows a ramp in speed without a steady error. The angle itself is the counter:
 * unbiased, 2 pi/cpr resolution. */
#include "ddhc_math.h"

ddhc_status ddhc_encoder_init(ddhc_encoder *e, const ddhc_encoder_cfg *cfg) {
  if (!e || !cfg) {
    return DDHC_ERR_ARG;
  }
  if (!ddhc_pos(cfg->ts) || !ddhc_pos(cfg->cpr) || !ddhc_pos(cfg->bandwidth) ||
      cfg->bandwidth * cfg->ts > R(0.5)) {
    return DDHC_ERR_CONFIG;
  }
  e->cfg = *cfg;
  e->k1 = R(2.0) * cfg->bandwidth * cfg->ts;
  e->k2 = cfg->bandwidth * cfg->bandwidth * cfg->ts;
  ddhc_encoder_reset(e, 0u);
  return DDHC_OK;
}

void ddhc_encoder_reset(ddhc_encoder *e, uint32_t raw) {
  e->count0 = raw;
  e->last = raw;
  e->counts = 0;
  e->theta_e = R(0.0);
  e->speed = R(0.0);
}

void ddhc_encoder_step(ddhc_encoder *e, uint32_t raw) {
  int32_t delta = (int32_t)(raw - e->last);
  e->last = raw;
  e->counts += delta;
  const ddhc_real c2r = DDHC_TWO_PI / e->cfg.cpr;
  ddhc_real wc = e->speed / c2r;                  /* counts/s */
  ddhc_real rel = e->theta_e - (ddhc_real)delta;  /* observer minus the new count */
  ddhc_real err = -rel;
  rel += e->cfg.ts * wc + e->k1 * err;
  wc += e->k2 * err;
  e->theta_e = rel;
  e->speed = wc * c2r;
}

ddhc_real ddhc_encoder_angle(const ddhc_encoder *e) {
  return (ddhc_real)e->counts * (DDHC_TWO_PI / e->cfg.cpr);
}
