/* ddhc.h - the drive's control program of a direct-driven hydraulic (DDH) axis.
 *
 * Freestanding C99: no heap, no stdio, no globals, nothing from libc beyond <math.h>.
 * Every block is init / reset / step over an instance the caller owns; every step takes
 * its sample time from the instance's configuration. The same sources are compiled into
 * the ddh simulator (software in the loop) and for a Cortex-M4F drive (make ctrl-arm).
 *
 * Numbers are ddhc_real: float by default, double when DDHC_DOUBLE is defined.
 * Units are SI unless written otherwise; pressures are gauge (what transducers read).
 *
 * The blocks, in signal order:
 *   ddhc_profile   set-points -> smooth x_ref, v_ref, a_ref (trapezoid or S-curve)
 *   ddhc_encoder   encoder counts -> shaft angle and speed (tracking observer)
 *   ddhc_estimator sensorless cylinder position from shaft angle, pressures, leakage
 *   ddhc_pi        PI with output limits and back-calculation anti-windup
 *   ddhc_drive     the whole program: position loop with flow feed-forward, pQ limiting,
 *                  speed loop, safety monitor with latched faults and the safe state
 */
#ifndef DDHC_H
#define DDHC_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#ifdef DDHC_DOUBLE
typedef double ddhc_real;
#else
typedef float ddhc_real;
#endif

/* Status of init functions: a configuration outside its range is refused. */
typedef enum ddhc_status {
  DDHC_OK = 0,
  DDHC_ERR_ARG = 1,   /* a null pointer */
  DDHC_ERR_CONFIG = 2 /* a configuration value outside its range (see each field) */
} ddhc_status;

/* ------------------------------------------------------------------ PI controller */
typedef struct ddhc_pi_cfg {
  ddhc_real ts;      /* sample time [s], > 0 */
  ddhc_real kp;      /* proportional gain [output/input] */
  ddhc_real ki;      /* integral gain [output/(input s)] */
  ddhc_real out_min; /* output limits [output] */
  ddhc_real out_max;
  ddhc_real kaw;     /* back-calculation gain [1/s] (0: ki/kp) */
} ddhc_pi_cfg;

typedef struct ddhc_pi {
  ddhc_pi_cfg cfg;
  ddhc_real integ; /* integral part [output] */
  ddhc_real out;   /* last output [output] */
  int saturated;   /* last output was limited */
} ddhc_pi;

ddhc_status ddhc_pi_init(ddhc_pi *c, const ddhc_pi_cfg *cfg);
void ddhc_pi_reset(ddhc_pi *c, ddhc_real integ);
/* One sample: out = clamp(kp e + integ + ff); the integrator is corrected by the clamp. */
ddhc_real ddhc_pi_step(ddhc_pi *c, ddhc_real e, ddhc_real ff);
/* The output actually applied was `applied` (a limit further down the line took over):
 * back-calculate the integral towards it, as if the PI's own clamp had acted. */
void ddhc_pi_track(ddhc_pi *c, ddhc_real applied);

/* ------------------------------------------------------------------ motion profile */
#define DDHC_PROFILE_TAPS 96 /* longest S-curve jerk time: DDHC_PROFILE_TAPS samples */

typedef enum ddhc_profile_kind { DDHC_TRAPEZOID = 0, DDHC_SCURVE = 1 } ddhc_profile_kind;

typedef struct ddhc_profile_cfg {
  ddhc_real ts;     /* sample time [s], > 0 */
  ddhc_real v_max;  /* velocity limit [m/s], > 0 */
  ddhc_real a_max;  /* acceleration limit [m/s^2], > 0 */
  ddhc_real j_max;  /* jerk limit [m/s^3] (S-curve), a_max/j_max <= TAPS * ts */
  ddhc_real x_min;  /* soft stroke limits [m], x_min < x_max */
  ddhc_real x_max;
  int kind;         /* ddhc_profile_kind */
} ddhc_profile_cfg;

typedef struct ddhc_profile {
  ddhc_profile_cfg cfg;
  ddhc_real target;   /* position set-point [m] (clamped into the stroke limits) */
  ddhc_real v_cmd;    /* velocity set-point of velocity mode [m/s] */
  int velocity_mode;  /* 1: follow v_cmd, 0: go to target */
  ddhc_real xt, vt;   /* the trapezoid generator's position [m] and velocity [m/s] */
  ddhc_real x, v, a;  /* output: reference position [m], velocity [m/s], acceleration */
  ddhc_real vbuf[DDHC_PROFILE_TAPS]; /* S-curve: the last trapezoid velocities [m/s] */
  ddhc_real vsum;     /* their sum [m/s] */
  int ntaps, head;    /* S-curve window length [samples] and ring position */
} ddhc_profile;

ddhc_status ddhc_profile_init(ddhc_profile *p, const ddhc_profile_cfg *cfg);
/* Start at rest at position x0 [m]. */
void ddhc_profile_reset(ddhc_profile *p, ddhc_real x0);
/* Continue from position x [m] moving at v [m/s] (the target and mode are kept): the
 * profile resumes from where the axis is, e.g. after a pressure limit held it back. */
void ddhc_profile_restart(ddhc_profile *p, ddhc_real x, ddhc_real v);
void ddhc_profile_set_target(ddhc_profile *p, ddhc_real x);  /* position mode */
void ddhc_profile_set_velocity(ddhc_profile *p, ddhc_real v); /* velocity mode */
void ddhc_profile_step(ddhc_profile *p);
/* 1 when the reference has reached the target and stands still */
int ddhc_profile_done(const ddhc_profile *p);

/* ------------------------------------------------------------------ encoder */
typedef struct ddhc_encoder_cfg {
  ddhc_real ts;        /* sample time [s], > 0 */
  ddhc_real cpr;       /* counts per revolution (the paper's encoder: 4096), > 0 */
  ddhc_real bandwidth; /* speed observer natural frequency [rad/s], < 1/ts */
} ddhc_encoder_cfg;

typedef struct ddhc_encoder {
  ddhc_encoder_cfg cfg;
  uint32_t count0;   /* count at reset */
  int32_t counts;    /* counts since reset (wraps of the 32-bit counter are unwrapped) */
  uint32_t last;     /* last raw count */
  ddhc_real theta_e; /* observer angle minus counts, in counts */
  ddhc_real speed;   /* observed shaft speed [rad/s] */
  ddhc_real k1, k2;  /* observer gains (derived) */
} ddhc_encoder;

ddhc_status ddhc_encoder_init(ddhc_encoder *e, const ddhc_encoder_cfg *cfg);
void ddhc_encoder_reset(ddhc_encoder *e, uint32_t raw);
void ddhc_encoder_step(ddhc_encoder *e, uint32_t raw);
/* shaft angle since reset [rad] */
ddhc_real ddhc_encoder_angle(const ddhc_encoder *e);

/* ------------------------------------------------------------------ sensorless position */
typedef struct ddhc_estimator_cfg {
  ddhc_real ts;           /* sample time [s], > 0 */
  ddhc_real displacement; /* pump P1 (cap side) displacement [m^3/rad], > 0 */
  ddhc_real area;         /* piston area A1 [m^2], > 0 */
  ddhc_real leak;         /* P1 leakage out of the cap line per cap-to-low pressure
                             difference [m^3/(s Pa)], >= 0 */
  ddhc_real leak_drag;    /* speed-driven (drag) leakage, share of D1 |w| lost from
                             the delivering side [-], >= 0 */
  ddhc_real x_home;       /* position the retracted end stop homes to [m] */
  ddhc_real home_speed;   /* shaft speed below which a push into the stop stalls [rad/s] */
  ddhc_real home_time;    /* stall time that confirms the stop [s] */
  ddhc_real fuse_gain;    /* weight of a wire-encoder measurement per second [1/s], >= 0 */
} ddhc_estimator_cfg;

typedef struct ddhc_estimator {
  ddhc_estimator_cfg cfg;
  ddhc_real x;         /* estimated position [m] */
  ddhc_real x_raw;     /* without leakage correction [m] (for drift reports) */
  ddhc_real angle;     /* last shaft angle [rad] */
  ddhc_real drift;     /* estimate minus stop at the last homing [m] */
  ddhc_real stall_t;   /* time stalled against the stop so far [s] */
  ddhc_real w_f;       /* shaft speed, 50 ms average, for the stall test [rad/s] */
  int homed;           /* number of homings done */
} ddhc_estimator;

ddhc_status ddhc_estimator_init(ddhc_estimator *s, const ddhc_estimator_cfg *cfg);
void ddhc_estimator_reset(ddhc_estimator *s, ddhc_real x0, ddhc_real angle0);
/* One sample. angle: shaft angle [rad]; speed [rad/s]; dp: cap minus low-side pressure
 * [Pa]; homing: 1 while the drive pushes into the retracted stop; wire: measured
 * position [m] or NAN when there is none. Returns 1 on the sample the stop is confirmed. */
int ddhc_estimator_step(ddhc_estimator *s, ddhc_real angle, ddhc_real speed, ddhc_real dp,
                        int homing, ddhc_real wire);
/* The shaft turns while the cylinder is known to stand still (balancing at the stop):
 * take the new angle as the reference without moving the estimate. */
void ddhc_estimator_anchor(ddhc_estimator *s, ddhc_real angle);

/* ------------------------------------------------------------------ faults */
typedef enum ddhc_fault {
  DDHC_FAULT_NONE = 0,
  DDHC_FAULT_DRAIN_PRESSURE,       /* leakage line above its continuous limit too long */
  DDHC_FAULT_DRAIN_PRESSURE_PEAK,  /* leakage line above its short-term limit */
  DDHC_FAULT_OVERPRESSURE,         /* cap or rod pressure above the system limit */
  DDHC_FAULT_CAVITATION,           /* low-side, rod or cap pressure below the cavitation
                                      limit (the cap side only outside homing) */
  DDHC_FAULT_OVER_TORQUE,          /* torque at its limit for too long */
  DDHC_FAULT_OVER_SPEED,           /* shaft speed above its limit */
  DDHC_FAULT_OVER_CURRENT,         /* motor current above its limit */
  DDHC_FAULT_ENCODER,              /* encoder speed implausible against the back-EMF speed */
  DDHC_FAULT_PRESSURE_SENSOR,      /* a pressure reading frozen while the axis moves */
  DDHC_FAULT_STROKE_LIMIT,         /* position beyond the soft stroke limits */
  DDHC_FAULT_POWER_LOSS,           /* DC-bus voltage below its minimum */
  DDHC_FAULT_FOLLOWING,            /* position error above its limit (e.g. a burst hose) */
  DDHC_FAULT_WARMUP,               /* a cold start's warm-up longer than its time limit */
  DDHC_FAULT_COUNT
} ddhc_fault;

/* "drain_pressure", ... ("unknown" for a value outside the enum) */
const char *ddhc_fault_name(int fault);

/* ------------------------------------------------------------------ the drive program */
typedef enum ddhc_mode {
  DDHC_MODE_OFF = 0,      /* torque off */
  DDHC_MODE_POSITION = 1, /* position control (profile + position loop) */
  DDHC_MODE_VELOCITY = 2, /* velocity control of the cylinder */
  DDHC_MODE_PRESSURE = 3, /* a pressure limit governs (pQ), position loop tracking */
  DDHC_MODE_HOMING = 4,   /* slow retraction into the end stop, then re-home */
  DDHC_MODE_SAFE = 5,     /* latched fault: hold the load */
  DDHC_MODE_BALANCE = 6,  /* homed at the stop: the balance valve bypasses P1 and P2
                             moves oil from the low line back to the rod line */
  DDHC_MODE_WARMUP = 7    /* a cold start: the load held, the oil warmed until it is thin
                             enough for normal operation */
} ddhc_mode;

typedef struct ddhc_drive_cfg {
  /* sample times */
  ddhc_real ts_speed;      /* speed loop, the rate ddhc_drive_step is called at [s] */
  int pos_divider;         /* position loop every pos_divider speed samples (>= 1) */
  /* plant */
  ddhc_real displacement;  /* cap-side pump displacement D1 [m^3/rad] */
  ddhc_real area;          /* piston area A1 [m^2] */
  ddhc_real eta_v;         /* volumetric efficiency the feed-forward assumes beyond the
                              estimator's leakage model (1: the model is all) [-] */
  ddhc_real inertia;       /* rotor group inertia, for the speed loop's acceleration FF */
  /* loops */
  ddhc_real pos_kp;        /* position loop P [rad/s per m] */
  ddhc_real pos_ki;        /* position loop I [rad/s per m s] */
  ddhc_real speed_max;     /* motor speed limit [rad/s] */
  ddhc_real speed_slew;    /* largest change of the speed reference [rad/s^2] */
  ddhc_real speed_kp;      /* speed loop P [N m s/rad] */
  ddhc_real speed_ki;      /* speed loop I [N m/rad] */
  ddhc_real torque_max;    /* torque limit [N m] */
  /* pQ limiting (gauge) */
  ddhc_real p_cap_limit;   /* cap pressure limit [Pa] */
  ddhc_real p_rod_limit;   /* rod pressure limit [Pa] */
  ddhc_real pq_kp;         /* pressure loop P [rad/s per Pa] */
  ddhc_real pq_ki;         /* pressure loop I [rad/s per Pa s] */
  ddhc_real p_cap_home;    /* homing: the cap pressure the drive will not pull below,
                              so that it stalls at the stop instead of cavitating [Pa] */
  /* blocks */
  ddhc_profile_cfg profile;     /* its ts is set to ts_speed * pos_divider by init */
  ddhc_encoder_cfg encoder;     /* its ts is set to ts_speed */
  ddhc_estimator_cfg estimator; /* its ts is set to ts_speed * pos_divider */
  ddhc_real home_speed_ref;     /* cylinder speed of a homing move [m/s], > 0 */
  int feedback;                 /* 0: sensorless estimate, 1: wire encoder, 2: fused */
  /* safety monitor */
  ddhc_real drain_limit;        /* continuous leakage-line limit [Pa] (0.3 MPa) */
  ddhc_real drain_time;         /* how long it may be exceeded [s] */
  ddhc_real drain_limit_peak;   /* short-term leakage-line limit [Pa] (1 MPa) */
  ddhc_real p_system_max;       /* system overpressure [Pa] */
  ddhc_real p_low_min;          /* cavitation limit of the low side [Pa] */
  ddhc_real overtorque_time;    /* torque at its limit for this long is a fault [s] */
  ddhc_real overspeed;          /* [rad/s] */
  ddhc_real current_max;        /* [A] */
  ddhc_real kt;                 /* torque constant, for the back-EMF speed [N m/A] */
  ddhc_real resistance;         /* equivalent winding resistance [ohm] */
  ddhc_real inductance;         /* equivalent winding inductance [H] */
  ddhc_real emf_tolerance;      /* encoder vs back-EMF speed tolerance [rad/s] */
  ddhc_real emf_time;           /* how long the mismatch must last [s] */
  ddhc_real stuck_time;         /* frozen pressure reading while moving [s] */
  ddhc_real stuck_speed;        /* "moving": shaft speed above this [rad/s] */
  ddhc_real stroke_margin;      /* soft limits are profile.x_min - margin ... [m] */
  ddhc_real v_dc_min;           /* DC-bus undervoltage [V] */
  ddhc_real following_error;    /* largest position error of the position loop [m] */
  int has_holding_valve;        /* a load-holding valve that closes in the safe state */
  int has_brake;                /* a motor brake that engages in the safe state */
  /* balancing the closed circuit: leakage moves oil into the low line (Case I: the
   * leakage line) with every cycle. After a homing, with the load on the stop, a normally
   * closed balance valve across P1 opens and the shaft turns in the lowering direction,
   * so that P1 circulates and P2 pumps low line -> rod line, until p_low is back down. */
  int has_balance_valve;        /* a balance valve is fitted */
  ddhc_real balance_start;      /* balance after homing when p_low is above this [Pa] */
  ddhc_real balance_target;     /* until p_low is down to this [Pa], <= balance_start */
  ddhc_real balance_speed;      /* shaft speed while balancing [rad/s], > 0 */
  ddhc_real balance_time;       /* longest balancing [s], > 0 */
  /* cold start: a request to move with the oil below warm_below warms it first. The load
   * is held (a fitted holding valve closes; without one the position loop holds it), the
   * windings carry warm_current without torque, and once the oil is above warm_turn (thin
   * enough to start the pumps) and a balance valve and a holding valve are fitted, the
   * balance valve opens and the shaft turns at warm_speed, reversing every warm_reverse
   * (P1 circulates through the valve, P2 shuttles oil between the low and the rod line),
   * within warm_torque; at warm_release the shaft stops, the valve closes, and the request
   * takes over. Longer than warm_time is a fault. Temperatures from in.oil_temp. */
  int has_warmup;               /* a warm-up is configured */
  ddhc_real warm_below;         /* warm up when a start finds the oil below this [K] */
  ddhc_real warm_turn;          /* the shaft may turn above this [K], <= warm_release */
  ddhc_real warm_release;       /* normal operation from this oil temperature [K] */
  ddhc_real warm_speed;         /* shaft speed while circulating [rad/s], >= 0 */
  ddhc_real warm_reverse;       /* reverse the circulation this often [s], > 0 */
  ddhc_real warm_current;       /* torque-free heating current [A], >= 0 */
  ddhc_real warm_torque;        /* torque limit while warming [N m], > 0 */
  ddhc_real warm_time;          /* longest warm-up [s], > 0 */
  int warm_keep;                /* 1: after the warm-up keep the oil warm in operation: the
                                   heating current comes on below warm_release + 1 K and
                                   goes off above + 3 K, within the current the torque
                                   leaves (0.9 current_max in all) */
} ddhc_drive_cfg;

/* Sensor readings and commands, one sample */
typedef struct ddhc_drive_in {
  uint32_t enc_count;  /* raw encoder counter */
  ddhc_real wire;      /* wire-encoder position [m], NAN if not fitted */
  ddhc_real p_cap, p_rod, p_low, p_drain; /* gauge pressures [Pa] */
  ddhc_real current;   /* torque-producing current [A] */
  ddhc_real voltage;   /* equivalent axis voltage [V] */
  ddhc_real v_dc;      /* DC-bus voltage [V] */
  ddhc_real oil_temp;  /* oil temperature [K] (NAN: no sensor; a warm-up then never starts) */
  int cmd_mode;        /* requested ddhc_mode: POSITION, VELOCITY, HOMING or OFF */
  ddhc_real cmd_position; /* position set-point [m] */
  ddhc_real cmd_velocity; /* velocity set-point [m/s] */
  int clear_faults;    /* 1: clear latched faults (only once their cause is gone) */
} ddhc_drive_in;

typedef struct ddhc_drive_out {
  ddhc_real torque_ref; /* to the converter's current loop [N m] */
  ddhc_real speed_ref;  /* the speed loop's reference [rad/s] */
  ddhc_real x_ref, v_ref; /* profile [m], [m/s] */
  ddhc_real x_est;      /* position used as feedback [m] */
  ddhc_real x_sensorless; /* sensorless estimate [m] */
  ddhc_real speed;      /* observed shaft speed [rad/s] */
  ddhc_real heat_current; /* torque-free (d-axis) current to the converter [A] */
  int valve_open;       /* load-holding valve command */
  int balance_open;     /* balance valve command (1 open) */
  int brake;            /* 1: brake engaged */
  int mode;             /* ddhc_mode */
  int fault;            /* first latched fault (ddhc_fault) */
  uint32_t faults;      /* every latched fault, bit (1 << fault) */
} ddhc_drive_out;

typedef struct ddhc_drive {
  ddhc_drive_cfg cfg;
  ddhc_profile prof;
  ddhc_encoder enc;
  ddhc_estimator est;
  ddhc_pi pos, spd;
  ddhc_real pq_hi, pq_lo, pq_home; /* pQ limiters' integrals [rad/s] */
  ddhc_drive_out out;
  int tick;             /* speed samples since the last position sample */
  int mode;             /* current ddhc_mode */
  ddhc_real w_pos;      /* speed reference from the position layer [rad/s] */
  ddhc_real x_hold;     /* position latched by the safe state [m] */
  /* safety monitor timers [s] and history */
  ddhc_real t_drain, t_torque, t_emf, t_stuck_cap, t_stuck_rod;
  ddhc_real last_p_cap, last_p_rod;
  ddhc_real i_prev, w_emf;   /* last current [A], filtered back-EMF speed [rad/s] */
  ddhc_real p_drain_f;       /* leakage-line pressure, 10 ms average [Pa] */
  ddhc_real p_low_f;         /* low-side pressure, 10 ms average [Pa] */
  ddhc_real t_balance;       /* time balancing so far [s] */
  int balances;              /* balancings done */
  int balance_phase;         /* balancing: 0 pumping, 1 stopping the shaft, 2 valve closing */
  ddhc_real t_pq;            /* time since a pressure limit last governed [s] (max 1) */
  ddhc_real t_warm;          /* time warming up so far [s] */
  ddhc_real t_reverse;       /* time since the circulation last reversed [s] */
  ddhc_real warm_dir;        /* direction of the circulation: -1 or 1 */
  int warm_phase;            /* warm-up: 0 warming, 1 stopping the shaft, 2 valve closing */
  int warm_done;             /* the warm-up of this start is over (or was not needed) */
  int warm_circ;             /* warm-up: circulating (the balance valve open) */
  int warm_heat;             /* keeping warm: the heating current is on */
  int homing_done;
  int outside_ok;       /* homed at the stop: soft limits not checked until back inside */
} ddhc_drive;

ddhc_status ddhc_drive_init(ddhc_drive *d, const ddhc_drive_cfg *cfg);
/* Start at rest: position x0 [m] (e.g. from homing or the wire encoder), raw encoder
 * count, and the torque that holds the load now [N m] (the speed integrator starts
 * there, so that switching on does not drop the load). */
void ddhc_drive_reset(ddhc_drive *d, ddhc_real x0, uint32_t enc_count, ddhc_real torque0);
/* One speed-loop sample (the position layer runs on every pos_divider-th). */
void ddhc_drive_step(ddhc_drive *d, const ddhc_drive_in *in, ddhc_drive_out *out);
/* A drive restored from saved bytes (a snapshot, an FMU state): take every configured and
 * derived setting (the cfg of the drive and of its blocks, the profile's window length, the
 * observer's gains) from `model`, a drive initialised from the configuration in force, so
 * that only the dynamic state comes from the bytes. */
void ddhc_drive_adopt_config(ddhc_drive *d, const ddhc_drive *model);
/* DDHC_OK if d's dynamic state is one the program can step from: every enum and counter
 * in its range, every flag 0 or 1, ring indices inside the ring, every number finite;
 * DDHC_ERR_CONFIG otherwise (e.g. corrupted bytes). */
ddhc_status ddhc_drive_check(const ddhc_drive *d);
/* Fill cfg with the defaults of a prototype2-sized axis (ddhc.c documents them). */
void ddhc_drive_defaults(ddhc_drive_cfg *cfg);

#ifdef __cplusplus
}
#endif
#endif
