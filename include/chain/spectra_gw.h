/* The energy spectrum today of the gravitational waves the scalar modes source (output = gw;
 * perturbations_gw.h integrates them, doc/vfdm-gravitational-waves.md derives them):
 *   Omega_GW(k, gamma_k) = P_R(k) (H'^2 + k^2 H^2)_0 / (12 H_0^2),
 * the + polarisation only (the x one is not sourced by adiabatic scalar modes), (H'^2 + k^2 H^2)_0 the
 * free wave's per unit curvature R; from rho_GW = <h_ij' h_ij'> / (32 pi G a^2) with eps+ : eps+ = 2 and
 * <H'^2> = (H'^2 + k^2 H^2) / 2 over a period. The isotropic part averages over the directions of k,
 * int_0^1 d cos(gamma_k), with Omega / sin^4 gamma_k (the source carries sin^2 gamma_k) interpolated
 * linearly in cos^2 gamma_k between the run's angles (exact when the scalar modes do not depend on
 * gamma_k; with one angle that is the assumption). The characteristic strain is h_c = sqrt(6 Omega) H_0 / k
 * (<h_ij h_ij> = 2 int d ln f h_c^2), at f = c k / (2 pi). */
#ifndef VF_SPECTRA_GW_H
#define VF_SPECTRA_GW_H

#include "background.h"
#include "error.h"
#include "perturbations.h"
#include "primordial.h"

struct gw_spectrum {
  int n_k, n_angles;
  double gamma_k[PT_MAX_ANGLES];
  double *k, *f_hz;     /* 1/Mpc, Hz: the modes with k tau_0 >= GW_K_TAU0_MIN */
  double *omega;        /* [ia * n_k + ik] */
  double *omega_iso, *h_c;
  double tau_wkb_max;   /* Mpc: the latest hand-over to the invariant */
  double omega_A_max;   /* the largest |sigma_A| / (4 conf_H) of the background: the field's share
                           before it oscillates, which sets the first-order source's reliability */
  int unreliable;       /* omega_A_max > GW_OMEGA_A_RELIABLE (the note of spectra_gw_note) */
  double tau_smooth;    /* Mpc: from here the source is smooth (species_pt.gw_source_smooth_from: the field's
                           oscillation cut off) */
  double k_oscillating; /* 1/Mpc: modes above, k tau_smooth > GW_K_TAU_OSC_MAX, saw the field oscillate near or
                           inside the horizon (the note) */
  double k_cl_max;      /* 1/Mpc: the last mode the sourced C_l take (gw_cl), 0 without them */
};

/* Modes that are waves today: k tau_0 at least this (the invariant is H'^2 + k^2 H^2 to O((k tau_0)^-2)) */
#define GW_K_TAU0_MIN 10.
/* Outside the horizon the source's two terms cancel to 13 % (doc/vfdm-gravitational-waves.md): the
 * neglected O(Omega_A^2) terms change H by about -17 Omega_A (measured slope 0.968 at Omega_A = 0.0019),
 * 10 % at this share. */
#define GW_OMEGA_A_RELIABLE 0.006
/* Room for every note spectra_gw_note writes (its callers' buffers) */
enum { GW_NOTE_SIZE = 2048 };

/* Before its cut-off the field's oscillation makes the source swing at 2 m a with ~300x the smooth source's size,
 * which the wave feels once k tau is not small: the result then follows how well the scalar mode tracks the
 * oscillation. Omega_GW between tol_perturbations_integration 3e-6 and 1e-8 (k <= 1 h/Mpc, gamma_k = pi/2):
 * 1e-24 eV, all the dark matter, 6 % mean, 127 % at single modes with k tau_smooth = 4 - 11, a few % below 2;
 * 1e-22 eV 0.2 % / 4 %; 1e-26 eV (Omega_vf = 0.01) 0.4 % / 9 %; 1e-18 eV (every k tau_smooth < 0.1) 0.04 % / 0.8 %. */
#define GW_K_TAU_OSC_MAX 0.1

/* Zeroed struct when pt->gw is 0. */
int spectra_gw_init(struct gw_spectrum *gw, const struct perturbations *pt, const struct background *ba,
                    const struct primordial *pm, vf_err *err);
void spectra_gw_free(struct gw_spectrum *gw);
/* The isotropic part's weights w[ia] over pt's angles, for any quantity that, as Omega_GW, carries sin^4 gamma_k
 * times a function linear in cos^2 gamma_k between the angles (the sourced waves' C_l, cmb/gw_cl.h):
 * iso = sum_ia w[ia] X(gamma_ia) (w = 0 at sin gamma_k = 0; with one angle 8/15 / sin^4). */
int spectra_gw_direction_weights(const struct perturbations *pt, double *w, vf_err *err);
/* The note on the approximation, or "" when none: a line for the file header and the terminal. */
void spectra_gw_note(const struct gw_spectrum *gw, char *buf, size_t size);
/* <root>gw.dat */
int spectra_gw_write(const struct gw_spectrum *gw, const char *path, int headers, vf_err *err);

#endif
