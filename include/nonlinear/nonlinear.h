/* Non-linear stage (CLASS's `fourier`): P_nl(k, gamma_k, z) from the spectra stage's linear P(k, z)
 * (total matter, and the cold species' "cb" with a non-cold one) by a method: halofit (halofit.h) or
 * HMcode (hmcode.h). Holds no species code. Results are ln(P_nl / P_lin) on the spectra's modes and
 * sample redshifts, so P_nl at any (k, z) inside them is P_lin times the ratio splined in ln k and in
 * ln(1+z); where the method cannot find its non-linear scale (high z: sigma < 1 on every scale the
 * modes resolve) the ratio is 1, as in CLASS. Also the factor sqrt(P_nl / P_lin) by which the CMB
 * stages scale the lensing potential's source.
 *
 * Fields: the method is applied to the linear spectrum of the run, which holds the field; these fits
 * were calibrated on CDM, so the run and the pk_nl files say so (nl->note). With a vector field the
 * per-angle spectra P(k, gamma_k) are treated as doc/nonlinear.md derives: the method's halo terms
 * from the statistically isotropic part, the two-halo (quasi-linear) term from each angle.
 *
 * Writes <root>[z<i>_]pk_nl.dat (and pk_cb_nl.dat) in CLASS's layout. Reads only the stages below. */
#ifndef VF_NONLINEAR_H
#define VF_NONLINEAR_H

#include "background.h"
#include "error.h"
#include "halofit.h"
#include "hmcode.h"
#include "parser.h"
#include "perturbations.h"
#include "primordial.h"
#include "spectra.h"

enum nl_method { NL_NONE, NL_HALOFIT, NL_HMCODE };

struct nonlinear {
  /* inputs (nonlinear_read) */
  enum nl_method method;
  struct halofit_precision hf;
  struct hmcode_params hm;
  double min_k_max;       /* nonlinear_min_k_max (halofit_min_k_max, hmcode_min_k_max): 1/Mpc */
  double lensing_z_max;   /* nonlinear_lensing_z_max: samples up to here for the lensing correction */
  double lensing_k_max;   /* nonlinear_lensing_k_max (h/Mpc): the lensing potential's modes reach this */
  int verbose;            /* nonlinear_verbose */
  /* results */
  int n_k, n_z, n_angles, has_cb;
  double *ln_k, *ln_1pz;  /* copies of the spectra's */
  double gamma_k[PT_MAX_ANGLES]; /* the angles (radians) */
  int n_computed;         /* samples iz < n_computed have the correction (z increasing) */
  double *ln_ratio, *d2_ratio;       /* [(ia * n_z + iz) * n_k + ik], ln(P_nl / P_lin), spline in ln k;
                                        several angles: row ia = n_angles is the isotropic part's */
  double *ln_ratio_cb, *d2_ratio_cb; /* the same for the cold species (has_cb) */
  double *k_nl;           /* [ia * n_z + iz]: the method's non-linear scale (halofit's k_sigma, HMcode's
                             1/R_nl), 1/Mpc; NAN where not computed */
  int ia_lensing;         /* the angle row of nonlinear_density_factor */
  int n_edge;             /* 1: the correction ends between two samples, at ln(1+z) = x_edge, where */
  double x_edge;          /* ratio_edge is its ln(P_nl / P_lin) (row ia_lensing): the lensing */
  double *ratio_edge;     /* potential's correction ends there, not at the coarser sample */
  const struct spectra *sp; /* the linear spectra (not owned) */
  char note[1024];        /* the approximation made for the run's species ("" for CDM and baryons) */
};

/* Reads non_linear (CLASS's `non linear`), hmcode_version, feedback model, eta_0, c_min,
 * log10T_heat_hmcode, z_infinity, pk_eq, nonlinear_min_k_max, halofit_min_k_max, hmcode_min_k_max,
 * the halofit precision keys, nonlinear_lensing_z_max, nonlinear_lensing_k_max and nonlinear_verbose;
 * with a method, raises the modes' reach (pt->k_max_nonlinear) and, for the lensing potential, the
 * sample redshifts' and its modes' (pt->z_max_nonlinear, pt->k_max_lensing_nonlinear, with output lCl). */
int nonlinear_read(struct nonlinear *nl, struct ini *ini, struct perturbations *pt, vf_err *err);
int nonlinear_init(struct nonlinear *nl, const struct background *ba, const struct perturbations *pt,
                   const struct primordial *pm, const struct spectra *sp, vf_err *err);
void nonlinear_free(struct nonlinear *nl);

/* P_nl(k, z) in Mpc^3 at angle index ia (k in 1/Mpc), for the total matter and the cold species.
 * Without a method these are the linear spectra. */
int nonlinear_pk_at(const struct nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err);
int nonlinear_pk_cb_at(const struct nonlinear *nl, double k, double z, int ia, double *pk, vf_err *err);
/* The non-linear scale at z (1/Mpc), splined in ln(1+z); an error where it was not computed. */
int nonlinear_k_nl_at(const struct nonlinear *nl, double z, int ia, double *k_nl, vf_err *err);
/* sqrt(P_nl / P_lin) of the total matter at k (1/Mpc; the end values outside the modes) and z: 1
 * without a method and beyond the last computed sample. With several angles, that of the
 * isotropic part (ia_lensing). */
double nonlinear_density_factor(const struct nonlinear *nl, double k, double z);

/* Writes the pk_nl files (output mPk with a method) beside the spectra's pk files. */
int nonlinear_write(const struct nonlinear *nl, const struct perturbations *pt, const char *root, int headers,
                    vf_err *err);

#endif
