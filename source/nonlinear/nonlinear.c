/* Non-linear stage: keys, the method at each sample redshift, lookups. See nonlinear.h. */
#include "nonlinear.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "spline.h"

static int read_method(struct nonlinear *nl, struct ini *ini, vf_err *err) {
  static const char *const keys[] = {"non_linear", "non linear"};
  int which;
  char where[256], value[64] = "";
  VF_TRY(err, ini_get_one_of(ini, keys, 2, &which, err));
  nl->method = NL_NONE;
  if (which < 0) return VF_OK;
  VF_TRY(err, ini_get_string(ini, keys[which], value, sizeof value, NULL, err));
  if (strcasecmp(value, "halofit") == 0)
    nl->method = NL_HALOFIT;
  else if (strcasecmp(value, "hmcode") == 0)
    nl->method = NL_HMCODE;
  else
    VF_CHECK(err, value[0] == 0 || strcasecmp(value, "none") == 0 || strcasecmp(value, "no") == 0,
             "%s: '%s' is not one of none, halofit, hmcode", ini_where(ini, keys[which], where, sizeof where), value);
  return VF_OK;
}

/* hmcode_version (CLASS also reads HMcode_version, "hmcode version"; "2015" is its name for 2016) */
static int read_hmcode(struct nonlinear *nl, struct ini *ini, vf_err *err) {
  static const char *const version_keys[] = {"hmcode_version", "HMcode_version", "hmcode version"};
  static const char *const feedback_keys[] = {"feedback model", "feedback_model"};
  char where[256], value[64];
  int which, found_eta, found_c;
  nl->hm.version = HMCODE_2020;
  VF_TRY(err, ini_get_one_of(ini, version_keys, 3, &which, err));
  if (which >= 0) {
    VF_TRY(err, ini_get_string(ini, version_keys[which], value, sizeof value, NULL, err));
    if (strcmp(value, "2015") == 0) snprintf(value, sizeof value, "2016");
    vf_err e;
    VF_CHECK(err, hmcode_version_from_name(value, &nl->hm.version, &e) == VF_OK,
             "%s: '%s' is not one of 2016, 2020, 2020_baryonic_feedback",
             ini_where(ini, version_keys[which], where, sizeof where), value);
  }
  const int v2016 = nl->hm.version == HMCODE_2016, fb = nl->hm.version == HMCODE_2020_FEEDBACK;
  enum hmcode_feedback model = HMCODE_FB_EMU_DMONLY;
  int which_fb;
  VF_TRY(err, ini_get_one_of(ini, feedback_keys, 2, &which_fb, err));
  if (which_fb >= 0) {
    VF_TRY(err, ini_get_string(ini, feedback_keys[which_fb], value, sizeof value, NULL, err));
    vf_err e;
    VF_CHECK(err, hmcode_feedback_from_name(value, &model, &e) == VF_OK,
             "%s: '%s' is not one of emu_dmonly, owls_dmonly, owls_ref, owls_agn, owls_dblim",
             ini_where(ini, feedback_keys[which_fb], where, sizeof where), value);
  }
  hmcode_feedback_params(model, &nl->hm.eta_0, &nl->hm.c_min);
  double eta_0 = 0, c_min = 0;
  VF_TRY(err, ini_get_double(ini, "eta_0", &eta_0, &found_eta, err));
  VF_TRY(err, ini_get_double(ini, "c_min", &c_min, &found_c, err));
  VF_CHECK(err, which_fb < 0 || !(found_eta || found_c),
           "%s: give either a feedback model or eta_0 / c_min, not both (as CLASS)",
           ini_where(ini, feedback_keys[which_fb], where, sizeof where));
  /* CLASS's rule: one of the two gives the other by eta_0 = 0.98 - 0.12 c_min (Mead et al. 2015) */
  if (found_eta && found_c)
    nl->hm.eta_0 = eta_0, nl->hm.c_min = c_min;
  else if (found_eta)
    nl->hm.eta_0 = eta_0, nl->hm.c_min = (0.98 - eta_0) / 0.12;
  else if (found_c)
    nl->hm.c_min = c_min, nl->hm.eta_0 = 0.98 - 0.12 * c_min;
  nl->hm.log10_T_heat = 7.8; /* CLASS's default */
  int found_T;
  VF_TRY(err, ini_get_double(ini, "log10T_heat_hmcode", &nl->hm.log10_T_heat, &found_T, err));
  double z_inf = 10.;
  int found_zinf;
  VF_TRY(err, ini_get_double(ini, "z_infinity", &z_inf, &found_zinf, err));
  if (nl->method != NL_HMCODE) return VF_OK; /* nonlinear_read notes the keys then */
  if (!v2016 && (which_fb >= 0 || found_eta || found_c))
    ini_note(ini, "%s: feedback model, eta_0 and c_min are HMcode-2016's: not used by hmcode_version = %s",
             ini_where(ini, which_fb >= 0 ? feedback_keys[which_fb] : found_eta ? "eta_0" : "c_min", where,
                       sizeof where),
             fb ? "2020_baryonic_feedback" : "2020");
  if (!fb && found_T)
    ini_note(ini, "%s: log10T_heat_hmcode is read by hmcode_version = 2020_baryonic_feedback only: not used",
             ini_where(ini, "log10T_heat_hmcode", where, sizeof where));
  if (found_zinf)
    ini_note(ini, "%s: z_infinity (CLASS's start of HMcode's growth integral) is not used: vfclass's HMcode "
             "integrates the growth from its own early time (hmcode.h)", ini_where(ini, "z_infinity", where, sizeof where));
  return VF_OK;
}

static int read_precision(struct nonlinear *nl, struct ini *ini, vf_err *err) {
  char where[256];
  nl->hf = halofit_default_precision();
  const struct {
    const char *key;
    double *v, lo, hi;
  } keys[] = {
      {"halofit_k_per_decade", &nl->hf.k_per_decade, 5., 1e5},
      {"halofit_sigma_precision", &nl->hf.sigma_precision, 1e-10, 0.5},
      {"halofit_tol_sigma", &nl->hf.tol_sigma, 1e-12, 1e-2},
      {"halofit_min_k_nonlinear", &nl->hf.min_k_nonlinear, 1e-7, 1e-1},
      {"nonlinear_lensing_z_max", &nl->lensing_z_max, 0., 100.},
      {"nonlinear_lensing_k_max", &nl->lensing_k_max, 0., 100.},
  };
  nl->lensing_z_max = 10.;
  /* HMcode-2020's calibration limit (Mead et al. 2021). The non-linear phiphi takes modes far beyond
   * the linear one's: at L = 2000, those between 5/Mpc (where CLASS's stop) and 10 h/Mpc add 0.4 %, and
   * beyond, where no halo model is calibrated, another 1.4 % (explanatory.ini). */
  nl->lensing_k_max = 10.;
  for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
    VF_TRY(err, ini_get_double(ini, keys[i].key, keys[i].v, NULL, err));
    VF_CHECK(err, *keys[i].v >= keys[i].lo && *keys[i].v <= keys[i].hi, "%s: %g must be in [%g, %g]",
             ini_where(ini, keys[i].key, where, sizeof where), *keys[i].v, keys[i].lo, keys[i].hi);
  }
  /* CLASS: k_max is at least nonlinear_min_k_max, which halofit_min_k_max / hmcode_min_k_max raise */
  nl->min_k_max = 5.;
  VF_TRY(err, ini_get_double(ini, "nonlinear_min_k_max", &nl->min_k_max, NULL, err));
  const char *method_key = nl->method == NL_HMCODE ? "hmcode_min_k_max" : "halofit_min_k_max";
  for (int i = 0; i < 2; i++) {
    const char *key = i ? "hmcode_min_k_max" : "halofit_min_k_max";
    double v = 0;
    int found;
    VF_TRY(err, ini_get_double(ini, key, &v, &found, err));
    if (!found) continue;
    if (nl->method != NL_NONE && strcmp(key, method_key) == 0) nl->min_k_max = fmax(nl->min_k_max, v);
  }
  VF_CHECK(err, nl->min_k_max > 0 && nl->min_k_max <= PT_K_MAX_PK, "%s: %g must be in (0, %g] 1/Mpc",
           ini_where(ini, "nonlinear_min_k_max", where, sizeof where), nl->min_k_max, PT_K_MAX_PK);
  return VF_OK;
}

int nonlinear_read(struct nonlinear *nl, struct ini *ini, struct perturbations *pt, vf_err *err) {
  memset(nl, 0, sizeof *nl);
  char where[256];
  VF_TRY(err, read_method(nl, ini, err));
  VF_TRY(err, read_hmcode(nl, ini, err));
  VF_TRY(err, read_precision(nl, ini, err));
  nl->verbose = 0;
  VF_TRY(err, ini_get_int(ini, "nonlinear_verbose", &nl->verbose, NULL, err));
  /* pk_eq (Casarini et al.'s mapping of w0-wa dark energy for halofit): vfclass has no such fluid */
  int pk_eq = 0, found_eq;
  VF_TRY(err, ini_get_bool(ini, "pk_eq", &pk_eq, &found_eq, err));
  if (pk_eq)
    ini_note(ini, "%s: pk_eq changes nothing here: it maps a w0-wa dark-energy fluid, which this run does not "
             "have (CLASS ignores it too then)", ini_where(ini, "pk_eq", where, sizeof where));
  pt->k_max_nonlinear = pt->z_max_nonlinear = pt->k_max_lensing_nonlinear = 0;
  /* the keys of the methods not selected: read (CLASS reads them only for their method), noted */
  static const char *const hmcode_keys[] = {"hmcode_version", "HMcode_version", "hmcode version", "feedback model",
                                            "feedback_model", "eta_0", "c_min", "log10T_heat_hmcode", "z_infinity",
                                            "hmcode_min_k_max", "halofit_min_k_max"};
  for (size_t i = 0; i < sizeof hmcode_keys / sizeof hmcode_keys[0]; i++) {
    int for_method = nl->method == NL_HMCODE ? i < 10 : nl->method == NL_HALOFIT ? i == 10 : 0;
    if (!for_method && ini_lookup(ini, hmcode_keys[i]) != NULL)
      ini_note(ini, "%s: not used with non_linear = %s", ini_where(ini, hmcode_keys[i], where, sizeof where),
               nl->method == NL_NONE ? "none" : nl->method == NL_HALOFIT ? "halofit" : "hmcode");
  }
  if (nl->method == NL_NONE) return VF_OK;
  VF_CHECK(err, pt->output & (PT_OUT_MPK | PT_OUT_LCL),
           "%s: a non-linear P(k) serves output mPk and the lensed C_l (lCl): add one of them to 'output'",
           ini_where(ini, ini_lookup(ini, "non_linear") ? "non_linear" : "non linear", where, sizeof where));
  pt->k_max_nonlinear = nl->min_k_max;
  if (pt->output & PT_OUT_LCL) pt->z_max_nonlinear = nl->lensing_z_max, pt->k_max_lensing_nonlinear = nl->lensing_k_max;
  return VF_OK;
}

/* ---- the method at each sample ---- */

static double *row(const struct nonlinear *nl, double *table, int ia, int iz) {
  return table + ((size_t)ia * nl->n_z + iz) * nl->n_k;
}

static const char *method_name(const struct nonlinear *nl) {
  if (nl->method == NL_HALOFIT) return "halofit";
  return nl->hm.version == HMCODE_2016 ? "HMcode-2016" : nl->hm.version == HMCODE_2020 ? "HMcode-2020"
                                                                                      : "HMcode-2020_baryonic_feedback";
}

/* The fields (species with an oscillation scale) whose spectrum the method is applied to. */
static void field_note(struct nonlinear *nl, const struct background *ba) {
  char names[256] = "";
  size_t len = 0;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->a_osc != NULL && len < sizeof names)
      len += (size_t)snprintf(names + len, sizeof names - len, "%s%s", len ? ", " : "", ba->type[s]->name);
  if (len == 0) return;
  snprintf(nl->note, sizeof nl->note,
           "non-linear P(k) of a run with ultralight field(s) %s: %s is applied to the linear spectrum that holds "
           "the field, but it was calibrated on CDM simulations and knows nothing of the field's Jeans scale or "
           "cores; an approximation (naive non-linear modelling biases ultralight-axion fits, Gaughan et al. "
           "2026, arXiv:2605.12054)%s",
           names, method_name(nl),
           nl->n_angles > 1 ? "; per angle gamma_k: halo terms from the isotropic part, two-halo term from "
                              "P(k, gamma_k) (doc/nonlinear.md)" : "");
}

/* The dark energy's equation of state at one time: the species that are neither matter nor
 * radiation (SPECIES_OTHER: Λ, a fluid) together; -1 when there are none. halofit takes it at each z,
 * as Takahashi et al.'s fit does. */
static double dark_energy_w(const struct background *ba, const struct bg_point *bg) {
  double rho = 0, p = 0;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->kind == SPECIES_OTHER) rho += bg->rho[s], p += bg->p[s];
  return rho > 0 ? p / rho : -1.;
}

/* HMcode's dark energy is w(a) = w0 + wa (1 - a) (Mead et al. 2016, 2021): w0 and wa read off the
 * background at a = 1 and 1/2, and checked at a = 3/4, 1/4, 1/8, so that any other history (a fluid
 * beside Λ, a field acting as dark energy) is an error instead of a silently wrong growth. */
static int dark_energy_w0_wa(const struct background *ba, double *w0, double *wa, vf_err *err) {
  struct bg_point bg;
  VF_TRY(err, background_at_z(ba, 0., &bg, err));
  *w0 = dark_energy_w(ba, &bg);
  VF_TRY(err, background_at_z(ba, 1., &bg, err));
  *wa = (dark_energy_w(ba, &bg) - *w0) / 0.5;
  static const double a_check[] = {0.75, 0.25, 0.125};
  for (int i = 0; i < 3; i++) {
    VF_TRY(err, background_at_z(ba, 1. / a_check[i] - 1., &bg, err));
    double w = dark_energy_w(ba, &bg), w_cpl = *w0 + *wa * (1. - a_check[i]);
    VF_CHECK(err, fabs(w - w_cpl) < 1e-8,
             "non_linear: HMcode takes dark energy with w(a) = w0 + wa (1 - a); this run's has w = %.8g at "
             "a = %g where w0 = %.8g, wa = %.8g give %.8g (a fluid beside a cosmological constant?): use "
             "Omega_Lambda = 0 with the fluid, or non_linear = halofit, or none",
             w, a_check[i], *w0, *wa, w_cpl);
  }
  return VF_OK;
}

/* The method on one pair of linear rows (Mpc^3) at z; *ok = 0 when not computable there, and then
 * *no_scale = 1 when HMcode finds no halo collapsed (hmcode_info.has_scale; *sigma8 its sigma_8) rather
 * than a non-linear scale beyond the modes. two_halo
 * (may be NULL): the fraction of P_lin the method's two-halo term carries, T(k) (doc/nonlinear.md):
 * halofit's quasi-linear term over P_lin; HMcode's P_2h / P_lin (hmcode_two_halo_fraction: each
 * version's damping, with the de-wiggled P taken as P_lin). */
static int method_at(const struct nonlinear *nl, const struct background *ba, const struct hmcode *hm, double z,
                     double f_nu, const double *k, const double *pk, const double *pk_cb, double *pk_nl,
                     double *pk_cb_nl, double *two_halo, int *ok, int *no_scale, double *sigma8, double *k_nl,
                     vf_err *err) {
  *ok = *no_scale = 0;
  *sigma8 = NAN;
  const int n = nl->n_k;
  if (nl->method == NL_HALOFIT) {
    struct bg_point bg;
    VF_TRY(err, background_at_z(ba, z, &bg, err));
    struct halofit_cosmo co = {.h = ba->h, .Omega_m = bg.Omega_m, .Omega_v = 1. - bg.Omega_m - bg.Omega_r,
                               .w = dark_energy_w(ba, &bg), .f_nu = f_nu};
    struct halofit_info info;
    VF_TRY(err, halofit_pk_nl(&nl->hf, &co, n, k, pk, pk_nl, two_halo, &info, err));
    if (two_halo)
      for (int i = 0; i < n; i++) two_halo[i] /= pk[i];
    if (pk_cb != NULL) {
      /* the cold species' spectrum without Bird et al.'s neutrino terms, which model the total
       * matter's (as CLASS) */
      struct halofit_cosmo co_cb = co;
      co_cb.f_nu = 0;
      struct halofit_info info_cb;
      VF_TRY(err, halofit_pk_nl(&nl->hf, &co_cb, n, k, pk_cb, pk_cb_nl, NULL, &info_cb, err));
      info.computable &= info_cb.computable;
    }
    *ok = info.computable;
    *k_nl = info.k_sigma;
    return VF_OK;
  }
  struct hmcode_info info;
  VF_TRY(err, hmcode_pk_nl(hm, z, n, k, pk, pk_cb, pk_nl, pk_cb_nl, &info, err));
  if (two_halo) hmcode_two_halo_fraction(hm, &info, n, k, two_halo);
  *sigma8 = info.sigma8;
  *no_scale = !info.has_scale;
  /* CLASS's criterion: the correction exists where the non-linear scale lies inside the modes
   * (HMcode extrapolates P beyond them, but the lensing potential is then CLASS's) */
  *k_nl = 1. / info.R_nl;
  *ok = info.has_scale && *k_nl <= k[n - 1];
  return VF_OK;
}

/* The linear rows the method sees at sample iz (or, iz < 0, at z from the spectra's spline in z):
 * one angle: that angle's; several: the statistically isotropic part 1/2 int P dmu, from the least-
 * squares fit of the paper's P(k, gamma) = A(k) - B(k) cos^4 gamma to the run's angles, A - B/5
 * (doc/nonlinear.md). cb: the cold species'. */
static int linear_rows(const struct nonlinear *nl, int cb, int iz, double z, const double *k, double *out, vf_err *err) {
  const struct spectra *sp = nl->sp;
  const int n = nl->n_k, na = nl->n_angles;
  double c4[PT_MAX_ANGLES], c_mean = 0, c_var = 0;
  for (int ia = 0; ia < na; ia++) {
    double c = cos(nl->gamma_k[ia]);
    c4[ia] = c * c * c * c;
    c_mean += c4[ia] / na;
  }
  for (int ia = 0; ia < na; ia++) c_var += (c4[ia] - c_mean) * (c4[ia] - c_mean);
  for (int ik = 0; ik < n; ik++) {
    double p[PT_MAX_ANGLES], p_mean = 0, cov = 0;
    for (int ia = 0; ia < na; ia++) {
      if (iz >= 0)
        p[ia] = exp((cb ? sp->ln_pk_cb : sp->ln_pk)[((size_t)ia * nl->n_z + iz) * n + ik]);
      else
        VF_TRY(err, (cb ? spectra_pk_cb_at : spectra_pk_at)(sp, k[ik], z, ia, &p[ia], err));
      p_mean += p[ia] / na;
    }
    for (int ia = 0; ia < na; ia++) cov += (c4[ia] - c_mean) * (p[ia] - p_mean);
    double B = c_var > 1e-12 ? -cov / c_var : 0, A = p_mean + B * c_mean;
    out[ik] = na == 1 ? p[0] : A - B / 5.;
    VF_CHECK(err, out[ik] > 0, "nonlinear: the isotropic part of P(k, gamma_k) is %g at k = %g 1/Mpc, z = %g: the "
             "angles' spectra do not follow the cos^4 form", out[ik], k[ik], iz >= 0 ? expm1(nl->ln_1pz[iz]) : z);
  }
  return VF_OK;
}

/* Where the correction ends (first failing sample z_bad, the one below z_ok computed): bisected in z
 * on P_lin splined in z by the spectra stage, so that the lensing potential's correction ends where
 * CLASS's does (at its first source time without it) rather than at the coarser samples. The last
 * computable z and its ratio (of linear_rows' spectrum) are kept as the edge row. */
#define NL_EDGE_STEPS 12
static int find_edge(struct nonlinear *nl, const struct background *ba, const struct hmcode *hm, double f_nu,
                     const double *k, double *pk, double *pk_nl, double z_ok, double z_bad, vf_err *err) {
  const int n = nl->n_k;
  VF_ALLOC(err, nl->ratio_edge, n);
  for (int step = 0; step < NL_EDGE_STEPS; step++) {
    double z = 0.5 * (z_ok + z_bad), k_nl;
    VF_TRY(err, linear_rows(nl, 0, -1, z, k, pk, err));
    int ok = 0, no_scale;
    double sigma8;
    vf_err scratch;
    if (method_at(nl, ba, hm, z, f_nu, k, pk, NULL, pk_nl, NULL, NULL, &ok, &no_scale, &sigma8, &k_nl, &scratch) != VF_OK)
      ok = 0;
    if (!ok) {
      z_bad = z;
      continue;
    }
    z_ok = z;
    for (int ik = 0; ik < n; ik++) {
      nl->ratio_edge[ik] = log(pk_nl[ik] / pk[ik]);
      VF_CHECK(err, isfinite(nl->ratio_edge[ik]), "nonlinear: %s gives ln(P_nl/P_lin) = %g at k = %g 1/Mpc, z = %g",
               method_name(nl), nl->ratio_edge[ik], k[ik], z);
    }
    nl->n_edge = 1;
  }
  nl->x_edge = log1p(z_ok);
  return VF_OK;
}

/* The note (nl->note, after the field's) when the correction ends because no halo has collapsed
 * (HMcode: sigma(R) < delta_c at every halo mass it considers), even at the user's redshifts:
 * P_nl = P_lin from z_end on, as CLASS above the z where its method finds no non-linear scale. */
static void no_scale_note(struct nonlinear *nl, double z_end, double z_first, double sigma8) {
  size_t len = strlen(nl->note);
  char from[64] = "at any redshift";
  if (z_end > 0) snprintf(from, sizeof from, "from z = %.3g on", z_end);
  snprintf(nl->note + len, sizeof nl->note - len,
           "%snon_linear = hmcode: %s finds no non-linear scale %s (sigma(R) < delta_c at every halo mass it "
           "considers, M >= %g Msun/h; sigma_8 = %.3g at z = %.3g): the model has no collapsed haloes where "
           "HMcode's fits are calibrated, so P_nl = P_lin there (doc/nonlinear.md)",
           len ? "; " : "", method_name(nl), from, hmcode_default_precision().M_min, sigma8, z_first);
}

/* One thread's rows. */
struct nl_work {
  double *pk, *pk_cb, *pk_nl, *pk_cb_nl, *two_halo;
};

/* The method at sample iz and the angles' rows there; *ok_all = 0 where it is not computable, and
 * *no_scale = 1 when that is because no halo has collapsed (then P_nl = P_lin even at the user's z). */
static int sample_at(struct nonlinear *nl, const struct background *ba, const struct hmcode *hm, double z_user,
                     double f_nu, const double *k, struct nl_work *w, int iz, int *ok_all, int *no_scale,
                     double *sigma8, double *k_nl_out, vf_err *err) {
  const struct spectra *sp = nl->sp;
  const int n = nl->n_k, n_rows = nl->ia_lensing + 1;
  double *pk = w->pk, *pk_cb = w->pk_cb, *pk_nl = w->pk_nl, *pk_cb_nl = w->pk_cb_nl, *two_halo = w->two_halo;
  const double z = expm1(nl->ln_1pz[iz]);
  *ok_all = 0;
  VF_TRY(err, linear_rows(nl, 0, iz, z, k, pk, err));
  if (nl->has_cb) VF_TRY(err, linear_rows(nl, 1, iz, z, k, pk_cb, err));
  /* at the user's redshifts a failure is an error; above, the end of the corrected range */
  const int user_z = z <= z_user * (1 + 1e-9) + 1e-9;
  int ok = 0;
  double k_nl = NAN;
  vf_err scratch;
  int st = method_at(nl, ba, hm, z, f_nu, k, pk, nl->has_cb ? pk_cb : NULL, pk_nl, pk_cb_nl, two_halo, &ok,
                     no_scale, sigma8, &k_nl, user_z ? err : &scratch);
  if (st != VF_OK && user_z) {
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  if (st != VF_OK) *no_scale = 0;
  if (!ok && user_z && !*no_scale)
    VF_FAIL(err, "nonlinear: %s finds no non-linear scale at z = %g with the modes up to k = %g 1/Mpc: raise "
                 "nonlinear_min_k_max or P_k_max_1/Mpc", method_name(nl), z, k[n - 1]);
  *ok_all = st == VF_OK && ok;
  /* the angles' rows: P_nl(k, gamma) = P_nl[P_iso] + T (P(k, gamma) - P_iso) (one angle: P_nl itself),
   * and with several angles the isotropic part's own row (ia_lensing) */
  for (int ia = 0; *ok_all && ia < n_rows; ia++)
    for (int cb = 0; cb <= nl->has_cb; cb++) {
      const double *iso = cb ? pk_cb : pk, *iso_nl = cb ? pk_cb_nl : pk_nl;
      double *r = row(nl, cb ? nl->ln_ratio_cb : nl->ln_ratio, ia, iz);
      for (int ik = 0; ik < n; ik++) {
        if (ia == nl->ia_lensing) {
          r[ik] = log(iso_nl[ik] / iso[ik]);
          VF_CHECK(err, isfinite(r[ik]), "nonlinear: %s gives ln(P_nl/P_lin) = %g at k = %g 1/Mpc, z = %g",
                   method_name(nl), r[ik], k[ik], z);
          continue;
        }
        double p = exp((cb ? sp->ln_pk_cb : sp->ln_pk)[((size_t)ia * nl->n_z + iz) * n + ik]);
        double p_nl = iso_nl[ik] + two_halo[ik] * (p - iso[ik]);
        if (!(p_nl > 0 && isfinite(p_nl)))
          VF_FAIL(err, "nonlinear: P_nl(gamma_k = %g) = %g at k = %g 1/Mpc, z = %g: the "
                       "anisotropic two-halo term exceeds the isotropic P_nl", nl->gamma_k[ia], p_nl, k[ik], z);
        r[ik] = log(p_nl / p);
        VF_CHECK(err, isfinite(r[ik]), "nonlinear: %s gives ln(P_nl/P_lin) = %g at k = %g 1/Mpc, z = %g, gamma_k = %g",
                 method_name(nl), r[ik], k[ik], z, nl->gamma_k[ia]);
      }
      VF_TRY(err, spline_init1(nl->ln_k, r, n, SPLINE_NOT_A_KNOT, row(nl, cb ? nl->d2_ratio_cb : nl->d2_ratio, ia, iz), err));
    }
  *k_nl_out = k_nl;
  return VF_OK;
}

static int compute(struct nonlinear *nl, const struct background *ba, const struct perturbations *pt,
                   const struct primordial *pm, const struct spectra *sp, vf_err *err) {
  nl->sp = sp;
  if (nl->method == NL_NONE || !pt->has_modes) return VF_OK;
  double w0 = -1, wa = 0;
  VF_TRY(err, dark_energy_w0_wa(ba, &w0, &wa, err));
  nl->n_k = sp->n_k, nl->n_z = sp->n_z, nl->n_angles = sp->n_angles, nl->has_cb = sp->has_cb;
  /* several angles: one more row, the isotropic part's (the lensing potential's correction) */
  const int n_rows = nl->n_angles + (nl->n_angles > 1);
  nl->ia_lensing = n_rows - 1;
  for (int ia = 0; ia < nl->n_angles; ia++) nl->gamma_k[ia] = pt->gamma_k[ia];
  size_t n_tab = (size_t)n_rows * nl->n_z * nl->n_k;
  VF_ALLOC(err, nl->ln_k, nl->n_k);
  VF_ALLOC(err, nl->ln_1pz, nl->n_z);
  VF_ALLOC(err, nl->ln_ratio, n_tab);
  VF_ALLOC(err, nl->d2_ratio, n_tab);
  VF_ALLOC(err, nl->k_nl, (size_t)nl->n_angles * nl->n_z);
  if (nl->has_cb) {
    VF_ALLOC(err, nl->ln_ratio_cb, n_tab);
    VF_ALLOC(err, nl->d2_ratio_cb, n_tab);
  }
  for (int i = 0; i < nl->n_angles * nl->n_z; i++) nl->k_nl[i] = NAN;
  memcpy(nl->ln_k, sp->ln_k, sizeof(double) * nl->n_k);
  memcpy(nl->ln_1pz, sp->ln_1pz, sizeof(double) * nl->n_z);
  field_note(nl, ba);
  double Omega_nu = 0;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->kind == SPECIES_NONCOLD) Omega_nu += ba->Omega0[s];
  const double f_nu = Omega_nu / ba->Omega0_m;
  struct hmcode hm;
  memset(&hm, 0, sizeof hm);
  if (nl->method == NL_HMCODE) {
    double Omega_b = ba->index_b >= 0 ? ba->Omega0[ba->index_b] : 0;
    struct hmcode_cosmo co = {.h = ba->h, .Omega_m = ba->Omega0_m, .Omega_b = Omega_b,
                              .Omega_cdm = ba->Omega0_m - Omega_b - Omega_nu, .Omega_nu = Omega_nu,
                              .Omega_de = 1. - ba->Omega0_m - ba->Omega0_k, .Omega_k = ba->Omega0_k, .w0 = w0,
                              .wa = wa, .n_s = pm->n_s,
                              .T_cmb = ba->T_cmb};
    VF_TRY(err, hmcode_init(&co, &nl->hm, NULL, &hm, err));
    if (hm.note[0]) fprintf(stderr, "note: HMcode: %s\n", hm.note);
  }
  /* the redshifts the user may ask P(k, z) at must be computable; above them (the lensing
   * potential's samples) the correction ends where the method first fails, as in CLASS */
  double z_user = pt->z_max_pk;
  for (int i = 0; i < pt->n_z_pk; i++) z_user = fmax(z_user, pt->z_pk[i]);
  int status = VF_OK, n = nl->n_k;
  double *k = NULL, *pk = NULL, *pk_cb = NULL, *pk_nl = NULL, *pk_cb_nl = NULL, *two_halo = NULL;
  VF_ALLOC(err, k, n);
  if ((pk = malloc(sizeof(double) * n)) == NULL || (pk_cb = malloc(sizeof(double) * n)) == NULL ||
      (pk_nl = malloc(sizeof(double) * n)) == NULL || (pk_cb_nl = malloc(sizeof(double) * n)) == NULL ||
      (two_halo = malloc(sizeof(double) * n)) == NULL)
    VF_FAIL_GOTO(err, status, done, "nonlinear: out of memory");
  for (int ik = 0; ik < n; ik++) k[ik] = exp(nl->ln_k[ik]);
  nl->n_computed = nl->n_z;
  /* the samples in parallel (each independent; those above the first failure are not used), then
   * the first failure, in z order */
  int *state = NULL; /* 0 computed, 1 not computable (3: no halo collapsed), 2 an error */
  double *k_nl_z = NULL, *sigma8_z;
  VF_ALLOC(err, state, nl->n_z);
  VF_ALLOC(err, k_nl_z, 2 * (size_t)nl->n_z);
  sigma8_z = k_nl_z + nl->n_z;
  vf_err first;
  int first_iz = nl->n_z;
#pragma omp parallel
  {
    struct nl_work w = {malloc(sizeof(double) * n), malloc(sizeof(double) * n), malloc(sizeof(double) * n),
                        malloc(sizeof(double) * n), malloc(sizeof(double) * n)};
    const int have = w.pk && w.pk_cb && w.pk_nl && w.pk_cb_nl && w.two_halo;
#pragma omp for schedule(dynamic, 1)
    for (int iz = 0; iz < nl->n_z; iz++) {
      vf_err local;
      int ok_all = 0, no_scale = 0;
      int st = have ? sample_at(nl, ba, &hm, z_user, f_nu, k, &w, iz, &ok_all, &no_scale, &sigma8_z[iz], &k_nl_z[iz],
                                &local)
                    : vf_err_set(&local, __FILE__, __LINE__, __func__, "nonlinear: out of memory");
      state[iz] = st != VF_OK ? 2 : ok_all ? 0 : no_scale ? 3 : 1;
      if (st != VF_OK) {
#pragma omp critical(nonlinear_error)
        if (iz < first_iz) {
          first_iz = iz;
          first = local;
        }
      }
    }
    free(w.pk);
    free(w.pk_cb);
    free(w.pk_nl);
    free(w.pk_cb_nl);
    free(w.two_halo);
  }
  nl->n_computed = nl->n_z;
  for (int iz = 0; iz < nl->n_z; iz++) {
    if (state[iz] == 2) {
      *err = first;
      vf_err_push(err, __FILE__, __LINE__, __func__);
      status = VF_ERR;
      break;
    }
    if (state[iz] == 1 || state[iz] == 3) {
      nl->n_computed = iz;
      if (iz > 0) status = find_edge(nl, ba, &hm, f_nu, k, pk, pk_nl, expm1(nl->ln_1pz[iz - 1]), expm1(nl->ln_1pz[iz]), err);
      const double z_end = nl->n_edge ? expm1(nl->x_edge) : expm1(nl->ln_1pz[iz]);
      if (state[iz] == 3) no_scale_note(nl, z_end, expm1(nl->ln_1pz[iz]), sigma8_z[iz]);
      if (nl->verbose >= 1)
        printf("nonlinear: no correction from z = %g on (%s): P_nl = P_lin there\n", z_end,
               state[iz] == 3 ? "no halo has collapsed" : "the non-linear scale is beyond the modes");
      break;
    }
    for (int ia = 0; ia < nl->n_angles; ia++) nl->k_nl[ia * nl->n_z + iz] = k_nl_z[iz];
  }
  free(state);
  free(k_nl_z);
  if (status != VF_OK) goto done;
  if (nl->verbose >= 1 && nl->n_computed > 0)
    printf("nonlinear: %s at %d of %d sample redshifts, k_nl(z = 0) = %g 1/Mpc\n",
           method_name(nl), nl->n_computed, nl->n_z, nl->k_nl[0]);
done:
  free(k);
  free(pk);
  free(pk_cb);
  free(pk_nl);
  free(pk_cb_nl);
  free(two_halo);
  if (nl->method == NL_HMCODE) hmcode_free(&hm);
  return status;
}

int nonlinear_init(struct nonlinear *nl, const struct background *ba, const struct perturbations *pt,
                   const struct primordial *pm, const struct spectra *sp, vf_err *err) {
  if (compute(nl, ba, pt, pm, sp, err) != VF_OK) {
    nonlinear_free(nl);
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  if (nl->note[0]) fprintf(stderr, "note: %s\n", nl->note);
  return VF_OK;
}

void nonlinear_free(struct nonlinear *nl) {
  free(nl->ln_k);
  free(nl->ln_1pz);
  free(nl->ln_ratio);
  free(nl->d2_ratio);
  free(nl->ln_ratio_cb);
  free(nl->d2_ratio_cb);
  free(nl->k_nl);
  free(nl->ratio_edge);
  nl->ratio_edge = NULL;
  nl->n_edge = 0;
  nl->ln_k = nl->ln_1pz = nl->ln_ratio = nl->d2_ratio = nl->ln_ratio_cb = nl->d2_ratio_cb = nl->k_nl = NULL;
  nl->n_computed = nl->n_k = nl->n_z = 0;
}

/* ---- lookups ---- */

/* ln(P_nl / P_lin) at ln k, z: the rows splined in ln k, then the computed samples in ln(1+z); 0
 * beyond the last computed sample. */
static int ln_ratio_of(const struct nonlinear *nl, int cb, double ln_k, double z, int ia, double *r, vf_err *err) {
  *r = 0;
  if (nl->method == NL_NONE || nl->n_computed == 0) return VF_OK;
  double *table = cb ? nl->ln_ratio_cb : nl->ln_ratio, *d2 = cb ? nl->d2_ratio_cb : nl->d2_ratio;
  ln_k = fmin(fmax(ln_k, nl->ln_k[0]), nl->ln_k[nl->n_k - 1]);
  double x = log1p(z);
  const int m = nl->n_computed;
  if (x > nl->ln_1pz[m - 1] + 1e-12) return VF_OK;
  for (int iz = 0; iz < m; iz++)
    if (fabs(nl->ln_1pz[iz] - x) < 1e-12)
      return spline_eval1(nl->ln_k, row(nl, table, ia, iz), row(nl, d2, ia, iz), nl->n_k, ln_k, r, NULL, err);
  double values[PT_MAX_Z_SAMPLES], d2z[PT_MAX_Z_SAMPLES];
  for (int iz = 0; iz < m; iz++)
    VF_TRY(err, spline_eval1(nl->ln_k, row(nl, table, ia, iz), row(nl, d2, ia, iz), nl->n_k, ln_k, &values[iz], NULL, err));
  VF_TRY(err, spline_init1(nl->ln_1pz, values, m, SPLINE_NOT_A_KNOT, d2z, err));
  VF_TRY(err, spline_eval1(nl->ln_1pz, values, d2z, m, x, r, NULL, err));
  return VF_OK;
}

static int pk_nl_of(const struct nonlinear *nl, int cb, double k, double z, int ia, double *pk, vf_err *err) {
  double lin, r;
  VF_TRY(err, cb ? spectra_pk_cb_at(nl->sp, k, z, ia, &lin, err) : spectra_pk_at(nl->sp, k, z, ia, &lin, err));
  VF_TRY(err, ln_ratio_of(nl, cb, log(k), z, ia, &r, err));
  *pk = lin * exp(r);
  return VF_OK;
}

int nonlinear_pk_at(const struct nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err) {
  return pk_nl_of(nl, 0, k, z, ia, pk, err);
}

int nonlinear_pk_cb_at(const struct nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err) {
  return pk_nl_of(nl, 1, k, z, ia, pk, err);
}

int nonlinear_k_nl_at(const struct nonlinear *nl, double z, int ia, double *k_nl, vf_err *err) {
  VF_CHECK(err, nl->method != NL_NONE, "nonlinear: no non-linear scale without non_linear");
  VF_CHECK(err, ia >= 0 && ia < nl->n_angles, "nonlinear: angle index %d outside [0, %d)", ia, nl->n_angles);
  const int m = nl->n_computed;
  double x = log1p(z);
  VF_CHECK(err, m >= 1 && x >= nl->ln_1pz[0] - 1e-12 && x <= nl->ln_1pz[m - 1] + 1e-12,
           "nonlinear: the non-linear scale was not computed at z = %g", z);
  double values[PT_MAX_Z_SAMPLES], d2z[PT_MAX_Z_SAMPLES];
  for (int iz = 0; iz < m; iz++) values[iz] = log(nl->k_nl[ia * nl->n_z + iz]);
  if (m == 1) {
    *k_nl = exp(values[0]);
    return VF_OK;
  }
  VF_TRY(err, spline_init1(nl->ln_1pz, values, m, SPLINE_NOT_A_KNOT, d2z, err));
  VF_TRY(err, spline_eval1(nl->ln_1pz, values, d2z, m, fmin(fmax(x, nl->ln_1pz[0]), nl->ln_1pz[m - 1]), k_nl, NULL, err));
  *k_nl = exp(*k_nl);
  return VF_OK;
}

/* Bilinear in ln k and ln(1+z) between the modes and samples: the correction is smooth in both, and
 * this runs for every (q, source time) of the lensing potential. */
static int bracket(const double *x, int n, double v, double *u) {
  if (v <= x[0]) return *u = 0, 0;
  if (v >= x[n - 1]) return *u = 1, n - 2;
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (x[mid] > v) hi = mid; else lo = mid;
  }
  *u = (v - x[lo]) / (x[hi] - x[lo]);
  return lo;
}

double nonlinear_density_factor(const struct nonlinear *nl, double k, double z) {
  const int m = nl->n_computed;
  if (nl->method == NL_NONE || m == 0) return 1.;
  double x = log1p(fmax(z, 0.)), uk;
  const int ia = nl->ia_lensing;
  int ik = bracket(nl->ln_k, nl->n_k, log(k), &uk);
  if (x > nl->ln_1pz[m - 1]) { /* between the last computed sample and the edge row */
    if (!nl->n_edge || x > nl->x_edge) return 1.;
    const double *r0 = row(nl, nl->ln_ratio, ia, m - 1), *r1 = nl->ratio_edge;
    double u = (x - nl->ln_1pz[m - 1]) / (nl->x_edge - nl->ln_1pz[m - 1]);
    return exp(0.5 * ((1 - u) * ((1 - uk) * r0[ik] + uk * r0[ik + 1]) + u * ((1 - uk) * r1[ik] + uk * r1[ik + 1])));
  }
  double uz = 0;
  int iz = m > 1 ? bracket(nl->ln_1pz, m, x, &uz) : 0;
  const double *r0 = row(nl, nl->ln_ratio, ia, iz), *r1 = m > 1 ? row(nl, nl->ln_ratio, ia, iz + 1) : r0;
  double r = (1 - uz) * ((1 - uk) * r0[ik] + uk * r0[ik + 1]) + uz * ((1 - uk) * r1[ik] + uk * r1[ik + 1]);
  return exp(0.5 * r);
}
