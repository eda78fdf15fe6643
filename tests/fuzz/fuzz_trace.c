/*
 * fuzz_trace.c -- libFuzzer harness: the input is a file of saved exchange
 * factors (rc_trace_save), loaded through the solve of the fixed tiny scene
 * tests/fuzz/data/trace-scene.xml exactly as `recoil solve --load FILE`
 * does: rc_model_create with opt.load (tessellation, rc_trace_load,
 * rc_trace_symmetrize of every channel, face optics), the radiosity factor
 * (rc_model_radiosity), emission of 1 W per part, rc_radiosity_solve and
 * rc_force_compute.
 *
 * So that inputs reach past the loader's first checks, the harness writes
 * the input with two fields patched: the input hash (bytes 32..39) becomes
 * the fixed scene's (rc_trace_hash), and the last 8 bytes become the
 * checksum of the bytes before them (rc_trace_checksum).  Every failure
 * must carry a message and never be RC_ERR_INTERNAL.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"
#include "model/rc_model.h"

/* Offset of the input hash in the header: magic 8, version 4, byte order 4,
 * nfacet 8, npart 8 (rc_trace_io.c). */
#define HASH_OFFSET 32

/* tests/fuzz/crashes/trace/npart-mismatch.bin: a file whose part count
 * differs from the scene's overflowed a buffer in rc_trace_symmetrize before
 * rc_trace_check refused it; replayed at every run as a regression. */

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static rc_scene *fixed_scene;
static uint64_t fixed_hash;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_status st = rc_scene_read(&fixed_scene, RC_FUZZ_DATA "/trace-scene.xml", &err);
  FUZZ_ASSERT(st == RC_OK, "the fixed scene: %s:%ld: %s", err.file, err.line, err.message);
  /* the hash rc_model_create expects: the model's own mesh and optics */
  rc_model_options mo;
  rc_model_options_default(&mo);
  rc_model *md = NULL;
  mo.trace.rays = 20;
  mo.trace.threads = 1; /* deterministic: the first face traced has no entries */
  st = rc_model_create(&md, fixed_scene, &mo, &err);
  FUZZ_ASSERT(st == RC_OK, "the fixed model: %s", err.message);
  fixed_hash = rc_trace_hash(md->mesh, md->specular, md->phong, md->nmat, &mo.trace);
  rc_model_destroy(&md);
  return 0;
}

/* Solve the loaded model for 1 W from every part; check the statuses. */
static void solve(rc_model *md) {
  rc_error err;
  memset(&err, 0, sizeof err);
  size_t nface = md->trace->nface, np = fixed_scene->nparts;
  double *power = malloc(np * sizeof *power);
  double *E = calloc(nface, sizeof *E), *J = calloc(nface, sizeof *J);
  FUZZ_ASSERT(power && E && J, "out of memory for %zu faces", nface);
  for (size_t p = 0; p < np; p++) {
    power[p] = 1.0;
  }
  rc_status st = rc_model_radiosity(md, RC_TRACE_SPECULAR, &err);
  if (st == RC_OK) {
    st = rc_model_emission(md, power, E, &err);
  }
  int which = md->trace->nchannel > 1 ? RC_TRACE_SPECULAR : RC_TRACE_DIRECT;
  if (st == RC_OK) {
    st = rc_radiosity_solve(md->rad[which], J, E, 1, &err);
  }
  if (st == RC_OK) {
    rc_force_result res;
    memset(&res, 0, sizeof res);
    st = rc_force_compute(&res, md->mesh, md->trace, which, &md->optics, E, J,
                          &fixed_scene->center_of_mass.x, 1, &err);
    rc_force_result_free(&res);
  }
  if (st != RC_OK) {
    fuzz_check_failure(st, &err);
  }
  free(J);
  free(E);
  free(power);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  uint8_t *bytes = malloc(size ? size : 1);
  FUZZ_ASSERT(bytes, "out of memory for %zu bytes", size);
  memcpy(bytes, data, size);
  if (size >= HASH_OFFSET + 8) {
    memcpy(bytes + HASH_OFFSET, &fixed_hash, 8);
  }
  if (size >= HASH_OFFSET + 16) {
    uint64_t sum = rc_trace_checksum(bytes, size - 8);
    memcpy(bytes + size - 8, &sum, 8);
  }
  char path[512];
  fuzz_write(path, sizeof path, "factors.bin", bytes, size);
  free(bytes);
  rc_model_options mo;
  rc_model_options_default(&mo);
  mo.trace.rays = 20;
  mo.load = path;
  rc_error err;
  memset(&err, 0, sizeof err);
  rc_model *md = NULL;
  rc_status st = rc_model_create(&md, fixed_scene, &mo, &err);
  if (st == RC_OK) {
    solve(md);
  } else {
    FUZZ_ASSERT(md == NULL, "a failed load returned a model");
    fuzz_check_failure(st, &err);
  }
  rc_model_destroy(&md);
  return 0;
}
