/* swing.c - an excavator's upper structure on its slewing ring: an inertia about the swing
 * axis that turns with a rotational node (the output of its swing gear, or a motor's
 * shaft), with the ring's Coulomb and viscous friction,
 *   T_f = T_c tanh(w / w_s) + b w,    dphi/dt = w,
 * w the node's speed. Its inertia joins the node's (reflected through the gear onto the
 * motor's shaft, whose kinetic energy is then the swing's too); the friction's work is the
 * loss group `mechanical`. With a front (an excavator) it carries, evaluated before it, the
 * front's inertia about the axis, J_f(pose), joins its node's in each evaluation (w->jv),
 * and its equation becomes the angular momentum's, d/dt ((J + J_f) w) = T: the node takes
 * the torque -(dJ_f/dt) w as well. Of that torque's power, -(dJ_f/dt) w^2, half is the
 * kinetic energy the shaft's store does not book (J_f changes, not only w: the store item
 * inertia_change, (dJ_f/dt) w^2 / 2), half the centrifugal force's work on the front
 * (excavator.c). Its channels are the angle, the speed and the torque the gear puts on it,
 * (J + J_f) dw/dt + (dJ_f/dt) w + T_f. See docs/components/swing.md. */
#include "internal.h"

#define S ddh_swing
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"shaft", P_SHAFT, offsetof(S, shaft), "", "", NAN, 0, 0, PF_REQ,
     "the rotational node it turns with: its swing gear's output (a gearbox's), or the shaft "
     "of the motor that turns it directly"},
    PR(inertia, "inertia", "kg.m2", "kg.m2", NAN, 0, 1e8, PF_REQ | PF_LOX,
       "inertia about the swing axis of the upper structure and, without `front`, of the "
       "front; with `front`, of the upper structure alone (the front's varies with its pose)"),
    {"front", P_LOAD, offsetof(S, front), "", "", NAN, 0, 0, PF_PORTOPT,
     "the excavator's front it carries: the front's inertia about the swing axis then "
     "follows its pose, and swinging pulls the front outwards (default: none)"},
    PR(front_radius, "front_radius", "m", "m", 0, -100, 100, 0,
       "with front: its boom foot pin, forward of the swing axis (negative: behind it)"),
    PR(friction_torque, "friction_torque", "N.m", "kNm", 0, 0, 1e7, 0,
       "the slewing ring's Coulomb friction torque"),
    PR(viscous, "viscous_friction", "N.m.s", "Nm.s/rad", 0, 0, 1e8, PF_ANGLE,
       "the slewing ring's viscous friction"),
    PR(speed_smoothing, "speed_smoothing", "rad/s", "rad/s", 0.005, 0, 1, PF_LOX | PF_ANGLE,
       "speed over which the friction's sign(w) is smoothed (tanh)"),
    PR(angle0, "initial_angle", "rad", "deg", 0, -1e3, 1e3, PF_ANGLE, "angle at t = 0"),
};
#undef PR

static const char *const xname[] = {"angle"};
static const double xnom[] = {1e-3}; /* rad */
static const ddh_equant quants[] = {
    {"friction", EQ_LOSS, "the slewing ring's friction", DDH_LG(DDH_LOSS_MECHANICAL)},
    {"inertia_change", EQ_STORE,
     "with a front: the kinetic energy the swing gains as the front's pose changes its "
     "inertia about the axis, the integral of (dJ_f/dt) w^2 / 2 (the shaft's store books "
     "the rest)",
     0}};
static const ddh_chan chans[] = {
    {"angle", "rad", "swing angle"},
    {"speed", "rad_s", "swing speed"},
    {"torque", "Nm", "torque its gear puts on it (inertia and friction)"},
    {"friction", "Nm", "the slewing ring's friction torque"},
    {"total_inertia", "kgm2", "its inertia about the swing axis, with a front's as it stands"},
};

/* a front is an excavator's (whose carrier hook takes the swing) */
static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *s = &c->u.swing;
  if (s->front >= 0 && m->comp[s->front].type != &ddh_type_excavator) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s.front: \"%s\" is a %s; a swing carries an excavator's front",
                    c->file, c->line, c->name, m->comp[s->front].name,
                    m->comp[s->front].type->name);
  }
  if (s->front >= 0) {
    m->var_inertia = true; /* its node's inertia follows the front's pose */
  }
  return DDH_OK;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x + DDH_SWING_ANGLE] = c->u.swing.angle0;
}

static double friction(const S *s, double om) {
  return s->friction_torque * ddh_ssign(om, s->speed_smoothing) + s->viscous * om;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)x;
  const S *s = &c->u.swing;
  double om = w->p[s->shaft], tf = friction(s, om);
  double jf = 0.0, jdot = 0.0; /* the front's inertia about the axis and its rate */
  if (s->front >= 0) {
    ddh_excavator_swing(&m->comp[s->front], w, &jf, &jdot);
  }
  w->tq[s->shaft] -= tf + jdot * om;
  w->jv[s->shaft] += jf;
  dx[c->x + DDH_SWING_ANGLE] = om;
  w->qd[c->q] = tf * om;
  w->qd[c->q + 1] = 0.5 * jdot * om * om;
  w->sc[c->s] = tf;
}

/* the acceleration of its node: a driven shaft's is its source's over the ratios */
static double accel(const ddh_model *m, int i, const ddh_work *w) {
  double r = 1.0;
  while (m->node[i].kin_from >= 0) {
    r *= m->node[i].kin_ratio;
    i = m->node[i].kin_from;
  }
  return w->pdot[i] / r;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  const S *s = &c->u.swing;
  double tf = w->sc[c->s];
  y[0] = x[c->x + DDH_SWING_ANGLE];
  y[1] = w->p[s->shaft];
  double jf = 0.0, jdot = 0.0;
  if (s->front >= 0) {
    ddh_excavator_swing(&m->comp[s->front], w, &jf, &jdot);
  }
  y[2] = (s->inertia + jf) * accel(m, s->shaft, w) + jdot * y[1] + tf;
  y[3] = tf;
  y[4] = s->inertia + jf;
}

static void attach(ddh_model *m, const ddh_comp *c) {
  m->node[c->u.swing.shaft].j_total += c->u.swing.inertia;
}

const ddh_ctype ddh_type_swing = {
    .name = "swing",
    .roles = DDH_ROLE_ROTARY,
    .summary = "an excavator's upper structure on its slewing ring (inertia, friction, angle)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 1, .xname = xname, .xnom = xnom,
    .nq = 2, .q = quants,
    .ny = 5, .y = chans,
    .nscratch = 1,
    .setup = setup, .init = init, .eval = eval, .out = out,
    .attach = attach,
};
