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
  double *rat_t, *rat_peak, *rat_first; /* per rating: time beyond [s], worst value, first
                                           time beyond [s] (NaN: never) */
  double mass0; /* oil mass at reset [kg] */
  double t_last_stats;
  ddh_work w;
  /* the drives' control programs in the loop (control.c) */
  ddh_drive_state *drv; /* one per drive [m->ndrives] */
  /* the fixed-step integrator (sdirk.c) */
  double h_fixed;       /* its step [s] */
  ddh_klu **klu;        /* per block: its sparse LU, or NULL (dense inverse) [nblocks] */
  bool use_klu;         /* some block is factored by KLU */
  double *sd_J;         /* Jacobian on the model's pattern, by columns [jac.nnz] */
  double *sd_Mi;        /* (I - g h J)^-1, block by block, dense [jac.boff[nblocks]] */
  double *sd_sol;       /* solve scratch [nx] */
  int *sd_piv;          /* the inversion's row swaps [nx] */
  double *sd_tmp, *sd_g, *sd_y1, *sd_f1, *sd_y2, *sd_f2, *sd_base, *sd_xprev; /* [nx] */
  double *sd_q1;        /* ledger powers at stage 1 [nq] */
  double sd_gh;         /* g h the inverse was made for */
  bool sd_jac_ok;
  bool sd_fprev_ok;     /* sd_fp holds the derivative at the end of the last step */
  double *sd_fp;        /* [nx] */
  long sd_jac_age;      /* steps since the Jacobian was made */
  double sd_tprev;      /* start of the last step [s] */
  /* the variable-step integrator (esdirk.c); shares sd_J, sd_Mi and scratch */
  bool es_prev;         /* sd_xprev, es_f0 hold a step that ended at (t, x) */
  bool es_fsal;         /* es_K row 0 and es_Q row 0 hold f and the ledger at (t, x) */
  double *es_K;         /* stage derivatives [6 nx] */
  double *es_Q;         /* ledger powers at the stages [6 nq] */
  double *es_f0;        /* derivative at the start of the last step [nx] */
  double *es_y;         /* the stage being solved, then the new state [nx] */
  double *es_ewt;       /* error weights of the step [nx] */
  double *es_g0, *es_g1, *es_ga; /* root functions: at t, at the step's end, scratch [nr] */
  double es_h;          /* next step [s], 0: choose one */
  double es_eprev;      /* error norm of the last accepted step */
  double es_rate;       /* Newton convergence-rate estimate */
};

/* sparse_lu.c: a large block's Newton matrix by SuiteSparse KLU */
ddh_status ddh_klu_create(const ddh_model *m, int block, ddh_klu **out, ddh_error *err);
void ddh_klu_free(ddh_klu *k);
int ddh_klu_factor(ddh_klu *k, const ddh_model *m, const double *J, double gh);
void ddh_klu_solve(ddh_klu *k, const ddh_model *m, double *b);
long ddh_klu_refactors(const ddh_klu *k);
/* blocks above this many states are factored by KLU (solver.linear_solver: auto) */
#define DDH_DENSE_MAX 32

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
