/*
 * rc_mpi.h -- the study's use of MPI, kept behind a small interface: this
 * module's .c file is the only one that includes <mpi.h>.
 *
 * rc_study_mpi holds this process's rank and the process count.  MPI is started
 * only when the process was launched by an MPI launcher (the environment
 * has OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK); otherwise, and in a
 * build without MPI (RC_HAVE_MPI 0), rank 0 of 1 and no MPI call is ever
 * made.  Only the calling (main) thread makes MPI calls
 * (MPI_THREAD_FUNNELED); the study's worker threads never do.
 *
 * Blocks: the groups 0 .. N-1 are split into contiguous blocks, rank r
 * holding [lo_r, hi_r) with lo_r = r q + min(r, m), q = N / size,
 * m = N mod size (the first m ranks hold one more).  Every collective below
 * must be called by every rank, in the same order.
 */
#ifndef RC_MPI_H
#define RC_MPI_H

#include <stdint.h>

#include "../core/rc_error.h"
#include "rc_study.h"

typedef struct rc_study_mpi {
  int rank, size;
  int active;     /* 1: MPI_Init was called (MPI_Finalize is due) */
  int local_size; /* processes on this machine (for the default thread count), >= 1 */
} rc_study_mpi;

/* 1 when an MPI launcher started this process (environment, above). */
int rc_study_mpi_launched(void);

/*
 * Start MPI if launched by mpirun (MPI_Init_thread, MPI_THREAD_FUNNELED),
 * else rank 0 of 1.  Failure: RC_ERR_LIBRARY when MPI cannot start, or
 * when launched by mpirun in a build without MPI (the processes would all
 * run the whole study).
 */
RC_NODISCARD rc_status rc_study_mpi_init(rc_study_mpi *m, int *argc, char ***argv, rc_error *err);

/* MPI_Finalize when active; the record becomes rank 0 of 1. */
void rc_study_mpi_finalize(rc_study_mpi *m);

/* [lo, hi) of rank `rank` of `size` for n groups (formula above). */
void rc_study_mpi_block(uint64_t n, int rank, int size, uint64_t *lo, uint64_t *hi);

/*
 * Collective: every rank passes its status (and its error record in err).
 * Returns, on every rank, the status of the lowest-ranked process that
 * failed (RC_OK if none) with that process's error record copied into err
 * (MPI_Allreduce MIN of the failing rank, then MPI_Bcast of the record), so
 * that all ranks stop together and rank 0 can print the message.
 */
RC_NODISCARD rc_status rc_study_mpi_agree(const rc_study_mpi *m, rc_status local, rc_error *err);

/*
 * Collective: gather every rank's block (rc_study_block of [lo_r, hi_r),
 * complete) to rank 0, which gets the whole study [0, N) in *all
 * (allocated with rc_study_block_init; other ranks: *all untouched).
 * MPI_Gatherv of the attempts (as doubles), the value rows and the output
 * rows in rank order, which is index order.  nresumed is summed; seconds is
 * the largest of the ranks'.  Failure: RC_ERR_LIMIT when a rank's share
 * exceeds INT_MAX doubles, RC_ERR_NOMEM, RC_ERR_LIBRARY (returned on every
 * rank, like rc_study_mpi_agree).
 */
RC_NODISCARD rc_status rc_study_mpi_gather(const rc_study_mpi *m, const rc_study_problem *p,
                                           const rc_study_block *mine, rc_study_block *all,
                                           rc_error *err);

/*
 * Collective: rows [lo_r, hi_r) of an nrow x width row-major array (the
 * rc_study_mpi_block split of nrow) are filled on rank r; afterwards every rank
 * holds all rows (MPI_Allgatherv in rank order; nothing on one process).
 * For work shared by all ranks, such as a surrogate's design.  Failure:
 * RC_ERR_LIMIT when the array exceeds INT_MAX doubles, RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_mpi_allgather_rows(const rc_study_mpi *m, double *rows, size_t nrow,
                                                   size_t width, rc_error *err);

/* Collective: the largest of x over the ranks (x itself on one process). */
double rc_study_mpi_max(const rc_study_mpi *m, double x);

/* Collective barrier (nothing on one process). */
void rc_study_mpi_barrier(const rc_study_mpi *m);

#endif /* RC_MPI_H */
