/* CLASS's own keys, so that CLASS's input files are read as CLASS reads them: the choices (output,
 * modes, ic, gauge, format, ...) with what is available here, the keys whose value is what vfclass
 * computes anyway (accepted with one note), the parameters of CLASS options that are not selected
 * and the precision parameters of CLASS algorithms vfclass does not have (listed once as not used).
 * Every problem is recorded with ini_problem, so one run lists all of them. */
#include "input.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---- choices ---------------------------------------------------------------------------------
 * available: what vfclass computes; others: CLASS's other values, which are
 * errors saying what is available. Values are blank-separated; `list` keys take several. */
static const struct {
  const char *key;
  int list, case_sensitive;
  const char *available, *others;
} choices[] = {
    {"output", 1, 1, "mPk mTk vTk mPk_multipoles mPk_fit vbc tCl pCl lCl gw", "nCl dCl sCl dTk Sd"},
    {"modes", 1, 0, "s t", "v"},
    {"ic", 1, 0, "ad vfi", "bi cdi nid niv"},
    {"gauge", 0, 0, "synchronous sync", "newtonian newt"},
    {"format", 0, 0, "class camb", ""},
    {"P_k_ini type", 0, 1, "analytic_Pk", "inflation_V inflation_H inflation_V_end two_scales external_Pk"},
    {"Pk_ini_type", 0, 1, "analytic_Pk", "inflation_V inflation_H inflation_V_end two_scales external_Pk"},
    {"varying_fundamental_constants", 0, 0, "none", "instantaneous"},
    {"fluid_equation_of_state", 0, 0, "CLP", "EDE"},
};

static int word_in(const char *words, const char *w, size_t n, int case_sensitive) {
  for (const char *p = words; *p;) {
    while (*p == ' ') p++;
    const char *b = p;
    while (*p && *p != ' ') p++;
    if ((size_t)(p - b) == n && (case_sensitive ? strncmp(b, w, n) : strncasecmp(b, w, n)) == 0) return 1;
  }
  return 0;
}

static void check_choice(struct ini *ini, size_t c) {
  const struct ini_entry *e = ini_lookup(ini, choices[c].key);
  if (e == NULL) return;
  const char *p = e->value;
  while (*p) {
    while (*p == ',' || isspace((unsigned char)*p)) p++;
    const char *b = p;
    while (*p && (choices[c].list ? *p != ',' && !isspace((unsigned char)*p) : 1)) p++;
    size_t n = (size_t)(p - b);
    while (n > 0 && isspace((unsigned char)b[n - 1])) n--;
    if (n == 0) continue;
    char item[128];
    snprintf(item, sizeof item, "%.*s", (int)(n < 127 ? n : 127), b);
    if (word_in(choices[c].available, b, n, choices[c].case_sensitive))
      continue;
    else if (word_in(choices[c].others, b, n, choices[c].case_sensitive))
      ini_problem(ini, NULL, "%s:%d: key '%s': '%s' is not computed by vfclass; available: %s", e->file, e->line,
                  e->key, item, choices[c].available);
    else if (word_in(choices[c].available, b, n, 0))
      ini_problem(ini, NULL, "%s:%d: key '%s': unknown value '%s' (the names are case-sensitive); available: %s",
                  e->file, e->line, e->key, item, choices[c].available);
    else
      ini_problem(ini, NULL, "%s:%d: key '%s': unknown value '%s'; available: %s", e->file, e->line, e->key, item,
                  choices[c].available);
  }
}

/* ---- keys whose value is what vfclass computes anyway ----------------------------------------
 * values: the accepted values ("0": numerically zero; "*": any); another value is an error. */
static const struct {
  const char *key, *values, *what;
} same[] = {
    {"write warnings", "*", "warnings file"},
    {"write_warnings", "*", "warnings file"},
    {"overwrite_root", "*", "root handling (files are always overwritten)"},
    {"write_exotic_injection", "no", "exotic energy injection file"},
    {"write_distortions", "no", "spectral distortions file"},
    {"input_verbose", "*", "verbosity of a stage vfclass does not have"},
    {"harmonic_verbose", "*", "verbosity of the harmonic stage (it prints nothing)"},
    {"lensing_verbose", "*", "verbosity of the lensing stage (it prints nothing)"},
    {"distortions_verbose", "*", "verbosity of a stage vfclass does not have"},
    {"Omega_dcdmdr", "0", "decaying dark matter"},
    {"omega_dcdmdr", "0", "decaying dark matter"},
    {"Omega_ini_dcdm", "0", "decaying dark matter"},
    {"omega_ini_dcdm", "0", "decaying dark matter"},
    {"Gamma_dcdm", "0", "decaying dark matter"},
    {"tau_dcdm", "0", "decaying dark matter"},
    {"f_idm", "0", "interacting dark matter"},
    {"a_idm_dr", "0", "interacting dark matter and radiation"},
    {"N_idr", "0", "interacting dark radiation"},
    {"xi_idr", "0", "interacting dark radiation"},
    {"cross_idm_b", "0", "dark matter - baryon scattering"},
    {"u_idm_g", "0", "dark matter - photon scattering"},
    {"DM_annihilation_efficiency", "0", "dark matter annihilation"},
    {"DM_annihilation_cross_section", "0", "dark matter annihilation"},
    {"DM_annihilation_mass", "0", "dark matter annihilation"},
    {"DM_decay_fraction", "0", "dark matter decay"},
    {"DM_decay_Gamma", "0", "dark matter decay"},
    {"PBH_evaporation_fraction", "0", "primordial black holes"},
    {"PBH_accretion_fraction", "0", "primordial black holes"},
    {"annihilation", "0", "dark matter annihilation (CLASS 2)"},
    {"decay", "0", "dark matter decay (CLASS 2)"},
    {"sd_add_y", "0", "spectral distortions"},
    {"sd_add_mu", "0", "spectral distortions"},
    {"compute_damping_scale", "no", "the photon damping scale"},
};

static int accepted(const char *values, const char *value) {
  if (strcmp(values, "*") == 0) return 1;
  if (strcmp(values, "0") == 0) {
    char *end;
    double v = strtod(value, &end);
    while (isspace((unsigned char)*end)) end++;
    return end != value && *end == '\0' && v == 0;
  }
  /* CLASS's flags: a word starting with n is no */
  if (strcmp(values, "no") == 0) return tolower((unsigned char)value[0]) == 'n';
  return strcasecmp(values, value) == 0;
}

/* ---- parameters of CLASS options not selected here (each option itself is checked above or by
 * its reader: selecting it is an error), and CLASS's precision parameters of algorithms vfclass
 * does not have ------------------------------------------------------------------------------- */
static const char *const not_used[] = {
    /* vector modes */
    "l_max_vectors",
    /* isocurvature initial conditions */
    "f_bi", "n_bi", "alpha_bi", "f_cdi", "n_cdi", "alpha_cdi", "f_nid", "n_nid", "alpha_nid", "f_niv", "n_niv",
    "alpha_niv", "c_ad_bi", "c_ad_cdi", "c_ad_nid", "c_ad_niv", "c_bi_cdi", "c_bi_nid", "c_bi_niv", "c_cdi_nid",
    "c_cdi_niv", "c_nid_niv",
    /* primordial spectra other than analytic_Pk */
    "potential", "V_0", "V_1", "V_2", "V_3", "V_4", "H_0", "H_1", "H_2", "H_3", "H_4", "phi_end", "Vparam0",
    "Vparam1", "Vparam2", "Vparam3", "Vparam4", "full_potential", "ln_aH_ratio", "N_star", "inflation_behavior",
    "k1", "k2", "P_{RR}^1", "P_{RR}^2", "P_{II}^1", "P_{II}^2", "P_{RI}^1", "|P_{RI}^2|", "special_iso", "command",
    "custom1", "custom2", "custom3", "custom4", "custom5", "custom6", "custom7", "custom8", "custom9", "custom10",
    /* reionization other than reio_camb */
    "binned_reio_num", "binned_reio_z", "binned_reio_xe", "binned_reio_step_sharpness", "many_tanh_num",
    "many_tanh_z", "many_tanh_xe", "many_tanh_width", "reio_inter_num", "reio_inter_z", "reio_inter_xe",
    /* HyRec, varying constants */
    "recfast_photoion_dependence", "varying_transition_redshift", "varying_alpha", "varying_me",
    "bbn_alpha_sensitivity",
    /* massive neutrinos: CLASS's options that are not here */
    "ncdm_psd_filenames",
    "ncdm_psd_parameters", "use_ncdm_psd_files", "ncdm_quadrature_strategy", "ncdm_maximum_q",
    "ncdm_N_momentum_bins",
    /* early dark energy (fluid_equation_of_state = EDE) */
    "Omega_EDE",
    /* interacting dark matter and radiation */
    "m_idm", "stat_f_idr", "nindex_idm_dr", "n_index_idm_dr", "idr_nature", "b_idr", "alpha_idm_dr", "beta_idr",
    "n_index_idm_b", "n_index_idm_g",
    /* exotic energy injection */
    "DM_annihilation_variation", "DM_annihilation_z", "DM_annihilation_zmax", "DM_annihilation_zmin",
    "DM_annihilation_f_halo", "DM_annihilation_z_halo", "PBH_evaporation_mass", "PBH_accretion_mass",
    "PBH_accretion_recipe", "PBH_accretion_relative_velocities", "PBH_accretion_ADAF_delta",
    "PBH_accretion_eigenvalue", "f_eff_type", "chi_type",
    /* CLASS's no-wiggle spectra and HMcode's wiggle sampling */
    "nk_wiggle", "analytic_nowiggle", "numerical_nowiggle", "extrapolation_method",
    /* CMB lensing and number counts */
    "lcmb_rescale", "lcmb_tilt", "lcmb_pivot", "A_L", "want_lcmb_full_limber", "selection", "selection_mean",
    "selection_width", "selection_bias", "selection_magnification_bias", "non_diagonal", "dNdz_selection",
    "dNdz_evolution",
    /* spectral distortions */
    "sd_branching_approx", "sd_PCA_size", "sd_detector_name", "sd_only_exotic", "sd_include_g_distortion",
    "include_SZ_effect",
    /* CLASS's precision parameters of algorithms vfclass does not have */
    "background_Nloga", "background_evolver", "background_integration_stepsize", "tol_initial_Omega_r",
    "tol_M_ncdm", "tol_ncdm", "tol_ncdm_synchronous", "tol_ncdm_newtonian", "tol_ncdm_bg", "tol_ncdm_initial_w",
    "tol_tau_eq", "Omega0_cdm_min_synchronous", "tol_shooting_deltax", "tol_shooting_deltaF",
    "tol_shooting_deltax_rel", "tol_fraction_accuracy", "M_nfsm_threshold", "safe_phi_scf", "sBBN_file",
    "thermo_z_initial", "thermo_z_initial_if_idm", "thermo_z_linear", "thermo_Nz_lin", "thermo_Nz_log",
    "thermo_evolver", "thermo_integration_stepsize", "thermo_rate_smoothing_radius", "z_end_reco_test",
    "primordial_black_hole_Nz", "noninjection_Nz_log", "noninjection_Nk_acc_diss", "k_min_acc_diss",
    "k_max_acc_diss", "z_wkb_acc_diss", "recfast_Heswitch", "recfast_Hswitch", "recfast_z_He_1",
    "recfast_delta_z_He_1", "recfast_z_He_2", "recfast_delta_z_He_2", "recfast_z_He_3", "recfast_delta_z_He_3",
    "recfast_z_early_H_recombination", "recfast_delta_z_early_H_recombination", "recfast_z_full_H_recombination",
    "recfast_delta_z_full_H_recombination", "recfast_delta_z_reio", "recfast_x_He0_trigger",
    "recfast_x_He0_trigger2", "recfast_x_He0_trigger_delta", "recfast_x_H0_trigger", "recfast_x_H0_trigger2",
    "recfast_x_H0_trigger_delta", "recfast_H_frac", "recfast_z_switch_late", "recfast_Nz0", "hyrec_path",
    "reionization_sampling", "chi_z_Galli", "z_start_chi_approx", "k_max_tau0_over_l_max", "k_step_sub",
    "k_step_super", "k_step_transition", "k_step_super_reduction", "idmdr_boost_k_per_decade_for_pk",
    "tight_coupling_trigger_tau_c_over_tau_dmu_idm_g", "tight_coupling_trigger_tau_c_over_tau_R_idm_b",
    "start_sources_at_tau_c_over_tau_h", "tight_coupling_approximation",
    "idm_dr_tight_coupling_trigger_tau_c_over_tau_k", "idm_dr_tight_coupling_trigger_tau_c_over_tau_h", "l_max_dr",
    "l_max_idr", "curvature_ini", "entropy_ini",
    "gw_ini", "perturbations_integration_stepsize", "perturb_sampling_stepsize",
    "perturbations_sampling_boost_above_age_fraction", "tol_perturb_integration",
    "tol_tau_approx", "radiation_streaming_approximation", "idr_streaming_approximation",
    "idr_streaming_trigger_tau_over_tau_k", "idr_streaming_trigger_tau_c_over_tau", "ur_fluid_approximation",
    "neglect_CMB_sources_below_visibility",
    "evolver", "k_per_decade_primordial", "primordial_inflation_ratio_min", "primordial_inflation_ratio_max",
    "primordial_inflation_phi_ini_maxit", "primordial_inflation_pt_stepsize", "primordial_inflation_bg_stepsize",
    "primordial_inflation_tol_integration", "primordial_inflation_attractor_precision_pivot",
    "primordial_inflation_attractor_precision_initial", "primordial_inflation_attractor_maxit",
    "primordial_inflation_tol_curvature", "primordial_inflation_aH_ini_target", "primordial_inflation_end_dphi",
    "primordial_inflation_end_logstep", "primordial_inflation_small_epsilon",
    "primordial_inflation_small_epsilon_tol", "primordial_inflation_extra_efolds", 
    "hyper_x_min", "hyper_sampling_flat", "hyper_sampling_curved_low_nu", "hyper_sampling_curved_high_nu",
    "hyper_nu_sampling_step", "hyper_phi_min_abs", "hyper_x_tol", "hyper_flat_approximation_nu", 
    "q_logstep_spline", "q_logstep_open", "q_logstep_trapzd", "q_numstep_transition", "q_logstep_limber",
    "k_max_limber_over_l_max_scalars", "transfer_neglect_delta_k_S_t0", "transfer_neglect_delta_k_S_t1",
    "transfer_neglect_delta_k_S_t2", "transfer_neglect_delta_k_S_e", "transfer_neglect_delta_k_V_t1",
    "transfer_neglect_delta_k_V_t2", "transfer_neglect_delta_k_V_e", "transfer_neglect_delta_k_V_b",
    "transfer_neglect_delta_k_T_t2", "transfer_neglect_delta_k_T_e", "transfer_neglect_delta_k_T_b",
    "transfer_neglect_late_source", "l_switch_limber_for_nc_local_over_z",
    "l_switch_limber_for_nc_los_over_z", "selection_cut_at_sigma", "selection_sampling",
    "selection_sampling_bessel", "selection_sampling_bessel_los", "selection_tophat_edge", "sigma_k_per_decade",
    "k_max_for_pk_sigma8_min", "k_max_for_pk_sigma8_max", "pk_eq_z_max", "pk_eq_Nzlog",
    "pk_eq_tol", "hmcode_max_k_extra", "hmcode_tol_sigma", "n_hmcode_tables", "rmin_for_sigtab",
    "rmax_for_sigtab", "ainit_for_growtab", "amax_for_growtab", "nsteps_for_p1h_integral", "mmin_for_p1h_integral",
    "mmax_for_p1h_integral", "accurate_lensing", "tol_gauss_legendre",
    "sd_z_min", "sd_z_max", "sd_z_size", "sd_x_min", "sd_x_max", "sd_x_size", "tol_sd_detector",
    "sd_external_path",
};

/* The keys of one note in the order of the input: "key (file:line), key (file:line), ..." */
static int by_place(const void *a, const void *b) {
  const struct ini_entry *x = *(const struct ini_entry *const *)a, *y = *(const struct ini_entry *const *)b;
  return x->load != y->load ? x->load - y->load : x->line - y->line;
}

#define NOTE_MAX_KEYS 40

static void note_keys(struct ini *ini, const char *what, const struct ini_entry **keys, int n) {
  if (n == 0) return;
  qsort(keys, (size_t)n, sizeof keys[0], by_place);
  char list[4 * 1024] = "";
  size_t len = 0;
  for (int i = 0; i < n && i < NOTE_MAX_KEYS && len < sizeof list; i++)
    len += (size_t)snprintf(list + len, sizeof list - len, "%s%s (%s:%d)", i ? ", " : "", keys[i]->key,
                            keys[i]->file, keys[i]->line);
  if (n > NOTE_MAX_KEYS && len < sizeof list) snprintf(list + len, sizeof list - len, ", ...");
  ini_note(ini, "%s (%d): %s", what, n, list);
}

void input_check_class_keys(struct ini *ini) {
  for (size_t c = 0; c < sizeof choices / sizeof choices[0]; c++) check_choice(ini, c);

  const struct ini_entry *same_keys[sizeof same / sizeof same[0]];
  const struct ini_entry *unused_keys[sizeof not_used / sizeof not_used[0]];
  int n_same = 0, n_unused = 0;
  for (size_t i = 0; i < sizeof same / sizeof same[0]; i++) {
    const struct ini_entry *e = ini_lookup(ini, same[i].key);
    if (e == NULL) continue;
    if (!accepted(same[i].values, e->value))
      ini_problem(ini, NULL, "%s:%d: key '%s': '%s' is not supported: vfclass has no %s (only %s = %s)", e->file,
                  e->line, e->key, e->value, same[i].what, e->key, same[i].values);
    else
      same_keys[n_same++] = e;
  }
  for (size_t i = 0; i < sizeof not_used / sizeof not_used[0]; i++) {
    const struct ini_entry *e = ini_lookup(ini, not_used[i]);
    if (e != NULL) unused_keys[n_unused++] = e;
  }
  note_keys(ini, "accepted, their values are what vfclass computes anyway", same_keys, n_same);
  note_keys(ini, "not used, CLASS parameters of options not selected here or precision parameters of CLASS "
                 "algorithms vfclass does not have", unused_keys, n_unused);
}
