/* operator.c - the operator of a machine at one lever: every sample it reads its
 * cylinder's extension (or its swing's angle) and moves the lever towards the position the
 * work cycle asks for,
 *   u = k_ff v_ref + k (x_ref - x) outside a dead band of the error, clipped to -1 .. 1,
 * x_ref the `reference` curve against time (`angle_reference`, with the angle_ keys, for a
 * swing), v_ref its slope. The lever is a valve's spool (a positive command feeds the
 * valve's port A: wire it to the cap side, it extends the cylinder) or an electric
 * motor's speed request, u full_speed. With a response_time tau the lever follows the law
 * through a first-order lag, u_k = u_k-1 + (u - u_k-1) T / (tau + T) (backward Euler at the
 * sample time T). See docs/components/operator.md. */
#include "internal.h"

#define S ddh_operator
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"valve", P_COMP, offsetof(S, valve), "", "", NAN, 0, 0, 0,
     "the valve section it moves (an ls_valve); or motor:"},
    {"motor", P_COMP, offsetof(S, motor), "", "", NAN, 0, 0, 0,
     "the electric motor whose speed it requests (a pmsm in speed control); or valve:"},
    {"cylinder", P_COMP, offsetof(S, cylinder), "", "", NAN, 0, 0, 0,
     "the cylinder it watches; or swing:"},
    {"swing", P_COMP, offsetof(S, swing), "", "", NAN, 0, 0, 0,
     "the swing it watches (its angle); or cylinder:"},
    {"reference", P_CURVE, offsetof(S, reference), "s|m", "s|m", NAN, -100, 100, 0,
     "the cylinder's extension the cycle asks for, against time"},
    PR(gain, "gain", "1/m", "1/mm", 20.0, 0, 1e6, PF_LOX,
       "command per metre of position error"),
    PR(feedforward, "feedforward", "s/m", "s/m", 0, 0, 1e4, 0,
       "command per m/s of the reference's speed"),
    PR(deadband, "deadband", "m", "mm", 0, 0, 1, 0, "position error it leaves alone"),
    {"angle_reference", P_CURVE, offsetof(S, angle_reference), "s|rad", "s|deg", NAN, -1e3, 1e3,
     0, "the swing's angle the cycle asks for, against time"},
    PR(angle_gain, "angle_gain", "1/rad", "1/deg", 1.0, 0, 1e6, PF_LOX | PF_ANGLE,
       "command per radian of angle error"),
    PR(angle_feedforward, "angle_feedforward", "s/rad", "s/deg", 0, 0, 1e4, PF_ANGLE,
       "command per rad/s of the angle reference's speed"),
    PR(angle_deadband, "angle_deadband", "rad", "deg", 0, 0, 1, PF_ANGLE,
       "angle error it leaves alone"),
    PR(full_speed, "full_speed", "rad/s", "rpm", NAN, 0, 1e4, PF_OPT | PF_LOX | PF_ANGLE,
       "with motor: the speed it requests at full lever (default: the motor's max_speed)"),
    PR(period, "sample_time", "s", "ms", 0.01, 1e-5, 10, PF_LOX, "its sample time"),
    PR(lag, "response_time", "s", "ms", 0, 0, 10, 0,
       "time constant of the lever's first-order lag behind the law (the hand and the "
       "joystick; 0: none)"),
};
#undef PR

static const ddh_chan chans[] = {
    {"reference", "m", "the extension the cycle asks for (0 watching a swing)"},
    {"command", "1", "the lever command it gives"},
    {"angle_reference", "rad", "the swing angle the cycle asks for (0 watching a cylinder)"},
};

/* exactly one of the two keys ka and kb given (a and b their components, -1: not given) */
static ddh_status one_of(const ddh_comp *c, int a, int b, const char *ka, const char *kb,
                         ddh_error *err) {
  if ((a >= 0) == (b >= 0)) {
    return ddh_fail(err, DDH_ERR_KEY, "%s:%d: %s: give %s %s or %s", c->file, c->line, c->name,
                    a >= 0 ? "only one of" : "one of", ka, kb);
  }
  return DDH_OK;
}

/* key's component i (-1: not given) is what the operator needs (ok), else the error */
static ddh_status is_a(const ddh_model *m, const ddh_comp *c, int i, const char *key,
                       bool ok, const char *what, ddh_error *err) {
  if (i < 0 || ok) {
    return DDH_OK;
  }
  return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s.%s: \"%s\" is a %s, not %s", c->file,
                  c->line, c->name, key, m->comp[i].name, m->comp[i].type->name, what);
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *o = &c->u.op;
  ddh_status st = one_of(c, o->valve, o->motor, "valve:", "motor:", err);
  st = st ? st : one_of(c, o->cylinder, o->swing, "cylinder:", "swing:", err);
  st = st ? st
          : is_a(m, c, o->valve, "valve",
                 o->valve < 0 || m->comp[o->valve].type == &ddh_type_ls_valve, "an ls_valve", err);
  st = st ? st
          : is_a(m, c, o->motor, "motor",
                 o->motor < 0 || (m->comp[o->motor].type->roles & DDH_ROLE_MOTOR),
                 "an electric motor", err);
  st = st ? st
          : is_a(m, c, o->cylinder, "cylinder",
                 o->cylinder < 0 || (m->comp[o->cylinder].type->roles & DDH_ROLE_CYLINDER),
                 "a cylinder", err);
  st = st ? st
          : is_a(m, c, o->swing, "swing",
                 o->swing < 0 || (m->comp[o->swing].type->roles & DDH_ROLE_ROTARY),
                 "a swing", err);
  if (st) {
    return st;
  }
  int ref = o->cylinder >= 0 ? o->reference : o->angle_reference;
  if (ref < 0) {
    return ddh_fail(err, DDH_ERR_KEY, "%s:%d: %s: give %s, the %s the cycle asks for", c->file,
                    c->line, c->name, o->cylinder >= 0 ? "reference" : "angle_reference",
                    o->cylinder >= 0 ? "cylinder's extension" : "swing's angle");
  }
  if (o->motor >= 0 && isnan(o->full_speed)) {
    o->full_speed = m->comp[o->motor].u.pmsm.speed_max;
  }
  return DDH_OK;
}

static double period(const ddh_comp *c) { return c->u.op.period; }

static void sample_reset(const ddh_model *m, const ddh_comp *c, double *ds) {
  (void)m;
  (void)c;
  ds[0] = 0.0;
}

static void sample(const ddh_model *m, const ddh_comp *c, double t, const double *x, ddh_work *w,
                   double *ds) {
  const S *o = &c->u.op;
  const bool cyl = o->cylinder >= 0;
  const ddh_table *ref = &m->curves[cyl ? o->reference : o->angle_reference];
  double xr = ddh_table_eval(ref, t);
  double vr = (ddh_table_eval(ref, t + o->period) - xr) / o->period;
  double e = xr - (cyl ? x[m->comp[o->cylinder].x + DDH_CYL_POSITION]
                       : x[m->comp[o->swing].x + DDH_SWING_ANGLE]);
  double db = cyl ? o->deadband : o->angle_deadband;
  double eb = e > db ? e - db : (e < -db ? e + db : 0.0);
  double u = cyl ? o->feedforward * vr + o->gain * eb
                 : o->angle_feedforward * vr + o->angle_gain * eb;
  u = u > 1.0 ? 1.0 : (u < -1.0 ? -1.0 : u);
  u = o->lag > 0.0 ? ds[0] + (u - ds[0]) * o->period / (o->lag + o->period) : u;
  ds[0] = u;
  if (o->valve >= 0) {
    w->in_cmd[o->valve] = u;
  } else {
    w->in_speed[o->motor] = u * o->full_speed;
  }
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)x;
  const S *o = &c->u.op;
  y[0] = o->cylinder >= 0 ? ddh_table_eval(&m->curves[o->reference], w->t) : 0.0;
  y[1] = w->ds ? w->ds[c->ds] : 0.0;
  y[2] = o->swing >= 0 ? ddh_table_eval(&m->curves[o->angle_reference], w->t) : 0.0;
}

/* the cylinder or swing it watches, and its reference (channel 0 or 2) */
static int tracks(const ddh_model *m, const ddh_comp *c, int *ref) {
  (void)m;
  *ref = c->u.op.cylinder >= 0 ? 0 : 2;
  return c->u.op.cylinder >= 0 ? c->u.op.cylinder : c->u.op.swing;
}

const ddh_ctype ddh_type_operator = {
    .name = "operator",
    .summary = "an operator at a lever: a sampled position law that moves a valve's spool",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .ny = 3, .y = chans,
    .setup = setup, .out = out,
    .nds = 1, .period = period, .sample_reset = sample_reset, .sample = sample,
    .tracks = tracks,
};
