/*
 * bench_radiosity.c -- the radiosity solve (not a test): assembly, CHOLMOD
 * analyse / factorise / solve and nnz(L), side by side with dense LAPACK
 * Cholesky (dpotrf/dpotrs, OpenBLAS) on the same matrix in the same run,
 * and the per-part force-per-watt solves after the rays.
 *
 * Scene: a rough plate, a height field z = a sin(k x) sin(k y) over an
 * m x m grid (2 m^2 facets, front faces up, rho_d = 0.5): every facet sees
 * its neighbours in the bumps, as on a spacecraft, so the system is sparse
 * but coupled. Rays per face: 64 (the factor's cost does not depend on it
 * beyond the sparsity pattern).
 *
 * usage: bench_radiosity [--sizes N,N,...] [--rays R] [--dense-max N]
 * Defaults: sizes 1e3,1e4,1e5 faces; dense LAPACK up to 16000 unknowns.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "force/rc_force.h"
#include "mesh/rc_mesh.h"
#include "radiosity/rc_radiosity.h"
#include "scene/rc_scene.h"
#include "trace/rc_trace.h"

/* LAPACK (Fortran interface, provided by OpenBLAS's liblapack). */
extern void dpotrf_(const char *uplo, const int *n, double *a, const int *lda, int *info);
extern void dpotrs_(const char *uplo, const int *n, const int *nrhs, const double *a,
                    const int *lda, double *b, const int *ldb, int *info);

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(rc_status st, const rc_error *err) {
  if (st != RC_OK) {
    char buf[2048];
    rc_error_format(buf, sizeof buf, err);
    fprintf(stderr, "%s\n", buf);
    exit(1);
  }
}

/* m x m cells of a bumpy plate, split into `nparts` strips along x. */
static rc_mesh *rough_plate(size_t m, size_t nparts) {
  rc_mesh *mesh = NULL;
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_create(&mesh, 0, &err), &err);
  const double L = 1.0, amp = 0.08, k = 2.0 * RC_PI * 6.0 / L;
  for (size_t j = 0; j <= m; j++) {
    for (size_t i = 0; i <= m; i++) {
      double x = L * (double)i / (double)m, y = L * (double)j / (double)m;
      die(rc_mesh_add_vertex(mesh, rc_v3(x, y, amp * sin(k * x) * sin(k * y)), NULL, &err), &err);
    }
  }
  for (size_t p = 0; p < nparts; p++) {
    die(rc_mesh_begin_part(mesh, &err), &err);
    rc_mesh_set_attributes(mesh, (uint32_t)p, 0, 1, RC_SIDE_FRONT);
    size_t i0 = p * m / nparts, i1 = (p + 1) * m / nparts;
    for (size_t j = 0; j < m; j++) {
      for (size_t i = i0; i < i1; i++) {
        uint32_t a = (uint32_t)(j * (m + 1) + i), b = a + 1, c = a + (uint32_t)(m + 1), d = c + 1;
        die(rc_mesh_add_facet(mesh, a, b, d, &err), &err);
        die(rc_mesh_add_facet(mesh, a, d, c, &err), &err);
      }
    }
  }
  die(rc_mesh_end_parts(mesh, &err), &err);
  return mesh;
}

static void run(size_t target_faces, size_t rays, size_t dense_max) {
  rc_error err;
  rc_error_clear(&err);
  size_t m = (size_t)ceil(sqrt((double)target_faces / 2.0));
  const size_t nparts = 10;
  rc_mesh *mesh = rough_plate(m, nparts);
  /* materials: 0 = front (rho_d 0.5, rho_s 0), 1 = back */
  double diffuse[2] = {0.5, 0.5}, specular[2] = {0.0, 0.0}, phong[2] = {1, 1};
  rc_trace_options topt;
  rc_trace_options_default(&topt);
  topt.rays = rays;
  topt.specular = 0;
  rc_trace_result *tr = NULL;
  double t0 = now();
  die(rc_trace_compute(&tr, mesh, specular, phong, 2, &topt, &err), &err);
  double t_trace = now() - t0;
  die(rc_trace_symmetrize(tr, mesh, specular, 2, RC_TRACE_DIRECT, NULL, &err), &err);
  rc_radiosity_optics optics;
  die(rc_radiosity_optics_create(&optics, mesh, diffuse, specular, 2, &err), &err);
  rc_radiosity *rad = NULL;
  t0 = now();
  die(rc_radiosity_create(&rad, mesh, tr, RC_TRACE_DIRECT, &optics, NULL, &err), &err);
  double t_create = now() - t0;
  rc_spd_info info;
  rc_radiosity_get_info(rad, &info);
  size_t n = rc_radiosity_unknowns(rad), nface = tr->nface;
  /* emission: part p emits 1 W (column p), plus all parts together (column nparts) */
  size_t nrhs = nparts + 1;
  double *E = calloc(nface * nrhs, sizeof *E), *J = calloc(nface * nrhs, sizeof *J);
  double *area = calloc(nparts, sizeof *area);
  for (size_t f = 0; f < mesh->nfacet; f++) {
    area[mesh->part[f]] += mesh->area[f];
  }
  for (size_t f = 0; f < mesh->nfacet; f++) {
    size_t p = mesh->part[f];
    E[p * nface + 2 * f] = 1.0 / area[p];
    E[nparts * nface + 2 * f] = 1.0 / area[p];
  }
  t0 = now();
  die(rc_radiosity_solve(rad, J, E, 1, &err), &err);
  double t_solve1 = now() - t0;
  /* force per watt of every part: nparts solves in one call, and the books */
  t0 = now();
  die(rc_radiosity_solve(rad, J, E, nrhs, &err), &err);
  double com[3] = {0.5, 0.5, 0};
  for (size_t p = 0; p < nrhs; p++) {
    rc_force_result res;
    die(rc_force_compute(&res, mesh, tr, RC_TRACE_DIRECT, &optics, E + p * nface, J + p * nface,
                         com, 0, &err),
        &err);
    rc_force_result_free(&res);
  }
  double t_fpw = now() - t0;
  double assembly = t_create - info.analyse_s - info.factorise_s;
  printf("%8zu faces %8zu unknowns  nnz(A) %10.0f  nnz(L) %11.0f (%s)\n", nface / 2, n, info.nnz_a,
         info.nnz_l, info.method);
  printf("   trace %.2f s | assembly %.3f s, analyse %.3f s, factorise %.3f s, solve %.4f s | "
         "force per watt of %zu parts + total: %.3f s\n",
         t_trace, assembly, info.analyse_s, info.factorise_s, t_solve1, nparts, t_fpw);
  if (n <= dense_max) {
    rc_spd_matrix a;
    const size_t *face;
    rc_radiosity_get_matrix(rad, &a, &face);
    double *D = calloc(n * n, sizeof *D), *b = malloc(n * sizeof *b);
    for (size_t c = 0; c < n; c++) {
      for (int64_t k = a.colptr[c]; k < a.colptr[c + 1]; k++) {
        D[c * n + (size_t)a.row[k]] = a.val[k]; /* column-major, upper triangle */
      }
    }
    /* right-hand side of column 0 from the solved J: b = A J (same system) */
    for (size_t u = 0; u < n; u++) {
      b[u] = 0;
    }
    for (size_t c = 0; c < n; c++) {
      for (int64_t k = a.colptr[c]; k < a.colptr[c + 1]; k++) {
        size_t r = (size_t)a.row[k];
        b[r] += a.val[k] * J[face[c]];
        if (r != c) {
          b[c] += a.val[k] * J[face[r]];
        }
      }
    }
    int ni = (int)n, info_l = 0, one = 1;
    t0 = now();
    dpotrf_("U", &ni, D, &ni, &info_l);
    double t_dense_f = now() - t0;
    t0 = now();
    dpotrs_("U", &ni, &one, D, &ni, b, &ni, &info_l);
    double t_dense_s = now() - t0;
    double worst = 0;
    for (size_t u = 0; u < n; u++) {
      worst = fmax(worst, fabs(b[u] - J[face[u]]) / fmax(fabs(J[face[u]]), 1e-300));
    }
    printf("   dense LAPACK: dpotrf %.3f s, dpotrs %.4f s (info %d) | CHOLMOD factorise is %.1fx "
           "faster, solve %.1fx | max rel. difference of J %.1e\n",
           t_dense_f, t_dense_s, info_l, t_dense_f / fmax(info.factorise_s, 1e-9),
           t_dense_s / fmax(t_solve1, 1e-9), worst);
    free(D);
    free(b);
  } else {
    printf("   dense LAPACK: skipped (%zu unknowns > --dense-max %zu: %.1f GB)\n", n, dense_max,
           (double)n * (double)n * 8e-9);
  }
  free(E);
  free(J);
  free(area);
  rc_radiosity_destroy(&rad);
  rc_radiosity_optics_free(&optics);
  rc_trace_destroy(&tr);
  rc_mesh_destroy(&mesh);
}

int main(int argc, char **argv) {
  size_t sizes[16] = {1000, 10000, 100000}, nsizes = 3, rays = 64, dense_max = 16000;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (strcmp(argv[i], "--sizes") == 0) {
      nsizes = 0;
      for (char *p = strtok(argv[i + 1], ","); p && nsizes < 16; p = strtok(NULL, ",")) {
        sizes[nsizes++] = (size_t)atof(p);
      }
    } else if (strcmp(argv[i], "--rays") == 0) {
      rays = (size_t)atol(argv[i + 1]);
    } else if (strcmp(argv[i], "--dense-max") == 0) {
      dense_max = (size_t)atol(argv[i + 1]);
    }
  }
  printf("radiosity benchmark: rough plate, rho_d 0.5, %zu rays/face\n", rays);
  for (size_t k = 0; k < nsizes; k++) {
    run(sizes[k], rays, dense_max);
  }
  return 0;
}
