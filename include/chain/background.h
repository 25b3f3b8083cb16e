/* Background stage: the homogeneous expansion, integrated in N = ln a from a_ini to today.
 * Reads only the input. Tables are splined in N; background_at_* interpolate at any time. */
#ifndef VF_BACKGROUND_H
#define VF_BACKGROUND_H

#include "error.h"
#include "parser.h"
#include "species.h"

#define BG_MAX_SPECIES 16
#define BG_MAX_VARS 16

/* Everything known at one time. Densities in (8 pi G/3) rho units, Mpc^-2. */
struct bg_point {
  double loga, a, z;
  double tau;          /* conformal time, Mpc */
  double t;            /* proper time, Mpc */
  double H;            /* Hubble rate H = da/dt / a, 1/Mpc */
  double conf_H;       /* conformal Hubble rate aH, 1/Mpc */
  double conf_H_prime; /* d(aH)/dtau, 1/Mpc^2 */
  double H_prime;      /* dH/dtau */
  double rho_tot, p_tot, p_tot_prime; /* all species, shear excluded; p' = dp/dtau */
  double rho_shear, p_shear;          /* metric shear term of the Friedmann equation */
  double rho_g, rho_b, rho_cdm, rho_ur, rho_lambda; /* 0 when absent */
  double rs;           /* comoving sound horizon of the photon-baryon fluid, Mpc */
  double D, f;         /* growth factor (D = 1 today) and f = dlnD/dlna */
  double Omega_r, Omega_m;
  double rho[BG_MAX_SPECIES], p[BG_MAX_SPECIES]; /* per active species, in ba->type order */
  double var[BG_MAX_VARS]; /* integrated species variables, at ba->var_offset[i] */
};

struct background {
  /* inputs (defaults in input.c) */
  double h, H0;   /* H0 in 1/Mpc */
  double T_cmb;   /* K */
  /* spatial curvature: K = -Omega0_k H0^2 (Mpc^-2, a_0 = 1), sgnK its sign (+1 closed, -1 open) */
  double Omega0_k, K;
  int sgnK;
  int verbose;
  /* precision (defaults in input.c) */
  double a_ini;         /* start of the integration */
  double rtol;          /* relative tolerance of the integrator */
  int n_table;          /* points of the N table */

  /* species of this run */
  int n_species;
  const struct species_type *type[BG_MAX_SPECIES];
  void *data[BG_MAX_SPECIES];
  double Omega0[BG_MAX_SPECIES];
  int var_offset[BG_MAX_SPECIES]; /* offset of the species' variables in bg_point.var */
  int n_vars;
  int index_g, index_b, index_cdm, index_ur, index_lambda; /* -1 when absent */

  /* results */
  int n;              /* table size */
  double *loga;       /* n */
  double *col;        /* n * n_col, see background.c */
  double *d2col;      /* spline second derivatives */
  int n_col;
  double age_Gyr, conformal_age, Omega0_m, Omega0_r;
  double loga_min, loga_max;
};

/* input stage helpers: register the species read from the ini (called by input_read). */
int background_read_species(struct background *ba, struct ini *ini, vf_err *err);
/* 1 when species s closes the budget of this run (species_type.fills_budget). */
int background_fills_budget(const struct background *ba, int s);
int background_init(struct background *ba, vf_err *err);
void background_free(struct background *ba);
/* The mode directions gamma_k some species asks for (species_type.mode_angles; the vector field's):
 * n = 0 and NULL when none does. */
const double *background_mode_angles(const struct background *ba, int *n);

int background_at_loga(const struct background *ba, double loga, struct bg_point *out, vf_err *err);
int background_at_z(const struct background *ba, double z, struct bg_point *out, vf_err *err);
int background_at_tau(const struct background *ba, double tau, struct bg_point *out, vf_err *err);
/* The background metric shear sigma_A (1/Mpc, conformal time; sigma^i_j = (3/2) sigma_A (A^i A_j - delta^i_j/3)) at
 * bg: the sum of the species' metric_shear, 0 when no species makes one (FRW). */
double background_metric_shear(const struct background *ba, const struct bg_point *bg);
/* sinn(chi): the comoving radius of a conformal distance chi, sin(sqrt(K) chi)/sqrt(K) for K > 0,
 * sinh for K < 0, chi when flat (angular-diameter distance = a sinn(chi), luminosity = sinn(chi)/a). */
double background_sinn(const struct background *ba, double chi);
/* Writes <root>background.dat with CLASS's column names. */
int background_write(const struct background *ba, const char *path, int headers, vf_err *err);

#endif
