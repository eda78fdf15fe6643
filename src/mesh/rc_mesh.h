/*
 * rc_mesh.h -- the facet mesh: two-sided triangles with per-facet part,
 * materials of both faces and active sides.
 *
 * Storage is structure-of-arrays, grown geometrically while building.
 * Facet f has vertices tri[3f..3f+2] ordered counter-clockwise seen from its
 * front face, so its front normal is (v1 - v0) x (v2 - v0) / |...|.  The
 * derived arrays normal, area and centroid are filled as each facet is added
 * and are always consistent with vert/tri.  Facets of one part are
 * contiguous: part p owns facets [part_first[p], part_first[p+1]).  A
 * degenerate facet (zero area) keeps a zero normal; rc_mesh_quality reports
 * it.  The mesh owns all its arrays.
 */
#ifndef RC_MESH_H
#define RC_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "../core/rc_error.h"
#include "../core/rc_vec.h"

/* Default upper bound on the facet count of one mesh (bad input beyond). */
#define RC_MESH_DEFAULT_MAX_FACETS ((size_t)10000000)

typedef struct rc_mesh {
  size_t nvert;
  size_t nfacet;
  double *vert;        /* 3 * nvert coordinates, m */
  uint32_t *tri;       /* 3 * nfacet vertex indices, CCW seen from the front */
  uint32_t *part;      /* nfacet part indices */
  uint32_t *mat_front; /* nfacet material indices of the front face */
  uint32_t *mat_back;  /* nfacet material indices of the back face */
  uint8_t *sides;      /* nfacet RC_SIDE_* flags: which faces radiate */
  double *normal;      /* 3 * nfacet unit front normals (0 if degenerate) */
  double *area;        /* nfacet areas, m^2 (one face) */
  double *centroid;    /* 3 * nfacet centroids, m */
  size_t npart;
  size_t *part_first; /* npart + 1 offsets into the facets */
  size_t max_facets;  /* adding beyond this fails with RC_ERR_LIMIT */
  /* attributes given to facets added from now on (rc_mesh_set_attributes) */
  uint32_t cur_part, cur_front, cur_back;
  uint8_t cur_sides;
  size_t cap_vert, cap_facet; /* allocated capacities */
} rc_mesh;

/*
 * Create an empty mesh. max_facets: limit on the facet count, 0 for
 * RC_MESH_DEFAULT_MAX_FACETS. *out is owned by the caller (rc_mesh_destroy).
 */
RC_NODISCARD rc_status rc_mesh_create(rc_mesh **out, size_t max_facets, rc_error *err);

/* Free the mesh and set *mesh to NULL. NULL or *mesh == NULL: no-op. */
void rc_mesh_destroy(rc_mesh **mesh);

/* Reserve room for nvert more vertices and nfacet more facets. */
RC_NODISCARD rc_status rc_mesh_reserve(rc_mesh *m, size_t nvert, size_t nfacet, rc_error *err);

/* Attributes of the facets added next: part index, front/back material
 * index, RC_SIDE_* flags. Defaults: 0, 0, 0, RC_SIDE_BOTH. */
void rc_mesh_set_attributes(rc_mesh *m, uint32_t part, uint32_t front, uint32_t back,
                            uint8_t sides);

/* Append a vertex; *index (may be NULL) receives its index. */
RC_NODISCARD rc_status rc_mesh_add_vertex(rc_mesh *m, rc_vec3 p, uint32_t *index, rc_error *err);

/* Append the facet (a, b, c), CCW seen from its front, with the current
 * attributes; fills its normal, area and centroid. Indices must exist
 * (RC_ERR_INTERNAL otherwise). RC_ERR_LIMIT past max_facets. */
RC_NODISCARD rc_status rc_mesh_add_facet(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c,
                                         rc_error *err);

/* Append all of src's vertices and facets, mapped through xform, with the
 * current attributes of m (src's attributes are ignored). */
RC_NODISCARD rc_status rc_mesh_append(rc_mesh *m, const rc_mesh *src, const rc_xform *xform,
                                      rc_error *err);

/* Record that facets from now on belong to a new part (appends an offset to
 * part_first and sets cur_part). Call once per part, in order. */
RC_NODISCARD rc_status rc_mesh_begin_part(rc_mesh *m, rc_error *err);

/* Close the part list: part_first[npart] = nfacet. */
RC_NODISCARD rc_status rc_mesh_end_parts(rc_mesh *m, rc_error *err);

/* Total area of facets [first, first + count), m^2. */
double rc_mesh_area(const rc_mesh *m, size_t first, size_t count);

/* Axis-aligned bounding box of the vertices of facets [first, first+count). */
void rc_mesh_bbox(const rc_mesh *m, size_t first, size_t count, rc_vec3 *lo, rc_vec3 *hi);

/* Scene size L, m: the largest of the bounding-box diagonal of all facets
 * and the largest coordinate magnitude (float rounding of the geometry
 * scales with both); 1 for an empty or degenerate mesh.  The ray offsets of
 * the tracer and the thermal model's shadow rays are relative to it. */
double rc_mesh_size(const rc_mesh *m);

#endif /* RC_MESH_H */
