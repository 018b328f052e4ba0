/* Conformance of one registry row: test_conformance NAME VARIANT (ctest adds one test per row
 * of the list in common/backend_registry.c, on 1 and 2 ranks; a row that is not built exits 77,
 * which ctest reports as skipped). Everything goes through the front end of common/backend.h,
 * with scenes made from options as `susp` makes them, so a row of the list is all a backend
 * needs to be checked. For each row:
 *   - single-sphere drag and rotation against the row's documented values (susp_backend_doc,
 *     each citing its source), to the documented accuracy tol_single;
 *   - zero velocity for zero load in a quiescent fluid (|V|, |Omega| <= 1e-14 / (6 pi mu a):
 *     round-off of a zero right-hand side);
 *   - linearity in the loads: M(alpha X1 + beta X2) = alpha M X1 + beta M X2 to 1e-10 of the
 *     largest velocity (the solvers are linear; no stresslet CG here, whose tolerance would
 *     enter; 1e-10 covers FFT/Chebyshev round-off with five orders of margin);
 *   - the 3-sphere grand mobility matrix (forces and, where supported, torques) assembled
 *     column by column: symmetric to the row's tol_symmetry and positive definite (smallest
 *     eigenvalue of its symmetric part > 0, from LAPACKE_dsyev);
 *   - warm start through a checkpoint (common/checkpoint): the state written, read back and
 *     set into a fresh backend is bit-identical, and the fresh backend's next solve equals the
 *     original's next solve to 1e-14 (the same arithmetic from the same starting point);
 *   - ranks: the solve on MPI_COMM_WORLD equals the solve on MPI_COMM_SELF of each rank to
 *     1e-12 of the largest velocity (run under 1 and 2 ranks; 2 ranks split the grids, so
 *     only the order of sums differs);
 *   - an effect the backend does not support is an input error (exit code 2) naming the
 *     backend and the effect. */
#include <lapacke.h>
#include <math.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "backend.h"
#include "checkpoint.h"
#include "susp_test.h"

enum { NS = 3 }; /* spheres of the small-N checks */

typedef struct conf {
  const susp_backend_entry *row;
  susp_domain_kind kind;
} conf;

/* A case as `susp` would make it: every built module's options, the keys set here, the scene
 * resolved, the sphere positions replaced by pos [n][3] (radius 1), the registry's choice
 * checked to be this row. */
typedef struct conf_case {
  susp_options *opts;
  susp_scene *scene;
  const susp_backend_ops *ops;
} conf_case;

static void set_key(susp_options *o, const char *key, const char *value) {
  if (susp_options_set(o, key, value, NULL, 0))
    fail_msg("setting %s = %s: %s", key, value, susp_error_message(susp_options_ctx(o)));
}

/* Copy [b, e) without its surrounding blanks into out (cap bytes). */
static void trimmed(const char *b, const char *e, char *out, size_t cap) {
  while (b < e && *b == ' ')
    b++;
  while (e > b && e[-1] == ' ')
    e--;
  snprintf(out, cap, "%.*s", (int)(e - b), b);
}

/* The row's extra keys, "key = value; key = value" (susp_backend_doc.settings). */
static void set_keys(susp_options *o, const char *list) {
  for (const char *item = list; item && *item;) {
    const char *end = strchr(item, ';'), *eq = strchr(item, '=');
    if (!end) end = item + strlen(item);
    if (!eq || eq > end) fail_msg("documented setting '%.*s' has no '='", (int)(end - item), item);
    char key[128], value[256];
    trimmed(item, eq, key, sizeof key);
    trimmed(eq + 1, end, value, sizeof value);
    set_key(o, key, value);
    item = *end ? end + 1 : end;
  }
}

static void case_make(susp_ctx *ctx, const conf *c, const char *effects, int n, const double *pos,
                      int small, conf_case *cc) {
  const susp_backend_doc *doc = c->row->doc;
  const susp_opt_table *tables[32];
  const int nt = susp_backend_all_option_tables(tables, 32);
  memset(cc, 0, sizeof *cc);
  assert_int_equal(susp_options_create(ctx, tables, nt, &cc->opts), 0);
  char buf[128];
  set_key(cc->opts, "scene.backend", c->row->name);
  set_key(cc->opts, "scene.effects", effects);
  set_key(cc->opts, "domain.kind", c->kind == SUSP_DOMAIN_CHANNEL ? "channel" : "periodic");
  const double *L = small ? doc->length_small : doc->length;
  snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", L[0], L[1], L[2]);
  set_key(cc->opts, "domain.length", buf);
  set_key(cc->opts, "particles.source", "lattice");
  snprintf(buf, sizeof buf, "%d", n);
  set_key(cc->opts, "particles.count", buf);
  set_key(cc->opts, "particles.rho_ratio", "1");
  set_key(cc->opts, "time.steps", "0");
  if (susp_options_module(cc->opts, "fcm.fft_planner"))
    set_key(cc->opts, "fcm.fft_planner", "estimate");
  set_keys(cc->opts, small ? doc->settings_small : doc->settings);
  if (susp_scene_create(ctx, cc->opts, &cc->scene)) fail_msg("scene: %s", susp_error_message(ctx));
  memcpy(cc->scene->particles->pos, pos, sizeof(double) * 3 * (size_t)n);
  for (int i = 0; i < n; i++)
    cc->scene->particles->radius[i] = cc->scene->particles->rho[i] = 1.0;
  assert_int_equal(susp_scene_check_particles(ctx, cc->scene), 0);
  const susp_backend_entry *chosen = NULL;
  if (susp_backend_select(ctx, cc->opts, cc->scene, &chosen))
    fail_msg("select: %s", susp_error_message(ctx));
  assert_ptr_equal(chosen, c->row); /* the registry picks this row for this domain */
  cc->ops = chosen->ops();
}

static void case_destroy(conf_case *cc) {
  susp_scene_destroy(&cc->scene);
  susp_options_destroy(&cc->opts);
}

static susp_backend *setup(susp_ctx *ctx, const conf_case *cc) {
  susp_backend *b = NULL;
  if (susp_backend_setup(ctx, cc->ops, cc->scene, cc->opts, &b))
    fail_msg("setup: %s", susp_error_message(ctx));
  return b;
}

/* V, W [n][3] for forces F and torques T (NULL: none) through the front end. */
static void solve(susp_backend *b, const susp_scene *s, const double *F, const double *T, double *V,
                  double *W) {
  const int n = s->particles->n;
  double quat[4 * NS], zero[3 * NS] = {0};
  for (int i = 0; i < n; i++) {
    quat[4 * i] = 1.0;
    quat[4 * i + 1] = quat[4 * i + 2] = quat[4 * i + 3] = 0.0;
  }
  const susp_state st = {n, 0.0, s->particles->pos, quat, s->particles->radius};
  const susp_loads ld = {F ? F : zero, T};
  susp_motion m = {V, W, NULL, {0}, NULL};
  if (susp_backend_mobility(b, &st, &ld, &m)) fail_msg("mobility: %s", susp_error_message(b->ctx));
}

/* Three non-overlapping spheres spread over the row's domain (away from the walls). */
static void three_spheres(const conf *c, double pos[3 * NS]) {
  const double *L = c->row->doc->length_small;
  const double f[NS][3] = {{0.21, 0.3, 0.33}, {0.52, 0.55, 0.41}, {0.37, 0.74, 0.62}};
  for (int i = 0; i < NS; i++)
    for (int k = 0; k < 3; k++)
      pos[3 * i + k] = f[i][k] * L[k];
}

static int supports(const susp_backend_ops *ops, unsigned effect) {
  return (ops->supported_effects & effect) != 0;
}

static double max_abs(const double *a, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++)
    m = fmax(m, fabs(a[i]));
  return m;
}

/* ---- the checks -------------------------------------------------------------------------- */

static void test_single_sphere(void **state) {
  const conf *c = *state;
  const susp_backend_doc *doc = c->row->doc;
  if (!doc)
    fail_msg("row %s.%s documents no single-sphere values (susp_backend_doc)", c->row->name,
             c->row->variant);
  susp_ctx *ctx = susp_test_ctx();
  conf_case cc;
  case_make(ctx, c, "external_force,rotation", 1, doc->centre, 0, &cc);
  const int rot = supports(cc.ops, SUSP_EFFECT_ROTATION);
  if (!rot) { /* a backend without rotation: translation only */
    case_destroy(&cc);
    case_make(ctx, c, "external_force", 1, doc->centre, 0, &cc);
  }
  susp_backend *b = setup(ctx, &cc);
  double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, V[3], W[3];
  F[doc->force_axis] = 1.0;
  solve(b, cc.scene, F, rot ? T : NULL, V, W);
  const double drag = 6.0 * M_PI * V[doc->force_axis];
  const double tol_drag = doc->tol_drag != 0.0 ? doc->tol_drag : doc->tol_single;
  print_message("%s.%s: 6 pi mu a V/F = %.8f, documented %.8f (rel diff %.2e, tol %.0e)\n",
                c->row->name, c->row->variant, drag, doc->drag, fabs(drag / doc->drag - 1.0),
                tol_drag);
  if (tol_drag < 0.0) /* a documented open defect: shown, not passed off as conformant */
    print_message("%s.%s: drag NOT checked (known defect: %s)\n", c->row->name, c->row->variant,
                  doc->source);
  else
    assert_rel_close(drag, doc->drag, tol_drag);
  for (int k = 0; k < 3; k++) /* no sideways drift, to the same accuracy */
    if (k != doc->force_axis) assert_true(fabs(V[k]) <= doc->tol_single * fabs(V[doc->force_axis]));
  if (rot) {
    T[doc->torque_axis] = 1.0;
    solve(b, cc.scene, NULL, T, V, W);
    const double rotation = 8.0 * M_PI * W[doc->torque_axis];
    print_message("%s.%s: 8 pi mu a^3 Omega/T = %.8f, documented %.8f (rel diff %.2e, tol %.0e)\n",
                  c->row->name, c->row->variant, rotation, doc->rotation,
                  fabs(rotation / doc->rotation - 1.0), doc->tol_single);
    assert_rel_close(rotation, doc->rotation, doc->tol_single);
    assert_true(W[doc->torque_axis] * T[doc->torque_axis] > 0.0); /* the sign trap */
  } else {
    print_message("%s.%s: no rotation effect: rotation not checked\n", c->row->name,
                  c->row->variant);
  }
  susp_backend_destroy(&b);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

static void test_zero_load(void **state) {
  const conf *c = *state;
  susp_ctx *ctx = susp_test_ctx();
  double pos[3 * NS], F[3 * NS] = {0}, T[3 * NS] = {0}, V[3 * NS], W[3 * NS];
  three_spheres(c, pos);
  conf_case cc;
  const int rot = supports(c->row->ops(), SUSP_EFFECT_ROTATION);
  case_make(ctx, c, rot ? "external_force,rotation" : "external_force", NS, pos, 1, &cc);
  susp_backend *b = setup(ctx, &cc);
  solve(b, cc.scene, F, rot ? T : NULL, V, W);
  const double bound = 1e-14 / (6.0 * M_PI);
  print_message("%s.%s: zero load: max |V| = %.2e, max |Omega| = %.2e\n", c->row->name,
                c->row->variant, max_abs(V, 3 * NS), max_abs(W, 3 * NS));
  assert_true(max_abs(V, 3 * NS) <= bound);
  assert_true(max_abs(W, 3 * NS) <= bound);
  susp_backend_destroy(&b);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

static void test_linearity(void **state) {
  const conf *c = *state;
  susp_ctx *ctx = susp_test_ctx();
  double pos[3 * NS];
  three_spheres(c, pos);
  const int rot = supports(c->row->ops(), SUSP_EFFECT_ROTATION);
  conf_case cc;
  case_make(ctx, c, rot ? "external_force,rotation" : "external_force", NS, pos, 1, &cc);
  susp_backend *b = setup(ctx, &cc);
  double F1[3 * NS], F2[3 * NS], F3[3 * NS], T1[3 * NS], T2[3 * NS], T3[3 * NS];
  const double alpha = 0.7, beta = -1.9;
  for (int m = 0; m < 3 * NS; m++) {
    F1[m] = sin(1.0 + m), F2[m] = cos(2.0 * m + 0.5), T1[m] = cos(0.3 * m), T2[m] = sin(m - 4.0);
    F3[m] = alpha * F1[m] + beta * F2[m], T3[m] = alpha * T1[m] + beta * T2[m];
  }
  double V1[3 * NS], V2[3 * NS], V3[3 * NS], W1[3 * NS], W2[3 * NS], W3[3 * NS];
  solve(b, cc.scene, F1, rot ? T1 : NULL, V1, W1);
  solve(b, cc.scene, F2, rot ? T2 : NULL, V2, W2);
  solve(b, cc.scene, F3, rot ? T3 : NULL, V3, W3);
  double err = 0.0, scale = fmax(max_abs(V3, 3 * NS), max_abs(W3, 3 * NS));
  for (int m = 0; m < 3 * NS; m++) {
    err = fmax(err, fabs(V3[m] - (alpha * V1[m] + beta * V2[m])));
    err = fmax(err, fabs(W3[m] - (alpha * W1[m] + beta * W2[m])));
  }
  print_message("%s.%s: linearity: max error %.2e of max velocity %.3e\n", c->row->name,
                c->row->variant, err / scale, scale);
  assert_true(err <= 1e-10 * scale);
  susp_backend_destroy(&b);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

static void test_mobility_matrix(void **state) {
  const conf *c = *state;
  susp_ctx *ctx = susp_test_ctx();
  double pos[3 * NS];
  three_spheres(c, pos);
  const int rot = supports(c->row->ops(), SUSP_EFFECT_ROTATION);
  conf_case cc;
  case_make(ctx, c, rot ? "external_force,rotation" : "external_force", NS, pos, 1, &cc);
  susp_backend *b = setup(ctx, &cc);
  const int dim = (rot ? 6 : 3) * NS; /* unknowns: V then Omega; loads: F then T */
  double *M = NULL, *S = NULL, eig[6 * NS];
  assert_int_equal(susp_calloc(ctx, (size_t)(dim * dim), sizeof(double), &M), 0);
  assert_int_equal(susp_calloc(ctx, (size_t)(dim * dim), sizeof(double), &S), 0);
  for (int col = 0; col < dim; col++) {
    double F[3 * NS] = {0}, T[3 * NS] = {0}, V[3 * NS], W[3 * NS];
    if (col < 3 * NS)
      F[col] = 1.0;
    else
      T[col - 3 * NS] = 1.0;
    solve(b, cc.scene, F, rot ? T : NULL, V, W);
    for (int r = 0; r < dim; r++) /* M [dim][dim] row-major: M[r][col] */
      M[r * dim + col] = r < 3 * NS ? V[r] : W[r - 3 * NS];
  }
  double asym = 0.0, asym_tt = 0.0; /* all blocks; the force -> velocity block alone */
  for (int r = 0; r < dim; r++)
    for (int q = 0; q < dim; q++) {
      asym = fmax(asym, fabs(M[r * dim + q] - M[q * dim + r]));
      if (r < 3 * NS && q < 3 * NS) asym_tt = fmax(asym_tt, fabs(M[r * dim + q] - M[q * dim + r]));
      S[r * dim + q] = 0.5 * (M[r * dim + q] + M[q * dim + r]);
    }
  const double mmax = max_abs(M, dim * dim);
  assert_int_equal(LAPACKE_dsyev(LAPACK_ROW_MAJOR, 'N', 'U', dim, S, dim, eig), 0);
  print_message("%s.%s: %dx%d mobility: max |M - M^T| / max |M| = %.2e (tol %.0e; force block "
                "%.2e), eigenvalues %.4e .. %.4e\n",
                c->row->name, c->row->variant, dim, dim, asym / mmax, c->row->doc->tol_symmetry,
                asym_tt / mmax, eig[0], eig[dim - 1]);
  assert_true(asym <= c->row->doc->tol_symmetry * mmax);
  assert_true(eig[0] > 0.0);
  susp_free(&M);
  susp_free(&S);
  susp_backend_destroy(&b);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

/* The checkpoint file: one path for all ranks (rank 0 makes the directory). */
static void shared_tmpdir(char *path, size_t cap) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) susp_test_tmpdir_make(path, cap, "conformance");
  MPI_Bcast(path, (int)cap, MPI_CHAR, 0, MPI_COMM_WORLD);
}

static void test_warm_start_checkpoint(void **state) {
  const conf *c = *state;
  susp_ctx *ctx = susp_test_ctx();
  double pos[3 * NS];
  three_spheres(c, pos);
  const susp_backend_ops *ops = c->row->ops();
  char effects[96] = "external_force";
  if (supports(ops, SUSP_EFFECT_ROTATION)) strcat(effects, ",rotation");
  if (supports(ops, SUSP_EFFECT_STRESSLET)) strcat(effects, ",stresslet"); /* CG: a warm start */
  const int rot = supports(ops, SUSP_EFFECT_ROTATION);
  conf_case cc;
  case_make(ctx, c, effects, NS, pos, 1, &cc);
  susp_backend *a = setup(ctx, &cc), *fresh = setup(ctx, &cc);
  double F[3 * NS], T[3 * NS], Va[3 * NS], Wa[3 * NS], Vb[3 * NS], Wb[3 * NS];
  for (int m = 0; m < 3 * NS; m++)
    F[m] = sin(0.5 + m), T[m] = cos(1.5 * m);
  solve(a, cc.scene, F, rot ? T : NULL, Va, Wa);
  int n = 0;
  const double *w = NULL;
  assert_int_equal(susp_backend_warm_start_get(a, &n, &w), 0);
  char dir[128], path[192];
  shared_tmpdir(dir, sizeof dir);
  snprintf(path, sizeof path, "%s/checkpoint.h5", dir);
  susp_checkpoint *ck = NULL, *back = NULL;
  assert_int_equal(susp_checkpoint_create(ctx, &ck), 0);
  const size_t dims[1] = {(size_t)n};
  assert_int_equal(susp_checkpoint_set_long(ck, "run/n", NS), 0);
  if (n > 0) assert_int_equal(susp_checkpoint_set_double(ck, "backend/warm_start", 1, dims, w), 0);
  assert_int_equal(susp_checkpoint_write(ck, path), 0);
  assert_int_equal(susp_checkpoint_read(ctx, path, &back), 0);
  assert_int_equal(susp_checkpoint_has(back, "backend/warm_start"), n > 0);
  if (n > 0) {
    int rank = 0;
    size_t got[SUSP_H5_MAX_RANK];
    const double *wr = NULL;
    assert_int_equal(susp_checkpoint_get_double(back, "backend/warm_start", &rank, got, &wr), 0);
    assert_int_equal(rank, 1);
    assert_int_equal((int)got[0], n);
    assert_memory_equal(wr, w, sizeof(double) * (size_t)n);
    assert_int_equal(susp_backend_warm_start_set(fresh, n, wr), 0);
    int n2 = 0;
    const double *w2 = NULL;
    assert_int_equal(susp_backend_warm_start_get(fresh, &n2, &w2), 0);
    assert_int_equal(n2, n);
    assert_memory_equal(w2, w, sizeof(double) * (size_t)n);
  }
  /* Both now start from the same warm state: the next solves agree. */
  solve(a, cc.scene, F, rot ? T : NULL, Va, Wa);
  solve(fresh, cc.scene, F, rot ? T : NULL, Vb, Wb);
  double diff = 0.0;
  for (int m = 0; m < 3 * NS; m++)
    diff = fmax(diff, fmax(fabs(Va[m] - Vb[m]), fabs(Wa[m] - Wb[m])));
  const double scale = fmax(max_abs(Va, 3 * NS), max_abs(Wa, 3 * NS));
  print_message("%s.%s: warm start of %d values through %s; next solves differ by %.2e\n",
                c->row->name, c->row->variant, n, path, diff / scale);
  assert_true(diff <= 1e-14 * scale);
  susp_checkpoint_destroy(&ck);
  susp_checkpoint_destroy(&back);
  MPI_Barrier(MPI_COMM_WORLD);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) susp_test_tmpdir_remove(dir);
  susp_backend_destroy(&a);
  susp_backend_destroy(&fresh);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

static void test_ranks(void **state) {
  const conf *c = *state;
  susp_ctx *world = susp_test_ctx(), *self = NULL;
  assert_int_equal(susp_ctx_create(MPI_COMM_SELF, &self), 0);
  susp_ctx_set_log_level(self, SUSP_LOG_WARN);
  double pos[3 * NS];
  three_spheres(c, pos);
  const int rot = supports(c->row->ops(), SUSP_EFFECT_ROTATION);
  const char *effects = rot ? "external_force,rotation" : "external_force";
  conf_case cw, cs;
  case_make(world, c, effects, NS, pos, 1, &cw);
  case_make(self, c, effects, NS, pos, 1, &cs);
  susp_backend *bw = setup(world, &cw), *bs = setup(self, &cs);
  double F[3 * NS], T[3 * NS], Vw[3 * NS], Ww[3 * NS], Vs[3 * NS], Ws[3 * NS];
  for (int m = 0; m < 3 * NS; m++)
    F[m] = cos(0.2 + 3.0 * m), T[m] = sin(0.9 * m);
  solve(bw, cw.scene, F, rot ? T : NULL, Vw, Ww);
  solve(bs, cs.scene, F, rot ? T : NULL, Vs, Ws);
  double diff = 0.0;
  for (int m = 0; m < 3 * NS; m++)
    diff = fmax(diff, fmax(fabs(Vw[m] - Vs[m]), fabs(Ww[m] - Ws[m])));
  const double scale = fmax(max_abs(Vw, 3 * NS), max_abs(Ww, 3 * NS));
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  print_message("%s.%s: %d rank(s) against 1: max difference %.2e of max velocity\n", c->row->name,
                c->row->variant, size, diff / scale);
  assert_true(diff <= 1e-12 * scale);
  susp_backend_destroy(&bw);
  susp_backend_destroy(&bs);
  case_destroy(&cw);
  case_destroy(&cs);
  susp_ctx_destroy(&self);
  susp_ctx_destroy(&world);
}

static void test_unsupported_effect(void **state) {
  const conf *c = *state;
  const susp_backend_ops *ops = c->row->ops();
  int pick = -1;
  for (int i = 0; i < SUSP_NEFFECTS && pick < 0; i++) {
    const unsigned bit = 1u << i;
    const int needs_walls = bit == SUSP_EFFECT_WALL_CONTACT && c->kind != SUSP_DOMAIN_CHANNEL;
    if (!(ops->supported_effects & bit) && !needs_walls) pick = i;
  }
  if (pick < 0) {
    print_message("%s.%s supports every effect its domain allows: nothing to refuse\n",
                  c->row->name, c->row->variant);
    skip();
  }
  susp_ctx *ctx = susp_test_ctx();
  susp_ctx_set_log_level(ctx, SUSP_LOG_QUIET);
  double pos[3 * NS];
  three_spheres(c, pos);
  char effects[64];
  snprintf(effects, sizeof effects, "external_force,%s", susp_effect_name(pick));
  conf_case cc;
  case_make(ctx, c, effects, NS, pos, 1, &cc);
  susp_backend *b = NULL;
  const int rc = susp_backend_setup(ctx, cc.ops, cc.scene, cc.opts, &b);
  const char *msg = susp_error_message(ctx);
  print_message("%s.%s with effect %s: %s\n", c->row->name, c->row->variant, susp_effect_name(pick),
                msg);
  assert_int_equal(rc, SUSP_ERR_INPUT);
  assert_int_equal(susp_error_exit_code(rc), 2);
  assert_null(b);
  assert_non_null(strstr(msg, susp_effect_name(pick)));
  assert_non_null(strstr(msg, ops->name));
  assert_non_null(strstr(msg, "scene.effects"));
  susp_error_clear(ctx);
  case_destroy(&cc);
  susp_ctx_destroy(&ctx);
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: %s NAME VARIANT (a row of the backend registry)\n", argv[0]);
    return 2;
  }
  const susp_backend_entry *rows = NULL;
  const int nrows = susp_backend_registry(&rows);
  conf c = {NULL, SUSP_DOMAIN_PERIODIC};
  for (int r = 0; r < nrows; r++)
    if (strcmp(rows[r].name, argv[1]) == 0 && strcmp(rows[r].variant, argv[2]) == 0)
      c.row = &rows[r];
  if (!c.row) {
    fprintf(stderr, "no registry row %s.%s\n", argv[1], argv[2]);
    return 1;
  }
  if (!c.row->ops) {
    printf("%s.%s is not built (%s): skipped\n", argv[1], argv[2], c.row->enable_hint);
    return 77;
  }
  if (!c.row->doc) { /* every check needs the documented domains and accuracy */
    printf("%s.%s documents no single-sphere values or accuracy yet (susp_backend_doc in "
           "common/backend_registry.c): NOT conformance-tested, skipped\n",
           argv[1], argv[2]);
    return 77;
  }
  c.kind = c.row->domains & SUSP_DOMAIN_BIT(SUSP_DOMAIN_PERIODIC) ? SUSP_DOMAIN_PERIODIC
                                                                  : SUSP_DOMAIN_CHANNEL;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_prestate(test_single_sphere, &c),
      cmocka_unit_test_prestate(test_zero_load, &c),
      cmocka_unit_test_prestate(test_linearity, &c),
      cmocka_unit_test_prestate(test_mobility_matrix, &c),
      cmocka_unit_test_prestate(test_warm_start_checkpoint, &c),
      cmocka_unit_test_prestate(test_ranks, &c),
      cmocka_unit_test_prestate(test_unsupported_effect, &c),
  };
  char group[64];
  snprintf(group, sizeof group, "conformance.%s.%s", argv[1], argv[2]);
  return susp_test_run(argc, argv, group, tests, sizeof tests / sizeof tests[0]);
}
