/* HMcode (source/nonlinear/hmcode*.c) against CLASS v3.3.4 and CAMB 2.0.3 fed the same linear P.
 *
 * Data (test/data/hmcode/, copied from the reference set, its README says how they were made):
 * lcdm_nl_pkrefv3_z<i>_pk.dat is CLASS's linear P at z = 0, 0.5, 1, 2, 3 (i = 1..5) with
 * pk_ref_v3.pre for the base cosmology below, lcdm_nl_<method>_pkrefv3_z<i>_pk_nl.dat CLASS's
 * non-linear P of the same run; camb_nl_linear_pk_z<z>.dat and camb_nl_<method>_pk_z<z>.dat the same
 * from CAMB (accuracy_boost 3); camb_w_* the same from CAMB for the w0-wa cosmology of run_other
 * (made here, the README). Each method gets the code's own linear P and is compared with the same
 * code's non-linear P on 1e-3 <= k <= 10 h/Mpc. */
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "hmcode.h"
#include "hmcode_halo.h"
#include "quad.h"
#include "testlib.h"

#define MAXN 1000
#define DATA "test/data/hmcode/"

static const double H = 0.6736;

static int read_pk(const char *path, double *k, double *p) {
  FILE *f = fopen(path, "r");
  if (!f) {
    fprintf(stderr, "cannot open %s\n", path);
    return 0;
  }
  char line[512];
  int n = 0;
  while (fgets(line, sizeof line, f) && n < MAXN) {
    if (line[0] == '#') continue;
    if (sscanf(line, "%lf %lf", &k[n], &p[n]) == 2) n++;
  }
  fclose(f);
  return n;
}

/* Omega_nu: CLASS's rho_ncdm / rho_crit today for one 0.06 eV neutrino (its background file) */
static struct hmcode_cosmo lcdm(double Omega_nu) {
  double om_b = 0.02237, om_c = 0.12;
  struct hmcode_cosmo c = {.h = H, .Omega_b = om_b / (H * H), .Omega_cdm = om_c / (H * H),
                           .Omega_nu = Omega_nu, .Omega_k = 0, .w0 = -1, .wa = 0, .n_s = 0.9649,
                           .T_cmb = 2.7255};
  c.Omega_m = c.Omega_b + c.Omega_cdm + c.Omega_nu;
  c.Omega_de = 1 - c.Omega_m;
  return c;
}

/* rms and max of |P/P_ref - 1| in per cent over 1e-3 <= k <= 10 h/Mpc, P_ref on its own grid and
 * ours interpolated (linearly in ln P, ln k) to it */
static double k_lo = 1e-3; /* the range compared, h/Mpc */

static void compare(int n, const double *kh, const double *p, int nr, const double *kr,
                    const double *pr, double *rms, double *max, double *k_at_max) {
  double s = 0, m = 0;
  int cnt = 0;
  for (int i = 0; i < nr; i++) {
    if (kr[i] < k_lo || kr[i] > 10) continue;
    int j = 0;
    while (j < n - 2 && kh[j + 1] < kr[i]) j++;
    double t = log(kr[i] / kh[j]) / log(kh[j + 1] / kh[j]);
    double v = exp((1 - t) * log(p[j]) + t * log(p[j + 1]));
    double d = 100 * fabs(v / pr[i] - 1);
    s += d * d;
    cnt++;
    if (d > m) {
      m = d;
      *k_at_max = kr[i];
    }
  }
  *rms = sqrt(s / cnt);
  *max = m;
}

static const char *names[] = {"hmcode2016", "hmcode2020", "hmcode2020fb"};
static const double zs[] = {0, 0.5, 1, 2, 3};
static const char *zcamb[] = {"0", "0.5", "1", "2", "3"};

static void report(const char *what, int version, const char *code, double z, int n,
                   const double *kh, const double *p, const char *ref, double tol_rms,
                   double tol_max) {
  static double kr[MAXN], pr[MAXN];
  int nr = read_pk(ref, kr, pr);
  CHECK(nr > 10, "%s: no reference", ref);
  if (nr <= 10) return;
  double rms, max, kmax = 0;
  compare(n, kh, p, nr, kr, pr, &rms, &max, &kmax);
  printf("%-13s %-5s vs %-5s z = %-3g: rms %.4f %%, max %.4f %% at k = %.4g h/Mpc\n",
         names[version], what, code, z, rms, max, kmax);
  CHECK(rms <= tol_rms && max <= tol_max, "%s %s vs %s at z = %g: rms %.4f %% (<= %g), max %.4f %% "
        "(<= %g)", names[version], what, code, z, rms, tol_rms, max, tol_max);
}

/* One 0.06 eV neutrino, CLASS v3.3.4 at pk_ref_v3.pre (nu_hmcode2020_pkrefv3.ini, hmcode_version
 * set per method): P_nl and P_cb,nl */
static void run_nu(int version, double tol_rms, double tol_max) {
  struct hmcode_cosmo co = lcdm(0.00141977);
  struct hmcode_params par = {.version = version, .log10_T_heat = 8.0};
  hmcode_feedback_params(HMCODE_FB_EMU_DMONLY, &par.eta_0, &par.c_min);
  struct hmcode hm;
  vf_err err;
  if (hmcode_init(&co, &par, NULL, &hm, &err) != VF_OK) {
    CHECK(0, "hmcode_init: %s", err.msg);
    return;
  }
  static double kh[MAXN], p[MAXN], pc[MAXN], k[MAXN], pl[MAXN], pcl[MAXN], pnl[MAXN], pcnl[MAXN];
  for (int iz = 0; iz < 5; iz++) {
    char path[256];
    snprintf(path, sizeof path, DATA "nu_pkrefv3_z%d_pk.dat", iz + 1);
    int n = read_pk(path, kh, p);
    snprintf(path, sizeof path, DATA "nu_pkrefv3_z%d_pk_cb.dat", iz + 1);
    int nc = read_pk(path, kh, pc);
    CHECK(n == nc && n > 10, "nu linear files: %d and %d rows", n, nc);
    if (n != nc || n <= 10) continue;
    for (int i = 0; i < n; i++) {
      k[i] = kh[i] * H;
      pl[i] = p[i] / (H * H * H);
      pcl[i] = pc[i] / (H * H * H);
    }
    int st = hmcode_pk_nl(&hm, zs[iz], n, k, pl, pcl, pnl, pcnl, NULL, &err);
    CHECK(st == VF_OK, "hmcode_pk_nl: %s", err.msg);
    if (st != VF_OK) continue;
    for (int i = 0; i < n; i++) {
      pnl[i] *= H * H * H;
      pcnl[i] *= H * H * H;
    }
    snprintf(path, sizeof path, DATA "nu_%s_pkrefv3_z%d_pk_nl.dat", names[version], iz + 1);
    report("P_nu", version, "CLASS", zs[iz], n, kh, pnl, path, tol_rms, tol_max);
    snprintf(path, sizeof path, DATA "nu_%s_pkrefv3_z%d_pk_cb_nl.dat", names[version], iz + 1);
    report("P_cb", version, "CLASS", zs[iz], n, kh, pcnl, path, tol_rms, tol_max);
  }
  hmcode_free(&hm);
}

/* CLASS's HMcode-2016 dark-energy factor (its external/HMcode/hmcode.c, hmcode_growint): g of the
 * growth-index approximation, ln g(a) = -int_a^1 Omega_m(a')^gamma da'/a' with gamma = 0.55 +
 * 0.05 (1 + w0) (w0 > -1) or 0.55 + 0.02 (1 + w0) (w0 < -1), for the cosmology and for w = -1, at
 * z = 10, [g_w / g_LCDM]^1.5. Written here from that description to show that it alone makes the
 * difference between CLASS and us (and CAMB), which take g_w from the growth equation. */
struct growint_ctx {
  const struct hmcode_cosmo *co;
  double w0, wa, gamma;
};
static int growint_integrand(double a, void *params, double *fx, vf_err *err) {
  (void)err;
  const struct growint_ctx *c = params;
  double X = pow(a, -3 * (1 + c->w0 + c->wa)) * exp(-3 * c->wa * (1 - a));
  double m = c->co->Omega_m / (a * a * a);
  *fx = -pow(m / (m + c->co->Omega_k / (a * a) + c->co->Omega_de * X), c->gamma) / a;
  return VF_OK;
}
static double growint(const struct hmcode_cosmo *co, double w0, double wa, double a) {
  struct growint_ctx c = {co, w0, wa, w0 == -1 ? 0.55 : 0.55 + (w0 < -1 ? 0.02 : 0.05) * (1 + w0)};
  double r = 0;
  vf_err err;
  CHECK(quad_adaptive(growint_integrand, &c, a, 1.0, 0, 1e-12, 0, &r, NULL, &err) == VF_OK,
        "growint: %s", err.msg);
  return exp(r);
}
static double class_dolag_2016(const struct hmcode_cosmo *co) {
  const double a10 = 1.0 / 11.0;
  return pow(growint(co, co->w0, co->wa, a10) / growint(co, -1, 0, a10), 1.5);
}

/* Cosmologies the code was not tuned on, CLASS v3.3.4 at default precision with
 * perturbations_sampling_stepsize = 0.01 (which removes CLASS's own time-interpolation error of
 * P_nl, the reference README): w_ = w0 = -0.9, wa = -0.2 fluid dark energy, h = 0.70, omega_b =
 * 0.0225, omega_cdm = 0.115, n_s = 0.97 (w_hmcode2020.ini); nu15_ = one 0.15 eV neutrino, h = 0.64,
 * omega_b = 0.022, omega_cdm = 0.135, n_s = 0.94 (nu15_hmcode2020.ini); hmcode_version per method,
 * log10T_heat_hmcode = 7.7. */
static void run_other(const char *name, struct hmcode_cosmo co, double log10T, int version,
                      int class_factor, double tol_rms, double tol_max) {
  struct hmcode_params par = {.version = version, .log10_T_heat = log10T};
  hmcode_feedback_params(HMCODE_FB_EMU_DMONLY, &par.eta_0, &par.c_min);
  struct hmcode hm;
  vf_err err;
  if (hmcode_init(&co, &par, NULL, &hm, &err) != VF_OK) {
    CHECK(0, "hmcode_init: %s", err.msg);
    return;
  }
  if (class_factor) {
    double f = class_dolag_2016(&co);
    printf("HMcode-2016 dark-energy factor of the concentrations: ours %.6f, CLASS's %.6f\n",
           hm.dolag_2016, f);
    hm.dolag_2016 = f;
  }
  const double h = co.h, h3 = h * h * h;
  static double kh[MAXN], p[MAXN], pc[MAXN], k[MAXN], pl[MAXN], pcl[MAXN], pnl[MAXN], pcnl[MAXN];
  for (int iz = 0; iz < 5; iz++) {
    char path[256];
    snprintf(path, sizeof path, DATA "%s_z%d_pk.dat", name, iz + 1);
    int n = read_pk(path, kh, p), has_cb = co.Omega_nu > 0;
    if (has_cb) {
      snprintf(path, sizeof path, DATA "%s_z%d_pk_cb.dat", name, iz + 1);
      CHECK(read_pk(path, kh, pc) == n, "%s: rows", path);
    }
    for (int i = 0; i < n; i++) {
      k[i] = kh[i] * h;
      pl[i] = p[i] / h3;
      pcl[i] = pc[i] / h3;
    }
    int st = hmcode_pk_nl(&hm, zs[iz], n, k, pl, has_cb ? pcl : NULL, pnl, has_cb ? pcnl : NULL,
                          NULL, &err);
    CHECK(st == VF_OK, "hmcode_pk_nl: %s", err.msg);
    if (st != VF_OK) continue;
    for (int i = 0; i < n; i++) {
      pnl[i] *= h3;
      pcnl[i] *= h3;
    }
    snprintf(path, sizeof path, DATA "%s_%s_z%d_pk_nl.dat", name, names[version], iz + 1);
    report(name, version, "CLASS", zs[iz], n, kh, pnl, path, tol_rms, tol_max);
    if (has_cb) {
      snprintf(path, sizeof path, DATA "%s_%s_z%d_pk_cb_nl.dat", name, names[version], iz + 1);
      report("cb", version, "CLASS", zs[iz], n, kh, pcnl, path, tol_rms, tol_max);
    }
  }
  hmcode_free(&hm);
}

/* Our P_nl from a code's own linear P against that code's P_nl: camb = NULL is CLASS's LCDM
 * (lcdm_nl_pkrefv3_*), otherwise CAMB's files camb_<camb>_{linear,<method>}_pk_z<z>.dat for the
 * cosmology co ("nl": the LCDM above, "w": the w0-wa one of run_other). class_factor puts CLASS's
 * HMcode-2016 dark-energy factor in place of ours, and the check is then that this departs from
 * CAMB by more than tol_max at some z (CLASS's approximation is not the authors' code). */
static void run_method(const char *camb, struct hmcode_cosmo co, int version, int class_factor,
                       double tol_rms, double tol_max) {
  struct hmcode_params par = {.version = version, .log10_T_heat = camb && !strcmp(camb, "w") ? 7.7 : 8.0};
  hmcode_feedback_params(HMCODE_FB_EMU_DMONLY, &par.eta_0, &par.c_min);
  struct hmcode hm;
  vf_err err;
  if (hmcode_init(&co, &par, NULL, &hm, &err) != VF_OK) {
    CHECK(0, "hmcode_init: %s", err.msg);
    return;
  }
  if (class_factor) hm.dolag_2016 = class_dolag_2016(&co);
  const double h3 = co.h * co.h * co.h;
  static double kh[MAXN], p[MAXN], k[MAXN], pl[MAXN], pnl[MAXN], kr[MAXN], pr[MAXN];
  double worst = 0;
  for (int iz = 0; iz < 5; iz++) {
    char path[256];
    if (camb) snprintf(path, sizeof path, DATA "camb_%s_linear_pk_z%s.dat", camb, zcamb[iz]);
    else snprintf(path, sizeof path, DATA "lcdm_nl_pkrefv3_z%d_pk.dat", iz + 1);
    int n = read_pk(path, kh, p);
    CHECK(n > 10, "%s: no rows", path);
    for (int i = 0; i < n; i++) {
      k[i] = kh[i] * co.h;
      pl[i] = p[i] / h3;
    }
    struct hmcode_info info;
    int st = hmcode_pk_nl(&hm, zs[iz], n, k, pl, NULL, pnl, NULL, &info, &err);
    CHECK(st == VF_OK, "hmcode_pk_nl: %s", err.msg);
    if (st != VF_OK) continue;
    for (int i = 0; i < n; i++) pnl[i] *= h3;
    if (camb)
      snprintf(path, sizeof path, DATA "camb_%s_%s_pk_z%s.dat", camb, names[version], zcamb[iz]);
    else snprintf(path, sizeof path, DATA "lcdm_nl_%s_pkrefv3_z%d_pk_nl.dat", names[version], iz + 1);
    int nr = read_pk(path, kr, pr);
    CHECK(nr > 10, "%s: no rows", path);
    double rms, max, kmax = 0;
    compare(n, kh, pnl, nr, kr, pr, &rms, &max, &kmax);
    const char *code = camb ? (strcmp(camb, "w") ? "CAMB" : "CAMB w") : "CLASS";
    printf("%-13s%s vs %-6s k >= %g, z = %-3g: rms %.4f %%, max %.4f %% at k = %.4g h/Mpc (sigma8 "
           "%.4f, n_eff %.4f, delta_c %.5f, Delta_v %.2f)\n", names[version],
           class_factor ? " (CLASS's DE factor)" : "", code, k_lo, zs[iz], rms, max, kmax,
           info.sigma8, info.n_eff, info.delta_c, info.Delta_v);
    worst = fmax(worst, max);
    if (!class_factor)
      CHECK(rms <= tol_rms && max <= tol_max, "%s vs %s at z = %g: rms %.4f %% (<= %g), max %.4f %% "
            "(<= %g)", names[version], code, zs[iz], rms, tol_rms, max, tol_max);
  }
  if (class_factor)
    CHECK(worst > tol_max, "%s with CLASS's dark-energy factor is within %g %% of %s (worst %.4f %%): "
          "the departure this test documents is gone", names[version], tol_max, camb ? "CAMB" : "CLASS",
          worst);
  hmcode_free(&hm);
}

static void test_sici(void) {
  /* Abramowitz & Stegun table 5.1 */
  double si, ci;
  hm_sici(1.0, &si, &ci);
  CHECK_REL(si, 0.946083070367183, 1e-13, "Si(1)");
  CHECK_REL(ci, 0.337403922900968, 1e-13, "Ci(1)");
  hm_sici(5.0, &si, &ci);
  CHECK_REL(si, 1.549931244944674, 1e-13, "Si(5)");
  CHECK_REL(ci, -0.190029749656644, 1e-12, "Ci(5)");
  hm_sici(20.0, &si, &ci);
  CHECK_REL(si, 1.548241701043440, 1e-13, "Si(20)");
  CHECK_REL(ci, 0.044419820845353, 1e-12, "Ci(20)");
}

/* the NFW window against the direct transform of the truncated profile, rho ~ 1/(x (1+x)^2) */
struct nfw_ctx {
  double krs;
};
static int nfw_integrand(double x, void *params, double *fx, vf_err *err) {
  (void)err;
  const struct nfw_ctx *c = params;
  double kx = c->krs * x;
  *fx = x * x / (x * (1 + x) * (1 + x)) * (kx < 1e-8 ? 1.0 : sin(kx) / kx);
  return VF_OK;
}
static void test_nfw(void) {
  const double cs[] = {3, 10}, krss[] = {1e-4, 0.3, 2.0, 15.0};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 4; j++) {
      struct nfw_ctx ctx = {krss[j]};
      double num, abserr;
      vf_err err;
      int st = quad_adaptive(nfw_integrand, &ctx, 0, cs[i], 0, 1e-12, 0, &num, &abserr, &err);
      CHECK(st == VF_OK, "quad: %s", err.msg);
      num /= log(1 + cs[i]) - cs[i] / (1 + cs[i]);
      char what[64];
      snprintf(what, sizeof what, "NFW window c = %g, k r_s = %g", cs[i], krss[j]);
      CHECK_ABS(hm_nfw_window(krss[j], cs[i]), num, 1e-11, what);
    }
}

/* Sheth-Tormen holds all the mass: int f dnu = 1 (A = 0.3222 is that normalisation to 4 digits) */
static void test_mass_function(void) {
  double s = 0;
  /* nu = t^2 removes the nu^-0.6 of the integrand at 0: f dnu = 2 t f(t^2) dt */
  const int n = 200000;
  for (int i = 0; i < n; i++) {
    double t = (i + 0.5) * 4.0 / n;
    s += 2 * t * hm_sheth_tormen(t * t) * 4.0 / n;
  }
  CHECK_ABS(s, 1.0, 2e-4, "int f_ST dnu");
}

/* Limits. EdS (Omega_m = 1): g = G = a exactly, so the fits of Mead 2017 reduce to delta_c =
 * 1.686 (1 + p20) and Delta_v = 18 pi^2. Large scales: P_nl -> P_lin (the halo terms vanish as k^4
 * or k^2 and the 2-halo damping as k^n_d), and the feedback response -> 1 (the paper's and CAMB's). */
static void test_limits(void) {
  static double kh[MAXN], p[MAXN], k[MAXN], pl[MAXN], pnl[MAXN], pfb[MAXN];
  int n = read_pk(DATA "lcdm_nl_pkrefv3_z1_pk.dat", kh, p);
  for (int i = 0; i < n; i++) {
    k[i] = kh[i] * H;
    pl[i] = p[i] / (H * H * H);
  }
  vf_err err;
  struct hmcode hm;
  struct hmcode_info info;
  struct hmcode_cosmo eds = lcdm(0);
  eds.Omega_cdm = 1 - eds.Omega_b;
  eds.Omega_m = 1;
  eds.Omega_de = 0;
  struct hmcode_params par = {.version = HMCODE_2020, .log10_T_heat = 7.8};
  CHECK(hmcode_init(&eds, &par, NULL, &hm, &err) == VF_OK, "init EdS: %s", err.msg);
  CHECK(hmcode_pk_nl(&hm, 1.0, n, k, pl, NULL, pnl, NULL, &info, &err) == VF_OK, "EdS: %s", err.msg);
  CHECK_REL(info.delta_c, 0.15 * pow(12 * VF_PI, 2.0 / 3.0) * 1.0001, 1e-7, "EdS delta_c");
  CHECK_REL(info.Delta_v, 18 * VF_PI * VF_PI, 1e-6, "EdS Delta_v");
  hmcode_free(&hm);

  struct hmcode_cosmo co = lcdm(0);
  for (int v = 0; v < 3; v++) {
    par = (struct hmcode_params){.version = v, .eta_0 = 0.603, .c_min = 3.13, .log10_T_heat = 8.0};
    CHECK(hmcode_init(&co, &par, NULL, &hm, &err) == VF_OK, "init: %s", err.msg);
    CHECK(hmcode_pk_nl(&hm, 0.0, n, k, pl, NULL, pnl, NULL, &info, &err) == VF_OK, "%s", err.msg);
    /* the two-halo fraction: 1 on large scales, 1 - f_d far beyond the damping scale */
    double kk[2] = {1e-5, 1e3}, T[2];
    hmcode_two_halo_fraction(&hm, &info, 2, kk, T);
    CHECK_ABS(T[0], 1.0, 1e-7, "two-halo fraction at k = 1e-5 / Mpc");
    CHECK_REL(T[1], 1.0 - info.f_d, 1e-6, "two-halo fraction at k = 1e3 / Mpc");
    double worst = 0;
    for (int i = 0; i < n && kh[i] <= 1e-3; i++) worst = fmax(worst, fabs(pnl[i] / pl[i] - 1));
    printf("%s: max |P_nl/P_lin - 1| for k <= 1e-3 h/Mpc, z = 0: %.2e\n", names[v], worst);
    CHECK(worst < (v == HMCODE_2016 ? 2e-5 : 1e-6), "%s: P_nl/P_lin - 1 = %g at k <= 1e-3 h/Mpc",
          names[v], worst);
    if (v == HMCODE_2020) memcpy(pfb, pnl, n * sizeof *pnl);
    if (v == HMCODE_2020_FEEDBACK) {
      double r = 0;
      for (int i = 0; i < n && kh[i] <= 1e-2; i++) r = fmax(r, fabs(pnl[i] / pfb[i] - 1));
      printf("feedback response: max |P_fb/P_2020 - 1| for k <= 0.01 h/Mpc: %.2e\n", r);
      CHECK(r < 1e-5, "feedback response - 1 = %g at k <= 0.01 h/Mpc", r);
    }
    hmcode_free(&hm);
  }
}

/* Bad input is an error naming what is wrong, never a silent result. */
static void test_errors(void) {
  vf_err err;
  enum hmcode_version v;
  enum hmcode_feedback fb;
  CHECK(hmcode_version_from_name("2020_baryonic_feedback", &v, &err) == VF_OK &&
            v == HMCODE_2020_FEEDBACK, "version name");
  CHECK(hmcode_version_from_name("2019", &v, &err) != VF_OK && strstr(err.msg, "2019"),
        "unknown version: %s", err.msg);
  CHECK(hmcode_feedback_from_name("owls_agn", &fb, &err) == VF_OK && fb == HMCODE_FB_OWLS_AGN,
        "feedback name");
  CHECK(hmcode_feedback_from_name("agn", &fb, &err) != VF_OK, "unknown feedback model");
  double eta0, cmin;
  hmcode_feedback_params(HMCODE_FB_OWLS_AGN, &eta0, &cmin);
  CHECK(eta0 == 0.76 && cmin == 2.32, "owls_agn: eta_0 = %g, c_min = %g", eta0, cmin);

  struct hmcode_cosmo co = lcdm(0.001);
  struct hmcode_params par = {.version = HMCODE_2020};
  struct hmcode hm;
  co.Omega_m = 0.5; /* not the sum of its parts */
  CHECK(hmcode_init(&co, &par, NULL, &hm, &err) != VF_OK && strstr(err.msg, "Omega_m"),
        "inconsistent Omega_m: %s", err.msg);
  co = lcdm(0.001);
  CHECK(hmcode_init(&co, &par, NULL, &hm, &err) == VF_OK, "init: %s", err.msg);
  static double kh[MAXN], p[MAXN], k[MAXN], pl[MAXN], out[MAXN];
  int n = read_pk(DATA "lcdm_nl_pkrefv3_z1_pk.dat", kh, p);
  for (int i = 0; i < n; i++) {
    k[i] = kh[i] * H;
    pl[i] = p[i] / (H * H * H);
  }
  CHECK(hmcode_pk_nl(&hm, 0, n, k, pl, NULL, out, NULL, NULL, &err) != VF_OK &&
            strstr(err.msg, "pk_cb_lin"), "neutrinos without P_cb: %s", err.msg);
  pl[n / 2] = -1;
  CHECK(hmcode_pk_nl(&hm, 0, n, k, pl, pl, out, NULL, NULL, &err) != VF_OK &&
            strstr(err.msg, "positive"), "negative P: %s", err.msg);
  pl[n / 2] = p[n / 2] / (H * H * H);
  double t = k[3];
  k[3] = k[2];
  CHECK(hmcode_pk_nl(&hm, 0, n, k, pl, pl, out, NULL, NULL, &err) != VF_OK &&
            strstr(err.msg, "increase"), "k not increasing: %s", err.msg);
  k[3] = t;
  hmcode_free(&hm);
}

/* The vector field as all the dark matter at 1e-24 eV (vfdm.ini's model): HMcode's input of a C_l
 * run (the P(k) and CMB modes merged, test/data/hmcode/vfdm_m24_cl_modes_z0_pk.dat, its header says
 * how it was made). Its P beyond the Jeans scale oscillates below the modes' spacing, and two nodes
 * 1e-3 apart in ln k with a factor 5 between them made the spline of ln P put e^34 times the power
 * between the next ones: sigma_8 = 12.9 and P_nl = NaN (HMcode's sigma(R) > delta_c then). Limited
 * (spline_limit1), sigma_8 is the mPk-only run's (the spectra stage's, on its 140 modes: 0.814757)
 * and a direct sum on the nodes' ln P, linear between them (0.81474), and for 2020 the field has no
 * collapsed halo at z = 0 (sigma < delta_c at M = 100 Msun/h): the linear P comes back. 2016's
 * delta_c fit is lower (1.58 against 1.68) and finds a scale: its P_nl stays a finite spectrum. */
static void test_light_field(void) {
  static double k[MAXN], pl[MAXN], pnl[MAXN];
  int n = read_pk(DATA "vfdm_m24_cl_modes_z0_pk.dat", k, pl);
  CHECK(n == 429, "read %d wavenumbers", n);
  struct hmcode_cosmo co = {.h = H, .Omega_b = 0.02237 / (H * H), .Omega_cdm = 0.264470, .w0 = -1, .wa = 0,
                            .n_s = 0.9649, .T_cmb = 2.7255};
  co.Omega_m = co.Omega_b + co.Omega_cdm;
  co.Omega_de = 1 - co.Omega_m;
  /* sigma_8 directly: Simpson on ln k, ln P linear between the nodes, to the last node */
  double R = 8.0 / H, s2 = 0;
  const int m = 200000;
  int j = 0;
  for (int i = 0; i <= m; i++) {
    double x = log(k[0]) + (log(k[n - 1]) - log(k[0])) * i / m, kk = exp(x);
    while (j < n - 2 && log(k[j + 1]) < x) j++;
    double u = (x - log(k[j])) / (log(k[j + 1]) - log(k[j])), p = exp((1 - u) * log(pl[j]) + u * log(pl[j + 1]));
    double y = kk * R, W = y < 1e-3 ? 1 - y * y / 10 : 3 * (sin(y) - y * cos(y)) / (y * y * y);
    s2 += (i == 0 || i == m ? 1 : i % 2 ? 4 : 2) * kk * kk * kk * p * W * W / (2 * VF_PI * VF_PI);
  }
  double sigma8_direct = sqrt(s2 * (log(k[n - 1]) - log(k[0])) / m / 3);
  for (int v = 0; v < 3; v++) {
    struct hmcode_params par = {.version = v, .eta_0 = 0.603, .c_min = 3.13, .log10_T_heat = 7.8};
    struct hmcode hm;
    struct hmcode_info info;
    vf_err err;
    CHECK(hmcode_init(&co, &par, NULL, &hm, &err) == VF_OK, "init: %s", err.msg);
    CHECK(hmcode_pk_nl(&hm, 0.0, n, k, pl, NULL, pnl, NULL, &info, &err) == VF_OK, "%s: %s", names[v], err.msg);
    printf("%s, 1e-24 eV field, C_l run's modes: sigma_8 = %.6f (direct %.6f, the mPk run's 0.814757), has_scale %d\n",
           names[v], info.sigma8, sigma8_direct, info.has_scale);
    CHECK_REL(info.sigma8, 0.814757, 2e-5, "sigma_8 against the mPk-only run's");
    CHECK_REL(info.sigma8, sigma8_direct, 1e-4, "sigma_8 against the direct sum");
    double worst = 0;
    if (v == HMCODE_2016) { /* its delta_c fit (1.58 here) is below sigma at the smallest halo */
      for (int i = 0; i < n; i++) worst = fmax(worst, pnl[i] / pl[i]);
      printf("  hmcode2016: R_nl = %.3g Mpc, max P_nl/P_lin = %.3g (the one-halo term on a cut-off spectrum)\n",
             info.R_nl, worst);
      CHECK(info.has_scale == 1 && isfinite(worst), "hmcode2016: has_scale %d, max P_nl/P_lin %g", info.has_scale,
            worst);
      hmcode_free(&hm);
      continue;
    }
    CHECK(info.has_scale == 0 && isnan(info.R_nl), "%s: a non-linear scale (R_nl = %g Mpc) for a field with no collapsed halo",
          names[v], info.R_nl);
    for (int i = 0; i < n; i++) worst = fmax(worst, fabs(pnl[i] / pl[i] - 1));
    CHECK(worst < 1e-12, "%s without a non-linear scale: |P_nl/P_lin - 1| = %g", names[v], worst);
    double kk[2] = {1e-3, 10}, T[2];
    hmcode_two_halo_fraction(&hm, &info, 2, kk, T);
    CHECK(T[0] == 1 && T[1] == 1, "two-halo fraction without a scale: %g, %g", T[0], T[1]);
    hmcode_free(&hm);
  }
}

int main(void) {
  test_sici();
  test_errors();
  test_nfw();
  test_mass_function();
  test_limits();
  test_light_field();
  struct hmcode_cosmo lc = lcdm(0);
  run_method(NULL, lc, HMCODE_2016, 0, 0.05, 0.15);
  run_method(NULL, lc, HMCODE_2020, 0, 0.05, 0.15);
  /* CLASS leaves the one-halo terms of the feedback response undamped (as the reference set's
   * README found), so its P is 0.7 % low at k = 1e-3
   * h/Mpc, where the paper's and CAMB's response is 1; from k = 1 h/Mpc on the damping factor
   * differs from 1 by < 2e-5 and the two must agree. CAMB is the full-range reference below. */
  k_lo = 1.0;
  run_method(NULL, lc, HMCODE_2020_FEEDBACK, 0, 0.05, 0.15);
  k_lo = 1e-3;
  for (int v = 0; v < 3; v++) run_method("nl", lc, v, 0, 0.05, 0.1);
  run_nu(HMCODE_2020, 0.05, 0.15);
  run_nu(HMCODE_2016, 0.05, 0.15);

  struct hmcode_cosmo w = {.h = 0.70, .Omega_b = 0.0225 / 0.49, .Omega_cdm = 0.115 / 0.49,
                           .w0 = -0.9, .wa = -0.2, .n_s = 0.97, .T_cmb = 2.7255};
  w.Omega_m = w.Omega_b + w.Omega_cdm;
  w.Omega_de = 1 - w.Omega_m;
  /* Against CAMB (its HMcode is the authors' own), fed CAMB's linear P of the same cosmology with
   * PPF dark energy: 2016 0.069 % max (z = 0.5), 2020 0.088 % (z = 0), with feedback 0.088 %. */
  for (int v = 0; v < 3; v++) run_method("w", w, v, 0, 0.05, 0.1);
  /* CLASS departs from the paper and CAMB here. Its HMcode-2016 takes g_w(z = 10) of the factor
   * [g_w / g_LCDM]^1.5 of the concentrations from the growth-index approximation (Omega_m^0.555
   * for this w0, wa ignored), we and CAMB from the growth equation: 1.0190 against 1.0161. With
   * CLASS's factor in place of ours we agree with CLASS to 0.039 % max (run_other below) and miss
   * CAMB by 0.152 % (z = 0, k = 9.9 h/Mpc); with ours, 0.069 % from CAMB and 0.188 % from CLASS
   * (k = 8 h/Mpc, measured once, not run here). The files alone say the same: CLASS's P_nl/P_lin is
   * 0.154 % from CAMB's at k = 8 h/Mpc (z = 0), where in LCDM the two agree to 0.050 %. */
  run_method("w", w, HMCODE_2016, 1, 0.05, 0.1);
  run_other("w", w, 7.7, HMCODE_2020, 0, 0.05, 0.15);
  run_other("w", w, 7.7, HMCODE_2016, 1, 0.05, 0.15);
  k_lo = 1.0; /* CLASS's undamped response below (see above) */
  run_other("w", w, 7.7, HMCODE_2020_FEEDBACK, 0, 0.05, 0.15);
  k_lo = 1e-3;
  /* Omega_nu = omega_nu / h^2 with CLASS's omega_nu = m / 93.14 eV */
  struct hmcode_cosmo nu15 = {.h = 0.64, .Omega_b = 0.022 / 0.4096, .Omega_cdm = 0.135 / 0.4096,
                              .Omega_nu = 0.15 / 93.14 / 0.4096, .w0 = -1, .n_s = 0.94,
                              .T_cmb = 2.7255};
  nu15.Omega_m = nu15.Omega_b + nu15.Omega_cdm + nu15.Omega_nu;
  nu15.Omega_de = 1 - nu15.Omega_m;
  run_other("nu15", nu15, 7.7, HMCODE_2020, 0, 0.05, 0.15);
  run_other("nu15", nu15, 7.7, HMCODE_2016, 0, 0.05, 0.15);
  k_lo = 1.0; /* CLASS's undamped response below (see above) */
  /* nu15s_: the same input with perturbations_sampling_stepsize = 0.003 (at 0.01 CLASS's own spline
   * of P_nl in time still moves it by 0.03 % at z = 2, near the kink where f_* reaches Omega_b /
   * Omega_m) */
  run_other("nu15s", nu15, 7.7, HMCODE_2020_FEEDBACK, 0, 0.05, 0.15);
  run_nu(HMCODE_2020_FEEDBACK, 0.05, 0.15);
  k_lo = 1e-3;
  TEST_END();
}
