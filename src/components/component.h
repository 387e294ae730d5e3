/* component.h - the component interface (internal): parameter tables, ledger items and
 * their roles, ratings, inputs, component roles, the type record ddh_ctype with its hooks,
 * and the work area one evaluation fills. A component type is one file in src/components/
 * that fills one ddh_ctype; nothing outside src/components/ asks which type a component
 * is. Depends on base.h only (the model and its components are forward declarations). */
#ifndef DDH_INTERNAL_COMPONENT_H
#define DDH_INTERNAL_COMPONENT_H

#include "base.h"
#include "ddhc.h"

typedef struct ddh_model ddh_model;
typedef struct ddh_comp ddh_comp;
typedef struct ddh_work ddh_work;

/* ---------- parameter tables ---------- */
/* P_CHOICE: one word of the '|'-separated list in `shown`, stored as its index (int);
 * def is the default's index. P_COMP: any component, by name. P_SHAFT: a shaft, named as
 * a rotational node or as a component with the shaft role (its shaft node); compiled to
 * the node's index. P_CURVE: a curve y(x) written in the component as rows [[x, y], ...],
 * x strictly increasing, linear in between and held beyond its ends; `si` and `shown` give
 * the units of both columns as "x|y", lo and hi bound y; stored as an int, the index of
 * the model's curve (ddh_model_curve), -1 if not given. */
enum { P_REAL, P_NODE, P_SHAFT, P_LOAD, P_TABLE, P_CHOICE, P_COMP, P_CURVE };
#define PF_REQ 1u    /* must be given */
#define PF_OPT 2u    /* may stay unset (NaN): "not given" */
#define PF_LOX 4u    /* lower bound excluded */
#define PF_HIX 8u    /* upper bound excluded */
#define PF_ANGLE 16u /* value involves an angle: the unit must name one (rev, rad, rpm) */
#define PF_PORTOPT 32u
#define PF_DC 64u /* a port on an electrical DC node (ports without it are hydraulic) */
#define PF_ROT 128u /* a port on a rotational node (a shaft) */
#define PF_THERM 1024u /* a port on a thermal node */
/* a value that may also be given as two points [[x, y], [x, y]] (the fluid's viscosity at
 * two temperatures): the section's compile step reads that form */
#define PF_POINTS 2048u
/* the component's own shaft (DDH_ROLE_SHAFT): naming the component names this port's node;
 * left out, the compiler makes the node, named COMPONENT_shaft */
#define PF_SHAFTNODE 256u
/* the component drives this port's node kinematically (a gearbox's output): the node has no
 * state, and the component is evaluated after all else on it (it reads their torques) */
#define PF_DRIVES 512u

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
  /* the cold start's warm-up: start and end [s] (NaN: not yet), the oil's temperature then
   * [K], the motor's net electrical energy at its start and over it [J] */
  double warm_t0, warm_t1, warm_T0, warm_T1, warm_e0, warm_energy;
} ddh_drive_state;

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
/* the units of column col (0: x, 1: y) of a P_CURVE parameter as a P_REAL one, its strings
 * in si and shown (n bytes each): compile.c */
void ddh_curve_column(const ddh_param *p, int col, ddh_param *out, char *si, char *shown,
                      size_t n);
/* a channel's SI unit from its column suffix (m3_s -> m3/s, Nm -> N.m): compile.c */
void ddh_chan_unit(const char *suffix, char *out, size_t n);
extern const int ddh_ctrl_nchans;

/* a ledger item's kind: its place in the energy balance, or (mass, charge) a quantity that
 * is not energy: oil mass [kg], electric charge [C] */
enum { EQ_LOSS, EQ_STORE, EQ_SUPPLY, EQ_RETURN, EQ_BOUNDARY, EQ_INFO, EQ_MASS, EQ_CHARGE };
/* What a ledger item means to the energy audit, besides its kind: a loss's group,
 * DDH_LG(DDH_LOSS_...), or one of the roles below; 0: nothing in particular. */
#define DDH_LG(g) ((g) + 1)
enum {
  DDH_QR_DC_IN = 64, /* drawn from the DC supply or bus */
  DDH_QR_DC_OUT,     /* returned to the DC supply or bus */
  DDH_QR_TERMINAL,   /* electrical energy at a machine's terminals */
  DDH_QR_SHAFT,      /* mechanical work delivered to a shaft (the paper's E_mech) */
  DDH_QR_HYDRAULIC,  /* hydraulic work on an actuator (the paper's E_hydr, absolute) */
  DDH_QR_FUEL,       /* fuel energy at its lower heating value (an engine's supply) */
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
                              its first state its rotor's angle, its first channel the speed */
  DDH_ROLE_PUMP = 4u,      /* a displacement machine; its data a ddh_pump (u.pump) */
  DDH_ROLE_POTENTIAL = 8u, /* its stored energy is potential energy (a payload) */
  DDH_ROLE_SHAFT = 16u,    /* has a shaft others attach to by naming it (P_SHAFT): its port
                              flagged PF_SHAFTNODE */
  DDH_ROLE_LOAD = 32u,     /* rides on a load port (P_LOAD): its mass and force in lm, lf */
  DDH_ROLE_DRIVE = 64u,    /* a drive's control program; its data a ddh_drive (u.drive) */
  DDH_ROLE_MECHANISM = 128u, /* a load carried by several cylinders whose accelerations it
                                solves together (its post pass) from their rod forces in fa;
                                its force against each one's extension in lf[cylinder] */
  DDH_ROLE_ROTARY = 256u,    /* a machine's rotary actuator (a swing): its first state and
                                channel its angle, its channels 1 and 2 its speed and the
                                torque that turns it (ddh compare counts it with the
                                cylinders) */
};

typedef struct ddh_ctype {
  const char *name, *summary;
  unsigned roles; /* DDH_ROLE_* */
  const ddh_param *par;
  int npar;
  int nx;
  /* a component whose states depend on its parameters: how many of the nx it has (after
   * setup; NULL: all of them) */
  int (*nx_of)(const ddh_model *m, const ddh_comp *c);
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
  /* a load (DDH_ROLE_LOAD): the slot of its record that records `by` as its carrier (a
   * cylinder, or a boom for a mass at its tip), NULL if it cannot ride on by; with by NULL,
   * forget every carrier (compile.c, before it makes the links). Its setup then refuses a
   * load that nothing, or too much, carries. */
  int *(*carrier)(ddh_comp *load, const ddh_comp *by);
  /* after every setup: the inertia it adds to the shaft nodes it turns with (a rotor's, a
   * pump's, a gearbox's on its input), before the driven shafts' inertias are reflected
   * onto their sources (compile.c) */
  void (*attach)(ddh_model *m, const ddh_comp *c);
  /* a discrete controller with its own clock (an energy management): nds doubles of
   * discrete state (in the simulation data, in its snapshots), its sample period, their
   * values at the start, and one sample at t: it reads the state x and sets the inputs of
   * what it commands in w (the run loop stops the integrator at every sample) */
  int nds;
  double (*period)(const ddh_comp *c);
  void (*sample_reset)(const ddh_model *m, const ddh_comp *c, double *ds);
  void (*sample)(const ddh_model *m, const ddh_comp *c, double t, const double *x, ddh_work *w,
                 double *ds);
  /* what positions a cylinder (a drive, an operator): that cylinder's component index, and
   * in *ref the index among its own channels of the position reference it follows (-1:
   * none this instance) */
  int (*tracks)(const ddh_model *m, const ddh_comp *c, int *ref);
} ddh_ctype;
#define DDH_BREAKS_MAX 2

extern const ddh_ctype ddh_type_pmsm, ddh_type_pump, ddh_type_gearbox, ddh_type_cylinder,
    ddh_type_accumulator, ddh_type_mass, ddh_type_boom, ddh_type_check_valve, ddh_type_relief_valve,
    ddh_type_orifice, ddh_type_hose, ddh_type_tank, ddh_type_holding_valve, ddh_type_dc_source,
    ddh_type_drive, ddh_type_ambient, ddh_type_thermal_conductance, ddh_type_cooler, ddh_type_battery,
    ddh_type_supercapacitor, ddh_type_dc_dc, ddh_type_brake_chopper, ddh_type_dc_load,
    ddh_type_engine, ddh_type_generator, ddh_type_ems, ddh_type_excavator, ddh_type_ls_pump,
    ddh_type_ls_valve, ddh_type_operator, ddh_type_swing;
extern const ddh_ctype *const ddh_ctypes[];
extern const int ddh_nctypes;
const ddh_ctype *ddh_ctype_find(const char *name);

typedef struct ddh_fluid {
  double density;        /* liquid density at reference pressure [kg/m^3] */
  double bulk_modulus;   /* isothermal bulk modulus of the liquid [Pa] */
  double air_fraction;   /* entrained air volume fraction at reference pressure [-] */
  double air_index;      /* polytropic index of the entrained air [-] */
  double viscosity;      /* kinematic viscosity at `temperature` [m^2/s] */
  double temperature;    /* the oil's temperature where no thermal node sets it [K] */
  double specific_heat;  /* [J/(kg K)] */
  bool walther;          /* viscosity given at two temperatures: Walther's relation */
  int grade;             /* ISO VG grade (index into fluid.c's list), 0: none */
  double vi;             /* its viscosity index, NaN: 100 */
  double walther_a, walther_b; /* log10 log10(nu [cSt] + 0.7) = a - b log10(T [K]) */
  double expansion;      /* volumetric thermal expansion of the liquid [1/K] */
  double bulk_tc;        /* the bulk modulus's temperature coefficient [1/K] */
  double t_ref;          /* temperature of density and bulk_modulus [K] */
  bool thermal_props;    /* derived: expansion or bulk_tc set, and oil with a temperature */
  double ref_pressure;   /* reference (absolute) pressure of density/air fraction [Pa] */
  double vapour_pressure; /* below this a node counts as cavitating [Pa] */
  double air_release;    /* below this dissolved air comes out of the oil [Pa] */
  double air_ratio;      /* derived: air_fraction/(1-air_fraction) [-] */
} ddh_fluid;

/* fluid properties at absolute pressure p: mixture density [kg/m^3], d(rho)/dp */
void ddh_fluid_props(const ddh_fluid *f, double p, double *rho, double *drho);
/* the same at temperature T [K], and d(rho)/dT at p [kg/(m^3 K)] */
void ddh_fluid_props_t(const ddh_fluid *f, double p, double T, double *rho, double *drho,
                       double *drhot);
/* kinematic viscosity at temperature T [K] (the constant viscosity unless given at two
 * temperatures) [m^2/s] */
double ddh_fluid_viscosity(const ddh_fluid *f, double T);
/* Walther's coefficients through (T1, nu1) and (T2, nu2) [K, m^2/s] */
void ddh_walther_fit(double t1, double nu1, double t2, double nu2, double *a, double *b);
/* the temperature at which the fluid has kinematic viscosity nu [K]; NaN without Walther's
 * relation (a constant viscosity) */
double ddh_fluid_temperature_at(const ddh_fluid *f, double nu);
/* ASTM D2270: the viscosity index of an oil of kinematic viscosities nu40 at 40 degC and
 * nu100 at 100 degC [m^2/s], and the nu100 [m^2/s] that gives an oil of nu40 the index vi;
 * NaN where nu100 is outside 2..30 cSt (the rows of the table ddh holds) */
double ddh_viscosity_index(double nu40, double nu100);
double ddh_viscosity_at_100(double nu40, double vi);
/* the midpoint viscosity of ISO 3448 grade g (fluid.grade's index, 1 = VG2) [m^2/s] */
double ddh_grade_viscosity(int g);

/* ---------- the work area of one evaluation (part of ddh_data) ---------- */
struct ddh_work {
  double t;
  double *p, *rho, *drho; /* per node: pressure [Pa] (DC node: voltage [V], rotational: speed
                             [rad/s]), density, drho/dp */
  double *idc;            /* per node: net current into a DC node [A] */
  double *mdot;  /* per node: net mass inflow [kg/s] */
  double *qvol;  /* per node: net volumetric inflow as the components see it [m^3/s] */
  double *dvdt;  /* per node: rate of growth of chamber volumes [m^3/s] */
  double *cacc;  /* per node: accumulator oil capacitance d(V_oil)/dp [m^3/Pa] */
  double *vsp;   /* per node: liquid-filled volume incl. chambers and accumulators [m^3] */
  double *pdot;  /* per node: dp/dt [Pa/s] */
  double *tq;    /* per node: net torque applied to a rotational node [N m] (what a load
                    draws counts negative) */
  double *heat;  /* per node: net heat flow into a thermal node [W] */
  double *jv;    /* per rotational node: inertia that varies with the state (a front's about
                    its swing axis) [kg m^2]; components add theirs in the eval pass, then
                    rhs.c reflects each driven shaft's onto its source, as j_total is */
  double *nu;    /* per hydraulic node: the oil's kinematic viscosity [m^2/s] */
  double *dx;    /* the state derivatives being made (a post pass may set its own) */
  const int *th; /* per node: the thermal node of its oil, -1 none (NULL: no node has one) */
  double cp;     /* the oil's specific heat [J/(kg K)] */
  double *lm;    /* per load: effective mass at the rod [kg] */
  double *ldm;   /* per load: d(mass)/dx [kg/m] */
  double *lf;    /* per load: force against extension (gravity) [N]; a mechanism's per
                    cylinder */
  double *fa;    /* per cylinder on a mechanism: the net force its oil, seals and end stops
                    put on the rod [N] */
  double *sc;    /* per component scratch (flows, torques for outputs) */
  double *qd;    /* quadrature derivatives: loss powers [W] */
  double *in_speed, *in_torque; /* per component inputs, NaN = scenario */
  double *in_heat;              /* per motor: torque-free heating current [A], NaN = none */
  double *drhot;                /* per node: d(rho)/dT at its pressure (thermal_props) */
  double *in_cmd; /* per component command (valve opening 0..1), NaN = default */
  double *in_force, *in_mass; /* per mass: external force [N], mass [kg]; NaN = none */
  const double *ds; /* the sampled components' discrete states (what each sample holds) */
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
  /* the heat the oil carries, where its two ends have oil temperatures of their own:
   * rho Q c_p T of the upstream end */
  if (w->th && w->th[a] != w->th[b] && w->th[a] >= 0 && w->th[b] >= 0) {
    double hf = rho * q * w->cp * (q > 0 ? w->p[w->th[a]] : w->p[w->th[b]]);
    w->heat[w->th[a]] -= hf;
    w->heat[w->th[b]] += hf;
  }
}
/* smooth sign and magnitude (regularizations, documented per component) */
/* tanh(v/eps); beyond |v/eps| = 22 it is +-1 in double precision (as glibc's tanh returns
 * it), without the call */
static inline double ddh_ssign(double v, double eps) {
  double a = v / eps;
  return a > 22.0 ? 1.0 : a < -22.0 ? -1.0 : tanh(a);
}
static inline double ddh_sabs(double v, double eps) { return sqrt(v * v + eps * eps) - eps; }
/* a two-port component's setup: DDH_OK if its ports (named `ports`, "a and b") name two
 * nodes, else the netlist error that says which (node.c) */
ddh_status ddh_two_nodes(const ddh_model *m, const ddh_comp *c, int a, int b, const char *ports,
                         ddh_error *err);


#endif
