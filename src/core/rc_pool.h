/*
 * rc_pool.h -- the one way recoil runs work on threads.
 *
 * rc_pool_run starts `nworkers` threads, each calling work(ctx, w) with its
 * worker index w, and waits for all of them.  Work is claimed inside `work`
 * from a shared counter (rc_pool_claim), never partitioned by worker index,
 * so that the result cannot depend on how many workers ran: a worker that
 * could not be started simply claims nothing.  Results must be combined in
 * item order, not in completion order (the determinism rule: the same seed
 * gives bit-identical results at any thread count).
 *
 * While the workers run, the calling thread calls tick(tick_ctx) every
 * period_s seconds when tick is not NULL (progress, checkpoints, signals);
 * tick runs concurrently with the workers and must lock what it shares.
 *
 * Ownership: ctx and tick_ctx stay the caller's; nothing is allocated that
 * outlives the call.
 */
#ifndef RC_POOL_H
#define RC_POOL_H

#include <stdatomic.h>
#include <stddef.h>

#include "rc_error.h"

/* Worker function: process items claimed from ctx; w in [0, nworkers). */
typedef void (*rc_pool_work)(void *ctx, int w);

/* Periodic callback of the waiting caller (see above). */
typedef void (*rc_pool_tick)(void *tick_ctx);

/* Threads to use for a request of `threads`: threads itself when > 0, else
 * the number of processors online (at least 1). */
int rc_pool_threads(int threads);

/* Run work on nworkers (>= 1) threads and wait for them.  *started (may be
 * NULL) receives how many threads ran.  Fails with RC_ERR_LIBRARY when not
 * one thread can be started (nothing has run then), RC_ERR_NOMEM; when at
 * least one ran, RC_OK: the workers that ran did all the work. */
RC_NODISCARD rc_status rc_pool_run(int *started, int nworkers, rc_pool_work work, void *ctx,
                                   double period_s, rc_pool_tick tick, void *tick_ctx,
                                   rc_error *err);

/* Claim the next item from *next (items 0, 1, 2, ...): returns its index,
 * or `count` and above when none is left. */
static inline size_t rc_pool_claim(atomic_size_t *next) {
  return atomic_fetch_add(next, 1);
}

#endif /* RC_POOL_H */
