/* The sourced waves' C_l (include/cmb/gw_cl.h). */
#include "gw_cl.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "constants.h"
#include "outfile.h"
#include "spectra_gw.h"

int gw_cl_init(struct gw_cl *g, const struct transfer_precision *trp, const struct perturbations *pt,
               const struct perturbations *pt_t, const struct primordial *pm, vf_err *err) {
  memset(g, 0, sizeof *g);
  if (!pt->gw || !pt->gw_cl) return VF_OK;
  VF_CHECK(err, pt->gw_cl_sources != NULL && pt->gw_cl_tensors == pt_t, "gw_cl: the modes have no sourced tensor sources");
  double w[PT_MAX_ANGLES];
  VF_TRY(err, spectra_gw_direction_weights(pt, w, err));
  g->n_angles = pt->n_angles;
  memcpy(g->gamma_k, pt->gamma_k, sizeof g->gamma_k);
  const size_t per_angle = (size_t)pt->gw_cl_n_k * pt_t->n_tau_src * 2;
  for (int ia = 0; ia < pt->n_angles; ia++)
    VF_TRY(err, tensor_cl_sourced_init(&g->angle[ia], trp, pt_t, pt->k, pt->gw_cl_n_k, pt->gw_cl_sources + ia * per_angle,
                                       pm, err));
  struct tensor_cl *iso = &g->iso;
  *iso = g->angle[0];
  for (int c = 0; c < CL_N; c++) {
    iso->cl[c] = NULL;
    if (g->angle[0].cl[c] == NULL) continue;
    iso->cl[c] = vf_calloc((size_t)iso->l_max + 1, sizeof(double), err);
    VF_CHECK(err, iso->cl[c] != NULL, "gw_cl: no memory for C_l to l = %d", iso->l_max);
    for (int ia = 0; ia < g->n_angles; ia++)
      for (int l = 2; l <= iso->l_max; l++) iso->cl[c][l] += w[ia] * g->angle[ia].cl[c][l];
  }
  return VF_OK;
}

void gw_cl_free(struct gw_cl *g) {
  for (int ia = 0; ia < g->n_angles; ia++) tensor_cl_free(&g->angle[ia]);
  tensor_cl_free(&g->iso);
  memset(g, 0, sizeof *g);
}

static const char *const names[CL_N] = {"TT", "EE", "TE", "BB", "", "", ""};

int gw_cl_write(const struct gw_cl *g, const char *path, int headers, vf_err *err) {
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  FILE *f = out.f;
  const struct tensor_cl *set[PT_MAX_ANGLES + 1];
  set[0] = &g->iso;
  for (int ia = 0; ia < g->n_angles; ia++) set[1 + ia] = &g->angle[ia];
  if (headers) {
    fprintf(f, "# the sourced gravitational waves' dimensionless [l(l+1)/2pi] C_l's (gw_cl; doc/vfdm-gravitational-waves.md):\n"
               "# the isotropic part (_gw), then each angle gamma_k's (_gw_g<i>), unlensed; the cross spectra with the\n"
               "# scalar T, E vanish in the C_l (include/cmb/gw_cl.h)\n");
    for (int ia = 0; ia < g->n_angles; ia++) fprintf(f, "# gamma_k of g%d = %.10g rad\n", ia, g->gamma_k[ia]);
    fprintf(f, "# 1:l     ");
    int col = 2;
    for (int s = 0; s <= g->n_angles; s++)
      for (int c = 0; c < CL_N; c++) {
        if (set[s]->cl[c] == NULL) continue;
        char title[48];
        if (s == 0) snprintf(title, sizeof title, "%d:%s_gw", col++, names[c]);
        else snprintf(title, sizeof title, "%d:%s_gw_g%d", col++, names[c], s - 1);
        fprintf(f, "%-25s", title);
      }
    fprintf(f, "\n");
  }
  for (int l = 2; l <= g->iso.l_max; l++) {
    fprintf(f, "%5d", l);
    for (int s = 0; s <= g->n_angles; s++)
      for (int c = 0; c < CL_N; c++)
        if (set[s]->cl[c] != NULL) fprintf(f, "%25.12e", l * (l + 1.) * set[s]->cl[c][l] / (2. * VF_PI));
    fprintf(f, " \n");
  }
  return outfile_finish(&out, ferror(f) ? VF_ERR : VF_OK, err);
}
