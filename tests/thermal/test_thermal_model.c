/*
 * test_thermal_model.c -- the thermal model of a traced scene
 * (src/thermal/rc_thermal.h) against values computed here:
 *  - the exact Jacobian-vector product (Eq. H9) against a central difference of
 *    the residual (Eq. H8) on a concave scene with diffuse and specular walls,
 *    sunlight, a fixed-temperature part, conduction and a <conductor>;
 *    and the preconditioner matrix against J v where there is no radiative
 *    exchange (a flat plate: then the two are the same operator);
 *  - the converged steady state: every heat residual below 1e-9 of the
 *    total power, the heat and infrared energy closures, and the balance
 *    re-added here from the per-part books;
 *  - Kirchhoff: the same concave scene with nothing but a sink at 250 K
 *    settles at 250 K everywhere (Eq. H7);
 *  - a sphere with internal power: T = (P / (eps sigma A))^(1/4) with A the
 *    facet areas summed here from the vertices;
 *  - a plate in sunlight: T = (alpha S cos th / ((eps1 + eps2) sigma))^(1/4);
 *  - a transient: an isolated cube cooling as
 *    t = (rho c t_h / (3 eps sigma)) (T^-3 - T0^-3);
 *  - the start: the per-part radiative balance (Eq. H15) of two plates facing
 *    each other, against the balance of the two solved here from the view
 *    factor of parallel squares (Hottel's formula); a sphere from 10^4 K
 *    with 8 Newton iterations, where Newton alone fails (it converges
 *    linearly, by 3/4 per step, from far above the root) and the
 *    pseudo-transient continuation (Eq. H16) reaches T = (P / (eps sigma A))^(1/4);
 *  - failures: non-convergence (bad input, FILE:LINE of the part), a part
 *    that can lose no heat, zero heat capacity; a state file round trip.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_test.h"
#include "model_fixture.h"
#include "thermal/rc_thermal.h"

#define SIG 5.670374419e-8 /* W/(m^2 K^4), CODATA 2018, written here independently */

/* An open box corner: a floor with power, a black wall joined to it by a
 * conductor, a fixed hot wall, diffuse and specular optics, sunlight. */
static const char *CONCAVE =
    "<scene>\n"
    "  <material name='wall' diffuse='0.3' specular='0.2' phong='20' solar-absorptance='0.5'\n"
    "            conductivity='50' density='2700' specific-heat='900' thickness='0.002'/>\n"
    "  <material name='black' emissivity='0.9' conductivity='10' density='1000'\n"
    "            specific-heat='1000' thickness='0.001'/>\n"
    "  <environment sink-temperature='3'><sun direction='0.3 0.2 1' flux='1000'/></environment>\n"
    "  <part name='floor' material='wall' power='20'><rectangle size='1 1' divisions='4 "
    "4'/></part>\n"
    "  <part name='wall' material='black' rotate='1 0 0 90' translate='0 0.5 0.5'>\n"
    "    <rectangle size='1 1' divisions='4 4'/></part>\n"
    "  <part name='hot' material='black' temperature='350' rotate='0 1 0 -90'\n"
    "        translate='-0.5 0 0.5'><rectangle size='1 1' divisions='3 3'/></part>\n"
    "  <conductor from='floor' to='wall' conductance='0.5'/>\n"
    "</scene>\n";

static void test_jvp(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  rc_status st = fixture_open(&fx, "concave.xml", CONCAVE, 256, NULL, &err);
  RC_CHECK(st == RC_OK, "concave scene: %s", err.message);
  if (st != RC_OK) {
    fixture_close(&fx);
    return;
  }
  rc_thermal *th = fx.th;
  size_t nu = th->nu;
  RC_CHECK(nu == 64, "concave: %zu unknowns, want 64 (two 4 x 4 x 2 grids; the hot wall fixed)",
           nu);
  double *x = malloc(nu * sizeof *x), *v = malloc(nu * sizeof *v), *jv = malloc(nu * sizeof *jv);
  double *rp = malloc(nu * sizeof *rp), *rm = malloc(nu * sizeof *rm), *xp = malloc(nu * 8);
  for (size_t i = 0; i < nu; i++) {
    x[i] = 250.0 + 60.0 * sin(0.7 * (double)i);
    v[i] = cos(1.3 * (double)i);
  }
  st = rc_thermal_jvp(th, x, v, jv, &err);
  RC_CHECK(st == RC_OK, "jvp: %s", err.message);
  /* central difference: R is a polynomial of degree 4 in T (the radiosity
   * is linear), so the O(h^2) error is tiny for h = 1e-2 K */
  double h = 1e-2;
  for (size_t i = 0; i < nu; i++) {
    xp[i] = x[i] + h * v[i];
  }
  st = rc_thermal_residual(th, xp, rp, &err);
  for (size_t i = 0; i < nu; i++) {
    xp[i] = x[i] - h * v[i];
  }
  st |= rc_thermal_residual(th, xp, rm, &err);
  RC_CHECK(st == RC_OK, "residuals: %s", err.message);
  double dmax = 0.0;
  for (size_t i = 0; i < nu; i++) {
    double fd = (rp[i] - rm[i]) / (2.0 * h);
    dmax = fmax(dmax, fabs(fd - jv[i]));
  }
  double scale = max_abs(jv, nu);
  printf("J v vs central difference: max |diff| %.3e W/K of max |J v| %.3e W/K\n", dmax, scale);
  RC_CHECK(scale > 0.0 && dmax <= 1e-7 * scale, "J v differs from the difference quotient by %.3e",
           dmax);
  /* the radiative part matters here: J v must differ from the sparse matrix */
  double *val = calloc(th->nnz, sizeof *val), *mv = calloc(nu, sizeof *mv);
  RC_CHECK_OK(rc_thermal_matrix(th, x, val, &err));
  for (size_t i = 0; i < nu; i++) {
    for (int64_t p = th->rowptr[i]; p < th->rowptr[i + 1]; p++) {
      mv[i] += val[p] * v[(size_t)th->col[p]];
    }
  }
  double dm = 0.0;
  for (size_t i = 0; i < nu; i++) {
    dm = fmax(dm, fabs(mv[i] - jv[i]));
  }
  RC_CHECK(dm > 1e-3 * scale, "concave: preconditioner equals J v (%.3e): no radiative coupling?",
           dm);
  free(val);
  free(mv);
  free(x);
  free(v);
  free(jv);
  free(rp);
  free(rm);
  free(xp);
  fixture_close(&fx);
}

/* A flat plate sees nothing: J v is exactly the sparse matrix times v. */
static void test_matrix_flat(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  const char *xml = "<scene><material name='m' diffuse='0.2' specular='0.1' conductivity='100'\n"
                    " thickness='0.003'/>\n"
                    " <part name='p' material='m' power='10'><rectangle size='1 0.5' "
                    "divisions='6 3'/></part></scene>\n";
  rc_status st = fixture_open(&fx, "flat.xml", xml, 64, NULL, &err);
  RC_CHECK(st == RC_OK, "flat: %s", err.message);
  if (st == RC_OK) {
    double d = 0.0, scale = 0.0;
    st = fixture_matrix_defect(fx.th, 10.0, &d, &scale, &err);
    RC_CHECK(st == RC_OK, "flat jvp/matrix: %s", err.message);
    RC_CHECK(d <= 1e-12 * scale, "flat: matrix v - J v = %.3e", d);
  }
  fixture_close(&fx);
}

static void test_steady_concave(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  rc_status st = fixture_open(&fx, "concave.xml", CONCAVE, 256, NULL, &err);
  RC_CHECK(st == RC_OK, "concave: %s", err.message);
  if (st != RC_OK) {
    fixture_close(&fx);
    return;
  }
  rc_thermal *th = fx.th;
  double *T = calloc(th->nfacet, sizeof *T);
  rc_thermal_steady_report rep;
  st = rc_thermal_steady(th, T, 0, &rep, &err);
  RC_CHECK(st == RC_OK, "concave steady: %s", err.message);
  rc_thermal_books b;
  st = rc_thermal_books_compute(&b, th, T, 0, 1, &err);
  RC_CHECK(st == RC_OK, "concave books: %s", err.message);
  if (st == RC_OK) {
    printf("concave steady: %zu Newton (%zu GMRES), max residual %.3e W of P_tot %.6g W, heat "
           "closure %.2e\n",
           rep.newton.iterations, rep.newton.linear_iterations, b.max_residual, b.total_power,
           b.closure_heat);
    RC_CHECK(rep.newton.iterations >= 2, "concave: %zu Newton iterations (a real solve)",
             rep.newton.iterations);
    RC_CHECK(b.max_residual <= 1e-9 * b.total_power, "residual %.3e > 1e-9 x %.6g", b.max_residual,
             b.total_power);
    RC_CHECK(b.closure_heat <= 1e-9, "heat closure %.3e", b.closure_heat);
    RC_CHECK(b.ir.closure_energy <= 1e-9, "infrared energy closure %.3e", b.ir.closure_energy);
    RC_CHECK(th->solar.closure_energy <= 1e-12, "solar energy closure %.3e",
             th->solar.closure_energy);
    RC_CHECK(th->solar.closure_momentum <= 1e-9, "solar momentum closure %.3e",
             th->solar.closure_momentum);
    /* re-add the balance of the free parts here */
    double in = 0.0, out = 0.0;
    for (size_t p = 0; p < b.npart; p++) {
      const rc_thermal_part *tp = &b.parts[p];
      if (tp->fixed) {
        continue;
      }
      in += tp->internal + tp->ir_absorbed + tp->solar_absorbed + tp->sink_absorbed +
            tp->conducted_in;
      out += tp->emitted;
    }
    /* the solver's claim (Eq. H10): |sum_f R_f| <= 1e-9 P_tot */
    RC_CHECK_CLOSE(in, out, 0.0, 1e-9 * b.total_power, "free parts: heat in = emitted");
    /* the radiosity is linear in E: the parts' forces per watt times their
     * emitted powers add up to the net recoil */
    double fsum[3] = {0, 0, 0};
    for (size_t p = 0; p < b.npart; p++) {
      for (int d = 0; d < 3; d++) {
        fsum[d] += b.parts[p].force_per_W[d] * b.parts[p].emitted;
      }
    }
    double fmag = sqrt(b.ir.force[0] * b.ir.force[0] + b.ir.force[1] * b.ir.force[1] +
                       b.ir.force[2] * b.ir.force[2]);
    for (int d = 0; d < 3; d++) {
      RC_CHECK_CLOSE(fsum[d], b.ir.force[d], 0.0, 1e-10 * fmag, "sum of (F/W)_p W_p = F");
    }
    RC_CHECK_CLOSE(b.parts[0].internal, 20.0, 1e-12, 0.0, "floor power");
    RC_CHECK(b.parts[2].fixed && b.parts[2].T_min == 350.0 && b.parts[2].T_max == 350.0,
             "the hot wall is held at 350 K (%g .. %g)", b.parts[2].T_min, b.parts[2].T_max);
    RC_CHECK(b.parts[2].supply > 0.0, "the hot wall needs heat to stay at 350 K (%g W)",
             b.parts[2].supply);
    /* the hot wall heats the floor: both free parts lie between the sink and 350 K */
    for (size_t p = 0; p < 2; p++) {
      RC_CHECK(b.parts[p].T_min > 3.0 && b.parts[p].T_max < 400.0, "part %zu: %g .. %g K", p,
               b.parts[p].T_min, b.parts[p].T_max);
    }
    /* the steady state again from it: already converged */
    rc_thermal_steady_report r2;
    st = rc_thermal_steady(th, T, 1, &r2, &err);
    RC_CHECK(st == RC_OK && r2.newton.iterations <= 1, "restart from the solution: %zu iterations",
             r2.newton.iterations);
    /* state file round trip */
    char path[600];
    snprintf(path, sizeof path, "%s/state.csv", tmpdir);
    st = rc_thermal_save_state(th, T, path, &err);
    double *T2 = calloc(th->nfacet, sizeof *T2);
    st |= rc_thermal_load_state(th, T2, path, &err);
    RC_CHECK(st == RC_OK && memcmp(T, T2, th->nfacet * sizeof *T) == 0, "state round trip: %s",
             err.message);
    /* a truncated state file is refused with its line */
    FILE *fp = fopen(path, "w");
    if (fp) {
      fprintf(fp, "facet,part,temperature_K\n0,floor,300\n1,floor,-4\n");
      fclose(fp);
    }
    rc_error_clear(&err);
    st = rc_thermal_load_state(th, T2, path, &err);
    RC_CHECK(st == RC_ERR_INPUT && err.line == 3 && strstr(err.message, "not a number > 0"),
             "bad state file: %d line %ld %s", st, err.line, err.message);
    free(T2);
    rc_thermal_books_free(&b);
  }
  free(T);
  fixture_close(&fx);
}

/* Nothing but the sink: an isothermal equilibrium at T_s (Eq. H7). */
static void test_kirchhoff(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  const char *xml =
      "<scene>\n"
      "  <material name='wall' diffuse='0.3' specular='0.2' phong='20'/>\n"
      "  <material name='black' emissivity='0.9' conductivity='10' thickness='0.001'/>\n"
      "  <environment sink-temperature='250'/>\n"
      "  <part name='floor' material='wall'><rectangle size='1 1' divisions='4 4'/></part>\n"
      "  <part name='wall' material='black' rotate='1 0 0 90' translate='0 0.5 0.5'>\n"
      "    <rectangle size='1 1' divisions='4 4'/></part>\n"
      "  <part name='side' material='wall' rotate='0 1 0 -90' translate='-0.5 0 0.5'>\n"
      "    <rectangle size='1 1' divisions='3 3'/></part>\n"
      "</scene>\n";
  rc_status st = fixture_open(&fx, "kirchhoff.xml", xml, 256, NULL, &err);
  RC_CHECK(st == RC_OK, "kirchhoff: %s", err.message);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    for (size_t f = 0; f < fx.th->nfacet; f++) {
      T[f] = 200.0;
    }
    rc_thermal_steady_report rep;
    st = rc_thermal_steady(fx.th, T, 1, &rep, &err);
    RC_CHECK(st == RC_OK, "kirchhoff steady: %s", err.message);
    double dev = 0.0;
    for (size_t f = 0; f < fx.th->nfacet; f++) {
      dev = fmax(dev, fabs(T[f] - 250.0));
    }
    printf("kirchhoff: max |T - 250 K| = %.3e K after %zu Newton iterations\n", dev,
           rep.newton.iterations);
    RC_CHECK(dev <= 1e-6, "isothermal equilibrium with the sink: max |T - T_s| = %.3e K", dev);
    free(T);
  }
  fixture_close(&fx);
}

static double facet_area_sum(const rc_mesh *m) {
  double s = 0.0;
  for (size_t f = 0; f < m->nfacet; f++) {
    rc_vec3 a = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f]);
    rc_vec3 b = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 1]);
    rc_vec3 c = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 2]);
    s += 0.5 * rc_v3_norm(rc_v3_cross(rc_v3_sub(b, a), rc_v3_sub(c, a)));
  }
  return s;
}

static void test_sphere(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  const char *xml = "<scene><material name='m' emissivity='0.7' specular='0.1'/>\n"
                    " <environment sink-temperature='0'/>\n"
                    " <part name='ball' material='m' power='150'><sphere radius='0.4' "
                    "segments='20' divisions='10'/></part></scene>\n";
  rc_status st = fixture_open(&fx, "sphere.xml", xml, 128, NULL, &err);
  RC_CHECK(st == RC_OK, "sphere: %s", err.message);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    st = rc_thermal_steady(fx.th, T, 0, NULL, &err);
    RC_CHECK(st == RC_OK, "sphere steady: %s", err.message);
    double A = facet_area_sum(fx.th->mesh);
    double want = pow(150.0 / (0.7 * SIG * A), 0.25);
    for (size_t f = 0; f < fx.th->nfacet; f += 37) {
      RC_CHECK_CLOSE(T[f], want, 1e-10, 0.0, "sphere facet temperature");
    }
    free(T);
  }
  fixture_close(&fx);
}

static void test_plate_sun(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  /* sun at 40 degrees from the front normal, in the xz-plane */
  double th = 40.0 * 3.14159265358979323846 / 180.0;
  char xml[1200];
  snprintf(xml, sizeof xml,
           "<scene><material name='f' diffuse='0.15' specular='0.05' solar-absorptance='0.7'/>\n"
           " <material name='b' emissivity='0.4'/>\n"
           " <environment sink-temperature='0'><sun direction='%.17g 0 %.17g' "
           "flux='1361'/></environment>\n"
           " <part name='plate' material='f' back-material='b'><rectangle size='0.6 0.4' "
           "divisions='3 2'/></part></scene>\n",
           sin(th), cos(th));
  rc_status st = fixture_open(&fx, "plate.xml", xml, 64, NULL, &err);
  RC_CHECK(st == RC_OK, "plate: %s", err.message);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    st = rc_thermal_steady(fx.th, T, 0, NULL, &err);
    RC_CHECK(st == RC_OK, "plate steady: %s", err.message);
    double want = pow(0.7 * 1361.0 * cos(th) / ((0.8 + 0.4) * SIG), 0.25);
    RC_CHECK_CLOSE(T[0], want, 1e-10, 0.0, "plate temperature");
    RC_CHECK_CLOSE(fx.th->solar.incident, 1361.0 * cos(th) * 0.24, 1e-12, 0.0, "incident power");
    free(T);
  }
  fixture_close(&fx);
}

/* View factor between parallel, directly opposed a x b rectangles at
 * distance c (Hottel; Howell's catalogue C-11). */
static double f_parallel(double a, double b, double c) {
  double X = a / c, Y = b / c, x2 = X * X, y2 = Y * Y;
  return 2.0 / (3.14159265358979323846 * X * Y) *
         (0.5 * log((1.0 + x2) * (1.0 + y2) / (1.0 + x2 + y2)) +
          X * sqrt(1.0 + y2) * atan(X / sqrt(1.0 + y2)) +
          Y * sqrt(1.0 + x2) * atan(Y / sqrt(1.0 + x2)) - X * atan(X) - Y * atan(Y));
}

/* (Eq. H15) on two black 1 m x 1 m plates 1 m apart, the lower one with power P:
 * 2 sigma A T1^4 = P + sigma A F T2^4 and 2 sigma A T2^4 = sigma A F T1^4,
 * so T1^4 = P / (sigma A (2 - F^2 / 2)), T2^4 = (F / 2) T1^4. */
static void test_guess_plates(void) {
  rc_error err;
  rc_error_clear(&err);
  const char *xml = "<scene><material name='b' emissivity='1'/>\n"
                    " <environment sink-temperature='0'/>\n"
                    " <part name='low' material='b' power='100'><rectangle size='1 1' "
                    "divisions='4 4'/></part>\n"
                    " <part name='high' material='b' rotate='1 0 0 180' translate='0 0 1'>"
                    "<rectangle size='1 1' divisions='4 4'/></part></scene>\n";
  size_t rays = 4000;
  fixture fx;
  rc_status st = fixture_open(&fx, "plates.xml", xml, rays, NULL, &err);
  RC_CHECK(st == RC_OK, "plates: %s", err.message);
  if (st == RC_OK) {
    double *x = calloc(fx.th->nu, sizeof *x);
    st = rc_thermal_guess(fx.th, x, &err);
    RC_CHECK(st == RC_OK, "plates guess: %s", err.message);
    double F = f_parallel(1.0, 1.0, 1.0);
    double T1 = pow(100.0 / (SIG * (2.0 - 0.5 * F * F)), 0.25), T2 = pow(0.5 * F, 0.25) * T1;
    /* the traced F of the 32 facets of a plate: standard error sqrt(F (1 - F) / (32 rays));
     * T2 ~ F^(1/4): 4 standard errors of F / 4, relative */
    double tol2 = sqrt((1.0 - F) / (F * 32.0 * (double)rays));
    size_t n1 = fx.th->nu / 2;
    printf("plates guess: %.6f K, %.6f K; analytic (F = %.6f) %.6f K, %.6f K\n", x[0], x[n1], F, T1,
           T2);
    for (size_t i = 0; i < fx.th->nu; i++) {
      double want = i < n1 ? T1 : T2;
      RC_CHECK_CLOSE(x[i], want, i < n1 ? 1e-3 : tol2, 0.0, "plates: part temperature (Eq. H15)");
    }
    free(x);
  }
  fixture_close(&fx);
}

/* Newton from a start far above the root, limited to 8 iterations, fails;
 * with the continuation the sphere reaches its analytic temperature. */
static void test_continuation(void) {
  rc_error err;
  rc_error_clear(&err);
  const char *xml = "<scene><material name='m' emissivity='0.7' specular='0.1'/>\n"
                    " <environment sink-temperature='0'/>\n"
                    " <part name='ball' material='m' power='150'><sphere radius='0.4' "
                    "segments='12' divisions='6'/></part></scene>\n";
  for (int cont = 0; cont <= 1; cont++) {
    rc_thermal_options to;
    rc_thermal_options_default(&to);
    to.guess = 1e4;
    to.steady.max_newton = 8;
    to.continuation = cont;
    fixture fx;
    rc_status st = fixture_open(&fx, "ball.xml", xml, 64, &to, &err);
    RC_CHECK(st == RC_OK, "ball: %s", err.message);
    if (st != RC_OK) {
      fixture_close(&fx);
      continue;
    }
    double *T = calloc(fx.th->nfacet, sizeof *T);
    rc_thermal_steady_report rep;
    rc_error_clear(&err);
    st = rc_thermal_steady(fx.th, T, 0, &rep, &err);
    if (!cont) {
      RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "did not converge") &&
                   strstr(err.message, "KIN_MAXITER_REACHED"),
               "Newton alone from 1e4 K: %d %s", st, err.message);
    } else {
      RC_CHECK(st == RC_OK, "continuation: %s", err.message);
      RC_CHECK(rep.start == RC_THERMAL_START_CONTINUATION && rep.continuation_steps > 0 &&
                   strcmp(rep.guess_flag, "KIN_MAXITER_REACHED") == 0,
               "continuation report: start %d, %zu steps, flag %s", (int)rep.start,
               rep.continuation_steps, rep.guess_flag);
      printf("continuation from 1e4 K: %zu steps (%zu rejected), then %zu Newton iterations\n",
             rep.continuation_steps, rep.continuation_rejected, rep.newton.iterations);
      double want = pow(150.0 / (0.7 * SIG * facet_area_sum(fx.th->mesh)), 0.25);
      double worst = 0.0;
      for (size_t f = 0; f < fx.th->nfacet; f++) {
        worst = fmax(worst, fabs(T[f] - want) / want);
      }
      RC_CHECK(worst <= 1e-10, "continuation: T off the analytic %.9g K by %.3e", want, worst);
    }
    free(T);
    fixture_close(&fx);
  }
}

typedef struct cooling {
  size_t n;
  double worst;
  double rho_c_t, eps, T0;
} cooling;

static rc_status cooling_out(void *ctx, double t, const double *T, rc_error *err) {
  cooling *c = ctx;
  (void)err;
  double want = pow(pow(c->T0, -3.0) + 3.0 * c->eps * SIG * t / c->rho_c_t, -1.0 / 3.0);
  c->worst = fmax(c->worst, fabs(T[0] - want) / want);
  c->n++;
  return RC_OK;
}

static void test_cooling(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  const char *xml = "<scene><material name='m' emissivity='0.85' density='2700' "
                    "specific-heat='900' thickness='0.002'/>\n"
                    " <environment sink-temperature='0'/>\n"
                    " <part name='cube' material='m'><box size='0.2 0.2 0.2'/></part></scene>\n";
  rc_thermal_options to;
  rc_thermal_options_default(&to);
  to.transient.rtol = 1e-8;
  to.transient.atol = 1e-8;
  rc_status st = fixture_open(&fx, "cube.xml", xml, 64, &to, &err);
  RC_CHECK(st == RC_OK, "cube: %s", err.message);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    for (size_t f = 0; f < fx.th->nfacet; f++) {
      T[f] = 400.0;
    }
    double times[] = {0.0, 600.0, 3600.0, 7200.0, 36000.0};
    cooling c = {0, 0.0, 2700.0 * 900.0 * 0.002, 0.85, 400.0};
    rc_sundials_transient_report rep;
    st = rc_thermal_transient(fx.th, T, 0.0, times, 5, cooling_out, &c, &rep, &err);
    RC_CHECK(st == RC_OK, "cube transient: %s", err.message);
    printf("cube cooling: %zu outputs, %zu steps, max relative error %.3e\n", c.n, rep.steps,
           c.worst);
    RC_CHECK(c.n == 5 && c.worst <= 1e-6, "cooling: %zu outputs, error %.3e", c.n, c.worst);
    free(T);
  }
  fixture_close(&fx);
}

static void test_failures(void) {
  rc_error err;
  rc_error_clear(&err);
  fixture fx;
  rc_thermal_options to;
  rc_thermal_options_default(&to);
  to.steady.max_newton = 1;
  to.guess = 40.0;
  to.continuation = 0;
  rc_status st = fixture_open(&fx, "concave.xml", CONCAVE, 64, &to, &err);
  RC_CHECK(st == RC_OK, "concave: %s", err.message);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    st = rc_thermal_steady(fx.th, T, 0, NULL, &err);
    RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "did not converge") &&
                 strstr(err.file, "concave.xml") && (err.line == 7 || err.line == 8),
             "non-convergence: %d %s:%ld: %s", st, err.file, err.line, err.message);
    free(T);
  }
  fixture_close(&fx);
  /* a part that neither radiates nor conducts */
  rc_error_clear(&err);
  const char *lost = "<scene><material name='m' emissivity='0.5'/>\n"
                     " <part name='a' material='m' power='1'><rectangle size='1 1'/></part>\n"
                     " <part name='blind' material='m' sides='none' power='5' translate='0 0 1'>\n"
                     "   <rectangle size='1 1'/></part></scene>\n";
  st = fixture_open(&fx, "lost.xml", lost, 16, NULL, &err);
  RC_CHECK(st == RC_ERR_INPUT && err.line == 3 && strstr(err.message, "can lose no heat"),
           "no heat path: %d line %ld %s", st, err.line, err.message);
  fixture_close(&fx);
  /* a transient with zero heat capacity */
  rc_error_clear(&err);
  const char *nocap = "<scene><material name='m' emissivity='0.5' density='100'/>\n"
                      " <part name='a' material='m' power='1'><rectangle size='1 1'/></part>\n"
                      "</scene>\n";
  st = fixture_open(&fx, "nocap.xml", nocap, 16, NULL, &err);
  if (st == RC_OK) {
    double *T = calloc(fx.th->nfacet, sizeof *T);
    double times[] = {0.0, 10.0};
    for (size_t f = 0; f < fx.th->nfacet; f++) {
      T[f] = 300.0;
    }
    st = rc_thermal_transient(fx.th, T, 0.0, times, 2, NULL, NULL, NULL, &err);
    free(T);
  }
  RC_CHECK(st == RC_ERR_INPUT && err.line == 2 && strstr(err.message, "zero heat capacity"),
           "zero capacity: %d line %ld %s", st, err.line, err.message);
  fixture_close(&fx);
}

int main(int argc, char **argv) {
  (void)argc;
  (void)argv;
  snprintf(tmpdir, sizeof tmpdir, "/tmp/rc_thermal_model_XXXXXX");
  if (mkdtemp(tmpdir) == NULL) {
    fprintf(stderr, "cannot create a temporary folder\n");
    return 1;
  }
  test_jvp();
  test_matrix_flat();
  test_steady_concave();
  test_kirchhoff();
  test_sphere();
  test_plate_sun();
  test_cooling();
  test_guess_plates();
  test_continuation();
  test_failures();
  const char *names[] = {"concave.xml", "flat.xml", "kirchhoff.xml", "sphere.xml",
                         "plate.xml",   "cube.xml", "lost.xml",      "nocap.xml",
                         "state.csv",   "ball.xml", "plates.xml"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    char p[600];
    snprintf(p, sizeof p, "%s/%s", tmpdir, names[i]);
    unlink(p);
  }
  rmdir(tmpdir);
  return rc_test_summary("thermal_model");
}
