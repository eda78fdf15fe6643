/*
 * fuzz_scene.c -- libFuzzer harness: the input is a scene file, read from
 * memory (rc_scene_read_memory) as the file tests/fuzz/data/scene.xml, so
 * that the material library and mesh files it names resolve against
 * tests/fuzz/data (lib.xml, box.obj, tri.stl); a scene that reads is then
 * tessellated (rc_mesh_tess_scene) with a limit of FUZZ_MAX_FACETS facets, and
 * the mesh is checked (fuzz_mesh_check.h).  Failures must carry a message
 * and never be RC_ERR_INTERNAL.
 */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "fuzz_common.h"
#include "fuzz_mesh_check.h"
#include "mesh/rc_tess.h"
#include "scene/rc_scene.h"

/* Small enough that one input tessellates in well under a millisecond. */
#define FUZZ_MAX_FACETS 20000

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_scene *s = NULL;
  rc_mesh *m = NULL;
  rc_status st =
      rc_scene_read_memory(&s, RC_FUZZ_DATA "/scene.xml", (const char *)data, size, &err);
  if (st != RC_OK) {
    FUZZ_ASSERT(s == NULL, "a failed read returned a scene");
    fuzz_check_failure(st, &err);
    return 0;
  }
  FUZZ_ASSERT(s->nmaterials > 0 || s->nparts == 0, "parts without materials");
  rc_mesh_tess_options opt;
  rc_mesh_tess_options_default(&opt);
  opt.max_facets = FUZZ_MAX_FACETS;
  st = rc_mesh_tess_scene(&m, s, &opt, &err);
  if (st == RC_OK) {
    fuzz_check_mesh(m, s->nmaterials);
    FUZZ_ASSERT(m->npart == s->nparts, "mesh has %zu parts, scene %zu", m->npart, s->nparts);
  } else {
    FUZZ_ASSERT(m == NULL, "a failed tessellation returned a mesh");
    fuzz_check_failure(st, &err);
  }
  rc_mesh_destroy(&m);
  rc_scene_destroy(&s);
  return 0;
}
