/* sweep.c - one point of a design sweep: the base spec with the point's overrides,
 * compiled and run; the summary figures a sweep tabulates. */
#include "sim/data.h"

#include <stdlib.h>
#include <string.h>

typedef struct track {
  int col;
  double max;
} track;

static int on_sample(void *user, double t, const double *y, int ny) {
  (void)t;
  (void)ny;
  track *k = user;
  if (k->col >= 0 && y[k->col] > k->max) {
    k->max = y[k->col];
  }
  return 0;
}

void ddh_sweep_result_free(ddh_sweep_result *r) {
  if (r) {
    free(r->p_min);
    free(r->p_max);
    r->p_min = r->p_max = NULL;
    r->nnodes = 0;
  }
}

void ddh_sweep_point(ddh_spec *spec, const char *const *sets, int nsets, ddh_sweep_result *r) {
  ddh_sweep_point_cylinder(spec, sets, nsets, NULL, r);
}

void ddh_sweep_point_cylinder(ddh_spec *spec, const char *const *sets, int nsets,
                              const char *cylinder, ddh_sweep_result *r) {
  ddh_sweep_result_free(r);
  memset(r, 0, sizeof *r);
  ddh_error err = {0};
  ddh_model *m = NULL;
  ddh_data *d = NULL;
  ddh_status st = DDH_OK;
  for (int i = 0; i < nsets && !st; i++) {
    st = ddh_spec_set(spec, sets[i], &err);
  }
  if (!st) {
    st = ddh_model_compile(spec, &m, &err);
  }
  if (!st) {
    r->p_min = malloc(((size_t)m->nnodes + 1) * sizeof *r->p_min);
    r->p_max = malloc(((size_t)m->nnodes + 1) * sizeof *r->p_max);
    if (!r->p_min || !r->p_max) {
      st = ddh_fail(&err, DDH_ERR_NOMEM, "out of memory");
    }
  }
  if (!st) {
    st = ddh_data_create(m, &d, &err);
  }
  track k = {-1, -INFINITY};
  int cyl = -1;
  for (int i = 0; !st && i < m->ncomps && cyl < 0; i++) {
    if ((m->comp[i].type->roles & DDH_ROLE_CYLINDER) &&
        (!cylinder || strcmp(m->comp[i].name, cylinder) == 0)) {
      cyl = i;
      k.col = m->comp[i].y;
    }
  }
  if (!st && cylinder && cyl < 0) {
    st = ddh_fail(&err, DDH_ERR_KEY, "%s: \"%s\" is not a cylinder of the model", m->path,
                  cylinder);
  }
  if (!st) {
    st = ddh_simulate(m, d, NULL, on_sample, &k, &err);
  }
  if (st) {
    snprintf(r->error, sizeof r->error, "%s", err.msg);
  } else {
    r->ok = 1;
    r->nnodes = m->nnodes;
    for (int i = 0; i < m->nnodes; i++) {
      ddh_node_stats(m, d, i, &r->p_min[i], &r->p_max[i], NULL, NULL);
    }
    r->final_position = cyl >= 0 ? d->x[m->comp[cyl].x + DDH_CYL_POSITION] : NAN;
    r->max_position = k.max;
    ddh_energy_get(m, d, &r->energy);
    ddh_solver_stats s;
    ddh_solver_stats_get(d, &s);
    r->steps = s.steps;
    r->wall_s = s.wall_s;
  }
  ddh_data_free(d);
  ddh_model_free(m);
}
