/*
 * rc_tess_priv.h -- the tessellator's private interface, shared by its
 * three files (not included outside src/mesh):
 *   rc_tess.c        resolution rules, parameter checks, mesh files and the
 *                    entry points (rc_mesh_tess_count, rc_mesh_tess_primitive, rc_mesh_tess_scene);
 *   rc_tess_round.c  the round primitives: a loop swept along a meridian
 *                    profile (the data structure below; rc_tess.c's header);
 *   rc_tess_flat.c   rectangles and boxes (grids) and polygons (ear clipping).
 *
 * Data: a profile is up to three pieces (top cap, lateral surface, bottom
 * cap) of (r, z) points; each point with r > 0 becomes a ring of S = nloop
 * vertices, r == 0 a pole.  Every function adds vertices and facets to the
 * caller's mesh m (which owns them) and reports failures through err.
 */
#ifndef RC_TESS_PRIV_H
#define RC_TESS_PRIV_H

#include "rc_tess.h"

/* Polygon tolerance, relative to the polygon's diameter D (its largest
 * point-to-point distance): consecutive points closer than this x D are one
 * point; a polygon whose points all lie within this x D of a line is
 * collinear; a point farther than this x D from the best-fit plane makes it
 * non-planar; a net (vector) area below this x D^2 means self-intersecting. */
#define RC_TESS_POLYGON_REL_TOL 1e-9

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

/* Meridian arc length of z = r^2 / (4 f) from the vertex to radius r:
 * s(r) = f (u sqrt(1 + u^2) + asinh(u)), u = r / (2 f). */
double rc_mesh_tess_parab_arc(double r, double f);

/* Lay out the profile of a round primitive (see the file header); returns 0
 * for kinds that have none. */
int rc_mesh_tess_profile_setup(profile *pf, const rc_scene_primitive *p,
                               const rc_mesh_tess_resolution *res);

/* Facets and vertices of a profile: I intervals, P poles. */
void rc_mesh_tess_profile_counts(const profile *pf, double *nfacet, double *nvert);

/* Append the vertex at `local` in p's frame (mapped through p->xform). */
RC_NODISCARD rc_status rc_mesh_tess_add_local(rc_mesh *m, const rc_scene_primitive *p,
                                              rc_vec3 local, rc_error *err);

/* Sweep the loop along the profile (see the file header for the layout). */
RC_NODISCARD rc_status rc_mesh_tess_profile_sweep(rc_mesh *m, const rc_scene_primitive *p,
                                                  const profile *pf, rc_error *err);

/* Rectangle a x b centred in the xy-plane, front +z, grid nu x nv:
 * vertex (i, j) at (a (i/nu - 1/2), b (j/nv - 1/2), 0). */
RC_NODISCARD rc_status rc_mesh_tess_rectangle(rc_mesh *m, const rc_scene_primitive *p,
                                              const rc_mesh_tess_resolution *res, rc_error *err);

/* Box a x b x c centred at the origin, outward, faces gridded by
 * (nx, ny, nz); lattice point (i, j, k) at (a (i/nx - 1/2), ...). */
RC_NODISCARD rc_status rc_mesh_tess_box(rc_mesh *m, const rc_scene_primitive *p,
                                        const rc_mesh_tess_resolution *res, rc_error *err);

/* Largest point-to-point distance of the polygon's points. */
double rc_mesh_tess_poly_diameter(const rc_scene_primitive *p);

/* Drop points within tol of the previously kept one, then trailing kept
 * points within tol of the first (a repeated closing point).  Returns the
 * number of distinct points; keep (may be NULL) receives their indices. */
size_t rc_mesh_tess_poly_clean(const rc_scene_primitive *p, double tol, size_t *keep);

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
RC_NODISCARD rc_status rc_mesh_tess_polygon(rc_mesh *m, const rc_scene_primitive *p, rc_error *err);

#endif /* RC_TESS_PRIV_H */
