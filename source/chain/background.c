/* Background stage: integrates the registered species, the conformal and proper times, the sound
 * horizon and the growth factor in N = ln a, tunes shooting species and closes the budget with Λ.
 * The table holds the integrated variables on a uniform N grid; everything else is recomputed
 * from the species at the interpolated point, so densities are exact functions of the variables. */
#include "background.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "constants.h"
#include "ode.h"
#include "root.h"
#include "spline.h"

/* Integrated variables besides the species' ones. */
enum { BI_TAU, BI_T, BI_RS, BI_D, BI_D_N, BI_N_FIXED };

int background_read_species(struct background *ba, struct ini *ini, vf_err *err) {
  ba->n_species = 0;
  ba->index_g = ba->index_b = ba->index_cdm = ba->index_ur = ba->index_lambda = -1;
  for (int i = 0; i < species_table_size; i++) {
    const struct species_type *type = species_table[i];
    void *data = vf_calloc(1, type->data_size, err);
    VF_CHECK(err, data != NULL, "cannot allocate the species '%s'", type->name);
    int active = 0;
    double Omega0 = 0;
    if (type->read(data, ini, ba, &active, &Omega0, err) != VF_OK) {
      free(data);
      vf_err_push(err, __FILE__, __LINE__, __func__);
      return VF_ERR;
    }
    if (!active) {
      free(data);
      continue;
    }
    if (ba->n_species == BG_MAX_SPECIES) {
      free(data);
      VF_FAIL(err, "more than %d species in one run", BG_MAX_SPECIES);
    }
    int s = ba->n_species++;
    ba->type[s] = type;
    ba->data[s] = data;
    ba->Omega0[s] = Omega0;
    if (strcmp(type->name, "g") == 0) ba->index_g = s;
    if (strcmp(type->name, "b") == 0) ba->index_b = s;
    if (strcmp(type->name, "cdm") == 0) ba->index_cdm = s;
    if (strcmp(type->name, "ur") == 0) ba->index_ur = s;
    if (strcmp(type->name, "lambda") == 0) ba->index_lambda = s;
  }
  ba->n_vars = 0;
  for (int s = 0; s < ba->n_species; s++) {
    ba->var_offset[s] = ba->n_vars;
    ba->n_vars += ba->type[s]->n_bg_vars(ba->data[s]);
  }
  VF_CHECK(err, ba->n_vars <= BG_MAX_VARS, "the species need %d background variables, more than %d", ba->n_vars,
           BG_MAX_VARS);
  return VF_OK;
}

int background_fills_budget(const struct background *ba, int s) {
  return ba->type[s]->fills_budget != NULL && ba->type[s]->fills_budget(ba->data[s]);
}

/* Densities and rates at N = loga from the species variables `var`. */
static int fill_point(const struct background *ba, double loga, const double *var, struct bg_point *pt,
                      vf_err *err) {
  pt->loga = loga;
  pt->a = exp(loga);
  pt->z = 1. / pt->a - 1.;
  pt->rho_tot = pt->p_tot = pt->rho_shear = pt->p_shear = 0;
  pt->rho_g = pt->rho_b = pt->rho_cdm = pt->rho_ur = pt->rho_lambda = 0;
  double rho_r = 0, rho_m = 0;
  for (int s = 0; s < ba->n_species; s++) {
    double rho, p, rho_shear, p_shear;
    ba->type[s]->bg_rho_p(ba->data[s], ba, loga, var + ba->var_offset[s], &rho, &p, &rho_shear, &p_shear);
    pt->rho[s] = rho;
    pt->p[s] = p;
    pt->rho_tot += rho;
    pt->p_tot += p;
    pt->rho_shear += rho_shear;
    pt->p_shear += p_shear;
    if (ba->type[s]->kind == SPECIES_RADIATION) rho_r += rho;
    if (ba->type[s]->kind == SPECIES_MATTER) rho_m += rho;
    if (ba->type[s]->kind == SPECIES_NONCOLD) { /* include/species/species.h: CLASS's split */
      rho_r += 3. * p;
      rho_m += rho - 3. * p;
    }
  }
  if (ba->index_g >= 0) pt->rho_g = pt->rho[ba->index_g];
  if (ba->index_b >= 0) pt->rho_b = pt->rho[ba->index_b];
  if (ba->index_cdm >= 0) pt->rho_cdm = pt->rho[ba->index_cdm];
  if (ba->index_ur >= 0) pt->rho_ur = pt->rho[ba->index_ur];
  if (ba->index_lambda >= 0) pt->rho_lambda = pt->rho[ba->index_lambda];
  /* eq. modified_friedmann, with CLASS's curvature term -K/a^2 */
  double H2 = pt->rho_tot + pt->rho_shear - ba->K / (pt->a * pt->a);
  VF_CHECK(err, H2 > 0 && isfinite(H2), "H^2 = %g is not positive at a = %g: the budget cannot close", H2, pt->a);
  pt->H = sqrt(H2);
  pt->conf_H = pt->a * pt->H;
  /* dH/dtau = -(3/2) a (rho + p) summed over everything in H^2 (the shear enters like a fluid), + K/a */
  pt->H_prime = -1.5 * pt->a * (pt->rho_tot + pt->p_tot + pt->rho_shear + pt->p_shear) + ba->K / pt->a;
  pt->conf_H_prime = pt->a * pt->a * H2 + pt->a * pt->H_prime;
  pt->Omega_r = rho_r / H2;
  pt->Omega_m = rho_m / H2;
  memcpy(pt->var, var, (size_t)ba->n_vars * sizeof(double));
  return VF_OK;
}

/* Sound speed of the photon-baryon fluid, c_s^2 = 1/(3(1+R)), R = 3 rho_b / (4 rho_g). */
static double sound_speed(const struct bg_point *pt) {
  if (pt->rho_g <= 0) return 0;
  double R = 0.75 * pt->rho_b / pt->rho_g;
  return 1. / sqrt(3. * (1. + R));
}

struct rhs_params {
  const struct background *ba;
};

static int background_rhs(double loga, const double *y, double *dy, void *params, vf_err *err) {
  const struct background *ba = ((struct rhs_params *)params)->ba;
  struct bg_point pt;
  VF_TRY(err, fill_point(ba, loga, y + BI_N_FIXED, &pt, err));
  dy[BI_TAU] = 1. / pt.conf_H;
  dy[BI_T] = 1. / pt.H;
  /* CLASS's curvature factor sqrt(1 - K r_s^2) (its "TBC" correction), kept for its theta_s */
  dy[BI_RS] = sound_speed(&pt) / pt.conf_H * sqrt(1. - ba->K * y[BI_RS] * y[BI_RS]);
  /* growth: D'' + aH D' = (3/2) a^2 rho_m D in conformal time, rewritten in N */
  double w_tot = (pt.p_tot + pt.p_shear) / (pt.rho_tot + pt.rho_shear);
  double dlnH_dN = ba->K == 0 ? -1.5 * (1. + w_tot) : pt.H_prime / (pt.a * pt.H * pt.H); /* the flat form rounds as before */
  dy[BI_D] = y[BI_D_N];
  dy[BI_D_N] = 1.5 * pt.Omega_m * y[BI_D] - (2. + dlnH_dN) * y[BI_D_N];
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->bg_derivs == NULL) continue;
    int o = ba->var_offset[s];
    VF_TRY(err, ba->type[s]->bg_derivs(ba->data[s], ba, loga, y + BI_N_FIXED + o, pt.H, w_tot,
                                       dy + BI_N_FIXED + o, err));
  }
  return VF_OK;
}

/* One integration from a_ini to today, filling the table. */
static int integrate(struct background *ba, vf_err *err) {
  int n_y = BI_N_FIXED + ba->n_vars;
  double y[BI_N_FIXED + BG_MAX_VARS];
  double loga0 = log(ba->a_ini);
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->bg_init == NULL) continue;
    VF_TRY(err, ba->type[s]->bg_init(ba->data[s], ba, loga0, y + BI_N_FIXED + ba->var_offset[s], err));
  }
  struct bg_point pt;
  VF_TRY(err, fill_point(ba, loga0, y + BI_N_FIXED, &pt, err));
  /* radiation era: tau = 1/(aH), t = 1/(2H); the growing mode has f = 2 */
  y[BI_TAU] = 1. / pt.conf_H;
  y[BI_T] = 0.5 / pt.H;
  y[BI_RS] = y[BI_TAU] * sound_speed(&pt);
  y[BI_D] = 1.;
  y[BI_D_N] = 2.;
  for (int i = 0; i < ba->n; i++) ba->loga[i] = loga0 + (0. - loga0) * i / (ba->n - 1);
  ba->loga[ba->n - 1] = 0.;
  struct rhs_params params = {ba};
  struct ode_options opt = ode_default_options();
  opt.rtol = ba->rtol;
  opt.atol = 1e-30;
  VF_TRY(err, ode_integrate(&ode_dopri5, n_y, background_rhs, NULL, &params, loga0, 0., y, &opt, ba->n, ba->loga,
                            ba->col, NULL, NULL, err));
  return VF_OK;
}

/* Omega today of species s, from the table's last row. */
static int Omega_today(const struct background *ba, int s, double *Omega, vf_err *err) {
  struct bg_point pt;
  VF_TRY(err, fill_point(ba, 0., ba->col + (ba->n - 1) * ba->n_col + BI_N_FIXED, &pt, err));
  *Omega = pt.rho[s] / (ba->H0 * ba->H0);
  return VF_OK;
}

static int close_budget(struct background *ba, double Omega_shear, vf_err *err) {
  double rest = 1. - Omega_shear - ba->Omega0_k;
  int s_fill = -1;
  for (int s = 0; s < ba->n_species; s++) {
    if (background_fills_budget(ba, s))
      s_fill = s;
    else
      rest -= ba->Omega0[s];
  }
  if (s_fill < 0) return VF_OK;
  ba->Omega0[s_fill] = rest;
  VF_TRY(err, ba->type[s_fill]->set_Omega0(ba->data[s_fill], rest));
  return VF_OK;
}

struct shoot_params {
  struct background *ba;
  int s;
};

static int shoot_residual(double param, void *p, double *residual, vf_err *err) {
  struct shoot_params *sp = p;
  struct background *ba = sp->ba;
  ba->type[sp->s]->shoot_set(ba->data[sp->s], param);
  VF_TRY(err, integrate(ba, err));
  double Omega;
  VF_TRY(err, Omega_today(ba, sp->s, &Omega, err));
  *residual = ba->type[sp->s]->shoot_residual(ba->data[sp->s], ba, Omega);
  return VF_OK;
}

/* A species with shoot_bracket has a residual close to e^(p - root) - 1, so g = ln(1 + residual) is
 * close to p - root: secant steps on g from the guess, the first with slope 1. *done = 1 when the
 * residual is below SHOOT_TOL within SHOOT_SECANT_MAX integrations (else the bracketing takes over,
 * to SHOOT_TOL in the parameter, which is the same). */
#define SHOOT_TOL 1e-10
#define SHOOT_SECANT_MAX 8
static int shoot_secant(struct shoot_params *sp, double guess, int *done, vf_err *err) {
  *done = 0;
  double p = guess, p_old = NAN, g_old = NAN;
  for (int it = 0; it < SHOOT_SECANT_MAX; it++) {
    double r;
    VF_TRY(err, shoot_residual(p, sp, &r, err));
    if (fabs(r) < SHOOT_TOL) {
      *done = 1;
      return VF_OK;
    }
    if (!(r > -1.) || !isfinite(r)) return VF_OK;
    double g = log1p(r), slope = it == 0 ? 1. : (g - g_old) / (p - p_old);
    if (!(slope > 0.1 && slope < 10.)) return VF_OK; /* not the expected shape */
    p_old = p;
    g_old = g;
    p -= g / slope;
  }
  return VF_OK;
}

/* Tunes one shooting species' initial parameter, the others fixed: by secant steps (shoot_secant)
 * when the species gives a bracket, else, or when they fail, by a bracket, `wide` the species' own
 * (shoot_bracket) when it has one, else a narrow one around the current value, widened until it
 * brackets the root. *at_root = 1 when the table holds the integration at the parameter set. */
static int shoot_one(struct background *ba, int s, int wide, int *at_root, vf_err *err) {
  *at_root = 0;
  const struct species_type *type = ba->type[s];
  double guess;
  type->shoot_get(ba->data[s], &guess);
  struct shoot_params sp = {ba, s};
  if (type->shoot_bracket != NULL) {
    int done;
    VF_TRY(err, shoot_secant(&sp, guess, &done, err));
    *at_root = done; /* the last integration was at the root: the parameter is set */
    if (done) return VF_OK;
  }
  double lo = guess - 0.05 * fabs(guess) - 1e-3, hi = guess + 0.05 * fabs(guess) + 1e-3, f_lo, f_hi, root;
  if (wide && type->shoot_bracket != NULL) type->shoot_bracket(ba->data[s], &lo, &hi);
  if (root_expand(shoot_residual, &sp, &lo, &hi, &f_lo, &f_hi, -HUGE_VAL, HUGE_VAL, 0, 0, err) != VF_OK ||
      root_brent_f(shoot_residual, &sp, lo, f_lo, hi, f_hi, 0., SHOOT_TOL, 0, &root, NULL, err) != VF_OK) {
    char reason[300];
    vf_err_reason(err, reason, sizeof reason);
    VF_FAIL(err, "shooting for the abundance of '%s' did not converge (initial guess %g): %s", type->name, guess,
            reason);
  }
  type->shoot_set(ba->data[s], root);
  return VF_OK;
}

/* Tunes each shooting species' initial parameter until its abundance today is the input. Each
 * species is tuned with the others fixed; when several shoot (VFDM and SFDM together), each
 * changes the expansion the others saw, so the sweep is repeated until every residual is below
 * 1e-8 (relative error of Omega today). *integrated = 1 when the table holds the final run. */
static int shoot(struct background *ba, int *integrated, vf_err *err) {
  int n_shooting = 0;
  for (int s = 0; s < ba->n_species; s++) n_shooting += ba->type[s]->shoot_get != NULL;
  double worst = 0;
  for (int sweep = 0; sweep < 20; sweep++) {
    for (int s = 0; s < ba->n_species; s++)
      if (ba->type[s]->shoot_get != NULL) VF_TRY(err, shoot_one(ba, s, sweep == 0, integrated, err));
    if (n_shooting <= 1) return VF_OK;
    VF_TRY(err, integrate(ba, err));
    *integrated = 1;
    worst = 0;
    for (int s = 0; s < ba->n_species; s++) {
      if (ba->type[s]->shoot_get == NULL) continue;
      double Omega;
      VF_TRY(err, Omega_today(ba, s, &Omega, err));
      double r = fabs(ba->type[s]->shoot_residual(ba->data[s], ba, Omega));
      if (r > worst) worst = r;
    }
    if (worst < 1e-8) return VF_OK;
  }
  VF_FAIL(err, "shooting for %d species together did not converge: relative residual %g after 20 sweeps",
          n_shooting, worst);
}

static int all_integrations(struct background *ba, vf_err *err) {
  double Omega_shear = 0;
  int has_shooting = 0;
  for (int s = 0; s < ba->n_species; s++) has_shooting |= ba->type[s]->shoot_get != NULL;
  /* The shear today is known only after integrating; two passes close the budget to ~1e-12. */
  for (int pass = 0; pass < 3; pass++) {
    VF_TRY(err, close_budget(ba, Omega_shear, err));
    int integrated = 0;
    if (has_shooting) VF_TRY(err, shoot(ba, &integrated, err));
    if (!integrated) VF_TRY(err, integrate(ba, err));
    struct bg_point now;
    VF_TRY(err, fill_point(ba, 0., ba->col + (ba->n - 1) * ba->n_col + BI_N_FIXED, &now, err));
    double new_shear = now.rho_shear / (ba->H0 * ba->H0);
    if (fabs(new_shear - Omega_shear) < 1e-13) break;
    Omega_shear = new_shear;
  }
  return VF_OK;
}

int background_init(struct background *ba, vf_err *err) {
  ba->n = ba->n_table;
  ba->n_col = BI_N_FIXED + ba->n_vars;
  VF_CHECK(err, ba->n >= 10, "background table size %d is too small", ba->n);
  VF_ALLOC(err, ba->loga, ba->n);
  VF_ALLOC(err, ba->col, (size_t)ba->n * ba->n_col);
  VF_ALLOC(err, ba->d2col, (size_t)ba->n * ba->n_col);
  VF_TRY(err, all_integrations(ba, err));
  /* growth factor normalised today; f = dlnD/dlna is a ratio and needs no normalisation */
  double D0 = ba->col[(ba->n - 1) * ba->n_col + BI_D];
  for (int i = 0; i < ba->n; i++) {
    ba->col[i * ba->n_col + BI_D] /= D0;
    ba->col[i * ba->n_col + BI_D_N] /= D0;
  }
  VF_TRY(err, spline_init(ba->loga, ba->col, ba->n, ba->n_col, SPLINE_NOT_A_KNOT, ba->d2col, err));
  ba->loga_min = ba->loga[0];
  ba->loga_max = 0.;
  const double *today = ba->col + (ba->n - 1) * ba->n_col;
  ba->conformal_age = today[BI_TAU];
  ba->age_Gyr = today[BI_T] / VF_GYR_OVER_MPC;
  ba->Omega0_m = ba->Omega0_r = 0;
  struct bg_point now;
  VF_TRY(err, fill_point(ba, 0., today + BI_N_FIXED, &now, err));
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->kind == SPECIES_MATTER) ba->Omega0_m += ba->Omega0[s];
    if (ba->type[s]->kind == SPECIES_RADIATION) ba->Omega0_r += ba->Omega0[s];
    if (ba->type[s]->kind == SPECIES_NONCOLD) { /* the split of today, as CLASS */
      ba->Omega0_m += (now.rho[s] - 3. * now.p[s]) / (ba->H0 * ba->H0);
      ba->Omega0_r += 3. * now.p[s] / (ba->H0 * ba->H0);
    }
  }
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->bg_summary) VF_TRY(err, ba->type[s]->bg_summary(ba->data[s], ba, err));
  if (ba->verbose >= 1) {
    printf("background: age = %.6f Gyr, conformal age = %.4f Mpc\n", ba->age_Gyr, ba->conformal_age);
    for (int s = 0; s < ba->n_species; s++) printf("  Omega_%s = %.6g\n", ba->type[s]->name, ba->Omega0[s]);
    if (ba->sgnK != 0) printf("  Omega_k = %.6g (K = %.6g 1/Mpc^2, curvature radius %.6g Mpc)\n", ba->Omega0_k, ba->K, 1. / sqrt(fabs(ba->K)));
  }
  return VF_OK;
}

void background_free(struct background *ba) {
  for (int s = 0; s < ba->n_species; s++) free(ba->data[s]);
  ba->n_species = 0;
  free(ba->loga);
  free(ba->col);
  free(ba->d2col);
  ba->loga = ba->col = ba->d2col = NULL;
}

double background_metric_shear(const struct background *ba, const struct bg_point *bg) {
  double sigma = 0;
  for (int s = 0; s < ba->n_species; s++)
    if (ba->type[s]->metric_shear != NULL)
      sigma += ba->type[s]->metric_shear(ba->data[s], ba, bg, bg->var + ba->var_offset[s]);
  return sigma;
}

double background_sinn(const struct background *ba, double chi) {
  if (ba->sgnK == 0) return chi;
  double r = sqrt(fabs(ba->K));
  return ba->sgnK > 0 ? sin(r * chi) / r : sinh(r * chi) / r;
}

const double *background_mode_angles(const struct background *ba, int *n) {
  for (int s = 0; s < ba->n_species; s++) {
    if (ba->type[s]->mode_angles == NULL) continue;
    const double *gamma = ba->type[s]->mode_angles(ba->data[s], n);
    if (*n > 0) return gamma;
  }
  *n = 0;
  return NULL;
}

int background_at_loga(const struct background *ba, double loga, struct bg_point *out, vf_err *err) {
  VF_CHECK(err, loga >= ba->loga_min && loga <= ba->loga_max, "background asked at a = %g, outside [%g, 1]",
           exp(loga), exp(ba->loga_min));
  double row[BI_N_FIXED + BG_MAX_VARS];
  VF_TRY(err, spline_eval(ba->loga, ba->col, ba->d2col, ba->n, ba->n_col, loga, row, NULL, err));
  VF_TRY(err, fill_point(ba, loga, row + BI_N_FIXED, out, err));
  out->tau = row[BI_TAU];
  out->t = row[BI_T];
  out->rs = row[BI_RS];
  out->D = row[BI_D];
  out->f = row[BI_D_N] / row[BI_D];
  /* dp/dtau from the species' pressures at two nearby times: analytic for the standard species,
   * and smooth enough for the fields at this step */
  double step = 1e-4;
  double lo = loga - step < ba->loga_min ? ba->loga_min : loga - step;
  double hi = loga + step > ba->loga_max ? ba->loga_max : loga + step;
  double row_lo[BI_N_FIXED + BG_MAX_VARS], row_hi[BI_N_FIXED + BG_MAX_VARS];
  VF_TRY(err, spline_eval(ba->loga, ba->col, ba->d2col, ba->n, ba->n_col, lo, row_lo, NULL, err));
  VF_TRY(err, spline_eval(ba->loga, ba->col, ba->d2col, ba->n, ba->n_col, hi, row_hi, NULL, err));
  struct bg_point p_lo, p_hi;
  VF_TRY(err, fill_point(ba, lo, row_lo + BI_N_FIXED, &p_lo, err));
  VF_TRY(err, fill_point(ba, hi, row_hi + BI_N_FIXED, &p_hi, err));
  out->p_tot_prime = (p_hi.p_tot - p_lo.p_tot) / (hi - lo) * out->conf_H;
  return VF_OK;
}

int background_at_z(const struct background *ba, double z, struct bg_point *out, vf_err *err) {
  VF_CHECK(err, z > -1, "background asked at z = %g", z);
  VF_TRY(err, background_at_loga(ba, -log1p(z), out, err));
  return VF_OK;
}

int background_at_tau(const struct background *ba, double tau, struct bg_point *out, vf_err *err) {
  const int c = BI_TAU;
  VF_CHECK(err, tau >= ba->col[c] && tau <= ba->conformal_age * (1 + 1e-12),
           "background asked at conformal time %g Mpc, outside [%g, %g]", tau, ba->col[c], ba->conformal_age);
  int lo = 0, hi = ba->n - 1;
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (ba->col[mid * ba->n_col + c] > tau)
      hi = mid;
    else
      lo = mid;
  }
  /* Newton in N with dtau/dN = 1/(aH), from the linear guess inside the bracket */
  double t_lo = ba->col[lo * ba->n_col + c], t_hi = ba->col[hi * ba->n_col + c];
  double loga = ba->loga[lo] + (ba->loga[hi] - ba->loga[lo]) * (tau - t_lo) / (t_hi - t_lo);
  for (int it = 0; it < 20; it++) {
    VF_TRY(err, background_at_loga(ba, loga, out, err));
    double step = (tau - out->tau) * out->conf_H;
    loga += step;
    if (loga < ba->loga[lo]) loga = ba->loga[lo];
    if (loga > ba->loga[hi]) loga = ba->loga[hi];
    if (fabs(step) < 1e-13) break;
  }
  VF_TRY(err, background_at_loga(ba, loga, out, err));
  return VF_OK;
}
