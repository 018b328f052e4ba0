/* GMLS point clouds: Cartesian, jittered, quasi-uniform random; sphere surfaces from
 * common/shape.h. */
#include "gmls.h"
#include "shape.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

/* splitmix64: a small deterministic generator (state passed by the caller, no globals). */
static double rng_uniform(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

static int cloud_alloc(susp_ctx *ctx, int dim, int n, int surface, gmls_cloud *c) {
  memset(c, 0, sizeof(*c));
  SUSP_CHECK(ctx, dim == 2 || dim == 3, SUSP_ERR_INPUT, "cloud dimension %d is not 2 or 3", dim);
  SUSP_CHECK(ctx, n > 0, SUSP_ERR_INPUT, "cloud needs a positive number of points (%d)", n);
  c->dim = dim;
  c->n = n;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * dim, sizeof(double), &c->x));
  if (surface) {
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * dim, sizeof(double), &c->normal));
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(double), &c->area));
  }
  return SUSP_OK;
}

void gmls_cloud_free(gmls_cloud *c) {
  if (!c) return;
  susp_free(&c->x);
  susp_free(&c->normal);
  susp_free(&c->area);
  memset(c, 0, sizeof(*c));
}

static int check_box(susp_ctx *ctx, int dim, const double lo[3], const double hi[3]) {
  for (int k = 0; k < dim; k++)
    SUSP_CHECK(ctx, hi[k] > lo[k], SUSP_ERR_INPUT, "cloud box: hi[%d] = %g <= lo = %g", k, hi[k],
               lo[k]);
  return SUSP_OK;
}

int gmls_cloud_jittered(susp_ctx *ctx, int dim, const int np[3], const double lo[3],
                        const double hi[3], double jitter, unsigned long seed, gmls_cloud *c) {
  SUSP_CALL(ctx, check_box(ctx, dim, lo, hi));
  SUSP_CHECK(ctx, jitter >= 0.0 && jitter < 1.0, SUSP_ERR_INPUT, "jitter %g not in [0, 1)", jitter);
  long n = 1;
  for (int k = 0; k < dim; k++) {
    SUSP_CHECK(ctx, np[k] >= 1, SUSP_ERR_INPUT, "cloud: %d points in direction %d", np[k], k);
    n *= np[k];
  }
  SUSP_CHECK(ctx, n < 2147483647L / 3, SUSP_ERR_INPUT, "cloud: %ld points is too many", n);
  SUSP_CALL(ctx, cloud_alloc(ctx, dim, (int)n, 0, c));
  uint64_t st = 0x5eed0000ULL + seed;
  const int nz = dim == 3 ? np[2] : 1;
  long i = 0;
  for (int kz = 0; kz < nz; kz++)
    for (int ky = 0; ky < np[1]; ky++)
      for (int kx = 0; kx < np[0]; kx++, i++) {
        const int idx[3] = {kx, ky, kz};
        for (int k = 0; k < dim; k++) {
          const double h = (hi[k] - lo[k]) / np[k];
          const double u = jitter > 0.0 ? jitter * (rng_uniform(&st) - 0.5) : 0.0;
          c->x[i * dim + k] = lo[k] + h * (idx[k] + 0.5 + u);
        }
      }
  return SUSP_OK;
}

int gmls_cloud_cartesian(susp_ctx *ctx, int dim, const int np[3], const double lo[3],
                         const double hi[3], gmls_cloud *c) {
  return gmls_cloud_jittered(ctx, dim, np, lo, hi, 0.0, 0, c);
}

/* Dart throwing on a grid of cells of side >= the separation (neighbouring cells only). */
typedef struct dart_grid {
  int nc[3];
  double lo[3], h[3];
  int *head; /* [ncell] first point of a cell, -1 if none */
  int *next; /* [n] */
} dart_grid;

static int dart_cell(const dart_grid *g, int dim, const double *x, int c[3]) {
  c[0] = c[1] = c[2] = 0;
  for (int k = 0; k < dim; k++) {
    c[k] = (int)floor((x[k] - g->lo[k]) / g->h[k]);
    if (c[k] >= g->nc[k]) c[k] = g->nc[k] - 1;
    if (c[k] < 0) c[k] = 0;
  }
  return c[0] + g->nc[0] * (c[1] + g->nc[1] * c[2]);
}

static int dart_free(const dart_grid *g, int dim, const double *pts, const double *x,
                     double d2min) {
  int c[3] = {0, 0, 0};
  dart_cell(g, dim, x, c);
  const int zlo = dim == 3 ? c[2] - 1 : 0, zhi = dim == 3 ? c[2] + 1 : 0;
  for (int cz = zlo; cz <= zhi; cz++)
    for (int cy = c[1] - 1; cy <= c[1] + 1; cy++)
      for (int cx = c[0] - 1; cx <= c[0] + 1; cx++) {
        if (cx < 0 || cy < 0 || cz < 0 || cx >= g->nc[0] || cy >= g->nc[1] || cz >= g->nc[2])
          continue;
        for (int j = g->head[cx + g->nc[0] * (cy + g->nc[1] * cz)]; j >= 0; j = g->next[j]) {
          double d2 = 0.0;
          for (int k = 0; k < dim; k++)
            d2 += (pts[j * dim + k] - x[k]) * (pts[j * dim + k] - x[k]);
          if (d2 < d2min) return 0;
        }
      }
  return 1;
}

int gmls_cloud_random(susp_ctx *ctx, int dim, int n, const double lo[3], const double hi[3],
                      unsigned long seed, gmls_cloud *c) {
  SUSP_CALL(ctx, check_box(ctx, dim, lo, hi));
  SUSP_CALL(ctx, cloud_alloc(ctx, dim, n, 0, c));
  double vol = 1.0;
  for (int k = 0; k < dim; k++)
    vol *= hi[k] - lo[k];
  const double sep = 0.6 * pow(vol / n, 1.0 / dim);
  dart_grid g = {{1, 1, 1}, {0, 0, 0}, {1, 1, 1}, NULL, NULL};
  long ncell = 1;
  for (int k = 0; k < dim; k++) {
    g.nc[k] = (int)fmax(1.0, floor((hi[k] - lo[k]) / sep));
    g.lo[k] = lo[k];
    g.h[k] = (hi[k] - lo[k]) / g.nc[k];
    ncell *= g.nc[k];
  }
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)ncell, sizeof(int), &g.head));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n, sizeof(int), &g.next));
  for (long q = 0; q < ncell; q++)
    g.head[q] = -1;
  uint64_t st = 0xda27ULL + seed;
  int m = 0;
  for (long tries = 0; m < n && tries < 1000L * n; tries++) {
    double x[3] = {0, 0, 0};
    for (int k = 0; k < dim; k++)
      x[k] = lo[k] + (hi[k] - lo[k]) * rng_uniform(&st);
    if (!dart_free(&g, dim, c->x, x, sep * sep)) continue;
    int cc[3] = {0, 0, 0};
    const int cell = dart_cell(&g, dim, x, cc);
    for (int k = 0; k < dim; k++)
      c->x[m * dim + k] = x[k];
    g.next[m] = g.head[cell];
    g.head[cell] = m++;
  }
  susp_free(&g.head);
  susp_free(&g.next);
  SUSP_CHECK(ctx, m == n, SUSP_ERR_INTERNAL, "dart throwing placed %d of %d points", m, n);
  return SUSP_OK;
}

/* The surface point set of common/shape.h (Fibonacci set with outward normals and area
 * weights, see shape.c), shifted to the centre. */
int gmls_cloud_sphere(susp_ctx *ctx, int n, const double centre[3], double radius, gmls_cloud *c) {
  susp_shape sh;
  SUSP_CALL(ctx, susp_shape_sphere(ctx, radius, &sh));
  SUSP_CALL(ctx, cloud_alloc(ctx, 3, n, 1, c));
  SUSP_CALL(ctx, susp_shape_sample_surface(&sh, n, c->x, c->normal, c->area));
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++)
      c->x[3 * i + k] += centre[k];
  return SUSP_OK;
}
