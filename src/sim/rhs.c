/* rhs.c - one evaluation of the network: the nodes' states, the components' kinematics,
 * flows, forces, torques and currents in evaluation order, then each domain's assembly of
 * its node equations
 *   hydraulic:  dp/dt = (sum(mdot) - rho dV_ch/dt - V d(rho)/dT dT/dt)
 *                       / (V d(rho)/dp + rho (C_acc + V_line/K_wall))
 *               (the dT/dt term with the fluid's thermal expansion: the oil's thermal node's)
 *   DC:         dV/dt = sum(i) / C
 *   rotational: dw/dt = sum(T) / J_total   (a driven shaft: no equation of its own; J_total
 *                                         with what the state adds, w->jv)
 * and the components that need dp/dt (accumulator flows, tank balances); last the heat of
 * every component's losses into the thermal node it names, and
 *   thermal:    dT/dt = sum(Q) / C         (an ambient's node: no equation of its own)
 * No allocation. */
#include "internal.h"

#include <string.h>

/* each domain's node: its state into the work area and its sums cleared (0), or 1 when the
 * state is outside the domain's model (the integrator then tries a smaller step) */
static int hydraulic_begin(const ddh_model *m, const ddh_node *n, int i, const double *x,
                           ddh_work *w) {
  double p = n->fixed ? n->p_fixed : x[n->x];
  if (!(p > 0.0) || !isfinite(p)) {
    return 1;
  }
  w->p[i] = p;
  if (!(m->fluid.thermal_props && n->thermal >= 0)) { /* else at its temperature, below */
    ddh_fluid_props(&m->fluid, p, &w->rho[i], &w->drho[i]);
  }
  w->nu[i] = m->fluid.viscosity; /* a thermal node's, below, where it names one */
  w->mdot[i] = w->qvol[i] = w->dvdt[i] = w->cacc[i] = w->pdot[i] = 0.0;
  w->vsp[i] = n->fixed ? 0.0
                       : n->volume * (isnan(n->wall_modulus)
                                          ? 1.0
                                          : 1.0 + (p - m->fluid.ref_pressure) / n->wall_modulus);
  return 0;
}

/* a bus or a shaft: its voltage or speed, and no oil */
static int other_begin(const ddh_model *m, int i, const double *x, ddh_work *w) {
  w->p[i] = ddh_node_p(m, i, x);
  w->rho[i] = w->drho[i] = 0.0;
  w->mdot[i] = w->qvol[i] = w->dvdt[i] = w->cacc[i] = w->vsp[i] = w->pdot[i] = 0.0;
  return isfinite(w->p[i]) ? 0 : 1;
}

/* each domain's node equation, and the power into its store (the ledger); dTdt: the rate
 * of the oil's temperature, with the fluid's thermal properties (0 without) */
static void hydraulic_finish(const ddh_node *n, int i, double dTdt, double *dx, ddh_work *w) {
  double cwall = isnan(n->wall_modulus) ? 0.0 : n->volume / n->wall_modulus;
  double denom = w->drho[i] * w->vsp[i] + w->rho[i] * (w->cacc[i] + cwall);
  double pd = (w->mdot[i] - w->rho[i] * w->dvdt[i] - (dTdt != 0.0 ? w->vsp[i] * w->drhot[i] * dTdt : 0.0)) / denom;
  w->pdot[i] = pd;
  dx[n->x] = pd;
  w->qd[n->q] = w->p[i] * (w->qvol[i] - w->dvdt[i] - w->cacc[i] * pd);
}

static void dc_finish(const ddh_node *n, int i, double *dx, ddh_work *w) {
  w->pdot[i] = w->idc[i] / n->capacitance; /* charge balance: C dV/dt = sum(i) */
  dx[n->x] = w->pdot[i];
  w->qd[n->q] = w->p[i] * w->idc[i];
}

static void rotational_finish(const ddh_model *m, const ddh_node *n, int i, double *dx,
                              ddh_work *w) {
  w->pdot[i] = w->tq[i] / ddh_node_inertia(m, w, i); /* torque balance: J dw/dt = sum(T) */
  dx[n->x] = w->pdot[i];
  w->qd[n->q] = w->p[i] * w->tq[i];
}

/* heat balance C dT/dt = sum(Q); the heat into the node (an ambient's: what it absorbs) */
static void thermal_finish(const ddh_node *n, int i, double *dx, ddh_work *w) {
  w->pdot[i] = n->x >= 0 ? w->heat[i] / n->heat_capacity : 0.0;
  if (n->x >= 0) {
    dx[n->x] = w->pdot[i];
  }
  w->qd[n->q] = w->heat[i];
}

/* the loss items of runs k0 .. k1 into the heat of their thermal nodes */
static void route_heat(const ddh_model *m, ddh_work *w, int k0, int k1) {
  for (int k = k0; k < k1; k++) {
    const int *r = m->heat_q + 3 * k;
    double *restrict h = &w->heat[r[2]];
    const double *restrict q = w->qd + r[0];
    for (int j = 0; j < r[1]; j++) {
      *h += q[j];
    }
  }
}

int ddh_rhs_eval(const ddh_model *m, ddh_work *w, double t, const double *x, double *dx) {
  const int nn = m->nnodes;
  w->t = t;
  w->dx = dx;
  for (int i = 0; i < nn; i++) {
    const ddh_node *n = &m->node[i];
    w->idc[i] = 0.0;
    w->tq[i] = 0.0;
    w->jv[i] = 0.0;
    w->heat[i] = 0.0;
    if (n->domain == DDH_DOMAIN_HYDRAULIC ? hydraulic_begin(m, n, i, x, w)
                                          : other_begin(m, i, x, w)) {
      return 1;
    }
  }
  /* the oil's viscosity: once per thermal node whose temperature some oil has, then into
   * the hydraulic nodes that name it */
  for (int k = 0; k < m->noil_th; k++) {
    int i = m->oil_list[k];
    w->nu[i] = m->node[i].fixed ? m->node[i].nu_held : ddh_fluid_viscosity(&m->fluid, w->p[i]);
  }
  for (int k = m->noil_th; k < m->noil_th + m->noil; k++) {
    int i = m->oil_list[k];
    w->nu[i] = w->nu[m->node[i].thermal];
  }
  /* and its density and bulk modulus, with the fluid's thermal properties */
  const bool tprops = m->fluid.thermal_props;
  for (int k = m->noil_th; tprops && k < m->noil_th + m->noil; k++) {
    int i = m->oil_list[k];
    ddh_fluid_props_t(&m->fluid, w->p[i], w->p[m->node[i].thermal], &w->rho[i], &w->drho[i],
                      &w->drhot[i]);
  }
  for (int k = 0; k < m->npass[0]; k++) {
    m->pass[0][k]->type->pre(m, m->pass[0][k], x, w);
  }
  for (int k = 0; k < m->npass[1]; k++) {
    m->pass[1][k]->type->eval(m, m->pass[1][k], t, x, dx, w);
  }
  /* an inertia that varies on a driven shaft turns with its source, through the ratio
   * squared (the farthest first, so that a chain of gears passes it on) */
  for (int k = 0; m->var_inertia && k < m->ndriven; k++) {
    const ddh_node *n = &m->node[m->driven[k]];
    w->jv[n->kin_from] += w->jv[m->driven[k]] / (n->kin_ratio * n->kin_ratio);
  }
  /* the oil's thermal expansion takes its temperature's rate: the heat of the losses known
   * by now (every component's but those with a post pass, whose are tiny: an accumulator's
   * regularization) gives it before the nodes' equations */
  int routed = 0;
  if (tprops && m->nthermal > 0) {
    route_heat(m, w, 0, m->nheat_pre);
    routed = m->nheat_pre;
    for (int i = 0; i < nn; i++) {
      const ddh_node *n = &m->node[i];
      if (n->domain == DDH_DOMAIN_THERMAL) {
        w->pdot[i] = n->x >= 0 ? w->heat[i] / n->heat_capacity : 0.0;
      }
    }
  }
  for (int i = 0; i < nn; i++) {
    const ddh_node *n = &m->node[i];
    if (n->x < 0) {
      continue; /* held by a tank, or driven by a gearbox */
    }
    if (n->domain == DDH_DOMAIN_HYDRAULIC) {
      hydraulic_finish(n, i, tprops && n->thermal >= 0 ? w->pdot[n->thermal] : 0.0, dx, w);
    } else if (n->domain == DDH_DOMAIN_DC) {
      dc_finish(n, i, dx, w);
    } else if (n->domain == DDH_DOMAIN_ROTATIONAL) {
      rotational_finish(m, n, i, dx, w);
    }
  }
  for (int k = 0; k < m->npass[2]; k++) {
    m->pass[2][k]->type->post(m, m->pass[2][k], x, w);
  }
  if (m->nthermal > 0) {
    route_heat(m, w, routed, m->nheat_q); /* every loss heats the node its component names */
    for (int i = 0; i < nn; i++) {
      if (m->node[i].domain == DDH_DOMAIN_THERMAL) {
        thermal_finish(&m->node[i], i, dx, w);
      }
    }
  }
  for (int i = 0; i < m->nx; i++) {
    if (!isfinite(dx[i])) {
      return 1;
    }
  }
  return 0;
}

void ddh_out_scratch(const ddh_model *m, const ddh_comp *c, const double *x, const ddh_work *w,
                     double *y) {
  (void)m;
  (void)x;
  for (int i = 0; i < c->type->ny; i++) {
    y[i] = w->sc[c->s + i];
  }
}
