/* Issue 24, item 1: VFDM isocurvature initial conditions (ic = ad, vfi; ic = vfi; include/species/vfdm_iso.h).
 *   1. The mode's superhorizon evolution against its analytic form: a pure vfi run's unit mode (the history holds it;
 *      1e-26 eV, gamma_k = 0, k = 0.0596/Mpc) has delta_L1 = (a/a_osc)(1 + p/6), p = kappa theta (the share f of
 *      matter enters at O(f p) only: Z' = Z - beta X with X = -(2/3) p a on the mode), from two starts (k/aH = 0.05,
 *      0.005).
 *   2. A pure isocurvature run's unlensed C_l (TT, EE, phiphi; per angle and isotropic) and P(k) scale as f_vfi^2
 *      (the lensed ones do not: lensing is quartic), f_vfi = 3 against 1 at 1e-24 eV, to rounding (1e-12): this
 *      checks only the plumbing of the amplitude, since each mode is integrated with unit amplitude and weighted
 *      afterwards (pt_mode_solve; before that the integrator's error control, not exactly scale invariant, made it
 *      1.2e-4). The physics is item 3's and item 1's.
 *   3. Superposition: P[ad + vfi] + P[ad - vfi] = 2 (P[ad] + P[vfi]) (the spectra are quadratic in the mode
 *      amplitudes; with unit modes this checks that a joint run's modes are the single runs', the metric starting
 *      at zero in the pure one, to the spectra's interpolation).
 *   4. Zero amplitude (f_vfi = 0, ic = ad, vfi) is the adiabatic run.
 *   5. Errors: c_ad_vfi missing or |c_ad_vfi| > 1 with ic = ad, vfi; vfi without a vector field; transfer files
 *      (mTk) with |c_ad_vfi| < 1.
 *   7. Partly correlated and uncorrelated in one run (two components, pt->n_comp): P[c = 0] = P[ad] + P[vfi] and
 *      P[c = 0.6] = P[ad] + 0.6 (P[ad + vfi] - P[ad - vfi])/2 + P[vfi] at the modes (1e-26 eV, f_vfi = 0.3, item 3's
 *      runs), to rounding since every run integrates the same unit modes; the unlensed C_l (TT, EE, phiphi, per angle
 *      and isotropic, 1e-24 eV) of c = 0 against those of ad plus item 2's vfi; d P / d ln a_* of c = 0 against the
 *      adiabatic run's (its derivative is the adiabatic one's, its P has the vfi power too).
 *   6. Issue 24, item 2: d ln P / d ln a_* of one run (vf_dpk_dlna_star, epoch_derivative.h) against the two-run
 *      central difference at a_* e^(+-1/2) (1e-26 eV; their second difference is <= 1.6e-4 of P), and 0 at
 *      gamma_k = pi/2. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chain.h"
#include "constants.h"
#include "spectra.h"
#include "testlib.h"

#define K_MODE 0.0596

static const char *const field = "Omega_cdm = 0.000001\nOmega_vf = 0.264470\n";

static int run(const char *extra, struct cosmology *r, int expect_ok, vf_err *err) {
  char text[4096];
  snprintf(text, sizeof text, "%s%s%s", CHAIN_COSMOLOGY, strstr(extra, "Omega_vf") ? "" : field, extra);
  int status = chain_compute_own(text, NULL, r, err);
  if (expect_ok) CHECK(status == VF_OK, "run %s: %s", extra, err->msg);
  return status == VF_OK;
}

/* column `name` of the k_output mode's history at gamma index 0, at a: name / a interpolated in ln a (the mode grows as a) */
static double column_at(const struct cosmology *r, const char *name, double a) {
  return history_at(chain_history(r, 0), name, a, 1);
}

/* 1 */
static void superhorizon(void) {
  static const char *const starts[2] = {"0.05", "0.005"};
  struct cosmology r[2];
  vf_err err;
  int ok = 1;
  for (int s = 0; s < 2; s++) {
    char e[256];
    snprintf(e, sizeof e, "m_vf = 1e-26\ngamma_k = 0\nic = vfi\nf_vfi = 2\nk_output_values = %g\nvf_start_k_over_aH = %s\n",
             K_MODE, starts[s]);
    ok &= run(e, &r[s], 1, &err);
  }
  if (ok) {
    const struct background *ba = &r[0].ba;
    int is = -1;
    for (int s = 0; s < ba->n_species; s++)
      if (strcmp(ba->type[s]->name, "vf") == 0) is = s;
    double a_osc = ba->type[is]->a_osc(ba->data[is]), m = 1e-26 * VF_EV_OVER_INV_MPC, worst = 0, worst_starts = 0;
    /* k tau from 0.06 to 0.11 (the field's variables exist from 0.05 in both runs): the form is first order in p, the
     * residue is the next, ~(k tau)^4 */
    for (double a = 2.3e-6; a < 4.1e-6; a *= 1.1) {
      struct bg_point pt;
      if (background_at_loga(ba, log(a), &pt, &err) != VF_OK) {
        CHECK(0, "%s", err.msg);
        return;
      }
      double kappa = K_MODE * K_MODE / (2. * m * a * pt.conf_H), theta = pt.var[ba->var_offset[is]], p = kappa * theta;
      double analytic = a / a_osc * (1. + p / 6.), got = column_at(&r[0], "delta1L_vf", a);
      double kt = K_MODE * pt.tau, e = fabs(got / analytic - 1) / (kt * kt * kt * kt), e2 = fabs(column_at(&r[1], "delta1L_vf", a) / got - 1);
      printf("a = %.2e, k tau = %.3f: delta_L1 / [S (a/a_osc)(1 + p/6)] - 1 = %+.2e = %.2f (k tau)^4; start 0.005 against "
             "0.05: %.1e\n", a, kt, got / analytic - 1, e, e2);
      worst = fmax(worst, e);
      worst_starts = fmax(worst_starts, e2);
    }
    CHECK(worst <= 1., "superhorizon: %.3g (k tau)^4", worst);
    CHECK(worst_starts <= 3e-5, "two starts: %.3g", worst_starts);
  }
  for (int s = 0; s < 2; s++) chain_free(&r[s]);
}

/* max |a/b/scale - 1| over C_l, 2 <= l <= l_max, of one harmonic */
static double cl_ratio(const struct harmonic *a, const struct harmonic *b, double scale, int l_max) {
  static const int which[3] = {CL_TT, CL_EE, CL_PP};
  double worst = 0;
  for (int j = 0; j < 3; j++)
    for (int l = 2; l <= l_max; l++) worst = fmax(worst, fabs(a->cl[which[j]][l] / (scale * b->cl[which[j]][l]) - 1));
  return worst;
}

/* base with its line "ic = vfi" replaced by ic */
static void with_ic(char *out, size_t size, const char *base, const char *ic) {
  const char *at = strstr(base, "ic = vfi\n");
  snprintf(out, size, "%.*s%s%s", (int)(at - base), base, ic, at + strlen("ic = vfi\n"));
}

/* 2 */
static void scaling(void) {
  struct cosmology r[2];
  vf_err err;
  const char *base = "m_vf = 1e-24\ngamma_k = 0, 1.570796326795\nic = vfi\noutput = tCl, pCl, lCl, mPk\nlensing = yes\n"
                     "l_max_scalars = 600\n";
  char e[2][512];
  snprintf(e[0], sizeof e[0], "%sf_vfi = 1\n", base);
  snprintf(e[1], sizeof e[1], "%sf_vfi = 3\n", base);
  if (run(e[0], &r[0], 1, &err) && run(e[1], &r[1], 1, &err)) {
    double worst = 0;
    for (int g = 0; g < 2; g++) worst = fmax(worst, cl_ratio(&r[1].cla.hr[g], &r[0].cla.hr[g], 9., 600));
    worst = fmax(worst, cl_ratio(&r[1].hr, &r[0].hr, 9., 600));
    double pk = 0;
    for (double k = 1e-4; k < 0.5; k *= 1.1) {
      double p0, p1;
      if (spectra_pk_at(&r[0].sp, k, 0., 0, &p0, &err) != VF_OK || spectra_pk_at(&r[1].sp, k, 0., 0, &p1, &err) != VF_OK)
        break;
      pk = fmax(pk, fabs(p1 / (9. * p0) - 1));
    }
    printf("pure vfi, f_vfi = 3 against 1, 1e-24 eV: C_l / 9 - 1 (TT, EE, phiphi, per angle and isotropic, l <= 600) %.1e, "
           "P %.1e\n", worst, pk);
    CHECK(worst <= 1e-12 && pk <= 1e-12, "amplitude squared: C_l %.3g, P %.3g", worst, pk);
  }
  /* 7: c_ad_vfi = 0 in one run against ad plus vfi (f_vfi = 1, r[0]), the unlensed C_l */
  struct cosmology s[2];
  with_ic(e[0], sizeof e[0], base, "ic = ad\n");
  with_ic(e[1], sizeof e[1], base, "ic = ad, vfi\nc_ad_vfi = 0\nf_vfi = 1\n");
  if (run(e[0], &s[0], 1, &err) && run(e[1], &s[1], 1, &err) && r[0].stage == STAGE_DONE) {
    static const int which[3] = {CL_TT, CL_EE, CL_PP};
    double worst = 0;
    for (int g = 0; g <= 2; g++) {
      const struct harmonic *h0 = g < 2 ? &s[0].cla.hr[g] : &s[0].hr, *h1 = g < 2 ? &s[1].cla.hr[g] : &s[1].hr,
                            *hv = g < 2 ? &r[0].cla.hr[g] : &r[0].hr;
      for (int j = 0; j < 3; j++)
        for (int l = 2; l <= 600; l++)
          worst = fmax(worst, fabs(h1->cl[which[j]][l] / (h0->cl[which[j]][l] + hv->cl[which[j]][l]) - 1));
    }
    printf("one run with c_ad_vfi = 0, 1e-24 eV: unlensed C_l (TT, EE, phiphi, per angle and isotropic) against C_l[ad] + "
           "C_l[vfi]: %.1e\n", worst);
    CHECK(worst <= 1e-12, "c_ad_vfi = 0, C_l: %.3g", worst);
  }
  chain_free(&s[0]);
  chain_free(&s[1]);
  chain_free(&r[0]);
  chain_free(&r[1]);
}

/* 3 and 4 */
static void superposition(void) {
  static const char *const ic[7] = {"ic = ad\n", "ic = ad, vfi\nc_ad_vfi = 1\n", "ic = ad, vfi\nc_ad_vfi = -1\n",
                                    "ic = vfi\n", "ic = ad, vfi\nc_ad_vfi = 1\nf_vfi = 0\n",
                                    "ic = ad, vfi\nc_ad_vfi = 0\n", "ic = ad, vfi\nc_ad_vfi = 0.6\n"};
  struct cosmology r[7];
  vf_err err;
  int ok = 1;
  for (int i = 0; i < 7; i++) {
    char e[512];
    snprintf(e, sizeof e, "m_vf = 1e-26\ngamma_k = 0\noutput = mPk\nz_pk = 0\n%s%s%s", i == 0 ? "" : i == 4 ? "" : "f_vfi = 0.3\n",
             ic[i], i == 0 || i == 5 ? "vf_dpk_dlna_star = yes\n" : "");
    ok &= run(e, &r[i], 1, &err);
  }
  if (ok) {
    double worst = 0, zero = 0;
    for (double k = 1e-4; k < 0.07; k *= 1.05) { /* before the cut-off's first node (P/P_LCDM >= 0.1) */
      double p[5];
      for (int i = 0; i < 5; i++)
        if (spectra_pk_at(&r[i].sp, k, 0., 0, &p[i], &err) != VF_OK) {
          CHECK(0, "%s", err.msg);
          goto done;
        }
      worst = fmax(worst, fabs((p[1] + p[2]) / (2. * (p[0] + p[3])) - 1));
      zero = fmax(zero, fabs(p[4] / p[0] - 1));
    }
    printf("P[ad + vfi] + P[ad - vfi] against 2 (P[ad] + P[vfi]) (f_vfi = 0.3, 1e-26 eV, k < 0.07/Mpc): %.1e; f_vfi = 0 "
           "against ad: %.1e\n", worst, zero);
    CHECK(worst <= 1e-4, "superposition: %.3g", worst);
    CHECK(zero <= 1e-12, "zero amplitude: %.3g", zero);
    /* 7: at the modes themselves (the splines' knots) */
    double unc = 0, part = 0;
    for (int ik = 0; ik < r[0].pt.n_k; ik++) {
      double k = r[0].pt.k[ik], p[7];
      for (int i = 0; i < 7; i++)
        if (spectra_pk_at(&r[i].sp, k, 0., 0, &p[i], &err) != VF_OK) {
          CHECK(0, "%s", err.msg);
          goto done;
        }
      unc = fmax(unc, fabs(p[5] / (p[0] + p[3]) - 1));
      part = fmax(part, fabs(p[6] / (p[0] + 0.6 * (p[1] - p[2]) / 2. + p[3]) - 1));
    }
    printf("one run with c_ad_vfi = 0 against P[ad] + P[vfi] at the %d modes: %.1e; c_ad_vfi = 0.6 against P[ad] + 0.6 "
           "(P[ad + vfi] - P[ad - vfi])/2 + P[vfi]: %.1e\n", r[0].pt.n_k, unc, part);
    CHECK(unc <= 1e-12 && part <= 1e-12, "|c_ad_vfi| < 1 in one run: c = 0 %.3g, c = 0.6 %.3g", unc, part);
    const struct epoch_derivative *ad = &r[0].ed, *c0 = &r[5].ed;
    double d_dpk = 0, d_pk = 0;
    for (int ik = 0; ik < ad->n_k; ik++) {
      double p3;
      if (spectra_pk_at(&r[3].sp, ad->k[ik], 0., 0, &p3, &err) != VF_OK) {
        CHECK(0, "%s", err.msg);
        goto done;
      }
      d_dpk = fmax(d_dpk, fabs(c0->dpk[ik] - ad->dpk[ik]) / ad->pk[ik]);
      d_pk = fmax(d_pk, fabs(c0->pk[ik] / (ad->pk[ik] + p3) - 1));
    }
    printf("d P / d ln a_* with c_ad_vfi = 0 against the adiabatic run's: %.1e of P; its P against P[ad] + P[vfi]: %.1e\n",
           d_dpk, d_pk);
    CHECK(d_dpk <= 1e-12 && d_pk <= 1e-12, "d P / d ln a_*, c_ad_vfi = 0: %.3g, %.3g", d_dpk, d_pk);
  }
done:
  for (int i = 0; i < 7; i++) chain_free(&r[i]);
}

/* 5 */
static void errors(void) {
  static const struct {
    const char *input, *needle;
  } bad[4] = {{"m_vf = 1e-26\nic = ad, vfi\noutput = mPk\n", "c_ad_vfi"},
              {"m_vf = 1e-26\nic = ad, vfi\nc_ad_vfi = 1.5\noutput = mPk\n", "c_ad_vfi"},
              {"m_vf = 1e-26\nOmega_vf = 0\nOmega_cdm = 0.26\nic = vfi\noutput = mPk\n", "vfi"},
              {"m_vf = 1e-26\nic = ad, vfi\nc_ad_vfi = 0.5\noutput = mPk, mTk\n", "mTk"}};
  for (int i = 0; i < 4; i++) {
    struct cosmology r;
    vf_err err;
    int ran = run(bad[i].input, &r, 0, &err);
    CHECK(!ran && strstr(err.msg, bad[i].needle) != NULL, "input %d should fail naming %s: %s", i, bad[i].needle,
          ran ? "it ran" : err.msg);
    chain_free(&r);
  }
}

/* 6 */
static void epoch_derivative(void) {
  const char *base = "m_vf = 1e-26\ngamma_k = 0, 1.570796326795\noutput = mPk\nz_pk = 0\n";
  static const char *const extra[3] = {"vf_dpk_dlna_star = yes\n", "vf_frozen_mode_epoch = 1.6487212707e-8\n",
                                       "vf_frozen_mode_epoch = 6.0653065971e-9\n"};
  struct cosmology r[3];
  vf_err err;
  int ok = 1;
  for (int i = 0; i < 3; i++) {
    char e[512];
    snprintf(e, sizeof e, "%s%s", base, extra[i]);
    ok &= run(e, &r[i], 1, &err);
  }
  if (ok) {
    const struct epoch_derivative *ed = &r[0].ed;
    double worst = 0, biggest = 0, at_pi2 = 0;
    for (int ik = 0; ik < ed->n_k && ed->k[ik] < 0.07; ik++) { /* P/P_LCDM >= 0.1 */
      double k = ed->k[ik], pp, pm;
      for (int g = 0; g < 2; g++) {
        if (spectra_pk_at(&r[1].sp, k, 0., g, &pp, &err) != VF_OK || spectra_pk_at(&r[2].sp, k, 0., g, &pm, &err) != VF_OK) {
          CHECK(0, "%s", err.msg);
          goto done;
        }
        double one = ed->dpk[g * ed->n_k + ik] / ed->pk[g * ed->n_k + ik], two = (pp - pm) / ed->pk[g * ed->n_k + ik];
        if (g == 0) {
          worst = fmax(worst, fabs(one - two));
          biggest = fmax(biggest, fabs(one));
        } else {
          at_pi2 = fmax(at_pi2, fabs(one));
        }
      }
    }
    printf("d ln P / d ln a_* of one run against two runs at a_* e^(+-1/2), 1e-26 eV, gamma_k = 0, k < 0.07/Mpc: %.1e "
           "(|d ln P / d ln a_*| up to %.2e); at gamma_k = pi/2: %.1e\n", worst, biggest, at_pi2);
    CHECK(worst <= 1e-4 && biggest > 1e-3, "one run against two: %.3g (largest %.3g)", worst, biggest);
    CHECK(at_pi2 <= 1e-12, "gamma_k = pi/2: %.3g", at_pi2);
  }
done:
  for (int i = 0; i < 3; i++) chain_free(&r[i]);
}

int main(void) {
  epoch_derivative();
  superhorizon();
  scaling();
  superposition();
  errors();
  TEST_END();
}
