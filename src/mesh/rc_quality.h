/*
 * rc_quality.h -- mesh-quality report: degenerate and sliver facets, and the
 * edge topology (boundary, non-manifold, inconsistently wound edges).
 *
 * Facet quality q = 4 sqrt(3) A / (l1^2 + l2^2 + l3^2): 1 for an equilateral
 * triangle, 0 for a degenerate one.  An edge is inconsistently wound when two
 * facets that share it traverse it in the same direction (their fronts
 * disagree).  Topology is computed on vertex indices, so it is meaningful
 * for meshes whose vertices are shared (OBJ, welded STL, tessellated
 * primitives).
 */
#ifndef RC_QUALITY_H
#define RC_QUALITY_H

#include "rc_mesh.h"

typedef struct rc_mesh_quality_options {
  double sliver_quality;  /* facets with q below this are slivers; default 0.01 */
  double degenerate_area; /* facets with A below this x (bbox diagonal)^2 are degenerate;
                             default 1e-14 */
} rc_mesh_quality_options;

void rc_mesh_quality_options_default(rc_mesh_quality_options *opt);

typedef struct rc_mesh_quality_report {
  size_t facets;
  size_t degenerate;         /* zero or negligible area */
  size_t slivers;            /* q < sliver_quality (degenerate ones excluded) */
  size_t boundary_edges;     /* edges used by one facet */
  size_t nonmanifold_edges;  /* edges used by more than two facets */
  size_t inconsistent_edges; /* shared edges traversed in the same direction twice */
  double min_quality;        /* smallest q over non-degenerate facets (1 if none) */
  size_t worst_facet;        /* index of the facet with min_quality */
} rc_mesh_quality_report;

/* Report on facets [first, first + count) of m (count 0: to the end). */
RC_NODISCARD rc_status rc_mesh_quality_check(rc_mesh_quality_report *out, const rc_mesh *m,
                                             size_t first, size_t count,
                                             const rc_mesh_quality_options *opt, rc_error *err);

#endif /* RC_QUALITY_H */
