/* ls_valve.c - one section of a load-sensing valve block: a proportional 4/3 directional
 * valve (closed centre) with an individual pressure compensator before its meter-in edge
 * and a shuttle from its loaded work port into the LS line.
 *   spool s: ds/dt = (u - s)/tau, u the command in -1..1 (an operator's, an input's)
 *   edge openings o+ = r((s - d)/(1 - d)), o- = r((-s - d)/(1 - d)), d the overlap
 *   s > 0: P -> A meter-in, B -> T meter-out;  s < 0: P -> B, A -> T
 *   meter-in:  Q = Cd A o sqrt(2 dp_m / rho),  dp_m = min(p_P - p_work, dp_c): the compensator
 *              throttles what the supply has above the load plus dp_c (without one, dp_m is
 *              the whole drop); a load above the supply closes its check (no back-flow)
 *   meter-out: Q = Cd A k_out o sqrt(2 (p_work - p_T) / rho), k_out per edge
 *   port reliefs (optional) into the tank, anti-cavitation checks from it
 *   shuttle:   the open side's work port feeds the LS line through a check (A_ls), so the
 *              line carries the highest load pressure of the open sections
 * The throttling on the metering edges is the `metering` loss, the compensator's the
 * `compensator` loss. See docs/components/ls_valve.md. */
#include "internal.h"

#define S ddh_ls_valve
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"p", P_NODE, offsetof(S, p), "", "", NAN, 0, 0, PF_REQ, "supply port (the pump's line)"},
    {"t", P_NODE, offsetof(S, t), "", "", NAN, 0, 0, PF_REQ, "tank port"},
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ,
     "work port A (fed for a positive command: the cylinder's cap side, as a rule)"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ, "work port B"},
    {"ls", P_NODE, offsetof(S, ls), "", "", NAN, 0, 0, PF_REQ, "the load-sensing line"},
    PR(area, "area", "m2", "mm2", NAN, 0, 1, PF_REQ | PF_LOX,
       "flow area of a fully open meter-in edge"),
    PR(out_a, "meter_out_a", "", "", 1.0, 0, 10, PF_LOX,
       "meter-out edge A -> T, its area over the meter-in edge's (a lowering boom's: small)"),
    PR(out_b, "meter_out_b", "", "", 1.0, 0, 10, PF_LOX,
       "meter-out edge B -> T, its area over the meter-in edge's"),
    PR(relief, "port_relief", "Pa", "MPa", NAN, 0, 1e9, PF_OPT | PF_LOX,
       "set pressure (gauge) of the work ports' relief valves into the tank (default: none)"),
    PR(relief_band, "port_relief_override", "Pa", "MPa", 1e6, 0, 1e8, PF_LOX,
       "their pressure rise to fully open (the meter-in edge's area)"),
    PR(anticav, "anticavitation", "", "", 1.0, 0, 10, 0,
       "the work ports' anti-cavitation checks from the tank, their area over the meter-in "
       "edge's (0: none)"),
    PR(cd, "discharge_coefficient", "", "", 0.7, 0, 1, PF_LOX, "discharge coefficient"),
    PR(compensator, "compensator", "Pa", "MPa", NAN, 0, 1e8, PF_OPT | PF_LOX,
       "the individual compensator's metering pressure drop (default: none)"),
    PR(overlap, "overlap", "", "%", 0.1, 0, 0.9, 0,
       "spool travel over which every edge stays closed, share of the full travel"),
    PR(tau, "response_time", "s", "ms", 0.03, 0, 10, PF_LOX, "time constant of the spool"),
    PR(ls_area, "shuttle_area", "m2", "mm2", 1e-6, 0, 1, PF_LOX,
       "flow area of the shuttle into the LS line"),
    PR(p_trans, "transition_pressure", "Pa", "kPa", 1e4, 0, 1e7, PF_LOX,
       "laminar-turbulent transition pressure difference"),
    PR(cmd0, "default_command", "", "", 0, -1, 1, 0,
       "command while no operator or input gives one (0: centred)"),
};
#undef PR

static const char *const xname[] = {"spool"};
static const double xnom[] = {1.0};
static const ddh_equant quants[] = {
    {"metering", EQ_LOSS, "throttling on the metering edges, the shuttle and the "
                          "anti-cavitation checks", DDH_LG(DDH_LOSS_VALVE)},
    {"compensator", EQ_LOSS, "throttling in the pressure compensator",
     DDH_LG(DDH_LOSS_COMPENSATOR)},
    {"port_relief", EQ_LOSS, "the port reliefs' throttling", DDH_LG(DDH_LOSS_RELIEF)},
};
static const ddh_chan chans[] = {
    {"spool", "1", "spool position -1..1"},
    {"flow_a", "m3_s", "flow out of port A (into the actuator)"},
    {"flow_b", "m3_s", "flow out of port B"},
    {"metering_dp", "Pa", "pressure drop across the open meter-in edge"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  const S *v = &c->u.lsv;
  const int n[5] = {v->p, v->t, v->a, v->b, v->ls};
  for (int i = 0; i < 5; i++) {
    for (int j = 0; j < i; j++) {
      if (n[i] == n[j]) {
        return ddh_fail(err, DDH_ERR_NETLIST,
                        "%s:%d: %s: p, t, a, b and ls must name five different nodes (\"%s\" "
                        "twice)",
                        c->file, c->line, c->name, m->node[n[i]].name);
      }
    }
  }
  return DDH_OK;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x] = c->u.lsv.cmd0;
}

/* an edge's opening at spool travel s beyond the overlap: 0 .. 1, smoothed near 0 */
static double opening(const S *v, double s) {
  double r = (s - v->overlap) / (1.0 - v->overlap);
  r = 0.5 * (r + sqrt(r * r + 1e-6));
  return r < 1.0 ? r : 1.0;
}

/* the smaller of a and b, smoothed over eps */
static double smin(double a, double b, double eps) { return 0.5 * (a + b - ddh_sabs(a - b, eps)); }

/* meter-in from the supply to work port k through the compensator; its flow, the metering
 * drop, and the two losses added into loss[2] */
static double meter_in(const S *v, ddh_work *w, int k, double open, double *dpm, double *loss) {
  double d = w->p[v->p] - w->p[k];
  double rho = 0.5 * (w->rho[v->p] + w->rho[k]);
  *dpm = isnan(v->compensator) ? d : smin(d, v->compensator, 1e3);
  /* the load-holding check: no flow back from a load above the supply */
  double chk = ddh_smoothstep(0.5 + *dpm / (2.0 * v->p_trans));
  double q = ddh_orifice_law(v->cd * v->area * open * chk, *dpm, rho, v->p_trans);
  ddh_flow(w, v->p, k, q);
  loss[0] += q * *dpm;
  loss[1] += q * (d - *dpm);
  return q;
}

/* meter-out from work port k to the tank, through an edge of `ratio` times the meter-in
 * area */
static double meter_out(const S *v, ddh_work *w, int k, double open, double ratio,
                        double *loss) {
  double dp = w->p[k] - w->p[v->t];
  double q = ddh_orifice_law(v->cd * v->area * ratio * open, dp,
                             0.5 * (w->rho[k] + w->rho[v->t]), v->p_trans);
  ddh_flow(w, k, v->t, q);
  loss[0] += q * dp;
  return q;
}

/* work port k's relief into the tank and its anti-cavitation check from it */
static void port_guards(const ddh_model *m, const S *v, ddh_work *w, int k, double *loss) {
  double dp = w->p[k] - w->p[v->t], rho = 0.5 * (w->rho[k] + w->rho[v->t]);
  if (!isnan(v->relief)) {
    double o = ddh_smoothstep((w->p[k] - m->env.ambient_pressure - v->relief) / v->relief_band);
    double q = ddh_orifice_law(v->cd * v->area * o, dp, rho, v->p_trans);
    ddh_flow(w, k, v->t, q);
    loss[2] += q * dp;
  }
  if (v->anticav > 0.0) { /* opens as the port falls below the tank */
    double o = ddh_smoothstep(-dp / v->p_trans);
    double q = ddh_orifice_law(v->cd * v->area * v->anticav * o, -dp, rho, v->p_trans);
    ddh_flow(w, v->t, k, q);
    loss[0] -= q * dp;
  }
}

/* the shuttle: work port k into the LS line while that side is open, one way */
static void shuttle(const S *v, ddh_work *w, int k, double open, double *loss) {
  double dp = w->p[k] - w->p[v->ls];
  double chk = ddh_smoothstep(0.5 + dp / (2.0 * v->p_trans));
  double q = ddh_orifice_law(v->cd * v->ls_area * ddh_smoothstep(4.0 * open) * chk, dp,
                             0.5 * (w->rho[k] + w->rho[v->ls]), v->p_trans);
  ddh_flow(w, k, v->ls, q);
  loss[0] += q * dp;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *v = &c->u.lsv;
  double u = w->in_cmd[c - m->comp];
  u = isnan(u) ? v->cmd0 : (u < -1.0 ? -1.0 : (u > 1.0 ? 1.0 : u));
  double s = x[c->x];
  dx[c->x] = (u - s) / v->tau;
  double op = opening(v, s), om = opening(v, -s);
  double loss[3] = {0.0, 0.0, 0.0}, dpa = 0.0, dpb = 0.0;
  double qa = meter_in(v, w, v->a, op, &dpa, loss) - meter_out(v, w, v->a, om, v->out_a, loss);
  double qb = meter_in(v, w, v->b, om, &dpb, loss) - meter_out(v, w, v->b, op, v->out_b, loss);
  shuttle(v, w, v->a, op, loss);
  shuttle(v, w, v->b, om, loss);
  port_guards(m, v, w, v->a, loss);
  port_guards(m, v, w, v->b, loss);
  w->qd[c->q] = loss[0];
  w->qd[c->q + 1] = loss[1];
  w->qd[c->q + 2] = loss[2];
  double *sc = w->sc + c->s;
  sc[0] = s;
  sc[1] = qa;
  sc[2] = qb;
  sc[3] = s >= 0.0 ? dpa : dpb;
}

static const ddh_input inputs[] = {
    {"command", NULL, "1",
     "spool command -1..1 (until set: default_command, or its operator's)", 0}};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)k;
  (void)x;
  (void)xq;
  if (!isnan(value) && !(value >= -1.0 && value <= 1.0)) {
    return DDH_ERR_RANGE;
  }
  w->in_cmd[c - m->comp] = value;
  return DDH_OK;
}

static bool input_range(const ddh_model *m, const ddh_comp *c, int k, double *start, double *lo,
                        double *hi) {
  (void)m;
  (void)k;
  *start = c->u.lsv.cmd0;
  *lo = -1.0;
  *hi = 1.0;
  return true;
}

const ddh_ctype ddh_type_ls_valve = {
    .name = "ls_valve",
    .summary = "load-sensing directional valve section with an individual pressure compensator",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 1, .xname = xname, .xnom = xnom,
    .nq = 3, .q = quants,
    .ny = 4, .y = chans,
    .nscratch = 4,
    .setup = setup, .init = init, .eval = eval, .out = ddh_out_scratch,
    .nin = 1, .in = inputs, .input = input, .input_range = input_range,
};
