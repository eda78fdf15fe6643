/*
 * test_trace_momentum.c -- escape fractions and momentum:
 *   1. an unobstructed plate: E = 1 exactly and e = (2/3) n (Eq. 9 of
 *      docs/theory.md: int cos(theta) omega dw / pi = (2/3) n);
 *   2. a closed box: seen from inside (sides = back) nothing escapes,
 *      E_i = 0 and e_i = 0 exactly; from outside (sides = front) everything
 *      escapes and the area-weighted escape momentum of the closed surface
 *      vanishes (sum_i A_i n_i = 0);
 *   3. a square emitting towards a larger, offset black plate: the escape
 *      vector against a Gauss-Legendre quadrature written here,
 *        e = (2/3) n - (1/(pi A)) int_A int_plate h^2 (q - p) / |q - p|^5 dq dp,
 *      (the plate subtends cos(theta) dw = h^2/r^4 dq, times omega = (q-p)/r)
 *      and the factor F = (1/(pi A)) int int h^2 / r^4;
 *   4. the momentum and moment books close ray by ray:
 *      r_i = sum_q p_iq + e_i and rtorque_i = sum_q m_iq + etorque_i.
 */
#include <math.h>
#include <stdio.h>

#include "rc_test.h"
#include "trace_geom.h"

enum { NGL = 16 };
static double gl_x[NGL], gl_w[NGL];
static void gauss_legendre(void) {
  rc_test_gauss_legendre(NGL, gl_x, gl_w);
}

/* Largest |r_i - sum_q p_iq - e_i| and the moment analogue over active
 * faces of a channel, relative to |r_i| (resp. the largest moment term). */
static void books(const rc_trace_result *r, const rc_trace_channel *c, double *dmom, double *dtor) {
  *dmom = 0;
  *dtor = 0;
  for (size_t i = 0; i < r->nface; i++) {
    if (!r->active[i]) {
      continue;
    }
    double s[3], t[3], scale_m = 0, scale_t = 0;
    for (int d = 0; d < 3; d++) {
      s[d] = c->emom[3 * i + d];
      t[d] = c->etorque[3 * i + d];
      scale_m = fmax(scale_m, fabs(c->rmom[3 * i + d]));
      scale_t = fmax(scale_t, fabs(c->rtorque[3 * i + d]));
    }
    for (size_t k = c->prow[i]; k < c->prow[i + 1]; k++) {
      for (int d = 0; d < 3; d++) {
        s[d] += c->pmom[3 * k + d];
        t[d] += c->ptorque[3 * k + d];
        scale_t = fmax(scale_t, fabs(c->ptorque[3 * k + d]));
      }
    }
    for (int d = 0; d < 3; d++) {
      *dmom = fmax(*dmom, fabs(s[d] - c->rmom[3 * i + d]) / scale_m);
      *dtor = fmax(*dtor, fabs(t[d] - c->rtorque[3 * i + d]) / (scale_t > 0 ? scale_t : 1));
    }
  }
}

/* 1. plate, both faces active, tilted normal */
static void check_plate(const rc_trace_options *o) {
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_BOTH);
  rc_vec3 eu = rc_v3(1, 0, 0.5), ev = rc_v3(0, 1, 0.2);
  tg_quad(m, rc_v3(0.3, -0.2, 0.1), eu, ev, 8, 8);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
  int all_escape = 1;
  for (size_t i = 0; i < r->nface; i++) {
    all_escape &= c->escape[i] == 1.0 && c->row[i + 1] == c->row[i];
  }
  RC_CHECK(all_escape, "lone plate: every ray escapes (E = 1 exactly)");
  rc_vec3 n = rc_v3_normalize(rc_v3_cross(eu, ev));
  /* per part (both faces of part 0 together give 0); per face side */
  double ef[3] = {0, 0, 0}, eb[3] = {0, 0, 0}, vf[3] = {0, 0, 0}, A = 0;
  for (size_t f = 0; f < m->nfacet; f++) {
    double a = m->area[f];
    A += a;
    for (int d = 0; d < 3; d++) {
      ef[d] += a * c->emom[3 * (2 * f) + d];
      eb[d] += a * c->emom[3 * (2 * f + 1) + d];
      vf[d] += a * a * c->emom_var[3 * (2 * f) + d];
    }
  }
  double nn[3] = {n.x, n.y, n.z};
  for (int d = 0; d < 3; d++) {
    char what[64];
    snprintf(what, sizeof what, "plate e_front[%d] = (2/3) n", d);
    tg_report(what, ef[d] / A, 2.0 / 3.0 * nn[d], sqrt(vf[d]) / A);
    RC_CHECK_CLOSE(ef[d] / A, 2.0 / 3.0 * nn[d], 2e-3, 2e-4, what);
    snprintf(what, sizeof what, "plate e_back[%d] = -(2/3) n", d);
    RC_CHECK_CLOSE(eb[d] / A, -2.0 / 3.0 * nn[d], 2e-3, 2e-4, what);
  }
  double dm, dt;
  books(r, c, &dm, &dt);
  RC_CHECK(dm < 1e-12 && dt < 1e-12, "plate books: momentum %g, moment %g", dm, dt);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

/* 2. closed box [0,1]^3 (vertices exact in binary), 4 x 4 cells a face */
static void check_box(const rc_trace_options *o) {
  for (int inside = 1; inside >= 0; inside--) {
    rc_mesh *m = tg_mesh();
    tg_part(m, 0, 0, inside ? RC_SIDE_BACK : RC_SIDE_FRONT);
    tg_box(m, rc_v3(0, 0, 0), rc_v3(1, 1, 1), 4);
    tg_end(m);
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
    const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
    int exact = 1;
    double esum[3] = {0, 0, 0}, worst_close = 0;
    for (size_t i = 0; i < r->nface; i++) {
      if (!r->active[i]) {
        continue;
      }
      double s = 0;
      for (size_t k = c->row[i]; k < c->row[i + 1]; k++) {
        s += c->val[k];
      }
      worst_close = fmax(worst_close, fabs(s + c->escape[i] - 1.0));
      if (inside) {
        exact &= c->escape[i] == 0.0 && c->emom[3 * i] == 0.0 && c->emom[3 * i + 1] == 0.0 &&
                 c->emom[3 * i + 2] == 0.0;
      } else {
        exact &= c->escape[i] == 1.0;
      }
      for (int d = 0; d < 3; d++) {
        esum[d] += m->area[i >> 1] * c->emom[3 * i + d];
      }
    }
    if (inside) {
      RC_CHECK(exact, "box interior: E_i = 0 and e_i = 0 exactly on every face");
    } else {
      RC_CHECK(exact, "box exterior: E_i = 1 exactly on every face");
      double mag = sqrt(esum[0] * esum[0] + esum[1] * esum[1] + esum[2] * esum[2]) / 6.0;
      printf("  box exterior: |sum A e| / A = %.2e (0 for a closed surface)\n", mag);
      RC_CHECK(mag < 2e-4, "closed convex body: net escape momentum %g", mag);
    }
    RC_CHECK(worst_close < 1e-13, "box closure sum_j F_ij + E_i = 1 (worst %g)", worst_close);
    double dm, dt;
    books(r, c, &dm, &dt);
    RC_CHECK(dm < 1e-12 && dt < 1e-12, "box books: momentum %g, moment %g", dm, dt);
    rc_trace_destroy(&r);
    rc_mesh_destroy(&m);
  }
}

/* 3. emitter [0,1]^2 at z = 0, black plate [-0.5,1.5] x [0,1.2] at
 * z = h = 0.7 facing down */
static void check_plate_above(const rc_trace_options *o) {
  double h = 0.7, qx0 = -0.5, qx1 = 1.5, qy0 = 0.0, qy1 = 1.2;
  double I[3] = {0, 0, 0}, Fq = 0;
  for (int a = 0; a < NGL; a++) {
    for (int b = 0; b < NGL; b++) {
      double px = 0.5 + 0.5 * gl_x[a], py = 0.5 + 0.5 * gl_x[b];
      double wp = 0.25 * gl_w[a] * gl_w[b];
      /* the plate in 4 x 4 panels of NGL^2 points (smooth: r >= h) */
      for (int pa = 0; pa < 4; pa++) {
        for (int pb = 0; pb < 4; pb++) {
          double u0 = qx0 + (qx1 - qx0) * pa / 4, u1 = qx0 + (qx1 - qx0) * (pa + 1) / 4;
          double v0 = qy0 + (qy1 - qy0) * pb / 4, v1 = qy0 + (qy1 - qy0) * (pb + 1) / 4;
          for (int c2 = 0; c2 < NGL; c2++) {
            for (int d2 = 0; d2 < NGL; d2++) {
              double qx = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * gl_x[c2];
              double qy = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * gl_x[d2];
              double wq = 0.25 * (u1 - u0) * (v1 - v0) * gl_w[c2] * gl_w[d2];
              double dx = qx - px, dy = qy - py, r2 = dx * dx + dy * dy + h * h;
              double k = wp * wq * h * h / (RC_PI * r2 * r2);
              double r1 = sqrt(r2);
              Fq += k;
              I[0] += k * dx / r1;
              I[1] += k * dy / r1;
              I[2] += k * h / r1;
            }
          }
        }
      }
    }
  }
  double ew[3] = {-I[0], -I[1], 2.0 / 3.0 - I[2]};
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 16, 16);
  tg_part(m, 0, 0, 0);
  tg_quad(m, rc_v3(qx0, qy0, h), rc_v3(0, qy1 - qy0, 0), rc_v3(qx1 - qx0, 0, 0), 8, 8);
  tg_end(m);
  rc_trace_result *r = tg_trace(m, NULL, NULL, 0, o);
  rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
  /* the plate's front normal is eu x ev = (0,dy,0) x (dx,0,0) ~ -z: its
   * front faces the emitter, so every hit is on a front (even) face;
   * built the other way round every hit is on a back face, with the same
   * factor (both faces are opaque) */
  {
    const rc_trace_channel *c = rc_trace_channel_get(r, RC_TRACE_DIRECT);
    int front = 1;
    for (size_t i = 0; i < r->nface; i++) {
      for (size_t k = c->row[i]; k < c->row[i + 1]; k++) {
        front &= (c->col[k] & 1u) == 0;
      }
    }
    RC_CHECK(front, "hits on the plate's front faces");
    rc_mesh *mf = tg_mesh();
    tg_part(mf, 0, 0, RC_SIDE_FRONT);
    tg_quad(mf, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 16, 16);
    tg_part(mf, 0, 0, 0);
    tg_quad(mf, rc_v3(qx0, qy0, h), rc_v3(qx1 - qx0, 0, 0), rc_v3(0, qy1 - qy0, 0), 8, 8);
    tg_end(mf);
    rc_trace_result *rf = tg_trace(mf, NULL, NULL, 0, o);
    const rc_trace_channel *cf = rc_trace_channel_get(rf, RC_TRACE_DIRECT);
    int back = 1;
    for (size_t i = 0; i < rf->nface; i++) {
      for (size_t k = cf->row[i]; k < cf->row[i + 1]; k++) {
        back &= (cf->col[k] & 1u) == 1;
      }
    }
    RC_CHECK(back, "flipped plate: hits on its back faces");
    rc_trace_parts *pf = tg_parts(rf, mf, RC_TRACE_DIRECT);
    RC_CHECK(pf->F[1] == p->F[1], "the same factor either way (%g vs %g)", pf->F[1], p->F[1]);
    rc_trace_parts_destroy(&pf);
    rc_trace_destroy(&rf);
    rc_mesh_destroy(&mf);
  }
  tg_report("emitter -> black plate: F (quadrature)", p->F[1], Fq, p->F_err[1]);
  RC_CHECK_CLOSE(p->F[1], Fq, 5e-3, 0.0, "emitter to plate factor");
  const char *names[3] = {"escape vector e_x", "escape vector e_y", "escape vector e_z"};
  for (int d = 0; d < 3; d++) {
    tg_report(names[d], p->emom[d], ew[d], p->emom_err[d]);
    RC_CHECK_CLOSE(p->emom[d], ew[d], 5e-3, 5e-4, names[d]);
  }
  /* momentum delivered to the plate = the quadrature's I */
  for (int d = 0; d < 3; d++) {
    RC_CHECK_CLOSE(p->mom[3 * 1 + d], I[d], 5e-3, 5e-4, "momentum delivered to the plate");
  }
  double dm, dt;
  books(r, rc_trace_channel_get(r, RC_TRACE_DIRECT), &dm, &dt);
  printf("  books: momentum %.2e, moment %.2e (relative, worst face)\n", dm, dt);
  RC_CHECK(dm < 1e-12 && dt < 1e-12, "plate books: momentum %g, moment %g", dm, dt);
  rc_trace_parts_destroy(&p);
  rc_trace_destroy(&r);
  rc_mesh_destroy(&m);
}

int main(void) {
  gauss_legendre();
  rc_trace_options o;
  rc_trace_options_default(&o);
  o.threads = 2;
  printf("escape and momentum:\n");
  check_plate(&o);
  check_box(&o);
  check_plate_above(&o);
  return rc_test_summary("trace_momentum");
}
