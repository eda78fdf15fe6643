/*
 * rc_thermal.c -- the thermal mode (see rc_thermal.h for the equations
 * (H1)-(H16), the node model and ownership; the steady state, (H10),
 * (H15), (H16), is in rc_thermal_steady.c).
 *
 * Layout: per-facet arrays (nfacet), per-face arrays (nface = 2 nfacet,
 * face 2f + s) and the unknowns (nu, facet_of / unknown maps).  The
 * radiosity factor is the model's: every residual costs one solve with the
 * current emissions (H1), every Jacobian-vector product one more (H9).
 * The constant loads (sunlight, sink) are traced and solved once at create.
 * Sums that are compared against each other (books, closures) use Neumaier
 * compensation, so that closures measure the model, not the summation.
 */
#include "rc_thermal_blanket.h"
#include "../core/rc_uf.h"
#include "../core/rc_alloc.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/rc_csv.h"
#include "../core/rc_io.h"
#include "../core/rc_ksum.h"
#include "../core/rc_num.h"
#include "../core/rc_signal.h"
#include "../trace/rc_embree.h"

/* Least emissivity-weighted mean escape fraction of a scene without fixed parts. */
#define RC_THERMAL_MIN_ESCAPE 1e-9

void rc_thermal_options_default(rc_thermal_options *opt) {
  memset(opt, 0, sizeof *opt);
  rc_conduct_options_default(&opt->conduct);
  rc_sundials_steady_options_default(&opt->steady);
  opt->steady.method = RC_SUNDIALS_NEWTON_KRYLOV;
  opt->steady.heat_tolerance = 1e-9;
  opt->steady.x_typical = 300.0;
  opt->steady.positive = 1;
  rc_sundials_transient_options_default(&opt->transient);
  opt->transient.method = RC_SUNDIALS_BDF_DIRECT;
  opt->sun_points = 4;
  opt->specular_sun = 1;
  opt->guess = 0.0;
  opt->exact_jvp = 1;
  opt->continuation = 1;
}

void rc_thermal_books_free(rc_thermal_books *b) {
  rc_force_result_free(&b->ir);
  rc_free(b->parts);
  rc_free(b->temperature);
  memset(b, 0, sizeof *b);
}

/* "facet j of part 'P' (mesh facet f)". */
void rc_thermal_facet_label(char *buf, size_t n, const rc_thermal *th, size_t f) {
  size_t p = th->mesh->part[f];
  snprintf(buf, n, "facet %zu of part '%s' (mesh facet %zu)", f - th->mesh->part_first[p],
           th->scene->parts[p].name, f);
}

long rc_thermal_part_line(const rc_thermal *th, size_t f) {
  return th->scene->parts[th->mesh->part[f]].line;
}

/* ------------------------------------------------------------ radiation */

/* D_k = sum_i A_i J_i F_ik over the active rows (Eq. 13) into dep (nface). */
void rc_thermal_deposits(const rc_thermal *th, const double *J, double *dep) {
  const rc_trace_channel *ch = th->ch;
  const uint8_t *active = th->model->trace->active;
  memset(dep, 0, th->nface * sizeof *dep);
  for (size_t i = 0; i < th->nface; i++) {
    if (!active[i] || J[i] == 0.0) {
      continue;
    }
    double P = th->mesh->area[i / 2] * J[i];
    for (size_t k = ch->row[i]; k < ch->row[i + 1]; k++) {
      dep[ch->col[k]] += P * ch->val[k];
    }
  }
}

/* Absorbed infrared of facet f from the deposits (H2). */
double rc_thermal_absorbed_ir(const rc_thermal *th, const double *dep, size_t f) {
  return th->beta[2 * f] * dep[2 * f] + th->beta[2 * f + 1] * dep[2 * f + 1];
}

/* E (nface) of (H1) for temperatures T (nfacet). */
void rc_thermal_emission(const rc_thermal *th, const double *T, double *E) {
  for (size_t k = 0; k < th->nface; k++) {
    E[k] = th->emis[k] > 0.0 ? th->emis[k] * SIGMA * pow4(T[k / 2]) : 0.0;
  }
  rc_thermal_blanket_emission(th, E); /* the outer faces of blankets (H17) */
}

/* ------------------------------------------------------------- create */

/* A part that is given a power (attribute, schedule or decay terms, at any
 * time) must have a facet of positive area to put it in: otherwise the
 * power would be dropped (0 W reported) and the part's temperature
 * undefined, so it is refused as emission mode refuses it. */
static rc_status check_powered_areas(const rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  const rc_scene *sc = th->scene;
  for (size_t p = 0; p < sc->nparts; p++) {
    const rc_part *pt = &sc->parts[p];
    int powered = !isnan(pt->power) && pt->power != 0.0;
    for (size_t k = 0; k < pt->nschedule; k++) {
      powered |= pt->schedule[k].power != 0.0;
    }
    for (size_t k = 0; k < pt->nterms; k++) {
      powered |= pt->terms[k].power != 0.0;
    }
    if (powered && isnan(pt->temperature) && !(th->part_area[p] > 0.0)) {
      RC_FAIL(RC_ERR_INPUT, sc->file, pt->power_line > 0 ? pt->power_line : pt->line,
              "part '%s' has a power but no face that radiates: every facet has zero area",
              pt->name);
    }
  }
cleanup:
  return status;
}

/*
 * Every free facet must be able to lose heat: its conduction component
 * (free facets joined by G > 0) must hold a facet that radiates (a_f > 0) or
 * conducts to a fixed facet; and unless some part is fixed, some radiating
 * face must see space (escape > 0), or heat has nowhere to go.
 */
static rc_status check_heat_paths(const rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  size_t n = th->nfacet;
  size_t *parent = NULL;
  unsigned char *anchored = NULL;
  parent = rc_malloc((n ? n : 1) * sizeof *parent);
  anchored = rc_calloc(n ? n : 1, 1);
  RC_CHECK_ALLOC(parent && anchored ? parent : NULL, n * (sizeof *parent + 1));
  for (size_t f = 0; f < n; f++) {
    parent[f] = f;
  }
  const rc_conduct_matrix *G = th->G;
  for (size_t f = 0; f < n; f++) {
    if (th->unknown[f] < 0) {
      continue;
    }
    for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1]; p++) {
      size_t g = (size_t)G->col[p];
      if (th->unknown[g] >= 0 && G->val[p] > 0.0) {
        size_t a = rc_uf_find(parent, f), b = rc_uf_find(parent, g);
        if (a != b) {
          parent[a > b ? a : b] = a > b ? b : a;
        }
      }
    }
  }
  for (size_t f = 0; f < n; f++) {
    if (th->unknown[f] < 0) {
      continue;
    }
    int anchor = th->a[f] > 0.0;
    for (int64_t p = G->rowptr[f]; p < G->rowptr[f + 1] && !anchor; p++) {
      anchor = th->unknown[G->col[p]] < 0 && th->mesh->area[G->col[p]] > 0.0 && G->val[p] > 0.0;
    }
    if (anchor) {
      anchored[rc_uf_find(parent, f)] = 1;
    }
  }
  for (size_t f = 0; f < n; f++) {
    if (th->unknown[f] >= 0 && !anchored[rc_uf_find(parent, f)]) {
      char fl[400];
      rc_thermal_facet_label(fl, sizeof fl, th, f);
      RC_FAIL(RC_ERR_INPUT, th->scene->file, rc_thermal_part_line(th, f),
              "%s can lose no heat: neither it nor any facet it conducts to radiates (sides, "
              "emissivity) or has a fixed temperature; give the part radiating sides, a "
              "temperature, a conductivity and thickness, or a <conductor>",
              fl);
    }
  }
  /* somewhere for the heat to go: the emissivity-weighted mean escape fraction of the
   * radiating faces above RC_THERMAL_MIN_ESCAPE (a closed enclosure leaks only rounding
   * and seams; with escape e the temperatures scale as e^(-1/4), and no steady state
   * exists at e = 0) */
  int fixed = 0;
  double esc = 0.0, emis = 0.0;
  for (size_t f = 0; f < n; f++) {
    fixed |= th->unknown[f] < 0 && th->mesh->area[f] > 0.0;
  }
  for (size_t k = 0; k < th->nface; k++) {
    esc += th->emis[k] * th->mesh->area[k / 2] * th->ch->escape[k];
    emis += th->emis[k] * th->mesh->area[k / 2];
  }
  if (!fixed && th->nu > 0 && !(esc > RC_THERMAL_MIN_ESCAPE * emis)) {
    RC_FAIL(RC_ERR_INPUT, th->scene->file, th->scene->parts[0].line,
            "no heat can leave the scene: no radiating face sees space (the mean escape "
            "fraction of the radiating faces is %.3g, at most %g) and no part has a fixed "
            "temperature",
            emis > 0.0 ? esc / emis : 0.0, RC_THERMAL_MIN_ESCAPE);
  }
cleanup:
  rc_free(parent);
  rc_free(anchored);
  return status;
}

/* Solar optics of face k (H4): absorptance, diffuse and specular solar
 * reflectance. */
static void sun_optics(const rc_thermal *th, size_t k, double *alpha, double *rd, double *rs) {
  const rc_mesh *m = th->mesh;
  size_t mat = (k & 1) ? m->mat_back[k / 2] : m->mat_front[k / 2];
  const rc_material *mt = &th->scene->materials[mat];
  double a = mt->solar_absorptance;
  double d = th->model->optics.diffuse[k], s = th->model->optics.specular[k];
  *alpha = a;
  if (d + s > 0.0) {
    *rd = (1.0 - a) * d / (d + s);
    *rs = (1.0 - a) * s / (d + s);
  } else {
    *rd = 1.0 - a;
    *rs = 0.0;
  }
}

/* Sub-triangle centroid p (0 <= p < m^2) of the m-fold subdivision, in
 * barycentric (u, v) of (v1 - v0, v2 - v0): first the m(m+1)/2 upright
 * sub-triangles, then the m(m-1)/2 inverted ones. */
static void subpoint(int m, int p, double *u, double *v) {
  int up = m * (m + 1) / 2;
  int idx = p < up ? p : p - up;
  int row = 0;
  int width = p < up ? m : m - 1; /* sub-triangles in row 0 */
  while (idx >= width - row) {
    idx -= width - row;
    row++;
  }
  double i = (double)idx, j = (double)row, md = (double)m;
  if (p < up) {
    *u = (3.0 * i + 1.0) / (3.0 * md);
    *v = (3.0 * j + 1.0) / (3.0 * md);
  } else {
    *u = (3.0 * i + 2.0) / (3.0 * md);
    *v = (3.0 * j + 2.0) / (3.0 * md);
  }
}

/* Per-ray bookkeeping of the sun pass. */
typedef struct sunray {
  size_t facet;
  size_t face;
  double x[3]; /* the sample point */
  double org[3];
  double power; /* W of the beam at this point */
} sunray;

#define SUN_CHUNK 65536

/* Mirror direction of the beam at a lit point: r = -s + 2 (n_k . s) n_k (H5). */
static rc_vec3 bounce_dir(const rc_mesh *m, const sunray *si, rc_vec3 s) {
  rc_vec3 n = rc_v3_load(m->normal + 3 * si->facet);
  rc_vec3 nk = (si->face & 1) ? rc_v3_scale(n, -1.0) : n;
  return rc_v3_normalize(rc_v3_add(rc_v3_scale(s, -1.0), rc_v3_scale(nk, 2.0 * rc_v3_dot(nk, s))));
}

/* Deliver solar momentum f (N) at point x to part q. */
static void sun_push(size_t q, const double *x, rc_vec3 f, rc_ksum *pf) {
  rc_vec3 mo = rc_v3_cross(rc_v3_load(x), f);
  rc_ksum_add(&pf[6 * q + 0], f.x);
  rc_ksum_add(&pf[6 * q + 1], f.y);
  rc_ksum_add(&pf[6 * q + 2], f.z);
  rc_ksum_add(&pf[6 * q + 3], mo.x);
  rc_ksum_add(&pf[6 * q + 4], mo.y);
  rc_ksum_add(&pf[6 * q + 5], mo.z);
}

/*
 * Trace the sunlight (H3)-(H5): fills sol_abs with what is absorbed directly
 * or after the specular bounce, E_sun with the diffuse reflection (W per
 * face for now), the incident power per part, and the momentum of the
 * beam (pf: 6 per part, force and moment about the origin; fesc: the
 * momentum carried away by escaping bounces, and esc: their power).
 */
static rc_status sun_trace(rc_thermal *th, rc_ksum *pf, rc_ksum *fesc, rc_ksum *esc, rc_ksum *inc,
                           rc_error *err) {
  rc_status status = RC_OK;
  const rc_scene *sc = th->scene;
  const rc_mesh *m = th->mesh;
  const uint8_t *active = th->model->trace->active;
  rc_embree *bvh = NULL;
  rc_embree_ray *rays = NULL;
  sunray *info = NULL;
  size_t *bounce = NULL;
  if (!sc->has_sun || !(sc->sun_flux > 0.0)) {
    goto cleanup;
  }
  rc_vec3 s = rc_v3_normalize(sc->sun_direction);
  double S = sc->sun_flux, c = RC_SPEED_OF_LIGHT;
  int msub = th->opt.sun_points;
  size_t npt = (size_t)msub * (size_t)msub;
  double off = th->model->opt.trace.offset_epsilon * rc_mesh_size(m);
  RC_TRY(rc_embree_create(&bvh, m, th->model->opt.trace.threads, err));
  rays = rc_malloc(SUN_CHUNK * sizeof *rays);
  info = rc_malloc(SUN_CHUNK * sizeof *info);
  bounce = rc_malloc(SUN_CHUNK * sizeof *bounce);
  RC_CHECK_ALLOC(rays && info && bounce ? rays : NULL, SUN_CHUNK * (sizeof *rays + sizeof *info));
  size_t f = 0;
  while (f < m->nfacet) {
    /* fill a chunk with the sample points of whole facets */
    size_t nr = 0;
    for (; f < m->nfacet && nr + npt <= SUN_CHUNK; f++) {
      rc_vec3 n = rc_v3_load(m->normal + 3 * f);
      double cs = rc_v3_dot(n, s);
      if (!(m->area[f] > 0.0) || cs == 0.0) {
        continue;
      }
      size_t face = cs > 0.0 ? 2 * f : 2 * f + 1;
      rc_vec3 nk = cs > 0.0 ? n : rc_v3_scale(n, -1.0);
      rc_vec3 v0 = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f]);
      rc_vec3 e1 = rc_v3_sub(rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 1]), v0);
      rc_vec3 e2 = rc_v3_sub(rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + 2]), v0);
      double w = S * fabs(cs) * m->area[f] / (double)npt;
      for (size_t p = 0; p < npt; p++) {
        double u, v;
        subpoint(msub, (int)p, &u, &v);
        rc_vec3 x = rc_v3_add(v0, rc_v3_add(rc_v3_scale(e1, u), rc_v3_scale(e2, v)));
        rc_vec3 o = rc_v3_add(x, rc_v3_scale(nk, off));
        sunray *si = &info[nr];
        si->facet = f;
        si->face = face;
        rc_v3_store(si->x, x);
        rc_v3_store(si->org, o);
        si->power = w;
        rc_embree_ray *r = &rays[nr];
        r->org[0] = (float)o.x;
        r->org[1] = (float)o.y;
        r->org[2] = (float)o.z;
        r->dir[0] = (float)s.x;
        r->dir[1] = (float)s.y;
        r->dir[2] = (float)s.z;
        r->tnear = 0.0f;
        r->tfar = INFINITY;
        nr++;
      }
    }
    if (nr == 0) {
      continue;
    }
    rc_embree_intersect(bvh, rays, nr, RC_EMBREE_SINGLE);
    RC_TRY(rc_embree_check(bvh, err));
    th->shadow_rays += nr;
    /* lit points: the beam's momentum, absorption and reflection */
    size_t nb = 0;
    for (size_t i = 0; i < nr; i++) {
      const sunray *si = &info[i];
      if (rays[i].facet != RC_EMBREE_MISS && rays[i].facet != si->facet) {
        continue; /* shadowed (a hit on the facet itself is rounding: lit) */
      }
      size_t k = si->face, q = m->part[si->facet];
      double P = si->power;
      rc_ksum_add(&inc[q], P);
      sun_push(q, si->x, rc_v3_scale(s, -P / c), pf);
      if (!active[k]) {
        th->sol_abs[k] += P; /* inactive faces absorb everything (H4) */
        continue;
      }
      double alpha, rd, rs;
      sun_optics(th, k, &alpha, &rd, &rs);
      th->sol_abs[k] += alpha * P;
      if (th->opt.specular_sun && rs > 0.0) {
        th->E_sun[k] += rd * P;
        bounce[nb++] = i;
      } else {
        th->E_sun[k] += (rd + rs) * P;
      }
    }
    /* the first specular bounce (H5) */
    for (size_t b = 0; b < nb; b++) {
      const sunray *si = &info[bounce[b]];
      rc_vec3 r = bounce_dir(m, si, s);
      rc_embree_ray *ry = &rays[b];
      ry->org[0] = (float)si->org[0];
      ry->org[1] = (float)si->org[1];
      ry->org[2] = (float)si->org[2];
      ry->dir[0] = (float)r.x;
      ry->dir[1] = (float)r.y;
      ry->dir[2] = (float)r.z;
      ry->tnear = 0.0f;
      ry->tfar = INFINITY;
    }
    if (nb > 0) {
      rc_embree_intersect(bvh, rays, nb, RC_EMBREE_SINGLE);
      RC_TRY(rc_embree_check(bvh, err));
      th->shadow_rays += nb;
    }
    for (size_t b = 0; b < nb; b++) {
      const sunray *si = &info[bounce[b]];
      size_t k = si->face, q = m->part[si->facet];
      double alpha, rd, rs;
      sun_optics(th, k, &alpha, &rd, &rs);
      double P = rs * si->power;
      rc_vec3 r = bounce_dir(m, si, s);
      double rv[3] = {r.x, r.y, r.z};
      /* recoil of the reflection on the lit part */
      sun_push(q, si->x, rc_v3_scale(r, -P / c), pf);
      uint32_t g = rays[b].facet;
      if (g == RC_EMBREE_MISS || g == si->facet) {
        rc_ksum_add(esc, P);
        for (int d = 0; d < 3; d++) {
          rc_ksum_add(&fesc[d], -P * rv[d] / c);
        }
        continue;
      }
      rc_vec3 ng = rc_v3_load(m->normal + 3 * (size_t)g);
      size_t j = rc_v3_dot(r, ng) < 0.0 ? 2 * (size_t)g : 2 * (size_t)g + 1;
      double xh[3];
      for (int d = 0; d < 3; d++) {
        xh[d] = si->org[d] + (double)rays[b].t * rv[d];
      }
      sun_push(m->part[g], xh, rc_v3_scale(r, P / c), pf);
      if (!active[j]) {
        th->sol_abs[j] += P;
        continue;
      }
      double aj, rdj, rsj;
      sun_optics(th, j, &aj, &rdj, &rsj);
      th->sol_abs[j] += aj * P;
      th->E_sun[j] += (1.0 - aj) * P; /* later bounces folded into the diffuse part */
    }
  }
cleanup:
  rc_embree_destroy(&bvh);
  rc_free(rays);
  rc_free(info);
  rc_free(bounce);
  return status;
}

/*
 * The constant loads: sunlight (traced), sink (H7), one radiosity solve of
 * their diffuse parts, and the solar books (H12).
 */
static rc_status constant_loads(rc_thermal *th, rc_error *err) {
  rc_status status = RC_OK;
  const rc_mesh *m = th->mesh;
  size_t nface = th->nface, npart = th->npart;
  double *E2 = NULL, *J2 = NULL;
  rc_ksum *pf = NULL, *inc = NULL;
  rc_force_result fr;
  memset(&fr, 0, sizeof fr);
  pf = rc_calloc(6 * (npart ? npart : 1), sizeof *pf);
  inc = rc_calloc(npart ? npart : 1, sizeof *inc);
  E2 = rc_calloc(2 * nface, sizeof *E2);
  J2 = rc_calloc(2 * nface, sizeof *J2);
  RC_CHECK_ALLOC(pf && inc && E2 && J2 ? E2 : NULL, 32 * nface + 64 * npart);
  rc_ksum fesc[3] = {{0, 0}, {0, 0}, {0, 0}}, esc = {0, 0};
  RC_TRY(sun_trace(th, pf, fesc, &esc, inc, err));
  /* E_sun: W per face so far -> W/m^2 */
  for (size_t k = 0; k < nface; k++) {
    th->E_sun[k] = th->E_sun[k] > 0.0 ? th->E_sun[k] / m->area[k / 2] : 0.0;
  }
  /* sink (H7) */
  double Ts4 = SIGMA * pow4(th->scene->sink_temperature);
  const uint8_t *active = th->model->trace->active;
  for (size_t k = 0; k < nface; k++) {
    if (!active[k]) {
      continue;
    }
    double esck = th->ch->escape[k];
    th->sink_abs[k] = th->emis[k] * Ts4 * m->area[k / 2] * esck;
    th->E_sink[k] = th->model->optics.diffuse[k] * Ts4 * esck;
  }
  memcpy(E2, th->E_sun, nface * sizeof *E2);
  memcpy(E2 + nface, th->E_sink, nface * sizeof *E2);
  RC_TRY(rc_radiosity_solve(th->rad, J2, E2, 2, err));
  /* absorbed diffuse sunlight and the solar books of the diffuse part */
  const double *com = &th->scene->center_of_mass.x;
  RC_TRY(rc_force_compute(&fr, m, th->model->trace, th->which, &th->model->optics, E2, J2, com, 1,
                          err));
  for (size_t k = 0; k < nface; k++) {
    th->sol_abs[k] += fr.absorbed_flux[k] * m->area[k / 2];
  }
  rc_thermal_deposits(th, J2 + nface, th->dep);
  for (size_t k = 0; k < nface; k++) {
    th->sink_abs[k] += th->beta[k] * th->dep[k];
  }
  for (size_t f = 0; f < th->nfacet; f++) {
    th->Qc[f] =
        th->sol_abs[2 * f] + th->sol_abs[2 * f + 1] + th->sink_abs[2 * f] + th->sink_abs[2 * f + 1];
  }
  rc_thermal_blanket_loads(th);
  /* solar books */
  rc_thermal_solar *so = &th->solar;
  rc_ksum tinc = {0, 0}, tabs = {0, 0};
  double fsum[3] = {0, 0, 0}, msum[3] = {0, 0, 0};
  for (size_t q = 0; q < npart; q++) {
    rc_ksum_add(&tinc, rc_ksum_value(&inc[q]));
    so->part_incident[q] = rc_ksum_value(&inc[q]);
    for (int d = 0; d < 3; d++) {
      /* beam and bounce + the diffuse part (Eq. 17; torque already about the CoM) */
      double f = rc_ksum_value(&pf[6 * q + (size_t)d]) + fr.parts[q].force[d];
      so->part_force[3 * q + (size_t)d] = f;
      fsum[d] += f;
    }
    double mo[3] = {rc_ksum_value(&pf[6 * q + 3]), rc_ksum_value(&pf[6 * q + 4]),
                    rc_ksum_value(&pf[6 * q + 5])};
    double fb[3] = {rc_ksum_value(&pf[6 * q]), rc_ksum_value(&pf[6 * q + 1]),
                    rc_ksum_value(&pf[6 * q + 2])};
    rc_vec3 lever = rc_v3_cross(rc_v3_load(com), rc_v3_load(fb));
    double lv[3] = {lever.x, lever.y, lever.z};
    for (int d = 0; d < 3; d++) {
      double t = mo[d] - lv[d] + fr.parts[q].torque[d];
      so->part_torque[3 * q + (size_t)d] = t;
      msum[d] += t;
    }
  }
  for (size_t k = 0; k < nface; k++) {
    size_t q = m->part[k / 2];
    rc_ksum_add(&tabs, th->sol_abs[k]);
    so->part_absorbed[q] += th->sol_abs[k];
  }
  so->incident = rc_ksum_value(&tinc);
  so->absorbed = rc_ksum_value(&tabs);
  so->escaped = rc_ksum_value(&esc) + fr.escaped;
  /* net: incident momentum - escaping bounces + the diffuse escape (Eq. 16) */
  double dev = 0.0;
  rc_vec3 sd = rc_v3_normalize(th->scene->sun_direction);
  double sv[3] = {sd.x, sd.y, sd.z};
  for (int d = 0; d < 3; d++) {
    so->force[d] =
        -so->incident * sv[d] / RC_SPEED_OF_LIGHT + rc_ksum_value(&fesc[d]) + fr.force[d];
    so->force_sum[d] = fsum[d];
    so->torque[d] = msum[d];
    dev += (so->force[d] - fsum[d]) * (so->force[d] - fsum[d]);
  }
  if (so->incident > 0.0) {
    so->closure_energy = fabs(so->incident - so->absorbed - so->escaped) / so->incident;
    so->closure_momentum = sqrt(dev) / (so->incident / RC_SPEED_OF_LIGHT);
  }
cleanup:
  rc_force_result_free(&fr);
  rc_free(pf);
  rc_free(inc);
  rc_free(E2);
  rc_free(J2);
  return status;
}

rc_status rc_thermal_create(rc_thermal **out, rc_model *model, const rc_thermal_options *opt,
                            rc_error *err) {
  rc_status status = RC_OK;
  rc_thermal *th = NULL;
  rc_conduct_coupling *cp = NULL;
  *out = NULL;
  th = rc_calloc(1, sizeof *th);
  RC_CHECK_ALLOC(th, sizeof *th);
  if (opt) {
    th->opt = *opt;
  } else {
    rc_thermal_options_default(&th->opt);
  }
  if (th->opt.sun_points < 1 || th->opt.sun_points > 64) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "thermal: solar subdivision %d out of range [1, 64]",
            th->opt.sun_points);
  }
  if (!(th->opt.guess >= 0.0) || !isfinite(th->opt.guess)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "thermal: initial guess %g K must be >= 0 (0: automatic)",
            th->opt.guess);
  }
  th->model = model;
  th->scene = model->scene;
  th->mesh = model->mesh;
  RC_TRY(rc_model_radiosity(model, RC_TRACE_SPECULAR, err));
  th->which = model->trace->nchannel > 1 ? RC_TRACE_SPECULAR : RC_TRACE_DIRECT;
  th->rad = model->rad[th->which];
  th->ch = rc_trace_channel_get(model->trace, th->which);
  const rc_scene *sc = th->scene;
  const rc_mesh *m = th->mesh;
  size_t n = m->nfacet, nface = 2 * n, npart = sc->nparts;
  th->nfacet = n;
  th->nface = nface;
  th->npart = npart;
  size_t nn = n ? n : 1, nf2 = nface ? nface : 1, np1 = npart ? npart : 1;
  th->unknown = rc_malloc(nn * sizeof *th->unknown);
  th->facet_of = rc_malloc(nn * sizeof *th->facet_of);
  th->T = rc_calloc(nn, sizeof *th->T);
  th->emis = rc_calloc(nf2, sizeof *th->emis);
  th->beta = rc_calloc(nf2, sizeof *th->beta);
  th->a = rc_calloc(nn, sizeof *th->a);
  th->part_area = rc_calloc(np1, sizeof *th->part_area);
  th->thickness = rc_calloc(nn, sizeof(double));
  th->conductivity = rc_calloc(nn, sizeof(double));
  th->density = rc_calloc(nn, sizeof(double));
  th->specific_heat = rc_calloc(nn, sizeof(double));
  th->cap = rc_calloc(nn, sizeof(double));
  th->sol_abs = rc_calloc(nf2, sizeof(double));
  th->sink_abs = rc_calloc(nf2, sizeof(double));
  th->E_sun = rc_calloc(nf2, sizeof(double));
  th->E_sink = rc_calloc(nf2, sizeof(double));
  th->Qc = rc_calloc(nn, sizeof(double));
  th->P = rc_calloc(nn, sizeof(double));
  th->E = rc_calloc(nf2, sizeof(double));
  th->J = rc_calloc(nf2, sizeof(double));
  th->dep = rc_calloc(nf2, sizeof(double));
  th->q = rc_calloc(nn, sizeof(double));
  th->vs = rc_calloc(nn, sizeof(double));
  th->part_names = rc_calloc(np1, sizeof *th->part_names);
  th->solar.part_force = rc_calloc(3 * np1, sizeof(double));
  th->solar.part_torque = rc_calloc(3 * np1, sizeof(double));
  th->solar.part_incident = rc_calloc(np1, sizeof(double));
  th->solar.part_absorbed = rc_calloc(np1, sizeof(double));
  int ok = th->unknown && th->facet_of && th->T && th->emis && th->beta && th->a && th->part_area &&
           th->thickness && th->conductivity && th->density && th->specific_heat && th->cap &&
           th->sol_abs && th->sink_abs && th->E_sun && th->E_sink && th->Qc && th->P && th->E &&
           th->J && th->dep && th->q && th->vs && th->part_names && th->solar.part_force &&
           th->solar.part_torque && th->solar.part_incident && th->solar.part_absorbed;
  RC_CHECK_ALLOC(ok ? th : NULL, 30 * nface * sizeof(double));
  for (size_t p = 0; p < npart; p++) {
    th->part_names[p] = sc->parts[p].name;
  }
  /* per-facet properties and unknowns */
  const uint8_t *active = model->trace->active;
  for (size_t f = 0; f < n; f++) {
    const rc_part *pt = &sc->parts[m->part[f]];
    const rc_material *mt = &sc->materials[pt->material];
    double t = !isnan(pt->thickness) ? pt->thickness : (!isnan(mt->thickness) ? mt->thickness : 0);
    th->thickness[f] = t;
    th->conductivity[f] = isnan(mt->conductivity) ? 0.0 : mt->conductivity;
    th->density[f] = isnan(mt->density) ? 0.0 : mt->density;
    th->specific_heat[f] = isnan(mt->specific_heat) ? 0.0 : mt->specific_heat;
    int fixed = !isnan(pt->temperature);
    if (m->area[f] > 0.0) {
      th->part_area[m->part[f]] += m->area[f];
    }
    if (fixed || !(m->area[f] > 0.0)) {
      th->unknown[f] = -1;
      th->T[f] = fixed ? pt->temperature : 0.0;
    } else {
      th->facet_of[th->nu] = f;
      th->unknown[f] = (int64_t)th->nu++;
    }
    for (int s = 0; s < 2; s++) {
      size_t k = 2 * f + (size_t)s;
      double eps = model->optics.emissivity[k], w = 1.0 - model->optics.specular[k];
      th->emis[k] = active[k] ? eps : 0.0;
      th->beta[k] = active[k] && w > 0.0 ? eps / w : 1.0;
      th->a[f] += th->emis[k] * m->area[f];
    }
  }
  RC_TRY(rc_conduct_capacitance(m, th->thickness, th->density, th->specific_heat, th->part_names,
                                th->cap, err));
  RC_TRY(rc_thermal_blanket_setup(th, err));
  /* conduction network, <conductor>s as couplings (T4) */
  if (sc->nconductors > 0) {
    cp = rc_malloc(sc->nconductors * sizeof *cp);
    RC_CHECK_ALLOC(cp, sc->nconductors * sizeof *cp);
    for (size_t i = 0; i < sc->nconductors; i++) {
      cp[i].part_a = sc->conductors[i].from;
      cp[i].part_b = sc->conductors[i].to;
      cp[i].conductance = sc->conductors[i].conductance;
    }
  }
  for (size_t i = 0; i < sc->nconductors; i++) {
    const rc_conductor *cd = &sc->conductors[i];
    size_t bad = !(th->part_area[cd->from] > 0.0) ? cd->from : cd->to;
    if (!(th->part_area[cd->from] > 0.0) || !(th->part_area[cd->to] > 0.0)) {
      RC_FAIL(RC_ERR_INPUT, sc->file, cd->line,
              "<conductor> from '%s' to '%s': part '%s' has no facet of positive area",
              sc->parts[cd->from].name, sc->parts[cd->to].name, sc->parts[bad].name);
    }
  }
  RC_TRY(rc_conduct_build(&th->G, m, th->thickness, th->conductivity, cp, sc->nconductors,
                          th->part_names, &th->opt.conduct, err));
  RC_TRY(rc_conduct_pattern(th->G, th->unknown, th->nuf, &th->rowptr, &th->col, err));
  th->nnz = (size_t)th->rowptr[th->nuf];
  RC_TRY(rc_thermal_blanket_pattern(th, err));
  RC_TRY(check_powered_areas(th, err));
  RC_TRY(check_heat_paths(th, err));
  RC_TRY(constant_loads(th, err));
  rc_thermal_set_time(th, th->scene->epoch); /* steady solves take the scene's epoch */
  /* degenerate and free facets start at the guess */
  *out = th;
  th = NULL;
cleanup:
  rc_free(cp);
  rc_thermal_destroy(&th);
  return status;
}

void rc_thermal_destroy(rc_thermal **thp) {
  if (thp == NULL || *thp == NULL) {
    return;
  }
  rc_thermal *th = *thp;
  rc_sundials_steady_destroy(&th->steady);
  rc_sundials_steady_destroy(&th->ptc);
  rc_free(th->ptc_cap);
  rc_free(th->ptc_prev);
  rc_sundials_transient_destroy(&th->transient);
  rc_conduct_destroy(&th->G);
  rc_free(th->rowptr);
  rc_free(th->col);
  rc_free(th->unknown);
  rc_free(th->facet_of);
  rc_free(th->T);
  rc_free(th->emis);
  rc_free(th->beta);
  rc_free(th->a);
  rc_free(th->part_area);
  rc_free(th->thickness);
  rc_free(th->conductivity);
  rc_free(th->density);
  rc_free(th->specific_heat);
  rc_free(th->cap);
  rc_free(th->sol_abs);
  rc_free(th->sink_abs);
  rc_free(th->E_sun);
  rc_free(th->E_sink);
  rc_free(th->Qc);
  rc_free(th->P);
  rc_free(th->E);
  rc_free(th->J);
  rc_free(th->dep);
  rc_free(th->q);
  rc_free(th->vs);
  rc_free(th->part_names);
  rc_free(th->solar.part_force);
  rc_free(th->solar.part_torque);
  rc_free(th->solar.part_incident);
  rc_free(th->solar.part_absorbed);
  rc_thermal_blanket_free(th);
  rc_free(th);
  *thp = NULL;
}

void rc_thermal_set_time(rc_thermal *th, double t) {
  th->time = t;
  const rc_scene *sc = th->scene;
  const rc_mesh *m = th->mesh;
  for (size_t p = 0; p < th->npart; p++) {
    const rc_part *pt = &sc->parts[p];
    double W = isnan(pt->temperature) && th->part_area[p] > 0.0 ? rc_part_power_at(pt, t) : 0.0;
    for (size_t f = m->part_first[p]; f < m->part_first[p + 1]; f++) {
      th->P[f] = W != 0.0 && m->area[f] > 0.0 ? W * m->area[f] / th->part_area[p] : 0.0;
    }
  }
}

/* ------------------------------------------------------------ residual */

void rc_thermal_scatter(rc_thermal *th, const double *x) {
  for (size_t i = 0; i < th->nuf; i++) {
    th->T[th->facet_of[i]] = x[i];
  }
  for (size_t b = 0; b < th->nblanket; b++) {
    th->Tout[b] = x[th->nuf + b];
  }
}

rc_status rc_thermal_residual(rc_thermal *th, const double *x, double *r, rc_error *err) {
  rc_status status = RC_OK;
  rc_thermal_scatter(th, x);
  rc_thermal_emission(th, th->T, th->E);
  RC_TRY(rc_radiosity_solve(th->rad, th->J, th->E, 1, err));
  rc_thermal_deposits(th, th->J, th->dep);
  rc_conduct_flow(th->G, th->T, th->q);
  for (size_t i = 0; i < th->nuf; i++) {
    size_t f = th->facet_of[i];
    double T = x[i];
    r[i] = th->P[f] + th->Qc[f] + rc_thermal_absorbed_ir(th, th->dep, f) -
           SIGMA * th->a[f] * pow4(T) + th->q[f];
  }
  rc_thermal_blanket_residual(th, x, r);
cleanup:
  return status;
}

rc_status rc_thermal_jvp(rc_thermal *th, const double *x, const double *v, double *jv,
                         rc_error *err) {
  rc_status status = RC_OK;
  memset(th->vs, 0, th->nfacet * sizeof *th->vs);
  for (size_t i = 0; i < th->nuf; i++) {
    th->vs[th->facet_of[i]] = v[i];
  }
  /* dE_k = 4 eps_k sigma T_f^3 v_f (v = 0 on fixed nodes) */
  memset(th->E, 0, th->nface * sizeof *th->E);
  for (size_t i = 0; i < th->nuf; i++) {
    size_t f = th->facet_of[i];
    double d = 4.0 * SIGMA * x[i] * x[i] * x[i] * v[i];
    th->E[2 * f] = th->emis[2 * f] * d;
    th->E[2 * f + 1] = th->emis[2 * f + 1] * d;
  }
  rc_thermal_blanket_jvp_emission(th, x, v, th->E);
  RC_TRY(rc_radiosity_solve(th->rad, th->J, th->E, 1, err));
  rc_thermal_deposits(th, th->J, th->dep);
  rc_conduct_flow(th->G, th->vs, th->q);
  for (size_t i = 0; i < th->nuf; i++) {
    size_t f = th->facet_of[i];
    jv[i] = rc_thermal_absorbed_ir(th, th->dep, f) -
            4.0 * SIGMA * th->a[f] * x[i] * x[i] * x[i] * v[i] + th->q[f];
  }
  rc_thermal_blanket_jvp(th, x, v, jv);
cleanup:
  return status;
}

rc_status rc_thermal_matrix(rc_thermal *th, const double *x, double *val, rc_error *err) {
  rc_thermal_blanket_matrix(th, x, val);
  for (size_t i = 0; i < th->nuf; i++) {
    size_t f = th->facet_of[i];
    for (int64_t p = th->rowptr[i]; p < th->rowptr[i + 1]; p++) {
      if (th->col[p] == (int64_t)i) {
        val[p] += -4.0 * SIGMA * th->a[f] * x[i] * x[i] * x[i];
        break;
      }
    }
  }
  return rc_conduct_add_laplacian(th->G, th->unknown, th->nuf, -1.0, th->rowptr, th->col, val, err);
}

double rc_thermal_total_power(rc_thermal *th, const double *x) {
  rc_thermal_scatter(th, x);
  rc_ksum s = {0, 0};
  for (size_t f = 0; f < th->nfacet; f++) {
    if (!(th->mesh->area[f] > 0.0)) {
      continue;
    }
    if (th->unknown[f] >= 0) {
      rc_ksum_add(&s, th->P[f] + th->Qc[f]);
      for (int64_t p = th->G->rowptr[f]; p < th->G->rowptr[f + 1]; p++) {
        size_t g = (size_t)th->G->col[p];
        if (th->unknown[g] < 0 && th->mesh->area[g] > 0.0) {
          rc_ksum_add(&s, th->G->val[p] * fabs(th->T[g] - th->T[f]));
        }
      }
    } else {
      rc_ksum_add(&s, SIGMA * th->a[f] * pow4(th->T[f]));
    }
  }
  return rc_ksum_value(&s);
}

/* ----------------------------------------------------------- transient */

/* A SIGINT/SIGTERM recorded by rc_signal: stop the run here. */
static rc_status check_interrupt(double t, rc_error *err) {
  int sig = rc_interrupt_signal();
  if (sig == 0) {
    return RC_OK;
  }
  return rc_error_set(err, RC_ERR_INTERRUPTED, NULL, 0, "transient interrupted by %s at t = %.9g s",
                      rc_interrupt_name(sig), t);
}

/* The heat capacity of unknown i (T5), (H17), J/K. */
static double node_cap(const rc_thermal *th, size_t i) {
  return i < th->nuf ? th->cap[th->facet_of[i]] : th->bl_cap[i - th->nuf];
}

static rc_status cb_rhs(void *ctx, double t, const double *x, double *xdot, rc_error *err) {
  rc_thermal *th = ctx;
  rc_status st0 = check_interrupt(t, err);
  if (st0 != RC_OK) {
    return st0;
  }
  rc_thermal_set_time(th, t);
  rc_status st = rc_thermal_residual(th, x, xdot, err);
  for (size_t i = 0; i < th->nu; i++) {
    xdot[i] /= node_cap(th, i);
  }
  return st;
}

static rc_status cb_rhs_matrix(void *ctx, double t, const double *x, double *val, rc_error *err) {
  rc_thermal *th = ctx;
  (void)t;
  rc_status st = rc_thermal_matrix(th, x, val, err);
  for (size_t i = 0; i < th->nu; i++) {
    double c = node_cap(th, i);
    for (int64_t p = th->rowptr[i]; p < th->rowptr[i + 1]; p++) {
      val[p] /= c;
    }
  }
  return st;
}

static rc_status cb_rhs_jvp(void *ctx, double t, const double *x, const double *v, double *jv,
                            rc_error *err) {
  rc_thermal *th = ctx;
  (void)t;
  rc_status st = rc_thermal_jvp(th, x, v, jv, err);
  for (size_t i = 0; i < th->nu; i++) {
    jv[i] /= node_cap(th, i);
  }
  return st;
}

typedef struct out_ctx {
  rc_thermal *th;
  double *T;
  rc_thermal_output_fn fn;
  void *ctx;
} out_ctx;

static rc_status cb_output(void *ctx, double t, const double *x, rc_error *err) {
  out_ctx *o = ctx;
  rc_thermal *th = o->th;
  rc_status st0 = check_interrupt(t, err);
  if (st0 != RC_OK) {
    return st0;
  }
  rc_thermal_scatter(th, x);
  memcpy(o->T, th->T, th->nfacet * sizeof *o->T);
  rc_thermal_fill_degenerate(th, o->T);
  rc_thermal_set_time(th, t);
  return o->fn ? o->fn(o->ctx, t, o->T, err) : RC_OK;
}

rc_status rc_thermal_transient(rc_thermal *th, double *T, double t0, const double *times,
                               size_t ntimes, rc_thermal_output_fn output, void *ctx,
                               rc_sundials_transient_report *rep, rc_error *err) {
  rc_status status = RC_OK;
  double *x = NULL, *breaks = NULL;
  size_t nbreak = 0;
  {
    rc_error e;
    rc_error_clear(&e);
    if (rc_conduct_check_transient(th->mesh, th->cap, th->unknown, th->part_names, &e) != RC_OK) {
      size_t bad = 0;
      for (size_t f = 0; f < th->nfacet; f++) {
        if (th->unknown[f] >= 0 && !(th->cap[f] > 0.0 && isfinite(th->cap[f]))) {
          bad = f;
          break;
        }
      }
      const rc_part *pt = &th->scene->parts[th->mesh->part[bad]];
      const rc_material *mt = &th->scene->materials[pt->material];
      RC_FAIL(RC_ERR_INPUT, th->scene->file, pt->line,
              "%s (part '%s': thickness %g m, material '%s': density %g kg/m^3, specific "
              "heat %g J/(kg K); give them, or a temperature)",
              e.message, pt->name, th->thickness[bad], mt->name, mt->density, mt->specific_heat);
    }
  }
  RC_TRY(rc_thermal_blanket_check_transient(th, err));
  size_t nu = th->nu;
  for (size_t f = 0; f < th->nfacet; f++) {
    if (th->unknown[f] < 0 && th->mesh->area[f] > 0.0) {
      T[f] = th->T[f];
    }
  }
  out_ctx oc = {th, T, output, ctx};
  if (nu == 0) {
    /* nothing evolves: the outputs are the fixed state */
    for (size_t i = 0; i < ntimes; i++) {
      RC_TRY(cb_output(&oc, times[i], NULL, err));
    }
    if (rep) {
      memset(rep, 0, sizeof *rep);
      rep->outputs = ntimes;
      rep->t_reached = ntimes ? times[ntimes - 1] : t0;
    }
    goto cleanup;
  }
  x = rc_malloc(nu * sizeof *x);
  RC_CHECK_ALLOC(x, nu * sizeof *x);
  rc_thermal_gather(th, T, x);
  if (th->transient == NULL) {
    rc_sundials_transient_problem prob;
    memset(&prob, 0, sizeof prob);
    prob.n = nu;
    prob.ctx = th;
    prob.rhs = cb_rhs;
    prob.matrix = cb_rhs_matrix;
    prob.jvp = th->opt.exact_jvp ? cb_rhs_jvp : NULL;
    prob.pattern.rowptr = th->rowptr;
    prob.pattern.col = th->col;
    RC_TRY(rc_sundials_transient_create(&th->transient, &prob, &th->opt.transient, err));
  }
  if (ntimes > 0) {
    RC_TRY(rc_thermal_breakpoints(th, t0, times[ntimes - 1], &breaks, &nbreak, err));
  }
  rc_thermal_set_time(th, t0);
  {
    rc_error e;
    rc_error_clear(&e);
    status = rc_sundials_transient_run(th->transient, t0, x, times, ntimes, breaks, nbreak,
                                       cb_output, &oc, rep, &e);
    if (status == RC_ERR_NUMERIC) {
      /* the integrator gave up: bad input by the same contract as the steady state */
      RC_FAIL(RC_ERR_INPUT, th->scene->file, 0,
              "the thermal transient did not converge: %s; try --max-steps, --rtol/--atol, "
              "--max-step or --linear krylov",
              e.message);
    }
    if (status != RC_OK && err != NULL && err->status == RC_OK) {
      *err = e;
    }
  }
  rc_thermal_scatter(th, x);
  memcpy(T, th->T, th->nfacet * sizeof *T);
  rc_thermal_fill_degenerate(th, T);
cleanup:
  rc_free(x);
  rc_free(breaks);
  return status;
}

/* --------------------------------------------------------------- books */

/* Per-part sums of the books: A T, P, emitted, IR, solar, sink, conducted, blanket, A_o T_o, A_o.
 */
#define NPS 10

/* Emission (W) of facet f at its temperatures and the residual of its node(s):
 * *r the inner node's (or the facet's), *ro the outer node's (0 without a blanket),
 * *Qb the heat through its blanket (H17). */
static double facet_balance(const rc_thermal *th, size_t f, double qi, double qc, double *r,
                            double *ro, double *Qb) {
  double Tf = th->T[f], e = SIGMA * th->a[f] * pow4(Tf);
  *r = th->P[f] + th->Qc[f] + qi - e + qc;
  *ro = *Qb = 0.0;
  int64_t b = th->blanket_of ? th->blanket_of[f] : -1;
  if (b >= 0) {
    size_t k = th->bl_face[b];
    double To = th->Tout[b], own = th->bl_Qc[b] + th->beta[k] * th->dep[k];
    double eo = SIGMA * th->bl_a[b] * pow4(To), ei = e - SIGMA * th->bl_a[b] * pow4(Tf);
    *Qb = rc_thermal_blanket_flow(th, (size_t)b, Tf, To);
    *r = th->P[f] + th->Qc[f] - th->bl_Qc[b] + qi - th->beta[k] * th->dep[k] - ei + qc - *Qb;
    *ro = own - eo + *Qb;
    e = ei + eo;
  }
  return e;
}

rc_status rc_thermal_books_compute(rc_thermal_books *out, rc_thermal *th, const double *T,
                                   int per_face, int force_per_W, rc_error *err) {
  rc_status status = RC_OK;
  const rc_mesh *m = th->mesh;
  size_t n = th->nfacet, nface = th->nface, npart = th->npart;
  double *Ep = NULL, *Jp = NULL;
  size_t *col_of = NULL;
  rc_ksum *ps = NULL;
  memset(out, 0, sizeof *out);
  out->npart = npart;
  out->worst_facet = SIZE_MAX;
  out->parts = rc_calloc(npart ? npart : 1, sizeof *out->parts);
  out->temperature = rc_malloc((n ? n : 1) * sizeof *out->temperature);
  ps = rc_calloc(NPS * (npart ? npart : 1), sizeof *ps);
  RC_CHECK_ALLOC(out->parts && out->temperature && ps ? ps : NULL, npart * 200 + n * 8);
  memcpy(out->temperature, T, n * sizeof *T);
  /* the unknowns at T (the fixed facets keep theirs) */
  for (size_t i = 0; i < th->nu; i++) {
    th->T[th->facet_of[i]] = T[th->facet_of[i]];
  }
  rc_thermal_emission(th, th->T, th->E);
  RC_TRY(rc_radiosity_solve(th->rad, th->J, th->E, 1, err));
  const double *com = &th->scene->center_of_mass.x;
  RC_TRY(rc_force_compute(&out->ir, m, th->model->trace, th->which, &th->model->optics, th->E,
                          th->J, com, per_face, err));
  rc_thermal_deposits(th, th->J, th->dep);
  rc_conduct_flow(th->G, th->T, th->q);
  rc_ksum in = {0, 0}, sol = {0, 0}, ir = {0, 0}, snk = {0, 0}, cond = {0, 0}, em = {0, 0};
  for (size_t p = 0; p < npart; p++) {
    rc_thermal_part *pp = &out->parts[p];
    pp->fixed = !isnan(th->scene->parts[p].temperature);
    pp->T_min = HUGE_VAL;
    pp->T_max = -HUGE_VAL;
    for (int d = 0; d < 3; d++) {
      pp->force_per_W[d] = pp->torque_per_W[d] = (double)NAN;
    }
  }
  double worst = -1.0;
  for (size_t f = 0; f < n; f++) {
    if (!(m->area[f] > 0.0)) {
      continue;
    }
    size_t p = m->part[f];
    rc_thermal_part *pp = &out->parts[p];
    double Tf = th->T[f];
    double qi = rc_thermal_absorbed_ir(th, th->dep, f);
    double qs = th->sol_abs[2 * f] + th->sol_abs[2 * f + 1];
    double qk = th->sink_abs[2 * f] + th->sink_abs[2 * f + 1];
    double P = th->P[f], qc = th->q[f], rf, ro, Qb;
    double e = facet_balance(th, f, qi, qc, &rf, &ro, &Qb);
    rc_ksum *pk = &ps[NPS * p];
    rc_ksum_add(&pk[0], m->area[f] * Tf);
    rc_ksum_add(&pk[1], P);
    rc_ksum_add(&pk[2], e);
    rc_ksum_add(&pk[3], qi);
    rc_ksum_add(&pk[4], qs);
    rc_ksum_add(&pk[5], qk);
    rc_ksum_add(&pk[6], qc);
    if (th->blanket_of && th->blanket_of[f] >= 0) {
      rc_ksum_add(&pk[7], Qb);
      rc_ksum_add(&pk[8], m->area[f] * th->Tout[th->blanket_of[f]]);
      rc_ksum_add(&pk[9], m->area[f]);
    }
    pp->area += m->area[f];
    pp->T_min = fmin(pp->T_min, Tf);
    pp->T_max = fmax(pp->T_max, Tf);
    if (th->unknown[f] >= 0) {
      rc_ksum_add(&in, P);
      rc_ksum_add(&sol, qs);
      rc_ksum_add(&ir, qi);
      rc_ksum_add(&snk, qk);
      rc_ksum_add(&cond, qc);
      rc_ksum_add(&em, e);
      double r = fmax(fabs(rf), fabs(ro));
      if (r > worst) {
        worst = r;
        out->worst_facet = f;
      }
    }
  }
  for (size_t p = 0; p < npart; p++) {
    rc_thermal_part *pp = &out->parts[p];
    const rc_ksum *pk = &ps[NPS * p];
    pp->T_mean = pp->area > 0.0 ? rc_ksum_value(&pk[0]) / pp->area : (double)NAN;
    if (!(pp->area > 0.0)) {
      pp->T_min = pp->T_max = (double)NAN;
    }
    pp->internal = rc_ksum_value(&pk[1]);
    pp->emitted = rc_ksum_value(&pk[2]);
    pp->ir_absorbed = rc_ksum_value(&pk[3]);
    pp->solar_absorbed = rc_ksum_value(&pk[4]);
    pp->sink_absorbed = rc_ksum_value(&pk[5]);
    pp->conducted_in = rc_ksum_value(&pk[6]);
    pp->blanket_W = rc_ksum_value(&pk[7]);
    pp->T_outer_mean =
        rc_ksum_value(&pk[9]) > 0.0 ? rc_ksum_value(&pk[8]) / rc_ksum_value(&pk[9]) : (double)NAN;
    pp->supply = pp->emitted - pp->internal - pp->ir_absorbed - pp->solar_absorbed -
                 pp->sink_absorbed - pp->conducted_in;
  }
  out->internal = rc_ksum_value(&in);
  out->solar_absorbed = rc_ksum_value(&sol);
  out->ir_absorbed = rc_ksum_value(&ir);
  out->sink_absorbed = rc_ksum_value(&snk);
  out->conducted_from_fixed = rc_ksum_value(&cond);
  out->emitted = rc_ksum_value(&em);
  out->max_residual = worst >= 0.0 ? worst : 0.0;
  /* total power (H10) at T */
  {
    rc_ksum s = {0, 0};
    for (size_t f = 0; f < n; f++) {
      if (!(m->area[f] > 0.0)) {
        continue;
      }
      if (th->unknown[f] >= 0) {
        rc_ksum_add(&s, th->P[f] + th->Qc[f]);
        for (int64_t p = th->G->rowptr[f]; p < th->G->rowptr[f + 1]; p++) {
          size_t g = (size_t)th->G->col[p];
          if (th->unknown[g] < 0 && m->area[g] > 0.0) {
            rc_ksum_add(&s, th->G->val[p] * fabs(th->T[g] - th->T[f]));
          }
        }
      } else {
        rc_ksum_add(&s, SIGMA * th->a[f] * pow4(th->T[f]));
      }
    }
    out->total_power = rc_ksum_value(&s);
  }
  double lhs = out->internal + out->solar_absorbed + out->ir_absorbed + out->sink_absorbed +
               out->conducted_from_fixed;
  out->closure_heat = out->total_power > 0.0 ? fabs(lhs - out->emitted) / out->total_power : 0.0;
  if (force_per_W) {
    size_t ne = 0;
    col_of = rc_malloc((npart ? npart : 1) * sizeof *col_of);
    RC_CHECK_ALLOC(col_of, npart * sizeof *col_of);
    for (size_t p = 0; p < npart; p++) {
      col_of[p] = out->parts[p].emitted > 0.0 ? ne++ : SIZE_MAX;
    }
    if (ne > 0) {
      Ep = rc_calloc(nface * ne, sizeof *Ep);
      Jp = rc_calloc(nface * ne, sizeof *Jp);
      RC_CHECK_ALLOC(Ep && Jp ? Ep : NULL, 16 * nface * ne);
      for (size_t k = 0; k < nface; k++) {
        size_t c = col_of[m->part[k / 2]];
        if (c != SIZE_MAX) {
          Ep[c * nface + k] = th->E[k];
        }
      }
      RC_TRY(rc_radiosity_solve(th->rad, Jp, Ep, ne, err));
      for (size_t p = 0; p < npart; p++) {
        size_t c = col_of[p];
        if (c == SIZE_MAX) {
          continue;
        }
        rc_force_result r1;
        RC_TRY(rc_force_compute(&r1, m, th->model->trace, th->which, &th->model->optics,
                                Ep + c * nface, Jp + c * nface, com, 0, err));
        for (int d = 0; d < 3; d++) {
          out->parts[p].force_per_W[d] = r1.force[d] / r1.emitted;
          out->parts[p].torque_per_W[d] = r1.torque[d] / r1.emitted;
        }
        rc_force_result_free(&r1);
      }
    }
  }
cleanup:
  rc_free(ps);
  rc_free(Ep);
  rc_free(Jp);
  rc_free(col_of);
  if (status != RC_OK) {
    rc_thermal_books_free(out);
  }
  return status;
}

/* ---------------------------------------------------------- state files */

rc_status rc_thermal_save_state(const rc_thermal *th, const double *T, const char *path,
                                rc_error *err) {
  rc_status status = RC_OK;
  rc_outfile of;
  memset(&of, 0, sizeof of);
  RC_TRY(rc_outfile_open(&of, path, err));
  fprintf(of.fp, "facet,part,temperature_K\n");
  for (size_t f = 0; f < th->nfacet; f++) {
    fprintf(of.fp, "%zu,", f);
    rc_csv_field(of.fp, th->scene->parts[th->mesh->part[f]].name); /* RFC 4180 quoting */
    fprintf(of.fp, ",%.17g\n", T[f]);
  }
  RC_TRY(rc_outfile_commit(&of, err));
cleanup:
  rc_outfile_abort(&of);
  return status;
}

rc_status rc_thermal_load_state(const rc_thermal *th, double *T, const char *path, rc_error *err) {
  rc_status status = RC_OK;
  char *data = NULL;
  size_t size = 0;
  RC_TRY(rc_read_file(&data, &size, path, err));
  char *s = data, *fld[3];
  long line = 1, next_line = 1;
  int nf = rc_csv_record(&s, fld, 3, &next_line);
  if (nf != 3 || strcmp(fld[0], "facet") != 0 || strcmp(fld[1], "part") != 0 ||
      strcmp(fld[2], "temperature_K") != 0) {
    RC_FAIL(RC_ERR_INPUT, path, 1,
            "not a state file: the first line must be 'facet,part,temperature_K'");
  }
  size_t f = 0;
  while (*s != '\0') {
    line = next_line;
    nf = rc_csv_record(&s, fld, 3, &next_line);
    if (nf == 1 && fld[0][0] == '\0') {
      continue; /* an empty line */
    }
    if (nf < 0) {
      RC_FAIL(RC_ERR_INPUT, path, line,
              "malformed quoted field (RFC 4180: a field in double quotes, \"\" for a quote)");
    }
    if (nf != 3) {
      RC_FAIL(RC_ERR_INPUT, path, line, "expected 'facet,part,temperature_K', got %d fields", nf);
    }
    char *end = NULL;
    errno = 0;
    unsigned long long idx = strtoull(fld[0], &end, 10);
    if (end == fld[0] || *end != '\0' || errno != 0 || idx != f) {
      RC_FAIL(RC_ERR_INPUT, path, line, "facet index '%.40s' where facet %zu was expected", fld[0],
              f);
    }
    if (f >= th->nfacet) {
      RC_FAIL(RC_ERR_INPUT, path, line, "more facets than the scene's %zu", th->nfacet);
    }
    const char *pname = th->scene->parts[th->mesh->part[f]].name;
    if (strcmp(fld[1], pname) != 0) {
      RC_FAIL(RC_ERR_INPUT, path, line, "facet %zu belongs to part '%s', the file says '%.80s'", f,
              pname, fld[1]);
    }
    double v = rc_strtod(fld[2], &end);
    if (end == fld[2] || *end != '\0' || !isfinite(v) || !(v > 0.0) || errno == ERANGE) {
      RC_FAIL(RC_ERR_INPUT, path, line, "temperature '%.40s' of facet %zu is not a number > 0 K",
              fld[2], f);
    }
    T[f] = th->unknown[f] < 0 && th->mesh->area[f] > 0.0 ? th->T[f] : v;
    f++;
  }
  if (f != th->nfacet) {
    RC_FAIL(RC_ERR_INPUT, path, line, "the file has %zu facets, the scene %zu", f, th->nfacet);
  }
cleanup:
  rc_free(data);
  return status;
}

rc_status rc_thermal_books_errors(rc_thermal_books *b, rc_thermal *th, rc_error *err) {
  return rc_force_errors(&b->ir, th->mesh, th->model->trace, th->which, &th->model->optics, th->rad,
                         th->J, &th->scene->center_of_mass.x, err);
}
