/* Omega_GW(k) and h_c(f) of the sourced waves (include/chain/spectra_gw.h). */
#include "spectra_gw.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "outfile.h"

/* The background's largest |sigma_A| / (4 conf_H), over ln a (on the attractor sigma_A = -4 conf_H Omega_A). */
static int omega_A_max(const struct background *ba, double *out, vf_err *err) {
  *out = 0;
  const int n = 2000;
  for (int i = 0; i <= n; i++) {
    double loga = ba->loga_min + (ba->loga_max - ba->loga_min) * i / n;
    struct bg_point p;
    VF_TRY(err, background_at_loga(ba, loga, &p, err));
    *out = fmax(*out, fabs(background_metric_shear(ba, &p)) / (4. * p.conf_H));
  }
  return VF_OK;
}

/* int_0^1 (1 - mu^2)^2 B(mu^2) dmu, B linear in mu^2 between the nodes (x, b) (x increasing), constant
 * beyond; Simpson's rule on a grid fine against the nodes */
static double direction_average(const double *x, const double *b, int n) {
  const int m = 2000;
  double sum = 0;
  int j = 0;
  for (int i = 0; i <= m; i++) {
    double mu = (double)i / m, x2 = mu * mu, B;
    while (j + 1 < n && x[j + 1] < x2) j++;
    if (n == 1 || x2 <= x[0])
      B = b[0];
    else if (x2 >= x[n - 1])
      B = b[n - 1];
    else
      B = b[j] + (b[j + 1] - b[j]) * (x2 - x[j]) / (x[j + 1] - x[j]);
    double wgt = (i == 0 || i == m) ? 1. : (i % 2 ? 4. : 2.);
    sum += wgt * (1. - x2) * (1. - x2) * B;
  }
  return sum / (3. * m);
}

int spectra_gw_direction_weights(const struct perturbations *pt, double *w, vf_err *err) {
  int nodes[PT_MAX_ANGLES], n_nodes = 0;
  for (int ia = 0; ia < pt->n_angles; ia++) {
    w[ia] = 0;
    if (sin(pt->gamma_k[ia]) > 1e-6) nodes[n_nodes++] = ia;
  }
  VF_CHECK(err, n_nodes > 0, "the sourced waves (output = gw): no angle gamma_k with sin(gamma_k) > 0 (at gamma_k = 0 nothing is "
                             "sourced): add pi/2 to gamma_k");
  for (int i = 0; i < n_nodes; i++)
    for (int j = i + 1; j < n_nodes; j++) {
      double ci = cos(pt->gamma_k[nodes[i]]), cj = cos(pt->gamma_k[nodes[j]]);
      if (cj * cj < ci * ci) {
        int t = nodes[i];
        nodes[i] = nodes[j];
        nodes[j] = t;
      }
    }
  /* the average is linear in the nodes' values: node i's weight is the average of the i-th unit vector */
  double x[PT_MAX_ANGLES], b[PT_MAX_ANGLES];
  for (int i = 0; i < n_nodes; i++) {
    double c = cos(pt->gamma_k[nodes[i]]);
    x[i] = c * c;
  }
  for (int i = 0; i < n_nodes; i++) {
    for (int j = 0; j < n_nodes; j++) b[j] = i == j;
    double s2 = 1. - x[i];
    w[nodes[i]] = direction_average(x, b, n_nodes) / (s2 * s2);
  }
  return VF_OK;
}

int spectra_gw_init(struct gw_spectrum *gw, const struct perturbations *pt, const struct background *ba,
                    const struct primordial *pm, vf_err *err) {
  memset(gw, 0, sizeof *gw);
  if (!pt->gw) return VF_OK;
  double w[PT_MAX_ANGLES]; /* the isotropic part's weights of the angles (sin gamma_k > 0 only) */
  VF_TRY(err, spectra_gw_direction_weights(pt, w, err));
  gw->n_angles = pt->n_angles;
  memcpy(gw->gamma_k, pt->gamma_k, sizeof gw->gamma_k);
  int k0 = 0;
  while (k0 < pt->n_k && pt->k[k0] * pt->tau_0 < GW_K_TAU0_MIN) k0++;
  gw->n_k = pt->n_k - k0;
  VF_ALLOC(err, gw->k, gw->n_k + 1);
  VF_ALLOC(err, gw->f_hz, gw->n_k + 1);
  VF_ALLOC(err, gw->omega, (size_t)gw->n_angles * gw->n_k + 1);
  VF_ALLOC(err, gw->omega_iso, gw->n_k + 1);
  VF_ALLOC(err, gw->h_c, gw->n_k + 1);
  const double H0 = ba->H0;
  for (int ik = 0; ik < gw->n_k; ik++) {
    double k = pt->k[k0 + ik], PR = primordial_spectrum(pm, k);
    gw->k[ik] = k;
    gw->f_hz[ik] = k * VF_C_SI / (2. * VF_PI * VF_MPC_SI);
    for (int ia = 0; ia < pt->n_angles; ia++) {
      size_t at = (size_t)ia * pt->n_k + k0 + ik;
      gw->omega[(size_t)ia * gw->n_k + ik] = PR * pt->gw_energy[at] / (12. * H0 * H0);
      gw->tau_wkb_max = fmax(gw->tau_wkb_max, pt->gw_tau_wkb[at]);
    }
    gw->omega_iso[ik] = 0;
    for (int ia = 0; ia < pt->n_angles; ia++) gw->omega_iso[ik] += w[ia] * gw->omega[(size_t)ia * gw->n_k + ik];
    gw->h_c[ik] = sqrt(6. * gw->omega_iso[ik]) * H0 / k;
  }
  VF_TRY(err, omega_A_max(ba, &gw->omega_A_max, err));
  gw->unreliable = gw->omega_A_max > GW_OMEGA_A_RELIABLE;
  for (int s = 0; s < ba->n_species; s++) {
    const struct species_pt *spt = ba->type[s]->pt;
    if (spt != NULL && spt->gw_source_smooth_from != NULL) gw->tau_smooth = fmax(gw->tau_smooth, spt->gw_source_smooth_from(ba, s));
  }
  gw->k_oscillating = gw->tau_smooth > 0 ? GW_K_TAU_OSC_MAX / gw->tau_smooth : HUGE_VAL;
  if (pt->gw_cl && pt->gw_cl_n_k > 0) gw->k_cl_max = pt->k[pt->gw_cl_n_k - 1];
  return VF_OK;
}

void spectra_gw_free(struct gw_spectrum *gw) {
  free(gw->k);
  free(gw->f_hz);
  free(gw->omega);
  free(gw->omega_iso);
  free(gw->h_c);
  memset(gw, 0, sizeof *gw);
}

/* Appends to the note, a line per call. */
static void note_line(char *buf, size_t size, const char *fmt, ...) {
  size_t used = strlen(buf);
  if (used + 2 >= size) return;
  if (used > 0) buf[used++] = '\n', buf[used] = 0;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf + used, size - used, fmt, ap);
  va_end(ap);
}

void spectra_gw_note(const struct gw_spectrum *gw, char *buf, size_t size) {
  buf[0] = 0;
  if (gw->n_k > 0 && gw->k[gw->n_k - 1] > gw->k_oscillating)
    note_line(buf, size,
              "note: output = gw: the modes above k = %.3g 1/Mpc (k tau > %g at tau = %.3g Mpc, where the field's "
              "oscillation is cut off, vf_theta_cutoff) saw it oscillate near or inside the horizon: their Omega_GW "
              "depends on the integration's tolerance (factors of a few at 1e-24 eV) and is not reliable.",
              gw->k_oscillating, GW_K_TAU_OSC_MAX, gw->tau_smooth);
  /* measured (doc/vfdm-gravitational-waves.md, "Convergence in k"): such modes keep the sourced C_l from
   * converging as the tensor modes' k_max grows; without them (1e-18 eV) they converge */
  if (gw->k_cl_max > gw->k_oscillating)
    note_line(buf, size,
              "note: gw_cl: the sourced C_l take modes to k = %.3g 1/Mpc, above %.3g 1/Mpc: there they are not converged "
              "in k (1e-24 eV: BB at l = 250 +42 %%, then +21 %% as tensor_k_max_tau0_over_l_max goes 3 -> 6 -> 12); "
              "raise tensor_k_max_tau0_over_l_max to see how far they move.",
              gw->k_cl_max, gw->k_oscillating);
  if (gw->unreliable)
    note_line(buf, size,
              "note: output = gw: the field's share before it oscillates is %.3g (|sigma_A| / 4 conf_H) > %g: the "
              "first-order source (first order in sigma/H, doc/vfdm-gravitational-waves.md) cancels to 13 %% outside "
              "the horizon and its neglected O(Omega_A^2) terms are > 10 %% of it: Omega_GW is not reliable here (not "
              "even its sign outside the horizon at 0.048)",
              gw->omega_A_max, GW_OMEGA_A_RELIABLE);
}

int spectra_gw_write(const struct gw_spectrum *gw, const char *path, int headers, vf_err *err) {
  struct outfile out;
  VF_TRY(err, outfile_open(&out, path, err));
  if (headers) {
    char note[GW_NOTE_SIZE];
    spectra_gw_note(gw, note, sizeof note);
    fprintf(out.f, "# Gravitational waves sourced by the scalar modes through the vector field's Bianchi I background\n"
                   "# (first order in the perturbations and in sigma/H; + polarisation; doc/vfdm-gravitational-waves.md).\n"
                   "# Omega_GW(k) today per ln k, isotropic: averaged over the directions of k (Omega / sin^4 gamma_k\n"
                   "# linear in cos^2 gamma_k between the angles); per angle: as if every k had that gamma_k.\n"
                   "# h_c = sqrt(6 Omega_GW) H_0 / k. Modes with k tau_0 >= %g; handed to the adiabatic invariant by\n"
                   "# tau = %.4g Mpc at the latest. Field's share before its oscillation: %.3g.\n",
            GW_K_TAU0_MIN, gw->tau_wkb_max, gw->omega_A_max);
    for (char *line = note, *end; note[0] && line != NULL; line = end ? end + 1 : NULL) {
      end = strchr(line, '\n');
      fprintf(out.f, "# %.*s\n", end ? (int)(end - line) : (int)strlen(line), line);
    }
    fprintf(out.f, "#");
    int c = 1;
    outfile_title(out.f, c++, "k [1/Mpc]");
    outfile_title(out.f, c++, "f [Hz]");
    outfile_title(out.f, c++, "Omega_GW");
    outfile_title(out.f, c++, "h_c");
    for (int ia = 0; ia < gw->n_angles; ia++) {
      char t[64];
      snprintf(t, sizeof t, "Omega_GW(gamma=%.4g)", gw->gamma_k[ia]);
      outfile_title(out.f, c++, t);
    }
    fprintf(out.f, "\n");
  }
  for (int ik = 0; ik < gw->n_k; ik++) {
    fprintf(out.f, "%25.13e%25.13e%25.13e%25.13e", gw->k[ik], gw->f_hz[ik], gw->omega_iso[ik], gw->h_c[ik]);
    for (int ia = 0; ia < gw->n_angles; ia++) fprintf(out.f, "%25.13e", gw->omega[(size_t)ia * gw->n_k + ik]);
    fprintf(out.f, "\n");
  }
  VF_TRY(err, outfile_commit(&out, err));
  return VF_OK;
}
