/*
 * test_trace_coverage.c -- do the printed standard errors cover the truth?
 * (docs/theory.md, Eqs. 10h-10m, 18a-18c.)  Three cases with references
 * computed here, each traced with S independent seeds (20 by default; the
 * first argument sets S, validation/coverage runs 200):
 *   1. blocker: F from an emitting square to an emitting, opposed square
 *      behind a blocking strip (both radiate, so the reciprocity mean mixes
 *      the two estimates), against the quadrature of ref_blocked.h;
 *   2. enclosure: the inside of a unit cube, parts top / bottom / sides, all
 *      rows closed (so the closure fitting acts): F[top][bottom] = C-11 =
 *      0.1998249 and F[sides][sides] = (1 + C-11) / 2;
 *   3. force: a diffusely reflecting emitter (rho_d = 0.5) facing a
 *      reflecting unpowered square (rho_d = 0.5) at h = 0.5: the net force
 *      and torque of the exact discrete model (piecewise-constant radiosity
 *      on the same facets), with facet-to-facet factors, hitting momenta and
 *      moments by Gauss quadrature on the triangles, the radiosity solved by
 *      iteration here.
 * For each value: the fraction of seeds with |error| < 2 sigma must lie in
 * [0.85, 1] and the mean over seeds within 3 standard errors of the exact
 * value (unbiasedness); the ratio of the mean printed sigma to the observed
 * scatter is printed (and must lie in [0.5, 2]: sigma is neither a fraction
 * nor a multiple of the error).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "force/rc_force.h"
#include "radiosity/rc_radiosity.h"
#include "rc_test.h"
#include "ref_blocked.h"
#include "trace_geom.h"

/* Coverage tally of one value over the seeds. */
typedef struct cov {
  const char *what;
  double want;
  int n, inside;
  double sum, sum2, sig;
} cov;

static void cov_add(cov *c, double got, double sigma) {
  double e = got - c->want;
  c->n++;
  c->inside += fabs(e) < 2.0 * sigma;
  c->sum += e;
  c->sum2 += e * e;
  c->sig += sigma;
}

static void cov_check(const cov *c) {
  double n = c->n, mean = c->sum / n;
  double sd = sqrt(fmax(c->sum2 / n - mean * mean, 0.0) * n / (n - 1.0));
  double se = sd / sqrt(n), frac = c->inside / n, ratio = sd > 0 ? c->sig / n / sd : 0.0;
  printf("  %-34s exact %+.6e  coverage(2 sigma) %5.1f %%  mean error %+.2e (%+.1f s.e.)  "
         "sigma/scatter %.2f\n",
         c->what, c->want, 100.0 * frac, mean, se > 0 ? mean / se : 0.0, ratio);
  RC_CHECK(frac >= 0.85 && frac <= 1.0, "%s: %d of %d seeds within 2 sigma", c->what, c->inside,
           c->n);
  RC_CHECK(fabs(mean) <= 3.0 * se, "%s: mean error %g is %g standard errors of the mean", c->what,
           mean, se > 0 ? mean / se : 0.0);
  RC_CHECK(ratio >= 0.5 && ratio <= 2.0, "%s: mean sigma / observed scatter = %g", c->what, ratio);
}

static void symmetrize(rc_trace_result *r, const rc_mesh *m) {
  rc_error err;
  rc_error_clear(&err);
  tg_ok(rc_trace_symmetrize(r, m, NULL, 0, RC_TRACE_DIRECT, NULL, &err), &err, "symmetrize");
}

/* 1. blocked squares, both radiating */
static void case_blocker(int seeds, const rc_trace_options *base) {
  cov c = {"blocker: F[emitter][receiver]", quad_blocked(), 0, 0, 0, 0, 0};
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 4, 4);
  tg_part(m, 0, 0, 0);
  tg_quad(m, rc_v3(bx0, by0, 0.5), rc_v3(bx1 - bx0, 0, 0), rc_v3(0, by1 - by0, 0), 2, 2);
  tg_part(m, 0, 0, RC_SIDE_FRONT);
  tg_quad(m, rc_v3(0, 0, 1), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 4, 4);
  tg_end(m);
  for (int s = 0; s < seeds; s++) {
    rc_trace_options o = *base;
    o.seed = 1000 + (uint64_t)s;
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o);
    /* equal facets on both squares: the mean of Eq. 10h is the plain mean
     * of the two traced estimates (the old weights sat ~ +1/(2N) above it) */
    rc_trace_parts *p0 = tg_parts(r, m, RC_TRACE_DIRECT);
    double plain = 0.5 * (p0->F[2] + p0->F[2 * 3 + 0] * p0->area[2] / p0->area[0]);
    rc_trace_parts_destroy(&p0);
    symmetrize(r, m);
    rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
    RC_CHECK(fabs(p->F[2] - plain) <= 1e-13, "seed %d: symmetrised %.15g vs plain mean %.15g", s,
             p->F[2], plain);
    cov_add(&c, p->F[2], p->F_err[2]);
    rc_trace_parts_destroy(&p);
    rc_trace_destroy(&r);
  }
  cov_check(&c);
  rc_mesh_destroy(&m);
}

/* 2. inside of the unit cube */
static void case_enclosure(int seeds, const rc_trace_options *base) {
  double c11 = 0.1998248957;
  cov tb = {"enclosure: F[top][bottom]", c11, 0, 0, 0, 0, 0};
  cov ss = {"enclosure: F[sides][sides]", 0.5 * (1.0 + c11), 0, 0, 0, 0, 0};
  rc_mesh *m = tg_mesh();
  int n = 3;
  /* outward front normals; the inside is the back face */
  tg_part(m, 0, 0, RC_SIDE_BACK); /* bottom, z = 0 */
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(0, 1, 0), rc_v3(1, 0, 0), n, n);
  tg_part(m, 0, 0, RC_SIDE_BACK); /* top, z = 1 */
  tg_quad(m, rc_v3(0, 0, 1), rc_v3(1, 0, 0), rc_v3(0, 1, 0), n, n);
  tg_part(m, 0, 0, RC_SIDE_BACK); /* the four sides */
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 0, 1), n, n);
  tg_quad(m, rc_v3(0, 1, 0), rc_v3(0, 0, 1), rc_v3(1, 0, 0), n, n);
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(0, 0, 1), rc_v3(0, 1, 0), n, n);
  tg_quad(m, rc_v3(1, 0, 0), rc_v3(0, 1, 0), rc_v3(0, 0, 1), n, n);
  tg_end(m);
  for (int s = 0; s < seeds; s++) {
    rc_trace_options o = *base;
    o.seed = 2000 + (uint64_t)s;
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o);
    symmetrize(r, m);
    rc_trace_parts *p = tg_parts(r, m, RC_TRACE_DIRECT);
    cov_add(&tb, p->F[1 * 3 + 0], p->F_err[1 * 3 + 0]);
    cov_add(&ss, p->F[2 * 3 + 2], p->F_err[2 * 3 + 2]);
    rc_trace_parts_destroy(&p);
    rc_trace_destroy(&r);
  }
  cov_check(&tb);
  cov_check(&ss);
  rc_mesh_destroy(&m);
}

/* ---- 3. the force case: quadrature of the discrete model ---------------- */

enum { NQ = 8 }; /* Gauss points per direction of the collapsed triangle rule */

typedef struct tri {
  rc_vec3 a, b, c, n;
  double area;
  rc_vec3 x[NQ * NQ]; /* quadrature points */
  double w[NQ * NQ];  /* weights (sum: area) */
} tri;

/* Collapsed (Duffy) Gauss rule: x = a + u (b - a) + u v (c - b), dA = 2 A u du dv. */
static void tri_rule(tri *t, const double *gx, const double *gw) {
  int k = 0;
  for (int i = 0; i < NQ; i++) {
    double u = 0.5 * (1 + gx[i]);
    for (int j = 0; j < NQ; j++, k++) {
      double v = 0.5 * (1 + gx[j]);
      t->x[k] = rc_v3_add(t->a, rc_v3_add(rc_v3_scale(rc_v3_sub(t->b, t->a), u),
                                          rc_v3_scale(rc_v3_sub(t->c, t->b), u * v)));
      t->w[k] = 0.25 * gw[i] * gw[j] * 2.0 * t->area * u;
    }
  }
}

/* Exact (to quadrature) values of the discrete model for the faces in `face`
 * (one face per facet: the active one), emission E per face, reflectance
 * rho: F (nf x nf), e and etorque (3 nf each), then J by iteration; the net
 * force and the moment about the origin. */
static void reference_force(const rc_mesh *m, const uint8_t *side, const double *E, double rho,
                            double *force, double *moment) {
  size_t nf = m->nfacet;
  double gx[NQ], gw[NQ];
  rc_test_gauss_legendre(NQ, gx, gw);
  tri *t = calloc(nf, sizeof *t);
  double *F = calloc(nf * nf, sizeof *F), *e = calloc(3 * nf, sizeof *e);
  double *et = calloc(3 * nf, sizeof *et), *J = calloc(nf, sizeof *J), *J2 = calloc(nf, 8);
  for (size_t f = 0; f < nf; f++) {
    const uint32_t *v = m->tri + 3 * f;
    t[f].a = rc_v3_load(m->vert + 3 * (size_t)v[0]);
    t[f].b = rc_v3_load(m->vert + 3 * (size_t)v[1]);
    t[f].c = rc_v3_load(m->vert + 3 * (size_t)v[2]);
    t[f].n = rc_v3_scale(rc_v3_load(m->normal + 3 * f), side[f] ? -1.0 : 1.0);
    t[f].area = m->area[f];
    tri_rule(&t[f], gx, gw);
    rc_vec3 cen = rc_v3_scale(rc_v3_add(t[f].a, rc_v3_add(t[f].b, t[f].c)), 1.0 / 3.0);
    rc_v3_store(e + 3 * f, rc_v3_scale(t[f].n, 2.0 / 3.0));
    rc_v3_store(et + 3 * f, rc_v3_cross(cen, rc_v3_scale(t[f].n, 2.0 / 3.0)));
  }
  for (size_t a = 0; a < nf; a++) {
    for (size_t b = 0; b < nf; b++) {
      double fab = 0;
      rc_vec3 h = rc_v3(0, 0, 0), hm = rc_v3(0, 0, 0);
      for (int p = 0; p < NQ * NQ; p++) {
        for (int q = 0; q < NQ * NQ; q++) {
          rc_vec3 d = rc_v3_sub(t[b].x[q], t[a].x[p]);
          double s2 = rc_v3_dot(d, d), s = sqrt(s2);
          double ca = rc_v3_dot(t[a].n, d) / s, cb = -rc_v3_dot(t[b].n, d) / s;
          if (!(ca > 0) || !(cb > 0)) {
            continue;
          }
          double k = t[a].w[p] * t[b].w[q] * ca * cb / (RC_PI * s2);
          fab += k;
          rc_vec3 om = rc_v3_scale(d, k / s);
          h = rc_v3_add(h, om);
          hm = rc_v3_add(hm, rc_v3_cross(t[a].x[p], om));
        }
      }
      F[a * nf + b] = fab / t[a].area;
      rc_v3_store(e + 3 * a, rc_v3_sub(rc_v3_load(e + 3 * a), rc_v3_scale(h, 1.0 / t[a].area)));
      rc_v3_store(et + 3 * a, rc_v3_sub(rc_v3_load(et + 3 * a), rc_v3_scale(hm, 1.0 / t[a].area)));
    }
  }
  /* J = E + rho sum_b A_b J_b F_ba / A_a, to convergence */
  memcpy(J, E, nf * sizeof *J);
  for (int it = 0; it < 200; it++) {
    for (size_t a = 0; a < nf; a++) {
      double h = 0;
      for (size_t b = 0; b < nf; b++) {
        h += t[b].area * J[b] * F[b * nf + a];
      }
      J2[a] = E[a] + rho * h / t[a].area;
    }
    memcpy(J, J2, nf * sizeof *J);
  }
  for (int d = 0; d < 3; d++) {
    force[d] = moment[d] = 0;
  }
  for (size_t a = 0; a < nf; a++) {
    double P = t[a].area * J[a];
    for (int d = 0; d < 3; d++) {
      force[d] -= P * e[3 * a + (size_t)d] / RC_SPEED_OF_LIGHT;
      moment[d] -= P * et[3 * a + (size_t)d] / RC_SPEED_OF_LIGHT;
    }
  }
  free(t);
  free(F);
  free(e);
  free(et);
  free(J);
  free(J2);
}

static void case_force(int seeds, const rc_trace_options *base) {
  const double rho = 0.5, E1 = 100.0, h = 0.5;
  rc_mesh *m = tg_mesh();
  tg_part(m, 0, 0, RC_SIDE_FRONT); /* emitter, normal +z */
  tg_quad(m, rc_v3(0, 0, 0), rc_v3(1, 0, 0), rc_v3(0, 1, 0), 3, 3);
  tg_part(m, 0, 0, RC_SIDE_FRONT); /* reflector at z = h, normal -z, slightly offset */
  tg_quad(m, rc_v3(0.2, 0.1, h), rc_v3(0, 1, 0), rc_v3(1, 0, 0), 3, 3);
  tg_end(m);
  size_t nf = m->nfacet, nface = 2 * nf;
  uint8_t *side = calloc(nf, 1);
  double *Ef = calloc(nf, sizeof *Ef), *E = calloc(nface, sizeof *E), *J = calloc(nface, 8);
  for (size_t f = 0; f < nf; f++) {
    Ef[f] = m->part[f] == 0 ? E1 : 0.0;
    E[2 * f] = Ef[f];
  }
  double fref[3], mref[3], com[3] = {0.3, -0.2, 0.1}, tref[3];
  reference_force(m, side, Ef, rho, fref, mref);
  rc_vec3 lever = rc_v3_cross(rc_v3_load(com), rc_v3_load(fref));
  tref[0] = mref[0] - lever.x;
  tref[1] = mref[1] - lever.y;
  tref[2] = mref[2] - lever.z;
  cov cf[3] = {{"force: F_x", fref[0], 0, 0, 0, 0, 0},
               {"force: F_y", fref[1], 0, 0, 0, 0, 0},
               {"force: F_z", fref[2], 0, 0, 0, 0, 0}};
  cov ct[2] = {{"force: torque_x", tref[0], 0, 0, 0, 0, 0},
               {"force: torque_y", tref[1], 0, 0, 0, 0, 0}};
  double diffuse = rho, specular = 0.0;
  for (int s = 0; s < seeds; s++) {
    rc_trace_options o = *base;
    o.seed = 3000 + (uint64_t)s;
    rc_error err;
    rc_error_clear(&err);
    rc_trace_result *r = tg_trace(m, NULL, NULL, 0, &o);
    symmetrize(r, m);
    rc_radiosity_optics opt;
    rc_radiosity *rad = NULL;
    rc_force_result res;
    tg_ok(rc_radiosity_optics_create(&opt, m, &diffuse, &specular, 1, &err), &err, "optics");
    tg_ok(rc_radiosity_create(&rad, m, r, RC_TRACE_DIRECT, &opt, NULL, &err), &err, "radiosity");
    tg_ok(rc_radiosity_solve(rad, J, E, 1, &err), &err, "solve");
    tg_ok(rc_force_compute(&res, m, r, RC_TRACE_DIRECT, &opt, E, J, com, 0, &err), &err, "force");
    tg_ok(rc_force_errors(&res, m, r, RC_TRACE_DIRECT, &opt, rad, J, com, &err), &err, "errors");
    RC_CHECK(res.err_propagated, "force errors propagated");
    for (int d = 0; d < 3; d++) {
      cov_add(&cf[d], res.force[d], res.force_err[d]);
    }
    for (int d = 0; d < 2; d++) {
      cov_add(&ct[d], res.torque[d], res.torque_err[d]);
    }
    rc_force_result_free(&res);
    rc_radiosity_destroy(&rad);
    rc_radiosity_optics_free(&opt);
    rc_trace_destroy(&r);
  }
  for (int d = 0; d < 3; d++) {
    cov_check(&cf[d]);
  }
  for (int d = 0; d < 2; d++) {
    cov_check(&ct[d]);
  }
  free(side);
  free(Ef);
  free(E);
  free(J);
  rc_mesh_destroy(&m);
}

int main(int argc, char **argv) {
  int seeds = argc > 1 ? atoi(argv[1]) : 20;
  int rays = argc > 2 ? atoi(argv[2]) : 256;
  if (seeds < 3) {
    seeds = 3;
  }
  gauss_legendre();
  rc_trace_options o;
  rc_trace_options_default(&o);
  o.threads = 2;
  o.rays = (size_t)rays;
  printf("coverage of the printed standard errors over %d seeds, %d rays per face:\n", seeds, rays);
  case_blocker(seeds, &o);
  case_enclosure(seeds, &o);
  case_force(seeds, &o);
  return rc_test_summary("trace_coverage");
}
