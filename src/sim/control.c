/* control.c - the drive's control program (ctrl/, ddhc_drive) in the loop.
 * Software in the loop: ddhc_drive_step runs every speed-loop sample (default 4 kHz, the
 * position layer on every 4th: 1 kHz); between samples its torque reference and valve
 * command are held (zero-order hold) and the plant is integrated. The sensors it reads
 * are modelled: the encoder gives whole counts of the true shaft angle, the pressure
 * transducers gauge pressure with Gaussian noise (fixed seed) quantized to their
 * resolution, the optional wire encoder the quantized true position; current and voltage
 * come from the converter. Faults of the faults: section act on these sensors and on the
 * supply; physical faults are parameters of the failing component (orifice.opens_at,
 * accumulator.gas_loss_at). See docs/controller.md. */
#include "sim/data.h"

#include <string.h>

#define S ddh_ctrl_par
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
#define OPT (PF_OPT)
const ddh_param ddh_controller_params[] = {
    {"motor", P_COMP, offsetof(S, motor), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "the pmsm it drives (default: the only one)"},
    {"pump", P_COMP, offsetof(S, pump), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "the cap-side pump P1 (default: the pump on the cap line)"},
    {"cylinder", P_COMP, offsetof(S, cylinder), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "the cylinder it positions (default: the only one)"},
    {"holding_valve", P_COMP, offsetof(S, valve), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "load-holding valve it closes in the safe state (default: the only one, if any, "
     "besides the balance valve)"},
    {"balance_valve", P_COMP, offsetof(S, bvalve), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "normally closed holding_valve across the cap-side pump (cap line to low line) that "
     "balancing opens at the stop (default: none)"},
    {"cap_sensor", P_NODE, offsetof(S, cap), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "node of the cap-side pressure transducer (default: the pump's cap line)"},
    {"rod_sensor", P_NODE, offsetof(S, rod), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "node of the rod-side transducer (default: the cylinder's rod node)"},
    {"low_sensor", P_NODE, offsetof(S, low), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "node of the low-side transducer (default: P1's other port)"},
    {"drain_sensor", P_NODE, offsetof(S, drain), "", "", NAN, 0, 0, PF_OPT | PF_PORTOPT,
     "node of the leakage-line transducer (default: P1's drain)"},
    PR(position_rate, "position_rate", "1/s", "Hz", 1000, 1, 1e5, 0, "position-loop rate"),
    PR(speed_rate, "speed_rate", "1/s", "Hz", 4000, 1, 1e6, 0,
       "speed-loop rate: a whole multiple of position_rate"),
    PR(eta_v, "volumetric_efficiency", "", "", 1.0, 0, 1, PF_LOX,
       "feed-forward: volumetric efficiency beyond the leakage model (1: trust the model)"),
    PR(pos_kp, "position_kp", "rad/s/m", "rad/s/m", 6000, 0, 1e9, 0,
       "position loop: motor speed per metre of position error"),
    PR(pos_ki, "position_ki", "rad/s2/m", "rad/s2/m", 6000, 0, 1e10, 0,
       "position loop: integral gain"),
    PR(speed_max, "max_speed", "rad/s", "rpm", NAN, 0, 1e4, OPT | PF_LOX | PF_ANGLE,
       "speed-reference limit (default: the lower of the motor's and the pump's maximum)"),
    PR(speed_slew, "speed_slew", "rad/s2", "rad/s2", 6000, 0, 1e7, PF_LOX,
       "largest rate of change of the speed reference"),
    PR(speed_kp, "speed_kp", "N.m.s", "Nm.s/rad", 0.5, 0, 1e3, PF_LOX | PF_ANGLE,
       "speed-loop proportional gain"),
    PR(speed_ki, "speed_ki", "N.m", "Nm/rad", 10, 0, 1e6, PF_ANGLE, "speed-loop integral gain"),
    PR(torque_max, "max_torque", "N.m", "Nm", NAN, 0, 1e4, OPT | PF_LOX,
       "torque limit (default: the motor's)"),
    PR(p_cap_limit, "cap_pressure_limit", "Pa", "MPa", 10e6, 0, 1e9, PF_LOX,
       "pQ mode: cap pressure (gauge) above which the drive limits lifting speed"),
    PR(p_rod_limit, "rod_pressure_limit", "Pa", "MPa", 10e6, 0, 1e9, PF_LOX,
       "pQ mode: rod pressure (gauge) above which the drive limits retracting speed"),
    PR(pq_kp, "pressure_kp", "rad/s/Pa", "rpm/MPa", 2e-5, 0, 1, PF_LOX,
       "pQ limiter: speed per pascal of pressure error"),
    PR(pq_ki, "pressure_ki", "rad/s2/Pa", "rad/s2/Pa", 4e-4, 0, 1e3, 0, "pQ limiter: integral gain"),
    PR(p_home, "homing_pressure", "Pa", "MPa", 0.15e6, 0, 1e8, 0,
       "homing: cap pressure (gauge) the drive will not pull below, so it stalls at the stop"),
    PR(v_home, "homing_velocity", "m/s", "mm/s", 0.01, 0, 1, PF_LOX, "speed of a homing move"),
    PR(v_max, "max_velocity", "m/s", "mm/s", 0.06, 0, 10, PF_LOX, "profile velocity limit"),
    PR(a_max, "max_acceleration", "m/s2", "m/s2", 0.5, 0, 1e3, PF_LOX,
       "profile acceleration limit"),
    PR(j_max, "max_jerk", "m/s3", "m/s3", 10, 0, 1e6, PF_LOX, "profile jerk limit (S-curve)"),
    PR(x_min, "stroke_min", "m", "mm", NAN, -10, 10, OPT,
       "soft stroke limit, retracted (default: 5 mm)"),
    PR(x_max, "stroke_max", "m", "mm", NAN, -10, 10, OPT,
       "soft stroke limit, extended (default: stroke - 5 mm)"),
    {"profile", P_CHOICE, offsetof(S, profile), "", "s_curve|trapezoid", 0, 0, 0, 0,
     "motion profile: jerk-limited S-curve or trapezoid"},
    {"feedback", P_CHOICE, offsetof(S, feedback), "", "sensorless|wire|fused", 0, 0, 0, 0,
     "position feedback: sensorless estimate, wire encoder, or both fused"},
    PR(cpr, "encoder_counts", "", "", 4096, 4, 1e7, 0,
       "motor encoder counts per revolution (the paper's: 4096)"),
    PR(observer_bw, "speed_observer_bandwidth", "1/s", "Hz", 150, 1, 1e5, 0,
       "bandwidth of the encoder's speed observer"),
    PR(leak, "leakage_coefficient", "m3/s/Pa", "m3/s/Pa", NAN, 0, 1e-6, OPT,
       "estimator: P1 leakage out of the cap line per pascal (default: from P1's parameters)"),
    PR(leak_drag, "drag_leakage", "", "", NAN, 0, 1, OPT,
       "estimator: P1 drag leakage, share of D|w| (default: P1's)"),
    PR(home_speed, "homing_stall_speed", "rad/s", "rpm", 2.0, 0, 1e3, PF_LOX | PF_ANGLE,
       "homing: shaft speed below which the push into the stop counts as stalled"),
    PR(home_time, "homing_stall_time", "s", "ms", 0.1, 0, 100, PF_LOX,
       "homing: stall time that confirms the stop"),
    PR(fuse_gain, "fusion_gain", "1/s", "1/s", 1.0, 0, 1e3, 0,
       "fused feedback: weight of the wire encoder per second"),
    PR(drain_limit, "drain_limit", "Pa", "MPa", NAN, 0, 1e8, OPT | PF_LOX,
       "leakage-line limit, continuous, gauge (default: P1's drain_limit)"),
    PR(bal_start, "balance_above", "Pa", "MPa", NAN, 0, 1e8, OPT | PF_LOX,
       "balance after a homing when the low side is above this, gauge (default: 0.9 "
       "drain_limit)"),
    PR(bal_target, "balance_to", "Pa", "MPa", NAN, 0, 1e8, OPT,
       "balance until the low side is down to this, gauge (default: 0.8 drain_limit)"),
    PR(bal_speed, "balance_speed", "rad/s", "rpm", 52.35987755982988, 0, 1e4, PF_LOX | PF_ANGLE,
       "shaft speed while balancing"),
    PR(bal_time, "balance_time", "s", "s", 5.0, 0, 1e4, PF_LOX, "longest balancing"),
    PR(drain_time, "drain_limit_time", "s", "s", 5.0, 0, 1e4, 0,
       "how long the continuous leakage-line limit may be exceeded"),
    PR(drain_peak, "drain_limit_short", "Pa", "MPa", NAN, 0, 1e8, OPT | PF_LOX,
       "leakage-line limit never to exceed, gauge (default: P1's drain_limit_short)"),
    PR(p_max, "max_pressure", "Pa", "MPa", NAN, 0, 1e9, OPT | PF_LOX,
       "system overpressure, gauge (default: P1's max_pressure)"),
    PR(p_min, "min_pressure", "Pa", "MPa", 0.03e6, -1e6, 1e8, 0,
       "cavitation risk: low-side or rod pressure (gauge) below this"),
    PR(torque_time, "over_torque_time", "s", "s", 1.0, 0, 1e4, 0,
       "torque at its limit for this long is a fault"),
    PR(overspeed, "over_speed", "rad/s", "rpm", NAN, 0, 1e5, OPT | PF_LOX | PF_ANGLE,
       "shaft over-speed (default: 1.1 x max_speed)"),
    PR(current_max, "max_current", "A", "A", NAN, 0, 1e5, OPT | PF_LOX,
       "over-current (default: 1.1 x max_torque / torque_constant)"),
    PR(emf_tol, "emf_tolerance", "rad/s", "rpm", 25, 0, 1e4, PF_LOX | PF_ANGLE,
       "encoder plausibility: largest encoder vs back-EMF speed difference"),
    PR(emf_time, "emf_time", "s", "ms", 0.02, 0, 10, 0,
       "encoder plausibility: how long the difference must last"),
    PR(stuck_time, "stuck_time", "s", "ms", 0.2, 0, 100, PF_LOX,
       "a pressure reading frozen this long while the axis moves is a sensor fault"),
    PR(stuck_speed, "stuck_speed", "rad/s", "rpm", 20, 0, 1e4, PF_LOX | PF_ANGLE,
       "\"moving\" for the frozen-reading check: shaft speed above this"),
    PR(stroke_margin, "stroke_margin", "m", "mm", 0.004, 0, 1, 0,
       "position beyond the soft stroke limits by this much is a fault"),
    PR(v_dc_min, "min_dc_voltage", "V", "V", NAN, 0, 1e4, OPT,
       "DC-bus undervoltage (default: 0.7 x the motor's dc_voltage)"),
    PR(following, "following_error", "m", "mm", 0.003, 0, 1, PF_LOX,
       "position error of the position loop above this is a fault"),
    {"wire_encoder", P_CHOICE, offsetof(S, wire), "", "no|yes", 1, 0, 0, 0,
     "a wire encoder on the cylinder (the paper's prototype has one)"},
    PR(wire_res, "wire_resolution", "m", "mm", 1e-4, 0, 1, PF_LOX, "wire-encoder resolution"),
    PR(p_res, "pressure_resolution", "Pa", "kPa", 1000, 0, 1e7, PF_LOX,
       "pressure-transducer resolution"),
    PR(p_noise, "pressure_noise", "Pa", "kPa", 2000, 0, 1e7, 0,
       "pressure-transducer noise, RMS"),
    PR(seed, "noise_seed", "", "", 1, 0, 4294967295.0, 0, "seed of the sensor noise"),
};
const int ddh_controller_nparams = (int)(sizeof ddh_controller_params / sizeof ddh_controller_params[0]);
#undef S

#define S ddh_faults_par
const ddh_param ddh_faults_params[] = {
    PR(encoder_dropout, "encoder_dropout", "s", "s", NAN, 0, 1e7, OPT,
       "the motor encoder's count freezes at this time"),
    PR(pressure_stuck, "pressure_stuck", "s", "s", NAN, 0, 1e7, OPT,
       "a pressure transducer's reading freezes at this time"),
    {"stuck_sensor", P_CHOICE, offsetof(S, stuck_sensor), "", "cap|rod|low|drain", 0, 0, 0, 0,
     "which transducer freezes"},
    PR(power_loss, "power_loss", "s", "s", NAN, 0, 1e7, OPT,
       "the DC-bus supply fails at this time: no torque, the holding valve de-energizes"),
};
const int ddh_faults_nparams = (int)(sizeof ddh_faults_params / sizeof ddh_faults_params[0]);
#undef S
#undef PR

const ddh_chan ddh_ctrl_chans[] = {
    {"x_ref", "m", "profile position reference"},
    {"v_ref", "m_s", "profile velocity reference"},
    {"x_est", "m", "position the loop feeds back"},
    {"x_sensorless", "m", "sensorless position estimate"},
    {"speed_ref", "rad_s", "speed-loop reference"},
    {"torque_ref", "Nm", "torque reference to the converter"},
    {"mode", "1", "mode: 0 off, 1 position, 2 velocity, 3 pressure-limited, 4 homing, 5 safe, "
     "6 balancing"},
    {"fault", "1", "first latched fault (0 none; see docs/controller.md)"},
    {"valve", "1", "holding-valve command (1 open)"},
    {"drift", "m", "sensorless drift found at the last homing"},
    {"balance_valve", "1", "balance-valve command (1 open)"},
};
const int ddh_ctrl_nchans = (int)(sizeof ddh_ctrl_chans / sizeof ddh_ctrl_chans[0]);

static int only_of(const ddh_model *m, const ddh_ctype *t, int *count) {
  int idx = -1;
  *count = 0;
  for (int i = 0; i < m->ncomps; i++) {
    if (m->comp[i].type == t && i != m->ctrl.bvalve) {
      idx = i;
      (*count)++;
    }
  }
  return idx;
}

static ddh_status pick(ddh_model *m, int *slot, const ddh_ctype *t, const char *key,
                       bool required, ddh_error *err) {
  if (*slot >= 0) {
    if (m->comp[*slot].type != t) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s: controller.%s: \"%s\" has type %s, not %s",
                      m->path, key, m->comp[*slot].name, m->comp[*slot].type->name, t->name);
    }
    return DDH_OK;
  }
  int n;
  *slot = only_of(m, t, &n);
  if (n == 1 || (n == 0 && !required)) {
    return DDH_OK;
  }
  *slot = -1;
  return ddh_fail(err, DDH_ERR_NETLIST,
                  "%s: controller.%s: the model has %d %s components; name the one the drive "
                  "controls",
                  m->path, key, n, t->name);
}

ddh_status ddh_ctrl_setup(ddh_model *m, bool given, ddh_error *err) {
  (void)given;
  if (!m->has_ctrl) {
    return DDH_OK;
  }
  ddh_ctrl_par *c = &m->ctrl;
  if (c->bvalve >= 0 && m->comp[c->bvalve].type != &ddh_type_holding_valve) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: controller.balance_valve: \"%s\" has type %s, not holding_valve", m->path,
                    m->comp[c->bvalve].name, m->comp[c->bvalve].type->name);
  }
  ddh_status st = pick(m, &c->motor, &ddh_type_pmsm, "motor", true, err);
  st = st ? st : pick(m, &c->cylinder, &ddh_type_cylinder, "cylinder", true, err);
  st = st ? st : pick(m, &c->valve, &ddh_type_holding_valve, "holding_valve", false, err);
  if (st) {
    return st;
  }
  const ddh_cylinder *cy = &m->comp[c->cylinder].u.cylinder;
  int capline = cy->cap;
  if (c->valve >= 0) {
    const ddh_holding_valve *v = &m->comp[c->valve].u.hvalve;
    capline = v->b == cy->cap ? v->a : (v->a == cy->cap ? v->b : -1);
    if (capline < 0) {
      return ddh_fail(err, DDH_ERR_NETLIST,
                      "%s: controller.holding_valve: \"%s\" does not sit on the cap node \"%s\" "
                      "of cylinder \"%s\"",
                      m->path, m->comp[c->valve].name, m->node[cy->cap].name,
                      m->comp[c->cylinder].name);
    }
  }
  if (c->pump < 0) {
    int n = 0;
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *p = &m->comp[i];
      if (p->type == &ddh_type_pump && (p->u.pump.a == capline || p->u.pump.b == capline)) {
        c->pump = i;
        n++;
      }
    }
    if (n != 1) {
      c->pump = -1;
      return ddh_fail(err, DDH_ERR_NETLIST,
                      "%s: controller.pump: %d pumps sit on the cap line \"%s\"; name the one "
                      "the estimator integrates",
                      m->path, n, m->node[capline].name);
    }
  } else if (m->comp[c->pump].type != &ddh_type_pump) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: controller.pump: \"%s\" has type %s, not pump",
                    m->path, m->comp[c->pump].name, m->comp[c->pump].type->name);
  }
  const ddh_pump *p1 = &m->comp[c->pump].u.pump;
  const ddh_pmsm *mo = &m->comp[c->motor].u.pmsm;
  if (mo->table_speed >= 0 || mo->table_torque >= 0) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: scenario: motor \"%s\" has a speed or torque table and the drive "
                    "program commands it too; give one of them",
                    m->path, m->comp[c->motor].name);
  }
  if (p1->shaft != c->motor) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: controller: pump \"%s\" is not on the shaft of motor \"%s\" (a gearbox "
                    "between them is not supported by the controller)",
                    m->path, m->comp[c->pump].name, m->comp[c->motor].name);
  }
  if (p1->a != capline && p1->b != capline) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: controller.pump: \"%s\" is not on the cap line",
                    m->path, m->comp[c->pump].name);
  }
  double sign = p1->b == capline ? 1.0 : -1.0; /* + speed delivers into the cap */
  if (sign < 0) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: controller.pump: \"%s\" must deliver into the cap line at positive "
                    "speed (port b on the cap line)",
                    m->path, m->comp[c->pump].name);
  }
  if (c->cap < 0) {
    c->cap = capline;
  }
  if (c->rod < 0) {
    c->rod = cy->rod;
  }
  if (c->low < 0) {
    c->low = p1->a;
  }
  if (c->drain < 0) {
    c->drain = p1->drain;
  }
  if (isnan(c->speed_max)) {
    c->speed_max = mo->speed_max < p1->max_speed ? mo->speed_max : p1->max_speed;
  }
  if (isnan(c->torque_max)) {
    c->torque_max = mo->torque_max;
  }
  if (isnan(c->x_min)) {
    c->x_min = 0.005;
  }
  if (isnan(c->x_max)) {
    c->x_max = cy->stroke - 0.005;
  }
  if (isnan(c->leak)) {
    c->leak = p1->ki + p1->ke;
  }
  if (isnan(c->leak_drag)) {
    c->leak_drag = p1->drag_leakage;
  }
  if (isnan(c->drain_limit)) {
    c->drain_limit = p1->drain_limit;
  }
  if (isnan(c->drain_peak)) {
    c->drain_peak = p1->drain_limit_short;
  }
  if (isnan(c->bal_start)) {
    c->bal_start = 0.9 * c->drain_limit;
  }
  if (isnan(c->bal_target)) {
    c->bal_target = 0.8 * c->drain_limit;
  }
  if (c->bvalve >= 0) {
    const ddh_comp *bv = &m->comp[c->bvalve];
    const ddh_holding_valve *v = &bv->u.hvalve;
    if (!((v->a == capline && v->b == p1->a) || (v->b == capline && v->a == p1->a))) {
      return ddh_fail(err, DDH_ERR_NETLIST,
                      "%s: controller.balance_valve: \"%s\" must join the cap line \"%s\" and "
                      "the low line \"%s\" of pump \"%s\" (it bypasses that pump)",
                      m->path, bv->name, m->node[capline].name, m->node[p1->a].name,
                      m->comp[c->pump].name);
    }
    if (v->cmd0 >= 0.5) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: default_command %g: a balance valve must be normally closed "
                      "(default_command: 0), or the load falls without the drive",
                      m->path, bv->line, bv->name, v->cmd0);
    }
    if (c->bal_target > c->bal_start) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: controller: balance_to (%g Pa) must be <= balance_above (%g Pa)",
                      m->path, c->bal_target, c->bal_start);
    }
    if (c->bal_speed > c->speed_max) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: controller.balance_speed %.6g rpm is above the speed limit %.6g rpm "
                      "(max_speed)",
                      m->path, c->bal_speed * 30.0 / DDH_PI, c->speed_max * 30.0 / DDH_PI);
    }
  }
  if (isnan(c->p_max)) {
    c->p_max = p1->max_pressure;
  }
  if (isnan(c->overspeed)) {
    c->overspeed = 1.1 * c->speed_max;
  }
  if (isnan(c->current_max)) {
    c->current_max = 1.1 * c->torque_max / mo->kt;
  }
  if (isnan(c->v_dc_min)) {
    c->v_dc_min = 0.7 * mo->dc_voltage;
  }
  double ratio = c->speed_rate / c->position_rate;
  if (fabs(ratio - floor(ratio + 0.5)) > 1e-9 || ratio < 1 || ratio > 100) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller.speed_rate (%g Hz) must be 1 to 100 times position_rate (%g Hz)",
                    m->path, c->speed_rate, c->position_rate);
  }
  if (!(c->x_min < c->x_max) || c->x_min < 0 || c->x_max > cy->stroke) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller: stroke_min %g m and stroke_max %g m must lie in [0, %g m] "
                    "in that order",
                    m->path, c->x_min, c->x_max, cy->stroke);
  }
  double tsp = 1.0 / c->position_rate;
  if (c->profile == 0 && c->a_max / (c->j_max * tsp) > DDHC_PROFILE_TAPS) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller: max_acceleration/max_jerk = %g s is longer than the S-curve "
                    "filter's %d position samples (%g s); raise max_jerk",
                    m->path, c->a_max / c->j_max, DDHC_PROFILE_TAPS, DDHC_PROFILE_TAPS * tsp);
  }
  if (c->observer_bw * 2.0 * DDH_PI / c->speed_rate > 0.5) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller.speed_observer_bandwidth %g Hz is too high for speed_rate "
                    "%g Hz (at most speed_rate / 12.6)",
                    m->path, c->observer_bw, c->speed_rate);
  }
  if (c->fuse_gain * tsp > 1.0) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: controller.fusion_gain %g 1/s is above position_rate",
                    m->path, c->fuse_gain);
  }
  if (c->drain_peak < c->drain_limit) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller: drain_limit_short (%g Pa) must be >= drain_limit (%g Pa)",
                    m->path, c->drain_peak, c->drain_limit);
  }
  ddhc_drive_cfg *d = &m->dcfg;
  ddhc_drive_defaults(d);
  m->ctrl_ts = 1.0 / c->speed_rate;
  d->ts_speed = (ddhc_real)m->ctrl_ts;
  d->pos_divider = (int)floor(ratio + 0.5);
  d->displacement = (ddhc_real)p1->displacement;
  d->area = (ddhc_real)cy->a1;
  d->eta_v = (ddhc_real)c->eta_v;
  d->inertia = (ddhc_real)mo->j_total;
  d->pos_kp = (ddhc_real)c->pos_kp;
  d->pos_ki = (ddhc_real)c->pos_ki;
  d->speed_max = (ddhc_real)c->speed_max;
  d->speed_slew = (ddhc_real)c->speed_slew;
  d->speed_kp = (ddhc_real)c->speed_kp;
  d->speed_ki = (ddhc_real)c->speed_ki;
  d->torque_max = (ddhc_real)c->torque_max;
  d->p_cap_limit = (ddhc_real)c->p_cap_limit;
  d->p_rod_limit = (ddhc_real)c->p_rod_limit;
  d->pq_kp = (ddhc_real)c->pq_kp;
  d->pq_ki = (ddhc_real)c->pq_ki;
  d->p_cap_home = (ddhc_real)c->p_home;
  d->profile = (ddhc_profile_cfg){(ddhc_real)tsp, (ddhc_real)c->v_max, (ddhc_real)c->a_max,
                                  (ddhc_real)c->j_max, (ddhc_real)c->x_min, (ddhc_real)c->x_max,
                                  c->profile == 0 ? DDHC_SCURVE : DDHC_TRAPEZOID};
  d->encoder = (ddhc_encoder_cfg){(ddhc_real)m->ctrl_ts, (ddhc_real)c->cpr,
                                  (ddhc_real)(2.0 * DDH_PI * c->observer_bw)};
  d->estimator = (ddhc_estimator_cfg){(ddhc_real)tsp, d->displacement, d->area,
                                      (ddhc_real)c->leak, (ddhc_real)c->leak_drag, (ddhc_real)0,
                                      (ddhc_real)c->home_speed, (ddhc_real)c->home_time,
                                      (ddhc_real)c->fuse_gain};
  d->home_speed_ref = (ddhc_real)c->v_home;
  d->feedback = c->feedback;
  if (c->feedback != 0 && !c->wire) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: controller.feedback: \"%s\" needs a wire encoder (wire_encoder: yes)",
                    m->path, c->feedback == 1 ? "wire" : "fused");
  }
  d->drain_limit = (ddhc_real)c->drain_limit;
  d->drain_time = (ddhc_real)c->drain_time;
  d->drain_limit_peak = (ddhc_real)c->drain_peak;
  d->p_system_max = (ddhc_real)c->p_max;
  d->p_low_min = (ddhc_real)c->p_min;
  d->overtorque_time = (ddhc_real)c->torque_time;
  d->overspeed = (ddhc_real)c->overspeed;
  d->current_max = (ddhc_real)c->current_max;
  d->kt = (ddhc_real)mo->kt;
  d->resistance = (ddhc_real)mo->r_eq;
  d->inductance = (ddhc_real)mo->l_eq;
  d->emf_tolerance = (ddhc_real)c->emf_tol;
  d->emf_time = (ddhc_real)c->emf_time;
  d->stuck_time = (ddhc_real)c->stuck_time;
  d->stuck_speed = (ddhc_real)c->stuck_speed;
  d->stroke_margin = (ddhc_real)c->stroke_margin;
  d->v_dc_min = (ddhc_real)c->v_dc_min;
  d->following_error = (ddhc_real)c->following;
  d->has_holding_valve = c->valve >= 0;
  d->has_brake = 0;
  d->has_balance_valve = c->bvalve >= 0;
  d->balance_start = (ddhc_real)c->bal_start;
  d->balance_target = (ddhc_real)c->bal_target;
  d->balance_speed = (ddhc_real)c->bal_speed;
  d->balance_time = (ddhc_real)c->bal_time;
  ddhc_drive probe;
  if (ddhc_drive_init(&probe, d) != DDHC_OK) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: controller: the drive program refuses these settings (a gain, limit "
                    "or time is outside its range; see docs/controller.md)",
                    m->path);
  }
  return DDH_OK;
}

/* ---------- the loop ---------- */

/* xorshift64* uniform in (0, 1) and a Gaussian by Box-Muller */
static double uniform(uint64_t *s) {
  *s ^= *s >> 12;
  *s ^= *s << 25;
  *s ^= *s >> 27;
  uint64_t v = *s * 2685821657736338717ull;
  return ((double)(v >> 11) + 0.5) / 9007199254740992.0;
}
static double gauss(uint64_t *s) {
  double u1 = uniform(s), u2 = uniform(s);
  return sqrt(-2.0 * log(u1)) * cos(2.0 * DDH_PI * u2);
}

static double transducer(const ddh_model *m, ddh_data *d, int node, double p) {
  const ddh_ctrl_par *c = &m->ctrl;
  (void)node;
  double v = p - m->env.ambient_pressure;
  if (c->p_noise > 0) {
    v += c->p_noise * gauss(&d->rng);
  }
  return floor(v / c->p_res + 0.5) * c->p_res;
}

static uint32_t encoder_count(const ddh_model *m, double angle) {
  double n = floor(angle * m->ctrl.cpr / (2.0 * DDH_PI));
  return (uint32_t)(int64_t)n; /* the counter's wrap is the cast's modulo */
}

void ddh_ctrl_reset(const ddh_model *m, ddh_data *d) {
  const ddh_ctrl_par *c = &m->ctrl;
  const ddh_comp *mo = &m->comp[c->motor], *cy = &m->comp[c->cylinder];
  ddhc_drive_init(&d->drive, &m->dcfg); /* checked by ddh_ctrl_setup */
  d->rng = (uint64_t)c->seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
  double torque0 = d->w.tq[c->motor];
  uint32_t n0 = encoder_count(m, d->x[mo->x + 1]);
  ddhc_drive_reset(&d->drive, (ddhc_real)d->x[cy->x], n0, (ddhc_real)torque0);
  d->enc_frozen = n0;
  memset(d->stuck, 0, sizeof d->stuck);
  d->ctrl_k = 0;
  d->t_detect = NAN;
  d->x_detect = NAN;
  d->w.in_torque[c->motor] = torque0;
  if (c->valve >= 0) {
    d->w.in_cmd[c->valve] = 1.0;
  }
  if (c->bvalve >= 0) {
    d->w.in_cmd[c->bvalve] = 0.0;
  }
  memset(&d->dout, 0, sizeof d->dout);
  d->dout = d->drive.out;
}

/* One controller sample at time t: read the sensors off the state, step, apply. */
int ddh_ctrl_sample(const ddh_model *m, ddh_data *d, double t) {
  const ddh_ctrl_par *c = &m->ctrl;
  const ddh_faults_par *f = &m->faults;
  if (ddh_rhs_eval(m, &d->w, t, d->x, d->dx)) {
    return 1;
  }
  const ddh_comp *mo = &m->comp[c->motor], *cy = &m->comp[c->cylinder];
  ddhc_drive_in in;
  memset(&in, 0, sizeof in);
  uint32_t n = encoder_count(m, d->x[mo->x + 1]);
  if (!isnan(f->encoder_dropout) && t >= f->encoder_dropout) {
    n = d->enc_frozen; /* a broken line: the count stops */
  } else {
    d->enc_frozen = n;
  }
  in.enc_count = n;
  in.wire = c->wire ? (ddhc_real)(floor(d->x[cy->x] / c->wire_res + 0.5) * c->wire_res)
                    : (ddhc_real)NAN;
  const int nodes[4] = {c->cap, c->rod, c->low, c->drain};
  double pv[4];
  for (int i = 0; i < 4; i++) {
    pv[i] = transducer(m, d, nodes[i], d->w.p[nodes[i]]);
  }
  if (!isnan(f->pressure_stuck) && t >= f->pressure_stuck) {
    pv[f->stuck_sensor] = d->stuck[f->stuck_sensor];
  }
  memcpy(d->stuck, pv, sizeof pv);
  in.p_cap = (ddhc_real)pv[0];
  in.p_rod = (ddhc_real)pv[1];
  in.p_low = (ddhc_real)pv[2];
  in.p_drain = (ddhc_real)pv[3];
  in.current = (ddhc_real)d->x[mo->x + 2];
  in.voltage = (ddhc_real)d->w.sc[mo->s + 3];
  bool powered = isnan(f->power_loss) || t < f->power_loss;
  in.v_dc = powered ? (ddhc_real)mo->u.pmsm.dc_voltage : (ddhc_real)0;
  if (m->table_home >= 0 && ddh_table_eval(&m->tables[m->table_home], t) > 0.5) {
    in.cmd_mode = DDHC_MODE_HOMING;
  } else if (!isnan(d->cmd_pos)) {
    in.cmd_mode = DDHC_MODE_POSITION;
    in.cmd_position = (ddhc_real)d->cmd_pos;
  } else if (!isnan(d->cmd_vel)) {
    in.cmd_mode = DDHC_MODE_VELOCITY;
    in.cmd_velocity = (ddhc_real)d->cmd_vel;
  } else if (m->table_pos >= 0) {
    in.cmd_mode = DDHC_MODE_POSITION;
    in.cmd_position = (ddhc_real)ddh_table_eval(&m->tables[m->table_pos], t);
  } else if (m->table_vel >= 0) {
    in.cmd_mode = DDHC_MODE_VELOCITY;
    in.cmd_velocity = (ddhc_real)ddh_table_eval(&m->tables[m->table_vel], t);
  } else {
    /* homing only: hold where homing left the axis */
    in.cmd_mode = DDHC_MODE_HOMING;
  }
  ddhc_drive_step(&d->drive, &in, &d->dout);
  if (d->dout.fault != DDHC_FAULT_NONE && isnan(d->t_detect)) {
    d->t_detect = t;
    d->x_detect = d->x[cy->x];
  }
  /* the plant: no torque and a de-energized (closed) valve without supply */
  d->w.in_torque[c->motor] = powered ? (double)d->dout.torque_ref : 0.0;
  if (c->valve >= 0) {
    d->w.in_cmd[c->valve] = powered && d->dout.valve_open ? 1.0 : 0.0;
  }
  if (c->bvalve >= 0) {
    d->w.in_cmd[c->bvalve] = powered && d->dout.balance_open ? 1.0 : 0.0;
  }
  d->ctrl_k++;
  return 0;
}

void ddh_ctrl_outputs(const ddh_model *m, const ddh_data *d, double *y) {
  const ddhc_drive_out *o = &d->dout;
  double *q = y + m->yctrl;
  q[0] = o->x_ref;
  q[1] = o->v_ref;
  q[2] = o->x_est;
  q[3] = o->x_sensorless;
  q[4] = o->speed_ref;
  q[5] = o->torque_ref;
  q[6] = o->mode;
  q[7] = o->fault;
  q[8] = o->valve_open;
  q[9] = d->drive.est.drift;
  q[10] = o->balance_open;
}

ddh_status ddh_ctrl_status_get(const ddh_model *m, const ddh_data *d, ddh_ctrl_status *s) {
  if (!m || !d || !s || d->m != m) {
    return DDH_ERR_ARG;
  }
  memset(s, 0, sizeof *s);
  s->fault_name = ddhc_fault_name(0);
  s->t_detect = NAN;
  s->x_detect = NAN;
  s->drift = NAN;
  s->x_sensorless = NAN;
  if (!m->has_ctrl) {
    return DDH_OK;
  }
  const ddhc_drive_out *o = &d->dout;
  s->active = 1;
  s->mode = o->mode;
  s->fault = o->fault;
  s->fault_name = ddhc_fault_name(o->fault);
  s->faults = o->faults;
  s->t_detect = d->t_detect;
  s->x_detect = d->x_detect;
  s->homings = d->drive.est.homed;
  s->drift = d->drive.est.drift;
  s->x_sensorless = o->x_sensorless;
  s->balances = d->drive.balances;
  return DDH_OK;
}
