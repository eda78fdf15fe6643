/*
 * rc_plfast.h -- one reflection step of the pointlike method for all
 * entries at once, with far receivers by a fixed rule (the default
 * `--reflectors farfield` of rc_pointlike.h; docs/theory.md, section 8,
 * Eq. 8.1).
 *
 * Sites.  A site is a face i = 2 f + side carrying pointlike reflectors at
 * its facet's centroid y (normal n = the face's normal) for one or more
 * entries: for entry e a diffuse one of unit-k power pd_e (a Lambertian
 * emitter, paper Eq. S_rd) and a specular one of unit-k power ps_e about
 * the mirror direction r_e (a Phong emitter, paper Eq. S_rs); pd_e or ps_e
 * is 0 where the entry has none.  They are the reflectors of
 * rc_pointlike.h; only their integration over the receiving facets changes.
 *
 * Pairs.  For every receiving facet g != f (area > 0), with centroid c,
 * circumradius R about c, d = |c - y|:
 *   - g edge-on to y (|n_g . (y - v_0)| <= delta) or wholly behind the
 *     site's plane (n . (v_k - y) <= delta for its three vertices): nothing;
 *   - near: a vertex behind the plane, R > far_ratio d, or the four
 *     visibility probes (the centroid and points 1e-3 of the way in from the
 *     vertices) disagree: the adaptive quadrature of rc_plquad.h, the
 *     diffuse reflector once for all entries (its field does not depend on
 *     the entry), the specular one per entry;
 *   - far (all probes lit; all shadowed gives nothing): the 7-point degree-5
 *     rule on g, without further shadow rays, the diffuse field once for all
 *     entries; a Phong lobe on 4^k congruent sub-triangles, k the least with
 *     R / 2^k <= far_ratio d / max(1, sqrt(alpha)) (its width), k <= 4 (else
 *     near), and no lobe whose cone misses g (rc_plquad.h's lobe cut).
 * The error of the far rule is the difference of the 7-point rule from the
 * exact integral, O((R/d)^6) for the smooth field of a point seen by all of
 * g, plus what the probes miss of a shadow edge inside g (docs/theory.md,
 * Eq. 8.1); the test tests/pointlike/test_pl_fast.c measures both against
 * the exact path.
 *
 * Threads.  The receiving facets are shared in blocks of RC_PLFAST_BLOCK
 * among the context's workers; each face's sums run over the sites in
 * their order, and the per-block sums are added in block order, so results
 * are bit-identical at any thread count.
 */
#ifndef RC_PLFAST_H
#define RC_PLFAST_H

#include <stddef.h>
#include <stdint.h>

#include "rc_plquad.h"

#define RC_PLFAST_BLOCK 16

typedef struct rc_plfast_refl {
  uint32_t entry; /* the entry, 0 .. nentry-1 */
  double pd;      /* W, unit-k diffuse reflector power (its face's incident power) or 0 */
  double ps;      /* W, unit-k specular reflector power, or 0 */
  rc_vec3 axis;   /* unit mirror direction of the specular reflector */
} rc_plfast_refl;

typedef struct rc_plfast_site {
  uint32_t face;           /* 2 f + side */
  uint32_t mat;            /* the face's material */
  rc_vec3 normal;          /* the face's unit normal (n of the back face = -n_f) */
  double kd, ks;           /* scales of the diffuse and specular light into the books */
  double alpha;            /* Phong exponent */
  size_t first, count;     /* its reflectors: refl[first .. first + count) */
} rc_plfast_site;

typedef struct rc_plfast_step {
  size_t nentry, nmat;
  size_t nsite;
  const rc_plfast_site *site;
  const rc_plfast_refl *refl;
  rc_pl_norm norm;  /* Phong normalisation */
  double far_ratio; /* R/d below which a receiver is far (default of rc_pointlike: 0.2) */
  /* out (zeroed by the caller): per entry e, En[e] (2 nf) and Mn[e] (6 nf),
   * the light of this step's reflectors arriving at every face, scaled by
   * the site's kd and ks (W); U (6 nentry nmat, if not NULL): U[6 (e nmat
   * + m) + 3 l + k] the momentum flux of the unit-k reflectors of sites of
   * material m, l = 0 diffuse, 1 specular (W; the force is U / c) */
  double **En, **Mn;
  double *U;
  /* counters (added to) */
  uint64_t pairs, cells; /* (site, facet) pairs that received light; leaf cells */
  /* progress: called by the calling thread after each block it finishes with
   * the fraction of the blocks done (may be NULL) */
  void (*progress)(void *ctx, double fraction);
  void *progress_ctx;
} rc_plfast_step;

/*
 * Integrate the step's reflectors over the mesh of c (see above).  Quadrature
 * statistics are added to *st.  Failure: RC_ERR_NOMEM; RC_ERR_LIBRARY (Embree).
 */
rc_status rc_plfast_run(rc_pl_context *c, const rc_mesh *m, const rc_embree *bvh,
                        rc_plfast_step *step, rc_pl_stats *st, rc_error *err);

#endif /* RC_PLFAST_H */
