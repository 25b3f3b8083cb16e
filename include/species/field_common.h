/* What the two ultralight-field species (VFDM: source/species/species_vfdm.c, SFDM: source/species/species_sfdm.c)
 * share: the analytic cut-off of sin and cos (the paper's eq. stiff_trig), the reading of masses
 * and abundances with their class.VFDM / class.SFDM aliases, the first guess and the parameter
 * of the shooting for the initial abundance, and the oscillation scale found on the finished
 * background.
 *
 * Both fields integrate, in N = ln a, the angle theta of the paper's polar variables and the
 * logarithm of their density; y = 2m/H and the abundance are functions of those and of H (see
 * species_vfdm.c for why this is the paper's system, exactly). */
#ifndef VF_FIELD_COMMON_H
#define VF_FIELD_COMMON_H

#include "background.h"

#define FIELD_THETA_CUTOFF_DEFAULT 100. /* theta_0 of eq. stiff_trig */
#define FIELD_THETA_CUTOFF_MIN 10.      /* below this the cut-off acts before the field oscillates */
#define FIELD_MASS_MIN_EV 1e-28         /* the models are not valid for lighter fields (SPEC §3) */
#define FIELD_A_BBN 1e-8                /* scale factor at which the shear abundance is reported */
/* theta at the start must be << 1 (the early-time solution is an expansion in theta) */
#define FIELD_THETA_INI_MAX 1e-3

/* ---- eq. stiff_trig -------------------------------------------------------------------------- */

/* (1 - tanh(theta^2 - theta_0^2)) / 2, computed as 1 / (1 + exp(2 (theta^2 - theta_0^2))): the
 * same number without the cancellation of 1 - tanh, exactly 0 far beyond theta_0, 1 far before. */
double field_cutoff(double theta, double theta0);

/* d field_cutoff / d theta = -4 theta f (1 - f), without the cancellation of 1 - f (exactly 0 far
 * before theta_0, where 1 - f underflows). */
double field_cutoff_prime(double theta, double theta0);

/* sin(theta) and cos(theta) times field_cutoff (eq. stiff_trig). */
void field_trig_cut(double theta, double theta0, double *sin_cut, double *cos_cut);

/* The same and 1 - cos_cut without cancellation (it is ~theta^2/2 at the start, which the
 * perturbations of the fields need to full precision). */
void field_trig_cut_1mc(double theta, double theta0, double *sin_cut, double *cos_cut,
                        double *one_minus_cos_cut);

/* The perturbations of both fields start while y = 2m/H is at most this: their initial conditions
 * are expansions in theta ~ y << 1 (the field must not oscillate yet). */
#define FIELD_Y_START_MAX 1e-2

/* ---- input --------------------------------------------------------------------------------- */

/* The mass in eV from `key`, or from the first entry of the list `list_key` (class.VFDM's
 * vf_parameters, class.SFDM's scf_parameters; NULL for none). Both present is an error, as are
 * m <= 0 and m < FIELD_MASS_MIN_EV, naming file:line:key. *found = 0 when neither is present.
 * *n_ignored receives the number of further list entries (class.* shooting guesses). */
int field_read_mass(struct ini *ini, const char *key, const char *list_key, double *m_eV, int *found,
                    int *n_ignored, vf_err *err);

/* The abundance today from at most one of the n keys (both spellings of one quantity are an
 * error); is_reduced[i] = 1 when keys[i] is omega = Omega h^2. Negative is an error. *found = 0
 * and *Omega untouched when none is present. *which (may be NULL) receives the index of the key. */
int field_read_abundance(struct ini *ini, const struct background *ba, const char *const *keys,
                         const int *is_reduced, int n, double *Omega, int *found, int *which,
                         vf_err *err);

/* A field is in the run when it has both an abundance > 0 and a mass: returns 1 then, else 0. One
 * without the other is not an error but a note naming its line (stderr, at any verbosity): a mass
 * alone, or an abundance alone (class.SFDM's own explanatory.ini sets omega_vf with no vector-field
 * mass, a key class.SFDM does not read: its run has no vector field, and so has ours). field is
 * "vector" or "scalar"; abundance_names its abundance keys for the note; abundance_key the one read
 * (NULL when none); mass_key / list_key its two mass keys (m_vf, vf_parameters). */
int field_is_active(struct ini *ini, const char *field, const char *abundance_names, const char *abundance_key,
                    double Omega, int have_mass, const char *mass_key, const char *list_key);

/* class.VFDM / class.SFDM keys that only steer their own shooting (attractor_ic_*, *_tuning_index,
 * the guesses after the mass in *_parameters): accepted, ignored, a note on stderr at verbose > 0.
 * attractor_ic_* = no (explicit initial field values) is not supported and is an error.
 * n_ignored_list: the count field_read_mass returned for list_key. */
int field_ignore_shooting_keys(struct ini *ini, const struct background *ba, const char *code,
                               const char *attractor_key, const char *tuning_key,
                               const char *list_key, int n_ignored_list, vf_err *err);

/* ---- initial conditions and shooting ------------------------------------------------------- */

/* The shooting parameter is p = ln(rho_ini / rho_guess): the residual Omega_today/Omega - 1 is
 * then close to exp(p - p_root) - 1, monotonic. The initial densities the shooting finds are close
 * to half of the sudden-transition estimates of the species' bg_init (measured for Omega = 0.26,
 * 1e-28 <= m/eV <= 1e-18: e^p = 0.477 to 0.504 for VFDM, 0.25 to 0.48 for SFDM). */
#define FIELD_SHOOT_GUESS (-0.74)
/* Half widths of the first brackets [guess - w, guess + w]: they hold every root above, and the
 * vector field's is narrow so that no trial start has much more shear than the solution. */
#define FIELD_SHOOT_HALF_WIDTH_VFDM 0.25
#define FIELD_SHOOT_HALF_WIDTH_SFDM 0.75

/* Omega_r0: the sum of today's abundances of the species of kind SPECIES_RADIATION. */
double field_Omega_r0(const struct background *ba);

/* Sum of the densities, at N = loga, of the species without integrated variables (photons,
 * neutrinos, baryons, CDM, Λ): the whole radiation era when the field starts. */
double field_rho_analytic(const struct background *ba, double loga);

/* The start a_ini_over_a_today_default to suggest when a field has theta at a_ini = a above
 * FIELD_THETA_INI_MAX (radiation era). */
double field_a_ini_needed(double a, double theta);
/* Estimate of the scale factor at which H = m (m in 1/Mpc) in a radiation era,
 * a_osc = (Omega_r0^(1/2) H0 / m)^(1/2) (Sec. II.A.1). */
double field_a_osc_estimate(const struct background *ba, double m);

/* Omega_today / Omega_target - 1: the shooting's residual. */
double field_shoot_residual(double Omega_target, double Omega_today);

/* [FIELD_SHOOT_GUESS - half_width, FIELD_SHOOT_GUESS + half_width] */
int field_shoot_bracket(double half_width, double *param_lo, double *param_hi);

/* ---- after the background ------------------------------------------------------------------ */

/* a_osc: the scale factor where H = m (m a = conformal H), from the finished background table;
 * NAN when H stays above m until today. */
int field_find_a_osc(const struct background *ba, double m, double *a_osc, vf_err *err);

/* Modes per decade around the Jeans scale at oscillation, k_J,osc = a_osc sqrt(m H_osc), where
 * P(k)/P_LCDM falls from ~0.9 to ~0.1 (at 0.8 - 1.5 k_J,osc for both fields): 10 per decade
 * there leave 14 % errors, 40 leave 0.1 %. A bump FIELD_JEANS_MODES_PER_DECADE exp(-u^4),
 * u = ln(k / (FIELD_JEANS_CENTER k_J,osc)) / ln(FIELD_JEANS_WIDTH), ln(FIELD_JEANS_WIDTH_ABOVE) above
 * the centre; 0 when k_J,osc is NAN. Above the centre the peak below covers the fall of P/P_LCDM
 * to ~1e-3; further out the spectrum is a train of Jeans oscillations with zeros, which neither 40
 * nor 10 modes per decade resolve: P there changed by less than 1e-3 of itself (down to
 * P/P_LCDM = 1e-3, both fields at 1e-24 eV) when the bump's upper half, out to ~4 k_J,osc, was
 * narrowed to this, and SFDM took 8 % less time (these modes are the most expensive). */
#define FIELD_JEANS_MODES_PER_DECADE 40.
#define FIELD_JEANS_CENTER 1.2
#define FIELD_JEANS_WIDTH 3.
#define FIELD_JEANS_WIDTH_ABOVE 1.25
/* and a narrow peak of cutoff_modes_per_decade over the steepest part of the cut-off (P/P_LCDM
 * from ~0.5 to ~0.05, around 1.05 k_J,osc), where the interpolation between modes decides the
 * error. Measured at default precision against runs with high_precision.pre and 240 modes per
 * decade here, at seven masses from 1.5e-25 to 2e-22 eV, largest |dP/P| where P/P_LCDM >= 0.1
 * (k <= 10 h/Mpc), VFDM (gamma_k = 0, pi/2) / SFDM: 0.11 % / 0.10 % with 120 per decade, 0.17 % /
 * 0.13 % with 80, 1.1 % / 0.75 % with 60, 1.3 % / 0.88 % with 50; where P/P_LCDM >= 0.5 it is
 * 0.07 - 0.08 % for all. Each field takes the density its error budget allows (FIELD_CUTOFF_*). */
#define FIELD_CUTOFF_CENTER 1.05
#define FIELD_CUTOFF_WIDTH 1.4
/* VFDM: its P differs from class.VFDM's by up to ~3 % near P/P_LCDM = 0.1 at 1e-25 eV; SFDM: by
 * 0.45 % at most, and 60 per decade makes it 11 % faster than 80 */
#define FIELD_CUTOFF_MODES_PER_DECADE_VFDM 80.
#define FIELD_CUTOFF_MODES_PER_DECADE_SFDM 60.
double field_jeans_modes_per_decade(double k, double k_J_osc, double cutoff_modes_per_decade);

#endif
