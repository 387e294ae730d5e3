/* components.h - the parameter record of each component type (SI, immutable once
 * compiled) and the flow laws that several components share. Included by internal.h. */
#ifndef DDH_COMPONENTS_H
#define DDH_COMPONENTS_H

#include <math.h>

/* Named state indices, from a component's first state (ddh_comp.x): what other parts read
 * of a cylinder (DDH_ROLE_CYLINDER) and of a motor (DDH_ROLE_MOTOR: its rotor's angle; its
 * speed is its shaft node's), and a pmsm's own. */
enum { DDH_CYL_POSITION, DDH_CYL_VELOCITY };
enum { DDH_MOTOR_ANGLE };
enum {
  DDH_PMSM_ANGLE = DDH_MOTOR_ANGLE,
  DDH_PMSM_CURRENT,
  DDH_PMSM_SPEED_INTEGRAL,
  DDH_PMSM_CURRENT_INTEGRAL,
};

/* PMSM servo motor with its frequency converter and the drive's speed loop (pmsm.c) */
typedef struct ddh_pmsm {
  double kt;               /* torque constant, torque per torque-producing amp [N m/A] */
  double resistance;       /* winding resistance, line to line [ohm] */
  double r_temp, r_alpha;  /* its temperature [K] and temperature coefficient [1/K] */
  double inductance;       /* winding inductance, line to line [H] */
  double inertia;          /* rotor inertia [kg m^2] */
  double torque_max;       /* peak torque, the speed loop's limit [N m] */
  double torque_rated;     /* rated (continuous) torque [N m] */
  double speed_max;        /* maximum speed; references are clamped to it [rad/s] */
  double speed_rated;      /* nominal speed [rad/s] */
  double friction_torque;  /* bearing Coulomb friction [N m] */
  double viscous_friction; /* bearing viscous friction [N m s/rad] */
  int oil_lubricated;      /* 1: a wet motor, its viscous friction follows the oil's viscosity */
  double iron_hysteresis;  /* hysteresis iron loss as a torque [N m] */
  double iron_eddy;        /* eddy-current iron loss as a torque per speed [N m s/rad] */
  double speed_smoothing;  /* regularization speed of sign(omega) [rad/s] */
  double dc_voltage;       /* DC-bus voltage without a bus node [V] */
  int bus;                 /* the DC node the converter draws from, -1: ideal at dc_voltage */
  int shaft;               /* the rotational node it turns (made by the compiler if not given) */
  double conv_idle;        /* converter standing loss [W] */
  double conv_switch;      /* converter switching loss per amp [W/A] */
  double conv_resistance;  /* converter conduction loss resistance [ohm] */
  double current_bw;       /* current-loop bandwidth [1/s] (given in Hz) */
  double current_ts;       /* the current loop's sample time [s]; 0: continuous */
  double hold;             /* a sampled loop's torque reference is held this long (its drive's
                              sample, 0: none): the loop's samples run within it */
  int nsub;                /* current samples in each held interval (1: one) */
  double speed_kp;         /* speed-loop proportional gain [N m s/rad] */
  double speed_ki;         /* speed-loop integral gain [N m/rad] */
  /* derived */
  double r_eq, l_eq;   /* equivalent single-axis resistance [ohm], inductance [H] */
  double u_max;        /* largest equivalent voltage the converter can apply [V] */
  double kp_i, ki_i;   /* current PI gains [V/A], [V/(A s)] */
  int table_speed;     /* scenario speed table, -1: none */
  int table_torque;    /* scenario torque table, -1: none */
} ddh_pmsm;

/* External gear pump/motor, four-quadrant (pump.c) */
typedef struct ddh_pump {
  int shaft, a, b, drain; /* shaft node; nodes of ports a (inlet at w>0), b, drain */
  double displacement;    /* [m^3/rad] */
  double leak_internal;   /* laminar a<->b leakage coefficient at viscosity_ref [m^3/(s Pa)] */
  double leak_external;   /* laminar port->drain coefficient, each port [m^3/(s Pa)] */
  double eta_v, eta_hm;   /* datasheet efficiencies at the rated point [-], NaN: not given */
  double rated_speed;     /* [rad/s] */
  double rated_dp;        /* [Pa] */
  double external_fraction; /* share of the leakage that goes to the drain [-] */
  double drag_leakage;      /* speed-driven (Couette) share of D|w| sent to the drain [-] */
  double friction_torque;   /* Coulomb torque loss [N m] */
  double viscous_friction;  /* viscous torque loss [N m s/rad] */
  double pressure_loss;     /* torque loss per ideal torque D*|dp| [-] */
  double viscosity_ref;     /* viscosity the leakage coefficients refer to [m^2/s] */
  double inertia;           /* [kg m^2] */
  double max_pressure;      /* datasheet limit [Pa] */
  double min_inlet;         /* datasheet minimum inlet (suction) pressure, absolute [Pa] */
  double max_visc_start, max_visc; /* datasheet viscosity limits [m^2/s], NaN: not rated */
  double start_speed, start_dp;    /* a start's conditions: up to this speed [rad/s] and
                                      pressure difference [Pa] only max_visc_start applies */
  double drain_limit;       /* leakage-line pressure limit, continuous, gauge [Pa] */
  double drain_limit_short; /* leakage-line pressure limit, short-term, gauge [Pa] */
  double min_speed, max_speed; /* datasheet speed range [rad/s] */
  double speed_smoothing;   /* regularization of sign(omega) [rad/s] */
  double ki, ke;            /* derived: coefficients at the fluid's viscosity */
} ddh_pump;

/* Gearbox between a motor and pumps (gearbox.c) */
typedef struct ddh_gearbox {
  int input, output;      /* shaft nodes: the one driving it, the one it drives */
  double ratio;           /* input speed / output speed [-] */
  double efficiency;      /* torque efficiency, both directions [-] */
  double inertia;         /* on the input side [kg m^2] */
  double speed_smoothing; /* [rad/s] */
} ddh_gearbox;

/* Asymmetric double-acting cylinder (cylinder.c) */
typedef struct ddh_cylinder {
  int cap, rod, load;       /* nodes of the chambers; the load component */
  double piston_d, rod_d;   /* diameters [m] */
  double stroke;            /* [m] */
  double dead_cap, dead_rod; /* chamber volumes at the ends of the stroke [m^3] */
  double x0;                /* initial extension [m] */
  double piston_mass;       /* piston + rod (inertia only) [kg] */
  double fc, fs, vs, bv;    /* Coulomb [N], static [N], Stribeck velocity [m/s], viscous [N s/m] */
  double v_eps;             /* friction regularization velocity [m/s] */
  double leakage;           /* cap<->rod laminar leakage [m^3/(s Pa)] */
  double k_stop;            /* end-stop stiffness [N/m] */
  double c_stop;            /* end-stop Hunt-Crossley damping [N s/m^2] */
  double a1, a3, arod;      /* derived areas: piston, annulus, rod [m^2] */
  double max_pressure;      /* rated chamber pressure [Pa], NaN: not rated */
  int mech;                 /* derived: its load is a mechanism that solves its acceleration */
} ddh_cylinder;

/* Gas-charged diaphragm accumulator (accumulator.c) */
typedef struct ddh_accumulator {
  int port;
  double volume;    /* gas volume when empty [m^3] */
  double precharge; /* gas precharge pressure (absolute) [Pa] */
  double index;     /* polytropic index [-] */
  double band;      /* empty/filling regularization band, fraction of precharge [-] */
  double gas_loss_at;   /* the gas starts to leak at this time [s], NaN: never */
  double gas_loss_fraction; /* share of the gas lost in the end [-] */
  double gas_loss_time; /* time constant of the leak [s] */
  double max_pressure;  /* rated pressure [Pa], NaN: not rated */
  double tau;           /* the gas's thermal time constant [s], NaN: polytropic */
  double kappa;         /* the gas's heat capacity ratio (thermal mode) [-] */
  double t_pre;         /* the precharge's temperature [K] */
  double t_shell;       /* the shell's temperature without a heat node [K] */
} ddh_accumulator;

/* Loads: a mass on the rod (mass.c) and a planar boom with a tip load (boom.c) */
typedef struct ddh_mass {
  double mass;  /* [kg] */
  double angle; /* inclination of the cylinder axis above horizontal [rad] */
  double sin_angle; /* derived */
  int cyl;      /* derived: the cylinder carrying it, or -1 */
  int boom;     /* derived: the boom carrying it at its tip, or -1 */
} ddh_mass;

typedef struct ddh_boom {
  int tip;               /* mass component at the tip, or -1 */
  double boom_mass;      /* [kg] */
  double boom_length;    /* pivot to tip [m] */
  double boom_cg;        /* pivot to the boom's centre of gravity [m] */
  double boom_inertia;   /* about its centre of gravity [kg m^2], NaN: slender rod */
  double tip_length;     /* pivot to the tip load [m], NaN: boom_length */
  double base_x, base_y; /* cylinder base pin relative to the pivot [m] */
  double attach_radius;  /* rod pin, along the boom from the pivot [m] */
  double attach_offset;  /* rod pin, perpendicular to the boom [m] */
  double retracted_length; /* pin-to-pin length of the cylinder at zero extension [m] */
  /* derived */
  int cyl;
  double rp, phip, rb, phib; /* polar coordinates of the rod pin (boom frame) and base */
  double jp;                 /* inertia about the pivot incl. tip load [kg m^2] */
  double moment;             /* g * (first moment of mass about the pivot) [N m] */
} ddh_boom;

/* A variable-displacement pump with load sensing and a pressure cut-off (ls_pump.c) */
typedef struct ddh_ls_pump {
  int shaft, inlet, outlet, ls; /* the shaft; suction, delivery and load-sensing nodes */
  double dmax;                  /* largest displacement [m^3/rad] */
  double margin;                /* the LS margin: delivery above the LS pressure [Pa] */
  double cutoff;                /* delivery pressure (gauge) where the cut-off destrokes [Pa] */
  double cut_band;              /* the cut-off's proportional band [Pa] */
  double tau;                   /* the displacement's time constant at full error [s] */
  double tmax;                  /* torque limiter (power control) [N m], NaN: none */
  double eta_v, eta_hm;         /* datasheet efficiencies at rated speed and pressure */
  double rated_speed, rated_dp; /* their point [rad/s], [Pa] */
  double inertia;               /* rotating group [kg m^2] */
  double eps0;                  /* displacement at t = 0, fraction of dmax */
  double kleak, cp;             /* derived: leakage [m^3/(s Pa)], torque loss per ideal torque */
} ddh_ls_pump;

/* A directional valve section of a load-sensing block, with its individual pressure
 * compensator and its shuttle into the LS line (ls_valve.c) */
typedef struct ddh_ls_valve {
  int p, t, a, b, ls;     /* supply, tank, work ports, LS line */
  double area;            /* metering area of a fully open edge, meter-in [m^2] */
  double out_a, out_b;    /* meter-out areas A -> T and B -> T over the meter-in area [-] */
  double relief;          /* the port reliefs' set pressure, gauge [Pa], NaN: none */
  double relief_band;     /* their override to fully open [Pa] */
  double anticav;         /* anti-cavitation checks' area over the meter-in area [-] */
  double cd;              /* discharge coefficient [-] */
  double compensator;     /* the compensator's metering pressure drop [Pa], NaN: none */
  double overlap;         /* spool travel with all edges closed, fraction of full [-] */
  double tau;             /* the spool's time constant [s] */
  double ls_area;         /* the shuttle's flow area into the LS line [m^2] */
  double p_trans;         /* laminar-turbulent transition [Pa] */
  double cmd0;            /* command without an operator or input, -1..1 */
} ddh_ls_valve;

/* An operator at a lever: a sampled proportional law from a cylinder's position error (or
 * a swing's angle error) to a valve's spool command (or a motor's speed request)
 * (operator.c) */
typedef struct ddh_operator {
  int valve, motor;       /* what it moves: a valve section's spool, or a motor's speed */
  int cylinder, swing;    /* what it watches */
  int reference;          /* curve: the cylinder's position against time */
  int angle_reference;    /* curve: the swing's angle against time */
  double gain;            /* command per metre of error [1/m] */
  double feedforward;     /* command per m/s of the reference's speed [s/m] */
  double deadband;        /* position error it leaves alone [m] */
  double angle_gain;      /* command per radian of error [1/rad] */
  double angle_feedforward; /* command per rad/s of the reference's speed [s/rad] */
  double angle_deadband;  /* angle error it leaves alone [rad] */
  double full_speed;      /* the motor's speed at full lever [rad/s] */
  double period;          /* sample time [s] */
  double lag;             /* the lever's time constant [s] (0: none) */
} ddh_operator;

/* An excavator's upper structure on its slewing ring (swing.c) */
enum { DDH_SWING_ANGLE };
typedef struct ddh_swing {
  int shaft;              /* the rotational node it turns with (a swing gear's output) */
  double inertia;         /* about the swing axis [kg m^2] (with a front: without it) */
  int front;              /* the excavator's front it carries (-1: none) */
  double front_radius;    /* the front's boom foot pin, forward of the swing axis [m] */
  double friction_torque; /* the slewing ring's Coulomb friction [N m] */
  double viscous;         /* its viscous friction [N m s/rad] */
  double speed_smoothing; /* [rad/s] */
  double angle0;          /* [rad] */
} ddh_swing;

/* An excavator's front (excavator.c): boom, arm and bucket, a planar chain of links on
 * revolute joints, each turned by a cylinder pinned to it and to the link before it */
enum { DDH_EXC_BOOM, DDH_EXC_ARM, DDH_EXC_BUCKET, DDH_EXC_LINKS };
typedef struct ddh_exc_link {
  int cyl;                 /* the cylinder that turns it */
  double length;           /* its joint to the next joint (the bucket: to its tip) [m] */
  double mass;             /* [kg] */
  double cg_x, cg_y;       /* centre of gravity in its frame [m], NaN x: half the length */
  double inertia;          /* about its centre of gravity [kg m^2], NaN: slender rod */
  double base_x, base_y;   /* the cylinder's base pin, in the frame of the link before [m] */
  double rod_x, rod_y;     /* its rod pin, in this link's frame [m] */
  double retracted_length; /* pin-to-pin at zero extension [m] */
  int turn;                /* extending turns the link 0: counter-clockwise, 1: clockwise */
  /* derived: the pins in polar form about the joint, the turning sense, the piston mass */
  double ra, aa, rb, ab, sigma, mp;
} ddh_exc_link;

/* the bucket's four-bar linkage: a rocker pinned to the arm and a coupler pinned to the
 * bucket, the cylinder's rod on the joint between them */
typedef struct ddh_exc_fourbar {
  double rocker_x, rocker_y;       /* the rocker's pin on the arm, from the arm's joint [m],
                                      NaN x: no linkage (the rod pinned to the bucket) */
  double rocker, coupler;          /* their lengths [m] */
  int rocker_side, coupler_side;   /* 0: counter-clockwise, 1: clockwise (see excavator.c) */
  /* derived: the rocker's pin and the cylinder's base pin about the bucket's joint */
  double ax, ay, ca, gamma, s1, s2;
} ddh_exc_fourbar;

typedef struct ddh_excavator {
  ddh_exc_link l[DDH_EXC_LINKS];
  ddh_exc_fourbar fb;
  double payload;                /* mass in the bucket [kg] */
  double payload_x, payload_y;   /* its centre of gravity in the bucket's frame [m] */
  int dig;                       /* curve: the soil's force on the bucket tip against time */
  double dig_angle;              /* the direction of that force, from the forward axis [rad] */
  int carried[DDH_EXC_LINKS];    /* derived: the cylinders that name it as their load */
  int ncarried;
  int swing;                     /* derived: the swing that names it as its front (-1) */
} ddh_excavator;

/* a cylinder between two pins at radii ra, rb from a joint: the joint angle psi between
 * them for pin-to-pin length s, turning the sense sigma (+1: psi in (0, pi)), and
 * d psi/ds, d^2 psi/ds^2 (boom.c) */
void ddh_pin_joint(double ra, double rb, double s, double sigma, double *psi, double *d1,
                   double *d2);

/* Check valve and pressure-relief valve (check_valve.c, relief_valve.c) */
typedef struct ddh_valve {
  int a, b;           /* inlet, outlet */
  double crack;       /* cracking / set pressure difference a-b [Pa] */
  double range;       /* pressure rise from cracked to fully open [Pa] */
  double area;        /* fully open flow area [m^2] */
  double cd;          /* discharge coefficient [-] */
  double leak;        /* closed-valve area, fraction of area [-] */
  double p_trans;     /* laminar-turbulent transition pressure difference [Pa] */
} ddh_valve;

/* Fixed orifice (orifice.c), hose or pipe resistance (hose.c), tank (tank.c) */
typedef struct ddh_orifice {
  int a, b;
  double diameter, cd, p_trans; /* [m], [-], [Pa] */
  double opens_at;              /* closed before this time (a rupture) [s], NaN: always open */
  double opening_time;          /* it opens over this time [s] */
  double area;                  /* derived [m^2] */
} ddh_orifice;

/* Load-holding valve: a solenoid poppet commanded open/closed (holding_valve.c) */
typedef struct ddh_holding_valve {
  int a, b;               /* pump side, cylinder side */
  double diameter, cd, p_trans; /* open flow area as a diameter [m], [-], [Pa] */
  double response_time;   /* first-order time constant of the poppet [s] */
  double leak;            /* closed area, fraction of the open one [-] */
  double cmd0;            /* command while nothing commands it, 0 closed .. 1 open [-] */
  double area;            /* derived [m^2] */
} ddh_holding_valve;

typedef struct ddh_hose {
  int a, b;
  double length, diameter; /* [m] */
  double friction_factor;  /* turbulent Darcy friction factor [-] */
  double minor_loss;       /* sum of minor-loss coefficients [-] */
  double rl, rt;           /* derived: laminar [Pa s/m^3], turbulent [Pa s^2/m^6] */
} ddh_hose;

typedef struct ddh_tank {
  int port;
  double pressure; /* absolute [Pa] */
} ddh_tank;

/* Sharp-edged orifice flow [m^3/s] with a laminar region below p_trans, so that
 * dQ/d(dp) stays finite at dp = 0 (Q = cd*A*sqrt(2/rho)*dp/(dp^2+p_trans^2)^(1/4)). */
static inline double ddh_orifice_law(double cd_area, double dp, double rho, double p_trans) {
  return cd_area * dp * sqrt(2.0 / (rho * sqrt(dp * dp + p_trans * p_trans)));
}

/* C1 opening 0..1 for s in [0,1]: 3s^2 - 2s^3 */
static inline double ddh_smoothstep(double s) {
  if (s <= 0.0) {
    return 0.0;
  }
  if (s >= 1.0) {
    return 1.0;
  }
  return s * s * (3.0 - 2.0 * s);
}

/* Ideal DC voltage source behind a series resistance, on a DC node (dc_source.c) */
typedef struct ddh_dc_source {
  int port;          /* the DC node */
  double voltage;    /* open-circuit voltage [V] */
  double resistance; /* series resistance [ohm] */
  int one_way;       /* 1: supply only (a diode rectifier) */
} ddh_dc_source;

/* Battery: OCV(SOC), R0, one RC pair (battery.c) */
typedef struct ddh_battery {
  int port;             /* the DC node */
  double capacity;      /* [C] (given in A h) */
  int ocv;              /* open-circuit voltage curve over SOC (model curve), -1: nominal */
  double nominal;       /* constant open-circuit voltage [V], NaN: the curve */
  double r0, r1, c1;    /* series resistance, RC pair [ohm, ohm, F] */
  double soc0;          /* initial state of charge [-] */
  double i_dis, i_chg;  /* current ratings [A], NaN: none */
  double soc_min, soc_max; /* SOC ratings [-], NaN: none */
} ddh_battery;

/* Supercapacitor bank behind its ESR (supercapacitor.c) */
typedef struct ddh_supercap {
  int port;
  double capacitance, esr, v0, vmax; /* [F, ohm, V, V] */
} ddh_supercap;

/* DC/DC converter a -> b holding b at a set-point (dc_dc.c) */
typedef struct ddh_dcdc {
  int a, b;
  double vref, droop, imax, eta, idle; /* [V, ohm, A, -, W] */
} ddh_dcdc;

/* Braking resistor switched in above a threshold (brake_chopper.c) */
typedef struct ddh_chopper {
  int port;
  double resistance, von, band, pmax; /* [ohm, V, V, W] */
} ddh_chopper;

/* Constant-current or constant-power DC load (dc_load.c) */
typedef struct ddh_dcload {
  int port;
  double current, power; /* [A] or [W], the other NaN */
} ddh_dcload;

/* Diesel engine with governor and Willans-line fuel (engine.c) */
typedef struct ddh_engine {
  int shaft;        /* its rotational node */
  double inertia;   /* [kg m^2] */
  int tmax;         /* full-load torque curve over speed (model curve), -1: unlimited */
  double speed_ref; /* governed speed [rad/s] */
  double kp, ki;    /* governor gains [N m s/rad], [N m/rad] */
  double tf0, bf;   /* friction [N m], [N m s/rad] */
  double eta;       /* indicated efficiency (the Willans line's slope) [-] */
  double lhv, rho_f; /* fuel's lower heating value [J/kg], density [kg/m^3] */
  double ws;        /* friction's speed smoothing [rad/s] */
} ddh_engine;

/* Generator with active rectifier holding a DC node (generator.c) */
typedef struct ddh_generator {
  int shaft, bus;
  double inertia, vref, imax, kp, ki, eta, idle, wmin;
} ddh_generator;

/* Energy management: genset on/off by SOC, power follower (ems.c) */
typedef struct ddh_ems {
  int battery, engine, generator; /* the components it reads and commands */
  double ts;                      /* sample period [s] */
  double soc_on, soc_off, soc_target, gain; /* thresholds [-], follower gain [W] */
  double pmin, pmax, vmax;        /* genset power limits [W], bus limit [V] (NaN: none) */
} ddh_ems;

/* Ideal temperature source holding a thermal node (ambient.c) */
typedef struct ddh_ambient {
  int port;           /* the thermal node */
  double temperature; /* [K] */
} ddh_ambient;

/* Heat flow between two thermal nodes (thermal_conductance.c) */
typedef struct ddh_conductance {
  int a, b;           /* thermal nodes */
  double conductance; /* [W/K] */
} ddh_conductance;

/* An oil cooler with a thermostat-switched fan (cooler.c) */
typedef struct ddh_cooler {
  int oil, air;         /* thermal nodes */
  double ua_fan;        /* specific cooling power with the fan on [W/K] */
  double ua_still;      /* with the fan off (natural convection) [W/K] */
  double t_on, band;    /* the thermostat: on above t_on, off below t_on - band [K] */
  double ts;            /* the thermostat's sample time [s] */
} ddh_cooler;

#endif
