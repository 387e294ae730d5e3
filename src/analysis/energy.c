/* energy.c - the energy audit of the paper's section 6: per phase (lift, lower, hold) and
 * in total, E_pot = m g dH (eq 27), E_mech = integral of T Omega (eq 28), E_hydr =
 * integral of p v A (eq 29), the electrical input, efficiencies, and the losses grouped as
 * in the paper's Sankey diagram (Fig 14). From a simulation the integrals come from the
 * ledger (exact to the integration); from measurements, by the trapezoidal rule. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdlib.h>
#include <string.h>

const char *const ddh_phase_name[DDH_PHASES] = {"lift", "lower", "hold", "total"};
const char *const ddh_loss_group_name[DDH_LOSS_GROUPS] = {
    "electrical_machine", "converter",  "pump_volumetric", "pump_hydromechanical",
    "cylinder_friction",  "throttling", "relief",          "accumulator",
    "electrical_supply",  "energy_storage", "brake_chopper", "engine",
    "valve",              "compensator",    "mechanical"};

/* which loss group a ledger item belongs to: its component type says (DDH_LG); every loss
 * names one (test_components checks the tables), the fallback only keeps the index valid */
static int loss_group(const ddh_comp *c, int item) {
  int g = ddh_equant_group(&c->type->q[item]);
  return g >= 0 ? g : DDH_LOSS_THROTTLING;
}

static void efficiencies(ddh_audit_phase *p) {
  double in = isnan(p->e_electrical) ? p->e_mech : p->e_electrical;
  p->eff_total = p->eff_machine = p->eff_hydromech = NAN;
  if (p->e_pot > 0 && in > 0) {
    p->eff_total = p->e_pot / in;
    p->eff_hydromech = p->e_pot / p->e_mech;
    p->eff_machine = p->e_mech / p->e_electrical;
  } else if (p->e_pot < 0 && in < 0) {
    p->eff_total = in / p->e_pot;
    p->eff_hydromech = p->e_mech / p->e_pot;
    p->eff_machine = p->e_electrical / p->e_mech;
  }
}

/* One interval of the record: its duration, piston travel, shaft speed and energies. The
 * phases are decided afterwards, from the whole record (two passes). */
typedef struct interval {
  double dt, dx, w; /* [s], [m], shaft speed [rad/s] (NaN: not known) */
  double el, dc, regen, mech, hydr, pot, other;
  double loss[DDH_LOSS_GROUPS];
} interval;

typedef struct record {
  interval *iv;
  int n, cap;
} record;

static interval *record_add(record *r) {
  if (r->n == r->cap) {
    int cap = r->cap ? 2 * r->cap : 1024;
    interval *iv = realloc(r->iv, (size_t)cap * sizeof *iv);
    if (!iv) {
      return NULL;
    }
    r->iv = iv;
    r->cap = cap;
  }
  interval *x = &r->iv[r->n++];
  memset(x, 0, sizeof *x);
  return x;
}

/* Phases by what drives them: the shaft. While the shaft turns (|speed| above 2 % of the
 * record's largest, and until it falls below 1 %: hysteresis) an interval is a lift or a
 * lowering by the piston's direction (faster than vth), and keeps its motion's phase while
 * the piston is slower (pressurizing, decelerating); with the shaft at rest it is holding,
 * however the load creeps, and a shaft that reverses starts a new motion. Without a shaft
 * speed the piston's speed alone decides. */
static void classify(const record *r, double vth, int *phase) {
  double wmax = 0.0;
  bool have_w = r->n > 0;
  for (int i = 0; i < r->n; i++) {
    have_w = have_w && !isnan(r->iv[i].w);
    wmax = fabs(r->iv[i].w) > wmax ? fabs(r->iv[i].w) : wmax;
  }
  have_w = have_w && wmax > 0;
  bool moving = false;
  int cur = DDH_PHASE_HOLD;
  double wprev = 0.0;
  for (int i = 0; i < r->n; i++) {
    const interval *x = &r->iv[i];
    double v = x->dt > 0 ? x->dx / x->dt : 0.0;
    int by_v = v > vth ? DDH_PHASE_LIFT : (v < -vth ? DDH_PHASE_LOWER : DDH_PHASE_HOLD);
    if (!have_w) {
      phase[i] = by_v;
      continue;
    }
    double aw = fabs(x->w);
    moving = moving ? aw >= 0.01 * wmax : aw > 0.02 * wmax;
    if (x->w * wprev < 0) {
      cur = DDH_PHASE_HOLD; /* reversed: whatever comes next is a new motion */
    }
    wprev = x->w;
    if (!moving) {
      cur = DDH_PHASE_HOLD;
    } else if (by_v != DDH_PHASE_HOLD) {
      cur = by_v;
    }
    phase[i] = cur;
  }
}

/* the record's intervals summed into the phases and the total */
static ddh_status accumulate(const record *r, double vth, bool ledger, ddh_audit *a,
                             ddh_error *err) {
  int *phase = malloc(((size_t)r->n + 1) * sizeof *phase);
  if (!phase) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  classify(r, vth, phase);
  for (int i = 0; i < r->n; i++) {
    const interval *x = &r->iv[i];
    for (int q = 0; q < 2; q++) {
      ddh_audit_phase *p = &a->ph[q ? DDH_PHASE_TOTAL : phase[i]];
      p->duration += x->dt;
      p->travel += x->dx;
      p->e_electrical += x->el;
      p->e_mech += x->mech;
      p->e_hydr += x->hydr;
      p->e_pot += x->pot;
      if (ledger) { /* what only a simulation's ledger knows */
        p->e_dc_in += x->dc;
        p->e_regen += x->regen;
        p->other += x->other;
        for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
          p->loss[g] += x->loss[g];
        }
      }
    }
  }
  free(phase);
  for (int q = 0; q < DDH_PHASES; q++) {
    efficiencies(&a->ph[q]);
  }
  return DDH_OK;
}

/* cumulative audit quantities of a simulation at its current time */
typedef struct snap {
  double x, el, dc, regen, mech, hydr, pot, stored;
  double loss[DDH_LOSS_GROUPS];
} snap;

/* cumulative audit quantities of cylinder cyl's zone (-1: the whole model) now */
static ddh_status take(const ddh_model *m, ddh_data *d, int cyl, int zone, snap *s) {
  memset(s, 0, sizeof *s);
  ddh_energy e;
  ddh_status st = ddh_energy_get(m, d, &e);
  if (st) {
    return st;
  }
  /* a model of one zone is audited whole: its supply, bus and sources included */
  const bool whole = zone < 0 || m->nzones == 1;
  if (whole) {
    s->pot = e.potential_change;
    s->stored = e.stored_change;
    s->dc = e.electrical_in;
    s->regen = e.regenerated;
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (!ddh_comp_in_zone(m, i, whole ? -1 : zone)) {
      continue;
    }
    if (!whole) {
      double de = ddh_comp_stored_change(m, d, i);
      s->stored += de;
      s->pot += (c->type->roles & DDH_ROLE_POTENTIAL) ? de : 0.0;
    }
    for (int j = 0; j < c->type->nq; j++) {
      double v = ddh_energy_item_value(m, d, c->q + j);
      int role = c->type->q[j].role;
      if (c->type->q[j].kind == EQ_LOSS) {
        s->loss[loss_group(c, j)] += v;
      } else if (role == DDH_QR_SHAFT) {
        s->mech += v; /* E_mech at the shaft, as a torque sensor measures it (the paper's) */
      } else if (role == DDH_QR_TERMINAL) {
        s->el += v;
      } else if (role == DDH_QR_HYDRAULIC && i == cyl) {
        s->hydr += v;
      }
      if (!whole && role == DDH_QR_DC_IN) { /* the zone's converters on the bus */
        s->dc += v;
      } else if (!whole && role == DDH_QR_DC_OUT) {
        s->regen += v;
      }
    }
  }
  return DDH_OK;
}

ddh_status ddh_audit_simulate(const ddh_model *m, const ddh_run_opts *opts, double vth,
                              ddh_audit *a, ddh_error *err) {
  return ddh_audit_simulate_zone(m, opts, vth, NULL, a, err);
}

ddh_status ddh_audit_simulate_zone(const ddh_model *m, const ddh_run_opts *opts, double vth,
                                   const char *cylinder, ddh_audit *a, ddh_error *err) {
  memset(a, 0, sizeof *a);
  a->simulated = 1;
  int cyl = -1, mi = -1;
  ddh_status st0 = ddh_find_cylinder(m, cylinder, "the energy audit", &cyl, err);
  if (st0) {
    return st0;
  }
  const int zone = m->zone[cyl];
  a->cylinder = cyl;
  a->zone = m->nzones == 1 ? -1 : zone;
  for (int i = 0; i < m->ncomps && mi < 0; i++) {
    if ((m->comp[i].type->roles & DDH_ROLE_MOTOR) && ddh_comp_in_zone(m, i, zone)) {
      mi = i;
    }
  }
  record rec = {0};
  ddh_data *d = NULL;
  double *y = malloc((size_t)ddh_output_count(m) * sizeof(double));
  ddh_status st = y ? ddh_data_create(m, &d, err) : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  if (!st) {
    st = ddh_reset(m, d, opts, err);
  }
  const double every = opts && opts->every > 0 ? opts->every : m->scen.output_interval;
  const double tend = opts && opts->t_end > 0 ? opts->t_end : m->scen.duration;
  const ddh_cylinder *cy = &m->comp[cyl].u.cylinder;
  const double pamb_rod = m->env.ambient_pressure * cy->arod;
  snap prev, cur;
  if (!st) {
    st = take(m, d, cyl, zone, &prev);
  }
  prev.x = st ? 0 : cy->x0;
  for (long k = 1; !st; k++) {
    double t1 = (double)k * every;
    t1 = t1 > tend ? tend : t1;
    double t0 = ddh_time(d);
    st = ddh_advance(m, d, t1, err);
    if (!st) {
      st = take(m, d, cyl, zone, &cur);
    }
    if (st) {
      break;
    }
    if (ddh_outputs(m, d, y) != DDH_OK) {
      st = ddh_fail(err, DDH_ERR_SOLVER, "%s: output evaluation failed at t = %g s", m->path, t1);
      break;
    }
    cur.x = y[m->comp[cyl].y];
    interval *x = record_add(&rec);
    if (!x) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      break;
    }
    x->dt = t1 - t0;
    x->dx = cur.x - prev.x;
    x->w = mi >= 0 ? y[m->comp[mi].y] : NAN; /* the motor's first channel: its speed */
    x->el = cur.el - prev.el;
    x->dc = cur.dc - prev.dc;
    x->regen = cur.regen - prev.regen;
    x->mech = cur.mech - prev.mech;
    /* gauge: the ambient pressure's share of (p1 A1 - p3 A3) v is p_amb A_rod v */
    x->hydr = (cur.hydr - prev.hydr) - pamb_rod * x->dx;
    x->pot = cur.pot - prev.pot;
    double lsum = 0.0;
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      x->loss[g] = cur.loss[g] - prev.loss[g];
      lsum += x->loss[g];
    }
    /* stored meanwhile, other than potential energy: what closes the balance */
    x->other = (x->dc - x->regen) - lsum - x->pot;
    prev = cur;
    if (t1 >= tend) {
      break;
    }
  }
  if (!st) {
    st = accumulate(&rec, vth, true, a, err);
  }
  free(rec.iv);
  ddh_data_free(d);
  free(y);
  return st;
}

ddh_status ddh_audit_series(const ddh_series *s, double vth, ddh_audit *a, ddh_error *err) {
  memset(a, 0, sizeof *a);
  if (!s || s->n < 2 || !s->t || !s->torque || !s->speed || !s->position || !s->p_cap) {
    return ddh_fail(err, DDH_ERR_ARG,
                    "measured audit: time, torque, speed, position and pressure are required, "
                    "with at least two rows");
  }
  if (s->p_rod && !(s->a3 > 0)) {
    return ddh_fail(err, DDH_ERR_ARG, "measured audit: a rod pressure needs the rod area");
  }
  bool el = s->voltage && s->current;
  record rec = {0};
  for (int q = 0; q < DDH_PHASES; q++) {
    ddh_audit_phase *p = &a->ph[q];
    p->e_electrical = el ? 0.0 : NAN;
    p->e_dc_in = p->e_regen = NAN;
    for (int g = 0; g < DDH_LOSS_GROUPS; g++) {
      p->loss[g] = NAN;
    }
    p->other = NAN;
  }
  for (int k = 1; k < s->n; k++) {
    double dt = s->t[k] - s->t[k - 1];
    if (!(dt > 0)) {
      free(rec.iv);
      return ddh_fail(err, DDH_ERR_RANGE, "measured audit: time must increase (row %d: %g s "
                      "after %g s)", k + 2, s->t[k], s->t[k - 1]);
    }
    double dx = s->position[k] - s->position[k - 1];
    double v = dx / dt;
    /* power at both ends of the interval; the velocity is the interval's */
    double pm0 = s->torque[k - 1] * s->speed[k - 1], pm1 = s->torque[k] * s->speed[k];
    double f0 = (s->p_cap[k - 1] - s->p_ambient) * s->a1, f1 = (s->p_cap[k] - s->p_ambient) * s->a1;
    if (s->p_rod) {
      f0 -= (s->p_rod[k - 1] - s->p_ambient) * s->a3;
      f1 -= (s->p_rod[k] - s->p_ambient) * s->a3;
    }
    double pe0 = el ? s->voltage[k - 1] * s->current[k - 1] : 0.0;
    double pe1 = el ? s->voltage[k] * s->current[k] : 0.0;
    interval *x = record_add(&rec);
    if (!x) {
      free(rec.iv);
      return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
    x->dt = dt;
    x->dx = dx;
    x->w = 0.5 * (s->speed[k - 1] + s->speed[k]);
    x->mech = 0.5 * (pm0 + pm1) * dt;
    x->hydr = 0.5 * (f0 + f1) * v * dt;
    x->pot = s->mass * s->gravity * dx;
    x->el = el ? 0.5 * (pe0 + pe1) * dt : 0.0;
  }
  ddh_status st = accumulate(&rec, vth, false, a, err);
  free(rec.iv);
  /* what measurements tell of the losses: the electrical machine's (and its converter's,
   * when the electrical power is the converter's input), electrical in less E_mech */
  for (int q = 0; st == DDH_OK && el && q < DDH_PHASES; q++) {
    a->ph[q].loss[DDH_LOSS_MACHINE] = a->ph[q].e_electrical - a->ph[q].e_mech;
  }
  return st;
}
