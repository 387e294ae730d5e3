/* data.h - the mutable simulation data (internal): the state, the integrator and the
 * work arrays of one simulation. Made in ddh_data_create, one allocation for all arrays. */
#ifndef DDH_SIM_DATA_H
#define DDH_SIM_DATA_H

#include "internal.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct ddh_data {
  const ddh_model *m;
  /* integrator */
  SUNContext ctx;
  void *cv;
  N_Vector y, atol, ytmp;
  SUNMatrix A;
  SUNLinearSolver LS;
  bool ready;        /* reset done */
  char cverr[512];   /* last integrator message */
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
  double mass0; /* oil mass at reset [kg] */
  double t_last_stats;
  ddh_work w;
};

#endif
