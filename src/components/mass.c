/* mass.c - a payload mass. On a cylinder's rod: M = m, F_load = m g sin(angle),
 * U = m g sin(angle) x. At a boom's tip: the boom accounts for it (boom.c).
 * Inputs (co-simulation, ddh_set_input): "NAME.force" an external force against
 * extension [N], "NAME.mass" the payload mass now [kg]. The part that differs from the
 * parameter, (m_in - m) g sin(angle) + F_ext, acts as an external force whose work on
 * the rod is booked as the boundary item external_work; the inertia follows m_in. */
#include "internal.h"

#define S ddh_mass
static const ddh_param params[] = {
    {"mass", P_REAL, offsetof(S, mass), "kg", "kg", NAN, 0, 1e7, PF_REQ | PF_LOX, "payload mass"},
    {"angle", P_REAL, offsetof(S, angle), "rad", "deg", 0.5 * DDH_PI, -0.5 * DDH_PI,
     0.5 * DDH_PI, 0, "inclination of the cylinder axis above horizontal (90 deg: lifting)"},
};

static const ddh_chan chans[] = {{"height", "m", "height gained above the start"}};
static const ddh_equant quants[] = {
    {"external_work", EQ_BOUNDARY, "work done against an external force or extra mass", 0},
};

static double height(const ddh_model *m, const ddh_comp *c, const double *x) {
  const S *p = &c->u.mass;
  if (p->cyl < 0) {
    return 0.0;
  }
  const ddh_comp *cy = &m->comp[p->cyl];
  return (x[cy->x + DDH_CYL_POSITION] - cy->u.cylinder.x0) * p->sin_angle;
}

/* carried by a cylinder's rod, or at a boom's tip */
static int *carrier(ddh_comp *l, const ddh_comp *by) {
  S *p = &l->u.mass;
  if (!by) {
    p->cyl = p->boom = -1;
    return NULL;
  }
  return by->type == &ddh_type_cylinder ? &p->cyl : (by->type == &ddh_type_boom ? &p->boom : NULL);
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *p = &c->u.mass;
  if ((p->cyl < 0) == (p->boom < 0)) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s: a mass must be carried by exactly one cylinder or boom", m->path,
                    c->line, c->name);
  }
  c->u.mass.sin_angle = sin(c->u.mass.angle);
  return DDH_OK;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)dx;
  const S *p = &c->u.mass;
  int ci = (int)(c - m->comp);
  double g = m->env.gravity * p->sin_angle;
  double extra = 0.0, fext = 0.0;
  if (w->in_mass && p->cyl >= 0) { /* the inputs act on a rod-borne mass */
    extra = isnan(w->in_mass[ci]) ? 0.0 : w->in_mass[ci] - p->mass;
    fext = isnan(w->in_force[ci]) ? 0.0 : w->in_force[ci];
  }
  w->lm[ci] = p->mass + extra;
  w->ldm[ci] = 0.0;
  w->lf[ci] = p->mass * g + extra * g + fext;
  if (w->qd && c->q >= 0 && p->cyl >= 0) {
    w->qd[c->q] = (extra * g + fext) * x[m->comp[p->cyl].x + DDH_CYL_VELOCITY];
  }
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)w;
  y[0] = height(m, c, x);
}

static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  (void)w;
  return c->u.mass.mass * m->env.gravity * height(m, c, x);
}

static const ddh_input inputs[] = {
    {"force", "force_in", "N", "external force on the payload, against extension", 0},
    {"mass", "mass_in", "kg", "payload mass now (until set: the parameter)", DDH_IN_LO_OPEN},
};

/* the inputs act on a rod-borne mass only */
static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  const S *p = &c->u.mass;
  int ci = (int)(c - m->comp);
  if (p->cyl < 0) {
    return DDH_ERR_KEY;
  }
  if (k == 0) {
    w->in_force[ci] = value;
    return DDH_OK;
  }
  if (!isnan(value) && !(value > 0.0)) {
    return DDH_ERR_RANGE;
  }
  /* mass that joins (or leaves) the moving rod brings its kinetic energy with it: the
   * ledger books it across the boundary, so the balance still closes */
  double before = isnan(w->in_mass[ci]) ? p->mass : w->in_mass[ci];
  double after = isnan(value) ? p->mass : value;
  double v = x[m->comp[p->cyl].x + DDH_CYL_VELOCITY];
  if (c->q >= 0) {
    xq[c->q] -= 0.5 * (after - before) * v * v;
  }
  w->in_mass[ci] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  (void)m;
  *start = k ? c->u.mass.mass : 0.0;
  *lo = k ? 0.0 : -1e9;
  *hi = k ? 1e7 : 1e9;
  return c->u.mass.cyl >= 0;
}

const ddh_ctype ddh_type_mass = {
    .name = "mass",
    .roles = DDH_ROLE_POTENTIAL | DDH_ROLE_LOAD,
    .summary = "payload mass on a cylinder rod (inclined) or at a boom tip",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 1, .y = chans,
    .setup = setup, .eval = eval, .out = out, .stored = stored,
    .nin = 2, .in = inputs, .input = input, .input_range = input_range,
    .carrier = carrier,
};
