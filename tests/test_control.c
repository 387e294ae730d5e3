/* test_control.c - the drive's control program in the loop with the prototype2 plant:
 * position step and cycle, sensorless positioning over ten cycles with homing, and
 * every fault-injection scenario (detection time, the load held). Figures are printed
 * for the closing notes. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const cols[] = {"cylinder.position_m", "controller.x_ref_m",
                                   "controller.x_sensorless_m", "controller.fault_1",
                                   "line_a.p_Pa", "controller.mode_1", NULL};
enum { X, XREF, XSL, FAULT, PA, MODE };

static ddh_ctrl_status status_of(const tu_run *r) {
  ddh_ctrl_status s;
  assert_int_equal(ddh_ctrl_status_get(r->m, r->d, &s), DDH_OK);
  assert_int_equal(s.active, 1);
  return s;
}

/* 1. position step 0.05 -> 0.30 m with 150 kg */
static void position_step(void **state) {
  (void)state;
  const char *sets[] = {"cylinder.initial_position=50mm",
                        "scenario.position=[[0 s, 50 mm], [0.5 s, 50 mm], [0.501 s, 300 mm]]",
                        "scenario.duration=8s", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "prototype2-position", sets, &o, cols);
  double over = tu_max(&r, X, 0, 8) - 0.30;
  /* settling: the last time outside +-0.5 mm */
  double ts = 0;
  for (int i = 0; i < r.n; i++) {
    if (fabs(r.y[X][i] - 0.30) > 0.5e-3) {
      ts = r.t[i];
    }
  }
  double fin = tu_at(&r, X, 8.0) - 0.30;
  printf("# step 50 -> 300 mm: overshoot %.3f mm, settled (+-0.5 mm) at %.3f s (profile "
         "ends at %.3f s), final error %.3f mm, no fault: %d\n",
         1e3 * over, ts, 0.5 + 0.25 / 0.06 + 0.06 / 0.5 + 0.05, 1e3 * fin,
         status_of(&r).fault == 0);
  assert_true(over <= 1e-3);
  assert_true(ts < 6.0);
  assert_true(fabs(fin) <= 0.5e-3);
  assert_int_equal(status_of(&r).fault, 0);
  tu_free(&r);
}

/* 1b. the paper-like lift/lower cycle: tracking, regeneration, no fault, drain pressure */
static void position_cycle(void **state) {
  (void)state;
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "prototype2-position", NULL, &o, cols);
  double se = 0, emax = 0;
  for (int i = 0; i < r.n; i++) {
    double e = r.y[XREF][i] - r.y[X][i];
    se += e * e;
    emax = fmax(emax, fabs(e));
  }
  double rms = sqrt(se / r.n);
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  double pa = tu_max(&r, PA, 0, 14) - 101325;
  double above = 0;
  for (int i = 1; i < r.n; i++) {
    if (r.y[PA][i] - 101325 > 0.3e6) {
      above += r.t[i] - r.t[i - 1];
    }
  }
  printf("# cycle: tracking error %.3f mm RMS, %.3f mm max; regenerated %.1f J of %.1f J in; "
         "residual %.2g of input; drain (line A) peak %.4f MPa gauge, %.2f s above 0.3 MPa\n",
         1e3 * rms, 1e3 * emax, e.regenerated, e.electrical_in, e.residual / e.electrical_in,
         pa * 1e-6, above);
  /* under the paper's assumptions (ideal pumps) the Case I leakage line stays below its
   * continuous limit; with realistic leakage the closed circuit's oil drifts into line A */
  tu_run ideal;
  const char *isets[] = {"p1.volumetric_efficiency=1", "p2.volumetric_efficiency=1", NULL};
  ddh_run_opts io = {.every = 1e-2};
  tu_simulate(&ideal, "prototype2-position", isets, &io, cols);
  double pa_ideal = tu_max(&ideal, PA, 0, 14) - 101325;
  printf("# cycle with ideal pumps (the paper's assumption): drain peak %.4f MPa gauge, no "
         "fault: %d\n", pa_ideal * 1e-6, status_of(&ideal).fault == 0);
  assert_true(pa_ideal < 0.3e6);
  assert_int_equal(status_of(&ideal).fault, 0);
  tu_free(&ideal);
  assert_true(rms <= 2e-3);
  assert_true(e.regenerated > 0);
  assert_true(fabs(e.residual) < 5e-3 * e.electrical_in);
  assert_int_equal(status_of(&r).fault, 0);
  assert_true(pa < 1e6); /* the short-term limit */
  tu_free(&r);
}

/* A duty cycle of n lift/lower cycles of T = 14 s from t_start: lift 20 -> 300 mm at
 * +0.2 s (4.8 s), hold, lower at +5.5 s (4.7 s), home from +10.4 s to +13.9 s (2 s
 * into the stop, then the balancing, if the low side needs it). home_first: a homing
 * from 0 to t_start, as at switch-on. */
#define DUTY_T 14.0
static void duty_cycle(char *pos, size_t npos, char *home, size_t nhome, char *dur, size_t ndur,
                       int n, double t_start, int home_first) {
  size_t np = 0, nh = 0;
  np += (size_t)snprintf(pos + np, npos - np, "scenario.position=[[0 s, 20 mm]");
  nh += (size_t)snprintf(home + nh, nhome - nh, "scenario.homing=[[0 s, %d]", home_first);
  if (home_first) {
    nh += (size_t)snprintf(home + nh, nhome - nh, ", [%g s, 1], [%g s, 0]", t_start - 0.001,
                           t_start);
  }
  for (int k = 0; k < n; k++) {
    double t0 = t_start + k * DUTY_T;
    np += (size_t)snprintf(pos + np, npos - np,
                           ", [%g s, 20 mm], [%g s, 300 mm], [%g s, 300 mm], [%g s, 20 mm]",
                           t0 + 0.2, t0 + 0.201, t0 + 5.5, t0 + 5.501);
    nh += (size_t)snprintf(home + nh, nhome - nh, ", [%g s, 0], [%g s, 1], [%g s, 1], [%g s, 0]",
                           t0 + 10.4, t0 + 10.401, t0 + 13.9, t0 + 13.901);
  }
  snprintf(pos + np, npos - np, "]");
  snprintf(home + nh, nhome - nh, "]");
  snprintf(dur, ndur, "scenario.duration=%gs", t_start + n * DUTY_T);
}

/* 2. sensorless: ten lift/lower cycles at volumetric efficiency 0.9, homing each cycle */
static void sensorless_ten_cycles(void **state) {
  (void)state;
  char pos[4096], home[4096], dur[64];
  const double T = DUTY_T;
  duty_cycle(pos, sizeof pos, home, sizeof home, dur, sizeof dur, 10, 0.0, 0);
  const char *sets[] = {pos, home, dur, "controller.feedback=sensorless",
                        "p1.volumetric_efficiency=0.9", "p2.volumetric_efficiency=0.9", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "prototype2-position", sets, &o, cols);
  ddh_ctrl_status s = status_of(&r);
  printf("# sensorless, 10 cycles at eta_v 0.9: %d homings, %d balancings, fault: %s (at "
         "%.3f s), line A peak %.4f MPa gauge\n",
         s.homings, s.balances, s.fault_name, s.t_detect,
         1e-6 * (tu_max(&r, PA, 0, 10 * T) - 101325));
  double worst = 0, worst_raw = 0;
  for (int k = 0; k < 10; k++) {
    /* just before homing: the estimate against the truth (the drift homing removes) */
    double t = k * T + 10.39;
    double err = tu_at(&r, XSL, t) - tu_at(&r, X, t);
    double homed = tu_at(&r, XSL, k * T + 13.95) - tu_at(&r, X, k * T + 13.95);
    printf("#   cycle %d: estimate - true before homing %+.3f mm, after %+.3f mm; line A "
           "%.4f MPa gauge\n",
           k + 1, 1e3 * err, 1e3 * homed, 1e-6 * (tu_at(&r, PA, t) - 101325));
    worst = fmax(worst, fabs(err));
    worst_raw = fmax(worst_raw, fabs(homed));
  }
  printf("# worst per-cycle error %.3f mm, worst after homing %.3f mm; last reported drift "
         "%+.3f mm\n",
         1e3 * worst, 1e3 * worst_raw, 1e3 * s.drift);
  assert_int_equal(s.homings, 10);
  assert_int_equal(s.fault, 0);
  assert_true(worst <= 2e-3);
  assert_true(worst_raw <= 0.5e-3);
  tu_free(&r);
}

/* 2b. Case I in normal operation: the leakage-line limit. The closed circuit's leakage
 * (catalogue eta_v 0.95) moves oil into line A, the leakage line, with every cycle;
 * balancing after each homing moves it back, so that line A stays below its continuous
 * 0.3 MPa limit cycle after cycle. Without balancing it climbs until the monitor trips. */
static void case1_drain_limit(void **state) {
  (void)state;
  char pos[4096], home[4096], dur[64];
  const double t_start = 3.0;
  duty_cycle(pos, sizeof pos, home, sizeof home, dur, sizeof dur, 10, t_start, 1);
  const char *sets[] = {pos, home, dur, NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-2};
  tu_simulate(&r, "prototype2-position", sets, &o, cols);
  ddh_ctrl_status s = status_of(&r);
  double tend = t_start + 10 * DUTY_T, peak = tu_max(&r, PA, 0, tend) - 101325;
  double lo = INFINITY, hi = -INFINITY, xerr = 0, start[10];
  for (int k = 0; k < 10; k++) {
    double t0 = t_start + k * DUTY_T;
    double pk = tu_max(&r, PA, t0, t0 + DUTY_T) - 101325, p0 = tu_at(&r, PA, t0 + 0.19) - 101325;
    start[k] = p0;
    xerr = fmax(xerr, fabs(tu_at(&r, X, t0 + 5.4) - 0.30));
    if (k >= 2) {
      lo = fmin(lo, p0);
      hi = fmax(hi, p0);
    }
    printf("#   Case I cycle %d: line A %.4f MPa gauge at the start, peak %.4f MPa\n", k + 1,
           1e-6 * p0, 1e-6 * pk);
  }
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  printf("# Case I, 10 cycles at eta_v 0.95 with balancing: line A peak %.4f MPa gauge "
         "(limit 0.3), start-of-cycle band %.4f..%.4f MPa (cycles 3-10), %d balancings, "
         "fault: %s, worst lift error %.3f mm; %.1f J in per cycle, residual %.2g of input\n",
         1e-6 * peak, 1e-6 * lo, 1e-6 * hi, s.balances, s.fault_name, 1e3 * xerr,
         e.electrical_in / 10, e.residual / e.electrical_in);
  assert_true(fabs(e.residual) < 5e-3 * e.electrical_in);
  assert_true(peak < 0.3e6);
  assert_int_equal(s.fault, 0);
  assert_true(s.balances >= 5);
  assert_true(hi - lo < 0.04e6);
  /* no drift: balancing every second cycle repeats the pair of cycles */
  assert_true(fabs(start[8] - start[2]) < 2e3 && fabs(start[9] - start[3]) < 2e3);
  assert_true(xerr < 1e-3);
  tu_free(&r);

  /* the same without balancing: line A climbs each cycle and the monitor trips */
  duty_cycle(pos, sizeof pos, home, sizeof home, dur, sizeof dur, 4, t_start, 1);
  const char *nsets[] = {pos, home, dur, "controller.balance_above=100MPa",
                         "controller.balance_to=100MPa", NULL};
  tu_simulate(&r, "prototype2-position", nsets, &o, cols);
  s = status_of(&r);
  printf("# Case I without balancing: line A %.4f -> %.4f MPa gauge at the start of cycles 1 "
         "and 4; fault %s at %.1f s\n",
         1e-6 * (tu_at(&r, PA, t_start + 0.19) - 101325),
         1e-6 * (tu_at(&r, PA, t_start + 3 * DUTY_T + 0.19) - 101325), s.fault_name, s.t_detect);
  assert_int_equal(s.fault, 1); /* drain_pressure */
  assert_int_equal(s.balances, 0);
  tu_free(&r);
}

/* 2c. a balance valve that does not open (here: a 0.05 mm bore): the guard keeps the
 * shaft from emptying the stiff cap line (no cavitation), the load stays on its stop, and
 * since line A stays high the monitor reports the leakage-line limit */
static void balance_valve_stuck(void **state) {
  (void)state;
  static const char *const bcols[] = {"line_c.p_Pa", "cylinder.position_m", "motor.speed_rad_s",
                                      "controller.mode_1", "line_a.p_Pa", NULL};
  const char *sets[] = {"scenario.duration=20.5s", "bv.diameter=0.05mm",
                        "scenario.homing=[[0 s, 0], [12.5 s, 0], [12.501 s, 1]]", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "prototype2-position", sets, &o, bcols);
  ddh_ctrl_status s = status_of(&r);
  double t0 = NAN, t1 = NAN, pc = INFINITY, xmax = -INFINITY, wmax = 0;
  for (int i = 0; i < r.n; i++) {
    if (r.y[3][i] == 6) {
      t0 = isnan(t0) ? r.t[i] : t0;
      t1 = r.t[i];
      pc = fmin(pc, r.y[0][i] - 101325);
      xmax = fmax(xmax, r.y[1][i]);
      wmax = fmax(wmax, fabs(r.y[2][i]));
    }
  }
  double pa = tu_at(&r, 4, 20.4) - 101325;
  printf("# balance valve stuck closed: balancing %.2f .. %.2f s, cap line >= %.4f MPa gauge, "
         "shaft <= %.2f rad/s, cylinder <= %.3f mm; line A stays %.4f MPa; fault: %s at %.2f s\n",
         t0, t1, 1e-6 * pc, wmax, 1e3 * xmax, 1e-6 * pa, s.fault_name, s.t_detect);
  assert_int_equal(s.fault, 1); /* drain_pressure: line A above 0.3 MPa for 5 s */
  assert_int_equal(s.faults & (1u << 4), 0u); /* no cavitation */
  assert_int_equal(s.balances, 0);
  assert_true(pc > 0.1e6);
  assert_true(wmax < 10.0);
  assert_true(xmax < 0.1e-3);
  assert_true(pa > 0.3e6);
  tu_free(&r);
}

/* 3. faults: detected within the stated time, the load held within 5 mm */
static void one_fault(const char *label, const char *model, const char *set, double t_fault,
                      int expect, double t_max) {
  const char *sets[] = {set, NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, model, set ? sets : NULL, &o, cols);
  ddh_ctrl_status s = status_of(&r);
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < r.n; i++) {
    if (r.t[i] >= s.t_detect) {
      lo = fmin(lo, r.y[X][i]);
      hi = fmax(hi, r.y[X][i]);
    }
  }
  double moved = fmax(hi - s.x_detect, s.x_detect - lo);
  printf("# fault %-22s injected %.2f s: %s detected after %.1f ms, position change after "
         "detection %.2f mm\n",
         label, t_fault, s.fault_name, 1e3 * (s.t_detect - t_fault), 1e3 * moved);
  assert_int_equal(s.fault, expect);
  assert_true(s.t_detect >= t_fault && s.t_detect - t_fault <= t_max);
  assert_true(moved <= 5e-3);
  assert_int_equal(s.mode, 5);
  tu_free(&r);
}

static void faults(void **state) {
  (void)state;
  one_fault("encoder dropout", "prototype2-position", "faults.encoder_dropout=3s", 3.0, 8, 0.05);
  one_fault("pressure sensor stuck", "prototype2-position", "faults.pressure_stuck=3s", 3.0, 9,
            0.25);
  one_fault("supply power loss", "prototype2-position", "faults.power_loss=3s", 3.0, 11, 0.005);
  one_fault("hose rupture (cap side)", "prototype2-hose-rupture", NULL, 3.0, 12, 0.1);
  one_fault("accumulator B gas loss", "prototype2-position", "acc_b.gas_loss_at=3s", 3.0, 4, 1.0);
}

/* an encoder dropout is safe for the motor too (12.3): before the fault latches the speed
 * loop closes on the back-EMF speed (the shaft reached 212 rad/s, twice its command), and
 * in the safe state, with the valve holding the load, the motor holds zero current (it
 * chattered at +-13 N m, 10.3 N m RMS, drawing 9 100 J instead of some 800 J) */
static void encoder_dropout_safe(void **state) {
  (void)state;
  static const char *const c2[] = {"motor.torque_Nm", "motor.speed_rad_s", "cylinder.position_m",
                                   NULL};
  const char *feedback[] = {"controller.feedback=wire", "controller.feedback=sensorless"};
  for (int k = 0; k < 2; k++) {
    const char *sets[] = {"faults.encoder_dropout=3s", feedback[k], NULL};
    tu_run r;
    ddh_run_opts o = {.every = 1e-3};
    tu_simulate(&r, "prototype2-position", sets, &o, c2);
    ddh_ctrl_status s = status_of(&r);
    ddh_energy e;
    assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
    double w_before = tu_max(&r, 1, 0.0, 3.0), w_between = tu_max(&r, 1, 3.0, s.t_detect + 0.01);
    double sq = 0, xlo = INFINITY, xhi = -INFINITY;
    int n = 0;
    for (int i = 0; i < r.n; i++) {
      if (r.t[i] > s.t_detect + 0.1) {
        sq += r.y[0][i] * r.y[0][i];
        n++;
        xlo = fmin(xlo, r.y[2][i]);
        xhi = fmax(xhi, r.y[2][i]);
      }
    }
    double rms = sqrt(sq / n);
    printf("# encoder dropout (%s): detected after %.1f ms; shaft %.0f rad/s before the fault, "
           "%.0f rad/s until detected; then %.2g N m RMS, the load moves %.3f mm; %.0f J drawn\n",
           feedback[k] + 20, 1e3 * (s.t_detect - 3.0), w_before, w_between, rms,
           1e3 * (xhi - xlo), e.electrical_in);
    assert_int_equal(s.fault, 8);
    assert_true(w_between < 1.25 * w_before);
    assert_true(rms < 0.05);
    assert_true(xhi - xlo < 0.1e-3);
    assert_true(e.electrical_in < 2000);
    tu_free(&r);
  }
}

/* settings the controller refuses: each with a message naming the key and the reason */
static void bad_settings(void **state) {
  (void)state;
  static const struct {
    const char *set[3];
    const char *expect;
  } cases[] = {
      {{"controller.feedback=wire", "controller.wire_encoder=no"}, "needs a wire encoder"},
      {{"controller.speed_rate=3500Hz"}, "must be 1 to 100 times position_rate"},
      {{"faults.stuck_sensor=tank"}, "is not one of cap|rod|low|drain"},
      {{"controller.profile=bezier"}, "is not one of s_curve|trapezoid"},
      {{"scenario.motor_speed=[[0 s, 0 rpm], [1 s, 10 rpm]]"}, "has a speed or torque table"},
      {{"controller.max_jerk=0.1m/s3"}, "longer than the S-curve filter"},
      {{"controller.holding_valve=p1"}, "has type pump, not holding_valve"},
      {{"controller.stroke_max=500mm"}, "must lie in [0, 0.4 m]"},
      {{"controller.max_velocity=-1m/s"}, "max_velocity"},
      {{"controller.speed_observer_bandwidth=1000Hz"}, "too high for speed_rate"},
      {{"scenario.velocity=[[0 s, 0 m/s]]"}, "position or velocity commands, not both"},
      {{"controller.balance_valve=acc_a"}, "has type accumulator, not holding_valve"},
      {{"bv.b=line_b"},
       "must join the cap line \"line_c\" and the low line \"line_a\""},
      {{"bv.default_command=1"}, "a balance valve must be normally closed"},
      {{"controller.balance_to=0.28MPa"}, "balance_to (280000 Pa) must be <= balance_above"},
      {{"controller.balance_speed=5000rpm"}, "above the speed limit"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    int n = 0;
    while (n < 3 && cases[i].set[n]) {
      n++;
    }
    ddh_error err = {0};
    ddh_model *m = NULL;
    ddh_status st = ddh_model_load(tu_model("prototype2-position"), cases[i].set, n, &m, &err);
    if (st == DDH_OK) {
      fail_msg("%s was accepted", cases[i].set[0]);
    }
    assert_null(m);
    if (!strstr(err.msg, cases[i].expect)) {
      fail_msg("%s: message \"%s\" lacks \"%s\"", cases[i].set[0], err.msg, cases[i].expect);
    }
    print_message("%-45s -> %s\n", cases[i].set[0], err.msg);
  }
}

/* the fixed-step integrator against CVODE on the speed-controlled prototype2 cycle */
static void sdirk_matches_cvode(void **state) {
  (void)state;
  const char *pc[] = {"cylinder.position_m", "line_a.p_Pa", "line_b.p_Pa", "line_c.p_Pa", NULL};
  const char *sets[] = {"solver.method=sdirk", NULL};
  tu_run a, b;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&a, "prototype2", NULL, &o, pc);
  tu_simulate(&b, "prototype2", sets, &o, pc);
  double ex = fabs(b.y[0][b.n - 1] - a.y[0][a.n - 1]) / a.y[0][a.n - 1], ep = 0;
  for (int k = 1; k <= 3; k++) {
    ep = fmax(ep, fabs(tu_max(&b, k, 0, 14) - tu_max(&a, k, 0, 14)) / tu_max(&a, k, 0, 14));
  }
  ddh_energy e;
  assert_int_equal(ddh_energy_get(b.m, b.d, &e), DDH_OK);
  double m0 = ddh_oil_mass(b.m, b.d);
  ddh_reset(b.m, b.d, NULL, NULL);
  double drift = fabs(m0 - ddh_oil_mass(b.m, b.d)) / m0;
  printf("# SDIRK (62.5 us) vs CVODE on prototype2: final position %.1e, peak pressures %.1e "
         "relative; its energy residual %.1e of the input, oil mass drift %.1e\n",
         ex, ep, fabs(e.residual) / e.electrical_in, drift);
  assert_true(ex < 1e-5 && ep < 1e-4);
  assert_true(fabs(e.residual) < 1e-6 * e.electrical_in);
  assert_true(drift < 1e-10); /* one-step methods keep linear invariants */
  tu_free(&a);
  tu_free(&b);
}

/* pQ: a cap-pressure limit just above what 200 kg needs governs the lift, bumpless */
static void pq_limit(void **state) {
  (void)state;
  const char *sets[] = {"payload.mass=200kg", "controller.cap_pressure_limit=1.35MPa", NULL};
  const char *pc[] = {"line_c.p_Pa", "controller.mode_1", "controller.speed_ref_rad_s",
                      "cylinder.position_m", "controller.fault_1", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-3};
  tu_simulate(&r, "prototype2-position", sets, &o, pc);
  double pmax = 0, psum = 0, jump = 0;
  int n3 = 0, nlift = 0;
  for (int i = 0; i < r.n; i++) {
    double pg = r.y[0][i] - 101325;
    if (r.t[i] > 1.0 && r.t[i] < 7.0) {
      pmax = fmax(pmax, pg);
      psum += pg;
      nlift++;
    }
    n3 += r.y[1][i] == 3;
    if (i > 0) {
      jump = fmax(jump, fabs(r.y[2][i] - r.y[2][i - 1]));
    }
  }
  double fin = tu_at(&r, 3, 14.0);
  printf("# pQ at 1.35 MPa with 200 kg: %.2f s pressure-limited, cap pressure while lifting "
         "%.3f MPa mean, %.3f MPa peak; largest speed-reference change %.2f rad/s per ms; "
         "back at %.2f mm\n",
         n3 * 1e-3, 1e-6 * psum / nlift, 1e-6 * pmax, jump, 1e3 * fin);
  assert_true(n3 > 500);
  assert_true(psum / nlift <= 1.35e6);
  assert_true(pmax <= 1.45e6);
  assert_true(jump <= 6.0 * 1.0001); /* never more than the slew limit: no jump */
  assert_true(tu_max(&r, 4, 0, 14) == 0);
  assert_near(fin, 0.02, 0.5e-3);
  tu_free(&r);
}

/* arguments: --only NAME or --skip NAME (repeatable) select tests by name; none: all */
/* the pumps' viscosity and suction ratings over a run: time beyond each, summed per kind */
static void pump_ratings(const tu_run *r, double *inlet, double *start, double *run) {
  *inlet = *start = *run = 0.0;
  for (int k = 0; k < ddh_rating_count(r->m); k++) {
    ddh_rating_stat s;
    assert_int_equal(ddh_rating_get(r->m, r->d, k, &s), DDH_OK);
    if (strcmp(s.component, "p1") && strcmp(s.component, "p2")) {
      continue;
    }
    double *slot = !strcmp(s.name, "min_inlet_pressure")    ? inlet
                   : !strcmp(s.name, "max_start_viscosity") ? start
                   : !strcmp(s.name, "max_viscosity")       ? run
                                                            : NULL;
    if (slot) {
      assert_false(isnan(s.limit)); /* the model rates all three */
      *slot += s.time_beyond;
    }
  }
}

/* The Arctic cold start (models/prototype2-cold-start.yaml, its heat capacities scaled by
 * 1/30 so that the warm-up takes 20 s instead of 10 min): with the warm-up no pump turns
 * in oil thicker than its ratings and none sucks below its minimum inlet pressure, and the
 * cycle runs after it; without it (warmup_below removed) the pumps start in 6700 cSt oil. */
static void cold_start_warmup(void **state) {
  (void)state;
  static const char *const ccols[] = {"oil.temperature_K", "controller.mode_1",
                                     "cylinder.position_m", "controller.heat_current_A", NULL};
  const char *sets[] = {"oil.heat_capacity=0.15kJ/K", "steel.heat_capacity=0.2kJ/K",
                        "motor_housing.heat_capacity=0.15kJ/K", "scenario.repeat=3", NULL};
  tu_run r;
  ddh_run_opts o = {.every = 0.1};
  tu_simulate(&r, "prototype2-cold-start", sets, &o, ccols);
  ddh_ctrl_status s = status_of(&r);
  double inlet, start, run;
  pump_ratings(&r, &inlet, &start, &run);
  double xmax = tu_max(&r, 2, s.warmup_start + s.warmup_s, 42.0);
  printf("# cold start -30 degC: warm-up %.2f s, %.1f kJ, oil %.2f -> %.2f degC; then lifts to "
         "%.1f mm; pumps beyond ratings: inlet %.3g s, start viscosity %.3g s, viscosity %.3g s\n",
         s.warmup_s, 1e-3 * s.warmup_J, s.warmup_from_K - 273.15, s.warmup_to_K - 273.15,
         1e3 * xmax, inlet, start, run);
  assert_int_equal(s.fault, 0);
  assert_float_equal(s.warmup_start, 0.0, 1e-3);
  assert_true(s.warmup_s > 5.0 && s.warmup_s < 40.0);
  assert_true(s.warmup_J > 1e3);
  assert_float_equal(s.warmup_from_K, 243.15, 0.06);
  assert_true(s.warmup_to_K >= 277.6 - 0.06); /* warmup_to: 300 cSt + 1 K, 4.45 + 1 degC */
  assert_float_equal(inlet + start + run, 0.0, 0.0);
  assert_true(xmax > 0.29); /* the cycle ran after it */
  tu_free(&r);
  /* without the warm-up */
  const char *cold[] = {"controller.warmup_below=", "scenario.repeat=1", NULL};
  tu_simulate(&r, "prototype2-cold-start", cold, &o, ccols);
  s = status_of(&r);
  pump_ratings(&r, &inlet, &start, &run);
  printf("# without the warm-up: pumps beyond ratings: start viscosity %.3g s, viscosity %.3g s; "
         "drive: %s at %.2f s\n", start, run, s.fault_name, s.t_detect);
  assert_true(isnan(s.warmup_s));
  assert_true(start > 0.05 && run > 0.05);
  tu_free(&r);
}

/* 5. the excavators: in the zonal machine's dig and levelling cycles every joint follows
 * its drive's reference within 1 % of its stroke, without a drive fault, and the swing its
 * operator's within 1 % of the 90 degrees it swings; the conventional machine's operators
 * keep the cylinders within 2 % and the swing, whose hydraulic motor the pump's power limit
 * starves while the boom rises and its crossover reliefs brake, within 20 %; the levelling
 * cycles hold the swing still; both ledgers close */
static void excavator_cycle(const char *model, double within, double swing_within) {
  static const char *const names[3] = {"boom", "arm", "bucket"};
  static const double stroke[3] = {1.25, 1.64, 0.9};
  const bool ls = strstr(model, "-ls") != NULL; /* operators at valves, not drives */
  const char *ecols[] = {"boom_cyl.position_m",
                         ls ? "boom_op.reference_m" : "boom_drive.x_ref_m",
                         "arm_cyl.position_m",
                         ls ? "arm_op.reference_m" : "arm_drive.x_ref_m",
                         "bucket_cyl.position_m",
                         ls ? "bucket_op.reference_m" : "bucket_drive.x_ref_m",
                         "front.tip_y_m",
                         "swing.angle_rad",
                         "swing_op.angle_reference_rad",
                         NULL};
  tu_run r;
  ddh_run_opts o = {.every = 1e-2};
  tu_simulate(&r, model, NULL, &o, ecols);
  for (int k = 0; k < 3; k++) {
    double worst = 0.0, moved = 0.0;
    for (int i = 0; i < r.n; i++) {
      worst = fmax(worst, fabs(r.y[2 * k][i] - r.y[2 * k + 1][i]));
      moved = fmax(moved, fabs(r.y[2 * k][i] - r.y[2 * k][0]));
    }
    ddh_ctrl_status s = {.fault_name = "(no drive)"};
    if (!ls) {
      assert_int_equal(ddh_drive_status_get(r.m, r.d, k, &s), DDH_OK);
      assert_int_equal(s.fault, 0);
    }
    printf("# %s, %s: largest tracking error %.2f mm (%.3f %% of the stroke), moved %.0f mm, "
           "fault: %s\n",
           model, names[k], 1e3 * worst, 100 * worst / stroke[k], 1e3 * moved, s.fault_name);
    assert_true(moved > 0.2);
    assert_true(worst < within * stroke[k]);
  }
  double sworst = 0.0, travel = 0.0;
  for (int i = 0; i < r.n; i++) {
    sworst = fmax(sworst, fabs(r.y[7][i] - r.y[8][i]));
    travel = fmax(travel, fabs(r.y[8][i] - r.y[8][0]));
  }
  printf("# %s, swing: largest tracking error %.2f deg over a %.0f-degree swing\n", model,
         sworst * 57.29577951308232, travel * 57.29577951308232);
  if (strstr(model, "levelling")) {
    assert_true(travel == 0.0 && sworst < 1e-3);
  } else {
    assert_true(fabs(travel - 1.5707963267948966) < 1e-9);
    assert_true(sworst < swing_within * travel);
  }
  ddh_energy e;
  assert_int_equal(ddh_energy_get(r.m, r.d, &e), DDH_OK);
  double in = e.electrical_in + e.fuel;
  printf("# %s: fuel %.1f kJ, electrical %.1f kJ in, %.1f kJ regenerated, residual %.3g of "
         "the input\n",
         model, 1e-3 * e.fuel, 1e-3 * e.electrical_in, 1e-3 * e.regenerated, e.residual / in);
  assert_true(fabs(e.residual) < 1e-3 * in);
  if (strstr(model, "levelling")) { /* the tip stays near its 3.0 m below the foot pin */
    assert_true(tu_min(&r, 6, 1.5, 8.5) > -3.1 && tu_max(&r, 6, 1.5, 8.5) < -2.85);
  }
  tu_free(&r);
}

/* the zonal excavator's units are zones of their own (the front, which they move together,
 * is on none), the swing's drive a fourth: what one unit regenerates the others use at
 * once, and the machine's ledger closes over zones, bus and front */
static void excavator_zones(void) {
  ddh_model *m = tu_load("excavator-zonal", NULL);
  assert_int_equal(ddh_zone_count(m), 4);
  ddh_machine_audit a;
  ddh_error err;
  assert_int_equal(ddh_machine_audit_simulate(m, NULL, &a, &err), DDH_OK);
  double s_bus = a.mech_stored + a.mech_boundary + a.bus_stored, s_zones = 0.0;
  for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
    s_bus += a.bus_loss[g];
  }
  for (int z = 0; z < a.nzones; z++) {
    const ddh_machine_zone *q = &a.zone[z];
    double l = q->stored;
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      l += q->loss[g];
    }
    s_zones += l;
  }
  const double sum = s_bus + s_zones;
  const double net = a.electrical - a.taken_back;
  printf("# excavator-zonal: zones regenerated %.1f kJ, other zones used %.1f kJ at once; the "
         "front did %.1f kJ against the soil; zones + bus + front %.1f kJ against %.1f kJ "
         "supplied net\n",
         1e-3 * a.regenerated, 1e-3 * a.reused, 1e-3 * a.mech_boundary, 1e-3 * sum, 1e-3 * net);
  assert_string_equal(ddh_model_component_name(m, a.zone[3].cylinder), "swing");
  assert_true(a.reused > 0.3 * a.regenerated && a.mech_boundary > 40e3);
  assert_true(fabs(sum + a.residual - net) < 1e-6 * net);
  ddh_machine_audit_free(&a);
  ddh_model_free(m);
}

static void excavator_cycles(void **state) {
  (void)state;
  excavator_zones();
  excavator_cycle("excavator-zonal", 0.01, 0.01);
  excavator_cycle("excavator-zonal-levelling", 0.01, 0.01);
  excavator_cycle("excavator-zonal-genset", 0.01, 0.01);
  /* the conventional swing, braked by its crossover reliefs, overshoots (26 degrees at most
   * on the swing's real inertia: docs/models.md) */
  excavator_cycle("excavator-ls", 0.02, 0.35);
  excavator_cycle("excavator-ls-levelling", 0.02, 0.2);
}

int main(int argc, char **argv) {
  static const struct CMUnitTest all[] = {
      cmocka_unit_test(pq_limit),
      cmocka_unit_test(sdirk_matches_cvode),
      cmocka_unit_test(bad_settings),
      cmocka_unit_test(position_step),
      cmocka_unit_test(position_cycle),
      cmocka_unit_test(sensorless_ten_cycles),
      cmocka_unit_test(case1_drain_limit),
      cmocka_unit_test(balance_valve_stuck),
      cmocka_unit_test(faults),
      cmocka_unit_test(encoder_dropout_safe),
      cmocka_unit_test(cold_start_warmup),
      cmocka_unit_test(excavator_cycles),
  };
  enum { NT = sizeof all / sizeof all[0] };
  struct CMUnitTest tests[NT];
  int only = 0, n = 0;
  for (int i = 1; i + 1 < argc; i += 2) {
    only |= strcmp(argv[i], "--only") == 0;
  }
  for (int k = 0; k < NT; k++) {
    int take = !only;
    for (int i = 1; i + 1 < argc; i += 2) {
      if (strcmp(argv[i + 1], all[k].name) == 0) {
        take = strcmp(argv[i], "--only") == 0 ? 1 : (strcmp(argv[i], "--skip") == 0 ? 0 : take);
      }
    }
    if (take) {
      tests[n++] = all[k];
    }
  }
  if (n == 0 || argc % 2 == 0) {
    fprintf(stderr, "test_control: no test selected (--only NAME / --skip NAME)\n");
    return 1;
  }
  return _cmocka_run_group_tests("test_control", tests, (size_t)n, NULL, NULL);
}
