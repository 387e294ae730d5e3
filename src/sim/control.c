/* control.c - the drives' control programs (ctrl/, ddhc_drive) in the loop, each at its
 * own rate (the drive components, src/components/drive.c, hold their settings).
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

static double transducer(const ddh_model *m, const ddh_ctrl_par *c, ddh_drive_state *ds, double p) {
  double v = p - m->env.ambient_pressure;
  if (c->p_noise > 0) {
    v += c->p_noise * gauss(&ds->rng);
  }
  return floor(v / c->p_res + 0.5) * c->p_res;
}

static uint32_t encoder_count(const ddh_ctrl_par *c, double angle) {
  double n = floor(angle * c->cpr / (2.0 * DDH_PI));
  return (uint32_t)(int64_t)n; /* the counter's wrap is the cast's modulo */
}

/* each drive at rest, holding the load where it is; after a first evaluation */
void ddh_ctrl_reset(const ddh_model *m, ddh_data *d) {
  for (int k = 0; k < m->ndrives; k++) {
    const ddh_drive *dr = &m->comp[m->drives[k]].u.drive;
    const ddh_ctrl_par *c = &dr->ctrl;
    ddh_drive_state *ds = &d->drv[k];
    const ddh_comp *mo = &m->comp[c->motor], *cy = &m->comp[c->cylinder];
    ddhc_drive_init(&ds->drive, &dr->cfg); /* checked by the drive's check */
    ds->rng = (uint64_t)c->seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
    double torque0 = ddh_pmsm_load_torque(m, mo, &d->w);
    uint32_t n0 = encoder_count(c, d->x[mo->x + DDH_MOTOR_ANGLE]);
    ddhc_drive_reset(&ds->drive, (ddhc_real)d->x[cy->x + DDH_CYL_POSITION], n0, (ddhc_real)torque0);
    ds->enc_frozen = n0;
    memset(ds->stuck, 0, sizeof ds->stuck);
    ds->k = 0;
    ds->t_detect = NAN;
    ds->x_detect = NAN;
    ds->warm_t0 = ds->warm_t1 = ds->warm_T0 = ds->warm_T1 = NAN;
    ds->warm_e0 = ds->warm_energy = 0.0;
    d->w.in_torque[c->motor] = torque0;
    d->w.in_heat[c->motor] = 0.0;
    d->w.in_speed[c->motor] = 0.0;
    if (c->valve >= 0) {
      d->w.in_cmd[c->valve] = 1.0;
    }
    if (c->bvalve >= 0) {
      d->w.in_cmd[c->bvalve] = 0.0;
    }
    memset(&ds->out, 0, sizeof ds->out);
    ds->out = ds->drive.out;
  }
}

/* One sample of drive k at time t: read its sensors off the state (no evaluation of the
 * network: pressures and the converter's readings come from the states and held inputs),
 * step its program, apply its outputs to the plant. */
void ddh_ctrl_sample(const ddh_model *m, ddh_data *d, int k, double t) {
  const ddh_comp *dc = &m->comp[m->drives[k]];
  const ddh_drive *dr = &dc->u.drive;
  const ddh_ctrl_par *c = &dr->ctrl;
  const ddh_faults_par *f = &dr->faults;
  ddh_drive_state *ds = &d->drv[k];
  const ddh_comp *mo = &m->comp[c->motor], *cy = &m->comp[c->cylinder];
  ddhc_drive_in in;
  memset(&in, 0, sizeof in);
  uint32_t n = encoder_count(c, d->x[mo->x + DDH_MOTOR_ANGLE]);
  if (!isnan(f->encoder_dropout) && t >= f->encoder_dropout) {
    n = ds->enc_frozen; /* a broken line: the count stops */
  } else {
    ds->enc_frozen = n;
  }
  in.enc_count = n;
  const double x_true = d->x[cy->x + DDH_CYL_POSITION];
  in.wire = c->wire ? (ddhc_real)(floor(x_true / c->wire_res + 0.5) * c->wire_res) : (ddhc_real)NAN;
  const int nodes[4] = {c->cap, c->rod, c->low, c->drain};
  double pv[4];
  for (int i = 0; i < 4; i++) {
    pv[i] = transducer(m, c, ds, ddh_node_p(m, nodes[i], d->x));
  }
  if (!isnan(f->pressure_stuck) && t >= f->pressure_stuck) {
    pv[f->stuck_sensor] = ds->stuck[f->stuck_sensor];
  }
  memcpy(ds->stuck, pv, sizeof pv);
  in.p_cap = (ddhc_real)pv[0];
  in.p_rod = (ddhc_real)pv[1];
  in.p_low = (ddhc_real)pv[2];
  in.p_drain = (ddhc_real)pv[3];
  /* the converter's current and voltage; its DC voltage: the bus node's, or the ideal one */
  double cur, volt, vdc;
  ddh_pmsm_readings(m, mo, t, d->x, &d->w, &cur, &volt, &vdc);
  in.current = (ddhc_real)cur;
  in.voltage = (ddhc_real)volt;
  in.v_dc = (ddhc_real)vdc;
  /* the oil-temperature sensor, quantized */
  double oil_t = c->temp >= 0 ? floor(ddh_node_p(m, c->temp, d->x) / c->t_res + 0.5) * c->t_res : NAN;
  in.oil_temp = (ddhc_real)oil_t;
  bool powered = isnan(f->power_loss) || t < f->power_loss;
  in.v_dc = powered ? in.v_dc : (ddhc_real)0;
  if (dr->table_home >= 0 && ddh_table_eval(&m->tables[dr->table_home], t) > 0.5) {
    in.cmd_mode = DDHC_MODE_HOMING;
  } else if (!isnan(ds->cmd_pos)) {
    in.cmd_mode = DDHC_MODE_POSITION;
    in.cmd_position = (ddhc_real)ds->cmd_pos;
  } else if (!isnan(ds->cmd_vel)) {
    in.cmd_mode = DDHC_MODE_VELOCITY;
    in.cmd_velocity = (ddhc_real)ds->cmd_vel;
  } else if (dr->table_pos >= 0) {
    in.cmd_mode = DDHC_MODE_POSITION;
    in.cmd_position = (ddhc_real)ddh_table_eval(&m->tables[dr->table_pos], t);
  } else if (dr->table_vel >= 0) {
    in.cmd_mode = DDHC_MODE_VELOCITY;
    in.cmd_velocity = (ddhc_real)ddh_table_eval(&m->tables[dr->table_vel], t);
  } else if (dr->table_home >= 0) {
    /* homing only: hold where homing left the axis */
    in.cmd_mode = DDHC_MODE_HOMING;
  } else {
    /* no commands at all: hold the initial position */
    in.cmd_mode = DDHC_MODE_POSITION;
    in.cmd_position = (ddhc_real)cy->u.cylinder.x0;
  }
  ddhc_drive_step(&ds->drive, &in, &ds->out);
  /* the warm-up's time, energy (the motor's net draw) and temperatures */
  const double *e = d->xq + mo->q;
  bool warming = ds->out.mode == DDHC_MODE_WARMUP;
  if (warming && isnan(ds->warm_t0)) {
    ds->warm_t0 = t;
    ds->warm_T0 = oil_t;
    ds->warm_e0 = e[0] - e[1];
  }
  if (!isnan(ds->warm_t0) && isnan(ds->warm_t1)) {
    ds->warm_energy = e[0] - e[1] - ds->warm_e0;
    if (!warming) {
      ds->warm_t1 = t;
      ds->warm_T1 = oil_t;
    }
  }
  if (ds->out.fault != DDHC_FAULT_NONE && isnan(ds->t_detect)) {
    ds->t_detect = t;
    ds->x_detect = d->x[cy->x + DDH_CYL_POSITION];
  }
  /* the plant: no torque and a de-energized (closed) valve without supply */
  d->w.in_torque[c->motor] = powered ? (double)ds->out.torque_ref : 0.0;
  /* what the drive's speed loop aims at, for the motor's speed_ref channel (the motor runs
   * in torque mode: the torque input takes precedence) */
  d->w.in_speed[c->motor] = powered ? (double)ds->out.speed_ref : 0.0;
  d->w.in_heat[c->motor] = powered ? (double)ds->out.heat_current : 0.0;
  if (c->valve >= 0) {
    d->w.in_cmd[c->valve] = powered && ds->out.valve_open ? 1.0 : 0.0;
  }
  if (c->bvalve >= 0) {
    d->w.in_cmd[c->bvalve] = powered && ds->out.balance_open ? 1.0 : 0.0;
  }
  ds->k++;
}

int ddh_drive_count(const ddh_model *m) {
  return m ? m->ndrives : 0;
}

const char *ddh_drive_name(const ddh_model *m, int i) {
  return m && i >= 0 && i < m->ndrives ? m->comp[m->drives[i]].name : NULL;
}

ddh_status ddh_drive_status_get(const ddh_model *m, const ddh_data *d, int i, ddh_ctrl_status *s) {
  if (!m || !d || !s || d->m != m) {
    return DDH_ERR_ARG;
  }
  memset(s, 0, sizeof *s);
  s->fault_name = ddhc_fault_name(0);
  s->t_detect = NAN;
  s->x_detect = NAN;
  s->drift = NAN;
  s->x_sensorless = NAN;
  s->warmup_start = s->warmup_s = s->warmup_J = s->warmup_from_K = s->warmup_to_K = NAN;
  if (i < 0 || i >= m->ndrives) {
    return m->ndrives == 0 && i == 0 ? DDH_OK : DDH_ERR_ARG;
  }
  const ddh_drive_state *ds = &d->drv[i];
  const ddhc_drive_out *o = &ds->out;
  s->active = 1;
  s->mode = o->mode;
  s->fault = o->fault;
  s->fault_name = ddhc_fault_name(o->fault);
  s->faults = o->faults;
  s->t_detect = ds->t_detect;
  s->x_detect = ds->x_detect;
  s->homings = ds->drive.est.homed;
  s->drift = ds->drive.est.drift;
  s->x_sensorless = o->x_sensorless;
  s->balances = ds->drive.balances;
  s->warmup_start = ds->warm_t0;
  s->warmup_s = isnan(ds->warm_t0) ? NAN : (isnan(ds->warm_t1) ? (double)ds->k * m->comp[m->drives[i]].u.drive.ts : ds->warm_t1) - ds->warm_t0;
  s->warmup_J = isnan(ds->warm_t0) ? NAN : ds->warm_energy;
  s->warmup_from_K = ds->warm_T0;
  s->warmup_to_K = ds->warm_T1;
  return DDH_OK;
}

ddh_status ddh_ctrl_status_get(const ddh_model *m, const ddh_data *d, ddh_ctrl_status *s) {
  return ddh_drive_status_get(m, d, 0, s);
}
