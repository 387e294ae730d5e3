/* zones.c - the zones of a machine: the parts of its netlist that hang together through
 * hydraulic nodes, shafts, loads and component references (a drive with its motor and
 * cylinder), read off the components' parameter tables like the Jacobian's pattern. DC
 * nodes join no zones: one bus feeds them all; nor do thermal nodes (one ambient may take
 * every zone's heat); nor does a mechanism (an excavator's front), which several
 * actuators move together: each keeps its own unit's zone, and the mechanism is on none.
 * A part without an actuator (a cylinder, or a rotary one: a swing) is no zone: a genset
 * feeds the bus. A component on DC nodes alone (a source, a battery) belongs to no zone
 * (-1). Zones are numbered in the order of their first component. Analyses of one actuator
 * (energy, leakage, size) take its zone. */
#include "internal.h"

#include <stdlib.h>

static int find(int *parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

static void join(int *parent, int a, int b) {
  a = find(parent, a);
  b = find(parent, b);
  if (a != b) {
    parent[a > b ? a : b] = a < b ? a : b;
  }
}

ddh_status ddh_model_zones(ddh_model *m, ddh_error *err) {
  const int nc = m->ncomps, nn = m->nnodes;
  /* the union-find runs over components [0, nc) and nodes [nc, nc + nn) */
  int *parent = malloc(((size_t)nc + (size_t)nn + 1) * sizeof *parent);
  int *linked = calloc((size_t)nc + 1, sizeof *linked);
  int *root_zone = malloc(((size_t)nc + (size_t)nn + 1) * sizeof *root_zone);
  m->zone = malloc(((size_t)nc + 1) * sizeof *m->zone);
  if (!parent || !linked || !root_zone || !m->zone) {
    free(parent);
    free(linked);
    free(root_zone);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int i = 0; i < nc + nn; i++) {
    parent[i] = i;
    root_zone[i] = -1;
  }
  for (int ci = 0; ci < nc; ci++) {
    const ddh_comp *c = &m->comp[ci];
    for (int q = 0; q < c->type->npar; q++) {
      const ddh_param *p = &c->type->par[q];
      int idx = ddh_comp_ref(c, p);
      if (idx < 0) {
        continue;
      }
      if (p->kind == P_NODE || p->kind == P_SHAFT) {
        if (idx < nn && m->node[idx].domain != DDH_DOMAIN_DC &&
            m->node[idx].domain != DDH_DOMAIN_THERMAL) {
          join(parent, ci, nc + idx);
          linked[ci] = 1;
        }
      } else if (idx < nc && idx != ci && !(m->comp[idx].type->roles & DDH_ROLE_MECHANISM) &&
                 !(c->type->roles & DDH_ROLE_MECHANISM)) {
        join(parent, ci, idx);
        linked[ci] = linked[idx] = 1;
      }
    }
  }
  /* a zone is an actuator's: a part with no cylinder (a genset: an engine and its
   * generator on their shaft) feeds the bus like a source, on no zone */
  int *actuated = calloc((size_t)nc + (size_t)nn + 1, sizeof *actuated);
  if (!actuated) {
    free(parent);
    free(linked);
    free(root_zone);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  for (int ci = 0; ci < nc; ci++) {
    if (linked[ci] && (m->comp[ci].type->roles & (DDH_ROLE_CYLINDER | DDH_ROLE_ROTARY))) {
      actuated[find(parent, ci)] = 1;
    }
  }
  m->nzones = 0;
  for (int ci = 0; ci < nc; ci++) {
    if (!linked[ci] || !actuated[find(parent, ci)]) {
      m->zone[ci] = -1;
      continue;
    }
    int r = find(parent, ci);
    if (root_zone[r] < 0) {
      root_zone[r] = m->nzones++;
    }
    m->zone[ci] = root_zone[r];
  }
  free(parent);
  free(linked);
  free(root_zone);
  free(actuated);
  return DDH_OK;
}

int ddh_zone_count(const ddh_model *m) { return m ? m->nzones : 0; }

int ddh_component_zone(const ddh_model *m, int comp) {
  return m && comp >= 0 && comp < m->ncomps ? m->zone[comp] : -1;
}

ddh_status ddh_model_cylinder(const ddh_model *m, const char *name, int *index, ddh_error *err) {
  if (!m || !index) {
    return ddh_fail(err, DDH_ERR_ARG, "ddh_model_cylinder: model and index are required");
  }
  return ddh_find_cylinder(m, name, "cylinder", index, err);
}

bool ddh_comp_in_zone(const ddh_model *m, int comp, int zone) {
  return zone < 0 || m->zone[comp] == zone || (m->nzones == 1 && m->zone[comp] < 0);
}

ddh_status ddh_find_cylinder(const ddh_model *m, const char *name, const char *what, int *ci,
                             ddh_error *err) {
  *ci = -1;
  if (name) {
    int i = ddh_model_component_index(m, name);
    if (i < 0 || !(m->comp[i].type->roles & DDH_ROLE_CYLINDER)) {
      return ddh_fail(err, DDH_ERR_KEY, "%s: %s: \"%s\" is not a cylinder of the model", m->path,
                      what, name);
    }
    *ci = i;
    return DDH_OK;
  }
  int n = 0;
  for (int i = 0; i < m->ncomps; i++) {
    if (m->comp[i].type->roles & DDH_ROLE_CYLINDER) {
      *ci = n++ ? *ci : i;
    }
  }
  if (n == 0) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: %s needs a cylinder", m->path, what);
  }
  if (n > 1) {
    *ci = -1;
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: %s: the model has %d cylinders; name one (--cylinder NAME)", m->path,
                    what, n);
  }
  return DDH_OK;
}
