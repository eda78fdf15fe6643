/*
 * rc_tess.h -- tessellation of scene primitives into facets.
 *
 * Curved surfaces are approximated by inscribed facets: every vertex lies on
 * the exact surface.  Facets face outward on closed primitives and follow the
 * right-hand rule / the documented front on open ones.  Within one primitive
 * vertices are shared (closed primitives are watertight), so that facets that
 * meet along an edge share its two vertices.  Resolution counts not given in
 * the scene are derived from the primitive's max_edge (docs/user-guide.md,
 * "Resolution"); the facet count is computed before anything is allocated and
 * a scene that would exceed the mesh's limit fails with RC_ERR_LIMIT.
 */
#ifndef RC_TESS_H
#define RC_TESS_H

#include "../scene/rc_scene.h"
#include "rc_mesh.h"

/* Most points of one <polygon> (after which it is refused with
 * RC_ERR_LIMIT): its checks and ear clipping are quadratic in the count
 * (20 000 points: about 3 CPU seconds). */
#define RC_TESS_POLYGON_MAX_POINTS 20000

typedef struct rc_mesh_tess_options {
  size_t max_facets; /* limit on the facet count; default RC_MESH_DEFAULT_MAX_FACETS */
} rc_mesh_tess_options;

void rc_mesh_tess_options_default(rc_mesh_tess_options *opt);

/*
 * Tessellate every part of the scene, in order, into a new mesh.
 *   *out : the mesh, owned by the caller; NULL on failure.
 *   opt  : NULL for defaults.
 * Each facet gets its part's index, its part's front and back material
 * indices and its active sides (the part's `sides`, or front for closed
 * primitives and both for open ones when the part does not say).
 * Failure: RC_ERR_LIMIT (too many facets, FILE:LINE of the primitive that
 * crosses the limit), RC_ERR_INPUT (degenerate polygon, unreadable mesh
 * file, a vertex coordinate or facet area that overflows to infinity: FILE:LINE
 * of the primitive, ...), RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_mesh_tess_scene(rc_mesh **out, const rc_scene *scene,
                                          const rc_mesh_tess_options *opt, rc_error *err);

/* Number of facets the primitive will produce (as a double, so that absurd
 * resolutions do not overflow). Mesh primitives: 0 (known only once read). */
double rc_mesh_tess_count(const rc_scene_primitive *p);

/* Append one primitive to m with m's current attributes, mapped through the
 * primitive's xform. */
RC_NODISCARD rc_status rc_mesh_tess_primitive(rc_mesh *m, const rc_scene_primitive *p,
                                              rc_error *err);

/* Resolution actually used for the primitive (after max_edge is applied). */
typedef struct rc_mesh_tess_resolution {
  int segments;
  int divisions[3];
  int rings;
} rc_mesh_tess_resolution;
void rc_mesh_tess_resolve(rc_mesh_tess_resolution *res, const rc_scene_primitive *p);

#endif /* RC_TESS_H */
