/* The CMB quadrupole of the background shear (include/anisotropic/shear_quadrupole.h). */
#include "shear_quadrupole.h"

#include <math.h>
#include <string.h>

#include "constants.h"
#include "quad.h"
#include "species.h"

int shear_quadrupole_init(struct shear_quadrupole *sq, const struct background *ba, const struct thermodynamics *th,
                          vf_err *err) {
  memset(sq, 0, sizeof *sq);
  for (int s = 0; s < ba->n_species; s++) sq->has |= ba->type[s]->metric_shear != NULL;
  if (!sq->has) return VF_OK;
  double x4[4], w4[4];
  VF_TRY(err, quad_gauss_legendre(4, -1., 1., x4, w4, err));
  const double loga_star = -log1p(th->z_star);
  double sum = 0;
  for (int i = 0; i + 1 < ba->n; i++) {
    double lo = fmax(ba->loga[i], loga_star), hi = fmin(ba->loga[i + 1], 0.);
    if (hi <= lo) continue;
    for (int j = 0; j < 4; j++) {
      struct bg_point bg;
      VF_TRY(err, background_at_loga(ba, 0.5 * (lo + hi) + 0.5 * (hi - lo) * x4[j], &bg, err));
      sum += 0.5 * (hi - lo) * w4[j] * background_metric_shear(ba, &bg) / bg.conf_H;
    }
  }
  /* with scattering (header): from the top of the thermodynamics table */
  const double loga_top = -log1p(th->z_max), s6 = sqrt(6.);
  double sum_T = 0, sum_E = 0;
  int hint = 0;
  for (int i = 0; i + 1 < ba->n; i++) {
    double lo = fmax(ba->loga[i], loga_top), hi = fmin(ba->loga[i + 1], 0.);
    if (hi <= lo) continue;
    for (int j = 0; j < 4; j++) {
      struct bg_point bg;
      struct thermo_point tp;
      double loga = 0.5 * (lo + hi) + 0.5 * (hi - lo) * x4[j];
      VF_TRY(err, background_at_loga(ba, loga, &bg, err));
      VF_TRY(err, thermodynamics_at_z_hint(th, fmin(expm1(-loga), th->z_max), &hint, &tp, err));
      /* the spline of e^-kappa dips below 0 where it is ~0 */
      double e1 = fmax(tp.exp_m_kappa, 0.), e03 = pow(e1, 0.3), f = 0.5 * (hi - lo) * w4[j] * background_metric_shear(ba, &bg) / bg.conf_H;
      sum_T += f * (6. * e1 + e03) / 7.;
      sum_E += f * s6 / 7. * (e1 - e03);
    }
  }
  sq->a20_T = -sqrt(4. * VF_PI / 5.) * sum_T;
  sq->a20_E = sqrt(4. * VF_PI / 5.) * sum_E;
  struct bg_point today;
  VF_TRY(err, background_at_loga(ba, 0., &today, err));
  sq->sigma_over_H_0 = background_metric_shear(ba, &today) / today.conf_H;
  sq->int_sigma_dtau = sum;
  sq->a20 = -sqrt(4. * VF_PI / 5.) * sum;
  return VF_OK;
}
