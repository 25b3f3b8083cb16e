/* Tensor C_l: the line-of-sight integrals of the tensor modes' sources (perturbations_tensor.c:
 * T = -h' e^-kappa + g P, P_s = sqrt6 g P) and their harmonic integrals, flat space,
 *   Delta_l^T(k) = int dtau T sqrt(3/8 (l+2)!/(l-2)!) j_l(x)/x^2,
 *   Delta_l^E(k) = int dtau P_s (1/4) [j_l'' + 4 j_l'/x + (2/x^2 - 1) j_l],
 *   Delta_l^B(k) = int dtau P_s (1/2) [j_l' + 2 j_l/x],                       x = k (tau_0 - tau)
 * (Zaldarriaga & Seljak 1997's radial functions in the normalisation of Tram & Lesgourgues 2013, as
 * CLASS), and C_l^XY = 4 pi int dq/q P_h(q) Delta_l^X Delta_l^Y (primordial.h: P_h), by the trapezoid
 * rule on the q grid (q_logstep, q_linstep: Delta_l oscillates in q with period 2 pi / (tau_0 - tau_*)).
 * The sources are splined in k from the modes (tensor_k_step_rs) onto each q; the source times resolve
 * 2 pi / k_max after recombination and are thinned to 2 pi / q for each q. Sampled in l as the scalar
 * C_l (l_logstep, tensor_l_linstep), splined in l to every l. */
#ifndef VF_TENSOR_CL_H
#define VF_TENSOR_CL_H

#include "error.h"
#include "harmonic.h"
#include "perturbations.h"
#include "primordial.h"
#include "transfer.h"

struct tensor_cl {
  int l_max;          /* l_max_tensors */
  int has_t, has_p;   /* tCl, pCl */
  double *cl[CL_N];   /* C_l (not l(l+1)C_l/2pi) at l = 0 .. l_max for TT, EE, TE, BB; NULL otherwise */
};

/* From the tensor instance pt (tensor = 1, initialised) with the transfer stage's precision
 * settings (l_logstep, l_linstep, bessel_x_step, bessel_j_cut). */
int tensor_cl_init(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                   const struct primordial *pm, vf_err *err);
/* The same from driven modes on the tensor instance pt's source times (the sourced waves, cmb/gw_cl.h): at k
 * (n_k, increasing, reaching the tensor modes' k_max), T and P_s packed src[(ik * pt->n_tau_src + it) * 2 + 0|1],
 * per unit of P_R(k) / 3: C_l^XY = 4 pi int dq/q (P_R / 3) Delta_l^X Delta_l^Y. */
int tensor_cl_sourced_init(struct tensor_cl *tc, const struct transfer_precision *trp, const struct perturbations *pt,
                           const double *k, int n_k, const double *src, const struct primordial *pm, vf_err *err);
void tensor_cl_free(struct tensor_cl *tc);
/* Adds the tensor spectra into hr's (for l <= min(l_max, hr->l_max)), allocating those hr lacks
 * (BB, and all four in a run without scalars: then hr->l_max = tc->l_max). */
int tensor_cl_add(const struct tensor_cl *tc, struct harmonic *hr, vf_err *err);

#endif
