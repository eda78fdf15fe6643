/*
 * rc_trace_face.c -- tracing one face: the wave loop, specular reflection
 * and the recording of specular paths, then the emission of the face's rows
 * (types in rc_trace_work.h, the maths in rc_trace.h).
 *
 * Per face, rays are traced in waves of RC_TRACE_WAVE: new primary rays fill
 * the wave behind the specular continuations of the previous wave; the whole
 * wave goes to Embree at once (rc_trace_embree_intersect, in the configured mode)
 * and its hits are processed in wave order.  Hits are accumulated per face
 * into open-addressing tables keyed by the face hit, and per part into dense
 * arrays; at the end of the face both are sorted by key (LSD radix sort) and
 * emitted as CSR rows.
 *
 * Invariants.  Within a wave, the continuing rays are compacted to the front
 * in wave order; the events of wave slot s are ev[s * (max_bounces + 1) ..]
 * (nev[s] of them).  A path is recorded (record_path) when it ends after at
 * least one reflection; the face's recorded paths go to the block's path
 * buffers in the order they end, which depends only on the face's rays.
 * Every accumulator is empty again after rc_trace__emit_face.
 */
#include <math.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "rc_trace_work.h"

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
static int specular_hit(worker *w, size_t face, wstate *s, rc_trace_embree_ray *r, uint32_t f,
                        int side, uint32_t j, int *ne, uint32_t *ev, int i, int *keep) {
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
    rc_trace_qmc_shuffled2(s->k,
                           rc_trace_qmc_hash3(batch_seed(o->seed, face, x->b0 + (int)s->b), 1000u,
                                              (uint64_t)s->bounce),
                           &u0, &u1);
    wo = rc_trace_qmc_phong_dir(u0, u1, mir, x->phong[mat]);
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
int rc_trace__trace_face(worker *w, size_t face) {
  round_ctx *x = w->x;
  const rc_mesh *m = x->m;
  const rc_trace_options *o = x->opt;
  const int spec = x->nchan > 1;
  const size_t evstride = (size_t)o->max_bounces + 1;
  const uint32_t self = (uint32_t)(face >> 1);
  emitter em;
  rc_trace__emitter_init(&em, m, face, x->offset);
  rc_trace_qmc_walk walk;
  uint32_t nb = (uint32_t)x->nb, b = 0, k = 0; /* next primary ray: batch b, index k */
  uint64_t bseed = batch_seed(o->seed, face, x->b0);
  int count = 0; /* rays in the wave */
  for (;;) {
    /* fill the wave with primary rays behind the continuations */
    while (count < RC_TRACE_WAVE && b < nb) {
      if (k == 0) {
        bseed = batch_seed(o->seed, face, x->b0 + (int)b);
        rc_trace_qmc_walk_init(&walk, bseed);
      } else {
        rc_trace_qmc_walk_next(&walk, k);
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
      rc_trace_embree_ray *r = &w->er[count];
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
    rc_trace_embree_intersect(x->bvh, w->er, (size_t)count, (rc_trace_embree_mode)o->intersect);
    w->rays += (uint64_t)count;
    int next = 0; /* continuing rays are compacted to the front */
    for (int i = 0; i < count; i++) {
      /* slot i is only read here; slots < i may be overwritten by the
       * compaction, slot i itself only when it continues in place */
      wstate *s = &w->ws[i];
      rc_trace_embree_ray *r = &w->er[i];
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
int rc_trace__emit_face(worker *w, block_out *o, size_t face) {
  round_ctx *x = w->x;
  rc_trace_result *res = x->res;
  size_t nb = (size_t)x->nb;
  double inv_n = 1.0 / (double)x->n;
  for (int c = 0; c < x->nchan; c++) {
    acc *a = &w->tab[c];
    /* face row, sorted by column */
    if (!rc_trace__worker_scratch(w, a->n > w->part[c].nt ? a->n : w->part[c].nt)) {
      return 0;
    }
    for (size_t e = 0; e < a->n; e++) {
      w->sk[e] = a->key[e];
      w->si[e] = (uint32_t)e;
    }
    rc_trace__radix_sort(w->sk, w->si, w->tk, w->ti, a->n, rc_trace__passes_for(x->nface - 1));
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
    rc_trace__acc_clear(a);
    /* part row */
    pacc *p = &w->part[c];
    for (size_t e = 0; e < p->nt; e++) {
      w->sk[e] = p->touched[e];
      w->si[e] = (uint32_t)e;
    }
    rc_trace__radix_sort(w->sk, w->si, w->tk, w->ti, p->nt,
                         rc_trace__passes_for(x->npart ? x->npart - 1 : 0));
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
int rc_trace__emit_empty(round_ctx *x, block_out *o) {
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
