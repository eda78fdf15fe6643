/*
 * rc_mesh.c -- building the facet mesh (see rc_mesh.h for the layout).
 * Arrays grow by doubling from 64 (rc_mesh_reserve keeps the capacities:
 * powers of two, so rc_array_reserve from 0 reallocates to exactly that
 * many elements); every facet's normal, area and centroid are computed
 * when it is added, so the derived arrays never go stale.
 */
#include "rc_mesh.h"
#include "../core/rc_alloc.h"
#include "../core/rc_array.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../scene/rc_scene.h"

rc_status rc_mesh_create(rc_mesh **out, size_t max_facets, rc_error *err) {
  rc_status status = RC_OK;
  *out = NULL;
  rc_mesh *m = rc_calloc(1, sizeof *m);
  RC_CHECK_ALLOC(m, sizeof *m);
  m->max_facets = max_facets ? max_facets : RC_MESH_DEFAULT_MAX_FACETS;
  m->cur_sides = RC_SIDE_BOTH;
  *out = m;
cleanup:
  return status;
}

void rc_mesh_destroy(rc_mesh **mesh) {
  if (mesh == NULL || *mesh == NULL) {
    return;
  }
  rc_mesh *m = *mesh;
  rc_free(m->vert);
  rc_free(m->tri);
  rc_free(m->part);
  rc_free(m->mat_front);
  rc_free(m->mat_back);
  rc_free(m->sides);
  rc_free(m->normal);
  rc_free(m->area);
  rc_free(m->centroid);
  rc_free(m->part_first);
  rc_free(m);
  *mesh = NULL;
}

rc_status rc_mesh_reserve(rc_mesh *m, size_t nvert, size_t nfacet, rc_error *err) {
  rc_status status = RC_OK;
  if (m->nvert + nvert > m->cap_vert) {
    size_t cap = m->cap_vert ? m->cap_vert : 64;
    while (cap < m->nvert + nvert) {
      cap *= 2;
    }
    if (cap > (size_t)UINT32_MAX) {
      RC_FAIL(RC_ERR_LIMIT, NULL, 0, "mesh would need %zu vertices (limit %u)", cap,
              (unsigned)UINT32_MAX);
    }
    if (!rc_array_reserve((void **)&m->vert, 0, cap, 3 * sizeof(double))) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu vertices (%zu bytes)", cap,
              3 * cap * sizeof(double));
    }
    m->cap_vert = cap;
  }
  if (m->nfacet + nfacet > m->cap_facet) {
    size_t cap = m->cap_facet ? m->cap_facet : 64;
    while (cap < m->nfacet + nfacet) {
      cap *= 2;
    }
    if (!rc_array_reserve((void **)&m->tri, 0, cap, 3 * sizeof(uint32_t)) ||
        !rc_array_reserve((void **)&m->part, 0, cap, sizeof(uint32_t)) ||
        !rc_array_reserve((void **)&m->mat_front, 0, cap, sizeof(uint32_t)) ||
        !rc_array_reserve((void **)&m->mat_back, 0, cap, sizeof(uint32_t)) ||
        !rc_array_reserve((void **)&m->sides, 0, cap, sizeof(uint8_t)) ||
        !rc_array_reserve((void **)&m->normal, 0, cap, 3 * sizeof(double)) ||
        !rc_array_reserve((void **)&m->area, 0, cap, sizeof(double)) ||
        !rc_array_reserve((void **)&m->centroid, 0, cap, 3 * sizeof(double))) {
      RC_FAIL(RC_ERR_NOMEM, NULL, 0, "out of memory for %zu facets (up to %zu bytes an array)", cap,
              3 * cap * sizeof(double));
    }
    m->cap_facet = cap;
  }
cleanup:
  return status;
}

void rc_mesh_set_attributes(rc_mesh *m, uint32_t part, uint32_t front, uint32_t back,
                            uint8_t sides) {
  m->cur_part = part;
  m->cur_front = front;
  m->cur_back = back;
  m->cur_sides = sides;
}

rc_status rc_mesh_add_vertex(rc_mesh *m, rc_vec3 p, uint32_t *index, rc_error *err) {
  rc_status status = RC_OK;
  RC_TRY(rc_mesh_reserve(m, 1, 0, err));
  rc_v3_store(m->vert + 3 * m->nvert, p);
  if (index) {
    *index = (uint32_t)m->nvert;
  }
  m->nvert++;
cleanup:
  return status;
}

rc_status rc_mesh_add_facet(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c, rc_error *err) {
  rc_status status = RC_OK;
  if (a >= m->nvert || b >= m->nvert || c >= m->nvert) {
    RC_FAIL(RC_ERR_INTERNAL, NULL, 0, "facet (%u, %u, %u) names a vertex beyond %zu", a, b, c,
            m->nvert);
  }
  if (m->nfacet >= m->max_facets) {
    RC_FAIL(RC_ERR_LIMIT, NULL, 0, "more than %zu facets", m->max_facets);
  }
  RC_TRY(rc_mesh_reserve(m, 0, 1, err));
  size_t f = m->nfacet;
  m->tri[3 * f] = a;
  m->tri[3 * f + 1] = b;
  m->tri[3 * f + 2] = c;
  m->part[f] = m->cur_part;
  m->mat_front[f] = m->cur_front;
  m->mat_back[f] = m->cur_back;
  m->sides[f] = m->cur_sides;
  rc_vec3 p0 = rc_v3_load(m->vert + 3 * (size_t)a);
  rc_vec3 p1 = rc_v3_load(m->vert + 3 * (size_t)b);
  rc_vec3 p2 = rc_v3_load(m->vert + 3 * (size_t)c);
  rc_vec3 cr = rc_v3_cross(rc_v3_sub(p1, p0), rc_v3_sub(p2, p0));
  double twice = rc_v3_norm(cr);
  m->area[f] = 0.5 * twice;
  rc_v3_store(m->normal + 3 * f, twice > 0.0 ? rc_v3_scale(cr, 1.0 / twice) : rc_v3(0, 0, 0));
  rc_v3_store(m->centroid + 3 * f, rc_v3_scale(rc_v3_add(rc_v3_add(p0, p1), p2), 1.0 / 3.0));
  m->nfacet++;
cleanup:
  return status;
}

rc_status rc_mesh_append(rc_mesh *m, const rc_mesh *src, const rc_xform *xform, rc_error *err) {
  rc_status status = RC_OK;
  if (m->nfacet + src->nfacet > m->max_facets) {
    RC_FAIL(RC_ERR_LIMIT, NULL, 0, "more than %zu facets (%zu + %zu)", m->max_facets, m->nfacet,
            src->nfacet);
  }
  RC_TRY(rc_mesh_reserve(m, src->nvert, src->nfacet, err));
  uint32_t base = (uint32_t)m->nvert;
  for (size_t i = 0; i < src->nvert; i++) {
    rc_vec3 p = rc_v3_load(src->vert + 3 * i);
    RC_TRY(rc_mesh_add_vertex(m, xform ? rc_xform_point(xform, p) : p, NULL, err));
  }
  for (size_t f = 0; f < src->nfacet; f++) {
    RC_TRY(rc_mesh_add_facet(m, base + src->tri[3 * f], base + src->tri[3 * f + 1],
                             base + src->tri[3 * f + 2], err));
  }
cleanup:
  return status;
}

rc_status rc_mesh_begin_part(rc_mesh *m, rc_error *err) {
  rc_status status = RC_OK;
  size_t *p = rc_realloc(m->part_first, (m->npart + 2) * sizeof *p);
  RC_CHECK_ALLOC(p, (m->npart + 2) * sizeof *p);
  m->part_first = p;
  p[m->npart] = m->nfacet;
  p[m->npart + 1] = m->nfacet;
  m->cur_part = (uint32_t)m->npart;
  m->npart++;
cleanup:
  return status;
}

rc_status rc_mesh_end_parts(rc_mesh *m, rc_error *err) {
  rc_status status = RC_OK;
  if (m->part_first == NULL) {
    RC_TRY(rc_mesh_begin_part(m, err));
  }
  m->part_first[m->npart] = m->nfacet;
cleanup:
  return status;
}

double rc_mesh_area(const rc_mesh *m, size_t first, size_t count) {
  /* Neumaier-compensated sum: areas of 10^7 facets without drift. */
  double s = 0.0, c = 0.0;
  for (size_t f = first; f < first + count && f < m->nfacet; f++) {
    double t = s + m->area[f];
    c += fabs(s) >= fabs(m->area[f]) ? (s - t) + m->area[f] : (m->area[f] - t) + s;
    s = t;
  }
  return s + c;
}

void rc_mesh_bbox(const rc_mesh *m, size_t first, size_t count, rc_vec3 *lo, rc_vec3 *hi) {
  double l[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, h[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (size_t f = first; f < first + count && f < m->nfacet; f++) {
    for (int k = 0; k < 3; k++) {
      const double *v = m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k];
      for (int d = 0; d < 3; d++) {
        l[d] = v[d] < l[d] ? v[d] : l[d];
        h[d] = v[d] > h[d] ? v[d] : h[d];
      }
    }
  }
  *lo = rc_v3(l[0], l[1], l[2]);
  *hi = rc_v3(h[0], h[1], h[2]);
}

double rc_mesh_size(const rc_mesh *m) {
  rc_vec3 lo, hi;
  rc_mesh_bbox(m, 0, m->nfacet, &lo, &hi);
  double l = rc_v3_norm(rc_v3_sub(hi, lo));
  for (size_t i = 0; i < 3 * m->nvert; i++) {
    l = fabs(m->vert[i]) > l ? fabs(m->vert[i]) : l;
  }
  return l > 0.0 ? l : 1.0;
}
