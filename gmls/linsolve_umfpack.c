/* The serial direct reference solver: the local rows of every rank gathered on rank 0,
 * factored by SuiteSparse UMFPACK (LU with partial pivoting), solution scattered back. The CSR
 * rows of A are handed to UMFPACK as the compressed columns of A^T, and A x = b is solved with
 * UMFPACK_At (the transpose of what UMFPACK holds). */
#include "gmls_stokes.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <suitesparse/umfpack.h>

/* Gathered global system on rank 0. */
typedef struct gathered {
  long long n;
  SuiteSparse_long *ap, *ai;
  double *ax, *b;
} gathered;

static void gathered_free(gathered *g) {
  susp_free(&g->ap);
  susp_free(&g->ai);
  susp_free(&g->ax);
  susp_free(&g->b);
}

/* Gather counts (int) of every rank; displacements as well. Collective. */
static int gather_counts(susp_ctx *ctx, long long mine, int **cnt, int **dsp) {
  MPI_Comm comm = susp_ctx_comm(ctx);
  int size = 1;
  MPI_Comm_size(comm, &size);
  SUSP_CHECK(ctx, mine < 2147483647LL, SUSP_ERR_INPUT,
             "direct solver: %lld local entries overflow MPI counts", mine);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)size, sizeof(int), cnt));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)size, sizeof(int), dsp));
  int m = (int)mine;
  MPI_Gather(&m, 1, MPI_INT, *cnt, 1, MPI_INT, 0, comm);
  long long off = 0;
  for (int r = 0; r < size && susp_ctx_rank(ctx) == 0; r++) {
    SUSP_CHECK(ctx, off < 2147483647LL, SUSP_ERR_INPUT,
               "direct solver: system too large to gather");
    (*dsp)[r] = (int)off;
    off += (*cnt)[r];
  }
  return SUSP_OK;
}

static int gather(susp_ctx *ctx, const gmls_linsys *s, gathered *g) {
  MPI_Comm comm = susp_ctx_comm(ctx);
  const int root = susp_ctx_rank(ctx) == 0;
  int *cr = NULL, *dr = NULL, *ce = NULL, *de = NULL, rc = SUSP_OK;
  long long *rp = NULL, *col = NULL;
  g->n = s->nglobal;
  if ((rc = gather_counts(ctx, s->nlocal, &cr, &dr))) goto done;
  if ((rc = gather_counts(ctx, s->nnz_local, &ce, &de))) goto done;
  long long nnz = 0;
  MPI_Reduce(&s->nnz_local, &nnz, 1, MPI_LONG_LONG, MPI_SUM, 0, comm);
  if (root) {
    if ((rc = susp_calloc(ctx, (size_t)g->n + 1, sizeof(long long), &rp))) goto done;
    if ((rc = susp_calloc(ctx, (size_t)nnz + 1, sizeof(long long), &col))) goto done;
    if ((rc = susp_calloc(ctx, (size_t)nnz + 1, sizeof(double), &g->ax))) goto done;
    if ((rc = susp_calloc(ctx, (size_t)g->n + 1, sizeof(double), &g->b))) goto done;
  }
  /* row lengths, then entries */
  int *len = NULL;
  if ((rc = susp_calloc(ctx, (size_t)s->nlocal + 1, sizeof(int), &len))) goto done;
  for (int r = 0; r < s->nlocal; r++)
    len[r] = (int)(s->rowptr[r + 1] - s->rowptr[r]);
  int *alllen = NULL;
  if (root && (rc = susp_calloc(ctx, (size_t)g->n + 1, sizeof(int), &alllen))) {
    susp_free(&len);
    goto done;
  }
  MPI_Gatherv(len, s->nlocal, MPI_INT, alllen, cr, dr, MPI_INT, 0, comm);
  MPI_Gatherv(s->rhs, s->nlocal, MPI_DOUBLE, g->b, cr, dr, MPI_DOUBLE, 0, comm);
  MPI_Gatherv(s->col, (int)s->nnz_local, MPI_LONG_LONG, col, ce, de, MPI_LONG_LONG, 0, comm);
  MPI_Gatherv(s->val, (int)s->nnz_local, MPI_DOUBLE, g->ax, ce, de, MPI_DOUBLE, 0, comm);
  susp_free(&len);
  if (root) {
    for (long long r = 0; r < g->n; r++)
      rp[r + 1] = rp[r] + alllen[r];
    susp_free(&alllen);
    if ((rc = susp_calloc(ctx, (size_t)g->n + 1, sizeof(SuiteSparse_long), &g->ap))) goto done;
    if ((rc = susp_calloc(ctx, (size_t)nnz + 1, sizeof(SuiteSparse_long), &g->ai))) goto done;
    for (long long r = 0; r <= g->n; r++)
      g->ap[r] = (SuiteSparse_long)rp[r];
    for (long long q = 0; q < nnz; q++)
      g->ai[q] = (SuiteSparse_long)col[q];
  }
done:
  susp_free(&cr);
  susp_free(&dr);
  susp_free(&ce);
  susp_free(&de);
  susp_free(&rp);
  susp_free(&col);
  return rc;
}

/* ||b - A x|| / ||b|| with A in CSR (ap, ai, ax). */
static double residual(const gathered *g, const double *x) {
  double rr = 0.0, bb = 0.0;
  for (long long r = 0; r < g->n; r++) {
    double s = g->b[r];
    for (SuiteSparse_long q = g->ap[r]; q < g->ap[r + 1]; q++)
      s -= g->ax[q] * x[g->ai[q]];
    rr += s * s;
    bb += g->b[r] * g->b[r];
  }
  return bb > 0.0 ? sqrt(rr / bb) : sqrt(rr);
}

/* The factorisation kept between solves (rank 0): its matrix's size and a checksum of its
 * gathered arrays, which decide whether a new matrix is the same one. */
struct gmls_umfpack_cache {
  susp_ctx *ctx;
  void *numeric; /* UMFPACK numeric object, NULL when empty */
  long long n, nnz;
  unsigned long long sum;
};

int gmls_umfpack_cache_create(susp_ctx *ctx, gmls_umfpack_cache **c) {
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(**c), c));
  (*c)->ctx = ctx;
  return SUSP_OK;
}

void gmls_umfpack_cache_destroy(gmls_umfpack_cache **c) {
  if (!c || !*c) return;
  if ((*c)->numeric) umfpack_dl_free_numeric(&(*c)->numeric);
  susp_free(c);
}

/* 64-bit FNV-1a over bytes, continued from h. */
static unsigned long long fnv1a(unsigned long long h, const void *data, size_t len) {
  const unsigned char *b = data;
  for (size_t i = 0; i < len; i++)
    h = (h ^ b[i]) * 1099511628211ULL;
  return h;
}

static unsigned long long matrix_sum(const gathered *g) {
  const size_t n = (size_t)g->n, nnz = (size_t)g->ap[g->n];
  unsigned long long h = 14695981039346656037ULL;
  h = fnv1a(h, g->ap, (n + 1) * sizeof(*g->ap));
  h = fnv1a(h, g->ai, nnz * sizeof(*g->ai));
  return fnv1a(h, g->ax, nnz * sizeof(*g->ax));
}

static int factor_solve(susp_ctx *ctx, gathered *g, double *x, gmls_umfpack_cache *cache,
                        gmls_solve_stats *st) {
  double control[UMFPACK_CONTROL], info[UMFPACK_INFO];
  umfpack_dl_defaults(control);
  /* nested dissection (METIS via CHOLMOD) cuts the fill of these 3D stencil matrices; UMFPACK
   * falls back to AMD/COLAMD if it was built without it */
  control[UMFPACK_ORDERING] = UMFPACK_ORDERING_METIS;
  void *sym = NULL, *num = NULL;
  const double t0 = susp_wtime();
  const SuiteSparse_long n = (SuiteSparse_long)g->n;
  const unsigned long long sum = cache ? matrix_sum(g) : 0;
  if (cache && cache->numeric && cache->n == g->n && cache->nnz == (long long)g->ap[g->n] &&
      cache->sum == sum) { /* the same matrix as the kept factorisation: solve only */
    const int status = (int)umfpack_dl_solve(UMFPACK_At, g->ap, g->ai, g->ax, x, g->b,
                                             cache->numeric, control, info);
    SUSP_CHECK(ctx, status == UMFPACK_OK, SUSP_ERR_SYSTEM, "UMFPACK solve: status %d", status);
    st->t_setup = 0.0;
    st->t_solve = susp_wtime() - t0;
    st->residual = residual(g, x);
    st->iterations = 0;
    st->reason = SUSP_SOLVER_CONVERGED;
    return SUSP_OK;
  }
  int status = (int)umfpack_dl_symbolic(n, n, g->ap, g->ai, g->ax, &sym, control, info);
  SUSP_CHECK(ctx, status == UMFPACK_OK, SUSP_ERR_SYSTEM,
             "UMFPACK symbolic factorisation: status %d", status);
  status = (int)umfpack_dl_numeric(g->ap, g->ai, g->ax, sym, &num, control, info);
  umfpack_dl_free_symbolic(&sym);
  if (status != UMFPACK_OK) {
    umfpack_dl_free_numeric(&num);
    SUSP_CHECK(ctx, 0, SUSP_ERR_SYSTEM,
               "UMFPACK numeric factorisation: status %d%s (a singular Stokes matrix: check the "
               "cloud and the supports)",
               status, status == UMFPACK_WARNING_singular_matrix ? " (singular)" : "");
  }
  const double t1 = susp_wtime();
  status = (int)umfpack_dl_solve(UMFPACK_At, g->ap, g->ai, g->ax, x, g->b, num, control, info);
  if (cache && status == UMFPACK_OK) { /* keep it for the next solve with this matrix */
    if (cache->numeric) umfpack_dl_free_numeric(&cache->numeric);
    cache->numeric = num;
    cache->n = g->n;
    cache->nnz = (long long)g->ap[g->n];
    cache->sum = sum;
  } else {
    umfpack_dl_free_numeric(&num);
  }
  SUSP_CHECK(ctx, status == UMFPACK_OK, SUSP_ERR_SYSTEM, "UMFPACK solve: status %d", status);
  st->t_setup = t1 - t0;
  st->t_solve = susp_wtime() - t1;
  st->residual = residual(g, x);
  st->iterations = 0;
  st->reason = SUSP_SOLVER_CONVERGED;
  return SUSP_OK;
}

int gmls_linsolve_umfpack(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                          gmls_solve_stats *stats) {
  gmls_umfpack_cache *cache = user;
  MPI_Comm comm = susp_ctx_comm(ctx);
  const int root = susp_ctx_rank(ctx) == 0;
  gathered g;
  memset(&g, 0, sizeof(g));
  double *xg = NULL;
  int rc = gather(ctx, sys, &g);
  if (!rc && root) rc = susp_calloc(ctx, (size_t)g.n, sizeof(double), &xg);
  if (!rc && root) rc = factor_solve(ctx, &g, xg, cache, stats);
  /* every rank learns the outcome before the collective scatter */
  MPI_Bcast(&rc, 1, MPI_INT, 0, comm);
  int *cnt = NULL, *dsp = NULL;
  if (!rc) rc = gather_counts(ctx, sys->nlocal, &cnt, &dsp);
  if (!rc) MPI_Scatterv(xg, cnt, dsp, MPI_DOUBLE, x, sys->nlocal, MPI_DOUBLE, 0, comm);
  if (!rc) MPI_Bcast(stats, (int)sizeof(*stats), MPI_BYTE, 0, comm);
  susp_free(&cnt);
  susp_free(&dsp);
  susp_free(&xg);
  gathered_free(&g);
  if (rc && !root) SUSP_CHECK(ctx, 0, SUSP_ERR_SYSTEM, "direct solve failed on rank 0");
  return rc;
}
