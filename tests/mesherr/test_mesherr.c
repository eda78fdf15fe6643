/*
 * test_mesherr.c -- the Richardson estimate (rc_mesherr_richardson,
 * docs/theory.md Eqs. R2-R5) on synthetic level values f_k = f* + C (r^(k-1)
 * h)^p, whose error C h^p and order p are known here, and the scaling of
 * the scene's resolution counts (rc_mesherr_scale_scene) against counts
 * worked out by hand.
 */
#include <math.h>
#include <string.h>

#include "rc_test.h"
#include "mesherr/rc_mesherr.h"

static void levels(double fstar, double C, double p, double h, double r, double *f) {
  for (int k = 0; k < 3; k++) {
    f[k] = fstar + C * pow(pow(r, k) * h, p);
  }
}

static void synthetic(void) {
  const double sig0[3] = {0.0, 0.0, 0.0};
  double f[3];
  rc_mesherr_estimate e;
  /* two levels, order 2: exact for a pure h^2 error */
  levels(5.0, 3.0, 2.0, 0.1, 2.0, f);
  rc_mesherr_richardson(f, sig0, 2, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_FORMAL, "kind %d", (int)e.kind);
  RC_CHECK_CLOSE(e.error, 3.0 * 0.01, 1e-12, 0, "two-level error");
  RC_CHECK_CLOSE(e.extrapolated, 5.0, 0, 1e-13, "two-level extrapolation");
  /* three levels observe p = 1.5, also with finer levels (r = 1/2) */
  for (int s = 0; s < 2; s++) {
    double r = s ? 0.5 : 2.0;
    levels(-2.0, 0.7, 1.5, 0.2, r, f);
    rc_mesherr_richardson(f, sig0, 3, r, &e);
    RC_CHECK(e.kind == RC_MESHERR_OBSERVED, "kind %d", (int)e.kind);
    RC_CHECK_CLOSE(e.order, 1.5, 1e-10, 0, "observed order");
    RC_CHECK_CLOSE(e.error, 0.7 * pow(0.2, 1.5), 1e-10, 0, "three-level error");
    RC_CHECK_CLOSE(e.extrapolated, -2.0, 0, 1e-12, "three-level extrapolation");
  }
  /* an order of 6 is outside [0.5, 4]: the formal order */
  levels(1.0, 1.0, 6.0, 0.5, 2.0, f);
  rc_mesherr_richardson(f, sig0, 3, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_FALLBACK && e.order == 2.0, "kind %d order %g", (int)e.kind,
           e.order);
  RC_CHECK_CLOSE(e.error, (f[1] - f[0]) / 3.0, 1e-12, 0, "fallback error (R2, p = 2)");
  /* differences of opposite sign: no order */
  double osc[3] = {1.0, 1.1, 1.05};
  rc_mesherr_richardson(osc, sig0, 3, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_FALLBACK, "oscillating: kind %d", (int)e.kind);
  /* a difference below 2 sigma_12: the bound (Eq. R4), no error */
  double g[2] = {1.0, 1.0 + 0.5e-3}, sg[2] = {0.3e-3, 0.4e-3};
  rc_mesherr_richardson(g, sg, 2, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_UNRESOLVED && isnan(e.error) && isnan(e.extrapolated),
           "unresolved: kind %d", (int)e.kind);
  RC_CHECK_CLOSE(e.bound, (0.5e-3 + 2.0 * 0.5e-3) / 3.0, 1e-12, 0, "bound (Eq. R4)");
  /* the same difference with unknown sigma (NAN) is resolved */
  double sn[2] = {NAN, NAN};
  rc_mesherr_richardson(g, sn, 2, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_FORMAL, "unknown sigma: kind %d", (int)e.kind);
  /* a value that is not finite: nothing */
  double nf[2] = {NAN, 1.0};
  rc_mesherr_richardson(nf, sig0, 2, 2.0, &e);
  RC_CHECK(e.kind == RC_MESHERR_NONE && isnan(e.bound), "NAN value: kind %d", (int)e.kind);
}

static void scaling(void) {
  rc_scene_primitive pr[3];
  memset(pr, 0, sizeof pr);
  rc_scene_part part;
  memset(&part, 0, sizeof part);
  part.prims = pr;
  part.nprims = 3;
  rc_scene scene;
  memset(&scene, 0, sizeof scene);
  scene.parts = &part;
  scene.nparts = 1;
  /* a rectangle 1 x 0.5 with explicit 8 x 3 divisions */
  pr[0].kind = RC_PRIM_RECTANGLE;
  pr[0].size[0] = 1.0;
  pr[0].size[1] = 0.5;
  pr[0].divisions[0] = 8;
  pr[0].divisions[1] = 3;
  pr[0].max_edge = 0.1;
  /* a cylinder of radius 0.5, length 1 from max_edge 0.1: 32 segments
   * (ceil(pi / 0.1)), 10 divisions; at 0.4 m 8 segments, held at 12 */
  pr[1].kind = RC_PRIM_CYLINDER;
  pr[1].radius = 0.5;
  pr[1].length = 1.0;
  pr[1].max_edge = 0.1;
  /* a sphere with explicit 16 segments and 8 polar divisions */
  pr[2].kind = RC_PRIM_SPHERE;
  pr[2].radius = 1.0;
  pr[2].segments = 16;
  pr[2].divisions[0] = 8;
  pr[2].max_edge = 0.1;
  size_t held = rc_mesherr_scale_scene(&scene, 2.0);
  RC_CHECK(held == 0, "scale 2: %zu held", held);
  RC_CHECK(pr[0].divisions[0] == 4 && pr[0].divisions[1] == 2, "rectangle %d x %d (want 4 x 2)",
           pr[0].divisions[0], pr[0].divisions[1]);
  RC_CHECK_CLOSE(pr[1].max_edge, 0.2, 1e-15, 0, "max_edge x 2");
  RC_CHECK(pr[2].segments == 8 && pr[2].divisions[0] == 4, "sphere %d, %d (want 8, 4)",
           pr[2].segments, pr[2].divisions[0]);
  held = rc_mesherr_scale_scene(&scene,
                                2.0); /* 0.4 m: sphere 8 -> 4 segments, rectangle 4 x 2 -> 2 x 1 */
  RC_CHECK(pr[2].segments == 4 && pr[2].divisions[0] == 2, "sphere %d, %d (want 4, 2)",
           pr[2].segments, pr[2].divisions[0]);
  RC_CHECK(held == 1, "scale 4: %zu held (want 1: the cylinder at 12 segments)", held);
  held = rc_mesherr_scale_scene(&scene, 0.25); /* 0.1 m: counts x 4 (the rectangle's 2 -> 8) */
  RC_CHECK(held == 0 && pr[2].segments == 16 && pr[0].divisions[0] == 8,
           "refined: held %zu, sphere %d, rectangle %d", held, pr[2].segments, pr[0].divisions[0]);
}

int main(void) {
  synthetic();
  scaling();
  return rc_test_summary("mesherr");
}
