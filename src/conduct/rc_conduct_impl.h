/*
 * rc_conduct_impl.h -- internals shared by the files of src/conduct:
 * rc_conduct.c (options, labels, assembly of the pair list into the CSR
 * matrix, rc_conduct_build, the matrix operations), rc_conduct_network.c
 * (the in-plane pairs of each part, (Eqs. T0–T3), and the cocircular merge
 * (Eq. T2b)) and rc_conduct_couple.c (the <conductor> couplings (Eq. T4)).  Not part
 * of the API (rc_conduct.h).
 *
 * Data: the pair list, pairs (f, g, G) with f != g and G in W/K, grown by
 * rc_conduct_pairbuf_push; every phase appends to it and the assembly
 * turns it into the symmetric matrix.
 */
#ifndef RC_CONDUCT_IMPL_H
#define RC_CONDUCT_IMPL_H

#include "rc_conduct.h"

/* ------------------------------------------------------------ pair list */

typedef struct gpair {
  size_t f, g;
  double G;
} gpair;

typedef struct pairbuf {
  gpair *p;
  size_t n, cap;
} pairbuf;

/* Append (f, g, G); 0 when out of memory. */
int rc_conduct_pairbuf_push(pairbuf *b, size_t f, size_t g, double G);

/* Bytes the next growth of b asks for (the allocation-failure messages). */
static inline size_t rc_conduct_pairbuf_grow_bytes(const pairbuf *b) {
  return (b->cap ? 2 * b->cap : 1024) * sizeof(gpair);
}

/* "'name'" or "3" for part p. */
void rc_conduct_part_label(char *buf, size_t n, const char *const *names, size_t p);

/* Corner k of facet f. */
static inline rc_vec3 rc_conduct_corner(const rc_mesh *m, size_t f, int k) {
  return rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k]);
}

/* The in-plane pairs of every part (Eqs. T0–T3) into pb, then the cocircular merge (Eq. T2b);
 * the workspace is sized for the largest part and allocated once. */
RC_NODISCARD rc_status rc_conduct_inplane(const rc_mesh *mesh, const double *kappa,
                                          const rc_conduct_options *opt, rc_conduct_stats *st,
                                          pairbuf *pb, rc_error *err);

/* Rule (Eq. T4): the pairs of coupling ci (cp) appended to out; longest: the longest edge of
 * every facet, m.  RC_ERR_INPUT (a part without facets of positive area), RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_conduct_coupling_pairs(const rc_mesh *m, const rc_conduct_coupling *cp,
                                                 size_t ci, const char *const *names,
                                                 const rc_conduct_options *opt,
                                                 const double *longest, pairbuf *out,
                                                 rc_conduct_stats *st, rc_error *err);

#endif /* RC_CONDUCT_IMPL_H */
