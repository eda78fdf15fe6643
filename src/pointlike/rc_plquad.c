/*
 * rc_plquad.c -- pointlike fields and their adaptive integration over facets
 * (rc_plquad.h).
 *
 * Per worker, one workspace: a binary max-heap of cells (ordered by their
 * error estimate) and a FIFO of triangles for the a priori split, both of
 * capacity max_cells, allocated once in rc_pl_context_create.  A cell holds
 * its vertices, Q7 of itself and of its four children, and Q28 = the sum of
 * the children's Q7; splitting a cell reuses the children's Q7.
 */
#include "rc_plquad.h"
#include "../core/rc_alloc.h"
#include "../core/rc_pool.h"

#include <float.h>
#include <math.h>
#include <pthread.h> /* pthread_once of the rule table */
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#define NCOMP 8 /* E front, E back, M front (3), M back (3) */
/* Visibility probes sit this fraction of the way from a cell's vertex or
 * edge midpoint towards its centroid (off shared edges). */
#define PROBE_INSET 1e-3

/* ------------------------------------------------------------------ fields */

static double pow_alpha(double cpsi, double alpha) {
  return alpha == 0.0 ? 1.0 : exp(alpha * log(cpsi));
}

rc_vec3 rc_pl_field(const rc_pl_emitter *e, rc_vec3 x) {
  rc_vec3 zero = rc_v3(0, 0, 0);
  if (e->kind == RC_PL_EM_LINE) {
    rc_vec3 d = rc_v3_sub(x, e->pos);
    double t = rc_v3_dot(d, e->axis);
    if (t < 0.0 || t > e->length) {
      return zero;
    }
    rc_vec3 rho = rc_v3_sub(d, rc_v3_scale(e->axis, t));
    double r2 = rc_v3_dot(rho, rho);
    if (!(r2 > 0.0)) {
      return zero;
    }
    /* W rho^ / (2 pi l rho) = W rho_vec / (2 pi l rho^2)  (paper, Eq. S_cyl) */
    return rc_v3_scale(rho, e->power / (2.0 * RC_PI * e->length * r2));
  }
  rc_vec3 d = rc_v3_sub(x, e->pos);
  double r2 = rc_v3_dot(d, d);
  if (!(r2 > 0.0)) {
    return zero;
  }
  double r = sqrt(r2);
  rc_vec3 w = rc_v3_scale(d, 1.0 / r);
  double I;
  switch (e->kind) {
  case RC_PL_EM_ISOTROPIC:
    I = e->power / (4.0 * RC_PI);
    break;
  case RC_PL_EM_LAMBERTIAN: {
    double cn = rc_v3_dot(e->normal, w);
    if (!(cn > 0.0)) {
      return zero;
    }
    I = e->power * cn / RC_PI; /* paper, Eq. S_Lamb */
    break;
  }
  case RC_PL_EM_PHONG: {
    double cn = rc_v3_dot(e->normal, w), cp = rc_v3_dot(e->axis, w);
    if (!(cn > 0.0) || !(cp > 0.0)) {
      return zero;
    }
    if (e->norm == RC_PL_NORM_ENERGY) {
      I = e->power * (e->alpha + 2.0) / (2.0 * RC_PI) * pow_alpha(cp, e->alpha) * cn;
    } else {
      I = e->power * (e->alpha + 1.0) / (2.0 * RC_PI) * pow_alpha(cp, e->alpha); /* Eq. S_rs */
    }
    break;
  }
  default:
    return zero;
  }
  return rc_v3_scale(w, I / r2);
}

/* ------------------------------------------------------------ lobe moments */

/* Gauss-Kronrod 7-15 (QUADPACK qk15). */
static const double gk_x[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double gk_wk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double gk_wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct lobe_par {
  double alpha, c, s;
  rc_pl_norm norm;
} lobe_par;

/* Integrand of the clipped part in v (u = cos psi = s (1 - v^2), du = 2 s v dv),
 * three components: frac, mr, me1 (see rc_pl_lobe_moments). */
static void lobe_integrand(const lobe_par *p, double v, double out[3]) {
  double u = p->s * (1.0 - v * v), jac = 2.0 * p->s * v;
  out[0] = out[1] = out[2] = 0.0;
  if (!(u > 0.0) || !(jac > 0.0)) {
    return;
  }
  double sig = sqrt(fmax(0.0, 1.0 - u * u)); /* sin psi */
  double kappa = sig > 0.0 && p->s > 0.0 ? -u * p->c / (sig * p->s) : -1.0;
  double phi0 = kappa <= -1.0 ? RC_PI : acos(kappa > 1.0 ? 1.0 : kappa);
  double sp = sin(phi0), cph = cos(phi0);
  double ua = pow_alpha(u, p->alpha) * jac;
  if (p->norm == RC_PL_NORM_ENERGY) {
    double k = (p->alpha + 2.0) / (2.0 * RC_PI) * ua;
    double cn = p->c * u * 2.0 * phi0 + p->s * sig * 2.0 * sp; /* int (w . n) dphi */
    out[0] = k * cn;
    out[1] = k * u * cn;
    out[2] = k * sig * (p->c * u * 2.0 * sp + p->s * sig * (phi0 + sp * cph));
  } else {
    double k = (p->alpha + 1.0) / (2.0 * RC_PI) * ua;
    out[0] = k * 2.0 * phi0;
    out[1] = k * u * 2.0 * phi0;
    out[2] = k * sig * 2.0 * sp;
  }
}

static void gk15(const lobe_par *p, double a, double b, double res[3], double *errv) {
  double h = 0.5 * (b - a), m = 0.5 * (a + b);
  double k[3] = {0, 0, 0}, g[3] = {0, 0, 0}, f1[3], f2[3];
  lobe_integrand(p, m, f1);
  for (int c = 0; c < 3; c++) {
    k[c] = gk_wk[7] * f1[c];
    g[c] = gk_wg[3] * f1[c];
  }
  for (int j = 0; j < 7; j++) {
    lobe_integrand(p, m - h * gk_x[j], f1);
    lobe_integrand(p, m + h * gk_x[j], f2);
    for (int c = 0; c < 3; c++) {
      k[c] += gk_wk[j] * (f1[c] + f2[c]);
      if (j % 2 == 1) {
        g[c] += gk_wg[j / 2] * (f1[c] + f2[c]);
      }
    }
  }
  double e = 0.0;
  for (int c = 0; c < 3; c++) {
    res[c] = h * k[c];
    e = fmax(e, fabs(h * (k[c] - g[c])));
  }
  *errv = e;
}

/* Bisections of the lobe integral stop at intervals of 2^-LOBE_MAX_DEPTH. */
#define LOBE_MAX_DEPTH 40

/* Recursive bisection to absolute tolerance tol, halved with each split (so
 * the sum of the pieces meets tol); a non-finite estimate is not refined. */
static void gk_adapt(const lobe_par *p, double a, double b, double tol, int depth, double res[3]) {
  double e;
  gk15(p, a, b, res, &e);
  if (e <= tol || !isfinite(e) || depth >= LOBE_MAX_DEPTH) {
    return;
  }
  double l[3], r[3], m = 0.5 * (a + b);
  gk_adapt(p, a, m, 0.5 * tol, depth + 1, l);
  gk_adapt(p, m, b, 0.5 * tol, depth + 1, r);
  for (int c = 0; c < 3; c++) {
    res[c] = l[c] + r[c];
  }
}

void rc_pl_lobe_moments(double alpha, double c, rc_pl_norm norm, double tol, double *frac,
                        double *mr, double *me1) {
  c = c < 0.0 ? 0.0 : (c > 1.0 ? 1.0 : c);
  double s = sqrt(fmax(0.0, 1.0 - c * c)), a = alpha;
  /* unclipped part psi < asin(c), u = cos psi in [s, 1]: closed form */
  double sa1 = pow_alpha(s, a + 1.0), sa2 = pow_alpha(s, a + 2.0), sa3 = pow_alpha(s, a + 3.0);
  if (s == 0.0) {
    sa1 = sa2 = sa3 = 0.0;
  }
  if (norm == RC_PL_NORM_ENERGY) {
    *frac = c * (1.0 - sa2);
    *mr = (a + 2.0) * c * (1.0 - sa3) / (a + 3.0);
    *me1 = (a + 2.0) * s / 2.0 * ((1.0 - sa1) / (a + 1.0) - (1.0 - sa3) / (a + 3.0));
  } else {
    *frac = 1.0 - sa1;
    *mr = (a + 1.0) * (1.0 - sa2) / (a + 2.0);
    *me1 = 0.0;
  }
  if (s > 0.0) {
    lobe_par p = {alpha, c, s, norm};
    double res[3];
    gk_adapt(&p, 0.0, 1.0, tol > 0.0 ? tol : 1e-12, 0, res);
    *frac += res[0];
    *mr += res[1];
    *me1 += res[2];
  }
}

void rc_pl_emitted(const rc_pl_emitter *e, double tol, double *power, rc_vec3 *momentum) {
  *momentum = rc_v3(0, 0, 0);
  *power = e->power;
  if (e->kind == RC_PL_EM_LAMBERTIAN) {
    *momentum = rc_v3_scale(e->normal, 2.0 / 3.0 * e->power);
  } else if (e->kind == RC_PL_EM_PHONG) {
    double c = rc_v3_dot(e->axis, e->normal), fr, mr, me1;
    rc_pl_lobe_moments(e->alpha, c, e->norm, tol, &fr, &mr, &me1);
    rc_vec3 e1 = rc_v3_sub(e->normal, rc_v3_scale(e->axis, c));
    double ne1 = rc_v3_norm(e1);
    e1 = ne1 > 0.0 ? rc_v3_scale(e1, 1.0 / ne1) : rc_v3(0, 0, 0);
    *power = e->power * fr;
    *momentum = rc_v3_scale(rc_v3_add(rc_v3_scale(e->axis, mr), rc_v3_scale(e1, me1)), e->power);
  }
}

/* --------------------------------------------------------------- workspace */

/* The 7-point rule on one triangle: the integral (q), and how many of its
 * points with a nonzero field were lit and shadowed, with the power the
 * shadowed points would have received (blk). */
typedef struct est {
  double q[NCOMP];
  double blk;
  int nlit, nblk;
} est;

typedef struct cell {
  rc_vec3 v[3];
  est self;     /* Q7 of the cell */
  est child[4]; /* Q7 of its four midpoint children */
  double q28[NCOMP];
  double err;
  int mixed; /* its 35 points are partly lit, partly shadowed */
} cell;

typedef struct tri {
  rc_vec3 v[3];
} tri;

typedef struct workspace {
  cell *heap;
  size_t nheap;
  tri *fifo;
  rc_pl_stats st;
} workspace;

struct rc_pl_context {
  const rc_mesh *mesh;
  const rc_trace_embree *bvh;
  rc_pl_quad_options opt;
  double delta; /* shadow-ray offset, m */
  double lsize; /* mesh size L, m */
  int nwork;
  workspace *ws;
  /* per call */
  const rc_pl_emitter *em;
  double *E, *M;
  double *facet_err; /* nfacet: each facet's error estimate sum err(T), W, summed in
                        facet order after the workers (thread-count independent) */
  atomic_size_t next;
};

void rc_pl_quad_options_default(rc_pl_quad_options *o) {
  o->tolerance = 1e-5;
  o->floor = 1e-6;
  o->max_cells = 4000;
  o->max_angle = 0.5;
  o->lobe_cut = 1e-12;
  o->offset_epsilon = 1e-6;
  o->max_skips = 16;
  o->threads = 0;
}

rc_status rc_pl_context_create(rc_pl_context **out, const rc_mesh *m, const rc_trace_embree *bvh,
                               const rc_pl_quad_options *opt, rc_error *err) {
  rc_status status = RC_OK;
  rc_pl_context *c = NULL;
  *out = NULL;
  c = rc_calloc(1, sizeof *c);
  RC_CHECK_ALLOC(c, sizeof *c);
  c->mesh = m;
  c->bvh = bvh;
  if (opt) {
    c->opt = *opt;
  } else {
    rc_pl_quad_options_default(&c->opt);
  }
  const rc_pl_quad_options *o = &c->opt;
  if (!(o->tolerance > 0.0) || !(o->tolerance < 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "quadrature tolerance must lie in (0, 1), got %g", o->tolerance);
  }
  if (!(o->floor > 0.0) || !(o->floor <= 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "quadrature floor must lie in (0, 1], got %g", o->floor);
  }
  if (o->max_cells < 16) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "max_cells must be at least 16, got %zu", o->max_cells);
  }
  if (!(o->max_angle > 0.0) || !(o->max_angle <= RC_PI / 2)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "max_angle must lie in (0, pi/2], got %g", o->max_angle);
  }
  if (!(o->lobe_cut > 0.0) || !(o->lobe_cut < 1.0)) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "lobe_cut must lie in (0, 1), got %g", o->lobe_cut);
  }
  if (!(o->offset_epsilon >= 0.0) || !(o->offset_epsilon < 1e-2) || o->max_skips < 0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "bad shadow-ray options: offset_epsilon %g, max_skips %d",
            o->offset_epsilon, o->max_skips);
  }
  if (o->threads < 0) {
    RC_FAIL(RC_ERR_INPUT, NULL, 0, "threads must be >= 0, got %d", o->threads);
  }
  rc_vec3 lo = rc_v3(0, 0, 0), hi = rc_v3(0, 0, 0);
  if (m->nfacet > 0) {
    rc_mesh_bbox(m, 0, m->nfacet, &lo, &hi);
  }
  double l = rc_v3_norm(rc_v3_sub(hi, lo));
  c->lsize = l > 0.0 ? l : 1.0;
  c->delta = o->offset_epsilon * c->lsize;
  c->nwork = rc_pool_threads(o->threads);
  if (c->nwork > 256) {
    c->nwork = 256;
  }
  c->ws = rc_calloc((size_t)c->nwork, sizeof *c->ws);
  RC_CHECK_ALLOC(c->ws, (size_t)c->nwork * sizeof *c->ws);
  c->facet_err = rc_calloc(m->nfacet + 1, sizeof *c->facet_err);
  RC_CHECK_ALLOC(c->facet_err, (m->nfacet + 1) * sizeof *c->facet_err);
  for (int w = 0; w < c->nwork; w++) {
    c->ws[w].heap = rc_malloc(o->max_cells * sizeof(cell));
    c->ws[w].fifo = rc_malloc(o->max_cells * sizeof(tri));
    RC_CHECK_ALLOC(c->ws[w].heap && c->ws[w].fifo ? c : NULL,
                   o->max_cells * (sizeof(cell) + sizeof(tri)));
  }
  *out = c;
  c = NULL;
cleanup:
  rc_pl_context_destroy(&c);
  return status;
}

void rc_pl_context_destroy(rc_pl_context **ctx) {
  if (ctx == NULL || *ctx == NULL) {
    return;
  }
  rc_pl_context *c = *ctx;
  if (c->ws) {
    for (int w = 0; w < c->nwork; w++) {
      rc_free(c->ws[w].heap);
      rc_free(c->ws[w].fifo);
    }
  }
  rc_free(c->ws);
  rc_free(c->facet_err);
  rc_free(c);
  *ctx = NULL;
}

/* ----------------------------------------------------------------- shadows */

/* 1 if the segment from x to y meets a facet other than `facet` and those
 * the emitter excludes. */
static int blocked(const rc_pl_context *c, workspace *ws, const rc_pl_emitter *e, uint32_t facet,
                   rc_vec3 x, rc_vec3 y) {
  if (c->bvh == NULL) {
    return 0;
  }
  rc_vec3 d = rc_v3_sub(y, x);
  double dist = rc_v3_norm(d);
  if (!(dist > 2.0 * c->delta)) {
    return 0;
  }
  double eps = c->delta / dist;
  float tn = (float)eps, tf = (float)(1.0 - eps);
  for (int k = 0; k <= c->opt.max_skips; k++) {
    rc_trace_embree_ray ray;
    ray.org[0] = (float)x.x;
    ray.org[1] = (float)x.y;
    ray.org[2] = (float)x.z;
    ray.dir[0] = (float)d.x;
    ray.dir[1] = (float)d.y;
    ray.dir[2] = (float)d.z;
    ray.tnear = tn;
    ray.tfar = tf;
    rc_trace_embree_intersect(c->bvh, &ray, 1, RC_EMBREE_SINGLE);
    ws->st.rays++;
    if (ray.facet == RC_EMBREE_MISS) {
      return 0;
    }
    if (ray.facet != facet && ray.facet != e->skip_facet && ray.part != e->skip_part) {
      return 1;
    }
    float next = nextafterf(ray.t, FLT_MAX);
    float step = (float)((double)ray.t + eps);
    tn = step > next ? step : next;
    if (!(tn < tf)) {
      return 0;
    }
  }
  return 0;
}

/* ------------------------------------------------------------- quadrature */

/* Strang-Fix / Dunavant 7-point rule, degree 5: barycentric points, weights. */
static double q7_l[7][3], q7_w[7];
static pthread_once_t q7_once = PTHREAD_ONCE_INIT;

static void q7_init(void) {
  double r15 = sqrt(15.0);
  double a1 = (6.0 - r15) / 21.0, b1 = (9.0 + 2.0 * r15) / 21.0;
  double a2 = (6.0 + r15) / 21.0, b2 = (9.0 - 2.0 * r15) / 21.0;
  double w1 = (155.0 - r15) / 1200.0, w2 = (155.0 + r15) / 1200.0;
  double pts[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},
                      {a1, a1, b1},
                      {a1, b1, a1},
                      {b1, a1, a1},
                      {a2, a2, b2},
                      {a2, b2, a2},
                      {b2, a2, a2}};
  double w[7] = {9.0 / 40.0, w1, w1, w1, w2, w2, w2};
  memcpy(q7_l, pts, sizeof pts);
  memcpy(q7_w, w, sizeof w);
}

typedef struct job {
  const rc_pl_context *c;
  workspace *ws;
  const rc_pl_emitter *e;
  uint32_t facet; /* for shadow rays: the receiving facet */
  rc_vec3 n;      /* front normal of the receiving facet */
} job;

/* The source point a shadow ray from x goes to. */
static rc_vec3 source_point(const rc_pl_emitter *e, rc_vec3 x) {
  if (e->kind == RC_PL_EM_LINE) {
    double t = rc_v3_dot(rc_v3_sub(x, e->pos), e->axis);
    return rc_v3_add(e->pos, rc_v3_scale(e->axis, t));
  }
  return e->pos;
}

static double tri_area(const rc_vec3 v[3]) {
  return 0.5 * rc_v3_norm(rc_v3_cross(rc_v3_sub(v[1], v[0]), rc_v3_sub(v[2], v[0])));
}

/* Q7 of triangle v. */
static void eval7(const job *jb, const rc_vec3 v[3], est *out) {
  memset(out, 0, sizeof *out);
  double area = tri_area(v);
  if (!(area > 0.0)) {
    return;
  }
  for (int k = 0; k < 7; k++) {
    rc_vec3 x = rc_v3_add(rc_v3_add(rc_v3_scale(v[0], q7_l[k][0]), rc_v3_scale(v[1], q7_l[k][1])),
                          rc_v3_scale(v[2], q7_l[k][2]));
    rc_vec3 S = rc_pl_field(jb->e, x);
    double sn = rc_v3_dot(S, jb->n), q = fabs(sn);
    if (!(q > 0.0)) {
      continue;
    }
    double wq = q7_w[k] * area * q;
    if (blocked(jb->c, jb->ws, jb->e, jb->facet, x, source_point(jb->e, x))) {
      out->nblk++;
      out->blk += wq;
      continue;
    }
    out->nlit++;
    rc_vec3 dir = rc_v3_normalize(S);
    int side = sn < 0.0 ? 0 : 1; /* S enters the front face when S . n < 0 */
    out->q[side] += wq;
    out->q[2 + 3 * side] += wq * dir.x;
    out->q[3 + 3 * side] += wq * dir.y;
    out->q[4 + 3 * side] += wq * dir.z;
  }
}

static void midpoints(const rc_vec3 v[3], rc_vec3 ch[4][3]) {
  rc_vec3 m01 = rc_v3_scale(rc_v3_add(v[0], v[1]), 0.5);
  rc_vec3 m12 = rc_v3_scale(rc_v3_add(v[1], v[2]), 0.5);
  rc_vec3 m20 = rc_v3_scale(rc_v3_add(v[2], v[0]), 0.5);
  rc_vec3 t[4][3] = {{v[0], m01, m20}, {m01, v[1], m12}, {m20, m12, v[2]}, {m01, m12, m20}};
  memcpy(ch, t, sizeof t);
}

/* Fill the children's Q7, Q28 and the error of a cell whose v and self are
 * set.  err = sum_k |Q28_k - Q7_k|; a cell whose points (the 35 of the
 * rules and 6 visibility probes near its vertices and edge midpoints) are
 * partly lit and partly shadowed is charged at least min(lit, shadowed
 * power) of the rule's points, or all of their power when only a probe
 * differs (where the
 * shadow edge runs inside it is not known), and at least `inherit` (a
 * quarter of its parent's error when the parent was such a cell, so that a
 * shadow edge that slips between the points of a child is still refined
 * once more). */
static void finish_cell(const job *jb, cell *cl, double inherit) {
  rc_vec3 ch[4][3];
  midpoints(cl->v, ch);
  memset(cl->q28, 0, sizeof cl->q28);
  int nlit = cl->self.nlit, nblk = cl->self.nblk;
  double blk = 0.0;
  for (int i = 0; i < 4; i++) {
    eval7(jb, ch[i], &cl->child[i]);
    for (int k = 0; k < NCOMP; k++) {
      cl->q28[k] += cl->child[i].q[k];
    }
    nlit += cl->child[i].nlit;
    nblk += cl->child[i].nblk;
    blk += cl->child[i].blk;
  }
  /* visibility probes (no weight) just inside the vertices and the edge
   * midpoints: a shadow edge that passes near the cell's boundary */
  rc_vec3 ctr = rc_v3_scale(rc_v3_add(rc_v3_add(cl->v[0], cl->v[1]), cl->v[2]), 1.0 / 3.0);
  rc_vec3 probe[6] = {cl->v[0], cl->v[1], cl->v[2], ch[3][0], ch[3][1], ch[3][2]};
  for (int i = 0; i < 6 && !(nlit > 0 && nblk > 0); i++) {
    rc_vec3 x = rc_v3_add(probe[i], rc_v3_scale(rc_v3_sub(ctr, probe[i]), PROBE_INSET));
    rc_vec3 S = rc_pl_field(jb->e, x);
    if (rc_v3_dot(S, jb->n) != 0.0) {
      if (blocked(jb->c, jb->ws, jb->e, jb->facet, x, source_point(jb->e, x))) {
        nblk++;
      } else {
        nlit++;
      }
    }
  }
  cl->err = 0.0;
  for (int k = 0; k < NCOMP; k++) {
    cl->err += fabs(cl->q28[k] - cl->self.q[k]);
  }
  cl->mixed = nlit > 0 && nblk > 0;
  if (cl->mixed) {
    /* the rule's points split: the smaller part; they agree (only a probe
     * differs): all of it */
    double lit = cl->q28[0] + cl->q28[1];
    cl->err = fmax(cl->err, lit > 0.0 && blk > 0.0 ? fmin(lit, blk) : fmax(lit, blk));
  }
  cl->err = fmax(cl->err, inherit);
  jb->ws->st.cells += 4;
}

static void heap_push(workspace *ws, const cell *cl) {
  size_t i = ws->nheap++;
  ws->heap[i] = *cl;
  while (i > 0) {
    size_t p = (i - 1) / 2;
    if (ws->heap[p].err >= ws->heap[i].err) {
      break;
    }
    cell t = ws->heap[p];
    ws->heap[p] = ws->heap[i];
    ws->heap[i] = t;
    i = p;
  }
}

static void heap_pop(workspace *ws, cell *top) {
  *top = ws->heap[0];
  ws->heap[0] = ws->heap[--ws->nheap];
  size_t i = 0;
  for (;;) {
    size_t l = 2 * i + 1, r = l + 1, b = i;
    if (l < ws->nheap && ws->heap[l].err > ws->heap[b].err) {
      b = l;
    }
    if (r < ws->nheap && ws->heap[r].err > ws->heap[b].err) {
      b = r;
    }
    if (b == i) {
      break;
    }
    cell t = ws->heap[b];
    ws->heap[b] = ws->heap[i];
    ws->heap[i] = t;
    i = b;
  }
}

/* Does a triangle need an a priori split?  Returns 0 keep, 1 split, -1 drop
 * (outside the Phong lobe). */
static int prior_test(const rc_pl_context *c, const rc_pl_emitter *e, const rc_vec3 v[3]) {
  rc_vec3 ctr = rc_v3_scale(rc_v3_add(rc_v3_add(v[0], v[1]), v[2]), 1.0 / 3.0);
  double R = 0.0;
  for (int i = 0; i < 3; i++) {
    R = fmax(R, rc_v3_norm(rc_v3_sub(v[i], ctr)));
  }
  rc_vec3 y = e->pos;
  if (e->kind == RC_PL_EM_LINE) {
    double t = rc_v3_dot(rc_v3_sub(ctr, e->pos), e->axis);
    t = t < 0.0 ? 0.0 : (t > e->length ? e->length : t);
    y = rc_v3_add(e->pos, rc_v3_scale(e->axis, t));
  }
  rc_vec3 dv = rc_v3_sub(ctr, y);
  double d = rc_v3_norm(dv);
  double beta = d > R ? asin(R / d) : RC_PI / 2;
  double limit = c->opt.max_angle;
  if (e->kind == RC_PL_EM_PHONG && e->alpha > 0.0) {
    /* cos^alpha psi < lobe_cut  <=>  psi > psi_cut */
    double cc = exp(log(c->opt.lobe_cut) / e->alpha);
    double psi_cut = acos(cc > 1.0 ? 1.0 : cc);
    if (d > R) {
      double cp = rc_v3_dot(dv, e->axis) / d;
      double psi_c = acos(cp > 1.0 ? 1.0 : (cp < -1.0 ? -1.0 : cp));
      if (psi_c - beta > psi_cut) {
        return -1;
      }
    }
    double w = 1.0 / sqrt(e->alpha);
    limit = w < limit ? w : limit;
  }
  return beta > limit ? 1 : 0;
}

/* Clip polygon p (n points, room for n + 1) to (x - o) . nrm > thr. */
static int clip(rc_vec3 *p, int n, rc_vec3 o, rc_vec3 nrm, double thr) {
  rc_vec3 out[8];
  int m = 0;
  for (int i = 0; i < n; i++) {
    rc_vec3 a = p[i], b = p[(i + 1) % n];
    double sa = rc_v3_dot(rc_v3_sub(a, o), nrm) - thr, sb = rc_v3_dot(rc_v3_sub(b, o), nrm) - thr;
    if (sa > 0.0) {
      out[m++] = a;
    }
    if ((sa > 0.0) != (sb > 0.0)) {
      double t = sa / (sa - sb);
      out[m++] = rc_v3_add(a, rc_v3_scale(rc_v3_sub(b, a), t));
    }
  }
  memcpy(p, out, (size_t)m * sizeof *p);
  return m;
}

/* Integrate one triangle (the receiving facet or a test triangle). */
static void integrate(const rc_pl_context *c, workspace *ws, const rc_pl_emitter *e,
                      const rc_vec3 tv[3], rc_vec3 n, uint32_t facet, double out[NCOMP]) {
  memset(out, 0, NCOMP * sizeof(double));
  double delta = c->delta;
  /* the emitter in the plane of the facet sees it edge-on: S . n = 0 */
  if (e->kind != RC_PL_EM_LINE && fabs(rc_v3_dot(rc_v3_sub(e->pos, tv[0]), n)) <= delta) {
    return;
  }
  rc_vec3 poly[8] = {tv[0], tv[1], tv[2]};
  int np = 3;
  switch (e->kind) {
  case RC_PL_EM_LAMBERTIAN:
    np = clip(poly, np, e->pos, e->normal, delta);
    break;
  case RC_PL_EM_PHONG:
    np = clip(poly, np, e->pos, e->normal, delta);
    np = np ? clip(poly, np, e->pos, e->axis, 0.0) : 0;
    break;
  case RC_PL_EM_LINE:
    np = clip(poly, np, e->pos, e->axis, 0.0);
    np = np ? clip(poly, np, rc_v3_add(e->pos, rc_v3_scale(e->axis, e->length)),
                   rc_v3_scale(e->axis, -1.0), 0.0)
            : 0;
    break;
  default:
    break;
  }
  if (np < 3) {
    return;
  }
  ws->st.pairs++;
  job jb = {c, ws, e, facet, n};
  size_t cap = c->opt.max_cells;
  /* a priori split, breadth first, through the FIFO (a ring of max_cells
   * triangles; the live triangles and the heap share that budget) */
  size_t head = 0, tail = 0;
  for (int i = 1; i + 1 < np; i++) {
    tri t = {{poly[0], poly[i], poly[i + 1]}};
    if (tri_area(t.v) > 0.0) {
      ws->fifo[tail++ % cap] = t;
    }
  }
  ws->nheap = 0;
  cell cl;
  while (head < tail) {
    tri t = ws->fifo[head++ % cap];
    int r = prior_test(c, e, t.v);
    if (r < 0) {
      continue;
    }
    if (r > 0 && (tail - head) + ws->nheap + 4 <= cap / 2) {
      rc_vec3 ch[4][3];
      midpoints(t.v, ch);
      for (int i = 0; i < 4; i++) {
        memcpy(ws->fifo[tail++ % cap].v, ch[i], sizeof ch[i]);
      }
      continue;
    }
    memcpy(cl.v, t.v, sizeof t.v);
    eval7(&jb, cl.v, &cl.self);
    ws->st.cells++;
    finish_cell(&jb, &cl, 0.0);
    heap_push(ws, &cl);
  }
  if (ws->nheap == 0) {
    return;
  }
  /* globally adaptive refinement; the running sums are confirmed by an
   * exact re-summation before stopping */
  double limit_abs = c->opt.floor * e->power, esum = 0.0, qe = 0.0;
  for (size_t i = 0; i < ws->nheap; i++) {
    esum += ws->heap[i].err;
    qe += ws->heap[i].q28[0] + ws->heap[i].q28[1];
  }
  for (;;) {
    if (esum <= c->opt.tolerance * fmax(qe, limit_abs)) {
      esum = qe = 0.0;
      for (size_t i = 0; i < ws->nheap; i++) {
        esum += ws->heap[i].err;
        qe += ws->heap[i].q28[0] + ws->heap[i].q28[1];
      }
      if (esum <= c->opt.tolerance * fmax(qe, limit_abs)) {
        break;
      }
    }
    if (ws->nheap + 3 > cap) {
      ws->st.capped++;
      break;
    }
    cell top;
    heap_pop(ws, &top);
    esum -= top.err;
    qe -= top.q28[0] + top.q28[1];
    rc_vec3 ch[4][3];
    midpoints(top.v, ch);
    for (int i = 0; i < 4; i++) {
      memcpy(cl.v, ch[i], sizeof ch[i]);
      cl.self = top.child[i];
      finish_cell(&jb, &cl, top.mixed ? 0.25 * top.err : 0.0);
      heap_push(ws, &cl);
      esum += cl.err;
      qe += cl.q28[0] + cl.q28[1];
    }
  }
  esum = 0.0;
  for (size_t i = 0; i < ws->nheap; i++) {
    for (int k = 0; k < NCOMP; k++) {
      out[k] += ws->heap[i].q28[k];
    }
    esum += ws->heap[i].err;
  }
  double rel = esum / fmax(out[0] + out[1], limit_abs);
  ws->st.max_rel_err = fmax(ws->st.max_rel_err, rel);
  ws->st.err_sum += esum;
}

void rc_pl_integrate_triangle(rc_pl_context *c, const rc_pl_emitter *e, const rc_vec3 v[3],
                              uint32_t facet, double out[8], rc_pl_stats *st) {
  pthread_once(&q7_once, q7_init);
  workspace *ws = &c->ws[0];
  memset(&ws->st, 0, sizeof ws->st);
  rc_vec3 n = rc_v3_normalize(rc_v3_cross(rc_v3_sub(v[1], v[0]), rc_v3_sub(v[2], v[0])));
  integrate(c, ws, e, v, n, facet, out);
  if (st) {
    st->pairs += ws->st.pairs;
    st->cells += ws->st.cells;
    st->rays += ws->st.rays;
    st->capped += ws->st.capped;
    st->max_rel_err = fmax(st->max_rel_err, ws->st.max_rel_err);
  }
}

/* ------------------------------------------------- per-worker entry points */

int rc_pl_nworkers(const rc_pl_context *c) {
  return c->nwork;
}

void rc_pl_q7(double l[7][3], double w[7]) {
  pthread_once(&q7_once, q7_init);
  memcpy(l, q7_l, sizeof q7_l);
  memcpy(w, q7_w, sizeof q7_w);
}

double rc_pl_delta(const rc_pl_context *c) {
  return c->delta;
}

int rc_pl_visible(rc_pl_context *c, int worker, const rc_pl_emitter *e, size_t f, rc_vec3 x) {
  return !blocked(c, &c->ws[worker], e, (uint32_t)f, x, source_point(e, x));
}

void rc_pl_worker_stats_take(rc_pl_context *c, int worker, rc_pl_stats *st) {
  rc_pl_stats *w = &c->ws[worker].st;
  st->pairs += w->pairs;
  st->cells += w->cells;
  st->rays += w->rays;
  st->capped += w->capped;
  st->max_rel_err = fmax(st->max_rel_err, w->max_rel_err);
  memset(w, 0, sizeof *w);
}

/* ----------------------------------------------------------------- workers */

/* One worker of rc_pl_illuminate: facets claimed from c->next (rc_pool_claim). */
static void worker(void *ctx, int w) {
  rc_pl_context *c = ctx;
  workspace *ws = &c->ws[w];
  const rc_mesh *m = c->mesh;
  const rc_pl_emitter *e = c->em;
  for (;;) {
    size_t f = rc_pool_claim(&c->next);
    if (f >= m->nfacet) {
      break;
    }
    double out[NCOMP] = {0};
    c->facet_err[f] = 0.0;
    if (m->area[f] > 0.0 && (uint32_t)f != e->skip_facet && m->part[f] != e->skip_part) {
      rc_vec3 v[3];
      for (int k = 0; k < 3; k++) {
        v[k] = rc_v3_load(m->vert + 3 * (size_t)m->tri[3 * f + (size_t)k]);
      }
      /* this facet's error sum alone (0 + err exactly), kept in facet order */
      double before = ws->st.err_sum;
      ws->st.err_sum = 0.0;
      integrate(c, ws, e, v, rc_v3_load(m->normal + 3 * f), (uint32_t)f, out);
      c->facet_err[f] = ws->st.err_sum;
      ws->st.err_sum = before + c->facet_err[f];
    }
    c->E[2 * f] = out[0];
    c->E[2 * f + 1] = out[1];
    for (int k = 0; k < 6; k++) {
      c->M[6 * f + (size_t)k] = out[2 + k];
    }
  }
}

rc_status rc_pl_illuminate(rc_pl_context *c, const rc_pl_emitter *e, double *E, double *M,
                           rc_pl_stats *st, rc_error *err) {
  rc_status status = RC_OK;
  pthread_once(&q7_once, q7_init);
  c->em = e;
  c->E = E;
  c->M = M;
  atomic_store(&c->next, 0);
  for (int w = 0; w < c->nwork; w++) {
    memset(&c->ws[w].st, 0, sizeof c->ws[w].st);
  }
  int nthr = c->nwork;
  /* no more workers than there are blocks of 4 facets */
  if ((size_t)nthr > c->mesh->nfacet / 4 + 1) {
    nthr = (int)(c->mesh->nfacet / 4 + 1);
  }
  RC_TRY(rc_pool_run(NULL, nthr, worker, c, 0.0, NULL, NULL, err));
  /* a thread that could not be started leaves its facets to the others (the
   * shared counter hands out every facet, rc_pool_run), so nothing is lost */
  if (st) {
    double esum = 0.0;
    for (int w = 0; w < c->nwork; w++) {
      st->pairs += c->ws[w].st.pairs;
      st->cells += c->ws[w].st.cells;
      st->rays += c->ws[w].st.rays;
      st->capped += c->ws[w].st.capped;
      st->max_rel_err = fmax(st->max_rel_err, c->ws[w].st.max_rel_err);
    }
    /* in facet order, not by worker: the same sum at any thread count */
    for (size_t f = 0; f < c->mesh->nfacet; f++) {
      esum += c->facet_err[f];
    }
    if (e->power > 0.0) {
      st->max_emitter_err = fmax(st->max_emitter_err, esum / e->power);
    }
  }
  if (c->bvh) {
    RC_TRY(rc_trace_embree_check(c->bvh, err));
  }
cleanup:
  return status;
}
