/* GMLS internals: basis term tables, target functionals, operator row plans, workspaces.
 * Never included from outside gmls/. */
#ifndef SUSP_GMLS_IMPL_H
#define SUSP_GMLS_IMPL_H

#include "gmls.h"

enum { GMLS_MAX_DEGREE = 6, GMLS_MAX_FUNC = 24, GMLS_MAX_ITEMS = 4, GMLS_MAX_OUT = 9 };

/* One term coef * x^e0 y^e1 z^e2 in component comp of a basis function. */
typedef struct gmls_term {
  int comp;
  int e[3];
  double coef;
} gmls_term;

/* A polynomial space as a list of basis functions, each a short list of terms. */
typedef struct gmls_space {
  int dim;    /* 2 or 3 */
  int ncomp;  /* components sampled per neighbour (1 for scalar sampling, dim for div-free) */
  int nb;     /* number of basis functions */
  int maxpow; /* largest exponent in any term */
  int *tptr;  /* [nb+1] terms of basis b: terms[tptr[b] .. tptr[b+1]) */
  gmls_term *terms;
  int nterm;
} gmls_space;

/* Build the space of a basis (gmls_basis) of degree m; free with gmls_space_free. */
int gmls_space_build(susp_ctx *ctx, int dim, gmls_basis basis, int degree, gmls_space *sp);
void gmls_space_free(gmls_space *sp);

/* An atom of a target functional: coef * d^e (component comp) evaluated at the target. */
typedef struct gmls_atom {
  int comp;
  int e[3];
  double coef;
} gmls_atom;

/* Target functionals (at the target, the origin of the scaled coordinates). */
typedef struct gmls_funcs {
  int nf;
  int order[GMLS_MAX_FUNC]; /* derivative order: the weights scale with eps^-order */
  int natom[GMLS_MAX_FUNC];
  gmls_atom atom[GMLS_MAX_FUNC][3];
} gmls_funcs;

/* lambda: [nf][nb] row-major, lambda[f][b] = functional f applied to basis function b. */
void gmls_funcs_matrix(const gmls_space *sp, const gmls_funcs *fn, double *lambda);

/* One output row of an operator: sum over items of sign * (weights of functional func)
 * on data component comp (comp = -1 for coupled bases: all components). */
typedef struct gmls_rowplan {
  int nitem;
  int comp[GMLS_MAX_ITEMS];
  int func[GMLS_MAX_ITEMS];
  double sign[GMLS_MAX_ITEMS];
} gmls_rowplan;

typedef enum gmls_plan_kind {
  GMLS_PLAN_SEPARABLE = 0, /* scalar sampling, data component picked per item */
  GMLS_PLAN_COUPLED = 1,   /* vector sampling (div-free): every data component per neighbour */
  GMLS_PLAN_EDGE = 2,      /* staggered: weights on edge fluxes */
  GMLS_PLAN_STAGLAP = 3    /* staggered: node-to-node div_h grad_h */
} gmls_plan_kind;

typedef struct gmls_opplan {
  gmls_op op;
  gmls_plan_kind kind;
  int nout;
  gmls_rowplan row[GMLS_MAX_OUT];
} gmls_opplan;

/* The functionals a basis needs (second: also the second derivatives d_k d_l of the vector
 * basis, for curl curl) and the plan of operator op; SUSP_ERR_INPUT if the basis does not
 * provide op. */
void gmls_funcs_for_basis(int dim, gmls_basis basis, int second, gmls_funcs *fn);
/* Index of the functional d_k d_l (any order of k, l) in the vector basis with second. */
int gmls_func_dd(int dim, int k, int l);
/* 1 for the staggered bases (edge samples, the self edge first). */
static inline int gmls_is_staggered(gmls_basis b) {
  return b == GMLS_BASIS_STAGGERED || b == GMLS_BASIS_STAGGERED_VECTOR;
}
int gmls_opplan_make(susp_ctx *ctx, int dim, gmls_basis basis, gmls_op op, gmls_opplan *pl);
/* Number of CSR entries a row of plan pl has per neighbour, and the data components. */
int gmls_opplan_per_nbr(const gmls_opplan *pl, int o, int dim);

/* Kernel weight W(r) for r = |x_j - x_i| / eps in [0, 1). */
static inline double gmls_kernel_w(gmls_kernel k, int p, double r) {
  if (r >= 1.0) return 0.0;
  const double s = 1.0 - r;
  if (k == GMLS_KERNEL_WENDLAND) return s * s * s * s * (1.0 + 4.0 * r);
  double w = 1.0;
  for (int i = 0; i < p; i++)
    w *= s;
  return w;
}

/* x^n for a small exponent n >= 0. */
static inline double gmls_ipow(double x, int n) {
  double r = 1.0;
  for (int i = 0; i < n; i++)
    r *= x;
  return r;
}

/* Displacement d = x_j - y, the minimum image in the periodic directions of dom (may be NULL);
 * d[2] = 0 in 2D. The same expression as common/neighbor.c, so distances agree bit for bit. */
static inline void gmls_disp(const susp_domain *dom, int dim, const double *xj, const double *y,
                             double d[3]) {
  d[2] = 0.0;
  for (int k = 0; k < dim; k++)
    d[k] = xj[k] - y[k];
  if (dom) susp_domain_min_image(dom, d);
}

/* Enrichment (enrich.c): at most GMLS_ENRICH_MAXC centres per target; derivative orders up to
 * GMLS_ENRICH_MAXDER - 3 on top of the functions' own. */
enum { GMLS_ENRICH_MAXC = 4, GMLS_ENRICH_MAXDER = 8 };
/* Functions per centre for a basis (0: the basis has no enrichment); strain: gmls_enrich.strain. */
int gmls_enrich_per_centre(gmls_basis basis, int strain);
/* d^e (physical coordinates, |e| <= 4) of component comp of enrichment function f (0 ..
 * per_centre - 1) at x = y - X_c, with length scale a. */
double gmls_enrich_eval(gmls_basis basis, int f, int comp, const int e[3], const double x[3],
                        double a);
/* gmls_enrich_eval for centre c of en: the point functions of length scale radius[c] where
 * focal[c] = 0 (the same call, bit for bit), the line functions of a prolate spheroid else. */
double gmls_enrich_eval_centre(const gmls_enrich *en, int c, gmls_basis basis, int f, int comp,
                               const int e[3], const double x[3]);
/* The distance that gmls_enrich_select compares with the band, of x (relative to the centre) to
 * the body of a centre of length scale a (the sphere's radius, the spheroid's semi-major axis),
 * focal half-length cf (0: a sphere, ax unread) and unit axis ax. */
double gmls_enrich_pose_distance(double a, double cf, const double ax[3], const double x[3]);
/* The centres (indices into en, at most GMLS_ENRICH_MAXC) that enrich a target at y; returns
 * their number (0 for en == NULL). */
int gmls_enrich_select(const gmls_enrich *en, const susp_domain *dom, const double *y,
                       int *centres);

/* Neighbour search (search.c, a cell grid over the sources): for each target t of tx [nt][dim] the
 * sources of its support, nearest first (ties by index): ptr [nt+1] (caller's), *idx
 * [ptr[nt]] (allocated here), eps [nt] support radii (caller's). */
int gmls_search(susp_ctx *ctx, const gmls_params *p, const gmls_cloud *src, int nt,
                const double *tx, int *ptr, int **idx, double *eps);

struct gmls_stencils {
  int nt, dim;
  gmls_params p;
  int *nbr_ptr; /* [nt+1] */
  int *nbr_idx; /* [nbr_ptr[nt]] */
  double *eps;  /* [nt] */
  gmls_csr *op[GMLS_OP_COUNT];
  gmls_csr *edge_grad;
  int nf;       /* number of target functionals */
  long *fw_off; /* [nt+1] offsets into fw (GMLS_STORE_FUNCTIONALS) */
  double *fw;   /* [fw_off[nt]] functional weights */
  gmls_timing timing;
  double max_cond;
};

/* Allocate a large array (transparent huge pages where available, NOT zeroed above 8 MiB);
 * free with susp_free. */
int gmls_alloc_big(susp_ctx *ctx, size_t n, size_t size, void *ptr);
int gmls_csr_alloc(susp_ctx *ctx, int nrows, int ncols, int nnz, gmls_csr **a);
void gmls_csr_free(gmls_csr **a);

#endif
