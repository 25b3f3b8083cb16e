/* Perturbation stage: scalar modes (k, gamma_k) in the synchronous gauge comoving with CDM
 * (Ma & Bertschinger 1995), adiabatic initial conditions, integrated in conformal time with the
 * stiff solver, in parallel over modes (OpenMP). Each registered species contributes its own
 * variables (include/species/species_pt.h); the driver adds the metric and the approximations of
 * Blas, Lesgourgues & Tram 2011 (tight coupling, fluid neutrinos, radiation streaming).
 *
 * Results: at each sample redshift (z_pk, and a grid from 0 to max(z_pk, z_max_pk)) every mode's transfer
 * quantities (delta and theta of each species, delta_m, delta_cb, delta_tot, theta_tot, phi, psi), and the
 * full history of the modes closest to k_output_values. Reads only background and thermodynamics. */
#ifndef VF_PERTURBATIONS_H
#define VF_PERTURBATIONS_H

#include "perturbations_types.h"

/* Reads output, z_pk, z_max_pk, P_k_max_h/Mpc | P_k_max_1/Mpc, k_output_values, gamma_k,
 * perturbations_verbose and the precision keys. `h` converts h/Mpc. */
int perturbations_read(struct perturbations *pt, struct ini *ini, double h, vf_err *err);
/* Angles gamma_k of `key`: finite and in [0, pi], else an error (one beyond pi suggests degrees). */
int perturbations_check_angles(struct ini *ini, const char *key, const double *gamma, int n, vf_err *err);
int perturbations_init(struct perturbations *pt, const struct background *ba,
                       const struct thermodynamics *th, vf_err *err);
void perturbations_free(struct perturbations *pt);
/* The reach in k (1/Mpc) of the temperature and polarisation modes: cmb_k_max_tau0_over_l_max
 * max(l_max_sources, l_max_scalars + cmb_k_l_margin, cmb_k_l_floor) / (tau_0 angular_rescaling) (known after
 * init). */
double perturbations_k_max_tp(const struct perturbations *pt);

/* Writes <root>perturbations_k<i>_s.dat for each k_output_values entry (suffix _g<j> per angle
 * when there are several angles). */
int perturbations_write(const struct perturbations *pt, const char *root, int headers, vf_err *err);

#endif
