/* fmu.h - one instance of a ddh FMU, shared by the FMI 3.0 and FMI 2.0 entry points
 * (fmi3.c, fmi2.c): the call-sequence state machine, the variables, the simulation. */
#ifndef DDH_FMU_H
#define DDH_FMU_H

#include "internal.h"
#include "sim/data.h"

#include <stdarg.h>

/* the largest start time and horizon [s] (about 32 years): beyond it a step is refused,
 * rather than run for ever or lost in rounding */
#define FMU_TIME_MAX 1e9

enum { FMU_OK, FMU_WARNING, FMU_DISCARD, FMU_ERROR, FMU_FATAL };
enum { ST_INSTANTIATED, ST_INIT, ST_STEP, ST_TERMINATED, ST_ERROR };
/* log categories (modelDescription <LogCategories>) */
enum { CAT_ERROR, CAT_WARNING, CAT_CALLS, CAT_EVENTS, CAT_COUNT };
extern const char *const fmu_categories[CAT_COUNT];

typedef void (*fmu_log_fn)(void *fmu_ctx, int status, const char *category, const char *msg);

typedef struct fmu {
  unsigned magic;
  int fmi; /* 2 or 3 */
  char name[128];
  char resources[1024]; /* resource folder, with a trailing '/' */
  fmu_log_fn log;       /* the entry points' bridge to the importer's logger */
  void *log_ctx;
  bool logging;
  bool cat_on[CAT_COUNT];
  int state;
  bool with_ctrl;
  char *yaml; /* the model, SI */
  ddh_model *m;
  ddh_data *d;
  ddh_var *vars;
  int nvars;
  double *pval;          /* per variable: value set by the importer */
  unsigned char *pset;   /* per variable: 1 if set */
  double *y;             /* output vector */
  double t0, t;          /* start time, current time (importer's clock) [s] */
  bool stop_defined;
  double t_stop;
  int fault_logged;
} fmu;

typedef struct fmu_state {
  unsigned magic;
  size_t size; /* of snapshot */
  double t;
  int state;
  double t0, t_stop; /* the experiment: start and stop times */
  int stop_defined;
  unsigned char *snap;
  double *pval;
  unsigned char *pset;
} fmu_state;

fmu *fmu_new(int fmi, const char *name, const char *token, const char *resources,
             bool logging, fmu_log_fn log, void *log_ctx);
void fmu_free(fmu *f);
void fmu_log(fmu *f, int status, int cat, const char *fmt, ...) __attribute__((format(printf, 4, 5)));
bool fmu_valid(const fmu *f);
int fmu_set_debug_logging(fmu *f, bool on, size_t n, const char *const cats[]);
int fmu_enter_init(fmu *f, bool tol_defined, double tol, double start, bool stop_defined,
                   double stop);
int fmu_exit_init(fmu *f);
int fmu_do_step(fmu *f, double t, double h, double *last);
int fmu_terminate(fmu *f);
int fmu_reset(fmu *f);
int fmu_get_real(fmu *f, const unsigned *vr, size_t n, double *v);
int fmu_set_real(fmu *f, const unsigned *vr, size_t n, const double *v);
int fmu_get_state(fmu *f, fmu_state **s);
int fmu_set_state(fmu *f, const fmu_state *s);
int fmu_free_state(fmu *f, fmu_state **s);
int fmu_state_bytes(fmu *f, const fmu_state *s, size_t *n);
int fmu_serialize(fmu *f, const fmu_state *s, unsigned char *buf, size_t n);
int fmu_deserialize(fmu *f, const unsigned char *buf, size_t n, fmu_state **s);
/* a function of an interface this FMU does not provide */
int fmu_unsupported(fmu *f, const char *function);
/* guard: f valid and in one of the allowed states (bit mask 1 << ST_*) */
bool fmu_in(fmu *f, unsigned allowed, const char *function);

#endif
