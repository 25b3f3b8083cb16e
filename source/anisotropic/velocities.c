/* Relative velocity spectrum of baryons and dark matter. */
#include "velocities.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "derived.h"
#include "outfile.h"
#include "spline.h"

#define VBC_OUTPUT_REFINE 4 /* rows of the file per mode interval, as the pk files */

int velocities_read(struct velocities *vel, struct ini *ini, struct angle_modes *am, vf_err *err) {
  memset(vel, 0, sizeof *vel);
  char value[512] = "";
  VF_TRY(err, ini_get_string(ini, "output", value, sizeof value, NULL, err));
  char *save = NULL;
  for (char *item = strtok_r(value, ", \t", &save); item != NULL; item = strtok_r(NULL, ", \t", &save))
    if (strcmp(item, "vbc") == 0) vel->wanted = 1;
  if (!vel->wanted) return VF_OK;
  vel->n_z = am->pt_input.n_z_pk;
  memcpy(vel->z, am->pt_input.z_pk, sizeof(double) * (size_t)vel->n_z);
  vel->n_angles = am->pt_input.n_angles;
  memcpy(vel->gamma_k, am->pt_input.gamma_k, sizeof(double) * (size_t)vel->n_angles);
  for (int ia = 0; ia < vel->n_angles; ia++) VF_TRY(err, angle_modes_want(am, vel->gamma_k[ia], err));
  return VF_OK;
}

static int index_of_sample(const struct perturbations *pt, double z) {
  for (int i = 0; i < pt->n_z; i++)
    if (pt->z[i] == z) return i;
  return -1;
}

/* The relative velocity per unit curvature of every mode of one (z, angle), into row. */
static int fill_row(const struct background *ba, const struct perturbations *pt, int ia, double z, double *row,
                    vf_err *err) {
  int iz = index_of_sample(pt, z);
  VF_CHECK(err, iz >= 0, "velocities: z = %g was not sampled by the perturbations", z);
  VF_CHECK(err, ba->index_b >= 0 && pt->sl.theta[ba->index_b] >= 0, "velocities: no baryon velocity");
  struct bg_point bg;
  VF_TRY(err, background_at_z(ba, z, &bg, err));
  /* weights (rho + p) of the dark-matter species: matter other than baryons */
  double weight[BG_MAX_SPECIES], weight_sum = 0;
  for (int s = 0; s < ba->n_species; s++) {
    int is_dm = ba->type[s]->kind == SPECIES_MATTER && s != ba->index_b;
    weight[s] = is_dm ? bg.rho[s] + bg.p[s] : 0;
    weight_sum += weight[s];
  }
  VF_CHECK(err, weight_sum > 0, "velocities: no dark matter at z = %g", z);
  for (int ik = 0; ik < pt->n_k; ik++) {
    double k = pt->k[ik], theta_dm = 0;
    for (int s = 0; s < ba->n_species; s++)
      if (weight[s] > 0 && pt->sl.theta[s] >= 0)
        theta_dm += weight[s] * perturbations_sample(pt, ia, ik, iz, pt->sl.theta[s]);
    theta_dm /= weight_sum;
    double theta_b = perturbations_sample(pt, ia, ik, iz, pt->sl.theta[ba->index_b]);
    row[ik] = (theta_b - theta_dm) / k * VBC_C_KM_S;
    VF_CHECK(err, isfinite(row[ik]), "velocities: v_rel = %g at k = %g 1/Mpc, z = %g", row[ik], k, z);
  }
  return VF_OK;
}

static int init_tables(struct velocities *vel, const struct background *ba, const struct angle_modes *am,
                       const struct primordial *pm, vf_err *err) {
  vel->h = ba->h;
  vel->pm = pm;
  const struct perturbations *pt0;
  const struct spectra *sp;
  int ia0;
  VF_TRY(err, angle_modes_find(am, vel->gamma_k[0], &pt0, &sp, &ia0, err));
  vel->n_k = pt0->n_k;
  VF_CHECK(err, vel->n_k >= 4, "velocities: %d modes are too few", vel->n_k);
  size_t n_tab = (size_t)vel->n_z * vel->n_angles * vel->n_k;
  VF_ALLOC(err, vel->ln_k, vel->n_k);
  VF_ALLOC(err, vel->v_rel, n_tab);
  VF_ALLOC(err, vel->d2, n_tab);
  VF_ALLOC(err, vel->v2_mean, (size_t)vel->n_z * vel->n_angles);
  for (int ik = 0; ik < vel->n_k; ik++) vel->ln_k[ik] = log(pt0->k[ik]);
  for (int ia = 0; ia < vel->n_angles; ia++) {
    const struct perturbations *pt;
    int i_pt;
    VF_TRY(err, angle_modes_find(am, vel->gamma_k[ia], &pt, &sp, &i_pt, err));
    VF_CHECK(err, pt->n_k == vel->n_k && pt->k[0] == pt0->k[0] && pt->k[pt->n_k - 1] == pt0->k[pt0->n_k - 1],
             "velocities: the angles have different mode grids");
    VF_CHECK(err, pt->n_comp == 1,
             "velocities: the relative velocity of one initial state, not of a partly correlated isocurvature mode "
             "(|c_ad_vfi| < 1)");
    for (int iz = 0; iz < vel->n_z; iz++) {
      size_t row = ((size_t)iz * vel->n_angles + ia) * vel->n_k;
      VF_TRY(err, fill_row(ba, pt, i_pt, vel->z[iz], vel->v_rel + row, err));
      VF_TRY(err, spline_init1(vel->ln_k, vel->v_rel + row, vel->n_k, SPLINE_NOT_A_KNOT, vel->d2 + row, err));
      VF_TRY(err, velocities_v2_mean(vel, iz, ia, pt->k[0], pt->k[pt->n_k - 1], &vel->v2_mean[iz * vel->n_angles + ia],
                                     err));
    }
  }
  return VF_OK;
}

int velocities_init(struct velocities *vel, const struct background *ba, const struct angle_modes *am,
                    const struct primordial *pm, vf_err *err) {
  if (!vel->wanted) return VF_OK;
  if (init_tables(vel, ba, am, pm, err) != VF_OK) {
    velocities_free(vel);
    vf_err_push(err, __FILE__, __LINE__, __func__);
    return VF_ERR;
  }
  double k0 = exp(vel->ln_k[0]) / vel->h, k1 = exp(vel->ln_k[vel->n_k - 1]) / vel->h;
  for (int iz = 0; iz < vel->n_z; iz++)
    for (int ia = 0; ia < vel->n_angles; ia++)
      printf(" -> z = %g, gamma_k = %.6g: <v_bdm^2>^(1/2) = %.6f km/s (k = %g to %g h/Mpc)\n", vel->z[iz],
             vel->gamma_k[ia], sqrt(vel->v2_mean[iz * vel->n_angles + ia]), k0, k1);
  return VF_OK;
}

void velocities_free(struct velocities *vel) {
  free(vel->ln_k);
  free(vel->v_rel);
  free(vel->d2);
  free(vel->v2_mean);
  vel->ln_k = vel->v_rel = vel->d2 = vel->v2_mean = NULL;
  vel->n_k = 0;
}

static int check_indices(const struct velocities *vel, int iz, int ia, vf_err *err) {
  VF_CHECK(err, vel->n_k > 0, "velocities: not computed (output = vbc)");
  VF_CHECK(err, iz >= 0 && iz < vel->n_z, "velocities: z_pk index %d outside [0, %d)", iz, vel->n_z);
  VF_CHECK(err, ia >= 0 && ia < vel->n_angles, "velocities: angle index %d outside [0, %d)", ia, vel->n_angles);
  return VF_OK;
}

static double clamp_ln_k(const struct velocities *vel, double k) {
  return fmin(fmax(log(k), vel->ln_k[0]), vel->ln_k[vel->n_k - 1]);
}

int velocities_delta_v2_at(const struct velocities *vel, int iz, int ia, double k, double *delta_v2, vf_err *err) {
  VF_TRY(err, check_indices(vel, iz, ia, err));
  VF_CHECK(err, k > 0 && log(k) >= vel->ln_k[0] - 1e-12 && log(k) <= vel->ln_k[vel->n_k - 1] + 1e-12,
           "velocities: k = %g 1/Mpc outside the modes [%g, %g]", k, exp(vel->ln_k[0]), exp(vel->ln_k[vel->n_k - 1]));
  size_t row = ((size_t)iz * vel->n_angles + ia) * vel->n_k;
  double v;
  VF_TRY(err, spline_eval1(vel->ln_k, vel->v_rel + row, vel->d2 + row, vel->n_k, clamp_ln_k(vel, k), &v, NULL, err));
  *delta_v2 = primordial_spectrum(vel->pm, k) * v * v;
  return VF_OK;
}

/* Simpson's rule in ln k on VBC_SUBSTEPS steps per mode interval (the spline of v_rel between). */
#define VBC_SUBSTEPS 8

int velocities_v2_mean(const struct velocities *vel, int iz, int ia, double k_min, double k_max, double *v2,
                       vf_err *err) {
  VF_TRY(err, check_indices(vel, iz, ia, err));
  VF_CHECK(err, k_min > 0 && k_max > k_min && log(k_min) >= vel->ln_k[0] - 1e-12 &&
                    log(k_max) <= vel->ln_k[vel->n_k - 1] + 1e-12,
           "velocities: the range [%g, %g] 1/Mpc is not inside the modes [%g, %g]", k_min, k_max,
           exp(vel->ln_k[0]), exp(vel->ln_k[vel->n_k - 1]));
  double x0 = clamp_ln_k(vel, k_min), x1 = clamp_ln_k(vel, k_max);
  double mean_step = (vel->ln_k[vel->n_k - 1] - vel->ln_k[0]) / (vel->n_k - 1);
  int n = 2 * (int)ceil((x1 - x0) / mean_step * VBC_SUBSTEPS / 2.);
  double dx = (x1 - x0) / n, sum = 0;
  for (int i = 0; i <= n; i++) {
    double delta_v2, x = i == n ? x1 : x0 + i * dx;
    VF_TRY(err, velocities_delta_v2_at(vel, iz, ia, exp(x), &delta_v2, err));
    sum += (i == 0 || i == n ? 1. : (i % 2 ? 4. : 2.)) * delta_v2;
  }
  *v2 = sum * dx / 3.;
  return VF_OK;
}

int velocities_write(const struct velocities *vel, const char *root, int headers, vf_err *err) {
  if (!vel->wanted) return VF_OK;
  for (int iz = 0; iz < vel->n_z; iz++) {
    char path[2048], zpart[32] = "";
    if (vel->n_z > 1) snprintf(zpart, sizeof zpart, "z%d_", iz + 1);
    snprintf(path, sizeof path, "%s%svbc.dat", root, zpart);
    struct outfile out;
    VF_TRY(err, outfile_open(&out, path, err));
    FILE *f = out.f;
    double k0 = exp(vel->ln_k[0]) / vel->h, k1 = exp(vel->ln_k[vel->n_k - 1]) / vel->h;
    if (headers) {
      fprintf(f, "# Relative velocity power spectrum of baryons and dark matter at redshift z=%g\n", vel->z[iz]);
      fprintf(f, "# Delta_v^2(k) = Delta_zeta^2(k) ((theta_b - theta_dm)/k)^2 c^2, theta_dm the (rho+p)-weighted "
                 "velocity divergence of the dark matter\n");
      fprintf(f, "# for k=%g to %g h/Mpc,\n", k0, k1);
      fprintf(f, "# number of wavenumbers equal to %d\n", (vel->n_k - 1) * VBC_OUTPUT_REFINE + 1);
      for (int ia = 0; ia < vel->n_angles; ia++) {
        char angle[64] = "";
        if (vel->n_angles > 1) snprintf(angle, sizeof angle, " for gamma_k = %.6g", vel->gamma_k[ia]);
        fprintf(f, "# <v_bdm^2>^(1/2) = (int dk/k Delta_v^2 over k = %g to %g h/Mpc)^(1/2) = %.6f km/s%s\n", k0, k1,
                sqrt(vel->v2_mean[iz * vel->n_angles + ia]), angle);
      }
      fprintf(f, "#");
      int col = 1;
      outfile_title(f, col++, "k (h/Mpc)");
      for (int ia = 0; ia < vel->n_angles; ia++) {
        char title[64];
        if (vel->n_angles > 1)
          snprintf(title, sizeof title, "Delta_v^2(gamma_k=%.6g) (km/s)^2", vel->gamma_k[ia]);
        else
          snprintf(title, sizeof title, "Delta_v^2 (km/s)^2");
        outfile_title(f, col++, title);
      }
      fprintf(f, "\n");
    }
    int n_out = (vel->n_k - 1) * VBC_OUTPUT_REFINE + 1, status = VF_OK;
    for (int i = 0; i < n_out; i++) {
      int j = i / VBC_OUTPUT_REFINE;
      double ln_k = j == vel->n_k - 1 ? vel->ln_k[j]
                                       : vel->ln_k[j] + (double)(i % VBC_OUTPUT_REFINE) / VBC_OUTPUT_REFINE *
                                                            (vel->ln_k[j + 1] - vel->ln_k[j]);
      fprintf(f, "%25.12e", exp(ln_k) / vel->h);
      for (int ia = 0; ia < vel->n_angles; ia++) {
        double delta_v2;
        if (status == VF_OK) status = velocities_delta_v2_at(vel, iz, ia, exp(ln_k), &delta_v2, err);
        if (status == VF_OK) fprintf(f, "%25.12e", delta_v2);
      }
      fprintf(f, " \n");
    }
    VF_TRY(err, outfile_finish(&out, status, err));
  }
  return VF_OK;
}

void velocities_derived(const struct velocities *vel, struct derived_list *d) {
  if (vel->v2_mean == NULL) return;
  for (int iz = 0; iz < vel->n_z; iz++)
    for (int ia = 0; ia < vel->n_angles; ia++) {
      char name[64], zpart[16] = "", gpart[16] = "";
      if (vel->n_z > 1) snprintf(zpart, sizeof zpart, "_z%d", iz + 1);
      if (vel->n_angles > 1) snprintf(gpart, sizeof gpart, "_g%d", ia);
      snprintf(name, sizeof name, "v_bdm_rms%s%s", zpart, gpart);
      derived_add(d, name, sqrt(vel->v2_mean[iz * vel->n_angles + ia]), "km/s");
    }
}
