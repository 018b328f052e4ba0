/* The enriched GMLS Stokes scenes of the Trilinos solver tests (tests/trilinos/
 * test_trilinos_gmls_stokes_{schwarz,schur,partition,multilevel}.c, docs/gmls_solvers.md): one
 * sphere (a = 0.25) in the walled unit cube at h = 1/8 with gmls.enrich = stokes, either the CLI
 * scene (wall == 0: at the centre in the shear u_z = y of the walls, m = 3, force- and
 * torque-free) or the wall scene (wall == 1: its surface 0.05 a from the wall y = -1/2, m = 2,
 * pushed towards it by 6 pi a), or either geometry with another degree and h
 * (tri_solve_scene_mh), solved by UMFPACK or a given Trilinos solver; the body unknowns' relative
 * difference; and the solver parameters the tests start from. Include after susp_test.h and the
 * GMLS headers. */
#ifndef SUSP_TEST_GMLS_TRILINOS_SCENE_H
#define SUSP_TEST_GMLS_TRILINOS_SCENE_H

#include <math.h>
#include <mpi.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct tri_run_out {
  gmls_body_result r;
  gmls_solve_stats stats;
  long long unknowns;
} tri_run_out;

/* The sphere of the CLI scene (wall == 0: in shear) or of the wall scene (wall == 1) with degree
 * m and h = 1 / nside, solved by UMFPACK (tri == NULL) or by the given Trilinos solver. */
static inline void tri_solve_scene_mh(susp_ctx *ctx, int wall, int m, int nside,
                                      gmls_trilinos_solver *tri, tri_run_out *out) {
  gmls_box box;
  tst_box(&box, -0.5, 0.5, 1); /* the unit cube, walls on all faces */
  const double a = 0.25;
  susp_shape sph;
  assert_int_equal(susp_shape_sphere(ctx, a, &sph), 0);
  gmls_body b;
  memset(&b, 0, sizeof(b));
  b.shape = &sph;
  if (wall) b.centre[1] = -0.5 + a + 0.05 * a; /* surface 0.05 a from the wall y = -1/2 */
  gmls_cloud_opts co;
  gmls_cloud_opts_default(&co);
  co.h = 1.0 / nside;
  gmls_stokes_cloud cl;
  assert_int_equal(gmls_stokes_cloud_build(ctx, &box, &b, 1, &co, &cl), 0);
  gmls_stokes_opts o;
  gmls_stokes_opts_default(&o);
  o.degree = m;
  o.enrich = GMLS_ENRICH_STOKES;
  if (!wall) o.grad_u[7] = 1.0; /* u_z = y on the walls */
  gmls_stokes *st = NULL;
  assert_int_equal(gmls_stokes_create(ctx, &st), 0);
  if (tri) {
    gmls_stokes_set_solver(st, gmls_linsolve_trilinos, tri);
    o.solver = GMLS_SOLVER_ITERATIVE;
  }
  assert_int_equal(gmls_stokes_setup(st, &cl, &b, 1, &o), 0);
  gmls_body_input in;
  memset(&in, 0, sizeof(in));          /* CLI scene: force- and torque-free */
  if (wall) in.f[1] = -6.0 * M_PI * a; /* towards the wall */
  assert_int_equal(gmls_stokes_solve(st, &in), 0);
  assert_int_equal(gmls_stokes_body(st, 0, &out->r), 0);
  gmls_stokes_info info;
  gmls_stokes_get_info(st, &info);
  out->stats = info.stats;
  out->unknowns = info.unknowns;
  gmls_stokes_destroy(&st);
  gmls_stokes_cloud_free(&cl);
}

/* The CLI scene (wall == 0: m = 3) or the wall scene (wall == 1: m = 2), h = 1/8, solved by
 * UMFPACK (tri == NULL) or by the given Trilinos solver. */
static inline void tri_solve_scene(susp_ctx *ctx, int wall, gmls_trilinos_solver *tri,
                                   tri_run_out *out) {
  tri_solve_scene_mh(ctx, wall, wall ? 2 : 3, 8, tri, out);
}

/* max |V, Omega difference| / max |V, Omega| of the direct solve */
static inline double tri_body_rel_diff(const gmls_body_result *it, const gmls_body_result *d) {
  double dmax = 0.0, vmax = 0.0;
  for (int k = 0; k < 3; k++) {
    dmax = fmax(dmax, fmax(fabs(it->v[k] - d->v[k]), fabs(it->w[k] - d->w[k])));
    vmax = fmax(vmax, fmax(fabs(d->v[k]), fabs(d->w[k])));
  }
  return vmax > 0.0 ? dmax / vmax : dmax;
}

static inline void tri_solver_params(gmls_trilinos_solver *t, susp_tri_env *env,
                                     susp_tri_precond prec) {
  memset(t, 0, sizeof(*t));
  t->env = env;
  susp_tri_solver_params_default(&t->params); /* GMRES(100), ILUT fill 2, tol 1e-8, 1000 it */
  t->params.precond = prec;
  t->params.ilu_rthresh = GMLS_ENRICHED_ILU_RTHRESH; /* as the gmls backend for enriched systems */
  t->params.max_iterations = 400;
  t->params.keep_history = 0;
}

/* The group fixture of the Trilinos solver tests: a context on MPI_COMM_WORLD and its Trilinos
 * environment (Tpetra itself is finalised by MPI_Finalize, gmls/trilinos_bridge.h), and a main
 * that runs the group on every rank and fails if any rank failed. */
typedef struct tri_fixture {
  susp_ctx *ctx;
  susp_tri_env *env;
} tri_fixture;

static inline int tri_group_setup(void **state) {
  tri_fixture *fx = calloc(1, sizeof *fx);
  if (!fx) return -1;
  fx->ctx = susp_test_ctx();
  if (susp_tri_env_create(fx->ctx, &fx->env)) return -1;
  *state = fx;
  return 0;
}

static inline int tri_group_teardown(void **state) {
  tri_fixture *fx = *state;
  susp_tri_env_destroy(&fx->env);
  susp_ctx_destroy(&fx->ctx);
  free(fx);
  return 0;
}

static inline int tri_run_group(int *argc, char ***argv, const char *name,
                                const struct CMUnitTest *tests, size_t n) {
  MPI_Init(argc, argv);
  int failures = _cmocka_run_group_tests(name, tests, n, tri_group_setup, tri_group_teardown);
  int total = 0;
  MPI_Allreduce(&failures, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  MPI_Finalize();
  return total ? 1 : 0;
}

#endif
