#include "shape.h"

#include <math.h>
#include <string.h>

#ifdef SUSP_HAVE_MESH
#include "mesh.h"
#endif

static void shape_zero(susp_ctx *ctx, const susp_shape_ops *ops, susp_shape *shape) {
  memset(shape, 0, sizeof(*shape));
  shape->ops = ops;
  shape->ctx = ctx;
}

/* Fibonacci (golden spiral) unit vector k of n: z_k = 1 - (2k + 1)/n, azimuth k * golden. */
static void fibonacci_unit(int k, int n, double u[3]) {
  const double golden = M_PI * (3.0 - sqrt(5.0));
  const double z = 1.0 - (2.0 * k + 1.0) / n, r = sqrt(fmax(0.0, 1.0 - z * z));
  const double phi = golden * k;
  u[0] = r * cos(phi);
  u[1] = r * sin(phi);
  u[2] = z;
}

/* ---- sphere ------------------------------------------------------------------------------ */

static double sphere_signed_distance(const susp_shape *s, const double x[3]) {
  return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - s->param[0];
}

/* Fibonacci (golden spiral) points: z_k = 1 - (2k + 1)/n, azimuth k * golden angle. The points
 * are equal-area to O(1/n) (Swinbank & Purser 2006), so every point carries weight 4 pi a^2/n;
 * smooth integrands converge at about O(n^-1) for odd moments and faster for even ones. */
static int sphere_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  SUSP_CHECK(s->ctx, n >= 1, SUSP_ERR_INPUT, "surface sampling needs at least one point");
  const double a = s->param[0];
  for (int k = 0; k < n; k++) {
    double u[3];
    fibonacci_unit(k, n, u);
    for (int d = 0; d < 3; d++) {
      nrm[3 * k + d] = u[d];
      pts[3 * k + d] = a * u[d];
    }
    w[k] = 4.0 * M_PI * a * a / n;
  }
  return SUSP_OK;
}

static double sphere_volume(const susp_shape *s) {
  return 4.0 / 3.0 * M_PI * s->param[0] * s->param[0] * s->param[0];
}
static double sphere_area(const susp_shape *s) {
  return 4.0 * M_PI * s->param[0] * s->param[0];
}
static double sphere_bounding_radius(const susp_shape *s) {
  return s->param[0];
}

static const susp_shape_ops sphere_ops = {"sphere",      sphere_signed_distance,
                                          sphere_sample, sphere_volume,
                                          sphere_area,   sphere_bounding_radius};

int susp_shape_sphere(susp_ctx *ctx, double a, susp_shape *shape) {
  SUSP_CHECK(ctx, a > 0.0 && isfinite(a), SUSP_ERR_INPUT, "sphere radius %g must be positive", a);
  shape_zero(ctx, &sphere_ops, shape);
  shape->param[0] = a;
  return SUSP_OK;
}

/* ---- ellipsoid --------------------------------------------------------------------------- */

/* Closest point of the ellipsoid to y outside (Eberly, "Distance from a point to an
 * ellipse, an ellipsoid, or a hyperellipsoid"): with y_i >= 0 the closest point is
 * a_i^2 y_i / (t + a_i^2) where F(t) = sum (a_i y_i / (t + a_i^2))^2 - 1 = 0, t > 0; F is
 * decreasing, so bisection on [0, |y| max a_i] converges to round-off. */
static double ellipsoid_signed_distance(const susp_shape *s, const double x[3]) {
  const double *a = s->param;
  double y[3], k0 = 0.0;
  for (int i = 0; i < 3; i++) {
    y[i] = fabs(x[i]);
    k0 += (y[i] / a[i]) * (y[i] / a[i]);
  }
  k0 = sqrt(k0);
  const double amin = fmin(a[0], fmin(a[1], a[2]));
  const double amax = fmax(a[0], fmax(a[1], a[2]));
  if (k0 <= 1.0) return (k0 - 1.0) * amin; /* inside: the documented estimate */
  double lo = 0.0, hi = amax * sqrt(y[0] * y[0] + y[1] * y[1] + y[2] * y[2]);
  for (int it = 0; it < 200 && hi - lo > 1e-16 * (1.0 + hi); it++) {
    const double t = 0.5 * (lo + hi);
    double f = -1.0;
    for (int i = 0; i < 3; i++) {
      const double q = a[i] * y[i] / (t + a[i] * a[i]);
      f += q * q;
    }
    if (f > 0.0)
      lo = t;
    else
      hi = t;
  }
  const double t = 0.5 * (lo + hi);
  double d2 = 0.0;
  for (int i = 0; i < 3; i++) {
    const double c = a[i] * a[i] * y[i] / (t + a[i] * a[i]);
    d2 += (y[i] - c) * (y[i] - c);
  }
  return sqrt(d2);
}

static int ellipsoid_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  SUSP_CHECK(s->ctx, n >= 1, SUSP_ERR_INPUT, "surface sampling needs at least one point");
  const double *a = s->param, abc = a[0] * a[1] * a[2];
  for (int k = 0; k < n; k++) {
    double u[3], g[3];
    fibonacci_unit(k, n, u);
    for (int d = 0; d < 3; d++)
      g[d] = u[d] / a[d]; /* D^-1 u: the normal direction of D u */
    const double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    for (int d = 0; d < 3; d++) {
      pts[3 * k + d] = a[d] * u[d];
      nrm[3 * k + d] = g[d] / gn;
    }
    w[k] = 4.0 * M_PI / n * abc * gn; /* dA = det(D) |D^-1 u| dA_sphere */
  }
  return SUSP_OK;
}

static double ellipsoid_volume(const susp_shape *s) {
  return 4.0 / 3.0 * M_PI * s->param[0] * s->param[1] * s->param[2];
}

/* Area = abc int |D^-1 u| dA over the unit sphere, Gauss-Legendre in z (48 nodes, Newton on
 * P_48) times the trapezoid rule in the azimuth (96 nodes): the integrand is smooth and
 * periodic, so both converge exponentially (round-off for aspect ratios up to ~10). */
static double ellipsoid_area(const susp_shape *s) {
  enum { NG = 48, NP = 96 };
  const double *a = s->param;
  double sum = 0.0;
  for (int i = 0; i < NG; i++) {
    double z = cos(M_PI * (i + 0.75) / (NG + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = z;
      for (int k = 2; k <= NG; k++) {
        const double p2 = ((2.0 * k - 1.0) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = NG * (z * p1 - p0) / (z * z - 1.0);
      const double dz = p1 / dp;
      z -= dz;
      if (fabs(dz) < 1e-16) break;
    }
    const double wz = 2.0 / ((1.0 - z * z) * dp * dp), r = sqrt(fmax(0.0, 1.0 - z * z));
    for (int j = 0; j < NP; j++) {
      const double phi = 2.0 * M_PI * j / NP;
      const double g0 = r * cos(phi) / a[0], g1 = r * sin(phi) / a[1], g2 = z / a[2];
      sum += wz * (2.0 * M_PI / NP) * sqrt(g0 * g0 + g1 * g1 + g2 * g2);
    }
  }
  return a[0] * a[1] * a[2] * sum;
}

static double ellipsoid_bounding_radius(const susp_shape *s) {
  return fmax(s->param[0], fmax(s->param[1], s->param[2]));
}

static const susp_shape_ops ellipsoid_ops = {"ellipsoid",      ellipsoid_signed_distance,
                                             ellipsoid_sample, ellipsoid_volume,
                                             ellipsoid_area,   ellipsoid_bounding_radius};

int susp_shape_ellipsoid(susp_ctx *ctx, double a, double b, double c, susp_shape *shape) {
  SUSP_CHECK(ctx, a > 0.0 && b > 0.0 && c > 0.0 && isfinite(a) && isfinite(b) && isfinite(c),
             SUSP_ERR_INPUT, "ellipsoid semi-axes (%g, %g, %g) must be positive", a, b, c);
  shape_zero(ctx, &ellipsoid_ops, shape);
  shape->param[0] = a;
  shape->param[1] = b;
  shape->param[2] = c;
  return SUSP_OK;
}

/* ---- bodies of revolution about z (capsule, torus) ------------------------------------------
 * The surface is a meridian profile (rho(t), z(t)), t the arc length in [0, length], turned about
 * the z axis. Sampling: nr rings at the midpoints t_j of equal arc-length bands, each ring k_j >= 3
 * points equally spaced in azimuth (offset by the golden angle from ring to ring), k_j about
 * proportional to rho(t_j) so the points are quasi-uniform, adjusted so that sum k_j = n. Every
 * point of ring j carries the band's exact area 2 pi int rho dt over k_j: the weights sum to the
 * area to round-off, each ring integrates the azimuthal modes |m| < k_j exactly (so int n dA = 0
 * and int x n^T dA = V I in x and y to round-off), and the bands integrate in t to O(dt^2). */
typedef struct meridian {
  double rho, z, nrho, nz; /* position and outward unit normal in the meridian plane */
} meridian;
typedef meridian (*profile_fn)(const susp_shape *s, double t);
typedef double (*band_fn)(const susp_shape *s, double t0, double t1); /* int_t0^t1 rho dt */

/* Bands: the profile's smooth pieces [brk[p], brk[p+1]] (npieces of them) are each cut into
 * equal bands, so that no band straddles a kink of the profile (a band across the cap-cylinder
 * seam would make the midpoint rule first order). */
enum { REV_MAX_PIECES = 4 };
static int revolution_sample(const susp_shape *s, const double *brk, int npieces, profile_fn f,
                             band_fn band, int n, double *pts, double *nrm, double *w) {
  susp_ctx *ctx = s->ctx;
  SUSP_CHECK(ctx, n >= 3 * npieces, SUSP_ERR_INPUT,
             "a %s's surface sampling needs at least %d points (%d asked for)", s->ops->name,
             3 * npieces, n);
  const double area = s->ops->area(s), golden = M_PI * (3.0 - sqrt(5.0));
  const double spacing = sqrt(area / n); /* target point spacing */
  int nb[REV_MAX_PIECES], nr = 0;
  for (int p = 0; p < npieces; p++) {
    const double len = brk[p + 1] - brk[p];
    nb[p] = len > 0.0 ? (int)fmax(1.0, (double)lround(len / spacing)) : 0;
    nr += nb[p];
  }
  while (nr > n / 3) { /* few points: fewer bands (at least one per non-empty piece) */
    int big = 0;
    for (int p = 1; p < npieces; p++)
      if (nb[p] > nb[big]) big = p;
    SUSP_CHECK(ctx, nb[big] > 1, SUSP_ERR_INPUT, "a %s needs more than %d surface points",
               s->ops->name, n);
    nb[big]--;
    nr--;
  }
  double *t0 = NULL, *t1 = NULL;
  int *k = NULL, rc = susp_calloc(ctx, (size_t)nr, sizeof(int), &k);
  if (!rc) rc = susp_calloc(ctx, (size_t)nr, sizeof(double), &t0);
  if (!rc) rc = susp_calloc(ctx, (size_t)nr, sizeof(double), &t1);
  int j = 0, total = 0;
  for (int p = 0; p < npieces && !rc; p++)
    for (int b = 0; b < nb[p]; b++, j++) {
      const double dt = (brk[p + 1] - brk[p]) / nb[p];
      t0[j] = brk[p] + b * dt;
      t1[j] = t0[j] + dt;
      k[j] = (int)lround(2.0 * M_PI * f(s, 0.5 * (t0[j] + t1[j])).rho / spacing);
      if (k[j] < 3) k[j] = 3;
      total += k[j];
    }
  while (!rc && total != n) { /* one point at a time where the azimuthal gap is widest/narrowest */
    int best = -1;
    double score = 0.0;
    for (int i = 0; i < nr; i++) {
      const double gap = f(s, 0.5 * (t0[i] + t1[i])).rho / k[i];
      if (total < n ? (best < 0 || gap > score) : (k[i] > 3 && (best < 0 || gap < score)))
        best = i, score = gap;
    }
    k[best] += total < n ? 1 : -1;
    total += total < n ? 1 : -1;
  }
  for (int i = 0, q = 0; i < nr && !rc; i++) {
    const meridian m = f(s, 0.5 * (t0[i] + t1[i]));
    const double wi = 2.0 * M_PI * band(s, t0[i], t1[i]) / k[i];
    for (int c = 0; c < k[i]; c++, q++) {
      const double phi = golden * i + 2.0 * M_PI * c / k[i], cs = cos(phi), sn = sin(phi);
      pts[3 * q] = m.rho * cs, pts[3 * q + 1] = m.rho * sn, pts[3 * q + 2] = m.z;
      nrm[3 * q] = m.nrho * cs, nrm[3 * q + 1] = m.nrho * sn, nrm[3 * q + 2] = m.nz;
      w[q] = wi;
    }
  }
  susp_free(&k);
  susp_free(&t0);
  susp_free(&t1);
  return rc;
}

/* ---- superellipsoid ------------------------------------------------------------------------ */

/* |x/a|^p + |y/b|^p + |z/c|^p = 1, p >= 2. param = {a, b, c, p}. g(x) = ||x / a||_p (the p-norm
 * of (x/a, y/b, z/c)) is a norm, 1 on the surface, and its gradient is
 * sgn(x_i) |x_i/a_i|^(p-1) / (a_i g^(p-1)). */
static double superell_g(const double *a, double p, const double x[3], double grad[3]) {
  double y[3], m = 0.0;
  for (int i = 0; i < 3; i++) {
    y[i] = fabs(x[i]) / a[i];
    m = fmax(m, y[i]);
  }
  if (m == 0.0) {
    if (grad) grad[0] = grad[1] = grad[2] = 0.0;
    return 0.0;
  }
  double s = 0.0; /* scaled by the largest component: no overflow for large p */
  for (int i = 0; i < 3; i++)
    s += pow(y[i] / m, p);
  const double g = m * pow(s, 1.0 / p);
  if (grad)
    for (int i = 0; i < 3; i++)
      grad[i] = copysign(pow(y[i] / (g > 0.0 ? g : 1.0), p - 1.0) / a[i], x[i]);
  return g;
}

/* First-order (Taubin) distance (g - 1) / |grad g|: the sign is exact, it is the exact distance
 * for a sphere (p = 2, a = b = c) and within O(d^2 kappa) of it at distance d from the surface
 * (kappa the largest curvature there); far away it stays a length of the right order. */
static double superell_signed_distance(const susp_shape *s, const double x[3]) {
  double gr[3];
  const double g = superell_g(s->param, s->param[3], x, gr);
  const double gn = sqrt(gr[0] * gr[0] + gr[1] * gr[1] + gr[2] * gr[2]);
  if (!(gn > 0.0)) return -fmin(s->param[0], fmin(s->param[1], s->param[2])); /* the centre */
  return (g - 1.0) / gn;
}

/* The surface point, outward unit normal and area element dA/dOmega of the radial map of the unit
 * direction u: x = D y with y = u / ||u||_p on the unit superball (D = diag(a, b, c)). For the
 * star-shaped superball dA_y = |y|^2 / (u . n_y) dOmega (n_y the unit normal); the linear map
 * scales it by det(D) |D^-1 n_y| and turns the normal into D^-1 n_y / |D^-1 n_y|. */
static double superell_point(const double *a, double p, const double u[3], double x[3],
                             double n[3]) {
  const double one[3] = {1.0, 1.0, 1.0};
  double gy[3];
  const double nu = superell_g(one, p, u, NULL);
  double y[3];
  for (int i = 0; i < 3; i++)
    y[i] = u[i] / nu;
  (void)superell_g(one, p, y, gy);
  const double gyn = sqrt(gy[0] * gy[0] + gy[1] * gy[1] + gy[2] * gy[2]);
  double ny[3], dn[3];
  for (int i = 0; i < 3; i++)
    ny[i] = gy[i] / gyn;
  const double r2 = y[0] * y[0] + y[1] * y[1] + y[2] * y[2];
  const double dA_y = r2 / (u[0] * ny[0] + u[1] * ny[1] + u[2] * ny[2]);
  for (int i = 0; i < 3; i++) {
    x[i] = a[i] * y[i];
    dn[i] = ny[i] / a[i];
  }
  const double dnn = sqrt(dn[0] * dn[0] + dn[1] * dn[1] + dn[2] * dn[2]);
  for (int i = 0; i < 3; i++)
    n[i] = dn[i] / dnn;
  return dA_y * a[0] * a[1] * a[2] * dnn;
}

/* Fibonacci directions mapped radially (superell_point), weight (4 pi / n) dA/dOmega. For large
 * p the map is uneven (weights up to about 3 sqrt(3) times larger at the corners than at the
 * face centres of the near-cube) and the edges' curvature (radius ~ a / p) must be resolved
 * before the moments converge. */
static int superell_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  SUSP_CHECK(s->ctx, n >= 1, SUSP_ERR_INPUT, "surface sampling needs at least one point");
  for (int k = 0; k < n; k++) {
    double u[3];
    fibonacci_unit(k, n, u);
    w[k] = 4.0 * M_PI / n * superell_point(s->param, s->param[3], u, pts + 3 * k, nrm + 3 * k);
  }
  return SUSP_OK;
}

/* Volume of the unit l^p ball in 3D, (2 Gamma(1 + 1/p))^3 / Gamma(1 + 3/p) (Dirichlet's
 * integral), times abc. */
static double superell_volume(const susp_shape *s) {
  const double p = s->param[3], g = 2.0 * tgamma(1.0 + 1.0 / p);
  return s->param[0] * s->param[1] * s->param[2] * g * g * g / tgamma(1.0 + 3.0 / p);
}

/* Gauss-Legendre nodes and weights of order n on [-1, 1] (Newton on P_n from the Chebyshev-like
 * first guess). z, w: [n]. */
static void gauss_legendre_nodes(int n, double *z, double *w) {
  for (int i = 0; i < n; i++) {
    double x = cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; k++) {
        const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1.0);
      const double dx = p1 / dp;
      x -= dx;
      if (fabs(dx) < 1e-16) break;
    }
    z[i] = x;
    w[i] = 2.0 / ((1.0 - x * x) * dp * dp);
  }
}

/* Area: the six faces of the cube map (the direction v = (s, t, +-1) and its permutations,
 * x = D v / ||v||_p), each face split into its four quadrants (|s|^p is not smooth at s = 0 for
 * odd p) with NG x NG Gauss-Legendre points, the area element |x_s x x_t| from the exact
 * derivatives x_s = D (e_s - v g_s / g) / g, g = ||v||_p, g_s = sgn(s) |s|^(p-1) g^(1-p). The map
 * is smooth, so the rule converges fast (tests/unit/test_shape_superellipsoid.c: against an
 * independent reference to 5e-14 at p = 2 .. 32). */
static double superell_area(const susp_shape *s) {
  enum { NG = 40 };
  double z[NG], wz[NG];
  gauss_legendre_nodes(NG, z, wz);
  const double *a = s->param, p = s->param[3], one[3] = {1.0, 1.0, 1.0};
  double sum = 0.0;
  for (int ax = 0; ax < 3; ax++)
    for (int sign = -1; sign <= 1; sign += 2) {
      const int ia = (ax + 1) % 3, ib = (ax + 2) % 3;
      for (int qa = 0; qa < 2; qa++)
        for (int qb = 0; qb < 2; qb++)
          for (int i = 0; i < NG; i++)
            for (int j = 0; j < NG; j++) {
              double v[3];
              v[ax] = sign;
              v[ia] = 0.5 * (z[i] + 1.0) * (qa ? 1.0 : -1.0);
              v[ib] = 0.5 * (z[j] + 1.0) * (qb ? 1.0 : -1.0);
              double gr[3];
              const double g = superell_g(one, p, v, gr); /* gr = grad ||v||_p */
              double xs[3], xt[3];
              for (int d = 0; d < 3; d++) {
                xs[d] = a[d] * ((d == ia) - v[d] * gr[ia] / g) / g;
                xt[d] = a[d] * ((d == ib) - v[d] * gr[ib] / g) / g;
              }
              const double c[3] = {xs[1] * xt[2] - xs[2] * xt[1], xs[2] * xt[0] - xs[0] * xt[2],
                                   xs[0] * xt[1] - xs[1] * xt[0]};
              sum += 0.25 * wz[i] * wz[j] * sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
            }
    }
  return sum;
}

/* The farthest surface point from the centre: maximise sum a_i^2 y_i^2 over sum |y_i|^p = 1; with
 * w_i = |y_i|^p the objective sum a_i^2 w_i^(2/p) is concave on the simplex, its maximum at
 * w_i ~ a_i^q, q = 2p / (p - 2), value ||a||_q^2 (max a_i for p = 2). */
static double superell_bounding_radius(const susp_shape *s) {
  const double *a = s->param, p = s->param[3];
  const double amax = fmax(a[0], fmax(a[1], a[2]));
  if (p <= 2.0 + 1e-12) return amax;
  const double q = 2.0 * p / (p - 2.0);
  double sum = 0.0;
  for (int i = 0; i < 3; i++)
    sum += pow(a[i] / amax, q);
  return amax * pow(sum, 1.0 / q);
}

static const susp_shape_ops superell_ops = {"superellipsoid", superell_signed_distance,
                                            superell_sample,  superell_volume,
                                            superell_area,    superell_bounding_radius};

int susp_shape_superellipsoid(susp_ctx *ctx, double a, double b, double c, double p,
                              susp_shape *shape) {
  SUSP_CHECK(ctx, a > 0.0 && b > 0.0 && c > 0.0 && isfinite(a) && isfinite(b) && isfinite(c),
             SUSP_ERR_INPUT, "superellipsoid semi-axes %g, %g, %g must be positive", a, b, c);
  SUSP_CHECK(ctx, p >= 2.0 && p <= 1000.0, SUSP_ERR_INPUT,
             "superellipsoid exponent p = %g out of [2, 1000] (p < 2 has edges, not a smooth "
             "convex body)",
             p);
  shape_zero(ctx, &superell_ops, shape);
  shape->param[0] = a;
  shape->param[1] = b;
  shape->param[2] = c;
  shape->param[3] = p;
  return SUSP_OK;
}

/* ---- capsule (rod) ------------------------------------------------------------------------ */

/* The segment from (0, 0, -l/2) to (0, 0, l/2) swept by a ball of radius r: the signed distance
 * is exact, |x - closest point of the segment| - r. param = {r, l}. */
static double capsule_signed_distance(const susp_shape *s, const double x[3]) {
  const double r = s->param[0], hl = 0.5 * s->param[1];
  const double zc = fmax(-hl, fmin(hl, x[2]));
  return sqrt(x[0] * x[0] + x[1] * x[1] + (x[2] - zc) * (x[2] - zc)) - r;
}

/* Meridian from the south pole: the bottom cap (t < pi r / 2, polar angle t / r), the cylinder
 * (length l), the top cap. */
static meridian capsule_profile(const susp_shape *s, double t) {
  const double r = s->param[0], l = s->param[1], t1 = 0.5 * M_PI * r, t2 = t1 + l;
  meridian m;
  if (t < t1) {
    const double th = t / r;
    m = (meridian){r * sin(th), -0.5 * l - r * cos(th), sin(th), -cos(th)};
  } else if (t <= t2) {
    m = (meridian){r, -0.5 * l + (t - t1), 1.0, 0.0};
  } else {
    const double al = (t - t2) / r;
    m = (meridian){r * cos(al), 0.5 * l + r * sin(al), cos(al), sin(al)};
  }
  return m;
}

/* int rho dt over [t0, t1], piece by piece: r^2 (cos - cos) on the bottom cap, r dt on the
 * cylinder, r^2 (sin - sin) on the top cap. */
static double capsule_band(const susp_shape *s, double t0, double t1) {
  const double r = s->param[0], l = s->param[1], b1 = 0.5 * M_PI * r, b2 = b1 + l;
  double sum = 0.0, a, b;
  if ((a = t0) < (b = fmin(t1, b1))) sum += r * r * (cos(a / r) - cos(b / r));
  if ((a = fmax(t0, b1)) < (b = fmin(t1, b2))) sum += r * (b - a);
  if ((a = fmax(t0, b2)) < (b = t1)) sum += r * r * (sin((b - b2) / r) - sin((a - b2) / r));
  return sum;
}

static int capsule_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  const double r = s->param[0], l = s->param[1];
  const double brk[4] = {0.0, 0.5 * M_PI * r, 0.5 * M_PI * r + l, M_PI * r + l};
  return revolution_sample(s, brk, 3, capsule_profile, capsule_band, n, pts, nrm, w);
}

static double capsule_volume(const susp_shape *s) {
  const double r = s->param[0], l = s->param[1];
  return M_PI * r * r * l + 4.0 / 3.0 * M_PI * r * r * r;
}
static double capsule_area(const susp_shape *s) {
  const double r = s->param[0], l = s->param[1];
  return 2.0 * M_PI * r * l + 4.0 * M_PI * r * r;
}
static double capsule_bounding_radius(const susp_shape *s) {
  return s->param[0] + 0.5 * s->param[1];
}

static const susp_shape_ops capsule_ops = {"capsule",      capsule_signed_distance,
                                           capsule_sample, capsule_volume,
                                           capsule_area,   capsule_bounding_radius};

int susp_shape_capsule(susp_ctx *ctx, double r, double l, susp_shape *shape) {
  SUSP_CHECK(ctx, r > 0.0 && l >= 0.0 && isfinite(r) && isfinite(l), SUSP_ERR_INPUT,
             "capsule radius %g must be positive and its length %g non-negative", r, l);
  shape_zero(ctx, &capsule_ops, shape);
  shape->param[0] = r;
  shape->param[1] = l;
  return SUSP_OK;
}

/* ---- torus -------------------------------------------------------------------------------- */

/* Ring torus about the z axis, centre-line radius R, tube radius r < R: the signed distance is
 * exact, sqrt((rho - R)^2 + z^2) - r with rho = sqrt(x^2 + y^2). param = {R, r}. */
static double torus_signed_distance(const susp_shape *s, const double x[3]) {
  const double R = s->param[0], r = s->param[1];
  const double q = sqrt(x[0] * x[0] + x[1] * x[1]) - R;
  return sqrt(q * q + x[2] * x[2]) - r;
}

/* Meridian: the tube's circle, angle t / r from the outer equator. */
static meridian torus_profile(const susp_shape *s, double t) {
  const double R = s->param[0], r = s->param[1], th = t / r;
  return (meridian){R + r * cos(th), r * sin(th), cos(th), sin(th)};
}
static double torus_band(const susp_shape *s, double t0, double t1) {
  const double R = s->param[0], r = s->param[1];
  return R * (t1 - t0) + r * r * (sin(t1 / r) - sin(t0 / r));
}

static int torus_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  const double brk[2] = {0.0, 2.0 * M_PI * s->param[1]};
  return revolution_sample(s, brk, 1, torus_profile, torus_band, n, pts, nrm, w);
}

static double torus_volume(const susp_shape *s) {
  return 2.0 * M_PI * M_PI * s->param[0] * s->param[1] * s->param[1];
}
static double torus_area(const susp_shape *s) {
  return 4.0 * M_PI * M_PI * s->param[0] * s->param[1];
}
static double torus_bounding_radius(const susp_shape *s) {
  return s->param[0] + s->param[1];
}

static const susp_shape_ops torus_ops = {
    "torus", torus_signed_distance, torus_sample, torus_volume, torus_area, torus_bounding_radius};

int susp_shape_torus(susp_ctx *ctx, double R, double r, susp_shape *shape) {
  SUSP_CHECK(ctx, r > 0.0 && R > r && isfinite(R), SUSP_ERR_INPUT,
             "torus radii: the tube radius %g must be positive and below the centre-line radius "
             "%g (a ring torus)",
             r, R);
  shape_zero(ctx, &torus_ops, shape);
  shape->param[0] = R;
  shape->param[1] = r;
  return SUSP_OK;
}

/* ---- waisted capsule (a closed vessel with a constriction) ------------------------------------
 * Two hemispherical caps of radius R centred at z = -l/2 and z = l/2, joined by the surface of
 * revolution of rho(z) = R - (R - w) (1 + cos(2 pi z / l)) / 2, |z| <= l/2: radius w at the waist
 * z = 0, R with zero slope at the caps (the profile is C1 there, so no band of the sampling sits
 * on a kink). param = {R, l, w}. The middle piece's arc length and the band integrals are
 * composite Gauss-Legendre quadratures (WAIST_PANELS panels of 8 points on a smooth integrand:
 * round-off for the waists used here). */
enum { WAIST_PANELS = 8, WAIST_SAMPLES = 64 };

static void waist_profile_z(const susp_shape *s, double z, double *rho, double *drho,
                            double *d2rho) {
  const double R = s->param[0], l = s->param[1], d = R - s->param[2], k = 2.0 * M_PI / l;
  *rho = R - 0.5 * d * (1.0 + cos(k * z));
  if (drho) *drho = 0.5 * d * k * sin(k * z);
  if (d2rho) *d2rho = 0.5 * d * k * k * cos(k * z);
}

/* int_z0^z1 rho^p sqrt(1 + rho'^2)^q dz (p, q in {0, 1}) by composite 8-point Gauss-Legendre. */
static double waist_integral(const susp_shape *s, double z0, double z1, int p, int q) {
  static const double gx[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                               0.9602898564975363};
  static const double gw[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                               0.1012285362903763};
  double sum = 0.0;
  const double hp = (z1 - z0) / WAIST_PANELS;
  for (int pn = 0; pn < WAIST_PANELS; pn++) {
    const double c = z0 + (pn + 0.5) * hp;
    for (int g = 0; g < 8; g++) {
      const double z = c + 0.5 * hp * (g < 4 ? -gx[g] : gx[g - 4]);
      double rho, dr;
      waist_profile_z(s, z, &rho, &dr, NULL);
      sum += 0.5 * hp * gw[g % 4] * (p ? rho : 1.0) * (q ? sqrt(1.0 + dr * dr) : 1.0);
    }
  }
  return sum;
}

/* z of arc length t along the middle piece from z = -l/2 (Newton on the arc length, |dz/dt| <= 1).
 */
static double waist_z_of_arc(const susp_shape *s, double t) {
  const double hl = 0.5 * s->param[1];
  double z = -hl + t; /* the arc is at least as long as its z extent */
  if (z > hl) z = hl;
  for (int it = 0; it < 50; it++) {
    double rho, dr;
    waist_profile_z(s, z, &rho, &dr, NULL);
    const double dz = (waist_integral(s, -hl, z, 0, 1) - t) / sqrt(1.0 + dr * dr);
    z = fmax(-hl, fmin(hl, z - dz));
    if (fabs(dz) < 1e-15 * (1.0 + hl)) break;
  }
  return z;
}

static double waist_middle_length(const susp_shape *s) {
  return waist_integral(s, -0.5 * s->param[1], 0.5 * s->param[1], 0, 1);
}

/* Unsigned distance in the meridian half-plane from (rp, zp) to the middle piece: the best of
 * WAIST_SAMPLES samples refined by Newton on d/dz |P - (rho(z), z)|^2 / 2 = (rho - rp) rho' +
 * (z - zp), kept inside [-l/2, l/2]. */
static double waist_middle_distance(const susp_shape *s, double rp, double zp) {
  const double hl = 0.5 * s->param[1];
  double best = INFINITY, zb = 0.0;
  for (int k = 0; k <= WAIST_SAMPLES; k++) {
    const double z = -hl + 2.0 * hl * k / WAIST_SAMPLES;
    double rho;
    waist_profile_z(s, z, &rho, NULL, NULL);
    const double d2 = (rho - rp) * (rho - rp) + (z - zp) * (z - zp);
    if (d2 < best) best = d2, zb = z;
  }
  double z = zb;
  for (int it = 0; it < 30; it++) {
    double rho, dr, d2r;
    waist_profile_z(s, z, &rho, &dr, &d2r);
    const double g = (rho - rp) * dr + (z - zp), gp = dr * dr + (rho - rp) * d2r + 1.0;
    if (!(gp > 0.0)) break; /* not a minimum's basin: keep the sample */
    const double zn = fmax(-hl, fmin(hl, z - g / gp));
    if (fabs(zn - z) < 1e-15 * (1.0 + hl)) {
      z = zn;
      break;
    }
    z = zn;
  }
  double rho;
  waist_profile_z(s, z, &rho, NULL, NULL);
  return fmin(sqrt(best), sqrt((rho - rp) * (rho - rp) + (z - zp) * (z - zp)));
}

/* Exact signed distance (to the Newton tolerance): the smallest of the distances to the two caps'
 * quarter arcs and to the middle piece, negative inside (|z| <= l/2 and rho < rho(z), or within R
 * of the nearer cap's centre). */
static double waist_signed_distance(const susp_shape *s, const double x[3]) {
  const double R = s->param[0], hl = 0.5 * s->param[1];
  const double rp = sqrt(x[0] * x[0] + x[1] * x[1]), zp = x[2];
  double d = waist_middle_distance(s, rp, zp);
  for (int side = -1; side <= 1; side += 2) {
    const double zc = side * hl, dz = zp - zc;
    /* beyond the cap's base plane the closest point of its arc is along the ray from its centre,
     * before it the arc's end (R, zc) */
    const double dc =
        side * dz >= 0.0 ? fabs(sqrt(rp * rp + dz * dz) - R) : sqrt((rp - R) * (rp - R) + dz * dz);
    d = fmin(d, dc);
  }
  int inside;
  if (fabs(zp) <= hl) {
    double rho;
    waist_profile_z(s, zp, &rho, NULL, NULL);
    inside = rp < rho;
  } else {
    const double dz = zp - copysign(hl, zp);
    inside = rp * rp + dz * dz < R * R;
  }
  return inside ? -d : d;
}

/* Meridian from the south pole: the bottom cap (polar angle t / R), the middle piece (arc length
 * t - pi R / 2), the top cap. */
static meridian waist_meridian(const susp_shape *s, double t) {
  const double R = s->param[0], hl = 0.5 * s->param[1], t1 = 0.5 * M_PI * R;
  const double t2 = t1 + waist_middle_length(s);
  if (t < t1) {
    const double th = t / R;
    return (meridian){R * sin(th), -hl - R * cos(th), sin(th), -cos(th)};
  }
  if (t <= t2) {
    const double z = waist_z_of_arc(s, t - t1);
    double rho, dr;
    waist_profile_z(s, z, &rho, &dr, NULL);
    const double sp = sqrt(1.0 + dr * dr); /* outward normal (1, -rho') / |.| */
    return (meridian){rho, z, 1.0 / sp, -dr / sp};
  }
  const double al = (t - t2) / R;
  return (meridian){R * cos(al), hl + R * sin(al), cos(al), sin(al)};
}

/* int rho dt over [t0, t1], piece by piece (the caps exactly, the middle piece by quadrature). */
static double waist_band(const susp_shape *s, double t0, double t1) {
  const double R = s->param[0], b1 = 0.5 * M_PI * R, b2 = b1 + waist_middle_length(s);
  double sum = 0.0, a, b;
  if ((a = t0) < (b = fmin(t1, b1))) sum += R * R * (cos(a / R) - cos(b / R));
  if ((a = fmax(t0, b1)) < (b = fmin(t1, b2)))
    sum += waist_integral(s, waist_z_of_arc(s, a - b1), waist_z_of_arc(s, b - b1), 1, 1);
  if ((a = fmax(t0, b2)) < (b = t1)) sum += R * R * (sin((b - b2) / R) - sin((a - b2) / R));
  return sum;
}

static int waist_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  const double R = s->param[0], m = waist_middle_length(s);
  const double brk[4] = {0.0, 0.5 * M_PI * R, 0.5 * M_PI * R + m, M_PI * R + m};
  return revolution_sample(s, brk, 3, waist_meridian, waist_band, n, pts, nrm, w);
}

/* Volume: the two caps 4/3 pi R^3 and pi int rho^2 dz = pi l (R^2 - R d + 3 d^2 / 8), d = R - w
 * (the mean of (1 + cos)/2 over a period is 1/2, of its square 3/8). */
static double waist_volume(const susp_shape *s) {
  const double R = s->param[0], l = s->param[1], d = R - s->param[2];
  return 4.0 / 3.0 * M_PI * R * R * R + M_PI * l * (R * R - R * d + 0.375 * d * d);
}
static double waist_area(const susp_shape *s) {
  const double R = s->param[0], hl = 0.5 * s->param[1];
  return 4.0 * M_PI * R * R + 2.0 * M_PI * waist_integral(s, -hl, hl, 1, 1);
}
static double waist_bounding_radius(const susp_shape *s) {
  return s->param[0] + 0.5 * s->param[1];
}

static const susp_shape_ops waist_ops = {"waisted capsule", waist_signed_distance,
                                         waist_sample,      waist_volume,
                                         waist_area,        waist_bounding_radius};

int susp_shape_waisted_capsule(susp_ctx *ctx, double R, double l, double w, susp_shape *shape) {
  SUSP_CHECK(ctx, R > 0.0 && l > 0.0 && isfinite(R) && isfinite(l), SUSP_ERR_INPUT,
             "waisted capsule: the radius %g and the length %g must be positive", R, l);
  SUSP_CHECK(ctx, w > 0.0 && w <= R, SUSP_ERR_INPUT,
             "waisted capsule: the waist radius %g must be in (0, R = %g]", w, R);
  shape_zero(ctx, &waist_ops, shape);
  shape->param[0] = R;
  shape->param[1] = l;
  shape->param[2] = w;
  return SUSP_OK;
}
/* ---- user point set ---------------------------------------------------------------------- */

static double points_signed_distance(const susp_shape *s, const double x[3]) {
  double best = INFINITY, side = 1.0;
  for (int q = 0; q < s->npts; q++) {
    const double *p = s->pts + 3 * q, *nq = s->nrm + 3 * q;
    const double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
    const double r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    if (r2 < best) {
      best = r2;
      side = d[0] * nq[0] + d[1] * nq[1] + d[2] * nq[2] < 0.0 ? -1.0 : 1.0;
    }
  }
  return side * sqrt(best);
}

static int points_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  SUSP_CHECK(s->ctx, n == s->npts, SUSP_ERR_INPUT,
             "a point-set body has exactly %d surface points (%d asked for)", s->npts, n);
  memcpy(pts, s->pts, sizeof(double) * 3 * (size_t)n);
  memcpy(nrm, s->nrm, sizeof(double) * 3 * (size_t)n);
  memcpy(w, s->wts, sizeof(double) * (size_t)n);
  return SUSP_OK;
}

static double points_volume(const susp_shape *s) {
  double v = 0.0; /* divergence theorem: V = (1/3) int x . n dA */
  for (int q = 0; q < s->npts; q++)
    v += s->wts[q] *
         (s->pts[3 * q] * s->nrm[3 * q] + s->pts[3 * q + 1] * s->nrm[3 * q + 1] +
          s->pts[3 * q + 2] * s->nrm[3 * q + 2]) /
         3.0;
  return v;
}
static double points_area(const susp_shape *s) {
  double a = 0.0;
  for (int q = 0; q < s->npts; q++)
    a += s->wts[q];
  return a;
}
static double param3_bounding_radius(const susp_shape *s) {
  return s->param[3];
}

static const susp_shape_ops points_ops = {"point_set",   points_signed_distance,
                                          points_sample, points_volume,
                                          points_area,   param3_bounding_radius};

int susp_shape_point_set(susp_ctx *ctx, int n, const double *points, const double *normals,
                         const double *weights, susp_shape *shape) {
  SUSP_CHECK(ctx, n >= 4 && points && normals && weights, SUSP_ERR_INPUT,
             "a point-set body needs at least 4 points with normals and weights (%d)", n);
  shape_zero(ctx, &points_ops, shape);
  shape->npts = n;
  shape->pts = points;
  shape->nrm = normals;
  shape->wts = weights;
  for (int q = 0; q < n; q++) {
    const double *p = points + 3 * q;
    shape->param[3] = fmax(shape->param[3], sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]));
  }
  return SUSP_OK;
}

/* ---- user signed distance function ------------------------------------------------------- */

static double sdf_signed_distance(const susp_shape *s, const double x[3]) {
  return s->sdf(x, s->user);
}
static int sdf_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  (void)n;
  (void)pts;
  (void)nrm;
  (void)w;
  SUSP_CHECK(s->ctx, 0, SUSP_ERR_INPUT,
             "a signed-distance body has no surface sampling: give its surface as a point set "
             "(susp_shape_point_set)");
  return SUSP_OK;
}
static double sdf_unknown(const susp_shape *s) {
  (void)s;
  return NAN;
}

static const susp_shape_ops sdf_ops = {"sdf",       sdf_signed_distance, sdf_sample,
                                       sdf_unknown, sdf_unknown,         param3_bounding_radius};

int susp_shape_sdf(susp_ctx *ctx, susp_sdf_fn fn, void *user, double bounding_radius,
                   susp_shape *shape) {
  SUSP_CHECK(ctx, fn && bounding_radius > 0.0, SUSP_ERR_INPUT,
             "a signed-distance body needs a function and a positive bounding radius (%g)",
             bounding_radius);
  shape_zero(ctx, &sdf_ops, shape);
  shape->sdf = fn;
  shape->user = user;
  shape->param[3] = bounding_radius;
  return SUSP_OK;
}

/* ---- triangle mesh (common/mesh.h: assimp + CGAL) ---------------------------------------- */

#ifdef SUSP_HAVE_MESH
static double mesh_signed_distance(const susp_shape *s, const double x[3]) {
  return susp_mesh_signed_distance(s->mesh, x);
}

/* Triangle t of the mesh: corners a, b, c, area and outward unit normal. */
static double mesh_triangle(const susp_mesh *m, int t, const double **a, const double **b,
                            const double **c, double nrm[3]) {
  const double *v = susp_mesh_vertices(m);
  const int *tri = susp_mesh_triangles(m) + 3 * t;
  *a = v + 3 * tri[0];
  *b = v + 3 * tri[1];
  *c = v + 3 * tri[2];
  const double u[3] = {(*b)[0] - (*a)[0], (*b)[1] - (*a)[1], (*b)[2] - (*a)[2]};
  const double w[3] = {(*c)[0] - (*a)[0], (*c)[1] - (*a)[1], (*c)[2] - (*a)[2]};
  const double cr[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2],
                        u[0] * w[1] - u[1] * w[0]};
  const double len = sqrt(cr[0] * cr[0] + cr[1] * cr[1] + cr[2] * cr[2]);
  for (int d = 0; d < 3; d++)
    nrm[d] = cr[d] / len;
  return 0.5 * len;
}

/* n < ntri points: the triangles are clustered into n groups of nearby triangles and each group
 * gets one point. Seeds: farthest-point sampling of the triangle centroids (from triangle 0,
 * deterministic), then 6 Lloyd sweeps (each triangle to the nearest seed, each seed to its
 * group's area-weighted centroid). Each group's representative is its triangle whose centroid
 * is nearest the group's mean; the triangles are then assigned once more to the nearest
 * representative (every group keeps at least its own triangle, so none is empty). A point is the
 * group's area-weighted centroid moved onto the surface along the group's mean normal
 * (m = sum A_t n_t normalised; 8 steps x -= d(x) n), its normal that mean normal, its weight the
 * group's area (a group with |m| < area / 2, i.e. strongly curved, or a point that did not reach
 * the surface, gets its central triangle's centroid and facet normal instead). The weights sum
 * to the area exactly; the moments are second order in the group size (docs/shapes.md).
 * Cost O(n ntri) per sweep + 9 distance queries per point. */
static int mesh_sample_clustered(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  const susp_mesh *m = s->mesh;
  susp_ctx *ctx = s->ctx;
  const int ntri = susp_mesh_ntri(m);
  double *cen = NULL, *ar = NULL, *seed = NULL, *dmin = NULL, *acc = NULL;
  int *own = NULL, *rep = NULL;
  int rc = susp_calloc(ctx, 3 * (size_t)ntri, sizeof(double), &cen);
  if (!rc) rc = susp_calloc(ctx, (size_t)ntri, sizeof(double), &ar);
  if (!rc) rc = susp_calloc(ctx, (size_t)ntri, sizeof(double), &dmin);
  if (!rc) rc = susp_calloc(ctx, (size_t)ntri, sizeof(int), &own);
  if (!rc) rc = susp_calloc(ctx, 3 * (size_t)n, sizeof(double), &seed);
  if (!rc) rc = susp_calloc(ctx, 4 * (size_t)n, sizeof(double), &acc);
  if (!rc) rc = susp_calloc(ctx, (size_t)n, sizeof(int), &rep);
  if (rc) goto done;
  for (int t = 0; t < ntri; t++) {
    const double *a, *b, *c;
    double nt[3];
    ar[t] = mesh_triangle(m, t, &a, &b, &c, nt);
    for (int d = 0; d < 3; d++)
      cen[3 * t + d] = (a[d] + b[d] + c[d]) / 3.0;
  }
#define D2(p, q)                                                                                   \
  (((p)[0] - (q)[0]) * ((p)[0] - (q)[0]) + ((p)[1] - (q)[1]) * ((p)[1] - (q)[1]) +                 \
   ((p)[2] - (q)[2]) * ((p)[2] - (q)[2]))
  /* farthest-point seeds */
  for (int t = 0; t < ntri; t++)
    dmin[t] = INFINITY;
  int next = 0;
  for (int k = 0; k < n; k++) {
    memcpy(seed + 3 * k, cen + 3 * next, 3 * sizeof(double));
    int far = 0;
    for (int t = 0; t < ntri; t++) {
      dmin[t] = fmin(dmin[t], D2(cen + 3 * t, seed + 3 * k));
      if (dmin[t] > dmin[far]) far = t;
    }
    next = far;
  }
  for (int sweep = 0; sweep <= 7; sweep++) {
    const int final = sweep == 7; /* the last sweep assigns to the representatives */
    for (int t = 0; t < ntri; t++) {
      double best = INFINITY;
      for (int k = 0; k < n; k++) {
        const double d = D2(cen + 3 * t, seed + 3 * k);
        if (d < best) best = d, own[t] = k;
      }
    }
    if (final) break;
    memset(acc, 0, 4 * (size_t)n * sizeof(double));
    for (int t = 0; t < ntri; t++) {
      double *g = acc + 4 * own[t];
      for (int d = 0; d < 3; d++)
        g[d] += ar[t] * cen[3 * t + d];
      g[3] += ar[t];
    }
    for (int k = 0; k < n; k++)
      if (acc[4 * k + 3] > 0.0)
        for (int d = 0; d < 3; d++)
          seed[3 * k + d] = acc[4 * k + d] / acc[4 * k + 3];
    if (sweep == 6) { /* snap: each group's triangle nearest its mean becomes its seed */
      for (int k = 0; k < n; k++)
        rep[k] = -1;
      for (int t = 0; t < ntri; t++) {
        const int k = own[t];
        if (rep[k] < 0 || D2(cen + 3 * t, seed + 3 * k) < D2(cen + 3 * rep[k], seed + 3 * k))
          rep[k] = t;
      }
      for (int k = 0; k < n; k++) {
        if (rep[k] < 0) {
          rc = susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                                "mesh sampling: cluster %d of %d is empty", k, n);
          goto done;
        }
        memcpy(seed + 3 * k, cen + 3 * rep[k], 3 * sizeof(double));
      }
    }
  }
#undef D2
  /* per group: area, area-weighted centroid and the area-weighted normal sum m = sum A_t n_t */
  memset(acc, 0, 4 * (size_t)n * sizeof(double));
  memset(seed, 0, 3 * (size_t)n * sizeof(double));
  for (int t = 0; t < ntri; t++) {
    const double *a, *b, *c;
    double nt[3];
    (void)mesh_triangle(m, t, &a, &b, &c, nt);
    double *g = acc + 4 * own[t];
    for (int d = 0; d < 3; d++) {
      g[d] += ar[t] * cen[3 * t + d];
      seed[3 * own[t] + d] += ar[t] * nt[d];
    }
    g[3] += ar[t];
  }
  for (int k = 0; k < n; k++) {
    const double ak = acc[4 * k + 3], *mk = seed + 3 * k;
    if (!(ak > 0.0)) {
      rc = susp_error_raise(ctx, SUSP_ERR_INTERNAL, __FILE__, __LINE__, __func__,
                            "mesh sampling: point %d of %d has no area", k, n);
      goto done;
    }
    w[k] = ak;
    const double mn = sqrt(mk[0] * mk[0] + mk[1] * mk[1] + mk[2] * mk[2]);
    double *x = pts + 3 * k, *nk = nrm + 3 * k;
    int ok = mn > 0.5 * ak; /* a nearly flat group: its mean normal is well defined */
    if (ok) {
      /* the group's centroid, moved onto the surface along the mean normal (x -= d(x) n) */
      for (int d = 0; d < 3; d++) {
        x[d] = acc[4 * k + d] / ak;
        nk[d] = mk[d] / mn;
      }
      for (int it = 0; it < 8; it++) {
        const double sd = susp_mesh_signed_distance(m, x);
        for (int d = 0; d < 3; d++)
          x[d] -= sd * nk[d];
      }
      ok = fabs(susp_mesh_signed_distance(m, x)) < 1e-13 * (1.0 + susp_mesh_bounding_radius(m));
    }
    if (!ok) { /* else the central triangle's centroid and facet normal */
      const double *a, *b, *c;
      (void)mesh_triangle(m, rep[k], &a, &b, &c, nk);
      memcpy(x, cen + 3 * rep[k], 3 * sizeof(double));
    }
  }
done:
  susp_free(&cen);
  susp_free(&ar);
  susp_free(&seed);
  susp_free(&dmin);
  susp_free(&acc);
  susp_free(&own);
  susp_free(&rep);
  return rc;
}

/* n points: triangle t gets m_t = 1 + (R_t - R_{t-1}) of them, R_t = round((n - ntri) S_t / A)
 * with S_t the area of triangles 0..t (cumulative rounding: the m_t sum to n, each within one of
 * its area share). Its k x k subdivision (k = ceil(sqrt(m_t)), k^2 equal triangles, enumerated
 * strip by strip) is cut into m_t runs of consecutive sub-triangles; a point is the centroid of
 * its run (the mean of the sub-centroids: equal areas) and its weight the run's area. */
static int mesh_sample(const susp_shape *s, int n, double *pts, double *nrm, double *w) {
  const susp_mesh *m = s->mesh;
  const int ntri = susp_mesh_ntri(m);
  SUSP_CHECK(s->ctx, n >= 4, SUSP_ERR_INPUT,
             "a mesh body needs at least 4 surface points (%d asked for)", n);
  if (n < ntri) return mesh_sample_clustered(s, n, pts, nrm, w);
  const double area = susp_mesh_area(m);
  const long long extra = n - ntri;
  double cum = 0.0;
  long long r_prev = 0;
  int out = 0;
  for (int t = 0; t < ntri; t++) {
    const double *a, *b, *c;
    double nt[3];
    const double at = mesh_triangle(m, t, &a, &b, &c, nt);
    cum += at;
    long long r = t == ntri - 1 ? extra : (long long)floor((double)extra * cum / area + 0.5);
    if (r > extra) r = extra;
    if (r < r_prev) r = r_prev;
    const long long mt = 1 + r - r_prev;
    r_prev = r;
    long long k = (long long)ceil(sqrt((double)mt));
    while (k * k < mt)
      k++;
    while ((k - 1) * (k - 1) >= mt)
      k--;
    const long long K = k * k;
    /* sub-triangle q's centroid in the (b - a, c - a) coordinates, in units of 1/(3k): up
     * triangles (3i + 1, 3j + 1), down ones (3i + 2, 3j + 2), row j = 0..k-1, i = 0..k-1-j */
    long long q = 0, chunk = 0, end = K / mt;
    double su = 0.0, sv = 0.0;
    for (long long j = 0; j < k; j++)
      for (long long i = 0; i + j < k; i++)
        for (int down = 0; down < 2; down++) {
          if (down && i + j > k - 2) continue;
          su += (double)(3 * i + 1 + down);
          sv += (double)(3 * j + 1 + down);
          q++;
          if (q == end) {
            const long long begin = chunk * K / mt, size = end - begin;
            const double u = su / (3.0 * (double)k * (double)size),
                         v = sv / (3.0 * (double)k * (double)size);
            for (int d = 0; d < 3; d++) {
              pts[3 * out + d] = a[d] + u * (b[d] - a[d]) + v * (c[d] - a[d]);
              nrm[3 * out + d] = nt[d];
            }
            w[out] = at * (double)size / (double)K;
            out++;
            chunk++;
            end = (chunk + 1) * K / mt;
            su = sv = 0.0;
          }
        }
  }
  SUSP_CHECK(s->ctx, out == n, SUSP_ERR_INTERNAL, "mesh sampling made %d points, not %d", out, n);
  return SUSP_OK;
}

static double mesh_volume(const susp_shape *s) {
  return susp_mesh_volume(s->mesh);
}
static double mesh_area(const susp_shape *s) {
  return susp_mesh_area(s->mesh);
}
static double mesh_bounding_radius(const susp_shape *s) {
  return susp_mesh_bounding_radius(s->mesh);
}

static const susp_shape_ops mesh_ops = {"mesh",    mesh_signed_distance, mesh_sample, mesh_volume,
                                        mesh_area, mesh_bounding_radius};
#endif

int susp_shape_mesh(susp_ctx *ctx, const char *path, double scale, susp_shape *shape) {
  memset(shape, 0, sizeof(*shape)); /* releasing a shape whose reading failed is then safe */
#ifdef SUSP_HAVE_MESH
  susp_mesh *m = NULL;
  SUSP_CALL(ctx, susp_mesh_read(ctx, path, scale, &m));
  shape_zero(ctx, &mesh_ops, shape);
  shape->mesh = m;
  shape->param[0] = scale;
  return SUSP_OK;
#else
  (void)scale;
  SUSP_CHECK(ctx, 0, SUSP_ERR_INPUT,
             "mesh body %s: this susp was built without mesh support (SUSP_WITH_MESH off, or "
             "assimp/CGAL not found): run scripts/setup-deps.sh (libassimp-dev, libcgal-dev) "
             "and reconfigure with -DSUSP_WITH_MESH=ON",
             path ? path : "(none)");
  return SUSP_OK;
#endif
}

void susp_shape_release(susp_shape *shape) {
  if (!shape) return;
#ifdef SUSP_HAVE_MESH
  susp_mesh_destroy(shape->mesh);
#endif
  shape->mesh = NULL;
}

/* ---- dispatch ----------------------------------------------------------------------------- */

double susp_shape_signed_distance(const susp_shape *s, const double x[3]) {
  return s->ops->signed_distance(s, x);
}
int susp_shape_sample_surface(const susp_shape *s, int n, double *points, double *normals,
                              double *weights) {
  return s->ops->sample_surface(s, n, points, normals, weights);
}
double susp_shape_volume(const susp_shape *s) {
  return s->ops->volume(s);
}
double susp_shape_area(const susp_shape *s) {
  return s->ops->area(s);
}
double susp_shape_bounding_radius(const susp_shape *s) {
  return s->ops->bounding_radius(s);
}
