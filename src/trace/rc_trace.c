/*
 * rc_trace.c -- the ray-tracing driver: options, the worker threads, the
 * per-face accumulation and the in-order assembly of the CSR arrays (see
 * rc_trace.h for the maths and rc_trace_impl.h for the raw form).
 *
 * Work split.  The faces are cut into blocks of consecutive face indices
 * (about 64k rays each, at least 8 blocks per thread).  Threads claim blocks
 * through an atomic counter; every face of a block is traced start to finish
 * by the thread that claimed it, into that thread's workspace (allocated once
 * per thread and round), and its rows are written to a buffer owned by the
 * block.  Per-face scalars (escape, its moments) go straight to the face's
 * own slot in the result.  A finished block is marked done; whichever thread
 * finishes a block appends all blocks that are done and next in face order to
 * the result's arrays, under a mutex, and keeps their emptied buffers for
 * the next blocks (their capacity persists).  So the result
 * is the same byte for byte whatever the number of threads and the order in
 * which blocks finish, and only the few blocks in flight are ever held twice.
 *
 * Per face, rays are traced in waves of RC_TRACE_WAVE: new primary rays fill
 * the wave behind the specular continuations of the previous wave; the whole
 * wave goes to Embree at once (rc_embree_intersect, in the configured mode)
 * and its hits are processed in wave order.  Hits are accumulated per face
 * into open-addressing tables keyed by the face hit, and per part into dense
 * arrays; at the end of the face both are sorted by key (LSD radix sort) and
 * emitted as CSR rows.
 */
#include "rc_trace.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../scene/rc_scene.h"
#include "rc_embree.h"
#include "rc_qmc.h"
#include "rc_trace_impl.h"

#ifndef RC_TRACE_WAVE
#define RC_TRACE_WAVE 64 /* rays handed to Embree at once */
#endif
#define RC_TRACE_MAX_RETRY 4 /* self-hit re-traces of one ray segment */
#define EMPTY_SLOT UINT32_MAX

/* ------------------------------------------------------------------------ */
/* Small utilities                                                           */

double rc_trace__now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int rc_trace__push(rc_gbuf *b, const void *src, size_t bytes) {
  if (b->n + bytes > b->cap) {
    size_t cap = b->cap ? b->cap : 256;
    while (cap < b->n + bytes) {
      cap *= 2;
    }
    char *p = rc_realloc(b->p, cap);
    if (p == NULL) {
      return 0;
    }
    b->p = p;
    b->cap = cap;
  }
  if (bytes && src) {
    memcpy(b->p + b->n, src, bytes);
  }
  b->n += bytes;
  return 1;
}

void *rc_trace__take(rc_gbuf *b) {
  void *p = b->p;
  if (b->n == 0) {
    rc_free(b->p);
    p = NULL;
  } else if (b->n < b->cap) {
    void *q = rc_realloc(b->p, b->n);
    p = q ? q : b->p;
  }
  b->p = NULL;
  b->n = b->cap = 0;
  return p;
}

void rc_trace__gfree(rc_gbuf *b) {
  rc_free(b->p);
  b->p = NULL;
  b->n = b->cap = 0;
}

int rc_trace__channel_alloc(rc_trace_channel *c, size_t nface) {
  memset(c, 0, sizeof *c);
  c->row = rc_calloc(nface + 1, sizeof *c->row);
  c->prow = rc_calloc(nface + 1, sizeof *c->prow);
  c->escape = rc_calloc(nface ? nface : 1, sizeof *c->escape);
  c->escape_var = rc_calloc(nface ? nface : 1, sizeof *c->escape_var);
  c->emom = rc_calloc(3 * (nface ? nface : 1), sizeof *c->emom);
  c->emom_var = rc_calloc(3 * (nface ? nface : 1), sizeof *c->emom_var);
  c->etorque = rc_calloc(3 * (nface ? nface : 1), sizeof *c->etorque);
  c->rmom = rc_calloc(3 * (nface ? nface : 1), sizeof *c->rmom);
  c->rtorque = rc_calloc(3 * (nface ? nface : 1), sizeof *c->rtorque);
  if (!c->row || !c->prow || !c->escape || !c->escape_var || !c->emom || !c->emom_var ||
      !c->etorque || !c->rmom || !c->rtorque) {
    rc_trace__channel_free(c);
    return 0;
  }
  return 1;
}

int rc_trace__channel_alloc_groups(rc_trace_channel *c, size_t nface, int groups) {
  size_t g = (size_t)groups, n = nface ? nface : 1;
  c->besc = rc_calloc(g * n, sizeof *c->besc);
  c->bemom = rc_calloc(3 * g * n, sizeof *c->bemom);
  c->betor = rc_calloc(3 * g * n, sizeof *c->betor);
  return c->besc && c->bemom && c->betor;
}

void rc_trace__channel_free(rc_trace_channel *c) {
  rc_free(c->row);
  rc_free(c->col);
  rc_free(c->val);
  rc_free(c->fmom);
  rc_free(c->escape);
  rc_free(c->escape_var);
  rc_free(c->emom);
  rc_free(c->emom_var);
  rc_free(c->etorque);
  rc_free(c->rmom);
  rc_free(c->rtorque);
  rc_free(c->prow);
  rc_free(c->pcol);
  rc_free(c->pval);
  rc_free(c->pvar);
  rc_free(c->pmom);
  rc_free(c->ptorque);
  rc_free(c->bval);
  rc_free(c->besc);
  rc_free(c->bemom);
  rc_free(c->betor);
  rc_free(c->sym_scale);
  rc_free(c->sym_fit);
  rc_free(c->sym_w);
  memset(c, 0, sizeof *c);
}

void rc_trace_channel_free(rc_trace_channel *c) {
  if (c) {
    rc_trace__channel_free(c);
  }
}

static void paths_free(rc_trace_paths *p) {
  rc_free(p->face_first);
  rc_free(p->event_first);
  rc_free(p->events);
  rc_free(p->end);
  rc_free(p->dir);
  rc_free(p->moment);
  memset(p, 0, sizeof *p);
}

void rc_trace_destroy(rc_trace_result **pr) {
  if (pr == NULL || *pr == NULL) {
    return;
  }
  rc_trace_result *r = *pr;
  for (int c = 0; c < 2; c++) {
    rc_trace__channel_free(&r->chan[c]);
  }
  paths_free(&r->paths);
  rc_free(r->active);
  rc_free(r);
  *pr = NULL;
}

const rc_trace_channel *rc_trace_channel_get(const rc_trace_result *r, int which) {
  return &r->chan[which == RC_TRACE_SPECULAR && r->nchannel > 1 ? 1 : 0];
}

double rc_trace_factor(const rc_trace_channel *c, size_t i, size_t j) {
  size_t e = rc_trace__find_entry(c->row, c->col, i, j);
  return e == (size_t)-1 ? 0.0 : c->val[e];
}

size_t rc_trace__npart(const rc_mesh *m) {
  size_t n = m->npart;
  for (size_t f = 0; f < m->nfacet; f++) {
    n = (size_t)m->part[f] + 1 > n ? (size_t)m->part[f] + 1 : n;
  }
  return n;
}

void rc_trace_options_default(rc_trace_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->rays = 1000;
  opt->seed = 1;
  opt->threads = 0;
  opt->specular = 1;
  opt->cutoff = 1e-4;
  opt->max_bounces = 8;
  opt->tolerance = 0.0;
  opt->tolerance_floor = 1e-3;
  opt->max_rays = 0; /* 0: 64 * rays */
  opt->batches = 4;
  opt->offset_epsilon = 1e-5;
  opt->record_paths = 0;
  opt->face_momentum = 0;
  opt->intersect = RC_EMBREE_STREAM;
}

static rc_status check_options(const rc_trace_options *o, rc_error *err) {
  rc_status status = RC_OK;
  if (o->rays < 1 || o->rays > 1000000000u) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "--rays %zu: must be between 1 and 1e9", o->rays);
  }
  if (o->batches < 2 || o->batches > 1024) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "batches %d: must be between 2 and 1024", o->batches);
  }
  if (o->threads < 0 || o->threads > 4096) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "--threads %d: must be between 0 (all cores) and 4096",
            o->threads);
  }
  if (o->specular != 0 && o->specular != 1) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "--specular %d: must be 0 or 1", o->specular);
  }
  if (!(o->cutoff >= 0.0 && o->cutoff < 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "cutoff %g: must be in [0, 1)", o->cutoff);
  }
  if (o->max_bounces < 0 || o->max_bounces > RC_TRACE_BOUNCE_LIMIT) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "max_bounces %d: must be between 0 and %d", o->max_bounces,
            RC_TRACE_BOUNCE_LIMIT);
  }
  if (!(o->tolerance >= 0.0 && isfinite(o->tolerance))) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "--tolerance %g: must be >= 0 (0 = off)", o->tolerance);
  }
  if (!(o->tolerance_floor > 0.0 && o->tolerance_floor <= 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "tolerance_floor %g: must be in (0, 1]", o->tolerance_floor);
  }
  if (o->max_rays != 0 && o->max_rays < o->rays) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "max_rays %zu: must be at least --rays %zu (or 0)", o->max_rays,
            o->rays);
  }
  if (!(o->offset_epsilon >= 0.0 && o->offset_epsilon < 0.01)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "offset_epsilon %g: must be in [0, 0.01)", o->offset_epsilon);
  }
  if (o->record_paths != 0 && o->record_paths != 1) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "record_paths %d: must be 0 or 1", o->record_paths);
  }
  if (o->intersect < 0 || o->intersect > 2) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "intersect %d: must be 0, 1 or 2", o->intersect);
  }
cleanup:
  return status;
}

/* Rays per batch: ceil(rays / batches). */
/* Batch groups G of the per-group estimates: the largest divisor of
 * options.batches that is at most RC_TRACE_MAX_GROUPS, so that every group
 * holds the same number of batches in every round. */
static int group_count(const rc_trace_options *o) {
  int g = o->batches < RC_TRACE_MAX_GROUPS ? o->batches : RC_TRACE_MAX_GROUPS;
  while (g > 1 && o->batches % g != 0) {
    g--;
  }
  return g;
}

static size_t rays_per_batch(const rc_trace_options *o) {
  return (o->rays + (size_t)o->batches - 1) / (size_t)o->batches;
}

int rc_trace__face_active(const rc_mesh *m, size_t face) {
  size_t f = face >> 1;
  int bit = (face & 1) ? RC_SIDE_BACK : RC_SIDE_FRONT;
  return (m->sides[f] & bit) && m->area[f] > 0.0 && isfinite(m->area[f]);
}

/* Geometry of one emitting face. */
typedef struct emitter {
  rc_vec3 v0, v1, v2; /* vertices */
  rc_vec3 n, t1, t2;  /* face normal (reversed for the back) and basis */
  rc_vec3 off;        /* offset vector: offset * n */
} emitter;

static void emitter_init(emitter *e, const rc_mesh *m, size_t face, double offset) {
  size_t f = face >> 1;
  e->v0 = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f]);
  e->v1 = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 1]);
  e->v2 = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 2]);
  e->n = rc_v3_load(m->normal + 3 * f);
  if (face & 1) {
    e->n = rc_v3_scale(e->n, -1.0);
  }
  rc_qmc_basis(e->n, &e->t1, &e->t2);
  e->off = rc_v3_scale(e->n, offset);
}

/* The primary ray of the walk's current point. */
static inline void primary_ray(const emitter *e, const rc_qmc_walk *w, rc_vec3 *org, rc_vec3 *dir) {
  double b0, b1, b2;
  rc_qmc_triangle(rc_qmc_walk_get(w, 0), rc_qmc_walk_get(w, 1), &b0, &b1, &b2);
  rc_vec3 p =
      rc_v3(b0 * e->v0.x + b1 * e->v1.x + b2 * e->v2.x, b0 * e->v0.y + b1 * e->v1.y + b2 * e->v2.y,
            b0 * e->v0.z + b1 * e->v1.z + b2 * e->v2.z);
  *org = rc_v3_add(p, e->off);
  *dir = rc_qmc_cosine_dir(rc_qmc_walk_get(w, 2), rc_qmc_walk_get(w, 3), e->n, e->t1, e->t2);
}

static inline uint64_t batch_seed(uint64_t seed, size_t face, int b) {
  return rc_qmc_hash3(seed, (uint64_t)face, (uint64_t)b);
}

/* ------------------------------------------------------------------------ */
/* Accumulators                                                              */

/* Open-addressing table face -> weight; entries kept in insertion order. */
typedef struct acc {
  size_t cap;     /* slots, a power of two */
  int shift;      /* 32 - log2(cap) */
  uint32_t *slot; /* entry index or EMPTY_SLOT */
  size_t n, ncap; /* entries */
  uint32_t *key;
  double *val;
  double *mom;   /* 3 per entry: momentum delivered to the face (w_in omega_in - w_out omega_out) */
  double *bv;    /* ng per entry: the weight sums of each batch group */
  int ng;        /* batch groups */
  uint32_t *pos; /* slot of each entry */
} acc;

static void acc_free(acc *a) {
  rc_free(a->slot);
  rc_free(a->key);
  rc_free(a->val);
  rc_free(a->mom);
  rc_free(a->bv);
  rc_free(a->pos);
  memset(a, 0, sizeof *a);
}

static int acc_init(acc *a, size_t expect, int ng) {
  memset(a, 0, sizeof *a);
  a->ng = ng;
  size_t cap = 64;
  int lg = 6;
  while (cap < 2 * expect) {
    cap *= 2;
    lg++;
  }
  a->cap = cap;
  a->shift = 32 - lg;
  a->ncap = cap / 2;
  a->slot = rc_malloc(cap * sizeof *a->slot);
  a->key = rc_malloc(a->ncap * sizeof *a->key);
  a->val = rc_malloc(a->ncap * sizeof *a->val);
  a->mom = rc_malloc(3 * a->ncap * sizeof *a->mom);
  a->bv = rc_malloc((size_t)ng * a->ncap * sizeof *a->bv);
  a->pos = rc_malloc(a->ncap * sizeof *a->pos);
  if (!a->slot || !a->key || !a->val || !a->mom || !a->bv || !a->pos) {
    acc_free(a);
    return 0;
  }
  memset(a->slot, 0xff, cap * sizeof *a->slot);
  return 1;
}

static inline uint32_t acc_hash(const acc *a, uint32_t key) {
  return (uint32_t)((key * 2654435761u) >> a->shift);
}

/* Double the table (rehash). */
static int acc_grow(acc *a) {
  size_t cap = 2 * a->cap;
  uint32_t *slot = rc_malloc(cap * sizeof *slot);
  uint32_t *key = rc_realloc(a->key, cap / 2 * sizeof *key);
  if (key) {
    a->key = key;
  }
  double *val = rc_realloc(a->val, cap / 2 * sizeof *val);
  if (val) {
    a->val = val;
  }
  double *mom = rc_realloc(a->mom, 3 * (cap / 2) * sizeof *mom);
  if (mom) {
    a->mom = mom;
  }
  double *bv = rc_realloc(a->bv, (size_t)a->ng * (cap / 2) * sizeof *bv);
  if (bv) {
    a->bv = bv;
  }
  uint32_t *pos = rc_realloc(a->pos, cap / 2 * sizeof *pos);
  if (pos) {
    a->pos = pos;
  }
  if (!slot || !key || !val || !mom || !bv || !pos) {
    rc_free(slot);
    return 0;
  }
  memset(slot, 0xff, cap * sizeof *slot);
  rc_free(a->slot);
  a->slot = slot;
  a->cap = cap;
  a->shift--;
  a->ncap = cap / 2;
  for (size_t e = 0; e < a->n; e++) {
    uint32_t h = acc_hash(a, a->key[e]);
    while (a->slot[h] != EMPTY_SLOT) {
      h = (h + 1) & (uint32_t)(a->cap - 1);
    }
    a->slot[h] = (uint32_t)e;
    a->pos[e] = h;
  }
  return 1;
}

/* a[key] += w (and in batch group g), and its momentum += dp. 0 on
 * allocation failure. */
static inline int acc_add(acc *a, uint32_t key, double w, rc_vec3 dp, int g) {
  uint32_t h = acc_hash(a, key);
  for (;;) {
    uint32_t e = a->slot[h];
    if (e == EMPTY_SLOT) {
      break;
    }
    if (a->key[e] == key) {
      a->val[e] += w;
      a->mom[3 * e] += dp.x;
      a->mom[3 * e + 1] += dp.y;
      a->mom[3 * e + 2] += dp.z;
      a->bv[(size_t)a->ng * e + (size_t)g] += w;
      return 1;
    }
    h = (h + 1) & (uint32_t)(a->cap - 1);
  }
  if (a->n + 1 > a->ncap) {
    if (!acc_grow(a)) {
      return 0;
    }
    return acc_add(a, key, w, dp, g);
  }
  a->slot[h] = (uint32_t)a->n;
  a->key[a->n] = key;
  a->val[a->n] = w;
  rc_v3_store(a->mom + 3 * a->n, dp);
  double *bv = a->bv + (size_t)a->ng * a->n;
  for (int k = 0; k < a->ng; k++) {
    bv[k] = 0.0;
  }
  bv[g] = w;
  a->pos[a->n] = h;
  a->n++;
  return 1;
}

static void acc_clear(acc *a) {
  for (size_t e = 0; e < a->n; e++) {
    a->slot[a->pos[e]] = EMPTY_SLOT;
  }
  a->n = 0;
}

/* Per-part accumulators of one channel: batch sums of weights, momentum and
 * moment; `touched` lists the parts hit by the current face. */
typedef struct pacc {
  size_t npart, nbatch;
  double *w;         /* npart * nbatch */
  double *mom, *tor; /* 3 npart each */
  uint8_t *hit;      /* npart flags */
  uint32_t *touched;
  size_t nt;
} pacc;

static void pacc_free(pacc *p) {
  rc_free(p->w);
  rc_free(p->mom);
  rc_free(p->tor);
  rc_free(p->hit);
  rc_free(p->touched);
  memset(p, 0, sizeof *p);
}

static int pacc_init(pacc *p, size_t npart, size_t nbatch) {
  memset(p, 0, sizeof *p);
  p->npart = npart;
  p->nbatch = nbatch;
  p->w = rc_calloc(npart * nbatch, sizeof *p->w);
  p->mom = rc_calloc(3 * npart, sizeof *p->mom);
  p->tor = rc_calloc(3 * npart, sizeof *p->tor);
  p->hit = rc_calloc(npart, 1);
  p->touched = rc_malloc(npart * sizeof *p->touched);
  if (!p->w || !p->mom || !p->tor || !p->hit || !p->touched) {
    pacc_free(p);
    return 0;
  }
  return 1;
}

/* Deposit at part q, batch b: weight w, momentum dp and its moment dm. */
static inline void pacc_add(pacc *p, uint32_t q, size_t b, double w, rc_vec3 dp, rc_vec3 dm) {
  if (!p->hit[q]) {
    p->hit[q] = 1;
    p->touched[p->nt++] = q;
  }
  p->w[(size_t)q * p->nbatch + b] += w;
  double *m = p->mom + 3 * (size_t)q, *t = p->tor + 3 * (size_t)q;
  m[0] += dp.x;
  m[1] += dp.y;
  m[2] += dp.z;
  t[0] += dm.x;
  t[1] += dm.y;
  t[2] += dm.z;
}

/* LSD radix sort of (key, idx) pairs by key, 8 bits a pass, `passes` passes
 * (enough for the largest key); tk/ti scratch of n. Stable. */
static void radix_sort(uint32_t *key, uint32_t *idx, uint32_t *tk, uint32_t *ti, size_t n,
                       int passes) {
  if (n < 32) {
    for (size_t i = 1; i < n; i++) {
      uint32_t k = key[i], x = idx[i];
      size_t j = i;
      while (j > 0 && key[j - 1] > k) {
        key[j] = key[j - 1];
        idx[j] = idx[j - 1];
        j--;
      }
      key[j] = k;
      idx[j] = x;
    }
    return;
  }
  uint32_t *sk = key, *si = idx, *dk = tk, *di = ti;
  for (int p = 0; p < passes; p++) {
    size_t count[257] = {0};
    int sh = 8 * p;
    for (size_t i = 0; i < n; i++) {
      count[((sk[i] >> sh) & 255u) + 1]++;
    }
    for (int d = 0; d < 256; d++) {
      count[d + 1] += count[d];
    }
    for (size_t i = 0; i < n; i++) {
      size_t at = count[(sk[i] >> sh) & 255u]++;
      dk[at] = sk[i];
      di[at] = si[i];
    }
    uint32_t *t = sk;
    sk = dk;
    dk = t;
    t = si;
    si = di;
    di = t;
  }
  if (sk != key) {
    memcpy(key, sk, n * sizeof *key);
    memcpy(idx, si, n * sizeof *idx);
  }
}

static int passes_for(size_t maxkey) {
  int p = 1;
  while (p < 4 && (maxkey >> (8 * p)) != 0) {
    p++;
  }
  return p;
}

/* ------------------------------------------------------------------------ */
/* Shared state of one round                                                 */

/* Output of one block, in face order; freed once appended. */
typedef struct block_out {
  rc_gbuf len[2], col[2], val[2], fmom[2], bval[2]; /* per face: u32 row lengths */
  rc_gbuf plen[2], pcol[2], pval[2], pm2[2], pmom[2], ptor[2];
  rc_gbuf npath, plen_ev, events, end, dir, moment; /* paths */
} block_out;

static void block_out_free(block_out *b) {
  if (b == NULL) {
    return;
  }
  for (int c = 0; c < 2; c++) {
    rc_trace__gfree(&b->len[c]);
    rc_trace__gfree(&b->col[c]);
    rc_trace__gfree(&b->val[c]);
    rc_trace__gfree(&b->fmom[c]);
    rc_trace__gfree(&b->bval[c]);
    rc_trace__gfree(&b->plen[c]);
    rc_trace__gfree(&b->pcol[c]);
    rc_trace__gfree(&b->pval[c]);
    rc_trace__gfree(&b->pm2[c]);
    rc_trace__gfree(&b->pmom[c]);
    rc_trace__gfree(&b->ptor[c]);
  }
  rc_trace__gfree(&b->npath);
  rc_trace__gfree(&b->plen_ev);
  rc_trace__gfree(&b->events);
  rc_trace__gfree(&b->end);
  rc_trace__gfree(&b->dir);
  rc_trace__gfree(&b->moment);
  rc_free(b);
}

/* Empty every buffer of a block output, keeping its storage. */
static void block_out_reset(block_out *b) {
  for (int c = 0; c < 2; c++) {
    b->len[c].n = b->col[c].n = b->val[c].n = b->fmom[c].n = b->bval[c].n = 0;
    b->plen[c].n = b->pcol[c].n = b->pval[c].n = b->pm2[c].n = b->pmom[c].n = b->ptor[c].n = 0;
  }
  b->npath.n = b->plen_ev.n = b->events.n = b->end.n = b->dir.n = b->moment.n = 0;
}

typedef struct round_ctx {
  const rc_mesh *m;
  const rc_embree *bvh;
  const rc_trace_options *opt;
  const double *rho;   /* per-material rho_s (spec only) */
  const double *phong; /* per-material exponents (spec only) */
  const uint8_t *refl; /* per facet: bit 0 front reflects, bit 1 back (spec only) */
  int nchan;           /* 1 or 2 */
  int record;          /* record paths */
  size_t nface, npart;
  double offset;
  int b0, nb; /* batches [b0, b0 + nb) */
  size_t n;   /* rays per batch */
  size_t nblock;
  size_t *block_face; /* nblock + 1 */
  atomic_size_t next_block;
  atomic_int abort;
  atomic_ullong rays_traced;
  pthread_mutex_t lock;
  /* guarded by lock */
  uint8_t *done;
  block_out **out;
  block_out **spare; /* appended blocks kept for reuse (capacities persist) */
  size_t nspare;
  size_t next_append;
  rc_error err;
  rc_status status;
  /* the round's result (raw) */
  rc_trace_result *res;
  rc_gbuf col[2], val[2], fmom[2], bval[2], pcol[2], pval[2], pm2[2], pmom[2], ptor[2];
  rc_gbuf events, end, dir, moment, plen_ev;
  int ng; /* batch groups: global batch b0 + b falls in group (b0 + b) mod ng */
} round_ctx;

/* Record the first failure of a round (any thread). */
static void round_fail(round_ctx *x, rc_status st, const char *msg) {
  pthread_mutex_lock(&x->lock);
  if (x->status == RC_OK) {
    x->status = st;
    rc_error_set(&x->err, st, NULL, 0, "%s", msg);
  }
  pthread_mutex_unlock(&x->lock);
  atomic_store(&x->abort, 1);
}

/* Append block b to the round's arrays (lock held). 0 on allocation failure. */
static int append_block(round_ctx *x, size_t b) {
  block_out *o = x->out[b];
  size_t f0 = x->block_face[b], f1 = x->block_face[b + 1];
  rc_trace_result *r = x->res;
  for (int c = 0; c < x->nchan; c++) {
    rc_trace_channel *ch = &r->chan[c];
    const uint32_t *len = (const uint32_t *)o->len[c].p;
    const uint32_t *plen = (const uint32_t *)o->plen[c].p;
    for (size_t f = f0; f < f1; f++) {
      ch->row[f + 1] = ch->row[f] + len[f - f0];
      ch->prow[f + 1] = ch->prow[f] + plen[f - f0];
    }
    if (!rc_trace__push(&x->col[c], o->col[c].p, o->col[c].n) ||
        !rc_trace__push(&x->val[c], o->val[c].p, o->val[c].n) ||
        !rc_trace__push(&x->fmom[c], o->fmom[c].p, o->fmom[c].n) ||
        !rc_trace__push(&x->bval[c], o->bval[c].p, o->bval[c].n) ||
        !rc_trace__push(&x->pcol[c], o->pcol[c].p, o->pcol[c].n) ||
        !rc_trace__push(&x->pval[c], o->pval[c].p, o->pval[c].n) ||
        !rc_trace__push(&x->pm2[c], o->pm2[c].p, o->pm2[c].n) ||
        !rc_trace__push(&x->pmom[c], o->pmom[c].p, o->pmom[c].n) ||
        !rc_trace__push(&x->ptor[c], o->ptor[c].p, o->ptor[c].n)) {
      return 0;
    }
  }
  if (x->record) {
    rc_trace_paths *p = &r->paths;
    const uint32_t *np = (const uint32_t *)o->npath.p;
    for (size_t f = f0; f < f1; f++) {
      p->face_first[f + 1] = p->face_first[f] + np[f - f0];
    }
    if (!rc_trace__push(&x->plen_ev, o->plen_ev.p, o->plen_ev.n) ||
        !rc_trace__push(&x->events, o->events.p, o->events.n) ||
        !rc_trace__push(&x->end, o->end.p, o->end.n) ||
        !rc_trace__push(&x->dir, o->dir.p, o->dir.n) ||
        !rc_trace__push(&x->moment, o->moment.p, o->moment.n)) {
      return 0;
    }
  }
  block_out_reset(o);
  x->spare[x->nspare++] = o; /* at most nblock: every block is appended once */
  x->out[b] = NULL;
  return 1;
}

/* ------------------------------------------------------------------------ */
/* The worker                                                                */

/* State of one ray of a wave. */
typedef struct wstate {
  rc_vec3 dir;  /* unit direction (double) */
  rc_vec3 org;  /* origin (double) */
  rc_vec3 lm;   /* org x dir: moment of the segment per unit weight */
  double w;     /* weight */
  uint32_t k;   /* ray index within its batch */
  uint32_t b;   /* batch, relative to the round */
  uint32_t src; /* facet the segment leaves */
  int bounce;   /* specular reflections so far */
  int retries;  /* self-hit re-traces of this segment */
} wstate;

typedef struct worker {
  round_ctx *x;
  acc tab[2];
  pacc part[2];
  double *esc;                 /* 2 * nb: escape weight sums per channel and batch */
  double *emom;                /* 2 * 3 nb */
  double *etor;                /* 2 * 3 nb: escaping moment sums per channel and batch */
  double rmom[3], rtor[3];     /* emission recoil and its moment */
  uint32_t *sk, *si, *tk, *ti; /* sort scratch */
  size_t scap;
  wstate ws[RC_TRACE_WAVE];
  rc_embree_ray er[RC_TRACE_WAVE];
  uint32_t *ev; /* RC_TRACE_WAVE * (max_bounces + 1) events */
  int nev[RC_TRACE_WAVE];
  uint64_t rays;
  /* paths of the current face */
  uint32_t npath;
  rc_gbuf *p_len, *p_events, *p_end, *p_dir, *p_moment;
} worker;

static void worker_free(worker *w) {
  for (int c = 0; c < 2; c++) {
    acc_free(&w->tab[c]);
    pacc_free(&w->part[c]);
  }
  rc_free(w->esc);
  rc_free(w->emom);
  rc_free(w->etor);
  rc_free(w->sk);
  rc_free(w->si);
  rc_free(w->tk);
  rc_free(w->ti);
  rc_free(w->ev);
}

static int worker_init(worker *w, round_ctx *x) {
  memset(w, 0, sizeof *w);
  w->x = x;
  size_t rays = (size_t)x->nb * x->n;
  for (int c = 0; c < x->nchan; c++) {
    if (!acc_init(&w->tab[c], c == 0 ? rays : 2 * rays, x->ng) ||
        !pacc_init(&w->part[c], x->npart, (size_t)x->nb)) {
      return 0;
    }
  }
  w->esc = rc_calloc(2 * (size_t)x->nb, sizeof *w->esc);
  w->emom = rc_calloc(6 * (size_t)x->nb, sizeof *w->emom);
  w->etor = rc_calloc(6 * (size_t)x->nb, sizeof *w->etor);
  w->ev = rc_malloc(RC_TRACE_WAVE * ((size_t)x->opt->max_bounces + 1) * sizeof *w->ev);
  return w->esc && w->emom && w->etor && w->ev;
}

/* Make sure the sort scratch holds n entries. */
static int worker_scratch(worker *w, size_t n) {
  if (n <= w->scap) {
    return 1;
  }
  size_t cap = w->scap ? w->scap : 256;
  while (cap < n) {
    cap *= 2;
  }
  uint32_t *a = rc_realloc(w->sk, cap * sizeof *a);
  if (a) {
    w->sk = a;
  }
  uint32_t *b = rc_realloc(w->si, cap * sizeof *b);
  if (b) {
    w->si = b;
  }
  uint32_t *c = rc_realloc(w->tk, cap * sizeof *c);
  if (c) {
    w->tk = c;
  }
  uint32_t *d = rc_realloc(w->ti, cap * sizeof *d);
  if (d) {
    w->ti = d;
  }
  if (!a || !b || !c || !d) {
    return 0;
  }
  w->scap = cap;
  return 1;
}

/* Append the finished path of wave slot s (>= 1 reflection) to the face's
 * path lists: for an escape, its final direction and the moment lm = x_last x
 * dir of its last segment, both in double as they enter e_i and etorque. */
static int record_path(worker *w, int s, int end, rc_vec3 dir, rc_vec3 lm) {
  uint32_t n = (uint32_t)w->nev[s];
  const uint32_t *ev = w->ev + (size_t)s * ((size_t)w->x->opt->max_bounces + 1);
  double d[3] = {0.0, 0.0, 0.0}, mo[3] = {0.0, 0.0, 0.0};
  if (end == RC_TRACE_PATH_ESCAPE) {
    rc_v3_store(d, dir);
    rc_v3_store(mo, lm);
  }
  uint8_t e = (uint8_t)end;
  w->npath++;
  return rc_trace__push(w->p_len, &n, sizeof n) &&
         rc_trace__push(w->p_events, ev, n * sizeof *ev) && rc_trace__push(w->p_end, &e, 1) &&
         rc_trace__push(w->p_dir, d, sizeof d) && rc_trace__push(w->p_moment, mo, sizeof mo);
}

/* The specular channel's part of a hit of ray s (wave slot i) on face
 * j = 2 f + side: deposit, and either stop the path or turn the slot into
 * the reflected segment (*keep = 1).  *ne / ev: the ray's events.  0 on
 * allocation failure. */
static int specular_hit(worker *w, size_t face, wstate *s, rc_embree_ray *r, uint32_t f, int side,
                        uint32_t j, int *ne, uint32_t *ev, int i, int *keep) {
  round_ctx *x = w->x;
  const rc_mesh *m = x->m;
  const rc_trace_options *o = x->opt;
  double rho = 0.0;
  uint32_t mat = 0;
  if (x->refl[f] & (1u << side)) {
    mat = side ? m->mat_back[f] : m->mat_front[f];
    rho = x->rho[mat];
  }
  int reflect = rho > 0.0 && s->bounce < o->max_bounces && s->w * rho >= o->cutoff;
  rc_vec3 nf = rc_v3(0, 0, 0), wo = rc_v3(0, 0, 0);
  if (reflect) {
    nf = rc_v3_load(m->normal + 3 * (size_t)f);
    if (side) {
      nf = rc_v3_scale(nf, -1.0);
    }
    rc_vec3 mir = rc_v3_normalize(rc_v3_sub(s->dir, rc_v3_scale(nf, 2.0 * rc_v3_dot(s->dir, nf))));
    double u0, u1;
    rc_qmc_shuffled2(
        s->k,
        rc_qmc_hash3(batch_seed(o->seed, face, x->b0 + (int)s->b), 1000u, (uint64_t)s->bounce), &u0,
        &u1);
    wo = rc_qmc_phong_dir(u0, u1, mir, x->phong[mat]);
    if (!(rc_v3_dot(wo, nf) > 0.0)) {
      reflect = 0; /* into the surface: the path stops here */
    }
  }
  if (x->record && *ne < o->max_bounces + 1) {
    ev[(*ne)++] = j;
  }
  if (!reflect) {
    if (!acc_add(&w->tab[1], j, s->w, rc_v3_scale(s->dir, s->w),
                 (int)((x->b0 + (int)s->b) % x->ng))) {
      return 0;
    }
    pacc_add(&w->part[1], r->part, s->b, s->w, rc_v3_scale(s->dir, s->w), rc_v3_scale(s->lm, s->w));
    if (x->record && s->bounce > 0) {
      w->nev[i] = *ne;
      if (!record_path(w, i, RC_TRACE_PATH_STOP, s->dir, s->lm)) {
        return 0;
      }
    }
    return 1;
  }
  double wr = s->w * rho;
  double dep = s->w - wr;
  /* the entry exists even when nothing is deposited (a perfect mirror):
   * it carries the momentum the reflection delivers (computed below) */
  rc_vec3 dpm = rc_v3_sub(rc_v3_scale(s->dir, s->w), rc_v3_scale(wo, wr));
  if (!acc_add(&w->tab[1], j, dep, dpm, (int)((x->b0 + (int)s->b) % x->ng))) {
    return 0;
  }
  /* The hit point from the double origin and direction (t is in units of
   * the float direction, of length 1 to rounding), so that xh x dir equals
   * org x dir to rounding; the reflected segment starts off the face, and
   * its moment is taken at its own origin: moments telescope. */
  rc_vec3 xh = rc_v3_add(s->org, rc_v3_scale(s->dir, (double)r->t));
  rc_vec3 xo = rc_v3_add(xh, rc_v3_scale(nf, x->offset));
  rc_vec3 lo = rc_v3_cross(xo, wo);
  pacc_add(&w->part[1], r->part, s->b, dep,
           rc_v3_sub(rc_v3_scale(s->dir, s->w), rc_v3_scale(wo, wr)),
           rc_v3_sub(rc_v3_scale(s->lm, s->w), rc_v3_scale(lo, wr)));
  s->org = xo;
  s->lm = lo;
  s->dir = wo;
  s->w = wr;
  s->src = f;
  s->bounce++;
  s->retries = 0;
  r->org[0] = (float)xo.x;
  r->org[1] = (float)xo.y;
  r->org[2] = (float)xo.z;
  r->dir[0] = (float)wo.x;
  r->dir[1] = (float)wo.y;
  r->dir[2] = (float)wo.z;
  r->tnear = 0.0f;
  r->tfar = INFINITY;
  *keep = 1;
  return 1;
}

/* Trace all rays of one active face; accumulators hold its sums after. */
static int trace_face(worker *w, size_t face) {
  round_ctx *x = w->x;
  const rc_mesh *m = x->m;
  const rc_trace_options *o = x->opt;
  const int spec = x->nchan > 1;
  const size_t evstride = (size_t)o->max_bounces + 1;
  const uint32_t self = (uint32_t)(face >> 1);
  emitter em;
  emitter_init(&em, m, face, x->offset);
  rc_qmc_walk walk;
  uint32_t nb = (uint32_t)x->nb, b = 0, k = 0; /* next primary ray: batch b, index k */
  uint64_t bseed = batch_seed(o->seed, face, x->b0);
  int count = 0; /* rays in the wave */
  for (;;) {
    /* fill the wave with primary rays behind the continuations */
    while (count < RC_TRACE_WAVE && b < nb) {
      if (k == 0) {
        bseed = batch_seed(o->seed, face, x->b0 + (int)b);
        rc_qmc_walk_init(&walk, bseed);
      } else {
        rc_qmc_walk_next(&walk, k);
      }
      wstate *s = &w->ws[count];
      primary_ray(&em, &walk, &s->org, &s->dir);
      s->lm = rc_v3_cross(s->org, s->dir);
      w->rmom[0] += s->dir.x;
      w->rmom[1] += s->dir.y;
      w->rmom[2] += s->dir.z;
      w->rtor[0] += s->lm.x;
      w->rtor[1] += s->lm.y;
      w->rtor[2] += s->lm.z;
      s->w = 1.0;
      s->k = k;
      s->b = b;
      s->src = self;
      s->bounce = 0;
      s->retries = 0;
      w->nev[count] = 0;
      rc_embree_ray *r = &w->er[count];
      r->org[0] = (float)s->org.x;
      r->org[1] = (float)s->org.y;
      r->org[2] = (float)s->org.z;
      r->dir[0] = (float)s->dir.x;
      r->dir[1] = (float)s->dir.y;
      r->dir[2] = (float)s->dir.z;
      r->tnear = 0.0f;
      r->tfar = INFINITY;
      count++;
      if (++k == x->n) {
        k = 0;
        b++;
      }
    }
    if (count == 0) {
      break;
    }
    rc_embree_intersect(x->bvh, w->er, (size_t)count, (rc_embree_mode)o->intersect);
    w->rays += (uint64_t)count;
    int next = 0; /* continuing rays are compacted to the front */
    for (int i = 0; i < count; i++) {
      /* slot i is only read here; slots < i may be overwritten by the
       * compaction, slot i itself only when it continues in place */
      wstate *s = &w->ws[i];
      rc_embree_ray *r = &w->er[i];
      int ne = w->nev[i];
      uint32_t *ev_src = w->ev + (size_t)i * evstride;
      int keep = 0;
      if (r->facet == s->src && s->retries < RC_TRACE_MAX_RETRY) {
        /* self-hit through rounding: re-trace from just beyond it */
        s->retries++;
        r->tnear = nextafterf(r->t, INFINITY);
        r->tfar = INFINITY;
        keep = 1;
      } else if (r->facet == RC_EMBREE_MISS || r->facet == s->src) {
        /* escape */
        if (s->bounce == 0) {
          w->esc[s->b] += 1.0;
          double *e = w->emom + 3 * (size_t)s->b;
          e[0] += s->dir.x;
          e[1] += s->dir.y;
          e[2] += s->dir.z;
          double *t = w->etor + 3 * (size_t)s->b;
          t[0] += s->lm.x;
          t[1] += s->lm.y;
          t[2] += s->lm.z;
        }
        if (spec) {
          w->esc[nb + s->b] += s->w;
          double *e = w->emom + 3 * ((size_t)nb + s->b);
          e[0] += s->w * s->dir.x;
          e[1] += s->w * s->dir.y;
          e[2] += s->w * s->dir.z;
          double *t = w->etor + 3 * ((size_t)nb + s->b);
          t[0] += s->w * s->lm.x;
          t[1] += s->w * s->lm.y;
          t[2] += s->w * s->lm.z;
          if (x->record && s->bounce > 0) {
            w->nev[i] = ne;
            if (!record_path(w, i, RC_TRACE_PATH_ESCAPE, s->dir, s->lm)) {
              return 0;
            }
          }
        }
      } else {
        uint32_t f = r->facet;
        int side = (double)r->ng[0] * s->dir.x + (double)r->ng[1] * s->dir.y +
                               (double)r->ng[2] * s->dir.z <
                           0.0
                       ? 0
                       : 1;
        uint32_t j = 2 * f + (uint32_t)side;
        if (s->bounce == 0) {
          if (!acc_add(&w->tab[0], j, 1.0, s->dir, (int)((x->b0 + (int)s->b) % x->ng))) {
            return 0;
          }
          pacc_add(&w->part[0], r->part, s->b, 1.0, s->dir, s->lm);
        }
        if (spec && !specular_hit(w, face, s, r, f, side, j, &ne, ev_src, i, &keep)) {
          return 0;
        }
      }
      if (keep) {
        if (next != i) {
          w->ws[next] = *s;
          w->er[next] = *r;
          memcpy(w->ev + (size_t)next * evstride, ev_src, (size_t)ne * sizeof *ev_src);
        }
        w->nev[next] = ne;
        next++;
      }
    }
    count = next;
  }
  return 1;
}

/* Emit the accumulated rows of `face` into block output o and its scalars
 * into the result; reset the accumulators. */
static int emit_face(worker *w, block_out *o, size_t face) {
  round_ctx *x = w->x;
  rc_trace_result *res = x->res;
  size_t nb = (size_t)x->nb;
  double inv_n = 1.0 / (double)x->n;
  for (int c = 0; c < x->nchan; c++) {
    acc *a = &w->tab[c];
    /* face row, sorted by column */
    if (!worker_scratch(w, a->n > w->part[c].nt ? a->n : w->part[c].nt)) {
      return 0;
    }
    for (size_t e = 0; e < a->n; e++) {
      w->sk[e] = a->key[e];
      w->si[e] = (uint32_t)e;
    }
    radix_sort(w->sk, w->si, w->tk, w->ti, a->n, passes_for(x->nface - 1));
    uint32_t len = (uint32_t)a->n;
    if (!rc_trace__push(&o->len[c], &len, sizeof len) ||
        !rc_trace__push(&o->col[c], w->sk, a->n * sizeof *w->sk) ||
        !rc_trace__push(&o->val[c], NULL, a->n * sizeof(double))) {
      return 0;
    }
    if (a->n > 0) { /* else o->val[c].p may still be NULL: no arithmetic on it */
      double *dst = (double *)(void *)(o->val[c].p + o->val[c].n) - a->n;
      for (size_t e = 0; e < a->n; e++) {
        dst[e] = a->val[w->si[e]];
      }
    }
    size_t ng = (size_t)x->ng;
    if (a->n > 0) { /* the same for the batch-group values */
      if (!rc_trace__push(&o->bval[c], NULL, ng * a->n * sizeof(float))) {
        return 0;
      }
      float *bd = (float *)(void *)(o->bval[c].p + o->bval[c].n) - ng * a->n;
      for (size_t e = 0; e < a->n; e++) {
        const double *bs = a->bv + ng * (size_t)w->si[e];
        for (size_t g = 0; g < ng; g++) {
          bd[ng * e + g] = (float)bs[g];
        }
      }
    }
    if (x->opt->face_momentum && a->n > 0) {
      if (!rc_trace__push(&o->fmom[c], NULL, 3 * a->n * sizeof(double))) {
        return 0;
      }
      double *dm = (double *)(void *)(o->fmom[c].p + o->fmom[c].n) - 3 * a->n;
      for (size_t e = 0; e < a->n; e++) {
        memcpy(dm + 3 * e, a->mom + 3 * (size_t)w->si[e], 3 * sizeof(double));
      }
    }
    acc_clear(a);
    /* part row */
    pacc *p = &w->part[c];
    for (size_t e = 0; e < p->nt; e++) {
      w->sk[e] = p->touched[e];
      w->si[e] = (uint32_t)e;
    }
    radix_sort(w->sk, w->si, w->tk, w->ti, p->nt, passes_for(x->npart ? x->npart - 1 : 0));
    uint32_t plen = (uint32_t)p->nt;
    if (!rc_trace__push(&o->plen[c], &plen, sizeof plen) ||
        !rc_trace__push(&o->pcol[c], w->sk, p->nt * sizeof *w->sk)) {
      return 0;
    }
    for (size_t e = 0; e < p->nt; e++) {
      size_t q = w->sk[e];
      double s = 0.0, m2 = 0.0;
      for (size_t b = 0; b < nb; b++) {
        double v = p->w[q * nb + b];
        s += v;
        m2 += (v * inv_n) * (v * inv_n);
        p->w[q * nb + b] = 0.0;
      }
      if (!rc_trace__push(&o->pval[c], &s, sizeof s) ||
          !rc_trace__push(&o->pm2[c], &m2, sizeof m2) ||
          !rc_trace__push(&o->pmom[c], p->mom + 3 * q, 3 * sizeof(double)) ||
          !rc_trace__push(&o->ptor[c], p->tor + 3 * q, 3 * sizeof(double))) {
        return 0;
      }
      memset(p->mom + 3 * q, 0, 3 * sizeof(double));
      memset(p->tor + 3 * q, 0, 3 * sizeof(double));
      p->hit[q] = 0;
    }
    p->nt = 0;
    /* escape scalars */
    rc_trace_channel *ch = &res->chan[c];
    double s = 0.0, m2 = 0.0, ev[3] = {0, 0, 0}, evm2[3] = {0, 0, 0}, et[3] = {0, 0, 0};
    double *gesc = ch->besc + ng * face, *gmom = ch->bemom + 3 * ng * face,
           *gtor = ch->betor + 3 * ng * face;
    for (size_t b = 0; b < nb; b++) {
      size_t g = ((size_t)x->b0 + b) % ng;
      double v = w->esc[c * nb + b];
      s += v;
      m2 += (v * inv_n) * (v * inv_n);
      gesc[g] += v;
      w->esc[c * nb + b] = 0.0;
      for (int d = 0; d < 3; d++) {
        size_t k = 3 * (c * nb + b) + (size_t)d;
        double u = w->emom[k];
        ev[d] += u;
        evm2[d] += (u * inv_n) * (u * inv_n);
        gmom[3 * g + (size_t)d] += u;
        w->emom[k] = 0.0;
        et[d] += w->etor[k];
        gtor[3 * g + (size_t)d] += w->etor[k];
        w->etor[k] = 0.0;
      }
    }
    ch->escape[face] = s;
    ch->escape_var[face] = m2;
    for (int d = 0; d < 3; d++) {
      ch->emom[3 * face + (size_t)d] = ev[d];
      ch->emom_var[3 * face + (size_t)d] = evm2[d];
      ch->etorque[3 * face + (size_t)d] = et[d];
      ch->rmom[3 * face + (size_t)d] = w->rmom[d];
      ch->rtorque[3 * face + (size_t)d] = w->rtor[d];
    }
  }
  memset(w->rmom, 0, sizeof w->rmom);
  memset(w->rtor, 0, sizeof w->rtor);
  if (x->record) {
    if (!rc_trace__push(&o->npath, &w->npath, sizeof w->npath)) {
      return 0;
    }
    w->npath = 0;
  }
  return 1;
}

/* Empty rows for an inactive face. */
static int emit_empty(round_ctx *x, block_out *o) {
  uint32_t zero = 0;
  for (int c = 0; c < x->nchan; c++) {
    if (!rc_trace__push(&o->len[c], &zero, sizeof zero) ||
        !rc_trace__push(&o->plen[c], &zero, sizeof zero)) {
      return 0;
    }
  }
  if (x->record && !rc_trace__push(&o->npath, &zero, sizeof zero)) {
    return 0;
  }
  return 1;
}

static void *worker_main(void *arg) {
  round_ctx *x = arg;
  worker w;
  if (!worker_init(&w, x)) {
    worker_free(&w);
    round_fail(x, RC_ERR_NOMEM, "out of memory for a ray-tracing workspace");
    return NULL;
  }
  for (;;) {
    if (atomic_load(&x->abort)) {
      break;
    }
    size_t b = atomic_fetch_add(&x->next_block, 1);
    if (b >= x->nblock) {
      break;
    }
    block_out *o = NULL;
    pthread_mutex_lock(&x->lock);
    if (x->nspare > 0) {
      o = x->spare[--x->nspare];
    }
    pthread_mutex_unlock(&x->lock);
    if (o == NULL) {
      o = rc_calloc(1, sizeof *o);
    }
    if (o == NULL) {
      round_fail(x, RC_ERR_NOMEM, "out of memory for a block of ray-tracing results");
      break;
    }
    w.p_len = &o->plen_ev;
    w.p_events = &o->events;
    w.p_end = &o->end;
    w.p_dir = &o->dir;
    w.p_moment = &o->moment;
    int ok = 1;
    for (size_t f = x->block_face[b]; ok && f < x->block_face[b + 1]; f++) {
      if (x->res->active[f]) {
        ok = trace_face(&w, f) && emit_face(&w, o, f);
      } else {
        ok = emit_empty(x, o);
      }
    }
    if (!ok) {
      block_out_free(o);
      round_fail(x, RC_ERR_NOMEM, "out of memory while accumulating ray-tracing results");
      break;
    }
    pthread_mutex_lock(&x->lock);
    x->out[b] = o;
    x->done[b] = 1;
    while (ok && x->next_append < x->nblock && x->done[x->next_append]) {
      ok = append_block(x, x->next_append);
      x->next_append++;
    }
    pthread_mutex_unlock(&x->lock);
    if (!ok) {
      round_fail(x, RC_ERR_NOMEM, "out of memory assembling the exchange factors");
      break;
    }
  }
  atomic_fetch_add(&x->rays_traced, w.rays);
  worker_free(&w);
  return NULL;
}

/* ------------------------------------------------------------------------ */
/* One round: batches [b0, b0 + nb) of every active face, into a new raw
 * result (active flags copied from `active`).                               */

static int thread_count(const rc_trace_options *o) {
  if (o->threads > 0) {
    return o->threads;
  }
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? (int)n : 1;
}

static rc_status run_round(rc_trace_result **out, const rc_mesh *m, const rc_embree *bvh,
                           const rc_trace_options *o, const double *rho, const double *phong,
                           const uint8_t *refl, int nchan, const uint8_t *active, size_t nactive,
                           int b0, int nb, rc_error *err) {
  rc_status status = RC_OK;
  round_ctx x;
  memset(&x, 0, sizeof x);
  pthread_t *tid = NULL;
  int nthread = thread_count(o), started = 0;
  rc_trace_result *r = rc_calloc(1, sizeof *r);
  RC_CHECK_ALLOC(r, sizeof *r);
  *out = NULL;
  r->nfacet = m->nfacet;
  r->nface = 2 * m->nfacet;
  r->npart = rc_trace__npart(m);
  r->nactive = nactive;
  r->nchannel = (size_t)nchan;
  r->batches = nb;
  r->groups = group_count(o);
  r->rays = (size_t)nb * rays_per_batch(o);
  r->active = rc_malloc(r->nface);
  RC_CHECK_ALLOC(r->active, r->nface);
  memcpy(r->active, active, r->nface);
  for (int c = 0; c < nchan; c++) {
    if (!rc_trace__channel_alloc(&r->chan[c], r->nface) ||
        !rc_trace__channel_alloc_groups(&r->chan[c], r->nface, r->groups)) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for the results of %zu faces", r->nface);
    }
  }
  if (o->record_paths && nchan > 1) {
    r->paths.face_first = rc_calloc(r->nface + 1, sizeof *r->paths.face_first);
    RC_CHECK_ALLOC(r->paths.face_first, (r->nface + 1) * sizeof(size_t));
  }
  x.m = m;
  x.bvh = bvh;
  x.opt = o;
  x.rho = rho;
  x.phong = phong;
  x.refl = refl;
  x.nchan = nchan;
  x.record = o->record_paths && nchan > 1;
  x.nface = r->nface;
  x.npart = r->npart;
  x.offset = o->offset_epsilon * rc_mesh_size(m);
  x.b0 = b0;
  x.nb = nb;
  x.ng = r->groups;
  x.n = rays_per_batch(o);
  x.res = r;
  pthread_mutex_init(&x.lock, NULL);
  /* blocks: consecutive faces, ~64k rays each, >= 8 blocks per thread */
  size_t per = (size_t)65536 / (r->rays ? r->rays : 1);
  size_t cap = (nactive + 8 * (size_t)nthread - 1) / (8 * (size_t)nthread);
  per = per < cap ? per : cap;
  per = per ? per : 1;
  x.nblock = 0;
  x.block_face = rc_malloc((r->nface + 1) * sizeof *x.block_face);
  RC_CHECK_ALLOC(x.block_face, (r->nface + 1) * sizeof *x.block_face);
  x.block_face[0] = 0;
  size_t inblock = 0;
  for (size_t f = 0; f < r->nface; f++) {
    inblock += active[f];
    if (inblock == per || f + 1 == r->nface) {
      x.block_face[++x.nblock] = f + 1;
      inblock = 0;
    }
  }
  x.done = rc_calloc(x.nblock ? x.nblock : 1, 1);
  x.out = rc_calloc(x.nblock ? x.nblock : 1, sizeof *x.out);
  RC_CHECK_ALLOC(x.done, x.nblock);
  RC_CHECK_ALLOC(x.out, x.nblock * sizeof *x.out);
  x.spare = rc_calloc(x.nblock ? x.nblock : 1, sizeof *x.spare);
  RC_CHECK_ALLOC(x.spare, x.nblock * sizeof *x.spare);
  atomic_init(&x.next_block, 0);
  atomic_init(&x.abort, 0);
  atomic_init(&x.rays_traced, 0);
  tid = rc_malloc((size_t)nthread * sizeof *tid);
  RC_CHECK_ALLOC(tid, (size_t)nthread * sizeof *tid);
  for (started = 0; started < nthread; started++) {
    if (pthread_create(&tid[started], NULL, worker_main, &x) != 0) {
      break;
    }
  }
  if (started == 0) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "cannot start a ray-tracing thread");
  }
  for (int t = 0; t < started; t++) {
    pthread_join(tid[t], NULL);
  }
  if (x.status != RC_OK) {
    status = rc_error_set(err, x.status, NULL, 0, "%s", x.err.message);
    goto cleanup;
  }
  RC_TRY(rc_embree_check(bvh, err));
  if (x.next_append != x.nblock) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "ray tracing assembled %zu of %zu blocks", x.next_append,
            x.nblock);
  }
  for (int c = 0; c < nchan; c++) {
    rc_trace_channel *ch = &r->chan[c];
    ch->nnz = x.col[c].n / sizeof(uint32_t);
    ch->pnnz = x.pcol[c].n / sizeof(uint32_t);
    ch->col = rc_trace__take(&x.col[c]);
    ch->val = rc_trace__take(&x.val[c]);
    ch->fmom = rc_trace__take(&x.fmom[c]);
    ch->bval = rc_trace__take(&x.bval[c]);
    ch->pcol = rc_trace__take(&x.pcol[c]);
    ch->pval = rc_trace__take(&x.pval[c]);
    ch->pvar = rc_trace__take(&x.pm2[c]);
    ch->pmom = rc_trace__take(&x.pmom[c]);
    ch->ptorque = rc_trace__take(&x.ptor[c]);
  }
  if (x.record) {
    rc_trace_paths *p = &r->paths;
    p->npath = x.end.n;
    p->nevent = x.events.n / sizeof(uint32_t);
    p->event_first = rc_malloc((p->npath + 1) * sizeof *p->event_first);
    RC_CHECK_ALLOC(p->event_first, (p->npath + 1) * sizeof *p->event_first);
    const uint32_t *len = (const uint32_t *)x.plen_ev.p;
    p->event_first[0] = 0;
    for (size_t k = 0; k < p->npath; k++) {
      p->event_first[k + 1] = p->event_first[k] + len[k];
    }
    p->events = rc_trace__take(&x.events);
    p->end = rc_trace__take(&x.end);
    p->dir = rc_trace__take(&x.dir);
    p->moment = rc_trace__take(&x.moment);
  }
  r->rays_traced = atomic_load(&x.rays_traced);
  *out = r;
  r = NULL;
cleanup:
  if (x.out) {
    for (size_t b = 0; b < x.nblock; b++) {
      block_out_free(x.out[b]);
    }
  }
  if (x.spare) {
    for (size_t b = 0; b < x.nspare; b++) {
      block_out_free(x.spare[b]);
    }
  }
  for (int c = 0; c < 2; c++) {
    rc_trace__gfree(&x.col[c]);
    rc_trace__gfree(&x.val[c]);
    rc_trace__gfree(&x.fmom[c]);
    rc_trace__gfree(&x.bval[c]);
    rc_trace__gfree(&x.pcol[c]);
    rc_trace__gfree(&x.pval[c]);
    rc_trace__gfree(&x.pm2[c]);
    rc_trace__gfree(&x.pmom[c]);
    rc_trace__gfree(&x.ptor[c]);
  }
  rc_trace__gfree(&x.events);
  rc_trace__gfree(&x.end);
  rc_trace__gfree(&x.dir);
  rc_trace__gfree(&x.moment);
  rc_trace__gfree(&x.plen_ev);
  rc_free(x.out);
  rc_free(x.spare);
  rc_free(x.done);
  rc_free(x.block_face);
  rc_free(tid);
  if (x.res) {
    pthread_mutex_destroy(&x.lock);
  }
  rc_trace_destroy(&r);
  return status;
}

/* ------------------------------------------------------------------------ */
/* Merging rounds                                                            */

/* c = a + b, face by face (raw channels over the same faces). */
static int merge_channel(rc_trace_channel *c, const rc_trace_channel *a, const rc_trace_channel *b,
                         size_t nface, int groups) {
  size_t ng = (size_t)groups;
  if (!rc_trace__channel_alloc(c, nface) || !rc_trace__channel_alloc_groups(c, nface, groups)) {
    rc_trace__channel_free(c);
    return 0;
  }
  size_t nnz = a->nnz + b->nnz, pnnz = a->pnnz + b->pnnz;
  c->col = rc_malloc((nnz ? nnz : 1) * sizeof *c->col);
  c->val = rc_malloc((nnz ? nnz : 1) * sizeof *c->val);
  int fm = a->fmom != NULL && b->fmom != NULL;
  c->fmom = fm ? rc_malloc(3 * (nnz ? nnz : 1) * sizeof *c->fmom) : NULL;
  c->bval = rc_malloc(ng * (nnz ? nnz : 1) * sizeof *c->bval);
  c->pcol = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pcol);
  c->pval = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pval);
  c->pvar = rc_malloc((pnnz ? pnnz : 1) * sizeof *c->pvar);
  c->pmom = rc_malloc(3 * (pnnz ? pnnz : 1) * sizeof *c->pmom);
  c->ptorque = rc_malloc(3 * (pnnz ? pnnz : 1) * sizeof *c->ptorque);
  if (!c->col || !c->val || (fm && !c->fmom) || !c->bval || !c->pcol || !c->pval || !c->pvar ||
      !c->pmom || !c->ptorque) {
    rc_trace__channel_free(c);
    return 0;
  }
  size_t n = 0, pn = 0;
  for (size_t i = 0; i < nface; i++) {
    size_t p = a->row[i], pe = a->row[i + 1], q = b->row[i], qe = b->row[i + 1];
    while (p < pe || q < qe) {
      if (q >= qe || (p < pe && a->col[p] < b->col[q])) {
        c->col[n] = a->col[p];
        if (fm) {
          memcpy(c->fmom + 3 * n, a->fmom + 3 * p, 3 * sizeof(double));
        }
        memcpy(c->bval + ng * n, a->bval + ng * p, ng * sizeof(float));
        c->val[n++] = a->val[p++];
      } else if (p >= pe || b->col[q] < a->col[p]) {
        c->col[n] = b->col[q];
        if (fm) {
          memcpy(c->fmom + 3 * n, b->fmom + 3 * q, 3 * sizeof(double));
        }
        memcpy(c->bval + ng * n, b->bval + ng * q, ng * sizeof(float));
        c->val[n++] = b->val[q++];
      } else {
        c->col[n] = a->col[p];
        for (int d = 0; d < 3 && fm; d++) {
          c->fmom[3 * n + (size_t)d] = a->fmom[3 * p + (size_t)d] + b->fmom[3 * q + (size_t)d];
        }
        for (size_t g = 0; g < ng; g++) {
          c->bval[ng * n + g] = a->bval[ng * p + g] + b->bval[ng * q + g];
        }
        c->val[n++] = a->val[p++] + b->val[q++];
      }
    }
    c->row[i + 1] = n;
    p = a->prow[i], pe = a->prow[i + 1], q = b->prow[i], qe = b->prow[i + 1];
    while (p < pe || q < qe) {
      int from_a = q >= qe || (p < pe && a->pcol[p] <= b->pcol[q]);
      int from_b = p >= pe || (q < qe && b->pcol[q] <= a->pcol[p]);
      c->pcol[pn] = from_a ? a->pcol[p] : b->pcol[q];
      c->pval[pn] = (from_a ? a->pval[p] : 0.0) + (from_b ? b->pval[q] : 0.0);
      c->pvar[pn] = (from_a ? a->pvar[p] : 0.0) + (from_b ? b->pvar[q] : 0.0);
      for (int d = 0; d < 3; d++) {
        c->pmom[3 * pn + (size_t)d] = (from_a ? a->pmom[3 * p + (size_t)d] : 0.0) +
                                      (from_b ? b->pmom[3 * q + (size_t)d] : 0.0);
        c->ptorque[3 * pn + (size_t)d] = (from_a ? a->ptorque[3 * p + (size_t)d] : 0.0) +
                                         (from_b ? b->ptorque[3 * q + (size_t)d] : 0.0);
      }
      pn++;
      p += (size_t)from_a;
      q += (size_t)from_b;
    }
    c->prow[i + 1] = pn;
    c->escape[i] = a->escape[i] + b->escape[i];
    for (size_t g = 0; g < ng; g++) {
      c->besc[ng * i + g] = a->besc[ng * i + g] + b->besc[ng * i + g];
    }
    for (size_t g = 0; g < 3 * ng; g++) {
      c->bemom[3 * ng * i + g] = a->bemom[3 * ng * i + g] + b->bemom[3 * ng * i + g];
      c->betor[3 * ng * i + g] = a->betor[3 * ng * i + g] + b->betor[3 * ng * i + g];
    }
    c->escape_var[i] = a->escape_var[i] + b->escape_var[i];
    for (int d = 0; d < 3; d++) {
      c->emom[3 * i + (size_t)d] = a->emom[3 * i + (size_t)d] + b->emom[3 * i + (size_t)d];
      c->emom_var[3 * i + (size_t)d] =
          a->emom_var[3 * i + (size_t)d] + b->emom_var[3 * i + (size_t)d];
      c->etorque[3 * i + (size_t)d] = a->etorque[3 * i + (size_t)d] + b->etorque[3 * i + (size_t)d];
      c->rmom[3 * i + (size_t)d] = a->rmom[3 * i + (size_t)d] + b->rmom[3 * i + (size_t)d];
      c->rtorque[3 * i + (size_t)d] = a->rtorque[3 * i + (size_t)d] + b->rtorque[3 * i + (size_t)d];
    }
  }
  c->nnz = n;
  c->pnnz = pn;
  return 1;
}

/* Paths of a then b, face by face. */
static int merge_paths(rc_trace_paths *c, const rc_trace_paths *a, const rc_trace_paths *b,
                       size_t nface) {
  memset(c, 0, sizeof *c);
  c->npath = a->npath + b->npath;
  c->nevent = a->nevent + b->nevent;
  c->face_first = rc_malloc((nface + 1) * sizeof *c->face_first);
  c->event_first = rc_malloc((c->npath + 1) * sizeof *c->event_first);
  c->events = rc_malloc((c->nevent ? c->nevent : 1) * sizeof *c->events);
  c->end = rc_malloc(c->npath ? c->npath : 1);
  c->dir = rc_malloc(3 * (c->npath ? c->npath : 1) * sizeof *c->dir);
  c->moment = rc_malloc(3 * (c->npath ? c->npath : 1) * sizeof *c->moment);
  if (!c->face_first || !c->event_first || !c->events || !c->end || !c->dir || !c->moment) {
    paths_free(c);
    return 0;
  }
  size_t np = 0, ne = 0;
  c->face_first[0] = 0;
  c->event_first[0] = 0;
  for (size_t i = 0; i < nface; i++) {
    const rc_trace_paths *src[2] = {a, b};
    for (int s = 0; s < 2; s++) {
      const rc_trace_paths *p = src[s];
      for (size_t k = p->face_first[i]; k < p->face_first[i + 1]; k++) {
        size_t e0 = p->event_first[k], e1 = p->event_first[k + 1];
        memcpy(c->events + ne, p->events + e0, (e1 - e0) * sizeof *c->events);
        ne += e1 - e0;
        c->end[np] = p->end[k];
        memcpy(c->dir + 3 * np, p->dir + 3 * k, 3 * sizeof *c->dir);
        memcpy(c->moment + 3 * np, p->moment + 3 * k, 3 * sizeof *c->moment);
        c->event_first[++np] = ne;
      }
    }
    c->face_first[i + 1] = np;
  }
  return 1;
}

/* *a = *a + *b (raw); b is consumed. */
static rc_status merge_results(rc_trace_result *a, rc_trace_result *b, rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_channel c[2];
  rc_trace_paths p;
  memset(c, 0, sizeof c);
  memset(&p, 0, sizeof p);
  for (size_t k = 0; k < a->nchannel; k++) {
    if (!merge_channel(&c[k], &a->chan[k], &b->chan[k], a->nface, a->groups)) {
      for (size_t j = 0; j < k; j++) {
        rc_trace__channel_free(&c[j]);
      }
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory merging rounds of ray tracing");
    }
  }
  if (a->paths.face_first && !merge_paths(&p, &a->paths, &b->paths, a->nface)) {
    for (size_t j = 0; j < a->nchannel; j++) {
      rc_trace__channel_free(&c[j]);
    }
    RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory merging recorded paths");
  }
  for (size_t k = 0; k < a->nchannel; k++) {
    rc_trace__channel_free(&a->chan[k]);
    a->chan[k] = c[k];
  }
  if (a->paths.face_first) {
    paths_free(&a->paths);
    a->paths = p;
  }
  a->rays += b->rays;
  a->batches += b->batches;
  a->rays_traced += b->rays_traced;
cleanup:
  return status;
}

/* ------------------------------------------------------------------------ */
/* The entry point                                                           */

/* Largest err / max(value, floor) over the parts' factors and escapes of
 * every channel of a raw result. */
static rc_status worst_error(const rc_trace_result *r, const rc_mesh *m, double floor_,
                             double *worst, rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_parts *p = NULL;
  *worst = 0.0;
  for (size_t c = 0; c < r->nchannel; c++) {
    RC_TRY(rc_trace__aggregate(&p, r, m, (int)c, 1, err));
    size_t np = p->npart;
    for (size_t a = 0; a < np; a++) {
      if (p->area[a] <= 0.0) {
        continue;
      }
      for (size_t b = 0; b < np; b++) {
        double v = p->F[a * np + b], e = p->F_err[a * np + b];
        double rel = e / (v > floor_ ? v : floor_);
        *worst = rel > *worst ? rel : *worst;
      }
      double v = p->escape[a], e = p->escape_err[a];
      double rel = e / (v > floor_ ? v : floor_);
      *worst = rel > *worst ? rel : *worst;
    }
    rc_trace_parts_destroy(&p);
  }
cleanup:
  rc_trace_parts_destroy(&p);
  return status;
}

rc_status rc_trace_compute(rc_trace_result **out, const rc_mesh *m, const double *specular,
                           const double *phong, size_t nmat, const rc_trace_options *opt,
                           rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_options o;
  rc_embree *bvh = NULL;
  rc_trace_result *r = NULL, *more = NULL;
  uint8_t *active = NULL, *refl = NULL;
  *out = NULL;
  if (opt) {
    o = *opt;
  } else {
    rc_trace_options_default(&o);
  }
  if (o.max_rays == 0) {
    o.max_rays = 64 * o.rays;
  }
  RC_TRY(check_options(&o, err));
  if (m->nfacet == 0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "cannot compute exchange factors of an empty mesh");
  }
  if (m->nfacet > (size_t)(UINT32_MAX / 2) - 1) {
    RC_FAIL(RC_ERR_LIMIT, NULL, 0, "%zu facets: the exchange factors handle at most %u", m->nfacet,
            (unsigned)(UINT32_MAX / 2 - 1));
  }
  if (specular) {
    if (phong == NULL) {
      RC_FAIL(RC_ERR_INPUT, NULL, 0, "specular reflectances given without Phong exponents");
    }
    for (size_t k = 0; k < nmat; k++) {
      if (!(specular[k] >= 0.0 && specular[k] <= 1.0)) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0, "material %zu: specular reflectance %g is not in [0, 1]", k,
                specular[k]);
      }
      if (!(phong[k] >= 0.0 && isfinite(phong[k]))) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0, "material %zu: Phong exponent %g must be finite and >= 0", k,
                phong[k]);
      }
    }
    for (size_t f = 0; f < m->nfacet; f++) {
      if (m->mat_front[f] >= nmat || m->mat_back[f] >= nmat) {
        RC_FAIL(RC_ERR_INPUT, NULL, 0,
                "facet %zu names materials %u/%u but only %zu reflectances were given", f,
                m->mat_front[f], m->mat_back[f], nmat);
      }
    }
  }
  size_t nface = 2 * m->nfacet, nactive = 0;
  active = rc_malloc(nface);
  RC_CHECK_ALLOC(active, nface);
  for (size_t i = 0; i < nface; i++) {
    active[i] = (uint8_t)rc_trace__face_active(m, i);
    nactive += active[i];
  }
  int nchan = 1;
  if (o.specular && specular) {
    refl = rc_calloc(m->nfacet, 1);
    RC_CHECK_ALLOC(refl, m->nfacet);
    for (size_t f = 0; f < m->nfacet; f++) {
      refl[f] = (uint8_t)((specular[m->mat_front[f]] > 0.0 ? 1 : 0) |
                          (specular[m->mat_back[f]] > 0.0 ? 2 : 0));
      nchan = refl[f] ? 2 : nchan;
    }
  }
  double t0 = rc_trace__now();
  RC_TRY(rc_embree_create(&bvh, m, o.threads, err));
  double t1 = rc_trace__now();
  RC_TRY(
      run_round(&r, m, bvh, &o, specular, phong, refl, nchan, active, nactive, 0, o.batches, err));
  r->rounds = 1;
  r->tolerance_met = 1;
  if (o.tolerance > 0.0 && nactive > 0) {
    for (;;) {
      double worst;
      RC_TRY(worst_error(r, m, o.tolerance_floor, &worst, err));
      r->max_rel_error = worst;
      if (worst <= o.tolerance) {
        r->tolerance_met = 1;
        break;
      }
      size_t step = (size_t)o.batches * rays_per_batch(&o);
      if (r->rays + step > o.max_rays) {
        r->tolerance_met = 0;
        break;
      }
      /* error ~ N^(-1/2): rays needed ~ N (worst / tol)^2 */
      double want = (double)r->rays * (worst / o.tolerance) * (worst / o.tolerance);
      size_t extra_rounds = (size_t)ceil((want - (double)r->rays) / (double)step);
      extra_rounds = extra_rounds < 1 ? 1 : extra_rounds;
      size_t room = (o.max_rays - r->rays) / step;
      extra_rounds = extra_rounds < room ? extra_rounds : room;
      RC_TRY(run_round(&more, m, bvh, &o, specular, phong, refl, nchan, active, nactive, r->batches,
                       (int)extra_rounds * o.batches, err));
      RC_TRY(merge_results(r, more, err));
      rc_trace_destroy(&more);
      r->rounds++;
    }
  }
  rc_trace__finalize(r);
  r->hash = rc_trace_hash(m, specular, phong, nmat, &o);
  r->build_seconds = t1 - t0;
  r->trace_seconds = rc_trace__now() - t1;
  *out = r;
  r = NULL;
cleanup:
  rc_trace_destroy(&r);
  rc_trace_destroy(&more);
  rc_embree_destroy(&bvh);
  rc_free(active);
  rc_free(refl);
  return status;
}

rc_status rc_trace_primary_rays(const rc_mesh *m, const rc_trace_options *opt, size_t face_begin,
                                size_t face_end, float *org, float *dir, size_t cap, size_t *nrays,
                                rc_error *err) {
  rc_status status = RC_OK;
  rc_trace_options o;
  if (opt) {
    o = *opt;
  } else {
    rc_trace_options_default(&o);
  }
  *nrays = 0;
  RC_TRY(check_options(&o, err));
  double offset = o.offset_epsilon * rc_mesh_size(m);
  size_t n = rays_per_batch(&o), w = 0;
  face_end = face_end < 2 * m->nfacet ? face_end : 2 * m->nfacet;
  for (size_t face = face_begin; face < face_end && w < cap; face++) {
    if (!rc_trace__face_active(m, face)) {
      continue;
    }
    emitter em;
    emitter_init(&em, m, face, offset);
    for (int b = 0; b < o.batches && w < cap; b++) {
      rc_qmc_walk walk;
      rc_qmc_walk_init(&walk, batch_seed(o.seed, face, b));
      for (uint32_t k = 0; k < n && w < cap; k++) {
        if (k) {
          rc_qmc_walk_next(&walk, k);
        }
        rc_vec3 p, d;
        primary_ray(&em, &walk, &p, &d);
        org[3 * w] = (float)p.x;
        org[3 * w + 1] = (float)p.y;
        org[3 * w + 2] = (float)p.z;
        dir[3 * w] = (float)d.x;
        dir[3 * w + 1] = (float)d.y;
        dir[3 * w + 2] = (float)d.z;
        w++;
      }
    }
  }
  *nrays = w;
cleanup:
  return status;
}
