/*
 * rc_tess_round.c -- the round primitives of the tessellator (rc_tess_priv.h):
 * disk, cylinder, cone, prism, sphere and paraboloid as the loop (the unit
 * circle at S angles, or the prism's n-gon) swept along the meridian
 * profile, rings joined by bands of 2 S triangles and fans at the poles
 * (layout and front normals in rc_tess.c's header).  Pieces share their
 * corner points: capped solids are watertight by construction.
 */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "rc_tess_priv.h"

static piece line_piece(double r0, double z0, double r1, double z1, int n) {
  piece q = {PIECE_LINE, r0, z0, r1, z1, n, 0.0, 0.0};
  return q;
}

/* Lay out the profile of a round primitive (see the file header); returns 0
 * for kinds that have none. */
int rc_mesh_tess_profile_setup(profile *pf, const rc_scene_primitive *p,
                               const rc_mesh_tess_resolution *res) {
  memset(pf, 0, sizeof *pf);
  pf->nloop = (double)res->segments;
  double L = p->length;
  switch (p->kind) {
  case RC_PRIM_DISK:
    pf->pc[pf->npiece++] = line_piece(p->inner_radius, 0.0, p->radius, 0.0, res->rings);
    return 1;
  case RC_PRIM_PRISM:
  case RC_PRIM_CYLINDER:
    if (p->kind == RC_PRIM_PRISM) {
      pf->prism_n = p->nsides;
      pf->per_side = res->segments;
      pf->nloop = (double)p->nsides * (double)res->segments;
    }
    /* top cap outward from the centre, side downward, bottom cap inward:
     * t_profile x t_loop is then +z, radial outward, -z. */
    if (p->caps & RC_CAPS_TOP) {
      pf->pc[pf->npiece++] = line_piece(0.0, L, p->radius, L, res->rings);
    }
    pf->pc[pf->npiece++] = line_piece(p->radius, L, p->radius, 0.0, res->divisions[0]);
    if (p->caps & RC_CAPS_BOTTOM) {
      pf->pc[pf->npiece++] = line_piece(p->radius, 0.0, 0.0, 0.0, res->rings);
    }
    return 1;
  case RC_PRIM_CONE:
    if ((p->caps & RC_CAPS_TOP) && p->top_radius > 0.0) {
      pf->pc[pf->npiece++] = line_piece(0.0, L, p->top_radius, L, res->rings);
    }
    pf->pc[pf->npiece++] = line_piece(p->top_radius, L, p->radius, 0.0, res->divisions[0]);
    if ((p->caps & RC_CAPS_BOTTOM) && p->radius > 0.0) {
      pf->pc[pf->npiece++] = line_piece(p->radius, 0.0, 0.0, 0.0, res->rings);
    }
    return 1;
  case RC_PRIM_SPHERE: {
    piece q = {PIECE_SPHERE, 0.0, p->radius, 0.0, -p->radius, res->divisions[0], p->radius, 0.0};
    pf->pc[pf->npiece++] = q; /* north pole to south pole: outward */
    return 1;
  }
  case RC_PRIM_PARABOLOID: {
    double R = 0.5 * p->diameter, f = p->focal_length;
    piece q = {PIECE_PARABOLA,    0.0,        0.0, R,
               R * R / (4.0 * f), res->rings, f,   rc_mesh_tess_parab_arc(R, f)};
    pf->pc[pf->npiece++] = q; /* vertex to rim: front has +z (concave side) */
    return 1;
  }
  default:
    return 0;
  }
}

/* Facets and vertices of a profile: I intervals, P poles. */
void rc_mesh_tess_profile_counts(const profile *pf, double *nfacet, double *nvert) {
  double intervals = 0.0;
  for (int i = 0; i < pf->npiece; i++) {
    intervals += (double)pf->pc[i].n;
  }
  double poles = (pf->pc[0].r0 == 0.0 ? 1.0 : 0.0) + (pf->pc[pf->npiece - 1].r1 == 0.0 ? 1.0 : 0.0);
  *nfacet = pf->nloop * (2.0 * intervals - poles);
  *nvert = (intervals + 1.0 - poles) * pf->nloop + poles;
}

/* Radius at meridian arc length s on z = r^2/(4f): solve rc_mesh_tess_parab_arc(r) = s
 * for r in [0, rmax] by Newton's method (s'(r) = sqrt(1 + (r/2f)^2) >= 1),
 * kept inside a shrinking bisection bracket. */
static double parab_radius(double s, double f, double rmax) {
  double lo = 0.0, hi = rmax, r = s < rmax ? s : rmax;
  for (int it = 0; it < 200; it++) {
    double g = rc_mesh_tess_parab_arc(r, f) - s;
    if (g == 0.0) {
      break;
    }
    if (g > 0.0) {
      hi = r;
    } else {
      lo = r;
    }
    double u = r / (2.0 * f);
    double next = r - g / sqrt(1.0 + u * u);
    if (!(next > lo && next < hi)) {
      next = 0.5 * (lo + hi);
    }
    if (next == r || hi - lo <= 4.0 * DBL_EPSILON * rmax) {
      r = next;
      break;
    }
    r = next;
  }
  return r;
}

/* Point k (0..n) of a profile piece; the end points are exact. */
static void piece_point(const piece *q, int k, double *r, double *z) {
  if (k == 0) {
    *r = q->r0;
    *z = q->z0;
    return;
  }
  if (k == q->n) {
    *r = q->r1;
    *z = q->z1;
    return;
  }
  double t = (double)k / (double)q->n;
  switch (q->kind) {
  case PIECE_SPHERE: {
    /* polar angle phi = pi k / n: (r, z) = a (sin phi, cos phi) */
    double phi = RC_PI * t;
    *r = q->a * sin(phi);
    *z = q->a * cos(phi);
    break;
  }
  case PIECE_PARABOLA: {
    double rr = parab_radius(q->s * t, q->a, q->r1);
    *r = rr;
    *z = rr * rr / (4.0 * q->a);
    break;
  }
  case PIECE_LINE:
  default:
    *r = q->r0 == q->r1 ? q->r0 : q->r0 + (q->r1 - q->r0) * t;
    *z = q->z0 == q->z1 ? q->z0 : q->z0 + (q->z1 - q->z0) * t;
    break;
  }
}

/* The unit loop: circle cos/sin(2 pi j / S), or the prism's n-gon (vertex m
 * at angle 2 pi m / n, first on +x) with each side cut into per_side equal
 * pieces. */
static void loop_fill(const profile *pf, size_t S, double *ux, double *uy) {
  if (pf->prism_n == 0) {
    for (size_t j = 0; j < S; j++) {
      double th = 2.0 * RC_PI * (double)j / (double)S;
      ux[j] = j == 0 ? 1.0 : cos(th);
      uy[j] = j == 0 ? 0.0 : sin(th);
    }
    return;
  }
  size_t n = (size_t)pf->prism_n, ps = (size_t)pf->per_side;
  for (size_t m = 0; m < n; m++) {
    double a0 = 2.0 * RC_PI * (double)m / (double)n, a1 = 2.0 * RC_PI * (double)(m + 1) / (double)n;
    double x0 = m == 0 ? 1.0 : cos(a0), y0 = m == 0 ? 0.0 : sin(a0);
    double x1 = m + 1 == n ? 1.0 : cos(a1), y1 = m + 1 == n ? 0.0 : sin(a1);
    for (size_t q = 0; q < ps; q++) {
      double t = (double)q / (double)ps;
      ux[m * ps + q] = q == 0 ? x0 : x0 + (x1 - x0) * t;
      uy[m * ps + q] = q == 0 ? y0 : y0 + (y1 - y0) * t;
    }
  }
}

rc_status rc_mesh_tess_add_local(rc_mesh *m, const rc_scene_primitive *p, rc_vec3 local,
                                 rc_error *err) {
  return rc_mesh_add_vertex(m, rc_xform_point(&p->xform, local), NULL, err);
}

/* Sweep the loop along the profile (see the file header for the layout). */
rc_status rc_mesh_tess_profile_sweep(rc_mesh *m, const rc_scene_primitive *p, const profile *pf,
                                     rc_error *err) {
  rc_status status = RC_OK;
  size_t S = (size_t)pf->nloop;
  double *ux = rc_malloc(2 * S * sizeof *ux);
  RC_CHECK_ALLOC(ux, 2 * S * sizeof *ux);
  double *uy = ux + S;
  loop_fill(pf, S, ux, uy);
  double nfacet, nvert;
  rc_mesh_tess_profile_counts(pf, &nfacet, &nvert);
  RC_TRY(rc_mesh_reserve(m, (size_t)nvert, (size_t)nfacet, err));

  uint32_t prev = 0, cur = 0;
  int prev_pole = 0, have_prev = 0;
  for (int ip = 0; ip < pf->npiece; ip++) {
    const piece *q = &pf->pc[ip];
    for (int k = ip == 0 ? 0 : 1; k <= q->n; k++) {
      double r, z;
      piece_point(q, k, &r, &z);
      int pole = r == 0.0;
      cur = (uint32_t)m->nvert;
      if (pole) {
        RC_TRY(rc_mesh_tess_add_local(m, p, rc_v3(0.0, 0.0, z), err));
      } else {
        for (size_t j = 0; j < S; j++) {
          RC_TRY(rc_mesh_tess_add_local(m, p, rc_v3(r * ux[j], r * uy[j], z), err));
        }
      }
      if (have_prev) {
        /* band from ring A = prev to ring B = cur; front = t_profile x t_loop */
        for (size_t j = 0; j < S; j++) {
          uint32_t j0 = (uint32_t)j, j1 = (uint32_t)((j + 1) % S);
          if (prev_pole) {
            RC_TRY(rc_mesh_add_facet(m, prev, cur + j0, cur + j1, err));
          } else if (pole) {
            RC_TRY(rc_mesh_add_facet(m, prev + j0, cur, prev + j1, err));
          } else {
            RC_TRY(rc_mesh_add_facet(m, prev + j0, cur + j0, prev + j1, err));
            RC_TRY(rc_mesh_add_facet(m, prev + j1, cur + j0, cur + j1, err));
          }
        }
      }
      prev = cur;
      prev_pole = pole;
      have_prev = 1;
    }
  }
cleanup:
  rc_free(ux);
  return status;
}
