/* Issue 24, item 3: the start of the vector field's modes at DEFAULT precision (test_vfdm_frozen.c does it at
 * test/data/field_hp.pre). vf_start_k_over_aH = 0.005 and 0.5 against 0.05 (0.5 leaves the start to the
 * driver's start_large_k_at_tau_h_over_tau_k, 0.07: the field starts with its mode, species_vfdm.c), at 1e-26 and
 * 1e-25 eV, gamma_k = 0 and pi/2:
 *   1. P(k, z = 0) where P/P_LCDM >= 0.1 (k = 1e-4 ... 1 h/Mpc): at most 1e-4 (before the field started with its
 *      mode, 0.5 left 4.2e-4 at 1e-26 eV, gamma_k = 0);
 *   2. at 1e-26 eV (the largest residues), the per-angle C_l, TT, EE and phiphi, 2 <= l <= 2500: 1e-4 (the
 *      largest: EE 8.0e-5 at gamma_k = 0, phiphi 4.3e-5 at pi/2; phiphi at pi/2 was 1.14e-4 while the stiff
 *      stepper's Newton iteration stopped at half the error test, tol_perturbations_newton; before the field
 *      started with its mode: 2.0e-4 TT, 5.8e-4 phiphi at gamma_k = 0). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chain.h"
#include "spectra.h"
#include "testlib.h"

#define MAX_ROWS 4096

static const char *const field = "Omega_cdm = 0.000001\nOmega_vf = 0.264470\ngamma_k = 0, 1.570796326795\n";
static const char *const starts[3] = {"0.05", "0.005", "0.5"};
static const char *const angle[2] = {"0", "pi/2"};

static int run(const char *mass, const char *start, const char *output, struct cosmology *r) {
  char text[4096];
  snprintf(text, sizeof text, "%s%sm_vf = %s\nvf_start_k_over_aH = %s\n%s", CHAIN_COSMOLOGY, field, mass, start, output);
  vf_err err;
  int status = chain_compute_own(text, NULL, r, &err);
  CHECK(status == VF_OK, "run m = %s, start %s: %s", mass, start, err.msg);
  return status == VF_OK;
}

static double lcdm[MAX_ROWS][2];
static int n_lcdm;

static int load_lcdm(void) {
  FILE *f = fopen("test/data/lcdm_z1_pk.dat", "r");
  CHECK(f != NULL, "cannot read test/data/lcdm_z1_pk.dat");
  if (f == NULL) return 0;
  char line[1024];
  while (fgets(line, sizeof line, f) && n_lcdm < MAX_ROWS)
    if (line[0] != '#' && sscanf(line, "%lf %lf", &lcdm[n_lcdm][0], &lcdm[n_lcdm][1]) == 2) n_lcdm++;
  fclose(f);
  return n_lcdm > 1;
}

static double lcdm_at(double k) {
  int i = 0;
  while (i < n_lcdm - 2 && lcdm[i + 1][0] < k) i++;
  double u = log(k / lcdm[i][0]) / log(lcdm[i + 1][0] / lcdm[i][0]);
  return exp((1 - u) * log(lcdm[i][1]) + u * log(lcdm[i + 1][1]));
}

/* max |P_a/P_b - 1| at z = 0, k = 1e-4 ... 1 h/Mpc, below the first k where P_b/P_LCDM < 0.1 */
static double pk_change(const struct cosmology *a, const struct cosmology *b, int ia) {
  vf_err err;
  double h = b->ba.h, worst = 0;
  for (double k = 1e-4; k < 1; k *= 1.02) {
    double pa, pb;
    if (spectra_pk_at(&a->sp, k * h, 0., ia, &pa, &err) != VF_OK || spectra_pk_at(&b->sp, k * h, 0., ia, &pb, &err) != VF_OK) {
      CHECK(0, "pk_at: %s", err.msg);
      return NAN;
    }
    if (pb * h * h * h / lcdm_at(k) < 0.1) break;
    worst = fmax(worst, fabs(pa / pb - 1));
  }
  return worst;
}

static void pk(const char *mass) {
  struct cosmology r[3];
  int ok = 1;
  for (int s = 0; s < 3; s++) ok &= run(mass, starts[s], "output = mPk\nz_pk = 0\nP_k_max_h/Mpc = 1\n", &r[s]);
  if (ok)
    for (int g = 0; g < 2; g++)
      for (int s = 1; s < 3; s++) {
        double w = pk_change(&r[s], &r[0], g);
        printf("m = %s eV, gamma_k = %s: the field started by k/aH = %s, not 0.05: P moves by %.2e (P/P_LCDM >= 0.1)\n",
               mass, angle[g], starts[s], w);
        CHECK(w <= 1e-4, "P, m = %s, gamma_k = %s, start %s: %.3g", mass, angle[g], starts[s], w);
      }
  for (int s = 0; s < 3; s++) chain_free(&r[s]);
}

static void cl(const char *mass) {
  static const int which[3] = {CL_TT, CL_EE, CL_PP};
  static const char *const name[3] = {"TT", "EE", "phiphi"};
  struct cosmology r[3];
  int ok = 1;
  for (int s = 0; s < 3; s++) ok &= run(mass, starts[s], "output = tCl, pCl, lCl\nlensing = yes\nl_max_scalars = 2500\n", &r[s]);
  if (ok)
    for (int g = 0; g < 2; g++)
      for (int s = 1; s < 3; s++)
        for (int j = 0; j < 3; j++) {
          const struct harmonic *a = &r[s].cla.hr[g], *b = &r[0].cla.hr[g];
          double worst = 0;
          int l_worst = 0;
          for (int l = 2; l <= 2500; l++) {
            double e = fabs(a->cl[which[j]][l] / b->cl[which[j]][l] - 1);
            if (e > worst) worst = e, l_worst = l;
          }
          printf("m = %s eV, gamma_k = %s, start %s: C_l %s moves by %.2e (l = %d)\n", mass, angle[g], starts[s], name[j],
                 worst, l_worst);
          CHECK(worst <= 1e-4, "C_l %s, m = %s, gamma_k = %s, start %s: %.3g (l = %d)", name[j], mass, angle[g], starts[s],
                worst, l_worst);
        }
  for (int s = 0; s < 3; s++) chain_free(&r[s]);
}

int main(void) {
  if (!load_lcdm()) TEST_END();
  pk("1e-26");
  pk("1e-25");
  cl("1e-26");
  TEST_END();
}
