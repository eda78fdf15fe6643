/*
 * rc_qmc.h -- deterministic sampling for the ray tracer: hashes, Owen-
 * scrambled Sobol' points and the maps from the unit square to triangles,
 * hemispheres and Phong lobes.  Everything is inline and pure (no global
 * state), so that a sample depends only on its arguments and results are
 * bit-identical at any thread count.
 *
 * Sobol' points.  Dimension d of Sobol' point i is the XOR of the direction
 * numbers v_{d,k} over the set bits k of i (Sobol' 1967; direction numbers
 * of dimensions 1-3 from the primitive polynomials and initial numbers of
 * Joe & Kuo 2008, "Constructing Sobol sequences with better two-dimensional
 * projections", file new-joe-kuo-6.21201; dimension 0 is van der Corput).
 * The table rc_trace_qmc_sobol keeps the direction numbers bit-reversed, so that
 * the nested uniform (Owen) scramble of Burley 2020 ("Practical Hash-based
 * Owen Scrambling", JCGT 9(4), Listings 1-2),
 *     owen(x, s) = reverse(laine_karras(reverse(x), s)),
 * needs one bit reversal per coordinate: a point is kept in the reversed
 * domain, where it is updated in Gray-code order (Antonov & Saleev 1979:
 * point g(k) = k ^ (k >> 1) follows point g(k-1) by one XOR), scrambled by
 * the Laine-Karras permutation, and reversed once.  Owen scrambling keeps
 * the (t,m,s)-net structure of the points and makes each coordinate
 * uniformly distributed, so that averages over independent seeds are
 * unbiased and their spread estimates the error.
 *
 * Maps (all area-preserving, so uniform points stay uniform):
 *   - square to triangle: Heitz 2019, "A Low-Distortion Map Between Triangle
 *     and Square" (barycentrics, piecewise linear);
 *   - square to disk: Shirley & Chiu 1997, "A Low Distortion Map Between Disk
 *     and Square" (concentric map); lifted to the hemisphere it gives cosine-
 *     weighted directions (Malley's method);
 *   - modified Phong lobe about a direction r: cos psi = u^(1/(n+1)), pdf
 *     (n+1)/(2 pi) cos^n psi (Lafortune & Willems 1994), with u the squared
 *     radius and the azimuth the angle of a concentric-map disk point;
 *   - orthonormal basis about a unit vector: Duff et al. 2017, "Building an
 *     Orthonormal Basis, Revisited", JCGT 6(1).
 * Sines and cosines on |t| <= pi/4 come from their Taylor polynomials
 * (degree 15 and 16; truncation below 5e-17), not from libm, so that the
 * directions do not depend on the C library's version.
 */
#ifndef RC_QMC_H
#define RC_QMC_H

#include <math.h>
#include <stdint.h>

#include "../core/rc_vec.h"

/* Number of Sobol' dimensions tabulated (4: two for the point on the
 * triangle, two for the direction). */
#define RC_QMC_DIMS 4

/* Bit-reversed direction numbers: rc_trace_qmc_sobol[d][k] = reverse(v_{d,k}). */
extern const uint32_t rc_trace_qmc_sobol[RC_QMC_DIMS][32];

/* SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix. */
static inline uint64_t rc_trace_qmc_mix64(uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* Hash of two words: mix64(a ^ mix64(b)). */
static inline uint64_t rc_trace_qmc_hash2(uint64_t a, uint64_t b) {
  return rc_trace_qmc_mix64(a ^ rc_trace_qmc_mix64(b));
}

/* Hash of three words. */
static inline uint64_t rc_trace_qmc_hash3(uint64_t a, uint64_t b, uint64_t c) {
  return rc_trace_qmc_hash2(rc_trace_qmc_hash2(a, b), c);
}

static inline uint32_t rc_trace_qmc_reverse(uint32_t x) {
#if defined(__GNUC__)
  x = __builtin_bswap32(x);
#else
  x = (x >> 24) | ((x >> 8) & 0x0000ff00u) | ((x << 8) & 0x00ff0000u) | (x << 24);
#endif
  x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
  x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
  x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
  return x;
}

/* Laine-Karras permutation (Burley 2020, Listing 1): each output bit depends
 * only on the input bits below it. */
static inline uint32_t rc_trace_qmc_lk(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

/* Nested uniform (Owen) scramble of x (Burley 2020, Listing 2). */
static inline uint32_t rc_trace_qmc_owen(uint32_t x, uint32_t seed) {
  return rc_trace_qmc_reverse(rc_trace_qmc_lk(rc_trace_qmc_reverse(x), seed));
}

/* A 32-bit fixed-point number to (0, 1): (x + 1/2) / 2^32. */
static inline double rc_trace_qmc_unit(uint32_t x) {
  return ((double)x + 0.5) * (1.0 / 4294967296.0);
}

/* Unscrambled Sobol' point `index`, dimension d < RC_QMC_DIMS, as 32-bit
 * fixed point (the plain definition, used by the tests). */
static inline uint32_t rc_trace_qmc_sobol_point(uint32_t index, int d) {
  uint32_t y = 0;
  for (int k = 0; index; k++, index >>= 1) {
    if (index & 1u) {
      y ^= rc_trace_qmc_sobol[d][k];
    }
  }
  return rc_trace_qmc_reverse(y);
}

/*
 * Gray-code walk over the Sobol' points of one scramble.  After
 * rc_trace_qmc_walk_init the state holds point 0; rc_trace_qmc_walk_next(k) moves from
 * point g(k-1) to point g(k), k >= 1, g(k) = k ^ (k >> 1).  The first n
 * points visited are {g(0), ..., g(n-1)}, which for n a power of two is the
 * same set as the first n points.
 */
typedef struct rc_trace_qmc_walk {
  uint32_t y[RC_QMC_DIMS];    /* reversed-domain point (unscrambled) */
  uint32_t seed[RC_QMC_DIMS]; /* per-dimension scramble seeds */
} rc_trace_qmc_walk;

static inline void rc_trace_qmc_walk_init(rc_trace_qmc_walk *w, uint64_t seed) {
  for (int d = 0; d < RC_QMC_DIMS; d++) {
    w->y[d] = 0;
    w->seed[d] = (uint32_t)rc_trace_qmc_hash2(seed, (uint64_t)d);
  }
}

static inline void rc_trace_qmc_walk_next(rc_trace_qmc_walk *w, uint32_t k) {
  int bit = __builtin_ctz(k);
  for (int d = 0; d < RC_QMC_DIMS; d++) {
    w->y[d] ^= rc_trace_qmc_sobol[d][bit];
  }
}

/* Scrambled coordinate d of the current point, in (0, 1). */
static inline double rc_trace_qmc_walk_get(const rc_trace_qmc_walk *w, int d) {
  return rc_trace_qmc_unit(rc_trace_qmc_reverse(rc_trace_qmc_lk(w->y[d], w->seed[d])));
}

/*
 * Shuffled, Owen-scrambled 2-D Sobol' point (Burley 2020, Listing 3, 2-D):
 * the index is itself Owen-scrambled with seed, then both coordinates are
 * scrambled with seeds derived from seed.  Used for the dimensions of
 * specular bounces ("padding": each bounce gets its own seed, so bounces are
 * stratified over the rays of a face but decorrelated from each other and
 * from the emission dimensions).
 */
static inline void rc_trace_qmc_shuffled2(uint32_t index, uint64_t seed, double *u0, double *u1) {
  uint32_t i = rc_trace_qmc_owen(index, (uint32_t)seed);
  uint32_t y0 = 0, y1 = 0;
  for (int k = 0; i; k++, i >>= 1) {
    if (i & 1u) {
      y0 ^= rc_trace_qmc_sobol[0][k];
      y1 ^= rc_trace_qmc_sobol[1][k];
    }
  }
  *u0 = rc_trace_qmc_unit(
      rc_trace_qmc_reverse(rc_trace_qmc_lk(y0, (uint32_t)rc_trace_qmc_hash2(seed, 10))));
  *u1 = rc_trace_qmc_unit(
      rc_trace_qmc_reverse(rc_trace_qmc_lk(y1, (uint32_t)rc_trace_qmc_hash2(seed, 11))));
}

/* sin t and cos t for |t| <= pi/4: Taylor polynomials in x = t^2 (degrees
 * 15 and 16 in t), evaluated by Estrin's scheme for instruction-level
 * parallelism (same terms as Horner's rule, shorter dependency chains). */
static inline void rc_trace_qmc_sincos_octant(double t, double *s, double *c) {
  double x = t * t, x2 = x * x, x4 = x2 * x2;
  double s01 = 1.0 - x * (1.0 / 6.0), s23 = 1.0 / 120.0 - x * (1.0 / 5040.0);
  double s45 = 1.0 / 362880.0 - x * (1.0 / 39916800.0);
  double s67 = 1.0 / 6227020800.0 - x * (1.0 / 1307674368000.0);
  *s = t * ((s01 + x2 * s23) + x4 * (s45 + x2 * s67));
  double c01 = 1.0 - x * 0.5, c23 = 1.0 / 24.0 - x * (1.0 / 720.0);
  double c45 = 1.0 / 40320.0 - x * (1.0 / 3628800.0);
  double c67 = 1.0 / 479001600.0 - x * (1.0 / 87178291200.0);
  double c8 = 1.0 / 20922789888000.0;
  *c = (c01 + x2 * c23) + x4 * ((c45 + x2 * c67) + x4 * c8);
}

/*
 * Concentric map of (u0, u1) in the unit square to the unit disk (Shirley &
 * Chiu 1997): the point is (r cos phi, r sin phi); returns r in [0, 1] and
 * (cos phi, sin phi) in *cx, *sy.  Area-preserving: r^2 and phi are
 * independent and uniform on [0,1] and [0, 2 pi).
 */
static inline double rc_trace_qmc_concentric(double u0, double u1, double *cx, double *sy) {
  /* Branch-free (the branches are random, so mispredicted half the time):
   * den is the major coordinate, so |num / den| <= 1; a = b = 0 gives
   * r = 0 (the angle is then irrelevant). */
  double a = 2.0 * u0 - 1.0, b = 2.0 * u1 - 1.0;
  int amaj = fabs(a) > fabs(b);
  double num = amaj ? b : a, den = amaj ? a : b;
  double s, c;
  rc_trace_qmc_sincos_octant((RC_PI / 4.0) * (num / (den != 0.0 ? den : 1.0)), &s, &c);
  /* major a: phi = t; major b: phi = pi/2 - t, cos phi = sin t, sin phi = cos t */
  double sg = copysign(1.0, den);
  *cx = sg * (amaj ? c : s);
  *sy = sg * (amaj ? s : c);
  return fabs(den);
}

/* Orthonormal basis (t1, t2, n) about the unit vector n (Duff et al. 2017). */
static inline void rc_trace_qmc_basis(rc_vec3 n, rc_vec3 *t1, rc_vec3 *t2) {
  double sign = copysign(1.0, n.z);
  double a = -1.0 / (sign + n.z);
  double b = n.x * n.y * a;
  *t1 = rc_v3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
  *t2 = rc_v3(b, sign + n.y * n.y * a, -n.y);
}

/* Cosine-weighted direction about n (pdf cos(theta)/pi) from (u0, u1),
 * given the basis (t1, t2) of rc_trace_qmc_basis (Malley's method on the
 * concentric disk). */
static inline rc_vec3 rc_trace_qmc_cosine_dir(double u0, double u1, rc_vec3 n, rc_vec3 t1,
                                              rc_vec3 t2) {
  double c, s;
  double r = rc_trace_qmc_concentric(u0, u1, &c, &s);
  double x = r * c, y = r * s;
  double z2 = 1.0 - r * r;
  double z = z2 > 0.0 ? sqrt(z2) : 0.0;
  return rc_v3(x * t1.x + y * t2.x + z * n.x, x * t1.y + y * t2.y + z * n.y,
               x * t1.z + y * t2.z + z * n.z);
}

/* Direction drawn from the normalised modified-Phong lobe about the unit
 * vector r with exponent n >= 0: cos psi = u^(1/(n+1)) with u = rho^2 the
 * squared concentric radius; sin psi = sqrt(-expm1(2 ln(u)/(n+1))) keeps
 * full precision for large n. */
static inline rc_vec3 rc_trace_qmc_phong_dir(double u0, double u1, rc_vec3 r, double n) {
  double c, s;
  double rho = rc_trace_qmc_concentric(u0, u1, &c, &s);
  double u = rho * rho;
  double cpsi, spsi;
  if (u <= 0.0) {
    cpsi = 0.0;
    spsi = 1.0;
  } else {
    double l = log(u) / (n + 1.0);
    cpsi = exp(l);
    double s2 = -expm1(2.0 * l);
    spsi = s2 > 0.0 ? sqrt(s2) : 0.0;
  }
  rc_vec3 t1, t2;
  rc_trace_qmc_basis(r, &t1, &t2);
  double x = spsi * c, y = spsi * s;
  return rc_v3(x * t1.x + y * t2.x + cpsi * r.x, x * t1.y + y * t2.y + cpsi * r.y,
               x * t1.z + y * t2.z + cpsi * r.z);
}

/* Barycentric weights (b0, b1, b2) of a uniform point on a triangle from
 * (u0, u1) (Heitz 2019): the square's halves either side of the diagonal map
 * linearly onto the triangle, Jacobian 1/2 on both. */
static inline void rc_trace_qmc_triangle(double u0, double u1, double *b0, double *b1, double *b2) {
  int up = u1 > u0; /* branch-free: the branch would be random */
  double h0 = 0.5 * u0, h1 = 0.5 * u1;
  double t0 = up ? h0 : u0 - h1, t1 = up ? u1 - h0 : h1;
  *b0 = t0;
  *b1 = t1;
  *b2 = 1.0 - t0 - t1;
}

#endif /* RC_QMC_H */
