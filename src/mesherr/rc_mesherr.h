/*
 * rc_mesherr.h -- the discretisation (mesh) error of a solve, estimated by
 * Richardson extrapolation over two or three meshes (docs/theory.md,
 * section 11, Eqs. R1-R5).
 *
 * Level 1 is the scene's own mesh (edge length h, the values the command
 * prints); level k is the same scene with every primitive's edge length
 * times r^(k-1) (max_edge times the factor, explicit resolution counts
 * divided by it, rc_mesherr_scale_scene), r = ratio (2: coarser, 1/2:
 * finer), solved with the same options and seed.  For each quantity f
 * (force and acceleration components, part temperatures) with f_k its value
 * at level k, the error of f_1 is, for an error C h^p (Eq. R1),
 *   e = f_1 - f_* = (f_2 - f_1) / (r^p - 1)                         (Eq. R2)
 * with the observed order p of three levels, the root of
 *   (f_3 - f_2) / (f_2 - f_1) = r^p                                   (Eq. R3)
 * (p = ln((f_3 - f_2)/(f_2 - f_1)) / ln r), or with two levels the formal
 * order p = 2 of inscribed flat facets (section 2).  The ray noise of the
 * levels enters the differences: with sigma_12 = sqrt(s_1^2 + s_2^2) (the
 * levels' ray standard errors), a difference |f_2 - f_1| < 2 sigma_12 does
 * not resolve the mesh error, and only the bound
 *   |e| < (|f_2 - f_1| + 2 sigma_12) / |r^p - 1|                      (Eq. R4)
 * is reported (p = 2).  The extrapolated value is f_* = f_1 - e        (Eq. R5).
 * Units: those of each quantity (N, m/s^2, K).
 */
#ifndef RC_MESHERR_H
#define RC_MESHERR_H

#include <stddef.h>

#include "../core/rc_error.h"
#include "../scene/rc_scene.h"
#include "../mesh/rc_tess.h"
#include "../model/rc_model.h"
#include "../model/rc_model_force.h"
#include "../thermal/rc_thermal.h"

#define RC_MESHERR_FORMAL_ORDER 2.0 /* p of two levels (Eq. R2) */
#define RC_MESHERR_RESOLVE_SIGMAS                                                                  \
  2.0                            /* a difference below this many sigma_12 is noise (Eq. R4)        \
                                  */
#define RC_MESHERR_MIN_ORDER 0.5 /* an observed order outside [MIN, MAX] is not used */
#define RC_MESHERR_MAX_ORDER 4.0
#define RC_MESHERR_MAX_LEVELS 3

typedef struct rc_mesherr_options {
  int levels;   /* --mesh-levels: 2 (formal order) or 3 (observed order); default 2 */
  double ratio; /* --mesh-ratio: edge-length factor between levels, > 0 and != 1;
                   default 2 (coarser meshes; < 1: finer) */
} rc_mesherr_options;

void rc_mesherr_options_default(rc_mesherr_options *opt);

/* Failure: RC_ERR_USAGE for levels not 2 or 3, or a ratio <= 0, = 1 or not finite. */
RC_NODISCARD rc_status rc_mesherr_options_check(const rc_mesherr_options *opt, rc_error *err);

/* How the estimate of one quantity was made. */
typedef enum rc_mesherr_kind {
  RC_MESHERR_FORMAL,     /* two levels, the formal order 2 (Eq. R2) */
  RC_MESHERR_OBSERVED,   /* three levels, the observed order (Eq. R3) */
  RC_MESHERR_FALLBACK,   /* three levels, but the order is not observable (f_3 - f_2
                            unresolved or of the other sign than f_2 - f_1, or p outside
                            [MIN, MAX]): the formal order */
  RC_MESHERR_UNRESOLVED, /* |f_2 - f_1| < 2 sigma_12: only the bound (Eq. R4) */
  RC_MESHERR_NONE        /* a value is not finite (e.g. no acceleration) */
} rc_mesherr_kind;

/* One word for the kind: "formal", "observed", "formal-fallback",
 * "unresolved", "none". */
const char *rc_mesherr_kind_name(rc_mesherr_kind kind);

typedef struct rc_mesherr_estimate {
  double error;        /* e = f_1 - f_* (Eq. R2), unit of f; NAN when unresolved or none */
  double bound;        /* |e|, or the bound (Eq. R4) when unresolved; NAN when none */
  double extrapolated; /* f_* = f_1 - e (Eq. R5); NAN when unresolved or none */
  double order;        /* p used; NAN when none */
  rc_mesherr_kind kind;
} rc_mesherr_estimate;

/*
 * Richardson estimate of one quantity from nlevels (2 or 3) values f and
 * their ray standard errors sigma (NAN or 0: not known, differences are then
 * taken as resolved) at edge lengths h, r h, r^2 h.  Pure function.
 */
void rc_mesherr_richardson(const double *f, const double *sigma, int nlevels, double ratio,
                           rc_mesherr_estimate *out);

/*
 * Refuse a scene whose mesh cannot be coarsened or refined: a mesh-file
 * primitive (<mesh file="...">).  Failure: RC_ERR_INPUT, "FILE:LINE:
 * --mesh-error: part X is a mesh file and cannot be coarsened" (the line of
 * the primitive).
 */
RC_NODISCARD rc_status rc_mesherr_check_scene(const rc_scene *scene, rc_error *err);

/*
 * Scale the mesh of every primitive in place by the edge-length factor s
 * (> 0): max_edge *= s; every resolution count given explicitly (segments,
 * divisions, rings) becomes max(lowest allowed, round(n / s)) (lowest: 3
 * segments around a circle, 1 per prism side, 2 polar divisions of a
 * sphere, 1 otherwise).  Mesh-file primitives are left alone.
 * Returns the number of primitives whose resolution could not follow: a
 * count held at its lowest value (rc_mesh_tess_resolve; e.g. 12 segments around a
 * circle) by more than rounding, so that the edge-length ratio there is
 * not s.  Richardson assumes it is; the caller should say so.
 */
size_t rc_mesherr_scale_scene(rc_scene *scene, double s);

/* The quantities of one level; value and sigma have
 * RC_MESHERR_NQ(nparts) entries: force (N, 3), acceleration (m/s^2, 3; NAN
 * without a mass), then, in thermal mode, every part's mean temperature
 * (K, H14; sigma NAN: not known). */
#define RC_MESHERR_NQ(nparts) (6 + (nparts))

/*
 * The quantities of a level in emission mode from its force books f
 * (rc_model_force_per_watt): force and standard error (N), acceleration
 * force / mass and its sigma (m/s^2; NAN without a mass, and the values,
 * not the sigmas, NAN when force_only).  value, sigma: 6 entries.
 */
void rc_mesherr_emission_values(const rc_model_force *f, const rc_scene *scene, int force_only,
                                double *value, double *sigma);

/*
 * One level in emission mode: the net force (Eq. 16) of the scene's part
 * powers (Eq. 19, 19b at the epoch), its standard error, and force / mass
 * (rc_model_force_per_watt without the per-watt columns).
 * mo: the fine level's options (load, save, recorded paths and per-face
 * momenta are dropped).  value, sigma: 6 entries.  *nfacet: the facets.
 * Failure: as rc_model_create, rc_model_force_per_watt.
 */
RC_NODISCARD rc_status rc_mesherr_solve_emission(const rc_scene *scene, const rc_model_options *mo,
                                                 double *value, double *sigma, size_t *nfacet,
                                                 rc_error *err);

/*
 * The quantities of a level in thermal mode from its books b: the infrared
 * recoil force and its sigma (N), force / mass (m/s^2; NAN without a mass;
 * the values NAN when force_only), every part's mean temperature (K, sigma
 * NAN).  value, sigma: RC_MESHERR_NQ(nparts) entries.
 */
void rc_mesherr_thermal_values(const rc_thermal_books *b, const rc_scene *scene, int force_only,
                               double *value, double *sigma);

/*
 * One level in thermal mode: the steady state (rc_thermal_steady), its
 * thermal recoil force (H1 through Eq. 16) with standard error, force /
 * mass, and every part's mean temperature.  value, sigma:
 * RC_MESHERR_NQ(nparts) entries.  Failure: as rc_model_create,
 * rc_thermal_create, rc_thermal_steady, rc_thermal_books_compute.
 */
RC_NODISCARD rc_status rc_mesherr_solve_thermal(const rc_scene *scene, const rc_model_options *mo,
                                                const rc_thermal_options *to, double *value,
                                                double *sigma, size_t *nfacet, rc_error *err);

/* A level's solve: the quantities (nq values and sigmas), the facet count
 * and the primitives held at their lowest resolution (rc_mesherr_scale_scene)
 * of the scene with its mesh scaled by the edge-length factor `scale`. */
typedef rc_status (*rc_mesherr_level_fn)(void *ctx, double scale, double *value, double *sigma,
                                         size_t *nfacet, size_t *held, rc_error *err);

typedef struct rc_mesherr_result {
  int levels;
  double ratio;
  size_t nq;
  double scale[RC_MESHERR_MAX_LEVELS];  /* edge-length factor of each level: 1, r, r^2 */
  size_t nfacet[RC_MESHERR_MAX_LEVELS]; /* facets of each level */
  size_t held[RC_MESHERR_MAX_LEVELS];   /* primitives held at their lowest resolution */
  double *value[RC_MESHERR_MAX_LEVELS]; /* nq values per level (owned) */
  double *sigma[RC_MESHERR_MAX_LEVELS]; /* nq ray standard errors per level (owned) */
  rc_mesherr_estimate *est;             /* nq estimates (owned) */
} rc_mesherr_result;

/*
 * Solve levels 2..opt->levels by `solve` (level 1 is given: value1, sigma1,
 * nfacet1, the command's own solve) and estimate every quantity's error
 * (rc_mesherr_richardson).  *out is owned by the caller
 * (rc_mesherr_result_free; zeroed first, freed on failure).
 * Failure: RC_ERR_USAGE for options out of range (levels not 2 or 3,
 * ratio <= 0 or 1); a level's status, its message prefixed with
 * "--mesh-error, edge length x S: "; RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_mesherr_run(rc_mesherr_result *out, const rc_mesherr_options *opt,
                                      size_t nq, const double *value1, const double *sigma1,
                                      size_t nfacet1, rc_mesherr_level_fn solve, void *ctx,
                                      rc_error *err);

void rc_mesherr_result_free(rc_mesherr_result *res);

#endif /* RC_MESHERR_H */
