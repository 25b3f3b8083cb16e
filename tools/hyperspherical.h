/* Hyperspherical Bessel functions Phi_l^nu(chi): the radial functions of the Laplacian's eigenmodes
 * in a space of constant curvature K = +1 (closed, chi in (0, pi), integer nu >= 1) or K = -1
 * (open, chi > 0, nu > 0), normalised so that they tend to the spherical Bessel functions,
 * Phi_l^nu(chi) -> j_l(nu chi) as nu -> infinity at fixed nu chi (Kosowsky 1998, Tram 2013,
 * Lesgourgues & Tram 2014). With sinK = sin or sinh and cotK = cot or coth:
 *   Phi_0 = sin(nu chi) / (nu sinK chi),
 *   Phi_1 = Phi_0 [cotK chi - nu cot(nu chi)] / sqrt(nu^2 - K),
 *   sqrt(nu^2 - K (l+1)^2) Phi_{l+1} = (2l + 1) cotK chi Phi_l - sqrt(nu^2 - K l^2) Phi_{l-1},
 *   dPhi_l/dchi = l cotK chi Phi_l - sqrt(nu^2 - K (l+1)^2) Phi_{l+1},
 * and Phi_l = 0 for l >= nu when K = +1 (integer nu). For K = +1 and a non-integer nu the same
 * recurrences give the solution regular at chi = 0, a smooth interpolant in nu between the integers
 * (for chi < pi/2; Phi_l is then set to 0 from l = ceil(nu) on, where it is negligible). They solve
 *   Phi'' + 2 cotK chi Phi' + [nu^2 - K - l (l+1) / sinK^2 chi] Phi = 0.
 *
 * Method (numerics only): the recurrence upward from Phi_0, Phi_1 while l stays below the turning
 * point l (l+1) = nu^2 sinK^2 chi, where both solutions oscillate; beyond it Miller's downward
 * recurrence from far above (from l = nu - 1, where it is exact, when K = +1 and nu is close
 * enough), matched to the upward values on two multipoles (or to Phi_0 alone when the turning
 * point is below l = 1). A closed chi > pi/2 is taken at pi - chi with the sign (-1)^(nu - l - 1).
 * Accuracy (test/test_hyperspherical.c): the closed forms of l = 0, 1, the recurrence and the radial
 * equation to ~1e-10 of the local amplitude; j_l(nu chi) in the flat limit. */
#ifndef VF_HYPERSPHERICAL_H
#define VF_HYPERSPHERICAL_H

#include "error.h"

#define HYPERSPHERICAL_L_MAX 20000

/* phi[l] = Phi_l^nu(chi) for l = 0..l_max, and dphi[l] = dPhi_l/dchi when dphi is not NULL.
 * K = +1: 0 < nu <= 1e7, 0 < chi < pi for an integer nu, < pi/2 otherwise; K = -1: 0 < nu <= 1e7,
 * 0 < chi <= 50.
 * 0 <= l_max <= HYPERSPHERICAL_L_MAX. Errors for anything else. Thread-safe. */
int hyperspherical_phi(int K, double nu, double chi, int l_max, double *phi, double *dphi, vf_err *err);

/* The same for many chi at one nu: the recurrences' coefficients sqrt(nu^2 - K l^2) and their
 * inverses depend on nu and l only, and are the cost of the recurrences when taken each time (two
 * square roots and a division per multipole). Zero-initialise, set (growing the storage as needed),
 * evaluate at any chi with l_max up to the set one, free. */
struct hyperspherical_coef {
  int K, l_max, cap;
  double nu;
  double *c, *ic; /* l = 0 .. the downward recurrence's start above l_max + 1 */
};
int hyperspherical_coef_set(struct hyperspherical_coef *hc, int K, double nu, int l_max, vf_err *err);
int hyperspherical_phi_at(const struct hyperspherical_coef *hc, double chi, int l_max, double *phi, double *dphi,
                          vf_err *err);
void hyperspherical_coef_free(struct hyperspherical_coef *hc);

/* n <= HYPERSPHERICAL_BATCH values of chi at once (faster than one by one: the recurrences' chains
 * of dependent operations overlap): phi[b][l] for l <= l_max[b] (room for l_max[b] + 2 values), and
 * when dphi is not NULL dphi[b][l] at the n_dl multipoles dl (increasing; every l <= l_max[b] when dl
 * is NULL). */
#define HYPERSPHERICAL_BATCH 8
int hyperspherical_phi_batch(const struct hyperspherical_coef *hc, int n, const double *chi, const int *l_max,
                             double *const *phi, double *const *dphi, int n_dl, const int *dl, vf_err *err);

#endif
