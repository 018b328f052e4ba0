/* susp resistance --lambda L (--gap XI | --gaps XI1,XI2,...) [--terms K] [--cutoff XC]: exact
 * two-sphere resistance functions (regularised twin-multipole sums), their lubrication
 * asymptotics and order-one constants, the seed's 11-term far-field series ("far"), the FCM
 * two-body functions (Gaussian closed forms, with stresslets) and the lubrication correction
 * taper(xi) (exact - FCM) of seed eq. 6.2.7, as JSON with keys like X11A, Y12B, Z11M
 * (docs/resistance.md).
 *
 * lambda = a2/a1 is accepted in [0.25, 4] only: the functions are validated for lambda in
 * [0.25, 1] (docs/resistance.md: Jeffery X^C at 0.25..1, positive definiteness at 0.25..1,
 * seed tables at 0.5 and 1), and lambda > 1 is the same pair with the spheres exchanged,
 * f_22(lambda) = f_11(1/lambda), f_21(lambda) = f_12(1/lambda) (docs/resistance.md
 * "Conventions"; tests/validation/test_resistance_exact.c test_symmetry to 1e-12,
 * tests/cli/resistance_symmetry.sh through this command), so [1, 4] is [0.25, 1] relabelled.
 * Outside it the sums still return numbers, but unvalidated and, below 0.25, unphysical
 * (Y22C < 0 at lambda = 0.1). */
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "commands.h"
#include "error.h"
#include "resistance.h"

/* The validated size ratios (see the top of this file). */
#define RES_LAMBDA_MIN 0.25
#define RES_LAMBDA_MAX 4.0
/* Twin-multipole terms: the bounds susp_res_twin_create accepts. */
enum { RES_TERMS_MIN = 12, RES_TERMS_MAX = 600 };

static const char res_usage[] =
    "usage: susp resistance --lambda L (--gap XI | --gaps XI1,XI2,...) [--terms K] [--cutoff XC]\n"
    "  --lambda L   size ratio a2/a1 in [0.25, 4] (lambda > 1: spheres 1 and 2 exchanged)\n"
    "  --gap XI     gap xi = (r - a1 - a2)/((a1 + a2)/2) > 0; --gaps: a comma-separated list\n"
    "  --terms K    twin-multipole terms, an integer in [12, 600] (default 200)\n"
    "  --cutoff XC  gap where the lubrication correction is tapered off (default 0.8)\n"
    "Prints JSON: exact, asymptotic, far, fcm and correction values (docs/resistance.md).\n";

typedef struct res_args {
  double lambda, gap, cutoff;
  int terms, ngaps; /* ngaps > 0: the --gaps list (then gap is unused) */
  double *gaps;     /* [ngaps], owned */
} res_args;

static int res_parse_gaps(susp_ctx *ctx, const char *list, res_args *a) {
  const char *c = list;
  size_t cap = 1;
  for (const char *k = list; *k; k++)
    cap += *k == ',';
  susp_free(&a->gaps);
  SUSP_CALL(ctx, susp_calloc(ctx, cap, sizeof(double), &a->gaps));
  a->ngaps = 0;
  while (*c) {
    char *end = NULL;
    double v = strtod(c, &end);
    SUSP_CHECK(ctx, end != c && (*end == ',' || *end == '\0') && v > 0.0 && isfinite(v),
               SUSP_ERR_INPUT, "--gaps must be a comma-separated list of positive numbers: '%s'",
               list);
    a->gaps[a->ngaps++] = v;
    c = *end ? end + 1 : end;
  }
  SUSP_CHECK(ctx, a->ngaps > 0, SUSP_ERR_INPUT, "--gaps is empty");
  return SUSP_OK;
}

/* 1 if argv asks for help (then nothing else is parsed). */
static int res_wants_help(int argc, char **argv) {
  for (int i = 1; i < argc; i++)
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) return 1;
  return 0;
}

static int res_parse(susp_ctx *ctx, int argc, char **argv, res_args *a) {
  a->lambda = NAN, a->gap = NAN, a->terms = 200, a->cutoff = 0.8, a->ngaps = 0;
  for (int i = 1; i < argc; i++) {
    SUSP_CHECK(ctx, i + 1 < argc, SUSP_ERR_INPUT, "option %s needs a value", argv[i]);
    if (!strcmp(argv[i], "--gaps")) {
      SUSP_CALL(ctx, res_parse_gaps(ctx, argv[i + 1], a));
      i++;
      continue;
    }
    char *end = NULL;
    double v = strtod(argv[i + 1], &end);
    SUSP_CHECK(ctx, end != argv[i + 1] && *end == '\0' && isfinite(v), SUSP_ERR_INPUT,
               "bad number '%s' for %s (a finite number is needed)", argv[i + 1], argv[i]);
    if (!strcmp(argv[i], "--lambda"))
      a->lambda = v;
    else if (!strcmp(argv[i], "--gap"))
      a->gap = v;
    else if (!strcmp(argv[i], "--cutoff"))
      a->cutoff = v;
    else if (!strcmp(argv[i], "--terms")) {
      SUSP_CHECK(ctx, v == floor(v) && v >= RES_TERMS_MIN && v <= RES_TERMS_MAX, SUSP_ERR_INPUT,
                 "--terms %s: expected a whole number in [%d, %d]", argv[i + 1], RES_TERMS_MIN,
                 RES_TERMS_MAX);
      a->terms = (int)v;
    } else
      SUSP_CHECK(ctx, 0, SUSP_ERR_INPUT, "unknown option %s", argv[i]);
    i++;
  }
  SUSP_CHECK(ctx, !isnan(a->lambda), SUSP_ERR_INPUT, "--lambda must be given");
  SUSP_CHECK(ctx, a->lambda >= RES_LAMBDA_MIN && a->lambda <= RES_LAMBDA_MAX, SUSP_ERR_INPUT,
             "--lambda %g is outside the validated range [%g, %g] (lambda > 1 is the pair with "
             "spheres 1 and 2 exchanged: f_22(lambda) = f_11(1/lambda))",
             a->lambda, RES_LAMBDA_MIN, RES_LAMBDA_MAX);
  SUSP_CHECK(ctx, a->ngaps > 0 || a->gap > 0.0, SUSP_ERR_INPUT, "--gap must be given and positive");
  SUSP_CHECK(ctx, a->cutoff > 0.0, SUSP_ERR_INPUT, "--cutoff must be positive");
  return SUSP_OK;
}

static json_t *res_json(const susp_res_values *v) {
  json_t *o = json_object();
  for (int f = 0; f < SUSP_RES_NFAMILY; f++)
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      char key[8];
      susp_res_key((susp_res_family)f, m, key);
      json_object_set_new(o, key, v->avail[f] ? json_real(v->v[f][m]) : json_null());
    }
  return o;
}

/* Values at one gap: exact, asymptotic, far-field series, FCM, correction. */
static int res_point(susp_ctx *ctx, const susp_res_twin *tw, const susp_res_pair *p,
                     const res_args *a, double gap, json_t *o) {
  susp_res_values ex, as, fa, fc, co;
  SUSP_CALL(ctx, susp_res_pair_series(ctx, p, gap, 0, &ex));
  SUSP_CALL(ctx, susp_res_pair_asymptotic(ctx, p, gap, &as));
  SUSP_CALL(ctx, susp_res_fcm(ctx, a->lambda, gap, 1, &fc));
  double w = susp_res_taper(gap, a->cutoff);
  for (int f = 0; f < SUSP_RES_NFAMILY; f++) {
    co.avail[f] = ex.avail[f] && fc.avail[f];
    fa.avail[f] = ex.avail[f];
    for (int m = 0; m < SUSP_RES_NMEMBER; m++) {
      co.v[f][m] = w * (ex.v[f][m] - fc.v[f][m]);
      fa.v[f][m] = susp_res_far_series(tw, (susp_res_family)f, m, a->lambda, gap, 10);
    }
  }
  json_object_set_new(o, "gap", json_real(gap));
  json_object_set_new(o, "exact", res_json(&ex));
  json_object_set_new(o, "asymptotic", res_json(&as));
  json_object_set_new(o, "far", res_json(&fa));
  json_object_set_new(o, "fcm", res_json(&fc));
  json_object_set_new(o, "correction", res_json(&co));
  return SUSP_OK;
}

static int res_run(susp_ctx *ctx, const res_args *a) {
  susp_res_twin *tw = NULL;
  susp_res_pair *p = NULL;
  SUSP_CALL(ctx, susp_res_twin_create(ctx, a->terms, &tw));
  int rc = susp_res_pair_create(ctx, tw, a->lambda, &p);
  json_t *o = json_object();
  if (!rc) {
    susp_res_values cs;
    susp_res_pair_constants(p, &cs);
    json_object_set_new(o, "lambda", json_real(a->lambda));
    json_object_set_new(o, "terms", json_integer(a->terms));
    json_object_set_new(o, "cutoff", json_real(a->cutoff));
    json_object_set_new(o, "constants", res_json(&cs));
    if (a->ngaps == 0) {
      rc = res_point(ctx, tw, p, a, a->gap, o);
    } else {
      json_t *pts = json_array();
      for (int i = 0; i < a->ngaps && !rc; i++) {
        json_t *pt = json_object();
        rc = res_point(ctx, tw, p, a, a->gaps[i], pt);
        json_array_append_new(pts, pt);
      }
      json_object_set_new(o, "points", pts);
    }
  }
  if (!rc && susp_ctx_rank(ctx) == 0) {
    json_dumpf(o, stdout, JSON_INDENT(1) | JSON_REAL_PRECISION(12) | JSON_PRESERVE_ORDER);
    printf("\n");
  }
  json_decref(o);
  susp_res_pair_destroy(&p);
  susp_res_twin_destroy(&tw);
  return rc;
}

int susp_cmd_resistance(susp_ctx *ctx, int argc, char **argv) {
  if (res_wants_help(argc, argv)) {
    if (susp_ctx_rank(ctx) == 0) fputs(res_usage, stdout);
    return 0;
  }
  res_args a = {.gaps = NULL};
  if (res_parse(ctx, argc, argv, &a)) {
    susp_free(&a.gaps);
    susp_error_hint(ctx, "usage: susp resistance --lambda L (--gap XI | --gaps XI1,XI2,...) "
                         "[--terms K] [--cutoff XC]; 'susp resistance --help' explains them");
    return susp_app_fail(ctx);
  }
  int rc = res_run(ctx, &a);
  susp_free(&a.gaps);
  if (rc) return susp_app_fail(ctx);
  return 0;
}
