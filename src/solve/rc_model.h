/*
 * rc_model.h -- a scene made ready for solving: its mesh, per-material
 * optics, traced (or loaded) and symmetrised exchange factors, and, on
 * demand, the factorised radiosity system.
 *
 * The model borrows the scene (which must outlive it) and owns everything
 * else.  It is the unit that the CLI commands and the studies share: rays
 * are traced once per model, and any number of emission vectors are then
 * solved against the same factor.
 */
#ifndef RC_MODEL_H
#define RC_MODEL_H

#include "../force/rc_force.h"
#include "../mesh/rc_tess.h"
#include "../radiosity/rc_radiosity.h"
#include "../scene/rc_scene.h"
#include "../trace/rc_trace.h"

typedef struct rc_model_options {
  rc_tess_options tess;   /* tessellation (max_facets) */
  rc_trace_options trace; /* rays, seed, threads, specular, tolerance, ... */
  rc_spd_options spd;     /* radiosity solver */
  const char *load;       /* --load FILE: read the exchange factors instead of tracing; NULL */
  const char *save;       /* --save FILE: write them after tracing; NULL */
  int symmetrize;         /* enforce reciprocity and closure (Eq. 10g); default 1 */
  int no_specular;        /* --no-specular: sets trace.specular = 0; default 0 */
} rc_model_options;

void rc_model_options_default(rc_model_options *opt);

typedef struct rc_model {
  const rc_scene *scene;
  rc_model_options opt;
  rc_mesh *mesh;
  size_t nmat;
  double *diffuse, *specular, *phong; /* per material */
  rc_trace_result *trace;
  rc_trace_sym_report sym[2]; /* per channel, when symmetrised */
  rc_face_optics optics;
  rc_radiosity *rad[2]; /* per channel, created by rc_model_radiosity */
} rc_model;

/*
 * Tessellate, then trace (or load) and symmetrise both channels.
 * Failure: RC_ERR_INPUT (no face radiates: FILE:LINE of the first part;
 * a stale or corrupt --load file), RC_ERR_LIMIT, RC_ERR_LIBRARY, RC_ERR_IO.
 */
rc_status rc_model_create(rc_model **out, const rc_scene *scene, const rc_model_options *opt,
                          rc_error *err);

/* Factorise the radiosity system of channel `which` (idempotent). */
rc_status rc_model_radiosity(rc_model *model, int which, rc_error *err);

/*
 * Emission vector of prescribed part powers (emission mode): face i of part
 * p gets E_i = W_p / A_p over the active faces of p (uniform Lambertian
 * emission; A_p the active area of p). power: npart values in W (0 = none).
 * E: nface values, W/m^2. Failure: RC_ERR_INPUT if a part with power has
 * no active face.
 */
rc_status rc_model_emission(const rc_model *model, const double *power, double *E, rc_error *err);

/* Active area of every part, m^2 (npart values into area). */
void rc_model_part_area(const rc_model *model, double *area);

/*
 * Derivatives of the net force per watt with respect to one material's
 * diffuse and specular reflectance, for nrhs unit emission vectors E
 * (nface x nrhs; e.g. 1 W from each emitting part). With F(k_d, k_s) the net
 * force (Eq. 16) of a solve at those values of material `mat`,
 *   value = F(k_d, k_s),  d_kd = dF/dk_d,  d_ks = dF/dk_s   (N/W per unit k),
 * by finite differences with step h (default 1e-3), central where both
 * neighbours are physical (0 <= k, k_d + k_s <= 1), one-sided otherwise.
 * The rays are the same: a k_d change only re-solves the radiosity; a k_s
 * change reweights the recorded specular paths (rc_trace_reweight, needs
 * trace.record_paths) when k_s > h, and otherwise retraces with the same
 * seed (identical primary rays) at k_s = h, since a surface that did not
 * reflect when traced has no paths to reweight. method_kd / method_ks
 * (may be NULL) receive a one-line description of what was done.
 * value, d_kd, d_ks: 3 nrhs each.
 */
rc_status rc_model_coefficients(rc_model *model, size_t mat, double h, const double *E, size_t nrhs,
                                double *value, double *d_kd, double *d_ks, char *method_kd,
                                char *method_ks, size_t method_len, rc_error *err);

void rc_model_destroy(rc_model **model);

#endif /* RC_MODEL_H */
