/* Issue 14, the light end: P(k, gamma_k) of a 1e-26 eV vector field against class.VFDM (doc/vfdm-physics.md, "what the
 * references are worth"). Our P differed from the "paper" class.VFDM runs (../shared/reference/vfdm_paper_m26_*,
 * copies in test/data) by 3.4 % / 9.9 % at gamma_k = 0 (P/P_LCDM >= 0.5 / 0.1). The causes, each shown here:
 *   1. class.VFDM integrates y = 2m/H as y' = (3/2)(1 + w_T) y and kappa = k^2/(2 m a H_conf) as
 *      kappa' = (3 w_T/2 - 1/2) kappa (the paper's background_system_of_eqs), which leave out the shear:
 *      with H^2 = rho_T + sigma_A^2/(4 a^2) they give y ∝ rho_T^(-1/2), i.e. y_ref / y = kappa_ref / kappa =
 *      sqrt((1 - Omega_sigma(a_start)) / (1 - Omega_sigma(a))), 0.45 % low once the field oscillates.
 *      Checked on the reference build's own files with OUR Omega_sigma(a).
 *   2. with exact y and kappa and the field started on the attractor series (vfdm_pt_attractor) in place of
 *      the paper's eqs. cond_ini_* (which are not the attractor), class.VFDM (test/data/vfdm_fixed_m26_*)
 *      agrees with us: checked to the 1 % / 3 %, at our default start and at class.VFDM's.
 *   3. at gamma_k = 0 the answer depends on when the longitudinal field variables leave their super-horizon
 *      attractor, logarithmically and in both codes alike (the baryons' share of the expansion, ∝ a, drives
 *      the solution delta_L1 ∝ a of eqs. eq_mov_delta0_L, eq_mov_delta1_L at resonance: delta_L1 gains
 *      (f_b/4) ln(a/a_start), f_b = rho_b/rho_T; doc/vfdm-physics.md). Checked: that gain per decade of start on the modes
 *      (to 5 %); one decade earlier moves P by about 1 % where P/P_LCDM >= 0.5, nothing at gamma_k = pi/2,
 *      and a tenth of that with a tenth of the baryons. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "chain.h"
#include "constants.h"
#include "spectra.h"
#include "testlib.h"

#define MAX_ROWS 4096
#define M_EV 1e-26

struct table {
  int n, n_col;
  double v[MAX_ROWS][6];
};

/* Whitespace-separated numbers after the '#' lines, at most 6 columns. */
static int load(const char *path, struct table *t) {
  FILE *f = fopen(path, "r");
  CHECK(f != NULL, "cannot read %s", path);
  if (f == NULL) return 0;
  char line[2048];
  t->n = 0;
  t->n_col = 0;
  while (fgets(line, sizeof line, f) && t->n < MAX_ROWS) {
    if (line[0] == '#') continue;
    int c = 0;
    char *p = line, *end;
    while (c < 6) {
      double x = strtod(p, &end);
      if (end == p) break;
      t->v[t->n][c++] = x;
      p = end;
    }
    if (c >= 2) {
      t->n_col = c;
      t->n++;
    }
  }
  fclose(f);
  return t->n > 1;
}

static double interp_loglog(const struct table *t, double k) {
  int i = 0;
  while (i < t->n - 2 && t->v[i + 1][0] < k) i++;
  double u = log(k / t->v[i][0]) / log(t->v[i + 1][0] / t->v[i][0]);
  return exp((1 - u) * log(t->v[i][1]) + u * log(t->v[i + 1][1]));
}

static const char *const field = "Omega_cdm = 0.000001\nOmega_vf = 0.264470\nm_vf = 1e-26\nvf_frozen_mode_epoch = start\n"
                                 "gamma_k = 0, 1.570796326795\noutput = mPk\nz_pk = 0\nP_k_max_h/Mpc = 0.3\n";

/* The reference cosmology (with omega_b = `omega_b` when not NULL) and the field, plus `extra` */
static int run_with(const char *omega_b, const char *extra, struct cosmology *r) {
  char text[4096], cosmology[1024];
  snprintf(cosmology, sizeof cosmology, "%s", CHAIN_COSMOLOGY);
  char *b = strstr(cosmology, "omega_b = 0.02237\n");
  if (omega_b != NULL && b != NULL) {
    char rest[1024];
    snprintf(rest, sizeof rest, "%s", b + strlen("omega_b = 0.02237\n"));
    snprintf(b, sizeof cosmology - (size_t)(b - cosmology), "omega_b = %s\n%s", omega_b, rest);
  }
  CHECK(omega_b == NULL || b != NULL, "CHAIN_COSMOLOGY has no omega_b = 0.02237");
  snprintf(text, sizeof text, "%s%s%s", cosmology, field, extra);
  vf_err err;
  int status = chain_compute_own(text, "test/data/field_hp.pre", r, &err);
  CHECK(status == VF_OK, "run %s: %s", extra, err.msg);
  return status == VF_OK;
}

static int run(const char *extra, struct cosmology *r) { return run_with(NULL, extra, r); }

/* max |P_a / P_b - 1| at z = 0 on the k of `grid` (h/Mpc, 1e-4 ... 0.3), below the first k where
 * P_grid / P_LCDM < 0.5 (w05) and < 0.1 (w01); P_b from the table `grid` itself when b is NULL. */
static void compare(const struct cosmology *a, int ia, const struct cosmology *b, int ib, const struct table *grid,
                    const struct table *lcdm, double *w05, double *w01) {
  vf_err err;
  double h = a->ba.h;
  int past_05 = 0;
  *w05 = *w01 = 0;
  for (int i = 0; i < grid->n; i++) {
    double k = grid->v[i][0], pa, pb;
    if (k < 1e-4 || k > 0.3) continue;
    double ratio = grid->v[i][1] / interp_loglog(lcdm, k);
    past_05 |= ratio < 0.5;
    if (ratio < 0.1) break;
    if (spectra_pk_at(&a->sp, k * h, 0., ia, &pa, &err) != VF_OK ||
        (b != NULL && spectra_pk_at(&b->sp, k * h, 0., ib, &pb, &err) != VF_OK)) {
      CHECK(0, "pk_at: %s", err.msg);
      return;
    }
    if (b == NULL) pb = grid->v[i][1] / (h * h * h);
    double e = fabs(pa / pb - 1);
    *w01 = fmax(*w01, e);
    if (!past_05) *w05 = fmax(*w05, e);
  }
}

/* our Omega_sigma = sigma_A^2 / (4 H_conf^2) at a */
static double omega_sigma(const struct cosmology *r, double a) {
  struct bg_point pt;
  vf_err err;
  if (background_at_loga(&r->ba, log(a), &pt, &err) != VF_OK) {
    CHECK(0, "background at a = %g: %s", a, err.msg);
    return NAN;
  }
  return pt.rho_shear / (pt.H * pt.H);
}

/* 1: y and kappa of the reference build, against the shear-free ODEs' prediction with our Omega_sigma */
static void reference_y_and_kappa(const struct cosmology *r) {
  const double m = M_EV * VF_EV_OVER_INV_MPC, k = 0.06736;
  static struct table bg, kap;
  if (!load("test/data/vfdm_paper_m26_g0_background.dat", &bg) || !load("test/data/vfdm_paper_m26_g0_kappa.dat", &kap))
    return;
  /* background: z, H, rho, theta, y, sigma_A; anchored at z = 1e8, after the reference's own start-up
   * transient of sigma_A (it starts at -4 H_conf Omega_A, off the attractor by O(Omega_sigma)) */
  int i0 = 0;
  while (i0 < bg.n - 1 && bg.v[i0][0] > 1e8) i0++;
  double eps0 = bg.v[i0][4] * bg.v[i0][1] / (2 * m) - 1, Os0 = omega_sigma(r, 1. / (1. + bg.v[i0][0]));
  double worst = 0, eps_today = NAN;
  for (int i = i0; i < bg.n; i++) {
    double a = 1. / (1. + bg.v[i][0]), eps = bg.v[i][4] * bg.v[i][1] / (2 * m) - 1;
    double pred = (1 + eps0) * sqrt((1 - Os0) / (1 - omega_sigma(r, a))) - 1;
    worst = fmax(worst, fabs(eps - pred));
    eps_today = eps;
  }
  printf("class.VFDM (paper build) y H / 2m - 1: %.4e today (%.2e at z = 1e8); |that - prediction| <= %.2e\n", eps_today,
         eps0, worst);
  CHECK(worst <= 5e-5, "reference y against sqrt((1 - Omega_sigma,0)/(1 - Omega_sigma)): %.3g", worst);
  CHECK(eps_today < -4e-3, "reference y today: %.4g (the field's frequency 0.45 %% low)", eps_today);
  /* kappa of the mode k = 0.06736/Mpc: tau, a, H, kappa; from its first row. Around the cut-off (1e-5 < a < 2e-3)
   * the reference's kappa follows the oscillating w_T at the mode's own steps, and our table's Omega_sigma is
   * interpolated across the oscillations: not compared there. */
  double e0 = kap.v[0][3] * 2 * m * kap.v[0][1] * kap.v[0][1] * kap.v[0][2] / (k * k) - 1, O0 = omega_sigma(r, kap.v[0][1]);
  double worst_k = 0, ek_today = NAN;
  for (int i = 0; i < kap.n; i++) {
    double a = kap.v[i][1], e = kap.v[i][3] * 2 * m * a * a * kap.v[i][2] / (k * k) - 1;
    ek_today = e;
    if (a > 1e-5 && a < 2e-3) continue;
    worst_k = fmax(worst_k, fabs(e - ((1 + e0) * sqrt((1 - O0) / (1 - omega_sigma(r, a))) - 1)));
  }
  printf("class.VFDM (paper build) kappa 2 m a H_conf / k^2 - 1: %.4e today; |that - prediction| <= %.2e\n", ek_today,
         worst_k);
  CHECK(worst_k <= 5e-5, "reference kappa against the prediction: %.3g", worst_k);
  CHECK(ek_today < -4e-3, "reference kappa today: %.4g", ek_today);
}

/* 2 and 3 */
static void spectra_against_class_vfdm(void) {
  static struct table lcdm, fixed[2], paper[2];
  if (!load("test/data/lcdm_z1_pk.dat", &lcdm)) return;
  for (int g = 0; g < 2; g++) {
    char path[128];
    snprintf(path, sizeof path, "test/data/vfdm_fixed_m26_g%d_z1_pk.dat", 2 * g);
    if (!load(path, &fixed[g])) return;
    snprintf(path, sizeof path, "test/data/vfdm_paper_m26_g%d_z1_pk.dat", 2 * g);
    if (!load(path, &paper[g])) return;
  }
  static const char *const angle[2] = {"0", "pi/2"};
  struct cosmology base, same_start, earlier, lowb, lowb_earlier;
  double w05, w01;
  if (run("", &base)) {
    reference_y_and_kappa(&base);
    for (int g = 0; g < 2; g++) {
      compare(&base, g, NULL, 0, &paper[g], &lcdm, &w05, &w01);
      printf("gamma_k = %s: against class.VFDM paper (../shared/reference, hp.pre), not checked: %.3f %% / %.3f %%\n",
             angle[g], 100 * w05, 100 * w01);
      compare(&base, g, NULL, 0, &fixed[g], &lcdm, &w05, &w01);
      printf("gamma_k = %s: against class.VFDM with exact y, kappa and the attractor start: %.3f %% / %.3f %%\n",
             angle[g], 100 * w05, 100 * w01);
      CHECK(w05 <= 0.01 && w01 <= 0.03, "gamma_k = %s against vfdm_fixed: %.3f %% / %.3f %%", angle[g], 100 * w05,
            100 * w01);
    }
  }
  /* class.VFDM's start in hp.pre: k tau = start_large_k_at_tau_h_over_tau_k = 0.01 */
  if (run("vf_start_k_over_aH = 0.01\n", &same_start))
    for (int g = 0; g < 2; g++) {
      compare(&same_start, g, NULL, 0, &fixed[g], &lcdm, &w05, &w01);
      printf("gamma_k = %s, started as class.VFDM (k/aH = 0.01): against it %.3f %% / %.3f %%\n", angle[g], 100 * w05,
             100 * w01);
      CHECK(w05 <= 0.01 && w01 <= 0.03, "gamma_k = %s, same start: %.3f %% / %.3f %%", angle[g], 100 * w05, 100 * w01);
    }
  /* 3: one decade earlier, and the same with a tenth of the baryons (the field starts with its mode, at hp.pre's
   * k/aH = 0.01 in `base`: a decade earlier is 0.001) */
  double change[2][2] = {{NAN, NAN}, {NAN, NAN}};
  if (run("vf_start_k_over_aH = 0.001\n", &earlier))
    for (int g = 0; g < 2; g++) {
      compare(&earlier, g, &base, g, &fixed[g], &lcdm, &change[0][g], &w01);
      printf("gamma_k = %s: the field integrated from k/aH = 0.001, not 0.01: P moves by %.3f %% / %.3f %%\n", angle[g],
             100 * change[0][g], 100 * w01);
    }
  CHECK(change[0][0] > 0.005 && change[0][0] < 0.02, "gamma_k = 0, a decade earlier: %.3f %%", 100 * change[0][0]);
  CHECK(change[0][1] < 1e-4, "gamma_k = pi/2, a decade earlier: %.4f %%", 100 * change[0][1]);
  if (run_with("0.002237", "", &lowb) && run_with("0.002237", "vf_start_k_over_aH = 0.001\n", &lowb_earlier)) {
    compare(&lowb_earlier, 0, &lowb, 0, &fixed[0], &lcdm, &change[1][0], &w01);
    printf("gamma_k = 0, omega_b / 10: a decade earlier moves P by %.3f %% (%.1f times less)\n", 100 * change[1][0],
           change[0][0] / change[1][0]);
    CHECK(change[0][0] / change[1][0] > 5 && change[0][0] / change[1][0] < 20, "omega_b / 10: %.3f %% vs %.3f %%",
          100 * change[1][0], 100 * change[0][0]);
  }
  chain_free(&lowb_earlier);
  chain_free(&lowb);
  chain_free(&earlier);
  chain_free(&same_start);
  chain_free(&base);
}

/* delta_L1 of the k_output mode, gamma_k = 0, at a (interpolated in ln a); NAN if absent */
static double delta_L1_at(const struct cosmology *r, double a) {
  return history_at(chain_history(r, 0), "delta1L_vf", a, 0);
}

/* The derivation of item 3: outside the horizon delta_L1 gains (f_b/4) ln(a/a_start) over its attractor, so
 * starting one decade earlier adds (f_b/4) ln 10 at a (f_b = rho_b/rho_T at a, ∝ a). Modes k = 0.06736/Mpc
 * started at k/aH = 5e-4 and 5e-5 (a = 1.6e-8, 1.6e-9), compared at a = 3e-7 and 1e-6 (k tau = 0.01, 0.03). */
static void resonance(void) {
  struct cosmology r1, r2;
  static const char *const out = "k_output_values = 0.06736\n";
  char e1[256], e2[256];
  snprintf(e1, sizeof e1, "%svf_start_k_over_aH = 0.0005\n", out);
  snprintf(e2, sizeof e2, "%svf_start_k_over_aH = 0.00005\n", out);
  if (run(e1, &r1) && run(e2, &r2)) {
    static const double at[2] = {3e-7, 1e-6};
    for (int i = 0; i < 2; i++) {
      struct bg_point pt;
      vf_err err;
      CHECK(background_at_loga(&r1.ba, log(at[i]), &pt, &err) == VF_OK, "background: %s", err.msg);
      double rho_b = 0;
      for (int s = 0; s < r1.ba.n_species; s++)
        if (strcmp(r1.ba.type[s]->name, "b") == 0) rho_b = pt.rho[s];
      double predicted = rho_b / pt.rho_tot / 4. * log(10.), measured = delta_L1_at(&r2, at[i]) / delta_L1_at(&r1, at[i]) - 1;
      printf("a = %.0e: delta_L1 started a decade earlier is higher by %.4e; (f_b/4) ln 10 = %.4e\n", at[i], measured,
             predicted);
      CHECK(fabs(measured / predicted - 1) < 0.05, "delta_L1 a decade earlier: %.4e, predicted %.4e", measured, predicted);
    }
  }
  chain_free(&r2);
  chain_free(&r1);
}

int main(void) {
  resonance();
  spectra_against_class_vfdm();
  TEST_END();
}
