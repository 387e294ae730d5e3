/* thermal_conductance.c - heat flow between two thermal nodes in proportion to their
 * temperature difference (conduction through a wall, convection to the air as h A, a
 * cooler as its UA):  Q = G (T_a - T_b)  from a to b (docs/components/thermal_conductance.md). */
#include "internal.h"

#define S ddh_conductance
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ | PF_THERM, "one thermal node"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ | PF_THERM, "the other"},
    {"conductance", P_REAL, offsetof(S, conductance), "W/K", "W/K", NAN, 0, 1e9,
     PF_REQ | PF_LOX, "thermal conductance G (h A for convection, UA for a cooler)"},
};
static const ddh_chan chans[] = {{"heat_flow", "W", "heat flow from a to b"}};

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *g = &c->u.conductance;
  double q = g->conductance * (w->p[g->a] - w->p[g->b]);
  w->heat[g->a] -= q;
  w->heat[g->b] += q;
  w->sc[c->s] = q;
}

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  return ddh_two_nodes(m, c, c->u.conductance.a, c->u.conductance.b, "a and b", err);
}

const ddh_ctype ddh_type_thermal_conductance = {
    .name = "thermal_conductance",
    .summary = "heat flow between two thermal nodes, G (T_a - T_b)",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .ny = 1,
    .y = chans,
    .nscratch = 1,
    .setup = setup,
    .eval = eval,
    .out = ddh_out_scratch,
};
