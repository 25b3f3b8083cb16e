/* The angular-momentum coefficients of the anisotropic CMB (tools/wigner.h) and the conversion of
 * the Legendre coefficients c_L into the covariance and the bipolar coefficients (cl_anisotropy.h):
 *   - (l1 l2 l3; 0 0 0) against exact values (rational arithmetic), and against the Gaunt integrals
 *     of the ladder at m = 0, <l 0|P_L|l' 0> = sqrt((2l+1)(2l'+1)) (l L l'; 0 0 0)^2, to l = 3000;
 *   - the ladder's <l m|P_L|l' m> against a direct quadrature over the normalised associated
 *     Legendre functions (exact: Gauss-Legendre on polynomials), every m, l <= 20;
 *   - Ackerman, Carroll & Wise's closed forms of <l m|cos^2 theta|l' m>, l' = l, l + 2;
 *   - A^L0_ll' from cl_anisotropy_finish against the definition sum_m <a_lm a*_l'm> (-1)^m C^L0_(l m l' -m)
 *     with Clebsch-Gordan coefficients from Racah's formula (long double, l <= 14). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cl_anisotropy.h"
#include "quad.h"
#include "testlib.h"
#include "wigner.h"

static const double pi = 3.14159265358979323846;

static void test_3j_exact(void) {
  static const struct {
    int l1, l2, l3, sign, num, den;
  } v[] = {{1, 1, 2, 1, 2, 15},   {2, 2, 2, -1, 2, 35}, {3, 3, 0, -1, 1, 7},          {2, 3, 5, -1, 10, 231},
           {4, 6, 2, 1, 5, 143}, {10, 12, 4, -1, 572, 82593}, {7, 9, 4, 1, 40, 4199}};
  for (size_t i = 0; i < sizeof v / sizeof v[0]; i++) {
    double want = v[i].sign * sqrt((double)v[i].num / v[i].den);
    CHECK_REL(wigner_3j_000(v[i].l1, v[i].l2, v[i].l3), want, 1e-13, "3j exact value");
  }
  CHECK(wigner_3j_000(2, 3, 4) == 0 && wigner_3j_000(1, 1, 3) == 0 && wigner_3j_000(5, 1, 2) == 0,
        "3j(000) with odd sum or outside the triangle must vanish");
}

static void test_3j_against_ladder(void) {
  double worst = 0;
  for (int l = 2; l <= 3000; l += (l < 50 ? 1 : 37))
    for (int L = 0; L <= 8; L += 2)
      for (int lp = abs(l - L); lp <= l + L; lp += 2) {
        double w = wigner_3j_000(l, L, lp), g = wigner_legendre_element(L, l, lp, 0);
        double want = sqrt((2. * l + 1.) * (2. * lp + 1.)) * w * w;
        worst = fmax(worst, fabs(g - want) / fabs(want));
      }
  printf("3j(000)^2 against the ladder's Gaunt integrals at m = 0, l <= 3000, L <= 8: max rel. %.2e\n", worst);
  CHECK(worst <= 1e-10, "3j(000) and the ladder disagree: %.3g", worst);
}

/* the normalised associated Legendre functions lambda_jm(mu), j = m .. l_max (Y_jm = lambda e^(i m phi)) */
static void lambda_table(int l_max, int m, double mu, double *lam) {
  double p = 1. / sqrt(4. * pi);
  for (int k = 1; k <= m; k++) p *= -sqrt((2. * k + 1.) / (2. * k) * (1. - mu * mu));
  lam[m] = p;
  if (m + 1 <= l_max) lam[m + 1] = mu * sqrt(2. * m + 3.) * p;
  for (int j = m + 2; j <= l_max; j++) {
    double a = sqrt((4. * j * j - 1.) / ((double)j * j - (double)m * m));
    double b = sqrt((2. * j + 1.) * ((j - 1.) * (j - 1.) - (double)m * m) / ((2. * j - 3.) * ((double)j * j - (double)m * m)));
    lam[j] = a * mu * lam[j - 1] - b * lam[j - 2];
  }
}

static double legendre_p(int L, double mu) {
  double p0 = 1, p1 = mu;
  if (L == 0) return 1;
  for (int n = 1; n < L; n++) {
    double p2 = ((2. * n + 1.) * mu * p1 - n * p0) / (n + 1.);
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

static void test_ladder_against_quadrature(void) {
  enum { N = 40, LM = 20 };
  double x[N], w[N], lam1[LM + 1], worst = 0;
  vf_err err;
  CHECK(quad_gauss_legendre(N, -1., 1., x, w, &err) == VF_OK, "Gauss-Legendre nodes");
  for (int m = 0; m <= LM; m++)
    for (int L = 0; L <= 4; L++)
      for (int l = m; l <= LM; l++)
        for (int lp = l; lp <= LM && lp <= l + L; lp++) {
          double q = 0;
          for (int i = 0; i < N; i++) {
            lambda_table(LM, m, x[i], lam1);
            q += 2. * pi * w[i] * lam1[l] * lam1[lp] * legendre_p(L, x[i]);
          }
          double g = wigner_legendre_element(L, l, lp, m), g_neg = wigner_legendre_element(L, l, lp, -m);
          worst = fmax(worst, fmax(fabs(g - q), fabs(g_neg - q)));
        }
  printf("ladder <l m|P_L|l' m> against quadrature, l <= %d, L <= 4, every m: max abs. %.2e\n", LM, worst);
  CHECK(worst <= 1e-13, "ladder against quadrature: %.3g", worst);
}

static void test_acw_closed_forms(void) {
  double worst = 0;
  for (int l = 2; l <= 1000; l += (l < 30 ? 1 : 13))
    for (int m = -l; m <= l; m++) {
      double mu2_same = (1. + 2. * wigner_legendre_element(2, l, l, m)) / 3.; /* mu^2 = (1 + 2 P_2)/3 */
      double want = (2. * l * (l + 1.) - 2. * m * m - 1.) / ((2. * l - 1.) * (2. * l + 3.));
      worst = fmax(worst, fabs(mu2_same - want));
      double mu2_next = 2. * wigner_legendre_element(2, l, l + 2, m) / 3.;
      double want_next = sqrt(((l + 1.) * (l + 1.) - (double)m * m) * ((l + 2.) * (l + 2.) - (double)m * m) /
                              ((2. * l + 1.) * (2. * l + 3.) * (2. * l + 3.) * (2. * l + 5.)));
      worst = fmax(worst, fabs(mu2_next - want_next));
    }
  printf("<l m|cos^2|l' m> against Ackerman, Carroll & Wise's closed forms, l <= 1000: max abs. %.2e\n", worst);
  CHECK(worst <= 1e-13, "ACW closed forms: %.3g", worst);
}

static long double fact(int n) {
  long double f = 1;
  for (int i = 2; i <= n; i++) f *= i;
  return f;
}

/* C^(J M)_(j1 m1 j2 m2) by Racah's formula */
static double clebsch_gordan(int j1, int m1, int j2, int m2, int J, int M) {
  if (m1 + m2 != M || J < abs(j1 - j2) || J > j1 + j2 || abs(m1) > j1 || abs(m2) > j2 || abs(M) > J) return 0;
  long double pre = sqrtl((2. * J + 1.) * fact(J + j1 - j2) * fact(J - j1 + j2) * fact(j1 + j2 - J) / fact(j1 + j2 + J + 1)) *
                    sqrtl(fact(J + M) * fact(J - M) * fact(j1 - m1) * fact(j1 + m1) * fact(j2 - m2) * fact(j2 + m2));
  long double sum = 0;
  for (int k = 0; k <= j1 + j2 - J; k++) {
    int d[5] = {j1 + j2 - J - k, j1 - m1 - k, j2 + m2 - k, J - j2 + m1 + k, J - j1 - m2 + k};
    if (d[0] < 0 || d[1] < 0 || d[2] < 0 || d[3] < 0 || d[4] < 0) continue;
    sum += (k % 2 ? -1.L : 1.L) / (fact(k) * fact(d[0]) * fact(d[1]) * fact(d[2]) * fact(d[3]) * fact(d[4]));
  }
  return (double)(pre * sum);
}

static void test_bipolar_definition(void) {
  enum { LMAX = 14 };
  int has[HC_N] = {0};
  has[HC_TT] = has[HC_TE] = 1;
  struct cl_anisotropy an;
  vf_err err;
  CHECK(cl_anisotropy_init(&an, LMAX, has, &err) == VF_OK, "cl_anisotropy_init");
  srand(7);
  for (int p = 0; p < HC_N; p++)
    for (int d = 0; has[p] && d < HC_N_DL; d++)
      for (int iL = 0; iL < CLA_N_L; iL++)
        for (int l = 2; l + 2 * d <= LMAX; l++) an.c[p][d][iL][l] = rand() / (double)RAND_MAX - 0.5;
  cl_anisotropy_finish(&an);
  double worst = 0;
  for (int p = 0; p < HC_N; p++)
    for (int d = 0; has[p] && d < HC_N_DL; d++)
      for (int iL = 0; iL < CLA_N_L; iL++)
        for (int l = 2; l + 2 * d <= LMAX; l++) {
          int lp = l + 2 * d, L = 2 * iL;
          double sum = 0;
          for (int m = -l; m <= l; m++)
            sum += cl_anisotropy_covariance(&an, p, l, 2 * d, m) * (m % 2 ? -1. : 1.) * clebsch_gordan(l, m, lp, -m, L, 0);
          worst = fmax(worst, fabs(sum - an.A[p][d][iL][l]));
        }
  printf("A^L0_ll' against its definition by Clebsch-Gordan sums, l <= %d: max abs. %.2e (coefficients ~0.5)\n", LMAX,
         worst);
  CHECK(worst <= 1e-11, "bipolar coefficients against their definition: %.3g", worst);
  cl_anisotropy_free(&an);
}

int main(void) {
  test_3j_exact();
  test_3j_against_ladder();
  test_ladder_against_quadrature();
  test_acw_closed_forms();
  test_bipolar_definition();
  TEST_END();
}
