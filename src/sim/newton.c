/* newton.c - what the two one-step implicit integrators (sdirk.c, esdirk.c) share: the
 * right-hand side with its counter, a forward-difference Jacobian, and the inverse of
 * the Newton matrix M = I - gh J with its product. The matrices are small and dense
 * (prototype2: 10 x 10). */
#include "sim/data.h"

#include <string.h>

int ddh_nw_rhs(ddh_data *d, double t, const double *x, double *f, double *q) {
  d->w.qd = q ? q : d->qds;
  int r = ddh_rhs_eval(d->m, &d->w, t, x, f);
  d->w.qd = d->qds;
  d->acc.rhs_evals++;
  return r;
}

/* One simplified-Newton correction of the stage equation Y = base + gh f(t, Y): f (and
 * the ledger powers q, if not NULL) at Y, then Y += M^-1 (base + gh f - Y). The
 * correction stays in sd_g for the caller's convergence test. 1 if Y is outside the
 * fluid model's domain. */
int ddh_nw_correct(ddh_data *d, double t, double gh, const double *base, double *Y, double *f,
                   double *q) {
  const int n = d->m->nx;
  double *g = d->sd_g;
  if (ddh_nw_rhs(d, t, Y, f, q)) {
    return 1;
  }
  for (int k = 0; k < n; k++) {
    g[k] = base[k] + gh * f[k] - Y[k];
  }
  ddh_nw_solve(d, g);
  for (int k = 0; k < n; k++) {
    Y[k] += g[k];
  }
  return 0;
}

/* J = df/dx at (t, x) by forward differences, f0 = f(t, x); each column's increment is
 * 1.5e-8 of the larger of |x_j| and its nominal magnitude. Uses sd_tmp and sd_g. */
int ddh_nw_jacobian(ddh_data *d, double t, const double *x, const double *f0) {
  const int n = d->m->nx;
  double *xp = d->sd_tmp, *fp = d->sd_g;
  memcpy(xp, x, (size_t)n * sizeof *xp);
  for (int j = 0; j < n; j++) {
    double s = fabs(x[j]) > d->m->xnom[j] ? fabs(x[j]) : d->m->xnom[j];
    double dx = 1.5e-8 * s;
    xp[j] = x[j] + dx;
    d->w.qd = d->qds;
    int r = ddh_rhs_eval(d->m, &d->w, t, xp, fp);
    d->acc.lin_rhs_evals++;
    if (r) {
      return 1;
    }
    for (int i = 0; i < n; i++) {
      d->sd_J[i * n + j] = (fp[i] - f0[i]) / dx;
    }
    xp[j] = x[j];
  }
  d->acc.jac_evals++;
  d->sd_jac_age = 0;
  return 0;
}

/* v = (I - gh J)^-1 of the n x n matrix J (both by rows) by Gauss-Jordan elimination in
 * place, with partial pivoting; piv[n] records the row swaps, which the end undoes as
 * column swaps in reverse order ((P M)^-1 P = M^-1). 1 if singular (or not finite).
 * The explicit inverse (n^3 flops, once a step) makes each Newton solve a matrix-vector
 * product of independent rows: on these small systems that is faster than two triangular
 * solves with their chains of dependent sums (prototype2, 10 states: 8 % less time per
 * cycle than LU factors by columns with axpy substitutions). The iteration matrix only
 * sets how fast Newton converges, not what it converges to. */
int ddh_nw_invert(int n, double gh, const double *restrict J, double *restrict v,
                  int *restrict piv) {
  for (int i = 0; i < n * n; i++) {
    v[i] = -gh * J[i];
  }
  for (int i = 0; i < n; i++) {
    v[i * n + i] += 1.0;
  }
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++) {
      if (fabs(v[i * n + k]) > fabs(v[p * n + k])) {
        p = i;
      }
    }
    piv[k] = p;
    if (!(fabs(v[p * n + k]) > 0.0) || !isfinite(v[p * n + k])) {
      return 1;
    }
    double *vk = v + (size_t)k * (size_t)n;
    if (p != k) {
      double *vp = v + (size_t)p * (size_t)n;
      for (int j = 0; j < n; j++) {
        double t = vk[j];
        vk[j] = vp[j];
        vp[j] = t;
      }
    }
    double inv = 1.0 / vk[k];
    vk[k] = 1.0;
    for (int j = 0; j < n; j++) {
      vk[j] *= inv;
    }
    for (int i = 0; i < n; i++) {
      double *vi = v + (size_t)i * (size_t)n;
      double f = vi[k];
      if (i == k || f == 0.0) {
        continue;
      }
      vi[k] = 0.0;
      for (int j = 0; j < n; j++) {
        vi[j] -= f * vk[j];
      }
    }
  }
  for (int k = n - 1; k >= 0; k--) {
    int p = piv[k];
    if (p != k) {
      for (int i = 0; i < n; i++) {
        double t = v[i * n + k];
        v[i * n + k] = v[i * n + p];
        v[i * n + p] = t;
      }
    }
  }
  return 0;
}

/* sd_Mi = (I - gh J)^-1 for the Jacobian in sd_J; 1 if singular */
int ddh_nw_factor(ddh_data *d, double gh) {
  if (ddh_nw_invert(d->m->nx, gh, d->sd_J, d->sd_Mi, d->sd_piv)) {
    d->sd_gh = NAN;
    return 1;
  }
  d->sd_gh = gh;
  return 0;
}

/* b <- M^-1 b (sd_sol is its scratch) */
void ddh_nw_solve(const ddh_data *d, double *restrict b) {
  const int n = d->m->nx;
  const double *restrict v = d->sd_Mi;
  double *restrict y = d->sd_sol;
  for (int i = 0; i < n; i++) {
    const double *row = v + (size_t)i * (size_t)n;
    double s = 0.0;
    for (int j = 0; j < n; j++) {
      s += row[j] * b[j];
    }
    y[i] = s;
  }
  memcpy(b, y, (size_t)n * sizeof *b);
}
