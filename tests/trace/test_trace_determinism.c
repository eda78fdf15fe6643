/*
 * test_trace_determinism.c -- results do not depend on the thread count, and
 * the reciprocity/closure enforcement leaves defects at rounding level.
 *   1. an obstructed scene (a box interior holding randomly oriented
 *      two-sided plates, one reflecting material, paths recorded) traced at
 *      1, 2 and 3 threads: every array of both channels and of the paths is
 *      byte-identical;
 *   2. rc_trace_symmetrize on both channels: reciprocity (Eq. 10g of
 *      docs/theory.md) and closure (Eq. 10c) defects <= 1e-12 afterwards,
 *      E_i >= 0, and the per-part factors move by less than their
 *      statistical error allows;
 *   3. the tolerance option: rounds are added until the per-part relative
 *      errors meet the target.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_test.h"
#include "trace_geom.h"

/* A small deterministic generator for the plates (not the tracer's). */
static double lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* Box interior (part 0, sides = back, material 1: specular) with `nplates`
 * random plates (parts 1.., both sides, material 0: diffuse). */
static rc_mesh *plate_box(int nplates, int cells) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 1, 1, RC_SIDE_BACK);
  tg_box(m, rc_v3(-1, -1, -1), rc_v3(1, 1, 1), cells);
  uint64_t s = 42;
  for (int k = 0; k < nplates; k++) {
    tg_part(m, 0, 0, RC_SIDE_BOTH);
    rc_vec3 c = rc_v3(1.4 * lcg(&s) - 0.7, 1.4 * lcg(&s) - 0.7, 1.4 * lcg(&s) - 0.7);
    rc_vec3 a = rc_v3_normalize(rc_v3(lcg(&s) - 0.5, lcg(&s) - 0.5, lcg(&s) - 0.5));
    rc_vec3 b = rc_v3_normalize(rc_v3(lcg(&s) - 0.5, lcg(&s) - 0.5, lcg(&s) - 0.5));
    b = rc_v3_normalize(rc_v3_sub(b, rc_v3_scale(a, rc_v3_dot(a, b))));
    double size = 0.2 + 0.2 * lcg(&s);
    rc_vec3 eu = rc_v3_scale(a, size), ev = rc_v3_scale(b, size);
    tg_quad(m, rc_v3_sub(c, rc_v3_scale(rc_v3_add(eu, ev), 0.5)), eu, ev, 2, 2);
  }
  tg_end(m);
  return m;
}

#define SAME(a, b, n) ((n) == 0 || memcmp((a), (b), (n)) == 0)

static int same_channel(const rc_trace_channel *a, const rc_trace_channel *b, size_t nface) {
  return a->nnz == b->nnz && a->pnnz == b->pnnz &&
         SAME(a->row, b->row, (nface + 1) * sizeof(size_t)) &&
         SAME(a->col, b->col, a->nnz * sizeof(uint32_t)) &&
         SAME(a->val, b->val, a->nnz * sizeof(double)) &&
         SAME(a->escape, b->escape, nface * sizeof(double)) &&
         SAME(a->escape_var, b->escape_var, nface * sizeof(double)) &&
         SAME(a->emom, b->emom, 3 * nface * sizeof(double)) &&
         SAME(a->emom_var, b->emom_var, 3 * nface * sizeof(double)) &&
         SAME(a->etorque, b->etorque, 3 * nface * sizeof(double)) &&
         SAME(a->rmom, b->rmom, 3 * nface * sizeof(double)) &&
         SAME(a->rtorque, b->rtorque, 3 * nface * sizeof(double)) &&
         SAME(a->prow, b->prow, (nface + 1) * sizeof(size_t)) &&
         SAME(a->pcol, b->pcol, a->pnnz * sizeof(uint32_t)) &&
         SAME(a->pval, b->pval, a->pnnz * sizeof(double)) &&
         SAME(a->pvar, b->pvar, a->pnnz * sizeof(double)) &&
         SAME(a->pmom, b->pmom, 3 * a->pnnz * sizeof(double)) &&
         SAME(a->ptorque, b->ptorque, 3 * a->pnnz * sizeof(double));
}

static int same_paths(const rc_trace_paths *a, const rc_trace_paths *b, size_t nface) {
  return a->npath == b->npath && a->nevent == b->nevent &&
         SAME(a->face_first, b->face_first, (nface + 1) * sizeof(size_t)) &&
         SAME(a->event_first, b->event_first, (a->npath + 1) * sizeof(size_t)) &&
         SAME(a->events, b->events, a->nevent * sizeof(uint32_t)) &&
         SAME(a->end, b->end, a->npath) && SAME(a->dir, b->dir, 3 * a->npath * sizeof(double)) &&
         SAME(a->moment, b->moment, 3 * a->npath * sizeof(double));
}

/* 2. symmetrisation of both channels of r1 (traced on m with reflectances spec) */
static void check_symmetrize(rc_trace_result *r1, rc_mesh *m, const double *spec) {
  for (int c = 0; c < 2; c++) {
    rc_trace_parts *before = tg_parts(r1, m, c);
    rc_trace_sym_report rep;
    rc_error err;
    rc_error_clear(&err);
    tg_ok(rc_trace_symmetrize(r1, m, spec, 2, c, &rep, &err), &err, "symmetrize");
    printf("  channel %d: reciprocity %.2e -> %.2e, closure %.2e -> %.2e; fitting: %d sweeps, "
           "row sums within %.1e of the traced ones, %zu rows scaled\n",
           c, rep.reciprocity_before, rep.reciprocity_after, rep.closure_before, rep.closure_after,
           rep.iterations, rep.target_defect, rep.scaled_rows);
    RC_CHECK(rep.reciprocity_after <= 1e-12, "reciprocity after %g", rep.reciprocity_after);
    RC_CHECK(rep.closure_after <= 1e-12, "closure after %g", rep.closure_after);
    RC_CHECK(rep.reciprocity_before > 1e-6, "there was something to fix (%g)",
             rep.reciprocity_before);
    RC_CHECK(rep.closure_before <= 1e-12, "traced rows close (%g)", rep.closure_before);
    const rc_trace_channel *ch = rc_trace_channel_get(r1, c);
    /* independent check of reciprocity on every stored pair */
    double worst = 0, Emin = 1;
    for (size_t i = 0; i < r1->nface; i++) {
      if (!r1->active[i]) {
        continue;
      }
      Emin = fmin(Emin, ch->escape[i]);
      for (size_t k = ch->row[i]; k < ch->row[i + 1]; k++) {
        size_t j = ch->col[k];
        if (!r1->active[j]) {
          continue;
        }
        double wi = 1, wj = 1;
        if (c == 1) {
          wi = 1 - spec[(i & 1) ? m->mat_back[i >> 1] : m->mat_front[i >> 1]];
          wj = 1 - spec[(j & 1) ? m->mat_back[j >> 1] : m->mat_front[j >> 1]];
        }
        double gij = m->area[i >> 1] * ch->val[k] / wj;
        double gji = m->area[j >> 1] * rc_trace_factor(ch, j, i) / wi;
        worst = fmax(worst, fabs(gij - gji) / fmax(m->area[i >> 1], m->area[j >> 1]));
      }
    }
    RC_CHECK(worst <= 1e-12, "recomputed reciprocity defect %g", worst);
    RC_CHECK(Emin >= 0.0, "escape stays >= 0 (min %g)", Emin);
    /* the scene is closed: nothing may leak after symmetrisation */
    double Emax = 0;
    for (size_t i = 0; i < r1->nface; i++) {
      Emax = r1->active[i] ? fmax(Emax, ch->escape[i]) : Emax;
    }
    RC_CHECK(Emax < 1e-12, "closed scene stays closed (max E %g)", Emax);
    rc_trace_parts *after = tg_parts(r1, m, c);
    /* the corrections are of the size of the statistical errors: RMS of
     * (change / standard error) over the part pairs near 1, worst below 8
     * (the 4-batch error estimates of single pairs are themselves noisy) */
    double dev = 0, rms = 0;
    size_t np2 = after->npart * after->npart;
    for (size_t k = 0; k < np2; k++) {
      double e = fmax(before->F_err[k], 1e-4);
      double z = fabs(after->F[k] - before->F[k]) / e;
      dev = fmax(dev, z);
      rms += z * z;
    }
    rms = sqrt(rms / (double)np2);
    printf("  channel %d: part factors moved by %.2f standard errors RMS, %.2f at most\n", c, rms,
           dev);
    RC_CHECK(rms < 2.0 && dev < 8.0, "symmetrisation moves part factors by %g sigma RMS, %g max",
             rms, dev);
    rc_trace_parts_destroy(&before);
    rc_trace_parts_destroy(&after);
  }
}

static void check_rounds(rc_mesh *m) {
  rc_trace_options ot;
  rc_trace_options_default(&ot);
  ot.rays = 100;
  ot.threads = 2;
  ot.tolerance = 2e-2;
  ot.tolerance_floor = 0.05;
  ot.max_rays = 100 * 256;
  rc_trace_result *q = tg_trace(m, NULL, NULL, 0, &ot);
  printf("  tolerance %.0e: %d rounds, %zu rays/face, worst relative error %.2e, met %d\n",
         ot.tolerance, q->rounds, q->rays, q->max_rel_error, q->tolerance_met);
  RC_CHECK(q->rounds > 1 && q->rays > 100, "rounds were added (%d)", q->rounds);
  RC_CHECK(q->tolerance_met && q->max_rel_error <= ot.tolerance, "tolerance met (%g)",
           q->max_rel_error);
  /* the reported error is what the final aggregation gives */
  rc_trace_parts *p = tg_parts(q, m, RC_TRACE_DIRECT);
  double worst = 0;
  for (size_t a = 0; a < p->npart; a++) {
    for (size_t b = 0; b < p->npart; b++) {
      double v = p->F[a * p->npart + b];
      worst = fmax(worst, p->F_err[a * p->npart + b] / fmax(v, ot.tolerance_floor));
    }
    worst = fmax(worst, p->escape_err[a] / fmax(p->escape[a], ot.tolerance_floor));
  }
  RC_CHECK_CLOSE(worst, q->max_rel_error, 1e-9, 0.0, "reported worst error");
  /* the sums of the rounds still close ray by ray */
  const rc_trace_channel *c = rc_trace_channel_get(q, 0);
  double wc = 0;
  for (size_t i = 0; i < q->nface; i++) {
    if (q->active[i]) {
      double s = c->escape[i];
      for (size_t k = c->row[i]; k < c->row[i + 1]; k++) {
        s += c->val[k];
      }
      wc = fmax(wc, fabs(s - 1));
    }
  }
  RC_CHECK(wc < 1e-12, "closure after rounds %g", wc);
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&q);
}

int main(void) {
  double spec[2] = {0.0, 0.4}, phong[2] = {1e6, 20.0};
  rc_mesh *m = plate_box(40, 4);
  printf("determinism: %zu facets, %zu parts\n", m->nfacet, m->npart);
  rc_trace_options o;
  rc_trace_options_default(&o);
  o.rays = 400;
  o.record_paths = 1;
  rc_trace_result *r[3];
  for (int t = 0; t < 3; t++) {
    o.threads = t + 1;
    r[t] = tg_trace(m, spec, phong, 2, &o);
    printf("  %d thread(s): %.3f s, %llu rays\n", t + 1, r[t]->trace_seconds,
           (unsigned long long)r[t]->rays_traced);
  }
  RC_CHECK(r[0]->nchannel == 2, "specular channel traced");
  RC_CHECK(r[0]->paths.npath > 0, "paths recorded (%zu)", r[0]->paths.npath);
  for (int t = 1; t < 3; t++) {
    for (size_t c = 0; c < 2; c++) {
      RC_CHECK(same_channel(&r[0]->chan[c], &r[t]->chan[c], r[0]->nface),
               "channel %zu bit-identical at 1 and %d threads", c, t + 1);
    }
    RC_CHECK(same_paths(&r[0]->paths, &r[t]->paths, r[0]->nface),
             "paths bit-identical at 1 and %d threads", t + 1);
    RC_CHECK(r[0]->rays_traced == r[t]->rays_traced, "same number of rays");
  }
  /* another seed gives another (but statistically equal) result */
  {
    rc_trace_options o2 = o;
    o2.seed = 2;
    o2.threads = 2;
    rc_trace_result *q = tg_trace(m, spec, phong, 2, &o2);
    RC_CHECK(!same_channel(&r[0]->chan[0], &q->chan[0], r[0]->nface), "seed changes the rays");
    rc_trace_destroy(&q);
  }
  /* rtcIntersect1 and packets give the same first hits as the default
   * streams */
  for (int mode = 0; mode <= 2; mode += 2) {
    rc_trace_options o3 = o;
    o3.threads = 2;
    o3.intersect = mode;
    rc_trace_result *q = tg_trace(m, spec, phong, 2, &o3);
    int same = same_channel(&r[0]->chan[0], &q->chan[0], r[0]->nface) &&
               same_channel(&r[0]->chan[1], &q->chan[1], r[0]->nface);
    printf("  intersect mode %d: %s the default (stream) result (%.3f s)\n", mode,
           same ? "identical to" : "differs from", q->trace_seconds);
    RC_CHECK(same, "intersect mode %d gives identical results", mode);
    rc_trace_destroy(&q);
  }

  /* 2. symmetrisation */
  check_symmetrize(r[1], m, spec);
  for (int t = 0; t < 3; t++) {
    rc_trace_destroy(&r[t]);
  }

  /* 3. tolerance rounds */
  check_rounds(m);
  rc_mesh_destroy(&m);
  return rc_test_summary("trace_determinism");
}
