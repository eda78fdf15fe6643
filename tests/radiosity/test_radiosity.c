/*
 * test_radiosity.c -- the radiosity system on cases with exact answers:
 *   - an isothermal closed diffuse enclosure (walls of different rho_d,
 *     each face emitting eps sigma T^4): every radiosity equals sigma T^4
 *     exactly (Kirchhoff), because the symmetrised factors close (Eq. 10c)
 *     and are reciprocal (Eq. 10g) -- to 1e-9;
 *   - Eq. 11 holds face by face for the solved J (residual check written
 *     here from the channel's rows).
 * argv[1] = the source root.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "rc_test.h"
#include "model/rc_model.h"

static const double SIGMA = 5.670374419e-8;

int main(void) {
  char path[256];
  snprintf(path, sizeof path, "/tmp/recoil-test-radiosity-%ld.xml", (long)getpid());
  FILE *fp = fopen(path, "w");
  fputs(
      "<scene>\n"
      "  <material name='a' diffuse='0.5'/>\n"
      "  <material name='b' diffuse='0.2'/>\n"
      "  <material name='c' diffuse='0.9'/>\n"
      "  <part name='box' material='a' sides='back'><box size='1 0.7 0.5' divisions='5'/></part>\n"
      "  <part name='plate' material='b' back-material='c' sides='both' translate='0 0 0.1'>\n"
      "    <rectangle size='0.4 0.3' divisions='4 3'/></part>\n"
      "</scene>\n",
      fp);
  fclose(fp);
  rc_error err;
  rc_error_clear(&err);
  rc_scene *scene = NULL;
  rc_model *model = NULL;
  rc_status st = rc_scene_read(&scene, path, &err);
  RC_CHECK(st == RC_OK, "scene: %s", err.message);
  rc_model_options mo;
  rc_model_options_default(&mo);
  mo.trace.rays = 200;
  mo.trace.face_momentum = 1;
  if (st == RC_OK) {
    st = rc_model_create(&model, scene, &mo, &err);
    RC_CHECK(st == RC_OK, "model: %s", err.message);
  }
  if (st == RC_OK) {
    st = rc_model_radiosity(model, RC_TRACE_SPECULAR, &err);
    RC_CHECK(st == RC_OK, "radiosity: %s", err.message);
  }
  if (st == RC_OK) {
    size_t nface = model->trace->nface;
    double T = 290.0, Eb = SIGMA * T * T * T * T;
    double *E = calloc(nface, sizeof *E), *J = calloc(nface, sizeof *J);
    for (size_t i = 0; i < nface; i++) {
      E[i] = model->trace->active[i] ? model->optics.emissivity[i] * Eb : 0.0;
    }
    st = rc_radiosity_solve(model->rad[0], J, E, 1, &err);
    RC_CHECK(st == RC_OK, "solve: %s", err.message);
    double worst = 0, worst_res = 0;
    const rc_trace_channel *ch = rc_trace_channel_get(model->trace, RC_TRACE_SPECULAR);
    double *H = calloc(nface, sizeof *H);
    for (size_t i = 0; i < nface; i++) {
      for (size_t k = ch->row[i]; k < ch->row[i + 1]; k++) {
        H[ch->col[k]] += model->mesh->area[i / 2] * J[i] * ch->val[k];
      }
    }
    size_t nact = 0;
    for (size_t i = 0; i < nface; i++) {
      if (!model->trace->active[i]) {
        continue;
      }
      nact++;
      worst = fmax(worst, fabs(J[i] - Eb) / Eb);
      /* Eq. 11 (rho_s = 0 here): J = E + rho_d H / A */
      double rhs = E[i] + model->optics.diffuse[i] * H[i] / model->mesh->area[i / 2];
      worst_res = fmax(worst_res, fabs(J[i] - rhs) / Eb);
    }
    RC_CHECK(nact > 0, "active faces");
    RC_CHECK(worst < 1e-9, "isothermal enclosure: max |J - sigma T^4| / sigma T^4 = %g", worst);
    RC_CHECK(worst_res < 1e-12, "Eq. 11 residual %g", worst_res);
    /* the force on every face (Eq. 17 face by face) sums to each part's force */
    rc_force_result fr;
    double com[3] = {0, 0, 0};
    st = rc_force_compute(&fr, model->mesh, model->trace, RC_TRACE_SPECULAR, &model->optics, E, J,
                          com, 1, &err);
    RC_CHECK(st == RC_OK && fr.face_force != NULL, "face forces: %s", err.message);
    if (st == RC_OK && fr.face_force) {
      double sum[2][3] = {{0}};
      for (size_t i = 0; i < nface; i++) {
        for (int d = 0; d < 3; d++) {
          sum[model->mesh->part[i / 2]][d] += fr.face_force[3 * i + (size_t)d];
        }
      }
      double scale = fr.emitted / 299792458.0;
      for (size_t q = 0; q < 2; q++) {
        for (int d = 0; d < 3; d++) {
          RC_CHECK_CLOSE(sum[q][d], fr.parts[q].force[d], 0, 1e-12 * scale, "sum of face forces");
        }
      }
    }
    rc_force_result_free(&fr);
    free(H);
    free(E);
    free(J);
  }
  rc_model_destroy(&model);
  rc_scene_destroy(&scene);
  remove(path);
  return rc_test_summary("radiosity");
}
