/* Internals of the two-sphere resistance module (fcm/resistance*.c only). */
#ifndef SUSP_FCM_RESISTANCE_IMPL_H
#define SUSP_FCM_RESISTANCE_IMPL_H

#include "resistance.h"

/* Which recurrence array a family's f_k come from (docs/resistance.md, "Recurrences"). */
typedef enum res_source {
  RES_SRC_AXI1, /* axisymmetric P (JO84 eq. 3.6-3.7), initial P100 = V100 = 1 (X^A) */
  RES_SRC_AXI2, /* axisymmetric P, initial P200 = V200 = 1 (Jeffrey 1992, X^M) */
  RES_SRC_ROT,  /* rotation about the axis, Q only (JO84 sec. 4, X^C) */
  RES_SRC_TRA,  /* transverse P, V, Q (JO84 sec. 5), initial P100 = V100 = 1 (Y^A) */
  RES_SRC_TRC,  /* transverse, initial Q100 = 1 (Y^C) */
  RES_SRC_TRM,  /* transverse, initial P200 = V200 = 1 (Jeffrey 1992, Y^M) */
  RES_SRC_ZM,   /* azimuthal order m = 2, initial P200 = V200 = 1 (Jeffrey 1992, Z^M) */
  RES_SRC_NONE,
  RES_NSRC = RES_SRC_NONE
} res_source;

/* f_k = scale 2^k sum_q X_{n,(k-q),q} lambda^(q + shift*(k mod 2)), X = P or Q of `src`. */
typedef struct res_family_spec {
  res_source src;
  int n;     /* degree read out: 1 (force, torque) or 2 (stresslet) */
  int use_q; /* read Q instead of P */
  double scale;
  int shift;
  int par11;     /* parity of k in member 11 (member 12 has the other) */
  double pref12; /* member 12 = pref12 (1+lambda)^-e12 * sum */
  int e12;
} res_family_spec;

const res_family_spec *res_family_spec_get(susp_res_family f);

/* Prefactor of member 11 (1) or 12 at size ratio lambda. */
double res_member_pref(susp_res_family f, int m12, double lambda);

/* Bracket singular coefficients (without prefactor) of member 11 or 12 at lambda. */
void res_bracket_singular(susp_res_family f, int m12, double lambda, double h[3]);

/* The polynomial X_{n,(k-q),q}, q = 0..k, for a family (NULL when unavailable). */
const long double *res_twin_poly(const susp_res_twin *twin, susp_res_family f, int k);

/* Regularised sum of one member: pref [A(y; h) + sum_m r_m y^m], r over the member parity. */
double res_bracket_model(int parity, const double h[3], double y);
double res_model_coeff(int parity, const double h[3], int m);
double res_model_const(int parity, const double h[3]);

/* Orthonormal basis t_a (a = 0..4) of symmetric traceless tensors (Frobenius norm 1):
 * (xy, xz, yz, (xx - yy)/sqrt2, (2zz - xx - yy)/sqrt6); the stresslet and strain components
 * of the 22 x 22 matrices are coefficients in it. */
void res_strain_basis(int a, double t[3][3]);

#endif
