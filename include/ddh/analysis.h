/* analysis.h - the seed paper's analyses as library calls.
 * Leakage-line cases (the paper's section 3): where to connect the pumps' external leakage
 * lines of a two-pump DDH, analytically (its volume balances, eqs 1-25) and by simulation
 * (drain-line pressures against the pumps' limits). */
#ifndef DDH_ANALYSIS_H
#define DDH_ANALYSIS_H

#ifdef __cplusplus
extern "C" {
#endif
/* what a public header declares is libddh's interface: the only symbols it exports */
#pragma GCC visibility push(default)

/* The DDH as the paper's analysis sees it, found in a compiled model: one cylinder; pump
 * P1 between line A and the cap side C; pump P2 between the rod side B and line A. */
typedef struct ddh_ddh_topology {
  int p1, p2, cylinder;            /* component indices */
  int node_a, node_b, node_c;      /* node indices */
  double stroke;                   /* l [m] */
  double a1;                       /* piston area A1 [m^2] */
  double ra;                       /* R_A = A3/A1 [-] */
  double rq;                       /* R_Q = D2/D1 [-] */
} ddh_ddh_topology;
ddh_status ddh_ddh_find(const ddh_model *m, ddh_ddh_topology *t, ddh_error *err);
/* The same for the named cylinder of a machine (NULL: the model's only one): its DDH unit. */
ddh_status ddh_ddh_find_cylinder(const ddh_model *m, const char *cylinder, ddh_ddh_topology *t,
                                 ddh_error *err);

/* The four cases: which line each pump's drain goes to (0 = line A, 1 = line B). */
#define DDH_LEAKAGE_CASES 4
extern const char *const ddh_leakage_case_name[DDH_LEAKAGE_CASES]; /* "I" .. "IV" */
extern const int ddh_leakage_case_drain[DDH_LEAKAGE_CASES][2];     /* [case][P1, P2] */

/* Volume accumulated on the rod side B over a full-stroke lift and lowering [m^3] at
 * volumetric efficiency eta (speed-proportional leakage, as in the paper). */
typedef struct ddh_leakage_volumes {
  double up, down, total;
} ddh_leakage_volumes;
ddh_leakage_volumes ddh_leakage_analytic(const ddh_ddh_topology *t, int which_case, double eta);

/* One simulated case: the model with the drains re-routed, over its scenario. */
typedef struct ddh_leakage_pump {
  double p_peak;        /* highest drain-line pressure above ambient [Pa] */
  double p_mean;        /* time-averaged drain-line pressure above ambient [Pa] */
  double t_above;       /* time above drain_limit [s] */
  double t_above_short; /* time above drain_limit_short [s] */
  double t_above_longest; /* longest stretch above drain_limit [s] */
  double limit, limit_short; /* the pump's limits (gauge) [Pa] */
} ddh_leakage_pump;
#define DDH_LEAKAGE_MAX_CYCLES 50
typedef struct ddh_leakage_run {
  ddh_leakage_pump pump[2];  /* P1, P2 */
  double drift_a, drift_b;   /* pressure change of lines A and B over the cycle [Pa] */
  double dv_up, dv_down;     /* oil gained by line B (its accumulator and lines, not the rod
                                chamber) while lifting, lowering [m^3]: the paper's dV */
  double stroke_up, stroke_down; /* [m], of the first cycle */
  int cycles;                /* the scenario repeated this many times */
  double drift_a_cycle[DDH_LEAKAGE_MAX_CYCLES]; /* line A's pressure change per cycle [Pa] */
  double drift_b_cycle[DDH_LEAKAGE_MAX_CYCLES];
  int stable;                /* 1: the last cycle's drifts are small (within 2 kPa, or 30 %
                                of the first cycle's), 0: the lines still climb, -1: one
                                cycle cannot tell */
  int ok;                    /* 1: both drains within their limits */
  char reason[200];          /* why not, or "within limits" */
} ddh_leakage_run;
/* Load `path` with the overrides, re-route the drains as in `which_case` and simulate
 * (one cycle of the scenario; a drain above its continuous limit for more than 5 s in one
 * stretch fails as its mean above the limit does). */
ddh_status ddh_leakage_simulate(const char *path, const char *const *sets, int nsets,
                                int which_case, ddh_leakage_run *out, ddh_error *err);
/* The same over `cycles` repetitions of the scenario (its speed, torque and command tables
 * repeated, the state carried on), judging durable operation: the mean over all cycles,
 * the short-term peak, no stretch above the continuous limit longer than max_over [s], and
 * the per-cycle drift of lines A and B. */
ddh_status ddh_leakage_simulate_cycles(const char *path, const char *const *sets, int nsets,
                                       int which_case, int cycles, double max_over,
                                       ddh_leakage_run *out, ddh_error *err);
/* The same for the DDH unit of the named cylinder of a machine (NULL: the model's only one);
 * only that unit's drains are re-routed. */
ddh_status ddh_leakage_simulate_unit(const char *path, const char *const *sets, int nsets,
                                     const char *cylinder, int which_case, int cycles,
                                     double max_over, ddh_leakage_run *out, ddh_error *err);

/* --- Energy audit (the paper's section 6, eqs 26-29, and its Sankey diagram, Fig 14) --- */
enum { DDH_PHASE_LIFT, DDH_PHASE_LOWER, DDH_PHASE_HOLD, DDH_PHASE_TOTAL, DDH_PHASES };
extern const char *const ddh_phase_name[DDH_PHASES]; /* "lift", "lower", "hold", "total" */
enum {
  DDH_LOSS_MACHINE,     /* electrical machine: copper, iron, bearing friction */
  DDH_LOSS_CONVERTER,   /* frequency converter */
  DDH_LOSS_PUMP_VOL,    /* pump leakage (volumetric) */
  DDH_LOSS_PUMP_HM,     /* pump hydro-mechanical friction, gearbox */
  DDH_LOSS_CYLINDER,    /* cylinder friction, leakage, end stops */
  DDH_LOSS_THROTTLING,  /* orifices, hoses, check valves */
  DDH_LOSS_RELIEF,      /* relief valves */
  DDH_LOSS_ACCUMULATOR, /* accumulators */
  DDH_LOSS_SUPPLY,      /* electrical supply: sources' resistance, cables, DC/DC converters */
  DDH_LOSS_STORAGE,     /* batteries' and supercapacitors' internal resistances */
  DDH_LOSS_BRAKE,       /* brake choppers' resistors: regenerated energy nothing stored */
  DDH_LOSS_ENGINE,      /* engines: combustion and friction */
  DDH_LOSS_VALVE,       /* directional valves' metering edges (a load-sensing block) */
  DDH_LOSS_COMPENSATOR, /* pressure compensators */
  DDH_LOSS_MECHANICAL,  /* the machine's own bearings: a swing's slewing ring */
  DDH_LOSS_GROUPS
};
extern const char *const ddh_loss_group_name[DDH_LOSS_GROUPS];

typedef struct ddh_audit_phase {
  double duration;     /* time spent in the phase [s] */
  double travel;       /* piston travel, signed [m] */
  double e_electrical; /* net energy into the motor terminals [J] (NaN: not measured) */
  double e_dc_in;      /* drawn from the DC bus [J] (NaN: not known) */
  double e_regen;      /* returned to the DC bus [J] (NaN: not known) */
  double e_mech;       /* E_mech = integral of T Omega (eq 28) [J] */
  double e_hydr;       /* E_hydr = integral of p v_c A, gauge pressures (eq 29) [J] */
  double e_pot;        /* E_pot = m g dH (eq 27) [J] */
  double loss[DDH_LOSS_GROUPS]; /* [J] (NaN: not known from measurements) */
  double other;        /* energy stored meanwhile (accumulators, fluid, kinetic) [J] */
  double eff_total;    /* lifting: E_pot / input; lowering: returned / released (NaN) */
  double eff_machine;  /* E_mech / E_electrical (motoring) or its inverse (generating) */
  double eff_hydromech;/* E_pot / E_mech (lifting) or E_mech / E_pot (lowering) */
} ddh_audit_phase;

typedef struct ddh_audit {
  ddh_audit_phase ph[DDH_PHASES];
  int simulated; /* 1: from a simulation's ledger, 0: from a measured series */
  int cylinder;  /* simulated: the cylinder whose motion sets the phases (component index) */
  int zone;      /* simulated: the zone audited (ddh_component_zone), -1: the whole model */
} ddh_audit;

/* Simulate the model's scenario and audit it, phase by phase: a sample interval belongs to
 * lift or lower when the piston moves faster than v_threshold [m/s] up or down. */
ddh_status ddh_audit_simulate(const ddh_model *m, const ddh_run_opts *opts, double v_threshold,
                              ddh_audit *out, ddh_error *err);
/* The same for one zone of a machine: the cylinder named (NULL: the model's only one) sets
 * the phases, and the ledger is that of its zone's components, supplied by the DC power
 * its converters draw from the bus and return to it. A model of one zone is audited whole
 * (its source and bus included), as ddh_audit_simulate does. */
ddh_status ddh_audit_simulate_zone(const ddh_model *m, const ddh_run_opts *opts,
                                   double v_threshold, const char *cylinder, ddh_audit *out,
                                   ddh_error *err);

/* One run of a model's work cycle summed up for a comparison of machines (ddh compare,
 * docs/compare.md): the energy from its sources, the losses by group, and per cylinder the
 * hydraulic work (force times velocity) it took and returned and its error against the
 * reference of what positions it (a drive, an operator). Sampled at the output interval
 * (opts->every), where the ledger is read exactly. */
typedef struct ddh_cycle_cyl {
  int cylinder;             /* component index (a cylinder, or a rotary actuator: a swing) */
  int tracker;              /* what positions it (component index), 0 with err NaN: nothing */
  int rotary;               /* 1: a rotary actuator; its figures in rad, N m, rad/s */
  double stroke;            /* [m]; a rotary actuator's: its reference's span [rad] (NaN:
                               nothing positions it) */
  double took, returned;    /* hydraulic work into it while positive, out of it while
                               negative (a rotary one's: the work of the torque turning
                               it) [J] */
  double peak_power;        /* largest hydraulic power into it [W] */
  double peak_speed;        /* largest |velocity| [m/s] ([rad/s]) */
  double ref_speed;         /* largest |speed| of its reference between samples (NaN:
                               nothing positions it) [m/s] ([rad/s]) */
  double pos_min, pos_max;  /* the range of its position [m] ([rad]) */
  double err_max, err_rms;  /* position against its reference [m] ([rad]), NaN: nothing
                               positions it */
} ddh_cycle_cyl;
typedef struct ddh_cycle_motor {
  int motor;                /* component index (an electrical machine) */
  double peak_torque;       /* largest |electromagnetic torque| [N m] */
  double rms_torque;        /* its RMS over the cycle (the winding's heating) [N m] */
  double peak_speed;        /* largest |speed| [rad/s] */
  double peak_power;        /* largest |torque x speed| [W] */
} ddh_cycle_motor;
typedef struct ddh_cycle {
  double duration;                  /* [s] */
  double source;                    /* from the sources: fuel + electrical_in - regenerated [J] */
  double delivered;                 /* what they delivered to the machine: source less the
                                       engines' and the stores' own losses [J] */
  double fuel, fuel_volume;         /* fuel at its lower heating value [J], its volume [m3] */
  double electrical_in, regenerated; /* out of and back into the electrical supplies [J] */
  double peak_source_power;         /* largest mean power of the sources over an interval [W] */
  double potential, stored, boundary, residual; /* the ledger's [J] */
  double loss[DDH_LOSS_GROUPS];     /* [J] */
  int ncyl;
  ddh_cycle_cyl *cyl;               /* [ncyl], in the model's order */
  int nmotor;
  ddh_cycle_motor *motor;           /* [nmotor], in the model's order */
  double *p_min, *p_max;            /* [nodes]: each node's extremes over the run (its
                                       pressure, voltage, speed or temperature, SI) */
  int nt;
  double *t, *source_t;             /* [nt]: the samples' times [s], the source energy then [J] */
  double *demand_t;                 /* [nt]: the electrical machines' draw from their DC supply
                                       then, the sum of the outputs *.dc_power_W [W] */
} ddh_cycle;
ddh_status ddh_cycle_run(const ddh_model *m, const ddh_run_opts *opts, ddh_cycle *out,
                         ddh_error *err);
void ddh_cycle_free(ddh_cycle *c);

/* The energy of a whole machine over its scenario: each zone's draw from and return to the
 * DC bus with its losses by group and its stored change, what sits on no zone (the bus,
 * its stores and sources) likewise, and the regenerated energy that other zones used at
 * once (netted per output interval). */
typedef struct ddh_machine_zone {
  int cylinder;                 /* its first actuator (component index: a cylinder, or a
                                   swing), -1: none */
  double dc_in, dc_out;         /* drawn from and returned to the bus [J] */
  double loss[DDH_LOSS_GROUPS]; /* [J] */
  double stored;                /* change of what it stores (oil, gas, kinetic, potential) [J] */
} ddh_machine_zone;
typedef struct ddh_machine_audit {
  double duration;              /* [s] */
  double interval;              /* the netting interval: the output interval [s] */
  int nzones;
  ddh_machine_zone *zone;       /* [nzones] (owned: ddh_machine_audit_free) */
  double electrical;            /* the electrical supplies' output (batteries, sources) [J] */
  double taken_back;            /* what they took back [J] */
  double fuel;                  /* fuel energy at its lower heating value [J] */
  double fuel_mass, fuel_volume; /* [kg], [m^3] (NaN: no engine) */
  double bus_loss[DDH_LOSS_GROUPS]; /* of what sits on no zone [J] */
  double bus_stored;            /* their stored change: DC links, supercapacitors, RC pairs [J] */
  double mech_stored;           /* the mechanisms' on no zone (an excavator's front, which its
                                   units move together): potential and kinetic [J] */
  double mech_boundary;         /* their work against outside forces (the soil) [J] */
  double soc0, soc1;            /* the batteries' SOC at start and end, summed (NaN: none) */
  double regenerated;           /* returned to the bus by all zones [J] */
  double reused;                /* of that, drawn at once by other zones [J] */
  double retaken;               /* of that, drawn again by the same zone within an interval [J] */
  double supplied;              /* electrical + fuel [J] */
  double residual;              /* the machine's ledger residual [J] */
} ddh_machine_audit;
ddh_status ddh_machine_audit_simulate(const ddh_model *m, const ddh_run_opts *opts,
                                      ddh_machine_audit *out, ddh_error *err);
void ddh_machine_audit_free(ddh_machine_audit *a);

/* --- Thermal equilibrium of a duty cycle (docs/thermal.md) --- */
typedef struct ddh_thermal_opts {
  int max_cycles;  /* at most this many cycles (default 2000) */
  double max_time; /* and at most this much simulated time [s] (0: no limit) */
  double rate;     /* settled when no node changes faster than this [K/s] (1 K/h) */
  double limit;    /* the oil's temperature limit that the cooling power holds [K] */
  /* a model without a thermal network: its lumped oil (0: the defaults) */
  double ambient;       /* the air [K] (20 degC) */
  double conductance;   /* oil to air [W/K] (3 W/K) */
  double heat_capacity; /* the oil's and what warms with it [J/K] (oil mass x c_p) */
} ddh_thermal_opts;
typedef struct ddh_thermal_node {
  const char *name;   /* the thermal node (points into name_buf) */
  double t_start;     /* at t = 0 [K] */
  double t_end;       /* at the end of the last cycle run [K] */
  double t_eq;        /* the equilibrium: t_end and what is left of its rise [K] */
  double t95;         /* when it had covered 95 % of its rise [s] (NaN: not within the run) */
  char name_buf[64];
} ddh_thermal_node;
typedef struct ddh_thermal_result {
  int cycles;               /* cycles run */
  int settled;              /* 1: no node changed faster than the rate at the end */
  double cycle, time;       /* one cycle, and all of them [s] */
  int nnodes;               /* thermal nodes with a heat capacity */
  ddh_thermal_node *node;   /* [nnodes] (owned: ddh_thermal_result_free) */
  double *trace;            /* (cycles + 1) x nnodes: the temperatures at t = 0 and at the
                               end of every cycle [K] (owned) */
  int oil;                  /* index into node[] of the oil's node (the one the most
                               hydraulic nodes name), -1 if none */
  double ambient;           /* the mean temperature of the held thermal nodes [K] (NaN) */
  double loss_power;        /* mean loss power over the last cycle [W] */
  double oil_heat;          /* of it, what the losses put into the oil's node [W] */
  double limit;             /* the oil's limit [K] */
  double cooling;           /* cooling power that holds the oil at the limit [W] (0: it
                               stays below) */
  int method;               /* 0: transient (the model's network, cycles simulated); 1:
                               lumped (no network: one oil node, the equilibrium from cycles
                               run at fixed oil temperatures, its first-order approach) */
  int runs;                 /* lumped: the cycles simulated */
  double conductance, heat_capacity; /* lumped: G [W/K] and C [J/K] used */
} ddh_thermal_result;
/* Repeat the model's scenario (scenario.repeat) until its thermal nodes settle or a limit
 * comes (opts NULL: 2000 cycles, 1 K/h, 60 degC). A model without a thermal node gets the
 * lumped estimate (method 1, docs/thermal.md). */
ddh_status ddh_thermal_simulate(const char *path, const char *const *sets, int nsets,
                                const ddh_thermal_opts *opts, ddh_thermal_result *out,
                                ddh_error *err);
void ddh_thermal_result_free(ddh_thermal_result *r);

/* A measured series, SI, absolute time [s]; pointers may be NULL where not measured
 * (torque and speed, position and p_cap are required). */
typedef struct ddh_series {
  int n;
  const double *t, *torque, *speed, *position, *p_cap, *p_rod, *voltage, *current;
  double mass;        /* payload [kg] */
  double gravity;     /* [m/s^2] */
  double a1, a3;      /* piston and annulus areas [m^2] (a3 only with p_rod) */
  double p_ambient;   /* subtracted from the pressures (0 if they are gauge) [Pa] */
} ddh_series;
ddh_status ddh_audit_series(const ddh_series *s, double v_threshold, ddh_audit *out,
                            ddh_error *err);

/* --- Sweeps: one design point --- */
typedef struct ddh_sweep_result {
  int ok;                 /* 1: the run completed; 0: see error */
  char error[1024];
  int nnodes;
  double *p_min, *p_max;  /* per node [Pa], nnodes each (owned: ddh_sweep_result_free) */
  double final_position;  /* the cylinder's (the first, or the one named) [m] */
  double max_position;    /* highest extension reached, from the output samples [m] */
  ddh_energy energy;      /* the run's ledger [J] */
  long steps;
  double wall_s;
} ddh_sweep_result;
/* Apply the overrides to spec (a caller-owned spec, reused point after point so that the
 * file and the unit database are read once), compile and simulate; never fails for a bad
 * point: the result says why (out of memory too). r starts zeroed; each call reuses what
 * the last one left in it, and ddh_sweep_result_free releases it. */
void ddh_sweep_point(ddh_spec *spec, const char *const *sets, int nsets, ddh_sweep_result *r);
void ddh_sweep_result_free(ddh_sweep_result *r);
/* The same, the positions being those of the cylinder named (NULL: the first). */
void ddh_sweep_point_cylinder(ddh_spec *spec, const char *const *sets, int nsets,
                              const char *cylinder, ddh_sweep_result *r);

/* --- Calibration: nonlinear least squares (GSL multifit_nlinear, trust region) --- */
#define DDH_FIT_MAX 16
typedef struct ddh_fit_target {
  const char *output; /* a model output channel, e.g. "line_c.p_Pa" */
  const double *t, *y; /* measured times [s] and values [SI] */
  int n;
  double sigma;       /* residual scale [SI]; 0: the RMS of y about its mean */
} ddh_fit_target;
/* what the data say about a fitted parameter */
enum { DDH_FIT_DETERMINED = 0, /* an interior optimum: ci95 is its interval */
       DDH_FIT_AT_BOUND = 1,   /* stopped at the end of its valid range: ci95 is NaN */
       DDH_FIT_NO_EFFECT = 2   /* the targets do not depend on it: ci95 is NaN */ };
typedef struct ddh_fit_result {
  int np;
  double initial[DDH_FIT_MAX], value[DDH_FIT_MAX]; /* [SI] */
  double ci95[DDH_FIT_MAX];  /* half-width of the 95 % confidence interval [SI], NaN when
                                the parameter is not determined (see quality) */
  int quality[DDH_FIT_MAX];  /* DDH_FIT_* */
  int samples_used;          /* measured samples compared (all targets) */
  int samples_outside;       /* left out: before 0 s or after the scenario's end */
  double t_end;              /* the scenario's end [s] */
  double rms_before, rms_after; /* scaled residual RMS [-] */
  int iterations;
  long simulations;
  int converged;
  char message[256];
} ddh_fit_result;
/* Called after every iteration: its number, the scaled residual RMS, simulations so far. */
typedef void (*ddh_fit_progress_fn)(void *user, int iteration, double rms, long simulations);
/* Fit the parameters ("p1.volumetric_efficiency", ...) of the model (with overrides) so
 * that its outputs match the measured targets; progress may be NULL. GSL's error handler
 * is switched off (process-wide) so that it never aborts. */
ddh_status ddh_fit(const char *path, const char *const *sets, int nsets,
                   const char *const *params, int np, const ddh_fit_target *targets, int nt,
                   ddh_fit_progress_fn progress, void *user, ddh_fit_result *out,
                   ddh_error *err);

/* --- Sizing: the DDH design assistant --- */
typedef struct ddh_catalog_pump {
  char name[64], series[96];
  double displacement; /* [m^3/rad] */
  double min_speed, max_speed; /* [rad/s] */
  double max_pressure; /* [Pa] */
  double drain_limit;  /* gauge [Pa] */
} ddh_catalog_pump;
/* Read a pump catalog (YAML: pumps: {NAME: {series, displacement, min_speed, ...}}).
 * *out is malloc'd: the caller frees it with free(). */
ddh_status ddh_catalog_load(const char *path, ddh_catalog_pump **out, int *n, ddh_error *err);

typedef struct ddh_size_opts {
  double speed;        /* required piston speed, lifting [m/s] */
  double a_lo, a_hi;   /* pressure band of line A (absolute) [Pa] */
  double b_lo, b_hi;   /* pressure band of the rod side (absolute) [Pa] */
  double index;        /* polytropic index of the accumulators' gas [-] */
  double eta_hm;       /* pumps' hydro-mechanical efficiency for the torque [-]; NaN: the
                          model's pumps' hydromechanical_efficiency, else 0.9 */
  int same_series;     /* 1: only pairs of one series (a tandem unit) */
  const char *cylinder; /* the cylinder to size for (NULL: the model's only one); its zone's
                           pumps and motor are the ones checked */
  double travel;       /* the part of the stroke the accumulators exchange over [m] (0: the
                          whole stroke) */
} ddh_size_opts;

#define DDH_SIZE_PAIRS 32
typedef struct ddh_size_pair {
  int p1, p2;          /* catalog indices: P1 (cap side), P2 (rod side) */
  double rq, mismatch; /* R_Q = D2/D1, |R_Q - R_A| */
  double speed;        /* shaft speed for the required piston speed [rad/s] */
  int speed_ok;        /* within both pumps' speed ranges */
} ddh_size_pair;

typedef struct ddh_size_result {
  int cylinder;                   /* the cylinder sized for (component index) */
  double ra, a1, a3, stroke;      /* [-], [m^2], [m^2], [m] */
  double load_force;              /* largest force of the load over the stroke [N] */
  int npairs;
  ddh_size_pair pair[DDH_SIZE_PAIRS]; /* ranked: in speed range first, then by mismatch */
  int best;                       /* index into pair[], -1 if none */
  double p_cap;                   /* piston-side pressure lifting the largest load [Pa] */
  double dv_b, acc_b_volume, acc_b_precharge; /* rod side: stroke volume, accumulator [m^3, Pa] */
  double dv_a, acc_a_volume, acc_a_precharge; /* line A likewise */
  double torque, motor_speed;     /* required [N m], [rad/s] */
  double eta_hm;                  /* the hydro-mechanical efficiency used [-] */
  double rated_torque, max_torque, max_speed; /* the model's motor (NaN if not given) */
  int ok;
  char verdict[512];
} ddh_size_result;
/* Size the DDH of a model (its cylinder, load and motor) from a catalog. */
ddh_status ddh_size(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
                    const ddh_size_opts *o, ddh_size_result *r, ddh_error *err);
/* A whole machine sized from its work cycle (`ddh size --machine`): the model's scenario is
 * run once (ddh_cycle_run); then every cylinder gets a DDH unit, ddh_size at the largest
 * speed its reference asks for, with accumulators that take the volume balance of the
 * travel the cycle uses within the pressure bands its line A and rod side ran in (a
 * cylinder without a DDH unit in the model: the options' bands); every electrical machine
 * is checked against its ratings with its peak and RMS torque and its peak speed; and the
 * electrical machines' draw over the cycle, repeated for a shift, sizes a battery (its
 * capacity at the bus voltage over a usable window of its charge, its peak current) and a
 * genset (its mean power) with the buffer that takes the peaks (the largest swing of the
 * draw's integral about its mean, and the supercapacitor that holds it between the bus
 * voltage and a lower one). */
typedef struct ddh_size_machine_opts {
  double shift;         /* [s] (a working day: 8 h) */
  double soc_window;    /* usable share of a battery's capacity (0.8) [-] */
  double v_low;         /* a supercapacitor's lowest voltage over the bus voltage (0.5) [-] */
  double a_lo, a_hi, b_lo, b_hi; /* bands for a cylinder without a DDH unit [Pa] */
  double index;         /* accumulators' polytropic index [-] */
  double eta_hm;        /* NaN: each zone's pumps' */
  int same_series;
  const ddh_run_opts *run; /* the cycle's run (NULL: the model's settings) */
} ddh_size_machine_opts;
typedef struct ddh_size_unit {
  int cylinder;                  /* component index */
  int has_unit;                  /* the model gives it a DDH unit (two pumps, one on its rod
                                    side, sharing a line A) */
  double speed;                  /* largest speed its reference asks for over the cycle
                                    (nothing positions it: its own largest) [m/s] */
  double travel;                 /* the range of its position over the cycle [m] */
  double a_lo, a_hi, b_lo, b_hi; /* the bands it is sized in [Pa] */
  int sized;                     /* 0: it does not move in the cycle (size not filled) */
  ddh_size_result size;
} ddh_size_unit;
typedef struct ddh_size_motor {
  ddh_cycle_motor run;           /* its peaks over the cycle */
  double max_torque, rated_torque, max_speed; /* its ratings (NaN: not given) */
  int ok;                        /* peak within max_torque, RMS within rated, speed within max */
} ddh_size_motor;
typedef struct ddh_size_machine {
  ddh_cycle cycle;               /* the run */
  int nunits, nmotors;
  ddh_size_unit *unit;           /* [nunits]: the cylinders, in the model's order */
  ddh_size_motor *motor;         /* [nmotors] */
  double cycles;                 /* cycles per shift */
  double demand;                 /* the electrical machines' net draw per cycle [J] */
  double demand_mean, demand_peak; /* its mean and largest power [W] */
  double buffer;                 /* largest swing of its integral about the mean [J] */
  double shift_energy;           /* demand x cycles [J] */
  double bus_voltage;            /* the first DC node's initial voltage [V] (NaN: none) */
  double battery_capacity;       /* for a shift [A s] (NaN without a bus) */
  double battery_peak_current;   /* demand_peak / bus_voltage [A] */
  double supercap;               /* capacitance holding the buffer [F] */
  double fuel_shift;             /* the engines' fuel per shift [m3] (0: no engine) */
  int ok;                        /* every unit and machine meets its ratings */
} ddh_size_machine;
ddh_status ddh_size_machine_run(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
                                const ddh_size_machine_opts *o, ddh_size_machine *out,
                                ddh_error *err);
void ddh_size_machine_free(ddh_size_machine *s);

/* Gas volume of an accumulator precharged to p0 that takes in dv while its pressure goes
 * from p_lo to p_hi, polytropic index n: dv / ((p0/p_lo)^(1/n) - (p0/p_hi)^(1/n)) [m^3]. */
double ddh_accumulator_volume(double dv, double p0, double p_lo, double p_hi, double n);
/* The smallest standard accumulator size (0.075 ... 10 L) of at least v [m^3]; 0 if none. */
double ddh_standard_accumulator(double v);

/* Read named columns of a CSV file with a header row (libcsv), converting each from its
 * unit (units[k], "" or NULL = already SI) into si_units[k]. cols[k] receives a malloc'd
 * array of *nrows values (the caller frees them). */
ddh_status ddh_csv_read(const char *path, int ncols, const char *const *names,
                        const char *const *units, const char *const *si_units, double **cols,
                        int *nrows, ddh_error *err);

#pragma GCC visibility pop
#ifdef __cplusplus
}
#endif
#endif
