/* size.c - the DDH design assistant. For a model's cylinder, load and motor and a pump
 * catalog: R_A; pump pairs on one shaft ranked by |R_Q - R_A| (within both pumps' speed
 * ranges first); the accumulators that take the stroke's volume balance within pressure
 * bands (polytropic gas, precharge 0.9 p_lo); the lifting pressure, torque and speed against
 * the pumps' and the motor's limits; a verdict. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <libfyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

double ddh_accumulator_volume(double dv, double p0, double p_lo, double p_hi, double n) {
  return dv / (pow(p0 / p_lo, 1.0 / n) - pow(p0 / p_hi, 1.0 / n));
}

static void quiet(struct fy_diag *diag, void *user, const char *buf, size_t len) {
  (void)diag;
  (void)user;
  (void)buf;
  (void)len;
}

static const struct {
  const char *key, *si;
  bool angle;
  size_t off;
} fields[] = {
    {"displacement", "m3/rad", true, offsetof(ddh_catalog_pump, displacement)},
    {"min_speed", "rad/s", true, offsetof(ddh_catalog_pump, min_speed)},
    {"max_speed", "rad/s", true, offsetof(ddh_catalog_pump, max_speed)},
    {"max_pressure", "Pa", false, offsetof(ddh_catalog_pump, max_pressure)},
    {"drain_limit", "Pa", false, offsetof(ddh_catalog_pump, drain_limit)},
};
#define NFIELDS ((int)(sizeof fields / sizeof fields[0]))

ddh_status ddh_catalog_load(const char *path, ddh_catalog_pump **out, int *n, ddh_error *err) {
  *out = NULL;
  *n = 0;
  char *yaml = NULL;
  ddh_status chk = ddh_yaml_read(path, "pump catalog", &yaml, err);
  if (chk) {
    return chk;
  }
  struct fy_diag_cfg dcfg;
  fy_diag_cfg_default(&dcfg);
  dcfg.fp = NULL;
  dcfg.output_fn = quiet;
  struct fy_diag *diag = fy_diag_create(&dcfg);
  struct fy_parse_cfg cfg = {.search_path = "", .flags = FYPCF_QUIET, .diag = diag};
  struct fy_document *doc = diag ? fy_document_build_from_string(&cfg, yaml, FY_NT) : NULL;
  struct fy_node *pumps = doc ? fy_node_by_path(fy_document_root(doc), "/pumps", FY_NT, 0) : NULL;
  ddh_status st = DDH_OK;
  if (!doc || !pumps || fy_node_get_type(pumps) != FYNT_MAPPING) {
    st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: not a pump catalog (a YAML mapping pumps: {NAME: "
                  "{series, displacement, min_speed, max_speed, max_pressure, drain_limit}})",
                  path);
  }
  ddh_units *u = NULL;
  if (!st) {
    st = ddh_units_create(&u, err);
  }
  int count = st ? 0 : fy_node_mapping_item_count(pumps);
  ddh_catalog_pump *cat = count > 0 ? calloc((size_t)count, sizeof *cat) : NULL;
  if (!st && !cat) {
    st = ddh_fail(err, DDH_ERR_SYNTAX, "%s: the catalog has no pumps", path);
  }
  void *it = NULL;
  struct fy_node_pair *pair;
  int k = 0;
  while (!st && (pair = fy_node_mapping_iterate(pumps, &it)) != NULL) {
    ddh_catalog_pump *p = &cat[k];
    size_t len = 0;
    const char *name = fy_node_get_scalar(fy_node_pair_key(pair), &len);
    snprintf(p->name, sizeof p->name, "%.*s", (int)len, name ? name : "?");
    struct fy_node *v = fy_node_pair_value(pair);
    const char *series = fy_node_mapping_lookup_scalar0_by_simple_key(v, "series", FY_NT);
    snprintf(p->series, sizeof p->series, "%s", series ? series : "");
    for (int f = 0; f < NFIELDS && !st; f++) {
      const char *text = fy_node_mapping_lookup_scalar0_by_simple_key(v, fields[f].key, FY_NT);
      double *dst = (double *)((char *)p + fields[f].off);
      char why[200];
      if (!text) {
        st = ddh_fail(err, DDH_ERR_KEY, "%s: pump %s: missing %s", path, p->name, fields[f].key);
      } else if (!ddh_units_to_si(u, text, fields[f].si, fields[f].angle, dst, why, sizeof why) ||
                 !(*dst > 0)) {
        st = ddh_fail(err, DDH_ERR_UNIT, "%s: pump %s: %s \"%s\": %s", path, p->name,
                      fields[f].key, text, *why ? why : "must be positive");
        *why = 0;
      }
    }
    k++;
  }
  ddh_units_free(u);
  if (doc) {
    fy_document_destroy(doc);
  }
  if (diag) {
    fy_diag_unref(diag);
  }
  free(yaml);
  if (st) {
    free(cat);
    return st;
  }
  *out = cat;
  *n = k;
  return DDH_OK;
}

static int cmp_pair(const void *a, const void *b) {
  const ddh_size_pair *x = a, *y = b;
  if (x->speed_ok != y->speed_ok) {
    return y->speed_ok - x->speed_ok;
  }
  return (x->mismatch > y->mismatch) - (x->mismatch < y->mismatch);
}

static const double standard_sizes[] = {0.075e-3, 0.16e-3, 0.32e-3, 0.5e-3, 0.75e-3, 1e-3, 1.4e-3,
                                        2e-3,     2.8e-3,  4e-3,    5e-3,   6.3e-3,  10e-3};

ddh_status ddh_size(const ddh_model *m, const ddh_catalog_pump *cat, int ncat,
                    const ddh_size_opts *o, ddh_size_result *r, ddh_error *err) {
  memset(r, 0, sizeof *r);
  r->best = -1;
  int ci = -1, mi = -1;
  ddh_status st = ddh_find_cylinder(m, o->cylinder, "sizing", &ci, err);
  if (st) {
    return st;
  }
  const int zone = m->zone[ci];
  r->cylinder = ci;
  /* its unit's shaft: that of a pump on its rod side (a machine's zone may hold several
   * units, joined by their load), and the motor on it; else the zone's first motor */
  int shaft = -1;
  const int rod = m->comp[ci].u.cylinder.rod;
  for (int i = 0; i < m->ncomps && shaft < 0; i++) {
    const ddh_comp *p = &m->comp[i];
    if ((p->type->roles & DDH_ROLE_PUMP) && (p->u.pump.a == rod || p->u.pump.b == rod)) {
      shaft = p->u.pump.shaft;
    }
  }
  for (int i = 0; i < m->ncomps && mi < 0; i++) {
    if ((m->comp[i].type->roles & DDH_ROLE_MOTOR) && m->comp[i].u.pmsm.shaft == shaft) {
      mi = i;
    }
  }
  for (int i = 0; i < m->ncomps && mi < 0; i++) {
    if ((m->comp[i].type->roles & DDH_ROLE_MOTOR) && ddh_comp_in_zone(m, i, zone)) {
      mi = i;
    }
  }
  /* the efficiency: as given, or its unit's pumps' datasheet value (the first that states
   * one; without a unit's shaft, the zone's), or 0.9 */
  double eta = o->eta_hm;
  for (int i = 0; isnan(eta) && i < m->ncomps; i++) {
    if ((m->comp[i].type->roles & DDH_ROLE_PUMP) &&
        (shaft >= 0 ? m->comp[i].u.pump.shaft == shaft : ddh_comp_in_zone(m, i, zone)) &&
        !isnan(m->comp[i].u.pump.eta_hm)) {
      eta = m->comp[i].u.pump.eta_hm;
    }
  }
  eta = isnan(eta) ? 0.9 : eta;
  r->eta_hm = eta;
  if (!(o->speed > 0) || !(o->a_lo > 0 && o->a_hi > o->a_lo) || !(o->b_lo > 0 && o->b_hi > o->b_lo) ||
      !(o->index >= 1) || !(eta > 0 && eta <= 1)) {
    return ddh_fail(err, DDH_ERR_ARG, "sizing: speed > 0, bands lo < hi, index >= 1, 0 < eta <= 1");
  }
  const ddh_cylinder *cy = &m->comp[ci].u.cylinder;
  r->a1 = cy->a1;
  r->a3 = cy->a3;
  r->ra = cy->a3 / cy->a1;
  r->stroke = cy->stroke;
  for (int k = 0; k <= 40; k++) {
    double f = ddh_load_force(m, ci, cy->stroke * k / 40.0);
    r->load_force = k == 0 || f > r->load_force ? f : r->load_force;
  }
  /* every pair on one shaft: P1 the larger unit on the cap side */
  ddh_size_pair all[4096];
  int np = 0;
  for (int i = 0; i < ncat; i++) {
    for (int j = 0; j < ncat && np < 4096; j++) {
      if (i == j || !(cat[j].displacement < cat[i].displacement) ||
          (o->same_series && strcmp(cat[i].series, cat[j].series) != 0)) {
        continue;
      }
      ddh_size_pair *p = &all[np++];
      p->p1 = i;
      p->p2 = j;
      p->rq = cat[j].displacement / cat[i].displacement;
      p->mismatch = fabs(p->rq - r->ra);
      p->speed = o->speed * cy->a1 / cat[i].displacement;
      double lo = fmax(cat[i].min_speed, cat[j].min_speed);
      double hi = fmin(cat[i].max_speed, cat[j].max_speed);
      p->speed_ok = p->speed >= lo && p->speed <= hi;
    }
  }
  qsort(all, (size_t)np, sizeof all[0], cmp_pair);
  r->npairs = np < DDH_SIZE_PAIRS ? np : DDH_SIZE_PAIRS;
  memcpy(r->pair, all, (size_t)r->npairs * sizeof all[0]);
  if (r->npairs == 0) {
    return ddh_fail(err, DDH_ERR_ARG, "sizing: the catalog has no two pumps of different sizes");
  }
  r->best = 0;
  const ddh_size_pair *b = &r->pair[0];
  const ddh_catalog_pump *p1 = &cat[b->p1], *p2 = &cat[b->p2];
  /* stroke volumes (ideal pumps): the rod side takes l A1 (R_A - R_Q) while lifting, line A
   * gives l A1 (1 - R_Q); both come back on lowering (l: the stroke, or the travel used) */
  const double l = o->travel > 0 ? fmin(o->travel, cy->stroke) : cy->stroke;
  r->dv_b = l * cy->a1 * fabs(r->ra - b->rq);
  r->dv_a = l * cy->a1 * (1.0 - b->rq);
  r->acc_b_precharge = 0.9 * o->b_lo;
  r->acc_a_precharge = 0.9 * o->a_lo;
  r->acc_b_volume = ddh_accumulator_volume(r->dv_b, r->acc_b_precharge, o->b_lo, o->b_hi, o->index);
  r->acc_a_volume = ddh_accumulator_volume(r->dv_a, r->acc_a_precharge, o->a_lo, o->a_hi, o->index);
  /* lifting the largest load with line A and the rod side mid-band */
  double pa = 0.5 * (o->a_lo + o->a_hi), pb = 0.5 * (o->b_lo + o->b_hi);
  double pamb = m->env.ambient_pressure;
  r->p_cap = (r->load_force + pb * cy->a3 + pamb * cy->arod) / cy->a1;
  /* per unit: a pumping unit's shaft torque is its ideal torque / eta, a motoring unit's is
   * its ideal torque * eta (P1 pumps into the cap side, P2 motors from the rod side) */
  double t1 = p1->displacement * (r->p_cap - pa), t2 = -p2->displacement * (pb - pa);
  r->torque = (t1 > 0 ? t1 / eta : t1 * eta) + (t2 > 0 ? t2 / eta : t2 * eta);
  r->motor_speed = b->speed;
  r->rated_torque = r->max_torque = r->max_speed = NAN;
  if (mi >= 0) {
    const ddh_pmsm *pm = &m->comp[mi].u.pmsm;
    r->rated_torque = pm->torque_rated;
    r->max_torque = pm->torque_max;
    r->max_speed = pm->speed_max;
  }
  /* the verdict: the first reason it fails, else the warnings */
  char *v = r->verdict;
  size_t nv = sizeof r->verdict;
  double drain = fmin(p1->drain_limit, p2->drain_limit);
  double vstd = standard_sizes[sizeof standard_sizes / sizeof standard_sizes[0] - 1];
  r->ok = 1;
  if (!b->speed_ok) {
    r->ok = 0;
    snprintf(v, nv, "no pair runs within its speed range at %.3g m/s", o->speed);
  } else if (r->p_cap > fmin(p1->max_pressure, p2->max_pressure)) {
    r->ok = 0;
    snprintf(v, nv, "lifting needs %.3g MPa, above the pumps' %.3g MPa", 1e-6 * r->p_cap,
             1e-6 * fmin(p1->max_pressure, p2->max_pressure));
  } else if (!isnan(r->max_torque) && r->torque > r->max_torque) {
    r->ok = 0;
    snprintf(v, nv, "lifting needs %.3g N m, above the motor's peak %.3g N m", r->torque,
             r->max_torque);
  } else if (!isnan(r->max_speed) && r->motor_speed > r->max_speed) {
    r->ok = 0;
    snprintf(v, nv, "the motor would turn at %.0f rpm, above its %.0f rpm",
             r->motor_speed * 30 / DDH_PI, r->max_speed * 30 / DDH_PI);
  } else if (o->a_hi - pamb > drain) {
    r->ok = 0;
    snprintf(v, nv, "line A up to %.3g MPa (gauge) is above the drain limit %.3g MPa of the "
             "pumps draining into it", 1e-6 * (o->a_hi - pamb), 1e-6 * drain);
  } else if (r->acc_b_volume > vstd || r->acc_a_volume > vstd) {
    r->ok = 0;
    snprintf(v, nv, "the accumulators would exceed %.0f L: widen the pressure bands", 1e3 * vstd);
  } else if (!isnan(r->rated_torque) && r->torque > r->rated_torque) {
    snprintf(v, nv, "ok for short duty: %.3g N m is above the motor's rated %.3g N m",
             r->torque, r->rated_torque);
  } else {
    snprintf(v, nv, "ok");
  }
  return DDH_OK;
}

double ddh_standard_accumulator(double v) {
  for (size_t i = 0; i < sizeof standard_sizes / sizeof standard_sizes[0]; i++) {
    if (standard_sizes[i] >= v) {
      return standard_sizes[i];
    }
  }
  return 0.0;
}
