/* The perturbation stage's data (include/chain/perturbations.h has its functions): precision,
 * outputs, the state-vector and sample layouts, the results and their accessors. Apart from the
 * functions so that the mode solver (perturbations_mode.h), which the stage calls, reads the
 * struct without depending on the stage above it. */
#ifndef VF_PERTURBATIONS_TYPES_H
#define VF_PERTURBATIONS_TYPES_H

#include "background.h"
#include "error.h"
#include "parser.h"
#include "perturbations_table.h"
#include "species_pt.h"
#include "thermodynamics.h"

#define PT_MAX_Z 100          /* entries of the z_pk list: PT_MAX_Z / 2 */
#define PT_MAX_Z_SAMPLES 512  /* sample redshifts (z_pk and the grid up to z_max_pk) */
#define PT_MAX_ANGLES 64
#define PT_MAX_K_OUTPUT 30
#define PT_MAX_IC 4            /* isocurvature modes in the ic list */

/* Precision: CLASS's key names, so that a .pre file written for CLASS tightens them. */
#define PT_K_MAX_PK 100. /* 1/Mpc: the largest P_k_max (either key) */

struct pt_precision {
  double tol;                                /* tol_perturbations_integration: relative tolerance */
  double tol_perturbations_abs_over_rel;     /* absolute tolerance / (tol |delta_cdm|) */
  double tol_newton;                         /* tol_perturbations_newton: the stiff stepper's Newton iteration
                                                to this fraction of the error test (ode_options.newton_tol) */
  double start_small_k_at_tau_c_over_tau_h;  /* start when tau_c conf_H is below this ... */
  double start_large_k_at_tau_h_over_tau_k;  /* ... or k / conf_H is below this, whichever first */
  double tight_coupling_trigger_tau_c_over_tau_h; /* tca ends when tau_c conf_H exceeds this */
  double tight_coupling_trigger_tau_c_over_tau_k; /* ... or tau_c k exceeds this */
  double radiation_streaming_trigger_tau_over_tau_k; /* rsa when k tau exceeds this ... */
  double radiation_streaming_trigger_tau_c_over_tau; /* ... and tau_c / tau exceeds this */
  double ur_fluid_trigger_tau_over_tau_k;   /* ufa for massless neutrinos when k tau exceeds this */
  int l_max_g, l_max_pol_g, l_max_ur;       /* truncation of the hierarchies (MB95 eq. 51) */
  int l_max_g_given, l_max_pol_g_given;     /* 1: in the input (else C_l beyond l = 3500 raise them) */
  /* mode sampling: logarithmic, k_per_decade_for_pk, denser by up to k_per_decade_for_bao around
   * k_bao_center * 2 pi / r_s(z_drag), over a width factor k_bao_width */
  double k_min_tau0;                        /* k_min = k_min_tau0 / tau_0 */
  double k_per_decade_for_pk, k_per_decade_for_bao, k_bao_center, k_bao_width;
  double k_max_over_k_pk_max;               /* last mode beyond the largest k asked for */
  int time_table_size;                      /* points of the background+thermodynamics table */
  double a_min_table;                       /* earliest time of that table: by default 1e-10, earlier
                                               for fields that oscillate early (perturbations.c) */
  int a_min_table_given;                    /* 1: perturbations_a_min_table was in the input */
  double z_pk_grid_step;                    /* largest ln(1+z) spacing of the samples up to z_max_pk */
  /* line-of-sight sources (output tCl, pCl, lCl): the modes and times they are sampled at */
  double cmb_k_per_decade;                  /* modes per decade at small k ... */
  double cmb_k_step_rs;                     /* ... until the linear step dk = this 2 pi / r_s(z_star) */
  double cmb_k_max_tau0_over_l_max;         /* temperature and polarisation: k up to this l / tau_0, */
  double cmb_k_l_margin;                    /* l the sources' l_max, at least l_max_scalars + this and */
  double cmb_k_l_floor;                     /* this: C_l at l takes q well beyond l / tau_0, into the
                                               damping tail (explanatory.ini: what they leave) */
  double cmb_k_max_lensing_over_l_max;      /* lensing potential: k (1/Mpc) up to this l_max / 1000 Mpc */
  double cmb_k_per_decade_lensing;          /* log step between the two maxima */
  double cmb_kappa_start;                   /* sources from where the optical depth is this */
  double cmb_tau_step_rec;                  /* Mpc, step through recombination ... */
  double cmb_tau_step_late;                 /* ... growing to this fraction of tau afterwards, */
  double cmb_tau_step_visibility;           /* and below this |g/g'| (the edge of reionisation) */
  /* tensor modes (perturbations_tensor.c) */
  int l_max_g_ten, l_max_pol_g_ten, l_max_ur_ten; /* truncation of their hierarchies (CLASS's keys) */
  int tensor_method;                        /* PT_TENSOR_*: CLASS's `tensor method` */
  double tensor_k_max_tau0_over_l_max;      /* tensor modes up to k = this l_max_tensors / tau_0 */
  double tensor_tau_points_per_period;      /* after recombination, their source times resolve
                                               2 pi / k_max by this many points (h' oscillates as j_l) */
  double tensor_k_step_rs;                  /* their linear k step, in units of 2 pi / r_s(z_*) */
  /* the waves the scalar modes source (output = gw, perturbations_gw.c) */
  double gw_wkb_k_tau;                      /* carried to today by their adiabatic invariant from
                                               this k tau (and once the sources are smooth) */
  double gw_points_per_period;              /* their source read this often in its own oscillation
                                               (species_pt.gw_source_frequency) */
};

/* `tensor method`: the photons alone (no neutrino stress: a test of its damping), or every species
 * with a tensor perturbation, massive neutrinos exactly (CLASS's photons, exact). */
enum { PT_TENSOR_PHOTONS, PT_TENSOR_EXACT };

/* Requested outputs (the `output` key). */
enum { PT_OUT_MPK = 1, PT_OUT_MTK = 2, PT_OUT_VTK = 4, PT_OUT_TCL = 8, PT_OUT_PCL = 16, PT_OUT_LCL = 32, PT_OUT_GW = 64 };
#define PT_OUT_CL (PT_OUT_TCL | PT_OUT_PCL | PT_OUT_LCL)
#define PT_L_MAX_CL 5000

/* Line-of-sight sources per (angle, mode, source time), in the conformal Newtonian gauge built
 * from the synchronous one (alpha = (h' + 6 eta')/2k^2, psi = alpha' + conf_H alpha,
 * phi = eta - conf_H alpha, delta_g^N = delta_g + 4 conf_H alpha, theta_b^N = theta_b + k^2 alpha),
 * g the visibility function and Pi = F_2 + G_0 + G_2 the photon polarisation source (MB95 eq. 63):
 *   T0: g (delta_g^N/4 + psi)           (Sachs-Wolfe; the ISW term e^-kappa (phi+psi)' is added
 *                                        by the transfer stage from PHI_PLUS_PSI)
 *   PHI_PLUS_PSI: phi + psi             (ISW and the lensing potential)
 *   T1: g theta_b^N / k                 (Doppler, the coefficient of j_l')
 *   PI: g Pi                            (polarisation, and the temperature quadrupole term) */
enum { PT_SRC_T0, PT_SRC_PHI_PLUS_PSI, PT_SRC_T1, PT_SRC_PI, PT_N_SRC };

/* The history of one mode for the perturbation file: rows of n_col values. */
struct pt_history {
  double k;
  int index_angle;
  int n_col, n_rows, cap_rows;
  double *row;             /* n_rows * n_col */
  char (*col_name)[32];    /* n_col column names */
};

/* Quantities stored per (angle, mode, sample z), at sl.* (-1 when absent). */
struct pt_sample_layout {
  int n;
  int delta[BG_MAX_SPECIES], theta[BG_MAX_SPECIES];
  int delta_m, theta_m, delta_tot, theta_tot, phi, psi;
  int alpha; /* (h' + 6 eta') / (2 k^2): the synchronous-to-Newtonian shift, for CAMB's Newtonian velocities */
  int delta_cb; /* delta_m of the cold species (kind SPECIES_MATTER): CLASS's "cb" */
};

struct perturbations {
  /* inputs (perturbations_read) */
  int output;                       /* PT_OUT_* bits */
  int n_z_pk;
  double z_pk[PT_MAX_Z];            /* as given */
  double z_max_pk;
  double k_max_pk;                  /* 1/Mpc: from P_k_max_h/Mpc or P_k_max_1/Mpc */
  int n_k_output;
  double k_output[PT_MAX_K_OUTPUT]; /* 1/Mpc */
  int n_angles;
  double gamma_k[PT_MAX_ANGLES];    /* radians */
  int ic_ad;                        /* `ic`: 1 with the adiabatic mode (ad, the default) ... */
  int n_ic_iso;                     /* ... and these species' isocurvature modes (species_pt.iso_name) */
  char ic_iso[PT_MAX_IC][16];
  int ic_epoch_derivative;          /* 1: the initial state is d/d ln a_* of the adiabatic one (epoch_derivative.h) */
  int angles_set_by_caller;         /* 1: a later stage chose gamma_k for a run of its own (angle_modes.h):
                                       the vector field's list does not replace it */
  double k_max_nonlinear;           /* 1/Mpc, set by the non-linear stage's reader (0: none): the P(k) modes
                                       reach at least this, as CLASS's nonlinear_min_k_max */
  double z_max_nonlinear;           /* the same: sample redshifts up to here too (the lensing correction) */
  double k_max_lensing_nonlinear;   /* h/Mpc, the same: the lensing potential's modes reach this (0: none) */
  double k_max_file;                /* 1/Mpc, set by init: the pk and tk files stop at this mode (the modes
                                       a run without k_max_nonlinear has) */
  int l_max_cl;                     /* l_max_scalars */
  int has_scalars, has_tensors;     /* the `modes` list: s, t */
  int l_max_tensors;                /* tensor C_l up to this l */
  int tensor;                       /* 1: this instance integrates the tensor modes (a copy of the scalar
                                       one's input with tensor = 1 before init: perturbations_tensor.c);
                                       its sources are PT_SRC_T0 = the temperature, PT_SRC_PI = the
                                       polarisation source (perturbations_tensor.c) */
  int l_max_sources;                /* the largest l of the temperature and polarisation sources
                                       (l_max_cl, more for lensing), and of the lensing potential:
                                       set by the caller between read and init, 0: l_max_cl */
  int l_max_sources_phi;
  int verbose;
  int progress;                     /* 1: show the progress of the modes on stderr whatever the verbosity
                                       (Python's compute(progress=True)); see perturbations.c */
  struct pt_precision pr;

  /* layout of the state vector, built once from the species table */
  int n_y;
  int index_eta;
  int offset[BG_MAX_SPECIES];       /* -1: species without perturbations */
  struct pt_sample_layout sl;

  struct pt_time_table table;       /* background and thermodynamics against ln tau for the modes */

  /* results */
  int has_modes;
  int n_k;
  double *k;                        /* 1/Mpc, increasing */
  int n_z;
  double *z, *tau_z;                /* sample times, z decreasing (tau increasing) */
  int n_comp;                       /* uncorrelated components of the initial state: 1, or 2 with an isocurvature
                                       mode partly correlated with the adiabatic one (species_pt.iso_weights):
                                       every spectrum is the sum of theirs (perturbations_component) */
  double *samples;                  /* [(((comp * n_angles + angle) * n_k + k) * n_z + z) * sl.n + j] */
  int n_history;
  struct pt_history *history;       /* n_k_output * n_angles */
  int n_tau_src;                    /* source times (0 without C_l outputs), tau increasing */
  double *tau_src;
  double *tau_src_h_free;           /* Mpc, the step each source time allows without the tensor modes'
                                       cap (tensor_tau_points_per_period): tensor_cl.c thins the late
                                       times to a q's own period */
  double tau_rec_end;               /* where the visibility has fallen to 1e-3 of its maximum */
  double *src_g;                    /* visibility function at tau_src */
  double *src_exp_m_kappa;          /* e^-kappa at tau_src */
  double *sources;                  /* [(((comp * n_angles + angle) * n_k + k) * n_tau_src + it) * PT_N_SRC + j] */
  int n_out;                        /* every time a mode reports at: tau_z and tau_src merged */
  double *tau_out;
  int *out_index;                   /* >= 0: sample z index; < 0: source time -1 - index */
  int history_constraints;          /* 1: the histories get the residuals of the two Einstein equations the modes
                                       do not impose and the residuals their system predicts (perturbations_mode.c,
                                       einstein_residuals); no input key: set between
                                       cosmology_read and cosmology_compute by test/test_vfdm_gw_bianchi.c */
  int gw;                           /* 1: this instance computes the sourced waves (output = gw): set by the
                                       driver for the main run only, not for the private runs copied from
                                       the input (angle_modes, cl_angles, epoch_derivative, the LCDM twin) */
  /* output = gw: per (angle, mode) [ia * n_k + ik], per unit primordial curvature R, the free wave's
   * (H'^2 + k^2 H^2) today (1/Mpc^2, a_0 = 1) and the time it was handed to the invariant (Mpc) */
  double *gw_energy, *gw_tau_wkb;
  /* gw_cl = yes (with output gw and tCl or pCl): the sourced waves' C_l (cmb/gw_cl.h). Each mode k <= the
   * tensor C_l's k_max (the first gw_cl_n_k modes) also integrates its wave with the photons' tensor
   * hierarchy (perturbations_tensor.c, driven), on the layout and source times of the tensor instance
   * gw_cl_tensors (set by the driver, initialised first): T and P_s per unit curvature R at
   * gw_cl_sources[((ia * gw_cl_n_k + ik) * gw_cl_tensors->n_tau_src + it) * 2 + (0 | 1)]. */
  int gw_cl;
  const struct perturbations *gw_cl_tensors;
  int gw_cl_n_k;
  double *gw_cl_sources;
  int gw_cl_test_source;            /* 1: the drive is S = -k^2 / sqrt2 instead of the waves' source (its wave is
                                       sqrt3 (h - h(0)) of the primordial one: test/test_vfdm_gw_cl.c); no input key */
  int tensor_layout_only;           /* a tensor instance that only lends its layout and times (gw_cl without t
                                       in modes): no modes integrated */
  double tau_0;
  double angular_rescaling;         /* ra_star / (tau_0 - tau_star), CLASS's: 1 flat; with curvature the last
                                       scattering's angular distance over its conformal one (< 1 closed, > 1
                                       open), which sets the k that reaches a given l */
  double tau_switch_hi;             /* tau at z = 100: upper bracket of the approximation switches */
};

/* Sampled quantity j (pt->sl) of (angle ia, mode ik) at sample iz. */
static inline double perturbations_sample(const struct perturbations *pt, int ia, int ik, int iz, int j) {
  return pt->samples[(((size_t)ia * pt->n_k + ik) * pt->n_z + iz) * pt->sl.n + j];
}

/* The same, of component ic (0 ... n_comp - 1). */
static inline double perturbations_sample_comp(const struct perturbations *pt, int ic, int ia, int ik, int iz, int j) {
  return pt->samples[((((size_t)ic * pt->n_angles + ia) * pt->n_k + ik) * pt->n_z + iz) * pt->sl.n + j];
}

/* Component ic of pt as a perturbation stage of its own (n_comp = 1; it owns nothing: never free it), for the stages
 * that are quadratic in the transfers to run once per component and add. */
static inline struct perturbations perturbations_component(const struct perturbations *pt, int ic) {
  struct perturbations v = *pt;
  if (pt->samples != NULL) v.samples = pt->samples + (size_t)ic * pt->n_angles * pt->n_k * pt->n_z * pt->sl.n;
  if (pt->sources != NULL) v.sources = pt->sources + (size_t)ic * pt->n_angles * pt->n_k * pt->n_tau_src * PT_N_SRC;
  v.n_comp = 1;
  return v;
}

/* Source j of (angle ia, mode ik) at source time it. */
static inline double perturbations_source(const struct perturbations *pt, int ia, int ik, int it, int j) {
  return pt->sources[(((size_t)ia * pt->n_k + ik) * pt->n_tau_src + it) * PT_N_SRC + j];
}

#endif
