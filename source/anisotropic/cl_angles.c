/* The CMB of a vector field: per-angle spectra and the statistically isotropic part
 * (include/anisotropic/cl_angles.h). */
#include "cl_angles.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quad.h"

int cl_angles_read(struct cl_angles *ca, struct ini *ini, int n_vf, int output, int l_max_cl, vf_err *err) {
  memset(ca, 0, sizeof *ca);
  char where[256];
  ca->couplings = 1;
  int found_couplings, found_nodes;
  VF_TRY(err, ini_get_bool(ini, "cl_anisotropy", &ca->couplings, &found_couplings, err));
  ca->n_nodes = ca->couplings ? 4 : 3; /* the couplings' L = 6 needs 4 (cl_anisotropy.h) */
  VF_TRY(err, ini_get_int(ini, "cl_isotropic_nodes", &ca->n_nodes, &found_nodes, err));
  VF_CHECK(err, ca->n_nodes >= 1 && ca->n_nodes <= CL_ANGLES_MAX_NODES, "%s: %d must be in [1, %d]",
           ini_where(ini, "cl_isotropic_nodes", where, sizeof where), ca->n_nodes, CL_ANGLES_MAX_NODES);
  VF_TRY(err, ini_get_double(ini, "cl_modulation_g_star", &ca->g_star, NULL, err));
  ini_where(ini, "cl_modulation_g_star", where, sizeof where);
  VF_CHECK(err, ca->g_star > -1 && ca->g_star < 10, "%s: %g must be in (-1, 10): P_R (1 + g* mu^2) must stay positive",
           where, ca->g_star);
  VF_CHECK(err, ca->g_star == 0 || (output & PT_OUT_CL), "%s: the modulation acts on the C_l only: add tCl, pCl or lCl to 'output'",
           where);
  VF_CHECK(err, ca->g_star == 0 || !(output & ~PT_OUT_CL),
           "%s: the modulation acts on the C_l only (P(k) and transfer files would not carry it): keep only tCl, pCl, lCl in 'output'",
           where);
  VF_CHECK(err, ca->g_star == 0 || n_vf == 0, "%s: a test of the couplings without a vector field: set Omega_vf = 0", where);
  ca->field = n_vf > 0;
  ca->active = (output & PT_OUT_CL) && (ca->field || ca->g_star != 0);
  for (int i = 0; !ca->active && i < 2; i++)
    if (i == 0 ? found_couplings : found_nodes)
      ini_note(ini, "%s has no effect here (it serves C_l runs with a vector field or cl_modulation_g_star)",
               ini_where(ini, i == 0 ? "cl_anisotropy" : "cl_isotropic_nodes", where, sizeof where));
  VF_CHECK(err, !ca->active || !ca->couplings || l_max_cl >= 6,
           "%s: the couplings of l to l + 4 need l_max_scalars >= 6 (or cl_anisotropy = no)",
           ini_where(ini, "l_max_scalars", where, sizeof where));
  return VF_OK;
}

/* transfer and harmonic stages at angle ia of pt into *hr, times the modulation factor (lensed
 * into *le when asked), and the couplings into I when I != NULL; bessel_cache (or NULL): the table
 * of j_l kept from one call to the next (the nodes share their multipoles and q range). */
static int spectra_at_angle(const struct background *ba, const struct thermodynamics *th,
                            const struct perturbations *pt, int ia, const struct primordial *pm,
                            const struct transfer *tr_settings, const struct harmonic *hr_settings,
                            const struct cl_options *co, double modulation, struct harmonic *hr, struct lensing *le,
                            double *I[HC_N][HC_N_DL], struct bessel_table *bessel_cache, vf_err *err) {
  struct transfer tr = *tr_settings;
  tr.bessel_cache = bessel_cache;
  if (I != NULL) tr.l_neighbours_top = pt->l_max_cl;
  const struct transfer tr_input = tr;
  VF_TRY(err, transfer_init(&tr, ba, th, pt, ia, err));
  *hr = *hr_settings;
  int status = harmonic_init(hr, ba, th, pt, &tr, pm, pt->l_max_sources_phi, err);
  if (status == VF_OK && I != NULL) status = harmonic_couplings(hr_settings, ba, th, pt, &tr, pm, pt->l_max_cl, I, err);
  transfer_free(&tr);
  if (status == VF_OK)
    status = harmonic_add_components(hr, I, hr_settings, &tr_input, ba, th, pt, ia, pm, pt->l_max_cl, err);
  for (int c = 0; status == VF_OK && c < CL_N; c++)
    for (int l = 0; hr->has[c] && l <= hr->l_max_pp; l++) hr->cl[c][l] *= modulation;
  if (status == VF_OK && co->lensing && le != NULL) status = cl_lens(co, hr, pt->l_max_cl, le, err);
  if (status != VF_OK) vf_err_push(err, __FILE__, __LINE__, __func__);
  return status;
}

/* iso += w hr (allocating iso's arrays like hr's at the first node) */
static int accumulate(struct harmonic *iso, const struct harmonic *hr, double w, int first, vf_err *err) {
  if (first) {
    iso->l_max = hr->l_max;
    iso->l_max_pp = hr->l_max_pp;
    for (int c = 0; c < CL_N; c++) {
      iso->has[c] = hr->has[c];
      if (hr->has[c]) VF_ALLOC(err, iso->cl[c], hr->l_max_pp + 1);
    }
  }
  for (int c = 0; c < CL_N; c++)
    if (iso->has[c])
      for (int l = 0; l <= iso->l_max_pp; l++) iso->cl[c][l] += w * hr->cl[c][l];
  return VF_OK;
}

static void free_couplings(double *I[HC_N][HC_N_DL]) {
  for (int p = 0; p < HC_N; p++)
    for (int d = 0; d < HC_N_DL; d++) {
      free(I[p][d]);
      I[p][d] = NULL;
    }
}

/* One node: its spectra (hr_node: unmodulated) and couplings into the isotropic part and the
 * anisotropy; without a vector field every node has the modes of angle 0, so the first node's
 * spectra and couplings serve all. */
static int add_node(struct cl_angles *ca, int i, const struct background *ba, const struct thermodynamics *th,
                    const struct perturbations *pn, const struct primordial *pm, const struct transfer *tr_settings,
                    const struct harmonic *hr_settings, const struct cl_options *co, struct harmonic *hr_node,
                    double *I[HC_N][HC_N_DL], struct bessel_table *bessel_cache, struct harmonic *iso, vf_err *err) {
  if (ca->field || i == 0) {
    harmonic_free(hr_node);
    free_couplings(I);
    VF_TRY(err, spectra_at_angle(ba, th, pn, ca->field ? i : 0, pm, tr_settings, hr_settings, co, 1., hr_node, NULL,
                                 ca->couplings ? I : NULL, bessel_cache, err));
  }
  const double modulation = 1. + ca->g_star * ca->mu[i] * ca->mu[i];
  if (!ca->couplings) return accumulate(iso, hr_node, ca->w[i] * modulation, i == 0, err);
  if (i == 0) {
    int has[HC_N];
    for (int p = 0; p < HC_N; p++) has[p] = I[p][0] != NULL;
    VF_TRY(err, cl_anisotropy_init(&ca->an, pn->l_max_cl, has, err));
  }
  cl_anisotropy_add_node(&ca->an, I, ca->mu[i], ca->w[i], modulation);
  return accumulate(iso, hr_node, ca->w[i] * modulation, i == 0, err);
}

int cl_angles_compute(struct cl_angles *ca, const struct background *ba, const struct thermodynamics *th,
                      const struct perturbations *pt, const struct perturbations *pt_input,
                      const struct primordial *pm, const struct transfer *tr_settings,
                      const struct harmonic *hr_settings, const struct cl_options *co, struct harmonic *iso,
                      struct lensing *iso_le, vf_err *err) {
  ca->n_angles = pt->n_angles;
  for (int ia = 0; ia < pt->n_angles; ia++) {
    double mu = cos(pt->gamma_k[ia]);
    VF_TRY(err, spectra_at_angle(ba, th, pt, ia, pm, tr_settings, hr_settings, co, 1. + ca->g_star * mu * mu,
                                 &ca->hr[ia], &ca->le[ia], NULL, NULL, err));
  }
  /* the nodes: the positive half of the rule of order 2 n on (-1, 1); its weights integrate over (0, 1) */
  double x[2 * CL_ANGLES_MAX_NODES], w[2 * CL_ANGLES_MAX_NODES];
  VF_TRY(err, quad_gauss_legendre(2 * ca->n_nodes, -1., 1., x, w, err));
  for (int i = 0; i < ca->n_nodes; i++) {
    ca->mu[i] = x[ca->n_nodes + i];
    ca->w[i] = w[ca->n_nodes + i];
  }
  const struct perturbations *pn = pt;
  if (ca->field) {
    struct perturbations *modes = &ca->pt_nodes;
    *modes = *pt_input;
    modes->n_angles = ca->n_nodes;
    for (int i = 0; i < ca->n_nodes; i++) modes->gamma_k[i] = acos(ca->mu[i]);
    modes->angles_set_by_caller = 1;
    modes->output &= PT_OUT_CL; /* the sources only: this run writes no file */
    modes->n_k_output = 0;
    modes->l_max_sources = pt->l_max_sources;
    modes->l_max_sources_phi = pt->l_max_sources_phi;
    VF_TRY(err, perturbations_init(modes, ba, th, err));
    ca->has_nodes = 1;
    pn = modes;
  }
  struct harmonic hr_node;
  memset(&hr_node, 0, sizeof hr_node);
  struct bessel_table bessel_cache;
  memset(&bessel_cache, 0, sizeof bessel_cache);
  double *I[HC_N][HC_N_DL] = {{NULL}};
  int status = VF_OK;
  for (int i = 0; i < ca->n_nodes && status == VF_OK; i++)
    status = add_node(ca, i, ba, th, pn, pm, tr_settings, hr_settings, co, &hr_node, I, &bessel_cache, iso, err);
  bessel_table_free(&bessel_cache);
  harmonic_free(&hr_node);
  free_couplings(I);
  VF_TRY(err, status);
  if (ca->couplings) cl_anisotropy_finish(&ca->an);
  if (co->lensing) VF_TRY(err, cl_lens(co, iso, pt->l_max_cl, iso_le, err));
  return VF_OK;
}

int cl_angles_write(const struct cl_angles *ca, const struct cl_options *co, double T_cmb, const char *root,
                    int headers, int verbose, vf_err *err) {
  for (int ia = 0; ia < ca->n_angles; ia++) {
    char suffix[16];
    snprintf(suffix, sizeof suffix, "_g%d", ia);
    VF_TRY(err, cl_write(co, &ca->hr[ia], &ca->le[ia], T_cmb, root, suffix, headers, verbose, err));
  }
  return ca->couplings ? cl_anisotropy_write(&ca->an, root, headers, verbose, err) : VF_OK;
}

void cl_angles_free(struct cl_angles *ca) {
  for (int ia = 0; ia < ca->n_angles; ia++) {
    harmonic_free(&ca->hr[ia]);
    lensing_free(&ca->le[ia]);
  }
  if (ca->has_nodes) perturbations_free(&ca->pt_nodes);
  cl_anisotropy_free(&ca->an);
  ca->has_nodes = 0;
  ca->n_angles = 0;
}
