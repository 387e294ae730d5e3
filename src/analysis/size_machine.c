/* size_machine.c - a whole machine sized from its work cycle (ddh_size_machine_run,
 * `ddh size --machine`): one run of the cycle, then a DDH unit per cylinder (ddh_size at
 * the largest speed its reference asks for, with accumulators for the travel the cycle
 * uses, in the pressure bands its unit ran in), a check of every
 * electrical machine against its ratings, and the supply for a shift: a battery's capacity
 * and peak current, a genset's mean power with the buffer that takes the peaks. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

void ddh_size_machine_free(ddh_size_machine *s) {
  if (s) {
    ddh_cycle_free(&s->cycle);
    free(s->unit);
    free(s->motor);
    s->unit = NULL;
    s->motor = NULL;
    s->nunits = s->nmotors = 0;
  }
}

/* a cylinder's line A: the other port of the pump on its rod side (P2), where a second
 * pump (P1) has it too; -1 if the cylinder has no such unit */
static int line_a(const ddh_model *m, int ci) {
  const int rod = m->comp[ci].u.cylinder.rod;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *p = &m->comp[i];
    if (!(p->type->roles & DDH_ROLE_PUMP) || (p->u.pump.a != rod && p->u.pump.b != rod)) {
      continue;
    }
    const int a = p->u.pump.a == rod ? p->u.pump.b : p->u.pump.a;
    for (int j = 0; j < m->ncomps; j++) {
      const ddh_comp *q = &m->comp[j];
      if (j != i && (q->type->roles & DDH_ROLE_PUMP) && (q->u.pump.a == a || q->u.pump.b == a)) {
        return a;
      }
    }
  }
  return -1;
}

/* the draw's mean, peak and buffer over the cycle's samples (trapezoids) */
static void demand_of(ddh_size_machine *s) {
  const ddh_cycle *c = &s->cycle;
  double e = 0.0, peak = 0.0;
  for (int k = 0; k < c->nt; k++) {
    peak = fmax(peak, c->demand_t[k]);
    if (k > 0) {
      e += 0.5 * (c->t[k] - c->t[k - 1]) * (c->demand_t[k] + c->demand_t[k - 1]);
    }
  }
  const double span = c->nt > 1 ? c->t[c->nt - 1] - c->t[0] : 0.0;
  const double mean = span > 0 ? e / span : 0.0;
  double cum = 0.0, lo = 0.0, hi = 0.0;
  for (int k = 1; k < c->nt; k++) {
    cum += 0.5 * (c->t[k] - c->t[k - 1]) * (c->demand_t[k] + c->demand_t[k - 1] - 2.0 * mean);
    lo = fmin(lo, cum);
    hi = fmax(hi, cum);
  }
  s->demand = e;
  s->demand_mean = mean;
  s->demand_peak = peak;
  s->buffer = hi - lo;
}

ddh_status ddh_size_machine_run(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
                                const ddh_size_machine_opts *o, ddh_size_machine *out,
                                ddh_error *err) {
  memset(out, 0, sizeof *out);
  if (!m || !o || !(o->shift > 0) || !(o->soc_window > 0 && o->soc_window <= 1) ||
      !(o->v_low >= 0 && o->v_low < 1)) {
    return ddh_fail(err, DDH_ERR_ARG,
                    "machine sizing: a shift > 0, a battery window in (0, 1] and a lowest "
                    "supercapacitor voltage in [0, 1) of the bus's");
  }
  ddh_status st = ddh_cycle_run(m, o->run, &out->cycle, err);
  if (st) {
    return st;
  }
  const ddh_cycle *c = &out->cycle;
  int ncyl = 0;
  for (int k = 0; k < c->ncyl; k++) {
    ncyl += !c->cyl[k].rotary;
  }
  out->unit = calloc((size_t)ncyl + 1, sizeof *out->unit);
  out->motor = calloc((size_t)c->nmotor + 1, sizeof *out->motor);
  if (!out->unit || !out->motor) {
    ddh_size_machine_free(out);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  out->ok = 1;
  for (int k = 0; !st && k < c->ncyl; k++) {
    const ddh_cycle_cyl *cc = &c->cyl[k];
    if (cc->rotary) {
      continue;
    }
    ddh_size_unit *u = &out->unit[out->nunits++];
    const int ci = cc->cylinder, la = line_a(m, ci), rod = m->comp[ci].u.cylinder.rod;
    u->cylinder = ci;
    u->speed = isnan(cc->ref_speed) ? cc->peak_speed : cc->ref_speed;
    u->travel = cc->pos_max - cc->pos_min;
    u->has_unit = la >= 0;
    u->a_lo = o->a_lo;
    u->a_hi = o->a_hi;
    u->b_lo = o->b_lo;
    u->b_hi = o->b_hi;
    if (u->has_unit && c->p_max[la] > c->p_min[la] && c->p_max[rod] > c->p_min[rod]) {
      u->a_lo = c->p_min[la];
      u->a_hi = c->p_max[la];
      u->b_lo = c->p_min[rod];
      u->b_hi = c->p_max[rod];
    }
    if (!(u->speed > 0)) {
      continue; /* it does not move in the cycle */
    }
    ddh_size_opts so = {.speed = u->speed, .a_lo = u->a_lo, .a_hi = u->a_hi, .b_lo = u->b_lo,
                        .b_hi = u->b_hi, .index = o->index, .eta_hm = o->eta_hm,
                        .same_series = o->same_series, .cylinder = m->comp[ci].name,
                        .travel = u->travel};
    st = ddh_size(m, cat, ncat, &so, &u->size, err);
    u->sized = !st;
    out->ok &= st ? 0 : u->size.ok;
  }
  for (int k = 0; !st && k < c->nmotor; k++) {
    ddh_size_motor *mm = &out->motor[out->nmotors++];
    const ddh_pmsm *p = &m->comp[c->motor[k].motor].u.pmsm; /* (the motor role's data) */
    mm->run = c->motor[k];
    mm->max_torque = p->torque_max;
    mm->rated_torque = p->torque_rated;
    mm->max_speed = p->speed_max;
    mm->ok = !(mm->run.peak_torque > mm->max_torque * (1 + 1e-9)) &&
             !(mm->run.rms_torque > mm->rated_torque) &&
             !(mm->run.peak_speed > mm->max_speed * (1 + 1e-9));
    out->ok &= mm->ok;
  }
  if (st) {
    ddh_size_machine_free(out);
    return st;
  }
  demand_of(out);
  out->cycles = c->duration > 0 ? o->shift / c->duration : 0.0;
  out->shift_energy = out->demand * out->cycles;
  out->fuel_shift = c->fuel > 0 && isfinite(c->fuel_volume) ? c->fuel_volume * out->cycles : 0.0;
  out->bus_voltage = NAN;
  for (int i = 0; i < m->nnodes && isnan(out->bus_voltage); i++) {
    if (m->node[i].domain == DDH_DOMAIN_DC) {
      out->bus_voltage = m->node[i].v0;
    }
  }
  const double v = out->bus_voltage;
  out->battery_capacity = v > 0 ? out->shift_energy / (v * o->soc_window) : NAN;
  out->battery_peak_current = v > 0 ? out->demand_peak / v : NAN;
  out->supercap = v > 0 ? 2.0 * out->buffer / (v * v * (1.0 - o->v_low * o->v_low)) : NAN;
  return DDH_OK;
}
