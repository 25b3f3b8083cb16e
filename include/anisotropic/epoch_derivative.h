/* d P / d ln a_* from one run (vf_dpk_dlna_star = yes; doc/vfdm-physics.md, "What a_* changes"): the model
 * systematic of a vector field's P(k, gamma_k) at gamma_k != pi/2.
 *
 * The adiabatic state depends on a_* (vf_frozen_mode_epoch) only through its frozen longitudinal part, which is
 * linear in J(N; N_*) and so in the mode's amplitude: d/d ln a_* of the initial state is the frozen mode G with
 * delta_L1 = X (a_s/a_*) beta_* (1 - p/3) (vfdm_frozen_start_derivative), and nothing else of the state depends on
 * a_*. Its transfer T_d, from the perturbation stage run once more with that initial mode (the same input, so the
 * same modes), gives
 *   d P / d ln a_* = 2 (2 pi^2 / k^3) P_R T_ad T_d,   d ln P / d ln a_* = 2 T_d / T_ad
 * exactly (P is quadratic in the mode amplitudes), at the modes' k, for each gamma_k, at z_pk[0]; written to
 * <root>pk_dlna_star.dat. It costs one more perturbation stage. With a vector-field isocurvature mode (ic = ad, vfi),
 * which does not depend on a_*, T_ad is the transfer correlated with R (T_ad + c S/R T_vfi) and P has the
 * uncorrelated component's power too (perturbations_types.h, n_comp). */
#ifndef VF_EPOCH_DERIVATIVE_H
#define VF_EPOCH_DERIVATIVE_H

#include "background.h"
#include "parser.h"
#include "perturbations.h"
#include "primordial.h"
#include "thermodynamics.h"

struct epoch_derivative {
  int wanted;              /* vf_dpk_dlna_star = yes */
  struct perturbations pt; /* the derivative mode's run */
  int has_pt;
  int n_k, n_angles;
  double h, z;
  double gamma_k[PT_MAX_ANGLES];
  double *k;               /* 1/Mpc */
  double *pk, *dpk;        /* [ia * n_k + ik]: P and d P / d ln a_* (Mpc^3) */
};

/* vf_dpk_dlna_star (yes/no, default no): with a vector field and output mPk. */
int epoch_derivative_read(struct epoch_derivative *ed, struct ini *ini, const struct background *ba,
                          const struct perturbations *pt, vf_err *err);
/* pt_template: the perturbation input as the main run's init got it; pt: that run. */
int epoch_derivative_init(struct epoch_derivative *ed, const struct perturbations *pt_template,
                          const struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                          const struct primordial *pm, vf_err *err);
int epoch_derivative_write(const struct epoch_derivative *ed, const char *root, int headers, vf_err *err);
void epoch_derivative_free(struct epoch_derivative *ed);

#endif
