/* sparsity.c - the structure of the Jacobian df/dx, from the netlist: which states can
 * influence which derivatives, the column groups that finite differences can perturb
 * together (Curtis, Powell and Reid 1974), and the independent blocks (connected parts of
 * the circuit) that the Newton matrix factors one by one. A machine of N independent zones
 * then costs N times one zone, not N^3. Thermal states make blocks of their own: their
 * coupling with the rest is slow and weak (a loss heats a node of kJ/K, a temperature moves
 * a viscosity), so the Newton matrix leaves it out; the Jacobian and its column groups keep
 * it, and Newton's iteration converges on the full equations all the same.
 * A component couples its own states with the states of the nodes on its ports (a driven
 * shaft's: its source's, so a pump behind a gearbox sees the motor's shaft) and, through its
 * load and component references, with everything those components couple; a component's
 * post pass reads its nodes' pressure
 * derivatives, so its rows take theirs; a hydraulic node's oil at a thermal node's
 * temperature brings that node's state (the viscosity), and with the fluid's thermal
 * expansion the thermal node's whole row (its dT/dt). The pattern is a superset of the true one;
 * test_solver checks it against dense finite differences on the shipped models. Building
 * it is linear in the number of entries (lists and counting sorts, no n x n array), so a
 * model of thousands of states compiles in milliseconds. */
#include "internal.h"

#include <stdlib.h>
#include <string.h>

/* the states component ci touches, following references (depth-bounded), appended to
 * list once each (stamp[i] == mark: already there) */
static void touch(const ddh_model *m, int ci, int *stamp, int mark, int *list, int *k,
                  int depth) {
  const ddh_comp *c = &m->comp[ci];
  for (int s = 0; s < c->nx; s++) {
    if (stamp[c->x + s] != mark) {
      stamp[c->x + s] = mark;
      list[(*k)++] = c->x + s;
    }
  }
  int xh = c->heat >= 0 ? m->node[c->heat].x : -1; /* its losses heat that node */
  if (depth == 0 && xh >= 0 && stamp[xh] != mark) {
    stamp[xh] = mark;
    list[(*k)++] = xh;
  }
  if (depth > 8) {
    return;
  }
  for (int q = 0; q < c->type->npar; q++) {
    const ddh_param *p = &c->type->par[q];
    int idx = ddh_comp_ref(c, p);
    if (idx < 0) {
      continue;
    }
    if (p->kind == P_NODE || p->kind == P_SHAFT) {
      while (idx < m->nnodes && m->node[idx].kin_from >= 0) {
        idx = m->node[idx].kin_from; /* a driven shaft turns with its source */
      }
      int xn = idx < m->nnodes ? m->node[idx].x : -1;
      if (xn >= 0 && stamp[xn] != mark) {
        stamp[xn] = mark;
        list[(*k)++] = xn;
      }
      /* the oil there has a thermal node's temperature: its viscosity */
      int th = idx < m->nnodes && m->node[idx].domain == DDH_DOMAIN_HYDRAULIC
                   ? m->node[idx].thermal
                   : -1;
      int xt = th >= 0 ? m->node[th].x : -1;
      if (xt >= 0 && stamp[xt] != mark) {
        stamp[xt] = mark;
        list[(*k)++] = xt;
      }
    } else if (idx < m->ncomps && idx != ci) {
      touch(m, idx, stamp, mark, list, k, depth + 1);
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

/* a growing list of (row, column) entries */
typedef struct pairs {
  int *r, *c;
  size_t n, cap;
  bool failed;
} pairs;

static void add(pairs *p, int r, int c) {
  if (p->n == p->cap) {
    size_t cap = p->cap ? 2 * p->cap : 1024;
    int *nr = realloc(p->r, cap * sizeof *nr);
    if (nr) {
      p->r = nr;
    }
    int *nc = nr ? realloc(p->c, cap * sizeof *nc) : NULL;
    if (!nr || !nc) {
      p->failed = true;
      return;
    }
    p->c = nc;
    p->cap = cap;
  }
  p->r[p->n] = r;
  p->c[p->n++] = c;
}

/* entries grouped by `key` (rows or columns), each group sorted by the other index and
 * without duplicates: ptr[n + 1], idx[nnz] (counting sorts, linear in the entries) */
static bool compress(const pairs *p, int n, bool by_row, int **ptr_out, int **idx_out, int *nnz) {
  const int *key = by_row ? p->r : p->c, *other = by_row ? p->c : p->r;
  int *ptr = calloc((size_t)n + 1, sizeof *ptr), *tmp = malloc((p->n + 1) * sizeof *tmp);
  int *optr = calloc((size_t)n + 1, sizeof *optr), *byo = malloc((p->n + 1) * sizeof *byo);
  int *seen = malloc(((size_t)n + 1) * sizeof *seen);
  if (!ptr || !tmp || !optr || !byo || !seen) {
    free(ptr);
    free(tmp);
    free(optr);
    free(byo);
    free(seen);
    return false;
  }
  /* first by the other index, then (stably) by the key: each group comes out sorted */
  for (size_t z = 0; z < p->n; z++) {
    optr[other[z] + 1]++;
  }
  for (int i = 0; i < n; i++) {
    optr[i + 1] += optr[i];
  }
  for (size_t z = 0; z < p->n; z++) {
    byo[optr[other[z]]++] = (int)z;
  }
  for (size_t z = 0; z < p->n; z++) {
    ptr[key[z] + 1]++;
  }
  for (int i = 0; i < n; i++) {
    ptr[i + 1] += ptr[i];
  }
  int *fill = optr; /* reused: the next free slot of each key */
  memcpy(fill, ptr, (size_t)n * sizeof *fill);
  for (size_t q = 0; q < p->n; q++) {
    int z = byo[q];
    tmp[fill[key[z]]++] = other[z];
  }
  /* duplicates out */
  for (int i = 0; i < n; i++) {
    seen[i] = -1;
  }
  int w = 0;
  for (int g = 0; g < n; g++) {
    int start = w;
    for (int z = ptr[g]; z < ptr[g + 1]; z++) {
      if (seen[tmp[z]] != g) {
        seen[tmp[z]] = g;
        tmp[w++] = tmp[z];
      }
    }
    ptr[g] = start;
  }
  ptr[n] = w;
  free(optr);
  free(byo);
  free(seen);
  *ptr_out = ptr;
  *idx_out = tmp;
  *nnz = w;
  return true;
}

ddh_status ddh_model_sparsity(ddh_model *m, ddh_error *err) {
  const int n = m->nx;
  ddh_jstruct *js = &m->jac;
  memset(js, 0, sizeof *js);
  if (n == 0) {
    return DDH_OK;
  }
  /* the pattern as a list of entries: a clique per component, the diagonal; then sorted
   * into rows and columns. Linear in the entries, never n^2. */
  pairs pp = {0};
  int *stamp = malloc((size_t)n * sizeof *stamp);
  int *list = malloc((size_t)n * sizeof *list);
  int *parent = malloc((size_t)n * sizeof *parent);
  unsigned char *thermal = calloc((size_t)n + 1, 1); /* 1: a thermal node's temperature */
  int *rowptr = NULL, *colidx = NULL, *forbid = NULL, *bcount = NULL;
  js->colptr = NULL;
  js->rowidx = NULL;
  js->group = malloc((size_t)n * sizeof *js->group);
  js->block_of = malloc((size_t)n * sizeof *js->block_of);
  js->pos = malloc((size_t)n * sizeof *js->pos);
  js->bstate = malloc((size_t)n * sizeof *js->bstate);
  js->bstart = malloc((size_t)(n + 1) * sizeof *js->bstart);
  js->boff = malloc((size_t)(n + 1) * sizeof *js->boff);
  ddh_status st = DDH_OK;
  if (!stamp || !list || !parent || !thermal || !js->group || !js->block_of || !js->pos ||
      !js->bstate || !js->bstart || !js->boff) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (int i = 0; i < m->nnodes; i++) {
    if (m->node[i].domain == DDH_DOMAIN_THERMAL && m->node[i].x >= 0) {
      thermal[m->node[i].x] = 1;
    }
  }
  for (int i = 0; i < n; i++) {
    add(&pp, i, i);
    parent[i] = i;
    stamp[i] = -1;
  }
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_ctype *t = m->comp[ci].type;
    if (!t->pre && !t->eval && !t->post) {
      continue; /* no part in the derivatives (a drive acts between samples only) */
    }
    int k = 0;
    touch(m, ci, stamp, ci, list, &k, 0);
    /* one block of what it touches, but the thermal states apart: their coupling with
     * the rest (losses into heat, a temperature into a viscosity) is slow and weak, and
     * the Newton matrix leaves it out (the Jacobian keeps it) */
    int first[2] = {-1, -1};
    for (int a = 0; a < k; a++) {
      int cls = thermal[list[a]];
      first[cls] = first[cls] < 0 ? list[a] : first[cls];
    }
    for (int a = 0; a < k; a++) {
      for (int b = 0; b < k; b++) {
        add(&pp, list[a], list[b]);
      }
      int ra = find(parent, list[a]), r0 = find(parent, first[thermal[list[a]]]);
      if (ra != r0) {
        parent[ra] = r0;
      }
    }
  }
  if (pp.failed || !compress(&pp, n, true, &rowptr, &colidx, &js->nnz)) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  /* with the fluid's thermal expansion a hydraulic node's dp/dt takes its oil's dT/dt: its
   * row takes the row of that thermal node (before the post passes take the nodes' rows) */
  if (m->fluid.thermal_props) {
    for (int i = 0; i < m->nnodes; i++) {
      const ddh_node *nd = &m->node[i];
      int xi = nd->x;
      int xt = nd->domain == DDH_DOMAIN_HYDRAULIC && nd->thermal >= 0 ? m->node[nd->thermal].x : -1;
      for (int z = xi >= 0 && xt >= 0 ? rowptr[xt] : 0; xi >= 0 && xt >= 0 && z < rowptr[xt + 1];
           z++) {
        add(&pp, xi, colidx[z]);
      }
    }
    free(rowptr);
    free(colidx);
    rowptr = colidx = NULL;
    if (pp.failed || !compress(&pp, n, true, &rowptr, &colidx, &js->nnz)) {
      st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
      goto done;
    }
  }
  /* a component with a post pass (an accumulator's oil flow is its node's dp/dt times its
   * capacitance) reads the derivatives of its nodes: its rows take their rows, and so does
   * the row of the thermal node its losses heat */
  for (int ci = 0; ci < m->ncomps; ci++) {
    const ddh_comp *c = &m->comp[ci];
    int xh = c->heat >= 0 ? m->node[c->heat].x : -1;
    if (!c->type->post || (c->nx == 0 && xh < 0)) {
      continue;
    }
    for (int q = 0; q < c->type->npar; q++) {
      const ddh_param *p = &c->type->par[q];
      int idx = p->kind == P_NODE ? *(const int *)((const char *)&c->u + p->off) : -1;
      int xn = idx >= 0 && idx < m->nnodes ? m->node[idx].x : -1;
      for (int s = 0; xn >= 0 && s <= c->nx; s++) {
        int row = s < c->nx ? c->x + s : xh;
        for (int z = row >= 0 ? rowptr[xn] : 0; row >= 0 && z < rowptr[xn + 1]; z++) {
          add(&pp, row, colidx[z]);
        }
      }
    }
  }
  free(rowptr);
  free(colidx);
  rowptr = colidx = NULL;
  if (pp.failed || !compress(&pp, n, true, &rowptr, &colidx, &js->nnz) ||
      !compress(&pp, n, false, &js->colptr, &js->rowidx, &js->nnz)) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  /* column groups, greedy in state order: a column joins the first group none of whose
   * columns shares a row with it (the groups of the columns already placed that share a
   * row with it are forbidden) */
  forbid = malloc((size_t)n * sizeof *forbid);
  if (!forbid) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (int g = 0; g < n; g++) {
    forbid[g] = -1;
  }
  js->ngroups = 0;
  for (int j = 0; j < n; j++) {
    for (int z = js->colptr[j]; z < js->colptr[j + 1]; z++) {
      int i = js->rowidx[z];
      for (int y = rowptr[i]; y < rowptr[i + 1]; y++) {
        if (colidx[y] < j) {
          forbid[js->group[colidx[y]]] = j;
        }
      }
    }
    int g = 0;
    while (forbid[g] == j) {
      g++;
    }
    js->group[j] = g;
    if (g + 1 > js->ngroups) {
      js->ngroups = g + 1;
    }
  }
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
  bcount = calloc((size_t)js->nblocks + 1, sizeof *bcount);
  if (!bcount) {
    st = ddh_fail(err, DDH_ERR_NOMEM, "out of memory");
    goto done;
  }
  for (int i = 0; i < n; i++) {
    bcount[js->block_of[i] + 1]++;
  }
  js->maxblock = 0;
  for (int b = 0; b < js->nblocks; b++) {
    js->bstart[b] = bcount[b];
    bcount[b + 1] += bcount[b];
    int size = bcount[b + 1] - bcount[b];
    js->maxblock = size > js->maxblock ? size : js->maxblock;
  }
  js->bstart[js->nblocks] = n;
  for (int i = 0; i < n; i++) {
    int b = js->block_of[i];
    js->pos[i] = bcount[b] - js->bstart[b];
    js->bstate[bcount[b]++] = i;
  }
  js->boff[0] = 0;
  for (int b = 0; b < js->nblocks; b++) {
    int size = js->bstart[b + 1] - js->bstart[b];
    js->boff[b + 1] = js->boff[b] + size * size;
  }
  js->in_order = true;
  for (int i = 0; i < n; i++) {
    js->in_order = js->in_order && js->bstate[i] == i;
  }
done:
  free(pp.r);
  free(pp.c);
  free(stamp);
  free(list);
  free(parent);
  free(thermal);
  free(rowptr);
  free(colidx);
  free(forbid);
  free(bcount);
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
