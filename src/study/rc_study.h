/*
 * rc_study.h -- the study driver: a block of a study's samples evaluated on
 * worker threads, with the `invalid` policy, checkpoints and resume, and the
 * statistics taken afterwards in sample order.
 *
 * Groups.  The global index space is k = 0 .. N-1 (N = the sample count).
 * In plain Monte Carlo group k is one row: the parameter values
 * x = rc_study_sampler_draw(stream 0, sample k, attempt a_k).  With Sobol' indices
 * (Saltelli's scheme, Saltelli et al., Comput. Phys. Commun. 181 (2010)
 * 259) group k holds d + 2 rows: A_k (stream 0, attempt a_k), B_k (stream
 * 1, the same attempt) and, for i = 0 .. d-1, A_B^i_k = A_k with its
 * column i taken from B_k: N (d + 2) evaluations in all.  A_k is the very
 * sample of a plain run with the same seed, so the summaries of a --sobol
 * run equal those of the plain run (unless a rejection was caused by an
 * A_B^i row only, see below).
 *
 * Invalid values.  Before anything is evaluated every row of every pending
 * group is checked (rc_scene_target_check on the base scene; a material whose
 * diffuse and specular reflectances are both parameters is checked as the
 * pair: both in [0, 1] and k_d + k_s <= 1).  A group with an unphysical row
 * is, by the study's `invalid` attribute, either an error (RC_ERR_INPUT at
 * the parameter's FILE:LINE, naming the sample index and the value) or
 * redrawn with attempt a_k + 1 (all rows of the group together) up to
 * opt.max_attempts draws.  The check and the evaluation skip every group
 * after the lowest failing one found so far, and the lowest failing group
 * wins, so the error reported does not depend on the number of threads or
 * processes (the checks and evaluations are deterministic).
 *
 * Block.  An rc_study_block holds groups [lo, hi) (an MPI rank's share, or
 * everything): the accepted attempt, the value rows (A, and B with Sobol'),
 * the output rows and a done flag per group.  Results live at the group's
 * index, never in completion order, so every statistic computed from a
 * complete block (rc_study_summarize, rc_study_sobol, ...) is bit-identical
 * for any number of threads, processes or resumes.
 *
 * Threads.  opt.threads workers (rc_pool_run), one rc_study_eval each, claim chunks of
 * pending groups from a mutex-protected counter; a group's outputs are
 * written by the worker that claimed it, and its done flag is set under the
 * mutex afterwards.  The calling thread does not evaluate: it wakes every
 * opt.progress_period seconds to draw the progress bar and, every
 * opt.checkpoint_interval seconds, writes a checkpoint of the done groups.
 *
 * Checkpoints (binary, native byte order, refused on another byte order):
 *   "RCSTCKP1", uint64 0x0102030405060708, then uint64 fields: version (1),
 *   study hash, scene hash, options hash, seed, N, mode, sobol, nparam,
 *   noutput, rows, vrows, rank, nranks, lo, hi, done count, length of the
 *   study path; the study path (bytes); the done flags (hi - lo bytes);
 *   then per done group in index order its attempt (uint32), vrows x nparam
 *   values and rows x noutput outputs (doubles); last the FNV-1a 64 hash of
 *   every byte before it.  Written atomically (rc_outfile).
 */
#ifndef RC_STUDY_H
#define RC_STUDY_H

#include <stddef.h>
#include <stdio.h>
#include <stdint.h>

#include "../study/rc_study_file.h"
#include "../scene/rc_target.h"
#include "rc_sample.h"
#include "rc_stats.h"
#include "rc_study_eval.h"
#include "rc_study_problem.h"

/* FNV-1a 64 (Fowler, Noll, Vo): h = (h XOR byte) * 0x100000001b3 per byte,
 * from h = RC_STUDY_FNV_OFFSET.  For the hashes that checkpoints carry. */
#define RC_STUDY_FNV_OFFSET 0xcbf29ce484222325ULL
uint64_t rc_study_fnv1a(uint64_t h, const void *data, size_t n);

/* What a block evaluates: rc_study_problem (rc_study_problem.h). */

typedef struct rc_study_options {
  int threads;                /* worker threads; 0 = all online cores (default 0) */
  uint32_t max_attempts;      /* invalid="reject": most draws of one group (default 1000) */
  size_t chunk;               /* groups claimed at a time; 0 = automatic: pending / (16 T),
                                 clamped to [1, 256] (default 0) */
  const char *checkpoint;     /* periodic checkpoint file; NULL = none (default NULL) */
  double checkpoint_interval; /* s between checkpoints; <= 0: none (default 5) */
  int progress;               /* 1: progress bar on stderr (default 0) */
  double progress_period;     /* s between progress updates (default 0.2) */
  int rank, nranks;           /* this process and the count, for checkpoints (default 0, 1) */
} rc_study_options;

void rc_study_options_default(rc_study_options *opt);

typedef struct rc_study_block {
  uint64_t nsample;       /* N of the whole study */
  uint64_t lo, hi;        /* the groups held, 0 <= lo <= hi <= N */
  size_t nparam, noutput; /* d, outputs of the setup */
  size_t rows;            /* evaluations per group: 1, or d + 2 with Sobol' */
  size_t vrows;           /* value rows stored per group: 1, or 2 (A, B) */
  uint32_t *attempt;      /* hi - lo: the accepted attempt of each group */
  double *values;         /* (hi - lo) vrows nparam: row r of group k at
                             ((k - lo) vrows + r) nparam */
  double *outputs;        /* (hi - lo) rows noutput: row r (0 A, 1 B, 2 + i A_B^i) of
                             group k at ((k - lo) rows + r) noutput */
  unsigned char *done;    /* hi - lo: 1 when the group's outputs are stored */
  uint64_t ndone;         /* groups done */
  uint64_t nresumed;      /* of which loaded from a checkpoint */
  double seconds;         /* wall time of the last rc_study_block_run */
} rc_study_block;

/* Allocate a block of groups [lo, hi) of problem p (nothing done).
 * Failure: RC_ERR_INPUT for lo > hi or hi > N, RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_study_block_init(rc_study_block *b, const rc_study_problem *p,
                                           uint64_t lo, uint64_t hi, rc_error *err);

/*
 * Load the done groups of a checkpoint into b (a block from
 * rc_study_block_init of the same problem and range).  Refused with
 * RC_ERR_INPUT at `path`:0 and one line naming what differs: not a
 * checkpoint or corrupt (magic, size, hash), another study (study hash:
 * both study paths and hashes in the message), another scene or other
 * options, another seed, sample count, mode, Sobol' flag, output or
 * parameter count, another process count or block (with the mpirun -n to
 * use).  A missing file: RC_ERR_INPUT.
 */
RC_NODISCARD rc_status rc_study_block_load(rc_study_block *b, const rc_study_problem *p,
                                           const rc_study_options *opt, const char *path,
                                           rc_error *err);

/* Write the done groups of b to `path` atomically (format above).
 * Failure: RC_ERR_IO, RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_study_block_save(const rc_study_block *b, const rc_study_problem *p,
                                           const rc_study_options *opt, const char *path,
                                           rc_error *err);

/*
 * Evaluate every group of b that is not done: draw and check (invalid
 * policy above), then rc_study_eval_run on opt->threads threads, with
 * progress and periodic checkpoints.  On success every group is done.
 * Failure: the lowest failing group's error (RC_ERR_INPUT at the
 * parameter's FILE:LINE for an unphysical value with invalid="error" or
 * after max_attempts rejections; the evaluator's error prefixed with the
 * sample index), RC_ERR_IO (checkpoint), RC_ERR_NOMEM, RC_ERR_LIBRARY
 * (threads).  Groups finished before a failure stay done.
 */
RC_NODISCARD rc_status rc_study_block_run(rc_study_block *b, const rc_study_problem *p,
                                          const rc_study_options *opt, rc_error *err);

void rc_study_block_free(rc_study_block *b);

/* x[k - lo] = output o of row r of every group k of b (hi - lo values). */
void rc_study_column(const rc_study_block *b, size_t r, size_t o, double *x);

/*
 * Summaries of every output over the A rows (the Monte Carlo samples) of a
 * complete block, in index order (rc_study_summary_compute): out[noutput].
 * Failure: as rc_study_summary_compute (N < 2, a non-finite output) with the
 * output's name, RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_summarize(const rc_study_block *b, const rc_study_problem *p,
                                          rc_study_summary *out, rc_error *err);

/*
 * Sobol' indices of a complete --sobol block: for output o and parameter i,
 * S1[o d + i], ST[o d + i] and their errors (rc_study_sobol_indices with fA, fB,
 * fAB the A, B and A_B^i rows in index order).  An output constant over
 * the A and B rows has no indices: NAN, and constant[o] = 1 (else 0).
 * Failure: RC_ERR_INPUT (not a Sobol' block, N < 2), as rc_study_sobol_indices,
 * RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_sobol(const rc_study_block *b, double *S1, double *ST,
                                      double *S1_err, double *ST_err, int *constant, rc_error *err);

/* The samples of a complete block [0, N) as CSV on fp: a header line
 * "sample", the parameter names, the reported outputs' names (RFC 4180
 * quoting), then per group its index, its A row's values and its nuser
 * outputs (%.17g: the doubles exactly). */
void rc_study_write_csv(FILE *fp, const rc_study_block *b, const rc_study_problem *p);

/* The largest of 0 and output o over every row of a complete block (for
 * the closures, which are >= 0). */
double rc_study_column_max(const rc_study_block *b, size_t o);

/*
 * The surrogate's check (docs/theory.md S1): the A rows of the first
 * *ncheck = min(check-samples, N) groups of a complete block b, evaluated
 * again exactly (rc_study_evaluate_rows on `threads` threads); per output o
 * of the setup, max_err[o] = max |surrogate - exact| and rms_err[o] their
 * RMS (the caller's arrays, b->noutput each).  Failure: the evaluator's
 * errors, RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_surrogate_check(const rc_study_block *b, const rc_study_problem *p,
                                                int threads, size_t *ncheck, double *max_err,
                                                double *rms_err, rc_error *err);

/*
 * Evaluate nrow rows of parameter values (rows: nrow x d) into out
 * (nrow x noutput of the setup) on `threads` worker threads (one
 * rc_study_eval each; the numerical libraries on one thread, as in
 * rc_study_block_run), by rc_study_eval_run_exact when exact != 0, else by
 * rc_study_eval_run (the surrogate when the setup has one).  Each row's
 * result is independent of the thread that ran it.  For the surrogate's
 * design and its check samples.  Failure: the lowest failing row's error.
 */
RC_NODISCARD rc_status rc_study_evaluate_rows(const rc_study_setup *setup, const double *rows,
                                              size_t nrow, size_t d, int threads, int exact,
                                              double *out, rc_error *err);

/*
 * One-at-a-time sensitivity (tornado): parameter i at the quantiles q_lo
 * and q_hi of its distribution (rc_study_dist_quantile; typically 0.025 and
 * 0.975) with every other parameter at its median Q(0.5), correlations
 * ignored.  2 d + 1 evaluations on `threads` threads (0 = all cores):
 *   base[o]                = f(medians),
 *   x_lo[i], x_hi[i]       = Q_i(q_lo), Q_i(q_hi),
 *   f_lo[i noutput + o]    = f(medians with x_i = x_lo[i]), f_hi likewise.
 * The swing of parameter i on output o is |f_hi - f_lo|.
 * Failure: RC_ERR_INPUT for q_lo, q_hi outside (0, 1) or q_lo >= q_hi, a
 * row with an unphysical value (FILE:LINE of the parameter, "tornado"), the
 * evaluator's errors, RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_study_tornado(const rc_study_problem *p, int threads, double q_lo,
                                        double q_hi, double *base, double *x_lo, double *x_hi,
                                        double *f_lo, double *f_hi, rc_error *err);

/*
 * Running mean and standard deviation of x[0 .. n-1] in index order
 * (Welford's recurrence, mean_k = mean_{k-1} + (x_k - mean_{k-1}) / k,
 * M2_k = M2_{k-1} + (x_k - mean_{k-1})(x_k - mean_k)) at up to npoint sample
 * counts spaced evenly in log n from 2 to n (duplicates dropped):
 * count[j], mean[j], std[j] = sqrt(M2 / (count - 1)), merr[j] = std / sqrt(count).
 * Returns the number of points written (0 when n < 2 or npoint < 2).
 */
size_t rc_study_convergence(const double *x, size_t n, size_t npoint, size_t *count, double *mean,
                            double *std, double *merr);

/* Worker threads of opt.threads = 0: the online cores divided by `share`
 * (processes on this machine), at least 1. */
int rc_study_default_threads(int share);

#endif /* RC_STUDY_H */
