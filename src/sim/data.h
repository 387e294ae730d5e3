/* data.h - the mutable simulation data (internal): the state, the integrator and the
 * work arrays of one simulation. Made in ddh_data_create, one allocation for all arrays. */
#ifndef DDH_SIM_DATA_H
#define DDH_SIM_DATA_H

#include "internal.h"

#include <stdint.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

typedef struct ddh_klu ddh_klu;

/* The Newton machinery of the one-step implicit integrators (newton.c), with the stage
 * scratch both use: the Jacobian on the model's pattern, the Newton matrix's inverse (or
 * KLU factors) by blocks, and the state the iteration keeps between steps. */
typedef struct ddh_newton {
  double *J;       /* Jacobian on the model's pattern, by columns [jac.nnz] */
  double *Mi;      /* (I - g h J)^-1, block by block, dense (newton.c: by rows, or by
                      columns in large blocks) [jac.boff[nblocks]] */
  double *sol;     /* solve scratch [nx] */
  double *gb;      /* solve scratch: a block's part of the right-hand side [nx] */
  int *piv;        /* the inversion's row swaps [nx] */
  double *tmp, *g; /* [nx] */
  double *expl;    /* per state: 1 where its row of g h J is negligible (a non-stiff state,
                      whose converged stage value is taken explicitly) [nx] */
  double *y1, *f1, *y2, *f2, *base; /* stage scratch [nx] */
  ddh_klu **klu;   /* per block: its sparse LU, or NULL (dense inverse) [nblocks] */
  bool use_klu;    /* some block is factored by KLU */
  double gh;       /* g h the inverse was made for */
  bool jac_ok;
  long jac_age;    /* steps since the Jacobian was made */
} ddh_newton;

/* The fixed-step integrator's own (sdirk.c) */
typedef struct ddh_sdirk {
  double h;       /* its step [s] */
  double *fp;     /* the derivative at the end of the last step [nx] */
  bool fprev_ok;  /* fp holds it */
  double *q1;     /* ledger powers at stage 1 [nq] */
} ddh_sdirk;

/* The variable-step integrator's own (esdirk.c) */
typedef struct ddh_esdirk {
  bool prev;      /* xprev and f0 hold a step that ended at (t, x) */
  bool fsal;      /* K row 0 and Q row 0 hold f and the ledger at (t, x) */
  double *K;      /* stage derivatives [6 nx] */
  double *Q;      /* ledger powers at the stages [6 nq] */
  double *f0;     /* derivative at the start of the last step [nx] */
  double *y;      /* the stage being solved, then the new state [nx] */
  double *ewt;    /* error weights of the step [nx] */
  double *g0, *g1, *ga; /* root functions: at t, at the step's end, scratch [nr] */
  double h;       /* next step [s], 0: choose one */
  double eprev;   /* error norm of the last accepted step */
  double rate;    /* Newton convergence-rate estimate */
} ddh_esdirk;

/* An integrator behind one interface: esdirk.c (the default), sdirk.c (fixed step, with
 * drives in the loop), cvode.c (BDF). The run loop (solver.c) stops every integrator at
 * each breakpoint, drive sample, output time it cannot interpolate and the end. */
typedef struct ddh_integrator {
  int method; /* DDH_METHOD_* */
  /* its workspace, at ddh_data_create (NULL: it needs none beyond the data's arrays) */
  ddh_status (*create)(ddh_data *d, ddh_error *err);
  void (*destroy)(ddh_data *d);
  /* its start at (0, x0), after the run's common reset */
  ddh_status (*reset)(ddh_data *d, ddh_error *err);
  /* one step from (d->t, d->x) toward tstop, ending on it when it gets there; the ledger
   * d->xq integrated with it. at_break: the inputs may jump at tstop */
  ddh_status (*step)(ddh_data *d, double tstop, bool at_break, ddh_error *err);
  /* the state at ts within the last step */
  ddh_status (*interp)(ddh_data *d, double ts, double *out, ddh_error *err);
  /* the inputs may have changed at d->t (a drive's sample, the caller); NULL: nothing kept */
  void (*inputs_changed)(ddh_data *d);
  /* after a snapshot restored (t, x): forget what is not part of it */
  ddh_status (*restart)(ddh_data *d, ddh_error *err);
  /* counters it keeps itself, added into s (NULL: d->acc has them all) */
  void (*stats)(const ddh_data *d, ddh_solver_stats *s);
} ddh_integrator;
extern const ddh_integrator ddh_integrator_esdirk, ddh_integrator_sdirk, ddh_integrator_cvode;
const ddh_integrator *ddh_integrator_of(const ddh_model *m);

struct ddh_data {
  const ddh_model *m;
  const ddh_integrator *ig; /* this run's integrator, from the model's solver section */
  /* CVODE's workspace (cvode.c): made only when the model's method is bdf */
  SUNContext ctx;
  void *cv;
  N_Vector y, atol, ytmp;
  SUNMatrix A;
  SUNLinearSolver LS;
  bool ready;        /* reset done */
  char cverr[512];   /* last integrator message */
  bool cv_reinit;    /* the last step ended on a breakpoint: restart before the next */
  /* run */
  double t, t_end, every, rtol, max_step;
  long next_k;       /* next output sample is next_k * every */
  int next_break;    /* index into m->breaks */
  ddh_sample_fn fn;
  void *user;
  ddh_solver_stats acc; /* counters accumulated over re-initializations */
  double wall0;
  /* arrays (one block) */
  double *x;    /* state [nx] (the N_Vector y wraps it) */
  double *xq;   /* quadratures [nq] */
  double *xs;   /* interpolated state at an output time [nx] */
  double *dx;   /* derivative scratch [nx] */
  double *qds;  /* quadrature-derivative scratch [nq] */
  double *qprev; /* ledger powers at the end of the last step [nq] */
  double *qmid;  /* ledger powers at the middle of the current step [nq] */
  double *yout; /* outputs [nyall] */
  double *e0;   /* stored energy of each component at reset [ncomps] */
  double *pmin, *pmax, *cav; /* per node */
  double *air;               /* per node: time below the fluid's air-release pressure [s] */
  double *ds;     /* the sampled controllers' discrete state [m->nds] */
  double *samp_k; /* per sampled controller: the index of its next sample [m->nsamplers] */
  double *rat_t, *rat_peak, *rat_first; /* per rating: time beyond [s], worst value, first
                                           time beyond [s] (NaN: never) */
  double mass0; /* oil mass at reset [kg] */
  double t_last_stats;
  ddh_work w;
  /* the drives' control programs in the loop (control.c) */
  ddh_drive_state *drv; /* one per drive [m->ndrives] */
  /* the last step, for interpolation (the one-step integrators) */
  double *xprev;        /* its start state [nx] */
  double tprev;         /* its start [s] */
  /* the integrators' workspaces: CVODE's above, the one-step methods' here */
  ddh_newton nw;
  ddh_sdirk sd;
  ddh_esdirk es;
};

/* sparse_lu.c: a large block's Newton matrix by SuiteSparse KLU */
ddh_status ddh_klu_create(const ddh_model *m, int block, ddh_klu **out, ddh_error *err);
void ddh_klu_free(ddh_klu *k);
int ddh_klu_factor(ddh_klu *k, const ddh_model *m, const double *J, double gh);
void ddh_klu_solve(ddh_klu *k, const ddh_model *m, double *b);
long ddh_klu_refactors(const ddh_klu *k);
/* blocks above this many states are factored by KLU (solver.linear_solver: auto): the
 * fixed-step method makes its Newton matrix anew only with its Jacobian, so its solves
 * (the dense inverse's product) weigh most (the zonal excavator's 45 and 48 states: dense
 * 4-5 % faster; five prototype2 units on a bus, 51: KLU 4 %); the variable-step one makes
 * it at nearly every step (prototype2's 10 states: dense 16 % faster; the LS excavator's
 * 26: KLU 7 %) */
#define DDH_DENSE_MAX 48
#define DDH_DENSE_MAX_VARIABLE 20

void ddh_ctrl_reset(const ddh_model *m, ddh_data *d);
/* newton.c: shared by the one-step implicit integrators */
int ddh_nw_rhs(ddh_data *d, double t, const double *x, double *f, double *q);
int ddh_nw_correct(ddh_data *d, double t, double gh, const double *base, double *Y, double *f,
                   double *q);
int ddh_nw_jacobian(ddh_data *d, double t, const double *x, const double *f0);
int ddh_nw_invert(int n, double gh, const double *J, double *inv, int *piv);
int ddh_nw_factor(ddh_data *d, double gh);
void ddh_nw_solve(const ddh_data *d, double *b);
/* the Newton machinery's state, forgotten (a reset, a restored snapshot) */
void ddh_nw_forget(ddh_data *d);
void ddh_esdirk_tableau(const double **c, const double **a, const double **b,
                        const double **bhat, int *stages);
void ddh_ctrl_sample(const ddh_model *m, ddh_data *d, int k, double t);

#endif
