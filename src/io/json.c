/* json.c - the run summary as JSON (C locale): final state, node pressure statistics,
 * the energy ledger with losses per component, oil mass balance, solver statistics. */
#define _POSIX_C_SOURCE 200809L
#include "sim/data.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void num(FILE *f, double v) {
  if (isfinite(v)) {
    fprintf(f, "%.10g", v);
  } else {
    fputs("null", f);
  }
}

/* a JSON string: quotes, backslashes and control characters escaped */
static void str(FILE *f, const char *s) {
  fputc('"', f);
  for (; *s; s++) {
    unsigned char c = (unsigned char)*s;
    if (c == '"' || c == '\\') {
      fprintf(f, "\\%c", c);
    } else if (c < 0x20) {
      fprintf(f, "\\u%04x", c);
    } else {
      fputc(c, f);
    }
  }
  fputc('"', f);
}

static void kv(FILE *f, const char *k, double v, bool comma) {
  fprintf(f, "\"%s\": ", k);
  num(f, v);
  if (comma) {
    fputs(", ", f);
  }
}

ddh_status ddh_summary_json(const ddh_model *m, ddh_data *d, FILE *f) {
  if (!m || !d || !f || !d->ready) {
    return DDH_ERR_ARG;
  }
  ddh_energy e;
  ddh_status st = ddh_energy_get(m, d, &e);
  if (st) {
    return st;
  }
  double mass = ddh_oil_mass(m, d);
  ddh_solver_stats s;
  ddh_solver_stats_get(d, &s);
  locale_t c = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
  locale_t old = c ? uselocale(c) : (locale_t)0;
  fputs("{\n  \"model\": ", f);
  str(f, m->path);
  fputs(",\n  \"name\": ", f);
  str(f, m->name);
  fputs(", \"description\": ", f);
  str(f, m->description);
  fprintf(f, ",\n  \"ddh_version\": \"%s\",\n", ddh_version());
  /* final state: the first cylinder at top level, all of them by name */
  fputs("  \"final\": {", f);
  kv(f, "time_s", d->t, true);
  int first = 1;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *cy = &m->comp[i];
    if ((cy->type->roles & DDH_ROLE_CYLINDER) && first) {
      kv(f, "position_m", d->x[cy->x + DDH_CYL_POSITION], true);
      kv(f, "velocity_m_s", d->x[cy->x + DDH_CYL_VELOCITY], true);
      first = 0;
    }
  }
  fputs("\"components\": {", f);
  int n = 0;
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *cc = &m->comp[i];
    if (cc->type->roles & DDH_ROLE_CYLINDER) {
      fprintf(f, "%s\"%s\": {", n++ ? ", " : "", cc->name);
      kv(f, "position_m", d->x[cc->x + DDH_CYL_POSITION], true);
      kv(f, "velocity_m_s", d->x[cc->x + DDH_CYL_VELOCITY], false);
      fputs("}", f);
    } else if (cc->type->roles & DDH_ROLE_MOTOR) {
      fprintf(f, "%s\"%s\": {", n++ ? ", " : "", cc->name);
      kv(f, "speed_rad_s", ddh_node_p(m, cc->u.pmsm.shaft, d->x), true);
      kv(f, "angle_rad", d->x[cc->x + DDH_MOTOR_ANGLE], false);
      fputs("}", f);
    }
  }
  fputs("}},\n  \"nodes\": {", f);
  for (int i = 0; i < m->nnodes; i++) {
    double pmin, pmax, pfin, cav;
    ddh_node_stats(m, d, i, &pmin, &pmax, &pfin, &cav);
    fprintf(f, "%s\n    \"%s\": {", i ? "," : "", m->node[i].name);
    if (m->node[i].domain != DDH_DOMAIN_HYDRAULIC) { /* a bus, a shaft */
      const ddh_domain *dm = &ddh_domains[m->node[i].domain];
      char key[32];
      fprintf(f, "\"domain\": \"%s\", ", dm->name);
      snprintf(key, sizeof key, "%s_min_%s", dm->stat, dm->stat_unit);
      kv(f, key, pmin, true);
      snprintf(key, sizeof key, "%s_max_%s", dm->stat, dm->stat_unit);
      kv(f, key, pmax, true);
      snprintf(key, sizeof key, "%s_final_%s", dm->stat, dm->stat_unit);
      kv(f, key, pfin, false);
      fputs("}", f);
      continue;
    }
    kv(f, "p_min_Pa", pmin, true);
    kv(f, "p_max_Pa", pmax, true);
    kv(f, "p_final_Pa", pfin, true);
    kv(f, "cavitation_s", cav, true);
    kv(f, "below_air_release_s", d->air[i], false);
    fputs("}", f);
  }
  /* every rating of every component: its limit, the worst value, the time beyond it */
  fputs("\n  },\n  \"ratings\": {", f);
  for (int k = 0; k < ddh_rating_count(m); k++) {
    ddh_rating_stat r;
    if (ddh_rating_get(m, d, k, &r)) {
      continue;
    }
    fprintf(f, "%s\n    \"%s.%s\": {\"unit\": \"%s\", ", k ? "," : "", r.component, r.name,
            r.unit);
    kv(f, "limit", r.limit, true);
    kv(f, "worst", r.worst, true);
    kv(f, "time_beyond_s", r.time_beyond, true);
    kv(f, "first_beyond_s", r.first, true);
    fprintf(f, "\"exceeded\": %s}", r.time_beyond > 0 ? "true" : "false");
  }
  fputs("\n  },\n  \"energy_J\": {\n    ", f);
  kv(f, "electrical_in", e.electrical_in, true);
  if (e.fuel != 0.0) {
    kv(f, "fuel", e.fuel, true);
  }
  kv(f, "regenerated", e.regenerated, true);
  kv(f, "shaft", e.shaft, true);
  kv(f, "hydraulic", e.hydraulic, true);
  fputs("\n    ", f);
  kv(f, "potential_change", e.potential_change, true);
  kv(f, "stored_change", e.stored_change, true);
  kv(f, "boundary", e.boundary, true);
  kv(f, "losses_total", e.losses, true);
  fputs("\n    \"losses\": {", f);
  n = 0;
  for (int i = 0; i < m->nq; i++) {
    if (m->qkind[i] == EQ_LOSS) {
      fprintf(f, "%s\"%s\": ", n++ ? ", " : "", m->qname[i]);
      num(f, d->xq[i]);
    }
  }
  fputs("},\n    \"stores\": {", f);
  n = 0;
  for (int i = 0; i < m->nq; i++) {
    if (m->qkind[i] == EQ_STORE) {
      fprintf(f, "%s\"%s\": ", n++ ? ", " : "", m->qname[i]);
      num(f, d->xq[i]);
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *cc = &m->comp[i];
    if (cc->type->stored) {
      fprintf(f, "%s\"%s\": ", n++ ? ", " : "", cc->name);
      num(f, cc->type->stored(m, cc, d->x, &d->w) - d->e0[i]);
    }
  }
  fputs("},\n    ", f);
  kv(f, "residual", e.residual, true);
  double supplied = e.electrical_in + e.fuel; /* relative to what came in */
  kv(f, "residual_relative", supplied > 0 ? e.residual / supplied : NAN, false);
  fputs("\n  },\n  \"oil_mass_kg\": {", f);
  kv(f, "initial", d->mass0, true);
  kv(f, "final", mass, true);
  kv(f, "relative_change", (mass - d->mass0) / d->mass0, false);
  /* "controller": the first drive (as before drives were components); "drives": each */
  ddh_ctrl_status cs;
  for (int k = -1; k < ddh_drive_count(m); k++) {
    if (ddh_drive_status_get(m, d, k < 0 ? 0 : k, &cs) != DDH_OK || !cs.active) {
      continue;
    }
    if (k < 0) {
      fputs("},\n  \"controller\": {", f);
    } else {
      fprintf(f, "%s\"%s\": {", k == 0 ? "},\n  \"drives\": {" : "}, ", ddh_drive_name(m, k));
    }
    kv(f, "mode", cs.mode, true);
    kv(f, "fault", cs.fault, true);
    fprintf(f, "\"fault_name\": \"%s\", ", cs.fault_name);
    kv(f, "faults", cs.faults, true);
    kv(f, "t_detect", cs.t_detect, true);
    kv(f, "x_detect", cs.x_detect, true);
    kv(f, "homings", cs.homings, true);
    kv(f, "drift", cs.drift, true);
    kv(f, "x_sensorless", cs.x_sensorless, true);
    kv(f, "balances", cs.balances, true);
    kv(f, "warmup_start_s", cs.warmup_start, true);
    kv(f, "warmup_s", cs.warmup_s, true);
    kv(f, "warmup_J", cs.warmup_J, true);
    kv(f, "warmup_from_K", cs.warmup_from_K, true);
    kv(f, "warmup_to_K", cs.warmup_to_K, false);
    if (k == ddh_drive_count(m) - 1) {
      fputs("}", f);
    }
  }
  fputs("},\n  \"solver\": {", f);
  kv(f, "method", s.method, true);
  fprintf(f, "\"integrator\": \"%s\", ", ddh_method_name(s.method));
  kv(f, "rtol", d->rtol, true);
  kv(f, "fixed_step_s", s.fixed_step, true);
  kv(f, "steps", (double)s.steps, true);
  kv(f, "rhs_evals", (double)(s.rhs_evals + s.lin_rhs_evals), true);
  kv(f, "jac_evals", (double)s.jac_evals, true);
  kv(f, "err_test_fails", (double)s.err_test_fails, true);
  kv(f, "nonlin_fails", (double)s.nonlin_fails, true);
  kv(f, "events", (double)s.events, true);
  kv(f, "reinits", (double)s.reinits, true);
  kv(f, "wall_s", s.wall_s, false);
  fputs("}\n}\n", f);
  if (c) {
    uselocale(old);
    freelocale(c);
  }
  return ferror(f) ? DDH_ERR_IO : DDH_OK;
}

char *ddh_summary_json_string(const ddh_model *m, ddh_data *d) {
  char *s = NULL;
  size_t n = 0;
  FILE *f = open_memstream(&s, &n);
  if (!f) {
    return NULL;
  }
  ddh_status st = ddh_summary_json(m, d, f);
  if (fclose(f) != 0 || st) {
    free(s);
    return NULL;
  }
  return s;
}

void ddh_free(void *p) {
  free(p);
}
