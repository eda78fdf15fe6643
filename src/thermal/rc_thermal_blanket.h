/*
 * rc_thermal_blanket.h -- multilayer insulation blankets of the thermal mode
 * (rc_thermal.h (Eq. H17); docs/theory.md 9.8, (Eqs. H17–H18)).  Internal to
 * src/thermal: the outer-face nodes of blanket facets, their pattern entries
 * and their terms of the residual (Eq. H8), the Jacobian (Eq. H9) and the KLU matrix.
 * Every function does nothing when th->nblanket = 0.
 */
#ifndef RC_THERMAL_BLANKET_H
#define RC_THERMAL_BLANKET_H

#include "rc_thermal_impl.h"

/* After the per-facet properties, the capacities and the unknowns of the
 * facets: checks the blanket parts (RC_ERR_INPUT at FILE:LINE of <blanket>:
 * a fixed temperature, a side that does not radiate, an outer face of
 * emissivity 0), numbers the outer nodes nuf + b, adds c_b A_f / 2 to the
 * inner capacities and sets nu = nuf + nblanket.  RC_ERR_NOMEM. */
RC_NODISCARD rc_status rc_thermal_blanket_setup(rc_thermal *th, rc_error *err);

/* Replace th->rowptr/col/nnz by the pattern with the blanket couplings. */
RC_NODISCARD rc_status rc_thermal_blanket_pattern(rc_thermal *th, rc_error *err);

/* bl_Qc from the constant loads per face (after constant_loads). */
void rc_thermal_blanket_loads(rc_thermal *th);

/* E[k_o] = eps_o sigma T_o^4 from th->Tout (after rc_thermal_emission). */
void rc_thermal_blanket_emission(const rc_thermal *th, double *E);

/* The blanket terms of (Eq. H8) at x, given th->dep of the current emission:
 * corrects r of the inner nodes and sets r of the outer nodes. */
void rc_thermal_blanket_residual(const rc_thermal *th, const double *x, double *r);

/* The outer faces' dE_k = 4 eps_o sigma T_o^3 v_o of (Eq. H9). */
void rc_thermal_blanket_jvp_emission(const rc_thermal *th, const double *x, const double *v,
                                     double *dE);

/* The blanket terms of (Eq. H9) given th->dep of dE. */
void rc_thermal_blanket_jvp(const rc_thermal *th, const double *x, const double *v, double *jv);

/* The blanket terms of the KLU matrix, added to val in th's pattern. */
void rc_thermal_blanket_matrix(const rc_thermal *th, const double *x, double *val);

/* RC_ERR_INPUT (FILE:LINE of <blanket>) when an outer node has no capacity. */
RC_NODISCARD rc_status rc_thermal_blanket_check_transient(const rc_thermal *th, rc_error *err);

void rc_thermal_blanket_free(rc_thermal *th);

#endif /* RC_THERMAL_BLANKET_H */
