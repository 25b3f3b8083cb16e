/* vf_shear_order = exact against first (source/species/vfdm_shear_exact.c, doc/vfdm-shear.md):
 * - at 1e-18 eV, where the shear is ~1e-5 of H before the field oscillates, the two agree: P(k, gamma_k)
 *   and the shear (sigma_A/H today, Omega_sigma at T = 1 MeV) within 1e-6;
 * - the exact background obeys the continuity equation of Bianchi I, d ln rho_A/dN = -3 (1 + w_A)
 *   + 6 w_A sigma_A/H_conf (checked on the table by differences), first order the paper's -3 (1 + w_A);
 * - before the field oscillates the exact field drains into the shear, d ln Omega_A/dN = 2 sigma_A/H_conf
 *   = -8 Omega_A: at 1e-23 eV Omega_sigma at T = 1 MeV is 27 % above first order (printed, and checked
 *   against the drain law integrated from BBN to the oscillation);
 * - at 1e-25 eV (the paper's footnote) the exact equations have no isotropic start that makes all the
 *   dark matter: an error naming the reason, not a number. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chain.h"
#include "testlib.h"
#include "vfdm_bbn.h"

#define VF_RUN(mass, order, extra) \
  CHAIN_COSMOLOGY "Omega_vf = 0.26447\nOmega_cdm = 0\nm_vf = " mass "\nvf_shear_order = " order "\n" extra

static int vf_index(const struct background *ba) {
  for (int s = 0; s < ba->n_species; s++)
    if (strcmp(ba->type[s]->name, "vf") == 0) return s;
  return -1;
}

static double omega_sigma_1MeV(const struct cosmology *c) {
  double Os = NAN, OA, dN;
  vf_err err;
  vfdm_bbn_at(&c->ba, vf_index(&c->ba), vfdm_bbn_a_of_T(&c->ba, 1.), &Os, &OA, &dN, &err);
  return Os;
}

static void light_field_agrees(void) {
#define PK_RUN "gamma_k = 0, 1.570796326795\noutput = mPk\nz_pk = 0\nP_k_max_h/Mpc = 1\n"
  struct cosmology first, exact;
  vf_err err;
  CHECK(chain_compute_own(VF_RUN("1e-18", "first", PK_RUN), NULL, &first, &err) == VF_OK, "1e-18 eV first: %s", err.msg);
  CHECK(chain_compute_own(VF_RUN("1e-18", "exact", PK_RUN), NULL, &exact, &err) == VF_OK, "1e-18 eV exact: %s", err.msg);
  double worst = 0;
  for (int ia = 0; ia < 2; ia++)
    for (double k = 1e-4; k < 0.5; k *= 1.5) {
      double p0, p1;
      if (spectra_pk_at(&first.sp, k, 0., ia, &p0, &err) != VF_OK || spectra_pk_at(&exact.sp, k, 0., ia, &p1, &err) != VF_OK) {
        CHECK(0, "P(k = %g): %s", k, err.msg);
        continue;
      }
      if (getenv("SHEAR_VERBOSE")) printf("  ia %d k %.3e dP/P %.3e\n", ia, k, p1 / p0 - 1.);
      worst = fmax(worst, fabs(p1 / p0 - 1.));
    }
  printf("1e-18 eV: max |P_exact/P_first - 1| = %.2e; sigma_A/H_0 %.6e / %.6e; Omega_sigma(1 MeV) %.6e / %.6e\n", worst,
         exact.sq.sigma_over_H_0, first.sq.sigma_over_H_0, omega_sigma_1MeV(&exact), omega_sigma_1MeV(&first));
  /* The 1e-6: measured 8.0e-8. It was 1.42e-5, a scatter in k at isolated modes (8e-5 at k = 0.088/Mpc):
   * not a switch of the mode's integration (the switch times moved by 1e-9 with the backgrounds) but the stiff
   * stepper's Newton iteration, stopped at half the error test (MATLAB's ode15s): a changed iteration count moved
   * the step sequence, so the result by the global error. tol_perturbations_newton = 1e-2 now (test_smoothness). */
  CHECK(worst < 1e-6, "1e-18 eV: P(k) exact against first %.2e", worst);
  CHECK_REL(exact.sq.sigma_over_H_0, first.sq.sigma_over_H_0, 1e-6, "1e-18 eV: sigma_A/H today");
  /* At 1 MeV the field has not yet oscillated (a_osc ~ 1e-9): the drain (8 Omega_A ~ 4e-5 per e-fold over
   * ~2 e-folds, twice in Omega_sigma ∝ Omega_A^2) is 2.4e-4 here, physics and not noise. */
  double dOs = omega_sigma_1MeV(&exact) / omega_sigma_1MeV(&first) - 1.;
  CHECK(dOs > 1e-4 && dOs < 4e-4, "1e-18 eV: Omega_sigma at 1 MeV, exact / first - 1 = %.3g", dOs);
  chain_free(&first);
  chain_free(&exact);
}

/* d ln rho_A / dN on the table (centred differences) against the continuity equation */
static double continuity_residual(const struct cosmology *c, int exact_form) {
  const struct background *ba = &c->ba;
  int s = vf_index(ba);
  double worst = 0;
  vf_err err;
  for (double loga = log(1e-12); loga < log(1e-8); loga += 0.5) {
    struct bg_point lo, mid, hi;
    const double h = 1e-3;
    if (background_at_loga(ba, loga - h, &lo, &err) || background_at_loga(ba, loga, &mid, &err) ||
        background_at_loga(ba, loga + h, &hi, &err))
      return HUGE_VAL;
    double dlnrho = (log(hi.rho[s]) - log(lo.rho[s])) / (2. * h), w = mid.p[s] / mid.rho[s];
    double sigma = ba->type[s]->metric_shear(ba->data[s], ba, &mid, mid.var + ba->var_offset[s]);
    double expected = -3. * (1. + w) + (exact_form ? 6. * w * sigma / mid.conf_H : 0.);
    worst = fmax(worst, fabs(dlnrho - expected));
  }
  return worst;
}

static void drain(void) {
  struct cosmology first, exact;
  vf_err err;
  CHECK(chain_compute_own(VF_RUN("1e-23", "first", ""), NULL, &first, &err) == VF_OK, "1e-23 eV first: %s", err.msg);
  CHECK(chain_compute_own(VF_RUN("1e-23", "exact", ""), NULL, &exact, &err) == VF_OK, "1e-23 eV exact: %s", err.msg);
  double r_exact = continuity_residual(&exact, 1), r_first = continuity_residual(&first, 0);
  printf("1e-23 eV: continuity of Bianchi I: exact %.2e, first order's own %.2e; exact's against first order's %.2e\n",
         r_exact, r_first, continuity_residual(&exact, 0));
  CHECK(r_exact < 1e-5, "exact: continuity %.2e", r_exact);
  CHECK(r_first < 1e-5, "first: continuity %.2e", r_first);
  CHECK(continuity_residual(&exact, 0) > 1e-3, "exact: the drain term is there");
  /* the drain law from T = 1 MeV to the oscillation: Omega_A(1 MeV) = Omega_A(a_1) / (1 - 8 Omega_A(a_1) ln(a_1/a))
   * with a_1 a tenth of a_osc, where the field is still radiation (measured 1.2e-3; the law neglects the shear in H and x = -4 Omega_A beyond first order) */
  const struct background *ba = &exact.ba;
  int s = vf_index(ba);
  double a_bbn = vfdm_bbn_a_of_T(ba, 1.), a_1 = 0.1 * ba->type[s]->a_osc(ba->data[s]);
  struct bg_point p_bbn, p_1;
  CHECK(background_at_loga(ba, log(a_bbn), &p_bbn, &err) == VF_OK && background_at_loga(ba, log(a_1), &p_1, &err) == VF_OK,
        "background: %s", err.msg);
  double O1 = p_1.rho[s] / (p_1.H * p_1.H), predicted = O1 / (1. - 8. * O1 * log(a_1 / a_bbn));
  double ratio = omega_sigma_1MeV(&exact) / omega_sigma_1MeV(&first);
  printf("1e-23 eV: Omega_A(1 MeV) %.5e, the drain law %.5e; Omega_sigma(1 MeV) exact / first = %.4f\n",
         p_bbn.rho[s] / (p_bbn.H * p_bbn.H), predicted, ratio);
  CHECK_REL(p_bbn.rho[s] / (p_bbn.H * p_bbn.H), predicted, 0.01, "the drain law");
  CHECK(ratio > 1.2 && ratio < 1.35, "Omega_sigma(1 MeV): exact / first = %g", ratio);
  chain_free(&first);
  chain_free(&exact);
}

static void no_start_at_footnote_mass(void) {
  struct cosmology c;
  vf_err err;
  CHECK(chain_compute_own(VF_RUN("1e-25", "exact", ""), NULL, &c, &err) != VF_OK && strstr(err.msg, "vf_shear_order = exact"),
        "1e-25 eV exact: an error naming the key (%s)", err.msg);
  chain_free(&c);
  CHECK(chain_compute_own(VF_RUN("1e-22", "second", ""), NULL, &c, &err) != VF_OK && strstr(err.msg, "vf_shear_order"),
        "a bad order names the key (%s)", err.msg);
  chain_free(&c);
}

int main(void) {
  light_field_agrees();
  drain();
  no_start_at_footnote_mass();
  TEST_END();
}
