/* Transfer stage: the line-of-sight integrals (Seljak & Zaldarriaga 1996) of the perturbation
 * stage's sources (perturbations.h, PT_SRC_*), flat space, for temperature, E polarisation and the
 * lensing potential:
 *   Delta_l^T(q) = int dtau [S_T0 j_l(x) + S_T1 j_l'(x) + (S_PI/8) (3 j_l''(x) + j_l(x))/2],
 *     S_T0 = g (delta_g^N/4 + psi) + e^-kappa (phi + psi)'   (x = q (tau_0 - tau)),
 *   Delta_l^E(q) = sqrt((l+2)!/(l-2)!) int dtau (3/16) S_PI j_l(x) / x^2,
 *   Delta_l^phi(q) = -int_{tau_*}^{tau_0} dtau (phi + psi) (chi_* - chi)/(chi_* chi) j_l(x), chi = tau_0 - tau,
 * so that C_l^XY = 4 pi int dq/q P_R(q) Delta_l^X Delta_l^Y (harmonic.h). The sources are splined
 * in k from the modes onto a fine uniform q grid; j_l comes from a table (tools/bessel.h).
 * The lensing potential is computed this way for l < l_switch_limber only: beyond, the harmonic
 * stage uses Limber's approximation. Holds no species code: only the sources.
 *
 * Curved space (K = -Omega_k H0^2 != 0; Lesgourgues & Tram 2014, CLASS's radial functions): q =
 * nu sqrt|K| (nu an integer >= 3 when closed), the sources taken at k = sqrt(q^2 - K), chi =
 * sqrt|K| (tau_0 - tau), and with X = sqrt|K| / (k sinK chi), C = sqrt|K| cotK chi / k (both 1/x
 * when flat), s_2 = sqrt(1 - 3K/k^2) and Phi_l^nu(chi) (tools/hyperspherical.h) in place of j_l:
 *   j_l -> Phi_l, j_l' -> (sqrt|K| / k) dPhi_l/dchi, (3 j_l'' + j_l)/2 -> [(3 sqrt|K|^2/k^2) Phi_l'' +
 *   Phi_l] / (2 s_2), j_l / x^2 -> X^2 Phi_l / s_2 (E), and the lensing kernel with sinK:
 *   sinn(chi_* - chi) / (sinn(chi_*) sinn(chi)); C_l^XY = 4 pi int dk/k P_R(k) Delta_l^X Delta_l^Y. */
#ifndef VF_TRANSFER_H
#define VF_TRANSFER_H

#include "background.h"
#include "bessel.h"
#include "error.h"
#include "parser.h"
#include "perturbations.h"
#include "thermodynamics.h"

/* Precision: CLASS's names where CLASS has the same idea. */
struct transfer_precision {
  double l_logstep;        /* multipoles sampled with ratio l_logstep ... */
  int l_linstep;           /* ... until the step reaches l_linstep (CLASS: 1.12, 40) */
  int tensor_l_linstep;    /* the same for the tensor C_l (tensor_cl.c) */
  double q_linstep;        /* step of the q grid in units of 2 pi / tau_0 ... */
  double q_logstep;        /* ... logarithmic (ratio 1 + q_logstep) where that is finer */
  double bessel_x_step;    /* step of the table of j_l */
  double bessel_j_cut;     /* j_l below bessel_j_cut max|j_l| (x < l) is taken as 0 */
  int l_switch_limber;     /* lensing potential by Limber's approximation from this l on */
  double phi_points_per_period; /* lensing line of sight: points per 2 pi / q */
  double phi_q_max_over_l; /* 1/Mpc: the lensing line of sight of l stops at q = this (l + 25) */
  double points_per_period; /* T, E: source times used while their step is below 2 pi / (q this) ... */
  double late_q_max;       /* ... then, up to this q (1/Mpc), the sources splined onto such a grid; */
  double taper_periods;    /* beyond, a taper over this many periods of j_l after recombination, */
  double late_q_blend;     /* coming in smoothly in q up to late_q_blend late_q_max */
};

enum { TR_T, TR_E, TR_PHI, TR_N_TYPES };

struct nonlinear;

struct transfer {
  struct transfer_precision pr;
  int has[TR_N_TYPES];     /* which transfer functions were asked for (tCl, pCl, lCl) */
  int l_max;               /* largest multipole computed */
  int n_l;
  int *l;                  /* sampled multipoles, increasing, 2 .. l_max */
  char *l_neighbour_only;  /* 1: sampled for the couplings only (l_neighbours_top); the C_l are splined
                              through the others (clustered knots would bend the spline between them) */
  int n_l_phi;             /* Delta^phi is computed for il < n_l_phi (l < l_switch_limber) */
  int n_q;
  double *q;               /* 1/Mpc, increasing */
  double *k_of_q;          /* the modes' k of each q: sqrt(q^2 - K) (q itself when flat) */
  int sgnK;                /* the background's curvature sign and K (1/Mpc^2) */
  double K;
  double q_max_tp;         /* Delta^T, Delta^E are computed up to this q (0 beyond) */
  double *delta;           /* [(type * n_l + il) * n_q + iq] (zero where not computed) */
  double tau_0, tau_star;
  int index_angle;         /* the angle of the modes whose sources were integrated */
  struct bessel_table *bessel_cache; /* set by the caller (NULL after transfer_read): a table kept
                              between calls, used when it was made for the same multipoles, step and
                              cut and reaches far enough, else remade there; the caller frees it */
  const struct nonlinear *nl; /* set by the caller (NULL after transfer_read): with a non-linear method,
                              the lensing potential's source is scaled by sqrt(P_nl / P_lin) at each k
                              and tau, as CLASS (here and in the harmonic stage's Limber integrals) */
  int l_neighbours_top;    /* set by the caller (0 after transfer_read): l + 2 and l + 4 are sampled
                              too for the sampled l up to this one (the couplings of an anisotropic run) */
  /* temperature contributions (CLASS's key: tsw, eisw, lisw, dop, pol; all by default), the
   * early and late ISW split at early/late isw redshift (CLASS's default 50) */
  int switch_sw, switch_eisw, switch_lisw, switch_dop, switch_pol;
  double z_isw, tau_isw;
  int verbose;
};

/* Reads the precision keys and transfer_verbose. */
int transfer_read(struct transfer *tr, struct ini *ini, vf_err *err);
/* Computes Delta_l^X(q) for l = 2 .. l_max (the perturbations' l_max_sources) and the types of
 * pt->output, from the sources of the modes at angle index_angle. transfer_read's settings stay, so
 * one read serves several angles (transfer_free between them). */
int transfer_init(struct transfer *tr, const struct background *ba, const struct thermodynamics *th,
                  const struct perturbations *pt, int index_angle, vf_err *err);
void transfer_free(struct transfer *tr);

static inline double transfer_delta(const struct transfer *tr, int type, int il, int iq) {
  return tr->delta[((size_t)type * tr->n_l + il) * tr->n_q + iq];
}

#endif
