/* internal.h - the compiled model, the simulation data and the component table.
 * Shared by src/ only. Every physical field is SI; the unit is written beside it. */
#ifndef DDH_INTERNAL_H
#define DDH_INTERNAL_H

#include "ddh/ddh.h"
#include "ddhc.h"
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define DDH_NAME_MAX 48
#define DDH_PAR_MAX 96 /* the most parameters a type has (the drive: 68) */
#define DDH_PI 3.14159265358979323846

/* ---------- errors (src/util/error.c) ---------- */
ddh_status ddh_fail(ddh_error *err, ddh_status s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Split "owner.key" into owner (copied, at most DDH_NAME_MAX - 1 chars) and *key (points
 * into text). Returns false if there is no dot or the owner is too long. */
bool ddh_split_key(const char *text, char owner[DDH_NAME_MAX], const char **key);

/* ---------- snapshots (src/sim/solver.c) ---------- */
/* Recompute a snapshot's checksum after a deliberate change of its bytes (the state
 * fuzzer uses it to reach the field checks behind the checksum). */
void ddh_state_seal(void *buf, size_t size);

/* ---------- locale-independent numbers (src/util/num.c) ---------- */
/* Parse a decimal number at s; *end past it. Returns false if none. */
bool ddh_parse_number(const char *s, double *v, const char **end);
/* Format v with %.*g (or %.*f) in the C locale into buf. */
void ddh_format_number(char *buf, size_t n, double v, int digits);
void ddh_format_fixed(char *buf, size_t n, double v, int decimals);

/* ---------- units (src/model/units.c) ---------- */
typedef struct ddh_units ddh_units;
ddh_status ddh_units_create(ddh_units **out, ddh_error *err);
void ddh_units_free(ddh_units *u);
/* Convert "11 cm3/rev" (or a bare SI number) to SI `si_unit`. On failure writes a short
 * reason into why. angle: the quantity involves an angle, so the unit must name one. */
bool ddh_units_to_si(ddh_units *u, const char *text, const char *si_unit, bool angle,
                     double *out, char *why, size_t nwhy);
/* Convert an SI value into unit `to` (for display); returns false if impossible. */
bool ddh_units_from_si(ddh_units *u, double v, const char *si_unit, const char *to,
                       double *out);

/* ---------- the spec: the parsed model file (src/model/spec.c) ---------- */
typedef struct spec_entry {
  char *key;
  char *text;   /* scalar text, or NULL for a table */
  int nrows;    /* table: rows of 2 cells */
  char **cells; /* table cells, row-major */
  int line;
  const char *origin; /* file path or "--set ..." (owned by the spec) */
} spec_entry;

typedef struct spec_block {
  char *name;
  int line;
  const char *origin;
  spec_entry *e;
  int n, cap;
} spec_block;

enum { SEC_FLUID, SEC_ENV, SEC_SOLVER, SEC_SCENARIO, SEC_CONTROLLER, SEC_FAULTS, SEC_COUNT };

struct ddh_spec {
  char *path;
  char *name, *description; /* free text from the file, or NULL */
  spec_block sec[SEC_COUNT];
  spec_block *nodes;
  int nnodes, capnodes;
  spec_block *comps;
  int ncomps, capcomps;
  char **origins;
  int norigins;
  ddh_units *units;
  bool flat; /* read from the flat SI form (export.c): bare numbers are SI by design */
};
const spec_entry *ddh_spec_find(const spec_block *b, const char *key);
/* spec_core.c, shared with the YAML reader */
extern const char *const ddh_spec_sec_names[SEC_COUNT];
char *ddh_spec_dupn(const char *s, size_t n);
spec_entry *ddh_spec_block_add(spec_block *b, const char *key, int line, const char *origin);
/* a new empty block named name at the end of a list of nodes or components; NULL: no memory */
spec_block *ddh_spec_list_append(spec_block **list, int *n, int *cap, const char *name);
/* ddh_spec_set with the entry's origin (a file's path) and line; where NULL: "--set ..." */
ddh_status ddh_spec_set_at(ddh_spec *s, const char *assign, const char *where, int line,
                           ddh_error *err);
/* spec.c: read a YAML file (what: "model file", ...) into *out (malloc'd, NUL-terminated),
 * checked as what ddh reads: UTF-8 text of at most 16 MiB, no directive but %YAML 1.x */
ddh_status ddh_yaml_read(const char *path, const char *what, char **out, ddh_error *err);
/* compose.c: put sub-model sub into s as instance inst, its names prefixed by prefix;
 * connect[2 k] ("comp.port") is wired to the model's own connect[2 k + 1], unprefixed */
ddh_status ddh_spec_instantiate(ddh_spec *s, const char *inst, const ddh_spec *sub,
                                const char *prefix, char *const *connect, int nconnect,
                                ddh_error *err);
#define DDH_INSTANCE_DEPTH 8 /* sub-models of sub-models, at most */

/* ---------- parameter tables ---------- */
/* P_CHOICE: one word of the '|'-separated list in `shown`, stored as its index (int);
 * def is the default's index. P_COMP: any component, by name. */
enum { P_REAL, P_NODE, P_SHAFT, P_LOAD, P_TABLE, P_CHOICE, P_COMP };
#define PF_REQ 1u    /* must be given */
#define PF_OPT 2u    /* may stay unset (NaN): "not given" */
#define PF_LOX 4u    /* lower bound excluded */
#define PF_HIX 8u    /* upper bound excluded */
#define PF_ANGLE 16u /* value involves an angle: the unit must name one (rev, rad, rpm) */
#define PF_PORTOPT 32u
#define PF_DC 64u /* a port on an electrical DC node (ports without it are hydraulic) */

typedef struct ddh_param {
  const char *name;
  int kind;
  size_t off;        /* offset of the double (P_REAL) or int (ports) in the struct */
  const char *si;    /* SI unit of the stored value, "" = dimensionless */
  const char *shown; /* unit for display */
  double def, lo, hi;
  unsigned flags;
  const char *doc;
} ddh_param;

/* The table entry of a real parameter "owner.key" of a compiled model and the record it
 * lives in (compile.c); NULL if there is none. */
typedef struct ddh_model ddh_model;
const ddh_param *ddh_param_find(const ddh_model *m, const char *key, const void **base);

/* ---------- fluid, environment, solver, scenario ---------- */
typedef struct ddh_fluid {
  double density;        /* liquid density at reference pressure [kg/m^3] */
  double bulk_modulus;   /* isothermal bulk modulus of the liquid [Pa] */
  double air_fraction;   /* entrained air volume fraction at reference pressure [-] */
  double air_index;      /* polytropic index of the entrained air [-] */
  double viscosity;      /* kinematic viscosity [m^2/s] */
  double ref_pressure;   /* reference (absolute) pressure of density/air fraction [Pa] */
  double vapour_pressure; /* below this a node counts as cavitating [Pa] */
  double air_release;    /* below this dissolved air comes out of the oil [Pa] */
  double air_ratio;      /* derived: air_fraction/(1-air_fraction) [-] */
} ddh_fluid;

typedef struct ddh_env {
  double gravity;          /* [m/s^2] */
  double ambient_pressure; /* absolute pressure around the machine [Pa] */
} ddh_env;

typedef struct ddh_solver_par {
  double rtol;     /* relative tolerance [-] */
  double max_step; /* [s], 0 = unlimited */
  double atol_pressure; /* absolute tolerance scale of pressures per unit rtol [Pa] */
  int method;           /* 0 auto, else DDH_METHOD_* (the choice's index) */
  int linear;           /* Newton matrices: 0 auto, 1 dense inverse, 2 KLU (per block) */
  double fixed_step;    /* step of the fixed-step method [s] */
} ddh_solver_par;

typedef struct ddh_table {
  int n;
  double *t; /* breakpoint times [s], strictly increasing */
  double *v; /* values [SI] */
} ddh_table;
double ddh_table_eval(const ddh_table *tb, double t);

typedef struct ddh_scenario {
  double duration;        /* [s] */
  double output_interval; /* [s] */
} ddh_scenario;

/* ---------- the drive's control program in the loop (src/sim/control.c) ---------- */
/* Model-side settings of the controller coupling: which components and nodes it reads
 * and drives, its rates, sensor models and the drive's tuning. SI. NaN: derived from the
 * plant in ddh_ctrl_setup. */
typedef struct ddh_ctrl_par {
  int motor, pump, cylinder, valve;       /* components (-1: found / none) */
  int bvalve;                             /* balance valve (-1: none) */
  double bal_start, bal_target;           /* gauge [Pa] */
  double bal_speed, bal_time;             /* [rad/s], [s] */
  int cap, rod, low, drain;               /* sensor nodes (-1: found) */
  double position_rate, speed_rate;       /* [1/s] */
  double eta_v;                           /* feed-forward volumetric efficiency [-] */
  double pos_kp, pos_ki;                  /* [rad/(s m)], [rad/(s^2 m)] */
  double speed_max, speed_slew;           /* [rad/s], [rad/s^2] */
  double speed_kp, speed_ki;              /* [N m s/rad], [N m/rad] */
  double torque_max;                      /* [N m] */
  double p_cap_limit, p_rod_limit;        /* gauge [Pa] */
  double pq_kp, pq_ki;                    /* [rad/(s Pa)], [rad/(s^2 Pa)] */
  double p_home;                          /* gauge [Pa] */
  double v_home;                          /* [m/s] */
  double v_max, a_max, j_max;             /* [m/s], [m/s^2], [m/s^3] */
  double x_min, x_max;                    /* soft stroke limits [m] */
  int profile;                            /* 0 s_curve, 1 trapezoid */
  int feedback;                           /* 0 sensorless, 1 wire, 2 fused */
  double cpr;                             /* encoder counts per revolution */
  double observer_bw;                     /* [rad/s] */
  double leak, leak_drag;                 /* [m^3/(s Pa)], [-] */
  double home_speed, home_time;           /* [rad/s], [s] */
  double fuse_gain;                       /* [1/s] */
  double drain_limit, drain_time, drain_peak; /* gauge [Pa], [s], gauge [Pa] */
  double p_max, p_min;                    /* gauge [Pa] */
  double torque_time;                     /* [s] */
  double overspeed, current_max;          /* [rad/s], [A] */
  double emf_tol, emf_time;               /* [rad/s], [s] */
  double stuck_time, stuck_speed;         /* [s], [rad/s] */
  double stroke_margin;                   /* [m] */
  double v_dc_min;                        /* [V] */
  double following;                       /* [m] */
  int wire;                               /* wire encoder fitted: 0 no, 1 yes */
  double wire_res;                        /* [m] */
  double p_res, p_noise;                  /* pressure transducers: resolution, RMS noise [Pa] */
  double seed;                            /* noise seed */
} ddh_ctrl_par;

/* Sensor and supply faults injected into the loop (section faults:), times [s], NaN: none */
typedef struct ddh_faults_par {
  double encoder_dropout;
  double pressure_stuck;
  int stuck_sensor; /* 0 cap, 1 rod, 2 low, 3 drain */
  double power_loss;
} ddh_faults_par;

extern const ddh_param ddh_controller_params[], ddh_faults_params[];
extern const int ddh_controller_nparams, ddh_faults_nparams;

/* A drive: the control program of one axis (components/drive.c). Its record holds the
 * settings above, what compile derives from them, and its scenario commands. The
 * controller: and faults: sections of a model are one drive named "controller". */
typedef struct ddh_drive {
  ddh_ctrl_par ctrl; /* first: the controller table's offsets are the record's */
  ddh_faults_par faults;
  int table_pos, table_vel, table_home; /* scenario tables, -1: none */
  int slot;           /* its index among the model's drives (its discrete state) */
  double ts;          /* speed-loop sample time [s] */
  ddhc_drive_cfg cfg; /* the drive program's configuration */
} ddh_drive;

/* The discrete state of one drive in the loop: the program's own state, its outputs held
 * between samples, its sample counter and its sensors' state (ddh_data, one per drive). */
typedef struct ddh_drive_state {
  ddhc_drive drive;
  ddhc_drive_out out;
  long k;                  /* next sample is k * ts */
  uint64_t rng;            /* sensor noise */
  uint32_t enc_frozen;     /* last encoder count before a dropout */
  double stuck[4];         /* last transducer readings (cap, rod, low, drain) [Pa] */
  double cmd_pos, cmd_vel; /* commands set as inputs (NaN: the scenario's) */
  double t_detect;         /* time the first fault latched [s], NaN: none */
  double x_detect;         /* true position then [m] */
} ddh_drive_state;

/* ---------- nodes ---------- */
/* Node domains: a hydraulic node's state is its pressure (mass balance), a DC node's its
 * voltage (charge balance on its capacitance). */
enum { DDH_DOMAIN_HYDRAULIC, DDH_DOMAIN_DC };
typedef struct ddh_node {
  char name[DDH_NAME_MAX];
  int line;
  int domain;          /* DDH_DOMAIN_* */
  double capacitance;  /* DC node: bus capacitance [F] */
  double v0;           /* DC node: initial voltage [V] */
  double volume;       /* fixed line volume [m^3] */
  double p0;           /* initial absolute pressure [Pa], NaN: from equilibrium */
  double wall_modulus; /* effective bulk modulus of the hose walls [Pa], NaN: rigid */
  int fixed;           /* held at p_fixed by a tank */
  double p_fixed;      /* [Pa] */
  int nports;          /* how many component ports name this node */
  int x;               /* state index of the pressure, -1 if fixed */
  int q;               /* quadrature index of its compression energy */
  unsigned char given[16]; /* per node parameter: given in the file (see ddh_comp.given) */
} ddh_node;

/* ---------- components ---------- */
typedef struct ddh_model ddh_model;
typedef struct ddh_comp ddh_comp;
typedef struct ddh_work ddh_work;

typedef struct ddh_chan {
  const char *name; /* quantity, e.g. "position" */
  const char *unit; /* column suffix unit, e.g. "m", "m3_s" */
  const char *doc;
} ddh_chan;
extern const ddh_chan ddh_ctrl_chans[]; /* a drive's output channels (drive.c) */
/* a channel's SI unit from its column suffix (m3_s -> m3/s, Nm -> N.m): compile.c */
void ddh_chan_unit(const char *suffix, char *out, size_t n);
extern const int ddh_ctrl_nchans;

enum { EQ_LOSS, EQ_STORE, EQ_SUPPLY, EQ_RETURN, EQ_BOUNDARY, EQ_INFO, EQ_MASS };
/* What a ledger item means to the energy audit, besides its kind: a loss's group,
 * DDH_LG(DDH_LOSS_...), or one of the roles below; 0: nothing in particular. */
#define DDH_LG(g) ((g) + 1)
enum {
  DDH_QR_DC_IN = 64, /* drawn from the DC supply or bus */
  DDH_QR_DC_OUT,     /* returned to the DC supply or bus */
  DDH_QR_TERMINAL,   /* electrical energy at a machine's terminals */
  DDH_QR_SHAFT,      /* mechanical work delivered to a shaft (the paper's E_mech) */
  DDH_QR_HYDRAULIC,  /* hydraulic work on an actuator (the paper's E_hydr, absolute) */
};
typedef struct ddh_equant {
  const char *name;
  int kind;
  const char *doc;
  int role; /* DDH_LG(group) or DDH_QR_* (0: none) */
} ddh_equant;
/* a ledger item's loss group (DDH_LOSS_*), or -1 */
static inline int ddh_equant_group(const ddh_equant *q) {
  return q->role >= 1 && q->role <= DDH_LG(DDH_LOSS_GROUPS - 1) ? q->role - 1 : -1;
}

/* A rating a component declares (a datasheet limit): its value must stay at or below
 * (above = 1) or at or above (above = 0) the limit; the run tracks the time beyond it, when
 * it first was, and the worst value (ddh_rating_get). */
typedef struct ddh_rating {
  const char *name; /* "max_pressure" */
  int above;        /* 1: exceeded above the limit, 0: below */
  const char *unit; /* SI */
  const char *doc;
} ddh_rating;

/* An input a component takes while it runs: ddh_set_input's "NAME.key", and the FMU's
 * input variables. Declared in the component's table; its value lives in the work arrays
 * (ddh_work.in_*) or the component's discrete state, where its input hook puts it. */
typedef struct ddh_input {
  const char *key;  /* after "NAME." */
  const char *var;  /* its co-simulation variable after "NAME." (NULL: not one) */
  const char *unit; /* SI, UDUNITS syntax */
  const char *doc;
  int flags;        /* DDH_IN_* */
} ddh_input;
enum {
  DDH_IN_OPEN_LOOP = 1, /* a variable only when no drive runs in the loop */
  DDH_IN_DRIVE = 2,     /* a variable only when the drives run in the loop */
  DDH_IN_LO_OPEN = 4,   /* the variable's lower bound is excluded */
  DDH_IN_SAMPLED = 8,   /* taken at the component's next sample (a drive's set-point): no
                           output depends on it directly */
};

/* What a component is to the analyses (ddh_ctype.roles), and which part of the union
 * holds its data then: the analyses ask for a role, never for a type. */
enum {
  DDH_ROLE_CYLINDER = 1u,  /* a linear actuator; its data a ddh_cylinder (u.cylinder), its
                              states position and velocity, its first channel the position */
  DDH_ROLE_MOTOR = 2u,     /* an electrical machine on a shaft; its data a ddh_pmsm (u.pmsm),
                              its first states speed and angle, its first channel the speed */
  DDH_ROLE_PUMP = 4u,      /* a displacement machine; its data a ddh_pump (u.pump) */
  DDH_ROLE_POTENTIAL = 8u, /* its stored energy is potential energy (a payload) */
  DDH_ROLE_SHAFT = 16u,    /* a shaft others attach to (P_SHAFT): its first states speed and
                              angle; the torques on it in ddh_work.tq */
  DDH_ROLE_LOAD = 32u,     /* rides on a load port (P_LOAD): its mass and force in lm, lf */
  DDH_ROLE_DRIVE = 64u,    /* a drive's control program; its data a ddh_drive (u.drive) */
};

typedef struct ddh_ctype {
  const char *name, *summary;
  unsigned roles; /* DDH_ROLE_* */
  const ddh_param *par;
  int npar;
  int nx;
  const char *const *xname;
  const double *xnom; /* nominal magnitudes, for absolute tolerances */
  int nq;
  const ddh_equant *q;
  int ny;
  const ddh_chan *y;
  int nscratch;
  int nroots;
  /* derive constants and check the component against the rest of the model */
  ddh_status (*setup)(ddh_model *m, ddh_comp *c, ddh_error *err);
  /* initial values of its states in the full state vector x */
  void (*init)(const ddh_model *m, const ddh_comp *c, double *x);
  /* kinematics needed by others before the force/flow pass (shaft speeds) */
  void (*pre)(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w);
  /* flows, forces, torques, own derivatives, loss powers */
  void (*eval)(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
               ddh_work *w);
  /* after node pressure derivatives are known */
  void (*post)(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w);
  /* output channels from state and the last eval */
  void (*out)(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
              double *y);
  /* closed-form stored energy [J] (potential, kinetic, gas, magnetic) */
  double (*stored)(const ddh_model *m, const ddh_comp *c, const double *x,
                   const ddh_work *w);
  /* after a first evaluation at t = 0: start controllers in balance with the load */
  void (*settle)(const ddh_model *m, const ddh_comp *c, double *x, const ddh_work *w);
  /* root functions (event locations) */
  void (*roots)(const ddh_model *m, const ddh_comp *c, const double *x, double *g);
  /* after the state layout: resolve and check what refers to the whole model */
  ddh_status (*check)(ddh_model *m, ddh_comp *c, ddh_error *err);
  /* this instance's ledger kinds, where they depend on its connections (kind[nq], filled
   * from q[] before the call) */
  void (*kinds)(const ddh_model *m, const ddh_comp *c, int *kind);
  /* its ratings (nrat of them) and their values and limits now (NaN limit: not rated) */
  int nrat;
  const ddh_rating *rat;
  void (*rate)(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
               double *limit);
  /* its inputs (nin of them): take input k's value (DDH_OK, DDH_ERR_RANGE, or DDH_ERR_KEY
   * when this instance has no such input), booking into the ledger xq what the change
   * brings along; and input k's start value and range as a co-simulation variable (false:
   * this instance has none) */
  int nin;
  const ddh_input *in;
  ddh_status (*input)(const ddh_model *m, const ddh_comp *c, int k, double value,
                      const double *x, double *xq, ddh_work *w);
  bool (*input_range)(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                      double *hi);
  /* the times where its equations jump (a fault's onset): up to DDH_BREAKS_MAX of them in
   * t, their count returned (NaN entries are skipped); the integrators stop there */
  int (*breaks)(const ddh_model *m, const ddh_comp *c, double *t);
  /* the initial pressures its nodes take from it, before the run (compile.c): pass 0 sets
   * what static equilibrium gives (a cylinder carrying its load), pass 1 what follows from
   * that (an open valve joins its nodes) */
  ddh_status (*equilibrium)(ddh_model *m, const ddh_comp *c, int pass, ddh_error *err);
} ddh_ctype;
#define DDH_BREAKS_MAX 2

extern const ddh_ctype ddh_type_pmsm, ddh_type_pump, ddh_type_gearbox, ddh_type_cylinder,
    ddh_type_accumulator, ddh_type_mass, ddh_type_boom, ddh_type_check_valve, ddh_type_relief_valve,
    ddh_type_orifice, ddh_type_hose, ddh_type_tank, ddh_type_holding_valve, ddh_type_dc_source,
    ddh_type_drive;
extern const ddh_ctype *const ddh_ctypes[];
extern const int ddh_nctypes;
const ddh_ctype *ddh_ctype_find(const char *name);

/* section tables (fluid.c, node.c, sim/scenario.c) */
extern const ddh_param ddh_fluid_params[], ddh_env_params[], ddh_solver_params[],
    ddh_scenario_params[], ddh_node_params[];
extern const int ddh_fluid_nparams, ddh_env_nparams, ddh_solver_nparams,
    ddh_scenario_nparams, ddh_node_nparams;

/* fluid properties at absolute pressure p: mixture density [kg/m^3], d(rho)/dp */
void ddh_fluid_props(const ddh_fluid *f, double p, double *rho, double *drho);

#include "components/components.h"

/* ---------- the variables of co-simulation (src/model/vars.c) ---------- */
enum { DDH_VAR_TIME, DDH_VAR_INPUT, DDH_VAR_OUTPUT, DDH_VAR_ENERGY, DDH_VAR_PARAM };
#define DDH_VAR_NENERGY 9
typedef struct ddh_var {
  char name[2 * DDH_NAME_MAX + 24]; /* "p1.displacement", "cylinder.position" */
  char key[2 * DDH_NAME_MAX + 24];  /* inputs: the ddh_set_input key */
  char unit[24];                    /* SI, UDUNITS syntax ("m3/s", "N.m", "" dimensionless) */
  const char *doc;
  int kind;
  int index;          /* outputs: into the output vector; energy: the total (vars.c) */
  double start;       /* inputs and parameters */
  double lo, hi;      /* allowed range */
  bool lo_open, hi_open;
  bool sampled; /* inputs: DDH_IN_SAMPLED */
  bool calculated;    /* parameters: derived from others (a datasheet efficiency's leakage
                         coefficients, an equilibrium pressure): shown, not set */
} ddh_var;
/* The variable list of a model (value reference = position). Returns the count, or -1 if
 * out of memory; *out is malloc'd. with_ctrl: the drive's controller takes the inputs. */
int ddh_vars_build(const ddh_model *m, bool with_ctrl, ddh_var **out);
typedef struct ddh_energy ddh_energy;
double ddh_var_energy(const ddh_energy *e, int k);

/* what a drive reads off a pmsm's converter at (t, x) under the inputs in w: current [A],
 * voltage [V], DC voltage [V]; from the motor's own states, no evaluation of the network */
void ddh_pmsm_readings(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                       const ddh_work *w, double *current, double *voltage, double *v_dc);

/* force a load (mass or boom) puts on its cylinder's rod at extension x [N] (compile.c) */
double ddh_load_force(const ddh_model *m, int load, double x);

/* ---------- evaluation (src/sim/rhs.c) ---------- */
/* Full evaluation at (t, x): fills w and dx. Returns 0, or 1 (recoverable: a pressure
 * left the physical domain, the integrator retries with a smaller step). */
int ddh_rhs_eval(const ddh_model *m, ddh_work *w, double t, const double *x, double *dx);

struct ddh_comp {
  char name[DDH_NAME_MAX];
  const ddh_ctype *type;
  int line;
  int x, q, y, s, r; /* offsets: state, quadrature, output, scratch, root */
  int rt;            /* offset of its ratings */
  union {
    ddh_pmsm pmsm;
    ddh_pump pump;
    ddh_gearbox gearbox;
    ddh_cylinder cylinder;
    ddh_accumulator acc;
    ddh_mass mass;
    ddh_boom boom;
    ddh_valve valve;
    ddh_orifice orifice;
    ddh_hose hose;
    ddh_tank tank;
    ddh_holding_valve hvalve;
    ddh_dc_source dcsrc;
    ddh_drive drive;
  } u;
  unsigned char given[DDH_PAR_MAX]; /* per parameter: 1 if the model file (or --set) gave it,
                                       0 if it has its default or is derived (compile.c) */
};

/* The structure of the Jacobian df/dx (sparsity.c): a symmetric superset of its pattern,
 * by compressed columns; column groups for finite differences; and the blocks (connected
 * parts of the circuit), each factored on its own. */
typedef struct ddh_jstruct {
  int nnz;
  int *colptr; /* column j's rows are rowidx[colptr[j] .. colptr[j+1]) [nx + 1] */
  int *rowidx; /* [nnz] */
  int ngroups; /* column groups: columns of one group share no row */
  int *group;  /* group of each column [nx] */
  int nblocks, maxblock;
  int *block_of; /* block of each state [nx] */
  int *pos;      /* its place within the block [nx] */
  int *bstate;   /* the states of block b: bstate[bstart[b] .. bstart[b+1]) [nx] */
  int *bstart;   /* [nblocks + 1] */
  int *boff;     /* offset of block b's dense b x b matrix in a packed array [nblocks + 1] */
} ddh_jstruct;
ddh_status ddh_model_sparsity(ddh_model *m, ddh_error *err);
/* zones.c: the zones of the netlist; whether component comp counts in zone (-1: every
 * one; a model of one zone counts its zone-less components, the bus and its sources, in) */
ddh_status ddh_model_zones(ddh_model *m, ddh_error *err);
/* solver.c: component i's stored energy now less at the start [J], after an evaluation at
 * the current state */
double ddh_comp_stored_change(const ddh_model *m, const ddh_data *d, int i);
bool ddh_comp_in_zone(const ddh_model *m, int comp, int zone);
/* the cylinder an analysis works on: the one named (NULL: the model's only one), as a
 * component index; `what` names the analysis in the message */
ddh_status ddh_find_cylinder(const ddh_model *m, const char *name, const char *what, int *ci,
                             ddh_error *err);
void ddh_jstruct_free(ddh_jstruct *js);

struct ddh_model {
  char path[512];
  char name[128];
  char description[256];
  ddh_fluid fluid;
  ddh_env env;
  ddh_solver_par solver;
  ddh_scenario scen;
  int nnodes;
  ddh_node *node;
  int ncomps;
  ddh_comp *comp;
  int *order;             /* component indices in evaluation order (from the netlist: compile.c) */
  int nx, nq, ny, ns, nr; /* states, quadratures, component outputs, scratch, roots */
  int nrat;               /* ratings of all components */
  int nyall;              /* outputs incl. node channels */
  double *x0;             /* initial state */
  double *xnom;           /* nominal magnitude per state */
  char (*yname)[2 * DDH_NAME_MAX + 16]; /* output names */
  char (*yunit)[16];                    /* their SI units, UDUNITS syntax ("m3/s") */
  char (*qname)[2 * DDH_NAME_MAX + 16]; /* energy item names */
  int *qkind;
  int ntables;
  ddh_table *tables; /* scenario tables; owned */
  int nbreaks;
  double *breaks; /* every table breakpoint time, sorted, unique [s] */
  ddh_jstruct jac; /* the Jacobian's structure */
  /* the drives' control programs in the loop (components of type drive) */
  int ndrives;
  int *drives;   /* their component indices [ndrives] */
  bool has_ctrl; /* ndrives > 0 */
  /* the zones (zones.c): each component's, -1 for one on DC nodes alone [ncomps] */
  int nzones;
  int *zone;
};

/* ---------- the work area of one evaluation (part of ddh_data) ---------- */
struct ddh_work {
  double t;
  double *p, *rho, *drho; /* per node: pressure [Pa] (DC node: voltage [V]), density, drho/dp */
  double *idc;            /* per node: net current into a DC node [A] */
  double *mdot;  /* per node: net mass inflow [kg/s] */
  double *qvol;  /* per node: net volumetric inflow as the components see it [m^3/s] */
  double *dvdt;  /* per node: rate of growth of chamber volumes [m^3/s] */
  double *cacc;  /* per node: accumulator oil capacitance d(V_oil)/dp [m^3/Pa] */
  double *vsp;   /* per node: liquid-filled volume incl. chambers and accumulators [m^3] */
  double *pdot;  /* per node: dp/dt [Pa/s] */
  double *w;     /* per component: shaft speed at this component's shaft [rad/s] */
  double *tq;    /* per component: torque drawn from this shaft [N m] */
  double *lm;    /* per load: effective mass at the rod [kg] */
  double *ldm;   /* per load: d(mass)/dx [kg/m] */
  double *lf;    /* per load: force against extension (gravity) [N] */
  double *sc;    /* per component scratch (flows, torques for outputs) */
  double *qd;    /* quadrature derivatives: loss powers [W] */
  double *in_speed, *in_torque; /* per component inputs, NaN = scenario */
  double *in_cmd; /* per component command (valve opening 0..1), NaN = default */
  double *in_force, *in_mass; /* per mass: external force [N], mass [kg]; NaN = none */
  ddh_drive_state *drv; /* the drives' discrete states [ndrives] (outputs read them, the
                           drives' inputs set their commands) */
};

/* mass/volume flow Q [m^3/s] from node a to node b, by the average port density */
static inline void ddh_flow(ddh_work *w, int a, int b, double q) {
  double rho = 0.5 * (w->rho[a] + w->rho[b]);
  w->mdot[a] -= rho * q;
  w->mdot[b] += rho * q;
  w->qvol[a] -= q;
  w->qvol[b] += q;
}
/* Book a two-port flow q [m^3/s] from a to b: the flow, its dissipation dp q as the
 * component's first ledger item and as its first scratch value (for outputs). */
static inline void ddh_twoport_book(const ddh_comp *c, ddh_work *w, int a, int b, double q) {
  ddh_flow(w, a, b, q);
  w->qd[c->q] = (w->p[a] - w->p[b]) * q;
  w->sc[c->s] = q;
}
/* An output function for components whose outputs are their scratch values (rhs.c). */
void ddh_out_scratch(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                     double *y);

/* smooth sign and magnitude (regularizations, documented per component) */
static inline double ddh_ssign(double v, double eps) { return tanh(v / eps); }
static inline double ddh_sabs(double v, double eps) { return sqrt(v * v + eps * eps) - eps; }

/* the absolute pressure of node i in state x (a tank's node: its fixed pressure) */
static inline double ddh_node_p(const ddh_model *m, int i, const double *x) {
  return m->node[i].fixed ? m->node[i].p_fixed : x[m->node[i].x];
}

#endif
