/* The C_l of the gravitational waves the scalar modes source through a vector field's Bianchi I background
 * (gw_cl = yes, with output gw and tCl or pCl; doc/vfdm-gravitational-waves.md, "The sourced waves' C_l").
 *
 * Each scalar mode k (up to the tensor C_l's k_max) drives the tensor system of the primordial waves
 * (perturbations_tensor.c: the photons' temperature and polarisation with Thomson scattering, the neutrinos)
 * with its own wave's source, from zero (perturbations_gw.h: pt_gw_cl_solve); the line-of-sight and harmonic
 * integrals are the tensor C_l's (tensor_cl.h). Normalisation: the wave is the + polarisation alone, h_ij =
 * H eps+_ij with eps+ : eps+ = 2, so sum_ij <h_ij h_ij> = 2 P_R H^2 per ln k, while the primordial tensors'
 * single h stands for 1/sqrt6 of sum_ij <h_ij h_ij>^(1/2) (CLASS's normalisation, perturbations_tensor.c):
 * C_l = 4 pi int dk/k (P_R / 3) Delta_l[H]^2. The statistically isotropic C_l (the m-average) of a linearly
 * polarised wave are those of an unpolarised one with the same sum_ij <h_ij h_ij> (its helicities +-2 add,
 * their EB and TB cancel), and the cross spectra with the scalar T and E vanish in them: for one k the
 * scalar's a_lm carry spin weight 0 and the wave's +-2, and sum_m Y_lm(k) (+-2)Y*_lm(k) = 0; they live in the
 * couplings of l to l' (cl_anisotropy.h), which are not computed for the waves.
 *
 * Per angle gamma_k: the spectra every mode at that angle would give (as cl_angles.h's); the isotropic part:
 * their direction average, as Omega_GW's (spectra_gw_direction_weights). Written to <root>cl_gw.dat; with t in
 * modes also added to the total spectra (cl.dat, the per-angle files) before lensing. */
#ifndef VF_GW_CL_H
#define VF_GW_CL_H

#include "error.h"
#include "harmonic.h"
#include "perturbations.h"
#include "primordial.h"
#include "tensor_cl.h"
#include "transfer.h"

struct gw_cl {
  int n_angles;                          /* 0: not asked for */
  double gamma_k[PT_MAX_ANGLES];
  struct tensor_cl angle[PT_MAX_ANGLES]; /* per angle */
  struct tensor_cl iso;                  /* the isotropic part */
};

/* From the main run's modes pt (pt->gw_cl_sources) on the tensor instance pt_t's source times; zeroed when
 * pt has no gw_cl. */
int gw_cl_init(struct gw_cl *g, const struct transfer_precision *trp, const struct perturbations *pt,
               const struct perturbations *pt_t, const struct primordial *pm, vf_err *err);
void gw_cl_free(struct gw_cl *g);
/* <root>cl_gw.dat: l(l+1) C_l / 2pi (dimensionless, as cl.dat), the isotropic part then each angle's. */
int gw_cl_write(const struct gw_cl *g, const char *path, int headers, vf_err *err);

#endif
