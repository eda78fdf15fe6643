/*
 * test_qmc.c -- the sampling kernels of src/trace/rc_qmc.h: Sobol' direction
 * numbers (recomputed here from the Joe-Kuo recurrence), net properties of
 * the unscrambled and Owen-scrambled points, and the moments of the maps to
 * triangles, cosine-weighted hemispheres and Phong lobes against their exact
 * values.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "rc_test.h"
#include "trace/rc_qmc.h"

static uint32_t rev32(uint32_t x) {
  uint32_t r = 0;
  for (int i = 0; i < 32; i++) {
    r = (r << 1) | ((x >> i) & 1u);
  }
  return r;
}

/* Direction numbers V[1..32] of Joe & Kuo's construction (their sobol.cc). */
static void joe_kuo(int d, uint32_t V[33]) {
  static const unsigned s_[4] = {0, 1, 2, 3}, a_[4] = {0, 0, 1, 1};
  static const unsigned m_[4][3] = {{0}, {1}, {1, 3}, {1, 3, 1}};
  if (d == 0) {
    for (int i = 1; i <= 32; i++) {
      V[i] = 1u << (32 - i);
    }
    return;
  }
  unsigned s = s_[d], a = a_[d];
  for (unsigned i = 1; i <= s && i <= 3; i++) { /* s <= 3: the bound helps the compiler */
    V[i] = m_[d][i - 1] << (32 - i);
  }
  for (unsigned i = s + 1; i <= 32; i++) {
    V[i] = V[i - s] ^ (V[i - s] >> s);
    for (unsigned k = 1; k <= s - 1; k++) {
      V[i] ^= (((a >> (s - 1 - k)) & 1u) * V[i - k]);
    }
  }
}

/* Is the 2-D set of n = 2^m points a (t, m, 2)-net: does every elementary
 * interval 2^-a x 2^-b with a + b = m - t hold exactly 2^t points? */
static int is_net(const uint32_t *x, const uint32_t *y, int m, int t) {
  int n = 1 << m, boxes = 1 << (m - t);
  static int count[1 << 12];
  for (int a = 0; a <= m - t; a++) {
    int b = m - t - a;
    memset(count, 0, sizeof(int) * (size_t)boxes);
    for (int i = 0; i < n; i++) {
      uint32_t cx = a ? x[i] >> (32 - a) : 0, cy = b ? y[i] >> (32 - b) : 0;
      count[(cx << b) | cy]++;
    }
    for (int k = 0; k < boxes; k++) {
      if (count[k] != 1 << t) {
        return 0;
      }
    }
  }
  return 1;
}

static int is_02_net(const uint32_t *x, const uint32_t *y, int m) {
  return is_net(x, y, m, 0);
}

static int is_stratified_1d(const uint32_t *x, int m) {
  int n = 1 << m;
  static int count[1 << 12];
  memset(count, 0, sizeof(int) * (size_t)n);
  for (int i = 0; i < n; i++) {
    count[x[i] >> (32 - m)]++;
  }
  for (int k = 0; k < n; k++) {
    if (count[k] != 1) {
      return 0;
    }
  }
  return 1;
}

enum { M = 10, N = 1 << M };

/* 1. the table is the bit-reversed Joe-Kuo direction numbers */
static void check_directions(void) {
  for (int d = 0; d < RC_QMC_DIMS; d++) {
    uint32_t V[33];
    joe_kuo(d, V);
    int ok = 1;
    for (int k = 0; k < 32; k++) {
      ok &= rc_trace_qmc_sobol[d][k] == rev32(V[k + 1]);
    }
    RC_CHECK(ok, "direction numbers of dimension %d", d);
  }
  RC_CHECK(rc_trace_qmc_reverse(0x12345678u) == rev32(0x12345678u), "bit reversal");
}

/* 2. net properties, m = 10 (1024 points) */
static void check_nets(void) {
  static uint32_t pts[RC_QMC_DIMS][N], spt[RC_QMC_DIMS][N];
  for (uint32_t i = 0; i < N; i++) {
    for (int d = 0; d < RC_QMC_DIMS; d++) {
      pts[d][i] = rc_trace_qmc_sobol_point(i, d);
    }
  }
  RC_CHECK(is_02_net(pts[0], pts[1], M), "dims 0,1 form a (0,10,2)-net");
  /* scrambled, Gray-code walk: the first 2^m points are the same set, so
   * the net property survives the scramble (Owen 1995) */
  rc_trace_qmc_walk w;
  rc_trace_qmc_walk_init(&w, 12345);
  for (uint32_t k = 0; k < N; k++) {
    if (k) {
      rc_trace_qmc_walk_next(&w, k);
    }
    for (int d = 0; d < RC_QMC_DIMS; d++) {
      spt[d][k] = rc_trace_qmc_reverse(rc_trace_qmc_lk(w.y[d], w.seed[d]));
    }
  }
  RC_CHECK(is_02_net(spt[0], spt[1], M), "scrambled dims 0,1 form a (0,10,2)-net");
  for (int d = 0; d < RC_QMC_DIMS; d++) {
    RC_CHECK(is_stratified_1d(pts[d], M), "dim %d stratified", d);
    RC_CHECK(is_stratified_1d(spt[d], M), "scrambled dim %d stratified", d);
  }
  /* every 2-D projection has a small t: at most 2 of 10 digits lost */
  for (int d1 = 0; d1 < RC_QMC_DIMS; d1++) {
    for (int d2 = d1 + 1; d2 < RC_QMC_DIMS; d2++) {
      int t = 0;
      while (t < M && !is_net(pts[d1], pts[d2], M, t)) {
        t++;
      }
      int ts = 0;
      while (ts < M && !is_net(spt[d1], spt[d2], M, ts)) {
        ts++;
      }
      printf("  t-value of dims (%d,%d), 2^%d points: %d (scrambled: %d)\n", d1, d2, M, t, ts);
      RC_CHECK(t <= 2 && ts == t, "t-value of dims (%d,%d) is %d (scrambled %d)", d1, d2, t, ts);
    }
  }
  /* Owen scrambling makes every point uniform: mean over seeds -> 1/2 */
  {
    double s = 0.0;
    int nseed = 20000;
    for (int k = 0; k < nseed; k++) {
      rc_trace_qmc_walk ws;
      rc_trace_qmc_walk_init(&ws, (uint64_t)k * 7919u);
      rc_trace_qmc_walk_next(&ws, 1);
      s += rc_trace_qmc_walk_get(&ws, 2);
    }
    RC_CHECK_CLOSE(s / nseed, 0.5, 0.0, 4.0 * sqrt(1.0 / 12.0 / nseed), "scrambled point mean");
  }
}

/* 3. maps, with 4096 scrambled points */
static void check_maps(void) {
  enum { NP = 4096 };
  double mb0 = 0, mb1 = 0, mb2 = 0, mb00 = 0, mz = 0, mz2 = 0, mx = 0, my = 0, mr2 = 0,
         worst_norm = 0;
  double mc3 = 0, mc10 = 0, mcbig = 0, cbig_min = 1;
  rc_vec3 n = rc_v3_normalize(rc_v3(0.3, -0.4, 0.8)), t1, t2;
  rc_trace_qmc_basis(n, &t1, &t2);
  rc_trace_qmc_walk w;
  rc_trace_qmc_walk_init(&w, 99);
  for (uint32_t k = 0; k < NP; k++) {
    if (k) {
      rc_trace_qmc_walk_next(&w, k);
    }
    double u0 = rc_trace_qmc_walk_get(&w, 0), u1 = rc_trace_qmc_walk_get(&w, 1);
    double u2 = rc_trace_qmc_walk_get(&w, 2), u3 = rc_trace_qmc_walk_get(&w, 3);
    double b0, b1, b2;
    rc_trace_qmc_triangle(u0, u1, &b0, &b1, &b2);
    RC_CHECK(b0 >= 0 && b1 >= 0 && b2 >= -1e-15, "barycentrics %g %g %g", b0, b1, b2);
    mb0 += b0;
    mb1 += b1;
    mb2 += b2;
    mb00 += b0 * b0;
    rc_vec3 d = rc_trace_qmc_cosine_dir(u2, u3, n, t1, t2);
    double z = rc_v3_dot(d, n);
    double dn = fabs(rc_v3_norm(d) - 1.0);
    worst_norm = dn > worst_norm ? dn : worst_norm;
    mz += z;
    mz2 += z * z;
    mx += rc_v3_dot(d, t1);
    my += rc_v3_dot(d, t2);
    double c, s;
    double r = rc_trace_qmc_concentric(u0, u1, &c, &s);
    mr2 += r * r;
    mc3 += rc_v3_dot(rc_trace_qmc_phong_dir(u2, u3, n, 3.0), n);
    mc10 += rc_v3_dot(rc_trace_qmc_phong_dir(u2, u3, n, 10.0), n);
    double cb = rc_v3_dot(rc_trace_qmc_phong_dir(u2, u3, n, 1e6), n);
    mcbig += cb;
    cbig_min = cb < cbig_min ? cb : cbig_min;
  }
  /* uniform on a triangle: E[b_i] = 1/3, E[b_i^2] = 1/6 */
  RC_CHECK_CLOSE(mb0 / NP, 1.0 / 3, 0.0, 2e-4, "triangle E[b0]");
  RC_CHECK_CLOSE(mb1 / NP, 1.0 / 3, 0.0, 2e-4, "triangle E[b1]");
  RC_CHECK_CLOSE(mb2 / NP, 1.0 / 3, 0.0, 2e-4, "triangle E[b2]");
  RC_CHECK_CLOSE(mb00 / NP, 1.0 / 6, 0.0, 2e-4, "triangle E[b0^2]");
  /* cosine-weighted: E[cos] = 2/3, E[cos^2] = 1/2, tangential means 0 */
  RC_CHECK_CLOSE(mz / NP, 2.0 / 3, 0.0, 2e-4, "cosine E[cos theta]");
  RC_CHECK_CLOSE(mz2 / NP, 0.5, 0.0, 2e-4, "cosine E[cos^2 theta]");
  RC_CHECK_CLOSE(mx / NP, 0.0, 0.0, 2e-4, "cosine E[x]");
  RC_CHECK_CLOSE(my / NP, 0.0, 0.0, 2e-4, "cosine E[y]");
  RC_CHECK(worst_norm < 1e-14, "unit directions (worst |d|-1 = %g)", worst_norm);
  RC_CHECK_CLOSE(mr2 / NP, 0.5, 0.0, 2e-4, "concentric E[r^2]");
  /* Phong lobe pdf (n+1)/(2 pi) cos^n: E[cos psi] = (n+1)/(n+2) */
  RC_CHECK_CLOSE(mc3 / NP, 4.0 / 5, 0.0, 3e-4, "Phong n=3 E[cos psi]");
  RC_CHECK_CLOSE(mc10 / NP, 11.0 / 12, 0.0, 3e-4, "Phong n=10 E[cos psi]");
  RC_CHECK_CLOSE(mcbig / NP, (1e6 + 1) / (1e6 + 2), 0.0, 1e-8, "Phong n=1e6 E[cos psi]");
  RC_CHECK(cbig_min > 0.9999, "Phong n=1e6 stays near the axis (min cos %.9f)", cbig_min);
}

/* 4. sine/cosine polynomials and the basis */
static void check_polynomials(void) {
  double worst = 0;
  for (int k = -1000; k <= 1000; k++) {
    double t = (RC_PI / 4) * k / 1000.0, s, c;
    rc_trace_qmc_sincos_octant(t, &s, &c);
    double e = fmax(fabs(s - sin(t)), fabs(c - cos(t)));
    worst = e > worst ? e : worst;
  }
  RC_CHECK(worst < 4e-16, "octant sin/cos error %g", worst);
  rc_vec3 ns[4] = {rc_v3(0, 0, 1), rc_v3(0, 0, -1), rc_v3_normalize(rc_v3(1, 2, -3)),
                   rc_v3_normalize(rc_v3(-1e-9, 1e-9, -1))};
  for (int k = 0; k < 4; k++) {
    rc_vec3 a, b;
    rc_trace_qmc_basis(ns[k], &a, &b);
    double e = fabs(rc_v3_dot(a, b)) + fabs(rc_v3_dot(a, ns[k])) + fabs(rc_v3_dot(b, ns[k])) +
               fabs(rc_v3_norm(a) - 1) + fabs(rc_v3_norm(b) - 1);
    RC_CHECK(e < 1e-14, "orthonormal basis %d (error %g)", k, e);
  }
  /* the shuffled 2-D points of one seed over 2^m indices are stratified */
  {
    static uint32_t xs[N];
    for (uint32_t i = 0; i < N; i++) {
      double u0, u1;
      rc_trace_qmc_shuffled2(i, 777, &u0, &u1);
      xs[i] = (uint32_t)(u0 * 4294967296.0);
    }
    RC_CHECK(is_stratified_1d(xs, M), "shuffled points stratified");
  }
}

int main(void) {
  check_directions();
  check_nets();
  check_maps();
  check_polynomials();
  return rc_test_summary("trace_qmc");
}
