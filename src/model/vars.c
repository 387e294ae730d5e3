/* vars.c - the variables a model offers to co-simulation (FMI), in a fixed order that is
 * its value references: 0 time; the inputs; the outputs (every output channel, then the
 * energy ledger's totals); the parameters (every real parameter of the fluid, environment,
 * nodes, components and controller that has a value). Built from the compiled model and
 * the parameter tables, so that the exporter's modelDescription.xml and the FMU's binary
 * agree by construction. Every name is one variable's: a parameter an input of the same
 * name sets (a dc_load's current: given, and settable) is that input, and an output that
 * an input or a parameter names too (an ls_pump's margin, set and measured) takes its CSV
 * column's name, with the unit (pump.margin_Pa); test_components' test_fmu_variable_names. */
#define _POSIX_C_SOURCE 200809L
#include "internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const energy_names[] = {"electrical_in", "regenerated", "shaft", "hydraulic",
                                           "potential_change", "stored_change", "boundary",
                                           "losses", "residual"};
static const char *const energy_docs[] = {
    "energy drawn from the DC bus",       "energy returned to the DC bus",
    "net work of the motors on their shafts", "net hydraulic work on the pistons",
    "change of the loads' potential energy", "change of all stored energy",
    "energy across the boundary: into tanks, as work on external forces and mass", "sum of all losses",
    "ledger residual (in - out - stored)"};

double ddh_var_energy(const ddh_energy *e, int k) {
  const double v[] = {e->electrical_in,    e->regenerated,   e->shaft,
                      e->hydraulic,        e->potential_change, e->stored_change,
                      e->boundary,         e->losses,        e->residual};
  return k >= 0 && k < DDH_VAR_NENERGY ? v[k] : NAN;
}

typedef struct builder {
  ddh_var *v;
  int n, cap;
} builder;

static ddh_var *add(builder *b) {
  if (b->n == b->cap) {
    int cap = b->cap ? 2 * b->cap : 128;
    ddh_var *nv = realloc(b->v, (size_t)cap * sizeof *nv);
    if (!nv) {
      return NULL;
    }
    b->v = nv;
    b->cap = cap;
  }
  ddh_var *v = &b->v[b->n++];
  memset(v, 0, sizeof *v);
  v->lo = -INFINITY;
  v->hi = INFINITY;
  v->index = -1;
  return v;
}

/* given: which parameters the model file gave (NULL: all count as given); one it did not
 * give whose table default is NaN was derived from others: a calculated parameter */
static int params_of(builder *b, const ddh_model *m, const char *owner, const ddh_param *tab,
                     int n, const void *base, const unsigned char *given) {
  for (int i = 0; i < n; i++) {
    const ddh_param *p = &tab[i];
    if (p->kind != P_REAL) {
      continue;
    }
    double v = *(const double *)((const char *)base + p->off);
    if (!isfinite(v)) {
      continue; /* optional and not given: nothing to offer */
    }
    ddh_var *x = add(b);
    if (!x) {
      return -1;
    }
    x->kind = DDH_VAR_PARAM;
    snprintf(x->name, sizeof x->name, "%s.%s", owner, p->name);
    snprintf(x->unit, sizeof x->unit, "%s", p->si);
    x->doc = p->doc;
    x->start = v;
    x->lo = p->lo;
    x->hi = p->hi;
    x->lo_open = (p->flags & PF_LOX) != 0;
    x->hi_open = (p->flags & PF_HIX) != 0;
    x->calculated = given && !given[i] && isnan(p->def);
  }
  (void)m;
  return 0;
}

static int by_name(const void *a, const void *b) {
  return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* whether sorted names[n] holds s */
static bool named(const char *const *names, int n, const char *s) {
  return n > 0 && bsearch(&s, names, (size_t)n, sizeof *names, by_name) != NULL;
}

/* each name one variable's (the file's comment): the count kept, -1 out of memory */
static int unique_names(const ddh_model *m, builder *b) {
  const char **in = malloc(((size_t)b->n + 1) * sizeof *in);
  if (!in) {
    return -1;
  }
  int nin = 0;
  for (int i = 0; i < b->n; i++) {
    if (b->v[i].kind == DDH_VAR_INPUT) {
      in[nin++] = b->v[i].name;
    }
  }
  qsort(in, (size_t)nin, sizeof *in, by_name);
  int kept = 0; /* (the inputs come first: dropping a parameter never moves one) */
  for (int i = 0; i < b->n; i++) { /* the parameters an input sets */
    if (!(b->v[i].kind == DDH_VAR_PARAM && named(in, nin, b->v[i].name))) {
      b->v[kept++] = b->v[i];
    }
  }
  b->n = kept;
  const char **taken = malloc(((size_t)b->n + 1) * sizeof *taken);
  if (!taken) {
    free(in);
    return -1;
  }
  int nt = 0;
  for (int i = 0; i < b->n; i++) {
    if (b->v[i].kind == DDH_VAR_INPUT || b->v[i].kind == DDH_VAR_PARAM) {
      taken[nt++] = b->v[i].name;
    }
  }
  qsort(taken, (size_t)nt, sizeof *taken, by_name);
  for (int i = 0; i < b->n; i++) { /* outputs named as an input or a parameter: as columns */
    ddh_var *v = &b->v[i];
    if (v->kind == DDH_VAR_OUTPUT && named(taken, nt, v->name)) {
      snprintf(v->name, sizeof v->name, "%s", m->yname[v->index]);
    }
  }
  free(taken);
  free(in);
  return b->n;
}

int ddh_vars_build(const ddh_model *m, bool with_ctrl, ddh_var **out) {
  builder b = {0};
  *out = NULL;
  ddh_var *v = add(&b);
  if (!v) {
    return -1;
  }
  v->kind = DDH_VAR_TIME;
  snprintf(v->name, sizeof v->name, "time");
  snprintf(v->unit, sizeof v->unit, "s");
  v->doc = "simulation time";
  /* inputs */
  /* the components' inputs that are variables: the drives' set-points first, then the
   * open-loop inputs, then the others, each pass in component order */
  for (int pass = 0; pass < 3; pass++) {
    const int want = pass == 0 ? DDH_IN_DRIVE : (pass == 1 ? DDH_IN_OPEN_LOOP : 0);
    for (int i = 0; i < m->ncomps; i++) {
      const ddh_comp *c = &m->comp[i];
      for (int k = 0; c->type->input_range && k < c->type->nin; k++) {
        const ddh_input *in = &c->type->in[k];
        double start, lo, hi;
        if (!in->var || (in->flags & (DDH_IN_DRIVE | DDH_IN_OPEN_LOOP)) != want ||
            (want == DDH_IN_DRIVE && !with_ctrl) || (want == DDH_IN_OPEN_LOOP && with_ctrl) ||
            !c->type->input_range(m, c, k, &start, &lo, &hi)) {
          continue;
        }
        v = add(&b);
        if (!v) {
          goto oom;
        }
        v->kind = DDH_VAR_INPUT;
        snprintf(v->name, sizeof v->name, "%s.%s", c->name, in->var);
        snprintf(v->key, sizeof v->key, "%s.%s", c->name, in->key);
        snprintf(v->unit, sizeof v->unit, "%s", in->unit);
        v->doc = in->doc;
        v->start = start;
        v->lo = lo;
        v->hi = hi;
        v->lo_open = (in->flags & DDH_IN_LO_OPEN) != 0;
        v->sampled = (in->flags & DDH_IN_SAMPLED) != 0;
      }
    }
  }
  /* outputs: the channels */
  for (int i = 0; i < m->nnodes; i++) {
    for (int k = 0; k < 2; k++) {
      v = add(&b);
      if (!v) {
        goto oom;
      }
      v->kind = DDH_VAR_OUTPUT;
      const ddh_domain *dm = &ddh_domains[m->node[i].domain];
      snprintf(v->name, sizeof v->name, "%s.%s", m->node[i].name, dm->chan[k]);
      ddh_chan_unit(dm->unit[k], v->unit, sizeof v->unit);
      v->doc = dm->doc[k];
      v->index = k ? m->nnodes + i : i;
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    for (int j = 0; j < c->type->ny; j++) {
      v = add(&b);
      if (!v) {
        goto oom;
      }
      v->kind = DDH_VAR_OUTPUT;
      snprintf(v->name, sizeof v->name, "%s.%s", c->name, c->type->y[j].name);
      ddh_chan_unit(c->type->y[j].unit, v->unit, sizeof v->unit);
      v->doc = c->type->y[j].doc;
      v->index = c->y + j;
    }
  }
  for (int k = 0; k < DDH_VAR_NENERGY; k++) {
    v = add(&b);
    if (!v) {
      goto oom;
    }
    v->kind = DDH_VAR_ENERGY;
    snprintf(v->name, sizeof v->name, "energy.%s", energy_names[k]);
    snprintf(v->unit, sizeof v->unit, "J");
    v->doc = energy_docs[k];
    v->index = k;
  }
  /* parameters */
  if (params_of(&b, m, "fluid", ddh_fluid_params, ddh_fluid_nparams, &m->fluid, NULL) ||
      params_of(&b, m, "environment", ddh_env_params, ddh_env_nparams, &m->env, NULL)) {
    goto oom;
  }
  for (int i = 0; i < m->nnodes; i++) {
    if (params_of(&b, m, m->node[i].name, ddh_node_params, ddh_node_nparams, &m->node[i],
                  m->node[i].given)) {
      goto oom;
    }
  }
  for (int i = 0; i < m->ncomps; i++) {
    const ddh_comp *c = &m->comp[i];
    if (params_of(&b, m, c->name, c->type->par, c->type->npar, &c->u, c->given)) {
      goto oom;
    }
  }
  int n = unique_names(m, &b);
  if (n < 0) {
    goto oom;
  }
  *out = b.v;
  return n;
oom:
  free(b.v);
  return -1;
}
