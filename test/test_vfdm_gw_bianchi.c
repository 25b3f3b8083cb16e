/* The Bianchi identity on integrated modes (issue 26's second check of the derivation; doc/vfdm-gravitational-waves.md,
 * "The Bianchi identity on the solutions"). A mode imposes the 00 and 0i Einstein equations (h', eta') and every
 * species conserves its energy and momentum; nabla_mu G^mu_nu = 0 then makes the two equations the mode never
 * imposes, the trace (h'') and the traceless k^ k^ one ((k^2 alpha)'), hold along the solution. With
 * pt.history_constraints the histories carry both residuals against FRW's form of the two equations, the
 * derivatives taken along the solution's tangent (perturbations_mode.c, einstein_residuals), over their equation's
 * largest term, and the residuals the mode's system predicts in a sheared background (its 0i shear term and the
 * field's conservation with its background anisotropic stress; zero in FRW):
 *   1. LCDM, default table: below 1e-6 wherever no approximation but tight coupling is on (measured 2.8e-7 trace,
 *      5.0e-7 traceless, k = 0.001, 0.05, 0.5/Mpc), except today's row (one-sided difference at the table's end,
 *      3.3e-6); the massless neutrinos' fluid and radiation streaming do not conserve (3.5e-5, printed);
 *   2. the floor is the background table's interpolation: with 8000 rows instead of 3000 it falls about (8/3)^3 =
 *      19-fold (measured 14 and 18) and today's row is below 1e-6 too (2.7e-7);
 *   3. VFDM in Bianchi I with a live shear, 1e-26 eV before the oscillation (a = 1e-5 ... 1e-4), k = 0.001, 0.05,
 *      0.5/Mpc (outside and inside the horizon), gamma_k = 0, 0.7, pi/2: against FRW's equations the residual is of
 *      first order in the shear (up to 1e-2 at Omega_vf = 0.01, the same per unit shear at 0.0025); less the
 *      predicted one it is of second order (1.9e-5 at 0.01, 1.6e-6 at 0.0025: x12 for a shear 4 times larger)
 *      and below 1e-6 at Omega_vf = 0.001 (7.6e-7, the table's floor there);
 *   4. a heavy field (1e-18 eV, all the dark matter, gamma_k = 0 and pi/2, k = 0.05/Mpc) long past its oscillation:
 *      below 1e-6 again from a = 1e-6 on (4.9e-7 trace, 6.8e-7 traceless, at a = 1.1e-6), as the shear decays.
 * Through the field's oscillation and its cut-off (a ~ 4e-4 at 1e-26 eV) the field's approximations do not conserve
 * and the residuals reach O(1): not checked.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "background.h"
#include "chain.h"
#include "testlib.h"

static int run(const char *extra, struct cosmology *c) {
  char text[4096];
  snprintf(text, sizeof text, "%soutput = mPk\nz_pk = 0\nP_k_max_h/Mpc = 1\n%s", CHAIN_COSMOLOGY, extra);
  vf_err err;
  int status = chain_read_own(text, NULL, c, &err);
  c->pt.history_constraints = 1;
  if (status == VF_OK) status = cosmology_compute(c, &err);
  CHECK(status == VF_OK, "run %s: %s", extra, err.msg);
  return status == VF_OK;
}

/* |sigma_A / conf_H| at a (0 without a field) */
static double shear_over_H(const struct cosmology *c, double a) {
  return chain_species_index(c, "vf") < 0 ? 0 : fabs(chain_vf_shear_over_H(c, a));
}

struct worst {
  double trace, par, a_trace, a_par; /* residual / largest term */
  double left;                       /* the larger of |residual - predicted| / largest term of the two */
  double sum_trace, sum_shear;       /* sums of the trace's and of |sigma_A/H| over the rows */
  int rows;
};

/* The worst residuals over the rows of every history with a in [a_lo, a_hi], whose approximations are among
 * `allowed` (bits of the approx_on column), the last row (today) only if with_today. */
static struct worst worst_of(const struct cosmology *c, double a_lo, double a_hi, int allowed, int with_today) {
  struct worst w = {0};
  for (int i = 0; i < c->pt.n_history; i++) {
    const struct pt_history *h = &c->pt.history[i];
    int ca = history_column(h, "a"), r0 = history_column(h, "trace_residual"), s0 = history_column(h, "trace_scale"), r1 = history_column(h, "par_residual"),
        s1 = history_column(h, "par_scale"), ap = history_column(h, "approx_on"),
        p0 = history_column(h, "trace_predicted"), p1 = history_column(h, "par_predicted");
    CHECK(ca >= 0 && r0 >= 0 && s0 >= 0 && r1 >= 0 && s1 >= 0 && ap >= 0 && p0 >= 0 && p1 >= 0,
          "history %d lacks the constraint columns", i);
    if (ca < 0 || r0 < 0 || s0 < 0 || r1 < 0 || s1 < 0 || ap < 0 || p0 < 0 || p1 < 0) continue;
    for (int j = 0; j < h->n_rows - (with_today ? 0 : 1); j++) {
      const double *r = h->row + (size_t)j * h->n_col;
      if (r[ca] < a_lo || r[ca] > a_hi || ((int)r[ap] & ~allowed) != 0) continue;
      double e0 = fabs(r[r0]) / r[s0], e1 = fabs(r[r1]) / r[s1];
      w.rows++;
      if (!(e0 <= w.trace)) w.trace = e0, w.a_trace = r[ca];
      if (!(e1 <= w.par)) w.par = e1, w.a_par = r[ca];
      w.left = fmax(w.left, fmax(fabs(r[r0] - r[p0]) / r[s0], fabs(r[r1] - r[p1]) / r[s1]));
      w.sum_trace += e0;
      w.sum_shear += shear_over_H(c, r[ca]);
    }
  }
  return w;
}

static void show(const char *what, struct worst w) {
  printf("%-44s %4d rows: trace %.3e (a = %.3g), traceless %.3e (a = %.3g)", what, w.rows, w.trace, w.a_trace, w.par,
         w.a_par);
  if (w.sum_shear > 0) printf(", mean trace / mean |sigma_A/H| %.4g, less the predicted %.3e", w.sum_trace / w.sum_shear,
                              w.left);
  printf("\n");
}

enum { TCA = 1, UFA = 2, RSA = 4, SPECIES = 8, EARLY = 16 };

int main(void) {
  struct cosmology c;
  const char *lcdm = "Omega_cdm = 0.26447\nk_output_values = 0.001, 0.05, 0.5\n";
  /* 1. LCDM */
  if (run(lcdm, &c)) {
    struct worst w = worst_of(&c, 0, 1, TCA, 0), today = worst_of(&c, 0.999999, 1, TCA, 1),
                 fluid = worst_of(&c, 0, 1, TCA | UFA | RSA, 0);
    show("LCDM, no approximation but tca", w);
    show("LCDM, today (one-sided)", today);
    show("LCDM, with ufa and rsa", fluid);
    CHECK(w.rows > 300 && w.trace < 1e-6 && w.par < 1e-6, "LCDM: trace %.3g, traceless %.3g over %d rows", w.trace,
          w.par, w.rows);
    /* 2. the table's floor */
    struct cosmology fine;
    char text[256];
    snprintf(text, sizeof text, "%sperturbations_time_table_size = 8000\n", lcdm);
    if (run(text, &fine)) {
      struct worst f = worst_of(&fine, 0, 1, TCA, 0), ft = worst_of(&fine, 0, 1, TCA, 1);
      show("LCDM, 8000-row table", f);
      show("LCDM, 8000-row table, with today", ft);
      CHECK(ft.trace < 1e-6 && ft.par < 1e-6, "LCDM, fine table, with today: %.3g, %.3g", ft.trace, ft.par);
      CHECK(w.trace > 8 * f.trace && w.par > 8 * f.par, "the floor is not the table's: %.3g -> %.3g, %.3g -> %.3g",
            w.trace, f.trace, w.par, f.par);
    }
    chain_free(&fine);
  }
  chain_free(&c);

  /* 3. a light field with a live shear: first order against FRW's equations, second order less the predicted */
  const char *abundance[3] = {"Omega_cdm = 0.25447\nOmega_vf = 0.01\n", "Omega_cdm = 0.26197\nOmega_vf = 0.0025\n",
                              "Omega_cdm = 0.26347\nOmega_vf = 0.001\n"};
  const char *label[3] = {"1e-26 eV, Omega_vf = 0.01, a = 1e-5 ... 1e-4", "1e-26 eV, Omega_vf = 0.0025, a = 1e-5 ... 1e-4",
                          "1e-26 eV, Omega_vf = 0.001, a = 1e-5 ... 1e-4"};
  struct worst light[3];
  for (int i = 0; i < 3; i++) {
    char text[512];
    snprintf(text, sizeof text, "%sm_vf = 1e-26\ngamma_k = 0, 0.7, 1.5708\nk_output_values = 0.001, 0.05, 0.5\n",
             abundance[i]);
    light[i] = (struct worst){0};
    if (run(text, &c)) {
      light[i] = worst_of(&c, 1e-5, 1e-4, TCA | EARLY, 1);
      show(label[i], light[i]);
      CHECK(light[i].rows > 400 && light[i].left < 0.01 * light[i].trace,
            "%s: the predicted residual leaves %.3g of %.3g", label[i], light[i].left, light[i].trace);
    }
    chain_free(&c);
  }
  CHECK_REL(light[0].sum_trace / light[0].sum_shear, light[1].sum_trace / light[1].sum_shear, 0.05,
            "residual per unit shear, Omega_vf = 0.01 against 0.0025");
  CHECK(light[0].left > 8 * light[1].left, "less the predicted, not of second order in the shear: %.3g -> %.3g",
        light[0].left, light[1].left);
  CHECK(light[2].left < 1e-6, "Omega_vf = 0.001: less the predicted %.3g", light[2].left);

  /* 4. a heavy field long past its oscillation */
  if (run("Omega_cdm = 1e-6\nOmega_vf = 0.26447\nm_vf = 1e-18\ngamma_k = 0, 1.5708\nk_output_values = 0.05\n", &c)) {
    struct worst w = worst_of(&c, 1e-6, 1, TCA | EARLY, 0);
    show("1e-18 eV, a > 1e-6", w);
    CHECK(w.rows > 300 && w.trace < 1e-6 && w.par < 1e-6 && w.left < 1e-6, "1e-18 eV: trace %.3g, traceless %.3g, less "
          "the predicted %.3g", w.trace, w.par, w.left);
  }
  chain_free(&c);
  TEST_END();
}
