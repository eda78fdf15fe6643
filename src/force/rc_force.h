/*
 * rc_force.h -- the books of a radiosity solution: energy (emitted, absorbed,
 * escaped) and momentum (force and torque on every part, and carried away to
 * space), with their closures (docs/theory.md, Eqs. 13-18).
 *
 * Inputs are per-face emission E and radiosity J (W/m^2), the trace channel
 * the radiosity was solved with, and the face optics.  With P_i = A_i J_i
 * (W leaving face i diffusely) and c the speed of light:
 *   deposit       D_k = sum_i P_i F_ik                               (13)
 *   absorbed      Q_k = (eps_k / w_k) D_k   (active faces with w_k > 0;
 *                       everything deposited on an inactive face or a
 *                       perfect mirror is absorbed)                     (14)
 *   escaped       S   = sum_i P_i E^esc_i                              (15)
 *   net force     F   = -(1/c) sum_i P_i e_i                           (16)
 *   part force    F_q = (1/c) [ -sum_{i in q} P_i r_i + sum_i P_i p_iq ] (17)
 *   torque        about the centre of mass x_c, from the moments about
 *                 the origin:  tau = M - x_c x F                        (18)
 * (r_i: mean initial direction of face i's rays; p_iq: momentum delivered
 * to part q per unit energy from i; e_i: escape momentum, rc_trace.h).
 * Closures, printed with every result:
 *   energy   |emitted - absorbed - escaped| / emitted,
 *   momentum |F - sum_q F_q| / (sum_i P_i |r_i| / c)  (relative to the gross
 *            momentum flux, so that it stays meaningful when F ~ 0).
 */
#ifndef RC_FORCE_H
#define RC_FORCE_H

#include "../core/rc_const.h"
#include "../mesh/rc_mesh.h"
#include "../radiosity/rc_radiosity.h"
#include "../trace/rc_trace.h"

typedef struct rc_force_part {
  double area;      /* active area, m^2 */
  double emitted;   /* sum over its faces of A E, W */
  double absorbed;  /* W */
  double force[3];  /* N */
  double torque[3]; /* N m about the centre of mass */
} rc_force_part;

typedef struct rc_force_result {
  size_t npart;
  rc_force_part *parts;              /* npart, owned */
  double emitted, absorbed, escaped; /* W */
  double force[3];                   /* net force from the escaping photons, N */
  double force_err[3];               /* its standard error from the ray noise, N: of the escape
                                      * momenta only (rc_force_compute), or propagated through
                                      * the exchange factors and the radiosity
                                      * (rc_force_errors, err_propagated = 1) */
  double torque[3];                  /* net torque from the angular momentum carried away, N m */
  double torque_err[3];              /* its standard error from the ray noise (rc_force_errors;
                                      * 0 until then), N m */
  int err_propagated;                /* 1 once rc_force_errors has set the errors */
  double force_parts[3];             /* sum over parts, N */
  double torque_parts[3];
  double closure_energy;
  double closure_momentum;
  double closure_torque; /* like closure_momentum, relative to the gross moment flux */
  int parts_borrowed;    /* 1: parts belongs to an rc_force_workspace (rc_force_compute_ws);
                            rc_force_result_free leaves it */
  /* per face (2 nfacet), owned; NULL unless asked for */
  double *irradiation;   /* incident (arriving) flux W/m^2: D_k / (w_k A_k) */
  double *absorbed_flux; /* Q_k / A_k, W/m^2 */
  double *face_force;    /* 3 per face, N: (1/c)[-P_k r_k + sum_i P_i p_ik] (Eq. 17 face by
                            face, p_ik the channel's fmom); NULL when the channel has no
                            per-entry momenta (loaded or reweighted) */
} rc_force_result;

/*
 * Compute the books.
 *   E, J        : per-face emission and radiosity (nface = 2 nfacet), W/m^2.
 *   which       : the trace channel J was solved with.
 *   com         : centre of mass, m (torques are about it).
 *   per_face    : 1 to fill irradiation, absorbed_flux and face_force.
 * out->parts etc. are owned by *out (rc_force_result_free).
 */
RC_NODISCARD rc_status rc_force_compute(rc_force_result *out, const rc_mesh *m,
                                        const rc_trace_result *r, int which,
                                        const rc_radiosity_optics *optics, const double *E,
                                        const double *J, const double *com, int per_face,
                                        rc_error *err);

void rc_force_result_free(rc_force_result *res);

/*
 * The books without allocating, for callers that compute them many times on
 * one model (the study evaluator, a sample at a time).  A workspace holds
 * what one computation needs besides its result: the deposits D_k (nface),
 * the per-part sums (8 npart) and the npart part records.  Created for one
 * trace result's nface and npart; owned by the caller (destroy with
 * rc_force_workspace_destroy, NULL-safe); not shared between threads.
 */
typedef struct rc_force_workspace rc_force_workspace;

RC_NODISCARD rc_status rc_force_workspace_create(rc_force_workspace **out, size_t nface,
                                                 size_t npart, rc_error *err);
void rc_force_workspace_destroy(rc_force_workspace **ws);

/*
 * rc_force_compute with per_face = 0 on the workspace ws, with the same
 * sums in the same order (bit-identical results).  parts = 1: the part
 * books (Eq. 17) and the momentum and torque closures, as rc_force_compute;
 * out->parts then points into ws (parts_borrowed = 1: valid until the next
 * call on ws or its destruction).  parts = 0: the net books only (Eqs.
 * 13-16, 18 and the energy closure): npart 0, parts NULL, force_parts,
 * torque_parts and the momentum and torque closures 0; this needs no part
 * rows, so it works on a reweighted channel too.  *out allocates nothing
 * (rc_force_result_free on it is allowed and frees nothing).
 * Failure: RC_ERR_INPUT (a workspace or mesh of other sizes, parts = 1 on a
 * channel without part rows).
 */
RC_NODISCARD rc_status rc_force_compute_ws(rc_force_workspace *ws, rc_force_result *out,
                                           const rc_mesh *m, const rc_trace_result *r, int which,
                                           const rc_radiosity_optics *optics, const double *E,
                                           const double *J, const double *com, int parts,
                                           rc_error *err);

/*
 * Standard errors from the ray noise of the net force and torque of a
 * solution (docs/theory.md, Eqs. 18a-18c), replacing force_err: each
 * component Y = u . F (or u . tau) is linearised in the traced values
 * (exchange factors through the radiosity, escape momenta and moments); the
 * radiosity's part by the adjoint, one solve of the factorised system rad
 * for the six components at once, A psi = rho_d g with g_i = dY/dP_i; then
 * rc_trace_linear_var (through the symmetrisation, over the batch groups).
 * The emission E is held fixed: in thermal mode the temperatures' response
 * to the noise is not included (a second-order effect where the parts'
 * powers fix their emission).  J: the solution (nface), com: the centre of
 * mass the torques are about.  Leaves the errors unchanged when the
 * channel keeps no batch groups.  Failure: RC_ERR_NOMEM, solver errors.
 */
RC_NODISCARD rc_status rc_force_errors(rc_force_result *res, const rc_mesh *m,
                                       const rc_trace_result *r, int which,
                                       const rc_radiosity_optics *optics, rc_radiosity *rad,
                                       const double *J, const double *com, rc_error *err);

#endif /* RC_FORCE_H */
