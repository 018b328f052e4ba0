/* The coupled mobility-resistance solve (fcm/include/lubrication.h; METHOD.md sec. 1d):
 *   (I + M R^L) u = b,   b = M (F - f0) + u_E   (one physical FCM solve),
 * by restarted GMRES right-preconditioned with P = I + M_self R^L, i.e.
 * P^-1 y = K^-1 (M_self^-1 y), K = M_self^-1 + R^L_UU (sparse, symmetric positive definite:
 * tests/validation/test_lubric_precond_pd.c), factored once per solve by CHOLMOD. The
 * preconditioned operator is I + (M - M_self) R^L P^-1; as gaps close R^L P^-1 -> M_self^-1 on
 * the squeezing modes, so the iteration count is bounded independently of the gaps. The dense
 * reference assembles M column by column (n nd homogeneous FCM solves) and solves
 * (I + M R^L) u = b with LAPACK dgesv. Either way a last physical FCM solve with the loads
 * F - f0 - R^L u gives the motion and stresslets that are returned, and the true residual.
 * That is the nested route (fcm.lubrication_route = nested): every application of M is a
 * stresslet CG of 6-17 Stokes solves. The saddle route (fcm.lubrication_route = saddle, below)
 * puts the stresslets among the GMRES unknowns instead, so that each iteration is one Stokes
 * solve. Why a single saddle-point GMRES rather than a flexible outer GMRES with truncated
 * inner CGs: the inner CG would still cost several passes per outer iteration and its
 * truncation changes the operator from iteration to iteration; the one-level system has the
 * same solution (its Schur complement in the stresslets is I + M R^L), a block-diagonal
 * preconditioner that is exact for isolated spheres, and a plain warm start from the previous
 * step's (u, S). */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "kernels_impl.h"
#include "lub_impl.h"

void fcm_lub_solver_free(fcm_lub *l) {
  if (l->cc_started) {
    if (l->L) cholmod_free_factor(&l->L, &l->cc);
    cholmod_finish(&l->cc);
    l->cc_started = 0;
  }
  susp_free(&l->work);
  l->work_cap = 0;
  susp_free(&l->fkey);
  l->fkey_cap = l->fnp = 0;
  susp_free(&l->hx);
  susp_free(&l->hpos);
  susp_free(&l->dref);
  susp_free(&l->bpos);
  susp_free(&l->hslast);
  l->hcap = l->hn = 0;
  l->bref = 0.0;
}

static int lub_work(fcm_lub *l, size_t m) {
  if (m <= l->work_cap) return SUSP_OK;
  susp_free(&l->work);
  l->work_cap = 0;
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, m, sizeof(double), &l->work));
  l->work_cap = m;
  return SUSP_OK;
}

static int lub_key_cmp(const void *a, const void *b) {
  const long x = *(const long *)a, y = *(const long *)b;
  return (x > y) - (x < y);
}

/* 1 in *same when K's sparsity pattern is the one l->L was analysed for: the pattern is fixed by
 * n, nd, the walls (a full diagonal block per particle) and the set of K's pairs (lub_factor's
 * entries: fcm_lub_in_k, xi < xi_p), so the sorted keys min(i, j) n + max(i, j) are compared; the
 * new pattern is stored (O(np log np), against CHOLMOD's ordering and symbolic factorisation of the
 * m x m matrix). */
static int lub_pattern_same(fcm_lub *l, int *same) {
  susp_ctx *ctx = l->ctx;
  const long np = l->np;
  long *key = NULL; /* [np] */
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)(np > 0 ? np : 1), sizeof(long), &key));
  long nk = 0; /* the pairs of K (fcm_lub_in_k) */
  for (long q = 0; q < np; q++) {
    if (!fcm_lub_in_k(l, q)) continue;
    const long i = l->pi[q], j = l->pj[q];
    key[nk++] = (i < j ? i : j) * l->n + (i < j ? j : i);
  }
  qsort(key, (size_t)nk, sizeof(long), lub_key_cmp);
  *same = l->L && l->fn == l->n && l->fnd == l->nd && l->fwalls == l->walls && l->fnp == nk &&
          (nk == 0 || memcmp(key, l->fkey, (size_t)nk * sizeof(long)) == 0);
  if (!*same) {
    susp_free(&l->fkey);
    l->fkey = key;
    l->fkey_cap = np;
    l->fnp = nk;
    l->fn = l->n;
    l->fnd = l->nd;
    l->fwalls = l->walls;
  } else {
    susp_free(&key);
  }
  return SUSP_OK;
}

/* K = M_self^-1 + the pair blocks of xi < xi_p + the wall blocks (upper triangle, symmetrised
 * blocks) in CHOLMOD's compressed-column form, *A. Leaving the pairs at xi_p <= xi < xi_c out
 * changes the preconditioner only, never the operator A (fcm_lub_apply: every pair): the weak
 * couplings there join the pair graph of a dense packing into one network whose fill grows as
 * N^1.5 (docs/accuracy_cost_fcm_lubrication.md sections 13-14). */
static int lub_assemble_k(fcm_lub *l, cholmod_sparse **A) {
  susp_ctx *ctx = l->ctx;
  const int nd = l->nd, n = l->n, LB = SUSP_RES_MAT_N, LH = LB / 2;
  const size_t m = (size_t)n * nd;
  long nk = 0; /* the pairs of K: xi < xi_p (fcm_lub_in_k); the operator has all np */
  for (long q = 0; q < l->np; q++)
    nk += fcm_lub_in_k(l, q);
  const size_t nnz = m + (size_t)nk * (2 * nd) * (2 * nd) + (size_t)n * nd * nd * 2;
  cholmod_triplet *T = cholmod_allocate_triplet(m, m, nnz, 1, CHOLMOD_REAL, &l->cc);
  SUSP_CHECK(ctx, T, SUSP_ERR_MEMORY, "CHOLMOD triplet of %zu entries", nnz);
  int *ti = T->i, *tj = T->j;
  double *tx = T->x;
  size_t k = 0;
#define LUB_ADD(r, c, v)                                                                           \
  do {                                                                                             \
    if ((r) <= (c)) {                                                                              \
      ti[k] = (int)(r);                                                                            \
      tj[k] = (int)(c);                                                                            \
      tx[k] = (v);                                                                                 \
      k++;                                                                                         \
    }                                                                                              \
  } while (0)
  for (int i = 0; i < n; i++)
    for (int c = 0; c < nd; c++)
      LUB_ADD((size_t)i * nd + c, (size_t)i * nd + c, fcm_lub_self_resistance(l, i, c));
  for (long q = 0; q < l->np; q++) {
    if (!fcm_lub_in_k(l, q)) continue;
    const double *B = l->blk + (size_t)q * LB * LB;
    const int p[2] = {l->pi[q], l->pj[q]};
    for (int s = 0; s < 2; s++)
      for (int c = 0; c < nd; c++)
        for (int t = 0; t < 2; t++)
          for (int e = 0; e < nd; e++) {
            const int br = s * LH + c, bc = t * LH + e;
            LUB_ADD((size_t)p[s] * nd + c, (size_t)p[t] * nd + e,
                    0.5 * (B[br * LB + bc] + B[bc * LB + br]));
          }
  }
  for (int i = 0; i < n && l->walls; i++)
    for (int s = 0; s < 2; s++) {
      const double *W = l->wblk + 72 * i + 36 * s;
      for (int c = 0; c < nd; c++)
        for (int e = 0; e < nd; e++)
          LUB_ADD((size_t)i * nd + c, (size_t)i * nd + e, 0.5 * (W[6 * c + e] + W[6 * e + c]));
    }
#undef LUB_ADD
  T->nnz = k;
  *A = cholmod_triplet_to_sparse(T, k, &l->cc);
  cholmod_free_triplet(&T, &l->cc);
  SUSP_CHECK(ctx, *A, SUSP_ERR_MEMORY, "CHOLMOD sparse matrix");
  return SUSP_OK;
}

/* Factor K = M_self^-1 + R^L_UU. 1 in *ok on success, 0 when CHOLMOD finds it not positive
 * definite. With par.factor_reuse the symbolic analysis (fill-reducing ordering, elimination
 * tree, supernodes: functions of the pattern alone) is kept while the pattern is unchanged
 * (lub_pattern_same) and only the numeric factorisation is redone: the same ordering and the
 * same arithmetic as a fresh analysis, so the factor is the same to the bit
 * (tests/validation/test_lubric_factor_reuse.c). */
static int lub_factor(fcm_lub *l, int *ok) {
  susp_ctx *ctx = l->ctx;
  const size_t m = (size_t)l->n * l->nd;
  if (!l->cc_started) {
    cholmod_start(&l->cc);
    l->cc.print = 0;
    l->cc_started = 1;
  }
  susp_timer_start(ctx, "fcm.lubrication.factor");
  int same = 0, rc = SUSP_OK;
  if (l->par.factor_reuse) rc = lub_pattern_same(l, &same);
  cholmod_sparse *A = NULL;
  if (!rc) rc = lub_assemble_k(l, &A);
  if (!rc && !same) {
    if (l->L) cholmod_free_factor(&l->L, &l->cc);
    susp_timer_start(ctx, "fcm.lubrication.analyze");
    l->L = cholmod_analyze(A, &l->cc);
    susp_timer_stop(ctx, "fcm.lubrication.analyze");
    if (l->L) /* the fill and flops of the factor: what its cost grows with (section 13 of
                 docs/accuracy_cost_fcm_lubrication.md) */
      susp_log_debug(ctx,
                     "lubrication factor analysis: m %zu, nnz(K upper) %.0f, ordering %d (of "
                     "CHOLMOD_NATURAL 0, GIVEN 1, AMD 2, METIS 3, NESDIS 4), nnz(L) %.4g, flops "
                     "%.4g, %s",
                     m, (double)cholmod_nnz(A, &l->cc), l->cc.method[l->cc.selected].ordering,
                     l->cc.method[l->cc.selected].lnz, l->cc.method[l->cc.selected].fl,
                     l->L->is_super ? "supernodal" : "simplicial");
  }
  if (!rc && l->L) cholmod_factorize(A, l->L, &l->cc);
  if (A) cholmod_free_sparse(&A, &l->cc);
  susp_timer_stop(ctx, "fcm.lubrication.factor");
  SUSP_CALL(ctx, rc);
  SUSP_CHECK(ctx, l->L, SUSP_ERR_MEMORY, "CHOLMOD analysis failed (status %d)", l->cc.status);
  *ok = l->cc.status == CHOLMOD_OK && l->L->minor == (size_t)m;
  if (!*ok) l->fnp = -1; /* a failed factor is analysed afresh next time */
  return SUSP_OK;
}

/* y = P^-1 x = K^-1 M_self^-1 x (y, x [m]; may alias). */
static int lub_precond(fcm_lub *l, const double *x, double *y) {
  const int nd = l->nd;
  const size_t m = (size_t)l->n * nd;
  cholmod_dense *B = cholmod_allocate_dense(m, 1, m, CHOLMOD_REAL, &l->cc);
  SUSP_CHECK(l->ctx, B, SUSP_ERR_MEMORY, "CHOLMOD dense vector");
  double *bx = B->x;
  for (size_t r = 0; r < m; r++)
    bx[r] = x[r] * fcm_lub_self_resistance(l, (int)(r / nd), (int)(r % nd));
  susp_timer_start(l->ctx, "fcm.lubrication.precond");
  cholmod_dense *X = cholmod_solve(CHOLMOD_A, l->L, B, &l->cc);
  susp_timer_stop(l->ctx, "fcm.lubrication.precond");
  cholmod_free_dense(&B, &l->cc);
  SUSP_CHECK(l->ctx, X, SUSP_ERR_MEMORY, "CHOLMOD solve failed (status %d)", l->cc.status);
  memcpy(y, X->x, m * sizeof(double));
  cholmod_free_dense(&X, &l->cc);
  return SUSP_OK;
}

typedef struct lub_call {
  fcm_lub_mobility_fn mob;
  fcm_lub_pass_fn pass;
  void *user;
  long cg, passes;
  susp_solver_reason worst;
  double *ld, *Sc, *Vo, *Eo; /* saddle route scratch: loads, velocities [n][nd]; S, E [n][5] */
} lub_call;

static int lub_mob(fcm_lub *l, lub_call *c, int background, const double *load, double *u,
                   double *S) {
  susp_solver_stats st = {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0};
  SUSP_CALL(l->ctx, c->mob(c->user, background, load, u, S, &st));
  c->cg += st.iterations;
  c->passes += 1 + st.iterations + (st.iterations > 0); /* fcm_stresslet_solve's passes */
  if (st.reason != SUSP_SOLVER_CONVERGED && st.reason != SUSP_SOLVER_NOT_RUN) c->worst = st.reason;
  return SUSP_OK;
}

static double lub_dot(const double *a, const double *b, size_t m) {
  double s = 0.0;
  for (size_t k = 0; k < m; k++)
    s += a[k] * b[k];
  return s;
}

/* w = A z = z + M R^L z (scratch f [m]). */
static int lub_op(fcm_lub *l, lub_call *c, const double *z, double *w, double *f) {
  const size_t m = (size_t)l->n * l->nd;
  fcm_lub_apply(l, z, f);
  SUSP_CALL(l->ctx, lub_mob(l, c, 0, f, w, NULL));
  for (size_t k = 0; k < m; k++)
    w[k] += z[k];
  return SUSP_OK;
}

/* The Krylov problem: operator w = A z (scratch f [m]) and right preconditioner y = P^-1 x on
 * vectors of length m. */
typedef struct lub_krylov {
  size_t m;
  int (*op)(fcm_lub *l, lub_call *c, const double *z, double *w, double *f);
  int (*prec)(fcm_lub *l, const double *x, double *y);
} lub_krylov;

/* The GMRES residual b - A x of the cycle that converged, from its Arnoldi basis V [j+1][m]:
 * with Q = G_(j-1) .. G_0 the Givens rotations, Q (beta e_0 - Hbar y) = g_j e_j, so the residual
 * is g_j V Q^T e_j (no operator application). res [m]. */
static void lub_gmres_residual(const double *V, size_t m, int j, const double *cs, const double *sn,
                               double gj, double *res) {
  double q[512] = {0};
  q[j] = 1.0;
  for (int i = j - 1; i >= 0; i--) { /* q = G_i^T q on entries i, i + 1 */
    const double a = q[i], bb = q[i + 1];
    q[i] = cs[i] * a - sn[i] * bb;
    q[i + 1] = sn[i] * a + cs[i] * bb;
  }
  memset(res, 0, m * sizeof(double));
  for (int i = 0; i <= j; i++)
    for (size_t k = 0; k < m; k++)
      res[k] += gj * q[i] * V[(size_t)i * m + k];
}

/* Restarted right-preconditioned GMRES from x = 0 (modified Gram-Schmidt, Givens); stops at
 * |b - A x| <= tol |b| (bnorm > 0: that |b| instead of b's own norm). res (NULL: not wanted)
 * [m]: on convergence the residual b - A x (the recurrence's; the true one after a restart). */
static int lub_gmres(fcm_lub *l, lub_call *c, const lub_krylov *kp, const double *b, double bnorm,
                     double *x, susp_solver_stats *st, double *res) {
  susp_ctx *ctx = l->ctx;
  const size_t m = kp->m;
  const int kr = l->par.restart;
  SUSP_CALL(ctx, lub_work(l, (size_t)(kr + 4) * m + (size_t)(kr + 1) * (kr + 4)));
  double *V = l->work, *w = V + (size_t)(kr + 1) * m, *f = w + m, *z = f + m;
  double *H = z + m, *g = H + (size_t)(kr + 1) * kr; /* Hessenberg [kr+1][kr], g [kr+1] */
  memset(x, 0, m * sizeof(double));
  const double rn0 = sqrt(lub_dot(b, b, m)), bn = bnorm > 0.0 ? bnorm : rn0;
  st->iterations = 0;
  st->reason = SUSP_SOLVER_CONVERGED;
  st->residual = 0.0;
  if (res) memcpy(res, b, m * sizeof(double)); /* the residual of x = 0 */
  if (rn0 == 0.0) return SUSP_OK;
  const double target = l->par.tol * bn;
  double rn = rn0;
  st->residual = rn0 / bn;
  if (bnorm > 0.0 && rn0 <= target) return SUSP_OK; /* a warm start already within tol */
  memcpy(w, b, m * sizeof(double));                 /* residual of x = 0 */
  st->reason = SUSP_SOLVER_MAX_ITERATIONS;
  double sn_[512], cs_[512], y[512]; /* Givens rotations, the small solve */
  SUSP_CHECK(ctx, kr <= 511, SUSP_ERR_INPUT, "GMRES restart %d above 511", kr);
  while (st->iterations < l->par.max_iterations) {
    for (size_t k = 0; k < m; k++)
      V[k] = w[k] / rn;
    memset(g, 0, (size_t)(kr + 1) * sizeof(double));
    g[0] = rn;
    int j = 0;
    for (; j < kr && st->iterations < l->par.max_iterations; j++) {
      st->iterations++;
      SUSP_CALL(ctx, kp->prec(l, V + (size_t)j * m, z));
      double *vn = V + (size_t)(j + 1) * m;
      SUSP_CALL(ctx, kp->op(l, c, z, vn, f));
      for (int i = 0; i <= j; i++) {
        const double h = lub_dot(vn, V + (size_t)i * m, m);
        H[i * kr + j] = h;
        for (size_t k = 0; k < m; k++)
          vn[k] -= h * V[(size_t)i * m + k];
      }
      const double hn = sqrt(lub_dot(vn, vn, m));
      H[(j + 1) * kr + j] = hn;
      if (!isfinite(hn)) {
        st->reason = SUSP_SOLVER_DIVERGED;
        return SUSP_OK;
      }
      if (hn > 0.0)
        for (size_t k = 0; k < m; k++)
          vn[k] /= hn;
      for (int i = 0; i < j; i++) { /* earlier rotations */
        const double a = H[i * kr + j], bb = H[(i + 1) * kr + j];
        H[i * kr + j] = cs_[i] * a + sn_[i] * bb;
        H[(i + 1) * kr + j] = -sn_[i] * a + cs_[i] * bb;
      }
      const double a = H[j * kr + j], bb = H[(j + 1) * kr + j], rr = hypot(a, bb);
      cs_[j] = rr > 0.0 ? a / rr : 1.0;
      sn_[j] = rr > 0.0 ? bb / rr : 0.0;
      H[j * kr + j] = rr;
      H[(j + 1) * kr + j] = 0.0;
      g[j + 1] = -sn_[j] * g[j];
      g[j] = cs_[j] * g[j];
      rn = fabs(g[j + 1]);
      if (rn <= target || hn == 0.0) {
        j++;
        break;
      }
    }
    /* y = H^-1 g (upper triangular j x j), x += P^-1 V y */
    for (int i = j - 1; i >= 0; i--) {
      double s = g[i];
      for (int k = i + 1; k < j; k++)
        s -= H[i * kr + k] * y[k];
      y[i] = s / H[i * kr + i];
    }
    memset(f, 0, m * sizeof(double));
    for (int i = 0; i < j; i++)
      for (size_t k = 0; k < m; k++)
        f[k] += y[i] * V[(size_t)i * m + k];
    SUSP_CALL(ctx, kp->prec(l, f, z));
    for (size_t k = 0; k < m; k++)
      x[k] += z[k];
    st->residual = rn / bn;
    if (rn <= target) {
      st->reason = SUSP_SOLVER_CONVERGED;
      if (res) lub_gmres_residual(V, m, j, cs_, sn_, g[j], res);
      return SUSP_OK;
    }
    if (st->iterations >= l->par.max_iterations) break;
    /* restart: true residual w = b - A x */
    SUSP_CALL(ctx, kp->op(l, c, x, w, f));
    for (size_t k = 0; k < m; k++)
      w[k] = b[k] - w[k];
    rn = sqrt(lub_dot(w, w, m));
    st->residual = rn / bn;
    if (rn <= target) {
      st->reason = SUSP_SOLVER_CONVERGED;
      if (res) memcpy(res, w, m * sizeof(double));
      return SUSP_OK;
    }
  }
  return SUSP_OK;
}

/* ---- saddle route ----------------------------------------------------------------------
 * The rigidity constraint and the lubrication in one linear system over x = (u, s): u [n][nd]
 * the disturbance motion, s [n][5] the FCM stresslets in the orthonormal basis
 * (fcm/kernels_impl.h). With the grand mobility pass H(f, S) = (V, E) (one Stokes solve, no
 * constraint: fcm_lub_pass_fn), the two conditions
 *     u = V(F - f0 - R^L u, S),   E(F - f0 - R^L u, S) = 0   (E including E_inf)
 * are, H being linear,
 *     A x = [ u + H_V(R^L u, -S) ; D H_E(R^L u, -S) ] = b = [ V ; D E ](F - f0, S = 0)
 * (D = diag(a_i) on the strain rows, so that every row is a velocity and the residual norm
 * mixes like quantities). Eliminating s gives back the nested route's (I + M R^L) u = b (M the
 * constrained mobility: the Schur complement), so both solve the same problem. Each GMRES
 * iteration is one Stokes solve. Right preconditioner, block diagonal:
 *   velocity block (I + M_self R^L)^-1 = K^-1 M_self^-1 (the nested route's, CHOLMOD),
 *   stresslet block (D K_self)^-1 = (20/3) pi mu a_i^2 per particle (K_self = the unbounded
 *   self stresslet block, the stresslet CG's preconditioner),
 * exact for isolated spheres (a sphere's own force does not strain it, and its own stresslet
 * does not move it). */

/* w = A z (z, w [m_u + 5n]); f unused (the scratch of lub_call is used). */
static int lub_saddle_op(fcm_lub *l, lub_call *c, const double *z, double *w, double *f) {
  (void)f;
  const int n = l->n;
  const size_t m = (size_t)n * l->nd;
  fcm_lub_apply(l, z, c->ld);
  for (int i = 0; i < n; i++) {
    double comp[5];
    fcm_basis_to_sym(z + m + 5 * (size_t)i, comp);
    for (int k = 0; k < 5; k++)
      c->Sc[5 * i + k] = -comp[k];
  }
  c->passes++;
  SUSP_CALL(l->ctx, c->pass(c->user, 0, c->ld, c->Sc, c->Vo, c->Eo));
  for (size_t k = 0; k < m; k++)
    w[k] = z[k] + c->Vo[k];
  for (int i = 0; i < n; i++) {
    double *wi = w + m + 5 * (size_t)i;
    fcm_sym_to_basis(c->Eo + 5 * i, wi);
    for (int k = 0; k < 5; k++)
      wi[k] *= l->radius[i];
  }
  return SUSP_OK;
}

/* y = P^-1 x: the velocity block by CHOLMOD, the stresslet block per particle. */
static int lub_saddle_precond(fcm_lub *l, const double *x, double *y) {
  const int n = l->n;
  const size_t m = (size_t)n * l->nd;
  SUSP_CALL(l->ctx, lub_precond(l, x, y));
  for (int i = 0; i < n; i++) {
    const double a = l->radius[i], cs = 20.0 / 3.0 * M_PI * l->mu * a * a;
    for (int k = 0; k < 5; k++)
      y[m + 5 * (size_t)i + k] = cs * x[m + 5 * (size_t)i + k];
  }
  return SUSP_OK;
}

/* One physical pass (background on) with the loads load - R^L x_u and the stresslets of x_s:
 * r = [V - x_u ; D E], the residual of A x = b; V, E left in c->Vo, c->Eo. */
static int lub_saddle_residual(fcm_lub *l, lub_call *c, const double *load, const double *x,
                               double *r) {
  const int n = l->n;
  const size_t m = (size_t)n * l->nd;
  fcm_lub_apply(l, x, c->ld);
  for (size_t k = 0; k < m; k++)
    c->ld[k] = load[k] - c->ld[k];
  for (int i = 0; i < n; i++)
    fcm_basis_to_sym(x + m + 5 * (size_t)i, c->Sc + 5 * i);
  c->passes++;
  SUSP_CALL(l->ctx, c->pass(c->user, 1, c->ld, c->Sc, c->Vo, c->Eo));
  for (size_t k = 0; k < m; k++)
    r[k] = c->Vo[k] - x[k];
  for (int i = 0; i < n; i++) {
    double *ri = r + m + 5 * (size_t)i;
    fcm_sym_to_basis(c->Eo + 5 * i, ri);
    for (int k = 0; k < 5; k++)
      ri[k] *= l->radius[i];
  }
  return SUSP_OK;
}

/* ---- the saddle route's start (fcm.lubrication_warm_start) -------------------------------
 * The history holds the last FCM_LUB_HIST solutions x = (u, s) with their solve times, each with
 * its near-field load y = K u + f0 (K = M_self^-1 + R^L_UU and f0 of the configuration it was
 * solved in, both over K's pairs, xi < xi_p: the start inverts the factored K, so that a
 * configuration that does not move gives back its u) and, with par.hist_correct, x replaced by x +
 * P^-1 r (r the residual the solve stopped at: one preconditioned Richardson step, no Stokes solve;
 * the solver error of the entries, which the extrapolation amplifies, is what limits the start at
 * small steps). The start x0 of a solve at time t is the least-squares polynomial of degree
 * par.hist_degree in time through the most recent entries of distinct times (up to par.hist_nodes;
 * of two entries at one time the later: an RK3 stage and the candidate at the same time), evaluated
 * at t; with degree nodes - 1 (the defaults 3 and 2) the Lagrange interpolant, x0 = 3 x_n - 3
 * x_(n-1) + x_(n-2) for AB3. With par.hist_force the velocity block is instead u0 = K^-1 (y0 - f0)
 * in the new configuration, y0 the same fit of the loads. The number of nodes falls (to the last
 * entry at worst) when t lies further outside the nodes than twice their span, or the weights' sum
 * |w_j| exceeds 20 (an extrapolation that amplifies the nodes' solver error more than 20x; the
 * first AB3 step after the RK3 start, nodes t + dt, t + dt/2, t, has 17). The history is used
 * only while it belongs to this system: same n and nd, the solver's warm-start stresslets equal
 * to the last solve's (a warm start set from outside, e.g. a checkpoint, restarts it), and no
 * particle moved by more than half its radius since the last entry (another configuration);
 * otherwise x0 = (u of the last entry, S_warm), the previous-solve start. */

/* Room for the history at n particles (the entries are kept when it already fits). */
static int lub_hist_reserve(fcm_lub *l, int n) {
  if (n <= l->hcap) return SUSP_OK;
  susp_free(&l->hx);
  susp_free(&l->hpos);
  susp_free(&l->dref);
  susp_free(&l->bpos);
  susp_free(&l->hslast);
  l->hcap = l->hn = 0;
  l->bref = 0.0;
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, (size_t)FCM_LUB_HIST * n * FCM_LUB_HSTRIDE, sizeof(double),
                                &l->hx));
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, (size_t)n * 3, sizeof(double), &l->hpos));
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, (size_t)n * (6 + 5 + 12), sizeof(double), &l->dref));
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, (size_t)n * 3, sizeof(double), &l->bpos));
  SUSP_CALL(l->ctx, susp_calloc(l->ctx, (size_t)n * 5, sizeof(double), &l->hslast));
  l->hcap = n;
  return SUSP_OK;
}

static double *lub_hist_x(const fcm_lub *l, int k) {
  return l->hx + (size_t)k * l->hcap * FCM_LUB_HSTRIDE;
}

/* 1 when some particle is further than f radii from ref [n][3] (periodic: nearest image). */
static int lub_moved(const fcm_lub *l, const double *pos, const double *ref, double f) {
  for (int i = 0; i < l->n; i++) {
    double r2 = 0.0;
    for (int k = 0; k < 3; k++) {
      double dk = pos[3 * i + k] - ref[3 * i + k];
      if (l->dom.periodic[k]) dk -= l->dom.length[k] * nearbyint(dk / l->dom.length[k]);
      r2 += dk * dk;
    }
    if (r2 > f * f * l->radius[i] * l->radius[i]) return 1;
  }
  return 0;
}

/* 1 when the history belongs to this solve's system (the comment above); x_s = the warm start
 * in basis coordinates [5n]. */
static int lub_hist_usable(const fcm_lub *l, const double *x_s, const double *pos) {
  const int n = l->n;
  if (l->hn == 0 || l->h_n != n || l->h_nd != l->nd || !pos) return 0;
  const double *last = l->hslast; /* the last solve's stresslets as returned */
  double d = 0.0, s = 0.0;
  for (size_t k = 0; k < 5 * (size_t)n; k++) {
    d = fmax(d, fabs(x_s[k] - last[k]));
    s = fmax(s, fabs(last[k]));
  }
  if (d > 1e-10 * s) return 0; /* round-off of the basis <-> component conversion: ~1e-16 */
  return !lub_moved(l, pos, l->hpos, 0.5);
}

/* Weights w [q] of the least-squares polynomial of degree p (< q) through the nodes tn [q],
 * evaluated at t: x0 = sum_j w_j x_j. In s = (t_j - t) / h the fit is c = (V^T V)^-1 V^T x,
 * V_jk = s_j^k, and x0 = c_0, so w = V z with (V^T V) z = e_0 (Cholesky; p <= 5). p = q - 1 is
 * the Lagrange interpolant. 0 when the normal equations are singular (coincident nodes). */
static int lub_fit_weights(const double *tn, int q, int p, double t, double *w) {
  double h = 0.0, s[FCM_LUB_HIST], G[36] = {0}, z[6] = {1.0, 0, 0, 0, 0, 0};
  for (int j = 0; j < q; j++)
    h = fmax(h, fabs(tn[j] - t));
  if (!(h > 0.0)) return 0;
  for (int j = 0; j < q; j++)
    s[j] = (tn[j] - t) / h;
  const int np = p + 1;
  for (int a = 0; a < np; a++) /* G = V^T V, [np][np] row-major */
    for (int b = 0; b < np; b++)
      for (int j = 0; j < q; j++)
        G[np * a + b] += pow(s[j], a + b);
  /* G z = e_0 by Cholesky (LAPACK); not positive definite: coincident nodes */
  if (LAPACKE_dposv(LAPACK_ROW_MAJOR, 'L', np, 1, G, np, z, 1) != 0) return 0;
  for (int j = 0; j < q; j++) {
    w[j] = 0.0;
    for (int a = 0; a < np; a++)
      w[j] += z[a] * pow(s[j], a);
  }
  return 1;
}

/* x0 [len] at time t from the usable history (the comment above), fitted to up to nodes solves
 * with degree deg; *order: nodes used. */
static void lub_hist_extrapolate(const fcm_lub *l, double t, size_t len, int nodes, int deg,
                                 double *x0, int *order) {
  int idx[FCM_LUB_HIST], q = 0;
  const int qmax = nodes < FCM_LUB_HIST ? nodes : FCM_LUB_HIST - 1;
  const double eps = 1e-12 * fmax(1.0, fabs(t));
  for (int k = l->hn - 1; k >= 0 && q < qmax; k--) {
    int dup = 0;
    for (int j = 0; j < q; j++)
      dup |= fabs(l->ht[k] - l->ht[idx[j]]) <= eps;
    if (!dup) idx[q++] = k;
  }
  double w[FCM_LUB_HIST] = {1.0}, tn[FCM_LUB_HIST];
  for (int j = 0; j < q; j++)
    tn[j] = l->ht[idx[j]];
  for (; q > 1; q--) { /* the most nodes whose extrapolation stays tame */
    double lo = INFINITY, hi = -INFINITY, wsum = 0.0;
    for (int j = 0; j < q; j++) {
      lo = fmin(lo, tn[j]);
      hi = fmax(hi, tn[j]);
    }
    const double out = fmax(0.0, fmax(lo - t, t - hi));
    const int p = deg < q - 1 ? deg : q - 1;
    if (!lub_fit_weights(tn, q, p, t, w)) continue;
    for (int j = 0; j < q; j++)
      wsum += fabs(w[j]);
    if (out <= 2.0 * (hi - lo) && wsum <= 20.0) break;
  }
  if (q <= 1) {
    q = q < 1 ? q : 1;
    w[0] = 1.0;
  }
  memset(x0, 0, len * sizeof(double));
  for (int j = 0; j < q; j++) {
    const double *xj = lub_hist_x(l, idx[j]);
    for (size_t k = 0; k < len; k++)
      x0[k] += w[j] * xj[k];
  }
  *order = q;
}

/* Append x [mt] solved at time t, positions pos (NULL: none; the history then restarts with
 * it and is not extrapolated from). */
static void lub_hist_push(fcm_lub *l, const double *x, size_t mt, double t, const double *pos,
                          int usable) {
  if (!usable || l->h_n != l->n || l->h_nd != l->nd) l->hn = 0;
  if (l->hn == FCM_LUB_HIST) { /* drop the oldest */
    memmove(l->hx, lub_hist_x(l, 1),
            (size_t)(FCM_LUB_HIST - 1) * l->hcap * FCM_LUB_HSTRIDE * sizeof(double));
    memmove(l->ht, l->ht + 1, (FCM_LUB_HIST - 1) * sizeof(double));
    l->hn--;
  }
  memcpy(lub_hist_x(l, l->hn), x, mt * sizeof(double));
  l->ht[l->hn++] = t;
  l->h_n = l->n;
  l->h_nd = l->nd;
  if (pos) memcpy(l->hpos, pos, 3 * (size_t)l->n * sizeof(double));
}

/* The drive of b (what b is linear in, besides the operator): the loads load - f0 [m], the
 * background strain [5n] and the wall terms [12n]; *changed = 1 when a block moved by more than
 * 10 % of its norm at the last check solve (or one of them is zero there and not now). */
static void lub_drive_compare(const fcm_lub *l, const double *load, int *changed) {
  const int n = l->n;
  const size_t m = (size_t)n * l->nd;
  const double *blk[3] = {load, l->einf, l->dwall};
  const size_t len[3] = {m, 5 * (size_t)n, l->walls ? 12 * (size_t)n : 0};
  const double *ref = l->dref;
  *changed = 0;
  for (int b = 0; b < 3; b++) {
    double dd = 0.0, rr = 0.0;
    for (size_t k = 0; k < len[b]; k++) {
      dd += (blk[b][k] - ref[k]) * (blk[b][k] - ref[k]);
      rr += ref[k] * ref[k];
    }
    if (dd > 0.01 * rr) *changed = 1;
    ref += len[b];
  }
}

static void lub_drive_store(fcm_lub *l, const double *load) {
  const int n = l->n;
  const size_t m = (size_t)n * l->nd;
  memcpy(l->dref, load, m * sizeof(double));
  memcpy(l->dref + m, l->einf, 5 * (size_t)n * sizeof(double));
  if (l->walls) memcpy(l->dref + m + 5 * (size_t)n, l->dwall, 12 * (size_t)n * sizeof(double));
}

/* The start fitted to the history (nodes, degree deg) at time t: x0 [my] = the fit of the
 * entries, and with force its velocity block replaced by u0 = K^-1 y0 (y0 the fit of the
 * entries' near-field loads y = K u, K = M_self^-1 + R^L of this configuration: a pair's load
 * changes smoothly where its gap, and so its relative velocity, changes fast). */
static int lub_start_fit(fcm_lub *l, double t, int nodes, int deg, int force, const double *f0,
                         double *x0, int *order) {
  const size_t m = (size_t)l->n * l->nd, mt = m + 5 * (size_t)l->n;
  lub_hist_extrapolate(l, t, mt + m, nodes, deg, x0, order);
  if (!force) return SUSP_OK;
  for (size_t k = 0; k < m; k++) /* K^-1 (y - f0) = P^-1 (M_self (y - f0)) */
    x0[k] = (x0[mt + k] - f0[k]) / fcm_lub_self_resistance(l, (int)(k / l->nd), (int)(k % l->nd));
  SUSP_CALL(l->ctx, lub_precond(l, x0, x0));
  return SUSP_OK;
}

/* The saddle solve from x0 (S_warm NULL: x0 = 0; else the start of fcm.lubrication_warm_start,
 * the comment above) at time t, positions pos. Passes:
 *  - |b|: the pass with the loads alone (x = 0); skipped by LEAN on all but check solves, which
 *    then stop at |r| <= tol |b_ref|, b_ref the |b| of the last check solve. A check solve is
 *    the first of a history, every par.check_every-th, and one whose drive (loads, background
 *    strain, wall terms: what b is linear in) moved by more than 10 % since the last check, or
 *    whose last solve did not converge;
 *  - r0 = b - A x0 (the same pass as |b| when x0 = 0);
 *  - GMRES on A d = r0, x = x0 + d;
 *  - the physical pass at x: the motion returned (u = V, as the nested route's last solve) and
 *    the true residual, which must be within 10x the tolerance; LEAN: only on check solves
 *    (and always with par.final_pass), else u = the iterate x_u.
 * u [m_u], S [n][5] components. */
static int lub_saddle_solve(fcm_lub *l, lub_call *c, const fcm_lub_fcm *fcm, const double *load,
                            double *u, double *S, susp_solver_stats *gs) {
  susp_ctx *ctx = l->ctx;
  const int n = l->n, mode = l->par.warm_start;
  const double *S_warm = fcm->S_warm;
  const size_t m = (size_t)n * l->nd, mt = m + 5 * (size_t)n;
  SUSP_CALL(ctx, lub_hist_reserve(l, n > 0 ? n : 1));
  const size_t my = mt + m; /* a history entry: x, then y = K u */
  double *buf = NULL;       /* x, r, d, res [mt]; xh, xs [my]; ld, Vo [m]; Sc, Eo [5n] */
  SUSP_CALL(ctx, susp_calloc(ctx, 4 * mt + 2 * my + 2 * m + 10 * (size_t)n, sizeof(double), &buf));
  double *x = buf, *r = x + mt, *d = r + mt, *res = d + mt, *xh = res + mt, *xs = xh + my;
  c->ld = xs + my;
  c->Vo = c->ld + m;
  c->Sc = c->Vo + m;
  c->Eo = c->Sc + 5 * (size_t)n;
  int rc = SUSP_OK, usable = 0, order = 0, changed = 1;
  const int lean = mode == FCM_LUB_WARM_LEAN;
  if (S_warm) { /* the previous-solve start: (u of the last solve, S_warm) */
    if (l->hn > 0 && l->h_n == n && l->h_nd == l->nd)
      memcpy(x, lub_hist_x(l, l->hn - 1), m * sizeof(double));
    for (int i = 0; i < n; i++)
      fcm_sym_to_basis(S_warm + 5 * i, x + m + 5 * (size_t)i);
    usable = mode != FCM_LUB_WARM_PREVIOUS && lub_hist_usable(l, x + m, fcm->pos);
  }
  if (usable) {
    fcm_lub_background_k(l, c->ld); /* f0 of this configuration (K's pairs) */
    rc = lub_start_fit(l, fcm->time, l->par.hist_nodes, l->par.hist_degree, l->par.hist_force,
                       c->ld, xs, &order);
    if (rc) goto out;
    memcpy(x, xs, mt * sizeof(double));
  }
  if (lean && usable && l->bref > 0.0) lub_drive_compare(l, load, &changed);
  /* b_ref is re-measured (the |b| pass) when it may be stale: a new history, a changed drive, a
   * solve that did not converge; with check_b = 0 the periodic check solve keeps it unless a
   * particle moved by FCM_LUB_B_MOVE radii since it was measured (b is the unlubricated FCM
   * mobility of the drive, smooth in the positions on the scale of a radius) */
  const int stale = !lean || !S_warm || !usable || changed || !(l->bref > 0.0) || !fcm->pos ||
                    lub_moved(l, fcm->pos, l->bpos, FCM_LUB_B_MOVE);
  const int check = stale || l->since_check + 1 >= l->par.check_every;
  const int measure_b = check && (stale || l->par.check_b);
  double bn = l->bref;
  if (measure_b || !S_warm) { /* |b| (and r0 = b when cold) */
    memset(d, 0, mt * sizeof(double));
    rc = lub_saddle_residual(l, c, load, d, r);
    if (rc) goto out;
    bn = sqrt(lub_dot(r, r, mt));
  }
  if (S_warm) {
    rc = lub_saddle_residual(l, c, load, x, r);
    if (rc) goto out;
  }
  const double r0n = sqrt(lub_dot(r, r, mt)); /* for the log: the start's residual */
  const lub_krylov kp = {mt, lub_saddle_op, lub_saddle_precond};
  rc = lub_gmres(l, c, &kp, r, bn, d, gs, res);
  if (rc) goto out;
  for (size_t k = 0; k < mt; k++)
    x[k] += d[k];
  if (check || l->par.final_pass) {
    rc = lub_saddle_residual(l, c, load, x, r);
    if (rc) goto out;
    memcpy(res, r, mt * sizeof(double)); /* the true residual, for the history's correction */
    memcpy(u, c->Vo, m * sizeof(double));
    gs->residual = bn > 0.0 ? sqrt(lub_dot(r, r, mt)) / bn : 0.0;
    if (gs->reason == SUSP_SOLVER_CONVERGED && !(gs->residual <= 10.0 * l->par.tol)) {
      /* the recurrence converged but the true residual did not follow (loss of orthogonality):
         reported, not hidden */
      gs->reason = SUSP_SOLVER_MAX_ITERATIONS;
    }
  } else {
    memcpy(u, x, m * sizeof(double)); /* gs->residual: GMRES's, relative to b_ref */
  }
  if (measure_b) {
    l->bref = bn;
    lub_drive_store(l, load);
    if (fcm->pos) memcpy(l->bpos, fcm->pos, 3 * (size_t)n * sizeof(double));
  }
  if (check) {
    l->since_check = 0;
  } else {
    l->since_check++;
  }
  if (gs->reason != SUSP_SOLVER_CONVERGED) l->bref = 0.0; /* the next solve checks */
  /* the history's entry: x, or with hist_correct x + P^-1 (b - A x), one
   * preconditioned Richardson step on the residual GMRES stopped at (no Stokes solve; the
   * returned motion and stresslets stay x's, whose residual is the one verified); then
   * y = K u = M_self^-1 u + R^L u of it, the near-field loads */
  memcpy(xh, x, mt * sizeof(double));
  if (l->par.hist_correct && gs->reason == SUSP_SOLVER_CONVERGED && mode != FCM_LUB_WARM_PREVIOUS) {
    rc = lub_saddle_precond(l, res, d);
    if (rc) goto out;
    for (size_t k = 0; k < mt; k++)
      xh[k] += d[k];
  }
  fcm_lub_apply_k(l, xh, xh + mt); /* K's pairs: the start inverts this K (lub_start_fit) */
  fcm_lub_background_k(l, c->ld);
  for (size_t k = 0; k < m; k++)
    xh[mt + k] += c->ld[k] + fcm_lub_self_resistance(l, (int)(k / l->nd), (int)(k % l->nd)) * xh[k];
  lub_hist_push(l, xh, my, fcm->time, fcm->pos, usable || l->hn == 0);
  memcpy(l->hslast, x + m, 5 * (size_t)n * sizeof(double));
  for (int i = 0; i < n && S; i++)
    fcm_basis_to_sym(x + m + 5 * (size_t)i, S + 5 * i);
  susp_log_debug(ctx,
                 "lubrication saddle: start order %d, |r0| / (tol |b|) %.3g, %s solve, %d GMRES "
                 "iterations, %ld Stokes solves",
                 order, bn > 0.0 ? r0n / (l->par.tol * bn) : 0.0, check ? "check" : "lean",
                 gs->iterations, c->passes);
out:
  c->ld = c->Vo = c->Sc = c->Eo = NULL;
  susp_free(&buf);
  return rc;
}

/* Dense reference: A = I + M R^L assembled from n nd homogeneous solves, dgesv. */
static int lub_dense_solve(fcm_lub *l, lub_call *c, const double *b, double *x,
                           susp_solver_stats *st) {
  susp_ctx *ctx = l->ctx;
  const size_t m = (size_t)l->n * l->nd;
  SUSP_CALL(ctx, lub_work(l, 3 * m * m + 2 * m));
  double *Mm = l->work, *R = Mm + m * m, *A = R + m * m, *e = A + m * m, *col = e + m;
  for (size_t k = 0; k < m; k++) {
    memset(e, 0, m * sizeof(double));
    e[k] = 1.0;
    SUSP_CALL(ctx, lub_mob(l, c, 0, e, col, NULL));
    for (size_t r = 0; r < m; r++)
      Mm[r * m + k] = col[r];
  }
  fcm_lub_dense(l, R);
  for (size_t r = 0; r < m; r++)
    for (size_t k = 0; k < m; k++) {
      double s = r == k ? 1.0 : 0.0;
      for (size_t q = 0; q < m; q++)
        s += Mm[r * m + q] * R[q * m + k];
      A[r * m + k] = s;
    }
  memcpy(x, b, m * sizeof(double));
  lapack_int *piv = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, m, sizeof(lapack_int), &piv));
  const lapack_int info =
      LAPACKE_dgesv(LAPACK_ROW_MAJOR, (lapack_int)m, 1, A, (lapack_int)m, piv, x, 1);
  susp_free(&piv);
  st->iterations = (int)m;
  st->residual = 0.0;
  st->reason = info == 0 ? SUSP_SOLVER_CONVERGED : SUSP_SOLVER_BREAKDOWN;
  return SUSP_OK;
}

int fcm_lub_solve(fcm_lub *l, const fcm_lub_fcm *fcm, const double *F, double *u, double *S,
                  double *SL, susp_solver_stats *st, long *cg_iterations, long *passes) {
  susp_ctx *ctx = l->ctx;
  const size_t m = (size_t)l->n * l->nd;
  lub_call c = {fcm->mob, fcm->pass, fcm->user, 0,   0, SUSP_SOLVER_CONVERGED,
                NULL,     NULL,      NULL,      NULL};
  const int saddle = l->par.saddle && !l->par.dense && fcm->pass;
  double *buf = NULL; /* [3][m]: loads, f0 / scratch, b */
  SUSP_CALL(ctx, susp_calloc(ctx, 3 * (m > 0 ? m : 1), sizeof(double), &buf));
  double *load = buf, *f0 = buf + m, *b = buf + 2 * m;
  int rc = SUSP_OK;
  fcm_lub_background(l, f0);
  for (size_t k = 0; k < m; k++)
    load[k] = (F ? F[k] : 0.0) - f0[k];
  susp_solver_stats gs = {SUSP_SOLVER_NOT_RUN, 0, 0.0, 0, 0};
  if (!fcm_lub_active(l)) { /* nothing to correct: the plain FCM solve */
    rc = lub_mob(l, &c, 1, load, u, S);
    goto done;
  }
  if (!saddle) {
    rc = lub_mob(l, &c, 1, load, b, NULL);
    if (rc) goto done;
  }
  susp_timer_start(ctx, "fcm.lubrication.solve");
  if (l->par.dense) {
    rc = lub_dense_solve(l, &c, b, u, &gs);
  } else {
    int ok = 0;
    rc = lub_factor(l, &ok);
    if (!rc && !ok) {
      susp_log_warn(ctx, "lubrication: M_self^-1 + R^L is not positive definite (CHOLMOD)");
      gs.reason = SUSP_SOLVER_BREAKDOWN;
    } else if (!rc && saddle) {
      rc = lub_saddle_solve(l, &c, fcm, load, u, S, &gs);
    } else if (!rc) {
      const lub_krylov kp = {m, lub_op, lub_precond};
      rc = lub_gmres(l, &c, &kp, b, 0.0, u, &gs, NULL);
    }
  }
  susp_timer_stop(ctx, "fcm.lubrication.solve");
  if (rc || saddle) goto done; /* the saddle route ended with its physical pass */
  /* the physical solve with the final lubrication loads */
  fcm_lub_apply(l, u, f0);
  for (size_t k = 0; k < m; k++)
    load[k] -= f0[k];
  memcpy(b, u, m * sizeof(double));
  rc = lub_mob(l, &c, 1, load, u, S);
  if (rc) goto done;
  {
    double dn = 0.0, un = 0.0;
    for (size_t k = 0; k < m; k++) {
      dn += (u[k] - b[k]) * (u[k] - b[k]);
      un += u[k] * u[k];
    }
    gs.residual = un > 0.0 ? sqrt(dn / un) : sqrt(dn);
  }
done:
  if (!rc && SL) fcm_lub_stresslets(l, u, SL);
  susp_free(&buf);
  if (rc) return rc;
  if (gs.reason == SUSP_SOLVER_CONVERGED && c.worst != SUSP_SOLVER_CONVERGED)
    gs.reason = c.worst; /* an inner stresslet CG that did not converge */
  if (gs.reason != SUSP_SOLVER_CONVERGED && gs.reason != SUSP_SOLVER_NOT_RUN)
    susp_log_warn(ctx, "lubrication solve stopped after %d iterations (%s), residual %.3g",
                  gs.iterations, susp_solver_reason_name(gs.reason), gs.residual);
  st->reason = gs.reason;
  st->iterations = gs.iterations;
  st->residual = gs.residual;
  if (cg_iterations) *cg_iterations = c.cg;
  if (passes) *passes = c.passes;
  return SUSP_OK;
}

int fcm_lub_buffers_reserve(susp_ctx *ctx, double **buf, int *cap, int n, int with_wall,
                            fcm_lub_buffers *v) {
  const int stride = 6 + 6 + 3 + 3 + 3 + 3 + 5 + 5 + 5 + 5 + (with_wall ? 18 : 0);
  if (n > *cap) {
    susp_free(buf);
    *cap = 0;
    SUSP_CALL(ctx, susp_calloc(ctx, (size_t)n * stride, sizeof(double), buf));
    *cap = n;
  }
  double *p = *buf;
  const size_t m = (size_t)*cap;
  v->F = p;
  v->u = p + 6 * m;
  v->force = p + 12 * m;
  v->torque = p + 15 * m;
  v->vel = p + 18 * m;
  v->omg = p + 21 * m;
  v->S = p + 24 * m;
  v->SL = p + 29 * m;
  v->einf = p + 34 * m;
  v->warm = p + 39 * m;
  v->dwall = with_wall ? p + 44 * m : NULL;
  v->gwall = with_wall ? p + 56 * m : NULL;
  return SUSP_OK;
}
