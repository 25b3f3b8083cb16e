/* tools/hyperspherical.c against exact values: the closed forms of Phi_0, Phi_1 and (from them, in
 * long double) Phi_2; the three-term recurrence and the radial equation at every multipole,
 * across the matching of the upward and downward recurrences; zeros and the mirror symmetry of the
 * closed space and its Gegenbauer form; independence of the downward start; the flat limit
 * Phi_l^nu(x / nu) -> j_l(x); a batch of chi (one table of coefficients) against one chi at a time. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bessel.h"
#include "hyperspherical.h"
#include "testlib.h"

#define M_PI 3.14159265358979323846

#define LMAX 3000

static double phi[LMAX + 2], dphi[LMAX + 2], phi2[LMAX + 600];

static long double sinK(int K, long double c) { return K > 0 ? sinl(c) : sinhl(c); }
static long double cotK(int K, long double c) { return K > 0 ? cosl(c) / sinl(c) : coshl(c) / sinhl(c); }
static long double cf(int K, long double nu, int l) { return sqrtl(nu * nu - K * (long double)l * l); }

/* Phi_0, Phi_1, Phi_2 from the closed forms, in long double */
static void exact012(int K, double nu, double chi, long double *e) {
  long double n = nu, c = chi, s = sinK(K, c), ct = cotK(K, c);
  e[0] = sinl(n * c) / (n * s);
  e[1] = (ct * sinl(n * c) - n * cosl(n * c)) / (n * s * cf(K, n, 1));
  e[2] = (3.L * ct * e[1] - cf(K, n, 1) * e[0]) / cf(K, n, 2);
}

static void closed_forms(void) {
  const int Ks[2] = {1, -1};
  const double nus[] = {3, 7, 20, 150, 1000, 12345};
  const double chis[] = {1e-4, 0.003, 0.05, 0.3, 1.0, 2.5};
  double worst = 0;
  for (int ik = 0; ik < 2; ik++)
    for (size_t in = 0; in < sizeof nus / sizeof nus[0]; in++)
      for (size_t ic = 0; ic < sizeof chis / sizeof chis[0]; ic++) {
        int K = Ks[ik];
        double nu = nus[in], chi = chis[ic];
        vf_err err;
        int lm = 2;
        CHECK(hyperspherical_phi(K, nu, chi, lm, phi, NULL, &err) == VF_OK, "%s", err.msg);
        long double e[3];
        exact012(K, nu, chi, e);
        /* the amplitude scale: |Phi_0| is at most 1, and |Phi_l| ~ 1/(nu sinK chi) where it oscillates */
        double amp = fmin(1., 1. / (nu * (double)sinK(K, chi)));
        /* Phi_2 from the closed forms cancels as 1/x^2 (x = nu sinK chi): kept where long double holds */
        int lm_exact = nu * (double)sinK(K, chi) >= 0.1 ? 2 : 1;
        for (int l = 0; l <= lm_exact; l++) {
          if (K > 0 && l >= nu) {
            CHECK(phi[l] == 0, "closed Phi_%d^%g = %g, not 0", l, nu, phi[l]);
            continue;
          }
          double d = fabs(phi[l] - (double)e[l]) / fmax(fabsl(e[l]), 1e-6 * amp);
          if (d > worst) worst = d;
          CHECK(d < 1e-9, "K = %d nu = %g chi = %g: Phi_%d = %.15g, exact %.15Lg", K, nu, chi, l, phi[l], e[l]);
        }
      }
  printf("Phi_0, Phi_1, Phi_2 against their closed forms: largest relative difference %.2e\n", worst);
}

/* recurrence and radial equation at every l, relative to the local amplitude */
static void recurrence_and_equation(int K, double nu, double chi, int l_max, double *w_rec, double *w_ode) {
  vf_err err;
  CHECK(hyperspherical_phi(K, nu, chi, l_max, phi, dphi, &err) == VF_OK, "%s", err.msg);
  double s = K > 0 ? sin(chi) : sinh(chi), ct = K > 0 ? cos(chi) / sin(chi) : 1. / tanh(chi);
  double amp = 0;
  for (int l = 0; l <= l_max; l++) amp = fmax(amp, fabs(phi[l]));
  for (int l = 1; l < l_max; l++) {
    if (K > 0 && l + 1 >= nu) break;
    double lhs = sqrt(nu * nu - K * (l + 1.) * (l + 1.)) * phi[l + 1];
    double rhs = (2. * l + 1.) * ct * phi[l] - sqrt(nu * nu - K * (double)l * l) * phi[l - 1];
    double scale = (2. * l + 1.) * fabs(ct) * amp + nu * amp;
    *w_rec = fmax(*w_rec, fabs(lhs - rhs) / scale);
  }
  /* Phi'' by a centred difference of the analytic Phi' */
  double h = 1e-5 * fmin(chi, 1. / nu);
  static double dp_hi[LMAX + 2], dp_lo[LMAX + 2], tmp[LMAX + 2];
  CHECK(hyperspherical_phi(K, nu, chi + h, l_max, tmp, dp_hi, &err) == VF_OK, "%s", err.msg);
  CHECK(hyperspherical_phi(K, nu, chi - h, l_max, tmp, dp_lo, &err) == VF_OK, "%s", err.msg);
  for (int l = 0; l <= l_max; l++) {
    double d2 = (dp_hi[l] - dp_lo[l]) / (2. * h);
    double V = nu * nu - K - l * (l + 1.) / (s * s);
    double res = d2 + 2. * ct * dphi[l] + V * phi[l];
    double scale = (nu * nu + l * (l + 1.) / (s * s)) * amp;
    *w_ode = fmax(*w_ode, fabs(res) / scale);
  }
}

static void recurrences(void) {
  struct {
    int K;
    double nu, chi;
    int l_max;
  } cases[] = {
      {-1, 50., 0.5, 200},    {-1, 2000., 0.1, 1500}, {-1, 2000., 0.3, 3000}, {-1, 0.3, 1.0, 100},
      {-1, 1e5, 0.01, 2500},  {1, 50., 0.5, 200},     {1, 2000., 0.1, 1500},  {1, 2001., 1.3, 3000},
      {1, 400., 2.8, 399},    {1, 1e5, 0.01, 2500},   {1, 3., 0.7, 10},       {-1, 30., 5.0, 300},
      {1, 2000.5, 0.3, 1500}, {1, 60.7, 0.3, 80},
  };
  double w_rec = 0, w_ode = 0;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double r = 0, o = 0;
    recurrence_and_equation(cases[i].K, cases[i].nu, cases[i].chi, cases[i].l_max, &r, &o);
    CHECK(r < 1e-11, "K = %d nu = %g chi = %g: recurrence residual %.3g", cases[i].K, cases[i].nu, cases[i].chi, r);
    CHECK(o < 1e-6, "K = %d nu = %g chi = %g: radial equation residual %.3g", cases[i].K, cases[i].nu, cases[i].chi, o);
    w_rec = fmax(w_rec, r);
    w_ode = fmax(w_ode, o);
  }
  printf("recurrence residual at most %.2e, radial equation (finite-difference Phi'') %.2e of the amplitude\n", w_rec,
         w_ode);
}

/* the downward start: asking for more multipoles moves it up; the values must not move */
static void downward_start(void) {
  const int Ks[2] = {1, -1};
  double worst = 0;
  for (int ik = 0; ik < 2; ik++) {
    const double nus[3] = {3001, 20001, 1e5};
    for (int in = 0; in < 3; in++) {
      vf_err err;
      double chi = 0.02, amp = 0;
      CHECK(hyperspherical_phi(Ks[ik], nus[in], chi, 1000, phi, NULL, &err) == VF_OK, "%s", err.msg);
      CHECK(hyperspherical_phi(Ks[ik], nus[in], chi, 1500, phi2, NULL, &err) == VF_OK, "%s", err.msg);
      for (int l = 0; l <= 1000; l++) amp = fmax(amp, fabs(phi2[l]));
      for (int l = 0; l <= 1000; l++) worst = fmax(worst, fabs(phi[l] - phi2[l]) / amp);
    }
  }
  printf("downward start moved by 500 multipoles: values change by at most %.2e of the amplitude\n", worst);
  CHECK(worst < 1e-12, "downward start: %.3g", worst);
}

static void closed_space(void) {
  vf_err err;
  /* zeros for l >= nu, and the mirror chi -> pi - chi with (-1)^(nu - l - 1) */
  CHECK(hyperspherical_phi(1, 10., 0.4, 30, phi, NULL, &err) == VF_OK, "%s", err.msg);
  int zeros = 1;
  for (int l = 10; l <= 30; l++) zeros &= phi[l] == 0;
  CHECK(zeros, "closed Phi_l^10 not 0 for l >= 10");
  CHECK(hyperspherical_phi(1, 10., M_PI - 0.4, 30, phi2, NULL, &err) == VF_OK, "%s", err.msg);
  for (int l = 0; l < 10; l++)
    CHECK_REL(phi2[l], ((10 - l - 1) % 2 ? -1. : 1.) * phi[l], 1e-12, "mirror symmetry");
  /* at the equator the mirror and the direct computation meet */
  CHECK(hyperspherical_phi(1, 101., 0.5 * M_PI - 1e-9, 100, phi, NULL, &err) == VF_OK, "%s", err.msg);
  CHECK(hyperspherical_phi(1, 101., 0.5 * M_PI + 1e-9, 100, phi2, NULL, &err) == VF_OK, "%s", err.msg);
  double amp = 0, worst = 0;
  for (int l = 0; l <= 100; l++) amp = fmax(amp, fabs(phi[l]));
  for (int l = 0; l <= 100; l++) worst = fmax(worst, fabs(phi[l] - phi2[l]));
  CHECK(worst < 1e-7 * amp, "closed: across the equator %.3g of %.3g", worst, amp);
  /* bad input */
  CHECK(hyperspherical_phi(1, 10.5, 1.8, 5, phi, NULL, &err) != VF_OK, "non-integer closed nu beyond pi/2 accepted");
  CHECK(hyperspherical_phi(1, 60.7, 1.2, 80, phi, NULL, &err) != VF_OK, "non-integer closed nu near its turning point");
  /* a non-integer nu of the closed space (the interpolant between integers, chi < pi/2): l = 0, 1, 2
   * against the closed forms */
  const double nus[2] = {50.5, 1000.25}, chis[3] = {0.003, 0.3, 0.6};
  for (int in = 0; in < 2; in++)
    for (int ic = 0; ic < 3; ic++) {
      long double e[3];
      exact012(1, nus[in], chis[ic], e);
      CHECK(hyperspherical_phi(1, nus[in], chis[ic], 2, phi, NULL, &err) == VF_OK, "%s", err.msg);
      int lm = nus[in] * sin(chis[ic]) >= 0.1 ? 2 : 1;
      for (int l = 0; l <= lm; l++)
        CHECK(fabs(phi[l] - (double)e[l]) <= 1e-9 * fabsl(e[l]), "closed nu = %g chi = %g: Phi_%d = %.15g, exact %.15Lg",
              nus[in], chis[ic], l, phi[l], e[l]);
    }
  CHECK(hyperspherical_phi(1, 10, 3.2, 5, phi, NULL, &err) != VF_OK, "closed chi > pi accepted");
  CHECK(hyperspherical_phi(-1, 10, -0.1, 5, phi, NULL, &err) != VF_OK, "negative chi accepted");
  CHECK(hyperspherical_phi(0, 10, 0.1, 5, phi, NULL, &err) != VF_OK, "K = 0 accepted");
}

/* closed space: Phi_l^nu(chi) is proportional to sin^l(chi) C_{nu-l-1}^{(l+1)}(cos chi) (Gegenbauer
 * polynomials, by their own recurrence in degree): the ratio must not depend on chi */
static long double gegenbauer(int n, long double lambda, long double t) {
  long double c0 = 1.L, c1 = 2.L * lambda * t;
  if (n == 0) return c0;
  for (int m = 2; m <= n; m++) {
    long double c2 = (2.L * (m + lambda - 1.L) * t * c1 - (m + 2.L * lambda - 2.L) * c0) / m;
    c0 = c1;
    c1 = c2;
  }
  return c1;
}

static void closed_gegenbauer(void) {
  const int nu = 40, ls[4] = {2, 7, 20, 38};
  const double chis[5] = {0.05, 0.4, 1.1, 2.0, 2.9};
  double worst = 0;
  for (int il = 0; il < 4; il++) {
    double ratio0 = 0;
    for (int ic = 0; ic < 5; ic++) {
      vf_err err;
      CHECK(hyperspherical_phi(1, nu, chis[ic], ls[il], phi, NULL, &err) == VF_OK, "%s", err.msg);
      long double g = powl(sinl(chis[ic]), ls[il]) * gegenbauer(nu - ls[il] - 1, ls[il] + 1.L, cosl(chis[ic]));
      if (fabsl(g) < 1e-250L) continue;
      double ratio = phi[ls[il]] / (double)g;
      if (ic == 0) ratio0 = ratio;
      else worst = fmax(worst, fabs(ratio / ratio0 - 1));
    }
  }
  printf("closed Phi_l^40 / (sin^l C^(l+1)_(nu-l-1)(cos)) constant in chi to %.2e\n", worst);
  CHECK(worst < 1e-10, "Gegenbauer ratio varies by %.3g", worst);
}

/* nu -> infinity at fixed x = nu chi: the difference to j_l(x) falls as 1/nu^2 */
static void flat_limit(void) {
  const int Ks[2] = {1, -1};
  const double xs[3] = {5., 80., 900.};
  const int l_max = 1200;
  static double j[LMAX + 2];
  for (int ik = 0; ik < 2; ik++)
    for (int ix = 0; ix < 3; ix++) {
      double dev[2];
      const double nus[2] = {1e5, 1e6};
      vf_err err;
      CHECK(bessel_jl_array(l_max, xs[ix], j, &err) == VF_OK, "%s", err.msg);
      double amp = 0;
      for (int l = 0; l <= l_max; l++) amp = fmax(amp, fabs(j[l]));
      for (int in = 0; in < 2; in++) {
        CHECK(hyperspherical_phi(Ks[ik], nus[in], xs[ix] / nus[in], l_max, phi, NULL, &err) == VF_OK, "%s", err.msg);
        dev[in] = 0;
        for (int l = 0; l <= l_max; l++) dev[in] = fmax(dev[in], fabs(phi[l] - j[l]) / amp);
      }
      printf("flat limit K = %+d, x = %g: |Phi_l - j_l| <= %.2e (nu = 1e5), %.2e (nu = 1e6) of max |j_l|\n", Ks[ik],
             xs[ix], dev[0], dev[1]);
      CHECK(dev[1] < 1e-4, "flat limit K = %d x = %g: %.3g", Ks[ik], xs[ix], dev[1]);
      CHECK(dev[1] < 0.02 * dev[0] || dev[1] < 1e-11, "flat limit K = %d x = %g: %.3g then %.3g (not ~1/nu^2)", Ks[ik],
            xs[ix], dev[0], dev[1]);
    }
}

/* hyperspherical_phi_batch: lanes with different chi (both sides of their turning points) and l_max, dPhi at
 * a list of multipoles, against hyperspherical_phi one at a time (the batch starts every downward
 * recurrence at the highest lane's start: the same values to rounding) */
static void batch(void) {
  static double bp[HYPERSPHERICAL_BATCH][LMAX + 2], bd[HYPERSPHERICAL_BATCH][LMAX + 2];
  const int Ks[2] = {1, -1}, dl[] = {2, 3, 10, 57, 300, 800, 1499};
  const double nus[2] = {4001, 2750.5};
  vf_err err;
  double worst = 0;
  for (int ik = 0; ik < 2; ik++) {
    struct hyperspherical_coef hc = {0};
    CHECK(hyperspherical_coef_set(&hc, Ks[ik], nus[ik], 1500, &err) == VF_OK, "%s", err.msg);
    double chi[HYPERSPHERICAL_BATCH];
    int lm[HYPERSPHERICAL_BATCH];
    double *pp[HYPERSPHERICAL_BATCH], *pd[HYPERSPHERICAL_BATCH];
    for (int b = 0; b < HYPERSPHERICAL_BATCH; b++) {
      chi[b] = 0.4 / (1. + b * b), lm[b] = 1500 - 130 * b, pp[b] = bp[b], pd[b] = bd[b];
    }
    CHECK(hyperspherical_phi_batch(&hc, HYPERSPHERICAL_BATCH, chi, lm, pp, pd, 7, dl, &err) == VF_OK, "%s", err.msg);
    for (int b = 0; b < HYPERSPHERICAL_BATCH; b++) {
      CHECK(hyperspherical_phi(Ks[ik], nus[ik], chi[b], lm[b], phi, dphi, &err) == VF_OK, "%s", err.msg);
      double amp = 0;
      for (int l = 0; l <= lm[b]; l++) amp = fmax(amp, fabs(phi[l]));
      for (int l = 0; l <= lm[b]; l++) worst = fmax(worst, fabs(bp[b][l] - phi[l]) / amp);
      for (int i = 0; i < 7 && dl[i] <= lm[b]; i++) worst = fmax(worst, fabs(bd[b][dl[i]] - dphi[dl[i]]) / (nus[ik] * amp));
    }
    hyperspherical_coef_free(&hc);
  }
  printf("batch of %d against one at a time: %.2e of the amplitude\n", HYPERSPHERICAL_BATCH, worst);
  CHECK(worst < 1e-13, "batch against one at a time: %.3g", worst);
}

int main(void) {
  batch();
  closed_forms();
  recurrences();
  downward_start();
  closed_space();
  closed_gegenbauer();
  flat_limit();
  TEST_END();
}
