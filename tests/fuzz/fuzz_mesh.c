/*
 * fuzz_mesh.c -- libFuzzer harness: the input is a mesh file, written to
 * the harness's private folder (fuzz_common.h) and read four ways with
 * rc_mesh_io_read: as OBJ (x.obj), as STL told binary or ASCII by content
 * (x.stl, RC_MESHIO_AUTO), and forced to ASCII STL and to binary STL.
 * Every mesh read is checked (fuzz_mesh_check.h); one read as OBJ is also
 * written back as OBJ, which must read back with the same facets (OBJ keeps
 * the vertex list and writes %.17g).  Failures must carry a message and
 * never be RC_ERR_INTERNAL.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_common.h"
#include "fuzz_mesh_check.h"
#include "mesh/rc_meshio.h"

/* A small limit: inputs that would need more facets fail with RC_ERR_LIMIT. */
#define FUZZ_MAX_FACETS 20000

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Read path as format; check the result; *out keeps the mesh when not NULL. */
static void read_one(const char *path, rc_mesh_io_format format, rc_mesh **out) {
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_mesh *m = NULL;
  rc_status st = rc_mesh_io_read(&m, path, format, FUZZ_MAX_FACETS, &err);
  if (st == RC_OK) {
    fuzz_check_mesh(m, 1);
    FUZZ_ASSERT(m->nfacet > 0 && m->npart == 1, "%zu facets in %zu parts", m->nfacet, m->npart);
  } else {
    FUZZ_ASSERT(m == NULL, "a failed read returned a mesh");
    fuzz_check_failure(st, &err);
  }
  if (out) {
    *out = m;
  } else {
    rc_mesh_destroy(&m);
  }
}

/* Write m as OBJ and read it back: the same facets at the same coordinates. */
static void round_trip(const rc_mesh *m) {
  char path[512];
  snprintf(path, sizeof path, "%s/back.obj", fuzz_dir());
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_status st = rc_mesh_io_write(m, path, RC_MESHIO_OBJ, &err);
  if (st != RC_OK) {
    fuzz_check_failure(st, &err);
    return;
  }
  rc_mesh *b = NULL;
  read_one(path, RC_MESHIO_OBJ, &b);
  FUZZ_ASSERT(b != NULL && b->nfacet == m->nfacet, "OBJ round trip: %zu facets, read back %zu",
              m->nfacet, b ? b->nfacet : 0);
  for (size_t f = 0; f < m->nfacet; f++) {
    for (int k = 0; k < 3; k++) {
      const double *p = &m->vert[3 * m->tri[3 * f + (size_t)k]];
      const double *q = &b->vert[3 * b->tri[3 * f + (size_t)k]];
      FUZZ_ASSERT(memcmp(p, q, 3 * sizeof *p) == 0, "OBJ round trip: facet %zu vertex %d moved", f,
                  k);
    }
  }
  rc_mesh_destroy(&b);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char obj[512], stl[512];
  fuzz_write(obj, sizeof obj, "x.obj", data, size);
  fuzz_write(stl, sizeof stl, "x.stl", data, size);
  rc_mesh *m = NULL;
  read_one(obj, RC_MESHIO_AUTO, &m);
  if (m) {
    round_trip(m);
    rc_mesh_destroy(&m);
  }
  read_one(stl, RC_MESHIO_AUTO, NULL);
  read_one(stl, RC_MESHIO_STL_ASCII, NULL);
  read_one(stl, RC_MESHIO_STL_BINARY, NULL);
  return 0;
}
