/* GMLS: parameters, CSR helpers and accessors of the stencil object. */
#define _DEFAULT_SOURCE 1 /* madvise(MADV_HUGEPAGE) */
#include "gmls_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

int gmls_alloc_big(susp_ctx *ctx, size_t n, size_t size, void *ptr) {
  const size_t bytes = n * size, huge = (size_t)2 << 20;
  if (bytes < 4 * huge) return susp_calloc(ctx, n ? n : 1, size, ptr);
  /* Weight arrays of hundreds of MB are written once, in order: 4 KiB page faults cost more
   * than the stores (measured: most of the CSR time), so ask for transparent huge pages. The
   * memory is not zeroed; every entry is written by the caller. */
  void *p = NULL;
  SUSP_CHECK(ctx, posix_memalign(&p, huge, bytes) == 0, SUSP_ERR_MEMORY,
             "out of memory allocating %zu bytes of GMLS weights", bytes);
#ifdef MADV_HUGEPAGE
  (void)madvise(p, bytes, MADV_HUGEPAGE);
#endif
  *(void **)ptr = p;
  return SUSP_OK;
}

int gmls_default_count(int dim, gmls_basis basis, int degree) {
  /* Compadre reference runs: 27 / 52 / 95 neighbours for 10 / 20 / 35 functions (3D m = 2..4) */
  static const int ref3[] = {0, 12, 27, 52, 95, 150, 225};
  /* the general staggered basis has the rank of the gradient form: the same support */
  if (basis == GMLS_BASIS_STAGGERED_VECTOR) basis = GMLS_BASIS_STAGGERED;
  const int nb = gmls_basis_size(dim, basis, degree);
  const int per = basis == GMLS_BASIS_DIVFREE ? dim : 1; /* samples per neighbour */
  if (dim == 3 && basis != GMLS_BASIS_DIVFREE && !gmls_is_staggered(basis) && degree >= 1 &&
      degree <= 6)
    return ref3[degree];
  return (int)ceil(2.7 * nb / per) + 1;
}

int gmls_params_default(int dim, gmls_basis basis, int degree, gmls_params *p) {
  memset(p, 0, sizeof(*p));
  p->dim = dim;
  p->basis = basis;
  p->degree = degree;
  p->kernel = GMLS_KERNEL_POWER;
  p->kernel_power = 2;
  p->support = GMLS_SUPPORT_COUNT;
  p->k = gmls_default_count(dim, basis, degree);
  p->mult = 1.05;
  p->max_cond = 1e12;
  p->domain = NULL;
  p->nthreads = 0;
  p->store = GMLS_STORE_CSR;
  return SUSP_OK;
}

int gmls_csr_alloc(susp_ctx *ctx, int nrows, int ncols, int nnz, gmls_csr **a) {
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(gmls_csr), a));
  gmls_csr *m = *a;
  m->nrows = nrows;
  m->ncols = ncols;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nrows + 1, sizeof(int), &m->rowptr));
  SUSP_CALL(ctx, gmls_alloc_big(ctx, (size_t)nnz + 1, sizeof(int), &m->col));
  SUSP_CALL(ctx, gmls_alloc_big(ctx, (size_t)nnz + 1, sizeof(double), &m->val));
  return SUSP_OK;
}

void gmls_csr_free(gmls_csr **a) {
  if (!a || !*a) return;
  susp_free(&(*a)->rowptr);
  susp_free(&(*a)->col);
  susp_free(&(*a)->val);
  susp_free(a);
}

void gmls_csr_apply(const gmls_csr *a, const double *x, double *y) {
  for (int r = 0; r < a->nrows; r++) {
    double s = 0.0;
    for (int q = a->rowptr[r]; q < a->rowptr[r + 1]; q++)
      s += a->val[q] * x[a->col[q]];
    y[r] = s;
  }
}

void gmls_stencils_destroy(gmls_stencils **s) {
  if (!s || !*s) return;
  gmls_stencils *p = *s;
  for (int q = 0; q < GMLS_OP_COUNT; q++)
    gmls_csr_free(&p->op[q]);
  gmls_csr_free(&p->edge_grad);
  susp_free(&p->nbr_ptr);
  susp_free(&p->nbr_idx);
  susp_free(&p->eps);
  susp_free(&p->fw_off);
  susp_free(&p->fw);
  susp_free(s);
}

const gmls_csr *gmls_stencils_op(const gmls_stencils *s, gmls_op op) {
  return (op >= 0 && op < GMLS_OP_COUNT) ? s->op[op] : NULL;
}

void gmls_stencils_neighbours(const gmls_stencils *s, const int **nbr_ptr, const int **nbr_idx,
                              const double **eps) {
  if (nbr_ptr) *nbr_ptr = s->nbr_ptr;
  if (nbr_idx) *nbr_idx = s->nbr_idx;
  if (eps) *eps = s->eps;
}

const gmls_csr *gmls_stencils_edge_grad(const gmls_stencils *s) {
  return s->edge_grad;
}
gmls_timing gmls_stencils_timing(const gmls_stencils *s) {
  return s->timing;
}
double gmls_stencils_max_cond(const gmls_stencils *s) {
  return s->max_cond;
}

void gmls_stencils_functionals(const gmls_stencils *s, int *nf, const long **off,
                               const double **w) {
  if (nf) *nf = s->nf;
  if (off) *off = s->fw_off;
  if (w) *w = s->fw;
}
