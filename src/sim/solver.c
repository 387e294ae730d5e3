/* solver.c - the simulation data, the run loop over the integrators (ddh_integrator:
 * esdirk.c, the default; sdirk.c with a drive's controller in the loop; cvode.c), the
 * drives' samples, outputs, statistics and snapshots. Every integrator stops at each
 * scenario breakpoint, controller sample and the end. */
#define _POSIX_C_SOURCE 200809L
#include "sim/data.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ddh_data_free(ddh_data *d) {
  if (!d) {
    return;
  }
  if (d->ig && d->ig->destroy) {
    d->ig->destroy(d);
  }
#ifndef DDH_NO_KLU
  for (int b = 0; d->nw.klu && b < d->m->jac.nblocks; b++) {
    ddh_klu_free(d->nw.klu[b]);
  }
#endif
  free(d->nw.klu);
  free(d);
}

/* a drive's discrete state, in doubles of the data's one block */
#define DRV_DOUBLES ((sizeof(ddh_drive_state) + sizeof(double) - 1) / sizeof(double))

/* The lengths the data's arrays are made of. nx is at least 1 (a circuit whose nodes are
 * all held by tanks integrates one inert state); mx is the model's own count (snapshots). */
typedef struct data_lens {
  size_t nx, mx, nq, nn, nc, ns, nr, ny, njac, ninv, nrat, nds, nsamp;
} data_lens;

static data_lens lens_of(const ddh_model *m) {
  data_lens z;
  z.mx = (size_t)m->nx;
  z.nx = m->nx > 0 ? (size_t)m->nx : 1;
  z.nq = (size_t)m->nq;
  z.nn = (size_t)m->nnodes;
  z.nc = (size_t)m->ncomps;
  z.ns = (size_t)m->ns;
  z.nr = (size_t)m->nr;
  z.nrat = (size_t)m->nrat;
  z.nds = (size_t)m->nds;
  z.nsamp = (size_t)m->nsamplers;
  z.ny = (size_t)m->nyall;
  z.njac = (size_t)m->jac.nnz + 1; /* the Jacobian by the model's pattern */
  z.ninv = (m->jac.boff ? (size_t)m->jac.boff[m->jac.nblocks] : 0) + 1; /* inverse by blocks */
  return z;
}

/* The data's arrays of doubles, listed once, as MuJoCo's MJDATA_POINTERS: the field, its
 * length, its length in a snapshot (0: not part of the state) and what a restored
 * snapshot's values may be (V_*). The block's size, the pointers into it and the
 * snapshot's arrays and checks all come from this list. */
#define DDH_DATA_ARRAYS(X)                                                                 \
  X(x, z.nx, z.mx, V_FINITE) /* state */                                                   \
  X(xs, z.nx, 0, V_NONE)        /* interpolated state */                                   \
  X(dx, z.nx, 0, V_NONE)        /* derivative scratch */                                   \
  X(xq, z.nq + 1, z.nq + 1, V_FINITE) /* ledger quadratures */                             \
  X(qds, z.nq, 0, V_NONE)                                                                  \
  X(qprev, z.nq, z.nq, V_FINITE)                                                           \
  X(qmid, z.nq, 0, V_NONE)                                                                 \
  X(yout, z.ny, 0, V_NONE)                                                                 \
  X(e0, z.nc, z.nc, V_FINITE)                                                              \
  X(pmin, z.nn, z.nn, V_NOTNAN)                                                            \
  X(pmax, z.nn, z.nn, V_NOTNAN)                                                            \
  X(cav, z.nn, z.nn, V_FINITE)                                                             \
  X(air, z.nn, z.nn, V_FINITE)  /* per node: time below the air-release pressure */        \
  X(rat_t, z.nrat, z.nrat, V_FINITE) /* per rating: time beyond, worst, first */           \
  X(rat_peak, z.nrat, z.nrat, V_NOTNAN)                                                    \
  X(rat_first, z.nrat, z.nrat, V_NOTINF)                                                   \
  X(ds, z.nds, z.nds, V_FINITE) /* the sampled controllers' discrete state */              \
  X(samp_k, z.nsamp, z.nsamp, V_FINITE) /* and the index of each one's next sample */      \
  X(w.p, z.nn, 0, V_NONE) /* the work area of one evaluation */                            \
  X(w.rho, z.nn, 0, V_NONE)                                                                \
  X(w.drho, z.nn, 0, V_NONE)                                                               \
  X(w.mdot, z.nn, 0, V_NONE)                                                               \
  X(w.qvol, z.nn, 0, V_NONE)                                                               \
  X(w.dvdt, z.nn, 0, V_NONE)                                                               \
  X(w.cacc, z.nn, 0, V_NONE)                                                               \
  X(w.vsp, z.nn, 0, V_NONE)                                                                \
  X(w.pdot, z.nn, 0, V_NONE)                                                               \
  X(w.idc, z.nn, 0, V_NONE)                                                                \
  X(w.tq, z.nn, 0, V_NONE)                                                                 \
  X(w.heat, z.nn, 0, V_NONE)                                                               \
  X(w.nu, z.nn, 0, V_NONE)                                                                 \
  X(w.drhot, z.nn, 0, V_NONE)                                                              \
  X(w.lm, z.nc, 0, V_NONE)                                                                 \
  X(w.ldm, z.nc, 0, V_NONE)                                                                \
  X(w.lf, z.nc, 0, V_NONE)                                                                 \
  X(w.fa, z.nc, 0, V_NONE)                                                                 \
  X(w.sc, z.ns, 0, V_NONE)                                                                 \
  X(w.in_speed, z.nc, z.nc, V_NOTINF) /* inputs */                                         \
  X(w.in_torque, z.nc, z.nc, V_NOTINF)                                                     \
  X(w.in_heat, z.nc, z.nc, V_NOTINF)                                                       \
  X(w.in_cmd, z.nc, z.nc, V_NOTINF)                                                        \
  X(w.in_force, z.nc, z.nc, V_NOTINF)                                                      \
  X(w.in_mass, z.nc, z.nc, V_NOTINF)                                                       \
  X(nw.J, z.njac, 0, V_NONE) /* the one-step integrators' Newton machinery */              \
  X(nw.Mi, z.ninv, 0, V_NONE)                                                              \
  X(nw.tmp, z.nx, 0, V_NONE)                                                               \
  X(nw.expl, z.nx, 0, V_NONE)                                                              \
  X(nw.gb, z.nx, 0, V_NONE)                                                                \
  X(nw.g, z.nx, 0, V_NONE)                                                                 \
  X(nw.y1, z.nx, 0, V_NONE)                                                                \
  X(nw.f1, z.nx, 0, V_NONE)                                                                \
  X(nw.y2, z.nx, 0, V_NONE)                                                                \
  X(nw.f2, z.nx, 0, V_NONE)                                                                \
  X(sd.fp, z.nx, 0, V_NONE)                                                                \
  X(nw.base, z.nx, 0, V_NONE)                                                              \
  X(xprev, z.nx, z.mx, V_FINITE)                                                           \
  X(sd.q1, z.nq, 0, V_NONE)                                                                \
  X(nw.sol, z.nx, 0, V_NONE)                                                               \
  X(es.K, 6 * z.nx, 0, V_NONE) /* esdirk */                                                \
  X(es.Q, 6 * z.nq, 0, V_NONE)                                                             \
  X(es.f0, z.nx, 0, V_NONE)                                                                \
  X(es.y, z.nx, 0, V_NONE)                                                                 \
  X(es.ewt, z.nx, 0, V_NONE)                                                               \
  X(es.g0, z.nr, 0, V_NONE)                                                                \
  X(es.g1, z.nr, 0, V_NONE)                                                                \
  X(es.ga, z.nr, 0, V_NONE)                                                                \
  X(w.jv, z.nn, 0, V_NONE) /* last: among the work area's arrays it moved the hot ones */    \
                           /* (prototype2: 2.5-3.5 % slower, at 0.3 % more instructions) */

ddh_status ddh_data_create(const ddh_model *m, ddh_data **out, ddh_error *err) {
  if (!m || !out) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_data_create: model and out are required");
  }
  *out = NULL;
  const data_lens z = lens_of(m);
  size_t ndoubles = z.nx /* nw.piv: nx ints */ + (size_t)m->ndrives * DRV_DOUBLES;
#define COUNT(field, len, snap, rule) ndoubles += (len);
  DDH_DATA_ARRAYS(COUNT)
#undef COUNT
  ddh_data *d = calloc(1, sizeof *d + ndoubles * sizeof(double));
  if (!d) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  d->m = m;
  double *p = (double *)(d + 1);
#define TAKE(field, len, snap, rule) \
  d->field = p;                \
  p += (len);
  DDH_DATA_ARRAYS(TAKE)
#undef TAKE
  d->nw.piv = (int *)p; /* nx ints fit in nx doubles */
  p += z.nx;
  d->drv = (ddh_drive_state *)p; /* aligned as doubles are */
  for (int k = 0; k < m->ndrives; k++) {
    d->drv[k].cmd_pos = NAN;
    d->drv[k].cmd_vel = NAN;
  }
  ddh_work *w = &d->w;
  w->drv = d->drv;
  w->ds = d->ds;
  w->th = m->node_th;
  w->cp = m->fluid.specific_heat;
  const size_t nc = z.nc;
  w->qd = d->qds;
  for (size_t i = 0; i < nc; i++) {
    w->in_speed[i] = NAN;
    w->in_torque[i] = NAN;
    w->in_heat[i] = NAN;
    w->in_cmd[i] = NAN;
    w->in_force[i] = NAN;
    w->in_mass[i] = NAN;
  }
  ddh_status st = DDH_OK;
  /* large blocks of the circuit (or every block, linear_solver: klu) by sparse LU */
  d->nw.klu = calloc((size_t)m->jac.nblocks + 1, sizeof *d->nw.klu);
  if (!d->nw.klu) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto fail;
  }
#ifndef DDH_NO_KLU
  int dense_max = ddh_integrator_of(m) == &ddh_integrator_sdirk ? DDH_DENSE_MAX
                                                                : DDH_DENSE_MAX_VARIABLE;
  for (int b = 0; b < m->jac.nblocks; b++) {
    int nb = m->jac.bstart[b + 1] - m->jac.bstart[b];
    if (m->solver.linear == 2 || (m->solver.linear == 0 && nb > dense_max)) {
      st = ddh_klu_create(m, b, &d->nw.klu[b], err);
      if (st) {
        goto fail;
      }
      d->nw.use_klu = true;
    }
  }
#endif
  memcpy(d->x, m->x0, (size_t)m->nx * sizeof(double));
  d->ig = ddh_integrator_of(m);
  if (d->ig->create) {
    st = d->ig->create(d, err);
    if (st) {
      goto fail;
    }
  }
  *out = d;
  return DDH_OK;
fail:
  ddh_data_free(d);
  return st;
}

/* the integrator the model's solver section asks for: auto is sdirk with drives in the
 * loop, else esdirk */
const ddh_integrator *ddh_integrator_of(const ddh_model *m) {
  switch (m->solver.method) {
  case DDH_METHOD_BDF:
    return &ddh_integrator_cvode;
  case DDH_METHOD_SDIRK:
    return &ddh_integrator_sdirk;
  case DDH_METHOD_ESDIRK:
    return &ddh_integrator_esdirk;
  default:
    return m->has_ctrl ? &ddh_integrator_sdirk : &ddh_integrator_esdirk;
  }
}

const char *ddh_method_name(int method) {
  static const char *const name[] = {"?", "bdf", "sdirk", "esdirk"};
  return method >= 1 && method <= 3 ? name[method] : name[0];
}

ddh_status ddh_solver_stats_get(const ddh_data *d, ddh_solver_stats *s) {
  if (!d || !s) {
    return DDH_ERR_ARG;
  }
  *s = d->acc;
  s->method = d->ig->method;
  s->fixed_step = s->method == DDH_METHOD_SDIRK ? d->sd.h : NAN;
  if (d->ig->stats) {
    d->ig->stats(d, s);
  }
  return DDH_OK;
}

/* outputs at (t, x): node pressures, then every component's channels */
static ddh_status outputs_at(ddh_data *d, double t, const double *x, double *y) {
  const ddh_model *m = d->m;
  if (ddh_rhs_eval(m, &d->w, t, x, d->dx)) {
    return DDH_ERR_SOLVER;
  }
  for (int i = 0; i < m->nnodes; i++) {
    y[i] = d->w.p[i];
    /* oil in the node, its chambers and accumulators (NaN for a tank's boundless one); the
     * net current into a bus; the net torque on a shaft (on a driven one: its driver's); the
     * net heat flow into a thermal node */
    const ddh_node *n = &m->node[i];
    y[m->nnodes + i] = n->domain == DDH_DOMAIN_DC           ? d->w.idc[i]
                       : n->domain == DDH_DOMAIN_ROTATIONAL ? (n->x >= 0 ? 1.0 : -1.0) * d->w.tq[i]
                       : n->domain == DDH_DOMAIN_THERMAL    ? d->w.heat[i]
                       : n->fixed                           ? NAN
                                                            : d->w.rho[i] * d->w.vsp[i];
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (c->type->out) {
      c->type->out(m, c, x, &d->w, y + c->y);
    }
  }
  return DDH_OK;
}

ddh_status ddh_outputs(const ddh_model *m, ddh_data *d, double *y) {
  if (!m || !d || !y || d->m != m) {
    return DDH_ERR_ARG;
  }
  return outputs_at(d, d->t, d->x, y);
}

static double stored_of(ddh_data *d, int i) {
  const ddh_comp *c = &d->m->comp[i];
  return c->type->stored ? c->type->stored(d->m, c, d->x, &d->w) : 0.0;
}

/* after an evaluation at the current state (ddh_energy_get makes one) */
double ddh_comp_stored_change(const ddh_model *m, const ddh_data *d, int i) {
  const ddh_comp *c = &m->comp[i];
  double e = c->type->stored ? c->type->stored(m, c, d->x, &d->w) : 0.0;
  return e - d->e0[i];
}

double ddh_oil_mass(const ddh_model *m, ddh_data *d) {
  if (ddh_rhs_eval(m, &d->w, d->t, d->x, d->dx)) {
    return NAN;
  }
  double mass = 0.0;
  for (int i = 0; i < m->nnodes; i++) {
    if (!m->node[i].fixed) {
      mass += d->w.rho[i] * d->w.vsp[i];
    }
  }
  for (int i = 0; i < m->nq; i++) {
    if (m->qkind[i] == EQ_MASS) {
      mass += d->xq[i];
    }
  }
  return mass;
}

static void track(ddh_data *d, double t_prev, double t) {
  const ddh_model *m = d->m;
  for (int i = 0; i < m->nnodes; i++) {
    double p = ddh_node_p(m, i, d->x); /* a driven shaft's: its source's over the ratio */
    d->pmin[i] = p < d->pmin[i] ? p : d->pmin[i];
    d->pmax[i] = p > d->pmax[i] ? p : d->pmax[i];
    if (p < m->fluid.vapour_pressure && m->node[i].domain == DDH_DOMAIN_HYDRAULIC) {
      d->cav[i] += t - t_prev;
    }
    if (p < m->fluid.air_release && m->node[i].domain == DDH_DOMAIN_HYDRAULIC) {
      d->air[i] += t - t_prev;
    }
  }
  /* the components' ratings: the time beyond, when first, how far */
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_comp *c = &m->comp[ci];
    double v[8], lim[8];
    if (!c->type->rate || c->type->nrat > 8) {
      continue;
    }
    c->type->rate(m, c, d->x, v, lim);
    for (int k = 0; k < c->type->nrat; k++) {
      int r = c->rt + k;
      bool above = c->type->rat[k].above != 0;
      d->rat_peak[r] = above ? fmax(d->rat_peak[r], v[k]) : fmin(d->rat_peak[r], v[k]);
      if (!isnan(lim[k]) && (above ? v[k] > lim[k] : v[k] < lim[k])) {
        d->rat_t[r] += t - t_prev;
        if (isnan(d->rat_first[r])) {
          d->rat_first[r] = t;
        }
      }
    }
  }
}

ddh_status ddh_reset(const ddh_model *m, ddh_data *d, const ddh_run_opts *o, ddh_error *err) {
  if (!m || !d || d->m != m) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_reset: the data were not created for this model");
  }
  ddh_run_opts def = {0};
  if (!o) {
    o = &def;
  }
  d->rtol = o->rtol > 0 ? o->rtol : m->solver.rtol;
  d->every = o->every > 0 ? o->every : m->scen.output_interval;
  d->t_end = o->t_end > 0 ? o->t_end : m->scen.duration;
  d->max_step = o->max_step > 0 ? o->max_step : m->solver.max_step;
  if (!(d->rtol >= DDH_RTOL_MIN && d->rtol <= DDH_RTOL_MAX)) {
    return ddh_fail(err, DDH_ERR_RANGE, "rtol %g is out of range [%g, %g]", d->rtol, DDH_RTOL_MIN,
                    DDH_RTOL_MAX);
  }
  memcpy(d->x, m->x0, (size_t)m->nx * sizeof(double));
  memset(d->xq, 0, (size_t)(m->nq + 1) * sizeof(double));
  /* the sampled controllers from their start, before the first evaluation reads them */
  for (int k = 0; k < m->nsamplers; k++) {
    const ddh_comp *c = &m->comp[m->samplers[k]];
    d->samp_k[k] = 0.0;
    if (c->type->sample_reset) {
      c->type->sample_reset(m, c, d->ds + c->ds);
    }
  }
  /* start the drives in balance with their loads; twice, so that what one settles (a
   * generator's current) is the load another settles to (the engine driving it) */
  for (int pass = 0; pass < 2; pass++) {
    if (ddh_rhs_eval(m, &d->w, 0.0, d->x, d->dx)) {
      return ddh_fail(err, DDH_ERR_RANGE, "%s: the initial state is outside the fluid model "
                      "(a pressure is not positive)", m->path);
    }
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *c = &m->comp[i];
      if (c->type->settle) {
        c->type->settle(m, c, d->x, &d->w);
      }
    }
  }
  if (ddh_rhs_eval(m, &d->w, 0.0, d->x, d->dx)) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: the initial state is outside the fluid model", m->path);
  }
  if (m->has_ctrl) {
    /* the drive program takes over the motor, holding the load it finds */
    ddh_ctrl_reset(m, d);
    if (ddh_rhs_eval(m, &d->w, 0.0, d->x, d->dx)) {
      return ddh_fail(err, DDH_ERR_RANGE, "%s: the initial state is outside the fluid model",
                      m->path);
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    d->e0[i] = stored_of(d, i);
  }
  memset(&d->acc, 0, sizeof d->acc);
  d->t = 0.0;
  ddh_status st = d->ig->reset(d, err);
  if (st) {
    return st;
  }
  d->t = 0.0;
  d->next_k = 0;
  d->next_break = 0;
  for (int i = 0; i < m->nnodes; i++) {
    d->pmin[i] = INFINITY;
    d->pmax[i] = -INFINITY;
    d->cav[i] = 0.0;
    d->air[i] = 0.0;
  }
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_comp *c = &m->comp[ci];
    for (int k = 0; k < c->type->nrat; k++) {
      d->rat_t[c->rt + k] = 0.0;
      d->rat_peak[c->rt + k] = c->type->rat[k].above ? -INFINITY : INFINITY;
      d->rat_first[c->rt + k] = NAN;
    }
  }
  track(d, 0.0, 0.0);
  d->ready = true;
  d->mass0 = ddh_oil_mass(m, d);
  return DDH_OK;
}

double ddh_time(const ddh_data *d) { return d->t; }

static ddh_status deliver(ddh_data *d, double t_upto, ddh_error *err) {
  const ddh_model *m = d->m;
  while (d->fn) {
    double ts = (double)d->next_k * d->every;
    if (ts > t_upto * (1 + 1e-12) + 1e-12 || ts > d->t_end * (1 + 1e-12)) {
      break;
    }
    if (ts < d->t) { /* within the last step */
      ddh_status st = d->ig->interp(d, ts, d->xs, err);
      if (st) {
        return st;
      }
    } else {
      memcpy(d->xs, d->x, (size_t)m->nx * sizeof(double));
    }
    if (outputs_at(d, ts, d->xs, d->yout)) {
      return ddh_fail(err, DDH_ERR_SOLVER, "output evaluation failed at t = %g s", ts);
    }
    if (d->fn(d->user, ts, d->yout, m->nyall)) {
      return ddh_fail(err, DDH_ERR_ABORTED, "stopped by the caller at t = %g s", ts);
    }
    d->next_k++;
  }
  return DDH_OK;
}

ddh_status ddh_advance(const ddh_model *m, ddh_data *d, double t, ddh_error *err) {
  if (!m || !d || d->m != m || !d->ready) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_advance: call ddh_reset first");
  }
  if (t > d->t_end) {
    t = d->t_end;
  }
  ddh_status st = deliver(d, d->t, err);
  if (d->ig->inputs_changed) {
    d->ig->inputs_changed(d); /* the caller may have changed inputs since the last call */
  }
  /* a target within rounding of the current time (k * dt against a breakpoint) is reached */
  const double eps = 1e-12 * (fabs(t) > 1.0 ? fabs(t) : 1.0);
  while (!st && d->t < t - eps) {
    double tstop = t;
    /* each drive samples on its own grid; its outputs are held in between */
    for (int k = 0; k < m->ndrives; k++) {
      double ts = m->comp[m->drives[k]].u.drive.ts;
      double tk = (double)d->drv[k].k * ts;
      if (tk <= d->t + eps) {
        ddh_ctrl_sample(m, d, k, d->t);
        if (d->ig->inputs_changed) {
          d->ig->inputs_changed(d); /* a new torque reference */
        }
        tk = (double)d->drv[k].k * ts;
      }
      tstop = tk < tstop ? tk : tstop;
    }
    for (int k = 0; k < m->nsamplers; k++) { /* so does each sampled controller */
      const ddh_comp *c = &m->comp[m->samplers[k]];
      double ts = c->type->period(c);
      double tk = d->samp_k[k] * ts;
      if (tk <= d->t + eps) {
        c->type->sample(m, c, d->t, d->x, &d->w, d->ds + c->ds);
        d->samp_k[k] += 1.0;
        if (d->ig->inputs_changed) {
          d->ig->inputs_changed(d);
        }
        tk = d->samp_k[k] * ts;
      }
      tstop = tk < tstop ? tk : tstop;
    }
    while (d->next_break < m->nbreaks && m->breaks[d->next_break] <= d->t) {
      d->next_break++;
    }
    bool at_break = false;
    if (d->next_break < m->nbreaks && m->breaks[d->next_break] <= tstop) {
      tstop = m->breaks[d->next_break];
      at_break = true;
    }
    double t_prev = d->t;
    st = d->ig->step(d, tstop, at_break, err);
    if (st) {
      return st;
    }
    track(d, t_prev, d->t);
    st = deliver(d, d->t, err);
    if (at_break && d->t >= tstop) {
      d->next_break++;
    }
  }
  return st;
}

ddh_status ddh_simulate(const ddh_model *m, ddh_data *d, const ddh_run_opts *o, ddh_sample_fn fn,
                        void *user, ddh_error *err) {
  double t0 = now_s();
  ddh_status st = ddh_reset(m, d, o, err);
  if (st) {
    return st;
  }
  /* what a run may cost, refused before it starts (DDH_MAX_ROWS, DDH_MAX_FIXED_STEPS) */
  double rows = fn ? floor(d->t_end / d->every) + 2.0 : 0.0;
  if (rows > DDH_MAX_ROWS) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: an output every %g s over %g s is %.3g samples, more than %.0e; "
                    "raise the output interval",
                    m->path, d->every, d->t_end, rows, DDH_MAX_ROWS);
  }
  if (d->ig->method == DDH_METHOD_SDIRK && d->t_end / d->sd.h > DDH_MAX_FIXED_STEPS) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s: %g s in fixed steps of %g s is %.3g steps, more than %.0e; shorten "
                    "the scenario or raise solver.fixed_step",
                    m->path, d->t_end, d->sd.h, d->t_end / d->sd.h, DDH_MAX_FIXED_STEPS);
  }
  d->fn = fn;
  d->user = user;
  st = ddh_advance(m, d, d->t_end, err);
  /* the run's end is a sample too when the interval does not divide it */
  double last = (double)(d->next_k - 1) * d->every;
  if (!st && fn && d->next_k > 0 && last < d->t_end * (1 - 1e-12) - 1e-12) {
    if (outputs_at(d, d->t, d->x, d->yout)) {
      st = ddh_fail(err, DDH_ERR_SOLVER, "output evaluation failed at t = %g s", d->t);
    } else if (fn(user, d->t, d->yout, m->nyall)) {
      st = ddh_fail(err, DDH_ERR_ABORTED, "stopped by the caller at t = %g s", d->t);
    }
  }
  d->fn = NULL;
  d->user = NULL;
  d->acc.wall_s = now_s() - t0;
  return st;
}

ddh_status ddh_set_input(const ddh_model *m, ddh_data *d, const char *key, double value) {
  if (!m || !d || !key) {
    return DDH_ERR_ARG;
  }
  char name[DDH_NAME_MAX];
  const char *k;
  if (!ddh_split_key(key, name, &k)) {
    return DDH_ERR_KEY;
  }
  int ci = ddh_model_component_index(m, name);
  const ddh_ctype *t = ci >= 0 ? m->comp[ci].type : NULL;
  for (int j = 0; t && t->input && j < t->nin; j++) {
    if (strcmp(k, t->in[j].key) == 0) {
      return t->input(m, &m->comp[ci], j, value, d->x, d->xq, &d->w);
    }
  }
  return DDH_ERR_KEY;
}

int ddh_output_count(const ddh_model *m) { return m->nyall; }
const char *ddh_output_name(const ddh_model *m, int i) {
  return i >= 0 && i < m->nyall ? m->yname[i] : NULL;
}
const char *ddh_output_unit(const ddh_model *m, int i) {
  return i >= 0 && i < m->nyall ? m->yunit[i] : NULL;
}

int ddh_output_index(const ddh_model *m, const char *name) {
  for (int i = 0; i < m->nyall; i++) {
    if (strcmp(m->yname[i], name) == 0) {
      return i;
    }
  }
  return -1;
}

ddh_status ddh_node_stats(const ddh_model *m, const ddh_data *d, int i, double *pmin,
                          double *pmax, double *pfinal, double *cav) {
  if (!m || !d || i < 0 || i >= m->nnodes) {
    return DDH_ERR_ARG;
  }
  if (pmin) {
    *pmin = d->pmin[i];
  }
  if (pmax) {
    *pmax = d->pmax[i];
  }
  if (pfinal) {
    *pfinal = ddh_node_p(m, i, d->x);
  }
  if (cav) {
    *cav = d->cav[i];
  }
  return DDH_OK;
}

double ddh_node_air_release_s(const ddh_model *m, const ddh_data *d, int i) {
  return m && d && d->m == m && i >= 0 && i < m->nnodes ? d->air[i] : NAN;
}

int ddh_rating_count(const ddh_model *m) { return m ? m->nrat : 0; }

ddh_status ddh_rating_get(const ddh_model *m, const ddh_data *d, int k, ddh_rating_stat *out) {
  if (!m || !d || d->m != m || !out || k < 0 || k >= m->nrat) {
    return DDH_ERR_ARG;
  }
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_comp *c = &m->comp[ci];
    if (k >= c->rt && k < c->rt + c->type->nrat) {
      const ddh_rating *r = &c->type->rat[k - c->rt];
      double v[8], lim[8];
      c->type->rate(m, c, d->x, v, lim);
      out->component = c->name;
      out->name = r->name;
      out->unit = r->unit;
      out->above = r->above;
      out->limit = lim[k - c->rt];
      out->worst = d->rat_peak[k];
      out->time_beyond = d->rat_t[k];
      out->first = d->rat_first[k];
      return DDH_OK;
    }
  }
  return DDH_ERR_ARG;
}

/* ---------- energy ledger ---------- */
ddh_status ddh_energy_get(const ddh_model *m, ddh_data *d, ddh_energy *e) {
  if (!m || !d || !e || !d->ready) {
    return DDH_ERR_ARG;
  }
  memset(e, 0, sizeof *e);
  if (ddh_rhs_eval(m, &d->w, d->t, d->x, d->dx)) {
    return DDH_ERR_SOLVER;
  }
  for (int i = 0; i < m->nq; i++) {
    double v = d->xq[i];
    switch (m->qkind[i]) {
    case EQ_LOSS:
      e->losses += v;
      break;
    case EQ_STORE:
      e->stored_change += v;
      break;
    case EQ_SUPPLY:
      e->electrical_in += v;
      break;
    case EQ_RETURN:
      e->regenerated += v;
      break;
    case EQ_BOUNDARY:
      e->boundary += v;
      break;
    default:
      break;
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    double de = stored_of(d, i) - d->e0[i];
    e->stored_change += de;
    if (c->type->roles & DDH_ROLE_POTENTIAL) {
      e->potential_change += de;
    }
    for (int j = 0; j < c->type->nq; j++) {
      int role = c->type->q[j].role;
      e->shaft += role == DDH_QR_SHAFT ? d->xq[c->q + j] : 0.0;
      e->hydraulic += role == DDH_QR_HYDRAULIC ? d->xq[c->q + j] : 0.0;
      if (role == DDH_QR_FUEL && m->qkind[c->q + j] == EQ_SUPPLY) { /* a supply, not electrical */
        e->fuel += d->xq[c->q + j];
        e->electrical_in -= d->xq[c->q + j];
      }
    }
  }
  e->residual = e->electrical_in + e->fuel - e->regenerated - e->losses - e->stored_change -
                e->boundary;
  return DDH_OK;
}

int ddh_energy_item_count(const ddh_model *m) { return m->nq; }
const char *ddh_energy_item_name(const ddh_model *m, int i) {
  return i >= 0 && i < m->nq ? m->qname[i] : NULL;
}
const char *ddh_energy_item_kind(const ddh_model *m, int i) {
  static const char *const k[] = {"loss", "store",  "supply", "return",
                                  "boundary", "info", "mass", "charge"};
  return i >= 0 && i < m->nq ? k[m->qkind[i]] : NULL;
}
double ddh_energy_item_value(const ddh_model *m, const ddh_data *d, int i) {
  return i >= 0 && i < m->nq ? d->xq[i] : NAN;
}

/* ---------- snapshots ---------- */
/* A snapshot is the header, the drives' states and the state arrays, with a checksum over
 * all of it: a state from outside (an FMU importer's bytes) is checked field by field
 * before anything of it is taken, and a bad one is refused. */
#define SNAP_MAGIC 0x64646874u /* "ddht" (version 2: with a checksum) */
enum { V_NONE, V_FINITE, V_NOTNAN, V_NOTINF }; /* what a snapshot array's values may be */

typedef struct snap_head {
  uint32_t magic;
  uint32_t nx, nq, nc, nn;
  uint32_t ndrives;
  int32_t next_break;
  int32_t ready; /* 0 or 1 (not a bool: any byte may arrive here) */
  int64_t next_k;
  uint64_t check; /* of the whole snapshot with this field zero */
  double t;
  double mass0, sd_tprev, es_h, es_eprev;
  ddh_solver_stats acc;
} snap_head; /* then the drives' states, then the arrays */

/* the arrays of the state, in the list's order, with their lengths and value rules */
/* (d NULL: the lengths and rules only) */
static int snap_arrays(const ddh_model *m, const ddh_data *d, double **a, size_t *n, int *rule) {
  const data_lens z = lens_of(m);
  int k = 0;
#define SNAP(field, len, snap, r) \
  if ((snap) > 0) {               \
    a[k] = d ? d->field : NULL;   \
    rule[k] = (r);                \
    n[k++] = (snap);              \
  }
  DDH_DATA_ARRAYS(SNAP)
#undef SNAP
  return k;
}

size_t ddh_state_size(const ddh_model *m) {
  const data_lens z = lens_of(m);
  size_t n = 0;
#define SIZE(field, len, snap, rule) n += (snap);
  DDH_DATA_ARRAYS(SIZE)
#undef SIZE
  return sizeof(snap_head) + (size_t)m->ndrives * sizeof(ddh_drive_state) + sizeof(double) * n;
}

static uint64_t snap_hash(const unsigned char *p, size_t n) {
  uint64_t h = 1469598103934665603ull; /* FNV-1a */
  for (size_t i = 0; i < n; i++) {
    h = (h ^ p[i]) * 1099511628211ull;
  }
  return h;
}

/* the checksum of a snapshot: its bytes with the header's check field read as zero */
static uint64_t snap_check(const unsigned char *buf, size_t size) {
  snap_head h;
  memcpy(&h, buf, sizeof h);
  h.check = 0;
  uint64_t a = snap_hash((const unsigned char *)&h, sizeof h);
  uint64_t b = snap_hash(buf + sizeof h, size - sizeof h);
  return a ^ (b * 0x9E3779B97F4A7C15ull);
}

ddh_status ddh_state_save(const ddh_model *m, const ddh_data *d, void *buf, size_t size) {
  if (!m || !d || !buf || d->m != m || size != ddh_state_size(m)) {
    return DDH_ERR_ARG;
  }
  snap_head h;
  memset(&h, 0, sizeof h);
  h.magic = SNAP_MAGIC;
  h.nx = (uint32_t)m->nx;
  h.nq = (uint32_t)m->nq;
  h.nc = (uint32_t)m->ncomps;
  h.nn = (uint32_t)m->nnodes;
  h.t = d->t;
  h.ndrives = (uint32_t)m->ndrives;
  h.next_k = d->next_k;
  h.next_break = d->next_break;
  h.ready = d->ready ? 1 : 0;
  h.mass0 = d->mass0;
  h.sd_tprev = d->tprev;
  h.es_h = d->es.h;
  h.es_eprev = d->es.eprev;
  h.acc = d->acc;
  unsigned char *p = buf;
  memcpy(p, &h, sizeof h);
  p += sizeof h;
  memcpy(p, d->drv, (size_t)m->ndrives * sizeof *d->drv);
  p += (size_t)m->ndrives * sizeof *d->drv;
  double *a[32];
  size_t n[32];
  int rule[32];
  int k = snap_arrays(m, d, a, n, rule);
  for (int i = 0; i < k; i++) {
    memcpy(p, a[i], n[i] * sizeof(double));
    p += n[i] * sizeof(double);
  }
  h.check = snap_check(buf, size);
  memcpy(buf, &h, sizeof h);
  return DDH_OK;
}

static bool nan_or_finite(double v) { return isnan(v) || isfinite(v); }

/* a saved drive state: its settings become the model's (from a drive initialised now),
 * its dynamic state must be one the program can step from */
static bool drive_state_ok(const ddh_model *m, int k, ddh_drive_state *ds) {
  const ddh_drive *dr = &m->comp[m->drives[k]].u.drive;
  ddhc_drive ref;
  if (ddhc_drive_init(&ref, &dr->cfg) != DDHC_OK) {
    return false;
  }
  ddhc_drive_adopt_config(&ds->drive, &ref);
  ddhc_drive probe = ds->drive;
  probe.out = ds->out; /* the copy the outputs read obeys the same rules */
  bool ok = ddhc_drive_check(&ds->drive) == DDHC_OK && ddhc_drive_check(&probe) == DDHC_OK &&
            ds->k >= 0 && ds->k <= DDH_MAX_FIXED_STEPS && nan_or_finite(ds->cmd_pos) &&
            nan_or_finite(ds->cmd_vel) && nan_or_finite(ds->t_detect) &&
            nan_or_finite(ds->x_detect) && nan_or_finite(ds->warm_t0) &&
            nan_or_finite(ds->warm_t1) && nan_or_finite(ds->warm_T0) &&
            nan_or_finite(ds->warm_T1) && isfinite(ds->warm_e0) && isfinite(ds->warm_energy);
  for (int i = 0; i < 4; i++) {
    ok = ok && isfinite(ds->stuck[i]);
  }
  return ok;
}

ddh_status ddh_state_check(const ddh_model *m, const void *buf, size_t size, ddh_error *err) {
  if (!m || !buf) {
    return ddh_fail(err, DDH_ERR_ARG, "state: no model or no state");
  }
  snap_head h;
  if (size != ddh_state_size(m)) {
    return ddh_fail(err, DDH_ERR_ARG, "state: %zu bytes, this model's states have %zu",
                    size, ddh_state_size(m));
  }
  memcpy(&h, buf, sizeof h);
  if (h.magic != SNAP_MAGIC || h.nx != (uint32_t)m->nx || h.nq != (uint32_t)m->nq ||
      h.nc != (uint32_t)m->ncomps || h.nn != (uint32_t)m->nnodes ||
      h.ndrives != (uint32_t)m->ndrives) {
    return ddh_fail(err, DDH_ERR_ARG, "state: the state is not one of this model");
  }
  if (h.check != snap_check(buf, size)) {
    return ddh_fail(err, DDH_ERR_ARG, "state: the state is corrupted (checksum)");
  }
  const ddh_solver_stats *c = &h.acc;
  if (!(h.ready == 0 || h.ready == 1) || !isfinite(h.t) || h.next_k < 0 ||
      h.next_k > DDH_MAX_ROWS + 1 || h.next_break < 0 || h.next_break > m->nbreaks ||
      !isfinite(h.mass0) || !isfinite(h.sd_tprev) || !isfinite(h.es_h) || h.es_h < 0 ||
      !isfinite(h.es_eprev) || c->steps < 0 || c->rhs_evals < 0 || c->jac_evals < 0 ||
      c->lin_rhs_evals < 0 || c->err_test_fails < 0 || c->nonlin_fails < 0 || c->events < 0 ||
      c->reinits < 0 || !isfinite(c->wall_s) || c->method < 0 || c->method > DDH_METHOD_ESDIRK) {
    return ddh_fail(err, DDH_ERR_ARG, "state: the state's header is out of range");
  }
  const unsigned char *pdrv = (const unsigned char *)buf + sizeof h;
  /* the drives, each checked in a copy before any is taken */
  for (int k = 0; k < m->ndrives; k++) {
    ddh_drive_state tmp;
    memcpy(&tmp, pdrv + (size_t)k * sizeof tmp, sizeof tmp);
    if (!drive_state_ok(m, k, &tmp)) {
      return ddh_fail(err, DDH_ERR_ARG,
                      "state: drive %s: the saved state is out of range",
                      m->comp[m->drives[k]].name);
    }
  }
  const unsigned char *p = pdrv + (size_t)m->ndrives * sizeof(ddh_drive_state);
  double *a[32];
  size_t n[32];
  int rule[32];
  int k = snap_arrays(m, NULL, a, n, rule);
  const unsigned char *q = p;
  for (int i = 0; i < k; i++) {
    for (size_t j = 0; j < n[i]; j++, q += sizeof(double)) {
      double v;
      memcpy(&v, q, sizeof v);
      if ((rule[i] == V_FINITE && !isfinite(v)) || (rule[i] == V_NOTNAN && isnan(v)) ||
          (rule[i] == V_NOTINF && isinf(v))) {
        return ddh_fail(err, DDH_ERR_ARG,
                        "state: the state holds a value out of range (%g)", v);
      }
    }
  }
  return DDH_OK;
}

/* internal: after a deliberate change of a snapshot's bytes (the state fuzzer), make its
 * checksum match again, so that the field checks behind it are reached */
void ddh_state_seal(void *buf, size_t size) {
  snap_head h;
  memcpy(&h, buf, sizeof h);
  h.check = snap_check(buf, size);
  memcpy(buf, &h, sizeof h);
}

ddh_status ddh_state_restore(const ddh_model *m, ddh_data *d, const void *buf, size_t size,
                             ddh_error *err) {
  if (!m || !d || !buf || d->m != m) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_state_restore: the data were not made for this model");
  }
  ddh_status st = ddh_state_check(m, buf, size, err);
  if (st) {
    return st;
  }
  snap_head h;
  memcpy(&h, buf, sizeof h);
  const unsigned char *pdrv = (const unsigned char *)buf + sizeof h;
  const unsigned char *p = pdrv + (size_t)m->ndrives * sizeof *d->drv;
  double *a[32];
  size_t n[32];
  int rule[32];
  int k = snap_arrays(m, d, a, n, rule);
  /* all checked: take it */
  for (int j = 0; j < m->ndrives; j++) {
    memcpy(&d->drv[j], pdrv + (size_t)j * sizeof *d->drv, sizeof *d->drv);
    drive_state_ok(m, j, &d->drv[j]); /* checked above; this puts in the model's settings */
  }
  for (int i = 0; i < k; i++) {
    memcpy(a[i], p, n[i] * sizeof(double));
    p += n[i] * sizeof(double);
  }
  d->t = h.t;
  d->next_k = h.next_k;
  d->next_break = h.next_break;
  d->ready = h.ready == 1;
  d->mass0 = h.mass0;
  d->tprev = h.sd_tprev;
  d->es.h = h.es_h;
  d->es.eprev = h.es_eprev;
  d->acc = h.acc;
  return d->ready ? d->ig->restart(d, err) : DDH_OK;
}
