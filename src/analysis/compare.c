/* compare.c - one run of a model's work cycle summed up for a comparison of machines
 * (ddh_cycle_run, `ddh compare`): the energy from its sources (fuel at its lower heating
 * value and litres; the electrical supplies net of what they took back), its largest power
 * over an output interval, the losses by group, and per cylinder the hydraulic work it
 * took and returned and how closely it followed the reference of what positions it (a
 * drive, an operator: ddh_ctype.tracks), and the same for a rotary actuator (a swing:
 * its angle, the torque that turns it, and as its travel the span of its reference); per
 * electrical machine its peak and RMS torque and its peak speed; every node's extremes.
 * The run is advanced output interval by output interval, so that the ledger is read
 * exactly at each sample. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

void ddh_cycle_free(ddh_cycle *c) {
  if (c) {
    free(c->cyl);
    free(c->motor);
    free(c->p_min);
    free(c->t);
    c->cyl = NULL;
    c->motor = NULL;
    c->p_min = c->p_max = NULL;
    c->t = c->source_t = c->demand_t = NULL;
    c->ncyl = c->nmotor = c->nt = 0;
  }
}

static double source_now(const ddh_model *m, ddh_data *d) {
  ddh_energy e;
  return ddh_energy_get(m, d, &e) == DDH_OK ? e.fuel + e.electrical_in - e.regenerated : NAN;
}

ddh_status ddh_cycle_run(const ddh_model *m, const ddh_run_opts *opts, ddh_cycle *out,
                         ddh_error *err) {
  memset(out, 0, sizeof *out);
  const unsigned actuator = DDH_ROLE_CYLINDER | DDH_ROLE_ROTARY;
  int ncyl = 0, nmot = 0;
  for (int i = 0; i < m->ncomps; i++) {
    ncyl += (m->comp[i].type->roles & actuator) != 0;
    nmot += (m->comp[i].type->roles & DDH_ROLE_MOTOR) != 0;
  }
  out->cyl = calloc((size_t)ncyl + 1, sizeof *out->cyl);
  out->motor = calloc((size_t)nmot + 1, sizeof *out->motor);
  out->p_min = calloc(2 * (size_t)m->nnodes + 1, sizeof *out->p_min);
  out->p_max = out->p_min ? out->p_min + m->nnodes : NULL;
  int *tqch = malloc(((size_t)nmot + 1) * sizeof *tqch); /* its torque's output, -1 */
  int *refch = malloc(((size_t)ncyl + 1) * sizeof *refch); /* its reference's output, -1 */
  double *pw = calloc(2 * (size_t)ncyl + 1, sizeof *pw); /* its power and reference at the last
                                                           sample */
  double *span = calloc(2 * (size_t)ncyl + 1, sizeof *span);  /* its reference's min, max */
  double *y = malloc(((size_t)ddh_output_count(m) + 1) * sizeof *y);
  ddh_data *d = NULL;
  ddh_status st = out->cyl && out->motor && out->p_min && tqch && refch && pw && span && y
                      ? ddh_data_create(m, &d, err)
                      : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  st = st ? st : ddh_reset(m, d, opts, err);
  for (int i = 0, k = 0; i < m->ncomps && out->cyl; i++) {
    const ddh_comp *c = &m->comp[i];
    if (!(c->type->roles & actuator)) {
      continue;
    }
    out->cyl[k].cylinder = i;
    out->cyl[k].rotary = !(c->type->roles & DDH_ROLE_CYLINDER);
    out->cyl[k].stroke = out->cyl[k].rotary ? NAN : c->u.cylinder.stroke;
    out->cyl[k].err_max = out->cyl[k].err_rms = out->cyl[k].ref_speed = NAN;
    refch[k] = -1;
    for (int j = 0; j < m->ncomps; j++) { /* what positions it */
      const ddh_comp *p = &m->comp[j];
      int ref = -1;
      if (p->type->tracks && p->type->tracks(m, p, &ref) == i && ref >= 0) {
        refch[k] = p->y + ref;
        out->cyl[k].tracker = j;
      }
    }
    k++;
  }
  out->ncyl = ncyl;
  for (int i = 0, k = 0; i < m->ncomps && out->motor && tqch; i++) {
    if (m->comp[i].type->roles & DDH_ROLE_MOTOR) { /* its first channel is its speed */
      char nm[DDH_NAME_MAX + 16];
      snprintf(nm, sizeof nm, "%s.torque_Nm", m->comp[i].name);
      out->motor[k].motor = i;
      tqch[k++] = ddh_output_index(m, nm);
    }
  }
  out->nmotor = nmot;
  const double every = opts && opts->every > 0 ? opts->every : m->scen.output_interval;
  const double tend = opts && opts->t_end > 0 ? opts->t_end : m->scen.duration;
  long nmax = (long)ceil(tend / every - 1e-9) + 2;
  out->t = st ? NULL : malloc(3 * (size_t)nmax * sizeof *out->t);
  out->source_t = out->t ? out->t + nmax : NULL;
  out->demand_t = out->t ? out->t + 2 * nmax : NULL;
  if (!st && !out->t) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  double s0 = st ? 0.0 : source_now(m, d), tprev = 0.0;
  long nsamp = 0;
  for (long k = 0; !st; k++) {
    double t1 = (double)k * every;
    t1 = t1 > tend ? tend : t1;
    if (k > 0) {
      st = ddh_advance(m, d, t1, err);
    }
    if (st || (st = ddh_outputs(m, d, y)) != DDH_OK) {
      break;
    }
    double s1 = source_now(m, d);
    if (out->nt < nmax) {
      double dem = ddh_channel_sum(m, y, "dc_power_W");
      out->t[out->nt] = t1;
      out->demand_t[out->nt] = isnan(dem) ? 0.0 : dem;
      out->source_t[out->nt++] = s1;
    }
    if (k > 0 && t1 > tprev) {
      double p = (s1 - s0) / (t1 - tprev);
      out->peak_source_power = p > out->peak_source_power ? p : out->peak_source_power;
    }
    for (int c = 0; c < ncyl; c++) {
      ddh_cycle_cyl *cc = &out->cyl[c];
      const ddh_comp *cy = &m->comp[cc->cylinder];
      double v = y[cy->y + 1], f = y[cy->y + 2], p = f * v; /* velocity, hydraulic force */
      if (k > 0) { /* trapezoids of the positive and the negative part */
        double dt = t1 - tprev, a = pw[c], b = p;
        cc->took += 0.5 * dt * ((a > 0 ? a : 0) + (b > 0 ? b : 0));
        cc->returned -= 0.5 * dt * ((a < 0 ? a : 0) + (b < 0 ? b : 0));
      }
      pw[c] = p;
      cc->peak_power = p > cc->peak_power ? p : cc->peak_power;
      cc->peak_speed = fabs(v) > cc->peak_speed ? fabs(v) : cc->peak_speed;
      double x = y[cy->y];
      cc->pos_min = k == 0 || x < cc->pos_min ? x : cc->pos_min;
      cc->pos_max = k == 0 || x > cc->pos_max ? x : cc->pos_max;
      if (refch[c] >= 0) {
        double r = y[refch[c]], e = fabs(y[cy->y] - r);
        if (k > 0 && t1 > tprev) {
          double vr = fabs(r - pw[ncyl + c]) / (t1 - tprev);
          cc->ref_speed = isnan(cc->ref_speed) || vr > cc->ref_speed ? vr : cc->ref_speed;
        } else if (k == 0) {
          cc->ref_speed = 0.0;
        }
        pw[ncyl + c] = r;
        span[2 * c] = nsamp == 0 || r < span[2 * c] ? r : span[2 * c];
        span[2 * c + 1] = nsamp == 0 || r > span[2 * c + 1] ? r : span[2 * c + 1];
        cc->err_max = nsamp == 0 || e > cc->err_max ? e : cc->err_max;
        cc->err_rms = (nsamp == 0 ? 0.0 : cc->err_rms) + e * e;
      }
    }
    for (int k2 = 0; k2 < nmot; k2++) {
      ddh_cycle_motor *mm = &out->motor[k2];
      double w = y[m->comp[mm->motor].y], tq = tqch[k2] >= 0 ? y[tqch[k2]] : 0.0;
      mm->peak_torque = fmax(mm->peak_torque, fabs(tq));
      mm->rms_torque += tq * tq; /* the sum of squares until the end */
      mm->peak_speed = fmax(mm->peak_speed, fabs(w));
      mm->peak_power = fmax(mm->peak_power, fabs(tq * w));
    }
    nsamp++;
    s0 = s1;
    tprev = t1;
    if (t1 >= tend) {
      break;
    }
  }
  for (int k = 0; !st && k < nmot; k++) {
    out->motor[k].rms_torque = sqrt(out->motor[k].rms_torque / (double)nsamp);
  }
  for (int i = 0; !st && i < m->nnodes; i++) {
    ddh_node_stats(m, d, i, &out->p_min[i], &out->p_max[i], NULL, NULL);
  }
  for (int c = 0; !st && c < ncyl; c++) {
    if (refch[c] >= 0) {
      out->cyl[c].err_rms = sqrt(out->cyl[c].err_rms / (double)nsamp);
      if (out->cyl[c].rotary) {
        out->cyl[c].stroke = span[2 * c + 1] - span[2 * c];
      }
    }
  }
  if (!st) {
    ddh_energy e;
    st = ddh_energy_get(m, d, &e);
    out->duration = ddh_time(d);
    out->fuel = e.fuel;
    out->electrical_in = e.electrical_in;
    out->regenerated = e.regenerated;
    out->source = e.fuel + e.electrical_in - e.regenerated;
    out->potential = e.potential_change;
    out->stored = e.stored_change;
    out->boundary = e.boundary;
    out->residual = e.residual;
    out->fuel_volume = ddh_channel_sum(m, y, "fuel_volume_m3");
  }
  for (int i = 0; !st && i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    for (int j = 0; j < c->type->nq; j++) {
      int g = ddh_equant_group(&c->type->q[j]);
      if (m->qkind[c->q + j] == EQ_LOSS && g >= 0) {
        out->loss[g] += ddh_energy_item_value(m, d, c->q + j);
      }
    }
  }
  out->delivered = out->source - out->loss[DDH_LOSS_ENGINE] - out->loss[DDH_LOSS_STORAGE];
  free(refch);
  free(pw);
  free(span);
  free(tqch);
  free(y);
  ddh_data_free(d);
  if (st) {
    ddh_cycle_free(out);
  }
  return st;
}
