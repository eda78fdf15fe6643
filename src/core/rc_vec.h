/*
 * rc_vec.h -- 3-vectors and rigid transforms, all inline, all in double.
 *
 * rc_vec3 is a plain value (x, y, z).  rc_xform is the affine map
 * p -> R p + t with R a 3x3 rotation stored row-major; transforms compose
 * right to left: rc_xform_compose(a, b) applies b first, then a.
 * Lengths are in metres, angles in degrees only where the name says so.
 */
#ifndef RC_VEC_H
#define RC_VEC_H

#include <math.h>

#include "rc_const.h"

typedef struct rc_vec3 {
  double x, y, z;
} rc_vec3;
/* &v.x may be used as double[3] (I/O, JSON): no padding. */
_Static_assert(sizeof(rc_vec3) == 3 * sizeof(double), "rc_vec3 must be three packed doubles");

typedef struct rc_xform {
  double r[3][3]; /* rotation, row-major */
  rc_vec3 t;      /* translation, m */
} rc_xform;

static inline rc_vec3 rc_v3(double x, double y, double z) {
  rc_vec3 v = {x, y, z};
  return v;
}
static inline rc_vec3 rc_v3_add(rc_vec3 a, rc_vec3 b) {
  return rc_v3(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline rc_vec3 rc_v3_sub(rc_vec3 a, rc_vec3 b) {
  return rc_v3(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline rc_vec3 rc_v3_scale(rc_vec3 a, double s) {
  return rc_v3(a.x * s, a.y * s, a.z * s);
}
static inline double rc_v3_dot(rc_vec3 a, rc_vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline rc_vec3 rc_v3_cross(rc_vec3 a, rc_vec3 b) {
  return rc_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double rc_v3_norm(rc_vec3 a) {
  return sqrt(rc_v3_dot(a, a));
}
/* a / |a|; the zero vector is returned unchanged. */
static inline rc_vec3 rc_v3_normalize(rc_vec3 a) {
  double n = rc_v3_norm(a);
  return n > 0.0 ? rc_v3_scale(a, 1.0 / n) : a;
}
/* Read/write a vector stored as three consecutive doubles. */
static inline rc_vec3 rc_v3_load(const double *p) {
  return rc_v3(p[0], p[1], p[2]);
}
static inline void rc_v3_store(double *p, rc_vec3 v) {
  p[0] = v.x;
  p[1] = v.y;
  p[2] = v.z;
}

static inline rc_xform rc_xform_identity(void) {
  rc_xform x = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0}};
  return x;
}

/* Rotation by angle_deg about the axis (ax, ay, az) (right-hand rule),
 * Rodrigues' formula. The axis need not be unit; a zero axis gives identity. */
static inline rc_xform rc_xform_rotation(rc_vec3 axis, double angle_deg) {
  rc_xform x = rc_xform_identity();
  double n = rc_v3_norm(axis);
  if (n == 0.0) {
    return x;
  }
  rc_vec3 k = rc_v3_scale(axis, 1.0 / n);
  double th = angle_deg * RC_PI / 180.0, c = cos(th), s = sin(th), v = 1.0 - c;
  x.r[0][0] = c + k.x * k.x * v;
  x.r[0][1] = k.x * k.y * v - k.z * s;
  x.r[0][2] = k.x * k.z * v + k.y * s;
  x.r[1][0] = k.y * k.x * v + k.z * s;
  x.r[1][1] = c + k.y * k.y * v;
  x.r[1][2] = k.y * k.z * v - k.x * s;
  x.r[2][0] = k.z * k.x * v - k.y * s;
  x.r[2][1] = k.z * k.y * v + k.x * s;
  x.r[2][2] = c + k.z * k.z * v;
  return x;
}

static inline rc_xform rc_xform_translation(rc_vec3 t) {
  rc_xform x = rc_xform_identity();
  x.t = t;
  return x;
}

static inline rc_vec3 rc_xform_vector(const rc_xform *x, rc_vec3 v) {
  return rc_v3(x->r[0][0] * v.x + x->r[0][1] * v.y + x->r[0][2] * v.z,
               x->r[1][0] * v.x + x->r[1][1] * v.y + x->r[1][2] * v.z,
               x->r[2][0] * v.x + x->r[2][1] * v.y + x->r[2][2] * v.z);
}

static inline rc_vec3 rc_xform_point(const rc_xform *x, rc_vec3 p) {
  return rc_v3_add(rc_xform_vector(x, p), x->t);
}

/* a after b: p -> a(b(p)). */
static inline rc_xform rc_xform_compose(const rc_xform *a, const rc_xform *b) {
  rc_xform c;
  for (int i = 0; i < 3; i++) {
    for (int j = 0; j < 3; j++) {
      c.r[i][j] = a->r[i][0] * b->r[0][j] + a->r[i][1] * b->r[1][j] + a->r[i][2] * b->r[2][j];
    }
  }
  c.t = rc_xform_point(a, b->t);
  return c;
}

#endif /* RC_VEC_H */
