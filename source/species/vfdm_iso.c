/* VFDM isocurvature initial conditions: the keys and the frozen mode's initial state (include/species/vfdm_iso.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "vfdm_iso.h"

/* the primordial stage's default pivot (primordial.c), which this key shares */
#define VFDM_ISO_K_PIVOT_DEFAULT 0.05

static int ic_has(const char *list, const char *name) {
  char copy[256];
  snprintf(copy, sizeof copy, "%s", list);
  for (char *tok = strtok(copy, ", \t"); tok != NULL; tok = strtok(NULL, ", \t"))
    if (strcasecmp(tok, name) == 0) return 1;
  return 0;
}

int vfdm_iso_read(struct ini *ini, struct vfdm_iso *iso, int is_frw, vf_err *err) {
  char list[256] = "ad", where[256];
  VF_TRY(err, ini_get_string(ini, "ic", list, sizeof list, NULL, err));
  *iso = (struct vfdm_iso){.on = ic_has(list, "vfi"), .with_ad = ic_has(list, "ad"), .f = 1., .dn = 0., .c_ad = NAN,
                           .k_pivot = VFDM_ISO_K_PIVOT_DEFAULT};
  static const char *const keys[3] = {"f_vfi", "dn_vfi", "c_ad_vfi"};
  double *values[3] = {&iso->f, &iso->dn, &iso->c_ad};
  int found[3];
  for (int i = 0; i < 3; i++) {
    VF_TRY(err, ini_get_double(ini, keys[i], values[i], &found[i], err));
    if (found[i] && !iso->on)
      ini_note(ini, "%s: no effect without vfi in the ic list", ini_where(ini, keys[i], where, sizeof where));
  }
  if (!iso->on) return VF_OK;
  VF_CHECK(err, !is_frw, "%s: vfi is the frozen mode of the Bianchi I attractor: not with vf_geometry = frw",
           ini_where(ini, "ic", where, sizeof where));
  VF_TRY(err, ini_get_double(ini, "k_pivot", &iso->k_pivot, NULL, err));
  VF_CHECK(err, isfinite(iso->f) && isfinite(iso->dn) && fabs(iso->dn) < 4, "%s, %s: f_vfi = %g, dn_vfi = %g (|dn_vfi| < 4)",
           ini_where(ini, "f_vfi", where, sizeof where), keys[1], iso->f, iso->dn);
  if (iso->with_ad) {
    VF_CHECK(err, found[2], "%s: ic = ad, vfi needs c_ad_vfi, from -1 (anticorrelated) to 1 (correlated)",
             ini_where(ini, "ic", where, sizeof where));
    VF_CHECK(err, fabs(iso->c_ad) <= 1., "%s: %g: a correlation, |c_ad_vfi| <= 1",
             ini_where(ini, "c_ad_vfi", where, sizeof where), iso->c_ad);
  } else if (found[2]) {
    ini_note(ini, "%s: no effect with ic = vfi alone (no adiabatic mode to correlate with)",
             ini_where(ini, "c_ad_vfi", where, sizeof where));
  }
  return VF_OK;
}

void vfdm_iso_weights(const struct vfdm_iso *iso, double k, int with_ad, double *correlated, double *uncorrelated) {
  double s = iso->f * pow(k / iso->k_pivot, 0.5 * iso->dn);
  *correlated = with_ad ? iso->c_ad * s : s;
  *uncorrelated = with_ad ? sqrt(1. - iso->c_ad * iso->c_ad) * s : 0.;
}

void vfdm_iso_unit_state(double a_over_aosc, double kappa, double y, double theta, double *d_L0, double *d_L1) {
  double r = 4. * kappa / (4. * kappa + y), p = kappa * theta;
  *d_L1 = a_over_aosc * (1. + p / 6.);
  *d_L0 = (theta * (1. + r) - 2. * kappa) / (1. + 2. * r) * *d_L1;
}
