/* fluid.c - the hydraulic fluid: a liquid with entrained air that moves with it.
 * Specific volume per unit liquid mass (air mass neglected):
 *   v(p) = (1/rho_l) [ exp(-(p - p_r)/K_l) + a (p_r/p)^(1/n) ],  a = alpha / (1 - alpha)
 *   rho = 1/v,  d(rho)/dp = -rho^2 dv/dp,  K_eff = rho / (d(rho)/dp)
 * The air term makes the effective bulk modulus fall steeply below ~1 MPa (it matters on
 * the low-pressure side of a DDH) and keeps the pressure positive when a volume expands.
 * With thermal_expansion or the bulk modulus's temperature coefficient, on nodes whose oil
 * has a thermal node's temperature T, the liquid's term is (1 + alpha (T - T_r))
 * exp(-(p - p_r)/K(T)), K(T) = K exp(-c (T - T_r)), and the nodes' equations take
 * -V d(rho)/dT dT/dt (rhs.c).
 * Viscosity: constant, or given at two temperatures (or as an ISO VG grade with its
 * viscosity index, ASTM D2270) and then by Walther's relation (ASTM D341),
 * log10 log10(nu + 0.7) = A - B log10 T with nu in cSt and T in K, at the
 * temperature of the thermal node a hydraulic node names (`thermal:`), else at the fluid's
 * `temperature`. */
#include "internal.h"

#include <math.h>

#define S ddh_fluid
#define PR(f, n, si, sh, d, lo, hi, fl, doc) {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
const ddh_param ddh_fluid_params[] = {
    PR(density, "density", "kg/m3", "kg/m3", 870, 500, 2000, 0,
       "liquid density at the reference pressure"),
    PR(bulk_modulus, "bulk_modulus", "Pa", "MPa", 1.5e9, 1e6, 1e11, 0,
       "isothermal bulk modulus of the air-free liquid"),
    PR(air_fraction, "air_fraction", "", "", 0.005, 0, 0.5, PF_HIX,
       "entrained air volume fraction at the reference pressure"),
    PR(air_index, "air_polytropic_index", "", "", 1.0, 1.0, 2.0, 0,
       "polytropic index of the entrained air"),
    PR(viscosity, "viscosity", "m2/s", "cSt", 46e-6, 1e-7, 1e-2, PF_POINTS,
       "kinematic viscosity at the fluid's temperature (ISO VG 46 at 40 degC by default), or "
       "two points [[T, nu], [T, nu]] for Walther's relation"),
    {"grade", P_CHOICE, offsetof(S, grade), "",
     "none|VG2|VG3|VG5|VG7|VG10|VG15|VG22|VG32|VG46|VG68|VG100|VG150|VG220|VG320|VG460|VG680|"
     "VG1000|VG1500",
     0, 0, 0, 0,
     "ISO 3448 viscosity grade instead of a viscosity: its midpoint at 40 degC, the viscosity "
     "at 100 degC from viscosity_index (ASTM D2270), Walther's relation through both"},
    PR(vi, "viscosity_index", "", "", NAN, 0, 400, PF_OPT,
       "the grade's viscosity index (default 100, a mineral HM oil; HV and HVLP oils about "
       "150)"),
    PR(temperature, "temperature", "K", "degC", 313.15, 150, 600, 0,
       "the oil's temperature where no thermal node sets it"),
    PR(specific_heat, "specific_heat", "J/(kg.K)", "J/(kg.K)", 1900, 100, 1e4, 0,
       "the oil's specific heat (mineral oil: about 1.9 kJ/(kg K)): the heat flows between "
       "nodes with oil temperatures of their own carry"),
    PR(expansion, "thermal_expansion", "1/K", "1/K", 0, 0, 0.01, 0,
       "volumetric thermal expansion of the liquid, (1/v) dv/dT (mineral oil: about 7e-4); "
       "with the oil's temperature from a thermal node, heating trapped oil raises its "
       "pressure"),
    PR(bulk_tc, "bulk_modulus_temperature_coefficient", "1/K", "1/K", 0, 0, 0.1, 0,
       "the bulk modulus's fall with temperature, K(T) = K exp(-c (T - reference_temperature)) "
       "(mineral oil: about 0.005)"),
    PR(t_ref, "reference_temperature", "K", "degC", 313.15, 150, 600, 0,
       "the temperature at which density and bulk_modulus are given (with thermal_expansion or "
       "the coefficient)"),
    PR(ref_pressure, "reference_pressure", "Pa", "MPa", 101325, 1e3, 1e7, 0,
       "absolute pressure at which density and air fraction are given"),
    PR(vapour_pressure, "cavitation_pressure", "Pa", "kPa", 2e3, 1, 1e5, 0,
       "absolute pressure below which a node is counted as cavitating"),
    PR(air_release, "air_release_pressure", "Pa", "kPa", 80e3, 1, 1e6, 0,
       "absolute pressure below which dissolved air comes out of the oil (reported per node)"),
};
const int ddh_fluid_nparams = (int)(sizeof ddh_fluid_params / sizeof ddh_fluid_params[0]);
#undef PR

/* exp(-z): for |z| < 0.05 (up to 75 MPa at 1.5 GPa) its Taylor polynomial of degree 8,
 * whose error is below 6e-18 relative there; exp() beyond */
static double exp_neg(double z) {
  if (fabs(z) >= 0.05) {
    return exp(-z);
  }
  double s = 1.0 / 40320.0;
  s = s * -z + 1.0 / 5040.0;
  s = s * -z + 1.0 / 720.0;
  s = s * -z + 1.0 / 120.0;
  s = s * -z + 1.0 / 24.0;
  s = s * -z + 1.0 / 6.0;
  s = s * -z + 0.5;
  s = s * -z + 1.0;
  return s * -z + 1.0;
}

void ddh_walther_fit(double t1, double nu1, double t2, double nu2, double *a, double *b) {
  double z1 = log10(log10(nu1 * 1e6 + 0.7)), z2 = log10(log10(nu2 * 1e6 + 0.7));
  *b = (z1 - z2) / (log10(t2) - log10(t1));
  *a = z1 + *b * log10(t1);
}

double ddh_fluid_viscosity(const ddh_fluid *f, double T) {
  if (!f->walther) {
    return f->viscosity;
  }
  /* 10^(10^(A - B log10 T)) as exp(ln10 exp(ln10 A - B ln T)): two exp and a log */
  const double ln10 = 2.302585092994045684;
  return (exp(ln10 * exp(ln10 * f->walther_a - f->walther_b * log(T))) - 0.7) * 1e-6;
}

double ddh_fluid_temperature_at(const ddh_fluid *f, double nu) {
  if (!f->walther || !(nu > 0.0)) {
    return NAN;
  }
  double z = log10(log10(nu * 1e6 + 0.7));
  return pow(10.0, (f->walther_a - z) / f->walther_b);
}

/* ASTM D2270, Table 1: the viscosities at 40 degC [cSt] of the reference oils of VI 0 (L)
 * and VI 100 (H) that have viscosity Y at 100 degC [cSt], at 29 of the table's rows;
 * between them, log-log interpolation (tried on the table's half-cSt rows from their
 * whole-cSt neighbours: within 1.2 % for L and 0.45 % for H; the standard's two worked
 * examples come out right, test_components) */
static const double d2270[][3] = {
    {2.0, 7.994, 6.394},  {2.5, 11.45, 9.063}, {3.0, 15.49, 12.15}, {3.5, 20.09, 15.66},
    {4.0, 25.32, 19.56},  {4.5, 31.96, 23.81}, {5.0, 40.23, 28.49}, {5.5, 49.09, 33.34},
    {6.0, 57.97, 38.19},  {6.5, 67.12, 43.18}, {7.0, 78.00, 48.57}, {7.5, 88.85, 53.98},
    {8.0, 100.0, 59.60},  {8.5, 111.5, 65.32}, {9.0, 123.3, 71.10}, {9.5, 135.3, 76.91},
    {10.0, 147.7, 82.87}, {11.0, 173.9, 95.19}, {12.0, 201.9, 108.0}, {13.0, 231.9, 121.5},
    {14.0, 263.3, 135.4}, {15.0, 296.5, 149.7}, {16.0, 331.9, 164.6}, {17.0, 369.4, 180.2},
    {18.0, 408.6, 196.2}, {19.0, 449.9, 212.7}, {20.0, 493.2, 229.5}, {25.0, 736.5, 320.9},
    {30.0, 1023.0, 421.7},
};
#define D2270_N ((int)(sizeof d2270 / sizeof d2270[0]))

double ddh_viscosity_index(double nu40, double nu100) {
  double u = nu40 * 1e6, y = nu100 * 1e6;
  if (!(y >= d2270[0][0] && y <= d2270[D2270_N - 1][0]) || !(u > 0.0)) {
    return NAN;
  }
  int i = 0;
  while (i < D2270_N - 2 && y > d2270[i + 1][0]) {
    i++;
  }
  double f = log(y / d2270[i][0]) / log(d2270[i + 1][0] / d2270[i][0]);
  double l = d2270[i][1] * pow(d2270[i + 1][1] / d2270[i][1], f);
  double h = d2270[i][2] * pow(d2270[i + 1][2] / d2270[i][2], f);
  if (u >= h) { /* Procedure A: VI up to 100 */
    return 100.0 * (l - u) / (l - h);
  }
  double n = (log10(h) - log10(u)) / log10(y); /* Procedure B: above 100 */
  return (pow(10.0, n) - 1.0) / 0.00715 + 100.0;
}

double ddh_grade_viscosity(int g) {
  static const double mid[] = {NAN, 2.2, 3.2, 4.6, 6.8, 10, 15, 22, 32, 46, 68, 100, 150, 220,
                               320, 460, 680, 1000, 1500};
  return g >= 1 && g < (int)(sizeof mid / sizeof mid[0]) ? mid[g] * 1e-6 : NAN;
}

double ddh_viscosity_at_100(double nu40, double vi) {
  /* VI rises with nu100 at a given nu40: bisection over the table's range in log nu100 */
  double lo = log(d2270[0][0] * 1e-6), hi = log(d2270[D2270_N - 1][0] * 1e-6);
  double vlo = ddh_viscosity_index(nu40, exp(lo)), vhi = ddh_viscosity_index(nu40, exp(hi));
  if (!(vi >= vlo && vi <= vhi)) {
    return NAN;
  }
  for (int k = 0; k < 60; k++) {
    double mid = 0.5 * (lo + hi);
    if (ddh_viscosity_index(nu40, exp(mid)) < vi) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return exp(0.5 * (lo + hi));
}

/* at temperature T: the liquid's specific volume (1 + alpha (T - T_r)) exp(-(p - p_r)/K(T)),
 * K(T) = K exp(-c (T - T_r)); the air as at the reference temperature; d(rho)/dT at p
 * (drhot NULL: not wanted). At T_r, or without the coefficients, it is the isothermal law
 * bit for bit. */
static void props(const ddh_fluid *f, double p, double T, double *rho, double *drho,
                  double *drhot) {
  const double dt = T - f->t_ref;
  const double k = f->bulk_tc != 0.0 ? f->bulk_modulus * exp(-f->bulk_tc * dt) : f->bulk_modulus;
  const double z = (p - f->ref_pressure) / k, el = exp_neg(z) * (1.0 + f->expansion * dt);
  double ratio = f->ref_pressure / p;
  /* isothermal air (the default) needs no pow() */
  double air = f->air_ratio * (f->air_index == 1.0 ? ratio : pow(ratio, 1.0 / f->air_index));
  double v = (el + air) / f->density;
  double dv = (-el / k - air / (f->air_index * p)) / f->density;
  double r = 1.0 / v;
  *rho = r;
  *drho = -r * r * dv;
  if (drhot) { /* dv_l/dT = v_l (alpha / (1 + alpha dT) - c z) */
    double dvt = el / f->density * (f->expansion / (1.0 + f->expansion * dt) - f->bulk_tc * z);
    *drhot = -r * r * dvt;
  }
}

void ddh_fluid_props_t(const ddh_fluid *f, double p, double T, double *rho, double *drho,
                       double *drhot) {
  props(f, p, T, rho, drho, drhot);
}

void ddh_fluid_props(const ddh_fluid *f, double p, double *rho, double *drho) {
  props(f, p, f->t_ref, rho, drho, NULL);
}
