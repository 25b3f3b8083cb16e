/* Perturbations, primordial and spectra against CLASS v3.3.4 (issue 4): P(k) at z = 0, 20, 1020
 * measured like ../tools/compare_pk.py (the sparser grid, the denser interpolated linearly in
 * log k - log P, 1e-4 <= k <= 10 h/Mpc), sigma_8, transfer functions, the start time of the modes,
 * CDM as a massless gauge species, several angles, and error messages. References in test/data/. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "input.h"
#include "perturbations.h"
#include "primordial.h"
#include "spectra.h"
#include "spline.h"
#include "chain.h"
#include "pk_table.h"
#include "testlib.h"
#include "thermodynamics.h"

/* The chain from the reference cosmology plus `extra`, then the file `pre` if not NULL. */
static int run_chain_pre(const char *extra, const char *pre, struct cosmology *r, vf_err *err) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s", CHAIN_COSMOLOGY, extra);
  return chain_compute_own(text, pre, r, err);
}

static int run_chain(const char *extra, struct cosmology *r, vf_err *err) {
  return run_chain_pre(extra, NULL, r, err);
}

/* ---- tables (pk_table.h) ---- */

/* Transfer functions oscillate: our column is splined in ln k onto the reference's k, k_min <= k <= 10. */
static double worst_transfer(const struct pk_table *ours, const struct pk_table *ref, double k_min) {
  static double x[PK_TABLE_MAX], d2[PK_TABLE_MAX];
  vf_err err;
  for (int i = 0; i < ours->n; i++) x[i] = log(ours->k[i]);
  if (spline_init1(x, ours->v, ours->n, SPLINE_NOT_A_KNOT, d2, &err) != VF_OK) return INFINITY;
  double worst = 0;
  for (int i = 0; i < ref->n; i++) {
    double k = ref->k[i], v;
    if (k < k_min || k > 10) continue;
    if (spline_eval1(x, ours->v, d2, ours->n, log(k), &v, NULL, &err) != VF_OK) return INFINITY;
    worst = fmax(worst, fabs(v / ref->v[i] - 1));
  }
  return worst;
}

/* ---- the tests ---- */

static char root[256];

static void against_class(void) {
  vf_err err;
  struct cosmology r;
  clock_t c0 = clock();
  int status = run_chain("omega_cdm = 0.12\noutput = mPk,mTk,vTk\nP_k_max_h/Mpc = 10\nz_pk = 0, 20, 1020\n"
                         "k_output_values = 0.05\n",
                         &r, &err);
  double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  CHECK(status == VF_OK, "chain: %s", err.msg);
  if (status != VF_OK) return chain_free(&r);
  printf("chain (z_pk = 0, 20, 1020, mPk, mTk, vTk, %d modes): %.3f CPU s (speed is make bench's business)\n",
         r.pt.n_k, cpu);
  CHECK(spectra_write(&r.sp, &r.pt, &r.ba, root, 1, 0, &err) == VF_OK, "spectra_write: %s", err.msg);
  CHECK(perturbations_write(&r.pt, root, 1, &err) == VF_OK, "perturbations_write: %s", err.msg);
  double sigma8;
  CHECK(spectra_sigma(&r.sp, 8. / r.ba.h, 0., 0, &sigma8, &err) == VF_OK, "sigma_8: %s", err.msg);
  printf("sigma_8 = %.6f (CLASS 0.822781)\n", sigma8);
  CHECK_REL(sigma8, 0.822781, 1e-3, "sigma_8");
  /* the samples: every z_pk exactly, z decreasing to 0 from four steps beyond the largest, ln(1+z)
   * steps of at most z_pk_grid_step */
  int sampled = 0, spaced = fabs(log1p(r.pt.z[0]) - log1p(1020) - 4 * r.pt.pr.z_pk_grid_step) < 1e-12 &&
                            r.pt.z[r.pt.n_z - 1] == 0;
  for (int i = 0; i < r.pt.n_z; i++) {
    sampled += r.pt.z[i] == 0 || r.pt.z[i] == 20 || r.pt.z[i] == 1020;
    if (i > 0) spaced &= r.pt.z[i] < r.pt.z[i - 1] && log1p(r.pt.z[i - 1]) - log1p(r.pt.z[i]) <= r.pt.pr.z_pk_grid_step * (1 + 1e-12);
  }
  CHECK(sampled == 3 && spaced && r.sp.n_z == r.pt.n_z, "sample redshifts: %d of the z_pk, spacing %s", sampled,
        spaced ? "right" : "wrong");

  const double max_worst[3] = {3e-3, 3e-3, 1e-2};
  for (int i = 1; i <= 3; i++) {
    char ours_path[512], ref_path[512];
    snprintf(ours_path, sizeof ours_path, "%sz%d_pk.dat", root, i);
    snprintf(ref_path, sizeof ref_path, "test/data/lcdm_z%d_pk.dat", i);
    static struct pk_table ours, ref;
    CHECK(pk_table_load(ours_path, 1, &ours) && pk_table_load(ref_path, 1, &ref), "cannot read %s or %s", ours_path, ref_path);
    CHECK(strcmp(ours.title_line, ref.title_line) == 0, "pk column titles:\n%s%s", ours.title_line, ref.title_line);
    double rms, worst;
    pk_table_compare(&ours, &ref, &rms, &worst);
    printf("P(k) at z = %s: rms %.4f%%, largest %.4f%%\n", i == 1 ? "0" : i == 2 ? "20" : "1020", 100 * rms,
           100 * worst);
    if (i < 3) CHECK(rms <= 1e-3, "P(k) z%d: rms %.4f%% > 0.1%%", i, 100 * rms);
    CHECK(worst <= max_worst[i - 1], "P(k) z%d: largest %.4f%% > %.1f%%", i, 100 * worst, 100 * max_worst[i - 1]);
  }

  /* transfer functions: d_b, d_cdm today; d_cdm, t_b at z = 1020 (t_cdm = 0: synchronous gauge).
   * Below k = 2e-3 h/Mpc CLASS's t_b at z = 1020 is 0.3 % off: its modes start too late (at
   * tau_c/tau_H = 0.0015) for the superhorizon velocity; ours, started earlier, moves by 1e-5 when
   * started 10 or 100 times earlier still, and reproduces CLASS's value to 0.07 % from CLASS's start. */
  static struct pk_table ours, ref;
  char path[512];
  struct {
    int z_index, ours_col, ref_col;
    const char *ref_file, *name;
    double k_min;
  } tk[] = {{1, 2, 1, "test/data/lcdm_z1_tk.dat", "d_b, z = 0", 1e-4},
            {1, 3, 2, "test/data/lcdm_z1_tk.dat", "d_cdm, z = 0", 1e-4},
            {1, 1, 3, "test/data/lcdm_z1_tk.dat", "d_g, z = 0 (radiation streaming with reionisation)", 1e-4},
            {3, 3, 1, "test/data/lcdm_vtk_z1020_tk.dat", "d_cdm, z = 1020", 1e-4},
            {3, 10, 2, "test/data/lcdm_vtk_z1020_tk.dat", "t_b, z = 1020, k > 2e-3 h/Mpc", 2e-3}};
  for (size_t i = 0; i < sizeof tk / sizeof tk[0]; i++) {
    snprintf(path, sizeof path, "%sz%d_tk.dat", root, tk[i].z_index);
    CHECK(pk_table_load(path, tk[i].ours_col, &ours) && pk_table_load(tk[i].ref_file, tk[i].ref_col, &ref), "cannot read %s",
          path);
    double worst = worst_transfer(&ours, &ref, tk[i].k_min);
    printf("%s: largest difference %.4f%%\n", tk[i].name, 100 * worst);
    CHECK(worst <= 3e-3, "%s: %.4f%% > 0.3%%", tk[i].name, 100 * worst);
  }
  snprintf(path, sizeof path, "%sz3_tk.dat", root);
  CHECK(pk_table_load(path, 1, &ours) && strstr(ours.title_line, "11:t_b") != NULL && strstr(ours.title_line, "t_cdm") == NULL,
        "tk columns: %s", ours.title_line);

  /* the perturbation file: CLASS's names; theta_cdm = k^2 alpha is the Newtonian-gauge CDM velocity */
  snprintf(path, sizeof path, "%sperturbations_k0_s.dat", root);
  CHECK(pk_table_load(path, 2, &ours) && strstr(ours.title_line, "3:delta_g") && strstr(ours.title_line, "psi") &&
            ours.n > 100,
        "perturbation file %s: %d rows, titles %s", path, ours.n, ours.title_line);
  chain_free(&r);
}

/* Largest |P_b/P_a - 1| over the modes of a with 1e-4 <= k <= 10 h/Mpc, at z. */
static double pk_change(const struct cosmology *a, const struct cosmology *b, double z) {
  vf_err err;
  double worst = 0;
  for (int ik = 0; ik < a->pt.n_k; ik++) {
    double k = a->pt.k[ik], p0, p1;
    if (k / a->ba.h < 1e-4 || k / a->ba.h > 10) continue;
    if (spectra_pk_at(&a->sp, k, z, 0, &p0, &err) != VF_OK || spectra_pk_at(&b->sp, k, z, 0, &p1, &err) != VF_OK) {
      CHECK(0, "pk_at: %s", err.msg);
      return INFINITY;
    }
    worst = fmax(worst, fabs(p1 / p0 - 1));
  }
  return worst;
}

/* Starting every mode ten times earlier changes P(k) by less than 0.05 %; the high-precision
 * preset moves it by less than 0.1 %. */
static void convergence(void) {
  vf_err err;
  struct cosmology base, other;
  const char *common = "omega_cdm = 0.12\noutput = mPk\nP_k_max_h/Mpc = 10\nz_pk = 0, 1020\n";
  char text[1024];
  snprintf(text, sizeof text, "%sstart_small_k_at_tau_c_over_tau_h = 0.00003\nstart_large_k_at_tau_h_over_tau_k = 0.007\n",
           common);
  int ok = run_chain(common, &base, &err) == VF_OK;
  CHECK(ok, "base run: %s", err.msg);
  if (run_chain(text, &other, &err) == VF_OK && ok) {
    double w0 = pk_change(&base, &other, 0), w1 = pk_change(&base, &other, 1020);
    printf("start ten times earlier: P changes by at most %.4f%% (z = 0), %.4f%% (z = 1020)\n", 100 * w0, 100 * w1);
    CHECK(w0 < 5e-4 && w1 < 5e-4, "start ten times earlier: %.4f%%, %.4f%%", 100 * w0, 100 * w1);
  } else {
    CHECK(0, "early run: %s", err.msg);
  }
  chain_free(&other);
  if (run_chain_pre(common, "high_precision.pre", &other, &err) == VF_OK && ok) {
    double w0 = pk_change(&base, &other, 0), w1 = pk_change(&base, &other, 1020);
    printf("high_precision.pre: P changes by at most %.4f%% (z = 0), %.4f%% (z = 1020)\n", 100 * w0, 100 * w1);
    CHECK(w0 < 1e-3 && w1 < 1e-3, "high_precision.pre: %.4f%%, %.4f%%", 100 * w0, 100 * w1);
  } else {
    CHECK(0, "high-precision run: %s", err.msg);
  }
  chain_free(&other);
  chain_free(&base);
}

/* P(k, z) between the sample redshifts (z_max_pk): the spline in ln(1+z) against a direct sample. */
static void redshift_grid(void) {
  vf_err err;
  struct cosmology grid, direct;
  int ok = run_chain("omega_cdm = 0.12\noutput = mPk\nP_k_max_h/Mpc = 1\nz_max_pk = 3\n", &grid, &err) == VF_OK;
  CHECK(ok, "z_max_pk run: %s", err.msg);
  if (run_chain("omega_cdm = 0.12\noutput = mPk\nP_k_max_h/Mpc = 1\nz_pk = 1.234\n", &direct, &err) == VF_OK && ok) {
    double worst = 0;
    for (int ik = 0; ik < direct.pt.n_k; ik++) {
      double p0, p1;
      if (spectra_pk_at(&direct.sp, direct.pt.k[ik], 1.234, 0, &p0, &err) != VF_OK ||
          spectra_pk_at(&grid.sp, direct.pt.k[ik], 1.234, 0, &p1, &err) != VF_OK) {
        CHECK(0, "pk_at: %s", err.msg);
        break;
      }
      worst = fmax(worst, fabs(p1 / p0 - 1));
    }
    printf("P(k, z = 1.234) interpolated between the z_max_pk samples: largest difference %.4f%%\n", 100 * worst);
    CHECK(worst < 2e-4, "z interpolation: %.4f%%", 100 * worst);
    double p;
    CHECK(spectra_pk_at(&grid.sp, 0.1, 6., 0, &p, &err) != VF_OK && strstr(err.msg, "z_max_pk"),
          "z beyond z_max_pk and its margin: %s", err.msg);
  } else {
    CHECK(0, "direct run: %s", err.msg);
  }
  chain_free(&grid);
  chain_free(&direct);
}

/* Omega_cdm = 0: CDM still fixes the gauge as a test species; only baryons cluster. */
static void massless_cdm(void) {
  vf_err err;
  struct cosmology r;
  int status = run_chain("Omega_cdm = 0\noutput = mPk\nP_k_max_h/Mpc = 1\n", &r, &err);
  CHECK(status == VF_OK, "Omega_cdm = 0: %s", err.msg);
  if (status == VF_OK) {
    double s8 = r.sp.sigma8[0];
    /* baryons alone: the BAO-suppressed, much smaller spectrum */
    CHECK(isfinite(s8) && s8 > 0.01 && s8 < 0.3, "Omega_cdm = 0: sigma_8 = %g", s8);
  }
  chain_free(&r);
}

/* Several angles in one run: Lambda-CDM has no preferred direction, so the columns agree. */
static void angles(void) {
  vf_err err;
  struct cosmology r;
  int status = run_chain("omega_cdm = 0.12\noutput = mPk\nP_k_max_h/Mpc = 1\ngamma_k = 0, 1.2\n", &r, &err);
  CHECK(status == VF_OK, "two angles: %s", err.msg);
  if (status == VF_OK) {
    CHECK(r.pt.n_angles == 2, "n_angles = %d", r.pt.n_angles);
    double worst = 0;
    for (int ik = 0; ik < r.sp.n_k; ik++) worst = fmax(worst, fabs(r.sp.ln_pk[ik] - r.sp.ln_pk[r.sp.n_k + ik]));
    CHECK(worst < 1e-12, "P(k, gamma) differs between angles by %g", worst);
    char path[512];
    CHECK(spectra_write(&r.sp, &r.pt, &r.ba, root, 1, 0, &err) == VF_OK, "write: %s", err.msg);
    snprintf(path, sizeof path, "%spk.dat", root);
    static struct pk_table t;
    CHECK(pk_table_load(path, 2, &t) && strstr(t.title_line, "3:P(gamma_k=1.2) (Mpc/h)^3"), "two-angle columns: %s",
          t.title_line);
  }
  chain_free(&r);
}

static void errors(void) {
  vf_err err;
  struct cosmology r;
  /* a mode that cannot start: the message names the stage and the mode */
  int status = run_chain("omega_cdm = 0.12\noutput = mPk\nP_k_max_h/Mpc = 10\nperturbations_a_min_table = 1e-7\n", &r, &err);
  CHECK(status != VF_OK && strstr(err.msg, "perturbations") && strstr(err.msg, "k = "), "late table: %s",
        status == VF_OK ? "no error" : err.msg);
  chain_free(&r);
  status = run_chain("omega_cdm = 0.12\nl_max_g = 2\n", &r, &err);
  CHECK(status != VF_OK && strstr(err.msg, "l_max_g"), "l_max_g = 2: %s", status == VF_OK ? "no error" : err.msg);
  chain_free(&r);
  status = run_chain("omega_cdm = 0.12\nP_k_max_h/Mpc = 1\nP_k_max_1/Mpc = 1\n", &r, &err);
  CHECK(status != VF_OK && strstr(err.msg, "P_k_max_1/Mpc"), "two k_max: %s", status == VF_OK ? "no error" : err.msg);
  chain_free(&r);
  status = run_chain("omega_cdm = 0.12\nA_s = 2e-9\nln10^{10}A_s = 3\n", &r, &err);
  CHECK(status != VF_OK && strstr(err.msg, "A_s"), "A_s twice: %s", status == VF_OK ? "no error" : err.msg);
  chain_free(&r);
}

int main(void) {
  char dir[] = "/tmp/vfclass_test_pk_XXXXXX";
  if (mkdtemp(dir) == NULL) {
    perror("mkdtemp");
    return 1;
  }
  snprintf(root, sizeof root, "%s/lcdm_", dir);
  against_class();
  convergence();
  redshift_grid();
  massless_cdm();
  angles();
  errors();
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  TEST_END();
}
