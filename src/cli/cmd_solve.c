/*
 * cmd_solve.c -- `recoil solve SCENE`: radiosity, force, torque and
 * acceleration, with energy and momentum closure (emission mode: the powers
 * of the parts are prescribed).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../mesh/rc_vtu.h"
#include "../core/rc_alloc.h"
#include "../model/rc_model.h"
#include "rc_cli.h"
#include "rc_json.h"

static void print_vec(const char *label, const double *v, const char *unit) {
  printf("%-28s [% .6e % .6e % .6e] %s\n", label, v[0], v[1], v[2], unit);
}

/* The paper's form F/W = (1/c)(a + b k_d + c k_s) per component d, from the
 * value and derivatives at the material's (k_d, k_s): b = c dF/dk_d,
 * c = c dF/dk_s, a = c F/W - b k_d - c k_s (dimensionless). */
static void paper_form(const double *v, const double *dkd, const double *dks, const rc_material *m,
                       int d, double *a, double *b, double *c) {
  *b = RC_SPEED_OF_LIGHT * dkd[d];
  *c = RC_SPEED_OF_LIGHT * dks[d];
  *a = RC_SPEED_OF_LIGHT * v[d] - *b * m->diffuse - *c * m->specular;
}

static void write_coefficients(rc_json *j, const rc_scene *scene, size_t mat, const double *v,
                               const double *dkd, const double *dks) {
  const rc_material *m = &scene->materials[mat];
  double a[3], b[3], c[3];
  for (int d = 0; d < 3; d++) {
    paper_form(v, dkd, dks, m, d, &a[d], &b[d], &c[d]);
  }
  rc_json_key(j, "coefficients");
  rc_json_object_begin(j);
  rc_json_kv_string(j, "material", m->name);
  rc_json_kv_number(j, "k_d", m->diffuse);
  rc_json_kv_number(j, "k_s", m->specular);
  rc_json_kv_vec3(j, "dF_dkd_N_per_W", dkd);
  rc_json_kv_vec3(j, "dF_dks_N_per_W", dks);
  rc_json_kv_vec3(j, "a", a);
  rc_json_kv_vec3(j, "b_kd", b);
  rc_json_kv_vec3(j, "c_ks", c);
  rc_json_object_end(j);
}

/* --mode as given on the command line (NULL if absent). */
static const char *mode_arg(int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "--mode") == 0 && i + 1 < argc) {
      return argv[i + 1];
    }
    if (strncmp(argv[i], "--mode=", 7) == 0) {
      return argv[i] + 7;
    }
  }
  return NULL;
}

int rc_cmd_solve(int argc, char **argv) {
  const char *m = mode_arg(argc, argv);
  if (m == NULL) {
    m = RC_SOLVE_DEFAULT_MODE;
  }
  if (strcmp(m, "thermal") == 0) {
    return rc_cmd_solve_thermal(argc, argv);
  }
  return rc_cmd_solve_emission(argc, argv);
}

int rc_cmd_solve_emission(int argc, char **argv) {
  rc_status status = RC_OK;
  rc_error e, *err = &e;
  rc_error_clear(err);
  rc_scene *scene = NULL;
  rc_model *model = NULL;
  double *power = NULL, *E = NULL, *J = NULL, *fpw = NULL, *tpw = NULL, *vtu_data = NULL;
  rc_force_result res;
  memset(&res, 0, sizeof res);
  int json = 0, help = 0, force_only = 0;
  const char *mode = "emission", *vtu = NULL, *coeff = NULL;
  double coeff_step = 1e-3;
  double *cval = NULL, *cdkd = NULL, *cdks = NULL;
  char mkd[160] = "", mks[160] = "";
  rc_model_options mo;
  rc_model_options_default(&mo);
  rc_cli_mesherr me;
  rc_cli_mesherr_default(&me);
  rc_mesherr_result mres;
  memset(&mres, 0, sizeof mres);
  rc_cli_scene_options so;
  rc_cli_scene_options_default(&so);
  const rc_cli_option opts[] = {
      RC_CLI_SCENE_OPTIONS(so),
      {"mode", RC_CLI_STRING, &mode, "MODE",
       "thermal (default; see --mode thermal --help) or emission: the parts' powers are "
       "emitted as given"},
      {"json", RC_CLI_FLAG, &json, NULL, "print the result as JSON"},
      {"vtu", RC_CLI_STRING, &vtu, "FILE",
       "write the mesh with per-face radiosity, irradiation, absorbed flux and force density"},
      {"force-only", RC_CLI_FLAG, &force_only, NULL,
       "do not compute accelerations (the scene then needs no mass)"},
      {"coefficients", RC_CLI_STRING, &coeff, "MATERIAL",
       "also the derivatives of every part's force per watt with respect to MATERIAL's diffuse "
       "and specular reflectance (finite differences on the same rays)"},
      {"coefficient-step", RC_CLI_DOUBLE, &coeff_step, "H",
       "reflectance step of those finite differences (default " RC_CLI_DEFAULT ")"},
      RC_CLI_MESHERR_OPTIONS(me),
      RC_CLI_MODEL_OPTIONS(mo),
  };
  const size_t nopts = sizeof opts / sizeof opts[0];
  const char *scene_path = NULL;
  RC_TRY(rc_cli_parse_scene(argc, argv, opts, nopts, &scene_path, &help, err));
  if (help) {
    return 0;
  }
  if (strcmp(mode, "emission") != 0) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "solve: unknown --mode '%s' (available: thermal, emission)",
            mode);
  }
  if (mo.trace.rays == 0) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "solve: --rays must be at least 1");
  }
  if (!(coeff_step > 0 && coeff_step < 0.5)) {
    RC_FAIL(RC_ERR_USAGE, NULL, 0, "solve: --coefficient-step must be in (0, 0.5), got %g",
            coeff_step);
  }
  RC_TRY(rc_cli_read_scene(&scene, scene_path, &so, err));
  RC_TRY(rc_cli_mesherr_check(&me, scene, err));
  size_t np = scene->nparts;
  size_t cmat = (size_t)-1;
  if (coeff) {
    cmat = rc_scene_find_material(scene, coeff);
    if (cmat == (size_t)-1) {
      RC_FAIL(RC_ERR_USAGE, NULL, 0, "solve: --coefficients: no material '%s' in %s", coeff,
              scene->file);
    }
    mo.trace.record_paths = 1;
  }
  power = rc_calloc(np, sizeof *power);
  RC_CHECK_ALLOC(power, np * sizeof *power);
  size_t nemit = 0;
  for (size_t p = 0; p < np; p++) {
    power[p] = rc_part_power_at(&scene->parts[p], scene->epoch); /* Eq. 19, 19b */
    nemit += power[p] > 0;
  }
  if (nemit == 0) {
    RC_FAIL(RC_ERR_INPUT, scene->file, scene->parts[0].line,
            "--mode emission needs at least one part with power > 0 (none of the %zu parts has)",
            np);
  }
  if (!force_only && !(scene->mass > 0)) {
    RC_FAIL(RC_ERR_INPUT, scene->file, 1,
            "the acceleration needs the spacecraft's mass: add <spacecraft mass=\"...\"/> "
            "(or use --force-only)");
  }
  mo.trace.face_momentum = vtu != NULL; /* the force density needs per-entry momenta */
  RC_TRY(rc_model_create(&model, scene, &mo, err));
  RC_TRY(rc_model_radiosity(model, RC_TRACE_SPECULAR, err));
  int which = model->trace->nchannel > 1 ? RC_TRACE_SPECULAR : RC_TRACE_DIRECT;
  rc_radiosity *rad = model->rad[which];
  size_t nface = model->trace->nface;
  /* column 0: the scene's powers; column 1 + k: 1 W from the k-th emitting part */
  size_t nrhs = 1 + nemit;
  E = rc_calloc(nface * nrhs, sizeof *E);
  J = rc_calloc(nface * nrhs, sizeof *J);
  double *unit = rc_calloc(np, sizeof *unit);
  RC_CHECK_ALLOC(E && J && unit ? E : NULL, 16 * nface * nrhs);
  status = rc_model_emission(model, power, E, err);
  for (size_t p = 0, k = 1; p < np && status == RC_OK; p++) {
    if (power[p] > 0) {
      unit[p] = 1.0;
      status = rc_model_emission(model, unit, E + k * nface, err);
      unit[p] = 0.0;
      k++;
    }
  }
  rc_free(unit);
  RC_TRY(status);
  RC_TRY(rc_radiosity_solve(rad, J, E, nrhs, err));
  const double *com = &scene->center_of_mass.x;
  RC_TRY(rc_force_compute(&res, model->mesh, model->trace, which, &model->optics, E, J, com,
                          vtu != NULL, err));
  RC_TRY(rc_force_errors(&res, model->mesh, model->trace, which, &model->optics, rad, J, com, err));
  fpw = rc_calloc(3 * np, sizeof *fpw);
  tpw = rc_calloc(3 * np, sizeof *tpw);
  RC_CHECK_ALLOC(fpw && tpw ? fpw : NULL, 48 * np);
  for (size_t p = 0, k = 1; p < np; p++) {
    if (power[p] > 0) {
      rc_force_result r1;
      RC_TRY(rc_force_compute(&r1, model->mesh, model->trace, which, &model->optics, E + k * nface,
                              J + k * nface, com, 0, err));
      memcpy(fpw + 3 * p, r1.force, sizeof r1.force);
      memcpy(tpw + 3 * p, r1.torque, sizeof r1.torque);
      rc_force_result_free(&r1);
      k++;
    }
  }
  if (me.enabled) {
    /* the coarser levels, before any file is written (Eqs. R2-R5) */
    double q[6], sq[6];
    for (int d = 0; d < 3; d++) {
      q[d] = res.force[d];
      sq[d] = res.force_err[d];
      q[3 + d] = force_only ? (double)NAN : res.force[d] / scene->mass;
      sq[3 + d] = res.force_err[d] / scene->mass;
    }
    RC_TRY(rc_cli_mesherr_run(&mres, &me, scene_path, &so, &mo, NULL, 6, q, sq, model->mesh->nfacet,
                              err));
  }
  if (coeff) {
    cval = rc_calloc(3 * nemit, sizeof *cval);
    cdkd = rc_calloc(3 * nemit, sizeof *cdkd);
    cdks = rc_calloc(3 * nemit, sizeof *cdks);
    RC_CHECK_ALLOC(cval && cdkd && cdks ? cval : NULL, 72 * nemit);
    RC_TRY(rc_model_coefficients(model, cmat, coeff_step, E + nface, nemit, cval, cdkd, cdks, mkd,
                                 mks, sizeof mkd, err));
  }
  if (vtu) {
    size_t nf = model->mesh->nfacet;
    vtu_data = rc_calloc(9 * nf, sizeof *vtu_data);
    RC_CHECK_ALLOC(vtu_data, 72 * nf);
    for (size_t f = 0; f < nf; f++) {
      for (int s = 0; s < 2; s++) {
        vtu_data[(size_t)s * nf + f] = J[2 * f + (size_t)s];
        vtu_data[(2 + (size_t)s) * nf + f] = res.irradiation[2 * f + (size_t)s];
        vtu_data[(4 + (size_t)s) * nf + f] = res.absorbed_flux[2 * f + (size_t)s];
      }
      /* force per unit area on the facet (both faces), N/m^2 */
      for (int d = 0; d < 3 && res.face_force; d++) {
        vtu_data[6 * nf + 3 * f + (size_t)d] = (res.face_force[3 * (2 * f) + (size_t)d] +
                                                res.face_force[3 * (2 * f + 1) + (size_t)d]) /
                                               model->mesh->area[f];
      }
    }
    rc_vtu_field fields[7] = {
        {"radiosity_front_W_m2", 1, vtu_data},
        {"radiosity_back_W_m2", 1, vtu_data + nf},
        {"irradiation_front_W_m2", 1, vtu_data + 2 * nf},
        {"irradiation_back_W_m2", 1, vtu_data + 3 * nf},
        {"absorbed_front_W_m2", 1, vtu_data + 4 * nf},
        {"absorbed_back_W_m2", 1, vtu_data + 5 * nf},
        {"force_density_N_m2", 3, vtu_data + 6 * nf},
    };
    RC_TRY(rc_vtu_write(model->mesh, vtu, fields, res.face_force ? 7 : 6, err));
  }
  double mass = scene->mass, acc[3], acc_err[3];
  for (int d = 0; d < 3; d++) {
    acc[d] = force_only ? (double)NAN : res.force[d] / mass;
    acc_err[d] = force_only ? (double)NAN : res.force_err[d] / mass;
  }
  if (json) {
    rc_json j;
    rc_json_init(&j, stdout);
    rc_json_object_begin(&j);
    rc_json_kv_string(&j, "mode", mode);
    rc_json_kv_vec3(&j, "force_N", res.force);
    rc_json_kv_vec3(&j, "force_err_N", res.force_err);
    rc_json_kv_vec3(&j, "torque_Nm", res.torque);
    rc_json_kv_vec3(&j, "torque_err_Nm", res.torque_err);
    rc_json_kv_vec3(&j, "acceleration_m_s2", acc);
    rc_json_kv_vec3(&j, "acceleration_err_m_s2", acc_err);
    rc_json_key(&j, "energy");
    rc_json_object_begin(&j);
    rc_json_kv_number(&j, "emitted_W", res.emitted);
    rc_json_kv_number(&j, "absorbed_W", res.absorbed);
    rc_json_kv_number(&j, "escaped_W", res.escaped);
    rc_json_object_end(&j);
    rc_json_key(&j, "closure");
    rc_json_object_begin(&j);
    rc_json_kv_number(&j, "energy", res.closure_energy);
    rc_json_kv_number(&j, "momentum", res.closure_momentum);
    rc_json_kv_number(&j, "torque", res.closure_torque);
    rc_json_object_end(&j);
    rc_json_kv_vec3(&j, "force_parts_N", res.force_parts);
    rc_json_key(&j, "parts");
    rc_json_array_begin(&j);
    for (size_t p = 0; p < np; p++) {
      rc_json_object_begin(&j);
      rc_json_kv_string(&j, "name", scene->parts[p].name);
      rc_json_kv_number(&j, "area_m2", res.parts[p].area);
      rc_json_kv_number(&j, "power_W", power[p]);
      rc_json_kv_number(&j, "emitted_W", res.parts[p].emitted);
      rc_json_kv_number(&j, "absorbed_W", res.parts[p].absorbed);
      rc_json_kv_vec3(&j, "force_N", res.parts[p].force);
      rc_json_kv_vec3(&j, "torque_Nm", res.parts[p].torque);
      rc_json_key(&j, "force_per_W");
      double nanv[3] = {NAN, NAN, NAN};
      rc_json_vec3(&j, power[p] > 0 ? fpw + 3 * p : nanv);
      rc_json_kv_vec3(&j, "torque_per_W", power[p] > 0 ? tpw + 3 * p : nanv);
      if (coeff && power[p] > 0) {
        size_t k = 0;
        for (size_t q = 0; q < p; q++) {
          k += power[q] > 0;
        }
        write_coefficients(&j, scene, cmat, cval + 3 * k, cdkd + 3 * k, cdks + 3 * k);
      }
      rc_json_object_end(&j);
    }
    rc_json_array_end(&j);
    rc_spd_info jinfo;
    rc_radiosity_get_info(rad, &jinfo);
    rc_json_kv_string(&j, "radiosity_solver", jinfo.method);
    rc_json_kv_string(&j, "radiosity_note", jinfo.message);
    rc_json_kv_integer(&j, "rays_per_face", (long long)model->trace->rays);
    rc_json_kv_integer(&j, "facets", (long long)model->mesh->nfacet);
    if (me.enabled) {
      rc_cli_mesherr_json(&j, &mres, scene, 0);
    }
    rc_json_object_end(&j);
    rc_json_end(&j);
  } else {
    rc_spd_info info;
    rc_radiosity_get_info(rad, &info);
    printf("scene %s: emission mode, %zu facets, %zu radiosity unknowns (%s), %zu rays/face\n",
           scene->file, model->mesh->nfacet, rc_radiosity_unknowns(rad), info.method,
           model->trace->rays);
    if (info.message[0]) {
      printf("note: %s\n", info.message); /* e.g. why conjugate gradients replaced CHOLMOD */
    }
    printf("\n");
    printf("%-16s %10s %10s %10s %10s  %-40s %s\n", "part", "area_m2", "power_W", "emitted_W",
           "absorbed_W", "force_N", "force_per_W (N/W)");
    for (size_t p = 0; p < np; p++) {
      char f[64], g[64] = "";
      snprintf(f, sizeof f, "[% .3e % .3e % .3e]", res.parts[p].force[0], res.parts[p].force[1],
               res.parts[p].force[2]);
      if (power[p] > 0) {
        snprintf(g, sizeof g, "[% .3e % .3e % .3e]", fpw[3 * p], fpw[3 * p + 1], fpw[3 * p + 2]);
      }
      printf("%-16.16s %10.4g %10.4g %10.4g %10.4g  %-40s %s\n", scene->parts[p].name,
             res.parts[p].area, power[p], res.parts[p].emitted, res.parts[p].absorbed, f, g);
    }
    printf("\n");
    print_vec("net force (escaping photons)", res.force, "N");
    print_vec("  ray standard error", res.force_err, "N");
    print_vec("sum of part forces", res.force_parts, "N");
    print_vec("torque about the CoM", res.torque, "N m");
    print_vec("  ray standard error", res.torque_err, "N m");
    if (!force_only) {
      print_vec("acceleration", acc, "m/s^2");
      print_vec("  ray standard error", acc_err, "m/s^2");
    }
    printf("energy: emitted %.9g W = absorbed %.9g W + escaped %.9g W\n", res.emitted, res.absorbed,
           res.escaped);
    printf("closure: energy %.2e, momentum %.2e, torque %.2e\n", res.closure_energy,
           res.closure_momentum, res.closure_torque);
    if (me.enabled) {
      rc_cli_mesherr_text(&mres, scene, 0, force_only);
    }
    if (coeff) {
      const rc_material *mt = &scene->materials[cmat];
      printf("\nforce per watt as F = (W/c)[(a + b k_d + c k_s) e_x + ...], k_d = %g, k_s = %g "
             "of '%s'\n  d/dk_d: %s\n  d/dk_s: %s\n",
             mt->diffuse, mt->specular, mt->name, mkd, mks);
      for (size_t p = 0, k = 0; p < np; p++) {
        if (!(power[p] > 0)) {
          continue;
        }
        printf("  %-16s", scene->parts[p].name);
        for (int d = 0; d < 3; d++) {
          double a, b, c;
          paper_form(cval + 3 * k, cdkd + 3 * k, cdks + 3 * k, mt, d, &a, &b, &c);
          printf(" (%+.4f %+.4f k_d %+.4f k_s) e_%c", a, b, c, "xyz"[d]);
        }
        printf("\n");
        k++;
      }
    }
  }
cleanup:
  rc_mesherr_result_free(&mres);
  rc_force_result_free(&res);
  rc_free(power);
  rc_free(E);
  rc_free(J);
  rc_free(fpw);
  rc_free(tpw);
  rc_free(vtu_data);
  rc_free(cval);
  rc_free(cdkd);
  rc_free(cdks);
  rc_model_destroy(&model);
  rc_scene_destroy(&scene);
  return status == RC_OK ? 0 : rc_cli_report(err);
}
