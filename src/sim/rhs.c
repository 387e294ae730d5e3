/* rhs.c - one evaluation of the network: node properties, the components' kinematics,
 * flows, forces, torques and currents in evaluation order, then the node equations
 *   hydraulic: dp/dt = (sum(mdot) - rho dV_ch/dt) / (V d(rho)/dp + rho (C_acc + V_line/K_wall))
 *   DC:        dV/dt = sum(i) / C
 * and the components that need dp/dt (accumulator flows, tank balances). No allocation. */
#include "internal.h"

#include <string.h>

int ddh_rhs_eval(const ddh_model *m, ddh_work *w, double t, const double *x, double *dx) {
  const int nn = m->nnodes, nc = m->ncomps;
  w->t = t;
  for (int i = 0; i < nn; i++) {
    const ddh_node *n = &m->node[i];
    w->idc[i] = 0.0;
    if (n->domain == DDH_DOMAIN_DC) { /* a bus: its voltage, and no oil */
      w->p[i] = x[n->x];
      w->rho[i] = w->drho[i] = 0.0;
      w->mdot[i] = w->qvol[i] = w->dvdt[i] = w->cacc[i] = w->vsp[i] = w->pdot[i] = 0.0;
      if (!isfinite(w->p[i])) {
        return 1;
      }
      continue;
    }
    double p = n->fixed ? n->p_fixed : x[n->x];
    if (!(p > 0.0) || !isfinite(p)) {
      return 1; /* outside the fluid model's domain: ask for a smaller step */
    }
    w->p[i] = p;
    ddh_fluid_props(&m->fluid, p, &w->rho[i], &w->drho[i]);
    w->mdot[i] = 0.0;
    w->qvol[i] = 0.0;
    w->dvdt[i] = 0.0;
    w->cacc[i] = 0.0;
    w->vsp[i] = n->fixed ? 0.0
                         : n->volume * (isnan(n->wall_modulus)
                                            ? 1.0
                                            : 1.0 + (p - m->fluid.ref_pressure) / n->wall_modulus);
    w->pdot[i] = 0.0;
  }
  memset(w->tq, 0, (size_t)nc * sizeof *w->tq);
  /* kinematics first: motors before the gearboxes they drive (reverse order) */
  for (int k = nc - 1; k >= 0; k--) {
    const ddh_comp *c = &m->comp[m->order[k]];
    if (c->type->pre) {
      c->type->pre(m, c, x, w);
    }
  }
  for (int k = 0; k < nc; k++) {
    const ddh_comp *c = &m->comp[m->order[k]];
    if (c->type->eval) {
      c->type->eval(m, c, t, x, dx, w);
    }
  }
  for (int i = 0; i < nn; i++) {
    const ddh_node *n = &m->node[i];
    if (n->domain == DDH_DOMAIN_DC) { /* charge balance: C dV/dt = sum(i) */
      w->pdot[i] = w->idc[i] / n->capacitance;
      dx[n->x] = w->pdot[i];
      w->qd[n->q] = w->p[i] * w->idc[i];
      continue;
    }
    if (n->fixed) {
      continue;
    }
    double cwall = isnan(n->wall_modulus) ? 0.0 : n->volume / n->wall_modulus;
    double denom = w->drho[i] * w->vsp[i] + w->rho[i] * (w->cacc[i] + cwall);
    double pd = (w->mdot[i] - w->rho[i] * w->dvdt[i]) / denom;
    w->pdot[i] = pd;
    dx[n->x] = pd;
    w->qd[n->q] = w->p[i] * (w->qvol[i] - w->dvdt[i] - w->cacc[i] * pd);
  }
  for (int k = 0; k < nc; k++) {
    const ddh_comp *c = &m->comp[m->order[k]];
    if (c->type->post) {
      c->type->post(m, c, x, w);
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
