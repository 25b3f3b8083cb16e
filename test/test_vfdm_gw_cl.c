/* The sourced gravitational waves' C_l (gw_cl = yes; include/cmb/gw_cl.h, doc/vfdm-gravitational-waves.md, "The
 * sourced waves' C_l"): each scalar mode drives the tensor system (photons' temperature and polarisation,
 * neutrinos) with its wave's source, and the tensor line of sight and harmonic integral give C_l per P_R / 3.
 *   1. A second method for the machinery: driven by the constant S = -k^2/sqrt2 (pt.gw_cl_test_source) from zero,
 *      the wave is sqrt3 (h - h(0)) of the primordial one (the species see h' only, and h - h(0) obeys the
 *      primordial equation with -k^2 h(0) on the right), so its C_l per P_R / 3 are the primordial tensors' per
 *      P_h: against modes = t with r = 1, n_t = n_s - 1, alpha_t = 0 (the driven modes on the scalar k grid,
 *      started at the scalar modes' start from zero; the primordial ones on their own grid from their growing
 *      mode). Measured (l <= 300): TT 0.13 % rms / 0.26 % max, EE 0.14 / 0.27 %, TE 0.08 / 0.15 % (of sqrt(TT EE)),
 *      BB 0.12 / 0.27 %; asked 0.3 % rms, 0.6 % max.
 *   2. Decoupling: at 1e-18 eV (the field oscillates at a ~ 4e-9) the C_l scale as the shear squared, d ln C_l /
 *      d ln(sigma_A/conf_H) between Omega_vf = 0.01 and 0.0025 (sigma ratio 4 at a = 1e-5) measured 2.00000 at every l
 *      (asked 2 to 1e-3); against 1e-24 eV at the same abundance BB is 9e-13 of it (asked < 1e-10). At gamma_k = 0
 *      every C_l is exactly 0 (the source carries sin^2 gamma_k).
 *   3. With t in modes the sourced spectra are added to the primordial tensors' (BB: total = primordial + sourced to
 *      round-off, isotropic and per angle); with one angle with sin gamma_k > 0 the isotropic part is 8/15 of it.
 *   4. The size at 1e-24 eV (Omega_vf = 0.01): BB against r = 0.01 primordial at l = 80, 1.43e-9 at l_max_tensors = 300 (a regression
 *      guard: within a factor 2). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "chain.h"
#include "testlib.h"

static int run(const char *mass, const char *Omega_vf, const char *gammas, const char *extra, int test_source,
               struct cosmology *c) {
  char text[4096];
  double Om = atof(Omega_vf);
  snprintf(text, sizeof text,
           "%sOmega_cdm = %.6f\nOmega_vf = %s\nm_vf = %s\ngamma_k = %s\noutput = tCl, pCl, gw\ngw_cl = yes\n"
           "l_max_scalars = 600\nl_max_tensors = 300\ncl_anisotropy = no\n%s",
           CHAIN_COSMOLOGY, 0.26447 - Om + 1e-6, Omega_vf, mass, gammas, extra);
  vf_err err;
  int status = chain_read_own(text, NULL, c, &err);
  c->pt.gw_cl_test_source = test_source;
  if (status == VF_OK) status = cosmology_compute(c, &err);
  CHECK(status == VF_OK, "run m = %s, Omega_vf = %s, %s: %s", mass, Omega_vf, extra, err.msg);
  return status == VF_OK;
}

static const char *const names[4] = {"TT", "EE", "TE", "BB"};

static void second_method(void) {
  struct cosmology t;
  if (run("1e-18", "0.001", "1.570796326795", "modes = s, t\nr = 1\nn_t = -0.0351\nalpha_t = 0\n", 1, &t)) {
    const struct tensor_cl *p = &t.tc, *s = &t.gwc.angle[0];
    for (int c = 0; c < 4; c++) {
      double mx = 0, rms = 0;
      int n = 0, l_mx = 0;
      for (int l = 2; l <= p->l_max; l++) {
        double ref = c == CL_TE ? sqrt(p->cl[CL_TT][l] * p->cl[CL_EE][l]) : p->cl[c][l];
        double d = fabs(s->cl[c][l] - p->cl[c][l]) / ref;
        rms += d * d;
        n++;
        if (d > mx) mx = d, l_mx = l;
      }
      rms = sqrt(rms / n);
      printf("second method, %s: %.3g %% rms, %.3g %% max (l = %d)\n", names[c], 100 * rms, 100 * mx, l_mx);
      CHECK(rms < 3e-3 && mx < 6e-3, "driven by -k^2/sqrt2 against the primordial tensors, %s: %.3g rms, %.3g max (l = %d)",
            names[c], rms, mx, l_mx);
    }
  }
  chain_free(&t);
}

int main(void) {
  second_method();
  struct cosmology hi, lo, light;
  int ok = run("1e-18", "0.01", "1.570796326795, 0", "", 0, &hi) & run("1e-18", "0.0025", "1.570796326795, 0", "", 0, &lo) &
           run("1e-24", "0.01", "1.570796326795, 0.785398163397", "modes = s, t\nr = 0.01\n", 0, &light);
  if (ok) {
    const double ln_s = log(chain_vf_shear_over_H(&hi, 1e-5) / chain_vf_shear_over_H(&lo, 1e-5));
    double worst = 0, ratio = 0;
    for (int c = 0; c < 4; c++) {
      double zero = 0;
      for (int l = 2; l <= hi.gwc.angle[1].l_max; l++) {
        zero = fmax(zero, fabs(hi.gwc.angle[1].cl[c][l]));
        if (c != CL_TE) worst = fmax(worst, fabs(log(hi.gwc.angle[0].cl[c][l] / lo.gwc.angle[0].cl[c][l]) / ln_s - 2.));
        if (c == CL_BB) ratio = fmax(ratio, hi.gwc.angle[0].cl[c][l] / light.gwc.angle[0].cl[c][l]);
        CHECK_REL(hi.gwc.iso.cl[c][l], 8. / 15. * hi.gwc.angle[0].cl[c][l], 1e-12, "one angle: the isotropic part is 8/15");
      }
      CHECK(zero == 0, "gamma_k = 0: %s up to %g", names[c], zero);
    }
    printf("decoupling: d ln C_l / d ln(sigma/H) - 2 at most %.3g (sigma ratio %.4f); 1e-18 / 1e-24 eV BB at most %.3g\n",
           worst, exp(ln_s), ratio);
    CHECK(fabs(exp(ln_s) - 4.) < 0.1, "the shear ratio %g", exp(ln_s));
    CHECK(worst < 1e-3, "decoupling: the slope in the shear is 2 + %g", worst);
    CHECK(ratio < 1e-10, "decoupling: the heavy field's BB is %g of the light one's", ratio);
    /* the totals: BB has no scalar part unlensed */
    double sum = 0;
    for (int l = 2; l <= light.tc.l_max; l++) {
      sum = fmax(sum, fabs(light.hr.cl[CL_BB][l] - light.tc.cl[CL_BB][l] - light.gwc.iso.cl[CL_BB][l]) / light.hr.cl[CL_BB][l]);
      for (int ia = 0; ia < 2; ia++)
        sum = fmax(sum, fabs(light.cla.hr[ia].cl[CL_BB][l] - light.tc.cl[CL_BB][l] - light.gwc.angle[ia].cl[CL_BB][l]) /
                            light.cla.hr[ia].cl[CL_BB][l]);
    }
    CHECK(sum < 1e-15, "the total BB is the primordial plus the sourced to %g", sum);
    CHECK(light.gwc.angle[0].cl[CL_BB][80] > 0 && light.gwc.iso.cl[CL_BB][80] < light.gwc.angle[0].cl[CL_BB][80],
          "1e-24 eV: BB at l = 80 per angle %g, isotropic %g", light.gwc.angle[0].cl[CL_BB][80], light.gwc.iso.cl[CL_BB][80]);
    const double size = light.gwc.iso.cl[CL_BB][80] / light.tc.cl[CL_BB][80];
    printf("1e-24 eV, Omega_vf = 0.01: BB_gw / BB(r = 0.01) at l = 80: %.3g\n", size);
    CHECK(size > 0.72e-9 && size < 2.9e-9, "1e-24 eV: BB_gw / BB(r = 0.01) at l = 80 = %g (was 1.43e-9)", size);
    /* the note on the k convergence: where modes that saw the oscillation enter (1e-24 eV), not at 1e-18 eV */
    char note_hi[2048], note_light[2048];
    spectra_gw_note(&hi.gw, note_hi, sizeof note_hi);
    spectra_gw_note(&light.gw, note_light, sizeof note_light);
    CHECK(strstr(note_light, "gw_cl: the sourced C_l take modes to k =") != NULL, "1e-24 eV: no gw_cl note in '%s'", note_light);
    CHECK(strstr(note_hi, "gw_cl:") == NULL, "1e-18 eV: a gw_cl note '%s'", note_hi);
  }
  chain_free(&hi);
  chain_free(&lo);
  chain_free(&light);
  TEST_END();
}
