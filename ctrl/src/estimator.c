/* estimator.c - sensorless cylinder position (the paper's "positioning without a
 * cylinder sensor"). The cap-side pump P1 delivers D1 dtheta into the cap line; of it,
 * leakage loses  q = k (p_cap - p_low) + c_d D1 max(w, 0)  (laminar slip towards the low
 * side and the drain, and the drag leakage of the delivering side while lifting), so
 *   x += (D1 dtheta - q ts) / A1.
 * x_raw integrates without the correction, so the leakage's share of the drift shows.
 * Homing: while the drive pushes into the retracted stop, a shaft speed (50 ms average)
 * below home_speed for home_time confirms the stop; drift = x - x_home is reported, x reset.
 * With a wire encoder, fuse_gain pulls x towards it (a complementary filter of
 * bandwidth fuse_gain: the shaft gives the fast part, the wire the slow part). */
#include "ddhc_math.h"

ddhc_status ddhc_estimator_init(ddhc_estimator *s, const ddhc_estimator_cfg *cfg) {
  if (!s || !cfg) {
    return DDHC_ERR_ARG;
  }
  if (!ddhc_pos(cfg->ts) || !ddhc_pos(cfg->displacement) || !ddhc_pos(cfg->area) ||
      !ddhc_nonneg(cfg->leak) || !ddhc_nonneg(cfg->leak_drag) || !ddhc_pos(cfg->home_speed) ||
      !ddhc_pos(cfg->home_time) || !ddhc_nonneg(cfg->fuse_gain) ||
      cfg->fuse_gain * cfg->ts > R(1.0) || ddhc_isnan(cfg->x_home)) {
    return DDHC_ERR_CONFIG;
  }
  s->cfg = *cfg;
  ddhc_estimator_reset(s, cfg->x_home, R(0.0));
  return DDHC_OK;
}

void ddhc_estimator_reset(ddhc_estimator *s, ddhc_real x0, ddhc_real angle0) {
  s->x = x0;
  s->x_raw = x0;
  s->angle = angle0;
  s->drift = R(0.0);
  s->stall_t = R(0.0);
  s->w_f = R(0.0);
  s->homed = 0;
}

void ddhc_estimator_anchor(ddhc_estimator *s, ddhc_real angle) {
  s->angle = angle;
}

int ddhc_estimator_step(ddhc_estimator *s, ddhc_real angle, ddhc_real speed, ddhc_real dp,
                        int homing, ddhc_real wire) {
  const ddhc_estimator_cfg *c = &s->cfg;
  ddhc_real dth = angle - s->angle;
  s->angle = angle;
  ddhc_real g = c->displacement / c->area;
  ddhc_real q = c->leak * dp + c->leak_drag * c->displacement * ddhc_max(speed, R(0.0));
  s->x_raw += g * dth;
  s->x += g * dth - q * c->ts / c->area;
  if (!ddhc_isnan(wire) && c->fuse_gain > R(0.0)) {
    s->x += c->fuse_gain * c->ts * (wire - s->x);
  }
  if (!homing) {
    s->stall_t = R(0.0);
    s->w_f = speed;
    return 0;
  }
  /* the stall test on a 50 ms average: at the stop the pressure limiter that stops the
   * motion may leave the shaft dithering by a few rad/s */
  s->w_f += c->ts / (R(0.05) + c->ts) * (speed - s->w_f);
  s->stall_t = RFABS(s->w_f) < c->home_speed ? s->stall_t + c->ts : R(0.0);
  if (s->stall_t < c->home_time) {
    return 0;
  }
  s->drift = s->x - c->x_home;
  s->x = c->x_home;
  s->x_raw = c->x_home;
  s->stall_t = R(0.0);
  s->homed++;
  return 1;
}
