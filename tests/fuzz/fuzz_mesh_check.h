/*
 * fuzz_mesh_check.h -- the invariants of a mesh that a reader or the
 * tessellator returned successfully (rc_mesh.h), checked by the harnesses:
 * vertex indices in range, part offsets consistent, materials below nmat,
 * finite coordinates, finite non-negative areas.
 */
#ifndef RC_FUZZ_MESH_CHECK_H
#define RC_FUZZ_MESH_CHECK_H

#include <math.h>

#include "fuzz_common.h"
#include "mesh/rc_mesh.h"

static inline void fuzz_check_mesh(const rc_mesh *m, size_t nmat) {
  FUZZ_ASSERT(m->nfacet <= m->max_facets, "%zu facets over the limit %zu", m->nfacet,
              m->max_facets);
  for (size_t v = 0; v < 3 * m->nvert; v++) {
    FUZZ_ASSERT(isfinite(m->vert[v]), "vertex coordinate %zu is %g", v, m->vert[v]);
  }
  for (size_t f = 0; f < m->nfacet; f++) {
    for (int k = 0; k < 3; k++) {
      FUZZ_ASSERT(m->tri[3 * f + (size_t)k] < m->nvert, "facet %zu: vertex %u of %zu", f,
                  m->tri[3 * f + (size_t)k], m->nvert);
    }
    FUZZ_ASSERT(m->part[f] < m->npart, "facet %zu: part %u of %zu", f, m->part[f], m->npart);
    FUZZ_ASSERT(m->mat_front[f] < nmat && m->mat_back[f] < nmat,
                "facet %zu: materials %u %u of %zu", f, m->mat_front[f], m->mat_back[f], nmat);
    FUZZ_ASSERT(isfinite(m->area[f]) && m->area[f] >= 0, "facet %zu: area %g", f, m->area[f]);
  }
  FUZZ_ASSERT(m->part_first[0] == 0 && m->part_first[m->npart] == m->nfacet,
              "part offsets 0..%zu for %zu facets", m->part_first[m->npart], m->nfacet);
  for (size_t p = 0; p < m->npart; p++) {
    FUZZ_ASSERT(m->part_first[p] <= m->part_first[p + 1], "part %zu offsets decrease", p);
  }
}

#endif /* RC_FUZZ_MESH_CHECK_H */
