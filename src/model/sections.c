/* sections.c - parameter tables of the environment, solver and scenario sections, and
 * the scenario's piecewise-linear tables. */
#include "internal.h"

#define PR(S, f, n, si, sh, d, lo, hi, fl, doc) \
  {n, P_REAL, offsetof(S, f), si, sh, d, lo, hi, fl, doc}
const ddh_param ddh_env_params[] = {
    PR(ddh_env, gravity, "gravity", "m/s2", "m/s2", 9.81, 0, 100, 0, "gravitational acceleration"),
    PR(ddh_env, ambient_pressure, "ambient_pressure", "Pa", "MPa", 101325, 0, 1e7, 0,
       "absolute pressure around the machine (acts on the rod end)"),
};
const int ddh_env_nparams = (int)(sizeof ddh_env_params / sizeof ddh_env_params[0]);

const ddh_param ddh_solver_params[] = {
    PR(ddh_solver_par, rtol, "rtol", "", "", 1e-6, DDH_RTOL_MIN, DDH_RTOL_MAX, 0,
       "relative tolerance of the integrator"),
    PR(ddh_solver_par, max_step, "max_step", "s", "ms", 0.05, 0, 1e3, 0,
       "largest integrator step (0: unlimited); bounds the global error over long holds"),
    PR(ddh_solver_par, atol_pressure, "pressure_scale", "Pa", "kPa", 1e5, 1, 1e8, PF_LOX,
       "nominal pressure: absolute tolerance of pressures is rtol times this"),
    {"method", P_CHOICE, offsetof(ddh_solver_par, method), "", "auto|bdf|sdirk|esdirk", 0, 0, 0, 0,
     "integrator: esdirk (variable-step implicit Runge-Kutta, order 4), bdf (CVODE, "
     "variable order and step), sdirk (fixed-step implicit, real-time style); auto: sdirk "
     "with the drive's controller in the loop, else esdirk"},
    PR(ddh_solver_par, fixed_step, "fixed_step", "s", "ms", NAN, 0, 1, PF_OPT | PF_LOX,
       "step of the sdirk method; with a controller the largest at most that long that divides "
       "its sample; not given: 62.5 us, or one step a sample where the controller's motor "
       "runs a sampled current loop (docs/numerics.md)"),
    {"linear_solver", P_CHOICE, offsetof(ddh_solver_par, linear), "", "auto|dense|klu", 0, 0, 0, 0,
     "Newton matrices of the esdirk and sdirk methods, per block of the circuit: dense "
     "inverse, or sparse LU by SuiteSparse KLU; auto: KLU for blocks of more than 20 states "
     "(sdirk: 48)"},
};
const int ddh_solver_nparams = (int)(sizeof ddh_solver_params / sizeof ddh_solver_params[0]);

const ddh_param ddh_scenario_params[] = {
    PR(ddh_scenario, duration, "duration", "s", "s", NAN, 0, 1e7, PF_REQ | PF_LOX,
       "simulated time"),
    PR(ddh_scenario, output_interval, "output_interval", "s", "s", 0.01, 0, 1e4, PF_LOX,
       "time between output samples (CSV rows)"),
    {"motor_speed", P_TABLE, 0, "rad/s", "rpm", NAN, -1e5, 1e5, PF_ANGLE,
     "speed reference [[t, w], ...] of the only pmsm, or motor_speed.NAME for one of several"},
    {"motor_torque", P_TABLE, 0, "N.m", "Nm", NAN, -1e6, 1e6, 0,
     "torque reference [[t, T], ...] (torque mode, no speed loop); motor_torque.NAME likewise"},
    {"position", P_TABLE, 0, "m", "mm", NAN, -10, 10, 0,
     "cylinder position set-points [[t, x], ...] for the drive's control program"},
    {"velocity", P_TABLE, 0, "m/s", "mm/s", NAN, -10, 10, 0,
     "cylinder velocity set-points [[t, v], ...] for the drive's control program"},
    {"homing", P_TABLE, 0, "", "", NAN, 0, 1, 0,
     "homing request [[t, 0 or 1], ...]: 1 retracts slowly into the end stop and re-homes"},
    /* after the tables: compile.c finds those by their place */
    PR(ddh_scenario, repeat, "repeat", "", "", 1, 1, 1e5, 0,
       "the cycle run this many times over (a duty): its tables repeat every duration, and "
       "the run lasts repeat x duration"),
};
const int ddh_scenario_nparams = (int)(sizeof ddh_scenario_params / sizeof ddh_scenario_params[0]);
#undef PR

/* piecewise linear, held constant outside its breakpoints; a periodic table (a repeated
 * scenario's) starts over every period */
double ddh_table_eval(const ddh_table *tb, double t) {
  if (tb->period > 0 && t >= tb->period) {
    t = fmod(t, tb->period);
  }
  if (t <= tb->t[0]) {
    return tb->v[0];
  }
  if (t >= tb->t[tb->n - 1]) {
    return tb->v[tb->n - 1];
  }
  int lo = 0, hi = tb->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (tb->t[mid] <= t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  double f = (t - tb->t[lo]) / (tb->t[hi] - tb->t[lo]);
  return tb->v[lo] + f * (tb->v[hi] - tb->v[lo]);
}
