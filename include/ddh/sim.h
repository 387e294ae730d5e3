/* sim.h - simulation data, runs, outputs and the energy ledger.
 * A ddh_data holds all mutable state of one simulation of one model (one allocation,
 * plus the integrator's own memory, both made at creation; nothing allocates while
 * stepping). Output channels are named "<name>.<quantity>_<unit>" in SI. */
#ifndef DDH_SIM_H
#define DDH_SIM_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

typedef struct ddh_data ddh_data;

typedef struct ddh_run_opts {
  double rtol;     /* relative tolerance (0: model's solver.rtol, default 1e-6) */
  double every;    /* output interval [s] (0: model's scenario.output_interval) */
  double t_end;    /* end time [s] (0: scenario duration) */
  double max_step; /* largest integrator step [s] (0: model's solver.max_step) */
} ddh_run_opts;

ddh_status ddh_data_create(const ddh_model *m, ddh_data **out, ddh_error *err);
void ddh_data_free(ddh_data *d);

/* Put the simulation at its initial state (t = 0) with the given options. */
ddh_status ddh_reset(const ddh_model *m, ddh_data *d, const ddh_run_opts *opts,
                     ddh_error *err);
/* Integrate to time t (>= current time). Output samples fall due on the way; they are
 * delivered through the callback given to ddh_simulate, or ignored here. */
ddh_status ddh_advance(const ddh_model *m, ddh_data *d, double t, ddh_error *err);
double ddh_time(const ddh_data *d);

/* Called at every output time with the output vector (ddh_output_count values).
 * Return non-zero to stop the run (DDH_ERR_ABORTED). */
typedef int (*ddh_sample_fn)(void *user, double t, const double *y, int ny);
/* reset + advance to the end, sampling every opts->every and at the end (when the interval
 * does not divide the run, its last sample is the end time). A run of more than
 * DDH_MAX_ROWS samples, or of more than DDH_MAX_FIXED_STEPS fixed steps, is refused before
 * it starts (DDH_ERR_RANGE). */
#define DDH_MAX_ROWS 1e8
/* the relative tolerance's range, for solver.rtol, --rtol and ddh_run_opts alike */
#define DDH_RTOL_MIN 1e-12
#define DDH_RTOL_MAX 0.1
#define DDH_MAX_FIXED_STEPS 1e10
ddh_status ddh_simulate(const ddh_model *m, ddh_data *d, const ddh_run_opts *opts,
                        ddh_sample_fn fn, void *user, ddh_error *err);

/* A sample callback that keeps every sample in memory: pass it to ddh_simulate with a
 * zeroed ddh_samples as user. Out of memory stops the run (DDH_ERR_ABORTED, failed = 1). */
typedef struct ddh_samples {
  long rows, cap; /* rows held, and room for */
  int ny;         /* outputs per row (set by the first sample) */
  double *y;      /* rows x (ny + 1), row-major: t, then the outputs (ddh_samples_free) */
  int failed;
} ddh_samples;
int ddh_samples_store(void *samples, double t, const double *y, int ny);
void ddh_samples_free(ddh_samples *s); /* and zero it for reuse */

/* --- Inputs (override the scenario while not NaN) --- */
/* motor speed reference [rad/s] or torque reference [N m] of a pmsm component. */
ddh_status ddh_set_input(const ddh_model *m, ddh_data *d, const char *key, double value);

/* --- Outputs --- */
int ddh_output_count(const ddh_model *m);
const char *ddh_output_name(const ddh_model *m, int i); /* e.g. "line_b.p_Pa" */
int ddh_output_index(const ddh_model *m, const char *name); /* -1 if absent */
const char *ddh_output_unit(const ddh_model *m, int i); /* SI unit, UDUNITS syntax: "m3/s" */
/* Evaluate all outputs at the current time into y[ddh_output_count]. */
ddh_status ddh_outputs(const ddh_model *m, ddh_data *d, double *y);

/* --- Run summary --- */
typedef struct ddh_solver_stats {
  long steps, rhs_evals, jac_evals, lin_rhs_evals, err_test_fails, nonlin_fails;
  long events, reinits;
  double wall_s;
  int method;        /* the integrator of this run: DDH_METHOD_* */
  double fixed_step; /* the fixed-step method's step [s]; NaN for a variable-step one */
} ddh_solver_stats;
enum { DDH_METHOD_BDF = 1, DDH_METHOD_SDIRK = 2, DDH_METHOD_ESDIRK = 3 };
/* the name of a DDH_METHOD_* as solver.method spells it ("?" for another value) */
const char *ddh_method_name(int method);
ddh_status ddh_solver_stats_get(const ddh_data *d, ddh_solver_stats *s);
/* Pressure statistics of node i over the run so far (taken at every internal step). */
ddh_status ddh_node_stats(const ddh_model *m, const ddh_data *d, int i, double *p_min,
                          double *p_max, double *p_final, double *cavitation_s);
/* Time node i spent below the fluid's air_release_pressure [s] (NaN: no such node). */
double ddh_node_air_release_s(const ddh_model *m, const ddh_data *d, int i);
/* The components' datasheet ratings (a pump's max_pressure and min_inlet_pressure, an
 * accumulator's or cylinder's max_pressure when given), watched at every internal step. */
typedef struct ddh_rating_stat {
  const char *component, *name, *unit; /* "p1", "max_pressure", "Pa" */
  int above;          /* 1: exceeded above the limit, 0: below it */
  double limit;       /* NaN: not rated */
  double worst;       /* the highest (above) or lowest value of the run */
  double time_beyond; /* [s] */
  double first;       /* first time beyond [s], NaN: never */
} ddh_rating_stat;
int ddh_rating_count(const ddh_model *m);
ddh_status ddh_rating_get(const ddh_model *m, const ddh_data *d, int k, ddh_rating_stat *out);
/* Total oil mass in the circuit [kg] (nodes, chambers, accumulators, minus what left
 * through tanks), at the current state. Conserved by construction of the equations. */
double ddh_oil_mass(const ddh_model *m, ddh_data *d);

/* --- Energy ledger [J], integrated since reset --- */
typedef struct ddh_energy {
  double electrical_in;    /* drawn from the DC bus */
  double regenerated;      /* returned to the DC bus */
  double shaft;            /* net mechanical work of the motors on their shafts */
  double hydraulic;        /* net hydraulic work on the cylinder pistons */
  double potential_change; /* change of the loads' potential energy */
  double stored_change;    /* change of all stored energy (potential, kinetic, gas,
                              magnetic, fluid compression, ambient) */
  double boundary;         /* energy that left across the model's boundary: through tanks
                              (p*Q), as work against external forces and extra mass on a
                              payload, and the kinetic energy of mass taken off a moving rod
                              (negative: brought in) */
  double losses;           /* sum of all losses */
  double residual;         /* electrical_in + fuel - regenerated - losses - stored_change -
                              boundary */
  double fuel;             /* the fuel's energy at its lower heating value (engines) */
} ddh_energy;
ddh_status ddh_energy_get(const ddh_model *m, ddh_data *d, ddh_energy *e);
/* Itemised ledger: losses and stores per component, named "p1.leakage", ... */
int ddh_energy_item_count(const ddh_model *m);
const char *ddh_energy_item_name(const ddh_model *m, int i);
const char *ddh_energy_item_kind(const ddh_model *m, int i); /* "loss", "store", ... */
double ddh_energy_item_value(const ddh_model *m, const ddh_data *d, int i);

/* --- The drives' control programs in the loop (components of type drive, or the
 * controller: section; see docs/controller.md) --- */
typedef struct ddh_ctrl_status {
  int active;             /* 1 if the model runs the controller */
  int mode;               /* ddhc_mode now: 0 off, 1 position, 2 velocity, 3 pressure,
                             4 homing, 5 safe, 6 balancing, 7 warming up */
  int fault;              /* first latched fault (ddhc_fault), 0 none */
  const char *fault_name; /* its name, "none" */
  unsigned faults;        /* every latched fault, bit (1 << fault) */
  double t_detect;        /* when the first fault latched [s], NaN: none */
  double x_detect;        /* the true cylinder position then [m], NaN: none */
  int homings;            /* homings done by the sensorless estimator */
  double drift;           /* its estimate minus the stop at the last homing [m] */
  double x_sensorless;    /* its estimate now [m] */
  int balances;           /* balancings of the closed circuit done (balance_valve) */
  /* a cold start's warm-up (mode 7; NaN: none): when it began [s], how long it took [s]
   * (until now while it lasts), the motor's net electrical energy over it [J], and the oil
   * temperature at its start and end [K] */
  double warmup_start, warmup_s, warmup_J, warmup_from_K, warmup_to_K;
} ddh_ctrl_status;
/* the first drive's status (active = 0 when the model has none) */
ddh_status ddh_ctrl_status_get(const ddh_model *m, const ddh_data *d, ddh_ctrl_status *s);
int ddh_drive_count(const ddh_model *m);
const char *ddh_drive_name(const ddh_model *m, int i); /* "controller" for the section's */
ddh_status ddh_drive_status_get(const ddh_model *m, const ddh_data *d, int i, ddh_ctrl_status *s);

/* --- Snapshots of a running simulation (FMU states, rollback) ---
 * The whole mutable state of a simulation as bytes, position-independent: restore it
 * into the same ddh_data, or another one made for the same model and reset with the same
 * options. The multistep integrator restarts at a restored time (as at a breakpoint).
 * A state is checked before anything of it is taken (a checksum over its bytes, then every
 * count, index, flag and number in its range); ddh_state_check does only that. A drive's
 * settings always come from the model, never from the bytes. */
size_t ddh_state_size(const ddh_model *m);
ddh_status ddh_state_save(const ddh_model *m, const ddh_data *d, void *buf, size_t size);
ddh_status ddh_state_check(const ddh_model *m, const void *buf, size_t size, ddh_error *err);
ddh_status ddh_state_restore(const ddh_model *m, ddh_data *d, const void *buf, size_t size,
                             ddh_error *err);

/* --- Writers (write to a temporary file and rename: never a half-written file) --- */
typedef struct ddh_csv ddh_csv;
ddh_status ddh_csv_open(const ddh_model *m, const char *path, ddh_csv **out, ddh_error *err);
ddh_status ddh_csv_row(ddh_csv *w, double t, const double *y);
ddh_status ddh_csv_commit(ddh_csv *w, ddh_error *err); /* rename into place and free */
void ddh_csv_abort(ddh_csv *w);                        /* remove temporary and free */
/* The same as a MATLAB MAT-file (level 5): time_s and one [n x 1] variable per channel,
 * named as a MATLAB identifier ("line_a.p_Pa" -> line_a_p_Pa); `channels`, a struct of
 * cells name, variable, unit; and `summary`, the run's JSON summary as a struct. The rows
 * are kept in memory until commit, which takes the run's data for the summary (NULL: no
 * summary). */
typedef struct ddh_mat ddh_mat;
ddh_status ddh_mat_open(const ddh_model *m, const char *path, ddh_mat **out, ddh_error *err);
ddh_status ddh_mat_row(ddh_mat *w, double t, const double *y);
ddh_status ddh_mat_commit(ddh_mat *w, ddh_data *d, ddh_error *err);
void ddh_mat_abort(ddh_mat *w);
/* JSON summary of the run (final state, node pressures, energy, solver). */
ddh_status ddh_summary_json(const ddh_model *m, ddh_data *d, FILE *f);
/* The same as a string (malloc'd: free it with ddh_free); NULL when out of memory. */
char *ddh_summary_json_string(const ddh_model *m, ddh_data *d);
/* Free what a ddh call returned for the caller to free (NULL: a no-op). */
void ddh_free(void *p);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
