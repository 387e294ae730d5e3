/* ambient.c - an ideal temperature source: holds its thermal node at a fixed temperature
 * (the air around the machine, a coolant circuit), so the node has no state. The heat it
 * absorbs is its node's ledger item NODE.heat (docs/components/ambient.md). */
#include "internal.h"

#define S ddh_ambient
static const ddh_param params[] = {
    {"port", P_NODE, offsetof(S, port), "", "", NAN, 0, 0, PF_REQ | PF_THERM,
     "the thermal node it holds"},
    {"temperature", P_REAL, offsetof(S, temperature), "K", "degC", 293.15, 0, 2000, PF_LOX,
     "the temperature it holds"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  ddh_node *n = &m->node[c->u.ambient.port];
  if (n->fixed) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: node \"%s\" already has an ambient",
                    c->file, c->line, c->name, n->name);
  }
  n->fixed = 1;
  n->p_fixed = c->u.ambient.temperature;
  return DDH_OK;
}

const ddh_ctype ddh_type_ambient = {
    .name = "ambient",
    .summary = "ideal temperature source: holds its thermal node at a fixed temperature",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .setup = setup,
};
