/*
 * test_force.c -- the force books (src/force/rc_force.h, docs/theory.md
 * Eqs. 9, 13-18) against references written here.
 *
 *   (a) one black plate emitting from its front face to space: Eq. 9,
 *       F = -(2/3) (W/c) n, within 4 of its printed standard errors (and
 *       the error bar itself below 1 % of |F|); the part force equals F
 *       (nothing is hit); all power escapes (escaped = W, absorbed = 0);
 *       the torque about the centre of mass x_c is (x_0 - x_c) x F for the
 *       plate's centre x_0 (a Lambertian face's emission points and
 *       directions are independent), within the error propagated from F.
 *   (b) a closed black box (a convex body: it emits from its outer faces,
 *       and nothing it emits comes back): escaped power = emitted, nothing
 *       absorbed (to 1e-12), the net force vanishes within 4 sigma and is
 *       below 1 % of one wall's (2/3) W/c; both closures below 1e-9.
 *   (c) the workspace: rc_force_compute_ws gives bit-identical results to
 *       rc_force_compute (parts = 1: every field; parts = 0: the net books),
 *       twice in a row on the same workspace (it is cleared each call), and
 *       refuses a workspace of another size.
 * The reference powers are written here; the scene's faces emit
 * E = W / A (emissivity 1: J = E).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "force/rc_force.h"
#include "model/rc_model.h"
#include "rc_test.h"

#define C_LIGHT 299792458.0
#define W_PLATE 100.0 /* W */
#define W_WALL 10.0   /* W per box part */

static const char *PLATE =
    "<scene>\n"
    "  <material name='black' emissivity='1'/>\n"
    "  <spacecraft mass='100' center-of-mass='0.2 -0.1 0.3'/>\n"
    "  <part name='plate' material='black' sides='front' power='100' translate='1 2 0.5'>\n"
    "    <rectangle size='1 0.5' divisions='4 2'/></part>\n"
    "</scene>\n";

static const char *BOX = "<scene>\n"
                         "  <material name='black' emissivity='1'/>\n"
                         "  <spacecraft mass='100' center-of-mass='0 0 0'/>\n"
                         "  <part name='box' material='black' power='10'>\n"
                         "    <box size='1 1 1' divisions='2 2 2'/></part>\n"
                         "</scene>\n";

typedef struct solved {
  rc_scene *sc;
  rc_model *md;
  double *E, *J;
  int which;
} solved;

/* The scene, its model (rays per face), E from the parts' powers and J. */
static int solve(solved *s, const char *xml, size_t rays) {
  rc_error err;
  rc_error_clear(&err);
  memset(s, 0, sizeof *s);
  rc_status st = rc_scene_read_memory(&s->sc, "force-scene.xml", xml, strlen(xml), &err);
  rc_model_options mo;
  rc_model_options_default(&mo);
  mo.trace.rays = rays;
  mo.trace.seed = 3;
  mo.trace.threads = 2;
  if (st == RC_OK) {
    st = rc_model_create(&s->md, s->sc, &mo, &err);
  }
  if (st == RC_OK) {
    size_t nface = s->md->trace->nface, np = s->sc->nparts;
    double *power = calloc(np, sizeof *power);
    s->E = calloc(nface, sizeof *s->E);
    s->J = calloc(nface, sizeof *s->J);
    for (size_t p = 0; power && p < np; p++) {
      power[p] = s->sc->parts[p].power;
    }
    st = power && s->E && s->J ? rc_model_emission(s->md, power, s->E, &err) : RC_ERR_NOMEM;
    s->which = s->md->trace->nchannel > 1 ? RC_TRACE_SPECULAR : RC_TRACE_DIRECT;
    if (st == RC_OK) {
      st = rc_model_radiosity(s->md, s->which, &err);
    }
    if (st == RC_OK) {
      st = rc_radiosity_solve(s->md->rad[s->which], s->J, s->E, 1, &err);
    }
    free(power);
  }
  RC_CHECK(st == RC_OK, "solve: %s", err.message);
  return st == RC_OK;
}

static void solved_free(solved *s) {
  free(s->E);
  free(s->J);
  rc_model_destroy(&s->md);
  rc_scene_destroy(&s->sc);
}

static rc_status books(const solved *s, rc_force_result *fr, int per_face) {
  rc_error err;
  rc_error_clear(&err);
  rc_status st = rc_force_compute(fr, s->md->mesh, s->md->trace, s->which, &s->md->optics, s->E,
                                  s->J, &s->sc->center_of_mass.x, per_face, &err);
  RC_CHECK(st == RC_OK, "books: %s", err.message);
  return st;
}

static void test_plate(void) {
  solved s;
  if (!solve(&s, PLATE, 4000)) {
    solved_free(&s);
    return;
  }
  rc_force_result fr;
  if (books(&s, &fr, 0) == RC_OK) {
    /* the rectangle's front normal is +z (its emission goes to +z): Eq. 9 */
    double want[3] = {0, 0, -(2.0 / 3.0) * W_PLATE / C_LIGHT};
    double fmag = fabs(want[2]);
    for (int d = 0; d < 3; d++) {
      RC_CHECK(fabs(fr.force[d] - want[d]) <= 4 * fr.force_err[d] + 1e-12 * fmag,
               "plate F[%d] = %.9g, Eq. 9 %.9g, sigma %.3g", d, fr.force[d], want[d],
               fr.force_err[d]);
      RC_CHECK(fr.force_err[d] < 0.01 * fmag, "plate sigma[%d] = %.3g of |F| %.3g", d,
               fr.force_err[d], fmag);
      RC_CHECK_CLOSE(fr.parts[0].force[d], fr.force[d], 1e-12, 1e-15 * fmag, "plate part force");
    }
    RC_CHECK_CLOSE(fr.emitted, W_PLATE, 1e-12, 0, "plate emitted");
    RC_CHECK_CLOSE(fr.escaped, W_PLATE, 1e-12, 0, "plate escaped");
    RC_CHECK_CLOSE(fr.absorbed, 0.0, 0, 1e-12, "plate absorbed");
    /* torque about x_c: (x_0 - x_c) x F with x_0 = (1, 2, 0.5), x_c = (0.2, -0.1, 0.3) */
    double r[3] = {1 - 0.2, 2 + 0.1, 0.5 - 0.3};
    double tw[3] = {r[1] * want[2] - r[2] * want[1], r[2] * want[0] - r[0] * want[2],
                    r[0] * want[1] - r[1] * want[0]};
    double sig = 4 * sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) *
                 sqrt(fr.force_err[0] * fr.force_err[0] + fr.force_err[1] * fr.force_err[1] +
                      fr.force_err[2] * fr.force_err[2]);
    for (int d = 0; d < 3; d++) {
      RC_CHECK(fabs(fr.torque[d] - tw[d]) <= sig + 1e-12 * fmag,
               "plate torque[%d] = %.9g, (x0 - xc) x F = %.9g, 4 sigma %.3g", d, fr.torque[d],
               tw[d], sig);
    }
    RC_CHECK(fr.closure_energy < 1e-9, "plate energy closure %.3g", fr.closure_energy);
    RC_CHECK(fr.closure_momentum < 1e-9, "plate momentum closure %.3g", fr.closure_momentum);
    RC_CHECK(fr.closure_torque < 1e-9, "plate torque closure %.3g", fr.closure_torque);
  }
  rc_force_result_free(&fr);
  solved_free(&s);
}

static void test_box(void) {
  solved s;
  if (!solve(&s, BOX, 2000)) {
    solved_free(&s);
    return;
  }
  rc_force_result fr;
  if (books(&s, &fr, 0) == RC_OK) {
    /* 6 walls of W/6 each, each pushed by Eq. 9 */
    double wall = (2.0 / 3.0) * (W_WALL / 6.0) / C_LIGHT;
    for (int d = 0; d < 3; d++) {
      RC_CHECK(fabs(fr.force[d]) <= 4 * fr.force_err[d] + 1e-15 * wall,
               "box F[%d] = %.3g, sigma %.3g", d, fr.force[d], fr.force_err[d]);
      RC_CHECK(fabs(fr.force[d]) < 1e-2 * wall, "box F[%d] = %.3g vs a wall's %.3g", d, fr.force[d],
               wall);
    }
    RC_CHECK_CLOSE(fr.emitted, W_WALL, 1e-12, 0, "box emitted");
    RC_CHECK_CLOSE(fr.escaped, W_WALL, 1e-12, 0, "box escaped (a convex body)");
    RC_CHECK_CLOSE(fr.absorbed, 0.0, 0, 1e-12, "box absorbed");
    RC_CHECK(fr.closure_energy < 1e-9, "box energy closure %.3g", fr.closure_energy);
    RC_CHECK(fr.closure_momentum < 1e-9, "box momentum closure %.3g", fr.closure_momentum);
  }
  rc_force_result_free(&fr);
  solved_free(&s);
}

/* Bit-identical: the same doubles, compared as bytes. */
static int same(const double *a, const double *b, size_t n) {
  return memcmp(a, b, n * sizeof *a) == 0;
}

static void test_workspace(void) {
  solved s;
  if (!solve(&s, BOX, 200)) {
    solved_free(&s);
    return;
  }
  rc_error err;
  rc_error_clear(&err);
  const rc_model *md = s.md;
  const double *com = &s.sc->center_of_mass.x;
  rc_force_result ref, fr;
  rc_force_workspace *ws = NULL, *bad = NULL;
  if (books(&s, &ref, 0) != RC_OK) {
    solved_free(&s);
    return;
  }
  rc_status st = rc_force_workspace_create(&ws, md->trace->nface, md->trace->npart, &err);
  RC_CHECK(st == RC_OK, "workspace: %s", err.message);
  for (int round = 0; st == RC_OK && round < 2; round++) {
    for (int parts = 1; parts >= 0; parts--) {
      st = rc_force_compute_ws(ws, &fr, md->mesh, md->trace, s.which, &md->optics, s.E, s.J, com,
                               parts, &err);
      RC_CHECK(st == RC_OK, "compute_ws: %s", err.message);
      if (st != RC_OK) {
        break;
      }
      RC_CHECK(same(&fr.emitted, &ref.emitted, 1) && same(&fr.absorbed, &ref.absorbed, 1) &&
                   same(&fr.escaped, &ref.escaped, 1),
               "round %d parts %d: energies differ", round, parts);
      RC_CHECK(same(fr.force, ref.force, 3) && same(fr.force_err, ref.force_err, 3) &&
                   same(fr.torque, ref.torque, 3),
               "round %d parts %d: net force or torque differ", round, parts);
      RC_CHECK(same(&fr.closure_energy, &ref.closure_energy, 1), "round %d: energy closure", round);
      if (parts) {
        RC_CHECK(fr.npart == ref.npart && fr.parts_borrowed == 1, "parts %zu", fr.npart);
        RC_CHECK(same(fr.force_parts, ref.force_parts, 3) &&
                     same(fr.torque_parts, ref.torque_parts, 3) &&
                     same(&fr.closure_momentum, &ref.closure_momentum, 1) &&
                     same(&fr.closure_torque, &ref.closure_torque, 1),
                 "round %d: part sums or momentum closures differ", round);
        RC_CHECK(memcmp(fr.parts, ref.parts, ref.npart * sizeof *ref.parts) == 0,
                 "round %d: part records differ", round);
      } else {
        RC_CHECK(fr.npart == 0 && fr.parts == NULL && fr.closure_momentum == 0.0,
                 "net books: npart %zu", fr.npart);
      }
      rc_force_result_free(&fr); /* frees nothing of the workspace's */
    }
  }
  /* a workspace of another size is refused */
  rc_error_clear(&err);
  st = rc_force_workspace_create(&bad, md->trace->nface + 2, md->trace->npart, &err);
  RC_CHECK(st == RC_OK, "workspace: %s", err.message);
  if (st == RC_OK) {
    st = rc_force_compute_ws(bad, &fr, md->mesh, md->trace, s.which, &md->optics, s.E, s.J, com, 0,
                             &err);
    RC_CHECK(st == RC_ERR_INPUT && strstr(err.message, "workspace") != NULL,
             "wrong size: status %d, %s", (int)st, err.message);
  }
  rc_force_workspace_destroy(&bad);
  rc_force_workspace_destroy(&ws);
  rc_force_workspace_destroy(&ws); /* NULL-safe */
  rc_force_result_free(&ref);
  solved_free(&s);
}

int main(void) {
  test_plate();
  test_box();
  test_workspace();
  return rc_test_summary("force");
}
