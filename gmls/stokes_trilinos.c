/* The iterative solver of the GMLS Stokes system: the assembled local rows (gmls_linsys) handed
 * to the Trilinos bridge (Tpetra matrix, Belos Krylov solver, the gmls.solver.* preconditioner).
 * Compiled only with the bridge (SUSP_HAVE_TRILINOS). */
#include "gmls_stokes_trilinos.h"

#ifdef SUSP_HAVE_TRILINOS

#include <limits.h>
#include <math.h>
#include <stdio.h>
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

int gmls_linsolve_trilinos(susp_ctx *ctx, const gmls_linsys *sys, double *x, void *user,
                           gmls_solve_stats *stats) {
  const gmls_trilinos_solver *t = user;
  SUSP_CHECK(ctx, t && t->env, SUSP_ERR_INTERNAL, "gmls_linsolve_trilinos: no Trilinos env");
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
  /* [nlocal] Teko's 2x2 split: velocity (0) | pressure, bodies, multiplier; or the Schur split:
   * velocity and pressure (0) | the global unknowns (1) */
  int *block = NULL;
  int rc = susp_tri_matrix_create(t->env, &csr, &A);
  if (!rc && (t->params.precond == SUSP_TRI_PREC_TEKO || t->params.precond == SUSP_TRI_PREC_SCHUR))
    rc = susp_calloc(ctx, (size_t)(sys->nlocal > 0 ? sys->nlocal : 1), sizeof(int), &block);
  if (!rc && t->params.precond == SUSP_TRI_PREC_TEKO)
    for (int i = 0; i < sys->nlocal; i++)
      block[i] = sys->field[i] == GMLS_FIELD_VELOCITY ? 0 : 1;
  if (!rc && t->params.precond == SUSP_TRI_PREC_SCHUR)
    for (int i = 0; i < sys->nlocal; i++)
      block[i] = gmls_schur_global_unknown(sys, i, !t->schur_keep_constant);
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
  susp_free(&block);
  susp_free(&r);
  susp_free(&c);
  susp_free(&val_s);
  susp_free(&rhs_s);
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
