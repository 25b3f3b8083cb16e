/* Thermodynamics against CLASS v3.3.4 (RECFAST, reio_camb) for the reference lcdm.ini
 * (test/data/lcdm_thermodynamics.dat and CLASS's printout), tau_reio as input, a second cosmology
 * against exact limits and against itself at tighter precision, input errors, output, threads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "background.h"
#include "constants.h"
#include "input.h"
#include "recfast.h"
#include "testlib.h"
#include "thermodynamics.h"

/* CLASS v3.3.4's printout for lcdm.ini */
#define REF_Z_STAR 1088.789990
#define REF_RS_STAR 144.537121
#define REF_Z_DRAG 1059.883402
#define REF_RS_DRAG 147.104154
#define REF_TAU_REIO 0.054329

static double now_ms(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return 1e3 * t.tv_sec + 1e-6 * t.tv_nsec;
}

/* Background and thermodynamics from ini text (file NULL) or a file, with extra text after it. */
static int make(const char *file, const char *text, struct background *ba, struct thermodynamics *th,
                vf_err *err) {
  struct ini ini;
  ini_init(&ini);
  int status = VF_OK;
  if (file) status = ini_load_file(&ini, file, err);
  if (status == VF_OK && text) status = ini_load_string(&ini, text, "<test>", err);
  if (status == VF_OK) status = input_read_background(&ini, ba, err);
  if (status == VF_OK) status = background_init(ba, err);
  if (status == VF_OK) status = thermodynamics_read(th, &ini, err);
  if (status == VF_OK) status = thermodynamics_init(ba, th, err);
  ini_free(&ini);
  return status;
}

static void against_class(void) {
  vf_err err;
  struct background ba;
  struct thermodynamics th;
  int status = make("test/data/lcdm.ini", NULL, &ba, &th, &err);
  CHECK(status == VF_OK, "lcdm.ini: %s", err.msg);
  if (status != VF_OK) return;

  CHECK_REL(th.z_star, REF_Z_STAR, 2e-4, "z_* (maximum of the visibility)");
  CHECK_REL(th.rs_star, REF_RS_STAR, 2e-4, "r_s(z_*) [Mpc]");
  CHECK_REL(th.z_drag, REF_Z_DRAG, 2e-4, "z_drag");
  CHECK_REL(th.rs_drag, REF_RS_DRAG, 2e-4, "r_s(z_drag) [Mpc]");
  CHECK_REL(th.tau_reio, REF_TAU_REIO, 3e-3, "tau_reio");
  printf("z_* %.6f (CLASS %.6f, %.1e), r_s %.6f (%.1e), z_drag %.6f (%.1e), r_drag %.6f (%.1e), tau_reio %.6f "
         "(%.1e)\n",
         th.z_star, REF_Z_STAR, th.z_star / REF_Z_STAR - 1, th.rs_star, th.rs_star / REF_RS_STAR - 1, th.z_drag,
         th.z_drag / REF_Z_DRAG - 1, th.rs_drag, th.rs_drag / REF_RS_DRAG - 1, th.tau_reio,
         th.tau_reio / REF_TAU_REIO - 1);

  FILE *f = fopen("test/data/lcdm_thermodynamics.dat", "r");
  CHECK(f != NULL, "cannot open test/data/lcdm_thermodynamics.dat");
  if (f == NULL) {
    thermodynamics_free(&th);
    return;
  }
  /* worst relative differences: x_e (z <= 8000), Tb, kappa' (z <= 8000), g near its peak, c_b^2
   * (z >= 10: it changes sign where reionisation heats the gas), drag optical depth; e^-kappa
   * absolute */
  enum { XE, TB, DK, G, CB2, TAUD, EMK, N_Q };
  const char *names[N_Q] = {"x_e", "Tb", "kappa'", "g (g > g_max/100)", "c_b^2", "kappa_b", "e^-kappa (abs.)"};
  const double tol[N_Q] = {3e-3, 3e-3, 3e-3, 3e-3, 3e-3, 3e-3, 1e-4};
  double worst[N_Q] = {0}, where[N_Q] = {0};
  char line[1024];
  int rows = 0, hint = 0;
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '#') continue;
    double z, xe, dk, emk, g, Tb, cb2, taud;
    if (sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %lf", &z, &xe, &dk, &emk, &g, &Tb, &cb2, &taud) != 8) continue;
    struct thermo_point pt;
    if (thermodynamics_at_z_hint(&th, z, &hint, &pt, &err) != VF_OK) {
      CHECK(0, "at z = %g: %s", z, err.msg);
      break;
    }
    rows++;
    double d[N_Q] = {fabs(pt.x_e / xe - 1), fabs(pt.Tb / Tb - 1), fabs(pt.dkappa / dk - 1),
                     g > 5e-5 ? fabs(pt.g / g - 1) : 0, z >= 10 ? fabs(pt.cb2 / cb2 - 1) : 0,
                     taud > 0 ? fabs(pt.tau_d / taud - 1) : 0, fabs(pt.exp_m_kappa - emk)};
    if (z > 8000) d[XE] = d[DK] = 0;
    for (int q = 0; q < N_Q; q++)
      if (d[q] > worst[q]) worst[q] = d[q], where[q] = z;
  }
  fclose(f);
  CHECK(rows > 1800, "only %d reference rows read", rows);
  for (int q = 0; q < N_Q; q++) {
    CHECK(worst[q] <= tol[q], "%s differs from CLASS by %.3g at z = %g (tolerance %.3g)", names[q], worst[q],
          where[q], tol[q]);
    printf("  %-18s worst %.2e at z = %g\n", names[q], worst[q], where[q]);
  }
  /* the visibility peak is where our g peaks: dg = 0 there */
  struct thermo_point pt;
  CHECK(thermodynamics_at_z(&th, th.z_star, &pt, &err) == VF_OK, "%s", err.msg);
  CHECK(fabs(pt.dg) < 1e-8 * pt.g * pt.dkappa, "dg = %g at the visibility peak (g = %g)", pt.dg, pt.g);

  /* timing, printed (a loaded machine would fail a timed check): the best of three */
  double best = 1e9;
  for (int rep = 0; rep < 3; rep++) {
    struct thermodynamics th2 = th;
    th2.lnz = th2.col = th2.d2col = NULL;
    th2.verbose = 0;
    double t0 = now_ms();
    int s = thermodynamics_init(&ba, &th2, &err);
    double ms = now_ms() - t0;
    CHECK(s == VF_OK, "%s", err.msg);
    thermodynamics_free(&th2);
    if (ms < best) best = ms;
  }
  printf("thermodynamics stage: %.2f ms (best of 3; target under 50 ms; timing is the benchmark's business)\n", best);
  thermodynamics_free(&th);
  background_free(&ba);
}

/* tau_reio given: z_reio found, and the optical depth read back from the table agrees. */
static void tau_reio_input(void) {
  vf_err err;
  struct background ba;
  struct thermodynamics th;
  int status = make(NULL,
                    "h = 0.6736\nT_cmb = 2.7255\nomega_b = 0.02237\nN_ur = 3.046\nomega_cdm = 0.12\nYHe = 0.245\n"
                    "tau_reio = 0.054329\n",
                    &ba, &th, &err);
  CHECK(status == VF_OK, "tau_reio input: %s", err.msg);
  if (status != VF_OK) return;
  CHECK(th.reio_from_tau, "tau_reio given but not used");
  CHECK_REL(th.z_reio, 7.67, 1e-3, "z_reio found for CLASS's tau_reio");
  struct thermo_point pt;
  CHECK(thermodynamics_at_z(&th, th.z_reio_start, &pt, &err) == VF_OK, "%s", err.msg);
  CHECK_REL(-log(pt.exp_m_kappa), 0.054329, 1e-4, "optical depth to the start of reionisation");
  printf("tau_reio = 0.054329 -> z_reio = %.5f (CLASS: 7.67 gives %.6f)\n", th.z_reio, REF_TAU_REIO);
  thermodynamics_free(&th);
  background_free(&ba);
}

/* Another cosmology: exact limits, and its own convergence under tighter precision. */
static void other_cosmology(void) {
  const char *text = "h = 0.72\nT_cmb = 2.9\nomega_b = 0.031\nN_ur = 3.046\nomega_cdm = 0.10\nYHe = 0.21\n"
                     "z_reio = 10.5\nreionization_width = 0.7\n";
  vf_err err;
  struct background ba;
  struct thermodynamics th, fine;
  int status = make(NULL, text, &ba, &th, &err);
  CHECK(status == VF_OK, "other cosmology: %s", err.msg);
  if (status != VF_OK) return;
  const double fHe = 0.21 / (3.9715 * 0.79), T0 = 2.9;

  /* tighter precision: integration tolerance 100 times smaller, nodes twice as dense */
  fine = th;
  fine.lnz = fine.col = fine.d2col = NULL;
  fine.pr.rtol /= 100;
  fine.pr.dz_low /= 2;
  fine.pr.dlnz_mid /= 2;
  fine.pr.dlnz_high /= 2;
  status = thermodynamics_init(&ba, &fine, &err);
  CHECK(status == VF_OK, "fine precision: %s", err.msg);
  if (status != VF_OK) return;
  CHECK_REL(th.z_star, fine.z_star, 1e-6, "z_* against tighter precision");
  CHECK_REL(th.z_drag, fine.z_drag, 1e-6, "z_drag against tighter precision");
  CHECK_REL(th.tau_reio, fine.tau_reio, 1e-5, "tau_reio against tighter precision");
  double worst_xe = 0, worst_T = 0;
  for (double lz = 0.01; lz < log(2e6); lz += 0.003) {
    double z = expm1(lz);
    struct thermo_point a, b;
    if (thermodynamics_at_z(&th, z, &a, &err) != VF_OK || thermodynamics_at_z(&fine, z, &b, &err) != VF_OK) {
      CHECK(0, "%s", err.msg);
      break;
    }
    worst_xe = fmax(worst_xe, fabs(a.x_e / b.x_e - 1));
    worst_T = fmax(worst_T, fabs(a.Tb / b.Tb - 1));
  }
  CHECK(worst_xe < 1e-4, "x_e changes by %.2g at tighter precision", worst_xe);
  CHECK(worst_T < 1e-4, "Tb changes by %.2g at tighter precision", worst_T);
  printf("other cosmology: z_* %.4f, z_drag %.4f, tau_reio %.5f; tighter precision changes x_e by %.1e, Tb by "
         "%.1e\n",
         th.z_star, th.z_drag, th.tau_reio, worst_xe, worst_T);

  /* limits: fully ionised and Tb = T_cmb (1+z) early; He II -> He III recombination by Saha (the
   * He++ fraction y from x_e y/(1 - y) = S, H and He+ fully ionised: a quadratic in x_e); helium
   * and hydrogen reionised today */
  struct thermo_point pt;
  CHECK(thermodynamics_at_z(&th, 1e6, &pt, &err) == VF_OK, "%s", err.msg);
  CHECK_REL(pt.x_e, 1 + 2 * fHe, 1e-9, "x_e fully ionised at z = 1e6");
  CHECK_REL(pt.Tb, T0 * (1 + 1e6), 1e-7, "Tb = Tr at z = 1e6 (Tr - Tb = Tr H / Gamma_Compton)");
  CHECK_REL(pt.cb2, 4. / 3. * pt.w_b, 1e-6, "c_b^2 = 4/3 w_b while Tb ∝ 1/a");
  const double me = 9.10938215e-31, kB = 1.3806504e-23, hP = 6.62606896e-34, c = 2.99792458e8;
  const double mH = 1.673575e-27, G = 6.67428e-11, Mpc = 3.085677581282e22;
  double nH0 = 3 * pow(1e5 / Mpc, 2) * 0.031 * (1 - 0.21) / (8 * VF_PI * G * mH);
  for (double z = 6000; z <= 9000; z += 1000) {
    double T = T0 * (1 + z), n = nH0 * pow(1 + z, 3);
    double S = pow(2 * VF_PI * me * kB * T / (hP * hP), 1.5) * exp(-hP * c * 4.389088863e7 / (kB * T)) / n;
    double x = 0.5 * (sqrt(pow(S - 1 - fHe, 2) + 4 * (1 + 2 * fHe) * S) - (S - 1 - fHe));
    CHECK(thermodynamics_at_z(&th, z, &pt, &err) == VF_OK, "%s", err.msg);
    CHECK_REL(pt.x_e, x, 1e-5, "x_e against the He II Saha equation");
  }
  CHECK(thermodynamics_at_z(&th, 0, &pt, &err) == VF_OK, "%s", err.msg);
  CHECK_REL(pt.x_e, 1 + 2 * fHe, 1e-6, "x_e today, H and He fully reionised");
  /* recombination is done by z = 200 and x_e freezes out near 2e-4 */
  CHECK(thermodynamics_at_z(&th, 200, &pt, &err) == VF_OK, "%s", err.msg);
  CHECK(pt.x_e > 1e-4 && pt.x_e < 1e-3, "x_e = %g at z = 200", pt.x_e);
  /* the rate equations take over from Saha without a jump */
  double z_ode = th.pr.T_ode_start / T0 - 1;
  struct thermo_point above, below;
  CHECK(thermodynamics_at_z(&th, z_ode * (1 + 1e-3), &above, &err) == VF_OK, "%s", err.msg);
  CHECK(thermodynamics_at_z(&th, z_ode * (1 - 1e-3), &below, &err) == VF_OK, "%s", err.msg);
  CHECK(fabs(above.x_e - below.x_e) < 1e-6, "x_e jumps by %g where the rate equations start",
        above.x_e - below.x_e);

  /* e^-kappa, g = (e^-kappa)', kappa' = -(dkappa/dtau) and the tabulated derivatives are one history:
   * centred differences in tau */
  double z = 1100, dz = 0.05;
  struct thermo_point p0, pm, pp;
  CHECK(thermodynamics_at_z(&th, z, &p0, &err) == VF_OK && thermodynamics_at_z(&th, z - dz, &pm, &err) == VF_OK &&
            thermodynamics_at_z(&th, z + dz, &pp, &err) == VF_OK,
        "%s", err.msg);
  double dtau = pm.tau - pp.tau;
  CHECK_REL((pm.exp_m_kappa - pp.exp_m_kappa) / dtau, p0.g, 1e-5, "g = d(e^-kappa)/dtau");
  CHECK_REL((pm.dkappa - pp.dkappa) / dtau, p0.ddkappa, 1e-4, "kappa'' = d(kappa')/dtau");
  CHECK_REL((pm.g - pp.g) / dtau, p0.dg, 1e-3, "g' = dg/dtau");
  CHECK_REL((pm.cb2 - pp.cb2) / dtau, p0.dcb2, 1e-4, "(c_b^2)' = d(c_b^2)/dtau");
  CHECK_REL(-(pm.Tb - pp.Tb) / (2 * dz), p0.dTb_dz, 1e-5, "dTb/dz");
  thermodynamics_free(&th);
  thermodynamics_free(&fine);
  background_free(&ba);
}

static void expect_error(const char *text, const char *fragment) {
  struct ini ini;
  ini_init(&ini);
  vf_err err;
  struct thermodynamics th;
  int status = ini_load_string(&ini, text, "bad.ini", &err);
  CHECK(status == VF_OK, "%s", err.msg);
  status = thermodynamics_read(&th, &ini, &err);
  CHECK(status == VF_ERR && strstr(err.msg, fragment) != NULL, "'%s' should fail mentioning '%s', got: %s",
        text, fragment, status == VF_ERR ? err.msg : "success");
  ini_free(&ini);
}

static void input_errors(void) {
  expect_error("h = 0.7\nYHe = 1.2\n", "bad.ini:2: key 'YHe'");
  expect_error("YHe = -0.1\n", "bad.ini:1: key 'YHe'");
  expect_error("YHe = BBNx\n", "bad.ini:1: key 'YHe'"); /* YHe = BBN works: test/test_bbn.c */
  expect_error("recombination = cosmorec\n", "bad.ini:1: key 'recombination'");
  expect_error("reio_parametrization = reio_bins_tanh\n", "unsupported");
  expect_error("z_reio = 7\ntau_reio = 0.05\n", "given twice");
  expect_error("z_reio = -1\n", "bad.ini:1: key 'z_reio'");
  expect_error("tau_reio = 0\n", "bad.ini:1: key 'tau_reio'");
  expect_error("reio_parametrization = reio_none\ntau_reio = 0.05\n", "reio_none");
  expect_error("reionization_width = 0\n", "reionization_width");
  expect_error("tol_thermo_integration = 1\n", "tol_thermo_integration");

  /* a reionisation that starts above the table's linear part, and an impossible tau_reio */
  vf_err err;
  struct background ba;
  struct thermodynamics th;
  const char *base = "h = 0.6736\nomega_b = 0.02237\nomega_cdm = 0.12\nN_ur = 3.046\n";
  char text[512];
  snprintf(text, sizeof text, "%sz_reio = 60\n", base);
  CHECK(make(NULL, text, &ba, &th, &err) == VF_ERR && strstr(err.msg, "reionization_z_start_max"),
        "z_reio = 60 should fail: %s", err.msg);
  background_free(&ba);
  snprintf(text, sizeof text, "%stau_reio = 0.0001\n", base);
  CHECK(make(NULL, text, &ba, &th, &err) == VF_ERR && strstr(err.msg, "tau_reio = 0.0001 is below"),
        "tau_reio = 1e-4 should fail: %s", err.msg);
  background_free(&ba);
}

/* Output file layout, lookups outside the table, lookups from several threads. */
static void output_and_lookups(void) {
  vf_err err;
  struct background ba;
  struct thermodynamics th;
  int status = make(NULL,
                    "h = 0.6736\nT_cmb = 2.7255\nomega_b = 0.02237\nN_ur = 3.046\nomega_cdm = 0.12\nYHe = 0.245\n"
                    "reio_parametrization = reio_none\n",
                    &ba, &th, &err);
  CHECK(status == VF_OK, "%s", err.msg);
  if (status != VF_OK) return;
  CHECK(th.tau_reio == 0, "no reionisation, but tau_reio = %g", th.tau_reio);
  struct thermo_point pt;
  CHECK(thermodynamics_at_z(&th, 0, &pt, &err) == VF_OK && pt.x_e < 1e-3, "x_e today without reionisation: %g",
        pt.x_e);
  CHECK(thermodynamics_at_z(&th, -0.1, &pt, &err) == VF_ERR, "z = -0.1 should fail");
  CHECK(thermodynamics_at_z(&th, 2 * th.z_max, &pt, &err) == VF_ERR, "z beyond the table should fail");

  const char *path = "build/test_thermodynamics_out.dat";
  CHECK(thermodynamics_write(&th, &ba, path, 1, &err) == VF_OK, "%s", err.msg);
  FILE *f = fopen(path, "r");
  CHECK(f != NULL, "cannot read back %s", path);
  if (f) {
    char line[1024], title[1024] = "";
    int rows = 0;
    double z0 = -1;
    while (fgets(line, sizeof line, f)) {
      if (line[0] == '#') {
        strcpy(title, line);
        continue;
      }
      if (rows++ == 0) sscanf(line, "%*f %lf", &z0);
    }
    fclose(f);
    /* CLASS's last header line, character for character */
    const char *ref = "#    1:scale factor a         2:z                      3:conf. time [Mpc]       4:x_e               "
                      "     5:kappa' [Mpc^-1]        6:exp(-kappa)            7:g [Mpc^-1]             8:Tb [K]            "
                      "     9:dTb [K]               10:w_b                   11:c_b^2                 12:kappa_b           "
                      " \n";
    CHECK(strcmp(title, ref) == 0, "column titles differ from CLASS's:\n%s%s", title, ref);
    CHECK(rows == th.n && z0 == 0, "%d rows from z = %g (expected %d from 0)", rows, z0, th.n);
    remove(path);
  }

  /* the same lookups from several threads, each with its own hint, give the serial answers */
  enum { N_Z = 4000 };
  static double serial[N_Z], parallel[N_Z];
  for (int i = 0; i < N_Z; i++) {
    thermodynamics_at_z(&th, expm1(i * 1e-3 * 3), &pt, &err);
    serial[i] = pt.g + pt.cb2 + pt.dkappa;
  }
  int failures = 0;
#pragma omp parallel for schedule(static, 7) reduction(+ : failures)
  for (int i = 0; i < N_Z; i++) {
    int hint = 0;
    struct thermo_point p;
    vf_err e;
    if (thermodynamics_at_z_hint(&th, expm1(i * 1e-3 * 3), &hint, &p, &e) != VF_OK) failures++;
    parallel[i] = p.g + p.cb2 + p.dkappa;
  }
  CHECK(failures == 0, "%d parallel lookups failed", failures);
  CHECK(memcmp(serial, parallel, sizeof serial) == 0, "parallel lookups differ from serial ones");
  thermodynamics_free(&th);
  background_free(&ba);
}

int main(void) {
  against_class();
  tau_reio_input();
  other_cosmology();
  input_errors();
  output_and_lookups();
  TEST_END();
}
