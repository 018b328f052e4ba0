/* The backend registry: THE list of backends (SUSP_BACKEND_LIST below) and what reads it.
 *
 * Why this file is separate from backend.c: susp_common is a static library linked before the
 * backend libraries, and common/ never includes a backend header. This file is therefore NOT
 * part of susp_common; it is compiled into its own small library, susp_registry (and, with the
 * test-only toy backend, susp_registry_test), which links the backend libraries and is linked
 * after them. The getters named by the list are declared here from the list itself (no
 * backend header), and a row whose `built` macro is not defined to 1 by the backend's library
 * (SUSP_HAVE_FCM from susp_fcm, SUSP_HAVE_GMLS_STOKES from the GMLS Stokes backend, ...) gets
 * a NULL getter at compile time, so nothing refers to code that is not there.
 *
 * Everything that enumerates backends reads this list: scene.backend's choices (`susp help
 * scene.backend`), `auto`, `susp version`, the option tables that exist, the conformance
 * suite (tests/conformance), and CMake (cmake/backends.cmake parses the rows to register one
 * conformance test per row and to print the list at configure time).
 *
 * To add a backend: one X(...) row here, and its library linked into susp_registry
 * (cmake/backends.cmake). docs/architecture.md has the recipe.
 */
#include <stdio.h>
#include <string.h>

#include "backend.h"
#include "scene.h"

/* ---- documented single-sphere values (checked by tests/conformance for every row) ----------- */

/* self: no hydrodynamic interaction, so exactly Stokes drag 6 pi mu a and rotation 8 pi mu a^3
 * whatever the domain (backend.c). */
static const susp_backend_doc doc_self = {
    {20, 20, 20},
    {16, 16, 16},
    {7.3, 11.1, 4.2},
    0,
    2,
    1.0,
    1.0,
    1e-14,
    1e-14,
    "common/backend.c: V = F / (6 pi mu a), Omega = T / (8 pi mu a^3) exactly",
    NULL,
    NULL,
    0.0};

/* FCM, periodic box a/L = 0.1: the Gaussian lattice sum in closed form,
 * 6 pi mu a V / F = 1 - 2.837297 (a/L) + 4 (a/L)^3 (Hasimoto 1959 to O(a/L), the Gaussian's own
 * (a/L)^3 term) and 8 pi mu a^3 Omega / T = 1 - (4 pi / 3) (a/L)^3, derived and validated in
 * tests/validation/test_fcm_periodic_self.c; at the default a/h = 3 the solver is within 3e-7
 * of exact FCM (docs/accuracy_cost_fcm_periodic.md) and the constant carries 7 digits, so
 * 1e-5. The mobility is J^T L^-1 J with interpolation the adjoint of spreading: symmetric to
 * round-off (tests/validation/test_fcm_symmetry.c), 1e-10 allowed for FFT round-off. */
static const susp_backend_doc doc_fcm_periodic = {
    {10, 10, 10},
    {10, 10, 10},
    {3.7, 6.23, 1.71},
    0,
    2,
    1.0 - 2.837297 * 0.1 + 4.0 * 0.001,
    1.0 - 4.0 * 3.14159265358979323846 / 3.0 * 0.001,
    1e-5,
    1e-10,
    "tests/validation/test_fcm_periodic_self.c (lattice sum, Hasimoto 1959); "
    "docs/accuracy_cost_fcm_periodic.md",
    NULL,
    NULL,
    0.0};

/* FCM, channel H = 16a, sphere 3a from the wall y = 0: normal drag 0.64080 measured against
 * Brenner's (1961) exact 0.63727 (+0.55%) in docs/fcm_channel.md (L = 64a; L = 32a here: the
 * normal far field decays exponentially, 3e-5 apart). Rotation about x (parallel to the
 * wall): Goldman, Cox & Brenner (1967) far-field series 1 - (5/16)(a/h)^3 = 0.98843 at
 * h = 3a, whose next term is O((a/h)^6) ~ 1e-3 and the far wall 13a away adds 1e-4, so both
 * are asserted to 1% against the rigid-sphere references. Symmetry of the 3-sphere grand
 * mobility (H = 8a, L = 16a, default a/h = 3, so N_y = 39 Chebyshev points): spreading and
 * interpolation are adjoint only up to the Chebyshev quadrature of the Gaussian envelopes
 * across the channel, so the asymmetry is a discretisation error of the default grid, not
 * round-off. Measured max |M - M^T| / max |M| (this suite's case, 2026-12-17, the same on 1 and
 * 2 ranks): 4.99e-8 with the torque blocks (the dipole envelope, seed eq. 2.1.6, is narrower
 * than the monopole's), 4.0e-11 in the force-velocity block; with fcm.chebyshev_points = 41,
 * 49, 57, 65, 97 it falls spectrally, 2.8e-8, 1.3e-9, 2.9e-11, 2.4e-13, 2.2e-15 (round-off);
 * fcm.envelope_tol = 1e-12 leaves it at 4.99e-8. The tolerance 1e-7 is twice the measured value
 * at the default grid: a change that makes the discrete operators less adjoint than the
 * quadrature does fails it; a tighter one would need a finer default N_y (about 57 for 1e-10),
 * i.e. a resolution choice, not a test choice. */
static const susp_backend_doc doc_fcm_channel = {
    {32, 16, 32},
    {16, 8, 16},
    {5.3, 3.0, 7.1},
    1,
    0,
    0.63727,
    1.0 - 5.0 / 16.0 / 27.0,
    1e-2,
    1e-7,
    "docs/fcm_channel.md (Brenner 1961 normal drag at h = 3a); Goldman, Cox & Brenner 1967 "
    "(rotation near a wall); tests/validation/test_channel_sphere.c",
    NULL,
    NULL,
    0.0};

/* gmls: a sphere at the centre of a spherical container (gmls.container = sphere), a/R = 1/2
 * (domain 4^3, R = 2, a/h = 4 at 16 points per side): the exact wall-correction factor of a sphere
 * translating in a concentric spherical container (Williams 1915, Haberman & Sayre 1958; Happel &
 * Brenner 1965 sec. 4-21), 6 pi mu a V / F = 1 / K, K = (1 - l^5) / (1 - 9/4 l + 5/2 l^3 - 9/4
 * l^5 + l^6) = 7.2941 at l = 1/2, and of one rotating in a concentric shell (Lamb 1932 art. 334;
 * Happel & Brenner), 8 pi mu a^3 Omega / T = 1 - l^3 = 0.875. The single-sphere check runs with
 * gmls.enrich = stokes (gmls/enrich.c: the stencils within 3 h of the sphere carry the Stokeslet,
 * potential dipole and rotlet at its centre, the pressure fits the Stokeslet pressure): the exact
 * concentric-sphere flow is those singularities plus a degree-2 div-free field, so the enriched
 * solution is exact where the band covers the fluid (docs/accuracy_cost_gmls_stokes.md,
 * "Enrichment"); measured (2026-12-17): drag 0.13709677 (rel diff 3.4e-15), rotation 0.875
 * (1.1e-16), asserted at 1e-6 (drag: exact up to round-off, with room for other BLAS builds)
 * and 5 % (rotation, tol_single). Without the enrichment (the
 * backend's default) the drag is 0.2814 against 0.1371 (+105 %), the defect of issue 11: the
 * pressure Neumann datum at the body needs one-sided second derivatives that polynomial fits
 * cannot give next to a sphere 3 h in radius (docs/accuracy_cost_gmls_stokes.md,
 * slow.test_gmls_stokes_exact_container); without enrichment only near-body refinement converges
 * it (m = 3: -54.7 / -24.6 / -8.9 / -2.6 % at surface spacing h ... h/4, minutes per solve).
 * The small-N checks run (without enrichment) in the triply
 * periodic box (Hasimoto frame) at h = 2a/3; the mobility matrix is not symmetric by construction
 * (GMLS is not a Galerkin method): measured max |M - M^T| / max |M| = 5.8e-2 (force block
 * 1.9e-2), tolerance 0.1. */
static const susp_backend_doc doc_gmls = {
    {4, 4, 4},
    {8, 8, 8},
    {2, 2, 2},
    0,
    2,
    0.1328125 / 0.96875, /* 1 / K at l = 1/2: (1 - 9/8 + 5/16 - 9/128 + 1/64) / (1 - 1/32) */
    0.875,               /* 1 - l^3 */
    0.05,
    0.1,
    "Happel & Brenner 1965 sec. 4-21 (sphere in a spherical container); "
    "docs/accuracy_cost_gmls_stokes.md, \"Enrichment\": with gmls.enrich = stokes the exact "
    "concentric-sphere flow lies in every enriched local space (the band covers the container "
    "here), so drag and rotation are exact to round-off (measured 1e-15 at N = 12; without the "
    "enrichment the drag is off by -51 % at N = 16)",
    "gmls.container = sphere; gmls.points_per_side = 16; gmls.enrich = stokes",
    "gmls.points_per_side = 12",
    1e-6};

/* toy: free-space Rotne-Prager-Yamakawa (tests/conformance/toy_backend.c), whose self terms
 * are exactly the Stokes drag and rotation. */
static const susp_backend_doc doc_toy = {
    {20, 20, 20},
    {16, 16, 16},
    {7.3, 11.1, 4.2},
    2,
    1,
    1.0,
    1.0,
    1e-14,
    1e-14,
    "tests/conformance/toy_backend.c: RPY self mobility 1 / (6 pi mu a), 1 / (8 pi mu a^3)",
    NULL,
    NULL,
    0.0};

/* ---- THE list ---------------------------------------------------------------------------------
 * X(name, variant, domain bits, ops getter, built, options getter, options built, test only,
 *   documented values, hint when not built). `built` is a macro that the backend's library
 *   defines to 1 (or the literal 1); the two FCM rows are chosen by the scene's domain kind. */
#define SUSP_BACKEND_LIST(X)                                                                       \
  X("self", "any", SUSP_DOMAIN_BIT(SUSP_DOMAIN_PERIODIC) | SUSP_DOMAIN_BIT(SUSP_DOMAIN_CHANNEL),   \
    susp_backend_self, 1, registry_no_options, 1, 0, &doc_self, "")                                \
  /* FCM: one table per domain kind (fcm/periodic/, fcm/channel/) */                               \
  X("fcm", "periodic", SUSP_DOMAIN_BIT(SUSP_DOMAIN_PERIODIC), fcm_backend_periodic, SUSP_HAVE_FCM, \
    fcm_option_table, SUSP_HAVE_FCM, 0, &doc_fcm_periodic,                                         \
    "rebuild with FFTW3 (and its MPI library) installed (scripts/setup-deps.sh)")                  \
  X("fcm", "channel", SUSP_DOMAIN_BIT(SUSP_DOMAIN_CHANNEL), fcm_backend_channel, SUSP_HAVE_FCM,    \
    fcm_option_table, SUSP_HAVE_FCM, 0, &doc_fcm_channel,                                          \
    "rebuild with FFTW3 (and its MPI library) installed (scripts/setup-deps.sh)")                  \
  X("gmls", "any", SUSP_DOMAIN_BIT(SUSP_DOMAIN_PERIODIC) | SUSP_DOMAIN_BIT(SUSP_DOMAIN_CHANNEL),   \
    gmls_stokes_backend, SUSP_HAVE_GMLS_STOKES, gmls_option_table, SUSP_HAVE_GMLS, 0, &doc_gmls,   \
    "rebuild with -DSUSP_WITH_GMLS=ON and SuiteSparse (UMFPACK) installed "                        \
    "(scripts/setup-deps.sh)")                                                                     \
  X("toy", "any", SUSP_DOMAIN_BIT(SUSP_DOMAIN_PERIODIC), susp_test_toy_backend,                    \
    SUSP_TEST_TOY_BACKEND, registry_no_options, 1, 1, &doc_toy,                                    \
    "test-only: built into susp_registry_test when CMake has -DSUSP_TEST_TOY_BACKEND=ON")

/* SUSP_ENABLED(M): 1 if the macro M is defined to 1, else 0, usable inside the list's
 * expansion where #ifdef is not (the IS_ENABLED idiom of the Linux kernel: only a macro defined
 * as 1 pastes into SUSP_ENABLED_TAKE_1, which inserts the extra argument that moves 1 into
 * second place). */
#define SUSP_ENABLED_TAKE_1 0,
#define SUSP_ENABLED(M) SUSP_ENABLED_A_(M)
#define SUSP_ENABLED_A_(value) SUSP_ENABLED_B_(SUSP_ENABLED_TAKE_##value)
#define SUSP_ENABLED_B_(arg) SUSP_ENABLED_C_(arg 1, 0, 0)
#define SUSP_ENABLED_C_(ignored, value, ...) value

/* The rows without an option table point here (defined before the declarations below, so
 * their redeclaration keeps its internal linkage). */
static const susp_opt_table *registry_no_options(void) {
  return NULL;
}

/* Declarations of every getter the list names (a name that is not built is never referred
 * to: its row folds to NULL at compile time). */
#define SUSP_REGISTRY_DECLARE_(name, variant, domains, ops, built, options, options_built,         \
                               test_only, doc, hint)                                               \
  const susp_backend_ops *ops(void);                                                               \
  const susp_opt_table *options(void);
SUSP_BACKEND_LIST(SUSP_REGISTRY_DECLARE_)
#undef SUSP_REGISTRY_DECLARE_

#define SUSP_REGISTRY_ROW_(name, variant, domains, ops, built, options, options_built, test_only,  \
                           doc, hint)                                                              \
  {name,                                                                                           \
   variant,                                                                                        \
   domains,                                                                                        \
   SUSP_ENABLED(built) ? ops : NULL,                                                               \
   SUSP_ENABLED(options_built) ? options : NULL,                                                   \
   hint,                                                                                           \
   test_only,                                                                                      \
   doc},
static const susp_backend_entry registry_rows[] = {SUSP_BACKEND_LIST(SUSP_REGISTRY_ROW_)};
#undef SUSP_REGISTRY_ROW_
enum { REGISTRY_NROWS = sizeof registry_rows / sizeof registry_rows[0] };

/* "auto|self|fcm|fcm|gmls|toy": a name with two rows appears twice, which the option parser
 * accepts (the first match) and `susp help` prints once. */
#define SUSP_REGISTRY_CHOICE_(name, variant, domains, ops, built, options, options_built,          \
                              test_only, doc, hint)                                                \
  "|" name
static const char registry_choices[] = "auto" SUSP_BACKEND_LIST(SUSP_REGISTRY_CHOICE_);
#undef SUSP_REGISTRY_CHOICE_

static const susp_opt_def registry_defs[] = {
    {"scene.backend", SUSP_OPT_CHOICE, "auto", 0, 0, registry_choices, 0,
     "solver backend (`susp version` lists the built ones); auto: GMLS for non-sphere bodies or a "
     "curved container, else the one `susp plan` predicts meets scene.tolerance most cheaply "
     "(docs/cross_validation.md), else the free-draining self backend"},
    {NULL, SUSP_OPT_BOOL, NULL, 0, 0, NULL, 0, NULL}};
static const susp_opt_table registry_table = {"scene", registry_defs};

int susp_backend_registry(const susp_backend_entry **rows) {
  *rows = registry_rows;
  return REGISTRY_NROWS;
}

const char *susp_backend_choices(void) {
  return registry_choices;
}

const susp_opt_table *susp_backend_option_table(void) {
  return &registry_table;
}

/* 1 if an earlier row than r has the same name and satisfies `built` likewise. */
static int registry_seen(int r, int built_only) {
  for (int q = 0; q < r; q++)
    if (strcmp(registry_rows[q].name, registry_rows[r].name) == 0 &&
        (!built_only || registry_rows[q].ops))
      return 1;
  return 0;
}

void susp_backend_built_names(char *buf, int len) {
  int w = 0;
  buf[0] = '\0';
  for (int r = 0; r < REGISTRY_NROWS; r++)
    if (registry_rows[r].ops && !registry_seen(r, 1) && w < len)
      w += snprintf(buf + w, (size_t)(len - w), "%s%s", w ? " " : "", registry_rows[r].name);
}

int susp_backend_all_option_tables(const susp_opt_table **tables, int cap) {
  const susp_opt_table *const *common = NULL;
  const int ncommon = susp_scene_option_tables(&common);
  int n = 0;
  for (int i = 0; i < ncommon && n < cap; i++)
    tables[n++] = common[i];
  if (n < cap) tables[n++] = &registry_table;
  for (int r = 0; r < REGISTRY_NROWS; r++) {
    const susp_opt_table *t = registry_rows[r].options ? registry_rows[r].options() : NULL;
    int dup = t == NULL;
    for (int i = 0; i < n && !dup; i++)
      dup = tables[i] == t;
    if (!dup && n < cap) tables[n++] = t;
  }
  return n;
}

/* The row of `name` serving `kind`; *named = 1 if any row has that name. */
static const susp_backend_entry *registry_find(const char *name, susp_domain_kind kind,
                                               int *named) {
  *named = 0;
  for (int r = 0; r < REGISTRY_NROWS; r++) {
    if (strcmp(registry_rows[r].name, name) != 0) continue;
    *named = 1;
    if (registry_rows[r].domains & SUSP_DOMAIN_BIT(kind)) return &registry_rows[r];
  }
  return NULL;
}

int susp_backend_select(susp_ctx *ctx, const susp_options *opts, susp_scene *scene,
                        const susp_backend_entry **out) {
  *out = NULL;
  const char *want = susp_options_get_choice_word(opts, "scene.backend");
  const susp_domain_kind kind = scene->domain.kind;
  const char *where = kind == SUSP_DOMAIN_CHANNEL ? "channel" : "box";
  int named = 0;
  if (strcmp(want, "auto") == 0 && scene->backend[0]) {
    /* the caller chose already (app/plan.c: by accuracy and cost) and wrote the reason */
    want = scene->backend;
  } else if (strcmp(want, "auto") == 0) {
    /* GMLS for non-spherical particles or complex domains; every particle is a sphere and
     * every domain a box or channel so far, so FCM when it is built, else self. */
    const susp_backend_entry *fcm = registry_find("fcm", kind, &named);
    const int use_fcm = fcm && fcm->ops;
    want = use_fcm ? "fcm" : "self";
    snprintf(scene->backend_reason, sizeof scene->backend_reason,
             use_fcm
                 ? "auto: spheres in a %s, so FCM"
                 : "auto: FCM is not built, so the free-draining self backend (spheres in a %s)",
             where);
    susp_log_info(ctx, "%s", scene->backend_reason);
  }
  const susp_backend_entry *row = registry_find(want, kind, &named);
  char built[128];
  susp_backend_built_names(built, sizeof built);
  if (!named)
    return susp_options_error(opts, "scene.backend", "there is no backend '%s' (built: %s)", want,
                              built);
  if (!row)
    return susp_options_error(opts, "scene.backend", "the %s backend does not serve a %s", want,
                              kind == SUSP_DOMAIN_CHANNEL ? "channel" : "periodic box");
  if (!row->ops) {
    const int rc = susp_options_error(
        opts, "scene.backend", "the %s backend is not built in this susp (built: %s)", want, built);
    susp_error_hint(ctx, "%s", row->enable_hint);
    return rc;
  }
  snprintf(scene->backend, sizeof scene->backend, "%s", row->name);
  *out = row;
  return SUSP_OK;
}
