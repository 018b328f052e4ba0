/* Helpers for the GMLS tests: polynomials with exact derivatives, smooth test fields,
 * operator application to data and error norms. Header-only (static functions). */
#ifndef SUSP_GMLS_TEST_UTIL_H
#define SUSP_GMLS_TEST_UTIL_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gmls.h"
#include "susp_test.h"

enum { TPOLY_MAX = 120 }; /* monomials of degree <= 7 in 3D */

/* p(x) = sum_q c[q] x^e[q] */
typedef struct tpoly {
  int n;
  int e[TPOLY_MAX][3];
  double c[TPOLY_MAX];
} tpoly;

static inline uint64_t *tu_rng_state(uint64_t *s) {
  return s;
}
static inline double tu_uniform(uint64_t *s) {
  uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (double)(z >> 11) * 0x1.0p-53;
}

/* Random polynomial of total degree <= m (coefficients in [-1, 1]). */
static inline void tpoly_random(int dim, int m, uint64_t *st, tpoly *p) {
  p->n = 0;
  for (int d = 0; d <= m; d++)
    for (int a = d; a >= 0; a--)
      for (int b = d - a; b >= 0; b--) {
        const int c = d - a - b;
        if (dim == 2 && c) continue;
        p->e[p->n][0] = a;
        p->e[p->n][1] = b;
        p->e[p->n][2] = c;
        p->c[p->n++] = 2.0 * tu_uniform(st) - 1.0;
      }
}

static inline double tu_ipow(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; i++)
    r *= x;
  return r;
}

/* d^k p / dx^k0 dy^k1 dz^k2 at x (x[2] ignored in 2D if all e[2] = 0). */
static inline double tpoly_deriv(const tpoly *p, const int k[3], const double *x, int dim) {
  double s = 0.0;
  for (int q = 0; q < p->n; q++) {
    double t = p->c[q];
    for (int d = 0; d < 3; d++) {
      const int e = p->e[q][d];
      if (e < k[d]) {
        t = 0.0;
        break;
      }
      for (int i = 0; i < k[d]; i++)
        t *= (e - i);
      t *= (d < dim) ? tu_ipow(x[d], e - k[d]) : (e - k[d] == 0 ? 1.0 : 0.0);
    }
    s += t;
  }
  return s;
}

/* Apply a CSR operator to data u and return max_t |A u - exact| over rows. */
static inline double tu_max_err(const gmls_csr *a, const double *u, const double *exact) {
  double *y = malloc(sizeof(double) * (size_t)a->nrows);
  gmls_csr_apply(a, u, y);
  double e = 0.0;
  for (int r = 0; r < a->nrows; r++)
    e = fmax(e, fabs(y[r] - exact[r]));
  free(y);
  return e;
}

static inline double tu_max_abs(const double *v, int n) {
  double e = 0.0;
  for (int i = 0; i < n; i++)
    e = fmax(e, fabs(v[i]));
  return e;
}

/* Observed order from errors e1 (spacing h1) and e2 (h2). */
static inline double tu_rate(double e1, double e2, double h1, double h2) {
  return log(e1 / e2) / log(h1 / h2);
}

/* Indices of nsel targets: the cloud points nearest to random points in the ball of radius
 * rad around c (distinct; deterministic). tx gets their positions. */
static inline void tu_pick_targets(const gmls_cloud *cl, int nsel, const double c[3], double rad,
                                   uint64_t seed, int *idx, double *tx) {
  uint64_t st = seed;
  const int dim = cl->dim;
  for (int s = 0; s < nsel; s++) {
    double y[3] = {0, 0, 0};
    for (;;) {
      double r2 = 0.0;
      for (int k = 0; k < dim; k++) {
        y[k] = 2.0 * tu_uniform(&st) - 1.0;
        r2 += y[k] * y[k];
      }
      if (r2 <= 1.0) break;
    }
    for (int k = 0; k < dim; k++)
      y[k] = c[k] + rad * y[k];
    int best = -1;
    double bd = INFINITY;
    for (int j = 0; j < cl->n; j++) {
      int used = 0;
      for (int q = 0; q < s; q++)
        used |= idx[q] == j;
      if (used) continue;
      double d2 = 0.0;
      for (int k = 0; k < dim; k++)
        d2 += (cl->x[j * dim + k] - y[k]) * (cl->x[j * dim + k] - y[k]);
      if (d2 < bd) {
        bd = d2;
        best = j;
      }
    }
    idx[s] = best;
    for (int k = 0; k < dim; k++)
      tx[s * dim + k] = cl->x[best * dim + k];
  }
}

/* ---- smooth fields: f_c(x) = Im exp(z_c . x), z_c complex; d^e f_c = Im(z_c^e exp(z_c . x)) */
#include <complex.h>

typedef struct tfield {
  int divfree; /* 1: u = curl A (3D) or (d_y psi, -d_x psi) (2D) with A_c = f_c */
  double complex z[3][3];
} tfield;

static inline void tfield_default(tfield *f, int divfree) {
  const double zr[3][3] = {{0.5, -0.3, 0.2}, {-0.4, 0.6, 0.3}, {0.2, 0.3, -0.5}};
  const double zi[3][3] = {{1.3, 2.0, -1.0}, {-1.1, 0.7, 1.7}, {0.9, -1.6, 1.2}};
  f->divfree = divfree;
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < 3; k++)
      f->z[c][k] = zr[c][k] + zi[c][k] * _Complex_I;
}

static inline double tfield_base(const tfield *f, int c, const int e[3], const double *x, int dim) {
  double complex arg = 0, pre = 1;
  for (int k = 0; k < dim; k++) {
    arg += f->z[c][k] * x[k];
    for (int q = 0; q < e[k]; q++)
      pre *= f->z[c][k];
  }
  for (int k = dim; k < 3; k++)
    if (e[k]) return 0.0;
  return cimag(pre * cexp(arg));
}

/* d^e u_l at x. */
static inline double tfield_deriv(const void *fv, int l, const int e[3], const double *x, int dim) {
  const tfield *f = fv;
  if (!f->divfree) return tfield_base(f, l, e, x, dim);
  int e1[3] = {e[0], e[1], e[2]}, e2[3] = {e[0], e[1], e[2]};
  if (dim == 2) { /* u_0 = d_1 psi, u_1 = -d_0 psi */
    e1[l == 0 ? 1 : 0]++;
    return (l == 0 ? 1.0 : -1.0) * tfield_base(f, 0, e1, x, dim);
  }
  const int a = (l + 1) % 3, b = (l + 2) % 3; /* u_l = d_a A_b - d_b A_a */
  e1[a]++;
  e2[b]++;
  return tfield_base(f, b, e1, x, dim) - tfield_base(f, a, e2, x, dim);
}

typedef double (*tu_deriv_fn)(const void *f, int comp, const int e[3], const double *x, int dim);

static inline double tu_d1(tu_deriv_fn D, const void *f, int l, int k, const double *x, int dim) {
  int e[3] = {0, 0, 0};
  if (k >= 0) e[k] = 1;
  return D(f, l, e, x, dim);
}

static inline double tu_lap(tu_deriv_fn D, const void *f, int l, const double *x, int dim) {
  double s = 0.0;
  for (int k = 0; k < dim; k++) {
    int e[3] = {0, 0, 0};
    e[k] = 2;
    s += D(f, l, e, x, dim);
  }
  return s;
}

/* Exact output o of operator op at x for data with nd components. */
static inline double tu_exact_op(gmls_op op, int o, tu_deriv_fn D, const void *f, int nd,
                                 const double *x, int dim) {
  switch (op) {
  case GMLS_OP_VALUE:
    return tu_d1(D, f, o, -1, x, dim);
  case GMLS_OP_GRAD:
    return nd == 1 ? tu_d1(D, f, 0, o, x, dim) : tu_d1(D, f, o / dim, o % dim, x, dim);
  case GMLS_OP_DIV: {
    double s = 0.0;
    for (int k = 0; k < dim; k++)
      s += tu_d1(D, f, k, k, x, dim);
    return s;
  }
  case GMLS_OP_CURL: {
    const int a = dim == 3 ? (o + 1) % 3 : 0, b = dim == 3 ? (o + 2) % 3 : 1;
    return tu_d1(D, f, b, a, x, dim) - tu_d1(D, f, a, b, x, dim);
  }
  case GMLS_OP_LAPLACIAN:
  case GMLS_OP_STAG_LAPLACIAN:
    return tu_lap(D, f, o, x, dim);
  case GMLS_OP_CURLCURL: { /* curl curl u = grad div u - lap u (-lap u for div-free data) */
    double s = -tu_lap(D, f, o, x, dim);
    for (int k = 0; k < dim; k++) {
      int e[3] = {0, 0, 0};
      e[o]++;
      e[k]++;
      s += D(f, k, e, x, dim);
    }
    return s;
  }
  default:
    return NAN;
  }
}

/* ---- h-refinement study ---------------------------------------------------------------- */
enum { TU_MAX_RES = 6 };

typedef struct tu_conv {
  gmls_params p; /* dim, basis, degree, support ... (domain may be set) */
  double jitter; /* 0: Cartesian */
  int nres;
  int ns[TU_MAX_RES];    /* points per direction in [0, 1]^dim */
  double centre[3], rad; /* targets: cloud points nearest to random points in this ball */
  int ntgt;
  const gmls_op *ops;
  int nops;
  tu_deriv_fn D;
  const void *f;
} tu_conv;

/* The common 3D refinement study: nres levels of 10, 14, 20, 28, 40, 56 points per direction
 * in [0, 1]^3, 40 targets near the centre (radius 0.15), exact derivatives from field f.
 * Callers change what differs (ntgt, centre, rad) afterwards. */
static inline void tu_conv_setup(tu_conv *c, gmls_basis basis, int m, double jitter, int nres,
                                 const gmls_op *ops, int nops, const tfield *f) {
  static const int ns[6] = {10, 14, 20, 28, 40, 56};
  memset(c, 0, sizeof(*c));
  gmls_params_default(3, basis, m, &c->p);
  c->jitter = jitter;
  c->nres = nres;
  memcpy(c->ns, ns, sizeof(int) * (size_t)nres);
  c->centre[0] = c->centre[1] = c->centre[2] = 0.5;
  c->rad = 0.15;
  c->ntgt = 40;
  c->ops = ops;
  c->nops = nops;
  c->D = tfield_deriv;
  c->f = f;
}

/* err[r][q]: root mean square over targets and outputs of |A u - exact| at resolution r for
 * ops[q]; emax (may be NULL): the maximum. */
static inline void tu_convergence(susp_ctx *ctx, const tu_conv *c, double err[][8],
                                  double emax[][8]) {
  const int dim = c->p.dim, nd = gmls_data_ncomp(dim, c->p.basis);
  for (int r = 0; r < c->nres; r++) {
    const int np[3] = {c->ns[r], c->ns[r], c->ns[r]};
    const double lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    gmls_cloud cl;
    assert_int_equal(gmls_cloud_jittered(ctx, dim, np, lo, hi, c->jitter, 5 + r, &cl), 0);
    int *idx = malloc(sizeof(int) * (size_t)c->ntgt);
    double *tx = malloc(sizeof(double) * 3 * (size_t)c->ntgt);
    tu_pick_targets(&cl, c->ntgt, c->centre, c->rad, 77, idx, tx);
    gmls_stencils *s = NULL;
    const int rc = gmls_stencils_compute(ctx, &c->p, &cl, c->ntgt, tx, c->ops, c->nops, &s);
    if (rc) susp_error_print(ctx);
    assert_int_equal(rc, 0);
    double *u = malloc(sizeof(double) * (size_t)cl.n * nd);
    for (int j = 0; j < cl.n; j++)
      for (int l = 0; l < nd; l++)
        u[j * nd + l] = tu_d1(c->D, c->f, l, -1, cl.x + j * dim, dim);
    for (int q = 0; q < c->nops; q++) {
      const gmls_csr *a = gmls_stencils_op(s, c->ops[q]);
      const int nout = a->nrows / c->ntgt;
      double *y = malloc(sizeof(double) * (size_t)a->nrows);
      gmls_csr_apply(a, u, y);
      double e = 0.0, e2 = 0.0;
      for (int t = 0; t < c->ntgt; t++)
        for (int o = 0; o < nout; o++) {
          const double d =
              y[t * nout + o] - tu_exact_op(c->ops[q], o, c->D, c->f, nd, tx + t * dim, dim);
          e = fmax(e, fabs(d));
          e2 += d * d;
        }
      err[r][q] = sqrt(e2 / (c->ntgt * nout));
      if (emax) emax[r][q] = e;
      free(y);
    }
    free(u);
    free(idx);
    free(tx);
    gmls_stencils_destroy(&s);
    gmls_cloud_free(&cl);
  }
}

/* Least-squares slope of log err against log h over resolutions r0 .. nres-1. */
static inline double tu_fit_rate(const tu_conv *c, double err[][8], int q, int r0) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const int n = c->nres - r0;
  for (int r = r0; r < c->nres; r++) {
    const double x = log(1.0 / c->ns[r]), y = log(err[r][q]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* Print the study (RMS and max errors) and check every RMS rate against its expected order
 * minus slack. */
static inline void tu_report(const char *name, const tu_conv *c, double err[][8], double emax[][8],
                             const double *expect, double slack) {
  for (int q = 0; q < c->nops; q++) {
    printf("  %-24s %-19s m=%d k=%-3d rms:", name, gmls_op_name(c->ops[q]), c->p.degree, c->p.k);
    for (int r = 0; r < c->nres; r++)
      printf(" %.2e", err[r][q]);
    const int r0 = c->nres >= 4 ? 1 : 0;
    const double rate = tu_fit_rate(c, err, q, r0);
    printf("  rate %.2f (max-norm rate %.2f; expected %.0f)\n", rate,
           emax ? tu_fit_rate(c, emax, q, r0) : NAN, expect[q]);
    fflush(stdout);
    assert_true(rate >= expect[q] - slack);
  }
}

#endif
