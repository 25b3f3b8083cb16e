/* VFDM background (species_vfdm.c through the background module) against class.VFDM
 * (test/data/vfdm_*_background.dat, thinned copies of ../shared/reference/), the limits the paper
 * states (rho_A ∝ a^-4 before a_osc and ∝ a^-3 after, a constant shear abundance before a_osc,
 * the shear attractor sigma_A = -4 H_conf Omega_A, the shear equation), the shooting, the Friedmann equation with the
 * paper's sigma_A^2/4, and input errors.
 *
 * A known difference: class.VFDM starts y = 2m/H with H from radiation alone, leaving out the field's
 * own radiation-like energy, so its y (and theta, which follows y) is larger than 2m/H by
 * Omega_A,ini / 2 (+0.05 %, +0.28 %, +0.82 % at 1e-22, 1e-24, 1e-25 eV) at all times: its field
 * oscillates as if a little heavier. We compare theta at equal y (theta/y), y against 2m/H of the
 * reference's own H, and theta itself where that offset is below the 0.5 % tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "constants.h"
#include "field_common.h"
#include "input.h"
#include "testlib.h"

#include "bg_helpers.h"

enum { VC_P, VC_W, VC_OMEGA, VC_THETA, VC_Y, VC_SIGMA_A, VC_OMEGA_SIGMA };

static double column(const struct background *ba, int s, const struct bg_point *pt, int i) {
  return ba->type[s]->bg_column_value_at(ba->data[s], ba, pt, pt->var + ba->var_offset[s], i);
}

struct ref_row {
  double a, H, rho, Omega, theta, y, sigma;
};

static int read_reference(const char *path, struct ref_row **rows) {
  FILE *f = fopen(path, "r");
  if (f == NULL) return 0;
  int n = 0, cap = 256;
  *rows = malloc(cap * sizeof **rows);
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    double z, H, rho, lnOmega, theta, y, sigma;
    if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &z, &H, &rho, &lnOmega, &theta, &y, &sigma) != 7) continue;
    if (n == cap) *rows = realloc(*rows, (cap *= 2) * sizeof **rows);
    (*rows)[n++] = (struct ref_row){1. / (1. + z), H, rho, exp(lnOmega), theta, y, sigma};
  }
  fclose(f);
  return n;
}

/* The mass with which class.VFDM's field actually evolves: its y H / 2 (constant in its table). */
static double effective_mass(const struct ref_row *ref, int n) {
  double sum = 0;
  for (int i = 0; i < n; i++) sum += ref[i].y * ref[i].H / 2.;
  return sum / n / VF_EV_OVER_INV_MPC;
}

struct comparison {
  double Omega, rho, theta, theta_y, sigma, y, sigma_abs;
  int rows;
};

/* One run with class.VFDM's own keys (aliases), compared row by row with its table. */
static int compare_run(const char *name, double m_eV, int frw, const struct ref_row *ref, int n,
                       struct comparison *c) {
  char text[2048];
  snprintf(text, sizeof text,
           BASE "Omega_cdm = 0.000001\nOmega_vf = 0.264470\nattractor_ic_vf = yes\n"
                "vf_parameters = %.17g, 1.e-16, 1.e-40, 1.e-2\nvf_tuning_index = 3\n"
                "vector_background_mode = %s\ntheta_Ak = 0\n",
           m_eV, frw ? "frw" : "bianchi");
  vf_err err;
  struct background ba;
  int status = make_background(text, &ba, &err);
  CHECK(status == VF_OK, "%s: %s", name, err.msg);
  if (status != VF_OK) return 0;
  int s = find_species(&ba, "vf");
  CHECK(s >= 0, "%s: no vector field species", name);
  double m = m_eV * VF_EV_OVER_INV_MPC;
  memset(c, 0, sizeof *c);
  for (int i = 0; i < n; i++) {
    /* class.VFDM's first rows still relax from its start (H from radiation alone) */
    if (ref[i].a < 1e-13) continue;
    struct bg_point pt;
    if (background_at_loga(&ba, log(ref[i].a), &pt, &err) != VF_OK) {
      CHECK(0, "%s: %s", name, err.msg);
      break;
    }
    c->rows++;
    double Omega = column(&ba, s, &pt, VC_OMEGA), theta = column(&ba, s, &pt, VC_THETA);
    double y = column(&ba, s, &pt, VC_Y), sigma = column(&ba, s, &pt, VC_SIGMA_A);
    c->Omega = fmax(c->Omega, fabs(Omega / ref[i].Omega - 1));
    c->rho = fmax(c->rho, fabs(pt.rho[s] / ref[i].rho - 1));
    c->theta = fmax(c->theta, fabs(theta / ref[i].theta - 1));
    c->theta_y = fmax(c->theta_y, fabs((theta / y) / (ref[i].theta / ref[i].y) - 1));
    c->y = fmax(c->y, fabs(y / (2. * m / ref[i].H) - 1));
    if (frw) {
      c->sigma_abs = fmax(c->sigma_abs, fabs(sigma) + column(&ba, s, &pt, VC_OMEGA_SIGMA));
    } else {
      /* sigma_A changes sign once the field oscillates: compare it with the largest |sigma_A| of
       * the reference within half a decade of a (its local scale) */
      double scale = 0;
      for (int j = 0; j < n; j++)
        if (fabs(log10(ref[j].a / ref[i].a)) <= 0.5) scale = fmax(scale, fabs(ref[j].sigma));
      c->sigma = fmax(c->sigma, fabs(sigma - ref[i].sigma) / scale);
    }
  }
  background_free(&ba);
  return 1;
}

static void against_class_vfdm(const char *name, double m_eV, int frw) {
  char path[256];
  snprintf(path, sizeof path, "test/data/%s_background.dat", name);
  struct ref_row *ref = NULL;
  int n = read_reference(path, &ref);
  CHECK(n > 100, "%s: %d reference rows read", path, n);
  if (n <= 100) {
    free(ref);
    return;
  }
  double m_eff = effective_mass(ref, n);
  struct comparison c, ce;
  /* with the input mass: the densities (set by the shooting and a_osc) and y = 2m/H */
  if (compare_run(name, m_eV, frw, ref, n, &c)) {
    printf("%s, m = %g eV (%d rows, a >= 1e-13): max rel. diff. Omega_A %.2e, rho_A %.2e, theta/y %.2e; "
           "y vs 2m/H_ref %.2e; [theta %.2e, sigma_A %.2e]\n",
           name, m_eV, c.rows, c.Omega, c.rho, c.theta_y, c.y, c.theta, c.sigma);
    CHECK(c.Omega <= 5e-3, "%s: Omega_A differs by %.3g > 0.5 %%", name, c.Omega);
    CHECK(c.rho <= 5e-3, "%s: rho_A differs by %.3g > 0.5 %%", name, c.rho);
    CHECK(c.theta_y <= 5e-3, "%s: theta/y differs by %.3g > 0.5 %%", name, c.theta_y);
    CHECK(c.y <= 5e-4, "%s: y differs from 2m/H of the reference by %.3g", name, c.y);
    if (frw) CHECK(c.sigma_abs == 0., "%s: frw must have sigma_A = Omega_sigma = 0 (found %g)", name, c.sigma_abs);
  }
  /* with the mass class.VFDM's field evolves with: the trajectory itself, theta and sigma_A too */
  if (compare_run(name, m_eff, frw, ref, n, &ce)) {
    printf("%s, class.VFDM's effective m = %.6g eV (y H/2m - 1 = %.2e): max rel. diff. Omega_A %.2e, "
           "rho_A %.2e, theta %.2e, sigma_A %.2e (of its local scale)\n",
           name, m_eff, m_eff / m_eV - 1, ce.Omega, ce.rho, ce.theta, ce.sigma);
    CHECK(ce.Omega <= 5e-3, "%s (m_eff): Omega_A differs by %.3g > 0.5 %%", name, ce.Omega);
    CHECK(ce.rho <= 5e-3, "%s (m_eff): rho_A differs by %.3g > 0.5 %%", name, ce.rho);
    CHECK(ce.theta <= 5e-3, "%s (m_eff): theta differs by %.3g > 0.5 %%", name, ce.theta);
    if (!frw) CHECK(ce.sigma <= 5e-3, "%s (m_eff): sigma_A differs by %.3g > 0.5 %%", name, ce.sigma);
  }
  free(ref);
}

/* The paper's limits, on the 1e-24 eV Bianchi I run. */
static void physics_limits(void) {
  vf_err err;
  struct background ba;
  int status = make_background(BASE "omega_cdm = 0.06\nOmega_vf = 0.1\nm_vf = 1e-24\n", &ba, &err);
  CHECK(status == VF_OK, "physics: %s", err.msg);
  if (status != VF_OK) return;
  int s = find_species(&ba, "vf");
  double m = 1e-24 * VF_EV_OVER_INV_MPC;
  struct bg_point pt, pt2;

  /* Omega today is the input (shooting to 1e-6 relative), and the budget is flat */
  background_at_loga(&ba, 0., &pt, &err);
  CHECK_REL(pt.rho[s] / (ba.H0 * ba.H0), 0.1, 1e-6, "Omega_vf today");
  CHECK_REL(pt.H, ba.H0, 1e-9, "H today = H0 (budget closed)");

  /* a_osc: m a = H_conf, i.e. H(a_osc) = m */
  double a_osc;
  CHECK(field_find_a_osc(&ba, m, &a_osc, &err) == VF_OK, "a_osc: %s", err.msg);
  background_at_loga(&ba, log(a_osc), &pt, &err);
  CHECK_REL(pt.H, m, 1e-8, "H(a_osc) = m");
  CHECK_REL(a_osc, field_a_osc_estimate(&ba, m), 0.05, "a_osc against (Omega_r0^1/2 H0/m)^1/2");

  /* before a_osc: rho_A ∝ a^-4 (d ln rho / d ln a = -4) and Omega_sigma constant */
  double worst_slope = 0, worst_Os = 0, worst_attractor = 0, worst_friedmann = 0;
  background_at_loga(&ba, log(1e-12), &pt2, &err);
  double Os_ref = column(&ba, s, &pt2, VC_OMEGA_SIGMA);
  for (double lga = log(1e-12); lga < log(a_osc / 100.); lga += 0.5) {
    background_at_loga(&ba, lga, &pt, &err);
    background_at_loga(&ba, lga + 0.01, &pt2, &err);
    worst_slope = fmax(worst_slope, fabs(log(pt2.rho[s] / pt.rho[s]) / 0.01 + 4.));
    double Os = column(&ba, s, &pt, VC_OMEGA_SIGMA);
    worst_Os = fmax(worst_Os, fabs(Os / Os_ref - 1));
    /* attractor sigma_A = -4 H_conf Omega_A, Omega_A = rho_A / rho_T */
    double sigma = column(&ba, s, &pt, VC_SIGMA_A), Omega = column(&ba, s, &pt, VC_OMEGA);
    worst_attractor = fmax(worst_attractor, fabs(sigma / (-4. * pt.conf_H * Omega) - 1));
    /* eq. modified_friedmann: H_conf^2 = a^2 rho_T + sigma_A^2 / 4 */
    worst_friedmann =
        fmax(worst_friedmann, fabs(pt.conf_H * pt.conf_H / (pt.a * pt.a * pt.rho_tot + sigma * sigma / 4.) - 1));
  }
  printf("before a_osc = %.4e: |dln rho/dln a + 4| <= %.2e, Omega_sigma = %.4e constant to %.2e, "
         "sigma_A/(-4 H_conf Omega_A) - 1 <= %.2e\n",
         a_osc, worst_slope, Os_ref, worst_Os, worst_attractor);
  CHECK(worst_slope < 1e-3, "rho_A ∝ a^-4 before a_osc: slope off by %.3g", worst_slope);
  CHECK(worst_Os < 1e-3, "Omega_sigma constant before a_osc: varies by %.3g", worst_Os);
  CHECK(worst_attractor < 2e-3, "shear attractor: off by %.3g", worst_attractor);
  CHECK(worst_friedmann < 1e-12, "H_conf^2 = a^2 rho_T + sigma_A^2/4: off by %.3g", worst_friedmann);
  CHECK(Os_ref > 1e-5, "the shear must be there: Omega_sigma = %g", Os_ref);

  /* eq. friedman_1 from the background's dH_conf/dtau (p_shear = rho_shear) */
  background_at_loga(&ba, log(1e-8), &pt, &err);
  {
    double Os = column(&ba, s, &pt, VC_OMEGA_SIGMA);
    double w_T = pt.p_tot / pt.rho_tot, H2 = pt.conf_H * pt.conf_H;
    double rhs = -0.5 * (1 + 3 * w_T) * H2 * (1 - Os) - 2 * H2 * Os;
    CHECK_REL(pt.conf_H_prime, rhs, 1e-12, "eq. friedman_1 at a = 1e-8");
    CHECK_REL(Os, pt.rho_shear / (pt.H * pt.H), 1e-12, "Omega_sigma = sigma_A^2/(4 H_conf^2)");
  }

  /* the paper's shear equation (eq. metric_shear_eq along A), sigma_A' = -2 sigma_A - 12 a^2 p_A / H_conf in
   * N, from the sigma_A column by centred differences (the background integrates Sigma_A = sigma_A + 2 a rho_A
   * s g / m instead), compared with the larger of the two terms: in the radiation era (theta < 3), and
   * after the cut-off (theta_0 = 100 at ~10 a_osc). In between, the splines of the background resolve the
   * oscillations to ~1e-4 only (the same with sigma_A integrated). */
  double worst_shear_eq = 0;
  for (double lga = log(1e-3 * a_osc); lga < log(100. * a_osc); lga += 0.0137) {
    const double dN = 1e-4;
    background_at_loga(&ba, lga, &pt, &err);
    double theta = column(&ba, s, &pt, VC_THETA);
    if (theta > 3. && pt.a < 12. * a_osc) continue;
    double sigma = column(&ba, s, &pt, VC_SIGMA_A), source = 12. * pt.a * pt.a * pt.p[s] / pt.conf_H;
    background_at_loga(&ba, lga - dN, &pt, &err);
    double sigma_lo = column(&ba, s, &pt, VC_SIGMA_A);
    background_at_loga(&ba, lga + dN, &pt, &err);
    double sigma_hi = column(&ba, s, &pt, VC_SIGMA_A);
    double lhs = (sigma_hi - sigma_lo) / (2. * dN), rhs = -2. * sigma - source;
    worst_shear_eq = fmax(worst_shear_eq, fabs(lhs - rhs) / fmax(fabs(2. * sigma), fabs(source)));
  }
  printf("sigma_A' = -2 sigma_A - 12 a^2 p_A / H_conf (theta < 3, a > 12 a_osc): off by <= %.2e\n", worst_shear_eq);
  CHECK(worst_shear_eq < 1e-6, "the shear equation: off by %.3g", worst_shear_eq);

  /* after a_osc: rho_A ∝ a^-3 on average, exactly once the cut-off has acted */
  background_at_loga(&ba, log(1e3 * a_osc), &pt, &err);
  background_at_loga(&ba, 0., &pt2, &err);
  CHECK_REL(pt2.rho[s] / pt.rho[s], pow(1e3 * a_osc, 3), 1e-6, "rho_A ∝ a^-3 after the cut-off");
  CHECK(column(&ba, s, &pt, VC_W) == 0., "w_A = 0 after the cut-off: %g", column(&ba, s, &pt, VC_W));
  /* averaged over the oscillations before the cut-off (a_osc*3 .. a_osc*8: theta from ~15 to ~95) */
  background_at_loga(&ba, log(3. * a_osc), &pt, &err);
  background_at_loga(&ba, log(8. * a_osc), &pt2, &err);
  double slope = log(pt2.rho[s] / pt.rho[s]) / log(8. / 3.);
  printf("after a_osc: d ln rho/d ln a averaged over 3..8 a_osc = %.4f\n", slope);
  CHECK(fabs(slope + 3.) < 0.02, "rho_A ∝ a^-3 on average after a_osc: slope %g", slope);
  background_free(&ba);
}

/* omega_vf and Omega_vf are the same quantity (class.VFDM skips its shooting for omega_vf);
 * frw drops the shear; the summary numbers. */
static void spellings_and_geometry(void) {
  vf_err err;
  struct background b1, b2, b3;
  double h = 0.6736;
  char text[1024];
  int ok1 = make_background(BASE "omega_cdm = 0.12\nOmega_vf = 0.05\nm_vf = 1e-23\n", &b1, &err) == VF_OK;
  CHECK(ok1, "Omega_vf run: %s", err.msg);
  snprintf(text, sizeof text, BASE "omega_cdm = 0.12\nomega_vf = %.17g\nm_vf = 1e-23\n", 0.05 * h * h);
  int ok2 = make_background(text, &b2, &err) == VF_OK;
  CHECK(ok2, "omega_vf run: %s", err.msg);
  int ok3 = make_background(BASE "omega_cdm = 0.12\nOmega_vf = 0.05\nm_vf = 1e-23\nvf_geometry = frw\n"
                                 "gamma_k = 0, 0.785398163397, 1.570796326795\n",
                            &b3, &err) == VF_OK;
  CHECK(ok3, "frw run: %s", err.msg);
  if (ok1 && ok2) {
    struct bg_point p1, p2;
    background_at_loga(&b1, log(1e-6), &p1, &err);
    background_at_loga(&b2, log(1e-6), &p2, &err);
    int s = find_species(&b1, "vf");
    CHECK_REL(p1.rho[s], p2.rho[s], 1e-9, "omega_vf = Omega_vf h^2 gives the same field");
    background_at_loga(&b2, 0., &p2, &err);
    CHECK_REL(p2.rho[s] / (b2.H0 * b2.H0), 0.05, 1e-6, "omega_vf: Omega today");
  }
  if (ok1 && ok3) {
    int n;
    const double *g = background_mode_angles(&b3, &n);
    CHECK(n == 3 && fabs(g[2] - 1.570796326795) < 1e-15, "gamma_k list read: n = %d", n);
    g = background_mode_angles(&b1, &n);
    CHECK(n == 1 && g[0] == 0., "gamma_k default 0: n = %d", n);
    struct bg_point p1, p3;
    background_at_loga(&b1, log(1e-9), &p1, &err);
    background_at_loga(&b3, log(1e-9), &p3, &err);
    CHECK(p3.rho_shear == 0. && p1.rho_shear > 0., "frw: no shear (%g), bianchi: shear (%g)", p3.rho_shear,
          p1.rho_shear);
    int s = find_species(&b3, "vf");
    background_at_loga(&b3, 0., &p3, &err);
    CHECK_REL(p3.rho[s] / (b3.H0 * b3.H0), 0.05, 1e-6, "frw: Omega today");
  }
  if (ok1) background_free(&b1);
  if (ok2) background_free(&b2);
  if (ok3) background_free(&b3);
}

/* Mixed dark matter: VFDM + SFDM + CDM, each field's abundance hits its target. */
static void mixed(void) {
  vf_err err;
  struct background ba;
  int status = make_background(BASE "Omega_cdm = 0.06\nOmega_vf = 0.1\nm_vf = 1e-24\nOmega_sf = 0.1\n"
                                    "m_sf = 1e-24\n",
                               &ba, &err);
  CHECK(status == VF_OK, "mixed: %s", err.msg);
  if (status != VF_OK) return;
  struct bg_point pt;
  background_at_loga(&ba, 0., &pt, &err);
  int v = find_species(&ba, "vf"), f = find_species(&ba, "sf");
  CHECK(v >= 0 && f >= 0, "both fields present");
  CHECK_REL(pt.rho[v] / (ba.H0 * ba.H0), 0.1, 1e-6, "mixed: Omega_vf today");
  CHECK_REL(pt.rho[f] / (ba.H0 * ba.H0), 0.1, 1e-6, "mixed: Omega_sf today");
  background_free(&ba);
}

/* The whole allowed mass range shoots (the first brackets hold the roots); where the shear the
 * field sources stops being a perturbation the run fails and says so. */
static void mass_range(void) {
  const double masses[] = {1e-28, 1e-27, 1e-26, 1e-20, 1e-18, 1e-28};
  const double Omega[] = {0.05, 0.26, 0.26, 0.26, 0.26, 0.26};
  const int frw[] = {0, 0, 0, 0, 0, 1};
  for (int i = 0; i < 6; i++) {
    char text[1024];
    snprintf(text, sizeof text, BASE "omega_cdm = 0.001\nOmega_vf = %g\nm_vf = %g\nvf_geometry = %s\n", Omega[i],
             masses[i], frw[i] ? "frw" : "bianchi");
    vf_err err;
    struct background ba;
    int status = make_background(text, &ba, &err);
    CHECK(status == VF_OK, "m = %g eV: %s", masses[i], err.msg);
    if (status != VF_OK) continue;
    struct bg_point pt;
    background_at_loga(&ba, 0., &pt, &err);
    int s = find_species(&ba, "vf");
    CHECK_REL(pt.rho[s] / (ba.H0 * ba.H0), Omega[i], 1e-6, "Omega today across masses");
    background_free(&ba);
  }
  vf_err err;
  struct background ba;
  int status = make_background(BASE "omega_cdm = 0.001\nOmega_vf = 0.26\nm_vf = 1e-28\n", &ba, &err);
  CHECK(status != VF_OK && strstr(err.msg, "is not a perturbation") != NULL,
        "m = 1e-28 eV, Omega_vf = 0.26 in Bianchi I: the shear is not perturbative, expected an error (%s)",
        status == VF_OK ? "none" : err.msg);
  if (status == VF_OK) background_free(&ba);
}

static void cutoff(void) {
  CHECK(field_cutoff(0., 100.) == 1., "cut-off at theta = 0: %g", field_cutoff(0., 100.));
  CHECK_REL(field_cutoff(100., 100.), 0.5, 1e-15, "cut-off at theta_0");
  CHECK(field_cutoff(101., 100.) < 1e-150, "cut-off beyond theta_0: %g", field_cutoff(101., 100.));
  CHECK(field_cutoff(1e12, 100.) == 0., "cut-off far beyond: %g", field_cutoff(1e12, 100.));
  /* (1 - tanh x)/2 with x = theta^2 - theta_0^2 (eq. stiff_trig), where tanh is accurate */
  for (double th = 99.9; th < 100.1; th += 0.01) {
    double x = th * th - 1e4;
    CHECK(fabs(field_cutoff(th, 100.) - 0.5 * (1. - tanh(x))) < 1e-15, "cut-off at %g", th);
  }
  double s, c;
  field_trig_cut(1.0, 100., &s, &c);
  CHECK(fabs(s - sin(1.)) < 1e-15 && fabs(c - cos(1.)) < 1e-15, "no cut well before theta_0");
}

static void input_errors(void) {
  expect_error(BASE "Omega_vf = 0.2\nomega_vf = 0.1\nm_vf = 1e-24\n", "the same quantity is given twice");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 0\n", "bad.ini:8: key 'm_vf'");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = -1e-22\n", "must be positive");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-29\n", "bad.ini:8: key 'm_vf': the mass 1e-29 eV is below 1e-28");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\nvf_parameters = 1e-24, 1\n", "the same quantity is given twice");
  expect_error(BASE "Omega_vf = -0.2\nm_vf = 1e-24\n", "must not be negative");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\nvf_geometry = bianchi2\n", "bad.ini:9: key 'vf_geometry'");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\nvf_geometry = frw\nvector_background_mode = frw\n",
               "the same quantity is given twice");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\nvf_theta_cutoff = 2\n", "bad.ini:9: key 'vf_theta_cutoff'");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\nattractor_ic_vf = no\n", "is not supported");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\ngamma_k = 0, x\n", "bad.ini:9: key 'gamma_k'");
  expect_error(BASE "Omega_vf = 0.2\nm_vf = 1e-24\ngamma_k = 0\ntheta_Ak = 0\n", "the same quantity is given twice");
}

int main(void) {
  cutoff();
  input_errors();
  against_class_vfdm("vfdm_m22_g0", 1e-22, 0);
  against_class_vfdm("vfdm_m24_g0", 1e-24, 0);
  against_class_vfdm("vfdm_m25_g0", 1e-25, 0);
  against_class_vfdm("vfdm_m24_g0_frw", 1e-24, 1);
  physics_limits();
  spellings_and_geometry();
  mixed();
  mass_range();
  TEST_END();
}
