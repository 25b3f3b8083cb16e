/* Harmonic stage: the unlensed angular power spectra
 *   C_l^XY = 4 pi int dq/q P_R(q) Delta_l^X(q) Delta_l^Y(q),   X, Y in T, E, phi,
 * at the transfer stage's multipoles, splined in l to every l (of l(l+1) C_l). The lensing
 * potential beyond l_switch_limber, and its correlation with T there (through the late ISW), come
 * from Limber's approximation with k = (l + 1/2)/chi:
 *   C_l^phiphi = 2 pi^2 int dchi/chi^2 P_R(k)/k^3 [(phi+psi)(k, tau_0 - chi) W(chi)]^2,
 *   W(chi) = (chi_* - chi)/(chi_* chi),
 * C_l^Tphi the same with one factor replaced by -e^-kappa (phi+psi)'; C_l^Ephi is 0 there
 * (E is made at recombination and reionisation, where the lensing kernel is ~0). */
#ifndef VF_HARMONIC_H
#define VF_HARMONIC_H

#include "background.h"
#include "error.h"
#include "perturbations.h"
#include "primordial.h"
#include "thermodynamics.h"
#include "transfer.h"

/* The spectra, in CLASS's order of the cl.dat columns. */
enum { CL_TT, CL_EE, CL_TE, CL_BB, CL_PP, CL_TP, CL_EP, CL_N };

struct harmonic {
  int l_max;           /* every spectrum for 2 <= l <= l_max */
  int l_max_pp;        /* phi phi (Limber) further, to l_max_pp >= l_max; the others are 0 beyond l_max */
  int has[CL_N];       /* which were computed (BB: 0 without tensors, listed for the files) */
  double *cl[CL_N];    /* C_l (not l(l+1)C_l/2pi), index l = 0 .. l_max_pp; NULL when !has */
  int limber_points;   /* chi nodes of the Limber integrals (precision key) */
};

/* The ordered pairs (X at l, Y at l') of the couplings of an anisotropic run, l' = l + dl, dl = 0, 2, 4;
 * p is the lensing potential. */
enum { HC_TT, HC_EE, HC_PP, HC_TE, HC_ET, HC_TP, HC_PT, HC_EP, HC_PE, HC_N };
#define HC_N_DL 3 /* dl = 0, 2, 4 */
extern const char *const harmonic_coupling_name[HC_N]; /* "tt", "ee", ... */

/* Reads the precision keys. */
int harmonic_read(struct harmonic *hr, struct ini *ini, vf_err *err);
int harmonic_init(struct harmonic *hr, const struct background *ba, const struct thermodynamics *th,
                  const struct perturbations *pt, const struct transfer *tr, const struct primordial *pm,
                  int l_max_pp, vf_err *err);
void harmonic_free(struct harmonic *hr);
/* The couplings I_l,l+dl^XY = 4 pi int dq/q P_R Delta_l^X Delta_l+dl^Y of one angle's transfer
 * functions for 2 <= l <= l_top - dl, into I[pair][dl/2][l] (arrays of l_top + 1, zero elsewhere;
 * NULL for a pair whose types were not computed). The transfer stage must have sampled l + 2 and
 * l + 4 with its l up to l_top (transfer.h: l_neighbours_top). Sampled where tr samples l, splined
 * in l (of l_m(l_m + 1) I, l_m = l + dl/2) to every l. The lensing potential at l' >= l_switch_limber
 * comes from Limber's approximation at k = sqrt((l + 1/2)(l' + 1/2))/chi: the smooth kernel makes
 * Delta_l^phi and Delta_l'^phi the same integral over chi to leading order in 1/l. */
int harmonic_couplings(const struct harmonic *hr_settings, const struct background *ba,
                       const struct thermodynamics *th, const struct perturbations *pt, const struct transfer *tr,
                       const struct primordial *pm, int l_top, double *I[HC_N][HC_N_DL], vf_err *err);

/* With an isocurvature mode partly correlated with the adiabatic one (pt->n_comp = 2): the components 1 ... n_comp - 1
 * of pt at angle ia (perturbations_component), each through transfer and harmonic stages of its own (tr_settings,
 * hr_settings: their input, before init) and, when I != NULL, its couplings to l_top, added to hr's C_l and to I:
 * every spectrum is the sum over the uncorrelated components. hr and I hold component 0's. Nothing with n_comp = 1. */
int harmonic_add_components(struct harmonic *hr, double *I[HC_N][HC_N_DL], const struct harmonic *hr_settings,
                            const struct transfer *tr_settings, const struct background *ba,
                            const struct thermodynamics *th, const struct perturbations *pt, int ia,
                            const struct primordial *pm, int l_top, vf_err *err);

#endif
