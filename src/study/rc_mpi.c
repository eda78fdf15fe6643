/*
 * rc_mpi.c -- MPI for studies (rc_mpi.h); the only file that includes
 * <mpi.h>.  Without RC_HAVE_MPI every function is the one-process case.
 * Invariant: m->active is 1 exactly between a successful MPI_Init_thread
 * and rc_study_mpi_finalize, and every MPI call is guarded by it.
 */
#include "rc_mpi.h"
#include "../core/rc_alloc.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_config.h"

#if RC_HAVE_MPI
#include <mpi.h>
#endif

int rc_study_mpi_launched(void) {
  const char *v = getenv("OMPI_COMM_WORLD_SIZE");
  if (v == NULL) {
    v = getenv("PMI_SIZE");
  }
  if (v == NULL) {
    v = getenv("PMIX_RANK");
  }
  return v != NULL && v[0] != '\0';
}

static int env_int(const char *name, int fallback) {
  const char *v = getenv(name);
  if (v == NULL || v[0] == '\0') {
    return fallback;
  }
  char *end = NULL;
  long x = strtol(v, &end, 10);
  return end != v && *end == '\0' && x >= 1 && x <= INT_MAX ? (int)x : fallback;
}

rc_status rc_study_mpi_init(rc_study_mpi *m, int *argc, char ***argv, rc_error *err) {
  m->rank = 0;
  m->size = 1;
  m->active = 0;
  m->local_size = 1;
  if (!rc_study_mpi_launched()) {
    return RC_OK;
  }
#if RC_HAVE_MPI
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    return rc_error_set(err, RC_ERR_LIBRARY, NULL, 0, "MPI_Init_thread failed");
  }
  m->active = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &m->rank);
  MPI_Comm_size(MPI_COMM_WORLD, &m->size);
  int local = env_int("OMPI_COMM_WORLD_LOCAL_SIZE", 0);
  if (local == 0) {
    local = env_int("MPI_LOCALNRANKS", m->size);
  }
  m->local_size = local;
  return RC_OK;
#else
  (void)argc;
  (void)argv;
  (void)env_int;
  return rc_error_set(err, RC_ERR_LIBRARY, NULL, 0,
                      "started by an MPI launcher, but this recoil was built without MPI "
                      "(meson setup -Dmpi=enabled with OpenMPI installed); run it without mpirun");
#endif
}

void rc_study_mpi_finalize(rc_study_mpi *m) {
#if RC_HAVE_MPI
  if (m->active) {
    MPI_Finalize();
  }
#endif
  m->active = 0;
  m->rank = 0;
  m->size = 1;
}

void rc_study_mpi_block(uint64_t n, int rank, int size, uint64_t *lo, uint64_t *hi) {
  if (size < 1) {
    size = 1;
  }
  uint64_t q = n / (uint64_t)size, r = n % (uint64_t)size, k = (uint64_t)rank;
  *lo = k * q + (k < r ? k : r);
  *hi = *lo + q + (k < r ? 1 : 0);
}

rc_status rc_study_mpi_agree(const rc_study_mpi *m, rc_status local, rc_error *err) {
#if RC_HAVE_MPI
  if (m->active && m->size > 1) {
    int mine = local != RC_OK ? m->rank : m->size, first = m->size;
    MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (first == m->size) {
      return RC_OK;
    }
    rc_error e;
    if (m->rank == first) {
      e = *err;
      e.status = local;
    }
    MPI_Bcast(&e, (int)sizeof e, MPI_BYTE, first, MPI_COMM_WORLD);
    *err = e;
    return e.status;
  }
#else
  (void)m;
#endif
  (void)err;
  return local;
}

rc_status rc_study_mpi_allgather_rows(const rc_study_mpi *m, double *rows, size_t nrow,
                                      size_t width, rc_error *err) {
  rc_status status = RC_OK;
#if RC_HAVE_MPI
  int *cnt = NULL, *dsp = NULL;
  if (m->active && m->size > 1) {
    if (nrow * width > (size_t)INT_MAX) {
      RC_FAIL(RC_ERR_LIMIT, NULL, 0, "%zu x %zu doubles are too many for one MPI message", nrow,
              width);
    }
    cnt = rc_malloc((size_t)m->size * sizeof *cnt);
    dsp = rc_malloc((size_t)m->size * sizeof *dsp);
    RC_CHECK_ALLOC(cnt && dsp ? cnt : NULL, 8 * (size_t)m->size);
    for (int r = 0; r < m->size; r++) {
      uint64_t lo, hi;
      rc_study_mpi_block(nrow, r, m->size, &lo, &hi);
      cnt[r] = (int)((hi - lo) * width);
      dsp[r] = (int)(lo * width);
    }
    MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, rows, cnt, dsp, MPI_DOUBLE, MPI_COMM_WORLD);
  }
cleanup:
  rc_free(cnt);
  rc_free(dsp);
#else
  (void)m;
  (void)rows;
  (void)nrow;
  (void)width;
  (void)err;
#endif
  return status;
}

double rc_study_mpi_max(const rc_study_mpi *m, double x) {
#if RC_HAVE_MPI
  if (m->active && m->size > 1) {
    double y = x;
    MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return y;
  }
#else
  (void)m;
#endif
  return x;
}

void rc_study_mpi_barrier(const rc_study_mpi *m) {
#if RC_HAVE_MPI
  if (m->active && m->size > 1) {
    MPI_Barrier(MPI_COMM_WORLD);
  }
#else
  (void)m;
#endif
}

/* Copy a complete block into a fresh one of the same range (one process). */
static rc_status copy_block(const rc_study_problem *p, const rc_study_block *mine,
                            rc_study_block *all, rc_error *err) {
  rc_status status = rc_study_block_init(all, p, mine->lo, mine->hi, err);
  if (status != RC_OK) {
    return status;
  }
  size_t n = (size_t)(mine->hi - mine->lo);
  memcpy(all->attempt, mine->attempt, n * sizeof *all->attempt);
  memcpy(all->values, mine->values, n * mine->vrows * mine->nparam * sizeof(double));
  memcpy(all->outputs, mine->outputs, n * mine->rows * mine->noutput * sizeof(double));
  memcpy(all->done, mine->done, n);
  all->ndone = mine->ndone;
  all->nresumed = mine->nresumed;
  all->seconds = mine->seconds;
  return RC_OK;
}

rc_status rc_study_mpi_gather(const rc_study_mpi *m, const rc_study_problem *p,
                              const rc_study_block *mine, rc_study_block *all, rc_error *err) {
  if (!m->active || m->size == 1) {
    return copy_block(p, mine, all, err);
  }
#if RC_HAVE_MPI
  rc_status status = RC_OK;
  int size = m->size;
  int *cnt = NULL, *dsp = NULL;
  rc_study_block tmp;
  memset(&tmp, 0, sizeof tmp);
  size_t per[3] = {1, mine->vrows * mine->nparam, mine->rows * mine->noutput};
  cnt = rc_calloc((size_t)size * 3, sizeof *cnt);
  dsp = rc_calloc((size_t)size * 3, sizeof *dsp);
  if (cnt == NULL || dsp == NULL) {
    status = rc_error_set(err, RC_ERR_NOMEM, NULL, 0,
                          "out of memory gathering the study (%zu bytes)", rc_alloc_failed_bytes());
  }
  /* counts and displacements in elements; INT_MAX limits of MPI_Gatherv */
  for (int r = 0; r < size && status == RC_OK; r++) {
    uint64_t lo, hi;
    rc_study_mpi_block(p->nsample, r, size, &lo, &hi);
    for (int a = 0; a < 3; a++) {
      uint64_t c = (hi - lo) * per[a], s = lo * per[a];
      if (c > INT_MAX || s > INT_MAX) {
        status = rc_error_set(err, RC_ERR_LIMIT, NULL, 0,
                              "study too large to gather with MPI_Gatherv: %llu values at "
                              "offset %llu (limit %d); use fewer samples or outputs",
                              (unsigned long long)c, (unsigned long long)s, INT_MAX);
        break;
      }
      cnt[a * size + r] = (int)c;
      dsp[a * size + r] = (int)s;
    }
  }
  if (status == RC_OK && m->rank == 0) {
    status = rc_study_block_init(&tmp, p, 0, p->nsample, err);
  }
  status = rc_study_mpi_agree(m, status, err);
  if (status == RC_OK) {
    int n = (int)(mine->hi - mine->lo);
    int root = m->rank == 0;
    MPI_Gatherv(mine->attempt, n, MPI_UINT32_T, root ? tmp.attempt : NULL, cnt, dsp, MPI_UINT32_T,
                0, MPI_COMM_WORLD);
    MPI_Gatherv(mine->values, n * (int)per[1], MPI_DOUBLE, root ? tmp.values : NULL, cnt + size,
                dsp + size, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    MPI_Gatherv(mine->outputs, n * (int)per[2], MPI_DOUBLE, root ? tmp.outputs : NULL,
                cnt + 2 * size, dsp + 2 * size, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    unsigned long long res = mine->nresumed, sum = 0;
    MPI_Reduce(&res, &sum, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, 0, MPI_COMM_WORLD);
    double sec = mine->seconds, smax = 0.0;
    MPI_Reduce(&sec, &smax, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    if (root) {
      memset(tmp.done, 1, (size_t)p->nsample);
      tmp.ndone = p->nsample;
      tmp.nresumed = sum;
      tmp.seconds = smax;
      *all = tmp;
      memset(&tmp, 0, sizeof tmp);
    }
  }
  rc_study_block_free(&tmp);
  rc_free(cnt);
  rc_free(dsp);
  return status;
#else
  return rc_error_set(err, RC_ERR_INTERNAL, NULL, 0, "MPI gather without MPI");
#endif
}
