/* Spectra stage: P(k, gamma_k, z), sigma_8 and the transfer-function files. */
#include "spectra.h"

#include "outfile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "spline.h"

#define SIGMA_INTERVALS 4096 /* Simpson intervals in ln k for sigma(R) */

static double *row_of(const struct spectra *sp, double *table, int ia, int iz) {
  return table + ((size_t)ia * sp->n_z + iz) * sp->n_k;
}

/* The spline of ln P in ln k may leave the range of its two nodes by at most this (a factor 10 in P);
 * beyond, the piece is linear (spline_limit1). A smooth, well-sampled spectrum stays far inside (ΛCDM:
 * 3e-5); a field's oscillations beyond its Jeans scale are sampled below their period, and two
 * nearby nodes there (the P(k) and CMB modes' lists merged) with a factor 5 between them made the
 * cubic overshoot by e^34 between the next nodes (doc/nonlinear.md). */
#define SPECTRA_LN_P_LIMIT 2.302585092994046

/* Top-hat window in Fourier space, W(x) = 3 (sin x - x cos x) / x^3. */
static double top_hat(double x) {
  if (x < 1e-2) return 1. - x * x / 10.;
  return 3. * (sin(x) - x * cos(x)) / (x * x * x);
}

/* sigma^2(R) = int dln k  k^3 P(k) / (2 pi^2)  W^2(k R), Simpson's rule on the modes' range. */
static int sigma_of_row(const struct spectra *sp, const double *ln_pk, const double *d2, double R, double *sigma,
                        vf_err *err) {
  double x0 = sp->ln_k[0], x1 = sp->ln_k[sp->n_k - 1], dx = (x1 - x0) / SIGMA_INTERVALS, sum = 0;
  int hint = 0;
  for (int i = 0; i <= SIGMA_INTERVALS; i++) {
    double x = i == SIGMA_INTERVALS ? x1 : x0 + i * dx, lnp;
    VF_TRY(err, spline_eval1(sp->ln_k, ln_pk, d2, sp->n_k, x, &lnp, &hint, err));
    double k = exp(x), W = top_hat(k * R);
    double weight = (i == 0 || i == SIGMA_INTERVALS) ? 1. : (i % 2 ? 4. : 2.);
    sum += weight * k * k * k * exp(lnp) / (2. * VF_PI * VF_PI) * W * W;
  }
  *sigma = sqrt(sum * dx / 3.);
  return VF_OK;
}

/* 2 ln D(z) of the background on a grid in ln(1+z) far finer than the samples' (and its spline): the
 * spline in z is made on ln P - 2 ln D, which for growth that follows D is flat, so its error near
 * the ends (z = 0, where the growth rate is differenced) is ten times smaller than that of ln P. */
#define SPECTRA_GROWTH_POINTS_PER_UNIT 400
static int growth_table(struct spectra *sp, const struct background *ba, double x_max, vf_err *err) {
  sp->n_growth = x_max > 0 ? (int)ceil(x_max * SPECTRA_GROWTH_POINTS_PER_UNIT) + 1 : 1;
  VF_ALLOC(err, sp->growth_x, sp->n_growth);
  VF_ALLOC(err, sp->growth_2lnD, sp->n_growth);
  VF_ALLOC(err, sp->growth_d2, sp->n_growth);
  for (int i = 0; i < sp->n_growth; i++) {
    struct bg_point bg;
    sp->growth_x[i] = sp->n_growth > 1 ? x_max * i / (sp->n_growth - 1) : 0;
    VF_TRY(err, background_at_z(ba, expm1(sp->growth_x[i]), &bg, err));
    VF_CHECK(err, bg.D > 0, "spectra: growth factor D = %g at z = %g", bg.D, bg.z);
    sp->growth_2lnD[i] = 2. * log(bg.D);
  }
  if (sp->n_growth >= 4)
    VF_TRY(err, spline_init1(sp->growth_x, sp->growth_2lnD, sp->n_growth, SPLINE_NOT_A_KNOT, sp->growth_d2, err));
  return VF_OK;
}

static int two_ln_D(const struct spectra *sp, double x, double *value, vf_err *err) {
  if (sp->n_growth < 4) {
    *value = sp->growth_2lnD[0];
    return VF_OK;
  }
  return spline_eval1(sp->growth_x, sp->growth_2lnD, sp->growth_d2, sp->n_growth, x, value, NULL, err);
}

/* ln P of the transfer quantity j (delta_m or delta_cb) into table, its splines and sigma_8. */
static int fill_table(struct spectra *sp, const struct perturbations *pt, const struct primordial *pm, int j,
                      double *table, double *d2_table, double *sigma8, vf_err *err) {
  for (int ia = 0; ia < sp->n_angles; ia++)
    for (int iz = 0; iz < sp->n_z; iz++) {
      double *row = row_of(sp, table, ia, iz);
      int iz_pt = sp->n_z - 1 - iz;
      for (int ik = 0; ik < sp->n_k; ik++) {
        double k = pt->k[ik];
        double delta = perturbations_sample(pt, ia, ik, iz_pt, j), delta2 = delta * delta;
        VF_CHECK(err, delta != 0 && isfinite(delta), "spectra: delta_%s = %g at k = %g 1/Mpc, z = %g",
                 j == pt->sl.delta_m ? "m" : "cb", delta, k, pt->z[iz_pt]);
        for (int ic = 1; ic < pt->n_comp; ic++) delta2 += pow(perturbations_sample_comp(pt, ic, ia, ik, iz_pt, j), 2);
        /* P(k) = (2 pi^2 / k^3) P_R(k) |delta_m / R|^2, summed over the uncorrelated components */
        row[ik] = log(2. * VF_PI * VF_PI / (k * k * k) * primordial_spectrum(pm, k) * delta2);
      }
      double *d2 = row_of(sp, d2_table, ia, iz);
      VF_TRY(err, spline_init1(sp->ln_k, row, sp->n_k, SPLINE_NOT_A_KNOT, d2, err));
      spline_limit1(sp->ln_k, row, sp->n_k, SPECTRA_LN_P_LIMIT, d2);
      VF_TRY(err, sigma_of_row(sp, row, d2, 8. / sp->h, &sigma8[ia * sp->n_z + iz], err));
    }
  return VF_OK;
}

static int init_tables(struct spectra *sp, const struct background *ba, const struct perturbations *pt,
                       const struct primordial *pm, vf_err *err) {
  if (!pt->has_modes) return VF_OK;
  sp->h = ba->h;
  sp->n_k = pt->n_k;
  sp->n_z = pt->n_z;
  sp->n_angles = pt->n_angles;
  sp->output_refine = 4;
  VF_CHECK(err, sp->n_k >= 4, "spectra: %d modes are too few", sp->n_k);
  VF_TRY(err, growth_table(sp, ba, log1p(pt->z[0]), err));
  VF_ALLOC(err, sp->ln_k, sp->n_k);
  VF_ALLOC(err, sp->ln_1pz, sp->n_z);
  size_t n_tab = (size_t)sp->n_angles * sp->n_z * sp->n_k;
  VF_ALLOC(err, sp->ln_pk, n_tab);
  VF_ALLOC(err, sp->d2_k, n_tab);
  VF_ALLOC(err, sp->sigma8, (size_t)sp->n_angles * sp->n_z);
  for (int ik = 0; ik < sp->n_k; ik++) sp->ln_k[ik] = log(pt->k[ik]);
  for (int iz = 0; iz < sp->n_z; iz++) sp->ln_1pz[iz] = log1p(pt->z[sp->n_z - 1 - iz]);
  VF_TRY(err, fill_table(sp, pt, pm, pt->sl.delta_m, sp->ln_pk, sp->d2_k, sp->sigma8, err));
  sp->has_cb = 0;
  for (int s = 0; s < ba->n_species; s++) sp->has_cb |= ba->type[s]->kind == SPECIES_NONCOLD;
  if (!sp->has_cb) return VF_OK;
  VF_ALLOC(err, sp->ln_pk_cb, n_tab);
  VF_ALLOC(err, sp->d2_k_cb, n_tab);
  VF_ALLOC(err, sp->sigma8_cb, (size_t)sp->n_angles * sp->n_z);
  VF_TRY(err, fill_table(sp, pt, pm, pt->sl.delta_cb, sp->ln_pk_cb, sp->d2_k_cb, sp->sigma8_cb, err));
  return VF_OK;
}

int spectra_init(struct spectra *sp, const struct background *ba, const struct perturbations *pt,
                 const struct primordial *pm, vf_err *err) {
  memset(sp, 0, sizeof *sp);
  if (init_tables(sp, ba, pt, pm, err) != VF_OK) {
    spectra_free(sp); /* a failed init leaves nothing to free */
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  return VF_OK;
}

void spectra_free(struct spectra *sp) {
  free(sp->ln_k);
  free(sp->ln_1pz);
  free(sp->ln_pk);
  free(sp->d2_k);
  free(sp->sigma8);
  free(sp->growth_x);
  free(sp->growth_2lnD);
  free(sp->growth_d2);
  free(sp->ln_pk_cb);
  free(sp->d2_k_cb);
  free(sp->sigma8_cb);
  memset(sp, 0, sizeof *sp);
}

/* ln P at ln k for each sample z, then a spline in ln(1+z) of ln P - 2 ln D (exact at the samples);
 * cb: the cold species' spectrum. */
static int ln_pk_of(const struct spectra *sp, int cb, double ln_k, double z, int ia, double *ln_pk, vf_err *err) {
  VF_CHECK(err, !cb || sp->has_cb, "spectra: P_cb exists only with a non-cold species (N_ncdm > 0)");
  double *table = cb ? sp->ln_pk_cb : sp->ln_pk, *d2_table = cb ? sp->d2_k_cb : sp->d2_k;
  VF_CHECK(err, ia >= 0 && ia < sp->n_angles, "spectra: angle index %d outside [0, %d)", ia, sp->n_angles);
  VF_CHECK(err, ln_k >= sp->ln_k[0] * (1 + 1e-12) - 1e-12 && ln_k <= sp->ln_k[sp->n_k - 1] + 1e-12,
           "spectra: k = %g 1/Mpc outside the computed range [%g, %g]", exp(ln_k), exp(sp->ln_k[0]),
           exp(sp->ln_k[sp->n_k - 1]));
  ln_k = fmin(fmax(ln_k, sp->ln_k[0]), sp->ln_k[sp->n_k - 1]);
  double x = log1p(z);
  for (int iz = 0; iz < sp->n_z; iz++)
    if (fabs(sp->ln_1pz[iz] - x) < 1e-12) {
      VF_TRY(err, spline_eval1(sp->ln_k, row_of(sp, table, ia, iz), row_of(sp, d2_table, ia, iz), sp->n_k, ln_k,
                               ln_pk, NULL, err));
      return VF_OK;
    }
  VF_CHECK(err, sp->n_z >= 2 && x >= sp->ln_1pz[0] && x <= sp->ln_1pz[sp->n_z - 1],
           "spectra: z = %g is not one of the computed redshifts (set z_max_pk)", z);
  double values[PT_MAX_Z_SAMPLES], d2[PT_MAX_Z_SAMPLES], growth;
  for (int iz = 0; iz < sp->n_z; iz++) {
    VF_TRY(err, spline_eval1(sp->ln_k, row_of(sp, table, ia, iz), row_of(sp, d2_table, ia, iz), sp->n_k, ln_k,
                             &values[iz], NULL, err));
    VF_TRY(err, two_ln_D(sp, sp->ln_1pz[iz], &growth, err));
    values[iz] -= growth;
  }
  VF_TRY(err, spline_init1(sp->ln_1pz, values, sp->n_z, SPLINE_NOT_A_KNOT, d2, err));
  VF_TRY(err, spline_eval1(sp->ln_1pz, values, d2, sp->n_z, x, ln_pk, NULL, err));
  VF_TRY(err, two_ln_D(sp, x, &growth, err));
  *ln_pk += growth;
  return VF_OK;
}

static int pk_of(const struct spectra *sp, int cb, double k, double z, int ia, double *pk, vf_err *err) {
  VF_CHECK(err, k > 0, "spectra: k = %g must be positive", k);
  double ln_pk;
  VF_TRY(err, ln_pk_of(sp, cb, log(k), z, ia, &ln_pk, err));
  *pk = exp(ln_pk);
  return VF_OK;
}

int spectra_pk_at(const struct spectra *sp, double k, double z, int ia, double *pk, vf_err *err) {
  return pk_of(sp, 0, k, z, ia, pk, err);
}

int spectra_pk_cb_at(const struct spectra *sp, double k, double z, int ia, double *pk, vf_err *err) {
  return pk_of(sp, 1, k, z, ia, pk, err);
}

static int sigma_of(const struct spectra *sp, int cb, double R, double z, int ia, double *sigma, vf_err *err) {
  VF_CHECK(err, R > 0, "spectra: sigma(R) needs R > 0, not %g", R);
  double *ln_pk = malloc((size_t)sp->n_k * sizeof(double)), *d2 = malloc((size_t)sp->n_k * sizeof(double));
  int status = VF_OK;
  if (ln_pk == NULL || d2 == NULL) VF_FAIL_GOTO(err, status, done, "spectra: out of memory");
  for (int ik = 0; ik < sp->n_k; ik++)
    VF_TRY_GOTO(err, ln_pk_of(sp, cb, sp->ln_k[ik], z, ia, &ln_pk[ik], err), status, done);
  VF_TRY_GOTO(err, spline_init1(sp->ln_k, ln_pk, sp->n_k, SPLINE_NOT_A_KNOT, d2, err), status, done);
  spline_limit1(sp->ln_k, ln_pk, sp->n_k, SPECTRA_LN_P_LIMIT, d2);
  VF_TRY_GOTO(err, sigma_of_row(sp, ln_pk, d2, R, sigma, err), status, done);
done:
  free(ln_pk);
  free(d2);
  return status;
}

int spectra_sigma(const struct spectra *sp, double R, double z, int ia, double *sigma, vf_err *err) {
  return sigma_of(sp, 0, R, z, ia, sigma, err);
}

int spectra_sigma_cb(const struct spectra *sp, double R, double z, int ia, double *sigma, vf_err *err) {
  return sigma_of(sp, 1, R, z, ia, sigma, err);
}

/* ---- files ---- */


double spectra_output_ln_k(const struct spectra *sp, int i) {
  const int j = i / sp->output_refine, r = i % sp->output_refine;
  return r == 0 ? sp->ln_k[j] : sp->ln_k[j] + (double)r / sp->output_refine * (sp->ln_k[j + 1] - sp->ln_k[j]);
}

void spectra_write_pk_header(FILE *f, const struct spectra *sp, const struct perturbations *pt, double z, int n_out,
                             const char *extra) {
  fprintf(f, "# Matter power spectrum P(k) at redshift z=%g\n", z);
  fprintf(f, "# for k=%g to %g h/Mpc,\n", exp(sp->ln_k[0]) / sp->h,
          exp(sp->ln_k[(n_out - 1) / sp->output_refine]) / sp->h);
  fprintf(f, "# number of wavenumbers equal to %d\n", n_out);
  if (extra) fputs(extra, f);
  int col = 1;
  fprintf(f, "#");
  outfile_title(f, col++, "k (h/Mpc)");
  for (int ia = 0; ia < sp->n_angles; ia++) {
    char title[64];
    if (sp->n_angles > 1)
      snprintf(title, sizeof title, "P(gamma_k=%.6g) (Mpc/h)^3", pt->gamma_k[ia]);
    else
      snprintf(title, sizeof title, "P (Mpc/h)^3");
    outfile_title(f, col++, title);
  }
  fprintf(f, "\n");
}

static void value(FILE *f, double v) {
  fprintf(f, "%25.12e", v);
}

static int index_of_sample(const struct perturbations *pt, double z) {
  for (int i = 0; i < pt->n_z; i++)
    if (pt->z[i] == z) return i;
  return -1;
}

static int file_rows(const struct perturbations *pt) {
  int n = pt->n_k;
  while (n > 4 && pt->k[n - 1] > pt->k_max_file * (1 + 1e-9)) n--;
  return n;
}

int spectra_n_k_output(const struct spectra *sp, const struct perturbations *pt) {
  (void)sp; /* the spectra have the perturbations' modes */
  return file_rows(pt);
}

/* "<root>pk.dat", "<root>z2_pk.dat", "<root>z1_tk_g1.dat" ... */
static void file_name(char *buf, size_t size, const char *root, const struct perturbations *pt, int i_z,
                      const char *what, int ia) {
  char zpart[32] = "", gpart[32] = "";
  if (pt->n_z_pk > 1) snprintf(zpart, sizeof zpart, "z%d_", i_z + 1);
  if (ia >= 0 && pt->n_angles > 1) snprintf(gpart, sizeof gpart, "_g%d", ia);
  snprintf(buf, size, "%s%s%s%s.dat", root, zpart, what, gpart);
}

static int write_pk(const struct spectra *sp, const struct perturbations *pt, const char *root, int headers,
                    int i_z, int cb, vf_err *err) {
  char path[2048];
  file_name(path, sizeof path, root, pt, i_z, cb ? "pk_cb" : "pk", -1);
  double z = pt->z_pk[i_z], h = sp->h;
  int n_out = (spectra_n_k_output(sp, pt) - 1) * sp->output_refine + 1;
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  int status = VF_OK;
  if (headers) spectra_write_pk_header(f, sp, pt, z, n_out, NULL);
  for (int i = 0; i < n_out; i++) {
    double ln_k = spectra_output_ln_k(sp, i);
    value(f, exp(ln_k) / h);
    for (int ia = 0; ia < sp->n_angles; ia++) {
      double ln_pk;
      VF_TRY_GOTO(err, ln_pk_of(sp, cb, ln_k, z, ia, &ln_pk, err), status, done);
      value(f, exp(ln_pk) * h * h * h);
    }
    fprintf(f, " \n");
  }
done:
  VF_TRY(err, outfile_finish(&out, status, err));
  return VF_OK;
}

static int write_tk(const struct perturbations *pt, const struct background *ba, const char *root, int headers,
                    int i_z, int ia, vf_err *err) {
  const int n_k_file = file_rows(pt);
  char path[2048];
  file_name(path, sizeof path, root, pt, i_z, "tk", ia);
  int iz = index_of_sample(pt, pt->z_pk[i_z]);
  VF_CHECK(err, iz >= 0, "spectra: z_pk = %g was not sampled", pt->z_pk[i_z]);
  int with_d = (pt->output & PT_OUT_MTK) != 0, with_t = (pt->output & PT_OUT_VTK) != 0;
  const struct pt_sample_layout *sl = &pt->sl;
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  if (headers) {
    fprintf(f,
            "# Transfer functions T_i(k) for adiabatic (AD) mode (normalized to initial curvature=1) at redshift "
            "z=%g\n",
            pt->z_pk[i_z]);
    if (pt->n_angles > 1) fprintf(f, "# for gamma_k = %g\n", pt->gamma_k[ia]);
    fprintf(f, "# for k=%g to %g h/Mpc,\n", pt->k[0] / ba->h, pt->k[n_k_file - 1] / ba->h);
    fprintf(f, "# number of wavenumbers equal to %d\n", n_k_file);
    if (with_d) {
      fprintf(f, "# d_i   stands for (delta rho_i/rho_i)(k,z) with above normalization \n");
      fprintf(f, "# d_tot stands for (delta rho_tot/rho_tot)(k,z) with rho_Lambda NOT included in rho_tot\n");
      fprintf(f, "# (note that this differs from the transfer function output from CAMB/CMBFAST, which gives the "
                 "same\n");
      fprintf(f, "#  quantities divided by -k^2 with k in Mpc^-1; use format=camb to match CAMB)\n");
    }
    if (with_t) {
      fprintf(f, "# t_i   stands for theta_i(k,z) with above normalization \n");
      fprintf(f, "# t_tot stands for (sum_i [rho_i+p_i] theta_i)/(sum_i [rho_i+p_i]))(k,z)\n");
    }
    fprintf(f, "#\n#");
    int col = 1;
    char title[64];
    outfile_title(f, col++, "k (h/Mpc)");
    for (int s = 0; with_d && s < ba->n_species; s++)
      if (sl->delta[s] >= 0) {
        snprintf(title, sizeof title, "d_%s", ba->type[s]->name);
        outfile_title(f, col++, title);
      }
    if (with_d) {
      outfile_title(f, col++, "d_m");
      outfile_title(f, col++, "d_tot");
      outfile_title(f, col++, "phi");
      outfile_title(f, col++, "psi");
    }
    for (int s = 0; with_t && s < ba->n_species; s++)
      if (sl->theta[s] >= 0) {
        snprintf(title, sizeof title, "t_%s", ba->type[s]->name);
        outfile_title(f, col++, title);
      }
    if (with_t) outfile_title(f, col++, "t_tot");
    fprintf(f, "\n");
  }
  for (int ik = 0; ik < n_k_file; ik++) {
    value(f, pt->k[ik] / ba->h);
    for (int s = 0; with_d && s < ba->n_species; s++)
      if (sl->delta[s] >= 0) value(f, perturbations_sample(pt, ia, ik, iz, sl->delta[s]));
    if (with_d) {
      value(f, perturbations_sample(pt, ia, ik, iz, sl->delta_m));
      value(f, perturbations_sample(pt, ia, ik, iz, sl->delta_tot));
      value(f, perturbations_sample(pt, ia, ik, iz, sl->phi));
      value(f, perturbations_sample(pt, ia, ik, iz, sl->psi));
    }
    for (int s = 0; with_t && s < ba->n_species; s++)
      if (sl->theta[s] >= 0) value(f, perturbations_sample(pt, ia, ik, iz, sl->theta[s]));
    if (with_t) value(f, perturbations_sample(pt, ia, ik, iz, sl->theta_tot));
    fprintf(f, " \n");
  }
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}

/* CAMB's transfer file (CAMB 1.x, 13 columns, which N-body initial-condition codes read): k/h, then
 * CAMB's variables over k^2 (k in 1/Mpc), for unit primordial curvature with CAMB's sign (CAMB's
 * curvature is minus CLASS's, so T = -delta/k^2 as CLASS's format = camb): CDM, baryon, photon,
 * massless and massive neutrinos, total matter (synchronous gauge, as CAMB), matter without massive
 * neutrinos, every species' density perturbation over the matter density (total_de), the Weyl
 * potential (phi + psi)/2, the Newtonian-gauge CDM and baryon velocities times k / conf_H, and the
 * baryon velocity in the CDM frame. The dark matter here may be the fields: the CDM columns hold
 * the dark matter (CDM and the fields, weighted by density, velocities by rho + p), so that an
 * initial-condition code makes its dark-matter particles from the field's spectrum. */
static int write_tk_camb(const struct perturbations *pt, const struct background *ba, const char *root,
                         int headers, int i_z, int ia, vf_err *err) {
  const int n_k_file = file_rows(pt);
  char path[2048];
  file_name(path, sizeof path, root, pt, i_z, "tk", ia);
  int iz = index_of_sample(pt, pt->z_pk[i_z]);
  VF_CHECK(err, iz >= 0, "spectra: z_pk = %g was not sampled", pt->z_pk[i_z]);
  struct bg_point bg;
  VF_TRY(err, background_at_z(ba, pt->z_pk[i_z], &bg, err));
  const struct pt_sample_layout *sl = &pt->sl;
  double rho_m = 0, rho_dm = 0, rho_plus_p_dm = 0;
  int has_field = 0;
  for (int s = 0; s < ba->n_species; s++) {
    if (sl->delta[s] < 0 || ba->type[s]->kind != SPECIES_MATTER) continue;
    rho_m += bg.rho[s];
    if (s == ba->index_b) continue;
    rho_dm += bg.rho[s];
    rho_plus_p_dm += bg.rho[s] + bg.p[s];
    has_field |= s != ba->index_cdm;
  }
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  if (headers) {
    fprintf(f, "# Transfer functions in CAMB's layout and normalisation (format = camb) at redshift z=%g\n",
            pt->z_pk[i_z]);
    if (pt->n_angles > 1) fprintf(f, "# for gamma_k = %g\n", pt->gamma_k[ia]);
    fprintf(f, "# CAMB's variables over k^2 (k in 1/Mpc) for unit primordial curvature, CAMB's sign: "
               "T = -delta/k^2; total = matter, synchronous gauge\n");
    if (has_field)
      fprintf(f, "# CDM and v_CDM are the dark matter's: CDM and the ultralight field(s), density-weighted\n");
    fprintf(f, "#");
    static const char *const title[] = {"k (h/Mpc)", "CDM",      "baryon", "photon", "nu",  "mass_nu", "total",
                                        "no_nu",     "total_de", "Weyl",   "v_CDM",  "v_b", "v_b-v_c"};
    for (size_t c = 0; c < sizeof title / sizeof title[0]; c++) outfile_title(f, (int)c + 1, title[c]);
    fprintf(f, "\n");
  }
  for (int ik = 0; ik < n_k_file; ik++) {
    double k = pt->k[ik], k2 = k * k;
    double delta_rho_m = 0, delta_rho_dm = 0, delta_rho_all = 0, theta_dm = 0; /* delta_rho_dm: then delta_dm */
    for (int s = 0; s < ba->n_species; s++) {
      if (sl->delta[s] < 0) continue;
      double delta_rho = bg.rho[s] * perturbations_sample(pt, ia, ik, iz, sl->delta[s]);
      delta_rho_all += delta_rho;
      if (ba->type[s]->kind != SPECIES_MATTER) continue;
      delta_rho_m += delta_rho;
      if (s == ba->index_b) continue;
      delta_rho_dm += delta_rho;
      if (sl->theta[s] >= 0) theta_dm += (bg.rho[s] + bg.p[s]) * perturbations_sample(pt, ia, ik, iz, sl->theta[s]);
    }
    if (rho_dm > 0) {
      delta_rho_dm /= rho_dm;
      theta_dm /= rho_plus_p_dm;
    } else { /* Omega_cdm = 0 without a field: the zero-density CDM that fixes the gauge */
      delta_rho_dm = perturbations_sample(pt, ia, ik, iz, sl->delta[ba->index_cdm]);
    }
    double alpha = perturbations_sample(pt, ia, ik, iz, sl->alpha);
    double theta_b = ba->index_b >= 0 ? perturbations_sample(pt, ia, ik, iz, sl->theta[ba->index_b]) : 0;
    double delta_b = ba->index_b >= 0 ? perturbations_sample(pt, ia, ik, iz, sl->delta[ba->index_b]) : 0;
    double delta_g = ba->index_g >= 0 ? perturbations_sample(pt, ia, ik, iz, sl->delta[ba->index_g]) : 0;
    double delta_ur = ba->index_ur >= 0 ? perturbations_sample(pt, ia, ik, iz, sl->delta[ba->index_ur]) : 0;
    double weyl = 0.5 * (perturbations_sample(pt, ia, ik, iz, sl->phi) + perturbations_sample(pt, ia, ik, iz, sl->psi));
    /* CAMB's velocities v = theta / k: Newtonian theta = synchronous theta + k^2 alpha */
    const double column[] = {-delta_rho_dm / k2,
                             -delta_b / k2,
                             -delta_g / k2,
                             -delta_ur / k2,
                             0., /* no massive neutrinos */
                             -delta_rho_m / rho_m / k2,
                             -delta_rho_m / rho_m / k2, /* no massive neutrinos: the same */
                             -delta_rho_all / rho_m / k2,
                             -weyl,
                             (theta_dm + k2 * alpha) / (bg.conf_H * k2),
                             (theta_b + k2 * alpha) / (bg.conf_H * k2),
                             -(theta_b - theta_dm) / (k * k2)};
    value(f, k / ba->h);
    for (size_t c = 0; c < sizeof column / sizeof column[0]; c++) value(f, column[c]);
    fprintf(f, " \n");
  }
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}

int spectra_write(const struct spectra *sp, const struct perturbations *pt, const struct background *ba,
                  const char *root, int headers, int camb_format, vf_err *err) {
  if (!pt->has_modes) return VF_OK;
  for (int i = 0; i < pt->n_z_pk; i++) {
    if (pt->output & PT_OUT_MPK) VF_TRY(err, write_pk(sp, pt, root, headers, i, 0, err));
    if ((pt->output & PT_OUT_MPK) && sp->has_cb) VF_TRY(err, write_pk(sp, pt, root, headers, i, 1, err));
    if (pt->output & (PT_OUT_MTK | PT_OUT_VTK))
      for (int ia = 0; ia < pt->n_angles; ia++)
        VF_TRY(err, (camb_format ? write_tk_camb : write_tk)(pt, ba, root, headers, i, ia, err));
  }
  return VF_OK;
}
