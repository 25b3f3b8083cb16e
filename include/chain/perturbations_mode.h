/* One perturbation mode's integration (source/chain/perturbations_mode.c), called by the stage
 * (perturbations.c) once per (angle, mode) in its parallel loop. Reads the stage's data, never its
 * functions. */
#ifndef VF_PERTURBATIONS_MODE_H
#define VF_PERTURBATIONS_MODE_H

#include "perturbations_types.h"

/* One thread's workspace for integrating modes (perturbations_mode.c). */
struct pt_mode_workspace;
int pt_workspace_alloc(const struct perturbations *pt, const struct background *ba, struct pt_mode_workspace **w,
                       vf_err *err);
void pt_workspace_free(struct pt_mode_workspace *w);
/* Integrates mode (angle ia, k index ik), filling its sampled rows and, if hist is not NULL,
 * its history. */
int pt_mode_solve(struct perturbations *pt, const struct background *ba,
                  const struct thermodynamics *th, struct pt_mode_workspace *w, int ia, int ik,
                  struct pt_history *hist, vf_err *err);
/* The same for a tensor mode (perturbations_tensor.c: one angle), with its layout. */
struct pt_tensor_workspace;
int pt_tensor_layout(struct perturbations *pt, const struct background *ba, vf_err *err);
int pt_tensor_workspace_alloc(const struct perturbations *pt, struct pt_tensor_workspace **w, vf_err *err);
void pt_tensor_workspace_free(struct pt_tensor_workspace *w);
int pt_tensor_mode_solve(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                         struct pt_tensor_workspace *w, int ik, vf_err *err);
/* A driven tensor mode (output = gw with gw_cl): h'' + 2 conf_H h' + k^2 h = stress + S(tau), everything zero
 * at tau_start (or at the tensor modes' own start, if later); size: the wave's expected size (its absolute
 * tolerance). */
struct pt_tensor_drive {
  int (*source)(void *ctx, double tau, double *S, vf_err *err);
  void *ctx;
  double tau_start, size;
};
/* Mode k of the tensor instance pt's layout and source times, driven: T and P_s at source time it into
 * out[2 it], out[2 it + 1]. */
int pt_tensor_sourced_solve(const struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                            struct pt_tensor_workspace *w, double k, const struct pt_tensor_drive *drive, double *out,
                            vf_err *err);

#endif
