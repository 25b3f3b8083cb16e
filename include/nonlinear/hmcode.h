/* HMcode: the augmented halo model of Mead et al. for the non-linear matter power spectrum, a method
 * of the non-linear stage (which owns the keys, the z grid and the outputs; this module sees one z at
 * a time and no input file).
 *
 * Versions: HMcode-2016 (Mead et al. 2016, arXiv:1602.02154: Sheth-Tormen haloes, NFW profiles with
 * the bloating eta and minimum concentration c_min of Mead et al. 2015, 2-halo damping by sigma_v,
 * massive-neutrino terms in delta_c, Delta_v), HMcode-2020 (Mead et al. 2021, arXiv:2009.01858:
 * de-wiggled 2-halo term, fits in sigma_8 of the cold matter, delta_c and Delta_v of Mead 2017,
 * cold-matter haloes), and HMcode-2020 times the response to baryonic feedback of the same paper
 * (gas expelled from haloes below a mass M_b, stars, one parameter log10 T_AGN; the response is the ratio
 * of two unfitted halo models, each with its 1-halo term damped by k_* as in the 2020 fit, so it is 1
 * on large scales).
 *
 * Units at the interface: k in 1/Mpc, P in Mpc^3 (the project's). Inside, the fitted scales are in
 * h/Mpc as the papers give them.
 *
 * Background: the papers' own, not the Boltzmann code's: H^2/H0^2 = Omega_m a^-3 + Omega_k a^-2 +
 * Omega_de X(a), X = a^{-3(1+w0+wa)} exp(-3 wa (1-a)), no radiation, massive neutrinos counted in
 * Omega_m. The growth g(a) (g -> a early) solves the linear growth equation in it, and the
 * accumulated growth is G(a) = int_0^a g(a')/a' da'. hmcode_init tabulates both; hmcode_pk_nl then
 * costs no ODE. */
#ifndef VF_HMCODE_H
#define VF_HMCODE_H

#include "error.h"

enum hmcode_version {
  HMCODE_2016,
  HMCODE_2020,
  HMCODE_2020_FEEDBACK, /* CLASS's and Cobaya's 2020_baryonic_feedback */
};

/* HMcode-2016's (eta_0, c_min) pairs, CLASS's `feedback model` (Mead et al. 2015 table 4; emu_dmonly
 * is the 2016 paper's fit to the Cosmic Emu, the default). */
enum hmcode_feedback {
  HMCODE_FB_NOFEEDBACK, /* eta_0 = 0.603, c_min = 3.13: the same as emu_dmonly */
  HMCODE_FB_EMU_DMONLY,
  HMCODE_FB_OWLS_DMONLY,
  HMCODE_FB_OWLS_REF,
  HMCODE_FB_OWLS_AGN,
  HMCODE_FB_OWLS_DBLIM,
};

/* The pair of a feedback model. */
void hmcode_feedback_params(enum hmcode_feedback model, double *eta_0, double *c_min);
/* CLASS's spelling ("nofeedback", "emu_dmonly", "owls_dmonly", "owls_ref", "owls_agn",
 * "owls_dblim") to the model; an error naming the accepted values otherwise. */
int hmcode_feedback_from_name(const char *name, enum hmcode_feedback *model, vf_err *err);
/* "2016", "2020", "2020_baryonic_feedback" to the version; an error naming them otherwise. */
int hmcode_version_from_name(const char *name, enum hmcode_version *version, vf_err *err);

/* Cosmology scalars, today's values. Omega_m = Omega_cdm + Omega_b + Omega_nu where Omega_nu is the
 * massive neutrinos' (non-relativistic) density today, f_nu = Omega_nu / Omega_m. Omega_de is the
 * dark energy with w(a) = w0 + wa (1 - a) (w0 = -1, wa = 0: a cosmological constant), Omega_k the
 * curvature; the stage fills Omega_de = 1 - Omega_m - Omega_k so that H(a=1) = H0 in the no-radiation
 * background above. n_s and T_cmb enter the Eisenstein & Hu (1998) no-wiggle spectrum of the 2020
 * de-wiggling (with Omega_m h^2 and Omega_b h^2). */
struct hmcode_cosmo {
  double h;
  double Omega_m, Omega_b, Omega_cdm, Omega_nu;
  double Omega_de, Omega_k;
  double w0, wa;
  double n_s;
  double T_cmb; /* K */
};

/* The method's parameters. eta_0 and c_min are read by 2016 only (fill them from
 * hmcode_feedback_params or from the user's keys); log10_T_heat by 2020_baryonic_feedback only
 * (log10 of T_AGN in K; the fit of Mead et al. 2021 covers 7.6 to 8.3, hmcode_init writes a note
 * outside it). */
struct hmcode_params {
  enum hmcode_version version;
  double eta_0, c_min;
  double log10_T_heat;
};

/* Numerics apart from physics (hmcode_default_precision gives them). */
struct hmcode_precision {
  double dlnR;         /* step of the mass integrals in ln R (Lagrangian radius), at most */
  double M_min;        /* smallest halo mass, Msun/h (smaller ones weigh < 1e-9 in P_1h) */
  double nu_max;       /* largest peak height (the mass function is < 1e-12 beyond) */
  double k_max_extrap; /* k (h/Mpc) to which P is extended as a power law beyond the input grid */
  double rtol;         /* relative tolerance of the growth ODE and of the root R_nl */
};
struct hmcode_precision hmcode_default_precision(void);

/* The method, ready to evaluate at any z; read-only after init, so hmcode_pk_nl may run on many
 * threads at once. */
struct hmcode {
  struct hmcode_cosmo co;
  struct hmcode_params par;
  struct hmcode_precision pr;
  /* growth tables in ln a from a_min to 1 (g, G and their splines, and g of the flat LCDM with the
   * same Omega_m for the dark-energy correction of the concentrations) */
  int n_a;
  double *ln_a, *ln_g, *d2_ln_g, *d2_ln_a_of_ln_g, *ln_G, *d2_ln_G, *ln_g_lcdm, *d2_ln_g_lcdm;
  double dolag_2016; /* HMcode-2016's dark-energy factor of the concentrations (hmcode_init) */
  char note[512]; /* empty, or what the user must be told (a parameter outside its calibration) */
};

/* Checks the inputs (Omega_m > 0, 0 <= f_nu < 1, ...; a clear error naming the member otherwise),
 * copies them and tabulates the growth. pr may be NULL (defaults). */
int hmcode_init(const struct hmcode_cosmo *co, const struct hmcode_params *par,
                const struct hmcode_precision *pr, struct hmcode *hm, vf_err *err);
void hmcode_free(struct hmcode *hm);

/* Quantities of one evaluation the stage may show or test (all at the z of the call). */
struct hmcode_info {
  int has_scale;     /* 0: sigma(R) < delta_c at every halo the method considers (M >= M_min): no
                      * non-linear scale, P_nl = P_lin, and R_nl, n_eff and the fitted parameters
                      * are NaN */
  double sigma8;     /* 2020: of the cold matter; 2016: of pk_lin (as the method is applied) */
  double sigma_v;    /* 1D displacement rms of pk_lin, Mpc */
  double delta_c, Delta_v;
  double R_nl, n_eff; /* Mpc: the cold sigma(R_nl) = delta_c (nu = 1); n_eff = -3 - dln sigma^2 /
                       * dln R there */
  double k_star, k_d, f_d, n_d, eta, alpha; /* the fitted parameters as used (k in 1/Mpc; k_d, n_d
                                             * 2020 only) */
};

/* The fraction of the linear P that the two-halo term of the evaluation info came from carries,
 * T(k) = P_2h / P_lin at k (1/Mpc): 1 - f_d tanh^2(k sigma_v / sqrt f_d) in 2016 (Mead et al. 2016
 * eq. 15), 1 - f_d x / (1 + x), x = (k / k_d)^n_d in 2020 (Mead et al. 2021 eq. 16, the de-wiggled
 * P taken as P_lin). Both versions' damping, version-aware, for the stage's anisotropic two-halo
 * term. */
void hmcode_two_halo_fraction(const struct hmcode *hm, const struct hmcode_info *info, int n_k,
                              const double *k, double *T);

/* P_nl(k) at redshift z from the linear spectra at that z, on the caller's grid k[0..n_k-1]
 * (1/Mpc, strictly increasing, at least 20 points per decade through the BAO range for the 2020
 * de-wiggling, and reaching below 1e-3 and above 1 h/Mpc; beyond its end P is extended with the
 * no-wiggle shape, so give it to k >= 5 h/Mpc for z <= 3). pk_lin is the total matter P (Mpc^3);
 * pk_cb_lin the cold matter (CDM + baryons) P on the same grid when f_nu > 0, and NULL when there are
 * no massive neutrinos (then the cold matter is the total). The haloes (sigma(R), sigma_8, R_nl,
 * n_eff) are always the cold matter's; the 2-halo term is pk_lin.
 *
 * Outputs: pk_nl (n_k values, total matter), and pk_cb_nl (may be NULL) as CLASS v3.3.4 defines it:
 * the same halo model with pk_cb_lin in the 2-halo term (and in sigma_v and the de-wiggling), the
 * one-halo term unchanged, (1 - f_nu)^2 included; with feedback the halo masses compared with M_b
 * are then of the cold density. A halo model of the cold field alone would drop
 * that factor: its one-halo term is larger by 1/(1 - f_nu)^2 (0.9 % for one 0.06 eV neutrino), so
 * P_cb,nl here is CLASS's, not that. info may be NULL.
 *
 * Where sigma(R) < delta_c already at the smallest halo (M_min: no halo the method considers has
 * collapsed, as for a light field's cut-off spectrum), there is no non-linear scale: the outputs are
 * the linear spectra and info->has_scale = 0; the caller decides what to tell the user. Errors name
 * the quantity that failed (a non-positive or non-finite P in or out, with k, z and the version). */
int hmcode_pk_nl(const struct hmcode *hm, double z, int n_k, const double *k, const double *pk_lin,
                 const double *pk_cb_lin, double *pk_nl, double *pk_cb_nl, struct hmcode_info *info,
                 vf_err *err);

#endif
