/* drive.c - the drive's control program: one call per speed-loop sample.
 *
 * Position layer (every pos_divider samples):
 *   profile -> x_ref, v_ref;   w_ff = (v_ref A1 [/ or *] eta_v + k dp)/D1 (see flow_ff)
 *   w_pos = PI(x_ref - x_fb) + w_ff          (anti-windup: own clamp and tracking)
 *   pQ: w = clamp(w_pos, w_lo, w_hi), the bounds from the pressure limiters
 *       w_hi = kp (p_cap,lim - p_cap) + I,  w_lo = -(kp (p_rod,lim - p_rod) + I)
 *   where each I tracks the applied speed while its limiter does not govern and
 *   integrates ki e while it does (override control): a bound meets the applied speed
 *   exactly at its limit, so the change from position to pressure control and back is a
 *   min/max selection without a jump; the position PI tracks the applied speed meanwhile,
 *   so it does not wind up.
 * Speed layer (every sample): w_ref slews towards w at most speed_slew, then
 *   T = PI(w_ref - w) + J dw_ref/dt, within +-torque_max.
 * Safety monitor (every sample): see ddhc_fault; a fault latches, the mode becomes SAFE:
 * the position is latched, a fitted holding valve closes and the motor holds zero
 * speed with holding torque (fitted brake engages); without a valve the position loop
 * holds the latched position if it still has a trustworthy position, else zero speed.
 * On power loss there is no torque: only a valve or brake can hold; both are commanded.
 * Balancing (a fitted balance valve, see ddhc_drive_cfg): on the homing that confirms
 * the stop, if p_low (10 ms average) > balance_start, the valve opens and the shaft turns
 * at -balance_speed (a cap-pressure limiter like homing's bounds it, so a valve that fails
 * to open stalls the motor instead of cavitating the cap) until p_low <= balance_target,
 * balance_time passes or another mode is requested; then the shaft stops, the valve
 * closes and 0.1 s later the stop is held in position mode; the estimate is held meanwhile.
 * Warm-up (a cold start, see ddhc_drive_cfg): a move requested from OFF with the oil below
 * warm_below holds the load, heats the windings with a torque-free current and, once the
 * oil is above warm_turn, circulates through the balance valve (the shaft reversing every
 * warm_reverse, within warm_torque) until warm_release; then it ends as balancing does
 * (stop, valve closes, BALANCE_SETTLE) and the request takes over.
 * Back-EMF speed for the encoder plausibility check: w_emf = (u - R i - L di/dt)/kt,
 * through a 2 ms low-pass. */
#include "ddhc_math.h"

#define FAULT_BIT(f) (1u << (unsigned)(f))
#define EMF_TAU R(0.002)

void ddhc_drive_defaults(ddhc_drive_cfg *c) {
  const ddhc_real d1 = R(11e-6) / DDHC_TWO_PI, a1 = R(2.8274334e-3); /* 11 cm3/rev, 60 mm */
  *c = (ddhc_drive_cfg){0};
  c->ts_speed = R(2.5e-4);
  c->pos_divider = 4;
  c->displacement = d1;
  c->area = a1;
  c->eta_v = R(1.0);
  c->inertia = R(2.03e-3);
  c->pos_kp = R(6000.0);
  c->pos_ki = R(6000.0);
  c->speed_max = R(314.159);
  c->speed_slew = R(6000.0);
  c->speed_kp = R(0.5);
  c->speed_ki = R(10.0);
  c->torque_max = R(13.0);
  c->p_cap_limit = R(10e6);
  c->p_rod_limit = R(10e6);
  c->pq_kp = R(2e-5);
  c->pq_ki = R(4e-4);
  c->p_cap_home = R(0.15e6);
  c->profile = (ddhc_profile_cfg){R(1e-3), R(0.06), R(0.5), R(10.0), R(0.005), R(0.395),
                                  DDHC_SCURVE};
  c->encoder = (ddhc_encoder_cfg){R(2.5e-4), R(4096.0), R(942.0)};
  c->estimator = (ddhc_estimator_cfg){R(1e-3), d1, a1, R(0.0), R(0.0), R(0.0),
                                      R(2.0), R(0.1), R(0.0)};
  c->home_speed_ref = R(0.01);
  c->feedback = 0;
  c->drain_limit = R(0.3e6);
  c->drain_time = R(5.0);
  c->drain_limit_peak = R(1e6);
  c->p_system_max = R(20e6);
  c->p_low_min = R(0.03e6);
  c->overtorque_time = R(1.0);
  c->overspeed = R(366.5);
  c->current_max = R(11.0);
  c->kt = R(1.3);
  c->resistance = R(8.85);
  c->inductance = R(0.02625);
  c->emf_tolerance = R(25.0);
  c->emf_time = R(0.02);
  c->stuck_time = R(0.2);
  c->stuck_speed = R(20.0);
  c->stroke_margin = R(0.004);
  c->v_dc_min = R(400.0);
  c->following_error = R(0.003);
  c->has_holding_valve = 0;
  c->has_brake = 0;
  c->has_balance_valve = 0;
  c->balance_start = R(0.27e6);
  c->balance_target = R(0.24e6);
  c->balance_speed = R(52.36);
  c->balance_time = R(5.0);
  c->has_warmup = 0;
  c->warm_below = R(273.15);
  c->warm_turn = R(263.15);
  c->warm_release = R(283.15);
  c->warm_speed = R(31.4159);
  c->warm_reverse = R(2.0);
  c->warm_current = R(3.5);
  c->warm_torque = R(13.0);
  c->warm_time = R(1800.0);
  c->warm_keep = 1;
}

static int cfg_ok(const ddhc_drive_cfg *c) {
  return ddhc_pos(c->ts_speed) && c->pos_divider >= 1 && c->pos_divider <= 100 &&
         ddhc_pos(c->displacement) && ddhc_pos(c->area) && c->eta_v > R(0.0) &&
         c->eta_v <= R(1.0) && ddhc_nonneg(c->inertia) && ddhc_nonneg(c->pos_kp) &&
         ddhc_nonneg(c->pos_ki) && ddhc_pos(c->speed_max) && ddhc_pos(c->speed_slew) &&
         ddhc_pos(c->speed_kp) && ddhc_nonneg(c->speed_ki) && ddhc_pos(c->torque_max) &&
         ddhc_pos(c->p_cap_limit) && ddhc_pos(c->p_rod_limit) && ddhc_pos(c->pq_kp) &&
         ddhc_nonneg(c->pq_ki) && ddhc_nonneg(c->p_cap_home) && ddhc_pos(c->home_speed_ref) &&
         c->feedback >= 0 && c->feedback <= 2 && ddhc_pos(c->drain_limit) &&
         ddhc_nonneg(c->drain_time) && c->drain_limit_peak >= c->drain_limit &&
         ddhc_pos(c->p_system_max) && !ddhc_isnan(c->p_low_min) &&
         ddhc_nonneg(c->overtorque_time) && ddhc_pos(c->overspeed) &&
         ddhc_pos(c->current_max) && ddhc_pos(c->kt) && ddhc_nonneg(c->resistance) &&
         ddhc_nonneg(c->inductance) && ddhc_pos(c->emf_tolerance) &&
         ddhc_nonneg(c->emf_time) && ddhc_pos(c->stuck_time) && ddhc_pos(c->stuck_speed) &&
         ddhc_nonneg(c->stroke_margin) && ddhc_nonneg(c->v_dc_min) &&
         ddhc_pos(c->following_error) && ddhc_nonneg(c->balance_target) &&
         c->balance_start >= c->balance_target && ddhc_pos(c->balance_speed) &&
         c->balance_speed <= c->speed_max && ddhc_pos(c->balance_time) &&
         (c->has_warmup == 0 || c->has_warmup == 1) && ddhc_pos(c->warm_below) &&
         ddhc_pos(c->warm_turn) && c->warm_turn <= c->warm_release &&
         ddhc_nonneg(c->warm_speed) && c->warm_speed <= c->speed_max &&
         ddhc_pos(c->warm_reverse) && ddhc_nonneg(c->warm_current) &&
         c->warm_current <= c->current_max && ddhc_pos(c->warm_torque) &&
         c->warm_torque <= c->torque_max && ddhc_pos(c->warm_time) &&
         (c->warm_keep == 0 || c->warm_keep == 1);
}

ddhc_status ddhc_drive_init(ddhc_drive *d, const ddhc_drive_cfg *cfg) {
  if (!d || !cfg) {
    return DDHC_ERR_ARG;
  }
  if (!cfg_ok(cfg)) {
    return DDHC_ERR_CONFIG;
  }
  d->cfg = *cfg;
  ddhc_drive_cfg *c = &d->cfg;
  const ddhc_real tsp = c->ts_speed * (ddhc_real)c->pos_divider;
  c->profile.ts = tsp;
  c->encoder.ts = c->ts_speed;
  c->estimator.ts = tsp;
  c->estimator.displacement = c->displacement;
  c->estimator.area = c->area;
  ddhc_pi_cfg pc = {tsp, c->pos_kp, c->pos_ki, -c->speed_max, c->speed_max, R(0.0)};
  ddhc_pi_cfg sc = {c->ts_speed, c->speed_kp, c->speed_ki, -c->torque_max, c->torque_max,
                    R(0.0)};
  ddhc_status st = ddhc_profile_init(&d->prof, &c->profile);
  if (!st) {
    st = ddhc_encoder_init(&d->enc, &c->encoder);
  }
  if (!st) {
    st = ddhc_estimator_init(&d->est, &c->estimator);
  }
  if (!st) {
    st = ddhc_pi_init(&d->pos, &pc);
  }
  if (!st) {
    st = ddhc_pi_init(&d->spd, &sc);
  }
  if (st) {
    return st;
  }
  ddhc_drive_reset(d, c->estimator.x_home, 0u, R(0.0));
  return DDHC_OK;
}

void ddhc_drive_reset(ddhc_drive *d, ddhc_real x0, uint32_t enc_count, ddhc_real torque0) {
  ddhc_profile_reset(&d->prof, x0);
  ddhc_encoder_reset(&d->enc, enc_count);
  ddhc_estimator_reset(&d->est, x0, R(0.0));
  ddhc_pi_reset(&d->pos, R(0.0));
  ddhc_pi_reset(&d->spd, torque0);
  d->pq_hi = d->pq_lo = d->pq_home = R(0.0);
  d->tick = 0;
  d->mode = DDHC_MODE_OFF;
  d->w_pos = R(0.0);
  d->x_hold = x0;
  d->t_drain = d->t_torque = d->t_emf = d->t_stuck_cap = d->t_stuck_rod = R(0.0);
  d->last_p_cap = d->last_p_rod = R(-1e30);
  d->i_prev = R(0.0);
  d->w_emf = R(0.0);
  d->p_drain_f = R(0.0);
  d->p_low_f = R(-1e30); /* set by the first sample */
  d->t_balance = R(0.0);
  d->balances = 0;
  d->balance_phase = 0;
  d->t_pq = R(1.0);
  d->t_warm = d->t_reverse = R(0.0);
  d->warm_dir = R(-1.0);
  d->warm_phase = 0;
  d->warm_done = 0;
  d->warm_circ = 0;
  d->warm_heat = 0;
  d->homing_done = 0;
  d->outside_ok = 0;
  d->out = (ddhc_drive_out){0};
  d->out.x_ref = x0;
  d->out.x_est = x0;
  d->out.x_sensorless = x0;
  d->out.valve_open = !d->cfg.has_holding_valve;
  d->out.brake = d->cfg.has_brake;
}

/* pressure limiter (override with integrator tracking): its speed bound [rad/s] for a
 * margin e [Pa] is kp e + I. While it does not govern, I follows the applied speed, so
 * its bound stays the applied speed plus kp e: above it while e > 0, equal at the limit,
 * and it takes over there without a jump; while it governs, I integrates ki e. */
static ddhc_real pq_bound(const ddhc_drive *d, ddhc_real integ, ddhc_real e) {
  const ddhc_drive_cfg *c = &d->cfg;
  return ddhc_clamp(c->pq_kp * e + integ, -c->speed_max, c->speed_max);
}

static void pq_update(const ddhc_drive *d, ddhc_real *integ, ddhc_real e, int governs,
                      ddhc_real applied) {
  const ddhc_drive_cfg *c = &d->cfg;
  if (governs) {
    *integ += c->ts_speed * (ddhc_real)c->pos_divider * c->pq_ki * e;
  } else {
    *integ = applied;
  }
  *integ = ddhc_clamp(*integ, R(-2.0) * c->speed_max, R(2.0) * c->speed_max);
}

/* homing's limiter: a band below the retracting speed (kh = 6e-4 rad/s per Pa), so that
 * the motion slows before the cap pressure reaches homing_pressure, plus an integral that
 * acts only beyond it; at the stop the chamber is stiff and an override would undershoot
 * into cavitation before it could stop the motor */
#define HOME_KP R(6e-4)
/* balancing's guard, the same limiter on p_cap - p_low/2 with a steeper band: with the
 * valve open p_cap follows p_low and the bound stays well above balance_speed; should the
 * valve not open, P1 empties the stiff cap line and the bound stops the shaft first */
#define BALANCE_KP R(2.4e-3)
#define BALANCE_SETTLE R(0.1) /* [s]: five poppet time constants */
static ddhc_real home_bound(const ddhc_drive *d, ddhc_real *integ, ddhc_real e, ddhc_real k) {
  const ddhc_drive_cfg *c = &d->cfg;
  ddhc_real b = k * e + *integ;
  *integ += c->ts_speed * (ddhc_real)c->pos_divider * R(10.0) * k * e;
  *integ = ddhc_clamp(*integ, R(-2.0) * c->speed_max, R(0.0));
  return ddhc_clamp(b, -c->speed_max, c->speed_max);
}

static ddhc_real flow_ff(const ddhc_drive_cfg *c, ddhc_real v, ddhc_real dp) {
  const ddhc_estimator_cfg *e = &c->estimator;
  ddhc_real w = v * c->area / c->displacement;
  w = v >= R(0.0) ? w / c->eta_v : w * c->eta_v;
  w += e->leak * dp / c->displacement;
  return w > R(0.0) ? w / (R(1.0) - e->leak_drag) : w;
}

static int encoder_bad(const ddhc_drive *d) {
  return (d->out.faults & FAULT_BIT(DDHC_FAULT_ENCODER)) != 0u;
}

static void enter_safe(ddhc_drive *d) {
  d->mode = DDHC_MODE_SAFE;
  d->x_hold = d->out.x_est;
  ddhc_profile_reset(&d->prof, d->x_hold);
}

static void position_layer(ddhc_drive *d, const ddhc_drive_in *in, ddhc_real w_fb) {
  const ddhc_drive_cfg *c = &d->cfg;
  const ddhc_real tsp = c->ts_speed * (ddhc_real)c->pos_divider;
  ddhc_real angle = encoder_bad(d) ? d->est.angle + w_fb * tsp : ddhc_encoder_angle(&d->enc);
  int homing = d->mode == DDHC_MODE_HOMING, homed = 0;
  if (d->mode == DDHC_MODE_BALANCE || (d->mode == DDHC_MODE_WARMUP && c->has_holding_valve)) {
    /* the shaft turns, the cylinder sits on the stop or behind the closed valve */
    ddhc_estimator_anchor(&d->est, angle);
  } else {
    homed = ddhc_estimator_step(&d->est, angle, w_fb, in->p_cap - in->p_low, homing,
                                c->feedback == 2 ? in->wire : (ddhc_real)DDHC_NAN);
  }
  ddhc_real x_fb = (c->feedback == 1 && !ddhc_isnan(in->wire)) ? in->wire : d->est.x;
  d->out.x_sensorless = d->est.x;
  d->out.x_est = x_fb;

  /* balancing ends (when done, or when another mode is requested): the shaft stops with
   * the valve still open, the valve closes, and BALANCE_SETTLE later the stop is held as
   * after a homing (a move that began while the poppet closes would push oil through it) */
  if (d->mode == DDHC_MODE_BALANCE) {
    if (d->balance_phase == 0 &&
        (in->cmd_mode != DDHC_MODE_HOMING || d->p_low_f <= c->balance_target ||
         d->t_balance >= c->balance_time)) {
      d->balance_phase = 1;
    }
    if (d->balance_phase == 1 && RFABS(w_fb) < c->estimator.home_speed) {
      d->balance_phase = 2;
      d->t_balance = R(0.0);
    }
    if (d->balance_phase == 2 && d->t_balance >= BALANCE_SETTLE) {
      d->mode = DDHC_MODE_POSITION;
      d->balances++;
    }
  }
  /* warm-up ends (the oil warm enough, or OFF requested) like balancing: the shaft stops,
   * the valve closes, and BALANCE_SETTLE later the request takes over from OFF */
  if (d->mode == DDHC_MODE_WARMUP) {
    d->t_warm += tsp;
    if (d->warm_phase == 0 &&
        (in->oil_temp >= c->warm_release || in->cmd_mode == DDHC_MODE_OFF)) {
      d->warm_phase = 1;
    }
    if (d->warm_phase == 1 && RFABS(w_fb) < c->estimator.home_speed) {
      d->warm_phase = 2;
      d->t_reverse = R(0.0);
    }
    if (d->warm_phase == 2) {
      d->t_reverse += tsp;
      if (d->t_reverse >= BALANCE_SETTLE) {
        d->warm_done = in->cmd_mode != DDHC_MODE_OFF;
        d->mode = DDHC_MODE_OFF;
        d->warm_circ = 0;
        ddhc_profile_reset(&d->prof, x_fb);
      }
    }
  }
  /* a cold start: a move requested from OFF with the oil below warm_below */
  int req_move = in->cmd_mode == DDHC_MODE_POSITION || in->cmd_mode == DDHC_MODE_VELOCITY ||
                 in->cmd_mode == DDHC_MODE_HOMING;
  if (d->mode == DDHC_MODE_OFF && req_move && c->has_warmup && !d->warm_done) {
    if (in->oil_temp < c->warm_below) {
      d->mode = DDHC_MODE_WARMUP;
      d->t_warm = d->t_reverse = R(0.0);
      d->warm_dir = R(-1.0);
      d->warm_phase = 0;
      d->warm_circ = 0;
      d->x_hold = x_fb;
      d->pq_home = R(0.0);
      ddhc_pi_reset(&d->pos, R(0.0));
    } else {
      d->warm_done = 1; /* warm enough (or no reading): this start needs none */
    }
  }
  /* mode requests */
  if (d->mode != DDHC_MODE_SAFE && d->mode != DDHC_MODE_BALANCE && d->mode != DDHC_MODE_WARMUP) {
    int req = in->cmd_mode;
    if (req == DDHC_MODE_OFF || (req != DDHC_MODE_POSITION && req != DDHC_MODE_VELOCITY &&
                                 req != DDHC_MODE_HOMING)) {
      d->mode = DDHC_MODE_OFF;
      d->warm_done = 0; /* the next start checks the oil again */
    } else if (req == DDHC_MODE_HOMING) {
      if (homed) {
        d->homing_done = 1;
        d->outside_ok = 1; /* parked at the stop, outside the soft limits */
        x_fb = d->est.x;
        d->out.x_est = x_fb;
        ddhc_profile_reset(&d->prof, x_fb);
        ddhc_pi_reset(&d->pos, R(0.0));
        d->mode = DDHC_MODE_POSITION;
        if (c->has_balance_valve && d->p_low_f > c->balance_start) {
          d->mode = DDHC_MODE_BALANCE;
          d->t_balance = R(0.0);
          d->balance_phase = 0;
          d->pq_home = R(0.0);
        }
      } else if (!d->homing_done) {
        d->mode = DDHC_MODE_HOMING;
      }
      if (d->homing_done) {
        ddhc_profile_set_target(&d->prof, d->prof.target);
      }
    } else {
      d->homing_done = 0;
      if (d->mode == DDHC_MODE_OFF || d->mode == DDHC_MODE_HOMING) {
        ddhc_profile_reset(&d->prof, x_fb);
        ddhc_pi_reset(&d->pos, R(0.0));
      }
      d->mode = req;
      if (req == DDHC_MODE_POSITION) {
        ddhc_profile_set_target(&d->prof, in->cmd_position);
      } else {
        ddhc_profile_set_velocity(&d->prof, in->cmd_velocity);
      }
    }
  }
  if (d->mode == DDHC_MODE_OFF) {
    d->w_pos = R(0.0);
    ddhc_profile_reset(&d->prof, x_fb);
    ddhc_pi_reset(&d->pos, R(0.0));
    d->out.x_ref = x_fb;
    d->out.v_ref = R(0.0);
    return;
  }
  ddhc_real w;
  if (d->mode == DDHC_MODE_HOMING) {
    /* no trustworthy position yet: open-loop flow, the pQ bound stalls it at the stop */
    d->out.x_ref = x_fb;
    d->out.v_ref = -c->home_speed_ref;
    w = flow_ff(c, -c->home_speed_ref, in->p_cap - in->p_low);
  } else if (d->mode == DDHC_MODE_BALANCE) {
    d->out.x_ref = x_fb;
    d->out.v_ref = R(0.0);
    w = d->balance_phase ? R(0.0) : -c->balance_speed;
    d->t_balance += tsp;
  } else if (d->mode == DDHC_MODE_WARMUP) {
    /* circulate once the oil is thin enough to turn the pumps, with both valves fitted
     * (the holding valve keeps the load while the balance valve bypasses P1) */
    d->warm_circ = d->warm_circ || (c->has_balance_valve && c->has_holding_valve &&
                                    d->warm_phase == 0 && in->oil_temp >= c->warm_turn);
    d->out.x_ref = d->x_hold;
    d->out.v_ref = R(0.0);
    if (d->warm_circ && d->warm_phase == 0) {
      d->t_reverse += tsp;
      if (d->t_reverse >= c->warm_reverse) {
        d->warm_dir = -d->warm_dir;
        d->t_reverse = R(0.0);
      }
      w = d->warm_dir * c->warm_speed;
    } else if (c->has_holding_valve) {
      w = R(0.0);
    } else {
      w = ddhc_pi_step(&d->pos, d->x_hold - x_fb, R(0.0));
    }
  } else if (d->mode == DDHC_MODE_SAFE && c->has_holding_valve) {
    d->out.x_ref = d->x_hold;
    d->out.v_ref = R(0.0);
    w = R(0.0);
  } else if (d->mode == DDHC_MODE_SAFE && c->feedback != 1 && encoder_bad(d)) {
    d->out.x_ref = d->x_hold;
    d->out.v_ref = R(0.0);
    w = R(0.0);
  } else {
    ddhc_profile_step(&d->prof);
    d->out.x_ref = d->prof.x;
    d->out.v_ref = d->prof.v;
    w = ddhc_pi_step(&d->pos, d->prof.x - x_fb, flow_ff(c, d->prof.v, in->p_cap - in->p_low));
  }
  const ddhc_real e_hi = c->p_cap_limit - in->p_cap, e_lo = c->p_rod_limit - in->p_rod;
  const int homing_now = d->mode == DDHC_MODE_HOMING || d->mode == DDHC_MODE_BALANCE ||
                         (d->mode == DDHC_MODE_WARMUP && d->warm_circ);
  ddhc_real hi = pq_bound(d, d->pq_hi, e_hi);
  ddhc_real lo_rod = -pq_bound(d, d->pq_lo, e_lo);
  ddhc_real lo_home = -c->speed_max;
  if (d->mode == DDHC_MODE_HOMING) {
    lo_home = -home_bound(d, &d->pq_home, in->p_cap - c->p_cap_home, HOME_KP);
  } else if (homing_now) { /* balancing or circulating: the balance valve's guard */
    lo_home = -home_bound(d, &d->pq_home, in->p_cap - R(0.5) * in->p_low, BALANCE_KP);
  }
  if (!homing_now) {
    d->pq_home = R(0.0);
  }
  ddhc_real lo = ddhc_max(lo_rod, lo_home);
  /* a limiter may slow or stop the motion that raises its pressure, never speed up the
   * opposite one (that would overrun the target, e.g. when braking a lowering load) */
  hi = ddhc_max(hi, ddhc_min(w, R(0.0)));
  lo = ddhc_min(lo, ddhc_max(w, R(0.0)));
  if (hi < lo) {
    hi = lo = R(0.5) * (hi + lo);
  }
  ddhc_real wl = ddhc_clamp(w, lo, hi);
  pq_update(d, &d->pq_hi, e_hi, wl == hi && hi < w, wl);
  pq_update(d, &d->pq_lo, e_lo, wl == lo_rod && lo_rod > w, -wl);

  d->out.mode = d->mode;
  if (wl != w) {
    if (d->mode == DDHC_MODE_POSITION || d->mode == DDHC_MODE_VELOCITY) {
      /* a pressure limit governs: the position PI and the profile follow the axis, so that
       * position control resumes from where it is when the limit lets go */
      ddhc_pi_track(&d->pos, wl);
      ddhc_profile_restart(&d->prof, x_fb, wl * c->displacement / c->area);
      d->out.mode = DDHC_MODE_PRESSURE;
    }
  }
  d->w_pos = wl;
}

static void monitor(ddhc_drive *d, const ddhc_drive_in *in, ddhc_real w_fb) {
  const ddhc_drive_cfg *c = &d->cfg;
  const ddhc_real ts = c->ts_speed;
  uint32_t f = 0u;
  if (in->p_drain > c->drain_limit_peak) {
    f |= FAULT_BIT(DDHC_FAULT_DRAIN_PRESSURE_PEAK);
  }
  /* the continuous limit on a 10 ms average, so that transducer noise does not reset
   * the timer */
  d->p_drain_f += ts / (R(0.01) + ts) * (in->p_drain - d->p_drain_f);
  d->t_drain = d->p_drain_f > c->drain_limit ? d->t_drain + ts : R(0.0);
  if (d->t_drain > c->drain_time) {
    f |= FAULT_BIT(DDHC_FAULT_DRAIN_PRESSURE);
  }
  if (in->p_cap > c->p_system_max || in->p_rod > c->p_system_max) {
    f |= FAULT_BIT(DDHC_FAULT_OVERPRESSURE);
  }
  /* the cap side is meant to unload while homing into the stop and while parked there */
  if (in->p_low < c->p_low_min || in->p_rod < c->p_low_min ||
      (d->mode != DDHC_MODE_HOMING && !d->outside_ok && in->p_cap < c->p_low_min)) {
    f |= FAULT_BIT(DDHC_FAULT_CAVITATION);
  }
  d->t_torque = RFABS(d->spd.out) >= R(0.999) * c->torque_max ? d->t_torque + ts : R(0.0);
  if (d->t_torque > c->overtorque_time) {
    f |= FAULT_BIT(DDHC_FAULT_OVER_TORQUE);
  }
  if (RFABS(d->enc.speed) > c->overspeed || RFABS(d->w_emf) > c->overspeed) {
    f |= FAULT_BIT(DDHC_FAULT_OVER_SPEED);
  }
  if (RFABS(in->current) > c->current_max) {
    f |= FAULT_BIT(DDHC_FAULT_OVER_CURRENT);
  }
  d->t_emf = RFABS(d->enc.speed - d->w_emf) > c->emf_tolerance ? d->t_emf + ts : R(0.0);
  if (d->mode == DDHC_MODE_WARMUP && d->t_warm > c->warm_time) {
    f |= FAULT_BIT(DDHC_FAULT_WARMUP);
  }
  if (d->t_emf > c->emf_time) {
    f |= FAULT_BIT(DDHC_FAULT_ENCODER);
  }
  int moving = RFABS(w_fb) > c->stuck_speed;
  d->t_stuck_cap = moving && in->p_cap == d->last_p_cap ? d->t_stuck_cap + ts : R(0.0);
  d->t_stuck_rod = moving && in->p_rod == d->last_p_rod ? d->t_stuck_rod + ts : R(0.0);
  d->last_p_cap = in->p_cap;
  d->last_p_rod = in->p_rod;
  if (d->t_stuck_cap > c->stuck_time || d->t_stuck_rod > c->stuck_time) {
    f |= FAULT_BIT(DDHC_FAULT_PRESSURE_SENSOR);
  }
  if (d->out.x_est >= c->profile.x_min && d->out.x_est <= c->profile.x_max) {
    d->outside_ok = 0; /* back inside after homing */
  }
  if (d->mode != DDHC_MODE_HOMING && d->mode != DDHC_MODE_OFF && !d->outside_ok &&
      (d->out.x_est < c->profile.x_min - c->stroke_margin ||
       d->out.x_est > c->profile.x_max + c->stroke_margin)) {
    f |= FAULT_BIT(DDHC_FAULT_STROKE_LIMIT);
  }
  /* (not while a pressure limit governs, nor for 0.5 s after: the axis is then meant to
   * lag its reference) */
  d->t_pq = d->out.mode == DDHC_MODE_PRESSURE ? R(0.0) : ddhc_min(d->t_pq + ts, R(1.0));
  if ((d->mode == DDHC_MODE_POSITION || d->mode == DDHC_MODE_VELOCITY) && d->t_pq > R(0.5) &&
      RFABS(d->out.x_ref - d->out.x_est) > c->following_error) {
    f |= FAULT_BIT(DDHC_FAULT_FOLLOWING);
  }
  if (in->v_dc < c->v_dc_min) {
    f |= FAULT_BIT(DDHC_FAULT_POWER_LOSS);
  }
  if (in->clear_faults && f == 0u) {
    d->out.faults = 0u;
    d->out.fault = DDHC_FAULT_NONE;
    if (d->mode == DDHC_MODE_SAFE) {
      d->mode = DDHC_MODE_OFF;
    }
    return;
  }
  uint32_t fresh = f & ~d->out.faults;
  if (!fresh) {
    return;
  }
  if (d->out.fault == DDHC_FAULT_NONE) {
    int k = 1;
    while (!(fresh & FAULT_BIT(k))) {
      k++;
    }
    d->out.fault = k;
  }
  d->out.faults |= fresh;
  if (d->mode != DDHC_MODE_SAFE) {
    enter_safe(d);
  }
}

/* the torque-free heating current: while warming up, and after it, to keep the oil warm
 * (a thermostat with 2 K of hysteresis), within the current the torque leaves */
#define KEEP_ON R(1.0)
#define KEEP_OFF R(3.0)
static ddhc_real heat_current(ddhc_drive *d, const ddhc_drive_in *in, int powerless) {
  const ddhc_drive_cfg *c = &d->cfg;
  if (powerless || !c->has_warmup) {
    return R(0.0);
  }
  if (d->mode == DDHC_MODE_WARMUP) {
    return d->warm_phase == 0 ? c->warm_current : R(0.0);
  }
  int operating = d->mode != DDHC_MODE_OFF && d->mode != DDHC_MODE_SAFE;
  if (!c->warm_keep || !d->warm_done || !operating) {
    d->warm_heat = 0;
    return R(0.0);
  }
  if (in->oil_temp < c->warm_release + KEEP_ON) {
    d->warm_heat = 1;
  } else if (!(in->oil_temp <= c->warm_release + KEEP_OFF)) { /* also a lost reading */
    d->warm_heat = 0;
  }
  const ddhc_real imax = R(0.9) * c->current_max;
  const ddhc_real room = imax * imax - in->current * in->current;
  return d->warm_heat && room > R(0.0) ? ddhc_min(c->warm_current, RSQRT(room)) : R(0.0);
}

void ddhc_drive_step(ddhc_drive *d, const ddhc_drive_in *in, ddhc_drive_out *out) {
  const ddhc_drive_cfg *c = &d->cfg;
  const ddhc_real ts = c->ts_speed;
  ddhc_encoder_step(&d->enc, in->enc_count);
  ddhc_real di = (in->current - d->i_prev) / ts;
  d->i_prev = in->current;
  ddhc_real w_raw = (in->voltage - c->resistance * in->current - c->inductance * di) / c->kt;
  d->w_emf += ts / (EMF_TAU + ts) * (w_raw - d->w_emf);
  ddhc_real w_fb = encoder_bad(d) ? d->w_emf : d->enc.speed;
  d->p_low_f = d->p_low_f < R(-1e29) ? in->p_low
                                      : d->p_low_f + ts / (R(0.01) + ts) * (in->p_low - d->p_low_f);
  if (d->tick == 0) {
    position_layer(d, in, w_fb);
  }
  d->tick = (d->tick + 1) % c->pos_divider;
  monitor(d, in, w_fb);
  /* the speed loop closes on the back-EMF speed as soon as the encoder disagrees with it
   * (before the fault latches, emf_time later): a frozen encoder would otherwise let the
   * loop drive the shaft to twice its command in those milliseconds */
  int implausible = RFABS(d->enc.speed - d->w_emf) > c->emf_tolerance;
  w_fb = encoder_bad(d) || implausible ? d->w_emf : d->enc.speed;
  int powerless = (d->out.faults & FAULT_BIT(DDHC_FAULT_POWER_LOSS)) != 0u;
  if (d->mode == DDHC_MODE_SAFE && (c->has_holding_valve || encoder_bad(d))) {
    d->w_pos = R(0.0);
  }
  ddhc_real torque;
  /* safe with the encoder lost and the load held by the valve or the brake: no speed is
   * observable at standstill (the back-EMF vanishes), so the motor holds zero current
   * rather than chatter at its torque limit on an estimate */
  int held = c->has_holding_valve || c->has_brake;
  if (d->mode == DDHC_MODE_OFF || powerless || (d->mode == DDHC_MODE_SAFE && held && encoder_bad(d))) {
    ddhc_pi_reset(&d->spd, R(0.0));
    d->out.speed_ref = R(0.0);
    torque = R(0.0);
  } else {
    /* warming up, within the torque the cold oil is allowed */
    const ddhc_real tl = d->mode == DDHC_MODE_WARMUP ? c->warm_torque : c->torque_max;
    d->spd.cfg.out_min = -tl;
    d->spd.cfg.out_max = tl;
    ddhc_real dw = c->speed_slew * ts;
    ddhc_real wref = d->out.speed_ref + ddhc_clamp(d->w_pos - d->out.speed_ref, -dw, dw);
    ddhc_real ff = c->inertia * (wref - d->out.speed_ref) / ts;
    d->out.speed_ref = wref;
    torque = ddhc_pi_step(&d->spd, wref - w_fb, ff);
  }
  d->out.torque_ref = torque;
  d->out.speed = w_fb;
  int hold = d->mode == DDHC_MODE_SAFE || d->mode == DDHC_MODE_OFF || d->mode == DDHC_MODE_WARMUP;
  d->out.valve_open = c->has_holding_valve ? !hold : 1;
  d->out.brake = c->has_brake && hold;
  d->out.balance_open =
      c->has_balance_valve && ((d->mode == DDHC_MODE_BALANCE && d->balance_phase < 2) ||
                               (d->mode == DDHC_MODE_WARMUP && d->warm_circ && d->warm_phase < 2));
  d->out.heat_current = heat_current(d, in, powerless);
  if (d->mode == DDHC_MODE_SAFE || d->mode == DDHC_MODE_OFF) {
    d->out.mode = d->mode;
  }
  if (out) {
    *out = d->out;
  }
}

/* ---------- restoring a saved drive ---------- */
void ddhc_drive_adopt_config(ddhc_drive *d, const ddhc_drive *model) {
  d->cfg = model->cfg;
  d->prof.cfg = model->prof.cfg;
  d->prof.ntaps = model->prof.ntaps;
  d->enc.cfg = model->enc.cfg;
  d->enc.k1 = model->enc.k1;
  d->enc.k2 = model->enc.k2;
  d->est.cfg = model->est.cfg;
  d->pos.cfg = model->pos.cfg;
  d->spd.cfg = model->spd.cfg;
}

static int finite(ddhc_real x) { return x - x == R(0.0); } /* NaN and infinities fail */
static int flag(int v) { return v == 0 || v == 1; }
static int in(int v, int lo, int hi) { return v >= lo && v <= hi; }

static int all_finite(const ddhc_real *x, int n) {
  for (int i = 0; i < n; i++) {
    if (!finite(x[i])) {
      return 0;
    }
  }
  return 1;
}

static int pi_ok(const ddhc_pi *p) {
  return finite(p->integ) && finite(p->out) && flag(p->saturated);
}

ddhc_status ddhc_drive_check(const ddhc_drive *d) {
  if (!d) {
    return DDHC_ERR_ARG;
  }
  const ddhc_profile *p = &d->prof;
  const ddhc_drive_out *o = &d->out;
  const ddhc_real prof[] = {p->target, p->v_cmd, p->xt, p->vt, p->x, p->v, p->a, p->vsum};
  const ddhc_real enc[] = {d->enc.theta_e, d->enc.speed};
  const ddhc_real est[] = {d->est.x, d->est.x_raw, d->est.angle, d->est.drift, d->est.stall_t,
                           d->est.w_f};
  const ddhc_real own[] = {d->pq_hi,     d->pq_lo,       d->pq_home,     d->w_pos,
                           d->x_hold,    d->t_drain,     d->t_torque,    d->t_emf,
                           d->t_stuck_cap, d->t_stuck_rod, d->last_p_cap, d->last_p_rod,
                           d->i_prev,    d->w_emf,       d->p_drain_f,   d->p_low_f,
                           d->t_balance, d->t_pq,        o->torque_ref,  o->speed_ref,
                           o->x_ref,     o->v_ref,       o->x_est,       o->x_sensorless,
                           o->speed,     o->heat_current, d->t_warm,     d->t_reverse,
                           d->warm_dir};
  int ok = all_finite(prof, (int)(sizeof prof / sizeof prof[0])) &&
           all_finite(p->vbuf, DDHC_PROFILE_TAPS) && flag(p->velocity_mode) &&
           in(p->ntaps, 1, DDHC_PROFILE_TAPS) && in(p->head, 0, p->ntaps - 1) &&
           all_finite(enc, 2) && all_finite(est, (int)(sizeof est / sizeof est[0])) &&
           d->est.homed >= 0 && pi_ok(&d->pos) && pi_ok(&d->spd) &&
           all_finite(own, (int)(sizeof own / sizeof own[0])) &&
           in(d->tick, 0, d->cfg.pos_divider - 1) && in(d->mode, DDHC_MODE_OFF, DDHC_MODE_WARMUP) &&
           in(o->mode, DDHC_MODE_OFF, DDHC_MODE_WARMUP) &&
           in(o->fault, DDHC_FAULT_NONE, DDHC_FAULT_COUNT - 1) &&
           o->faults < FAULT_BIT(DDHC_FAULT_COUNT) && flag(o->valve_open) &&
           flag(o->balance_open) && flag(o->brake) && d->balances >= 0 &&
           in(d->balance_phase, 0, 2) && flag(d->homing_done) && flag(d->outside_ok) &&
           in(d->warm_phase, 0, 2) && flag(d->warm_done) && flag(d->warm_circ) &&
           flag(d->warm_heat) &&
           (d->warm_dir == R(1.0) || d->warm_dir == R(-1.0));
  return ok ? DDHC_OK : DDHC_ERR_CONFIG;
}
