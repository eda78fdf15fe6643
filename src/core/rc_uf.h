/*
 * rc_uf.h -- union-find over the indices 0..n-1: parent[i] == i marks a
 * root; the caller owns parent[] (n entries, initialised to parent[i] = i)
 * and links two roots by parent[ra] = rb.  Used for the connected pieces of
 * the conduction network (src/conduct) and the anchored facet groups of the
 * thermal model (src/thermal).
 */
#ifndef RC_UF_H
#define RC_UF_H

#include <stddef.h>

/* The root of i's set, halving the path from i on the way (each visited
 * entry is pointed at its grandparent). */
static inline size_t rc_uf_find(size_t *parent, size_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

#endif /* RC_UF_H */
