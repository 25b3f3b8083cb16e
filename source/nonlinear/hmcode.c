/* HMcode-2016, HMcode-2020 and HMcode-2020 with baryonic feedback: see hmcode.h. Equations from
 * Mead et al. 2015 (arXiv:1505.07833), 2016 (arXiv:1602.02154), 2017 (arXiv:1606.05345, delta_c and
 * Delta_v) and 2021 (arXiv:2009.01858); each is named where it is used. */
#include "hmcode.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hmcode_halo.h"
#include "ode.h"
#include "root.h"
#include "constants.h"
#include "spline.h"

/* 3 H0^2 / (8 pi G) for H0 = 100 km/s/Mpc, in Msun/h per (Mpc/h)^3 */
#define HM_RHO_CRIT 2.77536627e11
/* the redshift "infinity" of the dark-energy correction of the concentrations (Dolag et al. 2004 as
 * Mead et al. 2015 eq. 25 and 2021 eq. 22 use it) */
#define HM_Z_DOLAG 10.0
/* Bullock et al. (2001): haloes form when a fraction 0.01 of their mass has collapsed */
#define HM_F_FORM 0.01
/* the growth tables begin here, deep in matter domination of the no-radiation background */
#define HM_A_MIN 1e-5
#define HM_N_A 160

void hmcode_feedback_params(enum hmcode_feedback model, double *eta_0, double *c_min) {
  /* Mead et al. 2015 table 4 (A_B, eta_0) and 2016 (emu_dmonly) */
  static const double tab[][2] = {{0.603, 3.13}, {0.603, 3.13}, {0.64, 3.43},
                                  {0.68, 3.91},  {0.76, 2.32},  {0.70, 3.01}};
  *eta_0 = tab[model][0];
  *c_min = tab[model][1];
}

static const char *const feedback_names[] = {"nofeedback", "emu_dmonly", "owls_dmonly",
                                             "owls_ref",   "owls_agn",   "owls_dblim"};

int hmcode_feedback_from_name(const char *name, enum hmcode_feedback *model, vf_err *err) {
  for (int i = 0; i < 6; i++)
    if (strcmp(name, feedback_names[i]) == 0) {
      *model = (enum hmcode_feedback)i;
      return VF_OK;
    }
  VF_FAIL(err, "feedback model = '%s': expected nofeedback, emu_dmonly, owls_dmonly, owls_ref, "
          "owls_agn or owls_dblim", name);
}

static const char *version_name(enum hmcode_version v) {
  return v == HMCODE_2016 ? "2016" : v == HMCODE_2020 ? "2020" : "2020_baryonic_feedback";
}

int hmcode_version_from_name(const char *name, enum hmcode_version *version, vf_err *err) {
  if (strcmp(name, "2016") == 0) *version = HMCODE_2016;
  else if (strcmp(name, "2020") == 0) *version = HMCODE_2020;
  else if (strcmp(name, "2020_baryonic_feedback") == 0) *version = HMCODE_2020_FEEDBACK;
  else VF_FAIL(err, "hmcode_version = '%s': expected 2016, 2020 or 2020_baryonic_feedback", name);
  return VF_OK;
}

struct hmcode_precision hmcode_default_precision(void) {
  return (struct hmcode_precision){
      .dlnR = 0.08, .M_min = 1e2, .nu_max = 9.0, .k_max_extrap = 1e4, .rtol = 1e-8};
}

/* ---- the no-radiation background and the growth ---- */

struct bg {
  double Om, Ok, Ode, w0, wa;
};

/* E^2 = H^2/H0^2 and d ln E^2 / d ln a */
static void bg_E2(const struct bg *b, double a, double *E2, double *dlnE2) {
  double X = pow(a, -3.0 * (1.0 + b->w0 + b->wa)) * exp(-3.0 * b->wa * (1.0 - a));
  double w = b->w0 + b->wa * (1.0 - a);
  double m = b->Om / (a * a * a), k = b->Ok / (a * a), de = b->Ode * X;
  *E2 = m + k + de;
  if (dlnE2) *dlnE2 = (-3.0 * m - 2.0 * k - 3.0 * (1.0 + w) * de) / *E2;
}

/* y = (g, dg/dln a, G) in t = ln a: g'' + (2 + dlnH/dlna) g' = (3/2) Omega_m(a) g, G' = g */
static int growth_rhs(double t, const double *y, double *dy, void *params, vf_err *err) {
  (void)err;
  const struct bg *b = params;
  double a = exp(t), E2, dlnE2;
  bg_E2(b, a, &E2, &dlnE2);
  double om = b->Om / (a * a * a) / E2;
  dy[0] = y[1];
  dy[1] = -(2.0 + 0.5 * dlnE2) * y[1] + 1.5 * om * y[0];
  dy[2] = y[0];
  return VF_OK;
}

static int growth_table(const struct bg *b, double rtol, int n, const double *ln_a, double *ln_g,
                        double *ln_G, vf_err *err) {
  double y[3] = {HM_A_MIN, HM_A_MIN, HM_A_MIN}; /* g = a early, and G = int_0^a g da/a = a */
  double *yout = malloc(3 * (size_t)n * sizeof *yout);
  VF_CHECK(err, yout != NULL, "HMcode: out of memory (growth)");
  struct ode_options opt = ode_default_options();
  opt.rtol = rtol;
  opt.atol = 1e-12 * HM_A_MIN;
  int status = ode_integrate(&ode_dopri5, 3, growth_rhs, NULL, (void *)b, log(HM_A_MIN), 0.0, y,
                             &opt, n, ln_a, yout, NULL, NULL, err);
  if (status == VF_OK)
    for (int i = 0; i < n; i++) {
      ln_g[i] = log(yout[3 * i]);
      ln_G[i] = log(yout[3 * i + 2]);
    }
  free(yout);
  if (status != VF_OK) vf_err_push(err, __FILE__, __LINE__, __func__);
  return status;
}

static int growth_at(const struct hmcode *hm, double a, int lcdm, double *g, double *G, vf_err *err);

int hmcode_init(const struct hmcode_cosmo *co, const struct hmcode_params *par,
                const struct hmcode_precision *pr, struct hmcode *hm, vf_err *err) {
  *hm = (struct hmcode){0};
  VF_CHECK(err, co->h > 0, "HMcode: h = %g must be > 0", co->h);
  VF_CHECK(err, co->Omega_m > 0 && co->Omega_b >= 0 && co->Omega_cdm >= 0 && co->Omega_nu >= 0,
           "HMcode: Omega_m = %g, Omega_b = %g, Omega_cdm = %g, Omega_nu = %g must be >= 0 (Omega_m "
           "> 0)", co->Omega_m, co->Omega_b, co->Omega_cdm, co->Omega_nu);
  VF_CHECK(err, fabs(co->Omega_cdm + co->Omega_b + co->Omega_nu - co->Omega_m) < 1e-6 * co->Omega_m,
           "HMcode: Omega_m = %.8g differs from Omega_cdm + Omega_b + Omega_nu = %.8g",
           co->Omega_m, co->Omega_cdm + co->Omega_b + co->Omega_nu);
  VF_CHECK(err, co->Omega_nu < co->Omega_m, "HMcode: f_nu = Omega_nu / Omega_m = %g must be < 1",
           co->Omega_nu / co->Omega_m);
  VF_CHECK(err, co->T_cmb > 0 && co->n_s > 0, "HMcode: T_cmb = %g and n_s = %g must be > 0",
           co->T_cmb, co->n_s);
  VF_CHECK(err, par->version >= HMCODE_2016 && par->version <= HMCODE_2020_FEEDBACK,
           "HMcode: unknown version %d", (int)par->version);
  if (par->version == HMCODE_2016)
    VF_CHECK(err, par->c_min > 0 && par->eta_0 >= 0,
             "HMcode-2016: c_min = %g must be > 0 and eta_0 = %g >= 0", par->c_min, par->eta_0);
  hm->co = *co;
  hm->par = *par;
  hm->pr = pr ? *pr : hmcode_default_precision();
  if (par->version == HMCODE_2020_FEEDBACK && (par->log10_T_heat < 7.6 || par->log10_T_heat > 8.3))
    snprintf(hm->note, sizeof hm->note,
             "log10T_heat_hmcode = %g is outside the range of the fit of Mead et al. 2021 (7.6 to "
             "8.3): the baryonic feedback response there is an extrapolation", par->log10_T_heat);

  int n = HM_N_A;
  hm->n_a = n;
  VF_ALLOC(err, hm->ln_a, n);
  VF_ALLOC(err, hm->ln_g, n);
  VF_ALLOC(err, hm->d2_ln_g, n);
  VF_ALLOC(err, hm->d2_ln_a_of_ln_g, n);
  VF_ALLOC(err, hm->ln_G, n);
  VF_ALLOC(err, hm->d2_ln_G, n);
  VF_ALLOC(err, hm->ln_g_lcdm, n);
  VF_ALLOC(err, hm->d2_ln_g_lcdm, n);
  double *tmp;
  VF_ALLOC(err, tmp, n);
  for (int i = 0; i < n; i++) hm->ln_a[i] = log(HM_A_MIN) * (1.0 - (double)i / (n - 1));
  hm->ln_a[n - 1] = 0.0;
  struct bg b = {co->Omega_m, co->Omega_k, co->Omega_de, co->w0, co->wa};
  struct bg bl = {co->Omega_m, 0.0, 1.0 - co->Omega_m, -1.0, 0.0};
  int status = VF_OK;
  VF_TRY_GOTO(err, growth_table(&b, hm->pr.rtol, n, hm->ln_a, hm->ln_g, hm->ln_G, err), status, done);
  VF_TRY_GOTO(err, growth_table(&bl, hm->pr.rtol, n, hm->ln_a, hm->ln_g_lcdm, tmp, err), status,
              done);
  VF_TRY_GOTO(err, spline_init1(hm->ln_a, hm->ln_g, n, SPLINE_NOT_A_KNOT, hm->d2_ln_g, err), status,
              done);
  VF_TRY_GOTO(err, spline_init1(hm->ln_g, hm->ln_a, n, SPLINE_NOT_A_KNOT, hm->d2_ln_a_of_ln_g, err),
              status, done);
  VF_TRY_GOTO(err, spline_init1(hm->ln_a, hm->ln_G, n, SPLINE_NOT_A_KNOT, hm->d2_ln_G, err), status,
              done);
  VF_TRY_GOTO(err, spline_init1(hm->ln_a, hm->ln_g_lcdm, n, SPLINE_NOT_A_KNOT, hm->d2_ln_g_lcdm, err),
              status, done);
  /* HMcode-2016's dark-energy correction of the concentrations, Mead et al. 2016: Dolag et al.'s
   * ratio g(z=10) / g_LCDM(z=10) (both normalised today, the flat LCDM twin with the same
   * Omega_m) raised to the power 1.5; 1 exactly for LCDM */
  {
    double g10, g1, gl10, gl1;
    const double a10 = 1.0 / (1.0 + HM_Z_DOLAG);
    VF_TRY_GOTO(err, growth_at(hm, a10, 0, &g10, NULL, err), status, done);
    VF_TRY_GOTO(err, growth_at(hm, 1.0, 0, &g1, NULL, err), status, done);
    VF_TRY_GOTO(err, growth_at(hm, a10, 1, &gl10, NULL, err), status, done);
    VF_TRY_GOTO(err, growth_at(hm, 1.0, 1, &gl1, NULL, err), status, done);
    hm->dolag_2016 = pow((g10 / g1) / (gl10 / gl1), 1.5);
  }
done:
  free(tmp);
  if (status != VF_OK) hmcode_free(hm);
  return status;
}

void hmcode_free(struct hmcode *hm) {
  free(hm->ln_a);
  free(hm->ln_g);
  free(hm->d2_ln_g);
  free(hm->d2_ln_a_of_ln_g);
  free(hm->ln_G);
  free(hm->d2_ln_G);
  free(hm->ln_g_lcdm);
  free(hm->d2_ln_g_lcdm);
  hm->ln_a = hm->ln_g = hm->d2_ln_g = hm->d2_ln_a_of_ln_g = hm->ln_G = hm->d2_ln_G = NULL;
  hm->ln_g_lcdm = hm->d2_ln_g_lcdm = NULL;
}

/* g(a) (-> a early) of the cosmology or of its flat LCDM twin, and G(a); a in [HM_A_MIN, 1] */
static int growth_at(const struct hmcode *hm, double a, int lcdm, double *g, double *G, vf_err *err) {
  double x = log(a), y;
  VF_CHECK(err, a >= HM_A_MIN && a <= 1.0 + 1e-12, "HMcode: a = %g outside [%g, 1]", a, HM_A_MIN);
  if (x > 0) x = 0;
  if (lcdm) {
    VF_TRY(err, spline_eval1(hm->ln_a, hm->ln_g_lcdm, hm->d2_ln_g_lcdm, hm->n_a, x, &y, NULL, err));
  } else {
    VF_TRY(err, spline_eval1(hm->ln_a, hm->ln_g, hm->d2_ln_g, hm->n_a, x, &y, NULL, err));
  }
  *g = exp(y);
  if (G) {
    VF_TRY(err, spline_eval1(hm->ln_a, hm->ln_G, hm->d2_ln_G, hm->n_a, x, &y, NULL, err));
    *G = exp(y);
  }
  return VF_OK;
}

/* the a at which g(a) = g_target (g_target <= g(1)); g = a before the table */
static int growth_inverse(const struct hmcode *hm, double g_target, double *a, vf_err *err) {
  double y = log(g_target), x;
  if (y <= hm->ln_g[0]) {
    *a = g_target;
    return VF_OK;
  }
  VF_TRY(err, spline_eval1(hm->ln_g, hm->ln_a, hm->d2_ln_a_of_ln_g, hm->n_a, y, &x, NULL, err));
  *a = exp(x);
  return VF_OK;
}


/* ---- one evaluation ---- */

/* The haloes of one z: nodes uniform in ln R (Lagrangian radius, Mpc/h), with m extra nodes below
 * so that node i - m is the radius of the fraction HM_F_FORM of node i's mass (its formation). */
struct halos {
  int n, m;
  double *ln_R, *sigma, *dlns2; /* n + m; node j >= m is halo j - m */
  double *w;                     /* n: Simpson weight x R^3 f(nu) dnu/dlnR (4 pi / 3 included) */
  double *nu, *rv, *a_over_af;   /* n: peak height, virial radius, (1 + z_f) / (1 + z) */
};

static void halos_free(struct halos *hs) {
  free(hs->ln_R);
  free(hs->sigma);
  free(hs->dlns2);
  free(hs->w);
  free(hs->nu);
  free(hs->rv);
  free(hs->a_over_af);
}

/* The step of the mass nodes in ln R: -ln(HM_F_FORM)/3 / m, at most pr.dlnR; and the quadrature
 * step in ln k, the node step over a whole number (so hm_sigma_nodes applies), at most 0.005. */
static double mass_step(const struct hmcode *hm, int *m) {
  double ln_f = log(HM_F_FORM) / 3.0; /* < 0 */
  *m = (int)ceil(-ln_f / hm->pr.dlnR);
  return -ln_f / *m;
}

static double quad_step(const struct hmcode *hm) {
  int m;
  double d = mass_step(hm, &m);
  return d / ceil(d / 0.005);
}

struct rnl_ctx {
  const struct hm_linear *lin;
  double ln_dc;
};

static int rnl_fn(double lnR, void *params, double *f, vf_err *err) {
  (void)err;
  const struct rnl_ctx *c = params;
  double s;
  hm_sigma(c->lin, exp(lnR), &s, NULL);
  *f = log(s) - c->ln_dc;
  return VF_OK;
}

/* *has_scale = 0 (and no haloes) when sigma(R) < delta_c already at the smallest halo. */
static int halos_init(const struct hmcode *hm, const struct hm_linear *cold, double a, double g,
                      double dc, double Dv, struct halos *hs, double *R_nl, double *n_eff,
                      int *has_scale, vf_err *err) {
  *hs = (struct halos){0};
  *has_scale = 0;
  double rho = HM_RHO_CRIT * hm->co.Omega_m;
  int m;
  double d = mass_step(hm, &m);
  double ln_lo = log(cbrt(3.0 * hm->pr.M_min / (4.0 * VF_PI * rho)));
  /* the largest halo: nu = nu_max */
  double ln_hi = log(8.0), s;
  for (;;) {
    hm_sigma(cold, exp(ln_hi), &s, NULL);
    if (dc / s >= hm->pr.nu_max) break;
    ln_hi += 0.5;
    VF_CHECK(err, ln_hi < log(1e5), "HMcode: sigma(R) stays above delta_c / nu_max = %g up to R = "
             "1e5 Mpc/h (is the linear P normalised?)", dc / hm->pr.nu_max);
  }
  int n = (int)ceil((ln_hi - ln_lo) / d) + 1;
  if (n % 2 == 0) n++;
  hs->n = n;
  hs->m = m;
  VF_ALLOC(err, hs->ln_R, n + m);
  VF_ALLOC(err, hs->sigma, n + m);
  VF_ALLOC(err, hs->dlns2, n + m);
  VF_ALLOC(err, hs->w, n);
  VF_ALLOC(err, hs->nu, n);
  VF_ALLOC(err, hs->rv, n);
  VF_ALLOC(err, hs->a_over_af, n);
  for (int j = 0; j < n + m; j++) hs->ln_R[j] = ln_lo + (j - m) * d;
  VF_TRY(err, hm_sigma_nodes(cold, hs->ln_R[0], (int)lround(d / cold->dlnk), n + m, hs->sigma,
                             hs->dlns2, err));
  /* R_nl: sigma(R_nl) = delta_c (nu = 1), bracketed by the nodes; none when even the smallest
   * halo has nu > 1 (hmcode_info.has_scale) */
  int j = m;
  if (!(hs->sigma[m] > dc)) return VF_OK;
  *has_scale = 1;
  while (j < n + m - 1 && hs->sigma[j + 1] > dc) j++;
  struct rnl_ctx rc = {cold, log(dc)};
  double lnRnl;
  VF_TRY(err, root_brent(rnl_fn, &rc, hs->ln_R[j], hs->ln_R[j + 1], 1e-10, 0, 0, &lnRnl, NULL, err));
  double snl, ds;
  hm_sigma(cold, exp(lnRnl), &snl, &ds);
  *R_nl = exp(lnRnl);
  *n_eff = -3.0 - ds;

  for (int i = 0; i < n; i++) {
    int jj = i + m;
    double R = exp(hs->ln_R[jj]), nu = dc / hs->sigma[jj];
    double simpson = d / 3.0 * ((i == 0 || i == n - 1) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    /* dnu / dlnR = -nu dln sigma / dlnR = -nu dlns2 / 2 */
    hs->w[i] = simpson * 4.0 * VF_PI / 3.0 * R * R * R * hm_sheth_tormen(nu) * nu *
               (-0.5 * hs->dlns2[jj]);
    hs->nu[i] = nu;
    hs->rv[i] = R / cbrt(Dv);
    /* Bullock et al. 2001: g(a_f) sigma(f M, z) / g(a) = delta_c */
    double gf = g * dc / hs->sigma[i];
    double af = a;
    if (gf < g) VF_TRY(err, growth_inverse(hm, gf, &af, err));
    hs->a_over_af[i] = a / af;
  }
  return VF_OK;
}

/* The baryonic feedback of Mead et al. 2021 (sec. 5, table 5 and eq. 24-25) at z: concentration
 * amplitude B, gas-loss mass M_b (Msun/h), stellar fraction f_* (capped at Omega_b / Omega_m). */
struct feedback {
  double B, Mb, fstar;
};

static struct feedback feedback_at(const struct hmcode *hm, double z) {
  double th = hm->par.log10_T_heat - 7.8;
  struct feedback f;
  f.B = (3.44 - 0.496 * th) * pow(10.0, z * (-0.0671 - 0.0371 * th));
  f.Mb = pow(10.0, 13.87 + 1.81 * th) * pow(10.0, z * (-0.108 + 0.195 * th));
  f.fstar = (2.01 - 0.3 * th) * 1e-2 * pow(10.0, z * (0.409 + 0.0224 * th));
  return f;
}

/* P_1h(k) (Mpc/h)^3 = amp int (4 pi/3) R^3 f(nu) W(k)^2 dnu with W = U_NFW(k nu^eta) for dark
 * matter only (fb = NULL), or W = (Omega_c/Omega_m + f_gas(M)) U + f_* with feedback (the gas
 * follows the matter inside M_b, f_gas = (Omega_b/Omega_m - f_*) (M/M_b)^2 / (1 + (M/M_b)^2)); the
 * amplitude then carries no (1 - f_nu)^2, the fractions already exclude the neutrinos. */
static void one_halo(const struct hmcode *hm, const struct halos *hs, double Bc, double eta,
                     const struct feedback *fb, double Om_ref, double amp, int n_k,
                     const double *kh, double *p1h) {
  /* the halo masses M = 4 pi R^3 rho / 3 that M_b is compared with: rho of the total matter for P
   * (as Mead et al. define the Lagrangian radius), of the cold matter for CLASS's P_cb (its
   * Omega0_cb there); the fractions are of Omega_m in both */
  double rho = HM_RHO_CRIT * Om_ref, fc = hm->co.Omega_cdm / hm->co.Omega_m;
  double fbar = hm->co.Omega_b / hm->co.Omega_m;
  double wmax = 0;
  for (int i = 0; i < hs->n; i++) wmax = fmax(wmax, hs->w[i]);
  for (int ik = 0; ik < n_k; ik++) p1h[ik] = 0;
  for (int i = 0; i < hs->n; i++) {
    /* the smallest and the rarest haloes: below 1e-12 of the largest weight, with |W| <= 1 they
     * change no P_1h by more than 1e-12 n / W_min^2 of it, W_min ~ 1e-3 the smallest window that
     * matters at k <= 100 h/Mpc */
    if (hs->w[i] < 1e-12 * wmax) continue;
    double c = Bc * hs->a_over_af[i], rs = hs->rv[i] / c, keta = pow(hs->nu[i], eta);
    double fg = 0, fs = 0, fu = 1;
    if (fb) {
      double R = exp(hs->ln_R[i + hs->m]), M = 4.0 * VF_PI / 3.0 * rho * R * R * R, x = M / fb->Mb;
      fs = fmin(fb->fstar, fbar);
      fg = (fbar - fs) * x * x / (1.0 + x * x);
      fu = fc + fg;
    }
    for (int ik = 0; ik < n_k; ik++) {
      double W = fu * hm_nfw_window(kh[ik] * keta * rs, c) + fs;
      p1h[ik] += hs->w[i] * W * W;
    }
  }
  for (int ik = 0; ik < n_k; ik++) p1h[ik] *= amp;
}

/* What one z shares between the spectra: the growth, Omega_m(z) and the feedback parameters. */
struct epoch {
  double z, a, g, G, Om_z, dolag;
  struct feedback fb;
};

/* One non-linear spectrum: the 2-halo term and sigma_v from lin, the haloes (sigma(R), nu, R_nl,
 * n_eff, concentrations) from the cold matter; sigma_8 is the cold matter's in 2020 (Mead et al.
 * 2021 sec. 3) and lin's in 2016 (as CLASS applies HMcode-2016 to P and P_cb alike). kh in h/Mpc,
 * out in (Mpc/h)^3. work holds 4 n_k values. */
static int spectrum(const struct hmcode *hm, const struct epoch *ep, const struct hm_linear *lin,
                    const struct hm_linear *cold, double Om_ref, int n_k, const double *kh,
                    double *out, double *work, struct hmcode_info *info, vf_err *err) {
  const struct hmcode_cosmo *co = &hm->co;
  const double h = co->h, f_nu = co->Omega_nu / co->Omega_m, lOm = log10(ep->Om_z);
  const int v = hm->par.version;
  double *p2h = work, *p1h = work + n_k, *p1h_dm = work + 2 * n_k, *p1h_fb = work + 3 * n_k;
  double sigma8, sv = hm_sigma_v(lin, 0.0);
  hm_sigma(v == HMCODE_2016 ? lin : cold, 8.0, &sigma8, NULL);
  double dc, Dv;
  if (v == HMCODE_2016) { /* Mead et al. 2016 table 2 with the neutrino terms of its eq. 20-21 */
    dc = (1.59 + 0.0314 * log(sigma8)) * (1.0 + 0.0123 * lOm) * (1.0 + 0.262 * f_nu);
    Dv = 418.0 * pow(ep->Om_z, -0.352) * (1.0 + 0.916 * f_nu);
  } else { /* Mead 2017 appendix A, with the neutrino terms of Mead et al. 2021 eq. A1-A2 */
    double x = 1.0 - ep->g / ep->a, y = 1.0 - ep->G / ep->a;
    double f1 = -0.0069 - 0.0208 * x + 0.0312 * x * x + 0.0021 * y;
    double f2 = 0.0001 - 0.0647 * x - 0.0417 * x * x + 0.0646 * y;
    double f3 = -0.79 - 10.17 * x + 2.51 * x * x + 6.51 * y;
    double f4 = -1.89 + 0.38 * x + 18.8 * x * x - 15.87 * y;
    dc = 0.15 * pow(12.0 * VF_PI, 2.0 / 3.0) * (1.0 + f1 * lOm + f2) * (1.0 - 0.041 * f_nu);
    Dv = 18.0 * VF_PI * VF_PI * (1.0 + f3 * lOm + f4 * lOm * lOm) * (1.0 + 0.763 * f_nu);
  }
  struct halos hs;
  double R_nl = 0, n_eff = 0;
  int has_scale;
  int status = halos_init(hm, cold, ep->a, ep->g, dc, Dv, &hs, &R_nl, &n_eff, &has_scale, err);
  if (status != VF_OK || !has_scale) halos_free(&hs);
  VF_TRY(err, status);
  if (!has_scale) { /* no halo the method considers has collapsed: the linear P (hmcode.h) */
    if (info)
      *info = (struct hmcode_info){.has_scale = 0, .sigma8 = sigma8, .sigma_v = sv / h, .delta_c = dc,
                                   .Delta_v = Dv, .R_nl = NAN, .n_eff = NAN, .k_star = NAN, .k_d = NAN,
                                   .f_d = NAN, .n_d = NAN, .eta = NAN, .alpha = NAN};
    for (int i = 0; i < n_k; i++) out[i] = hm_linear_p(lin, kh[i], NULL);
    return VF_OK;
  }

  /* the fitted parameters (h/Mpc) */
  double kd = 0, fd, nd = 0, ks, eta, B, alpha, amp;
  if (v == HMCODE_2016) { /* Mead et al. 2016 table 2; the neutrinos in the haloes (no (1 -
                           * f_nu)^2: its fits of delta_c and Delta_v absorb them, as in CLASS) */
    ks = 0.584 / sv;
    fd = 0.0095 * pow(hm_sigma_v(lin, 100.0), 1.37);
    eta = hm->par.eta_0 - 0.3 * sigma8;
    B = hm->par.c_min;
    alpha = 3.24 * pow(1.85, n_eff);
    amp = 1.0;
  } else { /* Mead et al. 2021 table 2; haloes of cold matter only (its eq. 25 without gas) */
    kd = 0.05699 * pow(sigma8, -1.089);
    fd = 0.2696 * pow(sigma8, 0.9403);
    nd = 2.853;
    ks = 0.05618 * pow(sigma8, -1.013);
    eta = 0.1281 * pow(sigma8, -0.3644);
    B = 5.196;
    alpha = 1.875 * pow(1.603, n_eff);
    amp = (1.0 - f_nu) * (1.0 - f_nu);
  }
  if (info)
    *info = (struct hmcode_info){.has_scale = 1, .sigma8 = sigma8, .sigma_v = sv / h, .delta_c = dc, .Delta_v = Dv,
                                 .R_nl = R_nl / h, .n_eff = n_eff, .k_star = ks * h, .k_d = kd * h,
                                 .f_d = fd, .n_d = nd, .eta = eta, .alpha = alpha};

  if (v == HMCODE_2016) { /* Mead et al. 2016 eq. 14-15 */
    double sf = sqrt(fd);
    for (int i = 0; i < n_k; i++) {
      double t = tanh(kh[i] * sv / sf);
      p2h[i] = hm_linear_p(lin, kh[i], NULL) * (1.0 - fd * t * t);
    }
  } else { /* Mead et al. 2021 eq. 15-16 */
    status = hm_dewiggle(lin, h, co->Omega_m * h * h, co->Omega_b * h * h, co->T_cmb, co->n_s, sv,
                         n_k, kh, p2h, err);
    if (status != VF_OK) {
      halos_free(&hs);
      VF_TRY(err, status);
    }
    for (int i = 0; i < n_k; i++) {
      double x = pow(kh[i] / kd, nd);
      p2h[i] *= 1.0 - fd * x / (1.0 + x);
    }
  }
  one_halo(hm, &hs, B * ep->dolag, eta, NULL, Om_ref, amp, n_k, kh, p1h);
  for (int i = 0; i < n_k; i++) {
    double q = kh[i] / ks, q4 = q * q * q * q;
    double d1 = v == HMCODE_2016 ? 1.0 - exp(-q * q) : q4 / (1.0 + q4); /* 2016 eq. 17, 2021 eq. 17 */
    out[i] = pow(pow(p2h[i], alpha) + pow(d1 * p1h[i], alpha), 1.0 / alpha);
  }
  if (v == HMCODE_2020_FEEDBACK) {
    /* the response of Mead et al. 2021 sec. 5: two unfitted halo models (linear 2-halo term, no
     * bloating, concentration amplitude 4 without feedback, the 1-halo term damped by the k_* of
     * the 2020 fit so that the response is 1 on large scales), with feedback over without */
    one_halo(hm, &hs, 4.0 * ep->dolag, 0.0, NULL, Om_ref, amp, n_k, kh, p1h_dm);
    one_halo(hm, &hs, ep->fb.B * ep->dolag, 0.0, &ep->fb, Om_ref, 1.0, n_k, kh, p1h_fb);
    for (int i = 0; i < n_k; i++) {
      double q = kh[i] / ks, q4 = q * q * q * q, d1 = q4 / (1.0 + q4);
      double p = hm_linear_p(lin, kh[i], NULL);
      out[i] *= (p + d1 * p1h_fb[i]) / (p + d1 * p1h_dm[i]);
    }
  }
  halos_free(&hs);
  return VF_OK;
}

int hmcode_pk_nl(const struct hmcode *hm, double z, int n_k, const double *k, const double *pk_lin,
                 const double *pk_cb_lin, double *pk_nl, double *pk_cb_nl, struct hmcode_info *info,
                 vf_err *err) {
  const struct hmcode_cosmo *co = &hm->co;
  const double h = co->h, h3 = h * h * h, f_nu = co->Omega_nu / co->Omega_m;
  VF_CHECK(err, z >= 0 && z < 1.0 / HM_A_MIN - 1.0, "HMcode: z = %g outside [0, %g)", z,
           1.0 / HM_A_MIN - 1.0);
  VF_CHECK(err, f_nu == 0 || pk_cb_lin != NULL,
           "HMcode: f_nu = %g > 0 needs the cold-matter linear P (pk_cb_lin is NULL)", f_nu);
  for (int i = 1; i < n_k; i++)
    VF_CHECK(err, k[i] > k[i - 1], "HMcode: k must increase (k[%d] = %g, k[%d] = %g)", i - 1,
             k[i - 1], i, k[i]);

  struct epoch ep = {.z = z, .a = 1.0 / (1.0 + z)};
  double gl, gc, glc, E2;
  const double ac = 1.0 / (1.0 + HM_Z_DOLAG);
  VF_TRY(err, growth_at(hm, ep.a, 0, &ep.g, &ep.G, err));
  VF_TRY(err, growth_at(hm, ep.a, 1, &gl, NULL, err));
  VF_TRY(err, growth_at(hm, ac, 0, &gc, NULL, err));
  VF_TRY(err, growth_at(hm, ac, 1, &glc, NULL, err));
  /* the dark-energy correction of the concentrations, g_wCDM / g_LCDM at z = 10: 2016's from
   * hmcode_init, 2020's with the growth normalised at z (Mead et al. 2021 eq. 22) */
  ep.dolag = hm->par.version == HMCODE_2016 ? hm->dolag_2016 : (gc / glc) * (gl / ep.g);
  struct bg b = {co->Omega_m, co->Omega_k, co->Omega_de, co->w0, co->wa};
  bg_E2(&b, ep.a, &E2, NULL);
  ep.Om_z = co->Omega_m / (ep.a * ep.a * ep.a) / E2;
  ep.fb = feedback_at(hm, z);

  int status = VF_OK;
  struct hm_linear tot = {0}, cb = {0};
  double *kh = malloc(n_k * sizeof *kh), *ph = malloc(n_k * sizeof *ph);
  double *work = malloc(4 * (size_t)n_k * sizeof *work);
  if (!kh || !ph || !work) VF_FAIL_GOTO(err, status, done, "HMcode: out of memory");
  for (int i = 0; i < n_k; i++) {
    kh[i] = k[i] / h;
    ph[i] = pk_lin[i] * h3;
  }
  struct hm_shape shape = {h, co->Omega_m * h * h, co->Omega_b * h * h, co->T_cmb, co->n_s};
  double dlnk = quad_step(hm);
  VF_TRY_GOTO(err, hm_linear_init(&tot, n_k, kh, ph, &shape, hm->pr.k_max_extrap, dlnk, err),
              status, done);
  if (pk_cb_lin) {
    for (int i = 0; i < n_k; i++) ph[i] = pk_cb_lin[i] * h3;
    VF_TRY_GOTO(err, hm_linear_init(&cb, n_k, kh, ph, &shape, hm->pr.k_max_extrap, dlnk, err),
                status, done);
  }
  const struct hm_linear *cold = pk_cb_lin ? &cb : &tot;
  /* total matter, then (when asked) the cold matter as CLASS defines its P_cb,nl: the same method
   * on P_cb (see hmcode.h) */
  VF_TRY_GOTO(err, spectrum(hm, &ep, &tot, cold, co->Omega_m, n_k, kh, pk_nl, work, info, err),
              status, done);
  for (int i = 0; i < n_k; i++) pk_nl[i] /= h3;
  if (pk_cb_nl) {
    VF_TRY_GOTO(err, spectrum(hm, &ep, cold, cold, co->Omega_m - co->Omega_nu, n_k, kh, pk_cb_nl,
                              work, NULL, err), status, done);
    for (int i = 0; i < n_k; i++) pk_cb_nl[i] /= h3;
  }
  /* the fits can leave their range without failing on the way: what they give must be a spectrum */
  for (int i = 0; i < n_k; i++)
    if (!(isfinite(pk_nl[i]) && pk_nl[i] > 0) || (pk_cb_nl && !(isfinite(pk_cb_nl[i]) && pk_cb_nl[i] > 0)))
      VF_FAIL_GOTO(err, status, done,
                   "HMcode-%s: P_nl = %g (P_cb,nl = %g) at k = %g 1/Mpc, z = %g: the linear spectrum is outside "
                   "what the method's fits can take (sigma_8 = %g, n_eff = %g at R_nl = %g Mpc)",
                   version_name(hm->par.version), pk_nl[i], pk_cb_nl ? pk_cb_nl[i] : NAN, k[i], z,
                   info ? info->sigma8 : NAN, info ? info->n_eff : NAN, info ? info->R_nl : NAN);
done:
  hm_linear_free(&tot);
  hm_linear_free(&cb);
  free(kh);
  free(ph);
  free(work);
  return status;
}

void hmcode_two_halo_fraction(const struct hmcode *hm, const struct hmcode_info *info, int n_k,
                              const double *k, double *T) {
  for (int i = 0; i < n_k; i++) {
    if (!info->has_scale) { /* the linear P, all of it two-halo-like */
      T[i] = 1.0;
      continue;
    }
    if (hm->par.version == HMCODE_2016) {
      double t = tanh(k[i] * info->sigma_v / sqrt(info->f_d));
      T[i] = 1.0 - info->f_d * t * t;
    } else {
      double x = pow(k[i] / info->k_d, info->n_d);
      T[i] = 1.0 - info->f_d * x / (1.0 + x);
    }
  }
}
