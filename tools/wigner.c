/* Angular-momentum coefficients (tools/wigner.h). */
#include "wigner.h"

#include <math.h>
#include <stdlib.h>

double wigner_3j_000(int l1, int l2, int l3) {
  const int sum = l1 + l2 + l3;
  if (l1 < 0 || l2 < 0 || l3 < 0 || sum % 2 != 0 || l3 > l1 + l2 || l3 < abs(l1 - l2)) return 0;
  const int g = sum / 2;
  double ln = 0.5 * (lgamma(2. * (g - l1) + 1) + lgamma(2. * (g - l2) + 1) + lgamma(2. * (g - l3) + 1) -
                     lgamma(2. * g + 2)) +
              lgamma(g + 1.) - lgamma(g - l1 + 1.) - lgamma(g - l2 + 1.) - lgamma(g - l3 + 1.);
  return (g % 2 ? -1. : 1.) * exp(ln);
}

static double ladder(int j, int m) { /* a_j: the coefficient linking j - 1 and j */
  if (j <= abs(m)) return 0;
  return sqrt(((double)j * j - (double)m * m) / ((2. * j - 1.) * (2. * j + 1.)));
}

double wigner_legendre_element(int L, int l, int lp, int m) {
  if (L < 0 || L > WIGNER_L_MAX || abs(m) > l || abs(m) > lp || abs(l - lp) > L) return 0;
  /* v = (cos theta)^n Y_l'm on the multipoles l' - L .. l' + L (offset L), and P_L's powers */
  double v[2 * WIGNER_L_MAX + 1] = {0}, next[2 * WIGNER_L_MAX + 1];
  double p_prev[WIGNER_L_MAX + 1] = {1}, p[WIGNER_L_MAX + 1] = {0}; /* coefficients of mu^n in P_0, P_1 */
  p[1] = 1;
  for (int n = 1; n < L; n++) { /* (n + 1) P_(n+1) = (2n + 1) mu P_n - n P_(n-1) */
    double p_next[WIGNER_L_MAX + 1] = {0};
    for (int k = 0; k <= n; k++) p_next[k + 1] += (2. * n + 1.) * p[k] / (n + 1.);
    for (int k = 0; k < n; k++) p_next[k] -= n * p_prev[k] / (n + 1.);
    for (int k = 0; k <= WIGNER_L_MAX; k++) {
      p_prev[k] = p[k];
      p[k] = p_next[k];
    }
  }
  const double *coef = L == 0 ? p_prev : p;
  v[L] = 1;
  double result = coef[0] * (l == lp);
  for (int n = 1; n <= L; n++) {
    for (int i = 0; i <= 2 * L; i++) next[i] = 0;
    for (int i = 0; i <= 2 * L; i++) {
      if (v[i] == 0) continue;
      int j = lp - L + i;
      if (i + 1 <= 2 * L) next[i + 1] += ladder(j + 1, m) * v[i];
      if (i - 1 >= 0) next[i - 1] += ladder(j, m) * v[i];
    }
    for (int i = 0; i <= 2 * L; i++) v[i] = next[i];
    result += coef[n] * v[l - lp + L];
  }
  return result;
}
