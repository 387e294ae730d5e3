/* relief_valve.c - direct-acting pressure-relief valve from a to b: opens when
 * p_a - p_b exceeds the set pressure, fully open after the override range; the flow law
 * is the check valve's (check_valve.c). */
#include "internal.h"

void ddh_valve_eval(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                    double *dx, ddh_work *w);
ddh_status ddh_valve_setup(ddh_model *m, ddh_comp *c, ddh_error *err);

#define S ddh_valve
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ, "protected (inlet) side"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ, "outlet side"},
    PR(crack, "set_pressure", "Pa", "MPa", NAN, 0, 1e9, PF_REQ | PF_LOX,
       "pressure difference a - b at which it opens"),
    PR(range, "override", "Pa", "MPa", 0.5e6, 0, 1e8, PF_LOX,
       "pressure rise from opening to fully open"),
    PR(area, "area", "m2", "mm2", NAN, 0, 1, PF_REQ | PF_LOX, "fully open flow area"),
    PR(cd, "discharge_coefficient", "", "", 0.7, 0, 1, PF_LOX, "discharge coefficient"),
    PR(leak, "leakage_fraction", "", "", 1e-6, 0, 1, 0, "closed area, fraction of area"),
    PR(p_trans, "transition_pressure", "Pa", "kPa", 1e3, 0, 1e7, PF_LOX,
       "laminar-turbulent transition pressure difference"),
};
#undef PR

static const ddh_equant quants[] = {
    {"relief", EQ_LOSS, "relief loss dp Q", DDH_LG(DDH_LOSS_RELIEF)}};
static const ddh_chan chans[] = {{"flow", "m3_s", "flow a -> b"},
                                 {"opening", "1", "opening 0..1"}};

const ddh_ctype ddh_type_relief_valve = {
    .name = "relief_valve",
    .summary = "pressure-relief valve a -> b with set pressure and override",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 2, .y = chans,
    .nscratch = 2,
    .setup = ddh_valve_setup, .eval = ddh_valve_eval, .out = ddh_out_scratch,
};
