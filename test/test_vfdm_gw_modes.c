/* The gravitational waves the scalar modes source (output = gw; perturbations_gw.c, doc/vfdm-gravitational-waves.md),
 * integrated after each mode from its recorded source S = -(3/4) sin^2 g sigma_A h' - 6 a^2 sin^2 g rho_A (cos u_T0
 * - sin delta_T1) and the free-streaming neutrinos' response to the wave, checked against:
 *   1. outside the horizon, a light field before it oscillates (1e-26 eV, Omega_vf = 0.01 so that O(Omega_A^2) is
 *      small). The neutrinos' F_0 = sqrt6 H adds -(8/5) f_nu H / tau^2 (f_nu = rho_ur / rho_r) to H'' + (2/tau) H',
 *      so the constant source -6 alpha_R sin^2 g Omega_A k^2 eta_0 gives H = -alpha_R sin^2 g Omega_A (k tau)^2 eta_0
 *      6/(6 + 8 f_nu/5) T(x), x = tau_start / tau, with the start's transient from H = H' = 0
 *      T = 1 + x^(5/2) [-cos(w ln x) + (5/(2w)) sin(w ln x)], w^2 = 8 f_nu/5 - 1/4 (the homogeneous solutions
 *      tau^(-1/2 +- i w)); without the neutrinos (tensor method = photons, the first version) 1 - 3 x^2 + 2 x^3;
 *   2. outside the horizon, a heavy field (1e-18 eV) long past its oscillation, on a run without the neutrinos'
 *      response (tensor method = photons): H = -(3/8) sin^2 g (sigma_A / conf_H) (k tau)^2 eta_0 at a = 1e-5 (what the
 *      oscillation left before its cut-off, tau_past_cutoff, decays against this growing solution: ratio 0.0005 at
 *      a = 1e-7, -0.58 at 2e-6, 1.71 at 4e-6, 1.035 at 1e-5, 1.030 at 2e-5, where the matter share is 6 %). With them the
 *      law is -(3/4)/(2 + 8 f_nu/5), 0.754 of it; the transient decays more slowly (tau^(-3/2) relative, complex
 *      exponents): the ratio of the two runs is 0.884 at a = 1e-5, 0.768 at 1e-4, checked to approach 0.754;
 *   3. decoupling: Omega_GW ∝ (sigma/H)^2 as the abundance falls (1e-18 eV, Omega_vf = 0.01 against 0.0025), and the
 *      heavy field's Omega_GW against the light one's;
 *   4. gamma_k = 0: nothing sourced, exactly;
 *   5. the WKB hand-over: the waves carried to today by the adiabatic invariant from k tau = 100 against the
 *      same waves integrated to today (gw_wkb_k_tau = 1e12);
 *   6. the scalar P(k) is bitwise that of the run without output = gw.
 * eta_0 from the mode's phi outside the horizon (MB95 eq. 98: phi = (1 + 2 R_nu/5) 20 C/(15 + 4 R_nu), eta_0 = 2 C).
 * Tolerance of 1 and 2: 5 %, the analytic solutions are the radiation era's and at a = 6e-6 the matter share is 2 %. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "chain.h"
#include "testlib.h"

static int run(const char *mass, const char *Omega_vf, const char *gammas, const char *extra, struct cosmology *r) {
  char text[4096];
  double Om = atof(Omega_vf);
  snprintf(text, sizeof text,
           "%sOmega_cdm = %.6f\nOmega_vf = %s\nm_vf = %s\ngamma_k = %s\noutput = mPk, gw\nz_pk = 0\nP_k_max_h/Mpc = 0.3\n"
           "k_output_values = 0.0001\n%s",
           CHAIN_COSMOLOGY, 0.26447 - Om + 1e-6, Omega_vf, mass, gammas, extra);
  vf_err err;
  int status = chain_compute_own(text, NULL, r, &err);
  CHECK(status == VF_OK, "run m = %s, Omega_vf = %s, %s: %s", mass, Omega_vf, extra, err.msg);
  return status == VF_OK;
}

/* column `name` of the k_output mode at angle `angle`, at a (interpolated in ln a), and the first row's tau */
static double column_at(const struct cosmology *r, int angle, const char *name, double a, double *tau_start) {
  const struct pt_history *h = chain_history(r, angle);
  int ct = history_column(h, "tau [Mpc]");
  if (ct < 0 || h->n_rows < 2) return NAN;
  if (tau_start) *tau_start = h->row[ct];
  return history_at(h, name, a, 0);
}

/* H / (sin^2 g (k tau)^2 eta_0) at a, its start's x = tau_s/tau, and Omega_A there */
struct sample {
  double norm, x, Omega_A;
};
static int sample_at(const struct cosmology *r, int angle, double a, struct sample *s) {
  const double k = 1e-4;
  double tau_s, tau = column_at(r, angle, "tau [Mpc]", a, &tau_s);
  double Hp = column_at(r, angle, "H_plus_gw", a, NULL), phi = column_at(r, angle, "phi", a, NULL);
  struct bg_point pt;
  vf_err err;
  int is = chain_species_index(r, "vf");
  if (!isfinite(tau) || !isfinite(Hp) || is < 0 || background_at_loga(&r->ba, log(a), &pt, &err) != VF_OK) return 0;
  double Rnu = pt.rho_ur / (pt.rho_ur + pt.rho[r->ba.index_g]);
  double eta0 = phi * (15. + 4. * Rnu) / (10. * (1. + 0.4 * Rnu));
  double kt = k * tau;
  s->norm = Hp / (kt * kt * eta0);
  s->x = tau_s / tau;
  s->Omega_A = a * a * pt.rho[is] / (pt.conf_H * pt.conf_H);
  return 1;
}

/* the median over the modes of d ln Omega_GW (angle pi/2, column ia) between two runs / d ln q */
static double median_slope(const struct cosmology *p, const struct cosmology *q, int ia, double ln_ratio) {
  int n = p->gw.n_k < q->gw.n_k ? p->gw.n_k : q->gw.n_k, m = 0;
  double s[2048];
  for (int i = 0; i < n && m < 2048; i++) {
    double a = p->gw.omega[(size_t)ia * p->gw.n_k + i], b = q->gw.omega[(size_t)ia * q->gw.n_k + i];
    if (a > 0 && b > 0) s[m++] = log(a / b) / ln_ratio;
  }
  for (int i = 0; i < m; i++)
    for (int j = i + 1; j < m; j++)
      if (s[j] < s[i]) {
        double t = s[i];
        s[i] = s[j];
        s[j] = t;
      }
  return m > 0 ? s[m / 2] : NAN;
}

int main(void) {
  const double a = 6e-6;
  struct cosmology light, heavy, heavy_low, heavy_int, heavy_plain, heavy_photons;
  int ok = run("1e-26", "0.01", "1.570796326795, 0", "", &light) & run("1e-18", "0.01", "1.570796326795, 0", "", &heavy) &
           run("1e-18", "0.0025", "1.570796326795", "", &heavy_low) &
           run("1e-18", "0.01", "1.570796326795, 0", "gw_wkb_k_tau = 1e12\n", &heavy_int) &
           run("1e-18", "0.01", "1.570796326795", "tensor method = photons\n", &heavy_photons);
  /* the same run without the waves (output = mPk alone) */
  char text[4096];
  snprintf(text, sizeof text,
           "%sOmega_cdm = %.6f\nOmega_vf = 0.01\nm_vf = 1e-18\ngamma_k = 1.570796326795, 0\noutput = mPk\nz_pk = 0\n"
           "P_k_max_h/Mpc = 0.3\nk_output_values = 0.0001\n",
           CHAIN_COSMOLOGY, 0.26447 - 0.01 + 1e-6);
  vf_err err;
  ok &= chain_compute_own(text, NULL, &heavy_plain, &err) == VF_OK;
  CHECK(ok, "runs: %s", err.msg);
  if (ok) {
    struct bg_point pt;
    background_at_loga(&light.ba, log(a), &pt, &err);
    double Rnu = pt.rho_ur / (pt.rho_ur + pt.rho[light.ba.index_g]);
    double alpha_R = (5. + 4. * Rnu) / (6. * (15. + 4. * Rnu));
    /* 1 */
    struct sample s, sh;
    const double a_heavy = 1e-5;
    CHECK(sample_at(&light, 0, a, &s) && sample_at(&heavy_photons, 0, a_heavy, &sh), "no H_plus_gw column or background");
    const double f_nu = Rnu, w = sqrt(1.6 * f_nu - 0.25), lx = log(s.x);
    const double T = 1. + pow(s.x, 2.5) * (-cos(w * lx) + 2.5 / w * sin(w * lx));
    double want = -alpha_R * s.Omega_A * 6. / (6. + 1.6 * f_nu) * T;
    printf("1e-26 eV, Omega_A = %.4g, x = %.3f: H / (sin^2 g (k tau)^2 eta_0) = %.5g, analytic %.5g (ratio %.4f)\n",
           s.Omega_A, s.x, s.norm, want, s.norm / want);
    CHECK_REL(s.norm, want, 0.05, "light field: H against -alpha_R Omega_A (k tau)^2 eta_0 (with the start's transient)");
    /* 2, with the neutrinos: towards 2/(2 + 8 f_nu/5) of the law without them */
    double asym = 2. / (2. + 1.6 * f_nu), dev[2];
    const double a_late[2] = {1e-5, 1e-4};
    for (int i = 0; i < 2; i++) {
      struct sample x, y;
      CHECK(sample_at(&heavy, 0, a_late[i], &x) && sample_at(&heavy_photons, 0, a_late[i], &y), "no H_plus_gw column");
      dev[i] = x.norm / y.norm - asym;
      printf("1e-18 eV, a = %g: H with the neutrinos' response over H without %.4f (asymptote %.4f)\n", a_late[i],
             x.norm / y.norm, asym);
    }
    CHECK(fabs(dev[1]) < 0.2 * fabs(dev[0]) && fabs(dev[1]) < 0.03, "the neutrinos' damping outside the horizon: %g, %g",
          dev[0], dev[1]);
    /* 2 */
    double sH = chain_vf_shear_over_H(&heavy_photons, a_heavy), want_heavy = -0.375 * sH;
    printf("1e-18 eV (no neutrino response), a = %g, sigma_A/conf_H = %.4g: H / (sin^2 g (k tau)^2 eta_0) = %.5g, analytic -(3/8) sigma_A/conf_H "
           "= %.5g (ratio %.4f)\n", a_heavy, sH, sh.norm, want_heavy, sh.norm / want_heavy);
    CHECK_REL(sh.norm, want_heavy, 0.05, "heavy field: H against -(3/8) (sigma_A/conf_H) (k tau)^2 eta_0");
    /* 3: abundance; the heavy field against the light one at the same abundance */
    double ln_shear = log(chain_vf_shear_over_H(&heavy, a) / chain_vf_shear_over_H(&heavy_low, a));
    double slope = median_slope(&heavy, &heavy_low, 0, ln_shear);
    printf("1e-18 eV: d ln Omega_GW / d ln (sigma_A/conf_H) = %.4f (Omega_vf = 0.01 against 0.0025; median over %d modes)\n",
           slope, heavy.gw.n_k);
    CHECK(fabs(slope - 2.) < 0.05, "Omega_GW ∝ (sigma/H)^2: slope %.4f", slope);
    double worst = 0, light_min = HUGE_VAL;
    for (int i = 0; i < heavy.gw.n_k && i < light.gw.n_k; i++) {
      worst = fmax(worst, heavy.gw.omega[i] / light.gw.omega[i]);
      light_min = fmin(light_min, light.gw.omega[i]);
    }
    printf("1e-18 eV against 1e-26 eV (Omega_vf = 0.01): Omega_GW ratio at most %.3g over the modes; sigma_A/conf_H at "
           "a = %g: %.3g against %.3g\n", worst, a, chain_vf_shear_over_H(&heavy, a), chain_vf_shear_over_H(&light, a));
    CHECK(worst < 1e-6 && light_min > 0, "the heavy field's waves vanish with its shear: ratio %g", worst);
    /* 4 */
    int zero = 1;
    for (int i = 0; i < heavy.gw.n_k; i++) zero &= light.gw.omega[(size_t)1 * light.gw.n_k + i] == 0;
    for (int i = 0; i < light.pt.n_history; i++) {
      const struct pt_history *h = &light.pt.history[i];
      if (h->index_angle != 1) continue;
      for (int j = 0; j < h->n_rows; j++) zero &= h->row[(size_t)j * h->n_col + h->n_col - 2] == 0;
    }
    CHECK(zero, "gamma_k = 0: something sourced");
    /* 5 */
    double dmax = 0, dsum = 0;
    int n = 0;
    for (int i = 0; i < heavy.gw.n_k; i++) {
      double d = fabs(heavy.gw.omega[i] / heavy_int.gw.omega[i] - 1.);
      dmax = fmax(dmax, d);
      dsum += d;
      n++;
    }
    printf("WKB from k tau = 100 against integration to today (1e-18 eV, %d modes to k = %.3g 1/Mpc): Omega_GW differs by "
           "%.2e at most, %.2e on average\n", n, heavy.gw.k[heavy.gw.n_k - 1], dmax, dsum / n);
    CHECK(dmax < 0.01, "the WKB hand-over: %g", dmax);
    /* 6 */
    int same = heavy.sp.n_k == heavy_plain.sp.n_k && heavy.pt.n_k == heavy_plain.pt.n_k;
    size_t n_samples = (size_t)heavy.pt.n_angles * heavy.pt.n_k * heavy.pt.n_z * heavy.pt.sl.n;
    for (size_t i = 0; same && i < n_samples; i++) same &= heavy.pt.samples[i] == heavy_plain.pt.samples[i];
    CHECK(same, "the scalar modes changed with output = gw");
  }
  chain_free(&light);
  chain_free(&heavy);
  chain_free(&heavy_low);
  chain_free(&heavy_int);
  chain_free(&heavy_plain);
  chain_free(&heavy_photons);
  TEST_END();
}
