/*
 * rc_plquad.h -- the radiation fields of pointlike emitters and their
 * deterministic integration over the facets of a mesh, with shadows (the
 * seed paper's pointlike source method, sections II.B-II.D).
 *
 * An rc_pl_emitter is plain data: one isotropic or Lambertian point, a line
 * (cylindrical) source, or a Phong reflector (the pointlike reflectors of
 * the reflection steps).  Its Poynting vector S(x) (W/m^2) is given in
 * closed form by rc_pl_field (formulas there).  rc_pl_illuminate integrates,
 * for one emitter, over every facet of the mesh
 *
 *   E_face = int_facet |S . n| dA            (W, incident on the face that S enters)
 *   M_face = int_facet |S . n| S/|S| dA      (W; the force on the face is M_face / c)
 *
 * (paper, "E_ilum" and Eq. force_integration), where a point x of the facet
 * only counts when the segment from x to the emitter (for a line source: to
 * the foot point of x on the line) meets no other facet (a shadow ray through
 * Embree).  The face that receives is the front face (normal n) where S . n
 * < 0 and the back face where S . n > 0.
 *
 * Quadrature.  Each facet is first clipped to the emitter's support (the
 * half-space in front of a Lambertian or Phong emitter's face, the lobe's
 * half-space r . (x - y) > 0, the slab of a line source), so that the
 * integrand is smooth on every piece except across shadow edges (points
 * within delta, below, of the plane of a Lambertian or Phong emitter's face
 * are outside; a point emitter within delta of a facet's plane sees it
 * edge-on and gives it nothing).  The pieces are split a priori (breadth
 * first, using at most half of max_cells) until every cell subtends a half-angle
 * of at most max_angle from the emitter (and, inside a Phong lobe, at most
 * the lobe width 1/sqrt(alpha)); cells entirely outside a Phong lobe
 * (cos^alpha psi < lobe_cut for all their points) are dropped.  Then a
 * globally adaptive scheme (as QUADPACK's QAG, on triangles): every cell T
 * carries Q7(T), the 7-point degree-5 rule of Strang & Fix / Dunavant, and
 * Q28(T), the same rule on its four midpoint children; the error estimate of
 * T is err(T) = sum over the 8 components (E and M of both faces) of
 * |Q28(T) - Q7(T)|, raised for cells that straddle a shadow edge (their 35
 * rule points and 6 visibility probes near the vertices and edge midpoints
 * are partly lit, partly shadowed) to the smaller of the lit and shadowed
 * power of the rule points (all of it when only a probe differs), and for
 * the children of such a cell to a quarter of its error (a shadow edge is
 * a discontinuity that the rules cannot see, so these estimates are
 * deliberately pessimistic: on the shadowed-square test they exceed the
 * true error some 1000 times); the cell with the largest error is split
 * into its four children (whose Q7 are already known) until
 *
 *   sum_T err(T) <= tolerance * max(sum_T (E_front + E_back)(T), floor * W)
 *
 * (W the emitter's power) or the facet holds max_cells cells (counted as
 * "capped").  The result is sum_T Q28(T).  Nothing is random.
 *
 * Exclusions.  An emitter may name a part (skip_part: the part a source
 * models) and a facet (skip_facet: the facet a reflector sits on) that
 * neither receive its radiation nor cast shadows on it.
 *
 * Shadow rays start at the quadrature point and end at the emitter, both
 * ends pulled in by delta = offset_epsilon * L (L: the mesh's bounding-box
 * diagonal); hits on the receiving facet itself or on an excluded facet or
 * part are stepped over (at most max_skips times; then the point counts as
 * lit).  Embree's geometry is single precision, so shadow edges are exact to
 * about 1e-7 L.
 *
 * Threads: rc_pl_illuminate shares the facets among the context's workers
 * (rc_pool_run; each facet, claimed from a shared counter, is computed by
 * one worker alone), so results are bit-identical at any thread count.
 * Workers: rc_pool_threads(threads), at most 256.  Workspaces are
 * allocated once, in rc_pl_context_create.
 */
#ifndef RC_PLQUAD_H
#define RC_PLQUAD_H

#include <stddef.h>
#include <stdint.h>

#include "../core/rc_error.h"
#include "../core/rc_vec.h"
#include "../mesh/rc_mesh.h"
#include "../trace/rc_embree.h"

/* No part / facet excluded. */
#define RC_PL_NONE UINT32_MAX

typedef enum rc_pl_kind {
  RC_PL_EM_ISOTROPIC,  /* point, S = W r^ / (4 pi r^2) */
  RC_PL_EM_LAMBERTIAN, /* point with normal n, S = W (n . r^) r^ / (pi r^2), n . r^ > 0 */
  RC_PL_EM_LINE,       /* line source from pos along axis, length `length` */
  RC_PL_EM_PHONG       /* Phong reflector: lobe about `axis` (mirror direction), face `normal` */
} rc_pl_kind;

/* Normalisation of the Phong lobe (rc_pl_field). */
typedef enum rc_pl_norm {
  RC_PL_NORM_PAPER = 0, /* paper, Eq. S_rs: I = P (1 + a)/(2 pi) cos^a psi */
  RC_PL_NORM_ENERGY = 1 /* modified Phong BRDF: I = P (a + 2)/(2 pi) cos^a psi (w . n) */
} rc_pl_norm;

typedef struct rc_pl_emitter {
  rc_pl_kind kind;
  double power;        /* W: the emitted power (Phong: the reflected power P before clipping) */
  rc_vec3 pos;         /* point emitters: the point; line: its start (`from`) */
  rc_vec3 normal;      /* Lambertian and Phong: unit normal of the radiating face */
  rc_vec3 axis;        /* line: unit direction from `from` to `to`; Phong: unit mirror dir. */
  double length;       /* line: its length l, m */
  double alpha;        /* Phong: shininess exponent (material `phong`), >= 0 */
  rc_pl_norm norm;     /* Phong: normalisation */
  uint32_t skip_part;  /* part that neither receives nor shadows, RC_PL_NONE if none */
  uint32_t skip_facet; /* facet that neither receives nor shadows, RC_PL_NONE if none */
} rc_pl_emitter;

typedef struct rc_pl_quad_options {
  double tolerance;      /* relative tolerance of every facet's integral (see above); 1e-5 */
  double floor;          /* facets receiving less than floor * W are held to the absolute
                          * error tolerance * floor * W; default 1e-6 */
  size_t max_cells;      /* most cells per (emitter, facet), default 4000, >= 16 */
  double max_angle;      /* a priori: largest half-angle of a cell seen from the emitter,
                          * rad, default 0.5 */
  double lobe_cut;       /* Phong lobes: cos^alpha psi below this counts as 0; 1e-12 */
  double offset_epsilon; /* shadow-ray end offsets, relative to the mesh size L; 1e-6 */
  int max_skips;         /* hits stepped over per shadow ray, default 16 */
  int threads;           /* workers, 0 (default) = all online cores */
} rc_pl_quad_options;

/* Fill *o with the defaults listed above. */
void rc_pl_quad_options_default(rc_pl_quad_options *o);

/*
 * Poynting vector of emitter e at x (W/m^2), without shadows; zero outside
 * the emitter's support.  With d = x - y (y = e->pos), r = |d|, w = d / r:
 *   isotropic   S = W w / (4 pi r^2)
 *   Lambertian  S = W (n . w) w / (pi r^2)                      (n . w > 0)
 *   line        S = W rho^ / (2 pi l rho), rho the distance from x to the
 *               line and rho^ the unit vector from its foot point to x, for
 *               points whose foot point lies on the segment (0 <= t <= l);
 *               0 beyond the ends (paper Eq. S_cyl truncated to the slab
 *               of the segment: the power through any coaxial surface of
 *               the slab is exactly W)
 *   Phong       S = I(w) w / r^2 with, for w . n > 0 and cos psi = w . axis > 0,
 *               paper:  I = W (1 + alpha)/(2 pi) cos^alpha psi         (Eq. S_rs)
 *               energy: I = W (alpha + 2)/(2 pi) cos^alpha psi (w . n)
 *               (the paper's diffuse reflector, Eq. S_rd, is a Lambertian emitter).
 * r = 0 (rho = 0) gives 0.
 */
rc_vec3 rc_pl_field(const rc_pl_emitter *e, rc_vec3 x);

/*
 * Moments of the clipped Phong lobe: with c = cos(theta_r) = axis . normal
 * (clamped to [0, 1]) and s = sqrt(1 - c^2), e1 = (n - c r)/s the unit
 * vector towards the normal in the plane of r and n,
 *   frac = int_{w.n>0, w.r>0} L(w) dw,    mom = int L(w) w dw = mr r + me1 e1,
 * L the unit-power lobe of rc_pl_field.  In lobe coordinates (psi, phi)
 * about r the visible phi-range is |phi| < phi0(psi), phi0 =
 * acos(max(-1, -cos psi c / (sin psi s))), integrated in closed form; the
 * part psi < asin(c) (no clipping) is closed form too, and the rest,
 * u = cos psi in [0, s], by adaptive Gauss-Kronrod (7-15) on u = s (1 - v^2)
 * to absolute tolerance tol.  Unclipped (c = 1): paper frac = 1, mr =
 * (alpha+1)/(alpha+2); energy frac = c, mr = c (alpha+2)/(alpha+3).
 */
void rc_pl_lobe_moments(double alpha, double c, rc_pl_norm norm, double tol, double *frac,
                        double *mr, double *me1);

/*
 * Total power an emitter sends out and its momentum flux (W; the recoil
 * force on the emitter is -momentum / c):
 *   isotropic and line: power W, momentum 0;
 *   Lambertian: power W, momentum (2/3) W n (docs/theory.md, Eq. 9);
 *   Phong: W frac, W (mr axis + me1 e1) from rc_pl_lobe_moments (tol).
 */
void rc_pl_emitted(const rc_pl_emitter *e, double tol, double *power, rc_vec3 *momentum);

typedef struct rc_pl_context rc_pl_context;

/* Statistics of rc_pl_illuminate calls, summed over calls. */
typedef struct rc_pl_stats {
  uint64_t pairs;         /* (emitter, facet) pairs integrated (not culled) */
  uint64_t cells;         /* evaluations of the 7-point rule */
  uint64_t rays;          /* shadow-ray queries */
  uint64_t capped;        /* pairs that stopped at max_cells */
  double max_rel_err;     /* largest final sum err(T) / max(E, floor W) over the pairs */
  double max_emitter_err; /* largest sum over the facets of their final sum err(T),
                           * relative to the emitter's power, over the calls */
  double err_sum;         /* (internal) sum err(T) of the current call, W */
} rc_pl_stats;

/*
 * Prepare integration over the facets of m.
 *   bvh : the Embree BVH of m (rc_trace_embree_create), or NULL: no shadows.
 *   opt : NULL for defaults.
 * m and bvh are borrowed and must outlive the context.  Failure:
 * RC_ERR_INPUT for a bad option (message names it and its value),
 * RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_pl_context_create(rc_pl_context **out, const rc_mesh *m,
                                            const rc_trace_embree *bvh,
                                            const rc_pl_quad_options *opt, rc_error *err);

void rc_pl_context_destroy(rc_pl_context **c);

/*
 * Integrate emitter e over every facet (see the top of this file):
 *   E : 2 nfacet values, E[2f + side] incident power on facet f's front
 *       (side 0) or back (side 1) face, W (overwritten);
 *   M : 6 nfacet values, M[3 (2f + side) + k] momentum flux, W (force M/c).
 * Statistics are added to *st (may be NULL).  A worker thread that cannot
 * be started leaves its facets to the others.  Failure: RC_ERR_LIBRARY
 * (an Embree error, or not one thread could be started), RC_ERR_NOMEM.
 */
RC_NODISCARD rc_status rc_pl_illuminate(rc_pl_context *c, const rc_pl_emitter *e, double *E,
                                        double *M, rc_pl_stats *st, rc_error *err);

/*
 * The same integral over one triangle (v0, v1, v2) with front normal n that
 * is not part of the mesh (for tests): out[0..1] = E front/back, out[2..7] =
 * M front/back.  facet: the facet index its shadow rays ignore (RC_PL_NONE
 * if none).  Uses worker 0's workspace (not thread-safe).
 */
void rc_pl_integrate_triangle(rc_pl_context *c, const rc_pl_emitter *e, const rc_vec3 v[3],
                              uint32_t facet, double out[8], rc_pl_stats *st);

/*
 * Per-worker entry points for callers that share the work among the
 * context's workers themselves (rc_plfast.c); worker in [0, nworkers).
 * Each uses only that worker's workspace, so distinct workers may run
 * concurrently.  Statistics accumulate in the worker's workspace until
 * rc_pl_worker_stats_take adds them to *st (max_emitter_err untouched)
 * and clears them.
 *   rc_pl_visible: 1 if the shadow ray from x (on facet f) to the emitter
 *     meets nothing (the rules of the top of this file), else 0.
 */
int rc_pl_nworkers(const rc_pl_context *c);
/* The 7-point degree-5 rule of the quadrature: barycentric points, weights (sum 1). */
void rc_pl_q7(double l[7][3], double w[7]);
/* The shadow-ray offset delta, m. */
double rc_pl_delta(const rc_pl_context *c);
int rc_pl_visible(rc_pl_context *c, int worker, const rc_pl_emitter *e, size_t f, rc_vec3 x);
void rc_pl_worker_stats_take(rc_pl_context *c, int worker, rc_pl_stats *st);

#endif /* RC_PLQUAD_H */
