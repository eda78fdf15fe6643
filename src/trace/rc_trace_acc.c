/*
 * rc_trace_acc.c -- the per-thread accumulators and workspace of the tracing
 * engine (types and invariants in rc_trace_work.h), and the growable byte
 * buffers (rc_trace_gbuf, rc_trace_impl.h) the rows are written to.
 *
 * rc_trace_gbuf: p holds cap bytes of which the first n are used; pushing grows cap
 * to the next power of two (at least 256, rc_array_capacity) that holds the
 * bytes, so n appends cost O(n) copies; a buffer emptied by setting n = 0
 * keeps its storage (hence the capacity field, which rc_array.h does not
 * keep).
 * rc_trace__take hands the storage over, shrunk to n bytes.
 *
 * acc: a key is in the table iff slot[h] == e for its probe position h and
 * key[e] == key; entries 0..n-1 are dense and in insertion order.  The
 * workspace's sort scratch sk/si/tk/ti holds scap entries each.
 */
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "../core/rc_array.h"
#include "rc_trace_work.h"

int rc_trace__push(rc_trace_gbuf *b, const void *src, size_t bytes) {
  if (b->n + bytes > b->cap) {
    /* the next power of two that holds the bytes, at least 256 (cap is 0 or
     * such a power: the doubling from cap gives the same) */
    size_t need = b->n + bytes;
    size_t cap = rc_array_capacity(need > 256 ? need : 256);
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

void *rc_trace__take(rc_trace_gbuf *b) {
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

void rc_trace__gfree(rc_trace_gbuf *b) {
  rc_free(b->p);
  b->p = NULL;
  b->n = b->cap = 0;
}

void rc_trace__acc_free(acc *a) {
  rc_free(a->slot);
  rc_free(a->key);
  rc_free(a->val);
  rc_free(a->mom);
  rc_free(a->bv);
  rc_free(a->pos);
  memset(a, 0, sizeof *a);
}

int rc_trace__acc_init(acc *a, size_t expect, int ng) {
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
    rc_trace__acc_free(a);
    return 0;
  }
  memset(a->slot, 0xff, cap * sizeof *a->slot);
  return 1;
}

/* Double the table (rehash). */
int rc_trace__acc_grow(acc *a) {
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

void rc_trace__acc_clear(acc *a) {
  for (size_t e = 0; e < a->n; e++) {
    a->slot[a->pos[e]] = EMPTY_SLOT;
  }
  a->n = 0;
}

void rc_trace__pacc_free(pacc *p) {
  rc_free(p->w);
  rc_free(p->mom);
  rc_free(p->tor);
  rc_free(p->hit);
  rc_free(p->touched);
  memset(p, 0, sizeof *p);
}

int rc_trace__pacc_init(pacc *p, size_t npart, size_t nbatch) {
  memset(p, 0, sizeof *p);
  p->npart = npart;
  p->nbatch = nbatch;
  p->w = rc_calloc(npart * nbatch, sizeof *p->w);
  p->mom = rc_calloc(3 * npart, sizeof *p->mom);
  p->tor = rc_calloc(3 * npart, sizeof *p->tor);
  p->hit = rc_calloc(npart, 1);
  p->touched = rc_malloc(npart * sizeof *p->touched);
  if (!p->w || !p->mom || !p->tor || !p->hit || !p->touched) {
    rc_trace__pacc_free(p);
    return 0;
  }
  return 1;
}

/* LSD radix sort of (key, idx) pairs by key, 8 bits a pass, `passes` passes
 * (enough for the largest key); tk/ti scratch of n. Stable. */
void rc_trace__radix_sort(uint32_t *key, uint32_t *idx, uint32_t *tk, uint32_t *ti, size_t n,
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

int rc_trace__passes_for(size_t maxkey) {
  int p = 1;
  while (p < 4 && (maxkey >> (8 * p)) != 0) {
    p++;
  }
  return p;
}

void rc_trace__worker_free(worker *w) {
  for (int c = 0; c < 2; c++) {
    rc_trace__acc_free(&w->tab[c]);
    rc_trace__pacc_free(&w->part[c]);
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

int rc_trace__worker_init(worker *w, round_ctx *x) {
  memset(w, 0, sizeof *w);
  w->x = x;
  size_t rays = (size_t)x->nb * x->n;
  for (int c = 0; c < x->nchan; c++) {
    if (!rc_trace__acc_init(&w->tab[c], c == 0 ? rays : 2 * rays, x->ng) ||
        !rc_trace__pacc_init(&w->part[c], x->npart, (size_t)x->nb)) {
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
int rc_trace__worker_scratch(worker *w, size_t n) {
  if (n <= w->scap) {
    return 1;
  }
  /* scap is 0 or a power of two (rc_array_capacity), so each array holds
   * rc_array_capacity(scap) = scap entries and grows to the next power of
   * two at or above n */
  uint32_t **arr[4] = {&w->sk, &w->si, &w->tk, &w->ti};
  int ok = 1;
  for (int k = 0; k < 4; k++) {
    void *p = *arr[k];
    if (rc_array_reserve(&p, w->scap, n, sizeof(uint32_t))) {
      *arr[k] = p;
    } else {
      ok = 0;
    }
  }
  if (!ok) {
    return 0;
  }
  w->scap = rc_array_capacity(n);
  return 1;
}
