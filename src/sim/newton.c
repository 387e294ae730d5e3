/* newton.c - what the two one-step implicit integrators (sdirk.c, esdirk.c) share: the
 * right-hand side with its counter, a forward-difference Jacobian, and the inverse of
 * the Newton matrix M = I - gh J with its product. The matrices are small and dense
 * (prototype2: 10 x 10). */
#include "sim/data.h"

#include <string.h>

/* dense blocks of at least this many states keep their inverse by columns, whose product
 * runs in vector registers (the zonal excavator's 45 states: 3.5 % less time a cycle,
 * zonal-two-axes' 29: 1.5 %; prototype2-position's 13: 3 % more) */
#define BY_COLUMNS 24

void ddh_nw_forget(ddh_data *d) {
  d->nw.jac_ok = false;
  d->sd.fprev_ok = false;
  d->nw.gh = NAN;
  d->es.rate = 1.0;
}

int ddh_nw_rhs(ddh_data *d, double t, const double *x, double *f, double *q) {
  d->w.qd = q ? q : d->qds;
  int r = ddh_rhs_eval(d->m, &d->w, t, x, f);
  d->w.qd = d->qds;
  d->acc.rhs_evals++;
  return r;
}

/* One simplified-Newton correction of the stage equation Y = base + gh f(t, Y): f (and
 * the ledger powers q, if not NULL) at Y, then Y += M^-1 (base + gh f - Y). The
 * correction stays in nw.g for the caller's convergence test. 1 if Y is outside the
 * fluid model's domain. */
int ddh_nw_correct(ddh_data *d, double t, double gh, const double *base, double *Y, double *f,
                   double *q) {
  const int n = d->m->nx;
  double *g = d->nw.g;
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

/* J = df/dx at (t, x) by forward differences, f0 = f(t, x), on the model's pattern: the
 * columns of one group share no row, so one evaluation perturbs them all (a machine of N
 * independent zones costs one zone's evaluations). Each column's increment is 1.5e-8 of
 * the larger of |x_j| and its nominal magnitude. Values by columns in nw.J [nnz]. Uses
 * nw.tmp and nw.g. */
int ddh_nw_jacobian(ddh_data *d, double t, const double *x, const double *f0) {
  const ddh_model *m = d->m;
  const ddh_jstruct *js = &m->jac;
  const int n = m->nx;
  double *xp = d->nw.tmp, *fp = d->nw.g, *dxs = d->nw.sol;
  memcpy(xp, x, (size_t)n * sizeof *xp);
  for (int j = 0; j < n; j++) {
    double s = fabs(x[j]) > m->xnom[j] ? fabs(x[j]) : m->xnom[j];
    dxs[j] = 1.5e-8 * s;
  }
  for (int g = 0; g < js->ngroups; g++) {
    for (int j = 0; j < n; j++) {
      if (js->group[j] == g) {
        xp[j] = x[j] + dxs[j];
      }
    }
    d->w.qd = d->qds;
    int r = ddh_rhs_eval(m, &d->w, t, xp, fp);
    d->acc.lin_rhs_evals++;
    if (r) {
      return 1;
    }
    for (int j = 0; j < n; j++) {
      if (js->group[j] != g) {
        continue;
      }
      for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
        int i = js->rowidx[z];
        d->nw.J[z] = (fp[i] - f0[i]) / dxs[j];
      }
      xp[j] = x[j];
    }
  }
  d->acc.jac_evals++;
  d->nw.jac_age = 0;
  return 0;
}

/* v = M^-1 of the n x n matrix M (by rows, overwritten) by Gauss-Jordan elimination in
 * place, with partial pivoting; piv[n] records the row swaps, which the end undoes as
 * column swaps in reverse order ((P M)^-1 P = M^-1). 1 if singular (or not finite).
 * The explicit inverse (n^3 flops, once a step) makes each Newton solve a matrix-vector
 * product of independent rows: on these small systems that is faster than two triangular
 * solves with their chains of dependent sums (prototype2, 10 states: 8 % less time per
 * cycle than LU factors by columns with axpy substitutions). It is made per block of the
 * circuit, so its cost grows with the zones, not their cube. The iteration matrix only
 * sets how fast Newton converges, not what it converges to. */
static int invert_in_place(int n, double *restrict v, int *restrict piv) {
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

/* v = (I - gh J)^-1 of a dense n x n J (both by rows); 1 if singular */
int ddh_nw_invert(int n, double gh, const double *restrict J, double *restrict v,
                  int *restrict piv) {
  for (int i = 0; i < n * n; i++) {
    v[i] = -gh * J[i];
  }
  for (int i = 0; i < n; i++) {
    v[i * n + i] += 1.0;
  }
  return invert_in_place(n, v, piv);
}

/* nw.Mi = (I - gh J)^-1 for the Jacobian in nw.J, block by block (each block's inverse
 * dense at boff[b], by rows, or by columns from BY_COLUMNS states); 1 if singular */
int ddh_nw_factor(ddh_data *d, double gh) {
  const ddh_jstruct *js = &d->m->jac;
  const bool one = js->nblocks == 1;
  for (int b = 0; b < js->nblocks; b++) {
    const int n0 = js->bstart[b], nb = js->bstart[b + 1] - n0;
#ifndef DDH_NO_KLU
    if (d->nw.klu[b]) {
      if (ddh_klu_factor(d->nw.klu[b], d->m, d->nw.J, gh)) {
        d->nw.gh = NAN;
        return 1;
      }
      continue;
    }
#endif
    double *v = d->nw.Mi + js->boff[b];
    if (nb == 1) { /* (1 - gh J_jj)^-1 */
      int j = js->bstate[n0];
      double a = 1.0;
      for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
        a -= js->rowidx[z] == j ? gh * d->nw.J[z] : 0.0;
      }
      if (!(fabs(a) > 0.0) || !isfinite(a)) {
        d->nw.gh = NAN;
        return 1;
      }
      v[0] = 1.0 / a;
      continue;
    }
    memset(v, 0, (size_t)nb * (size_t)nb * sizeof *v);
    for (int k = 0; k < nb; k++) {
      int j = js->bstate[n0 + k];
      for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
        if (one || js->block_of[js->rowidx[z]] == b) { /* (a thermal block's coupling: out) */
          v[js->pos[js->rowidx[z]] * nb + k] = -gh * d->nw.J[z];
        }
      }
      v[k * nb + k] += 1.0;
    }
    if (invert_in_place(nb, v, d->nw.piv + n0)) {
      d->nw.gh = NAN;
      return 1;
    }
    if (nb >= BY_COLUMNS) { /* stored by columns, for matvec_by_columns */
      for (int i = 0; i < nb; i++) {
        for (int j = i + 1; j < nb; j++) {
          double t = v[i * nb + j];
          v[i * nb + j] = v[j * nb + i];
          v[j * nb + i] = t;
        }
      }
    }
  }
  /* the states whose row of gh J, in their nominal scales, is negligible: a converged
   * stage takes their value from its last evaluation (sdirk.c) */
  const ddh_model *m = d->m;
  double *s = d->nw.expl;
  for (int i = 0; i < m->nx; i++) {
    s[i] = 0.0;
  }
  for (int j = 0; j < m->nx; j++) {
    for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
      int i = js->rowidx[z];
      s[i] += fabs(gh * d->nw.J[z]) * m->xnom[j] / m->xnom[i];
    }
  }
  for (int i = 0; i < m->nx; i++) {
    s[i] = s[i] < 1e-4 ? 1.0 : 0.0;
  }
  d->nw.gh = gh;
  return 0;
}

/* y = V g for a dense n x n block V, four rows at a time, then two, then one: each row's
 * sum is a chain of dependent additions, and four independent chains keep the adder busy
 * (prototype2-position: 1.3 to 3.5 % less time than two at a time). Each row sums in the
 * order j = 0 .. n-1 whatever its group, so the result is the same to the bit. */
static void matvec(const double *restrict v, int n, const double *restrict g,
                   double *restrict y) {
  int i = 0;
  for (; i + 3 < n; i += 4) {
    const double *r0 = v + (size_t)i * (size_t)n, *r1 = r0 + n, *r2 = r1 + n, *r3 = r2 + n;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    for (int j = 0; j < n; j++) {
      s0 += r0[j] * g[j];
      s1 += r1[j] * g[j];
      s2 += r2[j] * g[j];
      s3 += r3[j] * g[j];
    }
    y[i] = s0;
    y[i + 1] = s1;
    y[i + 2] = s2;
    y[i + 3] = s3;
  }
  for (; i + 1 < n; i += 2) {
    const double *r0 = v + (size_t)i * (size_t)n, *r1 = r0 + n;
    double s0 = 0.0, s1 = 0.0;
    for (int j = 0; j < n; j++) {
      s0 += r0[j] * g[j];
      s1 += r1[j] * g[j];
    }
    y[i] = s0;
    y[i + 1] = s1;
  }
  for (; i < n; i++) {
    const double *row = v + (size_t)i * (size_t)n;
    double s = 0.0;
    for (int j = 0; j < n; j++) {
      s += row[j] * g[j];
    }
    y[i] = s;
  }
}

/* y = V g for a dense n x n block V stored by columns: y += V[:, j] g[j] for j = 0 .. n-1,
 * the rows independent of each other, so that the loop over them runs in vector
 * registers; each row sums in the order of j, as matvec's dot products do */
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("tree-loop-vectorize")))
#endif
static void matvec_by_columns(const double *restrict v, int n, const double *restrict g,
                              double *restrict y) {
  for (int i = 0; i < n; i++) {
    y[i] = 0.0;
  }
  for (int j = 0; j < n; j++) {
    const double *restrict col = v + (size_t)j * (size_t)n;
    const double gj = g[j];
    for (int i = 0; i < n; i++) {
      y[i] += col[i] * gj;
    }
  }
}

static void product(const double *restrict v, int n, const double *restrict g,
                    double *restrict y) {
  if (n >= BY_COLUMNS) {
    matvec_by_columns(v, n, g, y);
  } else {
    matvec(v, n, g, y);
  }
}

/* b <- M^-1 b, block by block (nw.sol and nw.gb are its scratch) */
void ddh_nw_solve(const ddh_data *d, double *restrict b) {
  const ddh_jstruct *js = &d->m->jac;
  double *restrict y = d->nw.sol;
  if (js->nblocks == 1 && !d->nw.use_klu) { /* one connected circuit: states in their order */
    product(d->nw.Mi, d->m->nx, b, y);
    memcpy(b, y, (size_t)d->m->nx * sizeof *b);
    return;
  }
  if (js->in_order && !d->nw.use_klu) { /* blocks of consecutive states: no gather */
    for (int bl = 0; bl < js->nblocks; bl++) {
      const int n0 = js->bstart[bl], nb = js->bstart[bl + 1] - n0;
      if (nb == 1) {
        y[n0] = d->nw.Mi[js->boff[bl]] * b[n0];
      } else {
        product(d->nw.Mi + js->boff[bl], nb, b + n0, y + n0);
      }
    }
    memcpy(b, y, (size_t)d->m->nx * sizeof *b);
    return;
  }
  double *restrict g = d->nw.gb;
  for (int bl = 0; bl < js->nblocks; bl++) {
    const int n0 = js->bstart[bl], nb = js->bstart[bl + 1] - n0;
    const int *restrict st = js->bstate + n0;
    double *restrict yb = y + n0;
#ifndef DDH_NO_KLU
    if (d->nw.klu[bl]) { /* in place on b; y keeps b's values for the scatter below */
      ddh_klu_solve(d->nw.klu[bl], d->m, b);
      for (int i = 0; i < nb; i++) {
        yb[i] = b[st[i]];
      }
      continue;
    }
#endif
    if (nb == 1) {
      yb[0] = d->nw.Mi[js->boff[bl]] * b[st[0]];
      continue;
    }
    for (int k = 0; k < nb; k++) { /* the block's part of b, in its order */
      g[k] = b[st[k]];
    }
    product(d->nw.Mi + js->boff[bl], nb, g, yb);
  }
  for (int i = 0; i < d->m->nx; i++) {
    b[js->bstate[i]] = y[i];
  }
}
