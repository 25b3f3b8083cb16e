/* VFDM isocurvature initial conditions (ic = ad, vfi or ic = vfi; doc/vfdm-physics.md, "Isocurvature: the
 * frozen mode as an initial mode"): the vector field's frozen longitudinal mode (vfdm_frozen.h) as an initial mode
 * of its own, with its primordial amplitude relative to the curvature perturbation R.
 *
 * The mode. Outside the horizon in the radiation era the longitudinal pair has, beside the adiabatic attractor,
 * the frozen solution G: Z = X + (1 + p/2) Y grows as a (X = r theta delta_L0, Y = delta_L1, p = kappa theta
 * = (k tau)^2), with delta_L1 = Z (1 + p/6) and delta_L0 = q delta_L1, q = (theta (1 + r) - 2 kappa) / (1 + 2 r)
 * (the derivation is at vfdm_frozen_start). It is a longitudinal field perturbation frozen outside the horizon
 * (delta A_L minus its metric part constant), which no adiabatic start fixes: initial data, e.g. left by
 * inflation (Kitajima et al. 2023, as the paper cites). Its amplitude S is defined by
 *   Z = S(k) a / a_osc    (a_osc: m a = H_conf),
 * the delta_L1 the mode would have at the oscillation if it kept growing as outside the horizon: the scale of
 * the attractor's own delta_L1 = 16 kappa eta_0 (which is 16 R at kappa = 1) at that time.
 *
 * The spectrum (CLASS's way, with R): S(k) = f_vfi (k/k_pivot)^(dn_vfi/2) R(k), i.e. P_S = f_vfi^2
 * (k/k_pivot)^dn_vfi P_R: dn_vfi is the tilt relative to R's (CLASS's n_cdi - n_s; the running is R's). With
 * ic = ad, vfi the correlation is c_ad_vfi, -1 ... 1: P = P[ad + c S G] + (1 - c^2) P[S G] (every C_l likewise,
 * unlensed; lensed after the sum). Each mode is integrated with unit amplitude (vfdm_iso_unit_state), the transfers
 * weighted afterwards (vfdm_iso_weights; pt_mode_solve), into two uncorrelated components when |c| < 1
 * (perturbations_types.h, n_comp). ic = vfi alone: the pure mode (c_ad_vfi unused). */
#ifndef VF_VFDM_ISO_H
#define VF_VFDM_ISO_H

#include "parser.h"

struct vfdm_iso {
  int on;         /* vfi in the ic list */
  int with_ad;    /* ad in it too */
  double f;       /* f_vfi */
  double dn;      /* dn_vfi */
  double c_ad;    /* c_ad_vfi, -1 ... 1, with ad */
  double k_pivot; /* 1/Mpc, the primordial spectrum's (its key, read again) */
};

/* The keys (ic, f_vfi, dn_vfi, c_ad_vfi, k_pivot); is_frw: the mode needs the Bianchi I attractor. */
int vfdm_iso_read(struct ini *ini, struct vfdm_iso *iso, int is_frw, vf_err *err);

/* S(k)/R(k) = f_vfi (k/k_pivot)^(dn_vfi/2) split when with_ad into c_ad_vfi of it (correlated with R) and
 * sqrt(1 - c_ad_vfi^2) of it (uncorrelated); without the adiabatic mode all of it is "correlated" (one state). */
void vfdm_iso_weights(const struct vfdm_iso *iso, double k, int with_ad, double *correlated, double *uncorrelated);

/* delta_L0, delta_L1 (the paper's variables) of the unit mode (S = 1) at a_over_aosc = a / a_osc, for kappa, y,
 * theta of the background. */
void vfdm_iso_unit_state(double a_over_aosc, double kappa, double y, double theta, double *d_L0, double *d_L1);

#endif
