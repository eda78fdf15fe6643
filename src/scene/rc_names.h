/*
 * rc_names.h -- a name -> index hash table (open addressing, FNV-1a), so
 * that the scene reader finds duplicate and referenced names in O(1)
 * instead of comparing with every name before (40 000 parts took 90 s).
 * Keys are borrowed: the strings must outlive the table.
 */
#ifndef RC_NAMES_H
#define RC_NAMES_H

#include <stddef.h>

typedef struct rc_scene_names {
  size_t cap;        /* slots, a power of two (0 before the first put) */
  size_t n;          /* names held */
  const char **keys; /* cap borrowed keys, NULL = empty slot */
  size_t *vals;      /* cap indices */
} rc_scene_names;

/* Index stored for `name`, or (size_t)-1. t may be zero-initialised. */
size_t rc_scene_names_get(const rc_scene_names *t, const char *name);

/* Store name -> index (replacing an existing entry).  Returns 0 when out of
 * memory (the table is unchanged), 1 otherwise. */
int rc_scene_names_put(rc_scene_names *t, const char *name, size_t index);

/* Free the table's arrays (not the keys) and zero it. */
void rc_scene_names_free(rc_scene_names *t);

#endif /* RC_NAMES_H */
