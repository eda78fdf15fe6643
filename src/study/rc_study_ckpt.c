/*
 * rc_study_ckpt.c -- checkpoints of a study block (rc_study.h: the format):
 * written atomically through rc_outfile with an FNV-1a 64 hash of every
 * byte, read back with every field checked against the problem, the
 * options and the block before a single group is loaded.
 */
#include "rc_study.h"
#include "rc_study_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_alloc.h"
#include "../core/rc_io.h"

#define CKPT_MAGIC "RCSTCKP1"
#define CKPT_ORDER 0x0102030405060708ULL
#define CKPT_VERSION 1ULL
#define CKPT_NFIELD 18 /* uint64 fields after the magic and the byte-order word */

/* ------------------------------------------------------------ checkpoints */

typedef struct ckpt_writer {
  FILE *fp;
  uint64_t h;
} ckpt_writer;

static void ck_put(ckpt_writer *w, const void *data, size_t n) {
  w->h = rc_study_fnv1a(w->h, data, n);
  fwrite(data, 1, n, w->fp);
}

static void ck_u64(ckpt_writer *w, uint64_t v) {
  ck_put(w, &v, sizeof v);
}

/* The done flags may be a snapshot (flags, ndone) of a running block. */
rc_status rc_study__save(const rc_study_block *b, const unsigned char *flags, uint64_t ndone,
                         const rc_study_problem *p, const rc_study_options *opt, const char *path,
                         rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of = {0};
  RC_TRY(rc_outfile_open(&of, path, err));
  ckpt_writer w = {of.fp, RC_STUDY_FNV_OFFSET};
  const char *spath = p->file->file ? p->file->file : "";
  size_t slen = strlen(spath);
  ck_put(&w, CKPT_MAGIC, 8);
  ck_u64(&w, CKPT_ORDER);
  uint64_t fields[CKPT_NFIELD] = {CKPT_VERSION,
                                  p->file->hash,
                                  p->scene_hash,
                                  p->options_hash,
                                  p->seed,
                                  p->nsample,
                                  (uint64_t)p->mode,
                                  (uint64_t)(p->sobol != 0),
                                  b->nparam,
                                  b->noutput,
                                  b->rows,
                                  b->vrows,
                                  (uint64_t)opt->rank,
                                  (uint64_t)opt->nranks,
                                  b->lo,
                                  b->hi,
                                  ndone,
                                  slen};
  for (int i = 0; i < CKPT_NFIELD; i++) {
    ck_u64(&w, fields[i]);
  }
  ck_put(&w, spath, slen);
  size_t n = (size_t)(b->hi - b->lo);
  ck_put(&w, flags, n);
  for (size_t k = 0; k < n; k++) {
    if (!flags[k]) {
      continue;
    }
    ck_put(&w, &b->attempt[k], sizeof b->attempt[k]);
    ck_put(&w, b->values + k * b->vrows * b->nparam, b->vrows * b->nparam * sizeof(double));
    ck_put(&w, b->outputs + k * b->rows * b->noutput, b->rows * b->noutput * sizeof(double));
  }
  uint64_t h = w.h;
  fwrite(&h, sizeof h, 1, of.fp);
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  if (status != RC_OK) {
    rc_outfile_abort(&of);
  }
  return status;
}

rc_status rc_study_block_save(const rc_study_block *b, const rc_study_problem *p,
                              const rc_study_options *opt, const char *path, rc_error *err) {
  return rc_study__save(b, b->done, b->ndone, p, opt, path, err);
}

typedef struct ckpt_reader {
  const unsigned char *data;
  size_t size, pos;
} ckpt_reader;

static int ck_get(ckpt_reader *r, void *out, size_t n) {
  if (r->size - r->pos < n) {
    return 0;
  }
  memcpy(out, r->data + r->pos, n);
  r->pos += n;
  return 1;
}

rc_status rc_study_block_load(rc_study_block *b, const rc_study_problem *p,
                              const rc_study_options *opt, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  char *data = NULL;
  size_t size = 0;
  RC_TRY(rc_read_file(&data, &size, path, err));
  ckpt_reader r = {(const unsigned char *)data, size, 0};
  char magic[8];
  uint64_t order = 0, f[CKPT_NFIELD];
  if (!ck_get(&r, magic, 8) || memcmp(magic, CKPT_MAGIC, 8) != 0) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "not a recoil study checkpoint (no RCSTCKP1 header)");
  }
  if (!ck_get(&r, &order, 8) || order != CKPT_ORDER) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written on a machine of another byte order (or corrupt)");
  }
  for (int i = 0; i < CKPT_NFIELD; i++) {
    if (!ck_get(&r, &f[i], 8)) {
      RC_FAIL(RC_ERR_INPUT, path, 0, "truncated checkpoint (%zu bytes)", size);
    }
  }
  uint64_t stored = 0;
  memcpy(&stored, data + size - 8, 8); /* size > 8: the fields were read */
  if (rc_study_fnv1a(RC_STUDY_FNV_OFFSET, data, size - 8) != stored) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (%zu bytes; hash mismatch)",
            size);
  }
  if (f[0] != CKPT_VERSION) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint format version %llu, this recoil reads %llu",
            (unsigned long long)f[0], (unsigned long long)CKPT_VERSION);
  }
  uint64_t slen = f[17];
  if (slen > 65536 || r.size - r.pos < slen) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (study path length %llu)",
            (unsigned long long)slen);
  }
  char spath[65537];
  memcpy(spath, r.data + r.pos, (size_t)slen);
  spath[slen] = '\0';
  r.pos += (size_t)slen;
  if (f[1] != p->file->hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another study: written for %s (hash %016llx), this is %s "
            "(hash %016llx)",
            spath, (unsigned long long)f[1], p->file->file, (unsigned long long)p->file->hash);
  }
  if (f[2] != p->scene_hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another scene: the scene file changed since it was written (hash "
            "%016llx, now %016llx)",
            (unsigned long long)f[2], (unsigned long long)p->scene_hash);
  }
  if (f[3] != p->options_hash) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written with other options (rays, ray seed, bounces, outputs, ...): "
            "resume with the options of the interrupted run");
  }
  if (f[4] != p->seed) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint of seed %llu, this run has seed %llu",
            (unsigned long long)f[4], (unsigned long long)p->seed);
  }
  if (f[5] != p->nsample) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "checkpoint of %llu samples, this run has %llu",
            (unsigned long long)f[5], (unsigned long long)p->nsample);
  }
  if (f[6] != (uint64_t)p->mode || f[7] != (uint64_t)(p->sobol != 0)) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of another mode (mode %llu, sobol %llu; this run: mode %d, sobol %d)",
            (unsigned long long)f[6], (unsigned long long)f[7], (int)p->mode, p->sobol != 0);
  }
  if (f[8] != b->nparam || f[9] != b->noutput || f[10] != b->rows || f[11] != b->vrows) {
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint of %llu parameters and %llu outputs, this run has %zu and %zu",
            (unsigned long long)f[8], (unsigned long long)f[9], b->nparam, b->noutput);
  }
  if (f[13] != (uint64_t)opt->nranks || f[12] != (uint64_t)opt->rank || f[14] != b->lo ||
      f[15] != b->hi) {
    char how[64] = "without mpirun";
    if (f[13] > 1) {
      snprintf(how, sizeof how, "under mpirun -n %llu", (unsigned long long)f[13]);
    }
    RC_FAIL(RC_ERR_INPUT, path, 0,
            "checkpoint written by process %llu of %llu (samples [%llu, %llu)); this is process "
            "%d of %d (samples [%llu, %llu)): resume it %s",
            (unsigned long long)f[12] + 1, (unsigned long long)f[13], (unsigned long long)f[14],
            (unsigned long long)f[15], opt->rank + 1, opt->nranks, (unsigned long long)b->lo,
            (unsigned long long)b->hi, how);
  }
  size_t n = (size_t)(b->hi - b->lo);
  size_t per = sizeof(uint32_t) + (b->vrows * b->nparam + b->rows * b->noutput) * sizeof(double);
  if (f[16] > n || r.size - r.pos < n + 8 || (r.size - r.pos - n - 8) != f[16] * per) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "truncated or corrupt checkpoint (%zu bytes for %llu samples)",
            size, (unsigned long long)f[16]);
  }
  const unsigned char *flags = r.data + r.pos;
  r.pos += n;
  uint64_t count = 0;
  for (size_t k = 0; k < n; k++) {
    count += flags[k] != 0;
  }
  if (count != f[16]) {
    RC_FAIL(RC_ERR_INPUT, path, 0, "corrupt checkpoint (%llu done flags, header says %llu)",
            (unsigned long long)count, (unsigned long long)f[16]);
  }
  for (size_t k = 0; k < n; k++) {
    b->done[k] = 0;
  }
  b->ndone = 0;
  for (size_t k = 0; k < n; k++) {
    if (!flags[k]) {
      continue;
    }
    ck_get(&r, &b->attempt[k], sizeof b->attempt[k]);
    ck_get(&r, b->values + k * b->vrows * b->nparam, b->vrows * b->nparam * sizeof(double));
    ck_get(&r, b->outputs + k * b->rows * b->noutput, b->rows * b->noutput * sizeof(double));
    b->done[k] = 1;
    b->ndone++;
  }
  b->nresumed = b->ndone;
cleanup:
  rc_free(data);
  return status;
}
