/* holding_valve.c - load-holding valve at the cylinder port: a solenoid poppet, open
 * when energized, closed by its spring (so it holds the load when the drive loses power).
 *   tau ds/dt = u - s,     u: command 0 (closed) .. 1 (open), default default_command
 *   A(s) = A (leak + (1 - leak) smoothstep(s)),  Q = Cd A(s) sqrt(2/rho) dp/(dp^2+p_t^2)^(1/4)
 * The drive's control program commands it (closed in its safe state); ddh_set_input
 * "NAME.command" sets it from outside. The same poppet across the cap-side pump, normally
 * closed (default_command 0), is the drive's balance valve (docs/controller.md). */
#include "internal.h"

#define S ddh_holding_valve
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ, "pump side"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ, "cylinder side"},
    PR(diameter, "diameter", "m", "mm", NAN, 0, 1, PF_REQ | PF_LOX,
       "diameter of the fully open flow area"),
    PR(cd, "discharge_coefficient", "", "", 0.7, 0, 1, PF_LOX, "discharge coefficient"),
    PR(p_trans, "transition_pressure", "Pa", "kPa", 1e3, 0, 1e7, PF_LOX,
       "laminar-turbulent transition pressure difference"),
    PR(response_time, "response_time", "s", "ms", 0.02, 0, 10, PF_LOX,
       "time constant of the poppet's opening and closing"),
    PR(leak, "closed_leakage", "", "", 1e-6, 0, 1, PF_HIX,
       "flow area when closed, as a fraction of the open area (a poppet seat: tiny)"),
    PR(cmd0, "default_command", "", "", 1.0, 0, 1, 0,
       "command while no controller or input commands it: 1 open, 0 closed"),
};
#undef PR

static const char *const xname[] = {"opening"};
static const double xnom[] = {1.0};
static const ddh_equant quants[] = {
    {"throttling", EQ_LOSS, "throttling loss dp Q", DDH_LG(DDH_LOSS_THROTTLING)}};
static const ddh_chan chans[] = {{"flow", "m3_s", "flow a -> b"}, {"opening", "1", "poppet opening 0..1"}};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *v = &c->u.hvalve;
  if (v->a == v->b) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: ports a and b name the same node", m->path,
                    c->line, c->name);
  }
  v->area = 0.25 * DDH_PI * v->diameter * v->diameter;
  return DDH_OK;
}

static void init(const ddh_model *m, const ddh_comp *c, double *x) {
  (void)m;
  x[c->x] = c->u.hvalve.cmd0;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)t;
  const S *v = &c->u.hvalve;
  double u = w->in_cmd[c - m->comp];
  u = isnan(u) ? v->cmd0 : (u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u));
  double s = x[c->x];
  dx[c->x] = (u - s) / v->response_time;
  double open = v->leak + (1.0 - v->leak) * ddh_smoothstep(s);
  double dp = w->p[v->a] - w->p[v->b];
  double q = ddh_orifice_law(v->cd * v->area * open, dp, 0.5 * (w->rho[v->a] + w->rho[v->b]),
                             v->p_trans);
  ddh_twoport_book(c, w, v->a, v->b, q);
  w->sc[c->s + 1] = s;
}

static const ddh_input inputs[] = {
    {"command", NULL, "1", "coil command 0..1 (until set: default_command, or its drive's)", 0}};

static ddh_status input(const ddh_model *m, const ddh_comp *c, int k, double value,
                        const double *x, double *xq, ddh_work *w) {
  (void)k;
  (void)x;
  (void)xq;
  w->in_cmd[c - m->comp] = value;
  return DDH_OK;
}

/* open at rest, it joins its two nodes: the side not given takes the other's pressure */
static ddh_status equilibrium(ddh_model *m, const ddh_comp *c, int pass, ddh_error *err) {
  (void)err;
  const S *v = &c->u.hvalve;
  if (pass != 1 || v->cmd0 < 0.5) {
    return DDH_OK;
  }
  ddh_node *a = &m->node[v->a], *b = &m->node[v->b];
  if (isnan(a->p0) && !isnan(b->p0)) {
    a->p0 = b->p0;
  } else if (isnan(b->p0) && !isnan(a->p0)) {
    b->p0 = a->p0;
  }
  return DDH_OK;
}

const ddh_ctype ddh_type_holding_valve = {
    .name = "holding_valve",
    .summary = "load-holding valve: solenoid poppet, closed when de-energized",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nx = 1, .xname = xname, .xnom = xnom,
    .nq = 1, .q = quants,
    .ny = 2, .y = chans,
    .nscratch = 2,
    .setup = setup, .init = init, .eval = eval, .out = ddh_out_scratch,
    .nin = 1, .in = inputs, .input = input,
    .equilibrium = equilibrium,
};
