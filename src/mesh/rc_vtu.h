/*
 * rc_vtu.h -- VTK XML UnstructuredGrid (.vtu) output for ParaView.
 *
 * Writes the facets as VTK_TRIANGLE cells with cell data part_id, area,
 * normal, active_sides (1 front, 2 back, 3 both), front_material and
 * back_material, plus any extra per-facet fields the caller passes (e.g.
 * radiosity).  ASCII format; the file is written to a temporary name and
 * renamed, so an existing file is never left half-written.
 */
#ifndef RC_VTU_H
#define RC_VTU_H

#include "rc_mesh.h"

typedef struct rc_vtu_field {
  const char *name;   /* cell-data array name, e.g. "radiosity_W_m2" */
  int ncomp;          /* 1 (scalar) or 3 (vector) */
  const double *data; /* ncomp * nfacet values */
} rc_vtu_field;

/* Write m (and nfields extra fields) to path. Failure: RC_ERR_IO. */
RC_NODISCARD rc_status rc_vtu_write(const rc_mesh *m, const char *path, const rc_vtu_field *fields,
                                    size_t nfields, rc_error *err);

#endif /* RC_VTU_H */
