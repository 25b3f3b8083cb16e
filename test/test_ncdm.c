/* Massive neutrinos, the ncdm species (issue 17), against CLASS v3.3.4 with pk_ref.pre (one 0.06 eV
 * state, test/data/lcdm_nu006_hp_*): P(k) and P_cb at z = 0 and 20 measured like
 * ../tools/compare_pk.py (the sparser grid, the denser interpolated linearly in log k - log P,
 * 1e-4 <= k <= 10 h/Mpc), sigma_8 from both pk files the same way, H and distances; P, P_cb and
 * sigma_8 at 0.3 eV and for three states of 0.1 eV against CLASS pk_ref run here
 * (test/data/lcdm_nu03_hp.ini, lcdm_nu3x01_hp.ini). Then the physics:
 * Omega_nu h^2 = sum m / 93.14 eV, the massless limit, the small-scale suppression -8 f_nu, three
 * states against one of degeneracy 3; the momentum quadrature against adaptive integration; masses
 * from abundances; the states beside the fields; bad input. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "chain.h"
#include "constants.h"
#include "quad.h"
#include "spline.h"
#include "pk_table.h"
#include "testlib.h"

static char root[256];

/* The reference cosmology with `extra` on top; an N_ur of extra replaces the reference's (a key may
 * be given once in a file). */
static int run(const char *extra, const char *pre, struct cosmology *c, vf_err *err) {
  char text[4096], base[1024];
  snprintf(base, sizeof base, "%s", CHAIN_COSMOLOGY);
  char *nur = strstr(base, "N_ur = 3.046\n");
  if (nur != NULL && strstr(extra, "N_ur") != NULL) memmove(nur, nur + 13, strlen(nur + 13) + 1);
  snprintf(text, sizeof text, "%s%s", base, extra);
  return chain_compute_own(text, pre, c, err);
}

#define NU006 "omega_cdm = 0.12\nN_ur = 2.0328\nN_ncdm = 1\nm_ncdm = 0.06\n"

/* ---- P(k) files ---- */

/* sigma(8 Mpc/h) of a pk file (h units) over [k_lo, k_hi]: ln P splined in ln k, Simpson in ln k */
static double sigma8_of_file(const struct pk_table *t, double k_lo, double k_hi) {
  static double x[PK_TABLE_MAX], y[PK_TABLE_MAX], d2[PK_TABLE_MAX];
  vf_err err;
  for (int i = 0; i < t->n; i++) {
    x[i] = log(t->k[i]);
    y[i] = log(t->v[i]);
  }
  if (spline_init1(x, y, t->n, SPLINE_NOT_A_KNOT, d2, &err) != VF_OK) return NAN;
  const int n = 20000;
  double a = log(k_lo), b = log(k_hi), h = (b - a) / n, sum = 0;
  for (int i = 0; i <= n; i++) {
    double lnk = fmin(fmax(a + i * h, x[0]), x[t->n - 1]), lnp, k = exp(lnk), x8 = 8. * k;
    if (spline_eval1(x, y, d2, t->n, lnk, &lnp, NULL, &err) != VF_OK) return NAN;
    double W = x8 < 1e-2 ? 1. - x8 * x8 / 10. : 3. * (sin(x8) - x8 * cos(x8)) / (x8 * x8 * x8);
    sum += (i == 0 || i == n ? 1. : i % 2 ? 4. : 2.) * k * k * k * exp(lnp) * W * W / (2. * VF_PI * VF_PI);
  }
  return sqrt(sum * h / 3.);
}

/* P and P_cb at z = 0 and 20 of a computed run against test/data/<ref>_z<i>_pk[_cb].dat, and
 * sigma8, sigma8_cb from the files (and against spectra_sigma) */
static void compare_spectra(const struct cosmology *cp, const char *ref_name, const char *label) {
  vf_err err;
  CHECK(spectra_write(&cp->sp, &cp->pt, &cp->ba, root, 1, 0, &err) == VF_OK, "write: %s", err.msg);
  static struct pk_table ours, ref;
  const char *what[2] = {"pk", "pk_cb"};
  for (int iz = 1; iz <= 2; iz++)
    for (int w = 0; w < 2; w++) {
      char path[512], ref_path[512];
      snprintf(path, sizeof path, "%sz%d_%s.dat", root, iz, what[w]);
      snprintf(ref_path, sizeof ref_path, "test/data/%s_z%d_%s.dat", ref_name, iz, what[w]);
      if (!pk_table_load(path, 1, &ours) || !pk_table_load(ref_path, 1, &ref)) {
        CHECK(0, "cannot read %s or %s", path, ref_path);
        continue;
      }
      double rms, worst;
      pk_table_compare(&ours, &ref, &rms, &worst);
      printf("%s: %-5s z = %-2s against CLASS pk_ref: rms %.4f%%, largest %.4f%% (issue: 0.05 %%, 0.15 %%)\n", label,
             what[w], iz == 1 ? "0" : "20", 100 * rms, 100 * worst);
      CHECK(rms <= 5e-4 && worst <= 1.5e-3, "%s, %s z%d: rms %.4f%%, largest %.4f%%", label, what[w], iz, 100 * rms,
            100 * worst);
      if (iz == 1) {
        double lo = fmax(ours.k[0], ref.k[0]), hi = fmin(ours.k[ours.n - 1], ref.k[ref.n - 1]);
        double s_ours = sigma8_of_file(&ours, lo, hi), s_ref = sigma8_of_file(&ref, lo, hi);
        printf("      %s sigma8%s: %.6f, CLASS pk_ref %.6f (both from the files): %.4f%%\n", label, w ? "_cb" : "", s_ours,
               s_ref, 100 * (s_ours / s_ref - 1));
        CHECK_REL(s_ours, s_ref, 5e-4, w ? "sigma8_cb" : "sigma8");
        double s8;
        CHECK((w ? spectra_sigma_cb : spectra_sigma)(&cp->sp, 8. / cp->ba.h, 0., 0, &s8, &err) == VF_OK, "sigma: %s",
              err.msg);
        CHECK_REL(s8, s_ours, 1e-4, "sigma8 of spectra_sigma against its file");
      }
    }
}

static void against_class(void) {
  vf_err err;
  struct cosmology c;
  /* a mass we were not given: 0.3 eV (CLASS pk_ref run here, test/data/lcdm_nu03_hp.ini), where
   * CLASS's default, fluid for every mode, is 0.26 % rms / 0.42 % max off */
  int status = run("omega_cdm = 0.12\nN_ur = 2.0328\nN_ncdm = 1\nm_ncdm = 0.3\n"
                   "output = mPk\nz_pk = 0, 20\nP_k_max_h/Mpc = 10\n", NULL, &c, &err);
  CHECK(status == VF_OK, "0.3 eV: %s", err.msg);
  if (status == VF_OK) compare_spectra(&c, "lcdm_nu03_hp", "0.3 eV");
  chain_free(&c);
  /* three states (test/data/lcdm_nu3x01_hp.ini) */
  status = run("omega_cdm = 0.12\nN_ur = 0.00641\nN_ncdm = 3\nm_ncdm = 0.1, 0.1, 0.1\n"
               "output = mPk\nz_pk = 0, 20\nP_k_max_h/Mpc = 10\n", NULL, &c, &err);
  CHECK(status == VF_OK, "3 x 0.1 eV: %s", err.msg);
  if (status == VF_OK) compare_spectra(&c, "lcdm_nu3x01_hp", "3 x 0.1 eV");
  chain_free(&c);
  status = run(NU006 "output = mPk, mTk\nz_pk = 0, 20\nP_k_max_h/Mpc = 10\n", NULL, &c, &err);
  CHECK(status == VF_OK, "0.06 eV: %s", err.msg);
  if (status != VF_OK) return chain_free(&c);
  compare_spectra(&c, "lcdm_nu006_hp", "0.06 eV");
  /* background: H, distances, rho and p of the state at CLASS's rows */
  FILE *f = fopen("test/data/lcdm_nu006_hp_background.dat", "r");
  CHECK(f != NULL, "cannot open the reference background");
  double worst[5] = {0}, z_worst[5] = {0};
  int rows = 0, s = -1;
  for (int i = 0; i < c.ba.n_species; i++)
    if (strcmp(c.ba.type[i]->name, "ncdm[0]") == 0) s = i;
  CHECK(s >= 0, "no species ncdm[0]");
  char line[2048], path[512];
  while (f != NULL && s >= 0 && fgets(line, sizeof line, f)) {
    double v[9];
    if (line[0] == '#' || sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5],
                                 &v[6], &v[7], &v[8]) != 9)
      continue;
    if (v[0] > 1e9) continue; /* before our table */
    struct bg_point pt;
    if (background_at_z(&c.ba, v[0], &pt, &err) != VF_OK) {
      CHECK(0, "z = %g: %s", v[0], err.msg);
      break;
    }
    double chi = c.ba.conformal_age - pt.tau;
    double ours_v[5] = {pt.H, chi, chi * pt.a, pt.rho[s], pt.p[s]}, ref_v[5] = {v[3], v[4], v[5], v[7], v[8]};
    for (int j = 0; j < 5; j++) {
      if (j >= 1 && j <= 2 && v[0] < 1e-3) continue; /* distances vanish today */
      double e = fabs(ours_v[j] / ref_v[j] - 1);
      if (e > worst[j]) {
        worst[j] = e;
        z_worst[j] = v[0];
      }
    }
    rows++;
  }
  if (f != NULL) fclose(f);
  const char *names[5] = {"H", "comoving distance", "angular diameter distance", "rho_ncdm[0]", "p_ncdm[0]"};
  for (int j = 0; j < 5; j++) {
    printf("%s against CLASS pk_ref (%d rows, z <= 1e9): largest relative difference %.2e at z = %.4g\n",
           names[j], rows, worst[j], z_worst[j]);
    CHECK(worst[j] <= 1e-5, "%s: %.3g > 1e-5", names[j], worst[j]);
  }
  CHECK(rows > 400, "background rows compared: %d", rows);
  /* CLASS's column names */
  snprintf(path, sizeof path, "%sbackground.dat", root);
  CHECK(background_write(&c.ba, path, 1, &err) == VF_OK, "background_write: %s", err.msg);
  FILE *bf = fopen(path, "r");
  char title[8192] = "";
  while (bf && fgets(line, sizeof line, bf) && line[0] == '#') snprintf(title, sizeof title, "%s", line);
  if (bf) fclose(bf);
  CHECK(strstr(title, ":(.)rho_ncdm[0]") && strstr(title, ":(.)p_ncdm[0]"), "background columns: %s", title);
  snprintf(path, sizeof path, "%sz1_tk.dat", root);
  bf = fopen(path, "r");
  title[0] = 0;
  while (bf && fgets(line, sizeof line, bf) && line[0] == '#') snprintf(title, sizeof title, "%s", line);
  if (bf) fclose(bf);
  CHECK(strstr(title, ":d_ncdm[0]") && strstr(title, ":d_ur"), "tk columns: %s", title);
  /* derived parameters */
  struct derived_list d;
  cosmology_derived(&c, &d);
  double Omega_nu = NAN, Neff = NAN, m_tot = NAN, s8_cb = NAN;
  for (int i = 0; i < d.n; i++) {
    if (strcmp(d.name[i], "Omega_nu") == 0) Omega_nu = d.value[i];
    if (strcmp(d.name[i], "Neff") == 0) Neff = d.value[i];
    if (strcmp(d.name[i], "m_ncdm_tot") == 0) m_tot = d.value[i];
    if (strcmp(d.name[i], "sigma8_cb") == 0) s8_cb = d.value[i];
  }
  double h2 = c.ba.h * c.ba.h;
  printf("Omega_nu h^2 = %.8f: sum m / (Omega_nu h^2) = %.4f eV (93.14), Neff = %.5f, m_ncdm_tot = %g eV\n",
         Omega_nu * h2, m_tot / (Omega_nu * h2), Neff, m_tot);
  CHECK_REL(Omega_nu * h2, 0.06 / 93.14, 1e-3, "Omega_nu h^2 = sum m / 93.14 eV");
  CHECK_REL(Neff, 2.0328 + pow(0.71611 / cbrt(4. / 11.), 4), 1e-5, "Neff = N_ur + (T_ncdm / (4/11)^(1/3))^4");
  CHECK_REL(m_tot, 0.06, 1e-12, "m_ncdm_tot");
  CHECK(isfinite(s8_cb) && s8_cb > 0.8, "sigma8_cb = %g", s8_cb);
  /* the momentum rule of the background against adaptive integration of the Fermi-Dirac integrals:
   * rho a^4 and p a^4 relative to their relativistic limit, over the whole transition */
  double M = 0.06 / (VF_KB_SI * 2.7255 * 0.71611 / VF_EV_SI), worst_q = 0, a_worst = 0;
  struct bg_point first;
  background_at_loga(&c.ba, c.ba.loga_min, &first, &err);
  double rho_rel = first.rho[s] * pow(first.a, 4), p_rel = first.p[s] * pow(first.a, 4);
  for (double loga = log(1e-6); loga <= 0; loga += 0.25) {
    struct bg_point pt;
    background_at_loga(&c.ba, loga, &pt, &err);
    double x = M * exp(loga), exact[2];
    for (int j = 0; j < 2; j++) {
      const int n_q = 4000; /* a Simpson rule fine enough to be exact at 1e-12 for this smooth integrand */
      double sum = 0, sum0 = 0, qmax = 80., dq = qmax / n_q;
      for (int i = 0; i <= n_q; i++) {
        double q = i * dq, eps = sqrt(q * q + x * x), g = q * q / (exp(q) + 1.), wgt = i == 0 || i == n_q ? 1 : i % 2 ? 4 : 2;
        sum += wgt * g * (j == 0 ? eps : q * q / eps);
        sum0 += wgt * g * q;
      }
      exact[j] = sum / sum0;
    }
    double e0 = fabs(pt.rho[s] * pow(pt.a, 4) / rho_rel / exact[0] - 1), e1 = fabs(pt.p[s] * pow(pt.a, 4) / p_rel / exact[1] - 1);
    if (fmax(e0, e1) > worst_q) {
      worst_q = fmax(e0, e1);
      a_worst = pt.a;
    }
  }
  printf("background momentum rule (%s nodes): rho, p within %.2e of the exact Fermi-Dirac integrals (worst at a = %.3g)\n",
         "48", worst_q, a_worst);
  CHECK(worst_q < 2e-7, "background quadrature: %.3g", worst_q);
  chain_free(&c);
}

/* Largest |P_b/P_a - 1| over the modes of a with 1e-4 <= k <= 10 h/Mpc at z, and the mean of
 * P_b/P_a - 1 over 5 <= k <= 10 h/Mpc; b_cb: P_cb of b. */
static double pk_ratio(const struct cosmology *a, const struct cosmology *b, double z, double *small_scale, int b_cb) {
  vf_err err;
  double worst = 0, sum = 0;
  int n = 0;
  for (int ik = 0; ik < a->pt.n_k; ik++) {
    double k = a->pt.k[ik], p0, p1;
    if (k / a->ba.h < 1e-4 || k / a->ba.h > 10) continue;
    if (spectra_pk_at(&a->sp, k, z, 0, &p0, &err) != VF_OK || (b_cb ? spectra_pk_cb_at : spectra_pk_at)(&b->sp, k, z, 0, &p1, &err) != VF_OK) {
      CHECK(0, "pk_at: %s", err.msg);
      return INFINITY;
    }
    worst = fmax(worst, fabs(p1 / p0 - 1));
    if (k / a->ba.h >= 5) {
      sum += p1 / p0 - 1;
      n++;
    }
  }
  if (small_scale) *small_scale = sum / n;
  return worst;
}

static void physics(void) {
  vf_err err;
  struct cosmology a, b;
  const char *common = "output = mPk\nP_k_max_h/Mpc = 10\nz_pk = 0, 20\n";
  char text[2048];
  /* m -> 0 at the instantaneous-decoupling temperature is one more massless neutrino; the massless
   * run's P is that of the cold matter, P_cb here (CLASS's delta_m counts the relic, which at
   * z = 20 is still radiation: 0.3 % at k -> 0) */
  snprintf(text, sizeof text, "%somega_cdm = 0.12\nN_ur = 2.0328\nN_ncdm = 1\nm_ncdm = 1e-6\nT_ncdm = %.15g\n", common,
           cbrt(4. / 11.));
  int ok = run(text, NULL, &a, &err) == VF_OK;
  CHECK(ok, "m = 1e-6 eV: %s", err.msg);
  snprintf(text, sizeof text, "%somega_cdm = 0.12\nN_ur = 3.0328\n", common);
  if (ok && run(text, NULL, &b, &err) == VF_OK) {
    double w0 = pk_ratio(&b, &a, 0, NULL, 1), w20 = pk_ratio(&b, &a, 20, NULL, 1);
    printf("m_ncdm = 1e-6 eV against a massless neutrino: P_cb within %.4f%% (z = 0), %.4f%% (z = 20) (issue: 0.05 %%)\n",
           100 * w0, 100 * w20);
    CHECK(w0 <= 5e-4 && w20 <= 5e-4, "massless limit: %.4f%%, %.4f%%", 100 * w0, 100 * w20);
  } else {
    CHECK(0, "massless run: %s", err.msg);
  }
  chain_free(&a);
  chain_free(&b);

  /* the small-scale suppression at fixed omega_m: Delta P / P ~ -8 f_nu (Hu, Eisenstein & Tegmark
   * 1998, linear theory, k >> k_nr, today); the formula is the first order in f_nu of a suppression
   * that still grows slowly with k (ln k) at 5-10 h/Mpc: good to about 15 % of itself here
   * (measured: -9.0 f_nu) */
  const double omega_nu = 0.06 / 93.14;
  snprintf(text, sizeof text, "%s" NU006, common);
  ok = run(text, NULL, &a, &err) == VF_OK;
  CHECK(ok, "0.06 eV: %s", err.msg);
  snprintf(text, sizeof text, "%somega_cdm = %.10g\nN_ur = 3.046\n", common, 0.12 + omega_nu);
  if (ok && run(text, NULL, &b, &err) == VF_OK) {
    double f_nu = omega_nu / (0.12 + 0.02237 + omega_nu), drop;
    pk_ratio(&b, &a, 0, &drop, 0);
    printf("suppression at 5-10 h/Mpc, z = 0: Delta P / P = %.5f, -8 f_nu = %.5f (ratio %.3f)\n", drop, -8 * f_nu,
           drop / (-8 * f_nu));
    CHECK(fabs(drop / (-8 * f_nu) - 1) < 0.15, "Delta P / P = %g against -8 f_nu = %g", drop, -8 * f_nu);
  } else {
    CHECK(0, "run without massive neutrinos: %s", err.msg);
  }
  chain_free(&a);
  chain_free(&b);

  /* three states of 0.02 eV against one of degeneracy 3 */
  const char *three = "omega_cdm = 0.12\nN_ur = 0.00641\nN_ncdm = 3\nm_ncdm = 0.02, 0.02, 0.02\n";
  const char *deg3 = "omega_cdm = 0.12\nN_ur = 0.00641\nN_ncdm = 1\nm_ncdm = 0.02\ndeg_ncdm = 3\n";
  snprintf(text, sizeof text, "%s%s", common, three);
  ok = run(text, NULL, &a, &err) == VF_OK;
  CHECK(ok, "three states: %s", err.msg);
  snprintf(text, sizeof text, "%s%s", common, deg3);
  if (ok && run(text, NULL, &b, &err) == VF_OK) {
    double w = pk_ratio(&a, &b, 0, NULL, 0);
    printf("three 0.02 eV states against one of degeneracy 3: P within %.2e\n", w);
    CHECK(w < 1e-4, "three states against deg 3: %g", w);
    struct derived_list d;
    cosmology_derived(&a, &d);
    for (int i = 0; i < d.n; i++)
      if (strcmp(d.name[i], "Omega_nu") == 0)
        CHECK_REL(d.value[i] * a.ba.h * a.ba.h, 0.06 / 93.14, 1e-3, "three states: Omega_nu h^2 = sum m / 93.14 eV");
    CHECK_REL(a.ba.Omega0[a.ba.n_species - 1] * 3, b.ba.Omega0[b.ba.n_species - 1], 1e-12, "Omega of deg 3");
  } else {
    CHECK(0, "degeneracy 3: %s", err.msg);
  }
  chain_free(&a);
  chain_free(&b);
}

/* Omega_ncdm in place of the mass, the states beside the fields, and bad input */
static void inputs(void) {
  vf_err err;
  struct cosmology c;
  char text[1024];
  snprintf(text, sizeof text, "omega_cdm = 0.12\nN_ur = 2.0328\nN_ncdm = 1\nomega_ncdm = %.12g\n", 0.06 / 93.14);
  int status = run(text, NULL, &c, &err);
  CHECK(status == VF_OK, "omega_ncdm: %s", err.msg);
  if (status == VF_OK) {
    struct derived_list d;
    cosmology_derived(&c, &d);
    for (int i = 0; i < d.n; i++)
      if (strcmp(d.name[i], "m_ncdm_tot") == 0) {
        printf("omega_ncdm = 0.06 / 93.14 gives m = %.6f eV\n", d.value[i]);
        CHECK_REL(d.value[i], 0.06, 1e-3, "mass from omega_ncdm");
      }
  }
  chain_free(&c);
  /* two states of different masses (they switch to the fluid together) */
  status = run("omega_cdm = 0.12\nN_ur = 1.0196\nN_ncdm = 2\nm_ncdm = 0.05, 0.01\noutput = mPk\nP_k_max_h/Mpc = 10\n",
               NULL, &c, &err);
  CHECK(status == VF_OK, "0.05 and 0.01 eV: %s", err.msg);
  if (status == VF_OK) {
    struct derived_list d;
    cosmology_derived(&c, &d);
    for (int i = 0; i < d.n; i++)
      if (strcmp(d.name[i], "Omega_nu") == 0)
        CHECK_REL(d.value[i] * c.ba.h * c.ba.h, 0.06 / 93.14, 1e-3, "0.05 + 0.01 eV: Omega_nu h^2 = sum m / 93.14 eV");
    printf("0.05 and 0.01 eV: sigma8 = %.5f, sigma8_cb = %.5f\n", c.sp.sigma8[0], c.sp.sigma8_cb[0]);
    CHECK(c.sp.sigma8[0] > 0.80 && c.sp.sigma8[0] < c.sp.sigma8_cb[0], "two masses: sigma8 %g", c.sp.sigma8[0]);
  }
  chain_free(&c);
  /* beside the fields: VFDM at two angles, SFDM */
  const char *fields[2] = {"omega_cdm = 0\nOmega_vf = 0.26\nm_vf = 1e-22\ngamma_k = 0, 1.5708\n",
                           "omega_cdm = 0\nOmega_sf = 0.26\nm_sf = 1e-22\n"};
  for (int i = 0; i < 2; i++) {
    snprintf(text, sizeof text, "%sN_ur = 2.0328\nN_ncdm = 1\nm_ncdm = 0.06\noutput = mPk\nP_k_max_h/Mpc = 1\n", fields[i]);
    status = run(text, NULL, &c, &err);
    CHECK(status == VF_OK, "ncdm with %s: %s", i ? "SFDM" : "VFDM", err.msg);
    if (status == VF_OK) {
      double s8 = c.sp.sigma8[0], s8_cb = c.sp.sigma8_cb[0];
      printf("beside %s: sigma8 = %.4f, sigma8_cb = %.4f\n", i ? "SFDM" : "VFDM", s8, s8_cb);
      CHECK(isfinite(s8) && s8 > 0.3 && s8 < s8_cb, "with %s: sigma8 %g, sigma8_cb %g", i ? "SFDM" : "VFDM", s8, s8_cb);
    }
    chain_free(&c);
  }
  struct {
    const char *text, *needle;
  } bad[] = {
      {"N_ncdm = 1\nm_ncdm = -0.1\n", "m_ncdm"},
      {"N_ncdm = 2\nm_ncdm = 0.06\n", "m_ncdm"},
      {"N_ncdm = 1\nm_ncdm = 0.06\nT_ncdm = 0.7, 0.7\n", "T_ncdm"},
      {"N_ncdm = 1\nm_ncdm = 0.06\nOmega_ncdm = 0.001\n", "Omega_ncdm"},
      {"N_ncdm = 1\n", "N_ncdm"},
      {"N_ncdm = 1\nomega_ncdm = 1e-6\n", "omega_ncdm"},
      {"N_ncdm = 1\nm_ncdm = 0.06\nncdm_fluid_approximation = 1\n", "ncdm_fluid_approximation"},
      {"N_ncdm = 9\nm_ncdm = 0.06\n", "N_ncdm"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    snprintf(text, sizeof text, "omega_cdm = 0.12\n%s", bad[i].text);
    status = run(text, NULL, &c, &err);
    CHECK(status != VF_OK && strstr(err.msg, bad[i].needle) && strstr(err.msg, "<test>:"),
          "bad input %zu: %s", i, status == VF_OK ? "no error" : err.msg);
    if (status != VF_OK) printf("bad input %zu: %.140s\n", i, err.msg);
    chain_free(&c);
  }
}

int main(void) {
  char dir[] = "/tmp/vfclass_test_ncdm_XXXXXX";
  if (mkdtemp(dir) == NULL) {
    perror("mkdtemp");
    return 1;
  }
  snprintf(root, sizeof root, "%s/nu_", dir);
  against_class();
  physics();
  inputs();
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  TEST_END();
}
