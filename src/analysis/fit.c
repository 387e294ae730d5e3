/* fit.c - calibration of loss parameters against measured data: nonlinear least squares by
 * GSL's trust-region multifit_nlinear (Levenberg-Marquardt step, finite-difference
 * Jacobian). Each evaluation compiles the model with the trial values (scaled by their
 * initial values, clamped into their valid ranges) and runs its scenario; the residuals
 * are the model outputs, interpolated at the measured times, less the measurements, each
 * channel divided by its scale. 95 % intervals: 1.96 sqrt(diag(cov) chi^2/(n - p)).
 * Measured samples outside the scenario (before 0 s, after its end) are left out and
 * counted, never compared with a held value; a parameter that ends at the edge of its
 * range, or on which the targets do not depend, gets no interval (NaN) and says why. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <stdlib.h>
#include <string.h>

typedef struct fitctx {
  ddh_spec *spec;
  const ddh_model *base;
  const char *const *params;
  int np;
  const ddh_fit_target *tg;
  int nt;
  double scale[DDH_FIT_MAX], lo[DDH_FIT_MAX], hi[DDH_FIT_MAX];
  double sigma[16];
  int col[16];
  double every;
  /* the samples of one run */
  int ns, cap;
  double *st, *sy; /* [ns], [ns * nt] */
  long sims;
  char error[1024];
  ddh_fit_progress_fn progress;
  void *user;
} fitctx;

static int on_sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  fitctx *c = user;
  if (c->ns == c->cap) {
    return 1; /* sized before the run; more samples than expected */
  }
  c->st[c->ns] = t;
  for (int k = 0; k < c->nt; k++) {
    c->sy[c->ns * c->nt + k] = y[c->col[k]];
  }
  c->ns++;
  return 0;
}

static double interp(const fitctx *c, int k, double t) {
  if (c->ns == 0) {
    return NAN;
  }
  if (t <= c->st[0]) {
    return c->sy[k];
  }
  int i = (int)((t - c->st[0]) / c->every);
  i = i < 0 ? 0 : (i > c->ns - 2 ? c->ns - 2 : i);
  while (i > 0 && c->st[i] > t) {
    i--;
  }
  while (i < c->ns - 2 && c->st[i + 1] < t) {
    i++;
  }
  if (c->ns < 2) {
    return c->sy[k];
  }
  double f = (t - c->st[i]) / (c->st[i + 1] - c->st[i]);
  f = f < 0 ? 0 : (f > 1 ? 1 : f);
  return c->sy[i * c->nt + k] + f * (c->sy[(i + 1) * c->nt + k] - c->sy[i * c->nt + k]);
}

static double value_of(const fitctx *c, int i, double x) {
  double v = c->scale[i] != 0 ? x * c->scale[i] : x;
  return v < c->lo[i] ? c->lo[i] : (v > c->hi[i] ? c->hi[i] : v);
}

/* residuals at the trial point x */
static int residuals(const gsl_vector *x, void *user, gsl_vector *f) {
  fitctx *c = user;
  ddh_error err = {0};
  ddh_status st = DDH_OK;
  for (int i = 0; i < c->np && !st; i++) {
    char set[256];
    snprintf(set, sizeof set, "%s=%.17g", c->params[i], value_of(c, i, gsl_vector_get(x, (size_t)i)));
    st = ddh_spec_set(c->spec, set, &err);
  }
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  if (!st) {
    st = ddh_model_compile(c->spec, &m, &err);
  }
  if (!st) {
    st = ddh_data_create(m, &d, &err);
  }
  c->ns = 0;
  if (!st) {
    ddh_run_opts o = {.every = c->every};
    st = ddh_simulate(m, d, &o, on_sample, c, &err);
  }
  c->sims++;
  ddh_data_free(d);
  ddh_model_free(m);
  if (st) {
    snprintf(c->error, sizeof c->error, "%s", err.msg);
    return GSL_EDOM;
  }
  size_t r = 0;
  for (int k = 0; k < c->nt; k++) {
    for (int j = 0; j < c->tg[k].n; j++) {
      double e = (interp(c, k, c->tg[k].t[j]) - c->tg[k].y[j]) / c->sigma[k];
      gsl_vector_set(f, r++, isfinite(e) ? e : 1e6);
    }
  }
  return GSL_SUCCESS;
}

static double rms(const gsl_vector *f) {
  return gsl_blas_dnrm2(f) / sqrt((double)f->size);
}

static void on_iteration(const size_t iter, void *user, const gsl_multifit_nlinear_workspace *w) {
  fitctx *c = user;
  if (c->progress) {
    c->progress(c->user, (int)iter, rms(gsl_multifit_nlinear_residual(w)), c->sims);
  }
}

ddh_status ddh_fit(const char *path, const char *const *sets, int nsets,
                   const char *const *params, int np, const ddh_fit_target *tg, int nt,
                   ddh_fit_progress_fn progress, void *user, ddh_fit_result *out,
                   ddh_error *err) {
  memset(out, 0, sizeof *out);
  if (np < 1 || np > DDH_FIT_MAX || nt < 1 || nt > 16) {
    return ddh_fail(err, DDH_ERR_ARG, "fit: 1..%d parameters and 1..16 targets", DDH_FIT_MAX);
  }
  gsl_set_error_handler_off();
  for (int i = 0; i < np; i++) {
    for (int j = 0; j < i; j++) {
      if (strcmp(params[i], params[j]) == 0) {
        return ddh_fail(err, DDH_ERR_ARG, "fit: %s is given twice", params[i]);
      }
    }
  }
  fitctx c;
  memset(&c, 0, sizeof c);
  c.params = params;
  c.np = np;
  c.tg = tg;
  c.nt = nt;
  c.progress = progress;
  c.user = user;
  ddh_model *base = NULL;
  ddh_status st = ddh_spec_load(path, &c.spec, err);
  for (int i = 0; !st && i < nsets; i++) {
    st = ddh_spec_set(c.spec, sets[i], err);
  }
  if (!st) {
    st = ddh_model_compile(c.spec, &base, err);
  }
  size_t n = 0;
  double dtmin = INFINITY;
  for (int i = 0; !st && i < np; i++) {
    const void *rec;
    const ddh_param *p = ddh_param_find(base, params[i], &rec);
    if (!p) {
      st = ddh_fail(err, DDH_ERR_KEY, "fit: the model has no parameter \"%s\"", params[i]);
      break;
    }
    double v = *(const double *)((const char *)rec + p->off);
    if (isnan(v)) {
      st = ddh_fail(err, DDH_ERR_KEY, "fit: \"%s\" has no value to start from; give it with --set",
                    params[i]);
      break;
    }
    out->initial[i] = v;
    c.scale[i] = v != 0 ? v : 0.0;
    double span = p->hi - p->lo;
    c.lo[i] = p->lo + ((p->flags & PF_LOX) ? 1e-9 * span : 0.0);
    c.hi[i] = p->hi - ((p->flags & PF_HIX) ? 1e-9 * span : 0.0);
  }
  /* the targets within the scenario: the samples from 0 s to its end */
  ddh_fit_target in[16];
  for (int k = 0; !st && k < nt; k++) {
    in[k] = tg[k];
    double t_end = base->scen.duration * (1 + 1e-9) + 1e-12;
    int a = 0, b = tg[k].n;
    while (a < b && !(tg[k].t[a] >= -1e-12)) {
      a++;
    }
    while (b > a && !(tg[k].t[b - 1] <= t_end)) {
      b--;
    }
    in[k].t = tg[k].t + a;
    in[k].y = tg[k].y + a;
    in[k].n = b - a;
    out->samples_outside += tg[k].n - in[k].n;
    out->samples_used += in[k].n;
    if (in[k].n < 2 && tg[k].n >= 2) {
      st = ddh_fail(err, DDH_ERR_ARG,
                    "fit: target %s has %d of its %d samples within the scenario (0 .. %g s); "
                    "set scenario.duration to the data's length",
                    tg[k].output, in[k].n, tg[k].n, base->scen.duration);
    }
  }
  out->t_end = st ? NAN : base->scen.duration;
  tg = in;
  c.tg = in; /* the residuals compare these */
  for (int k = 0; !st && k < nt; k++) {
    c.col[k] = ddh_output_index(base, tg[k].output);
    if (c.col[k] < 0) {
      st = ddh_fail(err, DDH_ERR_KEY, "fit: the model has no output \"%s\"", tg[k].output);
      break;
    }
    if (tg[k].n < 2) {
      st = ddh_fail(err, DDH_ERR_ARG, "fit: target %s has fewer than two samples", tg[k].output);
      break;
    }
    double mean = 0, var = 0;
    for (int j = 0; j < tg[k].n; j++) {
      mean += tg[k].y[j] / tg[k].n;
      if (j > 0 && tg[k].t[j] - tg[k].t[j - 1] < dtmin) {
        dtmin = tg[k].t[j] - tg[k].t[j - 1];
      }
    }
    for (int j = 0; j < tg[k].n; j++) {
      var += (tg[k].y[j] - mean) * (tg[k].y[j] - mean) / tg[k].n;
    }
    c.sigma[k] = tg[k].sigma > 0 ? tg[k].sigma : sqrt(var);
    if (!(c.sigma[k] > 0) || !(dtmin > 0)) {
      st = ddh_fail(err, DDH_ERR_ARG, "fit: target %s is constant or its times do not increase",
                    tg[k].output);
      break;
    }
    n += (size_t)tg[k].n;
  }
  if (!st && (n <= (size_t)np)) {
    st = ddh_fail(err, DDH_ERR_ARG, "fit: %zu residuals for %d parameters", n, np);
  }
  if (!st) {
    c.every = dtmin;
    c.cap = (int)(base->scen.duration / c.every) + 8;
    c.st = malloc((size_t)c.cap * sizeof(double));
    c.sy = malloc((size_t)c.cap * (size_t)nt * sizeof(double));
    if (!c.st || !c.sy) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  gsl_multifit_nlinear_workspace *w = NULL;
  gsl_vector *x = NULL;
  gsl_matrix *cov = NULL;
  if (!st) {
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    fp.h_df = 1e-4; /* relative step of the difference Jacobian: above the solver's noise */
    w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp, n, (size_t)np);
    x = gsl_vector_alloc((size_t)np);
    cov = gsl_matrix_alloc((size_t)np, (size_t)np);
    if (!w || !x || !cov) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  if (!st) {
    for (int i = 0; i < np; i++) {
      gsl_vector_set(x, (size_t)i, c.scale[i] != 0 ? 1.0 : 0.0);
    }
    gsl_multifit_nlinear_fdf fdf = {.f = residuals, .df = NULL, .fvv = NULL, .n = n,
                                    .p = (size_t)np, .params = &c};
    int gs = gsl_multifit_nlinear_init(x, &fdf, w);
    if (gs) {
      st = ddh_fail(err, DDH_ERR_SOLVER, "fit: the model does not run at its start: %s", c.error);
    } else {
      out->rms_before = rms(gsl_multifit_nlinear_residual(w));
      int info = 0;
      gs = gsl_multifit_nlinear_driver(50, 1e-8, 1e-8, 1e-8, on_iteration, &c, &info, w);
      out->iterations = (int)gsl_multifit_nlinear_niter(w);
      out->converged = gs == GSL_SUCCESS;
      snprintf(out->message, sizeof out->message, "%s",
               gs == GSL_SUCCESS ? (info == 1 ? "converged (small step)" : "converged (small gradient)")
                                 : gsl_strerror(gs));
      if (gs == GSL_EDOM) {
        st = ddh_fail(err, DDH_ERR_SOLVER, "fit: a trial point failed: %s", c.error);
      }
    }
  }
  if (!st) {
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    const gsl_vector *xs = gsl_multifit_nlinear_position(w);
    out->rms_after = rms(f);
    double chi2 = gsl_blas_dnrm2(f);
    chi2 *= chi2;
    gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
    double s2 = chi2 / (double)(n - (size_t)np);
    out->np = np;
    /* each parameter's column of the Jacobian: a zero one means no effect */
    const gsl_matrix *J = gsl_multifit_nlinear_jac(w);
    double colmax = 0, colnorm[DDH_FIT_MAX];
    for (int i = 0; i < np; i++) {
      gsl_vector_const_view col = gsl_matrix_const_column(J, (size_t)i);
      colnorm[i] = gsl_blas_dnrm2(&col.vector);
      colmax = colnorm[i] > colmax ? colnorm[i] : colmax;
    }
    for (int i = 0; i < np; i++) {
      double xi = gsl_vector_get(xs, (size_t)i);
      out->value[i] = value_of(&c, i, xi);
      double sd = sqrt(gsl_matrix_get(cov, (size_t)i, (size_t)i) * s2);
      out->ci95[i] = 1.96 * sd * (c.scale[i] != 0 ? fabs(c.scale[i]) : 1.0);
      double raw = c.scale[i] != 0 ? xi * c.scale[i] : xi;
      if (raw <= c.lo[i] || raw >= c.hi[i]) {
        out->quality[i] = DDH_FIT_AT_BOUND; /* clamped there: its column is zero too */
      } else if (!(colnorm[i] > 1e-9 * colmax) || !(colnorm[i] > 0)) {
        out->quality[i] = DDH_FIT_NO_EFFECT;
      }
      if (out->quality[i] != DDH_FIT_DETERMINED || !(out->ci95[i] > 0)) {
        out->ci95[i] = NAN;
        out->quality[i] = out->quality[i] ? out->quality[i] : DDH_FIT_NO_EFFECT;
      }
    }
  }
  out->simulations = c.sims;
  gsl_multifit_nlinear_free(w);
  gsl_vector_free(x);
  gsl_matrix_free(cov);
  free(c.st);
  free(c.sy);
  ddh_model_free(base);
  ddh_spec_free(c.spec);
  return st;
}
