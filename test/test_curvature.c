/* Spatial curvature (issue 27) against CLASS v3.3.4: Omega_k = -0.01 (closed) and +0.01 (open), the
 * reference cosmology otherwise. References made here with CLASS's pk_ref_v3.pre
 * (test/data/curv_{m,p}_pk.ini, whose comments say how): the background (thinned) and 100 theta_s
 * (CLASS's thermodynamics_verbose = 1 report of the same input: 1.054899 closed, 1.026147 open).
 * and P(k) at z = 0 and 2 (our default precision; the 0.05 % rms / 0.15 % max for k <= 10 h/Mpc),
 * also with a 0.06 eV neutrino (+0.01), PPF w0 = -0.8, wa = -0.6 (-0.01) and a w0 = -0.9, cs2 = 1 fluid (+0.01),
 * and halofit's P_nl (+0.01); the C_l (tCl, pCl, lCl, lensed) against CLASS run at cl_ref.pre (the closed one with
 * one setting changed, as its files' headers say: test/data/curv_{m,p}_cl.ini), and a closed universe past the
 * equator (-0.25) against CLASS's default.
 * Then the limit Omega_k -> 0 from both sides (background; C_l; P(k) for Lambda-CDM, the scalar field and
 * the vector field without its shear), the budget rule and the errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "chain.h"
#include "constants.h"
#include "hmcode.h"
#include "spline.h"
#include "pk_table.h"
#include "testlib.h"
#include "cl_table.h"

/* the reference cosmology (chain.h) with omega_cdm = 0.12 and `extra`, which may set N_ur (beside a
 * massive neutrino) or omega_cdm (beside a field) itself */
static int run(const char *extra, struct cosmology *c, vf_err *err) {
  char text[4096], base[1024];
  snprintf(base, sizeof base, "%s", CHAIN_COSMOLOGY);
  char *nur = strstr(base, "N_ur = 3.046\n");
  if (strstr(extra, "N_ur") != NULL && nur != NULL) memmove(nur, nur + 13, strlen(nur + 13) + 1);
  snprintf(text, sizeof text, "%s%s%s", base, strstr(extra, "omega_cdm") ? "" : "omega_cdm = 0.12\n", extra);
  return chain_compute_own(text, NULL, c, err);
}

/* ---- P(k) against CLASS pk_ref_v3 (compare_pk.py's measure, as test_fld.c) ---- */

/* extra: the species beside curvature (massive neutrinos, dark energy), as in test/data/<name>.ini */
static void against_class_pk(double Omega_k, const char *extra, const char *name, const char *root, const char *suffix) {
  vf_err err;
  struct cosmology c;
  char text[1024];
  snprintf(text, sizeof text, "Omega_k = %g\n%soutput = mPk\nz_pk = 0, 2\nP_k_max_h/Mpc = 10\n", Omega_k, extra);
  int status = run(text, &c, &err);
  CHECK(status == VF_OK, "Omega_k = %g P(k): %s", Omega_k, err.msg);
  if (status != VF_OK) return chain_free(&c);
  CHECK(spectra_write(&c.sp, &c.pt, &c.ba, root, 1, 0, &err) == VF_OK, "write: %s", err.msg);
  CHECK(nonlinear_write(&c.nl, &c.pt, root, 1, &err) == VF_OK, "write: %s", err.msg);
  static struct pk_table ours, ref;
  for (int iz = 1; iz <= 2; iz++) {
    char path[512], ref_path[512];
    snprintf(path, sizeof path, "%sz%d_%s.dat", root, iz, suffix);
    snprintf(ref_path, sizeof ref_path, "test/data/%s_z%d_%s.dat", name, iz, suffix);
    if (!pk_table_load(path, 1, &ours) || !pk_table_load(ref_path, 1, &ref)) {
      CHECK(0, "cannot read %s or %s", path, ref_path);
      continue;
    }
    double rms, worst;
    pk_table_compare(&ours, &ref, &rms, &worst);
    printf("%s: %s z = %d against CLASS pk_ref_v3: rms %.4f %%, largest %.4f %% (issue: 0.05 %%, 0.15 %%)\n", name,
           suffix, iz == 1 ? 0 : 2, 100 * rms, 100 * worst);
    CHECK(rms <= 5e-4 && worst <= 1.5e-3, "Omega_k = %g z%d: rms %.4f %%, largest %.4f %%", Omega_k, iz, 100 * rms,
          100 * worst);
  }
  /* the lowest mode: open, k^2 = q^2 - K > -K; closed, nu = 3 (k^2 = 8 K) */
  double k_low = Omega_k < 0 ? sqrt(8. * c.ba.K) : 1.01 * sqrt(-c.ba.K);
  CHECK(c.pt.k[0] >= k_low * (1 - 1e-12), "first mode k = %g below %g", c.pt.k[0], k_low);
  chain_free(&c);
}

/* ---- C_l against CLASS at cl_ref.pre (test/gen_class_cl_ref.py; the headers say how each was run) ---- */

#define L_TOP 2500
#define CL "output = tCl, pCl, lCl\nlensing = yes\nl_max_scalars = 2500\n"

/* test_cl.c's tolerances: TT, EE, phiphi 0.1 % rms / 0.3 % max, TE 0.3 % of sqrt(TT EE), BB 0.5 / 2 % */
static void against_class_cl(double Omega_k, const char *name) {
  static struct cl_table u, le;
  char pu[256], pl[256];
  snprintf(pu, sizeof pu, "test/data/%s_cl_unlensed.dat", name);
  snprintf(pl, sizeof pl, "test/data/%s_cl_lensed.dat", name);
  if (!cl_table_load_complete(pu, &u, 2, L_TOP) || !cl_table_load_complete(pl, &le, 2, L_TOP)) {
    CHECK(0, "cannot read %s or %s", pu, pl);
    return;
  }
  vf_err err;
  struct cosmology c;
  char text[256], label[64];
  snprintf(text, sizeof text, "Omega_k = %g\n" CL, Omega_k);
  snprintf(label, sizeof label, "Omega_k = %+g", Omega_k);
  int status = run(text, &c, &err);
  CHECK(status == VF_OK, "%s C_l: %s", label, err.msg);
  if (status == VF_OK) {
    printf("%s: C_l against %s, %s (their headers say how they were made)\n", label, pu, pl);
    cl_stat_check(label, "unlensed TT", cl_table_compare(c.hr.cl[CL_TT], &u, 1, 2, L_TOP, 0, 0), 1e-3, 3e-3);
    cl_stat_check(label, "unlensed EE", cl_table_compare(c.hr.cl[CL_EE], &u, 2, 2, L_TOP, 0, 0), 1e-3, 3e-3);
    cl_stat_check(label, "unlensed TE / sqrt(TT EE)", cl_table_compare(c.hr.cl[CL_TE], &u, 3, 2, L_TOP, 1, 2), 3e-3,
                  3e-3);
    cl_stat_check(label, "phiphi", cl_table_compare(c.hr.cl[CL_PP], &u, 4, 2, L_TOP, 0, 0), 1e-3, 3e-3);
    cl_stat_check(label, "lensed TT", cl_table_compare(c.le.tt, &le, 1, 2, L_TOP, 0, 0), 1e-3, 3e-3);
    cl_stat_check(label, "lensed EE", cl_table_compare(c.le.ee, &le, 2, 2, L_TOP, 0, 0), 1e-3, 3e-3);
    cl_stat_check(label, "lensed TE / sqrt(TT EE)", cl_table_compare(c.le.te, &le, 3, 2, L_TOP, 1, 2), 3e-3,
                  3e-3);
    cl_stat_check(label, "lensed BB", cl_table_compare(c.le.bb, &le, 4, 2, L_TOP, 0, 0), 5e-3, 2e-2);
  }
  chain_free(&c);
  /* CLASS's run stops phi phi at l_max + its delta_l_max = 1000 (ours: 1500), which leaves its lensed BB short
   * by 1.7 % at l = 2500 (+0.01): with CLASS's 1000 ours is CLASS's like for like */
  snprintf(text, sizeof text, "Omega_k = %g\n" CL "delta_l_max = 1000\n", Omega_k);
  status = run(text, &c, &err);
  CHECK(status == VF_OK, "%s C_l with delta_l_max = 1000: %s", label, err.msg);
  if (status == VF_OK)
    cl_stat_check(label, "lensed BB, CLASS's delta_l_max", cl_table_compare(c.le.bb, &le, 4, 2, L_TOP, 0, 0), 1e-3,
                  3e-3);
  chain_free(&c);
}

/* ---- a closed universe past the equator: Omega_k = -0.25, sqrt(K) tau_0 = 1.70 (every nu an integer) ---- */

/* Against CLASS at its default precision (test/data/curv_m25_cl.ini, 1.3 CPU min), unlensed TT, EE for l >= 10:
 * CLASS's default is the coarser here (at l < 10 it differs from ours by up to 1 %, alternating from one l to the
 * next, where finer sampling moves ours by < 6e-4; its phi phi is rough by 0.5 - 1.7 % across every 100 multipoles,
 * ours by < 3e-4: doc/curvature.md), so the bounds are loose: they catch a wrong
 * geometry (the peaks' positions), not CLASS's sampling. The lensed run itself is the regression: with the flat
 * k reach the C_l it takes beyond l_max_scalars went negative (an error). */
static void past_the_equator(void) {
  static struct cl_table u, le;
  if (!cl_table_load_complete("test/data/curv_m25_cl_unlensed.dat", &u, 2, L_TOP) ||
      !cl_table_load_complete("test/data/curv_m25_cl_lensed.dat", &le, 2, L_TOP)) {
    CHECK(0, "cannot read test/data/curv_m25_cl_*.dat");
    return;
  }
  vf_err err;
  struct cosmology c;
  int status = run("Omega_k = -0.25\n" CL, &c, &err);
  CHECK(status == VF_OK, "Omega_k = -0.25 lensed C_l: %s", err.msg);
  if (status == VF_OK) {
    printf("Omega_k = -0.25 (past the equator): C_l against CLASS's default precision, 10 <= l <= %d\n", L_TOP);
    cl_stat_check("Omega_k = -0.25", "unlensed TT", cl_table_compare(c.hr.cl[CL_TT], &u, 1, 10, L_TOP, 0, 0), 1.5e-3,
                  1e-2);
    cl_stat_check("Omega_k = -0.25", "unlensed EE", cl_table_compare(c.hr.cl[CL_EE], &u, 2, 10, L_TOP, 0, 0), 1.5e-3,
                  1e-2);
  }
  chain_free(&c);
}

/* ---- background against CLASS ---- */

static void against_class_background(double Omega_k, const char *name, double theta_s_class) {
  vf_err err;
  struct cosmology c;
  char text[256];
  snprintf(text, sizeof text, "Omega_k = %g\n", Omega_k);
  int status = run(text, &c, &err);
  CHECK(status == VF_OK, "Omega_k = %g: %s", Omega_k, err.msg);
  if (status != VF_OK) return chain_free(&c);
  CHECK_REL(c.ba.K, -Omega_k * c.ba.H0 * c.ba.H0, 1e-15, "K = -Omega_k H0^2");
  CHECK(c.ba.sgnK == (Omega_k < 0 ? 1 : -1), "sgnK = %d for Omega_k = %g", c.ba.sgnK, Omega_k);
  double budget = c.ba.Omega0_k;
  for (int s = 0; s < c.ba.n_species; s++) budget += c.ba.Omega0[s];
  CHECK_ABS(budget, 1., 1e-14, "Omega_k + the species' abundances");
  char path[512];
  snprintf(path, sizeof path, "test/data/%s_background.dat", name);
  FILE *f = fopen(path, "r");
  CHECK(f != NULL, "cannot open %s", path);
  /* columns: 1 z, 2 t, 4 H, 5 comoving distance, 6 angular-diameter, 7 luminosity, 8 r_s, 20 D, 21 f */
  const int col[] = {1, 3, 4, 5, 6, 7, 19, 20};
  const char *what[] = {"t", "H", "chi", "d_A", "d_L", "r_s", "D", "f"};
  double worst[8] = {0};
  int rows = 0;
  char line[4096];
  while (f != NULL && fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    double v[32];
    int n = 0, used;
    for (const char *p = line; n < 32 && sscanf(p, "%lf%n", &v[n], &used) == 1; p += used) n++;
    if (n < 21) continue;
    struct bg_point pt;
    if (background_at_z(&c.ba, v[0], &pt, &err) != VF_OK) {
      CHECK(0, "z = %g: %s", v[0], err.msg);
      break;
    }
    double chi = c.ba.conformal_age - pt.tau, r = background_sinn(&c.ba, chi);
    double ours[8] = {pt.t / VF_GYR_OVER_MPC, pt.H, chi, r * pt.a, r / pt.a, pt.rs, pt.D, pt.f};
    for (int i = 0; i < 8; i++)
      if (v[0] > 1e-3 || (i < 2 || i > 4)) worst[i] = fmax(worst[i], fabs(ours[i] / v[col[i]] - 1));
    rows++;
  }
  if (f != NULL) fclose(f);
  printf("Omega_k = %+g: background at %d CLASS rows, largest relative differences:", Omega_k, rows);
  for (int i = 0; i < 8; i++) printf(" %s %.1e", what[i], worst[i]);
  printf("\n");
  CHECK(rows > 100, "%d background rows", rows);
  for (int i = 0; i < 8; i++) CHECK(worst[i] <= 1e-6, "Omega_k = %g: %s differs by %.3g", Omega_k, what[i], worst[i]);
  double theta_s = 100. * c.th.rs_star / c.th.ra_star;
  printf("Omega_k = %+g: 100 theta_s = %.6f (CLASS %.6f)\n", Omega_k, theta_s, theta_s_class);
  CHECK_ABS(theta_s, theta_s_class, 2e-6, "100 theta_s against CLASS");
  struct derived_list d;
  cosmology_derived(&c, &d);
  int found = 0;
  for (int i = 0; i < d.n; i++)
    if (strcmp(d.name[i], "Omega_k") == 0) {
      found = 1;
      CHECK_ABS(d.value[i], Omega_k, 0, "derived Omega_k");
    }
  CHECK(found, "no derived Omega_k");
  chain_free(&c);
}

/* ---- Omega_k -> 0 from both sides ---- */

static void pk_limit(const char *extra, const char *label);
static void cl_limit(void);

static void limits(void) {
  vf_err err;
  struct cosmology c[3];
  const double Ok[3] = {-1e-5, 0., 1e-5};
  for (int i = 0; i < 3; i++) {
    char text[256];
    snprintf(text, sizeof text, "Omega_k = %g\n", Ok[i]);
    CHECK(run(text, &c[i], &err) == VF_OK, "Omega_k = %g: %s", Ok[i], err.msg);
  }
  /* distances change by ~Omega_k (chi H0)^2 / 6 ~ 1e-5, linearly: the two sides straddle flat */
  double dA[3], theta[3];
  for (int i = 0; i < 3; i++) {
    struct bg_point pt;
    CHECK(background_at_z(&c[i].ba, 2., &pt, &err) == VF_OK, "%s", err.msg);
    dA[i] = background_sinn(&c[i].ba, c[i].ba.conformal_age - pt.tau) * pt.a;
    theta[i] = c[i].th.rs_star / c[i].th.ra_star;
  }
  double mid = 0.5 * (dA[0] + dA[2]) / dA[1] - 1, step = fabs(dA[2] / dA[0] - 1);
  printf("Omega_k = -+1e-5: d_A(z = 2) %.3e apart, their mean %.1e from flat; theta_s %.3e apart\n", step, mid,
         fabs(theta[2] / theta[0] - 1));
  CHECK(fabs(mid) < 1e-9 && step < 1e-4 && step > 1e-7, "d_A(z = 2) around flat: mean %.3g, step %.3g", mid, step);
  double mid_t = 0.5 * (theta[0] + theta[2]) / theta[1] - 1;
  CHECK(fabs(mid_t) < 1e-8, "theta_s around flat: mean %.3g", mid_t);
  for (int i = 0; i < 3; i++) chain_free(&c[i]);
  cl_limit();
  pk_limit("", "Lambda-CDM");
  pk_limit("omega_cdm = 0.07\nOmega_sf = 0.1\nm_sf = 1e-22\n", "SFDM 1e-22 eV");
  pk_limit("omega_cdm = 0.07\nOmega_vf = 0.1\nm_vf = 1e-22\nvf_geometry = frw\n", "VFDM frw 1e-22 eV");
}

/* P(k) at k from 1e-4 to 10 h/Mpc, z = 0 and 2: the two sides meet at flat (their mean is flat to
 * the integration's noise, 0.7-1.9e-5 measured; required below half the 1e-4), and each is
 * within 1e-4 of flat where curvature's own effect, ~6 K / k^2 (6.5e-4 at k = 1e-4 h/Mpc, linear in
 * Omega_k), is smaller: k >= 1e-3 h/Mpc */
static void pk_limit(const char *extra, const char *label) {
  vf_err err;
  struct cosmology c[3];
  const double Ok[3] = {-1e-5, 0., 1e-5};
  int ok = 1;
  for (int i = 0; i < 3; i++) {
    char text[512];
    snprintf(text, sizeof text, "Omega_k = %g\n%soutput = mPk\nz_pk = 0, 2\nP_k_max_h/Mpc = 10\n", Ok[i], extra);
    int status = run(text, &c[i], &err);
    CHECK(status == VF_OK, "%s Omega_k = %g: %s", label, Ok[i], err.msg);
    ok &= status == VF_OK;
  }
  if (!ok) {
    for (int i = 0; i < 3; i++) chain_free(&c[i]);
    return;
  }
  double worst[3] = {0}, h = c[1].ba.h;
  for (int j = 0; j <= 50; j++) {
    double k = 1e-4 * pow(1e5, j / 50.) * h, p[3];
    for (int z = 0; z <= 2; z += 2) {
      for (int i = 0; i < 3; i++) CHECK(spectra_pk_at(&c[i].sp, k, z, 0, &p[i], &err) == VF_OK, "%s", err.msg);
      worst[0] = fmax(worst[0], fabs(0.5 * (p[0] + p[2]) / p[1] - 1));
      if (k < 1e-3 * h) continue;
      worst[1] = fmax(worst[1], fabs(p[0] / p[1] - 1));
      worst[2] = fmax(worst[2], fabs(p[2] / p[1] - 1));
    }
  }
  printf("%s, Omega_k = -+1e-5: P(k) mean of the two sides from flat at most %.2e; for k >= 1e-3 h/Mpc each side "
         "from flat at most %.2e / %.2e (limit: 1e-4)\n", label, worst[0], worst[1], worst[2]);
  CHECK(worst[0] < 5e-5, "%s: P(k) at Omega_k = -+1e-5: their mean %.3g from flat", label, worst[0]);
  CHECK(worst[1] < 1e-4 && worst[2] < 1e-4, "%s: P(k) at Omega_k = -+1e-5: %.3g, %.3g from flat", label, worst[1],
        worst[2]);
  for (int i = 0; i < 3; i++) chain_free(&c[i]);
}

/* C_l (T, E, TE, phiphi unlensed; T, E, TE, BB lensed; l <= 2500) at Omega_k = -+1e-5 and -+1e-4 against
 * flat. Curvature's own effect is linear in Omega_k (the peaks move with d_A): at 1e-5 it reaches 3e-4
 * in EE at l ~ 2400, and the two sides' difference is 1/10 of that at 1e-4 (to 1e-5 measured). With
 * it taken out (the 1e-4 runs' antisymmetric part over 10), each side is flat to 5.5e-5 (measured; the
 * issue's 1e-4), and so is the two sides' mean. Before the line of sight's taper came in smoothly in
 * q (transfer.c) the mean was 2.1e-4 off at l ~ 650; Omega_k = -1e-4 stopped (a non-integer first nu). */
static void cl_limit(void) {
  vf_err err;
  static struct cosmology c[5];
  const double Ok[5] = {0., -1e-5, 1e-5, -1e-4, 1e-4};
  int ok = 1;
  for (int i = 0; i < 5; i++) {
    char text[256];
    snprintf(text, sizeof text, "Omega_k = %g\n" CL, Ok[i]);
    int status = run(text, &c[i], &err);
    CHECK(status == VF_OK, "C_l at Omega_k = %g: %s", Ok[i], err.msg);
    ok &= status == VF_OK;
  }
  const char *name[8] = {"TT", "EE", "TE", "phiphi", "lensed TT", "lensed EE", "lensed TE", "lensed BB"};
  for (int s = 0; ok && s < 8; s++) {
    const double *v[5], *tt = c[0].hr.cl[CL_TT], *ee = c[0].hr.cl[CL_EE];
    for (int i = 0; i < 5; i++) {
      const struct cosmology *x = &c[i];
      const double *u[8] = {x->hr.cl[CL_TT], x->hr.cl[CL_EE], x->hr.cl[CL_TE], x->hr.cl[CL_PP],
                            x->le.tt,        x->le.ee,        x->le.te,        x->le.bb};
      v[i] = u[s];
    }
    if (s >= 4) tt = c[0].le.tt, ee = c[0].le.ee;
    double mean = 0, side = 0, lin = 0, own = 0;
    int l_mean = 0, l_side = 0;
    for (int l = 2; l <= L_TOP; l++) {
      double den = (s == 2 || s == 6) ? sqrt(tt[l] * ee[l]) : v[0][l];
      double dm = (v[1][l] - v[0][l]) / den, dp = (v[2][l] - v[0][l]) / den;
      double a10 = 0.5 * (v[4][l] - v[3][l]) / den / 10.; /* curvature's own effect at 1e-5, from 1e-4 */
      if (fabs(0.5 * (dm + dp)) > mean) mean = fabs(0.5 * (dm + dp)), l_mean = l;
      double r = fmax(fabs(dp - a10), fabs(dm + a10));
      if (r > side) side = r, l_side = l;
      lin = fmax(lin, fabs(0.5 * (dp - dm) - a10));
      own = fmax(own, fabs(a10));
    }
    printf("C_l limit, %-9s at Omega_k = -+1e-5: the two sides' mean from flat %.2e (l = %d); curvature's own "
           "(linear) effect up to %.2e, each side without it from flat %.2e (l = %d); linearity %.1e\n",
           name[s], mean, l_mean, own, side, l_side, lin);
    CHECK(mean < 1e-4 && side < 1e-4, "C_l limit %s: mean %.3g (l = %d), side %.3g (l = %d)", name[s], mean, l_mean,
          side, l_side);
    CHECK(lin < 2e-5, "C_l limit %s: the two sides' difference not linear in Omega_k: %.3g", name[s], lin);
    /* the curved line of sight did run: its own effect is there (phiphi and BB 3.3e-5, 5.3e-5 at 1e-5) */
    CHECK(own > 1e-5, "C_l limit %s: no effect of curvature (%.3g)", name[s], own);
  }
  for (int i = 0; i < 5; i++) chain_free(&c[i]);
}

/* ---- HMcode's growth with curvature ---- */

/* HMcode-2020 against CLASS v3.3.4 at Omega_k = -0.01 differs by 0.30 % rms / 1.45 % max (z = 0, k ~ 9
 * h/Mpc) fed CLASS's own linear P; flat, 0.005 % / 0.018 % (measured with CLASS at default precision,
 * not kept). CLASS's HMcode integrates its growth in a background without the curvature term
 * (external/HMcode/hmcode.c: H^2 = Omega_m a^-3 + Omega_Lambda + (1 - Omega_m - Omega_v - Omega_w) / a^2 with
 * its Omega_m set to 1 - Omega_v - Omega_w, so the last term is 0), i.e. the growth of the flat universe
 * with Omega_m / (1 - Omega_k); with that growth in ours the difference falls to 0.029 % / 0.14 %
 * (measured, not kept). Here the growth ratios D(z) / D(0), z = 1, 2, of HMcode's growth equation (ours:
 * H^2 with Omega_k a^-2, as Mead et al. 2021) and of that flat twin against the linear growth of our own
 * perturbations, sqrt(P(k, z) / P(k, 0)) at k = 0.05 - 0.2 / Mpc: ours is off by the flat run's amount
 * (-1e-4, -2.6e-4: HMcode's growth has no radiation) to 8e-6 (measured), CLASS's background by +3.6e-3 and
 * +5.9e-3 (measured): CLASS's HMcode is the one off with curvature. */
static double hm_ratio(const struct hmcode *hm, double z) {
  double y0, y, x = -log(1. + z);
  vf_err err;
  spline_eval1(hm->ln_a, hm->ln_g, hm->d2_ln_g, hm->n_a, x, &y, NULL, &err);
  spline_eval1(hm->ln_a, hm->ln_g, hm->d2_ln_g, hm->n_a, 0., &y0, NULL, &err);
  return exp(y - y0);
}

/* the perturbations' D(z) / D(0) (the mean over k = 0.05 - 0.2 / Mpc; *spread: their range) */
static double pt_ratio(const struct cosmology *c, double z, double *spread) {
  double lo = INFINITY, hi = -INFINITY;
  vf_err err;
  for (double k = 0.05; k <= 0.2 * 1.0001; k *= 2) {
    double p0, pz;
    CHECK(spectra_pk_at(&c->sp, k, 0, 0, &p0, &err) == VF_OK && spectra_pk_at(&c->sp, k, z, 0, &pz, &err) == VF_OK,
          "%s", err.msg);
    lo = fmin(lo, sqrt(pz / p0)), hi = fmax(hi, sqrt(pz / p0));
  }
  *spread = hi / lo - 1;
  return 0.5 * (lo + hi);
}

static struct hmcode_cosmo hm_cosmo(const struct background *ba) {
  double Om = ba->Omega0_m, Ok = ba->Omega0_k, Ob = ba->Omega0[ba->index_b];
  struct hmcode_cosmo co = {.h = ba->h, .Omega_m = Om, .Omega_b = Ob, .Omega_cdm = Om - Ob, .Omega_nu = 0,
                            .Omega_de = 1. - Om - Ok, .Omega_k = Ok, .w0 = -1, .wa = 0, .n_s = 0.9649,
                            .T_cmb = ba->T_cmb};
  return co;
}

static void hmcode_growth(void) {
  vf_err err;
  struct cosmology c, flat;
  const char *pk = "output = mPk\nz_pk = 0, 1, 2\nP_k_max_1/Mpc = 1\n";
  char text[256];
  snprintf(text, sizeof text, "Omega_k = -0.01\n%s", pk);
  int status = run(text, &c, &err);
  CHECK(status == VF_OK, "Omega_k = -0.01 P(k): %s", err.msg);
  int status_flat = run(pk, &flat, &err);
  CHECK(status_flat == VF_OK, "flat P(k): %s", err.msg);
  if (status != VF_OK || status_flat != VF_OK) {
    chain_free(&c);
    return chain_free(&flat);
  }
  struct hmcode_cosmo co = hm_cosmo(&c.ba), co_flat = hm_cosmo(&flat.ba);
  const double Ok = co.Omega_k;
  struct hmcode_cosmo twin = co; /* CLASS's: no curvature in H, the same matter-to-Lambda ratio */
  twin.Omega_m /= 1. - Ok, twin.Omega_b /= 1. - Ok, twin.Omega_cdm /= 1. - Ok;
  twin.Omega_de = 1. - twin.Omega_m, twin.Omega_k = 0;
  struct hmcode_params par = {.version = HMCODE_2020, .log10_T_heat = 7.8};
  struct hmcode hm, hm_twin, hm_flat;
  CHECK(hmcode_init(&co, &par, NULL, &hm, &err) == VF_OK, "hmcode_init: %s", err.msg);
  CHECK(hmcode_init(&twin, &par, NULL, &hm_twin, &err) == VF_OK, "hmcode_init: %s", err.msg);
  CHECK(hmcode_init(&co_flat, &par, NULL, &hm_flat, &err) == VF_OK, "hmcode_init: %s", err.msg);
  for (int z = 1; z <= 2; z++) {
    double spread, spread_flat, d = pt_ratio(&c, z, &spread), d_flat = pt_ratio(&flat, z, &spread_flat);
    double ours = hm_ratio(&hm, z) / d - 1, theirs = hm_ratio(&hm_twin, z) / d - 1;
    double ours_flat = hm_ratio(&hm_flat, z) / d_flat - 1; /* the no-radiation growth's own error */
    printf("Omega_k = -0.01, D(z = %d) / D(0): perturbations %.6f (k = 0.05 - 0.2 / Mpc: %.1e spread); HMcode's "
           "growth %+.2e from it (flat: %+.2e, no radiation), CLASS's HMcode background (no curvature) %+.2e\n", z, d,
           spread, ours, ours_flat, theirs);
    CHECK(fabs(ours - ours_flat) < 3e-5, "HMcode's growth with curvature: D(%d)/D(0) %.3g from the perturbations', "
          "flat %.3g", z, ours, ours_flat);
    CHECK(fabs(theirs - ours) > 3e-3, "CLASS's HMcode background: D(%d)/D(0) %.3g from the perturbations' (ours %.3g)",
          z, theirs, ours);
  }
  hmcode_free(&hm);
  hmcode_free(&hm_twin);
  hmcode_free(&hm_flat);
  chain_free(&c);
  chain_free(&flat);
}

/* ---- inputs ---- */

static void inputs(void) {
  struct {
    const char *text, *needle;
  } bad[] = {
      {"Omega_k = 1.5\n", "key 'Omega_k': Omega_k = 1.5 must be in (-1, 1)"},
      {"Omega_k = 0.01\nOmega_vf = 0.1\nm_vf = 1e-24\n", "Bianchi type I, flat by construction"},
      {"Omega_k = 0.01\nOmega_vf = 0.1\nm_vf = 1e-24\n", "IX (closed)"},
      {"Omega_k = 0.01\nmodes = s, t\noutput = tCl\n", "key 'Omega_k': Omega_k = 0.01: tensor modes in a curved universe"},
      {"Omega_k = -0.9\noutput = tCl\nl_max_scalars = 50\n", "reaches past the antipode"},
  };
  vf_err err;
  struct cosmology c;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    int status = run(bad[i].text, &c, &err);
    CHECK(status != VF_OK && strstr(err.msg, bad[i].needle), "bad input %zu: %s", i,
          status == VF_OK ? "no error" : err.msg);
    if (status != VF_OK) printf("bad input %zu: %.200s\n", i, err.msg);
    chain_free(&c);
  }
  /* the vector field without its metric shear, and the scalar field, take curvature */
  CHECK(run("Omega_k = -0.01\nOmega_vf = 0.1\nm_vf = 1e-22\nvf_geometry = frw\n", &c, &err) == VF_OK,
        "VFDM frw with curvature: %s", err.msg);
  chain_free(&c);
  CHECK(run("Omega_k = 0.01\nOmega_sf = 0.1\nm_sf = 1e-22\n", &c, &err) == VF_OK, "SFDM with curvature: %s",
        err.msg);
  chain_free(&c);
}

int main(void) {
  char dir[] = "/tmp/vfclass_test_curvature_XXXXXX";
  if (mkdtemp(dir) == NULL) {
    perror("mkdtemp");
    return 1;
  }
  char root[300];
  against_class_background(-0.01, "curv_m_pk", 1.054899);
  against_class_background(0.01, "curv_p_pk", 1.026147);
  snprintf(root, sizeof root, "%s/m_", dir);
  against_class_pk(-0.01, "", "curv_m_pk", root, "pk");
  snprintf(root, sizeof root, "%s/p_", dir);
  against_class_pk(0.01, "", "curv_p_pk", root, "pk");
  snprintf(root, sizeof root, "%s/ncdm_", dir);
  against_class_pk(0.01, "N_ur = 2.0328\nN_ncdm = 1\nm_ncdm = 0.06\n", "curv_ncdm_p", root, "pk");
  snprintf(root, sizeof root, "%s/ppf_", dir);
  against_class_pk(-0.01, "Omega_Lambda = 0\nw0_fld = -0.8\nwa_fld = -0.6\nuse_ppf = yes\n", "curv_ppf_m", root, "pk");
  snprintf(root, sizeof root, "%s/fld_", dir);
  against_class_pk(0.01, "Omega_fld = 0.6\nw0_fld = -0.9\nwa_fld = 0\ncs2_fld = 1\nuse_ppf = no\n", "curv_fld_p", root, "pk");
  /* halofit takes Omega_v = 1 - Omega_m(z) - Omega_r(z), curvature included, as CLASS */
  snprintf(root, sizeof root, "%s/nl_", dir);
  against_class_pk(0.01, "non_linear = halofit\n", "curv_nl_halofit_p", root, "pk_nl");
  hmcode_growth();
  against_class_cl(-0.01, "curv_m");
  against_class_cl(0.01, "curv_p");
  past_the_equator();
  limits();
  inputs();
  char cmd[512];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  TEST_END();
}
