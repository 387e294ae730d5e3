/* esdirk.c - the variable-step one-step implicit integrator (solver.method: esdirk; the
 * default without a drive controller in the loop): ESDIRK4(3)6L[2]SA, the implicit
 * method of Kennedy & Carpenter's ARK4(3)6L[2]SA (Appl. Numer. Math. 44 (2003) 139-181).
 * Six stages, the first explicit and five implicit with the same diagonal gamma = 1/4;
 * stiffly accurate (the new state is the last stage), L-stable, order 4, with an
 * embedded order-3 solution for the local error estimate.
 *
 * Each implicit stage Y_i = x + h sum_j a_ij K_j + gamma h f(t + c_i h, Y_i) is solved by
 * a simplified Newton iteration on M = I - gamma h J (newton.c): J by forward
 * differences, kept over steps while the iterations converge; M inverted once a step.
 * The stage derivative is K_i = (Y_i - base_i)/(gamma h), consistent with the stage, so
 * the last one is the derivative at the new state and starts the next step (FSAL).
 * Error control: e = h sum (b_i - bhat_i) K_i in the weighted RMS norm of CVODE's
 * weights (rtol |x| + rtol x_nominal), a PI step-size controller (Gustafsson).
 * The energy ledger is integrated with the weights b_i from the ledger powers at the
 * stages, so it is 4th order and costs no evaluations of its own.
 * Output between steps: cubic Hermite interpolation on the step's end states and
 * derivatives (3rd order). Root functions (the end stops) are checked at every step; a
 * crossing shortens the step to end just past it.
 * Why a one-step method: the drive references have kinks at every scenario breakpoint,
 * where a multistep method restarts at order 1; this one only ends a step there. On
 * prototype2 it takes a quarter of CVODE's steps, at about the same cost per step
 * (docs/numerics.md). */
#include "sim/data.h"

#include <string.h>

#define NS 6
#define GAMMA 0.25
#define NEWTON_MAX 6
#define NEWTON_KAPPA 0.1 /* Newton error allowed, in units of the local tolerance */
#define RATE_DOWN 0.3    /* memory of the convergence-rate estimate */
#define JAC_AGE_MAX 30   /* steps before the Jacobian is renewed even if it converges */
#define TRIES_MAX 60     /* attempts at one step */
#define H_MIN_REL 1e-13  /* smallest step, relative to |t| + 1 s */

static const double C[NS] = {0.0, 0.5, 83.0 / 250.0, 31.0 / 50.0, 17.0 / 20.0, 1.0};
static const double A[NS][NS] = {
    {0, 0, 0, 0, 0, 0},
    {0.25, 0.25, 0, 0, 0, 0},
    {8611.0 / 62500.0, -1743.0 / 31250.0, 0.25, 0, 0, 0},
    {5012029.0 / 34652500.0, -654441.0 / 2922500.0, 174375.0 / 388108.0, 0.25, 0, 0},
    {15267082809.0 / 155376265600.0, -71443401.0 / 120774400.0, 730878875.0 / 902184768.0,
     2285395.0 / 8070912.0, 0.25, 0},
    {82889.0 / 524892.0, 0, 15625.0 / 83664.0, 69875.0 / 102672.0, -2260.0 / 8211.0, 0.25},
};
static const double B[NS] = {82889.0 / 524892.0, 0, 15625.0 / 83664.0, 69875.0 / 102672.0,
                             -2260.0 / 8211.0, 0.25};
static const double BHAT[NS] = {4586570599.0 / 29645900160.0, 0, 178811875.0 / 945068544.0,
                                814220225.0 / 1159782912.0, -3700637.0 / 11593932.0,
                                61727.0 / 225920.0};

void ddh_esdirk_tableau(const double **c, const double **a, const double **b,
                        const double **bhat, int *stages) {
  *c = C;
  *a = &A[0][0];
  *b = B;
  *bhat = BHAT;
  *stages = NS;
}

/* the error weights of the step from x: 1 / (rtol (|x_i| + nominal_i)) */
static void weights(ddh_data *d) {
  const int n = d->m->nx;
  for (int i = 0; i < n; i++) {
    d->es.ewt[i] = 1.0 / (d->rtol * (fabs(d->x[i]) + d->m->xnom[i]));
  }
}

/* weighted RMS norm of v in the step's weights (Newton corrections) */
static double wnorm(const ddh_data *d, const double *v) {
  const int n = d->m->nx;
  double s = 0.0;
  for (int i = 0; i < n; i++) {
    double r = v[i] * d->es.ewt[i];
    s += r * r;
  }
  return n > 0 ? sqrt(s / n) : 0.0;
}

/* weighted RMS norm of v, weights rtol (|x_i| or |y_i|, the larger) + rtol nominal_i */
static double wrms(const ddh_data *d, const double *v, const double *x, const double *y) {
  const int n = d->m->nx;
  double s = 0.0;
  for (int i = 0; i < n; i++) {
    double a = fabs(x[i]);
    if (y && fabs(y[i]) > a) {
      a = fabs(y[i]);
    }
    double r = v[i] / (d->rtol * (a + d->m->xnom[i]));
    s += r * r;
  }
  return n > 0 ? sqrt(s / n) : 0.0;
}

/* state at theta in [0, 1] of the step [x0, x1] with derivatives f0, f1: cubic Hermite */
static void hermite(int n, double h, double th, const double *x0, const double *f0,
                    const double *x1, const double *f1, double *out) {
  double u = 1.0 - th;
  double h00 = (1.0 + 2.0 * th) * u * u, h10 = th * u * u;
  double h01 = th * th * (3.0 - 2.0 * th), h11 = -th * th * u;
  for (int k = 0; k < n; k++) {
    out[k] = h00 * x0[k] + h10 * h * f0[k] + h01 * x1[k] + h11 * h * f1[k];
  }
}

/* f and the ledger powers at the current state: the first stage of the next step */
static int fsal_refresh(ddh_data *d) {
  if (ddh_nw_rhs(d, d->t, d->x, d->es.K, d->es.Q)) {
    return 1;
  }
  d->es.fsal = true;
  return 0;
}

/* Stage i: solve Y = base + gh f(t, Y) from the guess in Y; K_i and the ledger powers.
 * 0 converged, 1 no convergence, 2 a state outside the fluid model's domain. */
static int stage(ddh_data *d, int i, double t, double gh, const double *base, double *Y) {
  const int n = d->m->nx;
  double *Ki = d->es.K + (size_t)i * (size_t)n, *Qi = d->es.Q + (size_t)i * (size_t)d->m->nq;
  double prev = 0.0;
  for (int it = 0; it < NEWTON_MAX; it++) {
    if (ddh_nw_correct(d, t, gh, base, Y, d->nw.tmp, Qi)) {
      return 2;
    }
    double del = wnorm(d, d->nw.g);
    if (!isfinite(del)) {
      return 1;
    }
    if (it > 0) {
      double r = del / prev;
      d->es.rate = RATE_DOWN * d->es.rate > r ? RATE_DOWN * d->es.rate : r;
      if (r > 2.0) {
        return 1; /* diverging */
      }
    }
    if (del * (d->es.rate < 1.0 ? d->es.rate : 1.0) <= NEWTON_KAPPA) {
      for (int k = 0; k < n; k++) {
        Ki[k] = (Y[k] - base[k]) / gh;
      }
      return 0;
    }
    prev = del;
  }
  return 1;
}

/* one attempt at a step of size h from (d->t, d->x); the new state in es.y, its error
 * norm in *enrm. 0 done, 1 Newton failed, 2 outside the domain. */
static int attempt(ddh_data *d, double h, double *enrm) {
  const int n = d->m->nx;
  const double gh = GAMMA * h;
  const double *x = d->x;
  double *base = d->nw.base, *Y = d->es.y;
  for (int i = 1; i < NS; i++) {
    /* base = x + h sum_j a_ij K_j, as updates along contiguous rows of K */
    memcpy(base, x, (size_t)n * sizeof *base);
    for (int j = 0; j < i; j++) {
      const double cj = h * A[i][j], *Kj = d->es.K + (size_t)j * (size_t)n;
      if (cj != 0.0) {
        for (int k = 0; k < n; k++) {
          base[k] += cj * Kj[k];
        }
      }
    }
    if (d->es.prev) {
      /* predictor: the last step's interpolant, extrapolated to this stage's time */
      double hp = d->t - d->tprev;
      hermite(n, hp, 1.0 + C[i] * h / hp, d->xprev, d->es.f0, d->x, d->es.K, Y);
    } else {
      /* without a previous step: this stage's derivative like the last one's */
      const double *Kp = d->es.K + (size_t)(i - 1) * (size_t)n;
      for (int k = 0; k < n; k++) {
        Y[k] = base[k] + gh * Kp[k];
      }
    }
    int r = stage(d, i, d->t + C[i] * h, gh, base, Y);
    if (r) {
      return r;
    }
  }
  double *e = d->nw.y1;
  memset(e, 0, (size_t)n * sizeof *e);
  for (int j = 0; j < NS; j++) {
    const double cj = h * (B[j] - BHAT[j]), *Kj = d->es.K + (size_t)j * (size_t)n;
    if (cj != 0.0) {
      for (int k = 0; k < n; k++) {
        e[k] += cj * Kj[k];
      }
    }
  }
  *enrm = wrms(d, e, x, Y);
  return isfinite(*enrm) ? 0 : 1;
}

static void roots_at(const ddh_data *d, const double *x, double *g) {
  const ddh_model *m = d->m;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (c->type->roots) {
      c->type->roots(m, c, x, g + c->r);
    }
  }
}

static bool crossed(double a, double b) { return (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0); }

/* earliest root crossing inside the attempted step [t, t + h] (new state in es.y, its
 * derivative in K_5), as a fraction of h; 2 if none. Illinois on the Hermite interpolant. */
static double first_crossing(ddh_data *d, double h) {
  const ddh_model *m = d->m;
  const int n = m->nx, nr = m->nr;
  double *g0 = d->es.g0, *g1 = d->es.g1, *ga = d->es.ga, *xs = d->nw.f1;
  const double *f1 = d->es.K + (size_t)(NS - 1) * (size_t)n;
  roots_at(d, d->es.y, g1);
  double best = 2.0;
  for (int r = 0; r < nr; r++) {
    if (!crossed(g0[r], g1[r])) {
      continue;
    }
    double a = 0.0, b = 1.0, fa = g0[r], fb = g1[r];
    int side = 0;
    for (int it = 0; it < 60 && b - a > 1e-12; it++) {
      double c = (a * fb - b * fa) / (fb - fa);
      if (!(c > a && c < b)) {
        c = 0.5 * (a + b);
      }
      hermite(n, h, c, d->x, d->es.K, d->es.y, f1, xs);
      roots_at(d, xs, ga);
      double fc = ga[r];
      if (crossed(fa, fc)) {
        b = c;
        fb = fc;
        if (side == -1) {
          fa *= 0.5;
        }
        side = -1;
      } else {
        a = c;
        fa = fc;
        if (side == 1) {
          fb *= 0.5;
        }
        side = 1;
      }
    }
    best = b < best ? b : best;
  }
  return best;
}

static void accept(ddh_data *d, double h) {
  const ddh_model *m = d->m;
  const int n = m->nx, nq = m->nq;
  for (int i = 0; i < nq; i++) {
    double s = 0.0;
    for (int j = 0; j < NS; j++) {
      s += B[j] * d->es.Q[j * nq + i];
    }
    d->xq[i] += h * s;
  }
  memcpy(d->xprev, d->x, (size_t)n * sizeof *d->x);
  memcpy(d->es.f0, d->es.K, (size_t)n * sizeof *d->x);
  memcpy(d->x, d->es.y, (size_t)n * sizeof *d->x);
  memcpy(d->es.K, d->es.K + (size_t)(NS - 1) * (size_t)n, (size_t)n * sizeof *d->x);
  memcpy(d->es.Q, d->es.Q + (size_t)(NS - 1) * (size_t)nq, (size_t)nq * sizeof *d->xq);
  if (m->nr > 0) {
    roots_at(d, d->x, d->es.g0);
  }
  d->tprev = d->t;
  d->t += h;
  d->es.prev = true;
  d->acc.steps++;
  d->nw.jac_age++;
}

/* the first step: 1 % of the time the state takes to change by its own size */
static double first_step(const ddh_data *d) {
  double d0 = wrms(d, d->x, d->x, NULL), d1 = wrms(d, d->es.K, d->x, NULL);
  double h = d0 > 1e-5 && d1 > 1e-5 ? 0.01 * d0 / d1 : 1e-6;
  return h < 1e-3 ? h : 1e-3;
}

static ddh_status step_to(ddh_data *d, double tstop, ddh_error *err) {
  const ddh_model *m = d->m;
  double span = tstop - d->t;
  if (!(span > 0.0)) {
    return DDH_OK;
  }
  if (!d->es.fsal) {
    if (fsal_refresh(d)) {
      return ddh_fail(err, DDH_ERR_SOLVER, "%s: the state left the fluid model at t = %.6g s",
                      m->path, d->t);
    }
    if (m->nr > 0) {
      roots_at(d, d->x, d->es.g0);
    }
  }
  weights(d);
  double h = d->es.h > 0.0 ? d->es.h : first_step(d); /* the step the error asks for */
  double hcut = INFINITY;                              /* end just past a root crossing */
  const double hmin = H_MIN_REL * (fabs(d->t) + 1.0);
  bool failed = false;
  for (int tries = 0; tries < TRIES_MAX; tries++) {
    if (d->max_step > 0.0 && h > d->max_step) {
      h = d->max_step;
    }
    /* end on tstop; rather two near-equal steps than one long and one sliver */
    double hs = h < hcut ? h : hcut;
    if (hs >= span * (1.0 - 1e-9)) {
      hs = span;
    } else if (hs > 0.5 * span && hcut == INFINITY) {
      hs = 0.5 * span;
    }
    if (hs < hmin && hs < span) {
      break;
    }
    if (!d->nw.jac_ok || d->nw.jac_age > JAC_AGE_MAX) {
      if (ddh_nw_rhs(d, d->t, d->x, d->nw.f2, NULL) ||
          ddh_nw_jacobian(d, d->t, d->x, d->nw.f2)) {
        return ddh_fail(err, DDH_ERR_SOLVER, "%s: the state left the fluid model at t = %.6g s",
                        m->path, d->t);
      }
      d->nw.jac_ok = true;
      d->nw.gh = NAN;
      d->es.rate = 1.0;
    }
    double enrm = 0.0;
    /* M^-1 for this step's gamma h: kept over steps of a different size it costs more
     * Newton iterations (and RHS evaluations) than its renewal */
    int r = (GAMMA * hs != d->nw.gh && ddh_nw_factor(d, GAMMA * hs)) ? 1 : attempt(d, hs, &enrm);
    if (r) {
      d->acc.nonlin_fails++;
      if (d->nw.jac_age > 0) {
        d->nw.jac_ok = false; /* first a fresh Jacobian at the same step */
      } else {
        h = 0.25 * hs;
      }
      failed = true;
      continue;
    }
    if (enrm > 1.0) {
      d->acc.err_test_fails++;
      double fac = 0.9 * pow(enrm, -0.25);
      h = hs * (fac > 0.2 ? (fac < 0.9 ? fac : 0.9) : 0.2);
      failed = true;
      continue;
    }
    if (m->nr > 0 && hcut == INFINITY) {
      double th = first_crossing(d, hs);
      if (th < 1.0 - 1e-9) {
        hcut = hs * th * (1.0 + 1e-9) + hmin; /* redo the step to end just past it */
        continue;
      }
    }
    if (hcut < INFINITY) {
      d->acc.events++;
    }
    /* PI step-size controller on the order-3 estimate */
    double e = enrm > 1e-10 ? enrm : 1e-10;
    double fac = 0.9 * pow(e, -0.7 / 4.0) * pow(d->es.eprev, 0.4 / 4.0);
    fac = fac < 5.0 ? (fac > 0.2 ? fac : 0.2) : 5.0;
    if (failed && fac > 1.0) {
      fac = 1.0;
    }
    d->es.eprev = e > 1e-4 ? e : 1e-4;
    accept(d, hs);
    if (fabs(d->t - tstop) < 1e-12 * (fabs(tstop) > 1 ? fabs(tstop) : 1)) {
      d->t = tstop;
    }
    /* a step cut short by tstop or a crossing, with error to spare, does not shrink the
     * next one */
    d->es.h = hs * fac;
    if (hs < h && fac >= 1.0 && d->es.h < h) {
      d->es.h = h;
    }
    return DDH_OK;
  }
  return ddh_fail(err, DDH_ERR_SOLVER,
                  "%s: the integrator could not take a step at t = %.6g s (step %.3g s after "
                  "%d attempts); try a larger rtol or solver.method: bdf",
                  m->path, d->t, h, TRIES_MAX);
}

static ddh_status interp(ddh_data *d, double ts, double *out, ddh_error *err) {
  (void)err;
  const int n = d->m->nx;
  double h = d->t - d->tprev;
  double th = h > 0 ? (ts - d->tprev) / h : 1.0;
  hermite(n, h, th, d->xprev, d->es.f0, d->x, d->es.K, out);
  return DDH_OK;
}

static ddh_status reset(ddh_data *d, ddh_error *err) {
  (void)err;
  ddh_nw_forget(d);
  d->es.fsal = false;
  d->es.prev = false;
  d->es.h = 0.0;
  d->es.eprev = 1e-4;
  d->tprev = 0.0;
  return DDH_OK;
}

static ddh_status step(ddh_data *d, double tstop, bool at_break, ddh_error *err) {
  ddh_status st = step_to(d, tstop, err);
  if (!st && at_break && d->t >= tstop) {
    d->es.fsal = false; /* the inputs may jump here: f from the right */
  }
  return st;
}

/* a new torque reference, or the caller's: the derivative at (t, x) is made anew */
static void inputs_changed(ddh_data *d) { d->es.fsal = false; }

static ddh_status restart(ddh_data *d, ddh_error *err) {
  (void)err;
  ddh_nw_forget(d);
  d->es.fsal = false;
  d->es.prev = false;
  return DDH_OK;
}

const ddh_integrator ddh_integrator_esdirk = {
    .method = DDH_METHOD_ESDIRK,
    .reset = reset,
    .step = step,
    .interp = interp,
    .inputs_changed = inputs_changed,
    .restart = restart,
};
