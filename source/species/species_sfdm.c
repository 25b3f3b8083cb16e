/* Ultralight scalar field dark matter (SFDM) with the quadratic potential V = m^2 phi^2 / 2, in the
 * polar variables of Ureña-López & Gonzalez-Morales 2016 (the model class.SFDM implements):
 *   sqrt(Omega_phi) sin(theta/2) = kappa dphi/dt / (sqrt(6) H),
 *   sqrt(Omega_phi) cos(theta/2) = kappa m phi / (sqrt(6) H),   y = 2m/H,
 * which give w_phi = -cos(theta) and, in N = ln a,
 *   theta'     = -3 sin(theta) + y
 *   Omega_phi' = 3 (w_T + cos(theta)) Omega_phi
 *   y'         = (3/2) (1 + w_T) y.
 * As for the vector field (see species_vfdm.c), we integrate theta and ln rho_phi: the second line
 * is the continuity equation (ln rho_phi)' = -3 (1 + w_phi) = -3 (1 - cos(theta)) divided by that
 * of the total density, and y = 2m/H is evaluated from the background's H. sin and cos pass through
 * the cut-off of eq. stiff_trig (theta_0 = FIELD_THETA_CUTOFF_DEFAULT).
 *
 * Initial conditions, radiation era: the attractor theta = y/5 (theta' = 2 theta = -3 theta + y for
 * y ∝ a^2), rho_phi constant (w_phi = -1), rho_phi,ini = e^p Omega_phi0 H0^2 / a_osc^3 (frozen until
 * a_osc, then diluted like matter), p tuned by the background's shooting.
 *
 * Perturbations: delta_0, delta_1 (see the section below), synchronous gauge, conformal time. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "background.h"
#include "constants.h"
#include "field_common.h"
#include "perturbations.h"

enum { SFDM_THETA, SFDM_LN_RHO, SFDM_N_VARS };

struct sfdm {
  /* input (defaults in sfdm_read) */
  double Omega0; /* Omega_phi today, the target of the shooting */
  double m_eV;   /* mass in eV */
  double m;      /* mass in 1/Mpc */
  double theta_cutoff;
  /* shooting: ln of the initial density over the sudden-transition estimate */
  double ln_rho_ini_factor;
  /* derived from the finished background (sfdm_summary) */
  double a_osc;   /* m a = H_conf */
  double k_J_osc; /* a_osc sqrt(m H_osc), 1/Mpc */
};

/* ---- input --------------------------------------------------------------------------------- */

static int sfdm_read(void *data, struct ini *ini, struct background *ba, int *active, double *Omega0,
                     vf_err *err) {
  struct sfdm *self = data;
  /* defaults, all in one place */
  memset(self, 0, sizeof *self);
  self->Omega0 = 0;
  self->theta_cutoff = FIELD_THETA_CUTOFF_DEFAULT;
  self->ln_rho_ini_factor = FIELD_SHOOT_GUESS;
  self->a_osc = self->k_J_osc = NAN;

  const char *abundance_keys[3] = {"Omega_sf", "omega_sf", "Omega_scf"};
  const int is_reduced[3] = {0, 1, 0};
  int have_Omega = 0, have_mass = 0, n_ignored = 0, which_Omega = -1;
  VF_TRY(err, field_read_abundance(ini, ba, abundance_keys, is_reduced, 3, &self->Omega0, &have_Omega,
                                   &which_Omega, err));
  VF_TRY(err, field_read_mass(ini, "m_sf", "scf_parameters", &self->m_eV, &have_mass, &n_ignored, err));
  VF_TRY(err, field_ignore_shooting_keys(ini, ba, "class.SFDM", "attractor_ic_scf", "scf_tuning_index",
                                         "scf_parameters", n_ignored, err));
  *active = field_is_active(ini, "scalar", "Omega_sf, omega_sf or Omega_scf", have_Omega ? abundance_keys[which_Omega] : NULL,
                            self->Omega0, have_mass, "m_sf", "scf_parameters");
  if (!*active) self->Omega0 = 0;
  self->m = self->m_eV * VF_EV_OVER_INV_MPC;
  *Omega0 = self->Omega0;
  return VF_OK;
}

/* ---- background ---------------------------------------------------------------------------- */

static int sfdm_n_bg_vars(const void *data) {
  (void)data;
  return SFDM_N_VARS;
}

static int sfdm_bg_init(void *data, const struct background *ba, double loga, double *y, vf_err *err) {
  const struct sfdm *self = data;
  double a = exp(loga);
  VF_CHECK(err, field_Omega_r0(ba) > 0, "the scalar field starts in the radiation era, but there is no radiation");
  double a_osc = field_a_osc_estimate(ba, self->m);
  /* frozen density until a_osc, then ∝ a^-3 down to Omega_phi0 H0^2 today; times the tuned factor */
  double rho_phi = exp(self->ln_rho_ini_factor) * self->Omega0 * ba->H0 * ba->H0 / pow(a_osc, 3);
  double H = sqrt(field_rho_analytic(ba, loga) + rho_phi);
  double theta = 0.2 * 2. * self->m / H; /* attractor theta = y/5, y = 2m/H */
  VF_CHECK(err, theta < FIELD_THETA_INI_MAX,
           "the scalar field of mass %g eV already oscillates at a_ini = %g (theta = %g): start earlier: set "
           "a_ini_over_a_today_default = %.0e", self->m_eV, a, theta, field_a_ini_needed(a, theta));
  y[SFDM_THETA] = theta;
  y[SFDM_LN_RHO] = log(rho_phi);
  return VF_OK;
}

static void sfdm_bg_rho_p(const void *data, const struct background *ba, double loga, const double *y,
                          double *rho, double *p, double *rho_shear, double *p_shear) {
  (void)ba;
  (void)loga;
  const struct sfdm *self = data;
  double s, c;
  field_trig_cut(y[SFDM_THETA], self->theta_cutoff, &s, &c); /* eq. stiff_trig */
  *rho = exp(y[SFDM_LN_RHO]);
  *p = -c * *rho; /* w_phi = -cos(theta) */
  *rho_shear = *p_shear = 0;
}

static int sfdm_bg_derivs(const void *data, const struct background *ba, double loga, const double *y,
                          double H, double w_tot, double *dydN, vf_err *err) {
  (void)ba;
  (void)w_tot;
  const struct sfdm *self = data;
  double s, c;
  field_trig_cut(y[SFDM_THETA], self->theta_cutoff, &s, &c); /* eq. stiff_trig */
  double y_m = 2. * self->m / H;                             /* y = 2m/H */
  dydN[SFDM_THETA] = -3. * s + y_m;                          /* theta' = -3 sin(theta) + y */
  dydN[SFDM_LN_RHO] = -3. * (1. - c);                        /* (ln rho)' = -3 (1 + w_phi) */
  VF_CHECK(err, isfinite(dydN[SFDM_THETA]) && isfinite(dydN[SFDM_LN_RHO]),
           "scalar field: non-finite derivative at a = %g (theta = %g, ln rho = %g, H = %g)", exp(loga),
           y[SFDM_THETA], y[SFDM_LN_RHO], H);
  return VF_OK;
}

/* ---- shooting ------------------------------------------------------------------------------ */

static int sfdm_shoot_get(const void *data, double *param) {
  *param = ((const struct sfdm *)data)->ln_rho_ini_factor;
  return VF_OK;
}

static int sfdm_shoot_set(void *data, double param) {
  ((struct sfdm *)data)->ln_rho_ini_factor = param;
  return VF_OK;
}

static double sfdm_shoot_residual(const void *data, const struct background *ba, double Omega_today) {
  (void)ba;
  return field_shoot_residual(((const struct sfdm *)data)->Omega0, Omega_today);
}

static int sfdm_shoot_bracket(const void *data, double *lo, double *hi) {
  (void)data;
  return field_shoot_bracket(FIELD_SHOOT_HALF_WIDTH_SFDM, lo, hi);
}

/* ---- output -------------------------------------------------------------------------------- */

enum { SC_P, SC_W, SC_OMEGA, SC_THETA, SC_Y, SC_N };
static const char *const sfdm_column_names[SC_N] = {"(.)p_sf", "w_sf", "Omega_sf", "theta_sf", "y_sf"};

static int sfdm_n_columns(const void *data) {
  (void)data;
  return SC_N;
}

static const char *sfdm_column_name(const void *data, int i) {
  (void)data;
  return i >= 0 && i < SC_N ? sfdm_column_names[i] : "";
}

static double sfdm_column_at(const void *data, const struct background *ba, const struct bg_point *pt,
                             const double *y, int i) {
  const struct sfdm *self = data;
  double rho, p, rho_shear, p_shear;
  sfdm_bg_rho_p(data, ba, pt->loga, y, &rho, &p, &rho_shear, &p_shear);
  switch (i) {
  case SC_P: return p;
  case SC_W: return p / rho;
  case SC_OMEGA: return rho / pt->rho_tot; /* Omega_phi = rho_phi / rho_T */
  case SC_THETA: return y[SFDM_THETA];
  case SC_Y: return 2. * self->m / pt->H;
  default: return NAN;
  }
}

static double sfdm_column(const void *data, const struct background *ba, double loga, const double *y,
                          int i) {
  vf_err err;
  struct bg_point pt;
  if (background_at_loga(ba, loga, &pt, &err) != VF_OK) return NAN;
  return sfdm_column_at(data, ba, &pt, y, i);
}

static int sfdm_summary(void *data, const struct background *ba, vf_err *err) {
  struct sfdm *self = data;
  VF_TRY(err, field_find_a_osc(ba, self->m, &self->a_osc, err));
  self->k_J_osc = self->a_osc * self->m; /* a_osc sqrt(m H_osc) with H_osc = m */
  if (ba->verbose >= 1) {
    printf(" -> scalar field: m = %g eV, Omega_sf = %.6g\n", self->m_eV, self->Omega0);
    printf("    H = m at a_osc = %.6e (z = %.6g), k_J,osc = a_osc sqrt(m H_osc) = %.6g 1/Mpc\n",
           self->a_osc, 1. / self->a_osc - 1., self->k_J_osc);
  }
  return VF_OK;
}

/* ---- perturbations ---------------------------------------------------------------------------- */

/* delta_0, delta_1 of the polar variables (class.SFDM's delta0_scf, delta1_scf), in N:
 *   delta_0' = -[3 sin(theta) + kappa (1 - cos(theta))] delta_1 + kappa sin(theta) delta_0 - (1 - cos(theta)) h'/2
 *   delta_1' = -[3 cos(theta) + kappa sin(theta)] delta_1 + kappa (1 + cos(theta)) delta_0 - sin(theta) h'/2
 * with kappa = k^2 / (2 m a H_conf) and the cut-off on sin and cos; the fluid is
 *   delta rho = rho delta_0,  delta p = rho (delta_1 sin(theta) - delta_0 cos(theta)),
 *   (rho + p) theta_phi = kappa H_conf rho [delta_1 (1 - cos(theta)) - delta_0 sin(theta)]. */
enum { SFDM_DELTA_0, SFDM_DELTA_1, SFDM_N_PT_VARS };
static const char *const sfdm_pt_var_names[SFDM_N_PT_VARS] = {"delta0_sf", "delta1_sf"};

struct sfdm_pt_background {
  double rho, sin_t, cos_t, one_m_cos, kappa;
};

/* species_pt.at_time: the above once per time of the mode */
static void sfdm_pt_at_time(const struct pt_mode *m, int is, double *bg) {
  const struct sfdm *self = m->ba->data[is];
  struct sfdm_pt_background b;
  b.rho = m->bg.rho[is];
  field_trig_cut_1mc(m->bg.var[m->ba->var_offset[is] + SFDM_THETA], self->theta_cutoff, &b.sin_t, &b.cos_t,
                     &b.one_m_cos); /* eq. stiff_trig */
  b.kappa = m->k2 / (2. * self->m * m->bg.a * m->bg.conf_H);
  memcpy(bg, &b, sizeof b);
}

_Static_assert(sizeof(struct sfdm_pt_background) <= PT_SPECIES_BG * sizeof(double), "PT_SPECIES_BG too small");

/* the field's background at the mode's time, as at_time left it */
static void sfdm_pt_background_at(const struct pt_mode *m, int is, struct sfdm_pt_background *b) {
  memcpy(b, m->species_bg[is], sizeof *b);
}

static int sfdm_pt_n_vars(const struct pt_precision *pr) {
  (void)pr;
  return SFDM_N_PT_VARS;
}

static void sfdm_pt_var_name(const struct pt_precision *pr, int i, char *buf, size_t size) {
  (void)pr;
  snprintf(buf, size, "%s", i >= 0 && i < SFDM_N_PT_VARS ? sfdm_pt_var_names[i] : "?");
}

static void sfdm_pt_active(const struct pt_mode *m, int *is_active) {
  (void)m;
  for (int i = 0; i < SFDM_N_PT_VARS; i++) is_active[i] = 1;
}

static int sfdm_pt_can_start(const struct pt_mode *m, int is) {
  const struct sfdm *self = m->ba->data[is];
  return 2. * self->m * m->bg.a / m->bg.conf_H <= FIELD_Y_START_MAX;
}

/* attractor start: delta_0 = (3/168) delta_gamma theta^2, delta_1 = (3/14) delta_gamma theta */
static int sfdm_pt_initial(const struct pt_mode *m, int is, const struct pt_adiabatic *ic, double *v,
                           vf_err *err) {
  (void)err;
  double theta = m->bg.var[m->ba->var_offset[is] + SFDM_THETA];
  v[SFDM_DELTA_0] = 3. / 168. * ic->delta_g * theta * theta;
  v[SFDM_DELTA_1] = 3. / 14. * ic->delta_g * theta;
  return VF_OK;
}

static void sfdm_pt_fluid(const struct pt_mode *m, int is, const double *v, struct pt_fluid *out) {
  struct sfdm_pt_background b;
  sfdm_pt_background_at(m, is, &b);
  const double d0 = v[SFDM_DELTA_0], d1 = v[SFDM_DELTA_1];
  out->delta_rho = b.rho * d0;
  out->delta_p = b.rho * (d1 * b.sin_t - d0 * b.cos_t);
  out->rho_plus_p_theta = b.kappa * m->bg.conf_H * b.rho * (d1 * b.one_m_cos - d0 * b.sin_t);
  out->rho_plus_p_shear = 0;
}

static int sfdm_pt_derivs(const struct pt_mode *m, int is, const double *v, double *dv, vf_err *err) {
  (void)err;
  struct sfdm_pt_background b;
  sfdm_pt_background_at(m, is, &b);
  const double d0 = v[SFDM_DELTA_0], d1 = v[SFDM_DELTA_1], k = b.kappa, S = b.sin_t, C = b.cos_t;
  const double H = m->bg.conf_H, h_prime = m->mt.h_prime; /* d/dtau = H_conf d/dN; h' is d/dtau */
  dv[SFDM_DELTA_0] = H * (-(3. * S + k * b.one_m_cos) * d1 + k * S * d0) - 0.5 * b.one_m_cos * h_prime;
  dv[SFDM_DELTA_1] = H * (-(3. * C + k * S) * d1 + k * (1. + C) * d0) - 0.5 * S * h_prime;
  return VF_OK;
}

/* delta, theta (synchronous gauge) and delta p / rho */
static void sfdm_pt_contrasts(const struct pt_mode *m, int is, const double *v, double *delta, double *theta,
                              double *delta_p_over_rho) {
  struct sfdm_pt_background b;
  sfdm_pt_background_at(m, is, &b);
  struct pt_fluid f;
  sfdm_pt_fluid(m, is, v, &f);
  *delta = v[SFDM_DELTA_0];
  /* rho + p = rho (1 - cos(theta)); theta_phi = kappa H_conf [delta_1 - delta_0 sin / (1 - cos)] */
  *theta = b.one_m_cos > 0 ? f.rho_plus_p_theta / (b.rho * b.one_m_cos) : 0;
  *delta_p_over_rho = f.delta_p / b.rho;
}

static void sfdm_pt_transfer(const struct pt_mode *m, int is, const double *v, double *delta, double *theta) {
  double delta_p;
  sfdm_pt_contrasts(m, is, v, delta, theta, &delta_p);
}

enum { SP_DELTA, SP_THETA, SP_DELTA_P, SP_FIELD, SP_N = SP_FIELD + SFDM_N_PT_VARS };
static const char *const sfdm_pt_column_names[SP_N] = {"delta_sf", "theta_sf", "delta_p_sf", "delta0_sf",
                                                       "delta1_sf"};

static int sfdm_pt_n_columns(void) {
  return SP_N;
}

static const char *sfdm_pt_column_name(int i) {
  return sfdm_pt_column_names[i];
}

/* delta, theta in the Newtonian gauge like the other species; delta_p_sf = delta p / rho
 * (synchronous); the two field variables as integrated */
static void sfdm_pt_columns(const struct pt_mode *m, int is, const double *v, double *out) {
  double delta, theta, delta_p;
  sfdm_pt_contrasts(m, is, v, &delta, &theta, &delta_p);
  double w = m->bg.p[is] / m->bg.rho[is], alpha = m->mt.k2_alpha / m->k2;
  out[SP_DELTA] = delta - 3. * (1. + w) * m->bg.conf_H * alpha;
  out[SP_THETA] = theta + m->mt.k2_alpha;
  out[SP_DELTA_P] = delta_p;
  out[SP_FIELD + SFDM_DELTA_0] = v[SFDM_DELTA_0];
  out[SP_FIELD + SFDM_DELTA_1] = v[SFDM_DELTA_1];
}

/* denser modes around the Jeans scale (field_jeans_modes_per_decade) */
static double sfdm_pt_k_density(const struct background *ba, int is, double k) {
  return field_jeans_modes_per_decade(k, ((const struct sfdm *)ba->data[is])->k_J_osc, FIELD_CUTOFF_MODES_PER_DECADE_SFDM);
}

static const struct species_pt sfdm_pt = {
    .n_vars = sfdm_pt_n_vars,
    .var_name = sfdm_pt_var_name,
    .active = sfdm_pt_active,
    .initial = sfdm_pt_initial,
    .fluid = sfdm_pt_fluid,
    .derivs = sfdm_pt_derivs,
    .delta_theta = sfdm_pt_transfer,
    .has_theta = 1,
    .n_columns = sfdm_pt_n_columns,
    .column_name = sfdm_pt_column_name,
    .columns = sfdm_pt_columns,
    .can_start = sfdm_pt_can_start,
    .k_density = sfdm_pt_k_density,
    .at_time = sfdm_pt_at_time,
};

static double sfdm_a_osc(const void *data) { return ((const struct sfdm *)data)->a_osc; }

const struct species_type species_sfdm = {
    .name = "sf",
    .data_size = sizeof(struct sfdm),
    .read = sfdm_read,
    .kind = SPECIES_MATTER,
    .n_bg_vars = sfdm_n_bg_vars,
    .bg_init = sfdm_bg_init,
    .bg_rho_p = sfdm_bg_rho_p,
    .bg_derivs = sfdm_bg_derivs,
    .shoot_get = sfdm_shoot_get,
    .shoot_set = sfdm_shoot_set,
    .shoot_residual = sfdm_shoot_residual,
    .n_bg_columns = sfdm_n_columns,
    .bg_column_name = sfdm_column_name,
    .bg_column_value = sfdm_column,
    .shoot_bracket = sfdm_shoot_bracket,
    .bg_column_value_at = sfdm_column_at,
    .bg_summary = sfdm_summary,
    .a_osc = sfdm_a_osc,
    .pt = &sfdm_pt,
};
