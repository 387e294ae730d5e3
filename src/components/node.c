/* node.c - the hydraulic node: a lumped volume whose pressure is a state.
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
    PR(volume, "volume", "m3", "L", NAN, 0, 10, PF_OPT | PF_LOX,
       "volume of the lines and fittings (required unless a tank holds the node)"),
    PR(p0, "initial_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "absolute pressure at t = 0 (cylinder chambers: from static equilibrium if omitted)"),
    PR(wall_modulus, "wall_bulk_modulus", "Pa", "MPa", NAN, 1e5, 1e12, PF_OPT,
       "effective bulk modulus of hose walls (default: rigid)"),
};
const int ddh_node_nparams = (int)(sizeof ddh_node_params / sizeof ddh_node_params[0]);
#undef PR
