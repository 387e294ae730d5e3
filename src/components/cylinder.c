/* cylinder.c - asymmetric double-acting cylinder carrying a load.
 *   V_cap = V_0,cap + A1 x,  V_rod = V_0,rod + A3 (L - x)
 *   M(x) dv/dt = p_cap A1 - p_rod A3 - p_amb A_rod - F_f(v) + F_stop - F_load(x) - M'(x) v^2/2
 *   F_f = (F_c + (F_s - F_c) exp(-(v/v_s)^2)) tanh(v/v_eps) + b (nu/nu_f) v,
 *   leakage Q = K (nu_f/nu) (p_cap - p_rod), nu the chambers' mean viscosity, nu_f the fluid's
 *   end stops (Hunt-Crossley): F = delta (k + c d(delta)/dt) >= 0 beyond 0 and L,
 *   located as events (root functions at x = 0 and x = L).
 * M(x), M'(x), F_load(x) come from the load (mass or boom); on a mechanism (an excavator's
 * front) the rod's net force goes to the mechanism, which solves the accelerations of all
 * its cylinders together. See docs/components/cylinder.md. */
#include "internal.h"

#define S ddh_cylinder
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"cap", P_NODE, offsetof(S, cap), "", "", NAN, 0, 0, PF_REQ, "piston-side (A1) chamber"},
    {"rod", P_NODE, offsetof(S, rod), "", "", NAN, 0, 0, PF_REQ, "rod-side (A3) chamber"},
    {"load", P_LOAD, offsetof(S, load), "", "", NAN, 0, 0, PF_REQ,
     "the load on the rod: a mass, a boom or an excavator"},
    PR(piston_d, "piston_diameter", "m", "mm", NAN, 0, 10, PF_REQ | PF_LOX, "bore"),
    PR(rod_d, "rod_diameter", "m", "mm", NAN, 0, 10, PF_REQ | PF_LOX, "rod diameter"),
    PR(stroke, "stroke", "m", "mm", NAN, 0, 100, PF_REQ | PF_LOX, "stroke length"),
    PR(max_pressure, "max_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "rated maximum chamber pressure; time above it is reported. Default: not rated"),
    PR(dead_cap, "dead_volume_cap", "m3", "cm3", 20e-6, 0, 1, PF_LOX,
       "cap chamber volume at zero extension"),
    PR(dead_rod, "dead_volume_rod", "m3", "cm3", 20e-6, 0, 1, PF_LOX,
       "rod chamber volume at full extension"),
    PR(x0, "initial_position", "m", "mm", 0.02, 0, 100, 0, "extension at t = 0"),
    PR(piston_mass, "piston_mass", "kg", "kg", 2.0, 0, 1e5, PF_LOX,
       "moving mass of piston and rod (inertia only)"),
    PR(fc, "friction_coulomb", "N", "N", 50, 0, 1e7, 0, "Coulomb (sliding) seal friction"),
    PR(fs, "friction_static", "N", "N", 80, 0, 1e7, 0,
       "breakaway friction (Stribeck peak), >= friction_coulomb"),
    PR(vs, "stribeck_velocity", "m/s", "mm/s", 10e-3, 0, 10, PF_LOX, "Stribeck velocity"),
    PR(bv, "friction_viscous", "N.s/m", "N.s/m", 1000, 0, 1e8, 0,
       "viscous seal friction at the fluid's viscosity; goes as the chambers' viscosity"),
    PR(v_eps, "friction_smoothing", "m/s", "mm/s", 1e-3, 0, 1, PF_LOX,
       "velocity over which sign(v) is smoothed (tanh)"),
    PR(leakage, "leakage", "m3/(s.Pa)", "m3/(s.Pa)", 0, 0, 1e-6, 0,
       "laminar leakage across the piston at the fluid's viscosity; goes as 1/viscosity"),
    PR(k_stop, "stop_stiffness", "N/m", "N/m", 1e8, 0, 1e12, PF_LOX, "end-stop stiffness"),
    PR(c_stop, "stop_damping", "N.s/m2", "N.s/m2", 1e9, 0, 1e14, 0,
       "end-stop Hunt-Crossley damping"),
};
#undef PR

static const char *const xname[] = {"position", "velocity"};
static const double xnom[] = {1e-2, 1e-2}; /* 10 mm, 10 mm/s */
static const ddh_equant quants[] = {
    {"friction", EQ_LOSS, "seal friction", DDH_LG(DDH_LOSS_CYLINDER)},
    {"leakage", EQ_LOSS, "leakage across the piston", DDH_LG(DDH_LOSS_CYLINDER)},
    {"end_stop", EQ_LOSS, "energy absorbed by the end stops", DDH_LG(DDH_LOSS_CYLINDER)},
    {"hydraulic_work", EQ_INFO, "hydraulic work on the piston, integral of (p1 A1 - p3 A3) v", DDH_QR_HYDRAULIC},
};
static const ddh_chan chans[] = {
    {"position", "m", "extension"},
    {"velocity", "m_s", "extension speed"},
    {"force", "N", "hydraulic force p_cap A1 - p_rod A3 - p_amb A_rod"},
    {"friction", "N", "seal friction force"},
    {"cap_flow", "m3_s", "volume rate of the cap chamber A1 v"},
    {"rod_flow", "m3_s", "volume rate out of the rod chamber A3 v"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *p = &c->u.cylinder;
  if (p->rod_d >= p->piston_d) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s.rod_diameter: %.4g m must be smaller than piston_diameter %.4g m",
                    c->file, c->line, c->name, p->rod_d, p->piston_d);
  }
  if (p->x0 > p->stroke) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s.initial_position: %.4g m is outside the stroke [0, %.4g] m",
                    c->file, c->line, c->name, p->x0, p->stroke);
  }
  if (p->fs < p->fc) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s.friction_static: %.4g N must be >= friction_coulomb %.4g N",
                    c->file, c->line, c->name, p->fs, p->fc);
  }
  if (p->cap == p->rod) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: cap and rod name the same node", c->file,
                    c->line, c->name);
  }
  p->a1 = 0.25 * DDH_PI * p->piston_d * p->piston_d;
  p->arod = 0.25 * DDH_PI * p->rod_d * p->rod_d;
  p->a3 = p->a1 - p->arod;
  p->mech = (m->comp[p->load].type->roles & DDH_ROLE_MECHANISM) != 0;
  return DDH_OK;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x + DDH_CYL_POSITION] = c->u.cylinder.x0;
  x[c->x + DDH_CYL_VELOCITY] = 0.0;
}

/* end-stop force on the piston (positive = extending) and its dissipated power */
static double stop_force(const S *p, double x, double v, double *loss, double *stored) {
  double f = 0.0;
  *loss = 0.0;
  *stored = 0.0;
  if (x > p->stroke) {
    double d = x - p->stroke;
    double fc = d * (p->k_stop + p->c_stop * v);
    fc = fc > 0 ? fc : 0.0;
    f = -fc;
    *loss = (fc - p->k_stop * d) * v;
    *stored = 0.5 * p->k_stop * d * d;
  } else if (x < 0) {
    double d = -x;
    double fc = d * (p->k_stop - p->c_stop * v);
    fc = fc > 0 ? fc : 0.0;
    f = fc;
    *loss = -(fc - p->k_stop * d) * v;
    *stored = 0.5 * p->k_stop * d * d;
  }
  return f;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *p = &c->u.cylinder;
  double pos = x[c->x + DDH_CYL_POSITION], v = x[c->x + DDH_CYL_VELOCITY];
  double pc = w->p[p->cap], pr = w->p[p->rod];
  w->vsp[p->cap] += p->dead_cap + p->a1 * pos;
  w->vsp[p->rod] += p->dead_rod + p->a3 * (p->stroke - pos);
  w->dvdt[p->cap] += p->a1 * v;
  w->dvdt[p->rod] -= p->a3 * v;
  /* the oil's viscosity in the chambers against the fluid's (where the coefficients are
   * given): the laminar leakage goes as 1/nu, the seals' viscous friction as nu */
  double nr = 0.5 * (w->nu[p->cap] + w->nu[p->rod]) / m->fluid.viscosity;
  double ql = p->leakage / nr * (pc - pr);
  ddh_flow(w, p->cap, p->rod, ql);
  double fh = pc * p->a1 - pr * p->a3 - m->env.ambient_pressure * p->arod;
  double ff = (p->fc + (p->fs - p->fc) * exp(-(v / p->vs) * (v / p->vs))) * tanh(v / p->v_eps) +
              p->bv * nr * v;
  double sloss, sstore;
  double fs = stop_force(p, pos, v, &sloss, &sstore);
  double mass = p->piston_mass + w->lm[p->load];
  dx[c->x + DDH_CYL_POSITION] = v;
  if (p->mech) { /* the mechanism solves the acceleration, its post pass (lm is 0) */
    w->fa[c - m->comp] = fh - ff + fs;
    dx[c->x + DDH_CYL_VELOCITY] = 0.0;
  } else {
    dx[c->x + DDH_CYL_VELOCITY] =
        (fh - ff + fs - w->lf[p->load] - 0.5 * w->ldm[p->load] * v * v) / mass;
  }
  double *q = w->qd + c->q;
  q[0] = ff * v;
  q[1] = ql * (pc - pr);
  q[2] = sloss;
  q[3] = (pc * p->a1 - pr * p->a3) * v;
  double *s = w->sc + c->s;
  s[0] = fh;
  s[1] = ff;
  s[2] = mass;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)m;
  const S *p = &c->u.cylinder;
  double v = x[c->x + DDH_CYL_VELOCITY];
  y[0] = x[c->x + DDH_CYL_POSITION];
  y[1] = v;
  y[2] = w->sc[c->s];
  y[3] = w->sc[c->s + 1];
  y[4] = p->a1 * v;
  y[5] = p->a3 * v;
}

/* kinetic energy of everything moving with the rod, end-stop spring, work against the
 * ambient pressure on the rod end (the load's potential is the load's) */
static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  const S *p = &c->u.cylinder;
  double pos = x[c->x + DDH_CYL_POSITION], v = x[c->x + DDH_CYL_VELOCITY];
  double loss, spring;
  (void)stop_force(p, pos, v, &loss, &spring);
  return 0.5 * w->sc[c->s + 2] * v * v + spring + m->env.ambient_pressure * p->arod * pos;
}

static void roots(const ddh_model *m, const ddh_comp *c, const double *x, double *g) {
  (void)m;
  g[0] = x[c->x + DDH_CYL_POSITION];
  g[1] = x[c->x + DDH_CYL_POSITION] - c->u.cylinder.stroke;
}

static const ddh_rating ratings[] = {
    {"max_pressure", 1, "Pa", "the higher chamber pressure against its rating"}};

static void rate(const ddh_model *m, const ddh_comp *c, const double *x, double *value,
                 double *limit) {
  double pc = ddh_node_p(m, c->u.cylinder.cap, x), pr = ddh_node_p(m, c->u.cylinder.rod, x);
  value[0] = pc > pr ? pc : pr;
  limit[0] = c->u.cylinder.max_pressure;
}

/* the chamber pressure not given follows from the load's static equilibrium at x0 */
static ddh_status equilibrium(ddh_model *m, const ddh_comp *c, int pass, ddh_error *err) {
  if (pass != 0) {
    return DDH_OK;
  }
  const S *cy = &c->u.cylinder;
  ddh_node *nc = &m->node[cy->cap], *nr = &m->node[cy->rod];
  double fl = ddh_load_force(m, (int)(c - m->comp), cy->x0);
  if (isnan(fl)) {
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  double pamb = m->env.ambient_pressure * cy->arod;
  if (isnan(nc->p0) && !isnan(nr->p0)) {
    nc->p0 = (nr->p0 * cy->a3 + pamb + fl) / cy->a1;
  } else if (isnan(nr->p0) && !isnan(nc->p0)) {
    nr->p0 = (nc->p0 * cy->a1 - pamb - fl) / cy->a3;
  } else if (isnan(nr->p0) && isnan(nc->p0)) {
    return ddh_fail(err, DDH_ERR_KEY,
                    "%s:%d: %s: give initial_pressure of node \"%s\" or \"%s\"; the other "
                    "follows from static equilibrium",
                    c->file, c->line, c->name, nc->name, nr->name);
  }
  if (nc->p0 <= 0 || nr->p0 <= 0) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "%s:%d: %s: static equilibrium needs a non-positive chamber pressure "
                    "(cap %.4g Pa, rod %.4g Pa); raise the given initial_pressure",
                    c->file, c->line, c->name, nc->p0, nr->p0);
  }
  return DDH_OK;
}

const ddh_ctype ddh_type_cylinder = {
    .name = "cylinder",
    .roles = DDH_ROLE_CYLINDER,
    .summary = "asymmetric double-acting cylinder with seal friction and end stops",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 2, .xname = xname, .xnom = xnom,
    .nq = 4, .q = quants,
    .ny = 6, .y = chans,
    .nscratch = 3,
    .nroots = 2,
    .setup = setup, .init = init, .eval = eval, .out = out, .stored = stored, .roots = roots,
    .nrat = 1, .rat = ratings, .rate = rate,
    .equilibrium = equilibrium,
};
