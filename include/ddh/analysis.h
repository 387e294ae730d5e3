/* analysis.h - the seed paper's analyses as library calls.
 * Leakage-line cases (the paper's section 3): where to connect the pumps' external leakage
 * lines of a two-pump DDH, analytically (its volume balances, eqs 1-25) and by simulation
 * (drain-line pressures against the pumps' limits). */
#ifndef DDH_ANALYSIS_H
#define DDH_ANALYSIS_H

#ifdef __cplusplus
extern "C" {
#endif

/* The DDH as the paper's analysis sees it, found in a compiled model: one cylinder; pump
 * P1 between line A and the cap side C; pump P2 between the rod side B and line A. */
typedef struct ddh_ddh_topology {
  int p1, p2, cylinder;            /* component indices */
  int node_a, node_b, node_c;      /* node indices */
  double stroke;                   /* l [m] */
  double a1;                       /* piston area A1 [m^2] */
  double ra;                       /* R_A = A3/A1 [-] */
  double rq;                       /* R_Q = D2/D1 [-] */
} ddh_ddh_topology;
ddh_status ddh_ddh_find(const ddh_model *m, ddh_ddh_topology *t, ddh_error *err);

/* The four cases: which line each pump's drain goes to (0 = line A, 1 = line B). */
#define DDH_LEAKAGE_CASES 4
extern const char *const ddh_leakage_case_name[DDH_LEAKAGE_CASES]; /* "I" .. "IV" */
extern const int ddh_leakage_case_drain[DDH_LEAKAGE_CASES][2];     /* [case][P1, P2] */

/* Volume accumulated on the rod side B over a full-stroke lift and lowering [m^3] at
 * volumetric efficiency eta (speed-proportional leakage, as in the paper). */
typedef struct ddh_leakage_volumes {
  double up, down, total;
} ddh_leakage_volumes;
ddh_leakage_volumes ddh_leakage_analytic(const ddh_ddh_topology *t, int which_case, double eta);

/* One simulated case: the model with the drains re-routed, over its scenario. */
typedef struct ddh_leakage_pump {
  double p_peak;        /* highest drain-line pressure above ambient [Pa] */
  double p_mean;        /* time-averaged drain-line pressure above ambient [Pa] */
  double t_above;       /* time above drain_limit [s] */
  double t_above_short; /* time above drain_limit_short [s] */
  double limit, limit_short; /* the pump's limits (gauge) [Pa] */
} ddh_leakage_pump;
typedef struct ddh_leakage_run {
  ddh_leakage_pump pump[2];  /* P1, P2 */
  double drift_a, drift_b;   /* pressure change of lines A and B over the cycle [Pa] */
  double dv_up, dv_down;     /* oil gained by line B (its accumulator and lines, not the rod
                                chamber) while lifting, lowering [m^3]: the paper's dV */
  double stroke_up, stroke_down; /* [m] */
  int ok;                    /* 1: both drains within their limits */
  char reason[200];          /* why not, or "within limits" */
} ddh_leakage_run;
/* Load `path` with the overrides, re-route the drains as in `which_case` and simulate. */
ddh_status ddh_leakage_simulate(const char *path, const char *const *sets, int nsets,
                                int which_case, ddh_leakage_run *out, ddh_error *err);

#ifdef __cplusplus
}
#endif
#endif
