/* tank.c - an open reservoir: holds its node at a fixed pressure (the node has no
 * pressure state). What the reservoir takes in is counted as mass and as energy p*Q
 * leaving the circuit, so that the ledgers still close. */
#include "internal.h"

#define S ddh_tank
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ, "the node it holds"},
    {"pressure", P_REAL, offsetof(S, pressure), "Pa", "MPa", 101325.0, 0, 1e8, PF_LOX,
     "absolute pressure of the reservoir"},
};

static const ddh_equant quants[] = {
    {"outflow_energy", EQ_BOUNDARY, "energy p*Q carried into the reservoir", 0},
    {"oil_in", EQ_MASS, "oil mass taken into the reservoir [kg]", 0},
};
static const ddh_chan chans[] = {{"flow", "m3_s", "flow into the reservoir"}};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  ddh_node *n = &m->node[c->u.tank.port];
  if (n->fixed) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: node \"%s\" already has a tank", m->path,
                    c->line, c->name, n->name);
  }
  n->fixed = 1;
  n->p_fixed = c->u.tank.pressure;
  return DDH_OK;
}

static void post(const ddh_model *m, const ddh_comp *c, const double *x, ddh_work *w) {
  (void)m;
  (void)x;
  int n = c->u.tank.port;
  double q = w->qvol[n] - w->dvdt[n];
  w->qd[c->q] = w->p[n] * q;
  w->qd[c->q + 1] = w->mdot[n] - w->rho[n] * w->dvdt[n];
  w->sc[c->s] = q;
}


const ddh_ctype ddh_type_tank = {
    .name = "tank",
    .summary = "open reservoir at fixed pressure (makes its node a boundary)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 2, .q = quants,
    .ny = 1, .y = chans,
    .nscratch = 1,
    .setup = setup, .post = post, .out = ddh_out_scratch,
};
