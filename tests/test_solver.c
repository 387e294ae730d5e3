/* test_solver.c - the integrators: the ESDIRK tableau's order and stability conditions,
 * the Newton matrix inverse and its solve on every path, an exactly integrable motion
 * with an end-stop event, the methods against each other, and tolerance
 * proportionality. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "sim/data.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

/* Butcher's order conditions, up to order 4, for weights w over the tableau (c, A) */
static void order_conditions(const double *c, const double *A, const double *w, int s,
                             int order, double tol) {
  double t1 = 0, t2 = 0, t3 = 0, t31 = 0, t4 = 0, t41 = 0, t42 = 0, t43 = 0;
  for (int i = 0; i < s; i++) {
    double ac = 0, ac2 = 0, aac = 0;
    for (int j = 0; j < s; j++) {
      ac += A[i * s + j] * c[j];
      ac2 += A[i * s + j] * c[j] * c[j];
      double a2 = 0;
      for (int k = 0; k < s; k++) {
        a2 += A[j * s + k] * c[k];
      }
      aac += A[i * s + j] * a2;
    }
    t1 += w[i];
    t2 += w[i] * c[i];
    t3 += w[i] * c[i] * c[i];
    t31 += w[i] * ac;
    t4 += w[i] * c[i] * c[i] * c[i];
    t41 += w[i] * c[i] * ac;
    t42 += w[i] * ac2;
    t43 += w[i] * aac;
  }
  assert_near(t1, 1.0, tol);
  assert_near(t2, 1.0 / 2, tol);
  assert_near(t3, 1.0 / 3, tol);
  assert_near(t31, 1.0 / 6, tol);
  if (order >= 4) {
    assert_near(t4, 1.0 / 4, tol);
    assert_near(t41, 1.0 / 8, tol);
    assert_near(t42, 1.0 / 12, tol);
    assert_near(t43, 1.0 / 24, tol);
  } else {
    /* the embedded solution is of order 3 only: some 4th-order condition must fail */
    double miss = fabs(t4 - 0.25) + fabs(t41 - 0.125) + fabs(t42 - 1.0 / 12) + fabs(t43 - 1.0 / 24);
    assert_true(miss > 1e-4);
  }
}

/* stability function R(z) = 1 + z b^T (I - z A)^-1 1 (forward substitution: A is lower
 * triangular) */
static double complex stability(const double *A, const double *b, int s, double complex z) {
  double complex u[8], r = 0;
  for (int i = 0; i < s; i++) {
    double complex acc = 1;
    for (int j = 0; j < i; j++) {
      acc += z * A[i * s + j] * u[j];
    }
    u[i] = acc / (1 - z * A[i * s + i]);
    r += b[i] * u[i];
  }
  return 1 + z * r;
}

static void test_esdirk_tableau(void **state) {
  (void)state;
  const double *c, *A, *b, *bh;
  int s;
  ddh_esdirk_tableau(&c, &A, &b, &bh, &s);
  assert_int_equal(s, 6);
  for (int i = 0; i < s; i++) {
    double row = 0;
    for (int j = 0; j < s; j++) {
      row += A[i * s + j];
      if (j > i) {
        assert_true(A[i * s + j] == 0.0); /* diagonally implicit */
      }
    }
    assert_near(row, c[i], 1e-15); /* row sums are the stage times */
    assert_true(A[i * s + i] == (i == 0 ? 0.0 : 0.25)); /* explicit first, one gamma */
    assert_true(A[(s - 1) * s + i] == b[i]);            /* stiffly accurate */
  }
  order_conditions(c, A, b, s, 4, 1e-14);
  order_conditions(c, A, bh, s, 3, 1e-14);
  /* L-stable: |R| <= 1 on the imaginary axis, R -> 0 at infinity */
  double worst = 0;
  for (double y = 1e-3; y < 1e6; y *= 1.05) {
    double a = cabs(stability(A, b, s, I * y));
    worst = a > worst ? a : worst;
  }
  print_message("ESDIRK4(3)6L[2]SA: max |R(iy)| %.15f, |R(-1e8)| %.3g\n", worst,
                cabs(stability(A, b, s, -1e8)));
  assert_true(worst <= 1.0 + 1e-12);
  assert_true(cabs(stability(A, b, s, -1e8)) < 1e-6);
  /* accuracy: R(z) matches exp(z) to 4th order */
  double complex z = 0.01 + 0.02 * I;
  assert_true(cabs(stability(A, b, s, z) - cexp(z)) < 1e-10 * 5);
}

/* (I - gh J)^-1 with pivoting, against its definition */
static void test_newton_inverse(void **state) {
  (void)state;
  enum { N = 10 };
  double J[N * N], v[N * N];
  int piv[N];
  unsigned rng = 12345;
  for (int i = 0; i < N * N; i++) {
    rng = rng * 1103515245u + 12345u;
    J[i] = ((double)(rng >> 8) / 16777216.0 - 0.5) * 4.0;
  }
  /* M[0][0] = 0: the elimination must pivot */
  J[0] = 1.0;
  const double gh = 1.0;
  assert_int_equal(ddh_nw_invert(N, gh, J, v, piv), 0);
  double worst = 0;
  for (int i = 0; i < N; i++) {
    for (int j = 0; j < N; j++) {
      double s = 0;
      for (int k = 0; k < N; k++) {
        double mik = (i == k ? 1.0 : 0.0) - gh * J[i * N + k];
        s += mik * v[k * N + j];
      }
      double e = fabs(s - (i == j ? 1.0 : 0.0));
      worst = e > worst ? e : worst;
    }
  }
  print_message("M M^-1 - I: max %.3g\n", worst);
  assert_true(worst < 1e-12);
  /* a singular M is reported, not inverted */
  double Z[4] = {1, 0, 0, 1}; /* I - 1 * I = 0 */
  assert_int_equal(ddh_nw_invert(2, 1.0, Z, v, piv), 1);
}

/* One Newton solve, x = (I - gh J)^-1 b, on a model's own Jacobian against the product
 * (I - gh J) x, block by block: each path of ddh_nw_solve (one block by rows; by columns
 * from 24 states; KLU; blocks of consecutive states, one of them thermal, whose coupling
 * the Newton matrix leaves out; blocks whose states interleave, gathered) */
static void newton_solve_on(const char *name, const char *const *sets, double gh) {
  ddh_model *m = tu_load(name, sets);
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_reset(m, d, NULL, &err), DDH_OK);
  const int n = m->nx;
  const ddh_jstruct *js = &m->jac;
  double *f = malloc((size_t)n * sizeof *f), *b = malloc((size_t)n * sizeof *b);
  double *x = malloc((size_t)n * sizeof *x), *mx = malloc((size_t)n * sizeof *mx);
  double *scale = malloc((size_t)n * sizeof *scale);
  assert_true(f && b && x && mx && scale);
  assert_int_equal(ddh_nw_rhs(d, 0.0, d->x, f, NULL), 0);
  assert_int_equal(ddh_nw_jacobian(d, 0.0, d->x, f), 0);
  assert_int_equal(ddh_nw_factor(d, gh), 0);
  unsigned rng = 777;
  for (int i = 0; i < n; i++) {
    rng = rng * 1103515245u + 12345u;
    b[i] = m->xnom[i] * ((double)(rng >> 8) / 16777216.0 - 0.5);
    x[i] = b[i];
  }
  ddh_nw_solve(d, x);
  for (int i = 0; i < n; i++) {
    mx[i] = x[i];
    scale[i] = fabs(x[i]) + fabs(b[i]);
  }
  for (int j = 0; j < n; j++) {
    for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
      int i = js->rowidx[z];
      if (js->block_of[i] == js->block_of[j]) {
        mx[i] -= gh * d->nw.J[z] * x[j];
        scale[i] += fabs(gh * d->nw.J[z] * x[j]);
      }
    }
  }
  double worst = 0.0;
  for (int i = 0; i < n; i++) {
    double e = fabs(mx[i] - b[i]) / scale[i];
    worst = e > worst ? e : worst;
  }
  print_message("%-22s %s: %d states, %d blocks, (I - gh J) x - b: %.2g of its terms\n", name,
                sets && sets[0] ? sets[0] : "", n, js->nblocks, worst);
  assert_true(worst < 1e-12);
  free(f);
  free(b);
  free(x);
  free(mx);
  free(scale);
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_newton_solve(void **state) {
  (void)state;
  const char *dense[] = {"solver.linear_solver=dense", NULL};
  const char *klu[] = {"solver.linear_solver=klu", NULL};
  newton_solve_on("prototype2", NULL, 1e-4);        /* 10 states: by rows */
  newton_solve_on("excavator-zonal", NULL, 7e-5);   /* 45: by columns */
  newton_solve_on("excavator-zonal", klu, 7e-5);
  newton_solve_on("bench/zones-4", dense, 1e-4);    /* four blocks of 10, interleaved */
  newton_solve_on("prototype2-cold-start", NULL, 7e-5); /* two in order, one thermal */
  newton_solve_on("bench/zones-bus-4", dense, 1e-4); /* one block of 41, by columns */
}

/* A frictionless piston between two tanks accelerates uniformly, x = x0 + a t^2 / 2, which
 * a 4th-order method integrates exactly; then it hits the end of the stroke, an event. */
#define FREE_PISTON                                                                        \
  "nodes: {nc: {}, nr: {}}\ncomponents:\n"                                                 \
  "  tc: {type: tank, port: nc, pressure: 2 MPa}\n"                                        \
  "  tr: {type: tank, port: nr, pressure: 0.5 MPa}\n"                                      \
  "  c: {type: cylinder, piston_diameter: 60 mm, rod_diameter: 30 mm, stroke: 400 mm,"     \
  " initial_position: 100 mm, cap: nc, rod: nr, load: w, friction_coulomb: 0,"             \
  " friction_static: 0, friction_viscous: 0}\n"                                            \
  "  w: {type: mass, mass: 150 kg}\n"                                                      \
  "scenario: {duration: 0.5 s}\n"

static void free_piston(const char *method, double *x_at, double *t_hit, long *events,
                        double *x_end) {
  ddh_error err = {0};
  ddh_spec *s = NULL;
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  char set[64];
  snprintf(set, sizeof set, "solver.method=%s", method);
  if (ddh_spec_load_string(FREE_PISTON, "piston", &s, &err) || ddh_spec_set(s, set, &err) ||
      ddh_model_compile(s, &m, &err) || ddh_data_create(m, &d, &err) ||
      ddh_reset(m, d, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  ddh_spec_free(s);
  double y[64];
  assert_true(ddh_output_count(m) <= 64);
  int ix = ddh_output_index(m, "cylinder.position_m") >= 0
               ? ddh_output_index(m, "cylinder.position_m")
               : ddh_output_index(m, "c.position_m");
  assert_true(ix >= 0);
  *t_hit = NAN;
  double t = 0, xprev = 0.1;
  for (int k = 1; k <= 500; k++) {
    t = 1e-3 * k;
    assert_int_equal(ddh_advance(m, d, t, &err), DDH_OK);
    ddh_outputs(m, d, y);
    if (k == 100) {
      *x_at = y[ix]; /* at 0.1 s */
    }
    if (isnan(*t_hit) && y[ix] >= 0.4) {
      *t_hit = t - 1e-3 * (y[ix] - 0.4) / (y[ix] - xprev);
    }
    xprev = y[ix];
  }
  *x_end = y[ix];
  ddh_solver_stats st;
  ddh_solver_stats_get(d, &st);
  *events = st.events;
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_events_exact_motion(void **state) {
  (void)state;
  /* the acceleration from the forces the cylinder reports at the start */
  ddh_error err = {0};
  ddh_spec *s = NULL;
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  if (ddh_spec_load_string(FREE_PISTON, "piston", &s, &err) || ddh_model_compile(s, &m, &err) ||
      ddh_data_create(m, &d, &err) || ddh_reset(m, d, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  ddh_spec_free(s);
  double y[64];
  ddh_outputs(m, d, y);
  double fh = y[ddh_output_index(m, "c.force_N")];
  double mass = 150.0;
  double pm;
  if (ddh_model_param(m, "c.piston_mass", &pm) == DDH_OK) {
    mass += pm;
  }
  ddh_data_free(d);
  ddh_model_free(m);
  double acc = (fh - 150.0 * 9.81) / mass;
  double x01 = 0.1 + 0.5 * acc * 0.01, t_stop = sqrt(2 * 0.3 / acc);
  const char *methods[] = {"esdirk", "bdf"};
  double x_end[2];
  for (int k = 0; k < 2; k++) {
    double x_at = NAN, t_hit = NAN;
    long ev = 0;
    free_piston(methods[k], &x_at, &t_hit, &ev, &x_end[k]);
    print_message("%s: x(0.1 s) %.12f m (exact %.12f), stroke end at %.6f s (exact %.6f), "
                  "%ld events, x(0.5 s) %.9f m\n",
                  methods[k], x_at, x01, t_hit, t_stop, ev, x_end[k]);
    if (k == 0) {
      assert_near(x_at, x01, 1e-10); /* the 4th-order method is exact on a quadratic */
    } else {
      assert_near(x_at, x01, 1e-6);
    }
    assert_near(t_hit, t_stop, 1e-4);
    assert_true(ev >= 1);
  }
  /* on the stop, pressed against it: the two methods agree */
  assert_near(x_end[0], x_end[1], 1e-6);
}

/* prototype2's cycle with each variable-step method at a tight tolerance: the same */
static void cycle(const char *method, double rtol, double out[4]) {
  char set[64];
  snprintf(set, sizeof set, "solver.method=%s", method);
  const char *sets[] = {set, NULL};
  tu_run r;
  ddh_run_opts o = {.rtol = rtol};
  tu_simulate(&r, "prototype2", sets, &o, NULL);
  for (int n = 0; n < 3; n++) {
    ddh_node_stats(r.m, r.d, n, NULL, &out[n], NULL, NULL);
  }
  double y[64];
  assert_true(ddh_output_count(r.m) <= 64);
  ddh_outputs(r.m, r.d, y);
  out[3] = y[ddh_output_index(r.m, "cylinder.position_m")];
  tu_free(&r);
}

static void test_methods_agree(void **state) {
  (void)state;
  double e[4], b[4];
  cycle("esdirk", 1e-9, e);
  cycle("bdf", 1e-9, b);
  for (int i = 0; i < 4; i++) {
    print_message("quantity %d: esdirk %.10g, bdf %.10g\n", i, e[i], b[i]);
    assert_near(e[i], b[i], 2e-7 * fabs(b[i]));
  }
}

/* the error shrinks with the tolerance: three decades of rtol, at least two of error (the
 * global error of one quantity is not strictly proportional: it accumulates with signs
 * over the cycle, 1e-9..5e-8 m here) */
static void test_tolerance_proportional(void **state) {
  (void)state;
  double ref[4], a[4], c[4];
  cycle("esdirk", 1e-11, ref);
  cycle("esdirk", 1e-6, a);
  cycle("esdirk", 1e-9, c);
  double ea = 0, ec = 0;
  for (int i = 0; i < 4; i++) {
    double u = fabs(a[i] - ref[i]) / fabs(ref[i]), v = fabs(c[i] - ref[i]) / fabs(ref[i]);
    ea = u > ea ? u : ea;
    ec = v > ec ? v : ec;
  }
  print_message("largest relative error (peak pressures, final position): rtol 1e-6 %.3g, "
                "rtol 1e-9 %.3g\n", ea, ec);
  assert_true(ea < 1e-4);
  assert_true(ec < ea / 100);
}

/* a circuit without states (every node held by a tank): only the ledger moves, the same
 * with each method, the loss in the orifice equal to what the tanks carry */
static void test_no_states(void **state) {
  (void)state;
  const char *yaml = "nodes: {na: {}, nb: {}}\ncomponents:\n"
                     "  ta: {type: tank, port: na, pressure: 2 MPa}\n"
                     "  tb: {type: tank, port: nb, pressure: 1 MPa}\n"
                     "  o: {type: orifice, a: na, b: nb, diameter: 1 mm}\n"
                     "scenario: {duration: 2 s}\n";
  const char *methods[] = {"solver.method=esdirk", "solver.method=bdf", "solver.method=sdirk"};
  double loss[3];
  for (int k = 0; k < 3; k++) {
    ddh_error err = {0};
    ddh_spec *s = NULL;
    ddh_model *m = NULL;
    ddh_data *d = NULL;
    if (ddh_spec_load_string(yaml, "no-states", &s, &err) || ddh_spec_set(s, methods[k], &err) ||
        ddh_model_compile(s, &m, &err) || ddh_data_create(m, &d, &err) ||
        ddh_simulate(m, d, NULL, NULL, NULL, &err)) {
      fail_msg("%s", err.msg);
    }
    ddh_spec_free(s);
    ddh_energy e;
    assert_int_equal(ddh_energy_get(m, d, &e), DDH_OK);
    loss[k] = e.losses;
    print_message("%s: throttling loss %.9g J, boundary %.9g J\n", methods[k], e.losses,
                  e.boundary);
    assert_true(e.losses > 1.0);
    assert_near(e.losses, -e.boundary, 1e-9 * e.losses);
    ddh_data_free(d);
    ddh_model_free(m);
  }
  assert_near(loss[0], loss[1], 1e-9 * loss[1]);
  assert_near(loss[0], loss[2], 1e-9 * loss[2]);
}

/* 1 if state k is a thermal node's temperature */
static int thermal_state(const ddh_model *m, int k) {
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].x == k) {
      return m->node[i].domain == DDH_DOMAIN_THERMAL;
    }
  }
  return 0;
}

/* The Jacobian's pattern from the netlist (sparsity.c) holds every entry that dense finite
 * differences find, on every shipped model at rest, lifting and lowering; its column groups
 * share no row; every entry lies within one block but those between a thermal state and
 * another kind (thermal states make blocks of their own: the Newton matrix leaves their
 * weak coupling out). */
static void check_pattern(const char *name, const char *const *sets) {
  ddh_model *m = tu_load(name, sets);
  const ddh_jstruct *js = &m->jac;
  const int n = m->nx;
  unsigned char *in = calloc((size_t)n * (size_t)n, 1);
  double *x = malloc((size_t)n * sizeof *x), *f0 = malloc((size_t)n * sizeof *f0);
  double *f1 = malloc((size_t)n * sizeof *f1);
  assert_true(in && x && f0 && f1);
  for (int j = 0; j < n; j++) {
    for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
      int i = js->rowidx[z];
      in[(size_t)i * (size_t)n + (size_t)j] = 1;
      if (js->block_of[i] != js->block_of[j]) {
        assert_int_not_equal(thermal_state(m, i), thermal_state(m, j));
      }
      for (int k = 0; k < j; k++) { /* a column of the same group may not share row i */
        if (js->group[k] == js->group[j]) {
          assert_false(in[(size_t)i * (size_t)n + (size_t)k]);
        }
      }
    }
  }
  ddh_data *d = NULL;
  ddh_error err;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  ddh_run_opts o = {0};
  assert_int_equal(ddh_reset(m, d, &o, &err), DDH_OK);
  const double times[] = {0.0, 3.0, 9.0};
  int outside = 0;
  for (int k = 0; k < 3; k++) {
    if (times[k] > 0 && times[k] < ddh_model_duration(m)) {
      assert_int_equal(ddh_advance(m, d, times[k], &err), DDH_OK);
    }
    memcpy(x, d->x, (size_t)n * sizeof *x);
    assert_int_equal(ddh_rhs_eval(m, &d->w, d->t, x, f0), 0);
    for (int j = 0; j < n; j++) {
      double h = 1e-6 * fmax(fabs(x[j]), m->xnom[j]), xj = x[j];
      x[j] = xj + h;
      assert_int_equal(ddh_rhs_eval(m, &d->w, d->t, x, f1), 0);
      x[j] = xj;
      for (int i = 0; i < n; i++) {
        if (f1[i] != f0[i] && !in[(size_t)i * (size_t)n + (size_t)j]) {
          print_message("%s: d f[%d] / d x[%d] = %g is outside the pattern\n", name, i, j,
                        (f1[i] - f0[i]) / h);
          outside++;
        }
      }
    }
  }
  print_message("%-24s %3d states, %4d of %5d entries, %2d groups, %2d blocks (largest %d)\n", name,
                n, js->nnz, n * n, js->ngroups, js->nblocks, js->maxblock);
  assert_int_equal(outside, 0);
  ddh_data_free(d);
  ddh_model_free(m);
  free(in);
  free(x);
  free(f0);
  free(f1);
}

static void test_jacobian_pattern(void **state) {
  (void)state;
  const char *models[] = {"prototype2",
                          "prototype1",
                          "prototype1-fig14",
                          "prototype2-acc-a-only",
                          "prototype2-case-4",
                          "prototype2-position",
                          "prototype2-hose-rupture",
                          "bench/zones-4",
                          "prototype2-thermal",
                          "excavator-zonal"};
  for (size_t i = 0; i < sizeof models / sizeof *models; i++) {
    check_pattern(models[i], NULL);
  }
  /* with the oil's thermal expansion: the lines' dp/dt take the oil's dT/dt */
  const char *expanding[] = {"fluid.thermal_expansion=7e-4 1/K",
                             "fluid.bulk_modulus_temperature_coefficient=0.005 1/K", NULL};
  check_pattern("prototype2-thermal", expanding);
}

/* The sparse LU (KLU) of the Newton matrix gives the dense inverse's answer: on prototype2
 * (one block of 10 states) and on four units on one DC bus (one block of 41, which the
 * default factors by KLU). */
static void klu_against_dense(const char *name, double *pos) {
  const char *sets[][2] = {{"solver.linear_solver=dense", NULL},
                           {"solver.linear_solver=klu", NULL}};
  for (int k = 0; k < 2; k++) {
    ddh_model *m = tu_load(name, sets[k]);
    ddh_data *d = NULL;
    ddh_error err;
    assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
    ddh_run_opts o = {.rtol = 1e-8};
    if (ddh_simulate(m, d, &o, NULL, NULL, &err)) {
      fail_msg("%s: %s", name, err.msg);
    }
    double *y = malloc((size_t)ddh_output_count(m) * sizeof *y);
    assert_non_null(y);
    assert_int_equal(ddh_outputs(m, d, y), DDH_OK);
    int i = ddh_output_index(m, "cylinder.position_m");
    i = i >= 0 ? i : ddh_output_index(m, "z1_cylinder.position_m");
    pos[k] = y[i];
    free(y);
    ddh_data_free(d);
    ddh_model_free(m);
  }
  print_message("%s: final position dense %.12f m, klu %.12f m\n", name, pos[0], pos[1]);
  assert_near(pos[1], pos[0], 1e-8);
}

static void test_klu(void **state) {
  (void)state;
  double a[2], b[2];
  klu_against_dense("prototype2", a);
  klu_against_dense("bench/zones-bus-4", b);
  /* a unit on the bus moves as the unit alone, within the integration error */
  assert_near(b[0], a[0], 1e-6);
}

/* A drive's motor with a sampled current loop (prototype2-position: 16 kHz under a 4-kHz
 * drive) runs the loop's four samples within each drive sample, and the fixed step crosses
 * the sample in one step; against the integrator stopped at every one of the loop's
 * samples (the hold undone, 62.5-us steps): the final position, line C's peak, the
 * energy drawn and the copper loss agree, and both ledgers close. */
static void held_run(bool held, double *res) {
  ddh_model *m = tu_load("prototype2-position", NULL);
  int mo = ddh_model_component_index(m, "motor"), dr = m->drives[0];
  assert_int_equal(m->comp[mo].u.pmsm.nsub, 4);
  if (!held) {
    ddh_pmsm_hold(&m->comp[mo], 0.0);
    m->comp[dr].u.drive.step_max = 0.0;
  }
  ddh_data *d = NULL;
  ddh_error err;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  if (ddh_simulate(m, d, NULL, NULL, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  double *y = malloc((size_t)ddh_output_count(m) * sizeof *y);
  assert_non_null(y);
  assert_int_equal(ddh_outputs(m, d, y), DDH_OK);
  ddh_energy es;
  assert_int_equal(ddh_energy_get(m, d, &es), DDH_OK);
  int lc = -1;
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    lc = strcmp(ddh_model_node_name(m, i), "line_c") == 0 ? i : lc;
  }
  assert_true(lc >= 0);
  res[0] = y[ddh_output_index(m, "cylinder.position_m")];
  res[1] = d->pmax[lc];
  res[2] = tu_item(m, d, "motor.electrical_in");
  res[3] = tu_item(m, d, "motor.copper");
  res[4] = es.residual / es.electrical_in;
  res[5] = (double)d->acc.steps;
  res[6] = d->pmin[lc];
  ddh_solver_stats ss;
  assert_int_equal(ddh_solver_stats_get(d, &ss), DDH_OK);
  assert_near(ss.fixed_step, held ? 250e-6 : 62.5e-6, 1e-15); /* one step a drive sample */
  free(y);
  ddh_data_free(d);
  ddh_model_free(m);
}

/* The closed loop's default (one fixed step a drive sample) against ESDIRK at a 100 times
 * tighter tolerance: the final position within 0.01 mm and every hydraulic node's peak
 * pressure within 0.5 % (the machine-scale core's criterion) */
static void closed_loop_run(const char *const *sets, double rtol, double *pos, double *pmax,
                            int *nhyd, long *steps) {
  ddh_model *m = tu_load("prototype2-position", sets);
  ddh_data *d = NULL;
  ddh_error err = {0};
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  ddh_run_opts o = {.rtol = rtol};
  if (ddh_simulate(m, d, &o, NULL, NULL, &err)) {
    fail_msg("%s", err.msg);
  }
  double *y = malloc((size_t)ddh_output_count(m) * sizeof *y);
  assert_non_null(y);
  assert_int_equal(ddh_outputs(m, d, y), DDH_OK);
  *pos = y[ddh_output_index(m, "cylinder.position_m")];
  *nhyd = 0;
  for (int i = 0; i < ddh_model_node_count(m); i++) {
    if (strcmp(ddh_model_node_domain(m, i), "hydraulic") == 0) {
      assert_true(*nhyd < 16);
      pmax[(*nhyd)++] = d->pmax[i];
    }
  }
  *steps = d->acc.steps;
  free(y);
  ddh_data_free(d);
  ddh_model_free(m);
}

static void test_closed_loop_accuracy(void **state) {
  (void)state;
  const char *tight[] = {"solver.method=esdirk", NULL};
  double pos[2], pmax[2][16];
  int nh[2];
  long steps[2];
  closed_loop_run(NULL, 1e-6, &pos[0], pmax[0], &nh[0], &steps[0]);
  closed_loop_run(tight, 1e-8, &pos[1], pmax[1], &nh[1], &steps[1]);
  assert_int_equal(nh[0], nh[1]);
  assert_true(nh[0] >= 4);
  double worst = 0.0;
  for (int i = 0; i < nh[0]; i++) {
    double e = fabs(pmax[0][i] / pmax[1][i] - 1.0);
    worst = e > worst ? e : worst;
  }
  print_message("closed loop, %ld fixed steps against %ld ESDIRK steps at rtol 1e-8: final "
                "position %.3g m off, peak pressures within %.3g %%\n",
                steps[0], steps[1], pos[0] - pos[1], 100.0 * worst);
  assert_true(fabs(pos[0] - pos[1]) <= 1e-5);
  assert_true(worst <= 5e-3);
}

static void test_held_current_loop(void **state) {
  (void)state;
  double h[7], s[7];
  held_run(true, h);
  held_run(false, s);
  print_message("current loop within the drive's sample: %.0f steps against %.0f; final "
                "position %.9f m against %.9f m, line C's peak %.1f Pa against %.1f Pa (minimum %.1f "
                "against %.1f), "
                "electrical in %.3f J against %.3f J, copper %.3f J against %.3f J, "
                "residual %.2e against %.2e of the input\n",
                h[5], s[5], h[0], s[0], h[1], s[1], h[6], s[6], h[2], s[2], h[3], s[3], h[4], s[4]);
  assert_true(h[5] * 3.9 < s[5]);
  assert_near(h[0], s[0], 1e-6);
  assert_near(h[1], s[1], 5e-4 * s[1]);
  assert_near(h[2], s[2], 1e-3 * s[2]);
  assert_near(h[3], s[3], 1e-3 * s[3]);
  assert_true(fabs(h[4]) < 5e-4 && fabs(s[4]) < 5e-5);
}

/* snapshots from outside (13.5): a state whose bytes were changed is refused by its
 * checksum; one changed and resealed (so that the checksum passes) is refused by the field
 * checks when a field is out of range; one that passes both steps on without reading out
 * of bounds (the sanitizers watch). Legitimate states, saved through a run with the drive
 * in the loop and through a fault, all restore. */
static void test_state_checks(void **state) {
  (void)state;
  const char *const sets[] = {"faults.encoder_dropout=2s", NULL};
  ddh_model *m = tu_load("prototype2-position", sets);
  ddh_error err = {0};
  ddh_data *d = NULL, *e = NULL;
  assert_int_equal(ddh_data_create(m, &d, &err), DDH_OK);
  assert_int_equal(ddh_data_create(m, &e, &err), DDH_OK);
  ddh_run_opts o = {0};
  assert_int_equal(ddh_reset(m, d, &o, &err), DDH_OK);
  assert_int_equal(ddh_reset(m, e, &o, &err), DDH_OK);
  size_t n = ddh_state_size(m);
  unsigned char *buf = malloc(n), *bad = malloc(n);
  /* legitimate states: every 0.25 s through the run, through the fault at 2 s */
  int good = 0;
  for (double t = 0.25; t <= 4.0; t += 0.25) {
    assert_int_equal(ddh_advance(m, d, t, &err), DDH_OK);
    assert_int_equal(ddh_state_save(m, d, buf, n), DDH_OK);
    if (ddh_state_restore(m, e, buf, n, &err) != DDH_OK) {
      fail_msg("a saved state at %g s was refused: %s", t, err.msg);
    }
    good++;
  }
  const ddh_drive_state *ds = &d->drv[0];
  assert_int_equal(ds->drive.mode, DDHC_MODE_SAFE); /* the fault latched */
  /* changed bytes: the checksum */
  uint64_t rng = 42;
  for (int k = 0; k < 2000; k++) {
    memcpy(bad, buf, n);
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    bad[(rng >> 33) % n] ^= (unsigned char)(1u + (rng >> 13) % 255u);
    assert_int_equal(ddh_state_restore(m, e, bad, n, &err), DDH_ERR_ARG);
    assert_true(strstr(err.msg, "checksum") || strstr(err.msg, "not one of this model"));
  }
  /* resealed fields out of range: each refused */
  /* the drives' states follow the header: where the bytes equal d->drv */
  size_t off_drv = 0;
  while (off_drv + sizeof(ddh_drive_state) <= n &&
         memcmp(buf + off_drv, &d->drv[0], sizeof(ddh_drive_state)) != 0) {
    off_drv += 8;
  }
  assert_true(off_drv > 0 && off_drv + sizeof(ddh_drive_state) <= n);
  struct {
    size_t at;
    int width;
    long long value;
    const char *what;
  } cases[] = {
      {off_drv + offsetof(ddh_drive_state, drive.mode), 4, 99, "mode"},
      {off_drv + offsetof(ddh_drive_state, drive.prof.head), 4, 4000, "profile ring index"},
      {off_drv + offsetof(ddh_drive_state, drive.tick), 4, -3, "tick"},
      {off_drv + offsetof(ddh_drive_state, drive.out.fault), 4, 77, "fault"},
      {off_drv + offsetof(ddh_drive_state, drive.out.valve_open), 4, 5, "valve flag"},
      {off_drv + offsetof(ddh_drive_state, drive.balance_phase), 4, 9, "balance phase"},
      {off_drv + offsetof(ddh_drive_state, k), 8, -1, "sample counter"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    memcpy(bad, buf, n);
    if (cases[c].width == 4) {
      int32_t v = (int32_t)cases[c].value;
      memcpy(bad + cases[c].at, &v, 4);
    } else {
      int64_t v = (int64_t)cases[c].value;
      memcpy(bad + cases[c].at, &v, 8);
    }
    ddh_state_seal(bad, n);
    if (ddh_state_restore(m, e, bad, n, &err) != DDH_ERR_ARG) {
      fail_msg("a state with a bad %s was taken", cases[c].what);
    }
  }
  /* the header's fields: next_break, ready, the time, and a NaN in the state vector */
  for (int c = 0; c < 4; c++) {
    memcpy(bad, buf, n);
    size_t hdr = 6 * sizeof(uint32_t); /* magic, nx, nq, nc, nn, ndrives */
    if (c == 0) {
      int32_t v = 1 << 28;
      memcpy(bad + hdr, &v, 4); /* next_break */
    } else if (c == 1) {
      int32_t v = 7;
      memcpy(bad + hdr + 4, &v, 4); /* ready */
    } else if (c == 2) {
      double v = NAN;
      memcpy(bad + hdr + 8 + 8 + 8, &v, 8); /* t */
    } else {
      double v = NAN;
      memcpy(bad + off_drv + (size_t)m->ndrives * sizeof(ddh_drive_state), &v, 8); /* x[0] */
    }
    ddh_state_seal(bad, n);
    assert_int_equal(ddh_state_restore(m, e, bad, n, &err), DDH_ERR_ARG);
  }
  /* resealed random changes: refused, or taken and stepped from without harm */
  int taken = 0;
  for (int k = 0; k < 300; k++) {
    memcpy(bad, buf, n);
    for (int j = 0; j < 4; j++) {
      rng = rng * 6364136223846793005ull + 1442695040888963407ull;
      bad[(rng >> 33) % n] ^= (unsigned char)(1u + (rng >> 13) % 255u);
    }
    ddh_state_seal(bad, n);
    if (ddh_state_restore(m, e, bad, n, &err) == DDH_OK) {
      taken++;
      ddh_advance(m, e, ddh_time(e) + 0.01, &err); /* may fail; must not crash */
      assert_int_equal(ddh_state_restore(m, e, buf, n, &err), DDH_OK);
    }
  }
  printf("# states: %d saved ones restored; 2000 changed refused by the checksum; resealed "
         "random changes: %d of 300 taken and stepped\n", good, taken);
  free(buf);
  free(bad);
  ddh_data_free(d);
  ddh_data_free(e);
  ddh_model_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_esdirk_tableau),         cmocka_unit_test(test_newton_inverse),
      cmocka_unit_test(test_newton_solve),           cmocka_unit_test(test_closed_loop_accuracy),
      cmocka_unit_test(test_events_exact_motion),    cmocka_unit_test(test_methods_agree),
      cmocka_unit_test(test_tolerance_proportional), cmocka_unit_test(test_no_states),
      cmocka_unit_test(test_jacobian_pattern),       cmocka_unit_test(test_klu),
      cmocka_unit_test(test_state_checks),           cmocka_unit_test(test_held_current_loop),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
