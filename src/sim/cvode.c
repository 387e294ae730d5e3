/* cvode.c - the variable-order multistep integrator (solver.method: bdf): SUNDIALS CVODE,
 * BDF with a dense direct linear solver and difference-quotient Jacobian, BDF
 * stability-limit detection, vector absolute tolerances from the nominal magnitude of each
 * state, re-initialization at every breakpoint (the reference has a kink there), root
 * functions for the end stops. The energy ledger is integrated alongside with Simpson's
 * rule over every accepted internal step, the midpoint state taken from CVODE's
 * interpolating polynomial: 4th order like the states, at a fraction of the cost of CVODES
 * quadratures (which predict and correct every ledger item at every step). Its workspace
 * (context, vectors, matrix, solver) is made only for a run that uses it. */
#include "sim/data.h"

#include <string.h>

static int f_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud) {
  ddh_data *d = ud;
  d->w.qd = d->qds;
  double *dy = N_VGetArrayPointer(ydot);
  dy[0] = 0.0; /* the inert state of a model without states */
  return ddh_rhs_eval(d->m, &d->w, t, N_VGetArrayPointer(y), dy);
}

static int f_roots(sunrealtype t, N_Vector y, sunrealtype *g, void *ud) {
  (void)t;
  ddh_data *d = ud;
  const ddh_model *m = d->m;
  const double *x = N_VGetArrayPointer(y);
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (c->type->roots) {
      c->type->roots(m, c, x, g + c->r);
    }
  }
  return 0;
}

static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *ud) {
  ddh_data *d = ud;
  snprintf(d->cverr, sizeof d->cverr, "%s %s (%d): %s", module, function, code, msg);
}

static void destroy(ddh_data *d) {
  if (d->cv) {
    CVodeFree(&d->cv);
  }
  if (d->LS) {
    SUNLinSolFree(d->LS);
  }
  if (d->A) {
    SUNMatDestroy(d->A);
  }
  if (d->y) {
    N_VDestroy(d->y);
  }
  if (d->atol) {
    N_VDestroy(d->atol);
  }
  if (d->ytmp) {
    N_VDestroy(d->ytmp);
  }
  if (d->ctx) {
    SUNContext_Free(&d->ctx);
  }
}

static ddh_status create(ddh_data *d, ddh_error *err) {
  const ddh_model *m = d->m;
  const sunindextype nx = (sunindextype)(m->nx > 0 ? m->nx : 1);
  if (SUNContext_Create(NULL, &d->ctx)) {
    return ddh_fail(err, DDH_ERR_NOMEM, "cannot create the SUNDIALS context");
  }
  d->y = N_VMake_Serial(nx, d->x, d->ctx);
  d->atol = N_VNew_Serial(nx, d->ctx);
  d->ytmp = N_VMake_Serial(nx, d->xs, d->ctx);
  d->A = d->y ? SUNDenseMatrix(nx, nx, d->ctx) : NULL;
  d->LS = d->A ? SUNLinSol_Dense(d->y, d->A, d->ctx) : NULL;
  d->cv = CVodeCreate(CV_BDF, d->ctx);
  if (!d->y || !d->atol || !d->ytmp || !d->A || !d->LS || !d->cv) {
    return ddh_fail(err, DDH_ERR_NOMEM, "cannot allocate the integrator");
  }
  if (CVodeInit(d->cv, f_rhs, 0.0, d->y) || CVodeSetUserData(d->cv, d) ||
      CVodeSetErrHandlerFn(d->cv, err_handler, d) || CVodeSetLinearSolver(d->cv, d->LS, d->A) ||
      CVodeSetMaxNumSteps(d->cv, 500000) ||
      CVodeSetMaxHnilWarns(d->cv, -1) ||
      /* BDF orders 3-5 are not stable near the imaginary axis; the load on its oil column is
       * a lightly damped mode, so let CVODE detect that and lower the order (it otherwise
       * sustains a spurious ripple at the tolerance level and spends steps tracking it) */
      CVodeSetStabLimDet(d->cv, SUNTRUE) ||
      (m->nr > 0 && CVodeRootInit(d->cv, m->nr, f_roots))) {
    return ddh_fail(err, DDH_ERR_SOLVER, "cannot set up CVODE: %s", d->cverr);
  }
  return DDH_OK;
}

/* CVODE's counters since its last (re-)initialization, added into s */
static void counters(const ddh_data *d, ddh_solver_stats *s) {
  long v;
  if (CVodeGetNumSteps(d->cv, &v) == CV_SUCCESS) {
    s->steps += v;
  }
  if (CVodeGetNumRhsEvals(d->cv, &v) == CV_SUCCESS) {
    s->rhs_evals += v;
  }
  if (CVodeGetNumJacEvals(d->cv, &v) == CV_SUCCESS) {
    s->jac_evals += v;
  }
  if (CVodeGetNumLinRhsEvals(d->cv, &v) == CV_SUCCESS) {
    s->lin_rhs_evals += v;
  }
  if (CVodeGetNumErrTestFails(d->cv, &v) == CV_SUCCESS) {
    s->err_test_fails += v;
  }
  if (CVodeGetNumNonlinSolvConvFails(d->cv, &v) == CV_SUCCESS) {
    s->nonlin_fails += v;
  }
}

static ddh_status reset(ddh_data *d, ddh_error *err) {
  const ddh_model *m = d->m;
  double *at = N_VGetArrayPointer(d->atol);
  at[0] = 1.0; /* the inert state, if there are none */
  for (int i = 0; i < m->nx; i++) {
    at[i] = d->rtol * m->xnom[i];
  }
  d->cverr[0] = 0;
  d->cv_reinit = false;
  /* ledger powers at t = 0 start the first Simpson panel */
  d->w.qd = d->qprev;
  int r0 = ddh_rhs_eval(m, &d->w, 0.0, d->x, d->dx);
  d->w.qd = d->qds;
  if (r0) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s: the initial state is outside the fluid model", m->path);
  }
  if (CVodeReInit(d->cv, 0.0, d->y) || CVodeSVtolerances(d->cv, d->rtol, d->atol) ||
      CVodeSetMaxStep(d->cv, d->max_step) || CVodeSetStopTime(d->cv, d->t_end)) {
    return ddh_fail(err, DDH_ERR_SOLVER, "cannot initialize CVODE: %s", d->cverr);
  }
  return DDH_OK;
}

/* Simpson's rule for the ledger over the step just taken: [t0, t1], x(t1) in d->x */
static ddh_status ledger_step(ddh_data *d, double t0, double t1, ddh_error *err) {
  const ddh_model *m = d->m;
  if (m->nq == 0) {
    return DDH_OK;
  }
  double tm = 0.5 * (t0 + t1);
  if (CVodeGetDky(d->cv, tm, 0, d->ytmp) != CV_SUCCESS) {
    return ddh_fail(err, DDH_ERR_SOLVER, "interpolation failed at t = %g s: %s", tm, d->cverr);
  }
  d->w.qd = d->qmid;
  int r = ddh_rhs_eval(m, &d->w, tm, d->xs, d->dx);
  double *q1 = d->qds;
  d->w.qd = q1;
  r = r ? r : ddh_rhs_eval(m, &d->w, t1, d->x, d->dx);
  if (r) {
    return ddh_fail(err, DDH_ERR_SOLVER, "ledger evaluation failed at t = %g s", t1);
  }
  double h6 = (t1 - t0) / 6.0;
  for (int i = 0; i < m->nq; i++) {
    d->xq[i] += h6 * (d->qprev[i] + 4.0 * d->qmid[i] + q1[i]);
    d->qprev[i] = q1[i];
  }
  return DDH_OK;
}

static ddh_status step(ddh_data *d, double tstop, bool at_break, ddh_error *err) {
  const ddh_model *m = d->m;
  if (d->cv_reinit) {
    /* the last step ended on a kink of the reference: restart the multistep method there
     * (after the outputs within that step were interpolated; the restart zeroes CVODE's
     * counters, acc keeps the counts so far) */
    d->cv_reinit = false;
    counters(d, &d->acc);
    d->acc.reinits++;
    if (CVodeReInit(d->cv, d->t, d->y)) {
      return ddh_fail(err, DDH_ERR_SOLVER, "re-initialization failed at t = %g s: %s", d->t,
                      d->cverr);
    }
  }
  CVodeSetStopTime(d->cv, tstop);
  double tret = d->t;
  int flag = CVode(d->cv, tstop, d->y, &tret, CV_ONE_STEP);
  if (flag < 0) {
    return ddh_fail(err, DDH_ERR_SOLVER, "%s: integration failed at t = %.6g s: %s", m->path,
                    d->t, d->cverr[0] ? d->cverr : "CVODE error");
  }
  if (tret > d->t) {
    ddh_status st = ledger_step(d, d->t, tret, err);
    if (st) {
      return st;
    }
  }
  d->t = tret;
  if (flag == CV_ROOT_RETURN) {
    d->acc.events++;
  }
  d->cv_reinit = flag == CV_TSTOP_RETURN && at_break && tret >= tstop;
  return DDH_OK;
}

/* within the last step: CVODE's interpolating polynomial */
static ddh_status interp(ddh_data *d, double ts, double *out, ddh_error *err) {
  if (CVodeGetDky(d->cv, ts, 0, d->ytmp) != CV_SUCCESS) {
    return ddh_fail(err, DDH_ERR_SOLVER, "interpolation failed at t = %g s: %s", ts, d->cverr);
  }
  if (out != d->xs) {
    memcpy(out, d->xs, (size_t)d->m->nx * sizeof *out);
  }
  return DDH_OK;
}

/* the multistep history is not part of a snapshot: restart at the restored time (the
 * restart zeroes CVODE's counters; acc holds the counts up to the saved time) */
static ddh_status restart(ddh_data *d, ddh_error *err) {
  d->cv_reinit = false;
  if (CVodeReInit(d->cv, d->t, d->y) || CVodeSetStopTime(d->cv, d->t_end)) {
    return ddh_fail(err, DDH_ERR_SOLVER, "cannot restart CVODE at t = %g s: %s", d->t,
                    d->cverr);
  }
  return DDH_OK;
}

const ddh_integrator ddh_integrator_cvode = {
    .method = DDH_METHOD_BDF,
    .create = create,
    .destroy = destroy,
    .reset = reset,
    .step = step,
    .interp = interp,
    .restart = restart,
    .stats = counters,
};
