/*
 * rc_array.h -- growing arrays without a capacity field: an array that has
 * only ever been grown by rc_array_reserve holds room for the next power of
 * two at or above its element count, so appending n elements one at a time
 * costs O(n) copies in all, not O(n^2) (40 000 parts: realloc by one
 * element copied gigabytes under AddressSanitizer).
 */
#ifndef RC_ARRAY_H
#define RC_ARRAY_H

#include <stdlib.h>
#include "rc_alloc.h"

static inline size_t rc_array_capacity(size_t n) {
  size_t c = 1;
  while (c < n) {
    c <<= 1;
  }
  return c;
}

/* Make *arr, which holds `have` elements of `size` bytes (NULL when have is
 * 0), hold at least `want`.  Returns 0 on allocation failure (*arr
 * unchanged), 1 otherwise. */
static inline int rc_array_reserve(void **arr, size_t have, size_t want, size_t size) {
  if (*arr != NULL && have > 0 && rc_array_capacity(have) >= want) {
    return 1;
  }
  size_t cap = rc_array_capacity(want);
  void *q = rc_realloc(*arr, cap * size);
  if (q == NULL) {
    return 0;
  }
  *arr = q;
  return 1;
}

#endif /* RC_ARRAY_H */
