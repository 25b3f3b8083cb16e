/* d P / d ln a_* from one run (include/anisotropic/epoch_derivative.h). */
#include "epoch_derivative.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "outfile.h"

int epoch_derivative_read(struct epoch_derivative *ed, struct ini *ini, const struct background *ba,
                          const struct perturbations *pt, vf_err *err) {
  memset(ed, 0, sizeof *ed);
  int found = 0;
  char where[256];
  VF_TRY(err, ini_get_bool(ini, "vf_dpk_dlna_star", &ed->wanted, &found, err));
  if (!ed->wanted) return VF_OK;
  int n_vf;
  background_mode_angles(ba, &n_vf);
  VF_CHECK(err, n_vf > 0, "%s: needs a vector field (Omega_vf > 0)", ini_where(ini, "vf_dpk_dlna_star", where, sizeof where));
  VF_CHECK(err, (pt->output & PT_OUT_MPK) && pt->ic_ad,
           "%s: needs output mPk and the adiabatic mode in ic (the derivative of its state)",
           ini_where(ini, "vf_dpk_dlna_star", where, sizeof where));
  return VF_OK;
}

int epoch_derivative_init(struct epoch_derivative *ed, const struct perturbations *pt_template,
                          const struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                          const struct primordial *pm, vf_err *err) {
  if (!ed->wanted) return VF_OK;
  ed->pt = *pt_template;
  ed->pt.ic_epoch_derivative = 1;
  ed->pt.n_ic_iso = 0; /* the isocurvature modes do not depend on a_* */
  ed->pt.n_k_output = 0;
  ed->has_pt = 1;
  VF_TRY(err, perturbations_init(&ed->pt, ba, th, err));
  VF_CHECK(err, ed->pt.n_k == pt->n_k && ed->pt.n_z == pt->n_z && ed->pt.n_angles == pt->n_angles,
           "d P / d ln a_*: the derivative run has other modes than the main one (%d, %d)", ed->pt.n_k, pt->n_k);
  int iz = -1;
  for (int i = 0; i < pt->n_z; i++)
    if (fabs(pt->z[i] - pt->z_pk[0]) < 1e-10 * (1. + pt->z_pk[0])) iz = i;
  VF_CHECK(err, iz >= 0, "d P / d ln a_*: z = %g is not a sample", pt->z_pk[0]);
  ed->n_k = pt->n_k;
  ed->n_angles = pt->n_angles;
  ed->h = ba->h;
  ed->z = pt->z_pk[0];
  memcpy(ed->gamma_k, pt->gamma_k, sizeof ed->gamma_k);
  VF_ALLOC(err, ed->k, ed->n_k);
  VF_ALLOC(err, ed->pk, (size_t)ed->n_k * ed->n_angles);
  VF_ALLOC(err, ed->dpk, (size_t)ed->n_k * ed->n_angles);
  for (int ik = 0; ik < ed->n_k; ik++) {
    double k = pt->k[ik];
    VF_CHECK(err, fabs(ed->pt.k[ik] / k - 1) < 1e-12, "d P / d ln a_*: mode %d at k = %g, not %g", ik, ed->pt.k[ik], k);
    ed->k[ik] = k;
    double norm = 2. * VF_PI * VF_PI / (k * k * k) * primordial_spectrum(pm, k);
    for (int ia = 0; ia < ed->n_angles; ia++) {
      /* with isocurvature, t_ad is the component correlated with R, T_ad + c S/R T_iso, and the uncorrelated one
       * (pt->n_comp = 2) adds to P but not to its derivative */
      double t_ad = perturbations_sample(pt, ia, ik, iz, pt->sl.delta_m), t2 = t_ad * t_ad;
      for (int ic = 1; ic < pt->n_comp; ic++) t2 += pow(perturbations_sample_comp(pt, ic, ia, ik, iz, pt->sl.delta_m), 2);
      double t_d = perturbations_sample(&ed->pt, ia, ik, iz, pt->sl.delta_m);
      ed->pk[ia * ed->n_k + ik] = norm * t2;
      ed->dpk[ia * ed->n_k + ik] = 2. * norm * t_ad * t_d;
    }
  }
  return VF_OK;
}

int epoch_derivative_write(const struct epoch_derivative *ed, const char *root, int headers, vf_err *err) {
  if (!ed->wanted) return VF_OK;
  char path[2048];
  snprintf(path, sizeof path, "%spk_dlna_star.dat", root);
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  double h3 = ed->h * ed->h * ed->h;
  if (headers) {
    fprintf(f, "# Linear P(k) and its derivative d P / d ln a_* (vf_frozen_mode_epoch) at redshift z=%g, at the modes\n",
            ed->z);
    fprintf(f, "# (one run: the transfer of the frozen mode that d/d ln a_* of the initial state is; doc/vfdm-physics.md)\n");
    fprintf(f, "#");
    int col = 1;
    outfile_title(f, col++, "k (h/Mpc)");
    for (int ia = 0; ia < ed->n_angles; ia++) {
      char title[2][64];
      snprintf(title[0], sizeof title[0], "P(gamma_k=%.6g) (Mpc/h)^3", ed->gamma_k[ia]);
      snprintf(title[1], sizeof title[1], "dP/dlna*(gamma_k=%.6g)", ed->gamma_k[ia]);
      outfile_title(f, col++, title[0]);
      outfile_title(f, col++, title[1]);
    }
    fprintf(f, "\n");
  }
  for (int ik = 0; ik < ed->n_k; ik++) {
    fprintf(f, " %24.12e", ed->k[ik] / ed->h);
    for (int ia = 0; ia < ed->n_angles; ia++)
      fprintf(f, " %24.12e %24.12e", ed->pk[ia * ed->n_k + ik] * h3, ed->dpk[ia * ed->n_k + ik] * h3);
    fprintf(f, "\n");
  }
  return outfile_commit(&out, err);
}

void epoch_derivative_free(struct epoch_derivative *ed) {
  if (ed->has_pt) perturbations_free(&ed->pt);
  free(ed->k);
  free(ed->pk);
  free(ed->dpk);
  ed->k = ed->pk = ed->dpk = NULL;
  ed->has_pt = 0;
}
