/* sdirk.c - the fixed-step implicit integrator: two-stage, L-stable, stiffly accurate
 * SDIRK of order 2 (Alexander 1977), gamma = 1 - 1/sqrt(2):
 *   Y1 = x + h g f(t + g h, Y1)
 *   x' = Y2 = x + h ((1 - g) F1 + g f(t + h, Y2)),   F1 = (Y1 - x)/(g h)
 * Each stage is solved by a modified Newton iteration on (I - g h J) dY = -G(Y), with a
 * finite-difference Jacobian J that is kept while the iteration converges and renewed
 * when it does not; the inverse of I - g h J (newton.c) is renewed when h or J change.
 * A stage that does not converge, or a state outside the fluid model's domain, halves
 * the step (up to 2^-12 of it) for this step only. The energy ledger is integrated with
 * the method's own weights, so that it is consistent with the states.
 * Why a fixed step: with the drive's controller in the loop the plant gets a new torque
 * reference every sample (4 kHz), and a variable-order multistep method restarts its
 * step-size history at each of those steps (about twenty steps a sample); a one-step
 * method at the sample rate needs one. It is also what a real-time target runs. */
#include "sim/data.h"

#include <string.h>

#define GAMMA 0.29289321881345247560 /* 1 - 1/sqrt(2) */
#define NEWTON_MAX 7
#define JAC_AGE_MAX 200 /* steps before the Jacobian is renewed even if it converges */

/* Solve Y = base + gh f(t, Y) from the guess in Y; f and q at the solution on return.
 * 0: converged, 1: no convergence, 2: outside the domain. */
static int stage(ddh_data *d, double t, double gh, const double *base, double *Y, double *f,
                 double *q) {
  const int n = d->m->nx;
  double *g = d->nw.g;
  double prev = 0.0;
  for (int it = 0; it < NEWTON_MAX; it++) {
    if (ddh_nw_correct(d, t, gh, base, Y, f, q)) {
      return 2;
    }
    double nrm = 0.0;
    for (int i = 0; i < n; i++) {
      double wt = d->rtol * fabs(Y[i]) + d->rtol * d->m->xnom[i];
      double r = g[i] / wt;
      nrm += r * r;
    }
    nrm = sqrt(nrm / (n > 0 ? n : 1));
    if (!isfinite(nrm) || (it > 0 && nrm > 2.0 * prev && nrm > 1.0)) {
      return 1;
    }
    if (nrm < 0.05) {
      /* converged: f and q are those at Y before this last correction, which is below a
       * twentieth of the tolerance (the stage's derivative is taken from Y itself). The
       * non-stiff states take the value that derivative gives, base + gh f: a state that
       * integrates a ledger power (a battery's charge, a heat) then moves by what the
       * ledger books, to rounding */
      const double *ex = d->nw.expl;
      for (int i = 0; i < n; i++) {
        Y[i] = ex[i] != 0.0 ? base[i] + gh * f[i] : Y[i];
      }
      return 0;
    }
    prev = nrm;
  }
  return 1;
}

/* one step of size h from (d->t, d->x): 0 ok, else failed (state untouched) */
static int try_step(ddh_data *d, double h) {
  const ddh_model *m = d->m;
  const int n = m->nx, nq = m->nq;
  double *x = d->x, *y1 = d->nw.y1, *f1 = d->nw.f1, *y2 = d->nw.y2, *f2 = d->nw.f2;
  double *base = d->nw.base, *q1 = d->sd.q1, *q2 = d->qmid;
  double gh = GAMMA * h;
  if (gh != d->nw.gh && ddh_nw_factor(d, gh)) {
    return 1;
  }
  /* predictor: along the derivative at the end of the last step (f2 holds it) */
  for (int i = 0; i < n; i++) {
    y1[i] = d->sd.fprev_ok ? x[i] + gh * d->sd.fp[i] : x[i];
  }
  int r = stage(d, d->t + gh, gh, x, y1, f1, q1);
  if (r) {
    return r;
  }
  for (int i = 0; i < n; i++) {
    f1[i] = (y1[i] - x[i]) / gh; /* stiffly accurate: the stage's own derivative */
    base[i] = x[i] + h * (1.0 - GAMMA) * f1[i];
    y2[i] = y1[i] + h * (1.0 - GAMMA) * f1[i];
  }
  r = stage(d, d->t + h, gh, base, y2, f2, q2);
  if (r) {
    return r;
  }
  for (int i = 0; i < n; i++) {
    d->sd.fp[i] = (y2[i] - base[i]) / gh; /* the derivative at the new state: the next
                                             predictor */
  }
  d->sd.fprev_ok = true;
  for (int i = 0; i < nq; i++) {
    d->xq[i] += h * ((1.0 - GAMMA) * q1[i] + GAMMA * q2[i]);
  }
  memcpy(d->xprev, x, (size_t)n * sizeof *x);
  memcpy(x, y2, (size_t)n * sizeof *x);
  d->tprev = d->t;
  d->t += h;
  d->acc.steps++;
  d->nw.jac_age++;
  return 0;
}

static ddh_status step_of(ddh_data *d, double h, ddh_error *err) {
  const ddh_model *m = d->m;
  if (m->nx == 0) { /* every node held by a tank: only the ledger moves (trapezoid) */
    if (ddh_nw_rhs(d, d->t, d->x, d->nw.f2, d->sd.q1) ||
        ddh_nw_rhs(d, d->t + h, d->x, d->nw.f2, d->qmid)) {
      return ddh_fail(err, DDH_ERR_SOLVER, "%s: evaluation failed at t = %.6g s", m->path, d->t);
    }
    for (int i = 0; i < m->nq; i++) {
      d->xq[i] += 0.5 * h * (d->sd.q1[i] + d->qmid[i]);
    }
    d->tprev = d->t;
    d->t += h;
    d->acc.steps++;
    return DDH_OK;
  }
  double done = 0.0;
  double hs = h;
  int halvings = 0;
  while (done < h * (1.0 - 1e-12)) {
    if (hs > h - done) {
      hs = h - done;
    }
    if (!d->nw.jac_ok || d->nw.jac_age > JAC_AGE_MAX) {
      if (ddh_nw_rhs(d, d->t, d->x, d->sd.fp, NULL) || ddh_nw_jacobian(d, d->t, d->x, d->sd.fp)) {
        return ddh_fail(err, DDH_ERR_SOLVER, "%s: the state left the fluid model at t = %.6g s",
                        m->path, d->t);
      }
      d->sd.fprev_ok = true;
      d->nw.jac_ok = true;
      d->nw.gh = NAN;
    }
    int r = try_step(d, hs);
    if (r == 0) {
      done += hs;
      continue;
    }
    d->acc.nonlin_fails++;
    if (d->nw.jac_age > 0) {
      d->nw.jac_ok = false; /* first renew the Jacobian at this step */
      continue;
    }
    if (++halvings > 12) {
      return ddh_fail(err, DDH_ERR_SOLVER,
                      "%s: the fixed-step integrator did not converge at t = %.6g s (step %g s "
                      "halved 12 times); lower solver.fixed_step",
                      m->path, d->t, h);
    }
    hs *= 0.5;
    d->acc.err_test_fails++;
  }
  return DDH_OK;
}

/* state at time ts within the last step, linear between its ends */
static ddh_status interp(ddh_data *d, double ts, double *out, ddh_error *err) {
  (void)err;
  const int n = d->m->nx;
  double span = d->t - d->tprev;
  double f = span > 0 ? (ts - d->tprev) / span : 1.0;
  for (int i = 0; i < n; i++) {
    out[i] = d->xprev[i] + f * (d->x[i] - d->xprev[i]);
  }
  return DDH_OK;
}

/* the step: solver.fixed_step (not given: 62.5 us), and with drives the largest at most
 * that long that divides the fastest one's sample (the others' samples end steps where
 * they fall); not given, a drive whose motor's sampled current loop runs within its
 * sample allows one step a sample */
#define DEFAULT_STEP 6.25e-5
static ddh_status reset(ddh_data *d, ddh_error *err) {
  (void)err;
  const ddh_model *m = d->m;
  bool given = !isnan(m->solver.fixed_step);
  d->sd.h = given ? m->solver.fixed_step : DEFAULT_STEP;
  for (int k = 0; k < m->ndrives; k++) {
    const ddh_drive *dr = &m->comp[m->drives[k]].u.drive;
    double hmax = given ? m->solver.fixed_step : (dr->step_max > 0.0 ? dr->step_max : DEFAULT_STEP);
    double h = dr->ts / ceil(dr->ts / hmax - 1e-9);
    d->sd.h = k == 0 || h < d->sd.h ? h : d->sd.h;
  }
  ddh_nw_forget(d);
  d->tprev = 0.0;
  return DDH_OK;
}

static ddh_status step(ddh_data *d, double tstop, bool at_break, ddh_error *err) {
  (void)at_break;
  /* the step that reaches a sample is sd.h itself, not sd.h give or take a rounding
   * (which would make the Newton matrix anew at every sample) */
  double rest = tstop - d->t;
  double h = fabs(rest - d->sd.h) <= 1e-9 * d->sd.h ? d->sd.h
             : rest < d->sd.h                          ? rest
                                                          : d->sd.h;
  ddh_status st = step_of(d, h, err);
  if (!st && fabs(d->t - tstop) < 1e-12 * (fabs(tstop) > 1 ? fabs(tstop) : 1)) {
    d->t = tstop; /* land exactly on sample, break and output times */
  }
  return st;
}

static ddh_status restart(ddh_data *d, ddh_error *err) {
  (void)err;
  ddh_nw_forget(d);
  return DDH_OK;
}

const ddh_integrator ddh_integrator_sdirk = {
    .method = DDH_METHOD_SDIRK,
    .reset = reset,
    .step = step,
    .interp = interp,
    .restart = restart,
};
