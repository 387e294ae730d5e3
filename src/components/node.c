/* node.c - the nodes of the netlist. A hydraulic node (the default) is a lumped volume
 * whose pressure is a state; a DC node (domain: dc) is an electrical bus whose voltage is a
 * state, with C dV/dt = sum(i_in) on its capacitance (docs/components/node.md).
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
    {"domain", P_CHOICE, offsetof(S, domain), "", "hydraulic|dc", 0, 0, 0, 0,
     "hydraulic: a pressure node (oil volume); dc: an electrical DC bus (voltage)"},
    PR(volume, "volume", "m3", "L", NAN, 0, 10, PF_OPT | PF_LOX,
       "volume of the lines and fittings (required unless a tank holds the node)"),
    PR(p0, "initial_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "absolute pressure at t = 0 (cylinder chambers: from static equilibrium if omitted)"),
    PR(wall_modulus, "wall_bulk_modulus", "Pa", "MPa", NAN, 1e5, 1e12, PF_OPT,
       "effective bulk modulus of hose walls (default: rigid)"),
    PR(capacitance, "capacitance", "F", "mF", NAN, 0, 100, PF_OPT | PF_LOX,
       "DC node: the bus capacitance (DC-link capacitors)"),
    PR(v0, "initial_voltage", "V", "V", NAN, 0, 1e5, PF_OPT, "DC node: voltage at t = 0"),
};
const int ddh_node_nparams = (int)(sizeof ddh_node_params / sizeof ddh_node_params[0]);
#undef PR
