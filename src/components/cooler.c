/* cooler.c - an air-oil cooler between the oil's thermal node and the air's, rated as
 * coolers' datasheets rate them, by their specific cooling power P/ETD (heat per kelvin of
 * entry temperature difference), with its fan switched by a thermostat:
 *   Q = k (T_oil - T_air)  from the oil to the air,  k = ua_fan with the fan on, else ua_still
 * The thermostat samples the oil's temperature every sample_time: on above fan_on, off
 * below fan_on - band, held in between (docs/components/cooler.md). */
#include "internal.h"

#define S ddh_cooler
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
static const ddh_param params[] = {
    {"oil", P_NODE, offsetof(S, oil), "", "", NAN, 0, 0, PF_REQ | PF_THERM,
     "the thermal node of the oil it cools"},
    {"air", P_NODE, offsetof(S, air), "", "", NAN, 0, 0, PF_REQ | PF_THERM,
     "the thermal node of the air it blows through (an ambient)"},
    PR(ua_fan, "cooling_power", "W/K", "W/K", NAN, 0, 1e7, PF_REQ | PF_LOX,
       "specific cooling power P/ETD with the fan on (the datasheet's, at its oil flow)"),
    PR(ua_still, "still_cooling_power", "W/K", "W/K", 0, 0, 1e7, 0,
       "specific cooling power with the fan off (natural convection through the core)"),
    PR(t_on, "fan_on", "K", "degC", NAN, 150, 600, PF_OPT,
       "the thermostat switches the fan on above this oil temperature (default: always on)"),
    PR(band, "fan_band", "K", "K", 5, 0, 100, PF_LOX,
       "the thermostat's hysteresis: off again below fan_on - fan_band"),
    PR(ts, "sample_time", "s", "s", 1, 1e-3, 3600, PF_LOX, "the thermostat's sample time"),
};
#undef PR
static const ddh_chan chans[] = {
    {"heat_flow", "W", "heat from the oil to the air"},
    {"fan", "1", "the fan: 1 on, 0 off"},
};

static ddh_status setup(ddh_model *m, ddh_comp *c, ddh_error *err) {
  return ddh_two_nodes(m, c, c->u.cooler.oil, c->u.cooler.air, "oil and air", err);
}

static void eval(const ddh_model *m, const ddh_comp *c, double t, const double *x, double *dx,
                 ddh_work *w) {
  (void)m;
  (void)t;
  (void)x;
  (void)dx;
  const S *k = &c->u.cooler;
  bool fan = isnan(k->t_on) || w->ds[c->ds] != 0.0;
  double q = (fan ? k->ua_fan : k->ua_still) * (w->p[k->oil] - w->p[k->air]);
  w->heat[k->oil] -= q;
  w->heat[k->air] += q;
  w->sc[c->s] = q;
  w->sc[c->s + 1] = fan ? 1.0 : 0.0;
}

/* without a thermostat the fan always runs, and nothing samples */
static double period(const ddh_comp *c) {
  return isnan(c->u.cooler.t_on) ? 0.0 : c->u.cooler.ts;
}

/* the fan starts off (the first sample, at t = 0, decides) */
static void sample_reset(const ddh_model *m, const ddh_comp *c, double *ds) {
  (void)m;
  (void)c;
  ds[0] = 0.0;
}

static void sample(const ddh_model *m, const ddh_comp *c, double t, const double *x, ddh_work *w,
                   double *ds) {
  (void)t;
  (void)w;
  const S *k = &c->u.cooler;
  double T = ddh_node_p(m, k->oil, x);
  ds[0] = T > k->t_on ? 1.0 : (T < k->t_on - k->band ? 0.0 : ds[0]);
}

const ddh_ctype ddh_type_cooler = {
    .name = "cooler",
    .summary = "air-oil cooler, P/ETD with a thermostat-switched fan, between two thermal nodes",
    .par = params,
    .npar = (int)(sizeof params / sizeof params[0]),
    .ny = 2,
    .y = chans,
    .nscratch = 2,
    .setup = setup,
    .eval = eval,
    .out = ddh_out_scratch,
    .nds = 1,
    .period = period,
    .sample_reset = sample_reset,
    .sample = sample,
};
