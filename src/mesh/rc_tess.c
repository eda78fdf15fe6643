/*
 * rc_tess.c -- tessellation of scene primitives into facets (see rc_tess.h).
 *
 * Data structure.  Every round primitive (disk, cylinder, cone, prism,
 * sphere, paraboloid) is a surface swept by a closed "loop" of S points in
 * the xy-plane (the unit circle sampled at S = segments angles, or the
 * prism's regular n-gon with every side cut into `segments` pieces, S =
 * n * segments) along a meridian "profile": a polyline of up to three pieces
 * (top cap, lateral surface, bottom cap) given as points (r, z).  A profile
 * point with r > 0 becomes a ring of S vertices (r * loop_j, z); a point with
 * r == 0 (only at either end of the profile) becomes one pole vertex.
 * Consecutive profile points are joined by a band of 2 S triangles, or of S
 * triangles (a fan) when one end is a pole.  Pieces share their corner point,
 * so caps and lateral surface share the rim vertices and a capped solid is
 * watertight by construction.  The front normal of every band is
 * t_profile x t_loop (profile direction cross the anticlockwise loop
 * direction), so each profile is laid out in the direction that makes that
 * vector the documented front (outward on solids).  Facet count of a profile
 * with I intervals and P poles: S (2 I - P).  Rectangles and boxes are
 * regular grids (a box numbers only its surface lattice points, so faces
 * share their edge vertices); polygons are ear-clipped.  Every vertex is
 * computed on the exact surface in local coordinates and then mapped through
 * the primitive's rigid transform.
 *
 * Resolution rules (rc_tess_resolve).  A count given as 0 is derived from
 * the primitive's max_edge e (m, > 0); ceil(x) below is taken after shrinking
 * x by the relative slack RC_TESS_CEIL_SLACK, so that 0.3 / 0.1 gives 3:
 *   circles:    segments   = max(RC_TESS_MIN_SEGMENTS, ceil(C / e)), C = the
 *               largest circumference of the primitive (2 pi R; cone: the
 *               larger radius; paraboloid: pi D)
 *   prism:      segments   = max(1, ceil(s / e)) per side face across, side
 *               s = 2 R sin(pi / n)
 *   lengths:    divisions[0] = max(1, ceil(L / e)) along the length L
 *               (cylinder, prism: length; cone: the slant height
 *               sqrt((r1 - r2)^2 + L^2))
 *   radial:     rings      = max(1, ceil((R - R_inner) / e)) (disk: R - inner
 *               radius; caps: the largest radius; prism caps: the
 *               circumradius; paraboloid: the meridian arc length
 *               s(R) = f (u sqrt(1 + u^2) + asinh u), u = R / (2 f))
 *   rectangle:  divisions[0..1] = max(1, ceil(a / e)), max(1, ceil(b / e))
 *   box:        divisions[0..2] = max(1, ceil(a|b|c / e))
 *   sphere:     divisions[0] = max(RC_TESS_MIN_SEGMENTS / 2, ceil(pi r / e))
 *               polar bands (segments as for circles, C = 2 pi r)
 * Derived counts saturate at INT_MAX (and then exceed any facet limit).
 * Counts given explicitly must be at least 3 for segments of a circle, 2 for
 * sphere bands, 1 otherwise (RC_ERR_INPUT).
 *
 * Rings are uniform in radius on disks and caps, uniform in meridian arc
 * length on the paraboloid, uniform in polar angle on the sphere.
 */
#include "rc_tess.h"
#include "../core/rc_alloc.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_meshio.h"

/* Fewest segments around a circle when derived from max_edge. */
#define RC_TESS_MIN_SEGMENTS 12
/* Relative slack of the ceilings of the resolution rules: a ratio within
 * this fraction above an integer counts as that integer. */
#define RC_TESS_CEIL_SLACK 1e-9
/* Polygon tolerance, relative to the polygon's diameter D (its largest
 * point-to-point distance): consecutive points closer than this x D are one
 * point; a polygon whose points all lie within this x D of a line is
 * collinear; a point farther than this x D from the best-fit plane makes it
 * non-planar; a net (vector) area below this x D^2 means self-intersecting. */
#define RC_TESS_POLYGON_REL_TOL 1e-9

static const char *const kind_name[RC_PRIM_KIND_COUNT] = {
    [RC_PRIM_RECTANGLE] = "rectangle",   [RC_PRIM_DISK] = "disk",
    [RC_PRIM_POLYGON] = "polygon",       [RC_PRIM_BOX] = "box",
    [RC_PRIM_CYLINDER] = "cylinder",     [RC_PRIM_CONE] = "cone",
    [RC_PRIM_PRISM] = "prism",           [RC_PRIM_SPHERE] = "sphere",
    [RC_PRIM_PARABOLOID] = "paraboloid", [RC_PRIM_MESH] = "mesh",
};

static const char *prim_name(const rc_primitive *p) {
  return ((int)p->kind >= 0 && p->kind < RC_PRIM_KIND_COUNT) ? kind_name[p->kind] : "primitive";
}

void rc_tess_options_default(rc_tess_options *opt) {
  opt->max_facets = RC_MESH_DEFAULT_MAX_FACETS;
}

/* ------------------------------------------------------------------------ */
/* Resolution                                                                */

/* max(lo, ceil(x / e)) with the documented slack, saturating at INT_MAX. */
static int derive(double x, double e, int lo) {
  double q = x / e;
  if (!(q < (double)INT_MAX)) {
    return INT_MAX; /* also NaN: an invalid max_edge, caught by validate() */
  }
  double c = ceil(q * (1.0 - RC_TESS_CEIL_SLACK));
  return c > (double)lo ? (int)c : lo;
}

/* The given count, or the derived one when the given one is 0. */
static int pick(int given, double x, double e, int lo) {
  return given != 0 ? given : derive(x, e, lo);
}

/* Meridian arc length of z = r^2 / (4 f) from the vertex to radius r:
 * s(r) = f (u sqrt(1 + u^2) + asinh(u)), u = r / (2 f). */
static double parab_arc(double r, double f) {
  double u = r / (2.0 * f);
  return f * (u * sqrt(1.0 + u * u) + asinh(u));
}

static double max2(double a, double b) {
  return a > b ? a : b;
}

/* The resolution rules of the file header; fields a kind does not use are
 * 0; counts given in p (non-zero) are copied unchanged. */
void rc_tess_resolve(rc_tess_resolution *res, const rc_primitive *p) {
  double e = p->max_edge;
  memset(res, 0, sizeof *res);
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
    res->divisions[0] = pick(p->divisions[0], p->size[0], e, 1);
    res->divisions[1] = pick(p->divisions[1], p->size[1], e, 1);
    break;
  case RC_PRIM_BOX:
    for (int k = 0; k < 3; k++) {
      res->divisions[k] = pick(p->divisions[k], p->size[k], e, 1);
    }
    break;
  case RC_PRIM_DISK:
    res->segments = pick(p->segments, 2.0 * RC_PI * p->radius, e, RC_TESS_MIN_SEGMENTS);
    res->rings = pick(p->rings, p->radius - p->inner_radius, e, 1);
    break;
  case RC_PRIM_CYLINDER:
    res->segments = pick(p->segments, 2.0 * RC_PI * p->radius, e, RC_TESS_MIN_SEGMENTS);
    res->divisions[0] = pick(p->divisions[0], p->length, e, 1);
    res->rings = pick(p->rings, p->radius, e, 1);
    break;
  case RC_PRIM_CONE: {
    double rmax = max2(p->radius, p->top_radius), dr = p->radius - p->top_radius;
    res->segments = pick(p->segments, 2.0 * RC_PI * rmax, e, RC_TESS_MIN_SEGMENTS);
    res->divisions[0] = pick(p->divisions[0], sqrt(dr * dr + p->length * p->length), e, 1);
    res->rings = pick(p->rings, rmax, e, 1);
    break;
  }
  case RC_PRIM_PRISM: {
    double side = p->nsides >= 3 ? 2.0 * p->radius * sin(RC_PI / p->nsides) : p->radius;
    res->segments = pick(p->segments, side, e, 1);
    res->divisions[0] = pick(p->divisions[0], p->length, e, 1);
    res->rings = pick(p->rings, p->radius, e, 1);
    break;
  }
  case RC_PRIM_SPHERE:
    res->segments = pick(p->segments, 2.0 * RC_PI * p->radius, e, RC_TESS_MIN_SEGMENTS);
    res->divisions[0] = pick(p->divisions[0], RC_PI * p->radius, e, RC_TESS_MIN_SEGMENTS / 2);
    break;
  case RC_PRIM_PARABOLOID:
    res->segments = pick(p->segments, RC_PI * p->diameter, e, RC_TESS_MIN_SEGMENTS);
    res->rings = pick(p->rings, parab_arc(0.5 * p->diameter, p->focal_length), e, 1);
    break;
  case RC_PRIM_POLYGON:
  case RC_PRIM_MESH:
  default:
    break;
  }
}

/* ------------------------------------------------------------------------ */
/* Validation                                                                */

static int positive(double x) {
  return isfinite(x) && x > 0.0;
}

/* Check one resolution count: given >= lo, or 0 with a usable max_edge. */
static rc_status check_count(const rc_primitive *p, int given, int lo, const char *what,
                             rc_error *err) {
  if (given == 0) {
    if (!positive(p->max_edge)) {
      return rc_error_set(err, RC_ERR_INPUT, p->file, p->line,
                          "%s: %s not given and max_edge = %g is not > 0", prim_name(p), what,
                          p->max_edge);
    }
    return RC_OK;
  }
  if (given < lo) {
    return rc_error_set(err, RC_ERR_INPUT, p->file, p->line, "%s: %s must be >= %d, got %d",
                        prim_name(p), what, lo, given);
  }
  return RC_OK;
}

/* Check that a size is finite and > 0 (or >= 0 with zero_ok). */
static rc_status check_size(const rc_primitive *p, double x, int zero_ok, const char *what,
                            rc_error *err) {
  if (!isfinite(x) || x < 0.0 || (x == 0.0 && !zero_ok)) {
    return rc_error_set(err, RC_ERR_INPUT, p->file, p->line, "%s: %s must be finite and %s, got %g",
                        prim_name(p), what, zero_ok ? ">= 0" : "> 0", x);
  }
  return RC_OK;
}

/* Parameter checks of everything but the polygon's geometry (which needs
 * the full analysis of tess_polygon). */
static rc_status validate(const rc_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
    RC_TRY(check_size(p, p->size[0], 0, "size a", err));
    RC_TRY(check_size(p, p->size[1], 0, "size b", err));
    RC_TRY(check_count(p, p->divisions[0], 1, "divisions along x", err));
    RC_TRY(check_count(p, p->divisions[1], 1, "divisions along y", err));
    break;
  case RC_PRIM_BOX:
    RC_TRY(check_size(p, p->size[0], 0, "size a", err));
    RC_TRY(check_size(p, p->size[1], 0, "size b", err));
    RC_TRY(check_size(p, p->size[2], 0, "size c", err));
    RC_TRY(check_count(p, p->divisions[0], 1, "divisions along x", err));
    RC_TRY(check_count(p, p->divisions[1], 1, "divisions along y", err));
    RC_TRY(check_count(p, p->divisions[2], 1, "divisions along z", err));
    break;
  case RC_PRIM_DISK:
    RC_TRY(check_size(p, p->radius, 0, "radius", err));
    RC_TRY(check_size(p, p->inner_radius, 1, "inner radius", err));
    if (p->inner_radius >= p->radius) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line,
              "disk: inner radius %g must be smaller than the radius %g", p->inner_radius,
              p->radius);
    }
    RC_TRY(check_count(p, p->segments, 3, "segments", err));
    RC_TRY(check_count(p, p->rings, 1, "rings", err));
    break;
  case RC_PRIM_CYLINDER:
  case RC_PRIM_CONE:
  case RC_PRIM_PRISM:
    if (p->kind == RC_PRIM_CONE) {
      RC_TRY(check_size(p, p->radius, 1, "radius", err));
      RC_TRY(check_size(p, p->top_radius, 1, "top radius", err));
      if (p->radius == 0.0 && p->top_radius == 0.0) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line, "cone: radius and top radius are both 0");
      }
    } else {
      RC_TRY(check_size(p, p->radius, 0, "radius", err));
    }
    RC_TRY(check_size(p, p->length, 0, "length", err));
    if (p->kind == RC_PRIM_PRISM && p->nsides < 3) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line, "prism: nsides must be >= 3, got %d", p->nsides);
    }
    if (p->caps < 0 || p->caps > RC_CAPS_BOTH) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line, "%s: caps must be 0..3, got %d", prim_name(p),
              p->caps);
    }
    RC_TRY(check_count(p, p->segments, p->kind == RC_PRIM_PRISM ? 1 : 3, "segments", err));
    RC_TRY(check_count(p, p->divisions[0], 1, "divisions along the length", err));
    RC_TRY(check_count(p, p->rings, 1, "rings", err));
    break;
  case RC_PRIM_SPHERE:
    RC_TRY(check_size(p, p->radius, 0, "radius", err));
    RC_TRY(check_count(p, p->segments, 3, "segments", err));
    RC_TRY(check_count(p, p->divisions[0], 2, "polar divisions", err));
    break;
  case RC_PRIM_PARABOLOID:
    RC_TRY(check_size(p, p->diameter, 0, "diameter", err));
    RC_TRY(check_size(p, p->focal_length, 0, "focal length", err));
    RC_TRY(check_count(p, p->segments, 3, "segments", err));
    RC_TRY(check_count(p, p->rings, 1, "rings", err));
    break;
  case RC_PRIM_POLYGON:
    if (p->npoints > RC_TESS_POLYGON_MAX_POINTS) {
      RC_FAIL(RC_ERR_LIMIT, p->file, p->line,
              "polygon has %zu points, more than the limit of %d (its checks are quadratic in "
              "the point count): split it, or give it as a mesh file",
              p->npoints, RC_TESS_POLYGON_MAX_POINTS);
    }
    if (p->npoints > 0 && p->points == NULL) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line, "polygon: %zu points but no coordinates", p->npoints);
    }
    for (size_t i = 0; i < 3 * p->npoints; i++) {
      if (!isfinite(p->points[i])) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line, "polygon: point %zu has a non-finite coordinate",
                i / 3 + 1);
      }
    }
    break;
  case RC_PRIM_MESH:
    if (p->mesh_file == NULL) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line, "mesh: no file given");
    }
    RC_TRY(check_size(p, p->scale, 0, "scale", err));
    break;
  default:
    RC_FAIL(RC_ERR_INTERNAL, p->file, p->line, "unknown primitive kind %d", (int)p->kind);
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------------------ */
/* Profiles of the round primitives                                          */

typedef enum piece_kind { PIECE_LINE, PIECE_SPHERE, PIECE_PARABOLA } piece_kind;

/* One piece of a meridian profile: n intervals from (r0, z0) to (r1, z1). */
typedef struct piece {
  piece_kind kind;
  double r0, z0, r1, z1;
  int n;
  double a; /* sphere: radius; paraboloid: focal length */
  double s; /* paraboloid: total meridian arc length to r1 */
} piece;

typedef struct profile {
  double nloop; /* S, points per ring (as double: counts may be absurd) */
  int prism_n;  /* 0: circle loop; else the prism's number of sides */
  int per_side; /* prism: loop points per side */
  piece pc[3];
  int npiece;
} profile;

static piece line_piece(double r0, double z0, double r1, double z1, int n) {
  piece q = {PIECE_LINE, r0, z0, r1, z1, n, 0.0, 0.0};
  return q;
}

/* Lay out the profile of a round primitive (see the file header); returns 0
 * for kinds that have none. */
static int profile_setup(profile *pf, const rc_primitive *p, const rc_tess_resolution *res) {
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
    piece q = {PIECE_PARABOLA, 0.0, 0.0, R, R * R / (4.0 * f), res->rings, f, parab_arc(R, f)};
    pf->pc[pf->npiece++] = q; /* vertex to rim: front has +z (concave side) */
    return 1;
  }
  default:
    return 0;
  }
}

/* Facets and vertices of a profile: I intervals, P poles. */
static void profile_counts(const profile *pf, double *nfacet, double *nvert) {
  double intervals = 0.0;
  for (int i = 0; i < pf->npiece; i++) {
    intervals += (double)pf->pc[i].n;
  }
  double poles = (pf->pc[0].r0 == 0.0 ? 1.0 : 0.0) + (pf->pc[pf->npiece - 1].r1 == 0.0 ? 1.0 : 0.0);
  *nfacet = pf->nloop * (2.0 * intervals - poles);
  *nvert = (intervals + 1.0 - poles) * pf->nloop + poles;
}

/* Radius at meridian arc length s on z = r^2/(4f): solve parab_arc(r) = s
 * for r in [0, rmax] by Newton's method (s'(r) = sqrt(1 + (r/2f)^2) >= 1),
 * kept inside a shrinking bisection bracket. */
static double parab_radius(double s, double f, double rmax) {
  double lo = 0.0, hi = rmax, r = s < rmax ? s : rmax;
  for (int it = 0; it < 200; it++) {
    double g = parab_arc(r, f) - s;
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

static rc_status add_local(rc_mesh *m, const rc_primitive *p, rc_vec3 local, rc_error *err) {
  return rc_mesh_add_vertex(m, rc_xform_point(&p->xform, local), NULL, err);
}

/* Sweep the loop along the profile (see the file header for the layout). */
static rc_status tess_profile(rc_mesh *m, const rc_primitive *p, const profile *pf, rc_error *err) {
  rc_status status = RC_OK;
  size_t S = (size_t)pf->nloop;
  double *ux = rc_malloc(2 * S * sizeof *ux);
  RC_CHECK_ALLOC(ux, 2 * S * sizeof *ux);
  double *uy = ux + S;
  loop_fill(pf, S, ux, uy);
  double nfacet, nvert;
  profile_counts(pf, &nfacet, &nvert);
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
        RC_TRY(add_local(m, p, rc_v3(0.0, 0.0, z), err));
      } else {
        for (size_t j = 0; j < S; j++) {
          RC_TRY(add_local(m, p, rc_v3(r * ux[j], r * uy[j], z), err));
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

/* ------------------------------------------------------------------------ */
/* Rectangle and box                                                         */

/* Two facets (v00, v10, v11), (v00, v11, v01) of a grid cell, CCW seen from
 * the side where axis1 x axis2 points. */
static rc_status add_cell(rc_mesh *m, uint32_t v00, uint32_t v10, uint32_t v11, uint32_t v01,
                          rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_mesh_add_facet(m, v00, v10, v11, err));
  RC_TRY(rc_mesh_add_facet(m, v00, v11, v01, err));
cleanup:
  return status;
}

/* Rectangle a x b centred in the xy-plane, front +z, grid nu x nv:
 * vertex (i, j) at (a (i/nu - 1/2), b (j/nv - 1/2), 0). */
static rc_status tess_rectangle(rc_mesh *m, const rc_primitive *p, const rc_tess_resolution *res,
                                rc_error *err) {
  rc_status status = RC_OK;
  size_t nu = (size_t)res->divisions[0], nv = (size_t)res->divisions[1];
  RC_TRY(rc_mesh_reserve(m, (nu + 1) * (nv + 1), 2 * nu * nv, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t j = 0; j <= nv; j++) {
    for (size_t i = 0; i <= nu; i++) {
      double x = p->size[0] * ((double)i / (double)nu - 0.5);
      double y = p->size[1] * ((double)j / (double)nv - 0.5);
      RC_TRY(add_local(m, p, rc_v3(x, y, 0.0), err));
    }
  }
  for (size_t j = 0; j < nv; j++) {
    for (size_t i = 0; i < nu; i++) {
      uint32_t v00 = base + (uint32_t)(j * (nu + 1) + i);
      uint32_t v01 = v00 + (uint32_t)(nu + 1);
      RC_TRY(add_cell(m, v00, v00 + 1, v01 + 1, v01, err));
    }
  }
cleanup:
  return status;
}

/* Index of the surface lattice point (i, j, k) of an n[0] x n[1] x n[2] box
 * grid: the bottom layer k = 0 row by row, then each middle layer's
 * perimeter anticlockwise from (0, 0), then the top layer row by row. */
static size_t box_vid(size_t i, size_t j, size_t k, const size_t n[3]) {
  size_t nx = n[0], ny = n[1], nz = n[2];
  size_t nxy = (nx + 1) * (ny + 1), per = 2 * (nx + ny);
  if (k == 0) {
    return j * (nx + 1) + i;
  }
  if (k == nz) {
    return nxy + (nz - 1) * per + j * (nx + 1) + i;
  }
  size_t q;
  if (j == 0) {
    q = i;
  } else if (i == nx) {
    q = nx + j;
  } else if (j == ny) {
    q = nx + ny + (nx - i);
  } else {
    q = 2 * nx + ny + (ny - j);
  }
  return nxy + (k - 1) * per + q;
}

/* Inverse of the perimeter numbering of box_vid. */
static void box_perimeter(size_t q, size_t nx, size_t ny, size_t *i, size_t *j) {
  if (q <= nx) {
    *i = q;
    *j = 0;
  } else if (q <= nx + ny) {
    *i = nx;
    *j = q - nx;
  } else if (q <= 2 * nx + ny) {
    *i = nx - (q - nx - ny);
    *j = ny;
  } else {
    *i = 0;
    *j = ny - (q - 2 * nx - ny);
  }
}

/* Box a x b x c centred at the origin, outward, faces gridded by
 * (nx, ny, nz); lattice point (i, j, k) at (a (i/nx - 1/2), ...). */
static rc_status tess_box(rc_mesh *m, const rc_primitive *p, const rc_tess_resolution *res,
                          rc_error *err) {
  rc_status status = RC_OK;
  size_t n[3] = {(size_t)res->divisions[0], (size_t)res->divisions[1], (size_t)res->divisions[2]};
  size_t nxy = (n[0] + 1) * (n[1] + 1), per = 2 * (n[0] + n[1]);
  size_t nvert = 2 * nxy + (n[2] - 1) * per;
  size_t nfacet = 4 * (n[0] * n[1] + n[1] * n[2] + n[2] * n[0]);
  RC_TRY(rc_mesh_reserve(m, nvert, nfacet, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t v = 0; v < nvert; v++) {
    size_t ijk[3];
    if (v < nxy) {
      ijk[0] = v % (n[0] + 1);
      ijk[1] = v / (n[0] + 1);
      ijk[2] = 0;
    } else if (v < nxy + (n[2] - 1) * per) {
      box_perimeter((v - nxy) % per, n[0], n[1], &ijk[0], &ijk[1]);
      ijk[2] = 1 + (v - nxy) / per;
    } else {
      size_t w = v - nxy - (n[2] - 1) * per;
      ijk[0] = w % (n[0] + 1);
      ijk[1] = w / (n[0] + 1);
      ijk[2] = n[2];
    }
    double c[3];
    for (int d = 0; d < 3; d++) {
      c[d] = p->size[d] * ((double)ijk[d] / (double)n[d] - 0.5);
    }
    RC_TRY(add_local(m, p, rc_v3(c[0], c[1], c[2]), err));
  }
  /* faces: fixed axis and side, and two in-face axes d1, d2 with
   * e_d1 x e_d2 = outward normal */
  static const int face[6][4] = {
      {2, 1, 0, 1}, /* +z: x, y */
      {2, 0, 1, 0}, /* -z: y, x */
      {0, 1, 1, 2}, /* +x: y, z */
      {0, 0, 2, 1}, /* -x: z, y */
      {1, 1, 2, 0}, /* +y: z, x */
      {1, 0, 0, 2}, /* -y: x, z */
  };
  for (int f = 0; f < 6; f++) {
    int ax = face[f][0], d1 = face[f][2], d2 = face[f][3];
    size_t idx[3];
    idx[ax] = face[f][1] ? n[ax] : 0;
    for (size_t b = 0; b < n[d2]; b++) {
      for (size_t a = 0; a < n[d1]; a++) {
        uint32_t v[4];
        static const int da[4] = {0, 1, 1, 0}, db[4] = {0, 0, 1, 1};
        for (int c = 0; c < 4; c++) {
          idx[d1] = a + (size_t)da[c];
          idx[d2] = b + (size_t)db[c];
          v[c] = base + (uint32_t)box_vid(idx[0], idx[1], idx[2], n);
        }
        RC_TRY(add_cell(m, v[0], v[1], v[2], v[3], err));
      }
    }
  }
cleanup:
  return status;
}

/* ------------------------------------------------------------------------ */
/* Polygon                                                                   */

static rc_vec3 poly_pt(const rc_primitive *p, size_t i) {
  return rc_v3_load(p->points + 3 * i);
}

/* Largest point-to-point distance of the polygon's points. */
static double poly_diameter(const rc_primitive *p) {
  double d2 = 0.0;
  for (size_t i = 0; i < p->npoints; i++) {
    for (size_t j = i + 1; j < p->npoints; j++) {
      rc_vec3 d = rc_v3_sub(poly_pt(p, i), poly_pt(p, j));
      double s = rc_v3_dot(d, d);
      d2 = s > d2 ? s : d2;
    }
  }
  return sqrt(d2);
}

/* Drop points within tol of the previously kept one, then trailing kept
 * points within tol of the first (a repeated closing point).  Returns the
 * number of distinct points; keep (may be NULL) receives their indices. */
static size_t poly_clean(const rc_primitive *p, double tol, size_t *keep) {
  size_t kept = 0, trail = 0, last = 0;
  for (size_t i = 0; i < p->npoints; i++) {
    if (kept > 0 && rc_v3_norm(rc_v3_sub(poly_pt(p, i), poly_pt(p, last))) <= tol) {
      continue;
    }
    if (kept > 0 && rc_v3_norm(rc_v3_sub(poly_pt(p, i), poly_pt(p, 0))) <= tol) {
      trail++;
    } else {
      trail = 0;
    }
    if (keep) {
      keep[kept] = i;
    }
    last = i;
    kept++;
  }
  return kept - trail;
}

/* Twice the signed area of the 2D triangle (a, b, c). */
static double orient2(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* orient2(a, b, c) is |b - a| times the signed distance of c from the line
 * a -> b (positive on its left); these compare that distance with tol, so
 * that every tolerance of the polygon is the one length tol, whatever the
 * lengths of its edges (a convex 10 000-gon has triangles of consecutive
 * points far below tol x D, but its vertices stand well clear of tol). */
static int left_of(const double *a, const double *b, const double *c, double tol) {
  return orient2(a, b, c) > tol * hypot(b[0] - a[0], b[1] - a[1]);
}

static int not_right_of(const double *a, const double *b, const double *c, double tol) {
  return orient2(a, b, c) >= -tol * hypot(b[0] - a[0], b[1] - a[1]);
}

/* c on the segment [a, b], given that the three are collinear. */
static int on_segment(const double *a, const double *b, const double *c) {
  return fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] &&
         c[1] <= fmax(a[1], b[1]);
}

/* Closed segments [a, b] and [c, d] share a point. */
static int segments_meet(const double *a, const double *b, const double *c, const double *d) {
  double d1 = orient2(c, d, a), d2 = orient2(c, d, b), d3 = orient2(a, b, c), d4 = orient2(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) {
    return 1;
  }
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) ||
         (d3 == 0 && on_segment(a, b, c)) || (d4 == 0 && on_segment(a, b, d));
}

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations
 * (A' = J^T A J, Numerical Recipes 11.1): on return a is diagonal (the
 * eigenvalues) and the columns of v are the unit eigenvectors. */
static void sym3_eigen(double a[3][3], double v[3][3]) {
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      v[i][j] = i == j ? 1.0 : 0.0;
    }
  }
  for (int sweep = 0; sweep < 64; sweep++) {
    if (a[0][1] == 0.0 && a[0][2] == 0.0 && a[1][2] == 0.0) {
      break;
    }
    for (int p = 0; p < 2; p++) {
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0.0) {
          continue;
        }
        double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        double t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
        double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; k++) {
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) {
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; k++) {
          double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
        a[p][q] = a[q][p] = 0.0;
      }
    }
  }
}

/* Planar simple polygon, front by the right-hand rule of the point order.
 * Checks (RC_ERR_INPUT, tolerances RC_TESS_POLYGON_REL_TOL x diameter D):
 * >= 3 distinct points; not collinear (distance from the principal axis of
 * the points); planar (distance from the least-squares plane: through the
 * centroid, normal = eigenvector of the smallest eigenvalue of the
 * covariance matrix); non-zero net area (Newell's vector area
 * 1/2 sum p_i x p_(i+1), whose direction gives the front); no two edges
 * meeting except consecutive ones at their shared point (nor folding back
 * onto each other).  Then ear clipping in the plane's 2D coordinates
 * (n - 2 triangles of the original points); collinear consecutive points
 * are kept as vertices and never become the tip of a degenerate ear.  A
 * point within tol = RC_TESS_POLYGON_REL_TOL x D of a line counts as on it
 * (left_of, not_right_of).  At most RC_TESS_POLYGON_MAX_POINTS points: the
 * diameter, the crossing test and the ear clipping are quadratic. */
static rc_status tess_polygon(rc_mesh *m, const rc_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  size_t *keep = NULL;
  double *xy = NULL;
  size_t *next = NULL, *prv = NULL;
  size_t np = p->npoints;
  double D = poly_diameter(p), tol = RC_TESS_POLYGON_REL_TOL * D;
  keep = rc_malloc((np ? np : 1) * sizeof *keep);
  RC_CHECK_ALLOC(keep, np * sizeof *keep);
  size_t n = poly_clean(p, tol, keep);
  if (n < 3 || D == 0.0) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon needs at least 3 distinct points, got %zu (of %zu given)",
            D == 0.0 && n > 0 ? 1 : n, np);
  }
  /* centroid and covariance */
  rc_vec3 c = rc_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    c = rc_v3_add(c, poly_pt(p, keep[i]));
  }
  c = rc_v3_scale(c, 1.0 / (double)n);
  double cov[3][3] = {{0}}, ev[3][3];
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    double dv[3] = {d.x, d.y, d.z};
    for (int a = 0; a < 3; a++) {
      for (int b = 0; b < 3; b++) {
        cov[a][b] += dv[a] * dv[b];
      }
    }
  }
  sym3_eigen(cov, ev);
  int big = 0, small = 0;
  for (int a = 1; a < 3; a++) {
    big = cov[a][a] > cov[big][big] ? a : big;
    small = cov[a][a] < cov[small][small] ? a : small;
  }
  if (big == small) {
    small = (big + 1) % 3;
  }
  rc_vec3 e1 = rc_v3_normalize(rc_v3(ev[0][big], ev[1][big], ev[2][big]));
  rc_vec3 e3 = rc_v3_normalize(rc_v3(ev[0][small], ev[1][small], ev[2][small]));
  double dline = 0.0, dplane = 0.0;
  size_t worst = 0;
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    double dl = rc_v3_norm(rc_v3_sub(d, rc_v3_scale(e1, rc_v3_dot(d, e1))));
    double dp = fabs(rc_v3_dot(d, e3));
    dline = dl > dline ? dl : dline;
    if (dp > dplane) {
      dplane = dp;
      worst = keep[i];
    }
  }
  if (dline <= tol) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon has zero area: its %zu distinct points are collinear (all within %.3g m of "
            "a line)",
            n, dline);
  }
  if (dplane > tol) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon is not planar: point %zu is %.3g m from the best-fit plane of the points "
            "(tolerance %.3g m = %g x diameter %.3g m)",
            worst + 1, dplane, tol, RC_TESS_POLYGON_REL_TOL, D);
  }
  /* Newell's vector area: its sign along e3 gives the front */
  rc_vec3 newell = rc_v3(0, 0, 0);
  for (size_t i = 0; i < n; i++) {
    rc_vec3 a = rc_v3_sub(poly_pt(p, keep[i]), c), b = rc_v3_sub(poly_pt(p, keep[(i + 1) % n]), c);
    newell = rc_v3_add(newell, rc_v3_cross(a, b));
  }
  double area = 0.5 * rc_v3_dot(newell, e3);
  if (fabs(area) <= RC_TESS_POLYGON_REL_TOL * D * D) {
    RC_FAIL(RC_ERR_INPUT, p->file, p->line,
            "polygon is self-intersecting: its net area is %.3g m^2 (diameter %.3g m)", area, D);
  }
  if (area < 0.0) {
    e3 = rc_v3_scale(e3, -1.0);
  }
  rc_vec3 e2 = rc_v3_cross(e3, e1); /* (e1, e2) anticlockwise seen from the front */
  xy = rc_malloc(2 * n * sizeof *xy);
  RC_CHECK_ALLOC(xy, 2 * n * sizeof *xy);
  for (size_t i = 0; i < n; i++) {
    rc_vec3 d = rc_v3_sub(poly_pt(p, keep[i]), c);
    xy[2 * i] = rc_v3_dot(d, e1);
    xy[2 * i + 1] = rc_v3_dot(d, e2);
  }
  /* simplicity: consecutive edges must not fold back, others must not meet */
  for (size_t i = 0; i < n; i++) {
    size_t i1 = (i + 1) % n, i2 = (i + 2) % n;
    const double *a = xy + 2 * i, *b = xy + 2 * i1, *cc = xy + 2 * i2;
    if (!left_of(a, b, cc, tol) && not_right_of(a, b, cc, tol) &&
        (a[0] - b[0]) * (cc[0] - b[0]) + (a[1] - b[1]) * (cc[1] - b[1]) > 0.0) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line,
              "polygon is self-intersecting: edges %zu-%zu and %zu-%zu overlap", keep[i] + 1,
              keep[i1] + 1, keep[i1] + 1, keep[i2] + 1);
    }
    for (size_t j = i + 2; j < n; j++) {
      if ((j + 1) % n == i) {
        continue; /* adjacent through the closing edge */
      }
      size_t j1 = (j + 1) % n;
      if (segments_meet(a, b, xy + 2 * j, xy + 2 * j1)) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line,
                "polygon is self-intersecting: edges %zu-%zu and %zu-%zu cross", keep[i] + 1,
                keep[i1] + 1, keep[j] + 1, keep[j1] + 1);
      }
    }
  }
  /* ear clipping on a circular doubly linked list */
  next = rc_malloc(2 * n * sizeof *next);
  RC_CHECK_ALLOC(next, 2 * n * sizeof *next);
  prv = next + n;
  for (size_t i = 0; i < n; i++) {
    next[i] = (i + 1) % n;
    prv[i] = (i + n - 1) % n;
  }
  RC_TRY(rc_mesh_reserve(m, n, n - 2, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t i = 0; i < n; i++) {
    RC_TRY(add_local(m, p, poly_pt(p, keep[i]), err));
  }
  size_t left = n, cur = 0, misses = 0;
  while (left > 3) {
    size_t a = prv[cur], b = next[cur];
    const double *pa = xy + 2 * a, *pc = xy + 2 * cur, *pb = xy + 2 * b;
    /* an ear: strictly convex (cur farther than tol from the line a b), and
     * no other remaining vertex inside it or on its boundary (within tol) */
    int ear = left_of(pb, pa, pc, tol);
    for (size_t k = next[b]; ear && k != a; k = next[k]) {
      const double *pk = xy + 2 * k;
      if (not_right_of(pa, pc, pk, tol) && not_right_of(pc, pb, pk, tol) &&
          not_right_of(pb, pa, pk, tol)) {
        ear = 0;
      }
    }
    if (ear) {
      RC_TRY(
          rc_mesh_add_facet(m, base + (uint32_t)a, base + (uint32_t)cur, base + (uint32_t)b, err));
      next[a] = b;
      prv[b] = a;
      left--;
      misses = 0;
      cur = b;
    } else {
      cur = next[cur];
      if (++misses > left) {
        RC_FAIL(RC_ERR_INPUT, p->file, p->line,
                "polygon could not be triangulated: ear clipping found no ear among %zu "
                "remaining points (self-intersecting or degenerate polygon)",
                left);
      }
    }
  }
  RC_TRY(rc_mesh_add_facet(m, base + (uint32_t)prv[cur], base + (uint32_t)cur,
                           base + (uint32_t)next[cur], err));
cleanup:
  rc_free(keep);
  rc_free(xy);
  rc_free(next);
  return status;
}

/* ------------------------------------------------------------------------ */
/* Mesh files                                                                */

/* Read the file, then append v -> R (scale v) + t with m's attributes. */
static rc_status tess_mesh(rc_mesh *m, const rc_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  rc_mesh *src = NULL;
  size_t left = m->nfacet < m->max_facets ? m->max_facets - m->nfacet : 0;
  if (left == 0) {
    RC_FAIL(RC_ERR_LIMIT, p->file, p->line, "mesh %s: no facets left under the limit of %zu facets",
            p->mesh_file, m->max_facets);
  }
  RC_TRY(rc_meshio_read(&src, p->mesh_file, RC_MESHIO_AUTO, left, err));
  if (src->nfacet > left) {
    RC_FAIL(RC_ERR_LIMIT, p->file, p->line,
            "mesh %s has %zu facets, more than the %zu left under the limit of %zu", p->mesh_file,
            src->nfacet, left, m->max_facets);
  }
  rc_xform xs = p->xform;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      xs.r[i][j] *= p->scale;
    }
  }
  RC_TRY(rc_mesh_append(m, src, &xs, err));
cleanup:
  rc_mesh_destroy(&src);
  return status;
}

/* ------------------------------------------------------------------------ */
/* Public entry points                                                       */

/* Facets the primitive gives at its resolved resolution (S = loop points,
 * see the file header): rectangle 2 nu nv; box 4 (nx ny + ny nz + nz nx);
 * polygon n - 2 for n distinct points; round primitives S (2 I - P) for a
 * profile of I intervals with P poles; mesh 0 (unknown before reading).
 * A primitive that rc_tess_primitive would reject for its parameters
 * counts 0.  Computed in double: absurd resolutions do not overflow. */
double rc_tess_count(const rc_primitive *p) {
  rc_tess_resolution res;
  if (validate(p, NULL) != RC_OK) {
    return 0.0;
  }
  rc_tess_resolve(&res, p);
  double d0 = res.divisions[0], d1 = res.divisions[1], d2 = res.divisions[2];
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
    return 2.0 * d0 * d1;
  case RC_PRIM_BOX:
    return 4.0 * (d0 * d1 + d1 * d2 + d2 * d0);
  case RC_PRIM_POLYGON: {
    size_t n = poly_clean(p, RC_TESS_POLYGON_REL_TOL * poly_diameter(p), NULL);
    return n >= 3 ? (double)(n - 2) : 0.0;
  }
  case RC_PRIM_MESH:
    return 0.0;
  default: {
    profile pf;
    double nf = 0.0, nv = 0.0;
    if (profile_setup(&pf, p, &res)) {
      profile_counts(&pf, &nf, &nv);
    }
    return nf;
  }
  }
}

/* The vertices from v0 and the facets from f0 that primitive p added to m
 * must have finite coordinates and areas: sizes, transforms and mesh scales
 * are each finite, but their products can overflow (a sphere of radius
 * 1e200 m has facets of infinite area). */
static rc_status check_finite(const rc_mesh *m, size_t v0, size_t f0, const rc_part *part,
                              const rc_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  for (size_t i = 3 * v0; i < 3 * m->nvert; i++) {
    if (!isfinite(m->vert[i])) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line,
              "part %s: a vertex coordinate of the primitive overflows to %g (sizes, scale or "
              "translation too large)",
              part->name ? part->name : "?", m->vert[i]);
    }
  }
  for (size_t f = f0; f < m->nfacet; f++) {
    if (!isfinite(m->area[f])) {
      RC_FAIL(RC_ERR_INPUT, p->file, p->line,
              "part %s: a facet area of the primitive overflows to %g m^2 (sizes or scale too "
              "large)",
              part->name ? part->name : "?", m->area[f]);
    }
  }
cleanup:
  return status;
}

static void format_resolution(char *buf, size_t n, const rc_primitive *p) {
  rc_tess_resolution res;
  rc_tess_resolve(&res, p);
  snprintf(buf, n, "%s: segments=%d, divisions=%d %d %d, rings=%d", prim_name(p), res.segments,
           res.divisions[0], res.divisions[1], res.divisions[2], res.rings);
}

/* Validate (RC_ERR_INPUT at p->file:p->line), check the predicted count
 * against the facets left under m->max_facets (RC_ERR_LIMIT at
 * p->file:p->line, before anything is allocated), then tessellate.  On any
 * failure m is rolled back to its vertex and facet counts on entry. */
rc_status rc_tess_primitive(rc_mesh *m, const rc_primitive *p, rc_error *err) {
  rc_status status = RC_OK;
  size_t nv0 = m->nvert, nf0 = m->nfacet;
  rc_tess_resolution res;
  RC_TRY(validate(p, err));
  rc_tess_resolve(&res, p);
  if (p->kind != RC_PRIM_MESH) {
    double count = rc_tess_count(p);
    double left = m->nfacet < m->max_facets ? (double)(m->max_facets - m->nfacet) : 0.0;
    if (count > left) {
      char rb[256];
      format_resolution(rb, sizeof rb, p);
      RC_FAIL(RC_ERR_LIMIT, p->file, p->line,
              "resolution would give %.3g facets, more than the %zu left under the limit of %zu "
              "(%s)",
              count, m->nfacet < m->max_facets ? m->max_facets - m->nfacet : 0, m->max_facets, rb);
    }
  }
  switch (p->kind) {
  case RC_PRIM_RECTANGLE:
    RC_TRY(tess_rectangle(m, p, &res, err));
    break;
  case RC_PRIM_BOX:
    RC_TRY(tess_box(m, p, &res, err));
    break;
  case RC_PRIM_POLYGON:
    RC_TRY(tess_polygon(m, p, err));
    break;
  case RC_PRIM_MESH:
    RC_TRY(tess_mesh(m, p, err));
    break;
  default: {
    profile pf;
    if (!profile_setup(&pf, p, &res)) {
      RC_FAIL(RC_ERR_INTERNAL, p->file, p->line, "no tessellation for %s", prim_name(p));
    }
    RC_TRY(tess_profile(m, p, &pf, err));
    break;
  }
  }
cleanup:
  if (status != RC_OK) {
    m->nvert = nv0; /* roll back to the state before this primitive */
    m->nfacet = nf0;
  }
  return status;
}

/* Two passes: the predicted total (sum of rc_tess_count, in double) is
 * checked against the limit before the mesh is created (RC_ERR_LIMIT at the
 * primitive where the running sum first exceeds it); then each part gets
 * rc_mesh_begin_part and each primitive its attributes (part index, part
 * materials, sides = part->sides, or front for closed primitives and both
 * for open ones).  opt NULL or opt->max_facets 0: RC_MESH_DEFAULT_MAX_FACETS.
 * On failure the partial mesh is destroyed and *out is NULL. */
rc_status rc_tess_scene(rc_mesh **out, const rc_scene *scene, const rc_tess_options *opt,
                        rc_error *err) {
  rc_status status = RC_OK;
  rc_mesh *m = NULL;
  *out = NULL;
  if (scene == NULL) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "rc_tess_scene: no scene");
  }
  size_t max_facets = opt && opt->max_facets ? opt->max_facets : RC_MESH_DEFAULT_MAX_FACETS;
  double total = 0.0;
  for (size_t ip = 0; ip < scene->nparts; ip++) {
    for (size_t k = 0; k < scene->parts[ip].nprims; k++) {
      total += rc_tess_count(&scene->parts[ip].prims[k]);
    }
  }
  if (total > (double)max_facets) {
    double run = 0.0;
    for (size_t ip = 0; ip < scene->nparts; ip++) {
      for (size_t k = 0; k < scene->parts[ip].nprims; k++) {
        const rc_primitive *p = &scene->parts[ip].prims[k];
        run += rc_tess_count(p);
        if (run > (double)max_facets) {
          char rb[256];
          format_resolution(rb, sizeof rb, p);
          RC_FAIL(RC_ERR_LIMIT, p->file, p->line,
                  "resolution would give %.3g facets in total, more than the limit of %zu (part "
                  "%s, %s)",
                  total, max_facets, scene->parts[ip].name ? scene->parts[ip].name : "?", rb);
        }
      }
    }
  }
  RC_TRY(rc_mesh_create(&m, max_facets, err));
  for (size_t ip = 0; ip < scene->nparts; ip++) {
    const rc_part *part = &scene->parts[ip];
    RC_TRY(rc_mesh_begin_part(m, err));
    if (part->material > UINT32_MAX || part->back_material > UINT32_MAX) {
      RC_FAIL(RC_ERR_INPUT, scene->file, part->line, "part %s: material index out of range",
              part->name ? part->name : "?");
    }
    for (size_t k = 0; k < part->nprims; k++) {
      const rc_primitive *p = &part->prims[k];
      int sides = part->sides ? part->sides : (p->closed ? RC_SIDE_FRONT : RC_SIDE_BOTH);
      if (sides == RC_SIDE_NONE) {
        sides = 0; /* neither face radiates */
      }
      rc_mesh_set_attributes(m, (uint32_t)ip, (uint32_t)part->material,
                             (uint32_t)part->back_material, (uint8_t)sides);
      size_t v0 = m->nvert, f0 = m->nfacet;
      RC_TRY(rc_tess_primitive(m, p, err));
      RC_TRY(check_finite(m, v0, f0, part, p, err));
    }
  }
  RC_TRY(rc_mesh_end_parts(m, err));
  *out = m;
  m = NULL;
cleanup:
  rc_mesh_destroy(&m);
  return status;
}
