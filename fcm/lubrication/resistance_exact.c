/* Exact two-sphere resistance functions for one size ratio: regularised twin-multipole sums
 * (Jeffrey & Onishi 1984 eq. 3.17 and its analogues) and lubrication asymptotics. */
#include <math.h>
#include <stdio.h>

#include "error.h"
#include "resistance_impl.h"

/* Series sources (docs/resistance.md table "Recurrences"); prefactors of member 12 as in
 * JO84 / Jeffrey (1992) with the sign corrections of METHOD.md sec. 4 (X^C 12 negative,
 * Y^C 12 positive, Y^B 12 negative); Z^M 12 with +8 for our sign of the m = 2 numbers. */
static const res_family_spec res_specs[SUSP_RES_NFAMILY] = {
    [SUSP_RES_XA] = {RES_SRC_AXI1, 1, 0, 1.0, 0, 0, -2.0, 1},
    [SUSP_RES_YA] = {RES_SRC_TRA, 1, 0, 1.0, 0, 0, -2.0, 1},
    [SUSP_RES_YB] = {RES_SRC_TRA, 1, 1, 2.0, 0, 1, -4.0, 2},
    [SUSP_RES_XC] = {RES_SRC_ROT, 1, 1, 1.0, 1, 0, -8.0, 3},
    [SUSP_RES_YC] = {RES_SRC_TRC, 1, 1, 1.0, 1, 0, 8.0, 3},
    [SUSP_RES_XG] = {RES_SRC_AXI1, 2, 0, 0.75, 0, 1, -4.0, 2},
    [SUSP_RES_YG] = {RES_SRC_TRA, 2, 0, 0.75, 0, 1, -4.0, 2},
    [SUSP_RES_YH] = {RES_SRC_TRC, 2, 0, -0.375, 1, 0, 8.0, 3},
    [SUSP_RES_XM] = {RES_SRC_AXI2, 2, 0, 1.0, 1, 0, 8.0, 3},
    [SUSP_RES_YM] = {RES_SRC_TRM, 2, 0, 1.0, 1, 0, 8.0, 3},
    [SUSP_RES_ZM] = {RES_SRC_ZM, 2, 0, 1.0, 1, 0, 8.0, 3},
};

static const char *const res_names[SUSP_RES_NFAMILY] = {"XA", "YA", "YB", "XC", "YC", "XG",
                                                        "YG", "YH", "XM", "YM", "ZM"};

const res_family_spec *res_family_spec_get(susp_res_family f) {
  return &res_specs[f];
}
const char *susp_res_family_name(susp_res_family f) {
  return res_names[f];
}

void susp_res_key(susp_res_family f, int member, char key[8]) {
  static const char *const mem[4] = {"11", "12", "21", "22"};
  snprintf(key, 8, "%c%s%c", res_names[f][0], mem[member], res_names[f][1]);
}

double res_member_pref(susp_res_family f, int m12, double lambda) {
  if (!m12) return 1.0;
  return res_specs[f].pref12 / pow(1.0 + lambda, res_specs[f].e12);
}

/* Singular coefficients of the brackets, JO84 eqs. 3.17-3.19, 5.x, 7.x, Jeffrey (1992), in the
 * Jeffrey-Onishi normalisation (seed App. A.2 times 3/2 for B and G; X^M g5 with the factor
 * lambda of METHOD.md sec. 4). l = lambda, d^k = (1 + l)^k. */
static void res_sing_a(susp_res_family f, double l, double h[3]) {
  double d = 1.0 + l, d2 = d * d, d3 = d2 * d;
  switch (f) {
  case SUSP_RES_XA:
    h[0] = 2 * l * l / d3;
    h[1] = l * (1 + 7 * l + l * l) / (5 * d3);
    h[2] = (1 + 18 * l - 29 * l * l + 18 * l * l * l + l * l * l * l) / (42 * d3);
    break;
  case SUSP_RES_YA:
    h[1] = 4 * l * (2 + l + 2 * l * l) / (15 * d3);
    h[2] = 2 * (16 - 45 * l + 58 * l * l - 45 * l * l * l + 16 * l * l * l * l) / (375 * d3);
    break;
  case SUSP_RES_YB:
    h[1] = -l * (4 + l) / (5 * d2);
    h[2] = -(32 - 33 * l + 83 * l * l + 43 * l * l * l) / (250 * d2);
    break;
  case SUSP_RES_XG:
    h[0] = 3 * l * l / d3;
    h[1] = 3 * l * (1 + 12 * l - 4 * l * l) / (10 * d3);
    h[2] = (5 + 181 * l - 453 * l * l + 566 * l * l * l - 65 * l * l * l * l) / (140 * d3);
    break;
  case SUSP_RES_YG:
    h[1] = l * (4 - l + 7 * l * l) / (10 * d3);
    h[2] = (32 - 179 * l + 532 * l * l - 356 * l * l * l + 221 * l * l * l * l) / (500 * d3);
    break;
  default:
    break;
  }
}

void res_bracket_singular(susp_res_family f, int m12, double l, double h[3]) {
  double d = 1.0 + l, d2 = d * d, d3 = d2 * d, d4 = d3 * d;
  h[0] = h[1] = h[2] = 0.0;
  switch (f) {
  case SUSP_RES_XA:
  case SUSP_RES_YA:
  case SUSP_RES_YB:
  case SUSP_RES_XG:
  case SUSP_RES_YG:
    res_sing_a(f, l, h); /* member 12 has the same bracket (JO84 eq. 3.18, 5.x) */
    break;
  case SUSP_RES_XC: /* JO84 sec. 7: X11C = ... - l^2/(4(1+l)) xi log; X12C = 2l^2/(1+l)^4 */
    h[2] = m12 ? (2 * l * l / d4) / res_member_pref(f, 1, l) : -l * l / (4 * d);
    break;
  case SUSP_RES_YC:
    if (!m12) {
      h[1] = 2 * l / (5 * d);
      h[2] = (8 + 6 * l + 33 * l * l) / (125 * d);
    } else {
      double p = res_member_pref(f, 1, l);
      h[1] = 4 * l * l / (5 * d4) / p;
      h[2] = 2 * l * (43 - 24 * l + 43 * l * l) / (125 * d4) / p;
    }
    break;
  case SUSP_RES_YH:
    if (!m12) {
      h[1] = l * (2 - l) / (10 * d2);
      h[2] = (16 - 61 * l + 180 * l * l + 2 * l * l * l) / (500 * d2);
    } else {
      h[1] = l * l * (1 + 7 * l) / (20 * d2);
      h[2] = l * (43 + 147 * l - 185 * l * l + 221 * l * l * l) / (1000 * d2);
    }
    break;
  case SUSP_RES_XM:
    if (!m12) {
      h[0] = 6 * l * l / (5 * d3);
      h[1] = 3 * l * (1 + 17 * l - 9 * l * l) / (25 * d3);
      h[2] = (5 + 272 * l - 831 * l * l + 1322 * l * l * l - 415 * l * l * l * l) / (350 * d3);
    } else {
      h[0] = 6 * l * l * l / (5 * d3);
      h[1] = -3 * l * l * (4 - 17 * l + 4 * l * l) / (25 * d3);
      h[2] = -l * (65 - 832 * l + 1041 * l * l - 832 * l * l * l + 65 * l * l * l * l) / (350 * d3);
    }
    break;
  case SUSP_RES_ZM: /* Jeffrey (1992): no 1/xi or log term, only xi log(1/xi); the 12 bracket
                     * has the opposite sign with our +8 prefactor (its residuals then decay) */
    h[2] = (m12 ? 3.0 : -3.0) * l * l * (1 + l * l) / (10 * d3);
    break;
  case SUSP_RES_YM:
    if (!m12) {
      h[1] = 6 * l * (1 - l + 4 * l * l) / (25 * d3);
      h[2] = 3 * (8 - 67 * l + 294 * l * l - 394 * l * l * l + 197 * l * l * l * l) / (625 * d3);
    } else {
      h[1] = 3 * l * l * (7 - 10 * l + 7 * l * l) / (50 * d3);
      h[2] = 3 * l * (221 - 728 * l + 1902 * l * l - 728 * l * l * l + 221 * l * l * l * l) /
             (2500 * d3);
    }
    break;
  default:
    break;
  }
}

void susp_res_singular(susp_res_family f, int member, double lambda, double h[3]) {
  int m12 = (member == SUSP_RES_12 || member == SUSP_RES_21);
  double l = (member == SUSP_RES_21 || member == SUSP_RES_22) ? 1.0 / lambda : lambda;
  res_bracket_singular(f, m12, l, h);
  double p = res_member_pref(f, m12, l);
  for (int i = 0; i < 3; i++)
    h[i] *= p;
}

/* Closed-form model bracket in y = 2/s. Even: h1/(1-y^2) - h2 ln(1-y^2) - h3 (1-y^2) ln(1-y^2);
 * odd: h1 y/(1-y^2) + h2 L + h3 (1-y^2) L, L = ln((1+y)/(1-y)). Both -> h1/xi + h2 log(1/xi)
 * + h3 xi log(1/xi) + const + O(xi) as xi -> 0. */
double res_bracket_model(int parity, const double h[3], double y) {
  double x = 1.0 - y * y;
  if (parity == 0) {
    double lx = log(x);
    return h[0] / x - h[1] * lx - h[2] * x * lx;
  }
  double L = log1p(y) - log1p(-y);
  return h[0] * y / x + h[1] * L + h[2] * x * L;
}

/* Taylor coefficient of y^m in the model (m of the model's parity). */
double res_model_coeff(int parity, const double h[3], int m) {
  if (m % 2 != parity) return 0.0;
  if (parity == 0 && m == 0) return h[0];
  if (m <= 2) return h[0] + 2.0 * h[1] / m + h[2] * (parity ? 2.0 : 1.0);
  return h[0] + 2.0 * h[1] / m - 4.0 * h[2] / ((double)m * (m - 2));
}

/* Constant the model adds to the asymptotic form at xi -> 0: 1/(1-y^2) = 1/xi + 3/4 + O(xi),
 * y/(1-y^2) = 1/xi + 1/4 + O(xi), L = log(1/xi) + ln 4 + O(xi). */
double res_model_const(int parity, const double h[3]) {
  return parity == 0 ? 0.75 * h[0] : 0.25 * h[0] + 2.0 * log(2.0) * h[1];
}
