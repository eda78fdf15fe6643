/*
 * test_trace_obstructed.c -- view factors with blockers:
 *   1. a differential element on the axis of a disk behind a smaller,
 *      coaxial blocking disk: F = R2^2/(R2^2 + h2^2) - R1^2/(R1^2 + h1^2)
 *      exactly when the blocker's cone (R1/h1) is inside the target's (R2/h2);
 *   2. two directly opposed unit squares with a parallel blocking strip
 *      half-way, against a quadrature written here: for each emitter point p
 *      the visible part of the receiver is the receiver minus the blocker's
 *      shadow (a rectangle, since the blocker is parallel: q is hidden iff
 *      (p + q)/2 lies in the blocker), and the point-to-parallel-rectangle
 *      factor is exact (corner formula, Howell B-3, by superposition);
 *      the outer integral over p is composite Gauss-Legendre, split at the
 *      kinks of the integrand.
 */
#include <math.h>
#include <stdio.h>

#include "rc_test.h"
#include "ref_blocked.h"
#include "trace_geom.h"

int main(void) {
  gauss_legendre();
  {
    double s = 0;
    for (int i = 0; i < NGL; i++) {
      s += gl_w[i] * gl_x[i] * gl_x[i];
    }
    RC_CHECK_CLOSE(s, 2.0 / 3.0, 1e-14, 0.0, "Gauss-Legendre integrates x^2");
    /* unobstructed squares: the quadrature of the point factor reproduces
     * the C-11 closed form 0.199825 */
    double t = 0;
    for (int i = 0; i < NGL; i++) {
      for (int j = 0; j < NGL; j++) {
        double px = 0.5 + 0.5 * gl_x[i], py = 0.5 + 0.5 * gl_x[j];
        t += 0.25 * gl_w[i] * gl_w[j] * f_point_rect(-px, 1 - px, -py, 1 - py, 1.0);
      }
    }
    RC_CHECK_CLOSE(t, 0.1998248957, 1e-8, 0.0, "quadrature reproduces C-11");
  }
  rc_trace_options o;
  rc_trace_options_default(&o);
  o.threads = 2;
  printf("obstructed view factors:\n");
  {
    /* 1. element on the axis, blocker R1 = 0.3 at h1 = 0.5, target R2 = 1
     * at h2 = 1.2 (0.6 < 0.833: the blocker's cone is inside) */
    double R1 = 0.3, h1 = 0.5, R2 = 1.0, h2 = 1.2, s = 1e-3;
    rc_trace_options o16 = o;
    o16.rays = 16000;
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, RC_SIDE_FRONT);
    uint32_t v0 = tg_vert(m, rc_v3(-s, -s, 0)), v1 = tg_vert(m, rc_v3(s, -s, 0)),
             v2 = tg_vert(m, rc_v3(0, 2 * s, 0));
    tg_tri(m, v0, v1, v2);
    tg_part(m, 0, 0, 0); /* blocker: opaque, not radiating */
    tg_disk(m, rc_v3(0, 0, h1), rc_v3(1, 0, 0), rc_v3(0, 1, 0), R1, 256, 1);
    tg_part(m, 0, 0, 0); /* target */
    tg_disk(m, rc_v3(0, 0, h2), rc_v3(0, 1, 0), rc_v3(1, 0, 0), R2, 512, 1);
    tg_end(m);
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o16);
    rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
    double want = R2 * R2 / (R2 * R2 + h2 * h2) - R1 * R1 / (R1 * R1 + h1 * h1);
    tg_report("element behind a coaxial blocker (16000 rays)", p->F[2], want, p->F_err[2]);
    RC_CHECK_CLOSE(p->F[2], want, 5e-3, 0.0, "element to disk behind a blocker");
    tg_report("  ... to the blocker", p->F[1], R1 * R1 / (R1 * R1 + h1 * h1), p->F_err[1]);
    RC_CHECK_CLOSE(p->F[1], R1 * R1 / (R1 * R1 + h1 * h1), 5e-3, 0.0, "element to the blocker");
    rc_trace_parts_destroy(&p);
    rc_trace_destroy(&r);
    rc_mesh_destroy(&m);
  }
  {
    /* 2. blocked squares against the quadrature */
    double want = quad_blocked();
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, RC_SIDE_FRONT);
    tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 16, 16);
    tg_part(m, 0, 0, 0);
    tg_quad(m, rc_v3(bx0, by0, 0.5), rc_v3(bx1 - bx0, 0, 0), rc_v3(0, by1 - by0, 0), 2, 2);
    tg_part(m, 0, 0, 0);
    tg_quad(m, rc_v3(0, 0, 1), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 16, 16);
    tg_end(m);
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o);
    rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
    tg_report("squares with a blocking strip (quadrature)", p->F[2], want, p->F_err[2]);
    RC_CHECK_CLOSE(p->F[2], want, 5e-3, 0.0, "blocked squares");
    RC_CHECK(want < 0.19982 && want > 0.05, "blocked factor %g below the unblocked 0.19982", want);
    rc_trace_parts_destroy(&p);
    rc_trace_destroy(&r);
    rc_mesh_destroy(&m);
  }
  return rc_test_summary("trace_obstructed");
}
