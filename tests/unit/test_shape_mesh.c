/* Triangle-mesh bodies (susp_shape_mesh, common/mesh.h): the shipped icosphere and 2:1:1
 * ellipsoid meshes (cases/meshes/, scripts/make_meshes.py) against the analytic shapes, and the
 * input errors of bad files.
 *
 * References. The meshes' vertices lie on the smooth surfaces, so each polyhedron P is convex,
 * inside the body B and contains (1 - delta) B, where delta = 1 - min over the sphere mesh's
 * triangles of their planes' distance from the centre (the chordal error, measured from the file,
 * O(h^2): delta ~ h^2/6 for edge h). Hence (monotonicity of volume and area for nested convex
 * bodies, e.g. Cauchy's surface-area formula): (1 - delta)^3 V_B <= V_P <= V_B and
 * (1 - delta)^2 A_B <= A_P <= A_B; the surfaces are within Hausdorff distance delta R_max of each
 * other (R_max the largest semi-axis: radial segments), so the signed distances differ by at most
 * that. Exact values: sphere 4 pi, 4/3 pi; prolate spheroid with semi-axes 2, 1, 1: volume
 * 8/3 pi, area 2 pi b^2 (1 + a/(b e) asin e) with e = sqrt(1 - b^2/a^2) (Legendre), i.e.
 * 2 pi + 8 pi^2 / (3 sqrt 3). int n dA = 0 and int x n^T dA = V I: the divergence theorem. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shape.h"
#include "susp_test.h"
#ifdef SUSP_HAVE_MESH
#include "mesh.h"
#endif

static void mesh_path(char *buf, size_t cap, const char *name) {
  const char *src = getenv("SUSP_SOURCE_DIR");
  assert_non_null(src);
  snprintf(buf, cap, "%s/cases/meshes/%s", src, name);
}

#ifdef SUSP_HAVE_MESH
/* The chordal error delta of a mesh whose vertices lie on the unit sphere: 1 - the smallest
 * distance of a triangle's plane from the origin (the triangles are acute, so the foot of the
 * perpendicular is inside each). */
static double sphere_mesh_delta(const susp_mesh *m) {
  const double *v = susp_mesh_vertices(m);
  const int *t = susp_mesh_triangles(m);
  double dmin = INFINITY;
  for (int k = 0; k < susp_mesh_ntri(m); k++) {
    const double *a = v + 3 * t[3 * k], *b = v + 3 * t[3 * k + 1], *c = v + 3 * t[3 * k + 2];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                         u[0] * w[1] - u[1] * w[0]};
    const double len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    dmin = fmin(dmin, (n[0] * a[0] + n[1] * a[1] + n[2] * a[2]) / len);
  }
  return 1.0 - dmin;
}

/* Sample n points; check weights sum to the mesh area, points on the mesh, and return the
 * moments' errors: max |int n dA| / A and max |int x n^T dA - V_ref I| / V_ref. Also the
 * smallest n . (outward direction of the smooth body at the point), gradient of q. */
static void mesh_moments(const susp_shape *s, int n, double vref, const double axes[3],
                         double *err_n, double *err_xn, double *min_align) {
  double *p = malloc(sizeof(double) * 3 * n), *nr = malloc(sizeof(double) * 3 * n),
         *w = malloc(sizeof(double) * n);
  assert_int_equal(susp_shape_sample_surface(s, n, p, nr, w), 0);
  double area = 0, in[3] = {0}, xn[9] = {0};
  *min_align = 1.0;
  for (int k = 0; k < n; k++) {
    assert_true(w[k] > 0.0);
    assert_true(fabs(susp_shape_signed_distance(s, p + 3 * k)) < 1e-12);
    double g[3], gn = 0, dot = 0;
    for (int d = 0; d < 3; d++) {
      g[d] = p[3 * k + d] / (axes[d] * axes[d]);
      gn += g[d] * g[d];
    }
    for (int d = 0; d < 3; d++)
      dot += nr[3 * k + d] * g[d] / sqrt(gn);
    *min_align = fmin(*min_align, dot);
    area += w[k];
    for (int i = 0; i < 3; i++) {
      in[i] += w[k] * nr[3 * k + i];
      for (int j = 0; j < 3; j++)
        xn[3 * i + j] += w[k] * p[3 * k + i] * nr[3 * k + j];
    }
  }
  assert_rel_close(area, susp_shape_area(s), 1e-13);
  *err_n = *err_xn = 0;
  for (int i = 0; i < 3; i++) {
    *err_n = fmax(*err_n, fabs(in[i]) / area);
    for (int j = 0; j < 3; j++)
      *err_xn = fmax(*err_xn, fabs(xn[3 * i + j] - (i == j) * vref) / vref);
  }
  free(p), free(nr), free(w);
}

/* One body: mesh vs analytic shape (volume/area bounds, signed distances, sampled moments). */
static void check_body(const char *file, const susp_shape *exact, const double axes[3],
                       double v_exact, double a_exact, double delta, double (*x)[3], int nx,
                       int exact_inside) {
  susp_ctx *ctx = susp_test_ctx();
  char path[4096];
  mesh_path(path, sizeof path, file);
  susp_shape s;
  const double t0 = MPI_Wtime();
  assert_int_equal(susp_shape_mesh(ctx, path, 1.0, &s), 0);
  const double t_read = MPI_Wtime() - t0;
  const double V = susp_shape_volume(&s), A = susp_shape_area(&s);
  const double rmax = fmax(axes[0], fmax(axes[1], axes[2]));
  print_message("%s: %d triangles, read + trees %.3f s, delta = %.3e, V = %.10f (exact %.10f, "
                "rel %.2e), A = %.10f (exact %.10f, rel %.2e), R = %.6f\n",
                file, susp_mesh_ntri(s.mesh), t_read, delta, V, v_exact, (V - v_exact) / v_exact, A,
                a_exact, (A - a_exact) / a_exact, susp_shape_bounding_radius(&s));
  /* float32 vertices in the STL: 1e-7 slack on the bounds */
  assert_true(V <= v_exact * (1 + 1e-6) && V >= v_exact * pow(1 - delta, 3) * (1 - 1e-6));
  assert_true(A <= a_exact * (1 + 1e-6) && A >= a_exact * pow(1 - delta, 2) * (1 - 1e-6));
  assert_close(susp_shape_bounding_radius(&s), rmax, 1e-6);
  /* signed distances: within delta R_max (+ float32 slack) of the analytic ones; the analytic
   * ellipsoid is exact outside only, so inside points there are on its minor axes */
  double worst = 0;
  for (int k = 0; k < nx; k++) {
    const double dm = susp_shape_signed_distance(&s, x[k]),
                 de = susp_shape_signed_distance(exact, x[k]);
    if (!exact_inside && de < 0) assert_true(x[k][0] == 0.0);
    worst = fmax(worst, fabs(dm - de));
    assert_close(dm, de, delta * rmax + 1e-6);
    assert_true((dm < 0) == (de < 0)); /* the near-surface points are 1e-2 from it > delta */
  }
  /* cost: 2000 queries on a lattice through the bounding box (timing only, printed) */
  const double t2 = MPI_Wtime();
  double acc = 0;
  for (int k = 0; k < 2000; k++) {
    const double y[3] = {rmax * (-1.2 + 2.4 * (k % 13) / 12.0),
                         rmax * (-1.2 + 2.4 * ((k / 13) % 13) / 12.0),
                         rmax * (-1.2 + 2.4 * (k / 169) / 11.0)};
    acc += susp_shape_signed_distance(&s, y);
  }
  const double t_sd = MPI_Wtime() - t2;
  assert_true(isfinite(acc));
  print_message("  %d signed distances: max |mesh - exact| = %.3e (bound %.3e); 2000 queries "
                "%.1f us each\n",
                nx, worst, delta * rmax, 1e6 * t_sd / 2000);
  /* sampling: exact moments of the polyhedron (round-off), and within the O(delta) volume
   * error of the smooth body's V I */
  const int ntri = susp_mesh_ntri(s.mesh), ns[3] = {ntri, 2 * ntri + 17, 4 * ntri};
  for (int q = 0; q < 3; q++) {
    double en, ex, ex_smooth, align;
    mesh_moments(&s, ns[q], V, axes, &en, &ex, &align);
    mesh_moments(&s, ns[q], v_exact, axes, &en, &ex_smooth, &align);
    print_message("  n = %6d: |int n|/A = %.2e, |int x n^T - V_P I|/V_P = %.2e, vs exact V: "
                  "%.2e, min n . n_exact = %.6f\n",
                  ns[q], en, ex, ex_smooth, align);
    assert_true(en < 1e-13);
    assert_true(ex < 1e-12);
    assert_true(ex_smooth < 1.0 - pow(1 - delta, 3) + 1e-6);
    assert_true(align > 0.99); /* facet normals vs the smooth normals: angle O(h) */
  }
  /* fewer points than triangles: clustered sampling (one point per group of triangles, weight
   * the group's area): the weights still sum to the area (checked in mesh_moments), the points
   * lie on the mesh; the moments are first order in the group size h_g ~ sqrt(A / n), so they
   * must shrink as n grows (observed rate printed) */
  const int nc[3] = {200, 800, 3200};
  double en_prev = 0, ex_prev = 0;
  for (int q = 0; q < 3; q++) {
    double en, ex, align;
    const double t1 = MPI_Wtime();
    mesh_moments(&s, nc[q], V, axes, &en, &ex, &align);
    print_message("  clustered n = %4d (%.3f s): |int n|/A = %.2e, |int x n^T - V_P I|/V_P = "
                  "%.2e, min n . n_exact = %.6f\n",
                  nc[q], MPI_Wtime() - t1, en, ex, align);
    if (q > 0) assert_true(ex < ex_prev && en < en_prev);
    assert_true(align > 0.99);
    en_prev = en;
    ex_prev = ex;
  }
  assert_true(en_prev < 1e-2 && ex_prev < 1e-2);
  double dummy[9];
  assert_int_equal(susp_shape_sample_surface(&s, 3, dummy, dummy, dummy), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_shape_release(&s);
  assert_null(s.mesh);
  susp_ctx_destroy(&ctx);
}

/* Test points: the centre, inside, near the surface (1e-2 in and out along several
 * directions), outside; scaled by the body's axes for the ellipsoid. */
static int test_points(const double axes[3], int sphere, double (*x)[3]) {
  int n = 0;
  const double dirs[5][3] = {{1, 0, 0},
                             {0, 1, 0},
                             {0, 0, -1},
                             {0.6, 0.0, 0.8},
                             {0.5773502691896258, -0.5773502691896258, 0.5773502691896258}};
  x[n][0] = x[n][1] = x[n][2] = 0;
  n++;
  for (int k = 0; k < 5; k++) {
    const double *u = dirs[k];
    if (sphere || (u[0] == 0)) { /* inside: exact only on the ellipsoid's minor axes */
      const double r[3] = {0.5, 0.99, 1.01};
      for (int j = 0; j < 3; j++, n++)
        for (int d = 0; d < 3; d++)
          x[n][d] = r[j] * u[d] * axes[d];
    } else { /* outside the ellipsoid near its surface */
      for (int d = 0; d < 3; d++)
        x[n][d] = 1.01 * u[d] * axes[d];
      n++;
    }
    for (int d = 0; d < 3; d++)
      x[n][d] = 1.7 * u[d] * axes[d];
    n++;
  }
  return n;
}

static double icosphere_delta(void) {
  susp_ctx *ctx = susp_test_ctx();
  char path[4096];
  mesh_path(path, sizeof path, "icosphere.stl");
  susp_shape s;
  assert_int_equal(susp_shape_mesh(ctx, path, 1.0, &s), 0);
  const double delta = sphere_mesh_delta(s.mesh);
  susp_shape_release(&s);
  susp_ctx_destroy(&ctx);
  return delta;
}

static void test_mesh_sphere(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape exact;
  assert_int_equal(susp_shape_sphere(ctx, 1.0, &exact), 0);
  const double axes[3] = {1, 1, 1}, delta = icosphere_delta();
  double x[32][3];
  const int nx = test_points(axes, 1, x);
  check_body("icosphere.stl", &exact, axes, 4.0 / 3.0 * M_PI, 4.0 * M_PI, delta, x, nx, 1);
  susp_shape_release(&exact);
  susp_ctx_destroy(&ctx);
}

static void test_mesh_ellipsoid(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  susp_shape exact;
  assert_int_equal(susp_shape_ellipsoid(ctx, 2.0, 1.0, 1.0, &exact), 0);
  const double axes[3] = {2, 1, 1}, delta = icosphere_delta();
  const double a_exact = 2.0 * M_PI + 8.0 * M_PI * M_PI / (3.0 * sqrt(3.0)); /* Legendre */
  assert_rel_close(susp_shape_area(&exact), a_exact, 1e-12);
  double x[32][3];
  const int nx = test_points(axes, 0, x);
  check_body("ellipsoid.stl", &exact, axes, 8.0 / 3.0 * M_PI, a_exact, delta, x, nx, 0);
  susp_ctx_destroy(&ctx);
}

/* A small file in dir; returns its path in buf. */
static void write_file(char *buf, size_t cap, const char *dir, const char *name, const char *text) {
  snprintf(buf, cap, "%s/%s", dir, name);
  FILE *f = fopen(buf, "w");
  assert_non_null(f);
  fputs(text, f);
  fclose(f);
}

/* The unit right tetrahedron (0, e_x, e_y, e_z) as an OBJ (1-based faces) */
static const char *tet_obj(int variant) {
  switch (variant) {
  case 0: /* outward */
    return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  case 1: /* inward throughout: accepted, turned round */
    return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n";
  case 2: /* one face flipped: inconsistent */
    return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 4 3\n";
  default: /* a face missing: open */
    return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n";
  }
}

/* Error must be SUSP_ERR_INPUT with the path and `what` in the message. */
static void expect_input_error(susp_ctx *ctx, const char *path, const char *what) {
  susp_shape s;
  memset(&s, 0xff, sizeof s); /* garbage: susp_shape_mesh must zero it */
  assert_int_equal(susp_shape_mesh(ctx, path, 1.0, &s), SUSP_ERR_INPUT);
  const char *msg = susp_error_message(ctx);
  print_message("  %s -> %s\n", path, msg);
  assert_non_null(strstr(msg, path));
  assert_non_null(strstr(msg, what));
  assert_int_equal(susp_error_exit_code(SUSP_ERR_INPUT), 2);
  susp_error_clear(ctx);
  assert_null(s.mesh);
  susp_shape_release(&s); /* safe after a failed read */
}

static void test_mesh_files(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  char dir[128], path[256];
  susp_test_tmpdir_make(dir, sizeof dir, "mesh");
  /* OBJ and PLY read; centred at the volume centroid (1/4, 1/4, 1/4): the corner (0, 0, 0) is
   * then at -c, on the surface; volume 1/6, area 3/2 + sqrt(3)/2 */
  const char *ply = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float "
                    "y\nproperty float z\nelement face 4\nproperty list uchar int "
                    "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 "
                    "3\n3 0 3 2\n3 1 2 3\n";
  for (int k = 0; k < 3; k++) {
    if (k < 2)
      write_file(path, sizeof path, dir, k ? "inward.obj" : "tet.obj", tet_obj(k));
    else
      write_file(path, sizeof path, dir, "tet.ply", ply);
    susp_shape s;
    assert_int_equal(susp_shape_mesh(ctx, path, 2.0, &s), 0);
    assert_rel_close(susp_shape_volume(&s), 8.0 / 6.0, 1e-14); /* scale 2 */
    assert_rel_close(susp_shape_area(&s), 4.0 * (1.5 + 0.5 * sqrt(3.0)), 1e-14);
    const double corner[3] = {-0.5, -0.5, -0.5}, in[3] = {0, 0, 0}, out[3] = {2, 2, 2};
    assert_close(susp_shape_signed_distance(&s, corner), 0.0, 1e-14);
    assert_true(susp_shape_signed_distance(&s, in) < 0);
    /* (2, 2, 2) + c = (2.5, 2.5, 2.5) in the file frame: distance to the face x + y + z = 2 */
    assert_close(susp_shape_signed_distance(&s, out), (7.5 - 2.0) / sqrt(3.0), 1e-13);
    susp_shape_release(&s);
  }
  write_file(path, sizeof path, dir, "flipped.obj", tet_obj(2));
  expect_input_error(ctx, path, "inconsistent");
  write_file(path, sizeof path, dir, "open.obj", tet_obj(3));
  expect_input_error(ctx, path, "not closed");
  write_file(path, sizeof path, dir, "garbage.stl", "this is not a mesh\n");
  expect_input_error(ctx, path, "mesh");
  snprintf(path, sizeof path, "%s/missing.stl", dir);
  expect_input_error(ctx, path, "cannot read");
  susp_shape s;
  assert_int_equal(susp_shape_mesh(ctx, path, -1.0, &s), SUSP_ERR_INPUT);
  susp_error_clear(ctx);
  susp_test_tmpdir_remove(dir);
  susp_ctx_destroy(&ctx);
}

static const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_mesh_sphere),
    cmocka_unit_test(test_mesh_ellipsoid),
    cmocka_unit_test(test_mesh_files),
};
#else
/* Built without mesh support: asking for a mesh body is an input error saying how to enable it */
static void test_mesh_disabled(void **state) {
  (void)state;
  susp_ctx *ctx = susp_test_ctx();
  char path[4096];
  mesh_path(path, sizeof path, "icosphere.stl");
  susp_shape s;
  assert_int_equal(susp_shape_mesh(ctx, path, 1.0, &s), SUSP_ERR_INPUT);
  assert_non_null(strstr(susp_error_message(ctx), "SUSP_WITH_MESH"));
  susp_ctx_destroy(&ctx);
}
static const struct CMUnitTest tests[] = {cmocka_unit_test(test_mesh_disabled)};
#endif

SUSP_TEST_MAIN(tests)
