/* drive.c - the drive: the control program of one axis (ctrl/, ddhc_drive) as a component.
 * It names the motor it turns, the cap-side pump its estimator integrates, the cylinder it
 * positions, its valves and the nodes of its pressure transducers, and holds its tuning,
 * its sensor models and its injected faults. It has no continuous state: its discrete state
 * (the program's, its sensors', its sample counter) lives in the simulation data, one per
 * drive, and src/sim/control.c runs it at its own speed-loop rate. The controller: and
 * faults: sections of a model are one drive named "controller". See docs/controller.md. */
#include "internal.h"

#include <string.h>

#define PR(f, n, si, sh, d, lo, hi, fl, doc)                                                       \
  { n, P_REAL, OFF(f), si, sh, d, lo, hi, fl, doc }
#define OPT (PF_OPT)
#define OFF(f) offsetof(ddh_ctrl_par, f)
const ddh_param ddh_controller_params[] = {
#include "components/drive_controller.inc"
};
#undef OFF
const int ddh_controller_nparams =
    (int)(sizeof ddh_controller_params / sizeof ddh_controller_params[0]);

#define OFF(f) offsetof(ddh_faults_par, f)
const ddh_param ddh_faults_params[] = {
#include "components/drive_faults.inc"
};
#undef OFF
const int ddh_faults_nparams = (int)(sizeof ddh_faults_params / sizeof ddh_faults_params[0]);

/* the drive component: the controller's keys and the faults' keys */
static const ddh_param params[] = {
#define OFF(f) offsetof(ddh_drive, ctrl.f)
#include "components/drive_controller.inc"
#undef OFF
#define OFF(f) offsetof(ddh_drive, faults.f)
#include "components/drive_faults.inc"
#undef OFF
};
#undef PR

const ddh_chan ddh_ctrl_chans[] = {
    {"x_ref", "m", "profile position reference"},
    {"v_ref", "m_s", "profile velocity reference"},
    {"x_est", "m", "position the loop feeds back"},
    {"x_sensorless", "m", "sensorless position estimate"},
    {"speed_ref", "rad_s", "speed-loop reference"},
    {"torque_ref", "Nm", "torque reference to the converter"},
    {"mode", "1",
     "mode: 0 off, 1 position, 2 velocity, 3 pressure-limited, 4 homing, 5 safe, "
     "6 balancing, 7 warming up"},
    {"fault", "1", "first latched fault (0 none; see docs/controller.md)"},
    {"valve", "1", "holding-valve command (1 open)"},
    {"drift", "m", "sensorless drift found at the last homing"},
    {"balance_valve", "1", "balance-valve command (1 open)"},
    {"heat_current", "A", "torque-free heating current commanded (a cold start's warm-up)"},
};

static int only_of(const ddh_model *m, const ddh_ctrl_par *c, const ddh_ctype *t, int *count) {
  int idx = -1;
  *count = 0;
  for (int i = 0; i < m->ncomps; i++) {
    if (m->comp[i].type == t && i != c->bvalve) {
      idx = i;
      (*count)++;
    }
  }
  return idx;
}

static ddh_status pick(ddh_model *m, const ddh_comp *dc, int *slot, const ddh_ctype *t,
                       const char *key, bool required, ddh_error *err) {
  const char *dn = dc->name;
  if (*slot >= 0) {
    if (m->comp[*slot].type != t) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s: %s.%s: \"%s\" has type %s, not %s", m->path, dn,
                      key, m->comp[*slot].name, m->comp[*slot].type->name, t->name);
    }
    return DDH_OK;
  }
  int n;
  *slot = only_of(m, &dc->u.drive.ctrl, t, &n);
  if (n == 1 || (n == 0 && !required)) {
    return DDH_OK;
  }
  *slot = -1;
  return ddh_fail(err, DDH_ERR_NETLIST,
                  "%s: %s.%s: the model has %d %s components; name the one the drive "
                  "controls",
                  m->path, dn, key, n, t->name);
}

/* The cold start's settings: the oil-temperature sensor and the temperatures, by default
 * from the fluid's viscosity and the ratings of the pumps on the motor's shaft (the
 * thinnest oil any of them asks for). */
static ddh_status warmup_check(ddh_model *m, ddh_comp *dc, const ddh_pmsm *mo, ddh_error *err) {
  ddh_ctrl_par *c = &dc->u.drive.ctrl;
  const char *dn = dc->name;
  if (c->temp < 0 && m->node[c->low].thermal >= 0) {
    c->temp = m->node[c->low].thermal;
  }
  if (isnan(c->warm_torque)) {
    c->warm_torque = c->torque_max;
  }
  if (isnan(c->warm_current)) {
    c->warm_current = isnan(mo->torque_rated) ? 0.3 * c->current_max : mo->torque_rated / mo->kt;
  }
  if (isnan(c->warm_below)) {
    return DDH_OK;
  }
  if (c->temp < 0) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: %s.warmup_below: a warm-up needs the oil's temperature: name a thermal "
                    "node (temperature_sensor: NODE), or give the low line \"%s\" one "
                    "(thermal: NODE)",
                    m->path, dn, m->node[c->low].name);
  }
  double nu_start = INFINITY, nu_run = INFINITY;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *pc = &m->comp[i];
    if (pc->type == &ddh_type_pump && pc->u.pump.shaft == mo->shaft) {
      nu_start = fmin(nu_start, isnan(pc->u.pump.max_visc_start) ? INFINITY : pc->u.pump.max_visc_start);
      nu_run = fmin(nu_run, isnan(pc->u.pump.max_visc) ? INFINITY : pc->u.pump.max_visc);
    }
  }
  if (isnan(c->warm_to)) {
    /* 1 K above the point, for the sensor's resolution and the spread of the oil's
     * temperature over the circuit */
    double t = isinf(nu_run) ? NAN : ddh_fluid_temperature_at(&m->fluid, nu_run) + 1.0;
    c->warm_to = isnan(t) || t < c->warm_below ? c->warm_below : t;
  }
  if (isnan(c->warm_turn)) {
    double t = isinf(nu_start) ? NAN : ddh_fluid_temperature_at(&m->fluid, nu_start) + 1.0;
    c->warm_turn = isnan(t) ? 1.0 : fmin(t, c->warm_to);
  }
  if (c->warm_turn > c->warm_to) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: warmup_turn_above (%.6g degC) must be <= warmup_to (%.6g degC)",
                    m->path, dn, c->warm_turn - 273.15, c->warm_to - 273.15);
  }
  if (c->warm_speed > c->speed_max) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s.warmup_speed %.6g rpm is above the speed limit %.6g rpm (max_speed)",
                    m->path, dn, c->warm_speed * 30.0 / DDH_PI, c->speed_max * 30.0 / DDH_PI);
  }
  if (c->warm_current > c->current_max || c->warm_torque > c->torque_max) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: warmup_current %.6g A and warmup_torque %.6g Nm must be at most "
                    "max_current %.6g A and max_torque %.6g Nm",
                    m->path, dn, c->warm_current, c->warm_torque, c->current_max, c->torque_max);
  }
  return DDH_OK;
}

/* Resolve the drive's components and nodes, derive what was not given, check it; then its
 * program's configuration (after the state layout: the motor's reflected inertia and the
 * pump's leakage coefficients are known). */
static ddh_status check(ddh_model *m, ddh_comp *dc, ddh_error *err) {
  ddh_ctrl_par *c = &dc->u.drive.ctrl;
  const char *dn = dc->name;
  if (c->bvalve >= 0 && m->comp[c->bvalve].type != &ddh_type_holding_valve) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: %s.balance_valve: \"%s\" has type %s, not holding_valve", m->path, dn,
                    m->comp[c->bvalve].name, m->comp[c->bvalve].type->name);
  }
  ddh_status st = pick(m, dc, &c->motor, &ddh_type_pmsm, "motor", true, err);
  st = st ? st : pick(m, dc, &c->cylinder, &ddh_type_cylinder, "cylinder", true, err);
  st = st ? st : pick(m, dc, &c->valve, &ddh_type_holding_valve, "holding_valve", false, err);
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
                      "%s: %s.holding_valve: \"%s\" does not sit on the cap node \"%s\" "
                      "of cylinder \"%s\"",
                      m->path, dn, m->comp[c->valve].name, m->node[cy->cap].name,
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
                      "%s: %s.pump: %d pumps sit on the cap line \"%s\"; name the one "
                      "the estimator integrates",
                      m->path, dn, n, m->node[capline].name);
    }
  } else if (m->comp[c->pump].type != &ddh_type_pump) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: %s.pump: \"%s\" has type %s, not pump", m->path, dn,
                    m->comp[c->pump].name, m->comp[c->pump].type->name);
  }
  const ddh_pump *p1 = &m->comp[c->pump].u.pump;
  const ddh_pmsm *mo = &m->comp[c->motor].u.pmsm;
  if (mo->table_speed >= 0 || mo->table_torque >= 0) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: scenario: motor \"%s\" has a speed or torque table and the drive "
                    "program commands it too; give one of them",
                    m->path, m->comp[c->motor].name);
  }
  if (p1->shaft != mo->shaft) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: %s: pump \"%s\" is not on the shaft of motor \"%s\" (a gearbox "
                    "between them is not supported by the controller)",
                    m->path, dn, m->comp[c->pump].name, m->comp[c->motor].name);
  }
  if (p1->a != capline && p1->b != capline) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: %s.pump: \"%s\" is not on the cap line", m->path, dn,
                    m->comp[c->pump].name);
  }
  double sign = p1->b == capline ? 1.0 : -1.0; /* + speed delivers into the cap */
  if (sign < 0) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: %s.pump: \"%s\" must deliver into the cap line at positive "
                    "speed (port b on the cap line)",
                    m->path, dn, m->comp[c->pump].name);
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
                      "%s: %s.balance_valve: \"%s\" must join the cap line \"%s\" and "
                      "the low line \"%s\" of pump \"%s\" (it bypasses that pump)",
                      m->path, dn, bv->name, m->node[capline].name, m->node[p1->a].name,
                      m->comp[c->pump].name);
    }
    if (v->cmd0 >= 0.5) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: default_command %g: a balance valve must be normally closed "
                      "(default_command: 0), or the load falls without the drive",
                      bv->file, bv->line, bv->name, v->cmd0);
    }
    if (c->bal_target > c->bal_start) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: %s: balance_to (%g Pa) must be <= balance_above (%g Pa)", m->path, dn,
                      c->bal_target, c->bal_start);
    }
    if (c->bal_speed > c->speed_max) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s: %s.balance_speed %.6g rpm is above the speed limit %.6g rpm "
                      "(max_speed)",
                      m->path, dn, c->bal_speed * 30.0 / DDH_PI, c->speed_max * 30.0 / DDH_PI);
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
    c->v_dc_min = 0.7 * (mo->bus >= 0 ? m->node[mo->bus].v0 : mo->dc_voltage);
  }
  double ratio = c->speed_rate / c->position_rate;
  if (fabs(ratio - floor(ratio + 0.5)) > 1e-9 || ratio < 1 || ratio > 100) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s.speed_rate (%g Hz) must be 1 to 100 times position_rate (%g Hz)",
                    m->path, dn, c->speed_rate, c->position_rate);
  }
  if (!(c->x_min < c->x_max) || c->x_min < 0 || c->x_max > cy->stroke) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: stroke_min %g m and stroke_max %g m must lie in [0, %g m] "
                    "in that order",
                    m->path, dn, c->x_min, c->x_max, cy->stroke);
  }
  double tsp = 1.0 / c->position_rate;
  if (c->profile == 0 && c->a_max / (c->j_max * tsp) > DDHC_PROFILE_TAPS) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: max_acceleration/max_jerk = %g s is longer than the S-curve "
                    "filter's %d position samples (%g s); raise max_jerk",
                    m->path, dn, c->a_max / c->j_max, DDHC_PROFILE_TAPS, DDHC_PROFILE_TAPS * tsp);
  }
  if (c->observer_bw * 2.0 * DDH_PI / c->speed_rate > 0.5) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s.speed_observer_bandwidth %g Hz is too high for speed_rate "
                    "%g Hz (at most speed_rate / 12.6)",
                    m->path, dn, c->observer_bw, c->speed_rate);
  }
  if (c->fuse_gain * tsp > 1.0) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: %s.fusion_gain %g 1/s is above position_rate", m->path,
                    dn, c->fuse_gain);
  }
  if (c->drain_peak < c->drain_limit) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: drain_limit_short (%g Pa) must be >= drain_limit (%g Pa)", m->path, dn,
                    c->drain_peak, c->drain_limit);
  }
  st = warmup_check(m, dc, mo, err);
  if (st) {
    return st;
  }
  ddhc_drive_cfg *d = &dc->u.drive.cfg;
  ddhc_drive_defaults(d);
  dc->u.drive.ts = 1.0 / c->speed_rate;
  dc->u.drive.step_max = ddh_pmsm_hold(&m->comp[c->motor], dc->u.drive.ts);
  d->ts_speed = (ddhc_real)dc->u.drive.ts;
  d->pos_divider = (int)floor(ratio + 0.5);
  d->displacement = (ddhc_real)p1->displacement;
  d->area = (ddhc_real)cy->a1;
  d->eta_v = (ddhc_real)c->eta_v;
  d->inertia = (ddhc_real)m->node[mo->shaft].j_total;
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
  d->profile = (ddhc_profile_cfg){(ddhc_real)tsp,
                                  (ddhc_real)c->v_max,
                                  (ddhc_real)c->a_max,
                                  (ddhc_real)c->j_max,
                                  (ddhc_real)c->x_min,
                                  (ddhc_real)c->x_max,
                                  c->profile == 0 ? DDHC_SCURVE : DDHC_TRAPEZOID};
  d->encoder = (ddhc_encoder_cfg){(ddhc_real)dc->u.drive.ts, (ddhc_real)c->cpr,
                                  (ddhc_real)(2.0 * DDH_PI * c->observer_bw)};
  d->estimator = (ddhc_estimator_cfg){
      (ddhc_real)tsp,           d->displacement,         d->area,
      (ddhc_real)c->leak,       (ddhc_real)c->leak_drag, (ddhc_real)0,
      (ddhc_real)c->home_speed, (ddhc_real)c->home_time, (ddhc_real)c->fuse_gain};
  d->home_speed_ref = (ddhc_real)c->v_home;
  d->feedback = c->feedback;
  if (c->feedback != 0 && !c->wire) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s: %s.feedback: \"%s\" needs a wire encoder (wire_encoder: yes)", m->path, dn,
                    c->feedback == 1 ? "wire" : "fused");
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
  d->has_warmup = !isnan(c->warm_below);
  if (d->has_warmup) {
    d->warm_below = (ddhc_real)c->warm_below;
    d->warm_turn = (ddhc_real)c->warm_turn;
    d->warm_release = (ddhc_real)c->warm_to;
    d->warm_speed = (ddhc_real)c->warm_speed;
    d->warm_reverse = (ddhc_real)c->warm_reverse;
    d->warm_current = (ddhc_real)c->warm_current;
    d->warm_torque = (ddhc_real)c->warm_torque;
    d->warm_time = (ddhc_real)c->warm_time;
    d->warm_keep = c->warm_keep;
  }
  ddhc_drive probe;
  if (ddhc_drive_init(&probe, d) != DDHC_OK) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %s: the drive program refuses these settings (a gain, limit "
                    "or time is outside its range; see docs/controller.md)",
                    m->path, dn);
  }
  return DDH_OK;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  (void)x;
  const ddh_drive_state *s = &w->drv[c->u.drive.slot];
  const ddhc_drive_out *o = &s->out;
  y[0] = o->x_ref;
  y[1] = o->v_ref;
  y[2] = o->x_est;
  y[3] = o->x_sensorless;
  y[4] = o->speed_ref;
  y[5] = o->torque_ref;
  y[6] = o->mode;
  y[7] = o->fault;
  y[8] = o->valve_open;
  y[9] = s->drive.est.drift;
  y[10] = o->balance_open;
  y[11] = o->heat_current;
}

static const ddh_input inputs[] = {
    {"position", "position", "m",
     "cylinder position set-point of the drive (until set: the scenario's)",
     DDH_IN_DRIVE | DDH_IN_SAMPLED},
    {"velocity", NULL, "m/s", "cylinder velocity set-point of the drive (until set: the scenario's)",
     DDH_IN_SAMPLED},
};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)m;
  (void)x;
  (void)xq;
  ddh_drive_state *ds = &w->drv[c->u.drive.slot];
  *(k == 0 ? &ds->cmd_pos : &ds->cmd_vel) = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  const ddh_drive *dr = &c->u.drive;
  const ddh_cylinder *cy = &m->comp[dr->ctrl.cylinder].u.cylinder;
  *start = dr->table_pos >= 0 ? ddh_table_eval(&m->tables[dr->table_pos], 0.0) : cy->x0;
  *lo = 0.0;
  *hi = cy->stroke;
  return k == 0;
}

/* the cylinder it positions, and its profile's position reference (its first channel) */
static int tracks(const ddh_model *m, const ddh_comp *c, int *ref) {
  (void)m;
  *ref = 0;
  return c->u.drive.ctrl.cylinder;
}

const ddh_ctype ddh_type_drive = {
    .name = "drive",
    .roles = DDH_ROLE_DRIVE,
    .summary = "the drive's control program of one axis: position, velocity, pQ, homing, "
               "balancing, safety (ctrl/)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .ny = (int)(sizeof ddh_ctrl_chans / sizeof ddh_ctrl_chans[0]),
    .y = ddh_ctrl_chans,
    .check = check,
    .out = out,
    .nin = 2,
    .in = inputs,
    .input = input,
    .input_range = input_range,
    .tracks = tracks,
};
