/* profile.c - motion profile generator.
 * Trapezoid: the reference velocity accelerates at most a_max towards
 *   v_des = sign(e) min(v_max, v_brake(|e|)),  v_brake(s) = -a ts/2 + sqrt((a ts/2)^2 + 2 a s)
 * (the speed from which a constant deceleration a stops exactly in distance s on the
 * sample grid), so it cruises at v_max and brakes onto the target without overshoot.
 * Velocity mode follows v_cmd under the same limits and brakes before the soft stroke
 * limits. S-curve: the trapezoid's velocity through a moving average of
 * n = a_max/(j_max ts) samples. Averaging a trapezoid with a window of length T_j
 * yields the jerk-limited profile with jerk a_max/T_j = j_max and the same end position,
 * and cannot overshoot since the average of a one-signed velocity keeps its sign.
 * Landing: the braking curve is exact only for speeds that are whole multiples of a_max ts,
 * so the last sample brakes by up to one more a_max ts to stop on the target. */
#include "ddhc_math.h"

ddhc_status ddhc_profile_init(ddhc_profile *p, const ddhc_profile_cfg *cfg) {
  if (!p || !cfg) {
    return DDHC_ERR_ARG;
  }
  if (!ddhc_pos(cfg->ts) || !ddhc_pos(cfg->v_max) || !ddhc_pos(cfg->a_max) ||
      !(cfg->x_min < cfg->x_max) || (cfg->kind != DDHC_TRAPEZOID && cfg->kind != DDHC_SCURVE)) {
    return DDHC_ERR_CONFIG;
  }
  int n = 1;
  if (cfg->kind == DDHC_SCURVE) {
    if (!ddhc_pos(cfg->j_max)) {
      return DDHC_ERR_CONFIG;
    }
    ddhc_real taps = cfg->a_max / (cfg->j_max * cfg->ts);
    if (taps > (ddhc_real)DDHC_PROFILE_TAPS) {
      return DDHC_ERR_CONFIG;
    }
    n = (int)(taps + R(0.5));
    n = n < 1 ? 1 : n;
  }
  p->cfg = *cfg;
  p->ntaps = n;
  ddhc_profile_reset(p, R(0.5) * (cfg->x_min + cfg->x_max));
  return DDHC_OK;
}

void ddhc_profile_reset(ddhc_profile *p, ddhc_real x0) {
  p->target = ddhc_clamp(x0, p->cfg.x_min, p->cfg.x_max);
  p->xt = x0;
  p->x = x0;
  p->vt = p->v = p->a = R(0.0);
  p->v_cmd = R(0.0);
  p->velocity_mode = 0;
  for (int i = 0; i < DDHC_PROFILE_TAPS; i++) {
    p->vbuf[i] = R(0.0);
  }
  p->vsum = R(0.0);
  p->head = 0;
}

void ddhc_profile_restart(ddhc_profile *p, ddhc_real x, ddhc_real v) {
  v = ddhc_clamp(v, -p->cfg.v_max, p->cfg.v_max);
  p->xt = x;
  p->x = x;
  p->vt = v;
  p->v = v;
  p->a = R(0.0);
  for (int i = 0; i < DDHC_PROFILE_TAPS; i++) {
    p->vbuf[i] = v;
  }
  p->vsum = v * (ddhc_real)p->ntaps;
}

void ddhc_profile_set_target(ddhc_profile *p, ddhc_real x) {
  p->target = ddhc_clamp(x, p->cfg.x_min, p->cfg.x_max);
  p->velocity_mode = 0;
}

void ddhc_profile_set_velocity(ddhc_profile *p, ddhc_real v) {
  p->v_cmd = ddhc_clamp(v, -p->cfg.v_max, p->cfg.v_max);
  p->velocity_mode = 1;
}

static ddhc_real v_brake(const ddhc_profile *p, ddhc_real s) {
  ddhc_real h = R(0.5) * p->cfg.a_max * p->cfg.ts;
  return s <= R(0.0) ? R(0.0) : -h + RSQRT(h * h + R(2.0) * p->cfg.a_max * s);
}

void ddhc_profile_step(ddhc_profile *p) {
  const ddhc_real ts = p->cfg.ts, dv = p->cfg.a_max * ts;
  ddhc_real v_des;
  if (p->velocity_mode) {
    /* never into the soft limits: the fastest speed that can still stop before them */
    ddhc_real up = v_brake(p, p->cfg.x_max - p->xt), dn = v_brake(p, p->xt - p->cfg.x_min);
    v_des = ddhc_clamp(p->v_cmd, -dn, up);
  } else {
    ddhc_real e = p->target - p->xt;
    v_des = ddhc_sign(e) * ddhc_min(p->cfg.v_max, v_brake(p, RFABS(e)));
  }
  p->vt += ddhc_clamp(v_des - p->vt, -dv, dv);
  ddhc_real xn = p->xt + p->vt * ts;
  if (!p->velocity_mode) {
    ddhc_real e = p->target - p->xt;
    /* arriving: land on the target rather than step over it */
    if ((e >= R(0.0) && xn >= p->target) || (e <= R(0.0) && xn <= p->target)) {
      if (RFABS(p->vt) <= dv) {
        xn = p->target;
        p->vt = R(0.0);
      }
    }
  }
  p->xt = xn;
  ddhc_real vprev = p->v;
  if (p->ntaps <= 1) {
    p->v = p->vt;
    p->x = p->xt;
  } else {
    p->vbuf[p->head] = p->vt;
    p->head = (p->head + 1) % p->ntaps;
    ddhc_real sum = R(0.0);
    int moving = 0;
    for (int i = 0; i < p->ntaps; i++) {
      sum += p->vbuf[i];
      moving |= p->vbuf[i] != R(0.0);
    }
    p->vsum = sum;
    p->v = sum / (ddhc_real)p->ntaps;
    /* the average trails the trapezoid by (n-1)/2 samples; at rest both coincide */
    p->x = moving ? p->x + p->v * ts : p->xt;
  }
  p->a = (p->v - vprev) / ts;
}

int ddhc_profile_done(const ddhc_profile *p) {
  return !p->velocity_mode && p->x == p->target && p->v == R(0.0);
}
