/* machine.c - the energy of a whole machine (ddh_machine_audit): each zone's draw from and
 * return to the DC bus with its losses by group, what sits on no zone (the bus, its
 * storage and its sources: batteries, supercapacitors, gensets, choppers) with its supply,
 * losses and stored change, and how much of the energy one zone regenerates another zone
 * uses at once. Read off the ledger by roles and loss groups, sampled at the output
 * interval (ddh_machine_audit_simulate): in each interval the zones' net draws are netted against their net returns,
 * and the smaller is energy that moved from zone to zone without a store between. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

/* what the zones' ledger items hold now: per zone the DC drawn and returned */
static void zone_dc(const ddh_model *m, const ddh_data *d, double *in, double *out) {
  for (int z = 0; z < m->nzones; z++) {
    in[z] = out[z] = 0.0;
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    int z = m->zone[i];
    for (int j = 0; z >= 0 && j < c->type->nq; j++) {
      int role = c->type->q[j].role;
      in[z] += role == DDH_QR_DC_IN ? ddh_energy_item_value(m, d, c->q + j) : 0.0;
      out[z] += role == DDH_QR_DC_OUT ? ddh_energy_item_value(m, d, c->q + j) : 0.0;
    }
  }
}

/* the sum of output channels whose name ends in ".suffix" ("fuel_mass_kg"), NaN if none */
double ddh_channel_sum(const ddh_model *m, const double *y, const char *suffix) {
  double s = NAN;
  size_t n = strlen(suffix);
  for (int i = 0; i < ddh_output_count(m); i++) {
    const char *nm = ddh_output_name(m, i);
    size_t l = strlen(nm);
    if (l > n && nm[l - n - 1] == '.' && strcmp(nm + l - n, suffix) == 0) {
      s = (isnan(s) ? 0.0 : s) + y[i];
    }
  }
  return s;
}

/* the zone of the first component with a port on node k, -1 if none */
static int node_zone(const ddh_model *m, int k) {
  for (int c = 0; c < m->ncomps; c++) {
    for (int j = 0; j < m->comp[c].type->npar; j++) {
      const ddh_param *p = &m->comp[c].type->par[j];
      if ((p->kind == P_NODE || p->kind == P_SHAFT) && ddh_comp_ref(&m->comp[c], p) == k) {
        return m->zone[c];
      }
    }
  }
  return -1;
}

void ddh_machine_audit_free(ddh_machine_audit *a) {
  if (a) {
    free(a->zone);
    a->zone = NULL;
    a->nzones = 0;
  }
}

ddh_status ddh_machine_audit_simulate(const ddh_model *m, const ddh_run_opts *opts,
                                      ddh_machine_audit *a, ddh_error *err) {
  memset(a, 0, sizeof *a);
  const int nz = m->nzones;
  a->nzones = nz;
  a->zone = calloc((size_t)nz + 1, sizeof *a->zone);
  double *in0 = malloc(((size_t)nz + 1) * 4 * sizeof *in0);
  double *y = malloc(((size_t)ddh_output_count(m) + 1) * sizeof *y);
  ddh_data *d = NULL;
  ddh_status st = a->zone && in0 && y ? ddh_data_create(m, &d, err)
                                      : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  st = st ? st : ddh_reset(m, d, opts, err);
  double *out0 = in0 + nz, *in1 = out0 + nz, *out1 = in1 + nz;
  for (int z = 0; z < nz; z++) {
    a->zone[z].cylinder = -1;
  }
  for (int i = 0; i < m->ncomps; i++) {
    int z = m->zone[i];
    if (z >= 0 && a->zone[z].cylinder < 0 &&
        (m->comp[i].type->roles & (DDH_ROLE_CYLINDER | DDH_ROLE_ROTARY))) {
      a->zone[z].cylinder = i;
    }
  }
  if (!st && ddh_outputs(m, d, y) == DDH_OK) {
    a->soc0 = ddh_channel_sum(m, y, "soc_1");
  }
  const double every = opts && opts->every > 0 ? opts->every : m->scen.output_interval;
  const double tend = opts && opts->t_end > 0 ? opts->t_end : m->scen.duration;
  a->interval = every;
  if (!st) {
    zone_dc(m, d, in0, out0);
  }
  for (long k = 1; !st; k++) {
    double t1 = (double)k * every;
    t1 = t1 > tend ? tend : t1;
    st = ddh_advance(m, d, t1, err);
    if (st) {
      break;
    }
    zone_dc(m, d, in1, out1);
    double drawn = 0.0, returned = 0.0;
    for (int z = 0; z < nz; z++) { /* each zone's net over the interval */
      double din = in1[z] - in0[z], dout = out1[z] - out0[z], net = din - dout;
      drawn += net > 0.0 ? net : 0.0;
      returned += net < 0.0 ? -net : 0.0;
      a->retaken += din < dout ? din : dout; /* what it returned and drew again itself */
    }
    a->reused += drawn < returned ? drawn : returned;
    memcpy(in0, in1, (size_t)nz * sizeof *in0);
    memcpy(out0, out1, (size_t)nz * sizeof *out0);
    if (t1 >= tend) {
      break;
    }
  }
  if (!st) {
    ddh_energy e;
    st = ddh_energy_get(m, d, &e);
    a->duration = ddh_time(d);
    a->fuel = e.fuel;
    a->residual = e.residual;
    a->supplied = e.electrical_in + e.fuel;
  }
  if (!st && ddh_outputs(m, d, y) == DDH_OK) {
    a->soc1 = ddh_channel_sum(m, y, "soc_1");
    a->fuel_mass = ddh_channel_sum(m, y, "fuel_mass_kg");
    a->fuel_volume = ddh_channel_sum(m, y, "fuel_volume_m3");
  }
  for (int i = 0; !st && i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    int z = m->zone[i];
    double *loss = z >= 0 ? a->zone[z].loss : a->bus_loss;
    double ds = ddh_comp_stored_change(m, d, i);
    const bool mech = z < 0 && (c->type->roles & DDH_ROLE_MECHANISM);
    *(z >= 0 ? &a->zone[z].stored : mech ? &a->mech_stored : &a->bus_stored) += ds;
    for (int j = 0; j < c->type->nq; j++) {
      const ddh_equant *q = &c->type->q[j];
      double v = ddh_energy_item_value(m, d, c->q + j);
      int kind = m->qkind[c->q + j], g = ddh_equant_group(q);
      if (kind == EQ_LOSS && g >= 0) {
        loss[g] += v;
      } else if (kind == EQ_STORE) { /* a quadrature store of a component (none yet) */
        *(z >= 0 ? &a->zone[z].stored : &a->bus_stored) += v;
      }
      if (mech && kind == EQ_BOUNDARY) {
        a->mech_boundary += v;
      }
      if (z >= 0 && q->role == DDH_QR_DC_IN) {
        a->zone[z].dc_in += v;
      } else if (z >= 0 && q->role == DDH_QR_DC_OUT) {
        a->zone[z].dc_out += v;
      } else if (z < 0 && kind == EQ_SUPPLY && q->role != DDH_QR_FUEL) {
        a->electrical += v;
      } else if (z < 0 && kind == EQ_RETURN) {
        a->taken_back += v;
      }
    }
  }
  /* the nodes' stores: a bus's capacitor belongs to the bus, a line's oil to its zone */
  for (int i = 0; !st && i < m->nnodes; i++) {
    const ddh_node *n = &m->node[i];
    if (n->q >= 0 && m->qkind[n->q] == EQ_STORE) {
      int z = n->domain == DDH_DOMAIN_DC ? -1 : node_zone(m, i);
      *(z >= 0 ? &a->zone[z].stored : &a->bus_stored) += ddh_energy_item_value(m, d, n->q);
    }
  }
  for (int z = 0; z < nz; z++) {
    a->regenerated += a->zone[z].dc_out;
  }
  free(in0);
  free(y);
  ddh_data_free(d);
  if (st) {
    ddh_machine_audit_free(a);
  }
  return st;
}
