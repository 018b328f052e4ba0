/* GMLS options: the table the app registers (keys gmls.*) and the translation into
 * gmls_params. */
#include "gmls.h"

static const susp_opt_def gmls_defs[] = {
    {"gmls.order", SUSP_OPT_INT, "2", 1, 6, NULL, 0,
     "polynomial degree m of the GMLS basis (div-free: 1..4, staggered: 1..5)"},
    {"gmls.kernel", SUSP_OPT_CHOICE, "power", 0, 0, "power|wendland", 0,
     "weight kernel: (1 - r/eps)^p (power) or Wendland C2 (1 - r/eps)^4 (1 + 4 r/eps)"},
    {"gmls.kernel_power", SUSP_OPT_INT, "2", 0, 16, NULL, 0, "exponent p of the power kernel"},
    {"gmls.support", SUSP_OPT_CHOICE, "count", 0, 0, "count|spacing", 0,
     "support radius from the k nearest sources (count) or the local spacing (spacing)"},
    {"gmls.neighbors", SUSP_OPT_INT, "0", 0, 100000, NULL, 0,
     "neighbour count k for gmls.support = count; 0: about 2.7 x the basis size (27/52/95 "
     "for 3D m = 2/3/4)"},
    {"gmls.support_multiplier", SUSP_OPT_REAL, "1.05", 1e-3, 100.0, NULL, 0,
     "eps = multiplier x (distance to the k-th source, > 1; or nearest spacing)"},
    {"gmls.max_condition", SUSP_OPT_REAL, "1e12", 1.0, 1e16, NULL, 0,
     "largest accepted condition estimate of a local problem (larger: an error naming it)"},
    {"gmls.staggered_form", SUSP_OPT_CHOICE, "gradient", 0, 0, "gradient|vector", 0,
     "edge-flux reconstruction of the staggered Laplacian: p = grad q (full rank) or a full "
     "degree-m vector field (pivoted QR); same divergence weights, gradient is cheaper"},
    {NULL, SUSP_OPT_BOOL, NULL, 0, 0, NULL, 0, NULL}};

static const susp_opt_table gmls_table = {"gmls", gmls_defs};

const susp_opt_table *gmls_option_table(void) {
  return &gmls_table;
}

int gmls_params_from_options(const susp_options *opts, int dim, gmls_basis basis, gmls_params *p) {
  susp_ctx *ctx = susp_options_ctx(opts);
  if (basis == GMLS_BASIS_STAGGERED && susp_options_get_choice(opts, "gmls.staggered_form") == 1)
    basis = GMLS_BASIS_STAGGERED_VECTOR;
  const int m = (int)susp_options_get_int(opts, "gmls.order");
  const int mmax = basis == GMLS_BASIS_DIVFREE                                               ? 4
                   : (basis == GMLS_BASIS_STAGGERED || basis == GMLS_BASIS_STAGGERED_VECTOR) ? 5
                                                                                             : 6;
  if (m > mmax)
    return susp_options_error(opts, "gmls.order", "gmls.order = %d: the %s basis has m <= %d", m,
                              gmls_basis_name(basis), mmax);
  SUSP_CALL(ctx, gmls_params_default(dim, basis, m, p));
  p->kernel =
      susp_options_get_choice(opts, "gmls.kernel") == 1 ? GMLS_KERNEL_WENDLAND : GMLS_KERNEL_POWER;
  p->kernel_power = (int)susp_options_get_int(opts, "gmls.kernel_power");
  p->support = susp_options_get_choice(opts, "gmls.support") == 1 ? GMLS_SUPPORT_SPACING
                                                                  : GMLS_SUPPORT_COUNT;
  const long k = susp_options_get_int(opts, "gmls.neighbors");
  if (k > 0) p->k = (int)k;
  p->mult = susp_options_get_real(opts, "gmls.support_multiplier");
  if (p->support == GMLS_SUPPORT_COUNT && p->mult <= 1.0)
    return susp_options_error(opts, "gmls.support_multiplier",
                              "gmls.support_multiplier = %g must exceed 1 with support = count",
                              p->mult);
  p->max_cond = susp_options_get_real(opts, "gmls.max_condition");
  return SUSP_OK;
}
