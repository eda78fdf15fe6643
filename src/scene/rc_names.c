/*
 * rc_names.c -- name -> index hash table (rc_names.h).  Linear probing,
 * load factor at most 1/2.
 */
#include "rc_names.h"
#include "../core/rc_alloc.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t fnv1a(const char *s) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (; *s; s++) {
    h = (h ^ (unsigned char)*s) * 0x100000001b3ULL;
  }
  return h;
}

size_t rc_scene_names_get(const rc_scene_names *t, const char *name) {
  if (t->cap == 0) {
    return (size_t)-1;
  }
  for (size_t i = (size_t)fnv1a(name) & (t->cap - 1);; i = (i + 1) & (t->cap - 1)) {
    if (t->keys[i] == NULL) {
      return (size_t)-1;
    }
    if (strcmp(t->keys[i], name) == 0) {
      return t->vals[i];
    }
  }
}

static void insert(const char **keys, size_t *vals, size_t cap, const char *name, size_t index) {
  size_t i = (size_t)fnv1a(name) & (cap - 1);
  while (keys[i] != NULL && strcmp(keys[i], name) != 0) {
    i = (i + 1) & (cap - 1);
  }
  keys[i] = name;
  vals[i] = index;
}

int rc_scene_names_put(rc_scene_names *t, const char *name, size_t index) {
  if (2 * (t->n + 1) > t->cap) {
    size_t cap = t->cap ? 2 * t->cap : 64;
    const char **keys = rc_calloc(cap, sizeof *keys);
    size_t *vals = rc_calloc(cap, sizeof *vals);
    if (keys == NULL || vals == NULL) {
      rc_free(keys);
      rc_free(vals);
      return 0;
    }
    for (size_t i = 0; i < t->cap; i++) {
      if (t->keys[i] != NULL) {
        insert(keys, vals, cap, t->keys[i], t->vals[i]);
      }
    }
    rc_free(t->keys);
    rc_free(t->vals);
    t->keys = keys;
    t->vals = vals;
    t->cap = cap;
  }
  if (rc_scene_names_get(t, name) == (size_t)-1) {
    t->n++;
  }
  insert(t->keys, t->vals, t->cap, name, index);
  return 1;
}

void rc_scene_names_free(rc_scene_names *t) {
  rc_free(t->keys);
  rc_free(t->vals);
  memset(t, 0, sizeof *t);
}
