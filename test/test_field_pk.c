/* P(k, gamma_k) of the ultralight fields against class.VFDM and class.SFDM (thinned copies of
 * ../shared/reference in test/data, run with the precision they were made with, field_hp.pre),
 * measured like ../shared/tools/compare_pk.py: |dP/P| <= 1 % for k below the first point where
 * P_ref/P_LCDM < 0.5, <= 5 % below the first point where it is < 0.1; and the paper's limits:
 * a heavy field (1e-18 eV) is CDM to 0.5 %, the adiabatic start (delta_A/delta_gamma -> 1, theta_A
 * cancelled by the metric shear in the 0i equation), convergence in the start time and theta_0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "input.h"
#include "perturbations.h"
#include "primordial.h"
#include "spectra.h"
#include "chain.h"
#include "pk_table.h"
#include "testlib.h"
#include "thermodynamics.h"

static const char *const output = "output = mPk\nz_pk = 0, 20\nP_k_max_h/Mpc = 10\n";

/* The chain from the reference cosmology plus the field settings, checked: 1 when it ran. */
static int run_chain(const char *extra, const char *pre, struct cosmology *r) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s%s", CHAIN_COSMOLOGY, output, extra);
  vf_err err;
  int status = chain_compute_own(text, pre, r, &err);
  CHECK(status == VF_OK, "run %s: %s", extra, err.msg);
  return status == VF_OK;
}

/* ---- reference files ---- */

/* ours(k) at the reference's k (the sparser grid), 1e-4 <= k <= 10 h/Mpc: the largest |dP/P| below
 * the first k where P_ref/P_LCDM < 0.5 and < 0.1 */
static void compare(const struct cosmology *r, int ia, double z, const struct pk_table *ref, const struct pk_table *lcdm,
                    double *worst_05, double *worst_01) {
  vf_err err;
  double h = r->ba.h;
  int past_05 = 0, past_01 = 0;
  *worst_05 = *worst_01 = 0;
  for (int i = 0; i < ref->n; i++) {
    double k = ref->k[i], p;
    if (k < 1e-4 || k > 10) continue;
    double ratio = ref->v[i] / pk_table_at(lcdm, k);
    past_05 |= ratio < 0.5;
    past_01 |= ratio < 0.1;
    if (past_01) break;
    if (spectra_pk_at(&r->sp, k * h, z, ia, &p, &err) != VF_OK) {
      CHECK(0, "pk_at: %s", err.msg);
      return;
    }
    double e = fabs(p * h * h * h / ref->v[i] - 1);
    *worst_01 = fmax(*worst_01, e);
    if (!past_05) *worst_05 = fmax(*worst_05, e);
  }
}

static void against_references(void) {
  static const char *const gamma_list = "gamma_k = 0, 0.785398163397, 1.570796326795\n";
  struct pk_table lcdm[2];
  for (int iz = 0; iz < 2; iz++) {
    char path[128];
    snprintf(path, sizeof path, "test/data/lcdm_z%d_pk.dat", iz + 1);
    if (!pk_table_load(path, 1, &lcdm[iz])) {
      CHECK(0, "cannot read %s", path);
      return;
    }
  }
  /* class.VFDM starts its y = 2m/H from the radiation density alone, so its whole run has the
   * effective mass m (1 + eps), eps = y H / (2 m) - 1 read off its own background files
   * (test_vfdm_background measures it: 4.46e-4, 2.75e-3, 8.39e-3). The P(k) checks compare the
   * physics the references computed, at that mass; the input-mass numbers are printed beside them. */
  static const int mass[3] = {22, 24, 25};
  static const double class_vfdm_eps[3] = {4.46e-4, 2.75e-3, 8.39e-3};
  for (int field = 0; field < 2; field++)
    for (int im = 0; im < 3; im++)
      for (int effective = field == 0 ? 0 : 1; effective < 2; effective++) {
        char extra[512];
        if (field == 0)
          snprintf(extra, sizeof extra, "Omega_cdm = 0.000001\nOmega_vf = 0.264470\nm_vf = %.6e\n%s",
                   pow(10., -mass[im]) * (effective ? 1. + class_vfdm_eps[im] : 1.), gamma_list);
        else
          snprintf(extra, sizeof extra, "Omega_cdm = 0.000001\nOmega_sf = 0.264470\nm_sf = 1e-%d\n", mass[im]);
        struct cosmology r;
        if (run_chain(extra, "test/data/field_hp.pre", &r)) {
          for (int ia = 0; ia < (field == 0 ? 3 : 1); ia++)
            for (int iz = 0; iz < 2; iz++) {
              char path[128];
              if (field == 0)
                snprintf(path, sizeof path, "test/data/vfdm_m%d_g%d_z%d_pk.dat", mass[im], ia, iz + 1);
              else
                snprintf(path, sizeof path, "test/data/sfdm_m%d_z%d_pk.dat", mass[im], iz + 1);
              struct pk_table ref;
              if (!pk_table_load(path, 1, &ref)) {
                CHECK(0, "cannot read %s", path);
                continue;
              }
              double w05, w01;
              compare(&r, ia, iz == 0 ? 0. : 20., &ref, &lcdm[iz], &w05, &w01);
              const char *at = field == 1 ? "" : effective ? " (class.VFDM's effective mass)" : " (input mass, not checked)";
              printf("%s%s: max |dP/P| %.3f %% (P/P_LCDM >= 0.5), %.3f %% (>= 0.1)\n", path, at, 100 * w05, 100 * w01);
              if (effective) CHECK(w05 <= 0.01 && w01 <= 0.05, "%s: %.3f %% / %.3f %%", path, 100 * w05, 100 * w01);
            }
        }
        chain_free(&r);
      }
}

/* largest |P_a / P_b - 1| over the modes with k <= 10 h/Mpc (and P_b / P_ref >= level when ref) */
static double worst_ratio(const struct cosmology *a, int ia, const struct cosmology *b, int ib, double z,
                          const struct cosmology *ref, double level) {
  vf_err err;
  double worst = 0;
  for (int ik = 0; ik < b->pt.n_k; ik++) {
    double k = b->pt.k[ik], pa, pb, pr = 0;
    if (k / b->ba.h > 10 || k / b->ba.h < 1e-4) continue;
    if (spectra_pk_at(&a->sp, k, z, ia, &pa, &err) != VF_OK || spectra_pk_at(&b->sp, k, z, ib, &pb, &err) != VF_OK ||
        (ref != NULL && spectra_pk_at(&ref->sp, k, z, 0, &pr, &err) != VF_OK)) {
      CHECK(0, "pk_at: %s", err.msg);
      return INFINITY;
    }
    if (ref != NULL && pb / pr < level) break;
    worst = fmax(worst, fabs(pa / pb - 1));
  }
  return worst;
}

/* m = 1e-18 eV: CDM to 0.5 % for every angle; and SFDM */
static void heavy_fields(void) {
  struct cosmology lcdm, vf, sf;
  int ok = run_chain("omega_cdm = 0.12\n", NULL, &lcdm);
  if (ok && run_chain("Omega_cdm = 0.000001\nOmega_vf = 0.264470\nm_vf = 1e-18\ngamma_k = 0, 0.785398163397, 1.570796326795\n",
                      NULL, &vf))
    for (int ia = 0; ia < 3; ia++) {
      double w = fmax(worst_ratio(&vf, ia, &lcdm, 0, 0, NULL, 0), worst_ratio(&vf, ia, &lcdm, 0, 20, NULL, 0));
      printf("VFDM 1e-18 eV, angle %d: |P/P_LCDM - 1| <= %.3f %%\n", ia, 100 * w);
      CHECK(w <= 5e-3, "VFDM 1e-18 eV angle %d: %.3f %%", ia, 100 * w);
    }
  chain_free(&vf);
  if (ok && run_chain("Omega_cdm = 0.000001\nOmega_sf = 0.264470\nm_sf = 1e-18\n", NULL, &sf)) {
    double w = fmax(worst_ratio(&sf, 0, &lcdm, 0, 0, NULL, 0), worst_ratio(&sf, 0, &lcdm, 0, 20, NULL, 0));
    printf("SFDM 1e-18 eV: |P/P_LCDM - 1| <= %.3f %%\n", 100 * w);
    CHECK(w <= 5e-3, "SFDM 1e-18 eV: %.3f %%", 100 * w);
  }
  chain_free(&sf);
  chain_free(&lcdm);
}

/* Ten times earlier start (every criterion of the modes) changes P by < 0.1 %; so does integrating
 * the vector field from k/(aH) = 0.03 or 0.1 instead of the default 0.05 (vf_start_k_over_aH: before
 * it the field follows its attractor); theta_0 = 200 instead of 100 by < 0.5 % where P/P_LCDM >= 0.5. */
static void convergence(void) {
  static const char *const vf = "Omega_cdm = 0.000001\nOmega_vf = 0.264470\nm_vf = 1e-24\ngamma_k = 0, 1.570796326795\n";
  static const char *const sf = "Omega_cdm = 0.000001\nOmega_sf = 0.264470\nm_sf = 1e-24\n";
  static const char *const earlier = "start_small_k_at_tau_c_over_tau_h = 0.00003\nstart_large_k_at_tau_h_over_tau_k = 0.007\n";
  struct cosmology lcdm, base, other;
  char text[1024];
  int ok = run_chain("omega_cdm = 0.12\n", NULL, &lcdm);
  for (int field = 0; ok && field < 2; field++) {
    if (!run_chain(field == 0 ? vf : sf, NULL, &base)) break;
    snprintf(text, sizeof text, "%s%s", field == 0 ? vf : sf, earlier);
    if (run_chain(text, NULL, &other))
      for (int ia = 0; ia < (field == 0 ? 2 : 1); ia++) {
        double w = fmax(worst_ratio(&other, ia, &base, ia, 0, &lcdm, 0.1), worst_ratio(&other, ia, &base, ia, 20, &lcdm, 0.1));
        printf("%s, angle %d: ten times earlier start changes P by %.4f %% (P/P_LCDM >= 0.1)\n", field == 0 ? "VFDM" : "SFDM", ia, 100 * w);
        CHECK(w < 1e-3, "ten times earlier: %.4f %%", 100 * w);
      }
    chain_free(&other);
    if (field == 0) {
      static const double switch_k_over_aH[2] = {0.03, 0.1};
      for (int i = 0; i < 2; i++) {
        snprintf(text, sizeof text, "%svf_start_k_over_aH = %g\n", vf, switch_k_over_aH[i]);
        if (run_chain(text, NULL, &other))
          for (int ia = 0; ia < 2; ia++) {
            double w = fmax(worst_ratio(&other, ia, &base, ia, 0, &lcdm, 0.1), worst_ratio(&other, ia, &base, ia, 20, &lcdm, 0.1));
            printf("VFDM, angle %d: the field integrated from k/(aH) = %g changes P by %.4f %% (P/P_LCDM >= 0.1)\n", ia,
                   switch_k_over_aH[i], 100 * w);
            CHECK(w < 1e-3, "vf_start_k_over_aH = %g: %.4f %%", switch_k_over_aH[i], 100 * w);
          }
        chain_free(&other);
      }
      snprintf(text, sizeof text, "%svf_theta_cutoff = 200\n", vf);
      if (run_chain(text, NULL, &other))
        for (int ia = 0; ia < 2; ia++) {
          double w = worst_ratio(&other, ia, &base, ia, 0, &lcdm, 0.5);
          printf("VFDM, angle %d: theta_0 = 200 changes P by %.4f %% (P/P_LCDM >= 0.5)\n", ia, 100 * w);
          CHECK(w < 5e-3, "theta_0 = 200: %.4f %%", 100 * w);
        }
      chain_free(&other);
    }
    chain_free(&base);
  }
  chain_free(&lcdm);
}

/* The adiabatic start: in the perturbation file (Newtonian gauge, as CLASS) delta_A / delta_gamma -> 1
 * at the first row of a super-horizon mode; and the initial theta_A term of the 0i equation,
 * (3/2) a^2 (rho+p) theta_A / k^2, is cancelled by the shear term (3/2) sigma_par eta. */
static void adiabatic_start(void) {
  struct cosmology r;
  if (!run_chain("Omega_cdm = 0.000001\nOmega_vf = 0.264470\nm_vf = 1e-24\ngamma_k = 0, 0.785398163397, 1.570796326795\n"
                 "k_output_values = 0.001\noutput = \n", NULL, &r)) {
    chain_free(&r);
    return;
  }
  int vf = -1;
  for (int s = 0; s < r.ba.n_species; s++)
    if (strcmp(r.ba.type[s]->name, "vf") == 0) vf = s;
  for (int i = 0; i < r.pt.n_history; i++) {
    const struct pt_history *h = &r.pt.history[i];
    int c_vf = -1, c_g = -1;
    for (int c = 0; c < h->n_col; c++) {
      if (strcmp(h->col_name[c], "delta_vf") == 0) c_vf = c;
      if (strcmp(h->col_name[c], "delta_g") == 0) c_g = c;
    }
    CHECK(c_vf >= 0 && c_g >= 0 && h->n_rows > 0, "history columns delta_vf, delta_g");
    if (c_vf < 0 || c_g < 0 || h->n_rows == 0) continue;
    double ratio = h->row[c_vf] / h->row[c_g];
    printf("angle %d: delta_vf / delta_g = %.6f at the start\n", h->index_angle, ratio);
    CHECK(fabs(ratio - 1) < 1e-3, "delta_A/delta_gamma at the start: %g", ratio);
  }
  /* the two terms of eta' at a super-horizon start, from the species' own functions */
  const struct species_pt *spt = r.ba.type[vf]->pt;
  for (int ia = 0; ia < 3; ia++) {
    struct pt_mode m;
    memset(&m, 0, sizeof m);
    m.ba = &r.ba;
    m.th = &r.th;
    m.pr = &r.pt.pr;
    m.k = 1e-3;
    m.k2 = m.k * m.k;
    m.cos_gamma = cos(r.pt.gamma_k[ia]);
    vf_err err;
    int hint = 0;
    /* far outside the horizon and before the field oscillates: y = 2 m a / H_conf = 1e-3 (y ∝ tau^2 in the
     * radiation era; three corrections), where k tau ~ 4e-5 */
    double tau = 1.;
    for (int it = 0; it < 3; it++) {
      CHECK(pt_time_table_at(&r.pt.table, &r.ba, tau, &m.bg, &m.tp, &hint, &err) == VF_OK, "time: %s", err.msg);
      tau *= sqrt(1e-3 / (2. * 1e-24 * VF_EV_OVER_INV_MPC * m.bg.a / m.bg.conf_H));
    }
    CHECK(pt_time_table_at(&r.pt.table, &r.ba, tau, &m.bg, &m.tp, &hint, &err) == VF_OK, "time: %s", err.msg);
    m.tau = tau;
    if (spt->at_time != NULL) spt->at_time(&m, vf, m.species_bg[vf]); /* as the driver does at each time */
    struct pt_adiabatic ic = {.frac_nu = r.ba.type[r.ba.index_ur] ? m.bg.rho_ur / (m.bg.rho_ur + m.bg.rho_g) : 0};
    ic.eta = 1. - (tau * m.k) * (tau * m.k) * (5. + 4. * ic.frac_nu) / (12. * (15. + 4. * ic.frac_nu));
    ic.delta_g = -(tau * m.k) * (tau * m.k) / 3.;
    m.mt.eta = ic.eta;
    double v[8];
    CHECK(spt->initial(&m, vf, &ic, v, &err) == VF_OK, "initial: %s", err.msg);
    struct pt_fluid f;
    spt->fluid(&m, vf, v, &f);
    /* (3/2) a^2 (rho_A + P_A) theta_A / k^2 and (3/2) sigma_par eta, sigma_A from the background's column */
    enum { VC_SIGMA_A = 5 };
    double sigma_A = r.ba.type[vf]->bg_column_value_at(r.ba.data[vf], &r.ba, &m.bg, m.bg.var + r.ba.var_offset[vf],
                                                       VC_SIGMA_A);
    double theta_term = 1.5 * m.bg.a * m.bg.a * f.rho_plus_p_theta / m.k2;
    double shear_term = 2.25 * (m.cos_gamma * m.cos_gamma - 1. / 3.) * sigma_A * m.mt.eta;
    double both = spt->eta_prime(&m, vf, v); /* the species' own sum of the two, without the cancellation */
    printf("angle %d: theta_A term %.6e, shear term %.6e, their sum %.3e, the species' sum %.3e of eta' (1/Mpc)\n", ia,
           theta_term, shear_term, theta_term + shear_term, both);
    if (ia != 1) { /* at cos^2 = 1/2 both are small: sigma_par = sigma_A/4, theta_A (9 cos^2 - 3) */
      CHECK(fabs(theta_term + shear_term) < 1e-3 * fabs(shear_term), "theta_A not cancelled: %g vs %g", theta_term,
            shear_term);
      CHECK(fabs(both - (theta_term + shear_term)) < 1e-8 * fabs(shear_term), "the species' eta' %g is not the sum %g",
            both, theta_term + shear_term);
    }
  }
  chain_free(&r);
}

int main(void) {
  adiabatic_start();
  heavy_fields();
  convergence();
  against_references();
  TEST_END();
}
