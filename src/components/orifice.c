/* orifice.c - fixed sharp-edged orifice between a and b:
 *   Q = Cd A s(t) sqrt(2/rho) dp / (dp^2 + p_t^2)^(1/4),  A = pi d^2 / 4.
 * s = 1, unless opens_at is given (a hose rupture injected as a fault): then s = 0 before
 * it and s = smoothstep((t - opens_at)/opening_time) after. */
#include "internal.h"

#define S ddh_orifice
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"a", P_NODE, offsetof(S, a), "", "", NAN, 0, 0, PF_REQ, "port a"},
    {"b", P_NODE, offsetof(S, b), "", "", NAN, 0, 0, PF_REQ, "port b"},
    PR(diameter, "diameter", "m", "mm", NAN, 0, 1, PF_REQ | PF_LOX, "orifice diameter"),
    PR(cd, "discharge_coefficient", "", "", 0.7, 0, 1, PF_LOX, "discharge coefficient"),
    PR(p_trans, "transition_pressure", "Pa", "kPa", 1e3, 0, 1e7, PF_LOX,
       "laminar-turbulent transition pressure difference"),
    PR(opens_at, "opens_at", "s", "s", NAN, 0, 1e7, PF_OPT,
       "closed until this time, then opens (a hose rupture fault); default: always open"),
    PR(opening_time, "opening_time", "s", "ms", 0.01, 0, 10, PF_LOX,
       "time it takes to open fully after opens_at"),
};
#undef PR

static const ddh_equant quants[] = {
    {"throttling", EQ_LOSS, "throttling loss dp Q", DDH_LG(DDH_LOSS_THROTTLING)}};
static const ddh_chan chans[] = {{"flow", "m3_s", "flow a -> b"}};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  S *o = &c->u.orifice;
  if (o->a == o->b) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s:%d: %s: ports a and b name the same node", m->path,
                    c->line, c->name);
  }
  o->area = 0.25 * DDH_PI * o->diameter * o->diameter;
  return DDH_OK;
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)x;
  (void)dx;
  const S *o = &c->u.orifice;
  double dp = w->p[o->a] - w->p[o->b];
  double open = isnan(o->opens_at) ? 1.0 : ddh_smoothstep((t - o->opens_at) / o->opening_time);
  double q = ddh_orifice_law(o->cd * o->area * open, dp, 0.5 * (w->rho[o->a] + w->rho[o->b]), o->p_trans);
  ddh_twoport_book(c, w, o->a, o->b, q);
}


static int breaks(const ddh_model *m, const ddh_comp *c, double *t) {
  (void)m;
  t[0] = c->u.orifice.opens_at;
  t[1] = t[0] + c->u.orifice.opening_time;
  return 2;
}

const ddh_ctype ddh_type_orifice = {
    .name = "orifice",
    .summary = "fixed orifice (turbulent, laminar near zero flow)",
    .par = params, .npar = (int)(sizeof params / sizeof params[0]),
    .nq = 1, .q = quants,
    .ny = 1, .y = chans,
    .nscratch = 1,
    .setup = setup, .eval = eval, .out = ddh_out_scratch,
    .breaks = breaks,
};
