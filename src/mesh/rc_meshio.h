/*
 * rc_meshio.h -- Wavefront OBJ and STL (ASCII and binary) import and export.
 *
 * Import produces a one-part mesh (part 0, material 0, both sides active)
 * with vertices welded where the file shares them: OBJ keeps its vertex
 * list, STL vertices with bit-identical coordinates are merged.  Polygons in
 * OBJ are fan-triangulated.  Front = counter-clockwise winding.  Errors name
 * the file and the line (ASCII) or 0 (binary STL; the message gives the byte
 * offset).  Export writes to a temporary file and renames it into place.
 */
#ifndef RC_MESHIO_H
#define RC_MESHIO_H

#include "rc_mesh.h"

typedef enum rc_mesh_io_format {
  RC_MESHIO_AUTO = 0, /* from the file name (.obj / .stl) */
  RC_MESHIO_OBJ,
  RC_MESHIO_STL_ASCII,
  RC_MESHIO_STL_BINARY
} rc_mesh_io_format;

/*
 * Read a mesh file. path: the file; format: RC_MESHIO_AUTO picks OBJ by
 * extension and tells binary from ASCII STL by content; max_facets: 0 for
 * the default limit. *out is owned by the caller. Failure: RC_ERR_INPUT
 * (missing, a directory, empty, truncated, corrupt, non-finite coordinate,
 * a facet whose area overflows to infinity, bad index), RC_ERR_LIMIT,
 * RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_mesh_io_read(rc_mesh **out, const char *path, rc_mesh_io_format format,
                                       size_t max_facets, rc_error *err);

/* Write the mesh's facets (geometry only) in the given format (AUTO: from
 * the extension; .stl means binary). Coordinates are written so that they
 * read back bit-identical (OBJ: %.17g; binary STL stores float). */
RC_NODISCARD rc_status rc_mesh_io_write(const rc_mesh *m, const char *path,
                                        rc_mesh_io_format format, rc_error *err);

#endif /* RC_MESHIO_H */
