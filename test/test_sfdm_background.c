/* SFDM background (species_sfdm.c through the background module) against class.SFDM
 * (test/data/sfdm_*_background.dat, thinned copies of ../shared/reference/), the limits of the
 * model (frozen density, attractor theta = y/5, w = -1 before oscillation; rho ∝ a^-3 after), the
 * shooting, and input errors. class.SFDM converts eV to 1/Mpc with a constant 2e-4 larger than
 * 1.5637e29 (its y H / 2m - 1 = 1.9e-4 in all three runs); the tolerances are far above that. */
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

enum { SC_P, SC_W, SC_OMEGA, SC_THETA, SC_Y };

static double column(const struct background *ba, int s, const struct bg_point *pt, int i) {
  return ba->type[s]->bg_column_value_at(ba->data[s], ba, pt, pt->var + ba->var_offset[s], i);
}

struct ref_row {
  double a, H, rho, Omega, theta, y;
};

static int read_reference(const char *path, struct ref_row **rows) {
  FILE *f = fopen(path, "r");
  if (f == NULL) return 0;
  int n = 0, cap = 256;
  *rows = malloc(cap * sizeof **rows);
  char line[1024];
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    double z, H, rho, lnOmega, theta, y;
    if (sscanf(line, "%lf %lf %lf %lf %lf %lf", &z, &H, &rho, &lnOmega, &theta, &y) != 6) continue;
    if (n == cap) *rows = realloc(*rows, (cap *= 2) * sizeof **rows);
    (*rows)[n++] = (struct ref_row){1. / (1. + z), H, rho, exp(lnOmega), theta, y};
  }
  fclose(f);
  return n;
}

/* One class.SFDM run, with class.SFDM's own keys. */
static void against_class_sfdm(const char *name, double m_eV) {
  char text[2048], path[256];
  snprintf(text, sizeof text,
           BASE "Omega_cdm = 0.000001\nOmega_scf = 0.264470\nattractor_ic_scf = yes\n"
                "scf_parameters = %g, 1.e-16, 1.e-40, 1.e-2\nscf_tuning_index = 3\n",
           m_eV);
  vf_err err;
  struct background ba;
  int status = make_background(text, &ba, &err);
  CHECK(status == VF_OK, "%s: %s", name, err.msg);
  if (status != VF_OK) return;
  int s = find_species(&ba, "sf");
  snprintf(path, sizeof path, "test/data/%s_background.dat", name);
  struct ref_row *ref = NULL;
  int n = read_reference(path, &ref);
  CHECK(n > 100, "%s: %d reference rows read", path, n);
  double m = m_eV * VF_EV_OVER_INV_MPC;
  double worst_Omega = 0, worst_rho = 0, worst_theta = 0, worst_y = 0, worst_w = 0;
  for (int i = 0; i < n; i++) {
    struct bg_point pt;
    /* the first row, z = 1e14, is a_ini up to rounding */
    if (background_at_loga(&ba, fmax(log(ref[i].a), ba.loga_min), &pt, &err) != VF_OK) {
      CHECK(0, "%s: %s", name, err.msg);
      break;
    }
    worst_Omega = fmax(worst_Omega, fabs(column(&ba, s, &pt, SC_OMEGA) / ref[i].Omega - 1));
    worst_rho = fmax(worst_rho, fabs(pt.rho[s] / ref[i].rho - 1));
    worst_theta = fmax(worst_theta, fabs(column(&ba, s, &pt, SC_THETA) / ref[i].theta - 1));
    worst_y = fmax(worst_y, fabs(column(&ba, s, &pt, SC_Y) / (2. * m / ref[i].H) - 1));
    /* before oscillation: the attractor theta = y/5 and w = -1 */
    if (column(&ba, s, &pt, SC_Y) < 1e-3) {
      worst_w = fmax(worst_w, fabs(column(&ba, s, &pt, SC_W) + 1.));
      worst_w = fmax(worst_w, fabs(column(&ba, s, &pt, SC_THETA) / column(&ba, s, &pt, SC_Y) - 0.2));
    }
  }
  printf("%s (%d rows): max rel. diff. Omega_phi %.2e, rho_phi %.2e, theta %.2e; y vs 2m/H_ref %.2e; "
         "|w + 1|, |theta/y - 1/5| before oscillation %.2e\n",
         name, n, worst_Omega, worst_rho, worst_theta, worst_y, worst_w);
  CHECK(worst_Omega <= 5e-3, "%s: Omega_phi differs by %.3g > 0.5 %%", name, worst_Omega);
  CHECK(worst_rho <= 5e-3, "%s: rho_phi differs by %.3g > 0.5 %%", name, worst_rho);
  CHECK(worst_theta <= 5e-3, "%s: theta differs by %.3g > 0.5 %%", name, worst_theta);
  CHECK(worst_y <= 1e-4, "%s: y differs from 2m/H of the reference by %.3g", name, worst_y);
  CHECK(worst_w <= 1e-5, "%s: attractor start theta = y/5, w = -1: off by %.3g", name, worst_w);

  /* Omega today, and rho ∝ a^-3 after the cut-off */
  struct bg_point now, late;
  background_at_loga(&ba, 0., &now, &err);
  CHECK_REL(now.rho[s] / (ba.H0 * ba.H0), 0.264470, 1e-6, "Omega_sf today");
  double a_osc;
  CHECK(field_find_a_osc(&ba, m, &a_osc, &err) == VF_OK, "a_osc: %s", err.msg);
  background_at_loga(&ba, log(100. * a_osc), &late, &err);
  CHECK_REL(now.rho[s] / late.rho[s], pow(100. * a_osc, 3), 1e-6, "rho_phi ∝ a^-3 after the cut-off");
  /* frozen before: the density at a_ini equals that at a_osc / 100 */
  struct bg_point first, early;
  background_at_loga(&ba, ba.loga_min, &first, &err);
  background_at_loga(&ba, log(a_osc / 100.), &early, &err);
  CHECK_REL(early.rho[s], first.rho[s], 1e-4, "rho_phi frozen before oscillation");
  free(ref);
  background_free(&ba);
}

static void spellings(void) {
  vf_err err;
  struct background b1, b2;
  char text[1024];
  int ok1 = make_background(BASE "omega_cdm = 0.1\nOmega_sf = 0.05\nm_sf = 1e-23\n", &b1, &err) == VF_OK;
  CHECK(ok1, "Omega_sf: %s", err.msg);
  snprintf(text, sizeof text, BASE "omega_cdm = 0.1\nomega_sf = %.17g\nm_sf = 1e-23\n", 0.05 * 0.6736 * 0.6736);
  int ok2 = make_background(text, &b2, &err) == VF_OK;
  CHECK(ok2, "omega_sf: %s", err.msg);
  if (ok1 && ok2) {
    struct bg_point p1, p2;
    background_at_loga(&b1, log(1e-6), &p1, &err);
    background_at_loga(&b2, log(1e-6), &p2, &err);
    int s = find_species(&b1, "sf");
    CHECK_REL(p1.rho[s], p2.rho[s], 1e-9, "omega_sf = Omega_sf h^2 gives the same field");
  }
  if (ok1) background_free(&b1);
  if (ok2) background_free(&b2);
  const double masses[] = {1e-28, 1e-18};
  for (int i = 0; i < 2; i++) {
    snprintf(text, sizeof text, BASE "omega_cdm = 0.001\nOmega_sf = 0.26\nm_sf = %g\n", masses[i]);
    struct background ba;
    int status = make_background(text, &ba, &err);
    CHECK(status == VF_OK, "m_sf = %g: %s", masses[i], err.msg);
    if (status != VF_OK) continue;
    struct bg_point pt;
    background_at_loga(&ba, 0., &pt, &err);
    CHECK_REL(pt.rho[find_species(&ba, "sf")] / (ba.H0 * ba.H0), 0.26, 1e-6, "Omega_sf today across masses");
    background_free(&ba);
  }
}

static void input_errors(void) {
  expect_error(BASE "Omega_sf = 0.2\nOmega_scf = 0.2\nm_sf = 1e-24\n", "the same quantity is given twice");
  expect_error(BASE "Omega_sf = 0.2\nomega_sf = 0.1\nm_sf = 1e-24\n", "the same quantity is given twice");
  expect_error(BASE "Omega_sf = 0.2\nm_sf = 1e-24\nscf_parameters = 1e-24\n", "the same quantity is given twice");
  expect_error(BASE "Omega_sf = 0.2\nm_sf = 0\n", "bad.ini:8: key 'm_sf'");
  expect_error(BASE "Omega_scf = 0.2\nscf_parameters = 1e-30, 1e-16\n", "bad.ini:8: key 'scf_parameters'");
  expect_error(BASE "Omega_scf = 0.2\nscf_parameters = 1e-24\nattractor_ic_scf = no\n", "is not supported");
  expect_error(BASE "omega_sf = -0.01\nm_sf = 1e-24\n", "must not be negative");
}

int main(void) {
  input_errors();
  against_class_sfdm("sfdm_m22", 1e-22);
  against_class_sfdm("sfdm_m24", 1e-24);
  against_class_sfdm("sfdm_m25", 1e-25);
  spellings();
  TEST_END();
}
