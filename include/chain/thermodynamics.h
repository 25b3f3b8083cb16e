/* Thermodynamics stage: the ionisation history (hydrogen and helium rate equations of RECFAST 1.5
 * or of HyRec-2, integrated with the stiff solver after a Saha era), the matter temperature, CAMB-like tanh
 * reionisation of hydrogen and of the second helium electron, and what follows from them: the
 * Thomson rate kappa' and its derivatives, optical depth, visibility, baryon sound speed, the
 * recombination and drag epochs. Equivalent to CLASS v3 with `recombination = RECFAST` or `HyRec`.
 *
 * Reads only the background. Results are tabulated in ln(1+z) from today to the start of the
 * background and splined; thermodynamics_at_z* interpolate (thread-safe: no state is written). */
#ifndef VF_THERMODYNAMICS_H
#define VF_THERMODYNAMICS_H

#include "background.h"
#include "error.h"
#include "parser.h"
#include "hyrec.h"
#include "recfast.h"

enum thermo_recombination {
  REC_RECFAST, /* RECFAST 1.5 (recfast.h) */
  REC_HYREC,   /* HyRec-2's effective multi-level atom with the SWIFT correction (hyrec.h) */
};

enum thermo_reio {
  REIO_NONE, /* no reionisation */
  REIO_CAMB, /* tanh in (1+z)^exponent for H + He I, tanh in z for He II (Lewis 2008) */
};

/* Precision settings (defaults in thermodynamics_defaults; CLASS key names where CLASS has one). */
struct thermo_precision {
  double z_fully_ionized; /* above: x_e = 1 + 2 fHe, Tm = Tr (CLASS thermo_z_initial, 5e6) */
  double T_ode_start;     /* K: radiation temperature where the rate equations take over from Saha */
  double z_low;           /* nodes uniform in z below (the reionisation era; CLASS's
                             reionization_z_start_max, 50): reionisation must start below it */
  double dz_low;          /* node spacing below z_low */
  double z_mid;           /* nodes uniform in ln(1+z) with spacing dlnz_mid up to z_mid */
  double dlnz_mid;
  double dlnz_high;       /* spacing above z_mid */
  double rtol;            /* of the stiff integration (tol_thermo_integration) */
  double newton_tol;   /* tol_thermo_newton: the stiff stepper's Newton iteration to this fraction of the
                          error test (ode_options.newton_tol) */
  double reio_start_factor; /* reionisation starts at z_reio + factor * width (8) */
  double tau_reio_tol;    /* relative tolerance on tau_reio when it is the input
                             (reionization_optical_depth_tol) */
  struct recfast_fudges fudges; /* recfast_fudge_H, recfast_delta_fudge_H, recfast_AGauss1, ... */
};

struct thermodynamics {
  /* inputs */
  double YHe;              /* helium mass fraction (default 0.245) */
  int YHe_from_bbn;        /* YHe = BBN: from omega_b and N_eff at init (thermodynamics_YHe_bbn) */
  enum thermo_recombination recombination; /* recombination = RECFAST or HyRec */
  enum thermo_reio reio;   /* reio_parametrization */
  int reio_from_tau;       /* 1: tau_reio given, z_reio found by root finding */
  double z_reio;           /* input, or result when reio_from_tau */
  double tau_reio;         /* input when reio_from_tau, else result */
  double reio_exponent, reio_width;    /* reionization_exponent, reionization_width */
  double He_reio_z, He_reio_width;     /* helium_fullreio_redshift, helium_fullreio_width */
  int verbose;             /* thermodynamics_verbose */
  int hyrec_verbose;       /* hyrec_verbose */
  struct thermo_precision pr;

  /* results */
  struct recfast rf;       /* cosmology-dependent RECFAST constants (fHe, n_H today, Saha, Compton) */
  struct hyrec hr;         /* the same for HyRec's rates (when recombination = HyRec) */
  double fHe;              /* n_He / n_H */
  int n;                   /* table rows, z increasing from 0 */
  double *lnz;             /* n values of ln(1+z) */
  int n_col;               /* columns of the table, see thermodynamics.c */
  double *col, *d2col;     /* n * n_col values and their splines in ln(1+z) */
  double z_max;            /* top of the table */
  double z_reio_start;     /* reionisation starts here (0 without reionisation) */
  double z_star, tau_star, rs_star; /* maximum of the visibility function (CLASS's z_rec) */
  double z_drag, tau_drag, rs_drag; /* baryon drag optical depth = 1 */
  double ra_star;          /* comoving angular distance sinn(chi) to z_star: theta_s = rs_star / ra_star */
};

/* Everything known at one time. Primes are conformal-time derivatives (1/Mpc). */
struct thermo_point {
  double z, tau;
  double x_e;           /* free electrons per hydrogen nucleus */
  double dkappa;        /* kappa' = a n_e sigma_T */
  double ddkappa, dddkappa;
  double exp_m_kappa;   /* e^-kappa, kappa the optical depth from today */
  double g, dg, ddg;    /* visibility kappa' e^-kappa and its derivatives */
  double Tb;            /* baryon (matter) temperature, K */
  double dTb_dz;        /* dTb/dz, K */
  double w_b;           /* baryon equation of state k_B Tb / (mu m_H c^2) */
  double cb2;           /* baryon sound speed squared (c = 1) */
  double dcb2;          /* (cb2)' */
  double tau_d;         /* baryon drag optical depth from today */
  double rate;          /* variation rate of the thermodynamics, 1/Mpc (time-step hint) */
};

/* The defaults: every input and precision setting, set here and nowhere else. */
void thermodynamics_defaults(struct thermodynamics *th);
/* CLASS's YHe = BBN: the helium mass fraction of standard BBN (PArthENoPE 3.0, CLASS 3.3.4's default
 * table) from omega_b and Delta N = N_eff - 3.046, by a fit to that table (|error| < 7e-5, < 3.4e-5 for
 * 0.018 < omega_b < 0.028 and |Delta N| <= 1) on omega_b in [0.0100, 0.0329], Delta N in [-2, 2];
 * outside, an error. */
int thermodynamics_YHe_bbn(double omega_b, double delta_N, double *YHe, vf_err *err);
/* Defaults, then the keys of the ini (errors name file:line:key). */
int thermodynamics_read(struct thermodynamics *th, struct ini *ini, vf_err *err);
int thermodynamics_init(const struct background *ba, struct thermodynamics *th, vf_err *err);
void thermodynamics_free(struct thermodynamics *th);

/* Interpolates at 0 <= z <= th->z_max. */
int thermodynamics_at_z(const struct thermodynamics *th, double z, struct thermo_point *out,
                        vf_err *err);
/* Same, with a caller-owned hint (start it at 0): calls in time order then cost O(1). Give each
 * thread its own hint. */
int thermodynamics_at_z_hint(const struct thermodynamics *th, double z, int *hint,
                             struct thermo_point *out, vf_err *err);

/* Writes `path` (CLASS's <root>thermodynamics.dat layout and column names), today first. */
int thermodynamics_write(const struct thermodynamics *th, const struct background *ba,
                         const char *path, int headers, vf_err *err);

#endif
