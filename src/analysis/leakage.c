/* leakage.c - where to connect the pumps' external leakage lines (the paper's section 3).
 * Analytic: volume balances of the rod side B over a lift and a lowering of the full
 * stroke, with speed-proportional leakage (1 - eta) n D leaving each pump into its drain
 * (the paper's eqs 1-13); the four cases differ only in which line receives each drain.
 * Simulated: the model's drains re-routed by overrides, drain-line pressures recorded. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const ddh_leakage_case_name[DDH_LEAKAGE_CASES] = {"I", "II", "III", "IV"};
/* drain of P1, drain of P2: 0 = line A (accumulator A), 1 = line B (rod side) */
const int ddh_leakage_case_drain[DDH_LEAKAGE_CASES][2] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};

/* the hydraulic nodes component c's ports name, at most max of them; their count */
static int hydraulic_ports(const ddh_model *m, const ddh_comp *c, int *nodes, int max) {
  int k = 0;
  for (int q = 0; q < c->type->npar; q++) {
    const ddh_param *p = &c->type->par[q];
    int idx = p->kind == P_NODE ? ddh_comp_ref(c, p) : -1;
    if (idx >= 0 && idx < m->nnodes && m->node[idx].domain == DDH_DOMAIN_HYDRAULIC) {
      if (k < max) {
        nodes[k] = idx;
      }
      k++;
    }
  }
  return k;
}

/* the node a pump serves a cylinder side through: the side's node itself, or, where no pump
 * sits on it, the other end of one series element (a holding valve, a hose: any component
 * but the cylinder with two hydraulic ports) that has a pump */
static int pump_side(const ddh_model *m, const ddh_ddh_topology *t, int side) {
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if ((c->type->roles & DDH_ROLE_PUMP) && (c->u.pump.a == side || c->u.pump.b == side)) {
      return side;
    }
  }
  int found = -1;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    int nodes[2];
    if (i == t->cylinder || (c->type->roles & DDH_ROLE_PUMP) ||
        hydraulic_ports(m, c, nodes, 2) != 2 || (nodes[0] != side && nodes[1] != side)) {
      continue;
    }
    int other = nodes[0] == side ? nodes[1] : nodes[0];
    for (int j = 0; other != t->node_b && other != t->node_c && j < m->ncomps; j++) {
      const ddh_comp *p = &m->comp[j];
      if ((p->type->roles & DDH_ROLE_PUMP) && (p->u.pump.a == other || p->u.pump.b == other)) {
        if (found >= 0 && found != other) {
          return side; /* two ways: ambiguous, the side itself */
        }
        found = other;
      }
    }
  }
  return found >= 0 ? found : side;
}

ddh_status ddh_ddh_find(const ddh_model *m, ddh_ddh_topology *t, ddh_error *err) {
  return ddh_ddh_find_cylinder(m, NULL, t, err);
}

ddh_status ddh_ddh_find_cylinder(const ddh_model *m, const char *cylinder, ddh_ddh_topology *t,
                                 ddh_error *err) {
  memset(t, 0, sizeof *t);
  ddh_status st = ddh_find_cylinder(m, cylinder, "the leakage analysis", &t->cylinder, err);
  if (st) {
    return st;
  }
  const ddh_cylinder *cy = &m->comp[t->cylinder].u.cylinder;
  t->node_c = cy->cap;
  t->node_b = cy->rod;
  t->p1 = t->p2 = -1;
  /* the pumps' ends of the two sides (behind a holding valve or a hose, if there is one) */
  const int sc = pump_side(m, t, t->node_c), sb = pump_side(m, t, t->node_b);
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (!(c->type->roles & DDH_ROLE_PUMP)) {
      continue;
    }
    const ddh_pump *p = &c->u.pump;
    int *slot = NULL;
    int other = -1;
    if (p->a == sc || p->b == sc) {
      slot = &t->p1;
      other = p->a == sc ? p->b : p->a;
    } else if (p->a == sb || p->b == sb) {
      slot = &t->p2;
      other = p->a == sb ? p->b : p->a;
    }
    if (!slot) {
      continue;
    }
    if (*slot >= 0) {
      return ddh_fail(err, DDH_ERR_NETLIST, "%s: two pumps serve the same cylinder side (%s, %s)",
                      m->path, m->comp[*slot].name, c->name);
    }
    *slot = i;
    (void)other;
  }
  if (t->p1 < 0 || t->p2 < 0) {
    return ddh_fail(err, DDH_ERR_NETLIST,
                    "%s: the leakage analysis needs the paper's DDH: a pump P1 between line A "
                    "and the cap side \"%s\", a pump P2 between the rod side \"%s\" and line A "
                    "(directly, or through one holding valve or hose)",
                    m->path, m->node[t->node_c].name, m->node[t->node_b].name);
  }
  const ddh_pump *p1 = &m->comp[t->p1].u.pump, *p2 = &m->comp[t->p2].u.pump;
  int o1 = p1->a == sc ? p1->b : p1->a, o2 = p2->a == sb ? p2->b : p2->a;
  if (o1 != o2 || o1 == t->node_b || o1 == t->node_c || o1 == sb || o1 == sc) {
    return ddh_fail(err, DDH_ERR_NETLIST, "%s: %s and %s do not share a line A between them",
                    m->path, m->comp[t->p1].name, m->comp[t->p2].name);
  }
  t->node_a = o1;
  t->stroke = cy->stroke;
  t->a1 = cy->a1;
  t->ra = cy->a3 / cy->a1;
  t->rq = p2->displacement / p1->displacement;
  return DDH_OK;
}

/* Per unit n D1 (the speed times P1's displacement): lifting, P1 delivers eta n D1 to the
 * cap (eq 3), the rod side expels R_A eta n D1 (eq 9) and P2 draws its theoretical n D2
 * (eq 2); lowering, P1 takes n D1 from the cap (eq 8), the rod side needs R_A n D1 (eq 10)
 * and P2 delivers eta n D2. Each pump's leakage (1 - eta) n D (eqs 5, 6) goes to its drain.
 * Durations: t_up = l A1 / (eta n D1), t_down = l A1 / (n D1) (eqs 12, 13). */
ddh_leakage_volumes ddh_leakage_analytic(const ddh_ddh_topology *t, int k, double eta) {
  double b1 = ddh_leakage_case_drain[k][0] ? 1.0 : 0.0; /* P1's leakage into B */
  double b2 = ddh_leakage_case_drain[k][1] ? 1.0 : 0.0; /* P2's leakage into B */
  double leak = (1.0 - eta) * (b1 + b2 * t->rq);
  double rate_up = t->ra * eta - t->rq + leak;   /* into B, per n D1 */
  double rate_down = eta * t->rq - t->ra + leak;
  double la = t->stroke * t->a1;
  ddh_leakage_volumes v;
  v.up = la * rate_up / eta;
  v.down = la * rate_down;
  v.total = v.up + v.down;
  return v;
}

typedef struct rec {
  const ddh_model *m;
  ddh_ddh_topology topo;
  int col_pd[2], col_pa, col_pb, col_mb, col_x;
  double amb, t_prev, first_pa, first_pb, last_pa, last_pb;
  double mb0, x0, x_top, mb_top, t_top, last_mb, last_x;
  double sum[2], tmax;
  double run_above[2]; /* the current stretch above the continuous limit [s] */
  double dur;          /* one cycle [s] */
  int cycle;           /* the cycle the last sample was in */
  double cyc_pa, cyc_pb; /* lines A and B at the start of the current cycle */
  ddh_leakage_run *out;
  int n;
} rec;

static int sample(void *user, double t, const double *y, int ny) {
  (void)ny;
  rec *r = user;
  double dt = r->n ? t - r->t_prev : 0.0;
  for (int k = 0; k < 2; k++) {
    ddh_leakage_pump *p = &r->out->pump[k];
    double g = y[r->col_pd[k]] - r->amb;
    p->p_peak = r->n == 0 || g > p->p_peak ? g : p->p_peak;
    r->sum[k] += g * dt;
    p->t_above += g > p->limit ? dt : 0.0;
    p->t_above_short += g > p->limit_short ? dt : 0.0;
    r->run_above[k] = g > p->limit ? r->run_above[k] + dt : 0.0;
    p->t_above_longest = fmax(p->t_above_longest, r->run_above[k]);
  }
  /* the end of a cycle: its drift of lines A and B */
  int c = (int)(t / r->dur * (1 - 1e-12));
  if (r->n > 0 && c > r->cycle && r->cycle < DDH_LEAKAGE_MAX_CYCLES) {
    r->out->drift_a_cycle[r->cycle] = r->last_pa - r->cyc_pa;
    r->out->drift_b_cycle[r->cycle] = r->last_pb - r->cyc_pb;
    r->cyc_pa = r->last_pa;
    r->cyc_pb = r->last_pb;
    r->cycle = c;
  }
  if (r->n == 0) {
    r->first_pa = y[r->col_pa];
    r->first_pb = y[r->col_pb];
    r->cyc_pa = r->first_pa;
    r->cyc_pb = r->first_pb;
    r->mb0 = y[r->col_mb];
    r->x0 = y[r->col_x];
  }
  if (r->n == 0 || (y[r->col_x] > r->x_top && r->cycle == 0)) {
    r->x_top = y[r->col_x];
    r->mb_top = y[r->col_mb];
    r->t_top = t;
  }
  r->last_pa = y[r->col_pa];
  r->last_pb = y[r->col_pb];
  r->last_mb = y[r->col_mb];
  r->last_x = y[r->col_x];
  r->t_prev = t;
  r->tmax = t;
  r->n++;
  return 0;
}

/* the scenario's tables repeated `cycles` times, its duration with them */
static ddh_status repeat_scenario(ddh_spec *s, int cycles, double *dur, ddh_error *err) {
  spec_block *b = &s->sec[SEC_SCENARIO];
  const spec_entry *de = ddh_spec_find(b, "duration");
  if (!de || !de->text || ddh_parse_quantity(de->text, "s", dur, err) || !(*dur > 0)) {
    return ddh_fail(err, DDH_ERR_KEY, "%s: the scenario needs a duration to repeat", s->path);
  }
  if (cycles <= 1) {
    return DDH_OK;
  }
  int n = b->n;
  char **keys = calloc((size_t)n + 1, sizeof *keys);
  ddh_status st = keys ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  for (int i = 0; !st && i < n; i++) {
    if (!b->e[i].text && b->e[i].nrows > 0) {
      keys[i] = ddh_spec_dupn(b->e[i].key, strlen(b->e[i].key));
      st = keys[i] ? DDH_OK : ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  for (int i = 0; !st && i < n; i++) {
    if (!keys[i]) {
      continue;
    }
    const spec_entry *e = ddh_spec_find(b, keys[i]);
    size_t cap = 64 + (size_t)e->nrows * (size_t)cycles * 200, len = 0;
    char *set = malloc(cap);
    if (!set) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      break;
    }
    len += (size_t)snprintf(set + len, cap - len, "scenario.%s=[", keys[i]);
    double last = -INFINITY;
    int rows = 0;
    for (int c = 0; !st && c < cycles; c++) {
      for (int r = 0; r < e->nrows; r++) {
        double t;
        if (ddh_parse_quantity(e->cells[2 * r], "s", &t, err)) {
          st = err ? err->status : DDH_ERR_UNIT;
          break;
        }
        t += c * *dur;
        if (!(t > last)) {
          continue; /* a row at the cycle's end is the next one's start */
        }
        last = t;
        len += (size_t)snprintf(set + len, cap - len, "%s[%.17g s, %.150s]", rows++ ? ", " : "", t,
                                e->cells[2 * r + 1]);
      }
    }
    snprintf(set + len, cap - len, "]");
    if (!st) {
      st = ddh_spec_set(s, set, err);
    }
    free(set);
  }
  for (int i = 0; keys && i < n; i++) {
    free(keys[i]);
  }
  free(keys);
  if (!st) {
    char set[80];
    snprintf(set, sizeof set, "scenario.duration=%.17g s", cycles * *dur);
    st = ddh_spec_set(s, set, err);
  }
  return st;
}

ddh_status ddh_leakage_simulate(const char *path, const char *const *sets, int nsets, int k,
                                ddh_leakage_run *out, ddh_error *err) {
  return ddh_leakage_simulate_cycles(path, sets, nsets, k, 1, 5.0, out, err);
}

ddh_status ddh_leakage_simulate_cycles(const char *path, const char *const *sets, int nsets,
                                       int k, int cycles, double max_over, ddh_leakage_run *out,
                                       ddh_error *err) {
  return ddh_leakage_simulate_unit(path, sets, nsets, NULL, k, cycles, max_over, out, err);
}

ddh_status ddh_leakage_simulate_unit(const char *path, const char *const *sets, int nsets,
                                     const char *cylinder, int k, int cycles, double max_over,
                                     ddh_leakage_run *out, ddh_error *err) {
  memset(out, 0, sizeof *out);
  if (k < 0 || k >= DDH_LEAKAGE_CASES) {
    return ddh_fail(err, DDH_ERR_ARG, "leakage case %d: cases are 0..3 (I..IV)", k);
  }
  if (cycles < 1 || cycles > DDH_LEAKAGE_MAX_CYCLES || !(max_over > 0)) {
    return ddh_fail(err, DDH_ERR_RANGE,
                    "leakage: %d cycles (1..%d) and a continuous-exceedance limit %g s (> 0)",
                    cycles, DDH_LEAKAGE_MAX_CYCLES, max_over);
  }
  /* the model as given, to find its DDH */
  ddh_model *m = NULL;
  ddh_status st = ddh_model_load(path, sets, nsets, &m, err);
  if (st) {
    return st;
  }
  ddh_ddh_topology topo;
  st = ddh_ddh_find_cylinder(m, cylinder, &topo, err);
  if (st) {
    ddh_model_free(m);
    return st;
  }
  /* ... then with its drains re-routed: two more overrides, no special code */
  const char **all = calloc((size_t)nsets + 2, sizeof *all);
  char s1[2 * DDH_NAME_MAX + 16], s2[2 * DDH_NAME_MAX + 16];
  if (!all) {
    ddh_model_free(m);
    return ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
  }
  int node[2] = {topo.node_a, topo.node_b};
  snprintf(s1, sizeof s1, "%s.drain=%s", m->comp[topo.p1].name,
           m->node[node[ddh_leakage_case_drain[k][0]]].name);
  snprintf(s2, sizeof s2, "%s.drain=%s", m->comp[topo.p2].name,
           m->node[node[ddh_leakage_case_drain[k][1]]].name);
  for (int i = 0; i < nsets; i++) {
    all[i] = sets[i];
  }
  all[nsets] = s1;
  all[nsets + 1] = s2;
  ddh_model_free(m);
  m = NULL;
  ddh_spec *spec = NULL;
  double dur = 0;
  st = ddh_spec_load(path, &spec, err);
  for (int i = 0; !st && i < nsets + 2; i++) {
    st = ddh_spec_set(spec, all[i], err);
  }
  if (!st) {
    st = repeat_scenario(spec, cycles, &dur, err);
  }
  if (!st) {
    st = ddh_model_compile(spec, &m, err);
  }
  ddh_spec_free(spec);
  free(all);
  if (st) {
    return st;
  }
  rec r = {0};
  r.dur = dur;
  out->cycles = cycles;
  r.m = m;
  r.topo = topo;
  r.out = out;
  r.amb = m->env.ambient_pressure;
  const ddh_pump *pp[2] = {&m->comp[topo.p1].u.pump, &m->comp[topo.p2].u.pump};
  char col[2 * DDH_NAME_MAX + 16];
  for (int i = 0; i < 2; i++) {
    out->pump[i].limit = pp[i]->drain_limit;
    out->pump[i].limit_short = pp[i]->drain_limit_short;
    snprintf(col, sizeof col, "%s.p_Pa", m->node[pp[i]->drain].name);
    r.col_pd[i] = ddh_output_index(m, col);
  }
  snprintf(col, sizeof col, "%s.p_Pa", m->node[topo.node_a].name);
  r.col_pa = ddh_output_index(m, col);
  snprintf(col, sizeof col, "%s.p_Pa", m->node[topo.node_b].name);
  r.col_pb = ddh_output_index(m, col);
  snprintf(col, sizeof col, "%s.oil_mass_kg", m->node[topo.node_b].name);
  r.col_mb = ddh_output_index(m, col);
  snprintf(col, sizeof col, "%s.position_m", m->comp[topo.cylinder].name);
  r.col_x = ddh_output_index(m, col);
  ddh_data *d = NULL;
  st = ddh_data_create(m, &d, err);
  if (!st) {
    st = ddh_simulate(m, d, NULL, sample, &r, err);
  }
  if (!st) {
    double rho = m->fluid.density;
    for (int i = 0; i < 2; i++) {
      out->pump[i].p_mean = r.tmax > 0 ? r.sum[i] / r.tmax : out->pump[i].p_peak;
    }
    out->drift_a = r.last_pa - r.first_pa;
    out->drift_b = r.last_pb - r.first_pb;
    /* oil gained by line B and its accumulator (the paper's quantity): the change of the
     * rod side's oil less the change of the rod chamber's volume, A3 (L - x) */
    double a3 = m->comp[topo.cylinder].u.cylinder.a3;
    out->dv_up = (r.mb_top - r.mb0) / rho + a3 * (r.x_top - r.x0);
    out->dv_down = (r.last_mb - r.mb_top) / rho - a3 * (r.x_top - r.last_x);
    out->stroke_up = r.x_top - r.x0;
    out->stroke_down = r.x_top - r.last_x;
    if (r.cycle < DDH_LEAKAGE_MAX_CYCLES) { /* the last cycle ends with the run */
      out->drift_a_cycle[r.cycle] = r.last_pa - r.cyc_pa;
      out->drift_b_cycle[r.cycle] = r.last_pb - r.cyc_pb;
    }
    if (cycles == 1) {
      out->stable = -1;
    } else {
      int c = cycles - 1;
      out->stable = fabs(out->drift_a_cycle[c]) <= fmax(2e3, 0.3 * fabs(out->drift_a_cycle[0])) &&
                    fabs(out->drift_b_cycle[c]) <= fmax(2e3, 0.3 * fabs(out->drift_b_cycle[0]));
    }
    /* verdict: the mean within the continuous limit, the peak within the short-term one */
    out->ok = 1;
    snprintf(out->reason, sizeof out->reason, "within limits");
    for (int i = 1; i >= 0; i--) {
      const ddh_leakage_pump *p = &out->pump[i];
      const char *name = m->comp[i ? topo.p2 : topo.p1].name;
      if (p->p_peak > p->limit_short) {
        out->ok = 0;
        snprintf(out->reason, sizeof out->reason,
                 "%s drain peaks at %.3g MPa, above the short-term limit %.3g MPa", name,
                 1e-6 * p->p_peak, 1e-6 * p->limit_short);
      } else if (p->p_mean > p->limit) {
        out->ok = 0;
        snprintf(out->reason, sizeof out->reason,
                 "%s drain averages %.3g MPa, above the continuous limit %.3g MPa", name,
                 1e-6 * p->p_mean, 1e-6 * p->limit);
      } else if (p->t_above_longest > max_over) {
        out->ok = 0;
        snprintf(out->reason, sizeof out->reason,
                 "%s drain above the continuous limit %.3g MPa for %.3g s in one stretch (at most "
                 "%.3g s)",
                 name, 1e-6 * p->limit, p->t_above_longest, max_over);
      }
    }
  }
  ddh_data_free(d);
  ddh_model_free(m);
  return st;
}
