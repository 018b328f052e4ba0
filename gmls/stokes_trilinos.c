/* The iterative solver of the GMLS Stokes system: the assembled local rows (gmls_linsys) handed
 * to the Trilinos bridge (Tpetra matrix, Belos Krylov solver, the gmls.solver.* preconditioner).
 * Compiled only with the bridge (SUSP_HAVE_TRILINOS). */
#include "gmls_stokes_trilinos.h"

#ifdef SUSP_HAVE_TRILINOS

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 2^-e for m = f 2^e, f in [0.5, 1): the power of 2 that brings m into [0.5, 1); 1 for an empty
 * (0) or non-finite m. A power of 2 scales without rounding, so D_c y is the exact unscaling. */
static double pow2_inverse(double m) {
  if (!(m > 0.0) || !isfinite(m)) return 1.0;
  int e = 0;
  (void)frexp(m, &e);
  return ldexp(1.0, -e);
}

/* The scaled copy of sys for gmls.solver.scaling = rowcol: the inf-norm row and column scaling of
 * LAPACK's DGEEQU, r_i = 1 / max_j |a_ij|, c_j = 1 / max_i |r_i a_ij| (each rounded to a power
 * of 2), so that every row and every column of A_s = D_r A D_c has its largest entry in
 * [0.5, 1). Why: the GMLS Stokes rows differ by orders of magnitude (momentum rows O(1/h^2),
 * Neumann and body rows O(1/h) and O(h^2), the pressure constraint row O(1)), more so with the
 * singular enrichment (docs/gmls_solvers.md, "The enriched systems"); ILUT's drop rule and GMRES's
 * residual norm both see those raw magnitudes. Fills r [nlocal], c [nglobal] (every column: the
 * column maxima are reduced over the ranks with one MPI_Allreduce, O(nglobal) memory per rank),
 * val_s [nnz_local] and rhs_s [nlocal]. */
static int rowcol_scale(susp_ctx *ctx, const gmls_linsys *sys, double *r, double *c, double *val_s,
                        double *rhs_s) {
  SUSP_CHECK(ctx, sys->nglobal < INT_MAX, SUSP_ERR_INPUT,
             "gmls.solver.scaling = rowcol: %lld unknowns exceed one MPI reduction", sys->nglobal);
  for (int i = 0; i < sys->nlocal; i++) {
    double m = 0.0;
    for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
      m = fmax(m, fabs(sys->val[k]));
    r[i] = pow2_inverse(m);
  }
  memset(c, 0, (size_t)sys->nglobal * sizeof(double));
  for (int i = 0; i < sys->nlocal; i++)
    for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
      c[sys->col[k]] = fmax(c[sys->col[k]], fabs(r[i] * sys->val[k]));
  SUSP_CALL_MPI(ctx, MPI_Allreduce(MPI_IN_PLACE, c, (int)sys->nglobal, MPI_DOUBLE, MPI_MAX,
                                   susp_ctx_comm(ctx)));
  for (long long j = 0; j < sys->nglobal; j++)
    c[j] = pow2_inverse(c[j]);
  for (int i = 0; i < sys->nlocal; i++) {
    for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
      val_s[k] = r[i] * sys->val[k] * c[sys->col[k]];
    rhs_s[i] = r[i] * sys->rhs[i];
  }
  return SUSP_OK;
}

/* ||b - A x|| / ||b|| of the unscaled system, x [nlocal] this rank's part (gathered into xg
 * [nglobal] for the products with the off-rank columns). Collective. */
static int true_residual(susp_ctx *ctx, const gmls_linsys *sys, const double *x, double *xg,
                         double *res) {
  MPI_Comm comm = susp_ctx_comm(ctx);
  int size = 1;
  MPI_Comm_size(comm, &size);
  int *cnt = NULL, *dsp = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)size, sizeof(int), &cnt));
  int rc = susp_calloc(ctx, (size_t)size, sizeof(int), &dsp), mrc = 0;
  if (!rc) {
    const int nl = sys->nlocal;
    mrc = MPI_Allgather(&nl, 1, MPI_INT, cnt, 1, MPI_INT, comm);
    for (int q = 1; q < size; q++)
      dsp[q] = dsp[q - 1] + cnt[q - 1];
    if (!mrc) mrc = MPI_Allgatherv(x, nl, MPI_DOUBLE, xg, cnt, dsp, MPI_DOUBLE, comm);
  }
  susp_free(&cnt);
  susp_free(&dsp);
  SUSP_CALL(ctx, rc);
  SUSP_CHECK(ctx, mrc == 0, SUSP_ERR_SYSTEM, "gathering the solution failed (MPI error %d)", mrc);
  double s[2] = {0.0, 0.0}; /* ||b - A x||^2, ||b||^2 on this rank's rows */
  for (int i = 0; i < sys->nlocal; i++) {
    double ri = sys->rhs[i];
    for (long long k = sys->rowptr[i]; k < sys->rowptr[i + 1]; k++)
      ri -= sys->val[k] * xg[sys->col[k]];
    s[0] += ri * ri;
    s[1] += sys->rhs[i] * sys->rhs[i];
  }
  SUSP_CALL_MPI(ctx, MPI_Allreduce(MPI_IN_PLACE, s, 2, MPI_DOUBLE, MPI_SUM, comm));
  *res = s[1] > 0.0 ? sqrt(s[0] / s[1]) : sqrt(s[0]);
  return SUSP_OK;
}

int gmls_schur_global_unknown(const gmls_linsys *sys, int i, int pin) {
  if (sys->field[i] == GMLS_FIELD_BODY || sys->field[i] == GMLS_FIELD_MULTIPLIER) return 1;
  /* the pressure of point 0 (global row 3, a fluid point: the cloud lists them first) */
  return pin && sys->field[i] == GMLS_FIELD_PRESSURE && sys->row0 + i == 3;
}

int gmls_schur_block(const gmls_linsys *sys, int i, int pin) {
  if (gmls_schur_global_unknown(sys, i, pin)) return 1;
  return sys->field[i] == GMLS_FIELD_PRESSURE ? 2 : 0;
}

/* ---- the coordinate partition (gmls.solver.partition = coordinates) ----------------------
 * Why: the assembly splits the rows by point index, and the cloud lists the fluid points first,
 * then the walls, then the body surfaces, so the interface between the ranks cuts through the
 * fluid in a non-compact way and one rank holds every body row; block-Jacobi ILUT on 2 ranks took
 * 4.5-7x the one-rank iterations and the enriched m = 3 CLI scene did not converge; with this
 * split 1.15-2.3x, and it converges (docs/gmls_solvers.md, "Spatial partitions"). Here the
 * assembled rows are moved, for the solve only, to a spatially compact split: a renumbering in
 * which rank r owns a contiguous range of the new row numbers (what the bridge takes), each rank's
 * rows kept in their assembled relative order (point rows, then body rows, then the global rows
 * last). */

typedef struct rcb_key {
  double v; /* the coordinate along the cut axis */
  int i;    /* the point */
} rcb_key;

static int rcb_cmp(const void *a, const void *b) {
  const rcb_key *p = a, *q = b;
  if (p->v != q->v) return p->v < q->v ? -1 : 1;
  return (p->i > q->i) - (p->i < q->i);
}

/* Bisect the m points idx [m] onto the ranks [r0, r0 + nr) (gmls_partition_rcb); key [m]. */
static void rcb_split(const double *xyz, int *idx, rcb_key *key, int m, int r0, int nr,
                      int *owner) {
  if (nr == 1 || m == 0) {
    for (int k = 0; k < m; k++)
      owner[idx[k]] = r0;
    return;
  }
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int k = 0; k < m; k++)
    for (int d = 0; d < 3; d++) {
      lo[d] = fmin(lo[d], xyz[3 * idx[k] + d]);
      hi[d] = fmax(hi[d], xyz[3 * idx[k] + d]);
    }
  int ax = 0; /* the longest side of the bounding box */
  for (int d = 1; d < 3; d++)
    if (hi[d] - lo[d] > hi[ax] - lo[ax]) ax = d;
  for (int k = 0; k < m; k++)
    key[k] = (rcb_key){.v = xyz[3 * idx[k] + ax], .i = idx[k]};
  qsort(key, (size_t)m, sizeof(rcb_key), rcb_cmp);
  for (int k = 0; k < m; k++)
    idx[k] = key[k].i;
  const int nl = nr / 2, ml = (int)((long long)m * nl / nr); /* m nl / nr points to nl ranks */
  rcb_split(xyz, idx, key, ml, r0, nl, owner);
  rcb_split(xyz, idx + ml, key + ml, m - ml, r0 + nl, nr - nl, owner);
}

int gmls_partition_rcb(susp_ctx *ctx, int n, const double *xyz, int size, int *owner) {
  int *idx = NULL;
  rcb_key *key = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n + 1, sizeof(int), &idx));
  int rc = susp_calloc(ctx, (size_t)n + 1, sizeof(rcb_key), &key);
  if (!rc) {
    for (int i = 0; i < n; i++)
      idx[i] = i;
    rcb_split(xyz, idx, key, n, 0, size, owner);
  }
  susp_free(&idx);
  susp_free(&key);
  return rc;
}

/* The rows of sys in the solve's numbering (the coordinate partition). */
typedef struct part_sys {
  int size;
  int *rown;        /* [nglobal] the rank that solves each (assembled) row */
  long long *newid; /* [nglobal] each row's (= unknown's) number in the solve's numbering */
  int *cnt, *start; /* [size] rows per rank in the solve's numbering, and their first row */
  gmls_linsys sys;  /* this rank's rows there (no geometry) */
  int *block;       /* [sys.nlocal + 1] the block split moved along (all 0 when none given) */
} part_sys;

static void part_free(part_sys *p) {
  susp_free(&p->rown);
  susp_free(&p->newid);
  susp_free(&p->cnt);
  susp_free(&p->start);
  susp_free(&p->sys.rowptr);
  susp_free(&p->sys.col);
  susp_free(&p->sys.val);
  susp_free(&p->sys.rhs);
  susp_free(&p->sys.field);
  susp_free(&p->block);
}

int gmls_partition_row_owner(susp_ctx *ctx, const gmls_linsys *sys, int size, int *rown) {
  SUSP_CHECK(ctx, sys->xyz && sys->npoints > 0, SUSP_ERR_INPUT,
             "gmls.solver.partition = coordinates needs the point coordinates of the system "
             "(gmls_linsys.xyz)");
  const int n = sys->npoints, nb = sys->nbodies;
  int *owner = NULL, *bown = NULL, *votes = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n + 1, sizeof(int), &owner));
  int rc = susp_calloc(ctx, (size_t)nb + 1, sizeof(int), &bown);
  if (!rc) rc = susp_calloc(ctx, (size_t)size, sizeof(int), &votes);
  if (!rc) rc = gmls_partition_rcb(ctx, n, sys->xyz, size, owner);
  for (int b = 0; b < nb && !rc; b++) { /* the rank with most of body b's surface points */
    memset(votes, 0, (size_t)size * sizeof(int));
    for (int q = sys->body_ptr[b]; q < sys->body_ptr[b + 1]; q++)
      votes[owner[q]]++;
    for (int r = 1; r < size; r++)
      if (votes[r] > votes[bown[b]]) bown[b] = r;
  }
  const long long np4 = 4LL * n, nbody = np4 + 6LL * nb;
  for (long long g = 0; g < sys->nglobal && !rc; g++)
    rown[g] = g < np4 ? owner[g / 4] : g < nbody ? bown[(g - np4) / 6] : size - 1;
  susp_free(&owner);
  susp_free(&bown);
  susp_free(&votes);
  return rc;
}

/* rown (gmls_partition_row_owner) and newid: rank 0's rows first, each rank's in the assembled
 * order. */
static int part_number(susp_ctx *ctx, const gmls_linsys *sys, part_sys *p) {
  SUSP_CALL(ctx, gmls_partition_row_owner(ctx, sys, p->size, p->rown));
  int *seen = NULL; /* [size] rows numbered so far per rank */
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)p->size, sizeof(int), &seen));
  for (long long g = 0; g < sys->nglobal; g++)
    p->cnt[p->rown[g]]++;
  for (int r = 1; r < p->size; r++)
    p->start[r] = p->start[r - 1] + p->cnt[r - 1];
  for (long long g = 0; g < sys->nglobal; g++)
    p->newid[g] = p->start[p->rown[g]] + seen[p->rown[g]]++;
  susp_free(&seen);
  return SUSP_OK;
}

/* Per destination rank: the long long items (per row: new row, nnz, field, block, then its new
 * column numbers) and the double items (per row: rhs, then its values) this rank sends. */
static void part_send_counts(const gmls_linsys *sys, const part_sys *p, long long *nl,
                             long long *nd) {
  for (int i = 0; i < sys->nlocal; i++) {
    const int d = p->rown[sys->row0 + i];
    const long long nnz = sys->rowptr[i + 1] - sys->rowptr[i];
    nl[d] += 4 + nnz;
    nd[d] += 1 + nnz;
  }
}

static int cmp_col(const void *a, const void *b) {
  const long long *p = a, *q = b;
  return (p[0] > q[0]) - (p[0] < q[0]);
}

/* The received rows (bl [nl], bd: the packed items of part_send_counts from every rank) into
 * p->sys, each row's columns sorted (pairs (column, value bits) sorted through tmp). */
static int part_unpack(susp_ctx *ctx, part_sys *p, const long long *bl, const double *bd,
                       long long nl) {
  gmls_linsys *s = &p->sys;
  for (long long kl = 0; kl < nl; kl += 4 + bl[kl + 1]) /* row lengths */
    s->rowptr[bl[kl] - s->row0 + 1] = bl[kl + 1];
  for (int i = 0; i < s->nlocal; i++)
    s->rowptr[i + 1] += s->rowptr[i];
  s->nnz_local = s->rowptr[s->nlocal];
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nnz_local + 1, sizeof(long long), &s->col));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nnz_local + 1, sizeof(double), &s->val));
  for (long long kl = 0, kd = 0; kl < nl;) {
    const int i = (int)(bl[kl] - s->row0);
    const long long nnz = bl[kl + 1], o = s->rowptr[i];
    s->field[i] = (int)bl[kl + 2];
    p->block[i] = (int)bl[kl + 3];
    s->rhs[i] = bd[kd];
    for (long long k = 0; k < nnz; k++) {
      s->col[o + k] = bl[kl + 4 + k];
      s->val[o + k] = bd[kd + 1 + k];
    }
    kl += 4 + nnz;
    kd += 1 + nnz;
  }
  long long maxlen = 0;
  for (int i = 0; i < s->nlocal; i++)
    maxlen = s->rowptr[i + 1] - s->rowptr[i] > maxlen ? s->rowptr[i + 1] - s->rowptr[i] : maxlen;
  long long *tmp = NULL; /* [maxlen][2] (column, the value's bits) */
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(2 * maxlen + 2), sizeof(long long), &tmp));
  for (int i = 0; i < s->nlocal; i++) {
    const long long o = s->rowptr[i], len = s->rowptr[i + 1] - o;
    for (long long k = 0; k < len; k++) {
      tmp[2 * k] = s->col[o + k];
      memcpy(&tmp[2 * k + 1], &s->val[o + k], sizeof(double));
    }
    qsort(tmp, (size_t)len, 2 * sizeof(long long), cmp_col);
    for (long long k = 0; k < len; k++) {
      s->col[o + k] = tmp[2 * k];
      memcpy(&s->val[o + k], &tmp[2 * k + 1], sizeof(double));
    }
  }
  susp_free(&tmp);
  return SUSP_OK;
}

/* MPI_Alltoallv of long long or double items with long long counts [size] (checked to fit int). */
static int part_alltoallv(susp_ctx *ctx, const void *sb, const long long *sc, void *rb,
                          const long long *rc, MPI_Datatype type, int size) {
  int *c = NULL; /* [4][size] send counts, send displacements, receive counts, displacements */
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(4 * size), sizeof(int), &c));
  long long ts = 0, tr = 0;
  for (int r = 0; r < size; r++) {
    c[r] = (int)sc[r];
    c[size + r] = (int)ts;
    c[2 * size + r] = (int)rc[r];
    c[3 * size + r] = (int)tr;
    ts += sc[r];
    tr += rc[r];
  }
  int mrc = ts < INT_MAX && tr < INT_MAX ? 0 : -1;
  if (!mrc)
    mrc = MPI_Alltoallv(sb, c, c + size, type, rb, c + 2 * size, c + 3 * size, type,
                        susp_ctx_comm(ctx));
  susp_free(&c);
  SUSP_CHECK(ctx, mrc == 0, SUSP_ERR_SYSTEM,
             "moving the rows to the coordinate partition failed (%lld / %lld items; MPI %d)", ts,
             tr, mrc);
  return SUSP_OK;
}

/* Pack this rank's rows for their solving ranks, exchange them and unpack (collective). block:
 * [sys->nlocal] or NULL. */
static int part_move_rows(susp_ctx *ctx, const gmls_linsys *sys, const int *block, part_sys *p) {
  const int size = p->size;
  long long *cl = NULL; /* [4][size] long long and double items sent, received per rank */
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(4 * size), sizeof(long long), &cl));
  long long *sl = cl, *sd = cl + size, *rl = cl + 2 * size, *rd = cl + 3 * size;
  part_send_counts(sys, p, sl, sd);
  int rc = SUSP_OK,
      mrc = MPI_Alltoall(sl, 1, MPI_LONG_LONG, rl, 1, MPI_LONG_LONG, susp_ctx_comm(ctx));
  if (!mrc) mrc = MPI_Alltoall(sd, 1, MPI_LONG_LONG, rd, 1, MPI_LONG_LONG, susp_ctx_comm(ctx));
  if (mrc)
    rc = susp_error_raise(ctx, SUSP_ERR_SYSTEM, __FILE__, __LINE__, __func__,
                          "exchanging the row counts failed (MPI error %d)", mrc);
  long long tsl = 0, tsd = 0, trl = 0, trd = 0;
  for (int r = 0; r < size; r++) {
    tsl += sl[r];
    tsd += sd[r];
    trl += rl[r];
    trd += rd[r];
  }
  long long *bsl = NULL, *brl = NULL, *off = NULL; /* off [2][size]: pack cursors */
  double *bsd = NULL, *brd = NULL;
  if (!rc) rc = susp_calloc(ctx, (size_t)tsl + 1, sizeof(long long), &bsl);
  if (!rc) rc = susp_calloc(ctx, (size_t)tsd + 1, sizeof(double), &bsd);
  if (!rc) rc = susp_calloc(ctx, (size_t)trl + 1, sizeof(long long), &brl);
  if (!rc) rc = susp_calloc(ctx, (size_t)trd + 1, sizeof(double), &brd);
  if (!rc) rc = susp_calloc(ctx, (size_t)(2 * size), sizeof(long long), &off);
  if (!rc) {
    for (int r = 1; r < size; r++) {
      off[r] = off[r - 1] + sl[r - 1];
      off[size + r] = off[size + r - 1] + sd[r - 1];
    }
    for (int i = 0; i < sys->nlocal; i++) {
      const long long g = sys->row0 + i, nnz = sys->rowptr[i + 1] - sys->rowptr[i];
      const int d = p->rown[g];
      long long *L = bsl + off[d];
      double *D = bsd + off[size + d];
      L[0] = p->newid[g];
      L[1] = nnz;
      L[2] = sys->field[i];
      L[3] = block ? block[i] : 0;
      D[0] = sys->rhs[i];
      for (long long k = 0; k < nnz; k++) {
        L[4 + k] = p->newid[sys->col[sys->rowptr[i] + k]];
        D[1 + k] = sys->val[sys->rowptr[i] + k];
      }
      off[d] += 4 + nnz;
      off[size + d] += 1 + nnz;
    }
    rc = part_alltoallv(ctx, bsl, sl, brl, rl, MPI_LONG_LONG, size);
  }
  if (!rc) rc = part_alltoallv(ctx, bsd, sd, brd, rd, MPI_DOUBLE, size);
  if (!rc) rc = part_unpack(ctx, p, brl, brd, trl);
  susp_free(&cl);
  susp_free(&bsl);
  susp_free(&bsd);
  susp_free(&brl);
  susp_free(&brd);
  susp_free(&off);
  return rc;
}

/* Set up p for sys on size ranks: the numbering and this rank's moved rows. */
static int part_create(susp_ctx *ctx, const gmls_linsys *sys, const int *block, int size,
                       part_sys *p) {
  SUSP_CHECK(ctx, sys->nglobal < INT_MAX, SUSP_ERR_INPUT,
             "gmls.solver.partition = coordinates: %lld unknowns exceed one MPI gather",
             sys->nglobal);
  p->size = size;
  const size_t ng = (size_t)sys->nglobal + 1;
  SUSP_CALL(ctx, susp_calloc(ctx, ng, sizeof(int), &p->rown));
  SUSP_CALL(ctx, susp_calloc(ctx, ng, sizeof(long long), &p->newid));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)size, sizeof(int), &p->cnt));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)size, sizeof(int), &p->start));
  SUSP_CALL(ctx, part_number(ctx, sys, p));
  const int rank = susp_ctx_rank(ctx);
  gmls_linsys *s = &p->sys;
  s->nglobal = sys->nglobal;
  s->row0 = p->start[rank];
  s->nlocal = p->cnt[rank];
  const size_t nl = (size_t)s->nlocal + 1;
  SUSP_CALL(ctx, susp_calloc(ctx, nl, sizeof(long long), &s->rowptr));
  SUSP_CALL(ctx, susp_calloc(ctx, nl, sizeof(double), &s->rhs));
  SUSP_CALL(ctx, susp_calloc(ctx, nl, sizeof(int), &s->field));
  SUSP_CALL(ctx, susp_calloc(ctx, nl, sizeof(int), &p->block));
  return part_move_rows(ctx, sys, block, p);
}

/* x [sys->nlocal] (the assembled rows) from the solve's x2 [p->sys.nlocal]: x2 gathered into xg
 * [nglobal] (the solve's numbering), then x_i = xg[newid[row0 + i]]. Collective. */
static int part_solution_back(susp_ctx *ctx, const gmls_linsys *sys, const part_sys *p,
                              const double *x2, double *x) {
  double *xg = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)sys->nglobal + 1, sizeof(double), &xg));
  const int mrc = MPI_Allgatherv(x2, p->sys.nlocal, MPI_DOUBLE, xg, p->cnt, p->start, MPI_DOUBLE,
                                 susp_ctx_comm(ctx));
  if (!mrc)
    for (int i = 0; i < sys->nlocal; i++)
      x[i] = xg[p->newid[sys->row0 + i]];
  susp_free(&xg);
  SUSP_CHECK(ctx, mrc == 0, SUSP_ERR_SYSTEM, "gathering the solution failed (MPI error %d)", mrc);
  return SUSP_OK;
}

/* ---- the solve ---------------------------------------------------------------------------- */

/* Solve sys as its rows lie on the ranks; block [nlocal] the Teko / Schur split or NULL. */
static int solve_rows(susp_ctx *ctx, const gmls_linsys *sys, const int *block, double *x,
                      const gmls_trilinos_solver *t, gmls_solve_stats *stats) {
  const int scaled = t->scaling == GMLS_SCALING_ROWCOL;
  double *r = NULL;     /* [nlocal] row factors (scaled only) */
  double *c = NULL;     /* [nglobal] column factors; reused for the gathered solution */
  double *val_s = NULL; /* [nnz_local] D_r A D_c on this rank's rows */
  double *rhs_s = NULL; /* [nlocal] D_r b */
  if (scaled) {
    const size_t nl = (size_t)sys->nlocal + 1, nnz = (size_t)sys->rowptr[sys->nlocal] + 1;
    int rc0 = susp_calloc(ctx, nl, sizeof(double), &r);
    if (!rc0) rc0 = susp_calloc(ctx, (size_t)sys->nglobal + 1, sizeof(double), &c);
    if (!rc0) rc0 = susp_calloc(ctx, nnz, sizeof(double), &val_s);
    if (!rc0) rc0 = susp_calloc(ctx, nl, sizeof(double), &rhs_s);
    if (!rc0) rc0 = rowcol_scale(ctx, sys, r, c, val_s, rhs_s);
    if (rc0) {
      susp_free(&r);
      susp_free(&c);
      susp_free(&val_s);
      susp_free(&rhs_s);
      return susp_error_trace(ctx, rc0, __FILE__, __LINE__, __func__, "row/column scaling");
    }
  }
  const susp_tri_csr csr = {sys->nglobal, sys->row0, sys->nlocal,
                            sys->rowptr,  sys->col,  scaled ? val_s : sys->val};
  susp_tri_matrix *A = NULL;
  susp_tri_solver *s = NULL;
  int rc = susp_tri_matrix_create(t->env, &csr, &A);
  if (!rc) rc = susp_tri_solver_create(A, &t->params, block, &s);
  if (!rc) {
    memset(x, 0, (size_t)sys->nlocal * sizeof(double));
    susp_tri_result res;
    rc = susp_tri_solver_solve(s, 1, scaled ? rhs_s : sys->rhs, x, &res);
    if (!rc && scaled) { /* x = D_c y, then the residual of the system as assembled */
      for (int i = 0; i < sys->nlocal; i++)
        x[i] *= c[sys->row0 + i];
      rc = true_residual(ctx, sys, x, c, &res.residual);
    }
    if (!rc) {
      stats->iterations = res.iterations;
      stats->residual = res.residual;
      stats->reason = res.reason;
      stats->t_setup = res.setup_seconds;
      stats->t_solve = res.solve_seconds;
    }
  }
  susp_tri_solver_destroy(&s);
  susp_tri_matrix_destroy(&A);
  susp_free(&r);
  susp_free(&c);
  susp_free(&val_s);
  susp_free(&rhs_s);
  return rc;
}

/* Solve sys on the coordinate partition: rows moved, solved, the solution moved back; the
 * redistribution's seconds are added to the set-up time. */
static int solve_partitioned(susp_ctx *ctx, const gmls_linsys *sys, const int *block, int size,
                             double *x, const gmls_trilinos_solver *t, gmls_solve_stats *stats) {
  const double t0 = susp_wtime();
  part_sys p;
  memset(&p, 0, sizeof(p));
  double *x2 = NULL;
  int rc = part_create(ctx, sys, block, size, &p);
  if (!rc) rc = susp_calloc(ctx, (size_t)p.sys.nlocal + 1, sizeof(double), &x2);
  const double t1 = susp_wtime();
  if (!rc) rc = solve_rows(ctx, &p.sys, block ? p.block : NULL, x2, t, stats);
  const double t2 = susp_wtime();
  if (!rc) rc = part_solution_back(ctx, sys, &p, x2, x);
  if (!rc) stats->t_setup += (t1 - t0) + (susp_wtime() - t2);
  susp_free(&x2);
  part_free(&p);
  return rc;
}

int gmls_linsolve_trilinos(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                           gmls_solve_stats *stats) {
  const gmls_trilinos_solver *t = user;
  SUSP_CHECK(ctx, t && t->env, SUSP_ERR_INTERNAL, "gmls_linsolve_trilinos: no Trilinos env");
  /* [nlocal] Teko's 2x2 split: velocity (0) | pressure, bodies, multiplier; or the Schur split:
   * velocity (0) and pressure (2) | the global unknowns (1); set on the assembled rows (the Schur
   * pin names global row 3) and moved with them */
  int *block = NULL;
  int rc = SUSP_OK;
  if (t->params.precond == SUSP_TRI_PREC_TEKO || t->params.precond == SUSP_TRI_PREC_SCHUR)
    rc = susp_calloc(ctx, (size_t)(sys->nlocal > 0 ? sys->nlocal : 1), sizeof(int), &block);
  if (!rc && t->params.precond == SUSP_TRI_PREC_TEKO)
    for (int i = 0; i < sys->nlocal; i++)
      block[i] = sys->field[i] == GMLS_FIELD_VELOCITY ? 0 : 1;
  if (!rc && t->params.precond == SUSP_TRI_PREC_SCHUR)
    for (int i = 0; i < sys->nlocal; i++)
      block[i] = gmls_schur_block(sys, i, !t->schur_keep_constant);
  int size = 1;
  MPI_Comm_size(susp_ctx_comm(ctx), &size);
  if (!rc && t->partition == GMLS_PARTITION_COORDINATES && size > 1)
    rc = solve_partitioned(ctx, sys, block, size, x, t, stats);
  else if (!rc) /* index, or one rank (the coordinate partition would be the identity) */
    rc = solve_rows(ctx, sys, block, x, t, stats);
  susp_free(&block);
  if (rc == SUSP_ERR_SYSTEM) {
    /* an exception inside Trilinos while running (a zero pivot in ILUT, a failed Teko or MueLu
     * set-up, ...): the solve did not produce a solution, a failure while running (exit 3 after
     * the last good state is saved), with Trilinos' message */
    char msg[512];
    snprintf(msg, sizeof msg, "%s", susp_error_message(ctx));
    susp_error_clear(ctx);
    rc = susp_error_raise(ctx, SUSP_ERR_NOT_CONVERGED, __FILE__, __LINE__, __func__,
                          "the Trilinos solve of the GMLS Stokes system failed: %s", msg);
    susp_error_hint(ctx, "use another gmls.solver.preconditioner (ilut is the default) or "
                         "gmls.stokes_solver = direct");
    return rc;
  }
  if (rc) return susp_error_trace(ctx, rc, __FILE__, __LINE__, __func__, "Trilinos solve");
  return SUSP_OK;
}

#endif
