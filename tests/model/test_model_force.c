/*
 * test_model_force.c -- rc_model_force_per_watt, rc_model_truncated and
 * rc_model_with_powers (src/model/rc_model_force.h) against references
 * computed here:
 *   - two aligned black squares a x a, distance h: the absorbed power is
 *     W F_12 (the view factor of aligned parallel rectangles, Howell C-11),
 *     the net force (W/c)(M_z - 2/3) ez with M_z = (1/A) int int h^3 /
 *     (pi r^5) dA dA (the momentum the receiver takes, 4-D Gauss-Legendre
 *     written here), F = W (F/W), the closures;
 *   - the same with a diffuse receiver and a black emitter: the light is
 *     reflected once, so the truncated force of one reflection (Eq. 16b)
 *     equals the full radiosity solve, and that of none (Eq. 16a) the
 *     black-receiver force;
 *   - a closed diffuse cube emitting inwards: nothing escapes, so the net
 *     force is exactly zero and everything is absorbed;
 *   - a power override: twice the scene's powers give exactly twice the
 *     force (Eq. 12 is linear and doubling is exact), the scene untouched;
 *     rc_model_with_powers gives a model whose scene has the constant
 *     powers while the base scene keeps its own.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rc_test.h"
#include "model/rc_model.h"
#include "model/rc_model_force.h"

static const double C = 299792458.0;

/* Two squares a x a at z = 0 (front +z, emits W) and z = h (facing -z). */
static rc_scene *plates(double a, double h, double W, double rho_d, int back_terms) {
  char xml[2048];
  snprintf(xml, sizeof xml,
           "<scene>\n"
           "  <material name='black' emissivity='1'/>\n"
           "  <material name='grey' diffuse='%.17g'/>\n"
           "  <part name='emitter' material='black' sides='front' power='%.17g'>\n"
           "    <rectangle size='%.17g %.17g' divisions='4 4'/></part>\n"
           "  <part name='receiver' material='%s' sides='front' rotate='1 0 0 180' "
           "translate='0 0 %.17g'>%s\n"
           "    <rectangle size='%.17g %.17g' divisions='4 4'/></part>\n"
           "</scene>\n",
           rho_d, W, a, a, rho_d > 0 ? "grey" : "black", h,
           back_terms ? "<power><term power='8' half-life='1e9'/></power>" : "", a, a);
  rc_error err;
  rc_error_clear(&err);
  rc_scene *s = NULL;
  rc_status st = rc_scene_read_memory(&s, "plates.xml", xml, strlen(xml), &err);
  RC_CHECK(st == RC_OK, "plates scene: %s", err.message);
  return s;
}

/* Howell C-11: aligned parallel rectangles a x b at distance c. */
static double view_factor(double a, double b, double c) {
  double X = a / c, Y = b / c;
  double t = 0.5 * log((1 + X * X) * (1 + Y * Y) / (1 + X * X + Y * Y)) +
             X * sqrt(1 + Y * Y) * atan(X / sqrt(1 + Y * Y)) +
             Y * sqrt(1 + X * X) * atan(Y / sqrt(1 + X * X)) - X * atan(X) - Y * atan(Y);
  return 2.0 / (3.14159265358979323846 * X * Y) * t;
}

/* M_z = (1/A) int_A1 int_A2 h^3 / (pi r^5): momentum per unit emitted
 * energy taken by the receiver, by Gauss-Legendre in each coordinate. */
static double momentum_z(double a, double h) {
  enum { N = 16 };
  double x[N], w[N];
  rc_test_gauss_legendre(N, x, w);
  double s = 0, hw = 0.5 * a;
  for (int i = 0; i < N; i++) {
    for (int j = 0; j < N; j++) {
      for (int k = 0; k < N; k++) {
        for (int l = 0; l < N; l++) {
          double dx = hw * (x[i] - x[k]), dy = hw * (x[j] - x[l]);
          double r2 = dx * dx + dy * dy + h * h;
          s +=
              w[i] * w[j] * w[k] * w[l] * h * h * h / (3.14159265358979323846 * r2 * r2 * sqrt(r2));
        }
      }
    }
  }
  double jac = hw * hw * hw * hw;
  return s * jac / (a * a);
}

static rc_model *model_of(const rc_scene *s, size_t rays) {
  rc_error err;
  rc_error_clear(&err);
  rc_model_options mo;
  rc_model_options_default(&mo);
  mo.trace.rays = rays;
  mo.trace.threads = 2;
  rc_model *m = NULL;
  rc_status st = rc_model_create(&m, s, &mo, &err);
  RC_CHECK(st == RC_OK, "model: %s", err.message);
  return m;
}

static void test_black_plates(void) {
  double a = 1.0, h = 0.8, W = 3.0;
  rc_scene *s = plates(a, h, W, 0.0, 0);
  rc_model *m = s ? model_of(s, 4000) : NULL;
  if (!m) {
    rc_scene_destroy(&s);
    return;
  }
  rc_error err;
  rc_error_clear(&err);
  rc_model_force f;
  rc_status st = rc_model_force_per_watt(&f, m, NULL, &err);
  RC_CHECK(st == RC_OK, "force: %s", err.message);
  if (st == RC_OK) {
    double F12 = view_factor(a, a, h), Mz = momentum_z(a, h);
    double Fz = W / C * (Mz - 2.0 / 3.0);
    RC_CHECK(f.nemit == 1 && f.emit_part[0] == 0, "one emitting part, got %zu", f.nemit);
    RC_CHECK_CLOSE(f.books.emitted, W, 1e-12, 0, "emitted");
    RC_CHECK_CLOSE(f.books.parts[1].absorbed, W * F12, 1e-2, 0, "absorbed = W F12");
    RC_CHECK_CLOSE(f.books.escaped, W * (1 - F12), 1e-2, 0, "escaped = W (1 - F12)");
    RC_CHECK_CLOSE(f.books.force[2], Fz, 1e-2, 0, "F_z = (W/c)(M_z - 2/3)");
    RC_CHECK(fabs(f.books.force[2] - Fz) < 5 * f.books.force_err[2] + 1e-3 * fabs(Fz),
             "F_z %.9g within 5 sigma (%.3g) of %.9g", f.books.force[2], f.books.force_err[2], Fz);
    RC_CHECK_CLOSE(f.books.force[0], 0.0, 0, 1e-3 * fabs(Fz), "F_x = 0 (symmetry)");
    RC_CHECK_CLOSE(f.books.force[1], 0.0, 0, 1e-3 * fabs(Fz), "F_y = 0 (symmetry)");
    RC_CHECK_CLOSE(f.books.parts[0].force[2], -2.0 / 3.0 * W / C, 1e-2, 0,
                   "emitter recoil -(2/3) W/c");
    RC_CHECK_CLOSE(f.books.parts[1].force[2], Mz * W / C, 1e-2, 0, "receiver takes M_z W/c");
    for (int d = 0; d < 3; d++) {
      RC_CHECK_CLOSE(f.force_per_W[d] * W, f.books.force[d], 1e-12, 1e-25, "F = W (F/W)");
    }
    RC_CHECK(isnan(f.force_per_W[3]) && isnan(f.torque_per_W[3]),
             "no force per watt of a part without power");
    RC_CHECK(f.books.closure_energy < 1e-9 && f.books.closure_momentum < 1e-9, "closures %.3g %.3g",
             f.books.closure_energy, f.books.closure_momentum);
    RC_CHECK(isnan(f.acceleration[2]), "no mass: no acceleration");
    /* truncated to no reflection = the full solve here (a black receiver) */
    double fpw0[6], F0[3];
    st = rc_model_truncated(m, &f, 0, fpw0, F0, &err);
    RC_CHECK(st == RC_OK, "truncated: %s", err.message);
    for (int d = 0; st == RC_OK && d < 3; d++) {
      RC_CHECK_CLOSE(F0[d], f.books.force[d], 1e-12, 1e-25, "Eq. 16a = Eq. 16 without reflection");
    }
    st = rc_model_truncated(m, &f, 2, fpw0, F0, &err);
    RC_CHECK(st == RC_ERR_USAGE, "two reflections refused, got %d", (int)st);
    rc_model_force_free(&f);
  }
  rc_model_destroy(&m);
  rc_scene_destroy(&s);
}

static void test_one_reflection(void) {
  double a = 1.0, h = 0.5, W = 2.0;
  rc_scene *sb = plates(a, h, W, 0.0, 0), *sg = plates(a, h, W, 0.6, 0);
  rc_model *mb = sb ? model_of(sb, 500) : NULL, *mg = sg ? model_of(sg, 500) : NULL;
  rc_error err;
  rc_error_clear(&err);
  rc_model_force fb, fg;
  memset(&fb, 0, sizeof fb);
  memset(&fg, 0, sizeof fg);
  rc_status st = mb && mg ? rc_model_force_per_watt(&fb, mb, NULL, &err) : RC_ERR_INPUT;
  if (st == RC_OK) {
    st = rc_model_force_per_watt(&fg, mg, NULL, &err);
  }
  RC_CHECK(st == RC_OK, "force: %s", err.message);
  if (st == RC_OK) {
    double fpw[6], F1[3], F0[3];
    st = rc_model_truncated(mg, &fg, 1, fpw, F1, &err);
    RC_CHECK(st == RC_OK, "truncated 1: %s", err.message);
    if (st == RC_OK) {
      st = rc_model_truncated(mg, &fg, 0, fpw, F0, &err);
    }
    RC_CHECK(st == RC_OK, "truncated 0: %s", err.message);
    for (int d = 0; st == RC_OK && d < 3; d++) {
      /* one reflection is all there is: Eq. 16b = the radiosity solve */
      RC_CHECK_CLOSE(F1[d], fg.books.force[d], 1e-9, 1e-22, "Eq. 16b = Eq. 16 (one reflection)");
      /* no reflection: the same rays' direct force, as with a black receiver */
      RC_CHECK_CLOSE(F0[d], fb.books.force[d], 1e-12, 1e-22, "Eq. 16a = the black receiver's");
    }
    /* the reflected light escapes downwards, pushing the pair up: F_z rises */
    RC_CHECK(st != RC_OK || F1[2] > F0[2], "reflection raises F_z: %.9g vs %.9g", F1[2], F0[2]);
  }
  rc_model_force_free(&fb);
  rc_model_force_free(&fg);
  rc_model_destroy(&mb);
  rc_model_destroy(&mg);
  rc_scene_destroy(&sb);
  rc_scene_destroy(&sg);
}

static void test_closed_cube(void) {
  const char *xml = "<scene>\n"
                    "  <material name='w' diffuse='0.5'/>\n"
                    "  <part name='box' material='w' sides='back' power='5'>\n"
                    "    <box size='1 0.8 0.6' divisions='3'/></part>\n"
                    "</scene>\n";
  rc_error err;
  rc_error_clear(&err);
  rc_scene *s = NULL;
  rc_status st = rc_scene_read_memory(&s, "cube.xml", xml, strlen(xml), &err);
  RC_CHECK(st == RC_OK, "cube: %s", err.message);
  rc_model *m = st == RC_OK ? model_of(s, 300) : NULL;
  rc_model_force f;
  memset(&f, 0, sizeof f);
  st = m ? rc_model_force_per_watt(&f, m, NULL, &err) : RC_ERR_INPUT;
  RC_CHECK(st == RC_OK, "force: %s", err.message);
  if (st == RC_OK) {
    for (int d = 0; d < 3; d++) {
      RC_CHECK(f.books.force[d] == 0.0, "closed: F[%d] = %g, want 0", d, f.books.force[d]);
      RC_CHECK(f.force_per_W[d] == 0.0, "closed: F/W[%d] = %g, want 0", d, f.force_per_W[d]);
    }
    RC_CHECK_CLOSE(f.books.absorbed, 5.0, 1e-9, 0, "all absorbed");
    RC_CHECK(fabs(f.books.escaped) < 1e-12 * 5.0, "nothing escapes (to rounding): %g",
             f.books.escaped);
    RC_CHECK(f.books.closure_energy < 1e-9, "closure %g", f.books.closure_energy);
  }
  rc_model_force_free(&f);
  rc_model_destroy(&m);
  rc_scene_destroy(&s);
}

static void test_power_override(void) {
  rc_scene *s = plates(1.0, 0.7, 1.5, 0.4, 1);
  rc_model *m = s ? model_of(s, 200) : NULL;
  if (!m) {
    rc_scene_destroy(&s);
    return;
  }
  rc_error err;
  rc_error_clear(&err);
  rc_model_force f1, f2;
  memset(&f2, 0, sizeof f2);
  double w0 = rc_scene_part_power_at(&s->parts[0], s->epoch),
         w1 = rc_scene_part_power_at(&s->parts[1], 0);
  double twice[2] = {2 * w0, 2 * w1};
  rc_status st = rc_model_force_per_watt(&f1, m, NULL, &err);
  rc_model_force_options fo;
  rc_model_force_options_default(&fo);
  fo.power = twice;
  if (st == RC_OK) {
    st = rc_model_force_per_watt(&f2, m, &fo, &err);
  }
  RC_CHECK(st == RC_OK, "force: %s", err.message);
  if (st == RC_OK) {
    RC_CHECK(f1.nemit == 2 && f2.nemit == 2, "two emitting parts: %zu %zu", f1.nemit, f2.nemit);
    for (int d = 0; d < 3; d++) {
      RC_CHECK(f2.books.force[d] == 2 * f1.books.force[d], "F(2W) = 2 F(W) exactly: %.17g %.17g",
               f2.books.force[d], f1.books.force[d]);
      RC_CHECK(f2.force_per_W[d] == f1.force_per_W[d], "F/W does not depend on W");
      double sum = w0 * f1.force_per_W[d] + w1 * f1.force_per_W[3 + d];
      RC_CHECK_CLOSE(f1.books.force[d], sum, 1e-10, 1e-24, "F = sum_p W_p (F/W)_p");
    }
    RC_CHECK(rc_scene_part_power_at(&s->parts[0], s->epoch) == w0 && s->parts[1].nterms == 1,
             "the scene is untouched");
  }
  double pw[2] = {4.0, 0.0};
  rc_model *pm = NULL;
  st = rc_model_with_powers(&pm, m, pw, &err);
  RC_CHECK(st == RC_OK, "with powers: %s", err.message);
  if (st == RC_OK) {
    RC_CHECK(pm->scene != s && pm->mesh == m->mesh, "a derived model on its own scene copy");
    RC_CHECK(rc_scene_part_power_at(&pm->scene->parts[0], 0) == 4.0 &&
                 rc_scene_part_power_at(&pm->scene->parts[1], 1e7) == 0.0,
             "constant powers 4, 0: %g %g", rc_scene_part_power_at(&pm->scene->parts[0], 0),
             rc_scene_part_power_at(&pm->scene->parts[1], 1e7));
    RC_CHECK(rc_scene_part_power_at(&s->parts[1], 0) == 8.0, "the base scene keeps its power");
    rc_model_force f4;
    st = rc_model_force_per_watt(&f4, pm, NULL, &err);
    RC_CHECK(st == RC_OK, "force of the derived model: %s", err.message);
    if (st == RC_OK) {
      RC_CHECK(f4.nemit == 1, "one emitting part: %zu", f4.nemit);
      for (int d = 0; d < 3; d++) {
        RC_CHECK_CLOSE(f4.books.force[d], 4.0 * f1.force_per_W[d], 1e-10, 1e-24,
                       "4 W of part 0 = 4 (F/W)_0 of the base model");
      }
      rc_model_force_free(&f4);
    }
  }
  rc_model_destroy(&pm);
  rc_model_force_free(&f1);
  rc_model_force_free(&f2);
  rc_model_destroy(&m);
  rc_scene_destroy(&s);
}

static void test_paper_form(void) {
  double v[3] = {1e-9, -2e-9, 3e-9}, dkd[3] = {4e-10, 5e-10, -6e-10}, dks[3] = {7e-10, 0, 1e-10};
  for (int d = 0; d < 3; d++) {
    double a, b, c;
    rc_model_paper_form(v, dkd, dks, 0.3, 0.2, d, &a, &b, &c);
    RC_CHECK_CLOSE((a + b * 0.3 + c * 0.2) / C, v[d], 1e-12, 0, "a + b k_d + c k_s = c F/W");
    RC_CHECK_CLOSE(b, C * dkd[d], 1e-15, 0, "b = c dF/dk_d");
  }
}

int main(void) {
  test_black_plates();
  test_one_reflection();
  test_closed_cube();
  test_power_override();
  test_paper_form();
  return rc_test_summary("model_force");
}
