/* check_valve.c - poppet check valve from a (inlet) to b (outlet).
 *   dp = p_a - p_b,  opening s = smoothstep((dp - p_crack) / range),
 *   A = A_max (leak + (1 - leak) s),  Q = orifice_law(Cd A, dp)  (laminar near dp = 0)
 * The relief valve (relief_valve.c) is the same law with a set pressure. */
#include "internal.h"

#define S ddh_valve
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ, "inlet"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ, "outlet"},
    PR(crack, "cracking_pressure", "Pa", "MPa", 0.02e6, 0, 1e8, 0,
       "pressure difference at which it starts to open"),
    PR(range, "opening_range", "Pa", "MPa", 0.05e6, 0, 1e8, PF_LOX,
       "pressure rise from cracking to fully open"),
    PR(area, "area", "m2", "mm2", NAN, 0, 1, PF_REQ | PF_LOX, "fully open flow area"),
    PR(cd, "discharge_coefficient", "", "", 0.7, 0, 1, PF_LOX, "discharge coefficient"),
    PR(leak, "leakage_fraction", "", "", 1e-6, 0, 1, 0, "closed area, fraction of area"),
    PR(p_trans, "transition_pressure", "Pa", "kPa", 1e3, 0, 1e7, PF_LOX,
       "laminar-turbulent transition pressure difference"),
};
#undef PR

static const ddh_equant quants[] = {
    {"throttling", EQ_LOSS, "throttling loss dp Q", DDH_LG(DDH_LOSS_THROTTLING)}};
static const ddh_chan chans[] = {{"flow", "m3_s", "flow a -> b"},
                                 {"opening", "1", "opening 0..1"}};

void ddh_valve_eval(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                    double *dx, ddh_work *w);
ddh_status ddh_valve_setup(ddh_model *m, ddh_comp *c, ddh_error *err);

void ddh_valve_eval(const ddh_model *m, const ddh_comp *c, double t, const double *x,
                    double *dx, ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *v = &c->u.valve;
  double dp = w->p[v->a] - w->p[v->b];
  double s = ddh_smoothstep((dp - v->crack) / v->range);
  double area = v->area * (v->leak + (1.0 - v->leak) * s);
  double q = ddh_orifice_law(v->cd * area, dp, 0.5 * (w->rho[v->a] + w->rho[v->b]), v->p_trans);
  ddh_twoport_book(c, w, v->a, v->b, q);
  w->sc[c->s + 1] = s;
}


ddh_status ddh_valve_setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  if (c->u.valve.a == c->u.valve.b) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: ports a and b name the same node", m->path,
                    c->line, c->name);
  }
  return DDH_OK;
}

const ddh_ctype ddh_type_check_valve = {
    .name = "check_valve",
    .summary = "check valve a -> b with cracking pressure and smooth opening",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 2, .y = chans,
    .nscratch = 2,
    .setup = ddh_valve_setup, .eval = ddh_valve_eval, .out = ddh_out_scratch,
};
