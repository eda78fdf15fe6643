/*
 * bench_trace.c -- throughput of the exchange-factor ray tracer (not a test).
 *
 * Scenes (built here with the rc_mesh API):
 *   sphere N : the interior of a closed UV sphere of about N facets (every
 *              ray hits: a closed, incoherent scene);
 *   plates N : the interior of a closed box holding randomly oriented square
 *              plates, about N facets in all (obstructed); the plates radiate
 *              from their front, the box from its inside.
 * For each scene and thread count it prints: the BVH build time; the raw
 * Embree first-hit throughput on the scene's own primary rays (generated up
 * front with rc_trace_primary_rays, then traced with rc_trace_embree_intersect in
 * each mode: rtcIntersect1, rtcIntersect1M streams, rtcIntersect16 packets),
 * and the whole exchange computation (rc_trace_compute in its default mode,
 * streams: sampling, tracing, accumulation, assembly) in rays per second,
 * wall time, peak memory, and its ratio to the raw rtcIntersect1 rate; the
 * same per CPU second (all threads), which load from other processes on a
 * shared machine does not inflate.  --modes adds the exchange in the other
 * two modes.
 *
 * usage: bench_trace [--sizes N,N,..] [--scenes sphere,plates] [--rays R]
 *                    [--rays-large R] [--threads T,T,..] [--raw-rays R]
 *                    [--large-threads T,T,..] [--modes]
 * Defaults: sizes 1e4,1e5,1e6; rays 1000 (256 for 1e6 facets and more);
 * threads 1,2 (only 2 for 1e6 and more unless --large-threads); the raw
 * measurement uses the first 4M primary rays.
 */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "core/rc_clock.h"
#include "core/rc_pool.h"
#include "core/rc_vec.h"
#include "mesh/rc_mesh.h"
#include "scene/rc_scene.h"
#include "trace/rc_embree.h"
#include "trace/rc_trace.h"

/* CPU time of the whole process (all threads), s. */
static double cpu_time(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double peak_rss_gib(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / (1024.0 * 1024.0);
}

static void die(rc_status st, const rc_error *err) {
  if (st != RC_OK) {
    char buf[2048];
    rc_error_format(buf, sizeof buf, err);
    fprintf(stderr, "%s\n", buf);
    exit(1);
  }
}

static uint32_t vert(rc_mesh *m, rc_vec3 p) {
  uint32_t i;
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_add_vertex(m, p, &i, &err), &err);
  return i;
}

static void tri(rc_mesh *m, uint32_t a, uint32_t b, uint32_t c) {
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_add_facet(m, a, b, c, &err), &err);
}

static void part(rc_mesh *m, uint8_t sides) {
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_begin_part(m, &err), &err);
  rc_mesh_set_attributes(m, m->cur_part, 0, 0, sides);
}

static void quad(rc_mesh *m, rc_vec3 p0, rc_vec3 eu, rc_vec3 ev, int nu, int nv) {
  uint32_t base = (uint32_t)m->nvert;
  for (int j = 0; j <= nv; j++) {
    for (int i = 0; i <= nu; i++) {
      vert(m, rc_v3_add(
                  p0, rc_v3_add(rc_v3_scale(eu, (double)i / nu), rc_v3_scale(ev, (double)j / nv))));
    }
  }
  for (int j = 0; j < nv; j++) {
    for (int i = 0; i < nu; i++) {
      uint32_t a = base + (uint32_t)(j * (nu + 1) + i), b = a + 1, c = a + (uint32_t)(nu + 1);
      tri(m, a, b, c + 1);
      tri(m, a, c + 1, c);
    }
  }
}

/* Inward UV sphere of about n facets (2 nlat nlon - 2 nlon). */
static rc_mesh *sphere_scene(size_t n) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_create(&m, 0, &err), &err);
  int nlat = (int)floor(sqrt((double)n / 4.0)), nlon = 2 * nlat;
  part(m, RC_SIDE_FRONT);
  uint32_t north = vert(m, rc_v3(0, 0, 1));
  uint32_t base = (uint32_t)m->nvert;
  for (int k = 1; k < nlat; k++) {
    double th = RC_PI * k / nlat;
    for (int s = 0; s < nlon; s++) {
      double ph = 2 * RC_PI * s / nlon;
      vert(m, rc_v3(sin(th) * cos(ph), sin(th) * sin(ph), cos(th)));
    }
  }
  uint32_t south = vert(m, rc_v3(0, 0, -1));
  for (int s = 0; s < nlon; s++) {
    tri(m, north, base + (uint32_t)((s + 1) % nlon), base + (uint32_t)s);
  }
  for (int k = 1; k < nlat - 1; k++) {
    uint32_t up = base + (uint32_t)((k - 1) * nlon), dn = up + (uint32_t)nlon;
    for (int s = 0; s < nlon; s++) {
      uint32_t s1 = (uint32_t)((s + 1) % nlon);
      tri(m, up + (uint32_t)s, dn + s1, dn + (uint32_t)s);
      tri(m, up + (uint32_t)s, up + s1, dn + s1);
    }
  }
  uint32_t last = base + (uint32_t)((nlat - 2) * nlon);
  for (int s = 0; s < nlon; s++) {
    tri(m, last + (uint32_t)s, last + (uint32_t)((s + 1) % nlon), south);
  }
  die(rc_mesh_end_parts(m, &err), &err);
  return m;
}

static double lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* Box [-1,1]^3 (inside radiating, 12 c^2 facets, about 20 % of n) and
 * plates of 2 x 2 cells (8 facets each, front radiating) for the rest; the
 * plates are grouped into 64 parts (a spacecraft model has tens of parts;
 * the face-to-part rows grow with the number of parts a face sees). */
static rc_mesh *plates_scene(size_t n) {
  rc_mesh *m = NULL;
  rc_error err;
  rc_error_clear(&err);
  die(rc_mesh_create(&m, 0, &err), &err);
  int c = (int)fmax(2.0, floor(sqrt(0.2 * (double)n / 12.0)));
  part(m, RC_SIDE_BACK);
  rc_vec3 lo = rc_v3(-1, -1, -1);
  quad(m, lo, rc_v3(0, 2, 0), rc_v3(2, 0, 0), c, c);
  quad(m, rc_v3(-1, -1, 1), rc_v3(2, 0, 0), rc_v3(0, 2, 0), c, c);
  quad(m, lo, rc_v3(2, 0, 0), rc_v3(0, 0, 2), c, c);
  quad(m, rc_v3(-1, 1, -1), rc_v3(0, 0, 2), rc_v3(2, 0, 0), c, c);
  quad(m, lo, rc_v3(0, 0, 2), rc_v3(0, 2, 0), c, c);
  quad(m, rc_v3(1, -1, -1), rc_v3(0, 2, 0), rc_v3(0, 0, 2), c, c);
  size_t nplates = (n - m->nfacet) / 8;
  double size = 1.2 / cbrt((double)nplates); /* keeps the box about as cluttered at any n */
  uint64_t s = 7;
  for (size_t k = 0; k < nplates; k++) {
    if (k % (nplates / 64 + 1) == 0) {
      part(m, RC_SIDE_FRONT);
    }
    rc_vec3 ctr = rc_v3(1.8 * lcg(&s) - 0.9, 1.8 * lcg(&s) - 0.9, 1.8 * lcg(&s) - 0.9);
    rc_vec3 a = rc_v3_normalize(rc_v3(lcg(&s) - 0.5, lcg(&s) - 0.5, lcg(&s) - 0.5));
    rc_vec3 b = rc_v3_normalize(rc_v3(lcg(&s) - 0.5, lcg(&s) - 0.5, lcg(&s) - 0.5));
    b = rc_v3_normalize(rc_v3_sub(b, rc_v3_scale(a, rc_v3_dot(a, b))));
    rc_vec3 eu = rc_v3_scale(a, size), ev = rc_v3_scale(b, size);
    quad(m, rc_v3_sub(ctr, rc_v3_scale(rc_v3_add(eu, ev), 0.5)), eu, ev, 2, 2);
  }
  die(rc_mesh_end_parts(m, &err), &err);
  return m;
}

/* Raw first-hit throughput: T workers of the thread pool claiming chunks of
 * RAW_CHUNK rays, each traced in waves of 64 (as the exchange computation's
 * waves). */
#define RAW_CHUNK 4096
typedef struct raw_job {
  const rc_trace_embree *bvh;
  rc_trace_embree_ray *rays;
  size_t n;
  rc_trace_embree_mode mode;
  atomic_size_t next; /* next chunk */
} raw_job;

static void raw_main(void *ctx, int w) {
  raw_job *j = ctx;
  (void)w;
  for (;;) {
    size_t c = rc_pool_claim(&j->next);
    if (c >= (j->n + RAW_CHUNK - 1) / RAW_CHUNK) {
      break;
    }
    size_t end = (c + 1) * RAW_CHUNK < j->n ? (c + 1) * RAW_CHUNK : j->n;
    for (size_t i = c * RAW_CHUNK; i < end; i += 64) {
      size_t k = end - i < 64 ? end - i : 64;
      rc_trace_embree_intersect(j->bvh, j->rays + i, k, j->mode);
    }
  }
}

/* Rays per second of wall time; *cpu_rate: per second of CPU time (all
 * threads), which other processes on the machine do not inflate. */
static double raw_rate(const rc_trace_embree *bvh, const float *org, const float *dir, size_t n,
                       int threads, rc_trace_embree_mode mode, rc_trace_embree_ray *rays,
                       double *cpu_rate) {
  for (size_t i = 0; i < n; i++) {
    memcpy(rays[i].org, org + 3 * i, 3 * sizeof(float));
    memcpy(rays[i].dir, dir + 3 * i, 3 * sizeof(float));
    rays[i].tnear = 0.0f;
    rays[i].tfar = INFINITY;
  }
  raw_job job = {bvh, rays, n, mode, 0};
  atomic_init(&job.next, 0);
  rc_error err;
  memset(&err, 0, sizeof err);
  double t0 = rc_clock_s(), c0 = cpu_time();
  die(rc_pool_run(NULL, threads, raw_main, &job, 0.0, NULL, NULL, &err), &err);
  if (cpu_rate) {
    *cpu_rate = (double)n / (cpu_time() - c0);
  }
  return (double)n / (rc_clock_s() - t0);
}

static int parse_list(const char *s, double *v, int max) {
  int n = 0;
  while (*s && n < max) {
    char *end;
    v[n++] = strtod(s, &end);
    s = *end == ',' ? end + 1 : end;
    if (end == s && *s) {
      break;
    }
  }
  return n;
}

int main(int argc, char **argv) {
  double sizes[8] = {1e4, 1e5, 1e6}, threads[8] = {1, 2}, large_threads[8] = {2};
  int nsizes = 3, nthreads = 2, nlarge = 1, scenes = 3, modes = 0;
  size_t rays = 1000, rays_large = 256, raw_cap = 4000000;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : "";
    if (strcmp(a, "--sizes") == 0) {
      nsizes = parse_list(v, sizes, 8);
      i++;
    } else if (strcmp(a, "--threads") == 0) {
      nthreads = parse_list(v, threads, 8);
      i++;
    } else if (strcmp(a, "--large-threads") == 0) {
      nlarge = parse_list(v, large_threads, 8);
      i++;
    } else if (strcmp(a, "--rays") == 0) {
      rays = (size_t)atol(v);
      i++;
    } else if (strcmp(a, "--rays-large") == 0) {
      rays_large = (size_t)atol(v);
      i++;
    } else if (strcmp(a, "--raw-rays") == 0) {
      raw_cap = (size_t)atol(v);
      i++;
    } else if (strcmp(a, "--scenes") == 0) {
      scenes = (strstr(v, "sphere") ? 1 : 0) | (strstr(v, "plates") ? 2 : 0);
      i++;
    } else if (strcmp(a, "--modes") == 0) {
      modes = 1;
    } else {
      fprintf(stderr,
              "usage: %s [--sizes N,..] [--scenes sphere,plates] [--rays R] "
              "[--rays-large R] [--threads T,..] [--large-threads T,..] [--raw-rays R] "
              "[--modes]\n",
              argv[0]);
      return 2;
    }
  }
  printf("bench_trace: Embree %s\n", rc_trace_embree_version());
  printf("Mrays/s. raw: Embree on the scene's own primary rays (1: rtcIntersect1, 1M: streams,\n"
         "16: packets); exch: the whole exchange computation (rc_trace_compute, default mode:\n"
         "streams); ratio = exch / raw 1. The 'per CPU s' columns divide by CPU time of all "
         "threads instead of wall time,\n"
         "which the other processes on a shared machine do not inflate.\n");
  printf("%-7s %8s %4s %6s | %7s | %7s %7s %7s | %7s %7s %6s | %7s %7s %6s | %6s %7s\n", "scene",
         "facets", "thr", "rays", "BVH s", "raw 1", "raw 1M", "raw 16", "exch", "wall s", "ratio",
         "raw/cpu", "exc/cpu", "ratio", "Mrays", "RSS GiB");
  for (int sc = 0; sc < 2; sc++) {
    if (!(scenes & (1 << sc))) {
      continue;
    }
    for (int k = 0; k < nsizes; k++) {
      size_t n = (size_t)sizes[k];
      rc_mesh *m = sc == 0 ? sphere_scene(n) : plates_scene(n);
      int large = m->nfacet >= 500000;
      size_t r = large ? rays_large : rays;
      double *tl = large ? large_threads : threads;
      int nt = large ? nlarge : nthreads;
      rc_trace_options o;
      rc_trace_options_default(&o);
      o.rays = r;
      /* primary rays up front, for the raw measurement */
      size_t cap = raw_cap, got = 0;
      float *org = malloc(3 * cap * sizeof *org), *dir = malloc(3 * cap * sizeof *dir);
      rc_trace_embree_ray *er = malloc(cap * sizeof *er);
      if (!org || !dir || !er) {
        fprintf(stderr, "out of memory\n");
        return 1;
      }
      rc_error err;
      rc_error_clear(&err);
      /* rays of faces spread over the scene: 64 runs of consecutive faces,
       * evenly spaced, in the order the exchange computation traces them */
      size_t nface = 2 * m->nfacet, want_faces = cap / r + 1;
      size_t run = want_faces / 64 ? want_faces / 64 : 1, gap = nface / 64;
      for (size_t f = 0; f < nface && got < cap; f += (gap > run ? gap : run)) {
        size_t nr = 0;
        die(rc_trace_primary_rays(m, &o, f, f + run, org + 3 * got, dir + 3 * got, cap - got, &nr,
                                  &err),
            &err);
        got += nr;
      }
      for (int t = 0; t < nt; t++) {
        int th = (int)tl[t];
        rc_trace_embree *bvh = NULL;
        double t0 = rc_clock_s();
        die(rc_trace_embree_create(&bvh, m, th, &err), &err);
        double tb = rc_clock_s() - t0;
        double c1, cm = (double)NAN, cp = (double)NAN;
        double r1 = raw_rate(bvh, org, dir, got, th, RC_EMBREE_SINGLE, er, &c1);
        double rm =
            modes ? raw_rate(bvh, org, dir, got, th, RC_EMBREE_STREAM, er, &cm) : (double)NAN;
        double rp =
            modes ? raw_rate(bvh, org, dir, got, th, RC_EMBREE_PACKET, er, &cp) : (double)NAN;
        rc_trace_embree_destroy(&bvh);
        o.threads = th;
        rc_trace_result *res = NULL;
        double w0 = rc_clock_s(), cc0 = cpu_time();
        die(rc_trace_compute(&res, m, NULL, NULL, 0, &o, &err), &err);
        double wall = rc_clock_s() - w0, cpu = cpu_time() - cc0;
        double rate = (double)res->rays_traced / res->trace_seconds;
        double crate = (double)res->rays_traced / cpu;
        printf("%-7s %8zu %4d %6zu | %7.3f | %7.2f %7.2f %7.2f | %7.2f %7.2f %6.3f | %7.2f %7.2f "
               "%6.3f | %6.1f %7.2f\n",
               sc == 0 ? "sphere" : "plates", m->nfacet, th, r, tb, r1 * 1e-6, rm * 1e-6, rp * 1e-6,
               rate * 1e-6, wall, rate / r1, c1 * 1e-6, crate * 1e-6, crate / c1,
               (double)res->rays_traced * 1e-6, peak_rss_gib());
        if (modes) {
          printf("%-7s %8s %4d %6s   raw per CPU second: rtcIntersect1 %.2f, 1M %.2f, 16 %.2f\n",
                 "", "", th, "", c1 * 1e-6, cm * 1e-6, cp * 1e-6);
        }
        fflush(stdout);
        if (modes && !large) {
          for (int md = 0; md <= 2; md += 2) { /* the default run used streams (1) */
            rc_trace_options om = o;
            om.intersect = md;
            rc_trace_result *q = NULL;
            double q0 = cpu_time();
            die(rc_trace_compute(&q, m, NULL, NULL, 0, &om, &err), &err);
            double qc = cpu_time() - q0;
            printf("%-7s %8s %4d %6s   exchange with %s: %.2f Mrays/s wall, %.2f per CPU s\n", "",
                   "", th, "", md == 0 ? "rtcIntersect1" : "rtcIntersect16",
                   (double)q->rays_traced / q->trace_seconds * 1e-6,
                   (double)q->rays_traced / qc * 1e-6);
            rc_trace_destroy(&q);
          }
        }
        rc_trace_destroy(&res);
      }
      free(org);
      free(dir);
      free(er);
      rc_mesh_destroy(&m);
    }
  }
  return 0;
}
