/* pi.c - PI controller with output limits and back-calculation anti-windup:
 *   u = kp e + I + ff,  y = clamp(u, out_min, out_max),
 *   I += ts (ki e + kaw (y - u))          (kaw defaults to ki/kp, Astrom's choice)
 * so that the integral stops growing while the output is limited and recovers at once
 * when the error changes sign. */
#include "ddhc_math.h"

ddhc_status ddhc_pi_init(ddhc_pi *c, const ddhc_pi_cfg *cfg) {
  if (!c || !cfg) {
    return DDHC_ERR_ARG;
  }
  if (!ddhc_pos(cfg->ts) || !ddhc_nonneg(cfg->kp) || !ddhc_nonneg(cfg->ki) ||
      !ddhc_nonneg(cfg->kaw) || !(cfg->out_min < cfg->out_max) || (cfg->kp == R(0.0) &&
      cfg->ki == R(0.0))) {
    return DDHC_ERR_CONFIG;
  }
  c->cfg = *cfg;
  if (c->cfg.kaw == R(0.0)) {
    c->cfg.kaw = c->cfg.kp > R(0.0) ? c->cfg.ki / c->cfg.kp : R(1.0) / c->cfg.ts;
  }
  if (c->cfg.kaw * c->cfg.ts > R(1.0)) {
    c->cfg.kaw = R(1.0) / c->cfg.ts; /* dead-beat: never over-correct in one sample */
  }
  ddhc_pi_reset(c, R(0.0));
  return DDHC_OK;
}

void ddhc_pi_reset(ddhc_pi *c, ddhc_real integ) {
  c->integ = ddhc_clamp(integ, c->cfg.out_min, c->cfg.out_max);
  c->out = c->integ;
  c->saturated = 0;
}

ddhc_real ddhc_pi_step(ddhc_pi *c, ddhc_real e, ddhc_real ff) {
  ddhc_real u = c->cfg.kp * e + c->integ + ff;
  ddhc_real y = ddhc_clamp(u, c->cfg.out_min, c->cfg.out_max);
  c->integ += c->cfg.ts * (c->cfg.ki * e + c->cfg.kaw * (y - u));
  c->saturated = y != u;
  c->out = y;
  return y;
}

void ddhc_pi_track(ddhc_pi *c, ddhc_real applied) {
  c->integ += c->cfg.ts * c->cfg.kaw * (applied - c->out);
  c->integ = ddhc_clamp(c->integ, c->cfg.out_min, c->cfg.out_max);
  c->saturated = c->saturated || applied != c->out;
  c->out = applied;
}
