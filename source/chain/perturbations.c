/* Perturbation stage: input keys, the state-vector layout from the species table, where the time
 * table starts (perturbations_table.c builds it), the mode list and sample times, and the parallel
 * loop over modes (perturbations_mode.c integrates one). */
#include "perturbations.h"
#include "perturbations_mode.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "constants.h"
#include "spline.h"

static void precision_defaults(struct pt_precision *pr) {
  pr->tol = 3e-6; /* CLASS: 1e-5; here that leaves 0.05 % noise in P(k) */
  pr->tol_perturbations_abs_over_rel = 0.01;
  pr->tol_newton = 1e-2; /* 0.5 (MATLAB's) lets a 1e-9 change of the cosmology move P by 4e-5 */
  pr->start_small_k_at_tau_c_over_tau_h = 0.0003; /* CLASS: 0.0015; converges P at z = 1020 */
  pr->start_large_k_at_tau_h_over_tau_k = 0.07;
  pr->tight_coupling_trigger_tau_c_over_tau_h = 0.005; /* CLASS: 0.015; EE at l ~ 20-30 needs this */
  pr->tight_coupling_trigger_tau_c_over_tau_k = 0.01;
  pr->radiation_streaming_trigger_tau_over_tau_k = 45;
  pr->radiation_streaming_trigger_tau_c_over_tau = 5;
  pr->ur_fluid_trigger_tau_over_tau_k = 45; /* CLASS: 30, with l_max_ur = 17 (0.1 % in P at k ~ 5 h/Mpc) */
  pr->l_max_g = 12;
  pr->l_max_pol_g = 10;
  pr->l_max_ur = 30;
  pr->k_min_tau0 = 0.1;
  pr->k_per_decade_for_pk = 10;
  pr->k_per_decade_for_bao = 70;
  pr->k_bao_center = 3;
  pr->k_bao_width = 4;
  pr->k_max_over_k_pk_max = 1.1;
  pr->time_table_size = 3000;
  pr->a_min_table = 1e-10;
  pr->z_pk_grid_step = 0.1; /* P(k, z) splined in z to 1e-5 where P/P_LCDM >= 0.1 (z = 0 ... 1020) */
  pr->cmb_k_per_decade = 40;
  pr->cmb_k_step_rs = 0.05;
  pr->cmb_k_max_tau0_over_l_max = 1.5;
  pr->cmb_k_l_margin = 1000;
  pr->cmb_k_l_floor = 3000;
  pr->cmb_k_max_lensing_over_l_max = 0.8;
  pr->cmb_k_per_decade_lensing = 15;
  pr->cmb_kappa_start = 15;
  pr->cmb_tau_step_rec = 3.0;
  pr->cmb_tau_step_late = 0.008;
  pr->cmb_tau_step_visibility = 0.1;
  pr->l_max_g_ten = 12; /* CLASS: 5, 5 and l_max_ur; see explanatory.ini for what these leave */
  pr->l_max_pol_g_ten = 10;
  pr->l_max_ur_ten = 16;
  pr->tensor_method = PT_TENSOR_EXACT;
  pr->tensor_k_max_tau0_over_l_max = 3; /* CLASS's cl_ref.pre; explanatory.ini: the tail beyond */
  pr->tensor_tau_points_per_period = 3;
  pr->tensor_k_step_rs = 0.035;
  pr->gw_wkb_k_tau = 100; /* the invariant's error there: O((k tau)^-2) = 1e-4 */
  pr->gw_points_per_period = 32; /* a cubic spline's error there: 2e-5 of the swing */
}

static int read_positive(struct ini *ini, const char *key, double *value, vf_err *err) {
  int found;
  VF_TRY(err, ini_get_double(ini, key, value, &found, err));
  char where[256];
  VF_CHECK(err, *value > 0 && isfinite(*value), "%s: %g must be positive",
           ini_where(ini, key, where, sizeof where), *value);
  return VF_OK;
}

static int read_lmax(struct ini *ini, const char *key, int *value, vf_err *err) {
  int found;
  VF_TRY(err, ini_get_int(ini, key, value, &found, err));
  char where[256];
  VF_CHECK(err, *value >= 4 && *value <= 1000, "%s: %d must be in [4, 1000]",
           ini_where(ini, key, where, sizeof where), *value);
  return VF_OK;
}

static int read_precision(struct pt_precision *pr, struct ini *ini, vf_err *err) {
  const struct {
    const char *key;
    double *value;
  } reals[] = {
      {"tol_perturbations_integration", &pr->tol},
      {"tol_perturbations_abs_over_rel", &pr->tol_perturbations_abs_over_rel},
      {"tol_perturbations_newton", &pr->tol_newton},
      {"start_small_k_at_tau_c_over_tau_h", &pr->start_small_k_at_tau_c_over_tau_h},
      {"start_large_k_at_tau_h_over_tau_k", &pr->start_large_k_at_tau_h_over_tau_k},
      {"tight_coupling_trigger_tau_c_over_tau_h", &pr->tight_coupling_trigger_tau_c_over_tau_h},
      {"tight_coupling_trigger_tau_c_over_tau_k", &pr->tight_coupling_trigger_tau_c_over_tau_k},
      {"radiation_streaming_trigger_tau_over_tau_k", &pr->radiation_streaming_trigger_tau_over_tau_k},
      {"radiation_streaming_trigger_tau_c_over_tau", &pr->radiation_streaming_trigger_tau_c_over_tau},
      {"ur_fluid_trigger_tau_over_tau_k", &pr->ur_fluid_trigger_tau_over_tau_k},
      {"k_min_tau0", &pr->k_min_tau0},
      {"k_per_decade_for_pk", &pr->k_per_decade_for_pk},
      {"k_per_decade_for_bao", &pr->k_per_decade_for_bao},
      {"k_bao_center", &pr->k_bao_center},
      {"k_bao_width", &pr->k_bao_width},
      {"k_max_over_k_pk_max", &pr->k_max_over_k_pk_max},
      {"perturbations_a_min_table", &pr->a_min_table},
      {"cmb_k_per_decade", &pr->cmb_k_per_decade},
      {"cmb_k_step_rs", &pr->cmb_k_step_rs},
      {"cmb_k_max_tau0_over_l_max", &pr->cmb_k_max_tau0_over_l_max},
      {"cmb_k_l_margin", &pr->cmb_k_l_margin},
      {"cmb_k_l_floor", &pr->cmb_k_l_floor},
      {"cmb_k_max_lensing_over_l_max", &pr->cmb_k_max_lensing_over_l_max},
      {"cmb_k_per_decade_lensing", &pr->cmb_k_per_decade_lensing},
      {"cmb_kappa_start", &pr->cmb_kappa_start},
      {"cmb_tau_step_rec", &pr->cmb_tau_step_rec},
      {"cmb_tau_step_late", &pr->cmb_tau_step_late},
      {"cmb_tau_step_visibility", &pr->cmb_tau_step_visibility},
      {"tensor_k_max_tau0_over_l_max", &pr->tensor_k_max_tau0_over_l_max},
      {"tensor_tau_points_per_period", &pr->tensor_tau_points_per_period},
      {"tensor_k_step_rs", &pr->tensor_k_step_rs},
      {"gw_wkb_k_tau", &pr->gw_wkb_k_tau},
      {"gw_points_per_period", &pr->gw_points_per_period},
  };
  for (size_t i = 0; i < sizeof reals / sizeof reals[0]; i++)
    VF_TRY(err, read_positive(ini, reals[i].key, reals[i].value, err));
  char where[256];
  VF_CHECK(err, pr->tol < 1e-2, "%s: must be below 1e-2",
           ini_where(ini, "tol_perturbations_integration", where, sizeof where));
  VF_CHECK(err, pr->tol_newton <= 0.5, "%s: must be at most 0.5",
           ini_where(ini, "tol_perturbations_newton", where, sizeof where));
  VF_CHECK(err, pr->k_bao_width > 1, "%s: must be above 1", ini_where(ini, "k_bao_width", where, sizeof where));
  VF_CHECK(err, pr->k_max_over_k_pk_max >= 1, "%s: must be at least 1",
           ini_where(ini, "k_max_over_k_pk_max", where, sizeof where));
  VF_CHECK(err, pr->a_min_table < 1e-6, "%s: must be below 1e-6",
           ini_where(ini, "perturbations_a_min_table", where, sizeof where));
  pr->a_min_table_given = ini_lookup(ini, "perturbations_a_min_table") != NULL;
  VF_TRY(err, read_lmax(ini, "l_max_g", &pr->l_max_g, err));
  VF_TRY(err, read_lmax(ini, "l_max_pol_g", &pr->l_max_pol_g, err));
  pr->l_max_g_given = ini_lookup(ini, "l_max_g") != NULL;
  pr->l_max_pol_g_given = ini_lookup(ini, "l_max_pol_g") != NULL;
  VF_TRY(err, read_lmax(ini, "l_max_ur", &pr->l_max_ur, err));
  VF_TRY(err, read_lmax(ini, "l_max_g_ten", &pr->l_max_g_ten, err));
  VF_TRY(err, read_lmax(ini, "l_max_pol_g_ten", &pr->l_max_pol_g_ten, err));
  VF_TRY(err, read_lmax(ini, "l_max_ur_ten", &pr->l_max_ur_ten, err));
  char method[64] = "";
  int found;
  VF_TRY(err, ini_get_string(ini, "tensor method", method, sizeof method, &found, err));
  if (!found) VF_TRY(err, ini_get_string(ini, "tensor_method", method, sizeof method, &found, err));
  if (found) {
    const char *key = ini_lookup(ini, "tensor method") != NULL ? "tensor method" : "tensor_method";
    VF_CHECK(err, strcmp(method, "photons") == 0 || strcmp(method, "exact") == 0,
             "%s: '%s': available: photons (no neutrino stress), exact (massless and massive neutrinos); CLASS's "
             "massless approximation of massive neutrinos is not computed", ini_where(ini, key, where, sizeof where), method);
    pr->tensor_method = strcmp(method, "photons") == 0 ? PT_TENSOR_PHOTONS : PT_TENSOR_EXACT;
  }
  VF_TRY(err, ini_get_int(ini, "perturbations_time_table_size", &pr->time_table_size, &found, err));
  VF_CHECK(err, pr->time_table_size >= 100 && pr->time_table_size <= 1000000, "%s: must be in [100, 1e6]",
           ini_where(ini, "perturbations_time_table_size", where, sizeof where));
  VF_TRY(err, ini_get_double(ini, "z_pk_grid_step", &pr->z_pk_grid_step, &found, err));
  VF_CHECK(err, pr->z_pk_grid_step > 0 && pr->z_pk_grid_step <= 1, "%s: %g must be in (0, 1]",
           ini_where(ini, "z_pk_grid_step", where, sizeof where), pr->z_pk_grid_step);
  VF_CHECK(err, pr->cmb_tau_step_late < 0.5, "%s: must be below 0.5",
           ini_where(ini, "cmb_tau_step_late", where, sizeof where));
  VF_CHECK(err, pr->cmb_kappa_start >= 5, "%s: must be at least 5", ini_where(ini, "cmb_kappa_start", where, sizeof where));
  /* CLASS samples its sources in time with this step; ours are sampled by cmb_tau_step_* */
  double unused_step;
  VF_TRY(err, ini_get_double(ini, "perturbations_sampling_stepsize", &unused_step, &found, err));
  if (found)
    ini_note(ini, "%s has no effect here (the sources are sampled by cmb_tau_step_rec, cmb_tau_step_late)",
             ini_where(ini, "perturbations_sampling_stepsize", where, sizeof where));
  return VF_OK;
}

/* The `output` list: mPk, mTk, vTk are ours; other entries belong to other stages. */
static int read_output(struct perturbations *pt, struct ini *ini, vf_err *err) {
  char value[512] = "";
  int found;
  VF_TRY(err, ini_get_string(ini, "output", value, sizeof value, &found, err));
  pt->output = 0;
  char *save = NULL;
  for (char *item = strtok_r(value, ", \t", &save); item != NULL; item = strtok_r(NULL, ", \t", &save)) {
    if (strcmp(item, "mPk") == 0) pt->output |= PT_OUT_MPK;
    if (strcmp(item, "mTk") == 0) pt->output |= PT_OUT_MTK;
    if (strcmp(item, "vTk") == 0) pt->output |= PT_OUT_VTK;
    if (strcmp(item, "tCl") == 0) pt->output |= PT_OUT_TCL;
    if (strcmp(item, "pCl") == 0) pt->output |= PT_OUT_PCL;
    if (strcmp(item, "lCl") == 0) pt->output |= PT_OUT_LCL;
    if (strcmp(item, "gw") == 0) pt->output |= PT_OUT_GW;
  }
  pt->l_max_cl = 2500;
  VF_TRY(err, ini_get_int(ini, "l_max_scalars", &pt->l_max_cl, &found, err));
  char where[256];
  VF_CHECK(err, pt->l_max_cl >= 2 && pt->l_max_cl <= PT_L_MAX_CL, "%s: %d must be in [2, %d]",
           ini_where(ini, "l_max_scalars", where, sizeof where), pt->l_max_cl, PT_L_MAX_CL);
  /* modes: the values are checked with CLASS's others (input_class.c) */
  char modes[128] = "s";
  VF_TRY(err, ini_get_string(ini, "modes", modes, sizeof modes, &found, err));
  pt->has_scalars = pt->has_tensors = 0;
  save = NULL;
  for (char *item = strtok_r(modes, ", \t", &save); item != NULL; item = strtok_r(NULL, ", \t", &save)) {
    if (strcasecmp(item, "s") == 0) pt->has_scalars = 1;
    if (strcasecmp(item, "t") == 0) pt->has_tensors = 1;
  }
  VF_CHECK(err, pt->has_scalars || pt->has_tensors, "%s: give s, t or both", ini_where(ini, "modes", where, sizeof where));
  VF_CHECK(err, pt->has_scalars || !(pt->output & (PT_OUT_MPK | PT_OUT_MTK | PT_OUT_VTK | PT_OUT_LCL | PT_OUT_GW)),
           "%s: mPk, mTk, vTk and lCl come from the scalar modes (gw too): add s to 'modes' or keep tCl, pCl in 'output'",
           ini_where(ini, "modes", where, sizeof where));
  pt->l_max_tensors = 500;
  VF_TRY(err, ini_get_int(ini, "l_max_tensors", &pt->l_max_tensors, &found, err));
  VF_CHECK(err, pt->l_max_tensors >= 2 && pt->l_max_tensors <= PT_L_MAX_CL, "%s: %d must be in [2, %d]",
           ini_where(ini, "l_max_tensors", where, sizeof where), pt->l_max_tensors, PT_L_MAX_CL);
  pt->gw_cl = 0;
  VF_TRY(err, ini_get_bool(ini, "gw_cl", &pt->gw_cl, NULL, err));
  VF_CHECK(err, !pt->gw_cl || ((pt->output & PT_OUT_GW) && (pt->output & (PT_OUT_TCL | PT_OUT_PCL))),
           "%s: the sourced waves' C_l need gw and tCl or pCl in 'output'", ini_where(ini, "gw_cl", where, sizeof where));
  if (found && !pt->has_tensors && !pt->gw_cl)
    ini_note(ini, "%s has no effect without t in 'modes' (or gw_cl)", ini_where(ini, "l_max_tensors", where, sizeof where));
  return VF_OK;
}

int perturbations_check_angles(struct ini *ini, const char *key, const double *gamma, int n, vf_err *err) {
  char where[256];
  for (int i = 0; i < n; i++) {
    VF_CHECK(err, isfinite(gamma[i]), "%s: angle %d is not a number", ini_where(ini, key, where, sizeof where),
             i + 1);
    /* the angle between k and the field: [0, pi]; beyond, most likely degrees */
    VF_CHECK(err, gamma[i] >= 0 && gamma[i] <= VF_PI * (1. + 1e-12),
             "%s: angle %g is outside [0, pi]: the angles are in radians (%g degrees = %.6g rad)",
             ini_where(ini, key, where, sizeof where), gamma[i], gamma[i], gamma[i] * VF_PI / 180.);
  }
  return VF_OK;
}

/* `ic`: ad (CLASS's default) and the species' isocurvature modes, checked against the species at init
 * (CLASS's own, bi cdi nid niv, are refused by input_class.c) */
static int read_ic(struct perturbations *pt, struct ini *ini, vf_err *err) {
  char value[256] = "ad", where[256];
  VF_TRY(err, ini_get_string(ini, "ic", value, sizeof value, NULL, err));
  pt->ic_ad = 0;
  pt->n_ic_iso = 0;
  for (char *tok = strtok(value, ", \t"); tok != NULL; tok = strtok(NULL, ", \t")) {
    if (strcasecmp(tok, "ad") == 0) {
      pt->ic_ad = 1;
      continue;
    }
    VF_CHECK(err, pt->n_ic_iso < PT_MAX_IC && strlen(tok) < sizeof pt->ic_iso[0], "%s: too many modes, or '%s' too long",
             ini_where(ini, "ic", where, sizeof where), tok);
    snprintf(pt->ic_iso[pt->n_ic_iso++], sizeof pt->ic_iso[0], "%s", tok);
  }
  VF_CHECK(err, pt->ic_ad || pt->n_ic_iso > 0, "%s: no initial mode", ini_where(ini, "ic", where, sizeof where));
  return VF_OK;
}

/* output = gw: a species sources the waves, from the adiabatic mode alone (the source is derived for it) */
static int check_gw(const struct perturbations *pt, const struct background *ba, vf_err *err) {
  if (!pt->gw) return VF_OK;
  int found = 0;
  for (int s = 0; s < ba->n_species; s++) found |= ba->type[s]->pt != NULL && ba->type[s]->pt->gw_source != NULL;
  VF_CHECK(err, found, "output = gw: no species of this run sources gravitational waves (a vector field, Omega_vf > 0, "
                       "in Bianchi I)");
  VF_CHECK(err, pt->ic_ad && pt->n_ic_iso == 0 && !pt->ic_epoch_derivative,
           "output = gw: the sourced waves are derived for the adiabatic mode alone: give ic = ad");
  return VF_OK;
}

/* every isocurvature mode of `ic` is a species' of this run; n_comp: 2 when one of them is partly correlated with
 * the adiabatic mode (its uncorrelated weight is not zero: the weights' split does not depend on k) */
static int check_ic(struct perturbations *pt, const struct background *ba, vf_err *err) {
  int n_unc = 0;
  for (int i = 0; i < pt->n_ic_iso; i++) {
    int found = 0;
    for (int s = 0; s < ba->n_species; s++) {
      const struct species_pt *spt = ba->type[s]->pt;
      if (spt == NULL || spt->iso_name == NULL || strcasecmp(spt->iso_name, pt->ic_iso[i]) != 0) continue;
      found = 1;
      double correlated, uncorrelated;
      spt->iso_weights(ba, s, 1., pt->ic_ad, &correlated, &uncorrelated);
      n_unc += uncorrelated != 0;
    }
    VF_CHECK(err, found, "ic: '%s' is no species' isocurvature mode in this run (vfi: a vector field's, with Omega_vf > 0)",
             pt->ic_iso[i]);
  }
  VF_CHECK(err, n_unc <= 1, "ic: %d isocurvature modes partly correlated with ad: one at most", n_unc);
  pt->n_comp = pt->tensor ? 1 : 1 + n_unc;
  VF_CHECK(err, pt->n_comp == 1 || !(pt->output & (PT_OUT_MTK | PT_OUT_VTK)),
           "output mTk, vTk: the transfer functions of one initial state, not of a partly correlated isocurvature "
           "mode (|c_ad_vfi| < 1: two uncorrelated components)");
  return VF_OK;
}

int perturbations_read(struct perturbations *pt, struct ini *ini, double h, vf_err *err) {
  memset(pt, 0, sizeof *pt);
  precision_defaults(&pt->pr);
  char where[256];
  int found;
  VF_TRY(err, read_output(pt, ini, err));

  pt->n_z_pk = 1;
  pt->z_pk[0] = 0;
  VF_TRY(err, ini_get_double_list(ini, "z_pk", pt->z_pk, PT_MAX_Z / 2, &pt->n_z_pk, &found, err));
  if (!found) pt->n_z_pk = 1;
  for (int i = 0; i < pt->n_z_pk; i++)
    VF_CHECK(err, pt->z_pk[i] >= 0 && pt->z_pk[i] < 1e4, "%s: z = %g must be in [0, 1e4)",
             ini_where(ini, "z_pk", where, sizeof where), pt->z_pk[i]);
  pt->z_max_pk = 0;
  VF_TRY(err, ini_get_double(ini, "z_max_pk", &pt->z_max_pk, &found, err));
  VF_CHECK(err, pt->z_max_pk >= 0 && pt->z_max_pk < 1e4, "%s: %g must be in [0, 1e4)",
           ini_where(ini, "z_max_pk", where, sizeof where), pt->z_max_pk);
  /* CLASS refuses this too: P(k, z) is asked at z_pk, so z_max_pk below it is a mistake */
  for (int i = 0; found && i < pt->n_z_pk; i++)
    VF_CHECK(err, pt->z_max_pk >= pt->z_pk[i], "%s: z_max_pk = %g is below z_pk = %g: give z_max_pk >= max(z_pk)",
             ini_where(ini, "z_max_pk", where, sizeof where), pt->z_max_pk, pt->z_pk[i]);

  static const char *const kmax_keys[] = {"P_k_max_h/Mpc", "P_k_max_1/Mpc"};
  int which;
  VF_TRY(err, ini_get_one_of(ini, kmax_keys, 2, &which, err));
  pt->k_max_pk = 1. * h; /* CLASS's default, 1 h/Mpc */
  if (which >= 0) {
    double kmax;
    VF_TRY(err, read_positive(ini, kmax_keys[which], &kmax, err));
    pt->k_max_pk = which == 0 ? kmax * h : kmax;
    /* beyond, tight coupling ends so early that the photon hierarchy oscillates ~1e5 times before
     * recombination and the stiff integrator runs out of steps (measured: 230 1/Mpc at 1e-26 eV) */
    VF_CHECK(err, pt->k_max_pk <= PT_K_MAX_PK, "%s: %g is beyond the largest k that runs, %g 1/Mpc (%.4g h/Mpc)",
             ini_where(ini, kmax_keys[which], where, sizeof where), kmax, PT_K_MAX_PK, PT_K_MAX_PK / h);
  }

  VF_TRY(err, ini_get_double_list(ini, "k_output_values", pt->k_output, PT_MAX_K_OUTPUT, &pt->n_k_output, &found,
                                  err));
  if (!found) pt->n_k_output = 0;
  for (int i = 0; i < pt->n_k_output; i++)
    VF_CHECK(err, pt->k_output[i] > 0 && pt->k_output[i] <= 1e3, "%s: k = %g must be in (0, 1000] 1/Mpc",
             ini_where(ini, "k_output_values", where, sizeof where), pt->k_output[i]);

  pt->n_angles = 1;
  pt->gamma_k[0] = 0;
  VF_TRY(err, ini_get_double_list(ini, "gamma_k", pt->gamma_k, PT_MAX_ANGLES, &pt->n_angles, &found, err));
  if (!found) pt->n_angles = 1;
  if (found) VF_TRY(err, perturbations_check_angles(ini, "gamma_k", pt->gamma_k, pt->n_angles, err));

  pt->verbose = 0;
  VF_TRY(err, ini_get_int(ini, "perturbations_verbose", &pt->verbose, &found, err));
  VF_TRY(err, read_ic(pt, ini, err));
  VF_TRY(err, read_precision(&pt->pr, ini, err));
  return VF_OK;
}

/* ---- layout ---- */

/* C_l sources beyond l = PT_L_SRC_LONG_HIERARCHY: the photon hierarchies truncated at 12 and 10
 * reflect power back into the damping tail of the modes there (measured at l_max_scalars = 5000
 * against high_precision.pre: unlensed TT 0.54 %, EE 1.2 % off at l = 4500-5000, 0.03 % / 0.19 % to
 * l = 3500); 20 and 15 leave 0.015 % / 0.02 % for 7 % more CPU. Values given in the input stay. */
#define PT_L_SRC_LONG_HIERARCHY 3500
static void hierarchy_for_cl(struct perturbations *pt) {
  int l_src = pt->l_max_sources > 0 ? pt->l_max_sources : pt->l_max_cl;
  if (!(pt->output & (PT_OUT_TCL | PT_OUT_PCL)) || l_src <= PT_L_SRC_LONG_HIERARCHY) return;
  if (!pt->pr.l_max_g_given && pt->pr.l_max_g < 20) pt->pr.l_max_g = 20;
  if (!pt->pr.l_max_pol_g_given && pt->pr.l_max_pol_g < 15) pt->pr.l_max_pol_g = 15;
}

static int build_layout(struct perturbations *pt, const struct background *ba, vf_err *err) {
  hierarchy_for_cl(pt);
  pt->index_eta = 0;
  pt->n_y = 1;
  struct pt_sample_layout *sl = &pt->sl;
  sl->n = 0;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    pt->offset[s] = sl->delta[s] = sl->theta[s] = -1;
    /* only Λ is unperturbed: any other species without perturbation equations would make every
     * spectrum silently wrong */
    VF_CHECK(err, spt != NULL || s == ba->index_lambda,
             "the species '%s' has no perturbation equations yet: spectra cannot be computed with it",
             ba->type[s]->name);
    if (spt == NULL) continue;
    pt->offset[s] = pt->n_y;
    pt->n_y += spt->n_vars_of != NULL ? spt->n_vars_of(ba, s) : spt->n_vars(&pt->pr);
    sl->delta[s] = sl->n++;
    if (spt->has_theta) sl->theta[s] = sl->n++;
  }
  VF_CHECK(err, ba->index_cdm >= 0 && pt->offset[ba->index_cdm] >= 0,
           "the synchronous gauge needs the CDM species (it may have zero density)");
  sl->delta_m = sl->n++;
  sl->delta_cb = sl->n++;
  sl->theta_m = sl->n++;
  sl->delta_tot = sl->n++;
  sl->theta_tot = sl->n++;
  sl->phi = sl->n++;
  sl->psi = sl->n++;
  sl->alpha = sl->n++;
  return VF_OK;
}

/* The field modes start on their attractor, which needs y = 2m/H <= 0.01, i.e. a below ~0.07 a_osc
 * in the radiation era: by default the table starts at 0.03 a_osc of the earliest field when that is
 * before 1e-10, so every mass the background can start runs at default precision. */
#define PT_A_MIN_OVER_A_OSC 0.03

static int choose_a_min(struct perturbations *pt, const struct background *ba, vf_err *err) {
  double a_min = pt->pr.a_min_table;
  int s_early = -1;
  for (int s = 0; s < ba->n_species && !pt->pr.a_min_table_given; s++) {
    if (ba->type[s]->a_osc == NULL) continue;
    double a = PT_A_MIN_OVER_A_OSC * ba->type[s]->a_osc(ba->data[s]);
    if (a < a_min) a_min = a, s_early = s;
  }
  double a_ini = exp(ba->loga_min);
  if (s_early >= 0)
    VF_CHECK(err, a_min > 2. * a_ini,
             "the field '%s' oscillates from a = %.3g: its modes start at a = %.3g, before the background "
             "(a_ini_over_a_today_default = %g): set a_ini_over_a_today_default = %.1e",
             ba->type[s_early]->name, ba->type[s_early]->a_osc(ba->data[s_early]), a_min, a_ini, a_min / 10.);
  VF_CHECK(err, a_min > a_ini,
           "perturbations_a_min_table = %g is before the background starts (a_ini_over_a_today_default = %g)",
           a_min, a_ini);
  pt->pr.a_min_table = a_min;
  return VF_OK;
}

static int time_table_init(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                           vf_err *err) {
  VF_TRY(err, choose_a_min(pt, ba, err));
  VF_TRY(err, pt_time_table_init(&pt->table, ba, th, pt->pr.a_min_table, pt->pr.time_table_size, err));
  pt->tau_0 = exp(pt->table.x[pt->table.n - 1]);
  /* closed: the C_l's line of sight, sqrt(K) (tau_0 - tau), may pass the equator (every nu is then an integer,
   * cmb/transfer.c) but not the antipode, where the angular distance and with it the last scattering's scales vanish */
  const double chi_max = ba->sgnK > 0 ? sqrt(ba->K) * pt->tau_0 : 0;
  VF_CHECK(err, !(pt->output & PT_OUT_CL) || chi_max < VF_PI,
           "a closed universe with sqrt(K) tau_0 = %g (Omega_k = %g): the C_l's line of sight reaches past the antipode "
           "(pi), where the last scattering's angular distance vanishes",
           chi_max, -ba->K / (ba->H0 * ba->H0));
  pt->angular_rescaling = ba->sgnK == 0 ? 1. : th->ra_star / (pt->tau_0 - th->tau_star);
  return VF_OK;
}

/* ---- modes and sample times ---- */

/* Modes per decade at k: k_per_decade_for_pk, raised smoothly to k_per_decade_for_bao around the
 * BAO scale k_bao = k_bao_center 2 pi / r_s over ln(k/k_bao) ~ +-ln(k_bao_width). */
static double modes_per_decade(const struct pt_precision *pr, double k, double k_bao) {
  double u = log(k / k_bao) / log(pr->k_bao_width);
  double bump = exp(-u * u * u * u);
  return pr->k_per_decade_for_pk + (pr->k_per_decade_for_bao - pr->k_per_decade_for_pk) * bump;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* The species' requests for denser sampling (species_pt.k_density): the largest density at k. */
static double species_modes_per_decade(const struct background *ba, double k) {
  double n = 0;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt != NULL && spt->k_density != NULL) n = fmax(n, spt->k_density(ba, s, k));
  }
  return n;
}

/* The next CMB mode after k: logarithmic at small k, linear (dk_lin) where that is denser, up to
 * k_max_t; beyond, logarithmic again for the lensing potential up to k_max_l. */
static double next_cmb_k(const struct pt_precision *pr, double k, double dk_lin, double k_max_t) {
  if (k < k_max_t) return fmin(k * pow(10., 1. / pr->cmb_k_per_decade), k + dk_lin);
  return k * pow(10., 1. / pr->cmb_k_per_decade_lensing);
}

/* Tensor modes: the scalar CMB modes' spacing (next_cmb_k: cmb_k_per_decade, then linear) with the
 * linear step tensor_k_step_rs 2 pi / r_s, to tensor_k_max_tau0_over_l_max l_max_tensors / tau_0;
 * cmb/tensor_cl.c splines their sources in k onto its finer q grid, as CLASS does. */
static int build_tensor_k_list(struct perturbations *pt, const struct thermodynamics *th, vf_err *err) {
  const double k_max = perturbations_k_max_tp(pt), dk_lin = pt->pr.tensor_k_step_rs * 2. * VF_PI / th->rs_star;
  for (int pass = 0; pass < 2; pass++) {
    int n = 0;
    for (double k = pt->pr.k_min_tau0 / pt->tau_0;; n++) {
      if (pass == 1) pt->k[n] = k;
      if (k >= k_max) break;
      k = next_cmb_k(&pt->pr, k, dk_lin, k_max);
    }
    n++;
    if (pass == 0) {
      pt->n_k = n;
      VF_ALLOC(err, pt->k, n);
    }
  }
  return VF_OK;
}

static int build_k_list(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                        vf_err *err) {
  if (pt->tensor) return build_tensor_k_list(pt, th, err);
  const struct pt_precision *pr = &pt->pr;
  double k_min = pr->k_min_tau0 / pt->tau_0;
  /* with curvature, k^2 = q^2 - K is the Laplacian's eigenvalue: open, k > sqrt(-K) (q > 0; 1 % above,
   * so q is not 0); closed, from the lowest mode with multipoles beyond the dipole, nu = q / sqrt(K) = 3,
   * k^2 = 8 K. Both leave the flat grid as it is while k_min_tau0 / tau_0 is above them, so the modes
   * of a nearly flat universe are the flat ones. */
  if (ba->sgnK < 0) k_min = fmax(k_min, 1.01 * sqrt(-ba->K));
  if (ba->sgnK > 0) k_min = fmax(k_min, sqrt(8. * ba->K));
  double k_max = pt->k_max_pk * pr->k_max_over_k_pk_max;
  for (int i = 0; i < pt->n_k_output; i++) {
    VF_CHECK(err, ba->sgnK == 0 || pt->k_output[i] >= k_min * (1. - 1e-12),
             "k_output_values: k = %g 1/Mpc is below the lowest mode of this curved space, %g 1/Mpc (%s)",
             pt->k_output[i], k_min, ba->sgnK > 0 ? "nu = q/sqrt(K) = 3" : "1.01 sqrt(-K)");
    if (pt->k_output[i] > k_max) k_max = pt->k_output[i];
  }
  double k_bao = pr->k_bao_center * 2. * VF_PI / th->rs_drag;
  /* the P(k) modes unless only C_l are asked for */
  const int want_pk = (pt->output & (PT_OUT_MPK | PT_OUT_MTK | PT_OUT_VTK)) != 0 || pt->n_k_output > 0 ||
                      !(pt->output & PT_OUT_CL);
  /* the CMB modes: the temperature and polarisation sources up to k_max_t, the lensing potential's
   * (Limber: k = l / chi at distances chi down to ~1 Gpc) up to k_max_l */
  int l_src = pt->l_max_sources > 0 ? pt->l_max_sources : pt->l_max_cl;
  int l_src_phi = pt->l_max_sources_phi > 0 ? pt->l_max_sources_phi : l_src;
  double dk_lin = pr->cmb_k_step_rs * 2. * VF_PI / th->rs_star;
  double k_max_t = perturbations_k_max_tp(pt);
  double k_max_l = (pt->output & PT_OUT_LCL) ? fmax(k_max_t, fmax(pr->cmb_k_max_lensing_over_l_max * l_src_phi / 1000.,
                                                                  pt->k_max_lensing_nonlinear * ba->h))
                                             : k_max_t;
  /* count first, then fill; the files show the modes a run without the non-linear stage has (up to
   * k_max_file), the non-linear stage's P_lin reaches k_max_nonlinear (beyond it, as P_k_max, by
   * k_max_over_k_pk_max) */
  int n = 0, n_cmb = 0;
  pt->k_max_file = 0;
  if (want_pk || pt->k_max_nonlinear > 0)
    for (double k = k_min; ; n++) {
      if (want_pk && k >= k_max && pt->k_max_file == 0) pt->k_max_file = k;
      if (k >= k_max && k >= pt->k_max_nonlinear * pr->k_max_over_k_pk_max) { n++; break; }
      k *= pow(10., 1. / fmax(modes_per_decade(pr, k, k_bao), species_modes_per_decade(ba, k)));
    }
  if (pt->output & PT_OUT_CL)
    for (double k = k_min; ; n_cmb++) {
      if (k >= k_max_l) { n_cmb++; break; }
      k = next_cmb_k(pr, k, dk_lin, k_max_t);
    }
  pt->n_k = n + n_cmb + pt->n_k_output;
  VF_ALLOC(err, pt->k, pt->n_k);
  double k = k_min;
  for (int i = 0; i < n; i++) {
    pt->k[i] = k;
    k *= pow(10., 1. / fmax(modes_per_decade(pr, k, k_bao), species_modes_per_decade(ba, k)));
  }
  k = k_min;
  for (int i = 0; i < n_cmb; i++) {
    pt->k[n + i] = k;
    k = next_cmb_k(pr, k, dk_lin, k_max_t);
  }
  n += n_cmb;
  if (pt->output & PT_OUT_CL) pt->k_max_file = fmax(pt->k_max_file, k_max_l);
  for (int i = 0; i < pt->n_k_output; i++) pt->k[n + i] = pt->k_output[i];
  for (int i = 0; i < pt->n_k_output; i++) pt->k_max_file = fmax(pt->k_max_file, pt->k_output[i]);
  qsort(pt->k, (size_t)pt->n_k, sizeof(double), cmp_double);
  /* drop near-duplicates (the P(k) and CMB lists, a k_output value on a sampled k): knots closer
   * than 1e-4 k would only upset the splines in k; a k_output value is the one kept */
  int m = 1;
  for (int i = 1; i < pt->n_k; i++) {
    if (pt->k[i] > pt->k[m - 1] * (1. + 1e-4)) {
      pt->k[m++] = pt->k[i];
      continue;
    }
    for (int j = 0; j < pt->n_k_output; j++)
      if (pt->k[i] == pt->k_output[j]) pt->k[m - 1] = pt->k[i];
  }
  pt->n_k = m;
  return VF_OK;
}

/* The sample redshifts, z decreasing: every z_pk (the files' redshifts, sampled exactly), and
 * from 0 to z_top = max(z_max_pk, z_pk) a grid for the spline of P(k, z) in ln(1+z), as CLASS
 * makes P(k, z) available at every z up to z_max_pk (which it raises to the largest z_pk): between
 * consecutive listed redshifts (0, the z_pk, z_top) it is uniform in ln(1+z) with a spacing of at
 * most z_pk_grid_step. Like CLASS (which keeps a few source samples above z_max_pk), the grid goes
 * PT_Z_MARGIN_STEPS steps beyond z_top: the spline has no end effects up to z_top, and a
 * derivative there (classy's effective_f_sigma8 takes sigma_8 at z + 0.1) stays inside. */
#define PT_Z_MARGIN_STEPS 4
static int build_samples(struct perturbations *pt, const struct background *ba, vf_err *err) {
  double node[PT_MAX_Z + 2];
  int n_node = 0;
  double z_top = fmax(pt->z_max_pk, pt->z_max_nonlinear);
  for (int i = 0; i < pt->n_z_pk; i++) {
    node[n_node++] = pt->z_pk[i];
    z_top = fmax(z_top, pt->z_pk[i]);
  }
  node[n_node++] = 0;
  if (z_top > 0) node[n_node++] = expm1(log1p(z_top) + PT_Z_MARGIN_STEPS * pt->pr.z_pk_grid_step);
  qsort(node, (size_t)n_node, sizeof(double), cmp_double);
  int u = 0;
  for (int i = 0; i < n_node; i++)
    if (u == 0 || node[i] != node[u - 1]) node[u++] = node[i];
  n_node = u;
  /* count, then fill in increasing z */
  int n = 1;
  for (int i = 0; i + 1 < n_node; i++) n += (int)ceil((log1p(node[i + 1]) - log1p(node[i])) / pt->pr.z_pk_grid_step);
  VF_CHECK(err, n <= PT_MAX_Z_SAMPLES,
           "perturbations: %d sample redshifts up to z = %g are more than %d: raise z_pk_grid_step (%g)", n,
           node[n_node - 1], PT_MAX_Z_SAMPLES, pt->pr.z_pk_grid_step);
  pt->n_z = n;
  VF_ALLOC(err, pt->z, n);
  VF_ALLOC(err, pt->tau_z, n);
  int m = n - 1;
  pt->z[m--] = 0;
  for (int i = 0; i + 1 < n_node; i++) {
    double x0 = log1p(node[i]), x1 = log1p(node[i + 1]);
    int parts = (int)ceil((x1 - x0) / pt->pr.z_pk_grid_step);
    for (int j = 1; j < parts; j++) pt->z[m--] = expm1(x0 + (x1 - x0) * j / parts);
    pt->z[m--] = node[i + 1];
  }
  for (int i = 0; i < n; i++) {
    struct bg_point bg;
    VF_TRY(err, background_at_z(ba, pt->z[i], &bg, err));
    pt->tau_z[i] = bg.tau;
  }
  return VF_OK;
}

/* Source times (output tCl, pCl, lCl): from where the optical depth is cmb_kappa_start, a step
 * cmb_tau_step_rec through recombination (until the visibility has fallen to 1e-3 of its maximum),
 * then growing by 2.5 % a step up to cmb_tau_step_late tau, to tau_0. */
static int z_where(const struct thermodynamics *th, double z_lo, double z_hi, int which, double target,
                   double *z, vf_err *err) {
  for (int it = 0; it < 200 && z_hi - z_lo > 1e-9 * z_hi; it++) {
    double mid = 0.5 * (z_lo + z_hi);
    struct thermo_point tp;
    VF_TRY(err, thermodynamics_at_z(th, mid, &tp, err));
    /* both fall with z above z_star; e^-kappa is compared as it is (its spline can turn
     * slightly negative where it underflows) */
    double v = which == 0 ? tp.exp_m_kappa : tp.g;
    if ((which == 0) == (v < target)) z_hi = mid; else z_lo = mid;
  }
  *z = 0.5 * (z_lo + z_hi);
  return VF_OK;
}

static int build_source_times(struct perturbations *pt, const struct background *ba,
                              const struct thermodynamics *th, vf_err *err) {
  const struct pt_precision *pr = &pt->pr;
  struct thermo_point tp_star;
  VF_TRY(err, thermodynamics_at_z(th, th->z_star, &tp_star, err));
  double z_start, z_rec_end;
  VF_TRY(err, z_where(th, th->z_star, 0.999 * th->z_max, 0, exp(-pr->cmb_kappa_start), &z_start, err));
  VF_TRY(err, z_where(th, 1., th->z_star, 1, 1e-3 * tp_star.g, &z_rec_end, err));
  struct bg_point bg;
  VF_TRY(err, background_at_z(ba, z_start, &bg, err));
  double tau_start = bg.tau;
  VF_TRY(err, background_at_z(ba, z_rec_end, &bg, err));
  double tau_rec_end = pt->tau_rec_end = bg.tau;
  VF_CHECK(err, tau_start > exp(pt->table.x[0]), "the CMB sources would start before perturbations_a_min_table");
  /* through recombination at most 1/4 of the shortest period of j_l in tau, 2 pi / k_max of the
   * temperature modes (the trapezoid rule on the smooth, compact visibility converges fast beyond
   * that); after recombination the step also stays below cmb_tau_step_visibility |g/g'|, for the edge
   * of reionisation */
  double h_rec = fmin(pr->cmb_tau_step_rec, 2. * VF_PI / (4. * perturbations_k_max_tp(pt)));
  /* tensor sources: -h' e^-kappa oscillates in tau as j_l does (both at k), to the end */
  double h_cap = pt->tensor ? 2. * VF_PI / (pr->tensor_tau_points_per_period * perturbations_k_max_tp(pt)) : HUGE_VAL;
  int n = 0, cap = 1024;
  VF_ALLOC(err, pt->tau_src, cap);
  VF_ALLOC(err, pt->tau_src_h_free, cap);
  double tau = tau_start, h = h_rec;
  int hint = 0;
  while (tau < pt->tau_0) {
    if (n + 1 == cap) {
      double *grown = realloc(pt->tau_src, sizeof(double) * 2 * cap);
      VF_CHECK(err, grown != NULL, "out of memory for %d source times", 2 * cap);
      pt->tau_src = grown;
      grown = realloc(pt->tau_src_h_free, sizeof(double) * 2 * cap);
      VF_CHECK(err, grown != NULL, "out of memory for %d source times", 2 * cap);
      pt->tau_src_h_free = grown;
      cap *= 2;
    }
    pt->tau_src_h_free[n] = h_rec;
    pt->tau_src[n++] = tau;
    if (tau > tau_rec_end) {
      VF_TRY(err, background_at_tau(ba, tau, &bg, err));
      struct thermo_point tp;
      VF_TRY(err, thermodynamics_at_z_hint(th, fmax(bg.z, 0.), &hint, &tp, err));
      double h_vis = tp.g > 0 && tp.dg != 0 ? pr->cmb_tau_step_visibility * fabs(tp.g / tp.dg) : HUGE_VAL;
      pt->tau_src_h_free[n - 1] = fmax(fmin(pr->cmb_tau_step_late * tau, h_vis), h_rec);
      h = fmin(fmax(fmin(fmin(1.025 * h, pr->cmb_tau_step_late * tau), h_vis), h_rec), fmax(h_cap, h_rec));
    }
    tau += h;
  }
  pt->tau_src_h_free[n] = h_rec;
  pt->tau_src[n++] = pt->tau_0;
  pt->n_tau_src = n;
  VF_ALLOC(err, pt->src_g, n);
  VF_ALLOC(err, pt->src_exp_m_kappa, n);
  /* the last step lands on tau_0: drop the point before it if it is too close */
  if (n > 2 && pt->tau_src[n - 1] - pt->tau_src[n - 2] < 0.3 * (pt->tau_src[n - 2] - pt->tau_src[n - 3])) {
    pt->tau_src[n - 2] = pt->tau_src[n - 1];
    pt->tau_src_h_free[n - 2] = pt->tau_src_h_free[n - 1];
    pt->n_tau_src = --n;
  }
  for (int i = 0; i < n; i++) {
    double z = 0; /* the last time is tau_0 (up to rounding in the table's ln tau) */
    if (i < n - 1) {
      VF_TRY(err, background_at_tau(ba, pt->tau_src[i], &bg, err));
      z = fmax(bg.z, 0.);
    }
    struct thermo_point tp;
    VF_TRY(err, thermodynamics_at_z(th, z, &tp, err));
    pt->src_g[i] = tp.g;
    pt->src_exp_m_kappa[i] = tp.exp_m_kappa;
  }
  return VF_OK;
}

/* Every time a mode reports at: the sample redshifts and the source times, in increasing tau. */
static int merge_output_times(struct perturbations *pt, vf_err *err) {
  int n = pt->n_z + pt->n_tau_src;
  VF_ALLOC(err, pt->tau_out, n);
  VF_ALLOC(err, pt->out_index, n);
  int iz = 0, it = 0;
  for (int i = 0; i < n; i++) {
    if (it >= pt->n_tau_src || (iz < pt->n_z && pt->tau_z[iz] <= pt->tau_src[it])) {
      pt->tau_out[i] = pt->tau_z[iz];
      pt->out_index[i] = iz++;
    } else {
      pt->tau_out[i] = pt->tau_src[it];
      pt->out_index[i] = -1 - it++;
    }
  }
  pt->n_out = n;
  return VF_OK;
}

/* History buffers for the modes at k_output_values (every angle). */
static int alloc_histories(struct perturbations *pt, vf_err *err) {
  pt->n_history = pt->n_k_output * pt->n_angles;
  if (pt->n_history == 0) return VF_OK;
  VF_ALLOC(err, pt->history, pt->n_history);
  for (int ia = 0; ia < pt->n_angles; ia++)
    for (int i = 0; i < pt->n_k_output; i++) {
      struct pt_history *h = &pt->history[ia * pt->n_k_output + i];
      h->k = pt->k_output[i];
      h->index_angle = ia;
    }
  return VF_OK;
}

static struct pt_history *history_of(struct perturbations *pt, int ia, double k) {
  for (int i = 0; i < pt->n_k_output; i++)
    if (fabs(pt->k_output[i] / k - 1.) < 1e-12) return &pt->history[ia * pt->n_k_output + i];
  return NULL;
}

/* ---- order and progress of the modes ----
 * The modes run interleaved: loop index i takes mode (i * stride) mod n, the stride coprime to n and
 * near n / golden ratio, so that any first part of the run holds cheap and expensive modes in
 * proportion (the cost grows ~30 times from small to large k). The count of modes done is then the
 * share of the work, and the threads end within one mode of each other.
 * Progress: on a terminal, a counter (after the first second, so short runs stay silent); elsewhere
 * one line per 10 % when asked for (perturbations_verbose >= 1 or pt->progress). */
static int gcd(int a, int b) { return b == 0 ? a : gcd(b, a % b); }

static int mode_stride(int n) {
  int stride = (int)(0.6180339887 * n) | 1;
  while (gcd(stride, n) != 1) stride++;
  return stride;
}

struct progress {
  int on, terminal, forced, shown, n_modes, n_done;
  double t_start;
  int last; /* percent (terminal) or tenth (lines) printed last */
};

static void progress_start(struct progress *pg, const struct perturbations *pt) {
  memset(pg, 0, sizeof *pg);
  pg->terminal = isatty(STDERR_FILENO);
  pg->forced = pt->progress || pt->verbose >= 1;
  pg->on = pg->terminal || pg->forced;
  pg->n_modes = pt->n_angles * pt->n_k;
  pg->t_start = omp_get_wtime();
  pg->last = -1;
}

static void progress_step(struct progress *pg) {
  int percent = (int)(100. * ++pg->n_done / pg->n_modes);
  if (pg->terminal) {
    if (percent == pg->last || (!pg->forced && omp_get_wtime() - pg->t_start < 1.)) return;
    fprintf(stderr, "\rperturbations: %3d %% of the work on the modes", percent);
    pg->shown = 1;
  } else {
    if (percent / 10 == pg->last || percent < 10) return;
    fprintf(stderr, "perturbations: %d %% of the work on the modes\n", percent / 10 * 10);
  }
  pg->last = pg->terminal ? percent : percent / 10;
}

static void progress_end(struct progress *pg) {
  if (pg->shown) fprintf(stderr, "\r%50s\r", "");
}

/* gw_cl: the modes up to the first at or beyond the tensor modes' last (their sources are splined in k onto
 * the tensor C_l's q grid, which ends there), and their source table */
static int gw_cl_alloc(struct perturbations *pt, vf_err *err) {
  const struct perturbations *pt_t = pt->gw_cl_tensors;
  VF_CHECK(err, pt_t != NULL && pt_t->tensor && pt_t->n_tau_src > 3,
           "gw_cl: the perturbations have no initialised tensor instance (the driver's)");
  const double k_max = pt_t->k[pt_t->n_k - 1]; /* the tensor C_l's q grid ends there */
  int n = 0;
  while (n < pt->n_k && pt->k[n] < k_max * (1. - 1e-12)) n++;
  pt->gw_cl_n_k = n < pt->n_k ? n + 1 : n;
  VF_CHECK(err, pt->gw_cl_n_k >= 4 && pt->k[pt->gw_cl_n_k - 1] >= k_max * (1. - 1e-9),
           "gw_cl: the scalar modes reach k = %g 1/Mpc, short of the tensor modes' %g (l_max_tensors = %d): raise "
           "l_max_scalars or lower l_max_tensors", pt->k[pt->n_k - 1], k_max, pt->l_max_tensors);
  VF_ALLOC(err, pt->gw_cl_sources, (size_t)pt->n_angles * pt->gw_cl_n_k * pt_t->n_tau_src * 2);
  return VF_OK;
}

static int init_modes(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                      vf_err *err) {
  pt->has_modes = (pt->tensor || pt->has_scalars) &&
                  ((pt->output & (PT_OUT_MPK | PT_OUT_MTK | PT_OUT_VTK | PT_OUT_CL | PT_OUT_GW)) != 0 || pt->n_k_output > 0);
  if (!pt->has_modes) return VF_OK;
  VF_TRY(err, check_ic(pt, ba, err));
  if (pt->tensor) pt->gw = 0;
  VF_TRY(err, check_gw(pt, ba, err));
  /* the angles belong to the vector field, which also reads class.VFDM's spelling theta_Ak */
  int n_vf_angles;
  const double *vf_angles = background_mode_angles(ba, &n_vf_angles);
  if (n_vf_angles > 0 && !pt->angles_set_by_caller) {
    pt->n_angles = n_vf_angles;
    memcpy(pt->gamma_k, vf_angles, (size_t)n_vf_angles * sizeof(double));
  }
  if (pt->tensor) {
    pt->n_angles = 1; /* the waves do not see gamma_k (perturbations_tensor.c) */
    pt->n_k_output = 0;
    VF_TRY(err, pt_tensor_layout(pt, ba, err));
  } else
    VF_TRY(err, build_layout(pt, ba, err));
  VF_TRY(err, time_table_init(pt, ba, th, err));
  struct bg_point bg100;
  VF_TRY(err, background_at_z(ba, 100., &bg100, err));
  pt->tau_switch_hi = bg100.tau;
  VF_TRY(err, build_k_list(pt, ba, th, err));
  if (!pt->tensor) VF_TRY(err, build_samples(pt, ba, err));
  if (pt->output & PT_OUT_CL) {
    VF_TRY(err, build_source_times(pt, ba, th, err));
    VF_ALLOC(err, pt->sources, (size_t)pt->n_comp * pt->n_angles * pt->n_k * pt->n_tau_src * PT_N_SRC);
  }
  VF_TRY(err, merge_output_times(pt, err));
  VF_TRY(err, alloc_histories(pt, err));
  if (!pt->tensor) VF_ALLOC(err, pt->samples, (size_t)pt->n_comp * pt->n_angles * pt->n_k * pt->n_z * pt->sl.n);
  if (pt->gw) {
    VF_ALLOC(err, pt->gw_energy, (size_t)pt->n_angles * pt->n_k);
    VF_ALLOC(err, pt->gw_tau_wkb, (size_t)pt->n_angles * pt->n_k);
  }
  if (pt->gw && pt->gw_cl) VF_TRY(err, gw_cl_alloc(pt, err));
  if (pt->tensor && pt->tensor_layout_only) return VF_OK;

  int n_modes = pt->n_angles * pt->n_k, status = VF_OK, stride = mode_stride(n_modes);
  struct progress pg;
  progress_start(&pg, pt);
#pragma omp parallel
  {
    struct pt_mode_workspace *w = NULL;
    struct pt_tensor_workspace *wt = NULL;
    vf_err local;
    vf_err_clear(&local);
    int ok = (pt->tensor ? pt_tensor_workspace_alloc(pt, &wt, &local) : pt_workspace_alloc(pt, ba, &w, &local)) == VF_OK;
#pragma omp for schedule(dynamic, 1)
    for (int i = 0; i < n_modes; i++) {
      if (!ok) continue;
      int mode = (int)((long long)i * stride % n_modes); /* interleaved: see mode_stride */
      int ia = mode % pt->n_angles, ik = mode / pt->n_angles;
      int done;
#pragma omp atomic read
      done = status;
      if (done != VF_OK) continue;
      if (pt->tensor ? pt_tensor_mode_solve(pt, ba, th, wt, ik, &local) != VF_OK
                     : pt_mode_solve(pt, ba, th, w, ia, ik, history_of(pt, ia, pt->k[ik]), &local) != VF_OK)
        ok = 0;
      if (pg.on) {
#pragma omp critical(pt_progress)
        progress_step(&pg);
      }
    }
    if (!ok) {
#pragma omp critical(pt_error)
      {
        if (status == VF_OK) *err = local;
#pragma omp atomic write
        status = VF_ERR;
      }
    }
    pt_workspace_free(w);
    pt_tensor_workspace_free(wt);
  }
  progress_end(&pg);
  if (status != VF_OK) {
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  if (pt->verbose >= 1)
    printf("perturbations: %d %s modes x %d angle(s), k = %g ... %g 1/Mpc, %d state variables\n", pt->n_k,
           pt->tensor ? "tensor" : "scalar", pt->n_angles, pt->k[0], pt->k[pt->n_k - 1], pt->n_y);
  return VF_OK;
}

int perturbations_init(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                       vf_err *err) {
  if (init_modes(pt, ba, th, err) != VF_OK) {
    perturbations_free(pt); /* a failed init leaves nothing to free */
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  return VF_OK;
}

void perturbations_free(struct perturbations *pt) {
  pt_time_table_free(&pt->table);
  free(pt->k);
  free(pt->z);
  free(pt->tau_z);
  free(pt->samples);
  free(pt->tau_src);
  free(pt->tau_src_h_free);
  free(pt->src_g);
  free(pt->src_exp_m_kappa);
  free(pt->sources);
  free(pt->tau_out);
  free(pt->out_index);
  free(pt->gw_energy);
  free(pt->gw_tau_wkb);
  free(pt->gw_cl_sources);
  pt->gw_energy = pt->gw_tau_wkb = pt->gw_cl_sources = NULL;
  pt->gw_cl_n_k = 0;
  pt->tau_src = pt->tau_src_h_free = pt->src_g = pt->src_exp_m_kappa = pt->sources = pt->tau_out = NULL;
  pt->out_index = NULL;
  pt->n_tau_src = pt->n_out = 0;
  for (int i = 0; i < pt->n_history; i++) {
    free(pt->history[i].row);
    free(pt->history[i].col_name);
  }
  free(pt->history);
  pt->k = pt->z = pt->tau_z = pt->samples = NULL;
  pt->history = NULL;
  pt->n_history = pt->n_k = pt->n_z = 0;
}

double perturbations_k_max_tp(const struct perturbations *pt) {
  /* a mode reaches l = k ra_star, not k (tau_0 - tau_star): in a closed space ra_star is the shorter (Omega_k = -0.25:
   * 0.596 of it), and without the rescaling the C_l the lensing takes beyond l_max_scalars go negative */
  const double tau = pt->tau_0 * pt->angular_rescaling;
  if (pt->tensor) return pt->pr.tensor_k_max_tau0_over_l_max * pt->l_max_tensors / tau;
  int l_src = pt->l_max_sources > 0 ? pt->l_max_sources : pt->l_max_cl;
  double l_reach = fmax(fmax(l_src, pt->l_max_cl + pt->pr.cmb_k_l_margin), pt->pr.cmb_k_l_floor);
  return pt->pr.cmb_k_max_tau0_over_l_max * l_reach / tau;
}
