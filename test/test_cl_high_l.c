/* C_l to l = 5000 at our default precision (l_max_scalars = 5000, lensing, HyRec) against CLASS
 * v3.3.4 at cl_ref.pre with l_max_scalars = 5000 (test/data/cl5000_ref.dat, made by
 * test/gen_cl5000_ref.py from the run of test/data/cl5000_ref.ini): unlensed TT, EE for
 * 2500 < l <= 5000, lensed TT, EE for 2 <= l <= 4000, and to 5000 with CLASS's delta_l_max; and
 * the lensed spectra up to l_max_scalars, where CLASS's own (delta_l_max = 1000) are the less
 * accurate ones: l_max_scalars = 4000 against 5000. Measured (rms / max): unlensed TT 0.032 % /
 * 0.087 %, EE 0.010 % / 0.024 %; lensed TT 0.013 % / 0.043 %, EE 0.018 % / 0.11 % (l = 2). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chain.h"
#include "constants.h"
#include "testlib.h"

/* chain.h's reference cosmology with the reference's recombination, HyRec */
#define RUN                                                                                        \
  "h = 0.6736\nT_cmb = 2.7255\nomega_b = 0.02237\nN_ur = 3.046\nYHe = 0.245\n"                     \
  "reio_parametrization = reio_camb\nz_reio = 7.67\nA_s = 2.1e-9\nn_s = 0.9649\nk_pivot = 0.05\n"  \
  "recombination = HyRec\nomega_cdm = 0.12\noutput = tCl, pCl, lCl\nlensing = yes\n"
#define L_REF 5000 /* the CLASS file's last multipole */

struct stat {
  double rms, max;
  int l_at;
};

/* Relative differences of a against b (C_l arrays) over l_lo .. l_hi. */
static struct stat compare(const double *a, const double *b, int l_lo, int l_hi) {
  struct stat s = {0, 0, 0};
  for (int l = l_lo; l <= l_hi; l++) {
    double d = a[l] / b[l] - 1.;
    s.rms += d * d;
    if (fabs(d) > s.max) {
      s.max = fabs(d);
      s.l_at = l;
    }
  }
  s.rms = sqrt(s.rms / (l_hi - l_lo + 1));
  return s;
}

static void check_stat(const char *what, struct stat s, double rms_tol, double max_tol) {
  printf("  %-40s rms %.4f %%  max %.4f %% (l = %d)\n", what, 100 * s.rms, 100 * s.max, s.l_at);
  CHECK(s.rms <= rms_tol && s.max <= max_tol, "%s: rms %.4f %% (<= %.3f %%), max %.4f %% at l = %d (<= %.3f %%)", what,
        100 * s.rms, 100 * rms_tol, 100 * s.max, s.l_at, 100 * max_tol);
}

static void print_stat(const char *what, struct stat s) {
  printf("  %-40s rms %.4f %%  max %.4f %% (l = %d; not checked)\n", what, 100 * s.rms, 100 * s.max, s.l_at);
}

static int run(const char *extra, struct cosmology *c) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s", RUN, extra);
  vf_err err;
  if (chain_compute_own(text, NULL, c, &err) != VF_OK) {
    char reason[1024];
    vf_err_reason(&err, reason, sizeof reason);
    CHECK(0, "chain failed for\n%s: %s", text, reason);
    chain_free(c);
    return 0;
  }
  return 1;
}

/* CLASS's unlensed TT, EE (ref[0], ref[1]) and lensed TT, EE (ref[2], ref[3]) as C_l. */
static int load_class(double ref[4][L_REF + 1]) {
  FILE *f = fopen("test/data/cl5000_ref.dat", "r");
  if (f == NULL) return 0;
  memset(ref, 0, sizeof(double) * 4 * (L_REF + 1));
  char line[512];
  int n = 0;
  while (fgets(line, sizeof line, f)) {
    int l;
    double v[4];
    if (line[0] == '#' || sscanf(line, "%d %lf %lf %lf %lf", &l, &v[0], &v[1], &v[2], &v[3]) != 5 || l < 2 ||
        l > L_REF)
      continue;
    for (int q = 0; q < 4; q++) ref[q][l] = v[q] * 2. * VF_PI / (l * (l + 1.));
    n++;
  }
  fclose(f);
  return n == L_REF - 1;
}

int main(void) {
  static double ref[4][L_REF + 1];
  int loaded = load_class(ref);
  CHECK(loaded, "test/data/cl5000_ref.dat missing or not every l = 2 .. %d", L_REF);
  if (!loaded) TEST_END();
  struct cosmology def, l4;
  if (!run("l_max_scalars = 5000\n", &def)) TEST_END();
  printf("default precision, l_max_scalars = 5000, against CLASS v3.3.4 cl_ref.pre (l_max_scalars = 5000):\n");
  check_stat("unlensed TT, 2500 < l <= 5000", compare(def.hr.cl[CL_TT], ref[0], 2501, 5000), 1e-3, 3e-3);
  check_stat("unlensed EE, 2500 < l <= 5000", compare(def.hr.cl[CL_EE], ref[1], 2501, 5000), 1e-3, 3e-3);
  check_stat("lensed TT, 2 <= l <= 4000", compare(def.le.tt, ref[2], 2, 4000), 1e-3, 3e-3);
  check_stat("lensed EE, 2 <= l <= 4000", compare(def.le.ee, ref[3], 2, 4000), 1e-3, 3e-3);
  /* Beyond l = 4000 CLASS's lensed spectra fall short (2.9 % in TT at l = 5000): its unlensed sum
   * stops at l_max + delta_l_max = 6000, while lensed TT at l draws on phi phi to ~l + 2500. Ours
   * with CLASS's delta_l_max agree with them to 5000 (measured 0.030 % TT, 0.003 % EE at worst over
   * 4000 < l <= 5000); ours at the default reach are checked against themselves below. */
  print_stat("lensed TT, 4000 < l <= 5000", compare(def.le.tt, ref[2], 4001, 5000));
  print_stat("lensed EE, 4000 < l <= 5000", compare(def.le.ee, ref[3], 4001, 5000));
  struct cosmology d1000;
  if (run("l_max_scalars = 5000\ndelta_l_max = 1000\n", &d1000)) {
    printf("delta_l_max = 1000 (CLASS's cl_ref.pre), lensed, against CLASS:\n");
    check_stat("TT, 2 <= l <= 5000", compare(d1000.le.tt, ref[2], 2, 5000), 1e-3, 3e-3);
    check_stat("EE, 2 <= l <= 5000", compare(d1000.le.ee, ref[3], 2, 5000), 1e-3, 3e-3);
    check_stat("TT, 4000 < l <= 5000", compare(d1000.le.tt, ref[2], 4001, 5000), 1e-3, 3e-3);
    check_stat("EE, 4000 < l <= 5000", compare(d1000.le.ee, ref[3], 4001, 5000), 1e-3, 3e-3);
    chain_free(&d1000);
  }

  /* the lensed spectra up to l_max_scalars: lensed TT at l > 3000 draws on phi phi to ~l + 2500,
   * which reaches l_max + delta_l_max, l_max / 2 beyond l_max = 3000 (cl_output.c). Measured at
   * l_max_scalars = 4000 against 5000, TT, EE at worst over l_max - 250 .. l_max: 0.086 %, 0.052 %
   * (0.24 %, 0.14 % with delta_l_max = 1500); below l_max - 250 0.021 %, 0.009 %. */
  if (run("l_max_scalars = 4000\n", &l4)) {
    printf("lensed, l_max_scalars = 4000 against 5000:\n");
    check_stat("TT, 2 <= l <= l_max - 250", compare(l4.le.tt, def.le.tt, 2, 3750), 3e-4, 5e-4);
    check_stat("EE, 2 <= l <= l_max - 250", compare(l4.le.ee, def.le.ee, 2, 3750), 3e-4, 5e-4);
    check_stat("TT, l_max - 250 < l <= l_max", compare(l4.le.tt, def.le.tt, 3751, 4000), 1e-3, 1.5e-3);
    check_stat("EE, l_max - 250 < l <= l_max", compare(l4.le.ee, def.le.ee, 3751, 4000), 1e-3, 1.5e-3);
    chain_free(&l4);
  }
  chain_free(&def);
  TEST_END();
}
