/* model.h - the compiled model (internal): the parsed spec, the sections, nodes, components
 * with their records, the Jacobian's structure, zones and the co-simulation variables.
 * Immutable once compiled, SI throughout. Depends on base.h and the component interface. */
#ifndef DDH_INTERNAL_MODEL_H
#define DDH_INTERNAL_MODEL_H

#include "base.h"
#include "components/component.h"
#include "components/components.h"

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

/* The table entry of a real parameter "owner.key" of a compiled model and the record it
 * lives in (compile.c); NULL if there is none. */
const ddh_param *ddh_param_find(const ddh_model *m, const char *key, const void **base);

/* ---------- fluid, environment, solver, scenario ---------- */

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
  double period; /* > 0: the table repeats every period [s] (a repeated scenario's) */
} ddh_table;
double ddh_table_eval(const ddh_table *tb, double t);

typedef struct ddh_scenario {
  double duration;        /* the run: cycle x repeat [s] */
  double output_interval; /* [s] */
  double repeat;          /* cycles in the run (a whole number >= 1) */
  double cycle;           /* one cycle: the file's duration [s] */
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
  /* cold start (NaN: derived by the drive's check; warm_below NaN: no warm-up) */
  double warm_below, warm_to, warm_turn;  /* oil temperatures [K] */
  double warm_speed, warm_reverse;        /* [rad/s], [s] */
  double warm_current, warm_torque;       /* [A], [N m] */
  double warm_time;                       /* [s] */
  int temp;                               /* thermal node of the oil-temperature sensor */
  double t_res;                           /* its resolution [K] */
  int warm_keep;                          /* keep warm after the warm-up: 0 no, 1 yes */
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
  double step_max;    /* the longest fixed step its motor allows under it, 0: no bound of
                         its own (ddh_pmsm_hold) [s] */
  ddhc_drive_cfg cfg; /* the drive program's configuration */
} ddh_drive;

/* ---------- nodes ---------- */
/* Node domains: a hydraulic node's state is its pressure (mass balance), a DC node's its
 * voltage (charge balance on its capacitance), a rotational node's its speed (torque
 * balance on the inertia of all that turns with it). A rotational node that a component
 * drives kinematically (a gearbox's output) has no state: its speed is its source's over
 * a ratio, and its inertia is reflected onto the source. A thermal node's state is its
 * temperature (heat balance on its heat capacity); an ambient holds one fixed. */
enum { DDH_DOMAIN_HYDRAULIC, DDH_DOMAIN_DC, DDH_DOMAIN_ROTATIONAL, DDH_DOMAIN_THERMAL,
       DDH_NDOMAINS };
/* What each domain calls its quantities (node.c): the node's two channels (the state, and
 * the through quantity: oil mass, net current, net torque), the name of its store in the
 * ledger, and the prefix and unit of its extremes in the run summary. */
typedef struct ddh_domain {
  const char *name;
  const char *chan[2], *unit[2], *doc[2]; /* channel name, CSV unit suffix, description */
  const char *store;                      /* "compression", "capacitor", "kinetic" */
  const char *stat, *stat_unit;           /* "p" "Pa", "v" "V", "w" "rad_s" */
  const char *keys;                       /* its keys, for messages */
} ddh_domain;
extern const ddh_domain ddh_domains[DDH_NDOMAINS];
/* the domain each key of ddh_node_params belongs to (-1: every node's) */
extern const signed char ddh_node_param_domain[];
typedef struct ddh_node {
  char name[DDH_NAME_MAX];
  int line;
  const char *file; /* the file that line is in (the model's, or an instance's: m->files) */
  int domain;          /* DDH_DOMAIN_* */
  double capacitance;  /* DC node: bus capacitance [F] */
  double v0;           /* DC node: initial voltage [V] */
  double inertia;      /* rotational node: the shaft's own inertia [kg m^2] */
  double w0;           /* rotational node: speed at t = 0 [rad/s] */
  double j_total;      /* rotational node: with all that turns with it, reflected [kg m^2] */
  int driver;          /* rotational node: the component driving it kinematically, or -1 */
  int kin_from;        /* driven: its speed is kin_from's / kin_ratio (-1: free) */
  double kin_ratio;
  double heat_capacity; /* thermal node [J/K] */
  double t0;            /* thermal node: temperature at t = 0 [K] */
  double volume;       /* fixed line volume [m^3] */
  double p0;           /* initial absolute pressure [Pa], NaN: from equilibrium */
  double wall_modulus; /* effective bulk modulus of the hose walls [Pa], NaN: rigid */
  int thermal;         /* hydraulic node: the thermal node of its oil's temperature, or -1 */
  bool oil;            /* thermal node: some hydraulic node's oil has its temperature */
  double nu_held;      /* such a node held by an ambient: the oil's viscosity there [m^2/s] */
  int fixed;           /* held at p_fixed by a tank */
  double p_fixed;      /* [Pa] */
  int nports;          /* how many component ports name this node */
  int x;               /* state index of the pressure (voltage, speed), -1 if fixed or driven */
  int q;               /* quadrature index of its compression energy */
  unsigned char given[16]; /* per node parameter: given in the file (see ddh_comp.given) */
} ddh_node;

/* section tables (fluid.c, node.c, sim/scenario.c) */
extern const ddh_param ddh_fluid_params[], ddh_env_params[], ddh_solver_params[],
    ddh_scenario_params[], ddh_node_params[];
extern const int ddh_fluid_nparams, ddh_env_nparams, ddh_solver_nparams,
    ddh_scenario_nparams, ddh_node_nparams;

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

/* the force cylinder cyl's load (mass or boom) puts on its rod at extension x [N] */
double ddh_load_force(const ddh_model *m, int cyl, double x);

struct ddh_comp {
  char name[DDH_NAME_MAX];
  const ddh_ctype *type;
  int line;
  const char *file; /* the file that line is in (the model's, or an instance's: m->files) */
  int x, q, y, s, r; /* offsets: state, quadrature, output, scratch, root */
  int nx;            /* its states: the type's, or what its nx_of says (<= the type's) */
  int rt;            /* offset of its ratings */
  int ds;            /* offset of its discrete state (a sampled controller's) */
  int heat;          /* the thermal node its losses heat (the key heat:), -1: none */
  union {
    ddh_pmsm pmsm;
    ddh_pump pump;
    ddh_gearbox gearbox;
    ddh_cylinder cylinder;
    ddh_accumulator acc;
    ddh_mass mass;
    ddh_boom boom;
    ddh_excavator exc;
    ddh_ls_pump lsp;
    ddh_ls_valve lsv;
    ddh_operator op;
    ddh_swing swing;
    ddh_valve valve;
    ddh_orifice orifice;
    ddh_hose hose;
    ddh_tank tank;
    ddh_holding_valve hvalve;
    ddh_dc_source dcsrc;
    ddh_ambient ambient;
    ddh_battery battery;
    ddh_supercap supercap;
    ddh_dcdc dcdc;
    ddh_chopper chopper;
    ddh_dcload dcload;
    ddh_engine engine;
    ddh_generator generator;
    ddh_ems ems;
    ddh_conductance conductance;
    ddh_cooler cooler;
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
  bool in_order; /* every block's states contiguous, in the states' order (bstate[i] = i) */
} ddh_jstruct;
ddh_status ddh_model_sparsity(ddh_model *m, ddh_error *err);
/* zones.c: the zones of the netlist; whether component comp counts in zone (-1: every
 * one; a model of one zone counts its zone-less components, the bus and its sources, in) */
ddh_status ddh_model_zones(ddh_model *m, ddh_error *err);
bool ddh_comp_in_zone(const ddh_model *m, int comp, int zone);
/* the cylinder an analysis works on: the one named (NULL: the model's only one), as a
 * component index; `what` names the analysis in the message */
ddh_status ddh_find_cylinder(const ddh_model *m, const char *name, const char *what, int *ci,
                             ddh_error *err);
void ddh_jstruct_free(ddh_jstruct *js);

struct ddh_model {
  char path[512];
  char **files; /* the files its nodes and components come from (instances' own), nfiles */
  int nfiles;
  char name[128];
  char description[256];
  ddh_fluid fluid;
  ddh_env env;
  ddh_solver_par solver;
  ddh_scenario scen;
  int nnodes;
  ddh_node *node;
  int nthermal;           /* thermal nodes among them */
  int noil;               /* hydraulic nodes whose oil has a thermal node's temperature */
  int noil_th;            /* thermal nodes whose temperature some oil has */
  int *oil_list;          /* those noil_th thermal nodes, then the noil hydraulic nodes */
  int *node_th;           /* per node: the thermal node of its oil, -1 (NULL: one at most) */
  int nheat_q;            /* runs of loss items that heat a thermal node */
  int *heat_q;            /* [nheat_q][3]: a run's first quadrature index, its length, the
                             thermal node its items heat */
  int nheat_pre;          /* the first nheat_pre runs: components without a post pass */
  int nds;                /* the sampled controllers' discrete state, all of them */
  int nsamplers;          /* components with a sample hook (energy management) */
  int *samplers;          /* their indices [nsamplers] */
  int ncomps;
  ddh_comp *comp;
  int *order;             /* component indices in evaluation order (from the netlist: compile.c) */
  bool var_inertia;       /* some component adds an inertia that varies with the state (w->jv) */
  int ndriven;            /* driven shafts (a gearbox's output) */
  int *driven;            /* their indices, the farthest from a free shaft first [ndriven] */
  /* the components with each pass, in the order rhs.c calls them (pre: the reverse of the
   * evaluation order; eval and post: that order) */
  const ddh_comp **pass[3];
  int npass[3];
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
  int ncurves;
  ddh_table *curves; /* the components' curves (P_CURVE: t holds x); owned */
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

/* An output function for components whose outputs are their scratch values (rhs.c). */
void ddh_out_scratch(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                     double *y);

/* after an excavator's front (c) on a swing is evaluated: its inertia about the swing axis
 * [kg m^2] and that inertia's rate [kg m^2/s] (0, 0 without a swing) */
void ddh_excavator_swing(const ddh_comp *c, const ddh_work *w, double *jf, double *jdot);
/* a battery's current out of it [A] and its SOC in state x (battery.c) */
double ddh_battery_reading(const ddh_model *m, const ddh_comp *c, const double *x, double *soc);
/* after an evaluation: the torque the rest of a pmsm's shaft node draws from it [N m] */
double ddh_pmsm_load_torque(const ddh_model *m, const ddh_comp *c, const ddh_work *w);
/* a drive that samples every ts tells its pmsm (c) that its torque reference is held that
 * long; a sampled current loop then runs its samples within each interval; the longest
 * fixed step the motor's equations allow under it [s] */
double ddh_pmsm_hold(ddh_comp *c, double ts);
/* what a drive reads off a pmsm's converter at (t, x) under the inputs in w: current [A],
 * voltage [V], DC voltage [V]; from the motor's own states, no evaluation of the network */
void ddh_pmsm_readings(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                       const ddh_work *w, double *current, double *voltage, double *v_dc);

/* what a reference parameter of c holds (a port's node, a shaft's, a load's or another
 * component's index), -1 if it is unset or p is not a reference */
static inline int ddh_comp_ref(const ddh_comp *c, const ddh_param *p) {
  if (p->kind != P_NODE && p->kind != P_SHAFT && p->kind != P_LOAD && p->kind != P_COMP) {
    return -1;
  }
  return *(const int *)((const char *)&c->u + p->off);
}

/* the state of node i in x: pressure (a tank's node: its fixed pressure), voltage, or
 * speed (a driven shaft: its source's over the ratio) */
static inline double ddh_node_p(const ddh_model *m, int i, const double *x) {
  double r = 1.0;
  while (m->node[i].kin_from >= 0) {
    r *= m->node[i].kin_ratio;
    i = m->node[i].kin_from;
  }
  return (m->node[i].fixed ? m->node[i].p_fixed : x[m->node[i].x]) / r;
}

/* what turns with rotational node i in an evaluation, in its terms: its fixed inertia and
 * what the state adds (after the eval pass) [kg m^2] */
static inline double ddh_node_inertia(const ddh_model *m, const ddh_work *w, int i) {
  return m->node[i].j_total + w->jv[i];
}

/* the kinematic viscosity of the oil in hydraulic node i [m^2/s]: at its thermal node's
 * temperature, or the fluid's */
static inline double ddh_node_viscosity(const ddh_model *m, int i, const double *x) {
  /* (the right-hand side takes it once per thermal node: rhs.c) */
  int th = m->node[i].thermal;
  return th >= 0 ? ddh_fluid_viscosity(&m->fluid, ddh_node_p(m, th, x)) : m->fluid.viscosity;
}


#endif
