/* Issue 24: the vector field's initial state "no frozen longitudinal mode at a_*" (vf_frozen_mode_epoch;
 * include/species/vfdm_frozen.h, doc/vfdm-physics.md, "The frozen longitudinal mode").
 *   1. beta, the share of the expansion that is not radiation as the field feels it, against the
 *      background's own theta: theta / y - 1 = beta - y^2/30 (the radiation-era attractor has theta = y - y^3/30).
 *   2. The analytic outside-horizon solution, integrating from two starts that straddle a_* (k = 0.06736/Mpc,
 *      k/aH = 5e-4 and 5e-5, a_s = 1.6e-8 and 1.6e-9): both give the same delta_L1 at a = 3e-7 and 1e-6, and
 *      each differs from the same start without the correction (vf_frozen_mode_epoch = start: the radiation-era
 *      series at a_s, class.VFDM's state) by delta_L1,att (a/a_s) (J + beta)(a_s), the growing solution that the
 *      correction -X (beta + J) at a_s becomes (J(a; a_*) - J(a; a_s) = (a/a_s) J(a_s) for the log, and
 *      (a/a_s) beta(a_s) for the part of the attractor the radiation-era series leaves out); and without it the
 *      two starts differ by the resonance itself, J's difference (the paper's equations against the table).
 *   3. P(k, z = 0) at 1e-26 and 1e-25 eV, gamma_k = 0 and pi/2, with the modes started by k/aH = 0.005 and
 *      0.001 against 0.05 (test/data/field_hp.pre, whose own start, 0.01, is that of 0.05 and above: the field
 *      starts with its mode; test_vfdm_start.c does the same at default precision, where 0.5 is 0.07).
 *   4. gamma_k = pi/2 (no frozen mode) against class.VFDM corrected in y and kappa (test/data/vfdm_fixed_m26_g2,
 *      test_vfdm_light.c): 0.5 % / 1.5 % where P/P_LCDM >= 0.5 / 0.1. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "chain.h"
#include "constants.h"
#include "spectra.h"
#include "testlib.h"
#include "vfdm_frozen.h"

#define MAX_ROWS 4096

static const char *const field = "Omega_cdm = 0.000001\nOmega_vf = 0.264470\ngamma_k = 0, 1.570796326795\n"
                                 "output = mPk\nz_pk = 0\nP_k_max_h/Mpc = 1\n";

static int run(const char *mass, const char *extra, struct cosmology *r) {
  char text[4096];
  snprintf(text, sizeof text, "%s%sm_vf = %s\n%s", CHAIN_COSMOLOGY, field, mass, extra);
  vf_err err;
  int status = chain_compute_own(text, "test/data/field_hp.pre", r, &err);
  CHECK(status == VF_OK, "run m = %s, %s: %s", mass, extra, err.msg);
  return status == VF_OK;
}

/* k (h/Mpc) and P of a CLASS P(k) file */
static int load_pk(const char *path, double (*t)[2], int *n) {
  FILE *f = fopen(path, "r");
  CHECK(f != NULL, "cannot read %s", path);
  if (f == NULL) return 0;
  char line[1024];
  *n = 0;
  while (fgets(line, sizeof line, f) && *n < MAX_ROWS)
    if (line[0] != '#' && sscanf(line, "%lf %lf", &t[*n][0], &t[*n][1]) == 2) (*n)++;
  fclose(f);
  return *n > 1;
}

static double interp_loglog(double (*t)[2], int n, double k) {
  int i = 0;
  while (i < n - 2 && t[i + 1][0] < k) i++;
  double u = log(k / t[i][0]) / log(t[i + 1][0] / t[i][0]);
  return exp((1 - u) * log(t[i][1]) + u * log(t[i + 1][1]));
}

static double lcdm[MAX_ROWS][2];
static int n_lcdm;

/* max |P_a/P_b - 1| at z = 0, k = 1e-4 ... 1 h/Mpc, below the first k where P_b/P_LCDM < 0.5 (w05) and
 * < 0.1 (w01); P_b from the table `ref` (h/Mpc, (Mpc/h)^3) when b is NULL */
static void compare(const struct cosmology *a, int ia, const struct cosmology *b, int ib, double (*ref)[2], int n_ref,
                    double *w05, double *w01) {
  vf_err err;
  double h = a->ba.h;
  int past_05 = 0;
  *w05 = *w01 = 0;
  for (double k = 1e-4; k < 1; k *= 1.02) {
    double pa, pb;
    if (spectra_pk_at(&a->sp, k * h, 0., ia, &pa, &err) != VF_OK ||
        (b != NULL && spectra_pk_at(&b->sp, k * h, 0., ib, &pb, &err) != VF_OK)) {
      CHECK(0, "pk_at: %s", err.msg);
      return;
    }
    if (b == NULL) pb = interp_loglog(ref, n_ref, k) / (h * h * h);
    double ratio = pb * h * h * h / interp_loglog(lcdm, n_lcdm, k);
    past_05 |= ratio < 0.5;
    if (ratio < 0.1) break;
    double e = fabs(pa / pb - 1);
    *w01 = fmax(*w01, e);
    if (!past_05) *w05 = fmax(*w05, e);
  }
}

/* delta_L1 of the k_output mode, gamma_k = 0, at a (interpolated in ln a); NAN if absent */
static double delta_L1_at(const struct cosmology *r, double a) {
  return history_at(chain_history(r, 0), "delta1L_vf", a, 0);
}

/* ln a where k / conf_H = x (conf_H decreasing) */
static double loga_at_k_over_aH(const struct background *ba, double k, double x) {
  double lo = ba->loga_min, hi = 0;
  vf_err err;
  for (int i = 0; i < 200 && hi - lo > 1e-13; i++) {
    double mid = 0.5 * (lo + hi);
    struct bg_point pt;
    if (background_at_loga(ba, mid, &pt, &err) != VF_OK) return NAN;
    if (k / pt.conf_H < x) lo = mid;
    else hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* 1 */
static void beta_against_theta(const struct cosmology *r) {
  int is = -1;
  for (int s = 0; s < r->ba.n_species; s++)
    if (strcmp(r->ba.type[s]->name, "vf") == 0) is = s;
  CHECK(is >= 0, "no vector field");
  if (is < 0) return;
  double m = 1e-26 * VF_EV_OVER_INV_MPC, worst = 0;
  for (double a = 1e-8; a < 2.5e-6; a *= 3) {
    struct bg_point pt;
    vf_err err;
    double beta, gain;
    if (background_at_loga(&r->ba, log(a), &pt, &err) != VF_OK || vfdm_frozen_query(&r->ba, log(a), &beta, &gain, &err) != VF_OK) {
      CHECK(0, "at a = %g: %s", a, err.msg);
      return;
    }
    double y = 2. * m / pt.H, from_theta = pt.var[r->ba.var_offset[is]] / y - 1. + y * y / 30.;
    worst = fmax(worst, fabs(beta / from_theta - 1));
  }
  printf("beta (from the slope of H) against theta/y - 1 + y^2/30 of the background, a = 1e-8 ... 2.2e-6: %.2e\n", worst);
  CHECK(worst < 2e-3, "beta against theta: %.3g", worst);
}

/* 2 */
static void two_starts(void) {
  static const char *const starts[2] = {"0.0005", "0.00005"};
  struct cosmology now[2], legacy[2];
  int ok = 1;
  for (int s = 0; s < 2; s++) {
    char e[256];
    snprintf(e, sizeof e, "k_output_values = 0.06736\nvf_start_k_over_aH = %s\n", starts[s]);
    ok &= run("1e-26", e, &now[s]);
    snprintf(e, sizeof e, "k_output_values = 0.06736\nvf_start_k_over_aH = %s\nvf_frozen_mode_epoch = start\n", starts[s]);
    ok &= run("1e-26", e, &legacy[s]);
  }
  if (ok) {
    beta_against_theta(&now[0]);
    static const double at[2] = {3e-7, 1e-6};
    for (int i = 0; i < 2; i++) {
      double same = delta_L1_at(&now[1], at[i]) / delta_L1_at(&now[0], at[i]) - 1;
      printf("a = %.0e: delta_L1 started at k/aH = 5e-5 and 5e-4 (a_s = 1.6e-9, 1.6e-8; a_* = 1e-8) differ by %.2e "
             "(without the correction: %.4e)\n", at[i], same, delta_L1_at(&legacy[1], at[i]) / delta_L1_at(&legacy[0], at[i]) - 1);
      CHECK(fabs(same) <= 1e-5, "two starts at a = %g: %.3g", at[i], same);
      double grown[2];
      for (int s = 0; s < 2; s++) {
        vf_err err;
        double beta, gain, loga_s = loga_at_k_over_aH(&now[s].ba, 0.06736, atof(starts[s]));
        CHECK(vfdm_frozen_query(&now[s].ba, loga_s, &beta, &gain, &err) == VF_OK, "%s", err.msg);
        double predicted = at[i] / exp(loga_s) * (gain + beta), measured = delta_L1_at(&now[s], at[i]) / delta_L1_at(&legacy[s], at[i]) - 1;
        printf("    start %s: against the series alone at a_s, %+.4e; analytic (a/a_s) (J + beta)(a_s) = %+.4e\n", starts[s], measured,
               predicted);
        CHECK(fabs(measured - predicted) <= 1e-5, "start %s, a = %g: %.4e against %.4e", starts[s], at[i], measured, predicted);
        grown[s] = predicted;
      }
      /* the paper's equations alone (the old state): the two starts differ by the resonance, J of the table */
      double old_gain = delta_L1_at(&legacy[1], at[i]) / delta_L1_at(&legacy[0], at[i]) - 1;
      printf("    without the correction the later start is lower by %.5e; e^N int_{N_s1}^{N_s2} e^-N beta dN = %.5e\n",
             old_gain, grown[0] - grown[1]);
      CHECK(fabs(old_gain - (grown[0] - grown[1])) <= 1e-6, "the resonance at a = %g: %.5e against %.5e", at[i], old_gain,
            grown[0] - grown[1]);
    }
  }
  for (int s = 0; s < 2; s++) {
    chain_free(&legacy[s]);
    chain_free(&now[s]);
  }
}

/* 3 and 4. `bound`: the largest change allowed, per angle */
static void start_independence(const char *mass, const double bound[2]) {
  static const char *const angle[2] = {"0", "pi/2"};
  struct cosmology base, other[2];
  static const char *const starts[2] = {"0.005", "0.001"};
  int ok = run(mass, "", &base);
  for (int s = 0; s < 2; s++) {
    char e[128];
    snprintf(e, sizeof e, "vf_start_k_over_aH = %s\n", starts[s]);
    ok &= run(mass, e, &other[s]);
  }
  if (ok)
    for (int g = 0; g < 2; g++)
      for (int s = 0; s < 2; s++) {
        double w05, w01;
        compare(&other[s], g, &base, g, NULL, 0, &w05, &w01);
        printf("m = %s eV, gamma_k = %s: the modes started by k/aH = %s, not 0.05 (0.01): P moves by %.2e / %.2e (P/P_LCDM >= 0.5 / 0.1)\n",
               mass, angle[g], starts[s], w05, w01);
        CHECK(w01 <= bound[g], "m = %s, gamma_k = %s, start %s: %.3g", mass, angle[g], starts[s], w01);
      }
  if (ok && strcmp(mass, "1e-26") == 0) {
    static double fixed[MAX_ROWS][2];
    int n;
    if (load_pk("test/data/vfdm_fixed_m26_g2_z1_pk.dat", fixed, &n)) {
      double w05, w01;
      compare(&base, 1, NULL, 0, fixed, n, &w05, &w01);
      printf("gamma_k = pi/2: against class.VFDM corrected in y and kappa: %.3f %% / %.3f %%\n", 100 * w05, 100 * w01);
      CHECK(w05 <= 0.005 && w01 <= 0.015, "against class.VFDM corrected: %.3f %% / %.3f %%", 100 * w05, 100 * w01);
    }
  }
  for (int s = 0; s < 2; s++) chain_free(&other[s]);
  chain_free(&base);
}

int main(void) {
  if (!load_pk("test/data/lcdm_z1_pk.dat", lcdm, &n_lcdm)) TEST_END();
  two_starts();
  start_independence("1e-26", (const double[2]){1e-4, 1e-4});
  start_independence("1e-25", (const double[2]){1e-4, 1e-4});
  TEST_END();
}
