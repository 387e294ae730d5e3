/* boom.c - a planar boom (crane arm) turned about a pivot by the cylinder.
 * Pin-to-pin length s = s_0 + x; with the rod pin at (r_p, phi_p) in the boom frame and
 * the base pin at (r_b, phi_b): s^2 = r_p^2 + r_b^2 - 2 r_p r_b cos(psi), psi = th + phi_p - phi_b
 *   th' = d th/dx = s / (r_p r_b sin psi),  th'' = (sin psi - s cos psi th') / (r_p r_b sin^2 psi)
 * Lagrange in x: M = J_p th'^2, M' = 2 J_p th' th'', F_load = dU/dx = G cos(th) th',
 *   U = G sin(th), G = g (m_b l_cg + m_tip l_tip), J_p = J_cg + m_b l_cg^2 + m_tip l_tip^2. */
#include "internal.h"

#define S ddh_boom
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"tip_load", P_LOAD, offsetof(S, tip), "", "", NAN, 0, 0, PF_PORTOPT,
     "a mass component hanging at the tip"},
    PR(boom_mass, "boom_mass", "kg", "kg", NAN, 0, 1e7, PF_REQ, "mass of the boom itself"),
    PR(boom_length, "boom_length", "m", "m", NAN, 0, 100, PF_REQ | PF_LOX, "pivot to tip"),
    PR(boom_cg, "boom_cg", "m", "m", NAN, 0, 100, PF_OPT,
       "pivot to the boom's centre of gravity (default: half the length)"),
    PR(boom_inertia, "boom_inertia", "kg.m2", "kg.m2", NAN, 0, 1e7, PF_OPT,
       "boom inertia about its centre of gravity (default: slender rod m L^2/12)"),
    PR(tip_length, "tip_length", "m", "m", NAN, 0, 100, PF_OPT | PF_LOX,
       "pivot to the tip load (default: boom_length)"),
    PR(base_x, "base_x", "m", "m", NAN, -100, 100, PF_REQ,
       "cylinder base pin, horizontal offset from the pivot"),
    PR(base_y, "base_y", "m", "m", NAN, -100, 100, PF_REQ,
       "cylinder base pin, vertical offset from the pivot"),
    PR(attach_radius, "attach_radius", "m", "m", NAN, 0, 100, PF_REQ | PF_LOX,
       "rod pin: distance along the boom from the pivot"),
    PR(attach_offset, "attach_offset", "m", "m", 0, -100, 100, 0,
       "rod pin: offset perpendicular to the boom"),
    PR(retracted_length, "retracted_length", "m", "m", NAN, 0, 100, PF_REQ | PF_LOX,
       "pin-to-pin length of the cylinder fully retracted"),
};
#undef PR

static const ddh_chan chans[] = {
    {"angle", "rad", "boom angle above horizontal"},
    {"tip_height", "m", "height of the tip load above the pivot"},
    {"lever", "m", "moment arm of the cylinder force, ds/dtheta"},
};

typedef struct kin {
  double th, d1, d2;
} kin;

void ddh_pin_joint(double ra, double rb, double s, double sigma, double *psi, double *d1,
                   double *d2) {
  double k = ra * rb;
  double cpsi = (ra * ra + rb * rb - s * s) / (2.0 * k);
  cpsi = cpsi > 1 - 1e-12 ? 1 - 1e-12 : (cpsi < -1 + 1e-12 ? -1 + 1e-12 : cpsi);
  double p = acos(cpsi), sp = sin(p);
  double u1 = s / (k * sp);
  *psi = sigma * p;
  *d1 = sigma * u1;
  *d2 = sigma * ((sp - s * cpsi * u1) / (k * sp * sp));
}

static kin kinematics(const S *b, double xext) {
  double psi;
  kin r;
  ddh_pin_joint(b->rp, b->rb, b->retracted_length + xext, 1.0, &psi, &r.d1, &r.d2);
  r.th = psi + b->phib - b->phip;
  return r;
}

/* carried by a cylinder */
static int *carrier(ddh_comp *l, const ddh_comp *by) {
  if (!by) {
    l->u.boom.cyl = -1;
    return NULL;
  }
  return by->type == &ddh_type_cylinder ? &l->u.boom.cyl : NULL;
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *b = &c->u.boom;
  if (b->cyl < 0) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s:%d: %s: a boom must be carried by exactly one cylinder", c->file, c->line,
                    c->name);
  }
  double mt = 0.0;
  if (b->tip >= 0) {
    ddh_comp *t = &m->comp[b->tip];
    if (t->type != &ddh_type_mass) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s.tip_load: \"%s\" is a %s, not a mass",
                      c->file, c->line, c->name, t->name, t->type->name);
    }
    mt = t->u.mass.mass;
  }
  if (isnan(b->boom_cg)) {
    b->boom_cg = 0.5 * b->boom_length;
  }
  if (isnan(b->boom_inertia)) {
    b->boom_inertia = b->boom_mass * b->boom_length * b->boom_length / 12.0;
  }
  if (isnan(b->tip_length)) {
    b->tip_length = b->boom_length;
  }
  b->rp = hypot(b->attach_radius, b->attach_offset);
  b->phip = atan2(b->attach_offset, b->attach_radius);
  b->rb = hypot(b->base_x, b->base_y);
  b->phib = atan2(b->base_y, b->base_x);
  b->jp = b->boom_inertia + b->boom_mass * b->boom_cg * b->boom_cg +
          mt * b->tip_length * b->tip_length;
  b->moment = m->env.gravity * (b->boom_mass * b->boom_cg + mt * b->tip_length);
  if (b->jp <= 0) {
    return ddh_fail(err, DDH_ERR_RANGE, "%s:%d: %s: the boom has no inertia (masses are zero)",
                    c->file, c->line, c->name);
  }
  /* the cylinder must be able to reach every extension of its stroke */
  if (b->cyl >= 0) {
    double stroke = m->comp[b->cyl].u.cylinder.stroke;
    double smin = fabs(b->rp - b->rb), smax = b->rp + b->rb;
    double s0 = b->retracted_length, s1 = b->retracted_length + stroke;
    if (s0 <= smin || s1 >= smax) {
      return ddh_fail(err, DDH_ERR_RANGE,
                      "%s:%d: %s: the pin-to-pin length %.4g..%.4g m over the stroke must lie "
                      "strictly inside (%.4g, %.4g) m that the pin geometry allows",
                      c->file, c->line, c->name, s0, s1, smin, smax);
    }
  }
  return DDH_OK;
}

static double ext(const ddh_model *m, const ddh_comp *c, const double *x) {
  return x[m->comp[c->u.boom.cyl].x + DDH_CYL_POSITION];
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)dx;
  const S *b = &c->u.boom;
  int ci = (int)(c - m->comp);
  kin k = kinematics(b, ext(m, c, x));
  w->lm[ci] = b->jp * k.d1 * k.d1;
  w->ldm[ci] = 2.0 * b->jp * k.d1 * k.d2;
  w->lf[ci] = b->moment * cos(k.th) * k.d1;
}

static void out(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                double *y) {
  (void)w;
  const S *b = &c->u.boom;
  kin k = kinematics(b, ext(m, c, x));
  y[0] = k.th;
  y[1] = b->tip_length * sin(k.th);
  y[2] = 1.0 / k.d1;
}

static double stored(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w) {
  (void)w;
  const S *b = &c->u.boom;
  return b->moment * sin(kinematics(b, ext(m, c, x)).th);
}

const ddh_ctype ddh_type_boom = {
    .name = "boom",
    .roles = DDH_ROLE_POTENTIAL | DDH_ROLE_LOAD,
    .summary = "planar boom turned by the cylinder, with a mass at the tip (test crane)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .ny = 3, .y = chans,
    .setup = setup, .eval = eval, .out = out, .stored = stored,
    .carrier = carrier,
};
