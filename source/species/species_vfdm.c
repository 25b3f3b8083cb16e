/* Ultralight vector field dark matter (VFDM) in a Bianchi I universe: the paper's Sec. II.
 *
 * Background variables, integrated in N = ln a:
 *   theta     the angle of the polar variables (Sec. II.B), w_A = cos(theta)/3;
 *   ln rho_A  the logarithm of the field's density ((8 pi G/3) rho, Mpc^-2);
 *   Sigma_A   sigma_A + 2 a rho_A s g / m (below), where sigma_A is the metric shear along the field,
 *             sigma^i_j = (3/2) sigma_A (A_i A_j - gamma_ij/3), in 1/Mpc (conformal time).
 * The paper's system, eq. background_system_of_eqs, is
 *   theta'   = sin(theta) + y
 *   Omega_A' = 3 (w_T - w_A) Omega_A
 *   y'       = (3/2) (1 + w_T) y
 *   sigma_A' = -2 sigma_A - 12 w_A H_conf Omega_A.
 * Its second line is the continuity equation of the field, (ln rho_A)' = -3 (1 + w_A), divided by
 * that of the total density; its third is the definition y = 2m/H with H from the Friedmann
 * equation. We integrate ln rho_A and evaluate y = 2m/H and Omega_A = rho_A/rho_T at each step
 * from the H of the background, which is the same system with nothing left to drift: rho_A is then
 * a function of this species' variables alone (two fields and CDM can be mixed), and y is 2m/H
 * exactly. The third line as written, with w_T of the species alone, is that definition only without
 * shear: with H^2 = rho_T + rho_shear the exact rate is y'/y = -dlnH/dN
 * = [3 (rho_T + p_T) - rho_shear'] / (2 H^2), and the paper's makes y ∝ rho_T^(-1/2), i.e.
 * y / (2m/H) = sqrt((1 - Omega_sigma(a_start)) / (1 - Omega_sigma(a))). class.VFDM integrates it so
 * (and kappa = k^2/(2 m a H_conf) likewise, as kappa' = (3 w_T/2 - 1/2) kappa): at 1e-26 eV, where
 * Omega_sigma = 9.3e-3 before the oscillation, its field oscillates and disperses as one 0.45 % and
 * 0.48 % lighter from then on, 1.2 % / 4.0 % in P near the cut-off at gamma_k = 0 (doc/vfdm-physics.md, the light end;
 * test/test_vfdm_light.c checks the formula on its files). The fourth line is eq. metric_shear_eq projected on the field's direction,
 * sigma_A' = -2 sigma_A - 12 a^2 p_A / H_conf, which is the paper's form with
 * Omega_A = a^2 rho_A / H_conf^2 (rho_A over the critical density, shear included). With the first
 * two lines it gives, for Sigma_A = sigma_A + 2 a rho_A s g / m (s, c: sin, cos through the cut-off
 * f of eq. stiff_trig, so that 3 w_A = c and ds/dtheta = c + f' sin(theta); g(theta) a switch from
 * 1 to 0, vfdm_shear_switch),
 *   Sigma_A' = -2 Sigma_A + (2 a rho_A / m) [c y (g - 1) + (f' sin(theta) g + s g') (s + y)].
 * While g = 1 and f' = 0 this is Sigma_A' = -2 Sigma_A: sigma_A = -2 a rho_A s / m exactly (every
 * other solution decays as a^-2). That is what the perturbations need: the field's momentum outside
 * the horizon puts (9/4)(2 a rho_A s / m) eta (cos^2 gamma_k - 1/3) into eta', cancelled by the shear
 * term (3/2) sigma_par eta down to the Sigma_A term (vfdm_pt_eta_prime). Integrating sigma_A left that
 * difference as the integration and interpolation noise of two large numbers, ~1e-10 of each, which
 * was the largest term of eta' for k below ~1e-3 1/Mpc and cost ~2000 steps per mode. g goes to 0
 * between 0.8 and 0.9 theta_0, over one or two oscillations, before the cut-off (where 2 a rho_A s / m
 * drops to 0 within a tenth of one, too fast for the splines of the background): from there
 * Sigma_A = sigma_A.
 *
 * In the Friedmann equation, eq. modified_friedmann, H_conf^2 = sigma^2/6 + a^2 rho_T with
 * sigma^2 = (3/2) sigma_A^2, i.e. H^2 = sum rho + rho_shear with rho_shear = sigma_A^2 / (4 a^2)
 * (class.VFDM has sigma_A^2/6 here: ../shared/reference/README.md). The background's
 * dH/dtau = -(3/2) a sum (rho + p + rho_shear + p_shear) reproduces eq. friedman_1,
 * dH_conf/dtau = -(1/2)(1 + 3 w_T) H_conf^2 (1 - Omega_sigma) - 2 H_conf^2 Omega_sigma, exactly when
 * p_shear = rho_shear: with H_conf = aH, dH_conf/dtau = a^2 H^2 + a dH/dtau
 * = a^2 (rho_T + rho_sh) - (3/2) a^2 (rho_T + p_T + 2 rho_sh) = -(1/2) a^2 (rho_T + 3 p_T) - 2 a^2 rho_sh,
 * and a^2 rho_T = H_conf^2 (1 - Omega_sigma), a^2 rho_sh = H_conf^2 Omega_sigma. (A free shear is a
 * stiff fluid: sigma_A ∝ a^-2, rho_shear ∝ a^-6.)
 * vf_shear_order = exact adds the shear terms of the field's own equation of motion, which the
 * paper's system leaves out (include/species/vfdm_shear_exact.h, doc/vfdm-shear.md).
 *
 * Initial conditions (Sec. II.A.1), radiation era at a_ini: theta = y = 2m/H << 1 (eq.
 * early_time_solution), the shear on its attractor Sigma_A = 0, sigma_A = -2 a rho_A s / m
 * = -4 H_conf Omega_A (1 + O(theta^2)) (the solution that starts from sigma_A = 0, no anisotropy, at
 * any earlier time: that start decays as (a_start/a)^2), and
 * rho_A = e^p Omega_A0 H0^2 a_osc / a^4, the density of eq. omega_initial_condition times e^p, p
 * tuned by the background's shooting until Omega_A today is the input.
 *
 * Perturbations (Sec. III), synchronous gauge, conformal time: the four variables of eq.
 * second_change_of_variables with eqs. eq_mov_delta0_L ... eq_mov_delta1_T (written in N there),
 * sin and cos through the same cut-off, so that after theta_0 the equations are smooth and the
 * kappa terms act like a fluid with the field's sound speed; the fluid variables of eq. delta_rho
 * and after, which depend on gamma_k; the metric-shear term of eq. einstein_0i_synch through the
 * eta_prime_shear hook; adiabatic initial conditions: the attractor series of which eqs. cond_ini_L0 ... cond_ini_T1
 * are the first terms (vfdm_pt_attractor, three of the paper's coefficients corrected) with no frozen
 * longitudinal mode at a_* (vfdm_pt_frozen_start, include/species/vfdm_frozen.h); deep inside
 * the Jeans scale and past the cut-off, the driven (quasi-static) solution (vfdm_pt_quasi_static). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "background.h"
#include "constants.h"
#include "field_common.h"
#include "perturbations.h"
#include "root.h"
#include "vfdm_bbn.h"
#include "vfdm_frozen.h"
#include "vfdm_iso.h"
#include "vfdm_shear_exact.h"

#define VFDM_MAX_GAMMA PT_MAX_ANGLES
/* The shear abundance before oscillation above which the run stops, and above which it warns:
 * the paper treats the shear to first order (its footnote: about 10 % error already at
 * 1e-25 eV from the shear left out of the field's stress tensor). */
#define VFDM_OMEGA_SIGMA_MAX 0.25
#define VFDM_OMEGA_SIGMA_WARN 0.05
/* In Bianchi I a mode starts, with the field's four variables on their super-horizon attractor series
 * (vfdm_pt_attractor, relative error ~ (k tau)^10 and y^5) beside MB95's adiabatic series of the other
 * species, no later than where k/H_conf reaches this (and y FIELD_Y_START_MAX): the field's start is the
 * mode's start, and a value above the driver's own (start_large_k_at_tau_h_over_tau_k, 0.07) leaves it
 * to that. The variables used to wait on the series until k/H_conf reached this, while the mode ran from
 * its own start; the series takes MB95's alpha_R and h = eta_0 (k tau)^2 / 2, which are not those of a
 * radiation era where the field is a share of the radiation with its own delta_A and shear, so standing
 * in for the field it fed that mismatch into eta' (the curvature) for as long as it stood in: at default
 * precision, 1e-26 eV, gamma_k = 0, a wait to k/H_conf = 0.5 left 4.2e-4 in P and 2.0e-4 (TT), 5.8e-4
 * (phiphi) in the C_l, which integrating the field from the mode's start (0.07) removes (1.4e-5 in P;
 * test/test_vfdm_start.c). At gamma_k != pi/2 the start used to matter far more (1.1 % / 2.4 % in P per
 * decade at 1e-26 eV, where P/P_LCDM >= 0.5 / 0.1, in class.VFDM alike): outside the horizon the
 * longitudinal pair has, beside the attractor, a frozen solution (delta_L1 ∝ a) which the non-radiation
 * share of the expansion drives at resonance, so a start on the radiation-era series at a_s meant "no
 * frozen mode at a_s", k by k. The field now starts on the solution with no frozen mode at one epoch a_*
 * for all k (vfdm_pt_frozen_start, vfdm_frozen.h), and the start is a precision parameter again
 * (test/test_vfdm_frozen.c, field_hp.pre; test/test_vfdm_start.c, default precision). 0.05 is
 * class.VFDM's default start (its start_large_k_at_tau_h_over_tau_k). */
#define VFDM_START_K_OVER_AH_DEFAULT 0.05
/* Without the metric shear (vf_geometry = frw) the modes have no adiabatic attractor, and P depends
 * on when they start. On the series of vfdm_pt_attractor the field's momentum is
 * (rho_A + P_A) theta_A = 2 (3 cos^2 gamma_k - 1) rho_A conf_H (k tau)^2 eta_0 at leading order, so the
 * 0i equation gives eta' = 3 (3 cos^2 gamma_k - 1) Omega_A conf_H eta: eta drifts by
 * d ln eta / d ln a = 3 (3 cos^2 gamma_k - 1) Omega_A (0.03 at 1e-24 eV, gamma_k = 0) from the start
 * until the field oscillates, where in Bianchi I the shear term -(3/2) k^2 sigma_par eta with
 * sigma_A = -4 conf_H Omega_A cancels it exactly. The frw result is therefore defined by its start:
 * class.VFDM's (its modes start when y = 2m/H reaches 0.02, or k/conf_H = start_large_k, 0.01 in the
 * references' hp.pre: read off its perturbation files at 1e-22, 1e-24 and 1e-25 eV), which we take;
 * with it P agrees with its frw reference to 0.34 % / 1.7 % (z = 0) and 1.7 % (z = 20; 30 % with a
 * start at y = 0.01). */
#define VFDM_FRW_Y_START 0.02
#define VFDM_FRW_K_OVER_AH_START 0.01
/* Quasi-static approximation of the field perturbations (derivation at vfdm_pt_quasi_static):
 * once the background is past the cut-off of eq. stiff_trig, for the modes whose frequency
 * k^2/(2 m a) stays above this many times H_conf until today (kappa today, k^2 / (2 m H0), at
 * least this: kappa never grows). These modes are deep inside the Jeans scale, where
 * P/P_LCDM << 0.1; integrating them would follow up to ~1e6 radians of free oscillation. */
#define VFDM_QSA_KAPPA_MIN 10.
/* theta from which the cut-off (1 - tanh(theta^2 - theta_0^2))/2 is below e^-40 */
#define VFDM_QSA_THETA_SQUARED_PAST_CUTOFF 20.

enum vfdm_geometry { VFDM_BIANCHI, VFDM_FRW };
enum { VFDM_THETA, VFDM_LN_RHO, VFDM_SIGMA_RES, VFDM_N_VARS }; /* VFDM_SIGMA_RES: Sigma_A above */

struct vfdm {
  /* input (defaults in vfdm_read) */
  double Omega0;       /* Omega_A today, the target of the shooting */
  double m_eV;         /* mass in eV */
  double m;            /* mass in 1/Mpc */
  int geometry;        /* VFDM_BIANCHI, or VFDM_FRW: sigma_A = 0 */
  int shear_order;     /* VFDM_SHEAR_FIRST (the paper's equations) or VFDM_SHEAR_EXACT (vfdm_shear_exact.h) */
  double theta_cutoff; /* theta_0 of eq. stiff_trig */
  double start_k_over_aH; /* the modes start by k / H_conf = this (vf_start_k_over_aH) */
  int n_gamma;         /* directions gamma_k of the Fourier modes relative to the field, radians */
  double gamma_k[VFDM_MAX_GAMMA];
  /* shooting: ln of the initial density over the estimate of eq. omega_initial_condition */
  double ln_rho_ini_factor;
  /* derived from the finished background (vfdm_summary) */
  double a_osc;           /* m a = H_conf */
  double k_J_osc;         /* a_osc sqrt(m H_osc), 1/Mpc */
  double Omega_sigma_bbn; /* sigma_A^2 / (4 H_conf^2) at a = FIELD_A_BBN */
  double tau_past_cutoff; /* conformal time (Mpc) when theta^2 = theta_0^2 + 20; HUGE_VAL if never */
  struct vfdm_frozen frozen; /* the epoch with no frozen longitudinal mode (vf_frozen_mode_epoch), its table */
  struct vfdm_iso iso;       /* the frozen mode as an initial mode (ic = vfi) */
};

/* ---- input --------------------------------------------------------------------------------- */

static int read_geometry(struct ini *ini, struct vfdm *self, vf_err *err) {
  const char *keys[2] = {"vf_geometry", "vector_background_mode"};
  int which;
  VF_TRY(err, ini_get_one_of(ini, keys, 2, &which, err));
  if (which < 0) return VF_OK;
  char value[64] = "";
  char where[256];
  VF_TRY(err, ini_get_string(ini, keys[which], value, sizeof value, NULL, err));
  if (strcasecmp(value, "bianchi") == 0 || strcasecmp(value, "bianchi1") == 0) /* class.VFDM's docs: bianchi1 */
    self->geometry = VFDM_BIANCHI;
  else if (strcasecmp(value, "frw") == 0 || strcasecmp(value, "flrw") == 0)
    self->geometry = VFDM_FRW;
  else
    VF_FAIL(err, "%s: '%s' is not a geometry: use bianchi (with the metric shear) or frw (without)",
            ini_where(ini, keys[which], where, sizeof where), value);
  return VF_OK;
}

/* class.VFDM left its geometry uninitialised when vector_background_mode was absent, and its runs
 * came out FRW: a file of its own that leaves the key out keeps our default (Bianchi I), said aloud. */
static void note_class_vfdm_geometry(struct ini *ini) {
  static const char *const class_vfdm_keys[] = {"vf_parameters", "theta_Ak", "attractor_ic_vf", "vf_tuning_index"};
  if (ini_lookup(ini, "vf_geometry") != NULL || ini_lookup(ini, "vector_background_mode") != NULL) return;
  for (size_t i = 0; i < sizeof class_vfdm_keys / sizeof class_vfdm_keys[0]; i++) {
    const struct ini_entry *e = ini_lookup(ini, class_vfdm_keys[i]);
    if (e == NULL) continue;
    ini_note(ini, "%s:%d: a class.VFDM input (%s) without vector_background_mode: vfclass uses Bianchi I "
                  "(vf_geometry = bianchi, its default), where class.VFDM's runs were FRW; set vf_geometry = frw "
                  "for class.VFDM's results", e->file, e->line, e->key);
    return;
  }
}

static int read_gamma(struct ini *ini, struct vfdm *self, vf_err *err) {
  const char *keys[2] = {"gamma_k", "theta_Ak"};
  int which;
  VF_TRY(err, ini_get_one_of(ini, keys, 2, &which, err));
  if (which < 0) return VF_OK;
  int n = 0;
  VF_TRY(err, ini_get_double_list(ini, keys[which], self->gamma_k, VFDM_MAX_GAMMA, &n, NULL, err));
  char where[256];
  VF_CHECK(err, n >= 1, "%s: needs at least one angle (radians)",
           ini_where(ini, keys[which], where, sizeof where));
  VF_TRY(err, perturbations_check_angles(ini, keys[which], self->gamma_k, n, err));
  self->n_gamma = n;
  return VF_OK;
}

static int vfdm_read(void *data, struct ini *ini, struct background *ba, int *active, double *Omega0,
                     vf_err *err) {
  struct vfdm *self = data;
  /* defaults, all in one place */
  memset(self, 0, sizeof *self);
  self->Omega0 = 0;
  self->geometry = VFDM_BIANCHI;
  self->shear_order = VFDM_SHEAR_FIRST;
  self->theta_cutoff = FIELD_THETA_CUTOFF_DEFAULT;
  self->start_k_over_aH = VFDM_START_K_OVER_AH_DEFAULT;
  self->n_gamma = 1;
  self->gamma_k[0] = 0.;
  self->ln_rho_ini_factor = FIELD_SHOOT_GUESS;
  self->a_osc = self->k_J_osc = self->Omega_sigma_bbn = NAN;
  self->tau_past_cutoff = HUGE_VAL;
  self->frozen.a_star = VFDM_FROZEN_EPOCH_DEFAULT;

  const char *abundance_keys[2] = {"Omega_vf", "omega_vf"};
  const int is_reduced[2] = {0, 1};
  int have_Omega = 0, have_mass = 0, n_ignored = 0, which_Omega = -1;
  VF_TRY(err, field_read_abundance(ini, ba, abundance_keys, is_reduced, 2, &self->Omega0, &have_Omega,
                                   &which_Omega, err));
  VF_TRY(err, field_read_mass(ini, "m_vf", "vf_parameters", &self->m_eV, &have_mass, &n_ignored, err));
  VF_TRY(err, read_geometry(ini, self, err));
  VF_TRY(err, vfdm_read_shear_order(ini, &self->shear_order, err));
  VF_TRY(err, read_gamma(ini, self, err));
  char where[256];
  VF_TRY(err, ini_get_double(ini, "vf_theta_cutoff", &self->theta_cutoff, NULL, err));
  VF_CHECK(err, isfinite(self->theta_cutoff) && self->theta_cutoff >= FIELD_THETA_CUTOFF_MIN,
           "%s: theta_0 = %g must be at least %g (the cut-off must act after many oscillations)",
           ini_where(ini, "vf_theta_cutoff", where, sizeof where), self->theta_cutoff,
           FIELD_THETA_CUTOFF_MIN);
  VF_TRY(err, ini_get_double(ini, "vf_start_k_over_aH", &self->start_k_over_aH, NULL, err));
  VF_CHECK(err, isfinite(self->start_k_over_aH) && self->start_k_over_aH > 0 && self->start_k_over_aH <= 0.5,
           "%s: %g must be in (0, 0.5] (the attractor series holds far outside the horizon)",
           ini_where(ini, "vf_start_k_over_aH", where, sizeof where), self->start_k_over_aH);
  VF_TRY(err, vfdm_frozen_read(ini, &self->frozen, self->geometry == VFDM_FRW, err));
  VF_TRY(err, vfdm_iso_read(ini, &self->iso, self->geometry == VFDM_FRW, err));
  VF_TRY(err, field_ignore_shooting_keys(ini, ba, "class.VFDM", "attractor_ic_vf", "vf_tuning_index",
                                         "vf_parameters", n_ignored, err));

  *active = field_is_active(ini, "vector", "Omega_vf or omega_vf", have_Omega ? abundance_keys[which_Omega] : NULL,
                            self->Omega0, have_mass, "m_vf", "vf_parameters");
  if (!*active) self->Omega0 = 0;
  /* A homogeneous vector field along one axis makes the paper's Bianchi I space: anisotropic but
   * spatially flat. Curved anisotropic spaces are other Bianchi types (V and VII_h open, IX closed),
   * with their own background equations, not this model. */
  VF_CHECK(err, !*active || self->geometry != VFDM_BIANCHI || ba->Omega0_k == 0,
           "%s: Omega_k = %g with a vector field in Bianchi I: the paper's background is Bianchi type I, flat "
           "by construction (only anisotropic); curvature with anisotropy needs Bianchi types V or VII_h (open) "
           "or IX (closed), which are not this model: set Omega_k = 0, or vf_geometry = frw (no metric shear)",
           ini_where(ini, "Omega_k", where, sizeof where), ba->Omega0_k);
  if (*active && ba->Omega0_k != 0)
    ini_note(ini, "%s: the vector field without its metric shear (vf_geometry = frw) in a curved space: its "
                  "equations are the flat ones with k^2 the Laplacian's eigenvalue (the curvature terms of a "
                  "direction held fixed, of order K / (a H)^2, are left out)",
             ini_where(ini, "Omega_k", where, sizeof where));
  if (*active) note_class_vfdm_geometry(ini);
  if (*active && self->geometry == VFDM_BIANCHI) vfdm_shear_exact_note(ini, self->shear_order, self->gamma_k, self->n_gamma);
  self->m = self->m_eV * VF_EV_OVER_INV_MPC;
  *Omega0 = self->Omega0;
  return VF_OK;
}

/* ---- background ---------------------------------------------------------------------------- */

static int vfdm_n_bg_vars(const void *data) {
  (void)data;
  return VFDM_N_VARS;
}

static int vfdm_bg_init(void *data, const struct background *ba, double loga, double *y, vf_err *err) {
  const struct vfdm *self = data;
  double a = exp(loga);
  double Omega_r0 = field_Omega_r0(ba);
  VF_CHECK(err, Omega_r0 > 0, "the vector field starts in the radiation era, but there is no radiation");
  double a_osc = field_a_osc_estimate(ba, self->m);
  /* eq. omega_initial_condition: Omega_A,ini = (Omega_A0 / Omega_r0) a_osc, times the tuned factor;
   * as a density, rho_A,ini = Omega_A,ini rho_r(a) = Omega_A0 H0^2 a_osc / a^4 */
  double rho_A = exp(self->ln_rho_ini_factor) * self->Omega0 * ba->H0 * ba->H0 * a_osc / pow(a, 4);
  double rho = field_rho_analytic(ba, loga) + rho_A;
  if (self->geometry == VFDM_BIANCHI && self->shear_order == VFDM_SHEAR_EXACT) {
    double factor;
    VF_TRY(err, vfdm_shear_exact_density_factor(2. * rho_A / rho, log(a_osc / a), &factor, err));
    rho_A *= factor;
    rho = field_rho_analytic(ba, loga) + rho_A;
  }
  /* The shear on its attractor, Sigma_A = 0: sigma_A = -2 a rho_A sin(theta)/m = -4 a rho_A / H at
   * theta = 2m/H << 1, so Omega_sigma = sigma_A^2 / (4 a^2 H^2) = q^2 (1 - Omega_sigma)^2 with
   * q = 2 rho_A / rho_T and H^2 = rho_T / (1 - Omega_sigma) (eq. modified_friedmann): sqrt(Omega_sigma)
   * solves q x^2 + x - q = 0. */
  double q = self->geometry == VFDM_BIANCHI ? 2. * rho_A / rho : 0.;
  double sqrt_Os = q > 0 ? 2. * q / (1. + sqrt(1. + 4. * q * q)) : 0.;
  double theta_over_y = 1.;
  if (self->geometry == VFDM_BIANCHI && self->shear_order == VFDM_SHEAR_EXACT) {
    double x;
    VF_TRY(err, vfdm_shear_exact_start(q, &x, &theta_over_y, err));
    sqrt_Os = -0.5 * x; /* Omega_sigma = x^2 / 4 */
  }
  double Omega_sigma = sqrt_Os * sqrt_Os;
  VF_CHECK(err, Omega_sigma <= VFDM_OMEGA_SIGMA_MAX,
           "the metric shear of a vector field of mass %g eV with Omega_vf = %g is not a perturbation: "
           "Omega_sigma = %.3g before the field oscillates (the paper's equations need Omega_sigma << 1; "
           "above %g they are meaningless). Use a heavier field, a smaller abundance, or vf_geometry = frw",
           self->m_eV, self->Omega0, Omega_sigma, VFDM_OMEGA_SIGMA_MAX);
  double H = sqrt(rho / (1. - Omega_sigma));
  double theta = 2. * self->m / H * theta_over_y; /* eq. early_time_solution: theta = y = 2m/H (first order) */
  VF_CHECK(err, theta < FIELD_THETA_INI_MAX,
           "the vector field of mass %g eV already oscillates at a_ini = %g (theta = y = %g): start "
           "earlier: set a_ini_over_a_today_default = %.0e", self->m_eV, a, theta,
           field_a_ini_needed(a, theta));
  y[VFDM_THETA] = theta;
  y[VFDM_LN_RHO] = log(rho_A);
  y[VFDM_SIGMA_RES] = 0.;
  return VF_OK;
}

/* The switch g of Sigma_A (top of this file) and dg/dtheta: 1 until 0.8 theta_0, 0 from 0.9 theta_0
 * (where the cut-off f is still 1 - e^-(0.38 theta_0^2)), a quintic smoothstep in between. */
static void vfdm_shear_switch(const struct vfdm *self, double theta, double *g, double *g_theta) {
  double lo = 0.8 * self->theta_cutoff, width = 0.1 * self->theta_cutoff, t = (theta - lo) / width;
  if (t <= 0.) {
    *g = 1.;
    *g_theta = 0.;
  } else if (t >= 1.) {
    *g = *g_theta = 0.;
  } else {
    *g = 1. - t * t * t * (10. + t * (6. * t - 15.));
    *g_theta = -30. * t * t * (1. - t) * (1. - t) / width;
  }
}

/* sigma_A from the variables: Sigma_A - 2 a rho_A s g / m in Bianchi I, 0 for frw */
static double vfdm_sigma_A(const struct vfdm *self, double a, const double *y) {
  if (self->geometry == VFDM_FRW) return 0.;
  double s, c, g, g_theta;
  field_trig_cut(y[VFDM_THETA], self->theta_cutoff, &s, &c);
  vfdm_shear_switch(self, y[VFDM_THETA], &g, &g_theta);
  return y[VFDM_SIGMA_RES] - 2. * a * exp(y[VFDM_LN_RHO]) * s * g / self->m;
}

/* w_A = cos(theta)/3 with the cut-off of eq. stiff_trig */
static double vfdm_w(const struct vfdm *self, double theta) {
  double s, c;
  field_trig_cut(theta, self->theta_cutoff, &s, &c);
  return c / 3.;
}

static void vfdm_bg_rho_p(const void *data, const struct background *ba, double loga, const double *y,
                          double *rho, double *p, double *rho_shear, double *p_shear) {
  (void)ba;
  const struct vfdm *self = data;
  *rho = exp(y[VFDM_LN_RHO]);
  *p = vfdm_w(self, y[VFDM_THETA]) * *rho;
  /* eq. modified_friedmann: H_conf^2 = sigma^2/6 + a^2 rho_T, sigma^2 = (3/2) sigma_A^2 */
  double sigma_A = vfdm_sigma_A(self, exp(loga), y);
  *rho_shear = sigma_A * sigma_A / 4. * exp(-2. * loga);
  *p_shear = *rho_shear; /* reproduces eq. friedman_1 (derivation at the top of this file) */
}

static int vfdm_bg_derivs(const void *data, const struct background *ba, double loga, const double *y,
                          double H, double w_tot, double *dydN, vf_err *err) {
  (void)ba;
  (void)w_tot;
  const struct vfdm *self = data;
  double theta = y[VFDM_THETA];
  double s, c;
  field_trig_cut(theta, self->theta_cutoff, &s, &c); /* eq. stiff_trig */
  double y_m = 2. * self->m / H;                     /* y = 2m/H */
  double w_A = c / 3.;                               /* w_A = cos(theta)/3 */
  double a = exp(loga);
  /* eq. background_system_of_eqs, first line */
  dydN[VFDM_THETA] = s + y_m;
  /* second line, as the continuity equation of the field */
  dydN[VFDM_LN_RHO] = -3. * (1. + w_A);
  /* fourth line: eq. metric_shear_eq along A, sigma_A' = -2 sigma_A - 12 a^2 p_A / H_conf, for
   * Sigma_A (derivation at the top of this file) */
  if (self->geometry == VFDM_FRW) {
    dydN[VFDM_SIGMA_RES] = 0.;
  } else {
    double g, g_theta, f_prime = field_cutoff_prime(theta, self->theta_cutoff);
    vfdm_shear_switch(self, theta, &g, &g_theta);
    dydN[VFDM_SIGMA_RES] = -2. * y[VFDM_SIGMA_RES] + 2. * a * exp(y[VFDM_LN_RHO]) / self->m *
                                                         (c * y_m * (g - 1.) + (f_prime * sin(theta) * g + s * g_theta) * (s + y_m));
    if (self->shear_order == VFDM_SHEAR_EXACT) {
      double d_theta, d_ln_rho, d_Sigma;
      vfdm_shear_exact_terms(vfdm_sigma_A(self, a, y) / (a * H), s, c, sin(theta), f_prime, g, g_theta,
                             2. * a * exp(y[VFDM_LN_RHO]) / self->m, &d_theta, &d_ln_rho, &d_Sigma);
      dydN[VFDM_THETA] += d_theta;
      dydN[VFDM_LN_RHO] += d_ln_rho;
      dydN[VFDM_SIGMA_RES] += d_Sigma;
    }
  }
  VF_CHECK(err, isfinite(dydN[VFDM_THETA]) && isfinite(dydN[VFDM_LN_RHO]) && isfinite(dydN[VFDM_SIGMA_RES]),
           "vector field: non-finite derivative at a = %g (theta = %g, ln rho = %g, Sigma_A = %g, H = %g)",
           a, theta, y[VFDM_LN_RHO], y[VFDM_SIGMA_RES], H);
  return VF_OK;
}

/* ---- shooting ------------------------------------------------------------------------------ */

static int vfdm_shoot_get(const void *data, double *param) {
  *param = ((const struct vfdm *)data)->ln_rho_ini_factor;
  return VF_OK;
}

static int vfdm_shoot_set(void *data, double param) {
  ((struct vfdm *)data)->ln_rho_ini_factor = param;
  return VF_OK;
}

static double vfdm_shoot_residual(const void *data, const struct background *ba, double Omega_today) {
  (void)ba;
  return field_shoot_residual(((const struct vfdm *)data)->Omega0, Omega_today);
}

static int vfdm_shoot_bracket(const void *data, double *lo, double *hi) {
  (void)data;
  return field_shoot_bracket(FIELD_SHOOT_HALF_WIDTH_VFDM, lo, hi);
}

/* ---- output -------------------------------------------------------------------------------- */

enum { VC_P, VC_W, VC_OMEGA, VC_THETA, VC_Y, VC_SIGMA_A, VC_OMEGA_SIGMA, VC_N };
static const char *const vfdm_column_names[VC_N] = {
    "(.)p_vf", "w_vf", "Omega_vf", "theta_vf", "y_vf", "sigma_A_vf [1/Mpc]", "Omega_sigma",
};

static int vfdm_n_columns(const void *data) {
  (void)data;
  return VC_N;
}

static const char *vfdm_column_name(const void *data, int i) {
  (void)data;
  return i >= 0 && i < VC_N ? vfdm_column_names[i] : "";
}

static double vfdm_column_at(const void *data, const struct background *ba, const struct bg_point *pt,
                             const double *y, int i) {
  const struct vfdm *self = data;
  double rho, p, rho_shear, p_shear;
  vfdm_bg_rho_p(data, ba, pt->loga, y, &rho, &p, &rho_shear, &p_shear);
  switch (i) {
  case VC_P: return p;
  case VC_W: return p / rho;
  case VC_OMEGA: return rho / pt->rho_tot; /* Omega_A = rho_A / rho_T, shear excluded */
  case VC_THETA: return y[VFDM_THETA];
  case VC_Y: return 2. * self->m / pt->H;
  case VC_SIGMA_A: return vfdm_sigma_A(self, pt->a, y);
  case VC_OMEGA_SIGMA: return rho_shear / (pt->H * pt->H); /* sigma_A^2 / (4 H_conf^2) */
  default: return NAN;
  }
}

static double vfdm_metric_shear(const void *data, const struct background *ba, const struct bg_point *pt,
                                const double *y) {
  (void)ba;
  return vfdm_sigma_A(data, pt->a, y);
}

/* The same from (loga, y) alone, for writers that do not pass the state: NAN if the background
 * cannot be evaluated there. */
static double vfdm_column(const void *data, const struct background *ba, double loga, const double *y,
                          int i) {
  vf_err err;
  struct bg_point pt;
  if (background_at_loga(ba, loga, &pt, &err) != VF_OK) return NAN;
  return vfdm_column_at(data, ba, &pt, y, i);
}

struct theta_at {
  const struct background *ba;
  int index_theta; /* in bg_point.var */
  double theta;
};

static int theta_minus(double loga, void *params, double *f, vf_err *err) {
  const struct theta_at *p = params;
  struct bg_point pt;
  VF_TRY(err, background_at_loga(p->ba, loga, &pt, err));
  *f = pt.var[p->index_theta] - p->theta;
  return VF_OK;
}

/* The conformal time where theta (increasing) reaches `theta`; HUGE_VAL when it never does. */
static int vfdm_tau_at_theta(const struct vfdm *self, const struct background *ba, double theta, double *tau,
                             vf_err *err) {
  *tau = HUGE_VAL;
  int is = -1;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->data[s] == self) is = s;
  VF_CHECK(err, is >= 0, "vector field: not in the background's species");
  struct theta_at params = {ba, ba->var_offset[is] + VFDM_THETA, theta};
  double f_lo, f_hi;
  VF_TRY(err, theta_minus(ba->loga_min, &params, &f_lo, err));
  VF_TRY(err, theta_minus(ba->loga_max, &params, &f_hi, err));
  if (!(f_lo < 0 && f_hi > 0)) return VF_OK;
  double loga;
  VF_TRY(err, root_brent_f(theta_minus, &params, ba->loga_min, f_lo, ba->loga_max, f_hi, 1e-10, 0, 0, &loga,
                           NULL, err));
  struct bg_point pt;
  VF_TRY(err, background_at_loga(ba, loga, &pt, err));
  *tau = pt.tau;
  return VF_OK;
}

static int vfdm_summary(void *data, const struct background *ba, vf_err *err) {
  struct vfdm *self = data;
  VF_TRY(err, field_find_a_osc(ba, self->m, &self->a_osc, err));
  VF_TRY(err, vfdm_tau_at_theta(self, ba,
                                sqrt(self->theta_cutoff * self->theta_cutoff + VFDM_QSA_THETA_SQUARED_PAST_CUTOFF),
                                &self->tau_past_cutoff, err));
  self->k_J_osc = self->a_osc * self->m; /* a_osc sqrt(m H_osc) with H_osc = m */
  if (self->geometry == VFDM_FRW) self->frozen.a_star = 0.;
  VF_TRY(err, vfdm_frozen_init(&self->frozen, ba, self->m, err));
  self->Omega_sigma_bbn = NAN;
  if (log(FIELD_A_BBN) >= ba->loga_min) {
    struct bg_point pt;
    VF_TRY(err, background_at_loga(ba, log(FIELD_A_BBN), &pt, err));
    self->Omega_sigma_bbn = pt.rho_shear / (pt.H * pt.H);
  }
  double Omega_sigma_early;
  {
    struct bg_point pt;
    VF_TRY(err, background_at_loga(ba, ba->loga_min, &pt, err));
    Omega_sigma_early = pt.rho_shear / (pt.H * pt.H);
  }
  if (Omega_sigma_early > VFDM_OMEGA_SIGMA_WARN)
    fprintf(stderr,
            "warning: vector field of mass %g eV: the shear abundance Omega_sigma = %.3g before the field "
            "oscillates is not small; the paper's first-order treatment of the shear is unreliable here\n",
            self->m_eV, Omega_sigma_early);
  if (ba->verbose >= 1) {
    printf(" -> vector field: m = %g eV, Omega_vf = %.6g, %s geometry\n", self->m_eV, self->Omega0,
           self->geometry == VFDM_FRW ? "frw (no metric shear)" : "Bianchi I");
    printf("    starts oscillating (m a = aH) at a_osc = %.6e (z = %.6g), k_J,osc = a_osc sqrt(m H_osc) = "
           "%.6g 1/Mpc\n",
           self->a_osc, 1. / self->a_osc - 1., self->k_J_osc);
    if (self->geometry == VFDM_BIANCHI)
      printf("    shear abundance Omega_sigma = sigma_A^2/(4 (aH)^2) = %.6e at a = %g (BBN)\n",
             self->Omega_sigma_bbn, FIELD_A_BBN);
    if (self->frozen.n > 0)
      printf("    no frozen longitudinal mode at a_* = %.4e%s\n", exp(self->frozen.loga_star),
             self->frozen.loga_star < log(self->frozen.a_star) - 1e-12 ? " (where y = 2m/H reaches the field's last start, before vf_frozen_mode_epoch)" : "");
    else if (self->geometry == VFDM_BIANCHI)
      printf("    frozen longitudinal mode: none at each mode's start (vf_frozen_mode_epoch = start)\n");
  }
  return VF_OK;
}

/* ---- perturbations (Sec. III) --------------------------------------------------------------- */

/* The four variables of eq. second_change_of_variables: longitudinal (L) and transverse (T)
 * polarisations of delta A relative to k. */
enum { VFDM_DELTA_L0, VFDM_DELTA_L1, VFDM_DELTA_T0, VFDM_DELTA_T1, VFDM_N_PT_VARS };
/* The state holds u_L0 = delta_L0 + 4 eta (4 kappa + y)/y and u_T0 = delta_T0 + 2 eta in place of
 * delta_L0 and delta_T0 (same indices). Outside the horizon delta_L0 -> -4 eta (1 + 4 kappa/y) and
 * delta_T0 -> -2 eta, and the fluid variables (eq. delta_rho and after) are differences of these
 * O(eta) to O(eta kappa/y) terms, cancelling to O((k tau)^2 eta): the integration error of delta_L0,
 * relative to itself, became a much larger relative error of delta rho_A, theta_A and the shear,
 * fed into h', eta' and the neutrino shear. In u_L0, u_T0 the eta terms cancel analytically
 * (vfdm_pt_fluid, vfdm_pt_derivs): u_L0 and u_T0 have no O(eta) part, and the fluid variables
 * they make are O((k tau)^2 eta) term by term. */
enum { VFDM_U_L0 = VFDM_DELTA_L0, VFDM_U_T0 = VFDM_DELTA_T0 };
static const char *const vfdm_pt_var_names[VFDM_N_PT_VARS] = {"delta0L_vf+4eta(1+4kappa/y)", "delta1L_vf",
                                                               "delta0T_vf+2eta", "delta1T_vf"};

/* The background of the field as the perturbation equations use it, at the mode's time. */
struct vfdm_pt_background {
  double rho;                    /* rho_A */
  double sin_t, cos_t, one_m_cos; /* sin(theta), cos(theta), 1 - cos(theta) through eq. stiff_trig */
  double y;                      /* 2 m a / H_conf */
  double kappa;                  /* k^2 / (2 m a H_conf) */
  double four_kappa_y;           /* 4 kappa + y */
  double cos2_g, sin2_g;         /* cos^2(gamma_k), sin^2(gamma_k) */
  double D_over_y;               /* (4 kappa + y) / y */
  double sigma_A_plus;           /* sigma_A + 2 a rho_A sin(theta) / m (from Sigma_A), 1/Mpc */
};

static void vfdm_pt_background_now(const struct pt_mode *m, int is, struct vfdm_pt_background *b) {
  const struct vfdm *self = m->ba->data[is];
  const double *var = m->bg.var + m->ba->var_offset[is];
  double ma = self->m * m->bg.a;
  b->rho = m->bg.rho[is];
  field_trig_cut_1mc(var[VFDM_THETA], self->theta_cutoff, &b->sin_t, &b->cos_t, &b->one_m_cos);
  b->y = 2. * ma / m->bg.conf_H;
  b->kappa = m->k2 / (2. * ma * m->bg.conf_H); /* from the full H_conf, shear included (not integrated: top of file) */
  b->four_kappa_y = 4. * b->kappa + b->y;
  b->D_over_y = 1. + 4. * b->kappa / b->y;
  b->cos2_g = m->cos_gamma * m->cos_gamma;
  b->sin2_g = 1. - b->cos2_g;
  double g, g_theta;
  vfdm_shear_switch(self, var[VFDM_THETA], &g, &g_theta);
  b->sigma_A_plus = var[VFDM_SIGMA_RES] + (g < 1. ? 2. * m->bg.a * b->rho * b->sin_t * (1. - g) / self->m : 0.);
}

_Static_assert(sizeof(struct vfdm_pt_background) <= PT_SPECIES_BG * sizeof(double), "PT_SPECIES_BG too small");

/* species_pt.at_time: the above, once per time of the mode */
static void vfdm_pt_at_time(const struct pt_mode *m, int is, double *bg) {
  struct vfdm_pt_background b;
  vfdm_pt_background_now(m, is, &b);
  memcpy(bg, &b, sizeof b);
}

/* the field's background at the mode's time, as at_time left it */
static void vfdm_pt_background_at(const struct pt_mode *m, int is, struct vfdm_pt_background *b) {
  memcpy(b, m->species_bg[is], sizeof *b);
}

static int vfdm_pt_n_vars(const struct pt_precision *pr) {
  (void)pr;
  return VFDM_N_PT_VARS;
}

static void vfdm_pt_var_name(const struct pt_precision *pr, int i, char *buf, size_t size) {
  (void)pr;
  snprintf(buf, size, "%s", i >= 0 && i < VFDM_N_PT_VARS ? vfdm_pt_var_names[i] : "?");
}

/* 1 when the quasi-static approximation is on (species_pt.approx_time below) */
static int vfdm_pt_is_quasi_static(const struct pt_mode *m, int is) {
  return (m->ap.species >> is) & 1u;
}

static void vfdm_pt_attractor(double kappa, double y, double alpha_R, double kt2, double eta, double *v);

/* The quasi-static approximation. Past the cut-off sin(theta) = cos(theta) = 0 and eqs.
 * eq_mov_delta0_L ... eq_mov_delta1_T are two driven oscillators of frequency w = kappa H_conf
 * = k^2 / (2 m a) (d/dtau, r = 4 kappa / (4 kappa + y), s_L = h' + 8 eta', s_T = h' + 4 eta'):
 *   z_L = (delta_L0, delta_L1)' = w M z_L + (-s_L/2, 0), M = [[-r, -1], [1, -r]],
 *   delta_T0' = -w delta_T1 - s_T/2,  delta_T1' = w delta_T0.
 * When w is much larger than the rates at which w, r and the sources change, the solution is the
 * driven one (free oscillations, whose gravity averages out, are dropped), found by iterating
 * z = (w M)^-1 (z' - b) from z' = 0 once; with w' = -H_conf w (w ~ 1/a), (s/w)' = (s' + H_conf s)/w,
 * r taken constant over 1/w, and M^-1 = [[-r, 1], [-1, -r]] / (1 + r^2):
 *   delta_L0 = -r s_L / (2 w (1+r^2)) - (1-r^2) g_L / (2 w^2 (1+r^2)^2),
 *   delta_L1 = -s_L / (2 w (1+r^2)) + 2 r g_L / (2 w^2 (1+r^2)^2),
 *   delta_T0 = -g_T / (2 w^2),  delta_T1 = -s_T / (2 w),   g = s' + H_conf s, s' ~ h''.
 * (eta'' is O((H_conf/k)^2) of h'' for these sub-horizon modes.) The 1/w^2 terms are the
 * hydrostatic equilibrium, delta ~ -Phi / c_s^2 for the non-relativistic modes: they carry the
 * density; the 1/w terms put the field at rest in the Newtonian gauge, theta_A = -k^2 alpha. The
 * gravity of the field is O(1/kappa^2) of the total. The variables are frozen and these values
 * used instead (they need the metric: the driver's second pass). */
static void vfdm_pt_quasi_static(const struct pt_mode *m, const struct vfdm_pt_background *b, double *v) {
  double H = m->bg.conf_H, w = b->kappa * H, r = 4. * b->kappa / b->four_kappa_y, q = 1. + r * r;
  double src_L = m->mt.h_prime + 8. * m->mt.eta_prime, src_T = m->mt.h_prime + 4. * m->mt.eta_prime;
  double g_L = m->mt.h_prime_prime + H * src_L, g_T = m->mt.h_prime_prime + H * src_T;
  v[VFDM_DELTA_L0] = -r * src_L / (2. * w * q) - (1. - r * r) * g_L / (2. * w * w * q * q);
  v[VFDM_DELTA_L1] = -src_L / (2. * w * q) + 2. * r * g_L / (2. * w * w * q * q);
  v[VFDM_DELTA_T0] = -g_T / (2. * w * w);
  v[VFDM_DELTA_T1] = -src_T / (2. * w);
}

/* The four variables now in the state's form (u_L0, delta_L1, u_T0, delta_T1): the state, or the
 * quasi-static values */
static const double *vfdm_pt_vars(const struct pt_mode *m, int is, const struct vfdm_pt_background *b,
                                  const double *v, double *buf) {
  if (vfdm_pt_is_quasi_static(m, is)) {
    vfdm_pt_quasi_static(m, b, buf);
    buf[VFDM_U_L0] += 4. * m->mt.eta * b->D_over_y;
    buf[VFDM_U_T0] += 2. * m->mt.eta;
  } else {
    return v;
  }
  return buf;
}

/* The paper's four variables from the state's form */
static void vfdm_pt_paper_vars(const struct pt_mode *m, const struct vfdm_pt_background *b, const double *u,
                               double *v) {
  v[VFDM_DELTA_L0] = u[VFDM_U_L0] - 4. * m->mt.eta * b->D_over_y;
  v[VFDM_DELTA_L1] = u[VFDM_DELTA_L1];
  v[VFDM_DELTA_T0] = u[VFDM_U_T0] - 2. * m->mt.eta;
  v[VFDM_DELTA_T1] = u[VFDM_DELTA_T1];
}

static double vfdm_pt_approx_time(const struct pt_mode *m, int is) {
  const struct vfdm *self = m->ba->data[is];
  double kappa_today = m->k2 / (2. * self->m * m->ba->H0); /* a H_conf = H0 at a = 1 */
  return kappa_today >= VFDM_QSA_KAPPA_MIN ? fmax(self->tau_past_cutoff, m->tau) : HUGE_VAL;
}

extern const struct species_type species_vfdm;

/* the quasi-static values follow the metric */
static int vfdm_pt_fluid_uses_metric(const struct pt_mode *m, int is) {
  return vfdm_pt_is_quasi_static(m, is);
}

static void vfdm_pt_active(const struct pt_mode *m, int *is_active) {
  int on = 1; /* `active` is not told the species' index: the run has at most one vector field */
  for (int s = 0; s < m->ba->n_species; s++)
    if (m->ba->type[s] == &species_vfdm && vfdm_pt_is_quasi_static(m, s)) on = 0;
  for (int i = 0; i < VFDM_N_PT_VARS; i++) is_active[i] = on;
}

static int vfdm_pt_can_start(const struct pt_mode *m, int is) {
  const struct vfdm *self = m->ba->data[is];
  double y = 2. * self->m * m->bg.a / m->bg.conf_H, k_over_aH = m->k / m->bg.conf_H;
  if (self->geometry == VFDM_FRW) return y <= VFDM_FRW_Y_START && k_over_aH <= VFDM_FRW_K_OVER_AH_START;
  return y <= FIELD_Y_START_MAX && k_over_aH <= self->start_k_over_aH;
}

/* The attractor of eqs. eq_mov_delta0_L ... eq_mov_delta1_T far outside the horizon in the
 * radiation era, as a power series in y at fixed kappa (kappa = k^2/(2 m a H_conf) is constant
 * there, y ∝ a^2, kappa y = (k tau)^2), per unit eta_0, through y^4 (relative error ~ (k tau)^10 and
 * y^5). Derivation (sympy, summarised): theta = y - y^3/30 solves theta' = sin(theta) + y;
 * h = (eta_0/2)(k tau)^2, eta = eta_0 (1 - (alpha_R/2)(k tau)^2) (MB95 eq. 96) give the sources
 * h' + 8 eta' = eta_0 kappa y (1 - 8 alpha_R), h' + 4 eta' = eta_0 kappa y (1 - 4 alpha_R) (d/dN);
 * the four equations, multiplied by 4 kappa + y, are matched power by power in y. The series has
 * two free constants, the y^-1 term of delta_L0 (4 kappa d_L) and the y^0 term of delta_T0 (d_T),
 * fixed by delta_A = O(k^2 tau^2): d_L = -4 eta_0, d_T = -2 eta_0 (Sec. III.C). The two other
 * solutions, delta_L1 ∝ a (with delta_L0 = -(2 kappa/3) delta_L1) and delta_T1 ∝ a, are not power
 * series in y: the series has no part along them. The first one grows like a relative to the
 * attractor in delta_A (delta rho_A / rho_A = cos^2 gamma_k (y/3) delta_L1 ∝ a^3), so whatever a
 * start puts along it is amplified until horizon entry.
 * The paper's eqs. cond_ini_L0 ... cond_ini_T1 are its first terms, except three coefficients
 * that do not solve the paper's own outside-horizon system: cond_ini_L1 has + 24 kappa^2 y eta_0
 * where the series has no y^1 term (that alone puts 1.5 (k tau)^2 of delta_L1 along the growing
 * solution), cond_ini_L0 has -10 kappa^3 y eta_0 for + 2 kappa^3 y eta_0, cond_ini_T0 has kappa y eta_0
 * for (1 + 4 alpha_R) kappa y eta_0 / 2. The series gives, at gamma_k = 0 ... pi/2,
 * delta_A = [(1 + 3 cos^2 gamma_k)/2 + alpha_R (1 - 3 cos^2 gamma_k)] (k tau)^2 eta_0 (synchronous
 * gauge), not delta_gamma = -(k tau)^2 eta_0 / 3: the paper's "delta_A = delta_gamma at leading
 * order" holds for the zeroth order (both vanish) and in the Newtonian gauge.
 * Returned in the state's form for the mode's eta = eta_0 (1 - (alpha_R/2) (k tau)^2): the terms
 * -16 kappa/y - 4 of delta_L0 and -2 of delta_T0 cancel against 4 eta (1 + 4 kappa/y) and 2 eta,
 * which leaves -2 alpha_R (k tau)^2 (1 + 4 kappa/y) and -alpha_R (k tau)^2. */
static void vfdm_pt_attractor(double kappa, double y, double alpha_R, double kt2, double eta, double *v) {
  const double k = kappa, k2 = k * k, k4 = k2 * k2, a = alpha_R, eta_0 = eta / (1. - 0.5 * a * kt2);
  v[VFDM_U_L0] = -8. * k2 - 2. * a * kt2 * (1. + 4. * k / y) +
                     y * (2. * k * (k2 + 3.) +
                          y * (-k2 * (4. * a + k2 - 1.) / 9. +
                               y * (k * (8. * a * k2 + 400. * a + 2. * k4 - 181. * k2 - 658.) / 720. -
                                    y * k2 * (16. * a * k2 - 6744. * a + 4. * k4 - 1672. * k2 + 2235.) / 100800.)));
  v[VFDM_DELTA_L1] = 16. * k + y * y * (k * (40. * a - 20. * k2 - 73.) / 30. +
                                        y * (2. * k2 * (4. * a + k2 - 1.) / 45. -
                                             y * k * (8. * a * k2 + 352. * a + 2. * k4 - 157. * k2 - 580.) / 1680.));
  v[VFDM_U_T0] = -a * kt2 + y * (k * (4. * a + 1.) / 2. +
                                y * (-k2 * (4. * a + 1.) / 24. +
                                     y * (k * (4. * a * k2 - 200. * a + k2 - 38.) / 720. -
                                          y * k2 * (4. * a * k2 - 1016. * a + k2 - 242.) / 40320.)));
  v[VFDM_DELTA_T1] = y * y * (-k * (4. * a + 1.) / 6. +
                              y * (k2 * (4. * a + 1.) / 60. - y * k * (4. * a * k2 - 176. * a + k2 - 32.) / 1680.));
  for (int i = 0; i < VFDM_N_PT_VARS; i++) v[i] *= eta_0;
}

/* alpha_R of MB95 eq. 96, eta = eta_0 (1 - (alpha_R/2) k^2 tau^2), for the neutrino fraction fn */
static double vfdm_alpha_R(double fn) {
  return (5. + 4. * fn) / (6. * (15. + 4. * fn));
}

/* The field's variables start on the radiation-era attractor series v (state form, for this eta), which
 * has no frozen mode now: moved to the solution with none at a_* (vfdm_frozen_start). */
static int vfdm_pt_frozen_start(const struct pt_mode *m, int is, const struct vfdm_pt_background *b, double eta,
                                double *v, vf_err *err) {
  const struct vfdm *self = m->ba->data[is];
  double theta = m->bg.var[m->ba->var_offset[is] + VFDM_THETA], d_L0, d_L1;
  VF_TRY(err, vfdm_frozen_start(&self->frozen, log(m->bg.a), b->kappa, b->y, theta,
                                v[VFDM_U_L0] - 4. * eta * b->D_over_y, &d_L0, &d_L1, err));
  v[VFDM_DELTA_L1] += d_L1;
  v[VFDM_U_L0] += d_L0;
  return VF_OK;
}

/* Adiabatic initial conditions (Sec. III.C): the attractor above, with eta_0 from the eta of the
 * adiabatic start, and no frozen mode at a_*. */
static int vfdm_pt_initial(const struct pt_mode *m, int is, const struct pt_adiabatic *ic, double *v,
                           vf_err *err) {
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double kt = m->k * m->tau;
  vfdm_pt_attractor(b.kappa, b.y, vfdm_alpha_R(ic->frac_nu), kt * kt, ic->eta, v);
  return vfdm_pt_frozen_start(m, is, &b, ic->eta, v, err);
}

/* species_pt.epoch_derivative: the attractor series (as vfdm_pt_initial) gives X; the field's variables become
 * d/d ln a_* of their start, the frozen mode (vfdm_frozen_start_derivative), with eta = 0 */
static int vfdm_pt_epoch_derivative(const struct pt_mode *m, int is, const struct pt_adiabatic *ic, double *v,
                                    vf_err *err) {
  const struct vfdm *self = m->ba->data[is];
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double kt = m->k * m->tau, d_L0, d_L1, theta = m->bg.var[m->ba->var_offset[is] + VFDM_THETA];
  vfdm_pt_attractor(b.kappa, b.y, vfdm_alpha_R(ic->frac_nu), kt * kt, ic->eta, v);
  VF_TRY(err, vfdm_frozen_start_derivative(&self->frozen, log(m->bg.a), b.kappa, b.y, theta,
                                           v[VFDM_U_L0] - 4. * ic->eta * b.D_over_y, &d_L0, &d_L1, err));
  for (int i = 0; i < VFDM_N_PT_VARS; i++) v[i] = 0.;
  v[VFDM_DELTA_L1] = d_L1;
  v[VFDM_U_L0] = d_L0;
  return VF_OK;
}

/* species_pt.iso_initial: the frozen mode G with Z = a / a_osc (unit S, vfdm_iso.h) in delta_L1 and delta_L0 (the
 * state's u_L0 = delta_L0 + 4 eta D/y, eta = 0) */
static int vfdm_pt_iso_initial(const struct pt_mode *m, int is, double *v, vf_err *err) {
  const struct vfdm *self = m->ba->data[is];
  VF_CHECK(err, self->iso.on, "vector field: its isocurvature mode was not asked for (ic)");
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double d_L0, d_L1, theta = m->bg.var[m->ba->var_offset[is] + VFDM_THETA];
  vfdm_iso_unit_state(m->bg.a / self->a_osc, b.kappa, b.y, theta, &d_L0, &d_L1);
  v[VFDM_DELTA_L1] = d_L1;
  v[VFDM_U_L0] = d_L0;
  return VF_OK;
}

/* species_pt.iso_weights: S(k)/R(k) split by c_ad_vfi with the adiabatic mode (vfdm_iso.h) */
static void vfdm_pt_iso_weights(const struct background *ba, int is, double k, int with_adiabatic, double *correlated,
                                double *uncorrelated) {
  const struct vfdm *self = ba->data[is];
  vfdm_iso_weights(&self->iso, k, with_adiabatic, correlated, uncorrelated);
}

/* (rho_A + P_A) theta_A / (rho_A aH kappa) without its eta terms, from the state's form u */
static double vfdm_pt_theta_regular(const struct vfdm_pt_background *b, const double *u) {
  double S = b->sin_t, C = b->cos_t;
  return b->cos2_g / b->four_kappa_y * b->y * (-S * u[VFDM_U_L0] + b->one_m_cos * u[VFDM_DELTA_L1]) +
         b->sin2_g * (S * u[VFDM_U_T0] + (1. + C) * u[VFDM_DELTA_T1]);
}

/* Fluid variables, eq. delta_rho and the three equations after it. */
static void vfdm_pt_fluid(const struct pt_mode *m, int is, const double *state, struct pt_fluid *out) {
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double buf[VFDM_N_PT_VARS];
  const double *u = vfdm_pt_vars(m, is, &b, state, buf);
  const double uL0 = u[VFDM_U_L0], L1 = u[VFDM_DELTA_L1], uT0 = u[VFDM_U_T0], T1 = u[VFDM_DELTA_T1];
  const double k = b.kappa, y = b.y, S = b.sin_t, C = b.cos_t, omc = b.one_m_cos, D = b.four_kappa_y;
  const double eta = m->mt.eta, L = b.cos2_g / D;
  /* With delta_L0 = u_L0 - 4 eta D/y, delta_T0 = u_T0 - 2 eta (D = 4 kappa + y) the eta terms of eq.
   * delta_rho, of delta P_A and of the shear are -W, W and (4/3) W, W = 8 kappa (1 - cos) eta cos^2
   * gamma_k / y: their sin^2 gamma_k parts cancel, and e.g. 4 - 4 (2 kappa (1 - cos) + y)/y
   * = -8 kappa (1 - cos)/y. Those of theta_A are 2 (3 cos^2 gamma_k - 1) sin eta times rho_A aH kappa. */
  const double W = 8. * k * omc * eta * b.cos2_g / y;
  /* eq. delta_rho */
  out->delta_rho = b.rho * (L * ((2. * k * omc + y) * uL0 + 2. * S * k * L1) - W + b.sin2_g * uT0);
  /* delta P_A */
  out->delta_p = b.rho / 3. * (L * (((2. * k + y) * C - 2. * k) * uL0 - S * (2. * k + y) * L1) + W +
                               b.sin2_g * (C * uT0 - S * T1));
  /* (rho_A + P_A) theta_A */
  out->rho_plus_p_theta = b.rho * m->bg.conf_H * k * (vfdm_pt_theta_regular(&b, u) + 2. * (3. * b.cos2_g - 1.) * S * eta);
  /* (rho_A + P_A) delta Sigma_A,par */
  out->rho_plus_p_shear = 4. / 3. * b.rho * (L * ((-2. * k * omc + C * y) * uL0 - S * (2. * k + y) * L1) + W) +
                          2. / 3. * b.rho * b.sin2_g * (-C * uT0 + S * T1);
}

/* species_pt.gw_source: the source of the + polarisation (doc/vfdm-gravitational-waves.md, derived at
 * first order in the perturbations and in sigma/H, the algebra checked by test/test_vfdm_gw.c). H, the
 * whole eps+ component of h_ij (the paper's ansatz puts -2 sigma_+ eta / H_conf there; eps+ = e1 e1 - e2 e2,
 * e1 = (cos g k - A)/sin g), obeys H'' + 2 H_conf H' + k^2 H = S with
 *   S = -(3/4) sin^2 g sigma_A h' - 6 a^2 sin^2 g rho_A (cos(theta) u_T0 - sin(theta) delta_T1):
 * the shear times the expansion perturbation, and the field's transverse stress in the plane (k, A).
 * Not included (second order for sourced waves): the shear's and the field's couplings to H itself. The
 * variables in the regime's form (quasi-static late, where sin and cos are 0). Outside the horizon with the
 * field as all the dark matter the two terms cancel to 13 % and the result is not reliable there
 * (vfdm_gw_note). */
static double vfdm_pt_gw_source(const struct pt_mode *m, int is, const double *state) {
  const struct vfdm *self = m->ba->data[is];
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double buf[VFDM_N_PT_VARS];
  const double *u = vfdm_pt_vars(m, is, &b, state, buf);
  double sigma_A = vfdm_sigma_A(self, m->bg.a, m->bg.var + m->ba->var_offset[is]);
  return -0.75 * b.sin2_g * sigma_A * m->mt.h_prime -
         6. * m->bg.a * m->bg.a * b.sin2_g * b.rho * (b.cos_t * u[VFDM_U_T0] - b.sin_t * u[VFDM_DELTA_T1]);
}

/* species_pt.gw_source_smooth_from: past the cut-off of eq. stiff_trig the field's term is gone and the
 * shear term follows the expansion */
static double vfdm_pt_gw_smooth_from(const struct background *ba, int is) {
  return ((const struct vfdm *)ba->data[is])->tau_past_cutoff;
}

/* species_pt.gw_source_frequency: theta' = conf_H (sin theta + y) (eq. background_system_of_eqs) until the
 * cut-off, whose source (both terms) oscillates with theta */
static double vfdm_pt_gw_frequency(const struct pt_mode *m, int is) {
  const struct vfdm *self = m->ba->data[is];
  if (m->tau >= self->tau_past_cutoff) return 0.;
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  return fabs(m->bg.conf_H * (b.sin_t + b.y));
}

/* eqs. eq_mov_delta0_L ... eq_mov_delta1_T, in N = ln a there; d/dtau = H_conf d/dN, and the
 * metric sources h' + 8 eta', h' + 4 eta' are d/dtau already. */
static int vfdm_pt_derivs(const struct pt_mode *m, int is, const double *u, double *du, vf_err *err) {
  (void)err;
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double v[VFDM_N_PT_VARS], dv[VFDM_N_PT_VARS];
  vfdm_pt_paper_vars(m, &b, u, v);
  const double L0 = v[VFDM_DELTA_L0], L1 = v[VFDM_DELTA_L1], T0 = v[VFDM_DELTA_T0], T1 = v[VFDM_DELTA_T1];
  const double k = b.kappa, S = b.sin_t, C = b.cos_t, omc = b.one_m_cos, D = b.four_kappa_y, H = m->bg.conf_H;
  const double src_L = m->mt.h_prime + 8. * m->mt.eta_prime, src_T = m->mt.h_prime + 4. * m->mt.eta_prime;
  const double eta = m->mt.eta;
  /* eq. eq_mov_delta0_L for u_L0 = delta_L0 + 4 eta D/y, (D/y)' = -8 conf_H kappa/y: the eta terms of
   * the first term and of (4 eta D/y)' add up to 4 conf_H kappa eta (sin D - 4 (1 - cos))/y */
  du[VFDM_U_L0] = H * (-k * (S + 4. * (1. + C) / D) * u[VFDM_U_L0] + (S - k * (1. + C - 4. * S / D)) * L1) +
                  4. * H * k * eta * (S * D - 4. * omc) / b.y - 0.5 * omc * src_L + 4. * m->mt.eta_prime * b.D_over_y;
  /* eq. eq_mov_delta1_L */
  dv[VFDM_DELTA_L1] = H * (k * (omc + 4. * S / D) * L0 + (C + k * (S - 4. * omc / D)) * L1) - 0.5 * S * src_L;
  /* eq. eq_mov_delta0_T */
  dv[VFDM_DELTA_T0] = H * (-k * S * T0 + (S - k * (1. + C)) * T1) - 0.5 * (1. + C) * src_T;
  /* eq. eq_mov_delta1_T */
  dv[VFDM_DELTA_T1] = H * (k * omc * T0 + (C + k * S) * T1) + 0.5 * S * src_T;
  du[VFDM_DELTA_L1] = dv[VFDM_DELTA_L1];
  du[VFDM_U_T0] = dv[VFDM_DELTA_T0] + 2. * m->mt.eta_prime;
  du[VFDM_DELTA_T1] = dv[VFDM_DELTA_T1];
  return VF_OK;
}

/* The field's terms of eq. einstein_0i_synch, eta' = (3/2) sigma_par eta + (3/2) a^2 (rho_A + P_A)
 * theta_A / k^2 + ..., sigma_par = (3/2)(cos^2 gamma_k - 1/3) sigma_A. With (3/2) a^2 rho_A aH kappa / k^2
 * = (3/4) a rho_A / m, the eta terms of theta_A (vfdm_pt_fluid) are (9/4)(cos^2 gamma_k - 1/3)
 * (2 a rho_A sin / m) eta; with the shear term they make (9/4)(cos^2 gamma_k - 1/3) (sigma_A + 2 a rho_A sin
 * / m) eta, exactly 0 until 0.8 theta_0 (the background's Sigma_A; frw has no shear term). */
static double vfdm_pt_eta_prime(const struct pt_mode *m, int is, const double *state) {
  const struct vfdm *self = m->ba->data[is];
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double buf[VFDM_N_PT_VARS];
  const double *u = vfdm_pt_vars(m, is, &b, state, buf);
  double a_rho_over_m = m->bg.a * b.rho / self->m, c2 = b.cos2_g - 1. / 3.;
  double eta_terms = self->geometry == VFDM_FRW ? 4.5 * c2 * a_rho_over_m * b.sin_t * m->mt.eta
                                                : 2.25 * c2 * b.sigma_A_plus * m->mt.eta;
  return 0.75 * a_rho_over_m * vfdm_pt_theta_regular(&b, u) + eta_terms;
}

/* delta_A, theta_A, delta P_A / rho_A and the shear sigma_A of the fluid (synchronous gauge) */
static void vfdm_pt_fluid_contrasts(const struct pt_mode *m, int is, const double *v, double *delta,
                                    double *theta, double *delta_p_over_rho, double *shear) {
  struct pt_fluid f;
  vfdm_pt_fluid(m, is, v, &f);
  double rho = m->bg.rho[is], rho_plus_p = rho + vfdm_w(m->ba->data[is], m->bg.var[m->ba->var_offset[is] + VFDM_THETA]) * rho;
  *delta = f.delta_rho / rho;
  *theta = f.rho_plus_p_theta / rho_plus_p;
  *delta_p_over_rho = f.delta_p / rho;
  *shear = f.rho_plus_p_shear / rho_plus_p;
}

static void vfdm_pt_transfer(const struct pt_mode *m, int is, const double *v, double *delta, double *theta) {
  double delta_p, shear;
  vfdm_pt_fluid_contrasts(m, is, v, delta, theta, &delta_p, &shear);
}

enum { VP_DELTA, VP_THETA, VP_DELTA_P, VP_SHEAR, VP_FIELD, VP_N = VP_FIELD + VFDM_N_PT_VARS };
static const char *const vfdm_pt_column_names[VP_N] = {"delta_vf",   "theta_vf",   "delta_p_vf", "shear_vf",
                                                       "delta0L_vf", "delta1L_vf", "delta0T_vf", "delta1T_vf"};

static int vfdm_pt_n_columns(void) {
  return VP_N;
}

static const char *vfdm_pt_column_name(int i) {
  return vfdm_pt_column_names[i];
}

/* delta and theta in the Newtonian gauge like the other species' columns (delta_N = delta
 * - 3 (1 + w) H_conf alpha, theta_N = theta + k^2 alpha); delta_p_vf = delta P_A / rho_A and
 * shear_vf in the synchronous gauge; the paper's four field variables. */
static void vfdm_pt_columns(const struct pt_mode *m, int is, const double *v, double *out) {
  double delta, theta, delta_p, shear;
  vfdm_pt_fluid_contrasts(m, is, v, &delta, &theta, &delta_p, &shear);
  double w = m->bg.p[is] / m->bg.rho[is], alpha = m->mt.k2_alpha / m->k2;
  out[VP_DELTA] = delta - 3. * (1. + w) * m->bg.conf_H * alpha;
  out[VP_THETA] = theta + m->mt.k2_alpha;
  out[VP_DELTA_P] = delta_p;
  out[VP_SHEAR] = shear;
  struct vfdm_pt_background b;
  vfdm_pt_background_at(m, is, &b);
  double buf[VFDM_N_PT_VARS];
  vfdm_pt_paper_vars(m, &b, vfdm_pt_vars(m, is, &b, v, buf), out + VP_FIELD);
}

/* denser modes around the Jeans scale (field_jeans_modes_per_decade) */
static double vfdm_pt_k_density(const struct background *ba, int is, double k) {
  return field_jeans_modes_per_decade(k, ((const struct vfdm *)ba->data[is])->k_J_osc, FIELD_CUTOFF_MODES_PER_DECADE_VFDM);
}

static const struct species_pt vfdm_pt = {
    .n_vars = vfdm_pt_n_vars,
    .var_name = vfdm_pt_var_name,
    .active = vfdm_pt_active,
    .initial = vfdm_pt_initial,
    .fluid = vfdm_pt_fluid,
    .fluid_uses_metric = vfdm_pt_fluid_uses_metric,
    .derivs = vfdm_pt_derivs,
    .delta_theta = vfdm_pt_transfer,
    .has_theta = 1,
    .n_columns = vfdm_pt_n_columns,
    .column_name = vfdm_pt_column_name,
    .columns = vfdm_pt_columns,
    .eta_prime = vfdm_pt_eta_prime,
    .can_start = vfdm_pt_can_start,
    .k_density = vfdm_pt_k_density,
    .at_time = vfdm_pt_at_time,
    .approx_time = vfdm_pt_approx_time,
    .iso_name = "vfi",
    .iso_initial = vfdm_pt_iso_initial,
    .iso_weights = vfdm_pt_iso_weights,
    .epoch_derivative = vfdm_pt_epoch_derivative,
    .gw_source = vfdm_pt_gw_source,
    .gw_source_smooth_from = vfdm_pt_gw_smooth_from,
    .gw_source_frequency = vfdm_pt_gw_frequency,
};

/* ---- queries ------------------------------------------------------------------------------- */

static const double *vfdm_mode_angles(const void *data, int *n) {
  const struct vfdm *self = data;
  *n = self->n_gamma;
  return self->gamma_k;
}

static double vfdm_a_osc(const void *data) { return ((const struct vfdm *)data)->a_osc; }

int vfdm_frozen_query(const struct background *ba, double loga, double *beta, double *gain, vf_err *err) {
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s] == &species_vfdm) return vfdm_frozen_at(&((const struct vfdm *)ba->data[s])->frozen, loga, beta, gain, err);
  VF_FAIL(err, "no vector field in this run");
}

const struct species_type species_vfdm = {
    .name = "vf",
    .metric_shear = vfdm_metric_shear,
    .data_size = sizeof(struct vfdm),
    .read = vfdm_read,
    .kind = SPECIES_MATTER,
    .n_bg_vars = vfdm_n_bg_vars,
    .bg_init = vfdm_bg_init,
    .bg_rho_p = vfdm_bg_rho_p,
    .bg_derivs = vfdm_bg_derivs,
    .shoot_get = vfdm_shoot_get,
    .shoot_set = vfdm_shoot_set,
    .shoot_residual = vfdm_shoot_residual,
    .n_bg_columns = vfdm_n_columns,
    .bg_column_name = vfdm_column_name,
    .bg_column_value = vfdm_column,
    .shoot_bracket = vfdm_shoot_bracket,
    .bg_column_value_at = vfdm_column_at,
    .bg_summary = vfdm_summary,
    .derived = vfdm_bbn_derived,
    .a_osc = vfdm_a_osc,
    .mode_angles = vfdm_mode_angles,
    .pt = &vfdm_pt,
};
