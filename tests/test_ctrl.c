/* test_ctrl.c - host tests of every block of the drive's control program (ctrl/):
 * PI windup, profile limits, encoder observer, sensorless estimator, safety monitor,
 * against synthetic signals with hand-derived answers. */
#include "testutil.h"

#include "ddhc.h"

#include <stdint.h>
#include <string.h>

/* ---------- PI ---------- */
static void pi_step_response(void **state) {
  (void)state;
  ddhc_pi c;
  ddhc_pi_cfg cfg = {1e-3f, 2.0f, 10.0f, -5.0f, 5.0f, 0.0f};
  assert_int_equal(ddhc_pi_init(&c, &cfg), DDHC_OK);
  /* constant error 0.1: out = kp e + ki e t, exactly linear until the limit */
  for (int k = 0; k < 1000; k++) {
    ddhc_pi_step(&c, 0.1f, 0.0f);
  }
  assert_near(c.out, 2.0 * 0.1 + 10.0 * 0.1 * 0.999, 1e-4);
}

static void pi_no_windup(void **state) {
  (void)state;
  ddhc_pi c;
  ddhc_pi_cfg cfg = {1e-3f, 1.0f, 50.0f, -1.0f, 1.0f, 0.0f};
  assert_int_equal(ddhc_pi_init(&c, &cfg), DDHC_OK);
  for (int k = 0; k < 5000; k++) { /* 5 s deep in saturation */
    ddhc_pi_step(&c, 10.0f, 0.0f);
  }
  assert_true(c.saturated);
  assert_true(c.integ <= 1.0f);
  /* the error reverses: without windup the output leaves the limit at once */
  int k = 0;
  while (ddhc_pi_step(&c, -0.5f, 0.0f) >= 1.0f && k < 1000) {
    k++;
  }
  assert_true(k <= 1);
  /* external limit: tracking keeps the integral at what was applied */
  ddhc_pi_reset(&c, 0.0f);
  for (int j = 0; j < 5000; j++) {
    ddhc_pi_step(&c, 0.5f, 0.0f);
    ddhc_pi_track(&c, 0.2f);
  }
  assert_true(c.integ < 0.2f);
}

static void pi_bad_config(void **state) {
  (void)state;
  ddhc_pi c;
  ddhc_pi_cfg cfg = {0.0f, 1.0f, 1.0f, -1.0f, 1.0f, 0.0f};
  assert_int_equal(ddhc_pi_init(&c, &cfg), DDHC_ERR_CONFIG);
  cfg.ts = 1e-3f;
  cfg.out_min = 2.0f;
  assert_int_equal(ddhc_pi_init(&c, &cfg), DDHC_ERR_CONFIG);
  assert_int_equal(ddhc_pi_init(NULL, &cfg), DDHC_ERR_ARG);
}

/* ---------- profile ---------- */
static void run_profile(int kind, double jerk) {
  ddhc_profile p;
  ddhc_profile_cfg cfg = {1e-3f, 0.06f, 0.5f, (float)jerk, 0.005f, 0.395f, kind};
  assert_int_equal(ddhc_profile_init(&p, &cfg), DDHC_OK);
  ddhc_profile_reset(&p, 0.05f);
  ddhc_profile_set_target(&p, 0.30f);
  double vmax = 0, amax = 0, jmax = 0, xmax = 0, aprev = 0, alast = 0;
  int k = 0;
  for (; k < 20000 && !ddhc_profile_done(&p); k++) {
    ddhc_profile_step(&p);
    vmax = fmax(vmax, fabs(p.v));
    amax = fmax(amax, alast);
    alast = fabs(p.a); /* the landing sample is checked apart */
    if (k > 0) {
      jmax = fmax(jmax, fabs(p.a - aprev) / 1e-3);
    }
    aprev = p.a;
    xmax = fmax(xmax, p.x);
  }
  assert_true(ddhc_profile_done(&p));
  assert_true(p.x == 0.30f);
  assert_true(vmax <= 0.06 * (1 + 1e-5));
  /* the S-curve spreads the landing's extra a_max ts over its window */
  assert_true(amax <= 0.5 * (1 + 1e-3 + (kind == DDHC_SCURVE ? 1.0 / p.ntaps : 0)) + 1e-4);
  assert_true(alast <= 2 * 0.5 * (1 + 1e-3)); /* landing: at most one more a_max ts */
  assert_true(xmax <= 0.30 + 1e-7); /* no overshoot */
  /* the time: 0.25 m at 0.06 m/s plus one v/a of ramps: 4.287 s (+ the S-curve window) */
  double tmin = 0.25 / 0.06 + 0.06 / 0.5;
  assert_between(k * 1e-3, tmin - 0.01, tmin + (kind == DDHC_SCURVE ? 0.5 / jerk : 0) + 0.03);
  if (kind == DDHC_SCURVE) {
    assert_true(jmax <= jerk * 1.05 + 0.5 / 1e-3 / p.ntaps); /* + the landing's share */
  }
}
static void profile_trapezoid(void **state) {
  (void)state;
  run_profile(DDHC_TRAPEZOID, 10.0);
}
static void profile_scurve(void **state) {
  (void)state;
  run_profile(DDHC_SCURVE, 10.0);
}

static void profile_velocity_mode_stops_at_limits(void **state) {
  (void)state;
  ddhc_profile p;
  ddhc_profile_cfg cfg = {1e-3f, 0.06f, 0.5f, 10.0f, 0.005f, 0.395f, DDHC_TRAPEZOID};
  assert_int_equal(ddhc_profile_init(&p, &cfg), DDHC_OK);
  ddhc_profile_reset(&p, 0.3f);
  ddhc_profile_set_velocity(&p, 1.0f); /* beyond v_max, towards the limit */
  double xmax = 0, vmax = 0;
  for (int k = 0; k < 10000; k++) {
    ddhc_profile_step(&p);
    xmax = fmax(xmax, p.x);
    vmax = fmax(vmax, p.v);
  }
  assert_true(vmax <= 0.06 + 1e-6);
  assert_true(xmax <= 0.395 + 1e-6);
  assert_true(xmax >= 0.394);
  /* a bad jerk: the S-curve window would be longer than the buffer */
  cfg.kind = DDHC_SCURVE;
  cfg.j_max = 0.1f;
  assert_int_equal(ddhc_profile_init(&p, &cfg), DDHC_ERR_CONFIG);
}

/* ---------- encoder ---------- */
static void encoder_observer_and_wrap(void **state) {
  (void)state;
  ddhc_encoder e;
  ddhc_encoder_cfg cfg = {2.5e-4f, 4096.0f, 942.0f};
  assert_int_equal(ddhc_encoder_init(&e, &cfg), DDHC_OK);
  /* start just below the 32-bit wrap, run at 100 rad/s */
  uint32_t start = 0xFFFFFF00u;
  ddhc_encoder_reset(&e, start);
  const double w = 100.0, ts = 2.5e-4;
  for (int k = 1; k <= 4000; k++) {
    double ang = w * k * ts;
    uint32_t n = start + (uint32_t)(int64_t)floor(ang * 4096.0 / (2 * DDH_PI));
    ddhc_encoder_step(&e, n);
  }
  /* a constant speed has no steady-state observer error: within one count per sample */
  assert_near(e.speed, w, 2 * DDH_PI / 4096 / ts * 0.05);
  assert_near(ddhc_encoder_angle(&e), w * 4000 * ts, 2 * DDH_PI / 4096);
  assert_true(e.counts > 0); /* went through the wrap */
  cfg.bandwidth = 1e5f;
  assert_int_equal(ddhc_encoder_init(&e, &cfg), DDHC_ERR_CONFIG);
}

/* ---------- estimator ---------- */
static void estimator_leakage_and_homing(void **state) {
  (void)state;
  ddhc_estimator s;
  const double D = 11e-6 / (2 * DDH_PI), A = DDH_PI * 0.03 * 0.03, k = 2e-12;
  ddhc_estimator_cfg cfg = {1e-3f, (float)D, (float)A, (float)k, 0.0f, 0.0f, 2.0f, 0.1f, 0.0f};
  assert_int_equal(ddhc_estimator_init(&s, &cfg), DDHC_OK);
  ddhc_estimator_reset(&s, 0.02f, 0.0f);
  /* synthetic: 100 rad/s for 2 s against 1 MPa; true x = x0 + (D w - k dp) t / A */
  double ang = 0;
  for (int i = 1; i <= 2000; i++) {
    ang = 100.0 * i * 1e-3;
    ddhc_estimator_step(&s, (float)ang, 100.0f, 1e6f, 0, (float)NAN);
  }
  double truth = 0.02 + (D * 100 - k * 1e6) * 2.0 / A;
  double raw = 0.02 + D * 100 * 2.0 / A;
  assert_near(s.x, truth, 1e-5); /* float: 2000 sums of ~1e-4 m at ~0.1 m */
  assert_near(s.x_raw, raw, 1e-5);
  /* homing: stalled at the stop (speed 0) for home_time confirms and reports the drift */
  int homed = 0;
  for (int i = 0; i < 1000 && !homed; i++) { /* the 50 ms speed average settles first */
    homed = ddhc_estimator_step(&s, (float)ang, 0.0f, 0.0f, 1, (float)NAN);
  }
  assert_true(homed);
  assert_near(s.drift, truth, 1e-5);
  assert_true(s.x == 0.0f);
  assert_int_equal(s.homed, 1);
  /* fusion pulls towards the wire encoder */
  cfg.fuse_gain = 5.0f;
  assert_int_equal(ddhc_estimator_init(&s, &cfg), DDHC_OK);
  ddhc_estimator_reset(&s, 0.0f, 0.0f);
  for (int i = 0; i < 2000; i++) {
    ddhc_estimator_step(&s, 0.0f, 0.0f, 0.0f, 0, 0.1f);
  }
  assert_near(s.x, 0.1, 1e-4);
}

/* ---------- the drive and its safety monitor ---------- */
static ddhc_drive_in idle_in(void) {
  ddhc_drive_in in;
  memset(&in, 0, sizeof in);
  in.wire = (float)NAN;
  in.p_cap = 1.0e6f;
  in.p_rod = 0.8e6f;
  in.p_low = 0.2e6f;
  in.p_drain = 0.2e6f;
  in.v_dc = 560.0f;
  in.cmd_mode = DDHC_MODE_POSITION;
  in.cmd_position = 0.02f;
  return in;
}

static int run_until_fault(ddhc_drive *d, ddhc_drive_in *in, int nmax, int noise) {
  ddhc_drive_out out;
  for (int k = 0; k < nmax; k++) {
    if (noise) { /* a live transducer never repeats its reading for long */
      in->p_cap += (k & 1) ? 1000.0f : -1000.0f;
      in->p_rod += (k & 1) ? 1000.0f : -1000.0f;
    }
    ddhc_drive_step(d, in, &out);
    if (out.fault) {
      return k;
    }
  }
  return -1;
}

static void drive_faults(void **state) {
  (void)state;
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  cfg.has_holding_valve = 1;
  ddhc_drive d;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  assert_true(sizeof d <= 2048); /* the RAM budget of one axis */
  /* no fault at rest with plausible readings */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  ddhc_drive_in in = idle_in();
  assert_int_equal(run_until_fault(&d, &in, 8000, 1), -1);
  /* short-term leakage-line limit: at once */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.p_drain = 1.1e6f;
  assert_int_equal(run_until_fault(&d, &in, 100, 1), 0);
  assert_int_equal(d.out.fault, DDHC_FAULT_DRAIN_PRESSURE_PEAK);
  assert_int_equal(d.mode, DDHC_MODE_SAFE);
  assert_int_equal(d.out.valve_open, 0);
  /* continuous limit: after drain_time (5 s = 20000 samples) plus the 10 ms average */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.p_drain = 0.35e6f;
  int k = run_until_fault(&d, &in, 30000, 1);
  assert_between(k * 2.5e-4, 5.0, 5.1);
  assert_int_equal(d.out.fault, DDHC_FAULT_DRAIN_PRESSURE);
  /* power loss: at once, torque off */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.v_dc = 0.0f;
  assert_int_equal(run_until_fault(&d, &in, 10, 1), 0);
  assert_int_equal(d.out.fault, DDHC_FAULT_POWER_LOSS);
  assert_true(d.out.torque_ref == 0.0f);
  /* a frozen pressure while the back-EMF says the shaft turns: sensor fault in stuck_time */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.voltage = 1.3f * 100.0f; /* back-EMF of 100 rad/s */
  k = run_until_fault(&d, &in, 4000, 0);
  assert_true(k >= 0);
  /* the encoder does not turn while the EMF says 100 rad/s: the encoder check fires first */
  assert_int_equal(d.out.fault, DDHC_FAULT_ENCODER);
  assert_between(k * 2.5e-4, 0.02, 0.03);
  /* latched: clearing needs the cause gone */
  ddhc_drive_out out;
  in.clear_faults = 1;
  ddhc_drive_step(&d, &in, &out);
  assert_int_not_equal(out.fault, 0);
  in = idle_in();
  in.clear_faults = 1;
  for (int j = 0; j < 400 && out.fault; j++) { /* the back-EMF filter settles first */
    in.p_cap += (j & 1) ? 1000.0f : -1000.0f;
    ddhc_drive_step(&d, &in, &out);
  }
  assert_int_equal(out.fault, 0);
  assert_int_equal(d.mode, DDHC_MODE_OFF);
  /* cavitation on the low side */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.p_low = 0.0f;
  assert_int_equal(run_until_fault(&d, &in, 10, 1), 0);
  assert_int_equal(d.out.fault, DDHC_FAULT_CAVITATION);
  /* overpressure */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.p_cap = 25e6f;
  run_until_fault(&d, &in, 10, 1);
  assert_int_equal(d.out.fault, DDHC_FAULT_OVERPRESSURE);
  /* over-current */
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.current = 20.0f;
  in.voltage = 20.0f * 8.85f; /* R i: no back-EMF, so no encoder fault */
  run_until_fault(&d, &in, 10, 1);
  assert_int_equal(d.out.fault, DDHC_FAULT_OVER_CURRENT);
  /* following error: the wire says 10 mm off */
  cfg.feedback = 1;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in = idle_in();
  in.wire = 0.01f;
  run_until_fault(&d, &in, 4000, 1);
  assert_int_equal(d.out.fault, DDHC_FAULT_FOLLOWING);
  /* names */
  assert_string_equal(ddhc_fault_name(DDHC_FAULT_ENCODER), "encoder");
  assert_string_equal(ddhc_fault_name(DDHC_FAULT_NONE), "none");
  assert_string_equal(ddhc_fault_name(99), "unknown");
  for (int f = 0; f < DDHC_FAULT_COUNT; f++) {
    assert_string_not_equal(ddhc_fault_name(f), "unknown");
  }
  /* configuration out of range */
  cfg.speed_max = -1.0f;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_ERR_CONFIG);
}

/* pQ: a cap pressure above its limit stops lifting without a jump in the speed reference */
static void drive_pq_bumpless(void **state) {
  (void)state;
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  cfg.p_cap_limit = 2e6f;
  cfg.following_error = 1.0f; /* the synthetic shaft does not turn: */
  cfg.overtorque_time = 100.0f; /* neither check applies */
  ddhc_drive d;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  ddhc_drive_in in = idle_in();
  in.cmd_mode = DDHC_MODE_VELOCITY;
  in.cmd_velocity = 0.05f;
  ddhc_drive_out out;
  float prev = 0.0f, jump = 0.0f;
  int seen = 0;
  for (int k = 0; k < 16000; k++) {
    /* the pressure ramps from 1 to 3 MPa over 4 s */
    in.p_cap = 1e6f + 2e6f * (float)k / 16000.0f + ((k & 1) ? 500.0f : -500.0f);
    in.p_rod += (k & 1) ? 1000.0f : -1000.0f;
    ddhc_drive_step(&d, &in, &out);
    if (k > 4000) {
      jump = fmaxf(jump, fabsf(out.speed_ref - prev));
    }
    prev = out.speed_ref;
    seen |= out.mode == DDHC_MODE_PRESSURE;
  }
  assert_true(seen);
  assert_true(out.speed_ref <= 0.0f); /* above the limit: no more lifting */
  assert_true(jump <= cfg.speed_slew * cfg.ts_speed * 1.0001f);
}

/* Balancing: a synthetic axis whose shaft follows the speed reference; the cylinder (x =
 * theta D1/A1) sits on its stop at 0, where the shaft stalls unless the balance valve
 * bypasses P1; while it is open, P2 lowers the low-side pressure by 2 kPa per radian. */
typedef struct synth_axis {
  double theta, p_low;
  int balancing_seen, valve_before_mode, x_moved;
  double w_min;
} synth_axis;

static void synth_run(ddhc_drive *d, synth_axis *a, ddhc_drive_in *in, int n) {
  const double ts = d->cfg.ts_speed, g = d->cfg.displacement / d->cfg.area;
  ddhc_drive_out out;
  for (int k = 0; k < n; k++) {
    double x = a->theta * g;
    int open = d->out.balance_open;
    double w = d->out.speed_ref;
    if (x <= 0.0 && w < 0.0 && !open) {
      w = 0.0; /* stalled against the stop */
    }
    a->theta += w * ts;
    if (open && w < 0.0) {
      a->p_low += 2e3 * w * ts;
    }
    double noise = (k & 1) ? 1000.0 : -1000.0;
    in->enc_count = (uint32_t)(int64_t)floor(a->theta * 4096.0 / 6.283185307179586);
    in->voltage = (float)(1.3 * w);
    in->p_low = (float)(a->p_low + noise);
    in->p_cap = open ? in->p_low : (float)(x > 0.0 ? 1.0e6 + noise : 0.15e6 + noise);
    in->p_rod = (float)(0.8e6 - noise);
    ddhc_drive_step(d, in, &out);
    if (out.mode == DDHC_MODE_BALANCE) {
      a->balancing_seen = 1;
      a->w_min = fmin(a->w_min, out.speed_ref);
      a->x_moved |= fabsf(out.x_sensorless - d->cfg.estimator.x_home) > 1e-6f;
    }
    if (out.balance_open && out.mode != DDHC_MODE_BALANCE) {
      a->valve_before_mode = 1; /* the valve open outside balancing: never */
    }
  }
}

static void drive_balancing(void **state) {
  (void)state;
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  cfg.has_holding_valve = 1;
  cfg.has_balance_valve = 1;
  cfg.following_error = 1.0f; /* the synthetic axis does not model the load */
  ddhc_drive d;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  synth_axis a = {0.005 * cfg.area / cfg.displacement, 0.30e6, 0, 0, 0, 0.0};
  ddhc_drive_reset(&d, 0.005f, (uint32_t)floor(a.theta * 4096.0 / 6.283185307179586), 1.0f);
  ddhc_drive_in in = idle_in();
  in.cmd_mode = DDHC_MODE_HOMING;
  synth_run(&d, &a, &in, 4 * 4000); /* 4 s: homing, then balancing down to 0.24 MPa */
  assert_int_equal(d.est.homed, 1);
  assert_true(a.balancing_seen);
  assert_int_equal(d.balances, 1);
  assert_int_equal(d.mode, DDHC_MODE_POSITION);
  assert_int_equal(d.out.balance_open, 0);
  assert_int_equal(a.valve_before_mode, 0);
  assert_int_equal(a.x_moved, 0); /* the estimate held while the shaft turned */
  assert_true(a.w_min >= -cfg.balance_speed * 1.0001f && a.w_min < -0.5f * cfg.balance_speed);
  assert_between(a.p_low, 0.235e6, cfg.balance_target);
  assert_int_equal(d.out.fault, 0);
  /* the next homing finds the low side below balance_start: no balancing */
  in.cmd_mode = DDHC_MODE_POSITION;
  in.cmd_position = 0.02f;
  synth_run(&d, &a, &in, 4000);
  a.balancing_seen = 0;
  in.cmd_mode = DDHC_MODE_HOMING;
  synth_run(&d, &a, &in, 4 * 4000);
  assert_int_equal(d.est.homed, 2);
  assert_int_equal(a.balancing_seen, 0);
  assert_int_equal(d.balances, 1);
  /* a move requested while balancing cuts it short: the shaft stops, the valve closes,
   * then the move */
  a.p_low = 0.40e6;
  in.cmd_mode = DDHC_MODE_POSITION;
  synth_run(&d, &a, &in, 4000);
  in.cmd_mode = DDHC_MODE_HOMING;
  a.balancing_seen = 0;
  int k = 0;
  while (!a.balancing_seen && k++ < 5 * 4000) {
    synth_run(&d, &a, &in, 1);
  }
  assert_true(a.balancing_seen);
  synth_run(&d, &a, &in, 400); /* 0.1 s of balancing */
  assert_int_equal(d.out.balance_open, 1);
  in.cmd_mode = DDHC_MODE_POSITION;
  synth_run(&d, &a, &in, 4000);
  assert_int_equal(d.balances, 2);
  assert_int_equal(d.out.balance_open, 0);
  assert_int_equal(a.valve_before_mode, 0);
  assert_true(a.p_low > cfg.balance_target); /* not done */
  assert_true(d.out.x_sensorless > 0.01f);   /* and the move went on */
  /* settings */
  cfg.balance_target = 0.3e6f; /* above balance_start */
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_ERR_CONFIG);
}

/* the cold start: warm-up from 243 K on a synthetic plant whose oil warms by the heating
 * current (0.02 K/(A^2 s)) and the circulation; the shaft follows its speed reference */
static void warm_run(ddhc_drive *d, ddhc_drive_in *in, double *T, double *theta, int n,
                     int *bad, int *reversals) {
  const double ts = d->cfg.ts_speed;
  ddhc_drive_out out = d->out;
  for (int k = 0; k < n; k++) {
    double w = out.speed_ref;
    *T += ts * (0.02 * out.heat_current * out.heat_current + 0.001 * fabs(w));
    *theta += w * ts;
    in->enc_count = (uint32_t)(int64_t)floor(*theta * 4096.0 / 6.283185307179586);
    in->voltage = (float)(1.3 * w);
    in->oil_temp = (float)*T;
    static unsigned tick;
    float noise = (tick++ & 1u) ? 1000.0f : -1000.0f; /* live transducers */
    in->p_cap = 0.3e6f + noise;
    in->p_rod = 0.8e6f - noise;
    in->p_low = 0.2e6f + noise;
    ddhc_drive_step(d, in, &out);
    if (out.mode == DDHC_MODE_WARMUP) {
      /* the load held, the pumps still below warm_turn, within warmup_speed */
      *bad |= out.valve_open;
      *bad |= *T < d->cfg.warm_turn - 0.1 && (fabsf(out.speed_ref) > 0.5f || out.balance_open);
      *bad |= fabsf(out.speed_ref) > d->cfg.warm_speed * 1.0001f;
      static int last;
      int sign = out.speed_ref > 1.0f ? 1 : (out.speed_ref < -1.0f ? -1 : 0);
      *reversals += sign && last && sign != last;
      last = sign ? sign : last;
    }
  }
}

static void drive_warmup(void **state) {
  (void)state;
  ddhc_drive_cfg cfg;
  ddhc_drive_defaults(&cfg);
  cfg.has_holding_valve = 1;
  cfg.has_balance_valve = 1;
  cfg.following_error = 1.0f;
  cfg.has_warmup = 1;
  cfg.warm_below = 273.15f;
  cfg.warm_turn = 262.0f;
  cfg.warm_release = 278.0f;
  cfg.warm_current = 5.0f;
  cfg.warm_reverse = 0.5f;
  cfg.warm_time = 120.0f;
  ddhc_drive d;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  ddhc_drive_in in = idle_in();
  double T = 243.15, theta = 0.0;
  int bad = 0, rev = 0;
  warm_run(&d, &in, &T, &theta, 4, &bad, &rev);
  assert_int_equal(d.out.mode, DDHC_MODE_WARMUP); /* the first request found the oil cold */
  assert_float_equal(d.out.heat_current, 5.0f, 0.0f);
  int k = 0;
  while (d.out.mode == DDHC_MODE_WARMUP && k++ < 200 * 4000) {
    warm_run(&d, &in, &T, &theta, 1, &bad, &rev);
  }
  printf("# warm-up: 243.15 -> %.2f K in %.2f s, %d reversals (fault %s)\n", T, (double)d.t_warm, rev,
         ddhc_fault_name(d.out.fault));
  assert_int_equal(bad, 0);
  assert_int_equal(d.out.mode, DDHC_MODE_POSITION);
  assert_true(T >= cfg.warm_release && T < cfg.warm_release + 0.5);
  assert_true(rev >= 4);
  assert_int_equal(d.out.fault, 0);
  assert_int_equal(d.out.balance_open, 0);
  assert_int_equal(d.out.valve_open, 1);
  /* keeping warm: on below warm_release + 1 K, off above + 3 K */
  warm_run(&d, &in, &T, &theta, 1, &bad, &rev);
  assert_true(d.out.heat_current > 4.9f);
  T = cfg.warm_release + 3.5;
  warm_run(&d, &in, &T, &theta, 1, &bad, &rev);
  assert_float_equal(d.out.heat_current, 0.0f, 0.0f);
  /* a warm start needs none, and neither does one without a reading */
  theta = 0.0;
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  T = 290.0;
  warm_run(&d, &in, &T, &theta, 4, &bad, &rev);
  assert_int_equal(d.out.mode, DDHC_MODE_POSITION);
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  in.oil_temp = (float)NAN;
  ddhc_drive_step(&d, &in, NULL);
  assert_int_equal(d.out.mode, DDHC_MODE_POSITION);
  /* a warm-up longer than warm_time is a fault: the oil never warms here */
  cfg.warm_time = 1.0f;
  cfg.warm_current = 0.0f;
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_OK);
  theta = 0.0;
  ddhc_drive_reset(&d, 0.02f, 0u, 1.0f);
  T = 243.15;
  k = 0;
  while (d.out.fault == 0 && k++ < 2 * 4000) {
    warm_run(&d, &in, &T, &theta, 1, &bad, &rev);
  }
  assert_int_equal(d.out.fault, DDHC_FAULT_WARMUP);
  assert_true(k * 2.5e-4 > 1.0 && k * 2.5e-4 < 1.01);
  assert_int_equal(d.out.mode, DDHC_MODE_SAFE);
  assert_string_equal(ddhc_fault_name(DDHC_FAULT_WARMUP), "warmup_timeout");
  /* settings */
  cfg.warm_turn = 280.0f; /* above warm_release */
  assert_int_equal(ddhc_drive_init(&d, &cfg), DDHC_ERR_CONFIG);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(pi_step_response),
      cmocka_unit_test(pi_no_windup),
      cmocka_unit_test(pi_bad_config),
      cmocka_unit_test(profile_trapezoid),
      cmocka_unit_test(profile_scurve),
      cmocka_unit_test(profile_velocity_mode_stops_at_limits),
      cmocka_unit_test(encoder_observer_and_wrap),
      cmocka_unit_test(estimator_leakage_and_homing),
      cmocka_unit_test(drive_faults),
      cmocka_unit_test(drive_pq_bumpless),
      cmocka_unit_test(drive_balancing),
      cmocka_unit_test(drive_warmup),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
