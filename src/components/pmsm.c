/* pmsm.c - PMSM servo motor, frequency converter and the drive's speed loop.
 * Surface PMSM under field-oriented control (i_d = 0), written as one equivalent axis:
 *   L_eq di/dt = u - R_eq i - kt w,     T_e = kt i,   R_eq = 1.5 R_ll, L_eq = 1.5 L_ll
 * It is a torque source on its shaft node (shaft:, made for it if not given), whose equation
 * J_total dw/dt = sum(T) sums it with what the pumps and gearboxes on the shaft draw:
 *   T_motor = T_e - T_fric(w) - T_iron(w),  dtheta/dt = w  (its rotor's angle)
 * Speed PI (anti-windup by back-calculation) -> torque reference, clamped to +-torque_max;
 * current PI with back-EMF feed-forward -> voltage, clamped to +-u_max = sqrt(3/2) V_dc.
 * DC-bus power P_dc = u i + P_conv, P_conv = P_idle + k_sw |i| + R_c i^2; P_dc < 0 is
 * energy regenerated to the bus. On a DC node (bus:) the converter draws i_dc = P_dc / V_bus
 * from it and its voltage limit follows the bus, u_max = sqrt(3/2) V_bus; without one it
 * sees an ideal source at dc_voltage, and its P_dc is the model's electrical supply.
 * See docs/components/pmsm.md. */
#include "internal.h"

#define S ddh_pmsm
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    PR(kt, "torque_constant", "N.m/A", "Nm/A", NAN, 0, 100, PF_REQ | PF_LOX,
       "torque per amp of torque-producing current (datasheet Kt)"),
    PR(resistance, "resistance", "ohm", "ohm", NAN, 0, 1e3, PF_REQ | PF_LOX,
       "winding resistance, line to line, at resistance_temperature"),
    PR(r_temp, "resistance_temperature", "K", "degC", 293.15, 150, 600, 0,
       "temperature the resistance is given at"),
    PR(r_alpha, "resistance_coefficient", "1/K", "1/K", 0.00393, 0, 0.1, 0,
       "temperature coefficient of the winding resistance (copper: 0.00393); applies at the "
       "temperature of the thermal node named by heat:"),
    PR(inductance, "inductance", "H", "mH", NAN, 0, 10, PF_REQ | PF_LOX,
       "winding inductance, line to line"),
    PR(inertia, "inertia", "kg.m2", "kg.m2", NAN, 0, 100, PF_REQ | PF_LOX, "rotor inertia"),
    PR(torque_max, "max_torque", "N.m", "Nm", NAN, 0, 1e4, PF_REQ | PF_LOX,
       "peak torque: the drive's torque limit"),
    PR(torque_rated, "rated_torque", "N.m", "Nm", NAN, 0, 1e4, PF_OPT | PF_LOX,
       "rated continuous torque (reported)"),
    PR(speed_max, "max_speed", "rad/s", "rpm", NAN, 0, 1e4, PF_REQ | PF_LOX | PF_ANGLE,
       "maximum speed; speed references are clamped to it"),
    PR(speed_rated, "rated_speed", "rad/s", "rpm", NAN, 0, 1e4, PF_OPT | PF_LOX | PF_ANGLE,
       "nominal speed (reported)"),
    PR(friction_torque, "friction_torque", "N.m", "Nm", 0.02, 0, 100, 0,
       "bearing Coulomb friction torque"),
    PR(viscous_friction, "viscous_friction", "N.m.s", "Nm.s/rad", 1e-5, 0, 10, PF_ANGLE,
       "bearing viscous friction (with lubrication: oil, at the fluid's viscosity)"),
    {"lubrication", P_CHOICE, offsetof(S, oil_lubricated), "", "grease|oil", 0, 0, 0, 0,
     "grease: the viscous friction as given; oil: a wet motor (rotor and bearings in the "
     "circuit's oil), its viscous friction goes as the fluid's viscosity at the temperature of "
     "the thermal node its heat: names"},
    PR(iron_hysteresis, "iron_loss_torque", "N.m", "Nm", 0.02, 0, 100, 0,
       "hysteresis iron loss, as a speed-independent drag torque"),
    PR(iron_eddy, "iron_loss_viscous", "N.m.s", "Nm.s/rad", 2e-5, 0, 10, PF_ANGLE,
       "eddy-current iron loss, as a drag torque per speed"),
    PR(speed_smoothing, "speed_smoothing", "rad/s", "rad/s", 1.0, 0, 100, PF_LOX | PF_ANGLE,
       "speed over which friction's sign(w) is smoothed (tanh)"),
    PR(dc_voltage, "dc_voltage", "V", "V", 560, 0, 2000, PF_LOX,
       "DC-bus voltage of the ideal supply when no bus node is given"),
    {"bus", P_NODE, offsetof(S, bus), "", "", NAN, 0, 0, PF_PORTOPT | PF_DC,
     "the DC node the converter draws from (default: an ideal supply at dc_voltage)"},
    {"shaft", P_NODE, offsetof(S, shaft), "", "", NAN, 0, 0, PF_PORTOPT | PF_ROT | PF_SHAFTNODE,
     "the rotational node it turns (default: its own, NAME_shaft; pumps name the motor or the "
     "node)"},
    PR(conv_idle, "converter_idle_loss", "W", "W", 0, 0, 1e4, 0,
       "converter standing loss (auxiliaries)"),
    PR(conv_switch, "converter_switching_loss", "W/A", "W/A", 1.5, 0, 1e3, 0,
       "converter switching loss per amp of motor current"),
    PR(conv_resistance, "converter_resistance", "ohm", "ohm", 0.3, 0, 100, 0,
       "converter conduction-loss resistance"),
    PR(current_bw, "current_bandwidth", "1/s", "Hz", 500, 1, 1e5, 0,
       "bandwidth of the converter's current loop"),
    PR(current_ts, "current_sample_time", "s", "us", 0, 0, 0.01, 0,
       "0: the current loop is continuous; else the converter runs it at this sample time, "
       "its voltage held in between (pmsm.md, \"A sampled current loop\")"),
    PR(speed_kp, "speed_kp", "N.m.s", "Nm.s/rad", 0.5, 0, 1e3, PF_LOX | PF_ANGLE,
       "speed-loop proportional gain"),
    PR(speed_ki, "speed_ki", "N.m", "Nm/rad", 10, 0, 1e6, PF_ANGLE, "speed-loop integral gain"),
};
#undef PR

static const char *const xname[] = {"angle", "current", "speed_integral", "current_integral"};
static const double xnom[] = {100.0, 1.0, 1.0, 10.0}; /* rad, A, N m, V */
static const ddh_equant quants[] = {
    {"electrical_in", EQ_SUPPLY, "energy drawn from the DC bus", DDH_QR_DC_IN},
    {"regenerated", EQ_RETURN, "energy returned to the DC bus", DDH_QR_DC_OUT},
    {"copper", EQ_LOSS, "winding resistance loss R i^2", DDH_LG(DDH_LOSS_MACHINE)},
    {"iron", EQ_LOSS, "iron loss (hysteresis and eddy currents)", DDH_LG(DDH_LOSS_MACHINE)},
    {"friction", EQ_LOSS, "bearing friction", DDH_LG(DDH_LOSS_MACHINE)},
    {"converter", EQ_LOSS, "frequency converter loss", DDH_LG(DDH_LOSS_CONVERTER)},
    {"shaft", EQ_INFO,
     "mechanical work delivered to its shaft: what the pumps take, plus the change of the "
     "shaft's kinetic energy",
     DDH_QR_SHAFT},
    {"electromagnetic", EQ_INFO, "integral of kt i w: the paper's E_mech from the drive's torque",
     0},
    {"terminal", EQ_INFO, "integral of u i: electrical energy at the motor terminals", DDH_QR_TERMINAL},
};
static const ddh_chan chans[] = {
    {"speed", "rad_s", "shaft speed"},
    {"speed_ref", "rad_s", "speed reference after clamping (torque mode: the drive's, if one drives it)"},
    {"torque", "Nm", "electromagnetic torque kt*i"},
    {"shaft_torque", "Nm", "torque drawn by the pumps / gearbox"},
    {"current", "A", "torque-producing current"},
    {"voltage", "V", "equivalent axis voltage"},
    {"dc_power", "W", "power drawn from the DC bus (negative: regenerating)"},
    {"angle", "rad", "shaft angle"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  (void)m;
  (void)err;
  S *p = &c->u.pmsm;
  p->r_eq = 1.5 * p->resistance;
  p->l_eq = 1.5 * p->inductance;
  p->u_max = sqrt(1.5) * p->dc_voltage;
  double wc = 2.0 * DDH_PI * p->current_bw;
  p->kp_i = p->l_eq * wc;
  p->ki_i = p->r_eq * wc;
  p->hold = 0.0; /* until a drive holds its torque reference (ddh_pmsm_hold) */
  p->nsub = 1;
  return DDH_OK;
}

static double clampd(double v, double lim) { return v > lim ? lim : (v < -lim ? -lim : v); }

/* torque reference from the speed loop (or the torque input), before the current loop */
typedef struct drive_cmd {
  double wref, traw, tref;
  bool torque_mode;
} drive_cmd;

static drive_cmd command(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                         const ddh_work *w) {
  const S *p = &c->u.pmsm;
  int ci = (int)(c - m->comp);
  drive_cmd d = {0};
  double tin = w->in_torque[ci];
  if (!isnan(tin) || (p->table_torque >= 0 && isnan(w->in_speed[ci]))) {
    d.torque_mode = true;
    d.traw = isnan(tin) ? ddh_table_eval(&m->tables[p->table_torque], t) : tin;
    d.tref = clampd(d.traw, p->torque_max);
    return d;
  }
  double win = w->in_speed[ci];
  if (isnan(win)) {
    win = p->table_speed >= 0 ? ddh_table_eval(&m->tables[p->table_speed], t) : 0.0;
  }
  d.wref = clampd(win, p->speed_max);
  d.traw = p->speed_kp * (d.wref - ddh_node_p(m, p->shaft, x)) +
           x[c->x + DDH_PMSM_SPEED_INTEGRAL];
  d.tref = clampd(d.traw, p->torque_max);
  return d;
}

/* the current loop's voltage command: PI on the current error + back-EMF feed-forward,
 * limited by the DC voltage (vnode: the bus node's, when there is one); the error, the
 * unlimited command and the DC voltage on the side */
static double voltage(const ddh_comp *c, const drive_cmd *d, double i, double z, double om,
                      double vnode, double *ei, double *uraw, double *vbus) {
  const S *p = &c->u.pmsm;
  *ei = d->tref / p->kt - i;
  *uraw = p->kp_i * *ei + z + p->kt * om;
  *vbus = p->bus >= 0 ? vnode : p->dc_voltage;
  return clampd(*uraw, p->bus >= 0 ? sqrt(1.5) * (*vbus > 0.0 ? *vbus : 0.0) : p->u_max);
}

/* the winding's resistance at the temperature of its heat node in state x
 * (resistance_temperature without one) */
static double resistance_at(const ddh_model *m, const ddh_comp *c, const double *x) {
  const S *p = &c->u.pmsm;
  return c->heat >= 0 ? p->r_eq * (1.0 + p->r_alpha * (ddh_node_p(m, c->heat, x) - p->r_temp))
                      : p->r_eq;
}

/* the torque-free heating current commanded [A] */
static double heating_current(const ddh_model *m, const ddh_comp *c, const ddh_work *w) {
  double ih = w->in_heat[c - m->comp];
  return isnan(ih) ? 0.0 : fabs(ih);
}

/* the electrical powers at voltage u and current i, resistance r, heating current ih:
 * pw = {DC power drawn, DC power returned, copper, converter, terminal} [W]. A torque-free
 * (d-axis) heating current adds its copper loss, drawn from the bus (the d-axis current
 * loop is taken as ideal, its voltage R i_d small against the bus). */
static void electrical(const S *p, double u, double i, double r, double ih, double *pw) {
  double ph = r * ih * ih, imag = ih > 0.0 ? hypot(i, ih) : i;
  double pconv =
      p->conv_idle + p->conv_switch * ddh_sabs(imag, 1e-3) + p->conv_resistance * imag * imag;
  double pdc = u * i + ph + pconv;
  pw[0] = pdc > 0 ? pdc : 0.0;
  pw[1] = pdc < 0 ? -pdc : 0.0;
  pw[2] = r * i * i + ph;
  pw[3] = pconv;
  pw[4] = u * i + ph;
}

/* A sampled current loop's discrete state (sample() below): the voltage of its last
 * sample, the PI's integrator, whether it has started, the held interval's start time and
 * speed there, the slope of the current state across it, the electrical powers' means over
 * it, the winding's a = R/L and c1 = -kt (dw/dt) / L, and for each of its samples j the
 * current there, c0 = (u_j - kt w_j) / L and the voltage u_j */
enum { DS_U, DS_Z, DS_ON, DS_T0, DS_W0, DS_DI, DS_PIN, DS_POUT, DS_CU, DS_CONV, DS_TERM, DS_A,
       DS_C1, DS_SUB };
#define NSUB_MAX 16
#define NDS (DS_SUB + 3 * NSUB_MAX)

/* phi1(z) = (1 - e^-z) / z = sum (-z)^k / (k+1)! and phi2(z) = (z - 1 + e^-z) / z^2 =
 * sum (-z)^k / (k+2)!: their series to k = 9 below 0.1 (within 1e-17; a sample is usually
 * a hundredth of the winding's L/R), else through expm1 */
static void phis(double z, double *f1, double *f2) {
  if (fabs(z) < 0.1) {
    double s = 1.0 / 39916800.0; /* 1/11! */
    double f = 11.0;
    double t2 = s; /* phi2's sum, from k = 9 down */
    for (int k = 8; k >= 0; k--) {
      s *= f--; /* 1/(k+2)! */
      t2 = s - z * t2;
    }
    *f2 = t2;
    *f1 = 1.0 - z * t2;
  } else {
    double em = expm1(-z);
    *f1 = -em / z;
    *f2 = (z + em) / (z * z);
  }
}

/* the winding's current tau after a sample that found current i0 and set c0, under
 * L di/dt = u - R i - kt (w0 + s tau), i.e. di/dt = c0 - a i + c1 tau */
static double winding_phi(double i0, double c0, double a, double c1, double tau, double f1,
                          double f2) {
  return i0 + tau * f1 * (c0 - a * i0) + c1 * tau * tau * f2;
}

static double winding(double i0, double c0, double a, double c1, double tau) {
  double f1, f2;
  phis(a * tau, &f1, &f2);
  return winding_phi(i0, c0, a, c1, tau, f1, f2);
}

/* the length of a held interval (one sample where nothing holds it) */
static double period(const ddh_comp *c) {
  return c->u.pmsm.hold > 0.0 ? c->u.pmsm.hold : c->u.pmsm.current_ts;
}

/* which of the held interval's samples holds at t */
static int sub_of(const S *p, const double *ds, double t) {
  double k = floor((t - ds[DS_T0]) / p->current_ts);
  return k < 0.0 ? 0 : (k >= p->nsub ? p->nsub - 1 : (int)k);
}

/* the winding's current at t within the held interval, sample j holding */
static double sampled_current(const S *p, const double *ds, int j, double t) {
  const double *sj = ds + DS_SUB + 3 * j;
  return winding(sj[0], sj[1], ds[DS_A], ds[DS_C1], t - ds[DS_T0] - j * p->current_ts);
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  for (int i = 0; i < 4; i++) {
    x[c->x + i] = 0.0;
  }
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  const S *p = &c->u.pmsm;
  double om = w->p[p->shaft], i = x[c->x + DDH_PMSM_CURRENT];
  const double *ds = w->ds + c->ds;
  bool held = p->current_ts > 0.0 && ds[DS_ON] != 0.0; /* a sampled loop, once started */
  int j = held ? sub_of(p, ds, t) : 0;
  if (held) {
    i = sampled_current(p, ds, j, t);
  }
  drive_cmd d = command(m, c, t, x, w);
  /* speed loop integrator with back-calculation anti-windup */
  dx[c->x + DDH_PMSM_SPEED_INTEGRAL] = d.torque_mode ? 0.0
                               : p->speed_ki * (d.wref - om) +
                                     (d.tref - d.traw) * (p->speed_ki / p->speed_kp);
  /* current loop: PI + back-EMF feed-forward, voltage-limited; or, sampled, the winding's
   * response to the voltages its samples hold (sample() below) */
  double ei, uraw, vbus, u;
  double r = resistance_at(m, c, x);
  if (p->current_ts > 0.0) {
    vbus = p->bus >= 0 ? w->p[p->bus] : p->dc_voltage;
    dx[c->x + DDH_PMSM_CURRENT_INTEGRAL] = 0.0;
    if (held) {
      u = ds[DS_SUB + 3 * j + 2];
      dx[c->x + DDH_PMSM_CURRENT] = ds[DS_DI];
    } else { /* before the first sample: the current the start settled holds */
      u = r * i + p->kt * om;
      dx[c->x + DDH_PMSM_CURRENT] = 0.0;
    }
  } else {
    u = voltage(c, &d, i, x[c->x + DDH_PMSM_CURRENT_INTEGRAL], om,
                p->bus >= 0 ? w->p[p->bus] : 0.0, &ei, &uraw, &vbus);
    dx[c->x + DDH_PMSM_CURRENT_INTEGRAL] = p->ki_i * ei + (u - uraw) * (p->ki_i / p->kp_i);
    dx[c->x + DDH_PMSM_CURRENT] = (u - r * i - p->kt * om) / p->l_eq;
  }
  /* the torque it applies to its shaft node */
  double te = p->kt * i;
  double sgn = ddh_ssign(om, p->speed_smoothing);
  double vf = p->viscous_friction; /* a wet motor's drag at its oil's viscosity */
  if (p->oil_lubricated && c->heat >= 0) {
    vf *= ddh_fluid_viscosity(&m->fluid, w->p[c->heat]) / m->fluid.viscosity;
  }
  double tf = p->friction_torque * sgn + vf * om;
  double tfe = p->iron_hysteresis * sgn + p->iron_eddy * om;
  double tm = te - tf - tfe;
  w->tq[p->shaft] += tm;
  dx[c->x + DDH_PMSM_ANGLE] = om;
  double *q = w->qd + c->q;
  double pdc;
  if (held) { /* the electrical side at its means over the held interval (sample()) */
    pdc = ds[DS_PIN] - ds[DS_POUT];
    q[0] = ds[DS_PIN];
    q[1] = ds[DS_POUT];
    q[2] = ds[DS_CU];
    q[5] = ds[DS_CONV];
    q[8] = ds[DS_TERM];
  } else {
    double pw[5];
    electrical(p, u, i, r, heating_current(m, c, w), pw);
    pdc = pw[0] - pw[1];
    q[0] = pw[0];
    q[1] = pw[1];
    q[2] = pw[2];
    q[5] = pw[3];
    q[8] = pw[4];
  }
  if (p->bus >= 0) { /* the converter's DC current; a collapsed bus delivers nothing */
    w->idc[p->bus] -= vbus > 1e-3 ? pdc / vbus : 0.0;
  }
  q[3] = tfe * om;
  q[4] = tf * om;
  q[6] = tm * om;
  q[7] = te * om;
  double *s = w->sc + c->s;
  /* in torque mode: the speed reference of whoever commands the torque (a drive's speed
   * loop), NaN if nobody gives one (a torque table) */
  s[0] = d.torque_mode ? w->in_speed[c - m->comp] : d.wref;
  s[1] = te;
  s[2] = tm;
  s[3] = u;
  s[4] = pdc;
  s[5] = i; /* a sampled loop's: the winding's at t (the state is exact at the samples) */
}

/* after an evaluation: the torque the rest of its shaft node draws (the pumps' and
 * gearboxes' load, without the inertia's), T_motor - sum(T) */
double ddh_pmsm_load_torque(const ddh_model *m, const ddh_comp *c, const ddh_work *w) {
  (void)m;
  return w->sc[c->s + 2] - w->tq[c->u.pmsm.shaft];
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  const double *s = w->sc + c->s;
  y[0] = w->p[c->u.pmsm.shaft];
  y[1] = s[0];
  y[2] = s[1];
  y[3] = ddh_pmsm_load_torque(m, c, w);
  y[4] = s[5];
  y[5] = s[3];
  y[6] = s[4];
  y[7] = x[c->x + DDH_PMSM_ANGLE];
}

/* hold the initial load: integrators start at the holding torque and its voltage */
static void settle(const ddh_model *m, const ddh_comp *c, double *x, const ddh_work *w) {
  const S *p = &c->u.pmsm;
  double t = clampd(ddh_pmsm_load_torque(m, c, w), p->torque_max);
  x[c->x + DDH_PMSM_CURRENT] = t / p->kt;
  x[c->x + DDH_PMSM_SPEED_INTEGRAL] = t;
  x[c->x + DDH_PMSM_CURRENT_INTEGRAL] = p->r_eq * t / p->kt;
}

/* what a drive's program reads off the converter after an evaluation: current [A], voltage
 * [V], and the DC voltage it sees: the bus node's, or the ideal supply's [V] */
void ddh_pmsm_readings(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                       const ddh_work *w, double *current, double *voltage_out, double *v_dc) {
  const S *p = &c->u.pmsm;
  drive_cmd d = command(m, c, t, x, w);
  double ei, uraw;
  *current = x[c->x + DDH_PMSM_CURRENT];
  *voltage_out = voltage(c, &d, *current, x[c->x + DDH_PMSM_CURRENT_INTEGRAL],
                         ddh_node_p(m, p->shaft, x), p->bus >= 0 ? ddh_node_p(m, p->bus, x) : 0.0,
                         &ei, &uraw, v_dc);
  if (p->current_ts > 0.0) {
    *voltage_out = w->ds[c->ds + DS_U];
  }
}

/* A sampled current loop (current_sample_time T > 0): the converter's PI at each sample
 * t_j, its voltage u_j held until the next. Where a drive holds the torque reference for
 * n samples (hold = n T, ddh_pmsm_hold), one sample() runs all n at the interval's start:
 * the winding between them is linear, L di/dt = u_j - R i - kt w, solved exactly with the
 * speed w taken on its slope over the last interval (the current and the back-EMF the
 * converter feeds forward with it); the integrators then cross the interval in one step.
 * Its torque kt i(t) is the exact current at any t within; the electrical powers enter the
 * ledger at their means over the interval (3-point Gauss-Legendre on each sample), which
 * any integrator's steps across it sum exactly; the current state moves along the chord
 * to the interval's end value, so that a drive's reading and the magnetic energy are exact
 * at every sample. Discrete state: the DS_ layout above. */
static void sample_reset(const ddh_model *m, const ddh_comp *c, double *ds) {
  (void)m;
  (void)c;
  for (int k = 0; k < NDS; k++) {
    ds[k] = 0.0;
  }
}

static void sample(const ddh_model *m, const ddh_comp *c, double t, const double *x, ddh_work *w,
                   double *ds) {
  const S *p = &c->u.pmsm;
  drive_cmd d = command(m, c, t, x, w);
  double om = ddh_node_p(m, p->shaft, x), i = x[c->x + DDH_PMSM_CURRENT], i0 = i;
  double vnode = p->bus >= 0 ? ddh_node_p(m, p->bus, x) : 0.0;
  /* the speed's slope over the last interval (none at the first sample) */
  double slope = ds[DS_ON] != 0.0 && t > ds[DS_T0] ? (om - ds[DS_W0]) / (t - ds[DS_T0]) : 0.0;
  double z = ds[DS_ON] != 0.0 ? ds[DS_Z] : x[c->x + DDH_PMSM_CURRENT_INTEGRAL];
  double r = resistance_at(m, c, x);
  double ih = heating_current(m, c, w);
  double a = r / p->l_eq, c1 = -p->kt * slope / p->l_eq;
  double hold = period(c), tsub = p->current_ts;
  static const double gx[3] = {0.1127016653792583, 0.5, 0.8872983346207417};
  static const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  double sum[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, u = 0.0;
  double tau[4], f1[4], f2[4]; /* the Gauss points' and the sample's end, the same for each */
  for (int g = 0; g < 4; g++) {
    tau[g] = (g < 3 ? gx[g] : 1.0) * tsub;
    phis(a * tau[g], &f1[g], &f2[g]);
  }
  for (int j = 0; j < p->nsub; j++) {
    double wj = om + slope * j * tsub, ei, uraw, vbus;
    u = voltage(c, &d, i, z, wj, vnode, &ei, &uraw, &vbus);
    z += tsub * (p->ki_i * ei + (u - uraw) * (p->ki_i / p->kp_i));
    double c0 = (u - p->kt * wj) / p->l_eq;
    double *sj = ds + DS_SUB + 3 * j;
    sj[0] = i;
    sj[1] = c0;
    sj[2] = u;
    for (int g = 0; g < 3; g++) {
      double pw[5];
      electrical(p, u, winding_phi(i, c0, a, c1, tau[g], f1[g], f2[g]), r, ih, pw);
      for (int k = 0; k < 5; k++) {
        sum[k] += gw[g] * pw[k];
      }
    }
    i = winding_phi(i, c0, a, c1, tau[3], f1[3], f2[3]);
  }
  double *mean = ds + DS_PIN;
  for (int k = 0; k < 5; k++) {
    mean[k] = sum[k] / p->nsub;
  }
  ds[DS_U] = u;
  ds[DS_Z] = z;
  ds[DS_ON] = 1.0;
  ds[DS_T0] = t;
  ds[DS_W0] = om;
  ds[DS_DI] = (i - i0) / hold;
  ds[DS_A] = a;
  ds[DS_C1] = c1;
}

/* a drive holding the torque reference for ts: the samples within one interval (when ts is
 * a whole number of them, at most NSUB_MAX); the integrator may then cross it in one step */
double ddh_pmsm_hold(ddh_comp *c, double ts) {
  S *p = &c->u.pmsm;
  p->hold = 0.0;
  p->nsub = 1;
  if (!(p->current_ts > 0.0)) {
    return 0.0;
  }
  double n = floor(ts / p->current_ts + 0.5);
  if (n < 1.0 || n > NSUB_MAX || fabs(n * p->current_ts - ts) > 1e-9 * ts) {
    return 0.0;
  }
  p->hold = ts;
  p->nsub = (int)n;
  return ts;
}

/* on a bus node, the motor's DC power is a transfer within the model, not its supply */
static void kinds(const ddh_model *m, const ddh_comp *c, int *kind) {
  (void)m;
  if (c->u.pmsm.bus >= 0) {
    kind[0] = EQ_INFO;
    kind[1] = EQ_INFO;
  }
}

/* the magnetic energy of its windings (the rotor's kinetic energy is its shaft node's) */
static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  (void)m;
  (void)w;
  const S *p = &c->u.pmsm;
  double i = x[c->x + DDH_PMSM_CURRENT];
  return 0.5 * p->l_eq * i * i;
}

/* its rotor turns with its shaft */
static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.pmsm.shaft].j_total += c->u.pmsm.inertia;
}

static const ddh_input inputs[] = {
    {"speed_ref", "speed_input", "rad/s", "motor speed reference (until set: the scenario's)",
     DDH_IN_OPEN_LOOP},
    {"torque_ref", NULL, "N.m", "torque reference: the motor runs in torque mode once it is set",
     0},
    {"heating_current", NULL, "A",
     "torque-free (d-axis) current that heats the windings (a cold start's warm-up)", 0},
};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)x;
  (void)xq;
  double *slot = k == 0 ? w->in_speed : (k == 1 ? w->in_torque : w->in_heat);
  slot[c - m->comp] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  const S *p = &c->u.pmsm;
  *start = p->table_speed >= 0 ? ddh_table_eval(&m->tables[p->table_speed], 0.0) : 0.0;
  *lo = -p->speed_max;
  *hi = p->speed_max;
  return k == 0;
}

const ddh_ctype ddh_type_pmsm = {
    .name = "pmsm",
    .roles = DDH_ROLE_MOTOR | DDH_ROLE_SHAFT,
    .summary = "PMSM servo motor + frequency converter + drive speed loop (one shaft)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 4,
    .xname = xname,
    .xnom = xnom,
    .nq = 9,
    .q = quants,
    .ny = 8,
    .y = chans,
    .nscratch = 6,
    .setup = setup,
    .init = init,
    .eval = eval,
    .out = out,
    .stored = stored,
    .attach = attach,
    .settle = settle,
    .kinds = kinds,
    .nin = 3,
    .in = inputs,
    .input = input,
    .input_range = input_range,
    .nds = NDS,
    .period = period,
    .sample_reset = sample_reset,
    .sample = sample,
};
