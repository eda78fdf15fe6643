/*
 * rc_trace_impl.h -- internals shared by the files of the ray-tracing module
 * (not installed, not for other modules): growable byte buffers, the raw
 * (unnormalised) form of a result and the per-part aggregation kernel.
 *
 * Raw form.  While tracing, and between tolerance rounds, a result holds
 * sums instead of means: val, escape, emom, pval, pmom and ptorque hold
 * sum over rays of the weights (momenta), and the *_var arrays hold
 * M2 = sum over batches b of x_b^2, x_b = S_b / n the batch mean (n rays per
 * batch).  rc_trace__finalize turns them into means S / N (N = B n) and
 * variances (M2 - B x^2) / (B (B - 1)), clamped at 0.  Sums of two raw
 * results with the same n are again raw results (rounds merge by adding).
 */
#ifndef RC_TRACE_IMPL_H
#define RC_TRACE_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "rc_trace.h"

typedef struct rc_gbuf {
  char *p;
  size_t n;   /* bytes used */
  size_t cap; /* bytes allocated */
} rc_gbuf;

/* Append `bytes` bytes (src NULL: reserve them, contents undefined); 0 on
 * allocation failure (buffer unchanged). */
int rc_trace__push(rc_gbuf *b, const void *src, size_t bytes);
/* Give up the storage (shrunk to fit) and reset the buffer; NULL if empty. */
void *rc_trace__take(rc_gbuf *b);
void rc_trace__gfree(rc_gbuf *b);

/* Allocate the per-face arrays of a channel (row, prow: nface + 1 zeros;
 * escape, escape_var: nface; emom, emom_var: 3 nface, all zero). 0 on
 * failure (nothing left allocated). */
int rc_trace__channel_alloc(rc_trace_channel *c, size_t nface);
/* Allocate the batch-group arrays besc, bemom, betor (zeros) for G groups. 0 on failure (the
 * caller frees the channel). */
int rc_trace__channel_alloc_groups(rc_trace_channel *c, size_t nface, int groups);
void rc_trace__channel_free(rc_trace_channel *c);

/* Raw -> normalised (see above); N rays per active face in B batches. */
void rc_trace__finalize(rc_trace_result *r);

/* Aggregation kernel behind rc_trace_aggregate; raw != 0 reads a raw result
 * (means S / N, variances from M2 with r->batches). */
RC_NODISCARD rc_status rc_trace__aggregate(rc_trace_parts **out, const rc_trace_result *r,
                                           const rc_mesh *m, int which, int raw, rc_error *err);

/* Index of entry (i, j) in the CSR rows (row, col: columns ascending), or
 * (size_t)-1 (binary search). */
size_t rc_trace__find_entry(const size_t *row, const uint32_t *col, size_t i, size_t j);

/* Number of parts of a mesh as the tracer counts them. */
size_t rc_trace__npart(const rc_mesh *m);

/* 1 if face `face` (2f front, 2f + 1 back) of m is active: its side bit is
 * set and the facet has a positive finite area. */
int rc_trace__face_active(const rc_mesh *m, size_t face);

/* Largest options.max_bounces. */
#define RC_TRACE_BOUNCE_LIMIT 255

/* Monotonic wall clock, seconds. */
double rc_trace__now(void);

#endif /* RC_TRACE_IMPL_H */
