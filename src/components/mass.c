/* mass.c - a payload mass. On a cylinder's rod: M = m, F_load = m g sin(angle),
 * U = m g sin(angle) x. At a boom's tip: the boom accounts for it (boom.c). */
#include "internal.h"

#define S ddh_mass
static const ddh_param params[] = {
    {"mass", P_REAL, offsetof(S, mass), "kg", "kg", NAN, 0, 1e7, PF_REQ | PF_LOX, "payload mass"},
    {"angle", P_REAL, offsetof(S, angle), "rad", "deg", 0.5 * DDH_PI, -0.5 * DDH_PI,
     0.5 * DDH_PI, 0, "inclination of the cylinder axis above horizontal (90 deg: lifting)"},
};

static const ddh_chan chans[] = {{"height", "m", "height gained above the start"}};

static double height(const ddh_model *m, const ddh_comp *c, const double *x) {
  const S *p = &c->u.mass;
  if (p->cyl < 0) {
    return 0.0;
  }
  const ddh_comp *cy = &m->comp[p->cyl];
  return (x[cy->x] - cy->u.cylinder.x0) * sin(p->angle);
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  (void)x;
  (void)dx;
  const S *p = &c->u.mass;
  int ci = (int)(c - m->comp);
  w->lm[ci] = p->mass;
  w->ldm[ci] = 0.0;
  w->lf[ci] = p->mass * m->env.gravity * sin(p->angle);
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

const ddh_ctype ddh_type_mass = {
    .name = "mass",
    .summary = "payload mass on a cylinder rod (inclined) or at a boom tip",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .order = 20,
    .ny = 1, .y = chans,
    .eval = eval, .out = out, .stored = stored,
};
