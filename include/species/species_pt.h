/* The perturbation half of a species (a plug-in, like its background half in species.h).
 *
 * Scalar modes in the synchronous gauge comoving with CDM (Ma & Bertschinger 1995, "MB95"),
 * conformal time tau in Mpc, k in 1/Mpc, densities in CLASS's units (8 pi G/3) rho, Mpc^-2.
 * A mode is a pair (k, gamma_k): the angle between k and the direction of a vector field; species
 * that do not care ignore it.
 *
 * Each species owns n_vars variables, a contiguous slice of the mode's state vector; the driver
 * hands every function the species' own slice. Approximations (tight coupling, radiation streaming,
 * fluid neutrinos) freeze some variables: they keep their last values and are not integrated, and
 * the species replaces them by algebraic expressions in `fluid`, `delta_theta` and `columns`. */
#ifndef VF_SPECIES_PT_H
#define VF_SPECIES_PT_H

#include <math.h>
#include <stddef.h>

#include "background.h"
#include "error.h"
#include "thermodynamics.h"

struct pt_precision;

/* Approximation regime of a mode. The driver finds the switching times once per mode. */
struct pt_approx {
  int tca;    /* photon-baryon tight coupling (Blas, Lesgourgues & Tram 2011, "BLT11", sec. 4) */
  int ufa_ur; /* massless neutrinos truncated to delta, theta, shear (BLT11 sec. 5) */
  int rsa;    /* radiation streaming: photons and massless neutrinos follow the metric (BLT11 sec. 6) */
  unsigned species; /* bit s: species s's own approximation is on (species_pt.approx_time) */
  unsigned species_early; /* bit s: species s's early approximation is on (species_pt.early_approx_until) */
};

/* The synchronous-gauge metric (MB95 eqs. 21a-d) at the current time. */
struct pt_metric {
  double eta, eta_prime, h_prime;
  double k2_alpha;    /* k^2 alpha = (h' + 6 eta')/2 */
  double alpha_prime; /* alpha' = -2 conf_H alpha + eta - (9/2) a^2 sum (rho+p) sigma / k^2 */
  double h_prime_prime; /* h'' = -2 conf_H h' + 2 k^2 eta - 9 a^2 sum delta_p (MB95 eq. 21c) */
  double gw, gw_prime;  /* tensor modes: the wave h of one polarisation and h' (species_pt: tensor_*) */
};

/* One species' stress-energy perturbation (MB95 eq. 22 conventions). */
struct pt_fluid {
  double delta_rho, delta_p, rho_plus_p_theta, rho_plus_p_shear;
};

/* Adiabatic growing mode deep in the radiation era (MB95 eq. 96 with the first matter corrections
 * in om tau, om = a rho_m / sqrt(rho_r)), normalised to curvature R = 1; species pick what they need. */
struct pt_adiabatic {
  double om;         /* 1/Mpc */
  double frac_nu;    /* rho_ur / rho_r */
  double frac_b;     /* rho_b / rho_m */
  double eta;
  double delta_g, theta_g;          /* photons; baryons and CDM follow them */
  double delta_ur, theta_ur, shear_ur, F3_ur;
};

/* Room for a species' own background quantities at the mode's time (species_pt.at_time). */
#define PT_SPECIES_BG 16

/* Everything a species sees of its mode at time tau. Filled by the driver; read-only for species. */
struct pt_mode {
  const struct background *ba;
  const struct thermodynamics *th;
  const struct pt_precision *pr;
  double k, k2;
  double cos_gamma;  /* cos(gamma_k) */
  int index_angle;
  double tau;
  struct bg_point bg;
  struct thermo_point tp;
  struct pt_approx ap;
  struct pt_metric mt;
  int offset[BG_MAX_SPECIES]; /* first variable of species i in the state vector, -1 if none */
  double species_bg[BG_MAX_SPECIES][PT_SPECIES_BG]; /* species_pt.at_time at tau */
  /* The other species' total, for a species with species_pt.after_rest: their stress-energy, their
   * rho + p and their terms of eta', in the current regime (filled before its `fluid`). */
  struct pt_fluid rest;
  double rest_rho_plus_p, rest_eta_prime;
};

struct species_pt {
  /* Number of variables (fixed for a run: may depend on the precision, e.g. l_max). */
  int (*n_vars)(const struct pt_precision *pr);
  /* Name of variable i, e.g. "delta_g", "F_g_5" (messages). */
  void (*var_name)(const struct pt_precision *pr, int i, char *buf, size_t size);
  /* Sets is_active[i] = 1 for the variables integrated in the regime m->ap, 0 for frozen ones. */
  void (*active)(const struct pt_mode *m, int *is_active);
  /* Initial values at m->tau. */
  int (*initial)(const struct pt_mode *m, int is, const struct pt_adiabatic *ic, double *y,
                 vf_err *err);
  /* The regime changed from `from` to m->ap at m->tau (m->mt valid): give the variables that
   * become active their values from the approximation that ends. May be NULL. */
  void (*switch_approx)(const struct pt_mode *m, int is, const struct pt_approx *from, double *y);
  /* Stress-energy perturbation; may use m->mt when fluid_uses_metric says so (the driver then calls
   * it again once the metric is known). `is` is the species' index in ba->type. */
  void (*fluid)(const struct pt_mode *m, int is, const double *y, struct pt_fluid *out);
  /* 1 when `fluid` (and eta_prime) use m->mt beyond eta in the regime m->ap (an approximation);
   * NULL: never. */
  int (*fluid_uses_metric)(const struct pt_mode *m, int is);
  /* d/dtau of the active variables (frozen ones are ignored), given m->mt. */
  int (*derivs)(const struct pt_mode *m, int is, const double *y, double *dy, vf_err *err);
  /* Density contrast and velocity divergence at the sample times (the transfer functions of the
   * mTk files, synchronous gauge). */
  void (*delta_theta)(const struct pt_mode *m, int is, const double *y, double *delta, double *theta);
  int has_theta; /* 0 when theta is zero by the gauge (CDM): no t_ column */
  /* Columns of the perturbation file (CLASS names; CLASS writes them in the Newtonian gauge:
   * alpha = k2_alpha / k2 gives delta_N = delta - 3 (1+w) conf_H alpha, theta_N = theta + k^2 alpha). */
  int (*n_columns)(void);
  const char *(*column_name)(int i);
  void (*columns)(const struct pt_mode *m, int is, const double *y, double *out);

  /* -- added for the vector field; may be NULL -- */
  /* The species' terms of eta' (1/Mpc) in the Einstein 0i equation, for a species that carries a
   * metric shear: k^2 eta' - (3/2) k^2 sigma_par eta = (3/2) a^2 (rho+p) theta (the VFDM paper's eq.
   * einstein_0i_synch) gives (3/2) a^2 (rho+p) theta / k^2 + (3/2) sigma_par eta, computed together
   * because the two cancel outside the horizon. NULL: (3/2) a^2 (rho+p) theta / k^2 from `fluid`.
   * May use m->mt like `fluid`. */
  double (*eta_prime)(const struct pt_mode *m, int is, const double *y);
  /* 1 when the species' initial conditions are valid at m->tau (e.g. a field must not oscillate
   * yet); modes start at the latest time where every species and the driver agree. */
  int (*can_start)(const struct pt_mode *m, int is);
  /* The time from which the species' own approximation holds for this mode (HUGE_VAL: never),
   * asked once per mode at its start (m->tau). From there bit `is` of m->ap.species is set: the
   * driver calls switch_approx, and `active`, `fluid`, `delta_theta`, `columns` see the bit. */
  double (*approx_time)(const struct pt_mode *m, int is);
  /* The time until which the species' early approximation holds for this mode (at most m->tau:
   * none), asked once per mode at its start (m->tau). Until then bit `is` of m->ap.species_early
   * is set, and `active`, `fluid`, `delta_theta`, `columns` see it; at its end the driver calls
   * switch_approx. May be NULL. */
  double (*early_approx_until)(const struct pt_mode *m, int is);
  /* Modes per decade the species needs at k (1/Mpc), e.g. around a Jeans scale where its spectra
   * change fast; the k list takes the largest of these and its own density. May be NULL. */
  double (*k_density)(const struct background *ba, int is, double k);
  /* The species' own background quantities at m->tau (at most PT_SPECIES_BG doubles into bg), for
   * its other functions to read from m->species_bg[is]: the driver calls it whenever the mode's
   * time changes, instead of each function computing them again (the fields' sin and cos of
   * theta). May be NULL. */
  void (*at_time)(const struct pt_mode *m, int is, double *bg);
  /* For a species whose number of variables depends on its own input (momentum nodes of a
   * non-cold relic): used instead of n_vars and var_name when non-NULL. */
  int (*n_vars_of)(const struct background *ba, int is);
  void (*var_name_of)(const struct background *ba, int is, int i, char *buf, size_t size);

  /* -- isocurvature initial modes (ic = ad, <iso_name>, perturbations.c); NULL: none -- */
  /* The name of the species' own initial mode in the `ic` list (CLASS's spirit: cdi, ...), e.g. "vfi". */
  const char *iso_name;
  /* Sets that mode at m->tau in the species' variables y (zeros; the other species and the metric start at zero)
   * with unit amplitude: the stage integrates it alone and weights its transfers by iso_weights (CLASS's way). */
  int (*iso_initial)(const struct pt_mode *m, int is, double *y, vf_err *err);
  /* Its weights at mode k (1/Mpc), from the species' own keys: the mode's amplitude per unit R of the primordial
   * spectrum is split into the part correlated with R (times the correlation c when with_adiabatic; all of it
   * without) and the uncorrelated rest (sqrt(1 - c^2) of it, 0 without the adiabatic mode): the transfers are
   * T_0 = T_ad + correlated T_iso and T_1 = uncorrelated T_iso, P = P_R (T_0^2 + T_1^2) (pt->n_comp). */
  void (*iso_weights)(const struct background *ba, int is, double k, int with_adiabatic, double *correlated,
                      double *uncorrelated);

  /* For d P / d ln a_* (epoch_derivative.h): replaces the species' adiabatic initial variables y (from ic) by
   * their derivative with respect to ln a_* (vf_frozen_mode_epoch); the species without it, and the metric,
   * do not depend on a_* and start at zero. NULL: none. */
  int (*epoch_derivative)(const struct pt_mode *m, int is, const struct pt_adiabatic *ic, double *y, vf_err *err);

  /* -- added for the dark-energy fluid -- */
  /* 1 for a species whose perturbations follow from the sum of all the others (m->rest): the PPF
   * dark energy (Hu & Sawicki 2007; Fang, Hu & Lewis 2008), whose comoving density is set by the
   * others' momentum and the metric. The driver asks its `fluid` after every other species', and
   * m->rest is current in its `derivs`, `delta_theta` and `columns`. */
  int after_rest;

  /* -- tensor modes (modes = t, perturbations_tensor.c); tensor_n_vars NULL: the species has no
   * tensor perturbation (matter, Lambda, the fields: no anisotropic stress at linear order) --
   * One polarisation h of h_ij (CLASS's normalisation) obeys
   *   h'' = -2 conf_H h' - k^2 h + sum_s tensor_stress_s,
   * tensor_stress = -4 sqrt(6) a^2 (8 pi G/3) [rho F_0/15 + 2 F_2/21 + F_4/35] for a radiation-like
   * species with temperature multipoles F_l (the anisotropic stress of Weinberg 2004 eq. 2, in the
   * variables of Tram & Lesgourgues 2013). The species see h and h' in m->mt.gw, m->mt.gw_prime and
   * m->ap (tca, rsa: the same switches as the scalar modes). */
  int (*tensor_n_vars)(const struct background *ba, int is, const struct pt_precision *pr);
  void (*tensor_var_name)(const struct background *ba, int is, const struct pt_precision *pr, int i, char *buf,
                          size_t size);
  /* is_active as `active`; NULL: all active */
  void (*tensor_active)(const struct pt_mode *m, int is, int *is_active);
  /* as switch_approx; may be NULL */
  void (*tensor_switch_approx)(const struct pt_mode *m, int is, const struct pt_approx *from, double *y);
  /* Initial values outside the horizon, given dh = h - h_ini = c (k tau)^2 h_ini (the driver's series:
   * perturbations_tensor.c); NULL: all 0. */
  void (*tensor_initial)(const struct pt_mode *m, int is, double dh, double *y);
  void (*tensor_derivs)(const struct pt_mode *m, int is, const double *y, double *dy);
  double (*tensor_stress)(const struct pt_mode *m, int is, const double *y);

  /* -- gravitational waves sourced by the scalar modes (output = gw, perturbations_gw.c); NULL: none --
   * In a sheared background (the vector field's Bianchi I) a scalar mode sources the + polarisation
   * H of h_ij: H'' + 2 conf_H H' + k^2 H = sum_s gw_source_s. The species' term at m->tau from its slice
   * y (m->mt valid), read at the scalar mode's accepted steps. */
  double (*gw_source)(const struct pt_mode *m, int is, const double *y);
  /* The time (Mpc) from which that term changes only as fast as the expansion (no oscillation of its
   * own): the waves are handed to their adiabatic invariant no earlier. NULL: from the start. */
  double (*gw_source_smooth_from)(const struct background *ba, int is);
  /* The angular frequency (1/Mpc) at which that term oscillates at m->tau, 0 when it does not (the field
   * before its cut-off): the term is then also read between the steps, at gw_points_per_period points per
   * period of the solver's dense output. NULL: never. */
  double (*gw_source_frequency)(const struct pt_mode *m, int is);
};

/* Spatial curvature in the scalar hierarchies (Tram & Lesgourgues 2013, Lesgourgues & Tram 2014):
 * with k^2 the eigenvalue of the Laplacian, multipoles l-1 and l couple through
 * s_l = sqrt(1 - (l^2 - 1) K / k^2) (1 when flat; s_1 = 1), and the truncation's 1/tau becomes
 * k cot_K = sqrt|K| / tan(sqrt|K| tau) (tanh when K < 0), written f / tau with
 * f = sqrt|K| tau / tan(sqrt|K| tau), exactly 1 when flat (so flat runs round as before). */
static inline double pt_s_l(const struct pt_mode *m, int l) {
  if (m->ba->K == 0) return 1.;
  double v = 1. - m->ba->K * (l * l - 1.) / m->k2;
  return v > 0 ? sqrt(v) : 0.;
}

static inline double pt_truncation_factor(const struct pt_mode *m) {
  const double K = m->ba->K;
  if (K == 0) return 1.;
  double r = sqrt(fabs(K)) * m->tau;
  return K > 0 ? r / tan(r) : r / tanh(r);
}

/* The free-streaming part of a scalar hierarchy with curvature for 1 <= l <= l_max, at speed v (q k / eps
 * for a massive relic): F_l' = v/(2l+1) (l s_l F_{l-1} - (l+1) s_{l+1} F_{l+1}), truncated as
 * F_lmax' = v F_{lmax-1} - (l_max + 1) k cot_K F_lmax (CLASS's closure). Adds to dF. */
static inline void pt_stream_hierarchy_curved(const struct pt_mode *m, double v, const double *F, double *dF, int l_max) {
  double s_lo = 1., s_hi;
  for (int l = 1; l < l_max; l++) {
    s_hi = pt_s_l(m, l + 1);
    dF[l] += v / (2. * l + 1.) * (l * s_lo * F[l - 1] - (l + 1.) * s_hi * F[l + 1]);
    s_lo = s_hi;
  }
  dF[l_max] += v * F[l_max - 1] - (l_max + 1.) * pt_truncation_factor(m) / m->tau * F[l_max];
}

/* The free-streaming part of a tensor (or scalar) hierarchy for 1 <= l <= l_max, at speed v (k, or
 * q k / eps): F_l' = v/(2l+1) (l F_{l-1} - (l+1) F_{l+1}), truncated at l_max as MB95 eq. 51,
 * F_lmax' = v F_{lmax-1} - (l_max + 1) F_lmax / tau. Adds to dF. */
static inline void pt_stream_hierarchy(double v, double tau, const double *F, double *dF, int l_max) {
  for (int l = 1; l < l_max; l++) dF[l] += v / (2. * l + 1.) * (l * F[l - 1] - (l + 1.) * F[l + 1]);
  dF[l_max] += v * F[l_max - 1] - (l_max + 1.) / tau * F[l_max];
}

#endif
