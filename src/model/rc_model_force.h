/*
 * rc_model_force.h -- the emission-mode force of a model: the part powers
 * emitted, the radiosity solved, the books of section 6 (docs/theory.md,
 * Eqs. 11-18), and the force per watt of every emitting part; the same
 * force truncated to N <= 1 reflections (Eqs. 16a, 16b), which is what the
 * pointlike method computes; and a model with other constant part powers
 * that leaves the scene untouched.
 *
 * Columns.  rc_model_force_per_watt solves 1 + nemit emission vectors at
 * once: column 0 the powers W_p (W) spread uniformly over the active faces
 * of every part, E_i = W_p / A_p (W/m^2, rc_model_emission); column 1 + k
 * 1 W from the k-th part with W_p > 0 alone.  The radiosity J of every
 * column solves Eq. 12 on the model's specular channel (its direct channel
 * when no specular paths were traced).  The books of column 0 are Eqs.
 * 13-18 (rc_force_compute) with the standard errors of Eqs. 18a-18c
 * (rc_force_errors); the force and torque per watt of part p are the net
 * force (Eq. 16) and torque (Eq. 18) of its unit column, N/W and N m/W.
 * Since Eq. 12 is linear in E, F = sum_p W_p (F/W)_p to rounding.
 *
 * Ownership: every array of an rc_model_force is owned by it
 * (rc_model_force_free); the model is borrowed and must outlive nothing of
 * it (nothing points into the model).
 */
#ifndef RC_MODEL_FORCE_H
#define RC_MODEL_FORCE_H

#include "rc_model.h"

typedef struct rc_model_force_options {
  const double *power; /* npart constant powers, W, used instead of the scene's (the
                          scene is not modified); NULL (default): every part's power at
                          the scene's epoch (rc_scene_part_power_at, Eqs. 19, 19b) */
  int per_watt;        /* 1 (default): also the unit column of every emitting part and
                          its force and torque per watt; 0: column 0 alone */
  int per_face;        /* 1: the books' per-face irradiation, absorbed flux and force
                          (rc_force_compute's per_face; needed by rc_model_force_write_vtu);
                          default 0 */
  int errors;          /* 1 (default): the propagated standard errors (rc_force_errors) */
} rc_model_force_options;

void rc_model_force_options_default(rc_model_force_options *opt);

typedef struct rc_model_force {
  size_t npart;
  size_t nface;               /* 2 nfacet: the rows of E and J */
  size_t nemit;               /* parts with power > 0 (columns 1..nemit; 0 without per_watt) */
  int which;                  /* the trace channel the radiosity was solved with */
  double *power;              /* npart powers emitted, W */
  double *E, *J;              /* nface x (1 + nemit), column-major: emission and radiosity, W/m^2 */
  size_t *emit_part;          /* nemit: the part of column 1 + k */
  rc_force_result books;      /* Eqs. 13-18 of column 0, with errors when asked */
  double acceleration[3];     /* books.force / scene mass, m/s^2 (NAN without a mass) */
  double acceleration_err[3]; /* books.force_err / mass */
  double *force_per_W;        /* 3 npart, N/W; NAN for parts without power (or per_watt 0) */
  double *torque_per_W;       /* 3 npart, N m/W about the centre of mass; NAN likewise */
} rc_model_force;

/*
 * The force of the part powers and per watt (see above).  model: its
 * radiosity factor is made here (rc_model_radiosity); opt NULL: defaults.
 * *out is zeroed first and owned by the caller (rc_model_force_free; freed
 * on failure).  No part needs a power (all zero: a zero force, and
 * nemit = 0).  Failure: RC_ERR_INPUT when a part with power has no active
 * face (rc_model_emission); RC_ERR_NOMEM; the solver's errors.
 */
RC_NODISCARD rc_status rc_model_force_per_watt(rc_model_force *out, rc_model *model,
                                               const rc_model_force_options *opt, rc_error *err);

void rc_model_force_free(rc_model_force *f);

/*
 * The paper's form of the force per watt of one component d,
 * F_d/W = (1/c)(a + b k_d + c k_s), from its value and its derivatives
 * with respect to one material's (k_d, k_s) (rc_model_coefficients):
 *   b = c dF/dk_d,  c = c dF/dk_s,  a = c F/W - b k_d - c k_s   (dimensionless).
 * value, d_kd, d_ks: 3 each (N/W); kd, ks: the material's reflectances.
 */
void rc_model_paper_form(const double *value, const double *d_kd, const double *d_ks, double kd,
                         double ks, int d, double *a, double *b, double *c);

/*
 * Write the mesh with per-face fields of the solution to `path` (VTU):
 * radiosity J, irradiation and absorbed flux of both faces (W/m^2), and,
 * when the books have per-face forces (per_face and a channel with
 * per-entry momenta), the force density (front + back) / A_f (N/m^2).
 * Failure: RC_ERR_NOMEM, RC_ERR_IO (rc_mesh_vtu_write).
 */
RC_NODISCARD rc_status rc_model_force_write_vtu(const rc_model *model, const rc_model_force *f,
                                                const char *path, rc_error *err);

/*
 * The force per unit emission vector E (nface, W/m^2) of the model truncated
 * to nrefl <= 1 reflections (docs/theory.md, Eqs. 16a, 16b):
 *   nrefl 0: F = -(1/c) sum_i A_i E_i e_i(direct)                     (16a)
 *   nrefl 1: F = -(1/c) [ sum_i A_i E_i e_i(<= 1 specular)
 *                         + sum_k A_k J1_k e_k(direct) ],
 *            A_k J1_k = rho_d,k sum_i A_i E_i F_ik(direct)             (16b)
 * e the escape momenta (Eq. 10d) of model's direct channel, and of one's
 * specular channel (a trace with max_bounces 1; one may be model itself
 * when that is how it was traced, or when it has no specular channel).
 * J1 (nface, W): workspace.  F: 3 values, N per unit of E's power.
 */
void rc_model_truncated_force(const rc_model *model, const rc_model *one, int nrefl,
                              const double *E, double *J1, double F[3]);

/*
 * The truncated force per watt of every emitting part of f (Eqs. 16a, 16b
 * on f's unit columns) and of the powers, F = sum_p W_p (F/W)_p.  For
 * nrefl 1 on a model with specular paths traced with max_bounces != 1, a
 * second model of model->scene with max_bounces 1 (same options and seed,
 * no --load/--save) is traced and destroyed here.  force_per_W: 3 npart
 * (N/W; untouched for parts without power), force: 3 (N).
 * Failure: RC_ERR_USAGE for nrefl not 0 or 1; rc_model_create's; RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_model_truncated(const rc_model *model, const rc_model_force *f, int nrefl,
                                          double *force_per_W, double *force, rc_error *err);

/*
 * A model of base's scene in which every part's power is the constant
 * power[p] (W; the scene's `power`, <power> schedule, decay terms and
 * half-life are replaced by it), on base's rays, reflectances and options:
 * rc_model_derive on a copy of the scene that the new model owns (the
 * scene struct and its parts array; every other pointer is base's scene's,
 * which must outlive the model, as must base).  The scene itself is not
 * modified.  Fixed temperatures are kept.  *out: owned by the caller
 * (rc_model_destroy).  Failure: as rc_model_derive; RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_model_with_powers(rc_model **out, const rc_model *base,
                                            const double *power, rc_error *err);

#endif /* RC_MODEL_FORCE_H */
