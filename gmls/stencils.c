/* GMLS stencil weights: neighbour search, local weighted least squares by QR, CSR output.
 *
 * Per target x_i (seed §7.1, METHOD.md §2): with d_j = (x_j - x_i)/eps_i and S = diag(sqrt W_j)
 *   A = S P (rows: samples lambda_j of the basis), A = Q R (dgeqrf),
 *   c = R^-1 Q^T S u, so a target functional tau gives tau^T c = (S Q R^-T tau)^T u and the
 *   weights alpha = S Q [R^-T tau; 0] (dtrtrs + dormqr), scaled by eps^-order.
 * The general staggered basis (GMLS_BASIS_STAGGERED_VECTOR, eq. 7.1.4 with p in (P_m)^dim) is
 * rank deficient on purpose: the edge average of p . t_ij over the segment from the target
 * (the origin) to x_j is (1/|d|) int_0^1 p(s d) . d ds, zero for every p with x . p = 0, so the
 * rank is dim P_{m+1} - 1 (that of the gradient form: q(x) = int_0^1 p(s x) . x ds has the same
 * samples). It is factored by column-pivoted QR (dgeqp3), A P = Q [R11 R12; 0 R22], with the
 * numerical rank r = #{k : |R_kk| > GMLS_RANK_TOL |R_00|} required to equal that rank, and the
 * basic solution c = P [R11^-1 Q1^T b; 0] is used (not the minimum-norm one): the target
 * functional div p(0) vanishes on the null space (it is 0 on x . p = 0 at the origin, degree by
 * degree), so it lies in the row space and every least-squares solution gives it the same
 * value; the weights are S Q1 R11^-T (P^T tau)_1..r.
 * Targets are independent: OpenMP over targets, each with its own heap workspace, so the
 * weights do not depend on the number of threads. */
#include "gmls_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef _OPENMP
#include <omp.h>
#endif

static double now(void) {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  return susp_wtime();
#endif
}

/* Everything a target solve needs, shared (read-only) by the threads. */
typedef struct job {
  const gmls_params *p;
  const gmls_cloud *src;
  const double *tx; /* [nt][dim] */
  gmls_space sp;
  gmls_funcs fn;
  double *lambda; /* [nf][nb] */
  int nops;
  gmls_opplan plan[GMLS_OP_COUNT];
  gmls_csr *out[GMLS_OP_COUNT];
  int staggered; /* edge samples, the self edge first */
  int pivoted;   /* general staggered basis: pivoted QR, rank = rank */
  int oshift;    /* eps scaling of the samples (1: (q_j - q_i)/|x_j - x_i|) */
  int rank;      /* expected rank of the local problem */
  int eper;      /* enrichment functions per centre (0: none; gmls_params.enrich) */
  int maxe;      /* enrichment columns at most: eper * GMLS_ENRICH_MAXC */
  gmls_stencils *s;
  int maxrow;
  int *status;  /* [nt] 0 ok, else a TS_ code */
  double *cond; /* [nt] estimated condition numbers */
} job;

enum {
  TS_OK = 0,
  TS_FEW = 1,
  TS_COND = 2,
  TS_LAPACK = 3,
  TS_MEMORY = 4,
  TS_SELF = 5,
  TS_PERIOD = 6,
  TS_RANK = 7
};

/* Relative tolerance on |R_kk| / |R_00| of the pivoted QR: the null directions of the general
 * staggered basis come out at round-off (~1e-15), the identified ones above 1 / max_cond. */
static const double GMLS_RANK_TOL = 1e-10;

/* Per-thread workspace (heap). */
typedef struct wspace {
  double *a;    /* [maxrow][nb] column-major sqrt(W) P, then its QR factors */
  double *sw;   /* [maxrow] sqrt(W_j) (times 1/|d_j| for edge samples) */
  double *tau;  /* [nb] */
  double *b;    /* [maxrow][nf] column-major right-hand sides, then weights */
  double *work; /* [lwork] */
  int lwork;
  double *pw;                /* [3][maxpow+1] powers of the scaled displacement */
  double *dtr;               /* [3 nb] dtrcon */
  lapack_int *iw;            /* [nb] */
  lapack_int *jpvt;          /* [nb] column pivots of dgeqp3 */
  int r;                     /* numerical rank of the last factorisation */
  int nbt;                   /* columns of the current target: nb + ne */
  int ne;                    /* enrichment columns of the current target */
  int cen[GMLS_ENRICH_MAXC]; /* its enriching centres */
  double *lam;               /* [nf][nb + maxe] functionals of the current target (enriched only) */
  double t_asm, t_fac, t_app, t_sto;
} wspace;

static void wspace_free(wspace *w) {
  susp_free(&w->a);
  susp_free(&w->sw);
  susp_free(&w->tau);
  susp_free(&w->b);
  susp_free(&w->work);
  susp_free(&w->pw);
  susp_free(&w->dtr);
  susp_free(&w->iw);
  susp_free(&w->jpvt);
  susp_free(&w->lam);
}

static int wspace_alloc(susp_ctx *ctx, const job *jb, wspace *w) {
  const int nb = jb->sp.nb + jb->maxe, nf = jb->fn.nf, mr = jb->maxrow > 1 ? jb->maxrow : 1;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)mr * nb, sizeof(double), &w->a));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)mr, sizeof(double), &w->sw));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb, sizeof(double), &w->tau));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)mr * nf, sizeof(double), &w->b));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)3 * (jb->sp.maxpow + 1), sizeof(double), &w->pw));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)3 * nb, sizeof(double), &w->dtr));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb, sizeof(lapack_int), &w->iw));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb, sizeof(lapack_int), &w->jpvt));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nb * nf, sizeof(double), &w->lam));
  double q1 = 0.0, q2 = 0.0, q3 = 0.0;
  /* workspace queries (lwork = -1): a nonzero info is an argument error, a bug here */
  lapack_int info = LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, mr, nb, w->a, mr, w->tau, &q1, -1);
  if (!info && jb->pivoted)
    info = LAPACKE_dgeqp3_work(LAPACK_COL_MAJOR, mr, nb, w->a, mr, w->jpvt, w->tau, &q3, -1);
  q1 = fmax(q1, q3);
  if (!info)
    info = LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'N', mr, nf, nb < mr ? nb : mr, w->a, mr,
                               w->tau, w->b, mr, &q2, -1);
  SUSP_CHECK(ctx, info == 0, SUSP_ERR_INTERNAL,
             "LAPACK workspace query failed (info %d) for a %d x %d least-squares problem",
             (int)info, mr, nb);
  w->lwork = (int)fmax(fmax(q1, q2), (double)(nb + nf) * 64);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)w->lwork, sizeof(double), &w->work));
  return SUSP_OK;
}

/* ---- local problem --------------------------------------------------------------------- */

/* One row of the general staggered basis (column stride nrow): the edge average
 * int_0^1 p(s d) . d/|d| ds of p = e_c x^e is d^e d_c / (|d| (|e| + 1)) (eq. 7.1.4; d scaled,
 * pw [3][mp] its powers). */
static void assemble_edge_vector(const gmls_space *sp, const double *pw, int mp, const double d[3],
                                 double r, double rs, double *a, int nrow) {
  for (int b = 0; b < sp->nb; b++)
    for (int q = sp->tptr[b]; q < sp->tptr[b + 1]; q++) {
      const gmls_term *tm = &sp->terms[q];
      const double m = pw[tm->e[0]] * pw[mp + tm->e[1]] * pw[2 * mp + tm->e[2]];
      const int deg = tm->e[0] + tm->e[1] + tm->e[2];
      a[(size_t)b * nrow] += rs * tm->coef * m * d[tm->comp] / (r * (deg + 1));
    }
}

/* The enrichment columns nb .. nb + ne of target t (gmls/enrich.c) and their functionals in
 * w->lam: a sample of an enrichment function phi in the scaled problem is the physical sample
 * (phi(x_j), or (phi(x_j) - phi(x_t)) / |d_j| for edge samples, d_j scaled) times the row
 * factor, and a functional of derivative order o is eps^o times the physical derivative at the
 * target, the same scaling as the monomials of the scaled coordinates. */
static void assemble_enrich(const job *jb, int t, int nrow, wspace *w) {
  const gmls_stencils *s = jb->s;
  const gmls_enrich *en = jb->p->enrich;
  const int nb = jb->sp.nb, nc = jb->sp.ncomp, nf = jb->fn.nf, nbt = w->nbt;
  const int k0 = s->nbr_ptr[t], cnt = s->nbr_ptr[t + 1] - k0, first = jb->staggered;
  const double eps = s->eps[t];
  const double *y = jb->tx + (size_t)t * 3;
  const int e0[3] = {0, 0, 0};
  for (int q = 0; q < w->ne; q++) {
    const int c = w->cen[q / jb->eper], f = q % jb->eper, col = nb + q;
    double xt[3];
    gmls_disp(jb->p->domain, 3, y, en->centre + 3 * (size_t)c, xt);
    const double ft = first ? gmls_enrich_eval_centre(en, c, jb->p->basis, f, 0, e0, xt) : 0.0;
    for (int k = first; k < cnt; k++) {
      double d[3], xj[3];
      const double *pj = jb->src->x + (size_t)s->nbr_idx[k0 + k] * 3;
      gmls_disp(jb->p->domain, 3, pj, y, d);
      for (int i = 0; i < 3; i++)
        xj[i] = xt[i] + d[i]; /* x_j - X_c through the target's image */
      const int row0 = (k - first) * nc;
      double rs = w->sw[row0];
      if (first) rs *= eps / sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      for (int cc = 0; cc < nc; cc++)
        w->a[(size_t)col * nrow + row0 + cc] =
            rs * (gmls_enrich_eval_centre(en, c, jb->p->basis, f, cc, e0, xj) - ft);
    }
    for (int fi = 0; fi < nf; fi++) {
      double v = 0.0;
      for (int i = 0; i < jb->fn.natom[fi]; i++) {
        const gmls_atom *at = &jb->fn.atom[fi][i];
        v += at->coef * gmls_enrich_eval_centre(en, c, jb->p->basis, f, at->comp, at->e, xt);
      }
      w->lam[(size_t)fi * nbt + col] = v * pow(eps, jb->fn.order[fi]);
    }
  }
  for (int fi = 0; fi < nf; fi++)
    for (int b = 0; b < nb; b++)
      w->lam[(size_t)fi * nbt + b] = jb->lambda[fi * nb + b];
}

/* Fill w->a (nrow x nbt, column-major) and w->sw for target t; returns the number of rows. */
static int assemble(const job *jb, int t, wspace *w) {
  const gmls_stencils *s = jb->s;
  const gmls_space *sp = &jb->sp;
  const int dim = s->dim, nc = sp->ncomp, mp = jb->sp.maxpow + 1;
  const int k0 = s->nbr_ptr[t], cnt = s->nbr_ptr[t + 1] - k0;
  const int first = jb->staggered; /* the self edge (k = 0) carries no flux sample */
  const int nrow = (cnt - first) * nc;
  const double eps = s->eps[t];
  const double *y = jb->tx + (size_t)t * dim;
  w->ne = jb->eper ? jb->eper * gmls_enrich_select(jb->p->enrich, jb->p->domain, y, w->cen) : 0;
  w->nbt = sp->nb + w->ne;
  memset(w->a, 0, sizeof(double) * (size_t)nrow * w->nbt);
  for (int k = first; k < cnt; k++) {
    double d[3];
    gmls_disp(jb->p->domain, dim, jb->src->x + (size_t)s->nbr_idx[k0 + k] * dim, y, d);
    for (int q = 0; q < 3; q++)
      d[q] /= eps;
    const double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    double sw = sqrt(gmls_kernel_w(jb->p->kernel, jb->p->kernel_power, r));
    /* staggered sample (q(x_j) - q(x_i)) / |x_j - x_i| (eq. 7.1.3), q(0) = 0: eps goes into
     * the functional scaling, 1/|d_j| into the row */
    const double rs = jb->staggered && !jb->pivoted ? sw / r : sw;
    for (int q = 0; q < 3; q++) {
      w->pw[q * mp] = 1.0;
      for (int e = 1; e < mp; e++)
        w->pw[q * mp + e] = w->pw[q * mp + e - 1] * d[q];
    }
    const int row0 = (k - first) * nc;
    for (int c = 0; c < nc; c++)
      w->sw[row0 + c] = sw;
    if (jb->pivoted) {
      assemble_edge_vector(sp, w->pw, mp, d, r, rs, w->a + row0, nrow);
      continue;
    }
    for (int b = 0; b < sp->nb; b++)
      for (int q = sp->tptr[b]; q < sp->tptr[b + 1]; q++) {
        const gmls_term *tm = &sp->terms[q];
        const double m = w->pw[tm->e[0]] * w->pw[mp + tm->e[1]] * w->pw[2 * mp + tm->e[2]];
        w->a[(size_t)b * nrow + row0 + tm->comp] += rs * tm->coef * m;
      }
  }
  if (w->ne) assemble_enrich(jb, t, nrow, w);
  return nrow;
}

/* Pivoted QR with the numerical rank w->r (general staggered basis); returns a TS_ code. */
static int factor_pivoted(const job *jb, int nrow, wspace *w) {
  const int nb = jb->sp.nb;
  memset(w->jpvt, 0, sizeof(lapack_int) * (size_t)nb); /* all columns free */
  lapack_int info = LAPACKE_dgeqp3_work(LAPACK_COL_MAJOR, nrow, nb, w->a, nrow, w->jpvt, w->tau,
                                        w->work, w->lwork);
  if (info) return TS_LAPACK;
  const double r00 = fabs(w->a[0]);
  int r = 0;
  while (r < nb && r < nrow && fabs(w->a[(size_t)r * nrow + r]) > GMLS_RANK_TOL * r00)
    r++;
  w->r = r;
  return r == jb->rank ? TS_OK : TS_RANK;
}

/* QR and condition estimate (of R, or of R11 for the pivoted QR); returns a TS_ code. */
static int factor(const job *jb, int nrow, wspace *w, double *cond) {
  int nb = w->nbt;
  if (nrow < nb) return TS_FEW;
  lapack_int info = 0;
  if (jb->pivoted) {
    const int st = factor_pivoted(jb, nrow, w);
    *cond = INFINITY;
    if (st) return st;
    nb = w->r;
  } else {
    info = LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, nrow, nb, w->a, nrow, w->tau, w->work, w->lwork);
    w->r = nb;
  }
  if (info) return TS_LAPACK;
  double rcond = 0.0;
  info =
      LAPACKE_dtrcon_work(LAPACK_COL_MAJOR, '1', 'U', 'N', nb, w->a, nrow, &rcond, w->dtr, w->iw);
  if (info) return TS_LAPACK;
  *cond = rcond > 0.0 ? 1.0 / rcond : INFINITY;
  if (!(rcond * jb->p->max_cond >= 1.0)) return TS_COND;
  return TS_OK;
}

/* b <- S Q [R^-T lambda^T; 0] eps^-order: the weights of every functional on every row
 * (pivoted: S Q [R11^-T (P^T lambda^T)_1..r; 0]). */
static int solve_functionals(const job *jb, int t, int nrow, wspace *w) {
  const int nb = w->nbt, nf = jb->fn.nf, r = w->r;
  const double *lam = w->ne ? w->lam : jb->lambda; /* [nf][nb] */
  memset(w->b, 0, sizeof(double) * (size_t)nrow * nf);
  for (int f = 0; f < nf; f++)
    for (int b = 0; b < r; b++)
      w->b[(size_t)f * nrow + b] = lam[f * nb + (jb->pivoted ? w->jpvt[b] - 1 : b)];
  lapack_int info =
      LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'U', 'T', 'N', r, nf, w->a, nrow, w->b, nrow);
  if (info) return TS_LAPACK;
  /* lwork = nf (< nf * block size) selects LAPACK's unblocked dorm2r: for these small panels
   * forming the block reflector T (dlarft) costs more than it saves */
  /* pivoted: the reflectors beyond r act on rows > r, zero in [y; 0], so r of them suffice */
  info = LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'N', nrow, nf, r, w->a, nrow, w->tau, w->b,
                             nrow, w->work, nf);
  if (info) return TS_LAPACK;
  const double eps = jb->s->eps[t];
  for (int f = 0; f < nf; f++) {
    const double sc = pow(eps, -(jb->fn.order[f] - jb->oshift));
    for (int i = 0; i < nrow; i++)
      w->b[(size_t)f * nrow + i] *= w->sw[i] * sc;
  }
  return TS_OK;
}

/* ---- CSR output ------------------------------------------------------------------------ */

static int entries_per_target(const gmls_opplan *pl, int o, int dim, int cnt) {
  if (pl->kind == GMLS_PLAN_EDGE) return cnt - 1;
  if (pl->kind == GMLS_PLAN_STAGLAP) return cnt;
  return cnt * gmls_opplan_per_nbr(pl, o, dim);
}

static void write_row(const job *jb, const gmls_opplan *pl, int t, int o, int nrow,
                      const double *alpha, gmls_csr *a) {
  const gmls_stencils *s = jb->s;
  const int dim = s->dim, k0 = s->nbr_ptr[t], cnt = s->nbr_ptr[t + 1] - k0;
  const int nd = gmls_data_ncomp(dim, s->p.basis);
  const gmls_rowplan *rp = &pl->row[o];
  int *col = a->col + a->rowptr[t * pl->nout + o];
  double *val = a->val + a->rowptr[t * pl->nout + o];
  int n = 0;
  if (pl->kind == GMLS_PLAN_SEPARABLE) {
    for (int k = 0; k < cnt; k++)
      for (int i = 0; i < rp->nitem; i++) {
        col[n] = s->nbr_idx[k0 + k] * nd + rp->comp[i];
        val[n++] = rp->sign[i] * alpha[(size_t)rp->func[i] * nrow + k];
      }
  } else if (pl->kind == GMLS_PLAN_COUPLED) {
    for (int k = 0; k < cnt; k++)
      for (int d = 0; d < dim; d++) {
        double v = 0.0;
        for (int i = 0; i < rp->nitem; i++)
          v += rp->sign[i] * alpha[(size_t)rp->func[i] * nrow + k * dim + d];
        col[n] = s->nbr_idx[k0 + k] * dim + d;
        val[n++] = v;
      }
  } else if (pl->kind == GMLS_PLAN_EDGE) {
    for (int k = 1; k < cnt; k++) {
      col[n] = k0 + k;
      val[n++] = alpha[k - 1];
    }
  } else {
    /* div_h grad_h p = sum_j alpha_j (p_j - p_i) / |x_j - x_i| (eqs. 7.1.3-7.1.4) */
    const double *y = jb->tx + (size_t)t * dim;
    double sum = 0.0;
    col[0] = s->nbr_idx[k0];
    n = 1;
    for (int k = 1; k < cnt; k++) {
      double d[3];
      gmls_disp(jb->p->domain, dim, jb->src->x + (size_t)s->nbr_idx[k0 + k] * dim, y, d);
      const double v = alpha[k - 1] / sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      col[n] = s->nbr_idx[k0 + k];
      val[n++] = v;
      sum += v;
    }
    val[0] = -sum;
  }
}

static int target_compute(const job *jb, int t, wspace *w) {
  const double t0 = now();
  const int nrow = assemble(jb, t, w);
  const double t1 = now();
  int st = factor(jb, nrow, w, &jb->cond[t]);
  const double t2 = now();
  w->t_asm += t1 - t0;
  w->t_fac += t2 - t1;
  if (st) return st;
  st = solve_functionals(jb, t, nrow, w);
  if (st) return st;
  const double t3 = now();
  const gmls_stencils *s = jb->s;
  if (s->p.store & GMLS_STORE_FUNCTIONALS)
    memcpy(s->fw + s->fw_off[t], w->b, sizeof(double) * (size_t)nrow * jb->fn.nf);
  if (s->p.store & GMLS_STORE_CSR)
    for (int q = 0; q < jb->nops; q++)
      for (int o = 0; o < jb->plan[q].nout; o++)
        write_row(jb, &jb->plan[q], t, o, nrow, w->b, jb->out[q]);
  w->t_app += t3 - t2;
  w->t_sto += now() - t3;
  return TS_OK;
}

/* ---- driver ---------------------------------------------------------------------------- */

static int check_params(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src) {
  SUSP_CHECK(ctx, p->dim == 2 || p->dim == 3, SUSP_ERR_INPUT, "GMLS dim = %d is not 2 or 3",
             p->dim);
  SUSP_CHECK(ctx, src && src->dim == p->dim && src->n > 0, SUSP_ERR_INPUT,
             "GMLS sources must be a non-empty cloud of dimension %d", p->dim);
  SUSP_CHECK(ctx,
             p->kernel == GMLS_KERNEL_WENDLAND || (p->kernel_power >= 0 && p->kernel_power <= 16),
             SUSP_ERR_INPUT, "GMLS kernel power %d out of range 0..16", p->kernel_power);
  SUSP_CHECK(ctx, p->support != GMLS_SUPPORT_COUNT || p->k >= 1, SUSP_ERR_INPUT,
             "GMLS neighbour count k = %d must be positive", p->k);
  SUSP_CHECK(ctx, p->mult > 1.0 || (p->support == GMLS_SUPPORT_SPACING && p->mult > 0.0),
             SUSP_ERR_INPUT, "GMLS support multiplier %g must exceed 1", p->mult);
  SUSP_CHECK(ctx, p->store >= 1 && p->store <= 3, SUSP_ERR_INPUT,
             "GMLS store = %d: use GMLS_STORE_CSR and/or GMLS_STORE_FUNCTIONALS", p->store);
  SUSP_CHECK(ctx, p->max_cond >= 1.0, SUSP_ERR_INPUT, "GMLS max_cond %g must be >= 1", p->max_cond);
  return SUSP_OK;
}

static int setup_job(susp_ctx *ctx, job *jb, const gmls_op *ops, int nops) {
  const gmls_params *p = jb->p;
  SUSP_CALL(ctx, gmls_space_build(ctx, p->dim, p->basis, p->degree, &jb->sp));
  int second = 0; /* curl curl on the vector basis needs the second derivatives */
  for (int q = 0; q < nops; q++)
    second |= p->basis == GMLS_BASIS_VECTOR && ops[q] == GMLS_OP_CURLCURL;
  gmls_funcs_for_basis(p->dim, p->basis, second, &jb->fn);
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)jb->fn.nf * jb->sp.nb, sizeof(double), &jb->lambda));
  gmls_funcs_matrix(&jb->sp, &jb->fn, jb->lambda);
  SUSP_CHECK(ctx, nops >= 1 && nops <= GMLS_OP_COUNT, SUSP_ERR_INPUT,
             "GMLS: %d operators requested (1..%d)", nops, GMLS_OP_COUNT);
  jb->nops = nops;
  for (int q = 0; q < nops; q++) {
    for (int r = 0; r < q; r++)
      SUSP_CHECK(ctx, ops[r] != ops[q], SUSP_ERR_INPUT, "GMLS operator %s requested twice",
                 gmls_op_name(ops[q]));
    SUSP_CALL(ctx, gmls_opplan_make(ctx, p->dim, p->basis, ops[q], &jb->plan[q]));
  }
  jb->staggered = gmls_is_staggered(p->basis);
  jb->pivoted = p->basis == GMLS_BASIS_STAGGERED_VECTOR;
  jb->oshift = p->basis == GMLS_BASIS_STAGGERED;
  jb->rank = jb->pivoted ? gmls_basis_size(p->dim, GMLS_BASIS_STAGGERED, p->degree) : jb->sp.nb;
  if (p->enrich && p->enrich->n > 0) {
    jb->eper = gmls_enrich_per_centre(p->basis, p->enrich->strain);
    SUSP_CHECK(ctx, p->dim == 3 && jb->eper > 0, SUSP_ERR_INPUT,
               "GMLS enrichment: the %s basis in %dD has no Stokes enrichment (div-free, scalar "
               "and staggered bases in 3D)",
               gmls_basis_name(p->basis), p->dim);
    SUSP_CHECK(ctx, p->enrich->centre && p->enrich->radius, SUSP_ERR_INPUT,
               "GMLS enrichment: %d centres without positions or radii", p->enrich->n);
    for (int c = 0; c < p->enrich->n; c++) {
      SUSP_CHECK(ctx, p->enrich->radius[c] > 0.0, SUSP_ERR_INPUT,
                 "GMLS enrichment: centre %d has radius %g (must be positive)", c,
                 p->enrich->radius[c]);
      const double cf = p->enrich->focal ? p->enrich->focal[c] : 0.0;
      SUSP_CHECK(ctx,
                 cf == 0.0 || (cf > 0.0 && cf < p->enrich->radius[c] && p->enrich->axis &&
                               p->enrich->quad && p->enrich->nquad > 0),
                 SUSP_ERR_INPUT,
                 "GMLS enrichment: line centre %d has focal half-length %g (semi-major axis %g) "
                 "or no axis / quadrature rule",
                 c, cf, p->enrich->radius[c]);
    }
    jb->maxe = jb->eper * GMLS_ENRICH_MAXC;
  }
  return SUSP_OK;
}

/* Rows of the local problem vs the basis size, and the self node of staggered targets. */
static int check_neighbourhoods(susp_ctx *ctx, job *jb) {
  const gmls_stencils *s = jb->s;
  jb->maxrow = 0;
  for (int t = 0; t < s->nt; t++) {
    const int cnt = s->nbr_ptr[t + 1] - s->nbr_ptr[t];
    const int nrow = (cnt - jb->staggered) * jb->sp.ncomp;
    if (nrow > jb->maxrow) jb->maxrow = nrow;
    if (nrow < jb->rank) {
      susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                       "GMLS target %d has %d neighbours: %d samples for a %s basis of %d "
                       "functions (m = %d)",
                       t, cnt, nrow, gmls_basis_name(s->p.basis), jb->rank, s->p.degree);
      susp_error_hint(ctx, "use a larger support (neighbour count or support multiplier)");
      return SUSP_ERR_INPUT;
    }
    if (jb->staggered) {
      double d[3];
      gmls_disp(jb->p->domain, s->dim, jb->src->x + (size_t)s->nbr_idx[s->nbr_ptr[t]] * s->dim,
                jb->tx + (size_t)t * s->dim, d);
      SUSP_CHECK(ctx, d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0, SUSP_ERR_INPUT,
                 "staggered GMLS target %d is not a source point (its own node)", t);
    }
  }
  return SUSP_OK;
}

static int alloc_functionals(susp_ctx *ctx, job *jb) {
  gmls_stencils *s = jb->s;
  s->nf = jb->fn.nf;
  if (!(s->p.store & GMLS_STORE_FUNCTIONALS)) return SUSP_OK;
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nt + 1, sizeof(long), &s->fw_off));
  for (int t = 0; t < s->nt; t++) {
    const int cnt = s->nbr_ptr[t + 1] - s->nbr_ptr[t];
    s->fw_off[t + 1] = s->fw_off[t] + (long)(cnt - jb->staggered) * jb->sp.ncomp * jb->fn.nf;
  }
  SUSP_CALL(ctx, gmls_alloc_big(ctx, (size_t)s->fw_off[s->nt] + 1, sizeof(double), &s->fw));
  return SUSP_OK;
}

static int alloc_outputs(susp_ctx *ctx, job *jb) {
  gmls_stencils *s = jb->s;
  const int nd = gmls_data_ncomp(s->dim, s->p.basis);
  SUSP_CALL(ctx, alloc_functionals(ctx, jb));
  if (!(s->p.store & GMLS_STORE_CSR)) return SUSP_OK;
  for (int q = 0; q < jb->nops; q++) {
    const gmls_opplan *pl = &jb->plan[q];
    long nnz = 0;
    for (int t = 0; t < s->nt; t++)
      for (int o = 0; o < pl->nout; o++)
        nnz += entries_per_target(pl, o, s->dim, s->nbr_ptr[t + 1] - s->nbr_ptr[t]);
    SUSP_CHECK(ctx, nnz < 2147483647L, SUSP_ERR_INPUT, "GMLS %s: %ld weights overflow int",
               gmls_op_name(pl->op), nnz);
    const int ncols = pl->kind == GMLS_PLAN_EDGE      ? s->nbr_ptr[s->nt]
                      : pl->kind == GMLS_PLAN_STAGLAP ? jb->src->n
                                                      : jb->src->n * nd;
    SUSP_CALL(ctx, gmls_csr_alloc(ctx, s->nt * pl->nout, ncols, (int)nnz, &jb->out[q]));
    gmls_csr *a = jb->out[q];
    int r = 0;
    for (int t = 0; t < s->nt; t++)
      for (int o = 0; o < pl->nout; o++, r++)
        a->rowptr[r + 1] =
            a->rowptr[r] + entries_per_target(pl, o, s->dim, s->nbr_ptr[t + 1] - s->nbr_ptr[t]);
    s->op[pl->op] = a;
  }
  return SUSP_OK;
}

/* Edge gradient of eq. 7.1.3 on every edge id. */
static int build_edge_grad(susp_ctx *ctx, job *jb) {
  gmls_stencils *s = jb->s;
  const int ne = s->nbr_ptr[s->nt];
  SUSP_CALL(ctx, gmls_csr_alloc(ctx, ne, jb->src->n, 2 * (ne - s->nt), &s->edge_grad));
  gmls_csr *g = s->edge_grad;
  int n = 0;
  for (int t = 0; t < s->nt; t++) {
    const int k0 = s->nbr_ptr[t], self = s->nbr_idx[k0];
    g->rowptr[k0 + 1] = n;
    for (int k = k0 + 1; k < s->nbr_ptr[t + 1]; k++) {
      double d[3];
      gmls_disp(jb->p->domain, s->dim, jb->src->x + (size_t)s->nbr_idx[k] * s->dim,
                jb->tx + (size_t)t * s->dim, d);
      const double inv = 1.0 / sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      g->col[n] = self;
      g->val[n++] = -inv;
      g->col[n] = s->nbr_idx[k];
      g->val[n++] = inv;
      g->rowptr[k + 1] = n;
    }
  }
  return SUSP_OK;
}

static int report_failure(susp_ctx *ctx, const job *jb) {
  for (int t = 0; t < jb->s->nt; t++) {
    const int st = jb->status[t];
    if (!st) continue;
    const double *y = jb->tx + (size_t)t * jb->s->dim;
    SUSP_CHECK(ctx, st != TS_MEMORY, SUSP_ERR_MEMORY, "GMLS workspace: out of memory");
    SUSP_CHECK(ctx, st != TS_LAPACK, SUSP_ERR_INTERNAL, "GMLS target %d: LAPACK failed", t);
    SUSP_CHECK(ctx, st != TS_FEW, SUSP_ERR_INPUT,
               "GMLS target %d (x = %g, %g, %g): %d neighbours are too few for its basis with "
               "the Stokes enrichment (%d + %d functions)",
               t, y[0], y[1], jb->s->dim == 3 ? y[2] : 0.0,
               jb->s->nbr_ptr[t + 1] - jb->s->nbr_ptr[t], jb->sp.nb, jb->maxe);
    if (st == TS_RANK) {
      susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                       "GMLS stencil at target %d (x = %g, %g, %g): numerical rank of the %s "
                       "problem differs from %d (pivoted QR, tolerance %.0e)",
                       t, y[0], y[1], jb->s->dim == 3 ? y[2] : 0.0, gmls_basis_name(jb->p->basis),
                       jb->rank, GMLS_RANK_TOL);
      susp_error_hint(ctx, "use a larger support (neighbour count or support multiplier) or a "
                           "lower degree");
      return SUSP_ERR_INPUT;
    }
    susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                     "GMLS stencil at target %d (x = %g, %g, %g) is badly conditioned: "
                     "estimated cond = %.3g > %.3g with %d neighbours for %d basis functions",
                     t, y[0], y[1], jb->s->dim == 3 ? y[2] : 0.0, jb->cond[t], jb->p->max_cond,
                     jb->s->nbr_ptr[t + 1] - jb->s->nbr_ptr[t], jb->sp.nb);
    susp_error_hint(ctx, "use a larger support (neighbour count or support multiplier) or a "
                         "lower degree");
    return SUSP_ERR_INPUT;
  }
  return SUSP_OK;
}

static int run_targets(susp_ctx *ctx, job *jb, wspace *ws, int nth) {
  for (int i = 0; i < nth; i++)
    SUSP_CALL(ctx, wspace_alloc(ctx, jb, &ws[i]));
#pragma omp parallel for schedule(dynamic, 32) num_threads(nth)
  for (int t = 0; t < jb->s->nt; t++) {
#ifdef _OPENMP
    wspace *w = &ws[omp_get_thread_num()];
#else
    wspace *w = &ws[0];
#endif
    jb->status[t] = target_compute(jb, t, w);
  }
  gmls_timing *tm = &jb->s->timing;
  for (int i = 0; i < nth; i++) {
    tm->assemble += ws[i].t_asm;
    tm->factor += ws[i].t_fac;
    tm->apply += ws[i].t_app;
    tm->store += ws[i].t_sto;
  }
  for (int t = 0; t < jb->s->nt; t++)
    if (jb->cond[t] > jb->s->max_cond) jb->s->max_cond = jb->cond[t];
  SUSP_CALL(ctx, report_failure(ctx, jb));
  return SUSP_OK;
}

static int compute(susp_ctx *ctx, job *jb, const gmls_op *ops, int nops, wspace **ws, int nth) {
  gmls_stencils *s = jb->s;
  SUSP_CALL(ctx, setup_job(ctx, jb, ops, nops));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nt + 1, sizeof(int), &s->nbr_ptr));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nt + 1, sizeof(double), &s->eps));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nt + 1, sizeof(int), &jb->status));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)s->nt + 1, sizeof(double), &jb->cond));
  SUSP_CALL(ctx, susp_calloc(ctx, (size_t)nth, sizeof(wspace), ws));
  const double t0 = now();
  SUSP_CALL(ctx, gmls_search(ctx, jb->p, jb->src, s->nt, jb->tx, s->nbr_ptr, &s->nbr_idx, s->eps));
  s->timing.search = now() - t0;
  SUSP_CALL(ctx, check_neighbourhoods(ctx, jb));
  SUSP_CALL(ctx, alloc_outputs(ctx, jb));
  if (jb->staggered) SUSP_CALL(ctx, build_edge_grad(ctx, jb));
  SUSP_CALL(ctx, run_targets(ctx, jb, *ws, nth));
  return SUSP_OK;
}

int gmls_stencils_compute(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int nt,
                          const double *tx, const gmls_op *ops, int nops, gmls_stencils **out) {
  *out = NULL;
  SUSP_CALL(ctx, check_params(ctx, p, src));
  SUSP_CHECK(ctx, nt >= 0 && (tx || nt == 0), SUSP_ERR_INPUT, "GMLS: bad target list (%d)", nt);
  const double t0 = now();
  gmls_stencils *s = NULL;
  SUSP_CALL(ctx, susp_calloc(ctx, 1, sizeof(*s), &s));
  s->nt = nt;
  s->dim = p->dim;
  s->p = *p;
  s->p.domain = NULL; /* not kept: the caller owns it */
  job jb;
  memset(&jb, 0, sizeof(jb));
  jb.p = p;
  jb.src = src;
  jb.tx = tx;
  jb.s = s;
  int nth = p->nthreads;
#ifdef _OPENMP
  if (nth <= 0) nth = omp_get_max_threads();
#else
  nth = 1;
#endif
  wspace *ws = NULL;
  const int rc = compute(ctx, &jb, ops, nops, &ws, nth);
  for (int i = 0; ws && i < nth; i++)
    wspace_free(&ws[i]);
  susp_free(&ws);
  gmls_space_free(&jb.sp);
  susp_free(&jb.lambda);
  susp_free(&jb.status);
  susp_free(&jb.cond);
  if (rc) {
    gmls_stencils_destroy(&s);
    return rc;
  }
  s->timing.total = now() - t0;
  *out = s;
  return SUSP_OK;
}
