/* node.c - the nodes of the netlist. A hydraulic node (the default) is a lumped volume
 * whose pressure is a state; a DC node (domain: dc) is an electrical bus whose voltage is a
 * state, with C dV/dt = sum(i_in) on its capacitance; a rotational node (domain:
 * rotational) is a shaft whose speed is a state, with J dw/dt = sum(T_applied) on the
 * inertia of everything that turns with it; a thermal node (domain: thermal) is a heat
 * capacity whose temperature is a state, with C dT/dt = sum(Q_in), the heat of the losses
 * of the components that name it (heat:) and of the conductances on it
 * (docs/components/node.md).
 * Hydraulic node:
 * Mass balance (mass-flow form, as in Simscape's isothermal-liquid library):
 *   d/dt [rho(p) V(p, x)] = sum(mdot_in)
 *   dp/dt = (sum(mdot_in) - rho dV_ch/dt) / (V d(rho)/dp + rho C_acc + rho V/K_wall)
 * V = line volume + chamber volumes + accumulator oil; C_acc from the accumulators.
 * A node held by a tank has no state. The parameter table is here; the equation is
 * assembled in src/sim/rhs.c. */
#include "internal.h"

#define S ddh_node
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
const ddh_param ddh_node_params[] = {
    {"domain", P_CHOICE, offsetof(S, domain), "", "hydraulic|dc|rotational|thermal", 0, 0, 0, 0,
     "hydraulic: a pressure node (oil volume); dc: an electrical DC bus (voltage); "
     "rotational: a shaft (speed); thermal: a heat capacity (temperature)"},
    PR(volume, "volume", "m3", "L", NAN, 0, 10, PF_OPT | PF_LOX,
       "volume of the lines and fittings (required unless a tank holds the node)"),
    PR(p0, "initial_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "absolute pressure at t = 0 (cylinder chambers: from static equilibrium if omitted)"),
    PR(wall_modulus, "wall_bulk_modulus", "Pa", "MPa", NAN, 1e5, 1e12, PF_OPT,
       "effective bulk modulus of hose walls (default: rigid)"),
    {"thermal", P_NODE, offsetof(S, thermal), "", "", 0, 0, 0, PF_OPT | PF_THERM,
     "the thermal node whose temperature the oil here has: its viscosity follows it (default: "
     "the fluid's temperature)"},
    PR(capacitance, "capacitance", "F", "mF", NAN, 0, 100, PF_OPT | PF_LOX,
       "DC node: the bus capacitance (DC-link capacitors)"),
    PR(v0, "initial_voltage", "V", "V", NAN, 0, 1e5, PF_OPT, "DC node: voltage at t = 0"),
    PR(inertia, "inertia", "kg.m2", "kg.m2", NAN, 0, 100, PF_OPT,
       "rotational node: the shaft's own inertia (motors, pumps and gearboxes on it add theirs)"),
    PR(w0, "initial_speed", "rad/s", "rpm", NAN, -1e4, 1e4, PF_OPT | PF_ANGLE,
       "rotational node: speed at t = 0 (default 0)"),
    PR(heat_capacity, "heat_capacity", "J/K", "kJ/K", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "thermal node: heat capacity (mass times specific heat)"),
    PR(t0, "initial_temperature", "K", "degC", NAN, 0, 2000, PF_OPT | PF_LOX,
       "thermal node: temperature at t = 0 (default 20 degC)"),
};
const int ddh_node_nparams = (int)(sizeof ddh_node_params / sizeof ddh_node_params[0]);
const signed char ddh_node_param_domain[] = {
    -1, DDH_DOMAIN_HYDRAULIC, DDH_DOMAIN_HYDRAULIC, DDH_DOMAIN_HYDRAULIC, DDH_DOMAIN_HYDRAULIC,
    DDH_DOMAIN_DC,
    DDH_DOMAIN_DC, DDH_DOMAIN_ROTATIONAL, DDH_DOMAIN_ROTATIONAL, DDH_DOMAIN_THERMAL,
    DDH_DOMAIN_THERMAL};
_Static_assert(sizeof ddh_node_param_domain == sizeof ddh_node_params / sizeof ddh_node_params[0],
               "a domain for every node key");

ddh_status ddh_two_nodes(const ddh_model *m, const ddh_comp *c, int a, int b, const char *ports,
                         ddh_error *err) {
  if (a != b) {
    return DDH_OK;
  }
  return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: %s are the same node \"%s\"", m->path,
                  c->line, c->name, ports, m->node[a].name);
}

const ddh_domain ddh_domains[DDH_NDOMAINS] = {
    {"hydraulic",
     {"p", "oil_mass"},
     {"Pa", "kg"},
     {"absolute pressure", "oil mass in the node with its chambers and accumulators"},
     "compression",
     "p",
     "Pa",
     "volume and initial_pressure"},
    {"dc",
     {"voltage", "current"},
     {"V", "A"},
     {"bus voltage", "net current charging the bus"},
     "capacitor",
     "v",
     "V",
     "capacitance and initial_voltage"},
    {"rotational",
     {"speed", "torque"},
     {"rad_s", "Nm"},
     {"shaft speed",
      "net torque accelerating the shaft and what turns with it (a driven shaft: the torque "
      "its driver delivers to it)"},
     "kinetic",
     "w",
     "rad_s",
     "inertia and initial_speed"},
    {"thermal",
     {"temperature", "heat_flow"},
     {"K", "W"},
     {"temperature", "net heat flow into the node (an ambient's: what it absorbs)"},
     "heat",
     "T",
     "K",
     "heat_capacity and initial_temperature"},
};
#undef PR
