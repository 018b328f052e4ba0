/* Multi-body GMLS Stokes runs for the validation, stability and MPI tests of
 * docs/gmls_stokes_validation.md: a cubic box [-L/2, L/2]^3 with no-slip walls on every face
 * carrying u = G x, any bodies (free or held, any shape and orientation), the direct (UMFPACK)
 * or the iterative (Trilinos bridge: GMRES + ILUT, the CLI defaults of gmls/options.c, with the
 * ILU relative threshold GMLS_ENRICHED_ILU_RTHRESH for enriched systems, as the backend) solver.
 * Unlike tst_sphere (gmls_stokes_testing.h) nothing is asserted here: the error code of each
 * stage comes back, so the stability tests can check the failure path too. */
#ifndef SUSP_GMLS_STOKES_BODIES_H
#define SUSP_GMLS_STOKES_BODIES_H

#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <string.h>

#include "gmls_stokes.h"
#include "gmls_stokes_trilinos.h"

#define TSB_MAXB 4

/* The cube [-L/2, L/2]^3 with no-slip walls on all six faces. */
static inline void tsb_walled_cube(double L, gmls_box *box) {
  memset(box, 0, sizeof(*box));
  for (int k = 0; k < 3; k++) {
    box->lo[k] = -0.5 * L;
    box->hi[k] = 0.5 * L;
  }
  for (int f = 0; f < 6; f++)
    box->wall[f] = 1;
}

typedef struct tsb_case {
  double L;         /* box side: [-L/2, L/2]^3, walls on all faces */
  double h;         /* lattice spacing */
  int m;            /* degree of the three reconstructions */
  double grad_u[9]; /* wall velocity u = G x, G row-major */
  int nb;           /* bodies (<= TSB_MAXB) */
  gmls_body body[TSB_MAXB];
  gmls_body_input in[TSB_MAXB];
  int iterative;                 /* 0: UMFPACK; 1: the Trilinos bridge (env must be given) */
  double tol;                    /* iterative: relative residual (0: 1e-8, the CLI default) */
  int max_iterations;            /* iterative: 0 for the CLI default 1000 */
  double refine_h, refine_width; /* cloud refinement near the bodies (0: none) */
  gmls_enrich_mode enrich;       /* gmls_stokes_opts.enrich (0: none, the default) */
  int enrich_nearest;            /* gmls_stokes_opts.enrich_nearest */
  unsigned long seed;            /* cloud jitter seed (0: the gmls_cloud_opts default) */
} tsb_case;

typedef struct tsb_result {
  int rc;        /* first failing stage's code (0: all ran) */
  char msg[512]; /* its message */
  gmls_body_result res[TSB_MAXB];
  gmls_stokes_info info;
  int npoints;
  long long nonfinite; /* entries of u, p and the body results that are not finite */
  double t_cloud;      /* cloud build, s */
} tsb_result;

static inline void tsb_case_init(tsb_case *c, double L, double h, int m) {
  memset(c, 0, sizeof(*c));
  c->L = L;
  c->h = h;
  c->m = m;
}

/* Add a body of the given shape (borrowed) at X; returns its index. */
static inline int tsb_add(tsb_case *c, const susp_shape *sh, double x, double y, double z,
                          int held) {
  const int b = c->nb++;
  memset(&c->body[b], 0, sizeof(c->body[b]));
  c->body[b].shape = sh;
  c->body[b].centre[0] = x;
  c->body[b].centre[1] = y;
  c->body[b].centre[2] = z;
  c->body[b].held = held;
  memset(&c->in[b], 0, sizeof(c->in[b]));
  return b;
}

/* Rotation about +x by angle t (row-major, body to world): the body's z axis goes to
 * (0, -sin t, cos t). */
static inline void tsb_rot_x(double t, double R[9]) {
  const double c = cos(t), s = sin(t);
  const double r[9] = {1, 0, 0, 0, c, -s, 0, s, c};
  memcpy(R, r, sizeof(r));
}

static inline int tsb_fail(susp_ctx *ctx, tsb_result *r, int rc) {
  r->rc = rc;
  snprintf(r->msg, sizeof r->msg, "%s", susp_error_message(ctx));
  susp_error_clear(ctx);
  return rc;
}

/* env: the Trilinos environment (created once per program), or NULL for the direct solver. */
static inline int tsb_run(susp_ctx *ctx, const tsb_case *c, void *env, tsb_result *r) {
  memset(r, 0, sizeof(*r));
  gmls_box box;
  tsb_walled_cube(c->L, &box);
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = c->h;
  if (c->seed) co.seed = c->seed;
  co.refine_h = c->refine_h;
  co.refine_width = c->refine_width;
  gmls_stokes_cloud cl;
  memset(&cl, 0, sizeof(cl));
  double t0 = MPI_Wtime();
  int rc = gmls_stokes_cloud_build(ctx, &box, c->body, c->nb, &co, &cl);
  r->t_cloud = MPI_Wtime() - t0;
  if (rc) return tsb_fail(ctx, r, rc);
  r->npoints = cl.pts.n;
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = c->m;
  o.enrich = c->enrich;
  o.enrich_nearest = c->enrich_nearest;
  memcpy(o.grad_u, c->grad_u, sizeof(o.grad_u));
  gmls_stokes *st = NULL;
  rc = gmls_stokes_create(ctx, &st);
#ifdef SUSP_HAVE_TRILINOS
  gmls_trilinos_solver tri;
  memset(&tri, 0, sizeof(tri));
  if (!rc && c->iterative) {
    tri.env = env;
    susp_tri_solver_params_default(&tri.params);
    /* the CLI defaults (gmls/options.c): GMRES(100) + ILUT fill 2, tol 1e-8, 1000 iterations */
    tri.params.precond = SUSP_TRI_PREC_ILUT;
    tri.params.restart = 100;
    tri.params.tol = c->tol > 0 ? c->tol : 1e-8;
    tri.params.max_iterations = c->max_iterations > 0 ? c->max_iterations : 1000;
    tri.params.keep_history = 0;
    /* enriched systems: the ILU diagonal perturbation the gmls backend applies to them */
    if (c->enrich != GMLS_ENRICH_NONE) tri.params.ilu_rthresh = GMLS_ENRICHED_ILU_RTHRESH;
    gmls_stokes_set_solver(st, gmls_linsolve_trilinos, &tri);
    o.solver = GMLS_SOLVER_ITERATIVE;
  }
#else
  (void)env;
  if (!rc && c->iterative)
    rc = susp_error_raise(ctx, SUSP_ERR_INPUT, __FILE__, __LINE__, __func__,
                          "built without Trilinos");
#endif
  if (!rc) rc = gmls_stokes_setup(st, &cl, c->body, c->nb, &o);
  if (!rc) rc = gmls_stokes_solve(st, c->in);
  if (!rc) {
    gmls_stokes_get_info(st, &r->info);
    const double *u, *p;
    gmls_stokes_field(st, &u, &p);
    for (int i = 0; i < cl.pts.n; i++) {
      for (int k = 0; k < 3; k++)
        r->nonfinite += !isfinite(u[3 * i + k]);
      r->nonfinite += !isfinite(p[i]);
    }
    for (int b = 0; b < c->nb && !rc; b++) {
      rc = gmls_stokes_body(st, b, &r->res[b]);
      for (int k = 0; k < 3; k++)
        r->nonfinite += !isfinite(r->res[b].v[k]) + !isfinite(r->res[b].w[k]) +
                        !isfinite(r->res[b].f[k]) + !isfinite(r->res[b].t[k]);
    }
  } else {
    gmls_stokes_get_info(st, &r->info);
  }
  if (rc) tsb_fail(ctx, r, rc);
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
  return rc;
}

static inline void tsb_print(const char *what, const tsb_case *c, const tsb_result *r) {
  const gmls_stokes_info *in = &r->info;
  printf("%s: L = %g, h = %g (N = %.3g), m = %d, %s: points %d (fluid %d, wall %d, surface %d), "
         "unknowns %lld, nonzeros %lld, max cond %.2e\n  time cloud %.2f, stencils %.2f, assembly "
         "%.2f, solver set-up %.2f, solve %.2f s; iterations %d, residual %.1e, reason %d\n",
         what, c->L, c->h, 1.0 / c->h, c->m, c->iterative ? "GMRES+ILUT" : "UMFPACK", r->npoints,
         in->nfluid, in->nwall, in->nsurface, in->unknowns, in->nonzeros, in->max_cond, r->t_cloud,
         in->time.stencils, in->time.assemble, in->time.solver_setup, in->time.solve,
         in->stats.iterations, in->stats.residual, (int)in->stats.reason);
  for (int b = 0; b < c->nb; b++) {
    const gmls_body_result *s = &r->res[b];
    printf("  body %d: V = (%.6g, %.6g, %.6g), Omega = (%.6g, %.6g, %.6g)\n          F = (%.6g, "
           "%.6g, %.6g), T = (%.6g, %.6g, %.6g)\n",
           b, s->v[0], s->v[1], s->v[2], s->w[0], s->w[1], s->w[2], s->f[0], s->f[1], s->f[2],
           s->t[0], s->t[1], s->t[2]);
  }
  if (r->rc) printf("  failed (%d): %s\n", r->rc, r->msg);
}

/* Least-squares line y = c0 + c1 x through n points; returns c0 (the extrapolation to x = 0). */
static inline double tsb_extrapolate(int n, const double *x, const double *y, double *slope) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (int i = 0; i < n; i++) {
    sx += x[i];
    sy += y[i];
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  const double c1 = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  if (slope) *slope = c1;
  return (sy - c1 * sx) / n;
}

#endif
