/* sparsity.c - the structure of the Jacobian df/dx, from the netlist: which states can
 * influence which derivatives, the column groups that finite differences can perturb
 * together (Curtis, Powell and Reid 1974), and the independent blocks (connected parts of
 * the circuit) that the Newton matrix factors one by one. A machine of N independent zones
 * then costs N times one zone, not N^3.
 * A component couples its own states with the states of the nodes on its ports and,
 * through its shaft and load references, with everything those components couple (a pump
 * on a gearbox sees the motor's speed); a component's post pass reads its nodes' pressure
 * derivatives, so its rows take theirs. The pattern is a superset of the true one;
 * test_solver checks it against dense finite differences on the shipped models. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

/* mark in `set` the states component ci touches, following references (depth-bounded) */
static void touch(const ddh_model *m, int ci, unsigned char *set, int depth) {
  const ddh_comp *c = &m->comp[ci];
  for (int k = 0; k < c->type->nx; k++) {
    set[c->x + k] = 1;
  }
  if (depth > 8) {
    return;
  }
  for (int k = 0; k < c->type->npar; k++) {
    const ddh_param *p = &c->type->par[k];
    if (p->kind != P_NODE && p->kind != P_SHAFT && p->kind != P_LOAD && p->kind != P_COMP) {
      continue;
    }
    int idx = *(const int *)((const char *)&c->u + p->off);
    if (idx < 0) {
      continue;
    }
    if (p->kind == P_NODE) {
      if (idx < m->nnodes && m->node[idx].x >= 0) {
        set[m->node[idx].x] = 1;
      }
    } else if (idx < m->ncomps && idx != ci) {
      touch(m, idx, set, depth + 1);
    }
  }
}

static int find(int *parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

ddh_status ddh_model_sparsity(ddh_model *m, ddh_error *err) {
  const int n = m->nx;
  ddh_jstruct *js = &m->jac;
  memset(js, 0, sizeof *js);
  if (n == 0) {
    return DDH_OK;
  }
  /* the dense boolean pattern first (n^2 bytes: 100 zones of 10 states are 1 MB, at
   * compile only), then compressed by columns */
  unsigned char *pat = calloc((size_t)n * (size_t)n, 1);
  unsigned char *set = calloc((size_t)n, 1);
  int *list = malloc((size_t)n * sizeof *list);
  int *parent = malloc((size_t)n * sizeof *parent);
  js->colptr = malloc((size_t)(n + 1) * sizeof *js->colptr);
  js->group = malloc((size_t)n * sizeof *js->group);
  js->block_of = malloc((size_t)n * sizeof *js->block_of);
  js->pos = malloc((size_t)n * sizeof *js->pos);
  js->bstate = malloc((size_t)n * sizeof *js->bstate);
  js->bstart = malloc((size_t)(n + 1) * sizeof *js->bstart);
  js->boff = malloc((size_t)(n + 1) * sizeof *js->boff);
  ddh_status st = DDH_OK;
  if (!pat || !set || !list || !parent || !js->colptr || !js->group || !js->block_of || !js->pos ||
      !js->bstate || !js->bstart || !js->boff) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (int i = 0; i < n; i++) {
    pat[(size_t)i * (size_t)n + (size_t)i] = 1;
    parent[i] = i;
  }
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_ctype *t = m->comp[ci].type;
    if (!t->pre && !t->eval && !t->post) {
      continue; /* no part in the derivatives (a drive acts between samples only) */
    }
    memset(set, 0, (size_t)n);
    touch(m, ci, set, 0);
    int k = 0;
    for (int i = 0; i < n; i++) {
      if (set[i]) {
        list[k++] = i;
      }
    }
    for (int a = 0; a < k; a++) {
      for (int b = 0; b < k; b++) {
        pat[(size_t)list[a] * (size_t)n + (size_t)list[b]] = 1;
      }
      int ra = find(parent, list[a]), r0 = find(parent, list[0]);
      if (ra != r0) {
        parent[ra] = r0;
      }
    }
  }
  /* a component with a post pass (an accumulator's oil flow is its node's dp/dt times its
   * capacitance) reads the derivatives of its nodes: its rows take their rows */
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_comp *c = &m->comp[ci];
    if (!c->type->post || c->type->nx == 0) {
      continue;
    }
    for (int k = 0; k < c->type->npar; k++) {
      const ddh_param *p = &c->type->par[k];
      int idx = p->kind == P_NODE ? *(const int *)((const char *)&c->u + p->off) : -1;
      int xn = idx >= 0 && idx < m->nnodes ? m->node[idx].x : -1;
      for (int s = 0; xn >= 0 && s < c->type->nx; s++) {
        unsigned char *row = pat + (size_t)(c->x + s) * (size_t)n;
        const unsigned char *from = pat + (size_t)xn * (size_t)n;
        for (int j = 0; j < n; j++) {
          row[j] |= from[j];
        }
      }
    }
  }
  /* compressed columns */
  int nnz = 0;
  for (int j = 0; j < n; j++) {
    for (int i = 0; i < n; i++) {
      nnz += pat[(size_t)i * (size_t)n + (size_t)j];
    }
  }
  js->rowidx = malloc((size_t)nnz * sizeof *js->rowidx);
  if (!js->rowidx) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  js->nnz = 0;
  for (int j = 0; j < n; j++) {
    js->colptr[j] = js->nnz;
    for (int i = 0; i < n; i++) {
      if (pat[(size_t)i * (size_t)n + (size_t)j]) {
        js->rowidx[js->nnz++] = i;
      }
    }
  }
  js->colptr[n] = js->nnz;
  /* column groups, greedy in state order: a column joins the first group none of whose
   * columns shares a row with it (rows used by a group are marked in a per-group stamp) */
  int *stamp = malloc((size_t)n * (size_t)n * sizeof *stamp);
  if (!stamp) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  memset(stamp, 0, (size_t)n * (size_t)n * sizeof *stamp);
  js->ngroups = 0;
  for (int j = 0; j < n; j++) {
    int g = 0;
    for (;; g++) {
      bool free_rows = true;
      for (int z = js->colptr[j]; z < js->colptr[j + 1] && free_rows; z++) {
        free_rows = !stamp[(size_t)g * (size_t)n + (size_t)js->rowidx[z]];
      }
      if (free_rows) {
        break;
      }
    }
    js->group[j] = g;
    for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
      stamp[(size_t)g * (size_t)n + (size_t)js->rowidx[z]] = 1;
    }
    if (g + 1 > js->ngroups) {
      js->ngroups = g + 1;
    }
  }
  free(stamp);
  /* blocks: the connected parts, numbered by their first state; states in order within */
  js->nblocks = 0;
  for (int i = 0; i < n; i++) {
    js->block_of[i] = -1;
  }
  for (int i = 0; i < n; i++) {
    int r = find(parent, i);
    if (js->block_of[r] < 0) {
      js->block_of[r] = js->nblocks++;
    }
    js->block_of[i] = js->block_of[r];
  }
  int at = 0;
  js->maxblock = 0;
  for (int b = 0; b < js->nblocks; b++) {
    js->bstart[b] = at;
    for (int i = 0; i < n; i++) {
      if (js->block_of[i] == b) {
        js->pos[i] = at - js->bstart[b];
        js->bstate[at++] = i;
      }
    }
    int size = at - js->bstart[b];
    js->maxblock = size > js->maxblock ? size : js->maxblock;
  }
  js->bstart[js->nblocks] = at;
  js->boff[0] = 0;
  for (int b = 0; b < js->nblocks; b++) {
    int size = js->bstart[b + 1] - js->bstart[b];
    js->boff[b + 1] = js->boff[b] + size * size;
  }
done:
  free(pat);
  free(set);
  free(list);
  free(parent);
  return st;
}

void ddh_jstruct_free(ddh_jstruct *js) {
  free(js->colptr);
  free(js->rowidx);
  free(js->group);
  free(js->block_of);
  free(js->pos);
  free(js->bstate);
  free(js->bstart);
  free(js->boff);
  memset(js, 0, sizeof *js);
}
