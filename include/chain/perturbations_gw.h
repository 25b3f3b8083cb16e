/* The gravitational waves a scalar mode sources (output = gw; doc/vfdm-gravitational-waves.md), as an
 * integration of their own after the mode's: while the scalar mode is integrated its source S(tau) is
 * recorded at the solver's accepted steps (species_pt.gw_source); then
 *   H'' + 2 conf_H H' + k^2 H = S + the free-streaming species' tensor stress,   H = H' = 0 at the mode's start,
 * is integrated with the explicit Dormand-Prince stepper (the wave equation is not stiff) in units of
 * the wave's own size, up to the hand-over time, after which the free wave's adiabatic invariant is
 * carried to today. The scalar mode is not touched: its integration does not see the record. */
#ifndef VF_PERTURBATIONS_GW_H
#define VF_PERTURBATIONS_GW_H

#include "perturbations_mode.h"
#include "perturbations_types.h"

/* One thread's record of a mode's source and its wave integrator: the wave (u, u') and the free-streaming
 * species' tensor hierarchies (species_pt.tensor_*) from offset[s] (-1: none), n_y in all. */
struct pt_gw_record {
  int n, cap;
  double *x;   /* tau (Mpc), increasing */
  double *y;   /* per row: S, conf_H, ln a */
  double *d2y; /* their spline */
  int n_y, offset[BG_MAX_SPECIES];
  double *y_ini; /* the integration's state */
  struct ode_driver *drv;
  int splined;    /* pt_gw_solve splined the record (0: nothing was sourced) */
  double H_size;  /* the driven wave's size, max |S| min(tau^2, 1/k^2) */
};

int pt_gw_record_alloc(struct pt_gw_record *r, const struct perturbations *pt, const struct background *ba,
                       vf_err *err);
void pt_gw_record_free(struct pt_gw_record *r);
/* A new mode: the record is emptied. */
void pt_gw_record_reset(struct pt_gw_record *r);
/* The source S at tau, in any order (sorted, and repeated times dropped, by pt_gw_solve). */
int pt_gw_record_add(struct pt_gw_record *r, double tau, double S, double conf_H, double a, vf_err *err);

/* The hand-over time of mode k: k tau = gw_wkb_k_tau, and not before the sources are smooth (tau_smooth). */
double pt_gw_tau_wkb(const struct perturbations *pt, double k, double tau_smooth);

/* Integrates the wave of mode (ia, ik) from the record, fills pt->gw_energy and pt->gw_tau_wkb there and,
 * with hist, its last two columns (H and H' at every row; after the hand-over the WKB wave plus the
 * driven part S/k^2). tau_smooth: as pt_gw_tau_wkb. */
int pt_gw_solve(struct perturbations *pt, const struct background *ba, struct pt_gw_record *r, int ia, int ik,
                double tau_smooth, struct pt_history *hist, vf_err *err);

/* gw_cl, after pt_gw_solve: the wave of mode (ia, ik) driven by the record with the photons' (and the other
 * species') tensor hierarchies, on the tensor instance pt->gw_cl_tensors (perturbations_tensor.c), into
 * pt->gw_cl_sources: T and P_s per unit curvature R (zero when nothing was sourced). */
int pt_gw_cl_solve(struct perturbations *pt, const struct background *ba, const struct thermodynamics *th,
                   const struct pt_gw_record *r, struct pt_tensor_workspace *w, int ia, int ik, vf_err *err);

/* After pt_gw_solve: the recorded source at tau (0 before the record, its last value after it; 0 when
 * nothing was sourced). */
int pt_gw_record_source(const struct pt_gw_record *r, double tau, double *S, int *hint, vf_err *err);

#endif
