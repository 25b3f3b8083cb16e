/* Parts shared by the ultralight-field species: see include/species/field_common.h. */
#include "field_common.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "constants.h"
#include "root.h"

/* ---- eq. stiff_trig -------------------------------------------------------------------------- */

/* 1 / (1 + e^{2x}), without calling exp where it would overflow (slow in libm) or where the
 * result is 0 or 1 to double precision anyway (|x| > 354: e^{-2|x|} < 1e-307) */
static double logistic_2x(double x) {
  if (x > 354.) return 0.;
  if (x < -354.) return 1.;
  return 1. / (1. + exp(2. * x));
}

double field_cutoff(double theta, double theta0) {
  /* eq. stiff_trig: (1 - tanh x)/2 = 1/(1 + e^{2x}), x = theta^2 - theta_0^2; exactly 0 far
   * beyond the cut-off */
  return logistic_2x(theta * theta - theta0 * theta0);
}

double field_cutoff_prime(double theta, double theta0) {
  double x = theta * theta - theta0 * theta0;
  return -4. * theta * logistic_2x(x) * logistic_2x(-x);
}

void field_trig_cut(double theta, double theta0, double *sin_cut, double *cos_cut) {
  double f = field_cutoff(theta, theta0); /* eq. stiff_trig */
  if (f == 0.) {
    /* far beyond the cut-off: theta is huge and its sine is never needed */
    *sin_cut = *cos_cut = 0.;
    return;
  }
  *sin_cut = f * sin(theta);
  *cos_cut = f * cos(theta);
}

void field_trig_cut_1mc(double theta, double theta0, double *sin_cut, double *cos_cut,
                        double *one_minus_cos_cut) {
  double x = theta * theta - theta0 * theta0;
  double f = logistic_2x(x), one_minus_f = logistic_2x(-x); /* eq. stiff_trig */
  if (f == 0.) {
    *sin_cut = *cos_cut = 0.;
    *one_minus_cos_cut = 1.;
    return;
  }
  /* from the half angle: one sincos instead of it and a sine */
  double half_sin = sin(0.5 * theta), half_cos = cos(0.5 * theta);
  *sin_cut = f * 2. * half_sin * half_cos;
  *cos_cut = f * (half_cos - half_sin) * (half_cos + half_sin);
  *one_minus_cos_cut = one_minus_f + 2. * f * half_sin * half_sin; /* 1 - f cos = (1 - f) + f (1 - cos) */
}

/* ---- input --------------------------------------------------------------------------------- */

int field_read_mass(struct ini *ini, const char *key, const char *list_key, double *m_eV, int *found,
                    int *n_ignored, vf_err *err) {
  *found = 0;
  *n_ignored = 0;
  const char *keys[2] = {key, list_key};
  int which;
  VF_TRY(err, ini_get_one_of(ini, keys, list_key != NULL ? 2 : 1, &which, err));
  if (which < 0) return VF_OK;
  double value = 0;
  char where[256];
  ini_where(ini, keys[which], where, sizeof where);
  if (which == 0) {
    VF_TRY(err, ini_get_double(ini, key, &value, NULL, err));
  } else {
    double list[16];
    int n = 0;
    VF_TRY(err, ini_get_double_list(ini, list_key, list, 16, &n, NULL, err));
    VF_CHECK(err, n >= 1, "%s: needs the mass in eV as its first entry", where);
    value = list[0];
    *n_ignored = n - 1;
  }
  VF_CHECK(err, isfinite(value) && value > 0, "%s: the mass %g eV must be positive", where, value);
  VF_CHECK(err, value >= FIELD_MASS_MIN_EV,
           "%s: the mass %g eV is below %g eV, where the model is not valid", where, value,
           FIELD_MASS_MIN_EV);
  *m_eV = value;
  *found = 1;
  return VF_OK;
}

int field_read_abundance(struct ini *ini, const struct background *ba, const char *const *keys,
                         const int *is_reduced, int n, double *Omega, int *found, int *which,
                         vf_err *err) {
  int w;
  *found = 0;
  if (which != NULL) *which = -1;
  VF_TRY(err, ini_get_one_of(ini, keys, n, &w, err));
  if (w < 0) return VF_OK;
  double value = 0;
  VF_TRY(err, ini_get_double(ini, keys[w], &value, NULL, err));
  char where[256];
  VF_CHECK(err, isfinite(value) && value >= 0, "%s: %s = %g must not be negative",
           ini_where(ini, keys[w], where, sizeof where), keys[w], value);
  *Omega = is_reduced[w] ? value / (ba->h * ba->h) : value;
  *found = 1;
  if (which != NULL) *which = w;
  return VF_OK;
}

int field_is_active(struct ini *ini, const char *field, const char *abundance_names, const char *abundance_key,
                    double Omega, int have_mass, const char *mass_key, const char *list_key) {
  char at[256];
  if (abundance_key != NULL && Omega > 0 && have_mass) return 1;
  if (have_mass) {
    const char *key = ini_lookup(ini, mass_key) ? mass_key : list_key;
    ini_note(ini, "%s: no %s field: its abundance (%s) is %s", ini_where(ini, key, at, sizeof at), field,
             abundance_names, abundance_key != NULL ? "0" : "not given");
  } else if (abundance_key != NULL && Omega > 0) {
    ini_note(ini, "%s: no %s field: an abundance without a mass (%s, eV) is not a field, and is not "
                  "counted (class.SFDM, whose explanatory.ini has such a line, does not read it): give %s to "
                  "include the field", ini_where(ini, abundance_key, at, sizeof at), field, mass_key, mass_key);
  }
  return 0;
}

int field_ignore_shooting_keys(struct ini *ini, const struct background *ba, const char *code,
                               const char *attractor_key, const char *tuning_key,
                               const char *list_key, int n_ignored_list, vf_err *err) {
  char where[256];
  int found = 0, attractor = 1;
  VF_TRY(err, ini_get_bool(ini, attractor_key, &attractor, &found, err));
  VF_CHECK(err, attractor, "%s = no (explicit initial field values) is not supported: vfclass always "
           "starts the field on its attractor and tunes its abundance itself",
           ini_where(ini, attractor_key, where, sizeof where));
  if (found && ba->verbose > 0)
    ini_note(ini, "%s only steers %s's shooting; accepted and ignored", ini_where(ini, attractor_key, where, sizeof where),
             code);
  int index = 0;
  VF_TRY(err, ini_get_int(ini, tuning_key, &index, &found, err));
  if (found && ba->verbose > 0)
    ini_note(ini, "%s only steers %s's shooting; accepted and ignored", ini_where(ini, tuning_key, where, sizeof where),
             code);
  if (n_ignored_list > 0 && ba->verbose > 0)
    ini_note(ini, "%s: the mass is its first entry; the %d after it only steer %s's shooting and are ignored",
             ini_where(ini, list_key, where, sizeof where), n_ignored_list, code);
  return VF_OK;
}

/* ---- initial conditions and shooting ------------------------------------------------------- */

double field_a_ini_needed(double a, double theta) {
  /* theta ∝ y ∝ a^2 in the radiation era; a tenth of the limit leaves the perturbations room too */
  return 0.1 * a * sqrt(FIELD_THETA_INI_MAX / theta);
}

double field_Omega_r0(const struct background *ba) {
  double Omega_r0 = 0;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->kind == SPECIES_RADIATION) Omega_r0 += ba->Omega0[s];
  return Omega_r0;
}

double field_rho_analytic(const struct background *ba, double loga) {
  double sum = 0;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_type *type = ba->type[s];
    if (type->bg_rho_p == NULL || (type->n_bg_vars != NULL && type->n_bg_vars(ba->data[s]) > 0))
      continue;
    double rho, p, rho_shear, p_shear;
    type->bg_rho_p(ba->data[s], ba, loga, NULL, &rho, &p, &rho_shear, &p_shear);
    sum += rho + rho_shear;
  }
  return sum;
}

double field_a_osc_estimate(const struct background *ba, double m) {
  /* H = H0 Omega_r0^(1/2) / a^2 in the radiation era, equal to m at a_osc (Sec. II.A.1) */
  return sqrt(sqrt(field_Omega_r0(ba)) * ba->H0 / m);
}

double field_shoot_residual(double Omega_target, double Omega_today) {
  return Omega_today / Omega_target - 1.;
}

int field_shoot_bracket(double half_width, double *param_lo, double *param_hi) {
  *param_lo = FIELD_SHOOT_GUESS - half_width;
  *param_hi = FIELD_SHOOT_GUESS + half_width;
  return VF_OK;
}

/* ---- after the background ------------------------------------------------------------------ */

struct H_minus_m {
  const struct background *ba;
  double m;
};

static int ln_H_over_m(double loga, void *params, double *f, vf_err *err) {
  const struct H_minus_m *p = params;
  struct bg_point pt;
  VF_TRY(err, background_at_loga(p->ba, loga, &pt, err));
  *f = log(pt.H / p->m);
  return VF_OK;
}

int field_find_a_osc(const struct background *ba, double m, double *a_osc, vf_err *err) {
  struct H_minus_m params = {ba, m};
  double f_lo, f_hi;
  VF_TRY(err, ln_H_over_m(ba->loga_min, &params, &f_lo, err));
  VF_TRY(err, ln_H_over_m(ba->loga_max, &params, &f_hi, err));
  if (!(f_lo > 0 && f_hi < 0)) {
    *a_osc = NAN;
    return VF_OK;
  }
  double loga;
  VF_TRY(err, root_brent_f(ln_H_over_m, &params, ba->loga_min, f_lo, ba->loga_max, f_hi, 1e-12, 0,
                           0, &loga, NULL, err));
  *a_osc = exp(loga);
  return VF_OK;
}

double field_jeans_modes_per_decade(double k, double k_J_osc, double cutoff_modes_per_decade) {
  if (!(k_J_osc > 0)) return 0;
  double u = log(k / (FIELD_JEANS_CENTER * k_J_osc)) /
             log(k < FIELD_JEANS_CENTER * k_J_osc ? FIELD_JEANS_WIDTH : FIELD_JEANS_WIDTH_ABOVE);
  double v = log(k / (FIELD_CUTOFF_CENTER * k_J_osc)) / log(FIELD_CUTOFF_WIDTH);
  return fmax(FIELD_JEANS_MODES_PER_DECADE * exp(-u * u * u * u), cutoff_modes_per_decade * exp(-v * v * v * v));
}
