/*
 * rc_thermal_blanket.c -- multilayer insulation blankets in the thermal mode
 * (rc_thermal.h (Eq. H17), docs/theory.md section 9.8).
 *
 * A facet f of a blanket part has two nodes: the inner node is the facet's
 * (unknown unknown[f] < nuf, as without blankets) and the outer node is
 * unknown nuf + b.  The facet arrays keep their meaning of "both faces of f":
 * a_f = (eps_in + eps_out) A_f (Eq. H1) and Q^c_f = the constant loads of both
 * faces; the functions here move the outer face's share -- its emission,
 * absorbed infrared and constant load -- from the inner node's balance to
 * the outer node's, and add the heat through the blanket
 *   Q^b = A_f [sigma eps* (T_f^4 - T_o^4) + h (T_f - T_o)]      (Eq. H17)
 * to both.  Scenes without blankets never reach this file (nblanket = 0),
 * so their arithmetic is unchanged.
 */
#include "rc_thermal_blanket.h"
#include "../core/rc_alloc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void rc_thermal_blanket_free(rc_thermal *th) {
  rc_free(th->blanket_of);
  rc_free(th->bl_facet);
  rc_free(th->bl_face);
  rc_free(th->bl_eps);
  rc_free(th->bl_h);
  rc_free(th->bl_a);
  rc_free(th->bl_Qc);
  rc_free(th->bl_cap);
  rc_free(th->Tout);
}

/* Refusals of a blanket part p (FILE:LINE of its <blanket>). */
static rc_status check_part(const rc_thermal *th, size_t p, rc_error *err) {
  rc_status status = RC_OK;
  const rc_scene *sc = th->scene;
  const rc_scene_part *pt = &sc->parts[p];
  const rc_mesh *m = th->mesh;
  const uint8_t *active = th->model->trace->active;
  if (!isnan(pt->temperature)) {
    RC_FAIL(RC_ERR_INPUT, sc->file, pt->blanket_line,
            "part '%s' is a blanket and has a fixed temperature: a blanket's faces take their own "
            "temperatures; remove one of them",
            pt->name);
  }
  for (size_t f = m->part_first[p]; f < m->part_first[p + 1]; f++) {
    if (!(m->area[f] > 0.0)) {
      continue;
    }
    size_t kin = 2 * f + (pt->blanket_inner == RC_SIDE_BACK), kout = kin ^ 1;
    if (!active[kin] || !active[kout]) {
      RC_FAIL(RC_ERR_INPUT, sc->file, pt->blanket_line,
              "part '%s' is a blanket: both its sides must radiate (sides=\"both\")", pt->name);
    }
    if (!(th->emis[kout] > 0.0)) {
      RC_FAIL(RC_ERR_INPUT, sc->file, pt->blanket_line,
              "part '%s' is a blanket: its outer face (the %s) must have an emissivity > 0, or "
              "the heat through the blanket cannot leave",
              pt->name, pt->blanket_inner == RC_SIDE_BACK ? "front" : "back");
    }
  }
cleanup:
  return status;
}

rc_status rc_thermal_blanket_setup(rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  const rc_scene *sc = th->scene;
  const rc_mesh *m = th->mesh;
  th->nuf = th->nu;
  size_t nb = 0;
  for (size_t p = 0; p < th->npart; p++) {
    if (sc->parts[p].blanket_inner == 0) {
      continue;
    }
    RC_TRY(check_part(th, p, err));
    for (size_t f = m->part_first[p]; f < m->part_first[p + 1]; f++) {
      nb += m->area[f] > 0.0;
    }
  }
  if (nb == 0) {
    goto cleanup;
  }
  size_t n = th->nfacet;
  th->blanket_of = rc_malloc(n * sizeof *th->blanket_of);
  th->bl_facet = rc_malloc(nb * sizeof *th->bl_facet);
  th->bl_face = rc_malloc(nb * sizeof *th->bl_face);
  th->bl_eps = rc_malloc(nb * sizeof(double));
  th->bl_h = rc_malloc(nb * sizeof(double));
  th->bl_a = rc_malloc(nb * sizeof(double));
  th->bl_Qc = rc_calloc(nb, sizeof(double));
  th->bl_cap = rc_malloc(nb * sizeof(double));
  th->Tout = rc_calloc(nb, sizeof(double));
  size_t *fo = rc_realloc(th->facet_of, (th->nuf + nb) * sizeof *fo);
  if (fo) {
    th->facet_of = fo;
  }
  int ok = th->blanket_of && th->bl_facet && th->bl_face && th->bl_eps && th->bl_h && th->bl_a &&
           th->bl_Qc && th->bl_cap && th->Tout && fo;
  RC_CHECK_ALLOC(ok ? fo : NULL,
                 n * sizeof *th->blanket_of +
                     nb * (sizeof *th->bl_facet + sizeof *th->bl_face + 7 * sizeof(double)) +
                     (th->nuf + nb) * sizeof *fo);
  for (size_t f = 0; f < n; f++) {
    th->blanket_of[f] = -1;
  }
  for (size_t f = 0; f < n; f++) {
    const rc_scene_part *pt = &sc->parts[m->part[f]];
    if (pt->blanket_inner == 0 || !(m->area[f] > 0.0)) {
      continue;
    }
    size_t b = th->nblanket++;
    size_t kout = (2 * f + (pt->blanket_inner == RC_SIDE_BACK)) ^ 1;
    double A = m->area[f];
    th->blanket_of[f] = (int64_t)b;
    th->bl_facet[b] = f;
    th->bl_face[b] = kout;
    th->bl_eps[b] = pt->blanket_epsilon;
    th->bl_h[b] = pt->blanket_conductance;
    th->bl_a[b] = th->emis[kout] * A;
    th->bl_cap[b] = 0.5 * pt->blanket_capacity * A;
    th->cap[f] += 0.5 * pt->blanket_capacity * A;
    th->facet_of[th->nuf + b] = f;
  }
  th->nu = th->nuf + th->nblanket;
cleanup:
  return status;
}

/* The Jacobian pattern with the blanket couplings: row i < nuf gains the column
 * of its outer node (beyond every facet column, so rows stay sorted); row nuf + b
 * holds (unknown[f], nuf + b). */
rc_status rc_thermal_blanket_pattern(rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  int64_t *rp = NULL, *cl = NULL;
  if (th->nblanket == 0) {
    goto cleanup;
  }
  size_t nu = th->nu, nuf = th->nuf;
  rp = rc_malloc((nu + 1) * sizeof *rp);
  cl = rc_malloc((th->nnz + 3 * th->nblanket) * sizeof *cl);
  RC_CHECK_ALLOC(rp && cl ? rp : NULL, (nu + th->nnz + 3 * th->nblanket) * sizeof *rp);
  size_t w = 0;
  rp[0] = 0;
  for (size_t i = 0; i < nuf; i++) {
    for (int64_t p = th->rowptr[i]; p < th->rowptr[i + 1]; p++) {
      cl[w++] = th->col[p];
    }
    int64_t b = th->blanket_of[th->facet_of[i]];
    if (b >= 0) {
      cl[w++] = (int64_t)nuf + b;
    }
    rp[i + 1] = (int64_t)w;
  }
  for (size_t b = 0; b < th->nblanket; b++) {
    cl[w++] = th->unknown[th->bl_facet[b]];
    cl[w++] = (int64_t)(nuf + b);
    rp[nuf + b + 1] = (int64_t)w;
  }
  rc_free(th->rowptr);
  rc_free(th->col);
  th->rowptr = rp;
  th->col = cl;
  th->nnz = w;
  rp = cl = NULL;
cleanup:
  rc_free(rp);
  rc_free(cl);
  return status;
}

void rc_thermal_blanket_loads(rc_thermal *th) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t k = th->bl_face[b];
    th->bl_Qc[b] = th->sol_abs[k] + th->sink_abs[k];
  }
}

void rc_thermal_blanket_emission(const rc_thermal *th, double *E) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t k = th->bl_face[b];
    E[k] = th->emis[k] * SIGMA * pow4(th->Tout[b]);
  }
}

void rc_thermal_blanket_residual(const rc_thermal *th, const double *x, double *r) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t f = th->bl_facet[b], k = th->bl_face[b], i = (size_t)th->unknown[f], o = th->nuf + b;
    double Ti = x[i], To = x[o];
    /* the outer face's share of (Eq. H8) moves from the inner node to the outer one */
    double own = th->bl_Qc[b] + th->beta[k] * th->dep[k];
    double Q = rc_thermal_blanket_flow(th, b, Ti, To);
    r[i] += -own + SIGMA * th->bl_a[b] * pow4(Ti) - Q;
    r[o] = own - SIGMA * th->bl_a[b] * pow4(To) + Q;
  }
}

void rc_thermal_blanket_jvp_emission(const rc_thermal *th, const double *x, const double *v,
                                     double *dE) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t k = th->bl_face[b], o = th->nuf + b;
    dE[k] = th->emis[k] * 4.0 * SIGMA * x[o] * x[o] * x[o] * v[o];
  }
}

/* dQ^b/dT_f and -dQ^b/dT_o, W/K. */
static void flow_derivatives(const rc_thermal *th, size_t b, double Ti, double To, double *gi,
                             double *go) {
  double A = th->mesh->area[th->bl_facet[b]];
  *gi = A * (4.0 * SIGMA * th->bl_eps[b] * Ti * Ti * Ti + th->bl_h[b]);
  *go = A * (4.0 * SIGMA * th->bl_eps[b] * To * To * To + th->bl_h[b]);
}

void rc_thermal_blanket_jvp(const rc_thermal *th, const double *x, const double *v, double *jv) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t f = th->bl_facet[b], k = th->bl_face[b], i = (size_t)th->unknown[f], o = th->nuf + b;
    double Ti = x[i], To = x[o], gi, go;
    flow_derivatives(th, b, Ti, To, &gi, &go);
    double own = th->beta[k] * th->dep[k];
    double dQ = gi * v[i] - go * v[o];
    jv[i] += -own + 4.0 * SIGMA * th->bl_a[b] * Ti * Ti * Ti * v[i] - dQ;
    jv[o] = own - 4.0 * SIGMA * th->bl_a[b] * To * To * To * v[o] + dQ;
  }
}

/* The entry (i, j) of the pattern, or -1. */
static int64_t entry(const rc_thermal *th, size_t i, int64_t j) {
  for (int64_t p = th->rowptr[i]; p < th->rowptr[i + 1]; p++) {
    if (th->col[p] == j) {
      return p;
    }
  }
  return -1;
}

void rc_thermal_blanket_matrix(const rc_thermal *th, const double *x, double *val) {
  for (size_t b = 0; b < th->nblanket; b++) {
    size_t f = th->bl_facet[b], i = (size_t)th->unknown[f], o = th->nuf + b;
    double Ti = x[i], To = x[o], gi, go;
    flow_derivatives(th, b, Ti, To, &gi, &go);
    val[entry(th, i, (int64_t)i)] += 4.0 * SIGMA * th->bl_a[b] * Ti * Ti * Ti - gi;
    val[entry(th, i, (int64_t)o)] += go;
    val[entry(th, o, (int64_t)o)] += -4.0 * SIGMA * th->bl_a[b] * To * To * To - go;
    val[entry(th, o, (int64_t)i)] += gi;
  }
}

double rc_thermal_node_a(const rc_thermal *th, size_t i) {
  return i < th->nuf ? th->a[th->facet_of[i]] : th->bl_a[i - th->nuf];
}

void rc_thermal_gather(const rc_thermal *th, const double *T, double *x) {
  for (size_t i = 0; i < th->nuf; i++) {
    x[i] = T[th->facet_of[i]];
  }
  for (size_t b = 0; b < th->nblanket; b++) {
    x[th->nuf + b] = th->Tout[b] > 0.0 ? th->Tout[b] : T[th->bl_facet[b]];
  }
}

rc_status rc_thermal_blanket_check_transient(const rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  for (size_t b = 0; b < th->nblanket; b++) {
    if (!(th->bl_cap[b] > 0.0)) {
      const rc_scene_part *pt = &th->scene->parts[th->mesh->part[th->bl_facet[b]]];
      RC_FAIL(RC_ERR_INPUT, th->scene->file, pt->blanket_line,
              "part '%s' is a blanket without areal-capacity: a transient needs the heat "
              "capacity of its outer face (areal-capacity > 0 J/(m^2 K))",
              pt->name);
    }
  }
cleanup:
  return status;
}
