/*
 * test_pl_sources.c -- the pointlike sources of a scene
 * (src/pointlike/rc_pointlike.h): generators expanded on a rotated cylinder
 * and a plate (tests/pointlike/sources.xml), checked against the geometry
 * written in that file; and the linearity of the force in the reflection
 * coefficients: the coefficients computed with one set of (k_d, k_s)
 * predict the force computed with another.
 *
 * usage: test_pl_sources SOURCE_ROOT
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "force/rc_force.h"
#include "mesh/rc_tess.h"
#include "pointlike/rc_pointlike.h"
#include "rc_test.h"
#include "scene/rc_scene.h"

static void test_expand(const char *root) {
  char path[4096];
  snprintf(path, sizeof path, "%s/tests/pointlike/sources.xml", root);
  rc_error err;
  rc_scene *s = NULL;
  rc_mesh *m = NULL;
  rc_pl_emitter *em = NULL;
  size_t nem = 0, first[6];
  RC_CHECK(rc_scene_read(&s, path, &err) == RC_OK, "read %s: %s", path, err.message);
  if (s == NULL) {
    return;
  }
  RC_CHECK(rc_mesh_tess_scene(&m, s, NULL, &err) == RC_OK, "tess: %s", err.message);
  RC_CHECK(rc_pl_expand(s, m, &em, &nem, first, &err) == RC_OK, "expand: %s", err.message);
  size_t want_first[6] = {0, 15, 19, 20, 21, 45};
  for (int k = 0; k < 6; k++) {
    RC_CHECK(first[k] == want_first[k], "entry %d starts at %zu, want %zu", k, first[k],
             want_first[k]);
  }
  if (nem != 45) {
    RC_CHECK(nem == 45, "%zu emitters, want 45", nem);
    goto done;
  }
  /* the cylinder: axis +x from (1.1, 2, 3), length 1, radius 0.2 (sources.xml) */
  double psum = 0.0;
  for (size_t k = 0; k < 15; k++) {
    rc_pl_emitter *e = &em[k];
    double t = e->pos.x - 1.1, ry = e->pos.y - 2.0, rz = e->pos.z - 3.0;
    int ring = (int)(k / 5);
    RC_CHECK_CLOSE(t, (ring + 0.5) / 3.0, 1e-12, 1e-12, "lambertian ring position along the axis");
    RC_CHECK_CLOSE(hypot(ry, rz), 0.2, 1e-12, 0.0, "lambertian source on the lateral surface");
    RC_CHECK_CLOSE(e->normal.x, 0.0, 0.0, 1e-12, "normal perpendicular to the axis");
    RC_CHECK_CLOSE(e->normal.y * rz - e->normal.z * ry, 0.0, 0.0, 1e-12, "normal radial");
    RC_CHECK(e->normal.y * ry + e->normal.z * rz > 0, "normal outward");
    RC_CHECK(e->kind == RC_PL_EM_LAMBERTIAN && e->skip_part == 0, "lambertian of part rtg");
    psum += e->power;
  }
  RC_CHECK_CLOSE(psum, 30.0, 1e-14, 0.0, "lambertian powers sum to the generator's");
  for (size_t k = 15; k < 19; k++) {
    rc_pl_emitter *e = &em[k];
    RC_CHECK(e->kind == RC_PL_EM_ISOTROPIC, "isotropic");
    RC_CHECK_CLOSE(e->pos.x - 1.1, ((double)(k - 15) + 0.5) / 4.0, 1e-12, 1e-12,
                   "isotropic sources equally spaced on the centre line");
    RC_CHECK_CLOSE(hypot(e->pos.y - 2, e->pos.z - 3), 0.0, 0.0, 1e-12, "on the axis");
    RC_CHECK_CLOSE(e->power, 2.0, 1e-14, 0.0, "isotropic power shared equally");
  }
  RC_CHECK(em[19].kind == RC_PL_EM_LAMBERTIAN && em[19].skip_part == RC_PL_NONE &&
               em[19].pos.z == 5.0 && em[19].normal.z == -1.0 && em[19].power == 2.0,
           "the <source> element");
  rc_pl_emitter *c = &em[20];
  RC_CHECK(c->kind == RC_PL_EM_LINE, "cylindrical source");
  RC_CHECK_CLOSE(c->pos.x, 1.1, 1e-12, 0.0, "line from the cylinder's base");
  RC_CHECK_CLOSE(c->axis.x, 1.0, 1e-12, 0.0, "line along the axis");
  RC_CHECK_CLOSE(c->length, 1.0, 1e-12, 0.0, "line as long as the cylinder");
  RC_CHECK_CLOSE(c->power, 5.0, 1e-14, 0.0, "line power");
  psum = 0.0;
  int up = 0;
  for (size_t k = 21; k < 45; k++) {
    psum += em[k].power;
    up += em[k].normal.z > 0.5;
    RC_CHECK_CLOSE(em[k].pos.z, -2.0, 0.0, 1e-12, "facet-centroid sources on the plate");
    RC_CHECK_CLOSE(em[k].power, 0.5, 1e-12, 0.0, "equal facets get equal power");
  }
  RC_CHECK(up == 12, "12 sources on the front faces, %d", up);
  RC_CHECK_CLOSE(psum, 12.0, 1e-13, 0.0, "facet-centroid powers sum to the generator's");
done:
  free(em);
  rc_mesh_destroy(&m);
  rc_scene_destroy(&s);
}

/* A Lambertian source under a tilted grey plate and beside a grey wall. */
static int write_scene(const char *path, double kd1, double ks1, double kd2, double ks2) {
  FILE *fp = fopen(path, "w");
  if (fp == NULL) {
    return 0;
  }
  fprintf(fp,
          "<scene>\n"
          "  <material name=\"a\" diffuse=\"%g\" specular=\"%g\" phong=\"3\"/>\n"
          "  <material name=\"b\" diffuse=\"%g\" specular=\"%g\" phong=\"10\"/>\n"
          "  <part name=\"roof\" material=\"a\" rotate=\"1 0 0 20\" translate=\"0 0 1\">\n"
          "    <rectangle size=\"1.2 1.2\" divisions=\"3 3\"/>\n"
          "  </part>\n"
          "  <part name=\"wall\" material=\"b\" rotate=\"0 1 0 90\" translate=\"0.7 0 0.5\">\n"
          "    <rectangle size=\"1 1\" divisions=\"2 2\"/>\n"
          "  </part>\n"
          "  <pointlike>\n"
          "    <source name=\"s\" type=\"lambertian\" power=\"3\" position=\"0 0 0.2\" "
          "normal=\"0.3 0 1\"/>\n"
          "  </pointlike>\n"
          "</scene>\n",
          kd1, ks1, kd2, ks2);
  return fclose(fp) == 0;
}

static void test_linearity(void) {
  char p1[] = "/tmp/rc_pl_lin1_XXXXXX", p2[] = "/tmp/rc_pl_lin2_XXXXXX";
  int f1 = mkstemp(p1), f2 = mkstemp(p2);
  RC_CHECK(f1 >= 0 && f2 >= 0, "temporary files");
  if (f1 < 0 || f2 < 0) {
    return;
  }
  close(f1);
  close(f2);
  double k1[4] = {0.3, 0.1, 0.5, 0.2}, k2[4] = {0.6, 0.3, 0.1, 0.4};
  write_scene(p1, k1[0], k1[1], k1[2], k1[3]);
  write_scene(p2, k2[0], k2[1], k2[2], k2[3]);
  rc_error err;
  rc_scene *s1 = NULL, *s2 = NULL;
  rc_pl_result *r1 = NULL, *r2 = NULL;
  rc_pl_options o;
  rc_pl_options_default(&o);
  o.quad.threads = 2;
  RC_CHECK(rc_scene_read(&s1, p1, &err) == RC_OK, "read: %s", err.message);
  RC_CHECK(rc_scene_read(&s2, p2, &err) == RC_OK, "read: %s", err.message);
  if (s1 && s2) {
    RC_CHECK(rc_pl_compute(&r1, s1, &o, &err) == RC_OK, "compute: %s", err.message);
    RC_CHECK(rc_pl_compute(&r2, s2, &o, &err) == RC_OK, "compute: %s", err.message);
  }
  if (r1 && r2) {
    const rc_pl_entry *e2 = &r2->entry[0];
    double W = r1->entry[0].power, c = RC_SPEED_OF_LIGHT;
    for (int d = 0; d < 3; d++) {
      /* material indices: a = 0, b = 1 (definition order) */
      double pred = e2->coef_a[d] + k1[0] * e2->coef_d[d] + k1[1] * e2->coef_s[d] +
                    k1[2] * e2->coef_d[3 + d] + k1[3] * e2->coef_s[3 + d];
      RC_CHECK_CLOSE(r1->entry[0].force[d], W / c * pred, 1e-12, 1e-15 * W / c,
                     "force predicted by the other run's coefficients");
    }
    RC_CHECK(e2->coef_mat[0] && e2->coef_mat[1], "both materials reflect");
    /* the reflections change the force: the coefficients are not all zero */
    double nb = fabs(e2->coef_d[2]) + fabs(e2->coef_s[2]);
    RC_CHECK(nb > 1e-3, "reflection coefficients are nonzero (%g)", nb);
  }
  rc_pl_destroy(&r1);
  rc_pl_destroy(&r2);
  rc_scene_destroy(&s1);
  rc_scene_destroy(&s2);
  unlink(p1);
  unlink(p2);
}

int main(int argc, char **argv) {
  const char *root = argc > 1 ? argv[1] : ".";
  test_expand(root);
  test_linearity();
  return rc_test_summary("pointlike_sources");
}
