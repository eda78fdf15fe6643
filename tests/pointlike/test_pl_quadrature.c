/*
 * test_pl_quadrature.c -- the adaptive facet quadrature of the pointlike
 * fields (src/pointlike/rc_plquad.h) against closed forms and quadratures
 * written here:
 *   - an isotropic source above the centre of a square: the fraction of its
 *     power is the square's solid angle / 4 pi, Omega = 4 atan(a b / (h
 *     sqrt(a^2 + b^2 + h^2))) for half-sides a, b; the absorbed momentum by
 *     a tensor Gauss-Legendre rule of (W / 4 pi) h^2 / d^4 written here;
 *   - the same square shadowed by a smaller square halfway up (rotated by
 *     30 degrees, so that the shadow edges cut the facets obliquely): lit
 *     fraction = (Omega(square) - Omega(blocker)) / 4 pi, the blocker gets
 *     Omega(blocker) / 4 pi;
 *   - the line source beyond its ends (zero) and at its middle (W/(2 pi l rho));
 *   - the Phong lobe moments against a brute-force midpoint rule on the
 *     sphere, both normalisations, and their unclipped closed forms;
 *   - bit-identical results and statistics with 1 and 3 worker threads.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/rc_vec.h"
#include "mesh/rc_mesh.h"
#include "pointlike/rc_plquad.h"
#include "scene/rc_scene.h"
#include "rc_test.h"
#include "trace/rc_embree.h"

static double omega_rect(double a, double b, double h) {
  return 4.0 * atan(a * b / (h * sqrt(a * a + b * b + h * h)));
}

/* Append a square of half-side a centred at (0, 0, z), rotated by rot_deg
 * about z, front +z, as two facets; part index `part`. */
static void add_square(rc_mesh *m, double a, double z, double rot_deg, uint32_t part) {
  rc_error err;
  RC_CHECK_OK(rc_mesh_begin_part(m, &err));
  rc_mesh_set_attributes(m, part, 0, 0, RC_SIDE_BOTH);
  double c = cos(rot_deg * RC_PI / 180), s = sin(rot_deg * RC_PI / 180);
  double pts[4][2] = {{-a, -a}, {a, -a}, {a, a}, {-a, a}};
  uint32_t idx[4];
  for (int k = 0; k < 4; k++) {
    RC_CHECK_OK(rc_mesh_add_vertex(
        m, rc_v3(c * pts[k][0] - s * pts[k][1], s * pts[k][0] + c * pts[k][1], z), &idx[k], &err));
  }
  RC_CHECK_OK(rc_mesh_add_facet(m, idx[0], idx[1], idx[2], &err));
  RC_CHECK_OK(rc_mesh_add_facet(m, idx[0], idx[2], idx[3], &err));
}

static double sum_part(const rc_mesh *m, const double *E, uint32_t part, int side) {
  double s = 0.0;
  for (size_t f = 0; f < m->nfacet; f++) {
    if (m->part[f] == part) {
      s += E[2 * f + (size_t)side];
    }
  }
  return s;
}

static void test_isotropic_square(void) {
  rc_error err;
  rc_mesh *m = NULL;
  rc_trace_embree *bvh = NULL;
  rc_pl_context *ctx = NULL;
  RC_CHECK_OK(rc_mesh_create(&m, 0, &err));
  double a = 0.7, h = 0.4, W = 50.0;
  add_square(m, a, 0.0, 0.0, 0);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  RC_CHECK(rc_trace_embree_create(&bvh, m, 1, &err) == RC_OK, "embree: %s", err.message);
  rc_pl_quad_options o;
  rc_pl_quad_options_default(&o);
  o.threads = 1;
  o.tolerance = 1e-9;
  o.max_cells = 20000;
  RC_CHECK(rc_pl_context_create(&ctx, m, bvh, &o, &err) == RC_OK, "context: %s", err.message);
  rc_pl_emitter e;
  memset(&e, 0, sizeof e);
  e.kind = RC_PL_EM_ISOTROPIC;
  e.power = W;
  e.pos = rc_v3(0, 0, h);
  e.skip_part = e.skip_facet = RC_PL_NONE;
  double E[4], M[12];
  rc_pl_stats st;
  memset(&st, 0, sizeof st);
  RC_CHECK(rc_pl_illuminate(ctx, &e, E, M, &st, &err) == RC_OK, "illuminate: %s", err.message);
  double want = W * omega_rect(a, a, h) / (4 * RC_PI);
  RC_CHECK_CLOSE(E[0] + E[2], want, 1e-8, 0.0, "isotropic: power on the square's front");
  RC_CHECK_CLOSE(E[1] + E[3], 0.0, 0.0, 1e-15, "isotropic: nothing on the back");
  /* z-momentum: -(W/4pi) int h^2/d^4 dA by a 48 x 48 Gauss-Legendre rule */
  double x[48], w[48], pz = 0.0;
  rc_test_gauss_legendre(48, x, w);
  for (int i = 0; i < 48; i++) {
    for (int j = 0; j < 48; j++) {
      double u = a * x[i], v = a * x[j], d2 = u * u + v * v + h * h;
      pz += a * a * w[i] * w[j] * h * h / (d2 * d2);
    }
  }
  pz *= W / (4 * RC_PI);
  RC_CHECK_CLOSE(M[2] + M[8], -pz, 1e-8, 0.0, "isotropic: z-momentum on the square");
  RC_CHECK_CLOSE(M[0] + M[6], 0.0, 0.0, 1e-12 * pz, "isotropic: x-momentum cancels");
  RC_CHECK(st.capped == 0, "no pair capped (%llu)", (unsigned long long)st.capped);
  rc_pl_context_destroy(&ctx);
  rc_trace_embree_destroy(&bvh);
  rc_mesh_destroy(&m);
}

static void run_shadow(int threads, double *E, double *M, rc_pl_stats *st, rc_mesh **mout) {
  rc_error err;
  rc_mesh *m = NULL;
  rc_trace_embree *bvh = NULL;
  rc_pl_context *ctx = NULL;
  RC_CHECK_OK(rc_mesh_create(&m, 0, &err));
  double a = 0.7, b = 0.2, h = 0.8;
  add_square(m, a, 0.0, 0.0, 0);
  add_square(m, b, h / 2, 30.0, 1);
  RC_CHECK_OK(rc_mesh_end_parts(m, &err));
  RC_CHECK_OK(rc_trace_embree_create(&bvh, m, 1, &err));
  rc_pl_quad_options o;
  rc_pl_quad_options_default(&o);
  o.threads = threads;
  o.tolerance = 1e-6;
  o.max_cells = 20000;
  RC_CHECK_OK(rc_pl_context_create(&ctx, m, bvh, &o, &err));
  rc_pl_emitter e;
  memset(&e, 0, sizeof e);
  e.kind = RC_PL_EM_ISOTROPIC;
  e.power = 1.0;
  e.pos = rc_v3(0, 0, h);
  e.skip_part = e.skip_facet = RC_PL_NONE;
  memset(st, 0, sizeof *st);
  RC_CHECK(rc_pl_illuminate(ctx, &e, E, M, st, &err) == RC_OK, "illuminate: %s", err.message);
  rc_pl_context_destroy(&ctx);
  rc_trace_embree_destroy(&bvh);
  *mout = m;
}

static void test_shadow(void) {
  double E[8], M[24], E3[8], M3[24];
  rc_pl_stats st, st3;
  rc_mesh *m = NULL, *m3 = NULL;
  run_shadow(1, E, M, &st, &m);
  double a = 0.7, b = 0.2, h = 0.8;
  double ob = omega_rect(b, b, h / 2); /* the blocker, = its shadow's solid angle */
  double lit = (omega_rect(a, a, h) - ob) / (4 * RC_PI);
  /* 2e-5: shadow edges converge slowly; single-precision geometry (Embree)
   * alone moves them by ~3e-7 here */
  RC_CHECK_CLOSE(sum_part(m, E, 0, 0), lit, 2e-5, 0.0, "shadowed square: lit fraction");
  RC_CHECK_CLOSE(sum_part(m, E, 1, 0), ob / (4 * RC_PI), 1e-8, 0.0, "blocker: its solid angle");
  RC_CHECK(st.rays > 0, "shadow rays were cast");
  /* the same with three workers: bit-identical */
  run_shadow(3, E3, M3, &st3, &m3);
  RC_CHECK(memcmp(E, E3, sizeof E) == 0 && memcmp(M, M3, sizeof M) == 0,
           "results differ between 1 and 3 threads");
  /* and so are the statistics: the emitter's error sum is added in facet order */
  RC_CHECK(st.max_emitter_err == st3.max_emitter_err && st.max_rel_err == st3.max_rel_err &&
               st.cells == st3.cells && st.rays == st3.rays,
           "statistics differ between 1 and 3 threads: %.17g %.17g", st.max_emitter_err,
           st3.max_emitter_err);
  /* without the blocker's shadow the square would get the full solid angle */
  RC_CHECK(sum_part(m, E, 0, 0) < omega_rect(a, a, h) / (4 * RC_PI) - 0.5 * ob / (4 * RC_PI),
           "the shadow removes power (%g)", sum_part(m, E, 0, 0));
  rc_mesh_destroy(&m);
  rc_mesh_destroy(&m3);
}

static void test_line_field(void) {
  rc_pl_emitter e;
  memset(&e, 0, sizeof e);
  e.kind = RC_PL_EM_LINE;
  e.power = 7.0;
  e.pos = rc_v3(1, 2, 3);
  e.axis = rc_v3(0, 0, 1);
  e.length = 2.0;
  rc_vec3 S = rc_pl_field(&e, rc_v3(1.5, 2, 4));
  RC_CHECK_CLOSE(S.x, 7.0 / (2 * RC_PI * 2.0 * 0.5), 1e-14, 0.0, "line: W/(2 pi l rho)");
  RC_CHECK_CLOSE(S.y, 0.0, 0.0, 1e-15, "line: radial");
  RC_CHECK_CLOSE(S.z, 0.0, 0.0, 1e-15, "line: no axial component");
  rc_vec3 B = rc_pl_field(&e, rc_v3(1.5, 2, 5.01));
  rc_vec3 A = rc_pl_field(&e, rc_v3(1.5, 2, 2.99));
  RC_CHECK(B.x == 0.0 && A.x == 0.0, "line: zero beyond the ends (%g %g)", B.x, A.x);
}

/* Brute-force lobe moments: midpoint rule in (psi, phi) about r, n in the
 * x-z plane: r = z, n = (s, 0, c). */
static void brute_lobe(double alpha, double c, int energy, double *fr, double *mr, double *me1) {
  double s = sqrt(1 - c * c);
  int np = 2000, nf = 1000;
  *fr = *mr = *me1 = 0.0;
  for (int i = 0; i < np; i++) {
    double psi = (i + 0.5) * (RC_PI / 2) / np;
    for (int j = 0; j < nf; j++) {
      double phi = (j + 0.5) * 2 * RC_PI / nf;
      double w[3] = {sin(psi) * cos(phi), sin(psi) * sin(phi), cos(psi)};
      double cn = s * w[0] + c * w[2];
      if (cn <= 0) {
        continue;
      }
      double L = energy ? (alpha + 2) / (2 * RC_PI) * pow(cos(psi), alpha) * cn
                        : (alpha + 1) / (2 * RC_PI) * pow(cos(psi), alpha);
      double dw = sin(psi) * (RC_PI / 2 / np) * (2 * RC_PI / nf);
      *fr += L * dw;
      *mr += L * w[2] * dw;
      *me1 += L * w[0] * dw; /* e1 = (n - c r)/s = x */
    }
  }
}

static void test_lobe(void) {
  double fr, mr, me1, bf, bm, be;
  for (int energy = 0; energy < 2; energy++) {
    rc_pl_norm nm = energy ? RC_PL_NORM_ENERGY : RC_PL_NORM_PAPER;
    double cs[3] = {0.3, 0.7, 1.0};
    for (int k = 0; k < 3; k++) {
      rc_pl_lobe_moments(3.0, cs[k], nm, 1e-12, &fr, &mr, &me1);
      brute_lobe(3.0, cs[k], energy, &bf, &bm, &be);
      RC_CHECK_CLOSE(fr, bf, 2e-5, 0.0, energy ? "energy lobe: fraction" : "paper lobe: fraction");
      RC_CHECK_CLOSE(mr, bm, 2e-5, 0.0, energy ? "energy lobe: mr" : "paper lobe: mr");
      RC_CHECK_CLOSE(me1, be, 2e-5, 1e-6, energy ? "energy lobe: me1" : "paper lobe: me1");
    }
  }
  double a = 40.0;
  rc_pl_lobe_moments(a, 1.0, RC_PL_NORM_PAPER, 1e-12, &fr, &mr, &me1);
  RC_CHECK_CLOSE(fr, 1.0, 1e-14, 0.0, "paper lobe, normal: conserves the reflected power");
  RC_CHECK_CLOSE(mr, (a + 1) / (a + 2), 1e-14, 0.0, "paper lobe, normal: (a+1)/(a+2)");
  rc_pl_lobe_moments(a, 1.0, RC_PL_NORM_ENERGY, 1e-12, &fr, &mr, &me1);
  RC_CHECK_CLOSE(fr, 1.0, 1e-14, 0.0, "energy lobe, normal: albedo 1");
  RC_CHECK_CLOSE(mr, (a + 2) / (a + 3), 1e-14, 0.0, "energy lobe, normal: (a+2)/(a+3)");
  /* a narrow lobe far from grazing is not clipped: energy albedo = c */
  rc_pl_lobe_moments(1e4, 0.6, RC_PL_NORM_ENERGY, 1e-12, &fr, &mr, &me1);
  RC_CHECK_CLOSE(fr, 0.6, 1e-12, 0.0, "energy lobe, narrow: albedo = cos theta");
}

int main(void) {
  test_isotropic_square();
  test_shadow();
  test_line_field();
  test_lobe();
  return rc_test_summary("pointlike_quadrature");
}
